"""Input checks shared by the array functions: shape and finiteness, with clear messages."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexakit.errors import InputError

_SMALL = 4096
"""Up to this many entries, ``isfinite(a).all()`` is the quicker check (fewer calls); above
it, one sum (NaN or infinity make it non-finite) saves a pass over a boolean mask."""


def as_float_array(
    x: ArrayLike, name: str, where: str, trailing: tuple[int, ...]
) -> NDArray[np.float64]:
    """``x`` as a float64 array whose last axes are ``trailing``, every entry finite.

    Raises
    ------
    InputError
        Wrong trailing shape, or NaN/infinity (the message gives the first bad index).
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{where}: {name} must be an array of numbers, got {x!r}") from exc
    k = len(trailing)
    if a.ndim < k or a.shape[a.ndim - k :] != trailing:
        want = "(..., " + ", ".join(str(t) for t in trailing) + ")"
        raise InputError(f"{where}: {name} must have shape {want}, got shape {a.shape}")
    if a.size <= _SMALL:  # the loop's (6, 3) arrays: one mask, no error-state context
        finite = bool(np.isfinite(a).all())
    else:  # one reduction is the fast path; only a failed check pays for the full mask
        with np.errstate(over="ignore", invalid="ignore"):  # huge finite entries may overflow
            finite = math.isfinite(np.add.reduce(a, axis=None))
    if not finite:
        bad = ~np.isfinite(a)
        if bad.any():
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            raise InputError(f"{where}: {name} must be finite; {name}{list(idx)} is {a[idx]!r}")
    return a
