"""The joint servo: a geared DC motor with inertia, viscous friction, and torque and
speed limits, one per joint, integrated at a fixed servo rate.

The paper (§3.A) gives its joints one PID each but says nothing of what they drive; a
PID only means something against a plant. Each joint here obeys

    J · dω/dt = τ − b·ω + τ_ext,    |τ| ≤ τ_max,    |ω| ≤ ω_max,    dθ/dt = ω

with τ the motor torque the PID asks for (clipped to the stall torque), b lumping the
motor's back-EMF and the gearbox's friction, and τ_ext an external torque on the joint
(gravity through the legs, see :func:`stance_load_torque`). One step is semi-implicit
Euler: ω first, then θ with the new ω; it is stable for the stiff gains a servo uses.

Defaults: the Dynamixel AX-12A, the PhantomX's servo (ROBOTIS e-Manual, AX-12A):
stall torque 1.5 N·m and no-load speed 59 rpm = 6.18 rad/s at 12 V, gear ratio 254:1.
The damping b = τ_stall / ω_no-load = 0.243 N·m·s/rad is the DC motor's torque-speed
line (its back-EMF) seen as friction. The datasheet gives no inertia; J = 2e-3 kg·m² is
our estimate: a small coreless motor's rotor (about 2.5e-8 kg·m²) seen through the
254:1 gearbox (×254² ≈ 1.6e-3) plus a leg link (about 3e-4).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError
from hexakit.geometry import HexapodGeometry

FloatArray = NDArray[np.float64]

GRAVITY_MPS2 = 9.81


@dataclass(frozen=True)
class ServoModel:
    """One joint's actuator (SI units). Defaults: a Dynamixel AX-12A (module docstring).

    Attributes
    ----------
    inertia_kgm2 : float, kg·m²
        Rotor and gear inertia reflected to the joint, plus the link.
    damping_nms : float, N·m·s/rad
        Viscous friction b (back-EMF and gearbox).
    torque_limit_nm : float, N·m
        Largest torque the motor gives (stall torque).
    speed_limit_radps : float, rad/s
        Largest joint speed (no-load speed).
    """

    inertia_kgm2: float = 2.0e-3
    damping_nms: float = 1.5 / (59.0 * 2.0 * math.pi / 60.0)
    torque_limit_nm: float = 1.5
    speed_limit_radps: float = 59.0 * 2.0 * math.pi / 60.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.inertia_kgm2) and self.inertia_kgm2 > 0):
            raise InputError(
                f"ServoModel.inertia_kgm2 must be a positive number, got {self.inertia_kgm2!r}"
            )
        for name in ("torque_limit_nm", "speed_limit_radps"):
            v = getattr(self, name)
            if not v > 0:  # also refuses NaN; math.inf means "no limit"
                raise InputError(
                    f"ServoModel.{name} must be a positive number (inf for no limit), got {v!r}"
                )
        if not (math.isfinite(self.damping_nms) and self.damping_nms >= 0):
            raise InputError(
                f"ServoModel.damping_nms must be a non-negative number, got {self.damping_nms!r}"
            )

    @functools.cached_property
    def _constants(self) -> tuple[FloatArray, ...]:
        """-τ_max, τ_max, -ω_max, ω_max, b and J as 0-d arrays, for :meth:`step`: numpy
        combines an array with a 0-d array faster than with a Python float (the same
        numbers). The model is frozen, so they cannot drift from its fields."""
        values = (
            -self.torque_limit_nm,
            self.torque_limit_nm,
            -self.speed_limit_radps,
            self.speed_limit_radps,
            self.damping_nms,
            self.inertia_kgm2,
        )
        return tuple(np.array(float(v)) for v in values)

    def step(
        self,
        theta: FloatArray,
        omega: FloatArray,
        torque: FloatArray,
        external_torque: FloatArray | float,
        dt: float | FloatArray,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """One semi-implicit Euler step of every joint (arrays broadcast).

        Parameters
        ----------
        theta, omega : ndarray, rad and rad/s
            Joint angle and speed.
        torque : ndarray, N·m
            Commanded motor torque (clipped here to ±``torque_limit_nm``).
        external_torque : ndarray or float, N·m
            Torque on the joint from outside (gravity, contact).
        dt : float or 0-d ndarray, s
            (A 0-d array is faster: numpy multiplies by it faster than by a float.)

        Returns
        -------
        theta, omega, applied_torque : ndarrays
            rad, rad/s and N·m after the step.

        This is the one implementation of the servo equations:
        :class:`~hexakit.control.joints.JointBank` runs it, and builds its exact
        multi-period maps from it. It checks nothing (it runs inside the servo loop).
        """
        # np.minimum(np.maximum(...)) is np.clip without its per-call overhead.
        tau_low, tau_high, w_low, w_high, damping, inertia = self._constants
        tau = np.minimum(np.maximum(torque, tau_low), tau_high)
        accel = (tau - damping * omega + external_torque) / inertia
        omega = np.minimum(np.maximum(omega + accel * dt, w_low), w_high)
        return theta + omega * dt, omega, tau


def stance_load_torque(
    q: ArrayLike, stance: ArrayLike, geometry: HexapodGeometry, body_mass_kg: float
) -> FloatArray:
    """Joint torques from carrying the body: the optional gravity load on the joints.

    The body's weight m·g is shared equally by the stance feet; the ground pushes each
    stance foot up with f = (0, 0, m·g / n), and the leg's joints feel τ_ext = Jᵀ·f
    (Jacobian transpose; the leg frame's z is vertical for a level body). Swing legs
    carry only their own links, which this model neglects (about 0.1 kg per leg).

    Parameters
    ----------
    q : (..., 6, 3) array_like, rad
    stance : (..., 6) array_like of bool
    geometry : HexapodGeometry
    body_mass_kg : float, kg

    Returns
    -------
    (..., 6, 3) ndarray, N·m
        External torque on each joint (the motors must supply the opposite).
    """
    qa = np.asarray(q, dtype=np.float64)
    s = np.asarray(stance, dtype=bool)
    n = np.maximum(np.add.reduce(s, axis=-1, keepdims=True), 1)
    fz = s * (body_mass_kg * GRAVITY_MPS2 / n)  # (..., 6), newtons; 0 on a swing leg
    # Jᵀ·(0, 0, fz) needs only the Jacobian's z row, ∂z/∂q (see leg_jacobian):
    # (0, Lf cos θ2 + Lt cos(θ2 + θ3), Lt cos(θ2 + θ3)).
    lengths = geometry.link_lengths
    t2 = qa[..., 1]
    lt_c23 = lengths[:, 2] * np.cos(t2 + qa[..., 2])
    tau = np.zeros(qa.shape)
    np.multiply(fz, lengths[:, 1] * np.cos(t2) + lt_c23, out=tau[..., 1])
    np.multiply(fz, lt_c23, out=tau[..., 2])
    return tau
