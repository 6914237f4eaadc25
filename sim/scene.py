"""Scenes: everything a run needs, as a frozen (hashable) dataclass and as a TOML file.

A scene names the system (dimension, box, packing fraction, impulse), the collision law,
seeds, the run length, which observables are recorded at which log-spaced times, the
snapshot times, and the optional effects (:mod:`sim.effects`). Only what a scene names is
built: an effect that is not named is not compiled into the kernel at all.

Units in a scene: lengths in particle diameters; **times in units of the initial mean
collision time t_c = 1 / (v0 n^(1/d))**, n = N / box^d the number density; velocities
(v0, delta) in one unit of their own: delta is absolute, as in the paper (delta = 1e-4
with v0 = 1 by default), so changing v0 at fixed delta changes the physics through
delta / v0.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shockbase import checks
from shockbase.errors import InputError
from shockbase.files import atomic_write_text, read_toml
from shockbase.frozen import FrozenMap

from . import effects as _effects  # noqa: F401  (registers the effects)
from .core import registry
from .core.engine import MAX_CELLS
from .core.state import n_cells_total
from .initial import RSA_MAX_PHI
from .observables import OBSERVABLES

MAX_PHI = RSA_MAX_PHI      # random sequential addition jams above these packing fractions
# the engine refuses more cells than MAX_CELLS; checked here from the scene, before
# anything is built, so the message can name the scene's keys


@dataclass(frozen=True)
class Scene:
    """A simulation scene. Times in units of t_c, lengths in diameters (module doc).

    Fields (TOML keys of the same names):

    * ``name``: label of the scene and its outputs (non-empty text);
    * ``dim``: dimension, 1 (rods), 2 (disks) or 3 (spheres);
    * ``box``: side L of the square/cubic box (diameters);
    * ``phi``: packing fraction (area or volume fraction, dimensionless; at most the
      random-sequential-addition limit of ``dim``);
    * ``v0``: speed of the impulse particles (the velocity unit of v0 and delta);
    * ``restitution``: coefficient of restitution r, 0..1 (dimensionless), used when the
      normal approach speed exceeds ``delta``;
    * ``delta``: approach speed below which collisions are elastic (absolute, in v0's
      unit; the paper's 1e-4 with v0 = 1);
    * ``seeds``: one realisation per seed (distinct non-negative integers);
    * ``t_end``: the last sample time (t_c);
    * ``t_first``: the first sample time (t_c);
    * ``n_samples``: samples log-spaced from t_first to t_end;
    * ``observables``: names recorded at each sample (``sim.observables.table()``
      lists them with units);
    * ``snapshot_times``: times (t_c) of particle snapshots, merged into the samples;
    * ``boundary``: "periodic" or "walls";
    * ``impulse``: "isotropic" (2D/3D: 2d particles along the +-axes; 1D: one rod),
      "single" or "pair" (1D: one rod moving right, two moving apart);
    * ``lattice_spacing``: 1D only: > 0 puts the rods on a lattice of this spacing
      (diameters), 0 packs them at random;
    * ``cell_size``: side of the engine's cells (diameters, >= 1; a speed knob, no
      physics);
    * ``effects``: mapping effect name -> mapping of its parameters (``sim.effects``;
      unknown names or keys are errors, missing keys take their defaults).
    """

    name: str = "scene"
    dim: int = 2
    box: float = 200.0
    phi: float = 0.2
    v0: float = 1.0
    restitution: float = 0.1
    delta: float = 1e-4
    seeds: tuple = (0,)
    t_end: float = 1e4
    t_first: float = 1.0
    n_samples: int = 41
    observables: tuple = ("radius", "moving", "radial_momentum", "energy", "collisions")
    snapshot_times: tuple = ()
    boundary: str = "periodic"
    impulse: str = "isotropic"
    lattice_spacing: float = 0.0   # 1D only: > 0 puts rods on a lattice of this spacing
    cell_size: float = 1.0
    effects: FrozenMap = field(default_factory=FrozenMap)

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731  frozen dataclass
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"name must be a non-empty string, got {self.name!r}")
        set_("dim", checks.integer(self.dim, "dim", lo=1, hi=3))
        for key in ("box", "v0", "t_end", "t_first"):
            set_(key, checks.real(getattr(self, key), key, lo=0.0, lo_open=True))
        # cells of the engine's cell list: at least one diameter (a speed knob)
        set_("cell_size", checks.real(self.cell_size, "cell_size", lo=1.0))
        set_("phi", checks.real(self.phi, "phi", lo=0.0, hi=1.0, lo_open=True,
                                hi_open=True))
        set_("restitution", checks.real(self.restitution, "restitution", lo=0.0, hi=1.0))
        set_("delta", checks.real(self.delta, "delta", lo=0.0))
        set_("lattice_spacing", checks.real(self.lattice_spacing, "lattice_spacing", lo=0.0))
        set_("n_samples", checks.integer(self.n_samples, "n_samples", lo=2))
        set_("seeds", tuple(checks.integer(s, "seeds[]", lo=0) for s in _seq(self.seeds,
                                                                              "seeds")))
        set_("observables", tuple(checks.choice(o, "observables[]", tuple(OBSERVABLES))
                                  for o in _seq(self.observables, "observables")))
        set_("snapshot_times", tuple(checks.real(t, "snapshot_times[]", lo=0.0)
                                     for t in _seq(self.snapshot_times, "snapshot_times")))
        checks.choice(self.boundary, "boundary", ("periodic", "walls"))
        checks.choice(self.impulse, "impulse", ("isotropic", "single", "pair"))
        core = {"restitution": self.restitution, "delta": self.delta, "dim": self.dim,
                "box": self.box}
        set_("effects", registry.resolve(self.effects, level="scene", dim=self.dim,
                                         core=core))
        self._cross_checks()

    def _cross_checks(self):
        if self.phi > MAX_PHI[self.dim]:
            raise InputError(f"phi must be <= {MAX_PHI[self.dim]} in {self.dim}D (random "
                             f"sequential addition jams above it), got {self.phi}")
        if self.t_first >= self.t_end:
            raise InputError(f"t_first ({self.t_first}) must be < t_end ({self.t_end})")
        if not self.seeds:
            raise InputError("seeds must name at least one seed")
        if len(set(self.seeds)) != len(self.seeds):
            raise InputError(f"seeds must be distinct, got {list(self.seeds)}")
        if len(set(self.observables)) != len(self.observables):
            raise InputError(f"observables must be distinct, got {list(self.observables)}")
        if any(t > self.t_end for t in self.snapshot_times):
            raise InputError(f"snapshot_times must lie in [0, t_end = {self.t_end:g}]")
        if self.lattice_spacing and self.dim != 1:
            raise InputError("lattice_spacing is for 1D scenes")
        if self.lattice_spacing and any(registry.EFFECTS[n].draw_diameters is not None
                                        for n in self.effects):
            raise InputError("a 1D lattice (lattice_spacing) holds rods of length 1; "
                             "particle sizes need a random packing (lattice_spacing = 0)")
        if self.lattice_spacing and self.lattice_spacing <= 1:
            raise InputError(f"lattice_spacing must be > 1 (the rod length), got "
                             f"{self.lattice_spacing:g}: rods touching all round the ring "
                             "leave no free length, and a push would travel round it at "
                             "zero gap for ever")
        if self.restitution == 0.0 and self.dim >= 2:
            raise InputError(
                f"restitution = 0 cannot run in {self.dim}D: each colliding pair is left "
                "touching with no normal relative speed, the pairs build clusters in "
                "lasting contact, and event-driven dynamics resolves those only as endless "
                "zero-gap collisions at round-off speeds, below any delta (the run "
                "collapses after a few t_c whatever delta is); use restitution > 0 (1e-3 "
                "runs; the paper uses 0.1), or dim = 1 with delta = 0 for the exact "
                "sticky mode")
        if self.impulse != "isotropic" and self.dim != 1:
            raise InputError(f"impulse {self.impulse!r} is for 1D scenes; in {self.dim}D it "
                             "is 'isotropic'")
        if self.impulse_points and self.dim == 1 and self.lattice_spacing:
            raise InputError("effects.impulse_points is not available with a 1D lattice")
        need = 5 if "hopping" in self.effects else 3
        if self.boundary == "periodic" and self.box < need * self.cell_size * (1 + 1e-9):
            raise InputError(f"box too small: a periodic box must hold at least {need} cells "
                             f"of side cell_size = {self.cell_size:g}, i.e. box >= "
                             f"{need * self.cell_size:g}; got box = {self.box:g}")
        if self.boundary == "walls" and self.box <= 3.0:
            raise InputError(f"box too small: a box with walls must be longer than 3 "
                             f"diameters (the packing needs 3 cells); got box = {self.box:g}")
        nc = int(self.box // (self.cell_size * (1.0 + 1e-9)))
        if n_cells_total(nc, self.dim) > MAX_CELLS:
            least = self.box / MAX_CELLS ** (1.0 / self.dim)
            raise InputError(f"box = {self.box:g} with cell_size = {self.cell_size:g} needs "
                             f"{nc}^{self.dim} = {float(nc) ** self.dim:.3g} cells, more than "
                             f"the engine's {MAX_CELLS:.0e}: raise cell_size to at least "
                             f"{least * 1.001:.3g} (a speed knob, not physics) or use a "
                             "smaller box")
        if self.sticky:
            bad = [n for n in self.effects if n != "impulse_points"]
            if bad:
                raise InputError(f"the exact 1D sticky mode (dim = 1, restitution = 0, delta = "
                                 f"0) has no effect {', '.join(map(repr, bad))}; use "
                                 "restitution > 0 or delta > 0 for the general engine")
            if self.boundary != "periodic":
                raise InputError("the exact 1D sticky mode (dim = 1, restitution = 0, delta "
                                 "= 0) runs on a periodic ring; use boundary = 'periodic'")

    @property
    def sticky(self) -> bool:
        """Whether the scene runs in the exact 1D sticky mode (:mod:`sim.core.sticky1d`):
        dim = 1, restitution = 0 and delta = 0, i.e. every collision perfectly inelastic
        (clusters move rigidly and merge). The general engine cannot: with r = 0 and
        delta = 0 a cluster hit from behind makes endless zero-gap collisions (inelastic
        collapse); with delta > 0 slow collisions are elastic, which the general engine
        does model."""
        return self.dim == 1 and self.restitution == 0.0 and self.delta == 0.0

    # ---- derived quantities ------------------------------------------------------
    @property
    def impulse_points(self) -> tuple:
        """The impulse points (fractions of the box) of effect impulse_points, or ()."""
        eff = self.effects.get("impulse_points")
        return tuple(eff["points"]) if eff else ()

    # what a run may change when it is continued to a later t_end (sim.runner): what the
    # physics depends on stays, only the bookkeeping and the sampling's far end change
    CONTINUABLE = ("name", "seeds", "t_end", "n_samples", "snapshot_times")

    def continuation_problem(self, earlier: "Scene") -> str | None:
        """Why a run of `earlier` cannot be continued as a run of this scene, or None when
        it can: every field but name, seeds, t_end, n_samples and snapshot_times is the
        same, this scene's snapshot times up to earlier.t_end are the earlier ones, and
        the sample times of `earlier` (t_c) are the first sample times of this scene (to
        1e-12 relative; the run keeps the times it sampled at), i.e. this scene samples
        the same log-spaced grid further on."""
        mine, theirs = self.to_dict(), earlier.to_dict()
        differ = [k for k in mine if k not in self.CONTINUABLE and mine[k] != theirs[k]]
        if differ:
            return "it differs in " + ", ".join(
                f"{k} ({theirs[k]!r} there, {mine[k]!r} here)" for k in differ)
        if self.t_end < earlier.t_end:
            return (f"its run goes to t_end = {earlier.t_end:g}, further than this scene's "
                    f"{self.t_end:g}; a run is continued, not shortened")
        snaps = sorted(t for t in self.snapshot_times if t <= earlier.t_end)
        if snaps != sorted(earlier.snapshot_times):
            return (f"its snapshot times {sorted(earlier.snapshot_times)} are not this "
                    f"scene's up to its t_end ({snaps}); only later snapshots may be added")
        from .schedule import sample_times

        old, new = sample_times(earlier), sample_times(self)
        if len(old) > len(new) or not np.allclose(new[:len(old)], old, rtol=1e-12, atol=0):
            return (f"its {len(old)} sample times (t_first = {earlier.t_first:g}, t_end = "
                    f"{earlier.t_end:g}, n_samples = {earlier.n_samples}) are not the first "
                    f"of this scene's {len(new)} (t_end = {self.t_end:g}, n_samples = "
                    f"{self.n_samples}); to continue a run, keep its spacing: t_end = "
                    "t_first * q^(n_samples - 1) with the same ratio q")
        return None

    def replace(self, **changes) -> "Scene":
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain JSON-able dict (lists, nested dicts)."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for k in ("seeds", "observables", "snapshot_times"):
            d[k] = list(d[k])
        d["effects"] = self.effects.thaw()
        return d

    def hash(self, ignore=()) -> str:
        """Content hash of what the physics depends on and what is recorded: every field
        but the name, which only labels the scene (so renaming a scene or a figure
        variant keeps its hash, and its saved runs stay valid), and but the fields in
        `ignore` (e.g. ``("seeds",)`` to match one seed's run with its ensemble). The one
        definition of "the same scene" for results, checkpoints, figure data,
        ``python -m paper.campaign`` and ``shock paper --reuse``."""
        d = self.to_dict()
        for k in dict.fromkeys(("name", *ignore)):
            if k not in d:
                raise InputError(f"ignore: {k!r} is not a scene field")
            del d[k]
        blob = json.dumps(d, sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    # ---- TOML ----------------------------------------------------------------------
    @classmethod
    def from_dict(cls, d: dict) -> "Scene":
        """A scene from a dict (a TOML table or the ``scene`` of a result file). The key
        ``impulse_points`` of files written before effects.impulse_points existed is read
        as that effect."""
        if not isinstance(d, dict):
            raise InputError(f"a scene must be a table of keys, got {type(d).__name__}")
        d = dict(d)
        if "impulse_points" in d:                 # legacy spelling (granular-shock 0.1)
            pts = d.pop("impulse_points")
            if pts:
                eff = d.get("effects") or {}
                if not hasattr(eff, "items"):
                    raise InputError(f"effects must be a table of effect tables, got {eff!r}")
                eff = dict(eff)
                if "impulse_points" in eff:
                    raise InputError("impulse_points is given twice (top level and "
                                     "effects.impulse_points); keep effects.impulse_points")
                eff["impulse_points"] = {"points": pts}
                d["effects"] = eff
        known = {f.name for f in dataclasses.fields(cls)}
        bad = set(d) - known
        if bad:
            raise InputError(f"unknown scene key(s) {', '.join(sorted(bad))}; known: "
                             f"{', '.join(sorted(known))}")
        return cls(**d)

    @classmethod
    def load(cls, path) -> "Scene":
        """A scene from a TOML file; errors name the file."""
        path = Path(path)
        d = read_toml(path, "scene")
        try:
            return cls.from_dict(d)
        except InputError as exc:
            raise InputError(f"{path}: {exc}") from None

    def to_toml(self) -> str:
        d = self.to_dict()
        effects = d.pop("effects")
        lines = [f"{k} = {_toml_value(v)}" for k, v in d.items()]
        for name, params in effects.items():
            lines.append("")
            lines.append(f"[effects.{name}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in params.items()]
        return "\n".join(lines) + "\n"

    def save(self, path) -> None:
        atomic_write_text(path, self.to_toml())


def as_scene(value, name: str = "scene") -> Scene:
    """`value` if it is a :class:`Scene`; anything else (a dict, a TOML path, a result)
    is refused in one line that says how to make one."""
    if not isinstance(value, Scene):
        raise InputError(f"{name} must be a sim.Scene (sim.Scene(name=..., ...), "
                         f"sim.Scene.load(path) or sim.Scene.from_dict(d)), got a "
                         f"{type(value).__name__}")
    return value


def _seq(v, name):
    if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
        raise InputError(f"{name} must be a list, got {v!r}")
    return tuple(v)


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} to TOML")
