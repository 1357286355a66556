r"""One 3-joint leg (paper Table 1): forward kinematics, analytic inverse kinematics
(Eq. 4-10), the Jacobian, reach and joint limits, and the workspace.

Conventions
-----------
The leg frame is the DH base frame of Table 1: origin on the coxa axis, z up along it,
x outward along the leg when θ1 = 0, y completing a right-handed frame. Seen from the
side, in the vertical plane of the leg (after the coxa has turned it by θ1)::

                        knee
                         o                 θ2 > 0 lifts the femur above horizontal
                   Lf  /  \                θ3 < 0 bends the tibia down (knee up)
                     /     \  Lt
     coxa axis    θ2        \
        |   Lc    /          \
        o--------o            \            z
        |  coxa   femur joint  \           ^
        |                       * foot     |
                                           +--> x (outward, θ1 = 0)

    point names, body contact to tip:  coxa (frame origin) -> femur joint -> knee -> foot
    T_a_b is the pose of frame b in frame a; points are (x, y, z) in metres.

With every angle zero the leg is straight and horizontal: the foot is at
(Lc + Lf + Lt, 0, 0).

The sign of θ3, and the paper's Eq. 3
-------------------------------------
Multiplying out Eq. 1-2 with Table 1 gives

    x = cos θ1 · (Lc + Lf cos θ2 + Lt cos(θ2 + θ3))
    y = sin θ1 · (Lc + Lf cos θ2 + Lt cos(θ2 + θ3))
    z = Lf sin θ2 + Lt sin(θ2 + θ3)

The paper prints θ2 − θ3 in its Eq. 3, which holds only if the tibia angle is measured
the other way round. hexakit follows Table 1 and Eq. 1 exactly (θ2 + θ3); the paper's
own inverse kinematics, Eq. 4-10, agree with this, not with the printed Eq. 3. A
tibia angle θ3' in the printed convention is ``-θ3`` here.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit._validate import as_float_array
from hexakit.errors import JointLimitError, UnreachableError
from hexakit.geometry import JOINT_NAMES, LegGeometry

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: Slack on the cosine-law arguments of Eq. 8 and 10: a target this close to the edge
#: of the reach (about 1e-11 m for a PhantomX leg) counts as on it, not beyond it.
REACH_TOLERANCE = 1e-9

Links = float | FloatArray
"""Link lengths, metres: one float for a leg, or an array with one per leg (broadcasting
against the points' leading axes) for several legs in one call."""


def leg_fk(q: ArrayLike, geometry: LegGeometry) -> FloatArray:
    """Foot position of one leg from its joint angles (Table 1 + Eq. 1-2, closed form).

    Parameters
    ----------
    q : (..., 3) array_like, radians
        Joint angles (θ1 coxa, θ2 femur, θ3 tibia), Table-1 convention.
    geometry : LegGeometry
        Link lengths Lc, Lf, Lt.

    Returns
    -------
    (..., 3) ndarray, metres, leg frame
        The foot (x, y, z). Equals the translation of the DH chain product of Table 1.

    Raises
    ------
    InputError
        ``q`` is not ``(..., 3)`` or holds NaN/infinity.

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import LegGeometry
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> leg_fk([0.0, 0.0, 0.0], leg).round(6)
    array([0.256, 0.   , 0.   ])
    >>> leg_fk([0.0, 0.0, -np.pi / 2], leg).round(6)     # tibia straight down
    array([ 0.118,  0.   , -0.138])
    """
    qa = as_float_array(q, "q", "leg_fk", (3,))
    return _leg_fk(qa, geometry.coxa, geometry.femur, geometry.tibia)


def _leg_fk(qa: FloatArray, lc: Links, lf: Links, lt: Links) -> FloatArray:
    """:func:`leg_fk` on a validated ``(..., 3)`` float array, no checks.

    ``lc, lf, lt`` are the link lengths (metres): floats, or arrays broadcasting against
    ``qa[..., 0]`` (one leg per row: the robot's six legs in one call).
    """
    t1 = qa[..., 0]
    t2 = qa[..., 1]
    t23 = t2 + qa[..., 2]
    r = lf * np.cos(t2)
    r += lt * np.cos(t23)
    r += lc
    out = np.empty(qa.shape)
    np.multiply(np.cos(t1), r, out=out[..., 0])
    np.multiply(np.sin(t1), r, out=out[..., 1])
    z = out[..., 2]
    np.multiply(lf, np.sin(t2), out=z)
    z += lt * np.sin(t23)
    return out


def leg_points(q: ArrayLike, geometry: LegGeometry) -> FloatArray:
    """The four named points of the leg: coxa, femur joint, knee, foot.

    Parameters
    ----------
    q : (..., 3) array_like, radians
        Joint angles.
    geometry : LegGeometry

    Returns
    -------
    (..., 4, 3) ndarray, metres, leg frame
        Rows are the coxa (the origin), the femur joint, the knee and the foot: the
        origins of DH frames 0...3.
    """
    qa = as_float_array(q, "q", "leg_points", (3,))
    return _leg_points(qa, geometry.coxa, geometry.femur, geometry.tibia)


def _leg_points(qa: FloatArray, lc: Links, lf: Links, lt: Links) -> FloatArray:
    """:func:`leg_points` on a validated ``(..., 3)`` float array, no checks; the link
    lengths broadcast as in :func:`_leg_fk` (the six legs of a robot in one call)."""
    t2 = qa[..., 1]
    t23 = t2 + qa[..., 2]
    r = np.empty((*qa.shape[:-1], 3))  # distance from the coxa axis: femur joint, knee, foot
    z = np.empty_like(r)
    r[..., 0] = lc
    femur_r = lf * np.cos(t2)
    np.add(lc, femur_r, out=r[..., 1])
    # The foot summed as _leg_fk sums it, (Lf cos θ2 + Lt cos(θ2 + θ3)) + Lc: the last row
    # is leg_fk's foot to the bit (robot_points' feet are robot_fk's).
    np.add(femur_r, lt * np.cos(t23), out=r[..., 2])
    r[..., 2] += lc
    z[..., 0] = 0.0
    np.multiply(lf, np.sin(t2), out=z[..., 1])
    np.add(z[..., 1], lt * np.sin(t23), out=z[..., 2])
    pts = np.zeros((*qa.shape[:-1], 4, 3))
    np.multiply(np.cos(qa[..., 0:1]), r, out=pts[..., 1:, 0])
    np.multiply(np.sin(qa[..., 0:1]), r, out=pts[..., 1:, 1])
    pts[..., 1:, 2] = z
    return pts


def _reach_distance(p: FloatArray, geometry: LegGeometry) -> FloatArray:
    """L of Eq. 9: distance from the femur joint to the foot, metres."""
    h = np.hypot(p[..., 0], p[..., 1]) - geometry.coxa
    return np.asarray(np.hypot(h, p[..., 2]))


def _unreachable_message(p: FloatArray, idx: tuple[int, ...], geometry: LegGeometry) -> str:
    point = ", ".join(_metres(v) for v in p[idx])
    dist = float(_reach_distance(p[idx], geometry))
    lo, hi = geometry.reach_range
    where = f"p{list(idx)}" if idx else "p"
    return (
        f"leg_ik: foot target {where} = ({point}) m is out of reach: its distance from the "
        f"femur joint is L = {_metres(dist)} m, and the reachable range is "
        f"[{lo:.4f}, {hi:.4f}] m (|Lf - Lt| <= L <= Lf + Lt, L > 0)"
    )


def _metres(v: float) -> str:
    """A length for a message: 4 decimals, or 4 significant digits when huge."""
    return f"{v:.4f}" if abs(v) < 1e6 else f"{v:.4g}"


def leg_ik(p: ArrayLike, geometry: LegGeometry, *, check_limits: bool = False) -> FloatArray:
    """Joint angles that put the foot at ``p``: the paper's Eq. 4-10, knee up.

    With L1 = √(x² + y²) the horizontal reach and Zoffset = z the signed height of the
    foot (negative below the coxa joint)::

        θ1 = atan2(y, x)                                  (4)
        θ2 = q1 + q2                                      (5)
        θ3 = Φ − π                                        (6)
        q1 = atan2(Zoffset, L1 − Lc)                      (7)
        q2 = acos((Lf² + L² − Lt²) / (2·Lf·L))            (8)
        L  = √(Zoffset² + (L1 − Lc)²)                     (9)
        Φ  = acos((Lf² + Lt² − L²) / (2·Lf·Lt))           (10)

    Eq. 4 is printed as tan⁻¹(X / Y); in the Table-1 frame it is atan2(y, x). This is the
    knee-up solution, θ3 ∈ [−π, 0], with the foot outward of the coxa axis; θ2 is
    wrapped into (−π, π].

    Parameters
    ----------
    p : (..., 3) array_like, metres, leg frame
        Foot targets.
    geometry : LegGeometry
    check_limits : bool, default False
        Also require every angle within the geometry's joint limits and raise
        :class:`JointLimitError` otherwise. With False, angles past a limit are
        returned as computed; ask :func:`within_limits` to test them.

    Returns
    -------
    (..., 3) ndarray, radians
        (θ1, θ2, θ3).

    Raises
    ------
    UnreachableError
        A target's L (Eq. 9) is outside [|Lf − Lt|, Lf + Lt] or zero; the message names
        the first such point by its index in the batch.
    JointLimitError
        ``check_limits`` and a solution past a joint limit (names the joint and leg).
    InputError
        ``p`` is not ``(..., 3)`` or holds NaN/infinity.

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import LegGeometry
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> np.degrees(leg_ik([0.118, 0.0, -0.138], leg)).round(6)
    array([  0.,   0., -90.])
    >>> leg_ik([0.5, 0.0, 0.0], leg)
    Traceback (most recent call last):
    ...
    hexakit.errors.UnreachableError: leg_ik: foot target p = (0.5000, 0.0000, 0.0000) m is out of
    reach: its distance from the femur joint is L = 0.4480 m, and the reachable range is ...
    """
    pa = as_float_array(p, "p", "leg_ik", (3,))
    return _leg_ik(pa, geometry, check_limits)


def _leg_ik(pa: FloatArray, geometry: LegGeometry, check_limits: bool = False) -> FloatArray:
    """:func:`leg_ik` on an already validated ``(..., 3)`` float array."""
    if pa.ndim == 1:  # one point: work on a batch of one, so that every temporary is an array
        try:
            one: FloatArray = _leg_ik(pa[None, :], geometry, check_limits)[0]
            return one
        except UnreachableError as exc:
            raise type(exc)(
                str(exc).replace("p[0] = ", "p = ").replace("point [0]", "the point")
            ) from None
    h, L_sq, cos_phi = _reach_terms(pa, geometry.coxa, geometry.femur, geometry.tibia)
    if pa.size:
        worst = float(np.abs(cos_phi).max())
        if not worst <= 1.0 + REACH_TOLERANCE or float(L_sq.min()) <= 0.0:
            bad = ~_solvable(L_sq, cos_phi)
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            raise UnreachableError(_unreachable_message(pa, idx, geometry))
    out = _ik_angles(pa, h, L_sq, cos_phi, geometry.femur, geometry.tibia)
    if check_limits:
        _raise_if_past_limits(out, geometry)
    return out


def _reach_terms(
    pa: FloatArray, lc: Links, lf: Links, lt: Links
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The reach of Eq. 9-10 for feet ``pa`` (..., 3), leg frame, no checks.

    Returns L1 − Lc (m), L² (m², Eq. 9) and the argument of Eq. 10 (cos Φ); a target
    is solvable where |cos Φ| ≤ 1 + :data:`REACH_TOLERANCE` and L² > 0.
    """
    x, y, z = pa[..., 0], pa[..., 1], pa[..., 2]
    h = np.hypot(x, y)  # L1
    h -= lc  # L1 - Lc
    with np.errstate(over="ignore"):  # a far point: L² = inf, refused as out of reach
        L_sq = h * h
        L_sq += z * z  # L², Eq. 9
    cos_phi = (lf * lf + lt * lt) - L_sq
    cos_phi *= 1.0 / (2.0 * lf * lt)  # the argument of Eq. 10
    return h, L_sq, cos_phi


def _solvable(L_sq: FloatArray, cos_phi: FloatArray) -> BoolArray:
    """Where Eq. 8-10 have a solution (the foot within reach): see :func:`_reach_terms`."""
    ok: BoolArray = (np.abs(cos_phi) <= 1.0 + REACH_TOLERANCE) & (L_sq > 0.0)
    return ok


def _ik_angles(
    pa: FloatArray, h: FloatArray, L_sq: FloatArray, cos_phi: FloatArray, lf: Links, lt: Links
) -> FloatArray:
    """Eq. 4-8 and 10: the knee-up angles from :func:`_reach_terms` (whose ``L_sq`` and
    ``cos_phi`` it overwrites). A target out of reach gives the angles of the nearest
    edge of the reach (the cosines are clipped); the caller decides what to do."""
    out = np.empty(pa.shape)
    theta1, theta2, theta3 = out[..., 0], out[..., 1], out[..., 2]
    np.arctan2(pa[..., 1], pa[..., 0], out=theta1)  # Eq. 4
    _clip_unit(cos_phi)
    np.arccos(cos_phi, out=theta3)  # Φ, Eq. 10
    theta3 -= math.pi  # Eq. 6

    L = np.sqrt(L_sq)  # Eq. 9
    cos_q2 = L_sq
    cos_q2 += lf * lf - lt * lt
    cos_q2 /= L
    cos_q2 *= 1.0 / (2.0 * lf)  # the argument of Eq. 8
    _clip_unit(cos_q2)
    np.arctan2(pa[..., 2], h, out=theta2)  # q1, Eq. 7
    theta2 += np.arccos(cos_q2)  # θ2 = q1 + q2, Eq. 5
    if pa.size and float(theta2.max()) > math.pi:
        theta2[theta2 > math.pi] -= 2.0 * math.pi
    return out


def _leg_ik_reach(
    pa: FloatArray,
    lc: Links,
    lf: Links,
    lt: Links,
    reach_sq: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, BoolArray]:
    """The knee-up IK of ``pa`` (..., 3) without raising: (angles, reachable).

    Reachable: solvable, and with ``reach_sq`` = (lo², hi²) also lo² ≤ L² ≤ hi² (m²).
    The angles are NaN where the target is not solvable. No input checks."""
    h, L_sq, cos_phi = _reach_terms(pa, lc, lf, lt)
    solvable = _solvable(L_sq, cos_phi)
    ok = solvable if reach_sq is None else solvable & (L_sq >= reach_sq[0]) & (L_sq <= reach_sq[1])
    everywhere = bool(solvable.all())
    if not everywhere:
        L_sq[~solvable] = 1.0  # any positive L: those angles are replaced by NaN below
    q = _ik_angles(pa, h, L_sq, cos_phi, lf, lt)
    if not everywhere:
        q[~solvable] = np.nan
    return q, ok


def _clip_unit(a: FloatArray) -> None:
    """Clip ``a`` into [-1, 1] in place (rounding at the edge of the reach)."""
    np.maximum(a, -1.0, out=a)
    np.minimum(a, 1.0, out=a)


def reachable(p: ArrayLike, geometry: LegGeometry, *, check_limits: bool = False) -> BoolArray:
    """Which foot targets :func:`leg_ik` can solve, without raising.

    Parameters
    ----------
    p : (..., 3) array_like, metres, leg frame
    geometry : LegGeometry
    check_limits : bool, default False
        Also require the knee-up solution to be within the joint limits.

    Returns
    -------
    (...) bool ndarray
        True where |Lf − Lt| ≤ L ≤ Lf + Lt and L > 0 (and, with ``check_limits``, the
        solution is within the limits).

    Examples
    --------
    >>> from hexakit.geometry import LegGeometry
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> reachable([[0.15, 0.0, -0.09], [0.4, 0.0, 0.0]], leg)
    array([ True, False])
    """
    pa = as_float_array(p, "p", "reachable", (3,))
    _, L_sq, cos_phi = _reach_terms(pa, geometry.coxa, geometry.femur, geometry.tibia)
    ok = _solvable(L_sq, cos_phi)
    if check_limits and np.any(ok):
        safe = np.where(ok[..., None], pa, _a_reachable_point(geometry))
        ok &= within_limits(leg_ik(safe, geometry), geometry)
    return ok


def _a_reachable_point(geometry: LegGeometry) -> FloatArray:
    """A foot target every leg can reach: the tibia at right angles to a level femur."""
    return np.array([geometry.coxa + geometry.femur, 0.0, -geometry.tibia])


def within_limits(q: ArrayLike, geometry: LegGeometry) -> BoolArray:
    """True where every joint angle of ``q`` (..., 3) radians is within its limits (inclusive).

    >>> import numpy as np
    >>> from hexakit.geometry import LegGeometry
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> within_limits([[0.0, 0.5, -1.5], [0.0, 0.5, 0.3]], leg)     # θ3 > 0: knee down
    array([ True, False])
    """
    qa = as_float_array(q, "q", "within_limits", (3,))
    lim = geometry.limits
    return np.asarray(np.all((qa >= lim[:, 0]) & (qa <= lim[:, 1]), axis=-1))


def _raise_if_past_limits(q: FloatArray, geometry: LegGeometry) -> None:
    lim = geometry.limits
    past = (q < lim[:, 0]) | (q > lim[:, 1])
    if np.any(past):
        first = tuple(int(i) for i in np.argwhere(past)[0])
        idx, j = first[:-1], first[-1]
        where = f"point {list(idx)}" if idx else "the point"
        lo, hi = np.degrees(lim[j])
        raise JointLimitError(
            f"leg_ik: {where} needs the {JOINT_NAMES[j]} at {math.degrees(q[first]):.2f} deg, "
            f"past its limits [{lo:.1f}, {hi:.1f}] deg"
        )


def leg_jacobian(q: ArrayLike, geometry: LegGeometry) -> FloatArray:
    """The analytic Jacobian ∂p/∂q of :func:`leg_fk`.

    With r = Lc + Lf cos θ2 + Lt cos(θ2 + θ3) and s = Lf sin θ2 + Lt sin(θ2 + θ3)::

        J = [[-sin θ1 · r,  -cos θ1 · s,  -cos θ1 · Lt sin(θ2+θ3)],
             [ cos θ1 · r,  -sin θ1 · s,  -sin θ1 · Lt sin(θ2+θ3)],
             [ 0,            Lf cos θ2 + Lt cos(θ2+θ3),  Lt cos(θ2+θ3)]]

    Parameters
    ----------
    q : (..., 3) array_like, radians
    geometry : LegGeometry

    Returns
    -------
    (..., 3, 3) ndarray
        Row i is foot coordinate i (m, leg frame), column j joint j (rad): the foot
        velocity is ``J @ q_dot`` (m/s), and a joint velocity for a foot velocity ``v``
        is ``numpy.linalg.solve(J, v)`` away from singular poses (straight leg,
        foot on the coxa axis).

    Examples
    --------
    >>> import numpy as np
    >>> from hexakit.geometry import LegGeometry
    >>> leg = LegGeometry(0.052, 0.066, 0.138)
    >>> J = leg_jacobian([0.0, 0.0, -np.pi / 2], leg)
    >>> (J @ [1.0, 0.0, 0.0]).round(6)        # coxa turning at 1 rad/s: foot moves along +y
    array([0.   , 0.118, 0.   ])
    """
    qa = as_float_array(q, "q", "leg_jacobian", (3,))
    t1, t2 = qa[..., 0], qa[..., 1]
    t23 = t2 + qa[..., 2]
    c1, s1 = np.cos(t1), np.sin(t1)
    lt_c23 = geometry.tibia * np.cos(t23)
    lt_s23 = geometry.tibia * np.sin(t23)
    r = geometry.coxa + geometry.femur * np.cos(t2) + lt_c23
    s = geometry.femur * np.sin(t2) + lt_s23
    J = np.zeros((*qa.shape[:-1], 3, 3))
    J[..., 0, 0] = -s1 * r
    J[..., 1, 0] = c1 * r
    J[..., 0, 1] = -c1 * s
    J[..., 1, 1] = -s1 * s
    J[..., 2, 1] = r - geometry.coxa
    J[..., 0, 2] = -c1 * lt_s23
    J[..., 1, 2] = -s1 * lt_s23
    J[..., 2, 2] = lt_c23
    return J


def sample_workspace(
    geometry: LegGeometry, n: int, rng: np.random.Generator
) -> tuple[FloatArray, FloatArray]:
    """Sample the leg's workspace: random joint angles within the limits, and their feet.

    Joint angles are drawn uniformly within the limits; poses whose foot lies on or
    behind the coxa axis (where the outward IK solution is a different pose) are
    dropped, so every returned foot is one :func:`leg_ik` maps back to its angles.

    Parameters
    ----------
    geometry : LegGeometry
    n : int
        Number of joint-angle draws (> 0). Fewer points come back: for the PhantomX leg
        about a quarter of the draws fold the foot behind the coxa axis.
    rng : numpy.random.Generator
        The only source of randomness.

    Returns
    -------
    q : (m, 3) ndarray, radians
    p : (m, 3) ndarray, metres, leg frame
        ``m <= n`` foot positions, ``p = leg_fk(q)``.
    """
    if n <= 0:
        raise ValueError(f"sample_workspace: n must be a positive count, got {n}")
    lim = geometry.limits
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 3))
    p = leg_fk(q, geometry)
    r = (
        geometry.coxa
        + geometry.femur * np.cos(q[:, 1])
        + geometry.tibia * np.cos(q[:, 1] + q[:, 2])
    )
    keep = r > 1e-6
    return q[keep], p[keep]
