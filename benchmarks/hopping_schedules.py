"""Hopping schedules compared: removed particles, late exponent of R(t) and wall time.

    python benchmarks/hopping_schedules.py

Scene: phi = 0.4, L = 100, r = 0.1, delta = 1e-4, t to 1500 t_c, seed 1; exponent fitted
on t >= 100 t_c. Prints a markdown table.
"""
import time

import numpy as np

from sim.run import run_scene
from sim.scene import Scene

HOP = dict(name="hop", box=100.0, phi=0.4, t_end=1500.0, n_samples=30, seeds=(1,),
           observables=("radius", "moving", "removed"))
CASES = [("no hopping", None),
         ("system, K = 100", {"kappa": 0.2, "every": 100, "scope": "system"}),
         ("particle, K = 1", {"kappa": 0.2, "every": 1, "scope": "particle"}),
         ("particle, K = 10", {"kappa": 0.2, "every": 10, "scope": "particle"})]

print("| schedule | removed | late exponent (t >= 100) | collisions | wall s |")
print("|---|---:|---:|---:|---:|")
for label, eff in CASES:
    scene = Scene(**HOP, effects={"hopping": eff} if eff else {})
    t0 = time.perf_counter()
    res = run_scene(scene)
    wall = time.perf_counter() - t0
    m = res.t >= 100
    alpha = np.polyfit(np.log(res.t[m]), np.log(res.series["radius"][m]), 1)[0]
    print(f"| {label} | {res.series['removed'][-1]} | {alpha:.3f} | "
          f"{res.meta['collisions']} | {wall:.1f} |")
