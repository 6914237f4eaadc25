"""The kernel folder as a cache: bounded, announced, clearable (sim.core.build)."""
import logging
import os

import pytest

from sim.core import build


def _fake(folder, name, age):
    p = folder / f"_shock_kernel_{name}.py"
    p.write_text("# old\n")
    (folder / "__pycache__").mkdir(exist_ok=True)
    c = folder / "__pycache__" / f"_shock_kernel_{name}.run-1.py311.nbi"
    c.write_text("")
    os.utime(p, (1e9 + age, 1e9 + age))
    return p, c


def test_a_new_kernel_prunes_the_least_recently_used(tmp_path, monkeypatch):
    folder = tmp_path / "k"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(folder))
    monkeypatch.setattr(build, "_LOADED", {})
    monkeypatch.setattr(build, "KEEP_KERNELS", 2)
    build.kernel_dir()
    old = [_fake(folder, f"old{i}", i) for i in range(3)]      # old2 is the newest
    module = build.load_kernels(build.KernelConfig())
    kept = {p.stem for p in build.cached_kernels(folder)}
    assert kept == {"_shock_kernel_old2", module.__name__}
    for p, c in old[:2]:
        assert not p.exists() and not c.exists()
    assert old[2][0].exists() and old[2][1].exists()


def test_shock_cache_shows_and_clears(tmp_path, monkeypatch, capsys):
    import shock_cli
    folder = tmp_path / "k"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(folder))
    build.kernel_dir()
    _fake(folder, "a", 1)
    _fake(folder, "b", 2)
    assert shock_cli.main(["cache", "show"]) == 0
    out = capsys.readouterr().out
    assert "2 generated kernels" in out and out.index("_shock_kernel_b") < out.index(
        "_shock_kernel_a")
    assert shock_cli.main(["cache", "clear"]) == 0
    assert "removed 4 files" in capsys.readouterr().out
    assert build.cached_kernels(folder) == []
    with pytest.raises(SystemExit):
        shock_cli.main(["cache", "purge"])


class _Dispatcher:
    """Stands for a Numba dispatcher: compile(sig) records its call and, as Numba's
    cache does, leaves an index file for the module; `pause` (s) widens the window in
    which two processes could compile at once."""

    def __init__(self, module, log, pause=0.0):
        self.module, self.log, self.pause = module, log, pause
        self.sigs = []

    def compile(self, sig):
        import time
        with open(self.log, "a") as fh:
            fh.write(f"start {os.getpid()}\n")
        time.sleep(self.pause)
        self.sigs.append(sig)
        cache = os.path.join(os.path.dirname(self.module.__file__), "__pycache__")
        os.makedirs(cache, exist_ok=True)
        open(os.path.join(cache, f"{self.module.__name__}.run-1.py311.nbi"), "w").close()
        with open(self.log, "a") as fh:
            fh.write(f"end {os.getpid()}\n")


def _fake_module(folder, name="_shock_kernel_fake_000"):
    import types
    (folder / f"{name}.py").write_text("")
    m = types.ModuleType(name)
    m.__file__ = str(folder / f"{name}.py")
    return m


def test_a_first_compilation_is_announced_before_and_after_and_a_cached_one_is_not(
        tmp_path, monkeypatch, caplog):
    import numpy as np
    monkeypatch.setattr(build, "_COMPILED", set())
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr("numba.core.config.CACHE_DIR", "")
    module = _fake_module(tmp_path)
    spy = _Dispatcher(module, tmp_path / "log")
    cfg = build.KernelConfig(dim=3)
    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        assert build.compile_entry_points(cfg, module, [(spy, (np.zeros(3), 1.0, 2))])
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 2 and all("\n" not in m for m in lines)
    assert lines[0].startswith("compiling the event-driven kernel for d3_periodic")
    assert "about a minute" in lines[0]
    assert lines[1].startswith("compiled the kernel for d3_periodic") and " s" in lines[1]
    assert tuple(map(str, spy.sigs[0])) == ("array(float64, 1d, C)", "float64", "int64")
    caplog.clear()
    assert not build.compile_entry_points(cfg, module, [(spy, (np.zeros(3),))])
    monkeypatch.setattr(build, "_COMPILED", set())      # a new process: cache found
    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        assert not build.compile_entry_points(cfg, module, [(spy, (np.zeros(3),))])
    assert caplog.records == []


def _compile_in_child(folder, log):
    build._COMPILED.clear()
    module = _fake_module(folder)
    fresh = build.compile_entry_points(build.KernelConfig(), module,
                                       [(_Dispatcher(module, log, pause=0.3), ())])
    with open(log, "a") as fh:
        fh.write(f"fresh={fresh} {os.getpid()}\n")


def test_processes_that_need_the_same_kernel_compile_it_one_at_a_time(tmp_path):
    import multiprocessing as mp
    _fake_module(tmp_path)
    log = tmp_path / "log"
    procs = [mp.get_context("fork").Process(target=_compile_in_child, args=(tmp_path, log))
             for _ in range(3)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    assert [p.exitcode for p in procs] == [0, 0, 0]
    events = log.read_text().split()[0::2]
    # one at a time (the others wait for the lock); the first compiles, the others load
    # what it left in the cache (Numba's compile(sig) then loads instead of compiling)
    assert [e for e in events if not e.startswith("fresh")] == ["start", "end"] * 3
    assert sorted(e for e in events if e.startswith("fresh")) == ["fresh=False"] * 2 + [
        "fresh=True"]


def test_the_kernel_cache_under_numba_cache_dir_is_found_and_cleared(tmp_path, monkeypatch):
    from numba.core import caching
    folder = tmp_path / "k"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(folder))
    build.kernel_dir()
    numba_dir = tmp_path / "numba"
    monkeypatch.setattr("numba.core.config.CACHE_DIR", str(numba_dir))
    p = folder / "_shock_kernel_x.py"
    p.write_text("")
    sub = numba_dir / caching._CacheLocator.get_suitable_cache_subpath(str(p))
    sub.mkdir(parents=True)
    assert not build.is_compiled("_shock_kernel_x", folder)
    (sub / "_shock_kernel_x.run-1.py311.nbi").write_text("")
    (sub / "_shock_kernel_x.run-1.py311.1.nbc").write_text("")
    assert build.is_compiled("_shock_kernel_x", folder)
    assert build.clear_cache() == 3
    assert not any(sub.iterdir())


def test_ahead_of_need_a_kernel_another_process_compiles_is_skipped(tmp_path, monkeypatch):
    import fcntl
    monkeypatch.setattr(build, "_COMPILED", set())
    module = _fake_module(tmp_path)
    spy = _Dispatcher(module, tmp_path / "log")
    with open(tmp_path / f"{module.__name__}.lock", "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX)          # as a compiling process holds it
        with build.ahead(), pytest.raises(build.CompileBusy):
            build.compile_entry_points(build.KernelConfig(), module, [(spy, ())])
    assert spy.sigs == [] and module.__name__ not in build._COMPILED
    with build.ahead():                           # free again: compiled
        assert build.compile_entry_points(build.KernelConfig(), module, [(spy, ())])


def test_every_kernel_function_python_calls_is_compiled_before_the_first_step():
    """Engine compiles its entry points with the types of its state, under the lock,
    before the first step: a run, positions, velocities and counters then
    add no compiled signature to any function of the module (an entry point missing
    from Engine's list, or listed with other argument types, would)."""
    import numpy as np
    import sim
    from sim.core.engine import Engine
    rng = np.random.default_rng(5)
    pos = sim.random_packing(60, 20.0, 2, rng)
    eng = Engine(pos, rng.normal(size=pos.shape), 20.0, restitution=0.5, delta=1e-3)
    k = eng._k
    funcs = {n: f for n, f in vars(k).items() if hasattr(f, "overloads")}
    before = {n: set(f.overloads) for n, f in funcs.items()}
    assert before["run"] and before["setup"] and before["positions_at"]
    eng.run_until(2.0)
    eng.positions(), eng.positions(1.0, wrap=False), eng.velocities, eng.counter("events")
    grew = [n for n, f in funcs.items() if set(f.overloads) != before[n]]
    assert grew == []


def test_a_long_compilation_says_so_at_least_every_heartbeat(caplog):
    """A compilation is announced before and after; in between the heartbeat keeps
    it from being a silence of a minute (issue: 40-75 s with no line)."""
    import logging
    import time

    from sim.core import build

    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        t0 = time.perf_counter()
        with build.heartbeat("compiling the kernel for test", every=0.05):
            time.sleep(0.33)
        took = time.perf_counter() - t0
    beats = [r.getMessage() for r in caplog.records if r.getMessage().startswith("still ")]
    assert 3 <= len(beats) <= int(took / 0.05) + 1, beats
    assert beats[0].startswith("still compiling the kernel for test (") and beats[0].endswith(" s)")
    n = len(beats)
    time.sleep(0.2)                     # the thread is gone once the block has ended
    assert len([r for r in caplog.records if r.getMessage().startswith("still ")]) == n
