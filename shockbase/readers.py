"""Reading files: one guarded reader per file kind, through which every reader of the
toolkit goes.

* :func:`read_text` - a text file (UTF-8, with or without a byte-order mark; UTF-16
  with its mark, as spreadsheet programs write "Unicode text");
* :func:`read_json` - a JSON file whose top level is of the expected type;
* :func:`read_toml` - a TOML file (its table);
* :func:`read_npz` - an npz archive of ours (no pickle) and the metadata stored in it
  as ``meta_json``; every array is read inside the guard, so a truncated or corrupt
  archive is found here and not later;
* :func:`content` - a guard around the code that interprets what was read (a key
  missing, a value of the wrong type or shape).

Whatever is wrong with a file - missing, a folder, unreadable, truncated, not of its
kind, of the wrong shape or type - ends in one :class:`~shockbase.errors.InputError`
line that names the file and says what is wrong. The curve format
(:mod:`shockbase.curves`) parses its text from :func:`read_text`.
"""
from __future__ import annotations

import contextlib
import json
import zipfile
import zlib
from pathlib import Path

import numpy as np

from .errors import InputError

__all__ = ["read_bytes", "read_text", "read_json", "read_toml", "read_npz", "npz_meta",
           "is_npz", "content"]

_NPZ_MAGIC = b"PK\x03\x04"
_JSON_KINDS = {dict: "an object {...}", list: "a list [...]"}


def _exists(path, what) -> Path:
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path} is a folder, not a {what} file")
    if not path.exists():
        raise InputError(f"no {what} file {str(path)!r}")
    return path


def _oserror(path, what, exc) -> InputError:
    return InputError(f"cannot read {what} file {path}: {exc.strerror or exc}")


def read_bytes(path, what: str = "input") -> bytes:
    """The bytes of `path` (`what` names what the file should be, for the message)."""
    path = _exists(path, what)
    try:
        return path.read_bytes()
    except OSError as exc:
        raise _oserror(path, what, exc) from None


def decode_text(data: bytes, path, what: str = "text") -> str:
    """`data` as text: UTF-16 when it starts with a UTF-16 byte-order mark, else UTF-8
    (a UTF-8 byte-order mark dropped); a NUL byte or bytes that are not UTF-8 are an
    InputError saying where."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError:
            raise InputError(f"{path}: starts with a UTF-16 byte-order mark but is not "
                             f"UTF-16 text (not a {what} file)") from None
    nul = data.find(b"\0")
    if nul >= 0:
        raise InputError(f"{path}: binary content (a NUL byte at byte {nul}), not a "
                         f"{what} file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a {what} file (byte {exc.start} is not UTF-8 "
                         "text)") from None


def read_text(path, what: str = "text") -> str:
    """The text of `path` (:func:`decode_text`); line ends as written."""
    return decode_text(read_bytes(path, what), path, what)


def read_json(path, what: str = "JSON", kind: type | None = dict):
    """The parsed JSON of `path`; its top level must be of type `kind` (dict by
    default, None for any)."""
    text = read_text(path, what)
    try:
        out = json.loads(text)
    except ValueError as exc:
        raise InputError(f"{path}: not valid JSON ({exc})") from None
    _check_kind(out, kind, path, what)
    return out


def _check_kind(obj, kind, path, what):
    if kind is not None and not isinstance(obj, kind):
        want = _JSON_KINDS.get(kind, kind.__name__)
        got = _JSON_KINDS.get(type(obj), type(obj).__name__)
        raise InputError(f"{path}: a {what} holds {want} at its top level; this one "
                         f"holds {got}")


def read_toml(path, what: str = "TOML") -> dict:
    """The table of the TOML file `path`."""
    import tomllib

    text = decode_text(read_bytes(path, what), path, f"{what} (TOML)")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({' '.join(str(exc).split())})") from None


def is_npz(path) -> bool:
    """Whether `path` is a file that starts like an npz (zip) archive."""
    try:
        with open(path, "rb") as fh:
            return fh.read(4) == _NPZ_MAGIC
    except OSError:
        return False


# what a damaged archive raises inside numpy and zipfile (truncated, bad CRC, a member
# that is not an array, a pickled object, a bad header)
_NPZ_ERRORS = (ValueError, OSError, EOFError, KeyError, zipfile.BadZipFile, zlib.error,
               UnicodeDecodeError, NotImplementedError, SyntaxError)


def read_npz(path, what: str = "result", only=None, meta: bool = True):
    """(arrays, meta) of an npz archive of ours: every array (or the names in `only`)
    read now, and meta the dict stored as ``meta_json`` (None when ``meta`` is False or
    the archive has none and ``meta`` is False). With ``meta`` True an archive without
    metadata is an InputError."""
    path = _exists(path, what)
    if not is_npz(path):
        raise InputError(f"{path} is not a granular-shock {what} (not an npz archive)")
    try:
        with np.load(path, allow_pickle=False) as f:
            names = list(f.files)
            want = names if only is None else [k for k in names if k in set(only)]
            arrays = {k: f[k] for k in want}
            if "meta_json" in names and "meta_json" not in arrays:
                arrays["meta_json"] = f["meta_json"]
    except _NPZ_ERRORS as exc:
        why = " ".join(str(exc).split())[:120]
        raise InputError(f"{path} is not a readable {what}: the archive is damaged or "
                         f"truncated ({type(exc).__name__}: {why})") from None
    raw = arrays.pop("meta_json", None)
    if raw is None:
        if meta:
            raise InputError(f"{path} is not a granular-shock {what} (no metadata)")
        return arrays, None
    try:
        m = json.loads(str(raw[()] if raw.ndim == 0 else raw))
    except (ValueError, TypeError) as exc:
        raise InputError(f"{path}: its metadata is not valid JSON ({exc})") from None
    _check_kind(m, dict, path, f"{what}'s metadata")
    return arrays, m


def npz_meta(path, what: str = "result"):
    """The metadata dict of the npz archive `path` (only ``meta_json`` is read)."""
    return read_npz(path, what, only=("meta_json",))[1]


@contextlib.contextmanager
def content(path, what: str = "file"):
    """Guard around code that interprets what was read from `path`: a missing key, a
    value of the wrong type or shape raised there becomes one InputError naming the
    file (an InputError passes through)."""
    try:
        yield
    except InputError:
        raise
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        kind = {KeyError: "has no entry", IndexError: "is too short"}.get(type(exc))
        detail = f"{kind} {exc}" if kind else f"{type(exc).__name__}: {exc}"
        raise InputError(f"{path} is not a valid {what} ({' '.join(detail.split())[:160]})") \
            from None
