"""The paper's figures (Fig. 8-12) and more, drawn from simulation logs.

Each function takes logs (:class:`~hexakit.sim.SimLog`) and returns a matplotlib
Figure; :func:`make_figures` runs the simulations (or reads saved logs) and writes them
all. Colours follow the paper: joints coxa red, femur blue, tibia green (Fig. 10-11);
feet f1 red, f2 blue, f3 yellow, f4 green, f5 pink, f6 white on a dark face (Fig. 12).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from numpy.typing import NDArray

from hexakit.errors import InputError, OutputError
from hexakit.files import output_file
from hexakit.gait import MotionCommand
from hexakit.geometry import JOINT_NAMES, LEG_NAMES, HexapodGeometry, phantomx
from hexakit.iwa import FixedCommand, IWAParams
from hexakit.kinematics.body import robot_points
from hexakit.plots.common import (
    DARK_FACE,
    FOOT_COLOURS,
    FREE_STATE,
    JOINT_COLOURS,
    SPARE_STATE_COLOURS,
    STATE_COLOURS,
    draw_arena,
    draw_goal,
    draw_obstacles,
    draw_prisms,
    draw_terrain_3d,
    first_avoidance,
    iwa_params_for,
    obstacles_near,
    readable_window,
    robot_circle,
    save,
    sensor_mounts,
    sensor_rays_3d,
)
from hexakit.plots.flowchart import iwa_flowcharts, tuning_loop
from hexakit.plots.mapping import map_snapshots
from hexakit.sim import SimLog, Simulation, controller_for, metrics, run_batch
from hexakit.world import Scenario, load_scenario, parse_scenario, robot_radius
from hexakit.world.sensors import HEIGHT_BEAMS

SCENES = ("front", "front-right", "front-left", "multi")
MOTIONS = {
    "forward": MotionCommand.forward(0.1),
    "backward": MotionCommand.backward(0.1),
    "turn left": MotionCommand.turn_left(0.5),
    "turn right": MotionCommand.turn_right(0.5),
}
_EMPTY = """name = "{name}"
duration_s = 4.0
[start]
x = 0.0
y = 0.0
[goal]
x = 40.0
y = 40.0
"""


class Run(NamedTuple):
    """A scenario and the log of one run of it."""

    scenario: Scenario
    log: SimLog


def _full_pose(log: SimLog, k: int, geometry: HexapodGeometry) -> np.ndarray:
    pose: np.ndarray = log.pose[k].copy()
    if not np.isfinite(pose[2:5]).all():  # fewer than three feet down: assume level
        pose[2], pose[3], pose[4] = geometry.standing_height, 0.0, 0.0
    return pose


def fig8_scenes_3d(runs: dict[str, Run], geometry: HexapodGeometry | None = None) -> Figure:
    """Fig. 8: each scene in 3D at its closest approach: the 18-joint robot from the forward
    kinematics of the logged joint angles, obstacles as prisms, the sensors' rays."""
    fig = Figure(figsize=(4.2 * len(runs), 4.2))
    for n, (name, run) in enumerate(runs.items()):
        ax = fig.add_subplot(1, len(runs), n + 1, projection="3d")
        log = run.log
        geo = geometry if geometry is not None else log.geometry  # the robot the run used
        k = int(np.argmin(log.clearance))
        pose = _full_pose(log, k, geo)
        # 3D axes do not clip: draw only the obstacles near the 2 m window.
        draw_prisms(ax, obstacles_near(run.scenario.obstacles, (pose[0], pose[1]), 1.2))
        pts = robot_points(log.joint_angle[k], geo, pose)  # (6, 4, 3)
        ring = pts[[0, 1, 2, 3, 4, 5, 0], 0]
        ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="k", lw=1.5, label="body")
        for leg in pts:
            for a, b in itertools.pairwise(leg):  # coxa, femur, tibia
                ax.plot(*np.stack([a, b]).T, color="tab:blue", lw=1.2, gid="leg segment")
            ax.scatter(*leg[-1], color="k", s=6)
        mounts = sensor_mounts(run.scenario, geo)
        beams = sensor_rays_3d(mounts, pose, log.readings[k], geo.standing_height)
        for seg in beams:  # at each beam's height and tilt
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="tab:red", lw=0.8, gid="sensor ray")
        x, y = pose[:2]
        draw_terrain_3d(ax, run.scenario.terrain, (x - 1.0, x + 1.0, y - 1.0, y + 1.0))
        ax.set(
            xlim=(x - 1.0, x + 1.0),
            ylim=(y - 1.0, y + 1.0),
            zlim=(0, 0.6),
            xlabel="x [m]",
            ylabel="y [m]",
            zlabel="z [m]",
            title=f"({'abcd'[n]}) {name}, t = {log.t[k]:.1f} s",
        )
        ax.view_init(elev=35, azim=-60)
    fig.suptitle("Fig. 8 — the scenes in 3D at the closest approach (robot from its joint angles)")
    return fig


def _legend_outside(ax: Axes, **kw: Any) -> Legend:
    """A legend to the right of ``ax``, outside it: it covers no data."""
    opts: dict[str, Any] = {"fontsize": 9, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0)}
    opts.update(kw)
    legend: Legend = ax.legend(borderaxespad=0.0, **opts)
    return legend


def fig9_trajectories(runs: dict[str, Run], geometry: HexapodGeometry | None = None) -> Figure:
    """Fig. 9: top-view body (centre of gravity) trajectories in blue, obstacle centres as *.

    Each panel also draws the arena's walls (when the scene has them), the radius the goal
    is reached within, and the robot's collision circle
    (:func:`~hexakit.world.world.robot_radius`) at the start and at the closest approach.
    One legend for all panels sits under them, outside every axes. World frame, metres.
    """
    first = next(iter(runs.values()), None)
    geo = geometry if geometry is not None else first.log.geometry if first else phantomx()
    radius = robot_radius(geo)  # the collision circle of the robot the runs used
    rows = max(1, math.ceil(len(runs) / 2))
    cols = 2 if len(runs) > 1 else 1
    fig = Figure(figsize=(5 * cols, 3.6 * rows + 0.9), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    handles: dict[str, Any] = {}
    for n, (ax, (name, run)) in enumerate(zip(axes, runs.items(), strict=False)):
        sc, log = run.scenario, run.log
        draw_obstacles(ax, sc.obstacles)
        draw_arena(ax, sc.arena)
        ax.plot(
            log.pose[:, 0], log.pose[:, 1], color="blue", lw=1.5, label="body (centre of gravity)"
        )
        ax.plot(sc.start[0], sc.start[1], "go", label="start")
        draw_goal(ax, sc.goal)
        ax.add_patch(robot_circle(sc.start[:2], radius))
        k = int(np.argmin(log.clearance))
        closest = robot_circle(
            (float(log.pose[k, 0]), float(log.pose[k, 1])), radius, color="tab:red", lw=1.2
        )
        closest.set_label(f"robot's collision circle at the closest approach ({radius:.3f} m)")
        ax.add_patch(closest)
        ax.autoscale_view()
        m = metrics(log)
        t = f"{m['time_to_goal_s']:.0f} s" if m["reached_goal"] else "not reached"
        ax.set(
            aspect="equal",
            xlabel="x [m]",
            ylabel="y [m]",
            title=f"({'abcdefgh'[n % 8]}) {name}: goal {t}, {m['collisions']} collisions",
        )
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    for ax in axes[len(runs) :]:
        ax.set_visible(False)
    fig.legend(
        list(handles.values()),
        list(handles.keys()),
        loc="outside lower center",
        ncol=min(4, len(handles)),
        fontsize=9,
    )
    fig.suptitle("Fig. 9 — body trajectories (top view)")
    return fig


def fig10_joint_angles(motions: dict[str, SimLog], leg: int = 0) -> Figure:
    """Fig. 10: one leg's joint angles (coxa red, femur blue, tibia green) per motion, deg.

    One legend, to the right of the panels."""
    fig = Figure(figsize=(10, 2.2 * len(motions)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(motions), 1, sharex=True))
    for ax, (name, log) in zip(axes, motions.items(), strict=True):
        for j in range(3):
            ax.plot(
                log.t,
                np.degrees(log.joint_angle[:, leg, j]),
                color=JOINT_COLOURS[j],
                label=JOINT_NAMES[j],
            )
        ax.set(ylabel="angle [deg]", title=f"{LEG_NAMES[leg]} walking {name}")
    _legend_outside(axes[0])
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Fig. 10 — joint angles of leg {LEG_NAMES[leg]}")
    return fig


def fig10_joint_angles_continuous(log: SimLog, leg: int = 0) -> Figure:
    """Fig. 10 as the paper plots it: one continuous trace of one leg's joint angles
    (coxa red, femur blue, tibia green; deg) while the robot walks the motions of
    :data:`MOTIONS` one after another, without stopping (:func:`sequence_run`); each
    motion's stretch is shaded and named above the trace."""
    fig = Figure(figsize=(12, 3.8), layout="constrained")
    ax = fig.subplots()
    for j in range(3):
        ax.plot(
            log.t,
            np.degrees(log.joint_angle[:, leg, j]),
            color=JOINT_COLOURS[j],
            label=JOINT_NAMES[j],
        )
    states = log.controller_state
    change = np.flatnonzero(np.r_[True, states[1:] != states[:-1]])
    bounds = np.r_[change, len(log.t) - 1]
    for k, (a, b) in enumerate(itertools.pairwise(bounds)):
        ax.axvspan(log.t[a], log.t[b], color="0.93" if k % 2 else "0.85", lw=0, zorder=0)
        ax.text(
            (log.t[a] + log.t[b]) / 2,
            1.02,
            str(states[a]),
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=9,
        )
    ax.set(xlabel="time [s]", ylabel="angle [deg]", xlim=(log.t[0], log.t[-1]))
    _legend_outside(ax)
    fig.suptitle(
        f"Fig. 10 — joint angles of leg {LEG_NAMES[leg]}, one run through " + ", ".join(MOTIONS)
    )
    return fig


def _mark_avoidance(ax: Axes, log: SimLog, label: bool) -> None:
    """A vertical line at the first avoidance (when the state leaves FORWARD), if any."""
    event = first_avoidance(log)
    if event is not None:
        ax.axvline(
            event[0],
            color="0.3",
            ls="--",
            lw=1,
            label=f"first avoidance: {FREE_STATE} → {event[1]} at {event[0]:.1f} s"
            if label
            else None,
            gid="first avoidance",
        )


def _window_and_run(log: SimLog, figsize: tuple[float, float]) -> tuple[Figure, Axes, Axes]:
    """A figure with a readable window (top) and the whole run (bottom, the window shaded)."""
    fig = Figure(figsize=figsize, layout="constrained")
    top, whole = fig.subplots(2, 1, gridspec_kw={"height_ratios": [3, 1.5]})
    t0, t1 = readable_window(log)
    top.set_xlim(t0, t1)
    whole.axvspan(t0, t1, color="0.85", lw=0, zorder=0, label="window above", gid="window")
    whole.set_xlim(float(log.t[0]), float(log.t[-1]))
    _mark_avoidance(top, log, label=True)
    _mark_avoidance(whole, log, label=False)
    return fig, top, whole


def _window_title(log: SimLog) -> str:
    event = first_avoidance(log)
    if event is None:
        return "the first gait cycles (the run avoids nothing)"
    return f"a few gait cycles around the first avoidance ({event[0]:.1f} s)"


def _in_window(log: SimLog, ax: Axes) -> NDArray[np.bool_]:
    t0, t1 = ax.get_xlim()
    dt = float(log.t[1] - log.t[0]) if len(log.t) > 1 else 0.0
    return np.asarray((log.t >= t0 - dt) & (log.t <= t1 + dt))


def fig11_joint_velocities(log: SimLog, leg: int = 0) -> Figure:
    """Fig. 11: one leg's joint velocities (deg/s) during a run (the multi-obstacle scene).

    The top panel shows a few gait cycles around the first avoidance
    (:func:`~hexakit.plots.common.readable_window`), where each stride can be read; the
    bottom panel the whole run, the window shaded.
    """
    fig, top, whole = _window_and_run(log, (10, 5.5))
    k = _in_window(log, top)
    for j in range(3):
        w = np.degrees(log.joint_velocity[:, leg, j])
        top.plot(log.t[k], w[k], color=JOINT_COLOURS[j], lw=1.2, label=JOINT_NAMES[j])
        whole.plot(log.t, w, color=JOINT_COLOURS[j], lw=0.3)
    top.set(xlabel="time [s]", ylabel="joint velocity [deg/s]", title=_window_title(log))
    fig.suptitle(f"Fig. 11 — joint velocities of leg {LEG_NAMES[leg]}, scene {log.scenario_name}")
    whole.set(xlabel="time [s]", ylabel="[deg/s]", title="the whole run")
    _legend_outside(top)
    _legend_outside(whole)
    return fig


def fig12_feet_x(log: SimLog) -> Figure:
    """Fig. 12: X position (world frame, m) of all six feet over time, on a dark
    background; the legend to the right of the axes."""
    fig = Figure(figsize=(10, 4), facecolor=DARK_FACE, layout="constrained")
    ax = fig.subplots()
    ax.set_facecolor(DARK_FACE)
    for i in range(6):
        ax.plot(log.t, log.feet_world[:, i, 0], color=FOOT_COLOURS[i], lw=1, label=LEG_NAMES[i])
    ax.set_xlabel("time [s]", color="w")
    ax.set_ylabel("foot x, world [m]", color="w")
    ax.set_title(f"Fig. 12 — end-effector X of the six feet, scene {log.scenario_name}", color="w")
    ax.tick_params(colors="w")
    leg = _legend_outside(ax, facecolor=DARK_FACE, labelcolor="w")
    leg.get_frame().set_edgecolor("w")
    return fig


def footfall(log: SimLog, seconds: float = 4.0) -> Figure:
    """Footfall (gait) diagram: black where each foot is on the ground."""
    fig = Figure(figsize=(9, 2.8))
    ax = fig.subplots()
    k = log.t <= log.t[0] + seconds
    t = log.t[k]
    for i in range(6):
        down = log.stance[k, i]
        starts = np.flatnonzero(down & ~np.r_[False, down[:-1]])
        ends = np.flatnonzero(down & ~np.r_[down[1:], False])
        ax.broken_barh(
            [(t[a], t[b] - t[a] + (t[1] - t[0])) for a, b in zip(starts, ends, strict=True)],
            (i - 0.4, 0.8),
            color="k",
        )
    ax.set(
        yticks=range(6),
        yticklabels=LEG_NAMES,
        xlabel="time [s]",
        title=f"Footfall diagram (black: stance), scene {log.scenario_name}",
    )
    ax.invert_yaxis()
    fig.tight_layout()
    return fig


def stability(log: SimLog) -> Figure:
    """The static stability margin over time, mm."""
    fig = Figure(figsize=(9, 3))
    ax = fig.subplots()
    ax.plot(log.t, 1000 * log.stability_margin, color="tab:purple")
    ax.axhline(0, color="r", ls=":")
    ax.set(
        xlabel="time [s]",
        ylabel="stability margin [mm]",
        title=f"Static stability margin, scene {log.scenario_name} "
        f"(min {1000 * np.min(log.stability_margin):.1f} mm)",
    )
    fig.tight_layout()
    return fig


def tracking(log: SimLog, leg: int = 0, joint: int = 1) -> Figure:
    """Desired versus actual angle of one joint (deg), with its IAE (Eq. 11, rad·s).

    The top panel shows a few gait cycles around the first avoidance, where the two
    curves can be told apart; the bottom panel the tracking error θd − θ over the whole
    run, the window shaded.
    """
    fig, top, whole = _window_and_run(log, (10, 5.5))
    dt = float(log.t[1] - log.t[0]) if len(log.t) > 1 else 0.01
    error = log.joint_target[:, leg, joint] - log.joint_angle[:, leg, joint]
    iae = float(np.sum(np.abs(error)) * dt)
    k = _in_window(log, top)
    top.plot(
        log.t[k], np.degrees(log.joint_target[k, leg, joint]), color="k", lw=1.2, label="desired θd"
    )
    top.plot(
        log.t[k],
        np.degrees(log.joint_angle[k, leg, joint]),
        color=JOINT_COLOURS[joint],
        lw=1.2,
        ls="--",
        label="actual θ",
    )
    whole.plot(log.t, np.degrees(error), color=JOINT_COLOURS[joint], lw=0.4, label="θd − θ")
    top.set(xlabel="time [s]", ylabel="angle [deg]", title=_window_title(log))
    fig.suptitle(
        f"{LEG_NAMES[leg]} {JOINT_NAMES[joint]}: desired vs actual, IAE = {iae:.4f} rad·s "
        f"(scene {log.scenario_name})"
    )
    whole.set(xlabel="time [s]", ylabel="error [deg]", title="tracking error, the whole run")
    _legend_outside(top)
    _legend_outside(whole)
    return fig


def _state_colours(states: list[str]) -> dict[str, str]:
    """A pale colour per state (:data:`~hexakit.plots.common.STATE_COLOURS`), spares for
    states the table does not know."""
    spare = iter(SPARE_STATE_COLOURS * (1 + len(states) // len(SPARE_STATE_COLOURS)))
    return {s: STATE_COLOURS[s] if s in STATE_COLOURS else next(spare) for s in states}


def sensors(log: SimLog, params: IWAParams | None = None) -> Figure:
    """The seven distances (m) over time with the Dmin, Dcr and Dsmin lines, and the
    controller's state as a band under them, with a tick at each logged mode change
    (:attr:`SimLog.events`: the paper's halt-and-assess appears there even when it lasts
    a single decision).

    The thresholds are ``params`` if given, else those the log carries
    (:func:`~hexakit.plots.common.iwa_params_for`), else ``IWAParams()``'s defaults; the
    legend says which. Legends sit right of the axes; the sensor lines take the ``C0``...
    colour cycle and the states pale colours of their own.
    """
    if params is not None:
        p, source = params, "given"
    else:
        p, logged = iwa_params_for(log)
        source = "from the log" if logged else "IWAParams() defaults"
    fig = Figure(figsize=(11, 5), layout="constrained")
    ax, band = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [5, 1]})
    planar = [(k, n) for k, n in enumerate(log.sensor_names.tolist()) if n not in HEIGHT_BEAMS]
    for n, (k, name) in enumerate(planar):  # the planar sensors: the paper's Fig. 9 readings
        ax.plot(
            log.t,
            log.readings[:, k],
            color=f"C{n % 10}",
            lw=1.4 if name == "front" else 0.9,
            label=name,
        )
    for value, label, style, rule in (
        (p.d_min_m, "Dmin", "--", "front: halt, assess"),
        (p.d_cr_m, "Dcr", ":", "front: walk back"),
        (p.ds_min_m, "Dsmin", "-.", "side: step away"),
    ):
        ax.axhline(
            value, color="k", ls=style, lw=1.2, label=f"{label} = {value:.2f} m ({rule})", gid=label
        )
    top = max(float(np.max(log.readings)) if log.readings.size else 0.0, p.d_min_m)
    ax.set(
        ylabel="distance [m]",
        ylim=(0.0, 1.05 * top),
        title=f"Proximity readings and the controller's state, scene {log.scenario_name}",
    )
    _legend_outside(ax, title=f"sensors; thresholds {source}", title_fontsize=9)
    states = list(dict.fromkeys(log.controller_state.tolist()))
    colours = _state_colours(states)
    change = np.flatnonzero(np.r_[True, log.controller_state[1:] != log.controller_state[:-1]])
    bounds = np.r_[change, len(log.t) - 1]
    for a, b in itertools.pairwise(bounds):
        band.axvspan(log.t[a], log.t[b], color=colours[log.controller_state[a]], lw=0)
    band.set(yticks=[], ylim=(0, 1), xlabel="time [s]", ylabel="state")
    for s, c in colours.items():
        band.plot([], [], color=c, lw=8, label=s)
    if log.events:  # the controller's own record of each mode change, with its cause
        times = [float(e["t_s"]) for e in log.events]
        band.plot(times, [0.5] * len(times), "|", color="k", ms=14, mew=1.2, label="mode change")
    _legend_outside(band, loc="center left", bbox_to_anchor=(1.01, 0.5), ncol=2)
    return fig


# ----------------------------------------------------------------- all of them
NAVIGATOR_RUN = "navigator-multi"
"""The run behind the ``map`` figure: ``multi`` walked by the map-and-plan navigator."""


def scene_spec(name: str, controller: str | None = None) -> tuple[Scenario, Any]:
    """A built-in scene and its own controller (the IWA), or ``controller``: what
    :func:`scene_run` runs."""
    sc = load_scenario(name)
    return sc, controller_for(sc, controller)


def scene_run(name: str, controller: str | None = None) -> Run:
    """Run a built-in scene with its own controller (the IWA), or ``controller``."""
    sc, brain = scene_spec(name, controller)
    return Run(sc, Simulation(sc, brain).run())


def map_figure(run: Run, panels: int = 6) -> Figure:
    """The navigator's map filling in: ``panels`` snapshots spread over the run, each with
    the true obstacles outlined, the path walked so far and the plan (world frame, m)."""
    maps = run.log.maps
    if not maps:
        raise InputError(f"map: the run of {run.log.scenario_name!r} built no map")
    pick = np.unique(np.linspace(0, len(maps) - 1, min(panels, len(maps))).round().astype(int))
    sc = run.scenario
    limits = None
    if sc.arena is not None:
        limits = (sc.arena.x_min, sc.arena.x_max, sc.arena.y_min, sc.arena.y_max)
    return map_snapshots(
        [maps[i] for i in pick], sc.obstacles, run.log.pose[:, :2], run.log.t, sc.goal, limits
    )


def motion_spec(name: str) -> tuple[Scenario, Any]:
    """An empty world and one of :data:`MOTIONS` for 4 s: what :func:`motion_run` runs."""
    sc = parse_scenario(_EMPTY.format(name=name), f"motion:{name}")
    return sc, FixedCommand(MOTIONS[name])


def motion_run(name: str) -> Run:
    """Walk 4 s in an empty world with one of :data:`MOTIONS` (for Fig. 10)."""
    sc, brain = motion_spec(name)
    return Run(sc, Simulation(sc, brain).run())


MOTION_SEQUENCE_RUN = "motion-sequence"
"""The run behind the continuous Fig. 10: every motion of :data:`MOTIONS` in turn."""
MOTION_STRETCH_S = 4.0
"""How long each motion lasts in :func:`sequence_run`, s (as each of :func:`motion_run`)."""


class MotionSequence:
    """A controller that sends each of :data:`MOTIONS` for ``stretch_s`` in turn (its
    state is the motion's name, so the log says which motion each sample belongs to)."""

    name = "motion-sequence"

    def __init__(self, stretch_s: float = MOTION_STRETCH_S) -> None:
        self.stretch_s = stretch_s
        self.params = tuple(MOTIONS.values())
        self._state = next(iter(MOTIONS))

    def reset(self) -> None:
        self._state = next(iter(MOTIONS))

    @property
    def state(self) -> str:
        return self._state

    def decide(self, obs: Any) -> MotionCommand:
        names = list(MOTIONS)
        k = min(int(obs.time_s // self.stretch_s), len(names) - 1)
        self._state = names[k]
        return MOTIONS[names[k]]


def _sequence_text(stretch_s: float = MOTION_STRETCH_S) -> str:
    duration = stretch_s * len(MOTIONS)
    return _EMPTY.format(name="motion sequence").replace(
        "duration_s = 4.0", f"duration_s = {duration}"
    )


def sequence_spec(stretch_s: float | None = None) -> tuple[Scenario, Any]:
    """The empty world and every motion of :data:`MOTIONS` in turn: what
    :func:`sequence_run` runs."""
    s = MOTION_STRETCH_S if stretch_s is None else stretch_s
    return parse_scenario(_sequence_text(s), "motion:sequence"), MotionSequence(s)


def sequence_run(stretch_s: float | None = None) -> Run:
    """Walk every motion of :data:`MOTIONS` in turn, each for ``stretch_s`` (default
    :data:`MOTION_STRETCH_S`), without stopping (Fig. 10, continuous)."""
    sc, brain = sequence_spec(stretch_s)
    return Run(sc, Simulation(sc, brain).run())


FIGURE_STEMS = (
    "fig08_scenes_3d",
    "fig09_trajectories",
    "fig10_joint_angles",
    "fig10_joint_angles_continuous",
    "fig11_joint_velocities",
    "fig12_feet_x",
    "footfall",
    "stability",
    "tracking",
    "sensors",
    "map",
    "fig4-tuning-loop",
    "fig5-flowchart-iwa-paper",
    "fig5-flowchart-iwa",
)
"""The files :func:`make_figures` writes (with ``.png`` or ``.svg``), in order."""


def _logged_run(path: Path, key: str) -> Run:
    """The run a saved log holds, refused if it is not the run ``key`` names."""
    log = SimLog.load(path)
    if key == MOTION_SEQUENCE_RUN:
        if log.scenario_name != "motion sequence" or log.scenario_text != _sequence_text():
            raise InputError(
                f"{path}: this log is not hexakit's run of the motion sequence; "
                "--from-logs reads the logs/ folder that `hexakit figures` writes"
            )
        return Run(parse_scenario(log.scenario_text, f"log:{key}", robot_radius(log.geometry)), log)
    motion = key.startswith("motion-")
    scene = "multi" if key == NAVIGATOR_RUN else key
    want = key[7:].replace("-", " ") if motion else scene
    text = _EMPTY.format(name=want) if motion else load_scenario(scene).text
    if log.scenario_name != want:
        raise InputError(
            f"{path}: this log is of the scene {log.scenario_name!r}, not {want!r}; "
            "--from-logs reads the logs/ folder that `hexakit figures` writes"
        )
    if log.scenario_text != text:
        raise InputError(
            f"{path}: this log's scene is called {want!r} but is not hexakit's {want!r} "
            "(its scenario text differs); --from-logs reads the logs `hexakit figures` writes"
        )
    return Run(parse_scenario(log.scenario_text, f"log:{key}", robot_radius(log.geometry)), log)


def _spec(key: str) -> tuple[Scenario, Any]:
    """The scenario and controller of one of :func:`make_figures`'s runs."""
    if key == MOTION_SEQUENCE_RUN:
        return sequence_spec()
    if key.startswith("motion-"):
        return motion_spec(key[7:].replace("-", " "))
    if key == NAVIGATOR_RUN:
        return scene_spec("multi", "navigator")
    return scene_spec(key)


def make_figures(
    out: str | Path,
    *,
    from_logs: str | Path | None = None,
    svg: bool = False,
    progress: Callable[[str], None] | None = None,
) -> list[Path]:
    """Write every figure into ``out``; return the files written.

    Runs the four scenes with the IWA and the four motions of Fig. 10, saving their logs
    in ``out/logs`` (``--from-logs`` reads such a folder instead of simulating).
    """
    out_dir = Path(out)
    tell = progress if progress is not None else (lambda msg: None)
    names = [
        *SCENES,
        *(f"motion-{m.replace(' ', '-')}" for m in MOTIONS),
        NAVIGATOR_RUN,
        MOTION_SEQUENCE_RUN,
    ]
    runs: dict[str, Run] = {}
    logs_dir = out_dir / "logs"
    ext = "svg" if svg else "png"
    # Every file this writes is checked before any run: none is a folder, FIFO, device
    # or read-only file, and logs/ is a folder.
    if logs_dir.exists() and not logs_dir.is_dir() and from_logs is None:
        raise OutputError(f"figures --out: {str(logs_dir)!r} exists and is not a folder")
    planned = [out_dir / f"{stem}.{ext}" for stem in FIGURE_STEMS]
    if from_logs is None:
        planned += [logs_dir / f"{key}.npz" for key in names]
    for path in planned:
        if path.exists() or path.is_symlink():
            output_file(path, "figures --out")
    # Every log is read (or run) before anything is written.
    if from_logs is not None:
        for key in names:
            tell(f"run {key}")
            runs[key] = _logged_run(Path(from_logs) / f"{key}.npz", key)
    else:  # all the runs stepped together (each log is its run's alone)
        tell(f"run {', '.join(names)} (together)")
        specs = [_spec(key) for key in names]
        logs = run_batch([sc for sc, _ in specs], [brain for _, brain in specs])
        runs = {key: Run(sc, log) for key, (sc, _), log in zip(names, specs, logs, strict=True)}
    out_dir.mkdir(parents=True, exist_ok=True)
    if from_logs is None:
        logs_dir.mkdir(exist_ok=True)
        for key in names:
            runs[key].log.save(logs_dir / f"{key}.npz")
    scenes = {k: runs[k] for k in SCENES}
    motions = {m: runs[f"motion-{m.replace(' ', '-')}"].log for m in MOTIONS}
    multi = runs["multi"].log
    jobs: list[tuple[str, Callable[[], Figure]]] = [
        ("fig08_scenes_3d", lambda: fig8_scenes_3d(scenes)),
        ("fig09_trajectories", lambda: fig9_trajectories(scenes)),
        ("fig10_joint_angles", lambda: fig10_joint_angles(motions)),
        (
            "fig10_joint_angles_continuous",
            lambda: fig10_joint_angles_continuous(runs[MOTION_SEQUENCE_RUN].log),
        ),
        ("fig11_joint_velocities", lambda: fig11_joint_velocities(multi)),
        ("fig12_feet_x", lambda: fig12_feet_x(multi)),
        ("footfall", lambda: footfall(multi)),
        ("stability", lambda: stability(multi)),
        ("tracking", lambda: tracking(multi)),
        ("sensors", lambda: sensors(multi)),
        ("map", lambda: map_figure(runs[NAVIGATOR_RUN])),
        ("fig4-tuning-loop", tuning_loop),
        *((stem, lambda f=f: f) for stem, f in iwa_flowcharts().items()),
    ]
    written = []
    for stem, make in jobs:
        tell(f"draw {stem}")
        written.append(Path(save(make(), str(out_dir / f"{stem}.{ext}"), svg=svg)))
    return written


__all__ = [
    "MOTIONS",
    "SCENES",
    "Run",
    "fig8_scenes_3d",
    "fig9_trajectories",
    "fig10_joint_angles",
    "fig10_joint_angles_continuous",
    "fig11_joint_velocities",
    "fig12_feet_x",
    "footfall",
    "make_figures",
    "motion_run",
    "motion_spec",
    "scene_run",
    "scene_spec",
    "sensors",
    "sequence_run",
    "sequence_spec",
    "stability",
    "tracking",
]
