"""The arena (``hexakit bench``): tasks, deterministic rows on any executor, resume."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexakit import arena
from hexakit.cli import main
from hexakit.errors import InputError

SHORT = """
name = "{name}"
duration_s = 2.0
[start]
x = 0.0
y = 0.0
[goal]
x = {goal_x}
y = 0.0
[[obstacles]]
kind = "box"
x = 1.0
y = {y}
width = 0.3
depth = 0.3
height = 0.3
"""


@pytest.fixture
def scenes(tmp_path: Path) -> list[str]:
    out = []
    for i, (gx, y) in enumerate([(0.3, 0.8), (3.0, 0.0), (0.15, -0.9)]):
        p = tmp_path / "scenes" / f"s{i}.toml"
        p.parent.mkdir(exist_ok=True)
        p.write_text(SHORT.format(name=f"s{i}", goal_x=gx, y=y))
        out.append(str(p))
    return out


def results(rows: list[dict[str, str]]) -> list[tuple[str, ...]]:
    return sorted(tuple(r[c] for c in arena.RESULT_COLUMNS) for r in rows)


def test_sweeps_parse_and_make_a_grid() -> None:
    assert arena.parse_sweep("speed_mps=0.05,0.1") == ("speed_mps", (0.05, 0.1))
    assert arena.parse_sweep("d_min_m=0.3:0.6:4")[1] == (0.3, 0.4, 0.5, 0.6)
    for bad in ("d_min_m", "d_min_m=1:2", "d_min_m=1:2:0", "x=1,,2", "d=a:b:3"):
        with pytest.raises(InputError, match="--sweep"):
            arena.parse_sweep(bad)
    sweeps = [("d_min_m", (0.4, 0.5)), ("speed_mps", (0.05, 0.1, 0.15))]
    tasks = arena.make_tasks(["iwa"], fields=2, seed=7, sweeps=sweeps)
    assert len(tasks) == 2 * 3 * 2
    assert {t.field for t in tasks} == {"random:7", "random:8"}
    assert len({t.task_id for t in tasks}) == len(tasks)
    with pytest.raises(InputError, match="d_cr_m"):  # Dcr must stay below Dmin
        arena.make_tasks(["iwa"], 1, 0, sweeps=[("d_min_m", (0.1,))])
    with pytest.raises(InputError, match="name just one"):
        arena.make_tasks(["iwa", "go-to-goal"], 1, 0, sweeps=sweeps)


def test_wilson_interval_properties() -> None:
    lo, hi = arena.wilson_interval(0, 10)
    assert lo == 0.0 and 0.2 < hi < 0.35
    lo, hi = arena.wilson_interval(10, 10)
    assert hi == 1.0 and 0.65 < lo < 0.8
    for k in range(0, 51):
        lo, hi = arena.wilson_interval(k, 50)
        assert 0 <= lo <= k / 50 <= hi <= 1


def test_rows_are_the_same_on_one_or_two_processes_and_resume_skips(
    tmp_path: Path, scenes: list[str]
) -> None:
    tasks = arena.make_tasks(["iwa", "go-to-goal"], fields=0, scenes=scenes)
    one = arena.run_arena(tasks, tmp_path / "one", jobs=1)  # one batch of 6
    two = arena.run_arena(tasks, tmp_path / "two", jobs=2)  # two of 3
    alone = arena.run_arena(tasks, tmp_path / "alone", jobs=2, batch=1)  # each run alone
    assert len(one) == len(tasks) == 6
    assert results(one) == results(two) == results(alone)
    assert results(arena.read_runs(tmp_path / "two" / "runs.csv")) == results(two)
    reached = {r["field"]: r["reached"] for r in one if r["controller"] == "iwa"}
    assert reached[scenes[0]] == "1" and reached[scenes[1]] == "0"

    # A sweep killed mid-row: the cut row is dropped and run again, the others kept.
    runs = tmp_path / "two" / "runs.csv"
    text = runs.read_text()
    lines = text.splitlines(keepends=True)
    runs.write_text("".join(lines[:3]) + lines[3][:20])
    kept = {r["task_id"]: r["wall_time_s"] for r in arena.read_runs(runs)}
    assert len(kept) == 2
    again = arena.run_arena(tasks, tmp_path / "two", jobs=1, resume=True)
    assert results(again) == results(one)
    for r in again:
        if r["task_id"] in kept:
            assert r["wall_time_s"] == kept[r["task_id"]]  # not run again
    rows = list(csv.DictReader(runs.open()))
    assert len(rows) == 6 and len({r["task_id"] for r in rows}) == 6


def test_resume_with_other_tasks_keeps_every_row_of_the_file(
    tmp_path: Path, scenes: list[str]
) -> None:
    """A second battery with --resume (another controller) adds its rows: the first
    battery's rows stay in runs.csv, untouched; the rows returned are the second's."""
    out = tmp_path / "b"
    first = arena.run_arena(arena.make_tasks(["go-to-goal"], scenes=scenes), out, jobs=1)
    second = arena.run_arena(arena.make_tasks(["iwa"], scenes=scenes), out, jobs=1, resume=True)
    assert {r["controller"] for r in second} == {"iwa"} and len(second) == 3
    on_disk = arena.read_runs(out / "runs.csv")
    assert results(on_disk) == results(first + second)
    before = {r["task_id"]: r for r in first}
    assert all(r == before[r["task_id"]] for r in on_disk if r["controller"] == "go-to-goal")


def test_a_scene_that_does_not_load_is_refused_before_anything_is_written(
    tmp_path: Path, scenes: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\nduration_s = -1.0\n')
    out = tmp_path / "out"
    argv = ["bench", "--controllers", "iwa", "--scenes", scenes[0], str(bad), "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "bad.toml" in err
    assert not (out / "runs.csv").exists()


def test_bench_writes_the_table_and_figures(
    tmp_path: Path, scenes: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "b"
    argv = ["bench", "--controllers", "iwa", "--scenes", str(Path(scenes[0]).parent)]
    argv += ["--sweep", "speed_mps=0.05,0.1", "--jobs", "2", "--out", str(out)]
    assert main(argv) == 0
    text = (out / "summary.md").read_text()
    assert '| iwa | {"speed_mps": 0.05} | ' in text and "sweep.png" in text
    assert "Made by `hexakit bench --controllers iwa" in text
    for name in ("runs.csv", "summary.png", "sweep.png"):
        assert (out / name).stat().st_size > 0
    assert "success (95% Wilson)" in capsys.readouterr().out


def test_bench_refuses_bad_input_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    assert main(["bench", "--controllers", "iwa,warp", "--out", str(tmp_path / "x")]) == 2
    assert "unknown controller 'warp'" in capsys.readouterr().err
    assert main(["bench", "--scenes", str(tmp_path / "none"), "--out", str(tmp_path)]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra were absent
    argv = ["bench", "--fields", "1", "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install 'hexakit[cluster]'" in err


def test_a_dask_cluster_gives_the_same_rows(tmp_path: Path, scenes: list[str]) -> None:
    distributed = pytest.importorskip("distributed")
    tasks = arena.make_tasks(["iwa", "go-to-goal"], fields=0, scenes=scenes)
    local = arena.run_arena(tasks, tmp_path / "local", jobs=2)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = arena.run_arena(tasks, tmp_path / "dask", executor=client.get_executor())
    assert results(remote) == results(local)


def test_bench_scheduler_sends_the_tasks_to_a_dask_cluster(
    tmp_path: Path, scenes: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    distributed = pytest.importorskip("distributed")
    local = arena.run_arena(arena.make_tasks(["iwa"], scenes=scenes), tmp_path / "l", jobs=1)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        argv = ["bench", "--controllers", "iwa", "--scenes", *scenes]
        argv += ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path / "d")]
        assert main(argv) == 0
    assert "the Dask cluster at tcp://" in capsys.readouterr().out
    assert results(arena.read_runs(tmp_path / "d" / "runs.csv")) == results(local)


def test_a_bad_batch_size_is_refused(tmp_path: Path) -> None:
    tasks = arena.make_tasks(["iwa"], fields=1)
    for bad in (0, -2, 1.5, True):
        with pytest.raises(InputError, match="batch must be a whole number >= 1"):
            arena.run_arena(tasks, tmp_path, batch=bad)  # type: ignore[arg-type]


def test_a_failing_run_of_a_batch_names_its_task(monkeypatch: pytest.MonkeyPatch) -> None:
    from hexakit.errors import BatchError
    from hexakit.iwa import IWA

    def broken(self: IWA, obs: object) -> None:
        return None  # not a MotionCommand

    monkeypatch.setattr(IWA, "decide", broken)
    tasks = [arena.Task("iwa", (), "random:3"), arena.Task("go-to-goal", (), "random:4")]
    with pytest.raises(BatchError, match=r"bench: a run failed \(iwa\|\{\}\|random:3: InputError"):
        arena.run_tasks(tasks)


def test_a_failed_batch_keeps_its_finished_runs_rows(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The arena appends the rows of a batch's finished runs before raising its error."""
    import concurrent.futures as cf

    from hexakit.errors import BatchError
    from hexakit.iwa import IWA

    monkeypatch.setattr(IWA, "decide", lambda self, obs: None)
    tasks = [arena.Task("iwa", (), "random:3"), arena.Task("go-to-goal", (), "random:4")]
    with cf.ThreadPoolExecutor(1) as pool, pytest.raises(BatchError, match="random:3"):
        arena.run_arena(tasks, tmp_path, jobs=1, executor=pool)
    rows = arena.read_runs(tmp_path / "runs.csv")
    assert [r["task_id"] for r in rows] == [tasks[1].task_id]


@given(st.integers(0, 300), st.integers(1, 40), st.one_of(st.none(), st.integers(1, 16)))
def test_batches_share_the_tasks_evenly(n: int, batch: int, workers: int | None) -> None:
    todo = [arena.Task("iwa", (), f"random:{i}") for i in range(n)]
    chunks = arena._chunks(todo, batch, workers)
    assert [t for c in chunks for t in c] == todo  # every task once, in order
    sizes = [len(c) for c in chunks]
    assert all(1 <= k <= batch for k in sizes)
    assert not sizes or max(sizes) - min(sizes) <= 1
    if workers is not None:  # each worker the same number of batches (or one per task)
        assert len(chunks) % workers == 0 or len(chunks) == n
    if workers is None and n:
        assert len(chunks) == -(-n // batch)  # as few as the batch size allows
