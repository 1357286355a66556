"""Ground contact from the feet: the supporting set, height, tilt and margin of a resting body."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.gait import GaitGenerator, MotionCommand, stability_margin
from hexakit.geometry import phantomx
from hexakit.kinematics import neutral_feet, robot_fk, rotation_rpy
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M, rest_on_ground
from hexakit.kinematics.odometry import plane_height_roll_pitch

ROBOT = phantomx()
H = ROBOT.standing_height


def flat(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.zeros(np.broadcast(x, y).shape)


def test_on_flat_ground_in_mid_stance_the_tripod_supports() -> None:
    gait = GaitGenerator(ROBOT)
    for tick in range(1, 400):
        out = gait.step(0.01, MotionCommand.forward(0.1))
        psi = (out.phase - np.array(gait.config.table.offsets)) % 1.0
        if np.all(np.minimum(np.abs(psi - 0.25), np.abs(psi - 0.75)) < 0.1):  # mid-stance
            rest = rest_on_ground(robot_fk(out.joints, ROBOT), [0.0, 0.0, 0.0], flat)
            assert rest.support.tolist() == out.stance.tolist(), tick
            assert float(rest.z_m) == pytest.approx(H, abs=1e-9)
            assert abs(float(rest.roll)) < 1e-9 and abs(float(rest.pitch)) < 1e-9
            assert float(rest.margin_m) > 0.05


def test_a_level_robot_on_a_ramp_tilts_with_it() -> None:
    slope = math.tan(math.radians(10.0))
    for yaw in (0.0, math.pi / 2, 0.7):
        rest = rest_on_ground(neutral_feet(ROBOT), [1.0, 0.5, yaw], lambda x, y: slope * x)
        assert rest.support.all()
        np.testing.assert_allclose(rest.clearance_m, 0.0, atol=1e-6)
        # The body's z axis is the ramp's normal (−slope, 0, 1)/|·|, seen in the heading frame.
        z_axis = rotation_rpy(rest.roll, rest.pitch, yaw)[:, 2]
        np.testing.assert_allclose(
            z_axis, np.array([-slope, 0, 1]) / math.hypot(1, slope), atol=1e-5
        )
        assert float(rest.height_m) == pytest.approx(H / math.cos(math.radians(10.0)), abs=1e-5)
    rest = rest_on_ground(neutral_feet(ROBOT), [1.0, 0.0, 0.0], lambda x, y: slope * x)
    assert float(rest.pitch) == pytest.approx(-math.radians(10.0), abs=1e-5)  # nose up


def test_short_legs_on_one_side_roll_the_body_onto_them() -> None:
    feet = neutral_feet(ROBOT)
    feet[:3, 2] += 0.02  # the right legs (f1-f3) 2 cm shorter: the COM is outside the left three
    rest = rest_on_ground(feet, [0.0, 0.0, 0.0], flat)
    assert float(rest.roll) > 0.05  # the right side goes down (REP 103: roll + is left side up)
    assert rest.support[:3].any() and rest.support[3:].any()
    assert float(rest.margin_m) > 0.0
    assert (rest.clearance_m >= -CONTACT_TOLERANCE_M).all()


def test_batched_equals_one_by_one() -> None:
    rng = np.random.default_rng(1)
    feet = neutral_feet(ROBOT) + rng.uniform(-0.01, 0.01, (5, 6, 3))
    poses = rng.uniform(-1, 1, (5, 3))

    def bumpy(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return 0.01 * np.sin(3 * x) * np.cos(2 * y)

    batch = rest_on_ground(feet, poses, bumpy)
    for k in range(5):
        one = rest_on_ground(feet[k], poses[k], bumpy)
        for a, b in zip(batch, one, strict=True):
            np.testing.assert_allclose(np.asarray(a)[k], b, atol=1e-6)  # the fit: 1e-6


ground_waves = st.tuples(
    st.floats(-0.02, 0.02), st.floats(-0.1, 0.1), st.floats(0.5, 8.0), st.floats(0.0, 6.3)
)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-0.03, 0.03), min_size=6, max_size=6),
    st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-math.pi, math.pi)),
    ground_waves,
)
def test_a_supporting_foot_is_always_on_the_ground(
    dz: list[float], pose: tuple[float, float, float], wave: tuple[float, float, float, float]
) -> None:
    amp, slope, k, phase = wave

    def ground(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.asarray(slope * x + amp * np.sin(k * x + phase) * np.cos(k * y))

    feet = neutral_feet(ROBOT)
    feet[:, 2] += np.array(dz)
    rest = rest_on_ground(feet, pose, ground)
    assert rest.support.sum() >= 3
    assert (np.abs(rest.clearance_m[rest.support]) <= CONTACT_TOLERANCE_M).all()
    assert (rest.clearance_m >= -CONTACT_TOLERANCE_M).all()  # no foot in the ground
    # The world z of every foot is the body's z plus its tilted offset, over the ground under it.
    R = rotation_rpy(rest.roll, rest.pitch, pose[2])
    world = feet @ R.T + np.array([pose[0], pose[1], float(rest.z_m)])
    np.testing.assert_allclose(
        world[:, 2] - ground(world[:, 0], world[:, 1]), rest.clearance_m, atol=2e-5
    )
    # The margin is that of the supporting feet seen from above, about the COM.
    seen = stability_margin(rest.feet_heading, rest.support)
    assert float(rest.margin_m) == pytest.approx(float(seen), abs=1e-12)


def test_plane_height_roll_pitch() -> None:
    feet = neutral_feet(ROBOT)
    a = math.tan(0.1)
    feet[:, 2] = -H + a * feet[:, 0]  # a plane rising ahead: the frame is pitched nose down
    h, roll, pitch = plane_height_roll_pitch(feet, np.ones(6, bool))
    assert pitch == pytest.approx(0.1) and roll == pytest.approx(0.0, abs=1e-12)
    assert h == pytest.approx(H * math.cos(0.1))
    assert np.isnan(plane_height_roll_pitch(feet, [1, 1, 0, 0, 0, 0])).all()


def test_bad_input_is_refused() -> None:
    with pytest.raises(InputError, match="ground must be a callable"):
        rest_on_ground(neutral_feet(ROBOT), [0, 0, 0], 0.0)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"feet_body must have shape \(\.\.\., 6, 3\)"):
        rest_on_ground(np.zeros((5, 3)), [0, 0, 0], flat)
    with pytest.raises(InputError, match=r"tolerance_m must be a height in metres in \(0, 0.1\)"):
        rest_on_ground(neutral_feet(ROBOT), [0, 0, 0], flat, tolerance_m=-1.0)


def test_one_robot_in_plain_floats_is_the_batch_to_the_bit() -> None:
    """rest_on_ground_unchecked's one-robot path (plain floats) gives the batched numpy
    path's answer bit for bit: bumpy and flat ground (ties between coplanar triples), tilted starts,
    an off-centre COM, collinear feet (no facet) and NaN ground (the general rules)."""
    from hexakit.kinematics.contact import rest_on_ground_unchecked

    rng = np.random.default_rng(7)

    def bumpy(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return 0.02 * np.sin(3 * x) * np.cos(2 * y)

    def holed(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.where(x > np.mean(x), np.nan, 0.0)

    line = np.array([[0.1 * k, 0.0, -H] for k in range(6)])
    for n in range(300):
        feet = neutral_feet(ROBOT) + rng.uniform(-0.01, 0.01, (6, 3)) * (n % 3 != 0)
        if n % 50 == 0:
            feet = line
        pose = rng.uniform(-1, 1, 3)
        roll, pitch = rng.normal(0, 0.05, 2) * (n % 2)
        com = np.array([0.01, -0.02, 0.03]) if n % 4 == 1 else np.zeros(3)
        ground = flat if n % 3 == 0 else bumpy
        if n % 50 == 25:  # no ground under some feet: NaN heights (the general rules)
            ground = holed
        args = (ground, np.array(roll), np.array(pitch), com, CONTACT_TOLERANCE_M)
        one = rest_on_ground_unchecked(feet, pose, *args)
        batch = rest_on_ground_unchecked(
            feet[None],
            pose[None],
            ground,
            *(np.array([v]) for v in (roll, pitch)),
            com,
            CONTACT_TOLERANCE_M,
        )
        for field, a, b in zip(one._fields, one, batch, strict=True):
            assert np.array_equal(np.asarray(a), np.asarray(b)[0], equal_nan=True), (n, field)
            assert np.shape(a) == np.shape(b)[1:], (n, field)


def test_each_robot_of_a_batch_rests_as_it_does_alone() -> None:
    """A batch of robots whose fits converge after different numbers of corrections (level
    and steep starts, flat and bumpy ground): each stops when its own tilt is corrected, so
    its answer is the one-robot answer bit for bit (the loop does not run on for the
    slowest robot's sake)."""
    from hexakit.kinematics.contact import rest_on_ground_unchecked

    rng = np.random.default_rng(11)
    n = 120

    def bumpy(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return 0.03 * np.sin(4 * x) * np.cos(3 * y) + 0.1 * x

    feet = neutral_feet(ROBOT) + rng.uniform(-0.015, 0.015, (n, 6, 3))
    poses = rng.uniform(-1, 1, (n, 3))
    roll = rng.normal(0, 0.2, n) * (np.arange(n) % 3 != 0)
    pitch = rng.normal(0, 0.2, n) * (np.arange(n) % 2 == 0)
    com = np.array([0.01, -0.02, 0.03])
    batch = rest_on_ground_unchecked(feet, poses, bumpy, roll, pitch, com, CONTACT_TOLERANCE_M)
    for k in range(n):
        one = rest_on_ground_unchecked(
            feet[k],
            poses[k],
            bumpy,
            np.array(roll[k]),
            np.array(pitch[k]),
            com,
            CONTACT_TOLERANCE_M,
        )
        for field, a, b in zip(one._fields, one, batch, strict=True):
            assert np.array_equal(np.asarray(a), np.asarray(b)[k], equal_nan=True), (k, field)


# Points on a coarse grid (equal depths, coplanar and collinear triples: the ties) or
# anywhere; heights from a few levels (flat ground) or anywhere.
_xy = st.one_of(st.sampled_from([-0.2, -0.1, 0.0, 0.1, 0.2]), st.floats(-0.3, 0.3))
_z = st.one_of(st.sampled_from([0.0, 0.0, 0.01, -0.02]), st.floats(-0.05, 0.05))


@settings(max_examples=400, deadline=None)
@given(
    st.lists(st.tuples(_xy, _xy, _z), min_size=6, max_size=6),
    st.tuples(st.one_of(st.just(0.0), st.floats(-0.3, 0.3)), st.floats(-0.3, 0.3)),
)
def test_the_facet_in_plain_floats_is_the_batched_facet_to_the_bit(
    points: list[tuple[float, float, float]], com: tuple[float, float]
) -> None:
    """_facet_one (the one-robot fast path of rest_on_ground_unchecked) picks _facet's
    facet, bit for bit,
    or leaves it to _facet (None) only where _facet finds no facet at all."""
    from hexakit.kinematics.contact import _facet, _facet_one

    x, y, z = zip(*points, strict=True)
    one = _facet_one(x, y, z, *com)
    A, B, C = _facet(np.array(points), np.array(com))
    if one is None:  # no lower facet: _facet's level plane on the lowest foot
        assert (float(A), float(B), float(C)) == (0.0, 0.0, min(z))
    else:
        assert np.array_equal(np.array(one), np.array([A, B, C]))
