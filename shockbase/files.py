"""Writing files so that nothing is lost: atomic replacement, early checks of output
locations, and no silent overwrite of a result that must be kept.

Every writer in the toolkit goes through :func:`atomic_write_text`,
:func:`atomic_write_bytes` or :func:`atomic_savez`: the content goes to a temporary file
beside the target and replaces it with ``os.replace``, so a reader (or a Ctrl-C) never
sees half a file. The file gets mode 0666 less the user's umask (0644 by default), as a
file made by any other tool does.
"""
from __future__ import annotations

import contextlib
import io
import os
import tempfile
import threading
from pathlib import Path

import numpy as np

from .errors import OutputError
from .readers import read_toml  # noqa: F401  (the TOML reader lives in shockbase.readers)

__all__ = ["atomic_write_text", "atomic_write_bytes", "atomic_savez", "atomic_path",
           "check_distinct", "read_toml",
           "check_writable", "same_file", "slug", "umask"]


def slug(text: str, keep: str = "-_.", default: str = "curve") -> str:
    """`text` as a safe file-name part: characters other than letters, digits and `keep`
    become "_" (so no path separator survives), leading/trailing "_" and "." dropped."""
    out = "".join(c if c.isalnum() or c in keep else "_" for c in str(text))
    return out.strip("_.") or default


_UMASK_LOCK = threading.Lock()


def umask() -> int:
    """The process's file-mode creation mask (e.g. 0o022), read without changing it
    where Linux shows it (/proc/self/status), else by setting and restoring it under a
    lock."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def _publish(tmp: Path, path: Path) -> None:
    # mkstemp makes its file 0600; a new output gets the mode any other tool gives it
    # (0666 less the umask: 0644 by default), so colleagues can read it
    os.chmod(tmp, 0o666 & ~umask())
    os.replace(tmp, path)


def _tmp_beside(path: Path) -> Path:
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    return Path(name)


def atomic_write_bytes(path, data: bytes) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _tmp_beside(path)
    try:
        tmp.write_bytes(data)
        _publish(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def atomic_write_text(path, text: str) -> Path:
    return atomic_write_bytes(path, text.encode())


def atomic_savez(path, arrays: dict, compressed: bool = True) -> Path:
    """``np.savez[_compressed]`` of `arrays` to `path` (no pickle), atomically."""
    buf = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buf, **arrays)
    return atomic_write_bytes(path, buf.getvalue())


@contextlib.contextmanager
def atomic_path(path, suffix=""):
    """A temporary path beside `path` for a writer that wants a file name (matplotlib's
    savefig, an animation writer); on success it replaces `path`, on error it is removed.
    `suffix` (e.g. ".gif") lets the writer pick its format from the name."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or ".tmp",
                                dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        _publish(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def check_writable(path, what: str = "output") -> Path:
    """Fail now, before any work, if `path` cannot be written: its folder must exist or
    be creatable and accept a new file (tried with a temporary file, so a read-only file
    system is found even by root), and `path` must not be a folder."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{what} {path} is a folder, not a file")
    parent = path.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create the folder of {what} {path}: "
                          f"{exc.strerror or exc}") from None
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=parent)
    except OSError as exc:
        raise OutputError(f"cannot write {what} {path}: {exc.strerror or exc} (folder "
                          f"{parent})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def same_file(a, b) -> bool:
    """Whether paths `a` and `b` name the same file (after resolving links and ..)."""
    return Path(a).resolve() == Path(b).resolve()


def check_distinct(outputs, inputs, what: str = "output", kind: str = "input") -> None:
    """Refuse, before anything is written, outputs that would land on one of the
    `inputs` (or on each other): e.g. a curve whose sidecar RUN.json is the result's own
    RUN.json. `outputs` and `inputs` are iterables of paths (None skipped), `kind` names
    what the inputs are in the message; raises
    OutputError (with or without force: an input is never replaced by an output)."""
    outs = [Path(p) for p in outputs if p is not None]
    ins = [Path(p) for p in inputs if p is not None]
    for i, p in enumerate(outs):
        for q in ins:
            if same_file(p, q):
                raise OutputError(f"{what} would write {p}, which is the {kind} {q}; "
                                  "choose another output name")
        for o in outs[:i]:
            if same_file(p, o):
                raise OutputError(f"{what} would write {p} twice; choose another output "
                                  "name")
