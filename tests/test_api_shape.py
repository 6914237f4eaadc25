"""One API shape (issue 27): runs and ensembles read the same way, ``import fitting`` is
enough for its plots, and every public dataclass's docstring names its fields."""
import dataclasses
import importlib
import subprocess
import sys

import numpy as np
import pytest

import sim
from sim.results import EnsembleResult, RunResult


def _run(seed, n=6):
    t = np.linspace(1.0, 6.0, n)
    rng = np.random.default_rng(seed)
    series = {"radius": 2 * t ** (1 / 3) + 0.1 * rng.standard_normal(n),
              "collisions": np.arange(n, dtype=float) * (10 + seed),
              "moving": np.arange(1, n + 1, dtype=float) * 5,
              "delta_rule": np.arange(n, dtype=float)}
    return RunResult(t, series, [], {"status": "complete", "seed": seed})


def test_run_reads_like_an_ensemble():
    run = _run(1)
    assert np.array_equal(run.mean("radius"), run.series["radius"])
    assert run.mean("radius").dtype == float
    assert np.all(np.isnan(run.stderr("radius"))) and run.stderr("radius").shape == (6,)
    # derived observables too, as EnsembleResult.mean gives them
    ens1 = EnsembleResult(sim.Scene(name="one", seeds=(1,)), [run])
    assert np.allclose(run.mean("delta_share")[1:], ens1.mean("delta_share")[1:],
                       equal_nan=True)
    assert run.n_runs == 1 == ens1.n_runs
    with pytest.raises(KeyError, match="no observable 'radious'; have radius"):
        run.mean("radious")


def test_ensemble_reads_like_a_run():
    runs = [_run(s) for s in (1, 2, 3)]
    ens = EnsembleResult(sim.Scene(name="three", seeds=(1, 2, 3)), runs)
    by_hand = np.mean([r.series["radius"] for r in runs], axis=0)
    assert np.allclose(ens.series["radius"], by_hand)
    assert np.array_equal(ens.series["radius"], ens.mean("radius"))
    assert list(ens.series) == list(runs[0].series) and len(ens.series) == 4
    assert dict(ens.series).keys() == runs[0].series.keys()
    assert "radius" in ens.series and "energy" not in ens.series
    with pytest.raises(KeyError, match="no observable 'energy'"):
        ens.series["energy"]
    # one function reads both kinds
    for res in (runs[0], ens):
        t, R = res.t, res.series["radius"]
        assert t.shape == R.shape == res.mean("radius").shape


def test_import_fitting_is_enough_for_plotting_and_stays_light():
    code = ("import sys, fitting; "
            "assert 'fitting.plotting' not in sys.modules; "
            "assert 'matplotlib.figure' not in sys.modules; "
            "ax = fitting.plotting.plot_fits; "
            "assert 'matplotlib.figure' not in sys.modules; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.strip() == "ok", out.stderr
    import fitting

    with pytest.raises(AttributeError, match="no attribute 'plotz'"):
        fitting.plotz


# sim.core is left to its owners (issue 27 edits stop at the scenario layer)
_SKIP = ("sim.core",)


def _modules():
    import pkgutil

    for pkg in ("shockbase", "theory", "sim", "fitting", "paper"):
        mod = importlib.import_module(pkg)
        yield pkg
        for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
            if not info.name.startswith(_SKIP):
                yield info.name


def _dataclasses():
    for modname in _modules():
        mod = importlib.import_module(modname)
        for name in dir(mod):
            obj = getattr(mod, name)
            if (isinstance(obj, type) and dataclasses.is_dataclass(obj)
                    and obj.__module__ == modname and not name.startswith("_")):
                yield f"{modname}.{name}", obj


@pytest.mark.parametrize("qual,cls", list(_dataclasses()), ids=lambda x: str(x))
def test_every_dataclass_docstring_names_its_fields(qual, cls):
    doc = cls.__doc__ or ""
    missing = [f.name for f in dataclasses.fields(cls) if f"``{f.name}``" not in doc]
    assert not missing, f"{qual}: docstring does not name fields {missing}"


def test_load_result_gives_back_what_was_written(tmp_path):
    s = sim.Scene(name="tiny", box=30.0, t_end=20.0, n_samples=4, seeds=(1, 2),
                  observables=("radius", "moving", "collisions"))
    run, ens = sim.run_scene(s, 2), sim.run_ensemble(s, max_workers=1)
    a = sim.load_result(sim.write_result(run, tmp_path / "run"))
    b = sim.load_result(sim.write_result(ens, tmp_path / "ens"))
    assert type(a) is RunResult and type(b) is EnsembleResult
    assert a.meta["seed"] == 2 and a.status == "complete" and b.n_runs == 2
    for got, want in ((a, run), (b, ens)):
        for name in ("radius", "moving", "N_times_R"):      # N_times_R: derived
            np.testing.assert_array_equal(got.mean(name), want.mean(name))
        np.testing.assert_array_equal(got.t, want.t)
    np.testing.assert_array_equal(b.stack("radius")[1], a.series["radius"])   # seed 2
    # a run file through the ensemble reader still says what it holds
    with pytest.raises(sim.results.InputError, match="holds a single run"):
        sim.load_ensemble(tmp_path / "run.npz")
