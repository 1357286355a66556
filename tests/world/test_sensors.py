"""Proximity sensors: exact distances, range when clear, heights, turning with the body."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hexakit.errors import InputError, ScenarioError
from hexakit.geometry import phantomx
from hexakit.iwa.interface import PAPER_SENSORS
from hexakit.world import (
    Box,
    Circle,
    ProximitySensors,
    Ramp,
    SensorMount,
    World,
    paper_layout,
    parse_scenario,
)
from hexakit.world.scenario import SensorOptions
from hexakit.world.sensors import (
    FRONT_CROUCH_M,
    FRONT_FOOT_M,
    FRONT_LOW_TILT,
    GROUND,
    HEIGHT_BEAMS,
    NOTHING,
    SIDE_HEIGHT_BEAMS,
    front_extras,
    side_extras,
)

ROBOT = phantomx()
LAYOUT = paper_layout(ROBOT)


def test_paper_layout_names_and_places() -> None:
    assert [m.name for m in LAYOUT] == ["front", "R1", "R2", "R3", "L1", "L2", "L3"]
    front, r1, l3 = LAYOUT[0], LAYOUT[1], LAYOUT[6]
    assert front.yaw == 0 and front.x == pytest.approx(0.12)
    assert r1.y < 0 and r1.x > 0 and l3.y > 0 and l3.x < 0  # by f1 and by f4
    # each side sensor looks out along its own leg (the legs' mount yaws)
    yaws = [math.degrees(m.yaw) for m in LAYOUT[1:]]
    assert yaws == pytest.approx([-45, -90, -135, 45, 90, 135])
    assert [m.name for m in paper_layout(ROBOT, rear=True)][-1] == "rear"


def test_a_ray_at_a_known_box_reads_the_exact_distance() -> None:
    world = World(ROBOT, (Box(1.0, 0.0, 0.2, 1.0, 0.0, 0.3),))
    r = ProximitySensors(LAYOUT).read(world)[0]
    assert r.distance == pytest.approx(0.9 - 0.12, abs=1e-12)
    assert (r.x, r.y, r.obstacle) == (pytest.approx(0.9), pytest.approx(0.0), 0)


def test_nothing_in_range_reads_the_range() -> None:
    world = World(ROBOT, (Circle(3.0, 0.0, 0.2, 0.3),))
    readings = ProximitySensors(LAYOUT).read(world)
    assert all(r.distance == 1.0 and r.obstacle == NOTHING for r in readings)
    assert math.isnan(readings[0].x)


def test_an_obstacle_lower_than_the_mount_is_not_seen() -> None:
    low, tall = Box(0.7, 0.0, 0.2, 0.4, 0.0, 0.05), Box(0.9, 0.0, 0.1, 0.4, 0.0, 0.3)
    world = World(ROBOT, (low, tall))
    d = ProximitySensors(LAYOUT).distances(world)[0]
    assert d == pytest.approx(0.85 - 0.12)  # the tall one, behind the low one


def test_readings_turn_with_the_body() -> None:
    box = (Box(0.0, 0.9, 1.0, 0.2, 0.0, 0.3),)  # on the left of a robot facing +x
    facing_x = ProximitySensors(LAYOUT).distances(World(ROBOT, box))
    facing_y = ProximitySensors(LAYOUT).distances(World(ROBOT, box, start=(0, 0, math.pi / 2)))
    assert facing_x[5] == pytest.approx(0.8 - 0.10)  # L2 sees it
    assert facing_x[0] == 1.0
    assert facing_y[0] == pytest.approx(0.8 - 0.12)  # now the front sensor sees it
    assert facing_y[5] == 1.0


def test_a_beam_reports_its_nearest_ray() -> None:
    world = World(ROBOT, (Circle(0.8, 0.3, 0.1, 0.3),))
    narrow = SensorMount("front", 0.12, 0.0, 0.0)
    wide = SensorMount("front", 0.12, 0.0, 0.0, beam_width=math.radians(60), rays=9)
    assert ProximitySensors((narrow,)).distances(world)[0] == 1.0
    assert ProximitySensors((wide,)).distances(world)[0] < 1.0


def test_noise_is_seeded_and_bounded() -> None:
    world = World(ROBOT, (Box(1.0, 0.0, 0.2, 1.0, 0.0, 0.3),))
    noisy = paper_layout(ROBOT, noise_std_m=0.01)
    a = ProximitySensors(noisy, np.random.default_rng(4)).distances(world)
    b = ProximitySensors(noisy, np.random.default_rng(4)).distances(world)
    np.testing.assert_array_equal(a, b)
    assert a[0] != pytest.approx(0.78, abs=1e-9) and abs(a[0] - 0.78) < 0.06
    assert (a <= 1.0).all() and (a >= 0).all()
    with pytest.raises(InputError, match="need an explicit rng"):
        ProximitySensors(noisy)


def test_mount_validation() -> None:
    with pytest.raises(InputError, match="range_m must be > 0"):
        SensorMount("x", 0, 0, 0, range_m=0)


# ------------------------------------------------------------------ heights and tilts
def _extra() -> tuple[SensorMount, ...]:
    return LAYOUT + front_extras(ROBOT)


def test_the_extra_front_beams_and_their_ranges() -> None:
    extra = front_extras(ROBOT)
    assert [m.name for m in extra] == [
        "front_low",
        "front_foot",
        "front_crouch",
        "front_high",
        "front_up",
    ]
    low, foot, crouch, high, up = extra
    assert low.tilt == pytest.approx(math.radians(10)) and up.tilt == pytest.approx(
        -math.radians(15)
    )
    assert [(m.height, m.tilt) for m in (foot, crouch, high)] == [(0.04, 0), (0.16, 0), (0.17, 0)]
    # front_low looks exactly as far as flat ground: beyond the IWA's Dmin + hysteresis
    assert low.range_m == pytest.approx(0.10 / math.sin(math.radians(10)))
    assert low.range_m > 0.45 + 0.08
    assert all(
        m.x == LAYOUT[0].x and m.beam_width == pytest.approx(math.radians(70)) for m in extra
    )
    with pytest.raises(InputError, match="low_tilt"):
        front_extras(ROBOT, low_tilt=-0.1)
    with pytest.raises(InputError, match="tilt must be within"):
        SensorMount("x", 0.0, 0.0, 0.0, tilt=math.radians(85))


def test_on_flat_ground_every_extra_beam_reads_its_range() -> None:
    readings = ProximitySensors(_extra()).read(World(ROBOT))
    low = readings[7]
    assert low.distance == pytest.approx(0.10 / math.sin(math.radians(10)), abs=1e-9)
    assert low.z == pytest.approx(0.0, abs=1e-9) and low.obstacle == GROUND
    assert all(r.obstacle == NOTHING for r in readings[:7] + readings[8:])
    assert [r.distance for r in readings] == pytest.approx([m.range_m for m in _extra()], abs=1e-12)


def test_an_obstacle_below_every_level_beam_is_seen_by_front_low() -> None:
    bar = Box(0.7, 0.0, 0.05, 2.0, 0.0, 0.035)  # 3.5 cm: under every level beam
    readings = ProximitySensors(_extra()).read(World(ROBOT, (bar,)))
    assert all(r.obstacle == NOTHING for i, r in enumerate(readings) if i != 7)
    low = readings[7]
    assert low.obstacle == 0
    # the beam meets the bar's near face (x = 0.675) at height 0.10 − d·sin 10°
    d = (0.675 - 0.12) / math.cos(math.radians(10))
    assert low.distance == pytest.approx(d, abs=1e-9)
    assert low.z == pytest.approx(0.10 - d * math.sin(math.radians(10)), abs=1e-9)
    assert 0.0 < low.z < bar.height
    # a taller bar is also seen by the beam at the foot: too high to step over
    taller = ProximitySensors(_extra()).read(World(ROBOT, (Box(0.7, 0.0, 0.05, 2.0, 0.0, 0.06),)))
    assert taller[8].obstacle == 0 and taller[0].obstacle == NOTHING


def test_an_overhang_is_seen_by_front_high_and_front_up_reads_its_underside() -> None:
    # A table top, 0.163–0.4 m (the built-in's), from x = 0.2 on (the robot partly under it)
    table = Box(0.7, 0.0, 1.0, 2.0, 0.0, 0.4, 0.163)
    readings = ProximitySensors(_extra()).read(World(ROBOT, (table,)))
    front, low, foot, crouch, high, up = (readings[i] for i in (0, 7, 8, 9, 10, 11))
    assert front.obstacle == foot.obstacle == crouch.obstacle == NOTHING  # room below
    assert low.obstacle == GROUND
    assert high.obstacle == 0 and high.distance == pytest.approx(0.2 - 0.12)
    assert up.obstacle == 0 and up.z == pytest.approx(0.163)  # the underside: the room below
    assert up.distance == pytest.approx((0.163 - 0.10) / math.sin(math.radians(15)))


def test_a_ramp_ahead_is_read_by_the_level_beams_too() -> None:
    ramp = Ramp(0.5, 1.5, 0.2)
    readings = ProximitySensors(_extra()).read(World(ROBOT, terrain=ramp))
    front = readings[0]
    assert front.obstacle == GROUND
    assert front.distance == pytest.approx(0.5 + 0.10 / 0.2 - 0.12, abs=1e-3)
    assert readings[7].distance < readings[7].z + 0.10 / math.sin(math.radians(10))


def test_beams_follow_the_body_height_and_pitch() -> None:
    layout = (SensorMount("f", 0.12, 0.0, 0.0, 0.10, 3.0),)
    box = Box(1.0, 0.0, 0.2, 2.0, 0.0, 0.3, 0.15)  # 0.15–0.30 m
    world = World(ROBOT, (box,))
    sensors = ProximitySensors(layout)
    assert sensors.read(world)[0].obstacle == NOTHING  # 0.10 m: under it
    raised = sensors.read(world, height_offset_m=0.1)[0]  # 0.20 m
    assert raised.obstacle == 0 and raised.z == pytest.approx(0.2)
    # nose down by 10°: the beam meets the ground 0.10 / tan 10° past the mount
    nose_down = sensors.read(world, pitch=math.radians(10))[0]
    z_mount = 0.10 - 0.12 * math.sin(math.radians(10))
    assert nose_down.obstacle == GROUND
    assert nose_down.distance == pytest.approx(z_mount / math.sin(math.radians(10)), abs=1e-9)
    # rolled, the front beam stays level (it points along the roll axis)
    assert sensors.read(world, roll=0.2)[0].obstacle == NOTHING


def test_the_sensors_table_turns_the_extra_beams_on_and_checks_tilts() -> None:
    base = 'name = "s"\nduration_s = 1.0\n[start]\nx = 0.0\ny = 0.0\n[goal]\nx = 3.0\ny = 0.0\n'
    assert [m.name for m in parse_scenario(base).sensors.mounts(ROBOT)] == [m.name for m in LAYOUT]
    on = parse_scenario(base + "[sensors]\nextra_front = true\nfront_low_tilt_deg = 20.0\n")
    mounts = on.sensors.mounts(ROBOT)
    assert [m.name for m in mounts][7:] == [m.name for m in front_extras(ROBOT)]
    assert mounts[7].tilt == pytest.approx(math.radians(20))
    assert SensorOptions().front_low_tilt == FRONT_LOW_TILT
    with pytest.raises(ScenarioError, match=r"front_low_tilt_deg.*\(0, 80\] degrees, down"):
        parse_scenario(base + "[sensors]\nfront_low_tilt_deg = -5.0\n")
    with pytest.raises(ScenarioError, match=r"front_up_tilt_deg.*\[-80, 0\) degrees, up"):
        parse_scenario(base + "[sensors]\nfront_up_tilt_deg = 5.0\n")
    with pytest.raises(ScenarioError, match="front_up_tilt_deg"):
        parse_scenario(base + "[sensors]\nfront_up_tilt_deg = -95.0\n")


def test_sensor_info_carries_height_and_tilt_with_defaults() -> None:
    info = PAPER_SENSORS[0]
    assert (info.height_m, info.tilt_rad) == (0.10, 0.0)
    tilted = info._replace(name="front_low", tilt_rad=math.radians(10))
    d = 0.4
    assert tilted.height_m - d * math.sin(tilted.tilt_rad) == pytest.approx(0.0305, abs=1e-4)


def test_the_side_beams_sit_on_the_side_sensors_at_the_proof_heights() -> None:
    layout = paper_layout(ROBOT, beam_width=math.radians(45), rays=5)
    sides = side_extras(layout)
    paper = {m.name: m for m in layout}
    assert tuple(m.name for m in sides) == SIDE_HEIGHT_BEAMS
    assert set(SIDE_HEIGHT_BEAMS) <= set(HEIGHT_BEAMS)  # not planar: sim marks them so
    for m in sides:
        x = paper[m.name.split("_")[0]]
        assert (m.x, m.y, m.yaw, m.beam_width, m.rays, m.range_m, m.tilt) == (
            x.x,
            x.y,
            x.yaw,
            x.beam_width,
            x.rays,
            x.range_m,
            0.0,
        )
        assert m.height == (FRONT_FOOT_M if m.name.endswith("_foot") else FRONT_CROUCH_M)
    with pytest.raises(InputError, match="foot_height < crouch_height"):
        side_extras(layout, foot_height=0.2)
    with pytest.raises(InputError, match="the layout has no side sensor 'R1'"):
        side_extras(layout[:1])


@pytest.mark.parametrize(
    ("z_range", "seen"),
    [
        ((0.0, 0.09), {"R2_foot"}),  # a 9 cm bar: under R2 at 0.10 m
        ((0.13, 0.4), {"R2_crouch"}),  # an overhang from 0.13 m: over R2
        ((0.0, 0.3), {"R2", "R2_foot", "R2_crouch"}),  # a wall: all three, as far
        ((0.0, 0.02), set()),  # a 2 cm bar, stepped over: not a boundary
        ((0.163, 0.4), set()),  # the table, crouched under: not a boundary
    ],
)
def test_a_side_beam_sees_what_the_robot_can_neither_step_over_nor_crouch_under(
    z_range: tuple[float, float], seen: set[str]
) -> None:
    z_min, top = z_range
    bar = Box(0.0, -0.5, 1.0, 0.1, 0.0, top, z_min)  # 0.45 m to the right of the centre
    world = World(ROBOT, (bar,))
    paper = paper_layout(ROBOT, beam_width=math.radians(45), rays=5)
    mounts = paper + side_extras(paper)
    distances = ProximitySensors(mounts).distances(world)
    readings = dict(zip([m.name for m in mounts], distances, strict=True))
    hits = {n for n in ("R2", "R2_foot", "R2_crouch") if readings[n] < 1.0}
    assert hits == seen
    for n in seen:
        assert readings[n] == pytest.approx(0.45 + ROBOT.mounts[1][1])  # R2 at y = -0.10 m
