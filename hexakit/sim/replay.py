"""A run made again from its log: :func:`replay`."""

from __future__ import annotations

from hexakit.errors import HexakitError, InputError
from hexakit.iwa.registry import make_controller
from hexakit.sim.config import SimConfig
from hexakit.sim.loop import Simulation, gains_from_dict
from hexakit.simlog import SimLog
from hexakit.world import parse_scenario
from hexakit.world.world import robot_radius

__all__ = ["replay"]


def replay(log: SimLog, source: str = "the log") -> Simulation:
    """A simulation set up exactly as ``log``'s run was (not yet run).

    The scenario is re-read from the text the log carries, the controller is made again
    from its name and parameters, and the seed, :class:`SimConfig`, geometry, gains and
    duration override come from :attr:`SimLog.meta`. Running it gives the same log, wall
    time aside. A run that was interrupted is replayed to the tick it stopped at
    (:attr:`Simulation.stop_after_ticks`). Anything in the record that does not make a
    valid run (a log edited by hand) raises :class:`InputError` naming ``source``.
    """
    m = log.meta
    need = ("controller", "config", "geometry", "gains")
    missing = [k for k in need if k not in m]
    if missing:
        raise InputError(f"{source}: the log does not say how it was made (no {missing[0]!r})")
    try:
        geometry = log.geometry
        origin = str(m.get("scenario_source", source))  # the run's own name for its scene
        scenario = parse_scenario(log.scenario_text, origin, robot_radius(geometry))
        ctrl = m["controller"]
        controller = make_controller(ctrl["name"], ctrl.get("params", {}), source)
        config = SimConfig(**m["config"])
        gains = gains_from_dict(m["gains"])
        sim = Simulation(scenario, controller, config, geometry, gains)
        if m.get("duration_override_s") is not None:
            sim.set_duration(m["duration_override_s"])
    except HexakitError as exc:
        raise InputError(f"{source}: the log's record does not make a run: {exc}") from None
    except (TypeError, KeyError, ValueError, AttributeError, IndexError) as exc:
        raise InputError(
            f"{source}: the log's record of how it was made is malformed "
            f"({type(exc).__name__}: {exc})"
        ) from None
    if log.stop_reason == "interrupted":
        sim.stop_after_ticks = len(log.t)
    return sim
