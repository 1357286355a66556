"""The gait generator: phase clock + motion command → foot targets in the body frame.

This is the "gait" box of the control loop (``shared/design.md``)::

    MotionCommand ──► GaitGenerator.step(dt, command, ground, foothold_ok)
                          ──► GaitOutput.feet (6, 3), body frame ──► kinematics.robot_ik → joints

The generator only sequences the gait's layers, each a module of functions on arrays
with a leading robot axis:

=================================  ===========================================
:mod:`hexakit.gait.swing`          swing paths (cycloid, lift) and touch-down
:mod:`hexakit.gait.footholds`      footholds (shortened steps) and feasibility
:mod:`hexakit.gait.levelling`      body height and attitude over the ground, margin
this module                        the phase clock, lift-off, stance, the reach guard
=================================  ===========================================

**One robot or many.** ``GaitGenerator(geometry, config)`` is one robot: its outputs
are ``(6, 3)``, its ``ground`` and ``foothold_ok`` take ``(k, 2)`` points.
``GaitGenerator(geometry, config, robots=N)`` is N robots stepped together: every state
is an ``(N, 6)`` or ``(N, 6, 3)`` array, ``step`` takes one command or N, the outputs
have a leading robot axis, and ``ground``/``foothold_ok`` are asked about the points of
several robots at once (:data:`~hexakit.gait.footholds.BatchQuery`). One robot is N = 1
of the same code, and a leg's branch (lifting, swinging, in a hollow, out of reach) is
a mask, so each robot's numbers are exactly those it gets alone (tested).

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

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hexakit.gait.command import MotionCommand, twist_displacement
from hexakit.gait.config import GaitConfig
from hexakit.gait.footholds import (
    FOOTHOLD_SAMPLES,
    FOOTHOLD_SHORT_M,
    STEP_SHORTENING,
    BatchQuery,
    Feasibility,
    Target,
    seen_now,
    step_fractions,
)
from hexakit.gait.levelling import pose_goal, pose_margin, toward
from hexakit.gait.swing import (
    LANDING_TOLERANCE_M,
    MAX_TOUCHDOWN_DEPTH,
    Swings,
    cycloid,
    lift,
    swing_feet,
    swing_target,
    touching_down,
    vertical_speed,
)
from hexakit.gait.tables import GaitError
from hexakit.geometry import HexapodGeometry
from hexakit.kinematics.body import robot_ik_reach
from hexakit.planar import to_body, to_world

__all__ = [
    "FOOTHOLD_SAMPLES",
    "FOOTHOLD_SHORT_M",
    "LANDING_TOLERANCE_M",
    "MAX_TOUCHDOWN_DEPTH",
    "STEP_SHORTENING",
    "Foothold",
    "GaitConfig",
    "GaitGenerator",
    "GaitOutput",
    "Ground",
    "cycloid",
    "lift",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]
Ground = Callable[[FloatArray], FloatArray]
"""``ground(xy) -> z`` (one robot): (k, 2) walking-frame xy (m) → (k,) the ground's
height, m, world z. For N robots: ``ground(rows, xy)``, a
:data:`~hexakit.gait.footholds.BatchQuery`."""
Foothold = Callable[[FloatArray], BoolArray]
"""``foothold_ok(xy) -> ok`` (one robot): (k, 2) walking-frame xy (m) → (k,) True where a
foot may stand. For N robots: ``foothold_ok(rows, xy)``, a
:data:`~hexakit.gait.footholds.BatchQuery`."""


class GaitOutput(NamedTuple):
    """What the gait generator gives for one tick (a leading robot axis for N robots)."""

    feet: FloatArray
    """(6, 3) foot targets, metres, body frame (pose offsets applied): the input of IK."""
    stance: BoolArray
    """(6,) True for legs on the ground."""
    phase: Any
    """Gait cycle phase φ in [0, 1): a float (one robot) or (N,)."""
    swing_progress: FloatArray
    """(6,) progress u in [0, 1) of each swinging leg (0 for stance legs)."""
    twist: FloatArray
    """(3,) the applied (vx, vy, wz) of the walking frame, m/s, m/s, rad/s."""
    pose_offset: FloatArray
    """(4,) the applied (height, roll, pitch, yaw) offsets of the body, m and rad."""
    command_scale: Any
    """Factor (0...1] applied to the command's velocity so that every foot stays reachable."""
    clipped: Any
    """True when the command (velocity or pose) was scaled down or a target was held."""
    joints: FloatArray
    """(6, 3) joint angles (coxa, femur, tibia), radians: the knee-up IK of ``feet``, within
    the joint limits. The gait solves it to guard the reach; callers may use it as is."""
    margin_m: Any = math.nan
    """Stability margin of the applied pose, m: the stance feet's polygon and the centre of
    mass, projected along gravity. Checked when the pose changes (then > 0, or the last
    safe pose is kept); NaN on ticks where the pose stayed as it was."""


def _rest_target(step_height_m: float) -> Target:
    """The target of a robot standing still (no command yet)."""
    return Target(
        MotionCommand(), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), 1.0, 1.0, step_height_m, False
    )


# A note on speed: a guard ``if np.count_nonzero(mask):`` reads as ``if mask.any():`` and
# costs a quarter of it on six legs; the tick is mostly such small operations.


class GaitGenerator:
    """A stateful gait: the phase clock and where every foot is, for one robot or N.

    Parameters
    ----------
    geometry : HexapodGeometry
    config : GaitConfig, optional
    robots : int, optional
        None (the default): one robot, with outputs of shape ``(6, 3)``. N: N robots
        stepped together, every output with a leading robot axis.

    Examples
    --------
    >>> from hexakit.geometry import phantomx
    >>> gait = GaitGenerator(phantomx())
    >>> out = gait.step(0.01, MotionCommand.forward(0.1))
    >>> out.feet.shape, out.stance.tolist()
    ((6, 3), [True, False, True, False, True, False])
    >>> many = GaitGenerator(phantomx(), robots=4)
    >>> many.step(0.01, MotionCommand.forward(0.1)).feet.shape
    (4, 6, 3)
    """

    def __init__(
        self, geometry: HexapodGeometry, config: GaitConfig | None = None, robots: int | None = None
    ) -> None:
        if robots is not None and (
            isinstance(robots, bool) or not isinstance(robots, int) or robots < 1
        ):
            raise GaitError(
                f"GaitGenerator: robots must be None or a whole number >= 1, got {robots!r}"
            )
        self.geometry = geometry
        self.config = GaitConfig() if config is None else config
        if not isinstance(self.config, GaitConfig):
            raise GaitError(
                f"GaitGenerator: config must be a GaitConfig, got {type(self.config).__name__}"
            )
        self.robots = robots
        self.feasibility = Feasibility(geometry, self.config)
        """The reach checks of new commands (shared answers: see :class:`Feasibility`)."""
        self._neutral = self.feasibility.neutral
        self._ground_z = self.feasibility.ground_z
        # The joints a leg is given when its target is out of its (narrowed) reach.
        self._neutral_q = robot_ik_reach(self._neutral, geometry)[0]
        self._offsets = np.array(self.config.table.offsets)  # each leg's phase offset
        self._rates_dt = math.nan
        self._rates_of_dt = (np.zeros(3), np.zeros(4))
        self.reset()

    # ----------------------------------------------------------------- state
    @property
    def size(self) -> int:
        """How many robots are stepped (1 for one robot)."""
        return len(self._phase)

    def reset(self, phase: float = 0.0, ground: Ground | BatchQuery | None = None) -> None:
        """Stand in the neutral stance at cycle phase ``phase``, at rest.

        With ``ground`` (see :meth:`step`) the feet stand on it, and the body at its
        height over it, levelled: the pose the gait would settle to.
        """
        _check_callable(ground, "ground", "GaitGenerator.reset")
        n = 1 if self.robots is None else self.robots
        c = self.config
        self._phase = np.full(n, float(phase) % 1.0)
        feet = np.array(np.broadcast_to(self._neutral, (n, 6, 3)))  # walking frame, metres
        if ground is not None:
            feet[..., 2] = self._ground_walk(ground, np.arange(n), feet[..., :2])
        self._feet = feet
        self._stance = np.ones((n, 6), dtype=bool)  # on the ground (the gait's view)
        self._swing_phase = np.zeros(
            (n, 6), dtype=bool
        )  # a leg in swing at the first tick lifts off
        self._swing_s = np.zeros((n, 6))  # cycloid profile value reached in swing
        self._swings = Swings.none(n)
        self._twist = np.zeros((n, 3))
        self._targets = [_rest_target(c.step_height_m)] * n
        self._target_twist = np.zeros((n, 3))
        self._target_pose = np.zeros((n, 4))
        self._scale = np.ones(n)
        self._pose_scale = np.ones(n)
        self._step_height = np.full(n, c.step_height_m)
        self._step_clipped = np.zeros(n, dtype=bool)
        self._pose = pose_goal(
            np.zeros((n, 4)), feet, feet[..., 2], self._ground_z, c.max_level_rad
        )
        self._touchdown = np.array(np.broadcast_to(self._neutral, (n, 6, 3)))
        self._touchdown_twist = np.zeros((n, 3))
        self._under = feet[..., 2].copy()  # the ground under each foot

    _STATE = (
        "_phase",
        "_feet",
        "_stance",
        "_swing_phase",
        "_swing_s",
        "_twist",
        "_target_twist",
        "_target_pose",
        "_scale",
        "_pose_scale",
        "_step_height",
        "_step_clipped",
        "_pose",
        "_touchdown",
        "_touchdown_twist",
        "_under",
    )
    """The per-robot state arrays, each with a leading robot axis (and the swing plans,
    :class:`~hexakit.gait.swing.Swings`, and the targets, one per robot)."""

    def keep(self, rows: Sequence[int] | IntArray) -> None:
        """Keep only the robots ``rows`` (indices, in the order given): a batch whose
        finished runs drop out."""
        if self.robots is None:
            raise GaitError("GaitGenerator.keep: a one-robot gait has no robots to drop")
        r = np.asarray(rows, dtype=np.intp)
        for name in self._STATE:
            setattr(self, name, getattr(self, name)[r])
        self._swings = self._swings.rows(r)
        self._targets = [self._targets[i] for i in r.tolist()]
        self.robots = len(r)

    @classmethod
    def stacked(cls, gaits: Sequence[GaitGenerator]) -> GaitGenerator:
        """One gait of N robots made of N gaits (of one robot or more each, one geometry
        and one config), each robot where its gait left it. The gaits given are not
        changed; the new one shares the first's kept answers (:class:`Feasibility`)."""
        if not gaits:
            raise GaitError("GaitGenerator.stacked: no gaits to stack")
        first = gaits[0]
        for g in gaits[1:]:
            if g.geometry != first.geometry or g.config != first.config:
                raise GaitError(
                    "GaitGenerator.stacked: the gaits must share one geometry and one config"
                )
        many = cls(first.geometry, first.config, robots=sum(g.size for g in gaits))
        many.feasibility = first.feasibility
        for name in cls._STATE:
            setattr(many, name, np.concatenate([getattr(g, name) for g in gaits]))
        many._swings = Swings(
            *(
                np.concatenate([getattr(g._swings, f.name) for g in gaits])
                for f in dataclasses.fields(Swings)
            )
        )
        many._targets = [t for g in gaits for t in g._targets]
        return many

    def _one(self, a: Any) -> Any:
        """``a`` as the caller sees it: the only row for one robot, all rows for many."""
        return a[0] if self.robots is None else a

    @property
    def phase(self) -> Any:
        """The gait cycle phase φ in [0, 1): a float (one robot) or (N,)."""
        return float(self._phase[0]) if self.robots is None else self._phase.copy()

    @phase.setter
    def phase(self, value: Any) -> None:
        self._phase = np.broadcast_to(
            np.asarray(value, dtype=np.float64) % 1.0, (self.size,)
        ).copy()

    def __repr__(self) -> str:
        robots = "" if self.robots is None else f", robots={self.robots}"
        return f"GaitGenerator({self.geometry!r}, {self.config!r}{robots})"

    @property
    def feet_walking_frame(self) -> FloatArray:
        """Current feet ``(6, 3)`` (or ``(N, 6, 3)``) in the walking frame (no pose
        offsets), metres."""
        return np.array(self._one(self._feet))

    @property
    def max_foot_speed(self) -> Any:
        """An upper bound on any foot target's speed in the body frame, m/s (a float, or
        (N,) for N robots).

        Swing: the horizontal cap, the cycloid's peak lift speed π·H / T_swing and the
        peak climb 2·|z₁ − z₀| / T_swing of the swinging feet (H = h on flat ground), or
        the touch-down speed. Stance: the fastest feasible twist at the farthest foot. Pose
        slewing: the height rate and the attitude rate at the farthest foot.
        """
        c, sw = self.config, self._swings
        r = float(np.max(np.linalg.norm(self._neutral, axis=-1))) + 0.1
        apex = np.maximum(self._step_height, np.where(sw.planned, sw.apex, -np.inf).max(axis=-1))
        climb = np.where(sw.planned, np.abs(sw.z1 - sw.z0), 0.0).max(axis=-1)
        vertical = np.maximum((np.pi * apex + 2.0 * climb) / c.swing_time_s, c.touchdown_speed_mps)
        swing = np.hypot(c.max_swing_speed_mps, vertical)
        v_max = np.abs(self._target_twist[:, :2]).max(axis=-1) * math.sqrt(2)
        stance = v_max + np.abs(self._target_twist[:, 2]) * r
        pose = c.max_height_rate_mps + math.sqrt(3) * c.max_attitude_rate_radps * r
        speed = np.maximum(swing, stance) + pose
        return float(speed[0]) if self.robots is None else speed

    def command_scale(self, command: MotionCommand) -> float:
        """The largest k in [0, 1] such that k × ``command`` is walkable (to 1%).

        Walkable: the whole stroke and swing stay within reach and the joint limits
        (the check the gait applies to every new command, which it scales down to k).
        ``command_scale(MotionCommand.forward(v)) * v`` is the fastest forward walk.
        """
        return self.feasibility.command_scale(command)

    # ----------------------------------------------------- the ground's answers
    def _batch(self, f: Any, what: str) -> BatchQuery | None:
        """``ground`` or ``foothold_ok`` as a question about several robots' points."""
        if f is None or self.robots is not None:
            return f  # type: ignore[no-any-return]

        def one(rows: IntArray, xy: FloatArray) -> NDArray[np.generic]:
            flat = xy.reshape(-1, 2)
            answer = np.asarray(f(flat)).reshape(-1)  # (k, 1) is one answer per point too
            if answer.shape != (len(flat),):
                kind = "one finite height (m)" if what == "ground" else "one True/False"
                raise GaitError(
                    f"GaitGenerator: {what}(xy) must give {kind} per point, "
                    f"got shape {answer.shape} for {len(flat)} points"
                )
            return answer.reshape(xy.shape[:-1])

        return one

    def _ground_walk(self, ground: Any, rows: IntArray, xy: FloatArray) -> FloatArray:
        """The ground's height under walking-frame points ``xy`` ``(m, k, 2)`` of robots
        ``rows``, in the walking frame (``(m, k)``, m)."""
        query = self._batch(ground, "ground")
        assert query is not None
        z = np.asarray(query(rows, xy), dtype=np.float64)
        if z.shape != xy.shape[:-1] or not np.isfinite(z).all():
            raise GaitError(
                f"GaitGenerator: ground(xy) must give one finite height (m) per point, got {z!r}"
            )
        return np.asarray(z - self.geometry.standing_height)

    # ------------------------------------------------------------------ tick
    def step(
        self,
        dt: float,
        command: MotionCommand | Sequence[MotionCommand],
        ground: Ground | BatchQuery | None = None,
        foothold_ok: Foothold | BatchQuery | None = None,
    ) -> GaitOutput:
        """Advance the gait by ``dt`` seconds under ``command``; return the foot targets.

        Parameters
        ----------
        dt : float, s
        command : MotionCommand, or one per robot
        ground : callable, optional
            One robot: ``ground(xy) -> z``, (k, 2) walking-frame xy (m) → (k,) the
            ground's height, m, world z. N robots: ``ground(rows, xy)``, ``rows`` (m,)
            robot indices and ``xy`` (m, k, 2) → (m, k). Default: flat ground at z = 0.
        foothold_ok : callable, optional
            ``foothold_ok(xy) -> ok`` (N robots: ``foothold_ok(rows, xy)``), True where a
            foot may stand (not in an obstacle). Default: everywhere.
        """
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            dt = math.nan
        if not (math.isfinite(dt) and dt > 0):
            raise GaitError(
                f"GaitGenerator.step: dt must be a positive number of seconds, got {dt!r}"
            )
        n = self.size
        if isinstance(command, MotionCommand):
            commands = [command] * n
        else:
            commands = list(command) if isinstance(command, list | tuple) else []
            if len(commands) != n or not all(isinstance(c, MotionCommand) for c in commands):
                allowed = "a MotionCommand" + ("" if self.robots is None else f" or {n} of them")
                raise GaitError(f"GaitGenerator.step: command must be {allowed}, got {command!r}")
        _check_callable(ground, "ground", "GaitGenerator.step")
        _check_callable(foothold_ok, "foothold_ok", "GaitGenerator.step")
        c = self.config
        G, F = ground, self._batch(foothold_ok, "foothold_ok")
        for r, cm in enumerate(commands):  # a new command (the same object is the same command)
            last = self._targets[r]
            if cm is not last.command and cm != last.command:
                self._set_target(r, self.feasibility.target(cm, last))

        # Slew the applied twist toward the (feasible) target.
        twist_rates, pose_rates = self._rates(dt)
        twist = toward(self._twist, self._target_twist, twist_rates)
        self._twist = twist
        retarget = (twist != self._touchdown_twist).any(axis=-1)
        retargeted = np.count_nonzero(retarget) > 0
        if retargeted:
            # The touch-down points: the neutral feet where the stance flow was half a
            # stance earlier.
            t = twist[retarget]
            moves = twist_displacement(t[:, 0], t[:, 1], t[:, 2], 0.5 * c.stance_time_s)
            self._touchdown[retarget, :, :2] = to_world(self._neutral[:, :2], moves[:, None, :])
            self._touchdown_twist[retarget] = t

        # The phase clock: leg i's own phase ψᵢ = (φ − offsetᵢ) mod 1; swing for ψ ≥ duty.
        self._phase = (self._phase + dt / c.cycle_time_s) % 1.0
        duty = c.table.duty
        psi = (self._phase[:, None] - self._offsets) % 1.0
        in_swing = psi >= duty
        u_all = np.where(in_swing, (psi - duty) / (1.0 - duty), 0.0)  # swing progress u

        # Lift-off: plan the swing (landing height, apex, foothold) of the legs starting one.
        lifting = in_swing & ~self._swing_phase
        starting = lifting.any(axis=-1)
        if np.count_nonzero(starting):
            # The feet left on the ground would not hold the body (a foot of the landing
            # set still in the air): these legs wait on the ground, and try again next tick.
            wait = starting & ~self._holds_without(lifting, in_swing)
            waiting = lifting & wait[:, None]
            in_swing &= ~waiting
            u_all = np.where(waiting, 0.0, u_all)
            lifting &= ~waiting
        lifts = lifting.any(axis=-1)
        any_lifts = np.count_nonzero(lifts) > 0
        if any_lifts or (F is not None and retargeted):
            t_left = (1.0 - u_all) * c.swing_time_s  # (N, 6) s to touch-down
            if any_lifts:
                self._plan_swings(lifting, G, F, t_left)
            if F is not None and retargeted:  # a changed target: the steps under way again
                swinging = in_swing & ~self._stance & (retarget & ~lifts)[:, None]
                if np.count_nonzero(swinging):
                    self._shorten_steps(swinging, F, t_left)

        # A point of the ground moves in the walking frame opposite the body: it is at
        # to_body(p, d) after the body's displacement d. Each leg has one point of the
        # ground to move so: its foot on the ground (or in a hollow), or its swing's
        # lift-off point.
        moved = self._displacement(twist, dt)  # (N, 3)
        sw, feet = self._swings, self._feet
        stance = self._stance
        air = ~stance & in_swing  # swinging
        hollow = ~stance & ~in_swing  # swing time over, the foot still in the air
        air3 = air[..., None]
        points = np.where(air3, sw.lift_xy, feet[..., :2])
        # (One robot turns its six points by one angle: rotate's float path, the same bits.)
        ground_xy = to_body(points, moved[0] if n == 1 else moved[:, None, :])  # (N, 6, 2)

        # Stance (or landed early): the foot is fixed on the ground, p <- Rz(-θ)·(p - d).
        # A hollow: go down, at rest relative to the ground horizontally.
        new = feet.copy()
        carried = stance | hollow  # fixed on the ground horizontally: moved with it
        new[..., :2] = np.where(carried[..., None], ground_xy, feet[..., :2])
        if np.count_nonzero(hollow):
            new[..., 2] = np.where(hollow, feet[..., 2] - c.touchdown_speed_mps * dt, feet[..., 2])
        swing_s = np.where(hollow, 1.0, 0.0)
        # Swing: the lift-off point moves as a stance foot does (a shortened step ends
        # between it and the nominal touch-down; k = 0 puts the foot back where it stood).
        sw.lift_xy = np.where(air3, ground_xy, sw.lift_xy)
        s_prev = np.where(lifting, 0.0, self._swing_s) if any_lifts else self._swing_s
        swung, s_new = swing_feet(
            feet, sw, self._touchdown, u_all, s_prev, c.max_swing_speed_mps * dt, dt
        )
        new = np.where(air3, swung, new)
        swing_s = np.where(air, s_new, swing_s)
        probe = hollow | (air & (u_all > 0.5))  # legs to check against the ground under them

        # The ground under every foot (walking frame): for touch-down and for levelling.
        if G is None:
            under = np.full((n, 6), self._ground_z)
        else:
            under = self._ground_walk(G, np.arange(n), new[..., :2])
        # Touch-down: a descending foot at or below the ground under it lands there.
        land = probe & touching_down(new[..., 2], under, sw)
        new[..., 2] = np.where(land, np.maximum(under, sw.floor), new[..., 2])
        down = stance | land
        sw.planned &= ~land
        self._swing_phase = in_swing
        self._under = under
        self._stance = down

        # Levelling: slew toward the pose over the local ground; a new pose only with a
        # positive margin (else the last safe one is kept).
        prev_pose = self._pose
        goal = pose_goal(self._target_pose, new, under, self._ground_z, c.max_level_rad)
        pose = toward(prev_pose, goal, pose_rates)
        margin = np.full(n, math.nan)
        changed = (pose != prev_pose).any(axis=-1)
        if np.count_nonzero(changed):
            com = self.feasibility.com
            m = pose_margin(pose[changed], down[changed], new[changed], com)
            unsafe = m <= 0.0
            if np.count_nonzero(unsafe):
                rows = np.flatnonzero(changed)[unsafe]
                pose[rows] = prev_pose[rows]
                m[unsafe] = pose_margin(pose[rows], down[rows], new[rows], com)
            margin[changed] = m

        # The reach guard: IK of every foot; a foot out of reach (rare) stalls the body
        # or is held.
        body, joints, ok = self._solve(new, pose)
        clipped = (self._scale < 1.0) | (self._pose_scale < 1.0) | self._step_clipped
        bad = ~ok.all(axis=-1)
        if np.count_nonzero(bad):
            # A foot on the ground would leave its reach (a shortened step's stance runs
            # past the stroke's end): the body cannot go on, so it stalls for this tick.
            # Holding that foot in the walking frame while the body moved would slide it
            # over the ground; with the body still, every foot on the ground stays where
            # it was (each lift-off point too), and the twist starts again from rest.
            stall = bad & (~ok & carried).any(axis=-1)
            if np.count_nonzero(stall):
                back = stall[:, None] & carried
                new[..., :2] = np.where(back[..., None], feet[..., :2], new[..., :2])
                s = np.flatnonzero(stall)
                lxy = to_world(sw.lift_xy[s], moved[s, None, :])
                sw.lift_xy[s] = np.where(sw.planned[s, :, None], lxy, sw.lift_xy[s])
                self._twist[s] = 0.0
                body[s], joints[s], ok[s] = self._solve(new[s], pose[s])
                clipped |= stall
            still = ~ok.all(axis=-1)
            if np.count_nonzero(still):
                # A transient would take a foot out of reach: hold it where it was on the
                # previous tick (which was reachable). Holding never jumps.
                s = np.flatnonzero(still)
                held = ~ok[s]
                new[s] = np.where(held[..., None], feet[s], new[s])
                body[s], joints[s], ok[s] = self._solve(new[s], pose[s])
                again = s[~ok[s].all(axis=-1)]
                if len(again):  # the pose offset moved too: hold it as well
                    pose[again] = prev_pose[again]
                    body[again], joints[again], ok[again] = self._solve(new[again], pose[again])
                clipped |= still
        self._feet = new
        self._swing_s = swing_s
        self._pose = pose
        one = self._one
        return GaitOutput(
            feet=one(body),
            stance=one(down.copy()),
            phase=self.phase,
            swing_progress=one(np.where(down, 0.0, u_all)),
            twist=one(self._twist.copy()),
            pose_offset=one(pose.copy()),
            command_scale=float(self._scale[0]) if self.robots is None else self._scale.copy(),
            clipped=bool(clipped[0]) if self.robots is None else clipped,
            joints=one(joints),
            margin_m=float(margin[0]) if self.robots is None else margin,
        )

    @staticmethod
    def _displacement(twist: FloatArray, dt: float) -> FloatArray:
        """Where each robot's body goes in ``dt`` s at its ``twist`` (N, 3):
        :func:`~hexakit.gait.command.twist_displacement`, (N, 3). One robot takes its
        float form (the same operations, a tenth of the numpy calls' cost)."""
        if len(twist) == 1:
            vx, vy, wz = twist[0].tolist()
            return np.array([twist_displacement(vx, vy, wz, dt)])
        return twist_displacement(twist[:, 0], twist[:, 1], twist[:, 2], dt)

    def _rates(self, dt: float) -> tuple[FloatArray, FloatArray]:
        """The slew limits per tick of ``dt`` s: of the twist (vx, vy, wz) and of the pose
        (height, roll, pitch, yaw); kept for the last ``dt``."""
        if dt != self._rates_dt:
            c = self.config
            lin, ang = c.max_linear_accel_mps2 * dt, c.max_angular_accel_radps2 * dt
            self._rates_of_dt = (
                np.array([lin, lin, ang]),
                np.array([c.max_height_rate_mps * dt] + [c.max_attitude_rate_radps * dt] * 3),
            )
            self._rates_dt = dt
        return self._rates_of_dt

    def _set_target(self, r: int, target: Target) -> None:
        """Robot ``r`` walks ``target`` from now on."""
        self._targets[r] = target
        self._target_twist[r] = target.twist
        self._target_pose[r] = target.pose
        self._scale[r] = target.scale
        self._pose_scale[r] = target.pose_scale
        self._step_height[r] = target.step_height
        self._step_clipped[r] = target.step_clipped

    def _holds_without(self, lifting: BoolArray, in_swing: BoolArray) -> BoolArray:
        """(N,) True where the feet on the ground without ``lifting`` hold the body: a
        positive stability margin (the applied pose) of the other legs that are down or
        landing: in stance on the ground under them (within :data:`LANDING_TOLERANCE_M`,
        walking frame z, the ground as at the last tick), or in the stance phase with the
        foot within that of its planned landing height (a swing ending on time is a tick
        from touch-down). Not down: a foot held in the air past its swing (out of reach),
        or planted over a hole deeper than it looks (:data:`MAX_TOUCHDOWN_DEPTH`); lifting
        the other tripod then would tip the body onto its swinging feet."""
        tol, z, sw = LANDING_TOLERANCE_M, self._feet[..., 2], self._swings
        on_ground = self._stance & (z - self._under <= tol)
        landing = ~self._stance & ~in_swing & sw.planned & (z - sw.z1 <= tol)
        down = (on_ground | landing) & ~lifting
        holds: BoolArray = np.asarray(down.sum(axis=-1) >= 3)
        if np.count_nonzero(holds):
            r = np.flatnonzero(holds)
            margin = pose_margin(self._pose[r], down[r], self._feet[r], self.feasibility.com)
            holds[r] = margin > 0.0
        return holds

    def _plan_swings(
        self, lifting: BoolArray, ground: Any, foothold_ok: BatchQuery | None, t_left: FloatArray
    ) -> None:
        """Plan the swings of the legs ``lifting`` (N, 6), which lift off now (see the
        module docstring): from where the foot stands, its step shortened to a foothold,
        landing on the ground under the touch-down point."""
        sw, feet = self._swings, self._feet
        h = self._step_height[:, None]
        z = feet[..., 2]
        sw.planned |= lifting
        sw.z0 = np.where(lifting, z, sw.z0)
        sw.z1 = np.where(lifting, z, sw.z1)
        sw.apex = np.where(lifting, h, sw.apex)
        sw.lift_xy = np.where(lifting[..., None], feet[..., :2], sw.lift_xy)
        sw.k = np.where(lifting, 1.0, sw.k)
        sw.floor = np.where(lifting, z - MAX_TOUCHDOWN_DEPTH * h, sw.floor)
        self._stance = self._stance & ~lifting
        if foothold_ok is not None:
            self._shorten_steps(lifting, foothold_ok, t_left)
        r, leg = np.nonzero(lifting)
        if ground is not None:
            tx, ty = swing_target(sw, self._touchdown)
            where = seen_now(
                self._twist[r], np.stack([tx[r, leg], ty[r, leg]], -1)[:, None], t_left[r, leg]
            )
            z1 = self._ground_walk(ground, r, where)[:, 0]
            hr = self._step_height[r]
            sw.z1[r, leg] = z1
            sw.apex[r, leg] = hr + 0.5 * np.abs(z1 - sw.z0[r, leg])
            sw.floor[r, leg] = z1 - MAX_TOUCHDOWN_DEPTH * hr
        sw.vz_max[r, leg] = vertical_speed(
            sw.apex[r, leg], sw.z0[r, leg], sw.z1[r, leg], self.config.swing_time_s
        )

    def _shorten_steps(self, legs: BoolArray, foothold_ok: BatchQuery, t_left: FloatArray) -> None:
        """Shorten the steps of ``legs`` (N, 6) whose touch-down point is not a foothold."""
        r, leg = np.nonzero(legs)
        sw, td = self._swings, self._touchdown
        sw.k[r, leg] = step_fractions(
            sw.lx[r, leg],
            sw.ly[r, leg],
            td[r, leg, 0],
            td[r, leg, 1],
            self._twist[r],
            t_left[r, leg],
            r,
            foothold_ok,
        )

    def _solve(
        self, feet_walk: FloatArray, pose: FloatArray
    ) -> tuple[FloatArray, FloatArray, BoolArray]:
        """Body-frame feet, their joint angles, and which are reachable with margins
        (``(m, 6, 3)``, ``(m, 6, 3)``, ``(m, 6)`` for ``m`` robots)."""
        f = self.feasibility
        offset = pose.any(axis=-1)  # without a pose offset the walking frame is the body frame
        if not np.count_nonzero(offset):
            body = feet_walk.copy()
        elif np.count_nonzero(offset) == offset.size:
            body = f.to_body(feet_walk, pose)
        else:
            body = feet_walk.copy()
            body[offset] = f.to_body(feet_walk[offset], pose[offset])
        # (One robot is solved as (6, 3): numpy's per-call cost is less without the robot
        # axis, and the angles are the same, element by element.)
        feet = body[0] if len(body) == 1 else body
        joints, ok = robot_ik_reach(
            feet,
            self.geometry,
            reach_margin_m=f.reach_margin_m,
            check_limits=True,
            limit_margin_rad=self.config.limit_margin_rad,
        )
        if np.count_nonzero(ok) < ok.size:  # a leg out of its reach (not past a limit only)
            out = ~robot_ik_reach(feet, self.geometry, reach_margin_m=f.reach_margin_m)[1]
            joints = np.where(out[..., None], self._neutral_q, joints)  # the neutral joints
        return body, joints.reshape(body.shape), ok.reshape(body.shape[:-1])


def _check_callable(f: object, name: str, where: str) -> None:
    if f is not None and not callable(f):
        raise GaitError(f"{where}: {name} must be a callable or None, got {f!r}")
