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

from hexakit.planar import to_world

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
        return to_world(local, (self.x, self.y, self.yaw))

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


class BoxGrid:
    """A uniform grid of square cells over axis-aligned boxes (a bucket hash): which boxes
    hold a point, or meet a query box, without testing every box.

    Every box is listed in each cell it overlaps, once, when the grid is built. A question
    about a point tests only the boxes listed in the point's cell; about a query box (a
    ray's, a group of points'), only those listed in the cells it covers. The answers are
    exact (closed boxes: a point on an edge is inside); only the work depends on the grid,
    so a question costs the same in a field of 10 boxes as in one of 1000 at the same
    density near it (the same answers as testing every box, tested against such a
    reference in ``tests/world/oracles.py``).

    A coordinate's column is ``trunc(clip(x·(1/cell) + (1 − x0/cell), 0, n + 1))``, a
    non-decreasing function of x (every step is rounded the same way), so a point inside a
    box always falls in one of the cells the box is listed in (the grid is built with the
    very same function). Coordinates well beyond the boxes, and NaN, fall in columns 0
    and n + 1 (rows likewise), a border that lists no box (but for rounding at the edge).

    Parameters
    ----------
    bbox : (k, 4) ndarray, m
        (x_lo, y_lo, x_hi, y_hi) of each box, world frame.
    cell_m : float, optional, m
        The cells' side. Default: the larger of a typical box's size (the median of the
        boxes' larger sides) and the side that makes as many cells as boxes over the
        boxes' extent, so that a cell lists a few boxes whatever their number.
    """

    SMALL = 64
    """Up to this many points are looked up one by one in Python (each a few operations
    on floats), beyond it with numpy over all points (a fixed cost of some twenty array
    operations, which the loop beats for the 6 to 50 points of a control tick)."""

    def __init__(self, bbox: FloatArray, cell_m: float | None = None) -> None:
        bbox = np.asarray(bbox, dtype=np.float64).reshape(-1, 4)
        self.bbox = bbox
        k = len(bbox)
        self.count = k
        """The number of boxes."""
        self.x0 = float(bbox[:, 0].min()) if k else 0.0
        self.y0 = float(bbox[:, 1].min()) if k else 0.0
        self.x1 = float(bbox[:, 2].max()) if k else -1.0
        self.y1 = float(bbox[:, 3].max()) if k else -1.0
        """The boxes' extent (m): every box lies in [x0, x1] × [y0, y1]."""
        width, depth = max(self.x1 - self.x0, 0.0), max(self.y1 - self.y0, 0.0)
        if cell_m is None:
            sides = np.maximum(bbox[:, 2] - bbox[:, 0], bbox[:, 3] - bbox[:, 1])
            typical = float(np.median(sides)) if k else 1.0
            cell_m = max(typical, math.sqrt(width * depth / max(k, 1)), width / 1024, depth / 1024)
        if not (math.isfinite(cell_m) and cell_m > 0.0):
            cell_m = max(width, depth, 1.0)
        self.cell_m = float(cell_m)
        self.inv_cell = 1.0 / self.cell_m
        self.off_x = 1.0 - self.x0 * self.inv_cell
        self.off_y = 1.0 - self.y0 * self.inv_cell
        # Interior columns 1 … nx and rows 1 … ny: where the extent's far corner falls.
        self.nx = int(self.x1 * self.inv_cell + self.off_x) if k else 0
        self.ny = int(self.y1 * self.inv_cell + self.off_y) if k else 0
        self.columns = self.nx + 2  # with the border
        self.rows = self.ny + 2
        cx0, cx1 = self.column(bbox[:, 0]), self.column(bbox[:, 2])
        cy0, cy1 = self.row(bbox[:, 1]), self.row(bbox[:, 3])
        cells: list[list[int]] = [[] for _ in range(self.columns * self.rows)]
        for i, (a, b, c, d) in enumerate(
            zip(cx0.tolist(), cx1.tolist(), cy0.tolist(), cy1.tolist(), strict=True)
        ):
            for row in range(c, d + 1):
                for col in range(a, b + 1):
                    cells[row * self.columns + col].append(i)
        rows = [(float(a), float(b), float(c), float(d)) for a, b, c, d in bbox.tolist()]
        self.cells: list[tuple[tuple[int, float, float, float, float], ...]] = [
            tuple((i, *rows[i]) for i in boxes) for boxes in cells
        ]
        """Per cell (row · columns + column): its boxes as (index, x_lo, y_lo, x_hi, y_hi),
        in index order."""
        sizes = np.array([len(c) for c in cells], dtype=np.intp)
        self.starts = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
        """The same lists as flat arrays: cell c lists ``items[starts[c] : starts[c + 1]]``."""
        self.items = np.array([i for c in cells for i in c], dtype=np.intp)

    def column(self, x: FloatArray) -> NDArray[np.intp]:
        """The grid column of world x ``(n,)`` (m): 0 … nx + 1 (0, nx + 1: the border)."""
        u = np.fmin(np.fmax(x * self.inv_cell + self.off_x, 0.0), self.nx + 1.0)
        return u.astype(np.intp)

    def row(self, y: FloatArray) -> NDArray[np.intp]:
        """The grid row of world y ``(n,)`` (m): 0 … ny + 1 (0, ny + 1: the border)."""
        u = np.fmin(np.fmax(y * self.inv_cell + self.off_y, 0.0), self.ny + 1.0)
        return u.astype(np.intp)

    def holding(self, x: FloatArray, y: FloatArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The pairs (point, box) with the point in the box (closed), for points ``x``,
        ``y`` ``(n,)`` (m, world frame); sorted by point, then box: the boxes that hold
        each point, of those listed in its cell."""
        if len(x) <= self.SMALL:
            return self._holding_loop(x, y)
        return self._holding_array(x, y)

    def _holding_loop(
        self, x: FloatArray, y: FloatArray
    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """:meth:`holding` one point at a time (Python floats: the same IEEE operations)."""
        pts: list[int] = []
        boxes: list[int] = []
        x0, y0, x1, y1 = self.x0, self.y0, self.x1, self.y1
        inv, ox, oy, columns, cells = (
            self.inv_cell,
            self.off_x,
            self.off_y,
            self.columns,
            self.cells,
        )
        for i, (px, py) in enumerate(zip(x.tolist(), y.tolist(), strict=True)):
            if not (x0 <= px <= x1 and y0 <= py <= y1):  # beyond every box (or NaN)
                continue
            for j, bx0, by0, bx1, by1 in cells[int(py * inv + oy) * columns + int(px * inv + ox)]:
                if bx0 <= px <= bx1 and by0 <= py <= by1:
                    pts.append(i)
                    boxes.append(j)
        if not pts:  # (the usual answer: np.empty is cheaper than np.array of a list)
            return np.empty(0, np.intp), np.empty(0, np.intp)
        return np.array(pts, dtype=np.intp), np.array(boxes, dtype=np.intp)

    def _holding_array(
        self, x: FloatArray, y: FloatArray
    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """:meth:`holding` with numpy over all points (for many points)."""
        cells = self.row(y) * self.columns + self.column(x)
        start = self.starts[cells]
        count = self.starts[cells + 1] - start
        total = int(count.sum())
        if total == 0:
            return np.zeros(0, np.intp), np.zeros(0, np.intp)
        first = np.cumsum(count) - count  # where each point's run begins in the pairs
        p = np.repeat(np.arange(len(x)), count)
        o = self.items[np.arange(total) + np.repeat(start - first, count)]
        b = self.bbox[o]
        qx, qy = x[p], y[p]
        keep = (qx >= b[:, 0]) & (qx <= b[:, 2]) & (qy >= b[:, 1]) & (qy <= b[:, 3])
        return p[keep], o[keep]

    def meeting(self, lo: tuple[float, float], hi: tuple[float, float]) -> NDArray[np.intp]:
        """The boxes (sorted indices) that meet the query box [lo, hi] (closed; (x, y) of
        its lower and upper corners, m, world frame)."""
        qx0, qy0 = lo
        qx1, qy1 = hi
        if not (qx0 <= self.x1 and qx1 >= self.x0 and qy0 <= self.y1 and qy1 >= self.y0):
            return np.zeros(0, np.intp)  # beyond every box (or NaN)
        # The columns and rows of the corners, as :meth:`column` and :meth:`row` give them.
        inv, last_x, last_y = self.inv_cell, self.nx + 1.0, self.ny + 1.0
        c0 = int(min(max(qx0 * inv + self.off_x, 0.0), last_x))
        c1 = int(min(max(qx1 * inv + self.off_x, 0.0), last_x))
        r0 = int(min(max(qy0 * inv + self.off_y, 0.0), last_y))
        r1 = int(min(max(qy1 * inv + self.off_y, 0.0), last_y))
        if (c1 - c0 + 1) * (r1 - r0 + 1) > self.count:  # a big query: test every box
            return _boxes_meeting(self.bbox, lo, hi)
        found: set[int] = set()
        cells, columns = self.cells, self.columns
        for row in range(r0, r1 + 1):
            for cell in cells[row * columns + c0 : row * columns + c1 + 1]:
                for j, bx0, by0, bx1, by1 in cell:
                    if bx0 <= qx1 and bx1 >= qx0 and by0 <= qy1 and by1 >= qy0:
                        found.add(j)
        return np.array(sorted(found), dtype=np.intp)


def _boxes_meeting(
    bbox: FloatArray, lo: tuple[float, float], hi: tuple[float, float]
) -> NDArray[np.intp]:
    """The boxes (sorted indices into ``bbox`` ``(k, 4)``) that meet the query box
    [lo, hi] (closed), by testing every box: :meth:`BoxGrid.meeting` of a query box
    covering more cells than there are boxes."""
    meet = (
        (bbox[:, 0] <= hi[0])
        & (bbox[:, 2] >= lo[0])
        & (bbox[:, 1] <= hi[1])
        & (bbox[:, 3] >= lo[1])
    )
    return np.flatnonzero(meet).astype(np.intp)


class Prisms:
    """Obstacles as arrays, for vectorised queries of many points and rays at once.

    The world (:class:`~hexakit.world.world.World`) asks these questions every tick: which
    footprints hold a point (the feet, the ground under them), and where a horizontal ray
    crosses each footprint (the sensors). A :class:`BoxGrid` of the footprints' bounding
    boxes, built once, picks the few obstacles near a point or a ray; only those are
    tested exactly, numpy over the (point × obstacle) pairs. So a field of 1000 obstacles
    costs no more than one of ten, at the same density around the robot. Metres, world
    frame; footprints are closed (a point on an outline is inside).

    The tests prove the indexed answers equal to those of testing every obstacle's
    bounding box (the definition: ``tests/world/oracles.py``).

    Parameters
    ----------
    obstacles : sequence of Box, Circle, Polygon
    labels : sequence of int, optional
        What to call each obstacle in answers (default: its position, 0, 1, …).
    """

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
        # Outward normal of each edge (counter-clockwise outlines), for the rays.
        self.normals = np.stack([self.edges[..., 1], -self.edges[..., 0]], axis=-1)
        # The same as rows ``(v, k)``, one per vertex (edge), x and y apart: what the
        # queries gather.
        self.vertex_x, self.vertex_y = (self.verts[..., i].T.copy() for i in (0, 1))
        self.normal_x, self.normal_y = (self.normals[..., i].T.copy() for i in (0, 1))
        self.edge_x, self.edge_y = (self.edges[..., i].T.copy() for i in (0, 1))
        self.radius_sq = self.circle[:, 2] ** 2
        """The circles' radii squared (m²)."""
        lo = np.where(
            self.is_circle[:, None], self.circle[:, :2] - self.circle[:, 2:], self.verts.min(1)
        )
        hi = np.where(
            self.is_circle[:, None], self.circle[:, :2] + self.circle[:, 2:], self.verts.max(1)
        )
        self.bbox = np.concatenate([lo, hi], axis=1).reshape(k, 4)  # x_lo, y_lo, x_hi, y_hi
        self.grid = BoxGrid(self.bbox)
        """The bounding boxes' grid: which obstacles are near a point or a ray."""

    def __len__(self) -> int:
        return len(self.obstacles)

    # ------------------------------------------------------------------ points
    def containing(self, x: FloatArray, y: FloatArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The pairs (point, obstacle) with the point inside the obstacle's footprint.

        ``x`` and ``y`` are flat ``(n,)`` float arrays (m, world frame); returns two index
        arrays of equal length, sorted by point then obstacle: positions into ``x`` and
        into the obstacles (not labels). Only the obstacles whose bounding box holds the
        point (found by the grid) are tested: the answer is that of testing every one.
        """
        p, o = self.grid.holding(x, y)
        if len(p) == 0:
            return p, o
        return self._holding(p, o, x[p], y[p])

    def _holding(
        self, p: NDArray[np.intp], o: NDArray[np.intp], qx: FloatArray, qy: FloatArray
    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The pairs (p, o), whose point (qx, qy) (m) is in the footprint's bounding box,
        that are in the footprint: within the circle (distance ≤ radius), or on the inner
        side of every edge of the polygon (cross product ≥ 0, counter-clockwise)."""
        circ = self.is_circle.take(o)
        circles = int(np.count_nonzero(circ))
        if circles:
            cx, cy, radius = (self.circle[:, i].take(o) for i in (0, 1, 2))
            keep = in_circle = np.hypot(qx - cx, qy - cy) <= radius
        if circles < len(o) or not circles:  # (edges as rows (v, pairs), as for the rays)
            ex, ey = self.edge_x.take(o, axis=1), self.edge_y.take(o, axis=1)
            cross = ex * (qy - self.vertex_y.take(o, axis=1)) - ey * (
                qx - self.vertex_x.take(o, axis=1)
            )
            keep = in_poly = (cross >= 0.0).all(axis=0)
            if circles:
                keep = np.where(circ, in_circle, in_poly)
        return p[keep], o[keep]

    # -------------------------------------------------------------------- rays
    def ray_spans(
        self, origin: FloatArray, direction: FloatArray, length: FloatArray
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray]:
        """Where horizontal rays cross the footprints: pairs (ray, obstacle, t_in, t_out).

        Ray r is origin[r] + t·direction[r] for 0 ≤ t ≤ length[r]: ``origin`` ``(n, 2)`` m,
        ``direction`` ``(n, 2)`` unit vectors, ``length`` ``(n,)`` m, world frame. For each
        footprint a ray crosses, t_in ≤ t_out are where it enters and leaves (t_in < 0 when
        the ray starts inside), clipped to nothing: only pairs with t_out ≥ 0 and
        t_in ≤ length. Sorted by ray, then obstacle.

        The rays of one reading start near the robot and are short, so the grid first
        picks the obstacles that meet the box around all of them, and only those are
        tested against each ray: the answer is that of testing every one.
        """
        end = origin + direction * length[:, None]
        lo, hi = np.minimum(origin, end), np.maximum(origin, end)
        if len(lo) == 0:
            return self._spans(
                np.zeros(0, np.intp), np.zeros(0, np.intp), origin, direction, length
            )
        fmin, fmax = np.fmin.reduce, np.fmax.reduce  # (they leave a NaN ray aside)
        x_lo, y_lo = float(fmin(lo[:, 0])), float(fmin(lo[:, 1]))
        x_hi, y_hi = float(fmax(hi[:, 0])), float(fmax(hi[:, 1]))
        near = self.grid.meeting((x_lo, y_lo), (x_hi, y_hi))
        b = self.bbox.take(near, axis=0)
        meet = (
            (lo[:, None, 0] <= b[:, 2])
            & (hi[:, None, 0] >= b[:, 0])
            & (lo[:, None, 1] <= b[:, 3])
            & (hi[:, None, 1] >= b[:, 1])
        )
        r, j = np.nonzero(meet)
        return self._spans(r, near.take(j), origin, direction, length)

    def _spans(
        self,
        r: NDArray[np.intp],
        k: NDArray[np.intp],
        o: FloatArray,
        d: FloatArray,
        L: FloatArray,
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray]:
        """The pairs (ray r, obstacle k), whose bounding boxes meet, that really cross:
        polygons by Cyrus–Beck clipping against each edge, circles by the quadratic;
        returns (r, k, t_in, t_out) of those kept (``o``, ``d``, ``L``: see :meth:`ray_spans`).

        (Written for the few dozen pairs of a reading: gathers by ``take``, the edges as
        rows ``(v, pairs)`` so that a reduction over them is one pass down the rows.)"""
        ox, oy = o[:, 0].take(r), o[:, 1].take(r)
        dx, dy = d[:, 0].take(r), d[:, 1].take(r)
        circ = self.is_circle.take(k)
        circles = int(np.count_nonzero(circ))
        if circles:  # circles: |o + t·d − c|² = R²
            ocx, ocy = ox - self.circle[:, 0].take(k), oy - self.circle[:, 1].take(k)
            half_b = ocx * dx + ocy * dy
            disc = half_b**2 - ((ocx * ocx + ocy * ocy) - self.radius_sq.take(k))
            root = np.sqrt(np.maximum(disc, 0.0))
            real, minus_b = disc >= 0, -half_b
            c_in = np.where(real, minus_b - root, np.inf)
            c_out = np.where(real, minus_b + root, -np.inf)
            t_in, t_out = c_in, c_out
        if circles < len(k) or not circles:  # (no pair at all: empty arrays, this way)
            # polygons: outward normal n of each edge; inside where n·(p − a) ≤ 0, i.e.
            # t·(n·d) ≤ n·(a − o).
            nx, ny = self.normal_x.take(k, axis=1), self.normal_y.take(k, axis=1)
            num = nx * (self.vertex_x.take(k, axis=1) - ox) + ny * (
                self.vertex_y.take(k, axis=1) - oy
            )
            den = nx * dx + ny * dy
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                ratio = num / den  # ±inf, NaN where den is 0 or tiny: masked below
            p_in = np.where(den < 0, ratio, -np.inf).max(axis=0)  # the edges it enters by
            p_out = np.where(den > 0, ratio, np.inf).min(axis=0)  # those it leaves by
            parallel_out = ((den == 0) & (num < 0)).any(axis=0)
            p_in = np.where(parallel_out, np.inf, p_in)
            if circles:
                t_in = np.where(circ, c_in, p_in)
                t_out = np.where(circ, c_out, p_out)
            else:
                t_in, t_out = p_in, p_out
        keep = (t_in <= t_out) & (t_out >= 0.0) & (t_in <= L.take(r))
        return r[keep], k[keep], t_in[keep], t_out[keep]
