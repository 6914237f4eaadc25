"""All matplotlib use of the paper figures (``sim.paper``) lives here.

Every function takes plain arrays/dicts (made by ``sim.paper``) and returns a matplotlib
Figure on an Agg canvas (no pyplot state). ``save(fig, stem)`` writes stem.png and
stem.pdf. Times in t_c, lengths in particle diameters.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from fitting.plotting import new_figure

PERIODIC_NOTE = "disturbance nears its periodic images"
_C = ["C0", "C1", "C2", "C3", "C4", "C5", "C6", "C7"]


def save(fig, stem) -> dict:
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = {}
    for ext in ("png", "pdf"):
        p = stem.with_suffix(f".{ext}")
        fig.savefig(p, dpi=130)
        out[ext] = p
    return out


def shade_periodic(ax, t_periodic, label=True):
    """Shade t >= t_periodic: the front is closer than ~0.1 box to its periodic images."""
    if t_periodic is None or not np.isfinite(t_periodic):
        return
    lo, hi = ax.get_xlim()
    if t_periodic >= hi:
        return
    ax.axvspan(t_periodic, hi, color="orange", alpha=0.15, lw=0, zorder=0)
    ax.set_xlim(lo, hi)
    if label:
        ax.text(0.99, 0.02, PERIODIC_NOTE, transform=ax.transAxes, ha="right", va="bottom",
                fontsize=6, color="darkorange")


def _guide(ax, t, y0, t0, slope, label, color="k", ls="--"):
    t = np.asarray(t, float)
    ax.plot(t, y0 * (t / t0) ** slope, ls=ls, color=color, lw=1.0, label=label)


def _loglog(ax, xlabel, ylabel, **legend_kw):
    """Log-log axes with their labels and the figures' legend style."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, frameon=False, **legend_kw)


def fig_snapshots(snaps, box, front_ratio):
    """snaps: list of (t, positions, moving); front_ratio: R_front/box per snapshot."""
    n = len(snaps)
    ncol = 2 if n > 1 else 1
    nrow = int(np.ceil(n / ncol))
    fig, axes = new_figure(nrow, ncol, figsize=(3.2 * ncol, 3.2 * nrow))
    for i, ax in enumerate(axes.ravel()):
        if i >= n:
            ax.set_axis_off()
            continue
        t, x, mv = snaps[i]
        s = max(0.05, 2000.0 / max(len(x), 1) * 0.3)
        ax.scatter(x[~mv, 0], x[~mv, 1], s=s, c="green", lw=0, rasterized=True)
        ax.scatter(x[mv, 0], x[mv, 1], s=s, c="red", lw=0, rasterized=True)
        ax.set_xlim(0, box)
        ax.set_ylim(0, box)
        ax.set_aspect("equal")
        title = f"({'abcdefgh'[i]}) t = {t:.3g} t_c"
        if front_ratio[i] > 0.4:
            title += f"\n{PERIODIC_NOTE}"
        ax.set_title(title, fontsize=8)
        ax.tick_params(labelsize=6)
    return fig


def fig_radial_momentum(curves, t_periodic, curve_periodic=None):
    """curves: list of (label, t, P, P_err, delta_share). t_periodic: shaded from there.
    curve_periodic: optional per-curve times from which that curve's own front nears
    its periodic images; the curve is marked with an x there."""
    fig, axes = new_figure(2, 1, figsize=(5, 6.5), sharex=True,
                           gridspec_kw={"height_ratios": [2.2, 1]})
    ax, ax2 = axes[:, 0]
    for i, (label, t, p, e, share) in enumerate(curves):
        ok = p > 0
        ax.errorbar(t[ok], p[ok], yerr=e[ok] if e is not None else None, fmt="o-", ms=2.5,
                    lw=1, color=_C[i], label=label, capsize=0, elinewidth=0.6)
        tp = None if curve_periodic is None else curve_periodic[i]
        if tp is not None and np.isfinite(tp) and tp <= t[-1]:
            j = int(np.searchsorted(t, tp))
            if p[j] > 0:
                ax.plot([t[j]], [p[j]], "x", ms=8, mew=1.5, color=_C[i], zorder=5)
        if share is not None:
            ax2.plot(t, share, "o-", ms=2.5, lw=1, color=_C[i], label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    el = [c for c in curves if "r = 1" in c[0]]
    if el:
        _, t, p, _, _ = el[0]
        k = len(t) // 2
        _guide(ax, t, p[k], t[k], 0.5, "sqrt(t)")
    ax.set_ylabel("radial momentum (m v0)")
    ax.legend(fontsize=7, frameon=False)
    ax2.set_xscale("log")
    ax2.set_xlabel("t / t_c")
    ax2.set_ylabel("delta-rule share")
    for a in (ax, ax2):
        shade_periodic(a, t_periodic, label=a is ax)
    if curve_periodic is not None:
        ax.text(0.99, 0.07, "x: that run's front passes 0.4 box", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=6, color="darkorange")
    return fig


def fig_radius_bck(t, R, err, bck_t, bck_R, t_fit_max, late, t_periodic):
    """R(t) with the BCK fit (early window up to t_fit_max) and a t^(1/3) line.
    late: None or (t, R_fit, label) of the late power-law fit."""
    fig, axes = new_figure(1, 1, figsize=(5, 4))
    ax = axes[0, 0]
    ax.errorbar(t, R, yerr=err, fmt="o", ms=3, color="k", elinewidth=0.6, label="simulation")
    ax.plot(bck_t, bck_R, "-", color="C0", label=f"BCK fitted for t <= {t_fit_max:g}")
    k = np.searchsorted(t, t[-1] / 10)
    _guide(ax, t, R[k], t[k], 1 / 3, "t^(1/3)", color="C3")
    if late is not None:
        ax.plot(late[0], late[1], "-", color="C2", lw=2, alpha=0.7, label=late[2])
    ax.axvspan(t[0], t_fit_max, color="0.92", lw=0, zorder=0)
    _loglog(ax, "t / t_c", "R (diameters)", loc="upper left")
    shade_periodic(ax, t_periodic)
    return fig


def fig_collisions(curves, t_periodic):
    """curves: list of (label, t, N, NR). N(t) on top, N R below (the paper's inset,
    drawn as a panel of its own so that it hides no data)."""
    fig, axes = new_figure(2, 1, figsize=(5, 6))
    ax, ax2 = axes[0, 0], axes[1, 0]
    for i, (label, t, n, nr) in enumerate(curves):
        ax.plot(t, n, "o-", ms=2.5, lw=1, color=_C[i], label=label)
        ax2.plot(t, nr, "o-", ms=2.5, lw=1, color=_C[i], label=label)
    for a in (ax, ax2):
        a.set_xscale("log")
        a.set_yscale("log")
        shade_periodic(a, t_periodic, label=a is ax2)
    ax.set_ylabel("N(t): collisions per particle\nper unit distance")
    ax.legend(fontsize=7, frameon=False, loc="best")
    ax2.set_xlabel("t / t_c")
    ax2.set_ylabel("N R (paper: inset)")
    return fig


def fig_bundled(curves):
    """curves: list of (label, t, R, sigma) of the SYNTHETIC experiment-like datasets."""
    fig, axes = new_figure(1, 1, figsize=(5, 4))
    ax = axes[0, 0]
    for i, (label, t, R, s) in enumerate(curves):
        ax.errorbar(t, R, yerr=s, fmt="o", ms=2.5, color=_C[i], elinewidth=0.5, label=label)
    t_all = np.concatenate([c[1] for c in curves])
    tt = np.geomspace(t_all.min(), t_all.max(), 50)
    for i, (label, t, R, s) in enumerate(curves):
        _guide(ax, tt[tt < t[len(t) // 3] * 3], R[0], t[0], 1 / 3,
               "t^(1/3)" if i == 0 else None, color="k", ls="-")
    big = curves[-1]
    k = len(big[1]) // 2
    _guide(ax, tt[tt > big[1][k] / 3], big[2][k] * 1.08, big[1][k], 0.18, "t^0.18",
           color="r", ls="-")
    _loglog(ax, "t / t_s", "R / R_s")
    ax.set_title("SYNTHETIC experiment-like data (not the BCK measurements)", fontsize=8)
    return fig


def fig_ambient(curves, collapse, t_periodic, crossover=None):
    """curves: list of (Lambda, t, R_I), Lambda = 0 the reference. collapse: None or
    (x_fit, f_fit). crossover: None or (Lambdas, t_x, t_x_err), drawn in a third panel
    with a Lambda^(-3/2) guide."""
    ncol = 3 if crossover is not None else 2
    fig, axes = new_figure(1, ncol, figsize=(4.5 * ncol, 4))
    ax, ax2 = axes[0][0], axes[0][1]
    for i, (lam, t, R) in enumerate(curves):
        ax.plot(t, R, "o-", ms=2.5, lw=1, color=_C[i % len(_C)] if lam > 0 else "k",
                label=f"Lambda = {lam:.4g}")
    t0 = curves[0][1]
    k = len(t0) // 3
    _guide(ax, t0, curves[0][2][k], t0[k], 1 / 3, "t^(1/3)", color="r", ls="-")
    _loglog(ax, "t / t_c", "R of the I cloud (diameters)")
    shade_periodic(ax, t_periodic)
    for i, (lam, t, R) in enumerate(curves):
        if lam > 0:
            ax2.plot(t * lam ** 1.5, R * t ** (-1 / 3), "o-", ms=2.5, lw=1,
                     color=_C[i % len(_C)], label=f"Lambda = {lam:.4g}")
    if collapse is not None:
        ax2.plot(collapse[0], collapse[1], "k-", lw=1, label="fitted f(x)")
    _loglog(ax2, "t Lambda^(3/2)", "R t^(-1/3)")
    ax2.set_title("collapse R = t^(1/3) f(t Lambda^(3/2))", fontsize=8)
    if crossover is not None:
        ax3 = axes[0][2]
        lam, tx, err = (np.asarray(a, float) for a in crossover)
        ok = np.isfinite(tx)
        ax3.errorbar(lam[ok], tx[ok], yerr=np.where(np.isfinite(err[ok]), err[ok], 0),
                     fmt="o", ms=4, color="C0", label="t_x (R_I = 0.8 R_0)")
        if ok.any():
            j = int(np.flatnonzero(ok)[ok.sum() // 2])
            ll = np.geomspace(lam[ok].min(), lam[ok].max(), 20)
            ax3.plot(ll, tx[j] * (ll / lam[j]) ** -1.5, "r-", lw=1, label="Lambda^(-3/2)")
        _loglog(ax3, "Lambda", "crossover time t_x / t_c")
    return fig


def fig_hopping(curves, t_periodic):
    """curves: list of (label, t, R, err)."""
    fig, axes = new_figure(1, 1, figsize=(5, 4))
    ax = axes[0, 0]
    for i, (label, t, R, e) in enumerate(curves):
        ax.errorbar(t, R, yerr=e, fmt="o-", ms=2.5, lw=1, color=_C[i], label=label,
                    elinewidth=0.6)
    t, R = curves[0][1], curves[0][2]
    k = len(t) // 4
    _guide(ax, t, R[k] * 1.3, t[k], 1 / 3, "t^(1/3)", color="r", ls="-")
    k = 3 * len(t) // 4
    _guide(ax, t[len(t) // 3:], R[k] * 0.8, t[k], 0.18, "t^0.18", color="k", ls="-")
    _loglog(ax, "t / t_c", "R (diameters)")
    shade_periodic(ax, t_periodic)
    return fig
