"""Swing ends at touch-down: early on a bump, late into a hollow; footholds; levelling;
a body pose is applied only with a stability margin."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.gait import (
    GaitConfig,
    GaitError,
    GaitGenerator,
    MotionCommand,
    stability_margin,
    twist_displacement,
)
from hexakit.gait.generator import MAX_TOUCHDOWN_DEPTH
from hexakit.geometry import phantomx
from hexakit.kinematics import rotation_rpy
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M

ROBOT = phantomx()
H = ROBOT.standing_height
DT = 0.01
FieldFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class World:
    """A world-fixed ground and footholds for a gait on its own: tracks the body's planar
    pose from the gait's twist and answers the gait's walking-frame questions."""

    def __init__(self, ground: FieldFn, blocked: FieldFn | None = None) -> None:
        self.pose = [0.0, 0.0, 0.0]
        self.field, self.blocked = ground, blocked

    def to_world(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x, y, yaw = self.pose
        c, s = math.cos(yaw), math.sin(yaw)
        return x + c * xy[..., 0] - s * xy[..., 1], y + s * xy[..., 0] + c * xy[..., 1]

    def ground(self, xy: np.ndarray) -> np.ndarray:
        return np.asarray(self.field(*self.to_world(xy)), dtype=float)

    def foothold_ok(self, xy: np.ndarray) -> np.ndarray:
        assert self.blocked is not None
        return ~np.asarray(self.blocked(*self.to_world(xy)), dtype=bool)

    def step(self, gait: GaitGenerator, command: MotionCommand) -> tuple:
        ok = None if self.blocked is None else self.foothold_ok
        out = gait.step(DT, command, self.ground, ok)
        dx, dy, th = twist_displacement(*out.twist, DT)
        x, y, yaw = self.pose
        c, s = math.cos(yaw), math.sin(yaw)
        self.pose = [x + c * dx - s * dy, y + s * dx + c * dy, yaw + th]
        feet = gait.feet_walking_frame
        wx, wy = self.to_world(feet)
        return out, feet, np.stack([wx, wy, feet[:, 2] + H], axis=-1)


def land_leg0(ground: FieldFn, speed_up_at: int | None) -> dict[str, float]:
    """Walk at 0.05 m/s; optionally ask for 0.15 m/s at tick ``speed_up_at``, which moves
    the right-front foot's touch-down point 2.5 cm on, after its swing was planned.
    Return when and where the foot landed: its swing progress and world (x, z)."""
    gait, world = GaitGenerator(ROBOT), World(ground)
    walking = MotionCommand.forward(0.05)
    was_down = True
    for tick in range(1, 400):
        command = walking if speed_up_at is None or tick < speed_up_at else walking.scaled(3)
        out, _feet, feet_w = world.step(gait, command)
        psi = (out.phase - gait.config.table.offsets[0]) % 1.0
        down = bool(out.stance[0])
        if down and not was_down and tick > 100:
            u = (psi - 0.5) / 0.5 if psi >= 0.5 else 1.0 + psi / 0.5
            return {"u": u, "x": float(feet_w[0, 0]), "z": float(feet_w[0, 2])}
        was_down = down
    raise AssertionError("the foot never landed")


def step_up(height: float, x_edge: float) -> FieldFn:
    """Ground ``height`` higher on the right side (y < 0) beyond world x = ``x_edge``."""

    def f(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.where((np.asarray(x) > x_edge) & (np.asarray(y) < 0), height, 0.0)

    return f


def test_on_flat_ground_the_foot_lands_at_the_end_of_its_swing() -> None:
    got = land_leg0(step_up(0.0, 0.0), None)
    assert got["u"] == pytest.approx(1.0, abs=0.021) and got["z"] == pytest.approx(0.0, abs=1e-12)


def test_touchdown_on_a_bump_is_early() -> None:
    steady = land_leg0(step_up(0.0, 0.0), None)
    faster = land_leg0(step_up(0.0, 0.0), 150)
    edge = 0.5 * (steady["x"] + faster["x"])  # the faster step lands beyond this edge
    got = land_leg0(step_up(0.01, edge), 150)
    assert got["z"] == pytest.approx(0.01, abs=1e-12)  # on the bump, not in it
    assert got["u"] < 0.99  # before its swing time was over


def test_touchdown_in_a_hollow_is_late_and_soft() -> None:
    steady = land_leg0(step_up(0.0, 0.0), None)
    faster = land_leg0(step_up(0.0, 0.0), 150)
    edge = 0.5 * (steady["x"] + faster["x"])
    got = land_leg0(step_up(-0.01, edge), 150)
    assert got["z"] == pytest.approx(-0.01, abs=1e-12)  # at the bottom of the hollow
    speed = GaitConfig().touchdown_speed_mps
    late_ticks = (got["u"] - 1.0) * GaitConfig().swing_time_s / DT
    assert late_ticks == pytest.approx(0.01 / (speed * DT), abs=1.5)  # it went down slowly


def test_a_foot_looks_no_deeper_than_the_limit() -> None:
    steady = land_leg0(step_up(0.0, 0.0), None)
    faster = land_leg0(step_up(0.0, 0.0), 150)
    edge = 0.5 * (steady["x"] + faster["x"])
    got = land_leg0(step_up(-0.2, edge), 150)  # a pit 20 cm deep
    assert got["z"] == pytest.approx(-MAX_TOUCHDOWN_DEPTH * GaitConfig().step_height_m, abs=1e-9)


def test_the_apex_clears_the_higher_of_lift_off_and_target() -> None:
    """On a 2 cm step up, the swing's apex is the step height above the higher ground."""
    gait, world = GaitGenerator(ROBOT), World(step_up(0.02, 0.3))
    top = []
    for _ in range(800):
        out, _feet, feet_w = world.step(gait, MotionCommand.forward(0.1))
        if feet_w[0, 0] > 0.3 + 0.06 and not out.stance[0]:  # lifting off the step, on it
            top.append(feet_w[0, 2])
    assert max(top) == pytest.approx(0.02 + GaitConfig().step_height_m, abs=2e-3)


def disks(centres: list[tuple[float, float]], r: float) -> FieldFn:
    def f(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        x, y = np.asarray(x), np.asarray(y)
        inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
        for cx, cy in centres:
            inside |= np.hypot(x - cx, y - cy) < r
        return inside

    return f


def test_a_blocked_foothold_shortens_the_step() -> None:
    gait, world = GaitGenerator(ROBOT), World(step_up(0.0, 0.0))
    free = [world.step(gait, MotionCommand.forward(0.1))[2] for _ in range(160)]
    landing = free[-1][0, :2]  # where the right-front foot stands after its first steps
    blocked = disks([(float(landing[0]), float(landing[1]))], 0.02)
    gait, world = GaitGenerator(ROBOT), World(step_up(0.0, 0.0), blocked)
    walked = [world.step(gait, MotionCommand.forward(0.1)) for _ in range(160)]
    for out, _feet, feet_w in walked:
        assert not blocked(feet_w[out.stance, 0], feet_w[out.stance, 1]).any()
    assert sum(bool(out.stance[0]) for out, _f, _w in walked[100:]) > 20  # it did stand


@settings(max_examples=25, deadline=None)
# Found by hypothesis: a foot whose every candidate foothold was blocked (k = 0) used to
# land where its lift-off point had been in the walking frame, 3 cm on in the world, in
# the disk; and one landing a few mm short of a checked point.
@example([(0.30078125, 0.125)], 0.03125, 0.0, 1.0, 0.0625, 0.0)
@example([(0.421875, -0.125)], 0.03125, 0.0, 1.0, 0.07421875, 0.0)
# And a stance foot at the end of its reach (a shortened step turning): it used to be held
# in the walking frame while the body went on, sliding 0.3 mm up the slope under it; now
# the body stalls for the tick.
@example([(0.4375, 0.0)], 0.0390625, 0.01171875, 1.0, 0.09375, 0.25)
@given(
    st.lists(st.tuples(st.floats(0.3, 0.8), st.floats(-0.3, 0.3)), max_size=4),
    st.floats(0.01, 0.04),
    st.floats(-0.015, 0.015),
    st.floats(1.0, 12.0),
    st.floats(0.02, 0.15),
    st.floats(-0.3, 0.3),
)
def test_a_stance_foot_is_on_the_ground_and_never_in_an_obstacle(
    centres: list[tuple[float, float]], r: float, amp: float, k: float, v: float, wz: float
) -> None:
    def ground(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.asarray(amp * np.sin(k * x) * np.cos(k * y))

    blocked = disks(centres, r)
    gait, world = GaitGenerator(ROBOT), World(ground, blocked)
    gait.reset(ground=world.ground)
    stood = np.zeros(6, dtype=bool)
    for _ in range(300):
        out, _feet, feet_w = world.step(gait, MotionCommand(vx=v, wz=wz))
        down = out.stance
        gap = feet_w[down, 2] - ground(feet_w[down, 0], feet_w[down, 1])
        assert (np.abs(gap) <= CONTACT_TOLERANCE_M).all()
        # Feet that have landed since the start never stand in a disk.
        stood |= ~down
        landed = down & stood
        assert not blocked(feet_w[landed, 0], feet_w[landed, 1]).any()


def test_the_body_levels_to_a_slope_within_its_limit() -> None:
    for deg, want in ((8.0, 8.0), (25.0, 15.0)):  # 15°: GaitConfig.max_level_rad
        slope = math.tan(math.radians(deg))
        gait, world = GaitGenerator(ROBOT), World(lambda x, y, s=slope: s * np.asarray(x))
        gait.reset(ground=world.ground)
        for _ in range(300):
            out = gait.step(DT, MotionCommand(), world.ground)
        assert out.pose_offset[2] == pytest.approx(-math.radians(want), abs=2e-3)  # nose up
        assert out.pose_offset[0] == pytest.approx(0.0, abs=1e-6)  # over the ground at x = 0


def test_a_pose_without_margin_is_never_applied() -> None:
    """A centre of mass off to the left and low swings further left as the body rolls: the
    gait stops rolling before it leaves the tripod's polygon, and keeps the last safe pose."""
    low = GaitConfig(com_body_m=(0.0, 0.09, -0.5))
    gait = GaitGenerator(ROBOT, low)
    free = GaitGenerator(ROBOT)
    command = MotionCommand(roll=0.3)
    prev = None
    for _ in range(200):
        out = gait.step(DT, command)
        ref = free.step(DT, command)
        if prev is not None and not np.array_equal(out.pose_offset, prev):
            assert out.margin_m > 0.0
        prev = out.pose_offset
        # Every tick, whatever the stance: the COM, seen from above, is inside the polygon.
        com = rotation_rpy(*out.pose_offset[1:]) @ np.array(low.com_body_m)
        assert stability_margin(gait.feet_walking_frame, out.stance, com[:2]) > 0.0
    assert out.pose_offset[1] < ref.pose_offset[1] - 0.01  # it rolled less than it could


def test_a_raised_step_and_its_limit() -> None:
    gait = GaitGenerator(ROBOT)
    tops, outs = [], []
    for _ in range(200):
        outs.append(gait.step(DT, MotionCommand.forward(0.05).with_step_height(0.045)))
        tops.append(gait.feet_walking_frame[:, 2].max())
    assert max(tops) == pytest.approx(-H + 0.045, abs=1e-4)
    assert not any(o.clipped for o in outs)
    for _ in range(200):
        out = gait.step(DT, MotionCommand.forward(0.05).with_step_height(0.1))  # too high
        tops.append(gait.feet_walking_frame[:, 2].max())
    assert out.clipped and -H + 0.045 < max(tops) < -H + 0.06


def test_bad_callables_and_step_heights_are_refused() -> None:
    gait = GaitGenerator(ROBOT)
    with pytest.raises(GaitError, match="ground must be a callable or None"):
        gait.step(DT, MotionCommand(), ground=0.0)  # type: ignore[arg-type]
    with pytest.raises(GaitError, match="one finite height"):
        gait.reset(ground=lambda xy: np.full(len(xy), np.nan))
    with pytest.raises(InputError, match=r"step_height must be None or a height in metres"):
        MotionCommand(step_height=0.0)
