"""One run on two cores (Engine(lookahead=True), run_scene(lookahead=True), shock simulate
--lookahead): a second thread walks the event calendar ahead of the run and reads the rows
the coming events will read. It writes nothing in the state, so every trajectory must be
the one without it, bit for bit, however the run is split; the thread must stop however
a run stops; the option is checked like any other. Its speed is measured in
benchmarks/engine.py (case lookahead), not here."""
import math
import threading

import numpy as np
import pytest

from shockbase.errors import InputError
from sim import Engine, Scene, run_scene
from sim.initial import random_packing
from shock_cmd import shock


def gas(n, dim, seed, phi=0.2):
    box = (n * (math.pi / 4.0 if dim == 2 else math.pi / 6.0) / phi) ** (1.0 / dim)
    rng = np.random.default_rng(seed)
    pos = random_packing(n, box, dim, rng)
    vel = rng.normal(size=pos.shape)
    vel -= vel.mean(axis=0)
    return pos, vel, box


def lookahead_threads():
    return [t for t in threading.enumerate() if t.name == "shock-lookahead" and t.is_alive()]


@pytest.mark.parametrize("dim, n, kw", [(2, 20000, {}), (2, 20000, {"restitution": 0.5,
                                                                     "delta": 0.1}),
                                        (3, 8000, {})])
def test_the_trajectory_is_the_same_bit_for_bit(dim, n, kw):
    pos, vel, box = gas(n, dim, 1)
    off = Engine(pos, vel, box, **kw)
    off.run_until(6.0)
    on = Engine(pos, vel, box, lookahead=True, **kw)
    for t in (1.0, 2.5, 6.0):                  # split runs, small chunks: many threads
        on.run_until(t, chunk_events=4000)
    assert on.lookahead_walked > 0             # the thread did read ahead
    assert on.collisions > n
    for name in ("events", "collisions", "crossings", "invalid"):
        assert on.counter(name) == off.counter(name), name
    np.testing.assert_array_equal(on.positions(), off.positions())
    np.testing.assert_array_equal(on.velocities, off.velocities)
    assert not lookahead_threads()


def test_switching_it_on_mid_run_changes_nothing():
    pos, vel, box = gas(5000, 2, 2)
    a = Engine(pos, vel, box)
    a.run_until(8.0)
    b = Engine(pos, vel, box)
    b.run_until(3.0)
    b.lookahead = True
    b.run_until(5.0)
    b.lookahead = False
    b.run_until(8.0)
    np.testing.assert_array_equal(a.positions(), b.positions())
    assert a.counter("events") == b.counter("events")


class _FailingRun:
    """The kernel module with a run that raises (as a signal or a bug would)."""

    def __init__(self, k):
        self._k = k

    def __getattr__(self, name):
        return getattr(self._k, name)

    def run(self, *args):
        raise RuntimeError("the run failed")


def test_the_thread_stops_when_the_run_raises():
    pos, vel, box = gas(3000, 2, 3)
    e = Engine(pos, vel, box, lookahead=True)
    e.run_until(0.5)
    e._k = _FailingRun(e._k)
    with pytest.raises(RuntimeError, match="the run failed"):
        e.step(1.0, 1000)
    assert not lookahead_threads()


@pytest.mark.parametrize("bad", ["yes", 1, None, 0.0])
def test_a_bad_value_is_refused_in_one_line(bad):
    pos, vel, box = gas(500, 2, 4)
    with pytest.raises(InputError, match="lookahead must be true or false"):
        Engine(pos, vel, box, lookahead=bad)
    e = Engine(pos, vel, box)
    with pytest.raises(InputError, match="lookahead must be true or false"):
        e.lookahead = bad
    scene = Scene(name="t", box=40.0, t_end=20.0, n_samples=4, seeds=(1,))
    with pytest.raises(InputError, match="lookahead must be true or false"):
        run_scene(scene, lookahead=bad)


def test_a_scene_gives_the_same_result():
    scene = Scene(name="t", box=60.0, t_end=300.0, n_samples=8, seeds=(4,),
                  observables=("radius", "moving", "radial_momentum", "collisions"))
    a = run_scene(scene)
    b = run_scene(scene, lookahead=True)
    for name in scene.observables:
        np.testing.assert_array_equal(a.series[name], b.series[name])


TINY = ('name = "tiny"\nbox = 40.0\nt_end = 30.0\nn_samples = 4\nseeds = [1, 2]\n'
        'observables = ["radius", "moving"]\n')


def test_the_command_line(tmp_path, capsys):
    scene = tmp_path / "tiny.toml"
    scene.write_text(TINY)
    rc, _, err = shock(["simulate", scene, "-o", tmp_path / "a", "--lookahead"], capsys)
    assert rc == 2 and err.strip() == ("shock simulate: --lookahead needs exactly one "
                                       "seed (use --seed)")
    rc, _, err = shock(["simulate", scene, "-o", tmp_path / "a", "--lookahead", "--seed",
                        "2", "--workers", "2"], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "--workers" in err
    rc, out, err = shock(["simulate", scene, "-o", tmp_path / "a", "--lookahead", "--seed",
                          "2", "-q"], capsys)
    assert rc == 0, err
    rc, out, err = shock(["simulate", scene, "-o", tmp_path / "b", "--seed", "2", "-q"],
                         capsys)
    assert rc == 0, err
    a, b = np.load(tmp_path / "a.npz"), np.load(tmp_path / "b.npz")
    keys = [k for k in a.files if not k.startswith("meta")]
    assert keys
    for k in keys:
        if a[k].dtype.kind in "fiub":
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)
