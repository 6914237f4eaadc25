"""The substrate effects (drag, friction) against exact results: a lone particle's path,
two-body contact times against a high-precision reference (mpmath), the energy the
substrate takes, momentum, no overlap after long runs, restarts and input order."""
import mpmath
import numpy as np
import pytest

import sim
from shockbase.errors import InputError
from sim.core.engine import Engine, closest_pair

mpmath.mp.dps = 50


# ---- a lone particle ------------------------------------------------------------------
@pytest.mark.parametrize("dim", [2, 3])
def test_friction_stops_a_particle_after_v_over_a_having_slid_v2_over_2a(dim):
    a = 0.37
    v = np.array([0.6, -0.8, 0.5][:dim])
    u = np.linalg.norm(v)
    x0 = np.full(dim, 20.0)
    eng = Engine(x0[None, :], v[None, :], 60.0, effects={"friction": {"mu_g": a}})
    rest = u / a
    for t in (0.25 * rest, 0.5 * rest, 0.999 * rest):
        eng.run_until(t)
        slid = u * t - 0.5 * a * t * t
        np.testing.assert_allclose(eng.positions()[0], x0 + v / u * slid, rtol=1e-13)
        np.testing.assert_allclose(eng.velocities[0], v * (1 - t / rest), rtol=1e-11)
    eng.run_until(3 * rest)
    np.testing.assert_allclose(eng.positions()[0], x0 + v * u / (2 * a), rtol=1e-13)
    assert np.all(eng.velocities[0] == 0.0)
    assert eng.readout("energy_drained") == pytest.approx(0.5 * u * u, rel=1e-13)
    events = eng.counter("events")
    eng.run_until(100 * rest)                # at rest it costs nothing
    assert eng.counter("events") == events


def test_drag_path_is_v_over_gamma_and_the_energy_taken_is_the_work_of_the_force():
    """x(t) = x0 + v (1 - e^{-g t}) / g; the substrate's work int g m v^2 dt =
    m v^2 (1 - e^{-2 g t}) / 2."""
    g = 0.05
    v = np.array([0.3, 0.4])
    x0 = np.array([10.0, 10.0])
    eng = Engine(x0[None, :], v[None, :], 100.0, effects={"drag": {"gamma": g}})
    for t in (1e-3, 1.0, 10.0, 100.0, 1000.0):
        eng.run_until(t)
        np.testing.assert_allclose(eng.positions(wrap=False)[0],
                                   x0 + v * -np.expm1(-g * t) / g, rtol=1e-13)
        np.testing.assert_allclose(eng.velocities[0], v * np.exp(-g * t), rtol=1e-12)
        work = 0.5 * 0.25 * -np.expm1(-2 * g * t)
        assert eng.readout("energy_drained") == pytest.approx(work, rel=1e-12)
    # it never gets past v / g: no event is left after the last cell it can reach
    assert eng.counter("events") < 40


@pytest.mark.parametrize("g", [1e-9, 1e3])
def test_drag_at_extreme_rates_keeps_the_exact_path(g):
    v = np.array([0.3, 0.4])
    x0 = np.array([10.0, 10.0])
    eng = Engine(x0[None, :], v[None, :], 100.0, effects={"drag": {"gamma": g}})
    t = 50.0
    eng.run_until(t)
    np.testing.assert_allclose(eng.positions(wrap=False)[0],
                               x0 + v * -np.expm1(-g * t) / g, rtol=1e-13)


# ---- two bodies against mpmath -----------------------------------------------------------
def _first_root(coeffs, lo, hi):
    """Smallest real root in [lo, hi] of the polynomial (highest power first) where it
    falls through zero, by mpmath at 50 digits; None if there is none."""
    while coeffs and coeffs[0] == 0:
        coeffs = coeffs[1:]
    roots = mpmath.polyroots(coeffs, maxsteps=400, extraprec=400)
    best = None
    for r in roots:
        if abs(mpmath.im(r)) < mpmath.mpf("1e-30"):
            x = mpmath.re(r)
            slope = sum(c * (len(coeffs) - 1 - k) * x ** (len(coeffs) - 2 - k)
                        for k, c in enumerate(coeffs[:-1]))
            if lo <= x <= hi and slope < 0 and (best is None or x < best):
                best = x
    return best


def reference_contact(xi, vi, xj, vj, a, sigma=1):
    """First contact time of two particles sliding with Coulomb deceleration a (a = 0:
    free flight), exact to 50 digits: the relative position is quadratic in time on
    each piece (both sliding; one of them at rest)."""
    m = mpmath.mpf
    xi, vi, xj, vj = ([m(float(c)) for c in z] for z in (xi, vi, xj, vj))
    a = m(float(a))
    ui = mpmath.sqrt(sum(c * c for c in vi))
    uj = mpmath.sqrt(sum(c * c for c in vj))
    inf = mpmath.inf
    ti = ui / a if a > 0 else inf
    tj = uj / a if a > 0 else inf
    ai = [-a * c / ui if ui > 0 else 0 for c in vi]
    aj = [-a * c / uj if uj > 0 else 0 for c in vj]

    def pos(x, v, acc, tr, t):
        t = min(t, tr)
        return [x[k] + v[k] * t + acc[k] * t * t / 2 for k in range(len(x))]

    def vel(v, acc, tr, t):
        return [0 * v[k] if t >= tr else v[k] + acc[k] * t for k in range(len(v))]

    edges = sorted({m(0), min(ti, tj), max(ti, tj)} - {inf}) + [m(10) ** 6]
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi <= lo:
            continue
        d = [q - p for p, q in zip(pos(xi, vi, ai, ti, lo), pos(xj, vj, aj, tj, lo))]
        mid = (lo + hi) / 2
        w = [q - p for p, q in zip(vel(vi, ai, ti, lo), vel(vj, aj, tj, lo))]
        h = [(q if mid < tj else 0) - (p if mid < ti else 0) for p, q in zip(ai, aj)]
        h = [c / 2 for c in h]
        dd = sum(c * c for c in d)
        coeffs = [sum(c * c for c in h), 2 * sum(p * q for p, q in zip(w, h)),
                  sum(c * c for c in w) + 2 * sum(p * q for p, q in zip(d, h)),
                  2 * sum(p * q for p, q in zip(d, w)), dd - sigma * sigma]
        r = _first_root(coeffs, 0, hi - lo)
        if r is not None:
            return lo + r
    return None


def first_collision_time(eng, t_max=1e4):
    """Absolute time of the engine's first collision if it comes by t_max, else None."""
    while eng.collisions == 0:
        if eng.step(t_max, 1) != 2:          # ST_CHUNK: one event done, more to come
            return None
    return eng.last_event_time


def _pairs(dim, rng, n):
    """Pairs 3 diameters apart: i aimed at j (at rest) at impact parameters from 0.99 to
    grazing (1 - 1e-9) and just missing (1 + 1e-9), and general ones (both moving,
    aimed roughly)."""
    out = []
    for k in range(n):
        xi = np.full(dim, 30.0)
        direction = rng.normal(size=dim)
        direction /= np.linalg.norm(direction)
        side = rng.normal(size=dim)
        side -= side.dot(direction) * direction
        side /= np.linalg.norm(side)
        case = k % 6
        b = (0.0, 0.5, 0.99, 1 - 1e-6, 1 - 1e-9, 1 + 1e-9)[case]
        xj = xi + 3.0 * direction + b * side
        if case >= 2:
            vi = rng.uniform(0.9, 1.5) * direction
            vj = np.zeros(dim)
        else:
            vi = rng.uniform(0.5, 1.5) * direction + 0.2 * rng.normal(size=dim)
            vj = rng.uniform(0.0, 0.5) * rng.normal(size=dim)
        out.append((xi, vi, xj, vj))
    return out


@pytest.mark.parametrize("dim", [2, 3])
def test_friction_contact_times_match_a_50_digit_reference(dim):
    rng = np.random.default_rng(4 + dim)
    a = 0.1
    checked = hits = 0
    for xi, vi, xj, vj in _pairs(dim, rng, 40):
        ref = reference_contact(xi, vi, xj, vj, a)
        eng = Engine(np.array([xi, xj]), np.array([vi, vj]), 60.0,
                     effects={"friction": {"mu_g": a}})
        got = first_collision_time(eng)
        checked += 1
        if ref is None:
            assert got is None
            continue
        hits += 1
        assert got is not None
        assert got == pytest.approx(float(ref), rel=1e-9, abs=1e-12)
    assert hits >= 25 and checked == 40


def test_friction_contact_just_before_or_just_after_a_partner_stops():
    """i slides towards j at rest and stops 1e-9 short of contact (no collision), or
    reaches contact 1e-9 (in path) before it stops (a collision at almost zero speed;
    rest_length 0, so that no slide is too short to count)."""
    a = 0.25
    for gap, hits in ((1e-9, False), (-1e-9, True)):
        u = 0.8
        slide = u * u / (2 * a)
        xi = np.array([10.0, 10.0])
        xj = xi + np.array([slide + 1.0 + gap, 0.0])
        eng = Engine(np.array([xi, xj]), np.array([[u, 0.0], [0.0, 0.0]]), 60.0,
                     effects={"friction": {"mu_g": a, "rest_length": 0.0}})
        got = first_collision_time(eng, 100.0)
        ref = reference_contact(xi, (u, 0.0), xj, (0.0, 0.0), a)
        assert (got is not None) == hits == (ref is not None)
        if hits:
            assert got == pytest.approx(float(ref), rel=1e-9)
    # both slide towards each other, j stops first, i reaches it just after
    xi, xj = np.array([10.0, 10.0]), np.array([14.0, 10.1])
    vi, vj = np.array([1.2, 0.0]), np.array([-0.4, 0.0])
    ref = reference_contact(xi, vi, xj, vj, a)
    eng = Engine(np.array([xi, xj]), np.array([vi, vj]), 60.0,
                 effects={"friction": {"mu_g": a}})
    assert ref is not None and float(ref) > 0.4 / a          # after j has stopped
    assert first_collision_time(eng) == pytest.approx(float(ref), rel=1e-10)


def test_drag_contact_times_match_a_50_digit_reference():
    rng = np.random.default_rng(9)
    hits = 0
    for g in (1e-6, 0.1, 1.0):
        for xi, vi, xj, vj in _pairs(2, rng, 15):
            # in the path variable s = (1 - e^{-g t}) / g the flights are straight lines
            # (up to t = 10, before a particle can meet the other's periodic image)
            ref = reference_contact(xi, vi, xj, vj, 0.0)
            eng = Engine(np.array([xi, xj]), np.array([vi, vj]), 60.0,
                         effects={"drag": {"gamma": g}})
            got = first_collision_time(eng, 10.0)
            t_ref = None if ref is None or g * ref >= 1 else -mpmath.log(1 - g * ref) / g
            if t_ref is None or t_ref > 10.0:
                assert got is None
                continue
            hits += 1
            assert got == pytest.approx(float(t_ref), rel=1e-9, abs=1e-12)
    assert hits >= 18       # of 45: gamma = 1 stops every particle short (it reaches 1.5 at most)


# ---- many bodies ---------------------------------------------------------------------------
def gas(n, box, dim, seed, speed=1.0):
    rng = np.random.default_rng(seed)
    pos = sim.random_packing(n, box, dim, rng)
    vel = rng.normal(0, speed, size=pos.shape)
    return pos, vel, rng


def kinetic(eng):
    return 0.5 * np.sum(eng.velocities ** 2)


@pytest.mark.parametrize("effect", [{"drag": {"gamma": 0.02}},
                                    {"friction": {"mu_g": 0.005}}])
def test_an_elastic_gas_loses_exactly_the_energy_the_substrate_takes(effect):
    pos, vel, _ = gas(400, 40.0, 2, 3)
    eng = Engine(pos, vel, 40.0, restitution=1.0, effects=effect)
    e0 = kinetic(eng)
    for t in (5.0, 20.0, 80.0, 400.0):
        eng.run_until(t)
        assert kinetic(eng) + eng.readout("energy_drained") == pytest.approx(e0, rel=1e-11)
    assert eng.collisions > 3000
    assert eng.readout("energy_drained") > 0.9 * e0


def test_drag_takes_momentum_at_rate_gamma_whatever_the_collisions():
    """With one gamma for all, dP/dt = -gamma P exactly: collisions exchange momentum
    and conserve it, so P(t) = P0 e^{-gamma t} to round-off."""
    pos, vel, _ = gas(400, 40.0, 2, 5)
    vel += np.array([0.7, -0.2])                     # a net momentum
    g = 0.03
    eng = Engine(pos, vel, 40.0, restitution=0.8, delta=1e-4, effects={"drag": {"gamma": g}})
    p0 = vel.sum(axis=0)
    for t in (10.0, 50.0):
        eng.run_until(t)
        np.testing.assert_allclose(eng.velocities.sum(axis=0), p0 * np.exp(-g * t),
                                   rtol=1e-10, atol=1e-12)
    assert eng.collisions > 3000


@pytest.mark.parametrize("dim,effect", [(2, {"friction": {"mu_g": 0.002}}),
                                        (3, {"friction": {"mu_g": 0.002}}),
                                        (2, {"drag": {"gamma": 0.005}})])
def test_a_long_inelastic_run_to_arrest_leaves_no_overlap(dim, effect):
    """The referee of prediction: a missed contact is an overlap. A dense gas (phi 0.4
    in 2D) cooled by collisions (r = 0.95) and the substrate until it (nearly) stops:
    slow pairs, grazing contacts and collisions just before a rest come by thousands."""
    n, box = (900, 42.0) if dim == 2 else (700, 14.0)
    pos, vel, _ = gas(n, box, dim, 7)
    eng = Engine(pos, vel, box, restitution=0.95, delta=1e-3, effects=effect)
    eng.run_until(5000.0)
    _, _, dist = closest_pair(eng.positions(), box)
    assert dist >= 1.0 - 1e-9
    assert eng.collisions > 30000
    if "friction" in effect:
        assert np.all(eng.velocities == 0.0)          # every particle has come to rest


@pytest.mark.parametrize("effect", [{"friction": {"mu_g": 0.01}}, {"drag": {"gamma": 0.02}}])
def test_substrate_runs_are_split_resumed_and_order_independent(effect):
    pos, vel, rng = gas(300, 30.0, 2, 11)
    n = len(pos)
    kw = dict(restitution=0.6, delta=1e-3, effects=effect)
    whole = Engine(pos, vel, 30.0, **kw)
    whole.run_until(40.0)
    split = Engine(pos, vel, 30.0, **kw)
    for t in (3.0, 17.5, 40.0):
        split.run_until(t)
    perm = rng.permutation(n)
    shuffled = Engine(pos[perm], vel[perm], 30.0, **kw)
    shuffled.run_until(40.0)
    half = Engine(pos, vel, 30.0, **kw)
    half.run_until(17.5)
    again = Engine(pos, vel, 30.0, **kw)
    again.load_state_dict(half.state_dict())
    again.run_until(40.0)
    assert whole.collisions > 1000
    for other in (split, again):
        assert np.array_equal(other.positions(), whole.positions())
        assert np.array_equal(other.velocities, whole.velocities)
        assert other.readout("energy_drained") == whole.readout("energy_drained")
    assert np.array_equal(shuffled.positions(), whole.positions()[perm])


# ---- scenes and input --------------------------------------------------------------------
def test_a_scene_gives_the_substrate_per_t_c_and_the_engine_gets_it_in_its_units():
    scene = sim.Scene(name="rub", box=30.0, phi=0.2, t_end=20.0, n_samples=4, seeds=(1,),
                      restitution=0.5, delta=1e-3, effects={"friction": {"mu_g": 0.05}},
                      observables=("radius", "moving", "energy"))
    system = sim.initial.build_system(scene, 1)
    eng = system.engine
    assert eng.effects["friction"]["mu_g"] * system.t_c == pytest.approx(0.05)
    run = sim.run_scene(scene)
    assert run.series["energy"][-1] < run.series["energy"][0]
    assert np.all(np.isfinite(run.series["radius"]))


@pytest.mark.parametrize("effects,match", [
    ({"drag": {"gamma": -1.0}}, "gamma"),
    ({"drag": {"gamma": 0.0}}, "gamma"),
    ({"friction": {"mu_g": float("nan")}}, "mu_g"),
    ({"friction": {}}, "mu_g"),
    ({"drag": {"gamma": 0.1}, "friction": {"mu_g": 0.1}}, "combined|both set"),
])
def test_bad_substrate_input_is_one_line(effects, match):
    pos, vel, _ = gas(20, 20.0, 2, 1)
    with pytest.raises(InputError, match=match):
        Engine(pos, vel, 20.0, effects=effects)
    with pytest.raises(InputError, match="cannot be combined"):
        sim.Scene(name="x", box=30.0, phi=0.2, t_end=5.0,
                  effects={"drag": {"gamma": 0.1}, "hopping": {}})


def test_a_blast_on_friction_runs_through_round_off_residues_of_speed():
    """The paper's blast at a small size under friction: collisions leave speeds of
    1e-18 whose rest would come within the clock's resolution; such a particle is at
    rest (sim.core kernel `settle`), else a nearly tangent pair in contact repeats a
    no-op collision at one instant until the collapse guard stops the run (this scene,
    seed 1, did so at t = 199 t_c), and a particle with a speed of 1e-11 caged by
    resting neighbours in contact collides without end unless it is at rest (rest_length:
    a slide below 1e-9 diameters)."""
    scene = sim.Scene(name="rub", box=60.0, phi=0.2, restitution=0.1, delta=1e-4,
                      t_end=300.0, n_samples=13, seeds=(1,),
                      effects={"friction": {"mu_g": 1e-4}},
                      observables=("radius", "moving", "sliding", "energy",
                                   "energy_drained"))
    system = sim.initial.build_system(scene, 1)
    eng = system.engine
    eng.run_until(300.0 * system.t_c)
    _, _, dist = closest_pair(eng.positions(), scene.box)
    assert dist >= 1.0 - 1e-9
    assert eng.collisions > 10000
    assert eng.counter("chatter_stops") > 0          # pairs pressed together did stop
    run = sim.run_scene(scene)
    assert run.series["sliding"][-1] < run.series["moving"][-1]
    drained, energy = run.series["energy_drained"], run.series["energy"]
    assert np.all(np.diff(drained) >= 0) and drained[-1] > 0
    # collisions (r = 0.1) take the rest: never more than the energy there was
    assert np.all(energy[1:] + drained[1:] <= energy[0] + drained[0] + 1e-12)
