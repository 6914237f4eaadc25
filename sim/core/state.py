"""The kernel's state, in named groups, and the read-only view everyone else uses.

The compiled kernel receives one :class:`State` (a namedtuple of namedtuples of arrays),
so its functions take few arguments and every array has a name. Numba passes
namedtuples of arrays without the reference-counted runtime (``_nrt=False``) and caches
them like plain arrays.

The layout is chosen for the cache (docs/engine-benchmarks.md measures it): what an
event reads of a *neighbour* - its position, velocity, own time and the next particle
of its cell list - sits in one 64-byte row ``F[j]``, and the particle's integer
bookkeeping in one 48-byte row ``I[j]`` (:func:`layout` gives every column). Particles
are stored in the engine's own order - by cell, the cells numbered in small tiles
(:func:`cell_index`), ties broken by position - not the caller's; the engine maps every
input and output, so a caller's order changes neither the speed nor the trajectory.

Groups (N particles, DIM dimensions):

* ``p`` Particles: ``F`` (N, 8) float64 hot rows: centre at the particle's own time,
  velocity, that time, the next particle of the same cell (an integer stored as a
  float; -1 ends the list), then as many of the collision candidate time, the next
  crossing time and the collapse guard's last collision time as fit (the rest in ``E``,
  empty in 1D and 2D); ``I`` (N, 12) int32: collisions of the particle (and wall hits,
  removals, which invalidate candidates naming it), the candidate's partner and the
  partner's count when predicted, the flat cell index, the queue slot and bucket-list
  links, the collapse guard's count, flags + next crossing's direction, the cell
  coordinates.
* ``c`` Cells: ``head`` int32 first particle of each cell (singly linked lists through
  the ``F`` rows); ``unit_static``, ``unit_moving`` int32 and
  ``unit_vsum`` (side^DIM, DIM) float64 (the paper's hopping schedule only, on a box of
  whole unit squares, else empty): the hopping test's grid of unit squares, the number
  of particles at rest in each (kept up to date) and, during a test only, the number of
  moving particles and the sum of their velocities (zero between tests).
* ``g`` Geometry (constant): cell ``edges``, neighbour ``offsets`` (3^DIM, DIM), the
  ``layer`` offsets that become adjacent after a crossing, the 5^DIM ``offsets5``.
* ``q`` Queue (the event calendar, Paul 1993 / Smallenburg 2022): ``heap``/``key`` a
  4-ary min-heap of the events of the current bucket; ``bhead`` the heads of the
  bucket lists (the last one the overflow); ``cal`` = [bucket width, its inverse].
* ``l`` Lists: ``moving`` ids in the order they started moving, ``removed`` ids and
  their absolute ``removed_time`` (hopping only), ``u0`` each particle's radial speed
  v.r_hat at the start of its current free flight (momentum budget only), ``rank``
  (hopping only) each particle's place in ``moving``, -1 if it is not moving or was
  removed.
* ``prm`` float parameters, ``iprm`` int parameters (slots laid out by
  :mod:`sim.core.registry`: the core's and every effect's), ``clock`` = [internal time,
  offset] (absolute time = offset + internal), ``cnt`` counters (:data:`COUNTERS`),
  ``bud`` the momentum budget's accumulators (:data:`BUDGET`; empty unless compiled
  in), ``work``/``iwork`` scratch.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

Particles = namedtuple("Particles", ["F", "E", "I"])
Cells = namedtuple("Cells", ["head", "unit_static", "unit_moving", "unit_vsum"])
Geometry = namedtuple("Geometry", ["edges", "offsets", "layer", "offsets5"])
Queue = namedtuple("Queue", ["heap", "key", "bhead", "cal"])
Lists = namedtuple("Lists", ["moving", "removed", "removed_time", "u0", "rank"])
State = namedtuple("State", ["p", "c", "g", "q", "l", "prm", "iprm", "clock", "cnt",
                             "bud", "work", "iwork"])

# The radial-momentum budget's accumulators (generated constants B_<NAME>), compiled in
# with the momentum_budget feature: terms of P_r = sum over moving particles of v.r_hat
# (r_hat from the budget's centre, minimum image); each sum carries its Kahan
# compensation (_C). FRONT = the largest radius of any collision so far.
BUDGET = ("P0", "FLIGHT_CORE", "FLIGHT_CORE_C", "FLIGHT_SHELL", "FLIGHT_SHELL_C",
          "COLL_CORE", "COLL_CORE_C", "COLL_SHELL", "COLL_SHELL_C", "REMOVED",
          "REMOVED_C", "FRONT", "MIN_FLIGHT", "MIN_COLL")

GROUPS = ("p", "c", "g", "q", "l")

# Counters, in the order of the kernel's counter array (generated constants C_<NAME>).
# "status" holds the code of the last run; "collapse_particle" the particle that
# triggered the collapse guard; cal_* the calendar's bookkeeping.
COUNTERS = ("heap_size", "moving", "collisions", "events", "delta_rule", "invalid",
            "crossings", "walls", "status", "removed", "collapse_particle", "rebases",
            "hop_tests", "queued", "cal_cur", "cal_popped", "cal_advanced", "cal_rebuilds",
            "pair_checks")
# Public counter names (Engine.counter) and what they count.
PUBLIC_COUNTERS = {
    "collisions": "pair collisions",
    "events": "events processed (collisions, cell crossings, wall hits, stale candidates)",
    "delta_rule": "collisions made elastic because the approach speed was <= delta",
    "invalid": "stale collision candidates (the partner collided meanwhile)",
    "crossings": "cell crossings",
    "walls": "wall reflections",
    "moving": "particles that have moved (removed ones included)",
    "removed": "particles removed by hopping",
    "rebases": "clock re-basings",
    "hop_tests": "hopping tests",
    "scheduled": "particles with a scheduled event (in the event queue)",
    "calendar_rebuilds": "rebuilds of the event calendar (new bucket width)",
    "pair_checks": "pair-time computations (counted only with diagnostics=True)",
}
COUNTER_OF = {**{k: k for k in PUBLIC_COUNTERS}, "scheduled": "queued",
              "calendar_rebuilds": "cal_rebuilds"}
# Particle flag bits (generated constants FL_<NAME>).
FLAG_BITS = {"MOVING": 1, "REMOVED": 2, "TYPE_I": 4}
CLOCK_T, CLOCK_OFFSET = 0, 1

# Kernel status codes (generated constants ST_<NAME>).
STATUS = {"RUNNING": 0, "REACHED": 1, "BUDGET": 2, "IDLE": 3, "COLLAPSE": 4}


def layout(dim: int) -> dict:
    """Where each per-particle quantity lives (generated kernel constants).

    F (N, 8) float64, one cache line per particle: position, velocity, own time and the
    next particle of its cell - what a neighbour's scan reads - then as many of the
    collision candidate time, the next crossing time and the collapse guard's last
    collision time as fit; the rest go to E. I (N, 12) int32: the particle's collisions
    (and wall hits, removals, which invalidate candidates naming it), the candidate's
    partner and the partner's count when predicted, the cell, the queue slot and bucket
    links, the collapse guard's count, flags + crossing code, the cell coordinates.
    Cells are numbered in tiles of TILE^dim (a 3^dim neighbourhood touches few lines).
    """
    extra = ["COLL", "CROSS", "LAST"]
    free = 8 - (2 * dim + 2)
    out = {"F_WIDTH": 8, "T_COL": 2 * dim, "NEXT_COL": 2 * dim + 1}
    for k, name in enumerate(extra):
        if k < free:
            out[f"F_{name}"], out[f"E_{name}"] = 2 * dim + 2 + k, -1
        else:
            out[f"F_{name}"], out[f"E_{name}"] = -1, k - free
    out["E_WIDTH"] = max(0, len(extra) - free)
    ints = ["NCOLL", "PARTNER", "PCOUNT", "CELL", "SLOT", "BNEXT", "BPREV", "RAPID", "FC"]
    out.update({f"I_{name}": k for k, name in enumerate(ints)})
    out["I_CX"] = len(ints)                   # cell coordinates I_CX .. I_CX + dim - 1
    out["I_WIDTH"] = 12
    out["TILE"] = {1: 1, 2: 4, 3: 2}[dim]
    return out


def n_cells_total(nc: int, dim: int) -> int:
    """Length of the cell-head array for nc cells per side (whole tiles)."""
    tile = layout(dim)["TILE"]
    return (-(-nc // tile) * tile) ** dim


def cell_index(cellc: np.ndarray, nc: int) -> np.ndarray:
    """Flat tile-ordered index of integer cell coordinates (N, dim), as in the kernel."""
    dim = cellc.shape[1]
    tile = layout(dim)["TILE"]
    ntile = -(-nc // tile)
    tiles = np.zeros(len(cellc), np.int64)
    inner = np.zeros(len(cellc), np.int64)
    for k in range(dim - 1, -1, -1):
        tiles = tiles * ntile + cellc[:, k] // tile
        inner = inner * tile + cellc[:, k] % tile
    return tiles * tile ** dim + inner


def _aligned(shape, dtype, fill=0):
    """A C-contiguous array whose data start on a 64-byte boundary (a cache line)."""
    dtype = np.dtype(dtype)
    n = int(np.prod(shape))
    extra = 64 // dtype.itemsize
    buf = np.full(n + extra, fill, dtype=dtype)
    off = (-buf.ctypes.data % 64) // dtype.itemsize
    return buf[off: off + n].reshape(shape)


def hop_unit_side(box: float, walls: bool, scope: str | None) -> int:
    """Unit squares per side of the hopping test's grid, 0 for none. The paper's
    schedule (scope "system") tests every moving particle at once, which the grid makes
    O(1) a particle; it needs the periodic box to be whole unit squares (the squares are
    those of floor(x)). Otherwise (the per-particle schedule, or a box of fractional
    length) the test scans each particle's cells."""
    if scope != "system":
        return 0
    if walls:
        return int(np.ceil(box))
    return int(box) if float(box).is_integer() else 0


def allocate(pos, vel, n_cells, tables, prm, iprm, n_buckets, hopping,
             budget=False, unit_side=0) -> State:
    """A fresh state for positions `pos` and velocities `vel` (copied in)."""
    n, dim = pos.shape
    n_unit = unit_side ** dim if unit_side else 0
    lay = layout(dim)
    F = _aligned((n, lay["F_WIDTH"]), np.float64)
    F[:, :dim] = pos
    F[:, dim:2 * dim] = vel
    p = Particles(F=F, E=np.zeros((n if lay["E_WIDTH"] else 0, max(lay["E_WIDTH"], 1))),
                  I=_aligned((n, lay["I_WIDTH"]), np.int32))
    c = Cells(head=np.full(n_cells, -1, dtype=np.int32),
              unit_static=np.zeros(n_unit, np.int32), unit_moving=np.zeros(n_unit, np.int32),
              unit_vsum=np.zeros((n_unit, dim)))
    g = Geometry(*tables)
    q = Queue(heap=np.zeros(n, np.int32), key=np.zeros(n),
              bhead=np.full(n_buckets + 1, -1, np.int32), cal=np.ones(2))
    nh = n if hopping else 0
    lists = Lists(moving=np.zeros(n, np.int32), removed=np.zeros(nh, np.int32),
                  removed_time=np.zeros(nh), u0=np.zeros(n if budget else 0),
                  rank=np.full(nh, -1, np.int32))
    return State(p=p, c=c, g=g, q=q, l=lists, prm=prm, iprm=iprm,
                 clock=np.zeros(2), cnt=np.zeros(len(COUNTERS), dtype=np.int64),
                 bud=np.zeros(len(BUDGET) if budget else 0),
                 work=np.zeros(2 * dim), iwork=np.zeros(nh + dim, dtype=np.int64))


def state_bytes(n: int, n_cells: int, dim: int, hopping: bool = False,
                budget: bool = False, unit_side: int = 0) -> int:
    """Bytes that :func:`allocate` takes for n particles and n_cells cell heads (the
    per-particle rows, queue, lists, cell heads and the hopping grid of
    :func:`hop_unit_side`), without allocating."""
    lay = layout(dim)
    n_buckets = 1 << max(6, int(np.ceil(np.log2(max(n // 8, 1)))))
    per = 8 * lay["F_WIDTH"] + 8 * lay["E_WIDTH"] + 4 * lay["I_WIDTH"] + 4 + 12
    per += 24 if hopping else 0
    per += 8 if budget else 0
    cells = 4 * n_cells
    cells += (unit_side ** dim) * (8 + 8 * dim) if unit_side else 0
    return int(n * per + cells + 4 * (n_buckets + 1) + 16 + 8 * dim)


def named_arrays(state: State) -> dict:
    """Every array of the state by a dotted name ("p.F", "clock", ...)."""
    out = {}
    for gname in GROUPS:
        group = getattr(state, gname)
        for field in group._fields:
            out[f"{gname}.{field}"] = getattr(group, field)
    for name in ("prm", "iprm", "clock", "cnt", "bud"):
        out[name] = getattr(state, name)
    return out


def nbytes_per_particle(state: State) -> float:
    """Memory of the state that grows with the system (particle rows, queue, lists,
    cell and bucket heads; not the small constant tables), in bytes per particle."""
    n = state.p.F.shape[0]
    total = state.iwork.nbytes
    for gname in ("p", "c", "q", "l"):
        group = getattr(state, gname)
        for field in group._fields:
            total += getattr(group, field).nbytes
    return total / n


def spatial_order(pos: np.ndarray) -> np.ndarray:
    """Permutation that sorts centres along a Z-order (Morton) curve of unit cells.

    Particles close in space end up close in memory, which keeps the engine's random
    accesses in cache (docs/engine-benchmarks.md: random against Morton order)."""
    pos = np.asarray(pos, float).reshape(len(pos), -1)
    dim = pos.shape[1]
    cells = np.floor(pos).astype(np.int64) - np.floor(pos.min(axis=0)).astype(np.int64)
    bits = 64 // dim
    if cells.size and cells.max() >= (1 << bits):
        raise ValueError("box too large for the Morton order")
    code = np.zeros(len(pos), dtype=np.uint64)
    for b in range(bits):
        for k in range(dim):
            bit = (cells[:, k] >> b) & 1
            code |= bit.astype(np.uint64) << np.uint64(b * dim + k)
    return np.argsort(code, kind="stable")


class StateView:
    """Read-only view of an engine's state: what observables, tests and users read.

    Everything is in the caller's particle order (the order the positions were given
    in) and the caller's units: lengths in diameters, velocities in the engine's unit,
    times absolute in the engine's unit. Arrays are read-only, valid until the engine
    runs again; copy what you keep.
    """

    def __init__(self, engine):
        self._e = engine

    @property
    def n(self) -> int:
        return self._e.n

    @property
    def dim(self) -> int:
        return self._e.dim

    @property
    def box(self) -> float:
        return self._e.box

    @property
    def periodic(self) -> bool:
        return not self._e.walls

    @property
    def time(self) -> float:
        return self._e.time

    def positions(self, t=None, wrap=True) -> np.ndarray:
        """(N, DIM) centres at absolute time t (default: now); ``wrap=False`` keeps the
        unwrapped continuation of each particle's free flight since its last event."""
        x = self._e.positions(t, wrap=wrap)
        return _readonly(x.reshape(self.n, self.dim))

    @property
    def velocities(self) -> np.ndarray:
        return _readonly(self._e._caller(self._e._vel_internal()))

    @property
    def particle_collisions(self) -> np.ndarray:
        return _readonly(self._e.particle_collisions)

    @property
    def moving_ids(self) -> np.ndarray:
        """Ids of the particles that have moved, in the order they started moving."""
        return _readonly(self._e.moving_ids)

    @property
    def removed_ids(self) -> np.ndarray:
        return _readonly(self._e.removed_ids)

    def removed_state(self):
        """(positions, velocities) (N, DIM) of every particle at its own last event -
        for a removed particle: where it was and how it moved when it hopped out (a
        removed particle is never advanced again); caller's order."""
        e = self._e
        d = e.dim
        F = e._state.p.F
        return (_readonly(e._caller(F[:, :d].copy())),
                _readonly(e._caller(F[:, d:2 * d].copy())))

    @property
    def removed_times(self) -> np.ndarray:
        s = self._e._state
        return _readonly(s.l.removed_time[: s.cnt[COUNTERS.index("removed")]].copy())

    def flag(self, name: str) -> np.ndarray:
        """(N,) bool: particles with flag `name` set: "moving" (has moved), "removed"
        (hopped out of the plane), "type_I" (inelastic type of the ambient effect)."""
        key = name.upper()
        if key not in FLAG_BITS:
            raise ValueError(f"unknown flag {name!r}; choose from moving, removed, type_I")
        return _readonly(self._e._caller((self._e._flags_internal() & FLAG_BITS[key]) != 0))

    @property
    def live_moving_ids(self) -> np.ndarray:
        """Moving particles that are still in the plane (not removed)."""
        ids = self._e._state.l.moving[: self._e._state.cnt[COUNTERS.index("moving")]]
        ids = ids[(self._e._flags_internal()[ids] & FLAG_BITS["REMOVED"]) == 0]
        return _readonly(self._e._order[ids])

    def counter(self, name: str) -> int:
        return self._e.counter(name)

    def momentum_budget(self, t=None) -> dict:
        """The radial-momentum budget at time t (engine.momentum_budget)."""
        return self._e.momentum_budget(t)

    @property
    def counters(self) -> dict:
        return {k: self._e.counter(k) for k in PUBLIC_COUNTERS}


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v
