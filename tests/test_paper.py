"""The paper figures pipeline (sim.paper): tiny runs of a few figures and the paper-scale
scene mapping (paper scale is never run in tests)."""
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
    amb = paper.scene_for(6, paper.FIGURES[6][2][0], "paper")
    assert amb.effects["ambient"]["lam"] == 0.02 and amb.box == 1000.0


def test_quick_scenes_are_small():
    for n in (1, 2, 3, 4, 6, 7):
        s = paper.quick_scene(n)
        assert s.box <= 300 and s.t_end <= 2e4 and 2 <= len(s.seeds) <= 4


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
