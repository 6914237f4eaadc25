"""The event-driven engine: a thin Python shell around the compiled kernel.

Conventions (all engine-level quantities):

* lengths in particle diameters (diameter = 1), masses in particle masses (mass = 1);
* time in the unit of the velocities you give (the *simulation's own unit*); the scenes
  convert to the paper's unit t_c = 1 / (v0 n^(1/d)) before calling the engine;
* positions of particle centres, periodic box [0, box)^d unless ``walls=True``, in which
  case centres live in [0.5, box - 0.5] and reflect elastically there.

The engine validates and converts input, owns the state arrays, runs the kernel in
chunks (so progress can be shown and Ctrl-C is safe between chunks) and never changes the
trajectory by being asked where particles are.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ._build import KernelConfig, load_kernels

class InelasticCollapseError(RuntimeError):
    """The collapse guard fired: a particle took part in too many consecutive collisions
    that closed (almost) no gap, the signature of inelastic collapse. Event-driven
    simulation cannot continue past it; use a velocity scale delta > 0 (collisions slower
    than delta are elastic) or a restitution law that tends to 1 fast enough."""


@dataclass(frozen=True)
class EffectSettings:
    """Parameters of optional effects; each one is compiled in only when set."""

    types: np.ndarray | None = None      # 0 = E (elastic), 1 = I (inelastic) per particle
    hopping_kappa: float | None = None   # hopping threshold kappa; None: no hopping
    hopping_every: int = 100             # hopping test every this many collisions
    hopping_scope: str = "system"        # "system": all moving particles every K
                                         # collisions (paper); "particle": a particle
                                         # after every K-th of its own collisions
    chi: float | None = None             # power-law restitution exponent; None: step law


class Engine:
    """Event-driven simulation of identical hard spheres (rods, disks, balls).

    Parameters
    ----------
    positions : (N, d) or (N,) array
        Centre positions in diameters, inside the box. No two centres closer than 1.
    velocities : array like `positions`
        In diameters per time unit (the unit the simulation then uses).
    box : float
        Side of the cubic box in diameters; at least 3 cells of side >= 1 fit along it.
    restitution : float in [0, 1]
        Coefficient r; applies when the normal approach speed exceeds `delta`, else the
        collision is elastic (paper Sec. "Model for Simulation").
    delta : float >= 0
        Velocity scale of the restitution law (same unit as the velocities).
    walls : bool
        Reflecting walls instead of periodic boundaries.
    cell_size : float >= 1
        Minimum side of the cells of the cell list (a speed knob, not physics).
    rebase_interval : float
        The internal clock is shifted back by an integer whenever it passes this value.
    effects : EffectSettings, optional
        Optional effects (particle types, hopping, power-law restitution).
    collapse_count : int
        Consecutive near-zero-gap collisions of one particle that count as collapse.
    """

    def __init__(self, positions, velocities, box, *, restitution=1.0, delta=0.0,
                 walls=False, cell_size=1.0, rebase_interval=1024.0,
                 effects: EffectSettings | None = None, collapse_count=100_000,
                 collapse_gap=1e-12):
        pos, vel, box = _validate_configuration(positions, velocities, box, walls)
        self.squeeze = np.asarray(positions).ndim == 1
        r = float(restitution)
        if not (0.0 <= r <= 1.0) or math.isnan(r):
            raise ValueError(f"restitution must lie in [0, 1], got {restitution!r}")
        delta = float(delta)
        if not (delta >= 0.0) or math.isinf(delta):
            raise ValueError(f"delta must be finite and >= 0, got {delta!r}")
        if not (cell_size >= 1.0) or not math.isfinite(cell_size):
            raise ValueError(f"cell_size must be >= 1 (one diameter), got {cell_size!r}")
        if not (math.isfinite(rebase_interval) and rebase_interval >= 1.0):
            raise ValueError(f"rebase_interval must be finite and >= 1, got {rebase_interval!r}")
        if int(collapse_count) != collapse_count or collapse_count < 1:
            raise ValueError(f"collapse_count must be a whole number >= 1, got {collapse_count!r}")
        effects = effects or EffectSettings()
        if int(effects.hopping_every) != effects.hopping_every:
            raise ValueError(f"hopping_every must be a whole number, got {effects.hopping_every!r}")
        n, dim = pos.shape
        law = 0 if effects.chi is None else 1
        if law == 1 and not (effects.chi > 0):
            raise ValueError(f"chi must be positive, got {effects.chi!r}")
        hopping = effects.hopping_kappa is not None
        self.config = KernelConfig(dim=dim, walls=bool(walls),
                                   types=effects.types is not None, hopping=hopping,
                                   law=law)
        self.k = load_kernels(self.config)
        k = self.k
        # strictly more than one diameter so round-off never hides a neighbour
        nc = int(box // (cell_size * (1.0 + 1e-9)))
        need = 5 if hopping else 3
        if nc < need and not walls:
            raise ValueError(
                f"box must hold at least {need} cells of side >= {cell_size} "
                f"(box >= {need * cell_size * (1 + 1e-9):.6g}), got box={box}")
        nc = max(nc, 1)
        if nc ** dim > 50_000_000:
            raise ValueError(f"{nc}^{dim} cells is too many; raise cell_size")
        self.box = box
        self.nc = nc
        self.edges = np.arange(nc + 1, dtype=np.float64) * (box / nc)
        self.edges[-1] = box
        offs = np.array(list(itertools.product((-1, 0, 1), repeat=dim)), dtype=np.int64)
        self.offsets = offs
        layer = np.empty((2 * dim, 3 ** (dim - 1), dim), dtype=np.int64)
        for kk in range(dim):
            for bit, step in ((0, -1), (1, 1)):
                layer[2 * kk + bit] = offs[offs[:, kk] == step]
        self.layer_offsets = np.ascontiguousarray(layer.reshape(-1, dim))
        self.offsets5 = np.array(list(itertools.product(range(-2, 3), repeat=dim)),
                                 dtype=np.int64)
        s = {}
        s["pos"] = pos
        s["vel"] = vel
        for name in ("tloc", "coll_time", "cross_time", "ev_time", "hkey"):
            s[name] = np.zeros(n)
        s["last_coll"] = np.full(n, -np.inf)
        s["removed_time"] = np.zeros(n)
        for name in ("ncoll", "coll_partner", "coll_pcount", "cross_code", "cell_id",
                     "nxt", "prv", "heap", "hpos", "moving_ids", "rapid", "removed_ids"):
            s[name] = np.zeros(n, dtype=np.int64)
        s["cellc"] = np.zeros((n, dim), dtype=np.int64)
        s["cell_head"] = np.full(nc ** dim, -1, dtype=np.int64)
        flags = np.zeros(n, dtype=np.int64)
        if effects.types is not None:
            types = np.asarray(effects.types)
            if types.shape != (n,):
                raise ValueError(f"types must have shape ({n},), got {types.shape}")
            flags[types != 0] |= k.FL_TYPE_I
        s["flags"] = flags
        fs = np.zeros(k.NF)
        fs[k.F_BOX] = box
        fs[k.F_R] = r
        fs[k.F_DELTA] = delta
        fs[k.F_CHI] = effects.chi if effects.chi is not None else 0.0
        fs[k.F_REBASE] = float(rebase_interval)
        fs[k.F_KAPPA] = effects.hopping_kappa if hopping else 0.0
        fs[k.F_COLLAPSE_GAP] = float(collapse_gap)
        ist = np.zeros(k.NI, dtype=np.int64)
        ist[k.I_NC] = nc
        every = int(effects.hopping_every)
        if hopping and every < 1:
            raise ValueError(f"hopping_every must be >= 1, got {every}")
        ist[k.I_HOPK] = max(every, 1)
        scopes = {"system": 0, "particle": 1}
        if effects.hopping_scope not in scopes:
            raise ValueError(f"hopping_scope must be one of {sorted(scopes)}, got "
                             f"{effects.hopping_scope!r}")
        ist[k.I_HOPSCOPE] = scopes[effects.hopping_scope]
        ist[k.I_COLLAPSE_COUNT] = int(collapse_count)
        s["fs"] = fs
        s["ist"] = ist
        self.s = s
        self.collapsed = False
        self.work = np.zeros(2 * dim)                      # kernel scratch
        self.iwork = np.zeros(n + dim, dtype=np.int64)
        self.time = 0.0
        k.setup(s["pos"], s["vel"], s["tloc"], s["ncoll"], s["coll_time"],
                s["coll_partner"], s["coll_pcount"], s["cross_time"], s["cross_code"],
                s["ev_time"], s["cellc"], s["cell_id"], s["cell_head"], s["nxt"],
                s["prv"], s["heap"], s["hkey"], s["hpos"], s["flags"], s["moving_ids"],
                self.edges, self.offsets, fs, ist)

    # ---- running -------------------------------------------------------------------
    def _run_args(self):
        s = self.s
        return (s["pos"], s["vel"], s["tloc"], s["ncoll"], s["coll_time"],
                s["coll_partner"], s["coll_pcount"], s["cross_time"], s["cross_code"],
                s["ev_time"], s["cellc"], s["cell_id"], s["cell_head"], s["nxt"],
                s["prv"], s["heap"], s["hkey"], s["hpos"], s["flags"], s["moving_ids"],
                s["last_coll"], s["rapid"], s["removed_ids"], s["removed_time"],
                self.edges, self.offsets, self.layer_offsets, self.offsets5, s["fs"],
                s["ist"], self.work, self.iwork)

    def step(self, t_stop: float, max_events: int) -> int:
        """Process at most `max_events` events up to absolute time `t_stop`.
        Returns the kernel status code; raises InelasticCollapseError on collapse."""
        if self.collapsed:
            raise InelasticCollapseError("this engine stopped at an inelastic collapse; it "
                                         "cannot be run further")
        if not (t_stop >= self.time):
            raise ValueError(f"t_stop must be >= the current time {self.time}, got {t_stop}")
        if max_events < 1:
            raise ValueError(f"max_events must be >= 1, got {max_events}")
        status = int(self.k.run(*self._run_args(), float(t_stop), int(max_events)))
        if status == self.k.ST_COLLAPSE:
            self.collapsed = True
            ist = self.s["ist"]
            self.time = self.s["fs"][self.k.F_OFFSET] + self.s["fs"][self.k.F_T]
            raise InelasticCollapseError(
                f"inelastic collapse at t = {self.time:.17g}: particle "
                f"{ist[self.k.I_COLLAPSE_I]} took part in more than "
                f"{ist[self.k.I_COLLAPSE_COUNT]} consecutive collisions that closed no "
                f"gap (r = {self.s['fs'][self.k.F_R]}, delta = "
                f"{self.s['fs'][self.k.F_DELTA]}). Event-driven dynamics cannot go past "
                "this point: use delta > 0 so that slow collisions are elastic.")
        if status in (self.k.ST_REACHED, self.k.ST_IDLE):
            self.time = float(t_stop)
        return status

    def run_until(self, t_stop: float, chunk_events: int = 1 << 20, callback=None):
        """Advance to absolute time `t_stop`. `callback(engine)` is called between
        compiled chunks of `chunk_events` events (for progress, never inside a kernel)."""
        t_stop = float(t_stop)
        if not math.isfinite(t_stop):
            raise ValueError(f"t_stop must be finite, got {t_stop}")
        if chunk_events < 1:
            raise ValueError(f"chunk_events must be >= 1, got {chunk_events}")
        while True:
            status = self.step(t_stop, chunk_events)
            if status != self.k.ST_BUDGET:
                return status
            if callback is not None:
                callback(self)

    # ---- reading the state (never changes the trajectory) --------------------------
    def positions(self, t: float | None = None, wrap: bool = True) -> np.ndarray:
        """Centre positions at absolute time t (default: the current time)."""
        t = self.time if t is None else float(t)
        out = self.k.positions_at(self.s["pos"], self.s["vel"], self.s["tloc"],
                                  self.s["fs"], t, bool(wrap and not self.config.walls))
        return out[:, 0] if self.squeeze else out

    @property
    def velocities(self) -> np.ndarray:
        v = self.s["vel"].copy()
        return v[:, 0] if self.squeeze else v

    def counter(self, name: str) -> int:
        """A kernel counter: 'collisions', 'events', 'delta_rule', 'invalid',
        'crossings', 'walls', 'moving', 'removed', 'rebases', 'hop_tests'."""
        key = {"collisions": "I_NCOLL", "events": "I_NEVENTS", "delta_rule": "I_NDELTA",
               "invalid": "I_NINVALID", "crossings": "I_NCROSS", "walls": "I_NWALL",
               "moving": "I_NMOVING", "removed": "I_NREMOVED", "rebases": "I_NREBASE",
               "hop_tests": "I_NHOPTESTS"}
        if name not in key:
            raise ValueError(f"unknown counter {name!r}; choose from {sorted(key)}")
        return int(self.s["ist"][getattr(self.k, key[name])])

    @property
    def collisions(self) -> int:
        return self.counter("collisions")

    @property
    def moving_ids(self) -> np.ndarray:
        """Indices of particles that have moved, in the order they started moving."""
        return self.s["moving_ids"][: self.counter("moving")].copy()

    @property
    def removed_ids(self) -> np.ndarray:
        return self.s["removed_ids"][: self.counter("removed")].copy()

    @property
    def flags(self) -> np.ndarray:
        return self.s["flags"].copy()

    @property
    def particle_collisions(self) -> np.ndarray:
        """Collisions (and wall reflections, removals) of each particle."""
        return self.s["ncoll"].copy()

    # ---- checkpoint ---------------------------------------------------------------
    def state_dict(self) -> dict:
        """Every array the trajectory depends on, plus the Python-side clock."""
        d = {f"state_{k}": v.copy() for k, v in self.s.items()}
        d["engine_time"] = np.array(self.time)
        return d

    def load_state_dict(self, d: dict) -> None:
        for name in self.s:
            arr = np.asarray(d[f"state_{name}"])
            if arr.shape != self.s[name].shape or arr.dtype != self.s[name].dtype:
                raise ValueError(f"checkpoint array {name!r} does not match this engine")
            self.s[name][...] = arr
        self.time = float(d["engine_time"])


def _validate_configuration(positions, velocities, box, walls):
    try:
        box = float(box)
    except (TypeError, ValueError):
        raise ValueError(f"box must be a number, got {box!r}") from None
    if not (math.isfinite(box) and box > 0):
        raise ValueError(f"box must be positive and finite, got {box}")
    if not walls and box <= 3.0:
        raise ValueError(f"a periodic box must be longer than 3 diameters, got box={box}")
    pos = np.array(positions, dtype=np.float64)
    vel = np.array(velocities, dtype=np.float64)
    if pos.ndim == 1:
        pos = pos[:, None]
    if vel.ndim == 1:
        vel = vel[:, None]
    if pos.ndim != 2 or pos.shape[1] not in (1, 2, 3):
        raise ValueError(f"positions must have shape (N,), (N, 2) or (N, 3), got "
                         f"{np.shape(positions)}")
    if vel.shape != pos.shape:
        raise ValueError(f"velocities must have the shape of positions {np.shape(positions)},"
                         f" got {np.shape(velocities)}")
    if pos.shape[0] < 1:
        raise ValueError("need at least one particle")
    if not np.all(np.isfinite(pos)):
        raise ValueError("positions contain NaN or inf")
    if not np.all(np.isfinite(vel)):
        raise ValueError("velocities contain NaN or inf")
    if walls:
        if np.any(pos < 0.5) or np.any(pos > box - 0.5):
            raise ValueError("with walls, centres must lie in [0.5, box - 0.5]")
    else:
        pos = pos - box * np.floor(pos / box)
        pos[pos >= box] -= box
    i, j, dist = closest_pair(pos, box, periodic=not walls)
    if dist < 1.0 - 1e-9:
        raise ValueError(f"particles {i} and {j} overlap: centre distance {dist:.6g} < 1 "
                         "(the diameter)")
    return np.ascontiguousarray(pos), np.ascontiguousarray(vel), box


def closest_pair(pos, box, periodic=True):
    """(i, j, distance) of the closest pair of centres; uses scipy's KD-tree."""
    from scipy.spatial import cKDTree

    n = pos.shape[0]
    if n < 2:
        return -1, -1, np.inf
    if periodic:
        p = np.mod(pos, box)
        p[p >= box] = 0.0
        tree = cKDTree(p, boxsize=box)
    else:
        p = pos
        tree = cKDTree(p)
    d, idx = tree.query(p, k=2)
    a = int(np.argmin(d[:, 1]))
    return a, int(idx[a, 1]), float(d[a, 1])
