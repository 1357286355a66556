"""Footholds and feasibility: where a foot may land, and which commands the legs can walk.

A layer of the gait (:mod:`hexakit.gait.generator` sequences the layers).

* **Footholds.** Given ``foothold_ok`` (True where a foot may stand), a foot lifting
  off checks its touch-down point and shortens the step along the way from lift-off
  (to 3/4, 1/2, 1/4 of it, or back to the lift-off point) until the point is allowed
  (:func:`step_fractions`); the check is repeated when the command changes the target.
  The points asked about are where the ground under the touch-down will be when the
  foot lands (:func:`seen_now` moves them back to now).
* **Feasibility.** When a new command arrives, :class:`Feasibility` checks the whole
  stance stroke and the swing apex of every leg against the leg's reach and joint
  limits (with margins; the stroke to 1.5 times its length, for transients) and
  scales the command down until they fit (pose offsets first, by their own factor; a
  raised step height is lowered, by its own). It is a per-robot question asked only
  when a robot's command changes (its search starts from the robot's last scales); the
  stroke and pose checks it makes are pure functions of their arguments, so their
  answers are kept, and robots of one batch share them.

Walking-frame points (metres), arrays with a leading robot axis where batched.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hexakit.gait.command import MotionCommand, ground_motion_inverse, twist_displacement
from hexakit.gait.config import GaitConfig
from hexakit.gait.levelling import pose_margin
from hexakit.gait.swing import cycloid, lift
from hexakit.gait.tables import GaitError
from hexakit.geometry import HexapodGeometry
from hexakit.kinematics.body import neutral_feet, robot_ik_reach, rotation_rpy, unrotate_points
from hexakit.planar import to_body, to_world

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

STEP_SHORTENING = (0.75, 0.5, 0.25, 0.0)
"""The fractions of a step tried, in order, when its touch-down point is not a foothold."""
FOOTHOLD_SHORT_M = 0.01
"""How far short of its target a touch-down is checked too (m): an early touch-down
(within the contact tolerance, where the swing moves slowest) lands a few mm short."""
FOOTHOLD_SAMPLES = 3
"""Points checked along that last stretch of each candidate step."""
_FRACTIONS = np.array((1.0, *STEP_SHORTENING))  # the fractions of a step tried, the whole first
_BACKS = np.linspace(0.0, FOOTHOLD_SHORT_M, FOOTHOLD_SAMPLES)
_STROKE_MEMO_SIZE = 4096  # answers of the stroke check kept (then forgotten at once)
_SWING_U = np.linspace(0.1, 0.9, 9)[:, None, None]  # the stroke check's swing points' progress
_SWING_S = cycloid(_SWING_U)  # the horizontal profile at those points
_SWING_U.flags.writeable = _SWING_S.flags.writeable = False

BatchQuery = Callable[[IntArray, FloatArray], NDArray[np.generic]]
"""A question about points of several robots: ``query(rows, xy)``, ``rows`` ``(m,)`` the
robots' indices, ``xy`` ``(m, k, 2)`` walking-frame points (m) of each → ``(m, k)``."""


def seen_now(twist: FloatArray, points: FloatArray, t_left: FloatArray) -> FloatArray:
    """Where ground points that will be at walking-frame ``points`` ``(m, k, 2)`` in
    ``t_left`` ``(m,)`` seconds are now, the body going on at ``twist`` ``(m, 3)``: what to
    ask the ground and the footholds about a touch-down point (the inverse of the
    stance flow, :func:`~hexakit.gait.command.ground_motion_inverse`, per row)."""
    moves = twist_displacement(twist[:, 0], twist[:, 1], twist[:, 2], t_left)  # (m, 3)
    return to_world(points, moves[:, None, :])


def step_fractions(
    lx: FloatArray,
    ly: FloatArray,
    tx: FloatArray,
    ty: FloatArray,
    twist: FloatArray,
    t_left: FloatArray,
    rows: IntArray,
    foothold_ok: BatchQuery,
) -> FloatArray:
    """The fraction k of each step to keep: the longest of 1, 3/4, 1/2, 1/4 whose every
    point is a foothold, else 0 (back where the foot stood).

    A foot may touch down a little short of its target (early, within the contact
    tolerance, where the swing moves slowest): each candidate is checked at its point
    and at :data:`FOOTHOLD_SAMPLES` points up to :data:`FOOTHOLD_SHORT_M` back along the
    step.

    Parameters
    ----------
    lx, ly, tx, ty : (m,) walking frame, m — lift-off and nominal touch-down points.
    twist : (m, 3) — the applied twist of each step's robot; ``t_left`` (m,) s to landing.
    rows : (m,) — each step's robot, as ``foothold_ok`` wants it.
    foothold_ok : the footholds' question (:data:`BatchQuery`), True where a foot may stand.
    """
    dx, dy = tx - lx, ty - ly
    length = np.hypot(dx, dy)
    along = length > 1e-9
    safe = np.where(along, length, 1.0)
    ux, uy = np.where(along, dx / safe, 0.0), np.where(along, dy / safe, 0.0)
    k, b = _FRACTIONS[:, None], _BACKS[None, :]
    grid = np.empty((len(lx), len(_FRACTIONS), len(_BACKS), 2))
    col = (slice(None), None, None)
    grid[..., 0] = lx[col] + k * dx[col] - b * ux[col]
    grid[..., 1] = ly[col] + k * dy[col] - b * uy[col]
    pts = grid.reshape(len(lx), -1, 2)
    ok = np.asarray(foothold_ok(rows, seen_now(twist, pts, t_left)), dtype=bool)
    if ok.shape != pts.shape[:-1]:
        raise GaitError(
            "GaitGenerator: foothold_ok(xy) must give one True/False per point, "
            f"got shape {ok.shape} for {pts.shape[:-1]} points"
        )
    whole = ok.reshape(len(lx), len(_FRACTIONS), len(_BACKS)).all(axis=-1)  # (m, fractions)
    first = np.argmax(whole, axis=-1)
    return np.where(whole.any(axis=-1), _FRACTIONS[first], 0.0)


@dataclass(frozen=True)
class Target:
    """What a command becomes once the legs' reach is checked (one robot)."""

    command: MotionCommand
    """The command as the controller gave it."""
    twist: tuple[float, float, float]
    """(vx, vy, wz) scaled to what the legs can walk: m/s, m/s, rad/s."""
    pose: tuple[float, float, float, float]
    """(height, roll, pitch, yaw) offsets scaled to what the legs reach: m, rad."""
    scale: float
    """The factor applied to the command's velocity (0…1]."""
    pose_scale: float
    """The factor applied to its pose offsets (0…1]."""
    step_height: float
    """The step height the swings use, m (the command's, lowered to fit, or the gait's)."""
    step_clipped: bool
    """The command asked for a higher step than the stride allows."""


class Feasibility:
    """Which commands the legs can walk: the stroke check, its kept answers, the scales.

    Parameters
    ----------
    geometry : HexapodGeometry
    config : GaitConfig
    """

    def __init__(self, geometry: HexapodGeometry, config: GaitConfig) -> None:
        self.geometry, self.config = geometry, config
        self.neutral = neutral_feet(geometry)
        """(6, 3) the neutral stance, walking frame, m."""
        self.ground_z = float(self.neutral[0, 2])
        """The flat ground's height in the walking frame, m (−standing height)."""
        hi = np.array([g.femur + g.tibia for g in geometry.legs])
        self.reach_margin_m = config.reach_margin * hi
        """(6,) m: how far inside its reach band each foot is kept."""
        self._stroke_times = np.linspace(0, 1.5 * config.stance_time_s, 7)
        sets = config.table.stance(np.linspace(0.0, 1.0, 240, endpoint=False))
        stance_sets = [row for row in np.unique(sets, axis=0) if row.sum() >= 3]
        self.stance_sets = np.array(stance_sets, dtype=bool).reshape(-1, 6)
        """(k, 6) every set of feet the gait stands on."""
        self.com = np.array(config.com_body_m, dtype=np.float64)
        self._stroke_memo: dict[tuple[bytes, bytes, float | None], bool] = {}
        self._safe_memo: dict[bytes, bool] = {}
        if not self.feasible(self.neutral_stroke(np.zeros(3), np.zeros(4))).all():
            raise GaitError(
                "the neutral stance with this step height is outside the legs' reach or "
                f"joint limits (step_height_m={config.step_height_m}); lower the step "
                "height or change the geometry's neutral_reach / standing_height"
            )

    def to_body(self, p_walk: FloatArray, pose: FloatArray) -> FloatArray:
        """Walking frame → body frame: p_body = Rᵀ·(p − (0, 0, height)), for points
        ``(..., k, 3)`` and poses ``(..., 4)`` (height, roll, pitch, yaw)."""
        R = rotation_rpy(pose[..., 1], pose[..., 2], pose[..., 3])
        shifted = p_walk.copy()
        shifted[..., 2] -= pose[..., 0, None]
        return unrotate_points(R, shifted)

    def feasible(self, p_walk: FloatArray, pose: FloatArray | None = None) -> BoolArray:
        """(..., 6) True where a walking-frame foot is within reach and limits (margins)."""
        p_body = p_walk if pose is None else self.to_body(p_walk, pose)
        return robot_ik_reach(
            p_body,
            self.geometry,
            reach_margin_m=self.reach_margin_m,
            check_limits=True,
            limit_margin_rad=self.config.limit_margin_rad,
        )[1]

    def neutral_stroke(
        self, twist: FloatArray, pose: FloatArray, step_height: float | None = None
    ) -> FloatArray:
        """Points ``(16, 6, 3)`` (body frame) the feet pass through for a steady twist.

        Seven points along the stance stroke and nine along the swing path (at
        ``step_height``, default the configured one), per leg, on flat ground. The
        stroke is checked to 1.5 times its length past lift-off: a foot that touched
        down just before a command change (a start from rest, a turn) strokes from its
        old touch-down point, up to half a stroke farther than the steady stroke.
        """
        c = self.config
        h = c.step_height_m if step_height is None else step_height
        vx, vy, wz = (float(v) for v in twist)
        touchdown = ground_motion_inverse(self.neutral, vx, vy, wz, 0.5 * c.stance_time_s)
        moves = twist_displacement(vx, vy, wz, self._stroke_times)  # (7, 3): dx, dy, θ
        points = np.empty((16, 6, 3))
        stroke, swing = points[:7], points[7:]
        stroke[..., :2] = to_body(touchdown[:, :2], moves[:, None, :])  # (7, 6, 2)
        stroke[..., 2] = self.ground_z
        liftoff = stroke[-1]
        np.add(liftoff, _SWING_S * (touchdown - liftoff), out=swing)
        swing[..., 2] = self.ground_z + lift(_SWING_U[..., 0], h)
        return self.to_body(points, pose) if pose.any() else points

    def stroke_ok(
        self, twist: FloatArray, pose: FloatArray, step_height: float | None = None
    ) -> bool:
        """The whole stroke and swing within reach and limits (:meth:`neutral_stroke`).

        A pure function of its arguments (the geometry and config are frozen), so the
        answers are kept: controllers send the same twists and poses again and again
        (``multi``: 994 distinct questions of 1711)."""
        key = (np.asarray(twist).tobytes(), np.asarray(pose).tobytes(), step_height)
        ok = self._stroke_memo.get(key)
        if ok is None:
            ok = bool(self.feasible(self.neutral_stroke(twist, pose, step_height)).all())
            if len(self._stroke_memo) >= _STROKE_MEMO_SIZE:
                self._stroke_memo.clear()
            self._stroke_memo[key] = ok
        return ok

    def pose_safe(self, pose: FloatArray) -> bool:
        """True when ``pose`` keeps a stability margin on every stance set of the gait
        (the neutral feet, the COM seen from above); answers kept as :meth:`stroke_ok`'s."""
        key = np.asarray(pose).tobytes()
        safe = self._safe_memo.get(key)
        if safe is None:
            margins = pose_margin(pose, self.stance_sets, self.neutral, self.com)
            safe = bool((margins > 0.0).all())
            if len(self._safe_memo) >= _STROKE_MEMO_SIZE:
                self._safe_memo.clear()
            self._safe_memo[key] = safe
        return safe

    @staticmethod
    def largest_scale(ok: Callable[[float], bool], hint: float = 1.0, tol: float = 0.01) -> float:
        """Largest k in [0, 1] with ok(k) True, to within ``tol`` (ok(0) assumed True).

        Bisection, started around ``hint`` (the last command's scale): controllers send
        commands that change a little at a time, so a bracket of ±5% usually holds.
        """
        if ok(1.0):
            return 1.0
        lo, hi = 0.0, 1.0
        if 0.0 < hint < 1.0:
            down, up = hint * 0.95, min(1.0, hint * 1.05)
            if ok(down):
                lo = down
                if not ok(up):
                    hi = up
                else:
                    lo = up
            else:
                hi = down
        while hi - lo > tol * max(hi, 1e-3):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        return lo

    def command_scale(self, command: MotionCommand) -> float:
        """The largest k in [0, 1] such that k × ``command`` is walkable (to 1%)."""
        h = self.step_height_for(command, command.pose_offset)
        return self.largest_scale(
            lambda k: self.stroke_ok(command.twist * k, command.pose_offset, h)
        )

    def step_height_for(self, command: MotionCommand, pose: FloatArray) -> float:
        """The command's step height, lowered (to 1%) until the swing fits at the command's
        velocity: walking comes first, so a step too high for the stride is lowered, never
        the stride for the step (a step the configured height cannot beat stays at it)."""
        h0 = self.config.step_height_m
        h = h0 if command.step_height is None else command.step_height
        twist = command.twist
        if h <= h0 or self.stroke_ok(twist, pose, h):
            return h
        if not self.stroke_ok(twist, pose, h0 + 0.01 * (h - h0)):
            return h0
        k = self.largest_scale(lambda k: self.stroke_ok(twist, pose, h0 + k * (h - h0)))
        return h0 + k * (h - h0)

    def target(self, command: MotionCommand, last: Target | None = None) -> Target:
        """``command`` scaled to what the legs can walk (``last``: the previous target, whose
        scales start the search)."""
        twist, pose = command.twist, command.pose_offset
        if pose.any():
            pose_scale = self.largest_scale(
                lambda k: self.stroke_ok(np.zeros(3), pose * k) and self.pose_safe(pose * k),
                1.0 if last is None else last.pose_scale,
            )
        else:
            pose_scale = 1.0  # the neutral stance was checked when the gait was made
        pose = pose * pose_scale
        h = self.step_height_for(command, pose)
        scale = self.largest_scale(
            lambda k: self.stroke_ok(twist * k, pose, h), 1.0 if last is None else last.scale
        )
        tw = twist * scale
        clipped = command.step_height is not None and h < command.step_height
        return Target(
            command,
            (float(tw[0]), float(tw[1]), float(tw[2])),
            (float(pose[0]), float(pose[1]), float(pose[2]), float(pose[3])),
            scale,
            pose_scale,
            h,
            clipped,
        )
