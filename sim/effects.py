"""The optional effects, one registry entry each (the contract: :mod:`sim.core.registry`).

A scene names an effect in its ``[effects.<name>]`` table; an :class:`~sim.Engine` takes
the engine-level ones in ``effects={name: {...}}``. An effect that is not named costs
nothing: its kernel flag stays off and its branch is not compiled. Units: lengths in
diameters, velocities in the unit of v0 and delta, times in t_c = 1/(v0 n^(1/d)) in a
scene.

=================  =========================================================  =======
effect             what                                                       kernel
=================  =========================================================  =======
ambient            thermal background (paper Sec. "ambient temperature"):     TYPES
                   E particles elastic among themselves, an E hit by an I
                   becomes I
hopping            particles hop out of the plane (paper Sec. "three          HOPPING,
                   dimensional rim")                                          HOP_SCOPE
restitution_law    power-law restitution 1 - r(u) = (1 - r) min(1, (u/delta)^chi)  LAW
viscoelastic       viscoelastic spheres (Brilliantov et al. 1996, resummed    LAW
                   by Mueller & Poeschel 2011), r(u) -> 1 smoothly as u -> 0
impulse_points     several impulses (shocks that meet)                        -
momentum_budget    (a measurement, not physics) the radial-momentum budget    BUDGET
sizes              particles of several sizes and masses (bidisperse,          SIZES
                   uniform, lognormal)
spin               rough particles: angular velocity, tangential restitution  SPIN
drag               a substrate with linear drag dv/dt = -gamma v              SUBSTRATE
friction           a substrate with Coulomb friction (deceleration mu g        SUBSTRATE
                   until rest)
=================  =========================================================  =======
"""
from __future__ import annotations

import math

import numpy as np

from shockbase.errors import InputError

from .core.registry import (Column, Effect, Param, StateArray, register,
                            seal_package_effects)

__all__ = ["AMBIENT", "HOPPING", "RESTITUTION_LAW", "VISCOELASTIC", "IMPULSE_POINTS",
           "MOMENTUM_BUDGET", "SIZES", "SPIN", "DRAG", "FRICTION",
           "viscoelastic_restitution", "viscoelastic_scale", "sizes_masses", "spin_inertia",
           "hop_unit_side", "BUDGET_SUMS", "momentum_budget_readout"]


# ---- ambient temperature ----------------------------------------------------------------
def _ambient_prepare(scene, initial, rng):
    """Type I for the impulse particles, E for the background; for lam > 0 a thermal
    background: Gaussian velocities with zero total momentum scaled to <v^2> = lam^2 v0^2,
    relaxed by the elastic gas for relax_time thermal collision times t_c / lam, then the
    background particles that drifted onto the impulse sites make room for them."""
    from .core.engine import Engine

    params = scene.effects["ambient"]
    lam = params["lam"]
    n_imp = initial.n_impulse
    pos, vel = initial.positions, initial.velocities
    if lam > 0:
        relax_time = params["relax_time"] * initial.t_c / lam
        bg = pos[n_imp:].copy()
        vb = rng.normal(size=bg.shape)
        vb -= vb.mean(axis=0)
        vb *= lam * scene.v0 / math.sqrt(np.mean(np.sum(vb ** 2, axis=1)))
        relax = Engine(bg, vb, scene.box, walls=scene.boundary == "walls",
                       cell_size=scene.cell_size)
        relax.run_until(relax_time)
        bg = relax.positions().reshape(len(bg), -1)
        vb = relax.velocities.reshape(len(bg), -1)
        ip = pos[:n_imp]
        diff = bg[:, None, :] - ip[None, :, :]
        if scene.boundary != "walls":
            diff -= scene.box * np.round(diff / scene.box)
        clash = np.any(np.sum(diff ** 2, axis=2) < 1.0, axis=1)
        bg, vb = bg[~clash], vb[~clash]
        pos = np.vstack([ip, bg])
        vel = np.vstack([vel[:n_imp], vb])
        initial = initial.replace(positions=pos, velocities=vel)
        initial.info["ambient_removed_overlapping"] = int(clash.sum())
    types = np.zeros(len(pos), dtype=np.int64)
    types[:n_imp] = 1
    initial.engine_effects["ambient"] = {"types": types}
    return initial


AMBIENT = register(Effect(
    name="ambient",
    doc="Ambient temperature: background particles (type E) move thermally with "
        "<v^2> = lam^2 v0^2 and collide elastically among themselves; collisions with at "
        "least one I particle use the restitution law, and an E hit by an I becomes I. "
        "lam = 0 keeps the background at rest (the trajectory equals the plain scene's).",
    params=(
        Param("lam", 0.0, "1 (Lambda, <v^2> = lam^2 v0^2)", "thermal speed over v0", lo=0.0,
              level="scene"),
        Param("relax_time", 20.0, "thermal collision times t_c / lam",
              "elastic relaxation of the background before the impulse", lo=0.0,
              level="scene"),
        Param("types", None, "0 = E, 1 = I per particle", "particle types",
              kind="per_particle", level="engine", flag_bit="TYPE_I"),
    ),
    flags_off={"TYPES": False},
    flags=lambda p: {"TYPES": True},
    flag_bits=("TYPE_I",),
    prepare=_ambient_prepare,
))


# ---- hopping ----------------------------------------------------------------------------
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


def _hop_units(ctx):
    """Squares of the hopping grid (0 without one)."""
    side = hop_unit_side(ctx["box"], ctx["walls"], ctx["params"].get("scope"))
    return side ** ctx["dim"] if side else 0


HOPPING = register(Effect(
    name="hopping",
    doc="A particle with >= 8 neighbours in the 3x3 block of unit grid squares around it "
        "is removed (it hops out of the plane) when (v - v_cm).v_cm_hat > kappa |v_cm|, "
        "v_cm the mean velocity of it and its neighbours. Tested on the schedule `scope`: "
        "'system' = every moving particle every `every` collisions in the system (the "
        "paper's), 'particle' = a particle after every `every`-th of its own collisions.",
    params=(
        Param("kappa", 0.2, "1", "hopping threshold", lo=0.0),
        Param("every", 100, "collisions", "collisions between tests", kind="int", lo=1),
        Param("scope", "system", "-", "test schedule", kind="choice",
              choices=("system", "particle")),
    ),
    dims=(2,),
    flags_off={"HOPPING": False, "HOP_SCOPE": "system"},
    flag_values={"HOP_SCOPE": ("system", "particle")},
    flags=lambda p: {"HOPPING": True, "HOP_SCOPE": p["scope"]},
    float_slots={"kappa": lambda p, core: p["kappa"]},
    int_slots={"every": lambda p, core: p["every"]},
    # the 3x3 unit squares around a particle reach 2 cells of side >= 1 away
    cells_reach=2,
    removes=True,
    counters=(("hop_tests", "hopping tests"),),
    arrays=(
        StateArray("rank", "each particle's place in the moving list, -1 if it is not "
                   "moving or was removed", lambda c: (c["n"],), "int32", fill=-1),
        StateArray("hops", "the particles that hop at one test of the paper's schedule",
                   lambda c: (c["n"],), "int64"),
        StateArray("unit_static", "the paper's schedule on a box of whole unit squares: "
                   "particles at rest in each unit square (kept up to date)",
                   lambda c: (_hop_units(c),), "int32"),
        StateArray("unit_moving", "moving particles in each unit square, during a test "
                   "only (zero between tests)", lambda c: (_hop_units(c),), "int32"),
        StateArray("unit_vsum", "the sum of their velocities, during a test only",
                   lambda c: (_hop_units(c), c["dim"])),
    ),
))


# ---- restitution laws -------------------------------------------------------------------
def _needs_delta(name):
    def check(params, core):
        if not core["delta"] > 0:
            raise InputError(f"{name} needs delta > 0 (its velocity scale), got "
                             f"delta = {core['delta']!r}")
    return check


RESTITUTION_LAW = register(Effect(
    name="restitution_law",
    doc="Power-law restitution: 1 - r(u) = (1 - r) min(1, (u / delta)^chi) for the normal "
        "approach speed u (the paper's Conclusion: 1 - r(v) = g(v / delta) with "
        "g(x) ~ x^chi); chi -> infinity is the step at delta.",
    params=(Param("chi", 0.2, "1", "exponent of 1 - r(u) below delta", lo=0.0,
                  lo_open=True),),
    flags_off={"LAW": "step"},
    flag_values={"LAW": ("power",)},
    flags=lambda p: {"LAW": "power"},
    float_slots={"chi": lambda p, core: p["chi"]},
    check=_needs_delta("restitution_law"),
))


# Mueller & Poeschel, PRE 84, 021302 (2011): the coefficient of normal restitution of
# viscoelastic spheres (Hertz contact with dissipation, delayed recovery included) as a
# Pade approximant in x = (u / u*)^(1/10), u* = beta^-5, valid for all impact speeds:
# eps(x) = (1 + a1 x + a2 x^2 + a3 x^3) / (1 + b1 x + ... + b6 x^6). Its expansion
# reproduces the series 1 - C1 x^2 + C2 x^4 + ... (C1 = 1.1534, C2 = 0.79827; Ramirez et
# al., PRE 60, 4465, 1999). How close it comes to a direct integration of the contact
# model: docs/effects.md, "Viscoelastic restitution" (checked in tests/test_effects.py).
VISCO_PADE = {"VISCO_A1": 1.07232, "VISCO_A2": 0.574198, "VISCO_A3": 0.141552,
              "VISCO_B1": 1.07232, "VISCO_B2": 1.72765, "VISCO_B3": 1.37842,
              "VISCO_B4": 1.19449, "VISCO_B5": 0.467273, "VISCO_B6": 0.235585}


def viscoelastic_restitution(x):
    """eps(x) of Mueller & Poeschel (2011), x = (u / u*)^(1/10) >= 0 (broadcasts).
    The kernel evaluates the same expression with the same constants."""
    c = VISCO_PADE
    x = np.asarray(x, dtype=float)
    num = 1.0 + x * (c["VISCO_A1"] + x * (c["VISCO_A2"] + x * c["VISCO_A3"]))
    den = 1.0 + x * (c["VISCO_B1"] + x * (c["VISCO_B2"] + x * (c["VISCO_B3"] + x * (
        c["VISCO_B4"] + x * (c["VISCO_B5"] + x * c["VISCO_B6"])))))
    return num / den


def viscoelastic_scale(restitution, v_ref):
    """The velocity scale u* at which the law gives r(v_ref) = restitution (0 < r < 1):
    u* = v_ref / x^10 with eps(x) = restitution (eps falls monotonically from 1 to 0)."""
    from scipy.optimize import brentq

    x = brentq(lambda s: float(viscoelastic_restitution(s)) - restitution, 0.0, 1e4,
               xtol=1e-15, rtol=1e-15)
    return v_ref / x ** 10


def _visco_check(params, core):
    r = core["restitution"]
    if not (0.0 < r < 1.0):
        raise InputError(f"viscoelastic: restitution is r(v_ref) and must lie in (0, 1), "
                         f"got {r!r}")


VISCOELASTIC = register(Effect(
    name="viscoelastic",
    doc="Viscoelastic spheres: r(u) = eps((u / u*)^(1/10)) (Brilliantov, Spahn, Hertzsch "
        "& Poeschel 1996; the resummed form of Mueller & Poeschel 2011, valid for all "
        "impact speeds, 0 < r <= 1, r -> 1 as u -> 0 like 1 - 1.153 (u/u*)^(1/5)). The "
        "scene's `restitution` is r at the speed `v_ref`, which fixes u*. Collisions with "
        "u <= delta stay elastic (delta = 0: none), a floor against inelastic collapse.",
    params=(Param("v_ref", 1.0, "velocity (unit of v0)",
                  "impact speed at which r equals the scene's restitution", lo=0.0,
                  lo_open=True),),
    flags_off={"LAW": "step"},
    flag_values={"LAW": ("viscoelastic",)},
    flags=lambda p: {"LAW": "viscoelastic"},
    float_slots={"inv_scale": lambda p, core: 1.0 / viscoelastic_scale(
        core["restitution"], p["v_ref"])},
    check=_visco_check,
    constants=VISCO_PADE,
))


# ---- several impulse points -------------------------------------------------------------
def _points_check(params, core):
    pts = params["points"]
    if not pts:
        raise InputError("effects.impulse_points.points must name at least one point")
    for p in pts:
        if len(p) != core["dim"]:
            raise InputError(f"effects.impulse_points.points: each point needs {core['dim']} "
                             f"coordinates (fractions of the box in [0, 1)), got {list(p)}")


IMPULSE_POINTS = register(Effect(
    name="impulse_points",
    doc="Several impulses at once: the scene's impulse is placed at each point (given as "
        "fractions of the box); the single-shock observables then refer to the mean of "
        "the points, and radius_each / moving_each / fronts_met follow each shock.",
    params=(Param("points", (), "fractions of the box", "impulse positions",
                  kind="points", level="scene"),),
    level="scene",
    check=_points_check,
))


# ---- the radial-momentum budget (a measurement compiled into the kernel) ----------------
# its accumulators (kernel constants B_<NAME>, indices into its array "sums"): terms of
# P_r = sum over moving particles of m v.r_hat (r_hat from the centre, minimum image);
# each sum carries its Kahan compensation (_C). FRONT = the largest radius of any
# collision so far.
BUDGET_SUMS = ("P0", "FLIGHT_CORE", "FLIGHT_CORE_C", "FLIGHT_SHELL", "FLIGHT_SHELL_C",
               "COLL_CORE", "COLL_CORE_C", "COLL_SHELL", "COLL_SHELL_C", "REMOVED",
               "REMOVED_C", "FRONT", "MIN_FLIGHT", "MIN_COLL")


def momentum_budget_readout(engine, t=None) -> dict:
    """The radial-momentum budget at absolute time t (default now; engine time unit),
    in mass * velocity: P (sum over live moving particles of m v.r_hat), P0 (at t = 0),
    flight_core/flight_shell (completed free flights), flight_open (the flights under
    way, from their start to t), collision_core/collision_shell, removed, r_front
    (diameters) and r_split, and the most negative single flight and collision terms
    seen (>= 0 up to round-off: P_r can only grow).
    P - P0 = flight_core + flight_shell + flight_open + collisions + removed; every term
    but flight_open only grows. (``engine.readout("momentum_budget", t)``.)"""
    s, k = engine._state, engine._k
    sums = engine.effect_array("momentum_budget", "sums")
    u0 = engine.effect_array("momentum_budget", "u0")
    b = {name: float(sums[i]) for i, name in enumerate(BUDGET_SUMS)}
    t = engine.time if t is None else float(t)
    d = engine.dim
    F = s.p.F
    ids = engine.live_moving_internal()
    # the kernel's own flight formulas (a substrate bends a flight's speed)
    x = k.positions_at(F, s.prm, s.clock, engine.box, t, False)[ids]
    v = k.velocities_at(F, s.prm, s.clock, t)[ids]
    x = x - np.array([s.prm[k.P_MOMENTUM_BUDGET_C0 + j] for j in range(d)])
    x -= engine.box * np.round(x / engine.box)
    r = np.sqrt(np.sum(x * x, axis=1))
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(r > 0, np.sum(v * x, axis=1) / r, 0.0)
    if engine.has_column("INV_MASS"):
        inv, col = engine._column_at("INV_MASS")
        u = u / inv[ids, col]                     # the kernel books m v.r_hat
    split = s.prm[k.P_MOMENTUM_BUDGET_SHELL] * b["FRONT"]
    return {"P": float(np.sum(u)), "P0": b["P0"],
            "flight_core": b["FLIGHT_CORE"], "flight_shell": b["FLIGHT_SHELL"],
            "flight_open": float(np.sum(u - u0[ids])),
            "collision_core": b["COLL_CORE"], "collision_shell": b["COLL_SHELL"],
            "removed": b["REMOVED"], "r_front": b["FRONT"], "r_split": float(split),
            "min_flight_term": b["MIN_FLIGHT"], "min_collision_term": b["MIN_COLL"]}


def _budget_check(params, core):
    if len(params["centre"]) != core["dim"]:
        raise InputError(f"momentum_budget.centre needs {core['dim']} coordinates, got "
                         f"{list(params['centre'])}")
    if core.get("walls"):
        raise InputError("the radial-momentum budget is defined for a periodic box")


MOMENTUM_BUDGET = register(Effect(
    name="momentum_budget",
    doc="Not an effect of the physics but a measurement that lives in the kernel: the "
        "exact budget of the radial momentum P_r = sum over moving particles of v.r_hat "
        "(r_hat from `centre`, minimum image): every free flight adds "
        "v.r_hat(end) - v.r_hat(start) = int |v_perp|^2 / r dt >= 0, every collision "
        "J n.(r_hat_j - r_hat_i) >= 0, every removal -v.r_hat. Each term is booked to "
        "the core (r < shell_fraction * r_front) or the shell, r_front the largest "
        "radius of any collision so far (a flight by its end point, a collision by the "
        "pair's mean radius). Compiled in when a scene records a budget observable "
        "(sim.observables), absent otherwise.",
    params=(Param("centre", None, "diameters", "the impulse point", kind="vector",
                  level="engine"),
            Param("shell_fraction", 0.8, "1", "core/shell split as a fraction of r_front",
                  lo=0.0, hi=1.0, lo_open=True, hi_open=True, level="engine")),
    level="engine",
    flags_off={"BUDGET": False},
    flags=lambda p: {"BUDGET": True},
    float_slots={"c0": lambda p, core: p["centre"][0],
                 "c1": lambda p, core: p["centre"][1] if len(p["centre"]) > 1 else 0.0,
                 "c2": lambda p, core: p["centre"][2] if len(p["centre"]) > 2 else 0.0,
                 "shell": lambda p, core: p["shell_fraction"]},
    check=_budget_check,
    constants={f"B_{name}": i for i, name in enumerate(BUDGET_SUMS)},
    arrays=(
        StateArray("u0", "each particle's m v.r_hat at the start of its current free "
                   "flight", lambda c: (c["n"],)),
        StateArray("sums", "the accumulators BUDGET_SUMS", lambda c: (len(BUDGET_SUMS),)),
    ),
    readout={"momentum_budget": momentum_budget_readout},
))


# ---- particle sizes and masses ----------------------------------------------------------
def _mean_d_power(p, dim):
    """<d^dim> of the size distribution (number-mean diameter 1)."""
    kind = p["distribution"]
    if kind == "bidisperse":
        f, ratio = p["fraction"], p["ratio"]
        small = 1.0 / ((1.0 - f) + f * ratio)
        return (1.0 - f) * small ** dim + f * (ratio * small) ** dim
    w = p["width"]
    if kind == "uniform":
        if w == 0.0:
            return 1.0
        return ((1.0 + w) ** (dim + 1) - (1.0 - w) ** (dim + 1)) / (2.0 * w * (dim + 1))
    mu = -0.5 * w * w                           # lognormal with mean 1
    return math.exp(dim * mu + 0.5 * (dim * w) ** 2)


def _sizes_count(p, dim, box, phi):
    from .initial import particle_volume

    return int(round(phi * box ** dim / (particle_volume(dim) * _mean_d_power(p, dim))))


def _sizes_draw(p, dim, n, rng):
    """n diameters of the distribution, largest first (random sequential addition
    packs large particles first, which reaches higher packing fractions)."""
    kind = p["distribution"]
    if kind == "bidisperse":
        f, ratio = p["fraction"], p["ratio"]
        small = 1.0 / ((1.0 - f) + f * ratio)
        n_large = int(round(f * n))
        d = np.r_[np.full(n_large, ratio * small), np.full(n - n_large, small)]
    elif kind == "uniform":
        d = 1.0 + p["width"] * (2.0 * rng.random(n) - 1.0)
    else:
        w = p["width"]
        z = rng.standard_normal(n)
        while np.any(np.abs(z) > 3.0):          # truncated at 3 standard deviations
            bad = np.abs(z) > 3.0
            z[bad] = rng.standard_normal(int(bad.sum()))
        d = np.exp(-0.5 * w * w + w * z)
    return np.sort(d)[::-1].copy()


def _sizes_check(params, core):
    if params.get("distribution") == "uniform" and params["width"] >= 1.0:
        raise InputError("sizes.width must be < 1 for the uniform distribution (diameters "
                         "1 - width .. 1 + width)")


def _positive_array(a, n, name):
    a = np.asarray(a, dtype=np.float64)
    if a.shape != (n,):
        raise InputError(f"effects.sizes.{name} must have shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise InputError(f"effects.sizes.{name} must be finite and > 0")
    return a


def sizes_masses(params, n, dim):
    """(diameters, masses) (N,) of the sizes effect's engine-level parameters: masses
    as given, else diameter^mass_exponent ("auto": dim, mass proportional to volume)."""
    d = _positive_array(params["diameters"], n, "diameters")
    m = params.get("masses")
    if m is None or (isinstance(m, str) and m == "optional"):
        e = params.get("mass_exponent", "auto")
        e = dim if e == "auto" else e
        return d, d ** e
    return d, _positive_array(m, n, "masses")


SIZES = register(Effect(
    name="sizes",
    doc="Particles of several sizes and masses. Lengths stay in units of the number-mean "
        "diameter (1); masses in units of the mass of a particle of diameter 1, "
        "proportional to diameter^mass_exponent ('auto': dim, i.e. to the volume). "
        "distribution: 'bidisperse' (two species, diameter ratio `ratio` >= 1, number "
        "fraction `fraction` of the large ones), 'uniform' (diameters uniform in "
        "1 +- width) or 'lognormal' (ln d normal with standard deviation `width`, mean "
        "diameter 1, truncated at 3 standard deviations). The impulse particles have "
        "diameter 1 and mass 1. Pairs touch at r_i + r_j, walls at each radius, cells are "
        "as wide as the largest particle; the collision keeps the scene's restitution "
        "rule (normal speed against delta) with the impulse of unequal masses.",
    params=(
        Param("distribution", "bidisperse", "-", "size distribution", kind="choice",
              choices=("bidisperse", "uniform", "lognormal"), level="scene"),
        Param("ratio", 1.4, "1", "large over small diameter (bidisperse)", lo=1.0,
              level="scene"),
        Param("fraction", 0.5, "1", "number fraction of large particles (bidisperse)",
              lo=0.0, hi=1.0, level="scene"),
        Param("width", 0.1, "1", "half-width (uniform) or standard deviation of ln d "
              "(lognormal)", lo=0.0, hi=1.0, level="scene"),
        Param("mass_exponent", "auto", "1", "mass = diameter^mass_exponent ('auto': dim)",
              lo=0.0),
        Param("diameters", None, "diameters", "diameter of each particle",
              kind="per_particle", level="engine"),
        Param("masses", "optional", "mass of a unit-diameter particle",
              "mass of each particle (default: diameter^mass_exponent)",
              kind="per_particle", level="engine"),
    ),
    flags_off={"SIZES": False},
    flags=lambda p: {"SIZES": True},
    check=_sizes_check,
    columns=(
        Column("RADIUS", "radius (diameters)", hot=True,
               fill=lambda p, n, dim: 0.5 * sizes_masses(p, n, dim)[0]),
        Column("INV_MASS", "1 / mass",
               fill=lambda p, n, dim: 1.0 / sizes_masses(p, n, dim)[1]),
    ),
    conflicts=("hopping", "ambient"),
    count_for_phi=_sizes_count,
    draw_diameters=_sizes_draw,
))


# ---- spin: rough particles ----------------------------------------------------------------
def spin_inertia(params, dim) -> float:
    """The moment-of-inertia factor q (I = q m a^2, a the radius): as given, or for
    'auto' a uniform disk (1/2) in 2D, a uniform ball (2/5) in 3D."""
    q = params["inertia"]
    return (0.5 if dim == 2 else 0.4) if q == "auto" else float(q)


def _spin_fill(params, n, dim):
    w = params.get("omega", "optional")
    width = 1 if dim == 2 else 3
    if isinstance(w, str) and w == "optional":
        return np.zeros((n, width))
    a = np.asarray(w, dtype=np.float64)
    if a.size != n * width or a.shape not in ((n,), (n, width)):
        raise InputError(f"effects.spin.omega must have shape ({n},) in 2D or ({n}, 3) "
                         f"in 3D, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError("effects.spin.omega must be finite")
    return a.reshape(n, width)


SPIN = register(Effect(
    name="spin",
    doc="Rough particles (Walton 1993; Luding, Huthmann, McNamara & Zippelius 1998): "
        "each particle has an angular velocity (a scalar in 2D, a vector in 3D; radians "
        "per time unit) and a collision reverses the tangential velocity of the contact "
        "points by the factor -beta (beta = -1 smooth, 0 sticking contact, +1 perfectly "
        "rough), while the normal part follows the scene's restitution rule. Linear "
        "momentum and angular momentum about the contact point are conserved; energy "
        "is conserved for restitution 1 and beta = +-1. inertia: I = q m a^2 ('auto': "
        "1/2 for disks, 2/5 for spheres). The angular velocities start at 0 in a scene.",
    params=(
        Param("beta", 0.0, "1", "tangential restitution", lo=-1.0, hi=1.0),
        Param("inertia", "auto", "1", "moment-of-inertia factor q, I = q m a^2", lo=0.0,
              hi=1.0, lo_open=True),
        Param("omega", "optional", "radians per time unit",
              "initial angular velocity of each particle (default 0)",
              kind="per_particle", level="engine"),
    ),
    dims=(2, 3),
    flags_off={"SPIN": False},
    flags=lambda p: {"SPIN": True},
    float_slots={"beta": lambda p, core: p["beta"],
                 "inertia": lambda p, core: spin_inertia(p, core["dim"])},
    columns=(Column("OMEGA", "angular velocity", width=lambda dim: 1 if dim == 2 else 3,
                    fill=_spin_fill),),
    conflicts=("hopping", "ambient"),
    readout={"moments_of_inertia": lambda engine: engine._state.prm[
        engine._k.P_SPIN_INERTIA] * engine.masses * (0.5 * engine.diameters) ** 2},
))


# ---- a substrate: linear drag and Coulomb friction -------------------------------------
def _per_time_prepare(name, key):
    """A scene gives `key` per t_c; the engine runs in its own time unit, in which one
    t_c is initial.t_c long: a rate per t_c becomes rate / t_c per engine time unit."""
    def prepare(scene, initial, rng):
        value = scene.effects[name][key] / initial.t_c
        initial.engine_effects.setdefault(name, {})[key] = value
        return initial
    return prepare


def _drained_readout(effect):
    def readout(engine, t=None):
        """The energy (mass * velocity^2) the substrate has taken by absolute time t
        (default now; engine time unit): what the kernel booked at each particle's last
        event, plus the flights under way."""
        s, k, d = engine._state, engine._k, engine.dim
        t = engine.time if t is None else float(t)
        v_own = s.p.F[:, d:2 * d]
        v_now = k.velocities_at(s.p.F, s.prm, s.clock, t)
        e = 0.5 * (np.sum(v_own * v_own, axis=1) - np.sum(v_now * v_now, axis=1))
        if engine.has_column("INV_MASS"):
            inv, col = engine._column_at("INV_MASS")
            e = e / inv[:, col]
        booked = engine.effect_array(effect, "drained")
        return float(booked[0] - booked[1] + np.sum(e))
    return readout


_DRAINED = StateArray("drained", "the energy the substrate has taken (a Kahan sum and "
                      "its compensation)", lambda c: (2,))

DRAG = register(Effect(
    name="drag",
    doc="A substrate that drags: every moving particle feels dv/dt = -gamma v (one "
        "gamma for all, whatever their size or mass). Flights are exact: a particle moves "
        "by v (1 - exp(-gamma t)) / gamma in time t, so with one gamma for every particle "
        "pair contacts stay the roots of a quadratic in that path variable; speeds decay "
        "but never reach zero (a particle reaches at most v / gamma). The energy the "
        "substrate takes is the readout 'energy_drained'; in the radial-momentum budget "
        "the flights carry the substrate's loss. Angular velocities (spin) feel no "
        "substrate.",
    params=(Param("gamma", None, "1/time (1/t_c in a scene, 1/engine time unit at "
                  "the engine)", "drag rate", lo=0.0, lo_open=True),),
    flags_off={"SUBSTRATE": "none"},
    flag_values={"SUBSTRATE": ("drag",)},
    flags=lambda p: {"SUBSTRATE": "drag"},
    float_slots={"gamma": lambda p, core: p["gamma"]},
    prepare=_per_time_prepare("drag", "gamma"),
    arrays=(_DRAINED,),
    conflicts=("hopping", "friction"),
    readout={"energy_drained": _drained_readout("drag")},
))

FRICTION = register(Effect(
    name="friction",
    doc="A substrate with Coulomb (sliding) friction: every moving particle decelerates "
        "at mu_g = mu g along its velocity until it comes to rest (after t = v / mu_g, "
        "having slid v^2 / (2 mu_g)); a particle at rest stays at rest until it is hit "
        "(static friction holds it) and costs nothing, as the resting gas always does. "
        "Flights are exact: pair contacts are the first root of a quartic on each piece "
        "of the two flights (both sliding, then one of them at rest), and each sliding "
        "particle has a rest event. The energy the substrate takes is the readout "
        "'energy_drained'; in the radial-momentum budget the flights carry the "
        "substrate's loss. Angular velocities (spin) feel no substrate.",
    params=(Param("mu_g", None, "velocity/time (v0/t_c in a scene, the engine's units at "
                  "the engine)", "friction deceleration mu g", lo=0.0, lo_open=True),
            Param("rest_length", 1e-9, "diameters", "a particle that would slide less "
                  "than this after a collision is at rest (static friction holds it): "
                  "motions below any resolution, which would let a particle caged by "
                  "resting neighbours in contact collide without end", lo=0.0),
            Param("chatter", 1000, "collisions", "a particle in this many consecutive "
                  "collisions that each closed a gap below the collapse guard's (1e-12 "
                  "diameters) is pressed against its partner by friction: the pair stops "
                  "(static friction holds a sustained contact)", kind="int", lo=1)),
    flags_off={"SUBSTRATE": "none"},
    flag_values={"SUBSTRATE": ("coulomb",)},
    flags=lambda p: {"SUBSTRATE": "coulomb"},
    float_slots={"mu_g": lambda p, core: p["mu_g"],
                 "rest_speed2": lambda p, core: 2.0 * p["mu_g"] * p["rest_length"]},
    int_slots={"chatter": lambda p, core: p["chatter"]},
    counters=(("chatter_stops", "pairs stopped as a sustained contact (friction)"),),
    prepare=_per_time_prepare("friction", "mu_g"),
    arrays=(_DRAINED,),
    conflicts=("hopping", "drag"),
    readout={"energy_drained": _drained_readout("friction")},
))

seal_package_effects()       # entries registered after this come from outside the package
