# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 03 · The 18-joint robot, and moving the body with the feet planted
#
# Six legs of three joints each: 18 degrees of freedom. Each leg has its own frame (the
# DH base frame of Table 1), mounted on the body at a point and a yaw. The body has a
# pose in the world: position (x, y, z) and attitude (roll, pitch, yaw), REP 103:
# `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
#
# The paper's robot can yaw, pitch and roll its body, and change its height, without
# moving its feet. In kinematics that is one call: keep the feet fixed in the world,
# change the body pose, and solve the inverse kinematics of all six legs.

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.geometry import LEG_NAMES, LEG_PLACES, phantomx
from hexakit.kinematics import (
    UnreachableError,
    body_to_world,
    neutral_feet,
    robot_fk,
    robot_ik,
    robot_points,
)

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

robot = phantomx()
for name, place, mount, yaw in zip(
    LEG_NAMES, LEG_PLACES, robot.mounts, robot.mount_yaw, strict=True
):
    print(f"{name} {place:<13} mount {np.round(mount, 3)} m, yaw {np.degrees(yaw):+.0f} deg")

# %% [markdown]
# ## Standing: the neutral stance
# `neutral_feet` places every foot 0.115 m out from its coxa axis, 0.11 m below the body.
# Put the body at that height in the world and the feet are on the ground (z = 0).

# %%
stand = np.array([0.0, 0.0, robot.standing_height, 0.0, 0.0, 0.0])  # x, y, z, roll, pitch, yaw
feet_world = body_to_world(neutral_feet(robot), stand)
q_stand = robot_ik(feet_world, robot, stand)
print("standing joint angles [deg] (coxa, femur, tibia), f1:", np.degrees(q_stand[0]).round(1))
print("feet heights in the world [m]:", feet_world[:, 2].round(12))

# %% [markdown]
# ## Body movements with planted feet
# Each pose below keeps `feet_world` fixed. The joint angles change; the feet do not.

# %%
moves = {
    "yaw +15°": [0, 0, 0, 0, 0, np.radians(15)],
    "pitch +10° (nose down)": [0, 0, 0, 0, np.radians(10), 0],
    "roll −10°": [0, 0, 0, np.radians(-10), 0, 0],
    "up 20 mm": [0, 0, 0.02, 0, 0, 0],
    "shift 30 mm forward": [0.03, 0, 0, 0, 0, 0],
}
solutions = {}
for label, delta in moves.items():
    pose = stand + np.array(delta)
    q = robot_ik(feet_world, robot, pose, check_limits=True)
    solutions[label] = (pose, q)
    moved = np.abs(robot_fk(q, robot, pose) - feet_world).max()
    print(f"{label:<24} f1 joints {np.degrees(q[0]).round(1)} deg; feet moved {moved:.1e} m")

# %% [markdown]
# Asking for too much is refused with an `UnreachableError` that names the leg:

# %%
try:
    robot_ik(feet_world, robot, stand + np.array([0, 0, 0.15, 0, 0, 0]))
except UnreachableError as err:
    print("refused:", err)
    refusal = str(err)

# %% [markdown]
# ## A 3D picture: every joint from the forward kinematics

# %%
fig = plt.figure(figsize=(10, 4))
for k, label in enumerate(["yaw +15°", "pitch +10° (nose down)", "roll −10°"]):
    pose, q = solutions[label]
    pts = robot_points(q, robot, pose)  # (6 legs, 4 points: coxa, femur joint, knee, foot, 3)
    ax = fig.add_subplot(1, 3, k + 1, projection="3d")
    body = pts[[0, 1, 2, 3, 4, 5, 0], 0]
    ax.plot(body[:, 0], body[:, 1], body[:, 2], "k-")
    for leg in pts:
        ax.plot(leg[:, 0], leg[:, 1], leg[:, 2], "o-", ms=2)
    ax.scatter(feet_world[:, 0], feet_world[:, 1], feet_world[:, 2], c="r", s=10)
    ax.set(title=label, xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", zlim=(0, 0.2))
fig.tight_layout()
fig.savefig(OUT / "03_body_moves.png", dpi=80)

# %% [markdown]
# ## Checkpoints

# %%
for label, (pose, q) in solutions.items():
    assert np.allclose(robot_fk(q, robot, pose), feet_world, atol=1e-12), label
assert np.allclose(q_stand[:, 0], 0.0, atol=1e-12)  # standing: every coxa centred
q_up = solutions["up 20 mm"][1]
assert np.allclose(q_up[:, 0], 0.0, atol=1e-12) and (q_up[:, 2] > q_stand[:, 2]).all()  # knees open
assert "leg f" in refusal and "out of reach" in refusal
print("tutorial 03: all checkpoints passed")
