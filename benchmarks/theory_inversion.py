"""What accuracy costs in time: inverting tau = F_d(y) (Eq. radius_soln) on 10^6 points.

    python benchmarks/theory_inversion.py [--n 1000000] [--d 2] [--out FILE]

Points: ln tau drawn uniformly in [-690, 709] (tau in 1e-300..1e308) for half of them,
log-uniformly in [709, 1e6] for the other half (tau only through ln tau); seed 0.
Errors are relative, against 50-digit mpmath on a random subsample of 200 points.
Methods:

* ``numba Halley (default)``: ``theory.bck_radius_from_log_tau``;
* ``numpy Newton x4``: vectorised Newton in ln y, 4 fixed steps from the asymptotic starts;
* ``series only``: short-time (12 terms) below ln tau = 1, large-time (29 terms) above;
* ``cubic spline table``: a CubicSpline of ln y against ln tau on 4000 nodes;
* ``brentq per point``: scipy.optimize.brentq on ln F(y) - ln tau (timed on 2000 points);
* ``lambertw (d=2 only)``: y = 1 + W((tau-1)/e), exact for d = 2 where tau is finite
  (timed for 0 < ln tau < 709; near tau -> 0 it sits on the branch point and cancels).
"""
from __future__ import annotations

import argparse
import platform
import time

import mpmath as mp
import numpy as np
from scipy import interpolate, optimize, special

import theory
from theory import _kernels
from theory.reference import ref_radius_from_log_tau


def sample(n, rng):
    a = np.concatenate([rng.uniform(-690.0, 709.0, n // 2),
                        np.exp(rng.uniform(np.log(709.0), np.log(1e6), n - n // 2))])
    rng.shuffle(a)
    return a


def numpy_newton(alpha, d, iters=4):
    s = d / 2
    y = np.empty_like(alpha)
    small = alpha < 1.5
    q = np.exp((alpha[small] + np.log(s + 1)) / (s + 1))
    y[small] = q / (1 + q / (s + 2))
    a = alpha[~small]
    la = np.log(a)
    y[~small] = a - s * la + (s * s * la + s) / a
    for _ in range(iters):
        g = theory.bck_time_scaled(y, d)
        delta = (y - alpha) + s * np.log(y) + np.log(g)
        y = y * np.exp(-delta * g / y)
    return y


def series_only(alpha, d):
    out = np.empty_like(alpha)
    small = alpha < 1.0
    out[small] = theory.bck_radius_short_time(np.exp(alpha[small]), d, order=12)
    out[~small] = theory.bck_radius_large_time(np.maximum(alpha[~small], 1.0 + 1e-12), d,
                                               order=theory.LARGE_TIME_MAX_ORDER)
    return out


def spline_table(d):
    # the table is built from the accurate inversion (build time not counted)
    a_nodes = np.concatenate([np.linspace(-690.0, 20.0, 2000), np.geomspace(20.0, 1.01e6, 2000)[1:]])
    ly = np.log(theory.bck_radius_from_log_tau(a_nodes, d))
    # spline in (sign-preserving) u = asinh(alpha) for an even resolution
    return interpolate.CubicSpline(np.arcsinh(a_nodes), ly)


def brent(alpha, d):
    s = d / 2
    out = np.empty_like(alpha)
    for i, a in enumerate(alpha):
        f = lambda v: float(theory.bck_log_time(np.exp(v), d)) - a  # noqa: E731
        lo = (a - 5.0) / (s + 1) if a < 0 else -50.0
        hi = max(np.log(abs(a) + 10.0), 1.0) + 1.0 if a > 0 else 5.0
        out[i] = np.exp(optimize.brentq(f, lo, hi, xtol=1e-15, rtol=8.9e-16, maxiter=200))
    return out


def lambertw_d2(alpha):
    tau = np.exp(np.minimum(alpha, 709.0))
    return 1.0 + special.lambertw((tau - 1.0) / np.e).real


def errors(alpha, y, d, idx):
    errs = []
    for i in idx:
        if not np.isfinite(y[i]):
            errs.append(np.inf)
            continue
        ref = ref_radius_from_log_tau(alpha[i], d, start=float(y[i]) if y[i] > 0 else None)
        errs.append(float(abs(mp.mpf(float(y[i])) - ref) / ref))
    errs = np.array(errs)
    return np.max(errs), np.median(errs)


def timeit(fn, reps=3):
    best = np.inf
    out = None
    for _ in range(reps):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--n", type=int, default=10**6)
    p.add_argument("--d", type=float, default=2.0)
    p.add_argument("--out", default=None, help="also write the table to this file")
    args = p.parse_args(argv)
    rng = np.random.default_rng(0)
    alpha = sample(args.n, rng)
    d = args.d
    idx = rng.choice(args.n, 200, replace=False)
    t = time.perf_counter()
    _kernels.warm_up()
    warm = time.perf_counter() - t
    rows = []

    def run(name, fn, n_points, reps=3):
        dt, y = timeit(fn, reps)
        mx, med = errors(alpha[:n_points] if n_points < args.n else alpha, y, d,
                         idx[idx < n_points] if n_points < args.n else idx)
        rows.append((name, n_points, dt / n_points * 1e9, n_points / dt / 1e6, mx, med))

    run("numba Halley (default)", lambda: theory.bck_radius_from_log_tau(alpha, d), args.n)
    run("numpy Newton x4", lambda: numpy_newton(alpha, d), args.n)
    run("series only", lambda: series_only(alpha, d), args.n)
    spl = spline_table(d)
    run("cubic spline table (4000 nodes)", lambda: np.exp(spl(np.arcsinh(alpha))), args.n)
    nb = 2000
    sub_alpha = alpha[:nb]
    dt, yb = timeit(lambda: brent(sub_alpha, d), 1)
    eidx = np.arange(min(nb, 100))
    mx, med = errors(sub_alpha, yb, d, eidx)
    rows.append(("brentq per point", nb, dt / nb * 1e9, nb / dt / 1e6, mx, med))
    if d == 2.0:
        # exact for d = 2 but only where tau is finite, and it cancels near the branch
        # point W(-1/e) (tau -> 0), so it is timed on 0 < ln tau < 709 only
        fin = (alpha < 709.0) & (alpha > 0.0)
        a2 = alpha[fin]
        dt, y2 = timeit(lambda: lambertw_d2(a2))
        mx, med = errors(a2, y2, d, np.arange(0, a2.size, max(1, a2.size // 200)))
        rows.append(("lambertw (d=2, 0<ln tau<709 only)", a2.size, dt / a2.size * 1e9,
                     a2.size / dt / 1e6, mx, med))
    # crossover window for the default method
    ac = rng.uniform(-3.0, 40.0, args.n)
    dt, yc = timeit(lambda: theory.bck_radius_from_log_tau(ac, d))
    mx, med = errors(ac, yc, d, idx)
    rows.append(("numba Halley, crossover -3<ln tau<40", args.n, dt / args.n * 1e9, args.n / dt / 1e6, mx, med))

    lines = [
        f"Inversion of tau = F_d(y), d = {d:g}, {args.n} points "
        f"(python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, one core); "
        f"kernel load/compile {warm:.2f} s",
        "",
        "| method | points timed | ns / point | M points / s | max rel. error | median rel. error |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for name, n, ns, mps, mx, med in rows:
        lines.append(f"| {name} | {n} | {ns:.0f} | {mps:.2f} | {mx:.1e} | {med:.1e} |")
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
