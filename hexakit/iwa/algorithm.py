"""The extended Intelligent Walking Algorithm (``iwa``): the paper's rules, plus what §5 lacks.

It is :class:`~hexakit.iwa.paper.PaperIWA` (rules R0-R4, read that file first) with five
additions, each behind its own switch in :class:`IWAParams`, so that turning one off is
an ablation (``--param loop_detection=false``). With every switch off it is the paper's
algorithm, decision for decision.

  B1  ``boundary_following``: after R2's turn the robot *follows the obstacle's
      boundary* (keeps it on its side at ``follow_distance_m``) instead of turning
      straight back into it (the paper's R4 makes it dither at every face). It leaves
      the boundary only once nearer the goal than where it met the obstacle (the hit
      point) by ``leave_progress_m``, and then either back on the start-goal line
      (Bug2's goal-line exit) or with the goal on the free side, so that turning to the
      goal turns away from the obstacle. Inside following the paper's rules still hold:
      a front block is assessed (R2), a side below Dsmin on *either* side is stepped
      away from (R3). A boundary not seen on the followed side for ``lost_time_s``, or
      turned round by ``lost_turn_deg`` without being seen, is lost: the robot heads for
      the goal again, so circling in open space cannot happen. Heading for the goal
      (R4), it first turns in place to face it (``face_goal_deg``), and R2 waits while
      it does (turning in place approaches nothing): the front sweeps past the edge of
      the boundary just left without calling it a new obstacle.    → FOLLOW_LEFT/RIGHT
  B2  ``no_progress_escape``: if the robot has neither come nearer the goal by
      ``progress_step_m`` nor left a disc of ``stuck_radius_m`` for ``stuck_time_s``, it
      escapes: it backs off (while the rear is clear) and follows the boundary the other
      way round.                                                            → ESCAPE
  B3  ``rear_aware_reversing``: walking backward (R1, B2) goes on only while the rear
      side sensors DR3, DL3 read at least Dsmin and a rear sensor, if mounted, at least
      ``rear_min_m`` (the paper: "no obstacle avoidance while walking backward").
  B4  ``loop_detection`` (with B1): meeting an obstacle again within ``loop_radius_m``
      of an earlier hit point, or coming back round to the current one after
      ``loop_min_travel_m`` of following, without being nearer the goal, switches the
      follow side; a second time at the same point switches the strategy too: only the
      goal-line exit (pure Bug2, which cannot loop) may end that follow.

The priority rules are :meth:`PaperIWA._priority`'s, in the paper's order, with B2 after
R0: goal reached, no progress, too close (R1), blocked ahead (R2). Every change of mode
is a :class:`~hexakit.iwa.interface.ModeEvent` in :attr:`IWA.events`, cause included.

  B5  ``body_height`` (the paper's "combined with changes of body height"): before the
      rules, the forward beams at several heights (:mod:`hexakit.iwa.heights`) tell what
      is ahead. Rising ground is not an obstacle: the rules do not see it. Something low
      with a free beam above it is stepped over (a higher swing); an overhang with room
      for the crouched robot below it is crouched under (a lower body); either posture
      holds until the robot is past it. Anything else the body would hit (a bar under
      the planar sensors, say) is the front reading the rules act on, and is gone
      around: each side reading is the nearest of the side sensor's own and of its
      height beams' (:func:`~hexakit.iwa.heights.blocking_sides`, ``R1_foot`` at
      0.04 m and ``R1_crouch`` at 0.16 m ...), so B1 follows a 9 cm bar or an overhang
      from 0.13 m as it follows a wall, and R3 steps away from it. Posture changes are
      events too (STAND, STEP, CROUCH; rule ``B5``); B5's settings are parameters
      (``max_step_m``, ``hold_past_m`` ...: :class:`~hexakit.iwa.heights.HeightParams`).
      Without the height beams (``[sensors] extra_front = false``, ``extra_sides =
      false``) B5 changes nothing.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple

import numpy as np

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.boundary import follow_boundary, goal_direction_clear
from hexakit.iwa.goal import goal_distance, heading_error
from hexakit.iwa.heights import (
    HeightParams,
    Posture,
    assess,
    blocking_readings,
    check_heights,
    forward_beams,
)
from hexakit.iwa.interface import ModeEvent, Observation
from hexakit.iwa.limits import GAIT_LIMITS, WALKING
from hexakit.iwa.paper import (
    Decision,
    IWAMemory,
    IWAPaperParams,
    Mode,
    PaperIWA,
    Transition,
    other_side,
    side_readings,
    transitions,
    turn_mode,
)

FOLLOW = {"left": Mode.FOLLOW_LEFT, "right": Mode.FOLLOW_RIGHT}
_HEIGHTS = HeightParams()

_M = Mode
_FOLLOWING = (_M.FOLLOW_LEFT, _M.FOLLOW_RIGHT)
_TURNS = (_M.TURN_LEFT, _M.TURN_RIGHT)
_WALKING = (_M.FORWARD, _M.SIDESTEP_LEFT, _M.SIDESTEP_RIGHT, *_FOLLOWING)
_ACTIVE = (*_WALKING, _M.ASSESS, *_TURNS)

IWA_TRANSITIONS: tuple[Transition, ...] = (
    *transitions((*_ACTIVE, _M.REVERSE, _M.ESCAPE), _M.AT_GOAL, "R0", "goal within its radius"),
    *transitions(_ACTIVE, _M.ESCAPE, "B2", "no progress for t_stuck"),
    *transitions(_ACTIVE, _M.REVERSE, "R1", "D < Dcr"),
    *transitions(_WALKING, _M.ASSESS, "R2", "D < Dmin"),
    Transition(_M.ASSESS, _M.TURN_LEFT, "R2 assess", "left freer (or goal left)"),
    Transition(_M.ASSESS, _M.TURN_RIGHT, "R2 assess", "right freer (or goal right)"),
    Transition(_M.ASSESS, _M.TURN_LEFT, "B4 loop", "back at a hit point: other side"),
    Transition(_M.ASSESS, _M.TURN_RIGHT, "B4 loop", "back at a hit point: other side"),
    Transition(_M.TURN_LEFT, _M.FORWARD, "R2 done", "D >= Dmin + h (B1 off)"),
    Transition(_M.TURN_RIGHT, _M.FORWARD, "R2 done", "D >= Dmin + h (B1 off)"),
    *(
        Transition(turn, follow, "B1", "front clear, boundary beside")
        for turn in _TURNS
        for follow in _FOLLOWING
    ),
    Transition(_M.REVERSE, _M.ASSESS, "R1 done", "reversed t_rev, D >= Dcr + h"),
    Transition(_M.REVERSE, _M.ASSESS, "B3", "rear not clear"),
    Transition(_M.FORWARD, _M.SIDESTEP_LEFT, "R3", "min(DR) < Dsmin"),
    Transition(_M.FORWARD, _M.SIDESTEP_RIGHT, "R3", "min(DL) < Dsmin"),
    Transition(_M.SIDESTEP_LEFT, _M.SIDESTEP_RIGHT, "R3", "min(DL) < Dsmin, nearer"),
    Transition(_M.SIDESTEP_RIGHT, _M.SIDESTEP_LEFT, "R3", "min(DR) < Dsmin, nearer"),
    Transition(_M.SIDESTEP_LEFT, _M.FORWARD, "R3 done", "min(DR) > Dsmin + h"),
    Transition(_M.SIDESTEP_RIGHT, _M.FORWARD, "R3 done", "min(DL) > Dsmin + h"),
    Transition(_M.ESCAPE, _M.TURN_LEFT, "B2 escape", "backed off: turn round"),
    Transition(_M.ESCAPE, _M.TURN_RIGHT, "B2 escape", "backed off: turn round"),
    Transition(_M.FOLLOW_LEFT, _M.TURN_RIGHT, "B4 loop", "round to the hit point"),
    Transition(_M.FOLLOW_RIGHT, _M.TURN_LEFT, "B4 loop", "round to the hit point"),
    *transitions(_FOLLOWING, _M.FORWARD, "B1 exit", "nearer than the hit point, goal free"),
    *transitions(_FOLLOWING, _M.FORWARD, "B1 lost", "boundary unseen t_lost"),
)
"""``iwa``'s flowchart (Fig. 5): the paper's changes of mode (:data:`PAPER_TRANSITIONS
<hexakit.iwa.paper.PAPER_TRANSITIONS>`, with the following modes among those R0-R2
interrupt) and those of B1-B4. The union over the switches: ``R2 done`` happens only
with B1 off, ``B1`` only with it on."""


@dataclass(frozen=True)
class IWAParams(IWAPaperParams):
    """The extended IWA's parameters: the paper's (:class:`IWAPaperParams`) and these.

    Attributes
    ----------
    boundary_following, no_progress_escape, rear_aware_reversing, loop_detection, body_height : bool
        The switches of B1-B5 (module docstring). B4 needs B1.
    follow_distance_m : float, m
        B1: side reading kept while following (0.35 m: between Dsmin and the range, about
        0.2 m of clearance).
    follow_speed_mps : float, m/s
        B1: speed along a boundary (slower than ``speed_mps``: it turns more).
    follow_gain_radps_per_m : float, rad/(s·m)
        B1: turn rate toward the boundary per metre beyond ``follow_distance_m``.
    follow_steer_fraction : float
        B1: the steering cap while following, as a fraction of ``turn_rate_radps`` (0.5:
        gentle enough not to swing the rear into the face).
    turn_beside_deg : float, deg
        B1: R2's turn ends once the obstacle is beside (a front-side sensor sees it) or
        the robot has turned this far (80°: nearly side-on).
    free_side_exit_deg, free_side_exit_max_deg : float, deg
        B1: the goal is "on the free side" when it is at least the first and at most the
        second of these away from the heading, away from the boundary (10°: clearly
        turning away; 120°: not behind).
    mline_tolerance_m : float, m
        B1: how close to the start-goal line counts as on it (0.06 m: a decision's walk).
    leave_progress_m : float, m
        B1, B4: how much nearer the goal than the hit point counts as progress (0.10 m:
        twice ``progress_step_m``, so a leave point is clearly nearer).
    lost_time_s : float, s
        B1: the followed side seeing nothing for this long means the boundary is lost
        (3 s: a corner turn, 80° at the corner rate, takes less).
    lost_turn_deg : float, deg
        B1: turning this far in total without seeing the boundary means it is lost
        (270°: a convex corner needs at most 180°).
    stuck_time_s : float, s
        B2: no progress for this long is being stuck (20 s: four times a long turn).
    stuck_radius_m : float, m
        B2: leaving a disc this large around where progress was last made is progress
        (0.3 m: more than dithering in place covers).
    progress_step_m : float, m
        B2: coming this much nearer the goal is progress (0.05 m: more than the body
        sways in one stride).
    rear_min_m : float, m
        B3: a rear sensor below this stops a reversal (0.25 m: as Dcr).
    loop_radius_m : float, m
        B4: a hit point this near an earlier one is the same place (0.3 m: about the
        robot's radius, so the body overlaps where it stood then).
    loop_min_travel_m : float, m
        B4: following this far before coming back to the hit point is a closed loop
        (1.0 m: more than the turn at the hit point moves the body).
    flip_turn_deg : float, deg
        B2, B4: turning round to follow the other way goes at least this far (150°).
    face_goal_deg : float, deg
        B1: walking to the goal (R4) starts once facing it within this (10°); farther
        off the robot first turns in place, and R2 waits (turning in place approaches
        nothing): leaving a boundary, the front sweeps past its edge without a new hit.
    look_ahead_m ... hold_past_m : float, m (``max_slope_deg``: deg)
        B5's settings, ``look_ahead_m``, ``ground_tolerance_m``, ``max_slope_deg``,
        ``max_step_m``, ``max_stand_m``, ``step_margin_m``, ``step_raise_m``, ``robot_top_m``,
        ``crouched_top_m``, ``max_crouch_m``, ``crouch_margin_m``, ``hold_past_m``:
        :class:`~hexakit.iwa.heights.HeightParams`' fields, documented and defaulted
        there (their one home) and checked as there; :attr:`heights` gathers them.
    """

    boundary_following: bool = True
    no_progress_escape: bool = True
    rear_aware_reversing: bool = True
    loop_detection: bool = True
    body_height: bool = True
    follow_distance_m: float = 0.35
    follow_speed_mps: float = WALKING.follow_speed_mps
    follow_gain_radps_per_m: float = 3.0
    follow_steer_fraction: float = 0.5
    turn_beside_deg: float = 80.0
    free_side_exit_deg: float = 10.0
    free_side_exit_max_deg: float = 120.0
    mline_tolerance_m: float = 0.06
    leave_progress_m: float = 0.10
    lost_time_s: float = 3.0
    lost_turn_deg: float = 270.0
    stuck_time_s: float = 20.0
    stuck_radius_m: float = 0.3
    progress_step_m: float = 0.05
    rear_min_m: float = 0.25
    loop_radius_m: float = 0.3
    loop_min_travel_m: float = 1.0
    flip_turn_deg: float = 150.0
    face_goal_deg: float = 10.0
    # B5: HeightParams' fields, their defaults HeightParams' own.
    look_ahead_m: float = _HEIGHTS.look_ahead_m
    ground_tolerance_m: float = _HEIGHTS.ground_tolerance_m
    max_slope_deg: float = _HEIGHTS.max_slope_deg
    max_step_m: float = _HEIGHTS.max_step_m
    max_stand_m: float = _HEIGHTS.max_stand_m
    step_margin_m: float = _HEIGHTS.step_margin_m
    step_raise_m: float = _HEIGHTS.step_raise_m
    robot_top_m: float = _HEIGHTS.robot_top_m
    crouched_top_m: float = _HEIGHTS.crouched_top_m
    max_crouch_m: float = _HEIGHTS.max_crouch_m
    crouch_margin_m: float = _HEIGHTS.crouch_margin_m
    hold_past_m: float = _HEIGHTS.hold_past_m

    NON_NEGATIVE: ClassVar[tuple[str, ...]] = (
        *IWAPaperParams.NON_NEGATIVE,
        "leave_progress_m",
        "free_side_exit_deg",
        *(n for n in HeightParams.names() if n not in HeightParams.POSITIVE),
    )

    @property
    def heights(self) -> HeightParams:
        """B5's settings as a :class:`~hexakit.iwa.heights.HeightParams`."""
        return HeightParams(**{n: getattr(self, n) for n in HeightParams.names()})

    def __post_init__(self) -> None:
        super().__post_init__()
        cls = type(self).__name__
        check_heights(self, cls)
        if self.follow_steer_fraction > 1:
            raise InputError(f"{cls}.follow_steer_fraction must be <= 1")
        if self.follow_speed_mps > GAIT_LIMITS.max_vx_mps:
            raise InputError(f"{cls}.follow_speed_mps must be at most {GAIT_LIMITS.max_vx_mps} m/s")
        if self.loop_detection and not self.boundary_following:
            raise InputError(f"{cls}: loop_detection needs boundary_following (B4 uses B1)")
        if not self.free_side_exit_deg < self.free_side_exit_max_deg <= 180:
            raise InputError(f"{cls}: need free_side_exit_deg < free_side_exit_max_deg <= 180")


def _same_float(a: float, b: float) -> bool:
    """True when ``a`` and ``b`` are the same float, the sign of a zero included."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


class HitPoint(NamedTuple):
    """Where a boundary was met (B1, B4)."""

    x: float
    """World frame, m."""
    y: float
    """World frame, m."""
    distance_m: float
    """Distance to the goal there, m."""
    side: str
    """The side the boundary was followed on from there."""
    loops: int
    """How many loops (B4) have brought the robot back here."""


@dataclass
class ExtendedMemory(IWAMemory):
    """What the extended IWA remembers, beyond :class:`IWAMemory`.

    Attributes
    ----------
    start : (x, y) or None, m
        Where the run started: one end of the start-goal line (B1).
    follow_side : str
        The side the boundary is on while following ("left" or "right").
    following : bool
        Between meeting a boundary and leaving it (one B1 episode).
    hit : HitPoint or None
        The current episode's hit point; ``hits`` every one so far (B4).
    strict : bool
        B4's second loop at this hit point: only the goal-line exit leaves.
    min_turn_rad : float, rad
        The least a turn must go (a flip's ``flip_turn_deg``; 0 otherwise).
    last_seen_s : float, s
        While following: when the followed side last saw the boundary.
    unseen_turn_rad : float, rad
        While following: turning done since the boundary was last seen.
    travel_m : float, m
        Path walked since the current hit point (B4).
    anchor : (x, y), m; anchor_s : float, s; best_distance_m : float, m
        B2: where and when progress was last made, and the nearest to the goal so far.
    last_pose : (x, y, yaw) or None
        The pose at the previous decision; ``yaw_step_rad`` the heading change since.
    """

    start: tuple[float, float] | None = None
    follow_side: str = "right"
    following: bool = False
    hit: HitPoint | None = None
    hits: list[HitPoint] = field(default_factory=list)
    strict: bool = False
    min_turn_rad: float = 0.0
    last_seen_s: float = 0.0
    unseen_turn_rad: float = 0.0
    travel_m: float = 0.0
    anchor: tuple[float, float] = (0.0, 0.0)
    anchor_s: float = 0.0
    best_distance_m: float = math.inf
    last_pose: tuple[float, float, float] | None = None
    yaw_step_rad: float = 0.0


class IWA(PaperIWA):
    """The extended IWA (module docstring): R0-R4 and the switched additions B1-B4.

    Examples
    --------
    >>> import numpy as np
    >>> iwa = IWA()
    >>> names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    >>> ahead = Observation(0.0, np.array([0.4, 1, 1, 1, 1, 1, 1.0]), names,
    ...                     (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
    >>> _ = iwa.decide(ahead); iwa.state       # R2: assess, then turn left (the default)
    'TURN_LEFT'
    >>> iwa.memory.follow_side                 # B1: the obstacle will be on the right
    'right'
    """

    name: ClassVar[str] = "iwa"
    summary: ClassVar[str] = (
        "the Intelligent Walking Algorithm: the paper's rules plus boundary following, "
        "no-progress escape, rear-aware reversing, loop detection and body height, "
        "each switchable"
    )
    Params: ClassVar[type] = IWAParams
    params: IWAParams
    memory: ExtendedMemory

    TRANSITIONS: ClassVar[tuple[Transition, ...]] = IWA_TRANSITIONS
    POSTURES: ClassVar[tuple[tuple[str, str, str, str], ...]] = (
        ("STAND", "STEP", "B5 low", "something low, a free beam above it"),
        ("STAND", "CROUCH", "B5 overhang", "an overhang, room for the crouched robot below"),
        ("STEP", "STAND", "B5 past", "hold_past_m beyond it, or something else ahead"),
        ("CROUCH", "STAND", "B5 past", "hold_past_m beyond it, or something else ahead"),
        ("STEP", "CROUCH", "B5 overhang", "an overhang right after something low"),
        ("CROUCH", "STEP", "B5 low", "something low right after an overhang"),
    )
    """B5's changes of posture (from, to, rule, condition): beside the modes, not one."""

    def reset(self) -> None:
        """Forget the run (modes, events, and B5's posture)."""
        super().reset()
        self.heights = self.params.heights
        self.posture = Posture(self.heights)

    def _new_memory(self) -> ExtendedMemory:
        return ExtendedMemory()

    # ------------------------------------------------------------- B5: heights
    def decide(self, obs: Observation) -> MotionCommand:
        """One decision; with B5, heights are read first and the posture commanded."""
        if not self.params.body_height:
            return super().decide(obs)
        seen = self._read_heights(obs)
        command = super().decide(seen)
        height = command.height + self.posture.height_offset_m()
        step_height = self.posture.step_height_m()
        if step_height is None is command.step_height and _same_float(height, command.height):
            return command  # the posture changes nothing (standing): the rules' command
        return dataclasses.replace(command, height=height, step_height=step_height)

    def _read_heights(self, obs: Observation) -> Observation:
        """B5: what is ahead, the posture for it, and the readings the rules get: the
        front's, and each side's nearest blocking beam (:func:`blocking_sides
        <hexakit.iwa.heights.blocking_sides>`)."""
        if not obs.has_height_beams():
            return obs  # no height beams: nothing to read
        # Plain floats from here on: numpy on single numbers costs microseconds each.
        readings: list[float] = np.asarray(obs.distances, dtype=np.float64).tolist()
        distances = blocking_readings(readings, obs.sensors)
        offset = self.posture.height_offset_m()
        beams = forward_beams(obs.sensor_names, readings, obs.sensors, offset)
        if "front" in obs.sensor_names and any(b.name != "front" for b in beams):
            ahead = assess(beams, self.heights)
            before = self.posture.kind
            change = self.posture.update(ahead, obs.pose)
            if change is not None:
                rule = {"step": "B5 low", "crouch": "B5 overhang", "stand": "B5 past"}
                self.events.append(
                    ModeEvent(
                        obs.time_s,
                        before.upper(),
                        change[0].upper(),
                        f"{rule[change[0]]}: {change[1]}",
                    )
                )
            i = obs.sensor_names.index("front")
            if ahead.kind == "ground":
                distances[i] = obs.sensors[i].range_m  # rising ground: walk on
            elif not self.posture.passable(ahead):
                distances[i] = min(distances[i], ahead.distance_m)  # what the body would hit
        if distances == readings:
            return obs
        return dataclasses.replace(obs, distances=np.array(distances, dtype=np.float64))

    HANDLERS: ClassVar[dict[Mode, str]] = {
        **PaperIWA.HANDLERS,
        Mode.FOLLOW_LEFT: "_follow",
        Mode.FOLLOW_RIGHT: "_follow",
        Mode.ESCAPE: "_escape",
    }

    # ---------------------------------------------------------- bookkeeping
    def _remember(self, obs: Observation) -> None:
        """Start point, path walked, and B2's record of the last progress."""
        m, p = self.memory, self.params
        x, y, yaw = obs.pose
        if m.start is None:
            m.start, m.anchor, m.anchor_s = (x, y), (x, y), obs.time_s
        if m.last_pose is not None:
            m.travel_m += math.hypot(x - m.last_pose[0], y - m.last_pose[1])
            m.yaw_step_rad = math.remainder(yaw - m.last_pose[2], math.tau)
        m.last_pose = obs.pose
        dist = goal_distance(obs)
        moved = math.hypot(x - m.anchor[0], y - m.anchor[1]) > p.stuck_radius_m
        if dist < m.best_distance_m - p.progress_step_m or moved:
            m.best_distance_m = min(m.best_distance_m, dist)
            m.anchor, m.anchor_s = (x, y), obs.time_s

    def _enter(self, mode: Mode, obs: Observation, cause: str) -> None:
        if mode is not self.memory.mode and mode in FOLLOW.values():
            self.memory.last_seen_s, self.memory.unseen_turn_rad = obs.time_s, 0.0
        super()._enter(mode, obs, cause)

    # ------------------------------------------------------ priority rules
    def _priority(self, obs: Observation) -> tuple[Mode, str] | None:
        """R0, then B2 (no progress), then R1 and R2 (the paper's order)."""
        p, m = self.params, self.memory
        if m.mode in self.sources("R0") and goal_distance(obs) <= obs.goal[2]:
            return super()._priority(obs)
        stalled = obs.time_s - m.anchor_s
        if p.no_progress_escape and m.mode in self.sources("B2") and stalled > p.stuck_time_s:
            m.anchor, m.anchor_s = (obs.pose[0], obs.pose[1]), obs.time_s  # a fresh start
            return Mode.ESCAPE, f"B2: no progress for {stalled:.1f} s > {p.stuck_time_s} s"
        return super()._priority(obs)

    def _r2_applies(self, obs: Observation) -> bool:
        """R2 interrupts walking; with B1, R4's turn in place toward the goal is not."""
        p = self.params
        if self.memory.mode is not Mode.FORWARD or not p.boundary_following:
            return True
        return abs(heading_error(obs)) <= math.radians(p.face_goal_deg)

    def _seek_goal(self, obs: Observation) -> MotionCommand:
        """R4; with B1, turn in place to face the goal first (``face_goal_deg``)."""
        p = self.params
        if p.boundary_following and abs(heading_error(obs)) > math.radians(p.face_goal_deg):
            sign = 1.0 if heading_error(obs) > 0 else -1.0
            return MotionCommand(wz=sign * p.turn_rate_radps)
        return super()._seek_goal(obs)

    # ----------------------------------------------------------- handlers
    def _assess(self, obs: Observation) -> Decision:
        """R2, and B1/B4's bookkeeping: a new boundary makes a hit point; meeting an
        earlier hit point again without progress switches the side (B4)."""
        p, m = self.params, self.memory
        side, why = self._freer_side(obs)
        if p.boundary_following and not m.following:
            x, y, _ = obs.pose
            dist = goal_distance(obs)
            loops, m.strict = 0, False
            if p.loop_detection:
                for h in reversed(m.hits):  # the latest visit counts the loops
                    near = math.hypot(x - h.x, y - h.y) <= p.loop_radius_m
                    if near and dist > h.distance_m - p.leave_progress_m:
                        loops, m.strict = h.loops + 1, h.loops + 1 >= 2
                        side = h.side  # turn toward the side followed then: follow the other
                        why = (
                            f"B4 loop: back at the hit point ({h.x:.2f}, {h.y:.2f}) without "
                            f"progress; follow the {other_side(h.side)} side"
                            + (" and leave only at the goal line" if m.strict else "")
                        )
                        break
            m.following, m.travel_m = True, 0.0
            m.hit = HitPoint(x, y, dist, other_side(side), loops)
            m.hits.append(m.hit)
        m.follow_side, m.min_turn_rad = other_side(side), 0.0
        return MotionCommand.stop(), (turn_mode(side), why)

    def _turn(self, obs: Observation) -> Decision:
        """R2's turn; with B1 it ends only once the obstacle is beside, then follows it."""
        p, m = self.params, self.memory
        if not p.boundary_following:
            return super()._turn(obs)
        front = obs.reading("front")
        wall = side_readings(obs, m.follow_side)
        turned = abs(math.remainder(obs.pose[2] - m.turn_start_yaw, math.tau))
        if m.min_turn_rad > 0:  # a flip: turn round first
            beside = turned >= m.min_turn_rad
        else:
            beside = min(wall[0], wall[1]) < obs.range_m - 1e-9 or turned >= math.radians(
                p.turn_beside_deg
            )
        if front < p.d_min_m + p.hysteresis_m or not beside:
            return self._turn_command(), None
        cause = f"B1: D={front:.2f} m clear, boundary on the {m.follow_side}; follow it"
        return MotionCommand.stop(), (FOLLOW[m.follow_side], cause)

    def _reverse(self, obs: Observation) -> Decision:
        """R1, with B3: a rear not clear ends the reversal early."""
        if self.params.rear_aware_reversing and not self._rear_clear(obs)[0]:
            return MotionCommand.stop(), (Mode.ASSESS, f"B3: {self._rear_clear(obs)[1]}")
        return super()._reverse(obs)

    def _escape(self, obs: Observation) -> Decision:
        """B2: back off for ``reverse_time_s`` (B3: while the rear is clear), then turn
        round and follow the boundary the other way."""
        p, m = self.params, self.memory
        elapsed = obs.time_s - m.since_s
        clear, why = self._rear_clear(obs) if p.rear_aware_reversing else (True, "")
        if clear and elapsed < p.reverse_time_s:
            return MotionCommand.backward(p.reverse_speed_mps), None
        return self._flip(obs, "B2 escape: " + (why or f"backed off {elapsed:.2f} s"))

    def _follow(self, obs: Observation) -> Decision:
        """B1: follow the boundary; B4: a closed loop flips the side; leave when the exit
        rule holds or the boundary is lost; R3 on either side."""
        p, m = self.params, self.memory
        side = m.follow_side
        wall, away = side_readings(obs, side), side_readings(obs, other_side(side))
        x, y, _ = obs.pose
        dist = goal_distance(obs)

        # B4: back round to the hit point, no nearer the goal: the same loop again.
        h = m.hit
        if (
            p.loop_detection
            and h is not None
            and m.travel_m >= p.loop_min_travel_m
            and math.hypot(x - h.x, y - h.y) <= p.loop_radius_m
            and dist > h.distance_m - p.leave_progress_m
        ):
            m.hit = h._replace(loops=h.loops + 1, side=other_side(side))
            m.hits.append(m.hit)
            m.strict, m.travel_m = m.hit.loops >= 2, 0.0
            return self._flip(obs, f"B4 loop: round to the hit point ({h.x:.2f}, {h.y:.2f})")

        # B1: is the boundary still there?
        if min(wall) < obs.range_m - 1e-9:
            m.last_seen_s, m.unseen_turn_rad = obs.time_s, 0.0
        else:
            m.unseen_turn_rad += abs(m.yaw_step_rad)
        unseen = obs.time_s - m.last_seen_s
        if unseen > p.lost_time_s or m.unseen_turn_rad > math.radians(p.lost_turn_deg):
            m.following = False
            cause = (
                f"B1 lost: nothing on the {side} for {unseen:.1f} s, "
                f"turned {math.degrees(m.unseen_turn_rad):.0f}°"
            )
            return self._seek_goal(obs), (Mode.FORWARD, cause)

        # B1: the exit rule.
        leave = self._exit_rule(obs, dist)
        if leave:
            m.following = False
            return self._seek_goal(obs), (Mode.FORWARD, leave)

        # R3 inside following: Dsmin holds on either side.
        if min(wall) < p.ds_min_m and min(wall) <= min(away):
            return self._follow_step(other_side(side)), None
        if min(away) < p.ds_min_m:
            return self._follow_step(side), None
        return (
            follow_boundary(
                wall,
                side,
                obs.range_m,
                follow_distance_m=p.follow_distance_m,
                speed_mps=p.follow_speed_mps,
                gain_radps_per_m=p.follow_gain_radps_per_m,
                max_steer_radps=p.follow_steer_fraction * p.turn_rate_radps,
                corner_turn_radps=p.turn_rate_radps,
            ),
            None,
        )

    # ----------------------------------------------------------- helpers
    def _flip(self, obs: Observation, cause: str) -> Decision:
        """Turn round (at least ``flip_turn_deg``) and follow the boundary on the other side."""
        m = self.memory
        if not m.following or m.hit is None:  # a new episode starts here
            x, y, _ = obs.pose
            m.hit = HitPoint(x, y, goal_distance(obs), other_side(m.follow_side), 0)
            m.hits.append(m.hit)
            m.travel_m = 0.0
        m.follow_side, m.following = other_side(m.follow_side), True
        m.min_turn_rad = math.radians(self.params.flip_turn_deg)
        # Turning toward the new side swings the front away from the old boundary.
        return MotionCommand.stop(), (turn_mode(m.follow_side), f"{cause}; follow the other side")

    def _follow_step(self, toward: str) -> MotionCommand:
        p = self.params
        sign = 1.0 if toward == "left" else -1.0
        return MotionCommand(
            vx=p.sidestep_forward_fraction * p.follow_speed_mps, vy=sign * p.sidestep_speed_mps
        )

    def _exit_rule(self, obs: Observation, dist: float) -> str:
        """B1's exit, as the cause ("" when it does not hold): nearer the goal than the hit
        point by ``leave_progress_m``, and either the goal on the free side (not when
        strict) or the robot back on the start-goal line with the way to the goal clear
        of Dmin + hysteresis (Bug2's leave point: the line to the goal does not cross the
        obstacle there)."""
        p, m = self.params, self.memory
        if m.start is None or m.hit is None or dist > m.hit.distance_m - p.leave_progress_m:
            return ""
        err = heading_error(obs)
        toward = 1.0 if m.follow_side == "left" else -1.0
        lo, hi = math.radians(p.free_side_exit_deg), math.radians(p.free_side_exit_max_deg)
        if not m.strict and err * toward < -lo and abs(err) < hi:
            return (
                f"B1 exit: {dist:.2f} m from the goal (hit at {m.hit.distance_m:.2f} m); "
                "the goal on the free side"
            )
        (sx, sy), (gx, gy, _), (x, y, _) = m.start, obs.goal, obs.pose
        length = math.hypot(gx - sx, gy - sy)
        off = 0.0 if length < 1e-9 else abs((gx - sx) * (y - sy) - (gy - sy) * (x - sx)) / length
        if off <= p.mline_tolerance_m and goal_direction_clear(obs, p.d_min_m + p.hysteresis_m):
            return f"B1 exit: on the goal line ({off:.2f} m off), {dist:.2f} m from the goal"
        return ""

    def _rear_clear(self, obs: Observation) -> tuple[bool, str]:
        """B3: (the rear is clear, what is not)."""
        p = self.params
        r3, l3 = obs.reading("R3"), obs.reading("L3")
        if r3 < p.ds_min_m or l3 < p.ds_min_m:
            return False, f"rear side DR3={r3:.2f} m, DL3={l3:.2f} m, one < Dsmin={p.ds_min_m} m"
        if "rear" in obs.sensor_names and obs.reading("rear") < p.rear_min_m:
            return False, f"rear {obs.reading('rear'):.2f} m < {p.rear_min_m} m"
        return True, ""
