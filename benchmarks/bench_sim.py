"""Real-time factor of the closed loop, and where the time goes (issues 4 and 12).

Runs the built-in ``multi`` scene (as ``hexakit run multi``) at the default rates on one
core: simulated seconds per second of the loop's own CPU time (goal >= 100x; 30x was an
earlier floor), the whole process with its start-up (``hexakit run multi --json`` as a
new user types it), and a profile grouping the time by stage of the loop. With
``--baseline DIR`` (a checkout of another revision) the loop's figure is measured for
that code too, in a subprocess of the same run, and printed as a ratio. Run:

    .venv/bin/python benchmarks/bench_sim.py
    .venv/bin/python benchmarks/bench_sim.py --baseline ../old-checkout --no-profile
    .venv/bin/python benchmarks/bench_sim.py --stages --no-profile   # each stage by the clock
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import cProfile
import json
import pstats
import subprocess
import sys
import time

STAGES = {
    "gait (foot paths, reach guard, IK)": "gait/generator.py:step",
    "gait: feasibility of a new command": "gait/generator.py:_set_target",
    "PID + servo (10 periods, 18 joints)": "control/joints.py:advance",
    "gravity load (J^T f)": "control/servo.py:stance_load_torque",
    "forward kinematics of the actual joints": "kinematics/body.py:robot_fk",
    "joint points for the body band": "kinematics/body.py:robot_points",
    "ground contact (how the body rests)": "kinematics/contact.py:rest_on_ground_unchecked",
    "stance odometry (rigid 2D fit)": "kinematics/odometry.py:fit_rigid_2d",
    "ground height under points": "world/world.py:ground_height",
    "world step (pymunk)": "world/world.py:step",
    "clearance query (pymunk)": "world/world.py:clearance",
    "sensors (ray casts, 20 Hz)": "world/sensors.py:distances",
    "controller decision (20 Hz)": ":decide",
}


def measure(scenario_name: str, repeat: int) -> dict[str, float]:
    """The loop's CPU time per tick (best of ``repeat`` runs) and its real-time factor."""
    from hexakit.sim import SimConfig, Simulation, controller_for
    from hexakit.world import load_scenario

    scenario = load_scenario(scenario_name)
    best = float("inf")
    for _ in range(repeat):
        sim = Simulation(scenario, controller_for(scenario), SimConfig())
        t0 = time.process_time()
        log = sim.run()
        best = min(best, (time.process_time() - t0) / len(log.t))
    return {"us_per_tick": 1e6 * best, "factor": SimConfig().gait_dt_s / best, "t": log.t[-1]}


def whole_process(scenario_name: str) -> float:
    """Wall seconds of ``hexakit run NAME --json`` in a new process."""
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "hexakit", "run", scenario_name, "--json"],
        check=True,
        capture_output=True,
    )
    return time.perf_counter() - t0


def profile(scenario_name: str) -> None:
    from hexakit.sim import SimConfig, Simulation, controller_for
    from hexakit.world import load_scenario

    scenario = load_scenario(scenario_name)
    prof = cProfile.Profile()
    sim = Simulation(scenario, controller_for(scenario), SimConfig())
    prof.enable()
    sim.run()
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    step_total = next(
        v[3]
        for k, v in stats.items()
        if k[0].endswith(("sim.py", "sim/loop.py")) and k[2] == "step"
    )
    print("where the time goes (cumulative, under the profiler, share of Simulation.step):")
    for label, key in STAGES.items():
        path, func = key.split(":")
        cum = sum(v[3] for k, v in stats.items() if k[2] == func and k[0].endswith(path))
        print(f"  {label:<42} {100 * cum / step_total:5.1f} %")


# Stages timed by the clock (--stages): (module, attribute path, label). Nested stages
# (indented labels) are parts of the stage above them.
CLOCKED = [
    ("hexakit.gait.generator", "GaitGenerator.step", "gait tick (all of it)"),
    ("hexakit.gait.generator", "GaitGenerator._solve", "  reach guard + IK"),
    ("hexakit.gait.footholds", "Feasibility.target", "  feasibility of a new command"),
    ("hexakit.gait.generator", "GaitGenerator._shorten_steps", "  footholds of a step"),
    ("hexakit.gait.generator", "GaitGenerator._ground_walk", "  ground under the feet"),
    ("hexakit.gait.generator", "pose_goal", "  levelling"),
    ("hexakit.gait.generator", "pose_margin", "  stability margin of a new pose"),
    ("hexakit.control.joints", "JointBank.advance", "PID + servo (10 periods, 18 joints)"),
    ("hexakit.sim.loop", "stance_load_torque", "gravity load (J^T f)"),
    ("hexakit.sim.loop", "robot_points", "joint points (FK of the actual joints)"),
    ("hexakit.sim.loop", "rest_on_ground_unchecked", "ground contact (how the body rests)"),
    ("hexakit.sim.loop", "fit_rigid_2d", "stance odometry (rigid 2D fit)"),
    ("hexakit.sim.loop", "band_of_points", "body height band"),
    ("hexakit.world.world", "World.step", "world step (pymunk)"),
    ("hexakit.world.world", "World.clearance", "clearance query (pymunk)"),
    ("hexakit.world.world", "World.set_robot_band", "obstacles the band meets"),
    (
        "hexakit.world.world",
        "World.ground_height_unchecked",
        "ground height (gait, contact, footholds)",
    ),
    ("hexakit.world.world", "World.foot_blocked", "footholds in obstacles"),
    ("hexakit.world.sensors", "ProximitySensors.distances", "sensors (ray casts, 20 Hz)"),
    ("hexakit.sim.loop", "Simulation._observe", "observation for the controller"),
]


def stages(scenario_name: str) -> None:
    """Real (clock) time per tick of each stage: every stage function wrapped by a timer
    (~0.3 µs a call of overhead; the profiler's figures are inflated by its own)."""
    import importlib
    from collections import Counter

    from hexakit.sim import SimConfig, Simulation, controller_for
    from hexakit.world import load_scenario

    spent: Counter[str] = Counter()
    calls: Counter[str] = Counter()

    def timed(f, label):  # type: ignore[no-untyped-def]
        def wrapper(*args, **kwargs):  # type: ignore[no-untyped-def]
            t0 = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                spent[label] += time.perf_counter() - t0
                calls[label] += 1

        return wrapper

    undo = []
    for module, path, label in CLOCKED:
        owner = importlib.import_module(module)
        *parents, name = path.split(".")
        for parent in parents:
            owner = getattr(owner, parent)
        f = getattr(owner, name, None)
        if f is None:
            print(f"  ({module}.{path} not found: not timed)")
            continue
        undo.append((owner, name, f))
        setattr(owner, name, timed(f, label))
    scenario = load_scenario(scenario_name)
    controller = controller_for(scenario)
    decide = type(controller).decide
    undo.append((type(controller), "decide", decide))
    type(controller).decide = timed(decide, "controller decision (20 Hz)")  # type: ignore[method-assign]
    try:
        sim = Simulation(scenario, controller, SimConfig())
        t0 = time.perf_counter()
        log = sim.run()
        total = time.perf_counter() - t0
    finally:
        for owner, name, f in reversed(undo):
            setattr(owner, name, f)
    n = len(log.t)
    print(f"where a tick goes, by the clock ({1e6 * total / n:.0f} µs per tick with the timers):")
    for _, _, label in [*CLOCKED, ("", "", "controller decision (20 Hz)")]:
        if calls[label]:
            print(
                f"  {label:<44} {1e6 * spent[label] / n:6.1f} µs per tick "
                f"({calls[label] / n:.2f} calls, {1e6 * spent[label] / calls[label]:.1f} µs each)"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="multi")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--baseline", help="a checkout of other code to measure beside")
    parser.add_argument("--no-profile", action="store_true")
    parser.add_argument("--stages", action="store_true", help="also time each stage by the clock")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(measure(args.scenario, args.repeat)))
        return
    print(f"load average {os.getloadavg()[0]:.2f}")
    now = measure(args.scenario, args.repeat)
    print(
        f"{args.scenario}: {now['t']:.2f} simulated s; loop {now['us_per_tick']:.0f} µs CPU "
        f"per 10 ms tick = {now['factor']:.1f}x real time (best of {args.repeat}; goal >= 100x)"
    )
    wall = whole_process(args.scenario)
    print(
        f"whole process (`hexakit run {args.scenario} --json`, start-up included): "
        f"{wall:.2f} s wall = {now['t'] / wall:.1f}x real time"
    )
    if args.baseline:
        env = dict(os.environ, PYTHONPATH=args.baseline)
        cmd = [sys.executable, __file__, "--worker", "--scenario", args.scenario]
        done = subprocess.run(
            [*cmd, "--repeat", str(args.repeat)], env=env, check=True, capture_output=True
        )
        old = json.loads(done.stdout)
        print(
            f"baseline {args.baseline}: {old['us_per_tick']:.0f} µs per tick = "
            f"{old['factor']:.1f}x; this code is {old['us_per_tick'] / now['us_per_tick']:.2f}x "
            "as fast"
        )
    if args.stages:
        stages(args.scenario)
    if not args.no_profile:
        profile(args.scenario)


if __name__ == "__main__":
    main()
