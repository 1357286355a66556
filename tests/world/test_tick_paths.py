"""The world's per-tick queries answer exactly as their definitions do (bit for bit): the
ground under points asked of only the obstacles that can be ground, and the terrains'
height bounds that choose them; the rays' spans and the footprints' tests laid out for speed
against the plain equations; the sensors' distances against their full readings."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hexakit.geometry import phantomx
from hexakit.world import Arena, Box, Circle, FlatGround, Heightmap, Polygon, Ramp, Rough, World
from hexakit.world.obstacles import Obstacle, Prisms
from hexakit.world.sensors import (
    ProximitySensors,
    body_rays,
    front_extras,
    paper_layout,
    side_extras,
)
from hexakit.world.terrain import Terrain
from hexakit.world.world import STANDABLE_MAX_M
from tests.world.oracles import boxes_holding, containing, ray_box_pairs
from tests.world.test_index import fields, probe_points, ray_arrays, rays

ROBOT = phantomx()


def _terrains() -> st.SearchStrategy[Terrain]:
    heights = st.lists(
        st.lists(st.floats(-0.05, 0.05), min_size=4, max_size=4), min_size=4, max_size=4
    )
    return st.one_of(
        st.just(FlatGround()),
        st.builds(Ramp, st.floats(-1.0, 0.0), st.floats(0.1, 1.0), st.floats(-0.1, 0.1)),
        st.builds(Rough, st.floats(0.0, 0.04), st.floats(0.1, 1.0), st.integers(0, 5)),
        st.builds(lambda h: Heightmap(0.4, (-0.6, -0.6), tuple(tuple(r) for r in h)), heights),
    )


def _obstacles() -> st.SearchStrategy[Obstacle]:
    coord = st.floats(-1.0, 1.0)
    size = st.floats(0.05, 0.8)
    # tops and bottoms about the ground's range and the standable limit, exactly on it too
    top = st.one_of(
        st.floats(-0.05, 0.2), st.sampled_from([STANDABLE_MAX_M, 0.0, 0.02, 0.08, 0.13])
    )
    bottom = st.one_of(st.just(0.0), st.floats(-0.1, 0.1))

    def box(x: float, y: float, w: float, d: float, yaw: float, h: float, z0: float) -> Obstacle:
        return Box(x, y, w, d, yaw, h, min(z0, h))

    def circle(x: float, y: float, r: float, h: float, z0: float) -> Obstacle:
        return Circle(x, y, 0.5 * r, h, min(z0, h))

    def triangle(x: float, y: float, r: float, h: float, z0: float) -> Obstacle:
        pts = tuple((x + r * math.cos(a), y + r * math.sin(a)) for a in (0.0, 2.1, 4.2))
        return Polygon(pts, h, min(z0, h))

    return st.one_of(
        st.builds(box, coord, coord, size, size, st.floats(-3.0, 3.0), top, bottom),
        st.builds(circle, coord, coord, size, top, bottom),
        st.builds(triangle, coord, coord, size, top, bottom),
    )


def _ground_by_definition(world: World, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The terrain raised to every standable obstacle holding the point, asking every
    obstacle (the docstring of :meth:`World.ground_height`)."""
    z = np.array(world.terrain.height_at(x, y), dtype=np.float64).reshape(-1)
    p = world._prisms
    pts, obs = containing(p, x, y)
    ok = (p.z_min[obs] <= z[pts]) & (p.top[obs] - z[pts] <= STANDABLE_MAX_M)
    np.maximum.at(z, pts[ok], p.top[obs[ok]])
    return z


@settings(max_examples=200, deadline=None)
@given(
    terrain=_terrains(),
    obstacles=st.lists(_obstacles(), min_size=0, max_size=8),
    points=st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)), max_size=50),
)
def test_the_ground_asks_only_what_can_be_ground_and_answers_the_same(
    terrain: Terrain, obstacles: list[Obstacle], points: list[tuple[float, float]]
) -> None:
    world = World(ROBOT, tuple(obstacles), start=(5.0, 5.0, 0.0), terrain=terrain)
    xy = np.array(points, dtype=np.float64).reshape(-1, 2)
    x, y = xy[:, 0].copy(), xy[:, 1].copy()
    want = _ground_by_definition(world, x, y)
    got = world.ground_height(x, y)
    assert got.shape == want.shape
    assert np.array_equal(got, want)
    # the obstacles set aside can never be ground there
    kept = {id(o) for o in world._ground_prisms().obstacles}
    for o in obstacles:
        if id(o) not in kept:
            hi = terrain.height_bounds()[1]  # type: ignore[attr-defined]
            assert o.z_min > hi or o.height - hi > STANDABLE_MAX_M


def test_a_terrain_replaced_chooses_the_ground_obstacles_again() -> None:
    rock = Box(1.5, 0.0, 0.04, 0.04, 0.0, 0.12)  # 12 cm: ground only on a 10 cm ramp
    world = World(ROBOT, (rock,))
    assert world.ground_height(1.5, 0.0) == 0.0
    world.terrain = Ramp(1.0, 2.0, 0.2)
    assert world.ground_height(1.5, 0.0) == 0.12


def test_on_flat_ground_only_low_obstacles_standing_on_it_are_asked() -> None:
    low = Box(1.0, 0.0, 0.1, 1.0, 0.0, 0.02)
    world = World(ROBOT, (low, Box(2.0, 0.0, 0.1, 1.0, 0.0, 0.3), Box(3, 0, 1, 1, 0, 0.02, 0.01)))
    assert world._ground_prisms().obstacles == (low,)


class _Custom:
    """A terrain of one's own, without height bounds."""

    kind = "custom"

    def height_at(self, x: object, y: object) -> np.ndarray:
        return np.asarray(0.1 * np.asarray(x, dtype=np.float64))


def test_a_terrain_without_bounds_asks_every_obstacle() -> None:
    rock = Box(1.0, 0.0, 0.1, 0.1, 0.0, 0.12)
    world = World(ROBOT, (rock,), terrain=_Custom())
    assert world._ground_prisms() is world._prisms
    assert world.ground_height(1.0, 0.0) == 0.12


@settings(max_examples=100, deadline=None)
@given(terrain=_terrains(), seed=st.integers(0, 1000))
def test_every_height_lies_within_the_terrains_bounds(terrain: Terrain, seed: int) -> None:
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-2.0, 2.0, (2, 2000))
    z = np.asarray(terrain.height_at(x, y))
    lo, hi = terrain.height_bounds()  # type: ignore[attr-defined]
    assert lo <= z.min() and z.max() <= hi


# ------------------------------------------------------------------------- the rays
def _spans_plain(
    p: Prisms, r: np.ndarray, k: np.ndarray, o: np.ndarray, d: np.ndarray, L: np.ndarray
) -> tuple[np.ndarray, ...]:
    """:meth:`Prisms._spans` written plainly, one (pair, edge) row each (how it read before
    it was laid out for speed): the same equations, in the same order."""
    ro, rd = o[r], d[r]
    circ = p.is_circle[k]
    c = p.circle[k]
    oc = ro - c[:, :2]
    half_b = oc[:, 0] * rd[:, 0] + oc[:, 1] * rd[:, 1]
    disc = half_b**2 - ((oc[:, 0] * oc[:, 0] + oc[:, 1] * oc[:, 1]) - c[:, 2] ** 2)
    root = np.sqrt(np.maximum(disc, 0.0))
    c_in = np.where(disc >= 0, -half_b - root, np.inf)
    c_out = np.where(disc >= 0, -half_b + root, -np.inf)
    a, n = p.verts[k], p.normals[k]
    nx, ny = n[..., 0], n[..., 1]
    num = nx * (a[..., 0] - ro[:, None, 0]) + ny * (a[..., 1] - ro[:, None, 1])
    den = nx * rd[:, None, 0] + ny * rd[:, None, 1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = num / den
    p_in = np.where(den < 0, ratio, -np.inf).max(axis=1)
    p_out = np.where(den > 0, ratio, np.inf).min(axis=1)
    p_in = np.where(((den == 0) & (num < 0)).any(axis=1), np.inf, p_in)
    t_in, t_out = np.where(circ, c_in, p_in), np.where(circ, c_out, p_out)
    keep = (t_in <= t_out) & (t_out >= 0.0) & (t_in <= L[r])
    return r[keep], k[keep], t_in[keep], t_out[keep]


@settings(max_examples=150, deadline=None)
@given(st.data(), fields, rays)
def test_the_spans_are_those_of_the_plain_equations(
    data: st.DataObject, field: tuple[Obstacle, ...], drawn: list
) -> None:
    prisms = Prisms(field)
    origin, direction, length = ray_arrays(field, drawn, data)
    r, k = ray_box_pairs(prisms, origin, direction, length)
    got = prisms._spans(r, k, origin, direction, length)
    want = _spans_plain(prisms, r, k, origin, direction, length)
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)


def _scene(seed: int) -> tuple[World, ProximitySensors, ProximitySensors]:
    rng = np.random.default_rng(seed)
    obstacles = tuple(
        Box(float(x), float(y), 0.3, 0.2, float(a), float(h), float(z0))
        for (x, y), a, h, z0 in zip(
            rng.uniform(-1.5, 1.5, (12, 2)),
            rng.uniform(-3, 3, 12),
            rng.uniform(0.03, 0.4, 12),
            rng.choice([0.0, 0.0, 0.13], 12),
            strict=True,
        )
    ) + (Circle(0.8, 0.9, 0.2, 0.3),)
    world = World(ROBOT, obstacles, arena=Arena(-2.0, 2.0, -2.0, 2.0))
    layout = paper_layout(ROBOT, beam_width=0.8, rays=5, noise_std_m=0.01, front_rays=9)
    mounts = layout + front_extras(ROBOT, noise_std_m=0.01) + side_extras(layout)
    a, b = (ProximitySensors(mounts, np.random.default_rng(seed)) for _ in range(2))
    return world, a, b


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 50),
    pose=st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), st.floats(-math.pi, math.pi)),
    attitude=st.tuples(st.floats(-0.03, 0.03), st.floats(-0.2, 0.2), st.floats(-0.1, 0.1)),
)
def test_distances_are_the_readings_distances(
    seed: int, pose: tuple[float, float, float], attitude: tuple[float, float, float]
) -> None:
    world, a, b = _scene(seed)
    world.body.position = pose[:2]
    world.body.angle = pose[2]
    offset, roll, pitch = attitude
    for level in (True, False):
        args = (0.0, 0.0, 0.0) if level else (offset, roll, pitch)
        want = np.array([r.distance for r in a.read(world, *args)])
        assert np.array_equal(b.distances(world, *args), want)


def test_the_tabulated_body_rays_are_the_mounts_and_directions() -> None:
    body = body_rays(front_extras(ROBOT))
    assert np.array_equal(body.mount, np.stack([body.x, body.y, np.zeros(len(body.x))]))
    a, t = body.yaw + body.offset, body.tilt
    unit = np.stack([np.cos(t) * np.cos(a), np.cos(t) * np.sin(a), -np.sin(t)])
    assert np.array_equal(body.unit, unit)


# ----------------------------------------------------------------------- the points
def _holding_plain(
    p: Prisms, pts: np.ndarray, o: np.ndarray, qx: np.ndarray, qy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`Prisms._holding` written plainly, one (pair, edge) row each."""
    c = p.circle[o]
    in_circle = np.hypot(qx - c[:, 0], qy - c[:, 1]) <= c[:, 2]
    a, e = p.verts[o], p.edges[o]
    cross = e[..., 0] * (qy[:, None] - a[..., 1]) - e[..., 1] * (qx[:, None] - a[..., 0])
    keep = np.where(p.is_circle[o], in_circle, (cross >= 0.0).all(axis=1))
    return pts[keep], o[keep]


@settings(max_examples=150, deadline=None)
@given(st.data(), fields)
def test_the_footprints_hold_what_the_plain_equations_say(
    data: st.DataObject, field: tuple[Obstacle, ...]
) -> None:
    prisms = Prisms(field)
    xy = probe_points(data.draw, field, 40)
    x, y = xy[:, 0].copy(), xy[:, 1].copy()
    pts, o = boxes_holding(prisms.bbox, x, y)
    got = prisms._holding(pts, o, x[pts], y[pts])
    want = _holding_plain(prisms, pts, o, x[pts], y[pts])
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)
