"""Peak memory of a batch (issue 21: 256 runs × 150 s in ≤ 2 GB).

Runs ``hexakit.sim.run_batch`` on ``--runs`` runs (random fields and built-in scenes
mixed, as ``bench_batch.py`` makes them), each cut at ``--seconds`` simulated seconds by
the step cap (so every run lasts the whole time: the worst case), in a child process,
twice: for ``--seconds`` and for half of it. It reports each child's peak resident set
size (the kernel's ``ru_maxrss``), the memory per robot-tick from the difference of the
two, and what that gives for 256 runs of 150 s (the issue's case) without running it
(that would take half an hour of CPU here)::

    .venv/bin/python benchmarks/bench_batch_memory.py                  # about 3 minutes
    .venv/bin/python benchmarks/bench_batch_memory.py --runs 256 --seconds 150   # the case itself

Never part of the test run.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def child(runs: int, seconds: float) -> None:
    """Run the batch; print its ticks and this process's peak RSS (bytes) as JSON."""
    sys.path.insert(0, str(HERE))
    from bench_batch import scenes

    from hexakit.sim import SimConfig, run_batch

    config = SimConfig(max_steps=round(seconds / SimConfig().gait_dt_s))
    logs = run_batch(scenes(runs), config=config)
    ticks = sum(len(log.t) for log in logs)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # KiB on Linux
    print(json.dumps({"ticks": ticks, "peak_bytes": peak}))


def measure(runs: int, seconds: float) -> dict[str, float]:
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    cmd = [sys.executable, __file__, "--child", "--runs", str(runs), "--seconds", str(seconds)]
    done = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=64, help="runs in the batch")
    ap.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per run")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.runs, args.seconds)
        return
    half = measure(args.runs, args.seconds / 2)
    full = measure(args.runs, args.seconds)
    per_tick = (full["peak_bytes"] - half["peak_bytes"]) / (full["ticks"] - half["ticks"])
    fixed = full["peak_bytes"] - per_tick * full["ticks"]
    case = fixed * 256 / args.runs + per_tick * 256 * 15_000
    mib = 1024**2
    print(f"{args.runs} runs × {args.seconds / 2:g} s: peak {half['peak_bytes'] / mib:.0f} MiB")
    print(f"{args.runs} runs × {args.seconds:g} s: peak {full['peak_bytes'] / mib:.0f} MiB")
    print(f"per robot-tick: {per_tick:.0f} bytes; the rest: {fixed / mib:.0f} MiB")
    print(
        f"256 runs × 150 s (15,000 ticks each), from these: about {case / 1024**3:.2f} GiB "
        "(goal ≤ 2 GB)"
    )


if __name__ == "__main__":
    main()
