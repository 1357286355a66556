"""Drawing helpers shared by the figures: obstacles, the robot, sensor rays, styles.

Every figure of hexakit is drawn by the functions of :mod:`hexakit.plots`; this is the
only package that imports matplotlib. Figures are built with the object-oriented API
(``matplotlib.figure.Figure``), so they draw and save headless with any backend, and
nothing here changes the backend a GUI program chose. Units on the axes: metres,
seconds, degrees.
"""

from __future__ import annotations

import dataclasses
import math
import os
from typing import IO, Any

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle as CirclePatch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from numpy.typing import NDArray

from hexakit.errors import ScenarioError
from hexakit.files import write_atomically
from hexakit.geometry import HexapodGeometry
from hexakit.iwa import IWAParams
from hexakit.planar import to_world, to_world_xy
from hexakit.world.obstacles import Obstacle
from hexakit.world.scenario import GaitOptions, Scenario, parse_scenario
from hexakit.world.sensors import SensorMount, beam_rays
from hexakit.world.terrain import FlatGround, Terrain
from hexakit.world.world import Arena

FloatArray = NDArray[np.float64]

#: The ground's colours (low to high) in the 3D view and the top views.
TERRAIN_CMAP = "YlOrBr"

#: The paper's colours: joints (Fig. 10-11) and feet (Fig. 12).
JOINT_COLOURS = ("red", "blue", "green")  # coxa, femur, tibia
FOOT_COLOURS = ("red", "blue", "yellow", "green", "pink", "white")  # f1 ... f6
DARK_FACE = "#101010"

#: The controller's states as pale bands (sensors figure): light, so that they never look
#: like the saturated ``C0``-``C9`` lines drawn over or beside them. States of other
#: controllers take :data:`SPARE_STATE_COLOURS` in order of appearance.
STATE_COLOURS = {
    "FORWARD": "#dcdcdc",
    "ASSESS": "#fff3a0",
    "TURN_LEFT": "#c6dbef",
    "TURN_RIGHT": "#8fb8de",
    "FOLLOW_LEFT": "#c7e9c0",
    "FOLLOW_RIGHT": "#8fd18a",
    "REVERSE": "#fcbba1",
    "SIDESTEP_LEFT": "#e2d9f3",
    "SIDESTEP_RIGHT": "#bcaee0",
    "ESCAPE": "#f9c98a",
    "AT_GOAL": "#f0e442",
}
SPARE_STATE_COLOURS = ("#f4cae4", "#b3e2cd", "#fdcdac", "#cbd5e8", "#e6f5c9", "#fff2ae")

#: The state the IWA walks in when nothing is in the way; leaving it is an avoidance.
FREE_STATE = "FORWARD"

#: Metadata that would change from run to run is left out, so files are identical.
STABLE_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}


def save(fig: Figure, path: str | os.PathLike[str], svg: bool = False) -> str:
    """Save ``fig`` as PNG (or SVG) with no run-dependent metadata; returns the path."""
    fmt = "svg" if svg else "png"
    if svg:
        matplotlib.rcParams["svg.hashsalt"] = "hexakit"

    def write(fh: IO[bytes]) -> None:
        fig.savefig(fh, format=fmt, dpi=100, metadata=STABLE_METADATA[fmt])

    write_atomically([(path, write)])  # whole or not at all; through a link to its target
    return os.fspath(path)


def sensor_mounts(scenario: Scenario, geometry: HexapodGeometry) -> tuple[SensorMount, ...]:
    """The sensor layout a scenario's run used."""
    return scenario.sensors.mounts(geometry)


def centre_marker_size(n_obstacles: int) -> float:
    """Size (points) of the obstacle-centre asterisks for a field of ``n_obstacles``.

    7 pt up to 30 obstacles (the paper's scenes), then shrinking as 1/√n down to 1.5 pt,
    so that a field of thousands shows its obstacles and not a carpet of stars.
    """
    if n_obstacles <= 30:
        return 7.0
    return max(1.5, 7.0 * math.sqrt(30.0 / n_obstacles))


def draw_obstacles(ax: Axes, obstacles: tuple[Obstacle, ...], centres: bool = True) -> None:
    """Obstacle outlines (grey, one collection) and, as the paper's Fig. 9 does, their
    centres as asterisks (one line, sized by :func:`centre_marker_size`). Obstacles that
    start above the ground (``z_min > 0``, an overhang) are hatched as well."""
    if not obstacles:
        return
    ax.add_collection(
        PolyCollection(
            [ob.outline() for ob in obstacles],
            facecolors="0.85",
            edgecolors="0.3",
            linewidths=0.8,
            zorder=1,
            label="obstacle",
            gid="obstacles",
        )
    )
    floating = [ob.outline() for ob in obstacles if ob.z_min > 0.0]
    if floating:  # a table top or a beam to pass under: hatched over its outline
        ax.add_collection(
            PolyCollection(
                floating,
                facecolors="none",
                edgecolors="0.45",
                hatch="//",
                linewidths=0.0,
                zorder=1,
                label="overhang (z_min > 0)",
                gid="overhangs",
            )
        )
    ax.autoscale_view()
    if centres:
        c = np.array([ob.centre for ob in obstacles], dtype=np.float64)
        ax.plot(
            c[:, 0],
            c[:, 1],
            "k*",
            ls="none",
            ms=centre_marker_size(len(obstacles)),
            zorder=3,
            label="obstacle centre",
            gid="obstacle centres",
        )


def draw_arena(ax: Axes, arena: Arena | None) -> Line2D | None:
    """The arena's walls as a thick dark rectangle (world frame, m); None without walls."""
    if arena is None:
        return None
    xs = [arena.x_min, arena.x_max, arena.x_max, arena.x_min, arena.x_min]
    ys = [arena.y_min, arena.y_min, arena.y_max, arena.y_max, arena.y_min]
    line: Line2D = ax.plot(xs, ys, color="0.25", lw=2.5, zorder=2, label="arena wall")[0]
    line.set_gid("arena wall")
    return line


def draw_goal(ax: Axes, goal: tuple[float, float, float] | FloatArray) -> CirclePatch:
    """The goal (x, y) as a green star and the radius it is reached within, dotted (m)."""
    x, y, r = (float(v) for v in goal[:3])
    ax.plot(x, y, "g*", ms=12, zorder=6, label="goal", gid="goal")
    circle = CirclePatch(
        (x, y), r, fill=False, color="g", ls=":", lw=1.2, label=f"goal radius ({r:.2f} m)"
    )
    circle.set_gid("goal radius")
    ax.add_patch(circle)
    return circle


def robot_circle(xy: tuple[float, float], radius_m: float, **style: Any) -> CirclePatch:
    """The robot's collision circle at ``xy`` (world frame, m), dashed blue, unfilled.

    ``radius_m`` is :func:`hexakit.world.world.robot_radius` of the robot's geometry: the
    circle pymunk collides, holding the body and the feet.
    """
    kw: dict[str, Any] = {"fill": False, "ls": "--", "lw": 1.0, "color": "tab:blue"}
    kw.update(style)
    circle = CirclePatch(xy, radius_m, label=f"robot's collision circle ({radius_m:.3f} m)", **kw)
    circle.set_gid("robot radius")
    return circle


def logged_iwa_params(log: Any) -> IWAParams | None:
    """The IWA parameters a log says its run used, or None when it says nothing.

    Reads ``log.meta["controller"]["params"]`` (a dict of :class:`~hexakit.iwa.IWAParams`
    field names to values, SI units); keys that are not IWA parameters are ignored, and
    the parameters it does not give keep their :class:`~hexakit.iwa.IWAParams` defaults.
    A log without ``meta`` (older logs) or without parameters gives None.
    """
    meta = getattr(log, "meta", None)
    if not isinstance(meta, dict):
        return None
    controller = meta.get("controller", {})
    params = controller.get("params", {}) if isinstance(controller, dict) else {}
    if not isinstance(params, dict):
        return None
    names = {f.name for f in dataclasses.fields(IWAParams)}
    given = {k: v for k, v in params.items() if k in names}
    if not given:
        return None
    return dataclasses.replace(IWAParams(), **given)


def iwa_params_for(log: Any) -> tuple[IWAParams, bool]:
    """The IWA thresholds to draw for a log, and whether they came from the log.

    Those the log carries (:func:`logged_iwa_params`), else ``IWAParams()``'s defaults.
    """
    logged = logged_iwa_params(log)
    return (logged, True) if logged is not None else (IWAParams(), False)


def gait_cycle_s(log: Any) -> float:
    """The gait cycle (s) of a log's run: its scenario's ``[gait] cycle_time_s``, or the
    :class:`~hexakit.world.scenario.GaitOptions` default when the log's text is missing."""
    text = getattr(log, "scenario_text", "")
    if text:
        try:
            return parse_scenario(text, f"log:{log.scenario_name}").gait.cycle_time_s
        except ScenarioError:
            pass
    return GaitOptions().cycle_time_s


def first_avoidance(log: Any) -> tuple[float, str] | None:
    """When the controller state first leaves :data:`FREE_STATE`, and the state it enters.

    Returns ``(t, state)`` (s, the log's time base), or None if the run never walks in
    FORWARD or never leaves it.
    """
    states = np.asarray(log.controller_state)
    free = states == FREE_STATE
    if not free.any():
        return None
    k0 = int(np.argmax(free))
    left = np.flatnonzero(~free[k0:])
    if not len(left):
        return None
    k = k0 + int(left[0])
    return float(log.t[k]), str(states[k])


def readable_window(
    log: Any, cycles_before: float = 2.0, cycles_after: float = 3.0
) -> tuple[float, float]:
    """A window (t0, t1) in s of a few gait cycles around the first avoidance.

    ``cycles_before`` cycles before :func:`first_avoidance` and ``cycles_after`` after it
    (the first cycles of the run when nothing is avoided), shifted to stay inside the
    run; the whole run when it is shorter than the window.
    """
    t = np.asarray(log.t)
    cycle = gait_cycle_s(log)
    width = (cycles_before + cycles_after) * cycle
    event = first_avoidance(log)
    t0 = (event[0] - cycles_before * cycle) if event is not None else float(t[0])
    t0 = min(max(t0, float(t[0])), float(t[-1]) - width)
    t0 = max(t0, float(t[0]))
    return t0, min(t0 + width, float(t[-1]))


def body_outline_world(geometry: HexapodGeometry, pose: FloatArray) -> FloatArray:
    """The body plate's outline in the world, ``(k, 2)``, for a pose (x, y, ..., yaw)."""
    return to_world(np.array(geometry.outline), (pose[0], pose[1], pose[5]))


def draw_robot_top(
    ax: Axes,
    geometry: HexapodGeometry,
    pose: FloatArray,
    feet_world: FloatArray,
    stance: NDArray[np.bool_] | None = None,
) -> list[object]:
    """Top view of the robot: body plate, a line from each coxa to its foot, the feet."""
    artists: list[object] = []
    outline = body_outline_world(geometry, pose)
    artists += ax.fill(outline[:, 0], outline[:, 1], color="tab:blue", alpha=0.5, zorder=4)
    mounts = to_world(geometry.mount_array[:, :2], (pose[0], pose[1], pose[5]))
    for i in range(6):
        artists += ax.plot(
            [mounts[i, 0], feet_world[i, 0]],
            [mounts[i, 1], feet_world[i, 1]],
            color="k",
            lw=1,
            zorder=5,
        )
    down = np.ones(6, bool) if stance is None else stance
    artists.append(
        ax.scatter(
            feet_world[:, 0],
            feet_world[:, 1],
            s=12,
            zorder=6,
            c=["k" if d else "w" for d in down],
            edgecolors="k",
        )
    )
    return artists


def sensor_rays(
    mounts: tuple[SensorMount, ...], pose: FloatArray, readings: FloatArray
) -> FloatArray:
    """Segments ``(n, 2, 2)`` from each sensor to its reading along the beam's centre, seen
    from above (a tilted beam's reading d reaches d·cos(tilt) across the ground)."""
    out = np.empty((len(mounts), 2, 2))
    for k, (m, d) in enumerate(zip(mounts, readings, strict=True)):
        sx, sy = to_world_xy(m.x, m.y, (pose[0], pose[1], pose[5]))
        a = pose[5] + m.yaw
        h = d * math.cos(m.tilt) if m.tilt else d
        out[k] = [[sx, sy], [sx + h * math.cos(a), sy + h * math.sin(a)]]
    return out


def draw_prisms(ax: Any, obstacles: tuple[Obstacle, ...]) -> list[Poly3DCollection]:
    """Obstacles as extruded prisms on a 3D axes (the 2.5D world), each from its bottom
    ``z_min`` to its top ``height`` (m): a table top floats over the ground. Obstacles
    that start above the ground are drawn lighter, so the room under them shows.
    Returns the prisms."""
    out = []
    for ob in obstacles:
        base = ob.outline() if not hasattr(ob, "radius") else ob.outline(24)  # type: ignore[call-arg]
        z0, h = ob.z_min, ob.height
        bottom = [(x, y, z0) for x, y in base]
        top = [(x, y, h) for x, y in base]
        faces = [top, bottom]
        for i in range(len(base)):
            j = (i + 1) % len(base)
            faces.append([bottom[i], bottom[j], top[j], top[i]])
        face, alpha = ("0.75", 0.9) if z0 == 0.0 else ("0.88", 0.75)
        prism = Poly3DCollection(faces, facecolor=face, edgecolor="0.4", lw=0.3, alpha=alpha)
        ax.add_collection3d(prism)
        out.append(prism)
    return out


def terrain_grid(
    terrain: Terrain, window: tuple[float, float, float, float], n: int = 41
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The terrain sampled on an ``n`` × ``n`` grid over ``window`` (x0, x1, y0, y1), m:
    (X, Y, Z), each ``(n, n)``, world frame, metres."""
    x0, x1, y0, y1 = window
    X, Y = np.meshgrid(np.linspace(x0, x1, n), np.linspace(y0, y1, n))
    return X, Y, np.asarray(terrain.height_at(X, Y), dtype=np.float64)


def draw_terrain_3d(
    ax: Any, terrain: Terrain, window: tuple[float, float, float, float], n: int = 41
) -> list[Any]:
    """The ground as a shaded surface over ``window`` (x0, x1, y0, y1, m) of a 3D axes;
    nothing for flat ground (the axes' floor is the ground). Returns the artists."""
    if isinstance(terrain, FlatGround):
        return []
    X, Y, Z = terrain_grid(terrain, window, n)
    surface = ax.plot_surface(
        X,
        Y,
        Z,
        cmap=TERRAIN_CMAP,
        vmin=min(float(Z.min()), 0.0),
        vmax=max(float(Z.max()), 0.01),
        edgecolor="none",
        linewidth=0,
        antialiased=False,
        alpha=0.5,
        gid="terrain",
    )
    return [surface]


def draw_terrain_2d(
    ax: Axes, terrain: Terrain, window: tuple[float, float, float, float], n: int = 200
) -> Any:
    """The ground's height as a shaded map under a top view (``window``: x0, x1, y0, y1,
    m), with a colour bar in metres; None for flat ground. Returns the image."""
    if isinstance(terrain, FlatGround):
        return None
    _, _, Z = terrain_grid(terrain, window, n)
    image = ax.imshow(
        Z,
        origin="lower",
        extent=window,
        cmap=TERRAIN_CMAP,
        interpolation="bilinear",
        alpha=0.6,
        zorder=0,
        aspect="auto",
        gid="terrain",
    )
    ax.figure.colorbar(image, ax=ax, shrink=0.7, label="ground height [m]")
    return image


def sensor_rays_3d(
    mounts: tuple[SensorMount, ...],
    pose: FloatArray,
    readings: FloatArray,
    standing_height_m: float,
) -> FloatArray:
    """Segments ``(n, 2, 3)`` (world frame, m) from each sensor along its beam's centre to
    its reading, at the beam's height and tilt (:func:`~hexakit.world.sensors.beam_rays`).

    ``pose`` is the log's (x, y, z, roll, pitch, yaw); the beams start at
    z − ``standing_height_m`` + each mount's height, turned by the roll and pitch.
    """
    x, y, z, roll, pitch, yaw = (float(v) for v in pose[:6])
    rays = beam_rays(mounts, (x, y, yaw), z - standing_height_m, roll, pitch, centre_only=True)
    d = np.asarray(readings, dtype=np.float64)
    u = np.column_stack(
        [
            np.cos(rays.tilt) * np.cos(rays.bearing),
            np.cos(rays.tilt) * np.sin(rays.bearing),
            -np.sin(rays.tilt),
        ]
    )
    return np.stack([rays.start, rays.start + d[:, None] * u], axis=1)


def obstacles_near(
    obstacles: tuple[Obstacle, ...], xy: tuple[float, float], half_width_m: float
) -> tuple[Obstacle, ...]:
    """The obstacles whose centre is within ``half_width_m`` of ``xy`` along x and y (m).

    3D axes do not clip: a view of a window draws only these.
    """
    return tuple(
        o
        for o in obstacles
        if abs(o.centre[0] - xy[0]) < half_width_m and abs(o.centre[1] - xy[1]) < half_width_m
    )
