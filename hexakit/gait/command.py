"""The motion command, and the exact planar motion of a body under a constant twist.

One :class:`MotionCommand` says everything the paper's robot can be asked to do
(§2): walk forward or backward, turn left or right, crab left or right without
turning, and yaw, pitch, roll or raise the body. The gait turns it into foot targets.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.planar import to_body, to_world

FloatArray = NDArray[np.float64]

MAX_STEP_HEIGHT_M = 0.1
"""The highest step a command may ask for (m); the legs reach less (see the gait)."""
MAX_STEP_UP_M = 0.04
"""The highest top (m above the ground beside it) a foot steps onto and stands on. The
swing is planned to its landing height (its apex the step height above the higher end,
:mod:`hexakit.gait.generator`), so what limits it is the legs' reach and the body's tilt:
the PhantomX walks onto and across 3.1-3.9 cm blocks 0.1-0.6 m deep at 0.1 m/s (24 runs,
met head-on and at ±30°), its body tilting at most 6.4° head-on and 9.0° at 30° (one foot
4 cm up tilts a tripod's plane by about 6.4°; ``tests/world/test_low_block.py`` walks one,
3.7 cm at 30°, and holds it within the 15° levelling limit). It is the height of
the front beam that proves an obstacle low enough to step over (``front_foot``, 4 cm):
so whatever that beam proves low, a foot may stand on, however deep it is. The world's
ground (:data:`hexakit.world.world.STANDABLE_MAX_M`) and ``iwa``'s step-over rule
(:class:`hexakit.iwa.heights.HeightParams`) both read it here."""


@dataclass(frozen=True)
class MotionCommand:
    """A body velocity and body pose offsets.

    The velocity is that of the *walking frame*: the body frame without the pose
    offsets below (REP 103: x forward, y left, z up). Angles in radians.

    Attributes
    ----------
    vx : float, m/s
        Forward (+) or backward (−) speed.
    vy : float, m/s
        Leftward (+) or rightward (−) crab speed.
    wz : float, rad/s
        Turn rate, counter-clockwise (left) positive.
    height : float, m
        Body height above the *local ground*, as an offset from the geometry's standing
        height (+ up): 0 stands at ``standing_height`` above the ground under the body
        (on flat ground, as it always did); −0.03 crouches 3 cm.
    roll, pitch, yaw : float, rad
        Body attitude relative to the walking frame (REP 103 roll-pitch-yaw), on top of
        the levelling to the ground.
    step_height : float or None, m
        Height of the swing apex above the ground (> 0, at most
        :data:`MAX_STEP_HEIGHT_M`); None (the default) is the gait's configured
        ``step_height_m``. Raise it to step over a low obstacle; the gait lowers it to
        what the legs reach.

    Examples
    --------
    >>> MotionCommand.forward(0.1)
    MotionCommand(vx=0.1, vy=0.0, wz=0.0, height=0.0, roll=0.0, pitch=0.0, yaw=0.0)
    >>> MotionCommand.forward(0.1).with_step_height(0.05).step_height
    0.05
    >>> MotionCommand.turn_right(0.3).wz
    -0.3
    """

    vx: float = 0.0
    vy: float = 0.0
    wz: float = 0.0
    height: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    step_height: float | None = None

    def __post_init__(self) -> None:
        values = (self.vx, self.vy, self.wz, self.height, self.roll, self.pitch, self.yaw)
        # (Floats whose sum is finite are each finite: a controller's command, every
        # decision, is checked without a loop; anything else is checked one by one.)
        if not (all(type(v) is float for v in values) and math.isfinite(sum(values))):
            self._check_numbers()
        h = self.step_height
        if h is not None:
            ok = isinstance(h, int | float) and not isinstance(h, bool) and math.isfinite(h)
            if not (ok and 0 < h <= MAX_STEP_HEIGHT_M):
                raise InputError(
                    "MotionCommand.step_height must be None or a height in metres, > 0 and "
                    f"<= {MAX_STEP_HEIGHT_M}, got {h!r}"
                )
            object.__setattr__(self, "step_height", float(h))

    def _check_numbers(self) -> None:
        """Each of the seven values a finite number (made a float), or InputError."""
        for name in ("vx", "vy", "wz", "height", "roll", "pitch", "yaw"):
            value = getattr(self, name)
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise InputError(f"MotionCommand.{name} must be a number, got {value!r}") from None
            if not math.isfinite(value):
                raise InputError(f"MotionCommand.{name} must be finite, got {value!r}")
            object.__setattr__(self, name, value)

    def __repr__(self) -> str:
        """The fields, with ``step_height`` only when one is set."""
        names = ("vx", "vy", "wz", "height", "roll", "pitch", "yaw")
        text = ", ".join(f"{n}={getattr(self, n)!r}" for n in names)
        if self.step_height is not None:
            text += f", step_height={self.step_height!r}"
        return f"MotionCommand({text})"

    def with_step_height(self, step_height: float | None) -> MotionCommand:
        """This command with another step height (m; None: the gait's own)."""
        return dataclasses.replace(self, step_height=step_height)

    @property
    def twist(self) -> FloatArray:
        """(vx, vy, wz) as an array: m/s, m/s, rad/s."""
        return np.array([self.vx, self.vy, self.wz])

    @property
    def pose_offset(self) -> FloatArray:
        """(height, roll, pitch, yaw) as an array: m, rad, rad, rad."""
        return np.array([self.height, self.roll, self.pitch, self.yaw])

    @classmethod
    def stop(cls) -> MotionCommand:
        """Stand still (the feet keep stepping in place)."""
        return cls()

    @classmethod
    def forward(cls, speed: float) -> MotionCommand:
        """Walk forward at ``speed`` m/s."""
        return cls(vx=abs(speed))

    @classmethod
    def backward(cls, speed: float) -> MotionCommand:
        """Walk backward at ``speed`` m/s."""
        return cls(vx=-abs(speed))

    @classmethod
    def turn_left(cls, rate: float) -> MotionCommand:
        """Turn in place, counter-clockwise, at ``rate`` rad/s."""
        return cls(wz=abs(rate))

    @classmethod
    def turn_right(cls, rate: float) -> MotionCommand:
        """Turn in place, clockwise, at ``rate`` rad/s."""
        return cls(wz=-abs(rate))

    @classmethod
    def crab_left(cls, speed: float) -> MotionCommand:
        """Walk sideways to the left at ``speed`` m/s without turning."""
        return cls(vy=abs(speed))

    @classmethod
    def crab_right(cls, speed: float) -> MotionCommand:
        """Walk sideways to the right at ``speed`` m/s without turning."""
        return cls(vy=-abs(speed))

    def scaled(self, k: float) -> MotionCommand:
        """This command with its velocity (not its pose offsets) multiplied by ``k``."""
        return MotionCommand(
            self.vx * k,
            self.vy * k,
            self.wz * k,
            self.height,
            self.roll,
            self.pitch,
            self.yaw,
            self.step_height,
        )


@overload
def twist_displacement(
    vx: float, vy: float, wz: float, dt: float
) -> tuple[float, float, float]: ...
@overload
def twist_displacement(
    vx: FloatArray, vy: FloatArray | float, wz: FloatArray | float, dt: FloatArray | float
) -> FloatArray: ...
@overload
def twist_displacement(vx: float, vy: float, wz: float, dt: FloatArray) -> FloatArray: ...
def twist_displacement(
    vx: FloatArray | float, vy: FloatArray | float, wz: FloatArray | float, dt: FloatArray | float
) -> FloatArray | tuple[float, float, float]:
    """Where a body moving at a constant planar twist ends up after ``dt`` seconds.

    The exact SE(2) exponential: the body turns by θ = wz·dt about the instantaneous
    centre of rotation, and its origin moves by

        d = (1/wz) · [[sin θ, −(1 − cos θ)], [1 − cos θ, sin θ]] · (vx, vy)

    (d = v·dt when wz = 0). ``d`` is in the body frame at the start. 1 − cos θ is computed
    as 2·sin²(θ/2): for a slow turn (θ ~ 1e-8) the direct form loses every digit.

    Plain floats give a tuple; arrays (any of the four, broadcasting: N robots, or their
    legs' times) give ``(..., 3)``, with the same operations element by element.

    Returns
    -------
    (dx, dy, theta) : metres, metres, radians

    Examples
    --------
    >>> dx, dy, th = twist_displacement(0.1, 0.0, math.pi / 2, 1.0)   # quarter circle
    >>> round(dx, 6), round(dy, 6), round(th, 6)
    (0.063662, 0.063662, 1.570796)
    >>> twist_displacement(np.array([0.1, 0.1]), 0.0, np.array([0.0, math.pi / 2]), 1.0).round(6)
    array([[0.1     , 0.      , 0.      ],
           [0.063662, 0.063662, 1.570796]])
    """
    if all(isinstance(v, float | int) for v in (vx, vy, wz, dt)):
        vx, vy, wz, dt = float(vx), float(vy), float(wz), float(dt)
        theta = wz * dt
        if abs(theta) < 1e-12:
            # Series to second order: exact to rounding here (the next term is ~θ³/6), and
            # safe from tiny (even denormal) turn rates, where sin θ / wz loses its digits.
            half = 0.5 * wz * dt * dt
            return (vx * dt - half * vy, vy * dt + half * vx, theta)
        s = math.sin(theta)
        one_minus_c = 2.0 * math.sin(0.5 * theta) ** 2  # = 1 − cos θ, without cancellation
        return ((s * vx - one_minus_c * vy) / wz, (one_minus_c * vx + s * vy) / wz, theta)
    a_vx, a_vy, a_wz, a_dt = (np.asarray(v, dtype=np.float64) for v in (vx, vy, wz, dt))
    shape = np.broadcast_shapes(a_vx.shape, a_vy.shape, a_wz.shape, a_dt.shape)
    theta_a = np.broadcast_to(a_wz * a_dt, shape)
    out = np.empty((*shape, 3))
    small = np.abs(theta_a) < 1e-12  # the series, as above, where the turn is that small
    if small.any():
        half_a = 0.5 * a_wz * a_dt * a_dt
        out[..., 0] = a_vx * a_dt - half_a * a_vy
        out[..., 1] = a_vy * a_dt + half_a * a_vx
    if not small.all():
        turning = ~small
        w = np.where(small, 1.0, a_wz)
        s_a = np.sin(theta_a)
        omc = 2.0 * np.sin(0.5 * theta_a) ** 2
        dx = (s_a * a_vx - omc * a_vy) / w
        dy = (omc * a_vx + s_a * a_vy) / w
        if small.any():
            out[turning, 0] = np.broadcast_to(dx, turning.shape)[turning]
            out[turning, 1] = np.broadcast_to(dy, turning.shape)[turning]
        else:
            out[..., 0] = dx
            out[..., 1] = dy
    out[..., 2] = theta_a
    return out


def ground_motion(points: FloatArray, vx: float, vy: float, wz: float, dt: float) -> FloatArray:
    """Move world-fixed points ``(..., 3)`` (body frame) as the body moves for ``dt``.

    A point fixed on the ground, seen from a body moving by the twist, is at
    ``Rz(−θ) · (p − d)`` afterwards (``d``, θ from :func:`twist_displacement`). This is
    how a stance foot moves in the body frame: exactly opposite the body's motion,
    about the instantaneous turning centre. ``z`` is unchanged. It is
    :func:`hexakit.planar.to_body` of the points for a body at ``(dx, dy, θ)``, as the
    gait moves every robot's stance feet (:meth:`hexakit.gait.GaitGenerator.step`).
    """
    out = np.array(points, dtype=np.float64, copy=True)
    out[..., :2] = to_body(out[..., :2], twist_displacement(vx, vy, wz, dt))
    return out


def ground_motion_inverse(
    points: FloatArray, vx: float, vy: float, wz: float, dt: float
) -> FloatArray:
    """The inverse of :func:`ground_motion`: where a ground point was ``dt`` earlier."""
    out = np.array(points, dtype=np.float64, copy=True)
    out[..., :2] = to_world(out[..., :2], twist_displacement(vx, vy, wz, dt))
    return out
