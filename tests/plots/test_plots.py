"""Figures, animation and board: each drawn from small logs, checked for the data it
should show; the CLI commands write their files."""

from __future__ import annotations

import functools
import subprocess
import sys
from pathlib import Path

import matplotlib.colors as mcolors
import numpy as np
import pytest
from matplotlib.figure import Figure

from hexakit.plots import figures as figs
from hexakit.plots.animation import animate, frame_indices
from hexakit.plots.board import CommandBoard
from hexakit.plots.common import FOOT_COLOURS, save
from hexakit.sim import Simulation, controller_for
from hexakit.world import load_scenario


@functools.cache
def short_runs() -> dict[str, figs.Run]:
    out = {}
    for name in figs.SCENES:
        sc = load_scenario(name)
        out[name] = figs.Run(sc, Simulation(sc, controller_for(sc)).run(8.0))
    return out


@functools.cache
def motions() -> dict[str, figs.SimLog]:
    return {m: figs.motion_run(m).log for m in figs.MOTIONS}


def test_fig9_lines_are_the_logged_trajectories() -> None:
    fig = figs.fig9_trajectories(short_runs())
    for ax, run in zip(fig.axes, short_runs().values(), strict=True):
        line = next(ln for ln in ax.get_lines() if ln.get_label() == "body (centre of gravity)")
        np.testing.assert_array_equal(np.asarray(line.get_xydata()), run.log.pose[:, :2])
        assert mcolors.to_hex(line.get_color()) == mcolors.to_hex("blue")
        stars = [ln for ln in ax.get_lines() if ln.get_marker() == "*" and ln.get_color() == "k"]
        assert len(stars) == 1  # obstacle centres as asterisks, one line for them all
        centres = [ob.centre for ob in run.scenario.obstacles]
        np.testing.assert_allclose(stars[0].get_xydata(), centres)
        assert ax.get_xlabel() == "x [m]" and run.scenario.name in ax.get_title()


def test_fig12_six_lines_in_the_paper_colours_on_a_dark_face() -> None:
    log = short_runs()["multi"].log
    fig = figs.fig12_feet_x(log)
    ax = fig.axes[0]
    lines = ax.get_lines()
    assert [mcolors.to_hex(ln.get_color()) for ln in lines] == [
        mcolors.to_hex(c) for c in FOOT_COLOURS
    ]
    assert sum(mcolors.to_rgb(ax.get_facecolor())) < 0.3
    np.testing.assert_array_equal(lines[2].get_ydata(), log.feet_world[:, 2, 0])


def test_fig10_covers_the_four_motions_with_joint_colours() -> None:
    fig = figs.fig10_joint_angles(motions())
    titles = [ax.get_title() for ax in fig.axes]
    for m in ("forward", "backward", "turn left", "turn right"):
        assert any(m in t for t in titles)
    colours = [mcolors.to_hex(ln.get_color()) for ln in fig.axes[0].get_lines()]
    assert colours == [mcolors.to_hex(c) for c in ("red", "blue", "green")]
    assert fig.axes[0].get_ylabel() == "angle [deg]"


def test_fig11_velocities_of_one_leg() -> None:
    log = short_runs()["multi"].log
    fig = figs.fig11_joint_velocities(log)
    whole = [ln for ln in fig.axes[1].get_lines() if ln.get_gid() != "first avoidance"]
    np.testing.assert_allclose(whole[1].get_ydata(), np.degrees(log.joint_velocity[:, 0, 1]))


def test_fig8_draws_18_leg_segments_per_scene() -> None:
    fig = figs.fig8_scenes_3d(short_runs())
    for ax in fig.axes:
        segs = [ln for ln in ax.get_lines() if ln.get_gid() == "leg segment"]
        rays = [ln for ln in ax.get_lines() if ln.get_gid() == "sensor ray"]
        assert len(segs) == 18 and len(rays) in (7, 12)  # the planar seven, + height beams


def test_extra_figures_and_identical_pixels(tmp_path: Path) -> None:
    log = short_runs()["multi"].log
    for make in (figs.footfall, figs.stability, figs.tracking, figs.sensors):
        assert isinstance(make(log), Figure)
    a = save(figs.fig9_trajectories(short_runs()), str(tmp_path / "a.png"))
    b = save(figs.fig9_trajectories(short_runs()), str(tmp_path / "b.png"))
    assert Path(a).read_bytes() == Path(b).read_bytes()


def test_board_callbacks_start_pause_and_reset_headless(tmp_path: Path) -> None:
    board = CommandBoard(scenario="front")
    board.advance(3)
    assert board.sim.time_s == 0.0  # not started
    board.start()
    board.advance(3)
    assert board.sim.time_s == pytest.approx(0.3)
    board.pause()
    board.advance(3)
    assert board.sim.time_s == pytest.approx(0.3)
    board.sliders["Dmin"].set_val(0.6)
    assert board.brain.params.d_min_m == pytest.approx(0.6)
    board.set_scenario("multi")
    assert board.sim.time_s == 0.0 and board.scenario.name == "multi"
    board.fig.savefig(tmp_path / "board.png")
    assert (tmp_path / "board.png").stat().st_size > 10_000
    assert len(board.ax_bars.patches) == len(board.sim.sensors.names) == 12  # with heights


def test_animation_frames(tmp_path: Path) -> None:
    from PIL import Image

    sc = load_scenario("front")
    log = Simulation(sc, controller_for(sc)).run(4.0)
    n = animate(log, sc, tmp_path / "a.gif", fps=10, speedup=5)
    assert n == len(frame_indices(log, 10, 5)) == 9  # every 0.5 s of 4 s, and the last
    assert Image.open(tmp_path / "a.gif").n_frames == n
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_cli_figures_writes_every_file(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "figures", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    names = {p.name for p in tmp_path.glob("*.png")}
    assert names == {
        "fig08_scenes_3d.png",
        "fig09_trajectories.png",
        "fig10_joint_angles.png",
        "fig11_joint_velocities.png",
        "fig12_feet_x.png",
        "footfall.png",
        "stability.png",
        "tracking.png",
        "sensors.png",
        "map.png",
        "fig10_joint_angles_continuous.png",
        "fig4-tuning-loop.png",
        "fig5-flowchart-iwa-paper.png",
        "fig5-flowchart-iwa.png",
    }
    assert names == {f"{stem}.png" for stem in figs.FIGURE_STEMS}
    # 4 scenes, 4 motions, the navigator's run, the motions in one run
    assert len(list((tmp_path / "logs").glob("*.npz"))) == 10
    again = subprocess.run(  # and back from those logs, without simulating
        [sys.executable, "-m", "hexakit.cli", "figures", "--out", str(tmp_path / "again")]
        + ["--from-logs", str(tmp_path / "logs")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert again.returncode == 0, again.stderr
    assert {p.name for p in (tmp_path / "again").glob("*.png")} == names


def test_cli_animate_and_bad_output(tmp_path: Path) -> None:
    from PIL import Image

    out, still = tmp_path / "front.gif", tmp_path / "still.png"
    argv = ["animate", "front", str(out), "--duration", "2", "--still", str(still)]
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", *argv], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert Image.open(out).n_frames == 5
    assert Image.open(still).format == "PNG"
    assert f"wrote {still}: its middle frame" in proc.stdout  # the still is reported too
    bad = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "animate", "front", str(tmp_path / "x.avi")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and "must end in .gif or .mp4" in bad.stderr


def test_cli_board_without_a_display_is_one_line_exit_2() -> None:
    import os

    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", "board"],
        capture_output=True,
        text=True,
        check=False,
        env=env,
    )
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "no display" in proc.stderr
