"""Argument checking shared by the public functions (private).

One policy everywhere: a value outside the documented domain raises ``ValueError``
naming the argument and showing the first offending value, e.g.
``ValueError: d must be positive, got -1.0``.
"""
from __future__ import annotations

import numpy as np


def _first(bad: np.ndarray, a: np.ndarray):
    return a[bad].flat[0] if a.ndim else a[()]


def as_float(x, name: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a real number or array of them, got {x!r}") from exc
    return a


def check_not_nan(a: np.ndarray, name: str) -> None:
    bad = np.isnan(a)
    if bad.any():
        raise ValueError(f"{name} must not be NaN, got {_first(bad, a)}")


def check_dimension(x, name: str = "d") -> np.ndarray:
    """d: finite and > 0."""
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = ~(a > 0)
    if bad.any():
        raise ValueError(f"{name} must be positive, got {_first(bad, a)}")
    bad = ~np.isfinite(a)
    if bad.any():
        raise ValueError(f"{name} must be finite, got {_first(bad, a)}")
    return a


def check_nonnegative(x, name: str, allow_inf: bool = True) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = a < 0
    if bad.any():
        raise ValueError(f"{name} must be non-negative, got {_first(bad, a)}")
    if not allow_inf:
        bad = ~np.isfinite(a)
        if bad.any():
            raise ValueError(f"{name} must be finite, got {_first(bad, a)}")
    return a


def check_positive(x, name: str, allow_inf: bool = False) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = ~(a > 0)
    if bad.any():
        raise ValueError(f"{name} must be positive, got {_first(bad, a)}")
    if not allow_inf:
        bad = ~np.isfinite(a)
        if bad.any():
            raise ValueError(f"{name} must be finite, got {_first(bad, a)}")
    return a


def check_finite(x, name: str) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = ~np.isfinite(a)
    if bad.any():
        raise ValueError(f"{name} must be finite, got {_first(bad, a)}")
    return a


def scalar_or_array(out: np.ndarray):
    """Return a 0-d result as a numpy scalar, like a ufunc."""
    return out[()] if out.ndim == 0 else out
