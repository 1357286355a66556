"""Servo limits, the exact multi-step path against the step-by-step loop, the IAE."""

from __future__ import annotations

import numpy as np
import pytest

from hexakit.control import (
    JointBank,
    PIDGains,
    ServoModel,
    integral_absolute_error,
    stance_load_torque,
)
from hexakit.control.tuning import walking_targets
from hexakit.errors import InputError
from hexakit.geometry import phantomx
from hexakit.kinematics import leg_jacobian

ROBOT = phantomx()


def test_torque_and_speed_limits_hold() -> None:
    servo = ServoModel()
    theta, omega = np.zeros(4), np.zeros(4)
    for _ in range(2000):
        theta, omega, tau = servo.step(
            theta, omega, np.array([100.0, -100.0, 0.5, -1e6]), 0.0, 0.001
        )
        assert np.abs(tau).max() <= servo.torque_limit_nm
        assert np.abs(omega).max() <= servo.speed_limit_radps
    # at full torque the joint runs at its speed limit (the no-load speed)
    assert omega[0] == pytest.approx(servo.speed_limit_radps, rel=1e-3)


def test_servo_defaults_are_the_ax12a() -> None:
    s = ServoModel()
    assert s.torque_limit_nm == 1.5
    assert s.speed_limit_radps == pytest.approx(59 * 2 * np.pi / 60)
    with pytest.raises(InputError, match="inertia_kgm2 must be a positive number"):
        ServoModel(inertia_kgm2=0.0)
    with pytest.raises(InputError, match="torque_limit_nm must be a positive number"):
        ServoModel(torque_limit_nm=float("nan"))


def _run_both(targets: np.ndarray, ext: np.ndarray | None, gains: PIDGains) -> tuple:
    fast, slow = JointBank(gains, track_iae=True), JointBank(gains, track_iae=True)
    fast.reset(targets[0])
    slow.reset(targets[0])
    exact = 0
    for t, q in enumerate(targets):
        e = 0.0 if ext is None else ext[t]
        exact += fast.advance(q, 10, e).exact
        for _ in range(10):
            slow.substep(q, e)
    return fast, slow, exact


@pytest.mark.parametrize("load", [False, True])
def test_exact_path_equals_the_loop(load: bool) -> None:
    targets, stance = walking_targets(ROBOT, duration_s=1.0)
    ext = stance_load_torque(targets, stance, ROBOT, ROBOT.body_mass_kg) if load else None
    fast, slow, exact = _run_both(targets, ext, PIDGains())
    assert exact == len(targets)
    for name in ("theta", "omega", "iae"):
        np.testing.assert_allclose(getattr(fast, name), getattr(slow, name), atol=1e-9)
    np.testing.assert_allclose(fast.pid.integral, slow.pid.integral, atol=1e-9)


def test_saturating_joints_take_the_step_by_step_path() -> None:
    targets = np.zeros((30, 6, 3))
    targets[10:, :3] = 1.0  # a 1 rad step in the right legs' joints: torque saturates
    fast, slow, exact = _run_both(targets, None, PIDGains())
    assert exact == len(targets)
    np.testing.assert_allclose(fast.theta, slow.theta, atol=1e-9)
    np.testing.assert_allclose(fast.omega, slow.omega, atol=1e-9)
    np.testing.assert_allclose(fast.iae, slow.iae, atol=1e-9)


def test_population_shape_uses_the_loop() -> None:
    gains = PIDGains(np.full((4, 1, 3), 20.0), np.full((4, 1, 3), 40.0), np.full((4, 1, 3), 0.3))
    bank = JointBank(gains, shape=(4, 6, 3))
    bank.reset(np.zeros((6, 3)))
    res = bank.advance(np.full((6, 3), 0.01), 10)
    assert res.theta.shape == (4, 6, 3) and not res.exact


def test_iae_function() -> None:
    t = np.zeros((3, 2))
    a = np.array([[0.0, 0.0], [0.1, -0.2], [0.0, 0.3]])
    np.testing.assert_allclose(integral_absolute_error(t, a, 0.5), [0.05, 0.25])
    with pytest.raises(InputError, match="one shape"):
        integral_absolute_error(t, a[:2], 0.5)


def test_stance_load_is_the_jacobian_transpose_of_the_weight() -> None:
    targets, stance = walking_targets(ROBOT, duration_s=0.2)
    tau = stance_load_torque(targets, stance, ROBOT, 1.8)
    t = 5
    n = stance[t].sum()
    for i in range(6):
        f = np.array([0, 0, 1.8 * 9.81 / n]) if stance[t, i] else np.zeros(3)
        np.testing.assert_allclose(
            tau[t, i], leg_jacobian(targets[t, i], ROBOT.legs[i]).T @ f, atol=1e-12
        )
    # the tibia of a stance leg is pushed to fold (the knee-up pose carries the body)
    assert (tau[t, stance[t], 1] > 0).all()
