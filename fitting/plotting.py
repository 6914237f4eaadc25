"""All matplotlib use of the fitting package lives here.

Plot functions take ``ax=None`` and return the Axes they drew on; with ``ax=None`` a new
Figure (Agg canvas, no pyplot state, never shown) is made.  Reference lines of slope 1/3 and
0.18 follow the paper's comparison figure.  The figure, its DPI, the colours and the writer
are the toolkit's one style, :mod:`shockbase.plotstyle` (re-exported here).
"""
from __future__ import annotations

import re
import textwrap

import numpy as np

from shockbase.plotstyle import COLORS as _COLORS
from shockbase.plotstyle import DPI, guide_color, log_axes, new_figure, save_figure

__all__ = ["new_figure", "save_figure", "DPI", "log_axes", "plot_fits", "plot_residuals",
           "plot_local_slope", "plot_comparison", "save_comparison_figure", "plot_collapse"]

# model names as mathtext in legends
_MODEL_LABEL = {"bck": "BCK", "power13": r"$A\,t^{1/3}$", "power12": r"$A\,t^{1/2}$",
                "power": r"$A\,t^{\alpha}$", "momentum": r"$A\,t^{1/(d+1)}$",
                "energy": r"$A\,t^{2/(d+2)}$", "drag_arrest": "drag arrest",
                "coulomb_arrest": "Coulomb arrest"}


def _ax(ax):
    if ax is None:
        _, axes = new_figure()
        return axes[0, 0]
    return ax


def _unit_label(comp, column, symbol):
    """Axis label as mathtext with the unit from the curve's sidecar: a named unit
    ("t_c = 1/(v0 n^(1/d))", "t_s") as the ratio "$t\\,/\\,t_c$", any other unit
    after the symbol: "$R$ [particle diameters]", "$t$ [s]"."""
    unit = str((comp.meta.get("units") or {}).get(column) or "").strip()
    name = re.fullmatch(r"([A-Za-z]+_\w+)(?:\s*=.*)?|([A-Za-z]\w*)\s*=.*", unit)
    if name:
        return f"${symbol}\\,/\\,{name.group(1) or name.group(2)}$"
    return f"${symbol}$" + (f" [{unit}]" if unit else "")


def _synthetic_note(comp):
    return " (synthetic)" if comp.meta.get("synthetic") else ""


def plot_fits(comp, ax=None, extend=0.3):
    """Data (with error bars if any) and every fitted model, log-log; window shaded."""
    ax = _ax(ax)
    t, R = comp.t, comp.R
    if comp.sigma is not None:
        ax.errorbar(t, R, yerr=comp.sigma, fmt="o", ms=2.5, color="k", ecolor="0.6",
                    elinewidth=0.6, label="data" + _synthetic_note(comp), zorder=3)
    else:
        ax.plot(t, R, "o", ms=2.5, color="k", label="data" + _synthetic_note(comp), zorder=3)
    lt = np.log10(t)
    tt = np.logspace(lt[0] - extend, lt[-1] + extend, 300)
    for i, f in enumerate(comp.fits):
        lam = None
        if f.lam is not None:
            lam = float(np.asarray(f.lam).ravel()[0])
        try:
            yy = f.eval_R(tt, lam=lam) if lam is not None else f.eval_R(tt)
        except Exception:  # a model that cannot be evaluated off its data is just not drawn
            continue
        ax.plot(tt, yy, "-", color=_COLORS[i % len(_COLORS)], lw=1.3,
                label=f"{_MODEL_LABEL.get(f.name, f.name)} ($\\Delta$AIC "
                      f"{f.delta_aic:.1f})")
    _shade(ax, comp)
    log_axes(ax, "xy")
    ax.set_xlabel(_unit_label(comp, "t", "t"))
    ax.set_ylabel(_unit_label(comp, "R", "R"))
    ax.legend(fontsize=7, frameon=False)
    return ax


def _shade(ax, comp):
    lo, hi = comp.window
    tmin, tmax = comp.t[0], comp.t[-1]
    lo, hi = max(lo, tmin), min(hi, tmax)
    if lo > tmin or hi < tmax:
        ax.axvspan(lo, hi, color="0.9", zorder=0, lw=0)


def plot_residuals(comp, ax=None):
    """Normalised residuals (data - model)/sigma of each fit inside the window."""
    ax = _ax(ax)
    for i, f in enumerate(comp.fits):
        ax.plot(f.t, f.norm_residual, ".", ms=3, color=_COLORS[i % len(_COLORS)],
                label=_MODEL_LABEL.get(f.name, f.name))
    ax.axhline(0, color="k", lw=0.6)
    for y in (-2, 2):
        ax.axhline(y, color="0.6", lw=0.5, ls=":")
    log_axes(ax, "x")
    ax.set_xlabel(_unit_label(comp, "t", "t"))
    ax.set_ylabel(r"residual / $\sigma$" if comp.sigma is not None else "residual / rms")
    return ax


def plot_local_slope(comp, ax=None, refs=(1.0 / 3.0, 0.18)):
    """Local slope d ln R / d ln t of the data (error bars) and of each fit; horizontal
    reference lines at the slopes `refs` (dimensionless; default 1/3 and 0.18), each in
    its guide colour (:func:`shockbase.plotstyle.guide_color`)."""
    ax = _ax(ax)
    ls = comp.local_slope
    if ls.slope.size:
        ax.errorbar(ls.t, ls.slope, yerr=ls.err, fmt="o", ms=3, color="k", capsize=2,
                    elinewidth=0.8, label="data", zorder=3)
    else:       # an empty panel says why
        ax.text(0.5, 0.5, "local slope of the data not computed:\n"
                + textwrap.fill(ls.note, 60), transform=ax.transAxes, ha="center",
                va="center", fontsize=6, zorder=5,
                bbox={"facecolor": "white", "edgecolor": "0.7", "lw": 0.5})
    tt = np.logspace(np.log10(comp.t[0]), np.log10(comp.t[-1]), 200)
    for i, f in enumerate(comp.fits):
        try:
            lam = None if f.lam is None else float(np.asarray(f.lam).ravel()[0])
            s = f.log_slope(tt, lam=lam) if lam is not None else f.log_slope(tt)
        except Exception:
            continue
        ax.plot(tt, s, "-", color=_COLORS[i % len(_COLORS)], lw=1.2,
                label=_MODEL_LABEL.get(f.name, f.name))
    for r in refs:
        c = guide_color(r)
        ax.axhline(r, color=c, lw=0.7, ls="--")
        ax.annotate(f"{r:.3g}", (1.0, r), xycoords=("axes fraction", "data"), fontsize=7,
                    ha="right", va="bottom", color=c)
    _shade(ax, comp)
    log_axes(ax, "x")
    ax.set_xlabel(_unit_label(comp, "t", "t"))
    ax.set_ylabel(r"$d\,\ln R \,/\, d\,\ln t$")
    return ax


def plot_comparison(comp, fig=None):
    """Three panels: data and fits, residuals, local slope. Returns the Figure."""
    if fig is None:
        fig, axes = new_figure(3, 1, figsize=(5.5, 8.5), sharex=True)
        axes = axes[:, 0]
    else:
        axes = fig.subplots(3, 1, sharex=True)
    plot_fits(comp, axes[0])
    plot_residuals(comp, axes[1])
    plot_local_slope(comp, axes[2])
    for a in axes[:2]:
        a.set_xlabel("")
    title = comp.label or "curve"
    if comp.meta.get("synthetic") and "SYNTHETIC" not in title:
        title += " [SYNTHETIC]"
    axes[0].set_title(title, fontsize=9)
    return fig


def save_comparison_figure(comp, path_stem):
    """Write <path_stem>.png and .pdf; returns {"png": path, "pdf": path}."""
    return save_figure(plot_comparison(comp), path_stem)


def plot_collapse(collapse, ax=None):
    """Scaled curves R t^{-1/3} versus t Lambda^{3/2} (paper's inset of the ambient figure)
    from :func:`fitting.collapse_curves`, with the fitted scaling function."""
    ax = _ax(ax)
    for i, (x, y, lam) in enumerate(zip(collapse.x, collapse.y, collapse.lams)):
        ax.plot(x, y, ".", ms=3, color=_COLORS[i % len(_COLORS)], label=rf"$\Lambda$ = {lam:.3g}")
    xx = np.logspace(np.log10(min(a.min() for a in collapse.x)),
                     np.log10(max(a.max() for a in collapse.x)), 200)
    ax.plot(xx, collapse.f(xx), "k-", lw=1.2, label="fitted f(x)")
    log_axes(ax, "xy")
    ax.set_xlabel(r"$t\,\Lambda^{3/2}$")
    ax.set_ylabel(r"$R\,t^{-1/3}$")
    ax.legend(fontsize=7, frameon=False)
    return ax
