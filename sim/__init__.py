"""Event-driven simulation of inelastic hard rods (1D), disks (2D) and spheres (3D).

Lengths are in particle diameters, masses in particle masses. The engine works in the
time unit of the velocities it is given; scenes report time in units of the initial mean
collision time t_c = 1 / (v0 n^(1/d)) (n the number density).

Layers: the engine core (:mod:`sim.core`: kernel template, build, state, engine, exact
1D sticky mode) below the scenario layer (:mod:`sim.scene`, :mod:`sim.effects`,
:mod:`sim.initial`, :mod:`sim.observables`, :mod:`sim.schedule`, :mod:`sim.runner`,
:mod:`sim.ensemble`, :mod:`sim.results`, :mod:`sim.sweep`). See docs/architecture.md.
"""
from . import effects  # noqa: F401  (registers the effects with the core)
from .core import (Engine, EventLimitError, EvolveResult, InelasticCollapseError,
                   RunStoppedError, StateView, evolve)
from .ensemble import make_executor, run_ensemble
from .initial import build_system, random_packing
from .results import (EnsembleResult, RunResult, load_ensemble, load_result,
                      read_result, write_result)
from .runner import run_scene
from .scene import Scene

__all__ = ["Engine", "RunStoppedError", "InelasticCollapseError", "EventLimitError", "StateView", "EvolveResult", "evolve",
           "Scene", "build_system", "random_packing", "run_scene", "run_ensemble",
           "make_executor", "RunResult", "EnsembleResult", "write_result", "read_result",
           "load_ensemble", "load_result"]
