"""Exact solution of the 1D sticky (``r = 0``) problem -- Sec. "BCK model and Analysis",
the equation after Eq. (10)'s motivation (unlabelled in the paper).

Particles of mass ``m`` at spacing ``a``; one gets velocity ``v0`` and coalesces with each
particle it meets. After ``k`` collisions: mass ``(k+1) m``, position ``R = k a``,
velocity ``v0/(k+1)`` (momentum conservation), kinetic energy ``m v0^2/(2(k+1))``;
collision instants ``t_k = sum_{i<k} a/v_i = a k(k+1)/(2 v0)``.

Two versions of ``k(t)``:

* the continuous root ``k_c(t) = (-1 + sqrt(1 + 8 t v0/a))/2`` (written as
  ``4 t v0/a / (1 + sqrt(1 + 8 t v0/a))`` so small t does not cancel);
* the exact staircase ``k(t) = #{k >= 1 : t_k <= t}``, right-continuous: at the instant
  ``t = t_k`` the k-th collision has happened. It is ``floor(k_c(t))`` corrected by
  comparing with ``t_k`` and ``t_{k+1}`` evaluated by :func:`sticky_1d_collision_time`,
  so ``sticky_1d_collisions(sticky_1d_collision_time(k)) == k`` exactly in floating point.

Continuum limits (``t >> a/v0``): ``R ~ sqrt(2 v0 a t)``, ``E ~ m v0^2 a/(2R)``; so
``R^{1/2} sqrt(E)`` is constant (radial momentum law with d = 1, ``R ~ t^{1/(d+1)}``),
while BCK predicts ``E ∝ exp(-2R/R0)`` and ``R ~ R0 ln t``: inconsistent (tested).

Units: ``a`` length, ``v0`` length/time, ``m`` mass, ``t`` time. Arguments broadcast;
``a, v0, m > 0`` finite, ``t >= 0`` finite, else ValueError naming the argument.

The staircase is exact while consecutive collision counts are distinct floats, i.e. up
to :data:`K_MAX` ``= 2**53`` collisions (``t <= a K_MAX (K_MAX + 1) / (2 v0)``, about
``4e31 a/v0``); a later ``t`` raises ValueError (``InputError``) naming that limit
rather than returning a wrapped-around integer. The continuous forms
(``discrete=False``, ``*_continuous``, ``*_continuum``) have no such limit.
"""
from __future__ import annotations

import numpy as np

from shockbase.errors import InputError
from shockbase.checks import broadcast, check_nonnegative, check_positive, scalar_or_array

__all__ = [
    "K_MAX",
    "sticky_1d_collision_time",
    "sticky_1d_collisions",
    "sticky_1d_collisions_continuous",
    "sticky_1d_radius",
    "sticky_1d_velocity",
    "sticky_1d_energy",
    "sticky_1d_radius_continuum",
    "sticky_1d_energy_continuum",
]


K_MAX = 2 ** 53    # beyond it k and k + 1 are the same float64: no exact staircase


def _av(a, v0):
    return check_positive(a, "a"), check_positive(v0, "v0")


def sticky_1d_collision_time(k, a, v0):
    """Instant of the k-th collision ``t_k = a k (k+1) / (2 v0)`` (``t_0 = 0``)."""
    k = check_nonnegative(k, "k", allow_inf=False)
    if np.any(k != np.floor(k)):
        raise InputError("k must be a whole number")
    a, v0 = _av(a, v0)
    return scalar_or_array(np.asarray(a * (k * (k + 1.0)) / (2.0 * v0)))


def sticky_1d_collisions_continuous(t, a, v0):
    """Continuous root ``k_c(t) = (-1 + sqrt(1 + 8 t v0/a))/2`` of ``t_k = t``."""
    t = check_nonnegative(t, "t", allow_inf=False)
    a, v0 = _av(a, v0)
    x = 8.0 * t * v0 / a
    return scalar_or_array(np.asarray(0.5 * x / (1.0 + np.sqrt(1.0 + x))))


def sticky_1d_collisions(t, a, v0):
    """Number of collisions up to and including time t, ``k(t) = #{k >= 1: t_k <= t}``
    (int64 staircase; see module docstring for the exact-instant convention)."""
    t = check_nonnegative(t, "t", allow_inf=False)
    a, v0 = _av(a, v0)
    t, a, v0 = broadcast(t, a, v0, names="t, a and v0")
    x = 8.0 * t * v0 / a
    k = np.floor(0.5 * x / (1.0 + np.sqrt(1.0 + x)))
    big = k > K_MAX
    if big.any():
        i = np.flatnonzero(big.ravel())[0]
        t_max = float(a.ravel()[i]) * K_MAX * (K_MAX + 1.0) / (2.0 * float(v0.ravel()[i]))
        raise InputError(
            f"t = {float(t.ravel()[i]):g} is beyond the exact staircase: k(t) would be "
            f"{float(k.ravel()[i]):.3g} > 2^53 collisions, where float64 cannot tell k from "
            f"k + 1 (t must be <= {t_max:.3g} for a = {float(a.ravel()[i]):g}, v0 = "
            f"{float(v0.ravel()[i]):g}); use the continuous forms (discrete=False)")

    def tk(kk):
        return a * (kk * (kk + 1.0)) / (2.0 * v0)

    for _ in range(3):  # the float root is off by at most one; repeat for safety
        k = np.where(tk(k + 1.0) <= t, k + 1.0, k)
        k = np.where((k > 0) & (tk(k) > t), k - 1.0, k)
    return scalar_or_array(k.astype(np.int64))


def _k(t, a, v0, discrete):
    return (sticky_1d_collisions(t, a, v0) if discrete
            else sticky_1d_collisions_continuous(t, a, v0))


def sticky_1d_radius(t, a, v0, discrete: bool = True):
    """Position ``R = k a`` of the aggregate (staircase if ``discrete``, else ``k_c a``)."""
    a_ = check_positive(a, "a")
    return scalar_or_array(np.asarray(_k(t, a, v0, discrete) * a_, dtype=np.float64))


def sticky_1d_velocity(t, a, v0, discrete: bool = True):
    """Velocity ``v0/(k+1)`` of the aggregate."""
    v = check_positive(v0, "v0")
    return scalar_or_array(np.asarray(v / (_k(t, a, v0, discrete) + 1.0), dtype=np.float64))


def sticky_1d_energy(t, a, v0, m, discrete: bool = True):
    """Kinetic energy ``m v0^2 / (2 (k+1))`` of the aggregate."""
    m = check_positive(m, "m")
    v = check_positive(v0, "v0")
    return scalar_or_array(np.asarray(m * v * v / (2.0 * (_k(t, a, v0, discrete) + 1.0))))


def sticky_1d_radius_continuum(t, a, v0):
    """Large-time law ``R = sqrt(2 v0 a t)``."""
    t = check_nonnegative(t, "t", allow_inf=False)
    a, v0 = _av(a, v0)
    return scalar_or_array(np.asarray(np.sqrt(2.0 * v0 * a * t)))


def sticky_1d_energy_continuum(R, a, v0, m):
    """Large-time law ``E = m v0^2 a / (2 R)`` (R > 0)."""
    R = check_positive(R, "R")
    a, v0 = _av(a, v0)
    m = check_positive(m, "m")
    return scalar_or_array(np.asarray(m * v0 * v0 * a / (2.0 * R)))
