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

from shockbase import checks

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


def _radius_rows(tau, d, log_tau=None):
    """Rows (tau, y exact, short-time, large-time order 3, large-time 29 terms). A tau
    that overflows float64 is given by its logarithm (``log_tau``), so the exact and the
    large-time columns stay finite; the short-time series is n/a there."""
    rows = []
    log_tau = [None] * len(tau) if log_tau is None else log_tau
    for t, lt in zip(tau, log_tau):
        if lt is None:
            lt = float(np.log(t)) if t > 0 else -np.inf
        if np.isfinite(t):
            y = float(bck.bck_radius(t, d))
            short = float(asymptotics.bck_radius_short_time(t, d))
        else:
            y = float(bck.bck_radius_from_log_tau(lt, d))
            short = float("nan")
        large = float(asymptotics.bck_radius_large_time(lt, d)) if lt > 1 else float("nan")
        large6 = (float(asymptotics.bck_radius_large_time(lt, d, order=asymptotics.LARGE_TIME_MAX_ORDER))
                  if lt > 1 else float("nan"))
        rows.append((t, y, short, large, large6))
    return rows


def _scale(value, name):
    """--t0 / --R0: positive and finite (default 1)."""
    if value is None:
        return 1.0
    return checks.real(value, name, lo=0.0, lo_open=True)


def _dim(value):
    return checks.real(value, "--d", lo=0.0, lo_open=True)


def _times(values, name):
    return [checks.real(v, name, lo=0.0) for v in values]


def _cmd_radius(args) -> int:
    d = _dim(args.d)
    t0, R0 = _scale(args.t0, "--t0"), _scale(args.R0, "--R0")
    ts = _times(args.t, "--t")
    with np.errstate(over="ignore", divide="ignore"):
        tau = [t / t0 for t in ts]
        log_tau = [float(np.log(t) - np.log(t0)) if t > 0 else -np.inf for t in ts]
    rows = [(t, R0 * y, R0 * a, R0 * b, R0 * c)
            for t, (_, y, a, b, c) in zip(ts, _radius_rows(tau, d, log_tau))]
    print(f"BCK radius, d = {args.d}, t0 = {t0:g}, R0 = {R0:g}  (Eq. (6))")
    print(_table(["t", "R exact", "R short-time (paper)", "R large-time (paper, d^2/4 fix)",
                  "R large-time (29 terms)"], rows))
    return 0


def _cmd_time(args) -> int:
    d = _dim(args.d)
    t0, R0 = _scale(args.t0, "--t0"), _scale(args.R0, "--R0")
    rows = []
    for R in _times(args.R, "--R"):
        y = R / R0
        with np.errstate(over="ignore"):
            t = t0 * float(bck.bck_time(y, d))
        rows.append((R, t, float(bck.bck_log_time(y, d)) + np.log(t0)))
    print(f"BCK time t(R), d = {args.d}, t0 = {t0:g}, R0 = {R0:g}  (Eq. (6))")
    print(_table(["R", "t", "ln t"], rows))
    if any(np.isinf(r[1]) for r in rows):
        print("t = inf: beyond the largest float64 (1.8e308); ln t is still exact")
    return 0


def _cmd_sticky(args) -> int:
    for v, name in ((args.a, "--a"), (args.v0, "--v0"), (args.m, "--m")):
        checks.real(v, name, lo=0.0, lo_open=True)
    rows = []
    for t in _times(args.t, "--t"):
        k = int(sticky.sticky_1d_collisions(t, args.a, args.v0))
        R = float(sticky.sticky_1d_radius(t, args.a, args.v0))
        E = float(sticky.sticky_1d_energy(t, args.a, args.v0, args.m))
        Rc = float(sticky.sticky_1d_radius_continuum(t, args.a, args.v0))
        Ec = float(sticky.sticky_1d_energy_continuum(R, args.a, args.v0, args.m)) if R > 0 else float("nan")
        rows.append((t, k, float(sticky.sticky_1d_collisions_continuous(t, args.a, args.v0)), R, Rc, E, Ec))
    print(f"1D sticky (r = 0) exact solution, a = {args.a:g}, v0 = {args.v0:g}, m = {args.m:g}")
    print(_table(["t", "k(t)", "k continuous", "R = k a", "sqrt(2 v0 a t)", "E", "m v0^2 a/(2R)"], rows))
    return 0


def _cmd_scaling(args) -> int:
    d = _dim(args.d)
    rows = [
        ("radial momentum R ~ t^x (Eq. (11))", float(scaling.radial_momentum_exponent(d))),
        ("elastic (Sedov) R ~ t^x", float(scaling.sedov_exponent(d))),
        ("rim speed V ~ t^x", float(scaling.rim_speed_exponent(d))),
        ("ambient crossover t_x ~ Lambda^x", float(scaling.crossover_time_exponent(d))),
    ]
    print(f"Scaling exponents, d = {d}")
    print(_table(["law", "exponent x"], rows))
    return 0


def _cmd_scales(args) -> int:
    checks.real(args.E0, "--E0", lo=0.0, lo_open=True)
    checks.real(args.N, "--N", lo=0.0)
    checks.real(args.r, "--r", lo=0.0, hi=1.0)
    checks.real(args.rho0, "--rho0", lo=0.0, lo_open=True)
    sc = scales.bck_scales(args.E0, args.N, args.r, args.rho0, _dim(args.d))
    print(_table(["quantity", "value"], [("Omega_d", sc.omega_d), ("R0", sc.R0), ("t0", sc.t0),
                                         ("elastic", str(sc.elastic))]))
    return 0


def register(subparsers) -> None:
    """Add ``theory`` with its subcommands to an argparse subparsers object."""
    p = subparsers.add_parser("theory", help="BCK theory: radius, time, sticky 1D, scaling laws",
                              description="BCK theory (Eq. (6)), its asymptotics, "
                              "the exact 1D sticky solution and the power laws. Without "
                              "--t0/--R0, times are tau = t/t0 and radii y = R/R0.")
    sub = p.add_subparsers(dest="theory_command", metavar="WHAT")
    sub.required = True
    d_help = "dimension d > 0 (any real; default 2)"
    t0_help = "time scale t0 > 0 of Eq. (6) (default 1: t is tau = t/t0)"
    R0_help = "length scale R0 > 0 of Eq. (6) (default 1: R is y = R/R0)"

    r = sub.add_parser("radius", help="R(t) from Eq. (6) beside its asymptotics")
    r.add_argument("--d", type=float, default=2.0, help=d_help)
    r.add_argument("--t", type=float, nargs="+", required=True,
                   help="time(s) t >= 0, in the unit of t0")
    r.add_argument("--t0", type=float, default=None, help=t0_help)
    r.add_argument("--R0", type=float, default=None, help=R0_help)
    r.set_defaults(func=_cmd_radius)

    t = sub.add_parser("time", help="t(R) from Eq. (6)")
    t.add_argument("--d", type=float, default=2.0, help=d_help)
    t.add_argument("--R", type=float, nargs="+", required=True,
                   help="radius/radii R >= 0, in the unit of R0")
    t.add_argument("--t0", type=float, default=None, help=t0_help)
    t.add_argument("--R0", type=float, default=None, help=R0_help)
    t.set_defaults(func=_cmd_time)

    s = sub.add_parser("sticky", help="exact 1D sticky (r = 0) solution")
    s.add_argument("--a", type=float, default=1.0,
                   help="free distance between neighbouring particles (length; default 1)")
    s.add_argument("--v0", type=float, default=1.0,
                   help="initial speed of the struck particle (length/time; default 1)")
    s.add_argument("--m", type=float, default=1.0, help="particle mass (default 1)")
    s.add_argument("--t", type=float, nargs="+", required=True,
                   help="time(s) t >= 0 (unit: length/v0); the exact staircase k(t) "
                   "reaches to about 4e31 a/v0")
    s.set_defaults(func=_cmd_sticky)

    c = sub.add_parser("scaling", help="power-law exponents as functions of d")
    c.add_argument("--d", type=float, default=2.0, help=d_help)
    c.set_defaults(func=_cmd_scaling)

    k = sub.add_parser("scales", help="t0 and R0 from E0, N, r, rho0, d")
    k.add_argument("--E0", type=float, required=True, help="impact energy E0 > 0")
    k.add_argument("--N", type=float, required=True,
                   help="collisions per particle per unit length N >= 0 (0: elastic)")
    k.add_argument("--r", type=float, required=True,
                   help="coefficient of restitution, 0 <= r <= 1 (1: elastic)")
    k.add_argument("--rho0", type=float, required=True,
                   help="mass density rho0 > 0 (mass per unit d-volume)")
    k.add_argument("--d", type=float, default=2.0, help=d_help)
    k.set_defaults(func=_cmd_scales)


def demo_table() -> int:
    """Print BCK radius vs its asymptotics at a few tau (d = 2) and the 1D sticky
    solution; returns 0."""
    tau = [1e-4, 1e-2, 1.0, 1e2, 1e4, 1e8, 1e16]
    print("BCK radius y = R/R0 against tau = t/t0, d = 2 (Eq. (6))")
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
