"""Walking controllers: proximity readings → motion commands. Pure logic, no pymunk.

- :mod:`~hexakit.iwa.interface` -- :class:`Observation`, :class:`SensorInfo`,
  :class:`ModeEvent` and the :class:`Controller` protocol.
- :mod:`~hexakit.iwa.limits` -- the commands the gait carries out unscaled.
- :mod:`~hexakit.iwa.paper` -- the paper's Intelligent Walking Algorithm, rules R0-R4
  (``iwa-paper``).
- :mod:`~hexakit.iwa.algorithm` -- the extended IWA, the paper's rules plus switchable
  additions (``iwa``).
- :mod:`~hexakit.iwa.boundary` -- boundary following, shared by ``iwa`` and ``bug2``.
- :mod:`~hexakit.iwa.bug2` -- Bug2 (Lumelsky & Stepanov).
- :mod:`~hexakit.iwa.dwa` -- the dynamic window approach (Fox, Burgard & Thrun).
- :mod:`~hexakit.iwa.goal` -- the go-to-goal baseline (avoids nothing).
- :mod:`~hexakit.iwa.registry` -- every controller by name: the one place to add one.
"""

from hexakit.iwa.algorithm import IWA, IWAParams
from hexakit.iwa.bug2 import Bug2, Bug2Params
from hexakit.iwa.dwa import DWA, DWAParams
from hexakit.iwa.goal import FixedCommand, GoToGoal, goal_distance, heading_error
from hexakit.iwa.interface import (
    PAPER_SENSORS,
    Controller,
    ModeEvent,
    Observation,
    SensorInfo,
)
from hexakit.iwa.limits import GAIT_LIMITS, WALKING, CommandLimits, WalkingSpeeds
from hexakit.iwa.paper import MODES, IWAPaperParams, Mode, PaperIWA

__all__ = [
    "DWA",
    "GAIT_LIMITS",
    "IWA",
    "MODES",
    "PAPER_SENSORS",
    "WALKING",
    "Bug2",
    "Bug2Params",
    "CommandLimits",
    "Controller",
    "DWAParams",
    "FixedCommand",
    "GoToGoal",
    "IWAPaperParams",
    "IWAParams",
    "Mode",
    "ModeEvent",
    "Observation",
    "PaperIWA",
    "SensorInfo",
    "WalkingSpeeds",
    "goal_distance",
    "heading_error",
]
