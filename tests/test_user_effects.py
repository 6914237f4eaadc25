"""Effects registered from outside the package (a script, a notebook): a scene-level
entry (parameters and a prepare) works like the package's own, in this process and in
fresh worker processes, compiles no new kernel; everything else is refused in one line
(examples/add_an_effect.py is the worked example)."""
import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import sim
from shockbase.errors import InputError
from sim.core import registry
from sim.core.registry import Effect, Param, register


def thin_prepare(scene, initial, rng):
    """Keep every `keep`-th background particle (a gas `keep` times thinner)."""
    k = scene.effects["thin"]["keep"]
    n = initial.n_impulse
    idx = np.r_[np.arange(n), np.arange(n, len(initial.positions))[::k]]
    return initial.replace(positions=initial.positions[idx],
                           velocities=initial.velocities[idx])


THIN = Effect(name="thin", doc="every keep-th background particle only",
              params=(Param("keep", 2, "1", "keep one particle in this many", kind="int",
                            lo=1),),
              level="scene", prepare=thin_prepare)
SCENE = sim.Scene(name="thin", box=40.0, t_end=30.0, n_samples=5, seeds=(1, 2),
                  observables=("radius", "moving"), effects={})


@pytest.fixture
def thin():
    register(THIN)
    yield THIN
    del registry.EFFECTS["thin"]         # the rest of the suite sees the package's only


def test_a_scene_level_effect_from_outside_works_like_the_package_ones(thin):
    s = SCENE.replace(effects={"thin": {"keep": 3}})
    assert dict(s.effects["thin"]) == {"keep": 3}
    assert sim.Scene.from_dict(s.to_dict()) == s              # TOML and files round trip
    with pytest.raises(InputError, match="keep must be a whole number >= 1"):
        SCENE.replace(effects={"thin": {"keep": 0}})
    with pytest.raises(InputError, match="unknown key.*for effect 'thin'"):
        SCENE.replace(effects={"thin": {"kep": 2}})
    plain, thinned = sim.build_system(SCENE, 1), sim.build_system(s, 1)
    n_bg = plain.n_particles - plain.info["n_impulse"]
    assert thinned.n_particles - thinned.info["n_impulse"] == -(-n_bg // 3)
    assert thinned.engine.config == plain.engine.config       # no new kernel
    with pytest.raises(InputError, match="belongs to a scene"):
        sim.Engine([[1.0, 1.0]], [[0.0, 0.0]], 10.0, effects={"thin": {}})


def test_fresh_worker_processes_get_the_entry_with_each_task(thin):
    """Spawned workers import sim afresh and know only the package's effects: the
    entry travels with the task (sim.core.registry.shipped / install)."""
    s = SCENE.replace(effects={"thin": {"keep": 2}})
    serial = sim.run_ensemble(s, max_workers=1)
    with ProcessPoolExecutor(2, mp_context=mp.get_context("spawn")) as ex:
        spawned = sim.run_ensemble(s, executor=ex)
    for name in ("radius", "moving"):
        np.testing.assert_array_equal(serial.stack(name), spawned.stack(name))
    assert spawned.runs[0].meta["n_particles"] < sim.run_scene(SCENE, 1).meta["n_particles"]


def _flagged(p):
    return {"TYPES": True}


@pytest.mark.parametrize("entry, replace, words", [
    (Effect(name="ambient", doc="", level="scene"), False, "one of the toolkit's"),
    (Effect(name="ambient", doc="", level="scene"), True, "one of the toolkit's"),
    (THIN, False, "registered already; pass replace=True"),
    (Effect(name="fast", doc="", level="both"), False, 'level="scene"'),
    (Effect(name="fast", doc="", level="scene", flags_off={"TYPES": False},
            flags=_flagged), False, "sets kernel parts (flags_off, flags)"),
    (Effect(name="fast", doc="", level="scene", float_slots={"x": _flagged}), False,
     "kernel parts (float_slots)"),
    (Effect(name="fast", doc="", level="scene", prepare=lambda s, i, r: i), False,
     "define its functions (prepare, check, ...) at module level"),
    (Effect(name="Fast Gas", doc="", level="scene"), False, "lower-case identifier"),
    ("thin", False, "takes an Effect entry, got a str"),
])
def test_what_cannot_be_registered_is_one_line(thin, entry, replace, words):
    before = dict(registry.EFFECTS)
    with pytest.raises(InputError, match=words.replace("(", r"\(").replace(")", r"\)")) \
            as info:
        register(entry, replace=replace)
    assert "\n" not in str(info.value)
    if "kernel" in words or 'level="scene"' in words:    # says where such an effect goes
        assert "docs/architecture.md" in str(info.value)
    assert registry.EFFECTS == before


def test_a_script_run_again_redefines_its_effect(thin):
    again = Effect(name="thin", doc="redefined", params=THIN.params, level="scene",
                   prepare=thin_prepare)
    register(again, replace=True)
    assert registry.EFFECTS["thin"] is again
    assert list(registry.EFFECTS)[-1] == "thin"
