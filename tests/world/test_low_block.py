"""A low block across the path: too tall for the old 3 cm ground rule, below the 4 cm
beam that proves a step (the new-user trial's ``lowblock`` and ``block35n``).

Two causes, one test each:

- What ``iwa`` steps over (a top proven below ``front_foot``, 4 cm) must be a top a foot
  may stand on, or a deep block is never crossed: every foothold on it is refused, and
  the robot stands at its edge commanding a walk.
- The gait must not lift a tripod while a foot of the other is still in the air (held
  out of reach past its swing): the body then tips onto its swinging feet (24° in the
  trial) and its band sinks into the block it stands over (17 cm of penetration).
"""

from __future__ import annotations

import numpy as np

from hexakit.gait import GaitGenerator, MotionCommand
from hexakit.gait.command import MAX_STEP_UP_M
from hexakit.gait.generator import LANDING_TOLERANCE_M
from hexakit.geometry import phantomx
from hexakit.sim import Simulation, load
from hexakit.world.sensors import FRONT_FOOT_M
from hexakit.world.world import STANDABLE_MAX_M, standable

LOW_BLOCK = """
name = "low block 3.7 cm, 0.4 m deep, met at 30 degrees"
duration_s = 45.0
[start]
x = 0.0
y = 0.0
[goal]
x = 2.5
y = 0.0
[arena]
x_min = -1.0
x_max = 3.5
y_min = -1.5
y_max = 1.5
[[obstacles]]
kind = "box"
x = 1.2
y = 0.1
width = 0.4
depth = 0.8
yaw_deg = 30
height = 0.037
"""


def test_what_the_front_proves_low_a_foot_stands_on() -> None:
    """The beam that proves a step low is no higher than what a foot stands on: a top it
    proves below it is ground the feet stand on, however deep (the world's rule,
    :func:`~hexakit.world.world.standable`, at the beam's height)."""
    assert FRONT_FOOT_M <= STANDABLE_MAX_M == MAX_STEP_UP_M
    assert bool(standable(0.0, FRONT_FOOT_M, 0.0))
    assert not bool(standable(0.0, STANDABLE_MAX_M + 1e-6, 0.0))


def test_iwa_walks_across_a_deep_low_block(tmp_path) -> None:
    """A 3.7 cm block 0.4 m deep, met at 30°: crossed on foot, level, no contact (it
    stalled at the edge with the 3 cm ground rule)."""
    path = tmp_path / "low_block.toml"
    path.write_text(LOW_BLOCK)
    log = Simulation(load(path)).run()
    assert log.reached_goal and log.time_to_goal_s < 40.0
    assert len(log.collisions) == 0 and log.max_penetration_m == 0.0
    tilt = np.degrees(np.abs(log.pose[:, 3:5])).max()
    assert tilt < 15.0
    # The feet stood on the block: the body rose onto it.
    assert log.pose[:, 2].max() > phantomx().standing_height + 0.03


def test_a_tripod_waits_for_a_foot_still_in_the_air() -> None:
    """A foot of the landing tripod held 3 cm up past its swing: the other tripod stays
    down until it lands, then lifts (it lifted at once, tipping the body)."""
    gait = GaitGenerator(phantomx())
    dt, cmd = 0.01, MotionCommand.forward(0.05)
    gait.reset()
    first = gait.step(dt, cmd)
    t1 = first.stance.copy()  # the tripod in stance at the start; the other swings
    t2 = ~t1
    # Walk until the swinging tripod is about to land (its swing ends at phase 0.5).
    while gait.phase < 0.5 - 1.5 * dt:
        gait.step(dt, cmd)
    leg = int(np.flatnonzero(t2)[0])
    # That leg's foot is held 3 cm above its landing height (as a foot held out of reach).
    gait._feet[0, leg, 2] += 0.03  # (robot 0 of the one-robot gait's arrays)
    landing = gait._swings.z1[0, leg]  # its planned landing height, walking frame
    waited = 0
    for _ in range(100):
        out = gait.step(dt, cmd)
        if gait.feet_walking_frame[leg, 2] - landing <= LANDING_TOLERANCE_M:
            break
        # The foot is not down: the tripod that was supporting the body stays down.
        assert out.stance[t1].all() and not out.stance[leg]
        waited += 1
    assert 10 < waited < 100
    for _ in range(10):  # landing: the other tripod lifts now, and the foot lands
        out = gait.step(dt, cmd)
    assert not out.stance[t1].any() and out.stance[leg]
