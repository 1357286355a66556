"""Scenario files: the format, the built-ins, every kind of bad file."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hexakit.world import (
    BUILTIN_SCENARIOS,
    Box,
    Circle,
    Polygon,
    ScenarioError,
    load_scenario,
    parse_scenario,
)

GOOD = """
name = "my field"
duration_s = 60.0

[start]
x = 0.0
y = 0.0
heading_deg = 90.0

[goal]
x = 4.0
y = 0.0
radius = 0.25

[[obstacles]]
kind = "box"
x = 1.5
y = 0.0
width = 0.4
depth = 0.4
yaw_deg = 30.0
height = 0.3

[[obstacles]]
kind = "circle"
x = 2.5
y = 0.6
radius = 0.2
height = 0.3

[[obstacles]]
kind = "polygon"
points = [[3.0, -1.0], [3.4, -1.0], [3.2, -0.6]]
height = 0.3
"""


def test_the_documented_example_loads() -> None:
    sc = parse_scenario(GOOD, "good.toml")
    assert sc.name == "my field" and sc.duration_s == 60.0
    assert sc.start == (0.0, 0.0, pytest.approx(math.pi / 2))
    assert isinstance(sc.obstacles[0], Box) and sc.obstacles[0].yaw == pytest.approx(
        math.radians(30)
    )
    assert isinstance(sc.obstacles[1], Circle) and isinstance(sc.obstacles[2], Polygon)


@pytest.mark.parametrize("name", BUILTIN_SCENARIOS)
def test_builtins_load_with_the_same_format(name: str) -> None:
    sc = load_scenario(name)
    assert sc.source == f"builtin:{name}"
    assert sc.obstacles or sc.terrain.kind != "flat"  # something to walk round, over or up
    assert parse_scenario(sc.text, "copy") == parse_scenario(sc.text, "copy")


def test_a_file_loads(tmp_path: Path) -> None:
    p = tmp_path / "field.toml"
    p.write_text(GOOD)
    assert load_scenario(p).source == str(p)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            ("duration_s = 60.0", "duration_s = 60.0\ncolour = 1"),
            r"unknown key 'colour' in the top level",
        ),
        (("radius = 0.25", "radius = 0.25\nsize = 2"), r"unknown key 'size' in \[goal\]"),
        (
            ("duration_s = 60.0", 'duration_s = "long"'),
            r"duration_s must be a finite number, got 'long'",
        ),
        (
            ("width = 0.4", "width = -0.4"),
            r"obstacles\[0\].width must be a positive number, got -0.4",
        ),
        (
            ('kind = "circle"', 'kind = "cone"'),
            r"obstacles\[1\].kind must be one of 'box', 'circle', 'polygon'",
        ),
        (
            (
                "[[3.0, -1.0], [3.4, -1.0], [3.2, -0.6]]",
                "[[3, -1], [3.4, -1], [3.2, -0.9], [3.2, -0.6]]",
            ),
            r"obstacles\[2\].points must be a convex polygon",
        ),
        (
            ("points = [[3.0, -1.0], [3.4, -1.0], [3.2, -0.6]]", "points = [[3.0, -1.0]]"),
            r"points must be a list of at least 3",
        ),
        (
            ("x = 4.0\ny = 0.0", "x = 2.5\ny = 0.6"),
            r"the goal \(2.5, 0.6\) is inside obstacles\[1\]",
        ),
        (("x = 1.5", "x = 0.1"), r"the start \(0.0, 0.0\) is inside obstacles\[0\]"),
        (
            ("x = 1.5", "x = 0.45"),
            r"at the start the robot \(radius 0.266 m\) overlaps obstacles\[0\]",
        ),
        (("[goal]", "[gaol]"), r"the table \[goal\] is required"),
        (
            ("height = 0.3", "height = true"),
            r"obstacles\[0\].height must be a finite number, got true",
        ),
        (('name = "my field"', 'name = "my field'), r"not valid TOML"),
    ],
)
def test_bad_files_name_the_file_and_key(edit: tuple[str, str], message: str) -> None:
    text = GOOD.replace(edit[0], edit[1], 1)
    assert text != GOOD
    with pytest.raises(
        ScenarioError, match=r"^bad\.toml: .*" + message if "TOML" not in message else message
    ):
        parse_scenario(text, "bad.toml")


def test_optional_tables() -> None:
    text = (
        GOOD
        + """
[arena]
x_min = -1.0
x_max = 5.0
y_min = -2.0
y_max = 2.0

[gait]
name = "ripple"

[sensors]
range_m = 0.8
beam_width_deg = 20.0
rays = 3
rear = true

[controller]
speed_mps = 0.08
"""
    )
    sc = parse_scenario(text, "opt.toml")
    assert sc.arena is not None and sc.arena.height == 0.5
    assert sc.gait.name == "ripple" and sc.sensors.rear and sc.sensors.rays == 3
    assert sc.sensors.beam_width == pytest.approx(math.radians(20))
    assert parse_scenario(GOOD, "d").sensors.rays == 5
    # A [controller] table without a name keeps the default controller (the IWA).
    assert sc.controller.name is None and dict(sc.controller.params) == {"speed_mps": 0.08}
    from hexakit.sim import controller_for

    ctrl = controller_for(sc)
    assert ctrl.name == "iwa" and ctrl.params.speed_mps == 0.08
    with pytest.raises(ScenarioError, match=r"sensors.rays must be a whole number >= 1"):
        parse_scenario(text.replace("rays = 3", "rays = 0"), "opt.toml")
    with pytest.raises(ScenarioError, match=r"the goal .* is outside the arena"):
        parse_scenario(text.replace("x_max = 5.0", "x_max = 3.0"), "opt.toml")


def test_missing_file() -> None:
    with pytest.raises(ScenarioError, match="no such scenario file, and not a built-in scenario"):
        load_scenario("/nonexistent/field.toml")


BAR = '[[obstacles]]\nkind = "box"\nx = 1.2\ny = 0.0\nwidth = 0.1\ndepth = 1.2\nheight = 0.09\n'


@pytest.mark.parametrize(
    ("extra", "beams"),
    [
        ("", False),  # walls standing on flat ground: the level sensors see them all
        (BAR, True),  # a 9 cm bar, under the level sensors
        (BAR.replace("height = 0.09", "height = 0.4\nz_min = 0.13"), True),  # an overhang
        ('[terrain]\nkind = "ramp"\nx_start = 1.0\nx_end = 2.0\nrise_m = 0.1\n', True),
        (BAR + "[sensors]\nextra_sides = false\n", True),  # front as needed, sides as said
        ("[sensors]\nextra_front = true\nextra_sides = true\n", True),  # said, whatever
    ],
    ids=["walls", "9 cm bar", "overhang", "ramp", "sides said off", "said on"],
)
def test_the_height_beams_are_on_when_the_scene_needs_them(extra: str, beams: bool) -> None:
    sc = parse_scenario(GOOD + extra, "h.toml")
    assert sc.sensors.extra_front is beams
    assert sc.sensors.extra_sides is (beams and "extra_sides = false" not in extra)


def test_the_paper_scenes_keep_the_papers_sensors_and_multi_adds_the_front_beams() -> None:
    for name in ("front", "front-right", "front-left", "confined"):
        s = load_scenario(name).sensors
        assert not s.extra_front and not s.extra_sides, name
    s = load_scenario("multi").sensors
    assert s.extra_front and not s.extra_sides  # said so in the file: the pinned run
    for name in ("low-bar", "table", "ramp", "rough", "high-bar", "low-overhang"):
        s = load_scenario(name).sensors
        assert s.extra_front and s.extra_sides, name


@pytest.mark.parametrize(
    ("sensors", "message"),
    [
        ("side_crouch_m = 0.03", r"sensors.side_crouch_m.*above side_foot_m = 0.04 m"),
        ("side_foot_m = 0.0", r"sensors.side_foot_m"),
        ("side_foot_m = -0.02", r"sensors.side_foot_m"),
        ("extra_sides = 1", r"sensors.extra_sides"),
    ],
)
def test_bad_side_beam_keys_are_refused(sensors: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(GOOD + f"[sensors]\n{sensors}\n", "bad.toml")


def test_the_side_beam_heights_are_read() -> None:
    sc = parse_scenario(GOOD + "[sensors]\nextra_sides = true\nside_foot_m = 0.05\n", "s.toml")
    assert sc.sensors.side_foot_m == 0.05 and sc.sensors.side_crouch_m == 0.16


HEIGHTS_AT_THE_ENDS = """
name = "heights at the ends"
duration_s = 30.0
[start]
x = 0.0
y = 0.0
[goal]
x = 1.0
y = 0.0
[[obstacles]]
kind = "box"
x = {x}
y = 0.0
width = 0.4
depth = 0.4
z_min = {z_min}
height = {height}
"""


@pytest.mark.parametrize(
    ("x", "z_min", "height"),
    [
        (0.0, 0.0, 0.02),  # a plate under the start: ground to stand on
        (0.0, 0.3, 0.5),  # a table top over the start, above the robot
        (1.0, 0.3, 0.5),  # the goal under a table top
        (1.0, 0.0, 0.025),  # the goal on a plate
    ],
)
def test_a_start_or_goal_may_be_under_or_on_what_the_robot_does_not_meet(
    x: float, z_min: float, height: float
) -> None:
    """The start and goal checks read heights as the world does: an obstacle low enough
    to stand on is ground, one whose bottom is above the standing robot is no obstacle
    there; the robot then walks from such a start to such a goal without a collision."""
    from hexakit.sim import Simulation

    sc = parse_scenario(HEIGHTS_AT_THE_ENDS.format(x=x, z_min=z_min, height=height), "h.toml")
    log = Simulation(sc).run()
    assert log.reached_goal and len(log.collisions) == 0


@pytest.mark.parametrize(("x", "z_min", "height"), [(0.0, 0.0, 0.05), (1.0, 0.1, 0.5)])
def test_a_start_or_goal_in_what_the_robot_meets_is_refused_saying_what_is_allowed(
    x: float, z_min: float, height: float
) -> None:
    """A 5 cm block (not ground, met by the legs) or a slab from 0.1 m (met by the body)."""
    text = HEIGHTS_AT_THE_ENDS.format(x=x, z_min=z_min, height=height)
    label = "start" if x == 0.0 else "goal"
    with pytest.raises(ScenarioError, match=rf"^h\.toml: the {label} .* is inside obstacles\[0\]"):
        parse_scenario(text, "h.toml")
    from hexakit.world.world import STANDABLE_MAX_M

    allowed = rf"allowed: ground to stand on \(.*top at most {STANDABLE_MAX_M:g} m above it"
    with pytest.raises(ScenarioError, match=allowed):
        parse_scenario(text, "h.toml")


def test_the_start_check_stands_the_robot_on_what_it_stands_on() -> None:
    """A plate under the start raises the robot by its height, as the world does: an
    overhang the robot on the flat ground would pass under (its bottom 1 cm above the
    standing robot's top) meets the robot on the plate, and is refused."""
    from hexakit.world.scenario import _standing_top_m
    from hexakit.world.world import STANDABLE_MAX_M

    over = _standing_top_m() + 0.01  # m: above the robot on flat ground
    plate = (
        '[[obstacles]]\nkind = "box"\nx = 0.0\ny = 0.0\nwidth = 0.8\ndepth = 0.8\n'
        f"height = {STANDABLE_MAX_M}\n"
    )
    text = HEIGHTS_AT_THE_ENDS.format(x=0.0, z_min=over, height=0.5)
    parse_scenario(text, "h.toml")  # on the flat ground: under it
    with pytest.raises(ScenarioError, match=r"the start \(0.0, 0.0\) is inside obstacles\[0\]"):
        parse_scenario(text + plate, "h.toml")  # on the plate: into it
