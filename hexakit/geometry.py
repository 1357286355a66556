"""The robot's dimensions: one leg (:class:`LegGeometry`) and the whole hexapod
(:class:`HexapodGeometry`), as frozen, validated dataclasses.

Leg names and order
-------------------
The paper names the legs f1...f6 "from the right side of the robot to the left side"
(its Fig. 12). hexakit reads that as going round the body clockwise seen from above,
starting at the right front leg. This is the one place the order is defined; every
``(6, ...)`` array in hexakit is in this order::

                 front (+x)
          f6 (LF)  ______  f1 (RF)
                  /      \\
      f5 (LM) ---|  body  |--- f2 (RM)        y (left) <---+
                  \\______/                                 |
          f4 (LR)          f3 (RR)                          v  (x forward is up the page)
                 rear (-x)

    index  name  place            mount yaw (leg x axis, from body +x, CCW)
    0      f1    right front      -45 deg
    1      f2    right middle     -90 deg
    2      f3    right rear      -135 deg
    3      f4    left rear       +135 deg
    4      f5    left middle      +90 deg
    5      f6    left front       +45 deg

The tripod gait's two groups are then {f1, f3, f5} and {f2, f4, f6}.

The default robot
-----------------
:func:`phantomx` is Trossen Robotics' PhantomX AX Hexapod Mark II (Dynamixel AX-12A
servos). Its numbers come from the robot's public configuration for the Phoenix
walking code (``hex_cfg.h`` of the PhantomX port: coxa 52 mm, leg mounts at
x = +-120 mm, y = +-60 mm for the corner legs and y = +-100 mm for the middle legs,
corner legs splayed at 45 deg, mechanical limits coxa +-70 deg, femur +-90 deg, tibia
-70...+90 deg about its 90-deg rest) and from Trossen's ROS description of the robot
(femur 66 mm, tibia 138 mm). The mass, 1.8 kg, is our estimate: 18 AX-12A servos of
54.6 g each (their datasheet) plus about 0.8 kg of frame, controller and battery.
The neutral stance (foot 115 mm out from each coxa axis, body 110 mm up) is ours too:
it keeps the tibia near -114 deg, mid-range, which leaves the gait the longest steps.
All are converted here to metres, radians and the Table-1
sign convention of :mod:`hexakit.kinematics.leg` (the Phoenix tibia angle is
``theta3 + 90 deg``, so its range becomes ``theta3`` in [-160 deg, 0 deg]).

All lengths are metres, all angles radians, all points in the body frame (REP 103:
x forward, y left, z up, origin at the body centre between the coxa joints).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import GeometryError

LEG_NAMES: tuple[str, ...] = ("f1", "f2", "f3", "f4", "f5", "f6")
"""Leg names in hexakit's order (index 0...5); see the module docstring."""

LEG_PLACES: tuple[str, ...] = (
    "right front",
    "right middle",
    "right rear",
    "left rear",
    "left middle",
    "left front",
)
"""Where each leg of :data:`LEG_NAMES` sits on the body."""

JOINT_NAMES: tuple[str, ...] = ("coxa", "femur", "tibia")
"""Joint order along the last axis of every joint-angle array."""


def _check_finite(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise GeometryError(f"{name} must be a finite number, got {value!r}")


def _check_length(name: str, value: float) -> None:
    _check_finite(name, value)
    if value <= 0.0:
        raise GeometryError(f"{name} must be a positive length in metres, got {value!r}")


def _check_limits(name: str, limits: tuple[float, float]) -> None:
    if len(limits) != 2:
        raise GeometryError(f"{name} must be a (min, max) pair in radians, got {limits!r}")
    lo, hi = limits
    _check_finite(f"{name}[0]", lo)
    _check_finite(f"{name}[1]", hi)
    if not lo < hi:
        raise GeometryError(f"{name} must satisfy min < max (radians), got min={lo!r}, max={hi!r}")
    if lo < -math.pi or hi > math.pi:
        raise GeometryError(f"{name} must lie within [-pi, pi] radians, got ({lo!r}, {hi!r})")


@dataclass(frozen=True)
class DHTable:
    """A standard Denavit-Hartenberg table, one entry per link (paper Table 1).

    Link ``i`` maps frame ``i-1`` to frame ``i`` by: rotate ``theta`` about z, move
    ``d`` along z, move ``a`` along x, rotate ``alpha`` about x (Eq. 1). The joint
    variable is added to ``theta_offset``.

    Attributes
    ----------
    alpha : tuple of float, radians
        Link twist about x.
    a : tuple of float, metres
        Link length along x.
    d : tuple of float, metres
        Link offset along z.
    theta_offset : tuple of float, radians
        Constant added to each joint angle (all zero in Table 1).
    """

    alpha: tuple[float, ...]
    a: tuple[float, ...]
    d: tuple[float, ...]
    theta_offset: tuple[float, ...]

    def __post_init__(self) -> None:
        n = len(self.alpha)
        if n == 0 or not (len(self.a) == len(self.d) == len(self.theta_offset) == n):
            raise GeometryError(
                "DHTable needs alpha, a, d and theta_offset of one common, non-zero length; "
                f"got {len(self.alpha)}, {len(self.a)}, {len(self.d)}, {len(self.theta_offset)}"
            )
        for fname in ("alpha", "a", "d", "theta_offset"):
            for i, v in enumerate(getattr(self, fname)):
                _check_finite(f"DHTable.{fname}[{i}]", v)

    def __len__(self) -> int:
        return len(self.alpha)


@dataclass(frozen=True)
class LegGeometry:
    """One 3-joint leg: link lengths (metres) and joint limits (radians).

    The leg frame is the DH base frame of Table 1: origin on the coxa axis, z up along
    that axis, x outward along the leg when the coxa angle is zero.

    Attributes
    ----------
    coxa, femur, tibia : float, metres
        Link lengths Lc, Lf, Lt (> 0).
    coxa_limits, femur_limits, tibia_limits : (float, float), radians
        (min, max) of each joint in the Table-1 convention, min < max, within [-pi, pi].
        Knee-up poses have ``tibia <= 0``.

    Examples
    --------
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> leg.reach_range
    (0.072, 0.204)
    >>> LegGeometry(0.05, -0.1, 0.1)
    Traceback (most recent call last):
    ...
    hexakit.errors.GeometryError: LegGeometry.femur must be a positive length in metres, got -0.1
    """

    coxa: float
    femur: float
    tibia: float
    coxa_limits: tuple[float, float] = (-math.radians(70.0), math.radians(70.0))
    femur_limits: tuple[float, float] = (-math.radians(90.0), math.radians(90.0))
    tibia_limits: tuple[float, float] = (-math.radians(160.0), 0.0)

    def __post_init__(self) -> None:
        for name in ("coxa", "femur", "tibia"):
            _check_length(f"LegGeometry.{name}", getattr(self, name))
        for name in ("coxa_limits", "femur_limits", "tibia_limits"):
            limits = tuple(float(v) for v in getattr(self, name))
            _check_limits(f"LegGeometry.{name}", limits)  # type: ignore[arg-type]
            object.__setattr__(self, name, limits)

    @property
    def lengths(self) -> tuple[float, float, float]:
        """(Lc, Lf, Lt) in metres."""
        return (self.coxa, self.femur, self.tibia)

    @property
    def limits(self) -> NDArray[np.float64]:
        """Joint limits as a ``(3, 2)`` array of (min, max) radians, rows coxa, femur, tibia."""
        return np.array([self.coxa_limits, self.femur_limits, self.tibia_limits])

    @property
    def reach_range(self) -> tuple[float, float]:
        """(min, max) distance in metres from the femur joint to the foot: |Lf - Lt|, Lf + Lt.

        Rounded to 12 decimals so that the printed figures are the dimensions' own.
        """
        return (round(abs(self.femur - self.tibia), 12), round(self.femur + self.tibia, 12))

    def dh_table(self) -> DHTable:
        """Table 1 of the paper with this leg's numbers.

        ======  =====  ====  ===  ======
        link    alpha  a     d    theta
        ======  =====  ====  ===  ======
        1       90°    Lc    0    θ1
        2       0      Lf    0    θ2
        3       0      Lt    0    θ3
        ======  =====  ====  ===  ======
        """
        return DHTable(
            alpha=(math.pi / 2.0, 0.0, 0.0),
            a=(self.coxa, self.femur, self.tibia),
            d=(0.0, 0.0, 0.0),
            theta_offset=(0.0, 0.0, 0.0),
        )


def _default_outline() -> tuple[tuple[float, float], ...]:
    # The PhantomX body plate, approximated by the hexagon through the six coxa joints,
    # counter-clockwise from the right front.
    return ((0.12, -0.06), (0.12, 0.06), (0.0, 0.10), (-0.12, 0.06), (-0.12, -0.06), (0.0, -0.10))


@dataclass(frozen=True)
class HexapodGeometry:
    """The whole robot: six legs, where they are mounted, the body's outline.

    Attributes
    ----------
    legs : tuple of 6 LegGeometry
        In :data:`LEG_NAMES` order.
    mounts : tuple of 6 (x, y, z), metres, body frame
        The origin of each leg frame (on the coxa axis).
    mount_yaw : tuple of 6 float, radians
        Yaw of each leg frame's x axis from body +x, counter-clockwise positive.
    outline : tuple of (x, y), metres, body frame
        The body plate's polygon, at least 3 vertices, counter-clockwise.
    neutral_reach : float, metres
        Horizontal distance from the coxa axis to the foot in the neutral stance.
    standing_height : float, metres
        Height of the body frame above the ground in the neutral stance (> 0).
    body_mass_kg : float, kg
        Mass of the whole robot (> 0), carried by the stance legs.
    body_thickness_m : float, metres
        Thickness of the body (> 0), centred on the body frame's origin: with the outline,
        the slab that obstacles meet (the PhantomX's two plates and the servos between
        them, about 4 cm).
    """

    legs: tuple[LegGeometry, ...]
    mounts: tuple[tuple[float, float, float], ...]
    mount_yaw: tuple[float, ...]
    outline: tuple[tuple[float, float], ...] = field(default_factory=_default_outline)
    neutral_reach: float = 0.115
    standing_height: float = 0.11
    body_mass_kg: float = 1.8
    body_thickness_m: float = 0.04

    def __post_init__(self) -> None:
        for name in ("legs", "mounts", "mount_yaw"):
            if len(getattr(self, name)) != 6:
                raise GeometryError(
                    f"HexapodGeometry.{name} must have 6 entries (one per leg, "
                    f"order {', '.join(LEG_NAMES)}), got {len(getattr(self, name))}"
                )
        for i, leg in enumerate(self.legs):
            if not isinstance(leg, LegGeometry):
                raise GeometryError(
                    f"HexapodGeometry.legs[{i}] must be a LegGeometry, got {type(leg).__name__}"
                )
        mounts = tuple(tuple(float(c) for c in m) for m in self.mounts)
        for i, m in enumerate(mounts):
            if len(m) != 3:
                raise GeometryError(
                    f"HexapodGeometry.mounts[{i}] must be (x, y, z) in metres, got {m!r}"
                )
            for c, v in zip("xyz", m, strict=True):
                _check_finite(f"HexapodGeometry.mounts[{i}].{c}", v)
        object.__setattr__(self, "mounts", mounts)
        yaws = tuple(float(v) for v in self.mount_yaw)
        for i, v in enumerate(yaws):
            _check_finite(f"HexapodGeometry.mount_yaw[{i}]", v)
        object.__setattr__(self, "mount_yaw", yaws)
        outline = tuple(tuple(float(c) for c in p) for p in self.outline)
        if len(outline) < 3 or any(len(p) != 2 for p in outline):
            raise GeometryError(
                "HexapodGeometry.outline must be at least 3 (x, y) vertices in metres, "
                f"got {self.outline!r}"
            )
        for i, p in enumerate(outline):
            for c, v in zip("xy", p, strict=True):
                _check_finite(f"HexapodGeometry.outline[{i}].{c}", v)
        xs = np.array([p[0] for p in outline])
        ys = np.array([p[1] for p in outline])
        area = 0.5 * float(np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys))
        if area <= 0.0:
            raise GeometryError(
                "HexapodGeometry.outline must be counter-clockwise with positive area, "
                f"got signed area {area:.6g} m^2"
            )
        object.__setattr__(self, "outline", outline)
        _check_length("HexapodGeometry.neutral_reach", self.neutral_reach)
        _check_length("HexapodGeometry.standing_height", self.standing_height)
        _check_length("HexapodGeometry.body_thickness_m", self.body_thickness_m)
        _check_finite("HexapodGeometry.body_mass_kg", self.body_mass_kg)
        if self.body_mass_kg <= 0:
            raise GeometryError(
                "HexapodGeometry.body_mass_kg must be a positive mass in kg, "
                f"got {self.body_mass_kg!r}"
            )

    # Derived arrays, computed once per robot (the kinematics call them on every tick).
    # They are read-only; cached_property stores them beside the frozen fields.

    @functools.cached_property
    def mount_array(self) -> NDArray[np.float64]:
        """Leg frame origins as a read-only ``(6, 3)`` array, metres, body frame."""
        return _read_only(np.array(self.mounts))

    @functools.cached_property
    def mount_yaw_array(self) -> NDArray[np.float64]:
        """Leg frame yaws as a read-only ``(6,)`` array, radians."""
        return _read_only(np.array(self.mount_yaw))

    @functools.cached_property
    def mount_cos_sin(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(cos, sin) of the mount yaws, read-only ``(6,)`` arrays."""
        return (_read_only(np.cos(self.mount_yaw_array)), _read_only(np.sin(self.mount_yaw_array)))

    @functools.cached_property
    def link_lengths(self) -> NDArray[np.float64]:
        """(Lc, Lf, Lt) of the six legs, a read-only ``(6, 3)`` array, metres."""
        return _read_only(np.array([leg.lengths for leg in self.legs]))

    @functools.cached_property
    def uniform_legs(self) -> bool:
        """True when all six legs have the same geometry (one vectorised IK call serves all)."""
        return all(leg == self.legs[0] for leg in self.legs)

    def leg(self, name: str) -> LegGeometry:
        """The geometry of the leg called ``name`` (one of :data:`LEG_NAMES`)."""
        return self.legs[leg_index(name)]


def _read_only(a: NDArray[np.float64]) -> NDArray[np.float64]:
    a.setflags(write=False)
    return a


def leg_index(name: str) -> int:
    """Index (0...5) of a leg name in :data:`LEG_NAMES`.

    >>> leg_index("f4")
    3
    """
    try:
        return LEG_NAMES.index(name)
    except ValueError:
        raise GeometryError(
            f"unknown leg name {name!r}; the legs are {', '.join(LEG_NAMES)}"
        ) from None


def phantomx(leg: LegGeometry | None = None, **overrides: object) -> HexapodGeometry:
    """The default robot: a Trossen PhantomX AX Hexapod Mark II (see the module docstring).

    Parameters
    ----------
    leg : LegGeometry, optional
        Use this leg for all six instead of the PhantomX leg (52, 66, 138 mm).
    **overrides
        Any other :class:`HexapodGeometry` field (``neutral_reach``, ``standing_height``...).

    Examples
    --------
    >>> robot = phantomx()
    >>> robot.legs[0].lengths
    (0.052, 0.066, 0.138)
    >>> round(robot.neutral_reach, 3), round(robot.standing_height, 3)
    (0.115, 0.11)
    """
    leg = leg if leg is not None else LegGeometry(coxa=0.052, femur=0.066, tibia=0.138)
    corner_x, corner_y, middle_y = 0.12, 0.06, 0.10
    mounts: Sequence[tuple[float, float, float]] = (
        (corner_x, -corner_y, 0.0),
        (0.0, -middle_y, 0.0),
        (-corner_x, -corner_y, 0.0),
        (-corner_x, corner_y, 0.0),
        (0.0, middle_y, 0.0),
        (corner_x, corner_y, 0.0),
    )
    yaw_deg = (-45.0, -90.0, -135.0, 135.0, 90.0, 45.0)
    kwargs: dict[str, object] = {
        "legs": (leg,) * 6,
        "mounts": tuple(mounts),
        "mount_yaw": tuple(math.radians(v) for v in yaw_deg),
    }
    kwargs.update(overrides)
    return HexapodGeometry(**kwargs)  # type: ignore[arg-type]
