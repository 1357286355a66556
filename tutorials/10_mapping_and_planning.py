# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 10 · Mapping and planning: a map from seven sensors, a plan on it, and a dead end
#
# The IWA reacts to what its sensors see now; it cannot know it has been somewhere
# before. The **navigator** (`hexakit/iwa/navigator.py`) remembers: it builds an
# occupancy grid from the same seven readings (`hexakit/mapping/grid.py`,
# `hexakit/mapping/cones.py`), plans on it with D* Lite (`hexakit/mapping/planning.py`),
# follows the plan, and keeps the IWA's Dcr / Dmin / Dsmin rules underneath as a safety
# layer.
#
# Every figure goes to `OUT` (a fresh temporary folder unless `HEXAKIT_TUTORIAL_OUT`
# names one).

# %%
import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from hexakit.iwa.navigator import Navigator
from hexakit.mapping import OccupancyGrid
from hexakit.mapping.planning import INF, CostMap, DStarLite, astar
from hexakit.plots.common import save
from hexakit.plots.mapping import MapSnapshot, draw_map, map_snapshots
from hexakit.sim import Simulation, metrics
from hexakit.world import parse_scenario

OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
QUICK = bool(os.environ.get("HEXAKIT_TUTORIAL_QUICK"))

# %% [markdown]
# ## 1 · Rays into log-odds
# Each cell holds the log-odds of being occupied (0: unknown). A ray adds "free" to every
# cell it crosses before its measured point, "occupied" to the cell of the point when it
# hit something, and nothing beyond. Here one ray fan looks at a wall 1 m ahead from
# three poses.

# %%
grid = OccupancyGrid(cell_m=0.05)
bearings = np.radians(np.linspace(-30, 30, 25))
for x, y in [(0.0, -0.3), (0.2, 0.0), (0.4, 0.4)]:
    d = (1.0 - x) / np.cos(bearings)  # the wall's face is the line x = 1 m
    grid.update_rays((x, y, 0.0), np.zeros((25, 2)), bearings, d, np.ones(25, bool))
occupied_x = grid.centres()[0][np.nonzero(grid.logodds > 0)[0]]
print("occupied cells have centres at x =", sorted({float(round(v, 3)) for v in occupied_x}), "m")
assert np.allclose(occupied_x, 1.025)  # the cell [1.00, 1.05): exactly where the wall is

fig = Figure(figsize=(5, 4), layout="constrained")
ax = fig.subplots()
draw_map(ax, MapSnapshot(0.0, grid.probability(), grid.extent, np.zeros((0, 2))))
ax.set_title("a wall at x = 1 m, seen from three poses")
ax.set_xlim(-0.5, 1.5)
ax.set_ylim(-1.2, 1.2)
save(fig, str(OUT / "10_rays.png"))

# %% [markdown]
# ## 2 · Planning: inflate, then search; repair when the map changes
# The robot is a circle of 0.266 m: growing every occupied cell by that (plus a margin)
# lets the planner treat the robot as a point. Unknown cells cost more than free ones.
# D* Lite searches backward from the goal and, when cells change, repairs only what the
# change touched; its cost always equals a fresh A* search.

# %%
costmap = CostMap(robot_radius_m=0.266)
costmap.update(grid)
start, goal = grid.index_of((0.0, 0.0)), grid.index_of((1.8, 0.0))
start, goal = (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))
d = DStarLite(costmap.cost, start, goal, grid.cell_m)
first = d.plan()
print(f"plan around the wall: cost {first.cost:.2f}, {d.expansions} cells expanded")
cells = [(goal[0] - 12, b) for b in range(start[1] - 30, start[1] + 31)]
d.update_costs(cells, [INF] * len(cells))  # another wall appears
before = d.expansions
second = d.plan()
print(f"after a change: cost {second.cost:.2f}, {d.expansions - before} more cells expanded")
fresh = costmap.cost.copy()
for c in cells:
    fresh[c] = INF
assert abs(astar(fresh, start, goal, grid.cell_m).cost - second.cost) < 1e-9

# %% [markdown]
# ## 3 · The dead end
# A U open toward the robot, 1.5 m deep: from its mouth the 1 m sensors cannot see that it
# is closed. The goal is 1.2 m behind it. The navigator walks in (unknown looks cheap),
# maps the walls, the plan changes to go round, and it walks out and round.

# %%
U = """
name = "u-dead-end"
duration_s = 200.0
[start]
x = 0.0
y = 0.0
[goal]
x = 3.85
y = 0.0
radius = 0.25
[[obstacles]]
kind = "box"
x = 2.6
y = 0.0
width = 0.1
depth = 1.7
height = 0.3
[[obstacles]]
kind = "box"
x = 1.85
y = 0.8
width = 1.6
depth = 0.1
height = 0.3
[[obstacles]]
kind = "box"
x = 1.85
y = -0.8
width = 1.6
depth = 0.1
height = 0.3
"""
scene = parse_scenario(U, "u-dead-end")
nav = Navigator()
sim = Simulation(scene, nav)
snaps = []
every = 1000  # gait ticks (10 s) between snapshots
while sim.step():
    if sim.tick % every == 0:
        g = nav.grid
        snaps.append(MapSnapshot(sim.time_s, g.probability(), g.extent, nav.plan_xy()))
log = sim.log()
g = nav.grid
snaps.append(MapSnapshot(sim.time_s, g.probability(), g.extent, nav.plan_xy()))
m = metrics(log)
print(f"reached: {m['reached_goal']} in {m['time_to_goal_s']} s, collisions {m['collisions']}")
assert m["reached_goal"] and m["collisions"] == 0
for e in nav.events:
    print(f"  {e.t_s:6.2f} s  {e.from_mode:>14} → {e.to_mode:<14} {e.cause}")
shown = snaps[:: max(1, len(snaps) // 6)][:5] + [snaps[-1]]
fig = map_snapshots(
    shown, scene.obstacles, log.pose[:, :2], log.t, scene.goal, limits=(-0.6, 4.4, -2.0, 2.0)
)
save(fig, str(OUT / "10_dead_end.png"))

# %% [markdown]
# ## 4 · And the IWA?
# The reactive IWA follows the U's wall out with its boundary-following rule; it gets
# there too in this one, but it has no memory: run it on `tests/iwa/dead_end.toml` and on
# the random fields of `benchmarks/bench_mapping.py` to compare. (Skipped in the quick
# run of the test suite: it takes a while.)

# %%
if not QUICK:
    iwa = metrics(Simulation(scene).run())
    print(
        f"IWA: reached {iwa['reached_goal']} in {iwa['time_to_goal_s']} s, path {iwa['path_length_m']:.2f} m"
    )
print(
    f"navigator: reached {m['reached_goal']} in {m['time_to_goal_s']} s, "
    f"path {m['path_length_m']:.2f} m, {nav.replans} replans"
)
print("figures in", OUT)
