"""Joint fit of several curves R(t; Lambda) to the ambient-temperature scaling form
R = t^{1/3} f(t Lambda^{3/2}) and the scaled data for a collapse plot."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shockbase.errors import InputError

from ._validate import check_curve
from .compare import ModelFit, fit_model
from .models import make_model

__all__ = ["Collapse", "collapse_curves", "crossover_time", "crossover_exponent",
           "collapse_spread", "best_collapse_exponent"]


@dataclass
class Collapse:
    """A data collapse of curves at several ambient strengths.

    Fields: ``fit`` (a ModelFit of the ambient model on all points); per curve the
    scaled data ``x`` = t Lambda^{3/2} (dimensionless when t is in t_c and Lambda in
    1/t_c^{2/3}) and ``y`` = R t^{-1/3} (R's unit per t's unit^{1/3}), lists of arrays;
    ``lams`` the Lambda of each curve."""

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
        raise InputError("curves is empty; pass a list of (t, R, sigma, Lambda)")
    ts, Rs, ss, ls, xs, ys, lams = [], [], [], [], [], [], []
    has_sigma = {c[2] is not None for c in curves}
    if len(has_sigma) > 1:
        raise InputError("either every curve has sigma or none does")
    for i, (t, R, s, lam) in enumerate(curves):
        t, R, s = check_curve(t, R, s)
        lam = float(lam)
        if not (np.isfinite(lam) and lam > 0):
            raise InputError(f"Lambda of curve {i} must be positive and finite, got {lam!r}")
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


# ---- crossover times and the collapse exponent --------------------------------------
def crossover_time(t, R, t_ref, R_ref, ratio=0.8, t_min=None):
    """First time at which ``R(t) / R_ref(t) < ratio`` (log-log interpolated between the
    samples that bracket the crossing), or NaN if R never falls that far.

    t, R : one curve R(t) (e.g. the I-cloud radius at ambient temperature Lambda).
    t_ref, R_ref : the reference curve (Lambda = 0), interpolated in log-log at t; it
        must cover t (times outside it are ignored).
    t_min : ignore t < t_min (an early transient before either curve is regular).
    Units: whatever t and R are in (the toolkit's: t_c and diameters).
    """
    t, R = np.asarray(t, float), np.asarray(R, float)
    t_ref, R_ref = np.asarray(t_ref, float), np.asarray(R_ref, float)
    if not 0 < ratio < 1:
        raise InputError(f"ratio must lie in (0, 1), got {ratio!r}")
    ok = (np.isfinite(t) & np.isfinite(R) & (t > 0) & (R > 0)
          & (t >= t_ref.min()) & (t <= t_ref.max()))
    if t_min is not None:
        ok &= t >= t_min
    t, R = t[ok], R[ok]
    if t.size < 2:
        return np.nan
    ref = np.exp(np.interp(np.log(t), np.log(t_ref), np.log(R_ref)))
    q = np.log(R / ref) - np.log(ratio)           # > 0 before the crossing
    below = np.flatnonzero(q < 0)
    if below.size == 0 or below[0] == 0:
        return np.nan if below.size == 0 else float(t[0])
    i = below[0]
    w = q[i - 1] / (q[i - 1] - q[i])
    return float(np.exp(np.log(t[i - 1]) + w * (np.log(t[i]) - np.log(t[i - 1]))))


def crossover_exponent(lams, t_x, t_x_err=None):
    """Slope b and its standard error of ln t_x = c + b ln Lambda (the paper predicts
    b = -3/2). t_x_err: standard errors of t_x (weights 1/(err/t_x)^2); without them an
    unweighted fit whose error comes from the residuals. NaN entries are dropped; needs
    at least two (three for an error without t_x_err). Returns (b, b_err)."""
    lams, t_x = np.asarray(lams, float), np.asarray(t_x, float)
    ok = np.isfinite(t_x) & (t_x > 0) & np.isfinite(lams) & (lams > 0)
    if t_x_err is not None:
        t_x_err = np.asarray(t_x_err, float)
        ok &= np.isfinite(t_x_err) & (t_x_err > 0)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y = np.log(lams[ok]), np.log(t_x[ok])
    if t_x_err is not None:
        w = (t_x[ok] / t_x_err[ok]) ** 2
    else:
        w = np.ones_like(x)
    X = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    c, b = cov @ (X.T @ (w * y))
    if t_x_err is None:
        dof = x.size - 2
        if dof < 1:
            return float(b), np.nan
        s2 = float(np.sum(w * (y - c - b * x) ** 2) / dof)
        return float(b), float(np.sqrt(cov[1, 1] * s2))
    return float(b), float(np.sqrt(cov[1, 1]))


def collapse_spread(a, curves, n_grid=30, min_overlap=1.0):
    """Spread of ln(R t^{-1/3}) across curves at common x = ln t + a ln Lambda: the mean
    over a grid of the standard deviation across curves (0 for a perfect collapse).
    curves: list of (Lambda, t, R). inf when the curves overlap by less than
    `min_overlap` in x (natural-log units)."""
    xs, ys = [], []
    for lam, t, R in curves:
        t, R = np.asarray(t, float), np.asarray(R, float)
        ok = np.isfinite(R) & (R > 0) & (t > 0)
        xs.append(np.log(t[ok]) + a * np.log(lam))
        ys.append(np.log(R[ok]) - np.log(t[ok]) / 3)
    lo, hi = max(x.min() for x in xs), min(x.max() for x in xs)
    if hi - lo < min_overlap:
        return np.inf
    g = np.linspace(lo, hi, n_grid)
    yg = np.vstack([np.interp(g, x, y) for x, y in zip(xs, ys)])
    return float(np.mean(np.std(yg, axis=0)))


def best_collapse_exponent(curves, bounds=(0.5, 3.0)):
    """The exponent a minimising `collapse_spread` (the paper: a = 3/2) and that spread."""
    from scipy.optimize import minimize_scalar
    if len(curves) < 2:
        raise InputError("a collapse needs at least two curves")
    res = minimize_scalar(lambda a: min(collapse_spread(a, curves), 1e300), bounds=bounds,
                          method="bounded")
    return float(res.x), float(res.fun)
