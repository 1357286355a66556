"""Kinematics of the hexapod: pure functions on numpy arrays (no state, no pymunk, no
matplotlib).

- :mod:`~hexakit.kinematics.dh` -- Eq. 1-2: the DH link transform and chain product.
- :mod:`~hexakit.kinematics.leg` -- Table 1: one leg's FK, analytic IK (Eq. 4-10),
  Jacobian, reach, joint limits and workspace. Its docstring draws the conventions.
- :mod:`~hexakit.kinematics.body` -- the 18-joint robot and its body pose.

Every function takes SI units and radians, says its frame, and broadcasts over
leading axes: joint angles are ``(..., 3)`` for a leg and ``(..., 6, 3)`` for the
robot, points ``(..., 3)``.
"""

from hexakit.errors import InputError, JointLimitError, UnreachableError
from hexakit.geometry import DHTable, HexapodGeometry, LegGeometry, phantomx
from hexakit.kinematics.body import (
    body_to_leg,
    body_to_world,
    leg_mount_transforms,
    leg_to_body,
    neutral_feet,
    pose_matrix,
    robot_fk,
    robot_ik,
    robot_ik_reach,
    robot_joint_frames,
    robot_points,
    rotation_rpy,
    world_to_body,
)
from hexakit.kinematics.dh import dh_chain, dh_frames, dh_transform
from hexakit.kinematics.leg import (
    leg_fk,
    leg_ik,
    leg_jacobian,
    leg_points,
    reachable,
    sample_workspace,
    within_limits,
)

__all__ = [
    "DHTable",
    "HexapodGeometry",
    "InputError",
    "JointLimitError",
    "LegGeometry",
    "UnreachableError",
    "body_to_leg",
    "body_to_world",
    "dh_chain",
    "dh_frames",
    "dh_transform",
    "leg_fk",
    "leg_ik",
    "leg_jacobian",
    "leg_mount_transforms",
    "leg_points",
    "leg_to_body",
    "neutral_feet",
    "phantomx",
    "pose_matrix",
    "reachable",
    "robot_fk",
    "robot_ik",
    "robot_ik_reach",
    "robot_joint_frames",
    "robot_points",
    "rotation_rpy",
    "sample_workspace",
    "within_limits",
    "world_to_body",
]
