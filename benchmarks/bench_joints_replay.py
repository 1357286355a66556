"""The joint control of the closed loop, replayed: PID + servo and the gravity load on
the very inputs of a ``multi`` run (issue 12).

``benchmarks/bench_control.py`` times a control tick walking forward on flat ground,
where no joint touches its torque limit; in the loop about half the ticks saturate a
femur from the first servo period and take the period-by-period path. This records
every tick's joint target, external torque and stance input of a ``multi`` run, then
times ``JointBank.advance`` (10 servo periods) and ``stance_load_torque`` over those
ticks, best of ``--repeat`` passes (CPU time). With ``--baseline DIR`` (a checkout of
other code) the same inputs are replayed there too, in a subprocess, and the ratio is
printed. Run:

    .venv/bin/python benchmarks/bench_joints_replay.py
    .venv/bin/python benchmarks/bench_joints_replay.py --baseline ../old-checkout
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def record(path: Path, scenario_name: str) -> None:
    """Run ``scenario_name`` and save every tick's inputs of the joint control."""
    import hexakit.sim as sim_module
    from hexakit.control import JointBank
    from hexakit.sim import SimConfig, Simulation, controller_for
    from hexakit.world import load_scenario

    rec: dict[str, list[np.ndarray]] = {"target": [], "load": [], "q": [], "stance": []}
    advance, load = JointBank.advance, sim_module.stance_load_torque

    def recording_advance(self, target, n, external_torque=0.0):  # type: ignore[no-untyped-def]
        rec["target"].append(np.array(target, dtype=np.float64))
        rec["load"].append(np.broadcast_to(np.asarray(external_torque, float), (6, 3)).copy())
        return advance(self, target, n, external_torque)

    def recording_load(q, stance, geometry, mass):  # type: ignore[no-untyped-def]
        rec["q"].append(np.array(q, dtype=np.float64))
        rec["stance"].append(np.array(stance, dtype=bool))
        return load(q, stance, geometry, mass)

    JointBank.advance = recording_advance  # type: ignore[method-assign]
    sim_module.stance_load_torque = recording_load  # type: ignore[assignment]
    try:
        scenario = load_scenario(scenario_name)
        sim = Simulation(scenario, controller_for(scenario), SimConfig())
        start = sim.joints.theta  # where the replayed bank starts (the run's first joints)
        sim.run()
        end = sim.joints.theta  # where they ended: the replay must end there too
    finally:
        JointBank.advance = advance  # type: ignore[method-assign]
        sim_module.stance_load_torque = load
    np.savez(path, start=start, end=end, **{k: np.array(v) for k, v in rec.items()})


def replay(path: Path, repeat: int) -> dict[str, float]:
    """µs per tick of ``advance`` and per call of ``stance_load_torque`` on the recording."""
    from hexakit.control import JointBank, stance_load_torque
    from hexakit.geometry import phantomx
    from hexakit.sim import SimConfig

    d = np.load(path)
    targets, loads = list(d["target"]), list(d["load"])
    qs, stances = list(d["q"]), list(d["stance"])
    robot, periods = phantomx(), SimConfig().servo_substeps
    mass = robot.body_mass_kg

    def joints() -> float:
        bank = JointBank(servo_dt=SimConfig().servo_dt_s)  # the loop's bank: default gains
        bank.reset(d["start"])
        t0 = time.process_time()
        for target, load in zip(targets, loads, strict=True):
            bank.advance(target, periods, load)
        spent = time.process_time() - t0
        if not np.array_equal(bank.theta, d["end"]):
            raise SystemExit("the replay did not end where the run did: not the loop's bank")
        return spent

    def gravity() -> float:
        t0 = time.process_time()
        for q, stance in zip(qs, stances, strict=True):
            stance_load_torque(q, stance, robot, mass)
        return time.process_time() - t0

    t_joints = min(joints() for _ in range(repeat)) / len(targets)
    t_load = min(gravity() for _ in range(repeat)) / len(qs)
    return {"advance_us": 1e6 * t_joints, "load_us": 1e6 * t_load, "ticks": len(targets)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="multi")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--baseline", help="a checkout of other code to replay beside")
    parser.add_argument("--replay", help=argparse.SUPPRESS)  # a recording, in a worker
    args = parser.parse_args()
    if args.replay:
        print(json.dumps(replay(Path(args.replay), args.repeat)))
        return
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "inputs.npz"
        record(path, args.scenario)
        now = replay(path, args.repeat)
        print(
            f"{args.scenario}, {now['ticks']:.0f} ticks replayed (best of {args.repeat}): "
            f"JointBank.advance (10 periods) {now['advance_us']:.1f} µs per tick, "
            f"stance_load_torque {now['load_us']:.1f} µs per call"
        )
        if args.baseline:
            env = dict(os.environ, PYTHONPATH=args.baseline)
            cmd = [sys.executable, __file__, "--replay", str(path), "--repeat", str(args.repeat)]
            old = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True).stdout)
            print(
                f"baseline {args.baseline}: advance {old['advance_us']:.1f} µs "
                f"({old['advance_us'] / now['advance_us']:.2f}x this), "
                f"stance_load_torque {old['load_us']:.1f} µs "
                f"({old['load_us'] / now['load_us']:.2f}x this)"
            )


if __name__ == "__main__":
    main()
