"""N robots in one JointBank equal N banks of one, and the linear maps equal the reference
step they are built from (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hexakit.control import (
    JointBank,
    PIDGains,
    ServoModel,
    advance_together,
    stance_load_torque,
)
from hexakit.control.tuning import walking_targets
from hexakit.errors import InputError
from hexakit.geometry import phantomx

ROBOT = phantomx()
TARGETS, STANCE = walking_targets(ROBOT, duration_s=0.6)
LOAD = stance_load_torque(TARGETS, STANCE, ROBOT, ROBOT.body_mass_kg)


@st.composite
def runs(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """(T, N, 6, 3) targets and loads: N robots at different phases of the walk, with
    a random step added (large enough, at times, to saturate the torque)."""
    n = draw(st.integers(1, 5))
    ticks = draw(st.integers(1, 12))
    start = np.array(draw(st.lists(st.integers(0, len(TARGETS) - ticks), min_size=n, max_size=n)))
    idx = start[None, :] + np.arange(ticks)[:, None]
    step = draw(arrays(np.float64, (n, 6, 3), elements=st.floats(-0.6, 0.6)))
    scale = draw(st.floats(0.0, 2.0))
    return TARGETS[idx] + step, scale * LOAD[idx]


def _run(bank: JointBank, targets: np.ndarray, loads: np.ndarray) -> list[np.ndarray]:
    bank.reset(targets[0])
    out = []
    for r, e in zip(targets, loads, strict=True):
        res = bank.advance(r, 10, e)
        out.append(np.stack([res.theta, res.omega]))
    return out


@given(runs())
def test_n_robots_together_equal_n_alone(run: tuple[np.ndarray, np.ndarray]) -> None:
    targets, loads = run
    n = targets.shape[1]
    together = np.array(_run(JointBank(shape=(n, 6, 3)), targets, loads))  # (T, 2, n, 6, 3)
    for i in range(n):
        alone = np.array(_run(JointBank(), targets[:, i], loads[:, i]))  # (T, 2, 6, 3)
        np.testing.assert_array_equal(together[:, :, i], alone)  # bit for bit


@settings(max_examples=100)
@given(runs(), st.sampled_from([1, 3, 10]))
def test_linear_maps_equal_the_reference_step(run: tuple[np.ndarray, np.ndarray], n: int) -> None:
    """The maps are the reference wherever no limit is touched; the periods that touch
    one run the reference itself. Gains given per joint run the reference for every
    period: the two banks must agree to rounding, state and IAE."""
    targets, loads = run
    fast = JointBank(shape=targets.shape[1:], track_iae=True)
    per_joint = PIDGains(*(np.broadcast_to(g, (6, 3)).copy() for g in PIDGains().arrays()))
    slow = JointBank(per_joint, shape=targets.shape[1:], track_iae=True)
    fast.reset(targets[0])
    slow.reset(targets[0])
    for r, e in zip(targets, loads, strict=True):
        a, b = fast.advance(r, n, e), slow.advance(r, n, e)
        assert a.exact and not b.exact
        np.testing.assert_allclose(a.theta, b.theta, rtol=0, atol=1e-9)
        np.testing.assert_allclose(a.omega, b.omega, rtol=0, atol=1e-7)
        assert a.iae is not None and b.iae is not None
        np.testing.assert_allclose(a.iae, b.iae, rtol=0, atol=1e-12)
    for name in ("integral", "derivative"):
        np.testing.assert_allclose(
            getattr(fast.pid, name), getattr(slow.pid, name), rtol=0, atol=1e-9
        )


def test_limits_hold_on_the_mapped_path() -> None:
    """A 1 rad step saturates torque and speed; the bank never exceeds either limit."""
    servo = ServoModel()
    bank = JointBank(servo=servo, shape=(2, 6, 3))
    bank.reset(np.zeros((6, 3)))
    omega = []
    for _ in range(30):
        omega.append(bank.advance(np.full((2, 6, 3), 1.0), 10).omega)
    assert np.abs(np.array(omega)).max() <= servo.speed_limit_radps
    assert np.abs(np.array(omega)).max() == pytest.approx(servo.speed_limit_radps)


def test_results_are_not_overwritten_later() -> None:
    bank = JointBank()
    first = bank.advance(np.full((6, 3), 0.3), 10)
    kept = first.theta.copy()
    bank.advance(np.full((6, 3), -0.3), 10)
    np.testing.assert_array_equal(first.theta, kept)


def test_advance_checks_its_inputs() -> None:
    bank = JointBank()
    with pytest.raises(InputError, match=r"target must be numbers broadcasting .* \(6, 3\)"):
        bank.advance(np.zeros((5, 3)), 10)
    with pytest.raises(InputError, match="n must be a positive whole number"):
        bank.advance(np.zeros((6, 3)), 0)
    with pytest.raises(InputError, match="track_iae=True"):
        _ = bank.iae
    assert bank.advance(np.zeros((6, 3)), 10).iae is None


@given(runs(), st.booleans())
def test_banks_stepped_together_equal_each_alone(
    run: tuple[np.ndarray, np.ndarray], track_iae: bool
) -> None:
    """advance_together gives every bank exactly (bit for bit) its own advance, whatever
    the others do: robots that touch a limit and robots that do not, IAE included."""
    targets, loads = run
    n = targets.shape[1]
    together = [JointBank(track_iae=track_iae) for _ in range(n)]
    alone = [JointBank(track_iae=track_iae) for _ in range(n)]
    for bank, first in zip(together + alone, [*targets[0], *targets[0]], strict=True):
        bank.reset(first)
    for r, e in zip(targets, loads, strict=True):
        got = advance_together(together, list(r), 10, list(e))
        for i, bank in enumerate(alone):
            want = bank.advance(r[i], 10, e[i])
            np.testing.assert_array_equal(got[i].theta, want.theta)
            np.testing.assert_array_equal(got[i].omega, want.omega)
            np.testing.assert_array_equal(together[i].pid.integral, bank.pid.integral)
            if track_iae:
                np.testing.assert_array_equal(got[i].iae, want.iae)
                np.testing.assert_array_equal(together[i].iae, bank.iae)


def test_advance_together_checks_and_falls_back() -> None:
    a, b = JointBank(), JointBank(PIDGains(kp=(4.0, 5.0, 6.0)))  # different gains: one by one
    got = advance_together([a, b], [np.full((6, 3), 0.2)] * 2, 10)
    want = JointBank(PIDGains(kp=(4.0, 5.0, 6.0))).advance(np.full((6, 3), 0.2), 10)
    np.testing.assert_array_equal(got[1].theta, want.theta)
    assert advance_together([], [], 10) == []
    with pytest.raises(InputError, match="each bank at most once"):
        advance_together([a, a], [np.zeros((6, 3))] * 2, 10)
    with pytest.raises(InputError, match="every bank must be a JointBank"):
        advance_together([1], [np.zeros((6, 3))], 10)  # type: ignore[list-item]
    with pytest.raises(InputError, match="one target and one external torque per bank"):
        advance_together([a, b], [np.zeros((6, 3))], 10)
    with pytest.raises(InputError, match="n must be a positive whole number"):
        advance_together([a], [np.zeros((6, 3))], 0)
    with pytest.raises(InputError, match=r"target must be numbers broadcasting .* \(6, 3\)"):
        advance_together([a, JointBank()], [np.zeros((6, 3)), np.zeros((5, 3))], 10)


@settings(max_examples=50)
@given(
    st.integers(1, 4),
    st.sampled_from([1, 4, 10]),
    st.booleans(),
    st.data(),
)
def test_the_prediction_in_the_joints_layout_is_the_matrix_product(
    robots: int, m: int, track_iae: bool, data: st.DataObject
) -> None:
    """JointBank._predict writes ``predict @ z`` per joint type straight into a
    (rows, R·J, 3) array: bit for bit the row-major product it is read as."""
    z = data.draw(arrays(np.float64, (7, robots, 6, 3), elements=st.floats(-1e3, 1e3)))
    bank = JointBank(shape=(robots, 6, 3), track_iae=track_iae)
    maps = bank._linear_maps(m)
    want = maps.predict @ z.reshape(7, -1, 3).transpose(2, 0, 1)  # (3 types, rows, R·J)
    got = bank._predict(z, maps)[: maps.predict.shape[1]]  # (rows, R·J, 3)
    np.testing.assert_array_equal(got, want.transpose(1, 2, 0))
