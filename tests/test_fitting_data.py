"""Bundled datasets: reproducible, labelled synthetic, and with the advertised shape.
Also the local slope, proposed windows, bootstrap, and the worked example in docs/fitting.md."""
import doctest
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import fitting

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"


def _generator():
    spec = importlib.util.spec_from_file_location("make_experiment_like",
                                                  DATA / "make_experiment_like.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_regenerating_experiment_like_data_is_byte_identical(tmp_path):
    paths = _generator().write_all(tmp_path)
    assert len(paths) == 6
    for p in paths:
        shipped = DATA / "experiment_like" / p.name
        assert shipped.exists(), f"{shipped} is not shipped"
        assert p.read_bytes() == shipped.read_bytes(), f"{p.name} differs from the shipped file"


@pytest.mark.bundled
def test_every_bundled_dataset_has_complete_metadata():
    paths = fitting.bundled_datasets()
    assert len(paths) >= 3
    for p in paths:
        meta = json.loads(p.with_suffix(".json").read_text())
        for key in ("units", "source", "licence", "synthetic", "method"):
            assert key in meta, f"{p.name}: metadata lacks {key!r}"
        if meta["synthetic"]:
            assert "synthetic" in p.name.lower()
            assert "SYNTHETIC" in p.read_text().splitlines()[0]


def _slope(t, R):
    return np.polyfit(np.log(t), np.log(R), 1)[0]


@pytest.mark.bundled
def test_experiment_like_curves_have_the_advertised_shape():
    """Independent of the fitting code: plain straight lines in log-log."""
    curves = {p.stem.rsplit("_", 1)[-1]: fitting.load_curve(p) for p in fitting.bundled_datasets()
              if "experiment_like" in p.stem}
    assert set(curves) == {"4mm", "8mm", "16mm"}
    for c in curves.values():
        decades = np.log10(c.t[-1] / c.t[0])
        assert 1.4 <= decades <= 1.8
        assert c.sigma is not None and np.all(c.sigma > 0)
        mid = (c.t > 8) & (c.t < 30)
        assert _slope(c.t[mid], c.R[mid]) == pytest.approx(1 / 3, abs=0.07)
    big = curves["16mm"]
    late = big.t > 70
    assert late.sum() >= 15
    assert _slope(big.t[late], big.R[late]) == pytest.approx(0.18, abs=0.06)
    late8 = curves["8mm"].t > 45
    assert _slope(curves["8mm"].t[late8], curves["8mm"].R[late8]) > 0.25


def test_local_slope_of_a_power_law_is_flat_with_honest_errors():
    t = np.logspace(0, 4, 200)
    rng = np.random.default_rng(0)
    R = 3 * t**0.3 * np.exp(0.02 * rng.standard_normal(t.size))
    ls = fitting.local_slope(t, R, 0.02 * R, width=0.4)
    assert ls.slope.size >= 15
    z = (ls.slope[::2] - 0.3) / ls.err[::2]  # every second window: independent
    assert np.mean(z**2) == pytest.approx(1.0, abs=0.8)
    # without sigma the noise is estimated from the data
    ls2 = fitting.local_slope(t, R, width=0.4)
    np.testing.assert_allclose(ls2.err, ls.err, rtol=0.35)


def test_local_slope_of_bck_falls_like_one_over_log_tau():
    t = np.logspace(2, 8, 120)
    ls = fitting.local_slope(t, fitting.bck(t, 1.0, 1.0), 1e-4 * fitting.bck(t, 1.0, 1.0))
    assert np.all(np.diff(ls.slope) < 0)


def test_log_noise_estimate():
    t = np.logspace(0, 3, 300)
    R = 2 * t**0.33 * np.exp(0.05 * np.random.default_rng(1).standard_normal(t.size))
    assert fitting.log_noise(t, R) == pytest.approx(0.05, rel=0.15)


def test_proposed_power_law_window_stops_at_a_crossover():
    t = np.logspace(0, 4, 120)
    R = fitting.crossover(t, 2.0, 1 / 3, 0.1, 300.0, s=4.0)
    R = R * np.exp(0.005 * np.random.default_rng(2).standard_normal(t.size))
    ws = {w.label: w for w in fitting.propose_windows(t, R, 0.005 * R)}
    assert ws["all"].t_min == t[0] and ws["all"].t_max == t[-1]
    pl = ws["power-law"]
    assert pl.t_max < 300.0 or pl.t_min > 300.0
    comp = fitting.compare_models(t, R, 0.005 * R, window="auto", models=("power",))
    assert comp.window == (pl.t_min, pl.t_max)


def test_bootstrap_matches_covariance_errors_for_a_power_law():
    t = np.logspace(0, 3, 40)
    R = 2 * t**0.3 * np.exp(0.03 * np.random.default_rng(3).standard_normal(t.size))
    fit = fitting.fit_model("power", t, R, 0.03 * R)
    for method in ("residual", "parametric", "pairs"):
        b = fitting.bootstrap(fit, n_boot=150, method=method, seed=1)
        assert b.n_failed == 0
        # resampling residuals or points sees the actual scatter, parametric the stated sigma
        expect = fit.stderr("alpha") * (1.0 if method == "parametric" else np.sqrt(fit.redchi))
        assert b.params["alpha"][3] == pytest.approx(expect, rel=0.3), method
        lo, hi = b.interval("alpha")
        assert lo < fit.value("alpha") < hi
    with pytest.raises(ValueError, match="method must be"):
        fitting.bootstrap(fit, method="jackknife")


def test_docs_worked_example_runs():
    doc = ROOT / "docs" / "fitting.md"
    res = doctest.testfile(str(doc), module_relative=False,
                           optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 5
    assert res.failed == 0
