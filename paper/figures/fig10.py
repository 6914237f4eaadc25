"""Beyond the paper: where the radial momentum's growth comes from in 2D. The exact
budget (observable momentum_budget) splits P(t) - P(0) into free flights and collisions,
each in the core (r < 0.8 r_front) and in the shell; plus the core's kinetic energy and
E_core R^2 (constant for an adiabatic core pushing the shell). Same ensembles as
figure 9."""
from __future__ import annotations

import numpy as np

from sim.observables import BUDGET_FIELDS

from ..figure import Figure, FigureData, fmt
from ..style import COLORS, T_LABEL, axes_for, log_axes, tex
from . import _late
from .fig9 import FIGURE as FIG9

TERMS = _late.BUDGET_TERMS
LABELS = {"flight_core": "free flights, core", "flight_shell": "free flights, shell",
          "collision_core": "collisions, core", "collision_shell": "collisions, shell",
          "flight_open": "flights under way", "removed": "removed"}


class Budget2DFigure(Figure):
    number = 10
    paper_number = None
    name = "fig10_budget_2d"
    title = "beyond the paper: the radial-momentum budget in 2D"
    claim = ("(not in the paper) P is conserved once the rim has formed; here: exactly what "
             "makes P grow - free flights or collisions, in the hot core or in the shell")
    scene = FIG9.scene
    variants = FIG9.variants
    paper = FIG9.paper
    paper_scene = FIG9.paper_scene
    bundled = FIG9.bundled
    DRAWN = "step_delta=1e-4_box=3500"         # the variant the panels show

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t = ens.t
            t_end = _late.all_runs_clean_end(ens)
            B = ens.stack("momentum_budget")                 # (runs, t, fields)
            mean = {f: B[:, :, i].mean(axis=0) for i, f in enumerate(BUDGET_FIELDS)}
            k = v.key
            for f in BUDGET_FIELDS:
                arrays[f"{f}_{k}"] = mean[f]
            arrays[f"t_{k}"] = t
            ec = ens.stack("energy_core")
            R = ens.stack("radius")
            arrays[f"energy_core_{k}"] = ec.mean(axis=0)
            arrays[f"energy_core_R2_{k}"] = (ec * R ** 2).mean(axis=0)
            arrays[f"energy_{k}"] = ens.mean("energy")
            curves.append({"label": v.label, "key": k, "t_clean": t_end})
            lab = f"{v.label} (L = {scene.box:g}, {len(ens.runs)} runs)"
            lo, hi = t_end / 100.0, t_end
            i0 = int(np.searchsorted(t, lo))
            i1 = int(np.searchsorted(t, hi, side="right")) - 1
            if i1 > i0:
                fields = TERMS + ("flight_open", "removed")
                shares = []
                for f, s in zip(fields, _late.budget_shares(B, i0, i1, fields).T):
                    se = s.std(ddof=1) / np.sqrt(len(s)) if len(s) > 1 else np.nan
                    shares.append(f"{LABELS[f]} {fmt(100 * s.mean(), 100 * se, 2)} %")
                numbers[f"{lab}: growth of P on [{t[i0]:.2g}, {t[i1]:.2g}] t_c "
                        f"(P {fmt(mean['P'][i0])} -> {fmt(mean['P'][i1])}), shares"] = \
                    "; ".join(shares)
                ecr = ec * R ** 2
                ok = np.all(ecr[:, i0:i1 + 1] > 0)
                if ok:
                    x = np.log(t[i0:i1 + 1])
                    xc = x - x.mean()
                    sl = (np.log(ecr[:, i0:i1 + 1]) @ xc) / (xc @ xc)
                    se = sl.std(ddof=1) / np.sqrt(len(sl)) if len(sl) > 1 else np.nan
                    frac = (ec[:, i1] / ens.stack("energy")[:, i1]).mean()
                    numbers[f"{lab}: log-slope of E_core R^2 on the same window (adiabatic "
                            "core: 0), core's share of the kinetic energy at its end"] = \
                        f"{fmt(sl.mean(), se)}; {100 * frac:.3g} %"
        info = {"curves": curves, "drawn": self.DRAWN,
                "csv_comment": "radial-momentum budget (mass * v0), means over the runs; "
                               "core: r < 0.8 r_front"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, info = data.arrays, data.info
        k = info["drawn"] if f"t_{info['drawn']}" in A else info["curves"][0]["key"]
        label = next(c["label"] for c in info["curves"] if c["key"] == k)
        t = A[f"t_{k}"]
        ax1, ax2, ax3 = axes
        ax1.plot(t, A[f"P_{k}"] - A[f"P0_{k}"], "k-", lw=2, label=r"$P - P_0$")
        for i, f in enumerate(TERMS):
            ax1.plot(t, A[f"{f}_{k}"], "-", color=COLORS[i], lw=1.2, label=LABELS[f])
        log_axes(ax1, "xy")
        ax1.set_ylim(bottom=1e-3)
        ax1.set_xlabel(T_LABEL)
        ax1.set_ylabel(r"accumulated terms of $P_r$ ($m\,v_0$)")
        ax1.legend(fontsize=6, frameon=False)
        ax1.set_title(f"{tex(label)}: what $P(t) - P(0)$ is made of", fontsize=8)
        P = A[f"P_{k}"]
        tm = np.sqrt(t[1:] * t[:-1])
        dP = np.diff(P)
        for i, f in enumerate(TERMS):
            with np.errstate(invalid="ignore", divide="ignore"):
                ax2.plot(tm, np.diff(A[f"{f}_{k}"]) / dP, "-", color=COLORS[i], lw=1.2,
                         label=LABELS[f])
        log_axes(ax2, "x")
        ax2.set_ylim(-0.1, 1.1)
        ax2.set_xlabel(T_LABEL)
        ax2.set_ylabel("share of dP between samples")
        t_clean = next(c["t_clean"] for c in info["curves"] if c["key"] == k)
        ax2.axvline(t_clean, color="orange", lw=0.8, label="end of the clean window")
        ax2.legend(fontsize=6, frameon=False)
        for i, c in enumerate(info["curves"]):
            kk = c["key"]
            ax3.plot(A[f"t_{kk}"], A[f"energy_core_R2_{kk}"], "-", color=COLORS[i], lw=1.2,
                     label=tex(c["label"]))
        log_axes(ax3, "xy")
        ax3.set_xlabel(T_LABEL)
        ax3.set_ylabel(r"$E_{core}\,R^2$ ($m\,v_0^2$ diameters$^2$)")
        ax3.set_title("adiabatic core: constant", fontsize=8)
        ax3.legend(fontsize=6, frameon=False)
        return fig


FIGURE = Budget2DFigure()
