"""The world's third dimension: the ground a foot stands on, where a foot may not be, the
robot's band of heights in pymunk, and 3D rays against obstacles' z-ranges and terrain."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.geometry import phantomx
from hexakit.world import Arena, Box, Circle, Heightmap, Polygon, Ramp, Rough, World
from hexakit.world.obstacles import Obstacle, distance_to
from hexakit.world.world import ARENA_WALL, GROUND, NOTHING, STANDABLE_MAX_M

ROBOT = phantomx()


# ------------------------------------------------------------------ ground_height
def test_ground_height_is_the_terrain_raised_by_standable_obstacles() -> None:
    bar = Box(1.0, 0.0, 0.1, 1.0, 0.0, 0.02)  # 2 cm: ground
    wall = Box(2.0, 0.0, 0.1, 1.0, 0.0, 0.3)  # too tall to stand on
    table = Box(3.0, 0.0, 0.4, 0.4, 0.0, 0.25, 0.2)  # floats: the ground under it is the floor
    edge = Circle(4.0, 0.0, 0.1, STANDABLE_MAX_M)  # exactly the limit: ground
    world = World(ROBOT, (bar, wall, table, edge))
    z = world.ground_height([0.0, 1.0, 1.05, 2.0, 3.0, 4.0, 4.2], 0.0)
    np.testing.assert_allclose(z, [0.0, 0.02, 0.02, 0.0, 0.0, STANDABLE_MAX_M, 0.0])
    assert world.ground_height(1.0, 0.0).shape == ()
    assert world.ground_height(np.zeros((2, 3)), 0.0).shape == (2, 3)


def test_ground_height_follows_the_terrain_and_a_rock_on_it() -> None:
    ramp = Ramp(1.0, 2.0, 0.2)
    # A rock 2 cm proud of the ramp where the ramp is 0.1 m high; its bottom is buried.
    rock = Box(1.5, 0.0, 0.04, 0.04, 0.0, 0.12)
    world = World(ROBOT, (rock,), terrain=ramp)
    np.testing.assert_allclose(world.ground_height([0.5, 1.25, 2.5], 0.0), [0.0, 0.05, 0.2])
    assert world.ground_height(1.5, 0.0) == pytest.approx(0.12)
    # The same rock on flat ground is 12 cm tall: an obstacle, not ground.
    assert World(ROBOT, (rock,)).ground_height(1.5, 0.0) == 0.0


# ------------------------------------------------------------------ foot_blocked
def test_foot_blocked_inside_the_volume_of_what_cannot_be_stood_on() -> None:
    wall = Box(1.0, 0.0, 0.2, 0.2, 0.0, 0.3)
    table = Box(2.0, 0.0, 0.2, 0.2, 0.0, 0.25, 0.2)
    bar = Box(3.0, 0.0, 0.2, 0.2, 0.0, 0.02)
    world = World(ROBOT, (wall, table, bar))
    pts = np.array(
        [
            [1.0, 0.0, 0.0],  # in the wall
            [1.0, 0.0, 0.3],  # on its top: outside (z < height)
            [1.2, 0.0, 0.05],  # beside it
            [2.0, 0.0, 0.05],  # under the table
            [2.0, 0.0, 0.22],  # in the table top
            [3.0, 0.0, 0.01],  # in the standable bar: it is ground
        ]
    )
    assert world.foot_blocked(pts).tolist() == [True, False, False, False, True, False]
    assert world.foot_blocked(pts.reshape(2, 3, 3)).shape == (2, 3)
    with pytest.raises(InputError, match=r"\(\.\.\., 3\)"):
        world.foot_blocked(np.zeros((4, 2)))


def _obstacles() -> st.SearchStrategy[Obstacle]:
    coord = st.floats(-1.0, 1.0)
    size = st.floats(0.05, 0.8)
    # heights and bottoms kept apart from the standable limit by a little, so that the
    # test's own rule and the world's agree away from the exact boundary
    top = st.one_of(
        st.floats(0.005, STANDABLE_MAX_M - 1e-4), st.floats(STANDABLE_MAX_M + 2e-4, 0.5)
    )
    bottom = st.one_of(st.just(0.0), st.floats(0.001, 0.3))

    def box(x: float, y: float, w: float, d: float, yaw: float, h: float, z0: float) -> Obstacle:
        return Box(x, y, w, d, yaw, h, min(z0, 0.5 * h))

    def circle(x: float, y: float, r: float, h: float, z0: float) -> Obstacle:
        return Circle(x, y, 0.5 * r, h, min(z0, 0.5 * h))

    def triangle(x: float, y: float, r: float, h: float, z0: float) -> Obstacle:
        pts = tuple((x + r * math.cos(a), y + r * math.sin(a)) for a in (0.0, 2.1, 4.2))
        return Polygon(pts, h, min(z0, 0.5 * h))

    return st.one_of(
        st.builds(box, coord, coord, size, size, st.floats(-3.0, 3.0), top, bottom),
        st.builds(circle, coord, coord, size, top, bottom),
        st.builds(triangle, coord, coord, size, top, bottom),
    )


@settings(max_examples=150, deadline=None)
@given(
    obstacles=st.lists(_obstacles(), min_size=1, max_size=6),
    points=st.lists(
        st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), st.floats(-0.05, 0.6)),
        min_size=1,
        max_size=20,
    ),
)
def test_foot_blocked_iff_inside_a_non_standable_volume(
    obstacles: list[Obstacle], points: list[tuple[float, float, float]]
) -> None:
    world = World(ROBOT, tuple(obstacles), start=(5.0, 5.0, 0.0))
    got = world.foot_blocked(np.array(points))
    for (x, y, z), blocked in zip(points, got, strict=True):
        edges = [abs(distance_to(o, (x, y))) < 1e-9 for o in obstacles]
        faces = [min(abs(z - o.z_min), abs(z - o.height)) < 1e-9 for o in obstacles]
        if any(edges) or any(faces):
            continue  # on a boundary: either answer is a rounding
        want = any(
            distance_to(o, (x, y)) < 0
            and o.z_min <= z < o.height
            and not (o.z_min == 0.0 and o.height <= STANDABLE_MAX_M)
            for o in obstacles
        )
        assert blocked == want, (x, y, z)


def test_foot_queries_are_fast_among_a_thousand_obstacles() -> None:
    rng = np.random.default_rng(0)
    obstacles = tuple(
        Box(float(x), float(y), 0.1, 0.1, 0.0, 0.3) for x, y in rng.uniform(-10, 10, (1000, 2))
    )
    world = World(ROBOT, obstacles, start=(50.0, 50.0, 0.0))
    feet = rng.uniform(-10, 10, (6, 3)) * [1, 1, 0.01]
    import time

    t0 = time.perf_counter()
    for _ in range(200):
        world.foot_blocked(feet)
        world.ground_height(feet[:, 0], feet[:, 1])
    per_tick_s = (time.perf_counter() - t0) / 200
    assert per_tick_s < 5e-3  # about 0.3 ms here; generous for a loaded machine


# ------------------------------------------------------------------ the band
def _walk(world: World, seconds: float, vx: float = 0.2) -> None:
    for _ in range(round(seconds / 0.01)):
        world.step((vx, 0.0, 0.0), 0.01)


def test_a_low_bar_below_the_band_passes_under_the_body() -> None:
    bar = Box(1.0, 0.0, 0.05, 2.0, 0.0, 0.02)
    world = World(ROBOT, (bar,))
    world.set_robot_band(0.05, 0.17)
    _walk(world, 10.0)
    assert world.pose[0] > 1.5 and world.contacts == []


def test_the_default_band_blocks_everything_as_before() -> None:
    bar = Box(1.0, 0.0, 0.05, 2.0, 0.0, 0.02)
    world = World(ROBOT, (bar,))
    assert world.band == (0.0, math.inf)
    _walk(world, 10.0)
    assert world.pose[0] < 1.0 - world.radius + 0.01 and len(world.contacts) == 1


def test_a_table_top_passes_over_a_low_band_and_blocks_a_tall_one() -> None:
    table = Box(1.0, 0.0, 0.2, 2.0, 0.0, 0.25, 0.2)
    under = World(ROBOT, (table,))
    under.set_robot_band(0.05, 0.15)
    _walk(under, 10.0)
    assert under.pose[0] > 1.5 and under.contacts == []
    tall = World(ROBOT, (table,))
    tall.set_robot_band(0.05, 0.25)
    _walk(tall, 10.0)
    assert tall.pose[0] == pytest.approx(0.9 - tall.radius, abs=3e-3)
    assert [c.obstacle for c in tall.contacts] == [0]
    assert tall.clearance() == pytest.approx(0.0, abs=3e-3)
    assert under.clearance() == math.inf  # the table is not in the way of the low band


@pytest.mark.parametrize("band", [(0.0, 0.01), (0.05, 0.15), (0.3, 0.4), (0.0, 0.9)])
def test_a_full_height_wall_blocks_any_band(band: tuple[float, float]) -> None:
    wall = Box(1.0, 0.0, 0.1, 2.0, 0.0, 1.0)  # taller than the robot can reach
    world = World(ROBOT, (wall,))
    world.set_robot_band(*band)
    _walk(world, 10.0)
    assert world.pose[0] == pytest.approx(0.95 - world.radius, abs=3e-3)
    assert [c.obstacle for c in world.contacts] == [0]


def test_arena_walls_block_whatever_the_band() -> None:
    world = World(ROBOT, arena=Arena(-1.0, 2.0, -2.0, 2.0, height=0.5))
    world.set_robot_band(0.6, 0.9)  # above the walls' top: they still block
    _walk(world, 15.0)
    assert world.pose[0] == pytest.approx(2.0 - 0.01 - world.radius, abs=3e-3)
    assert [c.obstacle for c in world.contacts] == [ARENA_WALL]


def test_rising_into_a_table_is_a_contact() -> None:
    table = Box(1.0, 0.0, 1.0, 1.0, 0.0, 0.25, 0.12)
    world = World(ROBOT, (table,))
    world.set_robot_band(0.03, 0.1)  # crouched
    _walk(world, 5.0)  # well under the table
    assert world.contacts == [] and world.pose[0] > 0.8
    world.set_robot_band(0.05, 0.17)  # stands up under it
    world.step((0.0, 0.0, 0.0), 0.01)
    assert [c.obstacle for c in world.contacts] == [0]


def test_the_band_is_reapplied_only_when_it_moves_a_millimetre() -> None:
    table = Box(1.0, 0.0, 0.2, 2.0, 0.0, 0.25, 0.2)
    world = World(ROBOT, (table,))
    world.set_robot_band(0.05, 0.1995)
    assert world.blocking.tolist() == [False]
    world.set_robot_band(0.05, 0.2004)  # within a millimetre of the band applied
    assert world.band == (0.05, 0.1995) and world.blocking.tolist() == [False]
    world.set_robot_band(0.05, 0.2011)
    assert world.band == (0.05, 0.2011) and world.blocking.tolist() == [True]
    with pytest.raises(InputError, match="z_low <= z_high"):
        world.set_robot_band(0.2, 0.1)
    with pytest.raises(InputError, match="z_low <= z_high"):
        world.set_robot_band(math.nan, 0.1)


# ------------------------------------------------------------------ rays
@settings(max_examples=100, deadline=None)
@given(
    z_min=st.floats(0.0, 0.3),
    thickness=st.floats(0.01, 0.3),
    z0=st.floats(0.01, 0.5),
    tilt_deg=st.one_of(st.just(0.0), st.floats(0.5, 40.0), st.floats(-40.0, -0.5)),
)
def test_a_ray_sees_an_obstacle_iff_its_height_at_the_hit_is_in_the_z_range(
    z_min: float, thickness: float, z0: float, tilt_deg: float
) -> None:
    box = Box(1.0, 0.0, 0.4, 2.0, 0.0, z_min + thickness, z_min)  # faces x = 0.8 and 1.2
    world = World(ROBOT, (box,), start=(-3.0, 0.0, 0.0))
    tilt = math.radians(tilt_deg)
    hit = world.raycast((0.0, 0.0, z0), 0.0, tilt, 3.0)
    # the ray's height over the box, sampled finely: where is it inside the z-range?
    xs = np.linspace(0.8, 1.2, 4001)
    zs = z0 - xs * math.tan(tilt)
    inside = (zs >= box.z_min) & (zs <= box.height) & (zs > 0.0)
    if tilt_deg == 0.0:
        inside &= zs < box.height
    ground_x = z0 / math.tan(tilt) if tilt > 0 else math.inf
    first = xs[inside][0] if inside.any() else math.inf  # the first sample inside
    if hit is not None and hit.obstacle == 0:  # a hit is inside the volume, and first
        assert 0.8 - 1e-9 <= hit.x <= 1.2 + 1e-9
        assert box.z_min - 1e-9 <= hit.z <= box.height + 1e-9 and hit.z >= -1e-9
        assert hit.z == pytest.approx(z0 - hit.x * math.tan(tilt), abs=1e-9)
        assert hit.distance == pytest.approx(hit.x / math.cos(tilt), abs=1e-9)
        assert hit.x <= first + 1e-4
    else:  # no part of the ray above the ground is inside the volume
        assert first >= ground_x - 1e-4
        if ground_x <= 3.0 * math.cos(tilt):
            assert hit is not None and hit.obstacle == GROUND
            assert hit.x == pytest.approx(ground_x, abs=1e-9)
        else:
            assert hit is None


@pytest.mark.parametrize("tilt_deg", [5.0, 10.0, 30.0, 60.0])
@pytest.mark.parametrize("h", [0.05, 0.1, 0.2])
def test_a_tilted_ray_reads_h_over_sin_tilt_on_flat_ground(h: float, tilt_deg: float) -> None:
    world = World(ROBOT)
    tilt = math.radians(tilt_deg)
    hit = world.raycast((0.3, -0.2, h), 1.0, tilt, 5.0)
    assert hit is not None and hit.obstacle == GROUND
    assert hit.distance == pytest.approx(h / math.sin(tilt), rel=1e-12)
    assert hit.z == pytest.approx(0.0, abs=1e-12)
    # the same on a heightmap of zeros: the marching path, not the flat shortcut
    zero = Heightmap(0.1, (-5.0, -5.0), ((0.0,) * 101,) * 101)
    marched = World(ROBOT, terrain=zero).raycast((0.3, -0.2, h), 1.0, tilt, 5.0)
    assert marched is not None and marched.distance == pytest.approx(hit.distance, abs=1e-6)


@pytest.mark.parametrize("tilt_deg", [-5.0, 0.0, 10.0])
def test_a_ray_meets_a_ramp_at_the_right_distance(tilt_deg: float) -> None:
    ramp = Ramp(1.0, 2.0, 0.3)  # 16.7°
    world = World(ROBOT, terrain=ramp)
    tilt, z0 = math.radians(tilt_deg), 0.1
    hit = world.raycast((0.0, 0.0, z0), 0.0, tilt, 3.0)
    # solve z0 − x·tan(tilt) = 0.3·(x − 1) by hand (the ray hits the slope, not the flat)
    x = (z0 + 0.3) / (0.3 + math.tan(tilt))
    if tilt > 0 and z0 / math.tan(tilt) < 1.0:
        x = z0 / math.tan(tilt)  # it reaches the floor before the ramp
    assert hit is not None and hit.obstacle == GROUND
    assert hit.x == pytest.approx(x, abs=1e-3)
    assert hit.distance == pytest.approx(x / math.cos(tilt), abs=1e-3)


def test_a_ray_over_rough_ground_stops_at_the_ground() -> None:
    rough = Rough(0.03, 0.3, seed=2)
    world = World(ROBOT, terrain=rough)
    hit = world.raycast((0.0, 0.0, 0.1), 0.3, math.radians(8.0), 3.0)
    assert hit is not None and hit.obstacle == GROUND
    assert hit.z == pytest.approx(float(rough.height_at(hit.x, hit.y)), abs=1e-6)
    # and nowhere before it did the ray pass under the ground
    s = np.linspace(0.0, hit.distance, 500)[:-1]
    xs = s * math.cos(math.radians(8.0)) * math.cos(0.3)
    ys = s * math.cos(math.radians(8.0)) * math.sin(0.3)
    zs = 0.1 - s * math.sin(math.radians(8.0))
    assert (zs > rough.height_at(xs, ys) - 1e-9).all()


def test_rays_see_arena_walls_and_nothing_when_clear() -> None:
    world = World(ROBOT, arena=Arena(-1.0, 1.0, -1.0, 1.0, 0.5))
    wall = world.raycast((0.0, 0.0, 0.1), 0.0, 0.0, 2.0)
    assert wall is not None and wall.obstacle == ARENA_WALL
    assert wall.distance == pytest.approx(0.99)
    over = world.raycast((0.0, 0.0, 0.6), 0.0, 0.0, 2.0)  # above the walls
    assert over is None
    hits = world.raycast_many(np.array([[0.0, 0.0, 0.6]]), 0.0, 0.0, 2.0)
    assert hits.obstacle[0] == NOTHING and hits.distance[0] == 2.0
    assert np.isnan(hits.point[0]).all()
    with pytest.raises(InputError, match="tilt"):
        world.raycast((0.0, 0.0, 0.1), 0.0, 2.0, 1.0)


def test_a_ray_starting_under_a_table_sees_it_only_when_it_rises_into_it() -> None:
    table = Box(0.0, 0.0, 2.0, 2.0, 0.0, 0.25, 0.2)
    world = World(ROBOT, (table,))
    assert world.raycast((0.0, 0.0, 0.1), 0.0, 0.0, 0.9) is None  # level: room below
    up = world.raycast((0.0, 0.0, 0.1), 0.0, math.radians(-20.0), 1.0)
    assert up is not None and up.obstacle == 0
    assert up.z == pytest.approx(0.2) and up.distance == pytest.approx(0.1 / math.sin(0.349066))


def test_the_cheap_level_rays_agree_with_the_exact_solution() -> None:
    """Level rays over flat ground ask pymunk first; over a terrain of zeros they are
    solved by the numpy path: the answers must be the same."""
    rng = np.random.default_rng(5)
    obstacles = tuple(
        Box(float(x), float(y), 0.3, 0.2, float(a), float(h), float(z0))
        for (x, y), a, h, z0 in zip(
            rng.uniform(-2, 2, (30, 2)),
            rng.uniform(-3, 3, 30),
            rng.uniform(0.05, 0.4, 30),
            rng.choice([0.0, 0.0, 0.12], 30),
            strict=True,
        )
    ) + (Circle(0.0, 3.0, 0.3, 0.5),)
    zero = Heightmap(0.5, (-10.0, -10.0), ((0.0,) * 41,) * 41)
    flat, marched = (
        World(ROBOT, obstacles, arena=Arena(-3, 3, -3, 4), terrain=t) for t in (None, zero)
    )
    n = 400
    start = np.column_stack([rng.uniform(-2, 2, (n, 2)), rng.uniform(0.02, 0.3, n)])
    bearing = rng.uniform(-math.pi, math.pi, n)
    a = flat.raycast_many(start, bearing, np.zeros(n), np.full(n, 3.0))
    b = marched.raycast_many(start, bearing, np.zeros(n), np.full(n, 3.0))
    np.testing.assert_array_equal(a.obstacle, b.obstacle)
    np.testing.assert_allclose(a.distance, b.distance, atol=1e-9)
    assert (a.obstacle >= 0).sum() > 100 and (a.obstacle == ARENA_WALL).sum() > 10
