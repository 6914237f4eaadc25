"""Numba kernels behind :mod:`theory.bck` (private).

Everything here works with the *scaled* BCK integral

    g_s(y) = F_d(y) e^{-y} y^{-s} = int_0^y e^{-u} (1 - u/y)^s du,   s = d/2,

which lies in (0, 1), is increasing, behaves like y/(s+1) for small y and like
1 - s/y + s(s-1)/y^2 - ... for large y. Working with g instead of F_d avoids both the
overflow of e^y and the cancellation of the closed forms:

* ``y < 40 + 2 s``: Kummer's form g = y e^{-y} sum_k y^k / (k! (s+k+1)) -- every term
  positive, so no cancellation, relative error a few ulp;
* otherwise the asymptotic series sum_k (-1)^k s(s-1)...(s-k+1) y^{-k}, summed until the
  terms fall below 1e-17 (it terminates for integer s); the neglected exponentially
  small part is O(e^{-y}) < 5e-18 there.

The inversion solves ln F_d(y) = alpha by Halley's method in v = ln y. In that
variable f(v) = ln F_d(e^v) is increasing and convex (f'(v) = y/g, and y/g is increasing
because g/y = int_0^1 e^{-yt}(1-t)^s dt decreases), so Newton/Halley iterations cannot
run away; started from the asymptotic series they converge in 1-4 steps.

No fastmath (inf and NaN must keep their IEEE meaning). ``cache=True``: the first call
in a fresh environment compiles for ~1-2 s, later processes load the cached machine code.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# Below this alpha = ln(tau) start from the short-time series, above from the large-time one.
ALPHA_SWITCH = 1.5
# Halley steps below this (in ln y) leave an error ~ step^3, far below round-off.
STEP_TOL = 2e-6
MAX_ITER = 40


@njit(cache=True)
def g_scaled(y, s):
    """g_s(y) for finite y > 0, s > 0 (see module docstring)."""
    if y < 40.0 + 2.0 * s and y > 700.0:
        # large d: the terms y^k / k! below overflow where exp(-y) underflows (found as
        # NaN at d = 707, y = 746); each term is formed in logs instead
        # (the terms are a Poisson weight e^-y y^k / k!: only k within 40 sqrt(y) of y
        # count, relative to the sum)
        ly = math.log(y)
        width = 40.0 * math.sqrt(y) + 40.0
        k = max(0.0, math.floor(y - width))
        acc = 0.0
        while True:
            c = math.exp(k * ly - math.lgamma(k + 1.0) - y) / (s + k + 1.0)
            acc += c
            k += 1.0
            if k > y + width and c < 1e-17 * acc:
                break
        return y * acc
    if y < 40.0 + 2.0 * s:
        term = 1.0
        acc = 1.0 / (s + 1.0)
        k = 0
        while k < 100000:
            k += 1
            term *= y / k
            c = term / (s + k + 1.0)
            acc += c
            if c < 1e-17 * acc:
                break
        return y * math.exp(-y) * acc
    acc = 1.0
    t = 1.0
    prev = 2.0
    k = 0
    while k < 1000:
        k += 1
        t *= -(s - k + 1.0) / y
        at = abs(t)
        if at == 0.0 or at > prev:  # terminated (integer s) or started to diverge
            break
        acc += t
        if at < 1e-17:
            break
        prev = at
    return acc


@njit(cache=True)
def g_scaled_vec(y, s, out):
    for i in range(y.size):
        out[i] = g_scaled(y[i], s[i])


@njit(cache=True)
def _two_sum(a, b):
    x = a + b
    bv = x - a
    av = x - bv
    return x, (a - av) + (b - bv)


@njit(cache=True)
def _split(a):
    c = 134217729.0 * a  # 2^27 + 1
    hi = c - (c - a)
    return hi, a - hi


@njit(cache=True)
def _two_prod(a, b):
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    err = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    return p, err


@njit(cache=True)
def short_time_q(alpha, s):
    """q = exp[(alpha + ln(s+1))/(s+1)] with the exponent carried in double-double, so
    that large |alpha| does not turn the argument's rounding into a relative error."""
    sp1 = s + 1.0
    hi, lo = _two_sum(alpha, math.log(sp1))
    w = hi / sp1
    p, perr = _two_prod(w, sp1)
    wlo = ((hi - p) - perr + lo) / sp1
    return math.exp(w) * (1.0 + wlo)


@njit(cache=True)
def invert_one(alpha, tau, s):
    """y with ln F_d(y) = alpha. ``tau`` is exp(alpha) when that is a normal float
    (it is then used for an exact-ratio residual at small tau), else 0."""
    sp1 = s + 1.0
    use_tau = tau > 2.3e-308 and alpha < 1.0
    if alpha < ALPHA_SWITCH:
        if use_tau:
            q = (sp1 * tau) ** (1.0 / sp1)
        else:
            q = short_time_q(alpha, s)
        b1 = -1.0 / (s + 2.0)
        b2 = (3.0 * s + 8.0) / (2.0 * (s + 2.0) ** 2 * (s + 3.0))
        if q < 1e-10:
            # y = q (1 + b1 q + b2 q^2 + ...) is then exact to round-off, but q from
            # tau**(1/(s+1)) carries the rounding of the exponent 1/(s+1) times |ln tau|;
            # with tau known, one exact-ratio Newton step below removes it.
            y = q * (1.0 + q * (b1 + q * b2))
            if not use_tau:
                return y
        else:
            y = q / (1.0 - b1 * q)
    elif s > 1.5 and s * math.log(alpha) >= 0.5 * alpha:
        # the large-alpha series below needs s ln(alpha) small against alpha: for large
        # d (d = 1254 at alpha = 8) it started Newton at y ~ 4e5 for a root near 1 and
        # ended in NaN. Here F ~ e^y y^(s+1) / (s+1+y) is solved for v = ln y instead,
        # from the right (the root of (s+1) v = alpha + ln(s+1)), where Newton on this
        # convex increasing function converges monotonically; d <= 3 as before
        v = (alpha + math.log(sp1)) / sp1
        for _k in range(100):
            ey = math.exp(v)
            h = ey + sp1 * v - math.log(sp1 + ey) - alpha
            dv = h / (ey + sp1 - ey / (sp1 + ey))
            v -= dv
            if abs(dv) < 1e-6:
                break
        y = math.exp(v)
    else:
        la = math.log(alpha)
        e = 1.0 / alpha
        y = alpha - s * la + e * (s * s * la + s) + e * e * (
            0.5 * s**3 * la * la + (s * s - s**3) * la + s - 1.5 * s * s
        )
        if y <= 0.0:
            y = 0.5 * alpha
    for _it in range(MAX_ITER):
        g = g_scaled(y, s)
        if use_tau:
            delta = math.log(g * (y**s / tau) * math.exp(y))
        else:
            delta = (y - alpha) + s * math.log(y) + math.log(g)
        # f(v) = ln F(e^v):  f' = y/g,  f''/f' = 1 - y g'/g,  g' = 1 - g (1 + s/y)
        gp = 1.0 - g * (1.0 + s / y)
        step = delta * (g / y)
        den = 1.0 - 0.5 * step * (1.0 - y * gp / g)
        if den > 0.5:
            step = step / den
        if step > 30.0:
            step = 30.0
        elif step < -30.0:
            step = -30.0
        y = y * math.exp(-step)
        if abs(step) < STEP_TOL:
            break
    return y


@njit(cache=True)
def invert_vec(alpha, tau, s, out):
    for i in range(alpha.size):
        out[i] = invert_one(alpha[i], tau[i], s[i])


def warm_up() -> None:
    """Compile (or load from cache) the kernels."""
    a = np.array([0.5, 5.0])
    invert_vec(a, np.exp(a), np.array([1.0, 1.0]), np.empty(2))
    g_scaled_vec(a, np.array([1.0, 1.0]), np.empty(2))
