"""Speed of the kinematics: leg FK and IK on 1,000,000 poses, whole-robot IK for one pose,
and the calls of one control tick at the loop's own shapes.

Goals (issue 2): leg_fk and leg_ik >= 10 million leg poses per second on one core, and
one whole-robot IK (6, 3) <= 50 µs. Run:

    .venv/bin/python benchmarks/bench_kinematics.py

Issue 12 (speed of one robot): the kinematics and gait calls of one tick, CPU time
(``time.process_time``, best of repeats) per call at the shapes the loop uses, and the
same calls for N robots at once (per robot); ``--compare DIR`` runs the same figures
with another checkout's ``hexakit`` (e.g. today's main) in a child process and prints
the ratios, measured in one session:

    .venv/bin/python benchmarks/bench_kinematics.py --loop
    .venv/bin/python benchmarks/bench_kinematics.py --loop --compare /path/to/main --rounds 3
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import math
import subprocess
import sys
import time
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np

from hexakit.geometry import phantomx
from hexakit.kinematics import (
    body_to_world,
    leg_fk,
    leg_ik,
    neutral_feet,
    robot_ik,
    sample_workspace,
)


def best_of(fn: Callable[[], object], repeat: int) -> float:
    """Best wall time of ``repeat`` calls, seconds."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bare_numpy_fk(q: np.ndarray, lc: float, lf: float, lt: float) -> np.ndarray:
    """The same FK formulas in plain numpy, no checks: the yardstick."""
    r = lc + lf * np.cos(q[:, 1]) + lt * np.cos(q[:, 1] + q[:, 2])
    z = lf * np.sin(q[:, 1]) + lt * np.sin(q[:, 1] + q[:, 2])
    return np.stack([np.cos(q[:, 0]) * r, np.sin(q[:, 0]) * r, z], axis=-1)


def cpu_per_call(fn: Callable[[], object], number: int, repeat: int) -> float:
    """Best CPU time (``time.process_time``) per call over ``repeat`` runs of ``number``, s."""
    times = timeit.repeat(fn, timer=time.process_time, number=number, repeat=repeat)
    return min(times) / number


def loop_figures(repeat: int) -> dict[str, float]:
    """µs per call of the kinematics and gait calls of one control tick (``multi``'s shapes),
    and per robot for N robots in one call. Only the API that today's main has too."""
    from hexakit.gait import GaitGenerator, MotionCommand
    from hexakit.kinematics.body import robot_fk, robot_ik_reach, robot_points
    from hexakit.kinematics.contact import CONTACT_TOLERANCE_M, rest_on_ground_unchecked
    from hexakit.kinematics.odometry import fit_rigid_2d
    from hexakit.kinematics.support import stability_margin

    robot = phantomx()
    rng = np.random.default_rng(0)
    feet0 = neutral_feet(robot)
    q = robot_ik(feet0 + rng.normal(0.0, 0.004, (6, 3)), robot)
    feet = robot_fk(q, robot)
    feet[1::2, 2] += 0.01  # a tripod in swing
    pose = np.array([0.3, -0.2, 0.1])
    roll, pitch, com = np.array(0.001), np.array(-0.002), np.zeros(3)

    def ground(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return 0.0 * x

    stance = np.array([True, False, True, False, True, False])
    margin_m = 0.05 * np.array([leg.femur + leg.tibia for leg in robot.legs])
    limit_rad = math.radians(3.0)
    before, after = feet0[stance, :2], feet0[stance, :2] + 1e-4
    out: dict[str, float] = {}

    def per_call(name: str, fn: Callable[[], object], number: int, robots: int = 1) -> None:
        out[name] = 1e6 * cpu_per_call(fn, number, repeat) / robots

    per_call("robot_fk (6, 3)", lambda: robot_fk(q, robot), 2000)
    per_call("robot_points (6, 3)", lambda: robot_points(q, robot), 2000)
    per_call(
        "robot_ik_reach (6, 3), margins + limits",
        lambda: robot_ik_reach(
            feet0,
            robot,
            reach_margin_m=margin_m,
            check_limits=True,
            limit_margin_rad=limit_rad,
        ),
        2000,
    )
    per_call(
        "robot_ik_reach (16, 6, 3), the stroke check",
        lambda: robot_ik_reach(
            np.broadcast_to(feet0, (16, 6, 3)),
            robot,
            reach_margin_m=margin_m,
            check_limits=True,
            limit_margin_rad=limit_rad,
        ),
        1000,
    )
    per_call(
        "contact rest_on_ground_unchecked (6, 3), flat",
        lambda: rest_on_ground_unchecked(
            feet, pose, ground, roll, pitch, com, CONTACT_TOLERANCE_M, False
        ),
        500,
    )
    per_call("stability_margin (6, 3)", lambda: stability_margin(feet, stance, [0.0, 0.0]), 1000)
    per_call("fit_rigid_2d (3 feet)", lambda: fit_rigid_2d(before, after), 2000)

    def walk(ticks: int) -> None:
        gait = GaitGenerator(robot)
        commands = [MotionCommand(vx=0.08), MotionCommand(vx=0.06, wz=0.3)]
        for k in range(ticks):
            gait.step(0.01, commands[(k // 50) % 2])

    per_call("GaitGenerator.step, flat (per tick, 2 commands)", lambda: walk(400), 1, 400)

    for n in (1, 8, 64, 256):
        qn = np.broadcast_to(q, (n, 6, 3)).copy()
        fn = np.broadcast_to(feet, (n, 6, 3)).copy()
        pn = np.broadcast_to(pose, (n, 3)).copy()
        rn, tn = np.full(n, 0.001), np.full(n, -0.002)
        per_call(f"N = {n:3d}: robot_fk per robot", lambda qn=qn: robot_fk(qn, robot), 200, n)
        per_call(
            f"N = {n:3d}: contact rest_on_ground_unchecked per robot",
            lambda fn=fn, pn=pn, rn=rn, tn=tn: rest_on_ground_unchecked(
                fn, pn, ground, rn, tn, com, CONTACT_TOLERANCE_M, False
            ),
            max(20, 400 // n),
            n,
        )
    return out


def _figures_in_child(checkout: str | None, repeat: int) -> dict[str, float]:
    """:func:`loop_figures` in a fresh process, with ``checkout``'s hexakit first on the path."""
    here = str(Path(__file__).resolve().parent)
    code = (
        "import json, sys; sys.path.insert(0, sys.argv[1]);"
        "sys.argv[2] and sys.path.insert(0, sys.argv[2]);"
        "import bench_kinematics as b; print(json.dumps(b.loop_figures(int(sys.argv[3]))))"
    )
    res = subprocess.run(
        [sys.executable, "-c", code, here, checkout or "", str(repeat)],
        capture_output=True,
        text=True,
        check=True,
    )
    figures: dict[str, float] = json.loads(res.stdout.strip().splitlines()[-1])
    return figures


def loop_main(repeat: int, compare: str | None, rounds: int) -> None:
    """Print :func:`loop_figures`; with ``compare``, the same from that checkout, the two
    measured in alternating child processes (``rounds`` each, the best of all kept), so that
    a busy machine slows both alike."""
    if compare is None:
        mine, other = loop_figures(repeat), {}
    else:
        mine, other = {}, {}
        for _ in range(rounds):
            for best, checkout in ((mine, None), (other, compare)):
                for name, t in _figures_in_child(checkout, repeat).items():
                    best[name] = min(t, best.get(name, math.inf))
    print(f"CPU µs per call (process_time, best of {repeat}); numpy {np.__version__}")
    head = f"{'call':52s} {'this':>9s}"
    print(head + (f" {'compare':>9s} {'ratio':>6s}" if other else ""))
    for name, t in mine.items():
        line = f"{name:52s} {t:9.1f}"
        if name in other:
            line += f" {other[name]:9.1f} {t / other[name]:6.2f}"
        print(line)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="leg poses per call")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument(
        "--loop", action="store_true", help="only the calls of one control tick (issue 12)"
    )
    parser.add_argument(
        "--compare", metavar="DIR", help="with --loop: also time the hexakit found in DIR"
    )
    parser.add_argument(
        "--rounds", type=int, default=3, help="with --compare: alternating runs of each"
    )
    args = parser.parse_args()
    if args.loop:
        loop_main(args.repeat, args.compare, args.rounds)
        return

    robot = phantomx()
    leg = robot.legs[0]
    q, p = sample_workspace(leg, int(args.n * 1.4), np.random.default_rng(0))
    q, p = q[: args.n], p[: args.n]
    n = len(q)

    t_fk = best_of(lambda: leg_fk(q, leg), args.repeat)
    t_ik = best_of(lambda: leg_ik(p, leg), args.repeat)
    t_bare = best_of(lambda: bare_numpy_fk(q, *leg.lengths), args.repeat)

    stand = np.array([0.0, 0.0, robot.standing_height, 0.0, 0.0, 0.0])
    feet_world = body_to_world(neutral_feet(robot), stand)
    pose = stand + [0.01, -0.01, 0.005, 0.05, -0.04, 0.1]
    feet_body = neutral_feet(robot)
    number = 5000
    t_robot_world = (
        min(
            timeit.repeat(
                lambda: robot_ik(feet_world, robot, pose), number=number, repeat=args.repeat
            )
        )
        / number
    )
    t_robot_body = (
        min(timeit.repeat(lambda: robot_ik(feet_body, robot), number=number, repeat=args.repeat))
        / number
    )

    print(f"poses per call: {n:,}; best of {args.repeat}; numpy {np.__version__}")
    print(f"leg_fk : {n / t_fk / 1e6:6.1f} million leg poses/s   (goal >= 10)")
    print(f"leg_ik : {n / t_ik / 1e6:6.1f} million leg poses/s   (goal >= 10)")
    print(f"bare numpy FK, no checks: {n / t_bare / 1e6:6.1f} million poses/s (yardstick)")
    print(
        f"robot_ik, one (6, 3) pose, world frame + body pose: {t_robot_world * 1e6:5.1f} µs  (goal <= 50)"
    )
    print(f"robot_ik, one (6, 3) pose, body frame             : {t_robot_body * 1e6:5.1f} µs")


if __name__ == "__main__":
    main()
