"""The gait generator: stance feet do not slide, exact turning and crabbing, swing
profiles, continuity under any command changes, clipping instead of unreachable errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexakit.gait import (
    RIPPLE,
    TRIPOD,
    WAVE,
    GaitConfig,
    GaitError,
    GaitGenerator,
    GaitTable,
    MotionCommand,
    cycloid,
    lift,
    twist_displacement,
)
from hexakit.geometry import phantomx
from hexakit.kinematics import robot_ik, within_limits

ROBOT = phantomx()
DT = 0.01


def walk(gait: GaitGenerator, command: MotionCommand, ticks: int) -> tuple[np.ndarray, ...]:
    """Run the gait; return walking-frame feet (T, 6, 3), stance (T, 6), twists (T, 3)."""
    feet, stance, twist = [], [], []
    for _ in range(ticks):
        out = gait.step(DT, command)
        feet.append(gait.feet_walking_frame)
        stance.append(out.stance)
        twist.append(out.twist)
    return np.array(feet), np.array(stance), np.array(twist)


def world_feet(feet: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """Map walking-frame feet to the world by integrating the applied twist exactly."""
    x = y = yaw = 0.0
    out = np.empty_like(feet)
    for t in range(len(feet)):
        dx, dy, dth = twist_displacement(*twist[t], DT)
        x += math.cos(yaw) * dx - math.sin(yaw) * dy
        y += math.sin(yaw) * dx + math.cos(yaw) * dy
        yaw += dth
        c, s = math.cos(yaw), math.sin(yaw)
        out[t, :, 0] = x + c * feet[t, :, 0] - s * feet[t, :, 1]
        out[t, :, 1] = y + s * feet[t, :, 0] + c * feet[t, :, 1]
        out[t, :, 2] = feet[t, :, 2]
    return out


COMMANDS = [
    MotionCommand.forward(0.1),
    MotionCommand.backward(0.08),
    MotionCommand.turn_left(0.5),
    MotionCommand.turn_right(0.5),
    MotionCommand.crab_left(0.08),
    MotionCommand.crab_right(0.08),
    MotionCommand(vx=0.06, wz=0.3),
]


@pytest.mark.parametrize("table", [TRIPOD, WAVE, RIPPLE], ids=lambda t: t.name)
@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: f"{c.vx},{c.vy},{c.wz}")
def test_stance_feet_do_not_slide(table: GaitTable, command: MotionCommand) -> None:
    gait = GaitGenerator(ROBOT, GaitConfig(table=table))
    feet, stance, twist = walk(gait, command, 300)
    w = world_feet(feet, twist)
    both = stance[1:] & stance[:-1]  # legs in stance on two consecutive ticks
    slide = np.linalg.norm(w[1:] - w[:-1], axis=-1)[both]
    assert slide.max() < 1e-12


def test_turning_in_place_moves_stance_feet_on_circles() -> None:
    gait = GaitGenerator(ROBOT)
    feet, stance, _ = walk(gait, MotionCommand.turn_left(0.6), 300)
    r = np.hypot(feet[..., 0], feet[..., 1])
    both = stance[1:] & stance[:-1]
    assert np.abs(r[1:] - r[:-1])[both].max() < 1e-12
    # and they go round clockwise in the body frame (the body turns counter-clockwise)
    ang = np.unwrap(np.arctan2(feet[..., 1], feet[..., 0]), axis=0)
    assert (np.diff(ang, axis=0)[both[:, :] & (np.arange(299)[:, None] > 50)] < 0).all()


def test_crabbing_moves_stance_feet_along_y() -> None:
    gait = GaitGenerator(ROBOT)
    feet, stance, _ = walk(gait, MotionCommand.crab_left(0.08), 300)
    both = stance[1:] & stance[:-1]
    dx = np.diff(feet[..., 0], axis=0)[both]
    dy = np.diff(feet[..., 1], axis=0)[both]
    assert np.abs(dx).max() < 1e-12
    late = both & (np.arange(299)[:, None] > 100)
    np.testing.assert_allclose(np.diff(feet[..., 1], axis=0)[late], -0.08 * DT, rtol=1e-9)
    assert (dy <= 0).all()


def test_swing_lifts_to_step_height_and_lands_softly() -> None:
    cfg = GaitConfig(step_height_m=0.03)
    gait = GaitGenerator(ROBOT, cfg)
    feet, stance, _ = walk(gait, MotionCommand.forward(0.1), 400)
    ground = -ROBOT.standing_height
    z = feet[..., 2]
    assert z.max() == pytest.approx(ground + 0.03, abs=2e-4)
    assert z.min() == pytest.approx(ground, abs=1e-15)
    # the last swing tick before touch-down is within O(dt²) of the ground: zero speed
    land = (~stance[:-1]) & stance[1:]
    assert (z[:-1][land] - ground).max() < 0.03 * (2 * math.pi * DT / cfg.swing_time_s) ** 2


def test_step_length_follows_the_command() -> None:
    for speed in (0.05, 0.1, 0.15):
        gait = GaitGenerator(ROBOT)
        feet, stance, _ = walk(gait, MotionCommand.forward(speed), 300)
        leg = 1  # f2: one full stance stroke in the last cycle
        s = stance[200:, leg]
        start = np.argmax(s & ~np.roll(s, 1))
        end = start + np.argmax(~s[start:])
        stroke = feet[200 + start, leg, 0] - feet[200 + end - 1, leg, 0]
        assert stroke == pytest.approx(speed * (GaitConfig().stance_time_s - DT), rel=1e-9)


def test_too_fast_a_command_is_clipped_not_an_error() -> None:
    gait = GaitGenerator(ROBOT)
    outs = [
        gait.step(DT, MotionCommand(vx=1.0, vy=0.5, wz=2.0, height=0.1, pitch=0.6))
        for _ in range(300)
    ]
    last = outs[-1]
    assert last.clipped and last.command_scale < 1.0
    np.testing.assert_allclose(last.twist, np.array([1.0, 0.5, 2.0]) * last.command_scale)
    assert last.pose_offset[0] < 0.1 and last.pose_offset[2] < 0.6
    for out in outs:
        q = robot_ik(out.feet, ROBOT)
        np.testing.assert_allclose(q, out.joints, atol=1e-12)
        assert within_limits(q, ROBOT.legs[0]).all()


def test_an_easy_command_is_not_clipped() -> None:
    gait = GaitGenerator(ROBOT)
    outs = [gait.step(DT, MotionCommand.forward(0.1)) for _ in range(300)]
    assert not any(o.clipped for o in outs)
    assert all(o.command_scale == 1.0 for o in outs)


commands = st.builds(
    MotionCommand,
    vx=st.floats(-0.4, 0.4),
    vy=st.floats(-0.3, 0.3),
    wz=st.floats(-1.5, 1.5),
    height=st.floats(-0.04, 0.04),
    roll=st.floats(-0.3, 0.3),
    pitch=st.floats(-0.3, 0.3),
    yaw=st.floats(-0.3, 0.3),
)


@settings(max_examples=40)
@given(
    st.lists(st.tuples(commands, st.integers(1, 60)), min_size=2, max_size=6),
    st.sampled_from([TRIPOD, WAVE, RIPPLE]),
)
def test_command_changes_never_make_a_foot_jump(plan: list, table: GaitTable) -> None:
    gait = GaitGenerator(ROBOT, GaitConfig(table=table))
    prev = None
    for command, ticks in plan:
        for _ in range(ticks):
            out = gait.step(DT, command)
            if prev is not None:
                jump = np.linalg.norm(out.feet - prev, axis=-1).max()
                assert jump <= gait.max_foot_speed * DT + 1e-12
            assert within_limits(out.joints, ROBOT.legs[0]).all()
            prev = out.feet


def test_configuration_and_step_errors() -> None:
    with pytest.raises(
        GaitError, match=r"GaitConfig.cycle_time_s must be a positive number, got 0"
    ):
        GaitConfig(cycle_time_s=0)
    with pytest.raises(GaitError, match=r"reach_margin must be in \[0, 0.5\)"):
        GaitConfig(reach_margin=0.7)
    with pytest.raises(GaitError, match="neutral stance with this step height is outside"):
        GaitGenerator(ROBOT, GaitConfig(step_height_m=0.2))
    gait = GaitGenerator(ROBOT)
    with pytest.raises(GaitError, match="dt must be a positive number of seconds"):
        gait.step(0.0, MotionCommand())
    with pytest.raises(GaitError, match="command must be a MotionCommand"):
        gait.step(DT, (0.1, 0, 0))  # type: ignore[arg-type]


def test_reset_and_reproducibility() -> None:
    a, b = GaitGenerator(ROBOT), GaitGenerator(ROBOT)
    fa = walk(a, MotionCommand.forward(0.1), 50)[0]
    fb = walk(b, MotionCommand.forward(0.1), 50)[0]
    np.testing.assert_array_equal(fa, fb)
    a.reset()
    np.testing.assert_array_equal(walk(a, MotionCommand.forward(0.1), 50)[0], fa)


def test_a_swing_foot_held_out_of_reach_catches_up_without_a_jump() -> None:
    """Found by the property above: a swing foot held at its last reachable place (here
    while the body turns, rolled and pitched) used to jump back onto its lift profile."""
    gait = GaitGenerator(ROBOT)
    plan = [
        (MotionCommand(), 83),
        (MotionCommand(height=-0.03125), 51),
        (MotionCommand(wz=1.0, height=0.03125, roll=0.25, pitch=0.25), 21),
        (MotionCommand(pitch=0.25), 21),
    ]
    prev = None
    for command, ticks in plan:
        for _ in range(ticks):
            out = gait.step(DT, command)
            if prev is not None:
                assert np.linalg.norm(out.feet - prev, axis=-1).max() <= gait.max_foot_speed * DT
            prev = out.feet


def test_the_stroke_checks_kept_answers_are_the_fresh_ones() -> None:
    """The stroke check remembers its answers (issue 12): a generator that has answered
    many questions answers each as a new one does."""
    from hexakit.gait.generator import GaitGenerator

    rng = np.random.default_rng(3)
    used = GaitGenerator(ROBOT)
    questions = [
        (rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.05, 0.05, 4) * (k % 2), 0.03 + 0.02 * (k % 3))
        for k in range(40)
    ]
    for twist, pose, h in questions * 2:
        fresh = GaitGenerator(ROBOT)
        assert used.feasibility.stroke_ok(twist, pose, h) == fresh.feasibility.stroke_ok(
            twist, pose, h
        )


@given(st.floats(0.0, 1.0), st.floats(0.0, 0.1))
def test_the_swing_profiles_of_one_leg_are_those_of_an_array(u: float, height: float) -> None:
    """cycloid and lift of one float give the same numbers, to the bit, as their array
    form (the one the gait and the stroke checks use)."""
    assert cycloid(u) == float(cycloid(np.array([u]))[0])
    assert lift(u, height) == float(lift(np.array([u]), height)[0])
    assert isinstance(cycloid(u), float) and isinstance(lift(u, height), float)
