"""The paper application (paper/): tiny runs of a few figures, the figure registry, the
scales (the paper-scale scenes are built and checked, never run in tests), figure data
on disk and --reuse."""
import math
import re

import numpy as np
import pytest

import paper
from paper import FIGURES, FigureData, run_figures, scene_for
from paper.scales import bundled_scene


def test_tiny_figures_write_files_and_report(tmp_path):
    res = run_figures([1, 3, 5], scale="tiny", out=tmp_path, quiet=True)
    assert all(o.ok for o in res.values()), {n: o.error for n, o in res.items()}
    figs = tmp_path / "figures"
    for n in (1, 3, 5):
        for ext in ("png", "pdf", "csv"):
            p = figs / f"{FIGURES[n].name}.{ext}"
            assert p.exists() and p.stat().st_size > 0, p
        assert (tmp_path / "data" / f"figure{n}.npz").exists()
    report = (tmp_path / "report.md").read_text()
    assert "Figure 3" in report and "tiny" in report and "no floor" in report
    line = next(l for l in report.splitlines() if l.startswith("| BCK R0"))
    assert re.search(r"\d+\.\d+ ± \d", line), line
    assert re.search(r"late exponent alpha.*\| 0\.\d+ ± ", report)
    assert_no_overlapping_tick_labels(tmp_path, [1, 3, 5])


def test_the_papers_scene_is_defined_once_in_its_scene_file():
    p = bundled_scene("paper")
    for n in (1, 2, 3, 4, 7, 8):
        fig = FIGURES[n]
        v = fig.variants_at("paper")[0]
        s = scene_for(fig, v, "paper")
        assert s.box == p.box == 1000.0 and s.phi == p.phi and s.t_first == p.t_first
    s = scene_for(FIGURES[3], FIGURES[3].variants[0], "paper")
    assert (s.box, s.phi, s.restitution, s.delta, s.t_end, s.seeds) == \
        (p.box, p.phi, p.restitution, p.delta, p.t_end, p.seeds)
    assert s.observables == bundled_scene("fig_3").observables     # the figure's own
    s1 = scene_for(FIGURES[1], FIGURES[1].variants[0], "paper")
    assert s1.snapshot_times == p.snapshot_times == (1e3, 1e4, 1e5, 1e6)
    # variants apply on top of the paper scale; the elastic blast (R ~ t^(1/2)) reaches
    # 0.3 L by 1e4 t_c, so it stops there
    el = next(v for v in FIGURES[2].variants if v.changes.get("restitution") == 1.0)
    el = scene_for(FIGURES[2], el, "paper")
    assert el.restitution == 1.0 and el.t_end == 1e4 and el.box == 1000.0


def test_paper_scale_ambient_runs_to_a_fixed_multiple_of_the_crossover():
    # each Lambda runs to t = 5 Lambda^(-3/2), i.e. the same range of t Lambda^(3/2)
    # (the collapse variable); the Lambda = 0 reference comes first and covers them all
    scenes = [s for _, s in FIGURES[7].scenes("paper")]
    ref, hot = scenes[0], scenes[1:]
    assert ref.effects["ambient"]["lam"] == 0.0
    lams = [s.effects["ambient"]["lam"] for s in hot]
    assert min(lams) <= 1 / 3200 and max(lams) == 0.01
    for s in hot:
        lam = s.effects["ambient"]["lam"]
        assert s.t_end * lam ** 1.5 == pytest.approx(5.0, rel=5e-3)   # 3 digits
        assert s.t_end <= ref.t_end and s.box == 1000.0
        assert (s.n_samples - 1) / math.log10(s.t_end) >= 7      # >= 7 samples per decade
    assert 0.02 in [s.effects["ambient"]["lam"] for _, s in FIGURES[7].scenes("quick")]


def test_paper_scale_hopping_uses_the_papers_schedule_and_large_v0():
    scenes = [s for _, s in FIGURES[8].scenes("paper")]
    assert "hopping" not in scenes[0].effects              # the no-hopping reference
    system = [s for s in scenes[1:] if s.effects["hopping"]["scope"] == "system"]
    assert sorted(s.v0 for s in system) == [3.0, 10.0, 100.0]
    assert all(s.effects["hopping"]["every"] == 100 and s.effects["hopping"]["kappa"] == 0.2
               and s.box == 1000.0 for s in system)
    other = [s for s in scenes[1:] if s.effects["hopping"]["scope"] == "particle"]
    assert len(other) == 1 and other[0].v0 == 10.0          # the schedule comparison


def test_quick_scenes_are_small_and_dear_variants_shorter():
    for n, fig in FIGURES.items():
        for v, s in fig.scenes("quick"):
            assert s.box <= 450 and s.t_end <= 6e4 and 1 <= len(s.seeds) <= 4, (n, v)
    el = next(v for v in FIGURES[4].variants if v.changes.get("restitution") == 1.0)
    assert scene_for(FIGURES[4], el, "paper").t_end == 1e4
    q = scene_for(FIGURES[4], el, "quick")
    assert q.t_end == 2000.0 and q.box < 1000.0


def test_cli_registers_paper_and_demo():
    import shock_cli
    p = shock_cli.build_parser()
    args = p.parse_args(["paper", "--scale", "quick", "--figure", "3", "5", "-q",
                         "--workers", "1"])
    assert args.figure == [3, 5] and args.scale == "quick" and args.quiet and args.workers == 1
    assert p.parse_args(["demo", "-q"]).quiet
    with pytest.raises(SystemExit):
        p.parse_args(["paper", "--figure", str(max(FIGURES) + 1)])


def test_every_figure_is_one_complete_object():
    assert sorted(FIGURES) == list(range(1, 15))
    # 1-8 are the paper's figures under the paper's own numbers, 9-14 go beyond it
    assert [n for n, f in FIGURES.items() if f.paper_number == n] == list(range(1, 9))
    assert [n for n, f in FIGURES.items() if f.paper_number is None] == list(range(9, 15))
    # the three that 0.1.0 numbered 6, 7, 8 (docs/paper.md): the paper's Fig. 6 has the
    # ambient snapshots, Fig. 7 R(t) for several Lambda, Fig. 8 the hopping
    for n, effect, snapshots in ((6, "ambient", True), (7, "ambient", False),
                                 (8, "hopping", False)):
        scenes = [s for _, s in FIGURES[n].scenes("paper")]
        assert FIGURES[n].scene == f"fig_{n}" and FIGURES[n].name.startswith(f"fig{n}_")
        assert any(effect in s.effects for s in scenes), n
        assert all(bool(s.snapshot_times) == snapshots for s in scenes), n
    names = [f.name for f in FIGURES.values()]
    assert len(set(names)) == len(names)
    for n, fig in FIGURES.items():
        assert fig.number == n and fig.claim and fig.title
        for m in ("compute", "draw", "rows"):
            assert callable(getattr(fig, m))
        if fig.scene is not None:
            for scale in ("quick", "paper", "tiny"):
                assert fig.scenes(scale), (n, scale)        # builds and validates them
        else:
            assert not fig.variants                          # figure 5: no simulation


def test_figures_on_another_executor_give_the_same_numbers(tmp_path):
    from concurrent.futures import ThreadPoolExecutor
    a = run_figures([3], scale="tiny", out=tmp_path / "a", quiet=True)
    with ThreadPoolExecutor(2) as ex:
        b = run_figures([3], scale="tiny", out=tmp_path / "b", quiet=True, executor=ex)
    assert a[3].data.numbers == b[3].data.numbers
    np.testing.assert_array_equal(a[3].data.arrays["R_mean"], b[3].data.arrays["R_mean"])


def test_draw_reads_only_the_saved_figure_data(tmp_path):
    run_figures([2], scale="tiny", out=tmp_path, quiet=True)
    data = FigureData.load(tmp_path / "data" / "figure2.npz")
    assert data.figure == 2 and data.scale == "tiny" and data.inputs
    from fitting.plotting import new_figure
    fig, axes = new_figure(2, 1)
    out = FIGURES[2].draw(data, ax=axes[:, 0])
    assert out is fig and axes[0, 0].lines                 # drew into the given axes
    rows = FIGURES[2].rows(data)          # the numbers, marked where they differ from the paper
    assert [k for k, _ in rows] == list(data.numbers)
    assert all(str(v).startswith(str(data.numbers[k])) for k, v in rows)
    assert_no_overlapping_tick_labels(tmp_path, [2])


def test_reuse_redraws_from_figure_data_without_running(tmp_path, monkeypatch):
    first = run_figures([3, 7], scale="tiny", out=tmp_path, quiet=True)
    assert all(o.ok for o in first.values())
    import paper.figure

    def no_runs(*a, **k):
        raise AssertionError("reuse ran a simulation")
    monkeypatch.setattr(paper.figure, "run_ensemble", no_runs)
    again = run_figures([3, 7], scale="tiny", out=tmp_path, quiet=True, reuse=True)
    assert all(o.ok and o.reused for o in again.values())
    assert again[3].data.numbers == first[3].data.numbers
    assert_no_overlapping_tick_labels(tmp_path, [3, 7])
    # without figure data, reuse loads the saved ensembles (same scene hash) instead
    (tmp_path / "data" / "figure3.npz").unlink()
    third = run_figures([3], scale="tiny", out=tmp_path, quiet=True, reuse=True)
    assert third[3].ok and third[3].data.cost["loaded"] == 1
    assert third[3].data.numbers == first[3].data.numbers
    # and without reuse it runs: the figure fails (here) and is reported, not skipped
    with pytest.raises(AssertionError, match="reuse ran a simulation"):
        run_figures([3], scale="tiny", out=tmp_path / "x", quiet=True)


def test_reuse_ignores_data_of_another_scene(tmp_path, monkeypatch):
    run_figures([3], scale="tiny", out=tmp_path, quiet=True)
    from sim import load_ensemble, write_result
    key = FIGURES[3].ensemble_key(FIGURES[3].variants[0])
    path = tmp_path / "data" / f"{key}.npz"
    ens = load_ensemble(path)
    ens.scene = ens.scene.replace(t_end=ens.scene.t_end * 2)       # another scene hash
    write_result(ens, path)
    (tmp_path / "data" / "figure3.npz").unlink()
    import paper.figure
    calls = []
    real = paper.figure.run_ensemble
    monkeypatch.setattr(paper.figure, "run_ensemble",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    # a complete ensemble of another scene is not replaced unless asked, and that is
    # known before anything runs
    from shockbase.errors import OutputError
    with pytest.raises(OutputError, match=re.escape(f"{key}.npz already holds a complete result")):
        run_figures([3], scale="tiny", out=tmp_path, quiet=True, reuse=True)
    assert calls == []
    run_figures([3], scale="tiny", out=tmp_path, quiet=True, reuse=True, force=True)
    assert calls == [1]


def test_the_layers_import_only_downwards():
    """shockbase < theory < sim | fitting < paper: no module imports a higher layer or a
    sibling (checked on the source, so a lazy import inside a function counts too)."""
    import ast
    from pathlib import Path
    root = Path(paper.__file__).parents[1]
    forbidden = {"shockbase": {"theory", "sim", "fitting", "paper"},
                 "theory": {"sim", "fitting", "paper"},
                 "sim": {"fitting", "paper"}, "fitting": {"sim", "paper"}, "paper": set()}
    for pkg, bad in forbidden.items():
        for f in (root / pkg).rglob("*.py"):
            tree = ast.parse(f.read_text())
            for node in ast.walk(tree):
                names = []
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                for name in names:
                    assert name.split(".")[0] not in bad, f"{f.relative_to(root)} imports {name}"
    # inside sim, the core never imports the scenario layer
    for f in (root / "sim" / "core").rglob("*.py"):
        tree = ast.parse(f.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:
                raise AssertionError(f"{f.name} imports from sim's scenario layer")
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and \
                    node.module.startswith("sim.") and not node.module.startswith("sim.core"):
                raise AssertionError(f"{f.name} imports {node.module}")


def test_figures_beyond_the_paper_at_tiny_scale(tmp_path):
    """Figures 9-13 run end to end on tiny scenes (their numbers mean nothing there) and
    share ensembles: figure 10 reuses figure 9's runs within one call."""
    res = run_figures([9, 10, 11, 12, 13], scale="tiny", out=tmp_path, quiet=True)
    assert all(o.ok for o in res.values()), {n: o.error for n, o in res.items()}
    assert res[10].data.cost.get("run", 0) == 0                 # figure 9's ensembles
    report = (tmp_path / "report.md").read_text()
    assert "beyond the paper" in report and "## Figure 13" in report
    assert any(k.startswith("alpha_") for k in res[9].data.arrays)
    for n in (9, 10, 11, 12, 13):
        assert (tmp_path / "figures" / f"{FIGURES[n].name}.png").exists()
    assert_no_overlapping_tick_labels(tmp_path, range(9, 14))


def test_figure_14_the_substrate_arrests_the_blast_where_the_shell_theory_says(tmp_path):
    """Figure 14 at tiny scale (box 60, to 300 t_c): the blast on drag gamma = 0.1 / t_c
    stops at the radius of the momentum-conserving shell with drag, R_inf = A
    gamma^(-1/3), A the free law's prefactor measured on the runs without substrate
    (no other constant), within 5 %; the two drag strengths give the exponent -1/3;
    friction mu g = 1e-4 / (v0 t_c) arrests the blast well short of the free one."""
    res = run_figures([14], scale="tiny", out=tmp_path, quiet=True)
    assert res[14].ok, res[14].error
    data = res[14].data
    by_key = {c["key"]: c for c in data.info["curves"]}
    drag = by_key["drag_gamma=0.1"]
    assert drag["R_final"] / drag["R_theory"] == pytest.approx(1.0, abs=0.05)
    row = next(v for k, v in data.numbers.items() if k.startswith("drag: exponents"))
    assert float(row.split("R: ")[1].split()[0]) == pytest.approx(-1 / 3, abs=0.03)
    fric = by_key["friction_mu_g=0.0001"]
    assert fric["R_final"] < 0.9 * data.arrays["R_none"][-1]      # arrested
    assert (tmp_path / "figures" / f"{FIGURES[14].name}.png").exists()
    assert_no_overlapping_tick_labels(tmp_path, [14])


@pytest.mark.bundled
def test_paper_scale_variants_beyond_the_paper_are_the_campaign():
    """The paper-scale variants of figures 9-13 are the long runs the campaign made
    (their boxes, t_end, schedules, laws and seeds), and each has its complete ensemble
    bundled with the scene's hash, so that --reuse redraws them without running
    anything. The runs' sizes and fronts: docs/asymptotics.md."""
    from paper.figure import bundled_ensemble_path
    from sim.results import read_result, stored_scene_hash

    long = {v.label: s for v, s in FIGURES[9].scenes("paper") if "long" in v.label}
    assert long["delta = 1e-4, long"].box == 3500.0 and long["delta = 1e-4, long"].t_end == 1e7
    # the viscoelastic front (380 at 6e5 t_c in the L = 1000 runs, growing as t^0.343)
    # reaches about 1000 by 1e7 t_c, below 0.4 L
    visco = long["viscoelastic, long"]
    assert 0.4 * visco.box > 380.0 * (1e7 / 6e5) ** 0.343 and visco.t_end == 1e7
    hop = [s for _, s in FIGURES[11].scenes("paper")]
    assert all(s.box >= 2400.0 and s.t_end >= 10 ** 7.5 for s in hop if s.delta == 1e-4)
    assert {s.effects["hopping"]["scope"] for s in hop} == {"system", "particle"}
    # at smaller delta the paper's schedule to 1e8 (1e-5) and 1e9 t_c (1e-6, 1e-7), 4
    # seeds each, with the viscoelastic law to 1e8 t_c, and per particle at 1e-6 to 1e8
    small = {(s.delta, s.effects["hopping"]["scope"], "viscoelastic" in s.effects): s
             for s in hop if s.delta < 1e-4}
    assert set(small) == {(1e-5, "system", False), (1e-6, "system", False),
                          (1e-7, "system", False), (1e-6, "particle", False),
                          (1e-7, "system", True)}
    assert all(len(s.seeds) >= 4 for (_, scope, _), s in small.items() if scope == "system")
    assert [small[d, "system", False].t_end for d in (1e-5, 1e-6, 1e-7)] == [1e8, 1e9, 1e9]
    assert small[1e-6, "particle", False].t_end == small[1e-7, "system", True].t_end == 1e8
    d3 = [s for _, s in FIGURES[12].scenes("paper")]
    assert all(s.dim == 3 for s in d3) and {s.delta for s in d3} == {1e-4, 1e-5, 1e-6}
    assert any("viscoelastic" in s.effects for s in d3)
    assert FIGURES[10].scenes("paper") == FIGURES[9].scenes("paper")
    for n in (9, 10, 11, 12, 13):
        fig = FIGURES[n]
        for v, scene in fig.scenes("paper"):
            path = bundled_ensemble_path(fig.ensemble_key(v))
            assert path is not None and path.exists(), (n, v.label)
            _, meta = read_result(path)
            assert stored_scene_hash(meta) == scene.hash(), (n, v.label)
            assert meta["status"] == "complete" and meta["n_runs"] == len(scene.seeds)


@pytest.mark.bundled
def test_the_delta_floor_rows_follow_the_runs_own_counters():
    """figure 9's per-window row of the front's speed over delta and the share of the
    collisions under the delta rule, on the bundled delta = 1e-4 runs at L = 3500: the
    share rises window by window, and the last decade, which holds most of the
    collisions, is at least the whole runs' share from their own counters; the speed
    falls through DELTA_FACTOR delta in the window that holds t_delta (the values:
    docs/asymptotics.md, "2D", the late rise at delta = 1e-4)."""
    from paper.figure import bundled_ensemble_path
    from paper.figures import _late
    from sim import load_ensemble

    ens = load_ensemble(bundled_ensemble_path("late_2d_step_delta=1e-4_box=3500"))
    b = _late.exponents(ens, "radial_momentum", 10.0, _late.all_runs_clean_end(ens))
    rows = [r for r in _late.floor_by_window(ens, b) if r[0] >= 1e3]
    t, speed, share = (np.array(c) for c in zip(*rows))
    whole = (sum(r.meta["delta_rule_collisions"] for r in ens.runs)
             / sum(r.meta["collisions"] for r in ens.runs))
    assert np.all(np.diff(share) > 0) and np.all(np.diff(speed) < 0)
    assert share[-1] >= whole > 0.99
    t_delta = _late.delta_crossover_time(ens)
    here = _late.nearest_sample(t, t_delta)
    assert speed[here - 1] > _late.DELTA_FACTOR > speed[here + 1]


def _hopping_bundles(keep):
    """(scene, ensemble) for each of figure 11's paper-scale variants whose scene `keep`
    accepts, from its bundle, checked clean (front below 0.4 L) to its t_end."""
    from paper.figure import bundled_ensemble_path
    from paper.figures import _late
    from sim import load_ensemble

    for v, scene in FIGURES[11].scenes("paper"):
        if keep(scene):
            ens = load_ensemble(bundled_ensemble_path(FIGURES[11].ensemble_key(v)))
            assert _late.all_runs_clean_end(ens) == pytest.approx(scene.t_end)
            yield scene, ens


@pytest.mark.bundled
def test_hopping_past_t_delta_turns_elastic_and_its_exponent_rises_past_the_minimum():
    """Figure 11's bundled runs at delta = 1e-4 (both schedules, clean to the end): the
    exponent of R has its minimum within a factor 3 of t_delta and rises in every half
    decade after it, above 0.3 with the paper's schedule and past 1/3 per particle;
    after 1e7 t_c the removals per collision fall more than tenfold and all but 1e-3 of
    the collisions are elastic under the delta rule - the delta rule, not the hopping,
    ends the fall. The values: docs/asymptotics.md, "Hopping"."""
    from paper.figures import _late

    last = {}
    for scene, ens in _hopping_bundles(lambda s: s.delta == 1e-4):
        a = _late.exponents(ens, "radius", 10.0, scene.t_end)
        late = a.t >= 1e3
        t, slope = a.t[late], a.slope[late]
        k = int(np.argmin(slope))
        assert abs(np.log(t[k] / _late.delta_crossover_time(ens))) < np.log(3.0)
        assert np.all(np.diff(slope[k:]) > 0), slope
        last[scene.effects["hopping"]["scope"]] = slope[-1]
        names = ("removed", "collisions", "delta_rule")
        rem0, coll0, _ = _late.change_over(ens, names, 1e6, 1e7)
        rem1, coll1, elastic1 = _late.change_over(ens, names, 1e7, scene.t_end)
        assert rem1 / coll1 < 0.1 * rem0 / coll0
        assert elastic1 / coll1 > 0.999
    assert last["particle"] > 1 / 3 + 0.02 and last["system"] > 0.3, last


@pytest.mark.bundled
def test_hopping_at_smaller_delta_follows_one_curve_that_keeps_falling():
    """Figure 11's runs of the paper's schedule at delta = 1e-5, 1e-6 and 1e-7 (clean
    to the end). Until a run's own t_delta the exponent of R does not depend on delta:
    in every window from 1e4 t_c that ends by the larger delta's t_delta the two agree
    within 4 standard errors of their difference or 0.003 (the boxes, so the packings,
    differ); t_delta moves more than tenfold later per decade of delta (not reached by
    1e9 t_c at 1e-7). At 1e-7 the exponent falls in every half decade from 1e4 to 1e8
    t_c, through the paper's 0.18, and a constant exponent is excluded over the last
    five windows, while the fall slows: the decay test's c1 (1/alpha = c0 + c1 ln t) is
    lower over the second half of the windows than over the first by more than 5 of
    its errors. The per-particle schedule at 1e-6 follows another, flatter curve. The
    values: docs/asymptotics.md, "Hopping"."""
    from paper.figures import _late
    from paper.figures.fig11 import PURE_FROM, decay_halves

    a, t_delta = {}, {}
    for scene, ens in _hopping_bundles(
            lambda s: s.delta < 1e-4 and "viscoelastic" not in s.effects):
        key = scene.delta if scene.effects["hopping"]["scope"] == "system" else "particle"
        a[key] = _late.exponents(ens, "radius", 10.0, scene.t_end)
        t_delta[key] = _late.delta_crossover_time(ens)
    assert t_delta[1e-7] is None and 10 * t_delta[1e-5] < t_delta[1e-6] < 1e9
    for big, small in ((1e-5, 1e-6), (1e-6, 1e-7)):
        x, y = a[big], a[small]
        n = min(len(x.t), len(y.t))
        assert np.allclose(x.t[:n], y.t[:n])
        w = (x.t[:n] >= PURE_FROM) & (x.hi[:n] <= t_delta[big] * 1.0001)
        diff = np.abs(x.slope[:n] - y.slope[:n])[w]
        sigma = np.hypot(x.err[:n], y.err[:n])[w]
        assert w.sum() >= 5 and np.all(diff < np.maximum(4 * sigma, 0.003)), (big, diff)
    y = a[1e-7]
    pure = (y.t >= PURE_FROM) & (y.hi <= 1e8 * 1.0001)
    slope = y.slope[pure]
    assert np.all(np.diff(slope) < 0) and slope[0] > 0.22 and slope[-1] < 0.125, slope
    i = np.flatnonzero(y.t >= PURE_FROM)
    tail = np.zeros(len(y.t), bool)
    tail[i[-5:]] = True
    assert _late.decay(y, tail).chi2_const > 50
    (_, d1), (_, d2) = decay_halves(y, y.t >= PURE_FROM)[1:]
    assert d1.c1 - d2.c1 > 5 * np.hypot(d1.c1_err, d2.c1_err), (d1, d2)
    # per particle (delta = 1e-6, to 1e8 t_c, t_delta not reached) another curve: it
    # too falls in every half decade, but by at most 0.01 after 1e5 t_c, and lies above
    # the paper's schedule by a gap that grows to more than 0.1 (docs/asymptotics.md)
    p = a["particle"]
    assert t_delta["particle"] is None
    late = p.t >= PURE_FROM
    n = int(late.sum())
    assert np.all(np.diff(p.slope[late]) < 0)
    assert np.all(np.diff(p.slope[p.t >= 1e5]) > -0.01)
    assert np.allclose(p.t[late], y.t[y.t >= PURE_FROM][:n])
    gap = p.slope[late] - y.slope[y.t >= PURE_FROM][:n]
    assert np.all(np.diff(gap) > -0.002) and gap[-1] > 0.1, gap


@pytest.mark.bundled
def test_hopping_with_the_viscoelastic_law_nearly_levels_off_above_the_delta_rule():
    """Figure 11's paper's-schedule runs with the viscoelastic law (floor 1e-7, to 1e8
    t_c): the exponent falls, but less and less (by less than 0.005 a half decade after
    1e6 t_c), above the delta rule's curve at 1e-7 in every window after 1e5 t_c and by
    more than 0.02 at the end; the decay test's c1 over the second half of the windows
    is under 0.35 of the first half's. The values: docs/asymptotics.md, "Hopping"
    (the viscoelastic law)."""
    from paper.figures import _late
    from paper.figures.fig11 import PURE_FROM, decay_halves

    a = {}
    for scene, ens in _hopping_bundles(lambda s: s.delta == 1e-7):
        a["viscoelastic" in scene.effects] = _late.exponents(ens, "radius", 10.0, 1e8)
    visco, step = a[True], a[False]
    assert np.allclose(visco.t, step.t)
    after = visco.t >= 1e5
    assert np.all(visco.slope[after] > step.slope[after])
    assert visco.slope[-1] - step.slope[-1] > 0.02
    late = visco.t >= 1e6
    assert np.all(np.diff(visco.slope[visco.t >= PURE_FROM]) < 0.002)
    assert np.all(np.abs(np.diff(visco.slope[late])) < 0.005), visco.slope[late]
    (_, d1), (_, d2) = decay_halves(visco, visco.t >= PURE_FROM)[1:]
    assert d2.c1 < 0.35 * d1.c1, (d1, d2)


@pytest.mark.bundled
def test_the_floor_free_windows_are_those_where_a_tenfold_floor_changes_nothing():
    """The viscoelastic runs at delta = 1e-5, 1e-6 and 1e-7 (L = 1000, the same
    packings): in every window whose front moves faster than FLOOR_FREE delta (at 1e-5)
    beta agrees with 1e-6 to 2e-4; in the last window the higher floor has raised beta
    by more than 1e-3. At 1e-6 the front stays above FLOOR_FREE delta to the end, and a
    tenfold lower floor changes beta by less than 5e-4 in every window (the scatter
    between runs whose trajectories part), under half of what the higher floor does:
    the floor-free windows are those where the floor changes nothing. The values:
    docs/asymptotics.md, "2D" (the stall and the floor)."""
    from paper.figure import bundled_ensemble_path
    from paper.figures import _late
    from sim import load_ensemble

    def beta(key):
        ens = load_ensemble(bundled_ensemble_path(key))
        return ens, _late.exponents(ens, "radial_momentum", 10.0, _late.all_runs_clean_end(ens))

    high, b_high = beta("late_2d_visco_delta=1e-5")
    low, b_low = beta("late_2d_visco_delta=1e-6")
    assert np.allclose(b_high.t, b_low.t)
    late = b_high.t >= 1e3
    free = _late.floor_free(high, b_high) & late
    assert 2 <= free.sum() < late.sum()
    assert np.all(np.abs(b_high.slope - b_low.slope)[free] < 2e-4)
    assert b_high.slope[-1] - b_low.slope[-1] > 1e-3
    _, b_lower = beta("late_2d_visco_delta=1e-7")
    assert np.allclose(b_lower.t, b_low.t) and np.all(_late.floor_free(low, b_low)[late])
    assert np.all(np.abs(b_lower.slope - b_low.slope)[late] < 5e-4)


def test_every_variant_has_an_explicit_key_and_every_bundle_a_variant():
    """Keys name the physics (not slugs of the labels), are unique per figure, and the
    bundled files are exactly the paper-scale variants of the bundled figures: a renamed
    key cannot leave a bundle behind that nothing loads."""
    from paper.figure import KEY_CHARS, bundled_ensemble_path, slug
    keys = set()
    for n, fig in FIGURES.items():
        ks = [v.key for v in fig.variants]
        assert len(set(ks)) == len(ks), n
        for v in fig.variants:
            assert KEY_CHARS.fullmatch(v.key) and v.key != slug(v.label), (n, v.label)
        if fig.bundled:
            keys |= {fig.ensemble_key(v) for v in fig.variants_at("paper")}
    import paper.beads
    keys |= paper.beads.bundled_keys()              # the bead variants (paper.beads)
    folder = bundled_ensemble_path("x").parent
    assert {p.stem for p in folder.glob("*.npz")} == keys
    assert {p.stem for p in folder.glob("*.json")} == keys
    # the defaults are in the key: every bundled 2D/3D variant names its law and delta
    for n in (9, 11, 12):
        assert all(("step_" in v.key or "visco_" in v.key) and "delta=" in v.key
                   for v in FIGURES[n].variants), n


def test_reuse_loads_a_bundle_or_refuses_in_one_line(tmp_path, monkeypatch):
    """At paper scale a bundled variant is loaded whatever its scene's name; one whose
    physics differs from its bundle is refused, naming what differs and how to rebuild
    it; one without a bundle too: --reuse never reruns it without a word."""
    import paper.figure
    from paper.figure import Context
    from shockbase.errors import InputError

    def no_runs(*a, **k):
        raise AssertionError("reuse ran a simulation")
    monkeypatch.setattr(paper.figure, "run_ensemble", no_runs)
    fig = FIGURES[13]
    v, scene = fig.scenes("paper")[0]
    ctx = Context(scale="paper", out=tmp_path, reuse=True)
    ens = fig.ensemble(ctx, v, scene.replace(name="another_label"))
    assert ctx.cost["loaded"] == 1 and len(ens.runs) == len(scene.seeds)
    ctx = Context(scale="paper", out=tmp_path, reuse=True)
    with pytest.raises(InputError) as err:
        fig.ensemble(ctx, v, scene.replace(t_end=2 * scene.t_end))
    msg = str(err.value)
    assert "\n" not in msg and "differs in t_end (30000.0 there, 60000.0 here)" in msg
    assert "python -m paper.campaign" in msg
    with pytest.raises(InputError, match="no bundled ensemble elastic_blast_renamed.npz"):
        ctx.ensemble(scene, "elastic_blast_renamed", bundled=True)
    # through the command: both variants load from their bundles, nothing runs
    out = run_figures([13], scale="paper", out=tmp_path / "p", quiet=True, reuse=True)
    assert out[13].ok and out[13].data.cost["loaded"] == 2


def test_figure5_reuse_keys_on_the_curves_content(tmp_path, monkeypatch):
    """An edited curve of the same size is another input (figure 5's --reuse redraws)."""
    import shutil

    from shockbase.resources import data_root
    copy = tmp_path / "data"
    shutil.copytree(data_root(), copy)
    monkeypatch.setenv("SHOCK_DATA_DIR", str(copy))
    before = FIGURES[5].inputs("quick")
    csv = sorted((copy / "experiment_like").glob("*.csv"))[0]
    text = csv.read_text()
    i = next(i for i, c in enumerate(text) if c in "123456789" and i > text.find("\n"))
    edited = text[:i] + ("2" if text[i] == "1" else "1") + text[i + 1:]
    assert len(edited) == len(text)
    csv.write_text(edited)
    after = FIGURES[5].inputs("quick")
    assert set(after) == set(before) and after[csv.name] != before[csv.name]
    assert all(after[k] == before[k] for k in before if k != csv.name)


def test_the_per_decade_row_covers_the_longest_runs():
    """Figure 11's per-decade row has every whole decade of the clean window, up to the
    1e9 t_c of the runs at delta = 1e-6 and 1e-7 (it stopped at 1e8 before 0.2.0), each
    the change of the ensemble means over that decade."""
    from paper.figure import bundled_ensemble_path
    from paper.figures import _late, fig11
    from sim import load_ensemble
    fig = FIGURES[11]
    longest = [v for v, s in fig.scenes("paper") if s.t_end >= 1e9]
    assert len(longest) == 2
    for v in longest:
        ens = load_ensemble(bundled_ensemble_path(fig.ensemble_key(v)))
        end = _late.all_runs_clean_end(ens)
        assert end >= 1e9 * 0.9999
        parts = fig11._per_decade(ens, end).split("; ")
        assert [p.split(":")[0] for p in parts] == [f"1e{e}" for e in range(1, 10)]
        rem, dc, ddr = _late.change_over(ens, ("removed", "collisions", "delta_rule"),
                                         1e8, 1e9)
        assert parts[-1] == f"1e9: {rem:.0f}, {dc:.3g}, {ddr / dc:.3f}"
    # a run that ends inside a decade gets none for it; one that starts late, none before
    short = load_ensemble(bundled_ensemble_path(fig.ensemble_key(fig.variants[0])))
    row = fig11._per_decade(short, 10 ** 7.5)
    assert row.split("; ")[-1].startswith("1e7:")
    assert fig11._per_decade(short, 5.0).startswith("n/a")


def overlapping_tick_labels(fig):
    """[(axis label, "x"/"y", text, text)] for every two tick labels of one axis of `fig`
    whose rendered boxes overlap (only the ticks within the axis' view are drawn)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    found = []
    for ax in fig.axes:
        if not ax.axison:
            continue
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            lo, hi = sorted(axis.get_view_interval())
            boxes = []
            for lab in axis.get_ticklabels(which="both"):
                loc = lab.get_position()[0 if name == "x" else 1]
                if lab.get_visible() and lab.get_text() and \
                        lo - 1e-9 * abs(lo) <= loc <= hi + 1e-9 * abs(hi):
                    boxes.append((lab.get_text(), lab.get_window_extent(renderer)))
            for i, (a, box_a) in enumerate(boxes):
                for b, box_b in boxes[i + 1:]:
                    if box_a.overlaps(box_b):
                        found.append((axis.get_label_text(), name, a, b))
    return found


def drawn_tick_labels(axis):
    lo, hi = sorted(axis.get_view_interval())
    i = 0 if axis.axis_name == "x" else 1
    return [lab.get_text() for lab in axis.get_ticklabels(which="both")
            if lab.get_text() and lo <= lab.get_position()[i] <= hi]


@pytest.mark.parametrize("width", [4.0, 13.0 / 3])
@pytest.mark.parametrize("lo, hi", [(20.0, 700.0), (0.015, 0.12), (110.0, 315.0),
                                    (8.0, 95.0), (60.0, 150.0), (1.5, 1e4), (3e-3, 0.4)])
def test_log_axes_label_ticks_without_overlap(lo, hi, width):
    """The axis spans where matplotlib's default minor labels touched on the figures'
    panels ("3×10¹4×10¹": figures 7, 12 and 13 at quick scale) keep labels apart on
    both axes, and still label at least two ticks."""
    from fitting.plotting import log_axes, new_figure
    fig, axes = new_figure(1, 1, figsize=(width, width * 0.9))
    ax = log_axes(axes[0, 0], "xy")
    ax.plot([lo, hi], [lo, hi])
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    assert overlapping_tick_labels(fig) == []
    fig.canvas.draw()
    assert len(drawn_tick_labels(ax.xaxis)) >= 2 and len(drawn_tick_labels(ax.yaxis)) >= 2


def test_every_figure_draws_without_overlapping_tick_labels(tmp_path):
    """Every figure drawn from its saved figure data: no two tick labels of an axis
    overlap. Figures 4, 6 and 8 here at the tiny scale, the other tiny ones in the tests
    that already make them (figures 1-3, 5, 7 and 9-13), figures 9-13 also from the
    bundled paper-scale ensembles (--reuse: nothing runs)."""
    res = run_figures([4, 6, 8], scale="tiny", out=tmp_path / "tiny", quiet=True)
    late = run_figures(list(range(9, 15)), scale="paper", out=tmp_path / "paper",
                       quiet=True, reuse=True)
    assert all(o.ok for o in (*res.values(), *late.values()))
    assert not any(o.data.cost.get("run") for o in late.values())
    for n in (4, 6, 8):
        assert_no_overlapping_tick_labels(tmp_path / "tiny", [n])
    assert_no_overlapping_tick_labels(tmp_path / "paper", range(9, 15))
    # figure 14 from its bundled runs: drag is the shell theory with no free constant,
    # friction has its exponents (docs/effects.md, "The blast on a substrate")
    data = late[14].data
    for c in data.info["curves"]:
        if c["law"] == "drag":
            assert c["R_final"] / c["R_theory"] == pytest.approx(1.0, abs=0.05), c["key"]
            assert c["t_arrest"] / c["t_theory"] == pytest.approx(1.0, abs=0.08), c["key"]
        elif c["law"] == "friction" and "_" not in c["key"].split("mu_g=")[1]:
            assert 0.78 < c["R_final"] / c["R_theory"] < 0.9, c["key"]
    rows = {k.split(":")[0]: v for k, v in data.numbers.items() if "exponents" in k}
    for law, (want_r, want_t) in (("drag", (-1 / 3, -1.0)), ("friction", (-0.2, -0.6))):
        r, t = (float(x.split()[0]) for x in rows[law].replace("R: ", "").split("t: "))
        assert r == pytest.approx(want_r, abs=0.02) and t == pytest.approx(want_t, abs=0.03)


def assert_no_overlapping_tick_labels(out, figures):
    """Figures `figures`, drawn from their figure data in OUT/data, have no two tick labels
    of one axis that overlap."""
    for n in figures:
        data = FigureData.load(out / "data" / f"figure{n}.npz")
        assert overlapping_tick_labels(FIGURES[n].draw(data)) == [], n


def test_a_curve_hidden_by_another_is_drawn_dashed_and_named_in_the_legend():
    """Figure 12 at quick scale: delta = 1e-4 and 1e-5 give the same exponents (the floor
    is not reached), and one curve hid the other without a word."""
    from fitting.plotting import new_figure
    from paper.figures import _late
    t = np.array([10.0, 31.6, 100.0])
    a = {"a_x_t": t, "a_x_slope": np.array([0.27, 0.24, 0.23]), "a_x_err": np.full(3, 0.01)}
    a.update({"a_y_t": t, "a_y_slope": a["a_x_slope"] + 4e-5, "a_y_err": np.full(3, 0.01),
              "a_z_t": t, "a_z_slope": a["a_x_slope"] + 0.006, "a_z_err": np.full(3, 0.01)})
    curves = [{"key": "x", "label": "delta = 1e-4"}, {"key": "y", "label": "delta = 1e-5"},
              {"key": "z", "label": "delta = 1e-6"}]
    assert [_late.coincides_with(a, curves, "a", i) for i in range(3)] == \
        [None, "delta = 1e-4", None]
    fig, axes = new_figure()
    _late.draw_slopes(axes[0, 0], a, curves, "a", ["C0", "C1", "C2"], [], "alpha")
    texts = [x.get_text() for x in axes[0, 0].get_legend().get_texts()]
    assert texts == [r"$\delta = 10^{-4}$",
                     r"$\delta = 10^{-5}$ (on $\delta = 10^{-4}$: they coincide)",
                     r"$\delta = 10^{-6}$"]
    lines = [c.lines[0] for c in axes[0, 0].containers]
    assert [ln.get_linestyle() for ln in lines] == ["-", "--", "-"]


def test_rows_below_the_paper_scale_that_differ_from_the_paper_say_so():
    """The quick scale's -1.18 against the paper's -3/2 (figure 7) is marked as a
    quick-scale number; one that agrees, or a row that only compares, is left alone."""
    numbers = {"slope of ln t_x vs ln Lambda (paper -3/2)": "-1.18",
               "collapse exponent (paper 3/2)": "0.991 (spread 0.028)",
               "BCK R0 (paper 10.30 ± 0.21)": "10.6 ± 0.3",
               "BCK t0 (paper 35.79 ± 2.35)": "26.2 ± 3.7",
               "late exponent (paper 0.18 with hopping)": "0.341 ± 0.0018",
               "periodic": "no"}
    rows = dict(FIGURES[7].rows(FigureData(7, "quick", {}, numbers, {}, {}, {})))
    for k in ("slope of ln t_x vs ln Lambda (paper -3/2)", "collapse exponent (paper 3/2)",
              "BCK t0 (paper 35.79 ± 2.35)"):
        assert rows[k].startswith(numbers[k] + " (quick scale; the paper gives "), k
    assert "the paper gives 3/2" in rows["collapse exponent (paper 3/2)"]
    for k in ("BCK R0 (paper 10.30 ± 0.21)", "late exponent (paper 0.18 with hopping)",
              "periodic"):
        assert rows[k] == numbers[k], k
    assert FIGURES[7].rows(FigureData(7, "paper", {}, numbers, {}, {}, {})) == \
        list(numbers.items())


def test_labels_are_mathtext_not_raw_numbers():
    """Snapshot titles read t = 10^3 t_c (not 1e+03), a fit's time axis t / t_c (not the
    raw unit text "t [t_c = 1/(v0 n^(1/d))]")."""
    from types import SimpleNamespace

    from fitting.plotting import _unit_label
    from paper.figures import _snapshots
    from paper.style import tex_number
    assert [tex_number(v) for v in (1e3, 2.5e4, 31.6, 1e-5)] == \
        ["10^{3}", r"2.5\times10^{4}", "31.6", "10^{-5}"]
    comp = SimpleNamespace(meta={"units": {"t": "t_c = 1/(v0 n^(1/d))", "R": "particle diameters"}})
    assert _unit_label(comp, "t", "t") == r"$t\,/\,t_c$"
    assert _unit_label(comp, "R", "R") == "$R$ [particle diameters]"
    assert _unit_label(SimpleNamespace(meta={}), "t", "t") == "$t$"
    assert _unit_label(SimpleNamespace(meta={"units": {"t": "t_s"}}), "t", "t") == r"$t\,/\,t_s$"
    assert _unit_label(SimpleNamespace(meta={"units": {"t": "s"}}), "t", "t") == "$t$ [s]"
    x = np.random.default_rng(0).uniform(0, 10, (20, 2))
    arrays = {"snap0_t": np.array(1e3), "snap0_x": x, "snap0_hi": np.zeros(20, bool)}
    fig = _snapshots.draw(arrays, {"box": 10.0, "front_over_box": [None],
                                   "labels": ["at rest", "moving"], "periodic_fraction": 0.4})
    assert fig.axes[0].get_title() == r"(a) $t = 10^{3}\,t_c$"


def test_the_demo_draws_the_figures_beyond_the_paper_from_their_bundles(tmp_path,
                                                                          monkeypatch, capsys):
    """shock demo: the paper's figures simulated at the quick scale, the ones beyond
    it loaded from their bundled paper-scale runs (nothing run, nothing written to
    OUT/data for them), one report that says which scale each figure is at; a saved
    ensemble of another scene where a bundled figure's would go is not in the way."""
    import shutil
    from pathlib import Path

    import paper.main
    from paper.report import span

    monkeypatch.setattr(paper.main, "FIGURES", {1: FIGURES[1], 13: FIGURES[13]})
    (tmp_path / "data").mkdir(parents=True)
    stale = tmp_path / "data" / f"{FIGURES[13].ensemble_key(FIGURES[13].variants[0])}.npz"
    other = sorted((Path(paper.__file__).parents[1] / "data" / "ensembles").glob("substrate_*.npz"))[0]
    shutil.copy(other, stale)                   # a complete ensemble of another scene
    status = paper.main.main_job(out=tmp_path)
    out = capsys.readouterr().out
    assert status == 0, out
    assert out.index("[paper] figure 13") < out.index("[paper] figure 1 ")   # bundles first
    report = (tmp_path / "report.md").read_text()
    assert report.startswith("# Paper figures from simulation (quick and paper scale)")
    assert "Figures 13 at the **paper** scale, drawn from their bundled runs" in report
    assert "Figures 1 at the **quick** scale" in report
    fig1 = report[report.index("## Figure 1:"):report.index("## Figure 13:")]
    fig13 = report[report.index("## Figure 13:"):]
    assert "scale quick." in fig1 and "scale paper." in fig13
    assert "2 of 2 ensembles loaded" in fig13
    assert stale.read_bytes() == other.read_bytes()     # loaded, not rerun and saved
    assert (tmp_path / "figures" / f"{FIGURES[13].name}.png").exists()
    assert span([9, 10, 11, 12]) == "9-12" and span([1, 3]) == "1, 3" and span([4]) == "4"
