"""The go-to-goal baseline: steer for the goal, avoid nothing.

It turns toward the goal (proportional on the heading error, capped at the turn rate),
walks forward at ``speed_mps`` when roughly facing it (slowing as the error grows), and
stops inside the goal's radius. It ignores every sensor: the baseline the Intelligent
Walking Algorithm is measured against.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.interface import Observation
from hexakit.iwa.limits import WALKING


def heading_error(obs: Observation) -> float:
    """Angle (rad, in (−π, π]) from the body's heading to the direction of the goal."""
    x, y, yaw = obs.pose
    gx, gy, _ = obs.goal
    err = math.atan2(gy - y, gx - x) - yaw
    return math.atan2(math.sin(err), math.cos(err))


def goal_distance(obs: Observation) -> float:
    """Distance (m) from the body centre to the goal's centre."""
    return math.hypot(obs.goal[0] - obs.pose[0], obs.goal[1] - obs.pose[1])


def clip(x: float, lo: float, hi: float) -> float:
    """``x`` limited to [``lo``, ``hi``]: ``float(np.clip(x, lo, hi))`` for one float, in
    plain Python (numpy's rule, bit for bit: max with ``lo`` first, then min with ``hi``;
    a tie keeps ``x``, signed zeros included; an ``x`` of NaN stays NaN). The bounds are
    numbers, not NaN. Numpy on one number costs microseconds."""
    above = lo if x < lo else x
    return hi if above > hi else above


def steer_for_goal(
    obs: Observation, speed_mps: float, gain_per_s: float, max_turn_radps: float
) -> MotionCommand:
    """Walk toward the goal: turn rate ``gain_per_s`` × heading error, capped at
    ``max_turn_radps``; forward speed ``speed_mps`` × cos² of the error (full speed facing
    the goal, none at 90° and beyond). Body frame, REP 103 (``wz`` > 0 turns left)."""
    err = heading_error(obs)
    wz = max(-max_turn_radps, min(max_turn_radps, gain_per_s * err))
    vx = speed_mps * math.cos(err) ** 2 if abs(err) < math.pi / 2 else 0.0
    return MotionCommand(vx=vx, wz=wz)


@dataclass(frozen=True)
class GoToGoalParams:
    """The go-to-goal baseline's parameters.

    Attributes
    ----------
    speed_mps : float, m/s
        Forward speed when facing the goal.
    turn_rate_radps : float, rad/s
        The largest turn rate it asks for.
    heading_gain : float, 1/s
        Turn rate per radian of heading error.
    facing_tolerance_rad : float, rad
        Within this heading error the state reads FORWARD, beyond it TURN_TO_GOAL.
    """

    speed_mps: float = WALKING.speed_mps
    turn_rate_radps: float = WALKING.turn_rate_radps
    heading_gain: float = WALKING.heading_gain_per_s
    facing_tolerance_rad: float = 0.3

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"{f.name} must be a positive number, got {v!r}")


class GoToGoal:
    """Steer for the goal; no obstacle avoidance (the baseline)."""

    name: ClassVar[str] = "go-to-goal"
    summary: ClassVar[str] = "steer straight for the goal and avoid nothing (the baseline)"
    Params: ClassVar[type[GoToGoalParams]] = GoToGoalParams

    def __init__(self, params: GoToGoalParams | None = None) -> None:
        self.params = params if params is not None else GoToGoalParams()
        self._state = "FORWARD"

    def reset(self) -> None:
        self._state = "FORWARD"

    @property
    def state(self) -> str:
        return self._state

    def decide(self, obs: Observation) -> MotionCommand:
        p = self.params
        if goal_distance(obs) <= obs.goal[2]:
            self._state = "AT_GOAL"
            return MotionCommand.stop()
        err = heading_error(obs)
        self._state = "FORWARD" if abs(err) < p.facing_tolerance_rad else "TURN_TO_GOAL"
        return steer_for_goal(obs, p.speed_mps, p.heading_gain, p.turn_rate_radps)


@dataclass
class FixedCommand:
    """A controller that always sends one command: for demonstrations and figures, and for
    measuring the gait and the body (a walk at a set speed, a crouch, a step height)
    without any decision in the way. Its parameters are the command (a log records it);
    with ``record=True`` it keeps every observation it is given in :attr:`seen`."""

    command: MotionCommand
    name: str = "fixed"
    record: bool = False
    seen: list[Observation] = dataclasses.field(default_factory=list, repr=False, compare=False)

    @property
    def params(self) -> MotionCommand:
        """The command it sends."""
        return self.command

    def reset(self) -> None:
        """Forget the observations seen."""
        self.seen.clear()

    @property
    def state(self) -> str:
        return "FIXED"

    def decide(self, obs: Observation) -> MotionCommand:
        """The command, whatever ``obs`` says."""
        if self.record:
            self.seen.append(obs)
        return self.command
