"""The closed loop of one robot: sensors → controller → gait → IK → PID/servo → FK →
contact → odometry → world, stepped at fixed rates.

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
the centre of mass, whatever the gait's stance flags say. The ground is the world's
(:meth:`hexakit.world.World.ground_height`: the terrain, raised onto obstacles low
enough to stand on). Every rate is fixed; a run goes to the scenario's duration (or an
optional step cap, :attr:`SimConfig.max_steps`) and ends early at the goal; its log says
which (``stop_reason``) and how it was made (:meth:`Simulation.meta`), so that
:func:`~hexakit.sim.replay` repeats it exactly. :meth:`Simulation.step` returns what
happened in the tick (:class:`Tick`).

:func:`~hexakit.sim.run_batch` steps many runs together, tick by tick: each run's
sensors and controller (:meth:`Simulation._sense`), then the gait of all of them in one
batched :class:`~hexakit.gait.GaitGenerator`, their joints in one bank, their joint
points, contact and height band in one call each, then each run's odometry, world and
log row (:meth:`Simulation._after_joints`); each log is the log of its run alone.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexakit import __version__
from hexakit.control import AdvanceResult, JointBank, PIDGains, stance_load_torque
from hexakit.errors import HexakitError, InputError
from hexakit.gait import (
    GaitConfig,
    GaitGenerator,
    MotionCommand,
    gait_by_name,
    twist_displacement,
)
from hexakit.geometry import HexapodGeometry, phantomx
from hexakit.iwa import Controller, Observation
from hexakit.iwa.interface import SensorInfo
from hexakit.kinematics.body import (
    band_of_points,
    body_band,
    plate_corners,
    robot_fk,
    robot_points,
    rotation_rpy,
)
from hexakit.kinematics.contact import (
    CONTACT_TOLERANCE_M,
    Rest,
    rest_on_ground,
    rest_on_ground_unchecked,
)
from hexakit.kinematics.odometry import fit_rigid_2d
from hexakit.mapping.grid import MapSnapshot
from hexakit.planar import to_world, to_world_xy
from hexakit.sim.assembly import controller_for
from hexakit.sim.config import SimConfig
from hexakit.simlog import MAX_RESERVED_TICKS, LogColumns, SimLog
from hexakit.world import FlatGround, ProximitySensors, Scenario, World
from hexakit.world.scenario import MAX_DURATION_S
from hexakit.world.sensors import HEIGHT_BEAMS

__all__ = [
    "Simulation",
    "Tick",
    "gains_dict",
    "gains_from_dict",
    "geometry_dict",
    "gravity_load",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_FEW_POINTS = 8
"""Up to this many points, a planar transform in plain floats beats numpy's."""


def gravity_load(
    joints: FloatArray, support: BoolArray, geometry: HexapodGeometry, config: SimConfig
) -> FloatArray | float:
    """The body's weight on the joints of the feet supporting it (as they were at the last
    tick), N·m, ``(..., 6, 3)`` for joints ``(..., 6, 3)`` and support ``(..., 6)``
    (:func:`~hexakit.control.stance_load_torque`); 0 without :attr:`SimConfig.gravity_load`."""
    if not config.gravity_load:
        return 0.0
    return stance_load_torque(joints, support, geometry, geometry.body_mass_kg)


@dataclass(frozen=True)
class Tick:
    """What happened in one gait tick of one run (world frame, REP 103; SI units).

    True while the run goes on (``while sim.step(): ...``), False at its last tick.
    """

    index: int
    """Ticks done, this one included (1 after the first)."""
    t_s: float
    """Simulated time at the end of the tick, s."""
    pose: tuple[float, ...]
    """(x, y, z, roll, pitch, yaw) of the body at the end of the tick: m, world frame, rad."""
    twist: tuple[float, float, float]
    """(vx, vy, wz) the supporting feet gave the body, m/s and rad/s, heading frame."""
    support: tuple[bool, ...]
    """The six feet bearing the body (ground contact from the feet), in leg order."""
    sensed: bool
    """The sensors read and the controller decided at the start of this tick."""
    state: str
    """The controller's state (mode) after the tick."""
    clearance_m: float
    """Distance from the body to the nearest obstacle it can meet, m."""
    contacts: int
    """Contacts with obstacles that began in this tick."""
    done: bool
    """The run ended with this tick."""
    stop_reason: str | None
    """Why it ended (:data:`hexakit.simlog.STOP_REASONS`), None while it goes on."""

    def __bool__(self) -> bool:
        return not self.done


def geometry_dict(geometry: HexapodGeometry) -> dict[str, Any]:
    """The robot's geometry as a JSON-able dict (a log's record of how it was made)."""
    return dataclasses.asdict(geometry)


def gains_dict(gains: PIDGains) -> dict[str, Any]:
    """The PID gains as a JSON-able dict; :func:`gains_from_dict` reads it back."""
    return {
        f.name: np.asarray(getattr(gains, f.name), dtype=float).tolist()
        for f in dataclasses.fields(gains)
    }


def gains_from_dict(d: Mapping[str, Any]) -> PIDGains:
    """The PID gains of :func:`gains_dict`'s dict."""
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
        self._plate = plate_corners(self.geometry)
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
        self.error: str | None = None
        """What stopped the run when it failed (``"InputError: ..."``), else None."""
        self.failed_at_s = math.nan
        """When the tick that failed began, s (NaN: none failed)."""
        self._tick_start_s = 0.0
        self.last_tick: Tick | None = None
        """The record of the last tick stepped (None before the first)."""
        self._contacts_seen = 0
        self._cols = LogColumns(self._capacity(), len(self.sensors.names))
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
            return self.world.ground_height_unchecked(x, y)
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
        """The gait's view of the ground: (k, 2) walking-frame xy → (k,) world z, m
        (zeros on level ground, :attr:`World.level`, wherever the points are)."""
        if self.world.level:
            return np.zeros(len(xy))
        return self._ground_height(*self._walk_to_world(xy))

    def _walk_footholds(self, xy: FloatArray) -> NDArray[np.bool_]:
        """The gait's footholds: (k, 2) walking-frame xy → (k,) True where a foot may stand
        on the ground there (not inside an obstacle: :meth:`World.foot_blocked`)."""
        wx, wy = self._walk_to_world(xy)
        points = np.stack([wx, wy, self._ground_height(wx, wy)], axis=-1)
        return np.asarray(~self.world.foot_blocked(points))

    def step(self) -> Tick:
        """One gait tick: what happened in it (:class:`Tick`).

        Once the run is over (goal, duration or step cap) the run is not stepped again:
        the last tick's record comes back, its ``done`` True. A :class:`Tick` is true while
        the run goes on, so ``while sim.step(): ...`` runs a simulation to its end. A tick
        that raises (a controller's bad output, say) ends the run there: the error is
        raised, and the run is done with ``stop_reason = "error"`` (:attr:`error`)."""
        if self.done:
            return self._ended()
        self._tick_start_s = self.time_s
        t0 = time.perf_counter()
        try:
            cfg = self.config
            self._sense()
            walk = self._walk_ground, self._walk_footholds
            out = self.gait.step(cfg.gait_dt_s, self.command, *walk)
            load = gravity_load(out.joints, self._support_prev, self.geometry, cfg)
            res = self.joints.advance(out.joints, cfg.servo_substeps, load)
            points = robot_points(res.theta, self.geometry)
            centre = self._centre()
            # How the body rests on these feet (the margin is the log's to compute).
            rest = rest_on_ground_unchecked(
                points[:, 3],
                np.array(centre),
                self._ground_height,
                np.array(self._attitude[0]),
                np.array(self._attitude[1]),
                self._com,
                CONTACT_TOLERANCE_M,
                with_margin=False,
            )
            band = band_of_points(self._plate, rest.z_m, rest.roll, rest.pitch, points)
            tick = self._after_joints(out.joints, out.clipped, res, points, centre, rest, band)
        except Exception as exc:  # the run stops here; its log keeps every tick completed
            self._fail(exc)
            raise
        self._wall += time.perf_counter() - t0
        return tick

    def _ended(self) -> Tick:
        """The record a run that is over answers with: its last tick's, saying it is done
        and why (a run stopped between ticks, by Ctrl-C, says so too; before any tick,
        the start)."""
        last = self.last_tick
        if last is not None and last.done:
            return last
        if last is None:
            x, y, yaw = self.world.pose
            last = Tick(
                0,
                0.0,
                (x, y, 0.0, 0.0, 0.0, yaw),
                (0.0, 0.0, 0.0),
                tuple([True] * 6),
                False,
                self.brain.state,
                math.nan,
                0,
                False,
                None,
            )
        return dataclasses.replace(last, done=True, stop_reason=self.stop_reason)

    def _sense(self) -> None:
        """At the sensor period: the sensors read and the controller decides (its map
        kept in the log now and then)."""
        cfg = self.config
        if self.tick % cfg.sensor_every == 0:
            self.readings = self.sensors.distances(self.world, *self._beam_pose)
            command = self.brain.decide(self._observe())
            if not isinstance(command, MotionCommand):
                raise InputError(
                    f"controller {self.brain.name!r}: decide() must return a MotionCommand, "
                    f"got {type(command).__name__} at t = {self.time_s:.2f} s"
                )
            self.command = command
            snapshot = getattr(self.brain, "map_snapshot", None)
            if snapshot is not None and self.time_s >= self._next_map_s - 1e-9:
                self.maps.append(snapshot(self.time_s))
                self._next_map_s = self.time_s + cfg.map_snapshot_s

    def _centre(self) -> tuple[float, float, float]:
        """Where the body will be at the end of the tick, (x, y, yaw), m and rad, world
        frame: the last tick's twist carried on (the contact is found there, and the
        odometry below needs the contact to make the move)."""
        pose = self.world.pose
        mx, my, mth = twist_displacement(*self._twist, self.config.gait_dt_s)
        return (*to_world_xy(mx, my, pose), pose[2] + mth)

    def _after_joints(
        self,
        targets: FloatArray,
        clipped: bool,
        res: AdvanceResult,
        points: FloatArray,
        centre: tuple[float, float, float],
        rest: Rest,
        band: tuple[FloatArray, FloatArray],
    ) -> Tick:
        """The tick from the contact on: ``targets`` (6, 3) the gait's joint targets (rad)
        and ``clipped`` its flag, ``res`` the joints as they moved, ``points`` (6, 4, 3)
        ``robot_points(res.theta)`` (body frame; the feet, ``points[:, 3]``, are
        ``robot_fk``'s), and how the body rests on those feet at ``centre``
        (:meth:`_centre`): ``rest`` (:func:`~hexakit.kinematics.contact.rest_on_ground`)
        and its height ``band`` (:func:`~hexakit.kinematics.body.body_band`). Then the
        odometry, the world step, the log's row, the end."""
        cfg, sc = self.config, self.scenario
        sensed = (self.tick % cfg.sensor_every) == 0  # the sensors read at this tick's start
        contacts_before = self._contacts_seen
        feet = points[:, 3]
        support = rest.support
        self._attitude = (float(rest.roll), float(rest.pitch))
        self.robot_band = (float(band[0]), float(band[1]))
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
        self._contacts_seen = len(self.world.contacts)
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
        cols.joint_target[k] = targets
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
        cols.clipped[k] = clipped
        cols.n = k + 1  # the row is complete: an interrupt before here leaves it out
        if b + 1 == cols.block:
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
        tick = Tick(
            index=self.tick,
            t_s=self.time_s,
            pose=tuple(cols.pose[k].tolist()),
            twist=twist,
            support=tuple(support.tolist()),
            sensed=sensed,
            state=self.brain.state,
            clearance_m=float(cols.clearance[k]),
            contacts=len(self.world.contacts) - contacts_before,
            done=self.done,
            stop_reason=self.stop_reason if self.done else None,
        )
        self.last_tick = tick
        return tick

    def _fail(self, exc: BaseException) -> None:
        """The run stops on ``exc``, raised in the tick from :attr:`failed_at_s`: done,
        ``stop_reason = "error"``, :attr:`error` set. Its log holds every tick completed
        before it (the world's contacts may hold the failing tick's too)."""
        self.done, self.stop_reason = True, "error"
        self.error = f"{type(exc).__name__}: {exc}"
        self.failed_at_s = self._tick_start_s
        with contextlib.suppress(Exception):  # (the controller's state may be what broke)
            self.last_tick = self._ended()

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
            self._cols = LogColumns(self._capacity(), len(self.sensors.names))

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
            self.last_tick = self._ended()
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
            "geometry": geometry_dict(self.geometry),
            "gains": gains_dict(self.gains),
        }
        if self.error is not None:
            meta["error"] = self.error  # what stopped it (stop_reason "error")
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
