"""theory.sedov: the Taylor - von Neumann - Sedov blast with the hard-disk / hard-sphere
equation of state.

Every expected value below comes from outside the module: the closed-form Sedov solution
of the ideal gas (written out here, after Kamm & Timmes 2007), published numbers, the
Rankine-Hugoniot conditions and the Euler equations applied to the returned profiles, or
conservation laws. Nothing is compared with a number the module printed earlier.
"""
import math

import numpy as np
import pytest
from scipy.integrate import quad, simpson
from scipy.optimize import brentq

import theory
from shockbase.errors import InputError
from theory import sedov
from theory.sedov import BlastProfile, blast_prefactor, blast_profile, max_packing_fraction

SIGMA = {1: 1.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}   # unit-sphere measure (planar: one side)
PHI_CP = {2: math.pi / (2.0 * math.sqrt(3.0)), 3: math.pi / (3.0 * math.sqrt(2.0))}


# ---- independent references ------------------------------------------------------------
def z_hard(d, y):
    """Compressibility p/(n T): Henderson (1975) for disks, Carnahan-Starling (1969) for
    spheres."""
    y = np.asarray(y, dtype=float)
    if d == 2:
        return (1.0 + y * y / 8.0) / (1.0 - y) ** 2
    return (1.0 + y + y * y - y ** 3) / (1.0 - y) ** 3


class ClosedFormSedov:
    """The closed-form Sedov solution for an ideal gas of index ``g`` at rest with uniform
    density (Kamm & Timmes 2007, "On efficient generation of numerically robust Sedov
    solutions", LA-UR-07-2849, Eqs. 29-47 with omega = 0; the standard, non-vacuum case
    ``v2 < v*``). Geometry ``j`` = 1, 2, 3. The parameter is Sedov's ``v = u t / r``, from
    ``v0 = 2/((j+2) g)`` (centre) to ``v2 = 4/((j+2)(g+1))`` (shock); every Sedov
    function is a product of powers of

        x1 = (j+2)(g+1) v/4,  x2 = (g+1)/(g-1) ((j+2) g v/2 - 1),
        x3 = (j+2)(g+1)/((j+2)(g+1) - 2(2 + j(g-1))) (1 - (2 + j(g-1)) v/2),
        x4 = (g+1)/(g-1) (1 - (j+2) v/2),

    all 1 at the shock. ``g = 2`` (where ``j (2 - g) = 0``, Kamm & Timmes's "omega3"
    special case) has its own form, Sedov's book Ch. IV: ``x3`` becomes ``x4`` and an
    exponential factor appears. Everything is computed in logarithms. Near the centre
    ``lambda^j ~ x2^kappa`` with the small ``kappa = j (g-1)/(2(g-1) + j)``, so the energy
    integrand behaves like ``u^(kappa-1)`` in ``u = v - v0``; the substitution
    ``u = (v2 - v0) w^(1/kappa)`` makes it smooth in ``w`` (checked against 30-digit
    mpmath quadrature when this test was written: 1e-15 relative)."""

    def __init__(self, j, g):
        self.j, self.g = j, g
        xg2, gp, gm = j + 2.0, g + 1.0, g - 1.0
        self.a0 = 2.0 / xg2
        self.a2 = -gm / (2.0 * gm + j)
        self.a1 = xg2 * g / (2.0 + j * gm) * (2.0 * j * (2.0 - g) / (g * xg2 ** 2) - self.a2)
        self.a3 = j / (2.0 * gm + j)
        self.A, self.B, self.C = 0.25 * xg2 * gp, gp / gm, 0.5 * xg2 * g
        self.e = 0.5 * (2.0 + j * gm)
        self.D = xg2 * gp / (xg2 * gp - 4.0 * self.e)
        self.v0, self.v2 = 2.0 / (xg2 * g), 4.0 / (xg2 * gp)
        assert self.v2 < 2.0 / (gm * j + 2.0), "not the standard case"
        self.kappa = -self.a2 * j
        self.special = g == 2.0

    def logs(self, lw):
        """At ``ln w`` (w in (0, 1], w = 1 the shock): ln lambda, d ln lambda / dw, and the
        logs of ``f = u/u2``, ``g = rho/rho2``, ``h = p/p2``."""
        j, g = self.j, self.g
        lu = math.log(self.v2 - self.v0) + lw / self.kappa
        u = math.exp(lu)
        v = self.v0 + u
        l1 = math.log(self.A * v)
        l2 = math.log(self.B * self.C) + lu
        l4 = math.log(self.B * (1.0 - 0.5 * (j + 2.0) * v))
        if self.special:
            l3, d3 = l4, -0.5 * (j + 2.0) / (1.0 - 0.5 * (j + 2.0) * v)
        else:
            l3, d3 = math.log(self.D * (1.0 - self.e * v)), -self.e / (1.0 - self.e * v)
        lam = -self.a0 * l1 - self.a2 * l2 - self.a1 * l3
        dlam_dw = -((self.a0 / v + self.a1 * d3) * u + self.a2) / (self.kappa * math.exp(lw))
        if self.special:
            b0 = 1.0 / (2.0 * self.e)
            x1 = self.A * v
            p3 = -j * g * (g + 1.0) * b0 * (1.0 - x1) / (0.5 * (g + 1.0) - x1)
            lg = self.a3 * l2 + (1.0 - 4.0 * b0) * l4 + p3
            lh = self.a0 * j * l1 + 2.0 * (j * (g - 1.0) - g) * b0 * l4 + p3
        else:
            a4 = (j + 2.0) * self.a1 / (2.0 - g)
            a5 = -2.0 / (2.0 - g)
            lg = self.a3 * l2 + a4 * l3 + a5 * l4
            lh = self.a0 * j * l1 + (a4 - 2.0 * self.a1) * l3 + (1.0 + a5) * l4
        return lam, dlam_dw, l1 + lam, lg, lh

    def alpha(self):
        """``E = alpha rho0 R^(j+2)/t^2``: with ``rho = rho2 g``, ``u = u2 f``, ``p = p2 h``,
        ``rho2 = rho0 (g+1)/(g-1)``, ``u2 = 2 D/(g+1)``, ``p2 = 2 rho0 D^2/(g+1)``,
        ``D = (2/(j+2)) R/t``, the energy ``sigma int (rho u^2/2 + p/(g-1)) r^(j-1) dr`` is
        ``alpha = 8 sigma/((j+2)^2 (g^2-1)) int_0^1 (g f^2 + h) lambda^(j-1) dlambda``."""
        j, g = self.j, self.g

        def integrand(w):
            lam, dlam, lf, lg, lh = self.logs(math.log(w))
            return (math.exp(lg + 2.0 * lf) + math.exp(lh)) * math.exp(j * lam) * dlam

        integral = quad(integrand, 0.0, 1.0, epsabs=0.0, epsrel=1e-13, limit=200)[0]
        return 8.0 * SIGMA[j] / ((j + 2.0) ** 2 * (g * g - 1.0)) * integral

    def xi(self):
        return self.alpha() ** (-1.0 / (self.j + 2.0))

    def at(self, x):
        """``rho/rho0``, ``u/D``, ``p/(rho0 D^2)`` at ``r/R = x``."""
        lx = math.log(x)
        lw = 0.0 if x == 1.0 else brentq(lambda lw: self.logs(lw)[0] - lx,
                                         2.0 * self.j * lx - 50.0, 0.0, xtol=1e-14, rtol=1e-15)
        _, _, lf, lg, lh = self.logs(lw)
        g = self.g
        return ((g + 1.0) / (g - 1.0) * math.exp(lg), 2.0 / (g + 1.0) * math.exp(lf),
                2.0 / (g + 1.0) * math.exp(lh))


def module_xi(nu, gamma):
    """The module's ideal-gas xi; planar (nu = 1) only through the private solver."""
    if nu == 1:
        return float(sedov._solve(1, "ideal", 0.0, gamma).xi)
    return blast_prefactor(nu, 0.2, eos="ideal", gamma=gamma)


# ---- the reference itself ------------------------------------------------------------------
def test_closed_form_reference_is_consistent():
    """The reference meets the shock (all Sedov functions 1 at w = 1), and its g = 2
    special form is the limit of the general form from both sides."""
    for j, g in ((1, 1.4), (2, 1.4), (3, 5.0 / 3.0), (2, 2.0), (3, 2.0)):
        lam, _, lf, lg, lh = ClosedFormSedov(j, g).logs(0.0)
        assert max(abs(lam), abs(lf), abs(lg), abs(lh)) < 1e-14
    for j in (2, 3):
        a = ClosedFormSedov(j, 2.0).alpha()
        lo, hi = ClosedFormSedov(j, 2.0 - 1e-4).alpha(), ClosedFormSedov(j, 2.0 + 1e-4).alpha()
        assert abs(lo / a - 1.0) > 1e-5                     # a genuinely different gamma
        assert abs(0.5 * (lo + hi) / a - 1.0) < 1e-7        # smooth through gamma = 2


def test_closed_form_reference_against_published_numbers():
    """Published constants (3-6 digits): Taylor (1950) xi = 1.033 for a spherical blast in
    air (gamma = 1.4); Kamm & Timmes (2007) E = 0.851072 puts the spherical gamma = 1.4
    shock at r = 1 at t = 1 (rho0 = 1, so alpha = 0.851072), and their cylindrical case
    E = 0.311357 at r = 0.75 (alpha = 0.311357/0.75^4 = 0.98404, ~5 digits); xi = 1.15167
    for gamma = 5/3 (the constant quoted in the supernova-remnant literature, e.g.
    Ostriker & McKee 1988). The module is compared with the same numbers."""
    a3 = ClosedFormSedov(3, 1.4).alpha()
    assert a3 == pytest.approx(0.851072, rel=1e-6)
    assert module_xi(3, 1.4) == pytest.approx(0.851072 ** -0.2, rel=1e-6)
    assert round(module_xi(3, 1.4), 3) == 1.033
    a2 = ClosedFormSedov(2, 1.4).alpha()
    assert a2 == pytest.approx(0.311357 / 0.75 ** 4, rel=1e-4)
    assert module_xi(2, 1.4) ** -4 == pytest.approx(0.311357 / 0.75 ** 4, rel=1e-4)
    assert ClosedFormSedov(3, 5.0 / 3.0).xi() == pytest.approx(1.15167, abs=6e-6)
    assert blast_prefactor(3, 0.2, eos="ideal") == pytest.approx(1.15167, abs=6e-6)


# ---- ideal gas against the closed form ---------------------------------------------------
@pytest.mark.parametrize("nu,gamma", [(3, 5.0 / 3.0), (3, 1.4), (2, 1.4), (2, 2.0), (3, 2.0),
                                      (2, 1.01), (3, 1.01), (2, 6.99), (3, 6.99), (1, 1.4)])
def test_ideal_xi_matches_closed_form(nu, gamma):
    """The module docstring's claim: < 1e-12 relative (the measured error:
    docs/theory.md)."""
    ref = ClosedFormSedov(nu, gamma).xi()
    assert abs(module_xi(nu, gamma) / ref - 1.0) < 1e-12


def test_ideal_default_gamma_is_monatomic_and_phi_free():
    """gamma defaults to 1 + 2/d; the ideal-gas xi does not depend on phi."""
    for d in (2, 3):
        ref = ClosedFormSedov(d, 1.0 + 2.0 / d).xi()
        for phi in (0.01, 0.2, 0.7):
            assert abs(blast_prefactor(d, phi, eos="ideal") / ref - 1.0) < 1e-12


@pytest.mark.parametrize("nu,gamma", [(3, 5.0 / 3.0), (3, 1.4), (2, 1.4), (2, 2.0),
                                      (2, 1.01), (3, 6.99)])
def test_ideal_profiles_match_closed_form(nu, gamma):
    p = blast_profile(nu, 0.3, eos="ideal", n=10, gamma=gamma)
    assert p.gamma == gamma and p.eos == "ideal" and p.dim == nu
    assert p.compression == pytest.approx((gamma + 1.0) / (gamma - 1.0), rel=1e-14)
    ref = ClosedFormSedov(nu, gamma)
    for k, x in enumerate(p.x):
        rho, u, pr = ref.at(float(x))
        assert p.velocity[k] == pytest.approx(u, rel=1e-8)
        assert p.pressure[k] == pytest.approx(pr, rel=1e-8)
        assert p.density[k] == pytest.approx(rho, rel=1e-8, abs=1e-300)
    assert p.density[0] < p.density[-1]


# ---- hard particles: shock, limits, conservation ----------------------------------------------
@pytest.mark.parametrize("d", [2, 3])
def test_hard_compression_solves_rankine_hugoniot(d):
    """Behind a strong shock into cold gas (eta - 1) Z(phi eta) = d; eta decreases with
    phi (a stiffer gas compresses less) and tends to the ideal (g+1)/(g-1) = d + 1."""
    etas = []
    for phi in (1e-8, 0.2, 0.4, 0.7):
        if phi >= max_packing_fraction(d):
            continue
        eta = blast_profile(d, phi, n=2).compression
        assert (eta - 1.0) * z_hard(d, phi * eta) == pytest.approx(d, rel=1e-12)
        own = brentq(lambda e: (e - 1.0) * z_hard(d, phi * e) - d, 1.0 + 1e-12,
                     min(d + 1.0, 0.999999 / phi), xtol=1e-15)
        assert eta == pytest.approx(own, rel=1e-12)
        etas.append(eta)
    assert etas[0] == pytest.approx(d + 1.0, rel=1e-6)
    assert all(np.diff(etas) < 0)


@pytest.mark.parametrize("d", [2, 3])
def test_hard_tends_to_the_ideal_gas_as_phi_goes_to_zero(d):
    """Z = 1 + O(phi): the hard-particle xi approaches the closed-form ideal value (gamma =
    1 + 2/d), with a deviation linear in phi."""
    ref = ClosedFormSedov(d, 1.0 + 2.0 / d).xi()
    dev6 = blast_prefactor(d, 1e-6) / ref - 1.0
    dev5 = blast_prefactor(d, 1e-5) / ref - 1.0
    assert 0.0 < dev6 < 1e-5
    assert dev5 / dev6 == pytest.approx(10.0, rel=0.01)


@pytest.mark.parametrize("d,phi", [(2, 0.2), (3, 0.2), (2, 0.7), (3, 0.5)])
def test_shock_boundary_values(d, phi):
    """x = 1 is the state behind the front: mass rho0 D = rho1 (D - u1) gives
    u1/D = 1 - 1/eta; momentum p1 = rho0 D u1; energy e1 = (d/2) T1 = u1^2/2. The interior
    solution runs into that state (the next grid point is close to it)."""
    p = blast_profile(d, phi, n=20000)
    eta = p.compression
    mu = 1.0 - 1.0 / eta
    assert p.x[-1] == 1.0
    assert p.density[-1] == pytest.approx(eta, rel=1e-14)
    assert p.packing[-1] == pytest.approx(phi * eta, rel=1e-14)
    assert p.velocity[-1] == pytest.approx(mu, rel=1e-14)
    assert p.pressure[-1] == pytest.approx(mu, rel=1e-14)
    assert p.temperature[-1] == pytest.approx(mu * mu / d, rel=1e-12)
    for a, b in ((p.density, eta), (p.velocity, mu), (p.pressure, mu)):
        assert a[-2] == pytest.approx(b, rel=2e-3)


def _with_centre(x, a, centre):
    return np.concatenate(([0.0], x)), np.concatenate(([centre], a))


@pytest.mark.parametrize("d,phi,eos", [(2, 0.2, "hard"), (3, 0.2, "hard"), (2, 0.6, "hard"),
                                       (3, 0.6, "hard"), (2, 0.2, "ideal"), (3, 0.2, "ideal")])
def test_profile_conserves_mass_and_energy(d, phi, eos):
    """Swept mass: sigma int_0^1 G x^(nu-1) dx = sigma/nu (not imposed by the solver).
    Energy: E = rho0 (dR/dt)^2 R^nu J with J = sigma int (G U^2/2 + P/f) x^(nu-1) dx,
    f = p/(rho e) = (2/d) Z; with dR/dt = (2/(nu+2)) R/t this is
    R = (4J/(nu+2)^2)^(-1/(nu+2)) (E t^2/rho0)^(1/(nu+2)). Simpson on n = 20000 points
    (the profiles are smooth; the measured agreement: docs/theory.md)."""
    p = blast_profile(d, phi, eos=eos, n=20000)
    z = z_hard(d, p.packing) if eos == "hard" else np.ones_like(p.x)
    x, mass = _with_centre(p.x, p.density * p.x ** (d - 1), 0.0)
    assert d * simpson(mass, x=x) == pytest.approx(1.0, abs=1e-11)
    kinetic = 0.5 * p.density * p.velocity ** 2
    internal = p.pressure * d / (2.0 * z)
    x, dens = _with_centre(p.x, (kinetic + internal) * p.x ** (d - 1), 0.0)
    J = SIGMA[d] * simpson(dens, x=x)
    xi = (4.0 * J / (d + 2.0) ** 2) ** (-1.0 / (d + 2))
    assert xi == pytest.approx(p.xi, rel=1e-11)
    x, kin = _with_centre(p.x, kinetic * p.x ** (d - 1), 0.0)
    assert SIGMA[d] * simpson(kin, x=x) / J == pytest.approx(p.flow_fraction, rel=1e-10)


@pytest.mark.parametrize("d,phi", [(2, 0.2), (3, 0.2), (2, 0.6), (3, 0.6)])
def test_profile_satisfies_the_euler_equations(d, phi):
    """Residuals of the similarity Euler equations by central differences on the returned
    arrays, G = rho/rho0, U = u/(dR/dt), P = p/(rho0 (dR/dt)^2) (R ~ t^(2/(d+2))):
    mass (U - x) G' + G U' + (d-1) G U/x = 0; momentum -(d/2) U + (U - x) U' + P'/G = 0;
    energy flux (G U^2/2 + P/f)(U - x) + P U = 0; EOS p = n T Z."""
    p = blast_profile(d, phi, n=20000)
    x, G, U, P = p.x, p.density, p.velocity, p.pressure
    h = x[1] - x[0]
    sl = slice(int(0.3 / h), len(x) - 10)
    dG, dU, dP = (np.gradient(a, h)[sl] for a in (G, U, P))
    x, G, U, P, T, y = x[sl], G[sl], U[sl], P[sl], p.temperature[sl], p.packing[sl]
    mass = (U - x) * dG + G * dU + (d - 1) * G * U / x
    assert np.max(np.abs(mass) / (np.abs((U - x) * dG) + np.abs(G * dU))) < 1e-6
    mom = -0.5 * d * U + (U - x) * dU + dP / G
    assert np.max(np.abs(mom) / (0.5 * d * U + np.abs((U - x) * dU) + np.abs(dP / G))) < 1e-6
    eps = 0.5 * G * U * U + P * d / (2.0 * z_hard(d, y))
    assert np.max(np.abs(eps * (U - x) + P * U) / (P * U)) < 1e-9
    assert np.allclose(P, G * T * z_hard(d, y), rtol=1e-12, atol=0)


# ---- ranges and stability ------------------------------------------------------------------
@pytest.mark.parametrize("d", [2, 3])
def test_max_packing_fraction_is_where_the_shocked_gas_closes_up(d):
    """phi_max = phi_cp Z(phi_cp)/(Z(phi_cp) + d); just below it the shocked packing
    phi eta approaches close packing."""
    zc = z_hard(d, PHI_CP[d])
    pm = max_packing_fraction(d)
    assert pm == pytest.approx(PHI_CP[d] * zc / (zc + d), rel=1e-14)
    assert pm == pytest.approx({2: 0.8929, 3: 0.7204}[d], abs=5e-5)   # module docstring
    p = blast_profile(d, pm * (1.0 - 1e-10), n=2)
    assert p.packing[-1] < PHI_CP[d]
    assert p.packing[-1] == pytest.approx(PHI_CP[d], rel=1e-8)


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("frac", [0.99, 1.0 - 1e-9])
def test_dense_gas_is_stable(d, frac):
    phi = frac * max_packing_fraction(d)
    xi = blast_prefactor(d, phi)
    assert math.isfinite(xi) and xi > blast_prefactor(d, 0.5)
    p = blast_profile(d, phi, n=1000)
    for a in (p.density, p.velocity, p.pressure, p.temperature, p.packing):
        assert np.all(np.isfinite(a)) and np.all(a > 0)
    assert np.all(np.diff(p.density) > 0) and p.packing.max() < PHI_CP[d]


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("gamma", [1.01, 6.99])
def test_ideal_gamma_range_ends(d, gamma):
    """Finite xi; density and velocity rise outwards, the pressure too (up to 1e-8 of
    noise on the nearly flat core of gamma -> 1; the closed form is monotone there)."""
    assert math.isfinite(blast_prefactor(d, 0.2, eos="ideal", gamma=gamma))
    p = blast_profile(d, 0.2, eos="ideal", n=2000, gamma=gamma)
    assert np.all(np.isfinite(p.density)) and np.all(np.isfinite(p.pressure))
    assert np.all(np.diff(p.density) >= 0) and p.density[-1] > p.density[0]
    assert np.all(np.diff(p.velocity) > 0)
    assert np.all(np.diff(p.pressure) >= -1e-8 * p.pressure[-1])
    assert p.pressure[-1] > p.pressure[0]


def test_grid_size_ends():
    p2 = blast_profile(2, 0.2, n=2)
    assert isinstance(p2, BlastProfile) and p2.x.tolist() == [0.5, 1.0]
    big = blast_profile(2, 0.2, n=10 ** 6)
    assert big.x.shape == big.density.shape == big.temperature.shape == (10 ** 6,)
    assert big.x[-1] == 1.0 and big.x[0] == pytest.approx(1e-6, rel=1e-12)
    i = 10 ** 6 // 2 - 1
    assert big.x[i] == pytest.approx(0.5, rel=1e-12)
    for name in ("density", "velocity", "pressure", "temperature"):
        a = getattr(big, name)
        assert np.all(np.isfinite(a)) and not a.flags.writeable
        assert a[i] == pytest.approx(getattr(p2, name)[0], rel=1e-9)
        assert a[-1] == getattr(p2, name)[-1]


def test_xi_rises_smoothly_with_packing_2d():
    """xi(phi), hard disks, 30 points in [0.01, 0.6]: finite, no step above 5 %, no kink
    (second differences small against first ones), and increasing. The trend is the
    expected one: a denser gas is stiffer (Z grows), compresses less (eta -> 1) and holds
    less energy behind a front of given speed (rho1 (e1 + u1^2/2) = rho0 D^2 (eta-1)^2/eta),
    so a given E drives a larger front."""
    phi = np.linspace(0.01, 0.6, 30)
    xi = np.array([blast_prefactor(2, float(f)) for f in phi])
    assert np.all(np.isfinite(xi))
    step = np.diff(xi)
    assert np.all(step > 0)
    assert np.max(step / xi[:-1]) < 0.05
    assert np.max(np.abs(np.diff(step)) / step[:-1]) < 0.1


def test_xi_rises_with_packing_3d():
    phi = np.linspace(0.01, 0.7, 8)
    xi = np.array([blast_prefactor(3, float(f)) for f in phi])
    assert np.all(np.isfinite(xi)) and np.all(np.diff(xi) > 0)


# ---- input checks ---------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,message", [
    (dict(dim=4, phi=0.2), r"^dim must be 2 \(hard disks\) or 3 \(hard spheres\), got 4$"),
    (dict(dim=2.0, phi=0.2), r"^dim must be 2 .*got 2\.0$"),
    (dict(dim=True, phi=0.2), r"^dim must be 2 .*got True$"),
    (dict(dim=2, phi=0), r"^phi must be a number in \(0, 0\.892865\) for dim=2 .*got 0(\.0)?$"),
    (dict(dim=3, phi=float("nan")), r"^phi must be a number.*got nan$"),
    (dict(dim=2, phi=max_packing_fraction(2)), r"^phi must be a number in \(0, 0\.892865\)"),
    (dict(dim=3, phi=max_packing_fraction(3)), r"^phi must be a number in \(0, 0\.720417\)"),
    (dict(dim=2, phi=0.2, eos="vdw"), r"^eos must be one of 'hard', 'ideal'; got 'vdw'$"),
    (dict(dim=2, phi=0.2, gamma=1.4), r"^gamma applies only to eos='ideal'"),
    (dict(dim=2, phi=0.2, eos="ideal", gamma=0.5), r"^gamma must be a number in \[1\.01, 7\)"),
    (dict(dim=2, phi=0.2, eos="ideal", gamma=7.0), r"^gamma must be a number in \[1\.01, 7\)"),
    (dict(dim=2, phi=0.95, eos="ideal"), r"^phi must be a number in \(0, 0\.9069"),
])
def test_bad_input_raises_one_clear_error(kwargs, message):
    for fn in (blast_prefactor, blast_profile):
        with pytest.raises(InputError, match=message):
            fn(**kwargs)


@pytest.mark.parametrize("n", [1, 0, 10 ** 6 + 1, 2.0, True])
def test_bad_grid_size(n):
    with pytest.raises(InputError, match=r"^n must be a whole number in \[2, 1e\+06\], got "):
        blast_profile(2, 0.2, n=n)


def test_max_packing_fraction_checks_dim():
    with pytest.raises(InputError, match=r"^dim must be 2"):
        max_packing_fraction(1)


def test_exported_from_theory():
    for name in ("BlastProfile", "blast_prefactor", "blast_profile", "max_packing_fraction"):
        assert name in theory.__all__ and getattr(theory, name) is getattr(sedov, name)
