"""theory.substrate: the shell slowed by linear drag or Coulomb friction.

Oracles independent of the code under test: the ODEs of the shell integrated by
scipy.integrate.solve_ivp (in S = R^(d+1), which is regular at R = 0), the arrest time
as a quadrature of M/P dR (scipy quad with the (1 - x)^(-1/2) weight, and mpmath), the
incomplete beta function and its inverse in 50-digit mpmath, the free law written out
with V_2 = pi, V_3 = 4 pi/3, and the exact kinematics of the last stage.
"""
import math

import mpmath
import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

import theory
from shockbase.errors import InputError

V = {1: 2.0, 2: math.pi, 3: 4.0 * math.pi / 3.0}
P0, RHO = 2.0, 0.3


def _free(t, d, P0=P0, rho=RHO):
    return ((d + 1) * P0 * t / (rho * V[d])) ** (1.0 / (d + 1))


def _ivp(d, gamma=0.0, mu_g=0.0, t_end=1.0, t_eval=None):
    """The shell: dS/dt = (d+1) P/(rho V_d), S = R^(d+1); dP/dt = -gamma P - mu_g rho V_d
    R^d (Coulomb while P > 0, stopped by an event at P = 0)."""
    m = RHO * V[d]

    def rhs(t, y):
        S, P = max(y[0], 0.0), y[1]
        return [(d + 1) * P / m, -gamma * P - mu_g * m * S ** (d / (d + 1.0))]

    stop = lambda t, y: y[1]
    stop.terminal, stop.direction = True, -1
    return solve_ivp(rhs, (0.0, t_end), [0.0, P0], method="DOP853", rtol=1e-12,
                     atol=1e-14, t_eval=t_eval, events=stop if mu_g > 0 else None)


# ---- free limit ---------------------------------------------------------------------
@pytest.mark.parametrize("d", [1, 2, 3])
def test_free_shell_is_the_papers_law_with_its_amplitude(d):
    t = np.array([0.0, 1e-9, 1.0, 1e6])
    np.testing.assert_allclose(theory.free_shell_radius(t, P0, RHO, d), _free(t, d),
                               rtol=1e-14)
    # the exponent is the paper's 1/(d+1)
    r1, r2 = theory.free_shell_radius([1.0, 10.0], P0, RHO, d)
    assert math.log10(r2 / r1) == pytest.approx(theory.radial_momentum_exponent(d), rel=1e-13)


@pytest.mark.parametrize("d", [2, 3])
def test_no_substrate_is_the_free_shell_and_weak_substrates_tend_to_it(d):
    t = np.logspace(-3, 3, 7)
    free = _free(t, d)
    np.testing.assert_allclose(theory.drag_shell_radius(t, 0.0, P0, RHO, d), free, rtol=1e-14)
    np.testing.assert_allclose(theory.coulomb_shell_radius(t, 0.0, P0, RHO, d), free,
                               rtol=1e-14)
    for eps in (1e-6, 1e-9):
        # drag: R^(d+1) = R_free^(d+1) (1 - gamma t/2 + ...)
        g = eps / t[-1]
        r = theory.drag_shell_radius(t, g, P0, RHO, d)
        np.testing.assert_allclose(r / free, 1.0 - g * t / (2 * (d + 1)), rtol=2 * eps ** 2 + 1e-15)
        # Coulomb: t/t_* -> 0, R -> R_free
        r = theory.coulomb_shell_radius(t, eps, P0, RHO, d)
        x = t / theory.coulomb_arrest_time(eps, P0, RHO, d)
        assert np.all(r <= free)
        assert np.max(np.abs(r / free - 1)) < 2 * np.max(x) ** (1 / ((d + 1) / (2 * d + 1)))
    assert np.isinf(theory.drag_arrest_radius(0.0, P0, RHO, d))
    assert np.isinf(theory.coulomb_arrest_radius(0.0, P0, RHO, d))
    assert np.isinf(theory.coulomb_arrest_time(0.0, P0, RHO, d))


# ---- linear drag --------------------------------------------------------------------
@pytest.mark.parametrize("d", [1, 2, 3])
@pytest.mark.parametrize("gamma", [0.05, 3.0])
def test_drag_radius_matches_the_integrated_shell(d, gamma):
    t = np.logspace(-3, 2, 30) / gamma
    sol = _ivp(d, gamma=gamma, t_end=t[-1], t_eval=t)
    assert sol.success
    R_ode = sol.y[0] ** (1.0 / (d + 1))
    np.testing.assert_allclose(theory.drag_shell_radius(t, gamma, P0, RHO, d), R_ode, rtol=1e-9)
    np.testing.assert_allclose(sol.y[1], P0 * np.exp(-gamma * t), rtol=1e-9, atol=1e-12)
    R_inf = theory.drag_arrest_radius(gamma, P0, RHO, d)
    assert R_inf == pytest.approx(((d + 1) * P0 / (gamma * RHO * V[d])) ** (1 / (d + 1)),
                                  rel=1e-14)
    assert R_ode[-1] == pytest.approx(R_inf, rel=1e-12)      # e^-100: arrested
    assert theory.drag_arrest_time(gamma) == pytest.approx(1.0 / gamma, rel=1e-15)
    # the free law reaches R_inf at t = tau
    assert _free(1.0 / gamma, d) == pytest.approx(R_inf, rel=1e-13)


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("z", [1e-300, 1e-12, 1e-3, 0.5, 2.0, 40.0, 1e3, 1e300])
def test_drag_at_extreme_gamma_t_against_mpmath(d, z):
    mpmath.mp.dps = 50
    gamma = 0.7
    t = z / gamma
    ref = (mpmath.mpf(d + 1) * P0 / (mpmath.mpf(gamma) * RHO * mpmath.mpf(V[d]))
           * -mpmath.expm1(-mpmath.mpf(z))) ** (mpmath.mpf(1) / (d + 1))
    got = theory.drag_shell_radius(t, gamma, P0, RHO, d)
    assert float(got) == pytest.approx(float(ref), rel=4e-15)
    g_ref = (-mpmath.expm1(-mpmath.mpf(z))) ** (mpmath.mpf(1) / (d + 1))
    assert float(theory.drag_growth(z, d)) == pytest.approx(float(g_ref), rel=4e-15)
    lg = theory.drag_log_growth(math.log(z), d)
    assert float(lg) == pytest.approx(float(mpmath.log(g_ref)), rel=1e-14, abs=1e-300)


def test_drag_log_growth_ends_and_late_kinematics():
    d = 2
    assert theory.drag_log_growth(-np.inf, d) == -np.inf
    assert theory.drag_log_growth(np.inf, d) == 0.0
    with np.errstate(all="raise"):
        lg = theory.drag_log_growth(np.array([-1e4, -745.0, 0.0, 745.0, 1e4]), d)
    assert np.all(np.isfinite(lg)) and np.all(np.diff(lg) >= 0)
    assert lg[0] == -1e4 / 3
    # late: dR/dt = gamma (R_inf - R)
    gamma, t, h = 0.5, 30.0, 1e-3
    R = lambda s: theory.drag_shell_radius(s, gamma, P0, RHO, d)
    R_inf = theory.drag_arrest_radius(gamma, P0, RHO, d)
    rdot = (R(t + h) - R(t - h)) / (2 * h)
    # R_inf - R is ~1e-7 R_inf here: relative rounding ~1e-9 in the difference
    assert rdot == pytest.approx(gamma * (R_inf - R(t)), rel=1e-5)


# ---- Coulomb friction ---------------------------------------------------------------
@pytest.mark.parametrize("d", [1, 2, 3])
@pytest.mark.parametrize("mu_g", [1e-3, 0.4])
def test_coulomb_arrest_and_radius_match_the_integrated_shell(d, mu_g):
    t_star = theory.coulomb_arrest_time(mu_g, P0, RHO, d)
    R_star = theory.coulomb_arrest_radius(mu_g, P0, RHO, d)
    sol = _ivp(d, mu_g=mu_g, t_end=10 * t_star)
    assert sol.status == 1 and sol.t_events[0].size == 1       # stopped by P = 0
    assert sol.t_events[0][0] == pytest.approx(t_star, rel=1e-9)
    assert sol.y_events[0][0][0] ** (1 / (d + 1)) == pytest.approx(R_star, rel=1e-9)
    t = t_star * np.concatenate([np.logspace(-6, -0.1, 25), [0.99, 0.999]])
    sol = _ivp(d, mu_g=mu_g, t_end=t[-1], t_eval=t)
    np.testing.assert_allclose(theory.coulomb_shell_radius(t, mu_g, P0, RHO, d),
                               sol.y[0] ** (1 / (d + 1)), rtol=1e-9)
    # P(R) against the integration too (as P^2, which is linear in R^(2d+1): P itself
    # amplifies the integration's error in R near R_*)
    R_ode = sol.y[0] ** (1 / (d + 1))
    np.testing.assert_allclose(theory.coulomb_shell_momentum(R_ode, mu_g, P0, RHO, d) ** 2,
                               sol.y[1] ** 2, rtol=1e-8, atol=1e-9 * P0 ** 2)


@pytest.mark.parametrize("d", [2, 3])
def test_coulomb_closed_forms_written_out(d):
    """R_* from P^2 = P0^2 - 2 mu_g rho^2 V^2 R^(2d+1)/(2d+1) = 0; t_* = int_0^R_* M/P dR
    by quadrature (x = R/R_*: x^d / sqrt(1 - x^(2d+1)), the end singularity as a weight)."""
    mu_g = 0.03
    m = RHO * V[d]
    k = 2 * d + 1
    R_star = (k * P0 ** 2 / (2 * mu_g * m ** 2)) ** (1 / k)
    assert theory.coulomb_arrest_radius(mu_g, P0, RHO, d) == pytest.approx(R_star, rel=1e-14)
    q = lambda x: sum(x ** j for j in range(k))      # (1 - x^k)/(1 - x)
    integral, err = quad(lambda x: x ** d / math.sqrt(q(x)), 0.0, 1.0, weight="alg",
                         wvar=(0.0, -0.5), epsabs=0, epsrel=1e-13)
    t_star = m * R_star ** (d + 1) / P0 * integral
    assert theory.coulomb_arrest_time(mu_g, P0, RHO, d) == pytest.approx(t_star, rel=1e-12)
    mpmath.mp.dps = 30
    ref = mpmath.quad(lambda x: x ** d / mpmath.sqrt(1 - x ** k), [0, 1])
    assert integral == pytest.approx(float(ref), rel=1e-13)
    # t(R) at R < R_* by quadrature, against coulomb_growth_time
    for y in (0.1, 0.5, 0.9, 0.999):
        part = float(mpmath.quad(lambda x: x ** d / mpmath.sqrt(1 - x ** k), [0, y]))
        assert theory.coulomb_growth_time(y, d) == pytest.approx(part / float(ref), rel=1e-12)


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("x", [1e-300, 1e-30, 1e-21, 1e-19, 1e-6, 0.3, 0.5, 0.5000001, 0.9,
                               1 - 1e-6, 1 - 1e-12])
def test_coulomb_growth_inverts_the_incomplete_beta_function(d, x):
    mpmath.mp.dps = 50
    a = mpmath.mpf(d + 1) / (2 * d + 1)
    k = 2 * d + 1
    lg = theory.coulomb_log_growth(math.log(x), d)
    # I_U(a, 1/2) at U = g^k must give back x; near x = 1 test 1 - x (the hard end)
    U = mpmath.exp(k * mpmath.mpf(float(lg)))
    I = mpmath.betainc(a, 0.5, 0, U, regularized=True)
    if x < 0.9:
        assert float(I / x) == pytest.approx(1.0, abs=1e-13 * k)
    else:
        one_minus = mpmath.betainc(0.5, a, 0, 1 - U, regularized=True)
        assert float(one_minus / (1 - mpmath.mpf(x))) == pytest.approx(1.0, abs=1e-9)
    assert theory.coulomb_growth(x, d) == pytest.approx(math.exp(lg), rel=1e-15)


@pytest.mark.parametrize("d", [2, 3])
def test_coulomb_end_of_the_run(d):
    mu_g = 0.02
    R_star = theory.coulomb_arrest_radius(mu_g, P0, RHO, d)
    t_star = theory.coulomb_arrest_time(mu_g, P0, RHO, d)
    # at the end the shell stops like one particle: R_* - R = (mu_g/2) (t_* - t)^2
    for eps in (1e-3, 1e-4):
        dt = eps * t_star
        R = theory.coulomb_shell_radius(t_star - dt, mu_g, P0, RHO, d)
        assert (R_star - R) / (0.5 * mu_g * dt ** 2) == pytest.approx(1.0, abs=5 * eps)
    # monotone up to t_*, exactly R_* from there on
    t = t_star * (1 - np.logspace(-2, -15, 200))
    R = theory.coulomb_shell_radius(t, mu_g, P0, RHO, d)
    assert np.all(np.diff(R) >= 0) and np.all(R <= R_star)
    after = theory.coulomb_shell_radius(t_star * np.array([1.0, 1 + 1e-12, 2.0, 1e300, np.inf]),
                                        mu_g, P0, RHO, d)
    assert np.all(after == R_star)
    # ln(R/R_*) just below t_* keeps its relative precision (it is ~ -(t_* - t)^2)
    eps = 1e-9
    lg = theory.coulomb_log_growth(math.log1p(-eps), d)
    mpmath.mp.dps = 50
    a = mpmath.mpf(d + 1) / (2 * d + 1)
    w0 = (mpmath.mpf(eps) * mpmath.beta(0.5, a) / 2) ** 2      # I_w(1/2, a) ~ 2 sqrt(w)/B
    w = mpmath.findroot(lambda w: mpmath.betainc(0.5, a, 0, w, regularized=True)
                        - mpmath.mpf(eps), (0.9 * w0, 1.1 * w0))
    assert float(lg) == pytest.approx(float(mpmath.log(1 - w) / (2 * d + 1)), rel=1e-8)


@pytest.mark.parametrize("d", [2, 3])
def test_arrest_scaling_with_strength_and_momentum(d):
    for law, R_f, t_f in (("drag", lambda s, p: theory.drag_arrest_radius(s, p, RHO, d),
                           lambda s, p: theory.drag_arrest_time(s)),
                          ("coulomb", lambda s, p: theory.coulomb_arrest_radius(s, p, RHO, d),
                           lambda s, p: theory.coulomb_arrest_time(s, p, RHO, d))):
        e = theory.arrest_exponents(law, d)
        s, p = 0.01, 3.0
        assert math.log(R_f(10 * s, p) / R_f(s, p), 10) == pytest.approx(e["R_s"], abs=1e-13)
        assert math.log(R_f(s, 10 * p) / R_f(s, p), 10) == pytest.approx(e["R_P0"], abs=1e-13)
        assert math.log(t_f(10 * s, p) / t_f(s, p), 10) == pytest.approx(e["t_s"], abs=1e-13)
        assert math.log(t_f(s, 10 * p) / t_f(s, p), 10) == pytest.approx(e["t_P0"], abs=1e-13)
    e = theory.arrest_exponents("coulomb", 2)
    assert (e["R_P0"], e["R_s"], e["t_P0"], e["t_s"]) == pytest.approx((0.4, -0.2, 0.2, -0.6))


def test_arrays_broadcast():
    t = np.array([[1.0], [2.0]])
    r = theory.coulomb_shell_radius(t, np.array([0.01, 0.1, 0.0]), P0, RHO, 2)
    assert r.shape == (2, 3)
    assert r[1, 2] == pytest.approx(_free(2.0, 2), rel=1e-14)
    assert isinstance(theory.drag_shell_radius(1.0, 0.1, P0, RHO, 2), np.floating)


@pytest.mark.parametrize("call,match", [
    (lambda: theory.drag_shell_radius(-1.0, 0.1, P0, RHO, 2), "t must be non-negative"),
    (lambda: theory.drag_shell_radius(1.0, -0.1, P0, RHO, 2), "gamma must be non-negative"),
    (lambda: theory.drag_shell_radius(1.0, np.inf, P0, RHO, 2), "gamma must be finite"),
    (lambda: theory.drag_arrest_radius(0.1, 0.0, RHO, 2), "P0 must be positive"),
    (lambda: theory.coulomb_shell_radius(np.nan, 0.1, P0, RHO, 2), "t must not be NaN"),
    (lambda: theory.coulomb_shell_radius(1.0, 0.1, P0, -RHO, 2), "rho must be positive"),
    (lambda: theory.coulomb_arrest_time(0.1, P0, RHO, 0), "d must be positive"),
    (lambda: theory.coulomb_arrest_radius("a", P0, RHO, 2), "mu_g must be a real number"),
    (lambda: theory.coulomb_shell_radius([1.0, 2.0], [0.1, 0.2, 0.3], P0, RHO, 2),
     "must broadcast"),
    (lambda: theory.coulomb_growth_time(1.5, 2), r"y = R/R_\* must lie in \[0, 1\]"),
    (lambda: theory.coulomb_shell_momentum(1e3, 0.1, P0, RHO, 2), "R must not exceed"),
    (lambda: theory.coulomb_growth(-0.5, 2), "x must be non-negative"),
    (lambda: theory.drag_log_growth(np.nan, 2), "log_x must not be NaN"),
    (lambda: theory.arrest_exponents("viscous", 2), "law must be 'drag' or 'coulomb'"),
    (lambda: theory.arrest_exponents("drag", -1), "d must be"),
])
def test_bad_input_is_one_line_input_error(call, match):
    with pytest.raises(InputError, match=match) as exc:
        call()
    assert "\n" not in str(exc.value)


def test_no_warnings_for_finite_input():
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        theory.coulomb_shell_radius(np.array([0.0, 1e-300, 1.0, 1e300]), 0.1, P0, RHO, 2)
        theory.drag_shell_radius(np.array([0.0, 1e-300, 1.0, 1e300]), 0.1, P0, RHO, 3)
        theory.coulomb_growth(np.array([0.0, 1e-300, 0.5, 1.0, 1e300]), 3)
        theory.drag_growth(np.array([0.0, 1e-300, 0.5, 1.0, 1e300]), 2)
        theory.coulomb_growth_time(np.array([0.0, 1e-300, 0.5, 1.0]), 2)
