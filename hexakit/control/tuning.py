"""PID tuning by minimising the integral of absolute error (paper Eq. 11-12).

The paper tunes each joint's PID by minimising its own cost, one per joint (Eq. 11)::

    f_ij = ∫ |θ_ijd(t) − θ_ij(t)| dt,    i = leg 1…6,  j = joint 1…3 (coxa, femur, tibia)

and cites both classic optimisation and a genetic-algorithm heuristic. hexakit offers
three methods:

* ``"nelder-mead"`` -- the classic simplex method (scipy), from the current gains;
* ``"differential-evolution"`` -- a population-based evolutionary heuristic (scipy), seeded;
* ``"genetic"`` -- a genetic algorithm proper (:mod:`hexakit.control.genetic`), seeded.

and two modes:

* ``"per_joint"`` -- the paper's: 18 searches, each joint's (kp, ki, kd) minimising its
  own f_ij; the result is a ``(6, 3)`` set of gains.
* ``"per_type"`` -- 9 gains, one (kp, ki, kd) per joint type shared by the six legs,
  minimising the sum Σ f_ij; the result is ``(3,)`` per type.

**The default is ``per_type``**, and :class:`~hexakit.control.pid.PIDGains`' defaults
come from it, for three measured reasons. The six legs of one joint type have the same
links and, in a symmetric gait, nearly the same load, so per-joint gains buy almost
nothing: started from the defaults, ``hexakit tune --per-joint --method genetic
--from-defaults --maxiter 40`` lowers the total IAE of the 2 s forward walk from 0.1044
to 0.1043 rad·s (−0.1 %; every f_ij by under 1 %). Per-type gains keep the
:class:`~hexakit.control.joints.JointBank`'s exact matrix path, which needs ``(3,)``
gains: 18 ms to simulate those 2 s, against 73 ms for ``(6, 3)`` gains, which go step by
step. And 9 numbers are easier to read, check and copy to a robot than 54.
``mode="per_joint"`` (``hexakit tune --per-joint``) is the paper's method, with the 18
f_ij before and after in :func:`joint_iae_table`; from the untuned start, on an equal
budget, it ends a little lower than per-type (``benchmarks/bench_tuning.py``).

**Why per-joint searches are independent.** The joints are coupled only through the
shared trajectory and the gravity load, and both are fixed before the simulation: the
targets θ_ijd come from the gait's IK and the load τ = Jᵀ·f from the targets (see
:func:`~hexakit.control.servo.stance_load_torque`). So f_ij depends on joint (i, j)'s
gains alone, and the genetic algorithm runs all 18 searches in lockstep: one simulation
of shape ``(S, 6, 3)`` scores S candidates of every joint (the PID and servo broadcast
over the leading population axis). scipy's optimisers own their loop, so in
``per_joint`` mode they run one joint after another, each simulating only its joint
(vectorised over differential evolution's population).

The cost is the IAE of tracking joint targets (from the gait and IK, held for each gait
tick) on the servo model, with or without the stance gravity load. The targets can be
any of the motions the robot makes (:data:`MOTIONS`, :func:`motion_targets`): forward,
backward, turning, crabbing, or a mix like the ``multi`` scene's run. Every search runs
on log10 of (kp, ki, kd), so gains spread over decades are searched evenly, inside
:data:`BOUNDS`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from hexakit.control import genetic
from hexakit.control.joints import JointBank
from hexakit.control.pid import PIDGains
from hexakit.control.servo import ServoModel
from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.gait.generator import GaitConfig, GaitGenerator
from hexakit.geometry import JOINT_NAMES, HexapodGeometry

FloatArray = NDArray[np.float64]
Method = Literal["nelder-mead", "differential-evolution", "genetic"]
Mode = Literal["per_type", "per_joint"]
METHODS: tuple[str, ...] = ("nelder-mead", "differential-evolution", "genetic")
MODES: tuple[str, ...] = ("per_type", "per_joint")

#: Where ``hexakit tune`` starts: a hand-picked, untuned set of gains. From here the
#: default command reproduces :class:`~hexakit.control.pid.PIDGains`' defaults.
UNTUNED_GAINS = PIDGains(kp=(20.0, 20.0, 20.0), ki=(40.0, 40.0, 40.0), kd=(0.3, 0.3, 0.3))

#: Search box, per gain, in the gains' units (N·m/rad, N·m/(rad·s), N·m·s/rad).
BOUNDS = {"kp": (0.5, 300.0), "ki": (0.1, 3000.0), "kd": (1e-3, 3.0)}
_LOG_LO = np.log10([BOUNDS["kp"][0], BOUNDS["ki"][0], BOUNDS["kd"][0]])
_LOG_HI = np.log10([BOUNDS["kp"][1], BOUNDS["ki"][1], BOUNDS["kd"][1]])


# ------------------------------------------------------------------ the motions
@dataclass(frozen=True)
class MotionSpeeds:
    """The speeds of the tuning motions: those the IWA walks at.

    ``control`` sits below the controllers and does not import them, so these mirror
    :class:`~hexakit.iwa.algorithm.IWAParams`' defaults; a test
    (``tests/iwa/test_registry.py``) holds the two equal.

    Attributes
    ----------
    speed_mps, reverse_speed_mps, sidestep_speed_mps : float, m/s
    turn_rate_radps : float, rad/s
    """

    speed_mps: float = 0.1
    reverse_speed_mps: float = 0.06
    sidestep_speed_mps: float = 0.05
    turn_rate_radps: float = 0.5


def motion_segments(
    name: str, speeds: MotionSpeeds | None = None
) -> tuple[tuple[MotionCommand, float], ...]:
    """The named motion as (command, share of the duration) segments.

    Speeds are the obstacle-avoidance controller's (:class:`MotionSpeeds`), so the
    tuning sees the motions the robot makes. ``"mixed"`` strings six of them together,
    one after another, as the ``multi`` scene's run does: forward, turn left, crab
    right, backward, turn right, crab left.

    Parameters
    ----------
    name : str
        One of :data:`MOTIONS`.
    speeds : MotionSpeeds, optional
    """
    p = speeds if speeds is not None else MotionSpeeds()
    one = {
        "forward": MotionCommand.forward(p.speed_mps),
        "backward": MotionCommand.backward(p.reverse_speed_mps),
        "turn-left": MotionCommand.turn_left(p.turn_rate_radps),
        "turn-right": MotionCommand.turn_right(p.turn_rate_radps),
        "crab-left": MotionCommand.crab_left(p.sidestep_speed_mps),
        "crab-right": MotionCommand.crab_right(p.sidestep_speed_mps),
    }
    if name in one:
        return ((one[name], 1.0),)
    if name == "mixed":
        order = ("forward", "turn-left", "crab-right", "backward", "turn-right", "crab-left")
        return tuple((one[k], 1.0 / len(order)) for k in order)
    raise InputError(f"motion must be one of {', '.join(MOTIONS)}; got {name!r}")


#: The motions :func:`motion_targets` knows, by name.
MOTIONS: tuple[str, ...] = (
    "forward",
    "backward",
    "turn-left",
    "turn-right",
    "crab-left",
    "crab-right",
    "mixed",
)


def motion_targets(
    geometry: HexapodGeometry,
    motion: str | Sequence[tuple[MotionCommand, float]] = "forward",
    duration_s: float = 2.0,
    gait_dt: float = 0.01,
    config: GaitConfig | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Joint targets of a motion: ``(T, 6, 3)`` rad and stance flags ``(T, 6)``, per gait tick.

    One gait generator walks the segments one after another from the neutral stance,
    slewing between commands as it does in a run.

    Parameters
    ----------
    geometry : HexapodGeometry
    motion : str or sequence of (MotionCommand, float)
        A name from :data:`MOTIONS`, or segments of (command, share of ``duration_s``);
        the shares are normalised to sum to 1.
    duration_s : float, s
        Length of the whole trajectory.
    gait_dt : float, s
        Gait tick.
    config : GaitConfig, optional

    Examples
    --------
    >>> from hexakit.geometry import phantomx
    >>> q, stance = motion_targets(phantomx(), "mixed", duration_s=0.6)
    >>> q.shape, stance.shape
    ((60, 6, 3), (60, 6))
    """
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"motion_targets: duration_s must be positive, got {duration_s!r}")
    if not (math.isfinite(gait_dt) and gait_dt > 0):
        raise InputError(f"motion_targets: gait_dt must be a positive time, got {gait_dt!r}")
    segments = motion_segments(motion) if isinstance(motion, str) else tuple(motion)
    if not segments or not all(
        isinstance(c, MotionCommand) and math.isfinite(w) and w > 0 for c, w in segments
    ):
        raise InputError(
            "motion_targets: motion must be a name or a non-empty sequence of "
            "(MotionCommand, positive share) pairs"
        )
    total = sum(w for _, w in segments)
    ticks = max(1, round(duration_s / gait_dt))
    # Tick counts per segment that add up to ``ticks`` (cumulative rounding).
    edges = np.round(np.cumsum([w / total for _, w in segments]) * ticks).astype(int)
    counts = np.diff(np.concatenate([[0], edges]))
    gait = GaitGenerator(geometry, config if config is not None else GaitConfig())
    outs = [
        gait.step(gait_dt, cmd)
        for (cmd, _), k in zip(segments, counts, strict=True)
        for _ in range(k)
    ]
    return np.array([o.joints for o in outs]), np.array([o.stance for o in outs])


def walking_targets(
    geometry: HexapodGeometry,
    command: MotionCommand | None = None,
    duration_s: float = 2.0,
    gait_dt: float = 0.01,
    config: GaitConfig | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Joint targets of one command: ``(T, 6, 3)`` rad and stance flags ``(T, 6)``, per gait tick.

    The default is the tripod gait walking forward at 0.1 m/s from the neutral stance.
    """
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"walking_targets: duration_s must be positive, got {duration_s!r}")
    cmd = command if command is not None else MotionCommand.forward(0.1)
    return motion_targets(geometry, ((cmd, 1.0),), duration_s, gait_dt, config)


# ------------------------------------------------------------------ the costs
def _substeps(gait_dt: float, servo_dt: float) -> int:
    n = round(gait_dt / servo_dt)
    if n < 1 or not math.isclose(n * servo_dt, gait_dt, rel_tol=1e-9):
        raise InputError(
            f"gait_dt ({gait_dt} s) must be a whole multiple of servo_dt ({servo_dt} s)"
        )
    return n


def _check_targets(
    targets: FloatArray, external_torque: FloatArray | None, where: str
) -> tuple[FloatArray, FloatArray | None]:
    q = np.asarray(targets, dtype=np.float64)
    if q.ndim != 3 or q.shape[1:] != (6, 3) or q.shape[0] < 1 or not np.all(np.isfinite(q)):
        raise InputError(
            f"{where}: targets must be finite joint angles of shape (T, 6, 3), got shape {q.shape}"
        )
    if external_torque is None:
        return q, None
    ext = np.asarray(external_torque, dtype=np.float64)
    if ext.shape != q.shape or not np.all(np.isfinite(ext)):
        raise InputError(
            f"{where}: external_torque must be finite torques of the targets' shape {q.shape}, "
            f"got shape {ext.shape}"
        )
    return q, ext


def _simulate(
    gains: PIDGains,
    targets: FloatArray,
    n: int,
    servo: ServoModel | None,
    servo_dt: float,
    external_torque: FloatArray | None,
) -> FloatArray:
    """f (rad·s) of every joint tracking ``targets`` ``(T, *J)``; gains broadcast against J.

    The joints start at the first target, at rest. Returns ``(*lead, *J)``.
    """
    bank = JointBank(gains, servo, servo_dt, shape=targets.shape[1:], track_iae=True)
    bank.reset(targets[0])
    for t, target in enumerate(targets):
        ext = 0.0 if external_torque is None else external_torque[t]
        bank.advance(target, n, ext)
    return np.asarray(bank.iae)


def joint_iae(
    gains: PIDGains,
    targets: FloatArray,
    gait_dt: float = 0.01,
    servo: ServoModel | None = None,
    servo_dt: float = 0.001,
    external_torque: FloatArray | None = None,
) -> FloatArray:
    """Eq. 11-12 per joint: the 18 costs f_ij = ∫|θ_ijd − θ_ij| dt, rad·s.

    Parameters
    ----------
    gains : PIDGains
        Per joint type ``(3,)``, per joint ``(6, 3)``, or with a leading population axis
        (``(S, 1, 3)`` or ``(S, 6, 3)``) to score S candidates at once.
    targets : (T, 6, 3) ndarray, rad
        Joint targets at the gait rate (see :func:`motion_targets`), held for each tick.
    gait_dt, servo_dt : float, s
        Gait tick and servo period; ``gait_dt`` is a whole multiple of ``servo_dt``.
    servo : ServoModel, optional
    external_torque : (T, 6, 3) ndarray, N·m, optional
        The load on each joint (see :func:`~hexakit.control.servo.stance_load_torque`).

    Returns
    -------
    (..., 6, 3) ndarray, rad·s
        f_ij, i = leg (axis -2), j = joint (axis -1). The joints start at the first
        target, at rest.
    """
    n = _substeps(gait_dt, servo_dt)
    q, ext = _check_targets(targets, external_torque, "joint_iae")
    return _simulate(gains, q, n, servo, servo_dt, ext)


def tracking_iae(
    gains: PIDGains,
    targets: FloatArray,
    gait_dt: float = 0.01,
    servo: ServoModel | None = None,
    servo_dt: float = 0.001,
    external_torque: FloatArray | None = None,
) -> FloatArray:
    """Total IAE Σ_ij f_ij (rad·s) of tracking ``targets`` ``(T, 6, 3)``.

    Gains shaped ``(S, 1, 3)`` or ``(S, 6, 3)`` evaluate S candidates at once and return
    ``(S,)``; plain gains return a 0-d array. See :func:`joint_iae`.
    """
    f = joint_iae(gains, targets, gait_dt, servo, servo_dt, external_torque)
    return np.asarray(f.sum(axis=(-2, -1)))


def joint_iae_table(before: FloatArray, after: FloatArray, title: str = "") -> str:
    """The 18 f_ij (Eq. 11) before and after tuning, as a plain-text table in mrad·s.

    Parameters
    ----------
    before, after : (6, 3) array_like, rad·s
        f_ij per leg (rows) and joint (coxa, femur, tibia).
    title : str
        A first line (what was tuned, on what).

    Examples
    --------
    >>> import numpy as np
    >>> print(joint_iae_table(np.full((6, 3), 0.01), np.full((6, 3), 0.004)))
    ... # doctest: +NORMALIZE_WHITESPACE
    f_ij = ∫|θ_ijd − θ_ij| dt (Eq. 11), mrad·s: before -> after
    leg              coxa              femur              tibia
    1         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    2         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    3         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    4         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    5         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    6         10.00 ->  4.00     10.00 ->  4.00     10.00 ->  4.00
    sum       60.00 -> 24.00     60.00 -> 24.00     60.00 -> 24.00
    total 180.00 -> 72.00 mrad·s (-60.0 %); joints that rose: 0 of 18
    """
    b = 1e3 * np.asarray(before, dtype=np.float64)
    a = 1e3 * np.asarray(after, dtype=np.float64)
    if b.shape != (6, 3) or a.shape != (6, 3):
        raise InputError(
            f"joint_iae_table: before and after must be (6, 3), got {b.shape} and {a.shape}"
        )

    def cell(x: float, y: float) -> str:
        return f"{x:8.2f} -> {y:5.2f}"

    lines = [title] if title else []
    lines.append("f_ij = ∫|θ_ijd − θ_ij| dt (Eq. 11), mrad·s: before -> after")
    lines.append("leg " + "".join(f"{name:>19}" for name in JOINT_NAMES))
    for i in range(6):
        lines.append(f"{i + 1:<4}" + "".join(f" {cell(b[i, j], a[i, j]):>18}" for j in range(3)))
    sb, sa = b.sum(axis=0), a.sum(axis=0)
    lines.append("sum " + "".join(f" {cell(sb[j], sa[j]):>18}" for j in range(3)))
    change = 100.0 * (a.sum() - b.sum()) / b.sum() if b.sum() > 0 else 0.0
    lines.append(
        f"total {b.sum():.2f} -> {a.sum():.2f} mrad·s ({change:+.1f} %); "
        f"joints that rose: {int(np.sum(a > b))} of 18"
    )
    return "\n".join(lines)


# ------------------------------------------------------------------ the tuner
@dataclass(frozen=True)
class TuningResult:
    """What a tuning run found."""

    gains: PIDGains
    """The best gains found: per joint type ``(3,)`` or, in ``per_joint`` mode, ``(6, 3)``."""
    iae_initial: float
    """Total IAE Σ f_ij of the starting gains, rad·s."""
    iae_final: float
    """Total IAE Σ f_ij of ``gains``, rad·s."""
    method: str
    evaluations: int
    """Candidates scored: sets of 9 gains scored by Σ f_ij (``per_type``), or one joint's
    (kp, ki, kd) scored by its f_ij (``per_joint``)."""
    seed: int | None
    mode: str = "per_type"
    joint_iae_initial: FloatArray | None = None
    """``(6, 3)``: f_ij of the starting gains, rad·s."""
    joint_iae_final: FloatArray | None = None
    """``(6, 3)``: f_ij of ``gains``, rad·s."""
    wall_time_s: float = 0.0
    """Time the search took, s (not counting the before and after evaluations)."""

    def table(self, title: str = "") -> str:
        """The 18 f_ij before and after, as :func:`joint_iae_table` prints them."""
        if self.joint_iae_initial is None or self.joint_iae_final is None:
            raise InputError("TuningResult.table: this result carries no per-joint IAE")
        return joint_iae_table(self.joint_iae_initial, self.joint_iae_final, title)


def _to_params(gains: PIDGains) -> FloatArray:
    """log10 (kp, ki, kd per type) as a (9,) vector, clipped to BOUNDS."""
    kp, ki, kd = (np.broadcast_to(a, (3,)) for a in gains.arrays())
    lo, hi = 10.0 ** _LOG_LO.repeat(3), 10.0 ** _LOG_HI.repeat(3)
    return np.asarray(np.log10(np.clip(np.concatenate([kp, ki, kd]), lo, hi)))


def _from_params(x: FloatArray, template: PIDGains) -> PIDGains:
    """Parameters (9, ...) = log10 (kp, ki, kd per type) → gains of shape (..., 1, 3)."""
    g = 10.0 ** np.asarray(x, dtype=np.float64)
    if g.ndim == 1:
        return PIDGains(
            tuple(g[0:3].tolist()),
            tuple(g[3:6].tolist()),
            tuple(g[6:9].tolist()),
            template.derivative_filter_s,
        )
    pop = g.T.reshape(-1, 3, 3)  # (S, gain, type)
    return PIDGains(
        pop[:, 0, None, :], pop[:, 1, None, :], pop[:, 2, None, :], template.derivative_filter_s
    )


def _per_joint(gains: PIDGains) -> PIDGains:
    """``gains`` broadcast to explicit ``(6, 3)`` arrays."""
    try:
        kp, ki, kd = (np.broadcast_to(a, (6, 3)).copy() for a in gains.arrays())
    except ValueError:
        raise InputError(
            "tune_gains: initial gains must be scalars, (3,) per joint type or (6, 3) per "
            f"joint, got shapes {[np.shape(a) for a in gains.arrays()]}"
        ) from None
    return PIDGains(kp, ki, kd, gains.derivative_filter_s)


def _joint_params(gains: PIDGains) -> FloatArray:
    """log10 (kp, ki, kd) of every joint as (18, 3), clipped to BOUNDS."""
    g = np.stack([np.asarray(a) for a in _per_joint(gains).arrays()], axis=-1)  # (6, 3, 3)
    return np.asarray(np.clip(np.log10(g.reshape(18, 3)), _LOG_LO, _LOG_HI))


def _joint_gains(x: FloatArray, template: PIDGains) -> PIDGains:
    """log10 (kp, ki, kd) of shape (..., 3) → gains shaped like ``x[..., 0]``."""
    g = 10.0 ** np.asarray(x, dtype=np.float64)
    return PIDGains(g[..., 0], g[..., 1], g[..., 2], template.derivative_filter_s)


def tune_gains(
    targets: FloatArray,
    *,
    method: Method = "differential-evolution",
    mode: Mode = "per_type",
    initial: PIDGains | None = None,
    seed: int | None = 0,
    maxiter: int = 30,
    popsize: int = 6,
    gait_dt: float = 0.01,
    servo: ServoModel | None = None,
    servo_dt: float = 0.001,
    external_torque: FloatArray | None = None,
) -> TuningResult:
    """Tune the PID gains to minimise the IAE (Eq. 11) of tracking ``targets``.

    Parameters
    ----------
    targets : (T, 6, 3) ndarray, rad
        Joint targets at the gait rate (see :func:`motion_targets`).
    method : "differential-evolution", "nelder-mead" or "genetic"
    mode : "per_type" or "per_joint"
        9 gains (per joint type) minimising Σ f_ij, or each joint's 3 gains minimising
        its own f_ij (module docstring).
    initial : PIDGains, optional
        Starting gains (Nelder-Mead's start; the first member of the populations).
        Default: :class:`~hexakit.control.pid.PIDGains`' defaults.
    seed : int, optional
        Seed of the generator (differential evolution, genetic); a seed gives the same run.
    maxiter : int
        Generations (differential evolution, genetic) or iterations (Nelder-Mead), per
        search: in ``per_joint`` mode each of the 18 searches gets ``maxiter``.
    popsize : int
        Population per parameter (differential evolution, genetic): ``popsize × 9``
        candidates per type search, ``popsize × 3`` per joint search.
    gait_dt, servo_dt : float, s
    servo : ServoModel, optional
    external_torque : (T, 6, 3) ndarray, N·m, optional
        The gravity load (see :func:`~hexakit.control.servo.stance_load_torque`).

    Returns
    -------
    TuningResult
        Never worse than the start: a search that does not improve hands back the
        starting gains (in ``per_joint`` mode, joint by joint, so no f_ij rises).
    """
    if method not in METHODS:
        raise InputError(f"tune_gains: method must be one of {', '.join(METHODS)}; got {method!r}")
    if mode not in MODES:
        raise InputError(f"tune_gains: mode must be one of {', '.join(MODES)}; got {mode!r}")
    for name, value in (("maxiter", maxiter), ("popsize", popsize)):
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 1:
            raise InputError(f"tune_gains: {name} must be a whole number >= 1, got {value!r}")
    n = _substeps(gait_dt, servo_dt)
    q, ext = _check_targets(targets, external_torque, "tune_gains")
    start = initial if initial is not None else PIDGains()
    start_joints = _per_joint(start)
    if mode == "per_type":
        if np.shape(start.arrays()[0]) not in ((), (3,)):
            raise InputError(
                "tune_gains: mode 'per_type' needs initial gains per joint type (3,), "
                f"got kp of shape {np.shape(start.arrays()[0])}"
            )
        f0 = _simulate(start, q, n, servo, servo_dt, ext)
    else:
        f0 = _simulate(start_joints, q, n, servo, servo_dt, ext)
    t0 = time.perf_counter()
    if mode == "per_type":
        x, evaluations = _search_per_type(
            method, start, q, n, servo, servo_dt, ext, seed, maxiter, popsize
        )
        t_search = time.perf_counter() - t0
        gains = _from_params(x, start)
        f1 = _simulate(gains, q, n, servo, servo_dt, ext)
        if f1.sum() > f0.sum():  # never hand back something worse than the start
            gains, f1 = start, f0
    else:
        xj, evaluations = _search_per_joint(
            method, start_joints, q, n, servo, servo_dt, ext, seed, maxiter, popsize
        )
        t_search = time.perf_counter() - t0
        found = _joint_gains(xj.reshape(6, 3, 3), start)
        f_found = _simulate(found, q, n, servo, servo_dt, ext)
        better = f_found <= f0  # joint by joint: never let an f_ij rise
        kp, ki, kd = (
            np.where(better, a, b)
            for a, b in zip(found.arrays(), start_joints.arrays(), strict=True)
        )
        gains = PIDGains(kp, ki, kd, start.derivative_filter_s)
        f1 = np.where(better, f_found, f0)
    return TuningResult(
        gains,
        float(f0.sum()),
        float(f1.sum()),
        method,
        evaluations,
        seed,
        mode,
        np.asarray(f0),
        np.asarray(f1),
        t_search,
    )


def _search_per_type(
    method: str,
    start: PIDGains,
    q: FloatArray,
    n: int,
    servo: ServoModel | None,
    servo_dt: float,
    ext: FloatArray | None,
    seed: int | None,
    maxiter: int,
    popsize: int,
) -> tuple[FloatArray, int]:
    """One search over log10 of the 9 gains; returns the best parameters and evaluations."""
    lo, hi = _LOG_LO.repeat(3), _LOG_HI.repeat(3)
    x0 = _to_params(start)
    evaluations = 0

    def cost(x: FloatArray) -> FloatArray:  # x (9,) or (9, S)
        nonlocal evaluations
        x = np.clip(x, lo[:, None] if x.ndim == 2 else lo, hi[:, None] if x.ndim == 2 else hi)
        evaluations += 1 if x.ndim == 1 else x.shape[1]
        f = _simulate(_from_params(x, start), q, n, servo, servo_dt, ext)
        return np.asarray(f.sum(axis=(-2, -1)))

    if method == "genetic":
        res = genetic.minimise(
            lambda pop: cost(pop[0].T)[None, :],
            lo,
            hi,
            population=popsize * 9,
            generations=maxiter,
            initial=x0,
            seed=seed,
        )
        return res.x[0], evaluations
    return _scipy_search(
        method, cost, x0, lo, hi, maxiter, popsize, np.random.default_rng(seed)
    ), evaluations


def _search_per_joint(
    method: str,
    start: PIDGains,
    q: FloatArray,
    n: int,
    servo: ServoModel | None,
    servo_dt: float,
    ext: FloatArray | None,
    seed: int | None,
    maxiter: int,
    popsize: int,
) -> tuple[FloatArray, int]:
    """18 searches over log10 (kp, ki, kd) of each joint; returns (18, 3) and evaluations."""
    x0 = _joint_params(start)  # (18, 3), joint k = 3·leg + type
    evaluations = 0
    if method == "genetic":

        def cost_all(pop: FloatArray) -> FloatArray:  # (18, S, 3) → (18, S)
            nonlocal evaluations
            evaluations += pop.shape[0] * pop.shape[1]
            x = pop.transpose(1, 0, 2).reshape(-1, 6, 3, 3)  # (S, leg, type, gain)
            f = _simulate(_joint_gains(x, start), q, n, servo, servo_dt, ext)  # (S, 6, 3)
            return np.asarray(f.reshape(-1, 18).T)

        res = genetic.minimise(
            cost_all,
            _LOG_LO,
            _LOG_HI,
            problems=18,
            population=popsize * 3,
            generations=maxiter,
            initial=x0,
            seed=seed,
        )
        return res.x, evaluations

    rng = np.random.default_rng(seed)  # one generator, drawn from by the joints in turn
    best = np.empty((18, 3))
    for k in range(18):
        leg, joint = divmod(k, 3)
        qk = q[:, leg, joint]
        ek = None if ext is None else ext[:, leg, joint]

        def cost(x: FloatArray, qk: FloatArray = qk, ek: FloatArray | None = ek) -> FloatArray:
            nonlocal evaluations
            lo = _LOG_LO[:, None] if x.ndim == 2 else _LOG_LO
            hi = _LOG_HI[:, None] if x.ndim == 2 else _LOG_HI
            x = np.clip(x, lo, hi)
            evaluations += 1 if x.ndim == 1 else x.shape[1]
            return _simulate(_joint_gains(x.T, start), qk, n, servo, servo_dt, ek)

        best[k] = _scipy_search(method, cost, x0[k], _LOG_LO, _LOG_HI, maxiter, popsize, rng)
    return best, evaluations


def _scipy_search(
    method: str,
    cost: Callable[[FloatArray], FloatArray],
    x0: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    maxiter: int,
    popsize: int,
    rng: np.random.Generator,
) -> FloatArray:
    """scipy's differential evolution (vectorised, seeded) or Nelder-Mead from ``x0``."""
    from scipy import optimize

    if method == "differential-evolution":
        init = rng.uniform(lo, hi, size=(popsize * len(x0), len(x0)))
        init[0] = x0
        res = optimize.differential_evolution(
            cost,  # (D, S) → (S,): the whole population in one simulation
            list(zip(lo, hi, strict=True)),
            maxiter=maxiter,
            init=init,
            rng=rng,
            vectorized=True,
            updating="deferred",
            polish=False,
            tol=1e-6,
        )
    else:
        res = optimize.minimize(
            lambda x: float(cost(x)),
            x0,
            method="Nelder-Mead",
            options={"maxiter": maxiter, "xatol": 1e-3, "fatol": 1e-6},
        )
    return np.asarray(np.clip(res.x, lo, hi))
