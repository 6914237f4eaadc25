"""Fits of BCK's logarithmic growth against power laws for the shock radius R(t).

Public API
----------
compare_models(t, R, sigma=None, models=("bck", "power13", "power"), window=None, d=2)
    fit several laws to one curve and window; returns a Comparison (sequence of ModelFit)
    with its verdict (Verdict: a model, or "no model fits this window") and BCK against
    t^{1/3} on the best proposed window (HeadToHead); goodness of fit in fitting.gof.
fit_model(model, t, R, sigma=None, window=None, d=2)
    one law, one window.
MODELS, make_model(name, d=2), model_names()
    the registry of lmfit Models (bck, power13, power12, momentum, energy, power,
    crossover, crossover_free, ambient, drag_arrest, coulomb_arrest).
local_slope, propose_windows, bootstrap, collapse_curves
load_curve, load_curves (the curve format: shockbase.curves), bundled_datasets,
compare_bundled(out_dir, quiet=False)
Plots live in fitting.plotting: ``import fitting`` is enough, ``fitting.plotting`` is
imported on first use (its matplotlib imports sit inside its functions).
"""
from .models import (MODELS, AmbientScalingModel, BCKModel, CoulombArrestModel,
                     CrossoverModel, DragArrestModel, ModelSpec, PowerLawModel,
                     ambient_scaling, bck, coulomb_arrest, crossover, drag_arrest,
                     log_ambient_scaling, log_bck, log_coulomb_arrest, log_crossover,
                     log_drag_arrest, log_power_law, make_model, model_names, power_law)
from .compare import (Comparison, FitError, FitWarning, HeadToHead, ModelFit, Verdict,
                      compare_models, fit_model)
from .gof import GoodnessOfFit, RunsTest, runs_test
from .slope import LocalSlope, Window, local_slope, log_noise, propose_windows
from shockbase.curves import Curve, load_curve, load_curves, read_metadata, write_curve
from .bundled import bundled_datasets, compare_bundled, data_dir
from .collapse import (Collapse, best_collapse_exponent, collapse_curves, collapse_spread,
                       crossover_exponent, crossover_time)
from .errors import BootstrapResult, bootstrap
from .exponents import DecayTest, EnsembleSlopes, decay_test, ensemble_local_exponents

__all__ = [
    "MODELS", "ModelSpec", "make_model", "model_names",
    "BCKModel", "PowerLawModel", "CrossoverModel", "AmbientScalingModel",
    "DragArrestModel", "CoulombArrestModel",
    "drag_arrest", "log_drag_arrest", "coulomb_arrest", "log_coulomb_arrest",
    "bck", "log_bck", "power_law", "log_power_law", "crossover", "log_crossover",
    "ambient_scaling", "log_ambient_scaling",
    "compare_models", "fit_model", "Comparison", "ModelFit", "FitError", "FitWarning",
    "Verdict", "HeadToHead", "GoodnessOfFit", "RunsTest", "runs_test",
    "local_slope", "LocalSlope", "log_noise", "propose_windows", "Window",
    "load_curve", "load_curves", "Curve", "read_metadata", "write_curve",
    "bundled_datasets", "compare_bundled", "data_dir",
    "collapse_curves", "Collapse", "crossover_time", "crossover_exponent",
    "collapse_spread", "best_collapse_exponent", "bootstrap", "BootstrapResult",
    "ensemble_local_exponents", "EnsembleSlopes", "decay_test", "DecayTest",
]


def __getattr__(name):
    # fitting.plotting on first use (PEP 562): scripts that never plot never import it
    if name == "plotting":
        import importlib

        return importlib.import_module(".plotting", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
