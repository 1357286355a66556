"""Kinematics of the hexapod: pure functions on numpy arrays (no state, no pymunk, no
matplotlib).

- :mod:`~hexakit.kinematics.dh` -- Eq. 1-2: the DH link transform and chain product.
- :mod:`~hexakit.kinematics.leg` -- Table 1: one leg's FK, analytic IK (Eq. 4-10),
  Jacobian, reach, joint limits and workspace. Its docstring draws the conventions.
- :mod:`~hexakit.kinematics.body` -- the 18-joint robot and its body pose.
- :mod:`~hexakit.kinematics.support` -- support polygon and static stability margin.
- :mod:`~hexakit.kinematics.contact` -- how the body rests on its feet and the ground:
  the supporting feet, height, roll, pitch and margin.
- :mod:`~hexakit.kinematics.odometry` -- the body's planar motion from its supporting
  feet, and the plane through some feet.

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
    robot_within_limits,
    rotation_rpy,
    world_to_body,
)
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M, Rest, rest_on_ground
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
from hexakit.kinematics.odometry import fit_rigid_2d, plane_height_roll_pitch
from hexakit.kinematics.support import stability_margin, support_polygon

__all__ = [
    "CONTACT_TOLERANCE_M",
    "DHTable",
    "HexapodGeometry",
    "InputError",
    "JointLimitError",
    "LegGeometry",
    "Rest",
    "UnreachableError",
    "body_to_leg",
    "body_to_world",
    "dh_chain",
    "dh_frames",
    "dh_transform",
    "fit_rigid_2d",
    "leg_fk",
    "leg_ik",
    "leg_jacobian",
    "leg_mount_transforms",
    "leg_points",
    "leg_to_body",
    "neutral_feet",
    "phantomx",
    "plane_height_roll_pitch",
    "pose_matrix",
    "reachable",
    "rest_on_ground",
    "robot_fk",
    "robot_ik",
    "robot_ik_reach",
    "robot_joint_frames",
    "robot_points",
    "robot_within_limits",
    "rotation_rpy",
    "sample_workspace",
    "stability_margin",
    "support_polygon",
    "within_limits",
    "world_to_body",
]
