"""Scenes, observables, outputs, ensembles, checkpoint/restart, CLI."""
import json
import subprocess
import sys

import numpy as np
import pytest

from sim import (Scene, build_system, load_ensemble, read_result, run_ensemble, run_scene,
                 write_result)
from sim.observables import derived, measure
from sim.schedule import sample_times

QUICK = dict(name="t", box=60.0, t_end=600.0, n_samples=15, seeds=(4,))


def test_scene_toml_round_trip(tmp_path):
    s = Scene(**QUICK, snapshot_times=(10.0,), effects={"hopping": {"kappa": 0.1}})
    p = tmp_path / "s.toml"
    s.save(p)
    s2 = Scene.load(p)
    assert s2 == s and hash(s2) == hash(s) and s2.hash() == s.hash()
    s2.save(tmp_path / "s2.toml")
    assert Scene.load(tmp_path / "s2.toml") == s
    assert s2.effects["hopping"] == {"kappa": 0.1, "every": 100, "scope": "system"}
    with pytest.raises((TypeError, AttributeError)):
        s2.effects["hopping"] = {}               # frozen all the way down


def test_bundled_scenes_load():
    from pathlib import Path

    from shockbase.resources import bundled_scene_names
    files = sorted(Path(__file__).parents[1].joinpath("data", "scenes").glob("*.toml"))
    # the folder is there and holds every scene the toolkit names (paper.toml, quick.toml,
    # the figures' scenes): an empty glob must not pass
    assert {"paper", "quick", "fig_3", "late_2d"} <= {f.stem for f in files}
    assert {f.stem for f in files} == set(bundled_scene_names())
    for f in files:
        s = Scene.load(f)
        assert s.name == f.stem, f


def test_the_hash_is_the_physics_not_the_name():
    s = Scene(name="a", box=80.0, t_end=100.0)
    assert s.replace(name="b").hash() == s.hash()
    assert s.replace(delta=1e-6).hash() != s.hash()
    assert s.replace(seeds=(1, 2)).hash() != s.hash()
    assert s.replace(seeds=(1, 2)).hash(ignore=("seeds",)) == s.hash(ignore=("seeds",))
    from sim.results import scene_differences
    other = s.replace(name="b", delta=1e-6, t_end=200.0)
    assert scene_differences(s, other) == {"delta": (1e-6, 1e-4), "t_end": (200.0, 100.0)}
    with pytest.raises(ValueError, match="colour"):
        s.hash(ignore=("colour",))


def test_a_result_written_under_the_old_hash_still_matches_its_scene(tmp_path):
    """Files of 0.1.0 stored a hash that included the scene's name: the scene stored
    beside it decides, so a saved result of the same physics is not replaced silently
    nor taken for another scene."""
    from sim.results import check_result_target, read_result, stored_scene_hash
    s = Scene(name="a", box=40.0, t_end=20.0, n_samples=5)
    res = run_scene(s)
    path = tmp_path / "r"
    write_result(res, path)
    npz = tmp_path / "r.npz"
    _, meta = read_result(npz)
    assert stored_scene_hash({**meta, "scene_hash": "0123456789abcdef"}) == s.hash()
    check_result_target(path, same_scene_ok=s.replace(name="renamed"))
    with pytest.raises(OSError, match="already holds a complete result"):
        check_result_target(path, same_scene_ok=s.replace(t_end=40.0))


@pytest.mark.parametrize("text,match", [
    ("boxx = 3\n", "boxx"),
    ("[effects.wind]\nspeed = 1\n", "wind"),
    ("[effects.hopping]\nkapa = 1\n", "kapa"),
    ("observables = ['radius', 'colour']\n", "colour"),
    ("phi = 1.5\n", "phi"),
    ("t_first = 100.0\nt_end = 10.0\n", "t_first"),
])
def test_scene_errors_name_the_key(tmp_path, text, match):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        Scene.load(p)


def test_observables_change_nothing_in_the_trajectory():
    a = Scene(**QUICK, observables=("moving",))
    b = Scene(**QUICK, observables=("radius", "radius_rms", "radius_front", "moving",
                                    "radial_momentum", "energy", "collisions",
                                    "delta_rule"), snapshot_times=(50.0, 300.0))
    sa, sb = build_system(a, 4), build_system(b, 4)
    for sysm, scene in ((sa, a), (sb, b)):
        for ts in sample_times(scene):
            sysm.engine.run_until(ts * sysm.t_c)
            measure(sysm.engine.view, ts * sysm.t_c, sysm.centre, scene.observables)
    da, db = sa.engine.state_dict(), sb.engine.state_dict()
    for k in da:
        np.testing.assert_array_equal(da[k], db[k], err_msg=k)


def test_observable_definitions_by_direct_computation():
    s = Scene(**QUICK, observables=("radius", "radius_rms", "moving", "radial_momentum",
                                    "energy", "collisions"))
    sysm = build_system(s, 4)
    eng = sysm.engine
    eng.run_until(200 * sysm.t_c)
    obs = measure(eng.view, eng.time, sysm.centre, s.observables)
    x = eng.positions() - sysm.centre
    x -= s.box * np.round(x / s.box)
    v = eng.velocities
    moving = np.flatnonzero(np.any(v != 0, axis=1) | (eng.particle_collisions > 0))
    r = np.linalg.norm(x[moving], axis=1)
    assert obs["moving"] == len(moving)
    assert obs["radius"] == pytest.approx(r.mean(), rel=1e-12)
    assert obs["radius_rms"] == pytest.approx(np.sqrt(np.mean(r ** 2)), rel=1e-12)
    pr = np.sum(np.sum(v[moving] * x[moving], axis=1) / r)
    assert obs["radial_momentum"] == pytest.approx(pr, rel=1e-10)
    assert obs["energy"] == pytest.approx(0.5 * np.sum(v ** 2), rel=1e-12)


def test_ensemble_mean_and_stderr_match_direct_computation():
    s = Scene(**{**QUICK, "seeds": (1, 2, 3)})
    ens = run_ensemble(s, max_workers=2)
    stack = np.vstack([run_scene(s, k).series["radius"] for k in (1, 2, 3)])
    np.testing.assert_array_equal(ens.stack("radius"), stack)   # same seeds, same runs
    np.testing.assert_allclose(ens.mean("radius"), stack.mean(axis=0), rtol=1e-14)
    np.testing.assert_allclose(ens.stderr("radius"), stack.std(axis=0, ddof=1) / np.sqrt(3),
                               rtol=1e-12)


def test_output_file_is_self_describing(tmp_path):
    s = Scene(**QUICK, snapshot_times=(100.0,))
    ens = run_ensemble(s)
    p = write_result(ens, tmp_path / "out.npz")
    arrays, meta = read_result(p)
    assert meta["scene"] == s.to_dict()
    assert meta["runs"][0]["seed"] == 4 and meta["runs"][0]["entropy"] == "4"
    assert meta["units"]["t"].startswith("t_c")
    assert meta["runs"][0]["collisions"] > 0 and meta["runs"][0]["wall_time_s"] > 0
    assert "version" in meta
    assert arrays["radius_mean"].shape == arrays["t"].shape
    assert arrays["snapshot0_positions"].shape[1] == 2
    side = json.loads((tmp_path / "out.json").read_text())
    assert side == meta


def test_saved_ensemble_loads_back_with_the_same_numbers(tmp_path):
    s = Scene(**{**QUICK, "seeds": (4, 5)}, snapshot_times=(100.0,),
              observables=("radius", "moving", "collisions"))
    ens = run_ensemble(s, max_workers=2)
    back = load_ensemble(write_result(ens, tmp_path / "e.npz"))
    assert back.scene == s and back.scene.hash() == s.hash()
    for name in ("radius", "moving", "collisions", "N_times_R"):   # raw and derived
        np.testing.assert_array_equal(back.stack(name), ens.stack(name))
        np.testing.assert_array_equal(back.mean(name), ens.mean(name))
        np.testing.assert_array_equal(back.stderr(name), ens.stderr(name))
    assert back.meta == ens.meta
    a0, b0 = ens.runs[0].snapshots[0], back.runs[0].snapshots[0]
    assert a0.t == b0.t
    for field in ("positions", "moving", "type"):
        np.testing.assert_array_equal(getattr(a0, field), getattr(b0, field))
    with pytest.raises(ValueError, match="single run"):
        load_ensemble(write_result(run_scene(s), tmp_path / "one.npz"))


def test_restart_is_bit_identical(tmp_path):
    s = Scene(**QUICK, snapshot_times=(20.0,))
    full = run_scene(s)
    ck = tmp_path / "ck.npz"
    part = run_scene(s, checkpoint=ck, stop_after_samples=7)
    assert part.meta["status"] == "interrupted" and len(part.t) == 7
    # the partial checkpoint is a valid file
    from sim.runner import read_checkpoint
    assert read_checkpoint(ck, s, 4)[0] == 7
    resumed = run_scene(s, checkpoint=ck, resume=True)
    assert resumed.meta["status"] == "complete"
    for k in full.series:
        np.testing.assert_array_equal(full.series[k], resumed.series[k], err_msg=k)
    assert resumed.meta["events"] == full.meta["events"]


def test_a_resumed_run_reports_the_cost_of_all_its_processes(tmp_path):
    import json
    import time

    from sim.runner import read_checkpoint
    s = Scene(**QUICK)
    ck = tmp_path / "ck.npz"
    run_scene(s, checkpoint=ck, stop_after_samples=7)
    first = read_checkpoint(ck, s, 4)[4]
    assert first is not None and first > 0
    t0 = time.perf_counter()
    resumed = run_scene(s, checkpoint=ck, resume=True)
    this_process = time.perf_counter() - t0
    assert resumed.meta["wall_time_s"] >= first + 0.95 * this_process - 0.01
    assert "wall_time_note" not in resumed.meta
    # a checkpoint that does not record its cost (older versions): said, not hidden
    ck2 = tmp_path / "ck2.npz"
    run_scene(s, checkpoint=ck2, stop_after_samples=7)
    with np.load(ck2) as z:
        d = {k: z[k] for k in z.files}
    meta = json.loads(str(d["meta_json"]))
    meta.pop("wall_time_s")
    d["meta_json"] = np.array(json.dumps(meta))
    np.savez(ck2, **d)
    assert read_checkpoint(ck2, s, 4).wall_s is None
    assert not read_checkpoint(ck2, s, 4).cost_complete
    again = run_scene(s, checkpoint=ck2, resume=True, stop_after_samples=10)
    assert "misses the processes before it" in again.meta["wall_time_note"]
    # its own checkpoint records a cost, but one that misses the first process: the
    # next resume still says so
    assert read_checkpoint(ck2, s, 4).wall_s > 0
    assert not read_checkpoint(ck2, s, 4).cost_complete
    last = run_scene(s, checkpoint=ck2, resume=True)
    assert last.meta["status"] == "complete"
    assert "misses the processes before it" in last.meta["wall_time_note"]


def test_resume_refuses_another_scene(tmp_path):
    s = Scene(**QUICK)
    ck = tmp_path / "ck.npz"
    run_scene(s, checkpoint=ck, stop_after_samples=3)
    with pytest.raises(ValueError, match="another scene"):
        run_scene(s.replace(restitution=0.2), checkpoint=ck, resume=True)


def test_a_finished_run_continues_to_a_later_t_end_as_if_run_at_once(tmp_path):
    # the same log grid (a quarter decade a sample) to 1e2 t_c, then on to 1e3 t_c
    short = Scene(**{**QUICK, "t_end": 1e2, "n_samples": 9})
    long = short.replace(name="t_long", t_end=1e3, n_samples=13)
    assert long.continuation_problem(short) is None
    ck = tmp_path / "ck.npz"
    first = run_scene(short, checkpoint=ck)
    assert first.meta["status"] == "complete" and "continued_from" not in first.meta
    went_on = run_scene(long, checkpoint=ck, resume=True)
    at_once = run_scene(long)
    assert went_on.meta["status"] == "complete" and len(went_on.t) == 13
    for k in at_once.series:
        np.testing.assert_array_equal(went_on.series[k], at_once.series[k], err_msg=k)
    assert went_on.meta["events"] == at_once.meta["events"]
    assert went_on.meta["continued_from"] == {"scene_hash": short.hash(), "t_end": 1e2}
    assert went_on.meta["scene_hash"] == long.hash()


def test_a_run_continues_only_on_its_own_grid_and_physics(tmp_path):
    short = Scene(**{**QUICK, "t_end": 1e2, "n_samples": 9})
    ck = tmp_path / "ck.npz"
    run_scene(short, checkpoint=ck)
    off_grid = short.replace(t_end=1e3, n_samples=12)       # another spacing
    assert "not the first" in off_grid.continuation_problem(short)
    with pytest.raises(ValueError, match="another scene.*keep its spacing"):
        run_scene(off_grid, checkpoint=ck, resume=True)
    other = short.replace(t_end=1e3, n_samples=13, delta=1e-3)
    assert "delta" in other.continuation_problem(short)
    with pytest.raises(ValueError, match=r"another scene.*differs in delta \(0.0001 there"):
        run_scene(other, checkpoint=ck, resume=True)
    shorter = short.replace(t_end=10 ** 1.5, n_samples=7)   # a prefix of it, not a sequel
    with pytest.raises(ValueError, match="continued, not shortened"):
        run_scene(shorter, checkpoint=ck, resume=True)
    moved = short.replace(t_end=1e3, n_samples=13, snapshot_times=(50.0,))
    assert "only later snapshots" in moved.continuation_problem(short)


def test_a_continued_hopping_run_with_a_later_snapshot_is_the_run_made_at_once(tmp_path):
    # an effect with state of its own (removals, the test schedule) and a snapshot added
    # beyond the first t_end; interrupted and resumed once more on the way
    hop = dict(name="hop", box=100.0, phi=0.4, seeds=(1,),
               observables=("radius", "moving", "removed"))       # as in test_effects
    short = Scene(**hop, t_end=1e2, n_samples=9,
                  effects={"hopping": {"kappa": 0.2, "every": 100, "scope": "system"}})
    long = short.replace(t_end=1e3, n_samples=13, snapshot_times=(300.0,))
    ck = tmp_path / "ck.npz"
    run_scene(short, checkpoint=ck)
    part = run_scene(long, checkpoint=ck, resume=True, stop_after_samples=11)
    assert part.meta["status"] == "interrupted"
    went_on = run_scene(long, checkpoint=ck, resume=True)
    at_once = run_scene(long)
    assert went_on.series["removed"][-1] > 0
    for k in at_once.series:
        np.testing.assert_array_equal(went_on.series[k], at_once.series[k], err_msg=k)
    np.testing.assert_array_equal(went_on.snapshots[0].positions,
                                  at_once.snapshots[0].positions)
    assert went_on.meta["continued_from"]["t_end"] == 1e2     # kept through the resume


def test_a_continued_run_keeps_the_times_it_sampled_at(tmp_path):
    # a grid whose longer version differs from the shorter one in the last place
    short = Scene(**{**QUICK, "t_end": 3e2, "n_samples": 10})
    long = short.replace(t_end=10 ** (np.log10(3e2) * 12 / 9), n_samples=13)
    assert long.continuation_problem(short) is None
    ck = tmp_path / "ck.npz"
    first = run_scene(short, checkpoint=ck)
    went_on = run_scene(long, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(went_on.t[:10], first.t)
    np.testing.assert_array_equal(went_on.t[:10], sample_times(short))
    np.testing.assert_allclose(went_on.t, sample_times(long), rtol=1e-12)
    for k in first.series:
        np.testing.assert_array_equal(went_on.series[k][:10], first.series[k], err_msg=k)


def test_derived_collision_rate():
    series = {"collisions": np.array([0, 10, 30]), "moving": np.array([4, 10, 20]),
              "radius": np.array([1.0, 2.0, 4.0]), "delta_rule": np.array([0, 1, 3])}
    d = derived(series)
    np.testing.assert_allclose(d["collisions_per_distance"][1:], [2 * 10 / (10 * 1.0),
                                                                  2 * 20 / (20 * 2.0)])
    np.testing.assert_allclose(d["N_times_R"][1:], [4.0, 4.0])
    np.testing.assert_allclose(d["delta_share"], [0, 0.1, 0.1])


def test_cli_simulate_writes_file(tmp_path):
    s = Scene(**QUICK)
    p = tmp_path / "s.toml"
    s.save(p)
    out = tmp_path / "o.npz"
    r = subprocess.run([sys.executable, "-m", "shock_cli", "simulate", str(p), "-o", str(out),
                        "-q"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    arrays, meta = read_result(out)
    assert meta["status"] == "complete"
    bad = tmp_path / "bad.toml"
    bad.write_text("boxx = 1\n")
    r = subprocess.run([sys.executable, "-m", "shock_cli", "simulate", str(bad), "-o",
                        str(out)], capture_output=True, text=True)
    assert r.returncode == 2 and "boxx" in r.stderr


def test_one_dimensional_lattice_scene():
    s = Scene(name="1d", dim=1, box=400.0, lattice_spacing=2.0, restitution=0.1,
              delta=1e-6, t_end=500.0, n_samples=10, seeds=(0,),
              observables=("radius", "moving"))
    res = run_scene(s)
    assert res.series["moving"][-1] > 10


def test_sweep_expands_and_resumes(tmp_path):
    from sim.sweep import expand_sweep, run_sweep
    spec = {"name": "sw", "box": 40.0, "t_end": 100.0, "n_samples": 5, "seeds": [1],
            "observables": ["radius"],
            "sweep": {"restitution": [0.1, 0.5], "delta": [1e-3]}}
    scenes = expand_sweep(spec)
    assert sorted(s.restitution for s in scenes) == [0.1, 0.5]
    assert len({s.hash() for s in scenes}) == 2
    log = []
    paths = run_sweep(scenes, tmp_path, log=log.append)
    assert all(p.exists() for p in paths) and all(m.startswith("done") for m in log)
    log.clear()
    run_sweep(scenes, tmp_path, log=log.append)
    assert all(m.startswith("skip") for m in log)
    with pytest.raises(ValueError, match="boxx"):
        expand_sweep({"boxx": 1, "sweep": {}})
    eff = expand_sweep({"name": "a", "effects": {"ambient": {"lam": 0.0}},
                        "sweep": {"ambient.lam": [0.0, 0.01]}})
    assert [s.effects["ambient"]["lam"] for s in eff] == [0.0, 0.01]


def test_two_shocks_until_fronts_meet():
    s = Scene(name="two", box=120.0, t_end=3000.0, n_samples=20, seeds=(2,),
              effects={"impulse_points": {"points": ((0.3, 0.5), (0.7, 0.5))}},
              observables=("radius", "radius_each", "moving_each", "fronts_met"))
    res = run_scene(s)
    each = res.series["radius_each"]
    met = res.series["fronts_met"]
    assert each.shape == (len(res.t), 2)
    # the two shocks are mirror images in law: their radii agree while apart
    apart = met == 0
    assert apart[0] and not apart[-1]            # they start apart and end merged
    early = apart & (res.t > 10)
    ratio = each[early, 0] / each[early, 1]
    assert np.all(np.abs(ratio - 1) < 0.25), ratio
    # they meet when the fronts have covered about half the separation (48 diameters)
    t_meet = res.t[np.argmax(~apart)]
    assert 0.3 * 48 < each[np.argmax(~apart) - 1].mean() < 48, (t_meet, each)
    with pytest.raises(ValueError, match="impulse_points"):
        Scene(name="bad", effects={"impulse_points": {"points": ((0.5,),)}})
    # the top-level spelling of granular-shock 0.1 files still loads, as the effect
    legacy = Scene.from_dict({**s.to_dict(), "effects": {},
                              "impulse_points": [[0.3, 0.5], [0.7, 0.5]]})
    assert legacy == s


def test_ctrl_c_leaves_a_valid_partial_file(tmp_path):
    import signal
    import time as _time
    s = Scene(name="long", box=300.0, t_end=1e7, n_samples=60, seeds=(1,),
              observables=("radius", "moving"))
    p = tmp_path / "long.toml"
    s.save(p)
    out = tmp_path / "long.npz"
    # a user's shell starts the command with SIGINT at its default and unblocked; the
    # test process need not (once in CI the child ignored the signal and ran to the
    # end): a child inherits an ignored disposition and a blocked mask, and Python
    # installs its KeyboardInterrupt handler only when SIGINT is not ignored at start-up
    def default_sigint():
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})

    proc = subprocess.Popen([sys.executable, "-m", "shock_cli", "simulate", str(p), "-o",
                             str(out), "--checkpoint", str(tmp_path / "ck.npz"),
                             "--checkpoint-every", "0.2", "-q"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_sigint)
    deadline = _time.time() + 300
    while not (tmp_path / "ck.npz").exists():   # the run is under way
        assert _time.time() < deadline and proc.poll() is None
        _time.sleep(0.1)
    _time.sleep(0.5)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, (err, signal.getsignal(signal.SIGINT))
    assert not out.exists()                      # a partial result goes beside OUT
    arrays, meta = read_result(tmp_path / "long.partial.npz")
    assert meta["status"] == "interrupted"
    assert 0 < len(arrays["t"]) < 60 and arrays["radius_mean"].shape == arrays["t"].shape
    from sim.runner import read_checkpoint        # and the checkpoint can resume
    assert read_checkpoint(tmp_path / "ck.npz", s, 1)[0] == len(arrays["t"])


def test_one_dimensional_pair_impulse_is_symmetric():
    s = Scene(name="1dpair", dim=1, box=401.0, lattice_spacing=2.0, impulse="pair",
              restitution=0.1, delta=1e-4, t_end=300.0, n_samples=8, seeds=(0,),
              observables=("radius", "moving", "radial_momentum"))
    sysm = build_system(s, 0)
    v = sysm.engine.velocities
    assert sorted(v[:2]) == [-1.0, 1.0] and np.all(v[2:] == 0)
    res = run_scene(s)
    # the two fronts are mirror images: the momentum along +-x of each side adds up
    assert res.series["radial_momentum"][-1] == pytest.approx(2.0, rel=1e-6)


def test_export_curve_round_trips_through_fitting(tmp_path):
    import fitting
    from sim.results import export_curve
    s = Scene(**{**QUICK, "seeds": (1, 2)})
    ens = run_ensemble(s, max_workers=2)
    p = write_result(ens, tmp_path / "e.npz")
    csv = export_curve(p, tmp_path / "curve.csv")
    curve = fitting.load_curve(csv)
    np.testing.assert_allclose(curve.t, ens.t)
    np.testing.assert_allclose(curve.R, ens.mean("radius"), rtol=1e-9)
    np.testing.assert_allclose(curve.sigma, ens.stderr("radius"), rtol=1e-5)
    with pytest.raises(ValueError, match="no observable 'colour'"):
        export_curve(p, tmp_path / "x.csv", observable="colour")


def test_a_failing_worker_is_not_hidden(monkeypatch):
    from concurrent.futures import ThreadPoolExecutor
    import sim.ensemble as srun
    real = srun._run_seed

    def flaky(args):
        if args[1] == 2:
            raise RuntimeError("seed 2 broke")
        return real(args)

    monkeypatch.setattr(srun, "_run_seed", flaky)
    s = Scene(**{**QUICK, "seeds": (1, 2)})
    with ThreadPoolExecutor(2) as ex, pytest.raises(RuntimeError, match="seed 2 broke"):
        run_ensemble(s, executor=ex)


def test_ensemble_with_an_interrupted_run_is_written(tmp_path):
    from sim import EnsembleResult
    s = Scene(**{**QUICK, "seeds": (1, 2)})
    full = run_scene(s, 1)
    part = run_scene(s, 2, stop_after_samples=5)
    ens = EnsembleResult(s, [full, part])
    assert ens.meta["status"] == "interrupted" and len(ens.t) == 5
    arrays, meta = read_result(write_result(ens, tmp_path / "p.npz"))
    assert arrays["radius_runs"].shape == (2, 5)
    with pytest.raises(ValueError, match="at least one run"):
        EnsembleResult(s, [])


def test_hopped_particles_leave_energy_and_moving_counts():
    s = Scene(name="hop", box=60.0, phi=0.45, t_end=300.0, seeds=(3,),
              effects={"hopping": {"kappa": 0.0, "every": 5}},
              observables=("moving", "energy"))
    sy = build_system(s, 3)
    e = sy.engine
    e.run_until(300 * sy.t_c)
    assert e.counter("removed") > 20
    obs = measure(e.view, e.time, sy.centre, s.observables)
    live_moving = np.count_nonzero(e.view.flag("moving")) - e.counter("removed")
    assert obs["moving"] == live_moving
    live = ~e.view.flag("removed")
    assert obs["energy"] == pytest.approx(0.5 * np.sum(e.velocities[live] ** 2), rel=1e-12)

def test_cli_continues_a_finished_run_and_refuses_another_grid_in_one_line(tmp_path):
    short = Scene(**{**QUICK, "t_end": 1e2, "n_samples": 9})
    files = {}
    for name, s in (("short", short), ("long", short.replace(t_end=1e3, n_samples=13)),
                    ("off", short.replace(t_end=1e3, n_samples=12))):
        files[name] = tmp_path / f"{name}.toml"
        s.save(files[name])
    ck = tmp_path / "ck.npz"

    def simulate(name, *extra):
        return subprocess.run([sys.executable, "-m", "shock_cli", "simulate",
                               str(files[name]), "-o", str(tmp_path / f"{name}.npz"),
                               "--checkpoint", str(ck), "-q", *extra],
                              capture_output=True, text=True)
    assert simulate("short").returncode == 0
    r = simulate("off", "--resume")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "keep its spacing" in r.stderr and "Traceback" not in r.stderr
    r = simulate("long", "--resume")
    assert r.returncode == 0, r.stderr
    arrays, meta = read_result(tmp_path / "long.npz")
    assert len(arrays["t"]) == 13 and meta["status"] == "complete"
    assert meta["runs"][0]["continued_from"]["t_end"] == 1e2
