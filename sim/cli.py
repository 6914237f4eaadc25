"""`shock simulate`, `shock sweep`, `shock export`: run scene files, write results."""
from __future__ import annotations

import sys
from pathlib import Path

from shockbase import signals


def register(sub) -> None:
    p = sub.add_parser("simulate", help="run a scene (TOML) and write results (npz + json)",
                       description="Run every seed of a scene and write the ensemble "
                       "(per-run series, mean, standard error) to OUT.npz + OUT.json. "
                       "Times are in units of t_c = 1/(v0 n^(1/d)), lengths in diameters. "
                       "A run that stops early (Ctrl-C, SIGTERM, SIGHUP: exit 128 + the signal's "
                       "number, 130 for Ctrl-C; an inelastic collapse: "
                       "exit 2) is written beside as OUT.partial.npz; an existing complete "
                       "OUT.npz is never replaced without --force.")
    p.add_argument("scene", help="scene file (TOML), or the name of a bundled scene "
                   "(quick, paper, fig_1 ... fig_8, viscoelastic)")
    p.add_argument("-o", "--out", required=True,
                   help="output path OUT: writes OUT.npz and OUT.json ('.npz' is added "
                   "unless OUT ends in it)")
    p.add_argument("--seed", type=int, action="append",
                   help="run only this seed (repeatable); default: the scene's seeds")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: one per core, at most one per "
                   "seed)")
    p.add_argument("--executor", default=None,
                   help="'local' (default), 'serial', or dask://HOST:PORT (needs dask)")
    p.add_argument("--checkpoint", default=None, metavar="CK.npz",
                   help="checkpoint file (single seed only); an existing one needs "
                   "--resume (continue it) or --force (start over)")
    p.add_argument("--resume", action="store_true",
                   help="continue from --checkpoint; the checkpoint of a finished run "
                   "continues it to SCENE's later t_end when SCENE differs from its "
                   "scene only in name, seeds, t_end and n_samples and samples the same "
                   "log grid further on")
    p.add_argument("--checkpoint-every", type=float, default=60.0, metavar="SECONDS",
                   help="wall seconds between checkpoints (default 60)")
    p.add_argument("--force", action="store_true",
                   help="replace an existing result at OUT (and an existing checkpoint "
                   "when not resuming)")
    p.add_argument("--lookahead", action="store_true",
                   help="run one seed on two cores, the second reading ahead of the run "
                   "(the same result; faster only for a gas of millions of particles, not a blast)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="no progress bar and no summary line (errors are still printed)")
    p.set_defaults(func=_simulate)

    w = sub.add_parser("sweep", help="run every combination of a scene file's [sweep] lists",
                       description="Every combination of the [sweep] lists is one scene, "
                       "written to OUT/<name>-<hash>.npz; OUT/index.json maps each file to "
                       "its values. Resumable: a scene whose output exists is skipped. "
                       "Example: data/sweeps/delta_restitution.toml. Ctrl-C (SIGTERM, SIGHUP) "
                       "exits 128 + the signal's number, an "
                       "inelastic collapse in any scene 2.")
    w.add_argument("sweep", help="scene file with a [sweep] table of lists, or the name of "
                   "a bundled sweep (delta_restitution)")
    w.add_argument("-o", "--out", required=True, help="output folder")
    w.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: one per core)")
    w.add_argument("--executor", default=None,
                   help="'local' (default), 'serial', or dask://HOST:PORT (needs dask)")
    w.add_argument("-q", "--quiet", action="store_true",
                   help="no progress bar and no log lines")
    w.set_defaults(func=_sweep)

    x = sub.add_parser("export", help="export a result: a curve for `shock fit` (.csv), "
                       "snapshots for OVITO/ASE (.xyz) or an animation (.gif)",
                       description="By the suffix of -o: .csv writes one ensemble "
                       "observable as a curve (t, R, sigma_R = standard error) plus a JSON "
                       "sidecar (t in t_c, R in diameters); .xyz / .extxyz writes the "
                       "snapshots as extended XYZ frames (one per snapshot time; OVITO and "
                       "ASE read them); .gif animates the snapshots. An existing output "
                       "with other content is replaced only with --force.")
    x.add_argument("result", help="result file written by shock simulate / shock paper "
                   "(OUT or OUT.npz)")
    x.add_argument("-o", "--out", required=True,
                   help="output file: .csv (curve), .xyz/.extxyz (snapshots) or .gif")
    x.add_argument("--observable", default="radius",
                   help="for .csv: which observable (default radius; any recorded one)")
    x.add_argument("--fps", type=float, default=2.0,
                   help="for .gif: frames (snapshots) per second (default 2)")
    x.add_argument("--force", action="store_true",
                   help="replace an existing output whose content differs")
    x.set_defaults(func=_export)

    c = sub.add_parser("cache", help="the generated kernels (one per configuration, with "
                       "their Numba cache): list them, or clear them (rebuilt on next use)")
    c.add_argument("action", choices=("show", "clear"),
                   help="show: list the generated kernels; clear: delete them and their "
                   "Numba cache")
    c.set_defaults(func=_cache)


def _cache(args) -> int:
    from .core.build import cached_kernels, clear_cache, kernel_dir

    if args.action == "clear":
        n = clear_cache()
        print(f"removed {n} files of generated kernels from {kernel_dir()}")
    else:
        mods = cached_kernels()
        print(f"{len(mods)} generated kernels in {kernel_dir()}")
        for m in mods:
            print("  " + m.stem)
    return 0


def _export(args) -> int:
    from .export import export

    paths = export(args.result, args.out, observable=args.observable, fps=args.fps,
                   force=args.force, command="shock export " + " ".join(sys.argv[2:]))
    print("wrote " + ", ".join(str(p) for p in paths))
    return 0


def _sweep(args) -> int:
    from shockbase.files import check_writable

    from .ensemble import make_executor
    from .sweep import load_sweep, run_sweep

    scenes = load_sweep(args.sweep)
    check_writable(Path(args.out) / "index.json", "sweep output")
    ex, workers = make_executor(args.executor, args.workers)
    log = (lambda m: None) if args.quiet else print
    progress = not args.quiet and sys.stderr.isatty()
    status = run_sweep(scenes, args.out, executor=ex, max_workers=workers, log=log,
                       progress=progress).status
    if status == "interrupted":
        print(f"shock sweep: interrupted; run it again to continue (index: "
              f"{Path(args.out) / 'index.json'})", file=sys.stderr)
        return signals.exit_status()
    if status == "stopped":
        print("shock sweep: at least one scene could not go on (an inelastic collapse or a "
              "cost beyond the event limit; their runs up to it are in .partial.npz files; "
              f"see {Path(args.out) / 'index.json'})", file=sys.stderr)
        return 2
    return 0


def _simulate(args) -> int:
    from shockbase.errors import InputError
    from shockbase.resources import scene_path

    from .core.engine import RunStoppedError
    from .ensemble import default_workers, make_executor, run_ensemble
    from .initial import check_feasible
    from .results import EnsembleResult, check_result_target, save_result
    from .runner import check_checkpoint, run_scene
    from .scene import Scene

    scene = Scene.load(scene_path(args.scene))
    if args.seed:
        scene = scene.replace(seeds=tuple(args.seed))
    check_feasible(scene)           # its sizes, before anything reads or builds
    if args.checkpoint_every <= 0 or args.checkpoint_every != args.checkpoint_every:
        raise InputError(f"--checkpoint-every must be a positive number of seconds, got "
                         f"{args.checkpoint_every}")
    if args.resume and not args.checkpoint:
        raise InputError("--resume needs --checkpoint CK.npz (the checkpoint to continue)")
    # every check before any work: the output, the checkpoint, memory, the executor
    check_result_target(args.out, force=args.force,
                        protect=(args.checkpoint,) if args.checkpoint else ())
    progress = not args.quiet and sys.stderr.isatty()
    single = bool(args.checkpoint) or args.lookahead       # one run, in this process
    if single:
        if len(scene.seeds) != 1:
            need = "--checkpoint" if args.checkpoint else "--lookahead"
            raise InputError(f"{need} needs exactly one seed (use --seed)")
        if args.executor is not None or args.workers is not None:
            raise InputError("--executor and --workers are for several seeds; a run with "
                             "--checkpoint or --lookahead runs in this process")
        if args.checkpoint:
            check_checkpoint(args.checkpoint, scene, scene.seeds[0], resume=args.resume,
                             force=args.force)
        check_feasible(scene)
        ex = None
    else:
        ex, workers = make_executor(args.executor, args.workers)
        if ex is None:
            n = 1 if workers == 1 else min(len(scene.seeds), workers or default_workers())
            check_feasible(scene, concurrent=n)
    try:
        if single:
            from .progress import EnsembleProgress

            bar = EnsembleProgress(scene.name, scene.t_end, scene.seeds, enabled=progress)
            try:
                run = run_scene(scene, scene.seeds[0],
                                progress=bar.update if progress else False,
                                checkpoint=args.checkpoint, resume=args.resume,
                                checkpoint_every=args.checkpoint_every,
                                lookahead=args.lookahead)
            finally:
                bar.close()
            result = EnsembleResult(scene, [run])
        else:
            result = run_ensemble(scene, executor=ex, max_workers=workers, progress=progress)
    except RunStoppedError as exc:
        partial = getattr(exc, "result", None)
        where = ""
        if partial is not None:
            if not isinstance(partial, EnsembleResult):
                partial = EnsembleResult(scene, [partial])
            with signals.deferred():        # written whole, then the signal
                path, note = save_result(partial, args.out)
            got = (f"the {len(partial.t)} samples before it" if len(partial.t) else
                   "no sample was taken before it; the scene")
            where = (f"; wrote {got} ({len(partial.runs)} run(s)) to {path}" +
                     (f" ({note})" if note else ""))
        print(f"shock simulate: {' '.join(str(exc).split())}{where}", file=sys.stderr)
        return 2
    with signals.deferred():                # a complete result is written whole
        path, note = save_result(result, args.out)
    status = result.status
    if not args.quiet or status != "complete":
        print(f"{status}: {len(result.runs)} run(s) of scene {scene.name!r} -> {path} "
              f"(+ {Path(path).with_suffix('.json').name})" + (f"; {note}" if note else ""),
              file=sys.stdout if status == "complete" else sys.stderr)
    return 0 if status == "complete" else signals.exit_status()
