"""The paper figures pipeline (sim.paper): tiny runs of a few figures and the paper-scale
scene mapping (paper scale is never run in tests)."""
import math
import re

import pytest

from sim import paper


def test_tiny_figures_write_files_and_report(tmp_path):
    res = paper.run_figures([1, 3, 5], scale="tiny", out=tmp_path, quiet=True)
    assert not any(isinstance(v, str) for v in res.values()), res
    figs = tmp_path / "figures"
    for stem in ("fig1_snapshots", "fig3_radius_bck", "fig5_bundled_synthetic"):
        for ext in ("png", "pdf", "csv"):
            p = figs / f"{stem}.{ext}"
            assert p.exists() and p.stat().st_size > 0, p
    report = (tmp_path / "report.md").read_text()
    assert "Figure 3" in report and "tiny" in report
    line = next(l for l in report.splitlines() if l.startswith("| BCK R0"))
    assert re.search(r"\d+\.\d+ ± \d", line), line
    assert re.search(r"late exponent alpha.*\| 0\.\d+ ± ", report)


def test_paper_scale_mapping():
    for n in (1, 2, 3, 4, 6, 7):
        s = paper.paper_scene(paper.quick_scene(n))
        assert s.box == 1000.0 and s.phi == 0.2 and s.restitution == 0.1
        assert s.delta == 1e-4 and s.v0 == 1.0 and s.t_end == 1e6
        assert len(s.seeds) == 8
    s = paper.scene_for(3, paper.FIGURES[3][2][0], "paper")
    assert (s.box, s.phi, s.restitution, s.delta, s.t_end, len(s.seeds)) == \
        (1000.0, 0.2, 0.1, 1e-4, 1e6, 8)
    assert paper.paper_scene(paper.quick_scene(1)).snapshot_times == (1e3, 1e4, 1e5, 1e6)
    # variants apply on top of the paper scale; quick-only shortcuts do not, but the
    # elastic blast (R ~ t^(1/2)) reaches 0.3 L by 1e4 t_c, so it stops there
    el = paper.scene_for(2, paper.FIGURES[2][2][3], "paper")
    assert el.restitution == 1.0 and el.t_end == 1e4 and el.box == 1000.0
    amb = paper.variants(6, "paper")
    assert [v.label for v in amb][0] == "Lambda = 0"        # the reference comes first
    lams = [paper.scene_for(6, v, "paper").effects["ambient"]["lam"] for v in amb]
    assert lams[0] == 0.0 and min(lams[1:]) <= 1 / 3200 and max(lams) == 0.01
    assert all(paper.scene_for(6, v, "paper").box == 1000.0 for v in amb)
    assert 0.02 in [paper.scene_for(6, v, "quick").effects["ambient"]["lam"]
                    for v in paper.variants(6, "quick")]


def test_paper_scale_ambient_runs_to_a_fixed_multiple_of_the_crossover():
    # each Lambda runs to t = 5 Lambda^(-3/2), i.e. the same range of t Lambda^(3/2)
    # (the collapse variable); the Lambda = 0 reference covers the longest of them
    scenes = [paper.scene_for(6, v, "paper") for v in paper.variants(6, "paper")]
    ref, hot = scenes[0], scenes[1:]
    for s in hot:
        lam = s.effects["ambient"]["lam"]
        assert s.t_end * lam ** 1.5 == pytest.approx(5.0, rel=5e-3)   # 3 digits
        assert s.t_end <= ref.t_end
        assert (s.n_samples - 1) / math.log10(s.t_end) >= 7      # >= 7 samples per decade


def test_paper_scale_hopping_uses_the_papers_schedule_and_large_v0():
    vs = paper.variants(7, "paper")
    scenes = [paper.scene_for(7, v, "paper") for v in vs]
    assert "hopping" not in scenes[0].effects              # the no-hopping reference
    system = [s for s in scenes[1:] if s.effects["hopping"]["scope"] == "system"]
    assert sorted(s.v0 for s in system) == [3.0, 10.0, 100.0]
    assert all(s.effects["hopping"]["every"] == 100 and s.effects["hopping"]["kappa"] == 0.2
               and s.box == 1000.0 for s in system)
    other = [s for s in scenes[1:] if s.effects["hopping"]["scope"] == "particle"]
    assert len(other) == 1 and other[0].v0 == 10.0          # the schedule comparison


def test_quick_scenes_are_small():
    for n in (1, 2, 3, 4, 6, 7):
        s = paper.quick_scene(n)
        assert s.box <= 300 and s.t_end <= 3e4 and 2 <= len(s.seeds) <= 4


def test_cli_registers_paper():
    import shock_cli
    p = shock_cli.build_parser()
    args = p.parse_args(["paper", "--scale", "quick", "--figure", "3", "5", "-q"])
    assert args.figure == [3, 5] and args.scale == "quick" and args.quiet
    with pytest.raises(SystemExit):
        p.parse_args(["paper", "--figure", "9"])


def test_every_figure_has_a_scene_a_function_and_a_claim():
    for n, (name, title, variants) in paper.FIGURES.items():
        assert n in paper._FUNCS and n in paper.CLAIMS, n
        if n != 5:                                   # figure 5 runs no simulation
            paper.quick_scene(n)


def test_figures_on_another_executor_give_the_same_numbers(tmp_path):
    from concurrent.futures import ThreadPoolExecutor
    a = paper.run_figures([3], scale="tiny", out=tmp_path / "a", quiet=True)
    with ThreadPoolExecutor(2) as ex:
        b = paper.run_figures([3], scale="tiny", out=tmp_path / "b", quiet=True, executor=ex)
    assert a == b
    assert paper._EXECUTOR is None      # the executor is used for that call only


def test_dear_variants_are_shorter_at_paper_scale():
    elastic = [v for v in paper.FIGURES[4][2] if v.changes.get("restitution") == 1.0][0]
    s = paper.scene_for(4, elastic, "paper")
    assert s.box == 1000.0 and s.restitution == 1.0 and s.t_end == 1e4
    q = paper.scene_for(4, elastic, "quick")
    assert q.t_end == 2000.0 and q.box < 1000.0


def test_reuse_loads_saved_ensembles_instead_of_running(tmp_path, monkeypatch):
    first = paper.run_figures([3, 6], scale="tiny", out=tmp_path, quiet=True)
    assert not any(isinstance(v, str) for v in first.values()), first
    saved = sorted(p.name for p in (tmp_path / "data").glob("*.npz"))
    assert "fig_3.npz" in saved and "fig_6_Lambda___0.npz" in saved

    import sim.run

    def no_runs(*a, **k):
        raise AssertionError("reuse ran a simulation")
    monkeypatch.setattr(sim.run, "run_ensemble", no_runs)
    again = paper.run_figures([3, 6], scale="tiny", out=tmp_path, quiet=True, reuse=True)
    assert again == first
    # without reuse it runs (and here fails: the figure is reported FAILED, not skipped)
    fresh = paper.run_figures([3], scale="tiny", out=tmp_path / "x", quiet=True)
    assert isinstance(fresh[3], str) and "reuse ran a simulation" in fresh[3]


def test_reuse_ignores_a_file_of_another_scene(tmp_path, monkeypatch):
    paper.run_figures([3], scale="tiny", out=tmp_path, quiet=True)
    import sim.run
    from sim.run import read_result, write_result, load_ensemble
    path = tmp_path / "data" / "fig_3.npz"
    ens = load_ensemble(path)
    ens.scene = ens.scene.replace(t_end=ens.scene.t_end * 2)       # another scene hash
    write_result(ens, path)
    assert read_result(path)[1]["scene_hash"] != \
        paper.scene_for(3, paper.variants(3, "tiny")[0], "tiny").hash()
    calls = []
    real = sim.run.run_ensemble
    monkeypatch.setattr(sim.run, "run_ensemble", lambda *a, **k: calls.append(1) or real(*a, **k))
    paper.run_figures([3], scale="tiny", out=tmp_path, quiet=True, reuse=True)
    assert calls == [1]
