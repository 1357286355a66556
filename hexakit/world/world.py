"""The 2.5D world: a pymunk space with no gravity (the ground plane seen from above),
static extruded obstacles, and the robot's body, moved by the twist its feet produce.

Units: **pymunk is unit-less; hexakit gives it SI units throughout**: metres, kilograms,
seconds, radians. Its defaults assume pixels, so the collision slop is set here to
0.5 mm (pymunk's default of 0.1 would be 10 cm).

The robot's collision shape is a circle: the smallest circle about the body centre that
holds the body plate and the six feet of the neutral stance, plus 20 mm for the
stride (``robot_radius``, 0.266 m for the PhantomX). A circle turns on the spot without
sweeping new area, so a turn never pushes the body into a wall it was clear of, and the
clearance to an obstacle is one exact distance.

How the body moves (the top-down pattern of pymunk's own examples): a kinematic
*control body* is given the velocity that stance odometry measured; a pivot joint and a
gear joint tie the robot's dynamic body to it with bounded force and torque (the feet's
traction, μ·m·g). In free space the body follows the feet exactly; against an obstacle
the joints cannot push through it, pymunk's contact solver holds the body back, and
the feet slip. Every contact with an obstacle is recorded.

Heights (the "2.5" of 2.5D). pymunk stays a 2D engine of the plane; the third
dimension lives beside it, in world z (m, up, REP 103; z = 0 is the level of flat
ground, the datum of the terrain and of every obstacle's ``z_min`` and ``height``):

- **The ground** is the terrain (:mod:`~hexakit.world.terrain`) raised by every obstacle
  low enough to stand on (:data:`STANDABLE_MAX_M`): :meth:`World.ground_height`. What a
  foot may not enter is :meth:`World.foot_blocked`. Both are numpy over the obstacles'
  footprints (:class:`~hexakit.world.obstacles.Prisms`), not pymunk queries, and look
  only at the obstacles near the points (a grid of their bounding boxes,
  :class:`~hexakit.world.obstacles.BoxGrid`), so their cost does not grow with the
  number of obstacles in the scene; the ground only at those that can be ground at all
  over the terrain (in most scenes none or a few).
- **The body** occupies a band of heights, world z (:meth:`World.set_robot_band`: the
  body box and the upper legs, as the kinematics put them). Each obstacle's pymunk shape
  carries the category bit :data:`BLOCKING_CATEGORY` while its z-range [z_min, height]
  overlaps the band, and loses it when not; the robot's circle collides only with shapes
  that carry it (its ``ShapeFilter`` mask), so an obstacle entirely below the band passes
  under the body (the feet deal with it) and one entirely above passes over it. The arena
  walls always carry the bit. The bits are recomputed only when the band moves by more
  than :data:`BAND_TOLERANCE_M`; a shape that starts blocking while it overlaps the circle
  (a crouched robot rising under a table) begins a pymunk contact at the next step, and is
  recorded like any other. Until the band is first set, it is [0, ∞): every obstacle
  blocks, as in a world without heights.
- **The sensors' rays** are 3D (:meth:`World.raycast`, :meth:`World.raycast_many`): a
  ray from a point at a height, along a bearing, tilted by a pitch, meets an obstacle
  where its height is inside the obstacle's z-range, and the terrain where its height
  falls to the ground's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pymunk
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError
from hexakit.gait.command import MAX_STEP_UP_M
from hexakit.geometry import HexapodGeometry
from hexakit.kinematics.body import neutral_feet
from hexakit.planar import rotate_xy
from hexakit.world.obstacles import Box, Circle, Obstacle, Polygon, Prisms
from hexakit.world.terrain import FlatGround, Terrain

FloatArray = NDArray[np.float64]

ROBOT_CATEGORY = 0b001
"""The robot circle's pymunk category bit."""
OBSTACLE_CATEGORY = 0b010
"""Every obstacle and arena wall carries this bit (what the sensors' rays may meet)."""
BLOCKING_CATEGORY = 0b100
"""Carried by the obstacles whose z-range overlaps the robot's band, and by the walls: the
robot's circle collides only with these."""
_ROBOT_TYPE, _OBSTACLE_TYPE = 1, 2
ARENA_WALL = -1  # the obstacle index of the arena's walls
NOTHING = -2  # the obstacle index of a ray that met nothing
GROUND = -3  # the obstacle index of a ray that met the terrain

STANDABLE_MAX_M = MAX_STEP_UP_M
"""The highest obstacle top (m above the ground beside it) that counts as ground a foot
stands on: the gait's :data:`~hexakit.gait.command.MAX_STEP_UP_M`, 4 cm (its one home,
where the measurement is). The swing is planned to the ground under its touch-down
point, its apex the step height above the higher end, so a foot clears such a top and
lands on it; a tripod's feet stand 0.35–0.36 m from the opposite side of their triangle
(PhantomX, neutral stance), so one foot 4 cm up tilts the support plane by about 6°,
within what the body levels out. It is also the height below which ``iwa``'s front beams
prove an obstacle low enough to step over, so nothing it steps toward is a top the feet
may neither stand on nor (when deep) stride across. Anything taller is an obstacle a
foot must not enter (:meth:`World.foot_blocked`)."""
BAND_TOLERANCE_M = 0.001
"""The robot's band is re-applied to pymunk only when an end moves by more than this (m)."""
RAY_STEP_M = 0.01
"""Along a ray over uneven terrain the ground is sampled this often (m, horizontally),
then the crossing is refined by bisection to well under a millimetre; terrain detail
finer than this may be stepped over (heightmap cells are at least 5 mm)."""
_BISECTIONS = 30
CLEARANCE_FIRST_M = 0.1
"""The clearance search starts this far (m) beyond the last answer's nearest shape."""
CLEARANCE_WIDEN = 4.0
"""When nothing is within the search radius, it grows by this factor (up to the maximum)."""


def standable(z_min: ArrayLike, top: ArrayLike, ground: ArrayLike) -> NDArray[np.bool_]:
    """Whether an obstacle from ``z_min`` to ``top`` (m, world z) is ground a foot stands on
    over terrain at height ``ground`` (m, world z): its bottom at or below the terrain
    (nothing to get under) and its top at most :data:`STANDABLE_MAX_M` above it. The
    world's one rule for it (:meth:`World.ground_height`, :meth:`World.foot_blocked`, the
    scenario's start and goal checks); arrays broadcast."""
    z_lo, z_hi, g = (np.asarray(v, dtype=np.float64) for v in (z_min, top, ground))
    return np.asarray((z_lo <= g) & (z_hi - g <= STANDABLE_MAX_M))


def raise_to_standable(z: FloatArray, prisms: Prisms, x: FloatArray, y: FloatArray) -> FloatArray:
    """``z`` (n,), the terrain's heights (m, world z) under world points ``x``, ``y`` (n,)
    (m), raised in place to the top of every :func:`standable` obstacle of ``prisms``
    whose footprint holds the point: the ground a foot stands on there
    (:meth:`World.ground_height`). Returns ``z``."""
    if len(prisms):
        pts, obs = prisms.containing(x, y)
        if len(pts):
            ok = World._standable(prisms, pts, obs, z)
            np.maximum.at(z, pts[ok], prisms.top[obs[ok]])
    return z


def robot_radius(geometry: HexapodGeometry, stride_margin_m: float = 0.02) -> float:
    """Radius (m) of the robot's collision circle: body and neutral feet, plus a margin."""
    feet = np.hypot(*neutral_feet(geometry)[:, :2].T).max()
    body = max(math.hypot(x, y) for x, y in geometry.outline)
    return float(max(feet, body) + stride_margin_m)


class Contact(NamedTuple):
    """One collision: the robot started touching an obstacle."""

    time_s: float
    """Simulation time of the first touch, s."""
    x: float
    """Contact point, world frame, m."""
    y: float
    """Contact point, world frame, m."""
    obstacle: int
    """Index of the obstacle in the scenario, or ARENA_WALL (−1) for the arena."""


class RayHit(NamedTuple):
    """The nearest obstacle or ground along a ray."""

    distance: float
    """From the ray's start to the hit, along the ray (slant), m."""
    x: float
    """Hit point, world frame, m."""
    y: float
    """Hit point, world frame, m."""
    obstacle: int
    """Index of the obstacle hit; ARENA_WALL (−1) for a wall, GROUND (−3) for the terrain."""
    z: float = math.nan
    """Hit point, world z, m."""


class RayHits(NamedTuple):
    """The answers of :meth:`World.raycast_many`, one row per ray."""

    distance: FloatArray
    """``(n,)`` m along each ray (slant) to its hit; its length when it met nothing."""
    point: FloatArray
    """``(n, 3)`` hit points, world frame, m; NaN where nothing was met."""
    obstacle: NDArray[np.intp]
    """``(n,)`` obstacle index, ARENA_WALL, GROUND, or NOTHING (−2)."""


ARENA_WALL_HALF_M = 0.01
"""An arena wall reaches this far (m) each side of the arena's edge."""


@dataclass(frozen=True)
class Arena:
    """Walls around the rectangle [x_min, x_max] × [y_min, y_max] (m), ``height`` m tall."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    height: float = 0.5


class World:
    """The pymunk space with the obstacles and the robot.

    Parameters
    ----------
    geometry : HexapodGeometry
        Sets the robot's collision radius and mass.
    obstacles : sequence of Box, Circle, Polygon
    start : (x, y, yaw)
        Initial body pose in the world: metres and radians.
    arena : Arena, optional
    traction_coefficient : float
        μ of the feet on the ground: the joints pull with at most μ·m·g.
    terrain : Terrain
        The ground's height (:mod:`hexakit.world.terrain`), flat by default.
    """

    def __init__(
        self,
        geometry: HexapodGeometry,
        obstacles: tuple[Obstacle, ...] = (),
        start: tuple[float, float, float] = (0.0, 0.0, 0.0),
        arena: Arena | None = None,
        traction_coefficient: float = 0.8,
        terrain: Terrain | None = None,
    ) -> None:
        self.geometry = geometry
        self.obstacles = tuple(obstacles)
        self.arena = arena
        self.terrain: Terrain = FlatGround() if terrain is None else terrain
        self.radius = robot_radius(geometry)
        self.time_s = 0.0
        self.contacts: list[Contact] = []
        self.max_penetration_m = 0.0

        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.collision_slop = 0.0005  # metres
        space.iterations = 20
        self.space = space
        self._obstacle_of: dict[pymunk.Shape, tuple[int, float, float]] = {}  # index, z-range
        self._shapes: list[pymunk.Shape] = []  # the obstacles' shapes, in obstacle order
        static = space.static_body
        for i, ob in enumerate(self.obstacles):
            shape = _shape_for(ob, static)
            self._add_obstacle(shape, i, ob.z_min, ob.height)
            self._shapes.append(shape)
        walls: list[Box] = []
        if arena is not None:
            corners = [
                (arena.x_min, arena.y_min),
                (arena.x_max, arena.y_min),
                (arena.x_max, arena.y_max),
                (arena.x_min, arena.y_max),
            ]
            for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
                # Walls are segments reaching ARENA_WALL_HALF_M each side of the edge.
                wall = pymunk.Segment(static, a, b, ARENA_WALL_HALF_M)
                self._add_obstacle(wall, ARENA_WALL, 0.0, arena.height)
                length = math.hypot(b[0] - a[0], b[1] - a[1]) + 2 * ARENA_WALL_HALF_M
                yaw = math.atan2(b[1] - a[1], b[0] - a[0])
                mid = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
                walls.append(Box(*mid, length, 2 * ARENA_WALL_HALF_M, yaw, arena.height))
        # The same obstacles as arrays: the feet's queries (obstacles only) and the rays'
        # (obstacles and walls, the walls as boxes of the segments' thickness).
        self._prisms = Prisms(self.obstacles)
        self._ray_prisms = Prisms(
            self.obstacles + tuple(walls),
            tuple(range(len(self.obstacles))) + (ARENA_WALL,) * len(walls),
        )
        self._standable_prisms = self._prisms
        self._ground_terrain: Terrain | None = None  # the terrain it was chosen for
        self._blocking = np.ones(len(self.obstacles), dtype=bool)
        self._clearance_search_m = CLEARANCE_FIRST_M + self.radius
        """Where :meth:`clearance` starts searching (m from the body centre): a hint only."""
        self.band: tuple[float, float] = (0.0, math.inf)

        mass = geometry.body_mass_kg
        body = pymunk.Body(mass, pymunk.moment_for_circle(mass, 0.0, self.radius))
        body.position = (start[0], start[1])
        body.angle = start[2]
        shape = pymunk.Circle(body, self.radius)
        shape.friction = 0.3
        shape.elasticity = 0.0
        shape.collision_type = _ROBOT_TYPE
        shape.filter = pymunk.ShapeFilter(categories=ROBOT_CATEGORY, mask=BLOCKING_CATEGORY)
        space.add(body, shape)
        self.body, self.shape = body, shape

        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        control.position = body.position
        control.angle = body.angle
        traction_n = traction_coefficient * mass * 9.81
        pivot = pymunk.PivotJoint(control, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0  # match velocities only
        pivot.max_force = traction_n
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = traction_n * self.radius  # the feet's turning traction, N·m
        space.add(control, pivot, gear)
        self.control = control

        space.on_collision(
            _ROBOT_TYPE, _OBSTACLE_TYPE, begin=self._begin, post_solve=self._post_solve
        )

    def _add_obstacle(self, shape: pymunk.Shape, index: int, z_min: float, height: float) -> None:
        shape.friction = 0.3
        shape.elasticity = 0.0
        shape.collision_type = _OBSTACLE_TYPE
        shape.filter = _OBSTACLE_FILTER[True]
        self.space.add(shape)
        self._obstacle_of[shape] = (index, z_min, height)

    def _other(self, arbiter: pymunk.Arbiter) -> int:
        a, b = arbiter.shapes
        other = b if a is self.shape else a
        return self._obstacle_of.get(other, (ARENA_WALL, 0.0, 0.0))[0]

    def _begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        points = arbiter.contact_point_set.points
        x, y = points[0].point_a if points else self.body.position
        self.contacts.append(Contact(self.time_s, float(x), float(y), self._other(arbiter)))

    def _post_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        for p in arbiter.contact_point_set.points:
            self.max_penetration_m = max(self.max_penetration_m, -float(p.distance))

    # ------------------------------------------------------------------ state
    @property
    def pose(self) -> tuple[float, float, float]:
        """Body (x, y, yaw) in the world: metres, metres, radians."""
        x, y = self.body.position  # (pymunk gives Python floats)
        return (x, y, self.body.angle)

    @property
    def velocity(self) -> tuple[float, float, float]:
        """Body (vx, vy, wz) in the world frame: m/s, m/s, rad/s."""
        v = self.body.velocity
        return (float(v.x), float(v.y), float(self.body.angular_velocity))

    def step(self, twist_body: tuple[float, float, float], dt: float) -> None:
        """Advance the world by ``dt`` s with the feet pushing at ``twist_body``.

        ``twist_body`` is (vx, vy, wz) in the body frame (m/s, m/s, rad/s), as stance
        odometry measures it. pymunk (Chipmunk) moves positions at the start of a step
        with the velocities solved at the end of the previous one, so the body's pose
        lags the feet by one world step (10 ms at the default rate).
        """
        vx, vy, wz = twist_body
        self.control.velocity = rotate_xy(vx, vy, self.body.angle)  # body → world frame
        self.control.angular_velocity = wz
        self.space.step(dt)
        self.time_s += dt

    def set_robot_band(self, z_low: float, z_high: float) -> None:
        """The heights the robot's body and upper legs occupy now: world z, m, z_low ≤ z_high.

        From now on the robot's circle collides (and contacts are recorded) only with the
        arena walls and the obstacles whose z-range [z_min, height] overlaps
        [z_low, z_high] (:func:`~hexakit.world.obstacles.overlaps_band`); an obstacle
        entirely below passes under the body, one entirely above passes over it. The
        pymunk filters are updated only when an end of the band has moved by more than
        :data:`BAND_TOLERANCE_M` since they last were (and then only the shapes whose
        answer changed). :attr:`band` is the band last applied.

        Raises
        ------
        InputError
            The ends are not finite numbers with z_low ≤ z_high (z_high may be ∞).
        """
        if not (math.isfinite(z_low) and not math.isnan(z_high) and z_low <= z_high):
            raise InputError(
                f"set_robot_band: need finite z_low <= z_high (m, world z), got {z_low!r}, "
                f"{z_high!r}"
            )
        lo, hi = self.band
        moved_high = abs(z_high - hi) > BAND_TOLERANCE_M if math.isfinite(hi) else z_high != hi
        if abs(z_low - lo) <= BAND_TOLERANCE_M and not moved_high:
            return
        self.band = (float(z_low), float(z_high))
        p = self._prisms
        blocking = (p.z_min <= z_high) & (p.top >= z_low)
        for i in np.flatnonzero(blocking != self._blocking):
            self._shapes[i].filter = _OBSTACLE_FILTER[bool(blocking[i])]
        self._blocking = blocking

    @property
    def blocking(self) -> NDArray[np.bool_]:
        """``(n_obstacles,)``: True where an obstacle overlaps the robot's band (a copy)."""
        return np.array(self._blocking, dtype=bool)

    # ---------------------------------------------------------------- heights
    @staticmethod
    def _standable(
        p: Prisms, pts: NDArray[np.intp], obs: NDArray[np.intp], ground: FloatArray
    ) -> NDArray[np.bool_]:
        """Which (point, obstacle) pairs are ground to stand on, over terrain ``ground``
        (``obs`` indexes the obstacles of ``p``): :func:`standable` of each pair."""
        return standable(p.z_min[obs], p.top[obs], ground[pts])

    def _ground_prisms(self) -> Prisms:
        """The obstacles that can be ground to stand on somewhere over :attr:`terrain` (as
        :class:`Prisms`): what :meth:`ground_height` asks about.

        When the terrain says how high its ground can be (``height_bounds()``: at most
        g_hi), an obstacle with ``z_min > g_hi``, or with ``top − g_hi > STANDABLE_MAX_M``,
        is never standable: at any ground g ≤ g_hi, ``z_min ≤ g`` fails, and so does
        ``top − g ≤ STANDABLE_MAX_M`` (``top − g`` rounds to no less than ``top − g_hi``).
        So the others answer every question exactly as all of them would; on flat ground
        they are those with ``z_min ≤ 0`` and ``height ≤ STANDABLE_MAX_M``. A terrain
        without bounds keeps them all. Chosen when first asked and again whenever
        :attr:`terrain` is another object."""
        if self.terrain is not self._ground_terrain:
            bounds = getattr(self.terrain, "height_bounds", None)
            p = self._prisms
            if bounds is None:
                self._standable_prisms = p
            else:
                g_hi = float(bounds()[1])
                can = (p.z_min <= g_hi) & (p.top - g_hi <= STANDABLE_MAX_M)
                kept = tuple(o for o, c in zip(self.obstacles, can.tolist(), strict=True) if c)
                self._standable_prisms = p if len(kept) == len(p) else Prisms(kept)
            self._ground_terrain = self.terrain
        return self._standable_prisms

    @property
    def level(self) -> bool:
        """True when the ground is at z = 0 everywhere: flat terrain and no obstacle a
        foot could stand on (then :meth:`ground_height` is 0 at every point, and the loop
        does not ask)."""
        return isinstance(self.terrain, FlatGround) and not len(self._ground_prisms())

    def ground_height(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """The height a foot stands on at (x, y): world frame, m in, world z in m out.

        The terrain's height, raised to the top of every *standable* obstacle whose
        footprint holds the point: one whose bottom is at or below the terrain there
        (nothing to get under) and whose top is at most :data:`STANDABLE_MAX_M` above it.
        On flat ground: ``z_min == 0`` and ``height <= STANDABLE_MAX_M``. ``x`` and ``y``
        broadcast; the result has their shape. Only the obstacles that can be standable
        somewhere over the terrain are asked (:meth:`_ground_prisms`): the same answer.
        """
        xa, ya = np.asarray(x, np.float64), np.asarray(y, np.float64)
        if xa.shape != ya.shape:
            xa, ya = np.broadcast_arrays(xa, ya)
        if xa.ndim == 1:  # (the gait's and the contact's points: no reshaping)
            return self.ground_height_unchecked(xa, ya)
        return self.ground_height_unchecked(xa.reshape(-1), ya.reshape(-1)).reshape(xa.shape)

    def ground_height_unchecked(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """:meth:`ground_height` of flat float arrays ``x``, ``y`` ``(n,)`` (m, world
        frame), without its checks: for callers whose points are already such arrays (the
        loop's gait and contact questions, every tick)."""
        if isinstance(self.terrain, FlatGround):
            z = np.zeros(len(x))
        else:
            z = np.array(self.terrain.height_at(x, y), dtype=np.float64).reshape(-1)
        return raise_to_standable(z, self._ground_prisms(), x, y)

    def foot_blocked(self, points: ArrayLike) -> NDArray[np.bool_]:
        """Where a foot may not be: ``points`` ``(..., 3)`` world frame, m → ``(...)`` bool.

        True where a point is inside an obstacle's volume (inside its footprint, closed,
        with z_min ≤ z < height) that is not standable ground there (see
        :meth:`ground_height`): a foot must never land there, and a swinging foot that
        is there has hit the obstacle. Standable obstacles are ground, not obstacles;
        being below the ground itself is not "blocked" (that is the ground's business).
        """
        pa = np.asarray(points, dtype=np.float64)
        if pa.shape[-1:] != (3,):
            raise InputError(f"foot_blocked: points must have shape (..., 3), got {pa.shape}")
        flat = pa.reshape(-1, 3)
        out = np.zeros(len(flat), dtype=bool)
        pts, obs = self._prisms.containing(flat[:, 0], flat[:, 1])
        if len(pts):
            ground = np.zeros(len(flat))
            uniq = np.unique(pts)
            ground[uniq] = self.terrain.height_at(flat[uniq, 0], flat[uniq, 1])
            z = flat[pts, 2]
            p = self._prisms
            inside = (p.z_min[obs] <= z) & (z < p.top[obs]) & ~self._standable(p, pts, obs, ground)
            out[pts[inside]] = True
        return np.asarray(out.reshape(pa.shape[:-1]))

    # ---------------------------------------------------------------- queries
    def clearance(self, max_distance: float = 5.0) -> float:
        """Distance (m) from the robot's circle to the nearest obstacle it can hit now
        (one overlapping the band, or a wall; negative: overlap).

        ``inf`` when nothing is within ``max_distance`` (m) of the circle.

        pymunk's nearest-shape query looks at every shape whose bounding box is within
        its search radius, so this searches only as far as it must: first a little beyond
        the last answer (the robot moves millimetres per tick), then four times as far,
        and so on up to ``max_distance``. The nearest shape within a smaller radius is
        the nearest of all, so the answer is exactly that of one search to
        ``max_distance`` (tested against that search).
        """
        reach = max_distance + self.radius  # from the circle's centre
        position, query = self.body.position, self.space.point_query_nearest
        radius, hit = self._clearance_search_m, None
        while radius < reach:
            hit = query(position, radius, _BLOCKING_FILTER)
            if hit is not None:
                break
            radius *= CLEARANCE_WIDEN
        if hit is None:  # nothing nearer: the full search
            hit = query(position, reach, _BLOCKING_FILTER)
        if hit is None:
            self._clearance_search_m = CLEARANCE_FIRST_M + self.radius
            return math.inf
        self._clearance_search_m = max(float(hit.distance), 0.0) + CLEARANCE_FIRST_M
        return float(hit.distance) - self.radius

    def raycast(
        self, start: tuple[float, float, float], bearing: float, tilt: float, length: float
    ) -> RayHit | None:
        """The nearest obstacle or ground along one 3D ray (None: nothing within ``length``).

        ``start`` is (x, y, z), world frame, m; ``bearing`` the ray's direction in the
        plane, rad, world frame (counter-clockwise from +x); ``tilt`` its pitch, rad,
        positive down (|tilt| < 90°); ``length`` m along the ray. See :meth:`raycast_many`.
        """
        hits = self.raycast_many(
            np.array([start], dtype=np.float64),
            np.array([bearing]),
            np.array([tilt]),
            np.array([length]),
        )
        if hits.obstacle[0] == NOTHING:
            return None
        x, y, z = hits.point[0]
        return RayHit(float(hits.distance[0]), float(x), float(y), int(hits.obstacle[0]), float(z))

    def raycast_many(
        self, start: FloatArray, bearing: FloatArray, tilt: FloatArray, length: FloatArray
    ) -> RayHits:
        """Many 3D rays at once: the first obstacle or ground each meets.

        Parameters
        ----------
        start : (n, 3) ndarray, m, world frame
            Where each ray starts (x, y, z).
        bearing : (n,) ndarray, rad, world frame
            Direction in the plane, counter-clockwise from +x.
        tilt : (n,) ndarray, rad
            Pitch of each ray, **positive down**, |tilt| < 90°: the ray's height after a
            distance s along it is z − s·sin(tilt).
        length : (n,) ndarray, m
            How far along each ray to look (slant).

        Notes
        -----
        A ray meets an obstacle (or an arena wall) at the first point inside the
        obstacle's footprint where its height is inside the obstacle's z-range
        [z_min, height]: the side face, or the top or the underside it dips or rises
        through. A horizontal ray exactly at an obstacle's top grazes it and does not
        meet it (the same rule as a foot: the volume is z_min ≤ z < height). It meets
        the terrain where its height falls to the terrain's (exact on flat ground;
        elsewhere sampled every :data:`RAY_STEP_M` and refined by bisection). Standable
        obstacles are met as obstacles (their index), the terrain as GROUND. The nearest
        is the answer.
        """
        start = np.asarray(start, dtype=np.float64).reshape(-1, 3)
        n = len(start)
        bearing, tilt, length = (_per_ray(v, n) for v in (bearing, tilt, length))
        check_tilt(tilt)
        return self.raycast_many_unchecked(start, bearing, tilt, length)

    def raycast_many_unchecked(
        self, start: FloatArray, bearing: FloatArray, tilt: FloatArray, length: FloatArray
    ) -> RayHits:
        """:meth:`raycast_many` without its checks, for callers that made the rays
        themselves (the sensors): ``start`` ``(n, 3)``, the others ``(n,)`` float arrays
        (m, rad, world frame), every |tilt| < 90° (:func:`check_tilt`)."""
        n = len(start)
        cos_t = np.cos(tilt)
        slope = np.sin(tilt) / cos_t  # height lost per metre of horizontal travel
        reach = length * cos_t  # horizontal length of each ray
        direction = np.empty((n, 2))  # unit vectors in the plane
        np.cos(bearing, out=direction[:, 0])
        np.sin(bearing, out=direction[:, 1])
        z0 = start[:, 2]
        best = np.full(n, np.inf)  # horizontal distance of the nearest hit
        what = np.full(n, NOTHING, dtype=np.intp)
        hit_xy = None  # where pymunk found the hit (level rays), else NaN

        level = isinstance(self.terrain, FlatGround) and bool((tilt == 0.0).any())
        exact: NDArray[np.intp] | slice = slice(None)  # the rays to solve with numpy
        if level:
            hit_xy = np.full((n, 2), np.nan)
            exact = self._level_rays(start, bearing, tilt, length, best, what, hit_xy)
            if not len(exact):  # every ray answered by pymunk: level, over flat ground
                met = np.isfinite(best)
                distance = np.where(met, best, length)
                point = np.column_stack([hit_xy, np.where(met, z0, np.nan)])
                return RayHits(distance, point, what)
        r, k, t_in, t_out = self._ray_prisms.ray_spans(
            start[exact, :2], direction[exact], reach[exact]
        )
        if level:
            r = np.asarray(exact)[r]  # back to the indices of all rays
        if len(r):
            self._nearest_crossing(r, k, t_in, t_out, z0, slope, reach, best, what)

        t_ground = self._ground_along(start[exact], direction[exact], slope[exact], reach[exact])
        if level:
            t_all = np.full(n, np.inf)
            t_all[exact] = t_ground
            t_ground = t_all
        ground = t_ground < best
        best = np.where(ground, t_ground, best)
        what = np.where(ground, GROUND, what)

        met = np.isfinite(best)
        t = np.where(met, best, 0.0)
        distance = np.where(met, t / cos_t, length)
        xy = start[:, :2] + direction * t[:, None]
        if hit_xy is not None:
            xy = np.where(np.isnan(hit_xy), xy, hit_xy)
        point = np.empty((n, 3))
        point[:, :2] = xy
        point[:, 2] = z0 - t * slope
        return RayHits(distance, np.where(met[:, None], point, np.nan), what)

    def _nearest_crossing(
        self,
        r: NDArray[np.intp],
        k: NDArray[np.intp],
        t_in: FloatArray,
        t_out: FloatArray,
        z0: FloatArray,
        slope: FloatArray,
        reach: FloatArray,
        best: FloatArray,
        what: NDArray[np.intp],
    ) -> None:
        """The first obstacle each ray meets in 3D, from where its line crosses footprints.

        Pair (r, k) crosses footprint k over horizontal distances [t_in, t_out] (m); the
        ray is inside the obstacle's z-range [z_min, height] over another interval (its
        height z0 − t·slope); the ray meets the obstacle at the start of the overlap of the
        two within [0, reach]. The nearest per ray is written into ``best`` (m, horizontal)
        and ``what`` (the obstacle's label) where it is nearer than what they hold."""
        p = self._ray_prisms
        zr, sl = z0.take(r), slope.take(r)
        top, bottom = p.top.take(k), p.z_min.take(k)
        lo, hi = np.maximum(t_in, 0.0), np.minimum(t_out, reach.take(r))
        flat = sl == 0.0
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t_top = (zr - top) / sl  # where the ray's height is the top
            t_bottom = (zr - bottom) / sl  # where it is the bottom
        if flat.any():
            z_lo = np.where(flat, -np.inf, np.minimum(t_top, t_bottom))
            z_hi = np.where(flat, np.inf, np.maximum(t_top, t_bottom))
            level_inside = (bottom <= zr) & (zr < top)
            lo = np.maximum(lo, z_lo)
            hi = np.minimum(hi, z_hi)
            hit = (lo <= hi) & (~flat | level_inside)
        else:
            lo = np.maximum(lo, np.minimum(t_top, t_bottom))
            hit = lo <= np.minimum(hi, np.maximum(t_top, t_bottom))
        r, k, lo = r[hit], k[hit], lo[hit]
        order = np.lexsort((lo, r))  # by ray, nearest first
        r, k, lo = r.take(order), k.take(order), lo.take(order)
        first = np.empty(len(r), dtype=bool)  # the nearest of each ray
        first[:1] = True
        np.not_equal(r[1:], r[:-1], out=first[1:])
        rays = r[first]
        best[rays] = lo[first]
        what[rays] = p.labels.take(k[first])

    def _level_rays(
        self,
        start: FloatArray,
        bearing: FloatArray,
        tilt: FloatArray,
        length: FloatArray,
        best: FloatArray,
        what: NDArray[np.intp],
        hit_xy: FloatArray,
    ) -> NDArray[np.intp]:
        """The cheap case first: a level ray over flat ground, starting outside every
        footprint, asks pymunk for the first shape it crosses (``segment_query_first``);
        when that shape's z-range holds the ray's height, that is the answer (filled in
        ``best``, ``what``, ``hit_xy``). Returns the indices of the rays still to solve
        exactly (tilted ones, over terrain, starting in a footprint, or whose first shape
        the ray passes over or under)."""
        n = len(start)
        cheap = (tilt == 0.0) & (start[:, 2] > 0.0) & isinstance(self.terrain, FlatGround)
        if cheap.any() and len(self._ray_prisms):
            # A ray starting inside a footprint goes the exact way (pymunk's segment query
            # does not report the shape it starts in). Ask pymunk first whether any shape's
            # box is near the starts at all: in open space, none is.
            lo, hi = start[:, :2].min(axis=0), start[:, :2].max(axis=0)
            box = pymunk.BB(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
            if self.space.bb_query(box, _RAY_FILTER):
                inside, _ = self._ray_prisms.containing(start[:, 0], start[:, 1])
                cheap[inside] = False
        solved = np.zeros(n, dtype=bool)
        rows = np.flatnonzero(cheap).tolist()
        if not rows:
            return np.flatnonzero(~solved)
        xyz, bear, reach_m = start[rows].tolist(), bearing[rows].tolist(), length[rows].tolist()
        query, shape_of = self.space.segment_query_first, self._obstacle_of
        for i, (sx, sy, z), a, reach in zip(rows, xyz, bear, reach_m, strict=True):
            end = (sx + reach * math.cos(a), sy + reach * math.sin(a))
            info = query((sx, sy), end, 0.0, _RAY_FILTER)
            if info is None:
                solved[i] = True  # nothing, and flat ground never meets a level ray
                continue
            index, z_min, top = shape_of[info.shape]
            if info.alpha > 0.0 and z_min <= z < top:
                best[i] = info.alpha * math.hypot(end[0] - sx, end[1] - sy)
                what[i] = index
                hit_xy[i] = (info.point.x, info.point.y)
                solved[i] = True
        return np.flatnonzero(~solved)

    def _ground_along(
        self, start: FloatArray, direction: FloatArray, slope: FloatArray, reach: FloatArray
    ) -> FloatArray:
        """Horizontal distance along each ray to where it meets the terrain (inf: never)."""
        z0 = start[:, 2]
        if isinstance(self.terrain, FlatGround):
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                t = np.where(z0 <= 0.0, 0.0, np.where(slope > 0, z0 / slope, np.inf))
            return np.where(t <= reach, t, np.inf)
        steps = math.ceil(float(reach.max(initial=0.0)) / RAY_STEP_M) + 1
        t = np.minimum(np.arange(steps + 1) * RAY_STEP_M, reach[:, None])  # (n, steps + 1)

        def above(tt: FloatArray, rows: NDArray[np.intp]) -> FloatArray:
            x = start[rows, 0, None] + direction[rows, 0, None] * tt
            y = start[rows, 1, None] + direction[rows, 1, None] * tt
            ground = np.asarray(self.terrain.height_at(x, y), dtype=np.float64)
            return np.asarray(z0[rows, None] - slope[rows, None] * tt - ground)

        rows = np.arange(len(start))
        under = above(t, rows) <= 0.0
        met = under.any(axis=1)
        j = np.argmax(under, axis=1)
        out = np.full(len(start), np.inf)
        out[met & (j == 0)] = 0.0
        refine = np.flatnonzero(met & (j > 0))
        if len(refine):
            a = t[refine, j[refine] - 1]
            b = t[refine, j[refine]]
            for _ in range(_BISECTIONS):
                m = 0.5 * (a + b)
                down = above(m[:, None], refine)[:, 0] <= 0.0
                a, b = np.where(down, a, m), np.where(down, m, b)
            out[refine] = b
        return out


_BLOCKING_FILTER = pymunk.ShapeFilter(mask=BLOCKING_CATEGORY)
"""What the clearance measures to: the shapes the robot's circle can hit now."""
_RAY_FILTER = pymunk.ShapeFilter(mask=OBSTACLE_CATEGORY)
"""What a sensor's ray may meet: every obstacle and wall, whatever the robot's band."""

_OBSTACLE_FILTER = {
    True: pymunk.ShapeFilter(categories=OBSTACLE_CATEGORY | BLOCKING_CATEGORY),
    False: pymunk.ShapeFilter(categories=OBSTACLE_CATEGORY),
}
"""An obstacle shape's filter while it overlaps the robot's band (True) and while not."""


def check_tilt(tilt: FloatArray) -> None:
    """Refuse rays not within ±90° of level (``tilt`` ``(n,)``, rad, positive down; NaN
    refused too): what :meth:`World.raycast_many` checks, for callers of
    :meth:`World.raycast_many_unchecked` that made their rays themselves (the sensors)."""
    if not (np.abs(tilt) < 0.5 * math.pi).all():
        raise InputError("raycast: tilt must be within ±90° (rad, positive down)")


def _per_ray(values: ArrayLike, n: int) -> FloatArray:
    """``values`` as a float array ``(n,)`` (one per ray), broadcast when it is not one."""
    a = np.asarray(values, dtype=np.float64)
    return a if a.shape == (n,) else np.broadcast_to(a, (n,))


def _shape_for(ob: Obstacle, static: pymunk.Body) -> pymunk.Shape:
    if isinstance(ob, Circle):
        return pymunk.Circle(static, ob.radius, (ob.x, ob.y))
    if isinstance(ob, (Box, Polygon)):
        return pymunk.Poly(static, [tuple(p) for p in ob.outline().tolist()], radius=0.0)
    raise TypeError(f"unknown obstacle {ob!r}")
