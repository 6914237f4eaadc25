"""Results of runs and ensembles, and the one file schema for results, snapshots and
checkpoints.

Times in every output are in units of t_c = 1 / (v0 n^(1/d)) (n the number density of
all particles), lengths in particle diameters, velocities in the unit of v0 and delta
(the paper's: v0 = 1 by default, delta = 1e-4 absolute) and masses in particle masses.

A result file is ``NAME.npz`` (arrays, no pickle: ``np.load(path)`` works with the
default ``allow_pickle=False``) plus ``NAME.json`` (the same metadata, also stored in the
npz as ``meta_json``): the schema tag, the kind ("run", "ensemble", "checkpoint"), the
scene, the seeds and their SeedSequence entropy, the package version, wall time, event
counts and status. Snapshots are stored the same way in every kind:
``snapshot{i}_t``, ``snapshot{i}_positions`` (float32), ``snapshot{i}_moving`` (bool),
``snapshot{i}_type`` (int8: 0 E or plain, 1 type I, 2 removed).

Files written by granular-shock 0.1 (no schema tag) load as results; their checkpoints
cannot be resumed by this version (the message says what to do).

Nothing is lost (:func:`check_result_target`, :func:`save_result`): a complete result
goes to ``OUT.npz``; one that is not complete (status "interrupted", "collapsed" when
an inelastic collapse stopped a run, "refused" when its cost would pass the event limit)
goes beside it to ``OUT.partial.npz``, never over
a complete result; an existing complete result is replaced only when asked
(``force``), and the output locations are checked before any work starts.
"""
from __future__ import annotations

import json
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shockbase import VERSION
from shockbase.curves import write_curve
from shockbase.errors import InputError, OutputError
from shockbase.files import (atomic_savez, atomic_write_text, check_distinct,
                             check_writable)
from shockbase.readers import content, is_npz, npz_meta, read_json, read_npz

from .observables import derived
from .scene import Scene

SCHEMA = "granular-shock/2"
UNITS = {"t": "t_c = 1/(v0 n^(1/d))", "length": "particle diameter",
         "velocity": "the unit of v0 and delta", "mass": "particle mass",
         "energy": "mass * velocity^2", "radial_momentum": "mass * velocity"}

__all__ = ["SCHEMA", "UNITS", "Snapshot", "RunResult", "EnsembleResult", "MeanSeries",
           "write_result", "read_result", "load_ensemble", "load_result", "merge_runs",
           "export_curve", "pack_snapshots", "unpack_snapshots", "result_paths", "partial_paths", "check_result_target",
           "save_result", "existing_meta", "is_npz", "stored_scene_hash",
           "scene_differences"]


@dataclass(frozen=True)
class Snapshot:
    """The particles at one time.

    Fields: ``t`` the time (t_c); ``positions`` (N, d) float32 in diameters, wrapped
    into the box; ``moving`` (N,) bool, set once a particle has moved; ``type`` (N,)
    int8: 0 E or plain, 1 type I (ambient effect), 2 removed (hopping); ``diameters``
    (N,) float32 with the sizes effect, else None (unit diameters)."""

    t: float
    positions: np.ndarray
    moving: np.ndarray
    type: np.ndarray
    diameters: np.ndarray | None = None


def pack_snapshots(snaps) -> dict:
    out = {}
    for i, s in enumerate(snaps):
        out[f"snapshot{i}_t"] = np.array(s.t)
        out[f"snapshot{i}_positions"] = s.positions
        out[f"snapshot{i}_moving"] = s.moving
        out[f"snapshot{i}_type"] = s.type
        if s.diameters is not None:
            out[f"snapshot{i}_diameters"] = s.diameters
    return out


def unpack_snapshots(arrays) -> list:
    snaps = []
    i = 0
    while f"snapshot{i}_t" in arrays:
        snaps.append(Snapshot(float(arrays[f"snapshot{i}_t"]), arrays[f"snapshot{i}_positions"],
                              arrays[f"snapshot{i}_moving"], arrays[f"snapshot{i}_type"],
                              arrays[f"snapshot{i}_diameters"]
                              if f"snapshot{i}_diameters" in arrays else None))
        i += 1
    return snaps


@dataclass
class RunResult:
    """One run: series at the sample times plus snapshots and metadata.

    Fields (units in the module docstring):

    * ``t``: sample times (t_c);
    * ``series``: observable name -> array at the times ``t`` (radius in diameters,
      energy in mass velocity^2, ...; ``sim.observables.table()`` lists names and units);
    * ``snapshots``: list of :class:`Snapshot`;
    * ``meta``: seed, scene, version, wall time, event counts, ``meta["status"]``
      ("complete" or "interrupted": then the series hold the samples taken so far).

    Read like an ensemble: ``run.mean(name)`` is the series (derived observables
    included) and ``run.stderr(name)`` NaN (one realisation has no standard error), as
    :class:`EnsembleResult` of one run gives; ``ensemble.series[name]`` is the mean.
    """

    t: np.ndarray
    series: dict
    snapshots: list
    meta: dict

    n_runs = 1

    def mean(self, name) -> np.ndarray:
        """The observable `name` (raw or derived) at the times ``t``, as a float array:
        the mean over this one realisation."""
        if name in self.series:
            return np.asarray(self.series[name], dtype=float)
        extra = derived(self.series)
        if name not in extra:
            raise KeyError(f"no observable {name!r}; have "
                           f"{', '.join(list(self.series) + list(extra))}")
        return np.asarray(extra[name], dtype=float)

    def stderr(self, name) -> np.ndarray:
        """NaN at every sample: one realisation has no standard error."""
        return np.full(np.shape(self.mean(name)), np.nan)

    @property
    def complete(self) -> bool:
        return self.meta.get("status") == "complete"

    @property
    def status(self) -> str:
        """"complete", "interrupted" (Ctrl-C), "collapsed" (an inelastic collapse) or
        "refused" (the rest of the run would cost more events than the limit)."""
        return self.meta.get("status", "complete")

    def arrays(self) -> dict:
        out = {"t": self.t}
        for k, v in self.series.items():
            out[k] = np.asarray(v)
        out.update(derived(self.series))
        out.update(pack_snapshots(self.snapshots))
        return out


class MeanSeries(Mapping):
    """Read-only mapping observable name -> ensemble mean (computed when read), so that
    ``ensemble.series["radius"]`` reads like ``run.series["radius"]``.  Keys are the
    recorded observables; derived ones are read with ``ensemble.mean(name)``."""

    def __init__(self, ensemble):
        self._ens = ensemble

    def __getitem__(self, name):
        if name not in self._ens.runs[0].series:
            raise KeyError(f"no observable {name!r}; have {', '.join(self)}")
        return self._ens.mean(name)

    def __iter__(self):
        return iter(self._ens.runs[0].series)

    def __len__(self):
        return len(self._ens.runs[0].series)

    def __repr__(self):
        return f"MeanSeries({', '.join(self)})"


@dataclass
class EnsembleResult:
    """Per-seed runs and their average with standard errors (ddof = 1).

    Fields: ``scene`` (:class:`sim.Scene`, its times in t_c and lengths in diameters)
    and ``runs`` (list of :class:`RunResult`, one per seed).  ``t`` (t_c) are the sample
    times every run has; ``mean(name)``, ``stderr(name)`` and ``stack(name)`` read an
    observable in its own unit (module docstring); ``series`` maps each recorded
    observable to its mean, as ``RunResult.series`` does for one run.
    """

    scene: Scene
    runs: list

    def __post_init__(self):
        if not self.runs:
            raise InputError("an ensemble needs at least one run")

    @property
    def series(self) -> MeanSeries:
        """Observable name -> mean over the runs (``series["radius"]`` =
        ``mean("radius")``), read like ``RunResult.series``."""
        return MeanSeries(self)

    @property
    def n_runs(self) -> int:
        return len(self.runs)

    @property
    def t(self):
        return self.runs[0].t[: self.n_samples]

    @property
    def n_samples(self) -> int:
        """Samples common to every run (an interrupted run may have fewer)."""
        return min(len(r.t) for r in self.runs)

    @property
    def complete(self) -> bool:
        return len(self.runs) == len(self.scene.seeds) and all(r.complete for r in self.runs)

    @property
    def status(self) -> str:
        """"complete"; "collapsed" or "refused" if a run stopped for that reason (the
        first such run's); else "interrupted" (a run stopped early or a seed is
        missing)."""
        if self.complete:
            return "complete"
        for r in self.runs:
            if r.status in ("collapsed", "refused"):
                return r.status
        return "interrupted"

    def stack(self, name) -> np.ndarray:
        """(n_runs, n_samples, ...) array of one observable (derived ones included),
        cut to the samples every run has."""
        m = self.n_samples
        rows = []
        for r in self.runs:
            rows.append(r.mean(name)[:m])
        return np.stack(rows)

    def mean(self, name):
        """Mean over the runs, ignoring NaN (e.g. the first sample of a derived rate);
        NaN where no run has a value."""
        s = self.stack(name)
        n = np.sum(np.isfinite(s), axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, np.nansum(s, axis=0) / np.maximum(n, 1), np.nan)

    def stderr(self, name):
        """Standard error of the mean over the runs (ddof = 1); NaN with fewer than two
        values."""
        s = self.stack(name)
        if len(s) < 2:
            return np.full(s.shape[1:], np.nan)
        n = np.sum(np.isfinite(s), axis=0)
        with warnings.catch_warnings():
            # columns with fewer than two values are NaN by definition (masked below)
            warnings.filterwarnings("ignore", "Degrees of freedom", RuntimeWarning)
            warnings.filterwarnings("ignore", "invalid value", RuntimeWarning)
            sd = np.nanstd(s, axis=0, ddof=1)
        return np.where(n >= 2, sd / np.sqrt(np.maximum(n, 1)), np.nan)

    def arrays(self) -> dict:
        out = {"t": self.t}
        first = self.runs[0]
        for n in list(first.series) + list(derived(first.series)):
            out[f"{n}_mean"] = self.mean(n)
            out[f"{n}_stderr"] = self.stderr(n)
            out[f"{n}_runs"] = self.stack(n)
        out.update(pack_snapshots(first.snapshots))
        return out

    @property
    def meta(self) -> dict:
        return {"schema": SCHEMA, "kind": "ensemble", "scene": self.scene.to_dict(),
                "scene_hash": self.scene.hash(), "version": VERSION, "units": UNITS,
                "n_runs": len(self.runs), "status": self.status,
                "runs": [r.meta for r in self.runs]}

    @property
    def one_core_seconds(self) -> float:
        return float(sum(float(r.meta.get("wall_time_s", 0.0)) for r in self.runs))


def result_paths(path) -> tuple[Path, Path]:
    """(npz, json) of an output named `path`: '.npz' is appended unless `path` already
    ends in it (so out/r0.1 becomes out/r0.1.npz, never out/r0.npz)."""
    path = Path(path)
    npz = path if path.suffix == ".npz" else path.with_name(path.name + ".npz")
    return npz, npz.with_suffix(".json")


def partial_paths(path) -> tuple[Path, Path]:
    """(npz, json) of the partial result beside the output `path`: OUT.partial.npz."""
    npz, _ = result_paths(path)
    p = npz.with_name(npz.stem + ".partial.npz")
    return p, p.with_suffix(".json")


def existing_meta(path):
    """The metadata of the result or checkpoint file at `path` (npz), None if there is
    no file, or the string "unreadable" for a file that is not one of ours."""
    path = Path(path)
    if not path.exists():
        return None
    try:
        return npz_meta(path)
    except InputError:
        return "unreadable"


def stored_scene_hash(meta):
    """The hash (:meth:`Scene.hash`) of the scene stored in a result's metadata `meta`,
    recomputed under this version's definition: a file written before the hash left out
    the scene's name (granular-shock 0.1.0), or before a scene field was added, still
    matches its scene. The stored ``scene_hash`` when the scene is missing or not
    readable here."""
    try:
        return Scene.from_dict(meta["scene"]).hash()
    except (InputError, KeyError, TypeError):
        return meta.get("scene_hash")


def scene_differences(want, have, ignore=()) -> dict:
    """What makes Scene `have` another scene than `want`: {field: (have's value, want's
    value)} over the fields :meth:`Scene.hash` covers, less those in `ignore` (as in
    :meth:`Scene.to_dict`); empty when they hash alike."""
    a, b = want.to_dict(), have.to_dict()
    full = want.hash()
    return {k: (b[k], a[k]) for k in a
            if k not in ignore and a[k] != b[k] and want.hash(ignore=(k,)) != full}


def check_result_target(path, *, force=False, same_scene_ok=None, protect=(),
                        what="-o") -> tuple[Path, Path]:
    """Check, before any work, that a result can be written to `path` without losing
    anything; returns its (npz, json) paths.

    * every file it may write (OUT.npz, OUT.json, OUT.partial.npz/.json) is writable and
      none of them is one of the `protect` paths (e.g. the run's checkpoint);
    * `path` is not a folder;
    * an existing OUT.npz is replaced only with ``force``, or when it is a complete
      result of the scene `same_scene_ok` (same scene hash: the same seeds give the same
      runs bit for bit, so nothing is lost);
    * an existing OUT.partial.npz of another scene is replaced only with ``force``.
    Raises OutputError (the message names the file and says what to do)."""
    if Path(path).is_dir():
        raise OutputError(f"{what} {path} is a folder; give a file path such as "
                          f"{Path(path) / 'result'} (OUT.npz and OUT.json are written)")
    npz, side = result_paths(path)
    pnpz, pside = partial_paths(path)
    check_distinct((npz, side, pnpz, pside), protect, f"{what} {path}", "checkpoint")
    for p in (npz, side, pnpz, pside):
        check_writable(p, "output")
    if not force:
        meta = existing_meta(npz)
        if meta == "unreadable":
            raise OutputError(f"{npz} exists and is not a granular-shock result; pass "
                              "--force (force=True) to replace it, or choose another output")
        if meta is not None:
            same = (same_scene_ok is not None and meta.get("status") == "complete" and
                    stored_scene_hash(meta) == same_scene_ok.hash())
            if not same:
                kind = "complete" if meta.get("status") == "complete" else \
                    str(meta.get("status", "saved"))
                name = (meta.get("scene") or {}).get("name")
                raise OutputError(f"{npz} already holds a {kind} result (scene {name!r}); "
                                  "pass --force (force=True) to replace it, or choose "
                                  "another output")
        pmeta = existing_meta(pnpz)
        if pmeta == "unreadable" or (pmeta is not None and same_scene_ok is not None and
                                     stored_scene_hash(pmeta) != same_scene_ok.hash()):
            raise OutputError(f"{pnpz} holds a partial result of another scene; pass --force "
                              "(force=True) to replace it, or choose another output")
    return npz, side


def save_result(result, path) -> tuple[Path, str]:
    """Write `result` where nothing is lost; returns (path written or kept, a note).

    A complete result goes to OUT.npz (and a partial result of the same scene beside it,
    now superseded, is removed); any other goes to OUT.partial.npz, unless a partial
    result of the same scene there already holds more samples (then that one is kept:
    the same seeds run the same way, so the shorter one holds nothing new). Call
    :func:`check_result_target` before the work to refuse a replacement up front."""
    npz, _ = result_paths(path)
    pnpz, pside = partial_paths(path)
    h = result.meta.get("scene_hash")
    if result.complete:
        out = write_result(result, npz)
        pm = existing_meta(pnpz)
        if isinstance(pm, dict) and stored_scene_hash(pm) == h:
            pnpz.unlink()
            if pside.exists():
                pside.unlink()
        return out, ""
    n_new = len(result.t)
    pm = existing_meta(pnpz)
    if isinstance(pm, dict) and stored_scene_hash(pm) == h and \
            int(pm.get("n_saved_samples", -1)) > n_new:
        return pnpz, (f"kept the earlier partial result {pnpz.name} "
                      f"({pm['n_saved_samples']} samples; this run has {n_new})")
    return write_result(result, pnpz), ""


def _json(meta) -> str:
    return json.dumps(_finite(meta), indent=1, allow_nan=False)


def _finite(o):
    """JSON has no NaN or infinity: write them as null (strict JSON readers agree)."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        return _finite(o.item())
    return o


def write_result(result, path) -> Path:
    """Write a RunResult or EnsembleResult as NAME.npz plus NAME.json, atomically."""
    npz, side = result_paths(path)
    meta = result.meta if isinstance(result, EnsembleResult) else {
        "schema": SCHEMA, "kind": "run", **result.meta}
    arrays = result.arrays()
    meta = {**meta, "n_saved_samples": int(len(arrays["t"]))}
    text = _json(meta)
    arrays["meta_json"] = np.array(text)
    atomic_savez(npz, arrays)
    atomic_write_text(side, text + "\n")
    return npz


def read_result(path) -> tuple[dict, dict]:
    """(arrays, meta) of a file written by `write_result` (or by granular-shock 0.1)."""
    npz, _ = result_paths(path)
    if Path(path).is_dir():
        npz = Path(path)
    arrays, meta = read_npz(npz, "result")
    if meta.get("kind") == "checkpoint":
        raise InputError(f"{npz} is a checkpoint, not a result; resume it with "
                         "shock simulate --checkpoint ... --resume")
    with content(npz, "result file"):
        if not isinstance(meta.get("scene"), dict):
            raise TypeError("its metadata has no scene table")
        t = arrays["t"]
        if t.ndim != 1 or t.dtype.kind not in "fi":
            raise ValueError(f"its time axis t has shape {t.shape} and dtype {t.dtype}")
    return arrays, meta


def load_ensemble(path) -> EnsembleResult:
    """The EnsembleResult of a file written by ``write_result(ensemble, path)``: per-run
    series of the scene's observables (derived ones are recomputed), the run metadata,
    and the snapshots of the first run (the only ones an ensemble file stores)."""
    return _ensemble_of(*read_result(path), path)


def _ensemble_of(arrays, meta, path) -> EnsembleResult:
    """The EnsembleResult of an ensemble's file (its arrays and meta from read_result)."""
    if "runs" not in meta or "n_runs" not in meta:
        raise InputError(f"{path} holds a single run, not an ensemble")
    with content(path, "ensemble file"):
        scene = _scene_of(meta, path)
        t = arrays["t"]
        snaps = unpack_snapshots(arrays)
        runs = []
        for j, rm in enumerate(meta["runs"]):
            if not isinstance(rm, dict):
                raise TypeError(f"run {j}'s metadata is a {type(rm).__name__}")
            series = {n: _series(arrays[f"{n}_runs"][j], len(t), n)
                      for n in scene.observables}
            runs.append(RunResult(t=t, series=series, snapshots=snaps if j == 0 else [],
                                  meta=rm))
        return EnsembleResult(scene, runs)


def load_result(path) -> "RunResult | EnsembleResult":
    """The result in a file written by :func:`write_result`, read back as what was
    written: a :class:`RunResult` for a run's file, an :class:`EnsembleResult` for an
    ensemble's, so that both read the same way (``res.t``, ``res.series[name]``,
    ``res.mean(name)``, ``res.stderr(name)``, ``res.n_runs``). Series are the scene's
    recorded observables (derived ones are recomputed by ``mean``); units as in the
    module docstring (times in t_c, lengths in diameters)."""
    arrays, meta = read_result(path)
    if "runs" in meta:
        return _ensemble_of(arrays, meta, path)
    return _run_of(arrays, meta, path)


def _run_of(arrays, meta, path) -> "RunResult":
    """The RunResult of a single run's file (its arrays and meta from read_result)."""
    with content(path, "result file"):
        scene = _scene_of(meta, path)
        t = arrays["t"]
        series = {n: _series(arrays[n], len(t), n) for n in scene.observables}
        return RunResult(t, series, unpack_snapshots(arrays), meta)


def _scene_of(meta, path) -> Scene:
    """The scene recorded in a file's metadata (errors name the file)."""
    try:
        return Scene.from_dict(meta["scene"])
    except InputError as exc:
        raise InputError(f"{path}: its scene is not readable ({exc})") from None


def _series(a, n, name) -> np.ndarray:
    """A recorded series checked against the file's time axis (n samples)."""
    a = np.asarray(a)
    if a.shape[:1] != (n,) or a.dtype.kind not in "fiub":
        raise ValueError(f"series {name!r} has shape {a.shape} and dtype {a.dtype}, the "
                         f"time axis {n} samples")
    return a


def merge_runs(paths, scene: Scene) -> EnsembleResult:
    """One ensemble of `scene` from result files of its realisations (each holding one
    run or an ensemble, e.g. one `shock simulate --seed S` per seed, run apart). Every
    run must be complete and of the same physics as `scene`: the scenes may differ only
    in their name and seeds (the ensemble takes `scene`'s name and the runs' seeds)."""
    want = scene.hash(ignore=("seeds",))
    runs = []
    for path in paths:
        arrays, meta = read_result(path)
        if "runs" not in meta:                # a single run's file
            ens = EnsembleResult(_scene_of(meta, path), [_run_of(arrays, meta, path)])
        else:
            ens = load_ensemble(path)
        if ens.scene.hash(ignore=("seeds",)) != want:
            diff = scene_differences(scene, ens.scene, ignore=("seeds",))
            raise InputError(f"{path}: its scene differs from {scene.name!r} in "
                             f"{', '.join(sorted(diff))}")
        for r in ens.runs:
            if r.meta.get("status") != "complete":
                raise InputError(f"{path}: run of seed {r.meta.get('seed')} is not complete")
            runs.append(r)
    seeds = [int(r.meta["seed"]) for r in runs]
    if len(set(seeds)) != len(seeds):
        raise InputError(f"seeds repeat across the files: {seeds}")
    order = np.argsort(seeds)
    return EnsembleResult(scene.replace(seeds=tuple(sorted(seeds))), [runs[i] for i in order])


def export_curve(result_path, out_csv, observable="radius", command=None,
                 force=False) -> Path:
    """Write one ensemble observable as a curve (shockbase.curves, read by `fitting`):
    CSV (t, R, sigma_R = standard error over the realisations) and a JSON sidecar naming
    the scene that made it, its seeds, the package version and the units (t in t_c, R in
    diameters). Points with a non-positive or non-finite value are left out. An existing
    curve exported from another result or observable is replaced only with `force`
    (one of the same scene hash and observable holds the same numbers)."""
    out_csv = Path(out_csv)
    if out_csv.suffix.lower() != ".csv":
        raise InputError(f"a curve is a .csv file; got {out_csv}")
    out_side = out_csv.with_suffix(".json")
    # the curve's sidecar must not be the result's own JSON (RUN.npz -o RUN.csv)
    check_distinct((out_csv, out_side), result_paths(result_path), f"-o {out_csv}",
                   "result's own file")
    arrays, meta = read_result(result_path)
    key = f"{observable}_mean"
    if key not in arrays:
        names = sorted(k[:-5] for k in arrays if k.endswith("_mean"))
        raise InputError(f"{result_path} has no observable {observable!r}; it has "
                         f"{', '.join(names) or 'none (a single run, not an ensemble)'}")
    if not force and (out_csv.exists() or out_side.exists()):
        try:
            old = read_json(out_side, "curve sidecar")
            same = (old["method"]["scene_hash"] == meta["scene_hash"] and
                    old["columns"]["R"] == f"ensemble mean of {observable}" and
                    old["method"].get("realisations") == meta.get("n_runs", 1))
        except (InputError, KeyError, TypeError, AttributeError):
            same = False
        if not same:
            raise OutputError(f"{out_csv} exists and holds another curve; pass --force "
                              "(force=True) to replace it, or choose another output")
    with content(result_path, "result file"):
        t = arrays["t"]
        R = _series(arrays[key], len(t), key).astype(float)
        se = arrays.get(f"{observable}_stderr")
        se = None if se is None else _series(se, len(t), f"{observable}_stderr")
        keep = np.isfinite(R) & (R > 0)
        scene = meta["scene"]
        has_se = se is not None and bool(np.all(np.isfinite(se[keep]) & (se[keep] > 0)))
        side = {
            "name": Path(out_csv).stem, "synthetic": False, "simulated": True,
            "d": scene["dim"],
            "title": f"simulated {observable}, scene {scene['name']} (L = {scene['box']}, "
                     f"r = {scene['restitution']}, delta = {scene['delta']})",
            "source": "granular-shock event-driven simulation",
            "method": {"scene": scene, "scene_hash": meta["scene_hash"],
                       "version": meta["version"], "command": command,
                       "realisations": meta.get("n_runs", 1)},
            "licence": "MIT (same as the project)",
            "columns": {"t": "time", "R": f"ensemble mean of {observable}",
                        "sigma_R": "standard error over the realisations"},
            "units": {"t": "t_c = 1/(v0 n^(1/d))", "R": "particle diameters",
                      "sigma_R": "particle diameters"},
        }
    return write_curve(out_csv, t[keep], R[keep], se[keep] if has_se else None, meta=side,
                       fmt=("%.10g", "%.10g", "%.6g"),
                       header_comment=f"simulated: {observable} of scene {scene['name']!r} "
                       f"({meta.get('n_runs', 1)} realisations); metadata in the .json "
                       "sidecar")
