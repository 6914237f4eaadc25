"""`make docs`: the user guide, the reference and research pages, the API reference and
the executed example gallery as HTML in build/docs/html.

Steps: copy the Markdown pages (README.md, docs/, examples/README.md) into build/docs/src
in the repository's layout, so their relative links hold; run every example
(examples/*.py, `--out` its own folder) and write one gallery page per example with its
docstring, code, printed output and figures; write the index and the API page; run
sphinx with docs/conf.py.  Needs the `docs` extra (sphinx, myst-parser); not part of the
tests (tests/test_examples.py runs the examples)."""
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "docs"
SRC = BUILD / "src"

API = """# API reference

Generated from the docstrings of the public packages (layers bottom to top; see
[architecture.md](docs/architecture.md)).

```{eval-rst}
.. automodule:: theory
   :no-members:

.. autofunction:: theory.bck_time
.. autofunction:: theory.bck_log_time
.. autofunction:: theory.bck_radius
.. autofunction:: theory.bck_radius_from_log_tau
.. autofunction:: theory.bck_radius_large_time
.. autofunction:: theory.bck_scales
.. autofunction:: theory.blast_prefactor
.. autofunction:: theory.ambient_crossover_time

.. automodule:: sim
   :no-members:

.. autoclass:: sim.Scene
.. autofunction:: sim.run_scene
.. autofunction:: sim.run_ensemble
.. autofunction:: sim.make_executor
.. autoclass:: sim.RunResult
.. autoclass:: sim.EnsembleResult
.. autofunction:: sim.write_result
.. autofunction:: sim.read_result
.. autofunction:: sim.evolve
.. autoclass:: sim.Engine

.. automodule:: fitting
   :no-members:

.. autofunction:: fitting.compare_models
.. autofunction:: fitting.fit_model
.. autoclass:: fitting.Comparison
.. autoclass:: fitting.ModelFit
.. autoclass:: fitting.Verdict
.. autoclass:: fitting.HeadToHead
.. autofunction:: fitting.local_slope
.. autofunction:: fitting.propose_windows
.. autofunction:: fitting.load_curve
.. autofunction:: fitting.crossover_time
.. autofunction:: fitting.bootstrap
```
"""

INDEX = """# granular-shock

The reference toolkit for shock (blast) propagation in granular gases.

```{toctree}
:maxdepth: 1
:caption: Start

README.md
docs/README.md
```

```{toctree}
:maxdepth: 1
:caption: User guide

docs/guide/README.md
docs/guide/run.md
docs/guide/scenes.md
docs/guide/fit.md
docs/guide/ensembles.md
docs/guide/effects.md
docs/guide/figures.md
```

```{toctree}
:maxdepth: 1
:caption: Example gallery (executed)

examples/README.md
GALLERY
```

```{toctree}
:maxdepth: 1
:caption: Reference

docs/reference.md
docs/sim.md
docs/effects.md
docs/fitting.md
docs/theory.md
docs/architecture.md
api.md
```

```{toctree}
:maxdepth: 1
:caption: Research notes (findings, dated)

docs/paper.md
docs/asymptotics.md
docs/engine-benchmarks.md
docs/accuracy-cost.md
docs/paper-scale-report.md
docs/beyond-paper-report.md
```
"""


def example_page(script: Path, out: Path) -> tuple[str, float]:
    """Run one example and return its gallery page (Markdown) and its wall time (s)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(script), "--out", str(out)], cwd=ROOT,
                          env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"example {script.name} failed:\n{proc.stderr[-3000:]}")
    code = script.read_text()
    doc = re.match(r'"""(.*?)"""', code, re.S).group(1).strip()
    title, _, body = doc.partition("\n")
    stdout = proc.stdout.replace(str(out) + os.sep, "")
    lines = [f"# {title.rstrip('.')}", "", body.strip(), "",
             f"[`examples/{script.name}`]({script.name}), run by `make docs` in "
             f"{wall:.1f} s; the output below is that run's.", "",
             "```python", code.rstrip(), "```", "", "Output:", "", "```text",
             stdout.rstrip(), "```", ""]
    for png in sorted(out.glob("*.png")):
        shutil.copy(png, SRC / "examples" / png.name)
        lines += [f"![{png.stem}]({png.name})", ""]
    return "\n".join(lines), wall


def main() -> None:
    try:
        from sphinx.cmd.build import build_main
    except ImportError:
        raise SystemExit("make docs needs the docs extra: pip install -e '.[docs]'") from None
    if SRC.exists():
        shutil.rmtree(SRC)
    shutil.copytree(ROOT / "docs", SRC / "docs",
                    ignore=shutil.ignore_patterns("conf.py", "build_docs.py", "__pycache__"))
    shutil.copy(ROOT / "README.md", SRC / "README.md")
    (SRC / "examples").mkdir(parents=True)
    gallery_md = (ROOT / "examples" / "README.md").read_text()
    # in the HTML a script's link goes to its executed page
    gallery_md = re.sub(r"\]\((\w+)\.py\)", r"](\1.md)", gallery_md)
    (SRC / "examples" / "README.md").write_text(gallery_md)
    for page in (SRC / "docs" / "guide").glob("*.md"):
        page.write_text(re.sub(r"\]\(((?:\.\./)+examples/\w+)\.py\)", r"](\1.md)",
                               page.read_text()))
    names = []
    for script in sorted((ROOT / "examples").glob("*.py")):
        out = BUILD / "gallery-output" / script.stem
        if out.exists():
            shutil.rmtree(out)
        text, wall = example_page(script, out)
        (SRC / "examples" / f"{script.stem}.md").write_text(text)
        names.append(f"examples/{script.stem}.md")
        print(f"ran examples/{script.name} ({wall:.1f} s)")
    (SRC / "index.md").write_text(INDEX.replace("GALLERY", "\n".join(names)))
    (SRC / "api.md").write_text(API)
    html = BUILD / "html"
    rc = build_main(["-b", "html", "-q", "-c", str(ROOT / "docs"), str(SRC), str(html)])
    if rc:
        raise SystemExit(rc)
    print(f"docs: {html / 'index.html'}")


if __name__ == "__main__":
    main()
