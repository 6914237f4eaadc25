"""Loader (project CSV, WebPlotDigitizer exports), CLI, outputs and plots."""
import argparse
import json

import numpy as np
import pytest

import fitting
from fitting import cli as fcli
from shockbase.curves import load_curve, load_curves, write_curve


def test_project_csv_round_trip_with_sidecar(tmp_path):
    t = np.array([1.0, 2.0, 4.0])
    R = np.array([1.5, 2.25, 3.5])
    s = np.array([0.1, 0.1, 0.2])
    p = write_curve(tmp_path / "c.csv", t, R, s, meta={"name": "c", "synthetic": True})
    c = load_curve(p)
    np.testing.assert_array_equal(c.t, t)
    np.testing.assert_array_equal(c.R, R)
    np.testing.assert_array_equal(c.sigma, s)
    assert c.synthetic and c.name == "c" and c.fmt == "project"


def test_column_aliases_and_comments(tmp_path):
    p = tmp_path / "sim.csv"
    p.write_text("# from a simulator scene\ntime [t0],radius [sigma],R_err\n1,2,0.1\n2,3,0.1\n")
    c = load_curve(p)
    assert c.t.tolist() == [1, 2] and c.R.tolist() == [2, 3] and c.sigma.tolist() == [0.1, 0.1]


def test_missing_column_is_named(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("time,foo\n1,2\n")
    with pytest.raises(ValueError, match=r"no radius \(R\) column"):
        load_curve(p)


def test_non_number_cell_is_named(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("t,R\n1,2\n2,abc\n")
    with pytest.raises(ValueError, match=r"R row 2: 'abc' is not a number"):
        load_curve(p)


def test_webplotdigitizer_single_dataset_is_sorted(tmp_path):
    p = tmp_path / "wpd.csv"
    p.write_text("10.5, 3.2\n1.25, 1.5\n3.0, 2.1\n")
    c = load_curve(p)
    assert c.fmt == "webplotdigitizer"
    assert c.t.tolist() == [1.25, 3.0, 10.5]
    assert c.R.tolist() == [1.5, 2.1, 3.2]
    assert c.sigma is None


def test_webplotdigitizer_export_all_with_ragged_columns(tmp_path):
    p = tmp_path / "wpd_all.csv"
    p.write_text("4 mm,,16 mm,\nX,Y,X,Y\n1,2,1,3\n2,2.5,2,3.8\n,,3,4.4\n")
    cs = load_curves(p)
    assert [c.name for c in cs] == ["4 mm", "16 mm"]
    assert cs[0].t.tolist() == [1, 2] and cs[1].R.tolist() == [3, 3.8, 4.4]
    with pytest.raises(ValueError, match="holds 2 datasets"):
        load_curve(p)
    assert load_curve(p, dataset="16 mm").t.size == 3


def test_webplotdigitizer_semicolon_and_decimal_comma(tmp_path):
    p = tmp_path / "wpd_de.csv"
    p.write_text("1,5; 2,25\n3,0; 3,5\n")
    c = load_curve(p)
    assert c.t.tolist() == [1.5, 3.0] and c.R.tolist() == [2.25, 3.5]


def _parser():
    ap = argparse.ArgumentParser(prog="shock")
    sub = ap.add_subparsers(dest="command")
    fcli.register(sub)
    return ap


def test_cli_fit_one_file_writes_outputs(tmp_path, capsys):
    data = fitting.bundled_datasets()[0]
    args = _parser().parse_args(["fit", str(data), "--models", "bck,power13,power",
                                 "--window", "5:", "--out", str(tmp_path)])
    assert args.func(args) == 0
    out = capsys.readouterr().out
    assert "preferred by AIC" in out and "power13" in out and "synthetic" in out.lower()
    js = list(tmp_path.glob("*.json"))
    assert len(js) == 1
    doc = json.loads(js[0].read_text())
    assert [m["name"] for m in doc["models"]] == ["bck", "power13", "power"]
    assert doc["window"]["t_min"] == 5.0 and doc["window"]["t_max"] is None
    assert min(doc["data"]["t"]) < 5.0  # data kept whole, window applied to the fits
    assert all(min(m["t"]) >= 5.0 for m in doc["models"])
    assert list(tmp_path.glob("*.png")) and list(tmp_path.glob("*.pdf"))
    assert list(tmp_path.glob("*.csv"))


def test_cli_bad_window_is_an_error_message_not_a_traceback(tmp_path, capsys):
    import shock_cli
    data = fitting.bundled_datasets()[0]
    rc = shock_cli.main(["fit", str(data), "--window", "1000:2000", "-q", "--out",
                         str(tmp_path)])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.startswith("shock fit: model 'bck' has 2 free parameters")
    assert len(err.strip().splitlines()) == 1


def test_cli_bundled_quiet(tmp_path, capsys):
    args = _parser().parse_args(["fit", "--bundled", "-q", "--no-figure", "--out",
                                 str(tmp_path)])
    assert args.func(args) == 0
    assert capsys.readouterr().out == ""
    assert len(list(tmp_path.glob("*.json"))) == len(fitting.bundled_datasets())


def test_shock_dispatcher_knows_fit():
    import shock_cli
    parser = shock_cli.build_parser()
    args = parser.parse_args(["fit", "--bundled", "-q"])
    assert args.func is fcli.run_fit


def test_compare_bundled_summaries(tmp_path):
    summ = fitting.compare_bundled(tmp_path, quiet=True)
    assert len(summ) == len(fitting.bundled_datasets()) >= 3
    for s in summ:
        # synthetic stand-ins say so in their name; simulator curves are not synthetic
        assert s["synthetic"] == ("synthetic" in s["label"].lower())
        assert set(s["models"]) >= {"bck", "power13", "power", "crossover"}
        assert s["best"] in s["models"]
    big = [s for s in summ if "16mm" in s["label"]][0]
    assert big["best"] == "crossover"
    a2, e2 = big["models"]["crossover"]["params"]["alpha2"]
    assert abs(a2 - 0.18) < 3 * e2 + 0.02


def test_table_csv_json_are_consistent():
    t = np.logspace(0, 2, 25)
    R = 2 * t ** 0.3
    comp = fitting.compare_models(t, R * np.exp(0.01 * np.sin(7 * t)), label="x")
    rows = comp.to_csv().strip().splitlines()
    assert rows[0].startswith("dataset,model,ndata")
    assert len(rows) == 1 + sum(len(f.params) for f in comp)
    doc = json.loads(comp.to_json())
    for f, m in zip(comp, doc["models"]):
        assert m["aic"] == pytest.approx(f.aic)
        assert m["params"].keys() == f.params.keys()
    assert "chi2_red" in comp.table()
    weights = [f.akaike_weight for f in comp]
    assert sum(weights) == pytest.approx(1.0)


def test_plot_functions_return_axes_and_take_ax():
    from fitting import plotting

    t = np.logspace(0, 2, 25)
    comp = fitting.compare_models(t, 2 * t ** 0.3 * (1 + 0.01 * np.cos(t)))
    for fn in (plotting.plot_fits, plotting.plot_residuals, plotting.plot_local_slope):
        ax = fn(comp)
        assert ax is not None and ax.get_xscale() == "log"
        fig, axes = plotting.new_figure()
        assert fn(comp, ax=axes[0, 0]) is axes[0, 0]
    fig = plotting.plot_comparison(comp)
    assert len(fig.axes) == 3


def test_reference_slopes_take_the_paper_guide_colours():
    """The fit figure's 1/3 and 0.18 lines and the paper's t^{1/3} and t^{0.18} guides
    are drawn in the same colours (they were swapped once)."""
    from matplotlib.colors import same_color

    from fitting import plotting
    from paper import style

    t = np.logspace(0, 2, 25)
    comp = fitting.compare_models(t, 2 * t ** 0.3 * (1 + 0.01 * np.cos(t)))
    ax = plotting.plot_local_slope(comp)
    refs = {round(ln.get_ydata()[0], 6): ln.get_color() for ln in ax.lines
            if ln.get_linestyle() == "--"}
    _, axes = plotting.new_figure()
    for slope, key in ((1 / 3, "1/3"), (0.18, "0.18")):
        assert same_color(refs[round(slope, 6)], style.GUIDE_COLOR[key]), key
        style.guide(axes[0, 0], t, 1.0, 1.0, slope, key)          # default colour
        assert same_color(axes[0, 0].lines[-1].get_color(), style.GUIDE_COLOR[key]), key
    assert not same_color(style.GUIDE_COLOR["1/3"], style.GUIDE_COLOR["0.18"])


def test_save_figure_writes_a_png_and_a_pdf_atomically(tmp_path):
    from fitting import plotting

    fig, axes = plotting.new_figure(figsize=(2, 1.5))
    axes[0, 0].plot([1, 2], [1, 2])
    out = plotting.save_figure(fig, tmp_path / "sub" / "f")
    png, pdf = out["png"].read_bytes(), out["pdf"].read_bytes()
    assert png.startswith(b"\x89PNG") and pdf.startswith(b"%PDF")
    # PNG header: width and height in pixels = inches x DPI
    w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert (w, h) == (2 * plotting.DPI, round(1.5 * plotting.DPI))
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["f.pdf", "f.png"]


def test_collapse_recovers_scaling_function():
    lams = (1e-3, 4e-3, 1.6e-2)
    curves = []
    rng = np.random.default_rng(9)
    for lam in lams:
        t = np.logspace(1, 5.5, 40)
        R = fitting.ambient_scaling(t, lam, 1.2, 0.8, 0.05) * np.exp(
            0.01 * rng.standard_normal(t.size))
        curves.append((t, R, 0.01 * R, lam))
    col = fitting.collapse_curves(curves)
    assert col.fit.value("xc") == pytest.approx(0.8, rel=0.1)
    assert col.fit.value("beta") == pytest.approx(0.05, abs=0.02)
    from fitting.plotting import plot_collapse

    assert plot_collapse(col) is not None


def test_compare_models_returns_one_result_per_model_in_order():
    t = np.logspace(0, 2, 25)
    comp = fitting.compare_models(t, 2 * t ** 0.3 * (1 + 0.01 * np.cos(t)),
                                  models=("power", "bck", "power13"))
    assert isinstance(comp, list) and len(comp) == 3
    assert [r.name for r in comp] == ["power", "bck", "power13"]
    assert comp["bck"] is comp[1]
    for r in comp:
        assert set(r.params) >= ({"A"} if r.name.startswith("power") else {"R0", "t0"})
        assert all(len(v) == 2 for v in r.params.values())
        assert np.isfinite([r.aic, r.bic, r.redchi]).all()
    with pytest.raises(KeyError, match="no model 'energy'"):
        comp["energy"]


def _scaling_curves(lams, f, t=None, b=1.5):
    t = np.geomspace(1.0, 1e7, 400) if t is None else t
    return t, [(lam, t, t ** (1 / 3) * f(t * lam ** b)) for lam in lams]


def test_crossover_times_and_their_exponent_recover_the_scaling_form():
    f = lambda x: (1 + x) ** (-1 / 3)                      # noqa: E731
    lams = [1e-2, 5e-3, 2.5e-3, 1.25e-3]
    t, curves = _scaling_curves(lams, f)
    r0 = t ** (1 / 3)
    x_star = 0.8 ** -3 - 1                                  # f(x*) = 0.8
    tx = [fitting.crossover_time(tt, R, t, r0, 0.8) for lam, tt, R in curves]
    np.testing.assert_allclose(np.array(tx) * np.array(lams) ** 1.5, x_star, rtol=2e-3)
    b, be = fitting.crossover_exponent(lams, tx)
    assert b == pytest.approx(-1.5, abs=2e-3) and be < 1e-2
    # with a different exponent in the data the measured slope follows it
    t, curves12 = _scaling_curves(lams, f, b=1.2)
    tx12 = [fitting.crossover_time(tt, R, t, r0, 0.8) for lam, tt, R in curves12]
    assert fitting.crossover_exponent(lams, tx12)[0] == pytest.approx(-1.2, abs=2e-3)
    a, spread = fitting.best_collapse_exponent(curves)
    assert a == pytest.approx(1.5, abs=0.01) and spread < 1e-3
    assert fitting.collapse_spread(1.0, curves) > 20 * spread
    assert fitting.best_collapse_exponent(curves12)[0] == pytest.approx(1.2, abs=0.01)


def test_crossover_time_hard_cases():
    t = np.geomspace(1, 1e4, 50)
    r0 = t ** (1 / 3)
    assert np.isnan(fitting.crossover_time(t, r0, t, r0))            # never crosses
    assert fitting.crossover_time(t, 0.5 * r0, t, r0) == t[0]        # crossed before t[0]
    R = r0 * np.where(t > 100, 0.5, 1.0)
    R[3] = np.nan                                                    # a gap is skipped
    tx = fitting.crossover_time(t, R, t, r0)
    i = np.searchsorted(t, 100)                 # bracketed by the samples around the step
    assert t[i - 1] < tx < t[i]
    # times outside the reference are not extrapolated
    assert np.isnan(fitting.crossover_time(t * 1e5, 0.1 * r0, t, r0))
    with pytest.raises(ValueError, match="ratio"):
        fitting.crossover_time(t, r0, t, r0, ratio=1.2)
    b, be = fitting.crossover_exponent([0.1, 0.05], [10.0, np.nan])
    assert np.isnan(b) and np.isnan(be)                               # one point: no slope
    b, be = fitting.crossover_exponent([0.1, 0.05], [10.0, 28.0])
    assert np.isfinite(b) and np.isnan(be)                            # two: no error
    b, be = fitting.crossover_exponent([0.1, 0.05, 0.025], [10.0, 28.0, 80.0],
                                       [1.0, 2.8, 8.0])
    assert -1.6 < b < -1.4 and 0 < be < 0.2
    with pytest.raises(ValueError, match="two curves"):
        fitting.best_collapse_exponent(curves=[(0.1, t, r0)])
