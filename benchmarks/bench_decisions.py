"""The controllers' decisions, replayed: µs per ``decide`` on the observations of a run.

For each registered controller (or those named), one run of the scene (``multi`` by
default, up to ``--duration`` simulated seconds) records every observation the loop
gives it; a fresh controller then decides on them again, best of ``--repeat`` passes
(CPU time), and must give the same commands (checked). Inside the loop a decision costs
more than in the replay (colder caches): ``bench_sim.py --stages`` gives that figure for
the scene's own controller. Run:

    .venv/bin/python benchmarks/bench_decisions.py
    .venv/bin/python benchmarks/bench_decisions.py --controllers iwa,dwa --scenario confined
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import time
from typing import Any


def recorded(scenario_name: str, controller: str, duration_s: float) -> list[Any]:
    """The observations ``controller`` gets in a run of ``scenario_name``."""
    from hexakit.sim import SimConfig, Simulation, controller_for
    from hexakit.world import load_scenario

    scenario = load_scenario(scenario_name)
    brain = controller_for(scenario, controller)
    seen: list[Any] = []
    decide = brain.decide

    def recording(observation: Any) -> Any:
        seen.append(observation)
        return decide(observation)

    brain.decide = recording  # type: ignore[method-assign]
    sim = Simulation(scenario, brain, SimConfig())
    sim.run(duration_s=min(duration_s, scenario.duration_s))
    return seen


def replay(scenario_name: str, controller: str, seen: list[Any], repeat: int) -> float:
    """µs per decision of a fresh ``controller`` on ``seen``, best of ``repeat``."""
    from hexakit.sim import controller_for
    from hexakit.world import load_scenario

    brain = controller_for(load_scenario(scenario_name), controller)
    brain.reset()
    first = [brain.decide(o) for o in seen]
    best = float("inf")
    for _ in range(repeat):
        brain.reset()
        t0 = time.process_time()
        for o in seen:
            brain.decide(o)
        best = min(best, time.process_time() - t0)
    brain.reset()
    if [brain.decide(o) for o in seen] != first:
        raise SystemExit(f"{controller}: the replay's commands differ from the first pass")
    return 1e6 * best / len(seen)


def main() -> None:
    from hexakit.iwa.registry import controller_names

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="multi")
    parser.add_argument("--controllers", default=",".join(controller_names()))
    parser.add_argument("--duration", type=float, default=60.0, help="simulated s per run")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    for name in args.controllers.split(","):
        seen = recorded(args.scenario, name, args.duration)
        us = replay(args.scenario, name, seen, args.repeat)
        print(f"{name:<12} {len(seen):5d} decisions on {args.scenario}: {us:8.1f} µs each")


if __name__ == "__main__":
    main()
