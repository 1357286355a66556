"""Issue 9: every input refused cleanly, every output safe, every run traceable.

Nothing here touches a path outside its temporary directory: devices are stood in for
by FIFOs and symbolic links made in ``tmp_path``.
"""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import hexakit.sim
from hexakit.cli import main
from hexakit.errors import ScenarioError
from hexakit.sim import SimConfig, SimLog, Simulation
from hexakit.world import load_scenario, parse_scenario

OPEN = """
name = "open"
duration_s = {duration}
[start]
x = 0.0
y = 0.0
[goal]
x = {goal_x}
y = 0.0
"""


def scene(tmp_path: Path, duration: float = 1.0, goal_x: float = 30.0, extra: str = "") -> Path:
    path = tmp_path / "open.toml"
    path.write_text(OPEN.format(duration=duration, goal_x=goal_x) + extra)
    return path


def one_error_line(capsys: pytest.CaptureFixture[str], *needles: str) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("hexakit: error: "), err
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


@pytest.fixture
def no_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if a simulation starts: checks must come before the work."""

    def refuse(self: Simulation, *a: Any, **k: Any) -> None:
        raise AssertionError("the simulation ran before the outputs were checked")

    monkeypatch.setattr(Simulation, "run", refuse)


def strict_loads(text: str) -> Any:
    def refuse(name: str) -> None:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


# ------------------------------------------------------------------ outputs
def test_log_through_a_symlink_writes_the_target_and_keeps_the_link(tmp_path: Path) -> None:
    target = tmp_path / "real.npz"
    target.write_bytes(b"old")
    link = tmp_path / "link.npz"
    link.symlink_to(target)
    assert main(["run", str(scene(tmp_path)), "--log", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert SimLog.load(target).scenario_name == "open"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize("kind", ["fifo", "dir", "link-to-fifo"])
def test_a_path_that_is_not_a_regular_file_is_refused_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None, kind: str
) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    path = {"fifo": fifo, "dir": tmp_path, "link-to-fifo": tmp_path / "l.npz"}[kind]
    if kind == "link-to-fifo":
        path.symlink_to(fifo)
    assert main(["run", str(scene(tmp_path)), "--log", str(path)]) == 2
    line = one_error_line(capsys, "--log", str(path))
    assert ("a FIFO" in line) or ("a directory" in line)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # the FIFO is untouched


@pytest.mark.parametrize("flag", ["--log", "--csv"])
def test_a_missing_folder_is_refused_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None, flag: str
) -> None:
    bad = tmp_path / "nodir" / "x.out"
    assert main(["run", str(scene(tmp_path)), flag, str(bad)]) == 2
    one_error_line(capsys, flag, str(bad), "does not exist")


def test_a_log_must_be_named_npz(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None
) -> None:
    bad = tmp_path / "run.txt"
    assert main(["run", str(scene(tmp_path)), "--log", str(bad)]) == 2
    one_error_line(capsys, "--log must end in .npz", str(bad))
    assert not bad.exists()


def test_a_loop_of_links_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None
) -> None:
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    a.symlink_to(b)
    b.symlink_to(a)
    assert main(["run", str(scene(tmp_path)), "--log", str(a)]) == 2
    one_error_line(capsys, "loop")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_an_unwritable_folder_is_refused_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None
) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        assert main(["run", str(scene(tmp_path)), "--log", str(ro / "x.npz")]) == 2
        one_error_line(capsys, "cannot write")
    finally:
        ro.chmod(0o700)


def test_new_files_follow_the_umask_and_replaced_files_keep_their_mode(tmp_path: Path) -> None:
    sc = str(scene(tmp_path))
    old = os.umask(0o027)
    try:
        assert main(["run", sc, "--log", str(tmp_path / "a.npz")]) == 0
        assert stat.S_IMODE(os.stat(tmp_path / "a.npz").st_mode) == 0o640
        kept = tmp_path / "b.csv"
        kept.write_text("old")
        kept.chmod(0o604)
        assert main(["run", sc, "--csv", str(kept)]) == 0
        assert stat.S_IMODE(os.stat(kept).st_mode) == 0o604
        assert kept.read_text().startswith("t_s,")
    finally:
        os.umask(old)


def test_an_interrupt_between_the_log_and_the_csv_leaves_both_old(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sc = str(scene(tmp_path))
    npz, csv_path = tmp_path / "r.npz", tmp_path / "r.csv"
    npz.write_bytes(b"old log")
    csv_path.write_text("old csv")

    def interrupted(self: SimLog, fh: Any) -> None:
        fh.write(b"half")
        raise KeyboardInterrupt

    monkeypatch.setattr(SimLog, "_write_csv", interrupted)
    with pytest.raises(KeyboardInterrupt):
        hexakit.simlog.save_outputs(Simulation(load_scenario(sc)).run(), npz, csv_path)
    assert npz.read_bytes() == b"old log" and csv_path.read_text() == "old csv"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["open.toml", "r.csv", "r.npz"]


def test_json_is_strict_with_no_obstacle_and_with_infinite_values(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", str(scene(tmp_path)), "--json"]) == 0
    data = strict_loads(capsys.readouterr().out)
    assert data["min_clearance_m"] is None and data["time_to_goal_s"] is None
    assert data["stop_reason"] == "duration" and data["controller"] == "iwa"


def test_figures_out_a_file_is_refused_before_simulating(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import hexakit.plots.figures as figs

    monkeypatch.setattr(figs, "make_figures", lambda *a, **k: pytest.fail("simulated"))
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert main(["figures", "--out", str(afile)]) == 2
    one_error_line(capsys, "is not a folder")
    assert main(["figures", "--out", str(tmp_path / "new"), "--from-logs", str(afile)]) == 2
    one_error_line(capsys, "--from-logs")
    assert not (tmp_path / "new").exists()  # a refused run leaves no folder behind


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["front", "{tmp}/nodir/x.gif"], "does not exist"),
        (["front", "{tmp}/x.gif", "--still", "{tmp}/nodir/s.png"], "--still"),
        (["front", "{tmp}/x.gif", "--still", "{tmp}/s.jpg"], "--still must end in .png"),
        (["front", "{tmp}/x.avi"], "must end in .gif or .mp4"),
        (["front", "{tmp}/x.gif", "--fps", "0"], "--fps must be a whole number from 1"),
        (["front", "{tmp}/x.gif", "--fps", "0.4"], "is not a whole number"),
    ],
)
def test_animate_checks_its_outputs_before_simulating(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    no_simulation: None,
    args: list[str],
    needle: str,
) -> None:
    argv = ["animate", *(a.format(tmp=tmp_path) for a in args)]
    code = 2
    try:
        assert main(argv) == code
    except SystemExit as exc:  # argparse's own refusals
        assert exc.code == code
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and needle in err, err
        return
    one_error_line(capsys, needle)


def test_animate_mp4_without_ffmpeg_is_refused_before_simulating(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    no_simulation: None,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import shutil

    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert main(["animate", "front", str(tmp_path / "x.mp4")]) == 2
    one_error_line(capsys, "ffmpeg")


# ------------------------------------------------------------------- inputs
@pytest.mark.parametrize(
    ("old", "new", "needle"),
    [
        ("x = 0.0\ny = 0.0\n[goal]", "x = 1e308\ny = 0.0\n[goal]", "start.x must be a number"),
        ("[goal]\nx = 30.0", "[goal]\nx = -1e300", "goal.x must be a number between"),
        ("duration_s = 1.0", "duration_s = 1e9", "duration_s must be a number > 0 and <= 86400"),
    ],
)
def test_numbers_must_be_physical(old: str, new: str, needle: str) -> None:
    text = OPEN.format(duration=1.0, goal_x=30.0)
    assert old in text
    with pytest.raises(ScenarioError, match=needle):
        parse_scenario(text.replace(old, new), "s.toml")


def test_a_huge_box_and_a_million_rays_are_refused() -> None:
    base = OPEN.format(duration=1.0, goal_x=30.0)
    huge = base + '[[obstacles]]\nkind = "box"\nx = 5.0\ny = 0.0\nwidth = 1e308\n'
    huge += "depth = 1.0\nheight = 0.3\n"
    with pytest.raises(ScenarioError, match=r"obstacles\[0\].width must be a number > 0 and <="):
        parse_scenario(huge, "s.toml")
    with pytest.raises(ScenarioError, match=r"sensors.rays must be a whole number >= 1 and <= 64"):
        parse_scenario(base + "[sensors]\nrays = 1000000\n", "s.toml")


def test_a_start_against_the_arena_wall_is_refused() -> None:
    text = OPEN.format(duration=1.0, goal_x=3.0)
    text += "[arena]\nx_min = -0.1\nx_max = 5.0\ny_min = -2.0\ny_max = 2.0\n"
    with pytest.raises(ScenarioError, match="overlaps the arena wall"):
        parse_scenario(text, "s.toml")


def test_deeply_nested_toml_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "deep.toml"
    path.write_text("junk = " + "[" * 5000 + "]" * 5000 + "\n")
    assert main(["run", str(path)]) == 2
    one_error_line(capsys, "nested too deeply")


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["run", "front", "--seed", "-1"], "--seed must be a whole number from 0"),
        (["tune", "--popsize", "0"], "--popsize must be a whole number from 1"),
        (["run", "front", "--controller", ""], "invalid choice"),
        (["run", "front", "--duration", "inf"], "--duration [s] must be a finite number"),
        (["ik", "1e308", "0", "0"], "a coordinate [m] must be a finite number"),
    ],
)
def test_bad_arguments_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err and "Traceback" not in err, err


def test_tune_refuses_a_speed_the_gait_cannot_walk(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tune", "--speed", "5", "--maxiter", "1"]) == 2
    line = one_error_line(capsys, "--speed 5 m/s is faster than")
    assert "at most 0.2" in line


def test_a_scenario_path_says_what_it_is(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    loop = tmp_path / "loop.toml"
    loop.symlink_to(loop)
    dangling = tmp_path / "gone.toml"
    dangling.symlink_to(tmp_path / "nothing")
    cases = {
        str(tmp_path): "is a directory",
        str(fifo): "not a regular file",
        str(loop): "loop of symbolic links",
        str(dangling): "a symbolic link to nothing",
        str(tmp_path / "no.toml"): "no such scenario file",
    }
    for path, needle in cases.items():
        assert main(["run", path]) == 2
        one_error_line(capsys, needle)


def test_a_scenario_from_standard_input() -> None:
    text = OPEN.format(duration=0.5, goal_x=30.0)
    out = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "run", "-", "--json"],
        input=text,
        capture_output=True,
        text=True,
        check=True,
    )
    assert strict_loads(out.stdout)["scenario"] == "open"


def test_names_are_capped_and_control_characters_escaped(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = OPEN.format(duration=1.0, goal_x=30.0).replace('"open"', '"a\\u001b[31mred"')
    with pytest.raises(ScenarioError, match="printable characters"):
        parse_scenario(bad, "s.toml")
    with pytest.raises(ScenarioError, match="1 to 120 printable"):
        parse_scenario(OPEN.format(duration=1.0, goal_x=30.0).replace("open", "n" * 500), "s")
    weird = tmp_path / ("x\x1b[2J" + "y" * 300 + ".toml")
    assert main(["run", str(weird)]) == 2
    line = one_error_line(capsys)
    assert "\x1b" not in line and "\\x1b" in line and len(line) < 400


def test_a_closed_pipe_ends_quietly() -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "hexakit.cli", "info"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.read(10)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) in (0, 141)
    assert "Traceback" not in err and "BrokenPipe" not in err, err


def test_bare_command_prints_usage_and_help_shows_defaults(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main([]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith("hexakit: error: give a COMMAND")
    assert "run, " in err and "bench" in err  # the commands, named
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = capsys.readouterr().out
    assert "go-to-goal" in out and "iwa" in out  # the controllers are listed
    assert "(default: None)" not in out.replace("\n", " ") or "default:" in out
    with pytest.raises(SystemExit):
        main(["animate", "--help"])
    assert "(default: 10)" in capsys.readouterr().out


# --------------------------------------------------------------------- runs
def test_a_run_cut_by_the_step_cap_says_so(tmp_path: Path) -> None:
    sc = load_scenario(str(scene(tmp_path, duration=5.0)))
    log = Simulation(sc, config=SimConfig(max_steps=50)).run()
    assert log.stop_reason == "max_steps" and len(log.t) == 50
    assert hexakit.sim.metrics(log)["stop_reason"] == "max_steps"
    assert SimConfig().max_steps is None  # by default a run goes to its duration


def test_a_long_scenario_is_not_capped() -> None:
    sim = Simulation(load_scenario("front"), config=SimConfig())
    sim.set_duration(3600.0)
    assert sim._expected_ticks() == 360_000


def test_a_log_records_how_it_was_made_and_replays_exactly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "r.npz"
    argv = ["run", "front", "--duration", "3", "--param", "d_min_m=0.5", "--log", str(path)]
    assert main(argv) == 0
    capsys.readouterr()
    log = SimLog.load(path)
    meta = log.meta
    assert meta["controller"]["name"] == "iwa"
    assert meta["controller"]["params"]["d_min_m"] == 0.5
    assert meta["duration_override_s"] == 3.0 and meta["seed"] == 0
    assert meta["config"]["gait_dt_s"] == SimConfig().gait_dt_s
    assert meta["geometry"]["legs"][0]["tibia"] == 0.138
    assert log.controller_params["d_min_m"] == 0.5
    assert main(["run", "--from-log", str(path), "--json"]) == 0
    data = strict_loads(capsys.readouterr().out)
    assert data["reproduced"] is True and data["sim_time_s"] == 3.0


def test_a_param_is_checked_like_a_file_key(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "front", "--param", "d_min_m=-1"]) == 2
    one_error_line(capsys, "--param", "d_min_m")
    assert main(["run", "front", "--param", "warp_factor=9"]) == 2
    one_error_line(capsys, "unknown key 'warp_factor'", "d_min_m")


def test_the_seed_draws_the_sensor_noise(tmp_path: Path) -> None:
    wall = '[[obstacles]]\nkind = "box"\nx = 0.8\ny = 0.0\nwidth = 0.1\ndepth = 1.0\n'
    wall += "height = 0.3\n[sensors]\nnoise_std_m = 0.01\n"
    sc = load_scenario(str(scene(tmp_path, extra=wall)))
    a, b, c = (Simulation(sc, config=SimConfig(seed=s)).run().readings for s in (1, 1, 2))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    quiet = load_scenario("front")
    x, y = (Simulation(quiet, config=SimConfig(seed=s)).run(0.5).readings for s in (1, 2))
    np.testing.assert_array_equal(x, y)  # no noise in the built-in scenes: nothing to draw


@pytest.mark.parametrize(
    "content", [b"", b"PK\x03\x04 truncated", os.urandom(2000), b"\x93NUMPY junk"]
)
def test_a_corrupt_log_is_refused_without_pickle_advice(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "bad.npz"
    path.write_bytes(content)
    with pytest.raises(hexakit.errors.InputError, match="not a hexakit log") as info:
        SimLog.load(path)
    assert "pickle" not in str(info.value)


def test_a_truncated_log_is_refused(tmp_path: Path) -> None:
    sc = load_scenario("front")
    good = Simulation(sc).run(0.5).save(tmp_path / "good.npz")
    data = good.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(hexakit.errors.InputError, match="not a hexakit log"):
        SimLog.load(tmp_path / "cut.npz")


def test_ctrl_c_prints_one_line_keeps_the_log_and_exits_130(tmp_path: Path) -> None:
    log = tmp_path / "cut.npz"
    long_run = scene(tmp_path, duration=3000.0)  # minutes of wall time: surely interrupted
    proc = subprocess.Popen(
        [sys.executable, "-m", "hexakit.cli", "run", str(long_run), "--log", str(log)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(4.0)  # past start-up, into the run
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hexakit: interrupted at t = "), err
    assert "log kept up to t = " in lines[0]
    kept = SimLog.load(log)
    assert kept.stop_reason == "interrupted" and 0 < kept.t[-1] < 3000


def test_the_progress_bar_ends_at_the_time_the_run_ended(monkeypatch: pytest.MonkeyPatch) -> None:
    import io

    from hexakit.cli import _Progress

    fake = io.StringIO()
    monkeypatch.setattr(fake, "isatty", lambda: True)
    monkeypatch.setattr(sys, "stderr", fake)
    bar = _Progress(150.0, "multi", enabled=True)
    bar(40.0)
    assert bar.bar.total == 150.0 and bar.bar.n == 40.0
    bar.close(46.02)  # the goal was reached early: the bar closes full, at 46.02 s
    assert bar.bar.total == bar.bar.n == 46.02


def test_a_log_knows_its_robot(tmp_path: Path) -> None:
    from hexakit.geometry import phantomx

    tall = phantomx(standing_height=0.12)
    log = Simulation(load_scenario("front"), geometry=tall).run(0.3)
    back = SimLog.load(log.save(tmp_path / "t.npz"))
    assert back.geometry == tall
    down = back.feet_world[..., 2][back.stance]
    np.testing.assert_allclose(down, 0.0, atol=2e-3)  # the stance feet stand on the ground


def test_statistics_in_blocks_equal_the_whole(monkeypatch: pytest.MonkeyPatch) -> None:
    import hexakit.simlog

    sim = Simulation(load_scenario("front"))
    whole = sim.run(1.0)
    rms = float(np.degrees(np.sqrt(np.mean((whole.joint_target - whole.joint_angle) ** 2))))
    monkeypatch.setattr(hexakit.simlog, "BLOCK_TICKS", 7)
    blocks = Simulation(load_scenario("front")).run(1.0)
    m = hexakit.simlog.metrics(blocks)
    assert m["rms_tracking_error_deg"] == round(rms, 6)
    np.testing.assert_array_equal(blocks.pose, whole.pose)
    np.testing.assert_array_equal(blocks.stability_margin, whole.stability_margin)


def test_figures_from_bad_logs_say_so_in_one_line_and_write_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "front.npz").write_bytes(os.urandom(500))
    out = tmp_path / "figs"
    assert main(["figures", "--from-logs", str(logs), "--out", str(out)]) == 2
    line = one_error_line(capsys, "front.npz", "not a hexakit log")
    assert "pickle" not in line and not out.exists()
    Simulation(load_scenario("multi")).run(0.2).save(logs / "front.npz")  # another scene
    assert main(["figures", "--from-logs", str(logs), "--out", str(out)]) == 2
    one_error_line(capsys, "of the scene 'multi', not 'front'")
    assert not out.exists()


# ------------------------------------------- found by an adversarial review
def _tampered(tmp_path: Path, change: Any) -> Path:
    log = Simulation(load_scenario("front")).run(0.3)
    change(log)
    return log.save(tmp_path / "tampered.npz")


@pytest.mark.parametrize(
    "change",
    [
        lambda log: log.meta["config"].update(bogus=1),
        lambda log: log.meta["config"].update(gait_dt_s="x"),
        lambda log: log.meta["config"].update(gait_dt_s=1e-9, servo_dt_s=1e-9, sensor_dt_s=1e-9),
        lambda log: log.meta.update(controller="iwa"),
        lambda log: log.meta.update(gains={"kp": "a"}),
        lambda log: log.meta.update(geometry={"legs": [{"coxa": -1}]}),
    ],
)
def test_a_log_edited_by_hand_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: Any
) -> None:
    path = _tampered(tmp_path, change)
    assert main(["run", "--from-log", str(path)]) == 2
    one_error_line(capsys, str(path))


def test_a_log_that_would_unpack_to_gigabytes_is_refused_unread(tmp_path: Path) -> None:
    good = Simulation(load_scenario("front")).run(0.2)
    arrays = {f: np.asarray(getattr(good, f)) for f in ("t", "pose")}
    path = tmp_path / "bomb.npz"
    np.savez_compressed(path, log_format=np.asarray(2), big=np.zeros(40_000_000), **arrays)
    assert path.stat().st_size < 1_000_000
    with pytest.raises(hexakit.errors.InputError, match="'big' would unpack to 320000"):
        SimLog.load(path)


def test_a_log_with_inconsistent_arrays_is_refused(tmp_path: Path) -> None:
    log = Simulation(load_scenario("front")).run(0.2)
    log.t = log.t[:0]
    path = log.save(tmp_path / "empty.npz")
    with pytest.raises(hexakit.errors.InputError, match="non-empty"):
        SimLog.load(path)
    log = Simulation(load_scenario("front")).run(0.2)
    log.joint_angle = log.joint_angle[:-1]
    with pytest.raises(hexakit.errors.InputError, match="'joint_angle' has shape"):
        SimLog.load(log.save(tmp_path / "short.npz"))


def test_an_interrupted_log_replays_exactly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sim = Simulation(load_scenario("front"))
    for _ in range(137):
        sim.step()
    sim.stop_reason = "interrupted"
    path = sim.log().save(tmp_path / "cut.npz")
    assert main(["run", "--from-log", str(path), "--json"]) == 0
    data = strict_loads(capsys.readouterr().out)
    assert data["reproduced"] is True and data["stop_reason"] == "interrupted"


def test_a_replay_that_differs_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _tampered(tmp_path, lambda log: log.pose.__setitem__((5, 0), 99.0))
    assert main(["run", "--from-log", str(path)]) == 1
    err = capsys.readouterr().err
    assert "differs" in err and len(err.strip().splitlines()) == 1


def test_outputs_never_overwrite_inputs_or_each_other(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_simulation: None
) -> None:
    sc = scene(tmp_path)
    assert main(["run", str(sc), "--csv", str(sc)]) == 2
    one_error_line(capsys, "--csv would overwrite the input SCENARIO")
    log = tmp_path / "a.npz"
    log.write_bytes(b"x")
    assert main(["run", "--from-log", str(log), "--log", str(log)]) == 2
    one_error_line(capsys, "--log would overwrite the input --from-log")
    link = tmp_path / "s.png"
    link.symlink_to(tmp_path / "c.gif")
    assert main(["animate", "front", str(tmp_path / "c.gif"), "--still", str(link)]) == 2
    one_error_line(capsys, "OUT and --still name the same file")
    ro = tmp_path / "ro.npz"
    ro.write_bytes(b"keep")
    ro.chmod(0o444)
    assert main(["run", str(sc), "--log", str(ro)]) == 2
    one_error_line(capsys, "is read-only")
    for bad in (str(tmp_path / "new.npz") + "/", "-"):
        assert main(["run", str(sc), "--log", bad]) == 2
        one_error_line(capsys, "--log")


def test_figures_and_bench_check_every_file_they_will_write(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import hexakit.plots.figures as figs

    monkeypatch.setattr(figs, "scene_run", lambda name: pytest.fail("simulated first"))
    out = tmp_path / "o"
    (out / "fig12_feet_x.png").mkdir(parents=True)
    assert main(["figures", "--out", str(out)]) == 2
    one_error_line(capsys, "fig12_feet_x.png", "a directory")
    (out / "fig12_feet_x.png").rmdir()
    (out / "logs").write_text("not a folder")
    assert main(["figures", "--out", str(out)]) == 2
    one_error_line(capsys, "logs", "is not a folder")
    b = tmp_path / "b"
    (b / "summary.png").mkdir(parents=True)
    assert main(["bench", "--controllers", "iwa", "--fields", "1", "--out", str(b)]) == 2
    one_error_line(capsys, "summary.png", "a directory")
    (b / "summary.png").rmdir()
    (b / "runs.csv").write_bytes(b'garbage,"x\n\x00\xff')
    assert (
        main(["bench", "--controllers", "iwa", "--fields", "1", "--out", str(b), "--resume"]) == 2
    )
    one_error_line(capsys, "runs.csv")
    for ctrls, needle in (("", "names no controller"), ("iwa,iwa", "'iwa' twice")):
        assert main(["bench", "--controllers", ctrls, "--fields", "1", "--out", str(b)]) == 2
        one_error_line(capsys, needle)


def test_a_fake_builtin_log_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    fake = OPEN.format(duration=1.0, goal_x=3.0).replace('"open"', '"front"')
    Simulation(parse_scenario(fake, "fake")).run(0.2).save(logs / "front.npz")
    assert main(["figures", "--from-logs", str(logs), "--out", str(tmp_path / "f")]) == 2
    one_error_line(capsys, "is not hexakit's 'front'")


def test_closed_stdin_bad_backend_and_help_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "run", "-"],
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    env = {**os.environ, "MPLBACKEND": "bogus"}
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "animate", "front", "/nonexistent-dir/x.gif"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert proc.returncode == 2 and "MPLBACKEND" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    for sub in ("run", "bench", "animate", "tune", "figures"):
        with pytest.raises(SystemExit):
            main([sub, "--help"])
        assert "(default: None)" not in capsys.readouterr().out


def test_degenerate_obstacles_are_refused() -> None:
    base = OPEN.format(duration=1.0, goal_x=30.0) + '[[obstacles]]\nkind = "box"\nx = 5.0\n'
    base += "y = 0.0\nwidth = {w}\ndepth = 0.5\nheight = {h}\n"
    with pytest.raises(ScenarioError, match=r"width must be a number >= 0.001"):
        parse_scenario(base.format(w="1e-300", h="0.3"), "s")
    with pytest.raises(ScenarioError, match=r"height must be a number >= 0.001"):
        parse_scenario(base.format(w="0.5", h="1e-300"), "s")
