"""The navigator: its safety rules on made-up readings, and whole runs in the world."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.geometry import phantomx
from hexakit.iwa import IWAParams, Observation
from hexakit.iwa.navigator import Navigator, NavigatorParams
from hexakit.iwa.registry import make_controller
from hexakit.mapping.cones import cones_from_mounts
from hexakit.sim import metrics, run_batch
from hexakit.world import load_scenario, parse_scenario, robot_radius
from hexakit.world.scenario import SensorOptions

NAMES = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
GOAL = (3.0, 0.0, 0.25)
HERE = Path(__file__).parent


def obs(t: float = 0.0, pose=(0.0, 0.0, 0.0), goal=GOAL, **readings: float) -> Observation:
    d = np.array([readings.get(n, 1.0) for n in NAMES])
    return Observation(t, d, NAMES, pose, goal)


# ------------------------------------------------------------------ geometry, params
def test_the_navigator_sees_the_worlds_sensors() -> None:
    """Its cones are the world's mounts: given with the observation in a simulation, and
    the paper's layout (``PAPER_SENSORS``) for a made-up observation."""
    from hexakit.sim import Simulation

    world = cones_from_mounts(SensorOptions().mounts(phantomx()))
    nav = Navigator()
    made_up = nav.cones(obs())
    for a, b in zip(made_up, world, strict=True):
        assert a.name == b.name and a[1:] == pytest.approx(b[1:])
    sim = Simulation(load_scenario("front"), nav)
    sim.step()
    from_world = Navigator().cones(sim._observe())
    for a, b in zip(from_world, world, strict=True):
        assert a.name == b.name and a[1:] == pytest.approx(b[1:])


def test_defaults_come_from_the_iwa_and_the_world() -> None:
    p, iwa = NavigatorParams(), IWAParams()
    assert (p.d_min_m, p.d_cr_m, p.ds_min_m, p.hysteresis_m) == (
        iwa.d_min_m,
        iwa.d_cr_m,
        iwa.ds_min_m,
        iwa.hysteresis_m,
    )
    assert p.robot_radius_m == pytest.approx(robot_radius(phantomx()), abs=1e-3)


def test_it_is_registered_and_its_params_are_checked() -> None:
    nav = make_controller("navigator", {"speed_mps": 0.08})
    assert isinstance(nav, Navigator) and nav.params.speed_mps == 0.08
    with pytest.raises(InputError, match="d_cr_m"):
        NavigatorParams(d_cr_m=0.5)
    with pytest.raises(InputError, match="unknown_cost"):
        NavigatorParams(unknown_cost=1.0)
    with pytest.raises(InputError, match="cell_m"):
        NavigatorParams(cell_m=0.0)


# ------------------------------------------------------------------ the safety rules
def test_front_below_dcr_backs_off() -> None:
    nav = Navigator()
    assert nav.decide(obs(front=0.2)) == MotionCommand.backward(IWAParams().reverse_speed_mps)
    assert nav.state == "REVERSE"
    # Hysteresis: just above Dcr it keeps backing off; beyond Dcr + h it stops.
    assert nav.decide(obs(0.05, front=0.3)).vx < 0
    assert nav.decide(obs(0.10, front=0.5)).vx >= 0
    assert [e.to_mode for e in nav.events][:1] == ["REVERSE"]
    assert nav.events[0].cause == "front 0.20 m < Dcr 0.25 m"


def test_front_below_dmin_stops_forward_motion_and_turns_toward_the_plan() -> None:
    p = IWAParams()
    nav = Navigator()
    goal_left = (1.0, 2.0, 0.25)  # the plan leaves to the left
    cmd = nav.decide(obs(front=0.4, goal=goal_left))
    assert cmd == MotionCommand(wz=p.turn_rate_radps) and nav.state == "BLOCKED"
    nav = Navigator()
    cmd = nav.decide(obs(front=0.4, goal=(1.0, -2.0, 0.25)))
    assert cmd == MotionCommand(wz=-p.turn_rate_radps)


def test_front_below_dmin_with_the_goal_ahead_turns_away_from_what_it_mapped() -> None:
    p = IWAParams()
    # A wall ahead, nearer on the right: the same readings put it in the map, the plan
    # leaves to the left, and so does the turn; and the mirror image.
    nav = Navigator()
    assert nav.decide(obs(front=0.4, R1=0.5, R2=0.6)) == MotionCommand(wz=p.turn_rate_radps)
    assert nav.state == "BLOCKED"
    nav = Navigator()
    assert nav.decide(obs(front=0.4, L1=0.5, L2=0.6)) == MotionCommand(wz=-p.turn_rate_radps)


def test_a_side_below_dsmin_steps_away_from_it() -> None:
    p = IWAParams()
    nav = Navigator()
    assert nav.decide(obs(R2=0.15)) == MotionCommand(vx=0.5 * p.speed_mps, vy=p.sidestep_speed_mps)
    assert nav.state == "SIDESTEP_LEFT"
    nav = Navigator()
    assert nav.decide(obs(L3=0.15)) == MotionCommand(vx=0.5 * p.speed_mps, vy=-p.sidestep_speed_mps)
    assert nav.state == "SIDESTEP_RIGHT"


def test_safety_wins_over_the_plan_in_priority_order() -> None:
    nav = Navigator()
    nav.decide(obs(front=0.2, R2=0.1))  # Dcr and Dsmin at once: Dcr wins
    assert nav.state == "REVERSE"
    nav = Navigator()
    nav.decide(obs(front=0.4, R2=0.1))  # Dmin and Dsmin: Dmin wins
    assert nav.state == "BLOCKED"


def test_with_the_rear_blocked_it_turns_instead_of_reversing() -> None:
    nav = Navigator()
    cmd = nav.decide(obs(front=0.2, R3=0.1))
    assert nav.state == "BLOCKED" and cmd.vx == 0.0 and cmd.wz != 0.0


def test_it_turns_in_place_to_a_path_behind_it_then_walks() -> None:
    nav = Navigator()
    behind = (-3.0, 0.1, 0.25)
    cmd = nav.decide(obs(goal=behind))
    assert nav.state == "TURN" and cmd.vx == 0.0 and cmd.wz > 0
    # Turned to face the carrot (as the world would have turned it), it walks.
    facing = nav.carrot_error(obs(goal=behind))
    assert facing is not None and abs(facing) > 2.0
    cmd = nav.decide(obs(0.05, pose=(0.0, 0.0, facing), goal=behind))
    assert nav.state == "WALK" and cmd.vx > 0
    assert [(e.from_mode, e.to_mode) for e in nav.events] == [("WALK", "TURN"), ("TURN", "WALK")]


def test_it_stops_at_the_goal() -> None:
    nav = Navigator()
    assert nav.decide(obs(pose=(2.9, 0.0, 0.0))) == MotionCommand.stop()
    assert nav.state == "AT_GOAL"


def test_a_wall_ahead_cuts_the_plan_and_it_is_replanned_around() -> None:
    nav = Navigator()
    nav.decide(obs())
    straight = nav.plan.cells
    for k in range(10):  # a wall 0.8 m ahead of the front sensor, seen repeatedly
        nav.decide(obs(0.05 * (k + 1), front=0.8, R1=0.95, L1=0.95))
    _, ys = nav.grid.centres()
    ys_on_path = ys[np.array(nav.plan.cells)[:, 1]]
    assert nav.plan.cells != straight
    assert np.abs(ys_on_path).max() > 0.3  # around it, not through it
    assert nav.replans >= 2


# ------------------------------------------------------------------ in the world
BUILTIN = ["front", "front-right", "front-left", "multi"]
DEAD_ENDS = ["u_dead_end.toml", "v_trap.toml"]
#: The tests of the navigator in the world share one batch of its runs, on one worker.
WORLD_RUNS = pytest.mark.xdist_group("navigator-world-runs")


@functools.cache
def _runs() -> dict[str, dict]:  # type: ignore[type-arg]
    """The navigator's runs of the built-in scenes and the dead ends, stepped together
    (each log its run's alone), once per session."""
    scenes = [load_scenario(name) for name in BUILTIN]
    scenes += [parse_scenario((HERE / name).read_text(), name) for name in DEAD_ENDS]
    logs = run_batch(scenes, "navigator")
    return {name: metrics(log) for name, log in zip(BUILTIN + DEAD_ENDS, logs, strict=True)}


@WORLD_RUNS
@pytest.mark.parametrize("scene", BUILTIN)
def test_it_reaches_the_goal_of_the_built_in_scenes_without_touching(scene: str) -> None:
    m = _runs()[scene]
    assert m["reached_goal"] and m["collisions"] == 0, m


@WORLD_RUNS
@pytest.mark.parametrize("scene", DEAD_ENDS)
def test_it_escapes_dead_ends_deeper_than_its_sensors_see(scene: str) -> None:
    m = _runs()[scene]
    assert m["reached_goal"] and m["collisions"] == 0, m
