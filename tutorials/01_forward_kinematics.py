# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 01 · Forward kinematics of one leg
#
# A hexapod leg has three joints: the **coxa** θ1 turns the leg about a vertical axis,
# the **femur** θ2 lifts it, the **tibia** θ3 bends the knee. Forward kinematics answers:
# *given the three angles, where is the foot?*
#
# The paper describes the leg with a Denavit–Hartenberg (DH) table (its Table 1). Each
# row is one link; standard DH maps frame i−1 to frame i by
# `Rz(θ) · Tz(d) · Tx(a) · Rx(α)` (Eq. 1), and the leg is the product of its three links
# (Eq. 2). Units: metres and radians; degrees only when we print.

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.geometry import phantomx
from hexakit.kinematics import dh_chain, dh_transform, leg_fk, leg_points

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

robot = phantomx()  # a Trossen PhantomX AX Mark II
leg = robot.legs[0]
print("coxa, femur, tibia lengths [m]:", leg.lengths)

table = leg.dh_table()
print("link  alpha[deg]  a[m]   d[m]")
for i in range(len(table)):
    print(f"{i + 1:>4}  {np.degrees(table.alpha[i]):>9.1f}  {table.a[i]:.3f}  {table.d[i]:.3f}")

# %% [markdown]
# ## Eq. 1: one link
# The coxa link twists by α = 90°, so that the femur's joint axis is horizontal. With
# θ1 = 0 the femur joint sits Lc along x:

# %%
T01 = dh_transform(0.0, 0.0, leg.coxa, np.pi / 2)
print(T01.round(3))

# %% [markdown]
# ## Eq. 2: the chain, and the closed form
# Multiplying the three links and reading the translation gives the foot. Multiplying
# it out by hand gives the closed form that `leg_fk` evaluates:
#
#     x = cos θ1 · (Lc + Lf cos θ2 + Lt cos(θ2 + θ3))
#     y = sin θ1 · (Lc + Lf cos θ2 + Lt cos(θ2 + θ3))
#     z = Lf sin θ2 + Lt sin(θ2 + θ3)
#
# **A sign note.** The paper prints θ2 − θ3 in its Eq. 3. That holds only if the tibia
# angle is measured the other way round. Table 1 and Eq. 1 give θ2 + θ3, and so does
# the paper's own inverse kinematics; hexakit follows Table 1. A knee-up pose has θ3 < 0.

# %%
q = np.radians([20.0, 30.0, -110.0])
foot_chain = dh_chain(q, table)[:3, 3]
foot_closed = leg_fk(q, leg)
print("chain :", foot_chain.round(6))
print("closed:", foot_closed.round(6))

# %% [markdown]
# ## Vectorised: a whole sweep at once
# Every hexakit function broadcasts over leading axes. Here is the femur sweeping
# from −30° to 60° with the coxa and tibia fixed: 50 poses in one call.

# %%
sweep = np.zeros((50, 3))
sweep[:, 1] = np.radians(np.linspace(-30, 60, 50))
sweep[:, 2] = np.radians(-100.0)
feet = leg_fk(sweep, leg)
print(feet.shape)

# %% [markdown]
# ## A picture: the leg in a few poses (side view, in the leg's vertical plane)

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for deg in ([0, 0, 0], [0, 45, -128], [0, 20, -90], [0, 60, -150]):
    pts = leg_points(np.radians(deg), leg)  # coxa, femur joint, knee, foot
    ax.plot(pts[:, 0], pts[:, 2], "o-", label=f"θ = {deg} deg")
ax.axhline(-robot.standing_height, color="0.6", lw=0.8, ls="--", label="ground at standing height")
ax.set_xlabel("x, outward [m]")
ax.set_ylabel("z, up [m]")
ax.set_aspect("equal")
ax.legend(fontsize=7)
ax.set_title("One PhantomX leg, forward kinematics")
fig.savefig(OUT / "01_leg_poses.png", dpi=80)

# %% [markdown]
# ## Checkpoints

# %%
assert np.allclose(foot_chain, foot_closed, atol=1e-12)
assert np.allclose(leg_fk([0, 0, 0], leg), [sum(leg.lengths), 0, 0])  # straight leg
# The printed Eq. 3 is the same leg with the tibia angle's sign flipped:
t1, t2, t3_printed = q[0], q[1], -q[2]
r = leg.coxa + leg.femur * np.cos(t2) + leg.tibia * np.cos(t2 - t3_printed)
assert np.allclose(foot_closed[:2], [np.cos(t1) * r, np.sin(t1) * r])
# Turning only the femur swings the foot on a circle about the femur joint: the distance
# L = √(Lf² + Lt² + 2 Lf Lt cos θ3) does not change (this is the triangle of tutorial 02).
L = np.hypot(np.hypot(feet[:, 0], feet[:, 1]) - leg.coxa, feet[:, 2])
L_expected = np.sqrt(leg.femur**2 + leg.tibia**2 + 2 * leg.femur * leg.tibia * np.cos(sweep[0, 2]))
assert feet.shape == (50, 3) and np.allclose(L, L_expected)
print("tutorial 01: all checkpoints passed")
