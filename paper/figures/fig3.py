"""Paper Fig. 3: R(t) against BCK fitted at early times and against t^(1/3)."""
from __future__ import annotations

import numpy as np

from shockbase.errors import InputError

from .. import fits
from ..figure import (PERIODIC_FRACTION, Figure, FigureData, Variant, clean_end,
                      ensemble_t_periodic, fmt, not_clean, periodic_text)
from ..style import (COLORS, GUIDE_COLOR, REFERENCE_COLOR, T_LABEL, axes_for, guide,
                     loglog, shade_periodic)


class RadiusBCKFigure(Figure):
    number = 3
    paper_number = 3
    name = "fig3_radius_bck"
    title = "R(t) vs BCK and t^(1/3)"
    claim = ("BCK fitted at early times (R0 = 10.30 ± 0.21, t0 = 35.79 ± 2.35) captures "
             "only short times; late R ~ t^(1/3)")
    scene = "fig_3"
    variants = (Variant("r = 0.1", key="r=0.1"),)

    def compute(self, ctx):
        (v, scene), = self.scenes(ctx.scale)
        ens = self.ensemble(ctx, v, scene)
        t, R, e = ens.t, ens.mean("radius"), ens.stderr("radius")
        tp = ensemble_t_periodic(ens)
        hi = clean_end(t, tp)              # rows rest on the clean window only
        if hi is None:
            raise InputError(f"figure 3: {not_clean(tp)}; use a larger box")
        t_fit = min(100.0 if ctx.scale != "tiny" else 30.0, hi)
        bck_c, n_drop_bck = fits.fit(t, R, e, ("bck",), (t[0], t_fit))
        bck = bck_c[0]
        tt = np.geomspace(t[0], t[-1], 200)
        lo, hi = fits.late_window(hi)
        late_c, n_drop_late = fits.fit(t, R, e, ("power",), (lo, hi))
        late = late_c[0]
        tl = np.geomspace(lo, hi, 50)
        a, ae = late.value("alpha"), late.stderr("alpha")
        j = int(np.flatnonzero(t <= hi)[-1])
        bck_late = bck.eval_R(np.array([t[j]]))[0]
        arrays = {"t": t, "R_mean": R, "R_stderr": e, "R_bck_fit": bck.eval_R(t),
                  "bck_t": tt, "bck_R": bck.eval_R(tt), "late_t": tl,
                  "late_R": late.eval_R(tl)}
        numbers = {
            "BCK R0 (paper 10.30 ± 0.21)": fmt(bck.value("R0"), bck.stderr("R0")),
            "BCK t0 (paper 35.79 ± 2.35)": fmt(bck.value("t0"), bck.stderr("t0")),
            f"late exponent alpha, power fit on [{lo:.3g}, {hi:.3g}] (paper 1/3)": fmt(a, ae),
            (f"R measured / BCK extrapolation at t = {t[j]:.3g} (the last sample before "
             f"the front passes {PERIODIC_FRACTION} box, or t_end)"): fmt(R[j] / bck_late),
            "points fitted (left out for zero standard error)":
                f"BCK {bck.ndata} ({n_drop_bck}), late power law {late.ndata} ({n_drop_late})",
            "chi2 per degree of freedom (samples are correlated in time)":
                f"BCK {bck.redchi:.3g}, late power law {late.redchi:.3g}",
            "periodic": periodic_text(tp),
        }
        info = {"t_fit": t_fit, "t_periodic": tp, "alpha": a,
                "csv_comment": f"BCK fit on t <= {t_fit}: R0 = {bck.value('R0'):.4g}, "
                               f"t0 = {bck.value('t0'):.4g}"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def csv_columns(self, data):
        return {k: data.arrays[k] for k in ("t", "R_mean", "R_stderr", "R_bck_fit")}

    def draw(self, data, ax=None):
        fig, (ax,) = axes_for(ax, 1, 1, figsize=(5, 4))
        A, info = data.arrays, data.info
        t, R = A["t"], A["R_mean"]
        ax.errorbar(t, R, yerr=A["R_stderr"], fmt="o", ms=3, color=REFERENCE_COLOR, elinewidth=0.6,
                    label="simulation")
        ax.plot(A["bck_t"], A["bck_R"], "-", color=COLORS[0],
                label=rf"BCK fitted for $t \leq {info['t_fit']:g}$")
        k = np.searchsorted(t, t[-1] / 10)
        guide(ax, t, R[k], t[k], 1 / 3, r"$t^{1/3}$", color=GUIDE_COLOR["1/3"])
        ax.plot(A["late_t"], A["late_R"], "-", color=COLORS[2], lw=2, alpha=0.7,
                label=rf"power fit, $\alpha$ = {info['alpha']:.3f}")
        ax.axvspan(t[0], info["t_fit"], color="0.92", lw=0, zorder=0)
        loglog(ax, T_LABEL, r"$R$ (diameters)", loc="upper left")
        shade_periodic(ax, info["t_periodic"])
        return fig


FIGURE = RadiusBCKFigure()
