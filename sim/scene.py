"""Scenes: everything a run needs, as a frozen dataclass and as a TOML file.

A scene names the system (dimension, box, packing fraction, impulse), the collision law,
seeds, the run length, which observables are recorded at which log-spaced times, the
snapshot times, and the optional effects. Only what a scene names is built: an effect
that is not named is not compiled into the kernel at all.

Units in a scene: lengths in particle diameters; **times in units of the initial mean
collision time t_c = 1 / (v0 n^(1/d))**, n = N / box^d the number density; velocities (v0, delta) in one
unit of their own: delta is absolute, as in the paper (delta = 1e-4 with v0 = 1 by
default), so changing v0 at fixed delta changes the physics through delta / v0.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .observables import OBSERVABLES

EFFECTS = {
    # name: {parameter: default}
    "ambient": {"lam": 0.0, "relax_time": 20.0},
    "hopping": {"kappa": 0.2, "every": 100, "scope": "system"},
    "restitution_law": {"chi": 0.2},
}


@dataclass(frozen=True)
class Scene:
    """A simulation scene. Times in units of t_c, lengths in diameters (see module doc).

    effects : mapping effect name -> mapping of its parameters; the known effects and
        their defaults are in ``sim.scene.EFFECTS``; unknown names or keys are errors.
        ambient: lam = Lambda (<v^2> = lam^2 v0^2), relax_time in thermal collision
        times t_c / lam; hopping: kappa, every (collisions between tests), scope
        ("system": every moving particle every `every` collisions, as in the paper;
        "particle": each particle after every `every`-th of its own collisions);
        restitution_law: chi (1 - r(u) = (1 - r) min(1, (u / delta)^chi)).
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
    impulse_points: tuple = ()     # several impulses: positions as fractions of the box
    effects: dict = field(default_factory=dict)

    def __post_init__(self):
        f = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731  frozen dataclass
        f("seeds", tuple(int(s) for s in self.seeds))
        f("observables", tuple(self.observables))
        f("snapshot_times", tuple(float(t) for t in self.snapshot_times))
        f("impulse_points", tuple(tuple(float(x) for x in p) for p in self.impulse_points))
        eff = {}
        for name, params in dict(self.effects).items():
            if name not in EFFECTS:
                raise ValueError(f"unknown effect {name!r}; known: {sorted(EFFECTS)}")
            params = dict(params)
            bad = set(params) - set(EFFECTS[name])
            if bad:
                raise ValueError(f"unknown key(s) {sorted(bad)} for effect {name!r}; "
                                 f"known: {sorted(EFFECTS[name])}")
            eff[name] = {**EFFECTS[name], **params}
        f("effects", eff)
        self.validate()

    def validate(self):
        if self.dim not in (1, 2, 3):
            raise ValueError(f"dim must be 1, 2 or 3, got {self.dim}")
        for key in ("box", "v0", "t_end", "t_first", "cell_size"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{key} must be positive and finite, got {v!r}")
        if not (0 < self.phi < 1):
            raise ValueError(f"phi must lie in (0, 1), got {self.phi}")
        if not (0 <= self.restitution <= 1):
            raise ValueError(f"restitution must lie in [0, 1], got {self.restitution}")
        if not (self.delta >= 0 and math.isfinite(self.delta)):
            raise ValueError(f"delta must be finite and >= 0, got {self.delta}")
        if self.t_first >= self.t_end:
            raise ValueError(f"t_first ({self.t_first}) must be < t_end ({self.t_end})")
        if self.n_samples < 2:
            raise ValueError(f"n_samples must be >= 2, got {self.n_samples}")
        if not self.seeds:
            raise ValueError("seeds must name at least one seed")
        if len(set(self.seeds)) != len(self.seeds):
            raise ValueError(f"seeds must be distinct, got {self.seeds}")
        for o in self.observables:
            if o not in OBSERVABLES:
                raise ValueError(f"unknown observable {o!r}; known: {sorted(OBSERVABLES)}")
        if self.boundary not in ("periodic", "walls"):
            raise ValueError(f"boundary must be 'periodic' or 'walls', got {self.boundary!r}")
        if any(not (0 <= t <= self.t_end) for t in self.snapshot_times):
            raise ValueError("snapshot_times must lie in [0, t_end]")
        if self.lattice_spacing and self.dim != 1:
            raise ValueError("lattice_spacing is for 1D scenes")
        if self.lattice_spacing and self.lattice_spacing < 1:
            raise ValueError(f"lattice_spacing must be >= 1, got {self.lattice_spacing}")
        for p in self.impulse_points:
            if len(p) != self.dim or not all(0 <= x < 1 for x in p):
                raise ValueError(f"impulse_points must be {self.dim} fractions of the box in "
                                 f"[0, 1), got {p}")
        if self.impulse_points and self.dim == 1 and self.lattice_spacing:
            raise ValueError("impulse_points is not available with a 1D lattice")
        if "ambient" in self.effects and self.effects["ambient"]["lam"] < 0:
            raise ValueError("ambient.lam must be >= 0")
        if "hopping" in self.effects:
            h = self.effects["hopping"]
            if self.dim != 2:
                raise ValueError("the hopping effect is defined for dim = 2")
            if not (h["kappa"] >= 0 and int(h["every"]) == h["every"] and h["every"] >= 1):
                raise ValueError(f"hopping needs kappa >= 0 and a whole number every >= 1, "
                                 f"got kappa={h['kappa']!r}, every={h['every']!r}")
            if h["scope"] not in ("system", "particle"):
                raise ValueError(f"hopping.scope must be 'system' or 'particle', got "
                                 f"{h['scope']!r}")
        if "restitution_law" in self.effects:
            if not self.effects["restitution_law"]["chi"] > 0:
                raise ValueError("restitution_law.chi must be positive")
            if self.delta <= 0:
                raise ValueError("restitution_law needs delta > 0 (its velocity scale)")

    # ---- derived quantities ------------------------------------------------------
    def replace(self, **changes) -> "Scene":
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        for k in ("seeds", "observables", "snapshot_times"):
            d[k] = list(d[k])
        d["impulse_points"] = [list(p) for p in d["impulse_points"]]
        return d

    def hash(self) -> str:
        """Content hash (what the physics depends on and what is recorded)."""
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    # ---- TOML ----------------------------------------------------------------------
    @classmethod
    def from_dict(cls, d: dict) -> "Scene":
        known = {f.name for f in dataclasses.fields(cls)}
        bad = set(d) - known
        if bad:
            raise ValueError(f"unknown scene key(s) {sorted(bad)}; known: {sorted(known)}")
        return cls(**d)

    @classmethod
    def load(cls, path) -> "Scene":
        with open(path, "rb") as fh:
            d = tomllib.load(fh)
        return cls.from_dict(d)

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
        Path(path).write_text(self.to_toml())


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
