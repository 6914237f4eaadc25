"""`shock simulate`: run a scene file and write one self-describing output file."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("simulate", help="run a scene (TOML) and write results (npz + json)",
                       description="Run every seed of a scene and write the ensemble "
                       "(per-run series, mean, standard error) to OUT.npz + OUT.json. "
                       "Times are in units of t_c = 1/(v0 n^(1/d)), lengths in diameters.")
    p.add_argument("scene", help="scene file (TOML); see data/scenes/")
    p.add_argument("-o", "--out", required=True, help="output path (.npz; .json beside it)")
    p.add_argument("--seed", type=int, action="append",
                   help="run only this seed (repeatable); default: the scene's seeds")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    p.add_argument("--executor", default=None,
                   help="'local' (default), 'serial', or dask://HOST:PORT (needs dask)")
    p.add_argument("--checkpoint", default=None,
                   help="checkpoint file (single seed only); with --resume, continue it")
    p.add_argument("--resume", action="store_true", help="continue from --checkpoint")
    p.add_argument("--checkpoint-every", type=float, default=60.0, metavar="SECONDS",
                   help="wall seconds between checkpoints (default 60)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_simulate)

    w = sub.add_parser("sweep", help="run every combination of a scene file's [sweep] lists",
                       description="Resumable: a scene whose output OUT/<name>-<hash>.npz "
                       "exists is skipped.")
    w.add_argument("sweep", help="scene file with a [sweep] table of lists")
    w.add_argument("-o", "--out", required=True, help="output folder")
    w.add_argument("--workers", type=int, default=None)
    w.add_argument("--executor", default=None, help="local (default), serial, dask://HOST:PORT")
    w.add_argument("-q", "--quiet", action="store_true")
    w.set_defaults(func=_sweep)

    x = sub.add_parser("export", help="write an ensemble observable as a curve for `shock fit`",
                       description="CSV (t, R, sigma_R = standard error) plus a JSON "
                       "sidecar naming the scene; t in t_c, R in diameters.")
    x.add_argument("result", help="ensemble file written by shock simulate / shock paper")
    x.add_argument("-o", "--out", required=True, help="CSV path")
    x.add_argument("--observable", default="radius")
    x.set_defaults(func=_export)


def make_executor(spec: str | None, workers: int | None):
    """(executor, max_workers) for run_ensemble from a CLI spec: local processes
    (None, workers), serial (None, 1), or a Dask cluster's executor."""
    if spec in (None, "local"):
        return None, workers
    if spec == "serial":
        return None, 1
    if spec.startswith("dask://"):
        try:
            from dask.distributed import Client
        except ImportError as exc:
            raise SystemExit("--executor dask://... needs the optional dependency "
                             "dask[distributed]: pip install 'granular-shock[dask]'") from exc
        return Client(spec[len("dask://"):]).get_executor(), workers
    raise SystemExit(f"unknown executor {spec!r}: use local, serial or dask://HOST:PORT")


def _export(args) -> int:
    from .run import export_curve

    try:
        path = export_curve(args.result, args.out, args.observable,
                            command="shock export " + " ".join(sys.argv[2:]))
    except (ValueError, OSError, KeyError) as exc:
        print(f"shock export: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path} (+ {path.with_suffix('.json').name})")
    return 0


def _sweep(args) -> int:
    from .sweep import load_sweep, run_sweep

    try:
        scenes = load_sweep(args.sweep)
    except (ValueError, OSError) as exc:
        print(f"shock sweep: {exc}", file=sys.stderr)
        return 2
    ex, workers = make_executor(args.executor, args.workers)
    log = (lambda m: None) if args.quiet else print
    run_sweep(scenes, args.out, executor=ex, max_workers=workers, log=log)
    return 0


def _simulate(args) -> int:
    from .run import EnsembleResult, run_ensemble, run_scene, write_result
    from .scene import Scene

    try:
        scene = Scene.load(args.scene)
    except (ValueError, OSError) as exc:
        print(f"shock simulate: {exc}", file=sys.stderr)
        return 2
    if args.seed:
        scene = scene.replace(seeds=tuple(args.seed))
    progress = not args.quiet and sys.stderr.isatty()
    if args.checkpoint:
        if len(scene.seeds) != 1:
            print("shock simulate: --checkpoint needs exactly one seed (use --seed)",
                  file=sys.stderr)
            return 2
        run = run_scene(scene, scene.seeds[0], progress=progress, checkpoint=args.checkpoint,
                        resume=args.resume, checkpoint_every=args.checkpoint_every)
        result = EnsembleResult(scene, [run])
    else:
        ex, workers = make_executor(args.executor, args.workers)
        result = run_ensemble(scene, executor=ex, max_workers=workers, progress=progress)
    path = write_result(result, args.out)
    status = result.meta["status"]
    if not args.quiet:
        print(f"{status}: {len(result.runs)} run(s) of scene {scene.name!r} -> {path} "
              f"(+ {Path(path).with_suffix('.json').name})")
    return 0 if status == "complete" else 130
