"""Input validation and content hashing shared by the environment fields.

Every check raises :class:`auvopt.errors.InvalidInput` with one message that names the
offending value and the limit it breaks.
"""

from __future__ import annotations

import hashlib

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.errors import InvalidInput
from auvopt.waypoint import finite_number as finite  # the waypoints' check, same messages

__all__ = [
    "as_axis",
    "as_grid",
    "as_points",
    "as_times",
    "digest",
    "finite",
    "nonnegative",
    "optional_finite",
    "positive",
    "readonly",
]

FloatArray = NDArray[np.float64]


def optional_finite(name: str, value: object) -> float | None:
    """``None`` or :func:`finite` of ``value``."""
    return None if value is None else finite(name, value)


def nonnegative(name: str, value: object) -> float:
    """A finite float ``>= 0``."""
    out = finite(name, value)
    if out < 0.0:
        raise InvalidInput(f"{name} must be >= 0, got {out:g}")
    return out


def positive(name: str, value: object) -> float:
    """A finite float ``> 0``."""
    out = finite(name, value)
    if out <= 0.0:
        raise InvalidInput(f"{name} must be > 0, got {out:g}")
    return out


def readonly(a: FloatArray) -> FloatArray:
    """A read-only float64 copy of ``a``."""
    out = np.array(a, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


def _float_array(name: str, value: ArrayLike) -> FloatArray:
    """``value`` as a float64 array; InvalidInput if it is not numeric."""
    try:
        out = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInput(f"{name} must be an array of real numbers, got {value!r}") from exc
    return out


def _all_finite(name: str, a: FloatArray) -> None:
    bad = ~np.isfinite(a)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InvalidInput(
            f"{name} must be finite: {int(bad.sum())} non-finite entries, "
            f"first at index {first} = {a[first]}")


def as_axis(name: str, value: ArrayLike) -> FloatArray:
    """A read-only 1-D grid axis: finite, at least 2 points, strictly increasing."""
    a = _float_array(name, value)
    if a.ndim != 1 or a.size < 2:
        raise InvalidInput(f"{name} must be a 1-D axis of >= 2 points, got shape {a.shape}")
    _all_finite(name, a)
    steps = np.diff(a)
    if not (steps > 0.0).all():
        i = int(np.argmin(steps > 0.0))
        raise InvalidInput(
            f"{name} must be strictly increasing: {name}[{i + 1}]={a[i + 1]:g} "
            f"<= {name}[{i}]={a[i]:g}")
    return readonly(a)


def as_grid(name: str, value: ArrayLike, shape: tuple[int, ...]) -> FloatArray:
    """A read-only finite array of exactly ``shape`` (the lengths of the grid axes)."""
    a = _float_array(name, value)
    if a.shape != shape:
        raise InvalidInput(f"{name} must have shape {shape} (the grid axes), got {a.shape}")
    _all_finite(name, a)
    return readonly(a)


def as_points(value: ArrayLike, dim: int, name: str = "points") -> FloatArray:
    """Finite query points of shape ``(n, dim)``."""
    a = _float_array(name, value)
    if a.ndim != 2 or a.shape[1] != dim:
        raise InvalidInput(f"{name} must have shape (n, {dim}), got {a.shape}")
    _all_finite(name, a)
    return a


def as_times(value: ArrayLike, n: int) -> FloatArray:
    """Finite query times ``t`` [s] broadcast to shape ``(n,)``; ``t`` is a scalar or ``(n,)``."""
    a = _float_array("t", value)
    if a.ndim == 0:
        a = np.full(n, float(a))
    elif a.shape != (n,):
        raise InvalidInput(f"t must be a scalar or have shape ({n},), got {a.shape}")
    _all_finite("t", a)
    return a


def digest(*arrays: FloatArray) -> str:
    """SHA-1 hex digest of the shapes and float64 bytes of ``arrays`` (content key)."""
    h = hashlib.sha1()
    for a in arrays:
        h.update(repr(a.shape).encode())
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()
