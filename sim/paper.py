"""The paper's figures (Pathak, Jabeen, Ray, Rajesh) from simulations, and the main job.

``main_job(out)`` runs every figure at the quick scale (small boxes, short times, scenes
``data/scenes/fig_*.toml``) plus the BCK-vs-power comparison on the bundled SYNTHETIC
datasets, and writes ``OUT/report.md`` and ``OUT/figures/`` (PNG + PDF + CSV per figure).
``shock paper --scale paper`` maps each quick scene to the paper's parameters
(``paper_scene``: L = 1000, phi = 0.2, r = 0.1, delta = 1e-4, v0 = 1, t to 1e6 t_c, 8 seeds).

Times in t_c = 1/(v0 n^(1/d)), lengths in particle diameters. Plots: ``sim.figures``.
"""
from __future__ import annotations

import io
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .scene import Scene

SCENE_DIR = Path(__file__).resolve().parents[1] / "data" / "scenes"
PERIODIC_FRACTION = 0.4     # R_front > 0.4 box: the disturbance nears its periodic images
SCALES = ("quick", "paper", "tiny")

PAPER = {"box": 1000.0, "phi": 0.2, "restitution": 0.1, "delta": 1e-4, "v0": 1.0,
         "t_end": 1e6, "seeds": tuple(range(1, 9)), "n_samples": 61}


@dataclass
class Variant:
    label: str
    changes: dict = field(default_factory=dict)        # every scale
    quick: dict = field(default_factory=dict)          # quick/tiny scale only
    paper: dict = field(default_factory=dict)          # paper scale only
    scales: tuple = SCALES                             # the scales that run this variant


def _ambient_paper(lam_inv: int) -> Variant:
    """Paper-scale ambient variant Lambda = 1/lam_inv, run to t = 5 Lambda^(-3/2) (the
    crossover falls near 1.5 Lambda^(-3/2)), about 8 samples per decade."""
    lam = 1.0 / lam_inv
    t_end = float(f"{5.0 * lam ** -1.5:.3g}")
    return Variant(f"Lambda = 1/{lam_inv}", {"effects": {"ambient": {"lam": lam}}},
                   paper={"t_end": t_end, "n_samples": int(8 * math.log10(t_end)) + 1,
                          "seeds": (1, 2, 3, 4)},
                   scales=("paper",))


_PAPER_LAMBDAS = (100, 200, 400, 800, 1600, 3200)


# figure number -> (name, title, variants); figure 5 has no simulation
FIGURES = {
    1: ("snapshots", "moving/stationary particles", [Variant("r = 0.1")]),
    2: ("radial_momentum", "radial momentum vs t", [
        # delta = 1e-2 to 1e6 t_c at paper scale costs > 24 CPU-min per realisation (the
        # gas behind the front stays elastic below delta and keeps colliding); to 3e5:
        # 80 s. delta = 1e-6 to 1e5: 100 s (1.6e8 collisions, 77 % under the delta rule)
        Variant("delta = 1e-2", {"delta": 1e-2}, {}, {"t_end": 3e5}),
        Variant("delta = 1e-4", {"delta": 1e-4}),
        Variant("delta = 1e-6", {"delta": 1e-6}, {"t_end": 2000.0}, {"t_end": 1e5}),
        Variant("r = 1 (elastic)", {"restitution": 1.0}, {"t_end": 2000.0}, {"t_end": 1e4}),
    ]),
    3: ("radius_bck", "R(t) vs BCK and t^(1/3)", [Variant("r = 0.1")]),
    4: ("collisions", "N(t) and N R", [
        Variant("r = 0.1", {"restitution": 0.1}),
        Variant("r = 0.5", {"restitution": 0.5}),
        Variant("r = 1.0", {"restitution": 1.0}, {"t_end": 2000.0}, {"t_end": 1e4}),
    ]),
    5: ("bundled", "SYNTHETIC experiment-like data", []),
    6: ("ambient", "ambient temperature", [
        # the Lambda = 0 reference (ambient effect named, bit-identical to the plain scene)
        # defines the crossover time t_x: R_Lambda(t_x) = 0.8 R_0(t_x)
        Variant("Lambda = 0", {"effects": {"ambient": {"lam": 0.0}}},
                paper={"t_end": 9.05e5, "n_samples": 48, "seeds": (1, 2, 3, 4)}),
        Variant("Lambda = 0.02", {"effects": {"ambient": {"lam": 0.02}}},
                scales=("quick", "tiny")),
        Variant("Lambda = 0.05", {"effects": {"ambient": {"lam": 0.05}}},
                scales=("quick", "tiny")),
        Variant("Lambda = 0.1", {"effects": {"ambient": {"lam": 0.1}}},
                scales=("quick", "tiny")),
        *[_ambient_paper(k) for k in _PAPER_LAMBDAS],
    ]),
    8: ("ambient_snapshots", "ambient snapshots, Lambda = 1/800", [
        Variant("Lambda = 1/800", paper={"seeds": (1,), "t_end": 2e5, "n_samples": 43,
                                         "snapshot_times": (1e3, 1e4, 4e4, 2e5)})]),
    7: ("hopping", "hopping kappa = 0.2", [
        Variant("no hopping, v0 = 1", {"effects": {}}),
        # delta is absolute, so v0 enters through delta / v0. At paper scale v0 = 1 with
        # the paper's schedule was stopped after 8 CPU-min per realisation unfinished:
        # little is removed, so every test scans ~1e5 moving particles (docs/effects.md)
        Variant("kappa = 0.2, v0 = 1", {"v0": 1.0}, scales=("quick", "tiny")),
        Variant("kappa = 0.2, v0 = 3", {"v0": 3.0}, scales=("paper",)),
        Variant("kappa = 0.2, v0 = 10", {"v0": 10.0}),
        Variant("kappa = 0.2, v0 = 100", {"v0": 100.0}),
        # the same model with another test schedule: each particle after each of its own
        # collisions (O(1) per collision) instead of all moving particles every 100
        # collisions; it removes fewer particles and the exponent stays near 0.25
        Variant("kappa = 0.2, v0 = 10, per-particle tests",
                {"v0": 10.0, "effects": {"hopping": {"scope": "particle", "every": 1}}},
                scales=("paper",)),
    ]),
}


# ---- scenes ------------------------------------------------------------------------
def quick_scene(n: int) -> Scene:
    return Scene.load(SCENE_DIR / f"fig_{n}.toml")


def paper_scene(scene: Scene) -> Scene:
    """The paper-scale version of a quick scene: L = 1000, phi = 0.2, r = 0.1,
    delta = 1e-4, v0 = 1, t to 1e6 t_c, 8 seeds (effects kept; variants applied after)."""
    ch = dict(PAPER)
    if scene.snapshot_times:
        ch["snapshot_times"] = (1e3, 1e4, 1e5, 1e6)
    if "ambient" in scene.effects:
        ch["n_samples"] = 31
    return scene.replace(**ch)


def tiny_scene(scene: Scene) -> Scene:
    """A seconds-long version for tests: box <= 60, t_end <= 300, 2 seeds."""
    box = min(scene.box, 60.0)
    t_end = min(scene.t_end, 300.0)
    snaps = tuple(t for t in scene.snapshot_times if t <= t_end) or (t_end,)
    s = scene.replace(box=box, t_end=t_end, seeds=scene.seeds[:2], n_samples=13,
                      snapshot_times=snaps if scene.snapshot_times else ())
    return s


def scene_for(n: int, variant: Variant, scale: str) -> Scene:
    base = quick_scene(n)
    if scale == "paper":
        base = paper_scene(base)
    elif scale == "tiny":
        base = tiny_scene(base)
    ch = dict(variant.changes)
    if scale == "paper":
        # elastic and tiny-delta runs are far dearer per t_c: shorter at paper scale
        ch.update(variant.paper)
    else:
        q = dict(variant.quick)
        if scale == "tiny" and "t_end" in q:
            q["t_end"] = min(q["t_end"], base.t_end)
        ch.update(q)
    if "effects" in ch:
        eff = {}
        if ch["effects"]:
            eff = {k: {**base.effects.get(k, {}), **v} for k, v in base.effects.items()}
            for k, v in ch["effects"].items():
                eff[k] = {**eff.get(k, {}), **v}
        ch["effects"] = eff
    s = base.replace(**ch)
    return s.replace(name=f"{base.name}_{_slug(variant.label)}")


def variants(n: int, scale: str) -> list:
    """The variants of figure `n` that run at `scale`."""
    return [v for v in FIGURES[n][2] if scale in v.scales]


def _slug(s):
    return "".join(c if c.isalnum() else "_" for c in s).strip("_")


# ---- helpers -----------------------------------------------------------------------
_EXECUTOR = None      # set by run_figures: a concurrent.futures-style executor or None
_REUSE = False        # set by run_figures: load saved ensembles whose scene hash matches
_COST = {}            # per figure: one-core simulation seconds, ensembles loaded / run


def _run(scene, path, workers=2):
    """The ensemble of `scene`, written to `path` (.npz + .json). With reuse on, a
    complete file at `path` holding the same scene (same hash) is loaded instead."""
    from .run import load_ensemble, read_result, run_ensemble, write_result
    path = Path(path).with_suffix(".npz")
    if _REUSE and path.exists():
        _, meta = read_result(path)
        if meta.get("scene_hash") == scene.hash() and meta.get("status") == "complete":
            ens = load_ensemble(path)
            _count_cost(ens, "loaded")
            return ens
    ens = run_ensemble(scene, executor=_EXECUTOR, max_workers=workers)
    write_result(ens, path)
    _count_cost(ens, "run")
    return ens


def _count_cost(ens, how):
    _COST["one_core_s"] = _COST.get("one_core_s", 0.0) + sum(
        float(r.meta.get("wall_time_s", 0.0)) for r in ens.runs)
    _COST[how] = _COST.get(how, 0) + 1


def t_periodic(ens) -> float:
    """First sample time at which the ensemble-mean front radius exceeds 0.4 box (inf if
    never; from 'radius' when 'radius_front' was not recorded)."""
    name = "radius_front" if "radius_front" in ens.scene.observables else "radius"
    r = ens.mean(name)
    hit = np.flatnonzero(r > PERIODIC_FRACTION * ens.scene.box)
    return float(ens.t[hit[0]]) if hit.size else math.inf


def _write_csv(path, columns: dict, comment=""):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    n = max(len(np.atleast_1d(v)) for v in columns.values())
    cols = []
    for k in names:
        v = np.asarray(columns[k], float).ravel()
        cols.append(np.concatenate([v, np.full(n - len(v), np.nan)]))
    head = (comment + "\n" if comment else "") + ",".join(names)
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=head, comments="# ",
               fmt="%.8g")
    return path


def _write_snapshots_csv(path, snaps, flag, comment):
    """One row per particle per snapshot: t, x, y and a 0/1 column `flag`; snaps is a
    list of (t, positions, flags)."""
    cols = {"t": np.concatenate([np.full(len(x), t) for t, x, _ in snaps]),
            "x": np.concatenate([x[:, 0] for _, x, _ in snaps]),
            "y": np.concatenate([x[:, 1] for _, x, _ in snaps]),
            flag: np.concatenate([f.astype(float) for _, _, f in snaps])}
    return _write_csv(path, cols, comment)


def _fmt(v, e=None, p=3):
    if v is None or not np.isfinite(v):
        return "n/a"
    if e is None or not np.isfinite(e):
        return f"{v:.{p}g}"
    return f"{v:.{p}g} ± {e:.2g}"


def _late_window(t, tp, t_end):
    hi = min(tp, t_end) if np.isfinite(tp) else t_end
    return hi / 30.0, hi


def _fit(t, R, err, models, window):
    import fitting
    ok = np.isfinite(R) & (R > 0)
    t, R = t[ok], R[ok]
    sig = None
    if err is not None:
        err = np.asarray(err)[ok]
        sig = np.where(np.isfinite(err), err, 0.0)
        sig = np.maximum(sig, 0.01 * R)
    return fitting.compare_models(t, R, sig, models=models, window=window, d=2)


# ---- figures -----------------------------------------------------------------------
def figure_1(scale, figdir, data_dir):
    from . import figures
    ens = _run(scene_for(1, variants(1, scale)[0], scale), data_dir / "fig_1")
    run0 = ens.runs[0]
    box = ens.scene.box
    rf = dict(zip(run0.t, run0.series["radius_front"]))
    snaps = [(t, x, mv) for (t, x, mv, ty) in run0.snapshots]
    ratio = [rf.get(t, np.nan) / box for (t, _, _) in snaps]
    fig = figures.fig_snapshots(snaps, box, ratio)
    figures.save(fig, figdir / "fig1_snapshots")
    _write_snapshots_csv(figdir / "fig1_snapshots.csv", snaps, "moving",
                         f"snapshots of seed {ens.scene.seeds[0]}, box {box}; moving 1 = red")
    near = [f"{t:g}" for (t, _, _), q in zip(snaps, ratio) if q > PERIODIC_FRACTION]
    moving = [int(mv.sum()) for _, _, mv in snaps]
    return {"snapshot times": ", ".join(f"{t:g}" for t, _, _ in snaps),
            "moving particles": ", ".join(map(str, moving)),
            "R_front/box at snapshots": ", ".join(f"{q:.2f}" for q in ratio),
            "periodic": (f"front > {PERIODIC_FRACTION} box at t = {', '.join(near)}"
                         if near else "no")}


def figure_2(scale, figdir, data_dir):
    from . import figures
    curves, cols, nums, periodic, inelastic = [], {}, {}, [], []
    for v in variants(2, scale):
        ens = _run(scene_for(2, v, scale), data_dir / f"fig_2_{_slug(v.label)}")
        t = ens.t
        p, e = ens.mean("radial_momentum"), ens.stderr("radial_momentum")
        share = ens.mean("delta_share")
        tp = t_periodic(ens)
        hi = min(tp, t[-1])       # the end of the run, or its periodic images if earlier
        periodic.append(tp)
        inelastic.append(v.changes.get("restitution", 0.1) < 1)
        curves.append((v.label, t, p, e, share))
        s = _slug(v.label)
        cols.update({f"t_{s}": t, f"P_{s}": p, f"P_err_{s}": e, f"delta_share_{s}": share})
        late = (t >= t[-1] / 10) & (t < tp)
        if not late.any():
            late = t >= t[-1] / 10
        if not inelastic[-1]:
            fit = _fit(t, p, e, ("power",), (max(t[0], hi / 30), hi))[0]
            nums[f"{v.label}: exponent of P(t) before periodic images (paper 1/2)"] = _fmt(
                fit.value("alpha"), fit.stderr("alpha"))
        else:
            nums[f"{v.label}: late plateau of P (mean over last decade, m v0)"] = _fmt(
                np.nanmean(p[late]), np.nanstd(p[late]))
            nums[f"{v.label}: P(t_end)/P(max)"] = _fmt(p[-1] / np.nanmax(p))
            # a plateau has slope 0; the momentum argument turns a slope s into the
            # radius exponent (1 + s)/3
            if hi / t[0] > 30:
                fit = _fit(t, p, e, ("power",), (hi / 100, hi))[0]
                nums[f"{v.label}: log-slope of P(t) on [{hi / 100:.3g}, {hi:.3g}] "
                     "(plateau: 0)"] = _fmt(fit.value("alpha"), fit.stderr("alpha"))
            nums[f"{v.label}: delta-rule share at t_end"] = _fmt(share[-1])
    # the delta -> 0 trend on one window that every inelastic run covers before its
    # periodic images: equal slopes mean the residual growth is not the delta rule's
    inel = [(c, tp) for c, tp, ok in zip(curves, periodic, inelastic) if ok]
    if inel:
        hi = min(min(tp, c[1][-1]) for c, tp in inel)
        lo = hi / 100
        if lo >= min(c[1][0] for c, _ in inel):
            for (label, t, p, e, _), _ in inel:
                fit = _fit(t, p, e, ("power",), (lo, hi))[0]
                nums[f"{label}: log-slope of P(t) on the common window [{lo:.3g}, {hi:.3g}]"] = \
                    _fmt(fit.value("alpha"), fit.stderr("alpha"))
    tp = min((tp for _, tp in inel), default=math.inf)
    fig = figures.fig_radial_momentum(curves, tp, periodic)
    figures.save(fig, figdir / "fig2_radial_momentum")
    _write_csv(figdir / "fig2_radial_momentum.csv", cols, "radial momentum (m v0) vs t (t_c)")
    nums["periodic"] = _periodic_text(tp)
    return nums


def _periodic_text(tp):
    return "no" if not np.isfinite(tp) else f"front > {PERIODIC_FRACTION} box from t = {tp:.3g}"


def figure_3(scale, figdir, data_dir):
    from . import figures
    ens = _run(scene_for(3, variants(3, scale)[0], scale), data_dir / "fig_3")
    t, R, e = ens.t, ens.mean("radius"), ens.stderr("radius")
    tp = t_periodic(ens)
    t_fit = 100.0 if scale != "tiny" else 30.0
    bck = _fit(t, R, e, ("bck",), (t[0], t_fit))[0]
    tt = np.geomspace(t[0], t[-1], 200)
    lo, hi = _late_window(t, tp, t[-1])
    late = _fit(t, R, e, ("power",), (lo, hi))[0]
    tl = np.geomspace(lo, hi, 50)
    a, ae = late.value("alpha"), late.stderr("alpha")
    fig = figures.fig_radius_bck(t, R, e, tt, bck.eval_R(tt), t_fit,
                                 (tl, late.eval_R(tl), f"power fit, alpha = {a:.3f}"), tp)
    figures.save(fig, figdir / "fig3_radius_bck")
    _write_csv(figdir / "fig3_radius_bck.csv",
               {"t": t, "R_mean": R, "R_stderr": e, "R_bck_fit": bck.eval_R(t)},
               f"BCK fit on t <= {t_fit}: R0 = {bck.value('R0'):.4g}, t0 = {bck.value('t0'):.4g}")
    bck_late = bck.eval_R(np.array([t[-1]]))[0]
    return {"BCK R0 (paper 10.30 ± 0.21)": _fmt(bck.value("R0"), bck.stderr("R0")),
            "BCK t0 (paper 35.79 ± 2.35)": _fmt(bck.value("t0"), bck.stderr("t0")),
            f"late exponent alpha, power fit on [{lo:.3g}, {hi:.3g}] (paper 1/3)":
                _fmt(a, ae),
            "R(t_end) measured / BCK extrapolation": _fmt(R[-1] / bck_late),
            "periodic": _periodic_text(tp)}


def figure_4(scale, figdir, data_dir):
    from . import figures
    curves, cols, nums, tps = [], {}, {}, []
    for v in variants(4, scale):
        ens = _run(scene_for(4, v, scale), data_dir / f"fig_4_{_slug(v.label)}")
        t = ens.t
        n, nr = ens.mean("collisions_per_distance"), ens.mean("N_times_R")
        tp = t_periodic(ens)
        r = v.changes["restitution"]
        if r < 1:
            tps.append(tp)
        curves.append((v.label, t, n, nr))
        s = _slug(v.label)
        cols.update({f"t_{s}": t, f"N_{s}": n, f"NR_{s}": nr})
        late = (t >= t[-1] / 10) & (t < tp) & np.isfinite(nr)
        if not late.any():
            late = (t >= t[-1] / 10) & np.isfinite(nr)
        nums[f"{v.label}: late N R (mean ± sd, last decade before periodic)"] = _fmt(
            np.nanmean(nr[late]), np.nanstd(nr[late]))
        early = (t <= 10) & np.isfinite(n)
        nums[f"{v.label}: N early (t<=10) / N late"] = _fmt(
            np.nanmean(n[early]) / np.nanmean(n[late]))
    tp = min(tps) if tps else math.inf
    fig = figures.fig_collisions(curves, tp)
    figures.save(fig, figdir / "fig4_collisions")
    _write_csv(figdir / "fig4_collisions.csv", cols, "N(t) collisions/particle/distance; N R")
    nums["periodic"] = _periodic_text(tp)
    return nums


def figure_5(scale, figdir, data_dir, quiet=True):
    import fitting
    from . import figures
    curves, cols, nums = [], {}, {}
    for path in fitting.bundled_datasets():
        for c in fitting.load_curves(path):
            label = c.name or path.stem
            if c.synthetic and "synthetic" not in label.lower():
                label = "SYNTHETIC " + label
            curves.append((label, c.t, c.R, c.sigma))
            s = _slug(label)
            cols.update({f"t_{s}": c.t, f"R_{s}": c.R})
            if c.sigma is not None:
                cols[f"sigma_{s}"] = c.sigma
    curves.sort(key=lambda c: float("".join(ch for ch in c[0].split("_")[-1] if ch.isdigit())
                                    or 0))
    fig = figures.fig_bundled(curves)
    figures.save(fig, figdir / "fig5_bundled_synthetic")
    _write_csv(figdir / "fig5_bundled_synthetic.csv", cols,
               "SYNTHETIC experiment-like curves (not experimental data)")
    summ = fitting.compare_bundled(figdir.parent / "fit", quiet=True)
    for sm in summ:
        nums[f"{sm.get('label')}: best model by AIC"] = str(sm.get("best"))
    label, t, R, s = curves[-1]
    late = _fit(t, R, s, ("power",), (t[len(t) // 3], t[-1]))[0]
    nums[f"{label}: late power exponent (paper 0.18)"] = _fmt(late.value("alpha"),
                                                           late.stderr("alpha"))
    nums["comparison outputs"] = str(figdir.parent / "fit")
    return nums


CROSSOVER_RATIO = 0.8    # t_x: first time R_Lambda < 0.8 R_0


def figure_6(scale, figdir, data_dir):
    """R_I(t) for several Lambda beside the Lambda = 0 reference; the crossover time t_x
    (R_Lambda / R_0 < 0.8) per seed, the slope of ln t_x against ln Lambda (paper -3/2),
    the exponent a that best collapses R t^(-1/3) against t Lambda^a (paper 3/2), and
    the joint fit of the scaling form."""
    import fitting
    from . import figures
    curves, cols, nums, runs = [], {}, {}, {}
    tp = math.inf
    for v in variants(6, scale):
        sc = scene_for(6, v, scale)
        ens = _run(sc, data_dir / f"fig_6_{_slug(v.label)}")
        lam = sc.effects["ambient"]["lam"]
        t = ens.t
        R = ens.mean("radius_I")
        hit = np.flatnonzero(R > PERIODIC_FRACTION * sc.box)
        if hit.size:
            tp = min(tp, t[hit[0]])
        curves.append((lam, t, R))
        runs[lam] = ens.stack("radius_I")
        s = _slug(v.label)
        cols.update({f"t_{s}": t, f"R_I_{s}": R, f"R_I_err_{s}": ens.stderr("radius_I")})
    ref = [c for c in curves if c[0] == 0]
    hot = [c for c in curves if c[0] > 0]
    lams, txs, txe = [], [], []
    if ref:
        _, t0, R0 = ref[0]
        for lam, t, R in hot:
            per_seed = np.array([fitting.crossover_time(t, r, t0, R0, CROSSOVER_RATIO,
                                                        t_min=3.0) for r in runs[lam]])
            good = per_seed[np.isfinite(per_seed)]
            tx = float(np.exp(np.mean(np.log(good)))) if good.size else np.nan
            err = (tx * np.std(np.log(good), ddof=1) / np.sqrt(good.size)
                   if good.size > 1 else np.nan)
            lams.append(lam); txs.append(tx); txe.append(err)
            nums[f"Lambda = {lam:.4g}: crossover t_x (R_I < {CROSSOVER_RATIO} R_0), "
                 f"t_x Lambda^1.5"] = (f"{_fmt(tx, err)} ({good.size}/{per_seed.size} seeds), "
                                       f"{_fmt(tx * lam ** 1.5)}")
        b, be = fitting.crossover_exponent(lams, txs, txe if np.all(np.isfinite(txe))
                                           else None)
        nums["slope of ln t_x vs ln Lambda (paper -3/2)"] = _fmt(b, be)
        cols.update({"crossover_Lambda": lams, "crossover_t_x": txs, "crossover_t_x_err": txe})
    crossover = (np.array(lams), np.array(txs), np.array(txe)) if lams else None
    coll = None
    if len(hot) >= 2:
        late = [(lam, t[t >= 3.0], R[t >= 3.0]) for lam, t, R in hot]
        a, sp = fitting.best_collapse_exponent(late)
        nums["collapse exponent a minimising the spread of ln(R t^-1/3) at common "
             "t Lambda^a (paper 3/2)"] = f"{a:.3f} (spread {sp:.3g}; at a = 1.5: " \
            f"{fitting.collapse_spread(1.5, late):.3g}; no rescaling, a = 0: " \
            f"{fitting.collapse_spread(0.0, late):.3g})"
        try:
            cl = fitting.collapse_curves([(t, R, None, lam) for lam, t, R in hot],
                                         window=(3.0, max(c[1][-1] for c in hot)))
            xs = [t * lam ** 1.5 for lam, t, R in hot]
            xx = np.geomspace(min(x.min() for x in xs), max(x.max() for x in xs), 100)
            coll = (xx, cl.f(xx))
            p = cl.fit.params
            nums["collapse fit f(x) = A[1+(x/xc)^s]^((beta-1/3)/s): beta, xc"] = (
                f"beta = {_fmt(*p['beta'])}, xc = {_fmt(*p['xc'])}, "
                f"redchi = {cl.fit.redchi:.3g}")
        except Exception as exc:  # noqa: BLE001 - a failed joint fit is reported, not fatal
            nums["collapse fit"] = f"failed: {exc}"
    fig = figures.fig_ambient(curves, coll, tp, crossover)
    figures.save(fig, figdir / "fig6_ambient")
    _write_csv(figdir / "fig6_ambient.csv", cols,
               "I-cloud radius (observable radius_I, mean and stderr over seeds); crossover "
               f"t_x: first time R_I < {CROSSOVER_RATIO} R_I(Lambda = 0)")
    nums["periodic"] = _periodic_text(tp)
    return nums


def figure_8(scale, figdir, data_dir):
    """Paper Fig. snapshots: I (red) and E (green) particles at Lambda = 1/800; the rim
    grows, then blurs once its speed falls to the thermal speed Lambda v0."""
    from . import figures
    sc = scene_for(8, variants(8, scale)[0], scale)
    ens = _run(sc, data_dir / "fig_8")
    run0 = ens.runs[0]
    box = sc.box
    lam = sc.effects["ambient"]["lam"]
    ri = dict(zip(run0.t, run0.series["radius_I"]))
    snaps = [(t, x, ty == 1) for (t, x, mv, ty) in run0.snapshots]
    ratio = [ri.get(t, np.nan) / box for (t, _, _) in snaps]
    fig = figures.fig_snapshots(snaps, box, ratio)
    figures.save(fig, figdir / "fig8_ambient_snapshots")
    _write_snapshots_csv(figdir / "fig8_ambient_snapshots.csv", snaps, "type_I",
                         f"snapshots of seed {sc.seeds[0]}, box {box}, Lambda {lam:g}; type_I 1 = red")
    t_x = lam ** -1.5
    return {"Lambda": f"{lam:g} (crossover expected near t ~ Lambda^-3/2 = {t_x:.3g} t_c)",
            "snapshot times": ", ".join(f"{t:g}" for t, _, _ in snaps),
            "I particles": ", ".join(str(int(i.sum())) for _, _, i in snaps),
            "R_I/box at snapshots": ", ".join(f"{q:.2f}" for q in ratio)}


def figure_7(scale, figdir, data_dir):
    from . import figures
    curves, cols, nums, tps = [], {}, {}, []
    for v in variants(7, scale):
        ens = _run(scene_for(7, v, scale), data_dir / f"fig_7_{_slug(v.label)}")
        t, R, e = ens.t, ens.mean("radius"), ens.stderr("radius")
        tp = t_periodic(ens)
        tps.append(tp)
        curves.append((v.label, t, R, e))
        s = _slug(v.label)
        cols.update({f"t_{s}": t, f"R_{s}": R, f"R_err_{s}": e})
        lo, hi = _late_window(t, tp, t[-1])
        fit = _fit(t, R, e, ("power",), (lo, hi))[0]
        nums[f"{v.label}: late exponent on [{lo:.3g}, {hi:.3g}] (paper 0.18 with hopping)"] = \
            _fmt(fit.value("alpha"), fit.stderr("alpha"))
        if hi / 10 > t[0]:
            last = _fit(t, R, e, ("power",), (hi / 10, hi))[0]
            nums[f"{v.label}: exponent over the last decade [{hi / 10:.3g}, {hi:.3g}]"] = \
                _fmt(last.value("alpha"), last.stderr("alpha"))
        if "removed" in ens.scene.observables:
            removed = ens.mean("removed")
            nums[f"{v.label}: particles removed by t = {t[-1]:.3g} (mean over seeds)"] = \
                f"{removed[-1]:.0f}"
            cols[f"removed_{s}"] = removed
    tp = min(tps)
    fig = figures.fig_hopping(curves, tp)
    figures.save(fig, figdir / "fig7_hopping")
    _write_csv(figdir / "fig7_hopping.csv", cols, "R(t) with hopping")
    nums["periodic"] = _periodic_text(tp)
    return nums


_FUNCS = {1: figure_1, 2: figure_2, 3: figure_3, 4: figure_4, 5: figure_5, 6: figure_6,
          7: figure_7, 8: figure_8}

CLAIMS = {
    1: "moving particles cluster at the rim of an empty disk (r = 0.10)",
    2: "elastic: P ~ sqrt(t); inelastic r = 0.10: P tends to a constant as delta -> 0",
    3: "BCK fitted at early times (R0 = 10.30 ± 0.21, t0 = 35.79 ± 2.35) captures only "
       "short times; late R ~ t^(1/3)",
    4: "N(t) constant only for r = 1; for r < 1 N R tends to an r-independent constant",
    5: "experiment (here SYNTHETIC stand-ins): t^(1/3) regimes, late t^0.18 for 16 mm",
    6: "ambient Lambda: crossover at t ~ Lambda^(-3/2); collapse R = t^(1/3) f(t Lambda^1.5)",
    7: "hopping kappa = 0.2: late crossover to R ~ t^0.18 for several v0",
    8: "Lambda = 1/800: the sharp rim of I particles grows, then blurs as its speed falls "
       "to the thermal speed, until the empty region vanishes",
}


def run_figures(figures=None, scale="quick", out="results/paper", quiet=False,
                stream=None, executor=None, reuse=False) -> dict:
    """Make the figures (numbers in `figures`, default all) at `scale` into OUT/figures,
    write OUT/report.md; returns {n: numbers dict or error string}. Every ensemble is
    saved in OUT/data (npz + json). `executor` (any concurrent.futures-style executor,
    e.g. a Dask client's) runs the realisations; default: local processes. reuse=True
    loads a saved ensemble instead of running it when its scene hash matches and it is
    complete: redraws figures and report from saved data, or resumes a long run of
    figures after the last finished ensemble."""
    global _EXECUTOR, _REUSE
    _EXECUTOR, _REUSE = executor, bool(reuse)
    try:
        return _run_figures(figures, scale, out, quiet, stream)
    finally:
        _EXECUTOR, _REUSE = None, False


def _run_figures(figures, scale, out, quiet, stream):
    if scale not in SCALES:
        raise ValueError(f"scale must be one of {SCALES}, got {scale!r}")
    stream = stream or sys.stdout
    out = Path(out)
    figdir = out / "figures"
    data_dir = out / "data"
    figdir.mkdir(parents=True, exist_ok=True)
    figures = sorted(set(figures or FIGURES))
    results, walls, costs = {}, {}, {}
    t_all = time.perf_counter()
    for n in figures:
        if n not in _FUNCS:
            raise ValueError(f"no figure {n}; figures are {sorted(FIGURES)}")
        _COST.clear()
        t0 = time.perf_counter()
        try:
            results[n] = _FUNCS[n](scale, figdir, data_dir)
        except Exception as exc:  # noqa: BLE001 - one failed figure does not stop the rest
            results[n] = f"FAILED: {type(exc).__name__}: {exc}"
        walls[n] = time.perf_counter() - t0
        costs[n] = dict(_COST)
        if not quiet:
            st = "failed" if isinstance(results[n], str) else "done"
            print(f"[paper] figure {n} ({FIGURES[n][1]}, {scale}): {st} in {walls[n]:.1f} s",
                  file=stream, flush=True)
    total = time.perf_counter() - t_all
    write_report(out / "report.md", results, walls, scale, total, costs)
    return results


def write_report(path, results, walls, scale, total, costs=None):
    buf = io.StringIO()
    w = buf.write
    w(f"# Paper figures from simulation ({scale} scale)\n\n")
    if scale == "paper":
        w("Scale: **paper** (L = 1000, phi = 0.2, r = 0.1, delta = 1e-4, v0 = 1, t to 1e6 t_c, "
          "8 seeds; variants as listed).\n\n")
    else:
        w(f"Scale: **{scale}** — small boxes and short times (scenes data/scenes/fig_*.toml), "
          "2–4 seeds; NOT the paper's L = 1000, t = 1e6, 8 seeds (run `shock paper --scale "
          "paper` for that). Times in t_c, lengths in diameters. Figures where the front "
          f"exceeds {PERIODIC_FRACTION} box are shaded and marked 'disturbance nears its "
          "periodic images'.\n\n")
    w(f"Total wall time: {total:.1f} s.\n\n")
    for n in sorted(results):
        name, title, variants = FIGURES[n]
        w(f"## Figure {n}: {title}\n\n")
        c = (costs or {}).get(n, {})
        cost = ""
        if c.get("one_core_s"):
            cost = f"; simulation {c['one_core_s']:.0f} one-core s"
            if c.get("loaded"):
                cost += (f" ({c['loaded']} of {c['loaded'] + c.get('run', 0)} ensembles "
                         "loaded from saved data, their cost as recorded when they ran)")
        w(f"Files: figures/fig{n}_{name if n != 5 else 'bundled_synthetic'}.png/.pdf/.csv; "
          f"wall {walls[n]:.1f} s{cost}; scale {scale}.\n\n")
        w(f"Paper: {CLAIMS[n]}.\n\n")
        r = results[n]
        if isinstance(r, str):
            w(f"**{r}**\n\n")
            continue
        w("| quantity | measured |\n|---|---|\n")
        for k, v in r.items():
            w(f"| {k} | {v} |\n")
        w("\n")
    Path(path).write_text(buf.getvalue())
    return path


def main_job(out="results/demo", quiet=False) -> int:
    """The README's main job: all paper figures at the quick scale (including the
    BCK-vs-power comparison on the bundled SYNTHETIC datasets, figure 5)."""
    t0 = time.perf_counter()
    if not quiet:
        print(f"[paper] quick-scale figures 1-{max(FIGURES)} (small boxes, short times; see report)",
              flush=True)
    res = run_figures(None, "quick", out, quiet)
    failed = [n for n, r in res.items() if isinstance(r, str)]
    if not quiet:
        print(f"[paper] total {time.perf_counter() - t0:.1f} s"
              + (f"; FAILED figures: {failed}" if failed else ""))
        print(f"[paper] report: {Path(out) / 'report.md'}")
        print(f"[paper] figures: {Path(out) / 'figures'} (PNG, PDF, CSV); "
              f"fits of bundled data: {Path(out) / 'fit'}")
    return 1 if failed else 0


def register(sub) -> None:
    p = sub.add_parser("paper", help="the paper's figures from simulations",
                       description="Make the paper's figures (PNG, PDF, CSV) and report.md. "
                       "--scale quick: small boxes, minutes; --scale paper: L = 1000, t to "
                       "1e6 t_c, 8 seeds (very long).")
    p.add_argument("--scale", choices=("quick", "paper"), default="quick")
    p.add_argument("--figure", type=int, nargs="+", action="extend", default=None,
                   choices=sorted(FIGURES), help="figure number(s); default all")
    p.add_argument("-o", "--out", default="results/paper", help="output folder")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.add_argument("--executor", default=None,
                   help="local (default) or dask://HOST:PORT (needs the dask extra)")
    p.add_argument("--reuse", action="store_true",
                   help="load ensembles saved in OUT/data for the same scene (hash) instead "
                   "of running them: redraw from saved data, or resume after a stop")
    p.set_defaults(func=_paper)


def _paper(args) -> int:
    from .cli import make_executor
    ex, _ = make_executor(args.executor, None)
    res = run_figures(args.figure, args.scale, args.out, args.quiet, executor=ex,
                      reuse=args.reuse)
    if not args.quiet:
        print(f"[paper] report: {Path(args.out) / 'report.md'}")
    return 1 if any(isinstance(r, str) for r in res.values()) else 0
