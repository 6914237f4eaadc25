"""A long run in pieces: checkpoint, stop, resume, and continue a finished run.

A run given a checkpoint file writes its state there (every `checkpoint_every` wall
seconds and when it stops); `resume=True` continues from it, and the continued run is
bit-identical to one that never stopped.  A finished run continues to a later t_end
when the longer scene keeps its sample grid (same t_first and ratio between samples).
The same from the command line:
    shock simulate SCENE.toml --seed 1 -o OUT --checkpoint CK.npz            # stop it
    shock simulate SCENE.toml --seed 1 -o OUT --checkpoint CK.npz --resume   # go on

Here the stop is simulated with `stop_after_samples` (what Ctrl-C does between compiled
chunks).  Units: times in t_c, lengths in diameters.

Run:  python examples/checkpoint_resume.py --out results/examples
"""
import argparse
from pathlib import Path

import numpy as np

import sim

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="results/examples", help="output folder")
out = Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)
ck = out / "resume_checkpoint.npz"
ck.unlink(missing_ok=True)

# 8 samples a decade from 1 to 100 t_c (17 samples)
scene = sim.Scene(name="resume", box=80.0, t_end=100.0, n_samples=17, seeds=(1,),
                  observables=("radius", "moving", "collisions"))
whole = sim.run_scene(scene)

part = sim.run_scene(scene, checkpoint=ck, stop_after_samples=6)
print(f"stopped: status {part.status}, {len(part.t)} of {len(whole.t)} samples, "
      f"checkpoint {ck.name} exists: {ck.exists()}")
done = sim.run_scene(scene, checkpoint=ck, resume=True)
same = all(np.array_equal(done.series[k], whole.series[k]) for k in scene.observables)
print(f"resumed: status {done.status}; bit-identical to the uninterrupted run: {same}")

# the finished run goes on to 10^2.5 t_c on the same grid (8 a decade: 21 samples)
longer = scene.replace(t_end=10 ** 2.5, n_samples=21)
more = sim.run_scene(longer, checkpoint=ck, resume=True)
print(f"continued to t = {more.t[-1]:.1f} t_c ({len(more.t)} samples, from "
      f"the run to t_end = {more.meta['continued_from']['t_end']:g}); first 17 samples "
      f"kept: {bool(np.array_equal(more.series['radius'][:17], whole.series['radius']))}")
path = sim.write_result(more, out / "resume_longer")       # NAME.npz + NAME.json
arrays, meta = sim.read_result(path)
print(f"written {path.name}: arrays {sorted(arrays)[:4]} ..., status {meta['status']!r}")
