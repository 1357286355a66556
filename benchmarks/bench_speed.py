"""Per-call cost of the numeric core for 1 to 256 robots, and the start-up (issue 12).

Prints, in µs of CPU time (the best of several repeats): one gait tick of PID + servo (``JointBank.advance``, 10 servo periods,
18 joints per robot, walking targets with the stance gravity load, which saturates the
femurs' torque in about half the ticks), ``robot_fk`` and ``robot_ik`` (and the new
``robot_ik_reach``) on ``(N, 6, 3)`` arrays for N = 1, 8, 64, 256; and the wall time of
``hexakit --version`` beside a bare ``python -c pass``. With ``--baseline DIR`` (a
checkout of another revision, e.g. ``main``) the same figures are measured for that code
in a subprocess of the same run (``PYTHONPATH=DIR``) and printed as a ratio. Run:

    .venv/bin/python benchmarks/bench_speed.py                          # this tree
    .venv/bin/python benchmarks/bench_speed.py --baseline ../main       # and main, ratio
    hyperfine -N --warmup 5 'python -c pass' 'hexakit --version'        # start-up alone

For today's code an N-robot bank ``JointBank(shape=(N, 6, 3))`` runs every servo period
step by step (its matrix path was for one robot only); N banks of one robot cost N times
the N = 1 figure. The numbers are noisy on a shared machine: the load average is printed.
Never part of the test run.
"""

from __future__ import annotations

import os
import resource

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path
from typing import Any

SIZES = (1, 8, 64, 256)
START_RUNS = 20
VERSION_CODE = "import sys; from hexakit.cli import main; sys.exit(main(['--version']))"


def _best(fn: Any, seconds: float = 0.25, repeat: int = 5) -> float:
    """Best CPU time of one call of ``fn``, seconds (timeit on the process's CPU clock,
    the minimum of ``repeat``: steadier than wall time on a shared machine)."""
    t0 = time.process_time()
    fn()
    once = max(time.process_time() - t0, 1e-6)
    number = max(1, int(seconds / repeat / once))
    return min(timeit.repeat(fn, number=number, repeat=repeat, timer=time.process_time)) / number


def measure_core() -> dict[str, Any]:
    """µs per call of PID/servo, FK and IK for the hexakit importable here."""
    import numpy as np

    from hexakit.control import JointBank, PIDGains, stance_load_torque
    from hexakit.control.tuning import walking_targets
    from hexakit.geometry import phantomx
    from hexakit.kinematics import body, neutral_feet, robot_fk, robot_ik

    robot = phantomx()
    q_walk, stance = walking_targets(robot, duration_s=2.0)  # 200 gait ticks
    load = stance_load_torque(q_walk, stance, robot, robot.body_mass_kg)
    rng = np.random.default_rng(0)
    out: dict[str, Any] = {"pid": {}, "fk": {}, "ik": {}, "ik_reach": {}}
    for n in SIZES:
        # N robots at different phases of the walk: (T, N, 6, 3), or (T, 6, 3) for one.
        idx = (np.arange(len(q_walk))[:, None] + 17 * np.arange(n)[None, :]) % len(q_walk)
        targets, loads = (q_walk, load) if n == 1 else (q_walk[idx], load[idx])
        bank = JointBank(PIDGains(), shape=targets.shape[1:])

        def walk(bank: Any = bank, targets: Any = targets, loads: Any = loads) -> None:
            bank.reset(targets[0])
            for r, e in zip(targets, loads, strict=True):
                bank.advance(r, 10, e)

        out["pid"][n] = _best(walk, seconds=1.0, repeat=3) / len(targets) * 1e6

        feet = neutral_feet(robot) + rng.uniform(-0.02, 0.02, (n, 6, 3))
        if n == 1:
            feet = feet[0]
        q = robot_ik(feet, robot)
        out["fk"][n] = _best(lambda q=q: robot_fk(q, robot)) * 1e6
        out["ik"][n] = _best(lambda f=feet: robot_ik(f, robot)) * 1e6
        reach = getattr(body, "robot_ik_reach", None)
        out["ik_reach"][n] = (
            None if reach is None else _best(lambda f=feet, g=reach: g(f, robot)) * 1e6
        )
    return out


def measure_startup(pythonpath: str | None) -> dict[str, float]:
    """Wall time (median and minimum, ms) and CPU time (median, ms, user + system of the
    child) of ``python -c pass`` and of ``hexakit --version``."""
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = pythonpath
    result = {}
    cwd = tempfile.gettempdir()  # `python -c` puts the working directory first on sys.path
    for name, code in (("python -c pass", "pass"), ("hexakit --version", VERSION_CODE)):
        wall, cpu = [], []
        for _ in range(START_RUNS + 2):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(
                [sys.executable, "-c", code], env=env, check=True, capture_output=True, cwd=cwd
            )
            wall.append(time.perf_counter() - t0)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        wall, cpu = sorted(wall[2:]), sorted(cpu[2:])  # the first two warm the file cache
        result[name] = statistics.median(wall) * 1e3
        result[name + " (min)"] = wall[0] * 1e3
        result[name + " (cpu)"] = statistics.median(cpu) * 1e3
    return result


def _baseline(path: Path) -> dict[str, Any]:
    """The same figures for the code in ``path``, measured in a subprocess."""
    env = dict(os.environ, PYTHONPATH=str(path))
    done = subprocess.run(
        [sys.executable, __file__, "--worker"], env=env, check=True, capture_output=True, text=True
    )
    data: dict[str, Any] = json.loads(done.stdout)
    data["startup"] = measure_startup(str(path))
    return data


def _fmt(v: float | None) -> str:
    return "    -" if v is None else f"{v:7.1f}"


def _ratio(old: float | None, new: float | None) -> str:
    return "" if old is None or new is None else f"{old / new:5.2f}x"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, help="a checkout to compare with (e.g. main)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(measure_core()))
        return
    import hexakit

    here = Path(hexakit.__file__).resolve().parent.parent
    base = _baseline(args.baseline.resolve()) if args.baseline else None
    new = measure_core()
    new["startup"] = measure_startup(None)
    cmd = "python benchmarks/bench_speed.py" + (
        f" --baseline {args.baseline}" if args.baseline else ""
    )
    print(f"# {cmd}   (this tree: {here}; load average {os.getloadavg()[0]:.2f})")
    cols = "baseline   this   speed-up" if base else "this"
    rows = (
        ("pid", "JointBank.advance, 10 servo periods, per gait tick"),
        ("fk", "robot_fk (N, 6, 3)"),
        ("ik", "robot_ik (N, 6, 3)"),
        ("ik_reach", "robot_ik_reach (N, 6, 3)"),
    )
    for key, title in rows:
        print(f"\n{title}: µs per call (and per robot)   [{cols}]")
        for n in SIZES:
            v = new[key][n]
            line = f"  N = {n:3d}: {_fmt(v)}  ({_fmt(None if v is None else v / n)} per robot)"
            if base is not None:
                b = base[key].get(str(n))
                line = (
                    f"  N = {n:3d}: {_fmt(b)} {_fmt(v)}  {_ratio(b, v)}"
                    f"   per robot {_fmt(None if b is None else b / n)} "
                    f"{_fmt(None if v is None else v / n)}"
                )
            print(line)
    print(
        f"\nstart-up, ms: wall median of {START_RUNS} (min), CPU median"
        f"   [`{sys.executable} -c ...`]"
    )
    for name in ("python -c pass", "hexakit --version"):
        s = new["startup"]
        line = (
            f"  {name:<18} {s[name]:6.1f} ({s[name + ' (min)']:5.1f}) cpu {s[name + ' (cpu)']:5.1f}"
        )
        if base is not None:
            b = base["startup"]
            line += (
                f"   baseline {b[name]:6.1f} ({b[name + ' (min)']:5.1f})"
                f" cpu {b[name + ' (cpu)']:5.1f}"
            )
        print(line)
    over = new["startup"]["hexakit --version"] - new["startup"]["python -c pass"]
    print(f"  hexakit --version over python -c pass: {over:.1f} ms (goal <= 50)")


if __name__ == "__main__":
    main()
