"""The map-and-plan navigator: build a map from the seven sensors, plan on it, follow it.

Each observation, in this order (:meth:`Navigator.decide`):

  M   **Map.** Every planar sensor's reading goes into an occupancy grid in the world
      frame by the sonar cone model (:mod:`hexakit.mapping.cones`): free up to the
      reading across the cone, one hit shared on the cone's arc. With height beams
      (``[sensors] extra_front``, ``extra_sides``) the reading is what the standing
      robot would meet (:func:`blocking_view`): rising ground, which the level sensors
      meet as a wall, is no hit (:func:`~hexakit.iwa.heights.assess`'s ground test on
      the beams of the sensor's mount); a box below them or an overhang above them,
      which the height beams on the mount see, is.
  P   **Plan.** The grid, inflated by the robot's radius plus a margin, is a cost map
      (free 1, unknown ``unknown_cost``, near an obstacle impassable). D* Lite keeps the
      cheapest path from the robot's cell to the goal's. The map's changes reach the
      planner every ``replan_period_s``, or at once when a cell of the current path has
      become impassable; D* Lite repairs its search instead of starting again.
  S   **Safety first** (the IWA's reactive rules, thresholds from
      :class:`~hexakit.iwa.algorithm.IWAParams`; they always win over the plan; on the
      readings the map takes, :func:`blocking_view`):

      S1  front < Dcr: walk backward (if the rear side sensors are clear; else S2).
                                                                          → REVERSE
      S2  front < Dmin: stop walking forward, turn in place toward the plan's side
          (the side of the carrot below, or the freer side when it is straight ahead).
                                                                          → BLOCKED
      S3  a side reading < Dsmin: step away from that side.  → SIDESTEP_LEFT/RIGHT

      each left only ``hysteresis_m`` beyond its threshold.
  T   **Track** (a law for a legged robot, which turns in place at no cost): aim at the
      *carrot*, the path's point ``lookahead_m`` ahead; if it is more than
      ``turn_in_place_rad`` off the heading, turn in place (→ TURN); else walk at
      ``speed_mps · cos²(error)`` and steer with ``heading_gain · error`` (→ WALK).
      No path: turn in place, looking for one (→ NO_PATH). At the goal: stop (→ AT_GOAL).

Every change of mode is recorded in :attr:`Navigator.events` with its time and cause.
The sensors' geometry comes with each observation (:meth:`Observation.sensor_geometry`:
the world's mounts in a simulation, the paper's layout for a made-up observation).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.iwa.algorithm import IWAParams
from hexakit.iwa.goal import clip, goal_distance
from hexakit.iwa.heights import Beam, HeightParams, assess
from hexakit.iwa.interface import Observation, SensorInfo, per_layout
from hexakit.mapping.cones import SensorCone, update_from_readings
from hexakit.mapping.grid import MapSnapshot, OccupancyGrid, SensorModel
from hexakit.mapping.planning import CostMap, DStarLite, Plan

_IWA = IWAParams()
_HEIGHTS = HeightParams()
FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


class Mode(enum.Enum):
    """The navigator's modes (module docstring)."""

    WALK = "WALK"
    TURN = "TURN"
    NO_PATH = "NO_PATH"
    REVERSE = "REVERSE"
    BLOCKED = "BLOCKED"
    SIDESTEP_LEFT = "SIDESTEP_LEFT"
    SIDESTEP_RIGHT = "SIDESTEP_RIGHT"
    AT_GOAL = "AT_GOAL"


class ModeEvent(NamedTuple):
    """One change of mode."""

    t_s: float
    """When, s (the observation's time)."""
    from_mode: str
    """The mode left."""
    to_mode: str
    """The mode entered."""
    cause: str
    """Why, in words (which rule, which reading)."""


@dataclass(frozen=True)
class NavigatorParams:
    """The navigator's parameters (SI units). Safety thresholds and speeds default to the
    IWA's (:class:`~hexakit.iwa.algorithm.IWAParams`), their one home.

    Attributes
    ----------
    d_min_m, d_cr_m, ds_min_m, hysteresis_m : float, m
        Dmin, Dcr, Dsmin and the hysteresis of the safety rules S1-S3.
    speed_mps, reverse_speed_mps, sidestep_speed_mps : float, m/s
    turn_rate_radps : float, rad/s
    heading_gain : float, 1/s
        Turn rate per radian of heading error while walking.
    robot_radius_m : float, m
        The robot's collision radius (``hexakit.world.robot_radius`` of the PhantomX).
    inflation_margin_m : float, m
        Clearance planned beyond the radius (closer is impassable).
    band_m : float, m
        Beyond that, a band this wide where cells cost ``band_cost`` more per metre.
    band_cost : float
    cell_m : float, m
        The map's cell.
    unknown_cost : float
        Cost per metre of an unknown cell (free: 1).
    occupied_p : float
        A cell more likely occupied than this is an obstacle (inflated, impassable).
    noise_std_m : float, m
        The sensors' range noise (a scenario's ``[sensors] noise_std_m``).
    lookahead_m : float, m
        How far along the path the carrot is.
    turn_in_place_rad : float, rad
        A carrot further off the heading than this is turned to in place.
    replan_period_s : float, s
        How often the map's changes reach the planner (at once when the path is cut).
    height_look_ahead_m : float, m
        With height beams: a height beam's lone hit farther than this from its mount is
        not yet taken for an obstacle (:func:`blocking_view`); default ``look_ahead_m``
        of :class:`~hexakit.iwa.heights.HeightParams`, the distance the IWA's B5 acts at.
    """

    d_min_m: float = _IWA.d_min_m
    d_cr_m: float = _IWA.d_cr_m
    ds_min_m: float = _IWA.ds_min_m
    hysteresis_m: float = _IWA.hysteresis_m
    speed_mps: float = _IWA.speed_mps
    reverse_speed_mps: float = _IWA.reverse_speed_mps
    sidestep_speed_mps: float = _IWA.sidestep_speed_mps
    turn_rate_radps: float = _IWA.turn_rate_radps
    heading_gain: float = _IWA.heading_gain_per_s
    robot_radius_m: float = 0.266
    inflation_margin_m: float = 0.04
    band_m: float = 0.15
    band_cost: float = 1.0
    cell_m: float = 0.05
    unknown_cost: float = 1.5
    occupied_p: float = 0.5
    noise_std_m: float = 0.0
    lookahead_m: float = 0.3
    turn_in_place_rad: float = 0.7
    replan_period_s: float = 1.0
    height_look_ahead_m: float = _HEIGHTS.look_ahead_m

    def __post_init__(self) -> None:
        may_be_zero = (
            "hysteresis_m",
            "inflation_margin_m",
            "band_m",
            "band_cost",
            "noise_std_m",
            "replan_period_s",
        )
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            if not ok or v < 0 or (v == 0 and f.name not in may_be_zero):
                bound = ">= 0" if f.name in may_be_zero else "> 0"
                raise InputError(f"NavigatorParams.{f.name} must be a number {bound}, got {v!r}")
        if not self.d_cr_m < self.d_min_m:
            raise InputError(
                f"NavigatorParams: Dcr must be below Dmin, got d_cr_m={self.d_cr_m}, "
                f"d_min_m={self.d_min_m}"
            )
        if not 0.5 <= self.occupied_p < 1:
            raise InputError(
                f"NavigatorParams.occupied_p must be in [0.5, 1), got {self.occupied_p}"
            )
        if self.unknown_cost <= 1:
            raise InputError(
                f"NavigatorParams.unknown_cost must be > 1 (free costs 1), got {self.unknown_cost}"
            )


class Column(NamedTuple):
    """One planar sensor and the height beams on its mount that look where it looks
    (``front`` with ``front_low`` ... ``front_up``; ``R1`` with ``R1_foot``, ``R1_crouch``),
    as indices into the observation's sensors."""

    planar: int
    """The planar sensor."""
    level: tuple[int, ...]
    """Its level beams, itself included: each hit is something the standing robot meets."""
    beams: tuple[int, ...]
    """Every beam of the column, the tilted ones too (what tells ground from obstacle)."""


@per_layout
def sensor_columns(
    sensors: tuple[SensorInfo, ...],
) -> tuple[tuple[Column, ...], HeightParams]:
    """The :class:`Column` of every planar sensor among ``sensors`` (in their order), and
    the height settings the ground test uses on them: :class:`~hexakit.iwa.heights.
    HeightParams`' own, looking as far as the beams see (the map keeps what is far)."""
    columns = []
    for i, s in enumerate(sensors):
        if not s.planar:
            continue
        beams = tuple(
            j
            for j, b in enumerate(sensors)
            if j == i
            or (
                not b.planar
                and math.isclose(b.x_m, s.x_m, abs_tol=1e-9)
                and math.isclose(b.y_m, s.y_m, abs_tol=1e-9)
                and abs(math.remainder(b.bearing_rad - s.bearing_rad, math.tau)) < 1e-9
            )
        )
        level = tuple(j for j in beams if abs(sensors[j].tilt_rad) < 1e-9)
        columns.append(Column(i, level, beams))
    far = max((s.range_m for s in sensors), default=1.0)
    return tuple(columns), dataclasses.replace(_HEIGHTS, look_ahead_m=far)


class BlockingView(NamedTuple):
    """What the planar sensors' readings say the standing robot would meet
    (:func:`blocking_view`), one entry per planar sensor, in their order."""

    seen: Observation
    """The planar sensors with the readings the safety rules act on (m): an obstacle's
    distance, or the range (nothing, or rising ground)."""
    map_m: FloatArray
    """(n,) m: how far each sensor's cone is free, for the map."""
    hits: BoolArray | None
    """(n,) whether an obstacle ends it (on the map's arc at ``map_m``); None: every
    reading below its range is a hit (no height beams)."""


def blocking_view(
    obs: Observation, height_look_ahead_m: float = NavigatorParams.height_look_ahead_m
) -> BlockingView:
    """Each planar sensor's reading as the standing robot meets it (:class:`BlockingView`).

    Without height beams the readings are the planar sensors' own. With them, each
    planar sensor's :class:`Column` decides:

    - its beams see rising ground (:func:`~hexakit.iwa.heights.assess` finds
      ``ground``: the hits rise with their height, no steeper than ``max_slope_deg``):
      not an obstacle. The map takes the cone as free up to the sensor's own reading,
      with no hit (the ground it met is walked on, what is beyond is not known); the
      safety rules read the range.
    - else: the nearest hit of its level beams (``front_foot`` at 0.04 m sees a 6 cm box
      the sensor at 0.10 m misses, ``front_high`` a table top from 0.163 m, ``R2_foot`` a
      9 cm bar beside the robot) is the reading, an obstacle's when below the range;
      but a height beam's hit farther than ``height_look_ahead_m`` (m, from the mount;
      :class:`NavigatorParams`' default is HeightParams' ``look_ahead_m``, 0.6 m: what
      the IWA does not act on yet either), nearer than the sensor's own reading, is
      not known yet to be an obstacle: one beam's hit far off may be ground rising a
      few centimetres (a gentle ramp, seen by ``front_foot`` before ``front_low`` meets
      it). Then the sensor's own reading stands (an obstacle's if below the range);
      when it sees nothing, the map takes the cone as free up to the lone hit, with no
      hit, until the robot is near enough to tell.
    """
    planar = obs.planar()
    if not obs.has_height_beams():
        return BlockingView(planar, planar.distances, None)
    columns, heights = sensor_columns(obs.sensors)
    readings: list[float] = np.asarray(obs.distances, dtype=np.float64).tolist()
    sensors = obs.sensors
    seen, free, hits = [], [], []
    for col in columns:
        own, rng = readings[col.planar], sensors[col.planar].range_m
        nearest = min(readings[j] for j in col.level)
        if nearest < rng - 1e-6:
            beams = [
                Beam(b.name, 0.0, b.height_m, b.tilt_rad, b.range_m, readings[j])
                for j, b in ((j, sensors[j]) for j in col.beams)
            ]
            if assess(beams, heights).kind == "ground":
                seen.append(rng)
                free.append(own)
                hits.append(False)
                continue
        if own <= nearest or nearest <= height_look_ahead_m:  # an obstacle at nearest
            seen.append(nearest)
            free.append(nearest)
            hits.append(nearest < rng - 1e-6)
        elif own < rng - 1e-6:  # a lone far height hit before the sensor's own: its own
            seen.append(own)
            free.append(own)
            hits.append(True)
        else:  # a lone far height hit, the sensor seeing nothing: free up to it, no hit
            seen.append(rng)
            free.append(nearest)
            hits.append(False)
    view = dataclasses.replace(planar, distances=np.array(seen, dtype=np.float64))
    return BlockingView(view, np.array(free, dtype=np.float64), np.array(hits, dtype=bool))


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


class Navigator:
    """Map, plan with D* Lite, track the plan; the IWA's safety rules underneath.

    Examples
    --------
    >>> import numpy as np
    >>> nav = Navigator()
    >>> names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    >>> clear = np.ones(7)
    >>> obs = Observation(0.0, clear, names, (0.0, 0.0, 0.0), (3.0, 0.0, 0.25))
    >>> cmd = nav.decide(obs)
    >>> nav.state, cmd.vx > 0, nav.plan.cells[-1] == tuple(map(int, nav.grid.index_of((3.0, 0.0))))
    ('WALK', True, True)
    >>> close = clear.copy(); close[0] = 0.2               # front below Dcr
    >>> nav.decide(Observation(0.05, close, names, (0.0, 0.0, 0.0), (3.0, 0.0, 0.25))).vx
    -0.06
    >>> nav.events[-1].to_mode, nav.events[-1].cause
    ('REVERSE', 'front 0.20 m < Dcr 0.25 m')
    """

    name: ClassVar[str] = "navigator"
    summary: ClassVar[str] = (
        "map the sensors into an occupancy grid, plan with D* Lite, follow the plan; "
        "the IWA's Dcr/Dmin/Dsmin rules as a safety layer"
    )
    Params: ClassVar[type[NavigatorParams]] = NavigatorParams

    def __init__(self, params: NavigatorParams | None = None) -> None:
        self.params = params if params is not None else NavigatorParams()
        self.reset()

    def reset(self) -> None:
        """Forget the map, the plan and the history."""
        p = self.params
        self.grid = OccupancyGrid(p.cell_m, SensorModel(noise_std_m=p.noise_std_m))
        self.costmap = CostMap(
            p.robot_radius_m,
            p.inflation_margin_m,
            p.unknown_cost,
            p.occupied_p,
            free_p=0.5,
            band_m=p.band_m,
            band_cost=p.band_cost,
        )
        self.planner: DStarLite | None = None
        self.plan = Plan(math.inf, [])
        self.mode = Mode.WALK
        self.events: list[ModeEvent] = []
        self.replans = 0
        """How many times the planner was brought up to date."""
        self._pending: dict[tuple[int, int], float] = {}
        self._synced_s = -math.inf
        self._goal_xy: tuple[float, float] | None = None
        self._turn_sign = 1.0
        self._cones: tuple[SensorCone, ...] | None = None
        self._cone_names: tuple[str, ...] = ()
        self._mount_reach_m = 0.0  # the farthest mount from the body centre, m

    @property
    def state(self) -> str:
        return self.mode.value

    # ------------------------------------------------------------ the modes
    def _enter(self, mode: Mode, obs: Observation, cause: str) -> None:
        if mode is not self.mode:
            self.events.append(ModeEvent(obs.time_s, self.mode.value, mode.value, cause))
            self.mode = mode

    def decide(self, obs: Observation) -> MotionCommand:
        """M, P, S, T of the module docstring for one observation."""
        p = self.params
        view = blocking_view(obs, p.height_look_ahead_m)
        self._map(obs, view)
        self._replan(obs)
        if goal_distance(obs) <= obs.goal[2]:
            self._enter(Mode.AT_GOAL, obs, "inside the goal's radius")
            return MotionCommand.stop()
        carrot_error = self.carrot_error(obs)
        safety = self._safety(view.seen, carrot_error)
        if safety is not None:
            return safety
        if carrot_error is None:
            self._enter(Mode.NO_PATH, obs, "no path to the goal on the map")
            return MotionCommand(wz=self._turn_sign * p.turn_rate_radps)
        if abs(carrot_error) > p.turn_in_place_rad or (
            self.mode is Mode.TURN and abs(carrot_error) > 0.5 * p.turn_in_place_rad
        ):
            self._enter(Mode.TURN, obs, f"the path is {math.degrees(carrot_error):+.0f}° off")
            return MotionCommand(wz=math.copysign(p.turn_rate_radps, carrot_error))
        self._enter(Mode.WALK, obs, "facing the path")
        wz = clip(p.heading_gain * carrot_error, -p.turn_rate_radps, p.turn_rate_radps)
        return MotionCommand(vx=p.speed_mps * math.cos(carrot_error) ** 2, wz=wz)

    def _safety(self, obs: Observation, carrot_error: float | None) -> MotionCommand | None:
        """S1-S3: the command of the first rule that holds (with hysteresis), or None."""
        p, h = self.params, self.params.hysteresis_m
        front = obs.reading("front")
        right = min(obs.reading(n) for n in ("R1", "R2", "R3"))
        left = min(obs.reading(n) for n in ("L1", "L2", "L3"))
        rear_clear = min(obs.reading("R3"), obs.reading("L3")) >= p.ds_min_m
        m = self.mode
        if (front < p.d_cr_m or (m is Mode.REVERSE and front < p.d_cr_m + h)) and rear_clear:
            self._enter(Mode.REVERSE, obs, f"front {front:.2f} m < Dcr {p.d_cr_m:.2f} m")
            return MotionCommand.backward(p.reverse_speed_mps)
        if front < p.d_min_m or (m is Mode.BLOCKED and front < p.d_min_m + h):
            if m is not Mode.BLOCKED:
                if carrot_error is not None and abs(carrot_error) > math.radians(5):
                    self._turn_sign = math.copysign(1.0, carrot_error)
                else:
                    self._turn_sign = 1.0 if left >= right else -1.0
            self._enter(Mode.BLOCKED, obs, f"front {front:.2f} m < Dmin {p.d_min_m:.2f} m")
            return MotionCommand(wz=self._turn_sign * p.turn_rate_radps)
        near_right = right < p.ds_min_m or (m is Mode.SIDESTEP_LEFT and right < p.ds_min_m + h)
        near_left = left < p.ds_min_m or (m is Mode.SIDESTEP_RIGHT and left < p.ds_min_m + h)
        if near_right and (right <= left or not near_left):
            self._enter(Mode.SIDESTEP_LEFT, obs, f"right {right:.2f} m < Dsmin {p.ds_min_m} m")
            return MotionCommand(vx=0.5 * p.speed_mps, vy=p.sidestep_speed_mps)
        if near_left:
            self._enter(Mode.SIDESTEP_RIGHT, obs, f"left {left:.2f} m < Dsmin {p.ds_min_m} m")
            return MotionCommand(vx=0.5 * p.speed_mps, vy=-p.sidestep_speed_mps)
        return None

    # ---------------------------------------------------------- map and plan
    def cones(self, obs: Observation) -> tuple[SensorCone, ...]:
        """The sensors' cones, in the observation's sensor order."""
        if self._cones is None or self._cone_names != obs.sensor_names:
            try:
                geometry = obs.sensor_geometry()
            except KeyError as exc:
                raise InputError(f"navigator: no geometry for sensor {exc}") from None
            self._cones = tuple(
                SensorCone(s.name, s.x_m, s.y_m, s.bearing_rad, s.cone_rad, s.range_m)
                for s in geometry
            )
            self._cone_names = tuple(c.name for c in self._cones)
            self._mount_reach_m = max(c.x_m**2 + c.y_m**2 for c in self._cones) ** 0.5
        return self._cones

    def _map(self, obs: Observation, view: BlockingView) -> None:
        if self._goal_xy is None:
            self._goal_xy = (obs.goal[0], obs.goal[1])
            # The grid starts large enough for the start, the goal and a margin round them.
            pts = np.array([obs.pose[:2], self._goal_xy])
            self.grid.ensure_points(np.array([pts.min(0) - 1.5, pts.max(0) + 1.5]))
        # The map is a plane: the planar sensors' cones, read as the robot meets them.
        cones = self.cones(view.seen)
        update_from_readings(self.grid, obs.pose, cones, view.map_m, view.hits)

    def _cell(self, xy: tuple[float, float]) -> tuple[int, int]:
        a, b = self.grid.index_of(np.array(xy))
        return (int(a), int(b))

    def _replan(self, obs: Observation) -> None:
        assert self._goal_xy is not None  # set by _map
        p = self.params
        self.grid.ensure_points(np.array([obs.pose[:2], self._goal_xy]))
        # The farthest a reading marks the map (the cones are those _map just used).
        reach = obs.range_m + self._mount_reach_m
        rebuilt, changed = self.costmap.update(self.grid, obs.pose[:2], reach + self.grid.cell_m)
        start = self._cell((obs.pose[0], obs.pose[1]))
        if rebuilt or self.planner is None:
            self.planner = DStarLite(
                self.costmap.cost, start, self._cell(self._goal_xy), self.grid.cell_m
            )
            self._pending.clear()
            self._sync(obs)
            return
        cost = self.costmap.cost
        for c in changed:
            self._pending[c] = float(cost[c])
        cut = any(math.isinf(cost[c]) for c in self.plan.cells[1:])
        due = obs.time_s - self._synced_s >= p.replan_period_s
        self.planner.move_start(start)
        if cut or (due and self._pending) or not self.plan.cells:
            self._sync(obs)
        elif self.plan.cells and start not in self.plan.cells[:8]:
            self._sync(obs)  # the robot left its path (a safety rule): plan from here
        else:
            # Drop the path's cells behind the robot.
            k = self.plan.cells.index(start)
            self.plan = Plan(self.plan.cost, self.plan.cells[k:])

    def _sync(self, obs: Observation) -> None:
        assert self.planner is not None
        if self._pending:
            cells = list(self._pending)
            self.planner.update_costs(cells, [self._pending[c] for c in cells])
            self._pending.clear()
        self.plan = self.planner.plan()
        self._synced_s = obs.time_s
        self.replans += 1

    def map_snapshot(self, t_s: float) -> MapSnapshot:
        """The map and the plan now (for the log: :attr:`hexakit.simlog.SimLog.maps`)."""
        return MapSnapshot(t_s, self.grid.probability(), self.grid.extent, self.plan_xy())

    def plan_xy(self) -> FloatArray:
        """The plan as world points ``(k, 2)``, m (cell centres; empty: no plan)."""
        if not self.plan.cells:
            return np.zeros((0, 2))
        xs, ys = self.grid.centres()
        cells = np.array(self.plan.cells)
        return np.column_stack([xs[cells[:, 0]], ys[cells[:, 1]]])

    def carrot_error(self, obs: Observation) -> float | None:
        """Heading error (rad, counter-clockwise positive) from the body's heading to the
        carrot, the path's first point ``lookahead_m`` away; None when there is no path."""
        if not self.plan.cells:
            return None
        pts = self.plan_xy()
        pts[-1] = self._goal_xy if self._goal_xy is not None else pts[-1]
        x, y, yaw = obs.pose
        far = np.hypot(pts[:, 0] - x, pts[:, 1] - y) >= self.params.lookahead_m
        k = int(np.argmax(far)) if np.any(far) else len(pts) - 1
        return _wrap(math.atan2(pts[k, 1] - y, pts[k, 0] - x) - yaw)
