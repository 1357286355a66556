"""Properties that hold for any readings (hypothesis): safety and the gait's limits."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hexakit.iwa import GAIT_LIMITS, IWA, IWAParams, Observation, PaperIWA
from hexakit.iwa.registry import CONTROLLERS, make_controller

NAMES = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
reading = st.floats(0.0, 1.0, allow_nan=False)
step = st.tuples(
    st.lists(reading, min_size=7, max_size=7),
    st.floats(-0.05, 0.05),  # dx, m
    st.floats(-0.05, 0.05),  # dy, m
    st.floats(-0.3, 0.3),  # dyaw, rad
)
runs = st.lists(step, min_size=1, max_size=60)


def observations(run: list[tuple[list[float], float, float, float]]) -> list[Observation]:
    out, x, y, yaw = [], 0.0, 0.0, 0.0
    for k, (d, dx, dy, dyaw) in enumerate(run):
        x, y, yaw = x + dx, y + dy, yaw + dyaw
        out.append(Observation(0.05 * k, np.array(d), NAMES, (x, y, yaw), (3.0, 0.5, 0.25)))
    return out


@settings(max_examples=150, deadline=None)
@given(runs)
def test_the_iwa_never_walks_forward_with_the_front_below_dcr(run: list) -> None:  # type: ignore[type-arg]
    for cls in (PaperIWA, IWA):
        c = cls()
        for o in observations(run):
            cmd = c.decide(o)
            if o.reading("front") < c.params.d_cr_m:
                assert cmd.vx <= 0.0, (cls.name, o, c.state)


@settings(max_examples=40, deadline=None)
@given(runs)
def test_every_controller_commands_within_the_gaits_limits(run: list) -> None:  # type: ignore[type-arg]
    for name in CONTROLLERS:
        c = make_controller(name)
        for o in observations(run):
            cmd = c.decide(o)
            assert GAIT_LIMITS.admits(cmd), (name, cmd)


@settings(max_examples=100, deadline=None)
@given(runs)
def test_the_iwa_with_every_switch_off_is_the_papers(run: list) -> None:  # type: ignore[type-arg]
    off = IWAParams(
        boundary_following=False,
        no_progress_escape=False,
        rear_aware_reversing=False,
        loop_detection=False,
    )
    paper_fields = {f.name for f in dataclasses.fields(PaperIWA.Params)}
    paper = PaperIWA(PaperIWA.Params(**{k: getattr(off, k) for k in paper_fields}))
    iwa = IWA(off)
    for o in observations(run):
        assert iwa.decide(o) == paper.decide(o)
        assert iwa.state == paper.state
    assert iwa.events == paper.events
