"""Output files get the user's umask like any other tool's (issue 27): 0644 by default,
not mkstemp's 0600."""
import builtins
import contextlib
import os
import stat

import numpy as np
import pytest

import fitting
from shockbase import files


@contextlib.contextmanager
def _umask(mask):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def _mode(p):
    return stat.S_IMODE(os.stat(p).st_mode)


@pytest.mark.parametrize("mask,want", [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_atomic_writers_follow_the_umask(tmp_path, mask, want):
    with _umask(mask):
        assert files.umask() == mask
        a = files.atomic_write_text(tmp_path / "a.json", "{}\n")
        b = files.atomic_savez(tmp_path / "b.npz", {"x": np.arange(3)})
        with files.atomic_path(tmp_path / "c.gif", suffix=".gif") as tmp:
            tmp.write_bytes(b"GIF89a")
        # replacing an existing file gives the same mode
        files.atomic_write_text(a, "[]\n")
    for p in (a, b, tmp_path / "c.gif"):
        assert _mode(p) == want, (p.name, oct(_mode(p)))
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_umask_without_proc(monkeypatch):
    real_open = builtins.open

    def no_proc(path, *a, **k):
        if str(path) == "/proc/self/status":
            raise OSError("no /proc here")
        return real_open(path, *a, **k)

    monkeypatch.setattr(builtins, "open", no_proc)
    with _umask(0o037):
        assert files.umask() == 0o037
        assert files.umask() == 0o037       # read without changing it


def test_fit_outputs_are_readable_by_others(tmp_path):
    t = np.logspace(0, 2, 25)
    comp = fitting.compare_models(t, 2 * t ** 0.3 * (1 + 0.01 * np.cos(t)), label="x")
    with _umask(0o022):
        paths = comp.write(tmp_path, figure=False)
        curve = fitting.write_curve(tmp_path / "c.csv", t, 2 * t ** 0.3, meta={"name": "c"})
    for p in list(paths.values()) + [curve, curve.with_suffix(".json")]:
        assert _mode(p) == 0o644, (p.name, oct(_mode(p)))


def test_figures_follow_the_umask(tmp_path):
    from shockbase.plotstyle import new_figure, save_figure
    fig, _ = new_figure(figsize=(1, 1))
    with _umask(0o027):
        out = save_figure(fig, tmp_path / "f")
    assert {_mode(p) for p in out.values()} == {0o640}
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
