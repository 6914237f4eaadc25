"""Scaling laws as functions of the dimension d -- Eqs. (10),
(11) and (13).

* Radial momentum (Eq. (10)): ``Omega_d R^d V = const`` with ``V = dR/dt``
  gives ``R^{d+1} ∝ t``, ``R ~ t^{1/(d+1)}`` (Eq. (11)); with
  ``E ∝ R^d V^2`` the invariant is ``R^{d/2} sqrt(E)``.
* Elastic (Taylor-von Neumann-Sedov): ``E = const`` gives ``R ~ t^{2/(d+2)}``.
* Ambient temperature (Sec. "Effect of non-zero ambient temperature"): the rim speed ``V ~ dR/dt ~ t^{-d/(d+1)}``
  reaches the thermal speed ``Lambda v0`` at the crossover time ``t_x ~ Lambda^{-(d+1)/d}``;
  for d = 2 this is the paper's ``t_c ~ Lambda^{-3/2}`` (the paper's t_c; the toolkit writes
  t_x, since its t_c is the mean collision time, the unit of time) and the scaling form ``R = t^{1/3} f(t Lambda^{3/2})``;
  in general ``R = t^{1/(d+1)} f(t Lambda^{(d+1)/d})``.

Times and lengths in any units (``t_star``, ``amplitude`` carry them); exponents are
dimensionless. Arguments broadcast; ``d > 0`` finite, ``t >= 0``, ``Lambda > 0``.
"""
from __future__ import annotations

import numpy as np

from shockbase.checks import check_dimension, check_nonnegative, check_positive, scalar_or_array

__all__ = [
    "radial_momentum_exponent",
    "sedov_exponent",
    "rim_speed_exponent",
    "crossover_time_exponent",
    "radial_momentum_radius",
    "sedov_radius",
    "radial_momentum_invariant",
    "ambient_crossover_time",
    "ambient_scaling_variables",
]


def radial_momentum_exponent(d):
    """``1/(d+1)`` in ``R ~ t^{1/(d+1)}`` (Eq. (11); 1/3 for d = 2)."""
    d = check_dimension(d)
    return scalar_or_array(np.asarray(1.0 / (d + 1.0)))


def sedov_exponent(d):
    """``2/(d+2)`` in the elastic law ``R ~ t^{2/(d+2)}`` (1/2 for d = 2)."""
    d = check_dimension(d)
    return scalar_or_array(np.asarray(2.0 / (d + 2.0)))


def rim_speed_exponent(d):
    """``-d/(d+1)`` in ``V = dR/dt ~ t^{-d/(d+1)}`` under radial-momentum conservation."""
    d = check_dimension(d)
    return scalar_or_array(np.asarray(-d / (d + 1.0)))


def crossover_time_exponent(d):
    """``-(d+1)/d`` in ``t_x ~ Lambda^{-(d+1)/d}`` (t_x the ambient crossover
    time; -3/2 for d = 2, paper Sec. "Effect of non-zero ambient temperature")."""
    d = check_dimension(d)
    return scalar_or_array(np.asarray(-(d + 1.0) / d))


def radial_momentum_radius(t, d, amplitude=1.0):
    """``R = amplitude * t^{1/(d+1)}`` (Eq. (11))."""
    t = check_nonnegative(t, "t")
    return scalar_or_array(np.asarray(amplitude * t ** radial_momentum_exponent(d)))


def sedov_radius(t, d, amplitude=1.0):
    """``R = amplitude * t^{2/(d+2)}`` (elastic law)."""
    t = check_nonnegative(t, "t")
    return scalar_or_array(np.asarray(amplitude * t ** sedov_exponent(d)))


def radial_momentum_invariant(R, E, d):
    """``R^{d/2} sqrt(E)``, constant in time if radial momentum is conserved."""
    R = check_nonnegative(R, "R")
    E = check_nonnegative(E, "E")
    d = check_dimension(d)
    return scalar_or_array(np.asarray(R ** (0.5 * d) * np.sqrt(E)))


def ambient_crossover_time(Lambda, d=2.0, t_star=1.0):
    """``t_x = t_star Lambda^{-(d+1)/d}``: the ambient crossover time, the time at which the rim speed
    ``V = v0 (t/t_star)^{-d/(d+1)}`` has dropped to the thermal speed ``Lambda v0``."""
    L = check_positive(Lambda, "Lambda")
    return scalar_or_array(np.asarray(t_star * L ** crossover_time_exponent(d)))


def ambient_scaling_variables(t, R, Lambda, d=2.0):
    """Collapse variables of Eq. (13): ``x = t Lambda^{(d+1)/d}`` and
    ``f = R t^{-1/(d+1)}`` (d = 2: ``t Lambda^{3/2}``, ``R t^{-1/3}``). Returns ``(x, f)``."""
    t = check_positive(t, "t")
    R = check_nonnegative(R, "R")
    L = check_positive(Lambda, "Lambda")
    d = check_dimension(d)
    x = t * L ** ((d + 1.0) / d)
    f = R * t ** (-1.0 / (d + 1.0))
    return scalar_or_array(np.asarray(x)), scalar_or_array(np.asarray(f))
