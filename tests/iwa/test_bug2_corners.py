"""Bug2 round the end of a face it follows: it takes the corner on a forward arc and
finds the boundary again, and never turns on the spot for ever in open space (the
trial's finding: past a small post near the start, or round the end of a U's arm, it
walked straight away until the rear side sensor lost the corner, then spun in place)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hexakit.errors import InputError
from hexakit.gait import MotionCommand
from hexakit.iwa import Bug2, Bug2Params, Observation
from hexakit.sim import SimLog, Simulation, controller_for, metrics
from hexakit.world import load_scenario

HERE = Path(__file__).parent
NAMES = ("front", "R1", "R2", "R3", "L1", "L2", "L3")


def obs(t: float, pose: tuple[float, float, float], **readings: float) -> Observation:
    r = {**dict.fromkeys(NAMES, 1.0), **readings}
    return Observation(t, np.array([r[n] for n in NAMES]), NAMES, pose, (5.0, 0.0, 0.25), 1.0)


def following_right() -> Bug2:
    """Bug2 in FOLLOW with a boundary on its right (a hit, the turn, then beside)."""
    b = Bug2()
    b.decide(obs(0.0, (0.0, 0.0, 0.0), front=0.4))
    b.decide(obs(0.1, (0.0, 0.0, 1.5), R1=0.35, R2=0.35))
    assert b.state == "FOLLOW"
    return b


@pytest.mark.parametrize("rear", [0.3, 0.9, 1.0])
def test_past_the_end_of_a_face_it_arcs_toward_the_boundary(rear: float) -> None:
    """X1 and X2 see nothing (X3 the corner behind, or nothing at all): walk on at the
    following speed, turning toward the boundary on an arc of ``corner_radius_m``;
    never a turn in place, never straight on away from the corner."""
    b = following_right()
    p = b.params
    cmd = b.decide(obs(0.2, (0.0, 0.1, 1.5), R3=rear))
    wz = -p.follow_speed_mps / p.corner_radius_m  # right: clockwise
    assert cmd == MotionCommand(vx=p.follow_speed_mps, wz=wz) and b.state == "FOLLOW"


def test_the_left_follower_arcs_to_the_left() -> None:
    b = Bug2(Bug2Params(turn_side="right"))
    b.decide(obs(0.0, (0.0, 0.0, 0.0), front=0.4))
    b.decide(obs(0.1, (0.0, 0.0, -1.5), L1=0.35, L2=0.35))
    assert b.state == "FOLLOW" and b.follow_side == "left"
    cmd = b.decide(obs(0.2, (0.0, -0.1, -1.5), L3=0.5))
    assert cmd.vx > 0 and cmd.wz == pytest.approx(0.08 / 0.45)


def test_the_corner_arc_is_validated() -> None:
    with pytest.raises(InputError, match="corner_radius_m"):
        Bug2Params(corner_radius_m=0.0)
    with pytest.raises(InputError, match="corner_radius_m"):
        Bug2Params(corner_radius_m=0.1)  # 0.08 / 0.1 = 0.8 rad/s > the 0.5 rad/s cap


def turned_in_place_rad(log: SimLog, radius_m: float = 0.05) -> float:
    """The most the body turned (rad, summed |Δyaw|) while staying within ``radius_m``
    of where that stretch began: 2π is one full turn on the spot."""
    xy, yaw = log.pose[:, :2], np.unwrap(log.pose[:, 5])
    worst, start = 0.0, 0
    for i in range(1, len(xy)):
        if math.dist(xy[i], xy[start]) > radius_m:
            start = i
        else:
            worst = max(worst, float(np.abs(np.diff(yaw[start : i + 1])).sum()))
    return worst


@pytest.mark.parametrize(
    "name",
    [
        "bug2_post_near_start.toml",  # a 0.12 m post just ahead, heading 30° off the goal
        "bug2_small_u.toml",  # a U 1.2 m wide, 0.95 m deep, opening toward the robot
    ],
)
def test_bug2_goes_round_and_reaches_the_goal_without_spinning(name: str) -> None:
    sc = load_scenario(HERE / name)
    c = controller_for(sc, "bug2")
    log = Simulation(sc, c).run()
    m = metrics(log)
    assert turned_in_place_rad(log) < 4 * math.pi, c.events[-3:]
    assert m["reached_goal"] and m["collisions"] == 0, (m, c.events[-3:])
