"""Following an obstacle's boundary with the side sensors, and leaving it: the routines
``iwa`` and ``bug2`` share.

The robot keeps the obstacle on one side, its front-side readings X1 (45° ahead) and X2
(straight out) at ``follow_distance_m``, walking on. Corners are taken the way a circle
can always take them, by turning in place: when X1 and X2 have passed the end of a face,
walk straight on until the rear-side sensor X3 has passed it too, then turn toward the
obstacle until a side sensor finds its next face.
"""

from __future__ import annotations

import math

from hexakit.gait.command import MotionCommand
from hexakit.iwa.goal import clip, goal_distance, heading_error
from hexakit.iwa.interface import Observation


def follow_boundary(
    wall: tuple[float, float, float],
    side: str,
    range_m: float,
    *,
    follow_distance_m: float,
    speed_mps: float,
    gain_radps_per_m: float,
    max_steer_radps: float,
    corner_turn_radps: float,
) -> MotionCommand:
    """The command that keeps the boundary on ``side`` at ``follow_distance_m``.

    Parameters
    ----------
    wall : (X1, X2, X3), m
        The followed side's readings, front to rear (DL1..DL3 or DR1..DR3).
    side : "left" or "right"
        Where the boundary is.
    range_m : float, m
        The sensors' range: a reading at it sees nothing.
    follow_distance_m : float, m
    speed_mps : float, m/s
        Forward speed along the boundary.
    gain_radps_per_m : float, rad/(s·m)
        Turn rate toward the boundary per metre that min(X1, X2) is beyond the distance.
    max_steer_radps : float, rad/s
        Cap on that steering turn rate.
    corner_turn_radps : float, rad/s
        Turn rate in place round a corner (nothing seen on that side).

    Returns
    -------
    MotionCommand
        Body frame (REP 103): ``wz`` > 0 turns left.
    """
    toward = 1.0 if side == "left" else -1.0  # the sign of a turn toward the boundary
    seen = [d < range_m - 1e-9 for d in wall]
    if not any(seen):  # past the corner: turn toward the obstacle, in place
        return MotionCommand(wz=toward * corner_turn_radps)
    if not seen[0] and not seen[1]:  # the front of the body is past the face: walk on
        return MotionCommand(vx=speed_mps)
    near = min(wall[0], wall[1])
    wz = toward * gain_radps_per_m * (near - follow_distance_m)
    return MotionCommand(vx=speed_mps, wz=clip(wz, -max_steer_radps, max_steer_radps))


def goal_direction_clear(obs: Observation, clear_m: float) -> bool:
    """True when the sensors looking toward the goal see nothing nearer than ``clear_m``
    (or than the goal itself): the straight line to the goal leaves the boundary here.

    Each sensor whose cone (``SensorInfo.cone_rad`` about ``bearing_rad``, body frame)
    holds the goal's bearing must read at least min(``clear_m``, goal distance). No
    sensor covering that bearing (the rear quarter without a rear sensor) is not clear:
    nothing says so. The geometry is the observation's planar sensors'
    (:meth:`~hexakit.iwa.interface.Observation.planar`).
    """
    err = heading_error(obs)
    need = min(clear_m, goal_distance(obs))
    planar = obs.planar()
    covering = [
        d
        for s, d in zip(planar.sensor_geometry(), planar.distances, strict=True)
        if abs(math.remainder(err - s.bearing_rad, math.tau)) <= 0.5 * s.cone_rad + 1e-9
    ]
    return bool(covering) and min(covering) >= need
