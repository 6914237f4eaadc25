"""Initial states: random non-overlapping packings, lattices and impulses, and the
system a scene builds for one seed (:func:`build_system`).

Lengths in particle diameters. The packing fraction phi is the volume fraction
N * v_d / box^d with v_d the volume of a ball of diameter 1 (pi/4 in 2D, 1 in 1D,
pi/6 in 3D).
"""
from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from shockbase.errors import InputError

from .core.engine import Engine
from .core.registry import EFFECTS, active_columns
from .core.state import n_cells_total, spatial_order, state_bytes
from .core.sticky1d import StickyEngine

RSA_MAX_PHI = {1: 0.70, 2: 0.50, 3: 0.33}  # well below the jamming limits of RSA


def particle_volume(dim: int) -> float:
    """Volume of a ball of diameter 1 in `dim` dimensions."""
    return math.pi ** (dim / 2) / math.gamma(dim / 2 + 1) * 0.5 ** dim


def number_for_phi(phi: float, box: float, dim: int) -> int:
    """Number of particles that give packing fraction phi in a box of side `box`."""
    return int(round(phi * box ** dim / particle_volume(dim)))


@njit(cache=True)
def _rsa_fill(pos, n_have, n_want, box, cand, cell_head, nxt, nc, diam):
    """Random sequential addition: try candidates in order, keep those with no overlap
    (particle k has diameter diam[k]; the cells are at least the largest diameter)."""
    dim = pos.shape[1]
    cs = box / nc
    used = 0
    for q in range(cand.shape[0]):
        if n_have >= n_want:
            break
        used = q + 1
        ok = True
        cc = np.empty(dim, np.int64)
        for k in range(dim):
            cc[k] = min(int(cand[q, k] / cs), nc - 1)
        # scan the 3^dim block of cells
        nb = 3 ** dim
        for o in range(nb):
            rem = o
            c = 0
            stride = 1
            for k in range(dim):
                d = rem % 3 - 1
                rem //= 3
                x = (cc[k] + d) % nc
                c += x * stride
                stride *= nc
            j = cell_head[c]
            while j >= 0:
                r2 = 0.0
                for k in range(dim):
                    dx = pos[j, k] - cand[q, k]
                    if dx > 0.5 * box:
                        dx -= box
                    elif dx < -0.5 * box:
                        dx += box
                    r2 += dx * dx
                contact = 0.5 * (diam[j] + diam[n_have])
                if r2 < contact * contact:
                    ok = False
                    break
                j = nxt[j]
            if not ok:
                break
        if ok:
            for k in range(dim):
                pos[n_have, k] = cand[q, k]
            c = 0
            stride = 1
            for k in range(dim):
                c += cc[k] * stride
                stride *= nc
            nxt[n_have] = cell_head[c]
            cell_head[c] = n_have
            n_have += 1
    return n_have, used


def random_packing(n: int, box: float, dim: int, rng: np.random.Generator,
                   fixed: np.ndarray | None = None,
                   diameters: np.ndarray | None = None) -> np.ndarray:
    """`n` non-overlapping centres, uniform by random sequential addition in the periodic
    box [0, box)^dim, after the `fixed` centres (which come first in the result).
    `diameters`: (len(fixed) + n,) diameters in the order of the result (default 1:
    unit diameters); the particles are added in that order, so put the largest first.
    Reproducible for a given generator state."""
    fixed = np.zeros((0, dim)) if fixed is None else np.asarray(fixed, float).reshape(-1, dim)
    total = n + fixed.shape[0]
    if diameters is None:
        diam = np.ones(total)
    else:
        diam = np.asarray(diameters, dtype=np.float64)
        if diam.shape != (total,) or not np.all(diam > 0):
            raise InputError(f"diameters must be {total} positive numbers (fixed particles "
                             f"first), got shape {diam.shape}")
    phi = particle_volume(dim) * float(np.sum(diam ** dim)) / box ** dim
    if phi > RSA_MAX_PHI[dim]:
        raise InputError(f"packing fraction {phi:.3f} is too dense for random sequential "
                         f"addition in {dim}D (max {RSA_MAX_PHI[dim]})")
    nc = max(int(box // (1.0000001 * max(1.0, float(diam.max())))), 1)
    if nc < 3:
        raise InputError(f"box must be larger than 3 diameters, got {box}")
    pos = np.zeros((total, dim))
    cell_head = np.full(nc ** dim, -1, dtype=np.int64)
    nxt = np.full(total, -1, dtype=np.int64)
    have = 0
    if fixed.shape[0]:
        have, _ = _rsa_fill(pos, 0, fixed.shape[0], box, np.mod(fixed, box), cell_head,
                            nxt, nc, diam)
        if have != fixed.shape[0]:
            raise InputError("the fixed particles overlap each other")
    tries = 0
    while have < total:
        batch = max(1024, 2 * (total - have))
        cand = rng.random((batch, dim)) * box
        have, _ = _rsa_fill(pos, have, total, box, cand, cell_head, nxt, nc, diam)
        tries += batch
        if tries > 200 * total + 10_000:
            raise RuntimeError("random sequential addition made no progress")
    return pos


def impulse(dim: int, centre, v0: float, kind: str = "isotropic"):
    """Positions and velocities of the particles that carry the initial impulse.

    2D isotropic: four particles at the centre moving with speed v0 along 0, pi/2, pi,
    3pi/2 (the paper); they sit 0.75 diameters from the centre so they do not touch.
    3D: six particles along +-x, +-y, +-z. 1D: 'single' (one rod moving right) or
    'pair' (two rods moving apart), centre at `centre`.
    """
    centre = np.asarray(centre, float).reshape(dim)
    if dim == 1:
        if kind in ("single", "isotropic"):
            return centre[None, :].copy(), np.array([[v0]])
        if kind == "pair":
            p = np.array([[centre[0] - 0.5 - 1e-9], [centre[0] + 0.5 + 1e-9]])
            return p, np.array([[-v0], [v0]])
        raise InputError(f"1D impulse kind must be 'single' or 'pair', got {kind!r}")
    if kind != "isotropic":
        raise InputError(f"{dim}D impulse kind must be 'isotropic', got {kind!r}")
    dirs = np.concatenate([np.eye(dim), -np.eye(dim)])
    return centre + 0.75 * dirs, v0 * dirs


def lattice_1d(n: int, spacing: float) -> np.ndarray:
    """Rods at 0, a, 2a, ... (centre positions), shape (n, 1)."""
    if not spacing >= 1.0:
        raise InputError(f"spacing must be >= 1 (the rod length), got {spacing}")
    return (np.arange(n) * float(spacing))[:, None]


# ---- what a scene will cost, before it is built -----------------------------------------
def particles_for(scene) -> int:
    """Particles a scene builds (before effects remove overlapping ones): the lattice in
    1D with lattice_spacing, else phi box^d / v_d plus the impulse particles."""
    if scene.dim == 1 and scene.lattice_spacing:
        return int(scene.box // scene.lattice_spacing)
    n_imp = (2 * scene.dim if scene.dim > 1 else (2 if scene.impulse == "pair" else 1))
    return background_count(scene) + n_imp * max(1, len(scene.impulse_points))


def _size_effect(scene):
    """(name, params) of the scene's effect that sets particle sizes, or None."""
    for name, params in scene.effects.items():
        if EFFECTS[name].draw_diameters is not None:
            return name, params
    return None


def background_count(scene) -> int:
    """Background particles of a random packing at the scene's phi (unit diameters, or
    the size distribution of an effect that sets sizes)."""
    sized = _size_effect(scene)
    if sized is None:
        return number_for_phi(scene.phi, scene.box, scene.dim)
    name, params = sized
    return EFFECTS[name].count_for_phi(dict(params), scene.dim, float(scene.box), scene.phi)


# Bytes per recorded value while a run samples (a float object in a Python list, then
# its array copy); a local worker process's own memory before it builds anything
# (Python, numpy, numba and a loaded kernel; the measurement behind it:
# docs/engine-benchmarks.md, "the memory the size guards reserve").
SAMPLE_BYTES = 64
WORKER_BYTES = 160_000_000


def cost_parts(scene) -> dict:
    """What one realisation of `scene` needs, from the scene alone (bytes unless
    named): "engine" (sim.core.state.state_bytes, exact), "setup" (packing and ordering
    of the initial state: about 64 d + 64 bytes per particle and 8 per packing cell),
    "samples" (the sample times and n_samples values of every observable), "snapshots"
    (positions, float32, and two flags per particle and snapshot), and the counts
    "particles", "cells" and "sample_reads" (n_samples x particles: every sample reads
    the particles, one event's worth of work each)."""
    n = particles_for(scene)
    d = scene.dim
    nc = int(scene.box // (scene.cell_size * (1.0 + 1e-9)))
    cells = n_cells_total(nc, d)
    rsa_cells = float(max(int(scene.box // 1.0000001), 1)) ** d
    walls = scene.boundary == "walls"
    ctxs = {name: {"n": n, "dim": d, "box": float(scene.box), "walls": walls,
                   "params": dict(params)} for name, params in scene.effects.items()}
    engine = state_bytes(n, cells, d,
                         removes=any(EFFECTS[e].removes for e in scene.effects), ctxs=ctxs,
                         columns=active_columns(tuple(scene.effects), d))
    n_obs = max(len(scene.observables), 1)
    return {
        "engine": int(engine),
        "setup": int(n * (64 * d + 64) + 8 * rsa_cells),
        "samples": int(scene.n_samples * (8 + SAMPLE_BYTES * n_obs)),
        "snapshots": int(len(scene.snapshot_times) * n * (4 * d + 2 + 8 * d)),
        "particles": n, "cells": cells, "sample_reads": float(scene.n_samples) * n,
    }


def memory_estimate(scene) -> int:
    """Bytes one realisation of `scene` needs at its peak, estimated from the scene alone
    (:func:`cost_parts`: engine state, setup, samples, snapshots). Meant to refuse what
    cannot fit, not to budget."""
    c = cost_parts(scene)
    return int(c["engine"] + c["setup"] + c["samples"] + c["snapshots"])


def available_memory() -> int:
    """Bytes of memory available to new allocations now (MemAvailable of /proc/meminfo;
    else the physical memory)."""
    try:
        with open("/proc/meminfo") as fh:      # not a user's file: no guarded reader
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not Linux
        return 1 << 62


def _gib(b) -> str:
    return f"{b / 2 ** 30:.3g} GiB"


def check_feasible(scene, concurrent: int = 1) -> int:
    """Refuse at once, before anything is built, a scene whose sizes this machine cannot
    take: its particles, cells, samples and snapshots (:func:`cost_parts`) in memory,
    for `concurrent` realisations at a time (local worker processes, each also with its
    own WORKER_BYTES), plus the whole ensemble's series and snapshots that the calling
    process collects; and its samples' work (n_samples x particles) within the event
    limit (sim.core.EVENT_LIMIT). Returns the estimate in bytes per realisation. Raises
    InputError naming the numbers and the remedy."""
    from .core.engine import EVENT_LIMIT

    c = cost_parts(scene)
    need = memory_estimate(scene)
    k = max(1, int(concurrent))
    runs = len(scene.seeds)
    collected = runs * (c["samples"] + c["snapshots"]) + 3 * c["samples"]
    total = need * k + (WORKER_BYTES * k if k > 1 else 0) + collected
    have = available_memory()
    n = c["particles"]
    if total > have:
        parts = {"the engine state": c["engine"], "the initial packing": c["setup"],
                 f"{scene.n_samples:,} samples x {len(scene.observables)} observables":
                 c["samples"],
                 f"{len(scene.snapshot_times)} snapshots": c["snapshots"]}
        big = max(parts, key=parts.get)
        each = _gib(need) + (f" per run x {k} runs at a time" if k > 1 else "")
        fix = ("a smaller box or phi" if big in ("the engine state", "the initial packing")
               else "fewer samples (n_samples)" if "samples" in big else
               "fewer snapshot_times")
        raise InputError(
            f"scene {scene.name!r} needs about {_gib(total)} ({each}; {n:,} particles, box "
            f"= {scene.box:g}, phi = {scene.phi:g}, dim = {scene.dim}; most of it "
            f"{_gib(parts[big])} for {big}), more than the {_gib(have)} of memory "
            f"available; use {fix}" + (", or fewer workers" if k > 1 else ""))
    if c["sample_reads"] > EVENT_LIMIT:
        raise InputError(
            f"scene {scene.name!r}: n_samples = {scene.n_samples:,} samples of {n:,} "
            f"particles read {c['sample_reads']:.2g} particle states, more than the event "
            f"limit of {EVENT_LIMIT:.0e} (days of work); use fewer samples")
    return need


def check_count(count, what: str, bytes_each: int, hint: str) -> int:
    """Refuse at once a number of things (`count` worker processes, sweep points) whose
    memory, `bytes_each` each, passes the memory available; returns `count`."""
    have = available_memory()
    if count * bytes_each > have:
        raise InputError(f"{count:,} {what} need about {_gib(count * bytes_each)} "
                         f"({bytes_each / 1e6:.3g} MB each), more than the {_gib(have)} of "
                         f"memory available; {hint}")
    return count


# ---- the system of one seed of a scene -----------------------------------------------
@dataclass
class Initial:
    """An initial state before the engine is built.

    Fields: ``positions`` (N, d) in diameters and ``velocities`` (N, d) in the unit of
    v0, the impulse particles first (``n_impulse`` of them); ``centre`` the impulse
    point (diameters) and ``centres`` (k, d) the impulse points when there are several
    (else None); ``box`` side (diameters); ``dim``; ``v0`` the impulse speed; ``info``
    notes for the output's metadata; ``engine_effects`` engine-level effect parameters
    made by scene effects (e.g. ambient particle types). ``t_c`` (a property) is the
    engine time per t_c."""

    positions: np.ndarray
    velocities: np.ndarray
    n_impulse: int
    centre: np.ndarray
    centres: np.ndarray | None
    box: float
    dim: int
    v0: float
    info: dict = field(default_factory=dict)
    engine_effects: dict = field(default_factory=dict)

    @property
    def t_c(self) -> float:
        """Initial mean collision time 1/(v0 n^(1/d)) in engine time units."""
        n = len(self.positions)
        return 1.0 / (self.v0 * (n / self.box ** self.dim) ** (1.0 / self.dim))

    def replace(self, **changes) -> "Initial":
        return dataclasses.replace(self, **changes)


@dataclass
class System:
    """What `build_system` makes: the engine plus what observables need.

    Fields: ``engine`` (sim.Engine, in its own time unit); ``centre`` the impulse point
    (diameters; the mean of them for several); ``t_c`` engine time per t_c;
    ``n_particles``; ``info`` notes for the output's metadata; ``centres`` (k, d)
    impulse points when there are several (diameters), else None."""

    engine: Engine
    centre: np.ndarray              # the impulse point (mean of them for several)
    t_c: float                      # engine time per t_c
    n_particles: int
    info: dict = field(default_factory=dict)
    centres: np.ndarray | None = None   # (k, d) impulse points when there are several


def initial_state(scene, rng) -> Initial:
    """Positions and velocities of `scene` before its scene-level effects: a 1D lattice
    or a random packing around the impulse(s), in memory order along a Morton curve."""
    d = scene.dim
    box = float(scene.box)
    walls = scene.boundary == "walls"
    centre = np.full(d, box / 2)
    centres = None
    diam = sized = None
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
        n_bg = background_count(scene)
        sized = _size_effect(scene)
        diam = None
        if sized is not None:
            name, params = sized
            diam = np.r_[np.ones(n_imp), EFFECTS[name].draw_diameters(dict(params), d,
                                                                      n_bg, rng)]
        pos = random_packing(n_bg, box, d, rng, fixed=ip, diameters=diam)
        # memory order follows space: neighbours in space are neighbours in memory
        bg = pos[n_imp:]
        order = spatial_order(bg)
        pos = np.vstack([ip, bg[order]])
        vel = np.zeros_like(pos)
        vel[:n_imp] = iv
        if sized is not None:
            diam = np.r_[diam[:n_imp], diam[n_imp:][order]]
    if walls:
        # keep centres a radius from the walls
        a = 0.5 if diam is None else 0.5 * diam[:, None]
        inside = np.all((pos >= a) & (pos <= box - a), axis=1)
        inside[:n_imp] = True
        pos, vel = pos[inside], vel[inside]
        diam = None if diam is None else diam[inside]
    init = Initial(positions=pos, velocities=vel, n_impulse=n_imp, centre=centre,
                   centres=centres if centres is not None and len(centres) > 1 else None,
                   box=box, dim=d, v0=scene.v0)
    if sized is not None:
        init.engine_effects[sized[0]] = {"diameters": diam}
        init.info["phi_actual"] = float(particle_volume(d) * np.sum(diam ** d) / box ** d)
    return init


def build_system(scene, seed: int) -> System:
    """The initial state of `scene` for one seed (reproducible: SeedSequence(seed)),
    after the scene-level effects (in registration order), and its engine: the
    event-driven :class:`~sim.core.engine.Engine`, or for a sticky scene (dim = 1,
    restitution = 0, delta = 0: ``scene.sticky``) the exact
    :class:`~sim.core.sticky1d.StickyEngine`. A scene that cannot fit in memory is
    refused before anything is built (:func:`check_feasible`)."""
    check_feasible(scene)
    ss = np.random.SeedSequence(seed)
    rng = np.random.default_rng(ss)
    init = initial_state(scene, rng)
    init.info.update({"seed": int(seed), "entropy": str(ss.entropy)})
    for name in scene.effects:
        prepare = EFFECTS[name].prepare
        if prepare is not None:
            init = prepare(scene, init, rng)
    engine_effects = {}
    from .observables import OBSERVABLES
    if any(OBSERVABLES[o].feature == "momentum_budget" for o in scene.observables):
        engine_effects["momentum_budget"] = {"centre": tuple(float(x) for x in init.centre)}
    for name, params in scene.effects.items():
        if EFFECTS[name].level == "scene":
            continue
        p = {k: v for k, v in params.items() if EFFECTS[name].param(k).level != "scene"}
        p.update(init.engine_effects.get(name, {}))
        engine_effects[name] = p
    if scene.sticky:
        eng = StickyEngine(init.positions, init.velocities, scene.box)
    else:
        eng = Engine(init.positions, init.velocities, scene.box,
                     restitution=scene.restitution, delta=scene.delta,
                     walls=scene.boundary == "walls", cell_size=scene.cell_size,
                     effects=engine_effects)
    n = len(init.positions)
    info = dict(init.info)
    info["n_particles"] = n
    info["n_impulse"] = init.n_impulse
    return System(engine=eng, centre=init.centre, t_c=init.t_c, n_particles=n, info=info,
                  centres=init.centres)
