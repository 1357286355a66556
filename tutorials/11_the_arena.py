# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 11 · The arena: which controller is better, and how sure are we?
#
# One run says little: a controller that reaches the goal once may fail the next field.
# The arena (`hexakit/arena.py`, `hexakit bench` on the command line) runs every
# controller on the *same* seeded fields, one task per run, and makes one table. Here we
# run it from Python on a handful of fields, read the rows, and compute what the table
# says: the success rate with its 95% Wilson interval, the collisions, and the median
# path relative to the shortest collision-free path.
#
# From the shell, the same thing on 200 fields, both cores, is
#
#     hexakit bench --controllers iwa,iwa-paper,bug2,dwa,navigator --fields 200 --out bench
#
# and `--scheduler tcp://HOST:PORT` sends the same tasks to a Dask cluster.

# %%
import json
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from hexakit import arena
from hexakit.plots.arena import summary_figure

QUICK = os.environ.get("HEXAKIT_TUTORIAL_QUICK") == "1"  # the test suite's short version
# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (never the current one).
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing under", OUT)

# %% [markdown]
# ## Tasks: controllers × fields
#
# A field is `random:SEED` (five boxes and circles between a start and a goal 4 m away,
# always passable for the robot's circle) or a scenario file. In the quick version we use
# three short scenes of our own, so that the tutorial runs in seconds.

# %%
SHORT = """
name = "short {i}"
duration_s = {duration}
[start]
x = 0.0
y = 0.0
[goal]
x = {goal_x}
y = 0.0
[[obstacles]]
kind = "box"
x = 0.9
y = {y}
width = 0.3
depth = 0.4
height = 0.3
"""
if QUICK:
    scenes = []
    for i, (goal_x, y) in enumerate([(0.35, 0.9), (1.6, 0.0), (0.3, -0.8)]):
        path = OUT / f"short{i}.toml"
        path.write_text(SHORT.format(i=i, duration=6.0, goal_x=goal_x, y=y))
        scenes.append(str(path))
    tasks = arena.make_tasks(["iwa", "go-to-goal"], fields=0, scenes=scenes)
else:
    tasks = arena.make_tasks(["iwa", "iwa-paper", "go-to-goal"], fields=10, seed=0)
print(len(tasks), "tasks, e.g.", tasks[0].task_id)

# %% [markdown]
# ## Run them
#
# `run_arena` takes any `concurrent.futures` executor; by default a process pool.
# Each finished run is appended to `runs.csv` at once, so a killed sweep can go on with
# `resume=True`.

# %%
rows = arena.run_arena(tasks, OUT / "bench", jobs=1 if QUICK else 2)
for r in rows[:3]:
    print({k: r[k] for k in ("controller", "field", "reached", "time_s", "collisions")})

# %% [markdown]
# ## The table, and the interval
#
# With n runs and k successes, the success rate k/n is uncertain; the Wilson score
# interval says how much. With 3 fields, even 3/3 only tells us the rate is above 44%:
# that is why the README's table uses 200 fields.

# %%
table = arena.summary_table(rows)
for t in table:
    print(
        f"{t['controller']:<11} {t['reached']}/{t['runs']}  "
        f"95% interval {100 * t['ci_low']:.0f}-{100 * t['ci_high']:.0f}%  "
        f"collisions {t['collisions']}"
    )
print(arena.summary_markdown(rows))

# %%
ratios = [
    [float(r["path_ratio"]) for r in rows if r["controller"] == t["controller"] and r["path_ratio"]]
    for t in table
]
fig = summary_figure(table, ratios)
fig.savefig(OUT / "11_arena.png", dpi=80)
plt.close("all")

# %% [markdown]
# ## A sweep
#
# `--sweep KEY=START:STOP:COUNT` (or `KEY=A,B`) varies one controller's parameter; every
# grid point is a parameter set of its own in the table (the `params` column).

# %%
sweep = [arena.parse_sweep("speed_mps=0.06,0.1")]
swept = arena.make_tasks(["iwa"], fields=0, scenes=scenes[:1], sweeps=sweep) if QUICK else []
if swept:
    for t in arena.summary_table(arena.run_arena(swept, OUT / "sweep", jobs=1)):
        print(json.loads(t["params"]), "median time", t["median_time_s"], "s")

# %% [markdown]
# ## Checkpoints

# %%
ids = [r["task_id"] for r in rows]
assert len(ids) == len(set(ids)) == len(tasks)
assert {r["controller"] for r in rows} == {t.controller for t in tasks}
again = arena.read_runs(OUT / "bench" / "runs.csv")
assert sorted(r["task_id"] for r in again) == sorted(ids)
for t in table:
    assert t["ci_low"] <= t["success"] <= t["ci_high"]
if QUICK:
    iwa = {r["field"]: r for r in rows if r["controller"] == "iwa"}
    assert iwa[scenes[0]]["reached"] == "1" and iwa[scenes[0]]["collisions"] == "0"
print("checkpoints passed")
