"""``shock theory ...`` subcommands and the ``shock demo`` fallback table.

    shock theory radius  --d 2 --t 1e3 --t0 35.8 --R0 10.3    R(t) beside its asymptotics
    shock theory time    --d 2 --R 30 --t0 35.8 --R0 10.3     t(R)
    shock theory sticky  --a 1 --v0 1 --t 100                 exact 1D r = 0 solution
    shock theory scaling --d 2                                 exponents of the power laws
    shock theory scales  --E0 1 --N 0.1 --r 0.5 --rho0 1 --d 2 t0 and R0

Without ``--t0/--R0`` the radius/time commands work in the dimensionless variables
``tau = t/t0`` and ``y = R/R0``.
"""
from __future__ import annotations

import argparse

import numpy as np

from . import asymptotics, bck, scales, scaling, sticky

__all__ = ["register", "demo_table"]


def _row(cells, widths):
    return "| " + " | ".join(str(c).rjust(w) for c, w in zip(cells, widths)) + " |"


def _table(header, rows) -> str:
    cells = [header] + [[("n/a" if np.isnan(c) else f"{c:.10g}") if isinstance(c, float) else str(c)
                         for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = [_row(cells[0], widths), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    lines += [_row(r, widths) for r in cells[1:]]
    return "\n".join(lines)


def _radius_rows(tau, d):
    rows = []
    for t in tau:
        y = float(bck.bck_radius(t, d))
        short = float(asymptotics.bck_radius_short_time(t, d))
        lt = np.log(t)
        large = float(asymptotics.bck_radius_large_time(lt, d)) if lt > 1 else float("nan")
        large6 = (float(asymptotics.bck_radius_large_time(lt, d, order=asymptotics.LARGE_TIME_MAX_ORDER))
                  if lt > 1 else float("nan"))
        rows.append((t, y, short, large, large6))
    return rows


def _cmd_radius(args) -> int:
    t0 = args.t0 if args.t0 is not None else 1.0
    R0 = args.R0 if args.R0 is not None else 1.0
    tau = np.asarray(args.t, dtype=float) / t0
    rows = [(t * t0, R0 * y, R0 * a, R0 * b, R0 * c) for t, y, a, b, c in _radius_rows(tau, args.d)]
    print(f"BCK radius, d = {args.d}, t0 = {t0:g}, R0 = {R0:g}  (Eq. radius_soln)")
    print(_table(["t", "R exact", "R short-time (paper)", "R large-time (paper, d^2/4 fix)",
                  "R large-time (29 terms)"], rows))
    return 0


def _cmd_time(args) -> int:
    t0 = args.t0 if args.t0 is not None else 1.0
    R0 = args.R0 if args.R0 is not None else 1.0
    rows = []
    for R in args.R:
        y = R / R0
        rows.append((R, t0 * float(bck.bck_time(y, args.d)), float(bck.bck_log_time(y, args.d)) + np.log(t0)))
    print(f"BCK time t(R), d = {args.d}, t0 = {t0:g}, R0 = {R0:g}  (Eq. radius_soln)")
    print(_table(["R", "t", "ln t"], rows))
    return 0


def _cmd_sticky(args) -> int:
    rows = []
    for t in args.t:
        k = int(sticky.sticky_1d_collisions(t, args.a, args.v0))
        R = float(sticky.sticky_1d_radius(t, args.a, args.v0))
        E = float(sticky.sticky_1d_energy(t, args.a, args.v0, args.m))
        Rc = float(sticky.sticky_1d_radius_continuum(t, args.a, args.v0))
        Ec = float(sticky.sticky_1d_energy_continuum(R, args.a, args.v0, args.m)) if R > 0 else float("inf")
        rows.append((t, k, float(sticky.sticky_1d_collisions_continuous(t, args.a, args.v0)), R, Rc, E, Ec))
    print(f"1D sticky (r = 0) exact solution, a = {args.a:g}, v0 = {args.v0:g}, m = {args.m:g}")
    print(_table(["t", "k(t)", "k continuous", "R = k a", "sqrt(2 v0 a t)", "E", "m v0^2 a/(2R)"], rows))
    return 0


def _cmd_scaling(args) -> int:
    d = args.d
    rows = [
        ("radial momentum R ~ t^x (Eq. radius_scaling)", float(scaling.radial_momentum_exponent(d))),
        ("elastic (Sedov) R ~ t^x", float(scaling.sedov_exponent(d))),
        ("rim speed V ~ t^x", float(scaling.rim_speed_exponent(d))),
        ("ambient crossover t_c ~ Lambda^x", float(scaling.crossover_time_exponent(d))),
    ]
    print(f"Scaling exponents, d = {d}")
    print(_table(["law", "exponent x"], rows))
    return 0


def _cmd_scales(args) -> int:
    sc = scales.bck_scales(args.E0, args.N, args.r, args.rho0, args.d)
    print(_table(["quantity", "value"], [("Omega_d", sc.omega_d), ("R0", sc.R0), ("t0", sc.t0),
                                         ("elastic", str(sc.elastic))]))
    return 0


def register(subparsers) -> None:
    """Add ``theory`` with its subcommands to an argparse subparsers object."""
    p = subparsers.add_parser("theory", help="BCK theory: radius, time, sticky 1D, scaling laws")
    sub = p.add_subparsers(dest="theory_command", metavar="WHAT")
    sub.required = True

    r = sub.add_parser("radius", help="R(t) from Eq. radius_soln beside its asymptotics")
    r.add_argument("--d", type=float, default=2.0, help="dimension (default 2)")
    r.add_argument("--t", type=float, nargs="+", required=True, help="time(s)")
    r.add_argument("--t0", type=float, default=None, help="time scale t0 (default 1)")
    r.add_argument("--R0", type=float, default=None, help="length scale R0 (default 1)")
    r.set_defaults(func=_cmd_radius)

    t = sub.add_parser("time", help="t(R) from Eq. radius_soln")
    t.add_argument("--d", type=float, default=2.0)
    t.add_argument("--R", type=float, nargs="+", required=True, help="radius/radii")
    t.add_argument("--t0", type=float, default=None)
    t.add_argument("--R0", type=float, default=None)
    t.set_defaults(func=_cmd_time)

    s = sub.add_parser("sticky", help="exact 1D sticky (r = 0) solution")
    s.add_argument("--a", type=float, default=1.0, help="spacing")
    s.add_argument("--v0", type=float, default=1.0, help="initial speed")
    s.add_argument("--m", type=float, default=1.0, help="particle mass")
    s.add_argument("--t", type=float, nargs="+", required=True)
    s.set_defaults(func=_cmd_sticky)

    c = sub.add_parser("scaling", help="power-law exponents as functions of d")
    c.add_argument("--d", type=float, default=2.0)
    c.set_defaults(func=_cmd_scaling)

    k = sub.add_parser("scales", help="t0 and R0 from E0, N, r, rho0, d")
    k.add_argument("--E0", type=float, required=True)
    k.add_argument("--N", type=float, required=True)
    k.add_argument("--r", type=float, required=True)
    k.add_argument("--rho0", type=float, required=True)
    k.add_argument("--d", type=float, default=2.0)
    k.set_defaults(func=_cmd_scales)


def demo_table() -> int:
    """Print BCK radius vs its asymptotics at a few tau (d = 2) and the 1D sticky
    solution; returns 0."""
    tau = [1e-4, 1e-2, 1.0, 1e2, 1e4, 1e8, 1e16]
    print("BCK radius y = R/R0 against tau = t/t0, d = 2 (Eq. radius_soln)")
    print(_table(["tau", "exact", "short-time (paper)", "large-time (paper, order 3)",
                  "large-time (29 terms)"], _radius_rows(tau, 2.0)))
    print()
    ts = [0.5, 1.0, 10.0, 100.0, 1e4]
    rows = [(t, int(sticky.sticky_1d_collisions(t, 1.0, 1.0)), float(sticky.sticky_1d_radius(t, 1.0, 1.0)),
             float(sticky.sticky_1d_radius_continuum(t, 1.0, 1.0)), float(sticky.sticky_1d_energy(t, 1.0, 1.0, 1.0)))
            for t in ts]
    print("1D sticky (r = 0), a = v0 = m = 1: exact staircase vs continuum sqrt(2 v0 a t)")
    print(_table(["t", "k(t)", "R = k a", "sqrt(2t)", "E = 1/(2(k+1))"], rows))
    return 0


if __name__ == "__main__":  # pragma: no cover
    demo_table()
