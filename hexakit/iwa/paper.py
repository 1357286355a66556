"""The paper's Intelligent Walking Algorithm (IWA), its rules and nothing else (``iwa-paper``).

The paper (§3.B) names its terms: **D**, the front distance; **Dmin**, the smallest
acceptable front distance; **Dcr** < Dmin, the critical distance; **DR1..DR3** and
**DL1..DL3**, the right and left side sensors front to rear; **Dsmin**, the smallest
acceptable side distance. Its rules, in our words after ``shared/paper-notes.md`` (the
OCR'd text is not quotable), each with the mode it leads to and the method that holds it:

  R0  At the goal: stop.                                        → AT_GOAL   ``_priority``
  R1  D < Dcr: the obstacle is too close to turn; stop and walk backward first, then
      turn.                                                     → REVERSE   ``_priority``,
                                                                            ``_reverse``
  R2  D < Dmin: halt and assess. Compare the nearest obstacle on the right,
      min(DR1, DR2, DR3), with the nearest on the left, min(DL1, DL2, DL3), and turn
      toward the freer side. When neither side is nearer (both free), turn "according to
      the desired trajectory": our reading, the side the goal is on, and the paper's
      side, left, when the goal is straight ahead.
                                              → ASSESS → TURN_LEFT/RIGHT   ``_priority``,
                                                                ``_assess``, ``_turn``
  R3  An obstacle beside or behind the front, seen by the side sensors: a DR or DL
      below Dsmin moves the robot away from that side (a crab step).
                                                    → SIDESTEP_LEFT/RIGHT   ``_forward``,
                                                                            ``_sidestep``
  R4  Otherwise walk forward, keeping the trajectory toward the target.
                                                                → FORWARD   ``_forward``

How one decision is made (:meth:`PaperIWA.decide`): the priority rules R0, R1, R2 are
checked once, in :meth:`PaperIWA._priority`, in the paper's order; then the handler of
the current mode (one small method per mode) gives the command and, when its own rule
fires, the mode for the next decision. Every change of mode is recorded in
:attr:`PaperIWA.events` with its cause: the rule and the readings. So the paper's halt
and assess is a mode of its own, one decision long (the robot halts for one sensor
period while it compares the sides), and it appears in the events.

The transition table :attr:`PaperIWA.TRANSITIONS` lists every change of mode the code can
make, one :class:`Transition` (from, to, rule, condition) each. It is not documentation
beside the code: the priority rules take the modes they interrupt from it
(:meth:`PaperIWA.sources`), and :meth:`PaperIWA._enter` refuses a change that is not in it
(:class:`TransitionError`). The flowchart (Fig. 5, ``hexakit.plots.flowchart``) is drawn
from it, so the picture cannot disagree with the code.

Hysteresis (beyond the paper's words, which give no numbers at all): a threshold is
entered at its value and left only ``hysteresis_m`` beyond it, so a reading that hovers
at a threshold does not make the mode chatter.

All distances are metres as the sensors report them (from the sensor, on the body's
edge); speeds m/s, turn rates rad/s, angles in degrees only in parameter names ending
``_deg``. Frames: REP 103 (x forward, y left, yaw counter-clockwise). Run
``python -m hexakit.iwa.paper`` to see each rule fire on made-up readings.

:mod:`hexakit.iwa.algorithm` (``iwa``) adds to these rules what the paper's §5 says they
lack, each addition behind its own switch.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, fields
from enum import Enum
from functools import cache
from typing import Any, ClassVar, NamedTuple

import numpy as np

from hexakit.errors import HexakitError, InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.goal import goal_distance, heading_error, steer_for_goal
from hexakit.iwa.interface import ModeEvent, Observation
from hexakit.iwa.limits import GAIT_LIMITS, WALKING


class Mode(Enum):
    """The IWA's modes. ``iwa-paper`` uses all but FOLLOW_* and ESCAPE (``iwa``'s)."""

    FORWARD = "FORWARD"
    """R4: walk toward the goal."""
    ASSESS = "ASSESS"
    """R2: halted, comparing the sides (one decision long)."""
    TURN_LEFT = "TURN_LEFT"
    """R2: turning in place, counter-clockwise, until the front is clear."""
    TURN_RIGHT = "TURN_RIGHT"
    """R2: turning in place, clockwise, until the front is clear."""
    REVERSE = "REVERSE"
    """R1: walking backward, away from an obstacle too close to turn."""
    SIDESTEP_LEFT = "SIDESTEP_LEFT"
    """R3: crabbing left, away from an obstacle on the right."""
    SIDESTEP_RIGHT = "SIDESTEP_RIGHT"
    """R3: crabbing right, away from an obstacle on the left."""
    FOLLOW_LEFT = "FOLLOW_LEFT"
    """B1 (``iwa``): following a boundary on the left."""
    FOLLOW_RIGHT = "FOLLOW_RIGHT"
    """B1 (``iwa``): following a boundary on the right."""
    ESCAPE = "ESCAPE"
    """B2 (``iwa``): no progress; backing off to try the other way round."""
    AT_GOAL = "AT_GOAL"
    """R0: inside the goal's radius; stopped."""


MODES = tuple(m.value for m in Mode)
"""Every mode's name, as the log's ``controller_state`` holds it."""

Decision = tuple[MotionCommand, tuple[Mode, str] | None]
"""What a mode's handler returns: this decision's command, and (next mode, cause) or None."""


class TransitionError(HexakitError, RuntimeError):
    """A controller tried a change of mode its transition table does not list (a bug)."""


class Transition(NamedTuple):
    """One change of mode a controller may make: an edge of its flowchart (Fig. 5)."""

    from_mode: Mode
    """The mode left."""
    to_mode: Mode
    """The mode entered."""
    rule: str
    """The rule that makes it, as the event's cause begins (the text before ``:``):
    ``"R1"``, ``"R1 done"``, ``"B4 loop"``..."""
    condition: str
    """When it fires, in the paper's terms (D, Dmin, Dcr, DR, DL, Dsmin)."""


def transitions(
    sources: Iterable[Mode], to_mode: Mode, rule: str, condition: str
) -> tuple[Transition, ...]:
    """One :class:`Transition` from each of ``sources`` to ``to_mode`` (a rule that
    interrupts several modes is one row per mode)."""
    return tuple(Transition(m, to_mode, rule, condition) for m in sources)


def rule_of(cause: str) -> str:
    """The rule an event's cause names: its text before the first ``:``."""
    return cause.split(":", 1)[0].strip()


_M = Mode
_WALKING = (_M.FORWARD, _M.SIDESTEP_LEFT, _M.SIDESTEP_RIGHT)
_PAPER_ACTIVE = (_M.FORWARD, _M.ASSESS, _M.TURN_LEFT, _M.TURN_RIGHT, *_WALKING[1:])

PAPER_TRANSITIONS: tuple[Transition, ...] = (
    *transitions((*_PAPER_ACTIVE, _M.REVERSE), _M.AT_GOAL, "R0", "goal within its radius"),
    *transitions(_PAPER_ACTIVE, _M.REVERSE, "R1", "D < Dcr"),
    *transitions(_WALKING, _M.ASSESS, "R2", "D < Dmin"),
    Transition(_M.ASSESS, _M.TURN_LEFT, "R2 assess", "left freer (or goal left)"),
    Transition(_M.ASSESS, _M.TURN_RIGHT, "R2 assess", "right freer (or goal right)"),
    Transition(_M.TURN_LEFT, _M.FORWARD, "R2 done", "D >= Dmin + h"),
    Transition(_M.TURN_RIGHT, _M.FORWARD, "R2 done", "D >= Dmin + h"),
    Transition(_M.REVERSE, _M.ASSESS, "R1 done", "reversed t_rev, D >= Dcr + h"),
    Transition(_M.FORWARD, _M.SIDESTEP_LEFT, "R3", "min(DR) < Dsmin"),
    Transition(_M.FORWARD, _M.SIDESTEP_RIGHT, "R3", "min(DL) < Dsmin"),
    Transition(_M.SIDESTEP_LEFT, _M.SIDESTEP_RIGHT, "R3", "min(DL) < Dsmin, nearer"),
    Transition(_M.SIDESTEP_RIGHT, _M.SIDESTEP_LEFT, "R3", "min(DR) < Dsmin, nearer"),
    Transition(_M.SIDESTEP_LEFT, _M.FORWARD, "R3 done", "min(DR) > Dsmin + h"),
    Transition(_M.SIDESTEP_RIGHT, _M.FORWARD, "R3 done", "min(DL) > Dsmin + h"),
)
"""``iwa-paper``'s flowchart (Fig. 5): every change of mode rules R0-R4 make."""


def _check_positive(params: object, names: tuple[str, ...], allow_zero: tuple[str, ...]) -> None:
    """Raise InputError unless each field in ``names`` is a finite number > 0 (>= 0 for
    those in ``allow_zero``)."""
    cls = type(params).__name__
    for name in names:
        v = getattr(params, name)
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        if name in allow_zero:
            if not (ok and v >= 0):
                raise InputError(f"{cls}.{name} must be a number >= 0, got {v!r}")
        elif not (ok and v > 0):
            raise InputError(f"{cls}.{name} must be a positive number, got {v!r}")


@dataclass(frozen=True)
class IWAPaperParams:
    """The paper's thresholds and the speeds of its motions (SI units; angles in degrees).

    The paper gives no numbers. Ours follow from the PhantomX and its sensors: the robot
    collides as a circle of 0.266 m; the front sensor sits 0.12 m ahead of the centre, so
    its reading minus 0.146 m is the front clearance; the side sensors sit 0.06-0.10 m
    out, and the circle reaches 0.17-0.21 m past them. The sensors see 1 m.

    Attributes
    ----------
    d_min_m : float, m
        Dmin (R2): 0.45 m leaves 0.30 m of clearance, room to turn in place, which a
        circle always has.
    d_cr_m : float, m
        Dcr (R1): 0.25 m leaves 0.10 m of clearance; below it the robot backs off first.
    ds_min_m : float, m
        Dsmin (R3): 0.22 m, about 2-5 cm of clearance at the side.
    hysteresis_m : float, m
        A mode entered at a threshold is left 0.08 m beyond it: more than the few
        centimetres a reading jumps when a beam's nearest ray changes.
    speed_mps : float, m/s
        Walking speed toward the goal (R4): 0.1 m/s, half of what the gait does unscaled.
    reverse_speed_mps : float, m/s
        Backward speed (R1): slower than forward, since nothing watches behind.
    sidestep_speed_mps : float, m/s
        Crab speed away from a side obstacle (R3).
    sidestep_forward_fraction : float
        Fraction of ``speed_mps`` kept forward while side-stepping (R3): 0.5 keeps
        progress while the step away dominates.
    turn_rate_radps : float, rad/s
        Turn rate in place (R2) and the cap when steering (R4): 0.5 rad/s, half of what
        the gait does unscaled.
    heading_gain_per_s : float, 1/s
        Turn rate per radian of heading error when steering for the goal (R4): 1.5 turns
        a 20° error at the cap.
    default_side : "left" or "right"
        R2's turn when both sides are free and the goal is straight ahead: the paper's
        runs turn left.
    tie_margin_m : float, m
        R2: sides nearer than this to each other are equally near (0.05 m: the sensors'
        spread on one flat face seen at a slant).
    straight_ahead_deg : float, deg
        R2: a goal within this of the heading is straight ahead, so the default side
        decides (5°: smaller than a wrong turn would cost).
    reverse_time_s : float, s
        R1: how long to walk backward at least (1.5 s: 9 cm at the reverse speed).
    """

    d_min_m: float = 0.45
    d_cr_m: float = 0.25
    ds_min_m: float = 0.22
    hysteresis_m: float = 0.08
    speed_mps: float = WALKING.speed_mps
    reverse_speed_mps: float = WALKING.reverse_speed_mps
    sidestep_speed_mps: float = WALKING.sidestep_speed_mps
    sidestep_forward_fraction: float = 0.5
    turn_rate_radps: float = WALKING.turn_rate_radps
    heading_gain_per_s: float = WALKING.heading_gain_per_s
    default_side: str = "left"
    tie_margin_m: float = 0.05
    straight_ahead_deg: float = 5.0
    reverse_time_s: float = 1.5

    NON_NEGATIVE: ClassVar[tuple[str, ...]] = (
        "hysteresis_m",
        "sidestep_forward_fraction",
        "tie_margin_m",
        "straight_ahead_deg",
    )

    def __post_init__(self) -> None:
        numbers = tuple(f.name for f in fields(self) if not isinstance(f.default, (str, bool)))
        _check_positive(self, numbers, self.NON_NEGATIVE)
        cls = type(self).__name__
        if not self.d_cr_m < self.d_min_m:
            raise InputError(
                f"{cls}: Dcr must be below Dmin (paper §3.B), got d_cr_m={self.d_cr_m}, "
                f"d_min_m={self.d_min_m}"
            )
        if self.default_side not in ("left", "right"):
            raise InputError(
                f"{cls}.default_side must be 'left' or 'right', got {self.default_side!r}"
            )
        if self.sidestep_forward_fraction > 1:
            raise InputError(f"{cls}.sidestep_forward_fraction must be <= 1")
        lim = GAIT_LIMITS
        for name, top in (
            ("speed_mps", lim.max_vx_mps),
            ("reverse_speed_mps", lim.max_vx_mps),
            ("sidestep_speed_mps", lim.max_vy_mps),
            ("turn_rate_radps", lim.max_wz_radps),
        ):
            if getattr(self, name) > top:
                raise InputError(
                    f"{cls}.{name} must be at most {top} (what the gait does unscaled), "
                    f"got {getattr(self, name)}"
                )


@dataclass
class IWAMemory:
    """What the paper's IWA remembers between decisions (explicit, so it can be logged).

    Attributes
    ----------
    mode : Mode
    since_s : float, s
        When the mode was entered.
    turn_start_yaw : float, rad
        The heading when the mode was entered (how far a turn has gone).
    """

    mode: Mode = Mode.FORWARD
    since_s: float = 0.0
    turn_start_yaw: float = 0.0


SIDE_SENSORS = {"left": ("L1", "L2", "L3"), "right": ("R1", "R2", "R3")}
"""The side sensors' names, front to rear: DL1..DL3 and DR1..DR3."""


def side_readings(obs: Observation, side: str) -> tuple[float, float, float]:
    """(X1, X2, X3), front to rear, m: DL1..DL3 for side "left", DR1..DR3 for "right"."""
    x1, x2, x3 = SIDE_SENSORS["left" if side == "left" else "right"]
    return (obs.reading(x1), obs.reading(x2), obs.reading(x3))


def other_side(side: str) -> str:
    """ "left" ↔ "right"."""
    return "right" if side == "left" else "left"


def turn_mode(side: str) -> Mode:
    """The turn-in-place mode toward ``side``."""
    return Mode.TURN_LEFT if side == "left" else Mode.TURN_RIGHT


class PaperIWA:
    """The paper's IWA, rules R0-R4 (module docstring) and nothing else.

    Parameters
    ----------
    params : IWAPaperParams, optional

    Examples
    --------
    >>> import numpy as np
    >>> iwa = PaperIWA()
    >>> names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    >>> right_closer = np.array([0.4, 0.5, 0.6, 1.0, 1.0, 1.0, 1.0])
    >>> obs = Observation(0.0, right_closer, names, (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
    >>> iwa.decide(obs)                        # R2: halt and assess; the right is nearer
    MotionCommand(vx=0.0, vy=0.0, wz=0.0, height=0.0, roll=0.0, pitch=0.0, yaw=0.0)
    >>> [e.to_mode for e in iwa.events]
    ['ASSESS', 'TURN_LEFT']
    >>> iwa.decide(obs).wz                     # ... so it turns left, away from it
    0.5
    """

    name: ClassVar[str] = "iwa-paper"
    summary: ClassVar[str] = "the paper's Intelligent Walking Algorithm, rules R0-R4 only"
    Params: ClassVar[type] = IWAPaperParams

    #: Every change of mode this controller can make (its Fig. 5 flowchart). The
    #: priority rules read the modes they interrupt from it; ``_enter`` checks each
    #: change against it.
    TRANSITIONS: ClassVar[tuple[Transition, ...]] = PAPER_TRANSITIONS

    @classmethod
    def sources(cls, rule: str) -> frozenset[Mode]:
        """The modes ``rule`` (e.g. ``"R1"``) leaves, from :attr:`TRANSITIONS`."""
        return _sources(cls, rule)  # type: ignore[arg-type]  # a class is hashable

    @classmethod
    def transition(cls, from_mode: Mode, to_mode: Mode, cause: str) -> Transition:
        """The row of :attr:`TRANSITIONS` a change with this cause is; raises
        :class:`TransitionError` when there is none."""
        rule = rule_of(cause)
        for t in cls.TRANSITIONS:
            if t.from_mode is from_mode and t.to_mode is to_mode and t.rule == rule:
                return t
        raise TransitionError(
            f"{cls.name}: {from_mode.value} -> {to_mode.value} by {rule!r} is not in its "
            f"transition table ({cause!r})"
        )

    def __init__(self, params: IWAPaperParams | None = None) -> None:
        self.params = params if params is not None else self.Params()
        self.reset()

    def reset(self) -> None:
        """Forget the run: back to FORWARD, no events."""
        self.memory = self._new_memory()
        self.events: list[ModeEvent] = []

    def _new_memory(self) -> IWAMemory:
        return IWAMemory()

    @property
    def state(self) -> str:
        """The current mode's name (the log's ``controller_state``)."""
        return self.memory.mode.value

    @property
    def mode(self) -> Mode:
        """The current mode."""
        return self.memory.mode

    # ------------------------------------------------------------- the loop
    def decide(self, obs: Observation) -> MotionCommand:
        """One decision: the priority rules, then the current mode's handler."""
        self._remember(obs)
        rule = self._priority(obs)
        if rule is not None:
            self._enter(rule[0], obs, rule[1])
        command, change = self._handler(self.memory.mode)(obs)
        if change is not None:
            self._enter(change[0], obs, change[1])
        return command

    def _remember(self, obs: Observation) -> None:
        """Bookkeeping before the rules (the paper's IWA keeps nothing but its mode)."""

    def _enter(self, mode: Mode, obs: Observation, cause: str) -> None:
        """Change mode, recording a :class:`ModeEvent` (nothing when already in it)."""
        m = self.memory
        if mode is m.mode:
            return
        self.transition(m.mode, mode, cause)
        self.events.append(ModeEvent(obs.time_s, m.mode.value, mode.value, cause))
        m.mode, m.since_s, m.turn_start_yaw = mode, obs.time_s, obs.pose[2]

    #: The handler of each mode: the name of the method that holds its rule.
    HANDLERS: ClassVar[dict[Mode, str]] = {
        Mode.AT_GOAL: "_at_goal",
        Mode.FORWARD: "_forward",
        Mode.ASSESS: "_assess",
        Mode.TURN_LEFT: "_turn",
        Mode.TURN_RIGHT: "_turn",
        Mode.REVERSE: "_reverse",
        Mode.SIDESTEP_LEFT: "_sidestep",
        Mode.SIDESTEP_RIGHT: "_sidestep",
    }

    def _handler(self, mode: Mode) -> Callable[[Observation], Decision]:
        """The handler of ``mode`` (:attr:`HANDLERS`), bound to this controller."""
        handler: Callable[[Observation], Decision] = getattr(self, self.HANDLERS[mode])
        return handler

    # ------------------------------------------------- priority rules R0-R2
    def _priority(self, obs: Observation) -> tuple[Mode, str] | None:
        """R0, R1, R2, in the paper's order: the first that fires names the next mode."""
        p, mode = self.params, self.memory.mode
        dist = goal_distance(obs)
        if mode in self.sources("R0") and dist <= obs.goal[2]:
            return Mode.AT_GOAL, f"R0: goal {dist:.2f} m away, within its {obs.goal[2]} m"
        front = obs.reading("front")
        if front < p.d_cr_m and mode in self.sources("R1"):
            return Mode.REVERSE, f"R1: D={front:.2f} m < Dcr={p.d_cr_m} m"
        if front < p.d_min_m and mode in self.sources("R2") and self._r2_applies(obs):
            return Mode.ASSESS, f"R2: D={front:.2f} m < Dmin={p.d_min_m} m"
        return None

    def _r2_applies(self, obs: Observation) -> bool:
        """Whether R2 applies in the current mode beyond its sources (always, here)."""
        return True

    # ----------------------------------------------------------- handlers
    def _at_goal(self, obs: Observation) -> Decision:
        """R0: stand still."""
        return MotionCommand.stop(), None

    def _forward(self, obs: Observation) -> Decision:
        """R3 (a side too close: step away from it), else R4 (walk on to the goal)."""
        p = self.params
        right, left = min(side_readings(obs, "right")), min(side_readings(obs, "left"))
        if right < p.ds_min_m and right <= left:
            cause = f"R3: min(DR)={right:.2f} m < Dsmin={p.ds_min_m} m"
            return self._sidestep_command("left"), (Mode.SIDESTEP_LEFT, cause)
        if left < p.ds_min_m:
            cause = f"R3: min(DL)={left:.2f} m < Dsmin={p.ds_min_m} m"
            return self._sidestep_command("right"), (Mode.SIDESTEP_RIGHT, cause)
        return self._seek_goal(obs), None

    def _assess(self, obs: Observation) -> Decision:
        """R2: halt (this decision) and choose the turn: toward the freer side."""
        side, why = self._freer_side(obs)
        return MotionCommand.stop(), (turn_mode(side), why)

    def _turn(self, obs: Observation) -> Decision:
        """R2: turn in place until the front is clear of Dmin by the hysteresis."""
        p = self.params
        front = obs.reading("front")
        if front >= p.d_min_m + p.hysteresis_m:
            cause = f"R2 done: D={front:.2f} m >= Dmin+hysteresis={p.d_min_m + p.hysteresis_m} m"
            return self._seek_goal(obs), (Mode.FORWARD, cause)
        return self._turn_command(), None

    def _reverse(self, obs: Observation) -> Decision:
        """R1: walk backward for ``reverse_time_s`` and until D >= Dcr + hysteresis; then
        assess (R2) and turn."""
        p = self.params
        front = obs.reading("front")
        elapsed = obs.time_s - self.memory.since_s
        if elapsed >= p.reverse_time_s and front >= p.d_cr_m + p.hysteresis_m:
            cause = f"R1 done: reversed {elapsed:.2f} s, D={front:.2f} m"
            return MotionCommand.stop(), (Mode.ASSESS, cause)
        return MotionCommand.backward(p.reverse_speed_mps), None

    def _sidestep(self, obs: Observation) -> Decision:
        """R3: crab away from the near side until it is clear of Dsmin by the hysteresis;
        if the other side becomes the nearer one below Dsmin, step away from it instead."""
        p = self.params
        away = "left" if self.memory.mode is Mode.SIDESTEP_LEFT else "right"
        near = min(side_readings(obs, other_side(away)))  # the side stepped away from
        far = min(side_readings(obs, away))
        if far < p.ds_min_m and far < near:
            back = Mode.SIDESTEP_RIGHT if away == "left" else Mode.SIDESTEP_LEFT
            cause = f"R3: the {away} side is nearer now, {far:.2f} m < Dsmin={p.ds_min_m} m"
            return self._sidestep_command(other_side(away)), (back, cause)
        if near > p.ds_min_m + p.hysteresis_m:
            cause = f"R3 done: {near:.2f} m > Dsmin+hysteresis"
            return self._seek_goal(obs), (Mode.FORWARD, cause)
        return self._sidestep_command(away), None

    # ----------------------------------------------------------- helpers
    def _freer_side(self, obs: Observation) -> tuple[str, str]:
        """R2's comparison of min(DR1..DR3) with min(DL1..DL3): (side to turn to, cause).

        The side whose nearest obstacle is farther is the freer. When the two nearest
        are within ``tie_margin_m`` of each other (one obstacle dead ahead, seen by DR1
        and DL1 alike), the next-nearest readings of each side decide, then the third
        (our reading of "compare the distances on the left and on the right"). When
        all three tie (both sides free) the paper turns "according to the desired
        trajectory": the side the goal is on, or ``default_side`` when the goal is
        within ``straight_ahead_deg`` of straight ahead.
        """
        p = self.params
        right, left = side_readings(obs, "right"), side_readings(obs, "left")
        seen = f"min(DR)={min(right):.2f} m, min(DL)={min(left):.2f} m"
        for k, (r, lft) in enumerate(zip(sorted(right), sorted(left), strict=True)):
            if abs(r - lft) >= p.tie_margin_m:
                side = "left" if lft > r else "right"
                order = ("", "; a tie, the next nearest decide", "; the third nearest decide")[k]
                return side, f"R2 assess: {seen}{order}; the {side} is freer"
        err = heading_error(obs)
        if abs(err) > math.radians(p.straight_ahead_deg):
            side = "left" if err > 0 else "right"
            return side, f"R2 assess: {seen}, a tie; the goal is to the {side}"
        return p.default_side, f"R2 assess: {seen}, a tie, goal ahead; default {p.default_side}"

    def _seek_goal(self, obs: Observation) -> MotionCommand:
        """R4: steer for the goal (:func:`~hexakit.iwa.goal.steer_for_goal`: proportional,
        capped at the turn rate, slower as cos² of the heading error)."""
        p = self.params
        return steer_for_goal(obs, p.speed_mps, p.heading_gain_per_s, p.turn_rate_radps)

    def _turn_command(self) -> MotionCommand:
        sign = 1.0 if self.memory.mode is Mode.TURN_LEFT else -1.0
        return MotionCommand(wz=sign * self.params.turn_rate_radps)

    def _sidestep_command(self, toward: str) -> MotionCommand:
        p = self.params
        sign = 1.0 if toward == "left" else -1.0
        return MotionCommand(
            vx=p.sidestep_forward_fraction * p.speed_mps, vy=sign * p.sidestep_speed_mps
        )


@cache
def _sources(cls: Any, rule: str) -> frozenset[Mode]:  # cls: a PaperIWA class
    """:meth:`PaperIWA.sources`, kept per class and rule (keyed by the class, which hashes
    at once: a key of the table itself would hash its every row at every decision)."""
    return frozenset(t.from_mode for t in cls.TRANSITIONS if t.rule == rule)


def demo(controller: PaperIWA) -> None:  # pragma: no cover - a demonstration for students
    """Print the mode and command of each rule on made-up readings."""
    names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    cases = {
        "all clear": [1, 1, 1, 1, 1, 1, 1],
        "front blocked, right nearer": [0.4, 0.5, 0.6, 1, 1, 1, 1],
        "front blocked, left nearer": [0.4, 1, 1, 1, 0.5, 0.6, 1],
        "front blocked, both sides free": [0.4, 1, 1, 1, 1, 1, 1],
        "front critical": [0.2, 1, 1, 1, 1, 1, 1],
        "right side too close": [1, 1, 0.15, 1, 1, 1, 1],
    }
    for label, d in cases.items():
        controller.reset()
        obs = Observation(0.0, np.array(d, float), names, (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
        cmd = controller.decide(obs)
        path = " > ".join(e.to_mode for e in controller.events) or controller.state
        print(f"{label:<32} → {path:<22} vx={cmd.vx:+.2f} vy={cmd.vy:+.2f} wz={cmd.wz:+.2f}")


if __name__ == "__main__":  # pragma: no cover
    demo(PaperIWA())


__all__ = [
    "MODES",
    "PAPER_TRANSITIONS",
    "SIDE_SENSORS",
    "IWAMemory",
    "IWAPaperParams",
    "Mode",
    "PaperIWA",
    "Transition",
    "TransitionError",
    "other_side",
    "rule_of",
    "side_readings",
    "transitions",
    "turn_mode",
]
