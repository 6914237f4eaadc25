"""Beyond the paper: the late-time law in 2D. Local exponents alpha(t) of R and beta(t)
of the radial momentum P per half decade, with errors from the spread between
realisations, for several L and delta and for viscoelastic disks; the test between a
constant beta (a new exponent) and beta -> 1/(2 ln t) (t^(1/3) with logarithmic
corrections, a shell pushed by a hot core); the relation alpha = (1 + beta)/3."""
from __future__ import annotations

import numpy as np

from ..figure import Figure, FigureData, Variant, fmt
from ..style import COLORS, GUIDE_COLOR, T_LABEL, axes_for, tex
from . import _late

BIG = {"box": 3500.0, "t_end": 1e7, "seeds": (1, 2), "n_samples": 57}
# the paper's scene (data/scenes/paper.toml): L = 1000 to 1e6 t_c, 10 samples per decade
PAPER = {"box": 1000.0, "t_end": 1e6, "n_samples": 61}
# the smaller delta and the viscoelastic law cost more collisions a run. They ran to
# 3e5 t_c (56 samples) and were then continued three samples further on the same grid
# (sim.runner), to 6.0e5 t_c, where the front is still below 0.4 L (the fronts and
# costs: docs/asymptotics.md, "2D" and "Cost")
PAPER_SHORT = {"box": 1000.0, "t_end": 10 ** (np.log10(3e5) * 58 / 55), "n_samples": 59}
# the viscoelastic law in a box that holds the front below 0.4 L to 1e7 t_c,
# on the paper's grid (10 samples a decade); run to 1e6 t_c first, then continued
VISCO_LONG = {"box": 2800.0, "t_end": 1e7, "n_samples": 71, "seeds": (1, 2)}
LATE = 1e3          # the decay test and the late rows use t >= LATE (after the rim forms)


DECAY_ROW = ("c1 = {c1}; constant beta {z_const:+.1f} sigma away (chi2 {chi2_const:.3g}), "
             "1/(2 ln t) {z_log:+.1f} sigma (chi2 {chi2_log:.3g}), {dof} dof")


def _decay_row(b, window):
    """The decay test of the local exponents `b` in the windows `window` (a mask), as a
    report row; None when fewer than three of them are positive."""
    return _late.decay_row(_late.decay(b, window), DECAY_ROW)


class Late2DFigure(Figure):
    number = 9
    paper_number = None
    paper_scene = False
    bundled = True
    name = "fig9_late_2d"
    title = "beyond the paper: the late-time law in 2D"
    claim = ("(not in the paper) R ~ t^(1/3) because P is conserved; here: is P "
             "conserved asymptotically, does alpha tend to 1/3, does the delta rule matter")
    scene = "late_2d"
    # quick: L = 150 - 450; paper: L = 1000 to 1e6 t_c (the paper's scene,
    # data/scenes/paper.toml) and L = 3500 to 1e7 for "long"
    variants = (
        Variant("delta = 1e-4", paper={**PAPER, "seeds": (1, 2)}, key="step_delta=1e-4"),
        Variant("delta = 1e-4, long", quick={"box": 450.0, "t_end": 6e4, "n_samples": 39},
                paper=BIG, key="step_delta=1e-4_box=3500"),
        Variant("delta = 1e-6", {"delta": 1e-6},
                quick={"box": 150.0, "t_end": 3e3, "n_samples": 29},
                paper={**PAPER_SHORT, "seeds": (1, 2)}, key="step_delta=1e-6"),
        Variant("viscoelastic", _late.viscoelastic(1e-6),
                quick={"box": 150.0, "t_end": 3e3, "n_samples": 29},
                paper={**PAPER_SHORT, "seeds": (1, 2)}, key="visco_delta=1e-6"),
        # the same law with a floor 10x higher and 10x lower: at 1e-5 the front's speed
        # over delta falls to that of the long runs' last decade far earlier, which tells
        # whether the floor sets it; at 1e-7 it stays far above it (the speeds:
        # docs/asymptotics.md, "2D", where beta stops falling)
        Variant("viscoelastic, delta = 1e-5",
                _late.viscoelastic(1e-5),
                paper={**PAPER_SHORT, "seeds": (1, 2)}, scales=("paper",),
                key="visco_delta=1e-5"),
        Variant("viscoelastic, delta = 1e-7",
                _late.viscoelastic(1e-7),
                paper={**PAPER_SHORT, "seeds": (1, 2)}, scales=("paper",),
                key="visco_delta=1e-7"),
        Variant("viscoelastic, long",
                _late.viscoelastic(1e-6),
                paper=VISCO_LONG, scales=("paper",), key="visco_delta=1e-6_box=2800"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t_end = _late.all_runs_clean_end(ens)
            a = _late.exponents(ens, "radius", 10.0, t_end)
            af = _late.exponents(ens, "radius_front", 10.0, t_end)
            b = _late.exponents(ens, "radial_momentum", 10.0, t_end)
            k = v.key
            arrays.update(_late.pack(f"alpha_{k}", a))
            arrays.update(_late.pack(f"alphaf_{k}", af))
            arrays.update(_late.pack(f"beta_{k}", b))
            arrays.update({f"t_{k}": ens.t, f"R_{k}": ens.mean("radius"),
                           f"P_{k}": ens.mean("radial_momentum")})
            curves.append({"label": v.label, "key": k, "L": scene.box,
                           "delta": scene.delta, "seeds": len(ens.runs),
                           "t_clean": t_end})
            lab = (f"{v.label} (L = {scene.box:g}, {len(ens.runs)} runs, clean to "
                   f"{t_end:.2g} t_c)")
            numbers[f"{lab}: alpha of R per half decade"] = _late.fmt_slopes(a)
            numbers[f"{lab}: beta of P per half decade"] = _late.fmt_slopes(b)
            late = a.t >= LATE
            if late.any():
                j = np.flatnonzero(late)[-1]
                numbers[f"{lab}: last alpha (mean R; front R: {fmt(af.slope[-1], af.err[-1])}),"
                        " (1 + beta)/3"] = (f"{fmt(a.slope[j], a.err[j])}; "
                                            f"{fmt((1 + b.slope[j]) / 3, b.err[j] / 3)}")
            lb = b.t >= LATE
            row = _decay_row(b, lb) if lb.sum() >= 3 else None
            if row is not None:
                numbers[f"{lab}: 1/beta = c0 + c1 ln t on t >= {LATE:g} (constant beta: "
                        "c1 = 0; pushed shell: c1 -> 2)"] = row
            t_delta = _late.report_delta_crossover(numbers, lab, ens)
            _late.report_floor(numbers, lab, ens, b, LATE)
            for subset, name in (
                    (_late.floor_free(ens, b), "the windows whose front moves faster than "
                     f"{_late.FLOOR_FREE:g} delta to their end"),
                    (b.hi <= (t_delta or np.inf), "windows ending before t_delta")):
                window = lb & subset
                row = _decay_row(b, window) if 3 <= window.sum() < lb.sum() else None
                if row is not None:
                    numbers[f"{lab}: the same test on {name}"] = row
        info = {"curves": curves, "late": LATE,
                "csv_comment": "local exponents per half decade (t = window centre, t_c); "
                               "errors: standard error over the runs"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    csv_columns = _late.slope_columns

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, cs = data.arrays, data.info["curves"]
        _late.draw_slopes(axes[0], A, cs, "alpha", COLORS,
                          [(1 / 3, r"$1/3$", GUIDE_COLOR["1/3"])],
                          r"$\alpha(t) = d\ln R/d\ln t$")
        _late.draw_slopes(axes[1], A, cs, "beta", COLORS,
                          [(0.0, "P conserved", "k")], r"$\beta(t) = d\ln P/d\ln t$")
        ax3 = axes[2]
        for i, c in enumerate(cs):
            k = f"beta_{c['key']}"
            t, b, e = A[f"{k}_t"], A[f"{k}_slope"], A[f"{k}_err"]
            ok = (t >= data.info["late"]) & (b > 0)
            if ok.any():
                ax3.errorbar(np.log(t[ok]), 1 / b[ok], yerr=e[ok] / b[ok] ** 2, fmt="o-",
                             ms=3, lw=1, capsize=2, color=COLORS[i % len(COLORS)],
                             label=tex(c["label"]))
        if ax3.lines:
            x = np.array(ax3.get_xlim())
            y0 = np.nanmean([ln.get_ydata()[0] for ln in ax3.lines]) if ax3.lines else 0
            ax3.plot(x, y0 + 2 * (x - x[0]), "--", color=GUIDE_COLOR["1/3"], lw=1,
                     label=r"slope 2: $\beta \to 1/(2\ln t)$")
            ax3.legend(fontsize=6, frameon=False)
        ax3.set_xlabel(r"$\ln(t/t_c)$")
        ax3.set_ylabel(r"$1/\beta$")
        for a in axes[:2]:
            a.set_xlabel(T_LABEL)
        axes[0].set_title("2D, r = 0.1: exponent of the mean radius", fontsize=8)
        axes[1].set_title("exponent of the radial momentum", fontsize=8)
        axes[2].set_title(r"constant $\beta$ (flat) or $1/(2\ln t)$ (slope 2)", fontsize=8)
        return fig


FIGURE = Late2DFigure()
