"""The dynamic window approach (``dwa``), on the paper's sensors and the gait's limits.

Reference: D. Fox, W. Burgard and S. Thrun, "The dynamic window approach to collision
avoidance", *IEEE Robotics & Automation Magazine* 4(1), 23-33 (1997).

Each decision searches the robot's velocities (v forward, ω turn rate) directly:

1. **The dynamic window.** Only velocities reachable within one control period Δt from
   the current ones under the gait's acceleration limits (the slew rates of
   :class:`~hexakit.gait.GaitConfig`, in :data:`~hexakit.iwa.limits.GAIT_LIMITS`)::

       V_d = [v − a·Δt, v + a·Δt] × [ω − α·Δt, ω + α·Δt],

   cut to 0 <= v <= ``max_speed_mps`` and |ω| <= ``max_turn_rate_radps`` (both inside
   the gait's velocity limits). The current velocity is the last command (the gait
   follows it at those very rates).
2. **The obstacles** are the sensors' hit points of the last ``memory_readings``
   decisions, kept in the world frame (each reading moved there by the pose it was
   taken at) and brought into today's body frame. A hit is spread across its sensor's
   cone at the reading's distance (:meth:`~hexakit.iwa.interface.Observation.hit_points`,
   with the sensors' geometry from the observation).
3. **Admissible velocities.** Each (v, ω) is a circular arc of curvature ω/v, looked
   along for ``lookahead_m``. dist(v, ω) is the path length before the robot's circle
   (``robot_radius_m`` + ``margin_m``) touches an obstacle point (``lookahead_m`` when
   it does not); the pair is admissible when the robot can stop before that:
   v <= √(2·dist·a). Standing still (v = 0, turning in place) is admissible unless the
   robot is already in contact.
4. **The objective**, maximised over the admissible pairs::

       G(v, ω) = α·heading(v, ω) + β·dist(v, ω) + γ·velocity(v, ω),

   heading = 1 − |goal bearing| / π where the arc is after ``heading_time_s``;
   dist = dist / ``lookahead_m`` (standing still: the clearance now over
   ``clearance_cap_m``); velocity = v / max speed. Each term is in [0, 1], as in the
   paper after normalising.

When no pair is admissible, or the best is to stand still, the robot turns in place
toward the side with more room (Fox et al. rotate in that case too). A DWA is a local
method: it can stop in a local minimum (a dead end facing the goal); it is a baseline
here, not a cure.
"""

from __future__ import annotations

import functools
import math
from collections import deque
from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.goal import goal_distance
from hexakit.iwa.interface import ModeEvent, Observation
from hexakit.iwa.limits import GAIT_LIMITS, WALKING
from hexakit.planar import to_body, to_body_xy

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class DWAParams:
    """The dynamic window's parameters (SI units).

    Attributes
    ----------
    max_speed_mps : float, m/s
        Top forward speed (0.1 m/s, the IWA's, so that the table compares strategies
        and not speeds; at most the gait's limit).
    max_turn_rate_radps : float, rad/s
        Top turn rate (0.5 rad/s, the IWA's).
    control_period_s : float, s
        Δt of the window before two decisions have given it (the sensors' 20 Hz).
    speed_samples, turn_samples : int
        Velocities tried across the window (5 × 11 arcs).
    lookahead_m : float, m
        How far along each arc its dist term looks (0.8 m: most of the sensors' range).
    arc_steps : int
        Points per arc (16: one every 5 cm).
    heading_time_s : float, s
        The heading term is scored where the arc is after this long (1 s: Fox et al.
        score it after the next interval; far along, a turning arc has circled).
    robot_radius_m : float, m
        The robot's collision circle (the PhantomX's, ``hexakit.world.robot_radius``).
    margin_m : float, m
        Extra clearance kept (0.03 m: the hit points' error on a slanted face).
    clearance_cap_m : float, m
        Standing still, clearance beyond this scores as free (0.5 m: half the range).
    heading_weight, clearance_weight, speed_weight : float
        α, β, γ of the objective (1.0, 0.8, 0.2: heading leads, clearance nearly as
        much, speed breaks ties; Fox et al. weight heading most too).
    memory_readings : int
        Decisions whose hit points make the obstacle set (20: one second at 20 Hz,
        long enough for a side sensor's hit to outlast the body passing it).
    spread_deg : float, deg
        A hit is spread across its sensor's cone, a point every 10° or less: the sensor
        says only that something is that far somewhere in its cone. (On the centre
        line, a wide front cone's hit would turn with the robot and never be passed.)
    """

    max_speed_mps: float = WALKING.speed_mps
    max_turn_rate_radps: float = WALKING.turn_rate_radps
    control_period_s: float = 0.05
    speed_samples: int = 5
    turn_samples: int = 11
    lookahead_m: float = 0.8
    arc_steps: int = 16
    heading_time_s: float = 1.0
    robot_radius_m: float = 0.266
    margin_m: float = 0.03
    clearance_cap_m: float = 0.5
    heading_weight: float = 1.0
    clearance_weight: float = 0.8
    speed_weight: float = 0.2
    memory_readings: int = 5
    spread_deg: float = 10.0

    @functools.cached_property
    def spread_rad(self) -> float:
        """``spread_deg`` in radians (worked out once: the parameters are frozen)."""
        return math.radians(self.spread_deg)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)):
                raise InputError(f"DWAParams.{f.name} must be a number, got {v!r}")
            if v < 0 or (v == 0 and f.name not in ("margin_m", "speed_weight")):
                raise InputError(f"DWAParams.{f.name} must be positive, got {v!r}")
        for name in ("speed_samples", "turn_samples", "arc_steps", "memory_readings"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 2:
                raise InputError(f"DWAParams.{name} must be a whole number >= 2")
        if self.max_speed_mps > GAIT_LIMITS.max_vx_mps:
            raise InputError(
                f"DWAParams.max_speed_mps must be at most {GAIT_LIMITS.max_vx_mps} m/s (the gait's)"
            )
        if self.max_turn_rate_radps > GAIT_LIMITS.max_wz_radps:
            raise InputError(
                f"DWAParams.max_turn_rate_radps must be at most {GAIT_LIMITS.max_wz_radps} rad/s"
            )


def arcs(v: FloatArray, w: FloatArray, t: FloatArray) -> FloatArray:
    """Body-frame points ``(..., len(t), 3)`` (x, y, yaw) of circular arcs from the origin.

    A unicycle at constant (v, ω) from (0, 0, 0): x = v·sin(ωt)/ω, y = v·(1 − cos ωt)/ω,
    yaw = ωt (the straight line x = v·t when ω = 0). ``v`` and ``w`` broadcast.
    """
    v, w = np.asarray(v, float)[..., None], np.asarray(w, float)[..., None]
    th = w * t
    small = np.abs(w) < 1e-9
    safe = np.where(small, 1.0, w)
    x = np.where(small, v * t, v * np.sin(th) / safe)
    y = np.where(small, 0.5 * v * w * t * t, v * (1.0 - np.cos(th)) / safe)
    return np.stack(np.broadcast_arrays(x, y, th), axis=-1)


def touching(path_xy: FloatArray, points_xy: FloatArray, reach_m: float) -> BoolArray:
    """Whether the robot's circle at each path point touches an obstacle point (reference).

    ``path_xy`` ``(..., 2)`` and ``points_xy`` ``(k, 2)`` are in one frame (m): True where
    the nearest point is within ``reach_m`` (the robot's radius and margin), i.e.
    min over the points of ``hypot(q − p)`` − reach <= 0. No points: nothing touches.
    :func:`touching_fast` gives the same booleans faster; the loop runs that.
    """
    if len(points_xy) == 0:
        return np.zeros(path_xy.shape[:-1], dtype=bool)
    d = np.hypot(path_xy[..., 0, None] - points_xy[:, 0], path_xy[..., 1, None] - points_xy[:, 1])
    return np.asarray(d.min(axis=-1) - reach_m <= 0.0)


_SAFE_SCALE = 1e100  # below it nothing squared here overflows or is lost in underflow


def touching_fast(path_xy: FloatArray, points_xy: FloatArray, reach_m: float) -> BoolArray:
    """:func:`touching`, bit for bit, without a square root per pair (a fast path).

    The squared distances come from one matrix product, |q − p|² = |q|² − 2 q·p + |p|²,
    and only their minimum over the points is compared with reach². Computed so, each
    is within ~8ε·(|q| + |p|)² of the exact value (ε = 2⁻⁵³, any order of summation);
    a minimum farther than ``band`` (a thousand times that bound, plus 1e-9·reach²) from
    reach² decides as :func:`touching` does, since ``np.hypot`` is within an ulp or two
    of the exact distance. The few path points nearer the threshold than that, and any
    input that is not finite or is beyond ``1e100`` m in size, go to the reference.
    """
    if len(points_xy) == 0:
        return np.zeros(path_xy.shape[:-1], dtype=bool)
    q = path_xy.reshape(-1, 2)
    q_max = float(np.abs(q).max()) if len(q) else 0.0
    p_max = float(np.abs(points_xy).max())
    if not (q_max + p_max < _SAFE_SCALE and 1.0 / _SAFE_SCALE < reach_m < _SAFE_SCALE):
        return touching(path_xy, points_xy, reach_m)  # NaN, inf or extreme sizes
    p2 = np.einsum("ij,ij->i", points_xy, points_xy)  # |p|², (k,)
    nearest2 = (q @ (-2.0 * points_xy.T) + p2).min(axis=-1) + np.einsum("ij,ij->i", q, q)
    r2 = reach_m * reach_m
    band = 1e-12 * (2.0 * (q_max + p_max)) ** 2 + 1e-9 * r2
    inside: BoolArray = nearest2 < r2 - band
    unsure = np.flatnonzero(~inside & ~(nearest2 > r2 + band))
    if len(unsure):
        inside[unsure] = touching(q[unsure], points_xy, reach_m)
    return inside.reshape(path_xy.shape[:-1])


class DWA:
    """The dynamic window approach (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> dwa = DWA()
    >>> names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    >>> clear = Observation(0.0, np.ones(7), names, (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
    >>> cmd = dwa.decide(clear)                # free, goal ahead: speed up straight on
    >>> round(cmd.vx, 3), cmd.wz, dwa.state
    (0.05, 0.0, 'DWA')
    """

    name: ClassVar[str] = "dwa"
    summary: ClassVar[str] = (
        "the dynamic window approach (Fox, Burgard & Thrun 1997) on the sensors' hit points"
    )
    Params: ClassVar[type] = DWAParams

    def __init__(self, params: DWAParams | None = None) -> None:
        self.params = params if params is not None else DWAParams()
        self.reset()

    def reset(self) -> None:
        """Forget the run: at rest, no obstacles remembered."""
        self.velocity = (0.0, 0.0)  # (v m/s, ω rad/s): the last command
        self.obstacles: deque[FloatArray] = deque(maxlen=self.params.memory_readings)
        self.events: list[ModeEvent] = []
        self._state = "DWA"
        self._last_t: float | None = None

    @property
    def state(self) -> str:
        """``DWA`` (an arc chosen), ``ROTATE`` (none admissible) or ``AT_GOAL``."""
        return self._state

    def _set_state(self, state: str, obs: Observation, cause: str) -> None:
        if state != self._state:
            self.events.append(ModeEvent(obs.time_s, self._state, state, cause))
            self._state = state

    def window(self, dt: float) -> tuple[FloatArray, FloatArray]:
        """The speeds (m/s) and turn rates (rad/s) tried: the dynamic window, sampled."""
        p, lim = self.params, GAIT_LIMITS
        v0, w0 = self.velocity
        dv, dw = lim.max_linear_accel_mps2 * dt, lim.max_angular_accel_radps2 * dt
        v = np.linspace(max(0.0, v0 - dv), min(p.max_speed_mps, v0 + dv), p.speed_samples)
        lo, hi = max(-p.max_turn_rate_radps, w0 - dw), min(p.max_turn_rate_radps, w0 + dw)
        w = np.unique(np.r_[np.linspace(lo, hi, p.turn_samples), 0.0 if lo <= 0 <= hi else lo])
        return np.unique(v), w

    def obstacle_points(self, obs: Observation) -> FloatArray:
        """The remembered hit points ``(k, 2)``, m, in the body frame of ``obs``."""
        if not self.obstacles:
            return np.zeros((0, 2))
        return to_body(np.concatenate(list(self.obstacles)), obs.pose)

    def decide(self, obs: Observation) -> MotionCommand:
        """Choose (v, ω) in the dynamic window (module docstring, steps 1-4)."""
        p, lim = self.params, GAIT_LIMITS
        if goal_distance(obs) <= obs.goal[2]:
            self._set_state("AT_GOAL", obs, "goal reached")
            self.velocity = (0.0, 0.0)
            return MotionCommand.stop()
        dt = p.control_period_s if self._last_t is None else max(obs.time_s - self._last_t, 1e-3)
        self._last_t = obs.time_s
        self.obstacles.append(obs.hit_points(p.spread_rad))
        pts = self.obstacle_points(obs)

        v, w = self.window(dt)
        V, W = np.meshgrid(v, w, indexing="ij")
        # Each arc by its path length s (Fox et al.'s dist does not depend on the speed):
        # the curve of curvature ω/v, points every lookahead/steps metres.
        s_grid = np.linspace(p.lookahead_m / p.arc_steps, p.lookahead_m, p.arc_steps)
        moving = V > 0
        t_of_s = s_grid / np.where(moving, V, 1.0)[..., None]  # (nv, nw, steps), s
        path = arcs(V, W, t_of_s)  # (nv, nw, steps, 3); standing still: no path (below)
        reach = p.robot_radius_m + p.margin_m
        touch = touching_fast(path[..., :2], pts, reach)  # (nv, nw, steps)
        now = float(np.hypot(pts[:, 0], pts[:, 1]).min() - reach) if len(pts) else math.inf
        first = np.where(touch.any(axis=-1), touch.argmax(axis=-1), -1)
        s_touch = np.where(first > 0, s_grid[np.maximum(first - 1, 0)], 0.0)
        dist = np.where(first >= 0, s_touch, p.lookahead_m)  # free path length, m
        admissible = np.sqrt(2.0 * dist * lim.max_linear_accel_mps2) >= V
        # Standing still (turning in place) is admissible unless already in contact.
        admissible = np.where(moving, admissible, now > 0.0)

        bx, by = to_body_xy(obs.goal[0], obs.goal[1], obs.pose)  # the goal, body frame
        then = arcs(V, W, np.array([p.heading_time_s]))[..., 0, :]  # pose after that time
        bearing = np.arctan2(by - then[..., 1], bx - then[..., 0]) - then[..., 2]
        heading = 1.0 - np.abs(np.arctan2(np.sin(bearing), np.cos(bearing))) / math.pi
        still = np.clip(now, 0.0, p.clearance_cap_m) / p.clearance_cap_m
        clear_score = np.where(moving, dist / p.lookahead_m, still)
        speed_score = V / p.max_speed_mps
        G = (
            p.heading_weight * heading
            + p.clearance_weight * clear_score
            + p.speed_weight * speed_score
        )
        G = np.where(admissible, G, -np.inf)

        best = np.unravel_index(int(np.argmax(G)), G.shape)
        standing = np.isfinite(G).any() and V[best] == 0.0 and abs(W[best]) < 1e-9
        if not np.isfinite(G).any() or standing:
            left = pts[:, 1] > 0
            room_left = np.hypot(*pts[left].T).min() if left.any() else math.inf
            room_right = np.hypot(*pts[~left].T).min() if (~left).any() else math.inf
            sign = 1.0 if room_left >= room_right else -1.0
            wz = sign * min(
                p.max_turn_rate_radps, abs(self.velocity[1]) + lim.max_angular_accel_radps2 * dt
            )
            self._set_state("ROTATE", obs, f"no admissible arc (clearance {now:.2f} m)")
            self.velocity = (0.0, wz)
            return MotionCommand(wz=wz)
        i, j = best
        self._set_state("DWA", obs, f"arc v={V[i, j]:.3f} m/s, w={W[i, j]:.2f} rad/s admissible")
        self.velocity = (float(V[i, j]), float(W[i, j]))
        return MotionCommand(vx=self.velocity[0], wz=self.velocity[1])
