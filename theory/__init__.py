"""BCK theory of shock propagation in granular gases (Pathak, Jabeen, Ray, Rajesh).

Conventions used by every public function
-----------------------------------------
* ``y = R/R0`` dimensionless radius, ``tau = t/t0`` dimensionless time, with ``t0`` and
  ``R0`` as defined under Eq. (6) (:func:`bck_scales`);
* ``d`` the dimension, any real ``d > 0``;
* arguments are float64 arrays broadcast like numpy ufuncs; 0-d results are numpy scalars;
* out-of-domain input raises ``ValueError`` naming the argument
  (``"d must be positive, got -1.0"``); limits (0, inf) are returned, never NaN.

Modules: :mod:`theory.bck` (F_d and its inverse), :mod:`theory.asymptotics`
(Eqs. (7) / (8)), :mod:`theory.series` (their sympy
derivation), :mod:`theory.scales` (t0, R0, E), :mod:`theory.sticky` (exact 1D r = 0),
:mod:`theory.scaling` (power laws in d), :mod:`theory.rough` (the cooling of rough
particles, T_rot / T_tr), :mod:`theory.sedov` (the elastic blast as
hydrodynamics: Sedov with the hard-disk / hard-sphere equation of state; scalar
arguments, ``InputError``), :mod:`theory.substrate` (the
shell slowed by linear drag or Coulomb friction: arrest radius, time and growth laws;
``InputError``), :mod:`theory.cli` (``shock theory ...``).
"""
from .asymptotics import (
    LARGE_TIME_MAX_ORDER,
    PAPER_LARGE_TIME_ORDER,
    bck_radius_large_time,
    bck_radius_short_time,
    large_time_term_exponents,
    short_time_coefficients,
)
from .bck import (
    bck_log_time,
    bck_radius,
    bck_radius_from_log_tau,
    bck_time,
    bck_time_scaled,
)
from .rough import rough_eta, rough_temperature_ratio
from .scales import BCKScales, bck_energy, bck_scales, elastic_radius, unit_ball_volume
from .scaling import (
    ambient_crossover_time,
    ambient_scaling_variables,
    crossover_time_exponent,
    radial_momentum_exponent,
    radial_momentum_invariant,
    radial_momentum_radius,
    rim_speed_exponent,
    sedov_exponent,
    sedov_radius,
)
from .sedov import BlastProfile, blast_prefactor, blast_profile, max_packing_fraction
from .substrate import (
    arrest_exponents,
    coulomb_arrest_radius,
    coulomb_arrest_time,
    coulomb_growth,
    coulomb_growth_time,
    coulomb_log_growth,
    coulomb_shell_momentum,
    coulomb_shell_radius,
    drag_arrest_radius,
    drag_arrest_time,
    drag_growth,
    drag_log_growth,
    drag_shell_radius,
    free_shell_radius,
)
from .sticky import (
    sticky_1d_collision_time,
    sticky_1d_collisions,
    sticky_1d_collisions_continuous,
    sticky_1d_energy,
    sticky_1d_energy_continuum,
    sticky_1d_radius,
    sticky_1d_radius_continuum,
    sticky_1d_velocity,
)

__all__ = [
    "rough_eta", "rough_temperature_ratio",
    "bck_time", "bck_log_time", "bck_time_scaled", "bck_radius", "bck_radius_from_log_tau",
    "bck_radius_large_time", "bck_radius_short_time", "short_time_coefficients",
    "large_time_term_exponents", "LARGE_TIME_MAX_ORDER", "PAPER_LARGE_TIME_ORDER",
    "BCKScales", "bck_scales", "bck_energy", "elastic_radius", "unit_ball_volume",
    "sticky_1d_collision_time", "sticky_1d_collisions", "sticky_1d_collisions_continuous",
    "sticky_1d_radius", "sticky_1d_velocity", "sticky_1d_energy",
    "sticky_1d_radius_continuum", "sticky_1d_energy_continuum",
    "radial_momentum_exponent", "sedov_exponent", "rim_speed_exponent",
    "crossover_time_exponent", "radial_momentum_radius", "sedov_radius",
    "radial_momentum_invariant", "ambient_crossover_time", "ambient_scaling_variables",
    "BlastProfile", "blast_prefactor", "blast_profile", "max_packing_fraction",
    "free_shell_radius", "drag_shell_radius", "drag_arrest_radius", "drag_arrest_time",
    "drag_growth", "drag_log_growth", "coulomb_shell_radius", "coulomb_shell_momentum",
    "coulomb_arrest_radius", "coulomb_arrest_time", "coulomb_growth", "coulomb_log_growth",
    "coulomb_growth_time", "arrest_exponents",
]
