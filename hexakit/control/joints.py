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
* The map also predicts every period's torque and speed, and the decision is made robot
  by robot (a robot is the last two axes, ``(6, 3)``): a robot none of whose joints
  touches a limit takes the map's state; for any other robot the first period in which
  one of its joints would touch a limit is run by the reference step, for its 18 joints
  (and so are the periods right after it that the prediction marks too); from the
  state reached, the map predicts again. In the ``multi`` scene about 44% of the gait
  ticks have a femur saturating, for one to three periods at the start of the tick.
  Robots with the same stretch to run by the reference run it together.

So each period is run either by the reference or by a map that equals it to rounding
(the tests hold the two to 1e-9). The bank works on any joint shape ``(..., 3)``:
``(6, 3)`` for one robot, ``(N, 6, 3)`` for N robots stepped together, with the same
code for every N, and each of N robots gets bit for bit the numbers it gets alone
(:func:`advance_together` steps N banks of one robot that way). The maps need gains
per joint type (``(3,)`` or a scalar); other gains (per joint, a tuning population) run
the reference for every period.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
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
    """(3, 2m [+ m] + 5, 7): rows u_0…u_{m-1}, ω_1…ω_m (before any clipping), with the
    IAE θ_0…θ_{m-1}, and last x_m (5 rows)."""
    state: FloatArray
    """(m, 3, 5, 7): x_k for k = 0…m-1."""
    limits: FloatArray
    """(2m, 1): |row| above this touches a limit (torque rows, then speed rows)."""


def _stretch(touched: list[bool]) -> tuple[int, int]:
    """(j, run): the first period j that touches a limit, and the end of the run of
    touching periods from it (``touched[j:run]`` all True)."""
    j = touched.index(True) if True in touched else 0  # (none: a NaN state; run one)
    run = j + 1
    while run < len(touched) and touched[run]:
        run += 1
    return j, run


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
        # The period as a 0-d array for ServoModel.step: numpy multiplies an array by a
        # 0-d array faster than by a Python float (the same numbers). (PID.update keeps
        # its own.)
        self._dt = np.array(self.servo_dt)
        self.pid = PID(self.gains, self.servo.torque_limit_nm, shape)
        self.shape: tuple[int, ...] = tuple(self.pid.shape)
        self.track_iae = bool(track_iae)
        self._maps: dict[tuple[int, bool], _Maps] = {}
        self._group_pids: dict[tuple[int, ...], PID] = {}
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
        nxt, tau, self._iae = self._reference(z, periods, self.pid, self._iae)
        return nxt, tau

    def _reference(
        self, z: FloatArray, periods: int, pid: PID, iae: FloatArray | None
    ) -> tuple[FloatArray, FloatArray, FloatArray | None]:
        """``periods`` servo periods of :meth:`PID.update` and :meth:`ServoModel.step` on
        ``z`` (7, ...) with the controller ``pid`` (its state is set from ``z``).

        Returns the next ``z`` (a new array), the last applied torque (N·m) and ``iae``
        with each period's |r − θ|·dt added (None stays None).
        """
        servo, dt = self.servo, self._dt
        r, ext = z[5], z[6]
        theta, omega = z[0], z[1]
        pid.integral, pid.derivative, pid.previous = z[2], z[3], z[4]
        for _ in range(periods):
            if iae is not None:
                iae = iae + np.abs(r - theta) * dt
            u = pid.update(r, theta, self.servo_dt)
            theta, omega, tau = servo.step(theta, omega, u, ext, dt)
        nxt = np.empty(z.shape)
        nxt[0] = theta
        nxt[1] = omega
        nxt[2] = pid.integral
        nxt[3] = pid.derivative
        nxt[4] = pid.previous
        nxt[5:] = z[5:]
        return nxt, tau, iae

    def _inputs(self, target: ArrayLike, external_torque: ArrayLike, where: str) -> FloatArray:
        """This state with the inputs (checked here, at the edge) in its rows 5 and 6:
        the bank's own (7, *shape) array, not a copy. The tick then makes a new array
        for the state after it, so no array handed out (``theta``, ``omega``, the PID's
        state: rows 0-4) ever changes."""
        r = self._joint_array(target, "target", where)
        e = self._joint_array(external_torque, "external_torque", where)
        z = self._z
        z[5] = r
        z[6] = e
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
        if self._iae is not None:
            rows += [powers[k][:, 0:1] for k in range(m)]  # θ_0 … θ_{m-1}
        rows.append(powers[m][:, :5])  # x_m, last: the state after the m periods
        limits = np.repeat([self.servo.torque_limit_nm, self.servo.speed_limit_radps], m)
        maps = _Maps(
            np.concatenate(rows, axis=1),
            np.stack([p[:, :5] for p in powers[:m]]),
            limits[:, None],
        )
        self._maps[key] = maps
        return maps

    def _robots(self, z: FloatArray) -> FloatArray:
        """``z`` (7, *shape) as (7, R, J, 3): R robots of J legs (a view).

        A robot is the last two axes of the joints' shape, ``(6, 3)`` for the hexapod
        (a bank of shape ``(3,)`` is one robot of one leg).
        """
        legs = self.shape[-2] if len(self.shape) >= 2 else 1
        return z.reshape(7, -1, legs, 3)

    def _pid_for(self, shape: tuple[int, ...]) -> PID:
        """A PID with this bank's gains for joints of ``shape`` (the bank's own when it
        is the bank's shape): the controller of a group of robots run by the reference."""
        if shape == self.shape:
            return self.pid
        pid = self._group_pids.get(shape)
        if pid is None:
            pid = self._group_pids[shape] = PID(self.gains, self.servo.torque_limit_nm, shape)
        return pid

    def _advance_mapped(self, z: FloatArray, n: int) -> FloatArray:
        """n periods by the linear maps where no joint touches a limit, and by the
        reference for every period where one might, decided robot by robot."""
        robots = self._robots(z)
        iae = None if self._iae is None else self._iae.reshape(robots.shape[1:])
        out, iae = self._run_mapped(np.ascontiguousarray(robots), n, iae)
        if iae is not None:
            self._iae = iae.reshape(self.shape)
        return out.reshape(z.shape)

    def _predict(self, z: FloatArray, maps: _Maps) -> FloatArray:
        """The rows of ``maps`` (:class:`_Maps`) from ``z`` (7, R, J, 3), as
        (rows + 2, R·J, 3): each row an array of the joints, and two rows left after x_m
        for the inputs, so that the last 7 rows can hold the state after the periods."""
        predict = maps.predict
        rows = predict.shape[1]
        Y = np.empty((rows + 2, z.shape[1] * z.shape[2], 3))
        # Per joint type t: Y[:, :, t] = predict[t] @ z[:, :, t] (a matmul written into
        # the joints' layout, each element the same sum as in a row-major result).
        np.matmul(predict, z.reshape(7, -1, 3).transpose(2, 0, 1), out=Y[:rows].transpose(2, 0, 1))
        return Y

    def _run_mapped(
        self, z: FloatArray, n: int, iae: FloatArray | None
    ) -> tuple[FloatArray, FloatArray | None]:
        """n periods of R robots ``z`` (7, R, J, 3); returns the state after them and
        ``iae`` (R, J, 3) with their errors added.

        The maps predict every period's torque and speed from the state now. A robot
        none of whose joints touches a limit takes the maps' state after the n periods.
        For any other robot the maps run up to the first period j that touches (exact:
        no limit before it), the reference runs from j through the touching stretch the
        prediction shows, and from the state reached the maps predict again. Robots
        with the same j and stretch are run together; each robot gets exactly the
        numbers it would get alone (every step is elementwise, and a matrix column
        depends on that robot's column only).
        """
        robots, legs = z.shape[1], z.shape[2]
        maps = self._linear_maps(n)
        Y = self._predict(z, maps)
        size = np.abs(Y[: 2 * n])  # |u_j| for j < n, then |ω_j| for 0 < j <= n
        servo = self.servo
        quiet_all = (
            size[:n].max() <= servo.torque_limit_nm and size[n:].max() <= servo.speed_limit_radps
        )
        limits = maps.limits
        if robots == 1 and not quiet_all:  # one robot, touching a limit
            over1 = (size.reshape(2 * n, -1).max(axis=1) > limits[:, 0]).tolist()
            j, run = _stretch([a or b for a, b in zip(over1[:n], over1[n:], strict=True)])
            return self._run_stretch(z, Y, j, run, n, iae)
        Y[-2:] = z[5:].reshape(2, -1, 3)  # the inputs after x_m: the state after the n periods
        out = Y[-7:].reshape(z.shape)
        if iae is not None:
            iae = iae.copy()  # the caller's array is not changed
            tick_iae = self._iae_of(Y[2 * n : 3 * n], z[5], robots, legs)
        if quiet_all:  # no joint of any robot touches a limit: the maps alone
            if iae is not None:
                iae += tick_iae
            return out, iae
        per_robot = size.reshape(2 * n, robots, -1).max(axis=2)  # (2n, R)
        over = per_robot > limits  # |u_j| over the torque limit, |ω_j| the speed's
        touched = over[:n] | over[n:]  # (n, R): period j touches a limit
        quiet = ~touched.any(axis=0)
        if iae is not None and quiet.any():
            iae[quiet] += tick_iae[quiet]
        groups: dict[tuple[int, int], list[int]] = {}
        for i in np.flatnonzero(~quiet).tolist():
            groups.setdefault(_stretch(touched[:, i].tolist()), []).append(i)
        cols = Y.reshape(len(Y), robots, legs, 3)
        for (j, run), members in groups.items():
            idx = np.array(members)
            ig = None if iae is None else iae[idx]
            zg, ig = self._run_stretch(
                z[:, idx], cols[:, idx].reshape(len(Y), -1, 3), j, run, n, ig
            )
            out[:, idx] = zg
            if iae is not None and ig is not None:
                iae[idx] = ig
        return out, iae

    def _run_stretch(
        self, z: FloatArray, Y: FloatArray, j: int, run: int, n: int, iae: FloatArray | None
    ) -> tuple[FloatArray, FloatArray | None]:
        """Robots ``z`` (7, G, J, 3) whose first touching period is ``j`` and whose
        touching stretch ends before ``run``: the maps' prediction ``Y`` (rows, G·J, 3)
        up to j, the reference through the stretch, then :meth:`_run_mapped` for the
        periods left of the n."""
        z = np.ascontiguousarray(z)  # (a robot subset from fancy indexing may not be)
        legs = z.shape[2]
        if j > 0:  # the maps up to period j: exact, no limit before it
            zt = z.reshape(7, -1, 3).transpose(2, 0, 1)
            if iae is not None:
                iae = iae + self._iae_of(Y[2 * n : 2 * n + j], z[5], z.shape[1], legs)
            zj = np.empty(z.shape)
            zj.reshape(7, -1, 3)[:5] = (self._linear_maps(n).state[j] @ zt).transpose(1, 2, 0)
            zj[5:] = z[5:]
            z = zj
        z, _, iae = self._reference(z, run - j, self._pid_for(z.shape[1:]), iae)
        if run < n:
            z, iae = self._run_mapped(z, n - run, iae)
        return z, iae

    def _iae_of(self, theta_k: FloatArray, r: FloatArray, robots: int, legs: int) -> FloatArray:
        """Σ_k |r − θ_k|·dt over the periods of ``theta_k`` (k, R·J, 3), as (R, J, 3)."""
        e = (np.abs(r.reshape(-1, 3) - theta_k) * self.servo_dt).sum(axis=0)  # (R·J, 3)
        return np.asarray(e.reshape(robots, legs, 3))


def advance_together(
    banks: Sequence[JointBank],
    targets: Sequence[ArrayLike],
    n: int,
    external_torques: Sequence[ArrayLike] | None = None,
) -> list[AdvanceResult]:
    """One gait tick of several banks stepped together: each gets its own :meth:`advance`.

    The banks' states are stacked into one ``(7, R, 6, 3)`` array and run by the mapped
    path at once (robot by robot where a limit is touched), so each bank's result
    equals, bit for bit, what ``bank.advance(target, n, external_torque)`` would give.
    Banks that cannot share one run (different gains, servo, period, shape or IAE
    tracking, or gains that are not per joint type) are advanced one by one.

    Parameters
    ----------
    banks : sequence of JointBank
    targets : sequence of array_like, rad
        One target per bank, broadcasting to its shape.
    n : int
        Servo periods (> 0).
    external_torques : sequence of array_like, N·m, optional
        One per bank (default 0).

    Examples
    --------
    >>> import numpy as np
    >>> a, b = JointBank(), JointBank()
    >>> ra, rb = advance_together([a, b], [np.full((6, 3), 0.1), np.zeros((6, 3))], 10)
    >>> bool(np.array_equal(ra.theta, JointBank().advance(np.full((6, 3), 0.1), 10).theta))
    True
    """
    loads: Sequence[ArrayLike] = (
        [0.0] * len(banks) if external_torques is None else external_torques
    )
    if not len(banks) == len(targets) == len(loads):
        raise InputError(
            f"advance_together: one target and one external torque per bank, got "
            f"{len(banks)} banks, {len(targets)} targets, {len(loads)} torques"
        )
    if not (isinstance(n, int | np.integer) and n > 0):
        raise InputError(f"advance_together: n must be a positive whole number, got {n!r}")
    if not banks:
        return []
    if not all(isinstance(b, JointBank) for b in banks):
        raise InputError("advance_together: every bank must be a JointBank")
    if len({id(b) for b in banks}) < len(banks):
        raise InputError(
            "advance_together: each bank at most once (one tick of a bank is one advance)"
        )
    first = banks[0]
    shareable = first._type_gains is not None and all(
        b.shape == first.shape
        and b.servo_dt == first.servo_dt
        and (b.gains is first.gains or b.gains == first.gains)
        and (b.servo is first.servo or b.servo == first.servo)
        and b.track_iae == first.track_iae
        for b in banks
    )
    if not shareable or len(banks) == 1:
        return [b.advance(t, n, e) for b, t, e in zip(banks, targets, loads, strict=True)]
    z = np.empty((7, len(banks), *first.shape))
    for i, (b, t, e) in enumerate(zip(banks, targets, loads, strict=True)):
        z[:5, i] = b._z[:5]
        z[5, i] = b._joint_array(t, "target", "advance")
        z[6, i] = b._joint_array(e, "external_torque", "advance")
    robots = first._robots(z[:, 0]).shape[1]  # robots per bank
    legs = z.shape[-2] if len(first.shape) >= 2 else 1
    iae0 = [b._iae for b in banks]
    iae = None
    if first.track_iae:
        iae = np.stack([np.asarray(a) for a in iae0]).reshape(-1, legs, 3)
    out, iae = first._run_mapped(np.ascontiguousarray(z.reshape(7, -1, legs, 3)), int(n), iae)
    out = out.reshape(z.shape)
    results = []
    for i, b in enumerate(banks):
        b._set_state(out[:, i])
        tick_iae = None
        if iae is not None:
            before = iae0[i]
            assert before is not None  # every bank keeps the IAE (checked above)
            b._iae = iae[i * robots : (i + 1) * robots].reshape(b.shape)
            tick_iae = b._iae - before
        results.append(AdvanceResult(out[0, i], out[1, i], tick_iae, True))
    return results
