"""Symbolic (sympy) derivation of the BCK asymptotic series.

This module *derives* the series that :mod:`theory.asymptotics` evaluates numerically.
The numeric module holds a hard-coded table of coefficients (so that importing
``theory`` does not need a sympy run); the test-suite re-runs the derivation here and
checks that the table agrees with it exactly (rational arithmetic).

Notation (as everywhere in :mod:`theory`): ``y = R/R0`` the dimensionless radius,
``tau = t/t0`` the dimensionless time, ``d`` the dimension, ``s = d/2``, and
``F_d(y) = int_0^y x^s e^x dx = tau``  (Eq. (6) of the paper).

Large time (Eq. (7))
-------------------------------------
Write ``alpha = ln tau``, ``L = ln alpha``, ``eps = 1/alpha``. Integrating by parts,
``F_d(y) = y^s e^y g(y)`` with ``g(y) ~ sum_k (-1)^k s(s-1)...(s-k+1) y^(-k)``, so
``alpha = y + s ln y + ln g(y)``. Putting ``y = alpha + delta`` gives the fixed point

    delta = -s L - s ln(1 + eps delta) - ln g(alpha (1 + eps delta)),

which, iterated with truncation at ``eps^N``, gains one order of ``eps`` per pass and
yields ``y = alpha - s L + sum_{n>=1} eps^n P_n(L)`` where ``P_n`` is a polynomial of
degree ``n`` in ``L`` whose coefficients are polynomials in ``s`` with rational
coefficients. Through ``n = 1``::

    y = alpha - s L + (s^2 L + s)/alpha + O(L^2/alpha^2)

so in the paper's form ``R/R0 = alpha [1 - (d/2) L/alpha + (d^2/4) L/alpha^2 +
(d/2)/alpha^2 + ...]``. The paper prints ``(d/2) L/alpha^2``; that equals ``(d^2/4)``
only for ``d = 2`` (the BCK experiment) -- see :func:`paper_discrepancy`.

Short time (Eq. (8))
-------------------------------------
With ``q = [(s+1) tau]^(1/(s+1)) = [(d+2) tau/2]^(2/(d+2))``, ``(s+1) F_d(y) =
y^(s+1) G(y)``, ``G(y) = sum_k (s+1) y^k / (k! (s+1+k))``, so ``q = y G(y)^(1/(s+1))``
and series reversion gives ``y = q [1 + sum_{n>=1} b_n(s) q^n]``, ``b_n`` rational in
``s``; ``b_1 = -1/(s+2)``.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp
from sympy import QQ
from sympy.polys.fields import field
from sympy.polys.rings import ring

s, L, eps, q = sp.symbols("s L epsilon q")

__all__ = [
    "large_time_coefficients",
    "large_time_series",
    "short_time_coefficients",
    "paper_discrepancy",
    "s",
    "L",
    "eps",
    "q",
]

# The algebra runs in sympy's sparse polynomial rings (exact rationals): the same
# truncated fixed-point iteration with generic ``sp.Expr`` objects takes minutes, here
# it takes a fraction of a second, so the tests can afford to re-derive everything.


def _truncate(p, idx: int, order: int):
    """Drop every monomial whose exponent of generator ``idx`` exceeds ``order``."""
    return p.ring({m: c for m, c in p.items() if m[idx] <= order})


def _log1p_series(z, idx: int, order: int):
    """ln(1+z) for z = O(generator idx), truncated at that generator**order."""
    out = z.ring(0)
    zk = z.ring(1)
    for k in range(1, order + 1):
        zk = _truncate(zk * z, idx, order)
        out += QQ((-1) ** (k + 1), k) * zk
    return out


@lru_cache(maxsize=None)
def large_time_coefficients(nmax: int = 4) -> dict[tuple[int, int], sp.Expr]:
    """Coefficients ``c[(n, j)]`` (polynomials in ``s = d/2``) of the large-time series

        y = alpha - s ln(alpha) + sum_{n=1}^{nmax} sum_{j=0}^{n} c[(n, j)] L^j / alpha^n

    with ``L = ln alpha``. Keys ``(0, 1)`` (value ``-s``) and ``(0, 0)`` (value 0) are
    included for completeness. Derived by truncated fixed-point iteration (see module
    docstring), exact rational arithmetic.
    """
    N = int(nmax)
    R, rs, rL, re_ = ring("s,L,eps", QQ)
    E = 2  # index of eps
    delta = -rs * rL
    for _ in range(N + 1):
        z = re_ * delta  # y = alpha (1 + z)
        geo, zm = R(0), R(1)  # 1/(1+z)
        for _m in range(N + 1):
            geo += zm
            zm = _truncate(-zm * z, E, N)
        u = _truncate(re_ * geo, E, N)  # 1/y
        gm1, uk, fall = R(0), R(1), R(1)  # g(y) - 1 = sum (-1)^k s^(k falling) u^k
        for k in range(1, N + 1):
            uk = _truncate(uk * u, E, N)
            fall = fall * (rs - (k - 1))
            gm1 += (-1) ** k * fall * uk
        delta = _truncate(-rs * rL - rs * _log1p_series(z, E, N) - _log1p_series(gm1, E, N), E, N)
    coeffs: dict[tuple[int, int], sp.Expr] = {}
    for n in range(N + 1):
        for j in range(n + 1 if n else 2):
            c = R({m: v for m, v in delta.items() if m[1] == j and m[2] == n})
            coeffs[(n, j)] = sp.expand(c.as_expr().subs({sp.Symbol("L"): 1, sp.Symbol("eps"): 1}))
    return coeffs


def large_time_series(nmax: int = 4) -> sp.Expr:
    """``y(alpha)`` as a sympy expression in ``alpha``, ``s`` (``L -> ln alpha``)."""
    a = sp.Symbol("alpha", positive=True)
    c = large_time_coefficients(nmax)
    expr = a
    for (n, j), v in c.items():
        expr += v * sp.log(a) ** j / a**n
    return expr


@lru_cache(maxsize=None)
def short_time_coefficients(nmax: int = 6) -> list[sp.Expr]:
    """``[b_0 = 1, b_1, ..., b_nmax]``, rational functions of ``s = d/2``, with
    ``y = q * sum_n b_n q^n`` and ``q = [(s+1) tau]^(1/(s+1))``."""
    N = int(nmax)
    K, fs = field("s", QQ)
    R, ry = ring("y", K)
    G = sum(((fs + 1) / (int(sp.factorial(k)) * (fs + 1 + k))) * ry**k for k in range(N + 1))
    x = _log1p_series(G - 1, 0, N) * (1 / (fs + 1))  # ln G / (s+1)
    H, xk = R(1), R(1)  # H = G^(1/(s+1)) = exp(x)
    for k in range(1, N + 1):
        xk = _truncate(xk * x, 0, N)
        H += xk * QQ(1, int(sp.factorial(k)))
    # fixed point  w = 1/H(q w)  with  y = q w ; here the ring generator plays q
    w = R(1)
    for _ in range(N + 1):
        qw = _truncate(ry * w, 0, N)
        Hq, p = R(0), R(1)
        for k in range(N + 1):
            Hq += H.coeff(ry**k) * p
            p = _truncate(p * qw, 0, N)
        e = _truncate(Hq - 1, 0, N)
        inv, em = R(0), R(1)
        for _m in range(N + 1):
            inv += em
            em = _truncate(-em * e, 0, N)
        w = _truncate(inv, 0, N)
    return [sp.factor(sp.sympify(w.coeff(ry**n).as_expr())) if n else sp.Integer(1)
            for n in range(N + 1)]


def paper_discrepancy() -> sp.Expr:
    """Derived minus printed coefficient of ``ln(alpha)/alpha^2`` in the bracket of
    Eq. (7), as a function of ``d``: ``d^2/4 - d/2 = d(d-2)/4``.
    Zero only for ``d = 2`` (and the excluded ``d = 0``)."""
    d = sp.Symbol("d", positive=True)
    derived = large_time_coefficients(1)[(1, 1)].subs(s, d / 2)
    printed = d / 2
    return sp.factor(derived - printed)
