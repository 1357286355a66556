"""Ground contact from the feet: how a rigid body on six legs rests on the ground.

The gait's stance flags say which feet *should* be down; this module says which feet
*are*: given where the feet are in the body (the forward kinematics of the actual
joints), where the body is in the plane, and the height of the ground under every
point, it finds the body's height, roll and pitch and the supporting feet.

The idea, drawn for a body seen from the side (``o`` a foot, ``·`` the ground)::

        body ┌──────────────┐            each foot's height above the ground under it
             └──┬───┬───┬───┘            is  Z + f_z − g : the body's height Z, the
                │   │   │                foot's z below the body f_z (with the tilt),
                o   │   o                the ground g under the foot.
        ···········o·········            The body sinks and tilts until it rests on the
                                         lowest feet that hold the centre of mass.

Let d_i = (f_x, f_y, f_z − g) for every foot, in the *heading frame* (level, turned by
the body's yaw, origin at the body centre). Raising the body adds the same amount to
every foot; tilting it by small angles (ω_x, ω_y) adds ω_x·f_y − ω_y·f_x. So a resting
body is a plane z = A·x + B·y + C under all the points d_i (no foot below the ground)
whose triangle of feet holds the vertical through the centre of mass: a facet of the
**lower convex hull** of the d_i. The body's height is Z = −C and it must turn by
ω = (−B, A) about the heading frame's x and y axes to stand on it. The tilt changes
where the feet are, so the fit is repeated a few times from the new attitude (it
converges quickly: the change is second order in the tilt). Feet within
:data:`CONTACT_TOLERANCE_M` of the facet's plane support the body.

The stability margin is measured on the support polygon *projected along gravity*
(the heading frame's x, y), not in the tilted body frame.

Every function broadcasts over leading axes: feet ``(..., 6, 3)``, poses ``(..., 3)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from itertools import combinations
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit._validate import as_float_array
from hexakit.errors import InputError
from hexakit.kinematics.body import _rotation_rpy_scalar, rotation_rpy
from hexakit.kinematics.support import stability_margin

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Ground = Callable[[FloatArray, FloatArray], ArrayLike]
"""``ground(x, y) -> z``: the ground's height (m, world frame) under world points, vectorised."""

CONTACT_TOLERANCE_M = 3e-4
"""A foot within this height (m) of the resting plane supports the body: 0.3 mm. Above
the scatter of the feet in stance (their tracking errors, < 0.1 mm), below the height of
a foot one gait tick after lift-off or before touch-down (about 0.5 mm at 100 Hz); the
scale of a stiff real contact's give. Checked against a full-3D rigid-body simulation
(``benchmarks/reference_3d.py``): 0.3 mm puts the body's motion per gait cycle within
2% of it, while 1 mm (a foot still lifting counted as support) loses 5-6%."""

REST_ITERATIONS = 4
"""At most this many corrections of the tilt per call (from a level start a 10° slope
is found to 2e-6 rad in three; from the last tick's attitude one is enough)."""
REST_LINEAR_RAD = 1e-4
"""The fit stops when the tilt still to correct is below this (rad): the last turn is
then applied to first order (its error, the turn squared times a leg's reach, is below
1e-8 m)."""

_TRIPLES = np.array(list(combinations(range(6), 3)))  # (20, 3): every possible facet
_TRIPLE_ROWS = [tuple(ijk) for ijk in _TRIPLES.tolist()]  # (i, j, k), plain ints
_NEXT, _AFTER = np.array([1, 2, 0]), np.array([2, 0, 1])  # the cross product's index cycles


class Rest(NamedTuple):
    """How the body rests on the ground (world frame, metres, radians; REP 103)."""

    z_m: FloatArray
    """(...) world z of the body frame's origin, m."""
    height_m: FloatArray
    """(...) height of the body origin above the ground right under it, m."""
    roll: FloatArray
    """(...) roll of the body, rad (left side up is +)."""
    pitch: FloatArray
    """(...) pitch of the body, rad (nose down is +)."""
    support: BoolArray
    """(..., 6) the supporting feet: on the resting plane within the tolerance."""
    margin_m: FloatArray
    """(...) stability margin of the support polygon projected along gravity, m (> 0 stable)."""
    ground_m: FloatArray
    """(..., 6) the ground's height under each foot, m, world frame."""
    clearance_m: FloatArray
    """(..., 6) each foot's height above the ground under it, m (0 for a supporting foot,
    to within the tolerance; never below −tolerance)."""
    feet_heading: FloatArray
    """(..., 6, 3) the feet in the heading frame (level, turned by the body's yaw, origin
    at the body centre), m: what the planar odometry fits."""


def _facet(d: FloatArray, com_xy: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The lower-hull facet of the points ``d`` (..., 6, 3) met by the vertical through
    ``com_xy`` (..., 2): its plane z = A·x + B·y + C as (A, B, C), each (...).

    Every triple of feet (20) at once: with a = p_j − p_i and b = p_k − p_i, the normal
    n = a × b gives A = −n_x / n_z and B = −n_y / n_z (n_z is the triangle's doubled
    area seen from above)."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    tri = d[..., _TRIPLES, :]  # (..., 20, 3, 3): every triple of feet
    p0 = tri[..., 0, :]
    ab = tri[..., 1:, :] - p0[..., None, :]  # (..., 20, 2, 3): a and b
    a, b = ab[..., 0, :], ab[..., 1, :]
    # a × b, all three components in one product: (a_y b_z − a_z b_y, a_z b_x − a_x b_z,
    # a_x b_y − a_y b_x).
    n = a[..., _NEXT] * b[..., _AFTER] - a[..., _AFTER] * b[..., _NEXT]
    nz = n[..., 2]
    flat = np.abs(nz) > 1e-12  # the triple spans an area seen from above
    nz = np.where(flat, nz, 1.0)
    abc = np.empty(n.shape)  # (..., 20, 3): the plane (A, B, C) of every triple
    np.divide(np.negative(n[..., :2]), nz[..., None], out=abc[..., :2])
    A, B, C = abc[..., 0], abc[..., 1], abc[..., 2]
    x0, y0 = p0[..., 0], p0[..., 1]
    np.subtract(p0[..., 2], A * x0, out=C)
    C -= B * y0
    # Every foot on or above the plane: a facet of the lower hull.
    plane_z = A[..., None] * x[..., None, :] + B[..., None] * y[..., None, :] + C[..., None]
    plane_z -= 1e-9
    lower = flat & (z[..., None, :] >= plane_z).all(axis=-1)
    # Barycentric coordinates of the COM in the triple's triangle (seen from above).
    ax, ay, bx, by = a[..., 0], a[..., 1], b[..., 0], b[..., 1]
    rx, ry = com_xy[..., 0:1] - x0, com_xy[..., 1:2] - y0
    u = rx * by - ry * bx
    u /= nz
    v = ax * ry - ay * rx
    v /= nz
    inside = 1.0 - u - v  # >= 0 inside the triangle, with u and v
    np.minimum(np.minimum(u, v), inside, out=inside)
    # The facet under the COM; if the COM is outside every one (the body would tip),
    # the lower facet it is nearest.
    inside[~lower] = -np.inf
    best = _pick(abc, inside.argmax(axis=-1))
    found = lower.any(axis=-1)
    if found.all():
        return best[..., 0], best[..., 1], best[..., 2]
    lowest = z.min(axis=-1)  # no facet at all (feet collinear): level, on the lowest foot
    return (
        np.where(found, best[..., 0], 0.0),
        np.where(found, best[..., 1], 0.0),
        np.where(found, best[..., 2], lowest),
    )


def _facet_one(
    x: Sequence[float], y: Sequence[float], z: Sequence[float], cx: float, cy: float
) -> tuple[float, float, float] | None:
    """:func:`_facet` for one robot in plain floats: the points d_i = (x_i, y_i, z_i) and
    the COM (cx, cy), with the very same operations on every triple, so the same facet
    to the bit. None when :func:`_facet` must decide: no facet found, or x, y not all
    below 1e100 in size (NaN or overflow: its argmax has rules of its own for those).

    :func:`_facet` picks, of the lower-hull triples, the first (in triple order) of those
    whose triangle holds the COM the deepest (the largest smallest barycentric
    coordinate). So the depths come first, from x and y alone; then the triples from the
    deepest down get the plane and the lower-hull test (every foot on or above the
    plane), and the first that passes is the facet: the others could not be picked."""
    if not sum(map(abs, x)) + sum(map(abs, y)) + abs(cx) + abs(cy) < 1e100:
        return None  # (then every depth below is finite)
    depths = []  # per triple, in triple order: how deep it holds the COM (−inf: no area)
    for i, j, k in _TRIPLE_ROWS:
        x0, y0 = x[i], y[i]
        ax, ay, bx, by = x[j] - x0, y[j] - y0, x[k] - x0, y[k] - y0
        nz = ax * by - ay * bx  # the triangle's doubled area seen from above
        if abs(nz) > 1e-12:
            # Barycentric coordinates of the COM in the triangle.
            rx, ry = cx - x0, cy - y0
            u = (rx * by - ry * bx) / nz
            v = (ax * ry - ay * rx) / nz
            w = 1.0 - u - v
            depth = u if u < v else v  # min(u, v, w)
            depths.append(w if w < depth else depth)
        else:  # no area: never a facet
            depths.append(-math.inf)
    for _ in range(len(depths) - depths.count(-math.inf)):
        # The deepest not tried yet; of equal depths, the first triple first.
        t = depths.index(max(depths))
        depths[t] = -math.inf
        i, j, k = _TRIPLE_ROWS[t]
        # The plane z = A·x + B·y + C through the triple (normal a × b).
        x0, y0, z0 = x[i], y[i], z[i]
        ax, ay, az = x[j] - x0, y[j] - y0, z[j] - z0
        bx, by, bz = x[k] - x0, y[k] - y0, z[k] - z0
        nz = ax * by - ay * bx
        A = -(ay * bz - az * by) / nz
        B = -(az * bx - ax * bz) / nz
        C = z0 - A * x0 - B * y0
        # Every foot on or above the plane: a facet of the lower hull.
        for xm, ym, zm in zip(x, y, z, strict=True):
            if not zm >= A * xm + B * ym + C - 1e-9:
                break
        else:
            return A, B, C
    return None


def _pick(rows: FloatArray, index: NDArray[np.intp]) -> FloatArray:
    """``rows[..., index[...], :]``: one row (..., k) of ``rows`` (..., n, k) per batch entry."""
    if index.ndim == 0:
        return np.asarray(rows[index])
    flat = rows.reshape(-1, *rows.shape[-2:])
    picked = flat[np.arange(len(flat)), index.reshape(-1)]
    return np.asarray(picked.reshape(*index.shape, rows.shape[-1]))


def _heading_points(
    feet: FloatArray,
    pose: FloatArray,
    roll: FloatArray,
    pitch: FloatArray,
    ground: Ground,
    yaw_cs: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Feet in the heading frame (..., 6, 3), the ground under them (..., 6) and under
    the body centre (...), and the rotation heading ← body (..., 3, 3). ``yaw_cs``:
    :func:`_yaw_cs` of the pose, if the caller has it."""
    R = rotation_rpy(roll, pitch, 0.0)
    f = np.einsum("...ij,...kj->...ki", R, feet)
    c, s = _yaw_cs(pose) if yaw_cs is None else yaw_cs
    # One question to the ground: the six feet and, last, the body centre (0, 0).
    fxy = np.zeros((*f.shape[:-2], 2, 7))
    fxy[..., 0, :6] = f[..., 0]
    fxy[..., 1, :6] = f[..., 1]
    fx, fy = fxy[..., 0, :], fxy[..., 1, :]
    wx = pose[..., 0:1] + c * fx - s * fy
    wy = pose[..., 1:2] + s * fx + c * fy
    g = np.asarray(ground(wx, wy), dtype=np.float64)
    if g.shape != wx.shape:
        g = np.broadcast_to(g, wx.shape)
    return f, g[..., :6], g[..., 6], R


def _yaw_cs(pose: FloatArray) -> tuple[FloatArray, FloatArray]:
    """cos and sin of the poses' yaw, (..., 1) each."""
    return np.cos(pose[..., 2])[..., None], np.sin(pose[..., 2])[..., None]


def rest_on_ground(
    feet_body: ArrayLike,
    pose: ArrayLike,
    ground: Ground,
    attitude: ArrayLike | None = None,
    com_body: ArrayLike | None = None,
    tolerance_m: float | None = None,
) -> Rest:
    """How a rigid body with these feet rests on the ground.

    Parameters
    ----------
    feet_body : (..., 6, 3) array_like, metres, body frame
        The feet, from the forward kinematics of the actual joints
        (:func:`~hexakit.kinematics.body.robot_fk`).
    pose : (..., 3) array_like
        The body's planar pose (x, y, yaw): metres, world frame, and radians.
    ground : callable
        ``ground(x, y) -> z``: the ground's height (m, world frame) under world points
        (arrays of any shape; e.g. ``scenario.terrain.height_at``).
    attitude : (..., 2) array_like, optional
        A first guess of (roll, pitch), rad, e.g. the last tick's; default level.
    com_body : (3,) array_like, optional
        The centre of mass, metres, body frame; default the body origin.
    tolerance_m : float, optional
        Feet within this height (m) of the resting plane support; default
        :data:`CONTACT_TOLERANCE_M`.

    Returns
    -------
    Rest
        Height, roll, pitch, supporting feet, stability margin and per-foot ground.

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import phantomx
    >>> from hexakit.kinematics import neutral_feet
    >>> feet = neutral_feet(phantomx())
    >>> feet[1::2, 2] += 0.02                     # legs 2, 4, 6 lifted 2 cm
    >>> rest = rest_on_ground(feet, [0.0, 0.0, 0.0], lambda x, y: 0 * x)
    >>> rest.support.tolist(), round(float(rest.z_m), 3), float(rest.roll)
    ([True, False, True, False, True, False], 0.11, 0.0)
    """
    feet = as_float_array(feet_body, "feet_body", "rest_on_ground", (6, 3))
    pa = as_float_array(pose, "pose", "rest_on_ground", (3,))
    if not callable(ground):
        raise InputError(
            f"rest_on_ground: ground must be a callable ground(x, y) -> z, got {ground!r}"
        )
    if tolerance_m is None:
        tolerance_m = CONTACT_TOLERANCE_M
    if not (isinstance(tolerance_m, int | float) and 0 < tolerance_m < 0.1):
        raise InputError(
            "rest_on_ground: tolerance_m must be a height in metres in (0, 0.1), "
            f"got {tolerance_m!r}"
        )
    shape = np.broadcast_shapes(feet.shape[:-2], pa.shape[:-1])
    feet = np.broadcast_to(feet, (*shape, 6, 3))
    pa = np.broadcast_to(pa, (*shape, 3))
    if attitude is None:
        roll, pitch = np.zeros(shape), np.zeros(shape)
    else:
        att = np.broadcast_to(
            as_float_array(attitude, "attitude", "rest_on_ground", (2,)), (*shape, 2)
        )
        roll, pitch = att[..., 0].copy(), att[..., 1].copy()
    com = (
        np.zeros(3)
        if com_body is None
        else as_float_array(com_body, "com_body", "rest_on_ground", ())
    )
    if com.shape != (3,):
        raise InputError(
            f"rest_on_ground: com_body must be (x, y, z) in metres, got shape {com.shape}"
        )

    return rest_on_ground_unchecked(feet, pa, ground, roll, pitch, com, float(tolerance_m))


def rest_on_ground_unchecked(
    feet: FloatArray,
    pa: FloatArray,
    ground: Ground,
    roll: FloatArray,
    pitch: FloatArray,
    com: FloatArray,
    tolerance_m: float,
    with_margin: bool = True,
) -> Rest:
    """:func:`rest_on_ground` on arrays already checked, of one shape (the loop calls this).

    ``feet`` (6, 3) or (N, 6, 3), metres, body frame; ``pa`` (3,) or (N, 3) the planar
    poses (x, y [m], yaw [rad], world frame); ``roll``, ``pitch`` () or (N,) the first
    guess of the attitude (rad); ``com`` (3,) body frame, m; ``ground(x, y)`` the world's
    ground (m). For N robots each one's fit stops when its own tilt is corrected (a mask
    per robot), so each gets the answer it gets alone. Without ``with_margin`` the margin
    is NaN (the loop computes it for the whole log). One robot (feet (6, 3)) goes to
    :func:`_rest_one`, the same steps in plain floats (the same bits; tested)."""
    if feet.ndim == 2:
        return _rest_one(feet, pa, ground, roll, pitch, com, tolerance_m, with_margin)
    yaw_cs = _yaw_cs(pa)
    fitting = np.ones(feet.shape[:-2], dtype=bool)  # robots whose tilt is still corrected
    for i in range(REST_ITERATIONS + 1):
        f_i, g_i, below_i, R_i = _heading_points(feet, pa, roll, pitch, ground, yaw_cs)
        d_i = f_i.copy()  # (x, y, z − g): the feet's heights above the ground under them
        d_i[..., 2] -= g_i
        com_xy_i = (R_i @ com)[..., :2]
        A_i, B_i, C_i = _facet(d_i, com_xy_i)
        # Turn by ω = (−B, A) about the heading frame's x, y axes; keep only the tilt.
        Rn = rotation_rpy(-B_i, A_i, 0.0) @ R_i
        pitch_i = np.arctan2(-Rn[..., 2, 0], np.hypot(Rn[..., 2, 1], Rn[..., 2, 2]))
        roll_i = np.arctan2(Rn[..., 2, 1], Rn[..., 2, 2])
        if i == 0:
            f, g, below, d, com_xy, A, B, C = f_i, g_i, below_i, d_i, com_xy_i, A_i, B_i, C_i
            pitch, roll = pitch_i, roll_i
        else:  # a robot whose fit has stopped keeps its last one (a mask, not a loop)
            m, m1, m2 = fitting, fitting[..., None], fitting[..., None, None]
            f, d = np.where(m2, f_i, f), np.where(m2, d_i, d)
            g, com_xy = np.where(m1, g_i, g), np.where(m1, com_xy_i, com_xy)
            below, A, B, C = (
                np.where(m, v, w) for v, w in ((below_i, below), (A_i, A), (B_i, B), (C_i, C))
            )
            pitch, roll = np.where(m, pitch_i, pitch), np.where(m, roll_i, roll)
        # Each robot stops when its own tilt still to correct is small (as it would alone).
        fitting = fitting & ~((np.abs(A_i) < REST_LINEAR_RAD) & (np.abs(B_i) < REST_LINEAR_RAD))
        if i == REST_ITERATIONS or not fitting.any():
            break
    # The last turn is small: to first order it lowers each point d by its height above
    # the facet's plane (the error is the turn squared times the leg's reach, < 1e-8 m),
    # and moves the feet by ω × f.
    plane = A[..., None] * d[..., 0] + B[..., None] * d[..., 1] + C[..., None]
    clearance = d[..., 2] - plane
    support = clearance <= tolerance_m
    z = -C
    wx, wy = -B[..., None], A[..., None]
    turn = np.empty(f.shape)  # ω × f
    np.multiply(wy, f[..., 2], out=turn[..., 0])
    np.multiply(-wx, f[..., 2], out=turn[..., 1])
    np.subtract(wx * f[..., 1], wy * f[..., 0], out=turn[..., 2])
    f += turn
    if with_margin:  # the COM moves by the turn too
        shift = np.empty(com_xy.shape)
        np.multiply(A, com[2], out=shift[..., 0])
        np.multiply(B, com[2], out=shift[..., 1])
        margin = np.asarray(stability_margin(f[..., :2], support, com_xy + shift))
    else:
        margin = np.full(z.shape, np.nan)
    return Rest(z, z - below, roll, pitch, support, margin, g, clearance, f)


def _rest_one(
    feet: FloatArray,
    pa: FloatArray,
    ground: Ground,
    roll: FloatArray,
    pitch: FloatArray,
    com: FloatArray,
    tolerance_m: float,
    with_margin: bool,
) -> Rest:
    """:func:`rest_on_ground_unchecked` for one robot (feet (6, 3), pose (3,)), the
    scalars as plain floats:
    the same operations in the same order, so the same answer to the bit, without
    numpy's cost on arrays of six."""
    px, py, yaw = pa.tolist()
    c, s = math.cos(yaw), math.sin(yaw)  # _yaw_cs, as floats (math's are numpy's to the bit)
    for i in range(REST_ITERATIONS + 1):
        # The feet in the heading frame (tilted by the roll and pitch, not the yaw).
        R = _rotation_rpy_scalar(float(roll), float(pitch), 0.0)  # rotation_rpy's
        fl = np.einsum("...ij,...kj->...ki", R, feet).tolist()
        # One question to the ground: the six feet and, last, the body centre (0, 0).
        wx = [px + c * fx - s * fy for fx, fy, _ in fl]
        wy = [py + s * fx + c * fy for fx, fy, _ in fl]
        wx.append(px + c * 0.0 - s * 0.0)
        wy.append(py + s * 0.0 + c * 0.0)
        g = np.asarray(ground(np.array(wx), np.array(wy)), dtype=np.float64)
        if g.shape != (7,):
            g = np.broadcast_to(g, (7,))
        gl = g.tolist()
        # d = (x, y, z − g): the feet's heights above the ground under them.
        x, y, fz = zip(*fl, strict=True)
        z = [a - b for a, b in zip(fz, gl, strict=False)]
        com_h = R @ com  # the COM in the heading frame
        cx, cy, _ = com_h.tolist()
        abc = _facet_one(x, y, z, cx, cy)
        if abc is None:  # no facet, or NaN: the general rules
            fA, fB, fC = _facet(np.array([x, y, z]).T, com_h[:2])
            abc = (float(fA), float(fB), float(fC))
        A, B, C = abc
        # Turn by ω = (−B, A) about the heading frame's x, y axes; keep only the tilt.
        r20, r21, r22 = (_rotation_rpy_scalar(-B, A, 0.0) @ R)[2].tolist()
        pitch = np.arctan2(-r20, np.hypot(r21, r22))
        roll = np.arctan2(r21, r22)
        if i == REST_ITERATIONS or (abs(A) < REST_LINEAR_RAD and abs(B) < REST_LINEAR_RAD):
            break
    # The last turn, to first order: each point d lowered by its height above the
    # facet's plane, and the feet moved by ω × f (see rest_on_ground_unchecked).
    clearance = [zk - (A * xk + B * yk + C) for xk, yk, zk in zip(x, y, z, strict=True)]
    wxt, wyt = -B, A
    feet_heading = np.array(
        [[fx + wyt * fz, fy + -wxt * fz, fz + (wxt * fy - wyt * fx)] for fx, fy, fz in fl]
    )
    clear = np.array(clearance)
    support = clear <= tolerance_m
    zm = np.float64(-C)
    if with_margin:  # the COM moves by the turn too
        shift = np.array([A * com[2], B * com[2]])
        margin = np.asarray(stability_margin(feet_heading[:, :2], support, com_h[:2] + shift))
    else:
        margin = np.array(np.nan)
    return Rest(zm, zm - g[6], roll, pitch, support, margin, g[:6], clear, feet_heading)
