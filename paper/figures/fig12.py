"""Beyond the paper: 3D, the case that tells the mechanisms apart. A shell whose radial
momentum is conserved grows as t^(1/(d+1)) = t^(1/4); a shell pushed by an adiabatic
hot core as t^(2/(d+4)) = t^(2/7). Local exponents of R (mean, rms and front radius) and
of P per half decade, for delta = 1e-4, 1e-5, 1e-6 and viscoelastic spheres (L = 120 to
3e4 t_c) and delta = 1e-6 at L = 200 to 3.2e5 t_c, with the momentum budget's shares."""
from __future__ import annotations

import numpy as np

from ..figure import Figure, FigureData, Variant
from ..style import COLORS, T_LABEL, axes_for
from . import _late

MID = {"box": 120.0, "t_end": 3e4, "seeds": (1, 2), "n_samples": 37}
LEVEL = 1e4     # beta's trend is tested on windows from here on (where it stops falling)
C1_2D = 1.1     # 2D's decay rate of beta (figure 9's c1, docs/asymptotics.md), that test's yardstick
TREND_ROW = ("c1 = {c1}: {z_const:+.1f} sigma from a constant beta (chi2 {chi2_const:.3g}, "
             "{dof} dof), {z_ref:+.1f} sigma from 2D's rate")


def _trend_row(b):
    """The decay test (fitting.decay_test) of the local exponents `b` of P on the windows
    from LEVEL on, as a report row; None with fewer than three such positive ones."""
    late = b.t >= LEVEL
    row = _late.decay_row(_late.decay(b, late), TREND_ROW, c1_ref=C1_2D)
    if row is None:
        return None
    return (f"{row}; beta from {b.slope[late][0]:.4f} to {b.slope[late][-1]:.4f} over "
            f"{late.sum()} windows")


class Late3DFigure(Figure):
    number = 12
    paper_number = None
    paper_scene = False
    bundled = True
    name = "fig12_late_3d"
    title = "beyond the paper: inelastic spheres in 3D"
    claim = ("(not in the paper) momentum conservation: R ~ t^(1/4) in 3D; the pushed "
             "shell: t^(2/7); which one, and how it moves with delta")
    scene = "late_3d"
    variants = (
        Variant("delta = 1e-4", paper={**MID, "seeds": (1, 2, 3, 4)}, key="step_delta=1e-4"),
        Variant("delta = 1e-5", {"delta": 1e-5}, paper=MID, key="step_delta=1e-5"),
        Variant("delta = 1e-6", {"delta": 1e-6}, quick={"t_end": 1e3, "n_samples": 25},
                paper=MID, key="step_delta=1e-6"),
        # the same a decade further, in a box whose front stays below 0.4 L to t_end:
        # run to 1e5 t_c (8 samples a decade), then continued on the same grid
        # (sim.runner); sizes, fronts and costs: docs/asymptotics.md, "3D" and "Cost"
        Variant("delta = 1e-6, L = 200", {"delta": 1e-6}, scales=("paper",),
                paper={"box": 200.0, "t_end": 10 ** 5.5, "seeds": (1, 2, 3), "n_samples": 45},
                key="step_delta=1e-6_box=200"),
        Variant("viscoelastic", _late.viscoelastic(1e-6),
                quick={"t_end": 1e3, "n_samples": 25}, paper=MID, key="visco_delta=1e-6"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t_end = _late.all_runs_clean_end(ens)
            k = v.key
            lab = (f"{v.label} (L = {scene.box:g}, {len(ens.runs)} runs, clean to "
                   f"{t_end:.2g} t_c)")
            for obs, pre in (("radius", "alpha"), ("radius_rms", "alpharms"),
                             ("radius_front", "alphaf"), ("radial_momentum", "beta")):
                sl = _late.exponents(ens, obs, 10.0, t_end)
                arrays.update(_late.pack(f"{pre}_{k}", sl))
                name = {"alpha": "alpha of the mean R", "alpharms": "alpha of R_rms",
                        "alphaf": "alpha of R_front", "beta": "beta of P"}[pre]
                numbers[f"{lab}: {name} per half decade"] = _late.fmt_slopes(sl)
                if pre == "beta":
                    _late.report_floor(numbers, lab, ens, sl, 1e2)
                    row = _trend_row(sl)
                    if row is not None:
                        numbers[f"{lab}: 1/beta = c0 + c1 ln t on windows from "
                                f"{LEVEL:g} t_c (constant beta: c1 = 0; decaying as in "
                                f"2D: c1 = {C1_2D})"] = row
            t = ens.t
            i1 = int(np.searchsorted(t, t_end, side="right")) - 1      # last clean sample
            speed = _late.front_speed_over_delta(ens)
            if speed is not None:
                numbers[f"{lab}: the front's speed over delta at the clean window's end "
                        "(the delta rule's crossover begins near 9 in 3D, 3 in 2D)"] = \
                    f"{speed[i1]:.3g}"
            curves.append({"label": v.label, "key": k, "t_clean": t_end})
            B = ens.stack("momentum_budget")
            i0 = int(np.searchsorted(t, t_end / 30.0))
            if i1 > i0:
                shares = _late.budget_shares(B, i0, i1, _late.BUDGET_TERMS)
                parts = [f"{f.replace('_', ' ')} {100 * s:.0f} %"
                         for f, s in zip(_late.BUDGET_TERMS, shares.mean(axis=0))]
                numbers[f"{lab}: growth of P on [{t[i0]:.2g}, {t[i1]:.2g}], shares"] = \
                    "; ".join(parts)
        info = {"curves": curves, "csv_comment": "3D local exponents per half decade"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    csv_columns = _late.slope_columns

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, cs = data.arrays, data.info["curves"]
        guides = [(0.25, r"$1/4$: momentum conserved", "k"),
                  (2 / 7, r"$2/7$: pushed by the core", "C3")]
        _late.draw_slopes(axes[0], A, cs, "alpha", COLORS, guides,
                          r"$\alpha$ of the mean radius")
        _late.draw_slopes(axes[1], A, cs, "alphaf", COLORS, guides,
                          r"$\alpha$ of the front radius")
        _late.draw_slopes(axes[2], A, cs, "beta", COLORS, [(0.0, "P conserved", "k")],
                          r"$\beta = d\ln P/d\ln t$")
        for a in axes:
            a.set_xlabel(T_LABEL)
        axes[0].set_title("3D, r = 0.1, packing fraction 0.2", fontsize=8)
        return fig


FIGURE = Late3DFigure()
