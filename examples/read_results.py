"""Read saved results and plot them.

`sim.write_result(result, PATH)` writes a run or an ensemble as ``PATH.npz`` (arrays, no
pickle) and ``PATH.json`` (the same metadata: the scene, seeds, version, units, status);
`shock simulate -o PATH` writes the same files.  Two readers:

* ``sim.load_result(PATH)`` gives back what was written, a ``RunResult`` or an
  ``EnsembleResult``, and both read the same way: ``res.t``, ``res.series["radius"]``
  (one run's series, or the ensemble's mean), ``res.stderr("radius")`` (NaN for one
  run), ``res.n_runs``;
* ``sim.read_result(PATH)`` gives the raw ``(arrays, meta)``: for an ensemble the arrays
  are ``NAME_mean``, ``NAME_stderr`` and ``NAME_runs`` (one row per seed).

Here a run and a 3-seed ensemble of a small blast (box 60, to 300 t_c) are saved and
read back, and one of the long ensembles shipped in ``data/ensembles`` (the paper's box
of 1000 diameters to 10^6 t_c, delta = 1e-4) is loaded the same way and drawn with
its t^{1/3} and power-law fits on t >= 100 t_c (``import fitting`` is enough for ``fitting.plotting``).
Units: times in t_c = 1/(v0 n^{1/2}), lengths in diameters.

Run:  python examples/read_results.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import fitting
import sim
from paper.figure import bundled_ensemble_path
from shockbase.plotstyle import log_axes, new_figure, save_figure

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

scene = sim.Scene(name="read-me", box=60.0, t_end=300.0, n_samples=13, seeds=(1, 2, 3),
                  observables=("radius", "moving", "energy"))
run = sim.run_scene(scene, 1)
ens = sim.run_ensemble(scene, max_workers=1)
paths = {"run": sim.write_result(run, out / "blast_run"),
         "ensemble": sim.write_result(ens, out / "blast_ensemble")}

# what the files hold
for kind, path in paths.items():
    arrays, meta = sim.read_result(path)
    names = sorted(k for k in arrays if k != "meta_json")
    print(f"{path.name}: kind {meta['kind']!r}, {len(names)} arrays, e.g. "
          f"{', '.join(n for n in names if n.startswith('radius'))}")
units = meta["units"]
print("units: " + "; ".join(f"{k}: {units[k]}" for k in ("t", "length", "energy")))

# one reader, one shape
back = {kind: sim.load_result(path) for kind, path in paths.items()}
for kind, res in back.items():
    t, R, err = res.t, res.series["radius"], res.stderr("radius")
    print(f"{kind}: {type(res).__name__}, {res.n_runs} run(s), {len(t)} samples, "
          f"R({t[-1]:g} t_c) = {R[-1]:.3f} +- {err[-1]:.3f} diameters")
same = all(np.array_equal(back["run"].series[k], run.series[k]) for k in scene.observables)
print(f"run read back bit for bit: {same}; the ensemble's seed-1 run is the same run: "
      f"{bool(np.array_equal(back['ensemble'].stack('radius')[0], run.series['radius']))}")

# a long ensemble shipped with the package, read the same way
late = sim.load_result(bundled_ensemble_path("late_2d_step_delta=1e-4"))
s = late.scene
t, R, err = late.t, late.series["radius"], late.stderr("radius")
print(f"bundled: {s.name}, box {s.box:g}, delta = {s.delta:g}, {late.n_runs} runs, "
      f"{len(t)} samples from {t[0]:g} to {t[-1]:g} t_c; R(t_end) = {R[-1]:.1f} +- "
      f"{err[-1]:.1f} diameters")
window = t >= 100
comp = fitting.compare_models(t[window], R[window], err[window],
                              models=("power13", "power"), realisations=late.n_runs,
                              label=s.name, head_to_head=False,
                              meta={"units": {"t": "t_c", "R": "diameters"}})
alpha, alpha_err = comp["power"].params["alpha"]
print(f"bundled on t >= 100 t_c: alpha = {alpha:.4f} +- {alpha_err:.4f}")
# over four decades the local slope drifts (the fit's verdict says whether one power
# law is enough for these error bars)
print("verdict:", comp.verdict.text)

fig, axes = new_figure(1, 2, figsize=(9, 3.8))
ax = axes[0, 0]
for kind, res in back.items():
    R, err = res.series["radius"], res.stderr("radius")
    ax.errorbar(res.t, R, yerr=None if kind == "run" else err, fmt="o-" if kind == "run"
                else "s--", ms=3, capsize=2, label=f"{kind} ({res.n_runs} seed(s))")
log_axes(ax, "xy")
ax.set_xlabel(r"$t\,/\,t_c$")
ax.set_ylabel(r"$R$ [diameters]")
ax.set_title("saved and read back (box 60)")
ax.legend()
fitting.plotting.plot_fits(comp, ax=axes[0, 1])
axes[0, 1].set_title(r"bundled: box 1000, $\delta = 10^{-4}$")
print("figure:", save_figure(fig, out / "read_results")["png"])
