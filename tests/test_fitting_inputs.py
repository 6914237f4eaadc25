"""Bad input gives a clear ValueError naming the argument, never a traceback from lmfit;
awkward but valid input (12 decades) gives a stable fit."""
import numpy as np
import pytest

import fitting
from fitting import MODELS

T = np.logspace(0, 2, 20)
R = 2.0 * T ** (1 / 3)


@pytest.mark.parametrize("t, R_, sigma, pattern", [
    (np.r_[T[:3], -1.0, T[4:]], R, None, r"t must be positive and finite; t\[3\] = -1.0"),
    (np.r_[0.0, T[1:]], R, None, r"t must be positive and finite; t\[0\] = 0.0"),
    (np.r_[T[:2], np.nan, T[3:]], R, None, r"t must be positive and finite; t\[2\] = nan"),
    (np.r_[T[:2], np.inf, T[3:]], R, None, r"t\[2\] = inf"),
    (T, np.r_[R[:4], 0.0, R[5:]], None, r"R must be positive and finite; R\[4\] = 0.0"),
    (T, np.r_[R[:4], -2.0, R[5:]], None, r"R\[4\] = -2.0"),
    (T, R, np.r_[np.ones(5), -1, np.ones(14)], r"sigma must be positive and finite; sigma\[5\]"),
    (T, R, np.ones(3), r"sigma must have the length of t \(20\), got 3"),
    (T, R[:-1], None, r"t and R must have the same length, got 20 and 19"),
    (T[::-1], R, None, r"t must be sorted in increasing order: t\[0\]"),
    (np.r_[T[:6], T[5], T[7:]], R, None, r"t has duplicate times: t\[5\] = t\[6\]"),
    ([], [], None, r"empty"),
    (np.ones((2, 10)), np.ones((2, 10)), None, r"t must be one-dimensional"),
    (["a", "b"], [1, 2], None, r"t must be a sequence of numbers"),
])
def test_bad_curves_are_rejected_with_a_named_argument(t, R_, sigma, pattern):
    with pytest.raises(ValueError, match=pattern):
        fitting.compare_models(t, R_, sigma)


@pytest.mark.parametrize("window, pattern", [
    ("10-100", r"window must look like 't_min:t_max'"),
    ("a:b", r"window must look like"),
    ((100, 10), r"window must have t_min < t_max"),
    ((1, 2, 3), r"window must be \(t_min, t_max\)"),
])
def test_bad_windows(window, pattern):
    with pytest.raises(ValueError, match=pattern):
        fitting.compare_models(T, R, window=window)


def test_window_with_too_few_points_names_the_model():
    with pytest.raises(ValueError, match=r"model 'bck' has 2 free parameters but the window "
                                         r"1:1.5 holds 2 points"):
        fitting.compare_models(T, R, window="1:1.5", models=("power13", "bck"))


def test_empty_window_is_a_clear_error():
    with pytest.raises(ValueError, match=r"holds 0 points"):
        fitting.compare_models(T, R, window="1000:2000")


def test_unknown_model_and_bad_d():
    with pytest.raises(ValueError, match=r"unknown model 'foo'; choose from bck"):
        fitting.compare_models(T, R, models="bck,foo")
    with pytest.raises(ValueError, match=r"d must be positive"):
        fitting.compare_models(T, R, d=-1)
    with pytest.raises(ValueError, match=r"models is empty"):
        fitting.compare_models(T, R, models=())


def test_ambient_without_lambda_is_a_clear_error():
    with pytest.raises(ValueError, match=r"model 'ambient' needs lam"):
        fitting.compare_models(T, R, models=("ambient",))


def test_scalar_sigma_is_broadcast():
    comp = fitting.compare_models(T, R * 1.01, 0.1, models=("power13",))
    assert comp["power13"].ndata == T.size


@pytest.mark.parametrize("name", [n for n in MODELS if not MODELS[n].needs_lam])
def test_twelve_decades_give_a_stable_fit(name):
    """12 decades of a noisy t^(1/3) with a slow bend: every model fits without error and
    reports finite parameters; the power laws recover their exponent."""
    t = np.logspace(-3, 9, 97)
    rng = np.random.default_rng(3)
    R = 5.0 * t ** (1 / 3) * np.exp(0.03 * rng.standard_normal(t.size))
    res = fitting.fit_model(name, t, R, 0.03 * R)
    assert all(np.isfinite(v) for v, _ in res.params.values()), res.params
    assert np.isfinite(res.aic) and np.isfinite(res.redchi)
    if name == "power":
        assert res.value("alpha") == pytest.approx(1 / 3, abs=0.005)
    if name in ("power13", "momentum"):
        assert res.value("A") == pytest.approx(5.0, rel=0.02)
        assert res.redchi < 1.5


def test_twelve_decades_of_bck_recover_bck():
    t = np.logspace(-2, 10, 80)
    R = fitting.bck(t, 2.0, 0.5) * np.exp(0.01 * np.random.default_rng(4).standard_normal(80))
    res = fitting.fit_model("bck", t, R, 0.01 * R)
    assert res.value("R0") == pytest.approx(2.0, rel=0.03)
    assert res.value("t0") == pytest.approx(0.5, rel=0.1)


def test_huge_and_tiny_scales_fit():
    """Units should not matter: t ~ 1e-9 s and R ~ 1e6 m."""
    t = np.logspace(-9, -6, 30)
    R = 1e6 * (t / 1e-9) ** 0.3
    res = fitting.fit_model("power", t, R)
    assert res.value("alpha") == pytest.approx(0.3, rel=1e-6)
