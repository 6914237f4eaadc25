"""The example gallery runs: every script in examples/ is run as a user would run it
(a fresh interpreter, `--out` a temporary folder) and what it prints or writes is
checked against the physics or the file format, so an example cannot rot.

The examples are small (boxes of 70-100 diameters, t <= 1000 t_c) and use only kernel
configurations the rest of the suite compiles too (plain 2D, ambient, sizes)."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sim

ROOT = Path(__file__).parents[1]
EXAMPLES = ROOT / "examples"
PNG = b"\x89PNG\r\n\x1a\n"
COMPILE_NOTE = "shock: "        # a kernel-compilation notice (sim.core.build), if shown


def run_example(name, tmp_path, clean_stderr=False):
    """(stdout, output folder) of examples/NAME run in a fresh interpreter;
    clean_stderr: nothing on stderr but kernel-compilation notes (no warning, no
    traceback, no log line from a library)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), "--out", str(out)],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    if clean_stderr:
        noise = [ln for ln in proc.stderr.splitlines()
                 if ln.strip() and not ln.lstrip().startswith(COMPILE_NOTE)]
        assert not noise, proc.stderr[-3000:]
    return proc.stdout, out


def number(pattern, text):
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in:\n{text}"
    return [float(g) for g in m.groups()]


def assert_png(path):
    path = Path(path)
    assert path.is_file(), path
    assert path.read_bytes()[:8] == PNG, path
    assert path.stat().st_size > 10_000, path     # a drawn figure, not an empty canvas


def figure(text):
    m = re.search(r"figure: (\S+\.png)", text)
    assert m, text
    return m.group(1)


def test_every_example_is_tested():
    tested = {"blast_and_fit.py", "digitized_curve.py", "bidisperse_gas.py",
              "ambient_crossover.py", "theory_check.py", "checkpoint_resume.py",
              "dask_ensemble.py", "read_results.py", "add_an_effect.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested
    for p in EXAMPLES.glob("*.py"):
        assert p.read_text().startswith('"""'), f"{p.name} needs a docstring (the gallery's text)"


def test_blast_and_fit(tmp_path):
    out, folder = run_example("blast_and_fit.py", tmp_path)
    assert "2 runs, 25 samples from t = 1 to 1000 t_c" in out
    alpha, err = number(r"alpha = ([\d.]+) \+- ([\d.]+)", out)
    # a small box: below the paper's 0.348, far from BCK's decaying slope and from 1/2
    assert 0.25 < alpha < 0.40 and 0 < err < 0.03, out
    assert "verdict:" in out and "BCK vs t^{1/3} on [" in out
    assert_png(figure(out))
    assert (folder / "blast_fit.json").is_file() and (folder / "blast_fit.csv").is_file()


def test_digitized_curve(tmp_path):
    out, folder = run_example("digitized_curve.py", tmp_path)
    alpha, err = number(r"power-law curve: alpha = ([\d.]+) \+- ([\d.]+)", out)
    assert abs(alpha - 1 / 3) < max(4 * err, 0.01), out
    assert "verdict: power13 preferred" in out
    assert "log curve, whole range: preferred = None" in out
    assert "no model fits this window" in out
    assert "bck: parameters not identified" in out
    assert "log curve on the power-law window" in out
    assert (folder / "digitized_power.csv").is_file() and (folder / "digitized_power.json").is_file()
    fit = json.loads((folder / "digitized_power_fit.json").read_text())
    assert fit["verdict"]["preferred"] == "power13"
    assert_png(figure(out))


def test_bidisperse_gas(tmp_path):
    out, folder = run_example("bidisperse_gas.py", tmp_path)
    rows = dict(re.findall(r"^(\S+): R\(1000 t_c\) = .*alpha = ([\d.]+)", out, re.M))
    assert set(rows) == {"identical", "bidisperse-small"}, out
    for a in rows.values():
        assert 0.25 < float(a) < 0.40, out
    assert (folder / "bidisperse-small.toml").is_file()
    assert_png(figure(out))


def test_ambient_crossover(tmp_path):
    out, _ = run_example("ambient_crossover.py", tmp_path)
    (t_hot,) = number(r"Lambda = 0\.2: t_x = ([\d.]+) t_c", out)
    (t_cool,) = number(r"Lambda = 0\.1: t_x = ([\d.]+) t_c", out)
    assert 1 < t_hot < t_cool < 160, out         # a hotter background crosses over first
    (slope,) = number(r"slope d ln t_x / d ln Lambda = (-?[\d.]+)", out)
    assert -2.5 < slope < -0.8, out
    assert_png(figure(out))


def test_theory_check(tmp_path):
    out, _ = run_example("theory_check.py", tmp_path)
    (err,) = number(r"max \|error\| = ([\d.e+-]+)", out)
    assert err < 1e-11, out
    errs = [float(x) for x in re.findall(r"relative error [\d.e+-]+ at ln tau = 10, "
                                         r"([\d.e+-]+) at ln tau = 1e4", out)]
    assert len(errs) == 3 and errs[0] > errs[1] > errs[2] and errs[2] < 1e-10, out
    (xi,) = number(r"xi = ([\d.]+)", out)
    assert abs(xi - 1.583) < 0.002, out           # the hard-disk Sedov prefactor at phi 0.2
    assert_png(figure(out))


def test_checkpoint_resume(tmp_path):
    out, folder = run_example("checkpoint_resume.py", tmp_path)
    assert "stopped: status interrupted, 6 of 17 samples" in out
    assert "bit-identical to the uninterrupted run: True" in out
    assert "continued to t = 316.2 t_c (21 samples" in out and "kept: True" in out
    assert (folder / "resume_longer.npz").is_file() and (folder / "resume_longer.json").is_file()


def test_dask_ensemble(tmp_path):
    out, folder = run_example("dask_ensemble.py", tmp_path, clean_stderr=True)
    assert re.search(r"cluster: 2 workers, scheduler dask://[\d.]+:\d+", out), out
    assert "4 runs on the cluster" in out and "13 samples to t = 300 t_c" in out
    assert "bit-identical to local processes (radius, moving, collisions): True" in out
    ens = sim.load_ensemble(folder / "dask_ensemble.npz")
    assert [r.meta["seed"] for r in ens.runs] == [1, 2, 3, 4]
    # one seed run again here, in this process: the cluster's numbers, bit for bit
    again = sim.run_scene(ens.scene, 3)
    assert np.array_equal(again.series["radius"], ens.stack("radius")[2])
    assert np.array_equal(again.series["collisions"], ens.stack("collisions")[2])
    printed = [float(x) for x in re.findall(r"R\(t_end\) = ([\d.]+) diameters, \d+", out)]
    assert printed == pytest.approx(ens.stack("radius")[:, -1], abs=1e-6)
    # the printed mean and standard error are those of the four runs (ddof = 1)
    mean, err = number(r"mean R\(t_end\) = ([\d.]+) \+- ([\d.]+)", out)
    last = ens.stack("radius")[:, -1]
    assert mean == pytest.approx(last.mean(), abs=1e-3)
    assert err == pytest.approx(last.std(ddof=1) / 2, abs=1e-3)
    # a blast: R grows like ~t^{1/3} (a small box: a little below) and stays inside it
    t, R = ens.t, ens.series["radius"]
    late = t >= 25
    slope = np.polyfit(np.log(t[late]), np.log(R[late]), 1)[0]
    assert 0.25 < slope < 0.40 and R[-1] < 0.5 * ens.scene.box, (slope, R[-1])


def test_read_results(tmp_path):
    out, folder = run_example("read_results.py", tmp_path)
    # the files, read here with numpy alone: the format the example describes
    with np.load(folder / "blast_run.npz") as z:
        run = {k: z[k] for k in z.files}
    with np.load(folder / "blast_ensemble.npz") as z:
        ens = {k: z[k] for k in z.files}
    meta = json.loads((folder / "blast_ensemble.json").read_text())
    assert meta["kind"] == "ensemble" and meta["n_runs"] == 3
    assert json.loads(str(ens["meta_json"])) == meta        # the same metadata twice
    assert meta["units"]["t"].startswith("t_c") and "diameter" in meta["units"]["length"]
    assert ens["radius_runs"].shape == (3, 13) and run["radius"].shape == (13,)
    # the ensemble's columns are the mean and standard error (ddof = 1) of its runs,
    # and its seed-1 row is the single run of seed 1
    assert np.allclose(ens["radius_mean"], ens["radius_runs"].mean(axis=0), rtol=1e-12)
    assert np.allclose(ens["radius_stderr"], ens["radius_runs"].std(axis=0, ddof=1)
                       / np.sqrt(3), rtol=1e-12)
    assert np.array_equal(ens["radius_runs"][0], run["radius"])
    assert "run read back bit for bit: True; the ensemble's seed-1 run is the same run: " \
           "True" in out
    # what was printed is what the files hold
    (r_run,) = number(r"run: RunResult, 1 run\(s\), 13 samples, R\(300 t_c\) = ([\d.]+) "
                      r"\+- nan", out)
    r_ens, e_ens = number(r"ensemble: EnsembleResult, 3 run\(s\), 13 samples, "
                          r"R\(300 t_c\) = ([\d.]+) \+- ([\d.]+)", out)
    assert r_run == pytest.approx(run["radius"][-1], abs=1e-3)
    assert (r_ens, e_ens) == pytest.approx((ens["radius_mean"][-1],
                                            ens["radius_stderr"][-1]), abs=1e-3)
    # the bundled paper-scale ensemble: its slope over t >= 100 t_c, fitted here by
    # least squares on ln R, is the printed alpha (t^{1/3}-like, drifting a little up)
    bundled = sim.load_result(ROOT / "data" / "ensembles" / "late_2d_step_delta=1e-4.npz")
    assert isinstance(bundled, sim.EnsembleResult) and bundled.n_runs == 2
    assert bundled.scene.box == 1000.0 and bundled.t[-1] == pytest.approx(1e6)
    t, R = bundled.t, bundled.series["radius"]
    w = t >= 100
    ls = np.polyfit(np.log(t[w]), np.log(R[w]), 1)[0]
    (alpha,) = number(r"bundled on t >= 100 t_c: alpha = ([\d.]+)", out)
    assert 0.30 < alpha < 0.37 and abs(alpha - ls) < 0.01, (alpha, ls)
    assert "verdict:" in out
    assert_png(figure(out))


def test_add_an_effect(tmp_path):
    from sim.core.build import KernelConfig

    out, _ = run_example("add_an_effect.py", tmp_path)
    assert "in its TOML: [effects.cavity] radius = 6.0" in out
    assert "refused: effects.cavity.radius must be <= box / 4 = 20, got 30" in out
    rows = {name: (int(n), float(r), int(m)) for name, n, r, m in re.findall(
        r"^(\w+): (\d+) particles, closest background particle ([\d.]+) diameters from "
        r"the impulse point, removed (\d+)", out, re.M)}
    (n_u, r_u, m_u), (n_c, r_c, m_c) = rows["uniform"], rows["cavity"]
    assert m_u == 0 and r_u < 6.0 <= r_c and n_u - n_c == m_c, rows
    # the cavity held about n pi a^2 background disks (n the number density, a = 6;
    # a little fewer: the impulse disks at the centre take some of its area)
    expected = n_u / 80.0 ** 2 * np.pi * 6.0 ** 2
    assert 0.6 * expected < m_c < 1.05 * expected, (m_c, expected)
    # no new kernel: both scenes load the plain 2D periodic kernel's module
    mods = dict(re.findall(r"^(\w+): kernel module (\S+)$", out, re.M))
    assert mods["uniform"] == mods["cavity"], mods
    assert mods["cavity"].startswith(f"_shock_kernel_{KernelConfig(dim=2).tag}_"), mods
    table = [tuple(map(float, ln.split())) for ln in re.findall(
        r"^ +[\d.]+ +[\d.]+ +[\d.]+ +[\d.]+$", out, re.M)]
    t, ratio = np.array([r[0] for r in table]), np.array([r[3] for r in table])
    assert len(table) == 5 and t[-1] == 300.0, out
    # a head start (the impulse disks cross the cavity without a collision), then the
    # blast forgets it as it sweeps up far more mass than the cavity held
    assert ratio[1] > 1.2 and np.all(np.diff(ratio[1:]) < 0) and 1.0 < ratio[-1] < 1.15
    # at t = 1 t_c nothing has hit the cavity's edge yet: the impulse's whole energy,
    # 2d disks of mass 1 at v0 = 1 (2 in 2D); in the uniform gas some is already lost
    energy = dict(re.findall(r"^(\w+): moving disks .* of ([\d.]+) at t = 1 t_c", out, re.M))
    assert float(energy["cavity"]) == pytest.approx(2.0, abs=1e-4)
    assert float(energy["uniform"]) < 1.9
    assert_png(figure(out))
