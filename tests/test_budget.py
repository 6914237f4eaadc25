"""The exact radial-momentum budget (observable momentum_budget, kernel feature BUDGET):
it closes to round-off, P_r never decreases, it costs nothing when not named and
changes no trajectory."""
import numpy as np
import pytest

from sim import Engine, Scene, build_system, run_scene
from sim.observables import BUDGET_FIELDS

BUD = ("radius", "radial_momentum", "momentum_budget", "energy_core", "collisions")
SMALL = dict(name="bud", box=120.0, t_end=600.0, n_samples=12, seeds=(1,), observables=BUD)


def _budget(res):
    B = res.series["momentum_budget"]
    return {k: B[:, i] for i, k in enumerate(BUDGET_FIELDS)}


def test_budget_closes_to_round_off_and_P_never_decreases():
    res = run_scene(Scene(**SMALL))
    b = _budget(res)
    terms = (b["flight_core"] + b["flight_shell"] + b["flight_open"] + b["collision_core"]
             + b["collision_shell"] + b["removed"])
    np.testing.assert_allclose(b["P"] - b["P0"], terms, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(b["P"], res.series["radial_momentum"], rtol=1e-13)
    assert b["P0"][0] == pytest.approx(4.0)            # four particles at v0 = 1, outwards
    assert b["r_front"][-1] < 0.45 * SMALL["box"]       # no particle near a periodic image
    assert np.all(np.diff(b["P"]) >= -1e-12)
    for k in ("flight_core", "flight_shell", "collision_core", "collision_shell"):
        assert np.all(np.diff(b[k]) >= -1e-12), k
    assert b["collision_core"][-1] + b["collision_shell"][-1] > 0
    assert np.all(np.diff(b["r_front"]) >= 0) and b["r_front"][-1] > res.series["radius"][-1]
    np.testing.assert_allclose(b["r_split"], 0.8 * b["r_front"], rtol=1e-15)


def test_single_terms_are_never_negative():
    sy = build_system(Scene(**SMALL), 1)
    sy.engine.run_until(600 * sy.t_c)
    b = sy.engine.readout("momentum_budget")
    assert b["min_flight_term"] > -1e-15 and b["min_collision_term"] > -1e-15


def test_one_collision_by_hand():
    """A moving disk hits a resting one off-centre: the collision term is
    J n.(r_hat_j - r_hat_i), the flight terms v.r_hat(end) - v.r_hat(start)."""
    c = np.array([20.0, 20.0])
    pos = np.array([[21.0, 20.0], [23.0, 20.4]])
    vel = np.array([[1.0, 0.0], [0.0, 0.0]])
    e = Engine(pos, vel, 50.0, restitution=0.5, effects={"momentum_budget": {"centre": c}})
    e.run_until(3.0)
    assert e.collisions == 1
    b = e.readout("momentum_budget")
    # by hand: contact when |x1 + t v - x2| = 1
    dx = pos[1] - pos[0]
    tc = (dx[0] - np.sqrt(1 - dx[1] ** 2))
    x1 = pos[0] + tc * vel[0]
    n = (pos[1] - x1) / np.linalg.norm(pos[1] - x1)
    J = 0.5 * (1 + 0.5) * n @ vel[0]
    rh = lambda x: (x - c) / np.linalg.norm(x - c)      # noqa: E731
    assert b["collision_core"] + b["collision_shell"] == pytest.approx(
        J * n @ (rh(pos[1]) - rh(x1)), rel=1e-12)
    v1 = vel[0] - J * n
    x1_end = x1 + (3.0 - tc) * v1
    flight = (vel[0] @ rh(x1) - vel[0] @ rh(pos[0])) + (v1 @ rh(x1_end) - v1 @ rh(x1)) + \
        ((J * n) @ rh(pos[1] + (3.0 - tc) * J * n) - (J * n) @ rh(pos[1]))
    assert b["flight_core"] + b["flight_shell"] + b["flight_open"] == pytest.approx(
        flight, rel=1e-12)
    assert b["P"] - b["P0"] == pytest.approx(
        b["flight_core"] + b["flight_shell"] + b["flight_open"] + b["collision_core"]
        + b["collision_shell"], rel=1e-13)


def test_budget_is_compiled_out_unless_named_and_changes_no_trajectory():
    plain = Scene(**{**SMALL, "observables": ("radius", "radial_momentum", "collisions")})
    a, b = build_system(plain, 1), build_system(Scene(**SMALL), 1)
    assert not a.engine.config.flags["BUDGET"] and b.engine.config.flags["BUDGET"]
    assert a.engine.state_dict()["state.x.momentum_budget.sums"].size == 0
    for t in (50.0, 600.0):
        a.engine.run_until(t * a.t_c)
        b.engine.run_until(t * b.t_c)
        assert np.array_equal(a.engine.positions(), b.engine.positions())
        assert np.array_equal(a.engine.velocities, b.engine.velocities)
    with pytest.raises(ValueError, match="without effect .momentum_budget."):
        a.engine.readout("momentum_budget")
    with pytest.raises(ValueError, match="belongs to"):
        Scene(**SMALL, effects={"momentum_budget": {"centre": [1, 2]}})


def test_budget_closes_with_removals_and_in_3d(tmp_path):
    hop = Scene(name="hb", box=60.0, phi=0.45, t_end=200.0, n_samples=8, seeds=(3,),
                effects={"hopping": {"kappa": 0.0, "every": 5}},
                observables=("momentum_budget", "removed"))
    res = run_scene(hop)
    b = _budget(res)
    assert res.series["removed"][-1] > 10 and b["removed"][-1] != 0
    terms = sum(b[k] for k in BUDGET_FIELDS[2:8])
    np.testing.assert_allclose(b["P"] - b["P0"], terms, rtol=1e-11, atol=1e-11)
    d3 = Scene(name="b3", dim=3, box=30.0, t_end=300.0, n_samples=8, seeds=(2,),
               observables=("momentum_budget",))
    b = _budget(run_scene(d3))
    assert b["P0"][0] == pytest.approx(6.0)
    np.testing.assert_allclose(b["P"] - b["P0"], sum(b[k] for k in BUDGET_FIELDS[2:8]),
                               rtol=1e-12, atol=1e-12)


def test_restart_with_the_budget_is_bit_identical(tmp_path):
    s = Scene(**SMALL)
    full = run_scene(s)
    ck = tmp_path / "ck.npz"
    run_scene(s, checkpoint=ck, stop_after_samples=5)
    resumed = run_scene(s, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(full.series["momentum_budget"],
                                  resumed.series["momentum_budget"])
