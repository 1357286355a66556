"""Static stability: the support polygon of the supporting feet and the stability margin.

A walking robot is statically stable when the vertical projection of its centre of
mass (COM) lies inside the **support polygon**, the convex hull of the feet on the
ground. The **static stability margin** is the shortest distance from that projection
to the polygon's edge: positive inside, negative outside (then it is minus the
distance to the polygon). Fewer than three feet down give a degenerate polygon (a
segment or a point): the margin is then negative, and −inf with no foot down.

Both functions take whole trajectories: feet ``(..., 6, 2 or 3)`` (only x, y are used,
in any one horizontal frame, metres), stance flags ``(..., 6)``.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit._validate import as_float_array
from hexakit.errors import InputError

FloatArray = NDArray[np.float64]

_PAIRS = np.array(list(combinations(range(6), 2)))  # (15, 2): every possible edge


def _norm(v: FloatArray) -> FloatArray:
    return np.asarray(np.sqrt(np.sum(v * v, axis=-1)))


def support_polygon(feet: ArrayLike, stance: ArrayLike) -> FloatArray:
    """The support polygon at one instant: its vertices, counter-clockwise.

    Parameters
    ----------
    feet : (6, 2) or (6, 3) array_like, metres
    stance : (6,) array_like of bool

    Returns
    -------
    (k, 2) ndarray
        The convex hull of the stance feet (Andrew's monotone chain), k <= 6; fewer
        than three distinct feet give the points themselves.

    Examples
    --------
    >>> feet = [[1, 0], [0, 1], [-1, 0], [0, -1], [0, 0], [5, 5]]
    >>> support_polygon(feet, [1, 1, 1, 1, 1, 0])
    array([[-1.,  0.],
           [ 0., -1.],
           [ 1.,  0.],
           [ 0.,  1.]])
    """
    f = np.asarray(feet, dtype=np.float64)
    s = np.asarray(stance, dtype=bool)
    if f.shape[-2:] not in ((6, 2), (6, 3)) or s.shape != (6,):
        raise InputError(
            f"support_polygon: feet must be (6, 2) or (6, 3) and stance (6,), got "
            f"{f.shape} and {s.shape}"
        )
    pts = sorted({(float(x), float(y)) for x, y in f[s, :2]})
    if len(pts) < 3:
        return np.array(pts, dtype=np.float64).reshape(-1, 2)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def stability_margin(
    feet: ArrayLike, stance: ArrayLike, com: ArrayLike | None = None
) -> FloatArray:
    """Static stability margin over a trajectory, metres (positive: stable).

    Parameters
    ----------
    feet : (..., 6, 2) or (..., 6, 3) array_like, metres
        Foot positions in a horizontal frame (body or world).
    stance : (..., 6) array_like of bool
        Which feet are down.
    com : (..., 2) array_like, optional
        Projection of the centre of mass in the same frame; default the origin (the
        body centre, when ``feet`` are in the body frame).

    Returns
    -------
    (...) ndarray
        Signed distance from ``com`` to the edge of the support polygon.

    Notes
    -----
    Vectorised without building hulls: a pair of stance feet is a hull edge when every
    other stance foot lies on one side of the line through them. Inside the polygon the
    margin is the smallest distance to those edge lines; outside, it is minus the
    distance to the nearest edge segment.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [0, 0], [0, 0]], float)
    >>> stability_margin(square, [1, 1, 1, 1, 0, 0])
    array(1.)
    >>> stability_margin(square, [1, 1, 1, 1, 0, 0], com=[3.0, 0.0])
    array(-2.)
    """
    f = np.asarray(feet, dtype=np.float64)
    if f.ndim < 2 or f.shape[-2] != 6 or f.shape[-1] not in (2, 3):
        raise InputError(
            f"stability_margin: feet must be (..., 6, 2) or (..., 6, 3), got {f.shape}"
        )
    xy = as_float_array(f[..., :2], "feet", "stability_margin", (6, 2))
    s = np.asarray(stance, dtype=bool)
    if s.shape[-1:] != (6,):
        raise InputError(f"stability_margin: stance must be (..., 6), got {s.shape}")
    c = _ORIGIN if com is None else as_float_array(com, "com", "stability_margin", (2,))
    return _stability_margin(xy, s, c)


_ORIGIN = np.zeros(2)
_ORIGIN.flags.writeable = False


def _stability_margin(xy: FloatArray, s: NDArray[np.bool_], c: FloatArray) -> FloatArray:
    """:func:`stability_margin` of checked arrays: feet ``(..., 6, 2)``, stance ``(..., 6)``
    and COM ``(..., 2)``, whose leading axes broadcast."""
    if not xy.shape[:-2] == s.shape[:-1] == c.shape[:-1]:  # (one robot: all three are ())
        shape = np.broadcast_shapes(xy.shape[:-2], s.shape[:-1], c.shape[:-1])
        if xy.shape[:-2] != shape:
            xy = np.broadcast_to(xy, (*shape, 6, 2))
        if s.shape[:-1] != shape:
            s = np.broadcast_to(s, (*shape, 6))
        if c.shape[:-1] != shape:
            c = np.broadcast_to(c, (*shape, 2))

    ab = xy[..., _PAIRS, :]  # (..., 15, 2, 2): the two ends of every pair
    a = ab[..., 0, :]
    edge = ab[..., 1, :] - a
    ex, ey = edge[..., 0], edge[..., 1]
    length = np.hypot(ex, ey)
    long = length > 1e-12
    sp = s[..., _PAIRS]
    pair_down = sp[..., 0] & sp[..., 1] & long
    # Side of every foot k relative to every pair's line: (..., 15, 6).
    rel = xy[..., None, :, :] - a[..., :, None, :]
    side = ex[..., None] * rel[..., 1] - ey[..., None] * rel[..., 0]
    tol = 1e-12 * np.maximum(length, 1.0)[..., None]
    away = ~s[..., None, :]  # feet not down do not count
    left_ok = ((side >= -tol) | away).all(axis=-1)
    right_ok = ((side <= tol) | away).all(axis=-1)
    is_edge = pair_down & (left_ok | right_ok)
    orient = np.where(left_ok, 1.0, -1.0)  # interior on the left (+) or the right (−)

    rc = c[..., None, :] - a
    # Pairs closer than 1e-12 m are no edge (pair_down above); keep their divisions finite.
    safe_len = np.where(long, length, 1.0)
    line_dist = orient * (ex * rc[..., 1] - ey * rc[..., 0]) / safe_len

    # A polygon with area has an edge with every other foot strictly on one side;
    # collinear feet (every foot on both "sides") are a segment, never an inside.
    proper = is_edge & (left_ok ^ right_ok)
    inside = ((line_dist >= 0.0) | ~is_edge).all(axis=-1) & proper.any(axis=-1)
    margin_in = np.where(is_edge, line_dist, np.inf).min(axis=-1)
    if inside.all():  # the COM inside every polygon (a walking robot): no outside distance
        return np.asarray(margin_in)
    # Outside (or degenerate): minus the distance to the polygon. Diagonals lie inside
    # the polygon, so the nearest of all stance-pair segments (and lone feet) is on it.
    t = np.sum(rc * edge, axis=-1) / (safe_len * safe_len)
    np.minimum(np.maximum(t, 0.0, out=t), 1.0, out=t)  # np.clip(t, 0, 1)
    seg_dist = _norm(rc - t[..., None] * edge)
    seg_candidates = np.where(pair_down, seg_dist, np.inf)
    foot_dist = np.where(s, _norm(xy - c[..., None, :]), np.inf)
    margin_out = -np.minimum(seg_candidates.min(axis=-1), foot_dist.min(axis=-1))
    return np.asarray(np.where(inside, margin_in, margin_out))
