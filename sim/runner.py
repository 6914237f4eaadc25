"""Run one realisation of a scene: build it, sample its observables at the scene's
times, take snapshots, write checkpoints, and stop cleanly on Ctrl-C.

Times in t_c = 1/(v0 n^(1/d)), lengths in diameters (see :mod:`sim.results`).
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np

from shockbase import VERSION, checks
from shockbase.errors import InputError
from shockbase.files import atomic_savez
from shockbase.readers import content, read_npz

from .core.engine import (EVENT_LIMIT, EventLimitError, RunStoppedError, duration_text,
                          project_events)
from .initial import build_system, check_feasible
from .observables import measure
from .results import (SCHEMA, UNITS, RunResult, Snapshot, existing_meta, pack_snapshots,
                      unpack_snapshots)
from .schedule import sample_times
from .scene import Scene, as_scene

__all__ = ["run_scene", "write_checkpoint", "read_checkpoint", "check_checkpoint"]


def _snapshot(view, ts, t_c) -> Snapshot:
    x = view.positions(ts * t_c)
    moving = view.flag("moving")
    removed = view.flag("removed")
    typ = np.where(removed, 2, np.where(view.flag("type_I"), 1, 0)).astype(np.int8)
    d = view.diameters
    sized = bool(np.any(d != 1.0))
    return Snapshot(float(ts), x.astype(np.float32), moving, typ,
                    d.astype(np.float32) if sized else None)


def run_scene(scene: Scene, seed: int | None = None, *, progress=False,
              checkpoint: str | os.PathLike | None = None, checkpoint_every: float = 60.0,
              resume: bool = False, stop_after_samples: int | None = None,
              lookahead: bool = False) -> RunResult:
    """Run one realisation of `scene`.

    seed : which seed (default the scene's first).
    progress : False; True (a progress bar on stderr, :mod:`sim.progress`); or a
        callable ``progress(seed, done, t, wall)`` called after each sample and between
        compiled chunks (done: samples taken; t: the run's time in t_c; wall: seconds
        since the system was built, i.e. the run's own cost).
    checkpoint : path of a checkpoint file written every `checkpoint_every` wall seconds
        and at the end; with resume=True an existing checkpoint is continued, and the
        continued run is bit-identical to an uninterrupted one. The checkpoint of a
        finished shorter run of the same system continues it to this scene's t_end
        (:func:`read_checkpoint`; meta["continued_from"] names that run; the samples
        taken keep their times). The checkpoint is read and checked (scene, seed)
        before the system is built.
    stop_after_samples : stop (as if interrupted) after this many samples (for tests).
    lookahead : run on two cores, the second reading ahead of the run in the event
        calendar (:class:`~sim.Engine`'s ``lookahead``): the same result bit for bit;
        faster only where the events are spread over millions of particles (a gas, an
        ambient temperature), slower in a blast and wherever the state fits in the
        cache (docs/engine-benchmarks.md, "one run on two cores").

    A KeyboardInterrupt stops the run between compiled chunks; the result then has
    meta["status"] == "interrupted" and holds the samples taken so far. A run that
    cannot go on raises a :class:`~sim.RunStoppedError` with the samples taken before
    the stop as ``exc.result`` (a RunResult, ``meta["status"]`` = ``exc.status``,
    ``meta["stop"]`` the message): :class:`~sim.InelasticCollapseError` (status
    "collapsed"), or :class:`~sim.EventLimitError` (status "refused") when, after a
    sample, the events still needed to reach t_end - projected from the events so far
    (:func:`sim.core.engine.project_events`) - pass ``sim.core.EVENT_LIMIT`` (1e12:
    days of work), so a hopeless t_end is refused after its first samples.
    """
    as_scene(scene)
    seed = scene.seeds[0] if seed is None else int(seed)
    t_wall0 = time.perf_counter()
    loaded = None
    check_feasible(scene)               # the scene's sizes, before reading anything
    if resume and checkpoint is not None and Path(checkpoint).exists():
        loaded = read_checkpoint(checkpoint, scene, seed)      # before any long work
    lookahead = checks.boolean(lookahead, "lookahead")     # before the long build
    system = build_system(scene, seed)
    t_run0 = time.perf_counter()       # progress measures the run's cost, not the build
    eng = system.engine
    eng.lookahead = lookahead
    view = eng.view
    times = sample_times(scene)
    names = scene.observables
    series = {k: [] for k in names}
    snapshots = []
    start = 0
    wall_before, cost_complete = 0.0, True
    continued = loaded.continued if loaded is not None else None
    if loaded is not None:
        start, series, snapshots = loaded.next_sample, loaded.series, loaded.snapshots
        try:
            with content(checkpoint, "checkpoint"):
                eng.load_state_dict(loaded.state)
        except InputError as exc:
            msg = str(exc)
            raise InputError(msg if str(checkpoint) in msg else f"{checkpoint}: {msg}") \
                from None
        # the times the samples so far were taken at, to the bit: a continued run's
        # longer grid may differ from them in the last place
        times[:start] = loaded.times_done
        wall_before, cost_complete = loaded.wall_s or 0.0, loaded.cost_complete

    def wall_so_far():
        """Wall seconds of this run over all its processes (each includes its build);
        with cost_complete False, an earlier process is missing from it."""
        return wall_before + time.perf_counter() - t_wall0
    snap_set = set(scene.snapshot_times)
    bar = None
    if progress is True:
        from .progress import EnsembleProgress

        bar = EnsembleProgress(f"{scene.name} seed {seed}", scene.t_end, [seed])
        progress = bar.update
    report = progress if callable(progress) else None
    status = "complete"
    stopped = None
    last_ck = time.perf_counter()

    def cb(e):
        if report is not None:
            t_now = getattr(e, "last_event_time", e.time)
            report(seed, len(series[names[0]]) if names else 0, t_now / system.t_c,
                   time.perf_counter() - t_run0)

    cost = [(eng.time, eng.counter("events"))]

    def check_cost(ts):
        cost.append((eng.time, eng.counter("events")))
        if cost[-1][0] <= cost[0][0]:
            # no time has passed yet (a run resumed from a checkpoint written after the
            # engine reached its next sample): nothing to project from
            return
        wall = time.perf_counter() - t_run0
        done = cost[-1][1]
        total = done + project_events(cost, times[-1] * system.t_c)
        if total <= EVENT_LIMIT:
            return
        speed = (done - cost[0][1]) / wall if wall > 0 else float("inf")
        raise EventLimitError(
            f"run refused after t = {ts:.6g} t_c (seed {seed}): {done} events so far; at "
            f"that pace about {total:.2g} events reach t_end = {scene.t_end:.6g} t_c, "
            f"{duration_text(total / speed)} at the measured {speed:.2g} events/s - more "
            f"than the limit of {EVENT_LIMIT:.0e} events; shorten t_end (the samples so "
            "far are kept)", projected_events=total, t_stop=times[-1] * system.t_c,
            t_reached=cost[-1][0], events=done, events_per_second=speed)

    k = start
    try:
        for k in range(start, len(times)):
            if stop_after_samples is not None and k >= stop_after_samples:
                status = "interrupted"
                break
            ts = times[k]
            eng.run_until(ts * system.t_c, callback=cb)
            obs = measure(view, ts * system.t_c, system.centre, names,
                          centres=system.centres,
                          t_prev=times[k - 1] * system.t_c if k > 0 else None)
            for n in names:
                series[n].append(obs[n])
            if ts in snap_set:
                snapshots.append(_snapshot(view, ts, system.t_c))
            if report is not None:
                report(seed, k + 1, float(ts), time.perf_counter() - t_run0)
            if k + 1 < len(times):
                check_cost(ts)
            if checkpoint is not None and time.perf_counter() - last_ck > checkpoint_every:
                write_checkpoint(checkpoint, scene, seed, eng, k + 1, series, snapshots,
                                 wall_so_far(), cost_complete, times, continued)
                last_ck = time.perf_counter()
        else:
            k = len(times)
    except KeyboardInterrupt:
        status = "interrupted"
    except RunStoppedError as exc:
        status = exc.status
        stopped = exc
    finally:
        if bar is not None:
            bar.finish(seed)
            bar.close()
    n_done = len(series[names[0]]) if names else k
    if checkpoint is not None and stopped is None:
        write_checkpoint(checkpoint, scene, seed, eng, n_done, series, snapshots,
                         wall_so_far(), cost_complete, times, continued)
    meta = {
        "scene": scene.to_dict(), "scene_hash": scene.hash(), "seed": seed,
        "version": VERSION, "status": status, "units": UNITS,
        "engine": "sticky1d" if scene.sticky else "event-driven",
        "wall_time_s": wall_so_far(), "t_c_engine_units": system.t_c,
        "events": eng.counter("events"), "collisions": eng.collisions,
        "delta_rule_collisions": eng.counter("delta_rule"),
        "invalid_events": eng.counter("invalid"), "cell_crossings": eng.counter("crossings"),
        **system.info,
    }
    if continued is not None:
        meta["continued_from"] = continued
    if not cost_complete:
        meta["wall_time_note"] = ("resumed from a checkpoint that did not record its cost: "
                                  "wall_time_s misses the processes before it (a lower "
                                  "bound)")
    if stopped is not None:
        meta["stop"] = str(stopped)
    result = RunResult(t=times[:n_done],
                       series={k: np.asarray(v) for k, v in series.items()},
                       snapshots=snapshots, meta=meta)
    if stopped is not None:
        stopped.result = result
        raise stopped
    return result


class Checkpoint(NamedTuple):
    """What :func:`read_checkpoint` reads back (wall_s in wall seconds)."""
    next_sample: int
    series: dict
    snapshots: list
    state: dict
    wall_s: float | None
    continued: dict | None
    cost_complete: bool
    times_done: np.ndarray          # the sample times (t_c) of the samples so far


def write_checkpoint(path, scene, seed, eng, next_sample, series, snapshots, wall_s=None,
                     cost_complete=True, times=None, continued=None):
    """The engine's state, the series and snapshots so far, where to continue, and
    `wall_s`, the wall seconds the run has cost so far over all its processes (so that a
    resumed run reports its whole cost); cost_complete False says that `wall_s` misses
    an earlier process (one resumed from a checkpoint that did not record its cost), so
    that every later resume says so too. `times`: the sample times in t_c the run uses
    (default the scene's); the first `next_sample` are stored. `continued`: the shorter
    run this one continues, kept for every later resume."""
    d = eng.state_dict()
    d["times_done"] = np.asarray(sample_times(scene) if times is None else times,
                                 float)[:next_sample]
    for k, v in series.items():
        d[f"series_{k}"] = np.asarray(v)
    d.update(pack_snapshots(snapshots))
    meta = {"schema": SCHEMA, "kind": "checkpoint", "scene": scene.to_dict(),
            "scene_hash": scene.hash(), "seed": int(seed), "next_sample": int(next_sample),
            "version": VERSION}
    if wall_s is not None:
        meta["wall_time_s"] = float(wall_s)
        if not cost_complete:
            meta["wall_time_complete"] = False
    if continued is not None:
        meta["continued_from"] = dict(continued)
    d["meta_json"] = np.array(json.dumps(meta))
    atomic_savez(path, d, compressed=False)


def read_checkpoint(path, scene, seed):
    """The :class:`Checkpoint` at `path` of `scene`/`seed`: wall_s is None for a
    checkpoint that did not record its cost, and cost_complete False when wall_s is
    missing or misses an earlier process. The checkpoint may also be of a shorter run of
    the same system (:meth:`Scene.continuation_problem`: only name, seeds, t_end,
    n_samples and snapshots after its t_end differ, and its sample times come first in
    this scene's); `continued` is then {"scene_hash", "t_end"} of that run (also when
    the checkpoint is of a continuation already), else None."""
    arrays, meta = read_npz(path, "checkpoint", meta=False)
    if meta is None:
        if "state_pos" in arrays:
            raise InputError(
                f"{path} is a checkpoint of granular-shock 0.1, whose engine state "
                "this version cannot resume; rerun the scene (or finish the run "
                "with version 0.1)")
        raise InputError(f"{path} is not a granular-shock checkpoint")
    if meta.get("kind") != "checkpoint":
        raise InputError(f"{path} is a result file, not a checkpoint")
    with content(path, "checkpoint"):
        whose = f"(scene {meta['scene'].get('name')!r}, seed {meta['seed']})"
        if int(meta["seed"]) != int(seed):
            raise InputError(f"checkpoint {path} belongs to another scene or seed {whose}")
        continued = meta.get("continued_from")
        earlier = scene
        if meta["scene_hash"] != scene.hash():
            try:
                earlier = Scene.from_dict(meta["scene"])
                why = scene.continuation_problem(earlier)
            except InputError as exc:
                why = f"its scene is not readable here ({exc})"
            if why is not None:
                raise InputError(f"checkpoint {path} belongs to another scene or seed "
                                 f"{whose}: {why}")
            if (earlier.t_end, earlier.n_samples) != (scene.t_end, scene.n_samples):
                continued = {"scene_hash": meta["scene_hash"],
                             "t_end": float(earlier.t_end)}
        n_next = int(meta["next_sample"])
        # checkpoints before times_done: the samples were taken on their own scene's grid
        done = np.asarray(arrays["times_done"] if "times_done" in arrays
                          else sample_times(earlier)[:n_next], float)
        if not 0 <= n_next <= len(sample_times(scene)) or done.shape != (n_next,):
            raise ValueError(f"it says {n_next} samples are done but holds "
                             f"{done.shape} sample times")
        state = {k: v for k, v in arrays.items() if k.startswith(("state.", "engine_"))}
        series = {}
        for k in scene.observables:
            a = arrays[f"series_{k}"]
            if len(a) != n_next:
                raise ValueError(f"series {k!r} holds {len(a)} samples, not {n_next}")
            series[k] = list(a)
        snaps = unpack_snapshots({k: v for k, v in arrays.items()
                                  if k.startswith("snapshot")})
        wall = meta.get("wall_time_s")
        return Checkpoint(n_next, series, snaps, state,
                          None if wall is None else float(wall), continued,
                          wall is not None and meta.get("wall_time_complete", True),
                          done)


def check_checkpoint(path, scene, seed, *, resume=False, force=False) -> None:
    """Before any work: the checkpoint `path` can be written, and an existing one is
    neither lost nor foreign. With resume, an existing checkpoint must be of `scene` and
    `seed` (read and checked now); without resume, an existing checkpoint (or any other
    file there) is replaced only with force, since it may hold more progress than the
    new run will make. Raises InputError / OutputError naming the file."""
    from shockbase.errors import OutputError
    from shockbase.files import check_writable

    check_writable(path, "checkpoint")
    if not Path(path).exists():
        return
    if resume:
        read_checkpoint(path, scene, seed)
        return
    if force:
        return
    meta = existing_meta(path)
    if isinstance(meta, dict) and meta.get("kind") == "checkpoint":
        raise OutputError(f"checkpoint {path} exists (scene {meta['scene'].get('name')!r}, "
                          f"seed {meta.get('seed')}, {meta.get('next_sample')} samples done); "
                          "pass --resume to continue it, or --force to start over and "
                          "replace it")
    raise OutputError(f"checkpoint {path} exists and is not a granular-shock checkpoint; "
                      "pass --force to replace it, or choose another --checkpoint")
