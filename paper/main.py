"""Make figures and the report; the README's main job (``shock demo``)."""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

from shockbase.errors import InputError, ShockError

from shockbase.files import check_writable

from .figure import Context, FigureData, check_saved_ensembles
from .figures import FIGURES
from .report import span, write_report


@dataclass
class Outcome:
    """What became of one figure.

    Fields: ``data`` its FigureData (None if it failed); ``error`` the message that
    stopped it (None if it did not); ``wall_s`` wall time (s); ``reused`` whether it
    was redrawn from saved figure data."""

    data: FigureData | None
    error: str | None
    wall_s: float
    reused: bool = False

    @property
    def ok(self) -> bool:
        return self.error is None


def run_figures(figures=None, scale="quick", out="results/paper", quiet=False,
                stream=None, executor=None, reuse=False, workers=None, progress=False,
                force=False) -> dict:
    """Make the figures (numbers in `figures`, default all) at `scale` into OUT/figures
    (PNG, PDF, CSV each), their data and ensembles into OUT/data, and OUT/report.md;
    returns {n: Outcome}. `executor` (any concurrent.futures-style executor, e.g. a Dask
    client's) and `workers` (local processes, default one per core) run the
    realisations. reuse=True redraws a figure from its saved figure data when that data
    was computed from the same scenes, and otherwise loads every saved complete ensemble
    of the same scene instead of running it (resuming a stopped run of figures).
    progress=True draws a bar per ensemble with an ETA (on a terminal). Before any
    work, OUT must be writable and no saved complete ensemble of another scene (e.g.
    from another scale) may be in the way unless force=True (OutputError)."""
    stream = stream or sys.stdout
    log = (lambda m: None) if quiet else (lambda m: print(m, file=stream, flush=True))
    numbers = sorted(set(figures or FIGURES))
    for n in numbers:
        if n not in FIGURES:
            raise InputError(f"no figure {n}; figures are {', '.join(map(str, FIGURES))}")
    ctx = Context(scale=scale, out=out, executor=executor, workers=workers, reuse=reuse,
                  log=None if quiet else log, progress=progress, force=force)
    _check_outputs(out, [(numbers, ctx)])
    outcomes: dict = {}
    report = _reporter(out, outcomes, scale, time.perf_counter())
    with _precompile(numbers, scale, executor, reuse, workers):
        _make(numbers, ctx, reuse, log, outcomes, report)
    report()
    return outcomes


def _check_outputs(out, jobs) -> None:
    """Before any work: OUT's report, figures and data may be written, and no saved
    ensemble of another scene is in the way of any (figures, context) job's."""
    check_writable(Path(out) / "report.md", "report")
    for numbers, ctx in jobs:
        check_writable(ctx.figdir / "figure.png", "figure")
        check_writable(ctx.data_dir / "figure.npz", "figure data")
        check_saved_ensembles([FIGURES[n] for n in numbers], ctx)


def _reporter(out, outcomes, scale, t_start):
    """A function that writes OUT/report.md from `outcomes` as they stand."""
    return lambda: write_report(Path(out) / "report.md", outcomes, scale,
                                time.perf_counter() - t_start)


def _precompile(numbers, scale, executor, reuse, workers, at_once=False):
    """The figures' kernels compiled ahead in background processes, on local processes
    only (a cluster's workers compile their own) and not when reusing saved results
    (at_once: all configurations at once, :class:`sim.precompile.Precompile`)."""
    from contextlib import nullcontext

    from sim.precompile import Precompile

    if executor is not None or reuse:
        return nullcontext()
    return Precompile([s for n in numbers for _, s in FIGURES[n].scenes(scale)], workers,
                      at_once=at_once)


def _make(numbers, ctx, reuse, log, outcomes, report) -> None:
    """Make the figures `numbers` in `ctx` into `outcomes`; on Ctrl-C (or a signal)
    write the report of what was made (`report`) and stop."""
    scale = ctx.scale
    for i, n in enumerate(numbers):
        fig = FIGURES[n]
        ctx.label = f"[{i + 1}/{len(numbers)}] figure {n}: "
        t0 = time.perf_counter()
        had = fig.data_path(ctx).exists()
        try:
            data = fig.make(ctx)
            outcomes[n] = Outcome(data, None, time.perf_counter() - t0,
                                  reused=reuse and had and not ctx.cost.get("run") and
                                  not ctx.cost.get("loaded"))
        except KeyboardInterrupt:
            outcomes[n] = Outcome(None, "interrupted", time.perf_counter() - t0)
            report()
            raise
        except ShockError as exc:       # one failed figure does not stop the rest
            outcomes[n] = Outcome(None, f"{type(exc).__name__}: {exc}",
                                  time.perf_counter() - t0)
        st = "done" if outcomes[n].ok else f"FAILED ({outcomes[n].error})"
        log(f"[paper] figure {n} ({fig.title}, {scale}): {st} in {outcomes[n].wall_s:.1f} s")


def main_job(out="results/demo", quiet=False, workers=None, progress=False,
             force=False) -> int:
    """The README's main job: the paper's figures (1-8) simulated at the quick scale,
    including the BCK-vs-power comparison on the bundled SYNTHETIC datasets (figure 5),
    and the figures beyond the paper (9-14) drawn from their bundled paper-scale runs
    (``shock paper --figure N`` reruns one of those at the quick scale). The latter are
    drawn first, while the kernels of the former compile in the background. Returns the
    exit status: 0 if every figure was made, 1 otherwise."""
    t0 = time.perf_counter()
    log = (lambda m: None) if quiet else (lambda m: print(m, file=sys.stdout, flush=True))
    simulated = [n for n in sorted(FIGURES) if not FIGURES[n].bundled]
    bundled = [n for n in sorted(FIGURES) if FIGURES[n].bundled]
    log(f"[paper] figures {span(bundled)} (beyond the paper) from their bundled "
        f"paper-scale runs, then the paper's figures {span(simulated)} simulated at the "
        "quick scale (small boxes, short times; see the report)")
    common = dict(out=out, workers=workers, log=None if quiet else log, progress=progress,
                  force=force)
    ctx_bundled = Context(scale="paper", reuse=True, **common)
    ctx_quick = Context(scale="quick", **common)
    _check_outputs(out, [(bundled, ctx_bundled), (simulated, ctx_quick)])
    outcomes: dict = {}
    scales = {**{n: "paper" for n in bundled}, **{n: "quick" for n in simulated}}
    report = _reporter(out, outcomes, scales, t0)
    with _precompile(simulated, "quick", None, False, workers, at_once=True):
        _make(bundled, ctx_bundled, True, log, outcomes, report)
        _make(simulated, ctx_quick, False, log, outcomes, report)
    report()
    failed = [n for n, r in sorted(outcomes.items()) if not r.ok]
    log(f"[paper] total {time.perf_counter() - t0:.1f} s"
        + (f"; figures not made: {failed}" if failed else ""))
    log(f"[paper] report: {Path(out) / 'report.md'}")
    log(f"[paper] figures: {Path(out) / 'figures'} (PNG, PDF, CSV); "
        f"fits of bundled data: {Path(out) / 'fit'}")
    return 1 if failed else 0

