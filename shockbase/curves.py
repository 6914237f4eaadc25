"""The one curve format R(t): a CSV file plus a JSON sidecar. Written and read here, for
the simulation's export (``shock export``) and for the fits (``shock fit``).

Project format::

    # comment lines start with '#'
    t,R,sigma_R
    1.0,3.2,0.1
    ...

Column names are matched loosely ("t", "time", "t [t_s]"; "R", "radius"; "sigma_R",
"sigma", "R_err", "dR"); a sidecar ``<same name>.json`` holds metadata: ``units``,
``source``, ``method``, ``licence``, ``d`` and ``synthetic`` (true for made-up stand-ins,
which every label then says). WebPlotDigitizer exports are read too: bare "x,y" rows
(one dataset) or, with "export all", a first row of dataset names and a second row
"X,Y,X,Y,..."; ';'-separated files with decimal commas as well. Digitized points come in
click order, so WebPlotDigitizer curves are sorted by t on reading (``sort=False`` keeps
the order).
"""
from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InputError
from .files import atomic_write_text
from .readers import read_json, read_text

__all__ = ["Curve", "load_curves", "load_curve", "read_metadata", "write_curve"]

_T = {"t", "time", "x"}
_R = {"r", "radius", "y", "r(t)"}
_S = {"sigma_r", "sigma", "r_err", "err", "dr", "sigmar", "error", "yerr", "sigma_y"}


@dataclass
class Curve:
    """One curve R(t) as read from a file.

    Fields: ``t`` times and ``R`` radii (float arrays, in the units the sidecar's
    ``units`` names: t_c and particle diameters for simulated curves, t_s and R_s for the
    synthetic experiment-like ones); ``sigma`` the 1-sigma error of R in R's unit, or
    None; ``name``; ``meta`` the JSON sidecar (units, source, method, licence,
    ``synthetic``); ``fmt`` the format it was read from ("project" or
    "webplotdigitizer")."""

    t: np.ndarray
    R: np.ndarray
    sigma: np.ndarray | None = None
    name: str = ""
    meta: dict = field(default_factory=dict)
    fmt: str = "project"

    @property
    def synthetic(self) -> bool:
        return bool(self.meta.get("synthetic", False))

    @property
    def label(self) -> str:
        """The name to show: made-up data always say SYNTHETIC."""
        label = self.name or "curve"
        if self.synthetic and "synthetic" not in label.lower():
            label = "SYNTHETIC " + label
        return label


def _norm(name):
    name = name.strip().strip('"').lower()
    name = re.split(r"[\s\[\(/]", name, maxsplit=1)[0] if name else name
    return name


def _is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


_DECIMAL_COMMA = re.compile(r"^[+-]?(\d+,\d*|,\d+)([eE][+-]?\d+)?$")
_DELIM_NAMES = {",": "comma", ";": "semicolon", "\t": "tab", None: "whitespace"}


def _delimiter(lines):
    """The column separator of the first data lines: ';' or tab if any has one, else
    ',' - unless the commas are decimal commas between whitespace-separated columns -
    else whitespace (None)."""
    head = lines[:5]
    for d in (";", "\t"):
        if any(d in ln for ln in head):
            return d
    commas = [ln for ln in head if "," in ln]
    if commas and not all(_decimal_comma_row(ln) for ln in commas):
        return ","
    return None


def _decimal_comma_row(line) -> bool:
    """Whether `line` is whitespace-separated numbers with decimal commas ("1,5  3,2")."""
    toks = line.split()
    return len(toks) >= 2 and all(_is_number(t) or _DECIMAL_COMMA.match(t) for t in toks)


def _rows(text):
    """(rows of stripped cells, the separator) of a curve file's text; comment lines
    ('#') and blank lines dropped, decimal commas read as points when the separator is
    not a comma."""
    lines = [ln.replace("\ufeff", "") for ln in text.splitlines()]
    lines = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        return [], ","
    delim = _delimiter(lines)
    if delim is None:
        rows = [ln.split() for ln in lines]
        width = max((len(r) for r in rows[1:]), default=0)
        if len(rows) > 1 and len(rows[0]) > width:
            # a header whose names hold spaces ("t [t_c]  R (diameters)"): names are
            # then apart by two or more spaces
            rows[0] = [c for c in re.split(r"\s{2,}", lines[0].strip()) if c]
    else:
        rows = list(csv.reader(io.StringIO("\n".join(lines)), delimiter=delim))
    rows = [[c.strip() for c in r] for r in rows]
    if delim != ",":  # a locale with decimal commas
        rows = [[c.replace(",", ".") if _DECIMAL_COMMA.match(c) else c for c in r]
                for r in rows]
    return rows, delim


def read_metadata(path) -> dict:
    """The JSON sidecar of a CSV (same stem, .json), or {} if there is none."""
    side = Path(path).with_suffix(".json")
    if side.exists():
        return read_json(side, "curve sidecar (JSON)")
    return {}


def _floats(col, path, what, delim=","):
    out = []
    for i, c in enumerate(col):
        if c == "":
            out.append(np.nan)
            continue
        try:
            out.append(float(c))
        except ValueError:
            raise InputError(f"{path}: {what} row {i + 1}: {c!r} is not a number (read as "
                             f"{_DELIM_NAMES[delim]}-separated columns)") from None
    return np.array(out, dtype=float)


def load_curves(path, sort=None) -> list[Curve]:
    """All curves in a CSV file (one for the project format, one per WebPlotDigitizer
    dataset). ``sort`` (default: True for WebPlotDigitizer, False otherwise) sorts by t."""
    path = Path(path)
    rows, delim = _rows(read_text(path, "data"))
    if not rows:
        raise InputError(f"{path}: no data rows")
    meta = read_metadata(path)
    first = rows[0]
    curves = []
    if all(_is_number(c) for c in first if c != ""):
        # headerless: WebPlotDigitizer "x,y" (one dataset), or t,R[,sigma] columns
        data = [r for r in rows if any(c for c in r)]
        if not data:
            raise InputError(f"{path}: no data rows (only empty cells)")
        width = {len(r) for r in data}
        if min(width) < 2:
            raise InputError(f"{path}: expected two columns x,y in every row")
        if width - {2, 3} or len(width) > 1:
            raise InputError(f"{path}: a headerless file needs 2 (t,R) or 3 (t,R,sigma_R) "
                             f"columns in every row; found rows of {sorted(width)} columns")
        t = _floats([r[0] for r in data], path, "x", delim)
        R = _floats([r[1] for r in data], path, "y", delim)
        S = _floats([r[2] for r in data], path, "sigma", delim) if width == {3} else None
        fmt = "webplotdigitizer" if S is None else "project"
        curves.append(Curve(t, R, S, str(meta.get("name", path.stem)), dict(meta), fmt))
    elif len(rows) > 1 and all(_norm(c) in ("x", "y") for c in rows[1] if c) and \
            not any(_norm(c) in (_T | _R) - {"x", "y"} for c in first if c):
        # WebPlotDigitizer "export all": names row, X/Y row, data
        names, body = first, rows[2:]
        fmt = "webplotdigitizer"
        for j in range(0, len(rows[1]) - 1, 2):
            col_t = [r[j] if j < len(r) else "" for r in body]
            col_R = [r[j + 1] if j + 1 < len(r) else "" for r in body]
            t = _floats(col_t, path, f"column {j + 1}", delim)
            R = _floats(col_R, path, f"column {j + 2}", delim)
            keep = ~(np.isnan(t) & np.isnan(R))
            name = names[j] if j < len(names) and names[j] else f"{path.stem}_{j // 2 + 1}"
            curves.append(Curve(t[keep], R[keep], None, name, dict(meta), fmt))
    else:
        fmt = "project"
        header = [_norm(c) for c in first]
        raw = [c.strip().lower() for c in first]

        def find(names, what, required=True):
            for i, (h, r) in enumerate(zip(header, raw)):
                if h in names or r in names:
                    return i
            if required:
                raise InputError(f"{path}: no {what} column in header {first}")
            return None

        it, iR = find(_T, "time (t)"), find(_R, "radius (R)")
        iS = find(_S, "sigma", required=False)
        body = rows[1:]
        width = max((len(r) for r in body), default=0)
        if body and max(it, iR) >= width:
            raise InputError(f"{path}: the header {first} names {len(first)} columns but "
                             f"the rows hold at most {width} ({_DELIM_NAMES[delim]}-"
                             "separated); no row has the time and radius columns")
        t = _floats([r[it] if it < len(r) else "" for r in body], path, "t", delim)
        R = _floats([r[iR] if iR < len(r) else "" for r in body], path, "R", delim)
        S = None if iS is None else _floats([r[iS] if iS < len(r) else "" for r in body],
                                            path, "sigma", delim)
        curves.append(Curve(t, R, S, str(meta.get("name", path.stem)), dict(meta), fmt))
    for c in curves:
        if len(c.t) == 0:
            which = f"dataset {c.name!r} has " if len(curves) > 1 else ""
            raise InputError(f"{path}: {which}no data rows (only a header)")
    do_sort = (fmt == "webplotdigitizer") if sort is None else sort
    if do_sort:
        for c in curves:
            o = np.argsort(c.t, kind="stable")
            c.t, c.R = c.t[o], c.R[o]
            if c.sigma is not None:
                c.sigma = c.sigma[o]
    return curves


def load_curve(path, dataset=None, sort=None) -> Curve:
    """One curve from a CSV; ``dataset`` (name or index) picks one of several."""
    curves = load_curves(path, sort=sort)
    if dataset is None:
        if len(curves) > 1:
            raise InputError(f"{path} holds {len(curves)} datasets "
                             f"({', '.join(c.name for c in curves)}); pass dataset=")
        return curves[0]
    if isinstance(dataset, int):
        return curves[dataset]
    for c in curves:
        if c.name == dataset:
            return c
    raise InputError(f"{path}: no dataset {dataset!r}; have "
                     f"{', '.join(c.name for c in curves)}")


def write_curve(path, t, R, sigma=None, meta=None, fmt=("%.6g", "%.6g", "%.6g"),
                header_comment=None) -> Path:
    """Write the project CSV (and its JSON sidecar if `meta` is given), atomically, with
    deterministic bytes. `fmt` is one printf format or one per column (t, R, sigma_R)."""
    path = Path(path)
    ft, fr, fs = (fmt, fmt, fmt) if isinstance(fmt, str) else fmt
    lines = []
    if header_comment:
        lines += [f"# {ln}" for ln in header_comment.splitlines()]
    lines.append("t,R" + (",sigma_R" if sigma is not None else ""))
    for i in range(len(t)):
        row = [ft % t[i], fr % R[i]] + ([fs % sigma[i]] if sigma is not None else [])
        lines.append(",".join(row))
    atomic_write_text(path, "\n".join(lines) + "\n")
    if meta is not None:
        atomic_write_text(path.with_suffix(".json"),
                          json.dumps(meta, indent=2, sort_keys=True) + "\n")
    return path
