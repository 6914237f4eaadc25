"""Kernels compiled ahead in background processes (sim.precompile): the configuration a
warm-up compiles is the one the scene's runs then load, a job whose kernels are compiled
starts no process, and a warm-up that fails says so in one line."""
import logging

from sim import Scene
from sim.core import build
from sim.initial import build_system
from sim.precompile import Precompile, kernel_key

# an ambient gas (lam > 0): two configurations, the relaxing elastic gas's and the
# blast's with particle types
SCENE = Scene(name="warm", box=50.0, t_end=20.0, n_samples=5, seeds=(3, 4),
              effects={"ambient": {"lam": 0.05, "relax_time": 1.0}})


def test_the_warm_up_compiles_what_the_runs_then_load_from_the_cache(caplog):
    with Precompile([SCENE, SCENE.replace(name="same", seeds=(9,))]) as pre:
        assert len(pre.scenes) <= 1          # one key for both: warmed up once at most
        pre.wait()
    assert pre.failures == []
    index = build.kernel_dir() / "precompiled.json"
    import json
    warmed = set(json.loads(index.read_text())[kernel_key(SCENE)])
    assert len(warmed) == 2
    assert all(build.is_compiled(n) for n in warmed)
    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        with build.recording() as used:
            build_system(SCENE, 4)              # the full box, another seed
    assert set(used) == warmed
    assert "compiling" not in caplog.text       # nothing left to compile
    again = Precompile([SCENE])
    assert again.scenes == [] and again._pool is None     # no process at all
    again.close()


def test_a_warm_up_that_fails_is_one_line_and_the_job_goes_on(monkeypatch, caplog,
                                                               tmp_path):
    import sim.initial

    def broken(scene, seed):
        raise RuntimeError("lowering failed\n  in kernel\n  at line 3")

    # the pool's processes are forked from this one, so they get the broken builder
    monkeypatch.setattr(sim.initial, "build_system", broken)
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(tmp_path / "k"))
    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        with Precompile([SCENE, SCENE.replace(name="other", dim=3, box=20.0)]) as pre:
            pre.wait()
    assert len(pre.failures) == 2
    msgs = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert msgs == pre.failures or sorted(msgs) == sorted(pre.failures)
    for m in msgs:
        assert "\n" not in m and "RuntimeError: lowering failed in kernel at line 3" in m
    assert any("scene warm ahead" in m for m in msgs)
    assert not (tmp_path / "k" / "precompiled.json").exists()


def test_an_index_entry_of_another_kernel_source_does_not_count(monkeypatch):
    """After the template or the registry changes, the modules an older index names are
    still compiled but are not the ones the runs load: the scene's key changes with the
    kernels' source, so the warm-up is not skipped."""
    now = kernel_key(SCENE)
    monkeypatch.setattr(build, "source_digest", lambda: "0123456789ab")
    assert kernel_key(SCENE) != now
    assert kernel_key(SCENE.replace(name="other", seeds=(7,))) == kernel_key(SCENE)


def test_stopping_the_pool_under_the_command_s_signal_handler_prints_no_traceback():
    """At the job's end the pool terminates its workers, idle or still compiling; they
    were forked from a command whose SIGTERM handler raises, and used to print that
    exception's traceback (the demo's last lines)."""
    import subprocess
    import sys
    from pathlib import Path

    code = """
import time
from concurrent.futures import ProcessPoolExecutor, wait
from shockbase.signals import stop_on_signals
from sim.precompile import _init_worker, _stop_pool
with stop_on_signals():
    pool = ProcessPoolExecutor(max_workers=2, initializer=_init_worker, initargs=(False,))
    wait([pool.submit(abs, -1) for _ in range(4)])      # both workers started, now idle
    busy = pool.submit(time.sleep, 30)                  # one busy again
    time.sleep(0.5)
    t0 = time.perf_counter()
    _stop_pool(pool)
    print("stopped in", round(time.perf_counter() - t0, 1), "s")
"""
    root = Path(__file__).parents[1]
    r = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and "Interrupted" not in r.stderr, r.stderr
    assert float(r.stdout.split()[2]) < 10, r.stdout       # the busy one did not finish


def test_at_once_starts_every_warm_up_together_and_the_default_one_per_core(monkeypatch,
                                                                            tmp_path):
    """shock demo compiles its configurations side by side from the start (at_once),
    capped at MAX_AT_ONCE processes; otherwise the pool has one process per core."""
    import sim.precompile as pc

    sizes = []

    class FakePool:
        def __init__(self, max_workers, **kw):
            sizes.append(max_workers)

        def submit(self, fn, *a):
            from concurrent.futures import Future
            f = Future()
            f.set_result(None)
            return f

        def shutdown(self, **kw):
            pass

    monkeypatch.setattr(pc, "ProcessPoolExecutor", FakePool)
    monkeypatch.setattr(pc, "default_workers", lambda: 2, raising=False)
    monkeypatch.setattr("sim.ensemble.default_workers", lambda: 2)
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(tmp_path / "k"))
    scenes = [SCENE.replace(name=f"s{i}", dim=2 if i < 3 else 3, box=20.0 + i,
                            effects={"ambient": {"lam": 0.01 * (i + 1), "relax_time": 1.0}})
              for i in range(6)]
    for at_once, want in ((False, 2), (True, pc.MAX_AT_ONCE), ):
        Precompile(scenes, at_once=at_once).close()
        assert sizes[-1] == want
    Precompile(scenes[:3], at_once=True).close()
    assert sizes[-1] == 3
