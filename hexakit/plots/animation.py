"""An animation of a run: the top view (or 3D) with the robot, its sensor rays coloured by
distance, the trajectory so far, and the IWA's state and the time.

Written as GIF with Pillow (which matplotlib brings), or MP4 when ffmpeg is installed
and the file name ends in ``.mp4``. One frame every ``1 / fps`` s of *simulated* time
divided by ``speedup``: a 60 s run at fps 10 and speedup 5 has 121 frames.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import animation, colormaps
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from hexakit.errors import InputError
from hexakit.files import output_file
from hexakit.geometry import HexapodGeometry, phantomx
from hexakit.kinematics.body import robot_points
from hexakit.planar import to_world
from hexakit.plots.common import (
    body_outline_world,
    draw_arena,
    draw_goal,
    draw_obstacles,
    draw_prisms,
    draw_terrain_2d,
    draw_terrain_3d,
    obstacles_near,
    robot_circle,
    save,
    sensor_mounts,
    sensor_rays,
    sensor_rays_3d,
)
from hexakit.sim import SimLog
from hexakit.world import Arena, Scenario, robot_radius


def frame_indices(log: SimLog, fps: float, speedup: float) -> np.ndarray:
    """The log rows drawn: one every ``speedup / fps`` simulated seconds, and the last."""
    if not (fps > 0 and speedup > 0):
        raise InputError(f"animate: fps and speedup must be positive, got {fps} and {speedup}")
    dt = float(log.t[1] - log.t[0]) if len(log.t) > 1 else 0.01
    step = max(1, round(speedup / fps / dt))
    idx = np.arange(0, len(log.t), step)
    if idx[-1] != len(log.t) - 1:
        idx = np.append(idx, len(log.t) - 1)
    return idx


class AnimationFrames:
    """The figure of an animation and the drawing of its frames.

    The top view draws, once, the obstacles (centres sized by their number), the arena's
    walls, the goal and the radius it is reached within; each frame draws the path so
    far, the body, its legs and feet (black in stance), the robot's collision circle
    (:func:`~hexakit.world.world.robot_radius`), the sensor rays coloured by distance, and
    the time and state in the title. The 3D view draws the 18-joint robot from its joint
    angles in a 2 m window that follows it, with the arena's walls, the goal circle and
    the collision circle on the ground, and labelled axes. World frame, metres.

    Parameters
    ----------
    log : SimLog
    scenario : Scenario
        The scenario ``log`` ran.
    fps, speedup : float
        Frames per second of video, and simulated seconds per video second.
    three_d : bool
        The 3D view instead of the top view.
    geometry : HexapodGeometry, optional
        Default: the PhantomX.
    show_map : bool
        Under the top view, the map a mapping controller built (:attr:`SimLog.maps`): the
        latest snapshot at each frame's time, grey unknown, white free, black occupied,
        with its plan dashed.
    """

    def __init__(
        self,
        log: SimLog,
        scenario: Scenario,
        *,
        fps: float = 10.0,
        speedup: float = 5.0,
        three_d: bool = False,
        geometry: HexapodGeometry | None = None,
        show_map: bool = False,
    ) -> None:
        if show_map and (three_d or not log.maps):
            why = "the 3D view has none" if three_d else "this run's controller built no map"
            raise InputError(f"animate: no map to show ({why}); try --controller navigator")
        self.log, self.scenario, self.three_d = log, scenario, three_d
        self.show_map = show_map
        self._map_t = np.array([m.t_s for m in log.maps])
        self.geometry = geo = geometry if geometry is not None else phantomx()
        self.radius_m = robot_radius(geo)
        self.indices = frame_indices(log, fps, speedup)
        self.mounts = sensor_mounts(scenario, geo)
        self.cmap = colormaps["RdYlGn"]
        self.norm = Normalize(0.0, max(m.range_m for m in self.mounts))
        self.fig = fig = Figure(figsize=(7, 5))
        if three_d:
            self.ax = ax = fig.add_subplot(projection="3d")
            ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
        else:
            self.ax = ax = fig.add_subplot()
            draw_obstacles(ax, scenario.obstacles)
            draw_arena(ax, scenario.arena)
            draw_goal(ax, scenario.goal)
            ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]")
            pad = self.radius_m + 0.25
            corners = np.array([o.centre for o in scenario.obstacles]).reshape(-1, 2)
            xs: list[np.ndarray] = [log.pose[:, 0], np.array([scenario.goal[0]]), corners[:, 0]]
            ys: list[np.ndarray] = [log.pose[:, 1], np.array([scenario.goal[1]]), corners[:, 1]]
            if scenario.arena is not None:
                xs.append(np.array([scenario.arena.x_min, scenario.arena.x_max]))
                ys.append(np.array([scenario.arena.y_min, scenario.arena.y_max]))
            x, y = np.concatenate(xs), np.concatenate(ys)
            ax.set_xlim(x.min() - pad, x.max() + pad)
            ax.set_ylim(y.min() - pad, y.max() + pad)
            # the ground's height shaded under everything (nothing for flat ground)
            draw_terrain_2d(ax, scenario.terrain, (*ax.get_xlim(), *ax.get_ylim()))
        self.title = ax.set_title("")
        self.dynamic: list[Any] = []

    def __len__(self) -> int:
        return len(self.indices)

    def _pose(self, k: int) -> np.ndarray:
        pose: np.ndarray = self.log.pose[k].copy()
        if not np.isfinite(pose[2:5]).all():  # fewer than three feet down: assume level
            pose[2:5] = (self.geometry.standing_height, 0.0, 0.0)
        return pose

    def draw(self, n: int) -> list[Any]:
        """Draw frame ``n`` (row ``indices[n]`` of the log); returns the artists it made."""
        log, geo, ax = self.log, self.geometry, self.ax
        k = int(self.indices[n])
        for artist in self.dynamic:
            artist.remove()
        dynamic = self.dynamic
        dynamic.clear()
        pose = self._pose(k)
        rays = sensor_rays(self.mounts, pose, log.readings[k])
        colour = [self.cmap(self.norm(d)) for d in log.readings[k]]
        if self.three_d:
            self._draw_3d(k, pose, rays, colour)
        else:
            if self.show_map:
                snap = log.maps[max(0, int(np.searchsorted(self._map_t, log.t[k], "right")) - 1)]
                dynamic.append(
                    ax.imshow(
                        np.asarray(snap.probability, dtype=float).T,
                        origin="lower",
                        extent=snap.extent,
                        cmap="gray_r",
                        vmin=0.0,
                        vmax=1.0,
                        interpolation="nearest",
                        zorder=0,
                        alpha=0.8,
                    )
                )
                if len(snap.plan_xy):
                    plan = snap.plan_xy
                    dynamic.extend(ax.plot(plan[:, 0], plan[:, 1], "--", color="tab:purple", lw=1))
            dynamic.extend(ax.plot(log.pose[: k + 1, 0], log.pose[: k + 1, 1], "b-", lw=1))
            outline = body_outline_world(geo, pose)
            dynamic.extend(ax.fill(outline[:, 0], outline[:, 1], color="tab:blue", alpha=0.6))
            mnt = to_world(geo.mount_array[:, :2], (pose[0], pose[1], pose[5]))
            feet = log.feet_world[k]
            for i in range(6):
                dynamic.extend(
                    ax.plot([mnt[i, 0], feet[i, 0]], [mnt[i, 1], feet[i, 1]], "k-", lw=1)
                )
            dynamic.append(
                ax.scatter(
                    feet[:, 0],
                    feet[:, 1],
                    s=10,
                    c=["k" if s_ else "w" for s_ in log.stance[k]],
                    edgecolors="k",
                )
            )
            dynamic.append(ax.add_patch(robot_circle((pose[0], pose[1]), self.radius_m)))
            for seg, col in zip(rays, colour, strict=True):
                dynamic.extend(ax.plot(seg[:, 0], seg[:, 1], color=col, lw=1.5))
        self.title.set_text(
            f"{log.scenario_name}   t = {log.t[k]:5.1f} s   {log.controller_state[k]}"
        )
        return dynamic

    def _draw_3d(self, k: int, pose: np.ndarray, rays: np.ndarray, colour: list[Any]) -> None:
        log, geo, ax, dynamic = self.log, self.geometry, self.ax, self.dynamic
        near = obstacles_near(self.scenario.obstacles, (pose[0], pose[1]), 1.2)
        dynamic.extend(draw_prisms(ax, near))
        terrain = self.scenario.terrain
        window = (pose[0] - 1.0, pose[0] + 1.0, pose[1] - 1.0, pose[1] + 1.0)
        dynamic.extend(draw_terrain_3d(ax, terrain, window))
        pts = robot_points(log.joint_angle[k], geo, pose)
        for leg in pts:
            dynamic.extend(ax.plot(leg[:, 0], leg[:, 1], leg[:, 2], color="tab:blue"))
        ring = pts[[0, 1, 2, 3, 4, 5, 0], 0]
        dynamic.extend(ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="k"))
        beams = sensor_rays_3d(self.mounts, pose, log.readings[k], geo.standing_height)
        for seg, col in zip(beams, colour, strict=True):
            dynamic.extend(ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=col))
        path = log.pose[: k + 1]
        ground = terrain.height_at(path[:, 0], path[:, 1])  # the track drawn on the ground
        dynamic.extend(ax.plot(path[:, 0], path[:, 1], ground, "b-", lw=1))
        # 3D axes do not clip: the ground drawings are cut to the window by hand.
        x0, x1, y0, y1 = pose[0] - 1.0, pose[0] + 1.0, pose[1] - 1.0, pose[1] + 1.0
        a = np.linspace(0.0, 2.0 * math.pi, 49)
        gx, gy, gr = self.scenario.goal
        for cx, cy, r, gid, style in (
            (pose[0], pose[1], self.radius_m, "robot radius", {"color": "tab:blue", "ls": "--"}),
            (gx, gy, gr, "goal radius", {"color": "g", "ls": ":"}),
        ):
            x, y = cx + r * np.cos(a), cy + r * np.sin(a)
            inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
            if inside.any():
                ground = terrain.height_at(x, y)
                x, y = np.where(inside, x, np.nan), np.where(inside, y, np.nan)
                dynamic.extend(ax.plot(x, y, ground, lw=1.2, gid=gid, **style))
        arena = self.scenario.arena
        if arena is not None:
            for seg in _clipped_walls(arena, (x0, x1, y0, y1)):
                for z in (0.0, arena.height):
                    dynamic.extend(
                        ax.plot(seg[:, 0], seg[:, 1], [z, z], color="0.25", lw=2, gid="arena wall")
                    )
        ax.set(xlim=(x0, x1), ylim=(y0, y1), zlim=(0, 0.6))


def _clipped_walls(arena: Arena, window: tuple[float, float, float, float]) -> list[np.ndarray]:
    """The parts ``(2, 2)`` of the arena's four walls inside the window (x0, x1, y0, y1)."""
    x0, x1, y0, y1 = window
    out = []
    for y in (arena.y_min, arena.y_max):  # walls along x
        lo, hi = max(arena.x_min, x0), min(arena.x_max, x1)
        if y0 <= y <= y1 and lo < hi:
            out.append(np.array([[lo, y], [hi, y]]))
    for x in (arena.x_min, arena.x_max):  # walls along y
        lo, hi = max(arena.y_min, y0), min(arena.y_max, y1)
        if x0 <= x <= x1 and lo < hi:
            out.append(np.array([[x, lo], [x, hi]]))
    return out


def animate(
    log: SimLog,
    scenario: Scenario,
    out: str | Path,
    *,
    fps: float = 10.0,
    speedup: float = 5.0,
    three_d: bool = False,
    geometry: HexapodGeometry | None = None,
    still: str | Path | None = None,
    show_map: bool = False,
) -> int:
    """Write the animation of ``log`` to ``out`` (``.gif``, or ``.mp4`` with ffmpeg).

    ``still``, if given, is a PNG path for the middle frame. Returns the number of frames
    written. The frames are those of :class:`AnimationFrames`.
    """
    path = output_file(out, "animate OUT")  # a link is written through to its target
    if path.suffix.lower() not in (".gif", ".mp4"):
        raise InputError(f"animate: the output must end in .gif or .mp4, got {path.name!r}")
    if path.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError("animate: .mp4 needs ffmpeg on the PATH; write a .gif instead")
    frames = AnimationFrames(
        log,
        scenario,
        fps=fps,
        speedup=speedup,
        three_d=three_d,
        geometry=geometry if geometry is not None else log.geometry,
        show_map=show_map,
    )
    anim = animation.FuncAnimation(frames.fig, frames.draw, frames=len(frames), blit=False)
    writer: animation.AbstractMovieWriter
    if path.suffix.lower() == ".gif":
        writer = animation.PillowWriter(fps=max(1, round(fps)))
    else:
        writer = animation.FFMpegWriter(fps=max(1, round(fps)))
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    try:
        anim.save(str(tmp), writer=writer, dpi=80)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    if still is not None:
        frames.draw(len(frames) // 2)
        save(frames.fig, still)
    return len(frames)
