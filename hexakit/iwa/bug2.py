"""Bug2 (Lumelsky & Stepanov), on the paper's seven proximity sensors (``bug2``).

Reference: V. J. Lumelsky and A. A. Stepanov, "Path-planning strategies for a point
mobile automaton moving amidst unknown obstacles of arbitrary shape", *Algorithmica* 2
(1987), 403-430; the procedure as V. J. Lumelsky, *Sensing, Intelligence, Motion*
(Wiley, 2006), §3.3.2, states it:

  1. From the start (or the last leave point), move along the M-line, the straight line
     from the start S to the target T, until (a) T is reached: stop; or (b) an obstacle
     is met: define the hit point H; go to 2.
  2. Follow the obstacle boundary in the accepted local direction until (a) T is
     reached: stop; (b) the M-line is met at a point Q with d(Q, T) < d(H, T), and the
     straight line from Q to T does not cross the obstacle at Q: leave at Q; go to 1;
     or (c) the robot returns to H, having gone round the obstacle: T cannot be
     reached; stop.

On this robot: "meeting" an obstacle is the front reading falling below
``hit_distance_m`` (the IWA's Dmin, so the two compare on equal terms); the accepted
local direction is ``turn_side`` (turning left keeps the obstacle on the right); the
boundary is followed with :func:`hexakit.iwa.boundary.follow_boundary`, the routine the
IWA uses, except past the end of a face: once the front-side sensors X1 and X2 see
nothing, the robot takes the corner on a forward arc toward the boundary, of radius
``corner_radius_m`` about a point beside it (where the corner is while following at
``follow_distance_m``), until a side sensor finds the next face. (``follow_boundary``
walks straight on while the rear-side X3 still sees the corner, and X3, looking 45°
back, sees it until it is out of range; then it turns in place, and round a small
obstacle or the end of a thin wall it finds nothing from there and turns for ever.
The IWA gives such a boundary up as lost; Bug2 must not leave it.) A face ahead while
following is turned away from in place (the same local direction); "the line to T does
not cross the obstacle at Q" is the sensors looking toward the goal reading clear
(:func:`~hexakit.iwa.boundary.goal_direction_clear`). Side readings below ``ds_min_m``
are stepped away from (a body, unlike a point, can graze). Returning to H is within
``hit_radius_m`` after ``loop_min_travel_m`` of following.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from enum import Enum
from typing import ClassVar

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.boundary import follow_boundary, goal_direction_clear
from hexakit.iwa.goal import goal_distance, steer_for_goal
from hexakit.iwa.interface import ModeEvent, Observation
from hexakit.iwa.limits import GAIT_LIMITS, WALKING
from hexakit.iwa.paper import side_readings


class Bug2Mode(Enum):
    """Bug2's modes."""

    GO_TO_GOAL = "GO_TO_GOAL"
    """Step 1: along the M-line (steering for the goal)."""
    TURN = "TURN"
    """At a hit point or a face ahead: turning in place in the local direction."""
    FOLLOW = "FOLLOW"
    """Step 2: following the boundary."""
    TRAPPED = "TRAPPED"
    """Step 2(c): back at the hit point; the goal cannot be reached. Stopped."""
    AT_GOAL = "AT_GOAL"
    """Steps 1(a), 2(a): stopped at the goal."""


@dataclass(frozen=True)
class Bug2Params:
    """Bug2's parameters (SI units).

    Attributes
    ----------
    speed_mps : float, m/s
        Speed along the M-line (the IWA's).
    follow_speed_mps : float, m/s
        Speed along a boundary (the IWA's).
    turn_rate_radps : float, rad/s
        Turn rate in place, and the cap when steering (the IWA's).
    heading_gain_per_s : float, 1/s
        Turn rate per radian of heading error toward the goal (the IWA's).
    hit_distance_m : float, m
        A front reading below this is meeting an obstacle (the IWA's Dmin, 0.45 m).
    clear_margin_m : float, m
        A turn ends when the front is this much beyond ``hit_distance_m`` (the IWA's
        hysteresis, 0.08 m).
    turn_side : "left" or "right"
        The accepted local direction: the turn at a hit point (left: obstacle on the right).
    follow_distance_m : float, m
        Side reading kept while following (the IWA's, 0.35 m).
    follow_gain_radps_per_m : float, rad/(s·m)
        Steering toward the boundary per metre beyond ``follow_distance_m``.
    follow_steer_fraction : float
        Steering cap while following, as a fraction of ``turn_rate_radps``.
    turn_beside_deg : float, deg
        A turn ends once the obstacle is beside, or after this much turning (80°).
    ds_min_m : float, m
        A side reading below this is stepped away from (the IWA's Dsmin, 0.22 m).
    sidestep_speed_mps : float, m/s
        Crab speed of that step.
    sidestep_forward_fraction : float
        Fraction of ``follow_speed_mps`` kept forward during that step (0.5, the IWA's).
    mline_tolerance_m : float, m
        How near the M-line counts as on it (0.06 m: a decision's walk).
    leave_progress_m : float, m
        d(Q) must be below d(H) by this much (0.10 m: more than the sensors' jitter).
    hit_radius_m : float, m
        Within this of H counts as back at H (0.3 m).
    loop_min_travel_m : float, m
        Following at least this far before "back at H" counts (1.0 m: more than the
        turn at H moves the body).
    corner_radius_m : float, m
        Radius of the arc (body centre) on which a corner is rounded once X1 and X2 see
        nothing, at ``follow_speed_mps`` (0.45 m: ``follow_distance_m`` plus the 0.10 m
        from the body's centre to the side sensors, so the corner stays near the arc's
        centre). Its turn rate, follow_speed_mps / corner_radius_m, is at most
        ``turn_rate_radps``.
    """

    speed_mps: float = WALKING.speed_mps
    follow_speed_mps: float = WALKING.follow_speed_mps
    turn_rate_radps: float = WALKING.turn_rate_radps
    heading_gain_per_s: float = WALKING.heading_gain_per_s
    hit_distance_m: float = 0.45
    clear_margin_m: float = 0.08
    turn_side: str = "left"
    follow_distance_m: float = 0.35
    follow_gain_radps_per_m: float = 3.0
    follow_steer_fraction: float = 0.5
    turn_beside_deg: float = 80.0
    ds_min_m: float = 0.22
    sidestep_speed_mps: float = WALKING.sidestep_speed_mps
    sidestep_forward_fraction: float = 0.5
    mline_tolerance_m: float = 0.06
    leave_progress_m: float = 0.10
    hit_radius_m: float = 0.3
    loop_min_travel_m: float = 1.0
    corner_radius_m: float = 0.45

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, str):
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InputError(f"Bug2Params.{f.name} must be a number >= 0, got {v!r}")
            if v == 0 and f.name not in ("clear_margin_m", "leave_progress_m"):
                raise InputError(f"Bug2Params.{f.name} must be positive, got {v!r}")
        if self.turn_side not in ("left", "right"):
            raise InputError(
                f"Bug2Params.turn_side must be 'left' or 'right', got {self.turn_side!r}"
            )
        if max(self.follow_steer_fraction, self.sidestep_forward_fraction) > 1:
            raise InputError("Bug2Params: the fractions must be <= 1")
        lim = GAIT_LIMITS
        if max(self.speed_mps, self.follow_speed_mps) > lim.max_vx_mps:
            raise InputError(f"Bug2Params: speeds must be at most {lim.max_vx_mps} m/s")
        if self.turn_rate_radps > lim.max_wz_radps or self.sidestep_speed_mps > lim.max_vy_mps:
            raise InputError("Bug2Params: turn rate or crab speed beyond the gait's limits")
        if self.follow_speed_mps > self.turn_rate_radps * self.corner_radius_m:
            raise InputError(
                "Bug2Params: the corner arc turns at follow_speed_mps / corner_radius_m = "
                f"{self.follow_speed_mps / self.corner_radius_m:.3g} rad/s, more than "
                f"turn_rate_radps = {self.turn_rate_radps:g}; allowed: corner_radius_m >= "
                f"{self.follow_speed_mps / self.turn_rate_radps:.3g} m (or a higher "
                "turn_rate_radps, a lower follow_speed_mps)"
            )


class Bug2:
    """Bug2 on the seven sensors (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> bug = Bug2()
    >>> names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    >>> wall = Observation(0.0, np.array([0.4, 1, 1, 1, 1, 1, 1.0]), names,
    ...                    (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
    >>> bug.decide(wall).wz, bug.state, bug.hit
    (0.5, 'TURN', (0.0, 0.0, 5.0))
    """

    name: ClassVar[str] = "bug2"
    summary: ClassVar[str] = (
        "Bug2 (Lumelsky & Stepanov 1987): M-line, boundary following, leave at the M-line"
    )
    Params: ClassVar[type] = Bug2Params

    def __init__(self, params: Bug2Params | None = None) -> None:
        self.params = params if params is not None else Bug2Params()
        self.reset()

    def reset(self) -> None:
        """Forget the run."""
        self.mode = Bug2Mode.GO_TO_GOAL
        self.events: list[ModeEvent] = []
        self.start: tuple[float, float] | None = None
        self.hit: tuple[float, float, float] | None = None  # H: x, y (world, m), d(H, T)
        self.travel_m = 0.0
        self._last: tuple[float, float] | None = None
        self._turn_start_yaw = 0.0

    @property
    def state(self) -> str:
        """The current mode's name."""
        return self.mode.value

    @property
    def follow_side(self) -> str:
        """Where the boundary is while following: opposite the turn side."""
        return "right" if self.params.turn_side == "left" else "left"

    def _enter(self, mode: Bug2Mode, obs: Observation, cause: str) -> None:
        if mode is not self.mode:
            self.events.append(ModeEvent(obs.time_s, self.mode.value, mode.value, cause))
            self.mode, self._turn_start_yaw = mode, obs.pose[2]

    def decide(self, obs: Observation) -> MotionCommand:
        """One decision: the step of the procedure the robot is in."""
        p = self.params
        x, y, _ = obs.pose
        if self.start is None:
            self.start = (x, y)
        if self._last is not None:
            self.travel_m += math.hypot(x - self._last[0], y - self._last[1])
        self._last = (x, y)
        dist = goal_distance(obs)
        front = obs.reading("front")
        if self.mode is not Bug2Mode.AT_GOAL and dist <= obs.goal[2]:
            self._enter(Bug2Mode.AT_GOAL, obs, f"1a/2a: goal {dist:.2f} m away")
        if self.mode in (Bug2Mode.AT_GOAL, Bug2Mode.TRAPPED):
            return MotionCommand.stop()

        if self.mode is Bug2Mode.GO_TO_GOAL:
            if front < p.hit_distance_m:
                self.hit, self.travel_m = (x, y, dist), 0.0
                self._enter(Bug2Mode.TURN, obs, f"1b: hit point, D={front:.2f} m")
                return self._turn()
            return self._seek_goal(obs)

        side = self.follow_side
        wall = self._side(obs, side)
        if self.mode is Bug2Mode.TURN:
            turned = abs(math.remainder(obs.pose[2] - self._turn_start_yaw, math.tau))
            beside = min(wall[0], wall[1]) < obs.range_m - 1e-9
            beside = beside or turned >= math.radians(p.turn_beside_deg)
            if front < p.hit_distance_m + p.clear_margin_m or not beside:
                return self._turn()
            self._enter(Bug2Mode.FOLLOW, obs, f"2: boundary on the {side}; follow it")

        # Step 2: following.
        if self.hit is None:  # following from the first decision: here is H
            self.hit = (x, y, dist)
        hx, hy, hd = self.hit
        if front < p.hit_distance_m:
            self._enter(Bug2Mode.TURN, obs, f"2: a face ahead, D={front:.2f} m")
            return self._turn()
        if self.travel_m >= p.loop_min_travel_m and math.hypot(x - hx, y - hy) <= p.hit_radius_m:
            self._enter(Bug2Mode.TRAPPED, obs, f"2c: back at H ({hx:.2f}, {hy:.2f})")
            return MotionCommand.stop()
        if dist < hd - p.leave_progress_m and self._on_mline(obs) and self._goal_free(obs):
            self._enter(Bug2Mode.GO_TO_GOAL, obs, f"2b: leave point, d={dist:.2f} < d(H)={hd:.2f}")
            return self._seek_goal(obs)
        away = self._side(obs, "left" if side == "right" else "right")
        if min(wall) < p.ds_min_m and min(wall) <= min(away):
            return self._step(away_from=side)
        if min(away) < p.ds_min_m:
            return self._step(away_from="left" if side == "right" else "right")
        if min(wall[0], wall[1]) >= obs.range_m - 1e-9:  # X1, X2 past the face's end
            return self._round_corner(side)
        return follow_boundary(
            wall,
            side,
            obs.range_m,
            follow_distance_m=p.follow_distance_m,
            speed_mps=p.follow_speed_mps,
            gain_radps_per_m=p.follow_gain_radps_per_m,
            max_steer_radps=p.follow_steer_fraction * p.turn_rate_radps,
            corner_turn_radps=p.turn_rate_radps,
        )

    # ----------------------------------------------------------- helpers
    @staticmethod
    def _side(obs: Observation, side: str) -> tuple[float, float, float]:
        return side_readings(obs, side)

    def _on_mline(self, obs: Observation) -> bool:
        """On the line from the start S to the target T, within ``mline_tolerance_m``."""
        (gx, gy, _), (x, y, _) = obs.goal, obs.pose
        sx, sy = self.start if self.start is not None else (x, y)
        length = math.hypot(gx - sx, gy - sy)
        if length < 1e-9:
            return True
        off = abs((gx - sx) * (y - sy) - (gy - sy) * (x - sx)) / length
        return off <= self.params.mline_tolerance_m

    def _goal_free(self, obs: Observation) -> bool:
        """The line to the goal does not cross the obstacle here: the sensors toward the
        goal see nothing within the hit distance plus the margin."""
        return goal_direction_clear(obs, self.params.hit_distance_m + self.params.clear_margin_m)

    def _seek_goal(self, obs: Observation) -> MotionCommand:
        p = self.params
        return steer_for_goal(obs, p.speed_mps, p.heading_gain_per_s, p.turn_rate_radps)

    def _turn(self) -> MotionCommand:
        sign = 1.0 if self.params.turn_side == "left" else -1.0
        return MotionCommand(wz=sign * self.params.turn_rate_radps)

    def _round_corner(self, side: str) -> MotionCommand:
        """Past the end of a face: forward at ``follow_speed_mps`` on an arc of
        ``corner_radius_m`` toward the boundary on ``side`` (body frame, REP 103)."""
        p = self.params
        toward = 1.0 if side == "left" else -1.0
        return MotionCommand(
            vx=p.follow_speed_mps, wz=toward * p.follow_speed_mps / p.corner_radius_m
        )

    def _step(self, away_from: str) -> MotionCommand:
        p = self.params
        sign = -1.0 if away_from == "left" else 1.0
        return MotionCommand(
            vx=p.sidestep_forward_fraction * p.follow_speed_mps, vy=sign * p.sidestep_speed_mps
        )
