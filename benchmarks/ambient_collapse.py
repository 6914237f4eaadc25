"""Ambient temperature: which exponent a collapses R_I t^(-1/3) against t Lambda^a?

    python benchmarks/ambient_collapse.py [--box 100] [--t-end 3000] [--seeds 1 2]

The paper's argument (rim speed ~ t^(-2/3) meets the thermal speed Lambda v0) gives
t_x ~ Lambda^(-3/2) (t_x the crossover time), i.e. a = 3/2. For each Lambda the I-cloud radius R_I(t)
(observable radius_I, mean over seeds) is put on y = ln(R_I t^(-1/3)) against
x = ln t + a ln Lambda; the spread of y across Lambda on a common x grid is minimised
over a. Prints the spread at a = 3/2 and the best a. Times in t_c, lengths in diameters.
"""
import argparse
import time

import numpy as np

from fitting import best_collapse_exponent, collapse_spread
from sim import Scene, run_ensemble


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--box", type=float, default=100.0)
    ap.add_argument("--t-end", type=float, default=3000.0)
    ap.add_argument("--lams", type=float, nargs="+", default=[0.2, 0.1, 0.05, 0.025])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    curves = []
    t0 = time.perf_counter()
    for lam in args.lams:
        s = Scene(name="amb", box=args.box, t_end=args.t_end, n_samples=40,
                  seeds=tuple(args.seeds), observables=("radius_I",),
                  effects={"ambient": {"lam": lam}})
        ens = run_ensemble(s, max_workers=min(2, len(args.seeds)))
        t, R = ens.t, ens.mean("radius_I")
        keep = (t >= 3.0) & (R < args.box / 3)
        curves.append((lam, t[keep], R[keep]))
        print(f"Lambda = {lam:g}: done ({time.perf_counter() - t0:.0f} s)", flush=True)
    best_a, best_spread = best_collapse_exponent(curves)
    grid = np.linspace(0.8, 2.2, 15)
    print("| a | collapse spread (mean sd of ln R_I t^-1/3) |")
    print("|---:|---:|")
    for a in grid:
        print(f"| {a:.1f} | {collapse_spread(a, curves):.4f} |")
    print(f"\nbest a = {best_a:.3f} (spread {best_spread:.4f}); a = 1.5 gives "
          f"{collapse_spread(1.5, curves):.4f}; box {args.box:g}, t <= {args.t_end:g} t_c, "
          f"Lambda = {args.lams}, seeds {args.seeds}")


if __name__ == "__main__":
    main()
