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
