"""The 18-joint robot: body pose, leg frames in the body, whole-robot FK and IK.

Frames (REP 103)
----------------
- world: z up, x and y on the ground; yaw counter-clockwise positive.
- body: origin at the body centre, x forward, y left, z up.
- leg i: the DH base frame of Table 1 for leg i, at ``geometry.mounts[i]`` in the body,
  turned by ``geometry.mount_yaw[i]`` about body z (see :mod:`hexakit.geometry`).

A body pose is a ``(..., 6)`` array ``(x, y, z, roll, pitch, yaw)``: metres, world
frame, and radians. The rotation is ``R = Rz(yaw) · Ry(pitch) · Rx(roll)`` (REP 103's
fixed-axis roll, pitch, yaw: roll about world x first, then pitch about world y, then
yaw about world z). ``T_world_body`` is the pose of the body in the world, and
``p_world = R · p_body + (x, y, z)``.

The paper's body movements (yaw, pitch, roll, shift and height with the feet planted)
are one call: keep the feet fixed in the world and change the pose given to
:func:`robot_ik`.

:func:`body_band` is the z-extent of the body plate and upper legs in the world: what
the world's obstacles meet (the loop's and the scenario checks' one home for it).
"""

from __future__ import annotations

import functools
import math
import weakref
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit._validate import as_float_array
from hexakit.errors import InputError, JointLimitError, UnreachableError
from hexakit.geometry import JOINT_NAMES, LEG_NAMES, LEG_PLACES, HexapodGeometry, LegGeometry
from hexakit.kinematics.dh import dh_frames
from hexakit.kinematics.leg import (
    REACH_TOLERANCE,
    Links,
    _ik_angles,
    _leg_fk,
    _leg_ik_reach,
    _leg_points,
    _reach_terms,
    _solvable,
    _unreachable_message,
)

FloatArray = NDArray[np.float64]


def rotation_rpy(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> FloatArray:
    """Rotation matrix ``Rz(yaw) · Ry(pitch) · Rx(roll)`` (REP 103), arguments broadcast.

    Parameters
    ----------
    roll, pitch, yaw : array_like, radians

    Returns
    -------
    (..., 3, 3) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> (rotation_rpy(0.0, 0.0, np.pi / 2) @ [1.0, 0.0, 0.0]).round(12)   # yaw turns x to y
    array([0., 1., 0.])
    """
    if _is_scalar(roll) and _is_scalar(pitch) and _is_scalar(yaw):
        # One pose: plain floats are several times faster (math.cos and math.sin are
        # numpy's to the bit).
        return _rotation_rpy_scalar(float(roll), float(pitch), float(yaw))  # type: ignore[arg-type]
    ra, pa, ya = (np.asarray(v, dtype=np.float64) for v in (roll, pitch, yaw))
    if ra.size == pa.size == ya.size == 1:  # one pose in arrays (one robot of a batch)
        one = _rotation_rpy_scalar(float(ra.flat[0]), float(pa.flat[0]), float(ya.flat[0]))
        return one.reshape(*np.broadcast_shapes(ra.shape, pa.shape, ya.shape), 3, 3)
    r, p, y = np.broadcast_arrays(ra, pa, ya)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    R = np.empty((*r.shape, 3, 3))
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def _is_scalar(v: ArrayLike) -> bool:
    """A plain number or a 0-d array (not a sequence)."""
    return isinstance(v, float | int) or (isinstance(v, np.ndarray) and v.ndim == 0)


def _rotation_rpy_scalar(r: float, p: float, y: float) -> FloatArray:
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    R = np.array(
        [
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        ]
    )
    return R.reshape(3, 3)


def rotate_points(R: FloatArray, points: FloatArray) -> FloatArray:
    """``R · p`` for every point: rotations ``(..., 3, 3)``, points ``(..., k, 3)``.

    ``x'_i = R_i0·x + R_i1·y + R_i2·z`` as a product and a sum over three terms, in that
    order for any batch shape, so a robot's points get the same bits whether it is
    stepped alone or among many (a matrix product may take another summation order, with
    fused multiply-adds, for another batch shape)."""
    R = R[..., None, :, :]  # (..., 1, 3, 3): the same rotation for every point
    return np.asarray(
        R[..., 0] * points[..., 0, None]
        + R[..., 1] * points[..., 1, None]
        + R[..., 2] * points[..., 2, None]
    )


def unrotate_points(R: FloatArray, points: FloatArray) -> FloatArray:
    """``Rᵀ · p`` for every point (the inverse of :func:`rotate_points`), summed in the
    same fixed order."""
    R = R[..., None, :, :]  # x'_j = R_0j·x + R_1j·y + R_2j·z
    return np.asarray(
        R[..., 0, :] * points[..., 0, None]
        + R[..., 1, :] * points[..., 1, None]
        + R[..., 2, :] * points[..., 2, None]
    )


def pose_matrix(pose: ArrayLike) -> FloatArray:
    """``T_world_body`` from a body pose ``(..., 6)`` = (x, y, z [m], roll, pitch, yaw [rad]).

    Returns
    -------
    (..., 4, 4) ndarray, homogeneous transform

    Examples
    --------
    >>> pose_matrix([1.0, 2.0, 0.1, 0.0, 0.0, 0.0])[:3, 3]
    array([1. , 2. , 0.1])
    """
    pa = as_float_array(pose, "pose", "pose_matrix", (6,))
    T = np.zeros((*pa.shape[:-1], 4, 4))
    T[..., :3, :3] = rotation_rpy(pa[..., 3], pa[..., 4], pa[..., 5])
    T[..., :3, 3] = pa[..., :3]
    T[..., 3, 3] = 1.0
    return T


def _mount_terms(geometry: HexapodGeometry) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(mounts (6, 3), cos(mount_yaw) (6,), sin(mount_yaw) (6,)), cached on the geometry."""
    c, s = geometry.mount_cos_sin
    return geometry.mount_array, c, s


def leg_mount_transforms(geometry: HexapodGeometry) -> FloatArray:
    """``T_body_leg`` for the six legs: the pose of each leg frame in the body frame.

    Returns
    -------
    (6, 4, 4) ndarray
        A rotation by ``mount_yaw`` about body z and a translation to ``mounts``.
    """
    mounts, c, s = _mount_terms(geometry)
    T = np.zeros((6, 4, 4))
    T[:, 0, 0], T[:, 0, 1] = c, -s
    T[:, 1, 0], T[:, 1, 1] = s, c
    T[:, 2, 2] = 1.0
    T[:, :3, 3] = mounts
    T[:, 3, 3] = 1.0
    return T


def body_to_leg(points: ArrayLike, geometry: HexapodGeometry) -> FloatArray:
    """Points ``(..., 6, 3)`` in the body frame (one per leg) → each in its own leg frame.

    ``p_leg = Rz(−mount_yaw) · (p_body − mount)``; metres.
    """
    return _body_to_leg(as_float_array(points, "points", "body_to_leg", (6, 3)), geometry)


def _body_to_leg(pb: FloatArray, geometry: HexapodGeometry) -> FloatArray:
    mounts, c, s = _mount_terms(geometry)
    d = pb - mounts
    out = np.empty_like(d)
    x, y = out[..., 0], out[..., 1]
    np.multiply(c, d[..., 0], out=x)
    x += s * d[..., 1]  # c·dx + s·dy
    np.multiply(c, d[..., 1], out=y)
    y -= s * d[..., 0]  # c·dy − s·dx
    out[..., 2] = d[..., 2]
    return out


def leg_to_body(points: ArrayLike, geometry: HexapodGeometry) -> FloatArray:
    """Points ``(..., 6, 3)`` each in its own leg frame → the body frame (metres).

    The inverse of :func:`body_to_leg`. A ``(..., 6, k, 3)`` array (k points per leg)
    is accepted too.
    """
    pl = np.asarray(points, dtype=np.float64)
    if pl.ndim >= 3 and pl.shape[-3:-1] != (6, 3) and pl.shape[-3] == 6:
        return _leg_to_body_points(pl, geometry)
    pl = as_float_array(pl, "points", "leg_to_body", (6, 3))
    mounts, c, s = _mount_terms(geometry)
    return _leg_to_body(pl, mounts, c, s)


def _leg_to_body_points(pl: FloatArray, geometry: HexapodGeometry) -> FloatArray:
    """:func:`leg_to_body` of ``(..., 6, k, 3)`` points (k per leg), no checks."""
    mounts, c, s = _mount_terms(geometry)
    return _leg_to_body(pl, mounts[:, None, :], c[:, None], s[:, None])


def _leg_to_body(pl: FloatArray, mounts: FloatArray, c: FloatArray, s: FloatArray) -> FloatArray:
    """Leg-frame points ``pl`` (..., 6, 3) or (..., 6, k, 3) → body frame; ``mounts``,
    ``c``, ``s`` shaped to broadcast into ``pl`` (so the result has its shape)."""
    out = np.empty(pl.shape)
    out[..., 0] = c * pl[..., 0] - s * pl[..., 1]
    out[..., 1] = s * pl[..., 0] + c * pl[..., 1]
    out[..., 2] = pl[..., 2]
    out += mounts
    return out


def body_to_world(points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Points ``(..., k, 3)`` in the body frame → world frame for a pose ``(..., 6)``."""
    pa = as_float_array(pose, "pose", "body_to_world", (6,))
    pts = np.asarray(points, dtype=np.float64)
    R = rotation_rpy(pa[..., 3], pa[..., 4], pa[..., 5])
    return np.asarray(pts @ np.swapaxes(R, -1, -2) + pa[..., None, :3])  # rows: R·p + t


def world_to_body(points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Points ``(..., k, 3)`` in the world frame → body frame for a pose ``(..., 6)``."""
    pa = as_float_array(pose, "pose", "world_to_body", (6,))
    return _world_to_body(np.asarray(points, dtype=np.float64), pa)


def _world_to_body(pts: FloatArray, pa: FloatArray) -> FloatArray:
    R = rotation_rpy(pa[..., 3], pa[..., 4], pa[..., 5])
    return np.asarray((pts - pa[..., None, :3]) @ R)  # rows: Rᵀ·(p − t)


def neutral_feet(geometry: HexapodGeometry) -> FloatArray:
    """The neutral stance: feet ``(6, 3)`` in the body frame, metres.

    Each foot lies ``geometry.neutral_reach`` out from its coxa axis along the leg's
    mount yaw, ``geometry.standing_height`` below the body frame.

    Examples
    --------
    >>> from hexakit.geometry import phantomx
    >>> neutral_feet(phantomx())[1].round(3)      # f2, right middle
    array([ 0.   , -0.215, -0.11 ])
    """
    mounts, c, s = _mount_terms(geometry)
    feet: FloatArray = mounts.copy()
    feet[:, 0] += geometry.neutral_reach * c
    feet[:, 1] += geometry.neutral_reach * s
    feet[:, 2] = mounts[:, 2] - geometry.standing_height
    return feet


def _links(geometry: HexapodGeometry) -> tuple[Links, Links, Links]:
    """(Lc, Lf, Lt) of the six legs: floats when the legs are alike, else ``(6,)`` arrays."""
    if geometry.uniform_legs:
        leg = geometry.legs[0]
        return leg.coxa, leg.femur, leg.tibia
    lengths = geometry.link_lengths
    return lengths[:, 0], lengths[:, 1], lengths[:, 2]


def robot_leg_fk(q: ArrayLike, geometry: HexapodGeometry) -> FloatArray:
    """Feet ``(..., 6, 3)`` in each leg's own frame (metres) from joint angles ``(..., 6, 3)``
    (radians): :func:`~hexakit.kinematics.leg.leg_fk` of the six legs in one call."""
    return _leg_fk(as_float_array(q, "q", "robot_fk", (6, 3)), *_links(geometry))


def robot_fk(q: ArrayLike, geometry: HexapodGeometry, pose: ArrayLike | None = None) -> FloatArray:
    """Forward kinematics of all 18 joints: the six feet.

    Parameters
    ----------
    q : (..., 6, 3) array_like, radians
        Joint angles, legs in :data:`~hexakit.geometry.LEG_NAMES` order.
    geometry : HexapodGeometry
    pose : (..., 6) array_like, optional
        Body pose (x, y, z [m], roll, pitch, yaw [rad]) in the world. Without it the feet
        are returned in the body frame.

    Returns
    -------
    (..., 6, 3) ndarray, metres
        Feet in the world frame (or the body frame when ``pose`` is None).

    Raises
    ------
    InputError
        ``q`` is not ``(..., 6, 3)`` or holds NaN/infinity.

    Notes
    -----
    :func:`~hexakit.kinematics.leg.leg_fk` of each leg, then :func:`leg_to_body`; the
    input is checked once. One call serves one robot ``(6, 3)`` or N robots
    ``(N, 6, 3)`` alike, and the N results equal N single calls exactly.
    """
    p_leg = robot_leg_fk(q, geometry)
    mounts, c, s = _mount_terms(geometry)  # leg → body, as in leg_to_body
    feet_body = np.empty_like(p_leg)
    x, y = feet_body[..., 0], feet_body[..., 1]
    np.multiply(c, p_leg[..., 0], out=x)
    x -= s * p_leg[..., 1]
    x += mounts[:, 0]
    np.multiply(s, p_leg[..., 0], out=y)
    y += c * p_leg[..., 1]
    y += mounts[:, 1]
    np.add(p_leg[..., 2], mounts[:, 2], out=feet_body[..., 2])
    return feet_body if pose is None else body_to_world(feet_body, pose)


def robot_points(
    q: ArrayLike, geometry: HexapodGeometry, pose: ArrayLike | None = None
) -> FloatArray:
    """Every joint point of every leg: ``(..., 6, 4, 3)`` metres.

    For each leg the rows are the coxa, the femur joint, the knee and the foot, in the
    world frame (or the body frame when ``pose`` is None). This is what a 3D view draws.
    In the body frame the feet, ``[..., 3, :]``, are :func:`robot_fk`'s to the bit: one
    call gives a loop both.
    """
    qa = as_float_array(q, "q", "robot_points", (6, 3))
    body = _leg_to_body_points(_leg_points(qa, *_links(geometry)), geometry)
    if pose is None:
        return body
    shape = body.shape
    flat = body.reshape((*shape[:-3], 24, 3))
    return body_to_world(flat, pose).reshape(shape)


def robot_joint_frames(
    q: ArrayLike, geometry: HexapodGeometry, pose: ArrayLike | None = None
) -> FloatArray:
    """Every DH frame of every leg: ``(..., 6, 4, 4, 4)`` homogeneous transforms.

    ``[..., i, k]`` is the pose of DH frame k (0 = coxa/leg base, 1 = femur joint,
    2 = knee, 3 = foot) of leg i in the world (or body, when ``pose`` is None):
    ``T_world_body · T_body_leg · T_leg_k``.
    """
    qa = as_float_array(q, "q", "robot_joint_frames", (6, 3))
    T_body_leg = leg_mount_transforms(geometry)
    frames = np.stack(
        [dh_frames(qa[..., i, :], leg.dh_table()) for i, leg in enumerate(geometry.legs)],
        axis=-4,
    )  # (..., 6, 4, 4, 4)
    frames = T_body_leg[:, None] @ frames
    if pose is None:
        return frames
    T_world_body = pose_matrix(pose)
    return np.asarray(T_world_body[..., None, None, :, :] @ frames)


def robot_ik(
    feet: ArrayLike,
    geometry: HexapodGeometry,
    pose: ArrayLike | None = None,
    *,
    check_limits: bool = False,
) -> FloatArray:
    """Inverse kinematics of all 18 joints: joint angles that put the six feet at ``feet``.

    Parameters
    ----------
    feet : (..., 6, 3) array_like, metres
        Foot targets in the world frame when ``pose`` is given, else in the body frame.
    geometry : HexapodGeometry
    pose : (..., 6) array_like, optional
        Body pose in the world. Planted feet and a new pose give the body movements.
    check_limits : bool, default False
        Raise :class:`~hexakit.errors.JointLimitError` for a solution past a joint limit.

    Returns
    -------
    (..., 6, 3) ndarray, radians
        Knee-up joint angles (coxa, femur, tibia) for each leg.

    Raises
    ------
    UnreachableError
        A foot is out of its leg's reach; the message names the leg.

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import phantomx
    >>> robot = phantomx()
    >>> q = robot_ik(neutral_feet(robot), robot)
    >>> np.degrees(q[0]).round(1)                # f1 in the neutral stance
    array([   0. ,   25.1, -113.7])
    >>> stand = np.array([0.0, 0.0, robot.standing_height, 0.0, 0.0, 0.0])
    >>> planted = robot_fk(q, robot, stand)       # feet on the ground, world frame
    >>> robot_ik(planted, robot, stand + [0.0, 0.0, 0.2, 0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    hexakit.errors.UnreachableError: robot_ik: leg f1 (right front): foot target ...
    """
    p_leg = _feet_in_legs(feet, geometry, pose, "robot_ik")
    lc, lf, lt = _links(geometry)
    h, L_sq, cos_phi = _reach_terms(p_leg, lc, lf, lt)
    if p_leg.size:
        worst = float(np.abs(cos_phi).max())
        if not worst <= 1.0 + REACH_TOLERANCE or float(L_sq.min()) <= 0.0:
            idx = _first_false(_solvable(L_sq, cos_phi))
            message = _unreachable_message(p_leg[idx], (), geometry.legs[idx[-1]])
            detail = message.split(" is out of reach", 1)[-1]
            point = ", ".join(f"{v:.4f}" for v in p_leg[idx])
            raise UnreachableError(
                f"robot_ik: leg {_leg_label(idx)}: foot target ({point}) m in the leg frame "
                f"is out of reach{detail}"
            )
    q = _ik_angles(p_leg, h, L_sq, cos_phi, lf, lt)
    if check_limits:
        ok = _within_limits(q, geometry, 0.0)
        if not ok.all():
            idx = _first_false(ok)
            j, leg = _first_past_limit(q[idx], geometry.legs[idx[-1]]), idx[-1]
            lo, hi = np.degrees(geometry.legs[leg].limits[j])
            raise JointLimitError(
                f"robot_ik: leg {_leg_label(idx)} needs the {JOINT_NAMES[j]} at "
                f"{np.degrees(q[idx][j]):.2f} deg, past its limits [{lo:.1f}, {hi:.1f}] deg"
            )
    return q


def robot_ik_reach(
    feet: ArrayLike,
    geometry: HexapodGeometry,
    pose: ArrayLike | None = None,
    *,
    reach_margin_m: ArrayLike = 0.0,
    check_limits: bool = False,
    limit_margin_rad: float = 0.0,
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Inverse kinematics of all 18 joints that reports each leg's reach instead of raising.

    The same solution as :func:`robot_ik` (the same equations, Eq. 4-10, knee up),
    with a mask of the legs that can take it: for a gait that checks its foot targets
    and for a planner that asks "can the robot stand there?".

    Parameters
    ----------
    feet : (..., 6, 3) array_like, metres
        Foot targets in the world frame when ``pose`` is given, else in the body frame.
    geometry : HexapodGeometry
    pose : (..., 6) array_like, optional
        Body pose in the world: (x, y, z [m], roll, pitch, yaw [rad]).
    reach_margin_m : float or (6,) array_like, metres, default 0
        Keep this far inside each leg's reach: reachable needs
        |Lf − Lt| + margin ≤ L ≤ Lf + Lt − margin (L of Eq. 9). 0 is :func:`robot_ik`'s
        own test.
    check_limits : bool, default False
        Also require every joint of the leg within its limits, narrowed by
        ``limit_margin_rad`` (radians) at both ends.
    limit_margin_rad : float, radians, default 0

    Returns
    -------
    q : (..., 6, 3) ndarray, radians
        The knee-up angles (coxa, femur, tibia) of every leg whose foot target is within
        its reach (also those past the margins or limits); NaN where the target is
        beyond the reach, where no angles exist.
    reachable : (..., 6) bool ndarray
        True where the leg can take its target: within the reach (and the margins, and
        with ``check_limits`` the limits). Where True, ``robot_fk(q)`` puts the foot on
        the target (to rounding); with no margins and no limits, False exactly where
        :func:`robot_ik` would raise :class:`~hexakit.errors.UnreachableError`.

    Raises
    ------
    InputError
        ``feet`` (or ``pose``) of the wrong shape or not finite, or a negative margin.

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import phantomx
    >>> robot = phantomx()
    >>> feet = neutral_feet(robot)
    >>> feet[0, 0] += 0.3                       # f1's target 30 cm farther forward
    >>> q, ok = robot_ik_reach(feet, robot)
    >>> ok
    array([False,  True,  True,  True,  True,  True])
    >>> bool(np.isnan(q[0]).all()), np.degrees(q[1]).round(1)
    (True, array([   0. ,   25.1, -113.7]))
    """
    p_leg = _feet_in_legs(feet, geometry, pose, "robot_ik_reach")
    reach_sq = _reach_bounds_sq(geometry, np.asarray(reach_margin_m, dtype=np.float64))
    if not (math.isfinite(limit_margin_rad) and limit_margin_rad >= 0):
        raise InputError(
            "robot_ik_reach: limit_margin_rad must be a non-negative angle in radians, "
            f"got {limit_margin_rad!r}"
        )
    q, ok = _leg_ik_reach(p_leg, *_links(geometry), reach_sq)
    if check_limits:
        ok &= _within_limits(q, geometry, limit_margin_rad)
    return q, ok


def robot_within_limits(
    q: ArrayLike, geometry: HexapodGeometry, margin_rad: float = 0.0
) -> NDArray[np.bool_]:
    """Which legs have every joint within its limits, narrowed by ``margin_rad`` at both ends.

    Parameters
    ----------
    q : (..., 6, 3) array_like, radians
        Joint angles (NaN angles are not within their limits).
    geometry : HexapodGeometry
    margin_rad : float, radians, default 0

    Returns
    -------
    (..., 6) bool ndarray

    Examples
    --------
    >>> from hexakit.geometry import phantomx
    >>> robot = phantomx()
    >>> q = robot_ik(neutral_feet(robot), robot)
    >>> q[2, 2] = 0.3                                # r3's knee bent down: past its limit
    >>> robot_within_limits(q, robot)
    array([ True,  True, False,  True,  True,  True])
    """
    try:
        qa = np.asarray(q, dtype=np.float64)
    except (TypeError, ValueError):
        qa = as_float_array(q, "q", "robot_within_limits", (6, 3))  # raises, with the message
    if qa.ndim < 2 or qa.shape[-2:] != (6, 3):
        as_float_array(qa, "q", "robot_within_limits", (6, 3))  # raises, with the message
    if not (isinstance(margin_rad, int | float) and math.isfinite(margin_rad)):
        raise InputError(
            f"robot_within_limits: margin_rad must be an angle in radians, got {margin_rad!r}"
        )
    return _within_limits(qa, geometry, margin_rad)


def _feet_in_legs(
    feet: ArrayLike, geometry: HexapodGeometry, pose: ArrayLike | None, where: str
) -> FloatArray:
    """Validated foot targets (world frame with ``pose``, else body) in each leg's frame."""
    fa = as_float_array(feet, "feet", where, (6, 3))
    if pose is not None:
        fa = _world_to_body(fa, as_float_array(pose, "pose", where, (6,)))
    return _body_to_leg(fa, geometry)


def _within_limits(
    q: FloatArray, geometry: HexapodGeometry, margin_rad: float
) -> NDArray[np.bool_]:
    """(..., 6): every joint of the leg within its limits narrowed by ``margin_rad``
    (NaN angles are not)."""
    memo = _memo(geometry)
    key = ("limits", margin_rad)
    bounds = memo.get(key)
    if bounds is None:
        lim = _leg_limits(geometry)
        lo, hi = lim[..., 0] + margin_rad, lim[..., 1] - margin_rad
        lo.flags.writeable = hi.flags.writeable = False
        bounds = memo[key] = (lo, hi)
    inside = (q >= bounds[0]) & (q <= bounds[1])
    return np.asarray(inside.all(axis=-1))


def _reach_bounds_sq(
    geometry: HexapodGeometry, margin: FloatArray
) -> tuple[FloatArray, FloatArray] | None:
    """(lo², hi²), m², of L (Eq. 9) narrowed by ``margin`` (metres, () or (6,)):
    |Lf − Lt| + margin ≤ L ≤ Lf + Lt − margin; None for no margin. Checked and made once
    per geometry and margin."""
    memo = _memo(geometry)
    key = ("reach", margin.shape, margin.tobytes())
    if key in memo:
        found: tuple[FloatArray, FloatArray] | None = memo[key]
        return found
    if margin.shape not in ((), (6,)) or not float(margin.min()) >= 0 or margin.max() == math.inf:
        raise InputError(
            "robot_ik_reach: reach_margin_m must be a non-negative length in metres, one "
            f"or one per leg (6,), got {margin!r}"
        )
    bounds = None
    if margin.any():  # lo + margin <= L <= hi - margin, compared as squares
        lengths = geometry.link_lengths
        lo = np.abs(lengths[:, 1] - lengths[:, 2]) + margin
        hi = lengths[:, 1] + lengths[:, 2] - margin
        lo_sq, hi_sq = lo * lo, hi * hi
        lo_sq.flags.writeable = hi_sq.flags.writeable = False
        bounds = (lo_sq, hi_sq)
    memo[key] = bounds
    return bounds


_MEMO: dict[int, tuple[weakref.ref[HexapodGeometry], dict[object, Any]]] = {}


def _memo(geometry: HexapodGeometry) -> dict[object, Any]:
    """A cache of arrays derived from ``geometry`` (frozen), dropped with the geometry."""
    entry = _MEMO.get(id(geometry))
    if entry is not None and entry[0]() is geometry:
        return entry[1]
    key = id(geometry)
    memo: dict[object, Any] = {}
    _MEMO[key] = (weakref.ref(geometry, lambda _: _MEMO.pop(key, None)), memo)
    return memo


def _leg_limits(geometry: HexapodGeometry) -> FloatArray:
    """The six legs' joint limits, a read-only (6, 3, 2) array of (min, max) radians,
    made once per geometry (the geometry is frozen)."""
    memo = _memo(geometry)
    lim: FloatArray | None = memo.get("limits")
    if lim is None:
        lim = np.stack([leg.limits for leg in geometry.legs])
        lim.flags.writeable = False
        memo["limits"] = lim
    return lim


def _first_false(mask: NDArray[np.bool_]) -> tuple[int, ...]:
    return tuple(int(v) for v in np.argwhere(~mask)[0])


def _first_past_limit(q: FloatArray, leg: LegGeometry) -> int:
    lim = leg.limits
    return int(np.argmax((q < lim[:, 0]) | (q > lim[:, 1])))


def _leg_label(idx: tuple[int, ...]) -> str:
    """'f2 (right middle)', with the batch index when there is one."""
    batch, leg = idx[:-1], idx[-1]
    where = f" at batch index {list(batch)}" if batch else ""
    return f"{LEG_NAMES[leg]} ({LEG_PLACES[leg]}){where}"


# ------------------------------------------------------------ the body's height band
def body_band(
    geometry: HexapodGeometry,
    z_m: float,
    roll: float,
    pitch: float,
    leg_points: FloatArray | None = None,
) -> tuple[float, float]:
    """The body's z-extent (z_low, z_high), metres, world frame: its plate and upper legs.

    The plate is the geometry's outline, ``body_thickness_m`` thick, centred on the body
    origin at height ``z_m``, tilted by ``roll`` and ``pitch`` (rad); with ``leg_points``
    (the ``(6, 4, 3)`` body-frame joint points of :func:`robot_points`) the coxa, femur
    and knee joints count too (the knees ride above the plate). The band runs from the
    lowest of these points to the highest. An obstacle whose z-range misses it passes
    under or over the body (the world's rule: :meth:`hexakit.world.World.set_robot_band`);
    the feet and shins are the footholds' business
    (:meth:`hexakit.world.World.foot_blocked`).
    """
    points = None if leg_points is None else np.asarray(leg_points, dtype=np.float64)
    lo, hi = band_of_points(plate_corners(geometry), z_m, roll, pitch, points)
    return float(lo), float(hi)


def band_of_points(
    plate: FloatArray,
    z_m: ArrayLike,
    roll: ArrayLike,
    pitch: ArrayLike,
    leg_points: FloatArray | None,
) -> tuple[FloatArray, FloatArray]:
    """:func:`body_band` from the plate's corners (:func:`plate_corners`), unchecked (the
    loop's form), for one robot (``z_m``, ``roll``, ``pitch`` numbers, ``leg_points``
    (6, 4, 3)) or many (``(N,)`` and ``(N, 6, 4, 3)``): (z_low, z_high), each ``()`` or
    ``(N,)``, m.

    A body point's world height above the origin is the third row of R(roll, pitch, 0)
    applied to it, written out element by element (each robot's bits are its own)."""
    za = np.asarray(z_m, dtype=np.float64)
    r = rotation_rpy(roll, pitch, 0.0)[..., 2, :]  # (..., 3)
    corners = np.broadcast_to(plate, (*za.shape, *plate.shape))
    if leg_points is not None:
        legs = leg_points[..., :3, :].reshape(*za.shape, -1, 3)
        corners = np.concatenate([corners, legs], axis=-2)
    r0, r1, r2 = r[..., 0, None], r[..., 1, None], r[..., 2, None]
    z = corners[..., 0] * r0 + corners[..., 1] * r1 + corners[..., 2] * r2
    z += za[..., None]
    return z.min(axis=-1), z.max(axis=-1)


@functools.lru_cache(maxsize=8)
def plate_corners(geometry: HexapodGeometry) -> FloatArray:
    """The body plate's corners, ``(2k, 3)`` m, body frame: the outline's k corners at the
    plate's bottom and at its top (read-only; kept per geometry)."""
    half = 0.5 * geometry.body_thickness_m
    corners = np.array([(x, y, dz) for x, y in geometry.outline for dz in (-half, half)])
    corners.setflags(write=False)
    return corners
