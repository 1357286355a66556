"""The gait generator: phase clock + motion command → foot targets in the body frame.

This is the "gait" box of the control loop (``shared/design.md``)::

    MotionCommand ──► GaitGenerator.step(dt, command, ground, foothold_ok)
                          ──► GaitOutput.feet (6, 3), body frame ──► kinematics.robot_ik → joints

How the feet move
-----------------
The gait plans in the **walking frame**: level (z vertical), on the body's planar pose
(x, y, yaw), its origin ``standing_height`` above the world's z = 0. On flat ground it is
the body frame of the level standing robot, and the ground is the plane
z = −standing_height there. On uneven ground the gait asks ``ground(xy)`` (walking-frame
xy → the ground's world z) where the ground is; without it the ground is flat, z = 0.

* **Stance.** A foot on the ground is fixed in the world, so in the walking frame it
  moves exactly opposite the body: by the SE(2) flow of the body twist, about the
  instantaneous turning centre (:func:`~hexakit.gait.command.ground_motion`). Turning
  moves stance feet on circles, crabbing moves them along y, and they never slide.
* **Touch-down point.** A swing foot aims at the point that the stance flow will carry
  through the foot's neutral point at mid-stance, so that each stance stroke is centred
  on the neutral stance and the step length is speed × stance time.
* **Swing.** The foot lifts in a *cycloid*: horizontally s(u) = u − sin(2πu)/(2π) of the
  way to the touch-down point (:func:`cycloid`), vertically from the lift-off height z₀
  to the planned landing height z₁ as z₀ + (z₁ − z₀)·s(u) + H·(1 − cos 2πu)/2
  (:func:`lift`), for swing progress u ∈ [0, 1]. z₁ is the ground under the touch-down
  point when the foot lifts off, and H = h + |z₁ − z₀|/2 puts the apex (u = ½) the step
  height h above the higher of the two. Every term has zero velocity at lift-off and
  touch-down: the foot leaves and lands vertically at rest, without the impact a
  parabola or straight line gives, and its acceleration stays bounded (the classic
  choice for walking machines). The horizontal part tracks a *moving* target: each
  tick it covers the profile's share of the remaining distance, capped at
  ``max_swing_speed_mps``; so a changed command bends the path instead of making the
  foot jump.
* **Touch-down.** Swing ends when the foot meets the ground, not at a fixed time and
  height: in the descent (u > ½) a foot at or below the ground under it lands there
  (*early*, on a bump the plan did not know: the target moved, or the ground is not
  what ``ground`` said at lift-off) and is in stance from then on. A foot still in the
  air when its swing time is over (a hollow) keeps going down at
  ``touchdown_speed_mps``, flowing with the ground horizontally (so at rest relative to
  it), until it meets the ground (*late*) or is :data:`MAX_TOUCHDOWN_DEPTH` step heights
  below the planned landing height, where the gait plants it and leaves to the contact
  model (:mod:`hexakit.kinematics.contact`) whether it bears any load.
* **Lift-off waits for support.** A leg lifts off only if the feet it leaves on the
  ground (those down, and those whose swing has ended within
  :data:`LANDING_TOLERANCE_M` of their landing height) hold the centre of mass with a
  positive margin; else it stays down and tries again next tick (its swing is then
  shorter). A foot held in the air past its swing (out of reach, say, after a step
  refused on a block) would otherwise leave the other tripod lifting over two feet: the
  body tips onto its swinging feet, far beyond ``max_level_rad``. On time, a landing
  foot is 0.1 mm up a tick before touch-down, so a steady gait never waits.
* **Footholds.** Given ``foothold_ok(xy)`` (walking-frame xy → True where a foot may
  stand), a foot lifting off checks its touch-down point and shortens the step along
  the way from lift-off (to 3/4, 1/2, 1/4 of it, or back to the lift-off point) until
  the point is allowed; the check is repeated when the command changes the target.
* **Body height and levelling.** The body keeps the command's height above the *local
  ground* (the least-squares plane through the ground under the six feet: the stance
  feet's own, and under each swinging foot; at the body centre)
  and levels itself to that plane: its roll and pitch follow the plane's, each limited to
  ``max_level_rad``, with the command's own roll and pitch on top. Every pose change is
  slewed, and a pose is applied only when its stability margin (the stance feet's
  polygon and the centre of mass ``com_body_m``, projected along gravity) is positive:
  a command's pose offsets are scaled down until every stance set of the gait keeps a
  margin, and each tick a new pose without one is not applied (the last safe one is
  kept).

Limits and clipping
-------------------
Step length follows the command. When a new command arrives, the generator checks the
whole stance stroke and the swing apex of every leg against the leg's reach and joint
limits (with margins; the stroke to 1.5 times its length, for transients) and scales
the command's velocity down until they fit (pose offsets first, by their own factor;
a raised step height is lowered, by its own). The scale is reported in
:class:`GaitOutput`, and ``clipped`` is True; an :class:`~hexakit.errors.UnreachableError`
never escapes mid-walk. The check is made for flat ground: on a slope the body levels
to the ground, so the feet sit where they would on the flat. A last check each tick
catches what a transient (or rough ground, or a shortened step) would still take
outside the reach: a foot on the ground that would leave its reach stalls the body for
that tick (its feet stay where they stand, the twist starts again from rest), and a
swinging foot is held at its previous, reachable place. Velocities and pose offsets
are slewed toward the command with bounded rates, so foot targets stay continuous
whatever the command does.

Measured limits (PhantomX, flat ground, the whole loop; ``benchmarks/gait_limits.py``):
the lowest body that still walks at full speed is 1.5 cm down (0.095 m: 0.092 m/s of
0.1); 2 cm down (0.090 m) walks at a third of the speed, and below 0.089 m it cannot
walk (the pose is clipped there and the stride to nothing). The highest step at the
standing height is 4.6 cm at 0.1 m/s (5.0 cm at 0.05 m/s); raising the body raises it
about one for one (body +1 cm: 5.9 cm; +3 cm: 8.0 cm at 0.05 m/s).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple, overload

import numpy as np
from numpy.typing import NDArray

from hexakit.gait.command import (
    MotionCommand,
    ground_motion_inverse,
    twist_displacement,
)
from hexakit.gait.tables import TRIPOD, GaitError, GaitTable
from hexakit.geometry import HexapodGeometry
from hexakit.kinematics.body import (
    neutral_feet,
    robot_ik_reach,
    rotation_rpy,
)
from hexakit.kinematics.odometry import plane_height_roll_pitch
from hexakit.kinematics.support import stability_margin
from hexakit.planar import to_body, to_body_xy_many, to_world, to_world_xy

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Ground = Callable[[FloatArray], FloatArray]
"""``ground(xy) -> z``: (k, 2) walking-frame xy (m) → (k,) the ground's height, m, world z."""
Foothold = Callable[[FloatArray], BoolArray]
"""``foothold_ok(xy) -> ok``: (k, 2) walking-frame xy (m) → (k,) True where a foot may stand."""

MAX_TOUCHDOWN_DEPTH = 1.5
"""How far below its planned landing height a foot goes looking for the ground, in step
heights (4.5 cm for the default 3 cm step): deeper holes are stepped over, not into."""
LANDING_TOLERANCE_M = 0.005
"""A foot past its swing and this close (m) above its planned landing height is landing:
it counts as down when the next legs lift off (a swing ending on time is 0.1 mm up a
tick before touch-down; a foot held in the air is centimetres up)."""
STEP_SHORTENING = (0.75, 0.5, 0.25, 0.0)
"""The fractions of a step tried, in order, when its touch-down point is not a foothold."""
FOOTHOLD_SHORT_M = 0.01
"""How far short of its target a touch-down is checked too (m): an early touch-down
(within the contact tolerance, where the swing moves slowest) lands a few mm short."""
FOOTHOLD_SAMPLES = 3
"""Points checked along that last stretch of each candidate step."""
_STROKE_MEMO_SIZE = 4096  # answers of the stroke check kept (then forgotten at once)
_SWING_U = np.linspace(0.1, 0.9, 9)[:, None, None]  # the stroke check's swing points' progress
_FOOTHOLD_BACKS = np.linspace(0.0, FOOTHOLD_SHORT_M, FOOTHOLD_SAMPLES).tolist()
_FRACTIONS = np.array((1.0, *STEP_SHORTENING))  # the fractions of a step tried, the whole first
_BACKS = np.array(_FOOTHOLD_BACKS)
_ALL_FEET = np.ones(6, dtype=bool)  # the levelling plane goes through all six
_ALL_FEET.flags.writeable = False


@dataclass(frozen=True)
class GaitConfig:
    """Parameters of the gait generator (SI units, radians).

    Attributes
    ----------
    table : GaitTable
        Phase offsets and duty factor; the paper's :data:`~hexakit.gait.tables.TRIPOD`.
    cycle_time_s : float, s
        Duration of one gait cycle (every leg steps once). Stance lasts duty × cycle.
    step_height_m : float, m
        Height of the swing foot's apex above the ground.
    max_swing_speed_mps : float, m/s
        Cap on a swing foot's horizontal speed relative to the body.
    max_linear_accel_mps2 : float, m/s²
        Slew limit on vx and vy.
    max_angular_accel_radps2 : float, rad/s²
        Slew limit on wz.
    max_height_rate_mps : float, m/s
        Slew limit on the body height offset.
    max_attitude_rate_radps : float, rad/s
        Slew limit on the roll, pitch and yaw offsets.
    reach_margin : float, fraction
        Feet are kept this fraction of (Lf + Lt) inside the reach band, away from the
        straight-leg and folded-leg singular poses.
    limit_margin_rad : float, rad
        Feet are kept this far inside every joint limit.
    touchdown_speed_mps : float, m/s
        How fast a foot still in the air at the end of its swing goes down to the ground
        (a hollow). Slow enough to land softly, fast enough to reach a 2 cm hollow in a
        fifth of a stance.
    max_level_rad : float, rad
        The most the body rolls or pitches to follow the ground (15°: a 10° ramp is
        followed in full; on steeper ground the legs take up the rest).
    com_body_m : (x, y, z), metres, body frame
        The centre of mass (the PhantomX's is at the body centre, to a centimetre). The
        stability margin of a pose is measured about its projection along gravity.
    """

    table: GaitTable = TRIPOD
    cycle_time_s: float = 1.0
    step_height_m: float = 0.03
    max_swing_speed_mps: float = 0.8
    max_linear_accel_mps2: float = 1.0
    max_angular_accel_radps2: float = 4.0
    max_height_rate_mps: float = 0.05
    max_attitude_rate_radps: float = 0.5
    reach_margin: float = 0.05
    limit_margin_rad: float = math.radians(3.0)
    touchdown_speed_mps: float = 0.1
    max_level_rad: float = math.radians(15.0)
    com_body_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.table, GaitTable):
            raise GaitError(
                f"GaitConfig.table must be a GaitTable, got {type(self.table).__name__}"
            )
        positive = (
            "cycle_time_s",
            "step_height_m",
            "max_swing_speed_mps",
            "max_linear_accel_mps2",
            "max_angular_accel_radps2",
            "max_height_rate_mps",
            "max_attitude_rate_radps",
            "touchdown_speed_mps",
        )
        for name in positive:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise GaitError(f"GaitConfig.{name} must be a positive number, got {v!r}")
        for name, hi in (("reach_margin", 0.5), ("limit_margin_rad", 0.5), ("max_level_rad", 0.7)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v < hi):
                raise GaitError(f"GaitConfig.{name} must be in [0, {hi}), got {v!r}")
        com = self.com_body_m
        if not (
            isinstance(com, tuple)
            and len(com) == 3
            and all(isinstance(v, int | float) and math.isfinite(v) and abs(v) < 1 for v in com)
        ):
            raise GaitError(
                f"GaitConfig.com_body_m must be (x, y, z) in metres, each within 1 m, got {com!r}"
            )

    @property
    def stance_time_s(self) -> float:
        """Time each foot spends on the ground per cycle, s."""
        return self.table.duty * self.cycle_time_s

    @property
    def swing_time_s(self) -> float:
        """Time each foot spends in the air per cycle, s."""
        return (1.0 - self.table.duty) * self.cycle_time_s


class GaitOutput(NamedTuple):
    """What the gait generator gives for one tick."""

    feet: FloatArray
    """(6, 3) foot targets, metres, body frame (pose offsets applied): the input of IK."""
    stance: BoolArray
    """(6,) True for legs on the ground."""
    phase: float
    """Gait cycle phase φ in [0, 1)."""
    swing_progress: FloatArray
    """(6,) progress u in [0, 1) of each swinging leg (0 for stance legs)."""
    twist: FloatArray
    """(3,) the applied (vx, vy, wz) of the walking frame, m/s, m/s, rad/s."""
    pose_offset: FloatArray
    """(4,) the applied (height, roll, pitch, yaw) offsets of the body, m and rad."""
    command_scale: float
    """Factor (0...1] applied to the command's velocity so that every foot stays reachable."""
    clipped: bool
    """True when the command (velocity or pose) was scaled down or a target was held."""
    joints: FloatArray
    """(6, 3) joint angles (coxa, femur, tibia), radians: the knee-up IK of ``feet``, within
    the joint limits. The gait solves it to guard the reach; callers may use it as is."""
    margin_m: float = math.nan
    """Stability margin of the applied pose, m: the stance feet's polygon and the centre of
    mass, projected along gravity. Checked when the pose changes (then > 0, or the last
    safe pose is kept); NaN on ticks where the pose stayed as it was."""


@overload
def cycloid(u: float) -> float: ...
@overload
def cycloid(u: FloatArray) -> FloatArray: ...
def cycloid(u: float | FloatArray) -> float | FloatArray:
    """The horizontal swing profile s(u) = u − sin(2πu)/(2π): 0 → 1, zero slope at both ends.

    ``u`` a float (one leg, as the gait's tick asks) or an array; the same operations
    either way (``math.sin`` is numpy's to the bit; tested)."""
    if isinstance(u, float):
        return u - math.sin(2.0 * math.pi * u) / (2.0 * math.pi)
    return np.asarray(u - np.sin(2.0 * np.pi * u) / (2.0 * np.pi))


@overload
def lift(u: float, height: float) -> float: ...
@overload
def lift(u: FloatArray, height: float) -> FloatArray: ...
def lift(u: float | FloatArray, height: float) -> float | FloatArray:
    """The vertical swing profile h·(1 − cos 2πu)/2: 0 → h → 0, zero slope at both ends.

    ``u`` a float or an array, as for :func:`cycloid`."""
    if isinstance(u, float):
        return height * 0.5 * (1.0 - math.cos(2.0 * math.pi * u))
    return np.asarray(height * 0.5 * (1.0 - np.cos(2.0 * np.pi * u)))


_SWING_S = cycloid(_SWING_U)  # the horizontal profile at the stroke check's swing points
_SWING_U.flags.writeable = _SWING_S.flags.writeable = False


@dataclass
class _Target:
    command: MotionCommand
    twist: FloatArray
    pose: FloatArray
    scale: float
    pose_scale: float
    step_height: float


@dataclass
class _Swing:
    """One leg's swing plan (walking frame, metres), made when it lifts off."""

    z0: float  # lift-off height
    z1: float  # planned landing height: the ground under the touch-down point
    apex: float  # H of the lift profile: the apex is the step height above max(z0, z1)
    lx: float  # lift-off point (moved with the ground each tick: where the foot stood)
    ly: float
    k: float  # fraction of the step kept (1, or less when the foothold is blocked)
    floor: float  # the lowest the foot goes looking for the ground
    vz_max: float = math.nan  # the profile's top vertical speed (GaitGenerator._vertical_speed)


@dataclass
class GaitGenerator:
    """A stateful gait: the phase clock and where every foot is.

    Parameters
    ----------
    geometry : HexapodGeometry
    config : GaitConfig, optional

    Examples
    --------
    >>> from hexakit.geometry import phantomx
    >>> gait = GaitGenerator(phantomx())
    >>> out = gait.step(0.01, MotionCommand.forward(0.1))
    >>> out.feet.shape, out.stance.tolist()
    ((6, 3), [True, False, True, False, True, False])
    """

    geometry: HexapodGeometry
    config: GaitConfig = field(default_factory=GaitConfig)

    def __post_init__(self) -> None:
        self._neutral = neutral_feet(self.geometry)
        self._ground_z = float(self._neutral[0, 2])
        hi = np.array([g.femur + g.tibia for g in self.geometry.legs])
        self._reach_margin_m = self.config.reach_margin * hi  # (6,), metres
        self._stroke_times = np.linspace(0, 1.5 * self.config.stance_time_s, 7).tolist()
        # The joints a leg is given when its target is out of its (narrowed) reach.
        self._neutral_q = robot_ik_reach(self._neutral, self.geometry)[0]
        sets = self.config.table.stance(np.linspace(0.0, 1.0, 240, endpoint=False))
        stance_sets = [row for row in np.unique(sets, axis=0) if row.sum() >= 3]
        self._stance_sets = np.array(stance_sets, dtype=bool).reshape(-1, 6)  # (k, 6)
        self._com = np.array(self.config.com_body_m, dtype=np.float64)
        self._stroke_memo: dict[tuple[bytes, bytes, float | None], bool] = {}
        self._safe_memo: dict[bytes, bool] = {}  # _pose_safe's answers
        if not self._feasible(self._neutral_stroke(np.zeros(3), np.zeros(4))).all():
            raise GaitError(
                "the neutral stance with this step height is outside the legs' reach or "
                f"joint limits (step_height_m={self.config.step_height_m}); lower the step "
                "height or change the geometry's neutral_reach / standing_height"
            )
        self.reset()

    # ----------------------------------------------------------------- state
    def reset(self, phase: float = 0.0, ground: Ground | None = None) -> None:
        """Stand in the neutral stance at cycle phase ``phase``, at rest.

        With ``ground`` (see :meth:`step`) the feet stand on it, and the body at its
        height over it, levelled: the pose the gait would settle to.
        """
        _check_callable(ground, "ground", "GaitGenerator.reset")
        self.phase = float(phase) % 1.0
        # Per-leg state as plain floats: six legs are faster in a loop than in numpy.
        self._feet: list[list[float]] = self._neutral.tolist()  # walking frame, metres
        if ground is not None:
            z = self._ground_in_walk(ground, self._neutral[:, :2])
            for foot, zi in zip(self._feet, z, strict=True):
                foot[2] = zi
        self._stance: list[bool] = [True] * 6  # on the ground (the gait's view)
        self._swing_phase: list[bool] = [False] * 6  # a leg in swing at the first tick lifts off
        self._swing_s: list[float] = [0.0] * 6  # cycloid profile value reached in swing
        self._plans: list[_Swing | None] = [None] * 6
        self._twist: tuple[float, float, float] = (0.0, 0.0, 0.0)
        c = self.config
        self._target = _Target(MotionCommand(), np.zeros(3), np.zeros(4), 1.0, 1.0, c.step_height_m)
        self._pose: tuple[float, ...] = self._pose_goal(
            np.zeros(4), np.array(self._feet), [f[2] for f in self._feet]
        )
        self._touchdown: list[list[float]] = self._neutral.tolist()
        self._touchdown_twist: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._step_clipped = False
        self._under: list[float] = [f[2] for f in self._feet]  # the ground under each foot

    def _vertical_speed(self, plan: _Swing) -> float:
        """The swing profile's top vertical speed, m/s: π·H / T_swing for the lift and
        2·|z₁ − z₀| / T_swing for the climb (the cycloid's slope is at most 2)."""
        return (math.pi * plan.apex + 2.0 * abs(plan.z1 - plan.z0)) / self.config.swing_time_s

    def _ground_in_walk(self, ground: Ground, xy: FloatArray) -> list[float]:
        """The ground's height under walking-frame points ``(k, 2)``, in the walking frame."""
        z = np.asarray(ground(xy), dtype=np.float64).reshape(-1)
        heights: list[float] = z.tolist()  # a handful of points: plain floats are faster
        if z.shape != (len(xy),) or not all(map(math.isfinite, heights)):
            raise GaitError(
                f"GaitGenerator: ground(xy) must give one finite height (m) per point, got {z!r}"
            )
        standing = self.geometry.standing_height
        return [zi - standing for zi in heights]

    @property
    def feet_walking_frame(self) -> FloatArray:
        """Current feet ``(6, 3)`` in the walking frame (no pose offsets), metres."""
        return np.array(self._feet)

    @property
    def max_foot_speed(self) -> float:
        """An upper bound on any foot target's speed in the body frame, m/s.

        Swing: the horizontal cap, the cycloid's peak lift speed π·H / T_swing and the
        peak climb 2·|z₁ − z₀| / T_swing of the swinging feet (H = h on flat ground), or
        the touch-down speed. Stance: the fastest feasible twist at the farthest foot. Pose
        slewing: the height rate and the attitude rate at the farthest foot.
        """
        c = self.config
        r = float(np.max(np.linalg.norm(self._neutral, axis=-1))) + 0.1
        plans = [p for p in self._plans if p is not None]
        apex = max([self._target.step_height] + [p.apex for p in plans])
        climb = max([0.0] + [abs(p.z1 - p.z0) for p in plans])
        vertical = max((math.pi * apex + 2.0 * climb) / c.swing_time_s, c.touchdown_speed_mps)
        swing = math.hypot(c.max_swing_speed_mps, vertical)
        v_max = float(np.max(np.abs(self._target.twist[:2]))) * math.sqrt(2)
        stance = v_max + abs(float(self._target.twist[2])) * r
        pose = c.max_height_rate_mps + math.sqrt(3) * c.max_attitude_rate_radps * r
        return max(swing, stance) + pose

    # ---------------------------------------------------------- feasibility
    def _to_body(self, p_walk: FloatArray, pose: FloatArray) -> FloatArray:
        """Walking frame → body frame: p_body = Rᵀ·(p − (0, 0, height))."""
        R = rotation_rpy(pose[1], pose[2], pose[3])
        shifted = p_walk - np.array([0.0, 0.0, pose[0]])
        return np.asarray(shifted @ R)

    def _feasible(self, p_walk: FloatArray, pose: FloatArray | None = None) -> BoolArray:
        """(..., 6) True where a walking-frame foot is within reach and limits (with margins)."""
        p_body = p_walk if pose is None else self._to_body(p_walk, pose)
        return robot_ik_reach(
            p_body,
            self.geometry,
            reach_margin_m=self._reach_margin_m,
            check_limits=True,
            limit_margin_rad=self.config.limit_margin_rad,
        )[1]

    def _neutral_stroke(
        self, twist: FloatArray, pose: FloatArray, step_height: float | None = None
    ) -> FloatArray:
        """Points ``(16, 6, 3)`` (body frame) the feet pass through for a steady twist.

        Seven points along the stance stroke and nine along the swing path (at
        ``step_height``, default the configured one), per leg, on flat ground. The
        stroke is checked to 1.5 times its length past lift-off: a foot that touched
        down just before a command change (a start from rest, a turn) strokes from its
        old touch-down point, up to half a stroke farther than the steady stroke.
        """
        c = self.config
        h = c.step_height_m if step_height is None else step_height
        vx, vy, wz = (float(v) for v in twist)
        touchdown = ground_motion_inverse(self._neutral, vx, vy, wz, 0.5 * c.stance_time_s)
        # The stance flow at several times at once: p(t) = Rz(−θ(t))·(p0 − d(t)).
        moves = np.array(
            [twist_displacement(vx, vy, wz, t) for t in self._stroke_times]
        )  # (7, 3): dx, dy, θ
        points = np.empty((16, 6, 3))
        stroke, swing = points[:7], points[7:]
        stroke[..., :2] = to_body(touchdown[:, :2], moves[:, None, :])  # (7, 6, 2)
        stroke[..., 2] = self._ground_z
        liftoff = stroke[-1]
        np.add(liftoff, _SWING_S * (touchdown - liftoff), out=swing)
        swing[..., 2] = self._ground_z + lift(_SWING_U[..., 0], h)
        # No pose offset: the walking frame is the body frame (as in _solve).
        return self._to_body(points, pose) if pose.any() else points

    def _stroke_ok(
        self, twist: FloatArray, pose: FloatArray, step_height: float | None = None
    ) -> bool:
        """The whole stroke and swing within reach and limits (:meth:`_neutral_stroke`).

        A pure function of its arguments (the geometry and config are frozen), so the
        answers are kept: controllers send the same twists and poses again and again
        (``multi``: 994 distinct questions of 1711)."""
        key = (np.asarray(twist).tobytes(), np.asarray(pose).tobytes(), step_height)
        ok = self._stroke_memo.get(key)
        if ok is None:
            ok = bool(self._feasible(self._neutral_stroke(twist, pose, step_height)).all())
            if len(self._stroke_memo) >= _STROKE_MEMO_SIZE:
                self._stroke_memo.clear()
            self._stroke_memo[key] = ok
        return ok

    @staticmethod
    def _largest_scale(ok: Callable[[float], bool], hint: float = 1.0, tol: float = 0.01) -> float:
        """Largest k in [0, 1] with ok(k) True, to within ``tol`` (ok(0) assumed True).

        Bisection, started around ``hint`` (the last command's scale): controllers send
        commands that change a little at a time, so a bracket of ±5% usually holds.
        """
        if ok(1.0):
            return 1.0
        lo, hi = 0.0, 1.0
        if 0.0 < hint < 1.0:
            down, up = hint * 0.95, min(1.0, hint * 1.05)
            if ok(down):
                lo = down
                if not ok(up):
                    hi = up
                else:
                    lo = up
            else:
                hi = down
        while hi - lo > tol * max(hi, 1e-3):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        return lo

    def command_scale(self, command: MotionCommand) -> float:
        """The largest k in [0, 1] such that k × ``command`` is walkable (to 1%).

        Walkable: the whole stroke and swing stay within reach and the joint limits
        (the check the gait applies to every new command, which it scales down to k).
        ``command_scale(MotionCommand.forward(v)) * v`` is the fastest forward walk.
        """
        h = self._step_height_for(command, command.pose_offset)
        return self._largest_scale(
            lambda k: self._stroke_ok(command.twist * k, command.pose_offset, h)
        )

    def _step_height_for(self, command: MotionCommand, pose: FloatArray) -> float:
        """The command's step height, lowered (to 1%) until the swing fits at the command's
        velocity: walking comes first, so a step too high for the stride is lowered, never
        the stride for the step (a step the configured height cannot beat stays at it)."""
        h0 = self.config.step_height_m
        h = h0 if command.step_height is None else command.step_height
        twist = command.twist
        if h <= h0 or self._stroke_ok(twist, pose, h):
            return h
        if not self._stroke_ok(twist, pose, h0 + 0.01 * (h - h0)):
            return h0
        k = self._largest_scale(lambda k: self._stroke_ok(twist, pose, h0 + k * (h - h0)))
        return h0 + k * (h - h0)

    def _set_target(self, command: MotionCommand) -> None:
        twist, pose = command.twist, command.pose_offset
        last = self._target
        if pose.any():
            pose_scale = self._largest_scale(
                lambda k: self._stroke_ok(np.zeros(3), pose * k) and self._pose_safe(pose * k),
                last.pose_scale,
            )
        else:
            pose_scale = 1.0  # the neutral stance was checked when the gait was made
        pose = pose * pose_scale
        h = self._step_height_for(command, pose)
        scale = self._largest_scale(lambda k: self._stroke_ok(twist * k, pose, h), last.scale)
        self._target = _Target(command, twist * scale, pose, scale, pose_scale, h)
        self._step_clipped = command.step_height is not None and h < command.step_height

    def _pose_goal(
        self, offsets: FloatArray, feet: FloatArray, under: list[float]
    ) -> tuple[float, ...]:
        """The pose (height, roll, pitch, yaw) to slew to: ``offsets`` over the local ground.

        The local ground is the least-squares plane through the footprint: the feet's xy
        (``feet`` (6, 3), walking frame) at the ground's height ``under`` them (the stance
        feet stand on it; under a swinging foot it changes smoothly, so the plane does
        not jump at a tripod switch). The body goes to the offsets' height above it at
        the body centre, and to its roll and pitch (each limited to ``max_level_rad``)
        plus the offsets'.
        """
        z0 = under[0]
        if all(z == z0 for z in under):  # level ground under the feet (flat): no fit
            lift_m, level_r, level_p = z0 - self._ground_z, 0.0, 0.0
        else:
            footprint = feet.copy()
            footprint[:, 2] = under
            h, roll, pitch = plane_height_roll_pitch(footprint, _ALL_FEET).tolist()
            if not math.isfinite(h):
                return tuple(offsets.tolist())
            lim = self.config.max_level_rad
            # The walking frame over the plane has (roll, pitch): the plane's are minus those.
            level_r, level_p = -min(max(roll, -lim), lim), -min(max(pitch, -lim), lim)
            # Plane height at the centre: c = −h·√(1 + a² + b²), a = tan(pitch), b = −tan(roll).
            centre = -h * math.sqrt(1.0 + math.tan(pitch) ** 2 + math.tan(roll) ** 2)
            lift_m = centre - self._ground_z  # 0 on flat ground
        # Plain floats for four numbers: the same sums as adding numpy arrays.
        level = (lift_m, level_r, level_p, 0.0)
        return tuple(o + v for o, v in zip(offsets.tolist(), level, strict=True))

    def _pose_safe(self, pose: FloatArray) -> bool:
        """True when ``pose`` keeps a stability margin on every stance set of the gait
        (the neutral feet, the COM seen from above).

        A pure function of the pose, so the answers are kept as :meth:`_stroke_ok`'s are
        (``multi`` asks 350 times about one pose)."""
        key = np.asarray(pose).tobytes()
        safe = self._safe_memo.get(key)
        if safe is None:
            safe = bool((self._margin(pose, self._stance_sets, self._neutral) > 0.0).all())
            if len(self._safe_memo) >= _STROKE_MEMO_SIZE:
                self._safe_memo.clear()
            self._safe_memo[key] = safe
        return safe

    def _margin(
        self, pose: tuple[float, ...] | FloatArray, down: BoolArray, feet: FloatArray
    ) -> FloatArray:
        """Stability margin (m) of a pose: the stance feet and the COM, seen from above
        (``down`` (..., 6): one margin per stance set)."""
        com_w = rotation_rpy(pose[1], pose[2], pose[3]) @ self._com
        return stability_margin(feet, down, com_w[:2])

    # ------------------------------------------------------------------ tick
    def step(
        self,
        dt: float,
        command: MotionCommand,
        ground: Ground | None = None,
        foothold_ok: Foothold | None = None,
    ) -> GaitOutput:
        """Advance the gait by ``dt`` seconds under ``command``; return the foot targets.

        Parameters
        ----------
        dt : float, s
        command : MotionCommand
        ground : callable, optional
            ``ground(xy) -> z``: (k, 2) walking-frame xy (m) → (k,) the ground's height,
            m, world z. Default: flat ground at z = 0.
        foothold_ok : callable, optional
            ``foothold_ok(xy) -> ok``: (k, 2) walking-frame xy (m) → (k,) True where a
            foot may stand (not in an obstacle). Default: everywhere.
        """
        if not (math.isfinite(dt) and dt > 0):
            raise GaitError(
                f"GaitGenerator.step: dt must be a positive number of seconds, got {dt!r}"
            )
        if not isinstance(command, MotionCommand):
            raise GaitError(f"GaitGenerator.step: command must be a MotionCommand, got {command!r}")
        _check_callable(ground, "ground", "GaitGenerator.step")
        _check_callable(foothold_ok, "foothold_ok", "GaitGenerator.step")
        c = self.config
        if command is not self._target.command and command != self._target.command:
            self._set_target(command)  # a new command (the same object is the same command)
        target = self._target

        # Slew the applied twist toward the (feasible) target.
        lin, ang = c.max_linear_accel_mps2 * dt, c.max_angular_accel_radps2 * dt
        (vx0, vy0, wz0), (tvx, tvy, twz) = self._twist, target.twist.tolist()
        vx, vy, wz = _toward(vx0, tvx, lin), _toward(vy0, tvy, lin), _toward(wz0, twz, ang)
        self._twist = (vx, vy, wz)
        retarget = (vx, vy, wz) != self._touchdown_twist
        if retarget:
            # The touch-down points: the neutral feet where the stance flow was half a
            # stance earlier.
            self._touchdown = ground_motion_inverse(
                self._neutral, vx, vy, wz, 0.5 * c.stance_time_s
            ).tolist()
            self._touchdown_twist = (vx, vy, wz)

        self.phase = (self.phase + dt / c.cycle_time_s) % 1.0
        duty, flat = c.table.duty, self._ground_z
        phase, offsets = self.phase, c.table.offsets
        psi = [(phase - offset) % 1.0 for offset in offsets]
        in_swing = [p >= duty for p in psi]
        # Swing progress u of each leg in its swing (0 for the others), plain floats.
        u_all = [
            (p - duty) / (1.0 - duty) if sw else 0.0 for p, sw in zip(psi, in_swing, strict=True)
        ]

        # Lift-off: plan the swing (landing height, apex, foothold) of the legs starting one.
        lifting = [i for i in range(6) if in_swing[i] and not self._swing_phase[i]]
        if lifting and not self._holds_without(lifting, in_swing):
            # The feet left on the ground would not hold the body (a foot of the landing
            # set still in the air): these legs wait on the ground, and try again next tick.
            for i in lifting:
                in_swing[i], u_all[i] = False, 0.0
            lifting = []
        if lifting:
            left = [(1.0 - u_all[i]) * c.swing_time_s for i in lifting]
            self._plan_swings(lifting, ground, foothold_ok, target.step_height, left)
        elif retarget and foothold_ok is not None:
            swinging = [i for i in range(6) if in_swing[i] and not self._stance[i]]
            if swinging:
                left = [(1.0 - u_all[i]) * c.swing_time_s for i in swinging]
                self._shorten_steps(swinging, foothold_ok, left)

        # A point of the ground moves in the walking frame opposite the body: it is at
        # to_body(p, d) after the body's displacement d (ground_motion, here point by point).
        moved = twist_displacement(vx, vy, wz, dt)
        # Each leg has one point of the ground to move so: its foot on the ground (or
        # in a hollow), or its swing's lift-off point. All six with one rotation.
        points: list[tuple[float, float]] = []
        for i, (x, y, _) in enumerate(self._feet):
            plan = self._plans[i]
            if self._stance[i] or not in_swing[i]:
                points.append((x, y))
            else:
                assert plan is not None  # a leg in the air has a plan (made at lift-off)
                points.append((plan.lx, plan.ly))
        ground_xy = to_body_xy_many(points, moved)

        cap = c.max_swing_speed_mps * dt
        feet: list[list[float]] = []
        stance: list[bool] = []
        swing_s: list[float] = []
        probe: list[int] = []  # legs to check against the ground under them
        touchdown, plans = self._touchdown, self._plans
        carried: list[int] = []  # legs fixed on the ground horizontally: moved with it
        for i, (x, y, z) in enumerate(self._feet):
            plan = plans[i]
            if self._stance[i]:
                # Stance (or landed early): the foot is fixed on the ground, so in the walking
                # frame it moves opposite the body: p <- Rz(-θ)·(p - d).
                x, y = ground_xy[i]
                feet.append([x, y, z])
                stance.append(True)
                swing_s.append(0.0)
                carried.append(i)
                continue
            assert plan is not None  # a leg in the air has a plan (made at lift-off)
            if not in_swing[i]:
                # Swing time is over and the foot is in the air (a hollow): go down, at rest
                # relative to the ground horizontally.
                x, y = ground_xy[i]
                feet.append([x, y, z - c.touchdown_speed_mps * dt])
                stance.append(False)
                swing_s.append(1.0)
                probe.append(i)
                carried.append(i)
                continue
            # Swing: cover the cycloid's share of the remaining way to touch-down.
            u = u_all[i]
            s_new, lift_u = cycloid(u), lift(u, 1.0)
            s_prev = 0.0 if i in lifting else self._swing_s[i]
            frac = (s_new - s_prev) / (1.0 - s_prev) if s_prev < 1.0 else 1.0
            # The lift-off point is a point of the ground: it moves in the walking frame as
            # a stance foot does, so a shortened step (k < 1) ends between it and the
            # nominal touch-down, and k = 0 puts the foot back where it stood.
            plan.lx, plan.ly = ground_xy[i]
            tdx, tdy, _ = touchdown[i]
            tx, ty = plan.lx + plan.k * (tdx - plan.lx), plan.ly + plan.k * (tdy - plan.ly)
            sx, sy = (tx - x) * frac, (ty - y) * frac
            norm = math.hypot(sx, sy)
            if norm > cap:
                sx, sy = sx * cap / norm, sy * cap / norm
            # The profile's height, approached at most at the profile's own top speed (a
            # foot held out of reach for a while catches up smoothly, never jumps).
            dz = plan.z0 + (plan.z1 - plan.z0) * s_new + plan.apex * lift_u - z
            dz_max = plan.vz_max * dt
            feet.append([x + sx, y + sy, z + min(max(dz, -dz_max), dz_max)])
            stance.append(False)
            swing_s.append(s_new)
            if u > 0.5:
                probe.append(i)
        feet_walk = np.array(feet)
        # The ground under every foot (walking frame): for touch-down and for levelling.
        if ground is None:
            under = [flat] * 6
        else:
            under = self._ground_in_walk(ground, np.ascontiguousarray(feet_walk[:, :2]))
        for i in probe:
            # Touch-down: a descending foot at or below the ground under it lands there.
            plan = plans[i]
            assert plan is not None
            if feet[i][2] <= under[i] or feet[i][2] <= plan.floor:
                feet_walk[i, 2] = max(under[i], plan.floor)
                stance[i] = True
                plans[i] = None
        self._swing_phase = in_swing
        self._under = under

        down = np.array(stance)
        self._stance = stance
        prev_pose = self._pose
        goal = self._pose_goal(target.pose, feet_walk, under)
        rates = (c.max_height_rate_mps * dt,) + (c.max_attitude_rate_radps * dt,) * 3
        pose = tuple([_toward(a, b, m) for a, b, m in zip(prev_pose, goal, rates, strict=True)])
        margin = math.nan
        if pose != prev_pose:  # a new pose: only with a margin
            margin = float(self._margin(pose, down, feet_walk))
            if margin <= 0.0:
                pose = prev_pose  # no margin there: keep the last safe pose
                margin = float(self._margin(pose, down, feet_walk))
        pose_arr = np.array(pose)
        body, joints, ok = self._solve(feet_walk, pose_arr)
        clipped = target.scale < 1.0 or target.pose_scale < 1.0 or self._step_clipped
        if not ok.all():  # some foot out of reach (rare): a stall, or a foot held
            if any(not ok[i] for i in carried):
                # A foot on the ground would leave its reach (a shortened step's stance runs
                # past the stroke's end): the body cannot go on, so it stalls for this tick.
                # Holding that foot in the walking frame while the body moved would slide it
                # over the ground; with the body still, every foot on the ground stays where
                # it was (each lift-off point too), and the twist starts again from rest.
                prev = self._feet
                for i in carried:
                    feet_walk[i, 0], feet_walk[i, 1] = prev[i][0], prev[i][1]
                for plan in plans:
                    if plan is not None:
                        plan.lx, plan.ly = to_world_xy(plan.lx, plan.ly, moved)
                self._twist = (0.0, 0.0, 0.0)
                body, joints, ok = self._solve(feet_walk, pose_arr)
                clipped = True
            if not ok.all():
                # A transient would take a foot out of reach: hold it where it was on the
                # previous tick (which was reachable). Holding never jumps.
                held = ~ok
                feet_walk[held] = np.array(self._feet)[held]
                body, joints, ok = self._solve(feet_walk, pose_arr)
                if not ok.all():  # the pose offset moved too: hold it as well
                    pose_arr = np.array(prev_pose)
                    body, joints, ok = self._solve(feet_walk, pose_arr)
                clipped = True
        self._feet = feet_walk.tolist()
        self._swing_s = swing_s
        self._pose = tuple(pose_arr.tolist())
        return GaitOutput(
            feet=body,
            stance=down,
            phase=self.phase,
            swing_progress=np.array([0.0 if d else u for d, u in zip(stance, u_all, strict=True)]),
            twist=np.array(self._twist),
            pose_offset=pose_arr,
            command_scale=target.scale,
            clipped=clipped,
            joints=joints,
            margin_m=margin,
        )

    def _holds_without(self, lifting: list[int], in_swing: list[bool]) -> bool:
        """True when the feet on the ground without ``lifting`` hold the body: a positive
        stability margin (:meth:`_margin`, the applied pose) of the other legs that are
        down or landing: in stance on the ground under them (within
        :data:`LANDING_TOLERANCE_M`, walking frame z, the ground as at the last tick), or
        in the stance phase with the foot within that of its planned landing height (a
        swing ending on time is a tick from touch-down). Not down: a foot held in the air
        past its swing (out of reach), or planted over a hole deeper than it looks
        (:data:`MAX_TOUCHDOWN_DEPTH`); lifting the other tripod then would tip the body
        onto its swinging feet."""
        down = np.zeros(6, dtype=bool)
        tol, feet, under = LANDING_TOLERANCE_M, self._feet, self._under
        for i in range(6):
            if i in lifting:
                continue
            plan = self._plans[i]
            if self._stance[i]:
                down[i] = feet[i][2] - under[i] <= tol
            else:
                down[i] = not in_swing[i] and plan is not None and feet[i][2] - plan.z1 <= tol
        if down.sum() < 3:
            return False
        return float(self._margin(self._pose, down, np.array(self._feet))) > 0.0

    def _plan_swings(
        self,
        legs: list[int],
        ground: Ground | None,
        foothold_ok: Foothold | None,
        h: float,
        t_left: list[float],
    ) -> None:
        """Plan the swings of ``legs``, which lift off now (see the module docstring)."""
        for i in legs:
            x, y, z = self._feet[i]
            self._plans[i] = _Swing(z, z, h, x, y, 1.0, z - MAX_TOUCHDOWN_DEPTH * h)
            self._stance[i] = False
        if foothold_ok is not None:
            self._shorten_steps(legs, foothold_ok, t_left)
        if ground is not None:
            where = self._seen_now([[self._swing_target(i)] for i in legs], t_left)
            for i, z1 in zip(legs, self._ground_in_walk(ground, where), strict=True):
                plan = self._plans[i]
                assert plan is not None
                plan.z1 = z1
                plan.apex = h + 0.5 * abs(z1 - plan.z0)
                plan.floor = z1 - MAX_TOUCHDOWN_DEPTH * h
        for i in legs:  # the plans are made: their top vertical speed, once a swing
            plan = self._plans[i]
            assert plan is not None
            plan.vz_max = self._vertical_speed(plan)

    def _seen_now(
        self, points: FloatArray | list[list[tuple[float, float]]], t_left: list[float]
    ) -> FloatArray:
        """Where the ground points under walking-frame ``points[j]`` (xy, m) of ``t_left[j]``
        seconds from now are now, the body going on at the applied twist: what to ask
        ``ground`` and ``foothold_ok`` about a touch-down point. Every leg j at once
        (:func:`~hexakit.gait.command.ground_motion_inverse` of each, as one
        :func:`~hexakit.planar.to_world`); the points come back as one ``(k, 2)`` array."""
        moves = np.array([twist_displacement(*self._twist, t) for t in t_left])  # (legs, 3)
        return to_world(np.array(points), moves[:, None, :]).reshape(-1, 2)

    def _swing_target(self, i: int) -> tuple[float, float]:
        """Where leg i's swing goes (walking frame xy): its step, shortened by the plan."""
        plan = self._plans[i]
        assert plan is not None
        tx, ty, _ = self._touchdown[i]
        return plan.lx + plan.k * (tx - plan.lx), plan.ly + plan.k * (ty - plan.ly)

    def _shorten_steps(self, legs: list[int], foothold_ok: Foothold, t_left: list[float]) -> None:
        """Shorten the steps of ``legs`` whose touch-down point is not a foothold."""
        fractions = (1.0, *STEP_SHORTENING)
        # A foot may touch down a little short of its target (early, within the contact
        # tolerance, where the swing moves slowest): each candidate is checked at the
        # target and at points up to FOOTHOLD_SHORT_M back along the step.
        backs = _FOOTHOLD_BACKS
        rows = []  # per leg: lift-off point (lx, ly), step (dx, dy), its direction (ux, uy)
        for i in legs:
            plan = self._plans[i]
            assert plan is not None
            tx, ty, _ = self._touchdown[i]
            dx, dy = tx - plan.lx, ty - plan.ly
            length = math.hypot(dx, dy)
            ux, uy = (dx / length, dy / length) if length > 1e-9 else (0.0, 0.0)
            rows.append((plan.lx, plan.ly, dx, dy, ux, uy))
        # The candidate points lift-off + k·step − b·direction of every leg (axis 0),
        # fraction k (axis 1) and back b (axis 2), computed as one array each for x and y:
        # the same operations as point by point, without a list of tuples to convert.
        lx, ly, dx, dy, ux, uy = np.array(rows).T[:, :, None, None]
        k, b = _FRACTIONS[:, None], _BACKS[None, :]
        grid = np.empty((len(legs), len(fractions), len(backs), 2))
        grid[..., 0] = lx + k * dx - b * ux
        grid[..., 1] = ly + k * dy - b * uy
        pts = grid.reshape(len(legs), -1, 2)  # (legs, fractions × backs, 2)
        ok = np.asarray(foothold_ok(self._seen_now(pts, t_left)), dtype=bool).reshape(-1)
        m = len(fractions) * len(backs)
        if ok.shape != (len(legs) * m,):
            raise GaitError(
                "GaitGenerator: foothold_ok(xy) must give one True/False per point, "
                f"got shape {ok.shape} for {len(legs) * m} points"
            )
        ok_list, nb = ok.tolist(), len(backs)
        for j, i in enumerate(legs):
            row = ok_list[j * m : (j + 1) * m]  # nb points per fraction, fraction by fraction
            plan = self._plans[i]
            assert plan is not None
            # The longest step whose every point is a foothold; none: back where it stood.
            plan.k = next(
                (k for n, k in enumerate(fractions) if all(row[n * nb : (n + 1) * nb])), 0.0
            )

    def _solve(
        self, feet_walk: FloatArray, pose: FloatArray
    ) -> tuple[FloatArray, FloatArray, BoolArray]:
        """Body-frame feet, their joint angles, and which are reachable with margins."""
        body = feet_walk if not pose.any() else self._to_body(feet_walk, pose)
        joints, ok = robot_ik_reach(
            body,
            self.geometry,
            reach_margin_m=self._reach_margin_m,
            check_limits=True,
            limit_margin_rad=self.config.limit_margin_rad,
        )
        if not ok.all():  # a leg out of its reach (not only past a limit): the neutral joints
            out = ~robot_ik_reach(body, self.geometry, reach_margin_m=self._reach_margin_m)[1]
            joints[out] = self._neutral_q[out]
        return body, joints, ok


def _check_callable(f: object, name: str, where: str) -> None:
    if f is not None and not callable(f):
        raise GaitError(f"{where}: {name} must be a callable or None, got {f!r}")


def _toward(current: float, target: float, max_step: float) -> float:
    """``current`` moved toward ``target`` by at most ``max_step``."""
    return float(current + min(max(target - current, -max_step), max_step))
