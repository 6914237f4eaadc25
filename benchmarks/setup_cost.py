"""What building a system of millions of particles costs, phase by phase: the random
sequential packing, the engine's overlap check (the pairs within reach, as the engine
does it, beside the nearest-neighbour search it replaced), the whole Engine
construction (ordering, cell lists, first predictions; with a warm kernel cache), and
one sample of the elastic blast's observables (`sim.observables.measure`, best of 3;
every particle is moving in the gas, as in the blast's hot core at late times).

    python benchmarks/setup_cost.py [--sizes 3:2e6,2:2e6] [--out FILE]

The gas at packing (area) fraction 0.2, unit rms speed; wall seconds of one process.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sim import Engine  # noqa: E402
from sim.core.engine import closest_overlapping_pair, closest_pair  # noqa: E402
from sim.initial import random_packing  # noqa: E402
from sim.observables import measure  # noqa: E402

BLAST = ("radius", "radius_rms", "radius_front", "moving", "radial_momentum", "energy",
         "collisions", "radial_profile")


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="3:2e6,2:2e6", help="DIM:N,... (default 3:2e6,2:2e6)")
    ap.add_argument("--out", default=None, help="also write the table (markdown) here")
    args = ap.parse_args(argv)
    rows = []
    for size in args.sizes.split(","):
        dim, n = int(size.split(":")[0]), int(float(size.split(":")[1]))
        box = (n * (math.pi / 4.0 if dim == 2 else math.pi / 6.0) / 0.2) ** (1.0 / dim)
        rng = np.random.default_rng(1)
        pos, t_pack = timed(random_packing, n, box, dim, rng)
        (_, _, d_nn), t_nn = timed(closest_pair, pos, box)
        (i, _, _), t_pairs = timed(closest_overlapping_pair, pos, box, 1.0 - 1e-9)
        assert i == -1 and d_nn >= 1.0 - 1e-9
        vel = rng.standard_normal((n, dim))
        e, t_engine = timed(Engine, pos, vel, box)
        e.run_until(0.05)
        t_sample = min(timed(measure, e.view, e.time, np.full(dim, box / 2), BLAST)[1]
                       for _ in range(3))
        rows.append(f"| {dim}D {n:.1e} | {t_pack:.2f} | {t_nn:.2f} | {t_pairs:.2f} | "
                    f"{t_nn / t_pairs:.2f}x | {t_engine:.2f} | {t_sample:.2f} |")
        print(rows[-1], flush=True)
    head = ("| N | packing (s) | nearest-neighbour check (s) | pairs-within-reach check (s) "
            "| check speed-up | Engine(...) in all (s) | one sample of the blast's observables (s) "
            "|\n|:---|---:|---:|---:|---:|---:|---:|")
    text = (f"{time.strftime('%Y-%m-%d')}, load average {os.getloadavg()[0]:.2f}\n\n"
            + head + "\n" + "\n".join(rows))
    print("\n" + text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
