"""The one plotting style of the toolkit, below both ``fitting`` and ``paper``.

Figures are matplotlib objects with an Agg canvas and no pyplot state (never shown, safe
in threads and on a machine without a display); every PNG is written at :data:`DPI`,
beside a PDF, through the atomic writers of :mod:`shockbase.files`.

Colours: :data:`COLORS` is the cycle of data curves and fitted models; power-law guides
and reference slopes take :data:`GUIDE_COLOR` (1/3 red, 0.18 grey, as in the paper's
comparison figure), which is never a colour of data, so a guide is never read as a curve.

matplotlib is imported inside the functions only: importing this module (and so
``fitting`` or ``paper.style``) does not load it.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .files import atomic_path

__all__ = ["DPI", "COLORS", "REFERENCE_COLOR", "GUIDE_COLOR", "guide_color", "log_axes",
           "new_figure", "save_figure"]

DPI = 150     # every PNG the toolkit writes (fits and paper figures)

# data curves and fitted models, in order. C3 (red) is left out: it is the 1/3 guide.
# C7 (grey) comes last: it is hard to tell from the 0.18 guide's grey
COLORS = ["C0", "C1", "C2", "C4", "C5", "C6", "C8", "C9", "C7"]
REFERENCE_COLOR = "k"              # a reference data curve (simulation, Lambda = 0)
# power-law guides and reference slopes, by slope: never a colour of data
GUIDE_COLOR = {"1/3": "C3", "0.18": "0.45", "1/2": "0.45", "-3/2": "C3"}
_GUIDE_SLOPE = {"1/3": 1 / 3, "0.18": 0.18, "1/2": 1 / 2, "-3/2": -3 / 2}
_OTHER_GUIDE = "0.45"      # a slope without a colour of its own: the neutral guide grey


def guide_color(slope: float) -> str:
    """The colour of a guide or reference line of log-log slope `slope` (dimensionless,
    d ln y / d ln t): the :data:`GUIDE_COLOR` entry of that slope (matched to 1e-9),
    else the neutral guide grey; never a data colour."""
    for key, value in _GUIDE_SLOPE.items():
        if math.isclose(float(slope), value, rel_tol=1e-9, abs_tol=1e-12):
            return GUIDE_COLOR[key]
    return _OTHER_GUIDE


def new_figure(nrows=1, ncols=1, figsize=(5, 4), **kw):
    """A Figure with an Agg canvas (no global pyplot state), constrained layout, and its
    axes as a 2D array (nrows x ncols); `figsize` in inches, `kw` to Figure.subplots."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def save_figure(fig, stem) -> dict:
    """Write <stem>.png (at :data:`DPI`) and <stem>.pdf, each atomically (a reader never
    sees half a figure; mode 0666 less the umask); returns {"png": path, "pdf": path}."""
    stem = Path(stem)
    out = {}
    for ext in ("png", "pdf"):
        p = stem.with_name(stem.name + f".{ext}")
        with atomic_path(p, suffix=f".{ext}") as tmp:
            fig.savefig(tmp, dpi=DPI, format=ext)
        out[ext] = p
    return out


# a minor label "5×10^{-2}" is about 4.3 em wide and 1.2 em high: labels closer than
# this (centre to centre, in em of the tick labels' size) would touch
_LABEL_SPACING_EM = {"x": 5.0, "y": 1.8}
# the coefficients k of k×10^n that may be labelled, densest first
_SUBLABELS = ((1, 2, 3, 4, 5, 6, 7, 8, 9), (1, 2, 3, 4, 5, 6, 8), (1, 2, 3, 5), (1, 2, 5),
              (1, 3), (1,))


def _sparse_log_formatter():
    """Minor tick labels of a log axis that never crowd: matplotlib's default labels
    2, 3, 4 and 6 ×10^n on an axis with at most one decade tick, which touch on a panel
    a few inches wide ("3×10¹4×10¹"); this one labels the densest of :data:`_SUBLABELS`
    whose closest labels (decade ticks included) are :data:`_LABEL_SPACING_EM` apart at
    the axis' length and tick-label size when it is drawn."""
    from matplotlib.ticker import LogFormatterSciNotation

    class SparseLogFormatter(LogFormatterSciNotation):
        def set_locs(self, locs=None):
            super().set_locs(locs)
            if not self._sublabels or self._sublabels == {1} or self._base != 10:
                return
            lo, hi = sorted(self.axis.get_view_interval())
            if not (lo > 0 and math.isfinite(hi) and hi > lo):
                return
            horizontal = self.axis.axis_name == "x"
            box = self.axis.axes.bbox
            length = box.width if horizontal else box.height      # display pixels
            ticks = self.axis.get_major_ticks(1)
            size = ticks[0].label1.get_fontsize() if ticks else 10.0
            em = size * self.axis.axes.figure.dpi / 72.0
            need = _LABEL_SPACING_EM["x" if horizontal else "y"] * em
            per_decade = length / math.log10(hi / lo)
            for subs in _SUBLABELS:
                logs = [math.log10(k) + n for n in range(math.floor(math.log10(lo)),
                                                         math.ceil(math.log10(hi)) + 1)
                        for k in subs if lo <= k * 10.0 ** n <= hi]
                gaps = np.diff(sorted(logs)) * per_decade
                if not gaps.size or gaps.min() >= need:
                    break
            self._sublabels = set(map(float, subs))

    return SparseLogFormatter(labelOnlyBase=False)


def log_axes(ax, which="xy"):
    """Put the `which` axes ("x", "y" or "xy") of `ax` on a log scale, with minor tick
    labels that do not overlap (on every axes sharing them too: matplotlib resets the
    formatters of shared axes when one changes scale). Returns `ax`."""
    for name in which:
        getattr(ax, f"set_{name}scale")("log")
        shared = getattr(ax, f"get_shared_{name}_axes")().get_siblings(ax)
        for a in shared:
            getattr(a, f"{name}axis").set_minor_formatter(_sparse_log_formatter())
    return ax
