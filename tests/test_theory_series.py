"""The sympy derivation (run here, not only once), the coefficient tables used by the
numeric code, the paper's Eq. (7) coefficient, and measured convergence
exponents of the truncated series against 50-digit mpmath."""
import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import theory
from theory import asymptotics as A
from theory import series as S
from theory.reference import ref_radius_from_log_tau


def test_sympy_derivation_reproduces_numeric_table():
    c = S.large_time_coefficients(6)
    for (n, j), poly in A.LARGE_TIME_COEFFICIENTS.items():
        expr = sum(sp.Rational(f.numerator, f.denominator) * S.s**k for k, f in enumerate(poly))
        assert sp.expand(expr - c[(n, j)]) == 0, (n, j)
    # and nothing derived is missing from the table
    assert {k for k, v in c.items() if v != 0} == set(A.LARGE_TIME_COEFFICIENTS)


def test_large_time_series_solves_the_equation_symbolically():
    # substitute the derived series back into alpha = y + s ln y + ln g(y): the residual
    # must be O(L^3/alpha^3) (evaluated with 40 digits at two large alpha)
    y = S.large_time_series(2)
    a = sp.Symbol("alpha", positive=True)
    for sv in (sp.Rational(1, 2), sp.Rational(3, 2)):
        yy = y.subs(S.s, sv)
        g = 1 - sv / yy + sv * (sv - 1) / yy**2 - sv * (sv - 1) * (sv - 2) / yy**3
        res = [abs(float((yy + sv * sp.log(yy) + sp.log(g) - a).subs(a, av).evalf(40)))
               / np.log(av) ** 3 for av in (1e4, 1e5)]
        slope = np.log(res[1] / res[0]) / np.log(10.0)
        assert -3.2 < slope < -2.8


def test_short_time_sympy_vs_numeric_lagrange():
    b = S.short_time_coefficients(6)
    for d in (1.0, 2.0, 3.0, 0.37, 9.0):
        num = A.short_time_coefficients(d, 6)
        for n in range(7):
            assert float(b[n].subs(S.s, sp.Rational(d).limit_denominator(1000) / 2)) == pytest.approx(
                num[n], rel=1e-13, abs=1e-15)
    assert sp.simplify(b[1] + 1 / (S.s + 2)) == 0


def test_paper_coefficient_of_ln_alpha_over_alpha2():
    # derived bracket coefficient d^2/4, printed d/2; they agree only at d = 2
    disc = S.paper_discrepancy()
    d = sp.Symbol("d", positive=True)
    assert sp.simplify(disc - d * (d - 2) / 4) == 0
    assert disc.subs(d, 2) == 0 and disc.subs(d, 1) == sp.Rational(-1, 4)
    c = S.large_time_coefficients(1)
    assert c[(0, 1)] == -S.s and c[(1, 1)] == S.s**2 and c[(1, 0)] == S.s


@pytest.mark.parametrize("d", [1.0, 3.0, 6.0])
def test_paper_printed_formula_is_worse_than_derived_for_d_not_2(d):
    """Numerical evidence: with the printed (d/2) L/alpha^2 the error of y is
    -[(s^2 - s) L + s]/alpha; with the derived s^2 it is -s/alpha (no L)."""
    s = d / 2
    alphas = np.array([1e3, 1e4, 1e5])
    exact = np.array([float(ref_radius_from_log_tau(a, d, dps=30)) for a in alphas])
    L = np.log(alphas)
    paper = alphas * (1 - s * L / alphas + s * L / alphas**2)
    err_paper = paper - exact
    err_ours = theory.bck_radius_large_time(alphas, d) - exact
    assert np.all(np.abs(err_ours) < np.abs(err_paper))
    # the limits are approached with relative corrections O(L^2/alpha)
    dev_ours = np.abs(alphas * err_ours / -s - 1)
    dev_paper = np.abs(alphas * err_paper / -((s * s - s) * L + s) - 1)
    assert np.all(np.diff(dev_ours) < 0) and dev_ours[-1] < 0.01
    assert dev_paper[-1] < 0.01


def test_paper_formula_is_right_for_d2():
    alphas = np.array([1e3, 1e5])
    L = np.log(alphas)
    paper = alphas * (1 - L / alphas + L / alphas**2)
    np.testing.assert_allclose(paper, theory.bck_radius_large_time(alphas, 2.0), rtol=1e-15)


def _fit_slope(x, y):
    return np.polyfit(np.log(x), np.log(y), 1)[0]


# (order, alpha range): the error of y must scale like the first omitted term L^j/alpha^n
LARGE_CASES = [(1, (1e3, 1e6)), (2, (1e3, 1e6)), (3, (1e3, 1e6)), (4, (1e2, 1e4)),
               (5, (1e2, 1e4))]


def _exact_and_error(alphas, d, order):
    exact = [ref_radius_from_log_tau(a, d, dps=40) for a in alphas]
    approx = theory.bck_radius_large_time(alphas, d, order=order)
    with mp.workdps(40):
        err = np.array([float(abs(mp.mpf(float(y)) - e)) for y, e in zip(approx, exact)])
    assert np.all(err > 100 * np.finfo(float).eps * alphas)  # far above round-off
    return err


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
@pytest.mark.parametrize("order,arange", LARGE_CASES)
def test_large_time_error_exponent(order, arange, d):
    n, j = A.large_time_term_exponents(order)
    alphas = np.geomspace(*arange, 7)
    err = _exact_and_error(alphas, d, order)
    # divide out the log factor of the omitted term; the power of alpha remains
    slope = _fit_slope(alphas, err / np.log(alphas) ** j)
    assert abs(slope + n) < 0.1, (order, d, slope, n)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
@pytest.mark.parametrize("n", [3, 4])
def test_large_time_error_exponent_full_blocks(n, d):
    """Keeping every term through alpha^-(n-1), the error is P_n(L)/alpha^n, P_n of degree
    n in L with many comparable terms; dividing by P_n (coefficients verified against the
    sympy derivation above) must leave alpha^-n with a relative correction O(L/alpha)."""
    order = A.LARGE_TIME_TERMS.index((n, n))
    s = d / 2
    alphas = np.geomspace(1e2, 1e3, 6)
    err = _exact_and_error(alphas, d, order)
    L = np.log(alphas)
    P = sum(float(sum(float(c) * s**k for k, c in enumerate(A.LARGE_TIME_COEFFICIENTS[(n, jj)])))
            * L**jj for jj in range(n + 1))
    slope = _fit_slope(alphas, err / np.abs(P))
    assert abs(slope + n) < 0.1, (n, d, slope)
    np.testing.assert_allclose(err * alphas**n / np.abs(P), 1.0, rtol=0.5)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0, 0.5])
@pytest.mark.parametrize("order", [1, 2, 3, 5])
def test_short_time_error_exponent(order, d):
    s = d / 2
    b = A.short_time_coefficients(d, order)
    # choose q so that the leading omitted term b_order q^order spans 1e-10..1e-4
    q = (np.geomspace(1e-10, 1e-4, 7) / abs(b[order])) ** (1.0 / order)
    tau = q ** (s + 1) / (s + 1)
    approx = theory.bck_radius_short_time(tau, d, order=order)
    rel = []
    for t, y in zip(tau, approx):
        with mp.workdps(40):
            ref = ref_radius_from_log_tau(mp.log(mp.mpf(float(t))), d, dps=40)
            rel.append(float(abs(mp.mpf(float(y)) - ref) / ref))
    slope = _fit_slope(tau, np.array(rel))
    assert abs(slope - order / (s + 1)) < 0.03 * order / (s + 1) + 0.01, (order, d, slope)


def test_full_large_time_series_is_accurate_far_out():
    for d in (1.0, 2.0, 3.0):
        for a in (1e3, 1e6):
            y = theory.bck_radius_large_time(a, d, order=A.LARGE_TIME_MAX_ORDER)
            assert float(abs(mp.mpf(float(y)) - ref_radius_from_log_tau(a, d)) / y) < 2e-16


def test_order_validation():
    with pytest.raises(ValueError, match="order"):
        theory.bck_radius_large_time(10.0, 2, order=0)
    with pytest.raises(ValueError, match="order"):
        theory.bck_radius_large_time(10.0, 2, order=30)
    with pytest.raises(ValueError, match="order"):
        theory.bck_radius_short_time(1e-3, 2, order=1.5)
    with pytest.raises(ValueError, match="log_tau must be > 1"):
        theory.bck_radius_large_time(0.5, 2)
    with pytest.raises(ValueError, match="d must be positive"):
        theory.bck_radius_short_time(1e-3, -2)
