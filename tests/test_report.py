"""``hexakit report``: the page, its verdicts and its files (quick mode; the full report
is measured by hand, see the README)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hexakit import cli
from hexakit.iwa.algorithm import IWA
from hexakit.iwa.paper import PaperIWA
from hexakit.iwa.registry import controller_names
from hexakit.report import IMAGES, SCENES, escape_time_s, make_report, mirrored, off_chart
from hexakit.sim import Simulation, controller_for
from hexakit.world import load_scenario


@pytest.fixture(scope="module")
def quick_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One quick report for the module, made by the command the page names."""
    out = tmp_path_factory.mktemp("report") / "r"
    argv = ["report", "--quick", "--jobs", "1", "--seed", "3", "--out", str(out)]
    assert cli.main(argv) == 0
    return out


def test_the_quick_report_writes_the_page_and_its_figures(quick_page: Path) -> None:
    out = quick_page
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["report.md", *(f"{s}.png" for s in IMAGES)]
    )
    page = (out / "report.md").read_text()
    assert "`hexakit report --quick --jobs 1 --seed 3 --out" in page
    assert "Quick mode" in page
    for name in controller_names():  # the table of every registered controller
        assert f"| {name} |" in page
    for scene in SCENES:
        assert scene in page
    for lib in ("hexakit", "python", "numpy", "pymunk", "matplotlib"):
        assert f"| {lib} |" in page
    assert "f_ij" in page and "Seed: 3" in page
    for image in IMAGES:
        assert f"{image}.png" in page
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def test_the_verdicts_are_computed_from_the_runs(quick_page: Path) -> None:
    rows = {
        line.split(" | ")[1]: line.split(" | ")[3]
        for line in (quick_page / "report.md").read_text().splitlines()
        if line.startswith("| ") and line.count(" | ") == 3 and "verdict" not in line
    }
    assert len(rows) == 12
    assert all(
        v.startswith(("**holds**", "**partly**", "**does not hold**")) for v in rows.values()
    )
    # 3 s is too short to reach a goal: the claims that need it do not hold, and say so
    keeps = next(v for k, v in rows.items() if k.startswith("After avoiding"))
    assert keeps.startswith("**does not hold**") and "✗ reaches (a)" in keeps
    # what the transition tables decide holds whatever the run length
    backward = next(v for k, v in rows.items() if "walking backward" in k)
    assert backward.startswith("**holds**")


def test_escape_time_is_when_the_centre_leaves_the_obstacles_box() -> None:
    sc = load_scenario("confined")
    log = Simulation(sc, controller_for(sc, "iwa")).run(2.0)
    assert escape_time_s(log, sc) is None  # 2 s in: still inside the U
    log.pose[-1, 0] = -5.0  # put the last sample outside
    assert escape_time_s(log, sc) == pytest.approx(log.t[-1])


def test_mirrored_swaps_left_and_right_only() -> None:
    assert mirrored([("R2 assess", "TURN_LEFT"), ("R3", "SIDESTEP_RIGHT"), ("R1", "REVERSE")]) == [
        ("R2 assess", "TURN_RIGHT"),
        ("R3", "SIDESTEP_LEFT"),
        ("R1", "REVERSE"),
    ]


def test_a_bad_out_is_one_line_and_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # type: ignore[type-arg]
    afile = tmp_path / "a-file"
    afile.write_text("x")
    assert cli.main(["report", "--quick", "--out", str(afile)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "report --out" in err and "not a folder" in err
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "report.md").mkdir()  # a folder where the page goes
    assert cli.main(["report", "--quick", "--out", str(tmp_path / "d")]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_bad_seed_or_jobs_are_refused(tmp_path: Path) -> None:
    from hexakit.errors import InputError

    with pytest.raises(InputError, match="seed"):
        make_report(tmp_path, quick=True, seed=-1)
    with pytest.raises(InputError, match="jobs"):
        make_report(tmp_path, quick=True, jobs=0)


def test_every_logged_change_of_multi_is_an_arrow_of_the_chart() -> None:
    """Fig. 5's check: iwa's B5 changes of posture (STAND → STEP over multi's bar) are
    arrows of its chart (listed beside the modes), as its mode changes are; a change no
    table has is caught."""
    sc = load_scenario("multi")
    events = Simulation(sc, controller_for(sc, "iwa")).run(duration_s=12.0).events
    assert any(e["cause"].startswith("B5") for e in events)  # the bar is stepped over
    assert any(not e["cause"].startswith("B5") for e in events)  # and modes change
    assert off_chart(events, IWA) == []
    forged = {"from_mode": "REVERSE", "to_mode": "SIDESTEP_LEFT", "cause": "R3: forged"}
    assert off_chart([*events, forged], IWA) == [forged]
    posture = next(e for e in events if e["cause"].startswith("B5"))
    assert off_chart([posture], PaperIWA) == [posture]  # the paper's IWA has no B5
