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
