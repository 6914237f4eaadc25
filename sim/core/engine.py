"""The event-driven engine: a thin Python shell around the compiled kernel.

Conventions (all engine-level quantities):

* lengths in particle diameters (diameter = 1), masses in particle masses (mass = 1);
* time in the unit of the velocities you give (the *simulation's own unit*); the scenes
  convert to the paper's unit t_c = 1 / (v0 n^(1/d)) before calling the engine;
* positions of particle centres, periodic box [0, box)^d unless ``walls=True``, in which
  case centres live in [0.5, box - 0.5] and reflect elastically there.

The engine validates and converts input, owns the state (:mod:`sim.core.state`), runs
the kernel in chunks (so progress can be shown and Ctrl-C is safe between chunks) and
never changes the trajectory by being asked where particles are. Everything outside the
engine reads the state through :attr:`Engine.view` (a read-only
:class:`~sim.core.state.StateView`).
"""
from __future__ import annotations

import itertools
import math
import threading
import time

import numpy as np

from shockbase import checks
from shockbase.errors import InputError, ShockError

from . import registry
from .build import KernelConfig, compile_entry_points, load_kernels
from .state import (CORE_FLAG_BITS, COUNTER_OF, STATUS, StateView, allocate, cell_index,
                    counter_names, effect_arrays, flag_bits, layout, n_cells_total,
                    named_arrays, nbytes_per_particle, public_counters)

MAX_CELLS = 50_000_000        # cells of the cell list the engine accepts (memory)


class RunStoppedError(ShockError, RuntimeError):
    """A run cannot go on; everything computed before the stop is valid. ``status`` names
    the reason in a result's metadata; the runner attaches the samples taken before the
    stop as ``exc.result``."""

    status = "stopped"


class InelasticCollapseError(RunStoppedError):
    """The collapse guard fired: a particle took part in too many consecutive collisions
    that closed (almost) no gap - infinitely many collisions in a finite time, or lasting
    contacts, which event-driven dynamics cannot go past. The message names the cause
    for the parameters at hand (delta = 0, restitution = 0 in 2D/3D, a jammed packing)
    and the remedy."""

    status = "collapsed"


class EventLimitError(RunStoppedError):
    """Reaching the requested time would take more events than ``event_limit`` (or the
    clock stopped moving: infinitely many). Raised between compiled chunks, after at most
    a few chunks of work, with the estimate: ``projected_events``, ``t_stop``,
    ``t_reached`` (engine time unit), ``events`` (so far) and ``events_per_second``."""

    status = "refused"

    def __init__(self, message, *, projected_events, t_stop, t_reached, events,
                 events_per_second):
        super().__init__(message)
        self.projected_events = projected_events
        self.t_stop = t_stop
        self.t_reached = t_reached
        self.events = events
        self.events_per_second = events_per_second


MAX_SPEED = 1e100        # |velocity component| the engine accepts (v^2 must not overflow)
EVENT_LIMIT = 1e12       # events one run_until call may take by default (days of work)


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
    effects : mapping, optional
        Effect name -> its engine-level parameters, e.g. ``{"hopping": {"kappa": 0.2}}``,
        ``{"restitution_law": {"chi": 0.2}}``, ``{"ambient": {"types": types}}`` (types:
        (N,) 0 = E, 1 = I). The effects and their parameters: ``sim.effects``.
    rebase_interval : float
        The internal clock is shifted back by an integer whenever it passes this value.
    collapse_count : int
        Consecutive near-zero-gap collisions of one particle that count as collapse.
    collapse_gap : float
        A collision closes "no gap" when (time since the particle's last collision) *
        (approach speed) is below this (diameters).
    diagnostics : bool
        Also count pair checks (``counter("pair_checks")``); a separate, slightly slower
        kernel, for benchmarks.
    lookahead : bool
        Run on two cores: a second thread walks the event calendar ahead of the run and
        reads the rows the coming events will read, so that they are in the shared cache
        when the run gets there. It writes nothing in the state, so the trajectory is
        the same bit for bit. It pays only where the events are spread over a state much
        larger than the cache (a gas of millions of particles); a blast's events are in
        its shell, whose rows are in cache, and run slower with it, as does any state
        that fits (docs/engine-benchmarks.md, "one run on two cores"). Also settable
        later (``engine.lookahead = True``); ``engine.lookahead_walked`` counts the
        calendar buckets the thread has walked.

    Particles are stored internally in the engine's own order - by cell, the cells
    numbered in the kernel's small tiles (``sim.core.state.cell_index``), ties within a
    cell broken by position - whatever order they come in, so the caller's order
    changes neither the kernel's work nor the trajectory; every input and output is in
    the caller's order.
    """

    def __init__(self, positions, velocities, box, *, restitution=1.0, delta=0.0,
                 walls=False, cell_size=1.0, effects=None, rebase_interval=1024.0,
                 collapse_count=100_000, collapse_gap=1e-12, diagnostics=False,
                 lookahead=False):
        walls = checks.boolean(walls, "walls")
        box = checks.real(box, "box", lo=0.0, lo_open=True)
        pos, vel = _as_arrays(positions, velocities)
        self.squeeze = np.asarray(positions).ndim == 1
        r = checks.real(restitution, "restitution", lo=0.0, hi=1.0)
        delta = checks.real(delta, "delta", lo=0.0)
        cell_size = checks.real(cell_size, "cell_size", lo=1.0)
        rebase_interval = checks.real(rebase_interval, "rebase_interval", lo=1.0)
        collapse_count = checks.integer(collapse_count, "collapse_count", lo=1)
        collapse_gap = checks.real(collapse_gap, "collapse_gap", lo=0.0)
        n, dim = pos.shape
        core = {"restitution": r, "delta": delta, "dim": dim, "box": box, "n": n,
                "walls": walls}
        if effects is not None and not hasattr(effects, "items"):
            raise InputError(f"effects must be a mapping of effect name -> parameters, "
                             f"got {effects!r}")
        self.effects = registry.resolve(effects, level="engine", dim=dim, core=core)
        # the effects' per-particle columns, (n, width) each in the caller's order
        columns = {}
        for name in self.effects:
            for col in registry.EFFECTS[name].columns:
                vals = np.asarray(col.fill({**dict(self.effects[name]),
                                            **dict((effects or {})[name] or {})}, n, dim),
                                  dtype=np.float64).reshape(n, col.width_for(dim))
                columns[col.name] = vals
        radii = columns["RADIUS"][:, 0] if "RADIUS" in columns else None
        pos, vel = _validate_configuration(pos, vel, box, walls, radii)
        self.walls = walls
        self.config = KernelConfig.for_effects(dim, walls, self.effects,
                                               checks.boolean(diagnostics, "diagnostics"))
        self._k = load_kernels(self.config)
        reach = max([registry.EFFECTS[e].cells_reach for e in self.effects] + [1])
        # cells at least one largest diameter wide; strictly more, so round-off never
        # hides a neighbour
        widest = 1.0 if radii is None else max(1.0, 2.0 * float(radii.max()))
        cell = max(cell_size, widest)
        nc = int(box // (cell * (1.0 + 1e-9)))
        need = 2 * reach + 1
        if nc < need and not walls:
            raise InputError(
                f"box must hold at least {need} cells of side >= {cell:g} "
                f"(box >= {need * cell * (1 + 1e-9):.6g}), got box={box}"
                + ("" if cell == cell_size else " (cells are as wide as the largest "
                   "particle)"))
        nc = max(nc, 1)
        if n_cells_total(nc, dim) > MAX_CELLS:
            raise InputError(f"{nc}^{dim} cells is too many (at most {MAX_CELLS:.3g}); "
                             "raise cell_size")
        self.box = box
        self.nc = nc
        edges = np.arange(nc + 1, dtype=np.float64) * (box / nc)
        edges[-1] = box
        offs = np.array(list(itertools.product((-1, 0, 1), repeat=dim)), dtype=np.int64)
        layer = np.empty((2 * dim, 3 ** (dim - 1), dim), dtype=np.int64)
        for kk in range(dim):
            for bit, step in ((0, -1), (1, 1)):
                layer[2 * kk + bit] = offs[offs[:, kk] == step]
        layer = np.ascontiguousarray(layer.reshape(-1, dim))
        offsets5 = np.array(list(itertools.product(range(-2, 3), repeat=dim)),
                            dtype=np.int64)
        k = self._k
        prm = np.zeros(k.NP)
        iprm = np.zeros(k.NQ, dtype=np.int64)
        prm[k.P_BOX] = box
        prm[k.P_R] = r
        prm[k.P_DELTA] = delta
        prm[k.P_REBASE] = rebase_interval
        prm[k.P_COLLAPSE_GAP] = collapse_gap
        iprm[k.Q_NC] = nc
        iprm[k.Q_COLLAPSE_COUNT] = collapse_count
        fv, iv = registry.slot_values(self.effects, core)
        for name, v in fv.items():
            prm[getattr(k, f"P_{name}")] = v
        for name, v in iv.items():
            iprm[getattr(k, f"Q_{name}")] = v
        # internal order: the kernel's tile order of the cells (neighbours in space are
        # neighbours in memory); _order[m] = the caller's index of internal particle m
        # (ties within a cell broken by position, so the internal state - and the
        # trajectory - does not depend on the order the caller gave)
        cellc = np.clip(np.floor(pos / box * nc).astype(np.int64), 0, nc - 1)
        keys = [pos[:, k] for k in range(dim - 1, -1, -1)] + [cell_index(cellc, nc)]
        self._order = np.lexsort(keys).astype(np.int64)
        self._rank = np.empty(n, dtype=np.int64)
        self._rank[self._order] = np.arange(n)
        n_buckets = 1 << max(6, int(np.ceil(np.log2(max(n // 8, 1)))))
        self._dim = dim
        self._lay = layout(dim, self.config.columns)
        self._C = {name: i for i, name in enumerate(counter_names())}
        ctxs = {e: {"n": n, "dim": dim, "box": box, "walls": walls,
                    "params": dict(self.effects[e])} for e in self.effects}
        self._state = allocate(pos[self._order], vel[self._order], n_cells_total(nc, dim),
                               (edges, offs, layer, offsets5), prm, iprm, n_buckets,
                               removes=any(registry.EFFECTS[e].removes for e in self.effects),
                               x_arrays=effect_arrays(ctxs), columns=self.config.columns)
        for name, vals in columns.items():
            self._set_column(name, vals[self._order])
        self._apply_per_particle(effects or {}, n)
        self.collapsed = False
        self.time = 0.0
        self.lookahead = lookahead
        self._lookahead_compiled = False
        self.lookahead_walked = 0       # calendar buckets the lookahead thread walked
        s = self._state
        # every function Python calls, typed from this state, so that a first
        # compilation happens here, announced and once across processes (build)
        compile_entry_points(self.config, k, (
            (k.setup, (s,)), (k.run, (s, 0.0, 1)),
            (k.positions_at, (s.p.F, s.prm, s.clock, box, 0.0, True)),
            (k.velocities_at, (s.p.F, s.prm, s.clock, 0.0))))
        k.setup(s)

    def _apply_per_particle(self, effects, n):
        """Per-particle effect parameters (e.g. ambient.types): an (N,) array whose
        non-zero entries set the parameter's particle flag."""
        for name in self.effects:
            for p in registry.EFFECTS[name].params:
                if p.kind != "per_particle" or p.level == "scene" or p.flag_bit is None:
                    continue
                a = np.asarray(effects[name][p.name])
                if a.shape != (n,):
                    raise InputError(f"effects.{name}.{p.name} must have shape ({n},), got "
                                     f"{a.shape}")
                self._state.p.I[a[self._order] != 0, self._lay["I_FC"]] |= \
                    flag_bits()[p.flag_bit]

    def _column_at(self, name):
        """(array, first column) of an effect's column block (F or E rows)."""
        f, e = self._lay.get(f"F_{name}", -1), self._lay.get(f"E_{name}", -1)
        if f is not None and f >= 0:
            return self._state.p.F, f
        if e is not None and e >= 0:
            return self._state.p.E, e
        raise InputError(f"this engine has no column {name!r} (its effect is not named); "
                         f"columns: {', '.join(c for c, _, _ in self.config.columns) or 'none'}")

    def _set_column(self, name, internal):
        arr, c = self._column_at(name)
        arr[:, c:c + internal.shape[1]] = internal

    def column(self, name: str) -> np.ndarray:
        """An effect's per-particle column now, (N, width) in the caller's order (a
        copy): "RADIUS" (diameters) and "INV_MASS" (1 / mass) of the sizes effect,
        "OMEGA" (angular velocity, radians per engine time unit) of spin."""
        width = {c: w for c, w, _ in self.config.columns}
        arr, c = self._column_at(name)
        return self._caller(arr[:, c:c + width[name]].copy())

    def has_column(self, name: str) -> bool:
        return any(c == name for c, _, _ in self.config.columns)

    @property
    def diameters(self) -> np.ndarray:
        """(N,) diameters (1 without the sizes effect), caller's order."""
        if self.has_column("RADIUS"):
            return 2.0 * self.column("RADIUS")[:, 0]
        return np.ones(self.n)

    @property
    def masses(self) -> np.ndarray:
        """(N,) masses (unit: a particle of diameter 1; 1 without sizes), caller's
        order."""
        if self.has_column("INV_MASS"):
            return 1.0 / self.column("INV_MASS")[:, 0]
        return np.ones(self.n)

    def has_readout(self, name: str) -> bool:
        return any(name in registry.EFFECTS[e].readout for e in self.effects)

    @property
    def lookahead(self) -> bool:
        """Whether runs use the lookahead thread (a second core; see the class doc)."""
        return self._lookahead

    @lookahead.setter
    def lookahead(self, on) -> None:
        self._lookahead = checks.boolean(on, "lookahead")

    # ---- running -------------------------------------------------------------------
    def step(self, t_stop: float, max_events: int) -> int:
        """Process at most `max_events` events up to absolute time `t_stop` (engine time
        unit). Returns the kernel status code; raises InelasticCollapseError on collapse."""
        if self.collapsed:
            raise InelasticCollapseError("this engine stopped at an inelastic collapse; it "
                                         "cannot be run further")
        if not (t_stop >= self.time):
            raise InputError(f"t_stop must be >= the current time {self.time}, got {t_stop}")
        if max_events < 1:
            raise InputError(f"max_events must be >= 1, got {max_events}")
        if self.lookahead:
            status = self._run_with_lookahead(float(t_stop), int(max_events))
        else:
            status = int(self._k.run(self._state, float(t_stop), int(max_events)))
        if status == STATUS["COLLAPSE"]:
            self.collapsed = True
            s = self._state
            self.time = s.clock[1] + s.clock[0]
            r, delta = s.prm[self._k.P_R], s.prm[self._k.P_DELTA]
            raise InelasticCollapseError(
                f"inelastic collapse at t = {self.time:.17g}: particle "
                f"{self._order[s.cnt[self._C['collapse_particle']]]} took part in more than "
                f"{s.iprm[self._k.Q_COLLAPSE_COUNT]} consecutive collisions that closed no "
                f"gap (r = {r:g}, delta = {delta:g}); event-driven dynamics cannot go past "
                f"this point. {self._collapse_cause(r, delta)}.")
        if status in (STATUS["REACHED"], STATUS["IDLE"]):
            self.time = float(t_stop)
        return status

    def _run_with_lookahead(self, t_stop: float, max_events: int) -> int:
        """One call of the kernel's run with its lookahead thread beside it (both
        release the GIL); the thread is stopped and joined however the run ends."""
        k, s = self._k, self._state
        if not self._lookahead_compiled:
            k.lookahead(s, np.ones(4, dtype=np.int64))     # compiles (or loads); returns
            self._lookahead_compiled = True
        ctl = np.zeros(4, dtype=np.int64)
        helper = threading.Thread(target=k.lookahead, args=(s, ctl), daemon=True,
                                  name="shock-lookahead")
        helper.start()
        try:
            return int(k.run(s, t_stop, max_events))
        finally:
            ctl[0] = 1
            helper.join()
            self.lookahead_walked += int(ctl[1])

    def _collapse_cause(self, r: float, delta: float) -> str:
        """The cause of a collapse (or of events that take no time) for these parameters,
        and its remedy (one sentence)."""
        n, d, box = self.n, self.dim, self.box
        room = (box - 1.0 if self.walls else box) - n   # free length of a 1D system
        if d == 1 and room <= 1e-9 * box:
            where = "the box between the walls" if self.walls else "the ring"
            return (f"Cause: the {n} rods fill {where} (length {box:g}, no free length), "
                    "so a push travels through them at zero gap for ever; use fewer rods "
                    "or a longer box")
        if r == 1.0:
            return ("Cause: every collision is elastic, so this is no dissipation but "
                    "particles held in lasting contact (a packing with no room to move); "
                    "lower the packing fraction or check the initial positions")
        if r == 0.0 and d >= 2:
            return ("Cause: restitution = 0 leaves each colliding pair touching with no "
                    "normal relative speed; in 2D and 3D such pairs build clusters in "
                    "lasting contact, which event-driven dynamics resolves only as endless "
                    "zero-gap collisions at round-off speeds, below any delta (the collapse "
                    "time does not depend on delta); use restitution > 0 (1e-3 runs; the "
                    "paper uses 0.1)")
        if r == 0.0:
            return ("Cause: restitution = 0 in 1D is the sticky limit, which clusters "
                    "resolve only as endless zero-gap collisions here; run it exactly with "
                    "sim.core.sticky1d.StickyEngine (a scene: dim = 1, restitution = 0, "
                    "delta = 0)")
        if delta == 0.0:
            return ("Cause: with delta = 0 every collision is inelastic, and a group of "
                    "particles can collide infinitely often in a finite time; use delta > 0 "
                    "(collisions slower than delta are elastic; the paper uses 1e-4)")
        return (f"Cause: delta = {delta:g} did not stop the cascade; raise delta "
                "(collisions slower than delta are elastic) or the restitution")

    def run_until(self, t_stop: float, chunk_events: int = 1 << 20, callback=None,
                  event_limit: float = EVENT_LIMIT):
        """Advance to absolute time `t_stop` (engine time unit).

        `callback(engine)` is called between compiled chunks of `chunk_events` events
        (for progress; never inside a kernel); ``engine.last_event_time`` is the time
        reached so far.

        event_limit : the most events this call may take. After each chunk the events
            still needed are projected from the count so far (a power law of time
            through the chunks' (time, events) record); a projection beyond the limit,
            or a full chunk that does not move the clock, raises
            :class:`EventLimitError` with the estimate - at once, not after days. Pass
            ``math.inf`` to run regardless.
        """
        t_stop = float(t_stop)
        if not math.isfinite(t_stop):
            raise InputError(f"t_stop must be finite, got {t_stop}")
        if chunk_events < 1:
            raise InputError(f"chunk_events must be >= 1, got {chunk_events}")
        if not event_limit > 0:
            raise InputError(f"event_limit must be > 0, got {event_limit}")
        events0 = self.counter("events")
        record = [(self.last_event_time, events0)]
        wall0 = time.perf_counter()
        while True:
            status = self.step(t_stop, chunk_events)
            if status != STATUS["CHUNK"]:
                return status
            record.append((self.last_event_time, self.counter("events")))
            self._check_cost(record, t_stop, events0, event_limit,
                             time.perf_counter() - wall0)
            if callback is not None:
                callback(self)

    def _check_cost(self, record, t_stop, events0, event_limit, wall):
        """Raise EventLimitError when reaching t_stop would exceed event_limit events."""
        t, ev = record[-1]
        done = ev - events0
        speed = done / wall if wall > 0 else math.inf
        if t <= record[-2][0]:
            projected = math.inf
            s = self._state
            why = (f"a whole chunk of {ev - record[-2][1]} events left the clock at "
                   f"t = {t:.17g}: events that take no time, so t_stop is never reached. "
                   f"{self._collapse_cause(s.prm[self._k.P_R], s.prm[self._k.P_DELTA])}")
        else:
            projected = done + project_events(record, t_stop)
            why = (f"{done} events took the clock from t = {record[0][0]:.6g} to "
                   f"{t:.6g}; at that pace about {projected:.2g} events reach "
                   f"t = {t_stop:.6g}, {duration_text(projected / speed)} at the measured "
                   f"{speed:.2g} events/s")
        if projected <= event_limit and done <= event_limit:
            return
        limit = ("" if math.isinf(projected) else f"; the limit is event_limit = "
                 f"{event_limit:.3g} events (shorten the run, or raise event_limit)")
        raise EventLimitError(
            f"run refused at t = {t:.6g}: {why}{limit}",
            projected_events=projected, t_stop=t_stop, t_reached=t, events=done,
            events_per_second=speed)

    # ---- reading the state (never changes the trajectory) --------------------------
    @property
    def view(self) -> StateView:
        """Read-only view of the state (positions at a time, velocities, ids, flags,
        counters): what observables and tests read."""
        return StateView(self)

    @property
    def n(self) -> int:
        return self._state.p.F.shape[0]

    @property
    def dim(self) -> int:
        return self._dim

    def _flags_internal(self) -> np.ndarray:
        return self._state.p.I[:, self._lay["I_FC"]] & 255

    def _caller(self, internal: np.ndarray) -> np.ndarray:
        """A per-particle array in the engine's order, in the caller's order."""
        return internal[self._rank]

    def _vel_internal(self) -> np.ndarray:
        """Velocities at the current time (a substrate slows particles between their
        events, so the rows' velocities, at each particle's own time, are not them)."""
        s = self._state
        return self._k.velocities_at(s.p.F, s.prm, s.clock, self.time)

    def positions(self, t: float | None = None, wrap: bool = True) -> np.ndarray:
        """Centre positions at absolute time t (default: the current time), in the
        caller's order."""
        t = self.time if t is None else float(t)
        s = self._state
        out = self._k.positions_at(s.p.F, s.prm, s.clock, self.box, t,
                                   bool(wrap and not self.walls))[self._rank]
        return out[:, 0] if self.squeeze else out

    @property
    def velocities(self) -> np.ndarray:
        v = self._caller(self._vel_internal())
        return v[:, 0] if self.squeeze else v

    def counter(self, name: str) -> int:
        """A kernel counter: one of sim.core.state.public_counters() ('collisions',
        'events', 'delta_rule', 'invalid', 'crossings', 'walls', 'moving', 'removed',
        'rebases', and the effects' own, e.g. hopping's 'hop_tests')."""
        known = public_counters()
        if name not in known:
            raise InputError(f"unknown counter {name!r}; choose from "
                             f"{', '.join(sorted(known))}")
        return int(self._state.cnt[self._C[COUNTER_OF.get(name, name)]])

    @property
    def last_event_time(self) -> float:
        """Absolute time of the last event processed (engine time unit)."""
        s = self._state
        return float(s.clock[1] + s.clock[0])

    @property
    def collisions(self) -> int:
        return self.counter("collisions")

    @property
    def moving_ids(self) -> np.ndarray:
        """Indices (the caller's) of particles that have moved, in the order they
        started moving."""
        s = self._state
        return self._order[s.l.moving[: s.cnt[self._C["moving"]]]]

    @property
    def removed_ids(self) -> np.ndarray:
        s = self._state
        return self._order[s.l.removed[: s.cnt[self._C["removed"]]]]

    @property
    def particle_collisions(self) -> np.ndarray:
        """Collisions (and wall reflections, removals) of each particle."""
        return self._caller(self._state.p.I[:, self._lay["I_NCOLL"]].astype(np.int64))

    def readout(self, name: str, *args):
        """An effect's read-back of the state by its name (e.g. ``readout(
        "momentum_budget", t)``, the radial-momentum budget at absolute time t): the
        function its registry entry declares, called with this engine."""
        for eff in self.effects:
            fn = registry.EFFECTS[eff].readout.get(name)
            if fn is not None:
                return fn(self, *args)
        owners = [e.name for e in registry.EFFECTS.values() if name in e.readout]
        if owners:
            raise InputError(f"this engine was built without effect {owners[0]!r}, whose "
                             f"readout {name!r} was asked for")
        raise InputError(f"unknown readout {name!r}; known: " + ", ".join(sorted(
            r for e in registry.EFFECTS.values() for r in e.readout)))

    def effect_array(self, effect: str, name: str) -> np.ndarray:
        """An effect's own kernel array (StateArray `name` of `effect`), in the engine's
        internal particle order where it is per particle; for the effect's readout."""
        for (eff, arr), a in zip(registry.state_arrays(), self._state.x):
            if eff == effect and arr.name == name:
                return a
        raise KeyError(f"{effect}.{name}")

    def live_moving_internal(self) -> np.ndarray:
        """Internal indices of the moving particles still in the system."""
        s = self._state
        ids = s.l.moving[: s.cnt[self._C["moving"]]]
        return ids[(self._flags_internal()[ids] & CORE_FLAG_BITS["REMOVED"]) == 0]

    @property
    def state_bytes_per_particle(self) -> float:
        return nbytes_per_particle(self._state)

    # ---- checkpoint ---------------------------------------------------------------
    def state_dict(self) -> dict:
        """Every array the trajectory depends on (copies, by dotted name), the kernel
        configuration tag and the Python-side clock."""
        d = {f"state.{k}": v.copy() for k, v in named_arrays(self._state).items()}
        d["engine_time"] = np.array(self.time)
        d["engine_config"] = np.array(self.config.tag)
        d["engine_order"] = self._order.copy()
        return d

    def load_state_dict(self, d: dict) -> None:
        if "engine_config" not in d:
            raise InputError("this checkpoint was written by an older engine layout "
                             "(granular-shock < 0.2); it cannot be resumed by this version: "
                             "rerun the scene, or resume it with the version that wrote it")
        if str(d["engine_config"]) != self.config.tag:
            raise InputError(f"checkpoint is for kernel {str(d['engine_config'])!r}, this "
                             f"engine is {self.config.tag!r}")
        if "engine_order" not in d or not np.array_equal(d["engine_order"], self._order):
            raise InputError("checkpoint was written for other initial positions (its "
                             "particle order differs)")
        arrays = named_arrays(self._state)
        missing = [name for name in arrays if f"state.{name}" not in d]
        if missing:
            raise InputError(f"checkpoint lacks the arrays {', '.join(missing)}: it was "
                             "written by an older engine layout; rerun the scene, or resume "
                             "it with the version that wrote it")
        for name, target in arrays.items():
            key = f"state.{name}"
            arr = np.asarray(d[key])
            if arr.shape != target.shape or arr.dtype != target.dtype:
                raise InputError(f"checkpoint array {name!r} does not match this engine "
                                 f"({arr.shape} {arr.dtype} vs {target.shape} {target.dtype})")
        for name, target in arrays.items():
            target[...] = np.asarray(d[f"state.{name}"])
        self.time = float(d["engine_time"])


def _as_arrays(positions, velocities):
    try:
        pos = np.array(positions, dtype=np.float64)
        vel = np.array(velocities, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"positions and velocities must be arrays of numbers ({exc})") \
            from None
    if pos.ndim == 1:
        pos = pos[:, None]
    if vel.ndim == 1:
        vel = vel[:, None]
    if pos.ndim != 2 or pos.shape[1] not in (1, 2, 3):
        raise InputError(f"positions must have shape (N,), (N, 2) or (N, 3), got "
                         f"{np.shape(positions)}")
    if vel.shape != pos.shape:
        raise InputError(f"velocities must have the shape of positions {np.shape(positions)},"
                         f" got {np.shape(velocities)}")
    if pos.shape[0] < 1:
        raise InputError("need at least one particle")
    return pos, vel


def _validate_configuration(pos, vel, box, walls, radii=None):
    """Positions (wrapped into a periodic box) and velocities, checked; `radii` (N,) or
    None for unit diameters."""
    if not walls and box <= 3.0:
        raise InputError(f"a periodic box must be longer than 3 diameters, got box={box}")
    if not np.all(np.isfinite(pos)):
        raise InputError("positions contain NaN or inf")
    if not np.all(np.isfinite(vel)):
        raise InputError("velocities contain NaN or inf")
    if np.abs(vel).max() > MAX_SPEED:
        raise InputError(f"speeds must be at most {MAX_SPEED:.0e} (squares of relative "
                         f"velocities enter the collision times and would overflow), got "
                         f"{np.abs(vel).max():.3g}; rescale the time unit")
    a = 0.5 if radii is None else radii[:, None]
    if walls:
        widest = 2.0 * float(np.max(a))
        if box <= widest:
            raise InputError(f"with walls the box must be longer than {widest:g} "
                             f"diameter{'s' if widest != 1 else ''} (the largest particle; "
                             f"centres move in [a, box - a], a the radius), got box={box}")
        if np.any(pos < a) or np.any(pos > box - a):
            raise InputError("with walls, centres must lie in [a, box - a] (a the radius: "
                             "0.5 for unit diameters)")
    else:
        pos = pos - box * np.floor(pos / box)
        pos[pos >= box] -= box
    if radii is None:
        i, j, dist = closest_overlapping_pair(pos, box, 1.0 - 1e-9, periodic=not walls)
        if i >= 0:
            raise InputError(f"particles {i} and {j} overlap: centre distance {dist:.6g} "
                             "< 1 (the diameter)")
    else:
        i, j, dist, contact = closest_sized_pair(pos, box, radii, periodic=not walls)
        if dist < contact * (1.0 - 1e-9):
            raise InputError(f"particles {i} and {j} overlap: centre distance {dist:.6g} "
                             f"< {contact:.6g} (the sum of their radii)")
    return np.ascontiguousarray(pos), np.ascontiguousarray(vel)


def _pairs_within(pos, box, reach, periodic):
    """(pairs (M, 2), their centre distances (M,)) of the centres at most `reach` apart
    (the KD-tree's pairs; minimum images in a periodic box)."""
    from scipy.spatial import cKDTree

    if pos.shape[0] < 2:
        return np.zeros((0, 2), dtype=np.intp), np.zeros(0)
    p = pos
    if periodic:
        p = np.mod(pos, box)
        p[p >= box] = 0.0
    tree = cKDTree(p, boxsize=box if periodic else None, balanced_tree=False,
                   compact_nodes=False)
    pairs = tree.query_pairs(reach, output_type="ndarray")
    d = p[pairs[:, 0]] - p[pairs[:, 1]]
    if periodic:
        d -= box * np.round(d / box)
    return pairs, np.sqrt(np.sum(d * d, axis=1))


def closest_sized_pair(pos, box, radii, periodic=True):
    """(i, j, distance, contact distance) of the pair with the smallest ratio of centre
    distance to contact distance r_i + r_j (the deepest overlap if any)."""
    pairs, dist = _pairs_within(pos, box, 2.0 * float(radii.max()), periodic)
    if len(pairs) == 0:
        return -1, -1, np.inf, 1.0
    contact = radii[pairs[:, 0]] + radii[pairs[:, 1]]
    k = int(np.argmin(dist / contact))
    return int(pairs[k, 0]), int(pairs[k, 1]), float(dist[k]), float(contact[k])


def closest_overlapping_pair(pos, box, reach, periodic=True):
    """(i, j, distance) of the closest pair of centres nearer than `reach` (diameters),
    (-1, -1, inf) if there is none. Asks the KD-tree only for the pairs within `reach`,
    which at a packing's densities are few, rather than for every centre's nearest
    neighbour as :func:`closest_pair` does: several times faster at millions of
    particles (docs/engine-benchmarks.md, "the build and the samples")."""
    pairs, dist = _pairs_within(pos, box, reach, periodic)
    if len(pairs) == 0:
        return -1, -1, np.inf
    k = int(np.argmin(dist))
    if not dist[k] < reach:             # the tree's pairs include distance == reach
        return -1, -1, np.inf
    return int(pairs[k, 0]), int(pairs[k, 1]), float(dist[k])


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


def project_events(record, t_stop) -> float:
    """Events still needed to reach t_stop, from `record`, a list of (time, events so far)
    pairs in increasing time (any one time unit): the event count N(t) continued as a power law
    N ~ t^c through the last record entry and the latest entry at most half its time
    (the oldest entry if none is); 0 if t_stop is already reached.

    c is capped to [0, 1] (a rate that never grows): the projection decides refusals,
    and a rate that grows early (a blast setting ever more particles in motion) must
    not refuse a run that is feasible, while a constant rate to a hopeless time
    (t = 1e300, a speed of 1e200) is still refused at once."""
    t1, n1 = record[-1]
    if t_stop <= t1:
        return 0.0
    base = [(t, n) for t, n in record[:-1] if 0 < t <= 0.5 * t1 and n > 0]
    t0, n0 = base[-1] if base else record[0]
    if t0 > 0 and n0 > 0 and n1 > n0:
        c = min(1.0, math.log(n1 / n0) / math.log(t1 / t0))
        return n1 * ((t_stop / t1) ** c - 1.0) if c * math.log(t_stop / t1) < 700 \
            else math.inf
    # one interval from the start of the clock: the rate so far, held constant
    return (n1 - n0) / (t1 - t0) * (t_stop - t1)


def duration_text(seconds: float) -> str:
    """'about 3.2 hours' (the unit that fits), 'for ever' for inf."""
    if not math.isfinite(seconds):
        return "for ever"
    for unit, size in (("years", 3.15e7), ("days", 86400.0), ("hours", 3600.0),
                       ("minutes", 60.0)):
        if seconds >= size:
            return f"about {seconds / size:.3g} {unit}"
    return f"about {seconds:.2g} s"
