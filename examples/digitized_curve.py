"""BCK against t^{1/3} on a digitized curve, and what the verdict says when no model fits.

A curve digitized from a figure is a CSV of (t, R) rows, as WebPlotDigitizer exports
it; an optional third column holds the errors of R.  Two such curves are written here
from known laws, so the right answer is known:

* a t^{1/3} law with 2 % noise: the free power law's exponent lies near 1/3 and the
  verdict names t^{1/3} (fewest parameters among the models that fit);
* a logarithmic curve that is not BCK's form, R = 12 ln(1 + t/30): over the whole range
  every model leaves systematic residuals, and the verdict says "no model fits this
  window" and names the windows to try.  Each is then fitted: a power law fits the early
  one; on the late one no model fits either, since the curve is neither law.

Units: whatever the curve's are (here t in seconds, R in mm, said in the sidecar).

Run:  python examples/digitized_curve.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import fitting
from shockbase.curves import write_curve

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)
rng = np.random.default_rng(3)

# 1. a t^{1/3} curve: 30 points over three decades, 2 % errors, written as a CSV + sidecar
t = np.logspace(0, 3, 30)
R = 2.0 * t ** (1 / 3) * np.exp(0.02 * rng.standard_normal(t.size))
write_curve(out / "digitized_power.csv", t, R, sigma=0.02 * R,
            meta={"units": {"t": "s", "R": "mm"}, "source": "examples/digitized_curve.py"})

curve = fitting.load_curve(out / "digitized_power.csv")
comp = fitting.compare_models(curve.t, curve.R, curve.sigma, models=("bck", "power13", "power"),
                              label="digitized_power", meta=curve.meta)
alpha, err = comp["power"].params["alpha"]
print(f"power-law curve: alpha = {alpha:.4f} +- {err:.4f} (truth 1/3)")
print("  verdict:", comp.verdict.text)
print("  " + comp.head_to_head.text)
files = comp.write(out, stem="digitized_power_fit", figure=False)    # CSV and JSON only
print("  fit table and everything else:", files["json"])

# 2. a logarithmic curve, 25 points over 1-3000 with 3 % noise, fitted unweighted
t = np.logspace(0, np.log10(3000), 25)
R = 12 * np.log1p(t / 30) * np.exp(0.03 * rng.standard_normal(t.size))
comp = fitting.compare_models(t, R, label="digitized_log")
print("log curve, whole range: preferred =", comp.verdict.preferred)
print("  verdict:", comp.verdict.text)
for f in comp:
    if not f.identified:
        print(f"  {f.name}: parameters not identified ({'; '.join(f.unidentified)})")
print("  " + comp.head_to_head.text)

# the proposed windows are where the local slope is nearly constant; fit each of them
for w in comp.proposed_windows:
    if w.label == "all":
        continue
    comp_w = fitting.compare_models(t, R, window=(w.t_min, w.t_max))
    print(f"log curve on the {w.label} window {w.spec}: verdict:", comp_w.verdict.text)
print("  figure:", comp.write(out, stem="digitized_log")["png"])
