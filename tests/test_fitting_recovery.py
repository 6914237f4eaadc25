"""Each model recovers its parameters from data it generated, with honest 1-sigma errors,
and AIC picks the law that made a long series.

Seeds are fixed, so these tests are deterministic; the coverage bands are binomial
(3 standard deviations around 0.6827), wide enough that a correct error estimate passes for
essentially any seed and narrow enough that errors off by a factor 1.5 fail.
"""
import numpy as np
import pytest

import fitting
from fitting import MODELS, make_model

P68 = 0.6827


def binomial_band(n, k=3.0):
    sd = np.sqrt(P68 * (1 - P68) / n)
    return P68 - k * sd, P68 + k * sd


def _synthetic(name, t, rel_sigma, seed, d=2, lam=None):
    m = make_model(name, d=d)
    truth = MODELS[name].truth(d)
    kw = {"lam": lam} if lam is not None else {}
    R_true = m.eval_R(m.make_params(**truth), t=t, **kw)
    rng = np.random.default_rng(seed)
    sigma = rel_sigma * R_true
    return R_true * np.exp(rel_sigma * rng.standard_normal(t.size)), sigma, truth


def _coverage(name, n_seeds, t, rel_sigma, base_seed, lam=None):
    hits = {k: 0 for k in MODELS[name].truth(2)}
    for s in range(n_seeds):
        R, sigma, truth = _synthetic(name, t, rel_sigma, base_seed + s, lam=lam)
        res = fitting.fit_model(name, t, R, sigma, lam=lam)
        for k, v in truth.items():
            val, err = res.params[k]
            assert np.isfinite(err) and err > 0, f"{name} seed {s}: stderr of {k} is {err}"
            hits[k] += abs(val - v) <= err
    return {k: h / n_seeds for k, h in hits.items()}


def test_power_law_one_sigma_intervals_cover_truth_68_percent():
    n = 200
    t = np.logspace(0, 3, 30)
    cov = _coverage("power", n, t, 0.03, base_seed=1000)
    lo, hi = binomial_band(n)
    for k, c in cov.items():
        assert lo <= c <= hi, f"power: coverage of {k} = {c:.3f}, band [{lo:.3f}, {hi:.3f}]"


def test_power13_one_sigma_interval_covers_truth_68_percent():
    n = 200
    t = np.logspace(0, 2, 20)
    cov = _coverage("power13", n, t, 0.05, base_seed=5000)
    lo, hi = binomial_band(n)
    assert lo <= cov["A"] <= hi, cov


def test_bck_recovers_parameters_with_sensible_coverage():
    n = 60
    t = np.logspace(-0.5, 3, 40)  # tau from 0.16 to 500: both regimes
    cov = _coverage("bck", n, t, 0.02, base_seed=2000)
    lo, hi = binomial_band(n)
    for k, c in cov.items():
        assert lo <= c <= hi, f"bck: coverage of {k} = {c:.3f}, band [{lo:.3f}, {hi:.3f}]"


def test_crossover_recovers_late_exponent_and_time():
    n = 60
    t = np.logspace(0, 3, 50)
    cov = _coverage("crossover", n, t, 0.01, base_seed=3000)
    lo, hi = binomial_band(n)
    for k, c in cov.items():
        assert lo <= c <= hi, f"crossover: coverage of {k} = {c:.3f}"


def test_unweighted_fit_scales_errors_by_scatter():
    """Without sigma the errors come from the scatter and still cover the truth."""
    t = np.logspace(0, 3, 30)
    hits, n = 0, 120
    for s in range(n):
        R, _, truth = _synthetic("power", t, 0.03, 7000 + s)
        res = fitting.fit_model("power", t, R)
        v, e = res.params["alpha"]
        hits += abs(v - truth["alpha"]) <= e
    lo, hi = binomial_band(n)
    assert lo <= hits / n <= hi


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_aic_prefers_power_law_on_long_pure_t13_series(seed):
    t = np.logspace(0, 5, 60)
    rng = np.random.default_rng(seed)
    R = 2.0 * t ** (1 / 3) * np.exp(0.02 * rng.standard_normal(t.size))
    comp = fitting.compare_models(t, R, 0.02 * R, models=("bck", "power13", "power"))
    assert comp["power13"].aic < comp["bck"].aic - 10
    assert comp["power"].aic < comp["bck"].aic - 10
    assert comp.best.name in ("power13", "power")
    assert comp["power"].value("alpha") == pytest.approx(1 / 3, abs=0.01)


@pytest.mark.parametrize("seed", [21, 22, 23])
def test_aic_prefers_bck_on_long_pure_bck_series(seed):
    t = np.logspace(0, 6, 60)
    R0, t0 = 3.0, 2.0
    rng = np.random.default_rng(seed)
    R = fitting.bck(t, R0, t0) * np.exp(0.02 * rng.standard_normal(t.size))
    comp = fitting.compare_models(t, R, 0.02 * R, models=("bck", "power13", "power"))
    assert comp.best.name == "bck"
    assert comp["bck"].aic < comp["power"].aic - 10
    assert comp["bck"].redchi < 2.0
    assert comp["bck"].value("R0") == pytest.approx(R0, rel=0.1)


# ---- the arrested shells: data made by theory.substrate in the shell's own variables
# (P0, rho, gamma or mu_g), not by the model code; the truth is theory's R_inf, tau or
# R_*, t_* (tested against ODE integration in tests/test_theory_substrate.py)
SHELL_P0, SHELL_RHO = 2.0, 0.3


def _arrest_curve(law, d, t_lo, t_hi, rel_sigma, seed, n=40):
    import theory
    if law == "drag_arrest":
        gamma = 0.01
        truth = {"R_inf": float(theory.drag_arrest_radius(gamma, SHELL_P0, SHELL_RHO, d)),
                 "tau": float(theory.drag_arrest_time(gamma))}
        scale = truth["tau"]
        radius = lambda t: theory.drag_shell_radius(t, gamma, SHELL_P0, SHELL_RHO, d)
    else:
        mu_g = 1e-3
        truth = {"R_star": float(theory.coulomb_arrest_radius(mu_g, SHELL_P0, SHELL_RHO, d)),
                 "t_star": float(theory.coulomb_arrest_time(mu_g, SHELL_P0, SHELL_RHO, d))}
        scale = truth["t_star"]
        radius = lambda t: theory.coulomb_shell_radius(t, mu_g, SHELL_P0, SHELL_RHO, d)
    t = np.logspace(np.log10(t_lo * scale), np.log10(t_hi * scale), n)
    rng = np.random.default_rng(seed)
    R = radius(t) * np.exp(rel_sigma * rng.standard_normal(t.size))
    return t, R, rel_sigma * R, truth


@pytest.mark.parametrize("law,t_lo,t_hi", [("drag_arrest", 0.01, 10.0),
                                           ("coulomb_arrest", 0.001, 2.0)])
def test_arrest_models_recover_theory_scales_with_honest_errors(law, t_lo, t_hi):
    n = 60
    hits = {}
    for s in range(n):
        t, R, sigma, truth = _arrest_curve(law, 2, t_lo, t_hi, 0.02, 8000 + s)
        res = fitting.fit_model(law, t, R, sigma)
        for k, v in truth.items():
            val, err = res.params[k]
            assert np.isfinite(err) and 0 < err < 0.2 * v, f"{law} seed {s}: {k} = {val} +- {err}"
            hits[k] = hits.get(k, 0) + (abs(val - v) <= err)
    lo, hi = binomial_band(n)
    for k, h in hits.items():
        assert lo <= h / n <= hi, f"{law}: coverage of {k} = {h / n:.3f}, band [{lo:.3f}, {hi:.3f}]"


@pytest.mark.parametrize("d", [2, 3])
def test_arrest_models_recover_the_scales_in_2d_and_3d(d):
    for law, t_lo, t_hi in (("drag_arrest", 0.01, 10.0), ("coulomb_arrest", 0.001, 2.0)):
        t, R, sigma, truth = _arrest_curve(law, d, t_lo, t_hi, 0.01, 8500 + d)
        res = fitting.fit_model(law, t, R, sigma, d=d)
        for k, v in truth.items():
            val, err = res.params[k]
            assert abs(val - v) < 4 * err and err < 0.05 * v, f"{law} d={d}: {k}"


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("law,t_lo,t_hi,rel_sigma", [("drag_arrest", 1 / 30, 3.0, 0.02),
                                                     ("coulomb_arrest", 0.01, 0.95, 0.01)])
def test_aic_prefers_the_arrest_model_on_an_arrested_shell(d, law, t_lo, t_hi, rel_sigma):
    """Windows that end before the shell stops (3 tau; 0.95 t_*) and start 2 decades
    earlier: the arrest law must beat BCK and the power laws by more than 10 in AIC."""
    for seed in (31, 32):
        t, R, sigma, truth = _arrest_curve(law, d, t_lo, t_hi, rel_sigma, seed)
        comp = fitting.compare_models(t, R, sigma, models=("bck", "power13", "power", law),
                                      d=d)
        assert comp.best.name == law
        for other in ("bck", "power13", "power"):
            assert comp[law].aic < comp[other].aic - 10, (law, other, d, seed)
        assert comp[law].redchi < 2.0
        for k, v in truth.items():
            assert comp[law].value(k) == pytest.approx(v, rel=0.15)


def test_cli_fit_compares_an_arrest_model_on_a_csv(tmp_path, capsys):
    import json

    import shock_cli
    t, R, sigma, truth = _arrest_curve("coulomb_arrest", 2, 0.01, 2.0, 0.01, 77)
    csv = tmp_path / "arrest.csv"
    fitting.write_curve(csv, t, R, sigma, meta={"d": 2, "label": "Coulomb shell (synthetic)"},
                        fmt="%.10g")
    rc = shock_cli.main(["fit", str(csv), "--models", "bck,power13,power,coulomb_arrest",
                         "--no-figure", "--out", str(tmp_path / "out")])
    assert rc == 0
    out = capsys.readouterr().out
    assert "coulomb_arrest preferred by AIC" in out
    doc = json.loads(next((tmp_path / "out").glob("*.json")).read_text())
    fit = {m["name"]: m for m in doc["models"]}["coulomb_arrest"]
    p = fit["params"]["R_star"]
    assert abs(p["value"] - truth["R_star"]) < 4 * p["stderr"]
    rc = shock_cli.main(["fit", str(csv), "--models", "coulomb_arest", "-q", "--no-figure",
                         "--out", str(tmp_path / "out2")])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown model 'coulomb_arest'" in err and "coulomb_arrest" in err
