"""Physics checks of the simulator against theory (small versions in the default suite,
larger ones under -m slow)."""
import numpy as np
import pytest

import theory
from sim import Engine, Scene, run_ensemble, run_scene
from sim.core.sticky1d import sticky_1d


def test_sticky_mode_reproduces_exact_solution_to_round_off():
    # rods of length 1 on a lattice of spacing a: the free gap a - 1 plays the role of
    # theory's spacing of point particles
    a, n, v0 = 2.5, 400, 0.7
    x = np.arange(n) * a
    v = np.zeros(n)
    v[0] = v0
    res = sticky_1d(x, v, n * a, 1e5)
    k = np.arange(1, len(res.merge_times) + 1)
    exact = theory.sticky_1d_collision_time(k, a - 1.0, v0)
    assert len(k) > 300
    np.testing.assert_allclose(res.merge_times, exact, rtol=4e-15 * np.sqrt(k[-1]))
    big = np.argmax(res.cluster_size)
    kk = res.cluster_size[big] - 1
    assert res.cluster_velocity[big] == pytest.approx(
        theory.sticky_1d_velocity(res.time, a - 1.0, v0), rel=1e-14)
    assert kk == theory.sticky_1d_collisions(res.time, a - 1.0, v0)


def test_sticky_symmetric_pair_and_validation():
    a, n = 3.0, 101
    x = np.arange(n) * a
    v = np.zeros(n)
    v[50], v[51] = -1.0, 1.0   # two rods moving apart
    res = sticky_1d(x, v, n * a, 200.0)
    # each front is the one-sided problem: merges come in simultaneous pairs
    t = res.merge_times
    np.testing.assert_allclose(t[0::2], t[1::2], rtol=1e-15)
    with pytest.raises(ValueError, match="overlap"):
        sticky_1d([0.0, 0.5], [1.0, 0.0], 10.0, 1.0)


def test_inelastic_rods_approach_sticky_limit():
    """1D, r -> 0 (delta rule on): energy and front position approach the sticky cluster."""
    a, n, v0, t_end = 2.0, 400, 1.0, 2000.0
    x = np.arange(n) * a + 0.5
    v = np.zeros(n)
    v[n // 2] = v0
    sticky = sticky_1d(x, v, n * a, t_end)
    big = np.argmax(sticky.cluster_size)
    e_sticky = 0.5 * sticky.cluster_size[big] * sticky.cluster_velocity[big] ** 2
    front_sticky = sticky.cluster_left[big] + sticky.cluster_size[big] - 1
    e_err, f_err = [], []
    for r in (0.5, 0.2, 0.05, 0.01):
        e = Engine(x, v, n * a, restitution=r, delta=1e-3)
        e.run_until(t_end)
        e_err.append(abs(0.5 * np.sum(e.velocities ** 2) / e_sticky - 1))
        moved = e.particle_collisions > 0
        f_err.append(abs(e.positions()[moved].max() - front_sticky))
    # every r < 1 gives the sticky energy (the cluster forgets r, as the paper says of the
    # freely cooling gas; how closely: docs/paper.md, "The physics tests' small runs")
    assert max(e_err) < 0.01, e_err
    assert max(f_err) < 1.5, f_err
    e = Engine(x, v, n * a, restitution=1.0)         # the elastic contrast
    e.run_until(t_end)
    assert 0.5 * np.sum(e.velocities ** 2) / e_sticky > 10


def _exponent(t, R, lo, hi):
    m = (t >= lo) & (t <= hi)
    return np.polyfit(np.log(t[m]), np.log(R[m]), 1)[0]


def test_late_time_exponent_is_one_third_small_box():
    scene = Scene(name="exp-small", box=200.0, t_end=4e3, n_samples=40, seeds=(1, 2),
                  observables=("radius", "moving", "collisions"))
    ens = run_ensemble(scene, max_workers=2)
    t, R = ens.t, ens.mean("radius")
    # late window: after the rim forms, before the front nears the box (R < L/3)
    alpha = _exponent(t, R, 300.0, 4e3)
    assert R[-1] < scene.box / 3
    assert abs(alpha - 1 / 3) < 0.03, alpha


@pytest.mark.slow
def test_late_time_exponent_is_one_third_large_box():
    scene = Scene(name="exp-large", box=600.0, t_end=1e5, n_samples=40, seeds=(1, 2),
                  observables=("radius", "moving", "collisions"))
    ens = run_ensemble(scene, max_workers=2)
    assert ens.mean("radius")[-1] < scene.box / 3
    alpha = _exponent(ens.t, ens.mean("radius"), 1e3, 1e5)
    assert abs(alpha - 1 / 3) < 0.03, alpha


def _radial_momentum(r, delta, box=200.0, t_end=3e3, seed=3):
    scene = Scene(name="pr", box=box, restitution=r, delta=delta, t_end=t_end,
                  n_samples=25, seeds=(seed,), observables=("radial_momentum", "radius"))
    res = run_scene(scene)
    return res.t, res.series["radial_momentum"]


def test_radial_momentum_plateau_inelastic_vs_sqrt_growth_elastic():
    # elastic: sqrt(t), measured before the blast reaches the box (R < L/3)
    t, p_el = _radial_momentum(1.0, 0.0, box=300.0, t_end=300.0)
    m = t >= 20
    slope_el = np.polyfit(np.log(t[m]), np.log(p_el[m]), 1)[0]
    assert 0.4 < slope_el < 0.65, slope_el
    slopes = []
    for delta in (1e-2, 1e-4, 1e-6):
        t, p = _radial_momentum(0.1, delta)          # R < L/3 throughout
        m = t >= 300
        slopes.append(np.polyfit(np.log(t[m]), np.log(p[m]), 1)[0])
    # inelastic: the growth slows as delta -> 0 towards a plateau, an order of magnitude
    # below sqrt(t) (the slopes: docs/paper.md, "The physics tests' small runs")
    assert slopes[-1] < 0.06, slopes
    assert slopes[0] > 3 * slopes[-1], slopes


def test_dense_rim_never_overlaps():
    """The rim packs disks close to contact with tiny relative speeds: the hard case for
    round-off. Overlaps left by round-off must stay at round-off level."""
    from sim.core.engine import closest_pair
    from sim import build_system
    scene = Scene(name="rim", box=100.0, t_end=700.0, seeds=(5,))
    system = build_system(scene, 5)
    eng = system.engine
    worst = np.inf
    for t in np.geomspace(10, 700, 8):
        eng.run_until(t * system.t_c)
        worst = min(worst, closest_pair(eng.positions(), scene.box)[2])
    assert eng.counter("delta_rule") > 1000          # the rim really formed
    assert worst > 1.0 - 1e-10, worst


def test_N_times_R_tends_to_an_r_independent_constant():
    """Paper Fig. 4 inset: N R -> a constant independent of r < 1 at late times (L = 400,
    seeds 1-2, to 4e4 t_c), while early they differ severalfold (the values:
    docs/paper.md, "The physics tests' small runs")."""
    nr = {}
    for r in (0.1, 0.5):
        s = Scene(name="nr", box=400.0, restitution=r, t_end=4e4, n_samples=31,
                  seeds=(1, 2), observables=("radius", "moving", "collisions"))
        ens = run_ensemble(s, max_workers=2)
        assert ens.mean("radius")[-1] < s.box / 2.5
        nr[r] = ens.mean("N_times_R")
    t = ens.t
    early = np.argmin(np.abs(t - 200.0))
    assert nr[0.1][early] / nr[0.5][early] > 3
    assert abs(nr[0.1][-1] / nr[0.5][-1] - 1) < 0.15, (nr[0.1][-1], nr[0.5][-1])
    assert abs(nr[0.1][-1] / nr[0.1][-4] - 1) < 0.2
