"""The fitting verdict on curves whose truth is known: unidentified fits are named, no
winner is named where no model fits, BCK against t^{1/3} in one line, a local slope on
short curves (or a reason), a caveat for errors from few realisations (issue 27)."""
import itertools
import json
import math

import numpy as np
import pytest

import fitting
from fitting.gof import goodness_of_fit, identification, runs_test


def _log_curve(seed=0):
    """Issue 27's digitized curve: R = 12 ln(1 + t/30), 3 % noise, 25 points over 1-3000
    (not BCK's form, not a power law)."""
    t = np.logspace(0, np.log10(3000), 25)
    rng = np.random.default_rng(seed)
    return t, 12 * np.log1p(t / 30) * np.exp(0.03 * rng.standard_normal(t.size))


def _power13(seed, n=60):
    t = np.logspace(0, 5, n)
    rng = np.random.default_rng(seed)
    return t, 2.0 * t ** (1 / 3) * np.exp(0.02 * rng.standard_normal(n))


def _bck(seed, n=60):
    t = np.logspace(0, 5, n)
    rng = np.random.default_rng(100 + seed)
    return t, fitting.bck(t, 3.0, 2.0) * np.exp(0.02 * rng.standard_normal(n))


# ------------------------------------------------------------------ the tests themselves
@pytest.mark.parametrize("n1,n2", [(1, 1), (3, 4), (5, 5), (2, 7), (6, 3)])
def test_runs_test_p_is_the_exact_lower_tail(n1, n2):
    seqs = set(itertools.permutations([1.0] * n1 + [-1.0] * n2))
    runs = {s: 1 + sum(a != b for a, b in zip(s, s[1:])) for s in seqs}
    for s in seqs:
        exact = sum(r <= runs[s] for r in runs.values()) / len(seqs)
        rt = runs_test(s)
        assert rt.runs == runs[s] and rt.p == pytest.approx(exact, abs=1e-12)
        assert rt.expected == pytest.approx(1 + 2 * n1 * n2 / (n1 + n2))


def test_runs_test_normal_tail_continues_the_exact_one():
    rng = np.random.default_rng(3)
    # blocks of one sign: few runs; the exact (n = 2000) and normal (n = 2002) tails agree
    base = np.repeat(rng.choice([-1.0, 1.0], size=1000), 2)
    exact = runs_test(base).p
    approx = runs_test(np.r_[base, 1.0, -1.0]).p
    assert 0 < exact < 1e-50 and approx == pytest.approx(exact, rel=0.5) or \
        abs(math.log10(approx) - math.log10(exact)) < 1.0
    white = rng.standard_normal(3000)
    assert 0.01 < runs_test(white).p < 0.99
    assert runs_test(np.ones(10)).p == 1.0 and runs_test([0.0, 0.0]).runs == 0


def test_goodness_of_fit_rejects_by_runs_and_by_chi2():
    smooth = np.sin(np.linspace(0, 6, 40))           # two long runs
    g = goodness_of_fit(smooth, chisqr=40.0, dof=38, test_chi2=True)
    assert not g.fits and "residual runs" in g.reason
    noise = np.random.default_rng(1).standard_normal(40)
    g = goodness_of_fit(noise, chisqr=200.0, dof=38, test_chi2=True)
    assert not g.fits and "chi2" in g.reason and g.p_chi2 < 1e-10
    g = goodness_of_fit(noise, chisqr=200.0, dof=38, test_chi2=False)
    assert g.fits and g.p_chi2 is None


def test_identification_names_each_reason():
    bounds = {"R0": (0.0, np.inf), "alpha": (-1.0, 2.0), "t0": (0.0, np.inf)}
    why = identification({"R0": (3e6, 2e11), "alpha": (2.0, 0.1), "t0": (1.0, np.nan)},
                         {("R0", "t0"): 0.9999}, bounds)
    assert len(why) == 4
    assert any("R0" in w and "relative error" in w for w in why)
    assert any("alpha at its bound" in w for w in why)
    assert any("t0 has no error" in w for w in why)
    assert any("R0/t0 correlation" in w for w in why)
    # an exponent consistent with 0 is not "unidentified" for its relative error
    assert identification({"alpha": (0.01, 0.05)}, {}, bounds) == []


@pytest.mark.parametrize("weighted", [False, True])
def test_issue_example_bck_unidentified_and_no_model_fits(weighted, tmp_path):
    t, R = _log_curve()
    comp = fitting.compare_models(t, R, 0.03 * R if weighted else None, label="log")
    bck = comp["bck"]
    assert not bck.identified
    assert any("relative error" in w for w in bck.unidentified)
    assert any("R0/t0 correlation" in w for w in bck.unidentified)
    assert all(not f.fits for f in comp)
    v = comp.verdict
    assert v.preferred is None and v.lowest_aic == comp.best.name == "power"
    assert v.text.startswith("no model fits this window")
    assert "proposed windows" in v.text and "power-law" in v.text
    table = comp.table()
    assert "bck: WARNING unidentified parameters" in table
    assert "verdict: no model fits this window" in table
    assert "preferred by AIC: power" not in table
    h = comp.head_to_head
    assert h is not None and h.window != "all"
    assert f"  BCK vs t^{{1/3}} on [{h.t_min:.4g}, {h.t_max:.4g}]" in table
    assert "ΔAIC = AIC(BCK) - AIC(t^{1/3}) =" in h.text and "preferred: " in h.text
    doc = json.loads(comp.to_json())
    m = {x["name"]: x for x in doc["models"]}
    assert m["bck"]["identified"] is False and m["bck"]["unidentified"]
    assert m["power"]["goodness_of_fit"]["fits"] is False
    assert doc["verdict"]["preferred"] is None
    assert doc["verdict"]["text"].startswith("no model fits")
    assert doc["head_to_head"]["window"] == h.window
    # the local slope is computed on this 25-point curve and says how
    ls = comp.local_slope
    assert ls.slope.size >= 3 and ls.width > 0.3 and "widened" in ls.note
    # it falls from ~1 (R ~ 0.4 t early) towards 0 (logarithmic growth late)
    assert ls.slope[0] > 0.8 and ls.slope[-1] < 0.5 and np.all(np.diff(ls.slope) < 0)


@pytest.mark.parametrize("weighted", [False, True])
def test_every_model_wrong_no_winner(weighted):
    # a sharp crossover t^{1/2} -> t^{0.1} at t = 100: not BCK, not any one power law
    t = np.logspace(0, 4, 50)
    rng = np.random.default_rng(7)
    R = t ** 0.5 / (1 + (t / 100) ** 2) ** 0.2 * np.exp(0.01 * rng.standard_normal(t.size))
    comp = fitting.compare_models(t, R, 0.01 * R if weighted else None)
    assert comp.verdict.preferred is None and comp.verdict.fitting == ()
    assert "no model fits this window" in comp.table()
    # on a proposed window one power law does fit: the verdict sends the user there
    pl = [w for w in comp.proposed_windows if w.label == "power-law"][0]
    assert pl.spec in comp.verdict.text
    again = fitting.compare_models(t, R, 0.01 * R if weighted else None,
                                   window=(pl.t_min, pl.t_max), models=("power",))
    assert again.verdict.preferred == "power"


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("weighted", [False, True])
def test_pure_power13_gives_power13(seed, weighted):
    t, R = _power13(seed)
    comp = fitting.compare_models(t, R, 0.02 * R if weighted else None)
    assert comp.verdict.preferred == "power13", comp.verdict.text
    assert "power13" in comp.verdict.fitting and "bck" not in comp.verdict.fitting
    assert comp["power13"].identified and comp["power"].identified
    assert comp.head_to_head.preferred == "power13" and comp.head_to_head.window == "all"
    assert comp.head_to_head.delta_aic > 10


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("weighted", [False, True])
def test_bck_curve_gives_bck(seed, weighted):
    t, R = _bck(seed)
    comp = fitting.compare_models(t, R, 0.02 * R if weighted else None)
    assert comp.verdict.preferred == "bck", comp.verdict.text
    assert comp["bck"].identified and comp["bck"].fits
    assert "no model fits" not in comp.table()
    assert comp.head_to_head.preferred == "bck" and comp.head_to_head.delta_aic < -10
    r0, e = comp["bck"].params["R0"]
    assert abs(r0 - 3.0) < 4 * e


def test_parsimony_and_unidentified_winner_are_said():
    t, R = _power13(0)
    comp = fitting.compare_models(t, R, 0.02 * R, models=("power", "power13", "crossover"))
    # crossover and power match t^{1/3} as well with more parameters: power13 is named
    assert comp.verdict.preferred == "power13"
    assert not comp["crossover"].identified


def test_local_slope_reasons():
    t, R = _log_curve()
    ls = fitting.local_slope(t, R, width=0.3)
    assert ls.slope.size == 0 and "no 0.3-decade window holds 5 points" in ls.note
    comp = fitting.compare_models(t, R, slope_width=0.3)
    assert "local slope d ln R/d ln t: not computed (no 0.3-decade window" in comp.table()
    short = fitting.local_slope(t[:4], R[:4])
    assert short.slope.size == 0 and "the curve has 4 points" in short.note
    # a dense curve keeps the 0.3-decade default and says nothing
    td = np.logspace(0, 3, 200)
    dense = fitting.local_slope(td, 2 * td ** 0.3)
    assert dense.width == 0.3 and dense.note == "" and dense.slope == pytest.approx(0.3)
    with pytest.raises(ValueError, match="width must be a positive number"):
        fitting.local_slope(td, td, width=-1)


def test_local_slope_panel_says_why_it_is_empty():
    from fitting import plotting

    t, R = _log_curve()
    comp = fitting.compare_models(t, R, slope_width=0.3)
    ax = plotting.plot_local_slope(comp)
    assert any("not computed" in x.get_text() for x in ax.texts)


@pytest.mark.parametrize("n,caveat", [(2, True), (4, True), (5, False), (None, False)])
def test_caveat_for_few_realisations(n, caveat):
    t, R = _power13(1)
    meta = {} if n is None else {"method": {"realisations": n}}
    comp = fitting.compare_models(t, R, 0.02 * R, meta=meta)
    assert bool(comp.caveats) == caveat
    assert (comp["power13"].gof.p_chi2 is None) == caveat
    if caveat:
        assert f"standard error of {n} realisations" in comp.caveats[0]
        assert "caveat: sigma_R" in comp.table()
        assert json.loads(comp.to_json())["caveats"] == comp.caveats
    # the argument overrides the sidecar
    assert fitting.compare_models(t, R, 0.02 * R, meta=meta, realisations=2).caveats


def test_cli_fit_prints_and_writes_the_verdict(tmp_path, capsys):
    import shock_cli

    t, R = _log_curve()
    src = tmp_path / "logcurve.csv"
    fitting.write_curve(src, t, R, None, meta={"name": "logcurve", "synthetic": False})
    out = tmp_path / "out"
    assert shock_cli.main(["fit", str(src), "--no-figure", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "bck: WARNING unidentified parameters" in text
    assert "verdict: no model fits this window" in text
    assert "BCK vs t^{1/3} on [" in text
    assert "local slope d ln R/d ln t (0.75-decade windows; widened" in text
    doc = json.loads((out / "logcurve.json").read_text())
    assert doc["verdict"]["preferred"] is None
    assert doc["local_slope"]["width_decades"] == 0.75
    assert shock_cli.main(["fit", str(src), "--no-figure", "-o", str(out), "--force",
                           "--slope-width", "1.5"]) == 0
    assert "(1.5-decade windows)" in capsys.readouterr().out
