"""The gait of N robots stepped together: each robot's numbers are those it gets alone.

The batched generator is the only gait: one robot is N = 1 of the same arrays. These
tests step robots with different commands, grounds and footholds together and one by
one, and ask for the same bits (every branch of a leg is a mask, not a loop).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hexakit.gait import GaitConfig, GaitError, GaitGenerator, MotionCommand
from hexakit.geometry import phantomx

ROBOT = phantomx()


def bumps(seed: int):  # a ground of one robot: (k, 2) walking xy -> (k,) z
    """A smooth random ground (±2 cm waves) with a 3 cm step, different per seed."""
    rng = np.random.default_rng(seed)
    a, kx, ky, px = (
        rng.uniform(0.0, 0.02),
        rng.uniform(5, 20),
        rng.uniform(5, 20),
        rng.uniform(0, 6),
    )
    step_x = rng.uniform(0.05, 0.3)

    def ground(xy: np.ndarray) -> np.ndarray:
        x, y = xy[:, 0], xy[:, 1]
        return a * np.sin(kx * x + px) * np.cos(ky * y) + 0.03 * (x > step_x)

    return ground


def footholds(seed: int):
    """A foothold map with a forbidden strip ahead, different per seed."""
    rng = np.random.default_rng(seed + 1000)
    lo = rng.uniform(0.1, 0.25)
    hi = lo + rng.uniform(0.02, 0.2)

    def ok(xy: np.ndarray) -> np.ndarray:
        return ~((xy[:, 0] > lo) & (xy[:, 0] < hi))

    return ok


def commands(seed: int, ticks: int) -> list[MotionCommand]:
    """A controller's commands: a new one every 5 ticks, some beyond the legs' reach,
    some with pose offsets and raised steps."""
    rng = np.random.default_rng(seed + 2000)
    out = []
    for t in range(ticks):
        if t % 5 == 0:
            cmd = MotionCommand(
                vx=float(rng.uniform(-0.3, 0.3)),
                vy=float(rng.uniform(-0.1, 0.1)),
                wz=float(rng.uniform(-1.0, 1.0)),
                height=float(rng.uniform(-0.02, 0.03)) * (t % 3 == 0),
                roll=float(rng.uniform(-0.1, 0.1)) * (t % 4 == 0),
                pitch=float(rng.uniform(-0.1, 0.1)) * (t % 4 == 0),
                step_height=[None, 0.05][t % 2],
            )
        out.append(cmd)
    return out


def batched(queries: list):
    """One-robot questions put to N robots: ``query(rows, xy)`` asks each row's own."""

    def query(rows: np.ndarray, xy: np.ndarray) -> np.ndarray:
        return np.stack([queries[r](p) for r, p in zip(rows.tolist(), xy, strict=True)])

    return query


def assert_same(a: object, b: object, what: str) -> None:
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b), err_msg=what)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seeds=st.lists(st.integers(0, 10_000), min_size=1, max_size=5), ticks=st.integers(30, 160))
def test_each_robot_of_a_batch_is_the_robot_alone(seeds: list[int], ticks: int) -> None:
    n = len(seeds)
    grounds = [bumps(s) for s in seeds]
    holds = [footholds(s) for s in seeds]
    cmds = [commands(s, ticks) for s in seeds]
    alone = [GaitGenerator(ROBOT) for _ in seeds]
    for gait, ground in zip(alone, grounds, strict=True):
        gait.reset(ground=ground)
    many = GaitGenerator(ROBOT, robots=n)
    many.reset(ground=batched(grounds))
    for t in range(ticks):
        outs = [
            g.step(0.01, c[t], ground, ok)
            for g, c, ground, ok in zip(alone, cmds, grounds, holds, strict=True)
        ]
        out = many.step(0.01, [c[t] for c in cmds], batched(grounds), batched(holds))
        for field in out._fields:
            got = getattr(out, field)
            want = [getattr(o, field) for o in outs]
            assert_same(got, want, f"tick {t}, {field}")
    assert_same(many.feet_walking_frame, [g.feet_walking_frame for g in alone], "feet")
    assert_same(many.max_foot_speed, [g.max_foot_speed for g in alone], "max_foot_speed")


def test_robots_dropped_from_a_batch_leave_the_others_as_they_were() -> None:
    seeds = [1, 2, 3, 4]
    grounds = [bumps(s) for s in seeds]
    cmds = [commands(s, 120) for s in seeds]

    def gaits() -> list[GaitGenerator]:
        """One gait per robot, the first two having walked 40 ticks on their own."""
        out = [GaitGenerator(ROBOT) for _ in seeds]
        for g, ground in zip(out, grounds, strict=True):
            g.reset(ground=ground)
        for g, c, ground in zip(out[:2], cmds[:2], grounds[:2], strict=True):
            for t in range(40):
                g.step(0.01, c[t], ground)
        return out

    alone = gaits()
    many = GaitGenerator.stacked(gaits())  # robots stacked from gaits that have walked
    live = [0, 1, 2, 3]
    for t in range(80):
        if t == 30:
            live = [0, 2, 3]
            many.keep([0, 2, 3])
        if t == 55:
            live = [3, 0]
            many.keep([2, 0])  # rows of the batch as it is now: robots 3 and 0
        start = [40 if i < 2 else 0 for i in range(4)]
        out = many.step(
            0.01, [cmds[i][start[i] + t] for i in live], batched([grounds[i] for i in live])
        )
        for row, i in enumerate(live):
            want = alone[i].step(0.01, cmds[i][start[i] + t], grounds[i])
            assert_same(out.feet[row], want.feet, f"tick {t}, robot {i}")
            assert_same(out.joints[row], want.joints, f"tick {t}, robot {i}")
    assert many.size == 2


def test_a_batch_refuses_what_it_cannot_step() -> None:
    with pytest.raises(GaitError, match="robots must be None or a whole number >= 1"):
        GaitGenerator(ROBOT, robots=0)
    many = GaitGenerator(ROBOT, robots=3)
    with pytest.raises(GaitError, match="a MotionCommand or 3 of them"):
        many.step(0.01, [MotionCommand()] * 2)
    with pytest.raises(GaitError, match="must share one geometry and one config"):
        GaitGenerator.stacked(
            [GaitGenerator(ROBOT), GaitGenerator(ROBOT, GaitConfig(cycle_time_s=2.0))]
        )
    with pytest.raises(GaitError, match="no gaits"):
        GaitGenerator.stacked([])
    with pytest.raises(GaitError, match="one-robot gait"):
        GaitGenerator(ROBOT).keep([0])
    bad = GaitGenerator(ROBOT)
    with pytest.raises(GaitError, match="one finite height"):
        bad.step(0.01, MotionCommand.forward(0.1), lambda xy: np.zeros(len(xy) + 1))


class Walk:
    """A world-fixed ground and disks a foot may not stand in, for one robot: its planar
    pose integrated from the gait's twist (as the loop's world would)."""

    def __init__(self, centres: list[tuple[float, float]], r: float, amp: float, k: float):
        self.pose = np.zeros(3)
        self.centres, self.r, self.amp, self.k = np.array(centres).reshape(-1, 2), r, amp, k

    def world(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x, y, yaw = self.pose
        c, s = np.cos(yaw), np.sin(yaw)
        return x + c * xy[..., 0] - s * xy[..., 1], y + s * xy[..., 0] + c * xy[..., 1]

    def ground(self, xy: np.ndarray) -> np.ndarray:
        wx, wy = self.world(xy)
        return self.amp * np.sin(self.k * wx) * np.cos(self.k * wy)

    def ok(self, xy: np.ndarray) -> np.ndarray:
        wx, wy = self.world(xy)
        d2 = (wx[..., None] - self.centres[:, 0]) ** 2 + (wy[..., None] - self.centres[:, 1]) ** 2
        return ~(d2 < self.r**2).any(axis=-1)

    def move(self, twist: np.ndarray) -> None:
        from hexakit.gait import twist_displacement

        dx, dy, th = twist_displacement(*(float(v) for v in twist), 0.01)
        x, y, yaw = self.pose
        self.pose = np.array(
            [
                x + np.cos(yaw) * dx - np.sin(yaw) * dy,
                y + np.sin(yaw) * dx + np.cos(yaw) * dy,
                yaw + th,
            ]
        )


def test_robots_stalled_or_held_in_worlds_of_their_own_are_the_robots_alone() -> None:
    """Disks a foot may not stand in, fixed in each robot's world, and a turning walk: steps
    shortened to nothing, a stance foot run to the end of its reach (the body stalls for a
    tick), swinging feet held (the cases of test_touchdown's examples), all in one batch."""
    cases = [  # (disk centres, radius, ground amplitude, wave number), command (vx, wz)
        (([(0.4375, 0.0)], 0.0390625, 0.01171875, 1.0), (0.09375, 0.25)),
        (([(0.30078125, 0.125)], 0.03125, 0.0, 1.0), (0.0625, 0.0)),
        (([(0.421875, -0.125)], 0.03125, 0.0, 1.0), (0.07421875, 0.0)),
        (([(0.35, 0.1), (0.5, -0.1), (0.62, 0.0)], 0.05, 0.01, 6.0), (0.15, -0.3)),
        (([(0.3, 0.2), (0.45, 0.0)], 0.06, 0.0, 1.0), (0.12, 0.3)),
        (([(0.4, 0.0)], 0.04, 0.015, 4.0), None),  # the random commands: feet held often
        (([(0.5, 0.2)], 0.05, 0.02, 3.0), None),
    ]
    alone_walks = [Walk(*w) for w, _ in cases]
    batch_walks = [Walk(*w) for w, _ in cases]
    cmds = [
        [MotionCommand(vx=c[0], wz=c[1])] * 300 if c is not None else commands(7 + i, 300)
        for i, (_, c) in enumerate(cases)
    ]
    alone = [GaitGenerator(ROBOT) for _ in cases]
    for g, w in zip(alone, alone_walks, strict=True):
        g.reset(ground=w.ground)
    many = GaitGenerator(ROBOT, robots=len(cases))
    many.reset(ground=batched([w.ground for w in batch_walks]))
    stalled = np.zeros(len(cases), dtype=int)  # ticks walking with the body stalled
    shortened = np.zeros(len(cases), dtype=bool)  # a step shortened to a foothold
    for t in range(300):
        outs = [
            g.step(0.01, c[t], w.ground, w.ok)
            for g, c, w in zip(alone, cmds, alone_walks, strict=True)
        ]
        out = many.step(
            0.01,
            [c[t] for c in cmds],
            batched([w.ground for w in batch_walks]),
            batched([w.ok for w in batch_walks]),
        )
        for field in out._fields:
            assert_same(
                getattr(out, field), [getattr(o, field) for o in outs], f"tick {t}, {field}"
            )
        for i, (o, w, v) in enumerate(zip(outs, alone_walks, batch_walks, strict=True)):
            w.move(o.twist)
            v.move(out.twist[i])
        stalled += (t > 50) & (out.twist == 0.0).all(axis=-1)
        sw = many._swings
        shortened |= (sw.planned & (sw.k < 1.0)).any(axis=-1)
    assert stalled[0] > 0 and shortened.sum() >= 4  # the branches were taken


def test_a_gait_refuses_a_command_that_is_none_and_takes_answers_as_columns() -> None:
    gait = GaitGenerator(ROBOT)
    for bad in (None, 0.1, "forward"):
        with pytest.raises(GaitError, match=r"command must be a MotionCommand, got"):
            gait.step(0.01, bad)  # type: ignore[arg-type]
    with pytest.raises(GaitError, match="dt must be a positive number"):
        gait.step("soon", MotionCommand())  # type: ignore[arg-type]
    out = gait.step(np.float32(0.01), MotionCommand.forward(0.1), lambda xy: np.zeros((len(xy), 1)))
    assert out.feet.shape == (6, 3)
    gait.phase = 0.25
    assert gait.phase == 0.25 and "robots" not in repr(gait)
    assert "robots=2" in repr(GaitGenerator(ROBOT, robots=2))


def test_twist_displacement_broadcasts_every_argument() -> None:
    from hexakit.gait import twist_displacement

    many = twist_displacement(np.array([0.1, 0.2]), 0.0, 0.5, 1.0)
    assert many.shape == (2, 3)
    for i, vx in enumerate((0.1, 0.2)):
        np.testing.assert_array_equal(many[i], twist_displacement(vx, 0.0, 0.5, 1.0))
    mixed = twist_displacement(0.1, 0.0, np.array([0.0, 1e-14, 0.5]), np.array([[1.0], [2.0]]))
    assert mixed.shape == (2, 3, 3)
    for j, dt in enumerate((1.0, 2.0)):
        for k, wz in enumerate((0.0, 1e-14, 0.5)):
            np.testing.assert_array_equal(mixed[j, k], twist_displacement(0.1, 0.0, wz, dt))
