"""The registry of growth-law Models: every model is checked the day it is added.

Oracles are independent of the code under test: the BCK inversion is checked against a
direct mpmath quadrature of t/t0 = int_0^y x^{d/2} e^x dx, the crossover against its two
power-law limits.
"""
import math

import mpmath
import numpy as np
import pytest

import fitting
from fitting import MODELS, make_model

T = np.logspace(0, 3, 40)
LAM = 0.01  # for the ambient model: x = t Lambda^1.5 in [1e-3, 1]


def _kw(name, t):
    return {"lam": np.full_like(t, LAM)} if MODELS[name].needs_lam else {}


def _truth_curve(name, t, d=2):
    m = make_model(name, d=d)
    p = m.make_params(**MODELS[name].truth(d))
    return m, p, m.eval_R(p, t=t, **_kw(name, t))


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_model_is_documented_and_bounded(name):
    m = make_model(name)
    assert m.__doc__ and "R(t)" in m.__doc__
    assert m.formula
    p = m.make_params(**MODELS[name].truth(2))
    for pname in ("A", "R0", "t0", "tc", "xc", "R_inf", "tau", "R_star", "t_star"):
        if pname in p:
            assert p[pname].min == 0.0, f"{name}: {pname} must be bounded below by 0"


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_model_evaluates_far_outside_the_data(name):
    t = np.array([1e-30, 1e-5, 1.0, 1e5, 1e30, 1e300])
    m, p, _ = _truth_curve(name, T)
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        lr = m.eval(p, t=t, **_kw(name, t))
    assert np.all(np.isfinite(lr)), f"{name}: ln R not finite at extreme t: {lr}"
    # the arrested shells saturate (R_inf, R_star): R never decreases, and it grows
    # strictly before the arrest (t <= 1 here for every model)
    assert np.all(np.diff(lr) >= 0), f"{name}: R must not decrease with t: {lr}"
    assert np.all(np.diff(lr[:3]) > 0), f"{name}: R must grow with t for these parameters"


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_guess_and_fit_recover_noiseless_truth(name):
    m, p, R = _truth_curve(name, T)
    res = fitting.fit_model(name, T, R, lam=LAM if MODELS[name].needs_lam else None)
    assert res.success
    for k, v in MODELS[name].truth(2).items():
        assert res.value(k) == pytest.approx(v, rel=2e-3), f"{name}: {k}"


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_linear_space_also_recovers(name):
    m, p, R = _truth_curve(name, T)
    res = fitting.fit_model(name, T, R, space="linear",
                            lam=LAM if MODELS[name].needs_lam else None)
    for k, v in MODELS[name].truth(2).items():
        assert res.value(k) == pytest.approx(v, rel=2e-3), f"{name}: {k}"


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_window_with_too_few_points_names_the_model(name):
    _, _, R = _truth_curve(name, T)
    k = sum(1 for q in make_model(name).make_params().values() if q.vary)
    window = (T[0] * 0.999, T[k - 1] * 1.001)  # exactly k points: no degree of freedom left
    with pytest.raises(ValueError, match=rf"model '{name}'.*{k} free parameters"):
        fitting.fit_model(name, T, R, window=window,
                          lam=LAM if MODELS[name].needs_lam else None)


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_rejects_nan_radius(name):
    _, _, R = _truth_curve(name, T)
    R = R.copy()
    R[5] = np.nan
    with pytest.raises(ValueError, match=r"R must be positive and finite; R\[5\] = nan"):
        fitting.fit_model(name, T, R, lam=LAM)


@pytest.mark.parametrize("name", list(MODELS))
def test_registry_local_slope_of_model_matches_finite_difference_of_R(name):
    m, p, _ = _truth_curve(name, T)
    kw = _kw(name, T)
    s = m.log_slope(p, T, **kw)
    R1, R2 = m.eval_R(p, t=T * 1.001, **kw), m.eval_R(p, t=T / 1.001, **kw)
    np.testing.assert_allclose(s, np.log(R1 / R2) / (2 * np.log(1.001)), rtol=1e-3, atol=1e-7)


def test_unknown_model_lists_choices():
    with pytest.raises(ValueError, match="unknown model 'bkc'.*bck, power13"):
        make_model("bkc")


@pytest.mark.parametrize("d", [1, 2, 3])
@pytest.mark.parametrize("y", [1e-3, 0.5, 3.0, 40.0])
def test_bck_matches_direct_quadrature(d, y):
    """Oracle: tau(y) by mpmath quadrature, then fitting.bck(t0 * tau) must give R0 * y."""
    mpmath.mp.dps = 30
    tau = mpmath.quad(lambda x: x ** (mpmath.mpf(d) / 2) * mpmath.e ** x, [0, y])
    R0, t0 = 2.5, 3.0
    assert tau < 1e300      # the grid stays inside the float64 range
    got = fitting.bck(float(tau) * t0, R0, t0, d=d)
    assert got == pytest.approx(R0 * y, rel=1e-5)


def test_bck_early_and_late_asymptotes():
    R0, t0, d = 1.0, 1.0, 2
    t = 1e-8
    assert fitting.bck(t, R0, t0, d) == pytest.approx(((d + 2) * t / 2) ** (2 / (d + 2)),
                                                      rel=1e-3)
    # late: y = alpha [1 - (d/2) ln(alpha)/alpha + ...] with alpha = ln tau; check y ~ ln tau
    lt = 500.0
    y = float(fitting.bck(math.exp(lt), R0, t0, d))
    assert y == pytest.approx(lt - (d / 2) * math.log(lt), rel=2e-3)
    # and far beyond float range through ln t, no overflow
    assert np.isfinite(fitting.log_bck(1e300, R0, 1e-300, d))


def test_crossover_limits_are_the_two_power_laws():
    A, a1, a2, tc = 2.0, 1 / 3, 0.18, 50.0
    t_early, t_late = 1e-4, 1e8
    assert fitting.crossover(t_early, A, a1, a2, tc) == pytest.approx(A * t_early**a1, rel=1e-6)
    assert fitting.crossover(t_late, A, a1, a2, tc) == pytest.approx(
        A * tc ** (a1 - a2) * t_late**a2, rel=1e-6)


def test_ambient_scaling_form_collapses():
    """R t^{-1/3} depends on t and Lambda only through t Lambda^{3/2}."""
    x = np.logspace(-3, 2, 20)
    vals = []
    for lam in (1e-3, 1e-2, 0.1):
        t = x / lam**1.5
        vals.append(fitting.ambient_scaling(t, lam, 1.3, 0.5, 0.1) * t ** (-1 / 3))
    np.testing.assert_allclose(vals[0], vals[1], rtol=1e-12)
    np.testing.assert_allclose(vals[0], vals[2], rtol=1e-12)


@pytest.mark.parametrize("d", [1, 2, 3])
def test_bck_log_is_continuous_where_the_early_asymptote_takes_over(d):
    """Below ln tau = -600 ln y comes from the exact early-time power law; it must join the
    inversion smoothly (slope 2/(d+2) in ln tau on both sides)."""
    lt = np.array([-600.2, -600.1, -599.9, -599.8])
    ly = fitting.log_bck(np.exp(lt / 2), 1.0, np.exp(-lt / 2), d)  # ln t - ln t0 = lt
    np.testing.assert_allclose(np.diff(ly) / np.diff(lt), 2 / (d + 2), rtol=1e-6)
    assert np.isfinite(fitting.log_bck(1e-300, 1.0, 1e300, d))
