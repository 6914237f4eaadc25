"""Paper Fig. 2: radial momentum against time for several delta and the elastic case."""
from __future__ import annotations

import math

import numpy as np

from .. import fits
from ..figure import (PERIODIC_FRACTION, PERIODIC_MARK_NOTE, Figure, FigureData, Variant,
                      clean_end, ensemble_t_periodic, fmt, mark_periodic, not_clean,
                      periodic_text)
from ..style import (COLORS, GUIDE_COLOR, T_LABEL, axes_for, guide, log_axes,
                     shade_periodic, tex)


class RadialMomentumFigure(Figure):
    number = 2
    paper_number = 2
    name = "fig2_radial_momentum"
    title = "radial momentum vs t"
    claim = "elastic: P ~ sqrt(t); inelastic r = 0.10: P tends to a constant as delta -> 0"
    scene = "fig_2"
    variants = (
        # shorter t_end at paper scale where the full 1e6 t_c would cost too much (the
        # gas behind the front stays elastic below delta and keeps colliding); the
        # measured costs: docs/paper.md, the table of departures
        Variant("delta = 1e-2", {"delta": 1e-2}, {}, {"t_end": 3e5}, key="r=0.1_delta=1e-2"),
        Variant("delta = 1e-4", {"delta": 1e-4}, key="r=0.1_delta=1e-4"),
        Variant("delta = 1e-6", {"delta": 1e-6}, {"t_end": 2000.0}, {"t_end": 1e5},
                key="r=0.1_delta=1e-6"),
        Variant("r = 1 (elastic)", {"restitution": 1.0}, {"t_end": 2000.0}, {"t_end": 1e4},
                key="r=1"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t = ens.t
            p, e = ens.mean("radial_momentum"), ens.stderr("radial_momentum")
            share = ens.mean("delta_share")
            tp = ensemble_t_periodic(ens)
            # every row uses this run's own clean window: the samples before its front
            # passes PERIODIC_FRACTION box. Beyond it the radial momentum is not the shock's: with the
            # minimum image, particles past half the box count with r_hat reversed, so
            # the whole run's P turns negative (docs/paper.md, Fig. 2).
            hi = clean_end(t, tp)
            elastic = scene.restitution == 1.0
            curves.append({"label": v.label, "key": v.key, "elastic": elastic,
                           "t_periodic": tp})
            arrays.update({f"t_{v.key}": t, f"P_{v.key}": p, f"P_err_{v.key}": e,
                           f"delta_share_{v.key}": share})
            if hi is None:
                numbers[f"{v.label}: every row"] = not_clean(tp)
                continue
            cut = "t_end" if hi == t[-1] else f"t = {hi:.3g}, the last sample before the " \
                f"front passes {PERIODIC_FRACTION} box"
            if elastic:
                lo = max(t[0], hi / 30)
                numbers[f"{v.label}: exponent of P(t) on [{lo:.3g}, {hi:.3g}] (paper "
                        "1/2)"] = fits.exponent_text(t, p, e, (lo, hi))
                continue
            late = (t >= hi / 10) & (t <= hi)
            clean = t <= hi
            numbers[f"{v.label}: late plateau of P (mean ± sd on [{t[late][0]:.3g}, "
                    f"{hi:.3g}], m v0)"] = fmt(np.nanmean(p[late]), np.nanstd(p[late]))
            numbers[f"{v.label}: P/P(max) at {cut}"] = fmt(p[clean][-1] /
                                                            np.nanmax(p[clean]))
            # a plateau has slope 0; the momentum argument turns a slope s into the
            # radius exponent (1 + s)/3
            if hi / t[0] > 30:
                numbers[f"{v.label}: log-slope of P(t) on [{hi / 100:.3g}, {hi:.3g}] "
                        "(plateau: 0)"] = fits.exponent_text(t, p, e, (hi / 100, hi))
            numbers[f"{v.label}: delta-rule share at {cut}"] = fmt(share[clean][-1])
        # the delta -> 0 trend on one window that every inelastic run covers before its
        # periodic images: equal slopes mean the residual growth is not the delta rule's
        inel = [c for c in curves if not c["elastic"]]
        ends = [clean_end(arrays[f"t_{c['key']}"], c["t_periodic"]) for c in inel]
        if inel and all(h is not None for h in ends):
            hi = min(ends)
            lo = hi / 100
            if lo >= min(arrays[f"t_{c['key']}"][0] for c in inel):
                for c in inel:
                    k = c["key"]
                    numbers[f"{c['label']}: log-slope of P(t) on the common window "
                            f"[{lo:.3g}, {hi:.3g}]"] = fits.exponent_text(
                        arrays[f"t_{k}"], arrays[f"P_{k}"], arrays[f"P_err_{k}"], (lo, hi))
        tp = min((c["t_periodic"] for c in curves), default=math.inf)   # every run
        numbers["periodic"] = periodic_text(tp)
        info = {"curves": curves, "t_periodic": tp,
                "csv_comment": "radial momentum (m v0) vs t (t_c)"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        fig, (ax, ax2) = axes_for(ax, 2, 1, figsize=(5, 6.5), sharex=True,
                                  gridspec_kw={"height_ratios": [2.2, 1]})
        A = data.arrays
        for i, c in enumerate(data.info["curves"]):
            k = c["key"]
            t, p, e, share = A[f"t_{k}"], A[f"P_{k}"], A[f"P_err_{k}"], A[f"delta_share_{k}"]
            ok = p > 0
            ax.errorbar(t[ok], p[ok], yerr=e[ok], fmt="o-", ms=2.5, lw=1, color=COLORS[i],
                        label=tex(c["label"]), capsize=0, elinewidth=0.6)
            mark_periodic(ax, t, p, c["t_periodic"], COLORS[i])
            ax2.plot(t, share, "o-", ms=2.5, lw=1, color=COLORS[i], label=tex(c["label"]))
            if c["elastic"]:
                kk = len(t) // 2
                guide(ax, t, p[kk], t[kk], 0.5, r"$\sqrt{t}$", color=GUIDE_COLOR["1/2"])
        log_axes(ax, "xy")
        ax.set_ylabel(r"radial momentum $P$ ($m\,v_0$)")
        ax.legend(fontsize=7, frameon=False)
        log_axes(ax2, "x")
        ax2.set_xlabel(T_LABEL)
        ax2.set_ylabel(r"$\delta$-rule share of collisions")
        tp = data.info["t_periodic"]
        for a in (ax, ax2):
            shade_periodic(a, tp, label=a is ax)
        ax.text(0.99, 0.07, PERIODIC_MARK_NOTE, transform=ax.transAxes,
                ha="right", va="bottom", fontsize=6, color="darkorange")
        return fig


FIGURE = RadialMomentumFigure()
