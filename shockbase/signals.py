"""Stopping on a signal: SIGINT (Ctrl-C), SIGTERM (what a batch scheduler such as SLURM
sends before it kills a job, and ``kill``'s default) and SIGHUP (a closed terminal) all
stop a command the same way.

:func:`stop_on_signals` (used by the ``shock`` command) turns the first of them into
:class:`Interrupted`, a ``KeyboardInterrupt``, so every place that keeps a partial result
on Ctrl-C (the runs between compiled chunks, ensembles, sweeps, figures) keeps it on
the other signals too; the command then exits with status 128 + the signal's number
(:func:`exit_status`: 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP). A second signal
to the same process ends it at once (status 128 + its number; its worker processes
are killed), whatever it was doing:
files are written atomically, so at worst the partial result of that moment is missing.
Worker processes forked from the command inherit the handler: they stop their run on
the first signal and ignore repeats, so the command's own forwarding
(:func:`forward_to_children`) cannot cut short the partial result they are returning.
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

__all__ = ["Interrupted", "stop_on_signals", "deferred", "received", "exit_status",
           "forward_to_children", "SIGNALS"]

SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP")
                if hasattr(signal, n))
_state = {"owner": None, "received": None}


class Interrupted(KeyboardInterrupt):
    """The run was stopped by signal `signum` (a KeyboardInterrupt, so code that keeps
    a partial result on Ctrl-C keeps it here too)."""

    def __init__(self, signum: int):
        self.signum = int(signum)
        super().__init__(f"stopped by {signal.Signals(self.signum).name}")


def _handler(signum, frame):
    if _state.get("defer") and _state["received"] is None:
        _state["received"] = signum         # raised when the deferred block ends
        return
    if _state["received"] is not None:
        if os.getpid() == _state["owner"]:
            name = signal.Signals(signum).name
            try:
                sys.stderr.write(f"shock: second signal ({name}): stopping at once\n")
                sys.stderr.flush()
                _kill_children()        # no worker outlives the command
            finally:
                os._exit(128 + signum)
        return          # a worker already stopping: the command decides
    _state["received"] = signum
    _state["raised"] = True
    raise Interrupted(signum)


@contextlib.contextmanager
def deferred():
    """Within the block (writing a result that is complete), a first signal is held and
    raised as :class:`Interrupted` when the block ends, so that what is being written is
    written whole; a second signal still ends the process at once."""
    before = _state.get("defer", False)
    _state["defer"] = True
    try:
        yield
    finally:
        _state["defer"] = before
    if not before and _state["received"] is not None and _state["owner"] is not None \
            and not _state.get("raised"):
        _state["raised"] = True
        raise Interrupted(_state["received"])


def received() -> int | None:
    """The number of the first signal received under :func:`stop_on_signals`, or None."""
    return _state["received"]


def exit_status(default: int = signal.SIGINT) -> int:
    """128 + the number of the signal that stopped the command (`default`, SIGINT, when
    none was received under the handler, e.g. a KeyboardInterrupt raised directly)."""
    return 128 + int(_state["received"] or default)


def forward_to_children() -> None:
    """Send SIGINT to this process's worker processes (multiprocessing children), so
    that a signal sent to the command alone (``kill -TERM PID``) stops its workers'
    runs too, which then return what they have."""
    import multiprocessing

    for child in multiprocessing.active_children():
        with contextlib.suppress(OSError, TypeError):
            os.kill(child.pid, signal.SIGINT)


def _kill_children() -> None:
    import multiprocessing

    for child in multiprocessing.active_children():
        with contextlib.suppress(OSError, TypeError):
            os.kill(child.pid, signal.SIGKILL)


@contextlib.contextmanager
def stop_on_signals():
    """Within the block, SIGINT, SIGTERM and SIGHUP raise :class:`Interrupted` in the
    main thread (module doc); the previous handlers come back afterwards. Outside the
    main thread this does nothing (Python delivers signals to the main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.getsignal(s) for s in SIGNALS}
    _state.update(owner=os.getpid(), received=None, defer=False, raised=False)
    try:
        for s in SIGNALS:
            signal.signal(s, _handler)
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        _state["owner"] = None
