"""The pymunk world: moving by a twist, being blocked, recording contacts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hexakit.geometry import phantomx
from hexakit.world import ARENA_WALL, Arena, Box, Circle, Polygon, World, robot_radius
from hexakit.world.obstacles import distance_to, is_convex
from tests.world import oracles

ROBOT = phantomx()


def test_free_space_follows_the_twist() -> None:
    """pymunk moves positions with the velocities of the previous step: one step of lag."""
    world = World(ROBOT)
    for _ in range(101):
        world.step((0.1, 0.05, 0.2), 0.01)
    x, y, yaw = world.pose
    assert yaw == pytest.approx(0.2, abs=1e-9)
    # the exact arc of a constant twist over 1 s
    from hexakit.gait import twist_displacement

    dx, dy, _ = twist_displacement(0.1, 0.05, 0.2, 1.0)
    # pymunk integrates positions by semi-implicit Euler: about 0.5 mm off the arc here.
    assert (x, y) == (pytest.approx(dx, abs=1e-3), pytest.approx(dy, abs=1e-3))


def test_walking_into_a_wall_at_top_speed_stops_at_the_wall() -> None:
    wall = Box(1.0, 0.0, 0.1, 2.0, 0.0, 0.3)
    world = World(ROBOT, (wall,))
    for _ in range(1000):  # 10 s at 0.23 m/s: 2.3 m of pushing
        world.step((0.23, 0.0, 0.0), 0.01)
    x, _, _ = world.pose
    face = 0.95 - world.radius
    assert x == pytest.approx(face, abs=2e-3)  # at the wall, not through it
    assert x < 0.95  # no tunnelling
    assert len(world.contacts) == 1 and world.contacts[0].obstacle == 0
    assert world.contacts[0].x == pytest.approx(0.95, abs=2e-3)
    assert world.max_penetration_m < 2e-3


def test_arena_walls_block_and_are_named() -> None:
    world = World(ROBOT, arena=Arena(-1, 1, -1, 1))
    for _ in range(600):
        world.step((0.0, 0.2, 0.0), 0.01)
    assert world.pose[1] == pytest.approx(1.0 - 0.01 - world.radius, abs=2e-3)  # 1 cm walls
    assert world.contacts and world.contacts[0].obstacle == ARENA_WALL


def test_clearance() -> None:
    world = World(ROBOT, (Circle(1.0, 0.0, 0.2, 0.3),))
    assert world.clearance() == pytest.approx(0.8 - world.radius)
    assert World(ROBOT).clearance() == math.inf


def test_clearance_searches_wider_until_it_finds_the_nearest() -> None:
    """The search starts near the last answer and widens; the answer is that of one
    search to the full distance, far or near, after a jump, or nothing within reach."""
    far = Circle(4.0, 0.0, 0.2, 0.3)
    world = World(ROBOT, (far, Box(0.0, 1.2, 0.4, 0.4, 0.0, 0.3)))
    assert world.clearance() == oracles.clearance(world)  # the box, 1 m off
    world.body.position = (5.0, -3.0)  # the circle is now the nearest, about 3 m away
    assert world.clearance() == pytest.approx(math.hypot(1.0, 3.0) - 0.2 - world.radius)
    assert world.clearance() == oracles.clearance(world)
    assert world.clearance(max_distance=1.0) == math.inf == oracles.clearance(world, 1.0)
    world.body.position = (0.0, 0.0)
    assert world.clearance() == oracles.clearance(world)
    world.set_robot_band(0.31, 0.4)  # both pass under the body now: nothing to hit
    assert world.clearance() == math.inf


def test_robot_radius_holds_the_feet() -> None:
    r = robot_radius(ROBOT)
    assert 0.24 < r < 0.28


def test_obstacle_geometry() -> None:
    box = Box(0.0, 0.0, 2.0, 1.0, math.radians(90), 0.3)
    assert distance_to(box, (0.0, 0.0)) == pytest.approx(-0.5)
    assert distance_to(box, (0.0, 2.0)) == pytest.approx(1.0)
    tri = Polygon(((0.0, 0.0), (0.0, 1.0), (1.0, 0.0)), 0.2)  # clockwise given
    assert tri.outline().tolist() == [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]  # counter-clockwise
    assert tri.centre == (pytest.approx(1 / 3), pytest.approx(1 / 3))
    assert not is_convex([[0, 0], [2, 0], [1, 0.2], [1, 1]])


def test_a_world_is_level_exactly_when_its_ground_is_zero_everywhere() -> None:
    """Flat terrain with only obstacles too tall to stand on: level, ground 0 everywhere
    (the loop then does not ask); a box low enough to stand on, or a ramp: not level."""
    from hexakit.world import FlatGround, Ramp
    from hexakit.world.world import STANDABLE_MAX_M

    rng = np.random.default_rng(5)
    x, y = rng.uniform(-2, 2, 400), rng.uniform(-2, 2, 400)
    tall = World(ROBOT, (Box(1.0, 0.0, 0.4, 0.4, 0.0, height=0.3), Circle(-1.0, 0.5, 0.3, 0.2)))
    assert tall.level and not tall.ground_height(x, y).any()
    low = World(ROBOT, (Box(1.0, 0.0, 2.0, 2.0, 0.0, height=0.5 * STANDABLE_MAX_M),))
    assert not low.level and low.ground_height(x, y).any()
    assert World(ROBOT).level
    sloped = World(ROBOT)
    sloped.terrain = Ramp(0.0, 1.0, 0.1)
    assert not sloped.level
    sloped.terrain = FlatGround()
    assert sloped.level
