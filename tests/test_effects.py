"""Optional effects of the simulator (paper Sec. "Effect of non-zero ambient temperature
and three dimensional rim", and the restitution laws of Sec. "Model for Simulation"):
ambient temperature (E/I particle types), hopping out of the plane, the power-law
restitution, 3D runs, and that an effect which is off is absent from the kernel.

Small versions run in the default suite; the longer measurements are under -m slow.
The values these runs gave, which set the asserted windows, are in docs/effects.md.
"""
import numpy as np
import pytest

from sim import Engine, Scene, build_system, run_scene
from sim.schedule import sample_times

QUICK = dict(name="fx", box=60.0, t_end=600.0, n_samples=15, seeds=(4,))



# ---- helpers ---------------------------------------------------------------------------
def radius_I(system, box):
    """Mean distance of the type-I particles (not removed) from the impulse point, with
    the minimum image, computed here independently of the 'radius_I' observable (in an
    ambient scene every particle moves, so 'radius' is the radius of the whole gas)."""
    view = system.engine.view
    sel = view.flag("type_I") & ~view.flag("removed")
    x = view.positions(wrap=False)[sel] - system.centre
    x -= box * np.round(x / box)
    return float(np.sqrt(np.sum(x * x, axis=1)).mean())


def n_type_I(engine):
    return int(np.count_nonzero(engine.view.flag("type_I")))


def radius_I_series(scene, seed):
    """R_I(t) at the scene's sample times (t in t_c)."""
    sy = build_system(scene, seed)
    ts = sample_times(scene)
    out = []
    for t in ts:
        sy.engine.run_until(t * sy.t_c)
        out.append(radius_I(sy, scene.box))
    return ts, np.array(out)


def crossover_time(t, ratio, threshold=0.8):
    """First time (log-interpolated) at which R_Lambda / R_0 falls below `threshold`."""
    below = np.nonzero(ratio < threshold)[0]
    if below.size == 0:
        return np.inf
    k = below[0]
    if k == 0:
        return t[0]
    f = (ratio[k - 1] - threshold) / (ratio[k - 1] - ratio[k])
    return float(np.exp(np.log(t[k - 1]) + f * (np.log(t[k]) - np.log(t[k - 1]))))


def _exponent(t, R, lo, hi):
    m = (t >= lo) & (t <= hi)
    return np.polyfit(np.log(t[m]), np.log(R[m]), 1)[0]


def _same_trajectory(a, b):
    """Bit for bit: positions, velocities and every particle's collisions."""
    assert np.array_equal(a.positions(), b.positions())
    assert np.array_equal(a.velocities, b.velocities)
    assert np.array_equal(a.particle_collisions, b.particle_collisions)


def _two_body(u, r, delta, chi=None, types=None, box=50.0):
    """Head-on pair along x with approach speed u; returns the outgoing relative speed
    and the engine after the collision."""
    pos = np.array([[10.0, 10.0], [12.0, 10.0]])
    vel = np.array([[0.5 * u, 0.0], [-0.5 * u, 0.0]])
    eff = {}
    if chi is not None:
        eff["restitution_law"] = {"chi": chi}
    if types is not None:
        eff["ambient"] = {"types": np.asarray(types)}
    e = Engine(pos, vel, box, restitution=r, delta=delta, effects=eff)
    e.run_until(2.0 / u)           # contact at t = 1/u; afterwards they separate by < 1
    assert e.collisions == 1
    v = e.velocities
    return v[1, 0] - v[0, 0], e


# ---- 1. ambient temperature --------------------------------------------------------------
def test_ambient_lambda_zero_is_bit_identical_to_plain_scene():
    plain = Scene(**QUICK)
    amb = plain.replace(effects={"ambient": {"lam": 0.0}})
    a, b = build_system(plain, 4), build_system(amb, 4)
    assert a.engine.config != b.engine.config
    assert b.engine.config.flags["TYPES"] and not a.engine.config.flags["TYPES"]
    for t in (50.0, 300.0):
        a.engine.run_until(t * a.t_c)
        b.engine.run_until(t * b.t_c)
        _same_trajectory(a.engine, b.engine)
    assert a.engine.counter("events") == b.engine.counter("events")
    # the flags differ by design: every moving particle is type I in the ambient run
    va, vb = a.engine.view, b.engine.view
    moving = va.flag("moving")
    assert np.array_equal(moving, vb.flag("moving"))
    assert np.array_equal(moving, vb.flag("type_I"))
    ra, rb = run_scene(plain), run_scene(amb)
    assert ra.series.keys() == rb.series.keys()
    for k in ra.series:
        assert np.array_equal(ra.series[k], rb.series[k]), k


def test_ambient_background_is_thermal():
    lam = 0.05
    scene = Scene(**{**QUICK, "box": 80.0}, effects={"ambient": {"lam": lam}})
    sy = build_system(scene, 4)
    e = sy.engine
    typ = e.view.flag("type_I")
    assert typ.sum() == 4 and np.all(typ[:4])
    v = e.velocities[~typ] / scene.v0
    n = len(v)
    # momentum: zero before relaxation (exactly, up to round-off), the few particles that
    # made room for the impulse carry away a little
    p = np.linalg.norm(v.sum(axis=0)) / (n * lam)
    assert p < 0.01, p
    v2 = np.mean(np.sum(v ** 2, axis=1))
    assert v2 / lam ** 2 == pytest.approx(1.0, rel=0.03)
    c = v[:, 0] - v[:, 0].mean()
    kurt = np.mean(c ** 4) / np.mean(c ** 2) ** 2
    assert abs(kurt - 3.0) < 0.4, kurt         # Maxwell: 3; sd ~ sqrt(24/n) ~ 0.1
    # the background particles that drifted onto the impulse sites are the ones removed:
    # the same seed without a thermal background keeps them all, and none that is left
    # overlaps an impulse particle
    plain = build_system(scene.replace(effects={"ambient": {"lam": 0.0}}), 4)
    removed = sy.info["ambient_removed_overlapping"]
    assert sy.n_particles == plain.n_particles - removed
    pos = e.positions().reshape(sy.n_particles, -1)
    d = pos[4:, None, :] - pos[None, :4, :]
    d -= scene.box * np.round(d / scene.box)
    assert np.sum(d ** 2, axis=2).min() >= 1.0 - 1e-9


def test_ambient_types_spread_and_elastic_energy_conservation():
    lam = 0.05
    scene = Scene(**QUICK, effects={"ambient": {"lam": lam}})
    sy = build_system(scene, 4)
    e = sy.engine
    counts = [n_type_I(e)]
    for t in (10.0, 50.0, 200.0):
        e.run_until(t * sy.t_c)
        counts.append(n_type_I(e))
    assert counts[0] == 4
    assert all(b >= a for a, b in zip(counts, counts[1:])) and counts[-1] > 100, counts
    # restitution 1: nothing is lost, I or E
    el = build_system(scene.replace(restitution=1.0), 4).engine
    e0 = 0.5 * np.sum(el.velocities ** 2)
    el.run_until(200.0 * sy.t_c)
    assert el.collisions > 10_000
    assert 0.5 * np.sum(el.velocities ** 2) == pytest.approx(e0, rel=1e-12)


def test_ambient_collision_rules_two_body():
    """E-E elastic even above delta; E-I inelastic and the E becomes I; I-I inelastic."""
    u, r, delta = 1.0, 0.1, 1e-4
    out, e = _two_body(u, r, delta, types=[0, 0])
    assert out == pytest.approx(u, rel=1e-12)
    assert n_type_I(e) == 0
    assert e.counter("delta_rule") == 0
    for types in ([1, 0], [0, 1], [1, 1]):
        out, e = _two_body(u, r, delta, types=types)
        assert out == pytest.approx(r * u, rel=1e-12)
        assert n_type_I(e) == 2
    out, e = _two_body(1e-5, r, delta, types=[1, 0])     # I involved, below delta
    assert out == pytest.approx(1e-5, rel=1e-12)
    assert e.counter("delta_rule") == 1


def test_ambient_crossover_ordering_small():
    """R_I(t) / R_0(t) falls below 0.8 earlier for larger Lambda (box 70, seeds 1, 2,
    t <= 160 t_c). The small run cannot resolve the exponent: it asserts the ordering and
    a generous slope window; the slow test measures the exponent (the values:
    docs/effects.md, "Ambient temperature", the small test)."""
    base = Scene(name="amb-x", box=70.0, t_end=160.0, n_samples=30, seeds=(1, 2),
                 effects={"ambient": {"lam": 0.0}})
    ts, R0 = _mean_RI(base)
    lams = (0.2, 0.1)
    tx = [crossover_time(ts, _mean_RI(base.replace(effects={"ambient": {"lam": l}}))[1] / R0)
          for l in lams]
    print("t_x", tx)
    assert tx[0] < tx[1] < np.inf, tx
    slope = np.log(tx[1] / tx[0]) / np.log(lams[1] / lams[0])
    assert -2.5 < slope < -0.8, (tx, slope)


def _mean_RI(scene):
    rows = []
    for s in scene.seeds:
        ts, R = radius_I_series(scene, s)
        rows.append(R)
    return ts, np.mean(rows, axis=0)


@pytest.mark.slow
def test_ambient_crossover_exponent_large():
    """The slope of ln t_x against ln Lambda (box 100, seeds 1, 2, t <= 3000 t_c, 40
    samples, Lambda = 0.2 ... 0.025) within 0.4 of the theory's -3/2 (t_x ~
    Lambda^(-3/2)); the small box keeps it above -3/2 (the values and the cost:
    docs/effects.md, "Ambient temperature", the slow test)."""
    base = Scene(name="amb-x", box=100.0, t_end=3000.0, n_samples=40, seeds=(1, 2),
                 effects={"ambient": {"lam": 0.0}})
    ts, R0 = _mean_RI(base)
    lams = (0.2, 0.1, 0.05, 0.025)
    tx = [crossover_time(ts, _mean_RI(base.replace(effects={"ambient": {"lam": l}}))[1] / R0)
          for l in lams]
    slope = np.polyfit(np.log(lams), np.log(tx), 1)[0]
    print("t_x", tx, "slope", slope)
    assert abs(slope + 1.5) < 0.4, (tx, slope)


# ---- 2. hopping ----------------------------------------------------------------------------
def test_hopping_that_never_removes_is_bit_identical():
    plain = Scene(**QUICK)
    hop = plain.replace(effects={"hopping": {"kappa": 1e9, "every": 10}})
    a, b = build_system(plain, 4), build_system(hop, 4)
    for t in (50.0, 600.0):
        a.engine.run_until(t * a.t_c)
        b.engine.run_until(t * b.t_c)
        _same_trajectory(a.engine, b.engine)
    assert b.engine.counter("removed") == 0
    assert b.engine.counter("hop_tests") == b.engine.collisions // 10 > 100
    assert a.engine.counter("hop_tests") == 0


HOP = dict(name="hop", box=100.0, phi=0.4, t_end=1500.0, n_samples=30, seeds=(1,),
           observables=("radius", "moving", "removed"))


def _hopping_engine(box, boundary="periodic", t=400.0, every=100, kappa=0.2):
    s = Scene(name="hopgrid", box=box, phi=0.4, t_end=t, seeds=(1,), boundary=boundary,
              effects={"hopping": {"kappa": kappa, "every": every}})
    system = build_system(s, 1)
    system.engine.run_until(t * system.t_c)
    return system.engine


def _unit_counts(eng, side, select):
    """Particles (engine order) of `select` per unit square floor(x), independently of
    the kernel: the grid that the paper's schedule keeps."""
    k, S = eng._k, eng._state
    t = S.clock[k.CLOCK_T]
    F = S.p.F
    x = F[:, :2] + F[:, 2:4] * (t - F[:, k.T_COL])[:, None]
    g = np.floor(x).astype(np.int64)
    g = np.clip(g, 0, side - 1) if eng.walls else g % side
    return np.bincount((g[:, 1] * side + g[:, 0])[select], minlength=side * side)


@pytest.mark.parametrize("box,boundary,t,edge", [(100.0, "periodic", 400.0, False),
                                                 (60.5, "walls", 400.0, False),
                                                 (30.0, "periodic", 3000.0, True),
                                                 (24.5, "walls", 3000.0, True)])
def test_the_hopping_grid_gives_the_scans_answers_on_a_real_state(box, boundary, t, edge):
    """The paper's schedule tests every moving particle at once from a grid of unit
    squares (sim.core.kernel_template.hopping_test_grid); the per-particle scan of the
    25 cells around each (hop_decide) is the definition. Same answers for every moving
    particle of a state with a dense shell (built with nobody removed), at four
    thresholds (a negative one, outside the physical range, makes every particle with
    enough neighbours hop), with a check that many reach the velocity criterion and
    that both answers occur. In the small boxes the gas has reached the periodic seam or
    the walls (edge: moving particles within a diameter of them)."""
    eng = _hopping_engine(box, boundary, t=t, kappa=1e9)   # none removed: a dense shell
    k, S = eng._k, eng._state
    side = int(np.ceil(box))
    static = eng.effect_array("hopping", "unit_static")
    assert static.shape == (side * side,)
    removed = (S.p.I[:, k.I_FC] & k.FL_REMOVED) != 0
    moving = np.zeros(eng.n, bool)
    moving[S.l.moving[:S.cnt[k.C_MOVING]]] = True
    # the kept counts of the particles at rest
    assert np.array_equal(static, _unit_counts(eng, side, ~moving & ~removed))
    assert not eng.effect_array("hopping", "unit_moving").any()        # between tests
    assert not eng.effect_array("hopping", "unit_vsum").any()
    alive = np.flatnonzero(moving & (eng.effect_array("hopping", "rank") >= 0))
    assert len(alive) > min(500, 0.5 * eng.n) and eng.counter("removed") == 0
    if edge:
        x = eng.positions()[eng._order[alive]]
        assert np.sum((x < 1.0) | (x > box - 1.0)) > 20
    # particles with >= 8 others in the 3x3 unit squares around theirs
    counts = _unit_counts(eng, side, ~removed)
    g = np.floor(S.p.F[alive, :2] + S.p.F[alive, 2:4]
                 * (S.clock[k.CLOCK_T] - S.p.F[alive, k.T_COL])[:, None]).astype(np.int64)
    near = np.zeros(len(alive), np.int64)
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            gx, gy = g[:, 0] + dx, g[:, 1] + dy
            ok = ((gx >= 0) & (gx < side) & (gy >= 0) & (gy < side) if eng.walls
                  else np.ones(len(alive), bool))
            near[ok] += counts[(gy % side) * side + gx % side][ok]
    dense = int(np.count_nonzero(near - 1 >= 8))
    assert dense > (50 if not edge else 10)
    sizes = []
    for kappa in (-10.0, 0.0, 0.2, 1.0):
        S.prm[k.P_HOPPING_KAPPA] = kappa
        nd = k.hopping_test_grid(S)
        grid = set(eng.effect_array("hopping", "hops")[:nd].tolist())
        assert not eng.effect_array("hopping", "unit_moving").any()
        assert not eng.effect_array("hopping", "unit_vsum").any()
        scan = {int(i) for i in alive if k.hop_decide(S, i)}
        assert grid == scan, (kappa, len(grid), len(scan))
        sizes.append(len(scan))
    assert sizes[0] > (50 if not edge else 10) and 0 < sizes[2] < sizes[0] <= dense, \
        (sizes, dense)


def test_the_hopping_grid_and_the_scan_make_the_same_run(monkeypatch):
    """The whole run is bit for bit the one the scan makes (the scan path forced by
    giving the engine no grid), removals included."""
    import sim.effects as effects_mod
    a = _hopping_engine(100.0, t=600.0)
    monkeypatch.setattr(effects_mod, "hop_unit_side", lambda box, walls, scope: 0)
    b = _hopping_engine(100.0, t=600.0)
    assert a.effect_array("hopping", "unit_static").size > 0
    assert b.effect_array("hopping", "unit_static").size == 0
    assert a.counter("removed") > 50
    assert a.counter("removed") == b.counter("removed")
    assert np.array_equal(a.removed_ids, b.removed_ids)
    _same_trajectory(a, b)


@pytest.mark.parametrize("scope,every", [("system", 100), ("particle", 1)])
def test_hopping_removes_and_slows_the_late_growth(scope, every):
    """kappa = 0.2: particles are removed and the late exponent falls below the plain
    scene's (measured numbers in docs/effects.md), with either test schedule."""
    plain = Scene(**HOP)
    hop = plain.replace(effects={"hopping": {"kappa": 0.2, "every": every, "scope": scope}})
    rp, rh = run_scene(plain), run_scene(hop)
    assert rp.series["removed"][-1] == 0
    assert rh.series["removed"][-1] > 50
    assert np.all(np.diff(rh.series["removed"]) >= 0)
    lo, hi = 100.0, 1500.0
    assert rp.series["radius"][-1] < plain.box / 3
    ap = _exponent(rp.t, rp.series["radius"], lo, hi)
    ah = _exponent(rh.t, rh.series["radius"], lo, hi)
    assert ah < ap - 0.01, (ap, ah)


def _late_hopping_slope(box, t_end, lo):
    """Local exponent of R on [lo, t_end] for the paper's hopping model and schedule
    (kappa = 0.2, all moving particles tested every 100 collisions), v0 = 10, seed 1."""
    s = Scene(name="hop_paper", box=box, phi=0.2, v0=10.0, restitution=0.1, delta=1e-4,
              t_end=t_end, n_samples=41, seeds=(1,), observables=("radius", "removed"),
              effects={"hopping": {"kappa": 0.2, "every": 100, "scope": "system"}})
    r = run_scene(s)
    assert r.series["radius"][-1] < 0.4 * box            # not yet near the periodic images
    return _exponent(r.t, r.series["radius"], lo, t_end), r.series["removed"][-1]


def test_hopping_with_the_papers_schedule_falls_well_below_one_third():
    """The small version of the paper's t^0.18 (L = 400, to 1e5 t_c; the paper-scale
    run is the slow test below and Fig. 8 in docs/paper.md)."""
    slope, removed = _late_hopping_slope(400.0, 1e5, 2e4)
    assert removed > 2000
    assert slope < 0.24, slope                              # plain: 0.34 here


@pytest.mark.slow
def test_hopping_with_the_papers_schedule_reaches_the_papers_exponent():
    """L = 1000, v0 = 10, to 1e6 t_c (about 30 s): the local exponent over the last
    decade is the paper's 0.18 or below (measured 0.16-0.17, docs/effects.md)."""
    slope, removed = _late_hopping_slope(1000.0, 1e6, 1e5)
    assert removed > 8000
    assert 0.12 < slope < 0.2, slope


def test_hopping_every_50_vs_100_close():
    base = Scene(**HOP).replace(effects={"hopping": {"kappa": 0.2, "every": 100}})
    r100 = run_scene(base)
    r50 = run_scene(base.replace(effects={"hopping": {"kappa": 0.2, "every": 50}}))
    rel = np.abs(r50.series["radius"] / r100.series["radius"] - 1)
    assert rel.max() < 0.03, rel.max()


# ---- 3. restitution laws ---------------------------------------------------------------------
@pytest.mark.parametrize("chi", [0.2, 0.5, 1.0])
def test_power_law_restitution_two_body(chi):
    r, delta = 0.1, 1e-2
    for u in (1e-4, 1e-3, 3e-3, 1e-2 * 0.999, 1e-2 * 1.001, 0.1, 1.0):
        out, e = _two_body(u, r, delta, chi=chi)
        expect = 1.0 - (1.0 - r) * min(1.0, (u / delta) ** chi)
        assert out == pytest.approx(expect * u, rel=1e-12), (u, out / u, expect)
        assert e.config.flags["LAW"] == "power"
        assert e.counter("delta_rule") == 0


def test_step_law_two_body():
    r, delta = 0.1, 1e-2
    for u, rr in ((1e-3, 1.0), (0.999e-2, 1.0), (1.001e-2, r), (1.0, r)):
        out, e = _two_body(u, r, delta)
        assert e.config.flags["LAW"] == "step"
        assert out == pytest.approx(rr * u, rel=1e-12), (u, out / u)
        assert e.counter("delta_rule") == (1 if rr == 1.0 else 0)


def test_power_law_scene_runs():
    s = Scene(**QUICK, effects={"restitution_law": {"chi": 0.2}})
    res = run_scene(s)
    assert build_system(s, 4).engine.config.flags["LAW"] == "power"
    assert res.series["radius"][-1] > res.series["radius"][0]
    assert np.all(np.diff(res.series["energy"]) <= 1e-15)


# ---- 4. three dimensions -----------------------------------------------------------------------
D3 = dict(name="d3", dim=3, box=50.0, t_end=1000.0, n_samples=20, seeds=(2,),
          observables=("radius", "moving", "radial_momentum", "energy", "collisions"))


def test_3d_scene_grows_with_radial_momentum_plateau():
    """Box 50, seed 2, r = 0.1, delta = 1e-4: over t = 100..1000 t_c the radial momentum
    grows far slower than the elastic t^0.5 (nearly constant) and R as t^(1/(d+1)) = t^(1/4),
    the momentum-conserving law in 3D (the exponents measured: docs/effects.md, "Three
    dimensions")."""
    res = run_scene(Scene(**D3))
    R, p, t = res.series["radius"], res.series["radial_momentum"], res.t
    assert np.all(np.diff(R[t >= 3]) > 0)
    assert R[-1] < D3["box"] / 3
    m = t >= 100
    slope = np.polyfit(np.log(t[m]), np.log(p[m]), 1)[0]
    assert 0 <= slope < 0.15, slope
    alpha = _exponent(t, R, 100, 1000)
    assert abs(alpha - 0.25) < 0.03, alpha


def test_3d_elastic_energy_conserved():
    s = Scene(**{**D3, "t_end": 100.0}, restitution=1.0, delta=0.0)
    sy = build_system(s, 2)
    e0 = 0.5 * np.sum(sy.engine.velocities ** 2)
    sy.engine.run_until(100.0 * sy.t_c)
    assert sy.engine.collisions > 10_000
    assert 0.5 * np.sum(sy.engine.velocities ** 2) == pytest.approx(e0, rel=1e-12)
    assert sy.engine.config.dim == 3


# ---- 5. effects cost nothing when off -------------------------------------------------------------
def test_effects_off_are_not_compiled_in():
    from sim.core.build import load_kernels
    plain = build_system(Scene(**QUICK), 4).engine
    hop = build_system(Scene(**QUICK, effects={"hopping": {"kappa": 0.2}}), 4).engine
    amb = build_system(Scene(**QUICK, effects={"ambient": {"lam": 0.0}}), 4).engine
    law = build_system(Scene(**QUICK, effects={"restitution_law": {"chi": 0.2}}), 4).engine
    mods = [load_kernels(m.config) for m in (plain, hop, amb, law)]
    assert len({id(m) for m in mods}) == 4           # one compiled module each
    k_plain, k_hop, k_amb, k_law = mods
    # the flags are compile-time constants of each module
    assert k_plain.HOPPING is False and k_plain.TYPES is False and k_plain.LAW == k_plain.LAW_STEP
    assert k_hop.HOPPING is True and k_hop.TYPES is False
    assert k_amb.TYPES is True and k_amb.HOPPING is False
    assert k_law.LAW == k_law.LAW_POWER and not k_law.HOPPING and not k_law.TYPES
    # same configuration, same module
    assert load_kernels(build_system(Scene(**QUICK), 5).engine.config) is k_plain


def test_radius_I_observable_matches_direct_computation():
    from sim.observables import measure
    scene = Scene(**{**QUICK, "box": 60.0}, effects={"ambient": {"lam": 0.05}},
                  observables=("radius_I", "count_I", "radius"))
    sy = build_system(scene, 4)
    sy.engine.run_until(100 * sy.t_c)
    obs = measure(sy.engine.view, sy.engine.time, sy.centre, scene.observables)
    assert obs["count_I"] == n_type_I(sy.engine) > 4
    assert obs["radius_I"] == pytest.approx(radius_I(sy, scene.box), rel=1e-12)
    assert obs["radius"] > obs["radius_I"]      # the whole thermal gas moves


# ---- 6. viscoelastic restitution ------------------------------------------------------------
# x = (u / u*)^(1/10): r from the Pade form of Mueller & Poeschel, PRE 84, 021302 (2011)
# (7 digits), and from a direct integration of the viscoelastic contact model with delayed
# recovery (Hertz + dissipation, Brilliantov et al. 1996; scipy DOP853, rtol 1e-12, made
# for this project: the literature tabulates no values).
VISCO_TABLE = [  # x, Pade, direct integration
    (0.1, 0.9885474, 0.9885474), (0.251189, 0.9305134, 0.9305136),
    (0.398107, 0.8374015, 0.8374016), (0.630957, 0.6553162, 0.6553096),
    (0.794328, 0.5295301, 0.5294996), (1.0, 0.3940324, 0.3939306),
    (1.258925, 0.2672663, 0.2670184), (1.584893, 0.1652745, 0.1648290),
    (1.995262, 0.0941900, 0.0935791), (3.162278, 0.0257179, 0.0250957),
]


def _visco_kernel():
    from sim.core.build import KernelConfig, load_kernels
    return load_kernels(KernelConfig(dim=2, flags={"LAW": "viscoelastic"}))


def _visco_r(k, u, inv_scale, delta=0.0):
    prm = np.zeros(k.NP)
    prm[k.P_R], prm[k.P_DELTA], prm[k.P_VISCOELASTIC_INV_SCALE] = 0.5, delta, inv_scale
    return k.restitution(u, 1, 1, prm)


def test_viscoelastic_law_matches_the_published_values():
    from sim.effects import viscoelastic_restitution
    k = _visco_kernel()
    for x, pade, direct in VISCO_TABLE:
        u = x ** 10                          # u* = 1
        r = _visco_r(k, u, 1.0)
        assert r == pytest.approx(pade, abs=6e-7), x
        assert abs(r - direct) < 7e-4, x     # the Pade form's accuracy (ibid.)
        assert r == pytest.approx(float(viscoelastic_restitution(x)), rel=1e-15)
    # the series of Ramirez et al. (1999): 1 - r = C1 x^2 - C2 x^4 + ..., C1 = 1.15345
    x = 1e-3
    assert (1 - _visco_r(k, x ** 10, 1.0)) / x ** 2 == pytest.approx(1.15345, rel=1e-5)


def test_viscoelastic_law_stays_in_zero_one_and_falls_monotonically():
    k = _visco_kernel()
    u = np.geomspace(1e-300, 1e300, 4001)
    r = np.array([_visco_r(k, v, 1.0) for v in u])
    assert np.all((r > 0) & (r <= 1))
    assert np.all(np.diff(r) <= 2.3e-16)      # falls, up to one ulp of 1 near u = 0
    assert _visco_r(k, 1e-4, 1.0, delta=1e-3) == 1.0          # elastic at or below delta


def test_viscoelastic_calibration_and_two_body_collision():
    """The scene's restitution is r(v_ref): a head-on pair at v_ref leaves with r v_ref,
    and at other speeds with the law's r(u)."""
    from sim.effects import viscoelastic_restitution, viscoelastic_scale
    r, v_ref = 0.1, 1.0
    u_star = viscoelastic_scale(r, v_ref)
    assert float(viscoelastic_restitution((v_ref / u_star) ** 0.1)) == pytest.approx(r, rel=1e-13)
    for u in (1e-6, 1e-3, 0.1, 1.0, 30.0):
        pos = np.array([[10.0, 10.0], [12.0, 10.0]])
        vel = np.array([[0.5 * u, 0.0], [-0.5 * u, 0.0]])
        e = Engine(pos, vel, 50.0, restitution=r, delta=0.0,
                   effects={"viscoelastic": {"v_ref": v_ref}})
        e.run_until(2.0 / u)
        assert e.collisions == 1
        out = e.velocities[1, 0] - e.velocities[0, 0]
        expect = float(viscoelastic_restitution((u / u_star) ** 0.1))
        assert out == pytest.approx(expect * u, rel=1e-12), u


def test_viscoelastic_is_one_registry_entry_with_its_checks():
    with pytest.raises(ValueError, match="both set the kernel flag LAW"):
        Scene(**QUICK, effects={"viscoelastic": {}, "restitution_law": {"chi": 0.2}})
    with pytest.raises(ValueError, match="restitution is r\\(v_ref\\)"):
        Scene(**QUICK, restitution=1.0, effects={"viscoelastic": {}})
    with pytest.raises(ValueError, match="v_ref must be"):
        Scene(**QUICK, effects={"viscoelastic": {"v_ref": -1.0}})
    with pytest.raises(ValueError, match="v_ref must be"):      # the engine checks alike
        Engine(np.array([[1.0, 1.0]]), np.zeros((1, 2)), 10.0, restitution=0.5,
               effects={"viscoelastic": {"v_ref": float("nan")}})


def test_viscoelastic_scene_runs():
    """The bundled scene data/scenes/viscoelastic.toml, shortened: the disk grows and
    loses energy; every collision uses the law (delta = 1e-6 is a floor hardly used)."""
    from shockbase.resources import scene_path
    s = Scene.load(scene_path("viscoelastic")).replace(t_end=1000.0, n_samples=15,
                                                      seeds=(1,))
    res = run_scene(s)
    assert build_system(s, 1).engine.config.flags["LAW"] == "viscoelastic"
    R, E = res.series["radius"], res.series["energy"]
    assert np.all(np.diff(R[res.t >= 3]) > 0)
    assert np.all(np.diff(E) <= 1e-15) and E[-1] < 0.5 * E[0]
    assert res.meta["delta_rule_collisions"] < 0.1 * res.meta["collisions"]
