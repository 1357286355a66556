# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 04 · Gaits: tripod, wave and ripple
#
# A gait says when each leg is on the ground. Over one cycle (phase 0 → 1), leg i is in
# **stance** while its own phase (φ − offsetᵢ) mod 1 is below the **duty factor**, and in
# **swing** the rest of the time. The paper walks with the **tripod**: {f1, f3, f5} and
# {f2, f4, f6} alternate, duty 0.5. The **wave** swings one leg at a time (duty 5/6) and
# the **ripple** two (duty 2/3).

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.gait import (
    RIPPLE,
    TRIPOD,
    WAVE,
    GaitConfig,
    GaitError,
    GaitGenerator,
    GaitTable,
    MotionCommand,
    stability_margin,
)
from hexakit.geometry import LEG_NAMES, phantomx

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

robot = phantomx()
for g in (TRIPOD, WAVE, RIPPLE):
    print(f"{g.name:<7} duty {g.duty:.3f}  offsets {np.round(g.offsets, 3)}")

# %% [markdown]
# ## Footfall diagrams: black is stance

# %%
fig, axes = plt.subplots(3, 1, figsize=(7, 5), sharex=True)
for ax, g in zip(axes, (TRIPOD, WAVE, RIPPLE), strict=True):
    phases, stance = g.footfall(240)
    ax.imshow(
        stance.T, aspect="auto", cmap="Greys", extent=(0, 1, 5.5, -0.5), interpolation="nearest"
    )
    ax.set_yticks(range(6), LEG_NAMES)
    ax.set_title(f"{g.name}: duty {g.duty:.2f}")
axes[-1].set_xlabel("gait phase (cycles)")
fig.tight_layout()
fig.savefig(OUT / "04_footfall.png", dpi=80)

# %% [markdown]
# ## A custom table is checked
# A table that would ever leave fewer than three feet down, or lift a whole side, is
# refused with a `GaitError` saying where in the cycle it fails.

# %%
try:
    GaitTable("two-by-two", offsets=(0.0, 0.0, 0.5, 0.5, 0.0, 0.5), duty=0.4)
except GaitError as err:
    print("refused:", err)
    refused = True

# %% [markdown]
# ## Walking: the gait generator turns a command into foot targets
# The stance feet move exactly opposite the body (so they never slide); the swing feet
# follow a cycloid to their next touch-down. Here we walk forward at 0.1 m/s with each
# gait and compute the static stability margin: the distance from the body centre to the
# edge of the support polygon of the stance feet.

# %%
margins = {}
for g in (TRIPOD, WAVE, RIPPLE):
    gait = GaitGenerator(robot, GaitConfig(table=g))
    outs = [gait.step(0.01, MotionCommand.forward(0.1)) for _ in range(300)]
    feet = np.array([o.feet for o in outs])
    stance = np.array([o.stance for o in outs])
    margins[g.name] = stability_margin(feet, stance)[100:]  # after the start-up cycle
    print(f"{g.name:<7} min stability margin {1000 * margins[g.name].min():.1f} mm")

fig, ax = plt.subplots(figsize=(7, 3))
for name, m in margins.items():
    ax.plot(np.arange(len(m)) * 0.01, 1000 * m, label=name)
ax.set(
    xlabel="time [s]",
    ylabel="stability margin [mm]",
    title="Static stability walking forward at 0.1 m/s",
)
ax.legend()
fig.savefig(OUT / "04_stability.png", dpi=80)

# %% [markdown]
# ## Checkpoints

# %%
assert refused
assert all(m.min() > 0 for m in margins.values())  # statically stable throughout
assert margins["wave"].min() >= margins["tripod"].min()  # more feet down, more margin
st = TRIPOD.stance(np.linspace(0, 1, 1000, endpoint=False) + 5e-4)
assert (st.sum(axis=1) == 3).all()
print("tutorial 04: all checkpoints passed")
