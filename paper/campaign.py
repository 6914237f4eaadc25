"""Bundle the long runs behind the figures beyond the paper (9 - 13) as their ensembles.

The paper-scale variants of those figures take hours; they are run seed by seed
(`shock simulate SCENE --seed S -o DIR/NAME_sS`, each resumable with --checkpoint), and
this command merges each variant's runs into the ensemble the figure loads with
`shock paper --scale paper --figure N --reuse`:

    python -m paper.campaign RUNS_DIR [-o data/ensembles] [--figures 9 10 11 12 13]
    python -m paper.campaign --costs [data/ensembles]    # what each bundled variant cost

A run belongs to a variant when its scene hashes like the variant's but for the seeds
(``Scene.hash(ignore=("seeds",))``: a name is a label); a variant is written, as
``<figure scene>_<variant key>.npz``, only when the runs cover all its seeds.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shockbase.errors import ShockError
from sim import load_ensemble
from sim.results import merge_runs, write_result

from .figures import FIGURES


BUNDLED = tuple(n for n, f in FIGURES.items() if f.bundled)   # figures 9-13


def _physics(scene):
    return scene.hash(ignore=("seeds",))


def collect(runs_dir, out_dir, figures=BUNDLED, log=print) -> list:
    runs_dir, out_dir = Path(runs_dir), Path(out_dir)
    files = []
    for p in sorted(runs_dir.glob("*.npz")):
        if p.name.endswith(".partial.npz"):
            continue
        try:
            ens = load_ensemble(p)
        except ShockError:
            continue
        if ens.complete:
            files.append((p, _physics(ens.scene), [r.meta["seed"] for r in ens.runs]))
    written = []
    done = set()
    for n in figures:
        fig = FIGURES[n]
        for v, scene in fig.scenes("paper"):
            key = fig.ensemble_key(v)
            if key in done:
                continue
            want = _physics(scene)
            mine = [(p, seeds) for p, ph, seeds in files if ph == want]
            have = sorted(s for _, seeds in mine for s in seeds)
            if sorted(scene.seeds) != have:
                log(f"figure {n}, {v.label}: runs for seeds {have} of {list(scene.seeds)}; "
                    "not bundled")
                continue
            ens = merge_runs([p for p, _ in mine], scene)
            path = write_result(ens, out_dir / f"{key}.npz")
            done.add(key)
            written.append(path)
            log(f"figure {n}, {v.label}: {len(ens.runs)} runs -> {path} "
                f"({ens.one_core_seconds:.0f} one-core s)")
    return written


def cost_table(folder) -> str:
    """A markdown table of the bundled ensembles in `folder`: particles, runs, t_end,
    collisions and one-core seconds per run (means over the runs, as recorded when they
    ran, over all the processes of a resumed run; ">=" where a run was resumed from a
    checkpoint that did not record its cost) and the peak memory one run is estimated
    to need, from its scene alone (sim.initial.memory_estimate: the engine state, exact,
    plus the initial packing; not a measured peak)."""
    from sim.initial import memory_estimate

    rows = ["| ensemble | dim | L | particles | runs | t_end (t_c) | collisions per run | "
            "one-core s per run | estimated peak memory per run (MB) |",
            "|:---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for p in sorted(Path(folder).glob("*.npz")):
        ens = load_ensemble(p)
        sc = ens.scene
        m = [r.meta for r in ens.runs]
        coll = sum(x["collisions"] for x in m) / len(m)
        low = ">= " if any("wall_time_note" in x for x in m) else ""
        rows.append(f"| {p.stem} | {sc.dim} | {sc.box:g} | {m[0]['n_particles']:,} | "
                    f"{len(m)} | {sc.t_end:.2g} | {coll:.3g} | "
                    f"{low}{ens.one_core_seconds / len(m):.0f} | "
                    f"{memory_estimate(sc) / 1e6:.0f} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", help="folder of the runs' result files (npz + json); with "
                    "--costs, the folder of bundled ensembles")
    ap.add_argument("--costs", action="store_true",
                    help="print what each bundled ensemble in RUNS cost, and write nothing")
    ap.add_argument("-o", "--out", default="data/ensembles", help="where the ensembles go")
    ap.add_argument("--figures", type=int, nargs="+", default=list(BUNDLED))
    args = ap.parse_args(argv)
    if args.costs:
        print(cost_table(args.runs))
        return 0
    collect(args.runs, args.out, args.figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
