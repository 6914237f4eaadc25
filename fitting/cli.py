"""``shock fit``: compare growth laws on a curve (or on every bundled dataset).

    shock fit DATA.csv --models bck,power13,power --window 10:1000
    shock fit --bundled
"""
from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "run_fit"]


def register(subparsers) -> argparse.ArgumentParser:
    from .models import MODELS

    p = subparsers.add_parser(
        "fit", help="fit BCK and power laws to a curve R(t) and compare them",
        description="Fit several growth laws to R(t) on one window; print chi2_red, AIC, "
        "BIC, parameters with errors and correlations, warnings on parameters the data do "
        "not determine, a goodness-of-fit verdict ('no model fits this window' when every "
        "model leaves systematic residuals), BCK against t^{1/3} on the best proposed "
        "window, the local slope; write CSV, JSON and a figure (PNG, PDF). Models: "
        + ", ".join(MODELS) + ".")
    p.add_argument("data", nargs="*", help="CSV file(s): project format (t,R[,sigma_R]) or "
                   "a WebPlotDigitizer export")
    p.add_argument("--bundled", action="store_true", help="run every bundled dataset")
    p.add_argument("--models", default=None,
                   help="comma-separated model names (default bck,power13,power; "
                   "bck,power13,power,crossover with --bundled)")
    p.add_argument("--window", default=None,
                   help="fit window t_min:t_max (either end may be empty), or 'auto'")
    p.add_argument("--d", type=float, default=None, help="dimension (default: metadata or 2)")
    p.add_argument("--lam", type=float, default=None, help="Lambda for the ambient model")
    p.add_argument("--space", choices=("log", "linear"), default="log",
                   help="fit ln R (default) or R")
    p.add_argument("--slope-width", type=float, default=None, metavar="DECADES",
                   help="width of the local-slope windows in decades of t (default: 0.3, "
                   "widened for a sparse curve so that a window holds 5 points)")
    p.add_argument("--dataset", default=None,
                   help="which dataset of a multi-dataset WebPlotDigitizer file")
    p.add_argument("--no-figure", action="store_true", help="skip the PNG/PDF figure")
    p.add_argument("-o", "--out", default="results/fit",
                   help="output folder (default results/fit): <name>.csv, .json, .png, .pdf "
                   "per curve")
    p.add_argument("--force", action="store_true",
                   help="replace existing outputs that hold another fit (a refit of the "
                   "same data, models and window is identical and always replaces)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing")
    p.set_defaults(func=run_fit)
    return p


def run_fit(args) -> int:
    """Errors (bad files, models, windows) propagate as ShockError: the ``shock``
    dispatcher prints them as one line and exits with status 2."""
    from shockbase.curves import load_curves
    from shockbase.errors import InputError
    from shockbase.files import check_distinct

    from .bundled import DEFAULT_MODELS, compare_bundled
    from .compare import compare_models, unique_stem

    if args.bundled:
        if args.data:
            raise InputError("give data files or --bundled, not both")
        models = args.models or ",".join(DEFAULT_MODELS)
        compare_bundled(args.out, quiet=args.quiet, models=models, d=args.d,
                        window=args.window, figure=not args.no_figure, force=args.force,
                        slope_width=args.slope_width)
        return 0
    if not args.data:
        raise InputError("give a DATA.csv or --bundled")
    models = args.models or "bck,power13,power"
    loaded = []
    for path in args.data:           # read every file before fitting any
        curves = load_curves(path)
        if args.dataset is not None:
            curves = [c for i, c in enumerate(curves)
                      if c.name == args.dataset or str(i) == args.dataset]
            if not curves:
                raise InputError(f"{path}: no dataset {args.dataset!r}")
        loaded += [(path, c) for c in curves]
    used = set()
    done = []
    for path, curve in loaded:        # fit every curve (fast) before writing any
        d = args.d if args.d is not None else curve.meta.get("d", 2)
        lam = args.lam if args.lam is not None else curve.meta.get("lam")
        comp = compare_models(curve.t, curve.R, curve.sigma, models=models,
                              window=args.window, d=d, space=args.space, lam=lam,
                              label=curve.label, meta=curve.meta,
                              slope_width=args.slope_width)
        stem = unique_stem(curve.label, used)
        # a fit written over its own data (shock fit RUN.csv -o . with stem RUN) or over
        # another input is refused, with or without --force
        check_distinct([Path(args.out) / f"{stem}.{e}" for e in ("csv", "json", "png", "pdf")],
                       [q for p in args.data for q in (p, Path(p).with_suffix(".json"))],
                       f"the fit of {path}")
        comp.check_target(args.out, stem, force=args.force)
        done.append((comp, stem))
    for comp, stem in done:
        paths = comp.write(args.out, stem=stem, figure=not args.no_figure)
        if not args.quiet:
            print(comp.table())
            print(f"  wrote {', '.join(str(v) for v in paths.values())}\n")
    return 0
