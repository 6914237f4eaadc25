"""Beyond the paper: hopping out of the plane at late times - is the paper's t^0.18 a
regime or a passing value, and why do the two test schedules differ? Local exponent of R
per half decade for the paper's schedule (all moving particles tested every 100
collisions) and the per-particle one (each particle after each of its own collisions),
with where, when and how fast the removed particles were. At paper scale: at the
paper's delta = 1e-4, 1.5 decades beyond the paper's 1e6 t_c with its schedule and two
with the per-particle one (LONG_PAPER, LONG_PER_PARTICLE); at delta = 1e-5, 1e-6 and
1e-7, where the delta rule takes over later, the paper's schedule to 1e8 and 1e9 t_c
(SMALL_DELTA, SMALLER_DELTA), with the viscoelastic law to 1e8 t_c (VISCOELASTIC), and
the per-particle one at 1e-6 to 1e8 t_c."""
from __future__ import annotations

import math

import numpy as np

from ..figure import Figure, FigureData, Variant, fmt
from ..style import COLORS, GUIDE_COLOR, T_LABEL, axes_for, log_axes, tex
from . import _late

# at paper scale, each schedule in a box whose front stays below 0.4 L to its t_end,
# with room for alpha to rise after the delta crossover. The paper's schedule tests
# every moving particle every 100 collisions, O(N_moving) each time even on the
# unit-square grid (sim.core.kernel_template.hopping_test_grid), so it stops half a
# decade short of the per-particle schedule's 1e8 t_c. The sizes, fronts at t_end and
# costs of every variant: docs/asymptotics.md, "Hopping" (its "Cost" paragraph) and "Cost"
LONG_PAPER = {"box": 2400.0, "t_end": 10 ** 7.5, "seeds": (1, 2), "n_samples": 76}
LONG_PER_PARTICLE = {**LONG_PAPER, "box": 3200.0, "t_end": 1e8, "n_samples": 81}
# the paper's schedule at smaller delta, where the delta rule takes over later (t_delta
# ~ delta^-1.1): before t_delta the removals keep the blast small, so these runs are
# cheap and can go to 1e8-1e9 t_c; their fronts stay below 0.4 L
SMALL_DELTA = {"box": 1400.0, "t_end": 1e8, "n_samples": 81, "seeds": (1, 2, 3, 4)}
SMALLER_DELTA = {**SMALL_DELTA, "box": 1600.0, "t_end": 1e9, "n_samples": 91}
# the viscoelastic law (r -> 1 as the impact speed falls) with a floor of 1e-7 in the
# delta = 1e-6/1e-7 box, to 1e8 t_c
VISCOELASTIC = {**SMALLER_DELTA, "t_end": 1e8, "n_samples": 81}
# the per-particle schedule's front runs ahead of the paper's schedule's, hence its
# larger box
PER_PARTICLE_SMALLER_DELTA = {**LONG_PER_PARTICLE, "box": 2800.0}


PURE_FROM = 1e4     # the hopping regime's windows start here (after the rim forms)


def _before(a, t_delta):
    """Mask of the windows of `a` from PURE_FROM t_c that end by t_delta (all of them
    without a crossover): where the delta rule has not yet changed alpha (the runs at
    1e-5, 1e-6 and 1e-7 agree there, docs/asymptotics.md)."""
    end = np.inf if t_delta is None else t_delta * 1.0001
    return (a.t >= PURE_FROM) & (a.hi <= end)


def decay_halves(a, window) -> list:
    """The decay test of alpha (fitting.decay_test: c1 = 0 for a constant exponent; a
    constant c1 > 0 means R ~ (ln t)^(1/c1), c1 = 1 BCK's R ~ ln t) over the windows
    `window` (a mask over the windows of `a`), then over its first and its second half
    apart (sharing the middle window when their number is odd): [(indices, test)] x 3,
    a test None with fewer than three windows. A c1 that changes between the halves
    says neither law holds."""
    i = np.flatnonzero(window)
    out = []
    for w in (i, i[: (len(i) + 1) // 2], i[len(i) // 2:]):
        mask = np.zeros(len(a.t), bool)
        mask[w] = True
        out.append((w, _late.decay(a, mask)))
    return out


DECAY_ROW = "c1 = {c1}, chi2 of a constant {chi2_const:.3g} ({dof} dof)"


def _decay_row(a, window) -> str:
    """:func:`decay_halves` as a report row."""
    parts = []
    for name, (w, d) in zip(("all", "first half", "second half"), decay_halves(a, window)):
        if d is None:
            return "n/a (fewer than three windows)" if name == "all" else "; ".join(parts)
        parts.append(f"{name} ({a.t[w[0]]:.2g}-{a.t[w[-1]]:.2g}): "
                     + _late.decay_row(d, DECAY_ROW))
    return "; ".join(parts)


def _per_decade(ens, t_end) -> str:
    """Removals, collisions and the delta rule's share of the collisions in each decade
    of the clean window (means over the runs): when the hopping stops and why."""
    parts = []
    first = math.ceil(math.log10(ens.t[0] * 0.9999)) + 1
    last = math.floor(math.log10(t_end * 1.0001))
    for e in range(max(first, 1), last + 1):
        hi, lo = 10.0 ** e, 10.0 ** (e - 1)
        rem, dc, ddr = _late.change_over(ens, ("removed", "collisions", "delta_rule"),
                                         lo, hi)
        share = ddr / dc if dc > 0 else float("nan")
        parts.append(f"1e{e}: {rem:.0f}, {dc:.3g}, {share:.3f}")
    return "; ".join(parts) or "n/a (no whole decade in the clean window)"


class HoppingLongFigure(Figure):
    number = 11
    paper_number = None
    paper_scene = False
    bundled = True
    name = "fig11_hopping_long"
    title = "beyond the paper: hopping at late times"
    claim = ("(the paper's Fig. 8 to 1e6 t_c) with hopping R ~ t^0.18 late; here: 1.5-3 "
             "decades more, at the paper's delta, where the delta rule takes over, and at "
             "smaller delta, where it does so later; and what each test schedule removes")
    scene = "hop_long"
    variants = (
        Variant("paper's schedule, v0 = 10", paper=LONG_PAPER,
                key="paper-tests_v0=10_step_delta=1e-4"),
        Variant("per-particle schedule, v0 = 10",
                {"effects": {"hopping": {"scope": "particle", "every": 1}}},
                paper=LONG_PER_PARTICLE, key="particle-tests_v0=10_step_delta=1e-4"),
        Variant("paper's schedule, delta = 1e-5", {"delta": 1e-5}, paper=SMALL_DELTA,
                scales=("paper",), key="paper-tests_v0=10_step_delta=1e-5"),
        Variant("paper's schedule, delta = 1e-6", {"delta": 1e-6}, paper=SMALLER_DELTA,
                scales=("paper",), key="paper-tests_v0=10_step_delta=1e-6"),
        Variant("paper's schedule, delta = 1e-7", {"delta": 1e-7}, paper=SMALLER_DELTA,
                scales=("paper",), key="paper-tests_v0=10_step_delta=1e-7"),
        Variant("paper's schedule, viscoelastic, delta = 1e-7", _late.viscoelastic(1e-7),
                paper=VISCOELASTIC, scales=("paper",),
                key="paper-tests_v0=10_visco_delta=1e-7"),
        Variant("per-particle schedule, delta = 1e-6",
                {"delta": 1e-6, "effects": {"hopping": {"scope": "particle", "every": 1}}},
                paper=PER_PARTICLE_SMALLER_DELTA, scales=("paper",),
                key="particle-tests_v0=10_step_delta=1e-6"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            t_end = _late.all_runs_clean_end(ens)
            a = _late.exponents(ens, "radius", 10.0, t_end)
            k = v.key
            arrays.update(_late.pack(f"alpha_{k}", a))
            st = ens.stack("removal_stats")            # (runs, t, 5)
            n_rem = st[:, :, 0].sum(axis=0)
            with np.errstate(invalid="ignore", divide="ignore"):
                w = np.where(st[:, :, 0].sum(axis=0) > 0, 1.0, np.nan)
                r_rel = np.nansum(st[:, :, 0] * st[:, :, 1], axis=0) / n_rem * w
                v_rem = np.nansum(st[:, :, 0] * st[:, :, 2], axis=0) / n_rem * w
                c_rem = np.nansum(st[:, :, 0] * st[:, :, 3], axis=0) / n_rem * w
            v_mov = st[:, :, 4].mean(axis=0)
            arrays.update({f"t_{k}": ens.t, f"removed_{k}": ens.mean("removed"),
                           f"removed_per_sample_{k}": n_rem / len(ens.runs),
                           f"r_rel_{k}": r_rel, f"v_removed_{k}": v_rem,
                           f"v_moving_{k}": v_mov, f"ncoll_removed_{k}": c_rem,
                           f"moving_{k}": ens.mean("moving"), f"R_{k}": ens.mean("radius")})
            lab = f"{v.label} (L = {scene.box:g}, {len(ens.runs)} runs, clean to {t_end:.2g})"
            numbers[f"{lab}: alpha of R per half decade"] = _late.fmt_slopes(a)
            late = a.t >= 1e3
            if late.sum() >= 2:
                numbers[f"{lab}: alpha over the last three half decades"] = ", ".join(
                    fmt(x, e) for x, e in zip(a.slope[late][-3:], a.err[late][-3:]))
            t_delta = _late.report_delta_crossover(numbers, lab, ens)
            numbers[f"{lab}: alpha from 1e4 t_c to t_delta (or the end), 1/alpha = "
                    "c0 + c1 ln t"] = _decay_row(a, _before(a, t_delta))
            curves.append({"label": v.label, "key": k, "t_clean": t_end, "t_delta": t_delta})
            numbers[f"{lab}: per decade ending at t: removed, collisions, share of them "
                    "under the delta rule"] = _per_decade(ens, t_end)
            live = ens.mean("moving")
            windows = [("by the end", ens.t <= t_end)]
            if t_delta is not None and t_delta < t_end:
                windows.insert(0, (f"to t_delta ({t_delta:.2g} t_c)", ens.t <= t_delta))
            for when, upto in windows:
                ok = np.isfinite(r_rel) & upto
                if not ok.any():
                    continue
                i = np.flatnonzero(ok)
                j = i[-1]
                wts = n_rem[i] / n_rem[i].sum()
                rem = ens.mean("removed")[j]
                numbers[f"{lab}: removed {when}; where (radius at removal / R_front), "
                        "radial speed at removal / mean of the moving, collisions before"] = (
                    f"{rem:.0f} of {live[j] + rem:.0f} set in motion; "
                    f"r/R_front {np.sum(wts * r_rel[i]):.2f}; "
                    f"v_r {np.sum(wts * v_rem[i] / np.maximum(v_mov[i], 1e-300)):.2f} x; "
                    f"{np.sum(wts * c_rem[i]):.3g} collisions")
        info = {"curves": curves, "csv_comment": "hopping kappa = 0.2: local exponents of R "
                "per half decade and removal statistics per sample"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def csv_columns(self, data):
        return {k: v for k, v in data.arrays.items() if k.startswith("alpha")}

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, cs = data.arrays, data.info["curves"]
        _late.draw_slopes(axes[0], A, cs, "alpha", COLORS,
                          [(1 / 3, r"$1/3$", GUIDE_COLOR["1/3"]),
                           (0.18, r"$0.18$", GUIDE_COLOR["0.18"])],
                          r"$\alpha(t) = d\ln R/d\ln t$")
        for i, c in enumerate(cs):
            if c.get("t_delta"):
                axes[0].axvline(c["t_delta"], color=COLORS[i], ls=":", lw=0.9)
        axes[0].set_title(r"hopping, $\kappa = 0.2$ (dotted: $t_\delta$, where the front's speed "
                          rf"falls below {_late.DELTA_FACTOR:g} $\delta$)", fontsize=8)
        for i, c in enumerate(cs):
            k = c["key"]
            axes[1].plot(A[f"t_{k}"], A[f"removed_{k}"], "-", color=COLORS[i], lw=1.2,
                         label=f"{tex(c['label'])}: removed")
            axes[1].plot(A[f"t_{k}"], A[f"moving_{k}"], ":", color=COLORS[i], lw=1.2,
                         label="moving")
            axes[2].plot(A[f"t_{k}"], A[f"r_rel_{k}"], "o-", ms=2, color=COLORS[i], lw=1,
                         label=tex(c["label"]))
        log_axes(axes[1], "xy")
        axes[1].set_ylabel("particles")
        axes[1].legend(fontsize=6, frameon=False)
        log_axes(axes[2], "x")
        axes[2].set_ylabel(r"radius at removal / $R_{front}$")
        axes[2].legend(fontsize=6, frameon=False)
        for a in axes:
            a.set_xlabel(T_LABEL)
        return fig


FIGURE = HoppingLongFigure()
