"""``hexakit report``: the paper's claims next to what hexakit does, on one page.

It runs the paper's scenes (Fig. 8-9 (a)-(d)) and the confined scene (its §5 limit) with
every registered controller, the motions of Fig. 10, and a small tuning run (Eq. 11-12),
and writes ``report.md`` with the figures beside it. For each of the paper's claims the
page gives the paper's words (paraphrased, after ``shared/paper-notes.md``), hexakit's
number or figure, and a verdict **computed from the runs** (the logged events, the
metrics, the transition tables), never written in by hand. Then the table of the
controllers on the scenes, the escape times from the confinement, the tuning table,
and the versions and seed it was made with.

``quick=True`` (``hexakit report --quick``) shortens every run and the tuning, for the
tests: its numbers and verdicts are not the report's, and the page says so.

Everything here is SI (m, s, rad); degrees only in the figures' axes.
"""

from __future__ import annotations

import math
import os
import platform
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import IO, Any, Literal

import numpy as np

from hexakit import __version__
from hexakit.control.tuning import TuningResult
from hexakit.errors import InputError, OutputError
from hexakit.files import output_file, write_atomically
from hexakit.iwa.algorithm import IWA
from hexakit.iwa.paper import Mode, PaperIWA, rule_of
from hexakit.iwa.registry import controller_names
from hexakit.sim import SimConfig, SimLog, Simulation, controller_for, metrics
from hexakit.world import Scenario, load_scenario

PAPER_SCENES = ("front", "front-right", "front-left", "multi")
"""Fig. 8-9 (a)-(d)."""
CONFINED = "confined"
"""The §5 limit: obstacles at once in front, right and left."""
SCENES = (*PAPER_SCENES, CONFINED)
PANEL = {"front": "(a)", "front-right": "(b)", "front-left": "(c)", "multi": "(d)"}
QUICK_DURATION_S = 3.0
"""Every run's length in quick mode, s."""


@dataclass(frozen=True)
class TuningBudget:
    """How much tuning the report does (per joint, the paper's way)."""

    method: Literal["nelder-mead", "differential-evolution", "genetic"]
    maxiter: int
    """Generations per joint."""
    popsize: int
    """Population per parameter (3 per joint)."""
    duration_s: float
    """Seconds of walking forward tracked, s."""


TUNING = TuningBudget("genetic", maxiter=8, popsize=4, duration_s=1.0)
"""The report's tuning budget (small, so the report stays under two minutes)."""
QUICK_TUNING = TuningBudget("genetic", maxiter=1, popsize=2, duration_s=0.2)
IMAGES = (
    "fig4-tuning-loop",
    "fig5-flowchart-iwa-paper",
    "fig5-flowchart-iwa",
    "fig9-iwa-paper",
    "fig10-continuous",
)
"""The PNGs written beside ``report.md``."""
DEFAULT_JOBS = min(2, os.cpu_count() or 1)
"""Processes for the scene runs unless told (two: the report is timed on two cores)."""


# ------------------------------------------------------------------ the runs
@dataclass
class SceneRun:
    """One controller on one scene: its metrics, events and escape time."""

    scene: str
    controller: str
    metrics: dict[str, Any]
    events: list[dict[str, Any]]
    escape_s: float | None
    """When the centre first left the obstacles' bounding box, s (None: never)."""
    log: SimLog | None = None
    """Kept for the figures (``iwa-paper`` and ``iwa`` only)."""


def escape_time_s(log: SimLog, scenario: Scenario) -> float | None:
    """When the robot's centre first leaves the bounding box of the scene's obstacles
    (world frame, m), s; None if it never does (or the scene has no obstacles).

    For the ``confined`` scene that box is the U the robot starts in: leaving it is
    escaping the confinement.
    """
    if not scenario.obstacles:
        return None
    pts = np.concatenate([np.asarray(o.outline()) for o in scenario.obstacles])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    xy = log.pose[:, :2]
    out = ~np.all((xy >= lo) & (xy <= hi), axis=1)
    if not out.any():
        return None
    return float(log.t[int(np.argmax(out))])


def run_scene(
    scene: str, controller: str, seed: int, duration_s: float | None, keep_log: bool
) -> SceneRun:
    """Run ``controller`` on the built-in ``scene`` (to its end, or ``duration_s``)."""
    sc = load_scenario(scene)
    brain = controller_for(sc, controller)
    log = Simulation(sc, brain, SimConfig(seed=seed)).run(duration_s)
    return SceneRun(
        scene,
        controller,
        metrics(log),
        list(log.events),
        escape_time_s(log, sc),
        log if keep_log else None,
    )


def _run_task(task: tuple[str, str, int, float | None, bool]) -> SceneRun:
    return run_scene(*task)


# ------------------------------------------------------------------ the claims
@dataclass
class Claim:
    """One row of the claims table."""

    where: str
    """Where the paper says it (section or figure)."""
    paper: str
    """The paper's words, paraphrased."""
    shown: str
    """hexakit's number or figure."""
    verdict: str
    """"holds", "partly" or "does not hold", with why."""


def _rules(events: Sequence[dict[str, Any]]) -> list[tuple[str, str]]:
    """(rule, mode entered) of each event, in order."""
    return [(rule_of(str(e["cause"])), str(e["to_mode"])) for e in events]


def _first_turn(events: Sequence[dict[str, Any]]) -> str | None:
    return next((to for _, to in _rules(events) if to.startswith("TURN_")), None)


def _firsts(events: Sequence[dict[str, Any]]) -> list[tuple[str, str]]:
    """Each (rule, mode) pair the first time it happens, in order: the scene's story."""
    out: list[tuple[str, str]] = []
    for pair in _rules(events):
        if pair not in out:
            out.append(pair)
    return out


def mirrored(pairs: Sequence[tuple[str, str]]) -> list[tuple[str, str]]:
    """``pairs`` with LEFT and RIGHT swapped in the mode names."""
    swap = {"LEFT": "RIGHT", "RIGHT": "LEFT"}
    out = []
    for rule, mode in pairs:
        head, _, side = mode.rpartition("_")
        out.append((rule, f"{head}_{swap[side]}" if head and side in swap else mode))
    return out


def scene_behaviours(events: Sequence[dict[str, Any]]) -> dict[str, bool]:
    """Which of the paper's behaviours the events show: turned, reversed (R1),
    side-stepped (R3) and assessed (R2)."""
    pairs = _rules(events)
    return {
        "turned": any(to.startswith("TURN_") for _, to in pairs),
        "reversed": any(rule == "R1" for rule, _ in pairs),
        "side-stepped": any(rule == "R3" for rule, _ in pairs),
        "assessed": any(rule == "R2" for rule, _ in pairs),
    }


def _verdict(checks: dict[str, bool]) -> str:
    marks = "; ".join(f"{'✓' if v else '✗'} {k}" for k, v in checks.items())
    if all(checks.values()):
        return f"**holds** ({marks})"
    if not any(checks.values()):
        return f"**does not hold** ({marks})"
    return f"**partly** ({marks})"


def _story(events: Sequence[dict[str, Any]], limit: int = 7) -> str:
    pairs = _firsts(events)
    text = " → ".join(f"{rule}>{mode}" for rule, mode in pairs[:limit])
    return text + (" …" if len(pairs) > limit else "")


def _time(m: dict[str, Any]) -> str:
    t = m.get("time_to_goal_s")
    return f"{t:.1f} s" if isinstance(t, (int, float)) and math.isfinite(t) else "—"


def off_chart(events: Sequence[dict[str, Any]], controller: type[PaperIWA]) -> list[dict[str, Any]]:
    """The logged changes of ``events`` that are not an arrow of ``controller``'s chart
    (Fig. 5): neither a row of its ``TRANSITIONS`` (from mode, to mode, rule) nor, for
    ``iwa``, a change of posture of its ``POSTURES`` (B5: STAND, STEP, CROUCH, which
    the chart lists beside the modes)."""
    rows = {(t.from_mode.value, t.to_mode.value, t.rule) for t in controller.TRANSITIONS}
    rows |= {(a, b, rule) for a, b, rule, _ in getattr(controller, "POSTURES", ())}
    return [
        e for e in events if (e["from_mode"], e["to_mode"], rule_of(str(e["cause"]))) not in rows
    ]


def claims(
    runs: dict[tuple[str, str], SceneRun],
    tuning: TuningResult,
    motion_log: SimLog,
    duration_s: float | None,
) -> list[Claim]:
    """The claims table, each verdict computed from the runs."""
    paper = {s: runs[(s, "iwa-paper")] for s in SCENES}
    out: list[Claim] = []

    a = paper["front"]
    out.append(
        Claim(
            "Fig. 9(a)",
            "One obstacle in front, both sides free: the robot halts, assesses and turns "
            "left (its default side), then reaches the target.",
            f"iwa-paper: {_story(a.events)}; reached {a.metrics['reached_goal']}, "
            f"{_time(a.metrics)}, {a.metrics['collisions']} collisions",
            _verdict(
                {
                    "turns left first": _first_turn(a.events) == "TURN_LEFT",
                    "reaches the goal": bool(a.metrics["reached_goal"]),
                    "no collision": a.metrics["collisions"] == 0,
                }
            ),
        )
    )
    b, c = paper["front-right"], paper["front-left"]
    for run, side, turn, step in (
        (b, "right", "TURN_LEFT", "SIDESTEP_LEFT"),
        (c, "left", "TURN_RIGHT", "SIDESTEP_RIGHT"),
    ):
        kinds = scene_behaviours(run.events)
        out.append(
            Claim(
                f"Fig. 9{PANEL[run.scene]}",
                f"Obstacles in front and on the {side}: forward, backward and lateral "
                f"movements; the robot turns away from the nearer {side}.",
                f"iwa-paper: {_story(run.events)}; reached {run.metrics['reached_goal']}, "
                f"{_time(run.metrics)}",
                _verdict(
                    {
                        f"turns {turn[5:].lower()} first": _first_turn(run.events) == turn,
                        "reverses (R1)": kinds["reversed"],
                        f"side-steps away from the {side} (R3)": any(
                            r == "R3" and to == step for r, to in _rules(run.events)
                        ),
                        "reaches the goal": bool(run.metrics["reached_goal"]),
                    }
                ),
            )
        )
    out.append(
        Claim(
            "Fig. 9(c)",
            "Front and left mirrors front and right.",
            "the rules' first firings in (c), sides swapped, against (b)'s",
            _verdict({"same story mirrored": mirrored(_firsts(c.events)) == _firsts(b.events)}),
        )
    )
    d = paper["multi"]
    kinds = scene_behaviours(d.events)
    # The paper gives no rule for the body's height: iwa-paper keeps it; iwa's B5 raises
    # the body (and the step) over (d)'s low bar. Both runs are read.
    d_iwa = runs.get(("multi", "iwa"))
    log_h = d_iwa.log if d_iwa is not None else None
    height = bool(log_h is not None and np.any(np.abs(log_h.command[:, 3]) > 1e-3))
    postures = [
        e["to_mode"]
        for e in (d_iwa.events if d_iwa is not None else [])
        if e["cause"].startswith("B5")
    ]
    out.append(
        Claim(
            "Fig. 9(d)",
            "Many obstacles: the robot combines turning, side-stepping and changes of body height.",
            f"iwa-paper: {_story(d.events)}; iwa (B5, the paper has no rule for it): "
            f"postures {' → '.join(postures) or 'none'}",
            _verdict(
                {
                    "turns": kinds["turned"],
                    "side-steps": kinds["side-stepped"],
                    "changes body height": height,
                }
            ),
        )
    )
    reached = {s: bool(paper[s].metrics["reached_goal"]) for s in PAPER_SCENES}
    out.append(
        Claim(
            "§3.B",
            "After avoiding, the robot keeps its trajectory to the target.",
            "iwa-paper reaches: "
            + ", ".join(f"{PANEL[s]} {'yes' if v else 'no'}" for s, v in reached.items()),
            _verdict({f"reaches {PANEL[s]}": v for s, v in reached.items()}),
        )
    )
    # R1 then turn: after every R1 the robot ends reversing, assesses and turns.
    ok, n_r1 = True, 0
    for run in paper.values():
        pairs = _rules(run.events)
        for k, (rule, _) in enumerate(pairs):
            if rule == "R1":
                n_r1 += 1
                nxt = [to for _, to in pairs[k + 1 : k + 3]]
                done = len(nxt) < 2 and not run.metrics["reached_goal"]  # cut off at the end
                ok &= done or (
                    nxt[:1] == ["ASSESS"] and nxt[1:2] in (["TURN_LEFT"], ["TURN_RIGHT"])
                )
    out.append(
        Claim(
            "§3.B",
            "Too close to turn (D < Dcr): stop and walk backward first, then turn.",
            f"{n_r1} reversals (R1) in iwa-paper's runs, each followed by ASSESS and a turn",
            _verdict({"reverses somewhere": n_r1 > 0, "then assesses and turns": ok}),
        )
    )
    e_paper, e_iwa = paper[CONFINED].escape_s, runs[(CONFINED, "iwa")].escape_s
    limit_s = duration_s if duration_s is not None else load_scenario(CONFINED).duration_s

    def esc(t: float | None) -> str:
        return f"{t:.1f} s" if t is not None else f"never within {limit_s:.0f} s"

    out.append(
        Claim(
            "§5",
            "A limit: escapes are slow in confined spaces, with obstacles at once in front, "
            "on the right and on the left.",
            f"escape from `confined`: iwa-paper {esc(e_paper)}, iwa {esc(e_iwa)}",
            _verdict(
                {
                    "iwa-paper is slower than iwa": (e_paper is None and e_iwa is not None)
                    or (e_paper is not None and e_iwa is not None and e_paper > e_iwa)
                }
            ),
        )
    )
    leave_reverse = sorted({t.rule for t in PaperIWA.TRANSITIONS if t.from_mode is Mode.REVERSE})
    iwa_reverse = sorted({t.rule for t in IWA.TRANSITIONS if t.from_mode is Mode.REVERSE})
    out.append(
        Claim(
            "§5",
            "A limit: no obstacle avoidance while walking backward (future work).",
            f"rules that end REVERSE: iwa-paper {', '.join(leave_reverse)}; "
            f"iwa {', '.join(iwa_reverse)} (B3: the rear sensors)",
            _verdict({"iwa-paper's reversal watches nothing behind": "B3" not in leave_reverse}),
        )
    )
    f0 = np.asarray(tuning.joint_iae_initial, dtype=float)
    f1 = np.asarray(tuning.joint_iae_final, dtype=float)
    rose = int(np.sum(f1 > f0 + 1e-12))
    out.append(
        Claim(
            "§3.A, Eq. 11-12",
            "One PID per joint, tuned by minimising each joint's IAE, f_ij = ∫|e_ij| dt.",
            f"18 searches ({tuning.method}, seed {tuning.seed}): total IAE "
            f"{tuning.iae_initial:.4f} → {tuning.iae_final:.4f} rad·s; {rose} of 18 rose",
            _verdict(
                {"the IAE falls": tuning.iae_final < tuning.iae_initial, "no f_ij rises": rose == 0}
            ),
        )
    )
    q = np.degrees(motion_log.joint_angle[:, 0, :])
    moves = {}
    for name in dict.fromkeys(motion_log.controller_state.tolist()):
        sel = motion_log.controller_state == name
        moves[name] = bool(np.all(np.ptp(q[sel], axis=0) > 1.0))
    out.append(
        Claim(
            "Fig. 10",
            "Joint angles of one leg (coxa, femur, tibia) while walking forward, backward, "
            "turning left and right.",
            "![Fig. 10](fig10-continuous.png) (leg f1, one run)",
            _verdict({f"all three joints move walking {k}": v for k, v in moves.items()}),
        )
    )
    n_events, outside = 0, 0
    for (_, ctrl), run in runs.items():
        if ctrl in ("iwa-paper", "iwa"):
            n_events += len(run.events)
            outside += len(off_chart(run.events, PaperIWA if ctrl == "iwa-paper" else IWA))
    out.append(
        Claim(
            "Fig. 5",
            "The IWA's flowchart (not in the text).",
            "drawn from the controllers' transition tables: "
            "[iwa-paper](fig5-flowchart-iwa-paper.png), [iwa](fig5-flowchart-iwa.png); "
            f"{n_events} logged mode changes checked",
            _verdict({"every logged change is an arrow of the chart": outside == 0}),
        )
    )
    return out


# ------------------------------------------------------------------ the page
def versions() -> dict[str, str]:
    """hexakit's, Python's and the main libraries' versions."""
    out = {"hexakit": __version__, "python": platform.python_version()}
    for lib in ("numpy", "pymunk", "matplotlib", "scipy"):
        try:
            out[lib] = metadata.version(lib)
        except metadata.PackageNotFoundError:
            out[lib] = "not installed"
    return out


def _cell(run: SceneRun) -> str:
    m = run.metrics
    mark = "✓" if m["reached_goal"] else "✗"
    return f"{mark} {_time(m)}, {m['collisions']} coll."


@dataclass
class Report:
    """What :func:`make_report` found (also written as ``report.md``)."""

    runs: dict[tuple[str, str], SceneRun]
    claims: list[Claim]
    tuning: TuningResult
    seed: int
    quick: bool
    files: list[Path] = field(default_factory=list)


def markdown(report: Report, controllers: Sequence[str], command: str) -> str:
    """The page, as Markdown."""
    r = report
    lines = ["# hexakit reproduction report", ""]
    lines += [
        f"Made by `{command}` with seed {r.seed}. The paper gives no numbers: every number "
        "here is hexakit's own, measured on the runs below; every verdict is computed "
        "from them (the logged mode changes, the metrics, the transition tables).",
        "",
    ]
    if r.quick:
        lines += [
            f"**Quick mode**: every run cut to {QUICK_DURATION_S:.0f} s and a token tuning "
            "budget. These numbers and verdicts are a smoke test, not the report.",
            "",
        ]
    lines += ["## The paper's claims", ""]
    lines += ["| where | the paper says (paraphrased) | hexakit | verdict |", "|---|---|---|---|"]
    for c in r.claims:
        lines.append(f"| {c.where} | {c.paper} | {c.shown} | {c.verdict} |")
    lines += ["", "## Figures", ""]
    lines += [
        "![Fig. 9, iwa-paper on (a)-(d)](fig9-iwa-paper.png)",
        "",
        "![Fig. 5, iwa-paper](fig5-flowchart-iwa-paper.png)",
        "",
        "![Fig. 5, iwa](fig5-flowchart-iwa.png)",
        "",
        "![Fig. 4, the tuning loop](fig4-tuning-loop.png)",
        "",
        "![Fig. 10, one continuous trace](fig10-continuous.png)",
        "",
    ]
    lines += ["## Every controller on the paper's scenes", ""]
    head = [f"{PANEL.get(s, '')} {s}".strip() for s in SCENES]
    lines += ["| controller | " + " | ".join(head) + " |", "|---" * (len(SCENES) + 1) + "|"]
    for ctrl in controllers:
        cells = [_cell(r.runs[(s, ctrl)]) for s in SCENES]
        lines.append(f"| {ctrl} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Each cell: reached the goal (✓/✗), time to the goal, collisions (contacts counted "
        "by pymunk). `confined` is the paper's §5 limit: walls in front, right and left, "
        "open behind, the goal beyond the front wall.",
        "",
        "## Escaping the confinement",
        "",
        "| controller | escape time (centre leaves the U's bounding box) |",
        "|---|---|",
    ]
    for ctrl in controllers:
        e = r.runs[(CONFINED, ctrl)].escape_s
        lines.append(f"| {ctrl} | {f'{e:.1f} s' if e is not None else 'never'} |")
    t = r.tuning
    budget = QUICK_TUNING if r.quick else TUNING
    lines += [
        "",
        "## Tuning, per joint (Eq. 11-12)",
        "",
        f"A small budget so that the report stays quick: {budget.method}, "
        f"{budget.maxiter} generations of {budget.popsize}×3 per joint, on "
        f"{budget.duration_s} s of walking forward with the gravity load, from the "
        f"untuned gains; {t.evaluations} candidates in {t.wall_time_s:.1f} s. "
        "`hexakit tune --per-joint --method genetic` runs the full search.",
        "",
        "```text",
        t.table(),
        "```",
        "",
        "## Made with",
        "",
        "| | version |",
        "|---|---|",
    ]
    lines += [f"| {k} | {v} |" for k, v in versions().items()]
    lines += ["", f"Seed: {r.seed} (the runs' `SimConfig.seed` and the tuning's).", ""]
    return "\n".join(lines)


def make_report(
    out: str | Path,
    *,
    quick: bool = False,
    seed: int = 0,
    jobs: int | None = None,
    progress: Callable[[str], None] | None = None,
    command: str = "hexakit report",
) -> Report:
    """Run everything and write ``out/report.md`` with its PNGs; returns the report.

    Parameters
    ----------
    out : path
        The folder (made if missing; checked with :func:`~hexakit.files.output_folder`
        by the caller before the work).
    quick : bool
        Cut every run to :data:`QUICK_DURATION_S` and tune with :data:`QUICK_TUNING`.
    seed : int
        The runs' and the tuning's seed (>= 0).
    jobs : int, optional
        Processes for the scene runs (1: in this process); default :data:`DEFAULT_JOBS`.
    progress : callable, optional
        Called with a short message before each step (a progress bar).
    """
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"report: the seed must be a whole number >= 0, got {seed!r}")
    jobs = DEFAULT_JOBS if jobs is None else jobs
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"report: jobs must be a whole number >= 1, got {jobs!r}")
    from hexakit.control import stance_load_torque
    from hexakit.control.tuning import UNTUNED_GAINS, motion_targets, tune_gains
    from hexakit.gait import MotionCommand
    from hexakit.geometry import phantomx
    from hexakit.plots.common import save
    from hexakit.plots.figures import (
        Run,
        fig9_trajectories,
        fig10_joint_angles_continuous,
        sequence_run,
    )
    from hexakit.plots.flowchart import iwa_flowcharts, tuning_loop

    tell = progress if progress is not None else (lambda msg: None)
    out_dir = Path(out)
    planned = [out_dir / "report.md", *(out_dir / f"{s}.png" for s in IMAGES)]
    for path in planned:  # every file is checked before any run
        if path.exists() or path.is_symlink():
            output_file(path, "report --out")
    controllers = controller_names()
    duration = QUICK_DURATION_S if quick else None
    length = {s: load_scenario(s).duration_s for s in SCENES}
    tasks = sorted(  # the longest scenes first: the pool's last task is a short one
        (
            (scene, ctrl, seed, duration, ctrl in ("iwa-paper", "iwa"))
            for ctrl in controllers
            for scene in SCENES
        ),
        key=lambda task: -length[task[0]],
    )
    runs: dict[tuple[str, str], SceneRun] = {}
    if jobs == 1:
        for task in tasks:
            tell(f"run {task[1]} on {task[0]}")
            run = _run_task(task)
            runs[(run.scene, run.controller)] = run
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for task, run in zip(tasks, pool.map(_run_task, tasks), strict=True):
                tell(f"ran {task[1]} on {task[0]}")
                runs[(run.scene, run.controller)] = run
    tell("run the motions of Fig. 10")
    motion = sequence_run(stretch_s=1.0 if quick else None)
    tell("tune (Eq. 11-12)")
    budget = QUICK_TUNING if quick else TUNING
    robot = phantomx()
    targets, stance = motion_targets(
        robot, ((MotionCommand.forward(0.1), 1.0),), duration_s=budget.duration_s
    )
    load = stance_load_torque(targets, stance, robot, robot.body_mass_kg)
    tuning = tune_gains(
        targets,
        method=budget.method,
        mode="per_joint",
        seed=seed,
        maxiter=budget.maxiter,
        popsize=budget.popsize,
        external_torque=load,
        initial=UNTUNED_GAINS,
    )
    report = Report(runs, claims(runs, tuning, motion.log, duration), tuning, seed, quick)
    tell("draw the figures")
    paper_runs = {}
    for s in PAPER_SCENES:
        log = runs[(s, "iwa-paper")].log
        if log is None:  # pragma: no cover - kept for iwa-paper by the tasks above
            raise OutputError(f"report: the log of iwa-paper on {s} was not kept")
        paper_runs[s] = Run(load_scenario(s), log)
    figures = {
        "fig4-tuning-loop": tuning_loop(),
        **iwa_flowcharts(),
        "fig9-iwa-paper": fig9_trajectories(paper_runs),
        "fig10-continuous": fig10_joint_angles_continuous(motion.log),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    for stem in IMAGES:
        report.files.append(Path(save(figures[stem], out_dir / f"{stem}.png")))
    text = markdown(report, controllers, command)

    def write(fh: IO[bytes]) -> None:
        fh.write(text.encode())

    report.files[:0] = write_atomically([(out_dir / "report.md", write)])
    return report


__all__ = [
    "CONFINED",
    "PAPER_SCENES",
    "SCENES",
    "Claim",
    "Report",
    "SceneRun",
    "claims",
    "escape_time_s",
    "make_report",
    "markdown",
    "mirrored",
    "run_scene",
    "scene_behaviours",
    "versions",
]
