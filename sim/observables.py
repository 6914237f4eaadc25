"""Observables recorded at sample times: one registry entry each, computed only if a
scene asks for it, from the engine's read-only view (never changing the trajectory).

Definitions (positions relative to the impulse point, minimum image in a periodic box;
"moving" = particles that have been set in motion, i.e. took part in a collision or
carried the impulse, excluding particles removed by hopping; lengths in diameters,
velocities in the unit of v0 and delta, mass 1): see :data:`OBSERVABLES` (name -> entry
with its unit and definition) and :data:`DERIVED` (quantities computed from recorded
series after a run). ``python -c "import sim.observables as o; print(o.table())"``
prints both.

With several impulse points (effect impulse_points) the single-shock observables refer
to the mean of the points (the merged disturbance); radius_each, moving_each and
fronts_met follow each shock.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

__all__ = ["Observable", "OBSERVABLES", "DERIVED", "Sample", "measure", "derived", "table"]


class Sample:
    """What the observables of one sample time share, computed lazily once: the live
    moving particles, their positions relative to the impulse point and their radii.

    view : the engine's StateView; t : engine time of the sample; centre : (d,) impulse
    point (mean of several); centres : (k, d) impulse points or None.
    """

    def __init__(self, view, t, centre, centres=None, t_prev=None):
        self.view = view
        self.t = t
        self.t_prev = t_prev
        self.centre = np.asarray(centre, float)
        self.centres = centres
        self.box = view.box
        self.periodic = view.periodic

    @cached_property
    def ids(self):
        return self.view.live_moving_ids

    @cached_property
    def all_positions(self):
        return self.view.positions(self.t, wrap=False)

    @cached_property
    def live(self):
        """(N,) bool: the particles still in the plane (not removed by hopping)."""
        return ~self.view.flag("removed")

    @cached_property
    def all_velocities(self):
        """(N, d) velocities of every particle (each read of view.velocities computes
        them anew, a pass over the state)."""
        return self.view.velocities

    @cached_property
    def x(self):
        """(M, d) positions of the live moving particles minus the impulse point."""
        x = self.all_positions[self.ids] - self.centre
        if self.periodic:
            x -= self.box * np.round(x / self.box)
        return x

    @cached_property
    def r(self):
        return np.sqrt(np.sum(self.x * self.x, axis=1))

    @cached_property
    def v(self):
        return self.all_velocities[self.ids]

    @cached_property
    def m(self):
        """(M,) masses of the live moving particles (1 without the sizes effect)."""
        return self.view.masses[self.ids]

    @cached_property
    def type_I(self):
        """Relative positions of the type-I particles still in the plane (ambient)."""
        sel = np.flatnonzero(self.view.flag("type_I") & ~self.view.flag("removed"))
        x = self.all_positions[sel] - self.centre
        if self.periodic:
            x -= self.box * np.round(x / self.box)
        return x

    @cached_property
    def budget(self):
        return self.view.readout("momentum_budget", self.t)

    @cached_property
    def per_impulse(self):
        """(distance to each point, owner index) of the live moving particles."""
        centres = self.centres if self.centres is not None else self.centre[None, :]
        xa = self.x + self.centre
        diff = xa[:, None, :] - centres[None, :, :]
        if self.periodic:
            diff -= self.box * np.round(diff / self.box)
        dist = np.sqrt(np.sum(diff ** 2, axis=2))
        owner = np.argmin(dist, axis=1) if len(xa) else np.zeros(0, int)
        return dist, owner, len(centres)


@dataclass(frozen=True)
class Observable:
    """A recorded observable.

    Fields: ``name``; ``unit`` (text, e.g. "diameter", "mass * velocity"); ``doc`` its
    definition; ``compute`` Sample -> value in that unit; ``feature`` a kernel feature
    of the registry it needs compiled in (None: reads the plain state)."""

    name: str
    unit: str
    doc: str
    compute: Callable[[Sample], object]
    feature: str | None = None


def _radius(s):
    return float(s.r.mean()) if s.r.size else 0.0


def _radius_rms(s):
    return float(np.sqrt(np.mean(s.r * s.r))) if s.r.size else 0.0


def _radius_front(s):
    r = s.r
    if not r.size:
        return 0.0
    k = max(1, r.size // 10)
    return float(np.mean(np.partition(r, r.size - k)[-k:]))


def _radial_momentum(s):
    r = s.r
    with np.errstate(invalid="ignore", divide="ignore"):
        rhat = np.where(r[:, None] > 0, s.x / r[:, None], 0.0)
    return float(np.sum(s.m[:, None] * s.v * rhat))


def _energy(s):
    live = s.live                                   # hopped particles left the plane
    return float(0.5 * np.sum(s.view.masses[live, None] * s.all_velocities[live] ** 2))


def _energy_rotational(s):
    omega = s.view.angular_velocities
    if omega is None:
        return 0.0
    live = s.live
    inertia = s.view.moments_of_inertia
    return float(0.5 * np.sum(inertia[live, None] * omega[live] ** 2))


def _radius_I(s):
    x = s.type_I
    return float(np.sqrt(np.sum(x * x, axis=1)).mean()) if len(x) else 0.0


def _radius_each(s):
    dist, owner, k = s.per_impulse
    return np.array([dist[owner == i, i].mean() if np.any(owner == i) else 0.0
                     for i in range(k)])


def _moving_each(s):
    _, owner, k = s.per_impulse
    return np.bincount(owner, minlength=k).astype(float)


def _fronts_met(s):
    _, owner, k = s.per_impulse
    xa = s.x + s.centre
    if k < 2 or len(xa) < 2:
        return 0
    from scipy.spatial import cKDTree

    xx = np.mod(xa, s.box) if s.periodic else xa
    if s.periodic:
        xx[xx >= s.box] = 0.0
    tree = cKDTree(xx, boxsize=s.box if s.periodic else None)
    pairs = tree.query_pairs(1.05, output_type="ndarray")
    return int(np.any(owner[pairs[:, 0]] != owner[pairs[:, 1]])) if len(pairs) else 0


def _counter(name):
    return lambda s: s.view.counter(name)


BUDGET_FIELDS = ("P", "P0", "flight_core", "flight_shell", "flight_open",
                 "collision_core", "collision_shell", "removed", "r_front", "r_split")


PROFILE_BINS = 32
PROFILE_MAX = 1.6          # profiles cover r / R_front in [0, 1.6]


def _radial_profile(s):
    """(3, PROFILE_BINS): number density over the mean density, mean radial velocity and
    temperature (per degree of freedom, about the local mean radial flow) of ALL
    particles in the plane, in shells of r / R_front (R_front: mean distance of the outer
    10 % of the moving particles)."""
    v = s.view
    front = _radius_front(s)
    out = np.zeros((3, PROFILE_BINS))
    if front <= 0:
        return out
    x = s.all_positions - s.centre
    if s.periodic:
        x -= s.box * np.round(x / s.box)
    live = s.live
    x = x[live]
    vel = s.all_velocities[live]
    r = np.sqrt(np.sum(x * x, axis=1))
    d = x.shape[1]
    with np.errstate(invalid="ignore", divide="ignore"):
        ur = np.where(r > 0, np.sum(vel * x, axis=1) / r, 0.0)
    xi = r / front
    edges = np.linspace(0.0, PROFILE_MAX, PROFILE_BINS + 1)
    k = np.clip(np.searchsorted(edges, xi, side="right") - 1, 0, PROFILE_BINS)
    inside = xi < PROFILE_MAX
    cnt = np.bincount(k[inside], minlength=PROFILE_BINS).astype(float)
    vol = (edges[1:] ** d - edges[:-1] ** d) * front ** d
    vol *= np.pi if d == 2 else (4.0 / 3.0 * np.pi if d == 3 else 2.0)
    n0 = v.n / s.box ** d
    out[0] = cnt / vol / n0
    su = np.bincount(k[inside], weights=ur[inside], minlength=PROFILE_BINS)
    mean_u = np.where(cnt > 0, su / np.maximum(cnt, 1), 0.0)
    out[1] = mean_u
    fluct = np.sum(vel[inside] ** 2, axis=1) - 2 * ur[inside] * mean_u[k[inside]] + \
        mean_u[k[inside]] ** 2
    st = np.bincount(k[inside], weights=fluct, minlength=PROFILE_BINS)
    out[2] = np.where(cnt > 0, st / np.maximum(cnt, 1) / d, 0.0)
    return out


def _removal_stats(s):
    """(5,) of the particles removed since the previous sample: their number, their mean
    radius at removal over R_front now, their mean radial velocity and number of
    collisions at removal, and the mean radial velocity of the live moving particles."""
    v = s.view
    t_prev = -np.inf if s.t_prev is None else s.t_prev
    times = v.removed_times
    ids = v.removed_ids[times > t_prev]
    out = np.zeros(5)
    out[0] = len(ids)
    out[4] = float(np.mean(np.sum(s.v * s.x, axis=1) / np.maximum(s.r, 1e-300))) \
        if s.r.size else 0.0
    if len(ids):
        x, vel = v.removed_state()
        x, vel = x[ids] - s.centre, vel[ids]
        if s.periodic:
            x -= s.box * np.round(x / s.box)
        r = np.sqrt(np.sum(x * x, axis=1))
        front = _radius_front(s)
        out[1] = float(np.mean(r)) / front if front > 0 else 0.0
        out[2] = float(np.mean(np.sum(vel * x, axis=1) / np.maximum(r, 1e-300)))
        out[3] = float(np.mean(v.particle_collisions[ids]))
    return out


def _momentum_budget(s):
    b = s.budget
    return np.array([b[k] for k in BUDGET_FIELDS])


def _energy_core(s):
    split = s.budget["r_split"]
    core = s.r < split
    return float(0.5 * np.sum(s.m[core, None] * s.v[core] ** 2))


_ENTRIES = [
    Observable("radius", "diameters", "mean distance <|r|> of the moving particles",
               _radius),
    Observable("radius_rms", "diameters", "sqrt(<|r|^2>) over the moving particles",
               _radius_rms),
    Observable("radius_front", "diameters",
               "mean distance of the outer 10 % of the moving particles", _radius_front),
    Observable("moving", "particles", "number of moving particles (removed ones excluded)",
               lambda s: s.view.counter("moving") - s.view.counter("removed")),
    Observable("sliding", "particles",
               "number of particles moving now (speed > 0): under friction the moving "
               "ones that have not come to rest; without a substrate, as moving",
               lambda s: int(np.count_nonzero(np.any(s.v != 0.0, axis=1)))),
    Observable("energy_drained", "mass * velocity^2",
               "energy the substrate (effect drag or friction) has taken so far; 0 "
               "without one", lambda s: float(s.view.readout("energy_drained"))
               if s.view.has_readout("energy_drained") else 0.0),
    Observable("radial_momentum", "mass * velocity",
               "sum over moving particles of m v . r_hat", _radial_momentum),
    Observable("energy", "mass * velocity^2",
               "translational kinetic energy, sum of m v^2 / 2 over all particles still "
               "in the plane", _energy),
    Observable("energy_rotational", "mass * velocity^2",
               "rotational kinetic energy, sum of I omega^2 / 2 over all particles still "
               "in the plane (effect spin; 0 without it)", _energy_rotational),
    Observable("collisions", "collisions", "cumulative pair collisions",
               _counter("collisions")),
    Observable("delta_rule", "collisions",
               "cumulative collisions made elastic by the low-speed rule",
               _counter("delta_rule")),
    Observable("removed", "particles", "cumulative particles removed by hopping",
               _counter("removed")),
    Observable("radius_I", "diameters",
               "mean distance of the type-I particles (ambient effect)", _radius_I),
    Observable("count_I", "particles", "number of type-I particles (ambient effect)",
               lambda s: len(s.type_I)),
    Observable("radius_each", "diameters",
               "(k,) mean distance of the moving particles nearest to impulse point i "
               "from that point (each particle is assigned to its nearest point)",
               _radius_each),
    Observable("moving_each", "particles",
               "(k,) number of moving particles assigned to each impulse point",
               _moving_each),
    Observable("fronts_met", "0/1",
               "1 once two moving particles assigned to different points touch (centre "
               "distance < 1.05 diameters), else 0", _fronts_met),
    Observable("radial_profile", "(density / n0, velocity, velocity^2)",
               "(3, 32) profiles in r / R_front in [0, 1.6] of all particles in the plane: "
               "number density over the mean density, mean radial velocity, temperature "
               "(per degree of freedom, about the local mean radial flow)", _radial_profile),
    Observable("removal_stats", "(1, 1, velocity, collisions, velocity)",
               "(5,) of the particles removed (hopping) since the previous sample: how "
               "many, mean radius at removal / R_front now, mean radial velocity and "
               "collisions at removal; the mean radial velocity of the live moving ones",
               _removal_stats),
    Observable("momentum_budget", "mass * velocity (r_front, r_split: diameters)",
               "(10,) the exact radial-momentum budget, compiled into the kernel: "
               + ", ".join(BUDGET_FIELDS) + "; P - P0 = flights (completed in the core, "
               "in the shell, and those under way) + collisions + removed "
               "(sim.effects.MOMENTUM_BUDGET says how terms are split into core and shell)",
               _momentum_budget, feature="momentum_budget"),
    Observable("energy_core", "mass * velocity^2",
               "kinetic energy of the moving particles of the core (r < r_split of the "
               "momentum budget)", _energy_core, feature="momentum_budget"),
]
OBSERVABLES = {o.name: o for o in _ENTRIES}


def measure(view, t, centre, names, centres=None, t_prev=None) -> dict:
    """The observables `names` at engine time `t` from the StateView `view` (no state
    is changed). `centres` ((k, d)) are the impulse points of a several-impulse scene;
    `t_prev` the engine time of the previous sample (for what happened in between)."""
    s = Sample(view, t, centre, centres, t_prev)
    return {n: OBSERVABLES[n].compute(s) for n in names}


# ---- derived after a run ------------------------------------------------------------
def _collisions_per_distance(series):
    c = np.asarray(series["collisions"], float)
    m = np.asarray(series["moving"], float)
    r = np.asarray(series["radius"], float)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = np.full(c.shape, np.nan)
        n[1:] = 2.0 * np.diff(c) / (m[1:] * np.diff(r))
    n[~np.isfinite(n)] = np.nan
    return n


def _delta_share(series):
    c = np.asarray(series["collisions"], float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(c > 0, np.asarray(series["delta_rule"]) / c, 0.0)


@dataclass(frozen=True)
class Derived:
    """A quantity computed after a run from recorded series.

    Fields: ``name``; ``needs`` the observables it is computed from; ``unit`` (text);
    ``doc`` its definition; ``compute`` series dict -> array in that unit, one value per
    sample."""

    name: str
    needs: tuple
    unit: str
    doc: str
    compute: Callable[[dict], np.ndarray]


DERIVED = {d.name: d for d in [
    Derived("collisions_per_distance", ("collisions", "moving", "radius"), "1/diameter",
            "N(t) = 2 dC / (M dR): collisions per moving particle per unit distance "
            "travelled by the front, between consecutive samples (C collisions, M moving "
            "particles, R the mean radius); NaN at the first sample",
            _collisions_per_distance),
    Derived("N_times_R", ("collisions", "moving", "radius"), "1", "N(t) * R(t)",
            lambda s: _collisions_per_distance(s) * np.asarray(s["radius"], float)),
    Derived("delta_share", ("collisions", "delta_rule"), "1", "delta_rule / collisions",
            _delta_share),
    Derived("energy_core_R2", ("energy_core", "radius"), "mass * velocity^2 * diameter^2",
            "E_core R^2 (constant for an adiabatic core pushing the shell in 2D)",
            lambda s: np.asarray(s["energy_core"], float) * np.asarray(s["radius"],
                                                                       float) ** 2),
]}


def derived(series: dict) -> dict:
    """The derived quantities whose inputs are in `series`."""
    return {name: d.compute(series) for name, d in DERIVED.items()
            if set(d.needs) <= set(series)}


def table() -> str:
    rows = [f"{o.name:16s} {o.unit:18s} {o.doc}" for o in OBSERVABLES.values()]
    rows += ["", "derived:"]
    rows += [f"{d.name:24s} {d.unit:10s} {d.doc}" for d in DERIVED.values()]
    return "\n".join(rows)
