"""The occupancy grid: walls where they are, free space in front, nothing past a hit."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.mapping.grid import OccupancyGrid, SensorModel, logit, traverse

C = 0.05  # the default cell, m
WALL_X = 1.0  # the wall's face, m; the wall is one cell thick: x in [1.0, 1.05)


def wall_rays(pose: tuple[float, float, float], bearings: np.ndarray) -> np.ndarray:
    """Exact distances from a pose's origin to the face x = WALL_X along world bearings."""
    return (WALL_X - pose[0]) / np.cos(pose[2] + bearings)


def test_a_wall_seen_from_known_poses_is_occupied_exactly_where_it_is() -> None:
    g = OccupancyGrid(cell_m=C)
    bearings = np.radians(np.linspace(-30, 30, 13))
    poses = [(0.0, -0.4, 0.0), (0.2, 0.0, 0.1), (0.4, 0.3, -0.2), (0.1, 0.52, 0.0)]
    hit_cells = set()
    for pose in poses:
        d = wall_rays(pose, bearings)
        g.update_rays(pose, np.zeros((13, 2)), bearings, d, np.ones(13, bool))
        ends = np.column_stack(
            [pose[0] + d * np.cos(pose[2] + bearings), pose[1] + d * np.sin(pose[2] + bearings)]
        )
        hit_cells |= {tuple(ij) for ij in np.floor((ends + 1e-9) / C).astype(int).tolist()}
    xs, ys = g.centres()
    i_of = np.floor(xs / C + 1e-9).astype(int)
    occupied = g.logodds > 0
    # Every occupied cell is a wall cell hit by a ray, and every hit wall cell is occupied.
    rows, cols = np.nonzero(occupied)
    occ = {(int(i_of[a]), int(np.floor(ys[b] / C))) for a, b in zip(rows, cols, strict=True)}
    assert occ == hit_cells
    assert {i for i, _ in occ} == {round(WALL_X / C)}
    # In front of the wall, on the rays' way, the cells are free; behind it, untouched.
    assert np.all(g.logodds[(xs >= WALL_X + C)[:, None].repeat(len(ys), 1)] == 0)
    in_front = g.free_at([(0.6, 0.0), (0.9, 0.3), (0.9, -0.3), (0.3, 0.5)])
    assert in_front.all()


def test_max_range_rays_clear_cells_and_occupy_none() -> None:
    g = OccupancyGrid(cell_m=C)
    pose = (0.0, 0.0, 0.0)
    bearings = np.radians([-10.0, 0.0, 10.0])
    for _ in range(3):  # something was seen at 0.5 m ...
        g.update_rays(pose, np.zeros((3, 2)), bearings, np.full(3, 0.5), np.ones(3, bool))
    assert g.occupied_at([(0.52, 0.01)]).all()
    before = g.logodds.copy()
    for _ in range(10):  # ... and is gone: max-range readings
        g.update_rays(pose, np.zeros((3, 2)), bearings, np.full(3, 1.0), np.zeros(3, bool))
    changed = g.logodds != before
    assert np.all(g.logodds[changed] < before[changed])  # only ever decreased
    assert g.free_at([(0.52, 0.01), (0.9, 0.0)]).all()
    assert g.logodds.min() == pytest.approx(logit(SensorModel().p_min))  # clamped


def test_noise_weakens_the_evidence() -> None:
    clean, noisy = SensorModel(), SensorModel(noise_std_m=0.05)
    assert 0 < noisy.l_occ(C) < clean.l_occ(C)
    assert noisy.l_free(np.array([0.0]))[0] == pytest.approx(0.0)  # right at the reading
    assert noisy.l_free(np.array([1.0]))[0] == pytest.approx(logit(clean.p_miss))


def test_the_grid_grows_and_keeps_what_it_knew() -> None:
    g = OccupancyGrid(cell_m=C, grow_m=0.5)
    g.update_rays((0.0, 0.0, 0.0), [[0.0, 0.0]], [0.0], [0.5], [True])
    first = g.extent
    g.update_rays((5.0, -3.0, 0.0), [[0.0, 0.0]], [math.pi / 2], [0.9], [True])
    x0, x1, y0, y1 = g.extent
    assert x0 <= first[0] and x1 >= 5.0 and y0 <= -3.0 and y1 >= first[3]
    assert g.occupied_at([(0.52, 0.01), (5.01, -2.09)]).all()


def test_bad_rays_are_refused() -> None:
    g = OccupancyGrid()
    with pytest.raises(InputError, match="one entry per ray"):
        g.update_rays((0, 0, 0), [[0, 0]], [0.0, 1.0], [1.0], [True])
    with pytest.raises(InputError, match="finite and >= 0"):
        g.update_rays((0, 0, 0), [[0, 0]], [0.0], [-1.0], [True])


def _entry_distance(o: np.ndarray, u: np.ndarray, i: int, j: int) -> float:
    """Distance along the ray o + t·u at which it enters cell (i, j) (slab method), the
    cell grown by 1e-9 m: a point on a cell boundary may fall either side of it."""
    lo, hi = np.array([i, j]) * C - 1e-9, np.array([i + 1, j + 1]) * C + 1e-9
    t_in, t_out = -math.inf, math.inf
    for k in range(2):
        if u[k] == 0.0:
            if not lo[k] <= o[k] < hi[k]:
                return math.inf
            continue
        with np.errstate(over="ignore"):  # a ray within 1e-300 of a line's direction
            a, b = (lo[k] - o[k]) / u[k], (hi[k] - o[k]) / u[k]
        t_in, t_out = max(t_in, min(a, b)), min(t_out, max(a, b))
    return t_in if t_in <= t_out else math.inf


coord = st.floats(-2.0, 2.0, allow_nan=False)


@given(
    pose=st.tuples(coord, coord, st.floats(-math.pi, math.pi)),
    mount=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    bearing=st.floats(-math.pi, math.pi),
    distance=st.floats(0.0, 1.5),
    hit=st.booleans(),
    prior_seed=st.integers(0, 2**16),
)
def test_no_cell_beyond_a_hit_is_changed_by_that_ray(
    pose: tuple[float, float, float],
    mount: tuple[float, float],
    bearing: float,
    distance: float,
    hit: bool,
    prior_seed: int,
) -> None:
    g = OccupancyGrid(cell_m=C)
    rng = np.random.default_rng(prior_seed)  # a map with a history
    g.update_rays(
        (0.0, 0.0, 0.0),
        np.zeros((20, 2)),
        rng.uniform(-3, 3, 20),
        rng.uniform(0, 2, 20),
        rng.random(20) < 0.5,
    )
    g.ensure_points(np.array([[pose[0], pose[1]]]) + [[-2.0, -2.0], [2.0, 2.0]])
    before, offset = g.logodds.copy(), g.offset
    g.update_rays(pose, [mount], [bearing], [distance], [hit])
    assert g.offset == offset and g.shape == before.shape  # no growth needed here
    x, y, yaw = pose
    o = np.array(
        [
            x + math.cos(yaw) * mount[0] - math.sin(yaw) * mount[1],
            y + math.sin(yaw) * mount[0] + math.cos(yaw) * mount[1],
        ]
    )
    u = np.array([math.cos(yaw + bearing), math.sin(yaw + bearing)])
    rows, cols = np.nonzero(g.logodds != before)
    for a, b in zip(rows, cols, strict=True):
        i, j = int(a) + offset[0], int(b) + offset[1]
        assert _entry_distance(o, u, i, j) <= distance + 1e-7
        if not hit:  # a max-range ray never makes a cell more occupied
            assert g.logodds[a, b] < before[a, b]


@given(
    o=st.tuples(coord, coord),
    angle=st.floats(-math.pi, math.pi),
    length=st.floats(0.0, 2.0),
)
@example(o=(0.0, 0.6), angle=1.192092896e-07, length=1.0)  # starts on a line: found once
def test_traverse_walks_one_connected_chain_of_cells(
    o: tuple[float, float], angle: float, length: float
) -> None:
    u = (math.cos(angle), math.sin(angle))
    seg = traverse([o], [u], [length], C)
    cells = list(zip(seg.i.tolist(), seg.j.tolist(), strict=True))
    if length > 1e-6:  # the walk starts where the ray does (o may lie on a line)
        assert _entry_distance(np.array(o), np.array(u), *cells[0]) <= 1e-9
    assert len(set(cells)) == len(cells)  # each cell once
    for (i0, j0), (i1, j1) in itertools.pairwise(cells):
        assert max(abs(i1 - i0), abs(j1 - j0)) == 1  # neighbours (a corner: diagonal)
    assert np.all(np.diff(seg.t_far_m) > 0)
    if len(cells):
        assert seg.t_far_m[-1] == pytest.approx(length)
