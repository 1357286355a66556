"""The real-2.5D built-in scenes: reached without a collision, for the reasons they exist.

Each scene is walked by the default controller (``iwa``, with B5 reading heights); the
test asserts the goal, no collision, and what made it possible (the posture events, the
body's height over the terrain), then the adversarial cases the scenes do not show.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from hexakit.sim import SimLog, Simulation, controller_for, load, run_batch
from hexakit.world import parse_scenario


def walk(scene: str, controller: str | None = None, **params: object) -> SimLog:
    if controller is None and not params:
        return default_walk(scene)
    sc = load(scene)
    return Simulation(sc, controller_for(sc, controller, params or None)).run()


SCENES_25D = ["low-bar", "table", "ramp", "rough", "high-bar", "low-overhang"]
#: The tests that share :func:`default_walk`'s batch go to one pytest-xdist worker.
SHARED_WALKS = pytest.mark.xdist_group("25d-walks")


@functools.cache
def _walks() -> dict[str, SimLog]:
    """Every 2.5D scene walked by its own controller, stepped as one batch (each log its
    run's alone): once per session, shared by the tests."""
    return dict(zip(SCENES_25D, run_batch(SCENES_25D), strict=True))


def default_walk(scene: str) -> SimLog:
    """A scene walked by its own controller (from the shared batch)."""
    return _walks()[scene]


def postures(log: SimLog) -> list[str]:
    return [e["to_mode"] for e in log.events if e["cause"].startswith("B5")]


@SHARED_WALKS
@pytest.mark.parametrize("scene", SCENES_25D)
def test_the_25d_scenes_are_reached_without_a_collision(scene: str) -> None:
    log = walk(scene)
    m = log.metrics()
    assert m["reached_goal"] and m["collisions"] == 0, (m, log.events[-5:])
    if scene == "table":
        assert "CROUCH" in postures(log)  # it crouched under the table ...
        crouched = log.command[:, 3] < 0
        assert crouched.any()
    if scene == "low-bar":
        assert "STEP" in postures(log)  # ... and stepped over the bar, the body raised
        assert (log.command[:, 3] > 0).any()
    if scene in ("high-bar", "low-overhang"):
        # Neither stepped over nor crouched under: followed round, as a wall would be.
        assert "STEP" not in postures(log) and "CROUCH" not in postures(log)
        modes = [e["to_mode"] for e in log.events]
        assert "FOLLOW_LEFT" in modes or "FOLLOW_RIGHT" in modes
        assert np.abs(log.pose[:, 1]).max() > 0.6  # round an end of the 1.2 m obstacle
    if scene in ("ramp", "rough"):
        # The body keeps its height above the local ground: 0.11 m, +1 cm while stepping
        # over what the low beam takes for an obstacle, and what levelling adds.
        sc = load(scene)
        x, y, z = log.pose[100:, 0], log.pose[100:, 1], log.pose[100:, 2]
        above = z - sc.terrain.height_at(x, y)
        bump = 0.0 if scene == "ramp" else 0.02  # the ground right under the centre may
        # be a bump or a hollow of the ±2 cm rough ground: the body levels to the feet's
        assert above.min() > 0.09 - bump and above.max() < 0.14 + bump


def test_without_reading_heights_the_table_is_hit() -> None:
    m = walk("table", body_height=False).metrics()
    assert m["collisions"] > 0


@SHARED_WALKS
def test_the_ramp_is_climbed_to_its_plateau_the_body_pitched_with_it() -> None:
    log = walk("ramp")
    assert log.metrics()["reached_goal"]
    assert log.pose[-1, 0] > 2.5  # past the ramp's top (x = 2 m), on the plateau
    on_slope = (log.pose[:, 0] > 1.3) & (log.pose[:, 0] < 1.7)
    pitch = np.degrees(log.pose[on_slope, 4])  # REP 103: nose up is negative pitch
    assert 8.0 < np.abs(pitch).mean() < 11.0  # the 10° slope, within the levelling limit


ADVERSARIAL = """
name = "adversarial"
duration_s = 40.0
[start]
x = 0.0
y = 0.0
[goal]
x = 2.6
y = 0.0
[sensors]
extra_front = true
[[obstacles]]
kind = "box"
x = 1.2
y = 0.0
width = 0.2
depth = 1.0
"""


@pytest.mark.parametrize(
    "extent",
    ["height = 0.09", "height = 0.4\nz_min = 0.15"],
    ids=["bar under the planar sensors", "overhang too low to crouch under"],
)
def test_what_it_can_neither_step_over_nor_crouch_under_is_not_hit(extent: str) -> None:
    """Adversarial: a 9 cm bar (below the planar sensors at 0.10 m) and an overhang below
    the crouched top. The height beams see both (the file sets ``extra_front``; the side
    beams come on by themselves, as the scene needs): the robot does not walk into them."""
    sc = parse_scenario(ADVERSARIAL + extent + "\n")
    log = Simulation(sc, controller_for(sc)).run()
    assert log.metrics()["collisions"] == 0
    assert "STEP" not in postures(log) and "CROUCH" not in postures(log)


def test_the_paper_rules_alone_walk_into_the_low_bar_they_cannot_see() -> None:
    """Without the height beams a 9 cm bar is invisible to the paper's sensors: the robot
    meets it with its body (the band), as a new user found before the band existed."""
    sc = parse_scenario(
        ADVERSARIAL.replace("extra_front = true", "extra_front = false\nextra_sides = false")
        + "height = 0.09\n"
    )
    sc = dataclasses.replace(sc, duration_s=25.0)
    assert Simulation(sc, controller_for(sc)).run().metrics()["collisions"] > 0


@SHARED_WALKS
def test_the_high_bar_is_gone_round_as_a_wall_of_its_footprint_would_be() -> None:
    """The side beams make a 9 cm bar a boundary like any other: the path round it is the
    path round a 0.3 m wall standing where it stands (the level sensors see the wall)."""
    bar = walk("high-bar")
    sc = load("high-bar")
    wall = dataclasses.replace(sc, obstacles=(dataclasses.replace(sc.obstacles[0], height=0.3),))
    log = Simulation(wall, controller_for(wall)).run()
    assert log.pose.shape == bar.pose.shape
    np.testing.assert_allclose(log.pose, bar.pose, rtol=0, atol=1e-9)


def test_without_the_side_height_beams_the_high_bar_is_not_gone_round() -> None:
    """The side sensors at 0.10 m do not see the 9 cm bar: the front turns the robot
    away, boundary following has nothing to follow, and it turns back into the bar (B2,
    B4) without reaching the goal: why ``extra_sides`` exists. (With the side beams it
    is there at 47 s.)"""
    sc = load("high-bar")
    sc = dataclasses.replace(
        sc, sensors=dataclasses.replace(sc.sensors, extra_sides=False), duration_s=30.0
    )
    m = Simulation(sc, controller_for(sc)).run().metrics()
    assert not m["reached_goal"] and m["collisions"] == 0


AROUND = """
name = "adversarial: go around"
duration_s = 70.0
[start]
x = 0.0
y = 0.0
heading_deg = 10.0
[goal]
x = 2.8
y = 0.3
[sensors]
extra_front = true
extra_sides = true
[[obstacles]]
"""


@pytest.mark.parametrize(
    "obstacle",
    [
        'kind = "box"\nx = 1.3\ny = 0.2\nwidth = 0.08\ndepth = 1.6\nyaw_deg = 30.0\nheight = 0.095',
        'kind = "circle"\nx = 1.5\ny = -0.15\nradius = 0.5\nheight = 0.3\nz_min = 0.12',
    ],
    ids=["9.5 cm bar at 30 degrees", "round overhang from 0.12 m"],
)
def test_what_it_can_neither_step_over_nor_crouch_under_is_gone_round(obstacle: str) -> None:
    """Adversarial (placements the scenes were not tuned on): a slanted 9.5 cm bar across
    a slanted path, and a round overhang off the line, from 0.12 m."""
    sc = parse_scenario(AROUND + obstacle + "\n")
    log = Simulation(sc, controller_for(sc)).run()
    m = log.metrics()
    assert m["reached_goal"] and m["collisions"] == 0, (m, log.events[-5:])
    assert "STEP" not in postures(log) and "CROUCH" not in postures(log)
