"""What accuracy costs in time: covariance-matrix errors versus bootstrap errors.

Fits the bundled SYNTHETIC experiment-like curves (16 mm ball: crossover model; 8 mm ball:
BCK model) and a synthetic pure-BCK series with known truth, then reports for each
parameter the 68 % interval from (i) lmfit's covariance matrix, value +- stderr, and
(ii) residual, parametric and pairs bootstrap (16th-84th percentiles), with the wall time
each took.  Prints a markdown table (pasted into docs/fitting.md).

    .venv/bin/python benchmarks/fitting_errors.py [--n-boot 200] [--seed 0]

emcee is not a dependency of the project, so MCMC intervals are not part of this table.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import fitting


def _cases():
    out = []
    for p in fitting.bundled_datasets():
        c = fitting.load_curve(p)
        if p.stem.endswith("16mm"):
            out.append((f"{c.name} (synthetic)", "crossover", c.t, c.R, c.sigma, None))
        if p.stem.endswith("8mm"):
            out.append((f"{c.name} (synthetic)", "bck", c.t, c.R, c.sigma, None))
    t = np.logspace(0, 4, 50)
    truth = {"R0": 3.0, "t0": 2.0}
    R = fitting.bck(t, **truth) * np.exp(0.02 * np.random.default_rng(1).standard_normal(50))
    out.append(("pure BCK, 4 decades, 2 % noise", "bck", t, R, 0.02 * R, truth))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-boot", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rows = []
    for label, model, t, R, s, truth in _cases():
        t0 = time.perf_counter()
        fit = fitting.fit_model(model, t, R, s)
        dt = time.perf_counter() - t0
        free = [k for k in fit.params if k not in fit.fixed]
        for k in free:
            v, e = fit.params[k]
            tr = "" if truth is None else f"{truth[k]:.4g}"
            rows.append((label, model, "covariance", k, f"{v:.4g} +- {e:.2g}",
                         f"[{v - e:.4g}, {v + e:.4g}]", tr, f"{dt * 1e3:.1f} ms"))
        for method in ("residual", "parametric", "pairs"):
            b = fitting.bootstrap(fit, n_boot=args.n_boot, method=method, seed=args.seed)
            for k in free:
                med, lo, hi, sd = b.params[k]
                tr = "" if truth is None else f"{truth[k]:.4g}"
                rows.append((label, model, f"bootstrap-{method} ({args.n_boot})", k,
                             f"{med:.4g} (sd {sd:.2g})", f"[{lo:.4g}, {hi:.4g}]", tr,
                             f"{b.seconds:.2f} s" + (f", {b.n_failed} failed"
                                                     if b.n_failed else "")))
    head = ("dataset", "model", "method", "parameter", "estimate", "68 % interval", "truth",
            "time")
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join("---" for _ in head) + "|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
