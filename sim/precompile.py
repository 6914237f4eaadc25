"""Compile the kernels a job's scenes will need, ahead, in background processes.

A configuration's first compilation takes about a minute of one core (Numba). A job
that runs several scenes (``shock demo``: about ten configurations) would otherwise
compile each one when its first run starts, one after the other, while the other cores
wait. :class:`Precompile` starts them all at once in a pool of processes, so that they
compile side by side, and beside the job's runs and fits. A run whose configuration is
still being compiled waits for it and then loads it from the cache (the compile lock of
:func:`sim.core.build.compile_entry_points`), so no configuration is compiled twice
and no two processes write the same cache file.

A scene's kernels are compiled by building the initial state and engine of a small copy
of it (one seed, a box of at most :data:`SMALL_BOX`), which compiles every kernel entry
point its runs call (and the initial-state functions) for the same configuration. The
kernel folder keeps an index (``precompiled.json``: scene key -> kernel modules), so a
job whose kernels are all compiled starts no process at all. A warm-up that meets a
configuration another process is compiling moves on to the next scene instead of waiting.
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
from concurrent.futures import ProcessPoolExecutor
from functools import partial

from shockbase.errors import ShockError

from .core import build
from .scene import Scene

__all__ = ["Precompile", "warm_scene", "kernel_key"]

SMALL_BOX = 40.0        # diameters: a few hundred particles, built in well under a second
INDEX = "precompiled.json"
MAX_AT_ONCE = 4         # warm-up processes at most with at_once (about 0.3 GB each)


def kernel_key(scene: Scene) -> str:
    """What of `scene` decides which kernels its runs use (dimension, boundary, impulse,
    effects with their parameters, observables): scenes with equal keys use the same
    configurations. (Coarser than the configuration only costs a redundant warm-up,
    which finds the cache or the lock.) The kernels' source is part of the key: after
    the template or the registry changes (a new version), the modules the index named
    are not the ones the runs load, though still compiled."""
    d = scene.to_dict()
    keep = {k: d.get(k) for k in ("dim", "boundary", "impulse", "effects", "observables")}
    keep["sticky"] = scene.sticky
    keep["kernel_source"] = build.source_digest()
    text = json.dumps(keep, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _small(scene: Scene) -> Scene:
    return scene.replace(box=min(scene.box, SMALL_BOX), seeds=scene.seeds[:1],
                         snapshot_times=())


def warm_scene(scene_dict: dict) -> list[str] | None:
    """Compile (or load from the cache) every kernel the runs of a scene (given as
    :meth:`Scene.to_dict`) use, by building the initial state and engine of its first
    seed in a small copy of it (the scene itself if the copy is refused); returns the
    names of the kernel modules it needed, or None when it stopped at one that another
    process is compiling (that one will be ready for the runs, which wait for it;
    waiting here would only hold up the next warm-up)."""
    from .initial import build_system

    scene = Scene.from_dict(scene_dict)
    with build.recording() as names, build.ahead():
        try:
            try:
                small = _small(scene)
                build_system(small, small.seeds[0])
            except ShockError:
                build_system(scene, scene.seeds[0])
        except build.CompileBusy:
            return None
    return sorted(set(names))


def _read_index(folder) -> dict:
    try:
        data = json.loads((folder / INDEX).read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _write_index(folder, key: str, names: list) -> None:
    data = _read_index(folder)
    data[key] = names
    tmp = folder / f"{INDEX}.{os.getpid()}.tmp"
    try:
        tmp.write_text(json.dumps(data, sort_keys=True, indent=0))
        os.replace(tmp, folder / INDEX)
    except OSError:                 # an index that cannot be written only costs time
        pass


def _init_worker(announce: bool) -> None:
    # A warm-up process is the parent's to stop: Ctrl-C is ignored (the parent stops
    # the pool) and the other signals get their default action back, because the
    # handler forked from the command (shockbase.signals) would raise in an idle
    # worker and print a traceback when the pool terminates it at the job's end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    if announce:
        build.announce_on_stderr()


def _stop_pool(pool) -> None:
    """Stop `pool` at once: no new warm-up starts, the ones under way are terminated
    (the caches they wrote are kept), and every worker has exited on return."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:             # a warm-up still under way is no longer needed
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join()


class Precompile:
    """Compile the kernels of `scenes` (in the order given, each distinct configuration
    once) in `workers` background processes (default one per core), starting now.
    Scenes whose kernels the index says are compiled are skipped; sticky scenes need
    none. A warm-up that fails is reported in one line on the logger
    ``granular_shock.kernels`` (the run then compiles for itself and reports its own
    error, if any). at_once=True starts every warm-up at once (one process each, at
    most :data:`MAX_AT_ONCE`), for a job that has other work for the cores before its
    first run (``shock demo``): the configurations then compile side by side instead
    of the last ones holding up the runs at the end. Use as a context manager, or call
    :meth:`close` when the job ends (stops the warm-ups still under way; the caches
    they wrote are kept)."""

    def __init__(self, scenes, workers: int | None = None, at_once: bool = False):
        from .ensemble import default_workers

        self.folder = build.kernel_dir()
        self._closing = False
        self._pool = None
        self.failures: list[str] = []
        index = _read_index(self.folder)
        jobs = {}
        for s in scenes:
            key = kernel_key(s)
            if s.sticky or key in jobs:
                continue
            names = index.get(key)
            if names and all(build.is_compiled(n, self.folder) for n in names):
                continue
            jobs[key] = s
        self.scenes = list(jobs.values())
        if not jobs:
            return
        n = max(1, min(len(jobs), MAX_AT_ONCE if at_once else workers or default_workers()))
        self._pool = ProcessPoolExecutor(max_workers=n, initializer=_init_worker,
                                         initargs=(build.announcing(),))
        self.futures = []
        for key, s in jobs.items():
            f = self._pool.submit(warm_scene, s.to_dict())
            f.add_done_callback(partial(self._done, key, s.name))
            self.futures.append(f)

    def _done(self, key, name, fut) -> None:
        if self._closing or fut.cancelled():
            return
        exc = fut.exception()
        if exc is None:
            if fut.result() is not None:
                _write_index(self.folder, key, fut.result())
            return
        text = " ".join((str(exc) or type(exc).__name__).split())
        msg = (f"could not compile the kernels of scene {name} ahead "
               f"({type(exc).__name__}: {text}); its runs compile them")
        self.failures.append(msg)
        build.LOG.warning("%s", msg)

    def wait(self) -> None:
        """Wait until every warm-up has finished (tests, benchmarks)."""
        from concurrent.futures import wait

        if self._pool is not None:
            wait(self.futures)

    def close(self) -> None:
        if self._pool is None:
            return
        self._closing = True
        _stop_pool(self._pool)
        self._pool = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
