"""Exact 1D sticky mode (r = 0): rods that coalesce into clusters carrying their mass.

With r = 0 the general engine would meet an infinite sequence of zero-time collisions
inside every touching cluster (a cluster hit from behind passes momentum rod by rod);
here a cluster is one body of mass m * size moving rigidly, and a collision merges two
clusters with momentum conservation. Exact up to round-off: every event is one division.

Units: rods of length (diameter) 1 and mass 1, positions of rod centres, time in the unit
of the velocities. The box is a periodic ring of length `box`.

Two entry points: :func:`sticky_1d` (one call to ``t_end``: merge times and the final
clusters) and :class:`StickyEngine` (resumable, with the read-only view, counters and
checkpoint arrays of :class:`~sim.core.engine.Engine`, so a scene with dim = 1,
restitution = 0 and delta = 0 runs through the same runner and observables). The next
merge is found by a scan over the clusters: O(clusters) per merge, at most N - 1 merges.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from shockbase.errors import InputError


@njit(cache=True)
def _sticky_run(left, size, vel, tl, nxt, prv, alive, box, t_end, max_events,
                ev_t, ev_a, ev_b, t0=0.0):
    """Clusters in a ring: left[c] is the centre of its leftmost rod at time tl[c].
    Starts at time t0 (the last merge so far: no merge is pending before it) and
    processes the merges up to t_end, at most max_events. Returns (number of merge
    events recorded in ev_* (time, absorbing cluster, absorbed cluster), time of the
    last merge or t0)."""
    nev = 0
    t = t0
    ncl = left.shape[0]
    while nev < max_events:
        best = np.inf
        ba = -1
        for c in range(ncl):
            if not alive[c]:
                continue
            d = nxt[c]
            if d == c:
                continue
            rel = vel[c] - vel[d]
            if rel <= 0.0:
                continue
            # gap between the right end of c and the left end of d at time t
            xc = left[c] + vel[c] * (t - tl[c]) + size[c] - 1.0
            xd = left[d] + vel[d] * (t - tl[d])
            gap = xd - xc - 1.0
            gap -= box * np.floor(gap / box)
            if gap > box - 1e-9:         # touching: round-off wrapped the gap to ~box
                gap = 0.0
            dt = gap / rel
            if t + dt < best:
                best = t + dt
                ba = c
        if ba < 0 or best > t_end:
            break
        t = best
        c = ba
        d = nxt[c]
        # move both to t, merge d into c
        left[c] += vel[c] * (t - tl[c])
        tl[c] = t
        m = size[c] + size[d]
        vel[c] = (size[c] * vel[c] + size[d] * vel[d]) / m
        size[c] = m
        alive[d] = False
        e = nxt[d]
        nxt[c] = e
        prv[e] = c
        ev_t[nev] = t
        ev_a[nev] = c
        ev_b[nev] = d
        nev += 1
    return nev, t


@dataclass(frozen=True)
class StickyResult:
    """Exact sticky evolution.

    merge_times : times of the merges, ascending (time unit of the velocities)
    cluster_left, cluster_size, cluster_velocity : clusters alive at t_end (leftmost
        rod centre at t_end, number of rods, velocity)
    """

    merge_times: np.ndarray
    cluster_left: np.ndarray
    cluster_size: np.ndarray
    cluster_velocity: np.ndarray
    time: float


def sticky_1d(positions, velocities, box, t_end, max_events=None) -> StickyResult:
    """Evolve rods on a periodic ring of length `box` with perfectly sticky collisions.

    positions : (N,) rod centres, non-overlapping (distance >= 1 between neighbours)
    velocities : (N,) diameters per time unit
    """
    x = np.asarray(positions, dtype=float).ravel()
    v = np.asarray(velocities, dtype=float).ravel()
    box = float(box)
    if x.shape != v.shape:
        raise InputError("positions and velocities must have the same length")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
        raise InputError("positions and velocities must be finite")
    if not (math.isfinite(box) and box > 0):
        raise InputError(f"box must be positive and finite, got {box}")
    if not (math.isfinite(t_end) and t_end >= 0):
        raise InputError(f"t_end must be finite and >= 0, got {t_end}")
    if x.size == 0:
        raise InputError("need at least one rod")
    x = np.mod(x, box)
    order = np.argsort(x, kind="stable")
    x = x[order]
    v = v[order]
    n = x.size
    gaps = np.diff(np.r_[x, x[0] + box])
    if n > 1 and np.min(gaps) < 1.0 - 1e-9:
        raise InputError("rods overlap: neighbouring centres closer than 1")
    nxt = (np.arange(n) + 1) % n
    prv = (np.arange(n) - 1) % n
    size = np.ones(n)
    alive = np.ones(n, dtype=np.bool_)
    tl = np.zeros(n)
    cap = n if max_events is None else int(max_events)
    ev_t = np.zeros(cap)
    ev_a = np.zeros(cap, dtype=np.int64)
    ev_b = np.zeros(cap, dtype=np.int64)
    left = x.copy()
    nev, _ = _sticky_run(left, size, v, tl, nxt, prv, alive, box, float(t_end), cap,
                         ev_t, ev_a, ev_b, 0.0)
    if nev == cap and cap < n - 1:
        raise InputError(f"max_events = {cap} merges were used up before t_end = {t_end}; "
                         "raise max_events (at most N - 1 merges can happen)")
    keep = np.flatnonzero(alive)
    pos_end = np.mod(left[keep] + v[keep] * (t_end - tl[keep]), box)
    return StickyResult(merge_times=ev_t[:nev].copy(), cluster_left=pos_end,
                        cluster_size=size[keep].astype(np.int64),
                        cluster_velocity=v[keep], time=float(t_end))


_STATE = ("left", "size", "vel", "tl", "nxt", "prv", "alive", "order", "v_init")
_FLAGS = ("moving", "removed", "type_i")
PUBLIC_COUNTERS = ("collisions", "events", "delta_rule", "invalid", "crossings", "walls",
                   "moving", "removed", "rebases", "hop_tests", "scheduled")


class StickyEngine:
    """Perfectly sticky rods on a periodic ring, resumable, with the interface of
    :class:`~sim.core.engine.Engine` that runners and observables use: ``run_until``
    (callback between chunks of merges), ``time``, ``view`` (read-only
    :class:`StickyView`), ``counter``, ``collisions``, ``state_dict`` /
    ``load_state_dict``. A merge is a pair collision (counter "collisions" and
    "events"); a rod "has moved" once it carried the impulse or took part in a merge.

    positions : (N,) or (N, 1) rod centres, neighbours at least 1 apart; velocities
    likewise (diameters per time unit); box : ring length (diameters). The particle
    order of the input is kept in every output.
    """

    walls = False
    config_tag = "sticky1d"

    def __init__(self, positions, velocities, box):
        x = np.asarray(positions, dtype=float).reshape(-1)
        v = np.asarray(velocities, dtype=float).reshape(-1)
        self.squeeze = np.asarray(positions).ndim == 1
        box = float(box)
        if x.shape != v.shape:
            raise InputError("positions and velocities must have the same length")
        if x.size == 0:
            raise InputError("need at least one rod")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
            raise InputError("positions and velocities must be finite")
        if not (math.isfinite(box) and box > 0):
            raise InputError(f"box must be positive and finite, got {box}")
        x = np.mod(x, box)
        order = np.argsort(x, kind="stable")
        xs, vs = x[order], v[order]
        n = x.size
        gaps = np.diff(np.r_[xs, xs[0] + box])
        if n > 1 and np.min(gaps) < 1.0 - 1e-9:
            raise InputError("rods overlap: neighbouring centres closer than 1")
        self.box = box
        self.left = xs.copy()
        self.size = np.ones(n)
        self.vel = vs.copy()
        self.tl = np.zeros(n)
        self.nxt = (np.arange(n) + 1) % n
        self.prv = (np.arange(n) - 1) % n
        self.alive = np.ones(n, dtype=np.bool_)
        self.order = order                    # sorted slot -> input id
        self.v_init = vs.copy()
        self.merges = 0
        self.t_last = 0.0                     # time of the last merge
        self.time = 0.0
        self.collapsed = False

    @property
    def n(self) -> int:
        return self.left.size

    @property
    def dim(self) -> int:
        return 1

    def run_until(self, t_stop, chunk_events=1 << 16, callback=None):
        """Advance to absolute time `t_stop` (>= the current time, finite), merging
        clusters exactly; `callback(engine)` between chunks of `chunk_events` merges."""
        t_stop = float(t_stop)
        if not math.isfinite(t_stop):
            raise InputError(f"t_stop must be finite, got {t_stop}")
        if t_stop < self.time:
            raise InputError(f"t_stop must be >= the current time {self.time}, got {t_stop}")
        cap = max(1, int(chunk_events))
        ev_t = np.zeros(cap)
        ev_a = np.zeros(cap, dtype=np.int64)
        ev_b = np.zeros(cap, dtype=np.int64)
        while True:
            nev, t = _sticky_run(self.left, self.size, self.vel, self.tl, self.nxt,
                                 self.prv, self.alive, self.box, t_stop, cap, ev_t, ev_a,
                                 ev_b, self.t_last)
            self.merges += int(nev)
            self.t_last = float(t)
            if nev < cap:
                break
            if callback is not None:
                self.time = self.t_last
                callback(self)
        self.time = t_stop
        return 1

    # ---- per-rod state ---------------------------------------------------------------
    def _slots(self):
        """(slot of every rod in sorted order, its cluster, its index inside it)."""
        cl = np.flatnonzero(self.alive)
        sz = self.size[cl].astype(np.int64)
        owner = np.repeat(cl, sz)
        inner = np.arange(owner.size) - np.repeat(np.cumsum(sz) - sz, sz)
        slot = (owner + inner) % self.n
        return slot, owner, inner

    def positions(self, t=None, wrap=True) -> np.ndarray:
        """Rod centres at absolute time t (default now), in input order."""
        t = self.time if t is None else float(t)
        slot, owner, inner = self._slots()
        x = self.left[owner] + self.vel[owner] * (t - self.tl[owner]) + inner
        if wrap:
            x = np.mod(x, self.box)
        out = np.empty(self.n)
        out[self.order[slot]] = x
        return out if self.squeeze else out[:, None]

    @property
    def velocities(self) -> np.ndarray:
        slot, owner, _ = self._slots()
        out = np.empty(self.n)
        out[self.order[slot]] = self.vel[owner]
        return out if self.squeeze else out[:, None]

    def _moving(self) -> np.ndarray:
        """(N,) bool in input order: carried the impulse or took part in a merge."""
        slot, owner, _ = self._slots()
        m = np.empty(self.n, dtype=bool)
        m[self.order[slot]] = (self.size[owner] > 1) | (self.v_init[slot] != 0)
        return m

    def counter(self, name: str) -> int:
        if name not in PUBLIC_COUNTERS:
            raise InputError(f"unknown counter {name!r}; choose from "
                             f"{', '.join(sorted(PUBLIC_COUNTERS))}")
        if name in ("collisions", "events"):
            return self.merges
        if name == "moving":
            return int(self._moving().sum())
        if name == "scheduled":
            return int(self.alive.sum())
        return 0

    @property
    def collisions(self) -> int:
        return self.merges

    @property
    def view(self) -> "StickyView":
        return StickyView(self)

    # ---- checkpoint ------------------------------------------------------------------
    def state_dict(self) -> dict:
        d = {f"state.{k}": getattr(self, k).copy() for k in _STATE}
        d["state.scalars"] = np.array([self.merges, self.t_last, self.time], dtype=float)
        d["engine_time"] = np.array(self.time)
        d["engine_config"] = np.array(self.config_tag)
        return d

    def load_state_dict(self, d: dict) -> None:
        if str(d.get("engine_config")) != self.config_tag:
            raise InputError(f"checkpoint is for kernel {str(d.get('engine_config'))!r}, "
                             f"this engine is {self.config_tag!r}")
        for k in _STATE:
            a = np.asarray(d[f"state.{k}"])
            if a.shape != getattr(self, k).shape:
                raise InputError(f"checkpoint array {k!r} does not match this engine")
            setattr(self, k, a.astype(getattr(self, k).dtype, copy=True))
        m, tl, t = np.asarray(d["state.scalars"], dtype=float)
        self.merges, self.t_last, self.time = int(m), float(tl), float(t)


class StickyView:
    """Read-only view of a :class:`StickyEngine` with the interface of
    :class:`~sim.core.state.StateView` (positions at a time, velocities, moving ids,
    flags, counters); no rod is ever removed and there are no particle types."""

    def __init__(self, engine):
        self._e = engine

    n = property(lambda self: self._e.n)
    dim = property(lambda self: 1)
    box = property(lambda self: self._e.box)
    periodic = property(lambda self: True)
    time = property(lambda self: self._e.time)

    def positions(self, t=None, wrap=True) -> np.ndarray:
        return self._e.positions(t, wrap=wrap).reshape(self.n, 1)

    @property
    def diameters(self) -> np.ndarray:
        """(N,) rod lengths: all 1."""
        return np.ones(self.n)

    @property
    def masses(self) -> np.ndarray:
        """(N,) masses: all 1 (a cluster's mass is the sum of its rods')."""
        return np.ones(self.n)

    angular_velocities = None       # rods have no spin
    moments_of_inertia = None

    @property
    def velocities(self) -> np.ndarray:
        v = self._e.velocities.reshape(self.n, 1)
        v.flags.writeable = False
        return v

    @property
    def moving_ids(self) -> np.ndarray:
        return np.flatnonzero(self._e._moving())

    live_moving_ids = moving_ids

    @property
    def removed_ids(self) -> np.ndarray:
        return np.zeros(0, dtype=np.int64)

    @property
    def removed_times(self) -> np.ndarray:
        return np.zeros(0)

    def flag(self, name: str) -> np.ndarray:
        key = name.lower()
        if key not in _FLAGS:
            raise ValueError(f"unknown flag {name!r}; choose from moving, removed, type_I")
        if key == "moving":
            return self._e._moving()
        return np.zeros(self.n, dtype=bool)

    def counter(self, name: str) -> int:
        return self._e.counter(name)

    @property
    def counters(self) -> dict:
        return {k: self._e.counter(k) for k in PUBLIC_COUNTERS}
