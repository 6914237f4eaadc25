"""Local slope d ln R / d ln t with error bars, noise estimates, and proposed fit windows.

The local slope is how this field tells t^{1/3} from logarithmic growth: a power law has a
flat local slope, BCK growth a slope falling like 1/ln(t/t0).  It is estimated by weighted
straight-line fits of ln R against ln t in windows of fixed width in ln t, centred on a
log-spaced grid with half-overlapping windows (so neighbouring error bars are correlated,
every second one is independent).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from .gof import runs_test

__all__ = ["LocalSlope", "local_slope", "auto_width", "log_noise", "Window",
           "propose_windows"]

LN10 = np.log(10.0)


@dataclass(frozen=True)
class LocalSlope:
    """Local slope estimates.

    Fields: ``t`` centre times (the curve's unit); ``slope`` d ln R / d ln t there
    (dimensionless) and its 1-sigma ``err``; ``n`` points per estimate; ``width`` the
    window width in decades of t; ``note`` why the width was widened, why windows were
    skipped, or why no estimate could be made ("" when nothing needs saying)."""

    t: np.ndarray
    slope: np.ndarray
    err: np.ndarray
    n: np.ndarray
    width: float
    note: str = ""

    def to_dict(self):
        return {"t": self.t.tolist(), "slope": self.slope.tolist(), "err": self.err.tolist(),
                "n": self.n.tolist(), "width_decades": self.width, "note": self.note}


def log_noise(t, R):
    """Robust estimate of the scatter of ln R about a smooth curve (no sigma given).

    Each interior point is compared with the straight line (in ln t) through its two
    neighbours; the scaled median absolute deviation of these differences, divided by the
    factor the interpolation inflates the noise by, estimates sigma(ln R).
    """
    x, y = np.log(np.asarray(t, float)), np.log(np.asarray(R, float))
    if x.size < 3:
        return np.nan
    h1, h2 = x[1:-1] - x[:-2], x[2:] - x[1:-1]
    a, b = h2 / (h1 + h2), h1 / (h1 + h2)
    e = (y[1:-1] - (a * y[:-2] + b * y[2:])) / np.sqrt(1.0 + a * a + b * b)
    mad = 1.4826 * np.median(np.abs(e - np.median(e)))
    return float(mad) if mad > 0 else float(np.sqrt(np.mean(e * e)))


def _line(x, y, w):
    sw = w.sum()
    xm, ym = (w * x).sum() / sw, (w * y).sum() / sw
    sxx = (w * (x - xm) ** 2).sum()
    b = (w * (x - xm) * (y - ym)).sum() / sxx
    return ym - b * xm, b, 1.0 / np.sqrt(sxx)


DEFAULT_WIDTH = 0.3   # decades: narrow enough to see BCK's slope fall, wide enough to average


def auto_width(t, min_points=5, default=DEFAULT_WIDTH):
    """The local-slope width (decades) for times ``t``: ``default`` when the curve is
    dense enough, else wide enough that a window holds about ``min_points`` points at the
    curve's mean density in ln t (rounded up to 0.05 decade), at most the whole span."""
    x = np.log10(np.asarray(t, float))
    span = float(x[-1] - x[0]) if x.size else 0.0
    if x.size < 2 or span <= 0:
        return default
    need = min_points * span / (x.size - 1)
    if need <= default:
        return default
    return float(min(np.ceil(need / 0.05 - 1e-9) * 0.05, span))


def local_slope(t, R, sigma=None, width=None, min_points=5):
    """Local slope d ln R / d ln t with 1-sigma errors.

    Parameters
    ----------
    t, R, sigma : arrays (validated by the caller); sigma is the error of R.  Without sigma
        the scatter of ln R is estimated from the data (:func:`log_noise`).
    width : window width in decades of t; estimates are made every width/2 decades.
        None (default): 0.3 decades, widened for a sparse curve (:func:`auto_width`).
    min_points : windows holding fewer points are skipped.

    ``LocalSlope.note`` says why the width was widened, how many windows were skipped,
    or why no estimate could be made.
    """
    t, R = np.asarray(t, float), np.asarray(R, float)
    notes = []
    if width is None:
        width = auto_width(t, min_points)
        if width > DEFAULT_WIDTH:
            notes.append(f"widened from {DEFAULT_WIDTH:g} to {width:g} decades so that a "
                         f"window holds about {min_points} of the {t.size} points")
    else:
        width = float(width)
        if not (np.isfinite(width) and width > 0):
            from shockbase.errors import InputError

            raise InputError(f"the local-slope width must be a positive number of decades, "
                             f"got {width!r}")
    x, y = np.log(t), np.log(R)
    e = np.array([])
    if x.size < min_points:
        return LocalSlope(e, e, e, e.astype(int), width,
                          f"the curve has {x.size} points; a local slope needs "
                          f"{min_points} in a window")
    if sigma is None:
        s = log_noise(t, R)
        s = s if np.isfinite(s) and s > 0 else 1.0
        sl = np.full_like(x, s)
    else:
        sl = np.asarray(sigma, float) / R
    w = 1.0 / sl**2
    h = 0.5 * width * LN10
    if x[-1] - x[0] < 1e-12:
        return LocalSlope(e, e, e, e.astype(int), width, "all points at one time")
    centres = np.arange(x[0] + h, x[-1] - h + 1e-9, h) if x[-1] - x[0] > 2 * h else \
        np.array([0.5 * (x[0] + x[-1])])
    out_t, out_s, out_e, out_n = [], [], [], []
    most = 0
    for c in centres:
        m = np.abs(x - c) <= h + 1e-12
        most = max(most, int(m.sum()))
        if m.sum() < min_points or np.ptp(x[m]) == 0:
            continue
        _, b, eb = _line(x[m], y[m], w[m])
        out_t.append(np.exp(c))
        out_s.append(b)
        out_e.append(eb)
        out_n.append(int(m.sum()))
    skipped = centres.size - len(out_t)
    if not out_t:
        notes.append(f"no {width:g}-decade window holds {min_points} points (at most "
                     f"{most}); widen it (slope_width, shock fit --slope-width) or leave "
                     "it automatic")
    elif skipped:
        notes.append(f"{skipped} of {centres.size} windows held fewer than {min_points} "
                     "points and were skipped")
    return LocalSlope(np.array(out_t), np.array(out_s), np.array(out_e),
                      np.array(out_n, dtype=int), width, "; ".join(notes))


@dataclass(frozen=True)
class Window:
    """A proposed fit window.

    Fields: ``t_min``, ``t_max`` its edges (t's unit, data points); ``label`` "all",
    "power-law", "early" or "late"; ``reason`` one line saying why it is proposed."""

    t_min: float
    t_max: float
    label: str
    reason: str

    @property
    def spec(self) -> str:
        return f"{self.t_min:.6g}:{self.t_max:.6g}"

    def to_dict(self):
        return {"t_min": self.t_min, "t_max": self.t_max, "label": self.label,
                "reason": self.reason}


def _power_chi2(x, y, w):
    a, b, _ = _line(x, y, w)
    resid = y - a - b * x
    return float(np.sum(w * resid ** 2)), b, resid


def propose_windows(t, R, sigma=None, n_edges=16, min_points=6, min_decades=0.3,
                    p_accept=0.01):
    """Propose fit windows for a curve.

    * ``all``: the whole curve;
    * ``power-law``: the widest window (in decades, edges on a log grid snapped to data
      points) over which a single free power law is statistically acceptable
      (chi-square p-value > ``p_accept``, sigma from the data or estimated, and the runs
      test of its residuals p > ``p_accept``: :mod:`fitting.gof`);
    * ``early`` / ``late``: if the widest power-law window leaves out at least
      ``min_decades`` decades on either side, the ranges before and after it.
    """
    t, R = np.asarray(t, float), np.asarray(R, float)
    x, y = np.log(t), np.log(R)
    out = [Window(float(t[0]), float(t[-1]), "all", "the whole curve")]
    if x.size < min_points + 1:
        return out
    if sigma is None:
        s = log_noise(t, R)
        s = s if np.isfinite(s) and s > 0 else 1.0
        w = np.full_like(x, 1.0 / s**2)
    else:
        w = (R / np.asarray(sigma, float)) ** 2
    edges = np.unique(np.searchsorted(x, np.linspace(x[0], x[-1], n_edges), side="left"))
    edges = np.clip(edges, 0, x.size - 1)
    best = None
    for i, lo in enumerate(edges):
        for hi in edges[i + 1:]:
            n = hi - lo + 1
            if n < min_points:
                continue
            span = x[hi] - x[lo]
            if best is not None and span <= best[0]:
                continue
            chi2, b, resid = _power_chi2(x[lo:hi + 1], y[lo:hi + 1], w[lo:hi + 1])
            p = stats.chi2.sf(chi2, n - 2)
            # the verdict's own test too, so that a proposed window is one it accepts
            if p > p_accept and runs_test(resid).p > p_accept:
                best = (span, lo, hi, b, p)
    if best is None:
        return out
    span, lo, hi, b, p = best
    out.append(Window(float(t[lo]), float(t[hi]), "power-law",
                      f"widest window where one power law fits (slope {b:.3f}, p = {p:.2g}, "
                      f"{span / LN10:.2f} decades)"))
    if (x[lo] - x[0]) / LN10 >= min_decades and lo + 1 >= min_points:
        out.append(Window(float(t[0]), float(t[lo]), "early", "before the power-law window"))
    if (x[-1] - x[hi]) / LN10 >= min_decades and x.size - hi >= min_points:
        out.append(Window(float(t[hi]), float(t[-1]), "late", "after the power-law window"))
    return out
