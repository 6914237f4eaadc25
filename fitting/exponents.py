"""Local exponents of an ensemble, with error bars from the spread between realisations,
and the test between a constant exponent and one that decays like 1/(2 ln t).

Samples of one realisation are correlated in time (each run is a smooth curve), so a
chi-square over the ensemble mean understates the error of a slope. Here each run's
slope d ln Y / d ln t is fitted on its own in each window (least squares in ln t), and
the error of the ensemble's slope is the standard error of those per-run slopes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shockbase.errors import InputError

__all__ = ["EnsembleSlopes", "ensemble_local_exponents", "decay_test", "DecayTest"]


@dataclass(frozen=True)
class EnsembleSlopes:
    """Local exponents d ln Y / d ln t of an ensemble, per window.

    Fields: ``t`` the window's geometric centre and ``lo``/``hi`` its edges (t's unit);
    ``slope`` the mean slope over the runs (dimensionless) and ``err`` its standard
    error (ddof = 1; NaN for one run); ``runs`` the per-run slopes (n_windows, n_runs);
    ``n`` the number of samples in each window."""

    t: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    slope: np.ndarray
    err: np.ndarray
    runs: np.ndarray
    n: np.ndarray

    def to_dict(self):
        return {k: np.asarray(getattr(self, k)).tolist()
                for k in ("t", "lo", "hi", "slope", "err", "n")}


def ensemble_local_exponents(t, Y, per_decade=2, t_min=None, t_max=None, min_points=3):
    """Slopes of ln Y against ln t in windows of 1/per_decade decades (half decades by
    default) between t_min and t_max, for each run (rows of Y, shape (n_runs, n_t)) and
    their mean and standard error. Windows holding fewer than `min_points` samples, or
    where a run has a non-positive value, are left out."""
    t = np.asarray(t, float)
    Y = np.atleast_2d(np.asarray(Y, float))
    if Y.shape[1] != t.size:
        raise InputError(f"Y must have one column per time ({t.size}), got shape {Y.shape}")
    if per_decade <= 0:
        raise InputError(f"per_decade must be positive, got {per_decade}")
    lo_t = t[t > 0].min() if t_min is None else float(t_min)
    hi_t = t.max() if t_max is None else float(t_max)
    k0 = np.floor(np.log10(lo_t) * per_decade + 1e-9)
    k1 = np.ceil(np.log10(hi_t) * per_decade - 1e-9)
    out = {k: [] for k in ("t", "lo", "hi", "slope", "err", "runs", "n")}
    for k in np.arange(k0, k1):
        lo, hi = 10 ** (k / per_decade), 10 ** ((k + 1) / per_decade)
        lo, hi = max(lo, lo_t), min(hi, hi_t)
        m = (t >= lo * (1 - 1e-12)) & (t <= hi * (1 + 1e-12))
        if m.sum() < min_points or not np.all(Y[:, m] > 0):
            continue
        x = np.log(t[m])
        xc = x - x.mean()
        slopes = (np.log(Y[:, m]) @ xc) / (xc @ xc)
        out["t"].append(np.sqrt(lo * hi))
        out["lo"].append(lo)
        out["hi"].append(hi)
        out["slope"].append(slopes.mean())
        out["err"].append(slopes.std(ddof=1) / np.sqrt(len(slopes)) if len(slopes) > 1
                          else np.nan)
        out["runs"].append(slopes)
        out["n"].append(int(m.sum()))
    n_runs = Y.shape[0]
    return EnsembleSlopes(*(np.array(out[k]) for k in ("t", "lo", "hi", "slope", "err")),
                          np.array(out["runs"]).reshape(-1, n_runs), np.array(out["n"]))


@dataclass(frozen=True)
class DecayTest:
    """1/beta = c0 + c1 ln t fitted to local exponents beta(t) (weighted by their errors):
    a constant exponent (a new power law) has c1 = 0; a momentum that grows like
    P^2 = P0^2 + C ln(R/R0) (a shell pushed by a hot core, R ~ t^(1/3)) has beta ->
    1/(2 ln(t/t1)), i.e. c1 -> 2. ``z_const`` = c1 / err, ``z_log`` = (c1 - 2) / err:
    how many standard errors each hypothesis lies from the data; ``chi2_const`` and
    ``chi2_log`` the chi-square of beta(t) under each (a constant fitted; c0 fitted with
    c1 = 2), with ``dof`` degrees of freedom each (n - 1).

    Fields ``c0``, ``c1`` and the 1-sigma ``c1_err`` are dimensionless (ln t with t in
    the caller's unit: c0 depends on it, c1 does not)."""

    c0: float
    c1: float
    c1_err: float
    z_const: float
    z_log: float
    chi2_const: float
    chi2_log: float
    dof: int


def decay_test(t, beta, err) -> DecayTest:
    t, beta, err = (np.asarray(a, float) for a in (t, beta, err))
    ok = np.isfinite(beta) & np.isfinite(err) & (err > 0) & (beta > 0)
    if ok.sum() < 3:
        raise InputError("the decay test needs at least three positive local exponents "
                         "with errors")
    t, beta, err = t[ok], beta[ok], err[ok]
    y = 1.0 / beta
    ey = err / beta ** 2                      # error of 1/beta
    x = np.log(t)
    w = 1.0 / ey ** 2
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    c0, c1 = cov @ (A.T @ (w * y))
    c1_err = float(np.sqrt(cov[1, 1]))
    bw = 1.0 / err ** 2
    b0 = np.sum(bw * beta) / np.sum(bw)
    chi2_const = float(np.sum(bw * (beta - b0) ** 2))
    c0_log = np.sum(w * (y - 2.0 * x)) / np.sum(w)
    chi2_log = float(np.sum(bw * (beta - 1.0 / (c0_log + 2.0 * x)) ** 2))
    return DecayTest(float(c0), float(c1), c1_err, float(c1 / c1_err),
                     float((c1 - 2.0) / c1_err), chi2_const, chi2_log, int(ok.sum() - 1))
