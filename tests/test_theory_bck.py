"""BCK integral F_d and its inverse against 50-digit mpmath, hard cases, domain policy,
round trips (hypothesis)."""
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import special

import theory
from theory.reference import ref_log_time, ref_radius_from_log_tau

DIMS = [1.0, 2.0, 3.0, 0.3, 4.0, 7.5]
RTOL = 1e-13


def _rel(a, b):
    return float(abs(mp.mpf(float(a)) - b) / abs(b))


@pytest.fixture(autouse=True)
def _no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


# ---------------------------------------------------------------- forward vs mpmath
@pytest.mark.parametrize("d", DIMS)
def test_log_time_and_time_match_mpmath(d):
    s = d / 2
    ys = np.concatenate([np.logspace(-300 / (s + 1), np.log10(700), 40), np.logspace(2.9, 6, 8),
                         np.linspace(0.2, 3.0, 8)])
    lt = theory.bck_log_time(ys, d)
    tau = theory.bck_time(ys, d)
    for y, l, t in zip(ys, lt, tau):
        ref = ref_log_time(y, d)
        if abs(ref) > 1e-3:
            assert _rel(l, ref) <= RTOL, (y, d)
        else:  # ill-conditioned zero of ln tau: absolute error
            assert abs(float(ref) - l) < 1e-15
        if ref < 709.7:
            assert _rel(t, mp.exp(ref)) <= RTOL, (y, d)
        else:
            assert t == np.inf


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0])
def test_closed_forms_at_their_switch_points(d):
    # The closed forms are used above 0.5 (d=2), 1 (d=1), 2 (d=3); check both sides.
    thr = {1.0: 1.0, 2.0: 0.5, 3.0: 2.0}[d]
    ys = thr * np.array([1 - 1e-12, 1.0, 1 + 1e-12, 0.9, 1.1, 5.0, 40.0, 1e3])
    for y, g in zip(ys, theory.bck_time_scaled(ys, d)):
        with mp.workdps(50):
            ref = mp.exp(ref_log_time(y, d) - mp.mpf(y)) / mp.mpf(y) ** (mp.mpf(d) / 2)
        assert _rel(g, ref) <= 1e-14


def test_d2_elementary_and_d1_dawson_identities():
    # independent closed forms written out here (not the module's rearranged ones)
    y = np.linspace(1.0, 30.0, 30)
    F2 = (y - 1) * np.exp(y) + 1
    np.testing.assert_allclose(theory.bck_time(y, 2.0), F2, rtol=1e-14)
    z = np.sqrt(y)
    F1 = z * np.exp(y) - np.sqrt(np.pi) / 2 * special.erfi(z)
    np.testing.assert_allclose(theory.bck_time(y, 1.0), F1, rtol=1e-12)


# ---------------------------------------------------------------- inverse vs mpmath
@pytest.mark.parametrize("d", DIMS)
def test_radius_from_log_tau_matches_mpmath(d):
    alphas = np.concatenate([np.linspace(-690.0, -1.0, 12), np.linspace(-1.0, 5.0, 13),
                             np.logspace(0.8, 6.0, 14)])
    ys = theory.bck_radius_from_log_tau(alphas, d)
    for a, y in zip(alphas, ys):
        assert _rel(y, ref_radius_from_log_tau(a, d, start=y)) <= RTOL, (a, d)


@pytest.mark.parametrize("d", [1.0, 2.0, 3.0, 0.3])
def test_radius_from_tau_matches_mpmath(d):
    taus = np.concatenate([[1e-300, 5e-324, 2.2e-308], np.logspace(-250, 300, 23), [1.7e308]])
    ys = theory.bck_radius(taus, d)
    for t, y in zip(taus, ys):
        with mp.workdps(50):
            a = mp.log(mp.mpf(float(t)))
        ref = ref_radius_from_log_tau(a, d, start=y)
        tol = RTOL if t > 1e-307 else 1e-10  # subnormal tau carry fewer digits themselves
        assert _rel(y, ref) <= tol, (t, d)


def test_crossover_region_dense():
    # the region y ~ 1 where neither asymptotic start is good
    for d in (1.0, 2.0, 3.0):
        for a in np.linspace(-3.0, 6.0, 37):
            y = theory.bck_radius_from_log_tau(a, d)
            assert _rel(y, ref_radius_from_log_tau(a, d, start=y)) <= RTOL


def test_huge_log_tau():
    for d in (1.0, 2.0, 3.0, 0.3):
        for a in (1e6, 1e9, 1e15):
            y = theory.bck_radius_from_log_tau(a, d)
            assert np.isfinite(y)
            assert _rel(y, ref_radius_from_log_tau(a, d, start=y)) <= RTOL


def test_d2_inverse_lambert_w():
    # d = 2: (y-1) e^(y-1) = (tau-1)/e  =>  y = 1 + W((tau-1)/e), independent closed form
    tau = np.logspace(0.5, 300, 50)
    y = 1 + special.lambertw((tau - 1) / np.e).real
    np.testing.assert_allclose(theory.bck_radius(tau, 2.0), y, rtol=2e-15)


def test_d1_small_tau_no_cancellation():
    # tau ~ 2/3 y^(3/2) for small y: closed form sqrt(y) e^y - D(sqrt y) e^y cancels
    y = np.logspace(-200, -1, 30)
    for yy, t in zip(y, theory.bck_time(y, 1.0)):
        assert _rel(t, mp.exp(ref_log_time(yy, 1.0))) <= RTOL


# ---------------------------------------------------------------- round trips
dims = st.one_of(st.sampled_from([1.0, 2.0, 3.0]), st.floats(0.05, 12.0))


@settings(max_examples=300, deadline=None)
@given(logy=st.floats(-300.0, np.log10(650.0)), d=dims)
def test_round_trip_tau(logy, d):
    y = 10.0**logy
    s = d / 2
    if (s + 1) * logy * np.log(10) < -690:  # tau below 1e-300: outside the stated range
        return
    y2 = theory.bck_radius(theory.bck_time(y, d), d)
    assert abs(y2 - y) <= 1e-14 * y


@settings(max_examples=300, deadline=None)
@given(logy=st.floats(-100.0, 6.5), d=dims)
def test_round_trip_log_tau(logy, d):
    y = 10.0**logy
    lt = theory.bck_log_time(y, d)
    y2 = theory.bck_radius_from_log_tau(lt, d)
    # ln tau carries a relative rounding ~ eps; y = exp(ln tau/(s+1)) turns that into
    # |ln tau|/(s+1) eps -- the conditioning of the log form, not an algorithmic error
    cond = 1.0 + abs(lt) * theory.bck_time_scaled(y, d) / y
    # 9e-16: four ulp near y ~ 1 (hypothesis found a 2-ulp round trip at y = 1.0000023,
    # d = 1, against the earlier 4e-16), still 100x inside the 1e-13 target
    assert abs(y2 - y) <= 9e-16 * cond * y + 1e-300


# ---------------------------------------------------------------- domain policy
FUNCS = [
    ("bck_time", "y"), ("bck_log_time", "y"), ("bck_time_scaled", "y"),
    ("bck_radius", "tau"), ("bck_radius_from_log_tau", "log_tau"),
]


@pytest.mark.parametrize("name,arg", FUNCS)
def test_domain_errors_name_the_argument(name, arg):
    f = getattr(theory, name)
    with pytest.raises(ValueError, match="d must be positive, got -1.0"):
        f(1.0, -1)
    with pytest.raises(ValueError, match="d must be positive, got 0.0"):
        f(1.0, 0.0)
    with pytest.raises(ValueError, match="d must not be NaN"):
        f(1.0, np.nan)
    with pytest.raises(ValueError, match="d must be finite"):
        f(1.0, np.inf)
    with pytest.raises(ValueError, match=f"{arg} must not be NaN"):
        f(np.nan, 2.0)
    if arg != "log_tau":
        with pytest.raises(ValueError, match=f"{arg} must be non-negative, got -1.0"):
            f([1.0, -1.0], 2.0)


def test_limits():
    assert theory.bck_time(0.0, 2) == 0.0
    assert theory.bck_log_time(0.0, 2) == -np.inf
    assert theory.bck_time(np.inf, 2) == np.inf
    assert theory.bck_time(800.0, 2) == np.inf  # tau beyond float64, silently
    assert np.isfinite(theory.bck_log_time(800.0, 2))
    assert theory.bck_radius(0.0, 2) == 0.0
    assert theory.bck_radius(np.inf, 2) == np.inf
    assert theory.bck_radius_from_log_tau(-np.inf, 2) == 0.0
    assert theory.bck_radius_from_log_tau(np.inf, 2) == np.inf
    assert theory.bck_radius_from_log_tau(-1e5, 2) == 0.0  # underflow, no warning
    assert theory.bck_time_scaled(0.0, 2) == 0.0 and theory.bck_time_scaled(np.inf, 2) == 1.0


def test_broadcasting_and_types():
    y = theory.bck_radius(np.array([[1.0], [10.0]]), np.array([1.0, 2.0, 3.0]))
    assert y.shape == (2, 3) and y.dtype == np.float64
    assert np.ndim(theory.bck_time(1.0, 2)) == 0
    assert isinstance(theory.bck_time(1.0, 2), np.floating)
    np.testing.assert_array_equal(theory.bck_radius([1.0, 2.0], 2), [theory.bck_radius(1.0, 2),
                                                                       theory.bck_radius(2.0, 2)])
    assert theory.bck_radius(np.empty((0, 3)), 2).shape == (0, 3)


def test_monotone_in_tau():
    a = np.linspace(-700, 800, 200001)
    y = theory.bck_radius_from_log_tau(a, 2.0)
    assert np.all(np.diff(y) > 0)
