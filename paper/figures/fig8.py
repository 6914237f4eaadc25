"""Paper Fig. 8 (hopping out of the plane): R(t) with kappa = 0.2 for several v0, against
t^(1/3) and the late t^0.18."""
from __future__ import annotations

import numpy as np

from .. import fits
from ..figure import (Figure, FigureData, Variant, clean_end, ensemble_t_periodic,
                      not_clean, periodic_text)
from ..style import (COLORS, GUIDE_COLOR, T_LABEL, axes_for, guide, loglog,
                     shade_periodic, tex)


class HoppingFigure(Figure):
    number = 8
    paper_number = 8
    name = "fig8_hopping"
    title = "hopping kappa = 0.2"
    claim = "hopping kappa = 0.2: late crossover to R ~ t^0.18 for several v0"
    scene = "fig_8"
    variants = (
        Variant("no hopping, v0 = 1", {"effects": {}}, key="no-hopping_v0=1"),
        # delta is absolute, so v0 enters through delta / v0. Not at paper scale: with
        # the paper's schedule little is removed, so every test scans the whole moving
        # blast and the run is too dear (cost: docs/effects.md, "The paper's schedule
        # at the paper's size")
        Variant("kappa = 0.2, v0 = 1", {"v0": 1.0}, scales=("quick", "tiny"),
                key="paper-tests_kappa=0.2_v0=1"),
        Variant("kappa = 0.2, v0 = 3", {"v0": 3.0}, scales=("paper",),
                key="paper-tests_kappa=0.2_v0=3"),
        Variant("kappa = 0.2, v0 = 10", {"v0": 10.0}, key="paper-tests_kappa=0.2_v0=10"),
        Variant("kappa = 0.2, v0 = 100", {"v0": 100.0}, key="paper-tests_kappa=0.2_v0=100"),
        # the same model with another test schedule: each particle after each of its own
        # collisions (O(1) per collision) instead of all moving particles every 100
        # collisions, to show that the late exponent depends on the schedule (measured:
        # docs/paper.md, Fig. 8)
        Variant("kappa = 0.2, v0 = 10, per-particle tests",
                {"v0": 10.0, "effects": {"hopping": {"scope": "particle", "every": 1}}},
                scales=("paper",), key="particle-tests_kappa=0.2_v0=10"),
    )

    def compute(self, ctx):
        arrays, numbers, curves, tps = {}, {}, [], []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t, R, e = ens.t, ens.mean("radius"), ens.stderr("radius")
            tp = ensemble_t_periodic(ens)
            tps.append(tp)
            curves.append({"label": v.label, "key": v.key,
                           "hopping": "hopping" in scene.effects})
            arrays.update({f"t_{v.key}": t, f"R_{v.key}": R, f"R_err_{v.key}": e})
            end = clean_end(t, tp)          # rows rest on this run's clean window only
            if end is None:
                numbers[f"{v.label}: every row"] = not_clean(tp)
                continue
            lo, hi = fits.late_window(end)
            numbers[f"{v.label}: late exponent on [{lo:.3g}, {hi:.3g}] (paper 0.18 with "
                    "hopping)"] = fits.exponent_text(t, R, e, (lo, hi))
            if hi / 10 > t[0]:
                numbers[f"{v.label}: exponent over the last decade [{hi / 10:.3g}, "
                        f"{hi:.3g}]"] = fits.exponent_text(t, R, e, (hi / 10, hi))
            if "removed" in scene.observables:
                removed = ens.mean("removed")
                j = int(np.flatnonzero(t <= hi)[-1])
                numbers[f"{v.label}: particles removed by t = {t[j]:.3g} (mean over "
                        "seeds)"] = f"{removed[j]:.0f}"
                arrays[f"removed_{v.key}"] = removed
        tp = min(tps)
        numbers["periodic"] = periodic_text(tp)
        info = {"curves": curves, "t_periodic": tp, "csv_comment": "R(t) with hopping"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        fig, (ax,) = axes_for(ax, 1, 1, figsize=(5, 4))
        A = data.arrays
        cs = data.info["curves"]
        for i, c in enumerate(cs):
            k = c["key"]
            ax.errorbar(A[f"t_{k}"], A[f"R_{k}"], yerr=A[f"R_err_{k}"], fmt="o-", ms=2.5,
                        lw=1, color=COLORS[i], label=tex(c["label"]), elinewidth=0.6)
        ref = next((c for c in cs if not c["hopping"]), cs[0])
        t, R = A[f"t_{ref['key']}"], A[f"R_{ref['key']}"]
        k = len(t) // 4
        guide(ax, t, R[k] * 1.3, t[k], 1 / 3, r"$t^{1/3}$", color=GUIDE_COLOR["1/3"], ls="-")
        k = 3 * len(t) // 4
        guide(ax, t[len(t) // 3:], R[k] * 0.8, t[k], 0.18, r"$t^{0.18}$",
              color=GUIDE_COLOR["0.18"], ls="--")
        loglog(ax, T_LABEL, r"$R$ (diameters)")
        shade_periodic(ax, data.info["t_periodic"])
        return fig


FIGURE = HoppingFigure()
