"""Reading heights ahead (hexakit.iwa.heights) on beams traced by hand.

The layout used here is the world's (``hexakit.world.sensors.front_extras``): beams on the
body's front edge (x = 0.12 m), level at 0.04, 0.10, 0.16 and 0.17 m, one at 0.10 m tilted
10° down (its range where it meets flat ground), one at 0.10 m tilted 15° up.
Each case traces the beams against a made-up obstacle with plain geometry.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.iwa.heights import Beam, HeightParams, Posture, assess, blocking_sides
from hexakit.iwa.interface import PAPER_SENSORS

X = 0.12
LOW_TILT = math.radians(10.0)  # front_low: meets flat ground 0.576 m out, its range
UP_TILT = math.radians(-15.0)  # front_up
HORIZONTAL = {"front_foot": 0.04, "front": 0.10, "front_crouch": 0.16, "front_high": 0.17}
RANGE = 1.0


def trace(
    box: tuple[float, float, float] | None = None,
    ramp: tuple[float, float] | None = None,
    offset: float = 0.0,
) -> list[Beam]:
    """The world helper's layout traced against a box (near face s0 m ahead of the front
    edge, from z0 to z1, deep) or a ramp (from s0 m ahead, slope tan a) on flat ground;
    ``offset`` moves the body (and its beams) up or down."""
    layout = [
        ("front_low", 0.10, LOW_TILT),
        *((n, h, 0.0) for n, h in HORIZONTAL.items()),
        ("front_up", 0.10, UP_TILT),
    ]
    beams = []
    for name, h, tilt in layout:
        h += offset
        rng = min(RANGE, h / math.sin(tilt)) if tilt > 0 else RANGE
        d = rng
        if box is not None:
            s0, z0, z1 = box
            z_at = h - s0 * math.tan(tilt)  # the beam's height at the face
            if z0 <= z_at <= z1:
                d = min(d, s0 / math.cos(tilt))
            elif z_at < z0 and tilt < 0:  # passes under the face, rises to the underside
                d = min(d, (z0 - h) / math.tan(-tilt) / math.cos(tilt))
        if ramp is not None:
            s0, slope = ramp
            # beam z = h − s·tan(tilt) meets ground z = (s − s0)·slope
            if slope + math.tan(tilt) > 0:
                s = (h + s0 * slope) / (slope + math.tan(tilt))
                if s > s0:
                    d = min(d, s / math.cos(tilt))
        beams.append(Beam(name, X, h, tilt, rng, min(d, rng)))
    return beams


def test_open_flat_ground_is_clear() -> None:
    assert assess(trace()).kind == "clear"


def test_a_wall_is_blocked_at_its_distance() -> None:
    ahead = assess(trace(box=(0.30, 0.0, 0.3)))
    assert ahead.kind == "blocked" and ahead.distance_m == pytest.approx(0.30)


def test_a_2cm_bar_is_stepped_over() -> None:
    ahead = assess(trace(box=(0.50, 0.0, 0.02)))  # the tilted beam meets its face
    assert ahead.kind == "low"
    assert ahead.bound_m == 0.04  # proven below the free 0.04 m beam
    posture = Posture(HeightParams())
    assert posture.update(ahead, (0.0, 0.0, 0.0)) is not None
    assert posture.step_height_m() == pytest.approx(0.04 + HeightParams().step_margin_m)
    assert posture.height_offset_m() == HeightParams().step_raise_m  # the body goes up too


def test_a_9cm_bar_is_gone_around() -> None:
    ahead = assess(
        trace(box=(0.30, 0.0, 0.09))
    )  # seen at 0.04, free at 0.10: not proven low enough
    assert ahead.kind == "blocked" and ahead.distance_m == pytest.approx(0.30)


def test_a_table_is_crouched_under_and_the_crouch_holds_beneath_it() -> None:
    table = (0.30, 0.163, 0.4)  # above the crouched walking top (0.156), below the standing
    ahead = assess(trace(box=table))
    assert ahead.kind == "overhang" and ahead.bound_m == 0.16  # front_crouch reads free
    posture = Posture(HeightParams())
    assert posture.update(ahead, (0.0, 0.0, 0.0)) == ("crouch", ahead.cause)
    down = posture.height_offset_m()
    assert down == -HeightParams().max_crouch_m
    # Crouched, the beams are lower: front_high and front_up still meet the table.
    seen = assess(trace(box=(0.1, 0.163, 0.4), offset=down))
    assert posture.passable(seen)
    posture.update(seen, (0.2, 0.0, 0.0))
    assert posture.kind == "crouch"
    # Past it by hold_past_m: stand again.
    change = posture.update(assess(trace(offset=down)), (1.2, 0.0, 0.0))
    assert change is not None and change[0] == "stand"


def test_an_overhang_below_the_crouched_top_is_gone_around() -> None:
    """The knees rise as the body comes down: under 0.16 m nothing passes."""
    assert assess(trace(box=(0.30, 0.15, 0.4))).kind == "blocked"


def test_the_posture_limits_are_what_the_walking_robot_measures() -> None:
    """POSTURE_LIMITS' tops, measured: the world's band while walking on the flat."""
    from hexakit.gait import MotionCommand
    from hexakit.iwa import FixedCommand
    from hexakit.iwa.limits import POSTURE_LIMITS
    from hexakit.sim import Simulation
    from hexakit.world import parse_scenario

    field = 'name = "flat"\nduration_s = 3.0\n[start]\nx = 0\ny = 0\n[goal]\nx = 50\ny = 50\n'
    for drop, top in (
        (0.0, POSTURE_LIMITS.robot_top_m),
        (POSTURE_LIMITS.max_crouch_m, POSTURE_LIMITS.crouched_top_m),
    ):
        sim = Simulation(parse_scenario(field), FixedCommand(MotionCommand(vx=0.1, height=-drop)))
        tops = []
        while sim.step():
            tops.append(sim.robot_band[1])
        assert max(tops[150:]) == pytest.approx(top, abs=1.5e-3)


def test_a_low_overhang_that_a_crouch_cannot_pass_is_blocked() -> None:
    assert assess(trace(box=(0.30, 0.105, 0.4))).kind == "blocked"  # hits front (0.10 m)


def test_a_ramp_is_ground_not_an_obstacle() -> None:
    ahead = assess(trace(ramp=(0.2, math.tan(math.radians(10.0)))))
    assert ahead.kind == "ground", ahead
    assert math.isinf(ahead.distance_m)


def test_a_wall_is_not_taken_for_a_ramp() -> None:
    assert assess(trace(ramp=(0.3, math.tan(math.radians(80.0))))).kind == "blocked"


@given(st.floats(0.05, 0.44), st.floats(0.15, 1.0))
def test_anything_the_body_would_hit_is_never_passable(s0: float, top: float) -> None:
    """Property: an obstacle from the ground up past the body (a wall) is never clear,
    ground, low or overhang, wherever it stands within the look-ahead."""
    beams = trace(box=(s0, 0.0, top))
    ahead = assess(beams)
    assert ahead.kind == "blocked"
    assert not Posture(HeightParams()).passable(ahead)


def test_something_else_blocking_ends_a_posture_at_once() -> None:
    posture = Posture(HeightParams())
    posture.update(assess(trace(box=(0.50, 0.0, 0.02))), (0.0, 0.0, 0.0))
    assert posture.kind == "step"
    assert posture.update(assess(trace(box=(0.3, 0.0, 0.3))), (0.05, 0.0, 0.0)) is not None
    assert posture.kind == "stand" and posture.step_height_m() is None


def test_no_beams_is_clear() -> None:
    assert assess([]).kind == "clear"


def test_bad_params_are_refused() -> None:
    with pytest.raises(InputError, match="look_ahead_m"):
        HeightParams(look_ahead_m=0.0)
    with pytest.raises(InputError, match="max_slope_deg"):
        HeightParams(max_slope_deg=75.0)


@given(st.floats(0.05, 0.7), st.floats(0.005, 0.035))
def test_a_low_bar_is_never_gone_around(s0: float, top: float) -> None:
    """Property: a bar below the foot beam is stepped over or not yet seen, never blocked."""
    assert assess(trace(box=(s0, 0.0, top))).kind in ("clear", "low")


@given(st.floats(0.05, 0.6), st.floats(0.175, 0.3))
def test_an_overhang_over_the_standing_robot_is_clear(s0: float, underside: float) -> None:
    """Property: an overhang above the knees (the free 0.17 m beam) is not in the way."""
    assert assess(trace(box=(s0, underside, 0.6))).kind == "clear"


@given(st.floats(0.05, 0.6), st.floats(0.165, 0.3))
def test_an_overhang_over_the_crouched_robot_is_crouched_under_or_clear(
    s0: float, underside: float
) -> None:
    """Property: an overhang above the crouch beam (0.16 m) is never taken for a wall."""
    assert assess(trace(box=(s0, underside, 0.6))).kind in ("clear", "overhang")


# ------------------------------------------------------------- the side height beams
PAPER7 = PAPER_SENSORS[:7]
SIDE_BEAMS = tuple(
    s._replace(name=f"{s.name}_{kind}", height_m=h, planar=False)
    for s in PAPER7[1:]
    for kind, h in (("foot", 0.04), ("crouch", 0.16))
)
LAYOUT = PAPER7 + SIDE_BEAMS
NAMES = tuple(s.name for s in LAYOUT)


def readings(**d: float) -> np.ndarray:
    return np.array([d.get(n, 1.0) for n in NAMES])


def test_each_side_reads_the_nearest_of_its_beams_that_see_something() -> None:
    out = blocking_sides(readings(R2=0.8, R2_foot=0.35, L1_crouch=0.5, L3=0.4), LAYOUT)
    got = dict(zip(NAMES, out, strict=True))
    assert got["R2"] == 0.35  # the bar under R2, seen by R2_foot
    assert got["L1"] == 0.5  # the overhang over L1, seen by L1_crouch
    assert got["L3"] == 0.4  # R3's own reading, nothing nearer
    assert got["front"] == 1.0 and got["R1"] == 1.0
    assert got["R2_foot"] == 0.35  # the beams themselves unchanged


def test_a_side_beam_reading_its_range_changes_nothing_and_the_front_is_not_merged() -> None:
    short = tuple(s._replace(range_m=0.5) if not s.planar else s for s in LAYOUT)
    assert (blocking_sides(readings(R2_foot=0.5), short) == readings(R2_foot=0.5)).all()
    front_foot = PAPER7[0]._replace(name="front_foot", height_m=0.04, planar=False)
    layout = (*LAYOUT, front_foot)
    d = np.append(readings(), 0.3)
    assert blocking_sides(d, layout)[0] == 1.0  # the front's beams are assess()'s


def test_the_iwa_steps_away_from_what_only_a_side_beam_sees() -> None:
    """R3 on the merged reading: a 9 cm bar 0.15 m off the right (R1_foot) is stepped
    away from; with B5 off the IWA reads R1 alone, as the paper does, and walks on."""
    from hexakit.iwa.algorithm import IWA, IWAParams
    from hexakit.iwa.interface import Observation

    def mode(body_height: bool) -> str:
        iwa = IWA(IWAParams(body_height=body_height))
        o = Observation(0.0, readings(R1_foot=0.15), NAMES, (0.0, 0.0, 0.0), (5.0, 0.0, 0.25))
        o = dataclasses.replace(o, sensors=LAYOUT)
        iwa.decide(o)
        return iwa.state

    assert mode(True) == "SIDESTEP_LEFT"
    assert mode(False) == "FORWARD"


# ------------------------------------------------- B5's settings as iwa's parameters
def test_b5s_settings_are_iwa_parameters_with_heightparams_defaults() -> None:
    from hexakit.iwa.algorithm import IWAParams

    names = {f.name for f in dataclasses.fields(IWAParams)}
    assert set(HeightParams.names()) <= names
    assert IWAParams().heights == HeightParams()  # one home: HeightParams' defaults


def test_b5s_settings_are_set_from_the_controller_table_and_param() -> None:
    from hexakit.iwa.registry import make_controller
    from hexakit.sim import controller_for
    from hexakit.world import parse_scenario

    c = make_controller("iwa", {"max_step_m": 0.03, "hold_past_m": 0.3}, "--param")
    assert c.heights.max_step_m == 0.03 and c.posture.params.hold_past_m == 0.3
    text = (
        'name = "t"\nduration_s = 1.0\n[start]\nx = 0.0\ny = 0.0\n[goal]\nx = 3.0\ny = 0.0\n'
        "[controller]\nmax_crouch_m = 0.01\nlook_ahead_m = 0.8\n"
    )
    sc = parse_scenario(text, "t.toml")
    c = controller_for(sc, None, {"step_raise_m": 0.0})
    h = c.heights
    assert (h.max_crouch_m, h.look_ahead_m, h.step_raise_m) == (0.01, 0.8, 0.0)
    assert c.posture.height_offset_m() == 0.0


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("look_ahead_m", 0.0, r"look_ahead_m must be a positive number, got 0.0"),
        ("max_crouch_m", -0.01, r"max_crouch_m must be a number >= 0, got -0.01"),
        ("max_slope_deg", 70.0, r"max_slope_deg must be below 60 \(deg\), got 70.0"),
        ("max_step_m", 0.5, r"max_step_m must be at most 0.1 m \(the highest swing"),
        (
            "max_crouch_m",
            1.0,
            r"max_crouch_m must be at most 0.02 m \(a deeper crouch does not walk",
        ),
        ("step_raise_m", 1e9, r"step_raise_m must be at most 0.03 m"),
        ("crouched_top_m", 0.2, r"crouched_top_m must be at most robot_top_m = 0.166 m"),
        ("hold_past_m", "far", r"hold_past_m must be a finite number"),
        ("step_margin_m", True, r"step_margin_m must be a finite number"),
    ],
)
def test_bad_b5_settings_are_refused_in_one_line(key: str, value: object, message: str) -> None:
    from hexakit.iwa.registry import make_params

    with pytest.raises(InputError, match=r"^--param: .*" + message) as exc:
        make_params("iwa", {key: value}, "--param")
    assert "\n" not in str(exc.value)


def test_the_papers_iwa_has_no_b5_settings() -> None:
    from hexakit.iwa.registry import make_params

    with pytest.raises(InputError, match="unknown key 'max_step_m'"):
        make_params("iwa-paper", {"max_step_m": 0.03}, "--param")
