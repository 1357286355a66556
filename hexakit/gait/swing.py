"""Swing paths and touch-down: how a foot in the air moves, and when it is down again.

The first layer of the gait (:mod:`hexakit.gait.generator` sequences the layers). Every
array has a leading robot axis and a leg axis, ``(N, 6)``; a leg's branch (lifting,
in the air, past its swing) is a mask, so each robot's numbers are what it gets alone.
All points are in the gait's **walking frame** (level, on the body's planar pose; see
:mod:`hexakit.gait.generator`), metres.

The swing of one leg, for swing progress u ∈ [0, 1]::

    horizontal:  s(u) = u − sin(2πu)/(2π)                 of the way to touch-down
    vertical:    z(u) = z₀ + (z₁ − z₀)·s(u) + H·(1 − cos 2πu)/2,   H = h + |z₁ − z₀|/2

z₀ the lift-off height, z₁ the planned landing height (the ground under the touch-down
point when the foot lifts off), h the step height: the apex (u = ½) is h above the
higher of the two. Every term has zero velocity at lift-off and touch-down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import overload

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

MAX_TOUCHDOWN_DEPTH = 1.5
"""How far below its planned landing height a foot goes looking for the ground, in step
heights (4.5 cm for the default 3 cm step): deeper holes are stepped over, not into."""
LANDING_TOLERANCE_M = 0.005
"""A foot past its swing and this close (m) above its planned landing height is landing:
it counts as down when the next legs lift off (a swing ending on time is 0.1 mm up a
tick before touch-down; a foot held in the air is centimetres up)."""


@overload
def cycloid(u: float) -> float: ...
@overload
def cycloid(u: FloatArray) -> FloatArray: ...
def cycloid(u: float | FloatArray) -> float | FloatArray:
    """The horizontal swing profile s(u) = u − sin(2πu)/(2π): 0 → 1, zero slope at both ends.

    ``u`` a float or an array; the same operations either way (``math.sin`` is numpy's
    to the bit; tested)."""
    if isinstance(u, float):
        return u - math.sin(2.0 * math.pi * u) / (2.0 * math.pi)
    return np.asarray(u - np.sin(2.0 * np.pi * u) / (2.0 * np.pi))


@overload
def lift(u: float, height: float) -> float: ...
@overload
def lift(u: FloatArray, height: float | FloatArray) -> FloatArray: ...
def lift(u: float | FloatArray, height: float | FloatArray) -> float | FloatArray:
    """The vertical swing profile h·(1 − cos 2πu)/2: 0 → h → 0, zero slope at both ends.

    ``u`` a float or an array, as for :func:`cycloid`."""
    if isinstance(u, float) and isinstance(height, float | int):
        return height * 0.5 * (1.0 - math.cos(2.0 * math.pi * u))
    return np.asarray(height * 0.5 * (1.0 - np.cos(2.0 * np.pi * np.asarray(u))))


@dataclass
class Swings:
    """The swing plans of N robots' six legs, ``(N, 6)`` each (walking frame, metres),
    made when a leg lifts off; meaningful where :attr:`planned` is True."""

    planned: BoolArray
    """The leg is in the air with a plan (from lift-off to touch-down)."""
    z0: FloatArray
    """Lift-off height."""
    z1: FloatArray
    """Planned landing height: the ground under the touch-down point at lift-off."""
    apex: FloatArray
    """H of the lift profile: the apex is the step height above max(z₀, z₁)."""
    lift_xy: FloatArray
    """``(N, 6, 2)`` the lift-off point (x, y): a point of the ground, it moves with the
    ground each tick (:attr:`lx` and :attr:`ly` are views of it)."""
    k: FloatArray
    """Fraction of the step kept (1, or less when the foothold is blocked)."""
    floor: FloatArray
    """The lowest the foot goes looking for the ground."""
    vz_max: FloatArray
    """The profile's top vertical speed, m/s (:func:`vertical_speed`)."""

    @classmethod
    def none(cls, n: int) -> Swings:
        """No leg of ``n`` robots in the air."""
        zero = np.zeros((n, 6))
        z0, z1, apex, k, floor, vz_max = (zero.copy() for _ in range(6))
        lift_xy = np.zeros((n, 6, 2))
        return cls(np.zeros((n, 6), dtype=bool), z0, z1, apex, lift_xy, k, floor, vz_max)

    @property
    def lx(self) -> FloatArray:
        """``(N, 6)`` lift-off x (a view of :attr:`lift_xy`)."""
        return self.lift_xy[..., 0]

    @property
    def ly(self) -> FloatArray:
        """``(N, 6)`` lift-off y (a view of :attr:`lift_xy`)."""
        return self.lift_xy[..., 1]

    def rows(self, keep: NDArray[np.intp]) -> Swings:
        """The plans of the robots ``keep`` (indices), in that order."""
        return Swings(*(getattr(self, f.name)[keep] for f in fields(self)))


def vertical_speed(
    apex: FloatArray, z0: FloatArray, z1: FloatArray, swing_time_s: float
) -> FloatArray:
    """The swing profile's top vertical speed, m/s: π·H / T_swing for the lift and
    2·|z₁ − z₀| / T_swing for the climb (the cycloid's slope is at most 2)."""
    return np.asarray((np.pi * apex + 2.0 * np.abs(z1 - z0)) / swing_time_s)


def swing_target(swings: Swings, touchdown: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Where each leg's swing goes (walking frame x, y, ``(N, 6)`` each): its step from
    the lift-off point to the touch-down point ``touchdown`` ``(N, 6, 3)``, shortened to
    the plan's fraction k (k = 0: back where it stood)."""
    lx, ly, k = swings.lx, swings.ly, swings.k
    return lx + k * (touchdown[..., 0] - lx), ly + k * (touchdown[..., 1] - ly)


def swing_feet(
    feet: FloatArray,
    swings: Swings,
    touchdown: FloatArray,
    u: FloatArray,
    s_prev: FloatArray,
    cap_m: float,
    dt: float,
) -> tuple[FloatArray, FloatArray]:
    """One tick of the swing of every leg (use the rows of the legs in swing).

    Horizontally the foot covers the cycloid's share of the remaining way to its swing
    target (:func:`swing_target`), at most ``cap_m`` a tick: the target may move (a new
    command), and the path bends instead of the foot jumping. Vertically it approaches
    the profile's height at most at the profile's top speed (a foot held out of reach
    for a while catches up smoothly).

    Parameters
    ----------
    feet : (N, 6, 3) walking frame, m — where the feet are.
    swings : the plans, their lift-off points already moved with the ground this tick.
    touchdown : (N, 6, 3) walking frame, m — the nominal touch-down points.
    u : (N, 6) — swing progress now; ``s_prev`` (N, 6) the profile reached last tick
        (0 for a leg lifting off now).
    cap_m : float, m — the most a foot moves horizontally in a tick.
    dt : float, s

    Returns
    -------
    (N, 6, 3) new feet, and (N, 6) the profile value s(u) reached.
    """
    s_new, lift_u = cycloid(u), lift(u, 1.0)
    going = s_prev < 1.0  # (s reaches 1 only at the end of the swing)
    frac = np.where(going, (s_new - s_prev) / np.where(going, 1.0 - s_prev, 1.0), 1.0)
    tx, ty = swing_target(swings, touchdown)
    x, y, z = feet[..., 0], feet[..., 1], feet[..., 2]
    out = np.empty(feet.shape)
    sx, sy = out[..., 0], out[..., 1]  # the horizontal step, then the new x and y
    np.multiply(tx - x, frac, out=sx)
    np.multiply(ty - y, frac, out=sy)
    norm = np.hypot(sx, sy)
    over = norm > cap_m
    if np.count_nonzero(over):
        safe = np.where(over, norm, 1.0)
        sx[...] = np.where(over, sx * cap_m / safe, sx)
        sy[...] = np.where(over, sy * cap_m / safe, sy)
    sx += x
    sy += y
    dz = swings.z0 + (swings.z1 - swings.z0) * s_new + swings.apex * lift_u - z
    dz_max = swings.vz_max * dt
    np.add(z, np.minimum(np.maximum(dz, -dz_max), dz_max), out=out[..., 2])
    return out, s_new


def touching_down(feet_z: FloatArray, under: FloatArray, swings: Swings) -> BoolArray:
    """``(N, 6)`` True where a descending foot is at or below the ground under it, or at
    the lowest it looks for the ground (:attr:`Swings.floor`): it lands there."""
    return np.asarray((feet_z <= under) | (feet_z <= swings.floor))
