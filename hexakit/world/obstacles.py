"""Obstacles: boxes, circles and convex polygons extruded over a z-range (the 2.5D part).

Plain geometry, no pymunk: the world turns these into static pymunk shapes, the plots
draw them, the scenario loader checks them. Coordinates are metres in the world frame
(z up): every obstacle spans ``z_min`` ≤ z ≤ ``height`` above the ground, its outline the
same at every height. ``z_min = 0`` (the default) stands on the ground; ``z_min > 0`` is a
table top or a beam the robot may pass under. :func:`overlaps_band` says whether an
obstacle's z-range meets a band of heights (a sensor's beam, the body box).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Box:
    """A box centred at (x, y), ``width`` along its own x, ``depth`` along its own y,
    turned by ``yaw`` (rad, counter-clockwise), from ``z_min`` up to ``height``. Metres."""

    x: float
    y: float
    width: float
    depth: float
    yaw: float
    height: float
    z_min: float = 0.0

    def outline(self) -> FloatArray:
        """Corners ``(4, 2)``, counter-clockwise, metres."""
        hw, hd = 0.5 * self.width, 0.5 * self.depth
        local = np.array([[hw, -hd], [hw, hd], [-hw, hd], [-hw, -hd]])
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.asarray(local @ np.array([[c, s], [-s, c]]) + [self.x, self.y])

    @property
    def centre(self) -> tuple[float, float]:
        """(x, y) of the centre, metres."""
        return (self.x, self.y)


@dataclass(frozen=True)
class Circle:
    """A cylinder of ``radius`` centred at (x, y), from ``z_min`` up to ``height``. Metres."""

    x: float
    y: float
    radius: float
    height: float
    z_min: float = 0.0

    def outline(self, n: int = 48) -> FloatArray:
        """A polygon ``(n, 2)`` tracing the circle, counter-clockwise (for drawing)."""
        a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        return np.stack([self.x + self.radius * np.cos(a), self.y + self.radius * np.sin(a)], -1)

    @property
    def centre(self) -> tuple[float, float]:
        """(x, y) of the centre, metres."""
        return (self.x, self.y)


@dataclass(frozen=True)
class Polygon:
    """A convex prism: ``points`` (x, y) in either winding, from ``z_min`` up to ``height``."""

    points: tuple[tuple[float, float], ...]
    height: float
    z_min: float = 0.0

    def outline(self) -> FloatArray:
        """Vertices ``(k, 2)``, counter-clockwise, metres."""
        p = np.array(self.points, dtype=np.float64)
        return p if signed_area(p) > 0 else p[::-1].copy()

    @property
    def centre(self) -> tuple[float, float]:
        """The centroid (x, y), metres."""
        p = self.outline()
        x, y = p[:, 0], p[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        cross = x * yn - xn * y
        a = cross.sum() / 2.0
        return (
            float(((x + xn) * cross).sum() / (6 * a)),
            float(((y + yn) * cross).sum() / (6 * a)),
        )


Obstacle = Box | Circle | Polygon


def overlaps_band(obstacle: Obstacle, z_low: float, z_high: float) -> bool:
    """True when the obstacle's z-range [z_min, height] meets the band [z_low, z_high] (m)."""
    return obstacle.z_min <= z_high and obstacle.height >= z_low


def signed_area(points: FloatArray) -> float:
    """Shoelace area of a polygon ``(k, 2)``: positive when counter-clockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def is_convex(points: FloatArray) -> bool:
    """True for a strictly convex polygon (every turn the same way, no repeated vertex)."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) < 3:
        return False
    d1 = np.roll(p, -1, axis=0) - p
    d2 = np.roll(d1, -1, axis=0)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    return bool(np.all(cross > 1e-12) or np.all(cross < -1e-12))


def distance_to(obstacle: Obstacle, point: tuple[float, float]) -> float:
    """Signed distance (m) from a point to the obstacle's outline: negative inside."""
    px, py = point
    if isinstance(obstacle, Circle):
        return math.hypot(px - obstacle.x, py - obstacle.y) - obstacle.radius
    poly = obstacle.outline()
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    ap = np.array([px, py]) - a
    t = np.clip(np.sum(ap * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
    d = float(np.min(np.hypot(*(ap - t[:, None] * ab).T)))
    inside = bool(np.all(ab[:, 0] * ap[:, 1] - ab[:, 1] * ap[:, 0] >= 0.0))
    return -d if inside else d


class Prisms:
    """Obstacles as arrays, for vectorised queries of many points and rays at once.

    The world (:class:`~hexakit.world.world.World`) asks these questions every tick: which
    footprints hold a point (the feet, the ground under them), and where a 3D ray first
    meets each prism (the sensors). Everything is numpy over (points × obstacles) pairs,
    pruned by the obstacles' bounding boxes first, so a field of 1000 obstacles costs
    little more than one of ten. Metres, world frame; footprints are closed (a point on an
    outline is inside).

    Parameters
    ----------
    obstacles : sequence of Box, Circle, Polygon
    labels : sequence of int, optional
        What to call each obstacle in answers (default: its position, 0, 1, …).
    """

    CHUNK = 4096
    """Points (or rays) handled per block, so the (points × obstacles) masks stay small."""

    def __init__(self, obstacles: tuple[Obstacle, ...], labels: tuple[int, ...] | None = None):
        self.obstacles = tuple(obstacles)
        k = len(self.obstacles)
        self.labels = np.arange(k) if labels is None else np.array(labels, dtype=np.intp)
        self.z_min = np.array([o.z_min for o in self.obstacles], dtype=np.float64)
        self.top = np.array([o.height for o in self.obstacles], dtype=np.float64)
        self.is_circle = np.array([isinstance(o, Circle) for o in self.obstacles], dtype=bool)
        self.circle = np.array(
            [(o.x, o.y, o.radius) if isinstance(o, Circle) else (0.0, 0.0, 0.0) for o in obstacles],
            dtype=np.float64,
        ).reshape(k, 3)
        outlines = [np.zeros((1, 2)) if isinstance(o, Circle) else o.outline() for o in obstacles]
        v = max((len(p) for p in outlines), default=1)
        # Vertices padded by repeating the last one: the padding edges have zero length and
        # never exclude a point.
        self.verts = np.array(
            [np.vstack([p, np.repeat(p[-1:], v - len(p), axis=0)]) for p in outlines]
        ).reshape(k, v, 2)
        self.edges = np.roll(self.verts, -1, axis=1) - self.verts
        lo = np.where(
            self.is_circle[:, None], self.circle[:, :2] - self.circle[:, 2:], self.verts.min(1)
        )
        hi = np.where(
            self.is_circle[:, None], self.circle[:, :2] + self.circle[:, 2:], self.verts.max(1)
        )
        self.bbox = np.concatenate([lo, hi], axis=1).reshape(k, 4)  # x_lo, y_lo, x_hi, y_hi

    def __len__(self) -> int:
        return len(self.obstacles)

    def containing(self, x: FloatArray, y: FloatArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The pairs (point, obstacle) with the point inside the obstacle's footprint.

        ``x`` and ``y`` are flat ``(n,)`` arrays (m, world frame); returns two index arrays
        of equal length: positions into ``x`` and into the obstacles (not labels).
        """
        pts_out, obs_out = [], []
        for s in range(0, len(x), self.CHUNK):
            px, py = x[s : s + self.CHUNK, None], y[s : s + self.CHUNK, None]
            b = self.bbox
            near = (px >= b[:, 0]) & (px <= b[:, 2]) & (py >= b[:, 1]) & (py <= b[:, 3])
            p, o = np.nonzero(near)
            qx, qy = px[p, 0], py[p, 0]
            circ = self.is_circle[o]
            c = self.circle[o]
            in_circle = np.hypot(qx - c[:, 0], qy - c[:, 1]) <= c[:, 2]
            a, e = self.verts[o], self.edges[o]
            cross = e[..., 0] * (qy[:, None] - a[..., 1]) - e[..., 1] * (qx[:, None] - a[..., 0])
            in_poly = np.all(cross >= 0.0, axis=1)
            keep = np.where(circ, in_circle, in_poly)
            pts_out.append(p[keep] + s)
            obs_out.append(o[keep])
        if not pts_out:
            return np.zeros(0, np.intp), np.zeros(0, np.intp)
        return np.concatenate(pts_out), np.concatenate(obs_out)

    def ray_spans(
        self, origin: FloatArray, direction: FloatArray, length: FloatArray
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray]:
        """Where horizontal rays cross the footprints: pairs (ray, obstacle, t_in, t_out).

        Ray r is origin[r] + t·direction[r] for 0 ≤ t ≤ length[r]: ``origin`` ``(n, 2)`` m,
        ``direction`` ``(n, 2)`` unit vectors, ``length`` ``(n,)`` m. For each footprint a
        ray crosses, t_in ≤ t_out are where it enters and leaves (t_in < 0 when the ray
        starts inside), clipped to nothing: only pairs with t_out ≥ 0 and t_in ≤ length.
        Polygons by Cyrus–Beck clipping against each edge, circles by the quadratic.
        """
        out: list[tuple[Any, Any, Any, Any]] = []
        for s in range(0, len(origin), self.CHUNK):
            sl = slice(s, s + self.CHUNK)
            o, d, L = origin[sl], direction[sl], length[sl]
            end = o + d * L[:, None]
            lo, hi = np.minimum(o, end), np.maximum(o, end)
            b = self.bbox
            near = (
                (lo[:, None, 0] <= b[:, 2])
                & (hi[:, None, 0] >= b[:, 0])
                & (lo[:, None, 1] <= b[:, 3])
                & (hi[:, None, 1] >= b[:, 1])
            )
            r, k = np.nonzero(near)
            ro, rd = o[r], d[r]
            # circles: |ro + t·rd − c|² = R²
            c = self.circle[k]
            oc = ro - c[:, :2]
            half_b = np.sum(oc * rd, axis=1)
            disc = half_b**2 - (np.sum(oc * oc, axis=1) - c[:, 2] ** 2)
            root = np.sqrt(np.maximum(disc, 0.0))
            c_in = np.where(disc >= 0, -half_b - root, np.inf)
            c_out = np.where(disc >= 0, -half_b + root, -np.inf)
            # polygons: outward normal n of each edge (counter-clockwise outlines); inside
            # where n·(p − a) ≤ 0, i.e. t·(n·d) ≤ n·(a − o).
            a, e = self.verts[k], self.edges[k]
            n = np.stack([e[..., 1], -e[..., 0]], axis=-1)
            num = np.sum(n * (a - ro[:, None, :]), axis=-1)
            den = np.sum(n * rd[:, None, :], axis=-1)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = num / den
            entering = den < 0
            leaving = den > 0
            p_in = np.max(np.where(entering, ratio, -np.inf), axis=1)
            p_out = np.min(np.where(leaving, ratio, np.inf), axis=1)
            parallel_out = np.any((den == 0) & (num < 0), axis=1)
            p_in = np.where(parallel_out, np.inf, p_in)
            circ = self.is_circle[k]
            t_in = np.where(circ, c_in, p_in)
            t_out = np.where(circ, c_out, p_out)
            keep = (t_in <= t_out) & (t_out >= 0.0) & (t_in <= L[r])
            out.append((r[keep] + s, k[keep], t_in[keep], t_out[keep]))
        if not out:
            empty = np.zeros(0)
            return np.zeros(0, np.intp), np.zeros(0, np.intp), empty, empty
        return (
            np.concatenate([q[0] for q in out]),
            np.concatenate([q[1] for q in out]),
            np.concatenate([q[2] for q in out]),
            np.concatenate([q[3] for q in out]),
        )
