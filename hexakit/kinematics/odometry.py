"""Stance odometry: how the body moved, from feet that stayed put on the ground.

Two small fits, both on points measured in the body frame (metres):

- :func:`fit_rigid_2d` -- the planar motion (dx, dy, dθ) of the body between two ticks,
  from the feet that supported it at both (they are fixed in the world, so their
  apparent motion in the body frame is the body's motion, reversed).
- :func:`plane_height_roll_pitch` -- the height, roll and pitch of a frame over the
  least-squares plane through some of the feet (the gait levels the body to the plane
  of its stance feet with it).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.planar import rotate_xy

FloatArray = NDArray[np.float64]


def fit_rigid_2d(before: ArrayLike, after: ArrayLike) -> tuple[float, float, float]:
    """The planar motion of a body from points fixed in the world, seen before and after.

    Parameters
    ----------
    before, after : (k, 2+) array_like, metres, body frame
        Positions of the same k >= 2 world-fixed points (the supporting feet) at the
        earlier and the later tick; only x and y are used.

    Returns
    -------
    (dx, dy, dθ) : metres, metres, radians
        The body's displacement in its earlier frame: the least-squares rigid transform
        with ``before ≈ R(dθ)·after + (dx, dy)`` (the 2D Kabsch solution).

    Notes
    -----
    With centroids ā, b̄ and centred points a', b', the rotation is
    dθ = atan2(Σ b'×a', Σ b'·a') and the translation t = ā − R·b̄. Plain floats: k is
    3 or so, and numpy's overhead would dominate.

    Examples
    --------
    >>> feet = [(0.2, 0.1), (0.0, -0.2), (-0.2, 0.1)]
    >>> after = [(x - 0.01, y) for x, y in feet]          # the body moved 1 cm forward
    >>> [round(v, 9) for v in fit_rigid_2d(feet, after)]
    [0.01, 0.0, 0.0]
    """
    a = [(p[0], p[1]) for p in np.asarray(before, dtype=np.float64).tolist()]
    b = [(p[0], p[1]) for p in np.asarray(after, dtype=np.float64).tolist()]
    k = len(a)
    cax, cay = sum(p[0] for p in a) / k, sum(p[1] for p in a) / k
    cbx, cby = sum(p[0] for p in b) / k, sum(p[1] for p in b) / k
    sxx = sxy = 0.0
    for (ax, ay), (bx, by) in zip(a, b, strict=True):
        ax, ay, bx, by = ax - cax, ay - cay, bx - cbx, by - cby
        sxx += bx * ax + by * ay
        sxy += bx * ay - by * ax
    theta = math.atan2(sxy, sxx)
    rx, ry = rotate_xy(cbx, cby, theta)  # R(dθ)·b̄
    return cax - rx, cay - ry, theta


def plane_height_roll_pitch(points: ArrayLike, mask: ArrayLike) -> FloatArray:
    """Height, roll and pitch of a frame over the plane through some of its points.

    Parameters
    ----------
    points : (..., n, 3) array_like, metres
        Points (feet) in the frame (body, or the gait's level walking frame).
    mask : (..., n) array_like of bool
        Which points the plane goes through (at least three, not collinear).

    Returns
    -------
    (..., 3) ndarray
        Height of the frame's origin above the plane [m], and the frame's roll and pitch
        relative to the plane [rad], REP 103 signs; NaN where fewer than three points
        are masked.

    Notes
    -----
    The least-squares plane z = a·x + b·y + c through the masked points gives
    pitch = atan(a) (a plane rising ahead means the frame is pitched nose down, +),
    roll = −atan(b), height = −c / √(1 + a² + b²). For points in a level frame, minus
    these angles is the plane's own attitude (exact for a slope along one axis, to
    second order otherwise).

    Examples
    --------
    >>> import numpy as np
    >>> feet = np.array([[0.2, 0.1, -0.1], [0.0, -0.2, -0.1], [-0.2, 0.1, -0.1]])
    >>> plane_height_roll_pitch(feet, [True, True, True]).round(6) + 0.0
    array([0.1, 0. , 0. ])
    """
    p = np.asarray(points, dtype=np.float64)
    w = np.asarray(mask, dtype=np.float64)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    cols = np.ones((*x.shape, 3))  # (..., n, 3): x, y, 1
    cols[..., 0], cols[..., 1] = x, y
    M = np.einsum("...n,...ni,...nj->...ij", w, cols, cols)
    rhs = np.einsum("...n,...ni,...n->...i", w, cols, z)
    ok = w.sum(axis=-1) >= 3
    if not ok.all():  # fewer than three points: solve a harmless system there instead
        M = np.where(ok[..., None, None], M, np.eye(3))
    ok &= np.abs(np.linalg.det(M)) > 1e-12
    if not ok.all():  # and where the points are collinear
        M = np.where(ok[..., None, None], M, np.eye(3))
        rhs = np.where(ok[..., None], rhs, 0.0)
    abc = np.linalg.solve(M, rhs[..., None])[..., 0]
    a, b, c = abc[..., 0], abc[..., 1], abc[..., 2]
    out = np.empty(abc.shape)
    np.divide(-c, np.sqrt(1 + a * a + b * b), out=out[..., 0])
    np.negative(np.arctan(b), out=out[..., 1])
    np.arctan(a, out=out[..., 2])
    if ok.all():
        return out
    return np.asarray(np.where(ok[..., None], out, np.nan))
