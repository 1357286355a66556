"""What lies ahead, in height: walk on, step over, crouch under, or go around (``iwa``'s B5).

The paper says its robot combines turning and side-stepping "with changes of body
height" in scenes with many obstacles, and gives no rule for it. This module is our
rule, for the extended ``iwa`` (:mod:`hexakit.iwa.algorithm`, switch ``body_height``).

The robot sees heights with its forward beams (:func:`forward_beams`): horizontal beams
at several heights, and a beam tilted down that meets flat ground a little ahead. A beam
``b`` that reads ``d`` short of its range hit something at

    along = b.x_m + d·cos(b.tilt_rad)          (m ahead of the body centre)
    z     = b.height_m − d·sin(b.tilt_rad)     (m above the ground under the robot)

and a horizontal beam that reads its full range proves the space at its height free.
From these points :func:`assess` tells what is ahead (:class:`Ahead`):

  clear     nothing within ``look_ahead_m``.
  ground    the hits lie on ground no steeper than ``max_slope_deg`` (two or more
            points, each farther than the last, rising or falling by at most that slope
            between them): walk on; it is not an obstacle, so the paper's rules must not
            see it.
  low       every hit is below a horizontal beam that reads free, and that beam is at
            most ``max_step_m`` up and at most ``max_stand_m`` up: the obstacle's top is
            proven below it, so raise the body a little and the swing above it, and walk
            over. The feet stand on such a top, however deep it is. A top that may be
            higher than a foot stands on (a free beam only above ``max_stand_m``) could
            be stepped over only if it is thinner than a stride, which the beams cannot
            tell: that is "blocked" (stepping toward a deep one, every foothold on it is
            refused, and the robot stands still at its edge).
  overhang  every hit is above a horizontal beam that reads free, and the robot crouched
            by ``max_crouch_m`` fits below that beam: crouch and walk under. (If even
            the standing robot fits, it is ``clear``.) On the PhantomX the knees are the
            top and rise as the body comes down, so the crouched top is only 1 mm lower
            (:data:`~hexakit.iwa.limits.POSTURE_LIMITS`): what it cannot pass standing
            it goes around.
  blocked   anything else: an obstacle the body or legs would hit, at ``distance_m``;
            the paper's rules take it as the front reading, and go around.

Each decision needs proof from a free beam, so what the beams cannot tell apart is
"blocked" and gone around: the safe reading. Once the robot steps over or crouches it
keeps that posture (:class:`Posture`) until its centre is ``hold_past_m`` beyond where
it first saw the obstacle, since the beams lose sight of what passes under them.

What is blocked is gone round by boundary following on the side sensors, which are
level at 0.10 m and miss a 9 cm bar or an overhang from 0.13 m; the side height beams
see them, and :func:`blocking_sides` gives each side the nearest of its beams' hits.

Heights are metres above the ground under the robot, distances metres along the body's
x axis (REP 103), angles radians (``max_slope_deg`` at this edge).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.gait.command import MAX_STEP_HEIGHT_M, MAX_STEP_UP_M
from hexakit.iwa.interface import SensorInfo, per_layout
from hexakit.iwa.limits import POSTURE_LIMITS

FloatArray = NDArray[np.float64]

FORWARD_BEARING_RAD = math.radians(15.0)
"""A beam whose centre is within this of the body's +x looks ahead."""


class Beam(NamedTuple):
    """One forward beam and its reading."""

    name: str
    x_m: float
    """Mount position along the body's x axis (m)."""
    height_m: float
    """Mount height above the ground under the robot (m)."""
    tilt_rad: float
    """Downward tilt of the beam (rad, 0 horizontal, positive down)."""
    range_m: float
    reading_m: float


class Ahead(NamedTuple):
    """What :func:`assess` found ahead."""

    kind: str
    """``clear``, ``ground``, ``low``, ``overhang`` or ``blocked``."""
    distance_m: float
    """From the front of the body (the largest beam ``x_m``) to the nearest hit (m); inf
    when clear or ground."""
    bound_m: float
    """``low``: the free beam's height, above the obstacle's top; ``overhang``: the free
    beam's height, below its underside (m). NaN otherwise."""
    cause: str
    z_low_m: float = math.nan
    """The lowest hit (m above the ground); NaN when nothing was hit."""
    z_high_m: float = math.nan
    """The highest hit (m above the ground); NaN when nothing was hit."""


@dataclass(frozen=True)
class HeightParams:
    """How the robot reads heights and how far it may change its own.

    Attributes
    ----------
    look_ahead_m : float, m
        Hits farther than this ahead of the body's front are not acted on yet.
    ground_tolerance_m : float, m
        A tilted beam reading within this of the flat-ground distance h / sin(tilt) sees
        the ground.
    max_slope_deg : float, deg
        The steepest rising ground the robot walks on.
    max_step_m : float, m
        The highest swing the gait can make (and so the highest obstacle stepped over);
        default :data:`~hexakit.iwa.limits.POSTURE_LIMITS`, as ``robot_top_m`` and
        ``max_crouch_m``.
    max_stand_m : float, m
        The highest top a foot stands on: something low is stepped over only when its
        top is proven no higher (default and most :data:`~hexakit.gait.command.MAX_STEP_UP_M`,
        the world's ``STANDABLE_MAX_M``; lower is more cautious).
    step_margin_m : float, m
        The swing clears a proven top by this.
    step_raise_m : float, m
        Stepping over, the body is raised by this too (the issue's "raise the body and
        the step height"): it lifts the body slab and the knees clear of the obstacle and
        gives the swing room (1 cm up raises the highest step from 4.6 to 5.9 cm).
    robot_top_m : float, m
        The standing robot's top above the ground (its knees).
    crouched_top_m : float, m
        Its top when crouched by ``max_crouch_m``.
    max_crouch_m : float, m
        The most the body may be lowered and still walk.
    crouch_margin_m : float, m
        The (crouched) top stays this far below a proven free height.
    hold_past_m : float, m
        A posture is kept until the body centre is this far beyond where the obstacle
        was first seen.
    """

    look_ahead_m: float = 0.6
    ground_tolerance_m: float = 0.02
    max_slope_deg: float = 15.0
    max_step_m: float = POSTURE_LIMITS.max_step_m
    max_stand_m: float = MAX_STEP_UP_M
    step_margin_m: float = 0.005
    step_raise_m: float = 0.01
    robot_top_m: float = POSTURE_LIMITS.robot_top_m
    crouched_top_m: float = POSTURE_LIMITS.crouched_top_m
    max_crouch_m: float = POSTURE_LIMITS.max_crouch_m
    crouch_margin_m: float = 0.0
    hold_past_m: float = 0.45

    POSITIVE: ClassVar[tuple[str, ...]] = ("look_ahead_m", "max_slope_deg", "robot_top_m")
    """The settings that must be > 0; every other one may be 0 (a margin of none, no
    raise, no crouch, no hold)."""

    def __post_init__(self) -> None:
        check_heights(self, "HeightParams")

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The settings' names, in order (what ``iwa`` takes as its own parameters)."""
        return tuple(f.name for f in dataclasses.fields(cls))


MAX_CROUCH_M = 0.02
"""The deepest crouch B5 may be set to (m): 2 cm down the PhantomX walks at a third of
its speed, 2.1 cm down (0.089 m) not at all (``benchmarks/gait_limits.py``)."""
MAX_RAISE_M = 0.03
"""The highest raise B5 may be set to (m): +3 cm walks ``low-bar`` as +1 cm does."""


def check_heights(p: object, owner: str) -> None:
    """Raise :class:`~hexakit.errors.InputError` unless ``p``'s :class:`HeightParams`
    settings (attributes of those names) are allowed; ``owner`` names them in the message
    (``HeightParams``, or ``IWAParams``, which carries them as parameters of ``iwa``)."""
    values = {name: getattr(p, name) for name in HeightParams.names()}
    for name, v in values.items():
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise InputError(f"{owner}.{name} must be a finite number, got {v!r}")
        if name in HeightParams.POSITIVE and not v > 0:
            raise InputError(f"{owner}.{name} must be a positive number, got {v!r}")
        if v < 0:
            raise InputError(f"{owner}.{name} must be a number >= 0, got {v!r}")
    if not values["max_slope_deg"] < 60.0:
        raise InputError(
            f"{owner}.max_slope_deg must be below 60 (deg), got {values['max_slope_deg']}"
        )
    if values["max_step_m"] > MAX_STEP_HEIGHT_M:
        raise InputError(
            f"{owner}.max_step_m must be at most {MAX_STEP_HEIGHT_M} m (the highest swing a "
            f"MotionCommand may ask for), got {values['max_step_m']}"
        )
    for name, top, why in (
        ("max_crouch_m", MAX_CROUCH_M, "a deeper crouch does not walk"),
        ("step_raise_m", MAX_RAISE_M, "the highest raise measured walking"),
    ):
        if values[name] > top:
            raise InputError(
                f"{owner}.{name} must be at most {top} m ({why}; "
                f"benchmarks/gait_limits.py), got {values[name]}"
            )
    if values["max_stand_m"] > MAX_STEP_UP_M:
        raise InputError(
            f"{owner}.max_stand_m must be at most {MAX_STEP_UP_M} m (the highest top a foot "
            f"stands on: hexakit.gait.command.MAX_STEP_UP_M), got {values['max_stand_m']}"
        )
    if values["crouched_top_m"] > values["robot_top_m"]:
        raise InputError(
            f"{owner}.crouched_top_m must be at most robot_top_m = {values['robot_top_m']} m "
            f"(crouching does not raise the robot's top), got {values['crouched_top_m']}"
        )


def forward_beams(
    names: tuple[str, ...],
    readings: FloatArray | list[float],
    sensors: tuple[SensorInfo, ...],
    height_offset_m: float = 0.0,
) -> list[Beam]:
    """The beams among ``sensors`` that look ahead, with their readings.

    ``sensors`` are the observation's :class:`~hexakit.iwa.interface.SensorInfo`,
    ``readings`` its distances (m; an array or a list) in the order of ``names``. The
    sensors ride on the body: ``height_offset_m`` (the body's commanded height offset,
    m) is added to each mount height.
    """
    return [
        Beam(s.name, s.x_m, s.height_m + height_offset_m, s.tilt_rad, s.range_m, float(readings[i]))
        for s, i in _forward_sensors(names, sensors)
    ]


@per_layout
def _forward_sensors(
    names: tuple[str, ...], sensors: tuple[SensorInfo, ...]
) -> tuple[tuple[SensorInfo, int], ...]:
    """The sensors that look ahead (within :data:`FORWARD_BEARING_RAD` of the body's
    +x) and are among ``names``, each with the index of its reading."""
    index = {n: i for i, n in enumerate(names)}
    return tuple(
        (s, index[s.name])
        for s in sensors
        if s.name in index and abs(s.bearing_rad) <= FORWARD_BEARING_RAD
    )


def blocking_sides(distances: FloatArray, sensors: tuple[SensorInfo, ...]) -> FloatArray:
    """The readings with each side sensor's the nearest of its own and of its height beams'.

    A side sensor is a planar sensor that does not look ahead (its bearing more than
    :data:`FORWARD_BEARING_RAD` off the body's +x); its height beams are the level,
    non-planar beams on its mount looking where it looks (``hexakit.world.sensors``'
    ``side_extras``: ``R1_foot``, ``R1_crouch`` ...). They sit at the heights of what
    the robot can neither step over nor crouch under, so whatever one of them sees is a
    boundary: the reading boundary following and the side rules act on is the nearest
    hit of the three. A beam reading its range sees nothing and changes nothing. The
    forward beams are :func:`assess`'s, not merged here.

    ``distances`` are in the order of ``sensors``; a new array is returned (the rule is
    :func:`blocking_readings`, on plain floats).
    """
    merged = blocking_readings(np.asarray(distances, dtype=np.float64).tolist(), sensors)
    return np.array(merged, dtype=np.float64)


def blocking_readings(readings: list[float], sensors: tuple[SensorInfo, ...]) -> list[float]:
    """:func:`blocking_sides` on a list of floats (m, in the order of ``sensors``): a new
    list, each side sensor's reading the nearest of its own and its height beams'."""
    out = list(readings)
    for i, j in side_beam_pairs(sensors):
        if readings[j] < sensors[j].range_m * (1.0 - 1e-6):
            out[i] = min(out[i], readings[j])
    return out


@per_layout
def side_beam_pairs(sensors: tuple[SensorInfo, ...]) -> tuple[tuple[int, int], ...]:
    """(side sensor, one of its height beams) index pairs among ``sensors``
    (:func:`blocking_sides`); computed once per layout."""
    pairs = []
    for i, s in enumerate(sensors):
        if not s.planar or abs(s.bearing_rad) <= FORWARD_BEARING_RAD:
            continue
        for j, b in enumerate(sensors):
            if (
                not b.planar
                and abs(b.tilt_rad) < 1e-9
                and math.isclose(b.x_m, s.x_m, abs_tol=1e-9)
                and math.isclose(b.y_m, s.y_m, abs_tol=1e-9)
                and abs(math.remainder(b.bearing_rad - s.bearing_rad, math.tau)) < 1e-9
            ):
                pairs.append((i, j))
    return tuple(pairs)


def _hit_point(b: Beam) -> tuple[float, float]:
    return b.x_m + b.reading_m * math.cos(b.tilt_rad), b.height_m - b.reading_m * math.sin(
        b.tilt_rad
    )


def assess(beams: list[Beam], p: HeightParams | None = None) -> Ahead:
    """Classify what is ahead from the forward beams (see the module docstring)."""
    p = p or HeightParams()
    if not beams:
        return Ahead("clear", math.inf, math.nan, "no forward beams")
    front_x = max(b.x_m for b in beams)
    points: list[tuple[float, float, str]] = []
    free_heights: list[float] = []
    for b in beams:
        hit = b.reading_m < b.range_m * (1.0 - 1e-6)
        horizontal = abs(b.tilt_rad) < 1e-6
        if horizontal and (not hit or b.x_m + b.reading_m - front_x > p.look_ahead_m):
            free_heights.append(b.height_m)  # free within the look-ahead at this height
        if not hit:
            continue
        if not horizontal and b.tilt_rad > 0:
            ground_d = b.height_m / math.sin(b.tilt_rad)
            if abs(b.reading_m - ground_d) <= p.ground_tolerance_m or b.reading_m > ground_d:
                continue  # the flat ground (or a hollow), not an obstacle
        along, z = _hit_point(b)
        if along - front_x <= p.look_ahead_m:
            points.append((along, z, b.name))
    if not points:
        return Ahead("clear", math.inf, math.nan, "nothing within look-ahead")
    points.sort()  # nearest first
    nearest = points[0][0] - front_x
    names = ", ".join(n for _, _, n in points)
    z_low = min(z for _, z, _ in points)
    z_high = max(z for _, z, _ in points)
    if len(points) >= 2:
        tan_max = math.tan(math.radians(p.max_slope_deg))
        rising = all(  # rising or undulating ground, no steeper than max_slope_deg
            a1 - a0 > 1e-3 and abs(z1 - z0) <= tan_max * (a1 - a0)
            for (a0, z0, _), (a1, z1, _) in itertools.pairwise(points)
        )
        if rising and points[0][1] <= tan_max * max(points[0][0] - front_x, 0.0) + 0.01:
            return Ahead(
                "ground", math.inf, math.nan, f"rising ground seen by {names}", z_low, z_high
            )
    # A hit's height is known to about ground_tolerance_m (the body's pitch, the ground
    # under the robot): a free beam that low above the highest hit still proves the top.
    above = [h for h in free_heights if h >= z_high - p.ground_tolerance_m]
    if above and min(above) + p.step_margin_m <= p.max_step_m and min(above) <= p.max_stand_m:
        top = min(above)
        cause = f"{names} hit below {top:.3f} m, which reads free"
        return Ahead("low", nearest, top, cause, z_low, z_high)
    below = [h for h in free_heights if h < z_low]
    if below:
        free = max(below)
        if free >= p.robot_top_m + p.crouch_margin_m:
            cause = f"{names} hit above {free:.3f} m, which reads free, over the robot"
            return Ahead("clear", math.inf, free, cause, z_low, z_high)
        if free >= p.crouched_top_m + p.crouch_margin_m:
            cause = f"{names} hit above {free:.3f} m, which reads free"
            return Ahead("overhang", nearest, free, cause, z_low, z_high)
    return Ahead("blocked", nearest, math.nan, f"{names} hit at {nearest:.2f} m", z_low, z_high)


@dataclass
class Posture:
    """The body-height posture the robot holds: ``stand``, ``step`` or ``crouch``.

    :meth:`update` takes each decision's :class:`Ahead` and the body's world pose, and
    gives the body height offset (m, + up) and the swing height (m, or None for the
    gait's own) to command.
    """

    params: HeightParams
    kind: str = "stand"
    bound_m: float = math.nan
    seen_at: tuple[float, float] = (math.nan, math.nan)

    def reset(self) -> None:
        self.kind, self.bound_m, self.seen_at = "stand", math.nan, (math.nan, math.nan)

    def update(self, ahead: Ahead, pose: tuple[float, float, float]) -> tuple[str, str] | None:
        """Take one assessment; return (new posture, cause) when the posture changes.

        A posture holds while what is seen fits the obstacle it was taken for (every hit
        below the proven top when stepping, above the proven free height when crouching:
        the same obstacle, seen from nearer), and ends ``hold_past_m`` beyond where that
        obstacle was last seen, or at once when something else blocks the way.
        """
        x, y, yaw = pose
        p = self.params
        kind = {"low": "step", "overhang": "crouch"}.get(ahead.kind)
        if kind is not None or self.fits(ahead):
            ahead_m = ahead.distance_m if math.isfinite(ahead.distance_m) else 0.0
            seen = (x + ahead_m * math.cos(yaw), y + ahead_m * math.sin(yaw))
            if kind is not None and kind != self.kind:
                self.kind, self.bound_m, self.seen_at = kind, ahead.bound_m, seen
                return kind, ahead.cause
            self.seen_at = seen
            return None
        if self.kind == "stand":
            return None
        sx, sy = self.seen_at
        past = (x - sx) * math.cos(yaw) + (y - sy) * math.sin(yaw)
        if ahead.kind == "blocked":
            self.reset()
            return "stand", ahead.cause
        if past >= p.hold_past_m:
            self.reset()
            return "stand", f"{past:.2f} m past the obstacle"
        return None

    def fits(self, ahead: Ahead) -> bool:
        """True when what is seen is the obstacle this posture was taken for.

        The hits' heights are reckoned with the commanded body height, which the body
        reaches only after a while: a hit may be as far off as the posture's own change
        of height (and the ground tolerance), so that much is allowed.
        """
        p = self.params
        if self.kind == "step":
            return ahead.z_high_m <= self.bound_m + p.step_raise_m + p.ground_tolerance_m
        return self.kind == "crouch" and ahead.z_low_m >= self.bound_m - p.max_crouch_m

    def passable(self, ahead: Ahead) -> bool:
        """True when the robot may walk on into what is ahead in this posture (after
        :meth:`update`): nothing there, ground, or the obstacle the posture is for."""
        return (
            ahead.kind in ("clear", "ground")
            or (ahead.kind in ("low", "overhang") and self.kind != "stand")
            or self.fits(ahead)
        )

    def height_offset_m(self) -> float:
        """The body height to command (m above the standing height): raised by
        ``step_raise_m`` to step over, lowered by ``max_crouch_m`` to crouch."""
        if self.kind == "step":
            return self.params.step_raise_m
        return -self.params.max_crouch_m if self.kind == "crouch" else 0.0

    def step_height_m(self) -> float | None:
        """The swing height to command (m), or None for the gait's configured one."""
        if self.kind != "step":
            return None
        return min(self.params.max_step_m, self.bound_m + self.params.step_margin_m)
