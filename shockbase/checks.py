"""Argument checks: one policy for the whole toolkit.

A value outside its documented domain raises :class:`~shockbase.errors.InputError` (a
``ValueError``) whose message names the argument, says what is allowed and shows the
value, e.g. ``phi must be a number in (0, 1), got 1.5``. ``where`` prefixes the message
with the place the value came from (``"scene.toml: "``, ``"effects.hopping."``).

Scalars (scenes, engines, command lines): :func:`real`, :func:`integer`, :func:`choice`,
:func:`boolean`. Arrays (theory, fitting; broadcast like ufuncs): :func:`as_float`,
:func:`check_not_nan`, :func:`check_positive`, :func:`check_nonnegative`,
:func:`check_finite`, :func:`check_dimension`, :func:`as_1d`, :func:`positive_finite`.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InputError

__all__ = ["real", "integer", "choice", "boolean", "as_float", "check_not_nan", "broadcast",
           "check_dimension", "check_nonnegative", "check_positive", "check_finite",
           "scalar_or_array", "as_1d", "positive_finite", "short_repr"]


# ---- scalars -----------------------------------------------------------------------
def _range_text(lo, hi, lo_open, hi_open):
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    if lo is not None:
        if lo == 0 and lo_open:
            return "positive"
        return f"{'>' if lo_open else '>='} {lo:g}"
    if hi is not None:
        return f"{'<' if hi_open else '<='} {hi:g}"
    return ""


def real(value, name, *, lo=None, hi=None, lo_open=False, hi_open=False, finite=True,
         where="") -> float:
    """`value` as a float, checked: a real number (not a bool or a string), finite unless
    ``finite=False``, and inside the bounds (``lo_open``/``hi_open`` exclude them)."""
    rng = _range_text(lo, hi, lo_open, hi_open)
    want = "a number" + (f" {rng}" if rng else "") + (" and finite" if finite and
                                                      hi is None else "")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    v = float(value)
    if math.isnan(v) or (finite and math.isinf(v)):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    return v


def integer(value, name, *, lo=None, hi=None, where="") -> int:
    """`value` as an int: a whole number given as an integer (``2``, not ``2.0`` or
    ``1.7`` or ``"2"``), inside [lo, hi]."""
    rng = _range_text(lo, hi, False, False)
    want = "a whole number" + (f" {rng}" if rng else "")
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    v = int(value)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise InputError(f"{where}{name} must be {want}, got {value!r}")
    return v


def choice(value, name, choices, where=""):
    """`value` if it is one of `choices` (compared with ==)."""
    if value not in tuple(choices):
        raise InputError(f"{where}{name} must be one of "
                         f"{', '.join(repr(c) for c in choices)}; got {value!r}")
    return value


def boolean(value, name, where="") -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{where}{name} must be true or false, got {value!r}")
    return bool(value)


# ---- arrays (theory, fitting) -----------------------------------------------------
def _first(bad: np.ndarray, a: np.ndarray):
    return a[bad].flat[0] if a.ndim else a[()]


def as_float(x, name: str) -> np.ndarray:
    """`x` as a float64 array; what cannot be one (a string, None, a ragged list) is an
    InputError naming the argument."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise InputError(f"{name} must be a real number or array of them, got "
                         f"{short_repr(x)}") from None
    return a


def short_repr(x) -> str:
    text = repr(x)
    return text if len(text) <= 60 else text[:57] + "..."


def check_not_nan(a: np.ndarray, name: str) -> None:
    bad = np.isnan(a)
    if bad.any():
        raise InputError(f"{name} must not be NaN, got {_first(bad, a)}")


def _check_finite_array(a, name):
    bad = ~np.isfinite(a)
    if bad.any():
        raise InputError(f"{name} must be finite, got {_first(bad, a)}")


def check_dimension(x, name: str = "d") -> np.ndarray:
    """d: finite and > 0."""
    return check_positive(x, name)


def check_nonnegative(x, name: str, allow_inf: bool = True) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = a < 0
    if bad.any():
        raise InputError(f"{name} must be non-negative, got {_first(bad, a)}")
    if not allow_inf:
        _check_finite_array(a, name)
    return a


def check_positive(x, name: str, allow_inf: bool = False) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    bad = ~(a > 0)
    if bad.any():
        raise InputError(f"{name} must be positive, got {_first(bad, a)}")
    if not allow_inf:
        _check_finite_array(a, name)
    return a


def check_finite(x, name: str) -> np.ndarray:
    a = as_float(x, name)
    check_not_nan(a, name)
    _check_finite_array(a, name)
    return a


def scalar_or_array(out: np.ndarray):
    """Return a 0-d result as a numpy scalar, like a ufunc."""
    return out[()] if out.ndim == 0 else out


def as_1d(name, x) -> np.ndarray:
    """A one-dimensional float array (a scalar becomes length 1)."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a sequence of numbers ({exc})") from None
    if a.ndim == 0:
        a = a[None]
    if a.ndim != 1:
        raise InputError(f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def positive_finite(name, a) -> None:
    bad = ~(np.isfinite(a) & (a > 0))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name} must be positive and finite; {name}[{i}] = {float(a[i])!r}"
                         + (f" ({int(bad.sum())} bad entries)" if bad.sum() > 1 else ""))


def broadcast(*arrays, names="the arguments"):
    """np.broadcast_arrays of `arrays`; shapes that do not broadcast are an InputError
    naming `names` and the shapes."""
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(str(np.shape(a)) for a in arrays)
        raise InputError(f"{names} must broadcast to one shape, got shapes {shapes}") \
            from None
