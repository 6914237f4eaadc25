"""One measurement of benchmarks/engine.py, run in its own process with whatever `sim` is
first on the path (this checkout, or an older one given by --baseline), so two engines
are measured side by side in one benchmark run. Prints one JSON line.

    python benchmarks/_engine_worker.py '{"case": "gas", "n": 10000, ...}'

Works with this tree's API and with granular-shock 0.1's (sim.engine, sim.configs).
"""
from __future__ import annotations

import os

for _var in ("NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
             "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import sim  # noqa: E402

# (decided on the package found first: an editable install of this tree may still answer
# for submodules that an older checkout does not have)
NEW = hasattr(sim, "build_system")
if NEW:                                  # this tree
    from sim import Engine
    from sim.core.state import spatial_order
    from sim.initial import impulse, number_for_phi, random_packing
else:                                    # granular-shock 0.1
    from sim.configs import impulse, number_for_phi, random_packing, spatial_order
    from sim.engine import Engine

PHI, V0, R_SHOCK, DELTA = 0.2, 1.0, 0.1, 1e-4
COUNTERS = ("collisions", "events", "invalid", "crossings")


def counters(e):
    return {k: e.counter(k) for k in COUNTERS}


def gas(n, seed, dim=2):
    box = (n * (math.pi / 4.0 if dim == 2 else math.pi / 6.0) / PHI) ** (1.0 / dim)
    rng = np.random.default_rng(seed)
    pos = random_packing(n, box, dim, rng)
    pos = pos[spatial_order(pos)]
    vel = rng.standard_normal((n, dim))
    vel -= vel.mean(axis=0)
    vel /= math.sqrt(np.mean(np.sum(vel ** 2, axis=1)))
    return pos, vel, box


def shock(box, seed, lam=0.0):
    n = number_for_phi(PHI, box, 2)
    rng = np.random.default_rng(seed)
    ip, iv = impulse(2, (box / 2.0, box / 2.0), V0)
    pos = random_packing(n - 4, box, 2, rng, fixed=ip)
    bg = pos[4:]
    pos = np.concatenate([pos[:4], bg[spatial_order(bg)]])
    vel = np.zeros_like(pos)
    vel[:4] = iv
    return pos, vel


def particles(spec, pos, box, rng_seed):
    """Engine effects and positions of the gas's particle kind: "plain" (unit smooth
    disks), "bidisperse" (sizes 1:1.4, equal numbers, mass ~ area, repacked at the same
    area fraction), "spin" (rough unit disks, beta = 0)."""
    kind = spec.get("particles", "plain")
    n, dim = pos.shape
    if kind == "plain":
        return pos, {}, box
    if kind == "spin":
        return pos, {"spin": {"beta": 0.0}}, box
    small = 1.0 / (0.5 + 0.5 * 1.4)
    d = np.r_[np.full(n // 2, 1.4 * small), np.full(n - n // 2, small)]
    box = box * np.mean(d ** dim) ** (1.0 / dim)          # the same area fraction
    p = random_packing(n, box, dim, np.random.default_rng(rng_seed), diameters=d)
    order = spatial_order(p)
    return p[order], {"sizes": {"diameters": d[order]}}, box


def experiment(spec):
    """Controlled experiments on the memory system (benchmarks/engine.py, case memory):
    spec["hugepages"] = False stops numpy from asking for transparent huge pages for
    its large arrays (it does, with madvise, from 4 MiB up); spec["storage"] = "random"
    stores the particles in a random order instead of the engine's cell order (the
    trajectory is the same up to ties: only the memory addresses change)."""
    if spec.get("hugepages") is False:
        from numpy._core import multiarray
        multiarray._set_madvise_hugepage(False)
    if spec.get("storage") == "random":
        import sim.core.engine as core_engine
        rng = np.random.default_rng(777)
        core_engine.cell_index = lambda cellc, nc: rng.permutation(len(cellc))


def huge_kib() -> int:
    """Anonymous memory of this process in transparent huge pages (KiB), -1 if unknown."""
    try:
        for line in open("/proc/self/smaps_rollup"):
            if line.startswith("AnonHugePages:"):
                return int(line.split()[1])
    except OSError:
        pass
    return -1


def run_gas(spec):
    experiment(spec)
    pos, vel, box = gas(spec["n"], spec.get("seed", 0), spec.get("dim", 2))
    kw = {"diagnostics": True} if spec.get("diagnostics") else {}
    if spec.get("lookahead"):
        kw["lookahead"] = True
    if spec.get("particles", "plain") != "plain":
        pos, kw["effects"], box = particles(spec, pos, box, spec.get("seed", 0))
    e = Engine(pos, vel, box, **kw)
    # collisions per unit time: spec["rate"] per particle (0.455 for unit rms speed at
    # phi = 0.2 in 2D, 1.37 in 3D; 0.644, the historical default, gives 2D windows of
    # 0.71 times spec["collisions"])
    rate = spec.get("rate", 0.644) * spec["n"]
    warm = spec.get("warm", 2.0)                  # time units of warm-up
    e.run_until(warm)
    c0 = counters(e)
    p0 = e.counter("pair_checks") if spec.get("diagnostics") else 0
    t0, w0 = time.process_time(), time.perf_counter()
    e.run_until(warm + spec["collisions"] / rate)
    cpu, wall = time.process_time() - t0, time.perf_counter() - w0
    c1 = counters(e)
    out = {k: c1[k] - c0[k] for k in COUNTERS}
    out.update(wall_s=wall, cpu_s=cpu, n=spec["n"], huge_kib=huge_kib(),
               bytes_per_particle=getattr(e, "state_bytes_per_particle", None))
    if spec.get("diagnostics"):
        out["pair_checks"] = e.counter("pair_checks") - p0
    if spec.get("checksum"):
        x = e.positions()
        out["checksum"] = float(np.sum(x * np.arange(1, len(x) + 1)[:, None]))
    return out


def run_shock(spec):
    """The paper's scene (or another box): the cost decade by decade to t_end (t_c)."""
    box = spec["box"]
    pos, vel = shock(box, spec.get("seed", 1))
    if spec.get("shuffle"):
        rng = np.random.default_rng(12345)
        perm = rng.permutation(len(pos))
        pos, vel = pos[perm], vel[perm]
    v0 = spec.get("v0", V0)
    vel = vel * (v0 / V0)
    t_c = 1.0 / (v0 * math.sqrt(len(pos) / box ** 2))
    effects = dict(spec.get("effects", {}))
    if spec.get("hopping"):
        effects["hopping"] = spec["hopping"]
    kw = {"effects": effects} if effects else {}
    if spec.get("lookahead"):
        kw["lookahead"] = True
    w0 = time.perf_counter()
    e = Engine(pos, vel, box, restitution=R_SHOCK, delta=spec.get("delta", DELTA), **kw)
    build = time.perf_counter() - w0
    decades = []
    t0, c0 = time.perf_counter(), time.process_time()
    prev = counters(e)
    t = 10.0
    while t <= spec["t_end"] * 1.0001:
        e.run_until(t * t_c)
        now, cnow = time.perf_counter(), time.process_time()
        c = counters(e)
        decades.append({"t": t, "wall_s": now - t0, "cpu_s": cnow - c0,
                        **{k: c[k] - prev[k] for k in COUNTERS}, "moving": e.counter("moving")})
        prev, t0, c0 = c, now, cnow
        t *= 10.0
    out = {"wall_s": sum(d["wall_s"] for d in decades),
           "cpu_s": sum(d["cpu_s"] for d in decades), "build_s": build,
           "decades": decades, **counters(e), "n": len(pos),
           "bytes_per_particle": getattr(e, "state_bytes_per_particle", None)}
    if spec.get("hopping"):
        out.update(hop_tests=e.counter("hop_tests"), removed=e.counter("removed"))
    if spec.get("shuffle") or spec.get("fingerprint"):
        x = e.positions()
        out["positions_checksum"] = float(np.sum(x * np.arange(1, len(x) + 1)[:, None]))
        if spec.get("shuffle"):
            inv = np.empty_like(perm)
            inv[perm] = np.arange(len(perm))
            out["positions_checksum"] = float(np.sum(x[inv] * np.arange(1, len(x) + 1)[:, None]))
    return out


def run_ambient(spec):
    """A paper-scale ambient variant through the scene machinery (this tree only): every
    particle moves from the start, so after a warm-up of 20 t_c a window of about
    spec["collisions"] collisions measures the cost per collision of the whole run."""
    from sim import Scene, build_system
    lam = spec["lam"]
    sc = Scene(name="amb", box=spec["box"], t_end=spec["t_end"], seeds=(1,),
               effects={"ambient": {"lam": lam}}, observables=("collisions",))
    sy = build_system(sc, 1)
    e = sy.engine
    t_warm = 20.0
    e.run_until(t_warm * sy.t_c)
    per_tc = e.counter("collisions") / t_warm
    t_win = min(spec["t_end"] - t_warm, spec["collisions"] / per_tc)
    c0 = counters(e)
    t0 = time.perf_counter()
    e.run_until((t_warm + t_win) * sy.t_c)
    wall = time.perf_counter() - t0
    c1 = counters(e)
    return {"wall_s": wall, **{k: c1[k] - c0[k] for k in COUNTERS}, "n": e.n,
            "moving": e.counter("moving"), "t_window": [t_warm, t_warm + t_win]}


def run_latency(spec):
    """What one access to memory costs here, by footprint: a chase through a random
    cycle of cache lines (each load's address comes from the one before: the latency)
    and as many independent loads from random lines (addresses known ahead: the
    hardware overlaps them), in an array of spec["mib"] MiB allocated as the engine's
    state is (sim.core.state._aligned: huge pages from 2 MiB). ns per load."""
    from numba import njit

    from sim.core.state import _aligned

    @njit(cache=True)
    def sattolo(nxt, seed):
        np.random.seed(seed)
        n = nxt.size // 8
        perm = np.arange(n)
        for i in range(n - 1, 0, -1):         # one cycle through every line
            j = np.random.randint(0, i)
            perm[i], perm[j] = perm[j], perm[i]
        for i in range(n):
            nxt[8 * i] = 8 * perm[i]

    @njit(cache=True)
    def chase(nxt, steps):
        k = 0
        for _ in range(steps):
            k = nxt[k]
        return k

    @njit(cache=True)
    def gather(nxt, idx):
        s = 0
        for m in range(idx.size):
            s += nxt[idx[m]]
        return s

    lines = max(8, int(spec["mib"] * 2 ** 20) // 64)
    nxt = _aligned((lines * 8,), np.int64)
    sattolo(nxt, 7)
    steps = int(spec.get("loads", 2e7))
    idx = 8 * np.random.default_rng(3).integers(0, lines, steps)
    chase(nxt, 1000), gather(nxt, idx[:1000])            # compiled, pages touched
    chase(nxt, min(steps, 4 * lines))                    # warm: caches and TLB
    t0 = time.perf_counter()
    chase(nxt, steps)
    t_chase = time.perf_counter() - t0
    t0 = time.perf_counter()
    gather(nxt, idx)
    t_gather = time.perf_counter() - t0
    return {"mib": spec["mib"], "loads": steps, "chase_ns": 1e9 * t_chase / steps,
            "independent_ns": 1e9 * t_gather / steps, "huge_kib": huge_kib()}


if __name__ == "__main__":
    spec = json.loads(sys.argv[1])
    fn = {"gas": run_gas, "shock": run_shock, "ambient": run_ambient,
          "latency": run_latency}[spec["case"]]
    res = fn(spec)
    res["engine"] = "this tree" if NEW else "0.1"
    print(json.dumps(res))
