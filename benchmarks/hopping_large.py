"""Hopping at the paper's size: local exponent of R(t) against t for several v0.

    python benchmarks/hopping_large.py [--v0 1 10 100] [--seed 1] [--box 1000]
                                       [--t-end 1e6] [--out FILE]

Scene: L = 1000, phi = 0.2, r = 0.1, delta = 1e-4 (absolute, so v0 enters through
delta/v0), kappa = 0.2, hopping tested for a particle after each of its own collisions
(scope "particle", every 1), t to 1e6 t_c. This is the per-particle schedule, not the
paper's (all moving particles every 100 collisions, which figure 8 runs at paper scale;
its cost in docs/paper.md, "Paper scale: Fig. 8"); the two schedules give different
exponents (docs/effects.md). R is the mean distance of the moving
particles that have not hopped. Prints a markdown table of d ln R / d ln t per
half-decade and the number of particles removed.
"""
import argparse
import time

import numpy as np

from sim import Scene, run_scene


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--v0", type=float, nargs="+", default=[1.0, 10.0, 100.0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--t-end", type=float, default=1e6)
    ap.add_argument("--box", type=float, default=1000.0)
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    cols = {}
    t = None
    for v0 in args.v0:
        s = Scene(name="hop-large", box=args.box, v0=v0, t_end=args.t_end, n_samples=25,
                  seeds=(args.seed,), observables=("radius", "moving", "removed"),
                  effects={"hopping": {"kappa": 0.2, "every": 1, "scope": "particle"}})
        t0 = time.perf_counter()
        r = run_scene(s)
        wall = time.perf_counter() - t0
        t = r.t
        R = r.series["radius"]
        cols[v0] = (np.diff(np.log(R)) / np.diff(np.log(t)), r.series["removed"], wall,
                    r.meta["collisions"])
        print(f"v0 = {v0:g}: {wall:.1f} s, {r.meta['collisions']} collisions", flush=True)
    head = "| t/t_c | " + " | ".join(f"slope v0={v:g} | removed" for v in args.v0) + " |"
    lines = [head, "|---:|" + "---:|---:|" * len(args.v0)]
    for i in range(1, len(t) - 1, 2):
        row = [f"{t[i + 1]:.3g}"]
        for v in args.v0:
            sl, rem, _, _ = cols[v]
            row += [f"{sl[i]:.3f}", f"{int(rem[i + 1])}"]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    lines.append("wall s: " + ", ".join(f"v0={v:g}: {cols[v][2]:.1f}" for v in args.v0))
    table = "\n".join(lines)
    print(table)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(table + "\n")


if __name__ == "__main__":
    main()
