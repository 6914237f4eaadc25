"""Bootstrap parameter intervals for a fitted model (to compare with covariance errors).

The covariance-matrix errors of :class:`fitting.ModelFit` assume a model linear in its
parameters near the optimum and Gaussian errors.  :func:`bootstrap` re-fits resampled data:

* ``"residual"``: the normalised residuals are resampled with replacement and added back to
  the best fit (keeps the empirical error distribution, assumes it is the same everywhere);
* ``"parametric"``: new Gaussian noise with the data's sigma (or the fit's rms) is added to
  the best fit;
* ``"pairs"``: points (t, R, sigma) are resampled with replacement.

Each refit starts from the best-fit parameters.  The seed is explicit.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np

from shockbase.errors import InputError

__all__ = ["BootstrapResult", "bootstrap"]


@dataclass
class BootstrapResult:
    """Bootstrap intervals of one fit's parameters (each in the unit of its parameter).

    Fields: ``params`` name -> (median, 16th percentile, 84th percentile, std) of the
    refits; ``samples`` name -> array of the refitted values; ``n_boot`` refits asked;
    ``n_failed`` refits that did not converge or raised (``failures``: their distinct
    messages); ``method`` "residual", "parametric" or "pairs"; ``seconds`` wall time
    (s); ``n_warned`` refits during which the minimiser warned (``warnings``: the
    distinct messages)."""

    params: dict
    samples: dict
    n_boot: int
    n_failed: int
    method: str
    seconds: float
    n_warned: int = 0
    warnings: tuple = ()
    failures: tuple = ()

    def interval(self, name):
        """(lo, hi) = 16th and 84th percentiles: the bootstrap 68 % interval."""
        _, lo, hi, _ = self.params[name]
        return lo, hi


def bootstrap(fit, n_boot=200, method="residual", seed=0) -> BootstrapResult:
    """Bootstrap the parameters of a :class:`fitting.ModelFit` (from ``fit_model`` or
    ``compare_models``) by refitting ``n_boot`` resampled datasets."""
    if method not in ("residual", "parametric", "pairs"):
        raise InputError(f"method must be 'residual', 'parametric' or 'pairs', got {method!r}")
    if int(n_boot) < 2:
        raise InputError(f"n_boot must be at least 2, got {n_boot!r}")
    rng = np.random.default_rng(seed)
    res = fit.lmfit_result
    model = fit.model
    start = res.params.copy()
    t = fit.t
    space = fit.space
    data = np.log(fit.R) if space == "log" else fit.R
    best = data - fit.residual
    weights = res.weights
    kw = {}
    if fit.lam is not None:
        kw["lam"] = fit.lam
    scale = None
    if weights is None:
        scale = float(np.sqrt(fit.chisqr / max(fit.dof, 1)))
    names = [k for k, p in start.items() if p.vary and not p.expr]
    samples = {k: [] for k in names}
    failed = warned = 0
    msgs, fails = set(), set()
    t0 = time.perf_counter()
    n = t.size
    for _ in range(int(n_boot)):
        if method == "residual":
            z = rng.choice(fit.norm_residual, size=n, replace=True)
            y = best + (z / weights if weights is not None else z * scale)
            tt, ww, kk = t, weights, kw
        elif method == "parametric":
            z = rng.standard_normal(n)
            y = best + (z / weights if weights is not None else z * scale)
            tt, ww, kk = t, weights, kw
        else:
            idx = np.sort(rng.integers(0, n, size=n))
            tt, y = t[idx], data[idx]
            ww = None if weights is None else weights[idx]
            kk = {k: np.asarray(v)[idx] for k, v in kw.items()}
        # a resampled dataset may drive the minimiser into trouble; each refit's
        # warnings and failures are counted and reported, not shown 200 times
        try:
            with warnings.catch_warnings(record=True) as caught, \
                    np.errstate(over="ignore", under="ignore"):
                warnings.simplefilter("always")
                r = model.fit(y, start.copy(), weights=ww, t=tt, **kk)
            if caught:
                warned += 1
                for w in caught:
                    msgs.add(f"{w.category.__name__}: {w.message}")
            if not r.success:
                failed += 1
                fails.add(str(r.message))
                continue
            for k in names:
                samples[k].append(r.params[k].value)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            failed += 1
            fails.add(f"{type(exc).__name__}: {exc}")
    seconds = time.perf_counter() - t0
    out, arrs = {}, {}
    for k in names:
        a = np.asarray(samples[k], float)
        arrs[k] = a
        if a.size:
            lo, med, hi = np.percentile(a, [15.865, 50, 84.135])
            out[k] = (float(med), float(lo), float(hi), float(a.std(ddof=1)))
        else:
            out[k] = (np.nan,) * 4
    return BootstrapResult(out, arrs, int(n_boot), failed, method, seconds, warned,
                           tuple(sorted(msgs)), tuple(sorted(fails)))
