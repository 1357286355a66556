"""The mapping's faster forms give what they were, bit for bit (issue 12)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hexakit.iwa.interface import PAPER_SENSORS
from hexakit.mapping.cones import SensorCone, rays_per_cone, update_from_readings
from hexakit.mapping.grid import OccupancyGrid, RaySegments, logit, traverse
from hexakit.planar import to_world

CONES = tuple(
    SensorCone(s.name, s.x_m, s.y_m, s.bearing_rad, s.cone_rad, s.range_m) for s in PAPER_SENSORS
)


def _traverse_reference(o, u, L, cell_m) -> RaySegments:  # traverse as first written
    n = len(L)
    steps = int(np.ceil(L.max() / cell_m)) + 2
    k = np.arange(steps)
    crossings = [np.zeros((n, 1))]
    for axis in (0, 1):
        d = u[:, axis]
        moving = np.abs(d) > 1e-12
        safe = np.where(moving, d, 1.0)
        first_line = np.where(
            d > 0, np.floor(o[:, axis] / cell_m) + 1, np.ceil(o[:, axis] / cell_m) - 1
        )
        t0 = (first_line * cell_m - o[:, axis]) / safe
        dt = cell_m / np.abs(safe)
        t = np.where(moving[:, None], t0[:, None] + k[None, :] * dt[:, None], np.inf)
        crossings.append(t)
    T = np.sort(np.minimum(np.concatenate(crossings, axis=1), L[:, None]), axis=1)
    near, far = T[:, :-1], T[:, 1:]
    ray, seg = np.nonzero(far - near > 1e-12)
    mid = 0.5 * (near[ray, seg] + far[ray, seg])
    ij = np.floor((o[ray] + mid[:, None] * u[ray]) / cell_m).astype(np.int64)
    far_t = far[ray, seg]
    last = np.ones(len(ray), dtype=bool)
    last[:-1] = ~((ray[:-1] == ray[1:]) & np.all(ij[:-1] == ij[1:], axis=1))
    return RaySegments(ray[last].astype(np.int64), ij[last, 0], ij[last, 1], far_t[last])


@settings(max_examples=150, deadline=None)
@given(
    origins=arrays(np.float64, (6, 2), elements=st.floats(-2.0, 2.0)),
    angles=arrays(np.float64, 6, elements=st.floats(-4.0, 4.0)),
    lengths=arrays(np.float64, 6, elements=st.floats(0.0, 1.5)),
    on_lines=st.booleans(),
)
def test_traverse_is_what_it_was(origins, angles, lengths, on_lines) -> None:
    if on_lines:  # rays from grid lines and along them: the rounding cases
        origins = np.round(origins / 0.05) * 0.05
        angles = np.round(angles / (math.pi / 4)) * (math.pi / 4)
    u = np.column_stack([np.cos(angles), np.sin(angles)])
    got, want = traverse(origins, u, lengths, 0.05), _traverse_reference(origins, u, lengths, 0.05)
    for a, b in zip(got, want, strict=True):
        assert a.dtype == b.dtype and np.array_equal(a, b)


def _update_reference(grid: OccupancyGrid, pose, cones, distances) -> None:
    """update_from_readings as first written: everything derived here, then update_rays."""
    d = np.asarray(distances, dtype=float).reshape(-1)
    counts = [rays_per_cone(cone, grid.cell_m) for cone in cones]
    which = np.repeat(np.arange(len(cones)), counts)
    frac = np.concatenate([np.zeros(1) if n == 1 else np.arange(n) / (n - 1) - 0.5 for n in counts])
    width = np.array([cone.cone_rad for cone in cones])
    bearing = np.array([cone.bearing_rad for cone in cones])[which] + width[which] * frac
    mount = np.array([[cone.x_m, cone.y_m] for cone in cones])[which]
    rng = np.array([cone.range_m for cone in cones])
    hit_cone = d < rng - 1e-6
    length = np.clip(d, 0.0, rng)[which]
    hit = hit_cone[which]
    origin = to_world(mount, pose)
    a = pose[2] + bearing
    ends = origin + length[:, None] * np.column_stack([np.cos(a), np.sin(a)])
    grid.ensure_points(ends)
    ij = np.floor(ends / grid.cell_m).astype(np.int64)
    ia, ib = ij[:, 0] - grid.offset[0], ij[:, 1] - grid.offset[1]
    is_open = grid.logodds[ia, ib] >= logit(0.5)
    key = (which * grid.logodds.shape[0] + ia) * grid.logodds.shape[1] + ib
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    cell_cone, cell_open = which[first], is_open[first]
    open_per_cone = np.bincount(cell_cone, weights=cell_open, minlength=len(cones))
    cells_per_cone = np.bincount(cell_cone, minlength=len(cones))
    share = np.where(
        (open_per_cone == 0)[cell_cone],
        1.0 / np.maximum(cells_per_cone[cell_cone], 1),
        cell_open / np.maximum(open_per_cone[cell_cone], 1),
    )
    weights = np.where(hit, share[inverse.reshape(-1)], 0.0)
    grid.update_rays(pose, mount, bearing, length, hit, weights)


@settings(max_examples=40, deadline=None)
@given(
    readings=st.lists(arrays(np.float64, 8, elements=st.floats(0.05, 1.2)), min_size=1, max_size=4),
    poses=st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-4, 4)), min_size=4),
    noise=st.sampled_from([0.0, 0.02]),
)
def test_update_from_readings_is_what_it_was(readings, poses, noise) -> None:
    from hexakit.mapping.grid import SensorModel

    ours, theirs = (OccupancyGrid(0.05, SensorModel(noise_std_m=noise)) for _ in range(2))
    for d, pose in zip(readings, poses, strict=False):
        update_from_readings(ours, pose, CONES, d)
        _update_reference(theirs, pose, CONES, d)
        assert ours.offset == theirs.offset and ours.version == theirs.version
        assert np.array_equal(ours.logodds, theirs.logodds)
