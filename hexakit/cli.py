"""The ``hexakit`` command.

    hexakit --version
    hexakit info                      the default robot: legs, DH table, limits, reach
    hexakit fk COXA FEMUR TIBIA       foot of one leg from joint angles in degrees
    hexakit ik X Y Z                  joint angles (degrees) for a foot in metres, and back
    hexakit tune [--method M] [--seed N]   PID gains by minimising the IAE (Eq. 11)
    hexakit run SCENARIO [--controller NAME] [--param KEY=VALUE] [--duration S] [--seed N]
                [--log out.npz] [--csv out.csv] [--json]
    hexakit run --from-log out.npz    run again exactly as the log says it was made
    hexakit controllers               the registered controllers, one line each
    hexakit figures [--out DIR] [--from-logs DIR] [--svg]   the paper's Fig. 4-12 and more
    hexakit report [--out DIR] [--seed N] [--jobs J] [--quick]   the reproduction report
    hexakit animate SCENARIO OUT.gif [--3d] [--fps F] [--speedup K]
    hexakit board [--scenario NAME|FILE]   the interactive command board (needs a display)

Degrees appear here, at the edge, and nowhere inside. Every error hexakit raises on
purpose (:class:`~hexakit.errors.HexakitError`) and every bad argument becomes one line
on stderr and exit status 2, with no traceback. Output paths are checked before any
simulation runs. Ctrl-C prints one line and exits 130; a closed pipe (``| head``) ends
quietly.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from hexakit import __version__
from hexakit.errors import HexakitError, InputError

# numpy, the kinematics and everything else are imported inside the subcommands that
# need them, so that `hexakit --version` and `hexakit --help` start at once.

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141
MAX_SEED = 2**63 - 1
MAX_SHOWN_CHARS = 80


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Shows each option's default, except where there is none or the help says it."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.default is None or action.default == [] or "default" in text:
            return text
        return super()._get_help_string(action)


class _Parser(argparse.ArgumentParser):
    """argparse that reports a bad argument in one line and exits with status 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Help)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        where = self.prog.removeprefix("hexakit").strip()
        where = f"{where}: " if where else ""
        self.exit(EXIT_USAGE, f"hexakit: error: {where}{shown(message, 300)}\n")


def shown(text: object, limit: int = MAX_SHOWN_CHARS) -> str:
    """``text`` safe to print: control characters escaped, cut to ``limit`` characters."""
    s = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))
    return s if len(s) <= limit else s[: limit - 3] + "..."


def _number(kind: str, *, minimum: float, maximum: float, strict_min: bool = True) -> Any:
    """An argparse type: a finite float in (minimum, maximum] (or [minimum, ...])."""

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{shown(text)!r} is not a number") from None
        low_ok = v > minimum if strict_min else v >= minimum
        if not (math.isfinite(v) and low_ok and v <= maximum):
            low = ">" if strict_min else ">="
            raise argparse.ArgumentTypeError(
                f"{kind} must be a finite number {low} {minimum:g} and <= {maximum:g}, "
                f"got {shown(text)}"
            )
        return v

    return parse


def _whole(kind: str, *, minimum: int, maximum: int) -> Any:
    """An argparse type: a whole number in [minimum, maximum]."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{shown(text)!r} is not a whole number") from None
        if not minimum <= v <= maximum:
            raise argparse.ArgumentTypeError(
                f"{kind} must be a whole number from {minimum} to {maximum}, got {v}"
            )
        return v

    return parse


def _metres(text: str) -> float:
    """A coordinate on the command line: finite, within ±10 m (a leg is 0.26 m long)."""
    return float(_number("a coordinate [m]", minimum=-10.0, maximum=10.0, strict_min=False)(text))


def _degrees(text: str) -> float:
    """A joint angle on the command line: finite, within ±360°."""
    return float(_number("an angle [deg]", minimum=-360, maximum=360, strict_min=False)(text))


def _info(args: argparse.Namespace) -> str:
    import numpy as np

    from hexakit.geometry import JOINT_NAMES, LEG_NAMES, LEG_PLACES, phantomx
    from hexakit.kinematics import neutral_feet, robot_ik

    robot = phantomx()
    lines = ["hexakit default robot: Trossen PhantomX AX Hexapod Mark II (see hexakit.geometry)"]
    lines.append("units: metres and degrees here; body frame x forward, y left, z up (REP 103)")
    lines.append("")
    lines.append("legs (paper order f1..f6, right side to left side):")
    lines.append("  name  place          mount x    mount y    mount z   mount yaw")
    for name, place, m, yaw in zip(
        LEG_NAMES, LEG_PLACES, robot.mounts, robot.mount_yaw, strict=True
    ):
        lines.append(
            f"  {name:<5} {place:<13} {m[0]:+8.3f}   {m[1]:+8.3f}   {m[2]:+8.3f}   "
            f"{math.degrees(yaw):+7.1f}"
        )
    leg = robot.legs[0]
    same = robot.uniform_legs
    lines.append("")
    lines.append(
        f"leg dimensions{' (all six legs)' if same else ' (f1)'}: coxa Lc = {leg.coxa:.3f} m, "
        f"femur Lf = {leg.femur:.3f} m, tibia Lt = {leg.tibia:.3f} m"
    )
    lines.append("")
    lines.append("DH table (paper Table 1, standard DH):")
    lines.append("  link  alpha [deg]   a [m]    d [m]   theta")
    table = leg.dh_table()
    for i in range(len(table)):
        lines.append(
            f"  {i + 1:<5} {math.degrees(table.alpha[i]):>8.1f}   {table.a[i]:7.3f}  "
            f"{table.d[i]:7.3f}   theta{i + 1}"
        )
    lines.append("")
    lines.append("joint limits [deg] (Table-1 signs; knee up is tibia <= 0):")
    for name, (lo, hi) in zip(JOINT_NAMES, leg.limits, strict=True):
        lines.append(f"  {name:<6} {math.degrees(lo):+7.1f} .. {math.degrees(hi):+7.1f}")
    lines.append("")
    lines.append("reach of each leg:")
    q0 = robot_ik(neutral_feet(robot), robot)
    for i, (name, lg) in enumerate(zip(LEG_NAMES, robot.legs, strict=True)):
        lo, hi = lg.reach_range
        lines.append(
            f"  {name}: femur joint to foot {lo:.3f} .. {hi:.3f} m; straight leg "
            f"{lg.coxa + lg.femur + lg.tibia:.3f} m from the coxa axis; neutral stance "
            f"(coxa, femur, tibia) = ({', '.join(f'{math.degrees(v):+.1f}' for v in q0[i])}) deg"
        )
    lines.append(
        f"neutral stance: foot {robot.neutral_reach:.3f} m out from each coxa axis, body "
        f"{robot.standing_height:.3f} m above the ground"
    )
    radius = float(np.max(np.hypot(*neutral_feet(robot)[:, :2].T)))
    lines.append(f"standing footprint radius (legs included): {radius:.3f} m")
    return "\n".join(lines)


def _fk(args: argparse.Namespace) -> str:
    import numpy as np

    from hexakit.geometry import phantomx
    from hexakit.kinematics import leg_fk, within_limits

    leg = phantomx().legs[0]
    q = np.radians([args.coxa_deg, args.femur_deg, args.tibia_deg])
    p = leg_fk(q, leg)
    note = "" if bool(within_limits(q, leg)) else "  (past a joint limit)"
    return f"foot (leg frame) = ({p[0]:.6f}, {p[1]:.6f}, {p[2]:.6f}) m{note}"


def _ik(args: argparse.Namespace) -> str:
    import numpy as np

    from hexakit.geometry import phantomx
    from hexakit.kinematics import leg_fk, leg_ik

    leg = phantomx().legs[0]
    p = np.array([args.x, args.y, args.z])
    q = leg_ik(p, leg, check_limits=not args.ignore_limits)
    back = leg_fk(q, leg)
    err = float(np.max(np.abs(back - p)))
    angles = ", ".join(f"{v:.6f}" for v in np.degrees(q))
    return (
        f"joint angles (coxa, femur, tibia) = ({angles}) deg\n"
        f"forward kinematics of them = ({', '.join(f'{v:.6f}' for v in back)}) m; "
        f"round-trip error {err:.2e} m"
    )


def _tune(args: argparse.Namespace) -> str:
    import numpy as np

    from hexakit.control import PIDGains, stance_load_torque
    from hexakit.control.tuning import UNTUNED_GAINS, motion_segments, motion_targets, tune_gains
    from hexakit.gait import GaitConfig, GaitGenerator, MotionCommand
    from hexakit.geometry import phantomx

    robot = phantomx()
    segments = motion_segments(args.motion)
    what = f"motion {args.motion}"
    if args.speed is not None and args.motion != "forward":
        raise InputError("tune: --speed is the forward speed; use it with --motion forward")
    if args.motion == "forward":
        speed = segments[0][0].vx if args.speed is None else args.speed
        walk = MotionCommand.forward(speed)
        top = GaitGenerator(robot, GaitConfig()).command_scale(walk) * speed
        if speed > top + 1e-9:
            raise InputError(
                f"tune: --speed {speed:g} m/s is faster than the tripod gait walks this "
                f"robot forward (at most {top:.3f} m/s)"
            )
        segments, what = ((walk, 1.0),), f"walking forward at {speed:g} m/s"
    targets, stance = motion_targets(robot, segments, duration_s=args.duration)
    load = None if args.no_load else stance_load_torque(targets, stance, robot, robot.body_mass_kg)
    result = tune_gains(
        targets,
        method=args.method,
        mode="per_joint" if args.per_joint else "per_type",
        seed=args.seed,
        maxiter=args.maxiter,
        popsize=args.popsize,
        external_torque=load,
        initial=PIDGains() if args.from_defaults else UNTUNED_GAINS,
    )
    g = result.gains

    def fmt(v: object) -> str:
        return ", ".join(f"{x:.4g}" for x in np.ravel(np.asarray(v)))

    lines = [
        f"method {result.method}, mode {result.mode}, seed {result.seed}, {result.evaluations} "
        f"candidates in {result.wall_time_s:.1f} s; {what} for {args.duration} s"
        f"{'' if args.no_load else ', with the stance gravity load'}",
        f"total IAE (Eq. 11): {result.iae_initial:.4f} -> {result.iae_final:.4f} rad*s",
    ]
    if args.per_joint:
        lines.append(result.table())
        lines.append("gains per joint (rows: legs 1-6; columns: coxa, femur, tibia):")
        for name, unit, arr in (
            ("kp", "N*m/rad", g.kp),
            ("ki", "N*m/(rad*s)", g.ki),
            ("kd", "N*m*s/rad", g.kd),
        ):
            rows = np.broadcast_to(np.asarray(arr, dtype=np.float64), (6, 3))
            lines.append(f"  {name} [{unit}]:")
            lines.extend(f"    leg {i + 1}: ({fmt(rows[i])})" for i in range(6))
    else:
        lines += [
            "gains per joint type (coxa, femur, tibia):",
            f"  kp = ({fmt(g.kp)}) N*m/rad",
            f"  ki = ({fmt(g.ki)}) N*m/(rad*s)",
            f"  kd = ({fmt(g.kd)}) N*m*s/rad",
        ]
    return "\n".join(lines)


def _refuse_same_files(outputs: dict[str, Any], inputs: list[tuple[str, str]]) -> None:
    """Refuse two outputs that are one file, or an output that is one of the inputs."""
    seen: dict[str, str] = {}
    for flag, target in outputs.items():
        real = os.path.realpath(target)
        if real in seen:
            raise InputError(f"{seen[real]} and {flag} name the same file")
        seen[real] = flag
    for label, path in inputs:
        real = os.path.realpath(path)
        if real in seen:
            raise InputError(f"{seen[real]} would overwrite the input {label} ({shown(path)})")


class _Progress:
    """A tqdm bar of simulated seconds on a terminal (nothing otherwise)."""

    def __init__(self, total_s: float, label: str, enabled: bool) -> None:
        self.bar: Any = None
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=round(total_s, 2), unit="sim s", desc=label, leave=False)

    def __call__(self, t: float) -> None:
        if self.bar is not None:
            self.bar.n = round(min(t, self.bar.total), 2)
            self.bar.refresh()

    def close(self, t: float | None = None) -> None:
        """Close the bar; at ``t`` (a run that ended early) it ends full, at ``t``."""
        if self.bar is not None:
            if t is not None:
                self.bar.total = self.bar.n = round(t, 2)
                self.bar.refresh()
            self.bar.close()


def _strict_json(obj: dict[str, Any]) -> str:
    """One JSON object; non-finite numbers (none should be left) are refused, not printed."""
    import json

    return json.dumps(obj, allow_nan=False)


JSON_KEYS = (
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
)
"""The keys of ``hexakit run --json`` (see :func:`hexakit.simlog.metrics`)."""

_STOPS = {
    "goal": "",
    "duration": "",
    "max_steps": " (cut short by SimConfig.max_steps)",
    "interrupted": " (interrupted)",
    "error": " (stopped by an error)",
}


def _summary(m: dict[str, Any], source: str, seed_note: str, written: list[str]) -> str:
    def fmt(v: Any, spec: str, unit: str = "") -> str:
        return "none" if v is None else f"{v:{spec}}{unit}"

    goal = (
        f"reached the goal in {m['time_to_goal_s']:.1f} s"
        if m["reached_goal"]
        else "did not reach the goal" + _STOPS[m["stop_reason"]]
    )
    rtf = fmt(m["real_time_factor"], ".0f", "x real time")
    margin = m["min_stability_margin_m"]
    return "\n".join(
        [
            f"{shown(m['scenario'])} ({shown(source)}), controller {m['controller']}: {goal}",
            f"  simulated {m['sim_time_s']:.1f} s in {m['wall_time_s']:.1f} s ({rtf}); {seed_note}",
            f"  path {m['path_length_m']:.2f} m, collisions {m['collisions']}, "
            f"min clearance {fmt(m['min_clearance_m'], '.3f', ' m')}",
            f"  min stability margin {fmt(None if margin is None else 1000 * margin, '.1f', ' mm')}"
            f", RMS joint tracking error {fmt(m['rms_tracking_error_deg'], '.2f', ' deg')}",
        ]
        + [f"  wrote {shown(w, 200)}" for w in written]
    )


STALL_WINDOW_S = 10.0
"""How far back (s) the summary of a run that missed its goal looks to say whether the
robot was still getting anywhere."""
STALL_M = 0.05
"""Moving less than this (m) over :data:`STALL_WINDOW_S` is "stalled" in that summary."""


def _where_it_ended(log: Any) -> str:
    """For a run that did not reach its goal: where the body ended (world frame, m), how
    far from the goal, in which of the controller's modes, and how far it moved over the
    last :data:`STALL_WINDOW_S` (a robot stuck at an edge says so)."""
    import numpy as np

    x, y = float(log.pose[-1, 0]), float(log.pose[-1, 1])
    gx, gy = float(log.goal[0]), float(log.goal[1])
    t_end = float(log.t[-1])
    since = max(0.0, t_end - STALL_WINDOW_S)
    i = min(int(np.searchsorted(log.t, since)), len(log.t) - 1)
    moved = math.hypot(x - float(log.pose[i, 0]), y - float(log.pose[i, 1]))
    span = t_end - float(log.t[i])
    stalled = " (stalled)" if moved < STALL_M and span >= STALL_WINDOW_S / 2 else ""
    where = (
        f"  ended at ({x:.2f}, {y:.2f}) m, {math.hypot(gx - x, gy - y):.2f} m from the goal, "
        f"in mode {shown(log.controller_state[-1])}"
    )
    return (
        where
        if span < 1.0
        else f"{where}; it moved {moved:.2f} m in its last {span:.1f} s{stalled}"
    )


def _seed_note(seed: int, noise_std_m: float) -> str:
    if noise_std_m > 0:
        return f"seed {seed} (sensor noise {noise_std_m:g} m)"
    return f"seed {seed} (no effect: this scene has no sensor noise)"


def _run(args: argparse.Namespace) -> str:
    from hexakit.config import parse_assignments
    from hexakit.files import output_file
    from hexakit.sim import SimConfig, SimLog, Simulation, controller_for, load, replay
    from hexakit.simlog import metrics, save_outputs

    # Every output path is checked before the simulation runs, and none may be an input.
    outputs = {
        flag: output_file(p, flag) for flag, p in (("--log", args.log), ("--csv", args.csv)) if p
    }
    if args.log and os.path.splitext(args.log)[1].lower() != ".npz":
        raise InputError(
            f"run: --log must end in .npz (a log is a NumPy .npz archive), got {shown(args.log)!r}"
        )
    inputs = [("SCENARIO", args.scenario), ("--from-log", args.from_log)]
    _refuse_same_files(outputs, [(k, v) for k, v in inputs if v not in (None, "-")])
    original: SimLog | None = None
    if args.from_log is not None:
        if any((args.scenario is not None, args.controller, args.param, args.seed is not None)):
            raise InputError(
                "run: --from-log takes the scenario, controller and parameters from the log; "
                "give no SCENARIO, --controller, --param or --seed with it"
            )
        original = SimLog.load(args.from_log)
        sim = replay(original, args.from_log)
        if args.duration is not None:
            raise InputError("run: --from-log runs for the log's own duration; drop --duration")
    else:
        if args.scenario is None:
            raise InputError("run: give a SCENARIO (a built-in name, a .toml file or -)")
        scenario = load(args.scenario)
        overrides = parse_assignments(args.param) if args.param else None
        controller = controller_for(scenario, args.controller, overrides)
        config = SimConfig() if args.seed is None else SimConfig(seed=args.seed)
        sim = Simulation(scenario, controller, config)
        if args.duration is not None:
            sim.set_duration(args.duration)
    sc = sim.scenario
    bar = _Progress(sc.duration_s, shown(sc.name, 30), enabled=not args.json)
    try:
        log = sim.run(progress=bar)
    except KeyboardInterrupt:
        bar.close()
        if sim.tick == 0:
            raise InterruptedRunError("interrupted at t = 0.0 s; nothing written") from None
        log = sim.log()
        written = [str(p) for p in save_outputs(log, args.log, args.csv)]
        kept = f"log kept up to t = {log.t[-1]:.2f} s in {', '.join(written)}"
        raise InterruptedRunError(
            f"interrupted at t = {sim.time_s:.2f} s; "
            + (kept if written else "nothing written (no --log or --csv)")
        ) from None
    bar.close(log.t[-1])
    written = [str(p) for p in save_outputs(log, args.log, args.csv)]
    m = metrics(log)
    if original is not None:
        same = _same_run(original, log)
        m["reproduced"] = same
        if not same:
            args.exit_status = 1
            _say(
                f"hexakit: the run differs from {shown(args.from_log, 200)} "
                f"(made by hexakit {original.meta.get('hexakit_version', '?')}; "
                f"this is {__version__}): exit status 1"
            )
    if args.json:
        keys = JSON_KEYS + (("reproduced",) if original is not None else ())
        return _strict_json({k: m[k] for k in keys})
    text = _summary(m, sc.source, _seed_note(sim.config.seed, sc.sensors.noise_std_m), written)
    if not m["reached_goal"]:
        text += "\n" + _where_it_ended(log)
    if original is not None:
        text += "\n  " + (
            "reproduced the logged run exactly" if m["reproduced"] else "DIFFERS from the log"
        )
    return text


def _same_run(a: Any, b: Any) -> bool:
    """Whether two logs hold the same run (every array and field; wall time aside)."""
    import dataclasses

    import numpy as np

    for f in dataclasses.fields(a):
        if f.name == "wall_time_s":
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "maps":
            if len(x) != len(y) or any(
                m.t_s != n.t_s
                or m.extent != n.extent
                or not np.array_equal(m.probability, n.probability)
                or not np.array_equal(m.plan_xy, n.plan_xy)
                for m, n in zip(x, y, strict=True)
            ):
                return False
        elif isinstance(x, np.ndarray):
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=x.dtype.kind == "f"):
                return False
        elif isinstance(x, float) and math.isnan(x):
            if not (isinstance(y, float) and math.isnan(y)):
                return False
        elif x != y:
            return False
    return True


class InterruptedRunError(Exception):
    """Ctrl-C during a command: its one-line message, exit status 130."""


def _bench(args: argparse.Namespace) -> str:
    import contextlib

    from hexakit import arena
    from hexakit.files import output_file, output_folder
    from hexakit.iwa.registry import controller_class

    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    if not controllers:
        raise InputError("bench: --controllers names no controller")
    twice = sorted({c for c in controllers if controllers.count(c) > 1})
    if twice:
        raise InputError(f"bench: --controllers names {twice[0]!r} twice")
    for name in controllers:
        controller_class(name, "--controllers")
    sweeps = [arena.parse_sweep(s) for s in args.sweep]
    scenes = arena.scene_files(args.scenes) if args.scenes else []
    fields = args.fields if args.fields is not None else (0 if scenes else 20)
    tasks = arena.make_tasks(controllers, fields, args.seed, scenes, sweeps)
    out = output_folder(args.out, "bench --out")
    for name in arena.OUTPUT_FILES:  # every file it will write, checked before any run
        if (out / name).exists() or (out / name).is_symlink():
            output_file(out / name, "bench --out")
    if args.resume:
        arena.read_runs(out / "runs.csv")  # a runs.csv that is not one is refused now
    with contextlib.ExitStack() as stack:
        executor = None
        where = f"{args.jobs or os.cpu_count()} local processes"
        if args.scheduler is not None:
            try:
                from distributed import Client
            except ImportError:
                raise InputError(
                    "bench: --scheduler needs dask.distributed: pip install 'hexakit[cluster]'"
                ) from None
            try:
                client = stack.enter_context(Client(args.scheduler, timeout="10s"))  # type: ignore[no-untyped-call]
            except (OSError, TimeoutError) as exc:
                raise InputError(
                    f"bench: cannot reach the Dask scheduler at {shown(args.scheduler)}: {exc}"
                ) from None
            executor = client.get_executor()
            where = f"the Dask cluster at {shown(args.scheduler)}"
        bar: Any = None
        if sys.stderr.isatty():
            from tqdm import tqdm

            bar = stack.enter_context(tqdm(total=len(tasks), desc="bench", unit="run"))

        def progress(done: int, total: int) -> None:
            if bar is not None:
                bar.n = done
                bar.refresh()

        t0 = time.perf_counter()
        try:
            rows = arena.run_arena(
                tasks,
                out,
                jobs=args.jobs,
                executor=executor,
                resume=args.resume,
                progress=progress,
                batch=arena.BATCH_RUNS if args.batch is None else args.batch,
            )
        except KeyboardInterrupt:
            kept = len(arena.read_runs(out / "runs.csv"))
            raise InterruptedRunError(
                f"interrupted; {kept} finished runs kept in {out / 'runs.csv'} "
                "(--resume goes on from there)"
            ) from None
        wall = time.perf_counter() - t0
    command = "hexakit bench " + " ".join(args.argv_shown)
    written = arena.write_summary(rows, out, command)
    lines = [
        f"{len(rows)} runs ({len(tasks)} tasks) on {where} in {wall:.0f} s",
        *(f"  wrote {shown(p, 200)}" for p in [out / "runs.csv", *written]),
        "",
        arena.summary_markdown(rows).split("\n\n")[1],
    ]
    return "\n".join(lines)


def _controllers(args: argparse.Namespace) -> str:
    from hexakit.iwa.registry import describe_controllers

    return describe_controllers()


def _figures(args: argparse.Namespace) -> str:
    from hexakit.files import output_folder

    if args.from_logs is not None and not os.path.isdir(args.from_logs):
        raise InputError(f"figures: --from-logs '{shown(args.from_logs)}' is not a folder")
    out = output_folder(args.out, "figures --out", create=False)  # before any simulation
    from hexakit.plots.figures import FIGURE_STEMS, MOTIONS, SCENES, make_figures

    bar = None
    tell = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        steps = len(SCENES) + len(MOTIONS) + 2 + len(FIGURE_STEMS)  # runs, then drawings
        bar = tqdm(total=steps, desc="figures", leave=False)

        def tell(msg: str) -> None:
            bar.set_postfix_str(msg)
            bar.update(1)

    try:
        files = make_figures(out, from_logs=args.from_logs, svg=args.svg, progress=tell)
    finally:
        if bar is not None:
            bar.close()
    return "\n".join(["wrote:", *(f"  {shown(f, 200)}" for f in files)])


def _report(args: argparse.Namespace) -> str:
    from hexakit.files import output_folder

    out = output_folder(args.out, "report --out", create=False)  # before any simulation
    import hexakit.report as report
    from hexakit.iwa.registry import controller_names

    bar = None
    tell = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        runs = len(report.SCENES) * len(controller_names())
        bar = tqdm(total=runs + 3, desc="report", leave=False)  # runs, motions, tuning, figures

        def tell(msg: str) -> None:
            bar.set_postfix_str(msg)
            bar.update(1)

    command = " ".join(["hexakit report", *args.argv_shown[1:]])
    try:
        made = report.make_report(
            out, quick=args.quick, seed=args.seed, jobs=args.jobs, progress=tell, command=command
        )
    finally:
        if bar is not None:
            bar.close()
    return "\n".join(["wrote:", *(f"  {shown(f, 200)}" for f in made.files)])


def _animate(args: argparse.Namespace) -> str:
    import shutil

    from hexakit.files import output_file

    # Everything about the outputs is checked before the simulation runs.
    suffix = os.path.splitext(args.out)[1].lower()
    if suffix not in (".gif", ".mp4"):
        raise InputError(f"animate: the output must end in .gif or .mp4, got {shown(args.out)!r}")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError("animate: .mp4 needs ffmpeg on the PATH; write a .gif instead")
    outputs = {"OUT": output_file(args.out, "animate OUT")}
    if args.still is not None:
        if os.path.splitext(args.still)[1].lower() != ".png":
            raise InputError(f"animate: --still must end in .png, got {shown(args.still)!r}")
        outputs["--still"] = output_file(args.still, "--still")
    _refuse_same_files(outputs, [("SCENARIO", args.scenario)] if args.scenario != "-" else [])
    from hexakit.plots.animation import animate
    from hexakit.sim import Simulation, controller_for, load

    if args.map and args.three_d:
        raise InputError("animate: --map draws under the top view; drop --3d")
    scenario = load(args.scenario)
    sim = Simulation(scenario, controller_for(scenario, args.controller))
    if args.duration is not None:
        sim.set_duration(args.duration)
    log = sim.run()
    n = animate(
        log,
        sim.scenario,
        args.out,
        fps=args.fps,
        speedup=args.speedup,
        three_d=args.three_d,
        still=args.still,
        show_map=args.map,
    )
    still = "" if args.still is None else f"\nwrote {shown(args.still, 200)}: its middle frame"
    return (
        f"wrote {shown(args.out, 200)}: {n} frames ({log.t[-1]:.1f} s simulated, "
        f"{args.speedup:g}x at {args.fps} fps){still}"
    )


#: Backends that draw into files, never into a window.
_FILE_BACKENDS = ("agg", "cairo", "pdf", "pgf", "ps", "svg", "template")


def _board(args: argparse.Namespace) -> str:
    import os

    import matplotlib

    from hexakit.sim import load as load_scenario

    load_scenario(args.scenario)  # a bad name or file is refused before any window
    backend = matplotlib.get_backend()
    if backend.lower() in _FILE_BACKENDS:
        raise InputError(
            f"board: no display (the {backend} backend draws no window); "
            "set MPLBACKEND to a GUI backend such as TkAgg or QtAgg"
        )
    if (
        sys.platform.startswith("linux")
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
        and backend.lower() != "webagg"
    ):
        raise InputError(
            f"board: no display: neither DISPLAY nor WAYLAND_DISPLAY is set "
            f"(the {backend} backend needs one)"
        )
    import matplotlib.pyplot as plt
    from matplotlib.backend_bases import FigureManagerBase

    from hexakit.plots.board import CommandBoard

    try:
        fig = plt.figure(figsize=(12, 7))
    except Exception as exc:  # the GUI toolkit's own error (TclError, ImportError, ...)
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise InputError(
            f"board: the {backend} backend could not open a window: {reason}"
        ) from None
    manager = fig.canvas.manager
    now = matplotlib.get_backend()
    if manager is None or type(manager) is FigureManagerBase or now.lower() in _FILE_BACKENDS:
        plt.close(fig)
        raise InputError(
            f"board: the {backend} backend could not open a window (matplotlib fell back to "
            f"{now}); check the display"
        )
    board = CommandBoard(
        fig, scenario=args.scenario, controller=args.controller
    )  # pragma: no cover
    plt.show()  # pragma: no cover
    return f"board closed at t = {board.sim.time_s:.1f} s"  # pragma: no cover


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``hexakit`` command."""
    from hexakit.control.tuning import MOTIONS as TUNING_MOTIONS
    from hexakit.iwa.registry import DEFAULT_CONTROLLER, controller_names
    from hexakit.world.scenario import BUILTIN_SCENARIOS, MAX_DURATION_S

    parser = _Parser(prog="hexakit", description="hexakit: hexapod kinematics, gaits and walking.")
    parser.add_argument("--version", action="version", version=f"hexakit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    duration = _number("--duration [s]", minimum=0, maximum=MAX_DURATION_S)
    controllers = controller_names()
    ctrl_help = (
        f"controller: {', '.join(controllers)} (default: the scenario's [controller] name, "
        f"else {DEFAULT_CONTROLLER}; `hexakit controllers` describes them)"
    )
    scene_help = f"{', '.join(BUILTIN_SCENARIOS)}, a .toml file, or - for standard input"

    p_info = sub.add_parser("info", help="print the default robot: legs, DH table, limits, reach")
    p_info.set_defaults(run=_info)

    p_fk = sub.add_parser("fk", help="foot position of one leg from joint angles in degrees")
    p_fk.add_argument("coxa_deg", type=_degrees, help="coxa angle theta1 [deg]")
    p_fk.add_argument("femur_deg", type=_degrees, help="femur angle theta2 [deg]")
    p_fk.add_argument("tibia_deg", type=_degrees, help="tibia angle theta3 [deg], <= 0 is knee up")
    p_fk.set_defaults(run=_fk)

    p_ik = sub.add_parser("ik", help="joint angles for a foot position (metres, leg frame)")
    p_ik.add_argument("x", type=_metres, help="foot x [m], outward")
    p_ik.add_argument("y", type=_metres, help="foot y [m]")
    p_ik.add_argument("z", type=_metres, help="foot z [m], up; negative below the coxa")
    p_ik.add_argument(
        "--ignore-limits", action="store_true", help="return angles past the joint limits"
    )
    p_ik.set_defaults(run=_ik)

    p_tune = sub.add_parser(
        "tune", help="tune the PID gains by minimising the IAE (Eq. 11) of a motion"
    )
    p_tune.add_argument(
        "--method",
        choices=["differential-evolution", "nelder-mead", "genetic"],
        default="differential-evolution",
        help="the optimiser",
    )
    p_tune.add_argument(
        "--per-joint",
        action="store_true",
        help="tune each joint's PID on its own IAE f_ij (the paper's way; prints the 18 f_ij "
        "before and after) instead of 9 gains per joint type on the sum",
    )
    p_tune.add_argument(
        "--motion",
        choices=TUNING_MOTIONS,
        default="forward",
        help="the motion to track (mixed: forward, turns, crabbing and backward in turn)",
    )
    p_tune.add_argument(
        "--seed", type=_whole("--seed", minimum=0, maximum=MAX_SEED), default=1, help="random seed"
    )
    p_tune.add_argument(
        "--maxiter",
        type=_whole("--maxiter", minimum=1, maximum=100_000),
        default=80,
        help="generations or iterations (per joint with --per-joint)",
    )
    p_tune.add_argument(
        "--popsize",
        type=_whole("--popsize", minimum=1, maximum=1000),
        default=8,
        help="population per parameter (differential evolution, genetic)",
    )
    p_tune.add_argument(
        "--duration",
        type=_number("--duration [s]", minimum=0.01, maximum=600, strict_min=False),
        default=2.0,
        help="motion to track [s]",
    )
    p_tune.add_argument(
        "--speed",
        type=_number("--speed [m/s]", minimum=0, maximum=10, strict_min=False),
        default=None,
        help="forward speed [m/s] with --motion forward (default 0.1; at most what the gait "
        "can walk)",
    )
    p_tune.add_argument("--no-load", action="store_true", help="leave out the gravity load")
    p_tune.add_argument(
        "--from-defaults",
        action="store_true",
        help="start from the current default gains (else from the untuned start 20, 40, 0.3)",
    )
    p_tune.set_defaults(run=_tune)

    p_run = sub.add_parser(
        "run",
        help="run a scenario (built-in name or TOML file) to its end",
        description="Run a scenario to its end (the goal, or its duration) and print a summary.",
    )
    p_run.add_argument("scenario", nargs="?", default=None, help=scene_help)
    p_run.add_argument(
        "--from-log",
        default=None,
        metavar="LOG.npz",
        help="run again exactly as this log was made (scenario, controller, seed, config)",
    )
    p_run.add_argument(
        "--duration", type=duration, default=None, help="override the scenario's duration [s]"
    )
    p_run.add_argument(
        "--seed",
        type=_whole("--seed", minimum=0, maximum=MAX_SEED),
        default=None,
        help="seed of the run's random generator: it draws the sensor noise "
        "([sensors] noise_std_m), so it changes nothing in a scene without noise "
        "(the built-in ones); default: SimConfig.seed",
    )
    p_run.add_argument("--controller", default=None, choices=controllers, help=ctrl_help)
    p_run.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set one of the controller's parameters (repeatable), e.g. speed_mps=0.08",
    )
    p_run.add_argument("--log", default=None, help="save the log (.npz) here")
    p_run.add_argument("--csv", default=None, help="export the log as CSV here")
    p_run.add_argument("--json", action="store_true", help="print one JSON object of metrics")
    p_run.set_defaults(run=_run)

    p_bench = sub.add_parser(
        "bench",
        help="run controllers on the same seeded fields and tabulate them (the arena)",
        description="Every controller on the same seeded random fields and/or scenario "
        "files, each run a task; writes OUT/runs.csv, OUT/summary.md and OUT/summary.png.",
    )
    p_bench.add_argument(
        "--controllers",
        default=",".join(controllers),
        help="comma-separated controller names",
    )
    p_bench.add_argument(
        "--fields",
        type=_whole("--fields", minimum=0, maximum=1_000_000),
        default=None,
        help="how many seeded random fields (default: 20, or 0 with --scenes)",
    )
    p_bench.add_argument(
        "--seed",
        type=_whole("--seed", minimum=0, maximum=MAX_SEED),
        default=0,
        help="the first field's seed (fields are seed, seed+1, ...)",
    )
    p_bench.add_argument(
        "--scenes", nargs="+", default=None, help="scenario files, folders of them, or built-ins"
    )
    p_bench.add_argument(
        "--jobs",
        type=_whole("--jobs", minimum=1, maximum=1024),
        default=None,
        help="local worker processes (default: the number of cores)",
    )
    p_bench.add_argument(
        "--batch",
        type=_whole("--batch", minimum=1, maximum=4096),
        default=None,
        help="runs a worker steps together (default: hexakit.arena.BATCH_RUNS; 1: each run alone)",
    )
    p_bench.add_argument(
        "--scheduler", default=None, help="address of a running Dask scheduler (tcp://host:port)"
    )
    p_bench.add_argument(
        "--sweep",
        action="append",
        default=[],
        metavar="KEY=SPEC",
        help="sweep one controller's parameter: KEY=START:STOP:COUNT or KEY=A,B,C (repeatable)",
    )
    p_bench.add_argument("--out", default="bench", help="output folder")
    p_bench.add_argument(
        "--resume",
        action="store_true",
        help="keep every run already in OUT/runs.csv and run only the missing tasks",
    )
    p_bench.set_defaults(run=_bench)

    p_ctrl = sub.add_parser("controllers", help="list the registered controllers")
    p_ctrl.set_defaults(run=_controllers)

    p_fig = sub.add_parser(
        "figures", help="regenerate every figure (the paper's Fig. 8-12 and more)"
    )
    p_fig.add_argument("--out", default="figures", help="output folder")
    p_fig.add_argument(
        "--from-logs", default=None, help="draw from the logs in this folder instead of simulating"
    )
    p_fig.add_argument("--svg", action="store_true", help="SVG instead of PNG")
    p_fig.set_defaults(run=_figures)

    p_report = sub.add_parser(
        "report",
        help="run the paper's scenes and motions; write report.md: each claim, hexakit's "
        "number or figure, and a verdict",
    )
    p_report.add_argument("--out", default="report", help="output folder")
    p_report.add_argument(
        "--seed", type=_whole("--seed", minimum=0, maximum=MAX_SEED), default=0, help="random seed"
    )
    p_report.add_argument(
        "--jobs",
        type=_whole("--jobs", minimum=1, maximum=256),
        default=None,
        help="processes for the scene runs (default: 2, or 1 on a machine with one core)",
    )
    p_report.add_argument(
        "--quick",
        action="store_true",
        help="cut every run to a few seconds and tune token-wise (a smoke test, not the report)",
    )
    p_report.set_defaults(run=_report)

    p_anim = sub.add_parser(
        "animate", help="animate a scenario's run to a GIF (or MP4 with ffmpeg)"
    )
    p_anim.add_argument("scenario", help=scene_help)
    p_anim.add_argument("out", help="output .gif or .mp4")
    p_anim.add_argument("--3d", dest="three_d", action="store_true", help="the 3D view")
    p_anim.add_argument(
        "--map",
        action="store_true",
        help="show the map the controller builds (e.g. --controller navigator) as it fills in",
    )
    p_anim.add_argument(
        "--fps", type=_whole("--fps", minimum=1, maximum=60), default=10, help="frames per second"
    )
    p_anim.add_argument(
        "--speedup",
        type=_number("--speedup", minimum=0.1, maximum=1000, strict_min=False),
        default=5.0,
        help="simulated seconds per video second",
    )
    p_anim.add_argument("--duration", type=duration, default=None, help="override the duration [s]")
    p_anim.add_argument("--controller", default=None, choices=controllers, help=ctrl_help)
    p_anim.add_argument("--still", default=None, help="also save the middle frame as this PNG")
    p_anim.set_defaults(run=_animate)

    p_board = sub.add_parser("board", help="open the interactive command board (needs a display)")
    p_board.add_argument(
        "--scenario",
        default="multi",
        help="the scenario to open: front, front-right, front-left, multi (default), or a "
        "scenario TOML file",
    )
    p_board.add_argument("--controller", default=None, choices=controllers, help=ctrl_help)
    p_board.set_defaults(run=_board)
    parser.set_defaults(commands=tuple(sub.choices))  # for the one-line error of a bare call
    return parser


def _say(line: str) -> None:
    """One line on stderr (dropped when stderr is closed: never onto stdout)."""
    if sys.stderr is not None:
        print(line, file=sys.stderr)


def _matplotlib_backend_ok() -> None:
    """Refuse a bad ``MPLBACKEND`` in one line (matplotlib raises on import otherwise)."""
    try:
        import matplotlib
    except ValueError as exc:  # an invalid MPLBACKEND makes the rcParams reject it
        raise InputError(f"matplotlib cannot start: {exc} (check MPLBACKEND)") from None
    del matplotlib


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``hexakit`` command; returns the exit status."""
    raw = list(sys.argv[1:] if argv is None else argv)
    if raw == ["--version"]:
        # Answered before build_parser(), whose help texts import the controller and
        # scenario lists (numpy, pymunk): `hexakit --version` starts at once. Exits as
        # argparse's version action does.
        print(f"hexakit {__version__}")
        raise SystemExit(0)
    try:
        parser = build_parser()
        args = parser.parse_args(raw)
        args.argv_shown = raw[1:] if raw and raw[0] == "bench" else raw
        if getattr(args, "run", None) is None:
            commands = ", ".join(parser.get_default("commands"))
            _say(f"hexakit: error: give a COMMAND, one of {commands} (hexakit --help says more)")
            return EXIT_USAGE
        run: Callable[[argparse.Namespace], str] = args.run
        try:
            if args.command in ("figures", "animate", "board", "bench", "report"):
                _matplotlib_backend_ok()
            text = run(args)
        except HexakitError as exc:
            _say(f"hexakit: error: {shown(exc, 1000)}")
            return EXIT_USAGE
        if sys.stdout is not None:
            print(text)
            sys.stdout.flush()
    except InterruptedRunError as exc:
        _say(f"hexakit: {exc}")
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        _say("hexakit: interrupted; nothing written")
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`hexakit info | head`): stop quietly. Point stdout at
        # nothing so that the interpreter's final flush does not raise again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    status: int = getattr(args, "exit_status", 0)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
