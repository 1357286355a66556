"""MotionCommand and the exact planar motion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.gait import MotionCommand, ground_motion, twist_displacement
from hexakit.gait.command import ground_motion_inverse


@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-3, 3), st.floats(0.001, 0.5))
def test_twist_displacement_composes(vx: float, vy: float, wz: float, dt: float) -> None:
    """Two half steps equal one whole step (the SE(2) exponential is a one-parameter group)."""
    dx, dy, th = twist_displacement(vx, vy, wz, dt)
    hx, hy, hth = twist_displacement(vx, vy, wz, dt / 2)
    c, s = math.cos(hth), math.sin(hth)
    assert dx == pytest.approx(hx + c * hx - s * hy, abs=1e-12)
    assert dy == pytest.approx(hy + s * hx + c * hy, abs=1e-12)
    assert th == pytest.approx(2 * hth, abs=1e-15)


@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-3, 3), st.floats(0.001, 0.5))
def test_ground_motion_inverse(vx: float, vy: float, wz: float, dt: float) -> None:
    p = np.array([[0.2, -0.1, -0.1], [0.0, 0.3, 0.0]])
    back = ground_motion_inverse(ground_motion(p, vx, vy, wz, dt), vx, vy, wz, dt)
    np.testing.assert_allclose(back, p, atol=1e-12)


def test_turning_centre() -> None:
    # Turning at wz with forward speed v: the centre is at (0, v/wz); points there stay put.
    v, w = 0.1, 0.5
    centre = np.array([[0.0, v / w, 0.0]])
    np.testing.assert_allclose(ground_motion(centre, v, 0.0, w, 0.3), centre, atol=1e-15)


def test_constructors_and_validation() -> None:
    assert MotionCommand.backward(0.2).vx == -0.2
    assert MotionCommand.crab_right(0.1).vy == -0.1
    assert MotionCommand.turn_left(-0.4).wz == 0.4
    assert MotionCommand.forward(0.1).scaled(0.5).vx == 0.05
    np.testing.assert_array_equal(
        MotionCommand(height=0.01, yaw=0.2).pose_offset, [0.01, 0, 0, 0.2]
    )
    with pytest.raises(InputError, match=r"MotionCommand\.vx must be finite, got nan"):
        MotionCommand(vx=math.nan)
    with pytest.raises(InputError, match=r"MotionCommand\.wz must be a number, got .fast."):
        MotionCommand(wz="fast")  # type: ignore[arg-type]


# Issue 12: one equation, two forms. The gait moves its six feet with the scalar form of
# the ground's motion (planar.to_body_xy of the body's displacement), the stroke check and
# the controllers with the array form (ground_motion, planar.to_body): they must agree to
# the bit, or the loop would not be the code a student reads.
points_xyz = st.lists(
    st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)), min_size=1, max_size=8
)
twists = st.tuples(
    st.floats(-1, 1), st.floats(-1, 1), st.floats(-3, 3) | st.just(0.0), st.floats(0.0, 0.5)
)


@given(points_xyz, twists)
def test_ground_motion_point_by_point_is_the_array_form(
    points: list[tuple[float, float, float]], twist: tuple[float, float, float, float]
) -> None:
    from hexakit.planar import to_body, to_body_xy, to_world, to_world_xy

    p = np.array(points)
    d = twist_displacement(*twist)
    moved = ground_motion(p, *twist)
    np.testing.assert_array_equal(moved[:, :2], to_body(p[:, :2], d))
    np.testing.assert_array_equal(moved[:, 2], p[:, 2])
    np.testing.assert_array_equal(moved[:, :2], [to_body_xy(x, y, d) for x, y, _ in points])
    back = ground_motion_inverse(p, *twist)
    np.testing.assert_array_equal(back[:, :2], [to_world_xy(x, y, d) for x, y, _ in points])
    np.testing.assert_array_equal(back[:, :2], to_world(p[:, :2], d))


@given(
    st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2),
    st.lists(st.floats(-10, 10), min_size=1, max_size=5),
)
def test_planar_rotate_one_angle_equals_many(point: list[float], angles: list[float]) -> None:
    """rotate's plain-float path (one angle) equals its array path (many) to the bit."""
    from hexakit.planar import rotate

    many = rotate(np.array(point), np.array(angles))
    for k, theta in enumerate(angles):
        np.testing.assert_array_equal(rotate(point, theta), many[k])
        np.testing.assert_array_equal(rotate(point, np.float64(theta)), many[k])


_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e308, 1e308).map(np.float64),
    st.integers(-3, 3),
    st.booleans(),
    st.just("0.5"),
    st.none(),
)


@given(st.lists(_VALUE, min_size=7, max_size=7))
def test_a_command_is_refused_exactly_when_a_value_is_not_a_finite_number(values: list) -> None:  # type: ignore[type-arg]
    """The check without a loop (floats whose sum is finite) and the one by one agree:
    refused when one value is not a number or not finite (the first such named), else
    every value kept as a float, whatever the values' sum (one near 1e308 overflows it)."""
    names = ("vx", "vy", "wz", "height", "roll", "pitch", "yaw")
    bad = None
    for name, v in zip(names, values, strict=True):
        try:
            f = float(v)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            bad = f"MotionCommand.{name} must be a number"
            break
        if not math.isfinite(f):
            bad = f"MotionCommand.{name} must be finite"
            break
    kwargs = dict(zip(names, values, strict=True))
    if bad is not None:
        with pytest.raises(InputError, match=bad.replace(".", r"\.")):
            MotionCommand(**kwargs)
    else:
        cmd = MotionCommand(**kwargs)
        for name, v in kwargs.items():
            assert type(getattr(cmd, name)) is float and getattr(cmd, name) == float(v)
