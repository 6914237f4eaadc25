"""Trajectory fingerprints of the effects' scenes, this tree against another checkout.

    python benchmarks/fingerprints.py [--baseline SRC]

Each scene (plain, viscoelastic, power law, both hopping schedules, ambient, the momentum
budget, walls, 3D, 1D, two sizes, spin, drag, friction; small boxes, a few hundred t_c)
runs once; its fingerprint is a
hash of the final positions and velocities with the collision and event counts (and the
budget's P and shell collision term). With --baseline (a checkout, e.g. `git worktree add
../baseline REV`) the same scenes run with that engine in another process and every
fingerprint must be the same: a refactoring of the engine keeps trajectories bit for bit.
A scene whose effect the baseline does not have is reported as not in the baseline.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BASE = dict(name="fp", box=60.0, t_end=300.0, n_samples=4, seeds=(1,))
SCENES = {
    "plain": {},
    "visco": {"effects": {"viscoelastic": {}}},
    "power": {"effects": {"restitution_law": {"chi": 0.5}}},
    "hop_sys": {"effects": {"hopping": {}}, "v0": 10.0, "phi": 0.3},
    "hop_part": {"effects": {"hopping": {"scope": "particle", "every": 1}}, "v0": 10.0,
                 "phi": 0.3},
    "ambient": {"effects": {"ambient": {"lam": 0.01}}},
    "budget": {"observables": ("radius", "momentum_budget")},
    "walls": {"boundary": "walls"},
    "d3": {"dim": 3, "box": 20.0, "t_end": 100.0},
    "d1": {"dim": 1, "box": 300.0, "phi": 0.5},
    "sizes": {"effects": {"sizes": {"distribution": "bidisperse", "ratio": 1.4,
                                    "fraction": 0.5}}},
    "spin": {"effects": {"spin": {"beta": 0.5}}},
    "drag": {"effects": {"drag": {"gamma": 0.01}}},
    "friction": {"effects": {"friction": {"mu_g": 1e-4}}},
}


def fingerprints() -> dict:
    import numpy as np

    import sim
    out = {}
    for key, extra in SCENES.items():
        try:
            scene = sim.Scene(**{**BASE, **extra})
        except Exception as exc:   # noqa: BLE001 - an older tree without the effect
            out[key] = f"absent ({type(exc).__name__})"
            continue
        system = sim.build_system(scene, 1)
        eng = system.engine
        eng.run_until(scene.t_end * system.t_c)
        blob = (np.ascontiguousarray(eng.positions()).tobytes()
                + np.ascontiguousarray(eng.velocities).tobytes())
        out[key] = [hashlib.sha256(blob).hexdigest()[:16], eng.collisions,
                    eng.counter("events")]
        if key == "budget":
            b = eng.readout("momentum_budget") if hasattr(eng, "readout") \
                else eng.momentum_budget()
            out[key].append(repr(b["P"]) + " " + repr(b["collision_shell"]))
    return out


def run_in(src: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    r = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--print"],
                       env=env, cwd="/", capture_output=True, text=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, default=None)
    ap.add_argument("--print", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.print:
        print(json.dumps(fingerprints()))
        return 0
    mine = run_in(ROOT)
    if args.baseline is None:
        print(json.dumps(mine, indent=1))
        return 0
    theirs = run_in(args.baseline)
    absent = [k for k in mine if isinstance(theirs.get(k), str)]
    differ = [k for k in mine if k not in absent and mine[k] != theirs.get(k)]
    for k in mine:
        verdict = ("not in the baseline" if k in absent else
                   "same" if k not in differ else "DIFFERS")
        print(f"{k:10s} {verdict}  {mine[k]}")
    return 1 if differ else 0


if __name__ == "__main__":
    raise SystemExit(main())
