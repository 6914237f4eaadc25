"""An ensemble on a Dask cluster, bit-identical to local processes.

`sim.run_ensemble` runs the seeds of a scene on any executor with a ``submit``
method; `sim.make_executor("dask://HOST:PORT")` connects to a Dask scheduler and gives
one (the command line: ``shock simulate SCENE.toml --executor dask://HOST:PORT``).
Each run depends only on its scene and its seed (``SeedSequence(seed)``), so the same
seeds give the same numbers, to the last bit, wherever they run.

Here the cluster is a small local one started by the script (2 worker processes, one
thread each); on a real cluster, start ``dask scheduler`` on one machine and
``dask worker tcp://HOST:8786`` on the others (each with granular-shock installed),
and pass ``dask://HOST:8786``.  A blast (packing fraction 0.2, restitution 0.1) in a
box of 60 diameters to 300 t_c, 4 seeds.  Units: times in t_c = 1/(v0 n^{1/2}),
lengths in diameters.

Run:  python examples/dask_ensemble.py --out results/examples
"""
import argparse
import time
from pathlib import Path

import numpy as np
from dask.distributed import LocalCluster

import sim

scene = sim.Scene(name="dask-blast", box=60.0, t_end=300.0, n_samples=13,
                  seeds=(1, 2, 3, 4), observables=("radius", "moving", "collisions"))


def main(out: Path):
    t0 = time.perf_counter()
    local = sim.run_ensemble(scene, max_workers=2)           # local processes
    t_local = time.perf_counter() - t0

    # dashboard_address=None: no web dashboard (and no port to clash with)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        spec = "dask://" + cluster.scheduler_address.removeprefix("tcp://")
        print(f"cluster: {len(cluster.workers)} workers, scheduler {spec}")
        executor, workers = sim.make_executor(spec)
        with executor:                  # on leaving: closes the client make_executor opened
            t0 = time.perf_counter()
            remote = sim.run_ensemble(scene, executor=executor, max_workers=workers)
            t_remote = time.perf_counter() - t0

    print(f"{remote.n_runs} runs on the cluster ({t_remote:.1f} s wall), {local.n_runs} on "
          f"local processes ({t_local:.1f} s wall), {len(remote.t)} samples to "
          f"t = {remote.t[-1]:g} t_c")
    for seed, a, b in zip(scene.seeds, local.runs, remote.runs):
        print(f"seed {seed}: R(t_end) = {b.series['radius'][-1]:.6f} diameters, "
              f"{int(b.series['collisions'][-1])} collisions; seeds "
              f"{a.meta['seed']}/{b.meta['seed']}")
    same = all(np.array_equal(local.stack(k), remote.stack(k)) for k in scene.observables)
    print(f"bit-identical to local processes (radius, moving, collisions): {same}")
    R, err = remote.series["radius"], remote.stderr("radius")
    print(f"mean R(t_end) = {R[-1]:.3f} +- {err[-1]:.3f} diameters over "
          f"{remote.n_runs} seeds")
    path = sim.write_result(remote, out / "dask_ensemble")
    print("written:", path)


if __name__ == "__main__":      # a spawned worker process may import this file: no runs
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/examples", help="output folder")
    main(Path(parser.parse_args().out))
