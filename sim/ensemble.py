"""Ensembles: every seed of a scene, on local processes or any executor.

Results are identical for the same seeds whatever the executor (each run depends only
on its scene and seed). After Ctrl-C the runs come back partial (status "interrupted")
rather than lost.
"""
from __future__ import annotations

import os
import socket
from concurrent.futures import (FIRST_COMPLETED, Executor, ProcessPoolExecutor,
                                wait)

from shockbase import checks, signals
from shockbase.errors import InputError

from .core.engine import RunStoppedError
from .core.registry import install, shipped
from .initial import WORKER_BYTES, check_count, check_feasible
from .results import EnsembleResult
from .runner import run_scene
from .scene import Scene, as_scene

__all__ = ["run_ensemble", "make_executor", "default_workers", "check_executor",
           "DaskExecutor"]


def default_workers() -> int:
    """Worker processes when none are asked for: the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def check_executor(executor, max_workers=None) -> None:
    """Refuse, in one line, an `executor` that is neither None nor an object with a
    callable ``submit`` (a concurrent.futures-style executor), and `max_workers` that is
    neither None nor a whole number >= 1. The usual slip: passing the pair that
    :func:`make_executor` returns as the executor."""
    if executor is not None and not callable(getattr(executor, "submit", None)):
        what = type(executor).__name__
        hint = ("make_executor returns a pair: executor, workers = sim.make_executor(...), "
                "then pass executor=executor and the workers separately"
                if isinstance(executor, tuple) else
                'a spec such as "dask://HOST:PORT" goes through sim.make_executor first'
                if isinstance(executor, str) else
                "pass None (local processes) or a concurrent.futures-style executor")
        raise InputError(f"executor must be None or an executor with a submit method, "
                         f"got {checks.short_repr(executor)} (a {what}); {hint}")
    if max_workers is not None:
        checks.integer(max_workers, "max_workers", lo=1)


_QUEUE = None      # a worker's progress queue (set by the pool's initializer)


def _init_worker(queue):
    global _QUEUE
    _QUEUE = queue


def _run_seed(args):
    """One seed in a worker: (scene as a dict, seed, the effect entries registered
    from outside the package that the scene names; a fresh worker process has only the
    package's)."""
    scene_dict, seed, entries = args
    install(entries)
    progress = False
    if _QUEUE is not None:
        from .progress import QueueReporter

        progress = QueueReporter(_QUEUE)
    return run_scene(Scene.from_dict(scene_dict), seed, progress=progress)


def _collect(outcome, runs, state):
    """File one seed's outcome: a RunResult, or a RunStoppedError (inelastic collapse,
    refused cost) carrying the run up to the stop (kept; the first such error is
    re-raised at the end)."""
    if isinstance(outcome, RunStoppedError):
        if getattr(outcome, "result", None) is not None:
            runs.append(outcome.result)
        if state.get("stopped") is None:
            state["stopped"] = outcome
        return
    runs.append(outcome)


def _finish(scene, runs, state):
    if not runs:
        if state.get("stopped") is not None:
            raise state["stopped"]
        raise KeyboardInterrupt("ensemble interrupted before any run finished")
    ens = EnsembleResult(scene, runs)
    if state.get("stopped") is not None:
        exc = state["stopped"]
        exc.result = ens
        raise exc
    return ens


def run_ensemble(scene: Scene, executor: Executor | None = None,
                 max_workers: int | None = None, progress=False,
                 label: str | None = None) -> EnsembleResult:
    """All seeds of `scene`, in parallel on `executor` (any concurrent.futures-style
    executor; default: local processes, `max_workers` of them, default one per core).

    progress : True draws a bar on stderr (sim.progress: per-run updates from local
        processes, completed runs from other executors; ETA from the measured cost);
        `label` names it. Before anything runs, the memory of the runs that go at once
        on local processes is checked against the machine's (sim.initial.check_feasible).
    Ctrl-C: the runs come back partial (status "interrupted"). A run that cannot go on
    (:class:`~sim.RunStoppedError`: an inelastic collapse, or a cost beyond the event
    limit) does not stop the others: the first such error is raised at the end with the
    whole ensemble (the stopped runs cut at the stop) as ``exc.result``.
    """
    from .progress import EnsembleProgress

    as_scene(scene)
    check_executor(executor, max_workers)
    own = executor is None
    serial = own and (len(scene.seeds) == 1 or max_workers == 1)
    workers = 1 if serial else min(len(scene.seeds), max_workers or default_workers())
    if own:
        check_feasible(scene, concurrent=min(workers, len(scene.seeds)))
    bar = EnsembleProgress(label or f"{scene.name}", scene.t_end, scene.seeds,
                           workers=workers, enabled=bool(progress))
    runs, state = [], {}
    try:
        if serial:
            return _serial(scene, bar, runs, state)
        return _parallel(scene, executor, workers, bar, runs, state)
    finally:
        bar.close()


def _serial(scene, bar, runs, state):
    report = bar.update if bar.enabled else False
    try:
        for s in scene.seeds:
            try:
                r = run_scene(scene, s, progress=report)
            except RunStoppedError as exc:
                _collect(exc, runs, state)
                bar.finish(s)
                continue
            _collect(r, runs, state)
            bar.finish(s)
            if not r.complete:
                break
    except KeyboardInterrupt:
        pass
    return _finish(scene, runs, state)


def _parallel(scene, executor, workers, bar, runs, state):
    own = executor is None
    queue = None
    if own:
        if bar.enabled:
            import multiprocessing as mp

            queue = mp.get_context().Queue()
            executor = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                                           initargs=(queue,))
        else:
            executor = ProcessPoolExecutor(max_workers=workers)

    def drain():
        if queue is None:
            return
        try:
            while True:
                bar.update(*queue.get_nowait())
        except Exception:         # noqa: BLE001 - empty (or a broken queue after Ctrl-C)
            pass

    entries = shipped(scene.effects)
    futures = [executor.submit(_run_seed, (scene.to_dict(), s, entries))
               for s in scene.seeds]
    seed_of = dict(zip(futures, scene.seeds))
    outcome = {}
    try:
        waiting = set(futures)
        while waiting:
            try:
                done, waiting = wait(waiting, timeout=0.25 if bar.enabled else None,
                                     return_when=FIRST_COMPLETED)
                drain()
            except KeyboardInterrupt:
                for g in futures:           # the workers get the signal too and
                    g.cancel()              # return what they have
                if own:                     # also when it was sent to this process alone
                    signals.forward_to_children()
                continue
            for f in done:
                if f.cancelled():
                    continue                # cancelled after a Ctrl-C: not run
                exc = f.exception()
                if exc is None:
                    outcome[f] = f.result()
                elif isinstance(exc, RunStoppedError):
                    outcome[f] = exc
                elif isinstance(exc, KeyboardInterrupt):
                    pass                    # interrupted outside run_scene: nothing kept
                else:
                    raise exc
                bar.finish(seed_of[f])
    finally:
        if own:
            executor.shutdown(cancel_futures=True)
        if queue is not None:
            drain()
            queue.close()
            queue.join_thread()
    for f in futures:                       # in seed order
        if f in outcome:
            _collect(outcome[f], runs, state)
    return _finish(scene, runs, state)


def make_executor(spec: str | None, workers: int | None = None):
    """(executor, max_workers) for run_ensemble from a spec: None or "local" (local
    processes, `workers` of them), "serial" (one after another in this process), or
    "dask://HOST:PORT" (a Dask cluster; needs the optional dask[distributed]; the
    executor is a :class:`DaskExecutor`, whose ``shutdown()`` closes the client it
    opened: ``with executor: ...``). The two go to run_ensemble separately:
    ``ex, workers = make_executor(spec); run_ensemble(scene, executor=ex,
    max_workers=workers)``."""
    if workers is not None and workers < 1:
        raise InputError(f"workers must be >= 1, got {workers}")
    if workers is not None and spec in (None, "local"):
        check_count(workers, "local worker processes", WORKER_BYTES,
                    f"use fewer --workers (this machine has {os.cpu_count()} cores)")
    if spec in (None, "local"):
        return None, workers
    if spec == "serial":
        return None, 1
    if isinstance(spec, str) and spec.startswith("dask://"):
        try:
            from dask.distributed import Client
        except ImportError:
            raise InputError("--executor dask://... needs the optional dependency "
                             "dask[distributed]: pip install 'granular-shock[dask]'") from None
        address = spec[len("dask://"):]
        _probe_scheduler(address)
        try:
            client = Client(address, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the Dask scheduler at {address} "
                             f"({type(exc).__name__}: {exc})") from None
        return DaskExecutor(client), workers
    raise InputError(f"unknown executor {spec!r}: use local, serial or dask://HOST:PORT")


class DaskExecutor(Executor):
    """The executor of a Dask client that :func:`make_executor` opened: ``submit`` goes
    to the cluster (``client.get_executor()``), and ``shutdown()`` (or leaving a ``with``
    block) also closes the client, so that the cluster can stop without a client
    trying to reconnect to it."""

    def __init__(self, client):
        self.client = client
        self._executor = client.get_executor()

    def submit(self, fn, /, *args, **kwargs):
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self._executor.shutdown(wait=wait and not cancel_futures)
        self.client.close()


def _probe_scheduler(address, timeout=3.0) -> None:
    """Fail within `timeout` seconds, with one line, when nothing listens at the Dask
    scheduler's address (HOST:PORT, optionally tcp://HOST:PORT); the Dask client itself
    would wait its full connect timeout and then raise."""
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit() or not host:
        raise InputError(f"--executor dask://{address}: the address must be HOST:PORT "
                         "(e.g. dask://10.0.0.5:8786)")
    host = host.strip("[]")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except OSError as exc:
        why = exc.strerror or type(exc).__name__
        raise InputError(f"cannot reach the Dask scheduler at {hostport} ({why}); start "
                         "it (dask scheduler) or check the address") from None
