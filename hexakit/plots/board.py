"""The command board: the paper's Python interface (its Fig. 6-7), in matplotlib widgets.

Pick a scenario (a built-in scene or the user's TOML file), Start / Pause / Reset the
walk, set the speed and the IWA's Dmin, Dcr and Dsmin with sliders, and watch the top
view and the seven distances as bars against their thresholds. Any registered controller
can walk (``controller=``, ``hexakit board --controller NAME``; default the scenario's):
the sliders set those of its parameters it has.

The walk runs at real time: each timer event steps the simulation up to where the wall
clock says it should be (never more than ``max_lag_s`` at once: a machine too slow for
real time falls behind and says so, it does not freeze catching up), and redraws only
what moves. The obstacles, the walls, the axes and their limits are drawn once per
scenario (the view never jumps); the path, the body, its collision circle, the sensor
rays, the bars and the status line are *animated* artists, blitted over a saved
background. The status line says the time, the IWA's state and the real-time factor
reached.

Every callback is a plain method (:meth:`CommandBoard.start`, :meth:`pause`,
:meth:`reset`, :meth:`on_timer`, :meth:`advance`, :meth:`set_scenario`), so tests drive
it headless on an Agg canvas with a fake clock; ``hexakit board`` opens it in a window.
"""

from __future__ import annotations

import dataclasses
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.backend_bases import DrawEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Rectangle
from matplotlib.transforms import Bbox
from matplotlib.widgets import Button, RadioButtons, Slider

from hexakit.errors import ScenarioError
from hexakit.geometry import phantomx
from hexakit.iwa import IWAParams
from hexakit.iwa.registry import controller_class
from hexakit.plots.common import (
    body_outline_world,
    draw_arena,
    draw_goal,
    draw_obstacles,
    robot_circle,
    sensor_mounts,
    sensor_rays,
)
from hexakit.sim import Simulation, controller_for
from hexakit.world import BUILTIN_SCENARIOS, Scenario, load_scenario

#: Colours of a reading: red below Dcr (front), orange below Dmin (front) or Dsmin (sides).
CLOSE, NEAR, CLEAR = "tab:red", "tab:orange", "tab:green"

#: The sliders: (label, IWAParams field, lowest, highest), values in SI units, step 0.01.
SLIDERS = (
    ("speed [m/s]", "speed_mps", 0.02, 0.20),
    ("Dmin [m]", "d_min_m", 0.30, 0.90),
    ("Dcr [m]", "d_cr_m", 0.10, 0.40),
    ("Dsmin [m]", "ds_min_m", 0.10, 0.50),
)
SLIDER_STEP = 0.01


def reading_colour(sensor: str, distance_m: float, params: IWAParams) -> str:
    """The colour of one reading: the front sensor against Dcr and Dmin, a side sensor
    against Dsmin (the thresholds each rule of the IWA compares it with)."""
    if sensor == "front":
        if distance_m < params.d_cr_m:
            return CLOSE
        return NEAR if distance_m < params.d_min_m else CLEAR
    return NEAR if distance_m < params.ds_min_m else CLEAR


def view_limits(scenario: Scenario, margin_m: float) -> tuple[float, float, float, float]:
    """Fixed limits (x0, x1, y0, y1) of the top view, m: the arena, or the start, the goal
    and the obstacles, with ``margin_m`` around."""
    if scenario.arena is not None:
        a = scenario.arena
        xs, ys = np.array([a.x_min, a.x_max]), np.array([a.y_min, a.y_max])
        margin_m = min(margin_m, 0.3)
    else:
        pts = [np.array([scenario.start[:2], scenario.goal[:2]])]
        pts += [ob.outline() for ob in scenario.obstacles]
        allp = np.concatenate(pts)
        xs, ys = allp[:, 0], allp[:, 1]
    return (
        float(xs.min() - margin_m),
        float(xs.max() + margin_m),
        float(ys.min() - margin_m),
        float(ys.max() + margin_m),
    )


class CommandBoard:
    """The board's figure, its widgets and the simulation they drive.

    Parameters
    ----------
    figure : matplotlib Figure, optional
        Draw into this figure (``pyplot.figure()`` for a window). By default a new
        Figure on an Agg canvas (headless; the global backend is not touched).
    scenario : str or Path
        The scenario to start with: a built-in name or a scenario TOML file. A file is
        added to the scenario buttons and re-read on every Reset.
    ticks_per_frame : int
        Simulation ticks per :meth:`advance` frame (the fixed-step driver of tests).
    frame_interval_s : float, s
        Period of the GUI timer.
    clock : callable, optional
        The wall clock (s); default ``time.perf_counter``. Tests give a fake one.
    rate : float
        Simulated seconds per wall-clock second while running (1: real time).
    max_lag_s : float, s
        Most simulated time one timer event may step; beyond it the board lets the
        simulation fall behind the clock rather than stall the window.
    """

    def __init__(
        self,
        figure: Figure | None = None,
        scenario: str | Path = "multi",
        ticks_per_frame: int = 10,
        *,
        frame_interval_s: float = 0.04,
        clock: Callable[[], float] | None = None,
        rate: float = 1.0,
        max_lag_s: float = 0.25,
        controller: str | None = None,
    ) -> None:
        self.controller_name = controller
        if figure is None:
            figure = Figure(figsize=(12, 7))
            FigureCanvasAgg(figure)
        self.fig = fig = figure
        self.geometry = phantomx()
        self.ticks_per_frame = ticks_per_frame
        self.clock = clock if clock is not None else time.perf_counter
        self.rate, self.max_lag_s = rate, max_lag_s
        self.running = False
        self.message = ""
        self.choices: dict[str, str] = {name: name for name in BUILTIN_SCENARIOS}
        first = load_scenario(scenario)  # refuse a bad file before drawing anything
        label = str(scenario)
        if label not in BUILTIN_SCENARIOS:
            label = first.name if first.name not in self.choices else f"{first.name} (file)"
            self.choices[label] = str(scenario)
        self.label = label
        self.scenario = first

        self.ax_top = fig.add_axes((0.07, 0.34, 0.52, 0.57))
        self.ax_bars = fig.add_axes((0.70, 0.34, 0.27, 0.49))
        names = list(self.choices)
        self.radio = RadioButtons(
            fig.add_axes((0.01, 0.03, 0.18, 0.05 + 0.035 * len(names))),
            names,
            active=names.index(label),
        )
        self.radio.on_clicked(self.set_scenario)
        self.buttons: dict[str, Button] = {}
        for i, text in enumerate(("Start", "Pause", "Reset")):
            b = Button(fig.add_axes((0.22 + 0.09 * i, 0.13, 0.08, 0.06)), text)
            b.on_clicked(self._on_button)
            self.buttons[text] = b
        base = self._base_params()
        shown = IWAParams()  # a threshold the controller lacks starts at the IWA's default
        self.sliders: dict[str, Slider] = {}
        for i, (text, name, lo, hi) in enumerate(SLIDERS):
            key = text.split(" ")[0]
            self.sliders[key] = Slider(
                fig.add_axes((0.62, 0.20 - 0.05 * i, 0.27, 0.03)),
                text,
                lo,
                hi,
                valinit=round(getattr(base, name, getattr(shown, name)), 2),
                valstep=SLIDER_STEP,
                valfmt="%.2f",
            )
        # Dcr < Dmin (paper §3.B): Dcr cannot be dragged to Dmin (the hatched part of its
        # slider), and lowering Dmin to or below Dcr moves Dcr down with it, with a message.
        self.sliders["Dcr"].slidermax = self.sliders["Dmin"]
        self._forbidden = self.sliders["Dcr"].ax.axvspan(
            0, 0, color="0.6", alpha=0.5, hatch="//", lw=0, gid="Dcr not allowed"
        )
        self.message_text = fig.text(0.62, 0.255, "", color="tab:red", fontsize=9)
        self.status = fig.text(
            0.07, 0.965, "", fontsize=10, family="monospace", animated=True, va="center"
        )
        self.sliders["Dmin"].on_changed(self._on_dmin)
        self.sliders["Dcr"].on_changed(self._on_dcr)
        for key in ("speed", "Dsmin"):
            self.sliders[key].on_changed(lambda _v: self.apply_params())

        self.timer: Any = None
        self._background: list[tuple[Bbox, Any]] | None = None
        self._background_size: tuple[int, int] | None = None
        self._anchor = (0.0, 0.0)
        self._progress: deque[tuple[float, float]] = deque(maxlen=50)
        self.real_time_factor = float("nan")
        self.step_time_s = 0.0
        self.draw_time_s = 0.0
        canvas = fig.canvas
        canvas.mpl_connect("draw_event", self._on_draw)
        canvas.mpl_connect("close_event", lambda _e: self.pause())
        try:
            self.timer = canvas.new_timer(interval=max(1, round(1000 * frame_interval_s)))
            self.timer.add_callback(self.on_timer)
        except (AttributeError, NotImplementedError):  # pragma: no cover - no timers
            self.timer = None
        self.reset()

    # ------------------------------------------------------------ parameters
    def _base_params(self) -> Any:
        """The controller's parameters as the scenario sets them, before the sliders."""
        return controller_for(self.scenario, self.controller_name).params

    def params(self) -> Any:
        """The controller's parameters with the sliders' values (those it has; never
        clamped). A slider whose parameter the controller lacks changes nothing."""
        base = self._base_params()
        have = {f.name for f in dataclasses.fields(base)}
        v: dict[str, Any] = {
            name: round(float(self.sliders[t.split(" ")[0]].val), 2)
            for t, name, *_ in SLIDERS
            if name in have
        }
        return dataclasses.replace(base, **v)

    def thresholds(self) -> IWAParams:
        """Dmin, Dcr and Dsmin to draw: the controller's own, else the IWA's defaults."""
        p = self.brain.params
        keys = ("d_min_m", "d_cr_m", "ds_min_m", "speed_mps")
        return dataclasses.replace(IWAParams(), **{k: getattr(p, k) for k in keys if hasattr(p, k)})

    def _on_dmin(self, value: float) -> None:
        if self.sliders["Dcr"].val >= value - 1e-9:
            self._lower_dcr(f"Dcr lowered to {{:.2f}} m: it must stay below Dmin = {value:.2f} m")
        else:
            self.message = ""
        self.apply_params()

    def _on_dcr(self, value: float) -> None:
        d_min = self.sliders["Dmin"].val
        if value >= d_min - 1e-9:
            self._lower_dcr(f"Dcr held at {{:.2f}} m: it must stay below Dmin = {d_min:.2f} m")
        else:
            self.message = ""
        self.apply_params()

    def _lower_dcr(self, message: str) -> None:
        """Move Dcr one step below Dmin (paper §3.B: Dcr < Dmin), and say so on the board."""
        d_cr = self.sliders["Dcr"]
        self._set_slider_quietly("Dcr", max(self.sliders["Dmin"].val - SLIDER_STEP, d_cr.valmin))
        self.message = message.format(d_cr.val)

    def apply_params(self) -> None:
        """Give the running controller the sliders' values (its memory is kept)."""
        self.brain.params = self.params()
        self._show_constraint()
        self._draw_thresholds()
        self._update_artists()
        self._full_redraw()

    def _show_constraint(self) -> None:
        d_min, d_cr = self.sliders["Dmin"], self.sliders["Dcr"]
        self._forbidden.set_x(d_min.val)
        self._forbidden.set_width(max(0.0, d_cr.valmax - d_min.val))
        self.message_text.set_text(self.message or f"Dcr stays below Dmin = {d_min.val:.2f} m")
        self.message_text.set_color("tab:red" if self.message else "0.35")

    def _set_slider_quietly(self, key: str, value: float) -> None:
        """Move a slider without its callbacks, widening its range to hold the value."""
        s = self.sliders[key]
        if value < s.valmin or value > s.valmax:
            s.valmin, s.valmax = min(s.valmin, value), max(s.valmax, value)
            s.ax.set_xlim(s.valmin, s.valmax)
        s.eventson = False
        s.set_val(round(value, 2))
        s.eventson = True

    # ------------------------------------------------------------ callbacks
    def _on_button(self, event: object) -> None:  # pragma: no cover - GUI clicks
        axes = getattr(event, "inaxes", None)
        actions = {"Start": self.start, "Pause": self.pause, "Reset": self.reset}
        for label, button in self.buttons.items():
            if button.ax is axes:
                actions[label]()

    def set_scenario(self, label: str | None) -> None:
        """Switch to another scenario (a label of the scenario buttons), take its speed,
        and reset."""
        if label is not None and label in self.choices:
            self.label = label
            try:
                self.scenario = load_scenario(self.choices[label])
            except ScenarioError as exc:
                self.message = str(exc)
            else:
                self.message = ""
                speed = getattr(self._base_params(), "speed_mps", IWAParams().speed_mps)
                self._set_slider_quietly("speed", speed)
        self.reset()

    def start(self) -> None:
        """Start (or resume) the walk at real time; nothing once the run is over."""
        if self.sim.done:
            return
        self.running = True
        self._anchor = (self.clock(), self.sim.time_s)
        self._progress.clear()
        self._progress.append(self._anchor)
        if self.timer is not None:
            self.timer.start()
        self._update_artists()
        self._full_redraw()

    def pause(self) -> None:
        """Pause the walk."""
        self.running = False
        if self.timer is not None:
            self.timer.stop()
        if hasattr(self, "sim"):
            self._update_artists()
            self._full_redraw()

    def reset(self) -> None:
        """Back to the scenario's start (a file is read again), paused."""
        self.running = False
        if self.timer is not None:
            self.timer.stop()
        source = self.choices[self.label]
        if source not in BUILTIN_SCENARIOS:
            try:
                self.scenario = load_scenario(source)
            except ScenarioError as exc:  # keep the last good version, and say so
                self.message = f"{exc}; kept the last good version"
        name = controller_for(self.scenario, self.controller_name).name
        self.brain: Any = controller_class(name)(self.params())  # its params are settable
        self.sim = Simulation(self.scenario, self.brain)
        self.mounts = sensor_mounts(self.scenario, self.geometry)
        self.path = [self.sim.world.pose[:2]]
        self.real_time_factor = float("nan")
        self._build_static()
        self._show_constraint()
        self._update_artists()
        self._full_redraw()

    def _step(self, ticks: int) -> bool:
        """Run up to ``ticks`` simulation ticks; False once the run is over."""
        t0 = time.perf_counter()
        alive = not self.sim.done
        for _ in range(ticks):
            alive = not self.sim.step().done
            x, y, _ = self.sim.world.pose
            self.path.append((x, y))
            if not alive:
                self.running = False
                if self.timer is not None:
                    self.timer.stop()
                break
        self.step_time_s = time.perf_counter() - t0
        return alive

    def advance(self, frames: int = 1) -> bool:
        """Run ``frames`` × ``ticks_per_frame`` ticks if running, and redraw; False once
        the run is over. A fixed-step driver, independent of the clock."""
        was_running = self.running
        alive = self._step(frames * self.ticks_per_frame) if self.running else not self.sim.done
        self._after_step(was_running)
        return alive

    def on_timer(self) -> None:
        """A timer event: step the simulation to where the clock says, then blit."""
        if not self.running:
            return
        now = self.clock()
        wall0, sim0 = self._anchor
        dt = self.sim.config.gait_dt_s
        behind = sim0 + (now - wall0) * self.rate - self.sim.time_s
        ticks = int(behind / dt + 1e-9)
        most = max(1, int(self.max_lag_s / dt))
        if ticks > most:  # too slow for the clock: fall behind instead of catching up
            ticks = most
            self._anchor = (now, self.sim.time_s + ticks * dt)
        self._step(ticks)
        self._progress.append((now, self.sim.time_s))
        (w0, s0), (w1, s1) = self._progress[0], self._progress[-1]
        if w1 - w0 > 0.2:
            self.real_time_factor = (s1 - s0) / (w1 - w0)
        self._after_step(True)

    def _after_step(self, was_running: bool) -> None:
        self._update_artists()
        x, y = self.path[-1]
        x0, x1 = self.ax_top.get_xlim()
        y0, y1 = self.ax_top.get_ylim()
        r = self.sim.world.radius
        if not (x0 + r <= x <= x1 - r and y0 + r <= y <= y1 - r):  # left the view: widen it
            m = max(x1 - x0, y1 - y0) * 0.25
            self.ax_top.set(
                xlim=(min(x0, x - m), max(x1, x + m)), ylim=(min(y0, y - m), max(y1, y + m))
            )
            self._full_redraw()
        elif was_running and not self.running:  # the run ended: the title changes
            self._full_redraw()
        else:
            self.refresh()

    # --------------------------------------------------------------- drawing
    def _build_static(self) -> None:
        """Draw what stays put (obstacles, walls, goal, limits, thresholds) and make the
        animated artists."""
        ax = self.ax_top
        ax.clear()
        draw_obstacles(ax, self.scenario.obstacles)
        draw_arena(ax, self.scenario.arena)
        draw_goal(ax, self.scenario.goal)
        x0, x1, y0, y1 = view_limits(self.scenario, self.scenario.sensors.range_m)
        ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal", xlabel="x [m]", ylabel="y [m]")
        ax.set_autoscale_on(False)
        self.title = ax.set_title("")
        self.path_line = ax.plot([], [], "b-", lw=1, animated=True)[0]
        self.body = PolygonPatch(
            np.zeros((3, 2)), closed=True, color="tab:blue", alpha=0.6, animated=True, zorder=5
        )
        ax.add_patch(self.body)
        self.circle = robot_circle((0.0, 0.0), self.sim.world.radius, animated=True, zorder=5)
        ax.add_patch(self.circle)
        self.rays: list[Line2D] = [
            ax.plot([], [], lw=1.2, animated=True, zorder=4)[0] for _ in self.mounts
        ]
        bars = self.ax_bars
        bars.clear()
        names = list(self.sim.sensors.names)
        container = bars.barh(names, np.zeros(len(names)), color=CLEAR, animated=True)
        self.bars: list[Rectangle] = list(container.patches)
        bars.set(
            xlim=(0, self.scenario.sensors.range_m * 1.05),
            xlabel="distance [m]",
        )
        bars.set_title("distances to obstacles", pad=30)
        bars.invert_yaxis()
        self.threshold_lines = [
            bars.axvline(0.0, color="k", ls=ls, lw=1.2, label=name, animated=True, zorder=3)
            for name, ls in (("Dmin", "--"), ("Dcr", ":"), ("Dsmin", "-."))
        ]
        bars.legend(
            loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=9, frameon=False
        )
        self._draw_thresholds()

    def _draw_thresholds(self) -> None:
        p = self.thresholds()
        for line, value in zip(
            self.threshold_lines, (p.d_min_m, p.d_cr_m, p.ds_min_m), strict=True
        ):
            line.set_xdata([value, value])

    def _animated(self) -> list[Artist]:
        # the threshold lines last: over the bars that move under them
        return [
            self.path_line,
            *self.rays,
            self.body,
            self.circle,
            *self.bars,
            *self.threshold_lines,
            self.status,
        ]

    def _update_artists(self) -> None:
        """Put the simulation's present state into the animated artists and the title."""
        sim, p = self.sim, self.thresholds()
        x, y, yaw = sim.world.pose
        pose = np.array([x, y, self.geometry.standing_height, 0.0, 0.0, yaw])
        path = np.asarray(self.path)
        self.path_line.set_data(path[:, 0], path[:, 1])
        self.body.set_xy(body_outline_world(self.geometry, pose))
        self.circle.set_center((x, y))
        names = list(sim.sensors.names)
        colours = [reading_colour(n, d, p) for n, d in zip(names, sim.readings, strict=True)]
        for line, seg, c in zip(
            self.rays, sensor_rays(self.mounts, pose, sim.readings), colours, strict=True
        ):
            line.set_data(seg[:, 0], seg[:, 1])
            line.set_color(c)
        for bar, d, c in zip(self.bars, sim.readings, colours, strict=True):
            bar.set_width(float(d))
            bar.set_color(c)
        rtf = self.real_time_factor
        pace = f"   {rtf:4.2f}x real time" if self.running and rtf == rtf else ""
        self.status.set_text(f"t = {sim.time_s:6.1f} s   {self.brain.state:<14}{pace}")
        if sim.reached_goal:
            status = f"goal reached at {sim.time_to_goal_s:.1f} s"
        elif sim.done:
            status = "run over"
        else:
            status = "running" if self.running else "paused"
        self.title.set_text(f"{self.scenario.name}: {status}")

    def _on_draw(self, event: DrawEvent | None) -> None:
        """After a full draw: keep the background of the moving parts, draw them on it."""
        canvas: Any = self.fig.canvas  # blitting canvases (Agg and the GUIs built on it)
        if not hasattr(self, "bars"):
            return
        renderer = event.renderer if event is not None else None
        if getattr(canvas, "supports_blit", False):
            self._background = [(b, canvas.copy_from_bbox(b)) for b in self._regions()]
            self._background_size = canvas.get_width_height(physical=True)
        for artist in self._animated():
            if renderer is not None:
                artist.draw(renderer)
            else:
                self.fig.draw_artist(artist)

    def _regions(self) -> list[Bbox]:
        """The parts of the canvas that change between frames (display coordinates)."""
        fig_box = self.fig.bbox
        status = Bbox.from_extents(0, 0.945 * fig_box.height, 0.62 * fig_box.width, fig_box.height)
        return [self.ax_top.bbox.frozen(), self.ax_bars.bbox.frozen(), status]

    def _full_redraw(self) -> None:
        """Redraw everything (at the next idle moment in a window; now on Agg)."""
        self._background = None
        self.fig.canvas.draw_idle()

    def refresh(self) -> None:
        """Show the animated artists: blit them over the saved background, or redraw."""
        t0 = time.perf_counter()
        canvas: Any = self.fig.canvas
        if self._background is None or self._background_size != canvas.get_width_height(
            physical=True
        ):
            canvas.draw_idle()
        else:
            for _box, saved in self._background:
                canvas.restore_region(saved)
            for artist in self._animated():
                self.fig.draw_artist(artist)
            for box, _saved in self._background:
                canvas.blit(box)
        self.draw_time_s = time.perf_counter() - t0

    def snapshot(self) -> np.ndarray:
        """What the board shows, as an RGBA array ``(h, w, 4)`` (a full draw; Agg only)."""
        canvas: Any = self.fig.canvas
        canvas.draw()
        image: np.ndarray = np.asarray(canvas.buffer_rgba()).copy()
        return image
