"""The 3D view and the animation know obstacles' bottoms (z_min), the terrain and the
beams' heights and tilts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.figure import Figure

from hexakit.geometry import phantomx
from hexakit.plots.animation import AnimationFrames
from hexakit.plots.common import (
    draw_obstacles,
    draw_prisms,
    draw_terrain_2d,
    draw_terrain_3d,
    sensor_rays,
    sensor_rays_3d,
)
from hexakit.sim import Simulation, controller_for
from hexakit.world import Box, FlatGround, ProximitySensors, Ramp, World, parse_scenario
from hexakit.world.scenario import SensorOptions

ROBOT = phantomx()
SCENE = """name = "heights"
duration_s = 2.0
[start]
x = 0.0
y = 0.0
[goal]
x = 3.0
y = 0.0
[sensors]
extra_front = true
[terrain]
kind = "ramp"
x_start = 0.9
x_end = 2.0
rise_m = 0.19
[[obstacles]]
kind = "box"
x = 0.75
y = 0.6
width = 0.5
depth = 0.4
height = 0.26
z_min = 0.18
"""


def test_prisms_stand_from_their_bottom_to_their_top() -> None:
    table, wall = Box(1.0, 0.0, 0.4, 0.4, 0.0, 0.26, 0.18), Box(2.0, 0.0, 0.2, 0.2, 0.0, 0.3)
    alphas = []
    for ob in (table, wall):
        ax = Figure().add_subplot(projection="3d")
        (prism,) = draw_prisms(ax, (ob,))
        # the z extent of what was drawn (the 3D axes' data limits)
        assert tuple(ax.zz_dataLim.intervalx) == pytest.approx((ob.z_min, ob.height))
        alphas.append(prism.get_alpha())
    assert alphas[0] < alphas[1]  # the floating one lighter, to show the room under it


def test_the_terrain_is_a_surface_in_3d_and_a_shaded_map_from_above() -> None:
    ax3 = Figure().add_subplot(projection="3d")
    assert draw_terrain_3d(ax3, FlatGround(), (0, 1, 0, 1)) == []
    (surface,) = draw_terrain_3d(ax3, Ramp(0.0, 1.0, 0.2), (-0.5, 1.5, -1, 1))
    assert surface.get_gid() == "terrain"
    assert tuple(ax3.zz_dataLim.intervalx) == pytest.approx((0.0, 0.2))
    fig = Figure()
    ax = fig.add_subplot()
    assert draw_terrain_2d(ax, FlatGround(), (0, 1, 0, 1)) is None
    image = draw_terrain_2d(ax, Ramp(0.0, 1.0, 0.2), (-0.5, 1.5, -1.0, 1.0))
    z = image.get_array()
    assert z[:, 0].max() == pytest.approx(0.0) and z[:, -1].min() == pytest.approx(0.2)
    assert len(fig.axes) == 2  # and its colour bar


def test_overhangs_are_hatched_from_above() -> None:
    ax = Figure().add_subplot()
    draw_obstacles(
        ax, (Box(1.0, 0.0, 0.4, 0.4, 0.0, 0.26, 0.18), Box(2.0, 0.0, 0.2, 0.2, 0.0, 0.3))
    )
    hatched = [c for c in ax.collections if c.get_gid() == "overhangs"]
    assert len(hatched) == 1 and len(hatched[0].get_paths()) == 1
    plain = Figure().add_subplot()
    draw_obstacles(plain, (Box(2.0, 0.0, 0.2, 0.2, 0.0, 0.3),))
    assert not [c for c in plain.collections if c.get_gid() == "overhangs"]


def test_beams_are_drawn_at_their_height_and_tilt_to_where_they_read() -> None:
    mounts = SensorOptions(extra_front=True).mounts(ROBOT)
    world = World(ROBOT)
    readings = ProximitySensors(mounts).distances(world)
    pose = np.array([0.0, 0.0, ROBOT.standing_height, 0.0, 0.0, 0.0])
    segs = sensor_rays_3d(mounts, pose, readings, ROBOT.standing_height)
    names = [m.name for m in mounts]
    low, high, up = (segs[names.index(n)] for n in ("front_low", "front_high", "front_up"))
    assert low[0, 2] == pytest.approx(0.10) and low[1, 2] == pytest.approx(0.0, abs=1e-9)
    assert high[:, 2] == pytest.approx([0.17, 0.17])
    assert up[1, 2] == pytest.approx(0.10 + math.sin(math.radians(15)))
    flat = sensor_rays(mounts, pose, readings)  # seen from above: the ground distance
    reach = np.hypot(*(flat[:, 1] - flat[:, 0]).T)
    assert reach[names.index("front_low")] == pytest.approx(0.10 / math.tan(math.radians(10)))
    assert reach[0] == pytest.approx(1.0)


@pytest.mark.parametrize("three_d", [True, False])
def test_the_animation_draws_the_terrain_and_the_floating_table(three_d: bool) -> None:
    sc = parse_scenario(SCENE)
    log = Simulation(sc, controller_for(sc)).run(1.0)
    frames = AnimationFrames(log, sc, fps=2, speedup=1, three_d=three_d)
    drawn = frames.draw(len(frames) - 1)
    ax = frames.ax
    gids = {a.get_gid() for a in [*ax.collections, *ax.images]}
    assert "terrain" in gids
    if three_d:
        assert len([a for a in drawn if a.get_gid() == "terrain"]) == 1
        rays = [a for a in drawn if hasattr(a, "get_data_3d")]
        assert min(float(np.min(r.get_data_3d()[2])) for r in rays) < 0.05  # front_low, down
    else:
        assert "overhangs" in gids
