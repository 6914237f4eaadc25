"""What every figure is made of: variants, typed figure data, the run context, and the
:class:`Figure` base class (compute -> saved data -> draw(ax=None) -> report rows)."""
from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shockbase import VERSION
from shockbase.errors import InputError
from shockbase.files import atomic_savez, atomic_write_text
from shockbase.files import slug as _slug
from shockbase.readers import content, read_npz
from sim import RunStoppedError, Scene, load_ensemble, read_result, run_ensemble
from sim.ensemble import check_executor
from sim.results import (check_result_target, save_result, scene_differences,
                         stored_scene_hash)

from .scales import SCALES, scene_for
from .style import save_figure

PERIODIC_FRACTION = 0.4   # R_front > 0.4 box: the disturbance nears its periodic images
FIGURE_DATA_SCHEMA = "granular-shock/figure-data/1"


def slug(s: str) -> str:
    """File and scene-name part of a label: every non-alphanumeric character becomes "_"
    (the names of saved ensembles and scenes depend on it: keep it stable)."""
    return _slug(s, keep="", default="figure")


KEY_CHARS = re.compile(r"[a-z0-9][a-z0-9=.+-]*(_[a-z0-9=.+-]+)*")


@dataclass(frozen=True)
class Variant:
    """One curve (one ensemble) of a figure.

    Fields: ``label`` (shown in the legend); ``changes`` scene keys changed at every
    scale, ``quick`` extra changes at the quick and tiny scales, ``paper`` at the paper
    scale (scene units: lengths in diameters, times in t_c); ``scales`` the scales
    that run it; ``key`` the variant's identity, which names its physics, defaults
    included (e.g. ``visco_delta=1e-6_box=2800``): lower case, tokens joined by "_", a
    parameter as name=value. Its saved ensemble is ``<figure scene>_<key>.npz``
    (bundled ones in data/ensembles), its arrays in the figure data are named by it,
    and a relabelled variant keeps it. Without a key, the slug of the label (the 0.1
    naming)."""

    label: str
    changes: dict = field(default_factory=dict)
    quick: dict = field(default_factory=dict)
    paper: dict = field(default_factory=dict)
    scales: tuple = SCALES
    key: str = ""

    def __post_init__(self):
        if not self.key:
            object.__setattr__(self, "key", slug(self.label))
        elif not KEY_CHARS.fullmatch(self.key):
            raise InputError(f"variant key {self.key!r} (of {self.label!r}): lower-case "
                             "letters, digits and = . + -, in tokens joined by '_'")


@dataclass
class FigureData:
    """Everything a figure's drawing and report rows need.

    Fields: ``figure`` its number; ``scale`` ("tiny", "quick", "paper"); ``arrays``
    named arrays (curves; times in t_c, lengths in diameters); JSON-able ``numbers``
    (report rows, in order) and ``info`` (labels, windows, flags for the drawing);
    ``inputs`` what it was computed from (scene hashes); ``cost`` what that cost
    (one-core seconds, ensembles run and loaded)."""

    figure: int
    scale: str
    arrays: dict
    numbers: dict
    info: dict
    inputs: dict
    cost: dict

    def save(self, path) -> Path:
        path = Path(path)
        meta = {"schema": FIGURE_DATA_SCHEMA, "version": VERSION, "figure": self.figure,
                "scale": self.scale, "numbers": self.numbers, "info": self.info,
                "inputs": self.inputs, "cost": self.cost}
        text = json.dumps(_jsonable(meta), indent=1, allow_nan=False)
        arrays = {k: np.asarray(v) for k, v in self.arrays.items()}
        arrays["meta_json"] = np.array(text)
        atomic_savez(path.with_suffix(".npz"), arrays)
        atomic_write_text(path.with_suffix(".json"), text + "\n")
        return path.with_suffix(".npz")

    @classmethod
    def load(cls, path) -> "FigureData":
        npz = Path(path).with_suffix(".npz")
        arrays, meta = read_npz(npz, "figure data")
        if meta.get("schema") != FIGURE_DATA_SCHEMA:
            raise InputError(f"{path} is not figure data of this version")
        with content(npz, "figure data"):
            return cls(meta["figure"], meta["scale"], arrays, meta["numbers"], meta["info"],
                       meta["inputs"], meta["cost"])


def _jsonable(o):
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return _jsonable(o.item())
    if isinstance(o, np.ndarray):
        return _jsonable(o.tolist())
    return o


@dataclass
class Context:
    """Where and how figures are made.

    Fields: ``scale``; ``out`` the output folder (figures in OUT/figures, ensembles and
    figure data in OUT/data); ``executor`` and ``workers`` for the realisations;
    ``reuse`` whether saved data may be reused; ``log`` a function of one message;
    ``cost`` one-core seconds (s) and ensembles run and loaded, filled as figures run;
    ``memo`` ensembles made in this call, by key; ``progress`` a progress bar per
    ensemble (on a terminal); ``force`` replace saved ensembles of other scenes;
    ``label`` what the progress bar names (the figure)."""

    scale: str
    out: Path
    executor: object = None
    workers: int | None = None
    reuse: bool = False
    log: object = None
    cost: dict = field(default_factory=dict)
    memo: dict = field(default_factory=dict)       # ensembles made in this call, by key
    progress: bool = False       # a progress bar per ensemble (on a terminal)
    force: bool = False          # replace saved ensembles of other scenes
    label: str = ""              # what the progress bar names (the figure)

    def __post_init__(self):
        self.out = Path(self.out)
        check_executor(self.executor, self.workers)
        if self.scale not in SCALES:
            raise InputError(f"scale must be one of {', '.join(SCALES)}, got {self.scale!r}")

    @property
    def figdir(self) -> Path:
        return self.out / "figures"

    @property
    def data_dir(self) -> Path:
        return self.out / "data"

    def ensemble(self, scene, key: str, bundled: bool = False):
        """The ensemble of `scene`, saved as OUT/data/<key>.npz (+ .json). With reuse, a
        complete saved ensemble of the same scene (same hash) is loaded instead; for a
        `bundled` variant at paper scale, the ensemble shipped in data/ensembles/<key>.npz
        is loaded, and one that is missing, incomplete or of another scene is refused in
        one line (what differs, how to rebuild it) rather than rerun. A saved complete
        ensemble of another scene is never replaced without ``force`` (checked for every
        figure before any work by :func:`check_saved_ensembles`); one that stops early
        (Ctrl-C, inelastic collapse) is written beside as <key>.partial.npz."""
        path = self.data_dir / f"{key}.npz"
        memo = self.memo.get(key)
        if memo is not None and memo.scene.hash() == scene.hash():
            return memo                     # another figure of this call ran it
        if self.reuse:
            ens = self._saved(path, scene)
            if ens is None and bundled and self.scale == "paper":
                ens = self._bundled(key, scene)
            if ens is not None:
                self._count(ens, "loaded")
                self.memo[key] = ens
                return ens
        check_result_target(path, force=self.force, same_scene_ok=scene)
        t0 = time.perf_counter()
        try:
            ens = run_ensemble(scene, executor=self.executor, max_workers=self.workers,
                               progress=self.progress,
                               label=f"{self.label}{scene.name}".strip())
        except RunStoppedError as exc:
            if getattr(exc, "result", None) is not None:
                save_result(exc.result, path)
            raise
        save_result(ens, path)
        self._count(ens, "run")
        self.memo[key] = ens
        if self.log:
            self.log(f"  ensemble {scene.name}: {len(ens.runs)} runs, "
                     f"{time.perf_counter() - t0:.1f} s wall")
        if not ens.complete:
            raise KeyboardInterrupt(f"ensemble {scene.name} was interrupted")
        return ens

    @staticmethod
    def _saved(path, scene):
        """The complete ensemble of `scene` at `path`, or None."""
        if not path.exists():
            return None
        _, meta = read_result(path)
        if stored_scene_hash(meta) == scene.hash() and meta.get("status") == "complete":
            return load_ensemble(path)
        return None

    @staticmethod
    def _bundled(key, scene):
        """The bundled ensemble `key` of `scene`; InputError when it is missing,
        incomplete or of another scene."""
        path = bundled_ensemble_path(key)
        rebuild = ("rebuild it: run its seeds (shock simulate SCENE --seed S) and merge "
                   "them with python -m paper.campaign RUNS -o data/ensembles, or drop "
                   "--reuse to run every variant here")
        if path is None or not path.exists():
            raise InputError(f"--reuse: no bundled ensemble {key}.npz for scene "
                             f"{scene.name!r}; {rebuild}")
        _, meta = read_result(path)
        if meta.get("status") != "complete":
            raise InputError(f"--reuse: the bundled ensemble {path.name} is "
                             f"{meta.get('status', 'not complete')}; {rebuild}")
        if stored_scene_hash(meta) != scene.hash():
            try:
                diff = scene_differences(scene, Scene.from_dict(meta["scene"]))
                what = ", ".join(f"{k} ({a!r} there, {b!r} here)"
                                 for k, (a, b) in diff.items()) or "its hash"
            except (InputError, KeyError, TypeError):
                what = "a scene this version cannot read"
            raise InputError(f"--reuse: the bundled ensemble {path.name} is not the "
                             f"scene of this variant: it differs in {what}; {rebuild}")
        return load_ensemble(path)

    def _count(self, ens, how):
        self.cost["one_core_s"] = self.cost.get("one_core_s", 0.0) + ens.one_core_seconds
        self.cost[how] = self.cost.get(how, 0) + 1


class Figure:
    """One paper figure. Subclasses set the class attributes and implement
    :meth:`compute` and :meth:`draw`; :meth:`rows` reads the numbers."""

    number: int          # shock paper --figure N; for 1-8 the paper's own number
    paper_number: int    # the figure's number in the paper
    name: str            # file stem, e.g. "fig3_radius_bck"
    title: str
    claim: str           # what the paper says the figure shows
    scene: str | None    # bundled base scene ("fig_3"); None: no simulation
    variants: tuple = ()
    paper: dict = {}     # figure-level changes at paper scale
    paper_scene = True   # paper scale starts from data/scenes/paper.toml
    # its paper-scale ensembles ship in data/ensembles (python -m paper.campaign): --reuse
    # at paper scale loads them, and refuses rather than reruns one that does not match
    bundled = False

    def variants_at(self, scale: str) -> list:
        return [v for v in self.variants if scale in v.scales]

    def scenes(self, scale: str) -> list:
        """[(variant, scene)] at `scale`."""
        return [(v, scene_for(self, v, scale)) for v in self.variants_at(scale)]

    def inputs(self, scale: str) -> dict:
        """What the figure data depend on: the hash of every scene at `scale`."""
        return {v.key: s.hash() for v, s in self.scenes(scale)}

    def data_path(self, ctx: Context) -> Path:
        return ctx.data_dir / f"figure{self.number}.npz"

    def ensemble_key(self, variant) -> str:
        """The file stem of a variant's saved ensemble (OUT/data, and data/ensembles for
        the bundled ones): <the figure's scene>_<the variant's key>."""
        return f"{self.scene}_{variant.key}"

    def ensemble(self, ctx: Context, variant, scene):
        """The ensemble of `variant` (its `scene` at ctx.scale): :meth:`Context.ensemble`
        under :meth:`ensemble_key`, from the bundle with --reuse for bundled figures."""
        return ctx.ensemble(scene, self.ensemble_key(variant), bundled=self.bundled)

    def compute(self, ctx: Context) -> FigureData:  # pragma: no cover - abstract
        raise NotImplementedError

    def draw(self, data: FigureData, ax=None):  # pragma: no cover - abstract
        """Draw from `data` only. `ax`: an Axes (or array of Axes for a multi-panel
        figure) to draw into, or None for a new figure. Returns the matplotlib Figure."""
        raise NotImplementedError

    def csv_columns(self, data: FigureData) -> dict:
        return data.arrays

    def rows(self, data: FigureData) -> list:
        """[(name, value)] of the report. Below the paper scale, a row whose name gives the
        paper's value ("(paper 3/2)", "(paper 10.30 ± 0.21)") and whose value differs from
        it (:func:`differs_from_paper`) says that it is a small-scale number."""
        out = []
        for k, v in data.numbers.items():
            if data.scale != "paper" and isinstance(v, str):
                paper = differs_from_paper(k, v)
                if paper is not None:
                    v = (f"{v} ({data.scale} scale; the paper gives {paper}: small boxes "
                         "and short times, see --scale paper)")
            out.append((k, v))
        return out

    # ---- the pipeline ---------------------------------------------------------------
    def make(self, ctx: Context) -> FigureData:
        """Compute (or, with reuse, load matching saved figure data), save the data, the
        drawing (PNG, PDF) and the CSV; returns the data."""
        path = self.data_path(ctx)
        data = None
        if ctx.reuse and path.exists():
            try:
                saved = FigureData.load(path)
            except (InputError, OSError, ValueError, KeyError):
                saved = None
            if saved is not None and saved.scale == ctx.scale and \
                    saved.inputs == self.inputs(ctx.scale):
                data = saved
        if data is None:
            ctx.cost = {}
            data = self.compute(ctx)
            data.inputs = self.inputs(ctx.scale)
            data.cost = dict(ctx.cost)
            data.save(path)
        save_figure(self.draw(data), ctx.figdir / self.name)
        write_csv(ctx.figdir / f"{self.name}.csv", self.csv_columns(data),
                  data.info.get("csv_comment", ""))
        return data


PAPER_VALUE = re.compile(r"\(paper ([-+]?\d+(?:\.\d+)?(?:/\d+)?)(?: ± (\d+(?:\.\d+)?))?\)")
ROW_VALUE = re.compile(r"\s*([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)(?: ± (\d+(?:\.\d+)?(?:e[-+]?\d+)?))?")


def differs_from_paper(name: str, value: str):
    """The paper's value (text, as in `name`: "(paper -3/2)", "(paper 35.79 ± 2.35)") when
    the number `value` starts with differs from it by more than twice the errors of
    both combined and by more than 5 %; None when it agrees, or either is not a number
    (e.g. "(paper 0.18 with hopping)": a comparison, not the same quantity)."""
    m, r = PAPER_VALUE.search(name), ROW_VALUE.match(value)
    if m is None or r is None:
        return None
    num, den = (m.group(1).split("/") + ["1"])[:2]
    want, got = float(num) / float(den), float(r.group(1))
    err = math.hypot(float(m.group(2) or 0), float(r.group(2) or 0))
    if abs(got - want) > max(2 * err, 0.05 * abs(want)):
        return m.group(1) + (f" ± {m.group(2)}" if m.group(2) else "")
    return None


def bundled_ensemble_path(key: str):
    """The ensemble `key` shipped with the package (data/ensembles/<key>.npz: the long
    runs of the figures beyond the paper, so they redraw without rerunning), or None."""
    try:
        from shockbase.resources import data_root
        return data_root() / "ensembles" / f"{key}.npz"
    except Exception:  # pragma: no cover - no bundled data at all
        return None


def write_csv(path, columns: dict, comment=""):
    """Columns of possibly different lengths side by side (shorter ones NaN-padded)."""
    path = Path(path)
    names = list(columns)
    n = max(len(np.atleast_1d(v)) for v in columns.values())
    cols = []
    for k in names:
        v = np.asarray(columns[k], float).ravel()
        cols.append(np.concatenate([v, np.full(n - len(v), np.nan)]))
    import io
    buf = io.StringIO()
    head = (comment + "\n" if comment else "") + ",".join(names)
    np.savetxt(buf, np.column_stack(cols), delimiter=",", header=head, comments="# ",
               fmt="%.8g")
    atomic_write_text(path, buf.getvalue())
    return path


def check_saved_ensembles(figures, ctx) -> None:
    """Before any figure is made: every saved ensemble a figure would write in OUT/data
    may be written (writable; a complete ensemble of another scene there, e.g. from
    another scale, is replaced only with ctx.force). Raises OutputError. A bundled
    figure at the paper scale with reuse writes none: it loads its bundled runs or
    refuses (:meth:`Context.ensemble`)."""
    for fig in figures:
        if fig.bundled and ctx.reuse and ctx.scale == "paper":
            continue
        for v, scene in fig.scenes(ctx.scale):
            path = ctx.data_dir / f"{fig.ensemble_key(v)}.npz"
            check_result_target(path, force=ctx.force, same_scene_ok=scene)


def clean_end(t, tp):
    """The last sample time in `t` before t_periodic `tp` (the ensemble-mean front passes
    PERIODIC_FRACTION of the box: the end of the run's clean window), or None if no
    sample is clean. (figures._late.all_runs_clean_end cuts at the first run's front.)"""
    t = np.asarray(t, float)
    ok = t[t < tp]
    return float(ok[-1]) if ok.size else None


def not_clean(tp) -> str:
    """The report's text for a row that has no clean sample to rest on."""
    return (f"n/a (the front passes {PERIODIC_FRACTION} box at t = {tp:.3g}, before the "
            "samples this row needs)")


def t_periodic(t, front, box) -> float:
    """First sample time at which the front radius exceeds PERIODIC_FRACTION * box (inf
    if never)."""
    hit = np.flatnonzero(np.asarray(front) > PERIODIC_FRACTION * box)
    return float(t[hit[0]]) if hit.size else math.inf


def ensemble_t_periodic(ens) -> float:
    """t_periodic of the ensemble-mean front (radius_front; radius if not recorded)."""
    name = "radius_front" if "radius_front" in ens.scene.observables else "radius"
    return t_periodic(ens.t, ens.mean(name), ens.scene.box)


def fmt(v, e=None, p=3):
    """A number (± error) for the report; "n/a" for None or non-finite values."""
    if v is None or not np.isfinite(v):
        return "n/a"
    if e is None or not np.isfinite(e):
        return f"{v:.{p}g}"
    return f"{v:.{p}g} ± {e:.2g}"


def periodic_text(tp):
    return "no" if not np.isfinite(tp) else f"front > {PERIODIC_FRACTION} box from t = {tp:.3g}"


PERIODIC_MARK_NOTE = f"x: that run's front passes {PERIODIC_FRACTION} box"


def mark_periodic(ax, t, y, tp, color):
    """Mark with an x the point of curve (t, y) at the first sample from t_periodic `tp`
    on (the run's front passes PERIODIC_FRACTION box there); nothing when it never does,
    or where y is not positive and finite (log axes). Explained by PERIODIC_MARK_NOTE."""
    if tp is None or not np.isfinite(tp) or tp > t[-1]:
        return
    j = int(np.searchsorted(t, tp))
    if np.isfinite(y[j]) and y[j] > 0:
        ax.plot([t[j]], [y[j]], "x", ms=8, mew=1.5, color=color, zorder=5)
