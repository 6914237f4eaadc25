"""Run scenes: build the system, sample observables, snapshots, checkpoints, ensembles.

Times in every output are in units of t_c = 1 / (v0 n^(1/d)) (n the number density of
all particles), lengths in particle diameters, velocities in the unit of v0 and delta
(the paper's: v0 = 1 by default, delta = 1e-4 absolute) and masses in
particle masses.

Output of a run or an ensemble is one ``.npz`` file of arrays plus a ``.json`` sidecar
(the same metadata is stored inside the npz as ``meta_json``): the scene, the seeds and
their SeedSequence entropy, the package version, wall time, event counts and status.
No pickle anywhere: ``np.load(path)`` works with the default ``allow_pickle=False``.
"""
from __future__ import annotations

import json
import math
import os
import sys
import time
import warnings
from concurrent.futures import CancelledError, Executor, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .configs import impulse, lattice_1d, number_for_phi, random_packing, spatial_order
from .engine import EffectSettings, Engine
from .observables import derived, measure
from .scene import Scene

try:
    from importlib.metadata import version as _version

    VERSION = _version("granular-shock")
except Exception:  # pragma: no cover - running from a source tree
    VERSION = "0+unknown"


def sample_times(scene: Scene) -> np.ndarray:
    """Log-spaced sample times in t_c, with the snapshot times merged in."""
    t = np.geomspace(scene.t_first, scene.t_end, scene.n_samples)
    t = np.union1d(t, np.asarray(scene.snapshot_times, float))
    return t


@dataclass
class System:
    """What `build_system` makes: the engine plus what observables need."""

    engine: Engine
    centre: np.ndarray              # the impulse point (mean of them for several)
    t_c: float                      # engine time per t_c
    n_particles: int
    info: dict = field(default_factory=dict)
    centres: np.ndarray | None = None   # (k, d) impulse points when there are several


def build_system(scene: Scene, seed: int) -> System:
    """The initial state of `scene` for one seed (reproducible)."""
    ss = np.random.SeedSequence(seed)
    rng = np.random.default_rng(ss)
    d = scene.dim
    box = float(scene.box)
    walls = scene.boundary == "walls"
    centre = np.full(d, box / 2)
    info = {"seed": int(seed), "entropy": str(ss.entropy)}
    amb = scene.effects.get("ambient")
    lam = amb["lam"] if amb else 0.0
    centres = None
    if d == 1 and scene.lattice_spacing:
        pos = lattice_1d(int(box // scene.lattice_spacing), scene.lattice_spacing)
        vel = np.zeros_like(pos)
        mid = len(pos) // 2
        centre = pos[mid].copy()
        vel[mid] = scene.v0
        kicked = [mid]
        if scene.impulse == "pair":          # two neighbouring rods moving apart
            vel[mid - 1] = -scene.v0
            kicked = [mid - 1, mid]
            centre = 0.5 * (pos[mid - 1] + pos[mid])
        n_imp = len(kicked)
        order = np.r_[kicked, np.delete(np.arange(len(pos)), kicked)]
        pos, vel = pos[order], vel[order]
    else:
        kind = "single" if (d == 1 and scene.impulse == "isotropic") else scene.impulse
        points = [np.asarray(p) * box for p in scene.impulse_points] or [centre]
        parts = [impulse(d, c, scene.v0, kind) for c in points]
        ip = np.vstack([p for p, _ in parts])
        iv = np.vstack([v for _, v in parts])
        centres = np.array(points, dtype=float)
        centre = centres.mean(axis=0)
        n_imp = len(ip)
        n_bg = number_for_phi(scene.phi, box, d)
        pos = random_packing(n_bg, box, d, rng, fixed=ip)
        # memory order follows space: neighbours in space are neighbours in memory
        bg = pos[n_imp:]
        pos = np.vstack([ip, bg[spatial_order(bg)]])
        vel = np.zeros_like(pos)
        vel[:n_imp] = iv
    if walls:
        # keep centres half a diameter from the walls
        inside = np.all((pos >= 0.5) & (pos <= box - 0.5), axis=1)
        inside[:n_imp] = True
        pos, vel = pos[inside], vel[inside]
    n = len(pos)
    t_c = 1.0 / (scene.v0 * (n / box ** d) ** (1.0 / d))
    types = None
    if amb is not None:
        types = np.zeros(n, dtype=np.int64)
        types[:n_imp] = 1
        if lam > 0:
            pos, vel, types, removed = _ambient_background(
                scene, pos, vel, n_imp, lam, amb["relax_time"] * t_c / lam, rng, walls)
            info["ambient_removed_overlapping"] = removed
            n = len(pos)
            t_c = 1.0 / (scene.v0 * (n / box ** d) ** (1.0 / d))
    effects = EffectSettings(
        types=types,
        hopping_kappa=scene.effects["hopping"]["kappa"] if "hopping" in scene.effects else None,
        hopping_every=int(scene.effects.get("hopping", {}).get("every", 100)),
        hopping_scope=scene.effects.get("hopping", {}).get("scope", "system"),
        chi=scene.effects["restitution_law"]["chi"] if "restitution_law" in scene.effects else None,
    )
    eng = Engine(pos, vel, box, restitution=scene.restitution, delta=scene.delta,
                 walls=walls, cell_size=scene.cell_size, effects=effects)
    info["n_particles"] = n
    info["n_impulse"] = n_imp
    return System(engine=eng, centre=centre, t_c=t_c, n_particles=n, info=info,
                  centres=centres if centres is not None and len(centres) > 1 else None)


def _ambient_background(scene, pos, vel, n_imp, lam, relax_time, rng, walls):
    """Thermalise the background at <v^2> = lam^2 v0^2 (Maxwell-Boltzmann, zero total
    momentum, then relaxed by running the elastic gas for `relax_time` engine units,
    i.e. the scene's relax_time in thermal collision times t_c / lam), then put the
    impulse back."""
    d = scene.dim
    bg = pos[n_imp:].copy()
    vb = rng.normal(size=bg.shape)
    vb -= vb.mean(axis=0)
    vb *= lam * scene.v0 / math.sqrt(np.mean(np.sum(vb ** 2, axis=1)))
    relax = Engine(bg, vb, scene.box, walls=walls, cell_size=scene.cell_size)
    relax.run_until(relax_time)
    bg = relax.positions()
    bg = bg.reshape(len(bg), -1)
    vb = relax.velocities.reshape(len(bg), -1)
    # background particles that drifted onto the impulse sites make room for it
    ip = pos[:n_imp]
    diff = bg[:, None, :] - ip[None, :, :]
    if not walls:
        diff -= scene.box * np.round(diff / scene.box)
    clash = np.any(np.sum(diff ** 2, axis=2) < 1.0, axis=1)
    bg, vb = bg[~clash], vb[~clash]
    pos = np.vstack([ip, bg])
    vel = np.vstack([vel[:n_imp], vb])
    types = np.zeros(len(pos), dtype=np.int64)
    types[:n_imp] = 1
    return pos, vel, types, int(clash.sum())


# ---- one run ------------------------------------------------------------------------
class _Progress:
    def __init__(self, enabled, label, t_end):
        self.enabled = enabled
        self.label = label
        self.t_end = t_end
        self.t0 = time.perf_counter()
        self.last = 0.0

    def __call__(self, t, radius, events, force=False):
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self.last < 0.5:
            return
        self.last = now
        wall = now - self.t0
        rate = events / wall if wall > 0 else 0.0
        frac = math.log(max(t, 1e-300)) / math.log(self.t_end) if self.t_end > 1 else 1.0
        eta = wall * (1 / frac - 1) if 0 < frac < 1 else 0.0
        sys.stderr.write(f"\r{self.label} t/t_c={t:10.4g} R={radius:8.3f} "
                         f"events/s={rate:9.3g} wall={wall:7.1f}s eta~{eta:6.0f}s ")
        sys.stderr.flush()

    def close(self):
        if self.enabled:
            sys.stderr.write("\n")


@dataclass
class RunResult:
    """Series at the sample times plus snapshots and metadata (units in module doc)."""

    t: np.ndarray
    series: dict
    snapshots: list           # (t, positions, moving flag, type flag) per snapshot
    meta: dict

    def arrays(self) -> dict:
        out = {"t": self.t}
        for k, v in self.series.items():
            out[k] = np.asarray(v)
        for k, v in derived(self.series).items():
            out[k] = v
        for i, (ts, x, mv, ty) in enumerate(self.snapshots):
            out[f"snapshot{i}_t"] = np.array(ts)
            out[f"snapshot{i}_positions"] = x
            out[f"snapshot{i}_moving"] = mv
            out[f"snapshot{i}_type"] = ty
        return out


def run_scene(scene: Scene, seed: int | None = None, *, progress: bool = False,
              checkpoint: str | os.PathLike | None = None, checkpoint_every: float = 60.0,
              resume: bool = False, stop_after_samples: int | None = None) -> RunResult:
    """Run one realisation of `scene`.

    seed : which seed (default the scene's first).
    checkpoint : path of a checkpoint file written every `checkpoint_every` wall seconds
        and at the end; with resume=True an existing checkpoint is continued, and the
        continued run is bit-identical to an uninterrupted one.
    stop_after_samples : stop (as if interrupted) after this many samples (for tests).
    A KeyboardInterrupt stops the run between compiled chunks; the result then has
    meta["status"] == "interrupted" and holds the samples taken so far.
    """
    seed = scene.seeds[0] if seed is None else int(seed)
    t_wall0 = time.perf_counter()
    system = build_system(scene, seed)
    eng = system.engine
    times = sample_times(scene)
    names = scene.observables
    series = {k: [] for k in names}
    snapshots = []
    start = 0
    if resume and checkpoint is not None and Path(checkpoint).exists():
        with np.load(checkpoint, allow_pickle=False) as ck:
            if str(ck["scene_hash"]) != scene.hash() or int(ck["seed"]) != seed:
                raise ValueError(f"checkpoint {checkpoint} belongs to another scene or seed")
            eng.load_state_dict({k: ck[k] for k in ck.files if k.startswith("state_")
                                 or k == "engine_time"})
            start = int(ck["next_sample"])
            for k in names:
                series[k] = list(ck[f"series_{k}"])
            for i in range(int(ck["n_snapshots"])):
                snapshots.append((float(ck[f"snap{i}_t"]), ck[f"snap{i}_x"],
                                  ck[f"snap{i}_m"], ck[f"snap{i}_y"]))
    snap_set = set(scene.snapshot_times)
    prog = _Progress(progress, f"[seed {seed}]", scene.t_end)
    status = "complete"
    last_ck = time.perf_counter()
    periodic = scene.boundary == "periodic"
    radius_now = [0.0]

    def cb(e):
        prog(e.time / system.t_c, radius_now[0], e.counter("events"))

    k = start
    try:
        for k in range(start, len(times)):
            if stop_after_samples is not None and k >= stop_after_samples:
                status = "interrupted"
                break
            ts = times[k]
            eng.run_until(ts * system.t_c, callback=cb)
            obs = measure(eng, ts * system.t_c, system.centre, scene.box, names, periodic,
                          centres=system.centres)
            for n in names:
                series[n].append(obs[n])
            if "radius" in obs:
                radius_now[0] = obs["radius"]
            if ts in snap_set:
                snapshots.append(_snapshot(eng, ts, system.t_c))
            prog(ts, radius_now[0], eng.counter("events"), force=True)
            if checkpoint is not None and time.perf_counter() - last_ck > checkpoint_every:
                _write_checkpoint(checkpoint, scene, seed, eng, k + 1, series, snapshots)
                last_ck = time.perf_counter()
        else:
            k = len(times)
    except KeyboardInterrupt:
        status = "interrupted"
    finally:
        prog.close()
    n_done = len(series[names[0]]) if names else k
    if checkpoint is not None:
        _write_checkpoint(checkpoint, scene, seed, eng, n_done, series, snapshots)
    meta = {
        "scene": scene.to_dict(), "scene_hash": scene.hash(), "seed": seed,
        "version": VERSION, "status": status, "units": UNITS,
        "wall_time_s": time.perf_counter() - t_wall0, "t_c_engine_units": system.t_c,
        "events": eng.counter("events"), "collisions": eng.collisions,
        "delta_rule_collisions": eng.counter("delta_rule"),
        "invalid_events": eng.counter("invalid"), "cell_crossings": eng.counter("crossings"),
        **system.info,
    }
    return RunResult(t=times[:n_done], series={k: np.asarray(v) for k, v in series.items()},
                     snapshots=snapshots, meta=meta)


UNITS = {"t": "t_c = 1/(v0 n^(1/d))", "length": "particle diameter",
         "velocity": "the unit of v0 and delta", "mass": "particle mass",
         "energy": "mass * velocity^2", "radial_momentum": "mass * velocity"}


def _snapshot(eng, ts, t_c):
    x = eng.positions(ts * t_c)
    flags = eng.s["flags"]
    moving = (flags & eng.k.FL_MOVING) != 0
    removed = (flags & eng.k.FL_REMOVED) != 0
    typ = np.where(removed, 2, np.where((flags & eng.k.FL_TYPE_I) != 0, 1, 0)).astype(np.int8)
    return (float(ts), x.astype(np.float32), moving, typ)


def _write_checkpoint(path, scene, seed, eng, next_sample, series, snapshots):
    d = eng.state_dict()
    d["scene_hash"] = np.array(scene.hash())
    d["seed"] = np.array(seed)
    d["next_sample"] = np.array(next_sample)
    for k, v in series.items():
        d[f"series_{k}"] = np.asarray(v)
    d["n_snapshots"] = np.array(len(snapshots))
    for i, (ts, x, m, y) in enumerate(snapshots):
        d[f"snap{i}_t"], d[f"snap{i}_x"], d[f"snap{i}_m"], d[f"snap{i}_y"] = ts, x, m, y
    tmp = str(path) + ".tmp.npz"
    np.savez(tmp, **d)
    os.replace(tmp, path)


# ---- ensembles ----------------------------------------------------------------------
def _run_seed(args):
    scene_dict, seed = args
    return run_scene(Scene.from_dict(scene_dict), seed)


@dataclass
class EnsembleResult:
    """Per-seed runs and their average with standard errors (ddof = 1)."""

    scene: Scene
    runs: list

    @property
    def t(self):
        return self.runs[0].t[: self.n_samples]

    def __post_init__(self):
        if not self.runs:
            raise ValueError("an ensemble needs at least one run")

    @property
    def n_samples(self) -> int:
        """Samples common to every run (an interrupted run may have fewer)."""
        return min(len(r.t) for r in self.runs)

    def stack(self, name) -> np.ndarray:
        """(n_runs, n_samples, ...) array of one observable (derived ones included),
        cut to the samples every run has."""
        m = self.n_samples
        rows = []
        for r in self.runs:
            a = r.series[name] if name in r.series else derived(r.series)[name]
            rows.append(np.asarray(a, dtype=float)[:m])
        return np.stack(rows)

    def mean(self, name):
        """Mean over the runs, ignoring NaN (e.g. the first sample of a derived rate)."""
        s = self.stack(name)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)   # all-NaN columns stay NaN
            return np.nanmean(s, axis=0)

    def stderr(self, name):
        """Standard error of the mean over the runs (ddof = 1); NaN for a single run."""
        s = self.stack(name)
        if len(s) < 2:
            return np.full(s.shape[1], np.nan)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return np.nanstd(s, axis=0, ddof=1) / np.sqrt(np.sum(np.isfinite(s), axis=0))

    def arrays(self) -> dict:
        out = {"t": self.t}
        first = self.runs[0]
        for n in list(first.series) + list(derived(first.series)):
            out[f"{n}_mean"] = self.mean(n)
            out[f"{n}_stderr"] = self.stderr(n)
            out[f"{n}_runs"] = self.stack(n)
        out.update({k: v for k, v in first.arrays().items() if k.startswith("snapshot")})
        return out

    @property
    def meta(self) -> dict:
        return {"scene": self.scene.to_dict(), "scene_hash": self.scene.hash(),
                "version": VERSION, "units": UNITS, "n_runs": len(self.runs),
                "status": "complete" if (len(self.runs) == len(self.scene.seeds) and all(
                    r.meta["status"] == "complete" for r in self.runs)) else "interrupted",
                "runs": [r.meta for r in self.runs]}


def run_ensemble(scene: Scene, executor: Executor | None = None,
                 max_workers: int | None = None, progress: bool = False) -> EnsembleResult:
    """All seeds of `scene`, in parallel on `executor` (any concurrent.futures-style
    executor; default: local processes, one per core). Results are identical for the
    same seeds whatever the executor. After Ctrl-C the runs come back partial (status
    "interrupted") rather than lost."""
    if executor is None and (len(scene.seeds) == 1 or max_workers == 1):
        runs = []
        try:
            for s in scene.seeds:
                runs.append(run_scene(scene, s, progress=progress))
                if runs[-1].meta["status"] != "complete":
                    break
        except KeyboardInterrupt:
            pass
        return EnsembleResult(scene, runs)
    own = executor is None
    if own:
        workers = max_workers or min(len(scene.seeds), os.cpu_count() or 1)
        executor = ProcessPoolExecutor(max_workers=workers)
    futures = [executor.submit(_run_seed, (scene.to_dict(), s)) for s in scene.seeds]
    runs = []
    try:
        for f in futures:
            while True:
                try:
                    runs.append(f.result())
                    break
                except CancelledError:
                    break                       # cancelled after a Ctrl-C: not run
                except KeyboardInterrupt:
                    for g in futures:           # the workers got the signal too and
                        g.cancel()              # return what they have
                    if f.done():                # the worker itself was interrupted
                        break                   # outside run_scene: nothing to keep
                    continue
    finally:
        if own:
            executor.shutdown(cancel_futures=True)
    if not runs:
        raise KeyboardInterrupt("ensemble interrupted before any run finished")
    return EnsembleResult(scene, runs)


def write_result(result, path) -> Path:
    """Write a RunResult or EnsembleResult as ``path`` (.npz) plus a .json sidecar."""
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(".npz")
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = result.meta
    arrays = result.arrays()
    arrays["meta_json"] = np.array(json.dumps(meta))
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)
    path.with_suffix(".json").write_text(json.dumps(meta, indent=1) + "\n")
    return path


def read_result(path) -> tuple[dict, dict]:
    """(arrays, meta) of a file written by `write_result`."""
    with np.load(path, allow_pickle=False) as f:
        arrays = {k: f[k] for k in f.files if k != "meta_json"}
        meta = json.loads(str(f["meta_json"]))
    return arrays, meta


def load_ensemble(path) -> EnsembleResult:
    """The EnsembleResult of a file written by ``write_result(ensemble, path)``: per-run
    series of the scene's observables (derived ones are recomputed), the run metadata,
    and the snapshots of the first run (the only ones an ensemble file stores)."""
    arrays, meta = read_result(path)
    if "runs" not in meta or "n_runs" not in meta:
        raise ValueError(f"{path} holds a single run, not an ensemble")
    scene = Scene.from_dict(meta["scene"])
    t = arrays["t"]
    snaps = []
    i = 0
    while f"snapshot{i}_t" in arrays:
        snaps.append((float(arrays[f"snapshot{i}_t"]), arrays[f"snapshot{i}_positions"],
                      arrays[f"snapshot{i}_moving"], arrays[f"snapshot{i}_type"]))
        i += 1
    runs = []
    for j, rm in enumerate(meta["runs"]):
        series = {n: arrays[f"{n}_runs"][j] for n in scene.observables}
        runs.append(RunResult(t=t, series=series, snapshots=snaps if j == 0 else [],
                              meta=rm))
    return EnsembleResult(scene, runs)


def export_curve(result_path, out_csv, observable="radius", command=None) -> Path:
    """Write one ensemble observable as a curve for `fitting`: CSV (t, R, sigma_R =
    standard error over the realisations) and a JSON sidecar naming the scene that made
    it, its seeds, the package version and the units (t in t_c, R in diameters)."""
    arrays, meta = read_result(result_path)
    key = f"{observable}_mean"
    if key not in arrays:
        names = sorted(k[:-5] for k in arrays if k.endswith("_mean"))
        raise ValueError(f"{result_path} has no observable {observable!r}; it has {names}")
    t = arrays["t"]
    R = arrays[key]
    se = arrays.get(f"{observable}_stderr")
    keep = np.isfinite(R) & (R > 0)
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    scene = meta["scene"]
    has_se = se is not None and bool(np.all(np.isfinite(se[keep]) & (se[keep] > 0)))
    lines = [f"# simulated: {observable} of scene {scene['name']!r} ({meta.get('n_runs', 1)} "
             "realisations); metadata in the .json sidecar",
             "t,R,sigma_R" if has_se else "t,R"]
    for i in np.flatnonzero(keep):
        lines.append(f"{t[i]:.10g},{R[i]:.10g}" + (f",{se[i]:.6g}" if has_se else ""))
    out_csv.write_text("\n".join(lines) + "\n")
    side = {
        "name": out_csv.stem, "synthetic": False, "simulated": True, "d": scene["dim"],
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
    out_csv.with_suffix(".json").write_text(json.dumps(side, indent=1) + "\n")
    return out_csv
