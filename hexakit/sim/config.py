"""The loop's rates and caps: :class:`SimConfig`, the one home of their defaults.

Every rate of the closed loop is fixed (pymunk wants a fixed time step) and set here:
the servo (PID) period, the gait period (gait, IK, contact, odometry and world step),
and the sensor period (sensors and controller). Times are seconds.
"""

from __future__ import annotations

from dataclasses import dataclass

from hexakit.errors import InputError

__all__ = ["SimConfig"]


_RATE_BOUNDS_S = {"gait_dt_s": (1e-4, 0.1), "servo_dt_s": (1e-5, 0.1), "sensor_dt_s": (1e-4, 1.0)}
"""The periods a :class:`SimConfig` accepts (s): from 10 kHz (100 kHz for the servo) down
to 10 Hz (1 Hz for the sensors)."""


@dataclass(frozen=True)
class SimConfig:
    """Every rate of the loop, and its bounds.

    Attributes
    ----------
    gait_dt_s : float, s
        Period of the gait, IK, odometry and world step (100 Hz).
    servo_dt_s : float, s
        Period of the PID and servo (1 kHz); ``gait_dt_s`` is a whole multiple of it.
    sensor_dt_s : float, s
        Period of the sensors and the controller (20 Hz); a whole multiple of ``gait_dt_s``.
    world_substeps : int
        pymunk steps per gait tick (pymunk wants a fixed step; more is stiffer contact).
    gravity_load : bool
        Load the stance legs' joints with the body's weight (τ = Jᵀ·f).
    max_steps : int or None
        A cap on gait ticks per run; None (the default) runs to the scenario's duration.
        A run the cap cuts short says so: its log's ``stop_reason`` is ``"max_steps"``.
    map_snapshot_s : float, s
        How often the map of a controller that builds one (it has ``map_snapshot(t_s)``,
        e.g. the navigator) is kept in the log (:attr:`SimLog.maps`); and at the end.
    seed : int
        Seed (>= 0) of the run's random generator. It draws the sensor noise
        (``[sensors] noise_std_m``), and nothing else: in a scene without noise (the
        built-in ones) every seed gives the same run.
    """

    gait_dt_s: float = 0.01
    servo_dt_s: float = 0.001
    sensor_dt_s: float = 0.05
    world_substeps: int = 1
    gravity_load: bool = True
    max_steps: int | None = None
    seed: int = 0
    map_snapshot_s: float = 5.0

    def __post_init__(self) -> None:
        for name in ("gait_dt_s", "servo_dt_s", "sensor_dt_s"):
            v = getattr(self, name)
            lo, hi = _RATE_BOUNDS_S[name]
            if isinstance(v, bool) or not isinstance(v, int | float) or not lo <= v <= hi:
                raise InputError(
                    f"SimConfig.{name} must be a time from {lo:g} s to {hi:g} s, got {v!r}"
                )
        for small, big in (("servo_dt_s", "gait_dt_s"), ("gait_dt_s", "sensor_dt_s")):
            ratio = getattr(self, big) / getattr(self, small)
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InputError(
                    f"SimConfig.{big} ({getattr(self, big)} s) must be a whole multiple of "
                    f"{small} ({getattr(self, small)} s)"
                )
        for name, top in (("world_substeps", 100), ("max_steps", 10**9)):
            v = getattr(self, name)
            if v is None and name == "max_steps":
                continue
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= top:
                raise InputError(f"SimConfig.{name} must be a whole number from 1 to {top}")
        if not (
            isinstance(self.map_snapshot_s, int | float) and 0.05 <= self.map_snapshot_s <= 86400
        ):
            raise InputError(
                "SimConfig.map_snapshot_s must be from 0.05 s to 86400 s, "
                f"got {self.map_snapshot_s!r}"
            )
        if not isinstance(self.gravity_load, bool):
            raise InputError(
                f"SimConfig.gravity_load must be true or false, got {self.gravity_load!r}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"SimConfig.seed must be a whole number >= 0, got {self.seed!r}")

    @property
    def servo_substeps(self) -> int:
        """Servo periods per gait tick."""
        return round(self.gait_dt_s / self.servo_dt_s)

    @property
    def sensor_every(self) -> int:
        """Gait ticks per sensor (and controller) period."""
        return round(self.sensor_dt_s / self.gait_dt_s)
