"""Joint fit of several curves R(t; Lambda) to the ambient-temperature scaling form
R = t^{1/3} f(t Lambda^{3/2}) and the scaled data for a collapse plot."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import check_curve
from .compare import ModelFit, fit_model
from .models import make_model

__all__ = ["Collapse", "collapse_curves"]


@dataclass
class Collapse:
    """``fit`` (a ModelFit of the ambient model on all points), per-curve scaled data
    ``x = t Lambda^{3/2}`` and ``y = R t^{-1/3}``, and ``lams``."""

    fit: ModelFit
    x: list
    y: list
    lams: list

    def f(self, x):
        """The fitted scaling function f(x) = A [1 + (x/xc)^s]^{(beta-1/3)/s}."""
        p = {k: v for k, (v, _) in self.fit.params.items()}
        x = np.asarray(x, float)
        return p["A"] * np.exp((p["beta"] - 1 / 3) / p["s"]
                               * np.logaddexp(0.0, p["s"] * np.log(x / p["xc"])))


def collapse_curves(curves, window=None, space="log"):
    """Fit ``ambient`` jointly to ``curves``: a list of (t, R, sigma_or_None, Lambda).

    Either all curves have sigma or none.  Returns a :class:`Collapse`.
    """
    if not curves:
        raise ValueError("curves is empty; pass a list of (t, R, sigma, Lambda)")
    ts, Rs, ss, ls, xs, ys, lams = [], [], [], [], [], [], []
    has_sigma = {c[2] is not None for c in curves}
    if len(has_sigma) > 1:
        raise ValueError("either every curve has sigma or none does")
    for i, (t, R, s, lam) in enumerate(curves):
        t, R, s = check_curve(t, R, s)
        lam = float(lam)
        if not (np.isfinite(lam) and lam > 0):
            raise ValueError(f"Lambda of curve {i} must be positive and finite, got {lam!r}")
        ts.append(t); Rs.append(R); ss.append(s); ls.append(np.full_like(t, lam))
        xs.append(t * lam**1.5); ys.append(R * t ** (-1 / 3)); lams.append(lam)
    t = np.concatenate(ts)
    o = np.argsort(t, kind="stable")
    t_all, R_all, lam_all = t[o], np.concatenate(Rs)[o], np.concatenate(ls)[o]
    s_all = None if ss[0] is None else np.concatenate(ss)[o]
    # identical times in different curves are fine for a joint fit: nudge them apart by a
    # relative 1e-12 so the single-curve sortedness check does not apply
    dup = np.flatnonzero(np.diff(t_all) <= 0)
    while dup.size:
        t_all[dup + 1] = np.nextafter(t_all[dup], np.inf) * (1 + 1e-12)
        dup = np.flatnonzero(np.diff(t_all) <= 0)
    fit = fit_model(make_model("ambient", space=space), t_all, R_all, s_all, window=window,
                    lam=lam_all)
    fit.name = "ambient"
    return Collapse(fit, xs, ys, lams)
