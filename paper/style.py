"""One style for every paper figure: the toolkit's figure, DPI, writer and colours
(:mod:`shockbase.plotstyle`, shared with fitting's plots and re-exported here), mathtext
labels, power-law guides, the periodic-image shading."""
from __future__ import annotations

import numpy as np

from shockbase.plotstyle import (COLORS, DPI, GUIDE_COLOR, REFERENCE_COLOR, guide_color,
                                 log_axes, new_figure, save_figure)

__all__ = ["new_figure", "axes_for", "save_figure", "DPI", "COLORS", "REFERENCE_COLOR", "GUIDE_COLOR",
           "guide_color", "shade_periodic", "guide", "loglog", "log_axes", "PERIODIC_NOTE",
           "T_LABEL", "tex", "tex_number"]

PERIODIC_NOTE = "disturbance nears its periodic images"
T_LABEL = r"$t\,/\,t_c$"


def axes_for(ax, nrows=1, ncols=1, figsize=(5, 4), **kw):
    """(figure, flat array of axes) for a figure's draw(data, ax=None): a new figure of
    nrows x ncols axes when `ax` is None, else the caller's axes (one or several)."""
    if ax is None:
        fig, axes = new_figure(nrows, ncols, figsize=figsize, **kw)
        return fig, axes.ravel()
    axes = np.ravel(ax)
    return axes[0].figure, axes


_GREEK = {"delta": r"\delta", "Lambda": r"\Lambda", "kappa": r"\kappa", "v0": "v_0"}


def tex(label: str) -> str:
    """A variant label as mathtext: "delta = 1e-2" -> "$\\delta = 10^{-2}$", "Lambda =
    1/800", "kappa = 0.2, v0 = 10"; text that is not a formula stays as it is."""
    import re

    parts = []
    for part in str(label).split(", "):
        m = re.fullmatch(r"(delta|Lambda|kappa|v0|r)\s*=\s*([-+0-9.e/]+)(.*)", part)
        if not m:
            parts.append(part)
            continue
        name, val, rest = m.groups()
        e = re.fullmatch(r"1e([-+]?\d+)", val)
        val = f"10^{{{int(e.group(1))}}}" if e else val
        parts.append(f"${_GREEK.get(name, name)} = {val}${rest}")
    return ", ".join(parts)


def tex_number(v: float, digits: int = 3) -> str:
    """`v` to `digits` significant digits as mathtext without the dollars: 1000 ->
    "10^{3}", 2.5e4 -> "2.5\\times10^{4}", 31.6 -> "31.6" (never "1e+03")."""
    text = f"{v:.{digits}g}"
    if "e" not in text:
        return text
    mant, exp = text.split("e")
    return (f"{mant}\\times" if mant != "1" else "") + f"10^{{{int(exp)}}}"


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


def guide(ax, t, y0, t0, slope, label, color=None, ls="--"):
    """A power-law guide y0 (t / t0)^slope (t, t0 in one time unit, y0 in the plotted
    unit), in `color` or else the guide colour of its slope (never a data colour)."""
    t = np.asarray(t, float)
    ax.plot(t, y0 * (t / t0) ** slope, ls=ls, color=guide_color(slope) if color is None
            else color, lw=1.0, label=label)


def loglog(ax, xlabel, ylabel, legend=True, **legend_kw):
    """Log-log axes with their labels and the figures' legend style."""
    log_axes(ax, "xy")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if legend:
        ax.legend(fontsize=7, frameon=False, **legend_kw)
