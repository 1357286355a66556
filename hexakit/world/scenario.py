"""Scenarios: one TOML format for the built-in scenes and for users' files.

Metres and seconds; degrees at this edge only (``heading_deg``, ``yaw_deg``,
``beam_width_deg``, ``*_tilt_deg``)::

    name = "my field"
    duration_s = 60.0

    [start]                 # the body's start pose
    x = 0.0
    y = 0.0
    heading_deg = 0.0

    [goal]                  # reached when the body centre is within radius of (x, y)
    x = 4.0
    y = 0.0
    radius = 0.25

    [[obstacles]]
    kind = "box"            # box | circle | polygon
    x = 1.5
    y = 0.0
    width = 0.4             # along the box's own x
    depth = 0.4             # along the box's own y
    yaw_deg = 0.0
    height = 0.3            # top (m)
    z_min = 0.0             # bottom (m), optional: > 0 for a table top to pass under

    [[obstacles]]
    kind = "circle"
    x = 2.5
    y = 0.6
    radius = 0.2
    height = 0.3

    [[obstacles]]
    kind = "polygon"        # convex, counter-clockwise or clockwise
    points = [[3.0, -1.0], [3.4, -1.0], [3.2, -0.6]]
    height = 0.3

Optional tables (absent: none; within a table every key optional, defaults shown,
except ``[arena]``'s four bounds, which are required when the table is given):

    [arena]                 # walls around a rectangle (x_min < x_max, y_min < y_max)
    x_min = -1.0            # required
    x_max = 5.0             # required
    y_min = -2.0            # required
    y_max = 2.0             # required
    height = 0.5

    [gait]
    name = "tripod"         # tripod | wave | ripple
    cycle_time_s = 1.0
    step_height_m = 0.03

    [sensors]
    range_m = 1.0
    height = 0.10           # mount height above the ground, m
    beam_width_deg = 45.0   # each side sensor's cone
    rays = 5                # rays across the cone; the nearest hit is the reading
    front_beam_width_deg = 70.0   # the front cone covers the robot's width at Dmin
    front_rays = 9
    noise_std_m = 0.0
    rear = false            # add a rear-facing sensor
    # extra_front = true    # the five beams of hexakit.world.sensors.front_extras
                            #   (true, false; absent: as the scene needs, below)
    front_foot_m = 0.04     #   front_foot's height, m (level)
    front_crouch_m = 0.16   #   front_crouch's height, m (level)
    front_high_m = 0.17     #   front_high's height, m (level)
    front_low_tilt_deg = 10.0    # front_low's tilt, positive down (0, 80]
    front_up_tilt_deg = -15.0    # front_up's tilt, negative: up [-80, 0)
    # extra_sides = true    # the twelve beams of hexakit.world.sensors.side_extras
                            #   (true, false; absent: as the scene needs, below)
    side_foot_m = 0.04      #   X_foot's height on each side sensor X, m (level)
    side_crouch_m = 0.16    #   X_crouch's height, m (level), above side_foot_m

    [terrain]               # the ground's height (hexakit.world.terrain): absent = flat
    kind = "ramp"           # flat | heightmap | ramp | rough, each with its own keys
    x_start = 1.0
    x_end = 2.0
    rise_m = 0.176

    [controller]            # which controller walks, and its own parameters
    name = "iwa"            # any registered name (`hexakit controllers`); absent: the default
    speed_mps = 0.1         # every other key is one of that controller's parameters

``extra_front`` and ``extra_sides`` absent mean "as the scene needs"
(:func:`needs_height_beams`): on when the paper's level sensors cannot see all of it (an
obstacle whose z-range misses their height: lower, or floating above; or uneven ground),
off in a scene of walls standing on flat ground, where the height beams would see the
same faces at the same distances as the level ones (the paper's scenes run the same with
them) and only cost rays. ``true`` or ``false`` says so whatever the scene.

The start and the goal must be clear of every obstacle the standing robot would meet
there: one low enough to stand on (:data:`~hexakit.world.world.STANDABLE_MAX_M`, the
world's ground) or whose bottom is above the robot is allowed under either, and the
robot's circle at the start must touch no other.

Loading validates everything and raises :class:`ScenarioError` naming the file, the key
and what is allowed. Numbers must be finite and physical: coordinates within ±10 km,
sizes up to 1 km, headings within ±360°, durations up to a day (the ``MAX_*`` constants
below). The ``[controller]`` keys belong to the controller and are checked against its
parameters by :func:`hexakit.sim.load` (the world does not know the controllers).
"""

from __future__ import annotations

import dataclasses
import errno
import functools
import math
import os
import stat
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from hexakit.config import MAX_COORDINATE_M, MAX_SIZE_M, TableReader, describe, load_toml
from hexakit.errors import ScenarioError
from hexakit.geometry import HexapodGeometry
from hexakit.world.obstacles import (
    Box,
    Circle,
    Obstacle,
    Polygon,
    Prisms,
    distance_to,
    is_convex,
    overlaps_band,
)
from hexakit.world.sensors import (
    FRONT_CROUCH_M,
    FRONT_FOOT_M,
    FRONT_HIGH_M,
    FRONT_LOW_TILT,
    FRONT_UP_TILT,
    MAX_TILT,
    SensorMount,
    front_extras,
    paper_layout,
    side_extras,
)
from hexakit.world.terrain import FlatGround, Terrain, terrain_from_table
from hexakit.world.world import (
    ARENA_WALL_HALF_M,
    STANDABLE_MAX_M,
    Arena,
    raise_to_standable,
    standable,
)

BUILTIN_SCENARIOS = (
    "front",
    "front-right",
    "front-left",
    "multi",
    "confined",
    "low-bar",
    "table",
    "ramp",
    "rough",
    "high-bar",
    "low-overhang",
)

MAX_NAME_CHARS = 120
"""The longest scenario name."""
MAX_DURATION_S = 86_400.0
"""The longest scenario (s): one simulated day."""
MIN_SIZE_M = 0.001
"""The smallest obstacle size, radius or height (m): 1 mm."""
MAX_ANGLE_DEG = 360.0
"""Headings and yaws are given within ±360°."""
GOAL_RADIUS_M = 0.25
"""The goal's radius when ``[goal]`` gives none (m)."""
MIN_CYCLE_TIME_S, MAX_CYCLE_TIME_S = 0.2, 60.0
"""A gait cycle (s): at least 20 gait ticks, at most a minute."""
MAX_STEP_HEIGHT_M = 0.1
"""The highest swing (m): above it the foot would rise past the coxa of a 0.11 m stance."""
MAX_SENSOR_RANGE_M = 100.0
"""The longest sensor range (m)."""
MAX_BEAM_WIDTH_DEG = 180.0
"""The widest sensor cone (deg)."""
MAX_FILE_BYTES = 16 * 2**20
"""The largest scenario file read (16 MiB: about 100,000 obstacles)."""
MAX_RAYS = 64
"""The most rays across one sensor's cone (the cost of a reading grows with it)."""


@dataclass(frozen=True)
class GaitOptions:
    """The ``[gait]`` table."""

    name: str = "tripod"
    cycle_time_s: float = 1.0
    step_height_m: float = 0.03


@dataclass(frozen=True)
class SensorOptions:
    """The ``[sensors]`` table (angles already in radians)."""

    range_m: float = 1.0
    height: float = 0.10
    beam_width: float = math.radians(45.0)
    rays: int = 5
    noise_std_m: float = 0.0
    rear: bool = False
    front_beam_width: float = math.radians(70.0)
    front_rays: int = 9
    extra_front: bool = False
    """Add the beams that see what the robot would hit (``front_low``, ``front_foot``,
    ``front_crouch``, ``front_high``, ``front_up``:
    :func:`~hexakit.world.sensors.front_extras`) after the paper's seven. A scenario
    file that does not say is read as its scene needs (:func:`needs_height_beams`);
    ``SensorOptions()``, with no scene, is the paper's layout. The controllers that
    read the planar sensors only (``iwa-paper``, Bug2, DWA:
    :meth:`~hexakit.iwa.interface.Observation.planar`) ignore them; ``iwa`` reads
    heights with them (B5), the navigator maps what they say the standing robot
    would meet (:func:`hexakit.iwa.navigator.blocking_view`)."""
    front_foot_m: float = FRONT_FOOT_M
    """``front_foot``'s height, m."""
    front_crouch_m: float = FRONT_CROUCH_M
    """``front_crouch``'s height, m."""
    front_high_m: float = FRONT_HIGH_M
    """``front_high``'s height, m."""
    front_low_tilt: float = FRONT_LOW_TILT
    """``front_low``'s tilt, rad, positive down."""
    front_up_tilt: float = FRONT_UP_TILT
    """``front_up``'s tilt, rad (negative: up)."""
    extra_sides: bool = False
    """Add two level beams on each side sensor (``R1_foot``, ``R1_crouch`` ...:
    :func:`~hexakit.world.sensors.side_extras`) after the front ones: they see at the
    sides what the robot can neither step over nor crouch under, so that ``iwa`` can
    follow it round. Absent from a file: as the scene needs, as ``extra_front``."""
    side_foot_m: float = FRONT_FOOT_M
    """``X_foot``'s height, m."""
    side_crouch_m: float = FRONT_CROUCH_M
    """``X_crouch``'s height, m."""

    def mounts(self, geometry: HexapodGeometry) -> tuple[SensorMount, ...]:
        """The paper's layout (:func:`~hexakit.world.sensors.paper_layout`) with these
        options, then the extra front beams when ``extra_front``, then the side height
        beams when ``extra_sides``."""
        paper = paper_layout(
            geometry,
            range_m=self.range_m,
            height=self.height,
            beam_width=self.beam_width,
            rays=self.rays,
            noise_std_m=self.noise_std_m,
            rear=self.rear,
            front_beam_width=self.front_beam_width,
            front_rays=self.front_rays,
        )
        front: tuple[SensorMount, ...] = ()
        if self.extra_front:
            front = front_extras(
                geometry,
                range_m=self.range_m,
                height=self.height,
                beam_width=self.front_beam_width,
                rays=self.front_rays,
                noise_std_m=self.noise_std_m,
                foot_height=self.front_foot_m,
                crouch_height=self.front_crouch_m,
                high_height=self.front_high_m,
                low_tilt=self.front_low_tilt,
                up_tilt=self.front_up_tilt,
            )
        sides: tuple[SensorMount, ...] = ()
        if self.extra_sides:
            sides = side_extras(
                paper, foot_height=self.side_foot_m, crouch_height=self.side_crouch_m
            )
        return paper + front + sides


@dataclass(frozen=True)
class ControllerTable:
    """The ``[controller]`` table as the file writes it.

    The world does not know the controllers (they live in :mod:`hexakit.iwa`, which the
    world never imports): it keeps the table, and the controller registry
    (:func:`hexakit.iwa.registry.make_controller`) checks ``name`` and every other key
    against that controller's own parameters. :func:`hexakit.sim.load` reads a file and
    runs that check at once, so a bad key is refused when the file is read.

    Attributes
    ----------
    name : str or None
        The controller's registered name; None (no ``name`` key) means the default one.
    params : dict
        The table's other keys, as written (the controller's parameter names and units).
    source : str
        Where the table was read (for error messages).
    """

    name: str | None = None
    params: Mapping[str, Any] = field(default_factory=dict)
    source: str = "<memory>"


@dataclass(frozen=True)
class Scenario:
    """A loaded, validated scenario (SI units, radians)."""

    name: str
    duration_s: float
    start: tuple[float, float, float]
    """(x, y, heading): m, m, rad."""
    goal: tuple[float, float, float]
    """(x, y, radius): m."""
    obstacles: tuple[Obstacle, ...] = ()
    arena: Arena | None = None
    gait: GaitOptions = field(default_factory=GaitOptions)
    sensors: SensorOptions = field(default_factory=SensorOptions)
    controller: ControllerTable = field(default_factory=ControllerTable)
    terrain: Terrain = field(default_factory=FlatGround)
    """The ground's height (:mod:`hexakit.world.terrain`); flat when absent."""
    source: str = "<memory>"
    """Where it came from: a file path, or ``builtin:NAME``."""
    text: str = ""
    """The TOML text it was read from (kept in logs)."""


def needs_height_beams(
    obstacles: tuple[Obstacle, ...], terrain: Terrain, sensor_height_m: float
) -> bool:
    """True when the paper's level sensors, at ``sensor_height_m`` (m), cannot see the
    whole scene: an obstacle's z-range [z_min, height) misses that height (it is lower,
    like a 9 cm bar, or starts above it, like a table top), or the ground is not flat.
    What ``extra_front`` and ``extra_sides`` absent from ``[sensors]`` become."""
    hidden = any(not ob.z_min <= sensor_height_m < ob.height for ob in obstacles)
    return hidden or not isinstance(terrain, FlatGround)


def _tilt(r: TableReader, key: str, default: float, *, down: bool) -> float:
    """A beam's tilt (degrees in the file, radians out): (0°, 80°] down or [-80°, 0°) up."""
    limit = math.degrees(MAX_TILT)
    if not r.has(key):
        return default
    deg = r.number(key, magnitude=limit)
    if (deg <= 0.0) if down else (deg >= 0.0):
        allowed = f"(0, {limit:g}] degrees, down" if down else f"[-{limit:g}, 0) degrees, up"
        raise r.fail(key, allowed, deg)
    return math.radians(deg)


def _obstacle(r: TableReader) -> Obstacle:
    kind = r.string("kind", choices=("box", "circle", "polygon"))
    height = r.number("height", positive=True, maximum=MAX_SIZE_M, minimum=MIN_SIZE_M)
    z_min = r.number("z_min", 0.0, non_negative=True, maximum=MAX_SIZE_M)
    if not z_min < height:
        raise r.fail("z_min", f"a bottom from 0 up to below the top, height = {height:g} m", z_min)
    ob: Obstacle
    if kind == "box":
        ob = Box(
            r.number("x", magnitude=MAX_COORDINATE_M),
            r.number("y", magnitude=MAX_COORDINATE_M),
            r.number("width", positive=True, maximum=MAX_SIZE_M, minimum=MIN_SIZE_M),
            r.number("depth", positive=True, maximum=MAX_SIZE_M, minimum=MIN_SIZE_M),
            math.radians(r.number("yaw_deg", 0.0, magnitude=MAX_ANGLE_DEG)),
            height,
            z_min,
        )
    elif kind == "circle":
        ob = Circle(
            r.number("x", magnitude=MAX_COORDINATE_M),
            r.number("y", magnitude=MAX_COORDINATE_M),
            r.number("radius", positive=True, maximum=MAX_SIZE_M, minimum=MIN_SIZE_M),
            height,
            z_min,
        )
    else:
        r.used.add("points")
        pts = r.table.get("points")
        ok = (
            isinstance(pts, list)
            and len(pts) >= 3
            and all(
                isinstance(p, list)
                and len(p) == 2
                and all(
                    isinstance(c, (int, float))
                    and not isinstance(c, bool)
                    and math.isfinite(c)
                    and abs(c) <= MAX_COORDINATE_M
                    for c in p
                )
                for p in pts
            )
        )
        if not ok:
            raise r.fail(
                "points",
                f"a list of at least 3 [x, y] pairs of numbers within ±{MAX_COORDINATE_M:g} m",
                pts,
            )
        points = tuple((float(p[0]), float(p[1])) for p in pts)  # type: ignore[union-attr]
        if not is_convex(np.array(points)):
            raise r.fail("points", "a convex polygon (every corner turning the same way)", pts)
        xy = np.array(points)
        area = 0.5 * abs(
            float(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1)))
        )
        if area < MIN_SIZE_M**2:
            raise r.fail("points", f"a polygon of area >= {MIN_SIZE_M**2:g} m²", pts)
        ob = Polygon(points, height, z_min)
    r.done()
    return ob


@functools.lru_cache(maxsize=1)
def _standing_top_m() -> float:
    """How high (m) above the ground under it the PhantomX standing level reaches: the top
    of its body band (:func:`~hexakit.kinematics.body.body_band`) at the standing height
    with the neutral legs. Made once."""
    from hexakit.geometry import phantomx
    from hexakit.kinematics.body import body_band, neutral_feet, robot_ik, robot_points

    robot = phantomx()
    points = robot_points(robot_ik(neutral_feet(robot), robot), robot)
    return body_band(robot, robot.standing_height, 0.0, 0.0, points)[1]


def _met_at(
    obstacles: list[Obstacle], terrain: Terrain, x: float, y: float
) -> tuple[list[bool], float, float]:
    """Which ``obstacles`` a robot standing at world (x, y) (m) meets where they overlap
    it seen from above, by the world's rules: the ground it stands on there is
    :meth:`~hexakit.world.world.World.ground_height`'s (the terrain raised onto what is
    low enough to stand on, :func:`~hexakit.world.world.raise_to_standable`); an
    obstacle is met unless it is such ground (:func:`~hexakit.world.world.standable`)
    or its z-range misses the robot's, from that ground to its top
    (:func:`~hexakit.world.obstacles.overlaps_band`). Returns the flags, that ground
    and the robot's top (m, world z)."""
    terrain_z = float(np.asarray(terrain.height_at(x, y)))
    ground = terrain_z
    if obstacles:
        z = raise_to_standable(
            np.array([terrain_z]), Prisms(tuple(obstacles)), np.array([x]), np.array([y])
        )
        ground = float(z[0])
    top = ground + _standing_top_m()
    met = [
        not bool(standable(ob.z_min, ob.height, terrain_z)) and overlaps_band(ob, ground, top)
        for ob in obstacles
    ]
    return met, ground, top


def parse_scenario(
    text: str, source: str = "<memory>", robot_radius_m: float | None = None
) -> Scenario:
    """Parse and validate scenario TOML ``text``; ``source`` names it in errors.

    ``robot_radius_m`` (default: the PhantomX's collision radius) is used to refuse a
    start where the robot would already touch an obstacle.
    """
    data = load_toml(text, source)
    top = TableReader(source, data, "")
    name = top.string("name")
    if not 0 < len(name) <= MAX_NAME_CHARS or not name.isprintable():
        raise top.fail("name", f"1 to {MAX_NAME_CHARS} printable characters", name)
    duration = top.number("duration_s", positive=True, maximum=MAX_DURATION_S)
    st = top.required_table("start")
    start = (
        st.number("x", magnitude=MAX_COORDINATE_M),
        st.number("y", magnitude=MAX_COORDINATE_M),
        math.radians(st.number("heading_deg", 0.0, magnitude=MAX_ANGLE_DEG)),
    )
    st.done()
    gl = top.required_table("goal")
    goal = (
        gl.number("x", magnitude=MAX_COORDINATE_M),
        gl.number("y", magnitude=MAX_COORDINATE_M),
        gl.number("radius", GOAL_RADIUS_M, positive=True, maximum=MAX_SIZE_M),
    )
    gl.done()

    obstacles: list[Obstacle] = []
    top.used.add("obstacles")
    raw = data.get("obstacles", [])
    if not isinstance(raw, list):
        raise top.fail("obstacles", "an array of tables ([[obstacles]])", raw)
    for i, item in enumerate(raw):
        if not isinstance(item, dict):
            raise ScenarioError(f"{source}: obstacles[{i}] must be a table, got {item!r}")
        obstacles.append(_obstacle(TableReader(source, item, f"obstacles[{i}]")))

    arena = None
    if (ar := top.sub("arena")) is not None:
        arena = Arena(
            ar.number("x_min", magnitude=MAX_COORDINATE_M),
            ar.number("x_max", magnitude=MAX_COORDINATE_M),
            ar.number("y_min", magnitude=MAX_COORDINATE_M),
            ar.number("y_max", magnitude=MAX_COORDINATE_M),
            ar.number("height", Arena.height, positive=True, maximum=MAX_SIZE_M),
        )
        ar.done()
        if not (arena.x_min < arena.x_max and arena.y_min < arena.y_max):
            raise ScenarioError(f"{source}: arena must have x_min < x_max and y_min < y_max")
        for label, (px, py) in (("start", start[:2]), ("goal", goal[:2])):
            if not (arena.x_min < px < arena.x_max and arena.y_min < py < arena.y_max):
                raise ScenarioError(f"{source}: the {label} ({px}, {py}) is outside the arena")

    gait = GaitOptions()
    if (g := top.sub("gait")) is not None:
        gait = GaitOptions(
            g.string("name", gait.name, choices=("tripod", "wave", "ripple")),
            g.number("cycle_time_s", gait.cycle_time_s, positive=True, maximum=MAX_CYCLE_TIME_S),
            g.number("step_height_m", gait.step_height_m, positive=True, maximum=MAX_STEP_HEIGHT_M),
        )
        g.done()
        if gait.cycle_time_s < MIN_CYCLE_TIME_S:
            raise g.fail(
                "cycle_time_s",
                f"a time >= {MIN_CYCLE_TIME_S:g} s and <= {MAX_CYCLE_TIME_S:g} s",
                gait.cycle_time_s,
            )
    sensors = SensorOptions()
    given: tuple[str, ...] = ()  # the height-beam switches the file sets
    if (s := top.sub("sensors")) is not None:
        d = sensors
        given = tuple(k for k in ("extra_front", "extra_sides") if s.has(k))
        sensors = SensorOptions(
            s.number("range_m", d.range_m, positive=True, maximum=MAX_SENSOR_RANGE_M),
            s.number("height", d.height, non_negative=True, maximum=MAX_SIZE_M),
            math.radians(
                s.number(
                    "beam_width_deg",
                    math.degrees(d.beam_width),
                    non_negative=True,
                    maximum=MAX_BEAM_WIDTH_DEG,
                )
            ),
            s.integer("rays", d.rays, minimum=1, maximum=MAX_RAYS),
            s.number("noise_std_m", d.noise_std_m, non_negative=True, maximum=MAX_SENSOR_RANGE_M),
            s.boolean("rear", d.rear),
            math.radians(
                s.number(
                    "front_beam_width_deg",
                    math.degrees(d.front_beam_width),
                    non_negative=True,
                    maximum=MAX_BEAM_WIDTH_DEG,
                )
            ),
            s.integer("front_rays", d.front_rays, minimum=1, maximum=MAX_RAYS),
            s.boolean("extra_front", d.extra_front),
            s.number("front_foot_m", d.front_foot_m, non_negative=True, maximum=MAX_SIZE_M),
            s.number("front_crouch_m", d.front_crouch_m, non_negative=True, maximum=MAX_SIZE_M),
            s.number("front_high_m", d.front_high_m, non_negative=True, maximum=MAX_SIZE_M),
            _tilt(s, "front_low_tilt_deg", d.front_low_tilt, down=True),
            _tilt(s, "front_up_tilt_deg", d.front_up_tilt, down=False),
            s.boolean("extra_sides", d.extra_sides),
            s.number("side_foot_m", d.side_foot_m, positive=True, maximum=MAX_SIZE_M),
            s.number("side_crouch_m", d.side_crouch_m, positive=True, maximum=MAX_SIZE_M),
        )
        if not sensors.side_foot_m < sensors.side_crouch_m:
            raise s.fail(
                "side_crouch_m",
                f"a height above side_foot_m = {sensors.side_foot_m:g} m",
                sensors.side_crouch_m,
            )
        s.done()
    controller = ControllerTable()
    if (c := top.sub("controller")) is not None:
        ctrl_name = c.string("name") if c.has("name") else None
        params = {k: v for k, v in c.table.items() if k != "name"}
        controller = ControllerTable(ctrl_name, params, source)
    terrain: Terrain = FlatGround()
    if (tr := top.sub("terrain")) is not None:
        terrain = terrain_from_table(tr)
    top.done()
    if len(given) < 2:  # a switch not set: as the scene needs
        needed = needs_height_beams(tuple(obstacles), terrain, sensors.height)
        auto = {k: needed for k in ("extra_front", "extra_sides") if k not in given}
        sensors = dataclasses.replace(sensors, **auto)

    if robot_radius_m is None:
        from hexakit.geometry import phantomx
        from hexakit.world.world import robot_radius

        robot_radius_m = robot_radius(phantomx())
    if arena is not None:
        sx, sy = start[:2]
        gap = min(sx - arena.x_min, arena.x_max - sx, sy - arena.y_min, arena.y_max - sy)
        if gap < robot_radius_m + ARENA_WALL_HALF_M:
            raise ScenarioError(
                f"{source}: at the start the robot (radius {robot_radius_m:.3f} m) overlaps "
                f"the arena wall ({gap:.3f} m from the start); move the start or the wall"
            )
    for label, (px, py) in (("start", start[:2]), ("goal", goal[:2])):
        met, ground, robot_top = _met_at(obstacles, terrain, px, py)
        for i, ob in enumerate(obstacles):
            if not met[i]:  # ground to stand on, or out of the robot's z-range
                continue
            where = (
                f"obstacles[{i}] (z {ob.z_min:g} to {ob.height:g} m; the robot standing "
                f"there on ground at z {ground:.3f} m reaches z {robot_top:.3f} m)"
            )
            allowed = (
                f"allowed: ground to stand on (bottom at or below the terrain, top at most "
                f"{STANDABLE_MAX_M:g} m above it), or an obstacle whose z-range misses the "
                f"robot's; move the {label} or the obstacle"
            )
            if distance_to(ob, (px, py)) <= 0:
                raise ScenarioError(
                    f"{source}: the {label} ({px}, {py}) is inside {where}; {allowed}"
                )
            if label == "start" and distance_to(ob, (px, py)) < robot_radius_m:
                raise ScenarioError(
                    f"{source}: at the start the robot (radius {robot_radius_m:.3f} m) "
                    f"overlaps {where}; {allowed}"
                )
    return Scenario(
        name,
        duration,
        start,
        goal,
        tuple(obstacles),
        arena,
        gait,
        sensors,
        controller,
        terrain,
        source,
        text,
    )


def load_scenario(name_or_path: str | Path) -> Scenario:
    """A built-in scenario by name (``front``, ``front-right``, ``front-left``, ``multi``),
    a scenario TOML file by path, or ``-`` for TOML on standard input.

    Raises
    ------
    ScenarioError
        The name is neither a built-in nor a readable regular file (the message says
        which: missing, a directory, a device or FIFO, a loop of links, unreadable, not
        UTF-8), or the file is invalid.
    """
    key = str(name_or_path)
    if key in BUILTIN_SCENARIOS:
        text = (
            resources.files("hexakit.world")
            .joinpath("scenarios")
            .joinpath(f"{key}.toml")
            .read_text()
        )
        return parse_scenario(text, f"builtin:{key}")
    if key == "-":
        if sys.stdin is None:
            raise ScenarioError("<stdin>: standard input is closed; give a scenario file")
        try:
            raw = sys.stdin.buffer.read(MAX_FILE_BYTES + 1)
        except (OSError, AttributeError, ValueError) as exc:
            raise ScenarioError(f"<stdin>: cannot read the scenario: {exc}") from None
        if len(raw) > MAX_FILE_BYTES:
            raise ScenarioError(f"<stdin>: a scenario is at most {MAX_FILE_BYTES} bytes")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise ScenarioError("<stdin>: not a text file (not UTF-8)") from None
        return parse_scenario(text, "<stdin>")
    shown = describe(key, 200)[1:-1]
    builtins = ", ".join(BUILTIN_SCENARIOS)
    try:
        st = os.stat(key)
    except FileNotFoundError:
        if os.path.islink(key):
            raise ScenarioError(f"{shown}: a symbolic link to nothing") from None
        raise ScenarioError(
            f"{shown}: no such scenario file, and not a built-in scenario ({builtins})"
        ) from None
    except OSError as exc:
        why = "a loop of symbolic links" if exc.errno == errno.ELOOP else exc.strerror
        raise ScenarioError(f"{shown}: cannot open the scenario file: {why}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ScenarioError(f"{shown}: is a directory, not a scenario file")
    if not stat.S_ISREG(st.st_mode):
        raise ScenarioError(
            f"{shown}: not a regular file (a device, FIFO or socket); give a .toml file, "
            "or - for standard input"
        )
    if st.st_size > MAX_FILE_BYTES:
        raise ScenarioError(
            f"{shown}: {st.st_size} bytes; a scenario file is at most {MAX_FILE_BYTES} bytes"
        )
    try:
        text = Path(key).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ScenarioError(f"{shown}: not a text file (not UTF-8)") from None
    except OSError as exc:
        raise ScenarioError(f"{shown}: cannot read the file: {exc.strerror}") from None
    return parse_scenario(text, shown)
