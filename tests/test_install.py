"""The toolkit works without the repository: build the wheel, install it into a fresh
virtual environment, and run the main commands in an empty folder outside the checkout.

The fresh environment gets the test environment's third-party packages through a .pth
line (a plain path: the editable install's finder there is not activated), so nothing of
the checkout is importable; the test asserts that.

Building and running it takes minutes (the whole demo), so those tests are not part of the
unit suite: marked `install`, deselected by default, run by `make test-install` (CI: its
own step of .ci/run)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(cmd, cwd, timeout=600, env=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       env=env)
    assert r.returncode == 0, f"{cmd}\nstdout:\n{r.stdout[-3000:]}\nstderr:\n{r.stderr[-3000:]}"
    return r


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(base / "dist"),
          str(ROOT)], cwd=base)
    wheel, = (base / "dist").glob("granular_shock-*.whl")
    venv = base / "venv"
    _run([sys.executable, "-m", "venv", str(venv)], cwd=base)
    py = venv / "bin" / "python"
    site = Path(_run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                     cwd=base).stdout.strip())
    deps = [p for p in sys.path if p.endswith("site-packages")]
    (site / "test-deps.pth").write_text("\n".join(deps) + "\n")
    _run([str(py), "-m", "pip", "install", "--no-deps", "-q", str(wheel)], cwd=base)
    work = base / "empty"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SHOCK_DATA_DIR")}
    return venv, work, env


@pytest.mark.install
def test_the_wheel_holds_the_bundled_data_and_nothing_of_the_checkout(installed):
    venv, work, env = installed
    r = _run([str(venv / "bin" / "python"), "-c",
              "import sim, paper, fitting, theory, shockbase, shockdata\n"
              "from shockbase.resources import bundled_scene_names, bundled_curve_paths\n"
              "print(sim.__file__); print(shockdata.__file__)\n"
              "print(','.join(bundled_scene_names())); print(len(bundled_curve_paths()))"],
             cwd=work, env=env)
    sim_file, data_file, scenes, n_curves = r.stdout.split()
    assert str(ROOT) not in sim_file and str(ROOT) not in data_file
    assert str(venv) in sim_file
    assert {"paper", "quick", "fig_3", "viscoelastic"} <= set(scenes.split(","))
    assert int(n_curves) >= 4


@pytest.mark.install
def test_main_commands_run_from_an_empty_folder(installed):
    venv, work, env = installed
    shock = str(venv / "bin" / "shock")
    r = _run([shock, "fit", "--bundled", "-o", "fit"], cwd=work, env=env)
    assert "preferred by AIC" in r.stdout and len(list((work / "fit").glob("*.json"))) >= 4
    _run([shock, "simulate", "quick", "-o", "quick", "-q"], cwd=work, env=env)
    assert (work / "quick.npz").exists() and (work / "quick.json").exists()
    _run([shock, "paper", "--scale", "quick", "--figure", "3", "-o", "p", "-q"], cwd=work,
         env=env)
    assert (work / "p" / "figures" / "fig3_radius_bck.png").exists()
    assert "BCK R0" in (work / "p" / "report.md").read_text()
    r = _run([shock, "demo", "-o", "demo", "-q"], cwd=work, env=env, timeout=900)
    report = (work / "demo" / "report.md").read_text()
    assert all(f"## Figure {n}" in report for n in range(1, 9))
    assert "Not made" not in report


def test_every_package_folder_is_in_the_wheel():
    import tomllib
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(cfg["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for top in ("shockbase", "theory", "sim", "fitting", "paper")
             for p in (ROOT / top).rglob("__init__.py")}
    assert found <= listed, found - listed
    data = {"shockdata." + p.name for p in (ROOT / "data").iterdir()
            if p.is_dir() and not p.name.startswith(("_", "."))}
    assert data <= listed, data - listed
