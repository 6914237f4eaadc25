"""Correctness of the event-driven engine: conservation, exact event sequence against a
brute-force O(N^2) search, robustness (touching pairs, simultaneous events, re-based
clock, collapse guard), input validation."""
import itertools
import math

import numpy as np
import pytest

import sim
from sim.core.engine import Engine, InelasticCollapseError, closest_pair
from sim.core.state import STATUS
from sim.initial import random_packing


def gas(n, box, dim, seed, speed=1.0):
    rng = np.random.default_rng(seed)
    pos = random_packing(n, box, dim, rng)
    vel = rng.normal(size=pos.shape) * speed
    vel -= vel.mean(axis=0)
    return pos, vel


def min_distance(pos, box):
    return closest_pair(np.atleast_2d(pos.T).T if pos.ndim == 1 else pos, box)[2]


# ---- brute force reference -------------------------------------------------------
def brute_force(pos, vel, box, n_coll, r=1.0, delta=0.0):
    """O(N^2) next-event search: the list of (time, i, j) of the first n_coll collisions."""
    pos = pos.astype(float).copy()
    vel = vel.astype(float).copy()
    t = 0.0
    out = []
    n = len(pos)
    for _ in range(n_coll):
        best, bi, bj = np.inf, -1, -1
        for i, j in itertools.combinations(range(n), 2):
            dr = pos[j] - pos[i]
            dr -= box * np.round(dr / box)
            dv = vel[j] - vel[i]
            b = dr @ dv
            if b >= 0:
                continue
            c = dr @ dr - 1.0
            disc = b * b - (dv @ dv) * c
            if disc <= 0:
                continue
            dt = max(c / (-b + math.sqrt(disc)), 0.0)
            if dt < best:
                best, bi, bj = dt, i, j
        if bi < 0:
            break
        pos += vel * best
        t += best
        dr = pos[bj] - pos[bi]
        dr -= box * np.round(dr / box)
        nrm = dr / np.linalg.norm(dr)
        un = nrm @ (vel[bi] - vel[bj])
        rr = r if un > delta else 1.0
        vel[bi] -= 0.5 * (1 + rr) * un * nrm
        vel[bj] += 0.5 * (1 + rr) * un * nrm
        out.append((t, min(bi, bj), max(bi, bj)))
    return out, pos, vel


def engine_sequence(eng, n_coll, t_max=1e9):
    """Collisions of the engine one event at a time: (time, i, j)."""
    seq = []
    before = eng.particle_collisions
    while len(seq) < n_coll:
        c0 = eng.collisions
        status = eng.step(t_max, 1)
        if status != STATUS["CHUNK"]:
            break
        if eng.collisions != c0:
            after = eng.particle_collisions
            ij = np.flatnonzero(after != before)
            before = after
            seq.append((eng.last_event_time, int(ij[0]), int(ij[-1])))
    return seq


@pytest.mark.parametrize("dim,n,box,r,delta", [(2, 24, 8.0, 1.0, 0.0),
                                                (2, 30, 9.0, 0.5, 0.3),
                                                (1, 8, 20.0, 1.0, 0.0),
                                                (3, 16, 5.0, 0.8, 0.0)])
def test_event_sequence_matches_brute_force(dim, n, box, r, delta):
    pos, vel = gas(n, box, dim, seed=3)
    # 120 collisions: long enough to cross cells and boxes, short enough that chaos
    # amplifies round-off differences to no more than ~1e-8
    ref, ref_pos, ref_vel = brute_force(pos, vel, box, 60 if dim == 3 else 120, r=r,
                                        delta=delta)
    eng = Engine(pos, vel, box, restitution=r, delta=delta)
    seq = engine_sequence(eng, len(ref))
    assert len(seq) == len(ref)
    for (t1, i1, j1), (t2, i2, j2) in zip(seq, ref):
        assert (i1, j1) == (i2, j2)
        assert t1 == pytest.approx(t2, rel=1e-7, abs=1e-12)
    t_last = ref[-1][0]
    eng.run_until(t_last)
    assert np.allclose(eng.velocities.reshape(ref_vel.shape), ref_vel, atol=1e-6)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_elastic_conservation_long_run(dim):
    box = {1: 400.0, 2: 30.0, 3: 10.0}[dim]
    n = {1: 200, 2: 180, 3: 150}[dim]
    pos, vel = gas(n, box, dim, seed=1)
    e0 = 0.5 * np.sum(vel ** 2)
    p0 = vel.sum(axis=0)
    res = sim.evolve(pos if dim > 1 else pos[:, 0], vel if dim > 1 else vel[:, 0],
                     box, 2000.0)
    v = res.velocities.reshape(vel.shape)
    assert res.collisions > 50_000
    assert abs(0.5 * np.sum(v ** 2) - e0) / e0 < 1e-12
    assert np.max(np.abs(v.sum(axis=0) - p0)) < 1e-10 * math.sqrt(2 * e0)
    assert min_distance(res.positions.reshape(pos.shape), box) > 1.0 - 1e-9
    assert np.all((res.positions >= 0) & (res.positions < box))


def test_split_runs_are_bit_identical():
    pos, vel = gas(150, 30.0, 2, seed=5)
    a = Engine(pos, vel, 30.0, restitution=0.3, delta=0.05)
    b = Engine(pos, vel, 30.0, restitution=0.3, delta=0.05)
    a.run_until(300.0)
    for t in np.linspace(0.1, 300.0, 77):
        b.positions(t)                      # looking must not perturb anything
        b.run_until(t, chunk_events=97)
    sa, sb = a.state_dict(), b.state_dict()
    assert sa.keys() == sb.keys()
    for name in sa:
        np.testing.assert_array_equal(sa[name], sb[name], err_msg=name)


def test_huge_page_allocation_keeps_rows_aligned_and_the_trajectory(monkeypatch):
    """Big state arrays start on a huge-page boundary and are offered for transparent
    huge pages, every one on a cache line, filled as asked; a run whose arrays all went
    that way (the threshold lowered to one 4 KiB page) is bit for bit the run on plain
    ones."""
    from pathlib import Path

    from sim.core import state
    big = state._aligned((70_000, 8), np.float64, 0.0)
    assert big.shape == (70_000, 8) and big.flags.c_contiguous and not big.any()
    assert big.ctypes.data % state.HUGE_PAGE == 0
    small = state._aligned((5, 12), np.int32, -1)
    assert small.ctypes.data % 64 == 0 and np.all(small == -1)
    thp = Path("/sys/kernel/mm/transparent_hugepage/enabled")
    if thp.exists() and "[never]" not in thp.read_text():
        assert state._advise_huge_pages(big.ctypes.data, state.HUGE_PAGE)
    pos, vel = gas(150, 30.0, 2, seed=5)
    ref = Engine(pos, vel, 30.0, restitution=0.3, delta=0.05)
    ref.run_until(200.0)
    monkeypatch.setattr(state, "HUGE_PAGE", 4096)
    eng = Engine(pos, vel, 30.0, restitution=0.3, delta=0.05)
    arrays = state.named_arrays(eng._state)
    for name in ("p.F", "p.I", "c.head"):
        assert arrays[name].nbytes >= 4096 and arrays[name].ctypes.data % 4096 == 0, name
    eng.run_until(200.0)
    sa, sb = ref.state_dict(), eng.state_dict()
    assert ref.collisions > 1000
    for name in sa:
        np.testing.assert_array_equal(sa[name], sb[name], err_msg=name)


def test_rebased_clock_agrees_and_keeps_precision():
    # elastic rods are not chaotic (velocities are exchanged), so a re-based and a
    # plain clock must agree to round-off over thousands of collisions
    # (the clock shifts by whole turns of the event calendar, so it re-bases at most
    # once per turn: here a turn is 16 time units)
    pos, vel = gas(60, 200.0, 1, seed=7)
    a = Engine(pos, vel, 200.0, rebase_interval=1.0)
    b = Engine(pos, vel, 200.0, rebase_interval=1e300)
    a.run_until(500.0)
    b.run_until(500.0)
    assert a.collisions > 5000
    assert a.counter("rebases") > 10 and b.counter("rebases") == 0
    assert a.collisions == b.collisions
    assert np.allclose(a.positions(), b.positions(), atol=1e-8)


def test_slow_particle_at_late_times_keeps_full_precision():
    # two rods drifting for t = 1e7: with a re-based clock the position error stays at
    # round-off of the position, not of the clock
    box = 1000.0
    pos = np.array([10.0, 500.0])
    vel = np.array([1e-5, -3e-6])
    e = Engine(pos, vel, box)
    e.run_until(1e7)
    x = e.positions()
    exact = np.mod(pos + vel * 1e7, box)
    # they never meet (they do: gap 490 closes at speed 1.3e-5 at t = 3.77e7 > 1e7)
    assert e.collisions == 0
    assert np.max(np.abs(x - exact)) < 1e-9


def test_touching_and_simultaneous_collisions():
    # a rod hits a touching row of three at rest: four-way simultaneous contacts
    box = 50.0
    pos = np.array([[10.0, 10.0], [11.0, 10.0], [12.0, 10.0], [13.0, 10.0],
                     [25.0, 25.0], [25.0, 26.0]])
    vel = np.zeros_like(pos)
    vel[0] = [1.0, 0.0]
    vel[4] = [0.0, 0.5]          # touching and approaching: collides at t = 0
    e = Engine(pos, vel, box)
    e.run_until(5.0)
    v = e.velocities
    assert e.collisions >= 4
    np.testing.assert_allclose(v[3], [1.0, 0.0], atol=1e-12)     # Newton's cradle
    np.testing.assert_allclose(v[:3], 0.0, atol=1e-12)
    np.testing.assert_allclose(v[4], [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(v[5], [0.0, 0.5], atol=1e-12)
    assert min_distance(e.positions(), box) > 1.0 - 1e-12


def test_four_particle_impulse_on_a_lattice_is_symmetric():
    box = 41.0
    g = np.arange(0.5, box, 2.0)
    X, Y = np.meshgrid(g, g)
    pos = np.c_[X.ravel(), Y.ravel()]
    c = np.array([20.5, 20.5])
    keep = np.linalg.norm(pos - c, axis=1) > 1.6
    pos = pos[keep]
    dirs = np.array([[1, 0], [0, 1], [-1, 0], [0, -1]], float)
    pos = np.vstack([c + 0.75 * dirs, pos])
    vel = np.zeros_like(pos)
    vel[:4] = dirs
    e = Engine(pos, vel, box, restitution=0.5, delta=1e-3)
    e.run_until(8.0)
    x = e.positions() - c
    v = e.velocities
    mom = v.sum(axis=0)
    assert np.max(np.abs(mom)) < 1e-12
    # the x-reflection of the state is the state
    key = np.lexsort((np.round(x[:, 1], 6), np.round(x[:, 0], 6)))
    xr = x * [-1, 1]
    keyr = np.lexsort((np.round(xr[:, 1], 6), np.round(xr[:, 0], 6)))
    np.testing.assert_allclose(x[key], xr[keyr], atol=1e-9)


def test_stationary_particles_schedule_nothing():
    rng = np.random.default_rng(0)
    box = 60.0
    pos = random_packing(700, box, 2, rng)
    vel = np.zeros_like(pos)
    vel[0] = [1.0, 0.3]
    e = Engine(pos, vel, box, restitution=0.2, delta=1e-3)
    assert e.counter("scheduled") == 1
    e.run_until(5.0)
    moving = e.counter("moving")
    assert 1 < moving < 100
    assert e.counter("scheduled") == moving


def test_inelastic_collapse_is_detected_not_a_hang():
    # a rod hits a touching chain of 20 with r = 0.3 and no velocity scale: an endless
    # cascade of zero-time collisions inside the chain
    pos = np.r_[0.0, 2.0 + np.arange(20.0)] + 10.0
    vel = np.zeros(21)
    vel[0] = 1.0
    e = Engine(pos, vel, 100.0, restitution=0.3, delta=0.0)
    with pytest.raises(InelasticCollapseError, match="delta > 0"):
        e.run_until(10.0)
    assert e.time == pytest.approx(1.0)
    # the same with a velocity scale runs to the end and conserves momentum
    e = Engine(pos, vel, 100.0, restitution=0.3, delta=1e-3)
    e.run_until(10.0)
    assert e.time == 10.0
    assert e.velocities.sum() == pytest.approx(1.0, rel=1e-12)


def test_symmetric_three_body_cascade_ends_at_rest():
    # r = 0.05 < 7 - 4 sqrt(3): the zero-time cascade ends with all three rods at rest,
    # which is the correct (sticky) limit, not a collapse
    e = Engine(np.array([10.0, 12.0, 14.0]), np.array([1.0, 0.0, -1.0]), 50.0,
               restitution=0.05)
    e.run_until(3.0)
    np.testing.assert_array_equal(e.velocities, 0.0)
    np.testing.assert_allclose(e.positions(), [11.0, 12.0, 13.0], atol=1e-12)


def test_reflecting_walls():
    rng = np.random.default_rng(2)
    box = 12.0
    pos = random_packing(40, box - 1.0, 2, rng) * ((box - 1.0) / (box - 1.0))
    pos = pos * 0.0 + pos  # in [0, 11): shift into [0.5, 11.5] after the check below
    pos = np.clip(pos, 0, box - 1.0 - 1e-12) + 0.5
    # clipping could create overlaps near the edge; drop them
    keep = [0]
    for i in range(1, len(pos)):
        if np.min(np.linalg.norm(pos[keep] - pos[i], axis=1)) >= 1.0:
            keep.append(i)
    pos = pos[keep]
    vel = rng.normal(size=pos.shape)
    e0 = 0.5 * np.sum(vel ** 2)
    e = Engine(pos, vel, box, walls=True)
    e.run_until(300.0)
    x = e.positions()
    assert e.counter("walls") > 100
    assert np.all(x >= 0.5 - 1e-9) and np.all(x <= box - 0.5 + 1e-9)
    assert abs(0.5 * np.sum(e.velocities ** 2) - e0) / e0 < 1e-12


@pytest.mark.parametrize("bad,match", [
    (dict(positions=np.zeros((3, 4))), "shape"),
    (dict(velocities=np.zeros((2, 2))), "shape of positions"),
    (dict(positions=np.array([[1.0, 1.0], [1.5, 1.0], [5.0, 5.0]])), "overlap"),
    (dict(positions=np.array([[1.0, np.nan], [3.0, 1.0], [5.0, 5.0]])), "NaN"),
    (dict(velocities=np.array([[1.0, np.inf], [0, 0], [0, 0]])), "NaN or inf"),
    (dict(restitution=1.5), "restitution"),
    (dict(restitution=-0.1), "restitution"),
    (dict(delta=-1.0), "delta"),
    (dict(box=2.0), "box"),
    (dict(box=-5.0), "box"),
    (dict(t_end=-1.0), "t_end"),
    (dict(t_end=np.nan), "t_end"),
])
def test_evolve_rejects_bad_input(bad, match):
    args = dict(positions=np.array([[1.0, 1.0], [3.0, 1.0], [5.0, 5.0]]),
                velocities=np.zeros((3, 2)), box=10.0, t_end=1.0, restitution=1.0,
                delta=0.0)
    args.update(bad)
    with pytest.raises(ValueError, match=match):
        sim.evolve(**args)


def test_evolve_result_wrapped_and_shaped():
    pos = np.array([0.5, 3.0, 7.0])
    vel = np.array([-1.0, 0.0, 0.0])
    res = sim.evolve(pos, vel, 10.0, 3.0)
    assert res.positions.shape == (3,)
    assert np.all((res.positions >= 0) & (res.positions < 10.0))
    # rod 0 crosses the boundary, hits rod 2 from the right at t = 2.5 and stops
    assert res.collisions == 1
    np.testing.assert_allclose(np.sort(res.velocities), [-1.0, 0.0, 0.0])


def test_bad_run_arguments_and_no_stepping_after_collapse():
    pos = np.r_[0.0, 2.0 + np.arange(20.0)] + 10.0
    vel = np.zeros(21)
    vel[0] = 1.0
    e = Engine(pos, vel, 100.0, restitution=0.3, delta=0.0)
    with pytest.raises(ValueError, match="chunk_events"):
        e.run_until(1.0, chunk_events=0)
    with pytest.raises(InelasticCollapseError):
        e.run_until(10.0)
    with pytest.raises(InelasticCollapseError, match="cannot be run further"):
        e.run_until(20.0)
    for kw, match in ((dict(rebase_interval=float("nan")), "rebase_interval"),
                      (dict(collapse_count=0), "collapse_count")):
        with pytest.raises(ValueError, match=match):
            Engine(pos, vel, 100.0, **kw)


def test_sticky_sparse_ring_and_event_budget():
    from sim.core.sticky1d import sticky_1d
    r = sticky_1d([0.0, 1.5], [0.0, 1.0], 1e10, 1.0)       # a huge ring: no false merge
    assert len(r.merge_times) == 0
    x = np.arange(10) * 2.0
    v = np.zeros(10)
    v[0] = 1.0
    with pytest.raises(ValueError, match="max_events"):
        sticky_1d(x, v, 20.0, 1e6, max_events=3)
    with pytest.raises(ValueError, match="at least one rod"):
        sticky_1d([], [], 10.0, 1.0)


@pytest.mark.parametrize("dim, periodic", [(1, True), (2, True), (3, True), (2, False)])
def test_the_overlap_check_finds_what_the_closest_pair_finds(dim, periodic):
    """The engine's overlap check (closest_overlapping_pair: only the pairs within
    reach) against the nearest-neighbour search (closest_pair), on points that overlap
    in many places, across the periodic boundary too, and on a packing with none."""
    from sim.core.engine import closest_overlapping_pair

    box = 12.0
    for seed in range(6):
        rng = np.random.default_rng(seed)
        pos = rng.random((40, dim)) * box
        pos[0, 0], pos[1, 0] = 0.05, box - 0.05 * seed     # a pair across the boundary
        if dim > 1:
            pos[1, 1:] = pos[0, 1:]
        i, j, dist = closest_pair(pos, box, periodic=periodic)
        for reach in (0.999999999, 0.3, 1e-3):
            a, b, d = closest_overlapping_pair(pos, box, reach, periodic=periodic)
            if dist < reach:
                assert d == pytest.approx(dist, rel=1e-12) and {a, b} != {-1}
                assert np.isclose(min_distance(pos[[a, b]], box) if periodic else
                                  np.linalg.norm(pos[a] - pos[b]), d)
            else:
                assert (a, b, d) == (-1, -1, np.inf)
    pos = random_packing({1: 8, 2: 200, 3: 500}[dim], 40.0, dim, np.random.default_rng(1))
    assert closest_overlapping_pair(pos, 40.0, 1.0 - 1e-9, periodic) == (-1, -1, np.inf)
    touching = np.zeros((3, dim))
    touching[:, 0] = [2.0, 2.5, 7.0]                  # exactly `reach` apart: not nearer
    assert closest_overlapping_pair(touching, 12.0, 0.5, periodic) == (-1, -1, np.inf)
    assert closest_overlapping_pair(touching, 12.0, 0.5000001, periodic)[:2] == (0, 1)
