"""One PID controller per joint (paper §3.A), vectorised over all 18 joints.

For each joint, with setpoint r (the IK's θ_ijd) and measured angle θ::

    e  = r − θ                                   error, rad
    I ← I + e·dt                                 integral (held while saturating: anti-windup)
    d ← d + a·((θ − θ_prev)/dt − d)              derivative of the *measurement*, low-passed
    u  = kp·e + ki·I − kd·d,  clipped to ±u_max  motor torque command, N·m

* **Derivative on the measurement**, not the error, so a step in the setpoint gives no
  derivative kick. The first-order low-pass ``a = dt / (tf + dt)`` tames encoder noise.
* **Anti-windup by conditional integration**: while the output is saturated and the
  error would drive it further into saturation, the integral is not updated.
* **Output saturation** at the servo's torque limit.

Gains broadcast: scalars, ``(3,)`` per joint type (coxa, femur, tibia), ``(6, 3)`` per
joint, or with leading axes (a population of candidates while tuning).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError

FloatArray = NDArray[np.float64]

_ZERO = np.zeros(())
_ZERO.flags.writeable = False


@dataclass(frozen=True)
class PIDGains:
    """PID gains, per joint type (coxa, femur, tibia) or broadcastable arrays.

    Attributes
    ----------
    kp : array_like, N·m/rad
    ki : array_like, N·m/(rad·s)
    kd : array_like, N·m·s/rad
    derivative_filter_s : float, s
        Time constant of the derivative's low-pass filter.

    The defaults were tuned by minimising the IAE (Eq. 11) of the tripod gait walking
    forward at 0.1 m/s on the AX-12A servo model, with

        hexakit tune        (= --method differential-evolution --seed 1 --maxiter 80
                               --popsize 8 --duration 2 --speed 0.1, with the load)

    (see :mod:`hexakit.control.tuning`): total IAE 0.104 rad·s over 2 s of walking, from
    0.94 for kp, ki, kd = 20, 40, 0.3. The integral gains sit at the search's upper
    bound (3000): the IAE keeps rewarding a larger ki (10⁴ gives 0.100 rad·s), and the
    bound keeps an integral time kp/ki of about 20 ms for robustness.

    Step response of the AX-12A model with these gains: a 0.2 rad step settles within
    2% in 0.125 s with under 10% overshoot (0.5 rad: 4%; 0.05 rad: about 30%, the
    price of the large integral gain).
    """

    kp: ArrayLike = (54.6, 57.9, 46.5)
    ki: ArrayLike = (2940.0, 3000.0, 3000.0)
    kd: ArrayLike = (0.00217, 0.00116, 0.00110)
    derivative_filter_s: float = 0.002

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            arr = np.asarray(getattr(self, name), dtype=np.float64)
            if not np.all(np.isfinite(arr)) or np.any(arr < 0):
                raise InputError(
                    f"PIDGains.{name} must be finite and non-negative, got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, tuple(arr.ravel().tolist()) if arr.ndim == 1 else arr)
        if not (math.isfinite(self.derivative_filter_s) and self.derivative_filter_s >= 0):
            raise InputError(
                "PIDGains.derivative_filter_s must be a non-negative time in seconds, "
                f"got {self.derivative_filter_s!r}"
            )

    def arrays(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(kp, ki, kd) as float arrays."""
        return (
            np.asarray(self.kp, dtype=np.float64),
            np.asarray(self.ki, dtype=np.float64),
            np.asarray(self.kd, dtype=np.float64),
        )


class PID:
    """The vectorised PID state: integral, filtered derivative, previous measurement.

    Parameters
    ----------
    gains : PIDGains
    output_limit : float, N·m
        Saturation of the output (the servo's torque limit).
    shape : tuple of int
        Shape of the joint arrays, e.g. ``(6, 3)``; gains broadcast against it.

    Examples
    --------
    >>> import numpy as np
    >>> pid = PID(PIDGains(kp=2.0, ki=0.0, kd=0.0), output_limit=1.5, shape=(2,))
    >>> pid.reset(np.zeros(2))
    >>> pid.update(np.array([0.1, 5.0]), np.zeros(2), dt=0.001)   # second one saturates
    array([0.2, 1.5])
    """

    def __init__(self, gains: PIDGains, output_limit: float, shape: tuple[int, ...]) -> None:
        if not output_limit > 0:  # also refuses NaN; math.inf means "no limit"
            raise InputError(
                f"PID: output_limit must be a positive torque in N·m (inf for none), "
                f"got {output_limit!r}"
            )
        self.gains = gains
        # The limit and the zero the update compares with, as 0-d arrays: numpy combines
        # an array with a 0-d array faster than with a Python float (the same numbers).
        self._high = np.array(float(output_limit))
        self._low = np.array(-float(output_limit))
        self._set_period(0.001)  # (a first period: update keeps the one it is given)
        kp, ki, kd = gains.arrays()
        self.shape = np.broadcast_shapes(shape, kp.shape, ki.shape, kd.shape)
        # Gains at the joints' full shape: an array-array product is faster than a
        # broadcast one on small arrays, and gives the same numbers.
        self.kp, self.ki, self.kd = (np.broadcast_to(g, self.shape).copy() for g in (kp, ki, kd))
        self.reset(np.zeros(self.shape))

    @property
    def output_limit(self) -> float:
        """Saturation of the output, N·m (set when the controller is made)."""
        return float(self._high)

    def reset(self, measurement: ArrayLike) -> None:
        """Zero the integral and derivative; take ``measurement`` as the previous angle."""
        self.integral = np.zeros(self.shape)
        self.derivative = np.zeros(self.shape)
        self.previous = np.broadcast_to(
            np.asarray(measurement, dtype=np.float64), self.shape
        ).copy()

    def _set_period(self, dt: float | FloatArray) -> None:
        """Keep the period ``dt`` (s) and the derivative filter's a = dt / (tf + dt) as
        0-d arrays for :meth:`update` (the same numbers as floats, combined faster)."""
        self._dt_s = float(dt)
        self._dt = np.array(self._dt_s)
        self._a = np.array(self._dt_s / (self.gains.derivative_filter_s + self._dt_s))

    def update(
        self, setpoint: FloatArray, measurement: FloatArray, dt: float | FloatArray
    ) -> FloatArray:
        """One controller step at period ``dt`` seconds; returns the torque command, N·m.

        ``setpoint`` and ``measurement`` are float arrays (rad) of the controller's shape
        (or broadcasting to it); ``dt`` is a float or a 0-d array. This is the one
        implementation of the PID equations: :class:`~hexakit.control.joints.JointBank`
        runs it, and builds its exact multi-period maps from it. It checks nothing (it
        runs inside the servo loop); the callers check their inputs once.
        """
        if dt != self._dt_s:  # a new period: its constants (see _set_period)
            self._set_period(dt)
        dt, a = self._dt, self._a
        error = setpoint - measurement
        raw_rate = (measurement - self.previous) / dt
        self.derivative = self.derivative + a * (raw_rate - self.derivative)
        self.previous = measurement
        trial = self.integral + error * dt
        kp_e, kd_d = self.kp * error, self.kd * self.derivative
        u = kp_e + self.ki * trial - kd_d
        # Anti-windup: do not integrate while saturated in the direction of the error.
        winding = (np.abs(u) > self._high) & (error * u > _ZERO)
        self.integral = np.where(winding, self.integral, trial)
        u = kp_e + self.ki * self.integral - kd_d
        # np.minimum(np.maximum(...)) is np.clip, without np.clip's per-call overhead.
        out: FloatArray = np.minimum(np.maximum(u, self._low), self._high)
        return out
