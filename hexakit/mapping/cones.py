"""From proximity readings to rays on the grid: the sonar cone model.

A hexakit proximity sensor casts several rays across a cone and reports one number, the
nearest hit over them (:mod:`hexakit.world.sensors`). A controller sees only that number
per sensor (:class:`~hexakit.iwa.interface.Observation`): it does not know which ray
produced it, nor what the other rays saw. So a reading ``d`` of a cone of half-angle
``w/2`` at bearing ``β`` says exactly two things:

1. nothing inside the cone is nearer than ``d``: every cell of the cone's sector up to
   ``d`` is **free**;
2. something lies on the cone's **arc** at ``d`` (when ``d`` is below the range), but not
   where: one hit's worth of **occupied** evidence belongs to the arc as a whole.

This is the classic sonar cone model (Moravec & Elfes 1985; Thrun, Burgard & Fox,
*Probabilistic Robotics*, §9.2). It is written here as rays for
:meth:`~hexakit.mapping.grid.OccupancyGrid.update_rays`: the sector is fanned into
rays dense enough that neighbouring rays are at most one cell apart at full range, each
of length ``d``. The hit is shared: each of the ``k`` arc cells not already known to be
free gets ``1/k`` of the occupied increment, and an arc cell the map already holds free
gets none, so the evidence concentrates where the obstacle can be (one arc cell left: the
whole hit). A max-range reading is free over the whole sector and occupies nothing.
A reading its caller flags as no hit (``hits``: the navigator's beam that met rising
ground) is free up to the reading and occupies nothing either.

Why not "the centre ray hit": that places a box seen at the edge of a 70° cone 35° away
from where it is, and the error never averages out. Why not "every ray hit": a wall of
arc cells 1.2 m wide in front of a post. The shared arc costs a little sharpness; it is
right about what the reading knows, and other poses and other sensors (whose free sectors
cross the arc) sharpen it. Its known limit: arc cells beside an obstacle, at the same
range, are seen free only once the obstacle has left the cone. The model also assumes
the cone is seen whole; the simulated sensor casts a finite fan, so a thin post between
two of its rays is missed by the sensor and called free here.

The sensors' geometry (mount, bearing, cone, range) comes with each observation
(``Observation.sensor_geometry()``, the world's mounts in a simulation);
:func:`cones_from_mounts` reads it from mount-like records.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError
from hexakit.mapping.grid import OccupancyGrid, logit
from hexakit.planar import to_world

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


class SensorCone(NamedTuple):
    """Where one proximity sensor sits and what part of the plane it sees."""

    name: str
    """The sensor's name (``"front"``, ``"R1"``, ...), as in ``Observation.sensor_names``."""
    x_m: float
    """Mount position, body frame, m (REP 103: x forward)."""
    y_m: float
    """Mount position, body frame, m (y left)."""
    bearing_rad: float
    """Direction of the cone's centre, rad, counter-clockwise from body +x."""
    cone_rad: float
    """Full angle of the cone, rad (0: a single ray)."""
    range_m: float
    """The sensor's range, m: a reading this large means nothing was seen."""


class MountLike(Protocol):
    """Anything shaped like :class:`hexakit.world.sensors.SensorMount`."""

    @property
    def name(self) -> str: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def yaw(self) -> float: ...
    @property
    def beam_width(self) -> float: ...
    @property
    def range_m(self) -> float: ...


def cones_from_mounts(mounts: Sequence[MountLike]) -> tuple[SensorCone, ...]:
    """The cones of sensor mounts (e.g. a world's ``ProximitySensors.mounts``)."""
    return tuple(SensorCone(m.name, m.x, m.y, m.yaw, m.beam_width, m.range_m) for m in mounts)


def rays_per_cone(cone: SensorCone, cell_m: float) -> int:
    """Rays that fan ``cone`` so neighbours are at most one cell apart at full range."""
    if cone.cone_rad <= 0:
        return 1
    return max(2, math.ceil(cone.cone_rad * cone.range_m / cell_m) + 1)


def update_from_readings(
    grid: OccupancyGrid,
    pose: tuple[float, float, float],
    cones: Sequence[SensorCone],
    distances_m: ArrayLike,
    hits: ArrayLike | None = None,
) -> None:
    """Add one reading of every sensor to ``grid`` by the sonar cone model (module doc).

    Parameters
    ----------
    grid : OccupancyGrid
    pose : (x, y, yaw)
        Body pose in the world: m, m, rad.
    cones : sequence of SensorCone
        One per reading, in the readings' order.
    distances_m : (n,) array_like, m
        The readings; ``>= range_m`` (within 1 µm) means nothing was seen.
    hits : (n,) array_like of bool, optional
        Whether each reading is an obstacle's. Default: every reading below its range.
        False for a reading below the range says "free up to here, and nothing known
        beyond": the sector is free up to the reading and no arc cell is occupied (what
        the navigator makes of a beam that met rising ground, not an obstacle).
    """
    d = np.asarray(distances_m, dtype=float).reshape(-1)
    if len(d) != len(cones):
        raise InputError(f"update_from_readings: {len(d)} readings for {len(cones)} cones")
    # Fan every cone into rays: which cone each ray belongs to, its bearing and mount.
    which, bearing, mount, rng = fan(tuple(cones), grid.cell_m)
    hit_cone = d < rng - 1e-6
    if hits is not None:
        said = np.asarray(hits, dtype=bool).reshape(-1)
        if len(said) != len(cones):
            raise InputError(f"update_from_readings: {len(said)} hit flags for {len(cones)} cones")
        hit_cone = hit_cone & said
    length = np.clip(d, 0.0, rng)[which]
    hit = hit_cone[which]

    # The arc cell of each ray of a cone that hit, and its share of the hit.
    origin = to_world(mount, pose)  # the sensors' positions, world frame
    a = float(pose[2]) + bearing
    u = np.column_stack([np.cos(a), np.sin(a)])
    ends = origin + length[:, None] * u
    grid.ensure_points(ends)
    ij = np.floor(ends / grid.cell_m).astype(np.int64)
    ia, ib = ij[:, 0] - grid.offset[0], ij[:, 1] - grid.offset[1]
    is_open = grid.logodds[ia, ib] >= logit(0.5)  # not known free: the hit may be there
    # One key per (cone, arc cell): each arc cell counts once in its cone's share.
    key = (which * grid.logodds.shape[0] + ia) * grid.logodds.shape[1] + ib
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    cell_cone, cell_open = which[first], is_open[first]
    open_per_cone = np.bincount(cell_cone, weights=cell_open, minlength=len(cones))
    cells_per_cone = np.bincount(cell_cone, minlength=len(cones))
    # The map contradicts the reading (every arc cell free): trust the reading.
    contradicted = open_per_cone == 0
    share = np.where(
        contradicted[cell_cone],
        1.0 / np.maximum(cells_per_cone[cell_cone], 1),
        cell_open / np.maximum(open_per_cone[cell_cone], 1),
    )
    weights = np.where(hit, share[inverse.reshape(-1)], 0.0)
    # update_rays(pose, mount, bearing, length, hit, weights), with the rays made here.
    grid.update_world_rays(origin, u, length, hit, weights)


@functools.lru_cache(maxsize=64)
def fan(
    cones: tuple[SensorCone, ...], cell_m: float
) -> tuple[IntArray, FloatArray, FloatArray, FloatArray]:
    """The rays that fan ``cones`` (:func:`rays_per_cone` each, evenly across the cone):
    which cone each ray is of (r,), its bearing (r,), rad, and its mount (r, 2), m, body
    frame; and each cone's range (n,), m. Worked out once per layout and cell; the
    arrays are read-only (shared)."""
    counts = [rays_per_cone(cone, cell_m) for cone in cones]
    which = np.repeat(np.arange(len(cones)), counts)
    frac = np.concatenate([np.zeros(1) if n == 1 else np.arange(n) / (n - 1) - 0.5 for n in counts])
    width = np.array([cone.cone_rad for cone in cones])
    bearing = np.array([cone.bearing_rad for cone in cones])[which] + width[which] * frac
    mount = np.array([[cone.x_m, cone.y_m] for cone in cones])[which]
    rng = np.array([cone.range_m for cone in cones])
    for array in (which, bearing, mount, rng):
        array.flags.writeable = False
    return which, bearing, mount, rng
