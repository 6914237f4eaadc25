"""Observables recorded at sample times. Each is computed only if a scene asks for it.

Definitions (positions relative to the impulse point, minimum image in a periodic box;
"moving" = particles that have been set in motion, i.e. took part in a collision or
carried the impulse, excluding particles removed by hopping; lengths in diameters,
velocities in the unit of v0 and delta, mass 1):

radius            mean distance <|r|> of the moving particles           (diameters)
radius_rms        sqrt(<|r|^2>) over the moving particles                (diameters)
radius_front      mean distance of the outer 10% of the moving particles (diameters)
moving            number of moving particles
radial_momentum   sum over moving particles of v . r_hat         (mass * velocity)
energy            kinetic energy sum of v^2 / 2 over all particles still in the plane
                  (mass * velocity^2)
collisions        cumulative pair collisions
delta_rule        cumulative collisions made elastic by the low-speed rule
removed           cumulative particles removed by hopping
radius_I          mean distance of the type-I particles (ambient effect)   (diameters)
count_I           number of type-I particles (ambient effect)

With several impulse points (scene.impulse_points) the single-shock observables refer to
the mean of the points (the merged disturbance), and:
radius_each       (k,) mean distance of the moving particles nearest to impulse point i
                  from that point (each particle is assigned to its nearest point)
moving_each       (k,) number of moving particles assigned to each point
fronts_met        1 once two moving particles assigned to different points touch
                  (centre distance < 1.05 diameters), else 0

Derived from the above after a run (``derived``):
collisions_per_distance  N(t) = 2 dC / (M dR): collisions per moving particle per unit
                         distance travelled by the front, between consecutive samples
                         (C collisions, M moving particles, R the mean radius)
N_times_R               N(t) * R(t)
delta_share             delta_rule / collisions
"""
from __future__ import annotations

import numpy as np

# name -> needs what: "geometry" (positions of moving particles) or "counter"
OBSERVABLES = {
    "radius": "geometry",
    "radius_rms": "geometry",
    "radius_front": "geometry",
    "moving": "counter",
    "radial_momentum": "geometry",
    "energy": "velocity",
    "collisions": "counter",
    "delta_rule": "counter",
    "removed": "counter",
    "radius_I": "types",
    "count_I": "types",
    "radius_each": "geometry",
    "moving_each": "geometry",
    "fronts_met": "geometry",
}
PER_IMPULSE = ("radius_each", "moving_each", "fronts_met")


def measure(engine, t_engine, centre, box, names, periodic=True, centres=None) -> dict:
    """The requested observables at engine time `t_engine` (no state is changed).
    `centres` ((k, d) array) are the impulse points of a several-impulse scene."""
    out = {}
    need_geom = any(OBSERVABLES[n] == "geometry" for n in names)
    if need_geom:
        ids = engine.moving_ids
        flags = engine.s["flags"]
        ids = ids[(flags[ids] & engine.k.FL_REMOVED) == 0]
        x = engine.positions(t_engine, wrap=False)
        x = x.reshape(len(x), -1)[ids] - centre
        if periodic:
            x -= box * np.round(x / box)
        r = np.sqrt(np.sum(x * x, axis=1))
        v = engine.s["vel"][ids]
        if any(n in names for n in PER_IMPULSE):
            out.update(_per_impulse(x + centre, centres if centres is not None
                                    else np.atleast_2d(centre), box, periodic, names))
        if "radius" in names:
            out["radius"] = float(r.mean()) if r.size else 0.0
        if "radius_rms" in names:
            out["radius_rms"] = float(np.sqrt(np.mean(r * r))) if r.size else 0.0
        if "radius_front" in names:
            if r.size:
                k = max(1, r.size // 10)
                out["radius_front"] = float(np.mean(np.partition(r, r.size - k)[-k:]))
            else:
                out["radius_front"] = 0.0
        if "radial_momentum" in names:
            with np.errstate(invalid="ignore", divide="ignore"):
                rhat = np.where(r[:, None] > 0, x / r[:, None], 0.0)
            out["radial_momentum"] = float(np.sum(v * rhat))
    if "radius_I" in names or "count_I" in names:
        flags = engine.s["flags"]
        ids = np.flatnonzero(((flags & engine.k.FL_TYPE_I) != 0)
                             & ((flags & engine.k.FL_REMOVED) == 0))
        x = engine.positions(t_engine, wrap=False)
        x = x.reshape(len(x), -1)[ids] - centre
        if periodic:
            x -= box * np.round(x / box)
        if "radius_I" in names:
            out["radius_I"] = float(np.sqrt(np.sum(x * x, axis=1)).mean()) if len(ids) else 0.0
        if "count_I" in names:
            out["count_I"] = len(ids)
    if "energy" in names:
        live = (engine.s["flags"] & engine.k.FL_REMOVED) == 0   # hopped particles left
        out["energy"] = float(0.5 * np.sum(engine.s["vel"][live] ** 2))
    if "moving" in names:
        out["moving"] = engine.counter("moving") - engine.counter("removed")
    for n in ("collisions", "delta_rule", "removed"):
        if n in names:
            out[n] = engine.counter(n)
    return out


def derived(series: dict) -> dict:
    """Observables derived from recorded series (see the module docstring)."""
    out = {}
    if {"collisions", "moving", "radius"} <= set(series):
        c = np.asarray(series["collisions"], float)
        m = np.asarray(series["moving"], float)
        r = np.asarray(series["radius"], float)
        with np.errstate(invalid="ignore", divide="ignore"):
            n = np.full(c.shape, np.nan)
            n[1:] = 2.0 * np.diff(c) / (m[1:] * np.diff(r))
        n[~np.isfinite(n)] = np.nan
        out["collisions_per_distance"] = n
        out["N_times_R"] = n * r
    if {"collisions", "delta_rule"} <= set(series):
        c = np.asarray(series["collisions"], float)
        with np.errstate(invalid="ignore", divide="ignore"):
            out["delta_share"] = np.where(c > 0, np.asarray(series["delta_rule"]) / c, 0.0)
    return out


def _per_impulse(x, centres, box, periodic, names):
    k = len(centres)
    diff = x[:, None, :] - centres[None, :, :]
    if periodic:
        diff -= box * np.round(diff / box)
    dist = np.sqrt(np.sum(diff ** 2, axis=2))
    owner = np.argmin(dist, axis=1) if len(x) else np.zeros(0, int)
    out = {}
    if "radius_each" in names:
        out["radius_each"] = np.array([dist[owner == i, i].mean() if np.any(owner == i)
                                       else 0.0 for i in range(k)])
    if "moving_each" in names:
        out["moving_each"] = np.bincount(owner, minlength=k).astype(float)
    if "fronts_met" in names:
        met = 0
        if k > 1 and len(x) > 1:
            from scipy.spatial import cKDTree

            xx = np.mod(x, box) if periodic else x
            if periodic:
                xx[xx >= box] = 0.0
            tree = cKDTree(xx, boxsize=box if periodic else None)
            pairs = tree.query_pairs(1.05, output_type="ndarray")
            met = int(np.any(owner[pairs[:, 0]] != owner[pairs[:, 1]])) if len(pairs) else 0
        out["fronts_met"] = met
    return out
