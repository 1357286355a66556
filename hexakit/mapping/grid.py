"""A log-odds occupancy grid in the world frame, filled from proximity rays.

The world is cut into square cells of ``cell_m`` (0.05 m by default) on one fixed
lattice: cell (I, J) covers ``[I·c, (I+1)·c) × [J·c, (J+1)·c)`` in the world frame
(REP 103: x forward at the start, y left, z up). The array holds a window of that lattice
and grows, in whole chunks, whenever a ray leaves it: no arena has to be known.

Each cell holds the log-odds ``l = log(p / (1 − p))`` of being occupied; 0 is unknown
(p = ½). One ray from ``o`` along ``u`` that measured ``d`` updates

- every cell it crosses before the measured point: ``l += l_free(δ) < 0`` (seen through);
- the cell holding the measured point, only when the ray hit something: ``l += l_occ > 0``;
- no cell past the measured point: the ray says nothing about what is behind a hit,
  and a max-range reading (no hit) marks free cells only.

and ``l`` is clamped to ``[l_min, l_max]`` so that a cell stays able to change its mind
(a moved obstacle, a noisy reading).

The increments come from a Gaussian range noise ``d = r + e, e ~ N(0, σ²)`` (σ =
``noise_std_m``) on top of two probabilities that describe the sensor when σ → 0, as
in OctoMap (Hornung et al. 2013: ``p_hit = 0.7``, ``p_miss = 0.4``, clamps 0.12 and 0.97):

    l_occ     = logit(½ + (p_hit − ½) · P(|e| ≤ c/2))      the surface is in this cell
    l_free(δ) = logit(½ − (½ − p_miss) · P(|e| ≤ δ))        the surface is not δ nearer

with ``P(|e| ≤ a) = erf(a / (σ√2))`` (1 when σ = 0) and δ the distance from the far
side of the crossed cell to the measured point. With no noise every crossed cell gets
the full ``logit(p_miss)`` and the hit cell the full ``logit(p_hit)``; with noise, cells
within a few σ of the measured point are left nearly unchanged, and the hit counts for
less.

Traversal is vectorised over all rays at once (Amanatides & Woo's grid walk, written as
arrays): the distances at which each ray crosses the vertical and the horizontal cell
boundaries are two arithmetic sequences; sorted together they cut the ray into segments
that each lie in one cell, and each segment's midpoint names its cell. Within one update
a cell is changed once: occupied evidence wins over free evidence from other rays, and
of several free increments the weakest is kept (a cell is not "more free" because many
rays of one reading crossed it).

Pure numpy: no pymunk, no world, no matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError
from hexakit.planar import to_world

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

_NUDGE_M = 1e-9  # how far past a measured point its cell is looked up (a hit on a boundary)


def logit(p: float) -> float:
    """The log-odds ``log(p / (1 − p))`` of a probability in (0, 1)."""
    return math.log(p / (1.0 - p))


@dataclass(frozen=True)
class SensorModel:
    """How much one ray's evidence counts (see the module docstring).

    Attributes
    ----------
    p_hit : float
        Probability that the cell holding a noiseless hit is occupied (> 0.5).
    p_miss : float
        Probability that a cell a noiseless ray crossed is occupied (< 0.5).
    p_min, p_max : float
        Clamps of the occupancy probability.
    noise_std_m : float, m
        Standard deviation σ of the Gaussian range noise (a scenario's ``noise_std_m``).
    """

    p_hit: float = 0.7
    p_miss: float = 0.4
    p_min: float = 0.12
    p_max: float = 0.97
    noise_std_m: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 < self.p_min < self.p_miss < 0.5 < self.p_hit < self.p_max < 1.0:
            raise InputError(
                "SensorModel: need 0 < p_min < p_miss < 0.5 < p_hit < p_max < 1, got "
                f"p_min={self.p_min}, p_miss={self.p_miss}, p_hit={self.p_hit}, "
                f"p_max={self.p_max}"
            )
        if not (math.isfinite(self.noise_std_m) and self.noise_std_m >= 0):
            raise InputError(f"SensorModel.noise_std_m must be >= 0 m, got {self.noise_std_m!r}")

    @property
    def l_min(self) -> float:
        """The lower clamp, log-odds."""
        return logit(self.p_min)

    @property
    def l_max(self) -> float:
        """The upper clamp, log-odds."""
        return logit(self.p_max)

    def _p_within(self, a_m: FloatArray) -> FloatArray:
        """``P(|e| ≤ a)`` for the range noise, elementwise (1 where σ = 0)."""
        a = np.asarray(a_m, dtype=float)
        if self.noise_std_m == 0.0:
            return np.ones_like(a)
        return np.asarray(
            np.vectorize(math.erf, otypes=[float])(
                np.maximum(a, 0.0) / (self.noise_std_m * 2**0.5)
            ),
            dtype=float,
        )

    def l_occ(self, cell_m: float) -> float:
        """Log-odds added to the cell holding a hit."""
        p = 0.5 + (self.p_hit - 0.5) * float(self._p_within(np.array(0.5 * cell_m)))
        return logit(p)

    def l_free(self, delta_m: FloatArray) -> FloatArray:
        """Log-odds added to a crossed cell whose far side is ``delta_m`` before the hit."""
        p = 0.5 - (0.5 - self.p_miss) * self._p_within(delta_m)
        return np.log(p / (1.0 - p))


class RaySegments(NamedTuple):
    """The cells a batch of rays crosses (see :func:`traverse`)."""

    ray: IntArray
    """(k,) which ray each segment belongs to."""
    i: IntArray
    """(k,) lattice index I of the segment's cell (x = I·c ... (I+1)·c)."""
    j: IntArray
    """(k,) lattice index J of the segment's cell."""
    t_far_m: FloatArray
    """(k,) distance along the ray (m) at which the segment leaves its cell."""


def traverse(
    origin_xy: ArrayLike, direction_xy: ArrayLike, length_m: ArrayLike, cell_m: float
) -> RaySegments:
    """Every cell each ray crosses from its origin to ``length_m``, all rays at once.

    Parameters
    ----------
    origin_xy : (n, 2) array_like, m, world frame
    direction_xy : (n, 2) array_like, unit vectors, world frame
    length_m : (n,) array_like, m
    cell_m : float, m

    Returns
    -------
    RaySegments
        One row per (ray, crossed cell), in order along each ray. The cell holding the
        end point is included when the ray ends inside it (not on its near boundary).
    """
    o = np.asarray(origin_xy, dtype=float).reshape(-1, 2)
    u = np.asarray(direction_xy, dtype=float).reshape(-1, 2)
    L = np.asarray(length_m, dtype=float).reshape(-1)
    n = len(L)
    if n == 0:
        empty = np.zeros(0, dtype=np.int64)
        return RaySegments(empty, empty, empty, np.zeros(0))
    steps = int(np.ceil(L.max() / cell_m)) + 2
    k = np.arange(steps)
    crossings = [np.zeros((n, 1))]
    for axis in (0, 1):
        d = u[:, axis]
        moving = np.abs(d) > 1e-12
        safe = np.where(moving, d, 1.0)
        # The first boundary ahead; a ray starting on a boundary and going backwards
        # crosses it at t = 0, which makes an empty segment (dropped below).
        first_line = np.where(
            d > 0, np.floor(o[:, axis] / cell_m) + 1, np.ceil(o[:, axis] / cell_m) - 1
        )
        t0 = (first_line * cell_m - o[:, axis]) / safe
        dt = cell_m / np.abs(safe)
        t = np.where(moving[:, None], t0[:, None] + k[None, :] * dt[:, None], np.inf)
        crossings.append(t)
    T = np.sort(np.minimum(np.concatenate(crossings, axis=1), L[:, None]), axis=1)
    near, far = T[:, :-1], T[:, 1:]
    valid = far - near > 1e-12
    ray, seg = np.nonzero(valid)
    # near[ray, seg] and far[ray, seg], as np.take of the flat rows (numpy's fancy
    # indexing of 2-D arrays is an order of magnitude slower for the same values).
    at = ray * T.shape[1] + seg
    near_t, far_t = T.take(at), T.take(at + 1)
    mid = 0.5 * (near_t + far_t)
    p = o.take(ray, axis=0) + mid[:, None] * u.take(ray, axis=0)
    ij = np.floor(p / cell_m).astype(np.int64)
    # A ray starting within rounding of a grid line crosses it a hair after t = 0: the
    # two pieces lie in one cell. Keep each run of one cell once (its last, farthest row).
    last = np.ones(len(ray), dtype=bool)
    same_cell = (ij[:-1, 0] == ij[1:, 0]) & (ij[:-1, 1] == ij[1:, 1])
    last[:-1] = ~((ray[:-1] == ray[1:]) & same_cell)
    return RaySegments(ray[last].astype(np.int64), ij[last, 0], ij[last, 1], far_t[last])


class OccupancyGrid:
    """A growing log-odds occupancy grid in the world frame.

    Parameters
    ----------
    cell_m : float, m
        Side of a cell.
    model : SensorModel, optional
    grow_m : float, m
        The array grows by at least this much on the side a ray left it.

    Attributes
    ----------
    logodds : (nx, ny) ndarray
        ``logodds[a, b]`` is the cell of lattice index ``(I0 + a, J0 + b)``.
    offset : (int, int)
        ``(I0, J0)``: the lattice index of ``logodds[0, 0]``.
    version : int
        Incremented by every update that changed a cell (planners use it).

    Examples
    --------
    A wall 1 m ahead of a robot at the origin, seen by one ray straight ahead:

    >>> g = OccupancyGrid(cell_m=0.1)
    >>> g.update_rays((0.0, 0.0, 0.0), [[0.0, 0.0]], [0.0], [1.0], [True])
    >>> g.occupied_at([(1.05, 0.05), (0.55, 0.05), (1.55, 0.05)]).tolist()
    [True, False, False]
    >>> g.free_at([(0.55, 0.05)]).tolist()
    [True]
    """

    def __init__(
        self, cell_m: float = 0.05, model: SensorModel | None = None, grow_m: float = 2.0
    ) -> None:
        if not (math.isfinite(cell_m) and cell_m > 0):
            raise InputError(f"OccupancyGrid: cell_m must be > 0 m, got {cell_m!r}")
        if not (math.isfinite(grow_m) and grow_m >= cell_m):
            raise InputError(f"OccupancyGrid: grow_m must be >= cell_m, got {grow_m!r}")
        self.cell_m = float(cell_m)
        self.model = model if model is not None else SensorModel()
        self.grow_cells = math.ceil(grow_m / cell_m)
        self.logodds: FloatArray = np.zeros((0, 0))
        self.offset = (0, 0)
        self.version = 0

    # ---------------------------------------------------------------- geometry
    @property
    def shape(self) -> tuple[int, int]:
        """(nx, ny), cells."""
        return (int(self.logodds.shape[0]), int(self.logodds.shape[1]))

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the array, m, world frame."""
        c, (i0, j0), (nx, ny) = self.cell_m, self.offset, self.shape
        return (i0 * c, (i0 + nx) * c, j0 * c, (j0 + ny) * c)

    def index_of(self, xy: ArrayLike) -> tuple[IntArray, IntArray]:
        """Array indices (a, b) of the cells holding world points ``(..., 2)`` (m).

        Points outside the array give indices outside ``[0, nx) × [0, ny)``.
        """
        p = np.asarray(xy, dtype=float)
        ij = np.floor(p / self.cell_m).astype(np.int64)
        return ij[..., 0] - self.offset[0], ij[..., 1] - self.offset[1]

    def centres(self) -> tuple[FloatArray, FloatArray]:
        """Cell centres along x (nx,) and y (ny,), m, world frame."""
        c, (i0, j0), (nx, ny) = self.cell_m, self.offset, self.shape
        xs = (np.arange(i0, i0 + nx, dtype=float) + 0.5) * c
        ys = (np.arange(j0, j0 + ny, dtype=float) + 0.5) * c
        return xs, ys

    def ensure(self, i_min: int, i_max: int, j_min: int, j_max: int) -> None:
        """Grow the array (by whole chunks) until it holds lattice cells I ∈ [i_min, i_max],
        J ∈ [j_min, j_max]; new cells are unknown (0)."""
        (i0, j0), (nx, ny), g = self.offset, self.shape, self.grow_cells
        if nx == 0:
            i0, j0 = i_min - g, j_min - g
            self.logodds = np.zeros((i_max - i_min + 1 + 2 * g, j_max - j_min + 1 + 2 * g))
            self.offset = (i0, j0)
            return
        lo_i = i0 - g * math.ceil((i0 - i_min) / g) if i_min < i0 else i0
        lo_j = j0 - g * math.ceil((j0 - j_min) / g) if j_min < j0 else j0
        hi_i = i0 + nx + g * math.ceil((i_max + 1 - i0 - nx) / g) if i_max >= i0 + nx else i0 + nx
        hi_j = j0 + ny + g * math.ceil((j_max + 1 - j0 - ny) / g) if j_max >= j0 + ny else j0 + ny
        if (lo_i, lo_j, hi_i, hi_j) == (i0, j0, i0 + nx, j0 + ny):
            return
        bigger = np.zeros((hi_i - lo_i, hi_j - lo_j))
        bigger[i0 - lo_i : i0 - lo_i + nx, j0 - lo_j : j0 - lo_j + ny] = self.logodds
        self.logodds, self.offset = bigger, (lo_i, lo_j)

    def ensure_points(self, xy: ArrayLike) -> None:
        """Grow the array until it holds the world points ``(..., 2)`` (m)."""
        p = np.floor(np.asarray(xy, dtype=float).reshape(-1, 2) / self.cell_m).astype(np.int64)
        self.ensure(int(p[:, 0].min()), int(p[:, 0].max()), int(p[:, 1].min()), int(p[:, 1].max()))

    # ---------------------------------------------------------------- queries
    def probability(self) -> FloatArray:
        """Occupancy probability of every cell, (nx, ny)."""
        return np.asarray(1.0 / (1.0 + np.exp(-self.logodds)))

    def _lookup(self, xy: ArrayLike) -> FloatArray:
        a, b = self.index_of(xy)
        (nx, ny) = self.shape
        inside = (a >= 0) & (a < nx) & (b >= 0) & (b < ny)
        out = np.zeros(a.shape)
        out[inside] = self.logodds[a[inside], b[inside]]
        return out

    def occupied_at(self, xy: ArrayLike, above_p: float = 0.5) -> BoolArray:
        """Whether the cells holding world points ``(..., 2)`` are more likely occupied
        than ``above_p`` (cells outside the array are unknown: not occupied)."""
        return np.asarray(self._lookup(xy) > logit(above_p))

    def free_at(self, xy: ArrayLike, below_p: float = 0.5) -> BoolArray:
        """Whether the cells holding world points are less likely occupied than ``below_p``."""
        return np.asarray(self._lookup(xy) < logit(below_p))

    # ---------------------------------------------------------------- updates
    def update_rays(
        self,
        pose: tuple[float, float, float],
        origins_body: ArrayLike,
        bearings_body: ArrayLike,
        distances_m: ArrayLike,
        hits: ArrayLike,
        hit_weights: ArrayLike | None = None,
    ) -> None:
        """Add the evidence of one batch of rays (see the module docstring).

        Parameters
        ----------
        pose : (x, y, yaw)
            The body pose in the world: m, m, rad (yaw counter-clockwise from world +x).
        origins_body : (n, 2) array_like, m, body frame
            Where each ray starts (its sensor's mount).
        bearings_body : (n,) array_like, rad, body frame
            Each ray's direction, counter-clockwise from body +x.
        distances_m : (n,) array_like, m
            The measured distance along each ray.
        hits : (n,) array_like of bool
            Whether the ray hit something at its distance (False: a max-range reading,
            which marks free cells only).
        hit_weights : (n,) array_like, optional
            Scales each ray's occupied increment (1 by default); the sonar cone model
            shares one hit among the cells of an arc with it.
        """
        x, y, yaw = (float(v) for v in pose)
        ob = np.asarray(origins_body, dtype=float).reshape(-1, 2)
        bearing = np.asarray(bearings_body, dtype=float).reshape(-1)
        d = np.asarray(distances_m, dtype=float).reshape(-1)
        hit = np.asarray(hits, dtype=bool).reshape(-1)
        w = np.ones(len(d)) if hit_weights is None else np.asarray(hit_weights, float).reshape(-1)
        n = len(d)
        if not (len(ob) == len(bearing) == len(hit) == len(w) == n):
            raise InputError(
                f"update_rays: origins, bearings, distances, hits and weights must have one "
                f"entry per ray; got {len(ob)}, {len(bearing)}, {n}, {len(hit)}, {len(w)}"
            )
        if n == 0:
            return
        if not (np.all(np.isfinite(d)) and np.all(d >= 0) and np.all(np.isfinite(bearing))):
            raise InputError("update_rays: distances must be finite and >= 0, bearings finite")
        origin = to_world(ob, (x, y, yaw))  # the sensors' positions, world frame
        a = yaw + bearing
        u = np.column_stack([np.cos(a), np.sin(a)])
        self.update_world_rays(origin, u, d, hit, w)

    def update_world_rays(
        self,
        origin: FloatArray,
        u: FloatArray,
        d: FloatArray,
        hit: BoolArray,
        w: FloatArray,
    ) -> None:
        """:meth:`update_rays` from the rays in the world frame, unchecked (for trusted
        callers that have them already, :func:`~hexakit.mapping.cones.update_from_readings`).

        ``origin`` (n, 2), m, and ``u`` (n, 2), unit vectors: world frame; ``d`` (n,)
        distances >= 0, m; ``hit`` (n,) bool; ``w`` (n,) hit weights; n >= 1.
        """
        end = origin + d[:, None] * u
        self.ensure_points(np.concatenate([origin, end + _NUDGE_M * u]))

        seg = traverse(origin, u, d, self.cell_m)
        hit_ij = np.floor((end + _NUDGE_M * u) / self.cell_m).astype(np.int64)
        # The hit cell itself is never "seen through", even where a segment lies in it.
        hit_i, hit_j = hit_ij[:, 0].take(seg.ray), hit_ij[:, 1].take(seg.ray)  # per segment
        in_hit_cell = hit.take(seg.ray) & (seg.i == hit_i) & (seg.j == hit_j)
        keep = ~in_hit_cell
        i0, j0 = self.offset
        ny = self.shape[1]
        free_cell = (seg.i[keep] - i0) * ny + (seg.j[keep] - j0)
        free_l = self.model.l_free(d[seg.ray[keep]] - seg.t_far_m[keep])
        occ_cell = (hit_ij[hit, 0] - i0) * ny + (hit_ij[hit, 1] - j0)
        occ_l = self.model.l_occ(self.cell_m) * w[hit]

        cells = np.concatenate([free_cell, occ_cell])
        if len(cells) == 0:
            return
        unique, inverse = np.unique(cells, return_inverse=True)
        weakest_free = np.full(len(unique), -np.inf)
        np.maximum.at(weakest_free, inverse[: len(free_cell)], free_l)
        strongest_occ = np.full(len(unique), -np.inf)
        np.maximum.at(strongest_occ, inverse[len(free_cell) :], occ_l)
        delta = np.where(np.isfinite(strongest_occ), strongest_occ, weakest_free)  # occ wins
        flat = self.logodds.reshape(-1)
        before = flat[unique]
        after = np.clip(before + delta, self.model.l_min, self.model.l_max)
        if np.any(after != before):
            flat[unique] = after
            self.version += 1


class MapSnapshot(NamedTuple):
    """A navigator's map and plan at one moment."""

    t_s: float
    """Simulation time, s."""
    probability: FloatArray
    """(nx, ny) occupancy probabilities; ``[a, b]`` is the cell at x index a, y index b."""
    extent: tuple[float, float, float, float]
    """(x_min, x_max, y_min, y_max) of the grid, m, world frame."""
    plan_xy: FloatArray
    """(k, 2) the planned path, m, world frame (empty: no plan)."""
