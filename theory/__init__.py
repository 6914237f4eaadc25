"""BCK theory of shock propagation in granular gases (Pathak, Jabeen, Ray, Rajesh).

Conventions used by every public function
-----------------------------------------
* ``y = R/R0`` dimensionless radius, ``tau = t/t0`` dimensionless time, with ``t0`` and
  ``R0`` as defined under Eq. ``radius_soln`` (:func:`bck_scales`);
* ``d`` the dimension, any real ``d > 0``;
* arguments are float64 arrays broadcast like numpy ufuncs; 0-d results are numpy scalars;
* out-of-domain input raises ``ValueError`` naming the argument
  (``"d must be positive, got -1.0"``); limits (0, inf) are returned, never NaN.
"""
from .bck import (
    bck_log_time,
    bck_radius,
    bck_radius_from_log_tau,
    bck_time,
    bck_time_scaled,
)

__all__ = [
    "bck_time",
    "bck_log_time",
    "bck_time_scaled",
    "bck_radius",
    "bck_radius_from_log_tau",
]
