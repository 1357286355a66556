"""Reading heights ahead (hexakit.iwa.heights) on beams traced by hand.

The layout used here: beams on the body's front edge (x = 0.12 m), horizontal at 0.04,
0.10, 0.12 and 0.22 m, and one at 0.10 m tilted down to meet flat ground 0.40 m ahead.
Each case traces the beams against a made-up obstacle with plain geometry.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexakit.errors import InputError
from hexakit.iwa.heights import Beam, HeightParams, Posture, assess

X = 0.12
TILT = math.atan2(0.10, 0.40)
HORIZONTAL = {"front_step": 0.04, "front": 0.10, "front_head": 0.12, "front_high": 0.22}
RANGE = 1.0


def trace(
    box: tuple[float, float, float] | None = None,
    ramp: tuple[float, float] | None = None,
    offset: float = 0.0,
) -> list[Beam]:
    """Beams against a box (near face s0 m ahead of the front edge, z from z0 to z1) or a
    ramp (starting s0 m ahead, slope tan a), on flat ground; ``offset`` lowers the body."""
    beams = []
    for name, h, tilt in [("front_low", 0.10, TILT), *((n, h, 0.0) for n, h in HORIZONTAL.items())]:
        h += offset
        d = RANGE
        if tilt > 0:
            d = min(d, h / math.sin(tilt))  # flat ground
        if box is not None:
            s0, z0, z1 = box
            z_at = h - s0 * math.tan(tilt)  # the beam's height at the face
            if z0 <= z_at <= z1:
                d = min(d, s0 / math.cos(tilt))
        if ramp is not None:
            s0, slope = ramp
            # beam z = h − s·tan(tilt) meets ground z = (s − s0)·slope
            s = (h + s0 * slope) / (slope + math.tan(tilt))
            if s > s0:
                d = min(d, s / math.cos(tilt))
        beams.append(Beam(name, X, h, tilt, RANGE, min(d, RANGE)))
    return beams


def test_open_flat_ground_is_clear() -> None:
    assert assess(trace()).kind == "clear"


def test_a_wall_is_blocked_at_its_distance() -> None:
    ahead = assess(trace(box=(0.30, 0.0, 0.3)))
    assert ahead.kind == "blocked" and ahead.distance_m == pytest.approx(0.30)


def test_a_2cm_bar_is_stepped_over() -> None:
    ahead = assess(trace(box=(0.36, 0.0, 0.02)))  # the tilted beam meets its face
    assert ahead.kind == "low"
    assert ahead.bound_m == 0.04  # proven below the free 0.04 m beam
    posture = Posture(HeightParams())
    assert posture.update(ahead, (0.0, 0.0, 0.0)) is not None
    assert posture.step_height_m() == pytest.approx(0.04 + HeightParams().step_margin_m)
    assert posture.height_offset_m() == 0.0


def test_a_9cm_bar_is_gone_around() -> None:
    ahead = assess(
        trace(box=(0.30, 0.0, 0.09))
    )  # seen at 0.04, free at 0.10: not proven low enough
    assert ahead.kind == "blocked" and ahead.distance_m == pytest.approx(0.30)


def test_a_table_is_crouched_under_and_the_crouch_holds_beneath_it() -> None:
    table = (0.30, 0.125, 0.4)
    ahead = assess(trace(box=table))
    assert ahead.kind == "overhang" and ahead.bound_m == 0.12
    posture = Posture(HeightParams())
    assert posture.update(ahead, (0.0, 0.0, 0.0)) == ("crouch", ahead.cause)
    down = posture.height_offset_m()
    assert -HeightParams().max_crouch_m <= down < 0
    assert HeightParams().robot_top_m + down < 0.125  # the crouched top passes under
    # Crouched, the beams are lower: the 0.22 m beam still meets the table, nothing else.
    seen = assess(trace(box=(0.1, 0.125, 0.4), offset=down))
    assert posture.passable(seen)
    posture.update(seen, (0.2, 0.0, 0.0))
    assert posture.kind == "crouch"
    # Past it by hold_past_m: stand again.
    change = posture.update(assess(trace(offset=down)), (0.2 + 0.1 + 0.12 + 0.5, 0.0, 0.0))
    assert change is not None and change[0] == "stand"


def test_a_low_overhang_that_a_crouch_cannot_pass_is_blocked() -> None:
    assert assess(trace(box=(0.30, 0.105, 0.4))).kind == "blocked"  # hits the 0.12 m beam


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
    posture.update(assess(trace(box=(0.36, 0.0, 0.02))), (0.0, 0.0, 0.0))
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
