"""Physical scales, the exact 1D sticky solution (and BCK's inconsistency with it),
scaling laws."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import theory


# ---------------------------------------------------------------- scales
def test_unit_ball_volume():
    np.testing.assert_allclose(theory.unit_ball_volume([1, 2, 3, 4]),
                               [2.0, np.pi, 4 * np.pi / 3, np.pi**2 / 2], rtol=1e-15)
    with pytest.raises(ValueError, match="d must be positive, got -1"):
        theory.unit_ball_volume(-1)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
def test_scales_match_paper_formula_and_ode(d):
    E0, N, r, rho0 = 3.0, 0.2, 0.4, 1.7
    sc = theory.bck_scales(E0, N, r, rho0, d)
    om = theory.unit_ball_volume(d)
    k = N * (1 - r**2)
    # the formula as printed under Eq. (6)
    assert sc.R0 == pytest.approx(2 / k, rel=1e-15)
    assert sc.t0 == pytest.approx(1 / np.sqrt(E0 * k ** (d + 2) / (rho0 * om * 2 ** (d + 1))), rel=1e-13)
    # independent: integrate dR/dt = V from E = rho0 Omega R^d V^2/2 with E = E0 exp(-kR)
    def rhs(t, R):
        return [np.sqrt(2 * E0 * np.exp(-k * R[0]) / (rho0 * om * R[0] ** d))]
    t_start = 1e-6 * sc.t0
    R_start = sc.R0 * theory.bck_radius_short_time(1e-6, d, order=4)
    ts = np.array([0.1, 1.0, 10.0, 100.0]) * sc.t0
    sol = solve_ivp(rhs, (t_start, ts[-1]), [R_start], t_eval=ts, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(sc.radius(ts), sol.y[0], rtol=1e-7)
    np.testing.assert_allclose(sc.time(sc.radius(ts)), ts, rtol=1e-13)
    # energy law Eq. energy_soln
    np.testing.assert_allclose(sc.energy(sc.R0), E0 * np.exp(-2.0), rtol=1e-15)


def test_elastic_limit_no_division_by_zero():
    sc = theory.bck_scales(1.0, 0.5, 1.0, 1.0, 2)
    assert sc.elastic and sc.R0 == np.inf and sc.t0 == np.inf
    t = np.array([0.5, 2.0, 8.0])
    R = sc.radius(t)
    assert np.all(np.isfinite(R))
    # Sedov law in d = 2: R = [2 sqrt(2 E0/(rho0 pi)) t]^(1/2)
    np.testing.assert_allclose(R, np.sqrt(2 * np.sqrt(2 / np.pi) * t), rtol=1e-15)
    np.testing.assert_allclose(sc.time(R), t, rtol=1e-14)
    assert sc.energy(10.0) == 1.0
    # continuity: nearly elastic BCK tends to the elastic law
    near = theory.bck_scales(1.0, 0.5, 1 - 1e-10, 1.0, 2)
    np.testing.assert_allclose(near.radius(t), R, rtol=1e-8)
    assert theory.bck_scales(1.0, 0.0, 0.3, 1.0, 3).elastic


def test_scales_domain():
    with pytest.raises(ValueError, match="r must be <= 1"):
        theory.bck_scales(1, 1, 1.5, 1, 2)
    with pytest.raises(ValueError, match="E0 must be positive"):
        theory.bck_scales(0, 1, 0.5, 1, 2)
    with pytest.raises(ValueError, match="rho0 must not be NaN"):
        theory.bck_scales(1, 1, 0.5, np.nan, 2)
    with pytest.raises(ValueError, match="d must be positive"):
        theory.bck_scales(1, 1, 0.5, 1, 0)


# ---------------------------------------------------------------- sticky 1D
def _simulate_sticky(a, v0, kmax):
    """Independent event loop: aggregate of k+1 particles at speed v0/(k+1) covers a."""
    t, ts = 0.0, [0.0]
    for k in range(kmax):
        t += a / (v0 / (k + 1))
        ts.append(t)
    return np.array(ts)


def test_sticky_collision_times_match_event_loop():
    a, v0 = 0.7, 1.3
    ts = _simulate_sticky(a, v0, 2000)
    k = np.arange(2001)
    np.testing.assert_allclose(theory.sticky_1d_collision_time(k, a, v0), ts, rtol=1e-12)


def test_sticky_staircase_exact_at_collision_instants():
    a, v0 = 0.7, 1.3
    k = np.arange(0, 200001)
    tk = theory.sticky_1d_collision_time(k, a, v0)
    np.testing.assert_array_equal(theory.sticky_1d_collisions(tk, a, v0), k)
    before = np.nextafter(tk[1:], -np.inf)
    np.testing.assert_array_equal(theory.sticky_1d_collisions(before, a, v0), k[1:] - 1)
    mid = 0.5 * (tk[1:] + tk[:-1])
    np.testing.assert_array_equal(theory.sticky_1d_collisions(mid, a, v0), k[:-1])
    assert theory.sticky_1d_collisions(0.0, a, v0) == 0


def test_sticky_observables_and_continuum_limits():
    a, v0, m = 2.0, 0.5, 3.0
    t = theory.sticky_1d_collision_time(np.array([1, 10, 1000]), a, v0)
    np.testing.assert_array_equal(theory.sticky_1d_radius(t, a, v0), [2.0, 20.0, 2000.0])
    np.testing.assert_allclose(theory.sticky_1d_velocity(t, a, v0), v0 / np.array([2, 11, 1001]))
    np.testing.assert_allclose(theory.sticky_1d_energy(t, a, v0, m),
                               m * v0**2 / (2 * np.array([2, 11, 1001])))
    kc = theory.sticky_1d_collisions_continuous(t, a, v0)
    np.testing.assert_allclose(kc, [1, 10, 1000], rtol=1e-14)
    assert theory.sticky_1d_collisions_continuous(1e-30, a, v0) == pytest.approx(2 * 1e-30 * v0 / a)
    tl = 1e8
    R = theory.sticky_1d_radius(tl, a, v0)
    assert R / theory.sticky_1d_radius_continuum(tl, a, v0) == pytest.approx(1, abs=1e-3)
    E = theory.sticky_1d_energy(tl, a, v0, m)
    assert E / theory.sticky_1d_energy_continuum(R, a, v0, m) == pytest.approx(1, abs=1e-3)


def test_bck_is_inconsistent_with_exact_1d_sticky_solution():
    """As the paper argues (Sec. BCK model and Analysis): for d = 1, r = 0 the exact
    energy is ~ 1/R and R ~ sqrt(t); BCK gives E ~ exp(-2R/R0) and R ~ R0 ln t."""
    a, v0, m = 1.0, 1.0, 1.0
    k = np.arange(10, 100001)
    t = theory.sticky_1d_collision_time(k, a, v0)
    R = theory.sticky_1d_radius(t, a, v0)
    E = theory.sticky_1d_energy(t, a, v0, m)
    # 1) best BCK energy law ln E = c - kappa R fitted over the data: residuals O(1)
    kappa, c = np.polyfit(R, np.log(E), 1)
    assert np.max(np.abs(np.log(E) - (c + kappa * R))) > 1.0
    # while the exact E R -> m v0^2 a / 2 and the radial-momentum invariant is constant
    inv = theory.radial_momentum_invariant(R, E, 1.0)
    np.testing.assert_allclose(inv[-1], np.sqrt(m * v0**2 * a / 2), rtol=1e-4)
    # BCK's invariant decays exponentially for any R0
    sc = theory.bck_scales(E0=0.5, N=1.0, r=0.0, rho0=1.0, d=1)
    Rb = np.array([10.0, 100.0])
    assert np.all(np.diff(theory.radial_momentum_invariant(Rb, sc.energy(Rb), 1.0)) < 0)
    # 2) growth: local exponent d ln R/d ln t of the exact solution -> 1/2 (= 1/(d+1)),
    #    of BCK -> 1/ln tau -> 0, at the same tau
    slope_exact = np.polyfit(np.log(t[-1000:]), np.log(R[-1000:]), 1)[0]
    assert slope_exact == pytest.approx(theory.radial_momentum_exponent(1.0), abs=1e-3)
    tau = np.array([1e20, 1e21])
    yb = theory.bck_radius(tau, 1.0)
    slope_bck = np.diff(np.log(yb))[0] / np.diff(np.log(tau))[0]
    assert slope_bck < 0.03


def test_sticky_domain():
    with pytest.raises(ValueError, match="a must be positive"):
        theory.sticky_1d_collisions(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="t must be non-negative"):
        theory.sticky_1d_radius(-1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="v0 must not be NaN"):
        theory.sticky_1d_energy(1.0, 1.0, np.nan, 1.0)


# ---------------------------------------------------------------- scaling laws
@pytest.mark.parametrize("d", [1.0, 2.0, 3.0, 2.5])
def test_radial_momentum_law_from_ode(d):
    # Omega R^d V = P: integrate and measure the exponent and the invariant
    P, om, rho = 1.0, theory.unit_ball_volume(d), 1.0
    sol = solve_ivp(lambda t, R: [P / (om * rho * R[0] ** d)], (1.0, 1e6), [1.0],
                    t_eval=np.geomspace(1e4, 1e6, 20), rtol=1e-10, atol=1e-12)
    slope = np.polyfit(np.log(sol.t), np.log(sol.y[0]), 1)[0]
    assert slope == pytest.approx(theory.radial_momentum_exponent(d), abs=2e-3)
    V = P / (om * rho * sol.y[0] ** d)
    E = 0.5 * rho * om * sol.y[0] ** d * V**2
    inv = theory.radial_momentum_invariant(sol.y[0], E, d)
    np.testing.assert_allclose(inv, inv[0], rtol=1e-8)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
def test_sedov_exponent_from_energy_conservation(d):
    sc = theory.bck_scales(1.0, 0.0, 0.0, 1.0, d)  # N = 0: no dissipation
    t = np.array([1.0, 1e4])
    slope = np.diff(np.log(sc.radius(t)))[0] / np.diff(np.log(t))[0]
    assert slope == pytest.approx(theory.sedov_exponent(d), rel=1e-13)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
def test_crossover_time_exponent(d):
    # V(t) = dR/dt with R = t^{1/(d+1)}; t_x solves V(t_x) = Lambda V(1)
    Lam = np.array([1e-3, 1e-4])
    x = theory.radial_momentum_exponent(d)
    tc = (Lam) ** (1.0 / (x - 1.0))  # V ∝ t^{x-1}
    p = np.diff(np.log(tc))[0] / np.diff(np.log(Lam))[0]
    assert p == pytest.approx(theory.crossover_time_exponent(d), rel=1e-12)
    np.testing.assert_allclose(theory.ambient_crossover_time(Lam, d), tc, rtol=1e-12)
    assert theory.rim_speed_exponent(d) == pytest.approx(x - 1.0)
    if d == 2.0:
        assert theory.crossover_time_exponent(2.0) == -1.5  # paper: t_c ~ Lambda^{-3/2}, our t_x


def test_ambient_scaling_variables_collapse():
    # synthetic R = t^{1/3} f(t Lambda^{3/2}) for two Lambda collapses onto one curve
    f = lambda x: 1.0 / (1.0 + x)  # noqa: E731
    xs = np.geomspace(1e-2, 1e2, 9)
    for Lam in (1e-2, 1e-3):
        t = xs / Lam**1.5
        R = t ** (1 / 3) * f(t * Lam**1.5)
        x, fx = theory.ambient_scaling_variables(t, R, Lam, d=2)
        np.testing.assert_allclose(x, xs, rtol=1e-12)
        np.testing.assert_allclose(fx, f(xs), rtol=1e-12)


def test_bck_energy():
    np.testing.assert_allclose(theory.bck_energy([0.0, 1.0], 2.0, 0.5, 0.0), [2.0, 2 * np.exp(-0.5)])
    assert theory.bck_energy(5.0, 2.0, 0.5, 1.0) == 2.0
