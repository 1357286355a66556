"""The planar helpers: one convention (REP 103, counter-clockwise), scalar = array."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hexakit.planar import rotate, rotate_xy, to_body, to_body_xy, to_world, to_world_xy, wrap

coord = st.floats(-100.0, 100.0)
angle = st.floats(-10.0, 10.0)


@given(coord, coord, angle)
def test_rotation_keeps_length_and_turns_counter_clockwise(x: float, y: float, th: float) -> None:
    rx, ry = rotate_xy(x, y, th)
    assert math.isclose(math.hypot(rx, ry), math.hypot(x, y), rel_tol=1e-12, abs_tol=1e-9)
    if math.hypot(x, y) > 1e-3:
        turned = math.atan2(x * ry - y * rx, x * rx + y * ry)
        assert abs(wrap(turned - th)) < 1e-9


@given(coord, coord, coord, coord, angle)
def test_world_and_body_are_inverse(x: float, y: float, px: float, py: float, yaw: float) -> None:
    pose = (px, py, yaw)
    bx, by = to_body_xy(*to_world_xy(x, y, pose), pose)
    assert math.isclose(bx, x, abs_tol=1e-9) and math.isclose(by, y, abs_tol=1e-9)


@given(st.lists(st.tuples(coord, coord), min_size=1, max_size=6), coord, coord, angle)
def test_arrays_equal_the_scalar_forms(
    pts: list[tuple[float, float]], px: float, py: float, yaw: float
) -> None:
    # The same operations either way, so the same bits (the loop picks whichever form is
    # cheaper for the number of points it has: sim.Simulation._walk_to_world).
    pose = (px, py, yaw)
    world = to_world(np.array(pts), pose)
    assert world.shape == (len(pts), 2)
    assert [tuple(w) for w in world.tolist()] == [to_world_xy(x, y, pose) for x, y in pts]
    body = to_body(world, pose)
    assert [tuple(b) for b in body.tolist()] == [to_body_xy(x, y, pose) for x, y in world.tolist()]
    assert np.allclose(body, pts, atol=1e-9)
    assert [tuple(r) for r in rotate(np.array(pts), yaw).tolist()] == [
        rotate_xy(x, y, yaw) for x, y in pts
    ]


def test_batches_of_poses_broadcast() -> None:
    pts = np.array([[1.0, 0.0], [0.0, 1.0]])  # (2, 2)
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, math.pi / 2]])  # (2, 3): one per robot
    out = to_world(np.broadcast_to(pts, (2, 2, 2)), poses[:, None])
    assert out.shape == (2, 2, 2)
    assert np.allclose(out[0], pts)
    assert np.allclose(out[1], [[1.0, 3.0], [0.0, 2.0]])


def test_wrap() -> None:
    assert wrap(3 * math.pi / 2) == -math.pi / 2
    assert abs(wrap(2 * math.pi)) < 1e-15
