"""Beyond the paper: the blast on a substrate. The paper's scene (r = 0.1, delta =
1e-4, phi = 0.2) with linear drag (dv/dt = -gamma v) or Coulomb friction (deceleration
mu_g until rest) on every particle, against the momentum-conserving shell with the same
substrate (:mod:`theory.substrate`): R -> R_inf = A gamma^(-1/3) under drag, a stop at
R_* ~ mu_g^(-1/5) at t_* ~ mu_g^(-3/5) under friction, A the prefactor of the free law
R = A t^(1/3) measured on the runs without a substrate (no other free constant). Then the
experimenter's question: over the 1.5 decades a camera would see before arrest, which of
BCK, t^(1/3), a free power law and the arrest law does AIC prefer? Also with rough disks
(spin, beta = 0) and the viscoelastic law under friction (paper scale)."""
from __future__ import annotations

import math

import numpy as np

import theory.substrate as sub
from theory.scales import unit_ball_volume
from fitting import compare_models

from ..figure import Figure, FigureData, Variant, fmt
from ..style import COLORS, T_LABEL, axes_for, log_axes
from . import _late

D = 2
FREE_WINDOW = 100.0          # t_c: the free law's prefactor A from here to the end
ARREST_FRACTION = 0.99       # t_arrest: where R first reaches this share of R_final
CAMERA_DECADES = 1.5         # the fitted window ends at t_arrest
FIT_MODELS = ("bck", "power13", "power")
PAPER = {"box": 1000.0, "t_end": 1e6, "n_samples": 61, "seeds": (1, 2)}


def drag(gamma, scales=("quick", "paper", "tiny")):
    return Variant(f"drag, gamma = {gamma:g}", {"effects": {"drag": {"gamma": gamma}}},
                   paper=PAPER, scales=scales, key=f"drag_gamma={gamma:g}")


def friction(mu_g, scales=("quick", "paper", "tiny"), extra=None, key_extra="",
             label_extra=""):
    ch = {"effects": {"friction": {"mu_g": mu_g}, **(extra or {}).get("effects", {})},
          **{k: v for k, v in (extra or {}).items() if k != "effects"}}
    return Variant(f"friction, mu g = {mu_g:g}{label_extra}", ch, paper=PAPER, scales=scales,
                   key=f"friction_mu_g={mu_g:g}{key_extra}")


PAPER_ONLY = ("paper",)
QUICK = ("quick", "tiny")


def law_of(variant) -> tuple:
    """("drag", gamma), ("friction", mu_g) or (None, None) of a variant."""
    eff = variant.changes.get("effects", {})
    if "drag" in eff:
        return "drag", eff["drag"]["gamma"]
    if "friction" in eff:
        return "friction", eff["friction"]["mu_g"]
    return None, None


def arrest_time(t, R, fraction=ARREST_FRACTION) -> float:
    """The first time (log-interpolated between samples) at which R reaches `fraction`
    of its last value; nan if it never leaves that band's lower side."""
    target = fraction * R[-1]
    k = int(np.argmax(R >= target))
    if R[k] < target or k == 0:
        return float("nan")
    a, b = math.log(t[k - 1]), math.log(t[k])
    w = (target - R[k - 1]) / (R[k] - R[k - 1]) if R[k] > R[k - 1] else 1.0
    return float(math.exp(a + w * (b - a)))


class SubstrateFigure(Figure):
    number = 14
    paper_number = None
    paper_scene = False
    bundled = True
    name = "fig14_substrate"
    title = "beyond the paper: the blast on a substrate (drag, Coulomb friction)"
    claim = ("(not in the paper; a third candidate for the experiment's late departure "
             "from t^(1/3)) a substrate arrests the momentum-conserving shell at the "
             "radius and time the shell theory gives; over a camera's window before "
             "arrest, which growth law does AIC prefer?")
    scene = "substrate"
    variants = (
        Variant("no substrate", {}, paper=PAPER, key="none"),
        drag(1e-1, QUICK), drag(1e-2), drag(1e-3, PAPER_ONLY), drag(1e-4, PAPER_ONLY),
        friction(1e-4, QUICK), friction(1e-5), friction(1e-6, PAPER_ONLY),
        friction(1e-7, PAPER_ONLY), friction(1e-8, PAPER_ONLY),
        friction(1e-6, PAPER_ONLY, {"effects": {"spin": {"beta": 0.0}}}, "_spin_beta=0",
                 ", rough (beta = 0)"),
        friction(1e-6, PAPER_ONLY, {"delta": 1e-6, **_late.viscoelastic(1e-6)},
                 "_visco_delta=1e-6", ", viscoelastic"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        runs = [(v, s, self.ensemble(ctx, v, s)) for v, s in self.scenes(ctx.scale)]
        free = next(e for v, _, e in runs if v.key == "none")
        R0 = free.stack("radius").mean(axis=0)
        ok = free.t >= min(FREE_WINDOW, free.t[-1] / 10)
        A = float(np.median(R0[ok] / free.t[ok] ** (1.0 / (D + 1))))
        P0 = float(unit_ball_volume(D) * A ** (D + 1) / (D + 1))   # rho = 1
        numbers[f"free law R = A t^(1/3): A on t >= {free.t[ok][0]:.3g} t_c (median of "
                "R / t^(1/3), no substrate)"] = f"{A:.4g}"
        scaling = {"drag": [], "friction": []}
        for i, (v, scene, ens) in enumerate(runs):
            t = ens.t
            Rs = ens.stack("radius")
            R = Rs.mean(axis=0)
            err = Rs.std(axis=0, ddof=1) / math.sqrt(len(Rs)) if len(Rs) > 1 else None
            k = v.key
            arrays[f"t_{k}"] = t
            arrays[f"R_{k}"] = R
            arrays[f"slope_{k}"] = np.gradient(np.log(R), np.log(t))
            law, strength = law_of(v)
            c = {"label": v.label, "key": k, "law": law, "strength": strength,
                 "runs": len(ens.runs)}
            if law is None:
                arrays[f"theory_{k}"] = A * t ** (1.0 / (D + 1))
                curves.append(c)
                continue
            if law == "drag":
                th = sub.drag_shell_radius(t, strength, P0, 1.0, D)
                R_th = float(sub.drag_arrest_radius(strength, P0, 1.0, D))
                t_th = float(-math.log1p(-ARREST_FRACTION ** (D + 1)) / strength)
                model = "drag_arrest"
            else:
                th = sub.coulomb_shell_radius(t, strength, P0, 1.0, D)
                R_th = float(sub.coulomb_arrest_radius(strength, P0, 1.0, D))
                t_star = float(sub.coulomb_arrest_time(strength, P0, 1.0, D))
                t_th = float(sub.coulomb_growth_time(ARREST_FRACTION, D)) * t_star
                model = "coulomb_arrest"
            arrays[f"theory_{k}"] = np.asarray(th, float)
            t_arr = arrest_time(t, R)
            c.update(R_final=float(R[-1]), t_arrest=t_arr, R_theory=R_th, t_theory=t_th)
            stopped = ""
            if law == "friction" and "sliding" in ens.scene.observables:
                sl = ens.stack("sliding").mean(axis=0)
                if sl[-1] == 0:
                    stopped = f"; every particle at rest by t = {t[int(np.argmax(sl == 0))]:.3g}"
            numbers[f"{v.label}: R_final, t_arrest ({ARREST_FRACTION:g} R_final) against "
                    "the shell theory"] = (
                f"R_final {R[-1]:.4g} (theory {R_th:.4g}, ratio {R[-1] / R_th:.3f}); "
                f"t_arrest {t_arr:.3g} (theory {t_th:.3g}, ratio {t_arr / t_th:.3f})"
                + stopped)
            if "spin" not in k and "visco" not in k:
                scaling[law].append((strength, R[-1], t_arr))
            # the camera's window: CAMERA_DECADES before the arrest
            if math.isfinite(t_arr):
                lo = t_arr / 10 ** CAMERA_DECADES
                sel = (t >= lo) & (t <= t_arr)
                if sel.sum() >= 6:
                    cmp = compare_models(t[sel], R[sel], None if err is None else err[sel],
                                         models=FIT_MODELS + (model,), d=D,
                                         realisations=len(ens.runs), head_to_head=False)
                    aic = {f.name: f.aic for f in cmp.fits}
                    c["aic"] = aic
                    c["window"] = (float(t[sel][0]), float(t[sel][-1]))
                    numbers[f"{v.label}: fits on [{t[sel][0]:.3g}, {t[sel][-1]:.3g}] t_c "
                            f"({CAMERA_DECADES:g} decades before arrest): AIC - AIC("
                            f"{model})"] = (
                        ", ".join(f"{m} {aic[m] - aic[model]:+.1f}" for m in FIT_MODELS)
                        + f"; verdict: {cmp.verdict.text}")
            curves.append(c)
        want = sub.arrest_exponents("drag", D), sub.arrest_exponents("coulomb", D)
        for (law, pts), ex in zip(scaling.items(), want):
            if len(pts) >= 2:
                s, Rf, ta = (np.array(x, float) for x in zip(*pts))
                aR = np.polyfit(np.log(s), np.log(Rf), 1)[0]
                good = np.isfinite(ta)
                at = np.polyfit(np.log(s[good]), np.log(ta[good]), 1)[0] \
                    if good.sum() >= 2 else float("nan")
                numbers[f"{law}: exponents of R_final and t_arrest in the strength "
                        f"({len(pts)} strengths; theory)"] = (
                    f"R: {aR:.3f} ({ex['R_s']:.4g}), t: {at:.3f} ({ex['t_s']:.4g})")
        info = {"curves": curves, "A": A, "csv_comment": "blast on a substrate: R(t) "
                "mean over runs, the shell theory, local slope d ln R / d ln t"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def csv_columns(self, data):
        return data.arrays

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, cs = data.arrays, data.info["curves"]
        ax1, ax2, ax3 = axes
        for i, c in enumerate(cs):
            k = c["key"]
            col = COLORS[i % len(COLORS)]
            ls = "-" if c["law"] != "friction" else "-."
            ax1.plot(A[f"t_{k}"], A[f"R_{k}"], ls, color=col, lw=1.2, label=c["label"])
            ax1.plot(A[f"t_{k}"], A[f"theory_{k}"], ":", color=col, lw=0.9)
            ax3.plot(A[f"t_{k}"], A[f"slope_{k}"], ls, color=col, lw=1)
            if c["law"] is not None and np.isfinite(c.get("t_arrest", np.nan)):
                ax2.plot(A[f"t_{k}"] / c["t_theory"], A[f"R_{k}"] / c["R_theory"], ls,
                         color=col, lw=1.2, label=c["label"])
        log_axes(ax1, "xy")
        ax1.set_xlabel(T_LABEL)
        ax1.set_ylabel(r"$R$ (dotted: shell theory)")
        ax1.legend(fontsize=5, frameon=False)
        log_axes(ax2, "x")
        ax2.axhline(1.0, color="0.5", lw=0.6)
        ax2.set_xlabel(r"$t\,/\,t_{arrest}$ (theory)")
        ax2.set_ylabel(r"$R\,/\,R_{arrest}$ (theory)")
        ax2.legend(fontsize=5, frameon=False)
        log_axes(ax3, "x")
        ax3.axhline(1.0 / 3.0, color="0.4", lw=0.6, ls="--", label=r"$t^{1/3}$")
        ax3.set_ylim(-0.05, 0.7)
        ax3.set_xlabel(T_LABEL)
        ax3.set_ylabel(r"$d\ln R\,/\,d\ln t$")
        ax3.legend(fontsize=6, frameon=False)
        return fig


FIGURE = SubstrateFigure()
