"""Growth laws for the radius R(t) of the empty disk, as plain NumPy functions and lmfit Models.

Every law exists twice, as a plain function of ``t`` returning R and as its logarithm
``log_<name>`` returning ln R.  The logarithmic form is the one that is fitted by default
(the data span decades, and the errors of a radius measured on a log-log plot are closer to
relative than to absolute) and it is evaluated without forming R itself, so a model can be
evaluated far outside the data (t = 1e300, R0 * y with y ~ 700) without overflow.

The Models are thin: a plain function chosen when the Model is built (``d`` and the fitting
space are settled then, not tested on every call), parameter hints carrying what is known
(positivity, the range of an exponent) and a ``guess(data, t)`` that returns starting values
good enough for a dataset spanning twelve decades.

Registry
--------
``MODELS`` maps a short name to a :class:`ModelSpec`; ``make_model(name, d=2)`` builds the
lmfit Model.  ``compare_models`` and the CLI take these names.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from lmfit import Model, Parameters

from shockbase.errors import InputError

__all__ = [
    "bck", "log_bck", "power_law", "log_power_law", "crossover", "log_crossover",
    "ambient_scaling", "log_ambient_scaling", "drag_arrest", "log_drag_arrest",
    "coulomb_arrest", "log_coulomb_arrest",
    "BCKModel", "PowerLawModel", "CrossoverModel", "AmbientScalingModel",
    "DragArrestModel", "CoulombArrestModel",
    "ModelSpec", "MODELS", "make_model", "model_names",
]

_SHARED_DOC = """
    Fitting space: with ``space="log"`` (default) the Model's function returns ln R and is
    fitted to ln R with weights R/sigma_R; with ``space="linear"`` it returns R and is fitted
    to R with weights 1/sigma_R.  ``Model.eval_R(params, t=...)`` always returns R.
"""


def _shared_doc(cls):
    cls.__doc__ = (cls.__doc__ or "") + _SHARED_DOC
    return cls


# --------------------------------------------------------------------------- theory link
def _log_y_bck(log_tau, d):
    """ln y with y = R/R0 solving exp(log_tau) = int_0^y x^{d/2} e^x dx (theory's inversion)."""
    import theory  # looked up at call time: theory/ is developed alongside this package

    log_tau = np.asarray(log_tau, dtype=float)
    y = np.asarray(theory.bck_radius_from_log_tau(log_tau, d), dtype=float)
    with np.errstate(divide="ignore"):
        ly = np.log(y)
    # deep in the early regime y underflows; there y = [(d+2) tau / 2]^{2/(d+2)} exactly
    # to relative O(tau^{2/(d+2)}), so ln y is taken from that instead of -inf
    early = log_tau < -600.0
    if np.any(early):
        ly = np.where(early, 2.0 / (d + 2.0) * (np.log((d + 2.0) / 2.0) + log_tau), ly)
    return ly


# --------------------------------------------------------------------------- plain functions
def log_bck(t, R0, t0, d=2):
    """ln R for BCK: ln R = ln R0 + ln y(ln t - ln t0; d), t/t0 = int_0^{R/R0} x^{d/2} e^x dx."""
    t = np.asarray(t, dtype=float)
    return np.log(R0) + _log_y_bck(np.log(t) - np.log(t0), d)


def bck(t, R0, t0, d=2):
    """BCK radius R(t) = R0 * y(t/t0; d), y solving t/t0 = int_0^y x^{d/2} e^x dx.

    Early times R ~ R0 [(d+2) t / (2 t0)]^{2/(d+2)}; late times R ~ R0 ln(t/t0).
    """
    return np.exp(log_bck(t, R0, t0, d))


def log_power_law(t, A, alpha):
    """ln R = ln A + alpha ln t."""
    return np.log(A) + alpha * np.log(np.asarray(t, dtype=float))


def power_law(t, A, alpha):
    """R(t) = A t^alpha."""
    return np.exp(log_power_law(t, A, alpha))


def log_crossover(t, A, alpha1, alpha2, tc, s=2.0):
    """ln R = ln A + alpha1 ln t + (alpha2 - alpha1)/s * ln(1 + (t/tc)^s), overflow-free."""
    lt = np.log(np.asarray(t, dtype=float))
    return (np.log(A) + alpha1 * lt
            + (alpha2 - alpha1) / s * np.logaddexp(0.0, s * (lt - np.log(tc))))


def crossover(t, A, alpha1, alpha2, tc, s=2.0):
    """Smooth crossover between two power laws:

    R(t) = A t^alpha1 [1 + (t/tc)^s]^{(alpha2 - alpha1)/s},

    so R ~ A t^alpha1 for t << tc and R ~ A tc^{alpha1-alpha2} t^alpha2 for t >> tc;
    s > 0 sets the sharpness of the crossover (larger is sharper).
    """
    return np.exp(log_crossover(t, A, alpha1, alpha2, tc, s))


def log_ambient_scaling(t, lam, A, xc, beta, s=2.0, alpha=1.0 / 3.0):
    """ln R for the ambient-temperature scaling form (see :func:`ambient_scaling`)."""
    t = np.asarray(t, dtype=float)
    lx = np.log(t) + 1.5 * np.log(np.asarray(lam, dtype=float))
    return (np.log(A) + alpha * np.log(t)
            + (beta - alpha) / s * np.logaddexp(0.0, s * (lx - np.log(xc))))


def ambient_scaling(t, lam, A, xc, beta, s=2.0, alpha=1.0 / 3.0):
    """Ambient-temperature scaling form R(t) = t^{1/3} f(t Lambda^{3/2}) (paper's Eq. lambdascaling)

    with the scaling function f(x) = A [1 + (x/xc)^s]^{(beta - 1/3)/s}: f -> A for x << xc
    and f ~ x^{beta - 1/3} for x >> xc.  ``lam`` (Lambda = sqrt(<v^2>)/v0) is an independent
    variable, one value per point, so curves with different Lambda are fitted together.
    """
    return np.exp(log_ambient_scaling(t, lam, A, xc, beta, s, alpha))


def log_drag_arrest(t, R_inf, tau, d=2):
    """ln R for the shell arrested by linear drag (see :func:`drag_arrest`), overflow-free:
    through theory's ``drag_log_growth`` of ln(t/tau)."""
    import theory  # looked up at call time, as for BCK

    lt = np.log(np.asarray(t, dtype=float))
    return np.log(R_inf) + theory.drag_log_growth(lt - np.log(tau), d)


def drag_arrest(t, R_inf, tau, d=2):
    """The momentum-conserving shell under linear drag (dv/dt = -v/tau on every moving
    particle): R(t) = R_inf (1 - e^{-t/tau})^{1/(d+1)} (theory.substrate).

    Early times R ~ R_inf (t/tau)^{1/(d+1)} (the free t^{1/(d+1)} law); late times R -> R_inf.
    """
    return np.exp(log_drag_arrest(t, R_inf, tau, d))


def log_coulomb_arrest(t, R_star, t_star, d=2):
    """ln R for the shell arrested by Coulomb friction (see :func:`coulomb_arrest`),
    overflow-free: through theory's ``coulomb_log_growth`` of ln(t/t_star)."""
    import theory

    lt = np.log(np.asarray(t, dtype=float))
    return np.log(R_star) + theory.coulomb_log_growth(lt - np.log(t_star), d)


def coulomb_arrest(t, R_star, t_star, d=2):
    """The momentum-conserving shell under Coulomb friction (constant deceleration along
    the velocity of every moving particle), which stops at t_star: R(t) = R_star
    g_d(t/t_star), with t/t_star = I_{(R/R_star)^{2d+1}}((d+1)/(2d+1), 1/2) (regularized
    incomplete beta function) before t_star and R = R_star after (theory.substrate).

    Early times R ~ R_star (a B(a, 1/2) t/t_star)^{1/(d+1)}, a = (d+1)/(2d+1) (the free
    law); R_star - R ~ (t_star - t)^2 at the end.
    """
    return np.exp(log_coulomb_arrest(t, R_star, t_star, d))


# --------------------------------------------------------------------------- helpers
def _wls_line(x, y, w=None):
    """Weighted least-squares line y = a + b x; returns (a, b)."""
    w = np.ones_like(x) if w is None else np.asarray(w, dtype=float) ** 2
    sw = w.sum()
    xm, ym = (w * x).sum() / sw, (w * y).sum() / sw
    sxx = (w * (x - xm) ** 2).sum()
    b = (w * (x - xm) * (y - ym)).sum() / sxx if sxx > 0 else 0.0
    return ym - b * xm, b


def _log_data(data, space):
    data = np.asarray(data, dtype=float)
    if space == "log":
        return data
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log(data)


def _profile_weights(lr, sigma):
    """Weights of ln R in a profile: (R/sigma_R)^2, or 1 without sigma."""
    return (np.ones_like(lr) if sigma is None
            else (np.exp(lr) / np.asarray(sigma, dtype=float)) ** 2)


def _scale_profile(lt, lr, w, log_shape, grid):
    """Best (ln t_scale, ln R_scale) for ln R = ln R_scale + log_shape(ln t - ln t_scale)
    over a grid of ln t_scale: at each trial the best ln R_scale is a weighted mean, so
    the search is cheap and needs no start."""
    ly = log_shape(lt[None, :] - grid[:, None])          # one call for the whole grid
    lrs = np.sum(w * (lr - ly), axis=1) / np.sum(w)
    cost = np.sum(w * (lr - lrs[:, None] - ly) ** 2, axis=1)
    cost = np.where(np.isfinite(cost), cost, np.inf)
    if not np.isfinite(cost).any():
        return grid[0], 0.0
    i = int(np.argmin(cost))                             # the first of equal minima
    return grid[i], lrs[i]


class _GrowthModel(Model):
    """Common layer: the fitting space, R-valued evaluation, and a formula string."""

    formula = ""
    space = "log"

    def eval_R(self, params=None, **kwargs):
        """The model radius R (whatever the fitting space)."""
        out = np.asarray(self.eval(params, **kwargs), dtype=float)
        return np.exp(out) if self.space == "log" else out

    def log_slope(self, params, t, h=1e-4, **kwargs):
        """Local slope d ln R / d ln t of the model at t (central difference in ln t)."""
        t = np.asarray(t, dtype=float)
        up = self.eval_R(params, t=t * np.exp(h), **kwargs)
        dn = self.eval_R(params, t=t * np.exp(-h), **kwargs)
        return (np.log(up) - np.log(dn)) / (2 * h)

    def _finish_guess(self, pars, **kws):
        for name, value in kws.items():
            if name in pars:
                pars[name].set(value=value)
        return pars


def _pick(space, log_func, func):
    return log_func if space == "log" else func


def _check_space(space):
    if space not in ("log", "linear"):
        raise InputError(f"space must be 'log' or 'linear', got {space!r}")


@_shared_doc
class BCKModel(_GrowthModel):
    """BCK law R(t) = R0 * y(t/t0; d), with t/t0 = int_0^{R/R0} x^{d/2} e^x dx.

    Parameters: R0 > 0 (length scale, 2/[N(1-r^2)]), t0 > 0 (time scale).  Evaluated through
    theory's ``bck_radius_from_log_tau`` with ln tau = ln t - ln t0, so t/t0 = 1e300 is fine.
    """

    def __init__(self, d=2, space="log", **kwargs):
        _check_space(space)
        self.d = float(d)
        self.space = space
        dd = self.d
        if space == "log":
            def bck_log(t, R0, t0):
                return log_bck(t, R0, t0, dd)
            func = bck_log
        else:
            def bck_lin(t, R0, t0):
                return bck(t, R0, t0, dd)
            func = bck_lin
        kwargs.setdefault("nan_policy", "raise")
        super().__init__(func, independent_vars=["t"], **kwargs)
        self.formula = f"R0 * y(t/t0), t/t0 = int_0^(R/R0) x^{dd / 2:g} e^x dx"
        self.set_param_hint("R0", min=0.0)
        self.set_param_hint("t0", min=0.0)

    def guess(self, data, t, sigma=None, **kws):
        """Starting values from a profile over ln t0: for each trial t0 the best ln R0 is a
        weighted mean, so the grid search is cheap and does not depend on any start."""
        lt = np.log(np.asarray(t, dtype=float))
        lr = _log_data(data, self.space)
        span = lt[-1] - lt[0] if lt.size > 1 else 1.0
        grid = np.linspace(lt.min() - 3.0 - 0.5 * span, lt.max() + 3.0, 121)
        lt0, lr0 = _scale_profile(lt, lr, _profile_weights(lr, sigma),
                                  lambda x: _log_y_bck(x, self.d), grid)
        pars = self.make_params(R0=float(np.exp(lr0)), t0=float(np.exp(lt0)))
        return self._finish_guess(pars, **kws)


@_shared_doc
class PowerLawModel(_GrowthModel):
    """Power law R(t) = A t^alpha, alpha fixed (``alpha=1/3`` etc.) or free (``alpha=None``).

    Parameters: A > 0; alpha in (-1, 2) when free.
    """

    def __init__(self, alpha=None, space="log", **kwargs):
        _check_space(space)
        self.space = space
        self.alpha = alpha
        func = _pick(space, log_power_law, power_law)
        kwargs.setdefault("nan_policy", "raise")
        super().__init__(func, independent_vars=["t"], **kwargs)
        self.set_param_hint("A", min=0.0)
        if alpha is None:
            self.set_param_hint("alpha", value=0.5, min=-1.0, max=2.0)
            self.formula = "A * t^alpha"
        else:
            self.set_param_hint("alpha", value=float(alpha), vary=False)
            self.formula = f"A * t^{float(alpha):.4g}"

    def guess(self, data, t, sigma=None, **kws):
        """A weighted straight line in ln R versus ln t (exact for noiseless data)."""
        lt = np.log(np.asarray(t, dtype=float))
        lr = _log_data(data, self.space)
        w = None if sigma is None else np.exp(lr) / np.asarray(sigma, dtype=float)
        if self.alpha is None:
            a, b = _wls_line(lt, lr, w)
            b = float(np.clip(b, -0.99, 1.99))
        else:
            b = float(self.alpha)
            ww = np.ones_like(lr) if w is None else w ** 2
            a = float(np.sum(ww * (lr - b * lt)) / np.sum(ww))
        pars = self.make_params(A=float(np.exp(a)), alpha=b)
        return self._finish_guess(pars, **kws)


def _crossover_profile(lt, lr, w, s, alpha1, grid):
    """Best (cost, ln A, alpha1, alpha2, ln tc) over a grid of ln tc by linear least squares."""
    best = (np.inf, 0.0, 0.0, 0.0, grid[0])
    sw = np.sqrt(w)
    for ltc in grid:
        L = np.logaddexp(0.0, s * (lt - ltc)) / s
        if alpha1 is None:
            X = np.column_stack([np.ones_like(lt), lt, L])
            y = lr
        else:
            X = np.column_stack([np.ones_like(lt), L])
            y = lr - alpha1 * lt
        coef, *_ = np.linalg.lstsq(X * sw[:, None], y * sw, rcond=None)
        cost = np.sum(w * (y - X @ coef) ** 2)
        if np.isfinite(cost) and cost < best[0]:
            if alpha1 is None:
                la, a1, dlt = coef
            else:
                (la, dlt), a1 = coef, alpha1
            best = (cost, la, a1, a1 + dlt, ltc)
    return best


@_shared_doc
class CrossoverModel(_GrowthModel):
    """Smooth crossover R(t) = A t^alpha1 [1 + (t/tc)^s]^{(alpha2-alpha1)/s}.

    Parameters: A > 0, alpha1 (fixed when ``alpha1`` is given, e.g. 1/(d+1) = 1/3),
    alpha2 in (-1, 2), tc > 0 the crossover time, s > 0 the sharpness (fixed at ``s``
    unless ``vary_s=True``).  For the late t^{1/3} -> t^0.18 crossover of the 16 mm ball.
    """

    def __init__(self, alpha1=None, s=2.0, vary_s=False, space="log", **kwargs):
        _check_space(space)
        self.space = space
        self.alpha1 = alpha1
        self.s = float(s)
        func = _pick(space, log_crossover, crossover)
        kwargs.setdefault("nan_policy", "raise")
        super().__init__(func, independent_vars=["t"], **kwargs)
        self.set_param_hint("A", min=0.0)
        if alpha1 is None:
            self.set_param_hint("alpha1", value=0.5, min=-1.0, max=2.0)
        else:
            self.set_param_hint("alpha1", value=float(alpha1), vary=False)
        self.set_param_hint("alpha2", value=0.2, min=-1.0, max=2.0)
        self.set_param_hint("tc", min=0.0)
        self.set_param_hint("s", value=self.s, min=0.1, max=50.0, vary=bool(vary_s))
        a1 = "alpha1" if alpha1 is None else f"{float(alpha1):.4g}"
        self.formula = f"A * t^{a1} * [1 + (t/tc)^s]^((alpha2 - {a1})/s)"

    def guess(self, data, t, sigma=None, **kws):
        """Profile over ln tc inside the data (linear least squares at each trial tc)."""
        lt = np.log(np.asarray(t, dtype=float))
        lr = _log_data(data, self.space)
        w = (np.ones_like(lr) if sigma is None
             else (np.exp(lr) / np.asarray(sigma, dtype=float)) ** 2)
        grid = np.linspace(lt.min(), lt.max(), 61)
        _, la, a1, a2, ltc = _crossover_profile(lt, lr, w, self.s, self.alpha1, grid)
        pars = self.make_params(A=float(np.exp(la)), alpha1=float(np.clip(a1, -0.99, 1.99)),
                                alpha2=float(np.clip(a2, -0.99, 1.99)), tc=float(np.exp(ltc)),
                                s=self.s)
        return self._finish_guess(pars, **kws)


@_shared_doc
class AmbientScalingModel(_GrowthModel):
    """Ambient-temperature scaling form R(t) = t^{1/3} f(t Lambda^{3/2}),
    f(x) = A [1 + (x/xc)^s]^{(beta - 1/3)/s}, with ``lam`` (Lambda) an independent variable.

    Parameters: A > 0, xc > 0 the scaled crossover time (the crossover time t_x = xc Lambda^{-3/2}), beta the
    late exponent in (-1, 2), s > 0 the sharpness (fixed unless ``vary_s``).  Curves with
    different Lambda collapse onto R t^{-1/3} versus t Lambda^{3/2}; fit them together.
    """

    def __init__(self, s=2.0, vary_s=False, space="log", **kwargs):
        _check_space(space)
        self.space = space
        self.s = float(s)
        if space == "log":
            def ambient_log(t, lam, A, xc, beta, s=2.0):
                return log_ambient_scaling(t, lam, A, xc, beta, s)
            func = ambient_log
        else:
            def ambient_lin(t, lam, A, xc, beta, s=2.0):
                return ambient_scaling(t, lam, A, xc, beta, s)
            func = ambient_lin
        kwargs.setdefault("nan_policy", "raise")
        super().__init__(func, independent_vars=["t", "lam"], **kwargs)
        self.set_param_hint("A", min=0.0)
        self.set_param_hint("xc", min=0.0)
        self.set_param_hint("beta", value=0.2, min=-1.0, max=2.0)
        self.set_param_hint("s", value=self.s, min=0.1, max=50.0, vary=bool(vary_s))
        self.formula = "t^(1/3) * A * [1 + (t Lambda^1.5/xc)^s]^((beta - 1/3)/s)"

    def guess(self, data, t, lam=None, sigma=None, **kws):
        """Profile over ln xc in the scaled variable x = t Lambda^{3/2}."""
        if lam is None:
            raise InputError("model 'ambient' needs lam (Lambda, one value or one per point)")
        t = np.asarray(t, dtype=float)
        lx = np.log(t) + 1.5 * np.log(np.broadcast_to(np.asarray(lam, dtype=float), t.shape))
        lr = _log_data(data, self.space) - np.log(t) / 3.0
        w = (np.ones_like(lr) if sigma is None
             else (np.exp(_log_data(data, self.space)) / np.asarray(sigma, dtype=float)) ** 2)
        grid = np.linspace(lx.min(), lx.max(), 61)
        _, la, _, b, lxc = _crossover_profile(lx, lr, w, self.s, 0.0, grid)
        pars = self.make_params(A=float(np.exp(la)), xc=float(np.exp(lxc)),
                                beta=float(np.clip(b + 1.0 / 3.0, -0.99, 1.99)), s=self.s)
        return self._finish_guess(pars, **kws)


class _ArrestModel(_GrowthModel):
    """Common layer of the arrested shells: R = R_scale g(t/t_scale), both scales > 0,
    started from a profile over ln t_scale."""

    scale_names = ("", "")

    def __init__(self, func, d, space, **kwargs):
        self.d = float(d)
        self.space = space
        kwargs.setdefault("nan_policy", "raise")
        super().__init__(func, independent_vars=["t"], **kwargs)
        for name in self.scale_names:
            self.set_param_hint(name, min=0.0)

    def _log_shape(self, log_x):
        raise NotImplementedError

    def guess(self, data, t, sigma=None, **kws):
        """Profile over ln t_scale from 3 e-folds before the data to 3 after (a
        weighted mean for ln R_scale at each trial)."""
        lt = np.log(np.asarray(t, dtype=float))
        lr = _log_data(data, self.space)
        grid = np.linspace(lt.min() - 3.0, lt.max() + 3.0, 121)
        lts, lrs = _scale_profile(lt, lr, _profile_weights(lr, sigma), self._log_shape, grid)
        rn, tn = self.scale_names
        pars = self.make_params(**{rn: float(np.exp(lrs)), tn: float(np.exp(lts))})
        return self._finish_guess(pars, **kws)


@_shared_doc
class DragArrestModel(_ArrestModel):
    """Shell arrested by linear drag: R(t) = R_inf (1 - e^{-t/tau})^{1/(d+1)}.

    Parameters: R_inf > 0 (the final radius, ((d+1) P0 tau/(rho V_d))^{1/(d+1)}),
    tau > 0 (1/gamma: the e-folding time of the shell's momentum, and the time at which
    the free t^{1/(d+1)} law would reach R_inf). theory.substrate derives it.
    """

    scale_names = ("R_inf", "tau")

    def __init__(self, d=2, space="log", **kwargs):
        _check_space(space)
        dd = float(d)
        if space == "log":
            def drag_log(t, R_inf, tau):
                return log_drag_arrest(t, R_inf, tau, dd)
            func = drag_log
        else:
            def drag_lin(t, R_inf, tau):
                return drag_arrest(t, R_inf, tau, dd)
            func = drag_lin
        super().__init__(func, dd, space, **kwargs)
        self.formula = f"R_inf * (1 - exp(-t/tau))^(1/{self.d + 1:g})"

    def _log_shape(self, log_x):
        import theory

        return theory.drag_log_growth(log_x, self.d)


@_shared_doc
class CoulombArrestModel(_ArrestModel):
    """Shell arrested by Coulomb friction: R(t) = R_star g_d(t/t_star), g_d(x) the inverse
    of x = I_{g^{2d+1}}((d+1)/(2d+1), 1/2) for x < 1 and 1 for x >= 1.

    Parameters: R_star > 0 (where the shell stops, ((2d+1) P0^2/(2 mu_g rho^2
    V_d^2))^{1/(2d+1)}), t_star > 0 (when it stops). theory.substrate derives it.
    """

    scale_names = ("R_star", "t_star")

    def __init__(self, d=2, space="log", **kwargs):
        _check_space(space)
        dd = float(d)
        if space == "log":
            def coulomb_log(t, R_star, t_star):
                return log_coulomb_arrest(t, R_star, t_star, dd)
            func = coulomb_log
        else:
            def coulomb_lin(t, R_star, t_star):
                return coulomb_arrest(t, R_star, t_star, dd)
            func = coulomb_lin
        super().__init__(func, dd, space, **kwargs)
        a = f"{self.d + 1:g}/{2 * self.d + 1:g}"
        self.formula = (f"R_star * g(t/t_star), t/t_star = I_((R/R_star)^{2 * self.d + 1:g})"
                        f"({a}, 1/2), R = R_star after t_star")

    def _log_shape(self, log_x):
        import theory

        return theory.coulomb_log_growth(log_x, self.d)


# --------------------------------------------------------------------------- registry
@dataclass(frozen=True)
class ModelSpec:
    """A named growth law of the registry.

    Fields: ``name`` (registry key); ``description`` (one line); ``build`` (d, space)
    -> the lmfit Model (d the dimension, space "log" or "linear"); ``needs_lam`` whether
    the model takes Lambda per point (ambient); ``truth`` d -> sample parameters in the
    law's units (R in the curve's length unit, t in its time unit) for tests and
    docs."""

    name: str
    description: str
    build: Callable[..., _GrowthModel]
    needs_lam: bool = False
    truth: Callable[[float], dict] = field(default=lambda d: {})  # sample parameters (tests, docs)


MODELS: dict[str, ModelSpec] = {
    "bck": ModelSpec(
        "bck", "BCK: R0 y(t/t0; d), logarithmic at late times",
        lambda d=2, space="log": BCKModel(d=d, space=space),
        truth=lambda d: {"R0": 3.0, "t0": 2.0}),
    "power13": ModelSpec(
        "power13", "power law A t^(1/3) (radial momentum, d=2)",
        lambda d=2, space="log": PowerLawModel(alpha=1.0 / 3.0, space=space),
        truth=lambda d: {"A": 4.0}),
    "power12": ModelSpec(
        "power12", "power law A t^(1/2) (energy conservation, d=2)",
        lambda d=2, space="log": PowerLawModel(alpha=0.5, space=space),
        truth=lambda d: {"A": 4.0}),
    "momentum": ModelSpec(
        "momentum", "power law A t^(1/(d+1)) (radial momentum conserved)",
        lambda d=2, space="log": PowerLawModel(alpha=1.0 / (d + 1.0), space=space),
        truth=lambda d: {"A": 4.0}),
    "energy": ModelSpec(
        "energy", "power law A t^(2/(d+2)) (energy conserved, Taylor-Sedov)",
        lambda d=2, space="log": PowerLawModel(alpha=2.0 / (d + 2.0), space=space),
        truth=lambda d: {"A": 4.0}),
    "power": ModelSpec(
        "power", "power law A t^alpha, alpha free",
        lambda d=2, space="log": PowerLawModel(alpha=None, space=space),
        truth=lambda d: {"A": 4.0, "alpha": 0.3}),
    "crossover": ModelSpec(
        "crossover", "t^(1/(d+1)) -> t^alpha2 at tc (e.g. t^(1/3) -> t^0.18)",
        lambda d=2, space="log": CrossoverModel(alpha1=1.0 / (d + 1.0), space=space),
        truth=lambda d: {"A": 4.0, "alpha2": 0.18, "tc": 30.0}),
    "crossover_free": ModelSpec(
        "crossover_free", "t^alpha1 -> t^alpha2 at tc, both exponents free",
        lambda d=2, space="log": CrossoverModel(alpha1=None, space=space),
        truth=lambda d: {"A": 4.0, "alpha1": 0.33, "alpha2": 0.18, "tc": 30.0}),
    "ambient": ModelSpec(
        "ambient", "t^(1/3) f(t Lambda^(3/2)) ambient-temperature scaling form",
        lambda d=2, space="log": AmbientScalingModel(space=space),
        needs_lam=True, truth=lambda d: {"A": 1.0, "xc": 0.5, "beta": 0.1}),
    "drag_arrest": ModelSpec(
        "drag_arrest", "shell arrested by linear drag: R_inf (1 - e^(-t/tau))^(1/(d+1))",
        lambda d=2, space="log": DragArrestModel(d=d, space=space),
        truth=lambda d: {"R_inf": 20.0, "tau": 100.0}),
    "coulomb_arrest": ModelSpec(
        "coulomb_arrest", "shell arrested by Coulomb friction: R_star g_d(t/t_star), "
        "stops at t_star",
        lambda d=2, space="log": CoulombArrestModel(d=d, space=space),
        truth=lambda d: {"R_star": 20.0, "t_star": 300.0}),
}


def model_names() -> tuple[str, ...]:
    return tuple(MODELS)


def make_model(name: str, d: float = 2, space: str = "log") -> _GrowthModel:
    """Build the registered Model ``name`` for dimension ``d`` in the given fitting space."""
    if name not in MODELS:
        raise InputError(f"unknown model {name!r}; choose from {', '.join(MODELS)}")
    if not (np.isfinite(d) and d > 0):
        raise InputError(f"d must be positive and finite, got {d!r}")
    model = MODELS[name].build(d=d, space=space)
    model.registry_name = name
    return model
