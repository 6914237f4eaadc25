"""The ambient effect: a hot background ends the t^{1/3} growth at a crossover time t_x.

With an ambient temperature the background disks (type E) move thermally with
<v^2> = Lambda^2 v0^2 and collide elastically among themselves; a disk hit by the
blast (type I) stays I.  The I-cloud radius R_I(t) then falls behind the cold blast's
R_0(t): the crossover time t_x is where R_I / R_0 first drops below 0.8
(fitting.crossover_time).  The paper predicts t_x ~ Lambda^{-3/2}
(theory.crossover_time_exponent); this box is far too small to measure that exponent
(docs/effects.md, "Ambient temperature: which exponent collapses the curves?", measures
it at the paper's size: -1.485 +- 0.006), but the order is already clear: a hotter
background crosses over earlier.

Units: times in t_c = 1/(v0 n^{1/2}) (the mean collision time of the cold gas; not the
crossover time), lengths in diameters, Lambda dimensionless.

Run:  python examples/ambient_crossover.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import fitting
import sim
import theory
from shockbase.plotstyle import log_axes, new_figure, save_figure

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

base = sim.Scene(name="ambient", box=70.0, t_end=160.0, n_samples=30, seeds=(1,),
                 observables=("radius_I",), effects={"ambient": {"lam": 0.0}})
cold = sim.run_scene(base)
t, R0 = cold.t, cold.series["radius_I"]

fig, axes = new_figure()
ax = axes[0, 0]
lams, t_x = (0.2, 0.1), []
for lam in lams:
    hot = sim.run_scene(base.replace(effects={"ambient": {"lam": lam}}))
    R = hot.series["radius_I"]
    t_x.append(float(fitting.crossover_time(t, R, t, R0)))
    print(f"Lambda = {lam:g}: t_x = {t_x[-1]:.1f} t_c")
    ax.plot(t, R / R0, "o-", ms=3, label=rf"$\Lambda = {lam:g}$")
slope = np.log(t_x[1] / t_x[0]) / np.log(lams[1] / lams[0])
print(f"t_x ratio: {t_x[1] / t_x[0]:.2f}; slope d ln t_x / d ln Lambda = {slope:.2f} "
      f"(theory at late times: {theory.crossover_time_exponent(2):g})")
ax.axhline(0.8, color="0.5", ls=":", lw=1)
ax.set_xscale("log")
ax.set_xlabel(r"$t\,/\,t_c$")
ax.set_ylabel(r"$R_I\,/\,R_0$")
log_axes(ax, "x")
ax.legend()
print("figure:", save_figure(fig, out / "ambient_crossover")["png"])
