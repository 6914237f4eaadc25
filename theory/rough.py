"""Homogeneous cooling of rough particles: the ratio of rotational to translational
temperature in the Maxwellian (Huthmann-Zippelius) approximation.

The collision rule is the engine's (effect ``spin``): equal masses m, radius a, moment of
inertia I = q m a^2, normal restitution r, tangential restitution beta. With g the
relative velocity, n the unit normal and G_t = g_t + a (w_1 + w_2) x n the tangential
velocity of the contact points, particle 1 changes by

    dv_1 = -(1 + r)/2 (g.n) n - eta G_t,   dw_1 = -(eta / (q a)) n x G_t,
    eta = q (1 + beta) / (2 (1 + q)),

and particle 2 by the opposite dv and the same dw. Averaging the energy changes of a
collision over Maxwellian velocities and angular velocities (molecular chaos; the rate
of collisions of a pair proportional to its normal approach speed), with k = d - 1
tangential directions, T_tr and T_rot the temperatures per degree of freedom, and
R = T_rot / T_tr:

    <dE_tr> / (2 T_tr) = -(1 - r^2)/2 - k eta (1 - eta) + k (eta^2 / q) R
    <dE_rot> / (2 T_tr) = -k (eta / q) R + k (eta^2 / q) (1 + R / q)

(the normal part of g enters through <g_n^2> over collisions = 2 s^2, s^2 = 2 T_tr / m,
its tangential part and the spin term unweighted). Per particle E_tr = (d/2) T_tr and
E_rot = (d_r/2) T_rot, d_r = 1 in 2D and 3 in 3D, both changed at the same rate, so the
state where T_rot / T_tr stays constant solves

    (2/d) <dE_tr> / T_tr = (2/d_r) <dE_rot> / T_rot,

a quadratic in R. In 3D these are the coefficients of Huthmann & Zippelius (PRE 56,
R6275, 1997): A = (1 - r^2)/4 + eta (1 - eta), B = eta^2 / q, C = (eta/q)(1 - eta/q).
Checks: beta = +1 and r = 1 give R = 1 (equipartition); beta = -1 gives eta = 0 and no
coupling. The approximation neglects velocity correlations and the deviation of the
velocity distribution from a Gaussian, which simulations of dilute rough disks and
spheres find to be a few per cent in R (Luding, Huthmann, McNamara & Zippelius, PRE 58,
3416, 1998; measured for the engine in docs/effects.md).
"""
from __future__ import annotations

import math

from shockbase.errors import InputError

__all__ = ["rough_eta", "rough_temperature_ratio"]


def rough_eta(beta: float, q: float) -> float:
    """eta = q (1 + beta) / (2 (1 + q)): the tangential impulse over m G_t."""
    return q * (1.0 + beta) / (2.0 * (1.0 + q))


def rough_temperature_ratio(restitution: float, beta: float, q: float | None = None,
                            dim: int = 2) -> float:
    """T_rot / T_tr of the homogeneous cooling state of rough disks (dim = 2) or spheres
    (dim = 3) in the Maxwellian approximation (module docstring); temperatures per degree
    of freedom. restitution r in [0, 1], beta in (-1, 1], q the moment-of-inertia
    factor (default: 1/2 for disks, 2/5 for spheres). beta = -1 (smooth) has no
    stationary ratio: the rotation is not coupled; raises InputError."""
    if dim not in (2, 3):
        raise InputError(f"dim must be 2 or 3, got {dim!r}")
    if q is None:
        q = 0.5 if dim == 2 else 0.4
    if not (0.0 <= restitution <= 1.0):
        raise InputError(f"restitution must lie in [0, 1], got {restitution!r}")
    if not (-1.0 < beta <= 1.0):
        raise InputError(f"beta must lie in (-1, 1] (beta = -1 does not couple the "
                         f"rotation), got {beta!r}")
    if not (q > 0.0):
        raise InputError(f"q must be positive, got {q!r}")
    k, d_r = dim - 1, (1 if dim == 2 else 3)
    eta = rough_eta(beta, q)
    b = k * eta * eta / q
    # (2/d)(-(1 - r^2)/2 - k eta (1 - eta) + b R) = (2/d_r)(-k eta/q + b (1/R + 1/q))
    # times R: (2/d) b R^2 + [(2/d)(-(1-r^2)/2 - k eta (1-eta)) - (2/d_r)(b/q - k eta/q)] R
    #          - (2/d_r) b = 0
    a2 = (2.0 / dim) * b
    a1 = (2.0 / dim) * (-(1.0 - restitution ** 2) / 2.0 - k * eta * (1.0 - eta)) \
        - (2.0 / d_r) * (b / q - k * eta / q)
    a0 = -(2.0 / d_r) * b
    disc = a1 * a1 - 4.0 * a2 * a0
    return (-a1 + math.sqrt(disc)) / (2.0 * a2)
