"""The elastic blast as hydrodynamics: the Taylor - von Neumann - Sedov solution for a gas
of hard disks (``dim = 2``) or hard spheres (``dim = 3``) with a non-ideal equation of
state.

Units and conventions
---------------------
Lengths in particle diameters, masses in particle masses (``m = 1``), ``k_B = 1``;
time and energy in any units consistent with those (the results are dimensionless).
The gas upstream is at rest and cold (``p = T = 0``) with number density ``n0`` and
packing fraction ``phi = n0 v_d`` (``v_d = pi/4`` in 2D, ``pi/6`` in 3D), mass density
``rho0 = m n0``. An energy ``E`` injected at the origin at ``t = 0`` drives a front

    R(t) = xi (E t^2 / rho0)^(1/(d+2)),   dR/dt = (2/(d+2)) R/t,

with ``E`` the total energy in the plane (2D, the ``r dr dtheta`` measure: the
cylindrical blast of a line source seen in 3D) or in space (3D); ``xi`` is
:func:`blast_prefactor`. Profiles are functions of ``x = r/R`` only
(:func:`blast_profile`): ``rho/rho0``, ``u/(dR/dt)``, ``T/(m (dR/dt)^2)``,
``p/(rho0 (dR/dt)^2)``.

Equation of state
-----------------
Internal energy per unit mass ``e = (d/2) T`` (kinetic only), pressure
``p = n T Z(phi_loc)``, ``phi_loc = phi rho/rho0``, so ``p = rho e f(rho)`` with
``f = (2/d) Z``. ``eos="hard"``: Henderson ``Z = (1 + phi^2/8)/(1 - phi)^2`` (2D),
Carnahan-Starling ``Z = (1 + phi + phi^2 - phi^3)/(1 - phi)^3`` (3D).
``eos="ideal"``: ``Z = 1``, i.e. a polytrope with ``gamma = 1 + 2/d`` (or the
``gamma`` given); then ``phi`` only sets the density and ``xi`` does not depend on it.
The EOS has no energy scale, so the blast stays self-similar.

Shock (strong, into cold gas at rest)
-------------------------------------
Mass, momentum and energy across a front of speed ``D``, with ``eta = rho1/rho0``:
``u1 = D (1 - 1/eta)``, ``p1 = rho0 D u1``, ``e1 = u1^2/2``; with the EOS this gives

    (eta - 1) f(eta rho0) = 2,   i.e.  (eta - 1) Z(phi eta) = d,

solved by ``brentq`` in polynomial form (no poles); ideal gas:
``eta = (gamma+1)/(gamma-1)``. The shocked packing ``phi eta`` must stay below close
packing (``pi/(2 sqrt 3)`` in 2D, ``pi/(3 sqrt 2)`` in 3D), which bounds the upstream
``phi`` by ``phi_cp Z(phi_cp)/(Z(phi_cp) + d)`` = 0.8929 (2D), 0.7204 (3D),
:func:`max_packing_fraction`. (Both EOS are fluid-branch fits: beyond freezing,
``phi_loc`` ~ 0.70 in 2D and 0.494 in 3D, the numbers are their analytic
continuation, not the solid.)

Similarity equations and method
-------------------------------
With ``u = dR/dt U(x)``, ``rho = rho0 G(x)``, ``p = rho0 (dR/dt)^2 P(x)``,
``V = U/x``, ``s = ln x``, ``w = G x^2/P``, ``Gamma(G) = 1 + f + G f'/f`` (the
adiabatic index, ``c^2 = Gamma p/rho``) the Euler equations become, in geometry ``nu``
(= d), with ``a = dlnG/ds``, ``b = dU/dx``, ``c = dlnP/ds``::

    (V - 1) a + b = -(nu - 1) V                       (mass)
    (V - 1) b + c/w = (nu/2) V                         (momentum)
    (V - 1) (c - Gamma a) = nu                         (entropy, Dp/Dt = c^2 Drho/Dt)

so ``a = [(nu/2) V + (nu - 1) V (V - 1) - nu/(w (V - 1))] / [Gamma/w - (V - 1)^2]``
(written with ``w`` so that nothing overflows at the centre, where ``w -> 0``), and
``dV/ds = b - V``. Self-similarity with constant ``E`` makes the energy flux through
every surface ``x = const`` vanish, the first integral
``(G U^2/2 + P/f)(U - x) + P U = 0`` (satisfied by the shock state), i.e.

    w = 2 [V (1 + f) - 1] / (V^2 (1 - V) f).

Integrating the three equations as they stand from the shock inwards is unstable:
the centre is a saddle (a perturbation of V grows like ``x^-nu``). Using the first
integral for ``w`` instead makes ``(V, ln G)`` a closed, inward-stable system, along
which ``ln P``, the mass and the energy are integrated (``solve_ivp``, DOP853,
``rtol = 1e-12``) from ``x = 1`` to ``x_min = 1e-12^(1/nu)``. Near the centre the gas
is dilute, so ``Gamma -> Gamma_0 = 1 + f(0)`` (``1 + 2/d``, or ``gamma``),
``V -> 1/Gamma_0``, ``G ~ x^(nu/(Gamma_0 - 1))``, ``P -> P_c``; the energy below
``x_min``, ``sigma P_c x_min^nu/(nu f_0)`` (~1e-12 of the total), is added. Then, with ``sigma = 2 pi`` (2D) or ``4 pi`` (3D),

    E = rho0 (dR/dt)^2 R^nu J,  J = sigma int_0^1 (G U^2/2 + P/f(G)) x^(nu-1) dx,
    xi = (4 J/(nu + 2)^2)^(-1/(nu + 2)).

Accuracy: ``xi`` to 1e-10 relative; for the ideal gas it agrees with the closed-form
Sedov solution (Kamm & Timmes 2007, re-derived in ``tests/test_theory_sedov.py``) to
< 1e-12. The swept mass ``sigma int G x^(nu-1) dx = sigma/nu`` is not imposed, so it is
a check. Each solution is cached. The measured errors, the sensitivity to ``rtol`` and
the cost: docs/theory.md, "The elastic blast as hydrodynamics".

Numbers (``blast_prefactor``): hard disks at ``phi = 0.2``: ``xi = 1.583043``,
``eta = 1.804046``; hard spheres at ``phi = 0.2``: ``xi = 1.504619``, ``eta = 1.645958``;
ideal limits ``phi -> 0``: ``xi = 1.298327`` (2D, gamma = 2), ``1.151666`` (3D, 5/3).
In dense gases the profiles change shape: in 3D from ``phi ~ 0.18`` the flow velocity
``u/(dR/dt)`` peaks inside the blast, not at the shock (not in 2D), and from
``phi ~ 0.46`` (3D) / ``0.47`` (2D) the temperature has a minimum inside and rises again
towards the shock; the density always rises outwards.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from shockbase import checks
from shockbase.errors import InputError

__all__ = ["BlastProfile", "blast_prefactor", "blast_profile", "max_packing_fraction",
           "EOS_CHOICES"]

EOS_CHOICES = ("hard", "ideal")
DIMENSIONS = (2, 3)
# close packing: hexagonal (2D), fcc/hcp (3D)
PHI_CLOSE_PACKING = {2: math.pi / (2.0 * math.sqrt(3.0)), 3: math.pi / (3.0 * math.sqrt(2.0))}
# sigma_nu: measure of the unit sphere; planar (nu = 1, tests only) counts one side,
# as Kamm & Timmes do
_SIGMA = {1: 1.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}
RTOL = 1e-12
ATOL = 1e-14
X_MIN_POWER = 1e-12      # integrate down to x_min = X_MIN_POWER**(1/nu)
# gamma in [1.01, 7): gamma >= 7 gives a vacuum core in 3D; closer to 1 the shell is so
# thin (G ~ x^(nu/(gamma-1))) that trial steps overflow
GAMMA_RANGE = (1.01, 7.0)


# ---- equation of state ----------------------------------------------------------------
def _z_numerator(dim, y):
    """Compressibility Z = N(y)/(1 - y)^k: (N, k) of Henderson (2D) / Carnahan-Starling (3D)."""
    if dim == 2:
        return 1.0 + y * y / 8.0, 2
    return 1.0 + y + y * y - y ** 3, 3


def _z_and_slope(dim, y):
    """Z(y) and dZ/dy."""
    if dim == 2:
        om = 1.0 - y
        return (1.0 + y * y / 8.0) / (om * om), (2.0 + y / 4.0) / om ** 3
    om = 1.0 - y
    return (1.0 + y + y * y - y ** 3) / om ** 3, (4.0 + 4.0 * y - 2.0 * y * y) / om ** 4


def _compressibility(dim, y):
    return _z_and_slope(dim, y)[0]


def max_packing_fraction(dim) -> float:
    """Largest upstream packing fraction for which the strongly shocked hard-particle gas
    stays below close packing: ``phi_cp Z(phi_cp) / (Z(phi_cp) + d)`` (0.8929 for
    ``dim = 2``, 0.7204 for ``dim = 3``). Dimensionless."""
    dim = _check_dim(dim)
    phic = PHI_CLOSE_PACKING[dim]
    z = _compressibility(dim, phic)
    return phic * z / (z + dim)


class _EOS:
    """``f(G) = p/(rho e)`` and ``Gamma(G) = 1 + f + G f'/f`` at ``G = rho/rho0``."""

    def __init__(self, nu, eos, phi, gamma):
        self.nu, self.eos, self.phi, self.gamma = nu, eos, phi, gamma

    def f_gamma(self, G):
        if self.eos == "ideal":
            return self.gamma - 1.0, self.gamma
        y = self.phi * G
        z, dz = _z_and_slope(self.nu, y)
        f = 2.0 * z / self.nu
        return f, 1.0 + f + y * dz / z

    def z(self, G):
        """Compressibility factor Z = p/(n T) (1 for the ideal gas)."""
        if self.eos == "ideal":
            return np.ones_like(np.asarray(G, dtype=float))
        return _compressibility(self.nu, self.phi * np.asarray(G, dtype=float))

    def compression(self):
        """eta = rho1/rho0 behind the strong shock: (eta - 1) f(eta) = 2."""
        if self.eos == "ideal":
            return (self.gamma + 1.0) / (self.gamma - 1.0)
        d, phi = self.nu, self.phi

        def h(eta):          # (eta - 1) Z(phi eta) - d, times (1 - phi eta)^k: no pole
            y = phi * eta
            num, k = _z_numerator(d, y)
            return (eta - 1.0) * num - d * (1.0 - y) ** k

        return brentq(h, 1.0, 1.0 / phi, xtol=1e-15, rtol=4.0 * np.finfo(float).eps,
                      maxiter=200)


# ---- the similarity solution ----------------------------------------------------------
@dataclass(frozen=True)
class _Solution:
    nu: int
    eos: _EOS
    eta: float
    alpha: float          # E = alpha rho0 R^(nu+2)/t^2, alpha = (2/(nu+2))^2 J
    xi: float
    flow_fraction: float  # share of E in the bulk flow rho u^2/2
    mass: float           # nu/sigma * swept mass / (rho0 R^nu): 1 up to the ODE error
    dense: object         # solve_ivp dense output in s = ln x: (V, lnG, lnP, ...)
    s_min: float
    end: tuple            # (V, lnG, lnP, dlnG/ds) at s_min


def _rhs_factory(nu, eos, sigma):
    def rhs(s, y):
        V, lg, lp = y[0], y[1], y[2]
        G = math.exp(lg)
        x = math.exp(s)
        f, gam = eos.f_gamma(G)
        vm = V - 1.0
        w = 2.0 * (V * (1.0 + f) - 1.0) / (V * V * (1.0 - V) * f)   # energy integral
        A = 0.5 * nu * V + (nu - 1.0) * V * vm
        a = (A * w - nu / vm) / (gam - vm * vm * w)
        b = -(nu - 1.0) * V - vm * a
        c = gam * a + nu / vm
        P = math.exp(lp)
        xn = x ** nu
        return (b - V, a, c,
                sigma * 0.5 * G * V * V * x * x * xn,     # kinetic
                sigma * P / f * xn,                       # internal
                sigma * G * xn)                           # mass
    return rhs


@lru_cache(maxsize=256)
def _solve(nu: int, eos_name: str, phi: float, gamma: float) -> _Solution:
    """Solve for geometry ``nu`` (1 planar, tests only; 2; 3). Arguments are checked
    by the callers; ``phi`` is ignored for the ideal gas."""
    eos = _EOS(nu, eos_name, phi, gamma)
    eta = eos.compression()
    mu = 1.0 - 1.0 / eta           # u1/D = p1/(rho0 D^2)
    sigma = _SIGMA[nu]
    s_min = math.log(X_MIN_POWER) / nu
    rhs = _rhs_factory(nu, eos, sigma)
    sol = solve_ivp(rhs, (0.0, s_min), (mu, math.log(eta), math.log(mu), 0.0, 0.0, 0.0),
                    method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True)
    if sol.status != 0:                      # pragma: no cover - not seen for valid input
        raise RuntimeError(f"similarity ODE failed ({sol.message}) for nu={nu}, "
                           f"eos={eos_name}, phi={phi}, gamma={gamma}")
    V, lg, lp, kin, inn, mass = sol.y[:, -1]
    f0 = eos.f_gamma(math.exp(lg))[0]
    x_min_nu = math.exp(nu * s_min)
    inn_tail = sigma * math.exp(lp) / f0 * x_min_nu / nu   # P ~ P_c, G U^2 -> 0
    kinetic, internal = -kin, -inn + inn_tail
    a0 = 2.0 / (nu + 2.0)
    J = kinetic + internal
    alpha = a0 * a0 * J
    dlg = rhs(s_min, sol.y[:, -1])[1]
    return _Solution(nu=nu, eos=eos, eta=eta, alpha=alpha,
                     xi=alpha ** (-1.0 / (nu + 2.0)), flow_fraction=kinetic / J,
                     mass=-mass * nu / sigma, dense=sol.sol, s_min=s_min,
                     end=(V, lg, lp, dlg))


# ---- argument checks -------------------------------------------------------------------
def _check_dim(dim) -> int:
    if isinstance(dim, bool) or not isinstance(dim, (int, np.integer)) or int(dim) not in DIMENSIONS:
        raise InputError(f"dim must be 2 (hard disks) or 3 (hard spheres), got {dim!r}")
    return int(dim)


def _check_args(dim, phi, eos, gamma):
    dim = _check_dim(dim)
    eos = checks.choice(eos, "eos", EOS_CHOICES)
    if eos == "hard":
        if gamma is not None:
            raise InputError(f"gamma applies only to eos='ideal', got gamma={gamma!r} with eos='hard'")
        phi_max = max_packing_fraction(dim)
        phi = checks.real(phi, "phi")
        if not 0.0 < phi < phi_max:
            raise InputError(f"phi must be a number in (0, {phi_max:.6g}) for dim={dim} "
                             f"(above it the shocked gas passes close packing), got {phi!r}")
        return dim, phi, eos, None
    phi = checks.real(phi, "phi", lo=0.0, hi=PHI_CLOSE_PACKING[dim], lo_open=True,
                      hi_open=True)
    if gamma is None:
        gamma = 1.0 + 2.0 / dim
    gamma = checks.real(gamma, "gamma", lo=GAMMA_RANGE[0], hi=GAMMA_RANGE[1], hi_open=True)
    return dim, phi, eos, gamma


def _key(dim, phi, eos, gamma):
    """Cache key (hashable, no NaN): the ideal gas does not depend on phi, the hard
    gas has no gamma."""
    return (dim, eos, 0.0 if eos == "ideal" else phi, 0.0 if gamma is None else gamma)


# ---- public API ----------------------------------------------------------------------------
def blast_prefactor(dim, phi, eos="hard", gamma=None) -> float:
    """``xi`` in ``R(t) = xi (E t^2/rho0)^(1/(d+2))`` for a strong point blast in a gas of
    hard disks (``dim = 2``, E the energy in the plane) or hard spheres (``dim = 3``) at
    upstream packing fraction ``phi`` (units: particle diameter and mass; ``rho0 = m n0``,
    ``phi = n0 v_d``). See the module docstring for the equations.

    ``eos``: ``"hard"`` (Henderson 2D / Carnahan-Starling 3D; ``0 < phi <``
    :func:`max_packing_fraction`) or ``"ideal"`` (``Z = 1``, ``gamma = 1 + 2/dim`` unless
    ``gamma`` in [1.01, 7) is given; ``0 < phi < phi_cp``, and ``xi`` does not depend on
    ``phi``). Relative accuracy 1e-10. Cached.

    >>> round(blast_prefactor(3, 0.2, eos="ideal"), 5)     # gamma = 5/3
    1.15167
    """
    key = _key(*_check_args(dim, phi, eos, gamma))
    return float(_solve(*key).xi)


@dataclass(frozen=True)
class BlastProfile:
    """The self-similar blast of :func:`blast_profile` (arrays read-only).

    ``x``: ``r/R``, ``n`` points uniform in (0, 1], ``x[-1] = 1`` (just behind the shock).
    ``density``: ``rho/rho0 = n/n0``; ``packing``: local packing fraction
    ``phi rho/rho0``; ``velocity``: ``u/(dR/dt)``; ``temperature``: ``T/(m (dR/dt)^2)``
    (``k_B = 1``; ``p = n T Z``), diverging at the centre (``inf`` where the density
    underflows to 0, gamma near 1); ``pressure``:
    ``p/(rho0 (dR/dt)^2)``. Scalars: ``dim``, ``phi``, ``eos``, ``gamma`` (None for
    ``"hard"``), ``xi`` (:func:`blast_prefactor`), ``compression`` (``rho1/rho0`` behind
    the shock) and ``flow_fraction`` (share of E in the bulk flow ``rho u^2/2``; the rest
    is thermal). ``dR/dt = (2/(dim+2)) R/t``.
    """

    dim: int
    phi: float
    eos: str
    gamma: float | None
    xi: float
    compression: float
    flow_fraction: float
    x: np.ndarray
    density: np.ndarray
    packing: np.ndarray
    velocity: np.ndarray
    temperature: np.ndarray
    pressure: np.ndarray


def blast_profile(dim, phi, eos="hard", n=200, gamma=None) -> BlastProfile:
    """Radial profiles of the self-similar blast on ``n`` points ``x = r/R`` uniform in
    (0, 1] (``2 <= n <= 10**6``); arguments as :func:`blast_prefactor`. Units: density in
    ``rho0``, velocity in ``dR/dt``, temperature in ``m (dR/dt)^2``, pressure in
    ``rho0 (dR/dt)^2`` (lengths in particle diameters, masses in particle masses).
    Below ``x_min = 1e-12^(1/dim)`` the centre's power laws are used. Cached."""
    dim, phi, eos, gamma = _check_args(dim, phi, eos, gamma)
    n = checks.integer(n, "n", lo=2, hi=10 ** 6)
    return _profile(_key(dim, phi, eos, gamma), phi, gamma, n)


@lru_cache(maxsize=8)        # one n = 1e6 profile holds ~48 MB
def _profile(key, phi, gamma, n) -> BlastProfile:
    dim, eos = key[0], key[1]
    sol = _solve(*key)
    x = np.linspace(0.0, 1.0, n + 1)[1:]
    s = np.log(x)
    inside = s >= sol.s_min
    V = np.empty(n)
    lg = np.empty(n)
    lp = np.empty(n)
    y = sol.dense(s[inside])
    V[inside], lg[inside], lp[inside] = y[0], y[1], y[2]
    V[-1], lg[-1], lp[-1] = 1.0 - 1.0 / sol.eta, math.log(sol.eta), math.log(1.0 - 1.0 / sol.eta)
    V_end, lg_end, lp_end, dlg_end = sol.end
    V[~inside] = V_end
    lg[~inside] = lg_end + dlg_end * (s[~inside] - sol.s_min)
    lp[~inside] = lp_end
    G = np.exp(lg)                 # may underflow to 0 at the very centre (gamma -> 1)
    P = np.exp(lp)
    with np.errstate(over="ignore"):
        T = np.exp(lp - lg) / sol.eos.z(G)
    arrays = dict(x=x, density=G, packing=phi * G, velocity=V * x, temperature=T,
                  pressure=P)
    for a in arrays.values():
        a.flags.writeable = False
    return BlastProfile(dim=dim, phi=phi, eos=eos, gamma=gamma, xi=float(sol.xi),
                        compression=float(sol.eta), flow_fraction=float(sol.flow_fraction),
                        **arrays)
