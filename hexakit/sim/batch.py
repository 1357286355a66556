"""Many runs stepped together: :func:`run_batch`.

Each run keeps its own world and controller. Every tick, for all the runs still going
at once: the gait (one batched :class:`~hexakit.gait.GaitGenerator` per gait config,
its state ``(N, 6)`` arrays), the gravity load, the joints (one ``(N, 6, 3)`` bank),
the joint points, the ground contact and the body's height band. Per run still: the
sensors and the controller, the ground and foothold questions of the gait (each run's
own world, :meth:`_Group._ask`), the odometry, the pymunk world step and the log row.
A run that ends drops out. Each log equals the log of its run alone
(:class:`~hexakit.sim.loop.Simulation`), wall time aside (tested).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Sequence
from pathlib import Path
from typing import cast

import numpy as np
from numpy.typing import NDArray

from hexakit.control import PIDGains, advance_together
from hexakit.errors import BatchError, InputError
from hexakit.gait import GaitConfig, GaitGenerator, GaitOutput
from hexakit.gait.footholds import BatchQuery
from hexakit.geometry import HexapodGeometry, phantomx
from hexakit.iwa import Controller
from hexakit.kinematics.body import band_of_points, plate_corners, robot_points
from hexakit.kinematics.contact import CONTACT_TOLERANCE_M, Rest, rest_on_ground_unchecked
from hexakit.sim.assembly import controller_for, load
from hexakit.sim.config import SimConfig
from hexakit.sim.loop import Simulation, gravity_load
from hexakit.simlog import SimLog
from hexakit.world import Scenario

__all__ = ["ControllerChoice", "run_batch"]

FloatArray = NDArray[np.float64]


ControllerChoice = Controller | str | None
"""A run's controller for :func:`run_batch`: an instance (copied for the run), a
registered name (made with its defaults), or None (the scenario's own)."""


def run_batch(
    scenarios: Sequence[Scenario | str | Path],
    controller: ControllerChoice | Sequence[ControllerChoice] = None,
    config: SimConfig | None = None,
    geometry: HexapodGeometry | None = None,
    gains: PIDGains | None = None,
) -> list[SimLog]:
    """Run several independent simulations stepped together; each log is its run's alone.

    Every tick, each unfinished run reads its sensors and its controller decides; then
    the gait of all of them steps as one batched generator (per gait config), their
    joints advance together (:func:`~hexakit.control.advance_together`, one
    ``(N, 6, 3)`` array), their joint points and feet come from one
    :func:`~hexakit.kinematics.body.robot_points` call and their contact and height
    band from one call each; then each run does its odometry, world step and log row.
    A run that ends (goal, duration, step cap) drops out of the next ticks. Every
    number is computed as :meth:`Simulation.run` computes it, so each log equals the
    log of that run alone, wall time aside (tested).

    A run whose controller or own stages raise (a controller that returns no
    :class:`~hexakit.gait.MotionCommand`, or a NaN in one) stops there, as it would
    alone; the others go on to their ends, and then :class:`~hexakit.errors.BatchError`
    names every failed run and carries every log. (An error inside a stage stepped for
    all the runs at once, the gait or the contact, cannot be laid at one run's door: it
    is raised as it is.)

    Parameters
    ----------
    scenarios : sequence of Scenario, built-in names or file paths
    controller : Controller, name or None, or a list or tuple of those (one per scenario)
        None: each scenario's own ``[controller]`` table (the IWA when it names none).
        A name: that registered controller, with the scenario's ``[controller]``
        parameters when its table names the same controller and the defaults otherwise
        (as ``hexakit run --controller NAME`` does). An instance: a copy of it for each
        run (the instance itself is not stepped).
    config : SimConfig, optional
        The rates, step cap and seed of every run (default :class:`SimConfig`).
    geometry, gains : optional
        The robot and its PID gains, shared by every run (default the PhantomX and
        :class:`~hexakit.control.PIDGains`).

    Returns
    -------
    list of SimLog
        In the order of ``scenarios``. Each log's ``wall_time_s`` is the run's share
        of the batch's time (each tick's time split among the runs still going).

    Raises
    ------
    InputError
        ``scenarios`` is not a list or tuple (one name alone is refused: it would be
        read letter by letter); ``controller`` is a sequence of another length than
        ``scenarios``, a name no controller is registered under, or not a controller;
        ``config`` is not a :class:`SimConfig`.
    ScenarioError
        A scenario name or file that does not load.
    BatchError
        Some runs failed (the others finished): its ``logs`` are every run's, a failed
        run's up to its last complete tick (``stop_reason = "error"``, the error in its
        ``meta["error"]``) or None if it failed in its first tick (or its log could not be
        made); ``failures`` maps each failed run's index to its exception.

    Examples
    --------
    >>> logs = run_batch(["front-right", "front-left"], config=SimConfig(max_steps=20))
    >>> [log.stop_reason for log in logs]
    ['max_steps', 'max_steps']
    """
    if not isinstance(scenarios, list | tuple):
        raise InputError(
            "run_batch: scenarios must be a list or tuple of scenarios, built-in names or "
            f"file paths, got {type(scenarios).__name__} (one scene: [scene])"
        )
    if config is not None and not isinstance(config, SimConfig):
        raise InputError(f"run_batch: config must be a SimConfig, got {type(config).__name__}")
    scenes = [sc if isinstance(sc, Scenario) else load(sc) for sc in scenarios]
    if isinstance(controller, list | tuple):
        choices: list[ControllerChoice] = list(controller)
        if len(choices) != len(scenes):
            raise InputError(
                f"run_batch: one controller per scenario, got {len(choices)} controllers "
                f"for {len(scenes)} scenarios"
            )
    else:
        choices = [cast(ControllerChoice, controller)] * len(scenes)
    cfg = config if config is not None else SimConfig()
    robot = geometry if geometry is not None else phantomx()
    pid_gains = gains if gains is not None else PIDGains()
    sims = []
    for sc, choice in zip(scenes, choices, strict=True):
        if choice is None:
            brain = controller_for(sc)
        elif isinstance(choice, str):
            brain = controller_for(sc, choice, source="run_batch")
        elif all(callable(getattr(choice, m, None)) for m in ("decide", "reset")):
            brain = copy.deepcopy(choice)
        else:
            raise InputError(
                "run_batch: a controller is a Controller (with decide and reset), a "
                f"registered name or None, got {type(choice).__name__}"
            )
        sims.append(Simulation(sc, brain, cfg, robot, pid_gains))
    n = cfg.servo_substeps
    groups: dict[GaitConfig, _Group] = {}  # the runs of one gait config step as one gait
    for s in sims:
        if not s.done:
            groups.setdefault(s.gait.config, _Group()).sims.append(s)
    for group in groups.values():
        group.gait = GaitGenerator.stacked([s.gait for s in group.sims])
    failures: dict[int, BaseException] = {}
    index = {id(s): i for i, s in enumerate(sims)}

    def failed(s: Simulation, exc: Exception) -> None:  # the run stops, the others go on
        s._fail(exc)
        failures[index[id(s)]] = exc

    while groups:
        t0 = time.perf_counter()
        running = [s for g in groups.values() for s in g.sims]
        for s in running:
            s._tick_start_s = s.time_s
            try:
                s._sense()
            except Exception as exc:
                failed(s, exc)
        if len(failures) and any(s.done for s in running):  # out before the gait steps
            for key in list(groups):
                if not groups[key].drop_finished():
                    del groups[key]
            running = [s for g in groups.values() for s in g.sims]
            if not running:
                break
        targets, clipped = [], []
        for g in groups.values():
            out = g.step(cfg.gait_dt_s)
            targets.append(out.joints)
            clipped.extend(out.clipped.tolist())
        q = np.concatenate(targets)
        support = np.stack([s._support_prev for s in running])
        weight = gravity_load(q, support, robot, cfg)
        results = advance_together(
            [s.joints for s in running],
            list(q),
            n,
            [weight] * len(running) if isinstance(weight, float) else list(weight),
        )
        points = robot_points(np.stack([r.theta for r in results]), robot)
        centres = [s._centre() for s in running]
        rests = _rest_all(running, points, np.array(centres))
        lo, hi = band_of_points(plate_corners(robot), rests.z_m, rests.roll, rests.pitch, points)
        for i, (s, res) in enumerate(zip(running, results, strict=True)):
            rest = Rest(*(field[i] for field in rests))
            try:
                s._after_joints(q[i], clipped[i], res, points[i], centres[i], rest, (lo[i], hi[i]))
            except Exception as exc:
                failed(s, exc)
        share = (time.perf_counter() - t0) / len(running)
        for s in running:
            s._wall += share
        for key in list(groups):
            if not groups[key].drop_finished():
                del groups[key]
    if failures:
        logs = [_log_of_failed(s) if i in failures else s.log() for i, s in enumerate(sims)]
        raise BatchError(_failure_message(sims, failures), failures, logs) from next(
            iter(failures.values())
        )
    return [s.log() for s in sims]


def _log_of_failed(s: Simulation) -> SimLog | None:
    """A failed run's log up to its last complete tick; None when it has none, or when
    making it fails too (the log asks the controller for its events and map, which may be
    what broke: that second error is added to the run's)."""
    if not s._cols.n:
        return None
    try:
        return s.log()
    except Exception as exc:
        s.error = f"{s.error}; and its log could not be made: {type(exc).__name__}: {exc}"
        return None


def _failure_message(sims: list[Simulation], failures: dict[int, BaseException]) -> str:
    """One line naming every failed run: index, scene, controller, time, error."""
    parts = [
        f"run {i} ({sims[i].scenario.name!r}, controller {sims[i].brain.name!r}) in the "
        f"tick from t = {sims[i].failed_at_s:.2f} s: {sims[i].error}"
        for i in sorted(failures)
    ]
    rest = len(sims) - len(failures)
    return (
        f"run_batch: {len(failures)} of {len(sims)} runs failed, the other {rest} finished "
        f"(every log is in BatchError.logs): " + "; ".join(parts)
    )


def _rest_all(sims: list[Simulation], points: FloatArray, centres: FloatArray) -> Rest:
    """How every run's body rests on its feet (``points`` (N, 6, 4, 3), body frame) at
    ``centres`` (N, 3): one :func:`~hexakit.kinematics.contact.rest_on_ground` of all of
    them, each run's ground its own world's, each robot's fit stopping when its own tilt
    is corrected (as alone). Runs of another centre of mass are fitted apart."""
    coms = [tuple(s._com.tolist()) for s in sims]
    att = np.array([s._attitude for s in sims])
    groups: dict[tuple[float, ...], list[int]] = {}
    for i, com in enumerate(coms):
        groups.setdefault(com, []).append(i)
    parts: list[tuple[list[int], Rest]] = []
    for com, rows in groups.items():
        r = np.array(rows)
        sub = [sims[i] for i in rows]

        def ground(wx: FloatArray, wy: FloatArray, sub: list[Simulation] = sub) -> FloatArray:
            return np.stack([s._ground_height(x, y) for s, x, y in zip(sub, wx, wy, strict=True)])

        parts.append(
            (
                rows,
                rest_on_ground_unchecked(
                    points[r, :, 3],
                    centres[r],
                    ground,
                    att[r, 0],
                    att[r, 1],
                    np.array(com),
                    CONTACT_TOLERANCE_M,
                    with_margin=False,
                ),
            )
        )
    if len(parts) == 1:
        return parts[0][1]
    order = np.argsort(np.concatenate([np.array(rows) for rows, _ in parts]))
    return Rest(*(np.concatenate([getattr(p, f) for _, p in parts])[order] for f in Rest._fields))


class _Group:
    """The runs of a batch that share one gait config, their gaits stepped as one."""

    def __init__(self) -> None:
        self.sims: list[Simulation] = []
        self.gait: GaitGenerator

    def step(self, dt: float) -> GaitOutput:
        """One gait tick of every run of the group, under its own command."""
        sims = self.sims
        return self.gait.step(
            dt,
            [s.command for s in sims],
            self._ask(sims, "_walk_ground"),
            self._ask(sims, "_walk_footholds"),
        )

    @staticmethod
    def _ask(sims: list[Simulation], method: str) -> BatchQuery:
        """A question about several runs' walking-frame points, put to each run's own
        world (``Simulation._walk_ground`` or ``_walk_footholds``) robot by robot: one
        question per robot with all its rows' points, as the gait of one robot asks it
        (the answers are point by point, so they are the same however they are grouped)."""

        def query(rows: NDArray[np.intp], xy: FloatArray) -> NDArray[np.generic]:
            robots = rows.tolist()
            if len(set(robots)) == len(robots):  # a row per robot
                ask = [getattr(sims[r], method) for r in robots]
                return np.stack([f(p) for f, p in zip(ask, xy, strict=True)])
            out: NDArray[np.generic] | None = None
            for r in dict.fromkeys(robots):  # each robot once, in order
                mine = np.flatnonzero(rows == r)
                answer = getattr(sims[r], method)(xy[mine].reshape(-1, 2))
                if out is None:
                    out = np.empty(xy.shape[:-1], dtype=np.asarray(answer).dtype)
                out[mine] = np.asarray(answer).reshape(len(mine), -1)
            assert out is not None
            return out

        return query

    def drop_finished(self) -> bool:
        """Drop the runs that are over; False when none is left."""
        keep = [i for i, s in enumerate(self.sims) if not s.done]
        if len(keep) < len(self.sims):
            self.sims = [self.sims[i] for i in keep]
            if keep:
                self.gait.keep(keep)
        return bool(keep)
