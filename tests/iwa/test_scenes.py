"""The controllers in the closed loop: the paper's four scenes, dead ends, random fields."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from hexakit.iwa import ModeEvent
from hexakit.sim import SimLog, Simulation, controller_for, metrics, run_batch
from hexakit.world import load_scenario, parse_scenario
from hexakit.world.fields import random_field

#: Stated times to the goal (s), from the measured ones with about 25% to spare
#: (measured: iwa-paper 63, 63, 74, 64 s; iwa 46, 46, 46, 63 s).
SCENES = {
    "iwa-paper": {"front": 80.0, "front-right": 80.0, "front-left": 95.0, "multi": 80.0},
    "iwa": {"front": 60.0, "front-right": 60.0, "front-left": 60.0, "multi": 80.0},
}
FIRST_TURN = {"front": "TURN_LEFT", "front-right": "TURN_LEFT", "front-left": "TURN_RIGHT"}
IWAS = ("iwa-paper", "iwa")


#: The tests that share :func:`run`'s runs go to one pytest-xdist worker (``--dist
#: loadgroup`` in pyproject.toml), so each scene is simulated once per controller.
SHARED_RUNS = pytest.mark.xdist_group("paper-scene-runs")
DEAD_END = Path(__file__).parent / "dead_end.toml"
#: Every (scene, controller) the shared tests ask :func:`run` for: stepped as one batch.
SHARED = (
    [(name, c) for c in IWAS for name in SCENES["iwa"]]
    + [(DEAD_END, "iwa"), ("front", "bug2"), ("front", "dwa")]
    + [("confined", c) for c in IWAS]
)


@functools.cache
def _shared() -> dict[tuple[str | Path, str], tuple[SimLog, list[ModeEvent]]]:
    """The shared runs, stepped together by :func:`run_batch` (each log is its run's alone:
    tests/gait/test_batch.py and tests/sim), their mode changes read back from the logs."""
    scenes = [load_scenario(name) for name, _ in SHARED]
    logs = run_batch(scenes, [c for _, c in SHARED])
    return {
        key: (log, [ModeEvent(**e) for e in log.events])
        for key, log in zip(SHARED, logs, strict=True)
    }


def run(name: str | Path, controller: str = "iwa") -> tuple[SimLog, list[ModeEvent]]:
    """Each scene simulated once per controller and session (per worker: the tests that
    call it are in :data:`SHARED_RUNS`); shared by the tests."""
    return _shared()[(name, controller)]


@SHARED_RUNS
@pytest.mark.parametrize("controller", IWAS)
@pytest.mark.parametrize("name", list(SCENES["iwa"]))
def test_paper_scene_goal_reached_without_collision(name: str, controller: str) -> None:
    log, events = run(name, controller)
    m = metrics(log)
    assert m["reached_goal"], m
    assert m["collisions"] == 0 and m["min_clearance_m"] > 0.0
    assert m["time_to_goal_s"] <= SCENES[controller][name]
    assert "ASSESS" in [e.to_mode for e in events]  # the paper's halt and assess is logged


@SHARED_RUNS
@pytest.mark.parametrize("controller", IWAS)
@pytest.mark.parametrize("name", list(FIRST_TURN))
def test_paths_turn_as_fig9_describes(name: str, controller: str) -> None:
    """Fig. 9: front alone -> left; front and right -> left; front and left -> right."""
    log, events = run(name, controller)
    turns = [e.to_mode for e in events if e.to_mode.startswith("TURN_")]
    assert turns and turns[0] == FIRST_TURN[name]
    side = np.sign(log.pose[np.argmax(np.abs(log.pose[:, 1])), 1])  # where it swerved
    assert side == (1.0 if FIRST_TURN[name] == "TURN_LEFT" else -1.0)


def u_shape(depth_m: float, goal_behind_m: float, yaw_deg: float = 0.0) -> str:
    """A U of three boxes opening toward the robot (at the origin, facing +x), its
    back wall ``depth_m`` from the opening, the goal ``goal_behind_m`` behind it; the
    whole U turned by ``yaw_deg`` about the origin."""
    import math

    a = math.radians(yaw_deg)
    mouth = 0.8
    back = mouth + depth_m
    parts = [  # (x, y, width, depth) before turning
        (back, 0.0, 0.1, 1.7),
        (mouth + depth_m / 2, 0.8, depth_m + 0.1, 0.1),
        (mouth + depth_m / 2, -0.8, depth_m + 0.1, 0.1),
    ]
    gx, gy = back + goal_behind_m, 0.0

    def turn(x: float, y: float) -> tuple[float, float]:
        return x * math.cos(a) - y * math.sin(a), x * math.sin(a) + y * math.cos(a)

    text = f'name = "U {depth_m} m deep"\nduration_s = 240.0\n[start]\nx = 0.0\ny = 0.0\n'
    text += "[goal]\nx = {:.4f}\ny = {:.4f}\nradius = 0.25\n".format(*turn(gx, gy))
    for x, y, w, d in parts:
        tx, ty = turn(x, y)
        text += (
            f'[[obstacles]]\nkind = "box"\nx = {tx:.4f}\ny = {ty:.4f}\nwidth = {w}\n'
            f"depth = {d}\nyaw_deg = {yaw_deg}\nheight = 0.3\n"
        )
    return text


@SHARED_RUNS
def test_a_dead_end_is_escaped() -> None:
    log, _ = run(DEAD_END)
    m = metrics(log)
    assert m["reached_goal"] and m["collisions"] == 0 and m["time_to_goal_s"] <= 120.0


U_SHAPES = [(1.5, 0.0), (1.3, 25.0)]
#: Seeds neither the old 50-field test (0-49), the benchmark (0-199) nor the
#: development runs (1000-1039) used. (Six, one test each: the 200-field battery is
#: `hexakit bench`'s, in the README; 7006-7009, reached too, were cut for the suite's time.)
FIELD_SEEDS = range(7000, 7006)
#: The U and random-field tests share one batch of their runs, on one worker.
FIELD_RUNS = pytest.mark.xdist_group("field-runs")


@functools.cache
def _field_runs() -> dict[object, SimLog]:
    """The iwa's runs of the U shapes and the random fields, stepped as one batch."""
    keys: list[object] = [*U_SHAPES, *FIELD_SEEDS]
    scenes = [parse_scenario(u_shape(d, 1.2, yaw), "u") for d, yaw in U_SHAPES]
    scenes += [random_field(seed) for seed in FIELD_SEEDS]
    return dict(zip(keys, run_batch(scenes, "iwa"), strict=True))


@FIELD_RUNS
@pytest.mark.parametrize(("depth_m", "yaw_deg"), U_SHAPES)
def test_a_u_deeper_than_the_sensor_range_is_escaped(depth_m: float, yaw_deg: float) -> None:
    """The issue's failure: a U of 3 boxes opening toward the robot, deeper than the
    1 m sensor range, the goal 1.2 m behind it. (The second is a shape not tuned on.)"""
    log = _field_runs()[(depth_m, yaw_deg)]
    m = metrics(log)
    assert m["reached_goal"] and m["collisions"] == 0, (m, log.events[-5:])


@FIELD_RUNS
@pytest.mark.parametrize("seed", FIELD_SEEDS)
def test_random_fields(seed: int) -> None:
    """An unseen seeded field (5 boxes and circles, a free path guaranteed): reached, no
    collision."""
    m = metrics(_field_runs()[seed])
    assert m["reached_goal"] and m["collisions"] == 0, m


@SHARED_RUNS
@pytest.mark.parametrize("controller", ["bug2", "dwa"])
def test_the_baselines_pass_a_single_obstacle(controller: str) -> None:
    log, _ = run("front", controller)
    m = metrics(log)
    assert m["reached_goal"] and m["collisions"] == 0


def test_the_go_to_goal_baseline_collides_where_the_iwa_does_not() -> None:
    sc = load_scenario("front")
    log = Simulation(sc, controller_for(sc, "go-to-goal")).run(30.0)
    assert metrics(log)["collisions"] >= 1


def _story(events: list) -> list[tuple[str, str]]:  # type: ignore[type-arg]
    """Each (rule, mode entered) the first time it happens, in order."""
    from hexakit.report import _firsts

    return _firsts([e._asdict() for e in events])


@SHARED_RUNS
def test_b_front_right_reverses_and_side_steps_away_from_the_right() -> None:
    """Fig. 9(b): forward, backward (R1) and lateral (R3) movements, as the paper says:
    assess, turn left (the right is nearer), walk back when too close, step left."""
    _, events = run("front-right", "iwa-paper")
    assert _story(events) == [
        ("R2", "ASSESS"),
        ("R2 assess", "TURN_LEFT"),
        ("R2 done", "FORWARD"),
        ("R1", "REVERSE"),
        ("R1 done", "ASSESS"),
        ("R3", "SIDESTEP_LEFT"),
        ("R3 done", "FORWARD"),
    ]
    assert "SIDESTEP_RIGHT" not in {e.to_mode for e in events}  # it steps away from the right


@SHARED_RUNS
def test_c_front_left_mirrors_b() -> None:
    from hexakit.report import mirrored

    _, b = run("front-right", "iwa-paper")
    _, c = run("front-left", "iwa-paper")
    assert mirrored(_story(c)) == _story(b)
    assert ("R1", "REVERSE") in _story(c) and ("R3", "SIDESTEP_RIGHT") in _story(c)
    assert "SIDESTEP_LEFT" not in {e.to_mode for e in c}


@SHARED_RUNS
def test_b_is_no_longer_a_itself() -> None:
    """The issue's finding: (b)'s path was (a)'s, the right obstacle never mattered."""
    a, _ = run("front", "iwa-paper")
    b, _ = run("front-right", "iwa-paper")
    n = min(len(a.t), len(b.t))
    assert not np.allclose(a.pose[:n, :2], b.pose[:n, :2])


@SHARED_RUNS
def test_confined_iwa_paper_does_not_escape_and_iwa_does() -> None:
    """The paper's §5 limit: in front, right and left at once. The paper's rules assess
    and turn inside the U again and again for the whole run; the extended IWA's boundary following
    and no-progress escape (B1, B2) get out and reach the goal."""
    from hexakit.report import escape_time_s

    sc = load_scenario("confined")
    paper_log, paper_events = run("confined", "iwa-paper")
    iwa_log, _ = run("confined", "iwa")
    assert escape_time_s(paper_log, sc) is None
    assert metrics(paper_log)["collisions"] == 0
    turns = [e for e in paper_events if e.to_mode.startswith("TURN_")]
    assert len(turns) >= 10  # it keeps assessing and turning, and never gets out
    t = escape_time_s(iwa_log, sc)
    assert t is not None and t < 40.0  # measured 24.3 s
    m = metrics(iwa_log)
    assert m["reached_goal"] and m["collisions"] == 0
    from hexakit.iwa import IWA, PaperIWA
    from hexakit.iwa.paper import rule_of

    for log, cls in ((paper_log, PaperIWA), (iwa_log, IWA)):  # every change is in the table
        rows = {(t.from_mode.value, t.to_mode.value, t.rule) for t in cls.TRANSITIONS}
        seen = {(e["from_mode"], e["to_mode"], rule_of(e["cause"])) for e in log.events}
        assert seen and seen <= rows
