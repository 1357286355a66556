"""The hexakit command: output, and errors as one line on stderr with exit status 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from hexakit import __version__
from hexakit.cli import main


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"hexakit {__version__}"


def test_info_prints_the_robot(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "PhantomX" in out
    for name in ("f1", "f2", "f3", "f4", "f5", "f6"):
        assert f"  {name}    " in out
    assert "  1         90.0     0.052    0.000   theta1" in out  # Table 1, link 1
    assert "  3          0.0     0.138    0.000   theta3" in out
    assert "tibia   -160.0 ..    +0.0" in out
    assert "femur joint to foot 0.072 .. 0.204 m" in out


def test_ik_round_trip(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ik", "0.15", "0.02", "-0.09"]) == 0
    out = capsys.readouterr().out
    assert "(0.150000, 0.020000, -0.090000) m" in out


def test_fk(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fk", "0", "0", "0"]) == 0
    assert "(0.256000, 0.000000, 0.000000) m" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["ik", "0.5", "0", "0"], "out of reach"),
        (["ik", "0.1", "0", "0.1"], "past its limits"),
        (["ik", "nan", "0", "0"], "must be a finite number"),
        (["fk", "a", "0", "0"], "'a' is not a number"),
        (["nosuch"], "invalid choice"),
    ],
)
def test_errors_are_one_line_exit_2(argv: list[str], needle: str) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "hexakit.cli", *argv], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert needle in lines[0]
    assert "Traceback" not in proc.stderr


def test_tune_prints_gains_and_a_lower_iae(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["tune", "--maxiter", "2", "--popsize", "2", "--duration", "0.3", "--seed", "5"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    before, after = (
        float(v) for v in out.split("total IAE (Eq. 11): ")[1].split(" rad")[0].split(" -> ")
    )
    assert after <= before
    assert "kp = (" in out and "N*m/rad" in out


def test_tune_bad_duration_is_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["tune", "--duration", "-1"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("hexakit: error: tune: ") and "--duration [s] must be" in err


BLOCKED = """
name = "a 6 cm block across the way"
duration_s = 16.0
[start]
x = 0.0
y = 0.0
[goal]
x = 1.5
y = 0.0
[[obstacles]]
kind = "box"
x = 0.75
y = 0.0
width = 0.3
depth = 1.2
height = 0.06
"""


def test_a_run_that_misses_its_goal_says_where_it_ended_and_if_it_stalled(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """go-to-goal's planar sensors miss a 6 cm block: it walks to the face and stands
    there; the summary says where, how far from the goal, and that it stalled."""
    scene = tmp_path / "blocked.toml"
    scene.write_text(BLOCKED)
    assert main(["run", str(scene), "--controller", "go-to-goal"]) == 0
    out = capsys.readouterr().out
    assert "did not reach the goal" in out
    line = next(s for s in out.splitlines() if s.startswith("  ended at ("))
    x = float(line.split("(")[1].split(",")[0])
    assert 0.2 < x < 0.6  # at the block's face (0.6 m), short of the goal (1.5 m)
    assert line.endswith("(stalled)")
    assert main(["run", "front", "--duration", "3"]) == 0
    assert "(stalled)" not in capsys.readouterr().out  # walking on, not stalled
