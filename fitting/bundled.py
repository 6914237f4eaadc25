"""The datasets shipped in ``data/`` and the comparison run on all of them.

Every ``*.csv`` under ``data/`` with a ``.json`` sidecar is a bundled dataset (``data/scenes``
holds simulator scenes, not curves, and is skipped).  Curves from the simulator go in
``data/`` with their sidecar (naming the scene that made them) and are picked up here
without code changes.  The folder is found next to the package (editable install) or
through the environment variable ``SHOCK_DATA_DIR``.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from .compare import compare_models
from .io import load_curves

__all__ = ["data_dir", "bundled_datasets", "compare_bundled", "DEFAULT_MODELS"]

DEFAULT_MODELS = ("bck", "power13", "power", "crossover")


def data_dir() -> Path:
    env = os.environ.get("SHOCK_DATA_DIR")
    return Path(env) if env else Path(__file__).resolve().parents[1] / "data"


def bundled_datasets(root=None) -> list[Path]:
    """Paths of the bundled CSV curves (those with a JSON sidecar), sorted."""
    root = Path(root) if root is not None else data_dir()
    out = []
    for p in sorted(root.rglob("*.csv")):
        rel = p.relative_to(root).parts
        if rel and rel[0] == "scenes":
            continue
        if p.with_suffix(".json").exists():
            out.append(p)
    return out


def compare_bundled(out_dir="results/fit", quiet=False, models=DEFAULT_MODELS, d=None,
                    window=None, figure=True, root=None, stream=None) -> list[dict]:
    """Run :func:`compare_models` on every bundled dataset, write CSV/JSON/figures into
    ``out_dir`` and return one summary dict per curve (label, best model, AIC, ...).

    ``d`` defaults to the dataset's metadata ``d`` (else 2).  Datasets whose metadata carry
    ``lam`` may use the ``ambient`` model.
    """
    stream = stream or sys.stdout
    out_dir = Path(out_dir)
    summaries = []
    for path in bundled_datasets(root):
        for curve in load_curves(path):
            meta = dict(curve.meta)
            dd = d if d is not None else meta.get("d", 2)
            label = curve.name if len(curve.name) > 0 else path.stem
            if curve.synthetic and "synthetic" not in label.lower():
                label = "SYNTHETIC " + label
            comp = compare_models(curve.t, curve.R, curve.sigma, models=models,
                                  window=window, d=dd, lam=meta.get("lam"), label=label,
                                  meta=meta)
            paths = comp.write(out_dir, figure=figure)
            summ = comp.summary()
            summ.update(source=str(path), synthetic=curve.synthetic,
                        outputs={k: str(v) for k, v in paths.items()})
            summaries.append(summ)
            if not quiet:
                print(comp.table(), file=stream)
                print(f"  wrote {', '.join(str(v) for v in paths.values())}\n", file=stream)
    return summaries
