"""The navigator and heights: rising ground is not an obstacle, what the standing robot
would hit below or above the planar sensors is (``blocking_view``); whole runs."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from hexakit.errors import InputError
from hexakit.iwa.interface import Observation
from hexakit.iwa.navigator import Navigator, blocking_view
from hexakit.mapping.cones import SensorCone, update_from_readings
from hexakit.mapping.grid import OccupancyGrid
from hexakit.sim import Simulation, metrics, run_batch
from hexakit.world import Scenario, load_scenario, parse_scenario

HERE = Path(__file__).parent
GOAL = (3.0, 0.0, 0.25)


@pytest.fixture(scope="module")
def layout() -> Observation:
    """An observation with the world's sensors, front and side height beams included
    (the ramp scene's layout), every beam reading its range."""
    sim = Simulation(load_scenario("ramp"), Navigator())
    obs = sim._observe()
    ranges = np.array([s.range_m for s in obs.sensors])
    return Observation(0.0, ranges, obs.sensor_names, (0.0, 0.0, 0.0), GOAL, sensors=obs.sensors)


def seeing(base: Observation, **readings: float) -> Observation:
    d = base.distances.copy()
    for name, v in readings.items():
        d[base.sensor_names.index(name)] = v
    return Observation(0.0, d, base.sensor_names, base.pose, base.goal, sensors=base.sensors)


def view_of(obs: Observation, name: str) -> tuple[float, float, bool]:
    """(safety reading, map distance, hit) of planar sensor ``name``."""
    v = blocking_view(obs)
    i = v.seen.sensor_names.index(name)
    assert v.hits is not None
    return float(v.seen.distances[i]), float(v.map_m[i]), bool(v.hits[i])


def ramp_ahead(d_start: float, slope_deg: float) -> dict[str, float]:
    """What the front beams read of flat ground rising at ``slope_deg`` from ``d_start``
    ahead of the front mount (m), the body level: a level beam at height h meets it at
    d_start + h / tan(slope); front_low (10° down from 0.10 m) where the lines cross."""
    t, s10 = np.tan(np.radians(slope_deg)), np.sin(np.radians(10.0))
    c10 = np.cos(np.radians(10.0))
    low = (0.10 + t * d_start) / (s10 + t * c10)
    return {
        "front_low": float(low),
        "front_foot": d_start + 0.04 / t,
        "front": d_start + 0.10 / t,
        "front_crouch": min(1.0, d_start + 0.16 / t),
        "front_high": min(1.0, d_start + 0.17 / t),
    }


def test_rising_ground_ahead_is_not_an_obstacle(layout: Observation) -> None:
    for d_start, slope in ((0.2, 10.0), (0.3, 12.0), (0.0, 8.0)):
        readings = ramp_ahead(d_start, slope)
        obs = seeing(layout, **readings)
        safety, free, hit = view_of(obs, "front")
        assert not hit and safety == 1.0, (d_start, slope)
        assert free == pytest.approx(readings["front"])  # free up to where it met it


def test_a_low_box_the_planar_sensor_misses_is_an_obstacle(layout: Observation) -> None:
    # A 6 cm box face 0.35 m ahead: front_foot meets it, front_low meets its face
    # (z = 0.10 - 0.355 sin 10° = 0.038 m) at the same distance along; the sensor at
    # 0.10 m reads its range.
    obs = seeing(layout, front_foot=0.35, front_low=0.355)
    assert view_of(obs, "front") == (0.35, 0.35, True)
    # Beside the robot: R2_foot sees it, R2 does not.
    assert view_of(seeing(layout, R2_foot=0.3), "R2") == (0.3, 0.3, True)


def test_an_overhang_the_planar_sensor_misses_is_an_obstacle(layout: Observation) -> None:
    obs = seeing(layout, front_crouch=0.4, front_high=0.4, front_up=0.41)
    assert view_of(obs, "front") == (0.4, 0.4, True)


def test_a_height_beams_lone_hit_far_off_is_not_acted_on_yet(layout: Observation) -> None:
    # front_foot alone at 0.8 m: a 6 cm box or ground rising 4 cm (a gentle ramp); free
    # up to it, no obstacle until it is within look_ahead_m (0.6 m).
    assert view_of(seeing(layout, front_foot=0.8), "front") == (1.0, 0.8, False)
    # The planar sensor's own hit is an obstacle wherever it is, as without height beams,
    # also behind a lone far hit of a height beam.
    assert view_of(seeing(layout, front=0.8, front_foot=0.8), "front") == (0.8, 0.8, True)
    assert view_of(seeing(layout, front=0.9, front_foot=0.8), "front") == (0.9, 0.9, True)
    # How far a lone hit is "far" is the navigator's parameter.
    obs = seeing(layout, front_foot=0.8)
    assert blocking_view(obs, height_look_ahead_m=0.9).seen.reading("front") == 0.8


def test_without_height_beams_the_planar_readings_are_the_map_s() -> None:
    names = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    obs = Observation(0.0, np.full(7, 0.5), names, (0.0, 0.0, 0.0), GOAL)
    v = blocking_view(obs)
    assert v.hits is None and np.array_equal(v.map_m, obs.distances)


# ------------------------------------------------------------------ in the world
RAMPS = ["ramp", "ramp_angled.toml"]
MISSED = ["low_box.toml", "high-bar"]
#: The tests of the navigator in the world share one batch of its runs, on one worker.
WORLD_RUNS = pytest.mark.xdist_group("navigator-height-runs")


@functools.cache
def _runs() -> dict[str, dict]:  # type: ignore[type-arg]
    """The navigator's runs of the ramps and of what the planar sensors miss, stepped
    together (each log its run's alone), once per session."""

    def scene(name: str) -> Scenario:
        path = HERE / name
        return parse_scenario(path.read_text(), str(path)) if path.exists() else load_scenario(name)

    logs = run_batch([scene(name) for name in RAMPS + MISSED], "navigator")
    return {name: metrics(log) for name, log in zip(RAMPS + MISSED, logs, strict=True)}


@WORLD_RUNS
@pytest.mark.parametrize("scene", RAMPS)
def test_it_walks_up_a_ramp(scene: str) -> None:
    m = _runs()[scene]
    assert m["reached_goal"] and m["collisions"] == 0 and m["time_to_goal_s"] < 45.0, m


@WORLD_RUNS
@pytest.mark.parametrize("scene", MISSED)
def test_it_goes_round_what_the_planar_sensors_miss(scene: str) -> None:
    m = _runs()[scene]
    assert m["reached_goal"] and m["collisions"] == 0, m


def test_a_reading_flagged_no_hit_frees_its_cone_and_occupies_nothing() -> None:
    cone = (SensorCone("front", 0.0, 0.0, 0.0, 0.0, 1.0),)
    hit, ground = OccupancyGrid(0.05), OccupancyGrid(0.05)
    update_from_readings(hit, (0.0, 0.0, 0.0), cone, [0.5])
    update_from_readings(ground, (0.0, 0.0, 0.0), cone, [0.5], hits=[False])
    at = [(0.52, 0.01)]  # the cell holding the reading's end
    assert hit.occupied_at(at).all() and not ground.occupied_at(at).any()
    assert ground.free_at([(0.3, 0.01)]).all() and not ground.free_at([(0.7, 0.01)]).any()
    with pytest.raises(InputError, match="hit flags"):
        update_from_readings(ground, (0.0, 0.0, 0.0), cone, [0.5], hits=[False, True])
