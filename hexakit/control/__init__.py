"""Joint control: one PID per joint (paper §3.A) on a simulated servo, and the IAE.

- :mod:`~hexakit.control.servo` -- the AX-12A servo model and the stance gravity load.
- :mod:`~hexakit.control.pid` -- the vectorised PID with anti-windup and filtered D.
- :mod:`~hexakit.control.joints` -- PID + servo for 18 joints at the servo rate; IAE.
- :mod:`~hexakit.control.tuning` -- gains by minimising the IAE (Eq. 11), per joint or per type.
- :mod:`~hexakit.control.genetic` -- the genetic algorithm the tuner offers beside scipy's.
"""

from hexakit.control.joints import (
    AdvanceResult,
    JointBank,
    advance_together,
    integral_absolute_error,
)
from hexakit.control.pid import PID, PIDGains
from hexakit.control.servo import ServoModel, stance_load_torque

__all__ = [
    "PID",
    "AdvanceResult",
    "JointBank",
    "PIDGains",
    "ServoModel",
    "advance_together",
    "integral_absolute_error",
    "stance_load_torque",
]
