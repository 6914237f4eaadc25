"""Paper Fig. 4: N(t), collisions per particle per unit distance, and N R."""
from __future__ import annotations

import math

import numpy as np

from ..figure import (PERIODIC_FRACTION, PERIODIC_MARK_NOTE, Figure, FigureData, Variant,
                      clean_end, ensemble_t_periodic, fmt, mark_periodic, not_clean,
                      periodic_text)

# the row of the late N R: its window is the decade before the front passes
# PERIODIC_FRACTION box (the row's key, unchanged since 0.1)
LATE_NR = ("late N R (mean ± sd over the decade before the front passes "
           f"{PERIODIC_FRACTION} box, or the run's last)")
from ..style import COLORS, T_LABEL, axes_for, log_axes, shade_periodic, tex


class CollisionsFigure(Figure):
    number = 4
    paper_number = 4
    name = "fig4_collisions"
    title = "N(t) and N R"
    claim = "N(t) constant only for r = 1; for r < 1 N R tends to an r-independent constant"
    scene = "fig_4"
    variants = (
        Variant("r = 0.1", {"restitution": 0.1}, key="r=0.1"),
        Variant("r = 0.5", {"restitution": 0.5}, key="r=0.5"),
        Variant("r = 1.0", {"restitution": 1.0}, {"t_end": 2000.0}, {"t_end": 1e4}, key="r=1"),
    )

    def compute(self, ctx):
        arrays, numbers, curves, tps = {}, {}, [], []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t = ens.t
            n, nr = ens.mean("collisions_per_distance"), ens.mean("N_times_R")
            tp = ensemble_t_periodic(ens)
            tps.append(tp)                     # every run: its artefacts are shaded too
            curves.append({"label": v.label, "key": v.key, "t_periodic": tp})
            arrays.update({f"t_{v.key}": t, f"N_{v.key}": n, f"NR_{v.key}": nr})
            # every row rests on this run's own clean window only: the decade that ends
            # at its last sample before the front passes PERIODIC_FRACTION box
            hi = clean_end(t, tp)
            late = ((t >= hi / 10) & (t <= hi) & np.isfinite(nr) & np.isfinite(n)
                    if hi is not None else np.zeros(t.shape, bool))
            early = (t <= 10) & (t < tp) & np.isfinite(n)
            if late.any():
                win = f"[{t[late][0]:.3g}, {t[late][-1]:.3g}]"
                numbers[f"{v.label}: {LATE_NR}"] = \
                    f"{fmt(np.mean(nr[late]), np.std(nr[late]))} on {win}"
                numbers[f"{v.label}: N early (t <= 10) / N late"] = (
                    f"{fmt(np.mean(n[early]) / np.mean(n[late]))} (late on {win})"
                    if early.any() else not_clean(tp))
            else:
                numbers[f"{v.label}: {LATE_NR}"] = not_clean(tp)
                numbers[f"{v.label}: N early (t <= 10) / N late"] = not_clean(tp)
        tp = min(tps) if tps else math.inf
        numbers["periodic"] = periodic_text(tp)
        info = {"curves": curves, "t_periodic": tp,
                "csv_comment": "N(t) collisions/particle/distance; N R"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        fig, (ax, ax2) = axes_for(ax, 2, 1, figsize=(5, 6))
        A = data.arrays
        for i, c in enumerate(data.info["curves"]):
            k = c["key"]
            t = A[f"t_{k}"]
            ax.plot(t, A[f"N_{k}"], "o-", ms=2.5, lw=1, color=COLORS[i], label=tex(c["label"]))
            ax2.plot(t, A[f"NR_{k}"], "o-", ms=2.5, lw=1, color=COLORS[i],
                     label=tex(c["label"]))
            for a, y in ((ax, A[f"N_{k}"]), (ax2, A[f"NR_{k}"])):
                mark_periodic(a, t, y, c["t_periodic"], COLORS[i])
        for a in (ax, ax2):
            log_axes(a, "xy")
            shade_periodic(a, data.info["t_periodic"], label=a is ax2)
        ax.set_ylabel("$N(t)$: collisions per particle\nper diameter of front travel")
        ax.legend(fontsize=7, frameon=False, loc="best")
        ax2.set_xlabel(T_LABEL)
        ax2.set_ylabel(r"$N\,R$ (paper: inset)")
        ax.text(0.99, 0.02, PERIODIC_MARK_NOTE, transform=ax.transAxes,
                ha="right", va="bottom", fontsize=6, color="darkorange")
        return fig


FIGURE = CollisionsFigure()
