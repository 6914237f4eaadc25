"""Real beads in the paper's blast: a bidisperse mixture and rough disks against smooth
identical disks (issue "Real beads, part 1", item 6).

The base is the smooth monodisperse scene bundled as ``late_2d_step_delta=1e-4`` (the
paper's scene, L = 1000, r = 0.1, delta = 1e-4, v0 = 1, to 1e6 t_c, 2 seeds, with the
exact radial-momentum budget); each variant adds one effect:

* ``sizes=bidisperse_ratio=1.4``: sizes 1:1.4 in equal numbers (number-mean diameter
  1, masses proportional to area), at the same area fraction 0.2;
* ``spin_beta=0`` and ``spin_beta=0.5``: rough uniform disks, tangential restitution
  0 and 0.5.

Runs are made seed by seed and merged, as for the figures beyond the paper::

    python -m paper.beads scenes DIR            # one TOML per variant into DIR
    shock simulate DIR/KEY.toml --seed S -o RUNS/KEY_sS --checkpoint RUNS/KEY_sS.ck.npz
    python -m paper.beads bundle RUNS           # -> data/ensembles/beads_KEY.npz
    python -m paper.beads report                # the exponents against the smooth runs

Times in t_c = 1/(v0 n^(1/2)), n the number density; lengths in the number-mean diameter.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


from fitting.exponents import ensemble_local_exponents
from shockbase.errors import ShockError
from shockbase.resources import data_root
from sim import Scene, load_ensemble
from sim.results import merge_runs, write_result

BASE_KEY = "late_2d_step_delta=1e-4"
# the smooth disks with a hundredfold lower elastic floor (bundled with figure 9)
FLOOR_KEY = "late_2d_step_delta=1e-6"
VARIANTS = {
    "sizes=bidisperse_ratio=1.4": {"sizes": {"distribution": "bidisperse", "ratio": 1.4,
                                             "fraction": 0.5}},
    "spin_beta=0": {"spin": {"beta": 0.0}},
    "spin_beta=0.5": {"spin": {"beta": 0.5}},
}
T_MIN = 100.0          # the report's half-decade windows start here (t_c)


def ensembles_dir() -> Path:
    return data_root() / "ensembles"


def base_scene() -> Scene:
    """The smooth monodisperse scene of the bundled reference ensemble."""
    return load_ensemble(ensembles_dir() / f"{BASE_KEY}.npz").scene


def scene(key: str) -> Scene:
    """The scene of variant `key` (the base plus its effect; seeds 1 and 2)."""
    base = base_scene()
    obs = base.observables + (("energy_rotational",) if "spin" in VARIANTS[key] else ())
    return base.replace(name=f"beads_{key}", effects=VARIANTS[key], observables=obs)


def write_scenes(folder) -> list[Path]:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for key in VARIANTS:
        p = folder / f"{key}.toml"
        scene(key).save(p)
        paths.append(p)
    return paths


def bundle(runs_dir, out_dir=None, log=print) -> list[Path]:
    """Merge the complete runs in `runs_dir` of each variant whose seeds are all there
    into ``OUT/beads_KEY.npz`` (default: the bundled ensembles' folder)."""
    out_dir = Path(out_dir) if out_dir else ensembles_dir()
    written = []
    for key in VARIANTS:
        want = scene(key)
        paths = sorted(p for p in Path(runs_dir).glob(f"{key}_s*.npz")
                       if not p.name.endswith((".partial.npz", ".ck.npz")))
        if len(paths) < len(want.seeds):
            log(f"{key}: {len(paths)} of {len(want.seeds)} runs; not bundled")
            continue
        written.append(write_result(merge_runs(paths, want),
                                    out_dir / f"beads_{key}.npz"))
        log(f"{key}: bundled {written[-1]}")
    return written


def bundled_keys() -> set:
    """Stems of the bundled ensemble files this module owns (data/ensembles)."""
    return {f"beads_{k}" for k in VARIANTS}


def exponents(ens, observable="radius") -> dict:
    """Local exponents of `observable` per half decade from T_MIN (window centres "t",
    mean "slope" and standard error "err" over the runs)."""
    return ensemble_local_exponents(ens.t, ens.stack(observable), per_decade=2,
                                    t_min=T_MIN)


def report_rows() -> list[str]:
    """One markdown table: alpha (of R) and beta (of the radial momentum P) per half
    decade, each bundled variant beside the smooth monodisperse runs, mean +- standard
    error over the seeds."""
    ens = {"smooth": load_ensemble(ensembles_dir() / f"{BASE_KEY}.npz"),
           "smooth, delta=1e-6": load_ensemble(ensembles_dir() / f"{FLOOR_KEY}.npz")}
    for key in VARIANTS:
        path = ensembles_dir() / f"beads_{key}.npz"
        if path.exists():
            ens[key] = load_ensemble(path)
    cols = {k: (exponents(e, "radius"), exponents(e, "radial_momentum"))
            for k, e in ens.items()}
    centres = cols["smooth"][0].t
    rows = ["| window centre (t_c) | " + " | ".join(f"{k}: alpha | beta" for k in ens)
            + " |", "|---:|" + "---:|---:|" * len(ens)]
    for i, tc in enumerate(centres):
        cells = []
        for k in ens:
            al, be = cols[k]
            j = [m for m, x in enumerate(al.t) if abs(x / tc - 1) < 1e-9]
            jb = [m for m, x in enumerate(be.t) if abs(x / tc - 1) < 1e-9]
            cells.append((f"{al.slope[j[0]]:.3f} ± {al.err[j[0]]:.3f}" if j else "—")
                         + " | " + (f"{be.slope[jb[0]]:.3f} ± {be.err[jb[0]]:.3f}"
                                    if jb else "—"))
        rows.append(f"| {tc:.3g} | " + " | ".join(cells) + " |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("scenes").add_argument("folder")
    b = sub.add_parser("bundle")
    b.add_argument("runs")
    b.add_argument("-o", "--out", default=None)
    sub.add_parser("report")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "scenes":
            for p in write_scenes(args.folder):
                print(p)
        elif args.cmd == "bundle":
            bundle(args.runs, args.out)
        else:
            print("\n".join(report_rows()))
    except ShockError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
