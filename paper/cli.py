"""``shock demo`` and ``shock paper``."""
from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from .figures import FIGURES

    d = sub.add_parser("demo", help="the main job on a small embedded default",
                       description="The paper's figures (1-8) simulated at the quick "
                       "scale, with the BCK-vs-power fits of the bundled SYNTHETIC curves, and "
                       "the figures beyond the paper (9-14) drawn from their bundled "
                       "paper-scale runs; writes OUT/report.md, OUT/figures, OUT/fit.")
    d.add_argument("-o", "--out", default="results/demo", help="output folder "
                   "(default results/demo)")
    d.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: one per core)")
    d.add_argument("-q", "--quiet", action="store_true",
                   help="no progress bars and no log lines")
    d.add_argument("--force", action="store_true",
                   help="replace saved ensembles in OUT/data made from other scenes")
    d.set_defaults(func=_demo)

    p = sub.add_parser("paper", help="the paper's figures from simulations",
                       description="Make the paper's figures (PNG, PDF, CSV) and report.md. "
                       "--scale quick: small boxes, minutes; --scale paper: L = 1000, t to "
                       "1e6 t_c, 8 seeds (hours on one core).")
    p.add_argument("--scale", choices=("quick", "paper"), default="quick",
                   help="quick (default) or paper")
    p.add_argument("--figure", type=int, nargs="+", action="extend", default=None,
                   choices=sorted(FIGURES), help="figure number(s); default all")
    p.add_argument("-o", "--out", default="results/paper", help="output folder "
                   "(default results/paper)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="no progress bars and no log lines")
    p.add_argument("--force", action="store_true",
                   help="replace saved ensembles in OUT/data made from other scenes (e.g. "
                   "another --scale); without it they are kept and the command refuses")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: one per core)")
    p.add_argument("--executor", default=None,
                   help="local (default) or dask://HOST:PORT (needs the dask extra)")
    p.add_argument("--reuse", action="store_true",
                   help="redraw figures from their saved figure data in OUT/data when it "
                   "was made from the same scenes; otherwise load saved ensembles of the "
                   "same scene instead of running them (resume after a stop)")
    p.set_defaults(func=_paper)


def _progress(args) -> bool:
    import sys

    return not args.quiet and sys.stderr.isatty()


def _demo(args) -> int:
    from .main import main_job

    return main_job(out=args.out, quiet=args.quiet, workers=args.workers,
                    progress=_progress(args), force=args.force)


def _paper(args) -> int:
    from sim import make_executor

    from .main import run_figures

    ex, workers = make_executor(args.executor, args.workers)
    res = run_figures(args.figure, args.scale, args.out, args.quiet, executor=ex,
                      reuse=args.reuse, workers=workers, progress=_progress(args),
                      force=args.force)
    if not args.quiet:
        print(f"[paper] report: {Path(args.out) / 'report.md'}")
    return 0 if all(r.ok for r in res.values()) else 1
