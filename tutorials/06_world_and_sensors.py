# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 06 · The 2.5D world, the seven sensors, and how the body really moves
#
# The plane (x, y, yaw) is a pymunk rigid-body world seen from above; heights come from
# the kinematics. Obstacles are extruded shapes with a height; a proximity sensor is
# mounted at a height and sees only taller obstacles. The robot collides as a circle
# that holds its body and feet.
#
# The body moves because its stance feet push: every tick, the actual joint angles
# (after PID and servo) go through forward kinematics, and a rigid 2D fit of the stance
# feet between two ticks says how the body moved. pymunk then moves the body by that
# twist, unless an obstacle is in the way.

# %%
import math
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hexakit.gait import MotionCommand
from hexakit.geometry import phantomx
from hexakit.iwa import Observation
from hexakit.kinematics.body import neutral_feet
from hexakit.kinematics.contact import rest_on_ground
from hexakit.sim import Simulation, controller_for, fit_rigid_2d, load, metrics
from hexakit.world import Box, Circle, ProximitySensors, World, paper_layout, parse_scenario
from hexakit.world.sensors import side_extras

# Every file this tutorial writes goes under OUT: $HEXAKIT_TUTORIAL_OUT, or a new
# temporary folder (printed), never the folder you run it from.
OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet
print("writing figures to", OUT)

robot = phantomx()
obstacles = (
    Box(1.0, 0.2, 0.3, 0.8, math.radians(15), 0.3),
    Circle(0.1, -0.75, 0.2, 0.3),
    Box(-0.2, 0.7, 0.6, 0.2, 0.0, 0.05),
)  # the last is only 5 cm tall
world = World(robot, obstacles)
sensors = ProximitySensors(paper_layout(robot))
readings = sensors.read(world)
for name, r in zip(sensors.names, readings, strict=True):
    print(f"{name:<5} {r.distance:.3f} m  obstacle {r.obstacle}")

# %% [markdown]
# ## The readings drawn as rays
# The low box on the left is not seen: the sensors sit 10 cm up.

# %%
fig, ax = plt.subplots(figsize=(6, 6))
for ob in obstacles:
    ring = np.vstack([ob.outline(), ob.outline()[:1]])
    ax.fill(ring[:, 0], ring[:, 1], color="0.8" if ob.height > 0.1 else "0.93", ec="k")
ax.add_patch(plt.Circle((0, 0), world.radius, fill=False, ls="--", color="tab:blue"))
x0, y0, yaw0 = world.pose
for mount, r in zip(sensors.mounts, readings, strict=True):
    sx = x0 + mount.x * math.cos(yaw0) - mount.y * math.sin(yaw0)
    sy = y0 + mount.x * math.sin(yaw0) + mount.y * math.cos(yaw0)
    a = yaw0 + mount.yaw
    colour = plt.cm.RdYlGn(r.distance / mount.range_m)
    ax.plot(
        [sx, sx + r.distance * math.cos(a)], [sy, sy + r.distance * math.sin(a)], color=colour, lw=2
    )
    ax.text(
        sx + (r.distance + 0.05) * math.cos(a), sy + (r.distance + 0.05) * math.sin(a), mount.name
    )
ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="The seven proximity sensors")
fig.savefig(OUT / "06_sensors.png", dpi=80)

# %% [markdown]
# ## Stance odometry
# Three feet fixed on the ground, seen from a body that moved 1 cm forward and turned
# 1°: the rigid fit gets the motion back.

# %%
feet = np.array([[0.2, -0.15], [-0.2, -0.15], [0.0, 0.22]])
dx, dy, dth = 0.01, 0.0, math.radians(1.0)
c, s = math.cos(dth), math.sin(dth)
feet_after = (feet - [dx, dy]) @ np.array([[c, -s], [s, c]])
print("recovered motion:", np.round(fit_rigid_2d(feet, feet_after), 6))

# %% [markdown]
# ## A walk into a wall
# A test controller that always says "forward, fast": the gait clips the command to the
# fastest reachable stride, the body stops at the wall, and the contact is recorded.


# %%
class AlwaysForward:
    name = "always-forward"
    state = "FORWARD"

    def reset(self) -> None:
        pass

    def decide(self, obs: Observation) -> MotionCommand:
        return MotionCommand.forward(1.0)


scene = parse_scenario(
    """
name = "wall"
duration_s = 8.0
[start]
x = 0.0
y = 0.0
[goal]
x = 3.0
y = 0.0
[[obstacles]]
kind = "box"
x = 1.0
y = 0.0
width = 0.1
depth = 2.0
height = 0.3
""",
    "tutorial",
)
log = Simulation(scene, AlwaysForward()).run()
m = metrics(log)
print(
    {k: m[k] for k in ("collisions", "min_clearance_m", "path_length_m", "rms_tracking_error_deg")}
)

fig, axes = plt.subplots(2, 1, figsize=(7, 4), sharex=True)
axes[0].plot(log.t, log.pose[:, 0])
axes[0].axhline(0.95 - world.radius, ls=":", color="k", label="robot touches the wall")
axes[0].set(ylabel="body x [m]")
axes[0].legend()
axes[1].plot(log.t, log.twist[:, 0], label="odometry (from the feet)")
axes[1].plot(log.t, np.gradient(log.pose[:, 0], log.t), label="body in the world")
axes[1].set(xlabel="time [s]", ylabel="vx [m/s]")
axes[1].legend()
fig.savefig(OUT / "06_wall.png", dpi=80)

# %% [markdown]
# The dips in the odometry at every half cycle are the tripods changing over: for a tick
# or two only the feet that support the body at both ends of the tick are fitted, and
# the landing ones are still settling. After the wall is reached the feet keep walking
# and slipping, and the body stays put.

# %% [markdown]
# ## Contact, heights and terrain
# The body rests on its lowest feet: each tick, `rest_on_ground` finds the face of the
# feet's lower convex hull (each foot over the ground under it) that the vertical through
# the centre of mass meets. The feet on it support the body and give its height, roll
# and pitch. In the neutral stance on flat ground, mid-stance, that is a tripod.
#
# Obstacles have a z-range (`z_min` to `height`), the ground a height (`[terrain]`), and
# the body a height band: pymunk blocks the body only with obstacles inside its band.
# On the built-in `ramp` the body pitches with the 10° slope and keeps its height over
# the local ground; on `table` the extended IWA crouches (its rule B5) and walks under a
# table that the standing robot's knees would hit.

# %%
stance = neutral_feet(robot).copy()
stance[[1, 3, 5], 2] += 0.02  # one tripod lifted 2 cm: the other carries the body
rest = rest_on_ground(stance, (0.0, 0.0, 0.0), lambda x, y: np.zeros(np.shape(x)))
print("supporting feet:", rest.support.astype(int), " body height:", round(float(rest.height_m), 3))

ramp_sc = load("ramp")
ramp_log = Simulation(ramp_sc, controller_for(ramp_sc)).run()
on_slope = (ramp_log.pose[:, 0] > 1.3) & (ramp_log.pose[:, 0] < 1.7)
pitch_deg = float(np.degrees(np.abs(ramp_log.pose[on_slope, 4])).mean())
above = ramp_log.pose[:, 2] - ramp_sc.terrain.height_at(ramp_log.pose[:, 0], ramp_log.pose[:, 1])
print(
    f"ramp: reached {ramp_log.metrics()['reached_goal']}, pitch on the slope {pitch_deg:.1f}°, "
    f"body {above[100:].min():.3f}–{above[100:].max():.3f} m over the ground"
)

table_sc = load("table")
table_log = Simulation(table_sc, controller_for(table_sc)).run()
postures = [e["to_mode"] for e in table_log.events if e["cause"].startswith("B5")]
print("table:", table_log.metrics()["collisions"], "collisions, postures", postures)

# %% [markdown]
# The paper's side sensors are level at 0.10 m: L2 missed the 5 cm box above, which the
# robot can no more step over (its highest step is 4.6 cm) than walk through. To go round
# what it can neither step over nor crouch under, each side sensor also looks at 0.04 m
# and 0.16 m, the heights at which the front beams prove a step or a crouch (`L2_foot`,
# `L2_crouch`: `[sensors] extra_sides`, on by themselves in a scene with something under
# or over 0.10 m), and the extended IWA follows the nearest of the three. So it goes
# round a 9 cm bar (`hexakit run high-bar`) and an overhang from 0.13 m
# (`hexakit run low-overhang`) as it goes round a wall.

# %%
paper = paper_layout(robot)
with_sides = ProximitySensors(paper + side_extras(paper))
seen = dict(zip(with_sides.names, with_sides.distances(world), strict=True))
print(", ".join(f"{n} {seen[n]:.2f} m" for n in ("L2", "L2_foot", "L2_crouch")))

# %% [markdown]
# ## Checkpoints

# %%
assert readings[0].distance < 1.0 and readings[2].distance < 1.0  # front and R2 see obstacles
assert readings[5].distance == 1.0  # L2 does not see the 5 cm box
assert np.allclose(fit_rigid_2d(feet, feet_after), (dx, dy, dth), atol=1e-12)
# At the wall the feet cannot step on (their footholds in the wall are refused), so the
# push comes and goes and the body touches the wall a few times: every touch is the wall.
assert m["collisions"] >= 1 and abs(log.pose[-1, 0] - (0.95 - world.radius)) < 3e-3
assert log.twist[-100:, 0].mean() > 0.1  # the feet still walk while the body is held at the wall
assert rest.support.tolist() == [True, False, True, False, True, False]  # the lower tripod
assert ramp_log.metrics()["reached_goal"] and 8.0 < pitch_deg < 11.0
assert "CROUCH" in postures and table_log.metrics()["collisions"] == 0
assert seen["L2"] == 1.0 and seen["L2_foot"] < 1.0  # the 5 cm box, seen at 0.04 m
print("tutorial 06: all checkpoints passed")
