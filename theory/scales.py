"""Physical scales of the BCK solution: ``t0``, ``R0``, ``E(t)`` -- the definitions under
Eq. (6) and Eq. (5) of the paper.

Derivation (checked in the tests): with ``E = (1/2) rho0 Omega_d R^d V^2`` (Eq. energy)
and ``dE = -E (1-r^2) N dR`` (Eq. (3)), ``E = E0 exp[-N(1-r^2) R]`` and
``R^{d/2} e^{R/R0} dR = sqrt(2 E0/(rho0 Omega_d)) dt`` with ``R0 = 2/(N(1-r^2))``, hence
``t/t0 = F_d(R/R0)`` with ``t0 = R0^{(d+2)/2} sqrt(rho0 Omega_d/(2 E0))``, i.e.
``1/t0 = sqrt(E0 [N(1-r^2)]^{d+2} / (rho0 Omega_d 2^{d+1}))`` as printed in the paper.

Units: any consistent set (e.g. SI: E0 in J, rho0 in kg/m^d, N in 1/m, R in m, t in s);
``r`` and ``d`` are dimensionless.

Elastic limit ``r = 1`` (or ``N = 0``): ``R0 = t0 = inf`` and ``F_d`` must be replaced by
its short-time limit, which is independent of ``N`` and ``r``::

    R(t) = [ (d+2)/2 * sqrt(2 E0/(rho0 Omega_d)) * t ]^{2/(d+2)}

(Taylor-von Neumann-Sedov, energy conserved). :class:`BCKScales` returns exactly that
instead of dividing by zero.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from .bck import CONVENTIONS, _doc, bck_radius, bck_time
from shockbase.errors import InputError
from shockbase.checks import check_dimension, check_nonnegative, check_positive, scalar_or_array

__all__ = ["unit_ball_volume", "BCKScales", "bck_scales", "bck_energy", "elastic_radius"]


def unit_ball_volume(d):
    """Volume ``Omega_d = pi^{d/2} / Gamma(d/2 + 1)`` of the unit ball in d dimensions
    (``Omega_1 = 2``, ``Omega_2 = pi``, ``Omega_3 = 4 pi/3``); any real ``d > 0``,
    broadcasting, ``ValueError`` for ``d <= 0``, NaN or inf. Dimensionless."""
    d = check_dimension(d)
    s = 0.5 * d
    return scalar_or_array(np.exp(s * np.log(np.pi) - special.gammaln(s + 1.0)))


def _scalar(x, name, check):
    a = check(x, name)
    if a.ndim:
        raise InputError(f"{name} must be a scalar, got shape {a.shape}")
    return float(a)


def elastic_radius(t, E0, rho0, d):
    """Elastic (``r = 1``) radius ``R(t) = [(d+2)/2 sqrt(2 E0/(rho0 Omega_d)) t]^{2/(d+2)}``
    of the same model (energy conserved; Taylor-von Neumann-Sedov ``R ~ t^{2/(d+2)}``).
    The ``r -> 1`` limit of Eq. (8) in physical units. ``t >= 0``."""
    t = check_nonnegative(t, "t")
    E0 = check_positive(E0, "E0")
    rho0 = check_positive(rho0, "rho0")
    d = check_dimension(d)
    c = np.sqrt(2.0 * E0 / (rho0 * unit_ball_volume(d)))
    return scalar_or_array(np.asarray((0.5 * (d + 2.0) * c * t) ** (2.0 / (d + 2.0))))


@dataclass(frozen=True)
class BCKScales:
    """Scales of the BCK solution (units as given to :func:`bck_scales`).

    Fields, in the units given to :func:`bck_scales`: the inputs ``E0`` (energy of the
    impact), ``N`` (collisions per particle per unit length, 1/length), ``r``
    (coefficient of restitution, dimensionless), ``rho0`` (mass density, mass /
    length^d), ``d`` (dimension); ``omega_d`` the unit-ball volume (dimensionless);
    ``R0`` (length; ``inf`` when elastic) and ``t0`` (time) the BCK scales; ``elastic``
    (``r == 1`` or ``N == 0``).
    """

    E0: float
    N: float
    r: float
    rho0: float
    d: float
    omega_d: float
    R0: float
    t0: float
    elastic: bool

    def radius(self, t):
        """``R(t) = R0 y(t/t0)`` (Eq. (6)); the elastic law when elastic."""
        if self.elastic:
            return elastic_radius(t, self.E0, self.rho0, self.d)
        t = check_nonnegative(t, "t")
        return self.R0 * bck_radius(t / self.t0, self.d)

    def time(self, R):
        """``t(R) = t0 F_d(R/R0)``; elastic: the inverse of :func:`elastic_radius`."""
        R = check_nonnegative(R, "R")
        if self.elastic:
            c = np.sqrt(2.0 * self.E0 / (self.rho0 * self.omega_d))
            return scalar_or_array(np.asarray(R ** (0.5 * (self.d + 2.0)) / (0.5 * (self.d + 2.0) * c)))
        return self.t0 * bck_time(R / self.R0, self.d)

    def energy(self, R):
        """``E(R) = E0 exp[-N(1-r^2) R] = E0 exp(-2R/R0)`` (Eq. (5))."""
        return bck_energy(R, self.E0, self.N, self.r)


def bck_scales(E0, N, r, rho0, d) -> BCKScales:
    """``t0`` and ``R0`` from Eq. (6): ``R0 = 2/(N(1-r^2))``,
    ``1/t0 = sqrt(E0 [N(1-r^2)]^{d+2} / (rho0 Omega_d 2^{d+1}))``.

    Parameters (scalars): ``E0 > 0`` impact energy, ``N >= 0`` collisions per particle per
    unit length, ``0 <= r <= 1`` restitution coefficient, ``rho0 > 0`` mass density
    (mass per unit d-volume), ``d > 0``. ``r = 1`` or ``N = 0`` gives
    ``R0 = t0 = inf`` and ``elastic=True`` (the methods then use the elastic law).
    ``1 - r^2`` is formed as ``(1-r)(1+r)`` so r close to 1 keeps its digits.
    """
    E0 = _scalar(E0, "E0", check_positive)
    N = _scalar(N, "N", lambda x, n: check_nonnegative(x, n, allow_inf=False))
    r = _scalar(r, "r", lambda x, n: check_nonnegative(x, n, allow_inf=False))
    if r > 1:
        raise InputError(f"r must be <= 1, got {r}")
    rho0 = _scalar(rho0, "rho0", check_positive)
    d = float(check_dimension(d))
    om = float(unit_ball_volume(d))
    k = N * (1.0 - r) * (1.0 + r)
    if k == 0.0:
        return BCKScales(E0, N, r, rho0, d, om, np.inf, np.inf, True)
    R0 = 2.0 / k
    # t0 = R0^{(d+2)/2} sqrt(rho0 Omega_d / (2 E0)), in logs to avoid overflow
    log_t0 = 0.5 * (d + 2.0) * np.log(R0) + 0.5 * (np.log(rho0 * om) - np.log(2.0 * E0))
    with np.errstate(over="ignore"):
        t0 = float(np.exp(log_t0))
    return BCKScales(E0, N, r, rho0, d, om, R0, t0, False)


def bck_energy(R, E0, N, r):
    """Kinetic energy of the rim ``E = E0 exp[-N(1-r^2) R]`` -- Eq. (5)
    (units of E0; R in the inverse units of N). Broadcasts; ``R >= 0``, ``N >= 0``,
    ``0 <= r <= 1``; ``r = 1`` gives ``E0`` (elastic)."""
    R = check_nonnegative(R, "R")
    E0 = check_positive(E0, "E0")
    N = check_nonnegative(N, "N", allow_inf=False)
    r = check_nonnegative(r, "r", allow_inf=False)
    if np.any(r > 1):
        raise InputError(f"r must be <= 1, got {np.max(r)}")
    with np.errstate(invalid="ignore"):
        k = N * (1.0 - r) * (1.0 + r)
        out = E0 * np.exp(-np.where(k == 0, 0.0, k * R))
    return scalar_or_array(np.asarray(out))
