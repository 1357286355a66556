"""Many robots stepped together: ``hexakit.sim.run_batch`` per robot (issues 12 and 21).

For each N, a batch of N runs (random fields of the arena's generator and the built-in
scenes, mixed, each with its own controller) is stepped for ``--seconds`` simulated
seconds each, and the CPU time per robot-tick and the real-time factor per robot are
printed beside the goal of issue 21 (≥ 150× per robot at N = 16, ≥ 500× at N = 256),
beside the same runs one after another with :meth:`Simulation.run`, and, with
``--baseline DIR`` (a checkout of other code, e.g. the code before issue 21), beside the
same batch run by that code in a subprocess of the same run, interleaved (the machine
drifts ±25% over minutes). Run:

    .venv/bin/python benchmarks/bench_batch.py                       # N = 1, 16, 64, 256
    .venv/bin/python benchmarks/bench_batch.py --sizes 16,256 --baseline ../old-checkout
    .venv/bin/python benchmarks/bench_batch.py --sizes 8 --seconds 1 # a quick look

Never part of the test run. CPU time (``time.process_time``) is steadier than wall time
on a shared machine; the load average is printed.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import subprocess
import sys
import time

GOALS = {16: 150.0, 256: 500.0}  # issue 21: real time per robot at N robots


def scenes(n: int) -> list:  # type: ignore[type-arg]
    """N scenes: random fields (seeds 0, 1, …) and the built-in scenes, in turn."""
    from hexakit.sim import load
    from hexakit.world.fields import random_field
    from hexakit.world.scenario import BUILTIN_SCENARIOS

    builtin = [load(name) for name in BUILTIN_SCENARIOS]
    return [
        random_field(i // 2) if i % 2 == 0 else builtin[(i // 2) % len(builtin)] for i in range(n)
    ]


def measure(n: int, seconds: float, alone: bool) -> dict[str, float]:
    """CPU µs per robot-tick of a batch of ``n`` (and of the same runs one by one)."""
    from hexakit.sim import SimConfig, Simulation, run_batch

    config = SimConfig(max_steps=round(seconds / SimConfig().gait_dt_s))
    batch = scenes(n)
    for sc in batch[: min(n, 22)]:  # warm up imports and caches
        Simulation(sc, config=SimConfig(max_steps=5)).run()
    t0 = time.process_time()
    logs = run_batch(batch, config=config)
    cpu = time.process_time() - t0
    ticks = sum(len(log.t) for log in logs)
    out = {"batch_us": 1e6 * cpu / ticks}
    if alone:
        few = batch[: min(n, 8)]
        t0 = time.process_time()
        one = [Simulation(sc, config=config).run() for sc in few]
        out["alone_us"] = 1e6 * (time.process_time() - t0) / sum(len(log.t) for log in one)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1,16,64,256", help="comma-separated N")
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated s per run")
    parser.add_argument("--baseline", help="a checkout of other code to measure beside")
    parser.add_argument("--worker", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker is not None:
        print(json.dumps(measure(args.worker, args.seconds, alone=False)))
        return
    sizes = [int(v) for v in args.sizes.split(",")]
    from hexakit.sim import SimConfig

    dt = SimConfig().gait_dt_s  # the gait tick, s
    print(f"load average {os.getloadavg()[0]:.2f}; {args.seconds:g} simulated s per run")
    print("    N   µs/robot-tick   × real time/robot   goal    alone (≤ 8 runs)   baseline")
    for n in sizes:
        now = measure(n, args.seconds, alone=True)
        base = ""
        if args.baseline:
            env = dict(os.environ, PYTHONPATH=args.baseline)
            cmd = [sys.executable, __file__, "--worker", str(n), "--seconds", str(args.seconds)]
            done = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
            old = json.loads(done.stdout)
            base = (
                f"{old['batch_us']:.0f} µs = {dt / (1e-6 * old['batch_us']):.1f}×; "
                f"this code {old['batch_us'] / now['batch_us']:.2f}× as fast"
            )
        factor = dt / (1e-6 * now["batch_us"])
        goal = GOALS.get(n)
        mark = "" if goal is None else (f"≥{goal:.0f}× " + ("met" if factor >= goal else "NOT met"))
        print(
            f"{n:5d}   {now['batch_us']:13.0f}   {factor:17.1f}×   {mark:<12}"
            f"{dt / (1e-6 * now['alone_us']):8.1f}×          {base}"
        )


if __name__ == "__main__":
    main()
