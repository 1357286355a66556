"""The closed loop: odometry from the actual joints, collisions, determinism, logs."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hexakit.gait import MotionCommand
from hexakit.iwa import FixedCommand
from hexakit.kinematics.body import robot_points
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M
from hexakit.kinematics.odometry import plane_height_roll_pitch
from hexakit.sim import SimConfig, SimLog, Simulation, body_band, fit_rigid_2d, metrics
from hexakit.world import load_scenario, parse_scenario

EMPTY = """
name = "empty"
duration_s = {duration}
[start]
x = 0.0
y = 0.0
[goal]
x = 50.0
y = 50.0
"""

WALL = (
    EMPTY
    + """
[[obstacles]]
kind = "box"
x = 1.0
y = 0.0
width = 0.1
depth = 3.0
height = 0.3
"""
)


def run(command: MotionCommand, duration: float = 6.0, text: str = EMPTY) -> SimLog:
    sc = parse_scenario(text.format(duration=duration), "test")
    return Simulation(sc, FixedCommand(record=True, command=command)).run()


def test_forward_speed_follows_the_supporting_feet() -> None:
    """In mid-stance the body rests on the tripod and goes at the command (2%: the
    tracking error); at each tripod switch it rests on whichever feet are lowest, which
    costs a few percent of the stride (as a full 3D simulation says: benchmarks/)."""
    log = run(MotionCommand.forward(0.1))
    steady = log.t > 2.0
    tripod = steady & (log.stance.sum(axis=1) == 3)
    assert log.twist[tripod, 0].mean() == pytest.approx(0.1, rel=0.02)
    assert np.abs(log.twist[steady, 1]).mean() < 0.002
    speed = np.diff(log.pose[:, 0])[steady[1:]].mean() / 0.01
    assert 0.094 < speed < 0.1
    assert np.abs(log.pose[:, 1]).max() < 0.01 and np.abs(log.pose[:, 5]).max() < 0.01


def test_turning_in_place_does_not_drift() -> None:
    log = run(MotionCommand.turn_left(0.6), duration=6.0)
    assert np.hypot(log.pose[:, 0], log.pose[:, 1]).max() < 0.01
    yaw = np.unwrap(log.pose[:, 5])
    assert 0.57 < (yaw[-1] - yaw[200]) / (log.t[-1] - log.t[200]) <= 0.6


def test_crabbing_moves_sideways() -> None:
    log = run(MotionCommand.crab_left(0.08), duration=5.0)
    assert log.pose[-1, 1] > 0.25
    assert abs(log.pose[-1, 0]) < 0.02 and abs(log.pose[-1, 5]) < 0.02


def test_body_height_roll_pitch_come_from_the_supporting_feet() -> None:
    log = run(MotionCommand(vx=0.05, height=0.01, pitch=0.1), duration=3.0)
    assert log.pose[-1, 2] == pytest.approx(0.12, abs=2e-3)
    assert log.pose[-1, 4] == pytest.approx(0.1, abs=0.01)
    assert abs(log.pose[-1, 3]) < 0.01


def test_walking_into_a_wall_at_top_speed() -> None:
    log = run(MotionCommand.forward(1.0), duration=10.0, text=WALL)  # clipped to top speed
    assert log.clipped.any()
    radius = 0.266
    assert log.pose[-1, 0] == pytest.approx(0.95 - radius, abs=3e-3)
    assert (log.pose[:, 0] < 0.95).all()  # no tunnelling
    # Pressed against the wall the body touches it again and again: the feet cannot step
    # into the wall (their footholds are refused, the steps shortened to nothing), so the
    # push comes and goes. Every contact is with the wall, and none goes deeper than 2 mm.
    assert len(log.collisions) >= 1 and (log.collisions[:, 3] == 0).all()
    m = metrics(log)
    assert m["collisions"] >= 1 and m["min_clearance_m"] < 0.0 and log.max_penetration_m < 2e-3


def test_the_same_scenario_and_seed_give_identical_logs() -> None:
    text = WALL.replace("[start]", "[sensors]\nnoise_std_m = 0.01\n\n[start]")
    a = run(MotionCommand(vx=0.1, wz=0.2), duration=3.0, text=text)
    b = run(MotionCommand(vx=0.1, wz=0.2), duration=3.0, text=text)
    for name in ("pose", "joint_angle", "readings", "feet_world", "twist"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_the_controller_sees_the_readings_at_the_sensor_rate() -> None:
    sc = parse_scenario(WALL.format(duration=1.0), "t")
    ctrl = FixedCommand(record=True, command=MotionCommand.forward(0.1))
    Simulation(sc, ctrl, SimConfig(sensor_dt_s=0.05)).run()
    assert len(ctrl.seen) == 20
    assert ctrl.seen[0].reading("front") == pytest.approx(0.95 - 0.12)


def test_runs_end_at_the_goal() -> None:
    text = EMPTY.replace("x = 50.0\ny = 50.0", "x = 0.5\ny = 0.0")
    log = Simulation(parse_scenario(text.format(duration=30.0), "t")).run()
    m = metrics(log)
    assert m["reached_goal"] and m["time_to_goal_s"] < 10.0 and log.t[-1] == m["time_to_goal_s"]


def test_npz_round_trip_and_csv(tmp_path: Path) -> None:
    log = run(MotionCommand.forward(0.1), duration=1.0, text=WALL)
    path = log.save(tmp_path / "run.npz")
    back = SimLog.load(path)
    for name, value in vars(log).items():
        got = getattr(back, name)
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(got, value)
        else:
            assert got == value or (
                isinstance(value, float) and math.isnan(value) and math.isnan(got)
            )
    csv_path = log.to_csv(tmp_path / "run.csv")
    lines = csv_path.read_text().splitlines()
    assert len(lines) == len(log.t) + 1 and lines[0].startswith("t_s,x_m,y_m")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.npz"]  # no temporaries


def test_an_interrupted_save_leaves_no_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    log = run(MotionCommand.forward(0.1), duration=0.5)

    def crash(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez_compressed", crash)
    with pytest.raises(KeyboardInterrupt):
        log.save(tmp_path / "run.npz")
    assert list(tmp_path.iterdir()) == []


def test_fit_rigid_2d_recovers_a_motion() -> None:
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.3, 0.3, (3, 2))
    dx, dy, th = 0.01, -0.004, 0.02
    c, s = math.cos(th), math.sin(th)
    after = (pts - [dx, dy]) @ np.array([[c, -s], [s, c]])  # Rz(-θ)(p - d), rows
    assert fit_rigid_2d(pts, after) == pytest.approx((dx, dy, th), abs=1e-12)


def test_config_validation() -> None:
    from hexakit.errors import InputError

    with pytest.raises(InputError, match=r"gait_dt_s .* must be a whole multiple of servo_dt_s"):
        SimConfig(gait_dt_s=0.0105)


def test_cli_run_json_and_bad_file(tmp_path: Path) -> None:
    field = tmp_path / "f.toml"
    field.write_text(WALL.format(duration=2.0))
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "run", str(field), "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert set(out) == {
        "scenario",
        "controller",
        "stop_reason",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "reached_goal",
        "time_to_goal_s",
        "path_length_m",
        "collisions",
        "min_clearance_m",
        "min_stability_margin_m",
        "rms_tracking_error_deg",
    }
    assert out["sim_time_s"] == pytest.approx(2.0)
    field.write_text(WALL.format(duration=2.0).replace("width = 0.1", "width = 0"))
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "run", str(field)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert (
        proc.stderr.count("\n") == 1
        and "obstacles[0].width must be a positive number" in proc.stderr
    )


RAMP = (
    EMPTY
    + """
[terrain]
kind = "ramp"
x_start = 0.5
x_end = 2.5
rise_m = 0.35265           # 10 degrees: 2 m · tan 10°
"""
)

ROUGH = (
    EMPTY
    + """
[terrain]
kind = "rough"
amplitude_m = 0.02
wavelength_m = 0.4
seed = 0
"""
)


def local_ground(log: SimLog, text: str) -> np.ndarray:
    """(T,) the local ground: the plane through the ground under the six feet, at the body
    centre (world z, m)."""
    terrain = parse_scenario(text.format(duration=1.0), "t").terrain
    fw = log.feet_world
    under = np.stack([fw[..., 0] - log.pose[:, None, 0], fw[..., 1] - log.pose[:, None, 1]], -1)
    points = np.concatenate([under, terrain.height_at(fw[..., 0], fw[..., 1])[..., None]], -1)
    h, roll, pitch = plane_height_roll_pitch(points, np.ones(6, bool)).T  # level frame, z = 0
    return -h * np.sqrt(1 + np.tan(roll) ** 2 + np.tan(pitch) ** 2)


def supporting_gap(log: SimLog, text: str) -> np.ndarray:
    """Height of every supporting foot above the scenario's ground under it, m."""
    terrain = parse_scenario(text.format(duration=1.0), "t").terrain
    fw = log.feet_world
    return (fw[..., 2] - terrain.height_at(fw[..., 0], fw[..., 1]))[log.stance]


def test_on_flat_ground_the_tripod_supports_in_mid_stance() -> None:
    log = run(MotionCommand.forward(0.1), duration=4.0)
    phase = (log.t / 1.0) % 1.0  # the scene's 1 s cycle; legs 1, 3, 5 stand first
    mid = log.t > 1.0
    first = mid & (np.abs(phase - 0.25) < 0.1)
    second = mid & (np.abs(phase - 0.75) < 0.1)
    assert (log.stance[first] == [True, False, True, False, True, False]).all()
    assert (log.stance[second] == [False, True, False, True, False, True]).all()
    np.testing.assert_allclose(log.pose[mid, 2], 0.11, atol=3e-4)  # the joints' sag


def test_walking_up_a_ten_degree_ramp() -> None:
    log = run(MotionCommand.forward(0.1), duration=14.0, text=RAMP)
    on_slope = (log.pose[:, 0] > 0.8) & (log.pose[:, 0] < 2.2)
    assert on_slope.sum() > 300 and log.pose[-1, 0] > 1.2  # it climbs
    height = log.pose[:, 2] - local_ground(log, RAMP)
    np.testing.assert_allclose(height[on_slope], 0.11, atol=3e-3)  # the command's height
    # Nose up (REP 103: pitch − ), following the slope; 10° is within the 15° limit.
    np.testing.assert_allclose(log.pose[on_slope, 4], -math.radians(10), atol=math.radians(1))
    assert (np.abs(supporting_gap(log, RAMP)) <= CONTACT_TOLERANCE_M + 2e-4).all()


def test_walking_over_rough_ground() -> None:
    log = run(MotionCommand.forward(0.1), duration=10.0, text=ROUGH)
    assert log.pose[-1, 0] > 0.9 and abs(log.pose[-1, 1]) < 0.1
    steady = log.t > 2.0
    height = log.pose[:, 2] - local_ground(log, ROUGH)
    np.testing.assert_allclose(height[steady], 0.11, atol=3e-3)
    assert (np.abs(supporting_gap(log, ROUGH)) <= CONTACT_TOLERANCE_M + 2e-4).all()
    assert (log.stability_margin >= 0.0).all()  # the body rests on feet holding its COM


def test_the_robot_band_is_the_tilted_body_slab() -> None:
    robot = Simulation(parse_scenario(EMPTY.format(duration=1.0), "t")).geometry
    low, high = body_band(robot, 0.11, 0.0, 0.0)
    assert (low, high) == pytest.approx((0.11 - 0.02, 0.11 + 0.02))  # 4 cm thick, level
    low, high = body_band(robot, 0.11, 0.0, -math.radians(10))  # nose up on a ramp
    reach = 0.12 * math.sin(math.radians(10)) + 0.02 * math.cos(math.radians(10))
    assert (low, high) == pytest.approx((0.11 - reach, 0.11 + reach))
    sim = Simulation(
        parse_scenario(RAMP.format(duration=1.0), "t"),
        FixedCommand(record=True, command=MotionCommand()),
    )
    log = sim.run()
    legs = robot_points(log.joint_angle[-1], robot)
    assert sim.robot_band == pytest.approx(body_band(robot, *log.pose[-1, 2:5], legs))
    assert sim.robot_band[1] > body_band(robot, *log.pose[-1, 2:5])[1]  # the knees ride higher
    assert sim.world.band == pytest.approx(sim.robot_band, abs=2e-3)  # the world was told


def test_the_body_moves_as_a_3d_rigid_body_simulation_says() -> None:
    """hexakit's body displacement per gait cycle against MuJoCo driven by the same joint
    angles (benchmarks/reference_3d.py): within 5%."""
    pytest.importorskip("mujoco")
    import importlib.util

    path = Path(__file__).parent.parent / "benchmarks" / "reference_3d.py"
    spec = importlib.util.spec_from_file_location("reference_3d", path)
    assert spec is not None and spec.loader is not None
    reference = importlib.util.module_from_spec(spec)
    sys.modules["reference_3d"] = reference  # its dataclasses look themselves up there
    spec.loader.exec_module(reference)
    row = reference.compare(MotionCommand.forward(0.1), "walk", duration_s=5.0)
    assert row.error < 0.05
    assert row.reference.dx == pytest.approx(0.1, rel=0.1)  # the reference walks, too


def test_the_margin_done_block_by_block_is_the_margin_of_the_whole_run(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The log keeps the stability margin a block of rows at a time (not the feet seen
    from above for every row): blocks of 64 rows give the numbers one block of the whole
    run gives, and a log taken mid-run holds the rows so far."""
    import hexakit.simlog as simlog_module

    config = SimConfig(max_steps=300)
    whole = Simulation(load_scenario("front-right"), config=config).run()
    monkeypatch.setattr(simlog_module, "BLOCK_TICKS", 64)
    sim = Simulation(load_scenario("front-right"), config=config)
    for _ in range(100):
        sim.step()
    early = sim.log().stability_margin.copy()
    blocks = sim.run()
    np.testing.assert_array_equal(blocks.stability_margin, whole.stability_margin)
    np.testing.assert_array_equal(early, whole.stability_margin[:100])
    assert np.isfinite(whole.stability_margin).all() and whole.stability_margin.min() > 0


def test_step_returns_the_record_of_its_tick() -> None:
    """``step()`` says what happened in the tick: its index and time, the pose and twist
    the log holds for that row, the supporting feet, whether the sensors read, the new
    contacts, and at the last tick why the run ended; after the end it is not stepped."""
    sc = parse_scenario(WALL.format(duration=8.0), "wall")
    sim = Simulation(sc, FixedCommand(command=MotionCommand.forward(0.1)))
    ticks = []
    while tick := sim.step():
        ticks.append(tick)
    ticks.append(tick)
    log = sim.log()
    assert [t.index for t in ticks] == list(range(1, len(log.t) + 1))
    np.testing.assert_array_equal([t.t_s for t in ticks], log.t)
    np.testing.assert_array_equal([t.pose for t in ticks], log.pose)
    np.testing.assert_array_equal([t.twist for t in ticks], log.twist)
    np.testing.assert_array_equal([t.support for t in ticks], log.stance)
    np.testing.assert_array_equal([t.clearance_m for t in ticks], log.clearance)
    every = SimConfig().sensor_every
    assert [t.sensed for t in ticks] == [i % every == 0 for i in range(len(ticks))]
    assert sum(t.contacts for t in ticks) == len(log.collisions) > 0  # it walks into the wall
    assert not any(t.done for t in ticks[:-1]) and ticks[-1].done
    assert [t.stop_reason for t in ticks[:-1]] == [None] * (len(ticks) - 1)
    assert ticks[-1].stop_reason == log.stop_reason == "duration"
    again = sim.step()
    assert again is ticks[-1] and not again and sim.tick == len(log.t)


def test_a_run_interrupted_between_ticks_says_it_is_over() -> None:
    """Ctrl-C stops run(); step() after it answers done, "interrupted", and steps no more
    (its record was the last finished tick's, true, so `while sim.step()` spun for ever);
    stopped before its first tick it answers the start."""
    sc = parse_scenario(EMPTY.format(duration=5.0), "t")
    sim = Simulation(sc, FixedCommand(command=MotionCommand.forward(0.1)))
    real = sim._after_joints
    calls = {"n": 0}

    def interrupt_at_50(*args: object) -> object:
        calls["n"] += 1
        if calls["n"] == 50:
            raise KeyboardInterrupt
        return real(*args)  # type: ignore[arg-type]

    sim._after_joints = interrupt_at_50  # type: ignore[method-assign]
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    tick = sim.step()
    assert tick.done and not tick and tick.stop_reason == "interrupted" and tick.index == 49
    assert sim.step() == tick and sim.tick == 49
    first = Simulation(sc, FixedCommand(command=MotionCommand.forward(0.1)))
    first._after_joints = lambda *a: (_ for _ in ()).throw(KeyboardInterrupt())  # type: ignore[method-assign]
    with pytest.raises(KeyboardInterrupt):
        first.run()
    start = first.step()
    assert start.done and start.index == 0 and start.stop_reason == "interrupted"
