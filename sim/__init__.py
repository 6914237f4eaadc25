"""Event-driven simulation of inelastic hard rods (1D), disks (2D) and spheres (3D).

Lengths are in particle diameters, masses in particle masses. The engine works in the
time unit of the velocities it is given; scenes report time in units of the initial mean
collision time t_c = 1 / (v0 n^(1/d)) (n the number density).
"""
from .engine import Engine, EffectSettings, InelasticCollapseError
from .evolve import EvolveResult, evolve

__all__ = ["Engine", "EffectSettings", "InelasticCollapseError", "EvolveResult", "evolve"]
