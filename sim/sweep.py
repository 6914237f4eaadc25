"""Parameter sweeps: one scene file with a ``[sweep]`` table of lists.

Every combination of the listed values (Cartesian product) is a scene of its own; its
output goes to ``OUT/<name>-<scene hash>.npz`` (the name made file-safe, so a name
cannot lead outside OUT) and a run whose file already exists for the same scene hash is
skipped, so a sweep is resumable: run it again after an interruption and only the
missing scenes run. ``OUT/index.json`` maps every output file to the values it was run
with (and its status); a scene that stops early (Ctrl-C, or an inelastic collapse) is
written beside as ``<file>.partial.npz``, which the completed run later replaces.

Keys of ``[sweep]`` are scene keys (``delta``, ``restitution``, ``box``, ...) or
``<effect>.<parameter>`` (``ambient.lam = [0.0, 0.01]``, quoted or not). A documented example:
``data/sweeps/delta_restitution.toml`` (``shock sweep delta_restitution -o OUT`` runs the
bundled copy). Example::

    name = "delta-sweep"
    box = 200.0
    t_end = 1e4
    [sweep]
    delta = [1e-2, 1e-4, 1e-6]
    restitution = [0.1, 0.5]
"""
from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

from shockbase.errors import InputError
from shockbase.files import atomic_write_text, check_writable, slug
from shockbase.readers import content, read_json, read_toml

from .core.engine import RunStoppedError
from .ensemble import run_ensemble
from .initial import check_count, check_feasible
from .results import save_result
from .scene import Scene


INDEX_SCHEMA = "granular-shock/sweep-index/1"
# memory of one sweep point before it runs: its Scene, its index entry and paths, with
# room to spare (the Scene's size: docs/engine-benchmarks.md, "the memory the size
# guards reserve")
SWEEP_POINT_BYTES = 4000


def expand_sweep(d: dict) -> list[Scene]:
    """The scenes of a sweep specification (a scene dict with an optional 'sweep' table).
    Unknown keys, values that are not lists, and values a scene refuses raise
    InputError naming the key (``sweep.<key>``)."""
    import dataclasses

    from .core.registry import EFFECTS

    if not isinstance(d, dict):
        raise InputError(f"a sweep file must be a table of keys, got {type(d).__name__}")
    d = dict(d)
    sweep = d.pop("sweep", {})
    if not isinstance(sweep, dict):
        raise InputError("sweep must be a table of lists, e.g. [sweep] delta = [1e-2, 1e-4]")
    # TOML reads ambient.lam = [...] (unquoted) as a table {"ambient": {"lam": [...]}}
    sweep = {(f"{k}.{sub}" if isinstance(v, dict) else k): (w if isinstance(v, dict) else v)
             for k, v in sweep.items()
             for sub, w in (v.items() if isinstance(v, dict) else [(None, v)])}
    base = Scene.from_dict(d)           # validates the fixed part, names unknown keys
    fields = {f.name for f in dataclasses.fields(Scene)} - {"effects", "name"}
    keys = sorted(sweep)
    for k in keys:
        if "." in k:
            eff, par = k.split(".", 1)
            if eff not in EFFECTS:
                raise InputError(f"sweep.{k}: unknown effect {eff!r}; known: "
                                 f"{', '.join(sorted(EFFECTS))}")
            known = [p.name for p in EFFECTS[eff].params if p.level in ("both", "scene")]
            if par not in known:
                raise InputError(f"sweep.{k}: effect {eff!r} has no parameter {par!r}; "
                                 f"known: {', '.join(known)}")
        elif k not in fields:
            raise InputError(f"sweep.{k}: unknown key; a sweep lists scene keys "
                             f"({', '.join(sorted(fields))}) or effect.parameter")
        if not isinstance(sweep[k], list) or not sweep[k]:
            raise InputError(f"sweep.{k} must be a non-empty list, got {sweep[k]!r}")
    count = math.prod(len(sweep[k]) for k in keys)
    check_count(count, "sweep points (scenes)", SWEEP_POINT_BYTES,
                "shorten the [sweep] lists")
    scenes = []
    for values in itertools.product(*(sweep[k] for k in keys)):
        changes = dict(zip(keys, values))
        effects = {n: dict(p) for n, p in base.effects.items()}
        plain = {}
        for k, v in changes.items():
            if "." in k:                  # e.g. "ambient.lam" sweeps an effect parameter
                eff, par = k.split(".", 1)
                effects.setdefault(eff, {})[par] = v
            else:
                plain[k] = v
        label = ",".join(f"{k}={v}" for k, v in changes.items())
        try:
            scenes.append(base.replace(effects=effects, name=f"{base.name}[{label}]"
                                       if label else base.name, **plain))
        except InputError as exc:
            raise InputError(f"sweep [{label}]: {exc}") from None
    return scenes


def load_sweep(path) -> list[Scene]:
    """The scenes of a sweep file (errors name the file); a bare name is a bundled
    sweep (data/sweeps/NAME.toml)."""
    from shockbase.resources import data_root

    p = Path(path)
    if not p.exists() and p.parent == Path(".") and p.name:
        cand = data_root() / "sweeps" / (p.name if p.suffix == ".toml" else f"{p.name}.toml")
        if cand.is_file():
            p = cand
    spec = read_toml(p, "sweep")
    try:
        return expand_sweep(spec)
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def sweep_values(scene, base_name=None) -> dict:
    """The swept values of a scene made by expand_sweep, from its name's [k=v,...]."""
    name = scene.name
    if "[" not in name or not name.endswith("]"):
        return {}
    out = {}
    for part in name[name.index("[") + 1:-1].split(","):
        k, _, v = part.partition("=")
        out[k] = v
    return out


def output_path(out_dir, scene) -> Path:
    """OUT/<file-safe name>-<scene hash>.npz of one scene of a sweep."""
    stem = slug(scene.name.split("[")[0], default="sweep")
    return Path(out_dir) / f"{stem}-{scene.hash()}.npz"


def _write_index(out_dir, scenes, status) -> Path:
    """OUT/index.json: every output file of the sweep -> its scene's values, hash and
    status, merged with the entries of other sweeps written into the same folder."""
    path = Path(out_dir) / "index.json"
    entries = {}
    if path.exists():
        # an index that is not readable is rebuilt from the outputs (it is only a map)
        try:
            old = read_json(path, "sweep index")
            with content(path, "sweep index"):
                entries = {e["file"]: e for e in old.get("entries", []) if "file" in e}
        except InputError:
            entries = {}
    for s in scenes:
        f = output_path(out_dir, s).name
        entries[f] = {"file": f, "name": s.name, "scene_hash": s.hash(),
                      "values": {k: getattr(s, k) if k in s.to_dict() else
                                 s.effects.get(k.split(".")[0], {}).get(k.split(".")[-1])
                                 for k in sweep_values(s)},
                      "status": status.get(f, entries.get(f, {}).get("status", "missing"))}
    text = json.dumps({"schema": INDEX_SCHEMA, "entries": list(entries.values())},
                      indent=1, default=str)
    return atomic_write_text(path, text + "\n")


def check_sweep(scenes, executor=None, max_workers=None) -> None:
    """Before any run: every scene of the sweep fits this machine (check_feasible, with
    the runs that go at once on local processes), and all of them together stay within
    the event limit in the samples they read."""
    from .core.engine import EVENT_LIMIT
    from .ensemble import check_executor, default_workers
    from .initial import cost_parts

    check_executor(executor, max_workers)
    reads = 0.0
    for s in scenes:
        k = min(len(s.seeds), max_workers or default_workers())
        check_feasible(s, concurrent=k if executor is None else 1)
        reads += cost_parts(s)["sample_reads"] * len(s.seeds)
    if reads > EVENT_LIMIT:
        raise InputError(f"the sweep's {len(scenes):,} scenes read {reads:.2g} particle "
                         f"states in their samples, more than the event limit of "
                         f"{EVENT_LIMIT:.0e} (days of work); shorten the [sweep] lists or "
                         "use fewer samples")


class SweepPaths(list):
    """The output paths of every scene of a sweep, with the sweep's ``status``."""

    status = "complete"


def run_sweep(scenes, out_dir, executor=None, max_workers=None, progress=False,
              log=print) -> SweepPaths:
    """Run every scene whose output is missing; returns the output paths of all scenes
    (a list) whose ``.status`` is "complete", "interrupted" (Ctrl-C: the run in progress
    is written beside as .partial.npz and the sweep stops) or "stopped" (a scene could not
    go on - an inelastic collapse, or a cost beyond the event limit: its runs up to the
    stop are written as .partial.npz, its status in the index says which, and the sweep
    goes on with the others). OUT/index.json lists every file and its values."""
    out_dir = Path(out_dir)
    check_writable(out_dir / "index.json", "sweep output")
    check_sweep(scenes, executor, max_workers)
    paths = SweepPaths(output_path(out_dir, s) for s in scenes)
    status = {p.name: "complete" for p in paths if p.exists()}
    _write_index(out_dir, scenes, status)
    overall = "complete"
    for s, path in zip(scenes, paths):
        if path.exists():
            log(f"skip {s.name}: {path.name} exists")
            continue
        try:
            result = run_ensemble(s, executor=executor, max_workers=max_workers,
                                  progress=progress, label=s.name)
        except RunStoppedError as exc:
            result = getattr(exc, "result", None)
            if result is not None:
                save_result(result, path)
            status[path.name] = exc.status
            _write_index(out_dir, scenes, status)
            log(f"{exc.status} {s.name}: {exc}")
            overall = "stopped"
            continue
        except KeyboardInterrupt:
            status[path.name] = "interrupted"
            _write_index(out_dir, scenes, status)
            paths.status = "interrupted"
            return paths
        written, note = save_result(result, path)
        status[path.name] = result.status
        _write_index(out_dir, scenes, status)
        if not result.complete:
            log(f"interrupted {s.name} -> {written.name}" + (f" ({note})" if note else ""))
            paths.status = "interrupted"
            return paths
        log(f"done {s.name} -> {path.name}")
    paths.status = overall
    return paths
