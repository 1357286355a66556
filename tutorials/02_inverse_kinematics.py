# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 02 · Inverse kinematics: from a foot target to three joint angles
#
# Walking is planned in foot positions; servos want angles. The paper solves the leg
# in closed form (Eq. 4–10). Look at the leg from above, then in its vertical plane:
#
# * from above, the coxa must point at the foot: **θ1 = atan2(y, x)** (Eq. 4);
# * in the vertical plane, the femur joint, knee and foot make a triangle with sides
#   Lf, Lt and **L** — the distance from the femur joint to the foot (Eq. 9):
#   `L = √(Zoffset² + (L1 − Lc)²)`, with `L1 = √(x² + y²)` and Zoffset = z;
# * the law of cosines gives the knee's inner angle Φ (Eq. 10) and the angle q2 between
#   the femur and the line to the foot (Eq. 8); q1 is that line's elevation (Eq. 7);
# * θ2 = q1 + q2 (Eq. 5) and θ3 = Φ − 180° (Eq. 6): the knee-up solution.

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.geometry import phantomx
from hexakit.kinematics import (
    UnreachableError,
    leg_fk,
    leg_ik,
    reachable,
    sample_workspace,
    within_limits,
)

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

leg = phantomx().legs[0]
target = np.array([0.15, 0.03, -0.09])  # metres, leg frame
q = leg_ik(target, leg)
print("joint angles [deg]:", np.degrees(q).round(3))
print("back through FK   :", leg_fk(q, leg).round(9))

# %% [markdown]
# ## The reach triangle
# A triangle with sides Lf, Lt, L exists only if |Lf − Lt| ≤ L ≤ Lf + Lt. Outside that
# band the arguments of acos in Eq. 8 and 10 leave [−1, 1]: the point is out of reach.
# hexakit refuses such a target with an `UnreachableError` that says which point,
# how far it is and what range is allowed.

# %%
lo, hi = leg.reach_range
print(f"L must lie in [{lo:.3f}, {hi:.3f}] m")
try:
    leg_ik([[0.15, 0.0, -0.09], [0.45, 0.0, 0.0]], leg)
except UnreachableError as err:
    print("refused:", err)
    refused_message = str(err)

# %% [markdown]
# Ask first with `reachable`, which returns a mask and never raises. Reach says nothing
# of the servos' limits: `within_limits` checks those, and `leg_ik(..., check_limits=True)`
# raises a `JointLimitError` instead of returning an angle the servo cannot take.

# %%
candidates = np.array([[0.15, 0.0, -0.09], [0.45, 0.0, 0.0], [-0.05, 0.2, -0.05]])
mask = reachable(candidates, leg)
print("reachable:", mask)
print("within limits:", within_limits(leg_ik(candidates[mask], leg), leg))

# %% [markdown]
# ## The workspace
# Sampling joint angles inside the limits and running FK shows every place the foot
# can go; the gait uses this to cap its step length.

# %%
q_ws, p_ws = sample_workspace(leg, 20_000, np.random.default_rng(0))
fig, axes = plt.subplots(1, 2, figsize=(9, 4))
axes[0].scatter(p_ws[:, 0], p_ws[:, 1], s=0.3, alpha=0.3)
axes[0].set(title="from above", xlabel="x [m]", ylabel="y [m]", aspect="equal")
axes[1].scatter(np.hypot(p_ws[:, 0], p_ws[:, 1]), p_ws[:, 2], s=0.3, alpha=0.3)
axes[1].set(
    title="in the leg's plane", xlabel="horizontal reach L1 [m]", ylabel="z [m]", aspect="equal"
)
fig.suptitle("PhantomX leg workspace within its joint limits")
fig.savefig(OUT / "02_workspace.png", dpi=80)

# %% [markdown]
# ## Checkpoints

# %%
assert np.allclose(leg_fk(q, leg), target, atol=1e-12)
assert q[2] <= 0  # knee up
assert "p[1]" in refused_message and "reachable range" in refused_message
assert list(mask) == [True, False, True]
assert np.allclose(leg_ik(p_ws, leg), q_ws, atol=1e-6)  # every workspace sample round-trips
print("tutorial 02: all checkpoints passed")
