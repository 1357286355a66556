"""The controller arena: every controller on the same seeded fields, one table.

``hexakit bench`` builds a list of :class:`Task` (a controller, its parameter
overrides, a field), runs the tasks in batches of :data:`BATCH_RUNS` on any
``concurrent.futures`` executor (a process pool on this machine, or a Dask cluster's
``Client(...).get_executor()``: the same code for both; each batch stepped together by
:func:`hexakit.sim.run_batch`, each run as it is alone), appends one row per finished
run to ``runs.csv`` and writes the summary::

    tasks = make_tasks(["iwa", "go-to-goal"], fields=20, seed=0)
    rows = run_arena(tasks, out_dir, jobs=2)        # or executor=client.get_executor()
    write_summary(rows, out_dir)                    # summary.md, summary.png

A field is ``random:SEED`` (:func:`hexakit.world.fields.random_field`) or a scenario
file. Runs are deterministic, so the same tasks give the same rows (wall time aside)
whatever the executor and the number of jobs. Each row is appended to ``runs.csv`` in
one ``write`` on a file opened for appending, as its batch finishes, so a killed sweep
loses at most the batches in flight, and ``resume`` skips the tasks already there.
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import io
import json
import math
import os
import statistics
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from hexakit.errors import BatchError, InputError

if TYPE_CHECKING:
    from hexakit.simlog import SimLog
from hexakit.files import write_atomically

COLUMNS = (
    "task_id",
    "controller",
    "params",
    "field",
    "seed",
    "reached",
    "time_s",
    "path_m",
    "shortest_m",
    "path_ratio",
    "collisions",
    "min_clearance_m",
    "min_stability_margin_m",
    "stop_reason",
    "wall_time_s",
)
"""The columns of ``runs.csv``, one row per run (metres, seconds; empty: none)."""

BATCH_RUNS = 16
"""How many tasks a worker steps together at most (:func:`run_tasks`): the batch runner's
gain per robot is most of its gain at 16 (benchmarks/bench_batch.py), and smaller
batches keep both workers busy to the end and lose less to a kill."""

OUTPUT_FILES = ("runs.csv", "summary.md", "summary.png", "sweep.png")
"""What ``hexakit bench`` writes in its ``--out`` folder."""

RESULT_COLUMNS = tuple(c for c in COLUMNS if c != "wall_time_s")
"""The columns a reproduction repeats exactly (all but the wall time)."""


@dataclass(frozen=True)
class Task:
    """One run of the arena.

    Attributes
    ----------
    controller : str
        A registered controller name.
    params : tuple of (key, value)
        Parameter overrides for it, sorted by key (a sweep's grid point; empty: defaults).
    field : str
        ``random:SEED`` or the path of a scenario file.
    """

    controller: str
    params: tuple[tuple[str, Any], ...]
    field: str

    @property
    def params_text(self) -> str:
        """The overrides as one JSON object ("{}" for none)."""
        return json.dumps(dict(self.params), sort_keys=True)

    @property
    def task_id(self) -> str:
        """A key that names this task in ``runs.csv`` (for ``resume``)."""
        return f"{self.controller}|{self.params_text}|{self.field}"


def parse_sweep(spec: str) -> tuple[str, tuple[Any, ...]]:
    """``KEY=START:STOP:COUNT`` (COUNT evenly spaced values) or ``KEY=A,B,C``.

    >>> parse_sweep("d_min_m=0.3:0.6:4")
    ('d_min_m', (0.3, 0.4, 0.5, 0.6))
    >>> parse_sweep("default_side=left,right")
    ('default_side', ('left', 'right'))
    """
    from hexakit.config import parse_assignments

    key, sep, values = spec.partition("=")
    key = key.strip()
    if not sep or not key or not values.strip():
        raise InputError(f"--sweep {spec!r}: write KEY=START:STOP:COUNT or KEY=A,B,C")
    if ":" in values:
        parts = values.split(":")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except (ValueError, IndexError):
            raise InputError(
                f"--sweep {spec!r}: START:STOP:COUNT needs two numbers and a whole count"
            ) from None
        if len(parts) != 3 or not (math.isfinite(start) and math.isfinite(stop)):
            raise InputError(f"--sweep {spec!r}: START:STOP:COUNT needs finite numbers")
        if not 1 <= count <= 100:
            raise InputError(f"--sweep {spec!r}: COUNT must be from 1 to 100, got {count}")
        step = (stop - start) / (count - 1) if count > 1 else 0.0
        return key, tuple(round(start + i * step, 12) for i in range(count))
    items = [v.strip() for v in values.split(",")]
    if not all(items):
        raise InputError(f"--sweep {spec!r}: an empty value in the list")
    return key, tuple(parse_assignments([f"{key}={v}"], "--sweep")[key] for v in items)


def scene_files(specs: Iterable[str]) -> list[str]:
    """Scenario files from ``--scenes`` items: files, or folders (their ``*.toml``)."""
    out: list[str] = []
    for spec in specs:
        p = Path(spec)
        if p.is_dir():
            found = sorted(str(f) for f in p.glob("*.toml"))
            if not found:
                raise InputError(f"--scenes {spec!r}: a folder with no .toml file")
            out += found
        elif p.is_file() or spec in _builtin_names():
            out.append(spec)
        else:
            raise InputError(f"--scenes {spec!r}: no such file or folder, and not a built-in")
    return out


def _builtin_names() -> tuple[str, ...]:
    from hexakit.world.scenario import BUILTIN_SCENARIOS

    return BUILTIN_SCENARIOS


def make_tasks(
    controllers: Sequence[str],
    fields: int = 0,
    seed: int = 0,
    scenes: Sequence[str] = (),
    sweeps: Sequence[tuple[str, tuple[Any, ...]]] = (),
) -> list[Task]:
    """Every controller (at every grid point of ``sweeps``) on every field.

    The random fields are ``random:seed`` .. ``random:seed+fields-1``; ``scenes`` are
    scenario files or built-in names. Controller names, swept keys and the scenes (each
    loaded) are checked now, before anything runs or is written.
    """
    from hexakit.iwa.registry import make_params

    if fields < 0 or seed < 0:
        raise InputError(f"bench: --fields and --seed must be >= 0, got {fields}, {seed}")
    if sweeps and len(controllers) != 1:
        raise InputError("bench: --sweep varies one controller's parameters; name just one")
    grid: list[tuple[tuple[str, Any], ...]] = [()]
    for key, values in sweeps:
        grid = [(*point, (key, v)) for point in grid for v in values]
    grid = [tuple(sorted(point)) for point in grid]
    for name in controllers:
        for point in grid:
            make_params(name, dict(point), "--sweep")
    field_names = [f"random:{seed + i}" for i in range(fields)] + list(scenes)
    if not field_names:
        raise InputError("bench: no fields to run (give --fields N and/or --scenes)")
    from hexakit.sim import load

    for scene in scenes:  # a scene that does not load is refused before anything runs
        load(scene)
    return [Task(c, p, f) for c in controllers for p in grid for f in field_names]


@lru_cache(maxsize=64)
def _field(field: str) -> tuple[Any, float]:
    """The scenario of a field and its shortest collision-free path (m), cached."""
    from hexakit.geometry import phantomx
    from hexakit.sim import load
    from hexakit.world.fields import random_field, shortest_path_length
    from hexakit.world.world import robot_radius

    sc = random_field(int(field[7:])) if field.startswith("random:") else load(field)
    bounds = None
    if sc.arena is not None:
        a = sc.arena
        bounds = (a.x_min, a.x_max, a.y_min, a.y_max)
    shortest = shortest_path_length(
        sc.obstacles, sc.start[:2], sc.goal[:2], robot_radius(phantomx()), bounds=bounds
    )
    return sc, shortest


def _num(v: float | None) -> str:
    return "" if v is None or not math.isfinite(v) else repr(round(float(v), 6))


def run_task(task: Task) -> dict[str, str]:
    """Run one task to its end (:meth:`~hexakit.sim.Simulation.run`); its ``runs.csv``
    row (every value as text)."""
    from hexakit.sim import Simulation, controller_for
    from hexakit.simlog import metrics

    sc, shortest = _field(task.field)
    controller = controller_for(sc, task.controller, dict(task.params), "--sweep")
    t0 = time.perf_counter()
    m = metrics(Simulation(sc, controller).run())
    return _row(task, m, shortest, time.perf_counter() - t0)


def run_tasks(tasks: Sequence[Task]) -> list[dict[str, str]]:
    """Run ``tasks`` stepped together (:func:`~hexakit.sim.run_batch`: each run's log is
    its run's alone, so each row is :func:`run_task`'s but for the wall time, here the
    run's share of the batch's); their rows, in order.

    Raises :class:`~hexakit.errors.BatchError` naming the tasks whose runs failed (the
    others finished; :func:`run_arena` keeps their rows)."""
    rows, error = _batch_rows(tasks)
    if error is not None:
        raise error
    return rows


def _batch_rows(tasks: Sequence[Task]) -> tuple[list[dict[str, str]], BatchError | None]:
    """:func:`run_tasks`: the rows of the runs that finished, and the error naming the
    tasks whose runs failed (None if none did)."""
    from hexakit.sim import controller_for, run_batch
    from hexakit.simlog import metrics

    fields = [_field(t.field) for t in tasks]
    controllers = [
        controller_for(sc, t.controller, dict(t.params), "--sweep")
        for t, (sc, _) in zip(tasks, fields, strict=True)
    ]
    error = None
    logs: list[SimLog | None]
    try:
        logs = list(run_batch([sc for sc, _ in fields], controllers))
    except BatchError as exc:  # name the tasks; the logs stay here (they are not rows)
        failed = "; ".join(
            f"{tasks[i].task_id}: {type(e).__name__}: {e}" for i, e in sorted(exc.failures.items())
        )
        error = BatchError(f"bench: a run failed ({failed})", exc.failures, [])
        logs = [None if i in exc.failures else log for i, log in enumerate(exc.logs)]
    rows = [
        _row(t, metrics(log), shortest, log.wall_time_s)
        for t, (_, shortest), log in zip(tasks, fields, logs, strict=True)
        if log is not None
    ]
    return rows, error


def _row(task: Task, m: dict[str, Any], shortest: float, wall: float) -> dict[str, str]:
    """The ``runs.csv`` row of ``task`` from its run's metrics ``m``."""
    reached = bool(m["reached_goal"])
    ratio = m["path_length_m"] / shortest if reached and math.isfinite(shortest) else None
    return {
        "task_id": task.task_id,
        "controller": task.controller,
        "params": task.params_text,
        "field": task.field,
        "seed": task.field[7:] if task.field.startswith("random:") else "",
        "reached": "1" if reached else "0",
        "time_s": _num(m["time_to_goal_s"]),
        "path_m": _num(m["path_length_m"]),
        "shortest_m": _num(shortest),
        "path_ratio": _num(ratio),
        "collisions": str(m["collisions"]),
        "min_clearance_m": _num(m["min_clearance_m"]),
        "min_stability_margin_m": _num(m["min_stability_margin_m"]),
        "stop_reason": m["stop_reason"],
        "wall_time_s": f"{wall:.3f}",
    }


def read_runs(path: str | os.PathLike[str]) -> list[dict[str, str]]:
    """The rows of a ``runs.csv`` (a last line cut by a kill is dropped)."""
    p = Path(path)
    if not p.exists():
        return []
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: cannot read it as a hexakit bench runs.csv ({exc})") from None
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a row half-written when the sweep was killed
    try:
        rows = list(csv.DictReader(io.StringIO(text)))
    except csv.Error as exc:
        raise InputError(f"{p}: not a hexakit bench runs.csv ({exc})") from None
    if rows and (list(rows[0]) != list(COLUMNS) or any(None in r for r in rows)):
        raise InputError(f"{p}: not a hexakit bench runs.csv (columns {sorted(rows[0])})")
    return rows


_HEADER = dict(zip(COLUMNS, COLUMNS, strict=True))


def _csv_text(rows: Sequence[dict[str, str]]) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    for row in rows:
        w.writerow([row[c] for c in COLUMNS])
    return buf.getvalue().encode("utf-8")


class RunsFile:
    """``runs.csv``, appended one whole row per ``write`` (O_APPEND: rows never interleave)."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        fresh = not self.path.exists() or self.path.stat().st_size == 0
        self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        if fresh:
            self._write(_HEADER)

    def _write(self, row: dict[str, str]) -> None:
        os.write(self._fd, _csv_text([row]))

    def append(self, row: dict[str, str]) -> None:
        """Add one finished run."""
        self._write(row)
        os.fsync(self._fd)

    def close(self) -> None:
        os.close(self._fd)


def run_arena(
    tasks: Sequence[Task],
    out_dir: str | os.PathLike[str],
    *,
    jobs: int | None = None,
    executor: cf.Executor | None = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    batch: int = BATCH_RUNS,
) -> list[dict[str, str]]:
    """Run ``tasks`` (those not in ``out_dir/runs.csv`` already, with ``resume``) and
    return the rows of ``tasks``, sorted by task.

    ``executor``: any ``concurrent.futures`` executor (e.g. a Dask client's); default a
    process pool of ``jobs`` workers (default: the number of cores). ``resume`` keeps
    every row already in ``runs.csv`` (those of other tasks too: another controller's,
    another field's) and runs only the missing tasks; without it an existing
    ``runs.csv`` is replaced. The rows returned are those of ``tasks`` (what the summary
    describes). ``progress(done, total)`` is called per batch.

    The tasks go to the workers in batches of at most ``batch`` (:func:`run_tasks`; 1:
    each task alone, :func:`run_task`), as many batches as ``jobs`` (default the cores;
    with an ``executor`` and no ``jobs``, as few as ``batch`` allows) or a multiple of it,
    their sizes within one task of each other. A batch with a failed run keeps the rows of
    its finished runs, then raises its :class:`~hexakit.errors.BatchError`.
    """
    if not (isinstance(batch, int) and not isinstance(batch, bool) and batch >= 1):
        raise InputError(f"run_arena: batch must be a whole number >= 1, got {batch!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs_path = out / "runs.csv"
    wanted = {t.task_id for t in tasks}
    old = read_runs(runs_path) if resume else []
    kept = [r for r in old if r["task_id"] in wanted]
    done = {r["task_id"] for r in kept}
    todo = [t for t in tasks if t.task_id not in done]
    # runs.csv anew, whole (a row cut by a kill is dropped; with resume every whole row
    # stays), replacing the old file in one rename so that a kill now loses nothing.
    data = _csv_text([_HEADER, *old])

    def write_kept(fh: IO[bytes]) -> None:
        fh.write(data)

    write_atomically([(runs_path, write_kept)])
    sink = RunsFile(runs_path)
    rows = list(kept)
    total = len(tasks)
    own = executor is None
    pool: cf.Executor = (
        executor if executor is not None else cf.ProcessPoolExecutor(jobs or os.cpu_count() or 1)
    )
    chunks = _chunks(todo, batch, jobs or (None if executor else os.cpu_count()))
    futures: list[cf.Future[tuple[list[dict[str, str]], BatchError | None]]] = []
    try:
        futures = [pool.submit(_batch_rows if len(c) > 1 else _alone, c) for c in chunks]
        if progress is not None:
            progress(len(rows), total)
        for fut in cf.as_completed(futures):
            done_rows, error = fut.result()
            for row in done_rows:  # (a failed batch's finished runs are kept too)
                sink.append(row)
                rows.append(row)
            if error is not None:
                raise error
            if progress is not None:
                progress(len(rows), total)
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    finally:
        sink.close()
        if own:
            pool.shutdown(wait=True, cancel_futures=True)
    return sorted(rows, key=lambda r: r["task_id"])


def _alone(tasks: Sequence[Task]) -> tuple[list[dict[str, str]], BatchError | None]:
    """:func:`run_task` of each of ``tasks`` (a batch of one: the loop alone is faster)."""
    return [run_task(t) for t in tasks], None


def _chunks(todo: Sequence[Task], batch: int, workers: int | None) -> list[list[Task]]:
    """``todo`` in batches of at most ``batch``: as many as ``workers`` or a multiple of
    it (each worker the same share; one per task when that is fewer), their sizes within
    one of each other. With the workers unknown (another executor's), as few batches as
    ``batch`` allows."""
    if not todo:
        return []
    per = workers if workers is not None and workers >= 1 else 1
    count = min(per * math.ceil(len(todo) / (per * batch)), len(todo))
    base, extra = divmod(len(todo), count)
    out, start = [], 0
    for k in range(count):
        size = base + (1 if k < extra else 0)
        out.append(list(todo[start : start + size]))
        start += size
    return out


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval of a success rate (95% for the default z).

    >>> [round(v, 4) for v in wilson_interval(193, 200)]
    [0.9295, 0.9829]
    """
    if n <= 0:
        return (0.0, 1.0)
    if successes == 0:
        return (0.0, z * z / (n + z * z))  # the closed forms at the ends, free of rounding
    if successes == n:
        return (n / (n + z * z), 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def summary_table(rows: Sequence[dict[str, str]]) -> list[dict[str, Any]]:
    """Per controller and parameter set: runs, success, its 95% interval, collisions, and
    the median time to goal and path ratio of the runs that reached it."""
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["controller"], r["params"]), []).append(r)
    table = []
    for (name, params), rs in sorted(groups.items()):
        ok = [r for r in rs if r["reached"] == "1"]
        lo, hi = wilson_interval(len(ok), len(rs))
        times = [float(r["time_s"]) for r in ok if r["time_s"]]
        ratios = [float(r["path_ratio"]) for r in ok if r["path_ratio"]]
        table.append(
            {
                "controller": name,
                "params": params,
                "runs": len(rs),
                "reached": len(ok),
                "success": len(ok) / len(rs),
                "ci_low": lo,
                "ci_high": hi,
                "collisions": sum(int(r["collisions"]) for r in rs),
                "runs_with_collisions": sum(int(r["collisions"]) > 0 for r in rs),
                "median_time_s": statistics.median(times) if times else None,
                "median_path_ratio": statistics.median(ratios) if ratios else None,
            }
        )
    return table


def summary_markdown(rows: Sequence[dict[str, str]], command: str = "") -> str:
    """The ``summary.md`` text: one table, a row per controller (and parameter set)."""

    def f(v: float | None, spec: str) -> str:
        return "—" if v is None else format(v, spec)

    lines = ["# hexakit bench", ""]
    if command:
        lines += [f"Made by `{command}`.", ""]
    lines += [
        "| controller | params | reached | success (95% Wilson) | collisions (runs) "
        "| median time [s] | median path / shortest |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in summary_table(rows):
        lines.append(
            f"| {t['controller']} | {t['params'] if t['params'] != '{}' else 'defaults'} "
            f"| {t['reached']}/{t['runs']} | {100 * t['success']:.1f}% "
            f"({100 * t['ci_low']:.1f}–{100 * t['ci_high']:.1f}%) "
            f"| {t['collisions']} ({t['runs_with_collisions']}) "
            f"| {f(t['median_time_s'], '.1f')} | {f(t['median_path_ratio'], '.2f')} |"
        )
    lines += [
        "",
        "Path ratio: path length over the shortest collision-free path for the robot's "
        "circle (grid planner, `hexakit/world/fields.py`), over the runs that reached the goal.",
    ]
    return "\n".join(lines) + "\n"


def write_summary(
    rows: Sequence[dict[str, str]], out_dir: str | os.PathLike[str], command: str = ""
) -> list[Path]:
    """Write ``summary.md`` and ``summary.png`` (and ``sweep.png`` for a sweep)."""
    from hexakit.plots.arena import save_summary_figures

    out = Path(out_dir)
    table = summary_table(rows)
    sweep_keys = sorted({k for r in rows for k in json.loads(r["params"])})
    text = summary_markdown(rows, command)
    if sweep_keys:
        text += f"\nThe sweep over {', '.join(sweep_keys)}: `sweep.png`.\n"
    data = text.encode("utf-8")

    def write_md(fh: IO[bytes]) -> None:
        fh.write(data)

    written = write_atomically([(out / "summary.md", write_md)])
    written += save_summary_figures(table, rows, out, sweep_keys)
    return written
