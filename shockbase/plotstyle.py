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

from .files import atomic_path

__all__ = ["DPI", "COLORS", "REFERENCE_COLOR", "GUIDE_COLOR", "guide_color",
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
