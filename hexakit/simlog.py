"""The log of a run: arrays over its gait ticks, how it was made, and its metrics.

A :class:`SimLog` holds everything a figure or a check needs (SI units, radians; each
field says its frame), plus :attr:`SimLog.meta`, the record of how the run was made
(hexakit version, seed, controller and its parameters, the :class:`~hexakit.sim.SimConfig`,
the robot geometry, the PID gains, any duration override), so that
:func:`hexakit.sim.replay` reproduces the run exactly and the plots read the thresholds
the run used. Wall time is kept apart (:attr:`SimLog.wall_time_s`): it is the one thing
a reproduction does not repeat.

Files: :meth:`SimLog.save` writes ``.npz`` (numpy arrays and one JSON string, loaded
without pickle: safe for a file from anyone), :meth:`SimLog.to_csv` one row per tick,
:func:`save_outputs` both at once; all whole or not at all (:mod:`hexakit.files`).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
import zipfile
from dataclasses import dataclass, field, fields
from functools import cached_property
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.files import write_atomically
from hexakit.geometry import LEG_NAMES, HexapodGeometry, LegGeometry, phantomx
from hexakit.kinematics.support import stability_margin
from hexakit.mapping.grid import MapSnapshot

FloatArray = NDArray[np.float64]

LOG_FORMAT = 3
"""The version of the ``.npz`` layout; :meth:`SimLog.load` refuses others. Format 3: the
``stance`` column is the supporting set (ground contact from the feet), and ``pose``
holds the body's height, roll and pitch from that contact; in format 2 they came from
the gait's stance flags."""

STOP_REASONS = ("goal", "duration", "max_steps", "interrupted", "error")
"""Why a run ended: the goal was reached, the duration ran out, the step cap
(:attr:`~hexakit.sim.SimConfig.max_steps`) cut it, it was interrupted (Ctrl-C), or it
raised an error (its controller's output refused, say: the log's ``meta["error"]``
says which)."""

BLOCK_TICKS = 8192
"""Ticks per block when a statistic over a whole log is computed (bounds peak memory)."""

_SCALARS = {
    "scenario_name": str,
    "scenario_text": str,
    "reached_goal": bool,
    "time_to_goal_s": float,
    "wall_time_s": float,
    "max_penetration_m": float,
    "stop_reason": str,
}
_JSON = ("meta", "events")
_SCALAR_KINDS = {
    "reached_goal": "b",
    "time_to_goal_s": "f",
    "wall_time_s": "f",
    "max_penetration_m": "f",
}
_PER_TICK = {
    "t": (),
    "pose": (6,),
    "twist": (3,),
    "command": (7,),
    "joint_target": (6, 3),
    "joint_angle": (6, 3),
    "joint_velocity": (6, 3),
    "feet_body": (6, 3),
    "stance": (6,),
    "readings": None,  # (n,) for n sensors
    "controller_state": (),
    "clearance": (),
    "stability_margin": (),
    "clipped": (),
}
MAX_LOG_MEMBER_BYTES_PER_TICK = 1024
"""A log member holds at most this many bytes per tick (the widest, the state names)."""
MAX_LOG_TEXT_BYTES = 64 * 2**20
"""A log's text members (scenario, meta, events) hold at most this many bytes."""


MAX_RESERVED_TICKS = 720_000
"""The most log rows reserved at the start of a run (two simulated hours at 100 Hz)."""


class LogColumns:
    """The log's columns, preallocated for the whole run and filled tick by tick (the
    loop writes one row per gait tick; :class:`SimLog` is made from them at the end).

    Memory grows with the ticks actually written (``np.empty`` pages are touched only
    when filled), and building the log at the end slices these arrays instead of
    copying lists of rows, so the peak stays near the size of the log itself.
    """

    def __init__(self, capacity: int, n_sensors: int) -> None:
        c = max(capacity, 1)
        self.n = 0
        self.t = np.empty(c)
        self.pose = np.empty((c, 6))  # x, y, z, roll, pitch, yaw
        self.twist = np.empty((c, 3))
        self.command = np.empty((c, 7))
        self.joint_target = np.empty((c, 6, 3))
        self.joint_angle = np.empty((c, 6, 3))
        self.joint_velocity = np.empty((c, 6, 3))
        self.feet_body = np.empty((c, 6, 3))
        self.stance = np.empty((c, 6), dtype=bool)
        self.readings = np.empty((c, n_sensors))
        self.state = np.empty(c, dtype=np.int16)
        self.clearance = np.empty(c)
        self.clipped = np.empty(c, dtype=bool)
        self.margin = np.empty(c)  # filled a block of BLOCK_TICKS rows at a time
        # The feet and the centre of mass seen from above (heading frame) of the rows of
        # the block not yet done: the margin is computed a block at a time, vectorised,
        # rather than kept as 14 more numbers a row (37 MB an hour).
        self.block = BLOCK_TICKS  # rows per block of the margin
        self.feet_heading = np.empty((self.block, 6, 2))
        self.com_xy = np.empty((self.block, 2))
        self.block_start = 0  # the first row of the block not yet done
        self.state_names: dict[str, int] = {}

    _ARRAYS = (
        "t",
        "pose",
        "twist",
        "command",
        "joint_target",
        "joint_angle",
        "joint_velocity",
        "feet_body",
        "stance",
        "readings",
        "state",
        "clearance",
        "clipped",
        "margin",
    )

    def _grow(self) -> None:
        for name in self._ARRAYS:
            a = getattr(self, name)
            bigger = np.empty((2 * len(a), *a.shape[1:]), dtype=a.dtype)
            bigger[: len(a)] = a
            setattr(self, name, bigger)

    def state_code(self, state: str) -> int:
        code = self.state_names.get(state)
        if code is None:
            code = self.state_names[state] = len(self.state_names)
        return code

    def states(self) -> NDArray[np.str_]:
        names = np.array(sorted(self.state_names, key=self.state_names.__getitem__) or [""])
        return names[self.state[: self.n]]

    def next_row(self) -> int:
        if self.n == len(self.t):
            self._grow()
        return self.n

    def margins(self, rows: int) -> None:
        """The stability margin of the block's rows up to ``rows`` (of the supporting
        feet, projected along gravity); a full block is done and the next one begins."""
        i = self.block_start
        m = rows - i
        if m > 0:
            self.margin[i:rows] = stability_margin(
                self.feet_heading[:m], self.stance[i:rows], self.com_xy[:m]
            )
        if m == self.block:
            self.block_start = rows


def _read_maps(data: Any, bad: str) -> list[MapSnapshot]:
    """The map snapshots of an opened log (none if it has none)."""
    if "map_t" not in data.files:
        return []
    t, extent = data["map_t"], data["map_extent"]
    if t.ndim != 1 or extent.shape != (len(t), 4) or t.dtype.kind != "f":
        raise InputError(f"{bad} (its map snapshots are malformed)")
    maps = []
    for k in range(len(t)):
        p, plan = data.get(f"map_p_{k}"), data.get(f"map_plan_{k}")
        if p is None or plan is None or p.ndim != 2 or plan.ndim != 2 or plan.shape[1] != 2:
            raise InputError(f"{bad} (map snapshot {k} is malformed)")
        e = tuple(float(v) for v in extent[k])
        maps.append(MapSnapshot(float(t[k]), p, (e[0], e[1], e[2], e[3]), plan))
    return maps


def _check_member_sizes(path: str, bad: str) -> None:
    """Refuse an archive whose members would unpack to more than a log can hold."""
    with zipfile.ZipFile(path) as z:
        infos = {i.filename.removesuffix(".npy"): i.file_size for i in z.infolist()}
    ticks_bytes = infos.get("t")
    if ticks_bytes is None:
        raise InputError(f"{bad} (it has no 't' array)")
    ticks = max(ticks_bytes // 8, 1)
    limit = ticks * MAX_LOG_MEMBER_BYTES_PER_TICK + MAX_LOG_TEXT_BYTES
    for name, size in infos.items():
        if size > limit:
            raise InputError(f"{bad} ({name!r} would unpack to {size} bytes)")


def _check_shapes(log: SimLog, bad: str) -> None:
    """Every per-tick array has T rows and its documented shape; T >= 1."""
    T = len(log.t) if log.t.ndim == 1 else -1
    if T < 1 or log.t.dtype.kind != "f":
        raise InputError(f"{bad} ('t' must be a non-empty list of times)")
    n = log.readings.shape[1] if log.readings.ndim == 2 else -1
    for name, tail in _PER_TICK.items():
        a = getattr(log, name)
        want = (T, n) if tail is None else (T, *tail)
        if a.shape != want:
            raise InputError(f"{bad} ({name!r} has shape {a.shape}, not {want})")
    if log.sensor_names.shape != (n,) or log.goal.shape != (3,) or log.collisions.ndim != 2:
        raise InputError(f"{bad} (sensor names, goal or collisions are malformed)")
    if not isinstance(log.meta, dict) or not isinstance(log.events, list):
        raise InputError(f"{bad} ('meta' must be a table and 'events' a list)")


@dataclass
class SimLog:
    """A run, as arrays over its T gait ticks (SI units, radians; frames as named)."""

    scenario_name: str
    scenario_text: str
    goal: FloatArray  # (3,) x, y, radius; m, world frame
    t: FloatArray  # (T,) s
    pose: FloatArray  # (T, 6) body x, y, z [m], roll, pitch, yaw [rad]; world frame
    # (z, roll and pitch: how the body rests on its supporting feet and the ground)
    twist: FloatArray  # (T, 3) odometry vx, vy [m/s], wz [rad/s]; body frame
    command: FloatArray  # (T, 7) vx, vy, wz, height, roll, pitch, yaw of the command
    joint_target: FloatArray  # (T, 6, 3) rad
    joint_angle: FloatArray  # (T, 6, 3) rad
    joint_velocity: FloatArray  # (T, 6, 3) rad/s
    feet_body: FloatArray  # (T, 6, 3) m, body frame (actual joints)
    stance: NDArray[np.bool_]  # (T, 6) the supporting feet (contact from the feet, not the gait)
    readings: FloatArray  # (T, n) m, held between sensor periods
    sensor_names: NDArray[np.str_]  # (n,)
    controller_state: NDArray[np.str_]  # (T,)
    clearance: FloatArray  # (T,) m, robot circle to the nearest obstacle
    stability_margin: FloatArray  # (T,) m, of the supporting feet, projected along gravity
    clipped: NDArray[np.bool_]  # (T,) the gait scaled the command down
    collisions: FloatArray  # (K, 4) time [s], x, y [m], obstacle index
    reached_goal: bool = False
    time_to_goal_s: float = math.nan
    wall_time_s: float = 0.0
    max_penetration_m: float = 0.0
    stop_reason: str = "duration"
    """One of :data:`STOP_REASONS`."""
    meta: dict[str, Any] = field(default_factory=dict)
    """How the run was made (see the module docstring); JSON-able."""
    events: list[dict[str, Any]] = field(default_factory=list)
    """The controller's mode changes: dicts with ``t_s``, ``from_mode``, ``to_mode`` and
    ``cause`` (which rule, on which readings)."""
    maps: list[MapSnapshot] = field(default_factory=list)
    """A mapping controller's map and plan every ``SimConfig.map_snapshot_s`` and at the
    end (empty for a controller without a map); probabilities kept as float16."""

    @cached_property
    def feet_world(self) -> FloatArray:
        """(T, 6, 3) m, world frame: the feet placed from the body's pose (the supporting
        feet are on the ground)."""
        from hexakit.kinematics.body import body_to_world

        return body_to_world(self.feet_body, self.pose)

    @cached_property
    def geometry(self) -> HexapodGeometry:
        """The robot the run used (from :attr:`meta`; the PhantomX if the log does not say)."""
        d = self.meta.get("geometry")
        if d is None:
            return phantomx()

        def tup(x: Any) -> Any:
            return tuple(tup(v) for v in x) if isinstance(x, list | tuple) else x

        legs = tuple(LegGeometry(**{k: tup(v) for k, v in leg.items()}) for leg in d["legs"])
        rest = {k: tup(v) for k, v in d.items() if k != "legs"}
        return HexapodGeometry(legs=legs, **rest)

    @property
    def controller_name(self) -> str:
        """The controller that drove the run ("" for a log that does not say)."""
        return str(self.meta.get("controller", {}).get("name", ""))

    @property
    def controller_params(self) -> dict[str, Any]:
        """The controller's parameters as the run used them ({} if unknown)."""
        return dict(self.meta.get("controller", {}).get("params", {}))

    # ------------------------------------------------------------- persistence
    def _write_npz(self, fh: IO[bytes]) -> None:
        arrays: dict[str, Any] = {}
        for f in fields(self):
            if f.name == "maps":
                continue
            v = getattr(self, f.name)
            arrays[f.name] = np.asarray(json.dumps(v) if f.name in _JSON else v)
        arrays["log_format"] = np.asarray(LOG_FORMAT)
        arrays["map_t"] = np.array([m.t_s for m in self.maps], dtype=float)
        arrays["map_extent"] = np.array([m.extent for m in self.maps], dtype=float).reshape(-1, 4)
        for k, m in enumerate(self.maps):
            arrays[f"map_p_{k}"] = np.asarray(m.probability, dtype=np.float16)
            arrays[f"map_plan_{k}"] = np.asarray(m.plan_xy, dtype=float).reshape(-1, 2)
        np.savez_compressed(fh, **arrays)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the log as ``.npz``, whole or not at all (through a symlink to its target)."""
        return write_atomically([(path, self._write_npz)])[0]

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SimLog:
        """Read a log written by :meth:`save`; never unpickles (safe for any file).

        Every member's size is checked before it is unpacked (no zip bomb), every
        array's shape and type against the log's tick count, and every scalar's type.

        Raises
        ------
        InputError
            The file is missing or not a regular file, not a ``.npz`` archive, truncated,
            inconsistent, or not a hexakit log of this format.
        """
        shown = os.fspath(path)
        try:
            st = os.stat(shown)
        except FileNotFoundError:
            raise InputError(f"{shown}: no such log file") from None
        except OSError as exc:
            raise InputError(f"{shown}: cannot open the log: {exc.strerror}") from None
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{shown}: not a regular file, so not a log")
        bad = f"{shown}: not a hexakit log"
        try:
            _check_member_sizes(shown, bad)
            with np.load(shown, allow_pickle=False) as data:
                fmt = data["log_format"] if "log_format" in data.files else None
                if (
                    fmt is None
                    or fmt.shape != ()
                    or fmt.dtype.kind not in "iu"
                    or fmt != LOG_FORMAT
                ):
                    found = "no format" if fmt is None else f"format {fmt}"
                    raise InputError(
                        f"{bad} of format {LOG_FORMAT} (it has {found}; format 2 logs predate "
                        "ground contact from the feet); re-run the scenario to make a new one"
                    )
                missing = [
                    f.name for f in fields(cls) if f.name not in data.files and f.name != "maps"
                ]
                if missing:
                    raise InputError(f"{bad} (it has no {missing[0]!r} array)")
                kwargs: dict[str, Any] = {"maps": _read_maps(data, bad)}
                for f in fields(cls):
                    if f.name == "maps":
                        continue
                    v = data[f.name]
                    single = f.name in _JSON or f.name in _SCALARS
                    if single and (
                        v.shape != () or v.dtype.kind not in _SCALAR_KINDS.get(f.name, "U")
                    ):
                        raise InputError(f"{bad} ({f.name!r} is not a single value)")
                    if f.name in _JSON:
                        kwargs[f.name] = json.loads(str(v))
                    elif f.name in _SCALARS:
                        kwargs[f.name] = _SCALARS[f.name](v)
                    else:
                        kwargs[f.name] = v
        except InputError:
            raise
        except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError, json.JSONDecodeError):
            raise InputError(f"{bad} (not a complete .npz archive of arrays)") from None
        log = cls(**kwargs)
        _check_shapes(log, bad)
        return log

    def _write_csv(self, fh: IO[bytes]) -> None:
        text = io.TextIOWrapper(fh, encoding="utf-8", newline="")
        w = csv.writer(text)
        header = [
            "t_s",
            "x_m",
            "y_m",
            "z_m",
            "roll_rad",
            "pitch_rad",
            "yaw_rad",
            "vx_mps",
            "vy_mps",
            "wz_radps",
            "controller_state",
            "clearance_m",
            "stability_margin_m",
        ]
        header += [f"{n}_m" for n in self.sensor_names.tolist()]
        header += [f"{leg}_{j}_rad" for leg in LEG_NAMES for j in ("coxa", "femur", "tibia")]
        header += [f"{leg}_stance" for leg in LEG_NAMES]
        w.writerow(header)
        q = self.joint_angle.reshape(len(self.t), 18)
        for k in range(len(self.t)):
            w.writerow(
                [
                    f"{self.t[k]:.4f}",
                    *(f"{v:.6g}" for v in self.pose[k]),
                    *(f"{v:.6g}" for v in self.twist[k]),
                    self.controller_state[k],
                    f"{self.clearance[k]:.6g}",
                    f"{self.stability_margin[k]:.6g}",
                    *(f"{v:.6g}" for v in self.readings[k]),
                    *(f"{v:.6g}" for v in q[k]),
                    *(int(v) for v in self.stance[k]),
                ]
            )
        text.flush()
        text.detach()

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """One row per tick: time, pose, odometry, state, readings, joints; atomically."""
        return write_atomically([(path, self._write_csv)])[0]

    # ------------------------------------------------------------------ metrics
    def metrics(self) -> dict[str, Any]:
        """The run's figures (see :func:`metrics`)."""
        return metrics(self)


def save_outputs(
    log: SimLog, npz: str | os.PathLike[str] | None, csv_path: str | os.PathLike[str] | None
) -> list[Path]:
    """Write the ``.npz`` and/or the CSV of ``log`` together: both new, or neither."""
    outputs: list[tuple[str | os.PathLike[str], Any]] = []
    if npz is not None:
        outputs.append((npz, log._write_npz))
    if csv_path is not None:
        outputs.append((csv_path, log._write_csv))
    return write_atomically(outputs) if outputs else []


def _finite_or_none(x: float) -> float | None:
    return round(x, 6) if math.isfinite(x) else None


def metrics(log: SimLog) -> dict[str, Any]:
    """Reached goal, time to goal, path length, collisions, clearance, stability, tracking.

    Keys: scenario, controller, stop_reason, sim_time_s, wall_time_s, real_time_factor,
    reached_goal, time_to_goal_s, path_length_m, collisions (count), min_clearance_m,
    min_stability_margin_m, rms_tracking_error_deg, max_penetration_m. A value that does
    not exist or is not finite (no obstacle: no clearance) is None, so the dict is strict
    JSON.
    """
    T = len(log.t)
    sim_time = float(log.t[-1]) if T else 0.0
    steps = np.diff(log.pose[:, :2], axis=0)
    rms = math.nan
    if T:
        squares = 0.0
        for i in range(0, T, BLOCK_TICKS):  # a one-hour log holds 6.5 million angles
            err = log.joint_target[i : i + BLOCK_TICKS] - log.joint_angle[i : i + BLOCK_TICKS]
            squares += float(np.vdot(err, err))
        rms = math.degrees(math.sqrt(squares / log.joint_angle.size))
    return {
        "scenario": log.scenario_name,
        "controller": log.controller_name or None,
        "stop_reason": log.stop_reason,
        "sim_time_s": round(sim_time, 6),
        "wall_time_s": round(log.wall_time_s, 6),
        "real_time_factor": round(sim_time / log.wall_time_s, 3) if log.wall_time_s > 0 else None,
        "reached_goal": bool(log.reached_goal),
        "time_to_goal_s": _finite_or_none(log.time_to_goal_s),
        "path_length_m": round(float(np.hypot(steps[:, 0], steps[:, 1]).sum()), 6),
        "collisions": len(log.collisions),
        "min_clearance_m": _finite_or_none(float(np.min(log.clearance))) if T else None,
        "min_stability_margin_m": _finite_or_none(float(np.min(log.stability_margin)))
        if T
        else None,
        "rms_tracking_error_deg": _finite_or_none(rms),
        "max_penetration_m": _finite_or_none(log.max_penetration_m),
    }
