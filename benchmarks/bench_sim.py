"""Real-time factor of the closed loop, and where the time goes (issue 4).

Runs the built-in ``multi`` scene (as ``hexakit run multi``) at the default rates on one
core: simulated seconds per wall second (goal >= 100x; below 30x is not acceptable),
then profiles one run and groups the time by stage of the loop. Run:

    .venv/bin/python benchmarks/bench_sim.py
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import cProfile
import pstats

from hexakit.sim import SimConfig, Simulation, controller_for
from hexakit.world import load_scenario

STAGES = {
    "gait (foot paths, reach guard, IK)": "gait/generator.py:step",
    "gait: feasibility of a new command": "gait/generator.py:_set_target",
    "PID + servo (10 periods, 18 joints)": "control/joints.py:advance",
    "gravity load (J^T f)": "control/servo.py:stance_load_torque",
    "forward kinematics of the actual joints": "kinematics/body.py:robot_fk",
    "ground contact (how the body rests)": "kinematics/contact.py:_rest",
    "stance odometry (rigid 2D fit)": "kinematics/odometry.py:fit_rigid_2d",
    "world step (pymunk)": "world/world.py:step",
    "clearance query (pymunk)": "world/world.py:clearance",
    "sensors (7 ray casts, 20 Hz)": "world/sensors.py:distances",
    "controller decision (20 Hz)": ":decide",
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="multi")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    factors = []
    for _ in range(args.repeat):
        sim = Simulation(scenario, controller_for(scenario), SimConfig())
        log = sim.run()
        factors.append(log.t[-1] / log.wall_time_s)
    m = log.metrics()
    print(
        f"{args.scenario}: simulated {m['sim_time_s']:.1f} s, controller {sim.brain.name}, "
        f"reached goal {m['reached_goal']}"
    )
    print(
        f"real-time factor: best {max(factors):.1f}x, worst {min(factors):.1f}x over {args.repeat} runs "
        f"(goal >= 100x; >= 30x required); {1e6 * log.wall_time_s / len(log.t):.0f} µs per 10 ms tick"
    )

    prof = cProfile.Profile()
    sim = Simulation(scenario, controller_for(scenario), SimConfig())
    prof.enable()
    sim.run()
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    total = sum(v[2] for v in stats.values())
    step_total = next(v[3] for k, v in stats.items() if k[0].endswith("sim.py") and k[2] == "step")
    print("where the time goes (cumulative, under the profiler, share of Simulation.step):")
    for label, key in STAGES.items():
        path, func = key.split(":")
        cum = sum(v[3] for k, v in stats.items() if k[2] == func and k[0].endswith(path))
        print(f"  {label:<42} {100 * cum / step_total:5.1f} %")
    del total


if __name__ == "__main__":
    main()
