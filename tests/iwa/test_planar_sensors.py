"""The planar consumers (hit points, boundary following, the navigator's map) read only the
planar sensors; the height beams are for reading heights (B5)."""

from __future__ import annotations

import math

import numpy as np

from hexakit.iwa.boundary import goal_direction_clear
from hexakit.iwa.interface import PAPER_SENSORS, Observation, SensorInfo

FRONT_LOW = SensorInfo(
    "front_low", 0.0, math.radians(70.0), 0.12, 0.0, 0.576, 0.10, math.radians(10.0), planar=False
)


def observation(front_low_m: float, front_m: float = 1.0) -> Observation:
    sensors = (*PAPER_SENSORS[:7], FRONT_LOW)
    readings = np.array([front_m, 1, 1, 1, 1, 1, 1, front_low_m], dtype=float)
    return Observation(
        0.0,
        readings,
        tuple(s.name for s in sensors),
        (0.0, 0.0, 0.0),
        (3.0, 0.0, 0.25),
        1.0,
        sensors=sensors,
    )


def test_planar_keeps_the_paper_sensors_in_order() -> None:
    obs = observation(0.3).planar()
    assert obs.sensor_names == tuple(s.name for s in PAPER_SENSORS[:7])
    assert obs.distances.tolist() == [1.0] * 7
    assert obs.planar() is obs  # nothing left to drop


def test_a_height_beam_hit_is_not_a_hit_point_nor_a_blocked_goal_direction() -> None:
    obs = observation(0.3)  # front_low sees something 0.3 m ahead, the planar front nothing
    assert len(obs.hit_points()) == 0
    assert goal_direction_clear(obs, 0.5)
    seen = observation(0.3, front_m=0.3)  # the planar front sees it too: a hit, not clear
    assert len(seen.hit_points()) == 1 and not goal_direction_clear(seen, 0.5)


def test_in_a_simulation_the_side_height_beams_are_not_planar_and_pair_with_their_sensor() -> None:
    """The world's layout as a controller gets it: the twelve side beams are height beams
    (the planar consumers drop them), each paired with the side sensor it sits on."""
    from hexakit.iwa.heights import side_beam_pairs
    from hexakit.sim import Simulation, load

    obs = Simulation(load("high-bar"))._observe()
    assert obs.planar().sensor_names == ("front", "R1", "R2", "R3", "L1", "L2", "L3")
    names = obs.sensor_names
    pairs = {(names[i], names[j]) for i, j in side_beam_pairs(obs.sensors)}
    sides = ("R1", "R2", "R3", "L1", "L2", "L3")
    assert pairs == {(x, f"{x}_{k}") for x in sides for k in ("foot", "crouch")}
