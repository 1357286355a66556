"""What a walking controller sees and says: the interface the simulation calls.

Every controller (the go-to-goal baseline, the Intelligent Walking Algorithm, Bug2, the
dynamic window) is pure logic: an :class:`Observation` in, a
:class:`~hexakit.gait.MotionCommand` out, with its state an explicit, loggable record.
No pymunk, no world: a controller can be tested with made-up readings.

Frames follow REP 103: the body frame has x forward, y left; angles are counter-clockwise
positive from body +x; the world frame is the arena's, z up.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from hexakit.gait.command import MotionCommand
from hexakit.planar import to_world

FloatArray = NDArray[np.float64]
T = TypeVar("T")


_KEYABLE = (tuple, float, int, type(None))


def per_layout(fn: Callable[..., T]) -> Callable[..., T]:
    """Memoise ``fn`` of a sensor layout (tuples of names and of ``SensorInfo``, and
    numbers) by the identity of its arguments.

    A simulation builds its sensors' tuples once and hands the same objects to every
    observation, so what a controller derives from the layout alone (which beams look
    ahead, which are planar) is worked out once per layout instead of at every decision.
    The key is the arguments' ``id``s; the memo keeps the arguments themselves, so no id
    is reused while its entry lives, and tuples of names and ``SensorInfo`` (str, float,
    bool fields) and numbers cannot change: the memo cannot go stale. Arguments of other
    types (a list) are never kept; equal arguments in new objects are worked out again.
    At most 64 entries are kept (then it starts over). ``fn`` must return something
    immutable (tuples, read-only arrays): every caller shares it.
    """
    memo: dict[tuple[int, ...], tuple[tuple[Any, ...], T]] = {}

    @functools.wraps(fn)
    def wrapper(*args: Any) -> T:
        key = tuple(map(id, args))
        entry = memo.get(key)  # a hit: the very objects kept in it (they are alive)
        if entry is not None:
            return entry[1]
        value = fn(*args)
        if all(type(a) in _KEYABLE for a in args):
            if len(memo) >= 64:
                memo.clear()
            memo[key] = (args, value)
        return value

    return wrapper


class SensorInfo(NamedTuple):
    """Where one proximity sensor sits on the body and where it looks."""

    name: str
    """The paper's name: ``front``, ``R1``..``R3``, ``L1``..``L3`` (or ``rear``); the height
    beams ``front_low``, ``front_foot``, ``front_crouch``, ``front_high``, ``front_up`` and
    ``R1_foot``, ``R1_crouch`` ... ``L3_crouch`` (``hexakit.world.sensors``)."""
    bearing_rad: float
    """Direction of the beam's centre, rad, body frame, from +x counter-clockwise."""
    cone_rad: float
    """Full angle of the beam, rad (0: a single ray)."""
    x_m: float
    """Mount position, m, body frame (forward)."""
    y_m: float
    """Mount position, m, body frame (left)."""
    range_m: float
    """The farthest it sees, m (along the beam); the reading when nothing is in the beam."""
    height_m: float = 0.10
    """Mount height above the ground under the body at its nominal height, m."""
    tilt_rad: float = 0.0
    """Pitch of the beam, rad, **positive down** (0: horizontal). A reading d hit at
    height ``height_m − d·sin(tilt_rad)`` and ``d·cos(tilt_rad)`` ahead of the mount."""
    planar: bool = True
    """True for the planar sensors (the paper's seven and the rear: level, at the
    scenario's sensor height); False for the height beams (``front_low`` ...), which only
    a controller that reads heights uses (:meth:`Observation.planar`)."""


PAPER_SENSORS: tuple[SensorInfo, ...] = (
    SensorInfo("front", 0.0, math.radians(70.0), 0.12, 0.0, 1.0),
    SensorInfo("R1", math.radians(-45.0), math.radians(45.0), 0.12, -0.06, 1.0),
    SensorInfo("R2", math.radians(-90.0), math.radians(45.0), 0.0, -0.10, 1.0),
    SensorInfo("R3", math.radians(-135.0), math.radians(45.0), -0.12, -0.06, 1.0),
    SensorInfo("L1", math.radians(45.0), math.radians(45.0), 0.12, 0.06, 1.0),
    SensorInfo("L2", math.radians(90.0), math.radians(45.0), 0.0, 0.10, 1.0),
    SensorInfo("L3", math.radians(135.0), math.radians(45.0), -0.12, 0.06, 1.0),
    SensorInfo("rear", math.pi, math.radians(45.0), -0.12, 0.0, 1.0),
)
"""The paper's layout on the PhantomX, as ``hexakit.world.sensors.paper_layout`` mounts
it with the scenario defaults (front cone 70°, side cones 45°, range 1 m): the front
sensor on the body's front edge, each side sensor at its leg's coxa, looking out along
the leg (45° forward, straight out, 45° back), and the optional rear sensor. The
fallback geometry of :meth:`Observation.sensor_geometry` when an observation carries
none (a made-up observation in a test)."""


@dataclass(frozen=True)
class Observation:
    """One controller input.

    Attributes
    ----------
    time_s : float, s
    distances : (n,) ndarray, m
        Proximity readings in the order of ``sensor_names`` (the range when nothing is seen).
    sensor_names : tuple of str
        ``("front", "R1", "R2", "R3", "L1", "L2", "L3")`` for the paper's layout.
    pose : (x, y, yaw)
        Body pose in the world: m, m, rad.
    goal : (x, y, radius)
        The goal in the world, m.
    range_m : float, m
        The sensors' range.
    sensors : tuple of SensorInfo
        Each sensor's mount and beam, in the order of ``sensor_names``; empty when the
        caller does not know them (then :meth:`sensor_geometry` falls back to
        :data:`PAPER_SENSORS`).
    """

    time_s: float
    distances: FloatArray
    sensor_names: tuple[str, ...]
    pose: tuple[float, float, float]
    goal: tuple[float, float, float]
    range_m: float = 1.0
    sensors: tuple[SensorInfo, ...] = ()

    def reading(self, name: str) -> float:
        """The distance (m) of the sensor called ``name`` (ValueError: no such sensor).

        Read from a table of :attr:`distances` made at the first call: an observation is
        a record of one moment, its readings not changed after (they are not, in the
        loop)."""
        try:
            return self._by_name[name]
        except KeyError:
            raise ValueError(
                f"Observation.reading: no sensor called {name!r}; the sensors are "
                f"{', '.join(self.sensor_names)}"
            ) from None

    @functools.cached_property
    def _by_name(self) -> dict[str, float]:
        """Each sensor's distance by its name (the first of a name), made once: a
        controller reads seven or so each decision."""
        by_name: dict[str, float] = {}
        values = np.asarray(self.distances, dtype=np.float64).reshape(-1).tolist()
        if len(values) != len(self.sensor_names):
            raise ValueError(
                f"Observation: {len(self.sensor_names)} sensor names for {len(values)} "
                "distances; there must be one distance per name"
            )
        for name, d in zip(self.sensor_names, values, strict=True):
            by_name.setdefault(name, d)
        return by_name

    def sensor_geometry(self) -> tuple[SensorInfo, ...]:
        """Every sensor's geometry, in the order of ``sensor_names``.

        ``sensors`` when the observation carries it; otherwise each name's entry of
        :data:`PAPER_SENSORS` with this observation's ``range_m``. A name that is in
        neither raises ``KeyError``: a controller needing geometry cannot guess it.
        """
        if self.sensors:
            return self.sensors
        paper = {s.name: s for s in PAPER_SENSORS}
        return tuple(paper[n]._replace(range_m=self.range_m) for n in self.sensor_names)

    def planar(self) -> Observation:
        """This observation with the planar sensors only (:attr:`SensorInfo.planar`).

        What builds a 2D picture of the obstacles (the hit points, a map, boundary
        following) reads these: a tilted beam's reading is not a distance in the plane,
        and the height beams exist to tell what the planar ones cannot.
        """
        layout = _planar_layout(self.sensor_names, self.sensors)
        if layout is None:
            return self
        keep, names, sensors = layout
        return dataclasses.replace(
            self, distances=self.distances[keep], sensor_names=names, sensors=sensors
        )

    def has_height_beams(self) -> bool:
        """True when some sensor is not planar (:attr:`SensorInfo.planar`): the height
        beams are there, and :meth:`planar` leaves them out."""
        return _planar_layout(self.sensor_names, self.sensors) is not None

    def hit_points(self, spread_rad: float | None = None) -> FloatArray:
        """The points the planar sensors see, ``(k, 2)``, m, **world frame** (rows: hits only).

        A reading below its sensor's range says something lies at that distance
        somewhere in the cone. With ``spread_rad`` None the hit is placed on the beam's
        centre line: mount + d·(cos b, sin b) in the body frame, moved into the world by
        ``pose``. With ``spread_rad`` > 0 it is placed across the whole cone, a point
        every ``spread_rad`` or less at the same distance (the conservative reading).
        """
        body = []  # the hits, body frame
        planar = self.planar()
        geometry = planar.sensor_geometry()
        spreads = _cone_offsets(geometry, spread_rad)
        for info, d, offsets in zip(geometry, planar.distances, spreads, strict=True):
            if d >= info.range_m - 1e-9:
                continue
            for off in offsets:
                bx = info.x_m + d * math.cos(info.bearing_rad + off)
                by = info.y_m + d * math.sin(info.bearing_rad + off)
                body.append((bx, by))
        return to_world(np.array(body, dtype=np.float64).reshape(-1, 2), self.pose)


@per_layout
def _cone_offsets(
    geometry: tuple[SensorInfo, ...], spread_rad: float | None
) -> tuple[tuple[float, ...], ...]:
    """Per sensor, the angles (rad, from the beam's centre) :meth:`Observation.hit_points`
    places a hit at: the centre only, or across the cone every ``spread_rad`` or less."""
    out = []
    for info in geometry:
        n = 1 if not spread_rad else 1 + math.ceil(info.cone_rad / spread_rad)
        offsets = [0.0] if n == 1 else np.linspace(-0.5, 0.5, n) * info.cone_rad
        out.append(tuple(float(off) for off in offsets))
    return tuple(out)


@per_layout
def _planar_layout(
    names: tuple[str, ...], sensors: tuple[SensorInfo, ...]
) -> tuple[NDArray[np.intp], tuple[str, ...], tuple[SensorInfo, ...]] | None:
    """:meth:`Observation.planar`'s selection for one layout: None when every sensor is
    planar (or none is described), else (the planar sensors' indices, read-only; their
    names; their ``SensorInfo``)."""
    if not sensors or all(s.planar for s in sensors):
        return None
    keep = [i for i, s in enumerate(sensors) if s.planar]
    index = np.array(keep, dtype=np.intp)
    index.flags.writeable = False
    return index, tuple(names[i] for i in keep), tuple(sensors[i] for i in keep)


class ModeEvent(NamedTuple):
    """One change of a controller's mode, with why it happened (logged by the simulation)."""

    t_s: float
    """Simulation time of the change, s."""
    from_mode: str
    """The mode left."""
    to_mode: str
    """The mode entered."""
    cause: str
    """The rule that fired and the readings it fired on, e.g. ``"R2: D=0.41 m < Dmin=0.45 m"``."""


class Controller(Protocol):
    """The controller interface of :class:`hexakit.sim.Simulation`."""

    @property
    def name(self) -> str:
        """The registered name (``--controller NAME``)."""
        ...

    @property
    def params(self) -> Any:
        """Its parameters: a frozen dataclass (units in the field names)."""
        ...

    def reset(self) -> None:
        """Forget everything; ready for a new run."""

    def decide(self, obs: Observation) -> MotionCommand:
        """The motion command for this observation."""
        ...

    @property
    def state(self) -> str:
        """The controller's current state, for the log (e.g. ``"FORWARD"``)."""
        ...
