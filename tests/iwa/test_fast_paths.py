"""The controllers' fast paths give their references' results bit for bit (issue 12)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hexakit.iwa.dwa import touching, touching_fast
from hexakit.iwa.goal import clip
from hexakit.iwa.heights import blocking_readings, blocking_sides, side_beam_pairs
from hexakit.iwa.interface import PAPER_SENSORS, Observation, per_layout
from hexakit.planar import to_world_xy
from tests.iwa.test_heights import LAYOUT

coord = st.floats(-3.0, 3.0, allow_nan=False)
FINITE = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=200, deadline=None)
@given(
    path=arrays(
        np.float64, st.tuples(st.integers(0, 4), st.integers(1, 6), st.just(2)), elements=coord
    ),
    points=arrays(np.float64, st.tuples(st.integers(0, 12), st.just(2)), elements=coord),
    reach=st.floats(0.01, 2.0),
)
def test_touching_fast_is_touching(path: np.ndarray, points: np.ndarray, reach: float) -> None:
    assert np.array_equal(touching_fast(path, points, reach), touching(path, points, reach))


@settings(max_examples=100, deadline=None)
@given(
    points=arrays(np.float64, st.tuples(st.integers(1, 6), st.just(2)), elements=coord),
    reach=st.floats(0.01, 2.0),
    k=st.integers(0, 5),
    data=st.data(),
)
def test_touching_fast_on_the_threshold(points: np.ndarray, reach: float, k: int, data) -> None:
    """Path points exactly ``reach`` (as hypot rounds it) from a point, and a hair inside
    and outside: the band's cases, decided by the reference."""
    p = points[k % len(points)]
    angle = data.draw(st.floats(-math.pi, math.pi))
    ring = p + reach * np.array([math.cos(angle), math.sin(angle)])
    path = np.stack([ring, p + (ring - p) * (1 - 1e-15), p + (ring - p) * (1 + 1e-15)])
    assert np.array_equal(touching_fast(path, points, reach), touching(path, points, reach))


def test_touching_fast_outside_its_safe_range() -> None:
    points = np.array([[0.0, 0.0], [np.nan, 1.0], [np.inf, 0.0]])
    path = np.array([[[0.1, 0.0], [5.0, 5.0], [1e200, 0.0]]])
    for pts in (points, points[:1], points[[0, 2]]):
        assert np.array_equal(touching_fast(path, pts, 0.3), touching(path, pts, 0.3))
    assert touching_fast(path, np.zeros((0, 2)), 0.3).shape == (1, 3)


SPECIAL = st.sampled_from([0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, math.inf, -math.inf])


@given(x=FINITE | SPECIAL | st.just(math.nan), lo=FINITE | SPECIAL, hi=FINITE | SPECIAL)
def test_clip_is_numpys(x: float, lo: float, hi: float) -> None:
    ours, numpys = clip(x, lo, hi), float(np.clip(x, lo, hi))
    assert ours.hex() == numpys.hex() or (math.isnan(ours) and math.isnan(numpys))


def _hit_points_reference(obs: Observation, spread_rad: float | None) -> np.ndarray:
    """Observation.hit_points as it was written first: one to_world_xy per point."""
    pts = []
    planar = obs.planar()
    for info, d in zip(planar.sensor_geometry(), planar.distances, strict=True):
        if d >= info.range_m - 1e-9:
            continue
        n = 1 if not spread_rad else 1 + math.ceil(info.cone_rad / spread_rad)
        offsets = [0.0] if n == 1 else np.linspace(-0.5, 0.5, n) * info.cone_rad
        for off in offsets:
            bx = info.x_m + d * math.cos(info.bearing_rad + off)
            by = info.y_m + d * math.sin(info.bearing_rad + off)
            pts.append(to_world_xy(bx, by, obs.pose))
    return np.array(pts, dtype=np.float64).reshape(-1, 2)


@settings(max_examples=100, deadline=None)
@given(
    d=arrays(np.float64, 7, elements=st.floats(0.0, 1.0)),
    pose=st.tuples(coord, coord, st.floats(-10.0, 10.0)),
    spread=st.sampled_from([None, 0.0, math.radians(10.0), 0.05]),
)
def test_hit_points_is_the_per_point_transform(d: np.ndarray, pose, spread) -> None:
    names = tuple(s.name for s in PAPER_SENSORS[:7])
    obs = Observation(0.0, d, names, pose, (5.0, 0.0, 0.25), sensors=PAPER_SENSORS[:7])
    assert np.array_equal(obs.hit_points(spread), _hit_points_reference(obs, spread))


def test_per_layout_keys_by_identity() -> None:
    calls = []

    @per_layout
    def count(layout: tuple[int, ...], k: float) -> tuple[int, ...]:
        calls.append(layout)
        return tuple(v * 2 for v in layout)

    a, one = (1, 2, 3), 1.0
    assert count(a, one) == (2, 4, 6) and count(a, one) == (2, 4, 6)
    assert len(calls) == 1  # the same objects: worked out once
    assert count(tuple([1, 2, 3]), one) == (2, 4, 6) and len(calls) == 2  # an equal new one
    count(a, 2.0)
    assert len(calls) == 3  # another number
    count([1, 2, 3], one)  # type: ignore[arg-type]
    count([1, 2, 3], one)  # type: ignore[arg-type]
    assert len(calls) == 5  # a list is never kept


def _blocking_sides_reference(distances: np.ndarray, sensors) -> np.ndarray:
    """heights.blocking_sides as first written, on the array."""
    out = np.array(distances, dtype=np.float64)
    for i, j in side_beam_pairs(sensors):
        if distances[j] < sensors[j].range_m * (1.0 - 1e-6):
            out[i] = min(out[i], float(distances[j]))
    return out


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_blocking_sides_on_floats_is_what_it_was(data) -> None:
    d = data.draw(arrays(np.float64, len(LAYOUT), elements=st.floats(0.0, 1.0)))
    want = _blocking_sides_reference(d, LAYOUT)
    assert np.array_equal(blocking_sides(d, LAYOUT), want)
    assert np.array_equal(np.array(blocking_readings(d.tolist(), LAYOUT)), want)


@given(
    st.lists(st.sampled_from(["front", "R1", "R2", "L1", "rear"]), min_size=1, max_size=8),
    st.data(),
)
def test_a_reading_by_name_is_the_first_sensor_of_that_name(
    names: list, data: st.DataObject
) -> None:  # type: ignore[type-arg]
    """Observation.reading (a name → distance table made once) answers what indexing the
    names gives: the first sensor of the name; a name not there is a ValueError naming
    the sensors."""
    d = np.array(data.draw(st.lists(FINITE, min_size=len(names), max_size=len(names))))
    obs = Observation(0.0, d, tuple(names), (0.0, 0.0, 0.0), (1.0, 0.0, 0.25))
    for name in set(names):
        assert obs.reading(name) == float(d[names.index(name)])
    with pytest.raises(ValueError, match="no sensor called 'L3'; the sensors are"):
        obs.reading("L3")
