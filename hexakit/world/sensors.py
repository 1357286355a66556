"""Ray-cast proximity sensors (paper §2: one at the front, three on each side), in 3D.

Each sensor is mounted on the body at (x, y) and a yaw, in the body frame (REP 103), at
a height above the ground, and its beam may tilt (``tilt``, rad, **positive down**): at a
distance s along the beam its height is ``height − s·sin(tilt)``. A beam sees an obstacle
where that height is inside the obstacle's z-range [z_min, height] (a horizontal beam at
0.10 m sees what is taller than 0.10 m and starts below it), and meets the ground where
its height falls to the ground's (rising ground, a ramp). A beam of ``rays`` rays spread
over ``beam_width`` (in the body's plane, all at the same tilt) reports the nearest hit.
Readings are metres from the sensor along the beam, the range when nothing is in it, with
optional Gaussian noise drawn from an explicit, seeded generator.

The paper's names: D is the front sensor; DR1, DR2, DR3 and DL1, DL2, DL3 are the right
and left side sensors, front to rear, one by each leg. hexakit calls them ``front``,
``R1``...``R3``, ``L1``...``L3``; an optional ``rear`` sensor (beyond the paper) looks
backward, for reversing safely. These seven (eight) are horizontal at 0.10 m.

What the robot would hit (beyond the paper; :func:`front_extras`, ``[sensors] extra_front =
true``). The paper's beams at 0.10 m miss everything lower (a 5 cm bar) and everything that
starts higher (a table top at 0.125 m that the standing robot's knees, at 0.138 m, would
hit), so five more beams share the front sensor's mount and cone (70°, the robot's width
at Dmin). Three are level, at the heights that decide what the robot can do: a level beam
that reads its full range *proves* its height free ahead, one that reads short saw
something at its height:

================  =======  ======  ========================================================
name              height   tilt    what it tells
================  =======  ======  ========================================================
``front_low``     0.10 m   10° ↓   meets the ground 0.58 m ahead (its range, beyond the
                                   IWA's Dmin + hysteresis, 0.53 m: on flat ground it reads
                                   "clear"); anything standing on the ground nearer, and
                                   rising ground (a hit at height 0.10 − d·sin 10°)
``front_foot``    0.04 m   0°      free: what ``front_low`` sees is lower than 4 cm, low
                                   enough to step over (a 4.5 cm swing clears it)
``front_crouch``  0.16 m   0°      free: there is room for the crouched robot (its top
                                   walking 1.5 cm down, the swinging knees: 0.1596 m)
``front_high``    0.17 m   0°      sees what the walking robot's top (its swinging knees,
                                   0.166 m) would hit: an overhang, as early as a wall
``front_up``      0.10 m   15° ↑   the underside of an overhang, z = 0.10 + d·sin 15°
                                   (up to 0.36 m at 1 m): how much room there is below it
================  =======  ======  ========================================================

A controller tells the cases apart by which beams see what (a hit's height is
``height − d·sin(tilt)``; :class:`~hexakit.iwa.interface.SensorInfo` gives both): hits
below a free ``front_foot`` → step over; hits above a free ``front_crouch`` (``front_high``,
``front_up``) → crouch under; ``front`` or ``front_foot`` and ``front_high`` together → a wall,
go around. On flat ground every extra beam reads its range, so a controller that knows
nothing of them (and takes a reading below the range for an obstacle) sees nothing there.

What the robot must go round, at its sides (beyond the paper; :func:`side_extras`,
``[sensors] extra_sides = true``). Going round is boundary following on the side
sensors, level at 0.10 m. What the front beams find blocked but which lies wholly below
0.10 m (a 9 cm bar: too high to step over, and the body meets it) or wholly above it (an
overhang from 0.13 m: too low to crouch under) they do not see: the robot turns away from
it, has nothing to follow, and turns back into it. So each side sensor ``X`` (R1 ... L3)
gets two more level beams on its own mount and cone, as far as it looks:

============  =======  ============================================================
name          height   a hit is something the robot can neither ...
============  =======  ============================================================
``X_foot``    0.04 m   ... step over: it stands at least 4 cm tall, and the front
                       proves a step only below ``front_foot``, at that height
``X_crouch``  0.16 m   ... crouch under: it reaches down to 0.16 m, into the
                       crouched robot's top (0.1596 m), as ``front_crouch`` tells
============  =======  ============================================================

Why these heights. They are the heights of the front's proofs, so the sides see exactly
what the front's rules refuse: a boundary the front turns away from is one the sides can
follow, and nothing the robot would step over (the 2 cm bar of ``low-bar``) or crouch
under (the table from 0.163 m) is followed as a wall. With ``X`` at 0.10 m between them,
an obstacle whose z-range holds 0.04, 0.10 or 0.16 m is seen; one that holds none of
them is below 0.04 m (stepped over), from above 0.16 m (crouched under, or over the
standing robot's 0.166 m), or a slab thinner than 6 cm floating between two beams (the
layout's gap: the front finds it blocked and the sides miss it). Not the body band's own
heights: the band moves with the posture (1 cm up stepping, 1.5 cm down crouching) and
its bottom, the plate at 0.09 m, would miss the 5-9 cm bars the legs cannot step over.
Level, not tilted, because boundary following needs a distance in the plane: a level
beam's reading is one. The reading a controller follows on side ``X`` is the nearest of
``X``, ``X_foot`` and ``X_crouch`` that see something (``iwa``'s B5,
:func:`hexakit.iwa.heights.blocking_sides`); a controller that knows nothing of them
reads ``X`` alone, as the paper does.

Their limit: a level beam 4 cm up meets the ground where it rises 4 cm within the beam,
relative to the body (a ramp seen at 45°, ±2 cm bumps, a rolled body: 2° drops a beam
3.5 cm at 1 m), and the robot then keeps its distance from that ground as from a wall.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.geometry import HexapodGeometry
from hexakit.world.world import GROUND, NOTHING, RayHits, World, check_tilt

FloatArray = NDArray[np.float64]

__all__ = [
    "FRONT_CROUCH_M",
    "FRONT_FOOT_M",
    "FRONT_HEIGHT_BEAMS",
    "FRONT_HIGH_M",
    "FRONT_LOW_TILT",
    "FRONT_UP_TILT",
    "GROUND",
    "HEIGHT_BEAMS",
    "NOTHING",
    "SIDE_HEIGHT_BEAMS",
    "SIDE_SENSORS",
    "BeamRays",
    "BodyRays",
    "ProximityReading",
    "ProximitySensors",
    "SensorMount",
    "beam_rays",
    "body_rays",
    "front_extras",
    "paper_layout",
    "side_extras",
    "world_rays",
]

SIDE_SENSORS = ("R1", "R2", "R3", "L1", "L2", "L3")
"""The paper's side sensors, the mounts :func:`side_extras` adds its beams to."""
SIDE_BEAM_KINDS = ("foot", "crouch")
"""The side height beams of one side sensor ``X`` are ``X_foot`` and ``X_crouch``."""
FRONT_HEIGHT_BEAMS = ("front_low", "front_foot", "front_crouch", "front_high", "front_up")
"""The names of the extra front beams (:func:`front_extras`)."""
SIDE_HEIGHT_BEAMS = tuple(f"{s}_{k}" for s in SIDE_SENSORS for k in SIDE_BEAM_KINDS)
"""The names of the side height beams (:func:`side_extras`): ``R1_foot``, ``R1_crouch``,
``R2_foot`` ... ``L3_crouch``."""
HEIGHT_BEAMS = FRONT_HEIGHT_BEAMS + SIDE_HEIGHT_BEAMS
"""Every height beam's name (:func:`front_extras`, :func:`side_extras`): they read
heights, so the planar consumers of the readings (a map, boundary following, the
readings figure) leave them out."""
FRONT_LOW_TILT = math.radians(10.0)
"""``front_low``'s tilt (rad, down): from 0.10 m it meets flat ground 0.58 m ahead, beyond
the IWA's Dmin plus its hysteresis (0.53 m), so on flat ground it never reads nearer
than what the controllers take for a clear front."""
FRONT_UP_TILT = math.radians(-15.0)
"""``front_up``'s tilt (rad; negative: up)."""
FRONT_FOOT_M = 0.04
"""``front_foot``'s height (m): the highest obstacle the robot steps over is below it."""
FRONT_CROUCH_M = 0.16
"""``front_crouch``'s height (m): the crouched robot's top while walking (0.1596 m: the
swinging knees, :data:`hexakit.iwa.limits.POSTURE_LIMITS`)."""
FRONT_HIGH_M = 0.17
"""``front_high``'s height (m): the walking robot's top, its swinging knees (0.166 m). An
overhang above it clears the standing robot; one below it (and above ``front_crouch``)
is one to crouch under."""
MAX_TILT = math.radians(80.0)
"""The steepest beam (rad, up or down)."""


@dataclass(frozen=True)
class SensorMount:
    """Where a sensor sits and what it can see.

    Attributes
    ----------
    name : str
    x, y : float, m, body frame
    yaw : float, rad
        Direction of the beam's centre, from body +x, counter-clockwise.
    height : float, m
        Mount height above the ground under the body when the body stands at its
        nominal height (:meth:`ProximitySensors.read` moves it with the body).
    range_m : float, m
        How far along the beam it looks (slant).
    beam_width : float, rad
        Full angle of the beam (0: a single ray).
    rays : int
        Rays across the beam (1 when ``beam_width`` is 0).
    noise_std_m : float, m
        Standard deviation of the Gaussian noise on each reading.
    tilt : float, rad
        Pitch of the beam, positive down (0: horizontal), within ±80°.
    """

    name: str
    x: float
    y: float
    yaw: float
    height: float = 0.10
    range_m: float = 1.0
    beam_width: float = 0.0
    rays: int = 1
    noise_std_m: float = 0.0
    tilt: float = 0.0

    def __post_init__(self) -> None:
        for field in ("x", "y", "yaw", "height", "range_m", "beam_width", "noise_std_m", "tilt"):
            v = getattr(self, field)
            if not math.isfinite(v):
                raise InputError(f"sensor {self.name!r}: {field} must be finite, got {v!r}")
        if self.range_m <= 0:
            raise InputError(f"sensor {self.name!r}: range_m must be > 0 m, got {self.range_m}")
        if self.beam_width < 0 or self.noise_std_m < 0 or self.rays < 1:
            raise InputError(
                f"sensor {self.name!r}: beam_width and noise_std_m must be >= 0 and rays >= 1"
            )
        if abs(self.tilt) > MAX_TILT:
            raise InputError(
                f"sensor {self.name!r}: tilt must be within ±{math.degrees(MAX_TILT):g}° "
                f"(rad, positive down), got {self.tilt!r}"
            )


class ProximityReading(NamedTuple):
    """One sensor's reading."""

    distance: float
    """Metres from the sensor to the nearest obstacle seen, in [0, range]; the range
    itself when nothing is seen."""
    x: float
    """Hit point (world frame, m); NaN when nothing is seen."""
    y: float
    """Hit point (world frame, m); NaN when nothing is seen."""
    obstacle: int
    """Index of the obstacle seen; −1 an arena wall; −3 (GROUND) the terrain; −2 (NOTHING)
    when nothing is seen."""
    z: float = math.nan
    """Hit point (world z, m); NaN when nothing is seen."""


def paper_layout(
    geometry: HexapodGeometry,
    *,
    range_m: float = 1.0,
    height: float = 0.10,
    beam_width: float = 0.0,
    rays: int = 1,
    noise_std_m: float = 0.0,
    rear: bool = False,
    front_beam_width: float | None = None,
    front_rays: int | None = None,
) -> tuple[SensorMount, ...]:
    """The paper's seven sensors (front, R1-R3, L1-L3), optionally an eighth at the rear.

    The front sensor sits at the front edge of the body outline looking forward. Each
    side sensor sits at its leg's coxa mount and looks out along that leg (the paper
    says "one by each leg" and no more): for the PhantomX, 45° forward of the side at
    the front legs, straight out at the middle legs, 45° back at the rear legs. With
    cones of 45° at the sides and 70° in front the seven cover every direction but the
    rear quarter, which the optional rear sensor closes.
    ``front_beam_width`` and ``front_rays`` (default: as the others) set the front
    sensor's cone apart, since it must cover the robot's whole width ahead.
    """

    def mount(name: str, x: float, y: float, yaw: float, width: float, n: int) -> SensorMount:
        return SensorMount(name, x, y, yaw, height, range_m, width, n, noise_std_m)

    m = geometry.mounts
    front_x = max(x for x, _ in geometry.outline)
    fw = beam_width if front_beam_width is None else front_beam_width
    fr = rays if front_rays is None else front_rays
    mounts = [mount("front", front_x, 0.0, 0.0, fw, fr)]
    yaw = geometry.mount_yaw
    for name, leg in (("R1", 0), ("R2", 1), ("R3", 2), ("L1", 5), ("L2", 4), ("L3", 3)):
        mounts.append(mount(name, m[leg][0], m[leg][1], yaw[leg], beam_width, rays))
    if rear:
        rear_x = min(x for x, _ in geometry.outline)
        mounts.append(mount("rear", rear_x, 0.0, math.pi, beam_width, rays))
    return tuple(mounts)


def front_extras(
    geometry: HexapodGeometry,
    *,
    range_m: float = 1.0,
    height: float = 0.10,
    beam_width: float = math.radians(70.0),
    rays: int = 9,
    noise_std_m: float = 0.0,
    foot_height: float = FRONT_FOOT_M,
    crouch_height: float = FRONT_CROUCH_M,
    high_height: float = FRONT_HIGH_M,
    low_tilt: float = FRONT_LOW_TILT,
    up_tilt: float = FRONT_UP_TILT,
) -> tuple[SensorMount, ...]:
    """The five beams that see what the robot would hit (the module's table), on the front
    sensor's mount and cone: ``front_low``, ``front_foot``, ``front_crouch``,
    ``front_high``, ``front_up``. ``height`` is the tilted beams' mount height.

    ``front_low``'s range is where it meets flat ground, ``height / sin(low_tilt)`` (or
    ``range_m`` if nearer): it cannot see farther on flat ground, and reading its range
    means "flat ground ahead, nothing on it".
    """
    if not 0.0 < low_tilt <= MAX_TILT or not -MAX_TILT <= up_tilt < 0.0:
        raise InputError(
            "front_extras: low_tilt must be in (0°, 80°] (down) and up_tilt in [-80°, 0°) (up)"
        )
    front_x = max(x for x, _ in geometry.outline)
    ground_m = height / math.sin(low_tilt) if height > 0 else range_m

    def beam(name: str, h: float, reach: float, tilt: float = 0.0) -> SensorMount:
        return SensorMount(name, front_x, 0.0, 0.0, h, reach, beam_width, rays, noise_std_m, tilt)

    return (
        beam("front_low", height, min(range_m, ground_m), low_tilt),
        beam("front_foot", foot_height, range_m),
        beam("front_crouch", crouch_height, range_m),
        beam("front_high", high_height, range_m),
        beam("front_up", height, range_m, up_tilt),
    )


def side_extras(
    layout: tuple[SensorMount, ...],
    *,
    foot_height: float = FRONT_FOOT_M,
    crouch_height: float = FRONT_CROUCH_M,
) -> tuple[SensorMount, ...]:
    """Two level beams on each side sensor of ``layout`` (the module's second table):
    ``X_foot`` at ``foot_height`` and ``X_crouch`` at ``crouch_height`` (m above the
    ground at the standing height) for X in R1, R2, R3, L1, L2, L3, in that order, each
    a copy of ``X``'s mount (position and yaw in the body frame, cone, rays, range,
    noise) at its own height, level: it looks where ``X`` looks, as far.

    ``layout`` is the paper's seven as :func:`paper_layout` makes them (the side
    sensors are found by name). What either beam sees is something the robot can
    neither step over (it stands at least ``foot_height`` tall, and the front proves a
    step only below that) nor crouch under (it reaches down to ``crouch_height``, where
    the crouched robot's top is): the side readings a controller follows are the
    nearest of ``X``, ``X_foot`` and ``X_crouch``.
    """
    if not 0.0 < foot_height < crouch_height:
        raise InputError(
            "side_extras: need 0 < foot_height < crouch_height (m), got "
            f"{foot_height!r} and {crouch_height!r}"
        )
    by_name = {m.name: m for m in layout}
    missing = [n for n in SIDE_SENSORS if n not in by_name]
    if missing:
        raise InputError(
            f"side_extras: the layout has no side sensor {missing[0]!r} "
            f"(it needs {', '.join(SIDE_SENSORS)}: paper_layout's)"
        )
    return tuple(
        dataclasses.replace(by_name[n], name=f"{n}_{kind}", height=h, tilt=0.0)
        for n in SIDE_SENSORS
        for kind, h in zip(SIDE_BEAM_KINDS, (foot_height, crouch_height), strict=True)
    )


class BeamRays(NamedTuple):
    """Every ray of a set of beams, in the world (:func:`beam_rays`)."""

    start: FloatArray
    """``(n, 3)`` where each ray starts, world frame, m."""
    bearing: FloatArray
    """``(n,)`` direction in the plane, rad, world frame."""
    tilt: FloatArray
    """``(n,)`` pitch, rad, positive down."""
    length: FloatArray
    """``(n,)`` m along the ray: its beam's range."""
    owner: NDArray[np.intp]
    """``(n,)`` the index of the beam (mount) each ray belongs to."""


class BodyRays(NamedTuple):
    """Every ray of a set of beams in the body frame (:func:`body_rays`), one row a ray."""

    x: FloatArray
    """``(n,)`` mount x, m, body frame."""
    y: FloatArray
    """``(n,)`` mount y, m, body frame."""
    height: FloatArray
    """``(n,)`` mount height, m (see :class:`SensorMount`)."""
    yaw: FloatArray
    """``(n,)`` the beam centre's yaw, rad, body frame."""
    offset: FloatArray
    """``(n,)`` the ray's yaw from the beam's centre, rad."""
    tilt: FloatArray
    """``(n,)`` pitch, rad, positive down."""
    length: FloatArray
    """``(n,)`` range, m."""
    owner: NDArray[np.intp]
    """``(n,)`` the index of the mount each ray belongs to (rays of a mount are together)."""
    mount: FloatArray
    """``(3, n)`` the mounts as points of the body plane, rows x, y, 0 (m, body frame):
    what :func:`world_rays` turns by the body's roll and pitch."""
    unit: FloatArray
    """``(3, n)`` each ray's unit direction, body frame: rows cos(tilt)·cos(yaw + offset),
    cos(tilt)·sin(yaw + offset), −sin(tilt) (tilt positive down)."""


def body_rays(mounts: tuple[SensorMount, ...], centre_only: bool = False) -> BodyRays:
    """The rays of ``mounts`` in the body frame: each beam's ``rays`` spread evenly over
    its ``beam_width`` (one ray along the centre when the width is 0 or ``centre_only``)."""
    rows = []
    for i, m in enumerate(mounts):
        n = 1 if centre_only or m.beam_width == 0 else m.rays
        for k in range(n):
            off = 0.0 if n == 1 else m.beam_width * (k / (n - 1) - 0.5)
            rows.append((m.x, m.y, m.height, m.yaw, off, m.tilt, m.range_m, i))
    t = np.array(rows, dtype=np.float64).reshape(-1, 8)
    x, y, height, yaw, offset, tilt, length = (t[:, j].copy() for j in range(7))
    mount = np.stack([x, y, np.zeros(len(x))])
    a = yaw + offset
    unit = np.stack([np.cos(tilt) * np.cos(a), np.cos(tilt) * np.sin(a), -np.sin(tilt)])
    owner = t[:, 7].astype(np.intp)
    return BodyRays(x, y, height, yaw, offset, tilt, length, owner, mount, unit)


def world_rays(
    body: BodyRays,
    pose: tuple[float, float, float],
    base_z: float,
    roll: float = 0.0,
    pitch: float = 0.0,
) -> BeamRays:
    """Body-frame rays (:func:`body_rays`) on a body at ``pose`` (x, y, yaw: m, m, rad,
    world frame), in the world.

    A mount's beam starts at world z ``base_z + height`` (``base_z``: the ground under
    the body plus how far the body stands above its nominal height). ``roll`` and
    ``pitch`` (rad, REP 103: pitch positive nose down) turn the mounts and the beams
    about the body centre: R = Rz(yaw)·Ry(pitch)·Rx(roll). The one home of the beams'
    geometry: the sensors read along these rays and the plots draw them.
    """
    x0, y0, yaw0 = pose
    c0, s0 = math.cos(yaw0), math.sin(yaw0)
    if roll == 0.0 and pitch == 0.0:
        mx, my, mz = body.mount
        bearing = yaw0 + body.yaw + body.offset
        tilt = body.tilt
    else:
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        rot = np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])
        mx, my, mz = rot @ body.mount
        u = rot @ body.unit
        bearing = yaw0 + np.arctan2(u[1], u[0])
        tilt = np.arcsin(np.minimum(np.maximum(-u[2], -1.0), 1.0))  # |sin| <= 1 despite rounding
    start = np.empty((len(mx), 3))
    start[:, 0] = x0 + c0 * mx - s0 * my
    start[:, 1] = y0 + s0 * mx + c0 * my
    start[:, 2] = base_z + body.height + mz
    return BeamRays(start, np.asarray(bearing), np.asarray(tilt), body.length, body.owner)


def beam_rays(
    mounts: tuple[SensorMount, ...],
    pose: tuple[float, float, float],
    base_z: float,
    roll: float = 0.0,
    pitch: float = 0.0,
    centre_only: bool = False,
) -> BeamRays:
    """The rays of ``mounts`` on a body at ``pose``, in the world: :func:`world_rays` of
    :func:`body_rays` (``centre_only``: one ray per beam, along its centre, for drawing)."""
    return world_rays(body_rays(mounts, centre_only), pose, base_z, roll, pitch)


class ProximitySensors:
    """A set of mounted sensors reading a :class:`~hexakit.world.world.World`.

    Parameters
    ----------
    mounts : sequence of SensorMount
    rng : numpy.random.Generator, optional
        Source of the noise; required when any sensor has noise.
    """

    def __init__(self, mounts: tuple[SensorMount, ...], rng: np.random.Generator | None = None):
        if any(s.noise_std_m > 0 for s in mounts) and rng is None:
            raise InputError(
                "ProximitySensors: noisy sensors need an explicit rng (a seeded Generator)"
            )
        self.mounts = tuple(mounts)
        self.names = tuple(s.name for s in mounts)
        self.rng = rng
        self._body_rays = body_rays(self.mounts)
        counts = np.bincount(self._body_rays.owner, minlength=len(self.mounts))
        ends = np.cumsum(counts)
        self._slices = [slice(int(e - c), int(e)) for c, e in zip(counts, ends, strict=True)]

    def read(
        self,
        world: World,
        height_offset_m: float = 0.0,
        roll: float = 0.0,
        pitch: float = 0.0,
    ) -> list[ProximityReading]:
        """Every sensor's reading, in mount order.

        Parameters
        ----------
        world : World
        height_offset_m : float, m
            How far the body stands above its nominal height (negative: crouched). A
            beam starts at world z = terrain under the body centre + ``height`` + this.
        roll, pitch : float, rad
            The body's roll and pitch (REP 103: pitch positive nose down). They turn every
            beam and mount about the body centre (the mounts' heights differ from the
            body's by millimetres, which is neglected): a body pitched up a ramp looks
            along it.
        """
        hits = self._cast(world, height_offset_m, roll, pitch)
        out = []
        dist, what, point = hits.distance.tolist(), hits.obstacle.tolist(), hits.point.tolist()
        for m, rows in zip(self.mounts, self._slices, strict=True):
            j = min(range(rows.start, rows.stop), key=dist.__getitem__)  # the first nearest
            d = self._distance(m, dist[j])
            if what[j] == NOTHING:
                out.append(ProximityReading(d, math.nan, math.nan, NOTHING))
            else:
                x, y, z = point[j]
                out.append(ProximityReading(d, x, y, what[j], z))
        return out

    def _cast(self, world: World, height_offset_m: float, roll: float, pitch: float) -> RayHits:
        """Every ray of the mounts cast in ``world`` (arguments: see :meth:`read`)."""
        x0, y0, yaw0 = world.pose
        base = float(np.asarray(world.terrain.height_at(x0, y0))) + height_offset_m
        rays = world_rays(self._body_rays, (x0, y0, yaw0), base, roll, pitch)
        check_tilt(rays.tilt)  # (a beam turned past the vertical by the body's attitude)
        return world.raycast_many_unchecked(rays.start, rays.bearing, rays.tilt, rays.length)

    def _distance(self, m: SensorMount, nearest_m: float) -> float:
        """Sensor ``m``'s reading (m) when its nearest ray reads ``nearest_m`` (a ray that
        meets nothing reads its length, the range): at most the range, with the noise."""
        d = min(nearest_m, m.range_m)
        if m.noise_std_m > 0 and self.rng is not None:
            noisy = d + self.rng.normal(0.0, m.noise_std_m)
            d = float(min(max(noisy, 0.0), m.range_m))
        return d

    def distances(
        self,
        world: World,
        height_offset_m: float = 0.0,
        roll: float = 0.0,
        pitch: float = 0.0,
    ) -> FloatArray:
        """The readings' distances as an array ``(n_sensors,)``, metres (see :meth:`read`;
        the same numbers, without the rest of the readings)."""
        dist = self._cast(world, height_offset_m, roll, pitch).distance.tolist()
        pairs = zip(self.mounts, self._slices, strict=True)
        return np.array([self._distance(m, min(dist[rows])) for m, rows in pairs])
