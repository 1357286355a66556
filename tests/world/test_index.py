"""The obstacles' spatial index (issue 12) changes no answer: every indexed question equals
its brute-force reference, exactly, for random fields of boxes, circles and convex
polygons (with their z-ranges) and random points and rays, on and off the outlines.

- :class:`~hexakit.world.obstacles.BoxGrid` (both lookups: one point at a time, and numpy
  over many) against :func:`boxes_holding` / :func:`boxes_meeting`, whatever the cell size;
- :meth:`Prisms.containing` / :meth:`Prisms.ray_spans` against the references of
  ``tests/world/oracles.py``;
- the world's questions (ground height, footholds, 3D rays) against a world whose prisms
  answer by brute force, and :meth:`World.clearance` against one pymunk search to the
  full distance.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hexakit.geometry import phantomx
from hexakit.world import Arena, Box, Circle, Polygon, World
from hexakit.world.obstacles import BoxGrid, Obstacle, Prisms
from tests.world import oracles
from tests.world.oracles import boxes_holding, boxes_meeting

ROBOT = phantomx()
SPAN = 6.0  # m: the fields lie within ±SPAN

coordinate = st.floats(-SPAN, SPAN, allow_nan=False)
size = st.floats(0.02, 2.0)
z_range = st.tuples(st.floats(0.0, 0.3), st.floats(0.005, 0.4)).map(
    lambda zh: (zh[0], zh[0] + zh[1])  # (z_min, height), height > z_min
)


@st.composite
def obstacles(draw: st.DrawFn) -> Obstacle:
    """A box, a circle or a convex polygon, anywhere in the field, with a z-range."""
    kind = draw(st.sampled_from(["box", "circle", "polygon"]))
    x, y = draw(coordinate), draw(coordinate)
    z_min, height = draw(z_range)
    if kind == "box":
        yaw = (
            draw(st.sampled_from([0.0, math.pi / 2]))
            if draw(st.booleans())
            else draw(st.floats(0.0, math.pi))
        )
        return Box(x, y, draw(size), draw(size), yaw, height, z_min)
    if kind == "circle":
        return Circle(x, y, 0.5 * draw(size), height, z_min)
    # Convex by construction: vertices on a circle, at increasing angles.
    n = draw(st.integers(3, 7))
    r = 0.5 * draw(size)
    gaps = draw(st.lists(st.floats(0.3, 1.0), min_size=n, max_size=n))
    angles = np.cumsum(gaps) / sum(gaps) * 2.0 * math.pi
    points = tuple((x + r * math.cos(a), y + r * math.sin(a)) for a in angles)
    return Polygon(points, height, z_min)


fields = st.lists(obstacles(), min_size=0, max_size=25).map(tuple)


def probe_points(draw: st.DrawFn, field: tuple[Obstacle, ...], n_max: int) -> np.ndarray:
    """Points ``(n, 2)``: random ones, and the field's vertices, box corners and centres
    (points exactly on outlines and bounding boxes, where closedness matters)."""
    special = []
    for ob in field:
        outline = ob.outline(8) if isinstance(ob, Circle) else ob.outline()
        special.extend(outline.tolist())
        special.append(list(ob.centre))
        lo, hi = outline.min(axis=0), outline.max(axis=0)
        special.extend([[lo[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    pts = draw(st.lists(st.tuples(coordinate, coordinate), max_size=n_max))
    if special:
        picks = draw(st.lists(st.sampled_from(special), max_size=n_max))
        pts = pts + [tuple(p) for p in picks]
    return np.array(pts, dtype=np.float64).reshape(-1, 2)


# ------------------------------------------------------------------------- BoxGrid
@given(st.data(), fields, st.one_of(st.none(), st.floats(0.05, 20.0)))
def test_grid_holding_equals_testing_every_box(
    data: st.DataObject, field: tuple[Obstacle, ...], cell_m: float | None
) -> None:
    prisms = Prisms(field)
    grid = BoxGrid(prisms.bbox, cell_m)
    pts = probe_points(data.draw, field, 40)
    x, y = pts[:, 0].copy(), pts[:, 1].copy()
    want = boxes_holding(prisms.bbox, x, y)
    for got in (grid._holding_loop(x, y), grid._holding_array(x, y), grid.holding(x, y)):
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])


@given(st.data(), fields, st.one_of(st.none(), st.floats(0.05, 20.0)))
def test_grid_meeting_equals_testing_every_box(
    data: st.DataObject, field: tuple[Obstacle, ...], cell_m: float | None
) -> None:
    prisms = Prisms(field)
    grid = BoxGrid(prisms.bbox, cell_m)
    pts = probe_points(data.draw, field, 4)
    if len(pts) < 2:
        pts = np.array([[0.0, 0.0], [1.0, 1.0]])
    lo, hi = pts[:2].min(axis=0), pts[:2].max(axis=0)
    query = ((float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1])))
    np.testing.assert_array_equal(grid.meeting(*query), boxes_meeting(prisms.bbox, *query))


def test_grid_of_nothing_and_of_points_beyond_or_undefined() -> None:
    empty = BoxGrid(np.zeros((0, 4)))
    assert len(empty.holding(np.array([0.0]), np.array([0.0]))[0]) == 0
    assert len(empty.meeting((0.0, 0.0), (1.0, 1.0))) == 0
    grid = BoxGrid(np.array([[0.0, 0.0, 1.0, 1.0], [0.5, 0.5, 3.0, 1.0]]))
    x = np.array([np.nan, 0.0, np.inf, -np.inf, 1.0, 3.0, 1e300])
    y = np.array([0.0, np.nan, 0.5, 0.5, 1.0, 1.0, 0.5])
    for got in (grid._holding_loop(x, y), grid._holding_array(x, y)):
        np.testing.assert_array_equal(got[0], [4, 4, 5])
        np.testing.assert_array_equal(got[1], [0, 1, 1])
    assert grid.meeting((math.nan, 0.0), (1.0, 1.0)).tolist() == []
    assert grid.meeting((-10.0, -10.0), (10.0, 10.0)).tolist() == [0, 1]


# -------------------------------------------------------------------------- Prisms
@given(st.data(), fields)
def test_containing_equals_the_reference(data: st.DataObject, field: tuple[Obstacle, ...]) -> None:
    prisms = Prisms(field)
    pts = probe_points(data.draw, field, 100)  # both lookups: a few points, and many
    x, y = pts[:, 0].copy(), pts[:, 1].copy()
    got, want = prisms.containing(x, y), oracles.containing(prisms, x, y)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])


rays = st.lists(
    st.tuples(coordinate, coordinate, st.floats(-math.pi, math.pi), st.floats(0.0, 8.0)),
    max_size=60,
)


def ray_arrays(field: tuple[Obstacle, ...], drawn: list, data: st.DataObject) -> tuple:
    """(origin (n, 2), direction (n, 2), length (n,)); some rays start on the field's
    vertices (the grazing and starting-inside cases)."""
    starts = probe_points(data.draw, field, 10)
    extra = [
        (float(p[0]), float(p[1]), b, L) for p, (_, _, b, L) in zip(starts, drawn, strict=False)
    ]
    r = np.array(drawn + extra, dtype=np.float64).reshape(-1, 4)
    origin = r[:, :2].copy()
    direction = np.column_stack([np.cos(r[:, 2]), np.sin(r[:, 2])])
    return origin, direction, r[:, 3].copy()


@given(st.data(), fields, rays)
def test_ray_spans_equal_the_reference(
    data: st.DataObject, field: tuple[Obstacle, ...], drawn: list
) -> None:
    prisms = Prisms(field)
    origin, direction, length = ray_arrays(field, drawn, data)
    got = prisms.ray_spans(origin, direction, length)
    want = oracles.ray_spans(prisms, origin, direction, length)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


# --------------------------------------------------------------------------- World
def brute_force(world: World) -> World:
    """The world, its prisms answering by testing every obstacle (the references)."""
    for prisms in (world._prisms, world._ray_prisms):
        oracles.brute_force(prisms)
    return world


ARENA = Arena(-SPAN - 1.0, SPAN + 1.0, -SPAN - 1.0, SPAN + 1.0)


@given(st.data(), fields, rays)
def test_world_queries_equal_the_brute_force_world(
    data: st.DataObject, field: tuple[Obstacle, ...], drawn: list
) -> None:
    fast = World(ROBOT, field, start=(0.0, 0.0, 0.0), arena=ARENA)
    slow = brute_force(World(ROBOT, field, start=(0.0, 0.0, 0.0), arena=ARENA))
    pts = probe_points(data.draw, field, 60)
    z = data.draw(st.lists(st.floats(-0.05, 0.5), min_size=len(pts), max_size=len(pts)))
    x, y = pts[:, 0], pts[:, 1]
    np.testing.assert_array_equal(fast.ground_height(x, y), slow.ground_height(x, y))
    feet = np.column_stack([pts, np.array(z).reshape(-1)])
    np.testing.assert_array_equal(fast.foot_blocked(feet), slow.foot_blocked(feet))

    origin, direction, length = ray_arrays(field, drawn, data)
    n = len(origin)
    heights = np.array(data.draw(st.lists(st.floats(0.0, 0.5), min_size=n, max_size=n)))
    tilt = np.array(
        data.draw(st.lists(st.one_of(st.just(0.0), st.floats(-0.5, 0.5)), min_size=n, max_size=n))
    )
    start = np.column_stack([origin, heights.reshape(-1)])
    bearing = np.arctan2(direction[:, 1], direction[:, 0])
    got = fast.raycast_many(start, bearing, tilt.reshape(-1), length)
    want = slow.raycast_many(start, bearing, tilt.reshape(-1), length)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


@given(
    fields,
    st.lists(st.tuples(coordinate, coordinate, st.floats(0.0, 0.3)), min_size=1, max_size=8),
    st.floats(0.05, 8.0),
)
def test_clearance_equals_one_search_to_the_full_distance(
    field: tuple[Obstacle, ...], moves: list, max_distance: float
) -> None:
    world = World(ROBOT, field, arena=ARENA if len(field) % 2 else None)
    for x, y, z_low in moves:  # jumps about: the search's starting hint is often wrong
        world.body.position = (x, y)
        world.set_robot_band(z_low, z_low + 0.1)
        assert world.clearance(max_distance) == oracles.clearance(world, max_distance)
        assert world.clearance() == oracles.clearance(world)
