"""Paper Fig. 7 (ambient temperature): R_I(t) for several Lambda beside the Lambda = 0
reference, the crossover time t_x ~ Lambda^(-3/2) and the collapse
R = t^(1/3) f(t Lambda^(3/2))."""
from __future__ import annotations

import math

import numpy as np

import fitting

from ..figure import (Figure, FigureData, Variant, fmt, periodic_text,
                      t_periodic)
from ..style import (COLORS, GUIDE_COLOR, REFERENCE_COLOR, T_LABEL, axes_for, guide,
                     loglog, shade_periodic)

CROSSOVER_RATIO = 0.8    # t_x: first time R_Lambda < 0.8 R_0
PAPER_LAMBDAS = (100, 200, 400, 800, 1600, 3200)


def _ambient_paper(lam_inv: int) -> Variant:
    """Paper-scale ambient variant Lambda = 1/lam_inv, run to t = 5 Lambda^(-3/2) (the
    crossover falls near 1.5 Lambda^(-3/2)), about 8 samples per decade."""
    lam = 1.0 / lam_inv
    t_end = float(f"{5.0 * lam ** -1.5:.3g}")
    return Variant(f"Lambda = 1/{lam_inv}", {"effects": {"ambient": {"lam": lam}}},
                   paper={"t_end": t_end, "n_samples": int(8 * math.log10(t_end)) + 1,
                          "seeds": (1, 2, 3, 4)},
                   scales=("paper",), key=f"lambda=1over{lam_inv}")


class AmbientFigure(Figure):
    number = 7
    paper_number = 7
    name = "fig7_ambient"
    title = "ambient temperature"
    claim = "ambient Lambda: crossover at t ~ Lambda^(-3/2); collapse R = t^(1/3) f(t Lambda^1.5)"
    scene = "fig_7"
    paper = {"n_samples": 31}
    variants = (
        # the Lambda = 0 reference (ambient effect named, bit-identical to the plain scene)
        # defines the crossover time t_x: R_Lambda(t_x) = 0.8 R_0(t_x)
        Variant("Lambda = 0", {"effects": {"ambient": {"lam": 0.0}}},
                paper={"t_end": 9.05e5, "n_samples": 48, "seeds": (1, 2, 3, 4)},
                key="lambda=0"),
        Variant("Lambda = 0.02", {"effects": {"ambient": {"lam": 0.02}}},
                scales=("quick", "tiny"), key="lambda=0.02"),
        Variant("Lambda = 0.05", {"effects": {"ambient": {"lam": 0.05}}},
                scales=("quick", "tiny"), key="lambda=0.05"),
        Variant("Lambda = 0.1", {"effects": {"ambient": {"lam": 0.1}}},
                scales=("quick", "tiny"), key="lambda=0.1"),
        *[_ambient_paper(k) for k in PAPER_LAMBDAS],
    )

    def compute(self, ctx):
        arrays, numbers, curves, runs = {}, {}, [], {}
        tp = math.inf
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            lam = scene.effects["ambient"]["lam"]
            t = ens.t
            R = ens.mean("radius_I")
            tp = min(tp, t_periodic(t, R, scene.box))
            curves.append({"label": v.label, "key": v.key, "lam": lam})
            runs[v.key] = ens.stack("radius_I")
            arrays.update({f"t_{v.key}": t, f"R_I_{v.key}": R,
                           f"R_I_err_{v.key}": ens.stderr("radius_I")})
        # rows rest on the clean window only: the samples before the first run's I cloud
        # passes 0.4 box (the figure's shading starts there)
        clean = {}
        for c in curves:
            keep = arrays[f"t_{c['key']}"] < tp
            for name in ("t", "R_I"):
                clean[f"{name}_{c['key']}"] = arrays[f"{name}_{c['key']}"][keep]
            runs[c["key"]] = runs[c["key"]][:, keep]
        ref = [c for c in curves if c["lam"] == 0]
        hot = [c for c in curves if c["lam"] > 0]
        lams, txs, txe = [], [], []
        if ref:
            t0 = clean[f"t_{ref[0]['key']}"]
            R0 = clean[f"R_I_{ref[0]['key']}"]
            for c in hot:
                t = clean[f"t_{c['key']}"]
                per_seed = np.array([fitting.crossover_time(t, r, t0, R0, CROSSOVER_RATIO,
                                                            t_min=3.0) for r in runs[c["key"]]])
                good = per_seed[np.isfinite(per_seed)]
                tx = float(np.exp(np.mean(np.log(good)))) if good.size else np.nan
                err = (tx * np.std(np.log(good), ddof=1) / np.sqrt(good.size)
                       if good.size > 1 else np.nan)
                lam = c["lam"]
                lams.append(lam); txs.append(tx); txe.append(err)
                numbers[f"Lambda = {lam:.4g}: crossover t_x (R_I < {CROSSOVER_RATIO} R_0), "
                        f"t_x Lambda^1.5"] = (
                    f"{fmt(tx, err)} ({good.size}/{per_seed.size} seeds), "
                    f"{fmt(tx * lam ** 1.5)}" if good.size else
                    f"n/a: not reached by t = {t[-1]:.3g}, the end of the clean window "
                    f"(0/{per_seed.size} seeds)")
            b, be = fitting.crossover_exponent(lams, txs, txe if np.all(np.isfinite(txe))
                                               else None)
            numbers["slope of ln t_x vs ln Lambda (paper -3/2)"] = fmt(b, be)
            arrays.update({"crossover_Lambda": np.array(lams), "crossover_t_x": np.array(txs),
                           "crossover_t_x_err": np.array(txe)})
        collapse = False
        if len(hot) >= 2:
            late = []
            for c in hot:
                t, R = clean[f"t_{c['key']}"], clean[f"R_I_{c['key']}"]
                late.append((c["lam"], t[t >= 3.0], R[t >= 3.0]))
            a, sp = fitting.best_collapse_exponent(late)
            numbers["collapse exponent a minimising the spread of ln(R t^-1/3) at common "
                    "t Lambda^a (paper 3/2)"] = (
                f"{a:.3f} (spread {sp:.3g}; at a = 1.5: "
                f"{fitting.collapse_spread(1.5, late):.3g}; no rescaling, a = 0: "
                f"{fitting.collapse_spread(0.0, late):.3g})")
            try:
                cl = fitting.collapse_curves([(t, R, None, lam) for lam, t, R in late],
                                             window=(3.0, max(x[1][-1] for x in late)))
            except fitting.FitError as exc:
                numbers["collapse fit f(x) = A[1+(x/xc)^s]^((beta-1/3)/s)"] = \
                    f"the joint fit failed: {exc}"
            else:
                xs = [t * lam ** 1.5 for lam, t, R in late]
                xx = np.geomspace(min(x.min() for x in xs), max(x.max() for x in xs), 100)
                arrays.update({"collapse_x": xx, "collapse_f": cl.f(xx)})
                collapse = True
                p = cl.fit.params
                numbers["collapse fit f(x) = A[1+(x/xc)^s]^((beta-1/3)/s): beta, xc"] = (
                    f"beta = {fmt(*p['beta'])}, xc = {fmt(*p['xc'])}, "
                    f"redchi = {cl.fit.redchi:.3g}")
        numbers["periodic"] = periodic_text(tp)
        info = {"curves": curves, "t_periodic": tp, "collapse": collapse,
                "crossover": bool(lams),
                "csv_comment": "I-cloud radius (observable radius_I, mean and stderr over "
                               f"seeds); crossover t_x: first time R_I < {CROSSOVER_RATIO} "
                               "R_I(Lambda = 0)"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        A, info = data.arrays, data.info
        ncol = 3 if info["crossover"] else 2
        fig, axes = axes_for(ax, 1, ncol, figsize=(4.5 * ncol, 4))
        ax1, ax2 = axes[0], axes[1]
        hot_i = 0
        for c in info["curves"]:
            k, lam = c["key"], c["lam"]
            t, R = A[f"t_{k}"], A[f"R_I_{k}"]
            if lam > 0:
                col = COLORS[hot_i % len(COLORS)]
                hot_i += 1
                ax2.plot(t * lam ** 1.5, R * t ** (-1 / 3), "o-", ms=2.5, lw=1, color=col,
                         label=rf"$\Lambda$ = {lam:.4g}")
            else:
                col = REFERENCE_COLOR
            ax1.plot(t, R, "o-", ms=2.5, lw=1, color=col, label=rf"$\Lambda$ = {lam:.4g}")
        c0 = info["curves"][0]
        t0, R0 = A[f"t_{c0['key']}"], A[f"R_I_{c0['key']}"]
        k = len(t0) // 3
        guide(ax1, t0, R0[k], t0[k], 1 / 3, r"$t^{1/3}$", color=GUIDE_COLOR["1/3"], ls="-")
        loglog(ax1, T_LABEL, "$R_I$, radius of the I cloud (diameters)")
        shade_periodic(ax1, info["t_periodic"])
        if info["collapse"]:
            ax2.plot(A["collapse_x"], A["collapse_f"], "k-", lw=1, label="fitted $f(x)$")
        loglog(ax2, r"$t\,\Lambda^{3/2}$", r"$R_I\,t^{-1/3}$")
        ax2.set_title(r"collapse $R = t^{1/3} f(t\,\Lambda^{3/2})$", fontsize=8)
        if info["crossover"]:
            ax3 = axes[2]
            lam, tx, err = A["crossover_Lambda"], A["crossover_t_x"], A["crossover_t_x_err"]
            ok = np.isfinite(tx)
            ax3.errorbar(lam[ok], tx[ok], yerr=np.where(np.isfinite(err[ok]), err[ok], 0),
                         fmt="o", ms=4, color=COLORS[0],
                         label=rf"$t_x$ ($R_I$ = {CROSSOVER_RATIO} $R_0$)")
            if ok.any():
                j = int(np.flatnonzero(ok)[ok.sum() // 2])
                ll = np.geomspace(lam[ok].min(), lam[ok].max(), 20)
                ax3.plot(ll, tx[j] * (ll / lam[j]) ** -1.5, "-", color=GUIDE_COLOR["-3/2"],
                         lw=1, label=r"$\Lambda^{-3/2}$")
            loglog(ax3, r"$\Lambda$", r"crossover time $t_x\,/\,t_c$")
        return fig


FIGURE = AmbientFigure()
