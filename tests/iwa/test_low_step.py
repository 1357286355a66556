"""``iwa`` steps over only a top a foot may stand on (``max_stand_m``): a top between
that and the highest swing could be crossed only if thinner than a stride, which the
beams cannot tell, so it is gone around (the trial's ``lowblock``: it stalled)."""

from __future__ import annotations

import math

import pytest

from hexakit.errors import InputError
from hexakit.gait.command import MAX_STEP_UP_M
from hexakit.iwa.heights import Beam, HeightParams, assess
from hexakit.world.world import STANDABLE_MAX_M

X, LOW_TILT, TOP = 0.12, math.radians(10.0), 0.035


def beams(foot_m: float) -> list[Beam]:
    """A deep block 3.5 cm tall ahead: ``front_low`` meets its top, the level beams (the
    lowest at ``foot_m``) read free."""
    along = (0.10 - TOP) / math.tan(LOW_TILT)
    return [
        Beam("front_low", X, 0.10, LOW_TILT, 0.10 / math.sin(LOW_TILT), along / math.cos(LOW_TILT)),
        Beam("front_foot", X, foot_m, 0.0, 1.0, 1.0),
        Beam("front", X, 0.10, 0.0, 1.0, 1.0),
    ]


def test_a_top_proven_below_what_a_foot_stands_on_is_stepped_over() -> None:
    assert assess(beams(0.04), HeightParams()).kind == "low"


def test_a_top_that_may_be_above_what_a_foot_stands_on_is_blocked() -> None:
    tall_swing = HeightParams(max_step_m=0.06)  # a swing that clears 5 cm
    assert assess(beams(0.05), tall_swing).kind == "blocked"
    cautious = HeightParams(max_stand_m=0.03)  # proven below 4 cm is not enough for it
    assert assess(beams(0.04), cautious).kind == "blocked"


def test_max_stand_m_is_at_most_what_a_foot_stands_on() -> None:
    """Above the world's standable height it would bring the stall back: refused."""
    with pytest.raises(InputError, match=r"max_stand_m must be at most 0\.04 m"):
        HeightParams(max_stand_m=0.05)
    assert HeightParams().max_stand_m == MAX_STEP_UP_M == STANDABLE_MAX_M
