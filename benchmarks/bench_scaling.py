"""Does the closed loop's cost grow with the scene? (issue 12: scene-size independence)

CPU time per simulated second of :class:`hexakit.sim.Simulation` (the whole loop: sensors,
controller, gait, IK, joints, contact, world) in scenes that differ only in how many
obstacles there are, or how many rays the sensors cast:

(a) 10 vs 1000 obstacles at constant density (the arena grows with the count),
(b) 10 vs 1000 obstacles in a fixed 12 m × 8 m arena,
(c) 39 rays (the default ``[sensors] rays = 5``, ``front_rays = 9``) vs 312 rays
    (``rays = 44``, ``front_rays = 48``: a scenario allows at most 64 rays per sensor),
    in the 10-obstacle scene of (a).

Goals (issue 12): 1000 obstacles within 1.2× of 10 (both a and b), 312 rays within 1.5×
of 39.

The controller is :class:`hexakit.iwa.FixedCommand` walking straight ahead at 0.1 m/s,
not the IWA: the IWA's path (and what it costs to decide) depends on the obstacles it
meets, so two scenes would not run the same loop; a fixed command walks the same steps
through every scene and the only difference left is the world's. The obstacles
(seeded boxes and circles, 0.1–0.4 m, 0.3 m tall) are kept out of a corridor 0.7 m
either side of the robot's line, so that it never touches one, but the sensors (1 m
range) see the nearest ones all the way. Only ``Simulation.run`` is timed (not the scene's
parsing or the world's construction); CPU time (``time.process_time``), best of
``--repeat`` runs.

Run (``--baseline DIR``: the same measurement for another checkout, in a subprocess with
``PYTHONPATH=DIR``, and the ratio of each figure to it)::

    .venv/bin/python benchmarks/bench_scaling.py
    .venv/bin/python benchmarks/bench_scaling.py --baseline /work/wt-base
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

import numpy as np

CORRIDOR_M = 0.7
"""No obstacle centre nearer than this (m) plus the obstacle's size to the line y = 0."""
DENSITY_ARENA_M = 4.0
"""(a): the side of the square arena that holds 10 obstacles; √(n/10) times it for n."""
FIXED_ARENA_M = (12.0, 8.0)
"""(b): the fixed arena, x by y (m)."""
SPEED_MPS = 0.1
"""The fixed command's forward speed."""


def scene_toml(n: int, size: tuple[float, float], rays: int, front_rays: int, seed: int) -> str:
    """A scenario as TOML text: ``n`` obstacles in an arena ``size`` (m, centred on the
    start), the robot at the origin facing +x, the goal out of reach near the far wall."""
    rng = np.random.default_rng(seed)
    sx, sy = 0.5 * size[0], 0.5 * size[1]
    lines = [
        'name = "scaling"',
        "duration_s = 100.0",
        "[start]\nx = 0.0\ny = 0.0\nheading_deg = 0.0",
        f"[goal]\nx = {sx - 0.4}\ny = 0.0\nradius = 0.25",
        f"[arena]\nx_min = {-sx}\nx_max = {sx}\ny_min = {-sy}\ny_max = {sy}\nheight = 0.5",
        f"[sensors]\nrays = {rays}\nfront_rays = {front_rays}",
    ]
    placed = 0
    while placed < n:
        x, y = rng.uniform(-sx + 0.3, sx - 0.3), rng.uniform(-sy + 0.3, sy - 0.3)
        size_m = rng.uniform(0.1, 0.4)
        if abs(y) < CORRIDOR_M + size_m:
            continue
        if rng.random() < 0.5:
            body = f'kind = "circle"\nx = {x}\ny = {y}\nradius = {0.5 * size_m}'
        else:
            yaw = rng.uniform(0.0, 180.0)
            body = (
                f'kind = "box"\nx = {x}\ny = {y}\nwidth = {size_m}\ndepth = {0.7 * size_m}\n'
                f"yaw_deg = {yaw}"
            )
        lines.append(f"[[obstacles]]\n{body}\nheight = 0.3")
        placed += 1
    return "\n".join(lines) + "\n"


CASES = {
    "a: 10 obstacles, constant density": (10, (DENSITY_ARENA_M, DENSITY_ARENA_M), 5, 9),
    "a: 1000 obstacles, constant density": (
        1000,
        (DENSITY_ARENA_M * 10.0, DENSITY_ARENA_M * 10.0),
        5,
        9,
    ),
    "b: 10 obstacles, fixed arena": (10, FIXED_ARENA_M, 5, 9),
    "b: 1000 obstacles, fixed arena": (1000, FIXED_ARENA_M, 5, 9),
    "c: 39 rays (10 obstacles)": (10, (DENSITY_ARENA_M, DENSITY_ARENA_M), 5, 9),
    "c: 312 rays (10 obstacles)": (10, (DENSITY_ARENA_M, DENSITY_ARENA_M), 44, 48),
}
PAIRS = [
    ("a: 1000 obstacles, constant density", "a: 10 obstacles, constant density", 1.2),
    ("b: 1000 obstacles, fixed arena", "b: 10 obstacles, fixed arena", 1.2),
    ("c: 312 rays (10 obstacles)", "c: 39 rays (10 obstacles)", 1.5),
]


def measure(seconds: float, repeat: int, seed: int) -> dict[str, float]:
    """CPU ms per simulated second of each case (best of ``repeat`` runs)."""
    from hexakit.gait import MotionCommand
    from hexakit.iwa import FixedCommand
    from hexakit.sim import SimConfig, Simulation
    from hexakit.world import parse_scenario

    gait_dt = SimConfig().gait_dt_s
    config = SimConfig(max_steps=round(seconds / gait_dt))
    out = {}
    for name, (n, size, rays, front_rays) in CASES.items():
        scenario = parse_scenario(scene_toml(n, size, rays, front_rays, seed), f"<{name}>")
        best = math.inf
        for _ in range(repeat):
            sim = Simulation(scenario, FixedCommand(MotionCommand.forward(SPEED_MPS)), config)
            t0 = time.process_time()
            log = sim.run()
            cpu = time.process_time() - t0
            assert log.metrics()["collisions"] == 0, name  # the corridor is clear
            best = min(best, cpu / float(log.t[-1]))
        out[name] = 1e3 * best
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=6.0, help="simulated s per run")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--baseline", metavar="DIR", help="another checkout to compare with")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON only")
    args = parser.parse_args()
    figures = measure(args.seconds, args.repeat, args.seed)
    if args.json:
        print(json.dumps(figures))
        return
    base = None
    if args.baseline:
        cmd = [sys.executable, __file__, "--json", "--seconds", str(args.seconds)]
        cmd += ["--repeat", str(args.repeat), "--seed", str(args.seed)]
        env = dict(os.environ, PYTHONPATH=args.baseline)
        done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
        base = json.loads(done.stdout.strip().splitlines()[-1])
    import hexakit

    print(" ".join(["python", *sys.argv]))
    print(
        f"hexakit from {os.path.dirname(hexakit.__file__)}; {args.seconds:g} s simulated per run,"
    )
    print(f"best of {args.repeat}; CPU ms per simulated second (fixed command, 0.1 m/s)")
    for name, ms in figures.items():
        line = f"  {name:38s} {ms:7.1f} ms/s"
        if base is not None:
            line += f"   baseline {base[name]:7.1f} ms/s   ratio {ms / base[name]:.2f}"
        print(line)
    for big, small, goal in PAIRS:
        ratio = figures[big] / figures[small]
        line = f"  {big[:1]}: {ratio:.2f}x (goal <= {goal}x)"
        if base is not None:
            line += f"   baseline {base[big] / base[small]:.2f}x"
        print(line)


if __name__ == "__main__":
    main()
