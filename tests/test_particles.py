"""Particles as data: sizes, masses and spin (effects ``sizes`` and ``spin``), tested
against results derived here, independently of the kernel: two-body collisions from the
impulse equations solved with numpy, conservation laws, equipartition, and the smooth
limit of the rough model.

Numba compiles one kernel per configuration (about a minute each on a cold cache), so
the tests share four: sizes in 1D and 2D, sizes with spin in 2D and 3D; spin alone is
the sizes-with-spin kernel at unit diameters and masses, which is the same arithmetic
(a diameter-1 pair touches at (1/2 + 1/2)^2 = 1 exactly, and the impulse of equal
masses (1 + r) un / 2 is the smooth kernel's 0.5 (1 + r) un)."""
import numpy as np
import pytest

import sim
from shockbase.errors import InputError
from sim.core.engine import Engine


def contact_time(x1, x2, v1, v2, sigma):
    """First time the centres are sigma apart (|dx + dv t| = sigma), or None."""
    dx, dv = x2 - x1, v2 - v1
    a, b, c = dv @ dv, dx @ dv, dx @ dx - sigma ** 2
    disc = b * b - a * c
    if b >= 0 or disc < 0:
        return None
    return (-b - np.sqrt(disc)) / a


def cross(a, b):
    """a x b for 3-vectors; for 2D vectors the z component (as a length-1 array)."""
    if len(a) == 2:
        return np.array([a[0] * b[1] - a[1] * b[0]])
    return np.cross(a, b)


def spin_cross_n(w, n):
    """omega x n for a 2D scalar omega (as length-1 array) or a 3D vector."""
    if len(n) == 2:
        return w[0] * np.array([-n[1], n[0]])
    return np.cross(w, n)


def reference_collision(x1, x2, v1, v2, w1, w2, d1, d2, m1, m2, r, beta, q):
    """Velocities and spins after a collision at contact, from the definition of the
    rough-sphere rule: find the impulse J (on 1) for which the contact points' relative
    velocity g = v1 - v2 + (a1 w1 + a2 w2) x n has n.g' = -r n.g and g'_t = -beta g_t,
    with v1' = v1 + J/m1, v2' = v2 - J/m2 and each w' = w + (lever x J) / I. The map
    J -> g' is built column by column and the conditions solved as a linear system."""
    n = (x2 - x1) / np.linalg.norm(x2 - x1)
    a1, a2 = d1 / 2, d2 / 2
    i1, i2 = q * m1 * a1 ** 2, q * m2 * a2 ** 2
    dim = len(n)

    def after(J):
        u1, u2 = v1 + J / m1, v2 - J / m2
        s1 = w1 + cross(a1 * n, J) / i1 if w1 is not None else None
        s2 = w2 + cross(-a2 * n, -J) / i2 if w2 is not None else None
        return u1, u2, s1, s2

    def g_of(u1, u2, s1, s2):
        g = u1 - u2
        if s1 is not None:
            g = g + spin_cross_n(a1 * s1 + a2 * s2, n)
        return g

    g0 = g_of(v1, v2, w1, w2)
    target_n = -r * (g0 @ n)
    gt0 = g0 - (g0 @ n) * n
    base = g_of(*after(np.zeros(dim)))
    A = np.column_stack([g_of(*after(e)) - base for e in np.eye(dim)])
    # rows: the normal condition, and the tangential conditions projected on a basis
    P = np.eye(dim) - np.outer(n, n)
    M = np.vstack([n @ A, P @ A])
    rhs = np.r_[target_n - n @ base, P @ (-beta * gt0) - P @ base]
    J = np.linalg.lstsq(M, rhs, rcond=None)[0]
    return after(J)


def run_pair(x1, x2, v1, v2, d, m, r, spin=None, omega=None, box=40.0, t_end=None):
    effects = {"sizes": {"diameters": np.array(d), "masses": np.array(m)}}
    if spin is not None:
        effects["spin"] = {"beta": spin, **({"omega": omega} if omega is not None else {})}
    eng = Engine(np.array([x1, x2]), np.array([v1, v2]), box, restitution=r,
                 effects=effects)
    eng.run_until(t_end)
    return eng


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_two_unequal_particles_collide_as_the_closed_form_says(dim):
    # in 3D through the kernel with spin at beta = -1 (smooth), see the module doc
    rng = np.random.default_rng(dim)
    d1, d2, m1, m2, r = 0.7, 1.9, 0.4, 5.3, 0.6
    x1 = np.full(dim, 10.0)
    offset = np.zeros(dim)
    offset[0] = 3.0
    if dim > 1:
        offset[1:] = rng.uniform(-0.5, 0.5, dim - 1)
    x2 = x1 + offset
    v1 = np.zeros(dim)
    v1[0] = 1.3
    if dim > 1:
        v1[1:] = rng.normal(0, 0.2, dim - 1)
    v2 = -0.4 * v1
    tc = contact_time(x1, x2, v1, v2, (d1 + d2) / 2)
    assert tc is not None
    t_end = tc + 0.5
    eng = run_pair(x1, x2, v1, v2, (d1, d2), (m1, m2), r, t_end=t_end,
                   spin=-1.0 if dim == 3 else None)
    assert eng.collisions == 1
    y1, y2 = x1 + v1 * tc, x2 + v2 * tc
    n = (y2 - y1) / np.linalg.norm(y2 - y1)
    un = n @ (v1 - v2)
    u1 = v1 - (1 + r) * m2 / (m1 + m2) * un * n
    u2 = v2 + (1 + r) * m1 / (m1 + m2) * un * n
    vel = eng.velocities.reshape(2, dim)
    np.testing.assert_allclose(vel, [u1, u2], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(eng.positions().reshape(2, dim),
                               [y1 + u1 * 0.5, y2 + u2 * 0.5], rtol=1e-11)
    # momentum to round-off; the energy loss is (1 - r^2)/2 mu un^2
    p0, p1 = m1 * v1 + m2 * v2, m1 * vel[0] + m2 * vel[1]
    np.testing.assert_allclose(p1, p0, rtol=0, atol=1e-14)
    e0 = 0.5 * (m1 * v1 @ v1 + m2 * v2 @ v2)
    e1 = 0.5 * (m1 * vel[0] @ vel[0] + m2 * vel[1] @ vel[1])
    mu = m1 * m2 / (m1 + m2)
    assert e0 - e1 == pytest.approx(0.5 * (1 - r * r) * mu * un * un, rel=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_rough_collision_matches_the_impulse_equations(dim):
    rng = np.random.default_rng(10 + dim)
    d1, d2, m1, m2, r, beta = 1.0, 1.4, 1.0, 1.4 ** dim, 0.8, 0.35
    q = 0.5 if dim == 2 else 0.4
    x1 = np.full(dim, 10.0)
    x2 = x1.copy()
    x2[0] += 2.5
    x2[1] += 0.6
    v1 = np.zeros(dim)
    v1[0] = 1.0
    v1[1] = 0.3
    v2 = -0.3 * v1 + rng.normal(0, 0.05, dim)
    w1 = rng.normal(0, 1.0, 1 if dim == 2 else 3)
    w2 = rng.normal(0, 1.0, 1 if dim == 2 else 3)
    tc = contact_time(x1, x2, v1, v2, (d1 + d2) / 2)
    assert tc is not None
    eng = run_pair(x1, x2, v1, v2, (d1, d2), (m1, m2), r, spin=beta,
                   omega=np.vstack([w1, w2]) if dim == 3 else np.r_[w1, w2],
                   t_end=tc + 0.25)
    assert eng.collisions == 1
    y1, y2 = x1 + v1 * tc, x2 + v2 * tc
    u1, u2, s1, s2 = reference_collision(y1, y2, v1, v2, w1, w2, d1, d2, m1, m2, r, beta, q)
    np.testing.assert_allclose(eng.velocities, [u1, u2], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(eng.column("OMEGA"), [s1, s2], rtol=1e-12, atol=1e-13)
    # linear momentum, and angular momentum about a fixed point (spin + orbit), to
    # round-off
    vel, omg = eng.velocities, eng.column("OMEGA")
    np.testing.assert_allclose(m1 * vel[0] + m2 * vel[1], m1 * v1 + m2 * v2, atol=1e-14)
    inertia = eng.view.moments_of_inertia
    np.testing.assert_allclose(inertia, [q * m1 * d1 ** 2 / 4, q * m2 * d2 ** 2 / 4])

    def ang(y, v, w):
        return sum(inertia[k] * w[k] + (m1, m2)[k] * cross(y[k], v[k]) for k in range(2))

    np.testing.assert_allclose(ang((y1, y2), vel, omg), ang((y1, y2), (v1, v2), (w1, w2)),
                               atol=1e-12)


def gas(n, box, dim, seed, speed=1.0):
    rng = np.random.default_rng(seed)
    pos = sim.random_packing(n, box, dim, rng)
    vel = rng.normal(0, speed, size=pos.shape)
    return pos, vel, rng


def unit_spin(n, beta):
    """Spin at unit diameters and masses, through the sizes-with-spin kernel."""
    return {"sizes": {"diameters": np.ones(n)}, "spin": {"beta": beta}}


def test_beta_minus_one_is_the_smooth_model_to_round_off():
    pos, vel, _ = gas(300, 30.0, 2, 3)
    smooth = Engine(pos, vel, 30.0, restitution=0.7, delta=1e-3)
    rough = Engine(pos, vel, 30.0, restitution=0.7, delta=1e-3,
                   effects=unit_spin(len(pos), -1.0))
    smooth.run_until(20.0)
    rough.run_until(20.0)
    assert smooth.collisions > 2000
    assert rough.collisions == smooth.collisions
    np.testing.assert_allclose(rough.positions(), smooth.positions(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(rough.velocities, smooth.velocities, rtol=0, atol=1e-12)
    assert np.all(rough.column("OMEGA") == 0.0)


def kinetic(eng):
    m = eng.masses
    return 0.5 * np.sum(m[:, None] * eng.velocities ** 2, axis=1)


def test_perfectly_rough_elastic_gas_conserves_energy_and_equipartitions():
    """beta = +1, r = 1: no dissipation; from translation only, the gas shares its
    energy equally between the 2 translational and the 1 rotational degree of freedom of
    each disk: T_rot = <I w^2> = T_tr = <m v^2> / 2."""
    pos, vel, _ = gas(400, 40.0, 2, 5)
    eng = Engine(pos, vel, 40.0, restitution=1.0, effects=unit_spin(len(pos), 1.0))
    e0 = kinetic(eng).sum()
    t_tr, t_rot = [], []
    inertia = eng.view.moments_of_inertia
    for t in np.linspace(40.0, 400.0, 37):
        eng.run_until(t)
        w = eng.column("OMEGA")[:, 0]
        rot = 0.5 * np.sum(inertia * w * w)
        assert kinetic(eng).sum() + rot == pytest.approx(e0, rel=1e-10)
        t_tr.append(kinetic(eng).sum() / (2 * eng.n) * 2)     # m v^2 / 2 per dof, x2
        t_rot.append(2 * rot / eng.n)
    ratio = np.mean(t_rot[5:]) / np.mean(t_tr[5:])
    assert ratio == pytest.approx(1.0, abs=0.05)


def test_elastic_mixture_shares_energy_equally_between_species():
    """Equal sizes, masses 1 and 4, elastic: in equilibrium each species has the same
    mean translational kinetic energy (equipartition), whatever it started with."""
    pos, vel, _ = gas(400, 40.0, 2, 7)
    n = len(pos)
    masses = np.where(np.arange(n) % 2 == 0, 1.0, 4.0)
    vel[masses == 4.0] = 0.0                        # the heavy ones start at rest
    eng = Engine(pos, vel, 40.0, restitution=1.0,
                 effects={"sizes": {"diameters": np.ones(n), "masses": masses}})
    light, heavy = [], []
    for t in np.linspace(50.0, 600.0, 56):
        eng.run_until(t)
        k = kinetic(eng)
        light.append(k[masses == 1.0].mean())
        heavy.append(k[masses == 4.0].mean())
    assert np.mean(heavy[5:]) / np.mean(light[5:]) == pytest.approx(1.0, abs=0.05)


def test_sizes_and_spin_runs_are_split_and_order_independent():
    pos, vel, rng = gas(250, 30.0, 2, 11)
    n = len(pos)
    d = np.where(rng.random(n) < 0.5, 0.9, 1.0)
    pos = sim.random_packing(n, 30.0, 2, rng, diameters=np.sort(d)[::-1])
    d = np.sort(d)[::-1]
    eff = {"sizes": {"diameters": d}, "spin": {"beta": 0.4}}
    whole = Engine(pos, vel, 30.0, restitution=0.6, delta=1e-3, effects=eff)
    whole.run_until(15.0)
    split = Engine(pos, vel, 30.0, restitution=0.6, delta=1e-3, effects=eff)
    for t in (3.0, 7.5, 15.0):
        split.run_until(t)
    perm = rng.permutation(n)
    shuffled = Engine(pos[perm], vel[perm], 30.0, restitution=0.6, delta=1e-3,
                      effects={"sizes": {"diameters": d[perm]}, "spin": {"beta": 0.4}})
    shuffled.run_until(15.0)
    assert whole.collisions > 500
    for other in (split,):
        assert np.array_equal(other.positions(), whole.positions())
        assert np.array_equal(other.column("OMEGA"), whole.column("OMEGA"))
    assert np.array_equal(shuffled.positions(), whole.positions()[perm])
    assert np.array_equal(shuffled.column("OMEGA"), whole.column("OMEGA")[perm])
    # a checkpoint taken half way resumes to the same trajectory
    half = Engine(pos, vel, 30.0, restitution=0.6, delta=1e-3, effects=eff)
    half.run_until(7.5)
    state = half.state_dict()
    again = Engine(pos, vel, 30.0, restitution=0.6, delta=1e-3, effects=eff)
    again.load_state_dict(state)
    again.run_until(15.0)
    assert np.array_equal(again.positions(), whole.positions())
    # no overlap after the run: centres at least r_i + r_j apart
    from sim.core.engine import closest_sized_pair
    _, _, dist, contact = closest_sized_pair(whole.positions(), 30.0, d / 2)
    assert dist >= contact * (1 - 1e-9)


def test_bad_sizes_and_spin_input_is_one_line():
    pos, vel, _ = gas(20, 20.0, 2, 1)
    with pytest.raises(InputError, match="shape"):
        Engine(pos, vel, 20.0, effects={"sizes": {"diameters": np.ones(3)}})
    with pytest.raises(InputError, match="> 0"):
        Engine(pos, vel, 20.0, effects={"sizes": {"diameters": -np.ones(len(pos))}})
    with pytest.raises(InputError, match="overlap"):
        Engine(pos, vel, 20.0, effects={"sizes": {"diameters": 3 * np.ones(len(pos))}})
    with pytest.raises(InputError, match="cannot be combined"):
        sim.Scene(effects={"sizes": {}, "hopping": {}})
    with pytest.raises(InputError, match="dim"):
        sim.Scene(dim=1, effects={"spin": {}})
    with pytest.raises(InputError, match="beta"):
        sim.Scene(effects={"spin": {"beta": 1.5}})


@pytest.mark.parametrize("effects", [
    {"sizes": {"distribution": "bidisperse", "ratio": 1.4, "fraction": 0.5}},
    {"sizes": {"distribution": "uniform", "width": 0.3}, "spin": {"beta": 0.0}},
    {"sizes": {"distribution": "lognormal", "width": 0.2}, "spin": {"beta": 0.5}},
])
def test_a_sized_scene_packs_its_distribution_at_its_phi_and_runs(effects):
    scene = sim.Scene(name="mix", box=50.0, phi=0.3, t_end=30.0, n_samples=4, seeds=(2,),
                      effects=effects,
                      observables=("radius", "moving", "energy", "energy_rotational"))
    system = sim.initial.build_system(scene, 2)
    eng = system.engine
    d = eng.diameters
    assert system.info["phi_actual"] == pytest.approx(0.3, rel=0.03)
    assert abs(d[scene_impulse(scene):].mean() - 1.0) < 0.03   # number-mean diameter 1
    np.testing.assert_allclose(eng.masses, d ** 2)              # mass ~ area in 2D
    from sim.core.engine import closest_sized_pair
    _, _, dist, contact = closest_sized_pair(eng.positions(), 50.0, d / 2)
    assert dist >= contact * (1 - 1e-9)
    run = sim.run_scene(scene)
    assert run.series["radius"][-1] > 1.0
    assert np.all(np.isfinite(run.series["energy"]))


def scene_impulse(scene):
    return 2 * scene.dim


# ---- the registry: effects own their state; the core names none --------------------
def test_the_template_holds_the_current_default_configuration_block():
    from sim.core import build
    assert build.template_block() == build.configuration_block(build.KernelConfig()), \
        "run `python -m sim.core.build` to regenerate the template's block"


def test_every_law_value_needs_its_own_kernel_branch():
    from sim.core import build
    text = build._TEMPLATE.read_text()
    assert build.missing_branches(text) == []
    cut = text.replace("LAW == LAW_POWER", "LAW == LAW_STEP")
    assert build.missing_branches(cut) == ["LAW = 'power'"]


def test_the_engine_core_names_no_effect():
    """engine.py and state.py (their code, not their docstrings) use no effect's name,
    kernel flag, slot or array: what an effect adds, its registry entry declares."""
    import ast
    from pathlib import Path
    from sim.core import registry
    names = set()
    for eff in registry.EFFECTS.values():
        names.add(eff.name)
        names.update(f.lower() for f in eff.flags_off)
        names.update(a.name for a in eff.arrays)
        names.update(f"{eff.name}_{s}" for s in (*eff.float_slots, *eff.int_slots))
        names.update(c for c, _ in eff.counters)
    root = Path(sim.__file__).parent / "core"
    for fname in ("engine.py", "state.py"):
        tree = ast.parse((root / fname).read_text())
        docs = {id(n.body[0].value) for n in ast.walk(tree)
                if isinstance(n, (ast.FunctionDef, ast.ClassDef, ast.Module))
                and n.body and isinstance(n.body[0], ast.Expr)
                and isinstance(n.body[0].value, ast.Constant)}
        used = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                    and id(node) not in docs:
                used.add(node.value.lower())
            elif isinstance(node, (ast.Name, ast.Attribute)):
                used.add((node.id if isinstance(node, ast.Name) else node.attr).lower())
        hits = {u for u in used for n in names if n in u.split(".") or u == n
                or u.startswith(f"p_{n}") or u.startswith(f"x_{n}")}
        assert not hits, f"{fname} names effects: {sorted(hits)}"


def test_an_effect_owns_its_arrays_counters_and_readout():
    """Hopping's arrays, counter and cell reach and the budget's accumulators and
    read-back come from their entries: present when named, empty when not."""
    pos, vel, _ = gas(300, 40.0, 2, 2)
    plain = Engine(pos, vel, 40.0)
    assert all(a.size == 0 for a in plain._state.x)
    assert "hop_tests" in plain.view.counters            # registered, 0 when unnamed
    with pytest.raises(InputError, match="without effect 'momentum_budget'"):
        plain.readout("momentum_budget")
    with pytest.raises(InputError, match="unknown readout"):
        plain.readout("nothing")
    budget = Engine(pos, vel, 40.0, effects={"momentum_budget": {"centre": (20.0, 20.0)}})
    budget.run_until(5.0)
    b = budget.readout("momentum_budget")
    assert b["P"] == pytest.approx(b["P0"] + b["flight_core"] + b["flight_shell"]
                                   + b["flight_open"] + b["collision_core"]
                                   + b["collision_shell"] + b["removed"], abs=1e-9)
    assert budget.effect_array("momentum_budget", "u0").shape == (len(pos),)
    with pytest.raises(InputError, match="at least 5 cells"):      # reach 2: 5 cells
        Engine([[1.0, 1.0]], [[1.0, 0.0]], 4.5, effects={"hopping": {}})


# ---- the homogeneous cooling of rough disks against the Maxwellian theory ------------
def test_maxwellian_theory_of_rough_cooling_limits():
    import theory
    for dim in (2, 3):
        assert theory.rough_temperature_ratio(1.0, 1.0, dim=dim) == pytest.approx(1.0)
    # 3D: the Huthmann-Zippelius quadratic B R^2 + (C - A) R - B = 0
    r, beta, q = 0.8, 0.3, 0.4
    eta = theory.rough_eta(beta, q)
    A, B, C = (1 - r * r) / 4 + eta * (1 - eta), eta ** 2 / q, eta / q * (1 - eta / q)
    R = theory.rough_temperature_ratio(r, beta, q, dim=3)
    assert B * R * R + (C - A) * R - B == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(InputError, match="beta"):
        theory.rough_temperature_ratio(0.9, -1.0)


def _cooling_ratio(r, beta, seed, n=250, phi=0.05, window=(20.0, 60.0)):
    """T_rot / T_tr (per degree of freedom) of a cooling gas of rough unit disks,
    averaged over `window` collisions per particle, sampled every 0.2 mean free times."""
    box = np.sqrt(n * np.pi / 4 / phi)
    pos, vel, _ = gas(n, box, 2, seed)
    vel -= vel.mean(axis=0)
    eng = Engine(pos, vel, box, restitution=r, delta=1e-9, effects=unit_spin(n, beta))
    inertia = eng.view.moments_of_inertia
    t, out = 0.0, []
    while 2 * eng.collisions / n < window[1]:
        t += 0.2 / np.sqrt(np.mean(np.sum(eng.velocities ** 2, axis=1)) / 2)
        eng.run_until(t)
        if 2 * eng.collisions / n > window[0]:
            t_tr = np.mean(np.sum(eng.velocities ** 2, axis=1)) / 2
            out.append(np.mean(inertia * eng.column("OMEGA")[:, 0] ** 2) / t_tr)
    return np.mean(out)


@pytest.mark.parametrize("beta", [0.0, 0.5])
def test_rough_disks_cool_with_the_temperature_ratio_of_the_maxwellian_theory(beta):
    """Dilute (phi = 0.05) rough disks, r = 0.9, in a box of about 5 mean free paths
    (stable against the shearing instability): T_rot / T_tr settles within a few per
    cent below the Maxwellian theory, which neglects velocity correlations (measured:
    docs/effects.md). A wrong tangential impulse would move it by tens of per cent."""
    import theory
    measured = np.mean([_cooling_ratio(0.9, beta, seed) for seed in range(8)])
    ratio = measured / theory.rough_temperature_ratio(0.9, beta)
    assert 0.92 < ratio < 1.01


@pytest.mark.bundled
def test_bundled_beads_runs_mixture_like_smooth_and_roughness_without_the_late_rise():
    """The bead variants of the paper's blast (paper.beads, bundled): a bidisperse 1:1.4
    mixture has the exponents of identical disks within 4 standard errors (or 0.01); rough
    disks (beta = 0, 0.5) keep alpha below 0.346 and beta below 0.035 to 1e6 t_c, where the
    smooth runs rise past 0.355 and 0.06 (the delta rule's elastic crossover)."""
    import paper.beads as beads
    from sim import load_ensemble

    ens = {k: load_ensemble(beads.ensembles_dir() / f"beads_{k}.npz") for k in beads.VARIANTS}
    smooth = load_ensemble(beads.ensembles_dir() / f"{beads.BASE_KEY}.npz")
    for k, e in ens.items():
        assert e.complete and len(e.runs) == 2 and e.scene.effects == beads.scene(k).effects
    ref_a, ref_b = beads.exponents(smooth, "radius"), beads.exponents(smooth, "radial_momentum")
    mix_a = beads.exponents(ens["sizes=bidisperse_ratio=1.4"], "radius")
    mix_b = beads.exponents(ens["sizes=bidisperse_ratio=1.4"], "radial_momentum")
    for ref, mix in ((ref_a, mix_a), (ref_b, mix_b)):
        assert np.allclose(ref.t, mix.t)
        tol = np.maximum(4 * np.hypot(ref.err, mix.err), 0.01)
        assert np.all(np.abs(ref.slope - mix.slope) <= tol)
    assert ref_a.slope[-1] > 0.355 and ref_b.slope[-1] > 0.06
    for k in ("spin_beta=0", "spin_beta=0.5"):
        a, b = beads.exponents(ens[k], "radius"), beads.exponents(ens[k], "radial_momentum")
        late = a.t > 1e4
        assert np.all(a.slope[late] < 0.346) and np.all(b.slope[late] < 0.035)
        assert np.all(np.diff(a.slope[late]) > -0.002)          # no fall either


@pytest.mark.parametrize("dim,effects", [
    (1, {"sizes": {"distribution": "uniform", "width": 0.3}}),
    (3, {"sizes": {"distribution": "bidisperse", "ratio": 1.4}, "spin": {"beta": 0.5}}),
])
def test_sized_and_rough_scenes_run_from_toml_in_1d_and_3d(tmp_path, dim, effects):
    scene = sim.Scene(name=f"beads{dim}", dim=dim, box=400.0 if dim == 1 else 16.0,
                      phi=0.3, t_end=20.0, n_samples=3, seeds=(1,), effects=effects,
                      observables=("radius", "moving", "energy", "energy_rotational"))
    path = tmp_path / "s.toml"
    scene.save(path)
    again = sim.Scene.load(path)
    assert again == scene
    run = sim.run_scene(again)
    assert run.series["moving"][-1] > 2 and np.all(np.isfinite(run.series["energy"]))
    assert (run.series["energy_rotational"][-1] > 0) == ("spin" in effects)
