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

* ``p`` Particles: ``F`` (N, 8 or 16) float64 hot rows: centre at the particle's own
  time, velocity, that time, the next particle of the same cell (an integer stored as a
  float; -1 ends the list), the effects' hot columns (e.g. the radius), then as many of
  the collision candidate time, the next crossing time, the collapse guard's last
  collision time and the effects' other columns as fit (the rest in ``E``);
  ``I`` (N, 12) int32: collisions of the particle (and wall hits, removals, which
  invalidate candidates naming it), the candidate's partner and the partner's count when
  predicted, the flat cell index, the queue slot and bucket-list links, the collapse
  guard's count, flags + next crossing's direction, the cell coordinates.
* ``c`` Cells: ``head`` int32 first particle of each cell (singly linked lists through
  the ``F`` rows).
* ``g`` Geometry (constant): cell ``edges``, neighbour ``offsets`` (3^DIM, DIM), the
  ``layer`` offsets that become adjacent after a crossing, the 5^DIM ``offsets5``.
* ``q`` Queue (the event calendar, Paul 1993 / Smallenburg 2022): ``heap``/``key`` a
  4-ary min-heap of the events of the current bucket; ``bhead`` the heads of the
  bucket lists (the last one the overflow); ``cal`` = [bucket width, its inverse].
* ``l`` Lists: ``moving`` ids in the order they started moving, ``removed`` ids and
  their absolute ``removed_time`` (room for every particle only when an effect removes
  particles).
* ``x`` the effects' own arrays (:class:`sim.core.registry.StateArray`, in the kernel
  ``S.x[X_<EFFECT>_<NAME>]``; empty unless the effect is named).
* ``prm`` float parameters, ``iprm`` int parameters (slots laid out by
  :mod:`sim.core.registry`: the core's and every effect's), ``clock`` = [internal time,
  offset] (absolute time = offset + internal), ``cnt`` counters (:func:`counter_names`),
  ``work``/``iwork`` scratch.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from . import registry

Particles = namedtuple("Particles", ["F", "E", "I"])
Cells = namedtuple("Cells", ["head"])
Geometry = namedtuple("Geometry", ["edges", "offsets", "layer", "offsets5"])
Queue = namedtuple("Queue", ["heap", "key", "bhead", "cal"])
Lists = namedtuple("Lists", ["moving", "removed", "removed_time"])
State = namedtuple("State", ["p", "c", "g", "q", "l", "prm", "iprm", "clock", "cnt",
                             "x", "work", "iwork"])

GROUPS = ("p", "c", "g", "q", "l")

# The core's counters, in the order of the kernel's counter array (generated constants
# C_<NAME>); the effects' counters follow them (counter_names). "status" holds the code
# of the last run; "collapse_particle" the particle that triggered the collapse guard;
# cal_* the calendar's bookkeeping.
COUNTERS = ("heap_size", "moving", "collisions", "events", "delta_rule", "invalid",
            "crossings", "walls", "status", "removed", "collapse_particle", "rebases",
            "queued", "cal_cur", "cal_popped", "cal_advanced", "cal_rebuilds",
            "pair_checks")
# Public counter names (Engine.counter) and what they count; the effects' are added by
# public_counters().
PUBLIC_COUNTERS = {
    "collisions": "pair collisions",
    "events": "events processed (collisions, cell crossings, wall hits, stale candidates)",
    "delta_rule": "collisions made elastic because the approach speed was <= delta",
    "invalid": "stale collision candidates (the partner collided meanwhile)",
    "crossings": "cell crossings",
    "walls": "wall reflections",
    "moving": "particles that have moved (removed ones included)",
    "removed": "particles taken out of the system by an effect (hopping)",
    "rebases": "clock re-basings",
    "scheduled": "particles with a scheduled event (in the event queue)",
    "calendar_rebuilds": "rebuilds of the event calendar (new bucket width)",
    "pair_checks": "pair-time computations (counted only with diagnostics=True)",
}
COUNTER_OF = {"scheduled": "queued", "calendar_rebuilds": "cal_rebuilds"}
# The core's particle flag bits (generated constants FL_<NAME>); the effects' follow.
CORE_FLAG_BITS = {"MOVING": 1, "REMOVED": 2}
CLOCK_T, CLOCK_OFFSET = 0, 1

# Kernel status codes (generated constants ST_<NAME>); CHUNK: max_events were processed.
STATUS = {"RUNNING": 0, "REACHED": 1, "CHUNK": 2, "IDLE": 3, "COLLAPSE": 4}


def counter_names() -> tuple:
    """Every counter of the kernel's counter array: the core's, then the effects'."""
    return COUNTERS + tuple(name for name, _ in registry.effect_counters())


def public_counters() -> dict:
    """Public counter name -> what it counts (Engine.counter), the effects' included."""
    return {**PUBLIC_COUNTERS, **dict(registry.effect_counters())}


def flag_bits() -> dict:
    """Particle flag name -> bit: the core's, then each effect's."""
    out = dict(CORE_FLAG_BITS)
    for name in registry.effect_flag_bits():
        out[name] = 1 << len(out)
    return out


def layout(dim: int, columns=()) -> dict:
    """Where each per-particle quantity lives (generated kernel constants).

    F (N, 8) float64, one cache line per particle: position, velocity, own time and the
    next particle of its cell - what a neighbour's scan reads - then the effects' hot
    columns, then as many of the collision candidate time, the next crossing time and
    the collapse guard's last collision time as fit, then the effects' other columns;
    the rest go to E. When the hot columns do not fit beside the core's (3D with sizes)
    F is two lines wide (16). `columns`: (name, width, hot) of the named effects'
    columns (:func:`sim.core.registry.active_columns`); each one's block sits whole in F
    or in E (constants F_<NAME> / E_<NAME>, -1 / 0 when absent).

    I (N, 12) int32: the particle's collisions (and wall hits, removals, which
    invalidate candidates naming it), the candidate's partner and the partner's count
    when predicted, the cell, the queue slot and bucket links, the collapse guard's
    count, flags + crossing code, the cell coordinates. Cells are numbered in tiles of
    TILE^dim (a 3^dim neighbourhood touches few lines).
    """
    base = 2 * dim + 2
    hot = [(n, w) for n, w, h in columns if h]
    cold = [(n, w) for n, w, h in columns if not h]
    width = 8 if base + sum(w for _, w in hot) <= 8 else 16
    out = {"F_WIDTH": width, "T_COL": 2 * dim, "NEXT_COL": 2 * dim + 1}
    f_next, e_next = base, 0
    for name, w in hot + [("COLL", 1), ("CROSS", 1), ("LAST", 1)] + cold:
        if f_next + w <= width:
            out[f"F_{name}"], out[f"E_{name}"] = f_next, -1
            f_next += w
        else:
            out[f"F_{name}"], out[f"E_{name}"] = -1, e_next
            e_next += w
    out["E_WIDTH"] = e_next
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


HUGE_PAGE = 2 ** 21          # bytes of a transparent huge page (x86-64, arm64 with 4K pages)
_MADV_HUGEPAGE = 14          # Linux's madvise advice


def _aligned(shape, dtype, fill=0):
    """A C-contiguous array filled with `fill` whose data start on a 64-byte boundary (a
    cache line); one of at least HUGE_PAGE bytes starts on a huge-page boundary and is
    offered to the kernel for transparent huge pages before its first touch
    (:func:`_advise_huge_pages`): events touch rows anywhere in the state, and with
    4 KiB pages most of those touches also miss the TLB (docs/engine-benchmarks.md,
    issue 28). A hint: where the system has no huge pages the array is the same."""
    dtype = np.dtype(dtype)
    n = int(np.prod(shape))
    nbytes = n * dtype.itemsize
    align = HUGE_PAGE if nbytes >= HUGE_PAGE else 64
    span = -(-nbytes // align) * align          # whole pages, so the last one can be huge
    raw = np.empty(span + align, dtype=np.uint8)
    off = -raw.ctypes.data % align
    if align == HUGE_PAGE:
        _advise_huge_pages(raw.ctypes.data + off, span)
    out = raw[off: off + nbytes].view(dtype).reshape(shape)
    out[...] = fill
    return out


def _advise_huge_pages(address: int, length: int) -> bool:
    """madvise(MADV_HUGEPAGE) on [address, address + length) (Linux); True if the kernel
    took the advice. Elsewhere, or when transparent huge pages are off, nothing."""
    global _LIBC
    if _LIBC is None:
        import ctypes
        import sys
        if not sys.platform.startswith("linux"):
            _LIBC = False
        else:
            try:
                _LIBC = ctypes.CDLL(None, use_errno=True)
                _LIBC.madvise.argtypes = (ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int)
                _LIBC.madvise.restype = ctypes.c_int
            except (OSError, AttributeError):
                _LIBC = False
    if not _LIBC:
        return False
    return _LIBC.madvise(address, length, _MADV_HUGEPAGE) == 0


_LIBC = None


def effect_arrays(ctxs: dict) -> list:
    """The arrays of the kernel's tuple S.x, allocated: each registered effect's
    StateArrays at their shape when the effect is named (`ctxs`: effect name -> the
    ctx of StateArray.shape), empty otherwise."""
    out = []
    for name, arr in registry.state_arrays():
        ctx = ctxs.get(name)
        shape = arr.shape(ctx) if ctx is not None else arr.empty_shape(_EMPTY_CTX)
        out.append(np.full(shape, arr.fill, dtype=arr.dtype))
    return out


_EMPTY_CTX = {"n": 0, "dim": 1, "box": 1.0, "walls": False, "params": {}}


def allocate(pos, vel, n_cells, tables, prm, iprm, n_buckets, removes=False,
             x_arrays=(), columns=()) -> State:
    """A fresh state for positions `pos` and velocities `vel` (copied in); `removes`:
    an effect may take particles out (the removed lists get room for every particle);
    `x_arrays` from :func:`effect_arrays`; `columns` as in :func:`layout`."""
    n, dim = pos.shape
    lay = layout(dim, columns)
    F = _aligned((n, lay["F_WIDTH"]), np.float64)
    F[:, :dim] = pos
    F[:, dim:2 * dim] = vel
    # every array an event may touch anywhere is on huge pages when it is big enough
    p = Particles(F=F, E=_aligned((n if lay["E_WIDTH"] else 0, max(lay["E_WIDTH"], 1)),
                                  np.float64),
                  I=_aligned((n, lay["I_WIDTH"]), np.int32))
    c = Cells(head=_aligned((n_cells,), np.int32, -1))
    g = Geometry(*tables)
    q = Queue(heap=_aligned((n,), np.int32), key=_aligned((n,), np.float64),
              bhead=_aligned((n_buckets + 1,), np.int32, -1), cal=np.ones(2))
    nr = n if removes else 0
    lists = Lists(moving=_aligned((n,), np.int32), removed=np.zeros(nr, np.int32),
                  removed_time=np.zeros(nr))
    return State(p=p, c=c, g=g, q=q, l=lists, prm=prm, iprm=iprm,
                 clock=np.zeros(2), cnt=np.zeros(len(counter_names()), dtype=np.int64),
                 x=tuple(x_arrays), work=np.zeros(2 * dim), iwork=np.zeros(dim, np.int64))


def state_bytes(n: int, n_cells: int, dim: int, removes: bool = False, ctxs=None,
                columns=()) -> int:
    """Bytes that :func:`allocate` takes for n particles and n_cells cell heads (the
    per-particle rows, queue, lists, cell heads and the named effects' arrays, `ctxs`
    as in :func:`effect_arrays`), without allocating."""
    lay = layout(dim, columns)
    n_buckets = 1 << max(6, int(np.ceil(np.log2(max(n // 8, 1)))))
    per = 8 * lay["F_WIDTH"] + 8 * lay["E_WIDTH"] + 4 * lay["I_WIDTH"] + 4 + 12
    per += 12 if removes else 0
    cells = 4 * n_cells
    extra = 0
    for name, arr in registry.state_arrays():
        if ctxs and name in ctxs:
            extra += int(np.prod(arr.shape(ctxs[name]))) * np.dtype(arr.dtype).itemsize
    return int(n * per + cells + extra + 4 * (n_buckets + 1) + 16 + 8 * dim)


def named_arrays(state: State) -> dict:
    """Every array of the state by a dotted name ("p.F", "clock", "x.hopping.rank",
    ...)."""
    out = {}
    for gname in GROUPS:
        group = getattr(state, gname)
        for field in group._fields:
            out[f"{gname}.{field}"] = getattr(group, field)
    for name in ("prm", "iprm", "clock", "cnt"):
        out[name] = getattr(state, name)
    for (effect, arr), a in zip(registry.state_arrays(), state.x):
        out[f"x.{effect}.{arr.name}"] = a
    return out


def nbytes_per_particle(state: State) -> float:
    """Memory of the state that grows with the system (particle rows, queue, lists,
    cell and bucket heads; not the small constant tables), in bytes per particle."""
    n = state.p.F.shape[0]
    total = state.iwork.nbytes + sum(a.nbytes for a in state.x)
    for gname in ("p", "c", "q", "l"):
        group = getattr(state, gname)
        for field in group._fields:
            total += getattr(group, field).nbytes
    return total / n


def spatial_order(pos: np.ndarray) -> np.ndarray:
    """Permutation that sorts centres (N, DIM), in diameters, along a Z-order (Morton)
    curve of unit cells.

    For the caller's own arrays (a packing's rows, benchmarks' inputs): neighbours in
    space become neighbours in the caller's memory. The engine does not need it - it
    sorts the particles into its own tile order of the cells whatever order they come
    in (:class:`sim.core.engine.Engine`)."""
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
    def diameters(self) -> np.ndarray:
        """(N,) diameters (1 without the sizes effect)."""
        return _readonly(self._e.diameters)

    @property
    def masses(self) -> np.ndarray:
        """(N,) masses in units of the mass of a particle of diameter 1 (1 without the
        sizes effect)."""
        return _readonly(self._e.masses)

    @property
    def angular_velocities(self):
        """(N, 1) in 2D, (N, 3) in 3D: angular velocities (radians per engine time unit)
        of the spin effect, or None without it."""
        return None if not self._e.has_column("OMEGA") else \
            _readonly(self._e.column("OMEGA"))

    @property
    def moments_of_inertia(self):
        """(N,) moments of inertia I = q m a^2 (a the radius; the spin effect's readout),
        or None when no effect gives the particles spin."""
        name = "moments_of_inertia"
        return _readonly(self._e.readout(name)) if self._e.has_readout(name) else None

    def column(self, name: str) -> np.ndarray:
        """An effect's per-particle column (Engine.column)."""
        return _readonly(self._e.column(name))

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
        bits = flag_bits()
        if key not in bits:
            raise ValueError(f"unknown flag {name!r}; choose from "
                             f"{', '.join(k.lower() for k in bits)}")
        return _readonly(self._e._caller((self._e._flags_internal() & bits[key]) != 0))

    @property
    def live_moving_ids(self) -> np.ndarray:
        """Moving particles that are still in the plane (not removed)."""
        ids = self._e._state.l.moving[: self._e._state.cnt[COUNTERS.index("moving")]]
        ids = ids[(self._e._flags_internal()[ids] & CORE_FLAG_BITS["REMOVED"]) == 0]
        return _readonly(self._e._order[ids])

    def counter(self, name: str) -> int:
        return self._e.counter(name)

    def readout(self, name: str, *args):
        """An effect's read-back of the state (Engine.readout), e.g.
        ``readout("momentum_budget", t)``."""
        return self._e.readout(name, *args)

    def has_readout(self, name: str) -> bool:
        """Whether one of the engine's effects provides readout `name`."""
        return self._e.has_readout(name)

    @property
    def counters(self) -> dict:
        return {k: self._e.counter(k) for k in public_counters()}


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v
