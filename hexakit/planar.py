"""Planar rigid motions: one home for every 2D rotation in hexakit.

REP 103 conventions: angles in radians, counter-clockwise positive seen from above
(+z), a pose is (x, y, yaw) of a body frame in the world frame (metres, metres,
radians). Rotating a vector by θ is

    R(θ) · (x, y) = (x·cos θ − y·sin θ,  x·sin θ + y·cos θ)

and a point in the body frame is in the world at ``p_world = R(yaw)·p_body + (x, y)``.
Arrays of points are ``(..., 2)`` and broadcast against poses of shape ``(..., 3)``;
the scalar forms (:func:`rotate_xy`, :func:`to_world_xy`, :func:`to_body_xy`) are for
the single points of a controller's decision, where numpy's overhead would dominate.

>>> [round(v, 12) for v in rotate_xy(1.0, 0.0, math.pi / 2)]
[0.0, 1.0]
>>> [round(v, 12) for v in to_body_xy(1.0, 1.0, (1.0, 0.0, math.pi / 2))]
[1.0, 0.0]
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = [
    "rotate",
    "rotate_xy",
    "to_body",
    "to_body_xy",
    "to_world",
    "to_world_xy",
    "wrap",
]


def wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [−π, π]."""
    return math.remainder(angle, math.tau)


def rotate_xy(x: float, y: float, theta: float) -> tuple[float, float]:
    """The vector (x, y) turned counter-clockwise by ``theta`` rad."""
    return _turn(x, y, math.cos(theta), math.sin(theta))


def _turn(x: float, y: float, c: float, s: float) -> tuple[float, float]:
    """(x, y) turned by the angle whose cosine and sine are ``c`` and ``s``."""
    return (x * c - y * s, x * s + y * c)


def to_world_xy(x: float, y: float, pose: tuple[float, float, float]) -> tuple[float, float]:
    """A body-frame point (m) in the world frame, for a body at ``pose`` (x, y, yaw)."""
    wx, wy = rotate_xy(x, y, pose[2])
    return (wx + pose[0], wy + pose[1])


def to_body_xy(x: float, y: float, pose: tuple[float, float, float]) -> tuple[float, float]:
    """A world-frame point (m) in the frame of a body at ``pose`` (x, y, yaw)."""
    return rotate_xy(x - pose[0], y - pose[1], -pose[2])


def rotate(points: ArrayLike, theta: ArrayLike) -> FloatArray:
    """Vectors ``(..., 2)`` turned counter-clockwise by ``theta`` (rad, broadcasting over
    the leading axes)."""
    p = np.asarray(points, dtype=np.float64)
    if isinstance(theta, float | int) or np.ndim(theta) == 0:
        # One angle: plain floats (math.cos and math.sin are numpy's to the bit).
        t = float(theta)  # type: ignore[arg-type]
        c: float | FloatArray = math.cos(t)
        s: float | FloatArray = math.sin(t)
    else:
        th = np.asarray(theta, dtype=np.float64)[..., None]
        c, s = np.cos(th), np.sin(th)
    x, y = p[..., 0:1], p[..., 1:2]
    xc = x * c  # (..., 1): the points and the angles broadcast
    out = np.empty((*xc.shape[:-1], 2))
    np.subtract(xc, y * s, out=out[..., 0:1])
    np.add(x * s, y * c, out=out[..., 1:2])
    return out


def to_world(points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Body-frame points ``(..., 2)`` in the world frame, for a body at ``pose`` ``(..., 3)``
    (x, y, yaw). Leading axes broadcast as numpy's do: ``(k, 2)`` points and one ``(3,)``
    pose give ``(k, 2)``; for N robots of k points each, pass ``(N, k, 2)`` points and
    ``poses[:, None]`` (``(N, 1, 3)``)."""
    pa = np.asarray(pose, dtype=np.float64)
    return rotate(points, pa[..., 2]) + pa[..., :2]


def to_body(points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """World-frame points ``(..., 2)`` in the frame of a body at ``pose`` ``(..., 3)``
    (x, y, yaw), broadcasting as :func:`to_world` does, of which it is the inverse."""
    pa = np.asarray(pose, dtype=np.float64)
    return rotate(np.asarray(points, dtype=np.float64) - pa[..., :2], -pa[..., 2])
