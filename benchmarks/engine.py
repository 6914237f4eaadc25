"""Speed of the event-driven engine on one core, side by side with an older engine and
with the fastest C code we know, in one run.

    python benchmarks/engine.py [--quick] [--baseline SRC] [--c2d BIN]
                                [--cases gas,scaling,memory,variants,sizes,particles,paper,
                                         order,ambient,big,hopping,counts,
                                         lookahead]
                                [--variant NAME=SRC ...] [--sizes DIM:N,...]
                                [--pair CPU2] [--out FILE]

Every measurement runs in its own process (benchmarks/_engine_worker.py) pinned to one
core, alternating between the engines, so load and cache state hit them alike:

* gas: elastic disks at area fraction 0.2, N = 1e4, 1e5, 1e6 (RSA packing, Gaussian
  velocities, unit rms speed; 2 time units of warm-up, then a window of collisions):
  M collisions/s for this tree, the baseline (--baseline: a checkout of an older commit,
  e.g. `git worktree add ../baseline 603d4f7`) and the 2D C code (--c2d: the binary
  `mdhdd` of l09rin/EDMD, Cylinder2D/harddisks.c, built outside this repository), with
  events, stale predictions and cell crossings per collision and the state's bytes per
  particle; the cost per collision at N = 1e5 over N = 1e4;
* scaling: the gas at N = 1e4, 1e5, 1e6, 4e6 (2D) and 1e4, 1e6 (3D), short windows
  (minutes in all): M collisions/s of this tree, the baseline and the C code (2D), and
  each one's cost per collision over its own at N = 1e4;
* memory: the gas at N = 1e5, 1e6 (and 1e4) as it is, without transparent huge pages
  and in a random storage order: what the TLB and the cell order are worth;
* variants: source trees side by side (--variant NAME=SRC) on the gas at --sizes;
* lookahead: one run on two cores (Engine(lookahead=True)) against one core, on the gas
  at --sizes and on case long's blast (wall time; each process may use both cores);
* sizes: the gas at N = 1e4 ... 2e5, the cost per collision beside the state's size
  over the last-level cache (where it steps up, and that the work does not);
* particles: the gas with unit smooth disks, a bidisperse 1:1.4 mixture and rough disks
  (spin), alternating: the cost per collision of particle data;
* counts: pair checks per collision (the diagnostics kernel, a separate run);
* paper: the paper's shock scene (L = 1000, phi = 0.2, r = 0.1, delta = 1e-4, v0 = 1) to
  1e6 t_c, decade by decade, this tree against the baseline;
* order: the same scene with the particles given in a random order (this tree orders
  them itself) against the Morton-ordered input;
* ambient: a paper-scale ambient variant (Lambda = 1/800, L = 1000: every particle moves;
  a window of 2e7 collisions after 20 t_c) against the elastic gas of the same N;
* big: the shock at L = 3000 (2.3 M disks) to 1e7 t_c: its cost per collision in its
  last decade against the L = 1000 scene's last decade (minutes);
* --pair CPU2 (order, big): the two sides run at the same time, one on each core, so a
  busy machine slows both alike; ratios are taken pair by pair;
* hopping: the two hopping schedules (the paper's: all moving particles tested every
  100 collisions; per particle: after each of its collisions; v0 = 10, L = 1250, to
  2e6 t_c) against the baseline.

Time unit of the shock scene: t_c = 1 / (v0 sqrt(n)). Construction (packing, ordering,
cell lists) is timed apart and never counted in a rate.
"""
from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
WORKER = HERE / "_engine_worker.py"
CPU = "0"


# ---- running one measurement ------------------------------------------------------------
def start(spec: dict, src: Path | None = None, cpu: str | None = None) -> subprocess.Popen:
    """Start one case with the engine of `src` (a checkout; None: this tree) on `cpu`."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(src if src is not None else ROOT)
    cmd = ["taskset", "-c", cpu or CPU, sys.executable, str(WORKER), json.dumps(spec)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=tempfile.gettempdir())


def finish(p: subprocess.Popen) -> dict:
    stdout, stderr = p.communicate()
    if p.returncode != 0:
        raise RuntimeError(f"worker failed for {p.args[-1]}: {stderr[-2000:]}")
    return json.loads(stdout.strip().splitlines()[-1])


def worker(spec: dict, src: Path | None = None, cpu: str | None = None) -> dict:
    """Run one case with the engine of `src` (a checkout; None: this tree)."""
    return finish(start(spec, src, cpu))


def together(*jobs: tuple[dict, str]) -> list[dict]:
    """Run (spec, cpu) pairs at the same time, one process per core, so that each
    measurement shares the machine with the other (the --pair mode)."""
    return [finish(p) for p in [start(spec, cpu=cpu) for spec, cpu in jobs]]


def c2d(binary: str, n: int, collisions: float, warm: float = 2.0) -> dict:
    """The 2D C code (mdhdd) on an elastic gas of n disks at area fraction 0.2: it reads
    `input.dat` (N_particles, area_fraction, initial_configuration random, time, seed,
    write_interval, snapshots) from its working folder and prints one line
    `Simtime: t, Collisions: c, ...` per write interval; the rate is timed between the
    first line at t >= `warm` and the line where `collisions` more have happened."""
    rate = 0.644 * n
    interval = 0.5 if n < 2_000_000 else 0.25
    t_end = warm + 1.3 * collisions / rate + 4 * interval
    with tempfile.TemporaryDirectory() as d:
        Path(d, "input.dat").write_text(
            f"N_particles {n}\narea_fraction 0.2\ninitial_configuration random\n"
            f"time {t_end:.3f}\nwrite_interval {interval}\nsnapshots 1e9\nseed 1\n")
        p = subprocess.Popen(["taskset", "-c", CPU, "stdbuf", "-oL", binary, "input.dat"],
                             cwd=d, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True)
        start = None
        wraps = 0
        last = 0
        try:
            for line in p.stdout:
                if not line.startswith("Simtime:"):
                    continue
                now = time.perf_counter()
                cpu = _cpu_seconds(p.pid)
                f = line.replace(",", " ").split()
                t = float(f[1])
                c = int(f[3])
                if c < last:                  # its counter is an unsigned 32-bit int
                    wraps += 1
                last = c
                c += wraps << 32
                if start is None and t >= warm:
                    start = (now, c, cpu)
                elif start is not None and c - start[1] >= collisions:
                    return {"collisions": c - start[1], "wall_s": now - start[0],
                            "cpu_s": cpu - start[2]}
        finally:
            p.kill()
            p.wait()
    raise RuntimeError(f"{binary} ended before {collisions:g} collisions")


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of process `pid` so far (s), from /proc (clock ticks)."""
    f = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


def rate(r, clock="wall_s") -> float:
    """M collisions per second of wall time (or of CPU time: clock="cpu_s")."""
    return r["collisions"] / r[clock] / 1e6


def best(runs) -> dict:
    """The fastest of repeated runs (the least disturbed by the machine)."""
    return min(runs, key=lambda r: r["wall_s"] / max(r["collisions"], 1))


def table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join("---:" if i else ":---" for i in range(len(header))) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def fmt(x, p=3):
    return "—" if x is None else f"{x:.{p}g}"


# ---- the cases ----------------------------------------------------------------------------
def gas_spec(dim: int, n: int, collisions: float, warm: float = 1.0, **extra) -> dict:
    """The worker's spec of the elastic gas at fraction 0.2 in `dim` dimensions: `warm`
    time units of warm-up, then a window of about `collisions` collisions (0.455
    collisions per disk and 1.37 per sphere per unit of time at unit rms speed)."""
    return {"case": "gas", "n": n, "dim": dim, "warm": warm,
            "rate": 0.455 if dim == 2 else 1.37, "collisions": collisions, **extra}


def case_gas(args, out):
    ns = [10_000, 100_000] + ([] if args.quick else [1_000_000])
    coll = 1e6 if args.quick else 4e6
    rows, res = [], {}
    for n in ns:
        runs = {"this": [], "base": [], "c": []}
        for _ in range(args.repeats):
            runs["this"].append(worker({"case": "gas", "n": n, "collisions": coll}))
            if args.baseline:
                runs["base"].append(worker({"case": "gas", "n": n, "collisions": coll},
                                           args.baseline))
            if args.c2d:
                runs["c"].append(c2d(args.c2d, n, coll))
        b = {k: best(v) for k, v in runs.items() if v}
        res[n] = b
        t = b["this"]
        c = t["collisions"]
        rows.append([f"{n:.0e}", fmt(rate(t)), fmt(rate(b["base"])) if "base" in b else "—",
                     fmt(rate(b["c"])) if "c" in b else "—",
                     fmt(rate(t) / rate(b["c"])) if "c" in b else "—",
                     f"{t['events'] / c:.3f}", f"{t['invalid'] / c:.3f}",
                     f"{t['crossings'] / c:.3f}", fmt(t["bytes_per_particle"], 4)])
    header = ["N", "this tree (M coll/s)", "baseline", "C code", "this / C", "events/coll",
              "stale/coll", "crossings/coll", "bytes/particle"]
    text = table(header, rows)
    if 100_000 in res and 10_000 in res:
        ratio = rate(res[10_000]["this"]) / rate(res[100_000]["this"])
        text += f"\n\nCost per collision, N = 1e5 over N = 1e4: {ratio:.2f} (this tree)"
        if "c" in res[10_000]:
            text += (f", {rate(res[10_000]['c']) / rate(res[100_000]['c']):.2f} (C code)")
        if "base" in res[10_000]:
            text += (f", {rate(res[10_000]['base']) / rate(res[100_000]['base']):.2f} "
                     "(baseline)")
        text += "."
    out["gas"] = {str(k): v for k, v in res.items()}
    return text


def case_scaling(args, out):
    """The cost of a collision against N: the elastic gas at area (volume) fraction 0.2,
    N = 1e4, 1e5, 1e6 and 4e6 disks and 1e4, 1e6 spheres, this tree beside the baseline
    and (2D) the C code, alternating, best of --repeats; one time unit of warm-up (about
    1.3 collisions per particle), then a window of about 1e6 collisions (--quick: 4e5).
    The cost per collision over the same engine's at N = 1e4 (same dimension) is what
    issue 28 asks to keep flat. Rates are per second of the process's CPU time (on a
    shared machine a pinned process waits for its core; wall-time rates are in the
    JSON), best of --repeats by that clock."""
    cases = [(2, 10_000), (2, 100_000), (2, 1_000_000), (2, 4_000_000), (3, 10_000),
             (3, 1_000_000)]
    coll = 4e5 if args.quick else 1e6
    warm = 1.0
    engines = [("this", None)] + ([("base", args.baseline)] if args.baseline else [])
    res, rows = {}, []
    for dim, n in cases:
        runs = {k: [] for k, _ in engines}
        if args.c2d and dim == 2:
            runs["c"] = []
        for _ in range(args.repeats):
            for k, src in engines:
                runs[k].append(worker(gas_spec(dim, n, coll, warm=warm), src))
            if "c" in runs:
                runs["c"].append(c2d(args.c2d, n, coll, warm))
        b = {k: min(v, key=lambda r: r["cpu_s"] / r["collisions"]) for k, v in runs.items()}
        res[(dim, n)] = b
    cr = lambda r: rate(r, "cpu_s")  # noqa: E731
    for (dim, n), b in res.items():
        ref = res[(dim, 10_000)]
        t = b["this"]
        row = [f"{dim}D {n:.0e}"]
        for k in ("this", "base", "c"):
            if k in b:
                row += [fmt(cr(b[k])), f"{cr(ref[k]) / cr(b[k]):.2f}"]
            else:
                row += ["—", "—"]
        row += [fmt(cr(t) / cr(b["c"])) if "c" in b else "—",
                fmt(cr(t) / cr(b["base"])) if "base" in b else "—",
                f"{t['events'] / t['collisions']:.3f}",
                f"{t['crossings'] / t['collisions']:.3f}",
                f"{n * t['bytes_per_particle'] / 2 ** 20:.3g}"]
        rows.append(row)
    out["scaling"] = {f"{d}D {n}": v for (d, n), v in res.items()}
    return table(["N", "this tree (M coll/CPU s)", "cost / 1e4", "baseline", "cost / 1e4",
                  "C code", "cost / 1e4", "this / C", "this / baseline", "events/coll",
                  "crossings/coll", "state (MiB)"], rows)


def case_latency(args, out):
    """Where the growth of the cost per collision with N goes, in units of this
    machine's memory: the latency of one load from a random line (a chase: each address
    comes from the load before) and the cost of independent random loads (overlapped
    by the hardware), in arrays the size of the 2D gas's state at N = 1e4, 1e5, 1e6 and
    4e6, allocated as the state is (huge pages); then the gas at 1e4 and 1e6 (this tree,
    best of --repeats by CPU time). The extra cost of a collision at 1e6 over 1e4,
    divided by the extra latency of a load from main memory over one from the L3, is
    the number of loads per collision whose wait nothing hides (the prefetched ones
    are not among them)."""
    sizes = {"1e4": 1.46, "1e5": 14.5, "1e6": 145.0, "4e6": 581.0}     # MiB, the scaling case
    lat = {}
    for name, mib in sizes.items():
        runs = [worker({"case": "latency", "mib": mib, "loads": 1e7 if args.quick else 3e7})
                for _ in range(args.repeats)]
        lat[name] = min(runs, key=lambda r: r["chase_ns"])
    coll = 4e5 if args.quick else 1e6
    gas = {}
    for n in (10_000, 1_000_000):
        runs = [worker({"case": "gas", "n": n, "dim": 2, "warm": 1.0, "rate": 0.455,
                        "collisions": coll}) for _ in range(args.repeats)]
        gas[n] = min(runs, key=lambda r: r["cpu_s"] / r["collisions"])
    ns = {n: 1e9 * g["cpu_s"] / g["collisions"] for n, g in gas.items()}
    extra_ns = ns[1_000_000] - ns[10_000]
    miss_ns = lat["1e6"]["chase_ns"] - lat["1e4"]["chase_ns"]
    exposed = extra_ns / miss_ns
    events = gas[1_000_000]["events"] / gas[1_000_000]["collisions"]
    target = 1.5 * ns[10_000]
    out["latency"] = {"loads": lat, "gas": {str(k): v for k, v in gas.items()},
                      "ns_per_collision": {str(k): v for k, v in ns.items()},
                      "exposed_loads_per_collision": exposed}
    rows = [[name, f"{r['mib']:.4g}", f"{r['chase_ns']:.1f}", f"{r['independent_ns']:.2f}",
             f"{r['huge_kib'] / 1024:.0f}"] for name, r in lat.items()]
    text = table(["state of the gas at N", "MiB", "latency: dependent load (ns)",
                  "independent random load (ns)", "huge pages (MiB)"], rows)
    text += (f"\n\nThe gas: {ns[10_000]:.0f} ns of CPU per collision at N = 1e4, "
             f"{ns[1_000_000]:.0f} ns at 1e6 ({ns[1_000_000] / ns[10_000]:.2f}x); the "
             f"{extra_ns:.0f} ns more are **{exposed:.1f} loads per collision** "
             f"({exposed / events:.1f} per event, {events:.2f} events per collision) that "
             f"wait the full {miss_ns:.0f} ns more of a load from main memory than from the "
             f"L3. Within 1.5x of 1e4 ({target:.0f} ns) would leave room for "
             f"{max(0.0, (target - ns[10_000]) / miss_ns):.1f} such loads per collision.")
    return text


def case_memory(args, out):
    """Where the time of a collision goes at large N, by controlled experiments (this
    machine gives no hardware counters to `perf stat`): the elastic gas of case scaling,
    alternating between the engine as it is, without transparent huge pages (numpy asks
    for them for its arrays from 4 MiB up; "no THP" stops it) and with the particles
    stored in a random order instead of the cell order (the same trajectory at other
    addresses). Cost per collision over the engine as it is, by CPU time, best of
    --repeats; huge pages in use (MiB) as /proc/self/smaps_rollup reports them."""
    ns = [100_000, 1_000_000] if args.quick else [10_000, 100_000, 1_000_000]
    coll = 4e5 if args.quick else 1e6
    variants = (("as it is", {}), ("no THP", {"hugepages": False}),
                ("random storage order", {"storage": "random"}))
    rows, res = [], {}
    for n in ns:
        runs = {k: [] for k, _ in variants}
        for _ in range(args.repeats):
            for k, extra in variants:
                runs[k].append(worker({"case": "gas", "n": n, "warm": 1.0, "rate": 0.455,
                                       "collisions": coll, **extra}))
        b = {k: min(v, key=lambda r: r["cpu_s"] / r["collisions"]) for k, v in runs.items()}
        res[n] = b
        ref = rate(b["as it is"], "cpu_s")
        for k, _ in variants:
            r = b[k]
            rows.append([f"{n:.0e}", k, fmt(rate(r, "cpu_s")), f"{ref / rate(r, 'cpu_s'):.2f}",
                         f"{r['collisions']}", f"{r['huge_kib'] / 1024:.0f}"])
    out["memory"] = {str(k): v for k, v in res.items()}
    return table(["N", "variant", "M coll/CPU s", "cost / as it is", "collisions",
                  "huge pages (MiB)"], rows)


def case_variants(args, out):
    """Source trees side by side (--variant NAME=SRC, repeatable; this tree first): the
    gas of case scaling at the sizes of --sizes, alternating, best of --repeats by CPU
    time; each one's cost per collision over this tree's, and the collisions and
    positions' checksum (the same in every tree when a change keeps trajectories)."""
    trees = [("this tree", None)] + [tuple(v.split("=", 1)) for v in args.variant]
    coll = 4e5 if args.quick else 1e6
    rows, res = [], {}
    for size in args.sizes.split(","):
        dim, n = int(size.split(":")[0]), int(float(size.split(":")[1]))
        runs = {k: [] for k, _ in trees}
        for _ in range(args.repeats):
            for k, src in trees:
                runs[k].append(worker(gas_spec(dim, n, coll, checksum=True),
                                      Path(src) if src else None))
        b = {k: min(v, key=lambda r: r["cpu_s"] / r["collisions"]) for k, v in runs.items()}
        res[size] = runs
        ref = rate(b["this tree"], "cpu_s")
        for k, _ in trees:
            r = b[k]
            same = all(x["collisions"] == r["collisions"] and x.get("checksum") == r.get("checksum")
                       for x in runs[k] + runs["this tree"])
            rows.append([f"{dim}D {n:.0e}", k, fmt(rate(r, "cpu_s")),
                         f"{ref / rate(r, 'cpu_s'):.3f}",
                         ", ".join(f"{rate(x, 'cpu_s'):.3g}" for x in runs[k]),
                         f"{r['collisions']}", "yes" if same else "NO"])
    out["variants"] = res
    return table(["N", "tree", "M coll/CPU s (best)", "cost / this tree", "every run",
                  "collisions", "same trajectory as this tree"], rows)


def case_lookahead(args, out):
    """One run on two cores (Engine(lookahead=True): a second thread reads ahead of the
    run in the event calendar) against the run on one, on the gas of case scaling at
    --sizes, alternating, each process allowed both cores; best of --repeats by wall
    time (the lookahead thread's CPU time is the price, not the measure), with the
    positions' checksum (a lookahead only reads, so it must be the same)."""
    coll = 1e6 if args.quick else 4e6
    both = f"{args.cpu},{args.pair}" if args.pair else "0,1"
    rows, res = [], {}
    for size in args.sizes.split(","):
        dim, n = int(size.split(":")[0]), int(float(size.split(":")[1]))
        runs = {"one core": [], "two cores (lookahead)": []}
        for _ in range(args.repeats):
            for k, la in (("one core", False), ("two cores (lookahead)", True)):
                runs[k].append(worker(gas_spec(dim, n, coll, checksum=True, lookahead=la),
                                      cpu=both))
        b = {k: min(v, key=lambda r: r["wall_s"] / r["collisions"]) for k, v in runs.items()}
        res[size] = runs
        one = b["one core"]
        same = all(x["collisions"] == one["collisions"] and x["checksum"] == one["checksum"]
                   for v in runs.values() for x in v)
        two = b["two cores (lookahead)"]
        rows.append([f"{dim}D {n:.0e}", fmt(rate(one)), fmt(rate(two)),
                     f"{rate(two) / rate(one):.3f}",
                     ", ".join(f"{rate(x) / rate(y):.2f}" for x, y in
                               zip(runs["two cores (lookahead)"], runs["one core"])),
                     f"{two['cpu_s'] / two['wall_s']:.2f}", "yes" if same else "NO"])
    text = table(["N", "one core (M coll/s)", "two cores, lookahead", "speed-up (best)",
                  "speed-up, run by run", "CPU / wall (lookahead)", "same trajectory"],
                 rows)
    # a blast, where the events are in the shell: case long's scene (--quick: L = 1400)
    box, t_end = (1400.0, 1e5) if args.quick else (2800.0, 1e6)
    spec = {"case": "shock", "box": box, "t_end": t_end, "delta": 1e-6, "fingerprint": True,
            "effects": {"viscoelastic": {"v_ref": 1.0}}}
    every = {False: [], True: []}
    for _ in range(args.repeats):
        for la in (False, True):
            every[la].append(worker({**spec, "lookahead": la}, cpu=both))
    b = {la: min(v, key=lambda r: r["wall_s"]) for la, v in every.items()}
    same = all(r["positions_checksum"] == b[False]["positions_checksum"] and
               r["collisions"] == b[False]["collisions"] for v in every.values() for r in v)
    last = {la: b[la]["decades"][-1] for la in b}
    text += (f"\n\nThe blast of case long (L = {box:g}, {b[False]['n']} viscoelastic disks, "
             f"delta = 1e-6, to {t_end:g} t_c; best of {args.repeats} by wall time): one "
             f"core {b[False]['wall_s']:.1f} s, two cores {b[True]['wall_s']:.1f} s, "
             f"{b[False]['wall_s'] / b[True]['wall_s']:.3f}x (run by run: "
             + ", ".join(f"{one['wall_s'] / two['wall_s']:.2f}"
                         for one, two in zip(every[False], every[True]))
             + f"); last decade {last[False]['collisions'] / last[False]['wall_s'] / 1e6:.3f} "
             f"against {last[True]['collisions'] / last[True]['wall_s'] / 1e6:.3f} M coll/s; "
             f"the same trajectory: {'yes' if same else 'NO'}.")
    out["lookahead"] = res
    out["lookahead_long"] = {str(k): v for k, v in every.items()}
    return text


def l3_bytes() -> int | None:
    """The last-level cache of core CPU (bytes), from sysfs; None where unknown."""
    best_level, size = -1, None
    for d in Path(f"/sys/devices/system/cpu/cpu{CPU}/cache").glob("index*"):
        try:
            level = int((d / "level").read_text())
            text = (d / "size").read_text().strip()
        except (OSError, ValueError):
            continue
        mult = {"K": 1024, "M": 1024 ** 2}.get(text[-1], 1)
        if level > best_level:
            best_level, size = level, int(text.rstrip("KM")) * mult
    return size


def case_sizes(args, out):
    """Where the cost per collision steps up: the elastic gas at N between 1e4 and 1e5
    (and beyond), with the state's size beside the last-level cache. The work per
    collision (events, cell crossings) is printed to show that it does not change."""
    ns = [10_000, 20_000, 40_000, 100_000] if args.quick else \
        [10_000, 20_000, 30_000, 40_000, 50_000, 60_000, 80_000, 100_000, 200_000]
    coll = 1e6 if args.quick else 2e6
    l3 = l3_bytes()
    rows, res = [], {}
    for n in ns:
        r = best([worker({"case": "gas", "n": n, "collisions": coll})
                  for _ in range(args.repeats)])
        res[n] = r
        mib = n * r["bytes_per_particle"] / 2 ** 20
        rows.append([f"{n:,}", f"{mib:.1f}", f"{n * r['bytes_per_particle'] / l3:.2f}"
                     if l3 else "—", fmt(rate(r)),
                     f"{rate(res[ns[0]]) / rate(r):.2f}",
                     f"{r['events'] / r['collisions']:.3f}",
                     f"{r['crossings'] / r['collisions']:.3f}"])
    out["sizes"] = res
    head = (f"Last-level cache: {l3 / 2 ** 20:.0f} MiB (shared by the cores that use it).\n\n"
            if l3 else "")
    return head + table(["N", "state (MiB)", "state / L3", "M coll/s",
                         f"cost per collision / N = {ns[0]:.0e}", "events/coll",
                         "crossings/coll"], rows)


def case_counts(args, out):
    rows = []
    for n in (10_000, 100_000):
        r = worker({"case": "gas", "n": n, "collisions": 1e6, "diagnostics": True})
        rows.append([f"{n:.0e}", f"{r['pair_checks'] / r['collisions']:.1f}",
                     f"{r['events'] / r['collisions']:.3f}"])
    out["counts"] = rows
    return table(["N", "pair checks/collision", "events/collision"], rows)


def case_paper(args, out):
    t_end = 1e5 if args.quick else 1e6
    runs = {"this": [], "base": []}
    for _ in range(max(1, args.repeats - 1)):
        runs["this"].append(worker({"case": "shock", "box": 1000.0, "t_end": t_end}))
        if args.baseline:
            runs["base"].append(worker({"case": "shock", "box": 1000.0, "t_end": t_end},
                                       args.baseline))
    b = {k: min(v, key=lambda r: r["wall_s"]) for k, v in runs.items() if v}
    out["paper"] = b
    rows = []
    for k, label in (("this", "this tree"), ("base", "baseline")):
        if k not in b:
            continue
        r = b[k]
        last = r["decades"][-1]
        rows.append([label, f"{r['wall_s']:.1f}", f"{r['collisions']:.3g}",
                     f"{r['events'] / r['collisions']:.2f}",
                     f"{last['wall_s']:.1f}", f"{last['collisions'] / last['wall_s'] / 1e6:.3f}",
                     f"{last['moving']}"])
    text = table(["engine", "wall to t_end (s)", "collisions", "events/coll",
                  "last decade (s)", "last decade M coll/s", "moving at t_end"], rows)
    if "base" in b:
        text += f"\n\nThis tree / baseline: {b['base']['wall_s'] / b['this']['wall_s']:.2f}x faster."
    return text


def case_long(args, out):
    """The long-run scene of the late-time law (docs/asymptotics.md): viscoelastic disks,
    delta = 1e-6, at L = 2800 (2.0 M disks), decade by decade to 1e6 t_c (--quick: L =
    1400 to 1e5), this tree beside the baseline. The front stays far inside the box, so
    the blast's collisions are those of a smaller box; what the big box adds is the
    state's size (the cost of a collision at millions of particles)."""
    box, t_end = (1400.0, 1e5) if args.quick else (2800.0, 1e6)
    spec = {"case": "shock", "box": box, "t_end": t_end, "delta": 1e-6,
            "effects": {"viscoelastic": {"v_ref": 1.0}}}
    every = {"this": [], "base": []}
    for i in range(max(1, args.repeats)):
        if args.pair and args.baseline:     # side by side, the cores swapped each repeat
            cores = (CPU, args.pair) if i % 2 == 0 else (args.pair, CPU)
            r_this, r_base = (finish(p) for p in (start(spec, cpu=cores[0]),
                                                   start(spec, args.baseline, cpu=cores[1])))
            every["this"].append(r_this)
            every["base"].append(r_base)
        else:
            every["this"].append(worker(spec))
            if args.baseline:
                every["base"].append(worker(spec, args.baseline))
    runs = {k: min(v, key=lambda r: r["cpu_s"]) for k, v in every.items() if v}
    out["long"] = {**runs, "every_cpu_s": {k: [r["cpu_s"] for r in v] for k, v in every.items()}}
    rows = []
    for k, label in (("this", "this tree"), ("base", "baseline")):
        if k not in runs:
            continue
        r = runs[k]
        last = r["decades"][-1]
        rows.append([label, f"{r['n']}", f"{r['wall_s']:.1f}", f"{r['cpu_s']:.1f}",
                     f"{r['collisions']:.3g}", f"{r['events'] / r['collisions']:.2f}",
                     f"{last['cpu_s']:.1f}",
                     f"{last['collisions'] / last['cpu_s'] / 1e6:.3f}", f"{last['moving']}"])
    text = table(["engine", "disks", "wall to t_end (s)", "CPU (s)", "collisions",
                  "events/coll", "last decade CPU (s)", "last decade M coll/CPU s",
                  "moving at t_end"], rows)
    if "base" in runs:
        text += (f"\n\nThis tree / baseline, CPU to t_end (best of {len(every['this'])}): "
                 f"{runs['base']['cpu_s'] / runs['this']['cpu_s']:.2f}x faster (every run, "
                 f"CPU s: this {', '.join(f'{r:.1f}' for r in out['long']['every_cpu_s']['this'])}; "
                 f"baseline {', '.join(f'{r:.1f}' for r in out['long']['every_cpu_s']['base'])}); "
                 f"the same collisions: "
                 f"{runs['base']['collisions'] == runs['this']['collisions']}.")
    return text


def case_order(args, out):
    """Morton-ordered against randomly ordered input: the engine orders the particles
    itself, so both runs compute the same trajectory and any difference is the machine's
    (how much identical runs vary here: docs/engine-benchmarks.md, evening run of
    2026-12-17).
    One core: alternating, best of --repeats each. With --pair: both at once, one on
    each core, then swapped, so that each pair of runs shares the same machine; the
    ratio is taken pair by pair."""
    t_end = 1e5 if args.quick else 1e6
    spec = {"case": "shock", "box": 1000.0, "t_end": t_end}
    morton, random = dict(spec, fingerprint=True), dict(spec, shuffle=True)
    runs = {"morton": [], "random": []}
    pairs = []
    for _ in range(max(1, args.repeats)):
        if args.pair:
            for a, b in ((CPU, args.pair), (args.pair, CPU)):
                m, r = together((morton, a), (random, b))
                runs["morton"].append(m)
                runs["random"].append(r)
                pairs.append((r["wall_s"] / m["wall_s"], r["cpu_s"] / m["cpu_s"]))
        else:
            runs["morton"].append(worker(morton))
            runs["random"].append(worker(random))
    a, b = (min(runs[k], key=lambda r: r["wall_s"]) for k in ("morton", "random"))
    out["order"] = runs
    same = all(r["collisions"] == a["collisions"] and
               r["positions_checksum"] == a["positions_checksum"]
               for r in runs["morton"] + runs["random"])
    spread = {k: max(r["wall_s"] for r in v) / min(r["wall_s"] for r in v)
              for k, v in runs.items()}
    text = (f"Random input order / Morton input order (best of {len(runs['morton'])} each): "
            f"{b['wall_s'] / a['wall_s']:.3f} ({b['wall_s']:.1f} s / "
            f"{a['wall_s']:.1f} s); slowest / fastest of the same case: "
            f"{spread['morton']:.2f} (Morton), {spread['random']:.2f} (random); same "
            f"collisions and positions (returned in the caller's order) in every run: {same}.")
    if pairs:
        gm = [math.exp(sum(math.log(p[i]) for p in pairs) / len(pairs)) for i in (0, 1)]
        text += (f" Run at the same time on cores {CPU} and {args.pair} (swapped every "
                 f"other pair), random / Morton pair by pair: wall "
                 f"{', '.join(f'{p[0]:.3f}' for p in pairs)} (geometric mean {gm[0]:.3f}); "
                 f"CPU time {', '.join(f'{p[1]:.3f}' for p in pairs)} (geometric mean "
                 f"{gm[1]:.3f}).")
    return text


def case_ambient(args, out):
    lam = 1.0 / 800
    t_end = (1e4 if args.quick else float(f"{5.0 * lam ** -1.5:.3g}"))
    coll = 4e6 if args.quick else 2e7
    a = worker({"case": "ambient", "box": 1000.0, "lam": lam, "t_end": t_end,
                "collisions": coll})
    g = worker({"case": "gas", "n": a["n"], "collisions": coll})
    out["ambient"] = {"ambient": a, "gas": g}
    ca = a["wall_s"] / a["collisions"]
    cg = g["wall_s"] / g["collisions"]
    w0, w1 = a["t_window"]
    return (f"Ambient Lambda = 1/800, L = 1000 ({a['n']} disks, all moving; the scene runs "
            f"to {t_end:.3g} t_c, measured on [{w0:.3g}, {w1:.3g}] t_c, "
            f"{a['collisions']:.3g} collisions): {rate(a):.3f} M coll/s; elastic gas of the same N: {rate(g):.3f} M coll/s; "
            f"cost per collision ambient / gas: {ca / cg:.2f}.")


def case_big(args, out):
    """The shock at L = 3000 against the L = 1000 scene, each in its last decade. With
    --pair the L = 1000 scene runs again and again on the other core while the big one
    runs, so every reference shares the machine with the big run and the big run with a
    reference (the last reference, which outlives the big run, is dropped)."""
    t_end = 1e6 if args.quick else 1e7
    big = {"case": "shock", "box": 3000.0, "t_end": t_end}
    small = {"case": "shock", "box": 1000.0, "t_end": 1e6}
    if args.pair:
        running = start(big)
        refs = []
        while running.poll() is None:
            refs.append(worker(small, cpu=args.pair))
        r = finish(running)
        refs = refs[:-1] or refs
    else:
        r = worker(big)
        refs = [out.get("paper", {}).get("this") or worker(small)]
    lb = r["decades"][-1]
    out["big"] = {"big": r, "references": refs}

    def per_collision(d, key):
        return d[key] / d["collisions"]

    ratios = {key: sorted(per_collision(lb, key) / per_collision(p["decades"][-1], key)
                          for p in refs) for key in ("wall_s", "cpu_s") if key in lb}
    lp = min((p["decades"][-1] for p in refs), key=lambda d: per_collision(d, "wall_s"))
    cb, cp = per_collision(lb, "wall_s"), per_collision(lp, "wall_s")
    eb, ep = lb["events"] / lb["collisions"], lp["events"] / lp["collisions"]
    xb, xp = (d["crossings"] / d["collisions"] for d in (lb, lp))
    text = (f"L = 3000 ({r['n']} disks) to {t_end:.0e} t_c: {r['wall_s']:.0f} s, "
            f"{r['collisions']:.3g} collisions; last decade {lb['collisions'] / lb['wall_s'] / 1e6:.3f} "
            f"M coll/s with {lb['moving']} moving, against {lp['collisions'] / lp['wall_s'] / 1e6:.3f} "
            f"in the L = 1000 scene's last decade (the fastest of {len(refs)}): cost per "
            f"collision ratio {cb / cp:.2f}; events per collision {eb:.2f} against {ep:.2f} "
            f"(cell crossings {xb:.2f} against {xp:.2f}), so cost per event ratio "
            f"{cb / eb / (cp / ep):.2f}.")
    if args.pair:
        text += (f" Each of the {len(refs)} references ran on core {args.pair} while the big "
                 f"run ran on core {CPU}; cost per collision ratio against each, by wall time "
                 f"{', '.join(f'{x:.2f}' for x in ratios['wall_s'])}, by CPU time "
                 f"{', '.join(f'{x:.2f}' for x in ratios.get('cpu_s', []))}.")
    return text


def case_hopping(args, out):
    """The hopping schedules (kappa = 0.2, v0 = 10) at L = 1250 to 2e6 t_c, this tree
    against the baseline, alternating: the paper's (every moving particle every 100
    collisions: past 1e5 t_c its test is most of the cost) and the per-particle one
    (each particle after each of its collisions); each pair must make the same run."""
    base = {"case": "shock", "box": 400.0 if args.quick else 1250.0, "v0": 10.0,
            "t_end": 1e5 if args.quick else 2e6, "fingerprint": True}
    schedules = (("paper's schedule", {"kappa": 0.2, "every": 100, "scope": "system"}),
                 ("per-particle schedule", {"kappa": 0.2, "every": 1, "scope": "particle"}))
    rows, notes = [], []
    for name, hop in schedules:
        spec = {**base, "hopping": hop}
        runs = {"this": [], "base": []}
        for _ in range(max(1, args.repeats)):
            runs["this"].append(worker(spec))
            if args.baseline:
                runs["base"].append(worker(spec, args.baseline))
        b = {k: min(v, key=lambda r: r["wall_s"]) for k, v in runs.items() if v}
        out[f"hopping {name}"] = b
        rows += [[name, label, f"{r['wall_s']:.1f}", f"{r['collisions']:.3g}",
                  f"{r['hop_tests']}", f"{r['removed']}",
                  f"{r['wall_s'] / r['collisions'] * 1e6:.1f}"]
                 for k, label in (("this", "this tree"), ("base", "baseline")) if k in b
                 for r in [b[k]]]
        if "base" in b:
            same = all(r["collisions"] == b["this"]["collisions"] and
                       r["positions_checksum"] == b["this"]["positions_checksum"]
                       for r in runs["this"] + runs["base"])
            notes.append(f"{name}: this tree / baseline "
                         f"{b['base']['wall_s'] / b['this']['wall_s']:.2f}x faster; same "
                         f"collisions and positions in every run: {same}.")
    text = table(["schedule", "engine", "wall (s)", "collisions", "hopping tests",
                  "removed", "us per collision"], rows)
    return text + ("\n\n" + "\n".join(notes) if notes else "")


def case_particles(args, out):
    """The cost of particle data: the elastic gas at area fraction 0.2 with unit smooth
    disks (plain), a bidisperse mixture (1:1.4, equal numbers, mass ~ area) and rough
    unit disks (spin, beta = 0), alternating in one run; the cost per collision of each
    over plain."""
    ns = [10_000] if args.quick else [10_000, 100_000]
    coll = 1e6 if args.quick else 2e6
    kinds = ("plain", "bidisperse", "spin")
    rows, res = [], {}
    for n in ns:
        runs = {k: [] for k in kinds}
        for _ in range(args.repeats):
            for k in kinds:
                runs[k].append(worker({"case": "gas", "n": n, "collisions": coll,
                                       "particles": k}))
        b = {k: best(v) for k, v in runs.items()}
        res[n] = b
        for k in kinds:
            r = b[k]
            rows.append([f"{n:.0e}", k, fmt(rate(r)), f"{rate(b['plain']) / rate(r):.3f}",
                         f"{r['events'] / r['collisions']:.3f}",
                         fmt(r["bytes_per_particle"], 4)])
    out["particles"] = {str(k): v for k, v in res.items()}
    return table(["N", "particles", "M coll/s", "cost per collision / plain",
                  "events/coll", "bytes/particle"], rows)


CASES = {"gas": case_gas, "scaling": case_scaling, "memory": case_memory,
         "latency": case_latency,
         "variants": case_variants, "sizes": case_sizes, "particles": case_particles,
         "counts": case_counts, "paper": case_paper, "long": case_long, "order": case_order,
         "ambient": case_ambient, "big": case_big, "hopping": case_hopping,
         "lookahead": case_lookahead}


def machine() -> str:
    model = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                          text=True, cwd=ROOT).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--", "sim"],
                           capture_output=True, text=True, cwd=ROOT).stdout.strip()
    return (f"{datetime.date.today()}, {model}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, commit {head}{' + changes in sim/' if dirty else ''}, "
            f"pinned to core {CPU}, load average at start {os.getloadavg()[0]:.2f}")


def main(argv=None) -> int:
    global CPU
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller cases (a few minutes)")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="a checkout of an older commit to measure side by side")
    ap.add_argument("--c2d", default=None, help="path of the 2D C code's binary (mdhdd)")
    ap.add_argument("--cases", default="gas,counts,paper,order,ambient",
                    help="comma-separated: " + ",".join(CASES))
    ap.add_argument("--repeats", type=int, default=2, help="runs per measurement (best kept)")
    ap.add_argument("--cpu", default="0", help="core to pin every measurement to")
    ap.add_argument("--pair", default=None, metavar="CPU2",
                    help="order and big: run the two sides at the same time, the second "
                         "on this core, so both share the machine alike")
    ap.add_argument("--variant", action="append", default=[], metavar="NAME=SRC",
                    help="variants: another source tree to run beside this one")
    ap.add_argument("--sizes", default="2:1e4,2:1e6",
                    help="variants: DIM:N,... (default 2:1e4,2:1e6)")
    ap.add_argument("--out", default=None, help="also write the report (markdown) here")
    args = ap.parse_args(argv)
    CPU = args.cpu
    unknown = set(args.cases.split(",")) - set(CASES)
    if unknown:
        ap.error(f"unknown case(s) {sorted(unknown)}; choose from {', '.join(CASES)}")
    out = {}
    lines = [f"Machine: {machine()}.", ""]
    for name in args.cases.split(","):
        t0 = time.perf_counter()
        text = CASES[name](args, out)
        lines += [f"### {name} ({time.perf_counter() - t0:.0f} s; load average after it "
                  f"{os.getloadavg()[0]:.2f})", "", text, ""]
        print("\n".join(lines[-4:]), flush=True)
    if args.out:
        Path(args.out).write_text("\n".join(lines) + "\n")
        Path(args.out).with_suffix(".json").write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
