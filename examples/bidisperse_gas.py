"""The blast in a bidisperse gas: diameters 1 : 1.4, equal numbers (effect `sizes`).

The same blast as in blast_and_fit.py, once among identical disks and once in a
mixture whose diameters are 1 and 1.4 in equal numbers (number-mean diameter 1, masses
proportional to area).  The scene is written as TOML, the way a scene file on disk
reads, and loaded back.  Both late exponents are printed; at the paper's size the
mixture keeps the smooth exponents within errors (docs/effects.md, "Real beads").

Units: lengths in the number-mean diameter, times in t_c = 1/(v0 n^{1/2}).

Run:  python examples/bidisperse_gas.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import fitting
import sim
from shockbase.plotstyle import log_axes, new_figure, save_figure

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

SCENE_TOML = """
name = "bidisperse-small"
dim = 2
box = 100.0            # diameters
phi = 0.2              # packing fraction
restitution = 0.1
delta = 0.0001         # v0's unit
seeds = [1]
t_end = 1000.0         # t_c
n_samples = 25
observables = ["radius", "moving"]

[effects.sizes]
distribution = "bidisperse"
ratio = 1.4
fraction = 0.5
"""
(out / "bidisperse-small.toml").write_text(SCENE_TOML)
mixture = sim.Scene.load(out / "bidisperse-small.toml")
plain = mixture.replace(name="identical", effects={})

fig, axes = new_figure()
ax = axes[0, 0]
for scene in (plain, mixture):
    run = sim.run_scene(scene)
    t, R = run.t, run.series["radius"]
    late = t >= 30
    fit = fitting.fit_model("power", t[late], R[late])
    alpha, err = fit.params["alpha"]
    print(f"{scene.name}: R(1000 t_c) = {R[-1]:.2f}, moving {run.series['moving'][-1]:.0f}, "
          f"alpha = {alpha:.4f} +- {err:.4f}")
    ax.plot(t, R, "o-", ms=3, label=scene.name)
ax.set_xlabel(r"$t\,/\,t_c$")
ax.set_ylabel(r"$R$ [diameters]")
log_axes(ax)
ax.legend()
print("figure:", save_figure(fig, out / "bidisperse_gas")["png"])
