"""Terrain: the height of the ground under every point of the plane (the third dimension).

A terrain is a function ``z = height_at(x, y)`` (world frame, metres, z up per REP 103),
vectorised: ``x`` and ``y`` broadcast against each other and the result has their shape.
Four kinds, each a small frozen dataclass:

- :class:`FlatGround`: z = 0 everywhere (the default; a scenario without ``[terrain]``).
- :class:`Heightmap`: samples on a square grid, bilinear between them, 0 outside::

      [terrain]
      kind = "heightmap"
      cell_m = 0.1                 # spacing of the samples (m)
      origin = [0.0, -1.0]         # world (x, y) of heights[0][0] (m)
      heights = [[0.0, 0.01], [0.02, 0.0]]   # heights[i][j] at x = origin_x + j·cell_m,
                                             #                 y = origin_y + i·cell_m

- :class:`Ramp`: a slope along world x, flat before ``x_start`` (z = 0) and after ``x_end``
  (z = ``rise_m``, a plateau)::

      [terrain]
      kind = "ramp"
      x_start = 1.0
      x_end = 2.0
      rise_m = 0.176               # 10° over 1 m

- :class:`Rough`: smooth random bumps within ±``amplitude_m``, of about ``wavelength_m``,
  drawn from ``seed`` (a sum of a few random plane waves, so it is smooth and cheap)::

      [terrain]
      kind = "rough"
      amplitude_m = 0.02
      wavelength_m = 0.4
      seed = 0

:func:`terrain_from_table` reads the table (the scenario loader calls it) and refuses a
bad value in one line naming the key and what is allowed. :func:`slope_at` gives the
ground's gradient, to read a terrain's steepness (the tests check the kinds with it).

Each kind also says how low and how high its ground can be (``height_bounds()``, m): the
world uses it to set aside, once, the obstacles that can never be ground to stand on
over it. A terrain of one's own need not have it (the world then asks about every
obstacle).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.config import MAX_COORDINATE_M, TableReader

FloatArray = NDArray[np.float64]

MAX_TERRAIN_HEIGHT_M = 1.0
"""The highest (and lowest) ground a terrain may give (m): the robot stands 0.11 m tall."""
MIN_CELL_M = 0.005
"""The finest heightmap grid (m)."""
MAX_HEIGHTMAP_SAMPLES = 1_000_000
"""The most samples in one heightmap (a 1000 × 1000 grid)."""
ROUGH_WAVES = 8
"""Plane waves summed by :class:`Rough`."""
BILINEAR_SLACK = 1e-9
"""How far (relative to the largest sample, at least 1 m) a heightmap's interpolated
height may be taken to stray beyond its samples' range by rounding (it strays by a few
ulp, ~1e-15): :meth:`Heightmap.height_bounds` is widened by it."""


@runtime_checkable
class Terrain(Protocol):
    """Anything with ``height_at(x, y)`` (world frame, m → m, broadcasting) and a ``kind``."""

    @property
    def kind(self) -> str: ...

    def height_at(self, x: ArrayLike, y: ArrayLike) -> FloatArray: ...


@dataclass(frozen=True)
class FlatGround:
    """The plane z = 0."""

    kind: str = field(default="flat", init=False)

    def height_at(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Zeros of the broadcast shape of ``x`` and ``y`` (m)."""
        sx, sy = np.shape(x), np.shape(y)
        return np.zeros(sx if sx == sy else np.broadcast_shapes(sx, sy))

    def height_bounds(self) -> tuple[float, float]:
        """(lowest, highest) ground, m: (0, 0)."""
        return (0.0, 0.0)


@dataclass(frozen=True)
class Heightmap:
    """Ground heights sampled on a grid, bilinear between samples, 0 outside the grid.

    Attributes
    ----------
    cell_m : float, m
        Grid spacing, the same along x and y.
    origin : (float, float), m
        World (x, y) of ``heights[0, 0]``.
    heights : tuple of rows of floats, m
        ``heights[i][j]`` is the ground at x = origin_x + j·cell_m, y = origin_y + i·cell_m
        (a tuple, so that the terrain compares and hashes by value; :attr:`grid` is it as
        an array).
    """

    cell_m: float
    origin: tuple[float, float]
    heights: tuple[tuple[float, ...], ...]
    kind: str = field(default="heightmap", init=False)
    grid: FloatArray = field(init=False, repr=False, compare=False)
    """``heights`` as a read-only ``(rows, cols)`` array (m)."""

    def __post_init__(self) -> None:
        grid = np.array(self.heights, dtype=np.float64)
        grid.setflags(write=False)
        object.__setattr__(self, "grid", grid)

    def height_at(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Bilinear interpolation of the samples at world (x, y) (m); 0 outside."""
        h = self.grid
        rows, cols = h.shape
        u = (np.asarray(x, dtype=np.float64) - self.origin[0]) / self.cell_m  # along j
        v = (np.asarray(y, dtype=np.float64) - self.origin[1]) / self.cell_m  # along i
        u, v = np.broadcast_arrays(u, v)
        inside = (u >= 0.0) & (u <= cols - 1) & (v >= 0.0) & (v <= rows - 1)
        j0 = np.clip(np.floor(u).astype(np.intp), 0, max(cols - 2, 0))
        i0 = np.clip(np.floor(v).astype(np.intp), 0, max(rows - 2, 0))
        j1 = np.minimum(j0 + 1, cols - 1)
        i1 = np.minimum(i0 + 1, rows - 1)
        fu = np.clip(u - j0, 0.0, 1.0)
        fv = np.clip(v - i0, 0.0, 1.0)
        z = (
            h[i0, j0] * (1 - fu) * (1 - fv)
            + h[i0, j1] * fu * (1 - fv)
            + h[i1, j0] * (1 - fu) * fv
            + h[i1, j1] * fu * fv
        )
        return np.where(inside, z, 0.0)

    def height_bounds(self) -> tuple[float, float]:
        """(lowest, highest) m that :meth:`height_at` can return: the samples' range and 0
        (outside the grid), widened by :data:`BILINEAR_SLACK` (relative) for the rounding of
        the interpolation (its weights sum to 1 only to within a few ulp)."""
        h = self.grid
        lo = min(float(h.min()), 0.0) if h.size else 0.0
        hi = max(float(h.max()), 0.0) if h.size else 0.0
        slack = BILINEAR_SLACK * max(abs(lo), abs(hi), 1.0)
        return (lo - slack, hi + slack)


@dataclass(frozen=True)
class Ramp:
    """A slope along world x: z = 0 before ``x_start``, ``rise_m`` after ``x_end``, linear
    between (m). Its angle is ``atan(rise_m / (x_end − x_start))``."""

    x_start: float
    x_end: float
    rise_m: float
    kind: str = field(default="ramp", init=False)

    @property
    def angle(self) -> float:
        """The slope's angle (rad)."""
        return math.atan2(self.rise_m, self.x_end - self.x_start)

    def height_at(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """The ramp's height at world (x, y) (m); independent of y."""
        xa, _ = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y))
        s = np.clip((xa - self.x_start) / (self.x_end - self.x_start), 0.0, 1.0)
        return np.asarray(self.rise_m * s, dtype=np.float64)

    def height_bounds(self) -> tuple[float, float]:
        """(lowest, highest) ground, m: 0 and ``rise_m`` (``rise_m · s`` with 0 ≤ s ≤ 1
        rounds to no more than ``|rise_m|``)."""
        return (min(0.0, self.rise_m), max(0.0, self.rise_m))


@dataclass(frozen=True)
class Rough:
    """Smooth random bumps: a sum S of :data:`ROUGH_WAVES` plane waves of wavelength about
    ``wavelength_m`` in random directions and phases (from ``seed``), normalised to unit
    spread and squashed, z = amplitude_m · tanh(S), so the ground stays strictly within
    ±``amplitude_m`` (m) and its bumps reach about three quarters of it."""

    amplitude_m: float
    wavelength_m: float
    seed: int = 0
    kind: str = field(default="rough", init=False)

    @functools.cached_property
    def _waves(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(kx, ky, phase) of the waves, drawn from ``seed`` once (rad/m, rad/m, rad)."""
        rng = np.random.default_rng(self.seed)
        direction = rng.uniform(0.0, 2.0 * math.pi, ROUGH_WAVES)
        k = 2.0 * math.pi / (self.wavelength_m * rng.uniform(0.7, 1.3, ROUGH_WAVES))
        phase = rng.uniform(0.0, 2.0 * math.pi, ROUGH_WAVES)
        return k * np.cos(direction), k * np.sin(direction), phase

    def height_at(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """The ground's height at world (x, y) (m), within ±amplitude_m."""
        kx, ky, phase = self._waves
        xa = np.asarray(x, dtype=np.float64)[..., None]
        ya = np.asarray(y, dtype=np.float64)[..., None]
        s = np.sin(xa * kx + ya * ky + phase).sum(axis=-1)  # std √(ROUGH_WAVES / 2)
        return np.asarray(
            self.amplitude_m * np.tanh(s / math.sqrt(ROUGH_WAVES / 2)), dtype=np.float64
        )

    def height_bounds(self) -> tuple[float, float]:
        """(lowest, highest) ground, m: ±``amplitude_m`` (|tanh| ≤ 1)."""
        return (-abs(self.amplitude_m), abs(self.amplitude_m))


def slope_at(terrain: Terrain, x: ArrayLike, y: ArrayLike, step_m: float = 0.005) -> FloatArray:
    """The ground's gradient (∂z/∂x, ∂z/∂y) at world (x, y), by central differences;
    shape ``(..., 2)``, dimensionless."""
    xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    gx = (terrain.height_at(xa + step_m, ya) - terrain.height_at(xa - step_m, ya)) / (2 * step_m)
    gy = (terrain.height_at(xa, ya + step_m) - terrain.height_at(xa, ya - step_m)) / (2 * step_m)
    return np.stack([gx, gy], axis=-1)


def terrain_from_table(r: TableReader) -> Terrain:
    """The ``[terrain]`` table of a scenario, checked (see the module's docstring)."""
    kind = r.string("kind", choices=("flat", "heightmap", "ramp", "rough"))
    terrain: Terrain
    if kind == "flat":
        terrain = FlatGround()
    elif kind == "ramp":
        x0 = r.number("x_start", magnitude=MAX_COORDINATE_M)
        x1 = r.number("x_end", magnitude=MAX_COORDINATE_M)
        if not x1 > x0:
            raise r.fail("x_end", f"a number greater than x_start ({x0:g} m)", x1)
        rise = r.number("rise_m", magnitude=MAX_TERRAIN_HEIGHT_M)
        terrain = Ramp(x0, x1, rise)
    elif kind == "rough":
        terrain = Rough(
            r.number("amplitude_m", non_negative=True, maximum=MAX_TERRAIN_HEIGHT_M),
            r.number("wavelength_m", positive=True, minimum=0.05, maximum=1000.0),
            r.integer("seed", 0, minimum=0),
        )
    else:
        cell = r.number("cell_m", positive=True, minimum=MIN_CELL_M, maximum=1000.0)
        r.used.add("origin")
        origin = r.table.get("origin")
        if not (
            isinstance(origin, list)
            and len(origin) == 2
            and all(
                isinstance(c, int | float)
                and not isinstance(c, bool)
                and math.isfinite(c)
                and abs(c) <= MAX_COORDINATE_M
                for c in origin
            )
        ):
            raise r.fail("origin", f"[x, y], two numbers within ±{MAX_COORDINATE_M:g} m", origin)
        r.used.add("heights")
        rows = r.table.get("heights")
        allowed = (
            f"a list of at least 2 rows of at least 2 numbers each, all rows the same length, "
            f"each height within ±{MAX_TERRAIN_HEIGHT_M:g} m, "
            f"at most {MAX_HEIGHTMAP_SAMPLES} samples"
        )
        ok = (
            isinstance(rows, list)
            and len(rows) >= 2
            and all(isinstance(row, list) for row in rows)
            and len({len(row) for row in rows}) == 1
            and len(rows[0]) >= 2
            and len(rows) * len(rows[0]) <= MAX_HEIGHTMAP_SAMPLES
            and all(
                isinstance(h, int | float)
                and not isinstance(h, bool)
                and math.isfinite(h)
                and abs(h) <= MAX_TERRAIN_HEIGHT_M
                for row in rows
                for h in row
            )
        )
        if not ok:
            raise r.fail("heights", allowed, rows)
        heights = tuple(tuple(float(h) for h in row) for row in rows)  # type: ignore[union-attr]
        terrain = Heightmap(cell, (float(origin[0]), float(origin[1])), heights)
    r.done()
    return terrain
