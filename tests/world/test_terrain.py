"""Terrain kinds, the [terrain] table and obstacles' z_min."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexakit.errors import ScenarioError
from hexakit.world import FlatGround, Heightmap, Ramp, Rough, parse_scenario
from hexakit.world.obstacles import Box, overlaps_band
from hexakit.world.terrain import slope_at

BASE = 'name = "t"\nduration_s = 5\n[start]\nx = 0\ny = 0\n[goal]\nx = 2\ny = 0\n'


def test_no_terrain_table_is_flat_ground() -> None:
    sc = parse_scenario(BASE)
    assert isinstance(sc.terrain, FlatGround)
    assert sc.terrain.height_at(np.ones((2, 3)), 0.0).shape == (2, 3)
    assert not sc.terrain.height_at([1.0, 5.0], [2.0, -3.0]).any()
    assert sc.terrain.height_at(0.0, np.ones(4)).shape == (4,)  # y broadcasts against x
    assert sc.terrain.height_at(1.0, 2.0).shape == ()


def test_heightmap_hits_its_samples_and_is_zero_outside() -> None:
    hm = Heightmap(0.5, (1.0, -1.0), ((0.0, 0.1, 0.2), (0.3, 0.4, 0.5)))
    # heights[i][j] at x = 1 + 0.5 j, y = -1 + 0.5 i
    assert hm.height_at(1.5, -1.0) == pytest.approx(0.1)
    assert hm.height_at(2.0, -0.5) == pytest.approx(0.5)
    assert hm.height_at(1.25, -0.75) == pytest.approx((0.0 + 0.1 + 0.3 + 0.4) / 4)
    assert hm.height_at(0.9, -1.0) == 0.0 and hm.height_at(1.5, -0.4) == 0.0


@given(st.floats(-1.0, 3.0), st.floats(-1.0, 3.0))
def test_ramp_is_flat_then_linear_then_a_plateau(x: float, y: float) -> None:
    ramp = Ramp(0.5, 1.5, math.tan(math.radians(10.0)))
    z = float(ramp.height_at(x, y))
    assert 0.0 <= z <= ramp.rise_m + 1e-15
    if x <= 0.5:
        assert z == 0.0
    elif x >= 1.5:
        assert z == pytest.approx(ramp.rise_m)
    else:
        assert z == pytest.approx((x - 0.5) * ramp.rise_m)
    assert ramp.angle == pytest.approx(math.radians(10.0))


@given(st.integers(0, 1000))
def test_rough_ground_stays_within_its_amplitude_and_is_smooth(seed: int) -> None:
    rough = Rough(0.02, 0.4, seed)
    x, y = np.meshgrid(np.linspace(-2, 2, 41), np.linspace(-2, 2, 41))
    z = rough.height_at(x, y)
    assert np.all(np.abs(z) < 0.02)
    assert np.ptp(z) > 0.01  # bumps, not flat
    k_max = 2 * math.pi / (0.7 * 0.4)  # |dz/dx| <= amplitude · Σ k / √(waves / 2)
    assert np.all(np.abs(slope_at(rough, x, y)) <= 0.02 * 8 * k_max / 2 + 1e-9)
    assert np.array_equal(z, Rough(0.02, 0.4, seed).height_at(x, y))  # the seed decides


def test_slope_of_a_ramp() -> None:
    g = slope_at(Ramp(0.0, 1.0, 0.2), np.array([0.5, 2.0]), 0.0)
    assert g[0] == pytest.approx([0.2, 0.0]) and g[1] == pytest.approx([0.0, 0.0])


def test_terrain_tables_parse() -> None:
    sc = parse_scenario(BASE + '[terrain]\nkind = "ramp"\nx_start = 1\nx_end = 2\nrise_m = 0.1\n')
    assert sc.terrain == Ramp(1.0, 2.0, 0.1)
    sc = parse_scenario(
        BASE + '[terrain]\nkind = "heightmap"\ncell_m = 0.1\norigin = [0, 0]\n'
        "heights = [[0, 0.01], [0.02, 0.03]]\n"
    )
    assert isinstance(sc.terrain, Heightmap) and sc.terrain.grid.shape == (2, 2)
    sc = parse_scenario(
        BASE + '[terrain]\nkind = "rough"\namplitude_m = 0.02\nwavelength_m = 0.5\nseed = 3\n'
    )
    assert sc.terrain == Rough(0.02, 0.5, 3)


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ('kind = "hills"', "terrain.kind must be one of"),
        (
            'kind = "ramp"\nx_start = 1\nx_end = 1\nrise_m = 0.1',
            "terrain.x_end must be a number greater",
        ),
        ('kind = "ramp"\nx_start = 0\nx_end = 1\nrise_m = 5', "terrain.rise_m"),
        ('kind = "ramp"\nx_start = 0\nx_end = 1', "terrain.rise_m"),
        ('kind = "rough"\namplitude_m = -0.1\nwavelength_m = 1', "terrain.amplitude_m"),
        ('kind = "rough"\namplitude_m = 0.1\nwavelength_m = 0', "terrain.wavelength_m"),
        ('kind = "rough"\namplitude_m = 0.1\nwavelength_m = 1\nseed = -1', "terrain.seed"),
        ('kind = "heightmap"\ncell_m = 0\norigin = [0, 0]\nheights = [[0, 0], [0, 0]]', "cell_m"),
        ('kind = "heightmap"\ncell_m = 0.1\norigin = [0]\nheights = [[0, 0], [0, 0]]', "origin"),
        ('kind = "heightmap"\ncell_m = 0.1\norigin = [0, 0]\nheights = [[0, 0], [0]]', "heights"),
        (
            'kind = "heightmap"\ncell_m = 0.1\norigin = [0, 0]\nheights = [[0, nan], [0, 0]]',
            "heights",
        ),
        ('kind = "heightmap"\ncell_m = 0.1\norigin = [0, 0]\nheights = [[0, 0]]', "heights"),
        ('kind = "ramp"\nx_start = 0\nx_end = 1\nrise_m = 0.1\nslope = 3', "slope"),
    ],
)
def test_bad_terrain_is_refused_in_one_line(table: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message) as info:
        parse_scenario(BASE + "[terrain]\n" + table + "\n")
    assert "\n" not in str(info.value)


def test_z_min_is_read_and_checked() -> None:
    box = 'kind = "box"\nx = 1\ny = 1\nwidth = 0.3\ndepth = 0.3\nheight = 0.4\n'
    sc = parse_scenario(BASE + "[[obstacles]]\n" + box + "z_min = 0.2\n")
    assert sc.obstacles[0] == Box(1.0, 1.0, 0.3, 0.3, 0.0, 0.4, 0.2)
    assert parse_scenario(BASE + "[[obstacles]]\n" + box).obstacles[0].z_min == 0.0
    for bad in ("z_min = 0.4", "z_min = 0.5", "z_min = -0.1"):
        with pytest.raises(ScenarioError, match=r"obstacles\[0\]\.z_min"):
            parse_scenario(BASE + "[[obstacles]]\n" + box + bad + "\n")


def test_overlaps_band() -> None:
    table = Box(0, 0, 1, 1, 0, height=0.4, z_min=0.2)
    assert overlaps_band(table, 0.15, 0.25)  # the body's top reaches the table
    assert not overlaps_band(table, 0.0, 0.19)  # a crouched body passes under
    assert not overlaps_band(Box(0, 0, 1, 1, 0, 0.02), 0.05, 0.10)  # a low bar under the body
