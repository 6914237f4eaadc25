"""Does a fitted model describe its window, and are its parameters determined?

Two questions a verdict needs answered before it names a winner:

* **Goodness of fit** (:func:`goodness_of_fit`): the residuals of a model that describes
  the data are independent scatter.  Systematic residuals (the data bending away from the
  model) come in long runs of one sign, which the Wald-Wolfowitz runs test detects
  whatever the errors are (:func:`runs_test`, exact null distribution, lower tail: too
  few runs).  When the errors sigma_R are real errors, the chi-square of the fit is also
  tested (upper tail of chi^2 with n - k degrees of freedom).  A model *fits* when no
  test rejects it at level ``p_min`` (0.01).
* **Identification** (:func:`identification`): the covariance of a fit says whether the
  data determine its parameters.  A parameter is *not identified* when its error could
  not be estimated, when it sits at a bound, when it is a positive scale (lower bound 0:
  R0, t0, A, tc, xc) whose 1-sigma error exceeds its value, or when two parameters are
  correlated beyond ``max_correl`` (0.999: the data fix only a combination of them).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

__all__ = ["RunsTest", "runs_test", "GoodnessOfFit", "goodness_of_fit", "identification",
           "P_MIN", "MAX_CORREL"]

P_MIN = 0.01        # level of the goodness-of-fit tests
MAX_CORREL = 0.999  # |correlation| beyond which two parameters are not separately known
_EXACT_MAX = 2000   # exact runs distribution up to this many residuals, normal beyond


@dataclass(frozen=True)
class RunsTest:
    """Wald-Wolfowitz runs test of the signs of residuals (in time order).

    Fields: ``runs`` observed runs; ``expected`` their mean 1 + 2 n+ n- / n under
    independence; ``n_plus``, ``n_minus`` positive and negative residuals (zeros are
    dropped); ``p`` the lower-tail p-value P(runs <= observed), exact for n <= 2000."""

    runs: int
    expected: float
    n_plus: int
    n_minus: int
    p: float


def runs_test(residual) -> RunsTest:
    """Runs test of ``residual`` (any sequence, in time order; zeros dropped).

    With residuals of one sign only the test cannot be made and p = 1 (a least-squares
    fit with a free amplitude always leaves both signs)."""
    s = np.sign(np.asarray(residual, float))
    s = s[s != 0]
    n1, n2 = int(np.sum(s > 0)), int(np.sum(s < 0))
    n = n1 + n2
    runs = 1 + int(np.sum(s[1:] != s[:-1])) if n else 0
    if n1 == 0 or n2 == 0:
        return RunsTest(runs, float(runs), n1, n2, 1.0)
    mean = 1.0 + 2.0 * n1 * n2 / n
    if n <= _EXACT_MAX:
        # P(R = 2k) = 2 C(n1-1, k-1) C(n2-1, k-1) / C(n, n1) and
        # P(R = 2k+1) = [C(n1-1, k-1) C(n2-1, k) + C(n1-1, k) C(n2-1, k-1)] / C(n, n1)
        # in exact integers, so the tail is right even where it is 1e-300
        c = math.comb
        count = 0
        for r in range(2, runs + 1):
            k = r // 2
            if r % 2 == 0:
                count += 2 * c(n1 - 1, k - 1) * c(n2 - 1, k - 1)
            else:
                count += c(n1 - 1, k - 1) * c(n2 - 1, k) + c(n1 - 1, k) * c(n2 - 1, k - 1)
        p = min(1.0, count / c(n, n1))
    else:
        var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0))
        p = float(stats.norm.cdf((runs + 0.5 - mean) / math.sqrt(var)))
    return RunsTest(runs, mean, n1, n2, float(p))


@dataclass(frozen=True)
class GoodnessOfFit:
    """Whether one fitted model describes its window.

    Fields: ``runs`` (:class:`RunsTest` of the residuals); ``p_chi2`` the chi-square
    p-value (upper tail, chi^2 with ``dof`` degrees of freedom) or None when the errors
    were not taken as real (no sigma, or sigma from fewer than 5 realisations);
    ``p_min`` the level; ``fits`` True when no test rejects; ``reason`` one line saying
    what was tested and, if it does not fit, which test rejected."""

    runs: RunsTest
    p_chi2: float | None
    dof: int
    p_min: float
    fits: bool
    reason: str

    def to_dict(self):
        return {"fits": self.fits, "reason": self.reason, "p_min": self.p_min,
                "runs": self.runs.runs, "runs_expected": self.runs.expected,
                "p_runs": self.runs.p, "p_chi2": self.p_chi2, "dof": self.dof}


def goodness_of_fit(residual, chisqr, dof, test_chi2, p_min=P_MIN) -> GoodnessOfFit:
    """Goodness of fit from the residuals (time order) and chi^2 (module docstring).

    ``test_chi2``: the errors are real 1-sigma errors, so chi^2 is tested too."""
    rt = runs_test(residual)
    p_chi2 = float(stats.chi2.sf(chisqr, dof)) if (test_chi2 and dof > 0) else None
    bad = []
    if rt.p < p_min:
        bad.append(f"residual runs {rt.runs} (expected {rt.expected:.1f}), p = {rt.p:.2g}")
    if p_chi2 is not None and p_chi2 < p_min:
        bad.append(f"chi2 = {chisqr:.4g} for {dof} dof, p = {p_chi2:.2g}")
    if bad:
        reason = "systematic residuals: " + "; ".join(bad)
    else:
        reason = f"runs test p = {rt.p:.2g}" + (
            f", chi2 p = {p_chi2:.2g}" if p_chi2 is not None else "")
    return GoodnessOfFit(rt, p_chi2, int(dof), float(p_min), not bad, reason)


def identification(params, correl, bounds, max_correl=MAX_CORREL) -> list[str]:
    """Reasons why the parameters of a fit are not identified (empty: identified).

    ``params``: name -> (value, stderr) of the varying parameters; ``correl``:
    (a, b) -> correlation; ``bounds``: name -> (min, max)."""
    out = []
    for name, (v, e) in params.items():
        lo, hi = bounds.get(name, (-np.inf, np.inf))
        tol = 1e-6 * max(1e-3, abs(v))
        if (np.isfinite(lo) and v - lo <= tol) or (np.isfinite(hi) and hi - v <= tol):
            out.append(f"{name} at its bound ({v:.4g})")
        elif not math.isfinite(e):
            out.append(f"{name} has no error estimate")
        elif lo == 0 and v > 0 and e > v:
            out.append(f"{name} = {v:.3g} +- {e:.2g} (relative error {e / v:.2g} > 1)")
    for (a, b), r in correl.items():
        if abs(r) > max_correl:
            out.append(f"{a}/{b} correlation {r:+.4f}")
    return out
