"""Issue 14: bad input gets one clear line, nothing is ever lost, no hang, and the main
job's report rows rest on clean windows only.

Each class is driven through the ``shock`` command (in process through
``shock_cli.main``, a few in a subprocess for the real exit status) and through the
Python API: an error is one line on stderr naming the file, the key and what is
allowed, exit status 2, raised before any long work (a spy on the runner or a time
limit shows it); existing results and checkpoints survive; nothing waits on a dead
address. Scenes are tiny (box 40, t_end 50 t_c)."""
import json
import re
import subprocess
import sys
import time

import numpy as np
import pytest

import shock_cli
import sim
import theory
from shockbase.errors import InputError, OutputError
from shock_cmd import one_line, shock

TINY = ('name = "tiny"\nbox = 40.0\nt_end = 50.0\nn_samples = 5\nseeds = [1]\n'
        'observables = ["radius", "moving"]\n')


@pytest.fixture
def no_runs(monkeypatch):
    """Fail the test if any realisation starts (errors must come before any work)."""
    import sim.ensemble
    import sim.runner

    def boom(*a, **k):
        raise AssertionError("a run started before the error")
    monkeypatch.setattr(sim.ensemble, "run_scene", boom)
    monkeypatch.setattr(sim.runner, "build_system", boom)


# ---- tracebacks where one line belongs: scene keys ---------------------------------------
SCENE_ERRORS = [
    ('phi = "0.2"', "phi must be a number in (0, 1), got '0.2'"),
    ("dim = 2.0", "dim must be a whole number in [1, 3], got 2.0"),
    ("n_samples = 2.5", "n_samples must be a whole number >= 2, got 2.5"),
    ("seeds = [-1]", "seeds[] must be a whole number >= 0, got -1"),
    ("seeds = [1.7]", "seeds[] must be a whole number >= 0, got 1.7"),
    ("phi = 0.6", "phi must be <= 0.5 in 2D"),
    ("box = 2.0", "box too small: a periodic box"),
    ('box = 2.0\nboundary = "walls"', "box too small: a box with walls"),
    ("cell_size = 0.5", "cell_size must be a number >= 1"),
    ("delta = inf", "delta must be a number >= 0 and finite, got inf"),
    ("snapshot_times = [nan]", "snapshot_times[] must be a number >= 0 and finite"),
    ("[effects.ambient]\nlam = nan", "effects.ambient.lam must be a number >= 0 and finite"),
    ("[effects.hopping]\nkappa = inf", "effects.hopping.kappa must be a number >= 0"),
    ("box = 12000.0", "raise cell_size to at least 1.7"),
    ("box = 1e5", "1e+10 cells, more than the engine's 5e+07"),
    ("restitution = 0.0", "restitution = 0 cannot run in 2D: each colliding pair"),
    ("dim = 1\nlattice_spacing = 1.0", "lattice_spacing must be > 1 (the rod length)"),
]


@pytest.mark.parametrize("line,message", SCENE_ERRORS)
def test_a_bad_scene_key_is_one_line_naming_file_and_key(tmp_path, capsys, no_runs, line,
                                                        message):
    body = "\n".join(ln for ln in TINY.splitlines()
                     if ln.split(" =")[0] not in line.split(" =")[0].split("\n"))
    p = tmp_path / "bad.toml"
    p.write_text(body + "\n" + line + "\n")
    t0 = time.perf_counter()
    rc, out, err = shock(["simulate", p, "-o", tmp_path / "out", "-q"], capsys)
    assert time.perf_counter() - t0 < 5
    assert rc == 2
    msg = one_line(err)
    assert msg.startswith(f"shock simulate: {p}: ") and message in msg, msg
    assert not list(tmp_path.glob("out*"))
    # the Python API raises the typed exception with the same message
    with pytest.raises(InputError, match=re.escape(message)):
        sim.Scene.load(p)


def test_an_unknown_sweep_key_and_sweep_file_errors(tmp_path, capsys, no_runs):
    cases = {"unknown.toml": (TINY + "[sweep]\nboxx = [1.0]\n", "sweep.boxx: unknown key"),
             "notlist.toml": (TINY + "[sweep]\nbox = 50.0\n", "sweep.box must be a non-empty"),
             "effect.toml": (TINY + "[sweep]\nwind.speed = [1.0]\n",
                             "sweep.wind.speed: unknown effect 'wind'"),
             "value.toml": (TINY + "[sweep]\nphi = [0.2, 0.9]\n", "phi must be"),
             "toml.toml": ("box = = 3\n", "not valid TOML")}
    for name, (text, message) in cases.items():
        p = tmp_path / name
        p.write_text(text)
        rc, _, err = shock(["sweep", p, "-o", tmp_path / "sw"], capsys)
        assert rc == 2 and message in one_line(err) and str(p) in err, err
    rc, _, err = shock(["sweep", tmp_path, "-o", tmp_path / "sw"], capsys)
    assert rc == 2 and "is a folder, not a sweep file" in one_line(err)


def test_data_paths_that_are_folders_or_garbage(tmp_path, capsys, no_runs):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"\x80\x04garbage, not an archive" * 10)
    for argv, message in [
            (["simulate", tmp_path, "-o", tmp_path / "o"], "is a folder, not a scene file"),
            (["fit", tmp_path], "is a folder, not a data file"),
            (["export", tmp_path, "-o", tmp_path / "c.csv"], "is a folder, not a result"),
            (["export", junk, "-o", tmp_path / "c.csv"], "not a granular-shock result"),
            (["simulate", "quick", "-o", tmp_path / "o", "--seed", "1", "--checkpoint",
              junk, "--resume"], "not a granular-shock checkpoint (not an npz archive)")]:
        rc, _, err = shock(argv, capsys)
        msg = one_line(err)
        assert rc == 2 and message in msg and "pickle" not in msg, msg


def test_cli_usage_errors_are_one_line(capsys):
    rc, _, err = shock(["theory", "radius", "--t", "x"], capsys)
    assert rc == 2 and "invalid float value: 'x'" in one_line(err)
    rc, _, err = shock(["simulate"], capsys)
    assert rc == 2 and "required" in one_line(err)


@pytest.mark.parametrize("argv,message", [
    (["sticky", "--t", "1e40"], "beyond the exact staircase"),
    (["sticky", "--t", "1", "--a", "0"], "--a must be"),
    (["radius", "--t", "1", "--R0", "-10"], "--R0 must be a number positive"),
    (["radius", "--t", "1", "--t0", "0"], "--t0 must be a number positive"),
    (["radius", "--t", "inf"], "--t must be a number >= 0 and finite"),
    (["radius", "--t", "1", "--d", "nan"], "--d must be"),
    (["time", "--R", "1", "--R0", "0"], "--R0 must be"),
    (["time", "--R", "-1"], "--R must be a number >= 0"),
    (["scales", "--E0", "1", "--N", "0.1", "--r", "2", "--rho0", "1"], "--r must be"),
    (["scaling", "--d", "-1"], "--d must be"),
])
def test_every_theory_domain_error_is_one_line(argv, message, capsys):
    rc, out, err = shock(["theory", *argv], capsys)
    assert rc == 2 and message in one_line(err) and out == ""


def test_theory_api_raises_typed_errors_instead_of_wrapping():
    with pytest.raises(ValueError, match="2\\^53"):
        theory.sticky_1d_collisions(1e40, 1.0, 1.0)
    # the largest resolvable time still gives the exact staircase
    k = theory.K_MAX if hasattr(theory, "K_MAX") else 2 ** 53
    assert theory.sticky_1d_collisions(1e31, 1.0, 1.0) < k
    with pytest.raises(InputError, match="r must be <= 1"):
        theory.bck_scales(1.0, 0.1, 2.0, 1.0, 2)


# ---- nothing lost -----------------------------------------------------------------------
def _scene_file(tmp_path, text=TINY, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_complete_result_is_not_replaced_without_force(tmp_path, capsys):
    p = _scene_file(tmp_path)
    out = tmp_path / "run"
    assert shock(["simulate", p, "-o", out, "-q"], capsys)[0] == 0
    before = (tmp_path / "run.npz").read_bytes()
    rc, _, err = shock(["simulate", p, "-o", out, "-q"], capsys)
    assert rc == 2 and "already holds a complete result" in one_line(err) and "--force" in err
    assert (tmp_path / "run.npz").read_bytes() == before
    assert shock(["simulate", p, "-o", out, "-q", "--force"], capsys)[0] == 0
    # -o out/r0.1 and -o out/r0.5 are two files
    for r in ("0.1", "0.5"):
        assert shock(["simulate", p, "-o", tmp_path / f"r{r}", "-q"], capsys)[0] == 0
    assert (tmp_path / "r0.1.npz").exists() and (tmp_path / "r0.5.npz").exists()


def test_a_partial_result_goes_beside_and_never_over(tmp_path):
    from sim.results import check_result_target, read_result, save_result
    s = sim.Scene(name="p", box=40.0, t_end=50.0, n_samples=6, seeds=(1,),
                  observables=("radius",))
    full = sim.EnsembleResult(s, [sim.run_scene(s)])
    path, _ = save_result(full, tmp_path / "r")
    part = sim.EnsembleResult(s, [sim.run_scene(s, stop_after_samples=3)])
    ppath, _ = save_result(part, tmp_path / "r")          # as after a Ctrl-C
    assert ppath.name == "r.partial.npz" and read_result(path)[1]["status"] == "complete"
    shorter = sim.EnsembleResult(s, [sim.run_scene(s, stop_after_samples=2)])
    kept, note = save_result(shorter, tmp_path / "r")     # less progress: the old stays
    assert kept == ppath and "kept" in note and len(read_result(ppath)[0]["t"]) == 3
    with pytest.raises(OutputError, match="--force"):
        check_result_target(tmp_path / "r")
    save_result(full, tmp_path / "r")                    # complete again: stale partial gone
    assert not ppath.exists()


def test_checkpoints_are_not_lost(tmp_path, capsys):
    p = _scene_file(tmp_path)
    ck = tmp_path / "ck.npz"
    s = sim.Scene.load(p)
    sim.run_scene(s, checkpoint=ck, stop_after_samples=3)
    before = ck.read_bytes()
    base = ["simulate", p, "--seed", "1", "-q"]
    rc, _, err = shock(base + ["-o", tmp_path / "a", "--checkpoint", ck], capsys)
    assert rc == 2 and "pass --resume" in one_line(err) and ck.read_bytes() == before
    rc, _, err = shock(base + ["-o", tmp_path / "ck", "--checkpoint", ck, "--resume"], capsys)
    assert rc == 2 and "which is the checkpoint" in one_line(err) and ck.read_bytes() == before
    other = _scene_file(tmp_path, TINY.replace("box = 40.0", "box = 41.0"), "o.toml")
    t0 = time.perf_counter()
    rc, _, err = shock(["simulate", other, "--seed", "1", "-q", "-o", tmp_path / "b",
                        "--checkpoint", ck, "--resume"], capsys)
    assert rc == 2 and "another scene" in one_line(err) and time.perf_counter() - t0 < 3
    rc, _, err = shock(base + ["-o", tmp_path / "c", "--checkpoint", ck, "--resume"], capsys)
    assert rc == 0, err
    assert sim.read_result(tmp_path / "c")[1]["status"] == "complete"


def test_outputs_are_checked_before_any_work(tmp_path, capsys, no_runs):
    p = _scene_file(tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("a file, not a folder")
    for argv in (["simulate", p, "-o", blocker / "out"],
                 ["simulate", p, "-o", tmp_path],
                 ["sweep", _scene_file(tmp_path, TINY + "[sweep]\nphi = [0.1]\n", "w.toml"),
                  "-o", blocker / "sw"],
                 ["paper", "--figure", "3", "-o", blocker / "paper"]):
        rc, _, err = shock(argv, capsys)
        assert rc == 2 and str(blocker) in one_line(err) or str(tmp_path) in err, err


def test_sweep_names_stay_inside_out_and_the_index_maps_files(tmp_path, capsys):
    p = _scene_file(tmp_path, TINY.replace('"tiny"', '"../../x"') +
                    "[sweep]\nrestitution = [0.5, 1.0]\n", "sw.toml")
    out = tmp_path / "a" / "b" / "sw"
    assert shock(["sweep", p, "-o", out, "-q"], capsys)[0] == 0
    files = sorted(f.name for f in out.glob("*.npz"))
    assert len(files) == 2 and not list(tmp_path.glob("x*")) and not list(
        (tmp_path / "a").glob("x*"))
    index = json.loads((out / "index.json").read_text())
    got = {e["file"]: (e["values"]["restitution"], e["status"]) for e in index["entries"]}
    assert sorted(got.values()) == [(0.5, "complete"), (1.0, "complete")]
    for f, (r, _) in got.items():
        assert sim.read_result(out / f)[1]["scene"]["restitution"] == r


def test_an_interrupted_sweep_exits_130_and_leaves_no_stale_partial(tmp_path, capsys,
                                                                     monkeypatch):
    import sim.sweep
    p = _scene_file(tmp_path, TINY + "[sweep]\nrestitution = [0.5, 1.0]\n", "sw.toml")
    real = sim.sweep.run_ensemble
    calls = []

    def stop_second(scene, **kw):            # Ctrl-C while the second scene runs
        calls.append(scene.name)
        if len(calls) == 2:
            ens = sim.EnsembleResult(scene, [sim.run_scene(scene, stop_after_samples=2)])
            return ens
        return real(scene, **kw)
    monkeypatch.setattr(sim.sweep, "run_ensemble", stop_second)
    rc, _, err = shock(["sweep", p, "-o", tmp_path / "sw", "-q"], capsys)
    assert rc == 130 and "interrupted" in one_line(err)
    assert len(list((tmp_path / "sw").glob("*.partial.npz"))) == 1
    monkeypatch.setattr(sim.sweep, "run_ensemble", real)
    assert shock(["sweep", p, "-o", tmp_path / "sw", "-q"], capsys)[0] == 0
    assert not list((tmp_path / "sw").glob("*.partial.*"))
    index = json.loads((tmp_path / "sw" / "index.json").read_text())
    assert [e["status"] for e in index["entries"]] == ["complete", "complete"]


def test_fit_outputs_are_not_silently_replaced(tmp_path, capsys):
    t = np.geomspace(1, 1e3, 30)
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for sub, k in (("a", 1.0), ("b", 2.0)):
        (tmp_path / sub / "data.csv").write_text(
            "t,R\n" + "\n".join(f"{x:.6g},{k * x ** (1 / 3):.6g}" for x in t) + "\n")
    out = tmp_path / "fit"
    a, b = tmp_path / "a" / "data.csv", tmp_path / "b" / "data.csv"
    assert shock(["fit", a, b, "-o", out, "-q", "--no-figure"], capsys)[0] == 0
    assert len(list(out.glob("*.json"))) == 2                 # two stems, none lost
    assert shock(["fit", a, "-o", out, "-q", "--no-figure"], capsys)[0] == 0   # same fit
    first = out / "data.json"
    before = first.read_bytes()
    rc, _, err = shock(["fit", a, "-o", out, "-q", "--no-figure", "--window", "10:"], capsys)
    assert rc == 2 and "holds another fit" in one_line(err) and first.read_bytes() == before
    assert shock(["fit", a, "-o", out, "-q", "--no-figure", "--window", "10:", "--force"],
                 capsys)[0] == 0
    assert first.read_bytes() != before


# ---- late failures and hangs ------------------------------------------------------------
def test_an_unreachable_dask_scheduler_fails_at_once(capsys, tmp_path):
    import socket
    with socket.socket() as s:                # a port where nothing listens
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.perf_counter()
    rc, _, err = shock(["simulate", "quick", "-o", tmp_path / "q",
                        "--executor", f"dask://127.0.0.1:{port}"], capsys)
    assert time.perf_counter() - t0 < 5
    assert rc == 2 and "cannot reach the Dask scheduler" in one_line(err)
    with pytest.raises(InputError, match="HOST:PORT"):
        sim.make_executor("dask://nohost")


@pytest.mark.parametrize("kw, words", [
    ({"executor": (None, 1)}, "executor, workers = sim.make_executor"),
    ({"executor": "dask://127.0.0.1:8786"}, "goes through sim.make_executor"),
    ({"executor": object()}, "with a submit method"),
    ({"max_workers": 0}, "max_workers must be a whole number >= 1, got 0"),
    ({"max_workers": "2"}, "max_workers must be a whole number >= 1"),
])
def test_a_wrong_executor_or_worker_count_is_one_line_before_any_run(monkeypatch, kw,
                                                                    words):
    import paper.figure
    import sim.runner
    import sim.sweep

    def no_run(*a, **k):
        raise AssertionError("a run started")
    monkeypatch.setattr(sim.runner, "build_system", no_run)
    monkeypatch.setattr(sim.ensemble, "run_scene", no_run)
    s = sim.Scene(name="tiny", box=40.0, t_end=50.0, n_samples=5, seeds=(1, 2))
    with pytest.raises(InputError, match=re.escape(words)) as info:
        sim.run_ensemble(s, **kw)
    assert "\n" not in str(info.value)
    executor, workers = kw.get("executor"), kw.get("max_workers")
    with pytest.raises(InputError, match=re.escape(words)):
        sim.sweep.check_sweep([s], executor, workers)
    with pytest.raises(InputError, match=re.escape(words)):
        paper.figure.Context(scale="quick", out="unused", executor=executor, workers=workers)


def test_run_ensemble_and_run_scene_want_a_scene():
    for f in (sim.run_ensemble, sim.run_scene):
        with pytest.raises(InputError, match="scene must be a sim.Scene .* got a dict"):
            f({"name": "tiny", "box": 40.0})


def test_a_real_executor_passes_the_check():
    from concurrent.futures import ThreadPoolExecutor

    sim.ensemble.check_executor(None, None)
    with ThreadPoolExecutor(1) as ex:
        sim.ensemble.check_executor(ex, 3)


def test_memory_is_estimated_before_building(monkeypatch):
    import sim.initial
    from sim.core.state import n_cells_total, state_bytes
    # the engine's part is exact: the formula matches the arrays an engine allocates
    small = sim.Scene(name="small", box=120.0, seeds=(1,))
    eng = sim.build_system(small, 1).engine
    n_small = eng.n
    assert state_bytes(n_small, n_cells_total(eng.nc, 2), 2) == \
        pytest.approx(eng.state_bytes_per_particle * n_small, abs=64 * 20)
    assert sim.initial.memory_estimate(small) > eng.state_bytes_per_particle * n_small
    hop = sim.build_system(small.replace(effects={"hopping": {}}), 1).engine
    assert hop.effect_array("hopping", "unit_static").size == 120 * 120      # the paper's schedule's grid
    ctx = {"hopping": {"n": hop.n, "dim": 2, "box": 120.0, "walls": False,
                       "params": dict(hop.effects["hopping"])}}
    assert state_bytes(hop.n, n_cells_total(hop.nc, 2), 2, removes=True, ctxs=ctx) == \
        pytest.approx(hop.state_bytes_per_particle * hop.n, abs=64 * 20)
    assert sim.initial.memory_estimate(small.replace(effects={"hopping": {}})) > \
        hop.state_bytes_per_particle * hop.n
    s = sim.Scene(name="big", box=5000.0, seeds=(1, 2))
    need = sim.initial.memory_estimate(s)
    n = round(0.2 * 5000.0 ** 2 / (np.pi / 4)) + 4      # disks + the impulse
    assert 150 * n < need < 600 * n
    # room for one realisation and the series the caller collects (a few kB here)
    monkeypatch.setattr(sim.initial, "available_memory", lambda: int(need * 1.01))
    sim.initial.check_feasible(s)
    with pytest.raises(InputError, match="GiB per run x 2 runs.*fewer workers"):
        sim.initial.check_feasible(s, concurrent=2)
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="needs about"):
        sim.run_ensemble(s, max_workers=2)
    assert time.perf_counter() - t0 < 2


# ---- an inelastic collapse ---------------------------------------------------------------
def test_a_collapse_keeps_what_was_computed_and_exits_2(tmp_path, capsys):
    # delta = 0 at phi = 0.4: every collision inelastic, clusters collide endlessly
    p = _scene_file(tmp_path, TINY.replace("seeds = [1]", "seeds = [1, 2]") +
                    "phi = 0.4\ndelta = 0.0\nt_first = 0.01\n", "r0.toml")
    rc, _, err = shock(["simulate", p, "-o", tmp_path / "r0", "-q", "--workers", "1"], capsys)
    msg = one_line(err)
    assert rc == 2 and "inelastic collapse at t =" in msg and "r0.partial.npz" in msg, msg
    assert "Cause: with delta = 0 every collision is inelastic" in msg
    arrays, meta = sim.read_result(tmp_path / "r0.partial.npz")
    assert meta["status"] == "collapsed" and len(meta["runs"]) == 2
    assert all("inelastic collapse" in r["stop"] for r in meta["runs"])
    assert not (tmp_path / "r0.npz").exists()
    with pytest.raises(sim.InelasticCollapseError, match="inelastic collapse") as info:
        sim.run_scene(sim.Scene.load(p))
    assert info.value.result.meta["status"] == "collapsed"


def _collapse_message(*args, **kw):
    """The message of the stop - the collapse guard, or the refusal of a clock that no
    longer moves, whichever fires first."""
    e = sim.Engine(*args, **kw)
    with pytest.raises(sim.RunStoppedError) as info:
        e.run_until(50.0)
    return str(info.value)


def test_the_collapse_message_names_the_real_cause():
    rng = np.random.default_rng(3)
    pos2 = sim.random_packing(460, 40.0, 2, rng)
    vel2 = np.zeros_like(pos2)
    vel2[:20] = rng.normal(size=(20, 2)) * 5
    # r = 0 in 2D collapses whatever delta is: the message must not advise delta > 0
    for delta in (1e-4, 1e-2):
        msg = _collapse_message(pos2, vel2, 40.0, restitution=0.0, delta=delta)
        assert "restitution = 0 leaves each colliding pair touching" in msg
        assert "use restitution > 0" in msg and "use delta > 0" not in msg
    # a ring full of rods (no free length), elastic or not: fewer rods or a longer box
    ring = np.arange(40.0) + 0.5
    v = np.zeros(40)
    v[0] = 1.0
    for r, delta in ((1.0, 0.0), (0.5, 1e-4)):
        msg = _collapse_message(ring, v, 40.0, restitution=r, delta=delta)
        assert "the 40 rods fill the ring" in msg and "delta > 0" not in msg, msg
    # the case where delta is the remedy still says so
    chain = np.r_[0.0, 2.0 + np.arange(20.0)] + 10.0
    v = np.zeros(21)
    v[0] = 1.0
    msg = _collapse_message(chain, v, 100.0, restitution=0.3, delta=0.0)
    assert "use delta > 0" in msg


# ---- a run that would never end is refused, with the estimate ----------------------------
@pytest.mark.parametrize("speed,t_stop,words", [
    (1e50, 10.0, "years"),           # a particle so fast that 10 time units take ~1e51 events
    (1.0, 1e300, "years"),           # an ordinary gas run to t = 1e300
])
def test_a_hopeless_run_is_refused_at_once_with_an_estimate(speed, t_stop, words):
    e = sim.Engine([[0.5, 0.5], [3.0, 3.0]], [[speed, 0.3 * speed], [0.0, 0.0]], 10.0)
    t0 = time.perf_counter()
    with pytest.raises(sim.EventLimitError, match=f"events reach t = .*{words}") as info:
        e.run_until(t_stop, chunk_events=1 << 16)
    assert time.perf_counter() - t0 < 30
    assert info.value.projected_events > 1e12 and info.value.events <= 1 << 17
    # the estimate is a real one: from t = 1e4 to 3e4 this gas needs about twice the
    # n1 events it took to 1e4; a limit of 1.5 n1 is refused after one chunk, 2.5 n1 runs
    gas = ([[0.5, 0.5], [3.0, 3.0]], [[1.0, 0.3], [0.0, 0.0]], 10.0)
    e = sim.Engine(*gas)
    e.run_until(1e4, chunk_events=1 << 12)
    n1 = e.counter("events")
    state = e.state_dict()
    with pytest.raises(sim.EventLimitError) as info:
        e.run_until(3e4, chunk_events=1 << 12, event_limit=1.5 * n1)
    assert info.value.events <= 1 << 12
    assert info.value.projected_events == pytest.approx(2 * n1, rel=0.1)
    e = sim.Engine(*gas)
    e.load_state_dict(state)
    e.run_until(3e4, chunk_events=1 << 12, event_limit=2.5 * n1)
    assert e.counter("events") - n1 == pytest.approx(2 * n1, rel=0.1)


def test_a_checkpoint_from_an_older_engine_layout_is_refused_in_one_line():
    """A state written before an array was added (here: the hopping grid's counts, added
    on 2026-12-18) names what it lacks and what to do, instead of loading half a state."""
    gas = ([[0.5, 0.5], [3.0, 3.0]], [[1.0, 0.3], [0.0, 0.0]], 10.0)
    e = sim.Engine(*gas)
    e.run_until(100.0)
    state = e.state_dict()
    del state["state.x.hopping.unit_static"]
    with pytest.raises(InputError, match="lacks the arrays x.hopping.unit_static: it was written "
                                         "by an older engine layout"):
        sim.Engine(*gas).load_state_dict(state)


def test_speeds_that_would_overflow_and_walls_with_no_room_are_refused():
    with pytest.raises(InputError, match="speeds must be at most 1e\\+100"):
        sim.Engine([[0.5, 0.5], [3.0, 3.0]], [[1e200, 0.0], [0.0, 0.0]], 10.0)
    with pytest.raises(InputError, match="with walls the box must be longer than 1"):
        sim.Engine([[0.5, 0.5]], [[1.0, 1.0]], 1.0, walls=True)
    # a sliver of room: wall events every 1e-9 time units, refused, not a hang
    e = sim.Engine([[0.5, 0.5]], [[1.0, 1.0]], 1.0 + 1e-9, walls=True)
    with pytest.raises(sim.EventLimitError, match="events reach t = 1e\\+06"):
        e.run_until(1e6, chunk_events=1 << 16)


def test_a_clock_that_stops_moving_is_refused():
    from sim.core.engine import project_events
    e = sim.Engine([[0.5, 0.5], [3.0, 3.0]], [[1.0, 0.0], [0.0, 0.0]], 10.0)
    with pytest.raises(sim.EventLimitError, match="left the clock at t = 5"):
        e._check_cost([(5.0, 100), (5.0, 1_000_100)], 10.0, 100, 1e12, 1.0)
    # the projection: a constant rate continues linearly, a power law as a power law
    # (its exponent capped at 1), and nothing is left once t_stop is reached
    assert project_events([(0.0, 0), (1.0, 1000)], 11.0) == pytest.approx(1e4)
    assert project_events([(1.0, 1000), (4.0, 2000)], 16.0) == pytest.approx(2000)
    assert project_events([(1.0, 10), (2.0, 1000)], 4.0) == pytest.approx(1000)
    assert project_events([(1.0, 10), (2.0, 1000)], 2.0) == 0.0


def test_a_scene_to_a_hopeless_t_end_is_refused_after_its_first_samples(tmp_path, capsys):
    p = _scene_file(tmp_path, TINY.replace("t_end = 50.0", "t_end = 1e30") +
                    "t_first = 0.1\n", "long.toml")
    t0 = time.perf_counter()
    rc, _, err = shock(["simulate", p, "-o", tmp_path / "long", "-q"], capsys)
    assert time.perf_counter() - t0 < 30
    msg = one_line(err)
    assert rc == 2 and "run refused after t = " in msg and "t_end = 1e+30 t_c" in msg, msg
    assert "long.partial.npz" in msg
    _, meta = sim.read_result(tmp_path / "long.partial.npz")
    assert meta["status"] == "refused" and meta["runs"][0]["stop"].startswith("run refused")


# ---- the exact 1D sticky mode -----------------------------------------------------------
def test_a_1d_scene_with_r0_runs_the_exact_sticky_mode(tmp_path):
    s = sim.Scene(name="st", dim=1, box=4000.0, lattice_spacing=2.0, restitution=0.0,
                  delta=0.0, t_end=3000.0, t_first=0.7, n_samples=25, seeds=(0,),
                  observables=("radius", "moving", "energy", "radial_momentum",
                               "collisions"))
    assert s.sticky
    r = sim.run_scene(s)
    assert r.meta["engine"] == "sticky1d" and r.meta["status"] == "complete"
    t = r.t * r.meta["t_c_engine_units"]          # engine time; free gap a - 1 = 1
    k = theory.sticky_1d_collisions(t, 1.0, 1.0)
    np.testing.assert_array_equal(r.series["moving"], k + 1)
    np.testing.assert_array_equal(r.series["collisions"], k)
    np.testing.assert_allclose(r.series["energy"], theory.sticky_1d_energy(t, 1.0, 1.0, 1.0),
                               rtol=1e-14)
    np.testing.assert_allclose(r.series["radial_momentum"], 1.0, rtol=1e-13)
    # rods 0..k of the aggregate: the struck rod moved k gaps plus the free flight since
    # the k-th merge, the others sit behind it at unit distance
    tk = theory.sticky_1d_collision_time(k, 1.0, 1.0)
    R = k + (t - tk) / (k + 1) + k / 2
    np.testing.assert_allclose(r.series["radius"], R, rtol=1e-12)
    # split and resumed from a checkpoint: the same numbers
    ck = tmp_path / "ck.npz"
    sim.run_scene(s, checkpoint=ck, stop_after_samples=9)
    resumed = sim.run_scene(s, checkpoint=ck, resume=True)
    for name in s.observables:
        np.testing.assert_array_equal(resumed.series[name], r.series[name])
    with pytest.raises(InputError, match="sticky mode .* has no effect 'ambient'"):
        s.replace(effects={"ambient": {"lam": 0.1}})


# ---- snapshots out of the toolkit -------------------------------------------------------
def test_snapshots_export_to_extended_xyz_and_gif(tmp_path, capsys):
    import ase.io
    from PIL import Image
    s = sim.Scene(name="snap", box=40.0, t_end=60.0, n_samples=5, seeds=(1,),
                  snapshot_times=(10.0, 30.0, 60.0), observables=("radius", "moving"))
    res = sim.write_result(sim.run_ensemble(s), tmp_path / "r")
    rc, out, err = shock(["export", res, "-o", tmp_path / "r.xyz"], capsys)
    assert rc == 0, err
    frames = ase.io.read(tmp_path / "r.xyz", index=":")     # an independent reader
    snaps = sim.results.unpack_snapshots(sim.read_result(res)[0])
    assert len(frames) == 3
    for f, sn in zip(frames, snaps):
        assert f.info["Time"] == pytest.approx(sn.t)
        np.testing.assert_allclose(f.positions[:, :2], sn.positions, atol=1e-4)
        assert np.all(f.positions[:, 2] == 0) and list(f.pbc) == [True, True, False]
        np.testing.assert_array_equal(f.arrays["moving"], sn.moving.astype(int))
        np.testing.assert_allclose(np.diag(f.cell), [40.0, 40.0, 1.0])
    rc, _, err = shock(["export", res, "-o", tmp_path / "r.gif", "--fps", "3"], capsys)
    assert rc == 0, err
    with Image.open(tmp_path / "r.gif") as im:
        assert im.n_frames == 3
    # a different export into an existing file needs --force; the same one does not
    assert shock(["export", res, "-o", tmp_path / "r.xyz"], capsys)[0] == 0
    other = sim.write_result(sim.run_ensemble(s.replace(seeds=(2,))), tmp_path / "o")
    rc, _, err = shock(["export", other, "-o", tmp_path / "r.xyz"], capsys)
    assert rc == 2 and "--force" in one_line(err)
    rc, _, err = shock(["export", res, "-o", tmp_path / "r.txt"], capsys)
    assert rc == 2 and "suffix picks the format" in one_line(err)


# ---- the newcomer's path ----------------------------------------------------------------
def test_every_cli_option_has_help():
    import argparse
    parser = shock_cli.build_parser()
    missing = []

    def walk(p, name):
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for sub, sp in a.choices.items():
                    walk(sp, f"{name} {sub}")
            elif not isinstance(a, argparse._HelpAction) and not a.help:
                missing.append(f"{name} {'/'.join(a.option_strings) or a.dest}")
    walk(parser, "shock")
    assert not missing, missing


def test_the_bundled_sweep_example_is_documented_and_valid():
    from sim.sweep import load_sweep
    scenes = load_sweep("delta_restitution")
    assert len(scenes) == 4 and len({s.hash() for s in scenes}) == 4
    from shockbase.resources import data_root
    text = (data_root() / "sweeps" / "delta_restitution.toml").read_text()
    assert "shock sweep delta_restitution" in text and "index.json" in text


def test_guides_never_take_a_data_colour():
    from fitting import plotting
    from paper import style
    from shockbase import plotstyle
    data = set(plotstyle.COLORS) | {plotstyle.REFERENCE_COLOR}
    assert not set(plotstyle.GUIDE_COLOR.values()) & data
    assert plotstyle.guide_color(0.25) not in data          # a slope without its own colour
    # one style: fitting's and the paper's names are shockbase.plotstyle's objects
    for name in ("DPI", "new_figure", "save_figure"):
        assert getattr(plotting, name) is getattr(style, name) is getattr(plotstyle, name)
    for name in ("COLORS", "GUIDE_COLOR", "REFERENCE_COLOR"):
        assert getattr(style, name) is getattr(plotstyle, name)
    assert plotting._COLORS is plotstyle.COLORS


def test_the_eta_extrapolates_the_measured_cost():
    import io
    from sim.progress import EnsembleProgress, predicted_wall
    hist = [(t, 0.01 * t ** 1.5) for t in (1.0, 10.0, 100.0)]     # cost ~ t^1.5
    assert predicted_wall(hist, 1e4) == pytest.approx(0.01 * 1e6)
    buf = io.StringIO()
    bar = EnsembleProgress("x", 1e4, [1, 2], workers=1, enabled=True, stream=buf)
    for t, w in hist:
        bar.update(1, 0, t, w)
        time.sleep(0.21)
    # seed 1 has 1e4 - 10 s to go, seed 2 (not started) is assumed to cost the same
    assert bar.eta() == pytest.approx(0.01 * 1e6 - 10.0 + 0.01 * 1e6)
    bar.close()
    assert "ETA" in buf.getvalue()


def test_demo_rows_rest_on_clean_windows(tmp_path):
    """Figs. 2 and 4 at the tiny scale: every windowed row ends before the front of its
    own run passes 0.4 box, and the shading starts at the earliest run's."""
    from paper import run_figures
    res = run_figures([2, 4], scale="tiny", out=tmp_path, quiet=True)
    for n in (2, 4):
        data = res[n].data
        tps = {c["label"]: c["t_periodic"] for c in data.info["curves"]}
        assert data.info["t_periodic"] == min(tps.values())
        for key, value in data.numbers.items():
            label = next((lab for lab in tps if key.startswith(lab + ":")), None)
            if label is None or not np.isfinite(tps[label]):
                continue
            for lo, hi in re.findall(r"\[([-0-9.e+]+), ([-0-9.e+]+)\]", key + str(value)):
                assert float(hi) < tps[label], (key, value, tps[label])


def test_no_traceback_and_real_exit_status_in_a_subprocess(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('phi = "0.2"\n')
    r = subprocess.run([sys.executable, "-m", "shock_cli", "simulate", str(bad), "-o",
                        str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().count("\n") == 0 and "phi" in r.stderr


def test_one_environment_prefix_and_the_old_kernel_dir_name_still_read(tmp_path, monkeypatch):
    """SHOCK_KERNEL_DIR chooses the kernel folder; GRANULAR_SHOCK_KERNEL_DIR (0.1) still
    does when the new name is unset, with a DeprecationWarning naming the new one."""
    from shockbase.env import getenv
    from sim.core.build import kernel_dir
    monkeypatch.delenv("SHOCK_KERNEL_DIR", raising=False)
    monkeypatch.setenv("GRANULAR_SHOCK_KERNEL_DIR", str(tmp_path / "old"))
    with pytest.warns(DeprecationWarning, match="set SHOCK_KERNEL_DIR instead"):
        assert kernel_dir() == tmp_path / "old"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(tmp_path / "new"))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert kernel_dir() == tmp_path / "new"
    monkeypatch.delenv("SHOCK_KERNEL_DIR")
    monkeypatch.delenv("GRANULAR_SHOCK_KERNEL_DIR")
    assert getenv("KERNEL_DIR", "fallback") == "fallback"
