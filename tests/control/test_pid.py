"""The vectorised PID: zero error, anti-windup, equality with scalar PIDs, step response."""

from __future__ import annotations

import numpy as np
import pytest

from hexakit.control import PID, JointBank, PIDGains, ServoModel
from hexakit.errors import InputError


def test_zero_error_gives_zero_output() -> None:
    pid = PID(PIDGains(), output_limit=1.5, shape=(6, 3))
    q = np.random.default_rng(0).uniform(-1, 1, (6, 3))
    pid.reset(q)
    for _ in range(20):
        np.testing.assert_array_equal(pid.update(q, q, 0.001), np.zeros((6, 3)))


def test_no_derivative_kick_on_a_setpoint_step() -> None:
    pid = PID(PIDGains(kp=1.0, ki=0.0, kd=5.0), output_limit=100.0, shape=())
    pid.reset(0.0)
    u = pid.update(np.array(0.3), np.array(0.0), 0.001)
    assert float(u) == pytest.approx(0.3)  # kp·e only: D acts on the measurement


def test_integrator_does_not_wind_up_while_saturated() -> None:
    bank = JointBank(PIDGains(kp=50.0, ki=2000.0, kd=0.002), ServoModel(), shape=(1,))
    bank.reset(np.zeros(1))
    target = np.full(1, 2.0)  # a big step: the torque saturates for a while
    integrals, saturated = [], []
    for _ in range(200):
        before = bank.pid.integral.copy()
        tau = bank.substep(target)
        integrals.append((before, bank.pid.integral.copy()))
        saturated.append(abs(float(tau[0])) >= bank.servo.torque_limit_nm)
    held = [
        after == before for (before, after), sat in zip(integrals, saturated, strict=True) if sat
    ]
    assert sum(saturated) > 50 and all(h.all() for h in held[1:])
    # and the overshoot stays small once the joint arrives
    for _ in range(800):
        bank.substep(target)
    assert float(bank.theta[0]) == pytest.approx(2.0, abs=1e-3)


def test_vectorised_equals_eighteen_scalar_pids() -> None:
    rng = np.random.default_rng(1)
    gains = PIDGains(kp=(10.0, 20.0, 30.0), ki=(5.0, 50.0, 500.0), kd=(0.01, 0.1, 0.3))
    vec = PID(gains, output_limit=1.5, shape=(6, 3))
    kp, ki, kd = gains.arrays()
    scalars = [
        [PID(PIDGains(kp[j], ki[j], kd[j]), output_limit=1.5, shape=()) for j in range(3)]
        for _ in range(6)
    ]
    vec.reset(np.zeros((6, 3)))
    for row in scalars:
        for p in row:
            p.reset(0.0)
    for _ in range(300):
        r, m = rng.uniform(-1, 1, (6, 3)), rng.uniform(-1, 1, (6, 3))
        u = vec.update(r, m, 0.001)
        for i in range(6):
            for j in range(3):
                assert u[i, j] == scalars[i][j].update(r[i, j], m[i, j], 0.001)


def test_step_response_settles_within_documented_time() -> None:
    """Default gains, a 0.2 rad step on the AX-12A model: within 2% in 0.125 s, < 10% overshoot."""
    bank = JointBank(shape=(3,))
    bank.reset(np.zeros(3))
    theta = []
    for _ in range(300):
        bank.substep(np.full(3, 0.2))
        theta.append(bank.theta.copy())
    theta_arr = np.array(theta)
    outside = np.abs(theta_arr - 0.2) > 0.02 * 0.2
    last_outside = np.max(np.nonzero(outside.any(axis=1))[0])
    assert (last_outside + 1) * 0.001 <= 0.125
    assert theta_arr.max() <= 0.2 * 1.10


def test_gains_validation() -> None:
    with pytest.raises(InputError, match=r"PIDGains\.kp must be finite and non-negative"):
        PIDGains(kp=-1.0)
    with pytest.raises(InputError, match="derivative_filter_s must be a non-negative time"):
        PIDGains(derivative_filter_s=-0.1)
    with pytest.raises(InputError, match="output_limit must be a positive torque"):
        PID(PIDGains(), output_limit=0.0, shape=())


def test_a_new_period_is_taken_at_once() -> None:
    """update keeps the constants of its last period (as 0-d arrays); another dt, given
    as a float or a 0-d array, gives what a fresh controller at that period gives."""
    rng = np.random.default_rng(2)
    r, m = rng.uniform(-1, 1, (2, 6, 3))
    for dt in (0.002, np.array(0.002)):
        pid, fresh = (PID(PIDGains(), output_limit=1.5, shape=(6, 3)) for _ in range(2))
        pid.update(r, m, 0.001)
        pid.reset(np.zeros((6, 3)))
        fresh.reset(np.zeros((6, 3)))
        np.testing.assert_array_equal(pid.update(r, m, dt), fresh.update(r, m, 0.002))
        np.testing.assert_array_equal(pid.derivative, fresh.derivative)
    assert pid.output_limit == 1.5


def test_servo_step_takes_a_float_or_a_0d_period() -> None:
    rng = np.random.default_rng(3)
    theta, omega, torque, ext = rng.uniform(-3, 3, (4, 6, 3))
    servo = ServoModel()
    for a, b in zip(
        servo.step(theta, omega, torque, ext, 0.001),
        servo.step(theta, omega, torque, ext, np.array(0.001)),
        strict=True,
    ):
        np.testing.assert_array_equal(a, b)
