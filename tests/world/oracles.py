"""The references the world's fast queries are tested against: every obstacle tested,
no index, no widening search (issue 21: the oracles live with the tests, not in the
package). Each answers exactly what the package's query answers, by the definition."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from hexakit.world import World
from hexakit.world.obstacles import Prisms
from hexakit.world.world import _BLOCKING_FILTER

FloatArray = NDArray[np.float64]
Pairs = tuple[NDArray[np.intp], NDArray[np.intp]]


def boxes_holding(bbox: FloatArray, x: FloatArray, y: FloatArray) -> Pairs:
    """The pairs (point, box) with the point in the box (closed), by testing every box:
    the reference for :meth:`~hexakit.world.obstacles.BoxGrid.holding`. ``bbox`` ``(k,
    4)`` (x_lo, y_lo, x_hi, y_hi), ``x``, ``y`` ``(n,)``, m; sorted by point, then box."""
    px, py = x[:, None], y[:, None]
    near = (px >= bbox[:, 0]) & (px <= bbox[:, 2]) & (py >= bbox[:, 1]) & (py <= bbox[:, 3])
    p, o = np.nonzero(near)
    return p.astype(np.intp), o.astype(np.intp)


def boxes_meeting(
    bbox: FloatArray, lo: tuple[float, float], hi: tuple[float, float]
) -> NDArray[np.intp]:
    """The boxes (sorted indices) that meet the query box [lo, hi] (closed), one box at a
    time: the reference for :meth:`~hexakit.world.obstacles.BoxGrid.meeting`."""
    found = [
        j
        for j, (x0, y0, x1, y1) in enumerate(bbox.tolist())
        if x0 <= hi[0] and x1 >= lo[0] and y0 <= hi[1] and y1 >= lo[1]
    ]
    return np.array(found, dtype=np.intp)


def containing(prisms: Prisms, x: FloatArray, y: FloatArray) -> Pairs:
    """:meth:`Prisms.containing` with every obstacle's bounding box tested (no grid)."""
    p, o = boxes_holding(prisms.bbox, x, y)
    if len(p) == 0:
        return p, o
    return prisms._holding(p, o, x[p], y[p])


def ray_box_pairs(
    prisms: Prisms, origin: FloatArray, direction: FloatArray, length: FloatArray
) -> Pairs:
    """The pairs (ray, obstacle) whose bounding boxes meet, every box tested (rays as
    :meth:`Prisms.ray_spans` takes them)."""
    end = origin + direction * length[:, None]
    lo, hi = np.minimum(origin, end), np.maximum(origin, end)
    b = prisms.bbox
    near = (
        (lo[:, None, 0] <= b[:, 2])
        & (hi[:, None, 0] >= b[:, 0])
        & (lo[:, None, 1] <= b[:, 3])
        & (hi[:, None, 1] >= b[:, 1])
    )
    r, k = np.nonzero(near)
    return r.astype(np.intp), k.astype(np.intp)


def ray_spans(
    prisms: Prisms, origin: FloatArray, direction: FloatArray, length: FloatArray
) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray]:
    """:meth:`Prisms.ray_spans` with every obstacle's bounding box tested (no grid)."""
    r, k = ray_box_pairs(prisms, origin, direction, length)
    return prisms._spans(r, k, origin, direction, length)


def brute_force(prisms: Prisms) -> Prisms:
    """``prisms``, its queries answered by :func:`containing` and :func:`ray_spans`."""
    prisms.containing = lambda x, y: containing(prisms, x, y)  # type: ignore[method-assign]
    prisms.ray_spans = lambda o, d, L: ray_spans(prisms, o, d, L)  # type: ignore[method-assign]
    return prisms


def clearance(world: World, max_distance: float = 5.0) -> float:
    """:meth:`World.clearance` by one pymunk search to ``max_distance`` (m): the
    definition (the world searches outward in steps, for speed)."""
    reach = max_distance + world.radius
    hit = world.space.point_query_nearest(world.body.position, reach, _BLOCKING_FILTER)
    return math.inf if hit is None else float(hit.distance) - world.radius
