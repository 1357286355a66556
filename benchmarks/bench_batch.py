"""Many robots stepped together: ``hexakit.sim.run_batch`` at N = 1, 8, 64, 256 (issue 12).

For each N, N runs (the built-in scenes in turn, each with its own controller) are
stepped together for ``--seconds`` simulated seconds each, and the CPU time per
robot-tick and the real-time factor per robot are printed, beside the same runs one after another with :meth:`Simulation.run` (at N = 8:
the per-robot cost alone). The goal of issue 12 is ≥ 500× real time per robot at N = 256
on one core. Run:

    .venv/bin/python benchmarks/bench_batch.py                 # N = 1, 8, 64, 256
    .venv/bin/python benchmarks/bench_batch.py --sizes 1,8 --seconds 1

Never part of the test run. CPU time (``time.process_time``) is steadier than wall time
on a shared machine; the load average is printed.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import time


def main() -> None:
    from hexakit.sim import SimConfig, Simulation, load, run_batch
    from hexakit.world.scenario import BUILTIN_SCENARIOS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1,8,64,256", help="comma-separated N")
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated s per run")
    args = parser.parse_args()
    sizes = [int(v) for v in args.sizes.split(",")]
    config = SimConfig(max_steps=round(args.seconds / SimConfig().gait_dt_s))
    scenes = [load(name) for name in BUILTIN_SCENARIOS]
    print(f"load average {os.getloadavg()[0]:.2f}; {args.seconds:g} simulated s per run")

    for sc in scenes:  # warm up: imports, caches and the gait's kept answers of each scene
        Simulation(sc, config=config).run()
    t0 = time.process_time()
    alone = [Simulation(scenes[i % len(scenes)], config=config).run() for i in range(8)]
    per_tick_alone = (time.process_time() - t0) / sum(len(log.t) for log in alone)
    print(
        f"alone (Simulation.run, 8 runs one after another): {1e6 * per_tick_alone:7.0f} µs "
        f"per robot-tick, {config.gait_dt_s / per_tick_alone:6.1f}x real time per robot"
    )
    print("    N   µs per robot-tick   real time per robot   vs alone")
    for n in sizes:
        batch = [scenes[i % len(scenes)] for i in range(n)]
        t0 = time.process_time()
        logs = run_batch(batch, config=config)
        cpu = time.process_time() - t0
        ticks = sum(len(log.t) for log in logs)
        per = cpu / ticks
        print(
            f"{n:5d}   {1e6 * per:17.0f}   {config.gait_dt_s / per:18.1f}x   "
            f"{per_tick_alone / per:7.2f}x"
        )


if __name__ == "__main__":
    main()
