"""The gait's parameters: :class:`GaitConfig`, the one home of their defaults (SI, rad)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from hexakit.gait.tables import TRIPOD, GaitError, GaitTable

__all__ = ["GaitConfig"]


@dataclass(frozen=True)
class GaitConfig:
    """Parameters of the gait generator (SI units, radians).

    Attributes
    ----------
    table : GaitTable
        Phase offsets and duty factor; the paper's :data:`~hexakit.gait.tables.TRIPOD`.
    cycle_time_s : float, s
        Duration of one gait cycle (every leg steps once). Stance lasts duty × cycle.
    step_height_m : float, m
        Height of the swing foot's apex above the ground.
    max_swing_speed_mps : float, m/s
        Cap on a swing foot's horizontal speed relative to the body.
    max_linear_accel_mps2 : float, m/s²
        Slew limit on vx and vy.
    max_angular_accel_radps2 : float, rad/s²
        Slew limit on wz.
    max_height_rate_mps : float, m/s
        Slew limit on the body height offset.
    max_attitude_rate_radps : float, rad/s
        Slew limit on the roll, pitch and yaw offsets.
    reach_margin : float, fraction
        Feet are kept this fraction of (Lf + Lt) inside the reach band, away from the
        straight-leg and folded-leg singular poses.
    limit_margin_rad : float, rad
        Feet are kept this far inside every joint limit.
    touchdown_speed_mps : float, m/s
        How fast a foot still in the air at the end of its swing goes down to the ground
        (a hollow). Slow enough to land softly, fast enough to reach a 2 cm hollow in a
        fifth of a stance.
    max_level_rad : float, rad
        The most the body rolls or pitches to follow the ground (15°: a 10° ramp is
        followed in full; on steeper ground the legs take up the rest).
    com_body_m : (x, y, z), metres, body frame
        The centre of mass (the PhantomX's is at the body centre, to a centimetre). The
        stability margin of a pose is measured about its projection along gravity.
    """

    table: GaitTable = TRIPOD
    cycle_time_s: float = 1.0
    step_height_m: float = 0.03
    max_swing_speed_mps: float = 0.8
    max_linear_accel_mps2: float = 1.0
    max_angular_accel_radps2: float = 4.0
    max_height_rate_mps: float = 0.05
    max_attitude_rate_radps: float = 0.5
    reach_margin: float = 0.05
    limit_margin_rad: float = math.radians(3.0)
    touchdown_speed_mps: float = 0.1
    max_level_rad: float = math.radians(15.0)
    com_body_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.table, GaitTable):
            raise GaitError(
                f"GaitConfig.table must be a GaitTable, got {type(self.table).__name__}"
            )
        positive = (
            "cycle_time_s",
            "step_height_m",
            "max_swing_speed_mps",
            "max_linear_accel_mps2",
            "max_angular_accel_radps2",
            "max_height_rate_mps",
            "max_attitude_rate_radps",
            "touchdown_speed_mps",
        )
        for name in positive:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise GaitError(f"GaitConfig.{name} must be a positive number, got {v!r}")
        for name, hi in (("reach_margin", 0.5), ("limit_margin_rad", 0.5), ("max_level_rad", 0.7)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v < hi):
                raise GaitError(f"GaitConfig.{name} must be in [0, {hi}), got {v!r}")
        com = self.com_body_m
        if not (
            isinstance(com, tuple)
            and len(com) == 3
            and all(isinstance(v, int | float) and math.isfinite(v) and abs(v) < 1 for v in com)
        ):
            raise GaitError(
                f"GaitConfig.com_body_m must be (x, y, z) in metres, each within 1 m, got {com!r}"
            )

    @property
    def stance_time_s(self) -> float:
        """Time each foot spends on the ground per cycle, s."""
        return self.table.duty * self.cycle_time_s

    @property
    def swing_time_s(self) -> float:
        """Time each foot spends in the air per cycle, s."""
        return (1.0 - self.table.duty) * self.cycle_time_s
