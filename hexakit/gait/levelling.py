"""Levelling: the body's height, roll and pitch over the local ground, and its margin.

A layer of the gait (:mod:`hexakit.gait.generator` sequences the layers). The body
keeps the command's height above the **local ground** (the least-squares plane through
the ground under the six feet, at the body centre) and levels itself to that plane:
its roll and pitch follow the plane's, each limited to ``max_level_rad``, with the
command's own offsets on top. Every pose change is slewed (:func:`toward`), and a pose
is applied only when its stability margin (:func:`pose_margin`) is positive.

A pose here is ``(height, roll, pitch, yaw)`` offsets of the body over the walking
frame: metres and radians. Arrays have a leading robot axis ``(N, …)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hexakit.kinematics.body import rotation_rpy
from hexakit.kinematics.odometry import plane_height_roll_pitch
from hexakit.kinematics.support import stability_margin

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_ALL_FEET = np.ones(6, dtype=bool)  # the levelling plane goes through all six
_ALL_FEET.flags.writeable = False


def toward(current: FloatArray, target: FloatArray, max_step: FloatArray | float) -> FloatArray:
    """``current`` moved toward ``target`` by at most ``max_step`` (element by element)."""
    return np.asarray(current + np.minimum(np.maximum(target - current, -max_step), max_step))


def pose_goal(
    offsets: FloatArray,
    feet: FloatArray,
    under: FloatArray,
    ground_z: float,
    max_level_rad: float,
) -> FloatArray:
    """The poses ``(N, 4)`` to slew to: ``offsets`` ``(N, 4)`` over the local ground.

    The local ground is the least-squares plane through the footprint: the feet's xy
    (``feet`` ``(N, 6, 3)``, walking frame) at the ground's height ``under`` them
    ``(N, 6)`` (the stance feet stand on it; under a swinging foot it changes smoothly,
    so the plane does not jump at a tripod switch). The body goes to the offsets' height
    above it at the body centre, and to its roll and pitch (each limited to
    ``max_level_rad``) plus the offsets'. ``ground_z`` is the flat ground's height in the
    walking frame (−standing height). Where the ground under the six feet is level no
    plane is fitted; where the fit fails, the offsets alone.

    Notes
    -----
    The plane's height at the centre is c = −h·√(1 + a² + b²) with a = tan(pitch),
    b = −tan(roll) (:func:`~hexakit.kinematics.odometry.plane_height_roll_pitch`); the
    walking frame over the plane has (roll, pitch), the plane's own are minus those.
    """
    lift = under[:, 0] - ground_z
    fit = ~(under == under[:, :1]).all(axis=-1)  # not level under the feet
    goal: FloatArray = offsets.copy()
    if not np.count_nonzero(fit):  # level ground under every robot's feet: no plane to fit
        goal[:, 0] += lift
        goal[:, 1:3] += 0.0
        return goal
    level_r = np.zeros(len(offsets))
    level_p = np.zeros(len(offsets))
    footprint = feet[fit].copy()
    footprint[..., 2] = under[fit]
    hrp = plane_height_roll_pitch(footprint, _ALL_FEET)
    h, roll, pitch = hrp[:, 0], hrp[:, 1], hrp[:, 2]
    lim = max_level_rad
    level_r[fit] = -np.minimum(np.maximum(roll, -lim), lim)
    level_p[fit] = -np.minimum(np.maximum(pitch, -lim), lim)
    centre = -h * np.sqrt(1.0 + np.tan(pitch) ** 2 + np.tan(roll) ** 2)
    lift[fit] = centre - ground_z  # 0 on flat ground
    goal[:, 0] += lift
    goal[:, 1] += level_r
    goal[:, 2] += level_p
    failed = np.flatnonzero(fit)[~np.isfinite(h)]  # the fit failed: the offsets alone
    goal[failed] = offsets[failed]
    return goal


def pose_margin(pose: FloatArray, down: BoolArray, feet: FloatArray, com: FloatArray) -> FloatArray:
    """Stability margin (m) of poses ``(..., 4)``: the feet ``down`` ``(..., 6)`` of ``feet``
    ``(..., 6, 3)`` (walking frame) and the centre of mass ``com`` (body frame), turned by
    the pose's roll, pitch and yaw, all seen from above (projected along gravity)."""
    R = rotation_rpy(pose[..., 1], pose[..., 2], pose[..., 3])
    com_w = (R[..., :2, :] * com).sum(axis=-1)  # (R·com)[:2], summed in a fixed order
    return np.asarray(stability_margin(feet, down, com_w))
