"""The blast on a substrate: the momentum-conserving shell (snowplow) of the paper, slowed
by linear drag or by Coulomb friction, in d dimensions (d = 2 disks on a plate, d = 3
spheres; any real d > 0, d = 1 included).

Units and conventions
---------------------
Any consistent units: ``t`` time, ``R`` length, ``rho`` mass per unit d-volume (in the
simulation ``rho = m n``, mass per particle times number density), ``P0`` the radial
momentum ``sum_i m_i v_i . r_i/|r_i|`` of the blast when the shell forms (mass x length /
time), ``gamma`` a rate (1/time), ``mu_g`` (the friction coefficient times g) an
acceleration (length/time^2). ``V_d`` is the volume of the unit ball
(:func:`theory.unit_ball_volume`: 2, pi, 4 pi/3). The origin of time is the impact,
``R(0) = 0``. Arguments are float64 arrays broadcast like numpy ufuncs (0-d results are
numpy scalars); out-of-domain input (NaN, a negative time or strength, ``P0 <= 0``,
``rho <= 0``, ``d <= 0``) raises :class:`~shockbase.errors.InputError` naming the
argument. ``gamma = 0`` and ``mu_g = 0`` are allowed and give the free shell
(``R_inf = R_* = t_* = inf``).

The shell
---------
The swept mass ``M(R) = rho V_d R^d`` moves with the front, ``P = M dR/dt``. Collisions
conserve momentum and sweeping in gas at rest adds none, so without a substrate
``P = P0`` (the paper's Eq. ``radialmomentum``) and

    R_free(t) = ((d+1) P0 t / (rho V_d))^(1/(d+1)).                          (free)

Linear drag, dv/dt = -gamma v on every moving particle
------------------------------------------------------
The force is linear in the velocity, so the shell's momentum obeys dP/dt = -gamma P
whatever the velocities in it: ``P = P0 e^(-gamma t)``. With
``d(rho V_d R^(d+1)/(d+1))/dt = P``,

    R(t)^(d+1) = R_free(t)^(d+1) (1 - e^(-gamma t))/(gamma t),
    R(t) = R_inf (1 - e^(-t/tau))^(1/(d+1)),                                 (drag)
    R_inf = ((d+1) P0 / (gamma rho V_d))^(1/(d+1)),   tau = 1/gamma.

``tau`` is both the e-folding time of P and the time at which the free law reaches
``R_inf``; ``R_inf ~ (P0/gamma)^(1/(d+1))``, ``tau`` does not depend on P0. Near the end
``R_inf - R = R_inf e^(-gamma t)/(d+1)`` and ``dR/dt = gamma (R_inf - R)``. Evaluated as
``R_free(t)^(d+1) * (-expm1(-gamma t))/(gamma t)``, exact for gamma t from 0 (the free law)
to inf.

Coulomb friction, deceleration mu_g along the velocity of each moving particle
------------------------------------------------------------------------------
If every swept particle moves outwards, dP/dt = -mu_g M(R). With dt = M dR/P:
``P dP/dR = -mu_g M^2 = -mu_g rho^2 V_d^2 R^(2d)``, so

    P(R)^2 = P0^2 - 2 mu_g rho^2 V_d^2 R^(2d+1)/(2d+1) = P0^2 (1 - (R/R_*)^(2d+1)),
    R_* = ((2d+1) P0^2 / (2 mu_g rho^2 V_d^2))^(1/(2d+1)).                   (arrest radius)

The time to reach R is ``t = int_0^R M/P dR'``; with ``u = (R'/R_*)^(2d+1)`` and
``a = (d+1)/(2d+1)`` this is an incomplete beta function,

    t(R) = t_* I_U(a, 1/2),   U = (R/R_*)^(2d+1),
    t_*  = rho V_d R_*^(d+1) B(a, 1/2) / ((2d+1) P0) = a B(a, 1/2) t_f,      (arrest time)

``I`` the regularized incomplete beta function, ``B`` the beta function and
``t_f = rho V_d R_*^(d+1)/((d+1) P0)`` the time at which the free law reaches ``R_*``
(``a B(a, 1/2)`` = 1.664701 for d = 2, 1.638363 for d = 3). The inverse is the growth
law used by the fits,

    R(t) = R_* g_d(t/t_*),   g_d(x) = [I^-1_x(a, 1/2)]^(1/(2d+1)) for x < 1, 1 for x >= 1.

Early ``g_d(x) = (a B x)^(1/(d+1)) (1 + O(x^(1/a)))`` is the free law; at the end the shell
stops like one particle, ``dR/dt = sqrt(2 mu_g (R_* - R))``, so
``R_* - R = (mu_g/2) (t_* - t)^2`` (quadratic in ``t_* - t``; it is t(R) that has the
square-root end, ``t_* - t ~ sqrt(R_* - R)``). Scaling:

    R_* ~ P0^(2/(2d+1)) mu_g^(-1/(2d+1)) rho^(-2/(2d+1)),
    t_* ~ P0^(1/(2d+1)) mu_g^(-(d+1)/(2d+1)) rho^(-1/(2d+1)),

i.e. ``R_* ~ P0^(2/5) mu_g^(-1/5)``, ``t_* ~ P0^(1/5) mu_g^(-3/5)`` in 2D and
``P0^(2/7) mu_g^(-1/7)``, ``P0^(1/7) mu_g^(-4/7)`` in 3D (:func:`arrest_exponents`).
Numerics: ``I^-1`` by ``scipy.special.betaincinv`` for ``x <= 1/2``; for ``x > 1/2`` the
complement ``1 - U = I^-1_(1-x)(1/2, a)`` with ``1 - x`` formed as ``(t_* - t)/t_*`` (or
``-expm1(ln x)``), so that R near R_* keeps full relative precision; for
``x < 1e-20`` the leading term (relative error < 1e-30), so nothing underflows.

Assumptions and where each fails
--------------------------------
* **All swept mass moves with the front** (thin shell). The shell has a finite width and a
  velocity profile, so ``P = c M dR/dt`` with ``c`` of order 1. If the profile keeps its
  shape, ``c`` is a constant: for drag it rescales ``P0`` (``R_inf`` by ``c^(-1/(d+1))``),
  for Coulomb friction it rescales ``mu_g`` to ``c mu_g``; the shapes (1 - e^-x)^(1/(d+1))
  and g_d are unchanged, which is why the fit forms have free ``R_inf, tau`` and
  ``R_*, t_*``. The shape changes as the shell slows (it stops being compact), which the
  forms do not describe.
* **Coulomb friction acts along the outward radial direction of every swept particle.**
  The drag law needs no such assumption (the force is linear). For Coulomb friction the
  force on the swept mass is ``mu_g sum m_i cos(theta_i)`` over the *moving* particles:
  random motion in the shell (cos < 1) and particles of the core that have already stopped
  make it smaller than ``mu_g M``, so the shell goes further and later than R_*, t_*
  (again a factor on mu_g while it is constant).
* **The core does not push** (the paper's snowplow; the interior is dilute and its
  pressure neglected). A hot core adds a positive force and makes ``P`` grow, as in the
  elastic (Sedov) blast. The substrate also slows the core, so this error shrinks as the
  blast slows rather than grows.
* **The elastic floor delta.** The engine makes collisions elastic below a normal approach
  speed delta. The snowplow needs inelastic collisions to keep the swept mass moving
  together; once the front speed falls to ~delta the shell heats, a pressure builds and
  radial momentum is no longer conserved by the collisions. Every arrested blast passes
  this point: with drag where ``R_inf - R ~ delta/gamma``, with Coulomb friction where
  ``R_* - R ~ delta^2/(2 mu_g)``; beyond it the theory is not valid (the real front
  travels further than the last ``delta/gamma`` or ``delta^2/(2 mu_g)``).
* **Static friction and the gas ahead at rest.** The gas ahead is taken at rest and
  swept in by impulsive collisions. Static friction cannot hold a hard particle against an
  impulse, so sweeping is not hindered; what fails near arrest is the relay of momentum:
  a particle struck at the front speed V travels ``V/gamma = R_inf - R`` (drag) or
  ``V^2/(2 mu_g) = R_* - R`` (Coulomb) before it stops, so once this is shorter than the
  spacing of the gas ahead (``n^(-1/d)``) the struck particles stop before they strike
  the next ones. The continuum shell is therefore wrong in the last few spacings of the
  radius, a relative error ~ ``n^(-1/d)/R_inf``. In the experiment the beads ahead are not
  at rest on the plate but flowing (gravity balancing friction for the mean flow ``u``):
  for blast velocities ``v << |u|`` Coulomb friction along ``u + v`` changes by
  ``-mu_g v_perp/|u|``, i.e. it acts on the blast as a linear drag of rate ``mu_g/|u|``
  across the flow and not at all along it; the Coulomb law above is the opposite limit
  ``v >> |u|``.
* **Radial momentum is conserved by the collisions** (the paper's assumption; vector
  momentum is, the sum of the radial components only for a thin shell moving radially),
  and the shell forms at ``t = 0`` with momentum ``P0``: the early phase, while the
  impulse spreads into a shell, is not described; a time offset matters only at times
  comparable to it.
"""
from __future__ import annotations

import numpy as np
from scipy import special

from shockbase.checks import (
    real,
    broadcast,
    check_dimension,
    check_nonnegative,
    check_not_nan,
    check_positive,
    as_float,
    scalar_or_array,
)
from shockbase.errors import InputError

from .scales import unit_ball_volume

__all__ = [
    "free_shell_radius",
    "drag_shell_radius", "drag_arrest_radius", "drag_arrest_time",
    "drag_growth", "drag_log_growth",
    "coulomb_shell_radius", "coulomb_shell_momentum", "coulomb_arrest_radius",
    "coulomb_arrest_time", "coulomb_growth", "coulomb_log_growth", "coulomb_growth_time",
    "arrest_exponents",
]

CONVENTIONS = """
    Units: any consistent set (``rho`` mass per unit d-volume, ``P0`` radial momentum,
    ``gamma`` 1/time, ``mu_g`` length/time^2); ``d`` any real ``d > 0``. Arguments are
    float64 arrays broadcast like numpy ufuncs; a 0-d result is a numpy scalar.
    NaN, a negative time or strength, ``P0 <= 0``, ``rho <= 0`` or ``d <= 0`` raise
    ``InputError`` naming the argument; inf is allowed where a limit exists
    (``t = inf`` gives the arrest radius).
"""

# below x = t/t_* = 1e-20 g_d is its leading term: U ~ x^(1/a) < 1e-33, the next term
# is a U/(a+1)/2 relative, far below rounding
_LOG_X_LEADING = np.log(1e-20)
# below gamma t = e^-30 ~ 1e-13, ln(1 - e^-x) = ln x - x/2 to x^2/24 < 1e-27
_LOG_X_SMALL_DRAG = -30.0
_LOG_X_HUGE = 700.0      # e^-x = 0 beyond; clipping keeps exp(log_x) finite


def _doc(f):
    f.__doc__ = (f.__doc__ or "").replace("{conventions}", CONVENTIONS.strip("\n"))
    return f


# ---- argument checks ---------------------------------------------------------------
def _strength(x, name):
    """gamma or mu_g: >= 0 (0 = no substrate) and finite."""
    return check_nonnegative(x, name, allow_inf=False)


def _shell(P0, rho, d):
    return check_positive(P0, "P0"), check_positive(rho, "rho"), check_dimension(d)


def _exponent_a(d):
    return (d + 1.0) / (2.0 * d + 1.0)


# ---- free shell ---------------------------------------------------------------------
@_doc
def free_shell_radius(t, P0, rho, d):
    """Radius of the free momentum-conserving shell,
    ``R = ((d+1) P0 t/(rho V_d))^(1/(d+1))`` (the paper's t^(1/(d+1)) law with its
    amplitude). ``t >= 0``.

    {conventions}
    """
    t = check_nonnegative(t, "t")
    P0, rho, d = _shell(P0, rho, d)
    t, P0, rho, d = broadcast(t, P0, rho, d, names="t, P0, rho, d")
    return scalar_or_array(((d + 1.0) * P0 * t / (rho * unit_ball_volume(d))) ** (1.0 / (d + 1.0)))


# ---- linear drag ----------------------------------------------------------------------
@_doc
def drag_arrest_time(gamma):
    """``tau = 1/gamma``: the e-folding time of the shell's momentum under linear drag, and
    the time at which the free law reaches ``R_inf`` (inf for ``gamma = 0``).

    {conventions}
    """
    g = _strength(gamma, "gamma")
    with np.errstate(divide="ignore"):
        return scalar_or_array(1.0 / g)


@_doc
def drag_arrest_radius(gamma, P0, rho, d):
    """``R_inf = ((d+1) P0/(gamma rho V_d))^(1/(d+1))``, the radius the shell tends to under
    linear drag of rate gamma (inf for ``gamma = 0``).

    {conventions}
    """
    g = _strength(gamma, "gamma")
    P0, rho, d = _shell(P0, rho, d)
    g, P0, rho, d = broadcast(g, P0, rho, d, names="gamma, P0, rho, d")
    with np.errstate(divide="ignore"):
        return scalar_or_array(((d + 1.0) * P0 / (g * rho * unit_ball_volume(d)))
                               ** (1.0 / (d + 1.0)))


def _one_minus_exp_over(z):
    """(1 - e^-z)/z for z >= 0, 1 at z = 0, z = inf gives 0."""
    out = np.ones_like(z)
    pos = z > 0
    zp = z[pos]
    with np.errstate(over="ignore"):
        out[pos] = -np.expm1(-zp) / zp
    return out


@_doc
def drag_shell_radius(t, gamma, P0, rho, d):
    """Radius of the shell under linear drag (dv/dt = -gamma v on every moving particle):
    ``R = R_inf (1 - e^(-gamma t))^(1/(d+1))``, evaluated as
    ``R_free(t) [(1 - e^(-gamma t))/(gamma t)]^(1/(d+1))`` so that any gamma t from 0 (the
    free law, :func:`free_shell_radius`) to inf (``R_inf``) keeps full precision.

    {conventions}
    """
    t = check_nonnegative(t, "t")
    g = _strength(gamma, "gamma")
    P0, rho, d = _shell(P0, rho, d)
    t, g, P0, rho, d = broadcast(t, g, P0, rho, d, names="t, gamma, P0, rho, d")
    t, g = np.array(t, dtype=float), np.array(g, dtype=float)
    k = (d + 1.0) * P0 / (rho * unit_ball_volume(d))
    with np.errstate(invalid="ignore"):
        z = g * t                          # inf * 0 (t = inf, gamma = 0) handled below
    z = np.where(np.isnan(z), 0.0, z)
    finite_t = np.isfinite(t)
    phi = _one_minus_exp_over(np.atleast_1d(z)).reshape(z.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(finite_t, k * t * phi, k / g)       # t = inf: R_inf^(d+1)
    return scalar_or_array(s ** (1.0 / (d + 1.0)))


@_doc
def drag_log_growth(log_x, d):
    """``ln g`` with ``g(x) = R/R_inf = (1 - e^-x)^(1/(d+1))`` as a function of
    ``ln x = ln(t/tau) = ln(gamma t)``: overflow-free for any real ``ln x`` (``-inf`` gives
    ``-inf``, ``+inf`` gives 0), full relative precision at both ends.

    {conventions}
    """
    lx = as_float(log_x, "log_x")
    check_not_nan(lx, "log_x")
    d = check_dimension(d)
    lx, d = broadcast(lx, d, names="log_x, d")
    lx = np.array(lx, dtype=float)
    small = lx < _LOG_X_SMALL_DRAG
    l1 = np.empty(lx.shape)
    # ln(1 - e^-x): ln x - x/2 for tiny x, log(-expm1(-x)) below ln 2, log1p(-e^-x) above;
    # underflow of the tiny x (or e^-x) to 0 is the correct limit
    with np.errstate(under="ignore"):
        x = np.array(np.exp(np.clip(lx, _LOG_X_SMALL_DRAG, _LOG_X_HUGE)))
        mid = ~small & (x < np.log(2.0))
        big = ~small & ~mid
        l1[small] = lx[small] - 0.5 * np.exp(lx[small])
        l1[mid] = np.log(-np.expm1(-x[mid]))
        l1[big] = np.log1p(-np.exp(-x[big]))
    return scalar_or_array(l1 / (d + 1.0))


@_doc
def drag_growth(x, d):
    """``g(x) = R/R_inf = (1 - e^-x)^(1/(d+1))`` at ``x = t/tau = gamma t >= 0``.

    {conventions}
    """
    x = check_nonnegative(x, "x")
    with np.errstate(divide="ignore"):
        return scalar_or_array(np.exp(drag_log_growth(np.log(x), d)))


# ---- Coulomb friction -----------------------------------------------------------------
@_doc
def coulomb_arrest_radius(mu_g, P0, rho, d):
    """``R_* = ((2d+1) P0^2/(2 mu_g rho^2 V_d^2))^(1/(2d+1))``: where the shell stops under
    Coulomb friction of deceleration mu_g (inf for ``mu_g = 0``).

    {conventions}
    """
    mg = _strength(mu_g, "mu_g")
    P0, rho, d = _shell(P0, rho, d)
    mg, P0, rho, d = broadcast(mg, P0, rho, d, names="mu_g, P0, rho, d")
    m = rho * unit_ball_volume(d)
    with np.errstate(divide="ignore"):
        return scalar_or_array(((2.0 * d + 1.0) * P0 * P0 / (2.0 * mg * m * m))
                               ** (1.0 / (2.0 * d + 1.0)))


def _coulomb_scales(mg, P0, rho, d):
    """(R_*, t_*) on broadcast arrays (inf, inf at mu_g = 0)."""
    m = rho * unit_ball_volume(d)
    a = _exponent_a(d)
    with np.errstate(divide="ignore"):
        r_star = ((2.0 * d + 1.0) * P0 * P0 / (2.0 * mg * m * m)) ** (1.0 / (2.0 * d + 1.0))
        t_star = m * r_star ** (d + 1.0) * np.exp(special.betaln(a, 0.5)) / ((2.0 * d + 1.0) * P0)
    return r_star, t_star


@_doc
def coulomb_arrest_time(mu_g, P0, rho, d):
    """``t_* = rho V_d R_*^(d+1) B(a, 1/2)/((2d+1) P0)``, ``a = (d+1)/(2d+1)``: when the
    shell stops under Coulomb friction (inf for ``mu_g = 0``).

    {conventions}
    """
    mg = _strength(mu_g, "mu_g")
    P0, rho, d = _shell(P0, rho, d)
    mg, P0, rho, d = broadcast(mg, P0, rho, d, names="mu_g, P0, rho, d")
    return scalar_or_array(_coulomb_scales(mg, P0, rho, d)[1])


@_doc
def coulomb_shell_momentum(R, mu_g, P0, rho, d):
    """The shell's momentum at radius R under Coulomb friction,
    ``P = P0 sqrt(1 - (R/R_*)^(2d+1))``, for ``0 <= R <= R_*``.

    {conventions}
    """
    R = check_nonnegative(R, "R", allow_inf=False)
    mg = _strength(mu_g, "mu_g")
    P0, rho, d = _shell(P0, rho, d)
    R, mg, P0, rho, d = broadcast(R, mg, P0, rho, d, names="R, mu_g, P0, rho, d")
    r_star = _coulomb_scales(mg, P0, rho, d)[0]
    y = R / r_star
    if np.any(y > 1.0):
        i = np.flatnonzero(np.ravel(y > 1.0))[0]
        raise InputError(f"R must not exceed the arrest radius R_* = "
                         f"{np.ravel(r_star)[i]:.6g}, got {np.ravel(R)[i]:.6g}")
    # 1 - y^k = -expm1(k ln y): precise near R_*
    with np.errstate(divide="ignore"):
        om = -np.expm1((2.0 * d + 1.0) * np.log(y))
    return scalar_or_array(P0 * np.sqrt(om))


def _coulomb_log_g(lx, omx, d):
    """ln g_d from ln x and 1 - x (both given, so that each end keeps its precision);
    broadcast float arrays."""
    lx, omx, d = (np.array(v, dtype=float) for v in np.broadcast_arrays(lx, omx, d))
    a = _exponent_a(d)
    k = 2.0 * d + 1.0
    out = np.zeros(lx.shape)
    running = omx > 0.0
    lead = running & (lx < _LOG_X_LEADING)
    lo = running & ~lead & (omx >= 0.5)
    hi = running & ~lead & (omx < 0.5)
    if lead.any():
        # I_U(a, 1/2) = U^a/(a B) (1 + O(U)): ln U = (ln(a B) + ln x)/a
        out[lead] = (np.log(a[lead]) + special.betaln(a[lead], 0.5) + lx[lead]) / (d[lead] + 1.0)
    if lo.any():
        out[lo] = np.log(special.betaincinv(a[lo], 0.5, np.exp(lx[lo]))) / k[lo]
    if hi.any():
        w = special.betaincinv(0.5, a[hi], omx[hi])    # w = 1 - U
        out[hi] = np.log1p(-w) / k[hi]
    return out


@_doc
def coulomb_log_growth(log_x, d):
    """``ln g_d`` as a function of ``ln x = ln(t/t_*)``, with ``R = R_* g_d(t/t_*)`` the
    shell under Coulomb friction (module docstring): ``g_d(x) = [I^-1_x(a, 1/2)]^(1/(2d+1))``,
    ``a = (d+1)/(2d+1)``, for ``x < 1`` and 1 (``ln g = 0``) for ``x >= 1``. Any real
    ``ln x``, no overflow; ``-inf`` gives ``-inf``.

    {conventions}
    """
    lx = as_float(log_x, "log_x")
    check_not_nan(lx, "log_x")
    d = check_dimension(d)
    lx, d = broadcast(lx, d, names="log_x, d")
    omx = -np.expm1(np.minimum(lx, 0.0))
    with np.errstate(invalid="ignore"):
        out = _coulomb_log_g(lx, omx, d)
    out[np.isneginf(lx)] = -np.inf
    return scalar_or_array(out)


@_doc
def coulomb_growth(x, d):
    """``g_d(x) = R/R_*`` at ``x = t/t_* >= 0`` (1 for ``x >= 1``); see
    :func:`coulomb_log_growth`.

    {conventions}
    """
    x = check_nonnegative(x, "x")
    d = check_dimension(d)
    x, d = broadcast(x, d, names="x, d")
    with np.errstate(divide="ignore"):
        lx = np.log(x)
    out = np.exp(_coulomb_log_g(lx, 1.0 - x, d))   # 1 - x exact for x in [1/2, 1]
    return scalar_or_array(np.where(x == 0, 0.0, out))


@_doc
def coulomb_growth_time(y, d):
    """The inverse of :func:`coulomb_growth`: ``t/t_* = I_U(a, 1/2)``, ``U = y^(2d+1)``, at
    ``y = R/R_*`` in [0, 1]; near ``y = 1`` from the complement
    ``1 - I_(1-U)(1/2, a)``, ``1 - U = -expm1((2d+1) ln y)``.

    {conventions}
    """
    y = check_nonnegative(y, "y", allow_inf=False)
    if np.any(y > 1.0):
        raise InputError(f"y = R/R_* must lie in [0, 1], got {y[y > 1.0].flat[0]}")
    d = check_dimension(d)
    y, d = broadcast(y, d, names="y, d")
    a = _exponent_a(d)
    k = 2.0 * d + 1.0
    with np.errstate(divide="ignore"):
        lu = k * np.log(y)
    u = np.exp(lu)
    w = -np.expm1(lu)
    near = u > 0.5
    out = np.where(near, special.betaincc(0.5, a, np.where(near, w, 0.5)),
                   special.betainc(a, 0.5, np.where(near, 0.5, u)))
    return scalar_or_array(out)


@_doc
def coulomb_shell_radius(t, mu_g, P0, rho, d):
    """Radius of the shell under Coulomb friction (deceleration mu_g along the velocity of
    every moving particle): ``R = R_* g_d(t/t_*)`` (:func:`coulomb_arrest_radius`,
    :func:`coulomb_arrest_time`, :func:`coulomb_growth`); ``R_*`` for ``t >= t_*``, the
    free law for ``mu_g = 0``. ``1 - t/t_*`` is formed as ``(t_* - t)/t_*``, so R just
    below t_* keeps full precision.

    {conventions}
    """
    t = check_nonnegative(t, "t")
    mg = _strength(mu_g, "mu_g")
    P0, rho, d = _shell(P0, rho, d)
    t, mg, P0, rho, d = broadcast(t, mg, P0, rho, d, names="t, mu_g, P0, rho, d")
    r_star, t_star = _coulomb_scales(mg, P0, rho, d)
    free = mg == 0.0
    ts = np.where(free, 1.0, t_star)
    with np.errstate(divide="ignore", invalid="ignore"):
        lx = np.log(t) - np.log(ts)
        omx = np.where(np.isinf(t), -1.0, (ts - t) / ts)
        lg = _coulomb_log_g(lx, omx, d)
        out = r_star * np.exp(lg)
    if free.any():
        m = rho * unit_ball_volume(d)
        r_free = ((d + 1.0) * P0 * t / m) ** (1.0 / (d + 1.0))
        out = np.where(free, r_free, out)
    return scalar_or_array(np.asarray(out, dtype=float))


# ---- scaling ---------------------------------------------------------------------------
def arrest_exponents(law, d) -> dict:
    """Exponents of the arrest radius and time in the blast's momentum and the substrate's
    strength, ``R ~ P0^R_P0 s^R_s``, ``t ~ P0^t_P0 s^t_s`` (``s`` = gamma or mu_g), as a
    dict with keys ``R_P0, R_s, t_P0, t_s``. ``law``: ``"drag"`` (``R_inf``, ``tau``) or
    ``"coulomb"`` (``R_*``, ``t_*``); ``d`` a real scalar > 0. Dimensionless."""
    d = real(d, "d", lo=0.0, lo_open=True)
    if law == "drag":
        return {"R_P0": 1.0 / (d + 1.0), "R_s": -1.0 / (d + 1.0), "t_P0": 0.0, "t_s": -1.0}
    if law == "coulomb":
        k = 2.0 * d + 1.0
        return {"R_P0": 2.0 / k, "R_s": -1.0 / k, "t_P0": 1.0 / k, "t_s": -(d + 1.0) / k}
    raise InputError(f"law must be 'drag' or 'coulomb', got {law!r}")
