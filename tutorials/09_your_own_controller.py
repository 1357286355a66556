# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # 09 · Your own controller, in one file
#
# A controller is pure logic: an `Observation` (the readings, the pose, the goal, each
# sensor's geometry) in, a `MotionCommand` out. hexakit runs any class that has
#
# - `name` and `summary`, class attributes (for `--controller NAME` and
#   `hexakit controllers`);
# - `Params`, a frozen dataclass of its parameters with their units in the names and
#   their checks in `__post_init__` (raising `InputError`); its fields are the keys a
#   scenario's `[controller]` table and `--param KEY=VALUE` may set;
# - a constructor taking one `Params`, and `reset()`, `decide(obs)`, `state`.
#
# Here is a Braitenberg vehicle (V. Braitenberg, *Vehicles*, 1984, vehicle 3b, "the
# explorer"): each side's nearest reading pushes the robot's heading away from that
# side, more the nearer it is, on top of steering for the goal. It is one screen long.

# %%
import dataclasses
import math
import os
import tempfile
from pathlib import Path
from unittest import mock

import matplotlib.pyplot as plt
import numpy as np

from hexakit.errors import InputError
from hexakit.gait import MotionCommand
from hexakit.iwa import GAIT_LIMITS, Observation, goal_distance, heading_error
from hexakit.iwa.registry import CONTROLLERS, make_controller
from hexakit.sim import Simulation, controller_for, metrics
from hexakit.world import load_scenario

OUT = Path(os.environ.get("HEXAKIT_TUTORIAL_OUT") or tempfile.mkdtemp(prefix="hexakit-tutorial-"))
OUT.mkdir(parents=True, exist_ok=True)  # $HEXAKIT_TUTORIAL_OUT may name a folder not made yet


@dataclasses.dataclass(frozen=True)
class BraitenbergParams:
    """Parameters of the Braitenberg explorer.

    Attributes
    ----------
    speed_mps : float, m/s
        Forward speed when nothing is near.
    turn_rate_radps : float, rad/s
        The largest turn rate it asks for.
    heading_gain_per_s : float, 1/s
        Turn rate per radian of heading error toward the goal.
    repulsion_radps_per_m : float, rad/(s·m)
        Turn rate away from a side per metre its nearest reading is inside the range.
    """

    speed_mps: float = 0.08
    turn_rate_radps: float = 0.5
    heading_gain_per_s: float = 1.0
    repulsion_radps_per_m: float = 2.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"BraitenbergParams.{f.name} must be positive, got {v!r}")
        if (
            self.speed_mps > GAIT_LIMITS.max_vx_mps
            or self.turn_rate_radps > GAIT_LIMITS.max_wz_radps
        ):
            raise InputError("BraitenbergParams: beyond what the gait does unscaled")


class Braitenberg:
    """Vehicle 3b: steer for the goal, turn away from the nearer side, slow down ahead."""

    name = "braitenberg"
    summary = "a Braitenberg explorer: repelled by each side in proportion to nearness"
    Params = BraitenbergParams

    def __init__(self, params: BraitenbergParams | None = None) -> None:
        self.params = params if params is not None else BraitenbergParams()
        self.reset()

    def reset(self) -> None:
        self._state = "EXPLORE"

    @property
    def state(self) -> str:
        return self._state

    def decide(self, obs: Observation) -> MotionCommand:
        p = self.params
        if goal_distance(obs) <= obs.goal[2]:
            self._state = "AT_GOAL"
            return MotionCommand.stop()
        near = {"right": obs.range_m, "left": obs.range_m}
        for s, d in zip(obs.sensor_geometry(), obs.distances, strict=True):
            if s.bearing_rad < 0:  # the sensor looks to the right (body frame, REP 103)
                near["right"] = min(near["right"], d)
            elif s.bearing_rad > 0:
                near["left"] = min(near["left"], d)
        # away from the right is a left turn (+), away from the left a right turn (-)
        push = p.repulsion_radps_per_m * (
            (obs.range_m - near["right"]) - (obs.range_m - near["left"])
        )
        wz = float(
            np.clip(
                p.heading_gain_per_s * heading_error(obs) + push,
                -p.turn_rate_radps,
                p.turn_rate_radps,
            )
        )
        front = obs.reading("front")
        vx = p.speed_mps * min(1.0, max(0.0, (front - 0.3) / 0.5))  # slow, then stop, ahead
        self._state = "EXPLORE" if abs(push) < 0.05 else "AVOID"
        return MotionCommand(vx=vx, wz=wz)


# %% [markdown]
# ## Test it on made-up readings first
# The rules are plain to check: all clear walks straight on; an obstacle on the right
# turns it left; one dead ahead stops it walking (it still turns).

# %%
names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")


def see(**d: float) -> Observation:
    return Observation(
        0.0, np.array([d.get(n, 1.0) for n in names]), names, (0, 0, 0), (5.0, 0.0, 0.25)
    )


b = Braitenberg()
clear, right, ahead = b.decide(see()), b.decide(see(R2=0.4)), b.decide(see(front=0.25, R1=0.3))
print(clear, right, ahead, sep="\n")

# %% [markdown]
# ## Register it, and every part of hexakit can run it
# In the package, adding a controller is one new file in `hexakit/iwa/` and one line in
# `CONTROLLERS` in `hexakit/iwa/registry.py`:
#
#     CONTROLLERS = {..., Braitenberg.name: Braitenberg}
#
# Here we add it for this tutorial only (`mock.patch.dict` takes it out again). Once
# registered, `make_controller`, scenario files (`[controller] name = "braitenberg"`,
# `speed_mps = 0.06`) and `hexakit run --controller braitenberg --param speed_mps=0.06`
# all know it, and a wrong key is refused with what is allowed.

# %%
with mock.patch.dict(CONTROLLERS, {Braitenberg.name: Braitenberg}):
    mine = make_controller("braitenberg", {"speed_mps": 0.06})
    print(type(mine).__name__, mine.params)
    try:
        make_controller("braitenberg", {"speed": 0.06})
    except InputError as e:
        refused = str(e)
    print(refused)
    sc = load_scenario("front")
    log = Simulation(sc, controller_for(sc, "braitenberg")).run(60.0)
m = metrics(log)
print(
    f"front: reached {m['reached_goal']} in {m['time_to_goal_s']} s, collisions {m['collisions']}"
)

fig, ax = plt.subplots(figsize=(6, 3))
for ob in sc.obstacles:
    ring = np.vstack([ob.outline(), ob.outline()[:1]])
    ax.fill(ring[:, 0], ring[:, 1], color="0.8", ec="k")
ax.plot(log.pose[:, 0], log.pose[:, 1], "b-")
ax.plot(*sc.goal[:2], "g*", ms=14)
ax.set(
    aspect="equal", title="the Braitenberg explorer, scene front", xlabel="x [m]", ylabel="y [m]"
)
fig.savefig(OUT / "09_braitenberg.png", dpi=70)

# %% [markdown]
# ## Checkpoints

# %%
assert clear == MotionCommand(vx=0.08) and right.wz > 0 and ahead.vx == 0.0
assert "braitenberg" not in CONTROLLERS  # the tutorial left the registry as it was
assert "speed" in refused and "speed_mps" in refused
assert m["collisions"] == 0
print("tutorial 09: all checkpoints passed")
