"""The closed loop: sensors → controller → gait → IK → PID/servo → FK → odometry → world.

One gait tick (``SimConfig.gait_dt_s``, 100 Hz by default)::

    every sensor period:  readings = sensors.read(world)           (7,) m
                          command  = controller.decide(observation) MotionCommand
    gait:      targets = gait.step(dt, command, ground) feet (6, 3) body frame + IK joints
    control:   q, q̇    = joints.advance(targets, n)     PID + servo, n servo periods
                                                        (gravity load on the supporting legs)
    FK:        points  = robot_points(q)                joints and feet (6, 4, 3) as they are
    contact:   rest    = rest_on_ground(feet, pose, ground)   height, roll, pitch, support
    odometry:  twist   = rigid 2D fit of the feet supporting at this tick and the last,
                         seen from above (in the level heading frame)
    world:     world.step(twist, dt)                    pymunk: obstacles block the body

The body moves because its supporting feet push, computed from the joints as they
really are (tracking error included), not because the command says so. Which feet
support it, and its height, roll and pitch, come from the feet and the ground under
them (:mod:`hexakit.kinematics.contact`): a rigid body rests on its lowest feet that hold
the centre of mass, whatever the gait's stance flags say. The ground is the scenario's
terrain (:meth:`Simulation._ground_height`). Every rate is fixed; a run
goes to the scenario's duration (or an optional step cap, :attr:`SimConfig.max_steps`)
and ends early at the goal; its log says which (``stop_reason``) and how it was made
(:meth:`Simulation.meta`), so that :func:`replay` repeats it exactly.

:func:`run_batch` steps many runs together, tick by tick: each run's sensors,
controller and gait (:meth:`Simulation._before_joints`), then every robot's joints in
one bank and their joint points in one call, then each run's contact, odometry, world
and log row (:meth:`Simulation._after_joints`); each log is the log of its run alone.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from hexakit import __version__
from hexakit.control import (
    AdvanceResult,
    JointBank,
    PIDGains,
    advance_together,
    stance_load_torque,
)
from hexakit.errors import HexakitError, InputError, ScenarioError
from hexakit.gait import (
    GaitConfig,
    GaitGenerator,
    GaitOutput,
    MotionCommand,
    gait_by_name,
    twist_displacement,
)
from hexakit.geometry import HexapodGeometry, phantomx
from hexakit.iwa import Controller, Observation
from hexakit.iwa.interface import SensorInfo
from hexakit.iwa.registry import DEFAULT_CONTROLLER, make_controller, make_params
from hexakit.kinematics.body import (
    _band,
    _plate_corners,
    body_band,
    robot_fk,
    robot_points,
    rotation_rpy,
)
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M, _rest, rest_on_ground
from hexakit.kinematics.odometry import fit_rigid_2d
from hexakit.kinematics.support import stability_margin
from hexakit.mapping.grid import MapSnapshot
from hexakit.planar import to_world, to_world_xy
from hexakit.simlog import BLOCK_TICKS, SimLog, metrics, save_outputs
from hexakit.world import FlatGround, ProximitySensors, Scenario, World, load_scenario
from hexakit.world.scenario import MAX_DURATION_S
from hexakit.world.sensors import HEIGHT_BEAMS

__all__ = [
    "SimConfig",
    "SimLog",
    "Simulation",
    "body_band",
    "controller_for",
    "fit_rigid_2d",
    "load",
    "metrics",
    "replay",
    "run_batch",
    "save_outputs",
]

FloatArray = NDArray[np.float64]


_RATE_BOUNDS_S = {"gait_dt_s": (1e-4, 0.1), "servo_dt_s": (1e-5, 0.1), "sensor_dt_s": (1e-4, 1.0)}
"""The periods a :class:`SimConfig` accepts (s): from 10 kHz (100 kHz for the servo) down
to 10 Hz (1 Hz for the sensors)."""


@dataclass(frozen=True)
class SimConfig:
    """Every rate of the loop, and its bounds.

    Attributes
    ----------
    gait_dt_s : float, s
        Period of the gait, IK, odometry and world step (100 Hz).
    servo_dt_s : float, s
        Period of the PID and servo (1 kHz); ``gait_dt_s`` is a whole multiple of it.
    sensor_dt_s : float, s
        Period of the sensors and the controller (20 Hz); a whole multiple of ``gait_dt_s``.
    world_substeps : int
        pymunk steps per gait tick (pymunk wants a fixed step; more is stiffer contact).
    gravity_load : bool
        Load the stance legs' joints with the body's weight (τ = Jᵀ·f).
    max_steps : int or None
        A cap on gait ticks per run; None (the default) runs to the scenario's duration.
        A run the cap cuts short says so: its log's ``stop_reason`` is ``"max_steps"``.
    map_snapshot_s : float, s
        How often the map of a controller that builds one (it has ``map_snapshot(t_s)``,
        e.g. the navigator) is kept in the log (:attr:`SimLog.maps`); and at the end.
    seed : int
        Seed (>= 0) of the run's random generator. It draws the sensor noise
        (``[sensors] noise_std_m``), and nothing else: in a scene without noise (the
        built-in ones) every seed gives the same run.
    """

    gait_dt_s: float = 0.01
    servo_dt_s: float = 0.001
    sensor_dt_s: float = 0.05
    world_substeps: int = 1
    gravity_load: bool = True
    max_steps: int | None = None
    seed: int = 0
    map_snapshot_s: float = 5.0

    def __post_init__(self) -> None:
        for name in ("gait_dt_s", "servo_dt_s", "sensor_dt_s"):
            v = getattr(self, name)
            lo, hi = _RATE_BOUNDS_S[name]
            if isinstance(v, bool) or not isinstance(v, int | float) or not lo <= v <= hi:
                raise InputError(
                    f"SimConfig.{name} must be a time from {lo:g} s to {hi:g} s, got {v!r}"
                )
        for small, big in (("servo_dt_s", "gait_dt_s"), ("gait_dt_s", "sensor_dt_s")):
            ratio = getattr(self, big) / getattr(self, small)
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InputError(
                    f"SimConfig.{big} ({getattr(self, big)} s) must be a whole multiple of "
                    f"{small} ({getattr(self, small)} s)"
                )
        for name, top in (("world_substeps", 100), ("max_steps", 10**9)):
            v = getattr(self, name)
            if v is None and name == "max_steps":
                continue
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= top:
                raise InputError(f"SimConfig.{name} must be a whole number from 1 to {top}")
        if not (
            isinstance(self.map_snapshot_s, int | float) and 0.05 <= self.map_snapshot_s <= 86400
        ):
            raise InputError(
                "SimConfig.map_snapshot_s must be from 0.05 s to 86400 s, "
                f"got {self.map_snapshot_s!r}"
            )
        if not isinstance(self.gravity_load, bool):
            raise InputError(
                f"SimConfig.gravity_load must be true or false, got {self.gravity_load!r}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"SimConfig.seed must be a whole number >= 0, got {self.seed!r}")

    @property
    def servo_substeps(self) -> int:
        """Servo periods per gait tick."""
        return round(self.gait_dt_s / self.servo_dt_s)

    @property
    def sensor_every(self) -> int:
        """Gait ticks per sensor (and controller) period."""
        return round(self.sensor_dt_s / self.gait_dt_s)


def controller_for(
    scenario: Scenario,
    name: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    source: str = "--param",
) -> Controller:
    """The controller a scenario asks for (its ``[controller]`` table), or ``name`` instead.

    The table's keys are that controller's parameters; they apply when ``name`` is None
    or names the table's controller. ``overrides`` (from ``--param KEY=VALUE``) go on
    top, checked the same way. A table without ``name`` means the default controller
    (:data:`~hexakit.iwa.registry.DEFAULT_CONTROLLER`).
    """
    table = scenario.controller
    file_name = table.name if table.name is not None else DEFAULT_CONTROLLER
    chosen = file_name if name is None else name
    params: dict[str, Any] = {}
    if chosen == file_name:
        make_params(chosen, table.params, table.source, ScenarioError)  # the file's own keys
        params.update(table.params)
    if overrides:
        make_params(chosen, overrides, source, InputError)
        params.update(overrides)
    return make_controller(chosen, params, source)


def load(name_or_path: str | Path) -> Scenario:
    """A scenario (built-in name, file path, or ``-`` for standard input), fully checked.

    :func:`hexakit.world.load_scenario` checks everything the world knows; this also
    checks the ``[controller]`` table against that controller's parameters, so a bad
    controller key is refused when the file is read.
    """
    scenario = load_scenario(name_or_path)
    table = scenario.controller
    make_params(table.name, table.params, table.source, ScenarioError)
    return scenario


_FEW_POINTS = 8
"""Up to this many points, a planar transform in plain floats beats numpy's."""


MAX_RESERVED_TICKS = 720_000
"""The most log rows reserved at the start of a run (two simulated hours at 100 Hz)."""


class _Columns:
    """The log's columns, preallocated for the whole run and filled tick by tick.

    Memory grows with the ticks actually written (``np.empty`` pages are touched only
    when filled), and building the log at the end slices these arrays instead of
    copying lists of rows, so the peak stays near the size of the log itself.
    """

    def __init__(self, capacity: int, n_sensors: int) -> None:
        c = max(capacity, 1)
        self.n = 0
        self.t = np.empty(c)
        self.pose = np.empty((c, 6))  # x, y, z, roll, pitch, yaw
        self.twist = np.empty((c, 3))
        self.command = np.empty((c, 7))
        self.joint_target = np.empty((c, 6, 3))
        self.joint_angle = np.empty((c, 6, 3))
        self.joint_velocity = np.empty((c, 6, 3))
        self.feet_body = np.empty((c, 6, 3))
        self.stance = np.empty((c, 6), dtype=bool)
        self.readings = np.empty((c, n_sensors))
        self.state = np.empty(c, dtype=np.int16)
        self.clearance = np.empty(c)
        self.clipped = np.empty(c, dtype=bool)
        self.margin = np.empty(c)  # filled a block of BLOCK_TICKS rows at a time
        # The feet and the centre of mass seen from above (heading frame) of the rows of
        # the block not yet done: the margin is computed a block at a time, vectorised,
        # rather than kept as 14 more numbers a row (37 MB an hour).
        self.feet_heading = np.empty((BLOCK_TICKS, 6, 2))
        self.com_xy = np.empty((BLOCK_TICKS, 2))
        self.block_start = 0  # the first row of the block not yet done
        self.state_names: dict[str, int] = {}

    _ARRAYS = (
        "t",
        "pose",
        "twist",
        "command",
        "joint_target",
        "joint_angle",
        "joint_velocity",
        "feet_body",
        "stance",
        "readings",
        "state",
        "clearance",
        "clipped",
        "margin",
    )

    def _grow(self) -> None:
        for name in self._ARRAYS:
            a = getattr(self, name)
            bigger = np.empty((2 * len(a), *a.shape[1:]), dtype=a.dtype)
            bigger[: len(a)] = a
            setattr(self, name, bigger)

    def state_code(self, state: str) -> int:
        code = self.state_names.get(state)
        if code is None:
            code = self.state_names[state] = len(self.state_names)
        return code

    def states(self) -> NDArray[np.str_]:
        names = np.array(sorted(self.state_names, key=self.state_names.__getitem__) or [""])
        return names[self.state[: self.n]]

    def next_row(self) -> int:
        if self.n == len(self.t):
            self._grow()
        return self.n

    def margins(self, rows: int) -> None:
        """The stability margin of the block's rows up to ``rows`` (of the supporting
        feet, projected along gravity); a full block is done and the next one begins."""
        i = self.block_start
        m = rows - i
        if m > 0:
            self.margin[i:rows] = stability_margin(
                self.feet_heading[:m], self.stance[i:rows], self.com_xy[:m]
            )
        if m == BLOCK_TICKS:
            self.block_start = rows


def _geometry_dict(geometry: HexapodGeometry) -> dict[str, Any]:
    return dataclasses.asdict(geometry)


def _gains_dict(gains: PIDGains) -> dict[str, Any]:
    return {
        f.name: np.asarray(getattr(gains, f.name), dtype=float).tolist()
        for f in dataclasses.fields(gains)
    }


def _gains_from_dict(d: Mapping[str, Any]) -> PIDGains:
    return PIDGains(
        kp=tuple(d["kp"]),
        ki=tuple(d["ki"]),
        kd=tuple(d["kd"]),
        derivative_filter_s=float(d["derivative_filter_s"]),
    )


@dataclass
class Simulation:
    """A scenario, a robot and a controller, stepped at fixed rates.

    Parameters
    ----------
    scenario : Scenario
    controller : Controller, optional
        Default: the one the scenario's ``[controller]`` table names (the IWA when it
        names none), with that table's parameters.
    config : SimConfig, optional
    geometry : HexapodGeometry, optional
        Default: the PhantomX.
    gains : PIDGains, optional
    """

    scenario: Scenario
    controller: Controller | None = None
    config: SimConfig = field(default_factory=SimConfig)
    geometry: HexapodGeometry = field(default_factory=phantomx)
    gains: PIDGains = field(default_factory=PIDGains)

    def __post_init__(self) -> None:
        self.brain: Controller = (
            self.controller if self.controller is not None else controller_for(self.scenario)
        )
        self.duration_override_s: float | None = None
        self.stop_after_ticks: int | None = None
        """Stop as if interrupted after this many ticks (a replay of an interrupted run)."""
        self.reset()

    def reset(self) -> None:
        """Back to the start: a new world, gait, joints, and an empty log."""
        sc, cfg = self.scenario, self.config
        self.rng = np.random.default_rng(cfg.seed)
        self.world = World(self.geometry, sc.obstacles, sc.start, sc.arena, terrain=sc.terrain)
        self._plate = _plate_corners(self.geometry)
        self.sensors = ProximitySensors(sc.sensors.mounts(self.geometry), self.rng)
        self._sensor_info = tuple(  # what a controller knows of each sensor (body frame)
            SensorInfo(
                m.name,
                math.remainder(m.yaw, math.tau),
                m.beam_width,
                m.x,
                m.y,
                m.range_m,
                m.height,
                m.tilt,
                planar=m.name not in HEIGHT_BEAMS,
            )
            for m in self.sensors.mounts
        )
        gait_cfg = GaitConfig(
            table=gait_by_name(sc.gait.name),
            cycle_time_s=sc.gait.cycle_time_s,
            step_height_m=sc.gait.step_height_m,
        )
        self.gait = GaitGenerator(self.geometry, gait_cfg)
        self.gait.reset(ground=self._walk_ground)  # the feet on the ground, the body level to it
        self.joints = JointBank(self.gains, servo_dt=cfg.servo_dt_s)
        first = self.gait.step(cfg.gait_dt_s, MotionCommand.stop(), self._walk_ground)
        self.joints.reset(first.joints)
        self.brain.reset()
        self._feet_prev = robot_fk(self.joints.theta, self.geometry)
        rest = rest_on_ground(
            self._feet_prev, self.world.pose, self._ground_height, com_body=gait_cfg.com_body_m
        )
        self._support_prev = rest.support
        self._feet_prev = rest.feet_heading
        self._twist: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._com = np.array(gait_cfg.com_body_m, dtype=np.float64)
        self._attitude = (float(rest.roll), float(rest.pitch))
        self.robot_band = body_band(
            self.geometry,
            float(rest.z_m),
            *self._attitude,
            robot_points(self.joints.theta, self.geometry),
        )
        """The body's current z-extent (z_low, z_high), m, world frame (:func:`body_band`)."""
        self.world.set_robot_band(*self.robot_band)
        self._beam_pose = (self._beam_offset(float(rest.z_m), self.world.pose), *self._attitude)
        """The sensors ride on the body: its height offset (m) as the sensors take it (see
        :meth:`_beam_offset`), roll and pitch (rad), as the last contact found them."""
        self.command = MotionCommand.stop()
        self.readings = self.sensors.distances(self.world, *self._beam_pose)
        self.tick = 0
        self.time_s = 0.0
        self.done = False
        self.reached_goal = False
        self.time_to_goal_s = math.nan
        self.stop_reason = "duration"
        self._cols = _Columns(self._capacity(), len(self.sensors.names))
        self.maps: list[MapSnapshot] = []
        self._next_map_s = 0.0
        self._wall = 0.0

    def _expected_ticks(self) -> int:
        ticks = math.ceil(self.scenario.duration_s / self.config.gait_dt_s - 1e-9)
        return ticks if self.config.max_steps is None else min(ticks, self.config.max_steps)

    def _capacity(self) -> int:
        """Rows to reserve for the log: the whole run, up to two simulated hours (a longer
        run grows its columns as it goes, rather than reserve gigabytes up front)."""
        return min(self._expected_ticks(), MAX_RESERVED_TICKS)

    def _beam_offset(self, z_m: float, centre: tuple[float, float, float]) -> float:
        """The sensors' height offset (m): how far the body origin, at world height
        ``z_m``, stands above its standing height over the terrain under ``centre``
        (x, y, yaw: world frame). The sensors place a beam at that terrain height +
        the mount's height + this offset, so a body raised onto a bar by its feet
        carries its beams up with it."""
        if isinstance(self.world.terrain, FlatGround):  # z = 0 everywhere: no call
            return z_m - 0.0 - self.geometry.standing_height
        terrain = float(np.asarray(self.world.terrain.height_at(centre[0], centre[1])))
        return z_m - terrain - self.geometry.standing_height

    def _observe(self) -> Observation:
        sc = self.scenario
        return Observation(
            self.time_s,
            self.readings,
            self.sensors.names,
            self.world.pose,
            sc.goal,
            sc.sensors.range_m,
            sensors=self._sensor_info,
        )

    def _ground_height(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """The ground's height (m, world z) under world points (x, y): the one place the
        loop asks where the ground is (the gait and the contact use it). The world's
        ground: the terrain, raised onto obstacles low enough to stand on. The loop's
        callers pass flat float arrays of one shape: those skip the public checks."""
        if x.ndim == 1 and x.shape == y.shape:
            return self.world._ground_height(x, y)
        return self.world.ground_height(x, y)

    def _walk_to_world(self, xy: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(k, 2) walking-frame xy → world x, y (k,), m: the body's planar pose applied.
        A handful of points (the feet) go point by point in plain floats
        (:func:`~hexakit.planar.to_world_xy`, the same operations as
        :func:`~hexakit.planar.to_world`, cheaper for a few points)."""
        pose = self.world.pose
        if 0 < len(xy) <= _FEW_POINTS:
            wx, wy = zip(*(to_world_xy(x, y, pose) for x, y in xy.tolist()), strict=True)
            return np.array(wx), np.array(wy)
        w = to_world(xy, pose)
        return w[:, 0], w[:, 1]

    def _walk_ground(self, xy: FloatArray) -> FloatArray:
        """The gait's view of the ground: (k, 2) walking-frame xy → (k,) world z, m."""
        return self._ground_height(*self._walk_to_world(xy))

    def _walk_footholds(self, xy: FloatArray) -> NDArray[np.bool_]:
        """The gait's footholds: (k, 2) walking-frame xy → (k,) True where a foot may stand
        on the ground there (not inside an obstacle: :meth:`World.foot_blocked`)."""
        wx, wy = self._walk_to_world(xy)
        points = np.stack([wx, wy, self._ground_height(wx, wy)], axis=-1)
        return np.asarray(~self.world.foot_blocked(points))

    def step(self) -> bool:
        """One gait tick; False once the run is over (goal, duration or step cap)."""
        if self.done:
            return False
        t0 = time.perf_counter()
        out, load = self._before_joints()
        res = self.joints.advance(out.joints, self.config.servo_substeps, load)
        self._after_joints(out, res, robot_points(res.theta, self.geometry))
        self._wall += time.perf_counter() - t0
        return not self.done

    def _before_joints(self) -> tuple[GaitOutput, FloatArray | float]:
        """The tick up to the joints: sensors and controller (at their period), the gait's
        targets, and the gravity load on the joints of the feet supporting the body."""
        cfg = self.config
        if self.tick % cfg.sensor_every == 0:
            self.readings = self.sensors.distances(self.world, *self._beam_pose)
            self.command = self.brain.decide(self._observe())
            snapshot = getattr(self.brain, "map_snapshot", None)
            if snapshot is not None and self.time_s >= self._next_map_s - 1e-9:
                self.maps.append(snapshot(self.time_s))
                self._next_map_s = self.time_s + cfg.map_snapshot_s
        out = self.gait.step(cfg.gait_dt_s, self.command, self._walk_ground, self._walk_footholds)
        load = (  # the body's weight on the feet supporting it (as they were at the last tick)
            stance_load_torque(
                out.joints, self._support_prev, self.geometry, self.geometry.body_mass_kg
            )
            if cfg.gravity_load
            else 0.0
        )
        return out, load

    def _after_joints(self, out: GaitOutput, res: AdvanceResult, points: FloatArray) -> None:
        """The tick from the joints on, ``points`` (6, 4, 3) being
        ``robot_points(res.theta)`` (body frame; the feet, ``points[:, 3]``, are
        ``robot_fk``'s): contact, odometry, the world step, the log's row, the end."""
        cfg, sc = self.config, self.scenario
        feet = points[:, 3]
        # How the body rests on these feet, where it will be at the end of the tick (the
        # last tick's twist carried on: the odometry below needs the rest to make the move).
        pose = self.world.pose
        mx, my, mth = twist_displacement(*self._twist, cfg.gait_dt_s)
        centre = (*to_world_xy(mx, my, pose), pose[2] + mth)
        rest = _rest(  # rest_on_ground on checked arrays; the margin is the log's to compute
            feet,
            np.array(centre),
            self._ground_height,
            np.array(self._attitude[0]),
            np.array(self._attitude[1]),
            self._com,
            CONTACT_TOLERANCE_M,
            with_margin=False,
        )
        support = rest.support
        self._attitude = (float(rest.roll), float(rest.pitch))
        self.robot_band = _band(self._plate, float(rest.z_m), *self._attitude, points)
        self.world.set_robot_band(*self.robot_band)  # what the body can hit: its height band
        self._beam_pose = (self._beam_offset(float(rest.z_m), centre), *self._attitude)
        both = support & self._support_prev
        if both.sum() >= 2:
            # In the heading frame (level): the body's planar motion, whatever its tilt.
            dx, dy, dth = fit_rigid_2d(self._feet_prev[both], rest.feet_heading[both])
            twist = (dx / cfg.gait_dt_s, dy / cfg.gait_dt_s, dth / cfg.gait_dt_s)
        else:
            twist = (0.0, 0.0, 0.0)
        sub_dt = cfg.gait_dt_s / cfg.world_substeps
        for _ in range(cfg.world_substeps):
            self.world.step(twist, sub_dt)
        self._feet_prev, self._support_prev = rest.feet_heading, support
        self._twist = twist
        self.tick += 1
        self.time_s = self.tick * cfg.gait_dt_s

        x, y, yaw = self.world.pose
        cols = self._cols
        k = cols.next_row()
        cols.t[k] = self.time_s
        cols.pose[k] = (x, y, float(rest.z_m), *self._attitude, yaw)
        cols.twist[k] = twist
        c = self.command
        cols.command[k] = (c.vx, c.vy, c.wz, c.height, c.roll, c.pitch, c.yaw)
        cols.joint_target[k] = out.joints
        cols.joint_angle[k] = res.theta
        cols.joint_velocity[k] = res.omega
        cols.feet_body[k] = feet
        cols.stance[k] = support
        b = k - cols.block_start
        cols.feet_heading[b] = rest.feet_heading[:, :2]
        cols.com_xy[b] = rotation_rpy(*self._attitude, 0.0)[:2] @ self._com  # seen from above
        cols.readings[k] = self.readings
        cols.state[k] = cols.state_code(self.brain.state)
        cols.clearance[k] = self.world.clearance()
        cols.clipped[k] = out.clipped
        cols.n = k + 1  # the row is complete: an interrupt before here leaves it out
        if b + 1 == BLOCK_TICKS:
            cols.margins(k + 1)

        if math.hypot(sc.goal[0] - x, sc.goal[1] - y) <= sc.goal[2] and not self.reached_goal:
            self.reached_goal, self.time_to_goal_s = True, self.time_s
            self.done, self.stop_reason = True, "goal"
        elif self.time_s >= sc.duration_s - 1e-9:
            self.done, self.stop_reason = True, "duration"
        elif cfg.max_steps is not None and self.tick >= cfg.max_steps:
            self.done, self.stop_reason = True, "max_steps"
        elif self.stop_after_ticks is not None and self.tick >= self.stop_after_ticks:
            self.done, self.stop_reason = True, "interrupted"

    def set_duration(self, duration_s: float) -> None:
        """Run for ``duration_s`` (s, at most one day) instead of the scenario's duration."""
        if not (
            isinstance(duration_s, int | float)
            and math.isfinite(duration_s)
            and 0 < duration_s <= MAX_DURATION_S
        ):
            raise InputError(
                f"the duration must be a number of seconds > 0 and <= {MAX_DURATION_S:g}, "
                f"got {duration_s!r}"
            )
        self.scenario = dataclasses.replace(self.scenario, duration_s=float(duration_s))
        self.duration_override_s = float(duration_s)
        if self.tick == 0:
            self._cols = _Columns(self._capacity(), len(self.sensors.names))

    def run(
        self, duration_s: float | None = None, progress: Callable[[float], None] | None = None
    ) -> SimLog:
        """Run to the end (goal, the scenario's or ``duration_s`` duration, or the step cap).

        ``progress`` is called with the simulated time now and then (for a progress bar).
        On Ctrl-C (``KeyboardInterrupt``) the run stops: :meth:`log` then holds every
        tick completed, with ``stop_reason = "interrupted"``, and the interrupt is raised
        again for the caller to report.
        """
        if duration_s is not None:
            self.set_duration(duration_s)
        try:
            while self.step():
                if progress is not None and self.tick % 100 == 0:
                    progress(self.time_s)
        except KeyboardInterrupt:
            self.done, self.stop_reason = True, "interrupted"
            raise
        if progress is not None:
            progress(self.time_s)
        return self.log()

    def meta(self) -> dict[str, Any]:
        """How this run is made: everything :func:`replay` needs (JSON-able)."""
        from hexakit.iwa.registry import params_dict

        params = params_dict(self.brain)
        meta = {
            "hexakit_version": __version__,
            "scenario_source": self.scenario.source,
            "seed": self.config.seed,
            "duration_override_s": self.duration_override_s,
            "controller": {"name": self.brain.name, "params": params},
            "config": dataclasses.asdict(self.config),
            "geometry": _geometry_dict(self.geometry),
            "gains": _gains_dict(self.gains),
        }
        normal: dict[str, Any] = json.loads(json.dumps(meta))  # as a saved log holds it
        return normal

    def log(self) -> SimLog:
        """The log of the run so far."""
        cols = self._cols
        T = cols.n
        if T == 0:
            raise HexakitError("the simulation has not been stepped yet: nothing to log")
        feet_body = cols.feet_body[:T]
        cols.margins(T)  # the rows of the block not yet done
        margin = cols.margin[:T]
        contacts = self.world.contacts
        events = list(getattr(self.brain, "events", ()))
        maps = list(self.maps)
        snapshot = getattr(self.brain, "map_snapshot", None)
        if snapshot is not None and (not maps or maps[-1].t_s < self.time_s):
            maps.append(snapshot(self.time_s))  # the map at the end
        return SimLog(
            scenario_name=self.scenario.name,
            scenario_text=self.scenario.text,
            goal=np.array(self.scenario.goal),
            t=cols.t[:T],
            pose=cols.pose[:T],
            twist=cols.twist[:T],
            command=cols.command[:T],
            joint_target=cols.joint_target[:T],
            joint_angle=cols.joint_angle[:T],
            joint_velocity=cols.joint_velocity[:T],
            feet_body=feet_body,
            stance=cols.stance[:T],
            readings=cols.readings[:T],
            sensor_names=np.array(self.sensors.names),
            controller_state=cols.states(),
            clearance=cols.clearance[:T],
            stability_margin=margin,
            clipped=cols.clipped[:T],
            collisions=np.array([[c.time_s, c.x, c.y, c.obstacle] for c in contacts]).reshape(
                -1, 4
            ),
            reached_goal=self.reached_goal,
            time_to_goal_s=self.time_to_goal_s,
            wall_time_s=self._wall,
            max_penetration_m=self.world.max_penetration_m,
            stop_reason=self.stop_reason,
            meta=self.meta(),
            events=[e if isinstance(e, dict) else dict(e._asdict()) for e in events],
            maps=[m._replace(probability=m.probability.astype(np.float16)) for m in maps],
        )


ControllerChoice = Controller | str | None
"""A run's controller for :func:`run_batch`: an instance (copied for the run), a
registered name (made with its defaults), or None (the scenario's own)."""


def run_batch(
    scenarios: Sequence[Scenario | str | Path],
    controller: ControllerChoice | Sequence[ControllerChoice] = None,
    config: SimConfig | None = None,
    geometry: HexapodGeometry | None = None,
    gains: PIDGains | None = None,
) -> list[SimLog]:
    """Run several independent simulations stepped together; each log is its run's alone.

    Every tick, each unfinished run does its sensors, controller and gait; then the
    joints of all of them advance together (:func:`~hexakit.control.advance_together`,
    one ``(N, 6, 3)`` array) and their joint points and feet come from one
    :func:`~hexakit.kinematics.body.robot_points` call; then each run does its contact,
    odometry, world step and log row. A run that ends (goal, duration, step cap) drops
    out of the next ticks. Every number is computed as :meth:`Simulation.run` computes
    it, so each log equals the log of that run alone, wall time aside (tested).

    Parameters
    ----------
    scenarios : sequence of Scenario, built-in names or file paths
    controller : Controller, name or None, or a list or tuple of those (one per scenario)
        None: each scenario's own ``[controller]`` table (the IWA when it names none).
        A name: that registered controller, with the scenario's ``[controller]``
        parameters when its table names the same controller and the defaults otherwise
        (as ``hexakit run --controller NAME`` does). An instance: a copy of it for each
        run (the instance itself is not stepped).
    config : SimConfig, optional
        The rates, step cap and seed of every run (default :class:`SimConfig`).
    geometry, gains : optional
        The robot and its PID gains, shared by every run (default the PhantomX and
        :class:`~hexakit.control.PIDGains`).

    Returns
    -------
    list of SimLog
        In the order of ``scenarios``. Each log's ``wall_time_s`` is the run's share
        of the batch's time (each tick's time split among the runs still going).

    Raises
    ------
    InputError
        ``scenarios`` is not a list or tuple (one name alone is refused: it would be
        read letter by letter); ``controller`` is a sequence of another length than
        ``scenarios``, a name no controller is registered under, or not a controller;
        ``config`` is not a :class:`SimConfig`.
    ScenarioError
        A scenario name or file that does not load.

    Examples
    --------
    >>> logs = run_batch(["front-right", "front-left"], config=SimConfig(max_steps=20))
    >>> [log.stop_reason for log in logs]
    ['max_steps', 'max_steps']
    """
    import copy

    if not isinstance(scenarios, list | tuple):
        raise InputError(
            "run_batch: scenarios must be a list or tuple of scenarios, built-in names or "
            f"file paths, got {type(scenarios).__name__} (one scene: [scene])"
        )
    if config is not None and not isinstance(config, SimConfig):
        raise InputError(f"run_batch: config must be a SimConfig, got {type(config).__name__}")
    scenes = [sc if isinstance(sc, Scenario) else load(sc) for sc in scenarios]
    if isinstance(controller, list | tuple):
        choices: list[ControllerChoice] = list(controller)
        if len(choices) != len(scenes):
            raise InputError(
                f"run_batch: one controller per scenario, got {len(choices)} controllers "
                f"for {len(scenes)} scenarios"
            )
    else:
        choices = [cast(ControllerChoice, controller)] * len(scenes)
    cfg = config if config is not None else SimConfig()
    robot = geometry if geometry is not None else phantomx()
    pid_gains = gains if gains is not None else PIDGains()
    sims = []
    for sc, choice in zip(scenes, choices, strict=True):
        if choice is None:
            brain = controller_for(sc)
        elif isinstance(choice, str):
            brain = controller_for(sc, choice, source="run_batch")
        elif all(callable(getattr(choice, m, None)) for m in ("decide", "reset")):
            brain = copy.deepcopy(choice)
        else:
            raise InputError(
                "run_batch: a controller is a Controller (with decide and reset), a "
                f"registered name or None, got {type(choice).__name__}"
            )
        sims.append(Simulation(sc, brain, cfg, robot, pid_gains))
    n = cfg.servo_substeps
    running = [s for s in sims if not s.done]
    while running:
        t0 = time.perf_counter()
        before = [s._before_joints() for s in running]
        results = advance_together(
            [s.joints for s in running], [o.joints for o, _ in before], n, [e for _, e in before]
        )
        points = robot_points(np.stack([r.theta for r in results]), robot)
        for i, (s, (out, _), res) in enumerate(zip(running, before, results, strict=True)):
            s._after_joints(out, res, points[i])
        share = (time.perf_counter() - t0) / len(running)
        for s in running:
            s._wall += share
        running = [s for s in running if not s.done]
    return [s.log() for s in sims]


def replay(log: SimLog, source: str = "the log") -> Simulation:
    """A simulation set up exactly as ``log``'s run was (not yet run).

    The scenario is re-read from the text the log carries, the controller is made again
    from its name and parameters, and the seed, :class:`SimConfig`, geometry, gains and
    duration override come from :attr:`SimLog.meta`. Running it gives the same log, wall
    time aside. A run that was interrupted is replayed to the tick it stopped at
    (:attr:`Simulation.stop_after_ticks`). Anything in the record that does not make a
    valid run (a log edited by hand) raises :class:`InputError` naming ``source``.
    """
    from hexakit.world import parse_scenario
    from hexakit.world.world import robot_radius

    m = log.meta
    need = ("controller", "config", "geometry", "gains")
    missing = [k for k in need if k not in m]
    if missing:
        raise InputError(f"{source}: the log does not say how it was made (no {missing[0]!r})")
    try:
        geometry = log.geometry
        origin = str(m.get("scenario_source", source))  # the run's own name for its scene
        scenario = parse_scenario(log.scenario_text, origin, robot_radius(geometry))
        ctrl = m["controller"]
        controller = make_controller(ctrl["name"], ctrl.get("params", {}), source)
        config = SimConfig(**m["config"])
        gains = _gains_from_dict(m["gains"])
        sim = Simulation(scenario, controller, config, geometry, gains)
        if m.get("duration_override_s") is not None:
            sim.set_duration(m["duration_override_s"])
    except HexakitError as exc:
        raise InputError(f"{source}: the log's record does not make a run: {exc}") from None
    except (TypeError, KeyError, ValueError, AttributeError, IndexError) as exc:
        raise InputError(
            f"{source}: the log's record of how it was made is malformed "
            f"({type(exc).__name__}: {exc})"
        ) from None
    if log.stop_reason == "interrupted":
        sim.stop_after_ticks = len(log.t)
    return sim
