"""The bundled datasets and the comparison run on all of them.

Every ``*.csv`` of the bundled data (``data/`` in the repository, installed as package
``shockdata``; ``SHOCK_DATA_DIR`` replaces it) with a ``.json`` sidecar is a dataset
(``scenes/`` holds simulator scenes and is skipped). Curves from the simulator go in
``data/`` with their sidecar (naming the scene that made them) and are picked up here
without code changes.
"""
from __future__ import annotations

import sys
from pathlib import Path

from shockbase.curves import load_curves
from shockbase.resources import bundled_curve_paths, data_root

from shockbase.errors import InputError

from .compare import compare_models, unique_stem

__all__ = ["data_dir", "bundled_datasets", "compare_bundled", "DEFAULT_MODELS"]

DEFAULT_MODELS = ("bck", "power13", "power", "crossover")


def data_dir() -> Path:
    """The folder of the bundled data."""
    return data_root()


def bundled_datasets(root=None) -> list[Path]:
    """Paths of the bundled CSV curves (those with a JSON sidecar), sorted."""
    return bundled_curve_paths(root)


def compare_bundled(out_dir="results/fit", quiet=False, models=DEFAULT_MODELS, d=None,
                    window=None, figure=True, root=None, stream=None,
                    force=False, slope_width=None) -> list[dict]:
    """Run :func:`compare_models` on every bundled dataset, write CSV/JSON/figures into
    ``out_dir`` and return one summary dict per curve (label, best model, AIC, ...).

    ``d`` defaults to the dataset's metadata ``d`` (else 2).  Datasets whose metadata carry
    ``lam`` may use the ``ambient`` model. Every curve is fitted before any file is
    written; existing outputs holding another fit are replaced only with ``force``
    (:meth:`Comparison.check_target`).
    """
    stream = stream or sys.stdout
    out_dir = Path(out_dir)
    summaries = []
    paths_in = bundled_datasets(root)
    if not paths_in:
        raise InputError(f"no bundled datasets (CSV with a JSON sidecar) in "
                         f"{root if root is not None else data_root()}")
    used = set()
    done = []
    for path in paths_in:
        for curve in load_curves(path):
            meta = dict(curve.meta)
            dd = d if d is not None else meta.get("d", 2)
            label = curve.label
            comp = compare_models(curve.t, curve.R, curve.sigma, models=models,
                                  window=window, d=dd, lam=meta.get("lam"), label=label,
                                  meta=meta, slope_width=slope_width)
            stem = unique_stem(label, used)
            comp.check_target(out_dir, stem, force=force)
            done.append((path, curve, comp, stem))
    for path, curve, comp, stem in done:
        paths = comp.write(out_dir, stem=stem, figure=figure)
        summ = comp.summary()
        summ.update(source=str(path), synthetic=curve.synthetic,
                    outputs={k: str(v) for k, v in paths.items()})
        summaries.append(summ)
        if not quiet:
            print(comp.table(), file=stream)
            print(f"  wrote {', '.join(str(v) for v in paths.values())}\n", file=stream)
    return summaries
