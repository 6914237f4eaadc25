"""Ensembles on other executors give the same results for the same seeds."""
import distributed  # the test extra installs dask[distributed]
import numpy as np

from sim import Scene, make_executor, run_ensemble

SCENE = Scene(name="ex", box=60.0, t_end=300.0, n_samples=10, seeds=(1, 2),
              observables=("radius", "moving", "collisions"))


def test_dask_local_cluster_matches_local_processes():
    local = run_ensemble(SCENE, max_workers=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        # the toolkit's own path: a dask:// spec through make_executor
        ex, workers = make_executor("dask://" + cluster.scheduler_address)
        with ex:
            remote = run_ensemble(SCENE, executor=ex, max_workers=workers)
        # leaving the block closed the client (else it would try to reconnect to the
        # stopped cluster, with tracebacks on stderr)
        assert ex.client.status == "closed"
    for name in ("radius", "moving", "collisions"):
        np.testing.assert_array_equal(local.stack(name), remote.stack(name))


def test_serial_matches_parallel():
    a = run_ensemble(SCENE, max_workers=1)
    b = run_ensemble(SCENE, max_workers=2)
    np.testing.assert_array_equal(a.stack("radius"), b.stack("radius"))
