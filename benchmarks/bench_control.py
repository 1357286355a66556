"""Tracking, stability and speed of the gait + joint control loop (issue 3).

With the default (tuned) gains and the tripod gait walking forward at 0.1 m/s, with the
stance gravity load on: RMS and maximum tracking error per joint type (goals RMS <= 1 deg,
max <= 3 deg), the minimum static stability margin over a cycle (goal > 0), and the time
of one control tick: gait + whole-robot IK + gravity load + PID/servo for all its
servo periods (issue 3's goal <= 100 µs on one core; issue 12's <= 50 µs). Run:

    .venv/bin/python benchmarks/bench_control.py
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import timeit

import numpy as np

from hexakit.control import JointBank, PIDGains, stance_load_torque
from hexakit.gait import GaitGenerator, MotionCommand, stability_margin
from hexakit.geometry import JOINT_NAMES, phantomx

GAIT_DT, SUBSTEPS = 0.01, 10  # 100 Hz gait, 1 kHz servo


def main() -> None:
    robot = phantomx()
    command = MotionCommand.forward(0.1)
    gait = GaitGenerator(robot)
    bank = JointBank(PIDGains())
    first = gait.step(GAIT_DT, command)
    bank.reset(first.joints)
    errors, feet, stance = [], [], []
    for _ in range(1000):  # 10 s
        out = gait.step(GAIT_DT, command)
        load = stance_load_torque(out.joints, out.stance, robot, robot.body_mass_kg)
        res = bank.advance(out.joints, SUBSTEPS, load)
        errors.append(out.joints - res.theta)
        feet.append(out.feet)
        stance.append(out.stance)
    err = np.degrees(np.array(errors)[100:])  # after the first cycle (start from rest)
    rms = np.sqrt((err**2).mean(axis=(0, 1)))
    mx = np.abs(err).max(axis=(0, 1))
    margin = stability_margin(np.array(feet)[100:], np.array(stance)[100:])

    def tick() -> None:
        o = gait.step(GAIT_DT, command)
        bank.advance(
            o.joints, SUBSTEPS, stance_load_torque(o.joints, o.stance, robot, robot.body_mass_kg)
        )

    def tick_no_load() -> None:
        o = gait.step(GAIT_DT, command)
        bank.advance(o.joints, SUBSTEPS)

    t_tick = min(timeit.repeat(tick, number=1000, repeat=5)) / 1000
    t_tick_nl = min(timeit.repeat(tick_no_load, number=1000, repeat=5)) / 1000
    o = gait.step(GAIT_DT, command)
    t_gait = min(timeit.repeat(lambda: gait.step(GAIT_DT, command), number=1000, repeat=5)) / 1000
    t_load = (
        min(
            timeit.repeat(
                lambda: stance_load_torque(o.joints, o.stance, robot, 1.8), number=1000, repeat=5
            )
        )
        / 1000
    )

    print("tripod gait, forward 0.1 m/s, default gains, gravity load on, 9 s after the first cycle")
    for j, name in enumerate(JOINT_NAMES):
        print(
            f"  {name:<6} tracking error: RMS {rms[j]:.3f} deg, max {mx[j]:.3f} deg   (goals 1, 3)"
        )
    print(f"  minimum static stability margin: {1000 * margin.min():.1f} mm (goal > 0)")
    print(
        f"one control tick (gait + IK + load + PID/servo x{SUBSTEPS}): {t_tick * 1e6:.1f} µs "
        "(goals: issue 3 <= 100, issue 12 <= 50)"
    )
    print(f"  the same without the gravity load: {t_tick_nl * 1e6:.1f} µs")
    print(
        f"  of which gait step with its IK: {t_gait * 1e6:.1f} µs; gravity load: {t_load * 1e6:.1f} µs"
    )


if __name__ == "__main__":
    main()
