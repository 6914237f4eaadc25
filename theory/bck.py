"""The BCK integral ``F_d(y) = int_0^y x^{d/2} e^x dx`` and its inverse.

Paper: Eq. (6), ``t/t0 = F_d(R/R0)``. See :mod:`theory` for conventions.

Forward direction
-----------------
``F_d(y) = y^s e^y g_s(y)`` (``s = d/2``) with the scaled integral
``g_s(y) = int_0^y e^{-u} (1 - u/y)^s du`` in (0, 1), :func:`bck_time_scaled`.

* ``d = 2`` (elementary): ``F_2 = (y - 1) e^y + 1``, so ``g = (y + expm1(-y))/y``;
  used for ``y >= 1/2`` where the subtraction loses at most a factor ~5.
* ``d = 1`` (Dawson): ``F_1 = sqrt(y) e^y - (sqrt(pi)/2) erfi(sqrt(y))
  = e^y [sqrt(y) - D(sqrt(y))]``, so ``g = 1 - D(sqrt y)/sqrt y`` with ``D`` Dawson's
  function (``scipy.special.dawsn``, never ``erfi``, which overflows); used for ``y >= 1``.
* ``d = 3``: integration by parts, ``F_3 = y^{3/2} e^y - (3/2) F_1``, i.e.
  ``g_{3/2} = 1 - (3/2) g_{1/2}/y``; used for ``y >= 2``.
* Below those thresholds the closed forms cancel (``F_1`` is a difference of two
  numbers ~ sqrt(y) whose difference is ~ y^{3/2}); there, and for every other real
  ``d > 0``, Kummer's all-positive series ``g = y e^{-y} sum_k y^k/(k! (s+k+1))`` is
  summed; for ``y >= 40 + d`` the asymptotic series of g (exact for even d).

Inverse direction
-----------------
Halley iteration on ``ln F_d(y) = ln tau`` in ``v = ln y``, started from the short-time
series (``ln tau < 1.5``) or the large-time series, in a numba kernel (module
``theory._kernels``). The residual is formed as ``ln(F_d(y)/tau)`` from a product of
correctly rounded factors when tau is representable and < e, otherwise as
``(y - ln tau) + s ln y + ln g``; either way its absolute error is a few ulp of the
terms, which gives relative error < 1e-15 in y. The inverse never uses the closed forms,
so round trips test two independent implementations against each other.
"""
from __future__ import annotations

import numpy as np
from scipy import special

from . import _kernels
from shockbase.checks import (
    broadcast,
    check_dimension,
    check_nonnegative,
    check_not_nan,
    as_float,
    scalar_or_array,
)

__all__ = [
    "bck_time",
    "bck_log_time",
    "bck_time_scaled",
    "bck_radius",
    "bck_radius_from_log_tau",
    "CONVENTIONS",
]

CONVENTIONS = """
    Conventions: ``y = R/R0`` is the dimensionless radius and ``tau = t/t0`` the
    dimensionless time, with ``R0 = 2/(N(1-r^2))`` and
    ``1/t0 = sqrt(E0 [N(1-r^2)]^(d+2) / (rho0 Omega_d 2^(d+1)))`` as defined under
    Eq. (6) (see :func:`theory.bck_scales`); ``d`` is the dimension, any
    real ``d > 0`` (``d = 1, 2, 3`` use the closed forms). Arguments are converted to
    float64 arrays and broadcast against each other like a numpy ufunc; a 0-d result
    is returned as a numpy scalar.
    Domain policy: NaN anywhere, a negative argument where none is allowed, or
    ``d <= 0`` or infinite ``d`` raise ``ValueError`` naming the argument
    (``"d must be positive, got -1.0"``). Limits are returned, not raised:
    ``F_d(0) = 0``, ``F_d(inf) = inf``, the inverse of 0 is 0 and of inf is inf.
    No RuntimeWarning is emitted for any finite input.
"""


def _doc(f):
    f.__doc__ = (f.__doc__ or "").replace("{conventions}", CONVENTIONS.strip("\n"))
    return f


# --------------------------------------------------------------------------- forward
_NSER = 34  # terms of the Kummer series used below y = 2 (2^34/34! ~ 6e-29)


def _g_series(y: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Kummer series for g_s(y), all terms positive; for 0 <= y <= 2."""
    term = np.ones_like(y)
    acc = 1.0 / (s + 1.0)
    for k in range(1, _NSER):
        term = term * y / k
        acc = acc + term / (s + k + 1.0)
    return y * np.exp(-y) * acc


def _g_d1(y: np.ndarray) -> np.ndarray:
    """g_{1/2}(y) = 1 - D(sqrt y)/sqrt y for y >= 1."""
    z = np.sqrt(y)
    return 1.0 - special.dawsn(z) / z


def _g_scaled(y: np.ndarray, s: np.ndarray) -> np.ndarray:
    """g_s(y) for finite y > 0 (validated, broadcast, 1-d arrays)."""
    out = np.empty_like(y)
    done = np.zeros(y.shape, dtype=bool)
    for sval, ythr in ((1.0, 0.5), (0.5, 1.0), (1.5, 2.0)):
        m = s == sval
        if not m.any():
            continue
        big = m & (y >= ythr)
        small = m & ~big
        yb = y[big]
        if sval == 1.0:
            out[big] = (yb + np.expm1(-yb)) / yb
        elif sval == 0.5:
            out[big] = _g_d1(yb)
        else:
            out[big] = 1.0 - 1.5 * _g_d1(yb) / yb
        out[small] = _g_series(y[small], s[small])
        done |= m
    rest = ~done
    if rest.any():
        tmp = np.empty(int(rest.sum()))
        _kernels.g_scaled_vec(y[rest], s[rest], tmp)
        out[rest] = tmp
    return out


def _prepare_y(y, d):
    y = check_nonnegative(y, "y")
    d = check_dimension(d)
    y, d = broadcast(y, d, names="y and d")
    return y, 0.5 * d


@_doc
def bck_time_scaled(y, d):
    """Scaled BCK integral ``g_d(y) = F_d(y) e^{-y} y^{-d/2}`` (like ``erfcx``).

    ``g = int_0^y e^{-u} (1 - u/y)^{d/2} du``, increasing from ``g(0) = 0``
    (``g ~ y/(d/2+1)``) to ``g(inf) = 1`` (``g ~ 1 - (d/2)/y``); dimensionless.
    Also ``d ln F_d/dy = 1/g``.

    Parameters
    ----------
    y : array_like, y >= 0
    d : array_like, d > 0

    {conventions}
    """
    yb, s = _prepare_y(y, d)
    shape = yb.shape
    yf, sf = yb.ravel(), s.ravel()
    out = np.zeros(yf.shape)
    fin = (yf > 0) & np.isfinite(yf)
    out[np.isinf(yf)] = 1.0
    if fin.any():
        out[fin] = _g_scaled(yf[fin], sf[fin])
    return scalar_or_array(out.reshape(shape))


@_doc
def bck_log_time(y, d):
    """``ln tau = ln F_d(y)``, the log of Eq. (6)'s right-hand side.

    Finite for every finite ``y > 0`` (no overflow: ``ln tau = y + (d/2) ln y + ln g``),
    ``-inf`` at ``y = 0``, ``inf`` at ``y = inf``. Relative error <= 1e-13 against
    50-digit mpmath except within ~1e-3 of the zero of ``ln tau`` (``tau = 1``, near
    ``y ~ 1``), where the function is ill-conditioned and the error is absolute,
    a few 1e-16.

    Parameters
    ----------
    y : array_like, y >= 0 (dimensionless radius R/R0)
    d : array_like, d > 0

    Returns
    -------
    log_tau : ndarray or float, ln(t/t0)

    {conventions}
    """
    yb, s = _prepare_y(y, d)
    shape = yb.shape
    yf, sf = yb.ravel(), s.ravel()
    out = np.empty(yf.shape)
    out[yf == 0] = -np.inf
    out[np.isinf(yf)] = np.inf
    fin = (yf > 0) & np.isfinite(yf)
    if fin.any():
        yy, ss = yf[fin], sf[fin]
        g = _g_scaled(yy, ss)
        out[fin] = yy + ss * np.log(yy) + np.log(g)
    return scalar_or_array(out.reshape(shape))


@_doc
def bck_time(y, d):
    """``tau = F_d(y) = int_0^y x^{d/2} e^x dx`` -- Eq. (6) (``t/t0`` as a
    function of ``R/R0``).

    Computed as ``g * e^{y/2} * (y^{d/2} e^{y/2})`` from the scaled integral, so it does
    not overflow before the result does: ``tau`` exceeds the float64 range once
    ``ln tau > 709.78`` (``y ~ 706`` for d = 2), and is then returned as ``inf`` without
    a warning; use :func:`bck_log_time` there. Relative error <= 1e-13 (a few ulp)
    against 50-digit mpmath. ``d = 1, 2, 3`` use the closed forms (module docstring).

    Parameters
    ----------
    y : array_like, y >= 0 (dimensionless radius R/R0)
    d : array_like, d > 0

    Returns
    -------
    tau : ndarray or float, t/t0

    {conventions}
    """
    yb, s = _prepare_y(y, d)
    shape = yb.shape
    yf, sf = yb.ravel(), s.ravel()
    out = np.zeros(yf.shape)
    out[np.isinf(yf)] = np.inf
    fin = (yf > 0) & np.isfinite(yf)
    if fin.any():
        yy, ss = yf[fin], sf[fin]
        g = _g_scaled(yy, ss)
        with np.errstate(over="ignore", under="ignore"):
            logt = yy + ss * np.log(yy) + np.log(g)
            ok = logt < 709.0
            h = np.exp(0.5 * np.where(ok, yy, 0.0))
            yp = np.where(ok, yy, 1.0) ** ss
            res = np.where(ok, (g * h) * (yp * h), np.inf)
        out[fin] = res
    return scalar_or_array(out.reshape(shape))


# --------------------------------------------------------------------------- inverse
_TINY = 2.3e-308  # below this exp(alpha) is subnormal; the kernel then uses alpha only


def _invert(alpha: np.ndarray, tau: np.ndarray, s: np.ndarray) -> np.ndarray:
    out = np.empty(alpha.shape)
    _kernels.invert_vec(
        np.ascontiguousarray(alpha), np.ascontiguousarray(tau), np.ascontiguousarray(s), out
    )
    return out


@_doc
def bck_radius(tau, d):
    """``y = R/R0`` solving ``F_d(y) = tau`` -- the inverse of Eq. (6).

    Relative error <= 1e-13 against 50-digit mpmath for ``1e-300 <= tau <= 1.8e308``
    (a numba kernel; the measured error and speed: docs/theory.md, "Accuracy and cost
    of the inversion", from ``benchmarks/theory_inversion.py``). ``tau = 0`` gives 0
    (``R(0) = 0``, the integral's lower limit), ``tau = inf`` gives ``inf``; subnormal
    tau are accepted. For tau beyond the float64 range use
    :func:`bck_radius_from_log_tau`.

    Parameters
    ----------
    tau : array_like, tau >= 0 (dimensionless time t/t0)
    d : array_like, d > 0

    Returns
    -------
    y : ndarray or float, R/R0

    {conventions}
    """
    tau = check_nonnegative(tau, "tau")
    d = check_dimension(d)
    tau, d = broadcast(tau, d, names="tau and d")
    shape = tau.shape
    tf, sf = tau.ravel(), 0.5 * d.ravel()
    out = np.zeros(tf.shape)
    out[np.isinf(tf)] = np.inf
    fin = (tf > 0) & np.isfinite(tf)
    if fin.any():
        t = tf[fin]
        alpha = np.log(t)
        out[fin] = _invert(alpha, np.where(t > _TINY, t, 0.0), sf[fin])
    return scalar_or_array(out.reshape(shape))


@_doc
def bck_radius_from_log_tau(log_tau, d):
    """``y = R/R0`` solving ``ln F_d(y) = log_tau`` -- Eq. (6) in log form,
    for times far beyond the float64 range of tau (tested up to ``log_tau = 1e6`` and
    beyond; any finite value works).

    Relative error <= 1e-13 against 50-digit mpmath, where ``log_tau`` is taken as exact.
    ``log_tau = -inf`` gives 0, ``+inf`` gives ``inf``; for ``log_tau`` below about
    ``-708 (d/2 + 1)`` the result underflows to 0 (and is subnormal just above).

    Parameters
    ----------
    log_tau : array_like, ln(t/t0), any real
    d : array_like, d > 0

    Returns
    -------
    y : ndarray or float, R/R0

    {conventions}
    """
    a = as_float(log_tau, "log_tau")
    check_not_nan(a, "log_tau")
    d = check_dimension(d)
    a, d = broadcast(a, d, names="log_tau and d")
    shape = a.shape
    af, sf = a.ravel(), 0.5 * d.ravel()
    out = np.zeros(af.shape)
    out[af == np.inf] = np.inf
    # y ~ exp[(log_tau + ln(s+1))/(s+1)] underflows to 0 below -800 (s+1); the kernel's
    # double-double exponent would overflow there (NaN at log_tau = -2e300)
    fin = np.isfinite(af) & (af >= -800.0 * (sf + 1.0))
    if fin.any():
        al = af[fin]
        with np.errstate(over="ignore", under="ignore"):
            tau = np.where((al > -708.0) & (al < 1.0), np.exp(np.clip(al, -708.0, 1.0)), 0.0)
        out[fin] = _invert(al, tau, sf[fin])
    return scalar_or_array(out.reshape(shape))
