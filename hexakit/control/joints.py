"""All 18 joints under control: PID (:mod:`~hexakit.control.pid`) driving the servo
model (:mod:`~hexakit.control.servo`) at a fixed servo rate, and the IAE of Eq. 11-12.

One servo period of every joint (:meth:`JointBank.substep`) is the reference::

    u      = PID.update(θ_target, θ)            torque command, N·m      (pid.py)
    θ, ω   = ServoModel.step(θ, ω, u, τ_ext)    semi-implicit Euler       (servo.py)
    IAE   += |θ_target − θ| · dt                Eq. 11-12, per joint (when asked for)

Those two functions are the only implementation of the equations.
:meth:`JointBank.advance` runs the n servo periods of one gait tick (the target held)
with them, and takes a shortcut only where it is exact:

* While no joint touches its torque or speed limit, PID + filter + servo are a linear
  time-invariant system, so k periods are one matrix product:
  x_k = Aᵏ·x_0 + (Σ_{j<k} Aʲ)·B·(r, τ_ext), with x = (θ, ω, integral, derivative,
  previous θ). hexakit builds A and B by running the reference step itself on unit
  vectors (:meth:`JointBank._linear_maps`), so the maps *are* the reference, without
  its limits.
* The map also predicts every period's torque and speed. The first period in which any
  joint would touch a limit is run by the reference step, for all joints at once (and
  so are the periods right after it that the prediction marks too); from the state
  reached, the map predicts again. In the ``multi`` scene about 44% of the gait ticks
  have a femur saturating, for one to three periods at the start of the tick; in a
  batch of many robots some joint touches a limit in most periods, and the bank runs
  the reference for nearly every period, all robots at once. (Running the reference
  on the touching joints alone was measured, and was slower for one robot and barely
  faster for 256: numpy's cost here is per call, not per element.)

So each period is run either by the reference or by a map that equals it to rounding
(the tests hold the two to 1e-9). The bank works on any joint shape ``(..., 3)``:
``(6, 3)`` for one robot, ``(N, 6, 3)`` for N robots stepped together, with the same
code for every N. The maps need gains per joint type (``(3,)`` or a scalar); other
gains (per joint, a tuning population) run the reference for every period.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.control.pid import PID, PIDGains
from hexakit.control.servo import ServoModel
from hexakit.errors import InputError

FloatArray = NDArray[np.float64]

#: The bank's state and inputs, in the order of the first axis of its arrays: the five
#: state components (rad, rad/s, rad·s, rad/s, rad) and the two inputs held over a gait
#: tick (target, rad; external torque, N·m).
COMPONENTS = ("theta", "omega", "integral", "derivative", "previous", "target", "external")


class AdvanceResult(NamedTuple):
    """The joints after one gait tick of servo periods."""

    theta: FloatArray
    """Joint angles, rad (the bank's own array: it is not changed later)."""
    omega: FloatArray
    """Joint speeds, rad/s."""
    iae: FloatArray | None
    """∫|e| dt over this tick, rad·s, per joint (Eq. 11); None unless the bank was made
    with ``track_iae=True``."""
    exact: bool
    """True when the linear maps were used (with reference periods where a limit is
    touched), False when every period ran the reference (per-joint or population gains)."""


def integral_absolute_error(target: ArrayLike, actual: ArrayLike, dt: float) -> FloatArray:
    """Eq. 11-12: f_ij = ∫ |θ_ijd(t) − θ_ij(t)| dt, by the rectangle rule over axis 0.

    Parameters
    ----------
    target, actual : (T, ...) array_like, rad
        Desired and actual joint angles sampled every ``dt`` seconds.
    dt : float, s

    Returns
    -------
    (...) ndarray, rad·s
        One IAE per joint; ``.sum()`` is the total.

    Examples
    --------
    >>> import numpy as np
    >>> float(integral_absolute_error([0.0, 1.0, 1.0], [0.0, 0.5, 1.5], dt=0.1))
    0.1
    """
    t = np.asarray(target, dtype=np.float64)
    a = np.asarray(actual, dtype=np.float64)
    if t.shape != a.shape or t.ndim == 0:
        raise InputError(
            f"integral_absolute_error: target and actual must have one shape (T, ...), "
            f"got {t.shape} and {a.shape}"
        )
    return np.asarray(np.sum(np.abs(t - a), axis=0) * dt)


class _Maps(NamedTuple):
    """The linear maps of ``m`` servo periods, per joint type, from z = (x_0, r, τ_ext)."""

    predict: FloatArray
    """(3, 2m + 5 [+ m], 7): rows u_0…u_{m-1}, ω_1…ω_m (before any clipping), x_m
    (5 rows), and with the IAE θ_0…θ_{m-1}."""
    state: FloatArray
    """(m, 3, 5, 7): x_k for k = 0…m-1."""
    limits: FloatArray
    """(2m, 1): |row| above this touches a limit (torque rows, then speed rows)."""


class JointBank:
    """PID + servo for every joint, integrated at ``servo_dt``.

    Parameters
    ----------
    gains : PIDGains
    servo : ServoModel
    servo_dt : float, s
        The servo period (default 1 ms: a 1 kHz loop).
    shape : tuple of int
        Joint array shape: ``(6, 3)`` for the robot, ``(N, 6, 3)`` for N robots; gains
        with leading axes (a tuning population) broadcast against it.
    track_iae : bool, default False
        Keep the IAE (Eq. 11) of every joint in :attr:`iae` (the tuner's cost). The
        simulation does not read it and leaves it off.

    Attributes
    ----------
    theta, omega : ndarray of ``shape``, rad and rad/s
        The joints now. :meth:`advance` replaces these arrays; it never writes into them.
    pid : PID
        The controllers; ``pid.integral``, ``pid.derivative``, ``pid.previous`` are their
        state.

    Examples
    --------
    >>> import numpy as np
    >>> bank = JointBank()
    >>> bank.reset(np.zeros((6, 3)))
    >>> result = bank.advance(np.full((6, 3), 0.05), n=10)   # one 100 Hz gait tick
    >>> result.theta.shape, bool(result.exact)
    ((6, 3), True)
    >>> robots = JointBank(shape=(8, 6, 3))                  # eight robots together
    >>> robots.advance(np.full((8, 6, 3), 0.05), n=10).theta.shape
    (8, 6, 3)
    """

    def __init__(
        self,
        gains: PIDGains | None = None,
        servo: ServoModel | None = None,
        servo_dt: float = 0.001,
        shape: tuple[int, ...] = (6, 3),
        *,
        track_iae: bool = False,
    ) -> None:
        if not (math.isfinite(servo_dt) and servo_dt > 0):
            raise InputError(
                f"JointBank: servo_dt must be a positive time in seconds, got {servo_dt!r}"
            )
        self.gains = gains if gains is not None else PIDGains()
        self.servo = servo if servo is not None else ServoModel()
        self.servo_dt = float(servo_dt)
        self.pid = PID(self.gains, self.servo.torque_limit_nm, shape)
        self.shape: tuple[int, ...] = tuple(self.pid.shape)
        self.track_iae = bool(track_iae)
        self._maps: dict[tuple[int, bool], _Maps] = {}
        self._type_gains = self._per_type_gains()
        self.reset(np.zeros(self.shape))

    # -------------------------------------------------------------- state
    @property
    def theta(self) -> FloatArray:
        """Joint angles, rad."""
        theta: FloatArray = self._z[0]
        return theta

    @property
    def omega(self) -> FloatArray:
        """Joint speeds, rad/s."""
        omega: FloatArray = self._z[1]
        return omega

    @property
    def iae(self) -> FloatArray:
        """∫|θ_target − θ| dt of every joint since :meth:`reset`, rad·s (Eq. 11)."""
        if self._iae is None:
            raise InputError("JointBank.iae: make the bank with track_iae=True to keep the IAE")
        return self._iae

    def reset(self, theta: ArrayLike, omega: ArrayLike = 0.0) -> None:
        """Put every joint at ``theta`` (rad) moving at ``omega`` (rad/s); zero the IAE.

        Raises
        ------
        InputError
            ``theta`` or ``omega`` does not broadcast to the bank's shape.
        """
        z = np.zeros((7, *self.shape))
        z[0] = self._joint_array(theta, "theta", "reset")
        z[1] = self._joint_array(omega, "omega", "reset")
        z[4] = z[0]
        self._set_state(z)
        self._iae = np.zeros(self.shape) if self.track_iae else None

    def _set_state(self, z: FloatArray) -> None:
        """Adopt ``z`` (7, *shape) as the state; the PID's arrays become views of it."""
        self._z = z
        self.pid.integral, self.pid.derivative, self.pid.previous = z[2], z[3], z[4]

    def _joint_array(self, value: ArrayLike, name: str, where: str) -> FloatArray:
        """``value`` as a float array broadcast to the bank's shape (a view when it can)."""
        if isinstance(value, np.ndarray) and value.shape == self.shape:
            if value.dtype == np.float64:
                return value
            return value.astype(np.float64)
        try:
            return np.broadcast_to(np.asarray(value, dtype=np.float64), self.shape)
        except (TypeError, ValueError) as exc:
            got = np.shape(value) if not isinstance(value, str) else value
            raise InputError(
                f"JointBank.{where}: {name} must be numbers broadcasting to the joints' "
                f"shape {self.shape}, got {got!r}"
            ) from exc

    # --------------------------------------------------------- the reference
    def _step(self, z: FloatArray, periods: int = 1) -> tuple[FloatArray, FloatArray]:
        """``periods`` reference servo periods from the state and inputs ``z`` (7, *shape).

        Returns the next ``z`` (a new array, the same inputs) and the last applied
        torque, N·m. Adds each period's error to the IAE when the bank keeps it.
        """
        pid, servo, dt = self.pid, self.servo, self.servo_dt
        r, ext = z[5], z[6]
        theta, omega = z[0], z[1]
        pid.integral, pid.derivative, pid.previous = z[2], z[3], z[4]
        for _ in range(periods):
            if self._iae is not None:
                self._iae = self._iae + np.abs(r - theta) * dt
            u = pid.update(r, theta, dt)
            theta, omega, tau = servo.step(theta, omega, u, ext, dt)
        nxt = np.empty_like(z)
        nxt[0] = theta
        nxt[1] = omega
        nxt[2] = pid.integral
        nxt[3] = pid.derivative
        nxt[4] = pid.previous
        nxt[5:] = z[5:]
        return nxt, tau

    def _inputs(self, target: ArrayLike, external_torque: ArrayLike, where: str) -> FloatArray:
        """This state with the inputs: a new (7, *shape) array."""
        z = np.empty((7, *self.shape))
        z[:5] = self._z[:5]
        z[5] = self._joint_array(target, "target", where)
        z[6] = self._joint_array(external_torque, "external_torque", where)
        return z

    def substep(self, target: ArrayLike, external_torque: ArrayLike = 0.0) -> FloatArray:
        """One servo period of the reference; returns the applied motor torque, N·m.

        Parameters
        ----------
        target : array_like broadcasting to the bank's shape, rad
        external_torque : array_like broadcasting to the bank's shape, N·m
        """
        z = self._inputs(target, external_torque, "substep")
        nxt, tau = self._step(z)
        self._set_state(nxt)
        return tau

    def advance(self, target: ArrayLike, n: int, external_torque: ArrayLike = 0.0) -> AdvanceResult:
        """Hold ``target`` for ``n`` servo periods: the gait tick of the control loop.

        Parameters
        ----------
        target : array_like broadcasting to the bank's shape, rad
        n : int
            Servo periods (> 0), e.g. 10 for a 100 Hz gait tick at a 1 kHz servo rate.
        external_torque : array_like broadcasting to the bank's shape, N·m

        Returns
        -------
        AdvanceResult
            The joints after the n periods (arrays the bank will not change).
        """
        if not (isinstance(n, int | np.integer) and n > 0):
            raise InputError(f"JointBank.advance: n must be a positive whole number, got {n!r}")
        n = int(n)
        z = self._inputs(target, external_torque, "advance")
        iae0 = self._iae
        mapped = self._type_gains is not None
        z = self._advance_mapped(z, n) if mapped else self._step(z, n)[0]
        self._set_state(z)
        iae = None if self._iae is None or iae0 is None else self._iae - iae0
        return AdvanceResult(z[0], z[1], iae, mapped)

    # ------------------------------------------------ the exact linear maps
    def _per_type_gains(self) -> PIDGains | None:
        """The gains as one (kp, ki, kd) per joint type, or None when they are not so."""
        if not self.shape or self.shape[-1] != 3:
            return None
        kp, ki, kd = self.gains.arrays()
        if any(g.ndim > 1 or g.size not in (1, 3) for g in (kp, ki, kd)):
            return None
        kp, ki, kd = (np.broadcast_to(g, (3,)) for g in (kp, ki, kd))
        return dataclasses.replace(
            self.gains, kp=tuple(kp.tolist()), ki=tuple(ki.tolist()), kd=tuple(kd.tolist())
        )

    def _linear_maps(self, m: int) -> _Maps:
        """The maps of ``m`` periods (see :class:`_Maps`), built from the reference step.

        x_k = Gᵏ·z on the augmented vector z = (x, r, τ_ext) (inputs held), u_k = Cu·Gᵏ·z,
        per joint type; G and Cu come from running :meth:`PID.update` and
        :meth:`ServoModel.step` without limits on the 7 unit vectors.
        """
        key = (m, self._iae is not None)
        if key in self._maps:
            return self._maps[key]
        assert self._type_gains is not None  # only called with per-type gains
        unlimited = dataclasses.replace(
            self.servo, torque_limit_nm=math.inf, speed_limit_radps=math.inf
        )
        probe = JointBank(self._type_gains, unlimited, self.servo_dt, shape=(7, 3))
        basis = np.eye(7)[:, :, None] * np.ones(3)  # (7 components, 7 cases, 3 types)
        nxt, u = probe._step(basis)  # without limits, the applied torque is the PID's u
        G = np.zeros((3, 7, 7))  # z' = G·z per type
        G[:, :5, :] = np.moveaxis(nxt[:5], -1, 0)  # (types, 5 components, 7 cases)
        G[:, 5, 5] = G[:, 6, 6] = 1.0
        u_row = u.T[:, None, :]  # (types, 1, 7): u as a function of z
        powers = [np.broadcast_to(np.eye(7), (3, 7, 7)).copy()]
        for _ in range(m):
            powers.append(G @ powers[-1])
        rows = [u_row @ powers[k] for k in range(m)]  # u_0 … u_{m-1}
        rows += [powers[k][:, 1:2] for k in range(1, m + 1)]  # ω_1 … ω_m
        rows.append(powers[m][:, :5])  # x_m
        if self._iae is not None:
            rows += [powers[k][:, 0:1] for k in range(m)]  # θ_0 … θ_{m-1}
        limits = np.repeat([self.servo.torque_limit_nm, self.servo.speed_limit_radps], m)
        maps = _Maps(
            np.concatenate(rows, axis=1),
            np.stack([p[:, :5] for p in powers[:m]]),
            limits[:, None],
        )
        self._maps[key] = maps
        return maps

    def _advance_mapped(self, z: FloatArray, n: int) -> FloatArray:
        """n periods: the linear maps where no joint touches a limit, the reference for
        every period where one might.

        A period runs by the maps only when a prediction made from the actual state at
        the start of that linear stretch shows no joint touching a limit in it; every
        other period runs the reference step. After the first touching period the
        reference keeps going through the periods that prediction marked as touching,
        then the maps predict again from the state reached.
        """
        shape, dt = self.shape, self.servo_dt
        flat = (7, -1, 3)
        k = 0
        while True:
            m = n - k
            maps = self._linear_maps(m)
            zt = z.reshape(flat).transpose(2, 0, 1)  # (3 types, 7, M) view
            Y = maps.predict @ zt  # (3, rows, M)
            size = np.abs(Y[:, : 2 * m])  # |u_j| for j < m, then |ω_j| for 0 < j <= m
            quiet = size[:, :m].max() <= self.servo.torque_limit_nm
            if quiet and size[:, m:].max() <= self.servo.speed_limit_radps:
                if self._iae is not None:
                    self._iae = self._iae + self._iae_of(Y[:, 2 * m + 5 :], zt[:, 5:6], dt, shape)
                out = np.empty_like(z)
                out.reshape(flat)[:5] = Y[:, 2 * m : 2 * m + 5].transpose(1, 2, 0)
                out[5:] = z[5:]
                return out
            over = size.max(axis=(0, 2)) > maps.limits[:, 0]
            touched = over[:m] | over[m:]  # (m,): period j touches a limit
            j = int(np.argmax(touched))  # the first period that touches
            if j > 0:  # the maps up to period j, exact: no limit before it
                if self._iae is not None:
                    theta_k = Y[:, 2 * m + 5 : 2 * m + 5 + j]
                    self._iae = self._iae + self._iae_of(theta_k, zt[:, 5:6], dt, shape)
                zj = np.empty_like(z)
                zj.reshape(flat)[:5] = (maps.state[j] @ zt).transpose(1, 2, 0)
                zj[5:] = z[5:]
                z = zj
            # The reference from period j through the touching run the prediction shows.
            run = j + 1
            while run < m and touched[run]:
                run += 1
            z = self._step(z, run - j)[0]
            k += run
            if k == n:
                return z

    @staticmethod
    def _iae_of(
        theta_k: FloatArray, r: FloatArray, dt: float, shape: tuple[int, ...]
    ) -> FloatArray:
        """Σ_k |r − θ_k|·dt over the periods of ``theta_k`` (3, k, M), back to ``shape``."""
        e = (np.abs(r - theta_k) * dt).sum(axis=1)  # (3, M)
        return np.asarray(e.T.reshape(shape))
