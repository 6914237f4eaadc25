"""A blast and its R(t) fit.

An impulse given to four disks at the centre of a gas at rest (packing fraction 0.2,
restitution r = 0.1, the paper's model) opens an empty region whose radius R(t) grows.
Two realisations are run as an ensemble, and the mean R(t) is fitted with BCK, t^{1/3}
and a free power law on t >= 30 t_c, weighted by its standard error.

Units: times in t_c = 1/(v0 n^{1/2}), the initial mean collision time; lengths in
particle diameters.  A box of 100 diameters reaches ~1000 t_c before the blast meets
its own images; the paper's box is 1000 (docs/paper.md), so the exponent here is a
small-box number, a little below 1/3.

Run:  python examples/blast_and_fit.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import fitting
import sim

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)

scene = sim.Scene(name="blast", box=100.0, t_end=1000.0, n_samples=25, seeds=(1, 2),
                  observables=("radius", "moving", "radial_momentum", "energy"))
# max_workers=1: one run after the other in this process (the default is one per core)
ens = sim.run_ensemble(scene, max_workers=1)

t, R, err = ens.t, ens.series["radius"], ens.stderr("radius")
print(f"{ens.n_runs} runs, {len(t)} samples from t = {t[0]:g} to {t[-1]:g} t_c")
print(f"R(t_end) = {R[-1]:.2f} +- {err[-1]:.2f} diameters, "
      f"moving disks {ens.series['moving'][-1]:.0f}")

late = t >= 30
# realisations=2: the comparison says that 2-run standard errors are rough weights
comp = fitting.compare_models(t[late], R[late], err[late], models=("bck", "power13", "power"),
                              realisations=ens.n_runs, label="blast",
                              meta={"units": {"t": "t_c", "R": "diameters"}})
alpha, alpha_err = comp["power"].params["alpha"]
print(f"alpha = {alpha:.4f} +- {alpha_err:.4f}   (free power law on t >= 30 t_c)")
print("verdict:", comp.verdict.text)
print(comp.head_to_head.text)

files = comp.write(out, stem="blast_fit")     # CSV, JSON, PNG and PDF of the fits
print("figure:", files["png"])
