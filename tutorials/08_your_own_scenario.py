# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 08 · Your own scenario: write it, run it, draw it, and test the IWA on random fields
#
# A scenario is a small TOML file: the start, the goal, the obstacles (boxes, circles,
# convex polygons, each with a height), and optional tables for the arena, the gait, the
# sensors and the controller. Metres and seconds; degrees only in `*_deg` keys. The same
# format describes the built-in scenes (`hexakit/world/scenarios/*.toml`).

# %%
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.plots.common import save
from hexakit.plots.figures import Run, fig9_trajectories, fig12_feet_x, sensors
from hexakit.sim import Simulation, metrics, run_batch
from hexakit.world import ScenarioError, load_scenario
from hexakit.world.fields import random_field

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

(OUT / "slalom.toml").write_text("""
name = "slalom"
duration_s = 120.0

[start]
x = 0.0
y = 0.0
heading_deg = 0.0

[goal]
x = 4.0
y = 0.0
radius = 0.25

[[obstacles]]
kind = "circle"
x = 1.2
y = 0.1
radius = 0.2
height = 0.3

[[obstacles]]
kind = "box"
x = 2.4
y = -0.2
width = 0.3
depth = 0.6
yaw_deg = 30.0
height = 0.3

[gait]
name = "tripod"
cycle_time_s = 1.0

[controller]
name = "iwa"
speed_mps = 0.1
""")
scenario = load_scenario(OUT / "slalom.toml")
print(scenario.name, "with", len(scenario.obstacles), "obstacles, from", scenario.source)

# %% [markdown]
# A mistake in the file is refused with a message that names the file and the key:

# %%
text = (OUT / "slalom.toml").read_text()
(OUT / "broken.toml").write_text(text.replace("radius = 0.2\nheight", "radius = -0.2\nheight"))
try:
    load_scenario(OUT / "broken.toml")
except ScenarioError as err:
    print("refused:", err)
    refusal = str(err)

# %% [markdown]
# ## Run it and draw its figures
# (From the shell: `hexakit run slalom.toml --log slalom.npz` and `hexakit figures`.)

# %%
log = Simulation(scenario).run()
m = metrics(log)
print(
    {
        k: m[k]
        for k in (
            "reached_goal",
            "time_to_goal_s",
            "path_length_m",
            "collisions",
            "min_clearance_m",
        )
    }
)
save(fig9_trajectories({"slalom": Run(scenario, log)}), OUT / "08_trajectory.png")
save(fig12_feet_x(log), OUT / "08_feet_x.png")
save(sensors(log), OUT / "08_sensors.png")

# %% [markdown]
# ## A batch of random fields
# `random_field(seed, n_obstacles=...)` scatters boxes and circles between the start and
# the goal and keeps only fields a robot of this size can get through (a grid planner
# checks). Here the success rate against the number of obstacles, on a few seeds.

# %%
counts = (2, 4, 6)
seeds = range(1)  # raise this for a real measurement (benchmarks/bench_iwa.py runs 200)
rate: list[float] = []
collisions: list[int] = []
jobs = [(n, random_field(s, n_obstacles=n, length_m=3.0)) for n in counts for s in seeds]
logs = run_batch([field for _, field in jobs])  # every field stepped together
for n in counts:
    results = [metrics(log) for (k, _), log in zip(jobs, logs, strict=True) if k == n]
    rate.append(float(np.mean([r["reached_goal"] for r in results])))
    collisions.append(sum(r["collisions"] for r in results))
    print(f"{n} obstacles: {rate[-1]:.0%} reached, collisions {collisions[-1]}")
fig, ax = plt.subplots(figsize=(5, 3))
ax.plot(counts, np.array(rate) * 100, "o-")
ax.set(
    xlabel="obstacles in the field",
    ylabel="goal reached [%]",
    ylim=(0, 105),
    title=f"IWA success on {len(seeds)} seeds per count",
)
fig.savefig(OUT / "08_success.png", dpi=80)

# %% [markdown]
# ## Checkpoints

# %%
assert "broken.toml" in refusal and "obstacles[0].radius" in refusal
assert m["reached_goal"] and m["collisions"] == 0
assert (OUT / "08_trajectory.png").stat().st_size > 0
assert sum(collisions) == 0
assert rate[0] == 1.0  # the sparsest field is walked; denser ones may fail (see bench_iwa)
print("tutorial 08: all checkpoints passed")
