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
from hexakit.iwa import Observation
from hexakit.sim import SimConfig, SimLog, Simulation, fit_rigid_2d, metrics
from hexakit.world import parse_scenario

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


class Fixed:
    """A test controller: always the same command."""

    name = "fixed"

    def __init__(self, command: MotionCommand) -> None:
        self.command = command
        self.seen: list[Observation] = []

    def reset(self) -> None:
        self.seen.clear()

    def decide(self, obs: Observation) -> MotionCommand:
        self.seen.append(obs)
        return self.command

    @property
    def state(self) -> str:
        return "FIXED"


def run(command: MotionCommand, duration: float = 6.0, text: str = EMPTY) -> SimLog:
    sc = parse_scenario(text.format(duration=duration), "test")
    return Simulation(sc, Fixed(command)).run()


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


def test_body_height_roll_pitch_come_from_the_stance_feet() -> None:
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
    assert len(log.collisions) == 1 and log.collisions[0, 3] == 0
    m = metrics(log)
    assert m["collisions"] == 1 and m["min_clearance_m"] < 0.0 and log.max_penetration_m < 2e-3


def test_the_same_scenario_and_seed_give_identical_logs() -> None:
    text = WALL.replace("[start]", "[sensors]\nnoise_std_m = 0.01\n\n[start]")
    a = run(MotionCommand(vx=0.1, wz=0.2), duration=3.0, text=text)
    b = run(MotionCommand(vx=0.1, wz=0.2), duration=3.0, text=text)
    for name in ("pose", "joint_angle", "readings", "feet_world", "twist"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_the_controller_sees_the_readings_at_the_sensor_rate() -> None:
    sc = parse_scenario(WALL.format(duration=1.0), "t")
    ctrl = Fixed(MotionCommand.forward(0.1))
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
