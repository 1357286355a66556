"""N robots in one call equal N single calls, and the IK that reports reach (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hexakit.geometry import HexapodGeometry, LegGeometry, phantomx
from hexakit.kinematics import (
    InputError,
    UnreachableError,
    neutral_feet,
    robot_fk,
    robot_ik,
    robot_ik_reach,
    robot_points,
)
from hexakit.kinematics.body import leg_to_body
from hexakit.kinematics.leg import leg_fk, leg_points

ROBOT = phantomx()
#: The PhantomX with unlike legs: the middle pair longer (the one-call path with (6,) links).
UNLIKE = HexapodGeometry(
    legs=tuple(
        LegGeometry(leg.coxa, leg.femur * (1.2 if i in (1, 4) else 1.0), leg.tibia)
        for i, leg in enumerate(ROBOT.legs)
    ),
    mounts=ROBOT.mounts,
    mount_yaw=ROBOT.mount_yaw,
)
ROBOTS = st.sampled_from([ROBOT, UNLIKE])

offsets = st.integers(1, 6).flatmap(
    lambda n: arrays(np.float64, (n, 6, 3), elements=st.floats(-0.15, 0.15))
)
angles = st.integers(1, 6).flatmap(
    lambda n: arrays(np.float64, (n, 6, 3), elements=st.floats(-3.0, 3.0))
)


@given(angles, ROBOTS)
def test_batched_fk_equals_single_calls(q: np.ndarray, robot: HexapodGeometry) -> None:
    batch = robot_fk(q, robot)
    single = np.stack([robot_fk(qi, robot) for qi in q])
    np.testing.assert_array_equal(batch, single)


@given(angles, ROBOTS)
def test_robot_points_of_six_legs_in_one_call_equal_each_leg_alone(
    q: np.ndarray, robot: HexapodGeometry
) -> None:
    """robot_points solves the six legs (and N robots) in one call; each leg alone, with
    its own lengths, is the reference."""
    batch = robot_points(q, robot)
    for n in range(len(q)):
        legs = np.stack([leg_points(q[n, i], leg) for i, leg in enumerate(robot.legs)])
        np.testing.assert_array_equal(batch[n], leg_to_body(legs, robot))
        np.testing.assert_array_equal(robot_points(q[n], robot), batch[n])


@given(offsets, ROBOTS)
def test_batched_reach_ik_equals_single_calls(d: np.ndarray, robot: HexapodGeometry) -> None:
    feet = neutral_feet(robot) + d
    q, ok = robot_ik_reach(feet, robot)
    for i in range(len(feet)):
        qi, oki = robot_ik_reach(feet[i], robot)
        np.testing.assert_array_equal(q[i], qi)
        np.testing.assert_array_equal(ok[i], oki)


@given(offsets, ROBOTS)
def test_reach_ik_where_reachable_and_raises_where_not(
    d: np.ndarray, robot: HexapodGeometry
) -> None:
    feet = neutral_feet(robot) + d
    q, ok = robot_ik_reach(feet, robot)
    assert q.shape == feet.shape and ok.shape == feet.shape[:-1]
    # Where reachable, the FK of the angles puts the foot on its target.
    np.testing.assert_allclose(
        robot_fk(np.where(ok[..., None], q, 0.0), robot)[ok], feet[ok], atol=1e-9
    )
    assert np.isnan(q[~ok]).all() and not np.isnan(q[ok]).any()
    # Where not, the raising IK refuses that foot (the other legs standing neutral).
    neutral = neutral_feet(robot)
    for i, leg in zip(*np.nonzero(~ok), strict=True):
        one = neutral.copy()
        one[leg] = feet[i, leg]
        with pytest.raises(UnreachableError, match="robot_ik: leg"):
            robot_ik(one, robot)
    # And where every leg is reachable, it is robot_ik's own answer.
    full = ok.all(axis=-1)
    if full.any():
        np.testing.assert_array_equal(robot_ik(feet[full], robot), q[full])


@settings(max_examples=50)
@given(offsets, st.floats(0.0, 0.02), st.floats(0.0, 0.1))
def test_margins_only_narrow_the_reach(d: np.ndarray, margin_m: float, limit_rad: float) -> None:
    feet = neutral_feet(ROBOT) + d
    q, ok = robot_ik_reach(feet, ROBOT)
    q2, narrow = robot_ik_reach(
        feet, ROBOT, reach_margin_m=margin_m, check_limits=True, limit_margin_rad=limit_rad
    )
    np.testing.assert_array_equal(q, q2)  # the same angles, a stricter mask
    assert not (narrow & ~ok).any()
    lim = ROBOT.legs[0].limits
    inside = (q2 >= lim[:, 0] + limit_rad) & (q2 <= lim[:, 1] - limit_rad)
    assert inside.all(axis=-1)[narrow].all()


def test_reach_ik_checks_its_inputs() -> None:
    feet = neutral_feet(ROBOT)
    with pytest.raises(InputError, match=r"robot_ik_reach: feet must have shape \(\.\.\., 6, 3\)"):
        robot_ik_reach(feet[:5], ROBOT)
    with pytest.raises(InputError, match="reach_margin_m must be a non-negative length"):
        robot_ik_reach(feet, ROBOT, reach_margin_m=-0.01)
    with pytest.raises(InputError, match="limit_margin_rad must be a non-negative angle"):
        robot_ik_reach(feet, ROBOT, limit_margin_rad=float("nan"))


def test_reach_ik_in_the_world_frame() -> None:
    pose = np.array([1.0, -2.0, ROBOT.standing_height + 0.01, 0.05, -0.03, 0.7])
    q0 = robot_ik(neutral_feet(ROBOT), ROBOT)
    planted = robot_fk(q0, ROBOT, pose)
    q, ok = robot_ik_reach(planted, ROBOT, pose)
    assert ok.all()
    np.testing.assert_allclose(q, q0, atol=1e-9)


@given(arrays(np.float64, (5, 3), elements=st.floats(-7.0, 7.0)))
def test_rotation_of_one_pose_equals_the_batch(rpy: np.ndarray) -> None:
    """rotation_rpy's plain-float path (one pose) equals its array path to the bit."""
    from hexakit.kinematics import rotation_rpy

    batch = rotation_rpy(rpy[:, 0], rpy[:, 1], rpy[:, 2])
    for k, (r, p, y) in enumerate(rpy):
        np.testing.assert_array_equal(rotation_rpy(float(r), float(p), float(y)), batch[k])
        np.testing.assert_array_equal(rotation_rpy(np.array(r), p, np.array(y)), batch[k])


@settings(max_examples=50)
@given(st.integers(1, 3000), st.sampled_from([np.nan, np.inf, -np.inf, 1e308]))
def test_the_finiteness_check_is_the_same_for_small_and_large_arrays(n: int, bad: float) -> None:
    """as_float_array checks small arrays with a mask and large ones with one sum: the
    same verdict either way (a huge finite sum that overflows is not refused)."""
    from hexakit._validate import as_float_array

    a = np.full((n, 3), 1e308 if bad == 1e308 else 1.0)
    a[n // 2, 1] = bad
    for x in (a, np.concatenate([a] * 3)):  # n*3 entries and 3 times as many
        if bad == 1e308:
            assert as_float_array(x, "x", "test", (3,)) is not None
        else:
            with pytest.raises(InputError, match=r"x must be finite; x\["):
                as_float_array(x, "x", "test", (3,))


@given(angles, ROBOTS)
def test_robot_points_feet_are_robot_fk_to_the_bit(q: np.ndarray, robot: HexapodGeometry) -> None:
    """The loop may take the feet from robot_points and skip robot_fk (issue 12)."""
    np.testing.assert_array_equal(robot_points(q, robot)[..., 3, :], robot_fk(q, robot))
    for leg, qi in zip(robot.legs, q[0], strict=True):
        np.testing.assert_array_equal(leg_points(qi, leg)[3], leg_fk(qi, leg))
