# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 05 · Joint control: a PID per joint on a servo, tuned by the IAE
#
# The inverse kinematics gives each joint a target angle θ_ijd; a PID controller drives
# the joint's servo toward it (paper §3.A). The servo here is a model of the PhantomX's
# Dynamixel AX-12A: inertia, viscous friction, a 1.5 N·m torque limit and a 6.2 rad/s
# speed limit. The PID runs at 1 kHz, the gait at 100 Hz.
#
# The paper tunes the gains by minimising, per joint, the integral of absolute error
# (Eq. 11–12): f_ij = ∫ |θ_ijd(t) − θ_ij(t)| dt.

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.control import JointBank, PIDGains, ServoModel, stance_load_torque
from hexakit.control.tuning import (
    UNTUNED_GAINS,
    motion_targets,
    tracking_iae,
    tune_gains,
    walking_targets,
)
from hexakit.geometry import JOINT_NAMES, phantomx

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

robot = phantomx()
servo = ServoModel()
print(servo)

# %% [markdown]
# ## Step responses: untuned and tuned gains


# %%
def step_response(gains: PIDGains, step: float, ms: int = 300) -> np.ndarray:
    bank = JointBank(gains, servo, shape=(3,))
    bank.reset(np.zeros(3))
    out = []
    for _ in range(ms):
        bank.substep(np.full(3, step))
        out.append(bank.theta.copy())
    return np.array(out)


t_ms = np.arange(1, 301)
fig, ax = plt.subplots(figsize=(7, 3))
for gains, label in ((UNTUNED_GAINS, "untuned (20, 40, 0.3)"), (PIDGains(), "tuned defaults")):
    ax.plot(t_ms, step_response(gains, 0.2)[:, 1], label=label)
ax.axhline(0.2, color="0.5", ls=":")
ax.set(xlabel="time [ms]", ylabel="femur angle [rad]", title="0.2 rad step on the AX-12A model")
ax.legend()
fig.savefig(OUT / "05_step.png", dpi=80)

# %% [markdown]
# ## The servo's limits hold
# Ask for an enormous torque: the motor gives its 1.5 N·m, and the joint's speed tops out
# at the no-load speed.

# %%
theta, omega = np.zeros(1), np.zeros(1)
speeds = []
for _ in range(500):
    theta, omega, tau = servo.step(theta, omega, np.array([50.0]), 0.0, 0.001)
    speeds.append(float(omega[0]))
print(f"applied torque {float(tau[0])} N·m, top speed {max(speeds):.3f} rad/s")

# %% [markdown]
# ## Tracking a walk, and the IAE
# The joint targets of the tripod gait walking forward at 0.1 m/s, with the body's weight
# on the stance legs (τ = Jᵀ·f). We compare the IAE of the untuned and tuned gains, then
# run a short tuning ourselves (differential evolution, as the paper's genetic heuristic).

# %%
quick = os.environ.get("HEXAKIT_TUTORIAL_QUICK") == "1"
targets, stance = walking_targets(robot, duration_s=1.0)
load = stance_load_torque(targets, stance, robot, robot.body_mass_kg)
iae_untuned = float(tracking_iae(UNTUNED_GAINS, targets, external_torque=load))
iae_tuned = float(tracking_iae(PIDGains(), targets, external_torque=load))
print(f"IAE, 1 s of walking: untuned {iae_untuned:.4f} rad·s, tuned defaults {iae_tuned:.4f} rad·s")

result = tune_gains(
    targets[:30],
    initial=UNTUNED_GAINS,
    maxiter=3 if quick else 20,
    popsize=3,
    seed=0,
    external_torque=load[:30],
)
print(
    f"a short tuning run: {result.iae_initial:.4f} -> {result.iae_final:.4f} rad·s "
    f"({result.evaluations} candidates)"
)

bank = JointBank(PIDGains())
bank.reset(targets[0])
actual = []
for q, tau_load in zip(targets, load, strict=True):
    actual.append(bank.advance(q, 10, tau_load).theta)
actual = np.array(actual)
err_deg = np.degrees(targets - actual)
fig, axes = plt.subplots(3, 1, figsize=(7, 5), sharex=True)
for j, ax in enumerate(axes):
    ax.plot(np.arange(len(targets)) * 0.01, np.degrees(targets[:, 0, j]), label="desired")
    ax.plot(np.arange(len(targets)) * 0.01, np.degrees(actual[:, 0, j]), "--", label="actual")
    ax.set_ylabel(f"f1 {JOINT_NAMES[j]} [deg]")
axes[0].legend()
axes[-1].set_xlabel("time [s]")
fig.savefig(OUT / "05_tracking.png", dpi=80)
print("RMS tracking error [deg] per joint type:", np.sqrt((err_deg**2).mean(axis=(0, 1))).round(3))

# %% [markdown]
# ## Per joint, as the paper tunes: 18 costs, and a genetic algorithm
# The paper minimises one cost per joint, f_ij (Eq. 11). `mode="per_joint"` gives each
# joint its own search on its own f_ij; `mode="per_type"` (the default, where the gains
# above come from) fits one (kp, ki, kd) per joint type to the sum of the 18.
#
# A joint's f_ij depends on its own gains only: the targets come from the IK and the
# load from the targets, both fixed before the simulation. So the genetic algorithm
# (`method="genetic"`: tournament selection, blend crossover, Gaussian mutation, the
# best kept) runs all 18 searches in one simulation, a candidate of every joint at
# once. Here it tunes on a mix of the motions the robot makes (forward, turns,
# crabbing, backward), not only walking forward.

# %%
mixed, mixed_stance = motion_targets(robot, "mixed", duration_s=0.6 if quick else 1.2)
mixed_load = stance_load_torque(mixed, mixed_stance, robot, robot.body_mass_kg)
budget = {"maxiter": 3 if quick else 10, "popsize": 3, "seed": 0, "external_torque": mixed_load}
per_joint = tune_gains(mixed, method="genetic", mode="per_joint", initial=UNTUNED_GAINS, **budget)
print(per_joint.table("genetic algorithm, per joint, on the mixed motion"))
per_type = tune_gains(mixed, method="genetic", mode="per_type", initial=UNTUNED_GAINS, **budget)
print(
    f"the same budget per joint type: {per_type.iae_initial:.4f} -> {per_type.iae_final:.4f} "
    f"rad·s ({per_type.evaluations} candidates of 9 gains, {per_type.wall_time_s:.1f} s); "
    f"per joint {per_joint.iae_final:.4f} rad·s ({per_joint.evaluations} one-joint "
    f"candidates, {per_joint.wall_time_s:.1f} s)"
)

# %% [markdown]
# ## Checkpoints

# %%
assert float(tau[0]) == servo.torque_limit_nm and max(speeds) <= servo.speed_limit_radps
assert iae_tuned < 0.5 * iae_untuned
assert result.iae_final < result.iae_initial
assert np.all(per_joint.joint_iae_final <= per_joint.joint_iae_initial)  # no f_ij rises
assert per_joint.iae_final < 0.5 * per_joint.iae_initial
assert np.abs(step_response(PIDGains(), 0.2)[-1] - 0.2).max() < 0.004
print("tutorial 05: all checkpoints passed")
