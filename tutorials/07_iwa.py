# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 07 · The Intelligent Walking Algorithm: the paper's, then what it lacks
#
# Seven proximity readings in, one motion command out. The paper's terms: **D** the front
# distance, **Dmin** the smallest acceptable front distance, **Dcr** the critical one,
# **DR1–3 / DL1–3** the right and left side sensors front to rear, **Dsmin** the smallest
# acceptable side distance.
#
# We meet the algorithm twice. First exactly as the paper states it (`iwa-paper`, the
# file `hexakit/iwa/paper.py`, rules R0–R4). Then the extended IWA (`iwa`,
# `hexakit/iwa/algorithm.py`), which adds four things, each behind its own switch, each
# answering a failure of the paper's rules that we will see happen.
#
# ## The paper's rules, one at a time, on made-up readings
# No world, no physics: a controller is pure logic, so we can hand it any readings.

# %%
import dataclasses
import math
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.iwa import IWA, IWAParams, Observation, PaperIWA
from hexakit.sim import Simulation, controller_for, metrics, run_batch
from hexakit.world import load_scenario, parse_scenario
from hexakit.world.fields import random_field

OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
QUICK = os.environ.get("HEXAKIT_TUTORIAL_QUICK") == "1"  # the test suite's short version

p = PaperIWA().params
print(f"Dmin = {p.d_min_m} m, Dcr = {p.d_cr_m} m, Dsmin = {p.ds_min_m} m")
names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")


def reading(**d: float) -> np.ndarray:
    return np.array([d.get(n, 1.0) for n in names])


def first_decision(controller: PaperIWA, readings: dict[str, float]) -> tuple[str, str]:
    """Reset the controller, give it one observation; its path of modes and command."""
    controller.reset()
    obs = Observation(0.0, reading(**readings), names, (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
    cmd = controller.decide(obs)
    path = " > ".join(e.to_mode for e in controller.events) or controller.state
    return path, f"vx={cmd.vx:+.2f} vy={cmd.vy:+.2f} wz={cmd.wz:+.2f}"


cases = {
    "R4 all clear": {},
    "R2 front blocked, right nearer": {"front": 0.4, "R1": 0.5},
    "R2 front blocked, left nearer": {"front": 0.4, "L3": 0.5},
    "R2 front blocked, both free": {"front": 0.4},
    "R1 front critical": {"front": 0.2},
    "R3 right side too close": {"R2": 0.15},
}
paper = PaperIWA()
rules = {}
for label, readings in cases.items():
    path, cmd = first_decision(paper, readings)
    rules[label] = path
    print(f"{label:<32} -> {path:<22} {cmd}")

# %% [markdown]
# R2 is a *halt and assess*: the robot stops for one sensor period, compares the nearest
# obstacle on each side, min(DR1..DR3) against min(DL1..DL3), and turns toward the freer
# side. That halt is a mode of its own (ASSESS), and every change of mode is an event
# with its cause:

# %%
first_decision(paper, {"front": 0.4, "R1": 0.5})
for e in paper.events:
    print(f"t={e.t_s:.2f} s  {e.from_mode} -> {e.to_mode}: {e.cause}")

# %% [markdown]
# ## The paper's IWA on the paper's scenes (Fig. 8 and 9)
# Front alone: both sides free, so the robot turns to its default side, left. Front and
# right: the right is nearer, it turns left. Front and left: it turns right. After each
# turn, R4 steers it back to the goal; the side rule R3 keeps it off the obstacle's flank.


# %%
def draw(ax: plt.Axes, sc: object, log: object, title: str) -> None:
    for ob in sc.obstacles:  # type: ignore[attr-defined]
        ring = np.vstack([ob.outline(), ob.outline()[:1]])
        ax.fill(ring[:, 0], ring[:, 1], color="0.8", ec="k")
    ax.plot(log.pose[:, 0], log.pose[:, 1], "b-", lw=1)  # type: ignore[attr-defined]
    ax.plot(*sc.goal[:2], "g*", ms=14)  # type: ignore[attr-defined]
    ax.set(aspect="equal", title=title, xlabel="x [m]", ylabel="y [m]")


scenes = ["front-left"] if QUICK else ["front", "front-right", "front-left", "multi"]
first_turn = {}
fig, axes = plt.subplots(1, len(scenes), figsize=(4 * len(scenes), 4), squeeze=False)
for ax, name in zip(axes[0], scenes, strict=True):
    sc = load_scenario(name)
    c = controller_for(sc, "iwa-paper")
    log = Simulation(sc, c).run()
    m = metrics(log)
    first_turn[name] = next(e.to_mode for e in c.events if e.to_mode.startswith("TURN_"))
    draw(ax, sc, log, f"iwa-paper, {name}: {m['time_to_goal_s']} s")
    print(
        f"{name:<12} reached {m['reached_goal']}, collisions {m['collisions']}, first turn "
        f"{first_turn[name]}, {len(c.events)} mode changes"
    )
fig.tight_layout()
fig.savefig(OUT / "07_paper_scenes.png", dpi=70)

# %% [markdown]
# ## What the paper's rules cannot do: a dead end
# A U of three boxes opens toward the robot, the goal behind it. The paper's robot walks
# in, turns away from the back wall, and R4 turns it straight back toward the goal: it
# dithers in the U (the paper, §5: "slow escapes in confined spaces"). The extended IWA
# gets out.

# %%
DEAD_END = """
name = "dead end"
duration_s = 110.0
[start]
x = 0.0
y = 0.0
[goal]
x = 3.5
y = 0.0
[[obstacles]]
kind = "box"
x = 2.0
y = 0.0
width = 0.1
depth = 1.7
height = 0.3
[[obstacles]]
kind = "box"
x = 1.45
y = 0.8
width = 1.0
depth = 0.1
height = 0.3
[[obstacles]]
kind = "box"
x = 1.45
y = -0.8
width = 1.0
depth = 0.1
height = 0.3
"""
dead_end = parse_scenario(DEAD_END, "tutorial")
u = {}
fig, axes = plt.subplots(1, 2, figsize=(9, 4))
pair = ["iwa-paper", "iwa"]
both = run_batch([dead_end, dead_end], [controller_for(dead_end, n) for n in pair])
for ax, name, log in zip(axes, pair, both, strict=True):
    u[name] = metrics(log)
    draw(ax, dead_end, log, f"{name}: reached {u[name]['reached_goal']}")
fig.tight_layout()
fig.savefig(OUT / "07_dead_end.png", dpi=70)
print({k: (v["reached_goal"], v["time_to_goal_s"]) for k, v in u.items()})

# %% [markdown]
# ## The additions, each with what it fixes
# Each is a switch in `IWAParams`; with all four off, `iwa` is `iwa-paper` decision for
# decision (a test checks it on random readings).
#
# **B1 · boundary following** (`boundary_following`). After R2's turn the robot keeps
# the obstacle on its side at `follow_distance_m` instead of turning straight back into
# it. It leaves only when nearer the goal than where it met the obstacle (the hit point),
# back on the start–goal line with the way to the goal clear (Bug2's leave point), or
# with the goal on the free side. That is what got it out of the dead end above. And
# when the followed side sees nothing for `lost_time_s` (or the robot has turned
# `lost_turn_deg` without seeing it), the boundary is lost and the robot heads for the
# goal again: circling in open space, a bug of an earlier version, cannot happen.

# %%
iwa = IWA()
t, yaw = 0.0, 0.0
iwa.decide(Observation(t, reading(front=0.4), names, (0, 0, yaw), (5.0, 0.0, 0.25)))
while not iwa.state.startswith("FOLLOW"):  # turn left in place until the face is beside
    t, yaw = t + 0.05, yaw + 0.025
    near = reading(front=0.4 + yaw / 4, R1=0.35, R2=0.4)
    iwa.decide(Observation(t, near, names, (0, 0, yaw), (5.0, 0.0, 0.25)))
while iwa.state.startswith("FOLLOW"):  # then the obstacle vanishes: an open field
    t = t + 0.05
    yaw += iwa.decide(Observation(t, reading(), names, (0, 0, yaw), (5.0, 0.0, 0.25))).wz * 0.05
print(f"t={t:.2f} s:", iwa.events[-1].cause, "->", iwa.state)

# %% [markdown]
# **B2 · the no-progress escape** (`no_progress_escape`). If the robot has neither come
# `progress_step_m` nearer the goal nor left a disc of `stuck_radius_m` for
# `stuck_time_s`, it backs off and follows the boundary the other way round. Walking
# along a long wall away from the goal is progress (it leaves the disc), so a deep dead
# end is not abandoned halfway: a watchdog counting only the distance to the goal would
# turn the robot back into the U while it walks out along an arm.
#
# **B3 · rear-aware reversing** (`rear_aware_reversing`). R1 walks backward blind (the
# paper, §5: "no obstacle avoidance while walking backward"). With B3 the reversal stops
# as soon as DR3 or DL3 (or a rear sensor) sees something close.

# %%
for cls in (PaperIWA, IWA):
    c = cls()
    c.decide(Observation(0.0, reading(front=0.2), names, (0, 0, 0), (5.0, 0.0, 0.25)))
    cmd = c.decide(
        Observation(0.05, reading(front=0.2, R3=0.1), names, (0, 0, 0), (5.0, 0.0, 0.25))
    )
    print(
        f"{cls.name:<9} something 0.1 m behind-right while reversing: vx = {cmd.vx:+.2f}, {c.state}"
    )

# %% [markdown]
# **B4 · loop detection** (`loop_detection`). Coming back to an earlier hit point (within
# `loop_radius_m`) no nearer the goal means the robot is walking a loop: it follows the
# other way round; a second time at the same point, only the goal-line exit may end the
# follow (pure Bug2, which cannot loop).
#
# ## Ablation: each addition switched off, on a few random fields
# The fields are seeded (`random_field`); the benchmark `benchmarks/bench_iwa.py` runs
# 200 of them for every controller.

# %%
variants = {
    "iwa-paper": ("iwa-paper", {}),
    "iwa": ("iwa", {}),
    "iwa, no B1/B4": ("iwa", {"boundary_following": False, "loop_detection": False}),
    "iwa, no B2": ("iwa", {"no_progress_escape": False}),
    "iwa, no B3": ("iwa", {"rear_aware_reversing": False}),
    "iwa, no B4": ("iwa", {"loop_detection": False}),
}
seeds = [1008] if QUICK else list(range(1000, 1010))
if QUICK:  # the test suite's short version: the paper's rules against all of them
    variants = {k: variants[k] for k in ("iwa-paper", "iwa")}
table = {}
print(f"{'variant':<16} reached  collisions  mean time   ({len(seeds)} fields)")
fields = [dataclasses.replace(random_field(seed), duration_s=100.0) for seed in seeds]
# Every variant on every field at once: run_batch steps the runs together, each log its
# run's alone.
jobs = [(label, sc) for label in variants for sc in fields]
brains = [controller_for(sc, *variants[label]) for label, sc in jobs]
logs = run_batch([sc for _, sc in jobs], brains)
for label in variants:
    runs = [metrics(log) for (lab, _), log in zip(jobs, logs, strict=True) if lab == label]
    reached = [r for r in runs if r["reached_goal"]]
    mean_t = np.mean([r["time_to_goal_s"] for r in reached]) if reached else math.nan
    table[label] = (len(reached), sum(r["collisions"] for r in runs))
    print(f"{label:<16} {len(reached):>3}/{len(runs):<3} {table[label][1]:>8}   {mean_t:8.1f} s")

# %% [markdown]
# ## Checkpoints

# %%
assert rules["R4 all clear"] == "FORWARD"
assert rules["R2 front blocked, right nearer"] == "ASSESS > TURN_LEFT"
assert rules["R2 front blocked, left nearer"] == "ASSESS > TURN_RIGHT"
assert rules["R2 front blocked, both free"] == "ASSESS > TURN_LEFT"
assert rules["R1 front critical"] == "REVERSE"
assert rules["R3 right side too close"] == "SIDESTEP_LEFT"
fig9 = {"front": "TURN_LEFT", "front-right": "TURN_LEFT", "front-left": "TURN_RIGHT"}
assert all(first_turn[n] == fig9[n] for n in first_turn if n in fig9)
assert not u["iwa-paper"]["reached_goal"] and u["iwa"]["reached_goal"]
assert u["iwa"]["collisions"] == 0
assert iwa.state == "FORWARD" and iwa.events[-1].cause.startswith("B1 lost")
assert table["iwa"] == (len(seeds), 0)
assert IWAParams().boundary_following  # every addition is on by default
print("tutorial 07: all checkpoints passed")
