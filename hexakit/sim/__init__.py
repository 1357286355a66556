"""The simulator: a scenario, a robot and a controller, stepped at fixed rates.

=================  ============================================================
module             what it holds
=================  ============================================================
``config``         :class:`SimConfig`: every rate of the loop and its step cap
``assembly``       :func:`load` a scenario, :func:`controller_for` its controller
``loop``           :class:`Simulation`, the closed loop of one robot; :class:`Tick`
``batch``          :func:`run_batch`: many runs stepped together
``replay``         :func:`replay`: a run made again from its log
=================  ============================================================

The log of a run is a :class:`~hexakit.simlog.SimLog` (:mod:`hexakit.simlog`, with the
columns the loop fills).
"""

from hexakit.kinematics.body import body_band
from hexakit.kinematics.odometry import fit_rigid_2d
from hexakit.sim.assembly import controller_for, load
from hexakit.sim.batch import ControllerChoice, run_batch
from hexakit.sim.config import SimConfig
from hexakit.sim.loop import Simulation, Tick
from hexakit.sim.replay import replay
from hexakit.simlog import BLOCK_TICKS as BLOCK_TICKS
from hexakit.simlog import MAX_RESERVED_TICKS as MAX_RESERVED_TICKS
from hexakit.simlog import SimLog, metrics, save_outputs

__all__ = [
    "ControllerChoice",
    "SimConfig",
    "SimLog",
    "Simulation",
    "Tick",
    "body_band",
    "controller_for",
    "fit_rigid_2d",
    "load",
    "metrics",
    "replay",
    "run_batch",
    "save_outputs",
]
