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


def test_a_new_kernel_prunes_the_least_recently_used_and_is_announced(tmp_path, monkeypatch,
                                                                       caplog):
    folder = tmp_path / "k"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(folder))
    monkeypatch.setattr(build, "_LOADED", {})
    monkeypatch.setattr(build, "KEEP_KERNELS", 2)
    build.kernel_dir()
    old = [_fake(folder, f"old{i}", i) for i in range(3)]      # old2 is the newest
    with caplog.at_level(logging.INFO, logger="granular_shock.kernels"):
        module = build.load_kernels(build.KernelConfig())
    assert "compiling the event-driven kernel for d2_periodic" in caplog.text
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
