"""How the figures fit their curves (one policy, stated in the report).

Fits are weighted least squares in ln R (fitting.compare_models) with sigma = the
standard error over the realisations, taken at face value. A point whose standard error
is zero or undefined (e.g. a sample before the impulse met any bead, identical in every
realisation) cannot be weighted and is left out of the fit; the report says how many.
An ensemble of a single realisation has no standard error and is fitted unweighted.

Samples of one realisation are correlated in time, so chi-square per degree of freedom
is far below 1 and the covariance errors understate nothing but also mean little on
their own: the figures quote them as the fit's statistical error.
"""
from __future__ import annotations

import numpy as np

import fitting

from .figure import fmt

POLICY = ("weighted least squares in ln R with sigma = the standard error over the "
          "realisations (no floor); points with zero or undefined standard error are left "
          "out of weighted fits; a single realisation is fitted unweighted")


def fit(t, R, err, models, window, d=2):
    """compare_models on the finite, positive points of (t, R) with the figure policy;
    returns (Comparison, number of points in the window left out for want of an error)."""
    t = np.asarray(t, float)
    R = np.asarray(R, float)
    ok = np.isfinite(R) & (R > 0)
    sig = None
    dropped = 0
    if err is not None:
        err = np.asarray(err, float)
        has = np.isfinite(err) & (err > 0)
        if np.any(has & ok):
            lo, hi = window
            inside = (t >= lo) & (t <= hi)
            dropped = int(np.sum(ok & ~has & inside))
            ok &= has
            sig = err[ok]
    # the figures read parameters only: no BCK-vs-t^{1/3} side fits on other windows
    return fitting.compare_models(t[ok], R[ok], sig, models=models, window=window,
                                  d=d, head_to_head=False), dropped


def exponent_text(t, R, err, window, d=2) -> str:
    """The exponent alpha of a power law R ~ t^alpha fitted (:func:`fit`) on `window`
    (t_lo, t_hi), as report text "alpha ± its standard error"."""
    f, _ = fit(t, R, err, ("power",), window, d=d)
    return fmt(f[0].value("alpha"), f[0].stderr("alpha"))


def late_window(t_clean_end):
    """The late fit window: the one and a half decades that end at the last clean sample
    (the last one before the front passes PERIODIC_FRACTION box, or the end of the
    run)."""
    return t_clean_end / 30.0, t_clean_end
