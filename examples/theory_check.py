"""Theory checks: the BCK inversion, its large-time series, and the elastic blast.

* BCK's radius is the inverse of tau = F_d(y) = int_0^y x^{d/2} e^x dx (y = R/R0,
  tau = t/t0).  theory.bck_radius inverts it; the round trip F_d(bck_radius(tau)) = tau
  is checked from tau = 1e-300 to 1e300, and far beyond float64 through ln tau.
* The large-time series of y in alpha = ln tau (theory.bck_radius_large_time): its error
  against the exact inverse shrinks as more terms are kept.
* The elastic (r = 1) blast in hard disks follows the Sedov law R = xi (E t^2/rho0)^{1/4};
  theory.blast_prefactor solves the self-similar equations with the hard-disk equation of
  state (the simulator's measured prefactor at the paper's size: docs/asymptotics.md).

Units: y, tau dimensionless; the prefactor in particle diameters and masses.

Run:  python examples/theory_check.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import theory
from shockbase.plotstyle import log_axes, new_figure, save_figure

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)

d = 2
tau = np.logspace(-300, 300, 601)
y = theory.bck_radius(tau, d)
back = np.exp(theory.bck_log_time(y, d) - np.log(tau))      # tau' / tau, via logs
print(f"round trip F_d(bck_radius(tau)) / tau - 1, tau in [1e-300, 1e300]: "
      f"max |error| = {np.max(np.abs(back - 1)):.2e}")
log_tau = np.array([1e3, 1e6, 1e9])
y_far = theory.bck_radius_from_log_tau(log_tau, d)
err_far = np.max(np.abs(theory.bck_log_time(y_far, d) / log_tau - 1))
print(f"ln tau = 1e3, 1e6, 1e9: y = {', '.join(f'{v:.10g}' for v in y_far)}; "
      f"relative error of ln tau {err_far:.1e}")

alpha = np.logspace(1, 4, 60)           # ln tau from 10 to 1e4
exact = theory.bck_radius_from_log_tau(alpha, d)
fig, axes = new_figure()
ax = axes[0, 0]
for order in (1, 3, 6):
    rel = np.abs(theory.bck_radius_large_time(alpha, d, order=order) / exact - 1)
    print(f"large-time series, {order} term(s): relative error {rel[0]:.1e} at ln tau = 10, "
          f"{rel[-1]:.1e} at ln tau = 1e4")
    ax.plot(alpha, rel, label=f"{order} term{'s' if order > 1 else ''}")
ax.set_xlabel(r"$\ln\tau$")
ax.set_ylabel(r"$|y_{\rm series}/y - 1|$")
log_axes(ax)
ax.legend()

xi = theory.blast_prefactor(2, 0.2)
print(f"hard-disk Sedov prefactor at phi = 0.2: xi = {xi:.4f} (ideal gas, gamma = 2: "
      f"{theory.blast_prefactor(2, 0.2, eos='ideal'):.4f})")
print("figure:", save_figure(fig, out / "theory_check")["png"])
