"""Fit several growth laws to one curve on one window and compare them.

``compare_models(t, R, sigma=None, models=("bck", "power13", "power"), window=None, d=2)``
returns a :class:`Comparison`: a sequence of :class:`ModelFit` (one per model, in the order
asked) plus the data, the local slope and proposed windows, with writers for a terminal
table, CSV, JSON and (through :mod:`fitting.plotting`) a figure.

Conventions
-----------
* Fits are made in ln R by default (``space="log"``) with weights R/sigma_R, i.e. the
  relative error; ``space="linear"`` fits R with weights 1/sigma_R.
* With sigma given, errors are taken at face value (``scale_covar=False``) and
  AIC = chi^2 + 2k, BIC = chi^2 + k ln n (Gaussian likelihood, known variance).  Without
  sigma the variance is profiled out: AIC = n ln(chi^2/n) + 2k, BIC = n ln(chi^2/n) + k ln n,
  and parameter errors are scaled by chi^2_red (lmfit's default).  Both drop the same
  constant for every model, so only differences (``delta_aic``) mean anything.
* k counts the parameters that vary; fixed exponents are listed with stderr 0.
"""
from __future__ import annotations

import csv
import io
import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shockbase.errors import InputError, OutputError, ShockError
from shockbase.files import atomic_write_text, check_writable
from shockbase.files import slug as _slug

from ._validate import check_curve, parse_window
from .models import MODELS, make_model
from .gof import GoodnessOfFit, goodness_of_fit, identification
from .slope import LocalSlope, Window, local_slope, propose_windows

__all__ = ["ModelFit", "Comparison", "Verdict", "HeadToHead", "fit_model", "compare_models",
           "realisations_of", "FitError"]


class FitError(ShockError, RuntimeError):
    """A fit that could not be carried out (named model, reason)."""


class FitWarning(UserWarning):
    """Something the minimiser or a model reported during a fit (named model, message);
    the same text is kept in ``ModelFit.warnings``."""


@dataclass
class ModelFit:
    """One model fitted to one window of one curve.

    Fields (t and R in the curve's units; the fitting space is ln R or R):

    * ``name``, ``formula``: registry name and the law as text;
    * ``params``: name -> (value, stderr) in the units of the law (R0 and A in R's unit,
      t0, tc in t's unit, exponents dimensionless); stderr is nan when the covariance
      could not be estimated and 0 for fixed parameters (listed in ``fixed``);
    * ``correl``: (name1, name2) -> correlation coefficient of varying parameters;
    * ``ndata``, ``nvarys``: points in the window and varying parameters k (``dof`` =
      ndata - k); ``chisqr``, ``redchi``: chi^2 and chi^2/dof in the fitting space;
      ``aic``, ``bic`` and, within a :class:`Comparison`, ``delta_aic``, ``delta_bic``,
      ``akaike_weight`` (conventions in the module docstring);
    * ``success``, ``message``: the minimiser's report;
    * ``t``, ``R``, ``best_fit``: the window's points and the fitted R there;
      ``residual``: data - model in the fitting space; ``norm_residual``: residual/sigma
      (or / the rms scatter when unweighted);
    * ``space``: "log" or "linear"; ``warnings``: what the minimiser, the model or the
      checks reported (one line each);
    * ``unidentified``: why the parameters are not determined by the data (empty when
      they are; :func:`fitting.gof.identification`), also named in ``warnings``;
    * ``gof``: :class:`fitting.gof.GoodnessOfFit` (runs test, chi^2 test, ``fits``);
    * ``model``, ``lmfit_result``, ``lam``: the lmfit Model, its result, and Lambda per
      point for the ambient model.
    """

    name: str
    formula: str
    params: dict[str, tuple[float, float]]
    fixed: tuple[str, ...]
    correl: dict[tuple[str, str], float]
    ndata: int
    nvarys: int
    chisqr: float
    redchi: float
    aic: float
    bic: float
    success: bool
    message: str
    t: np.ndarray = field(repr=False)
    R: np.ndarray = field(repr=False)
    best_fit: np.ndarray = field(repr=False)
    residual: np.ndarray = field(repr=False)        # data - model, in the fitting space
    norm_residual: np.ndarray = field(repr=False)   # residual / sigma (or / noise estimate)
    space: str = "log"
    warnings: list[str] = field(default_factory=list)
    unidentified: list[str] = field(default_factory=list)
    gof: GoodnessOfFit | None = None
    delta_aic: float = float("nan")
    delta_bic: float = float("nan")
    akaike_weight: float = float("nan")
    model: Any = field(default=None, repr=False)
    lmfit_result: Any = field(default=None, repr=False)
    lam: Any = field(default=None, repr=False)

    @property
    def dof(self) -> int:
        return self.ndata - self.nvarys

    @property
    def identified(self) -> bool:
        """True when the data determine every varying parameter (``unidentified`` empty)."""
        return not self.unidentified

    @property
    def fits(self) -> bool:
        """True when no goodness-of-fit test rejects the model on its window."""
        return self.gof is None or self.gof.fits

    def value(self, name):
        return self.params[name][0]

    def stderr(self, name):
        return self.params[name][1]

    def eval_R(self, t, lam=None):
        """The fitted radius at times t (any t > 0, also far outside the window)."""
        kw = {}
        if MODELS.get(self.name) and MODELS[self.name].needs_lam:
            kw["lam"] = self.lam if lam is None else lam
        return self.model.eval_R(self.lmfit_result.params, t=np.asarray(t, float), **kw)

    def log_slope(self, t, lam=None):
        """d ln R / d ln t of the fitted model."""
        kw = {}
        if MODELS.get(self.name) and MODELS[self.name].needs_lam:
            kw["lam"] = self.lam if lam is None else lam
        return self.model.log_slope(self.lmfit_result.params, np.asarray(t, float), **kw)

    def to_dict(self):
        def f(x):
            x = float(x)
            return x if math.isfinite(x) else None

        return {
            "name": self.name, "formula": self.formula, "space": self.space,
            "success": self.success, "message": self.message, "warnings": self.warnings,
            "identified": self.identified, "unidentified": self.unidentified,
            "goodness_of_fit": None if self.gof is None else self.gof.to_dict(),
            "ndata": self.ndata, "nvarys": self.nvarys, "dof": self.dof,
            "chisqr": f(self.chisqr), "redchi": f(self.redchi), "aic": f(self.aic),
            "bic": f(self.bic), "delta_aic": f(self.delta_aic),
            "delta_bic": f(self.delta_bic), "akaike_weight": f(self.akaike_weight),
            "params": {k: {"value": f(v), "stderr": f(e), "fixed": k in self.fixed}
                       for k, (v, e) in self.params.items()},
            "correl": [{"a": a, "b": b, "rho": f(r)} for (a, b), r in self.correl.items()],
            "t": self.t.tolist(), "R": self.R.tolist(),
            "best_fit_R": self.best_fit.tolist(),
            "residual": self.residual.tolist(), "norm_residual": self.norm_residual.tolist(),
        }


def _information(chisqr, n, k, known_sigma):
    if known_sigma:
        m2logl = chisqr
    else:
        m2logl = n * math.log(max(chisqr, 1e-300) / n)
    return m2logl + 2 * k, m2logl + k * math.log(n)


def fit_model(model, t, R, sigma=None, window=None, d=2, space="log", lam=None,
              _checked=False, test_chi2=None):
    """Fit one model (registry name or a Model from :func:`fitting.make_model`) to the points
    of (t, R, sigma) inside ``window``; returns a :class:`ModelFit` with its goodness of
    fit and identification (:mod:`fitting.gof`).  ``test_chi2`` (default: sigma given)
    says whether sigma holds real errors, so that chi^2 itself is tested.

    Raises ValueError for bad input, an unknown model, or a window holding no more points
    than the model has free parameters; FitError if the minimiser itself fails.
    """
    if not _checked:
        t, R, sigma = check_curve(t, R, sigma)
    if isinstance(model, str):
        name = model
        model = make_model(model, d=d, space=space)
    else:
        name = getattr(model, "registry_name", model.name)
        space = model.space
    spec = MODELS.get(name)
    needs_lam = spec.needs_lam if spec else "lam" in model.independent_vars
    lo, hi = parse_window(window)
    m = (t >= lo) & (t <= hi)
    lam_w = None
    if needs_lam:
        if lam is None:
            raise InputError(f"model {name!r} needs lam (Lambda, a number or one per point)")
        lam_a = np.broadcast_to(np.asarray(lam, float), t.shape)
        if not np.all(np.isfinite(lam_a) & (lam_a > 0)):
            raise InputError("lam must be positive and finite")
        lam_w = np.array(lam_a[m])
    tw, Rw = t[m], R[m]
    sw = None if sigma is None else sigma[m]
    params = model.make_params()
    nvarys = sum(1 for p in params.values() if p.vary and not p.expr)
    if tw.size <= nvarys:
        where = "the data" if window is None else f"the window {lo:g}:{hi:g}"
        raise InputError(f"model {name!r} has {nvarys} free parameters but {where} holds "
                         f"{tw.size} points; need at least {nvarys + 1}")
    data = np.log(Rw) if space == "log" else Rw
    weights = None if sw is None else (Rw / sw if space == "log" else 1.0 / sw)
    kw = {"t": tw}
    if needs_lam:
        kw["lam"] = lam_w
    # trial parameters may overflow or underflow on the way (the minimiser then steps
    # back), so those floating-point events are not reported; everything else the
    # minimiser or the model says is kept in ModelFit.warnings and re-issued as one
    # FitWarning naming the model
    try:
        with np.errstate(over="ignore", under="ignore"), \
                warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            pars = model.guess(data, sigma=sw, **kw)
            res = model.fit(data, pars, weights=weights, scale_covar=sw is None,
                            max_nfev=4000, **kw)
    except ValueError as exc:
        raise FitError(f"model {name!r}: fit failed ({exc})") from None
    notes = []
    said = []
    for w in caught:
        text = f"{w.category.__name__}: {w.message}"
        if text not in said:
            said.append(text)
    if said:
        notes += said
        warnings.warn(FitWarning(f"model {name!r}: " + "; ".join(said)), stacklevel=2)
    out = {}
    fixed = []
    for pname, p in res.params.items():
        if not p.vary or p.expr:
            fixed.append(pname)
            out[pname] = (float(p.value), 0.0)
        else:
            err = p.stderr
            out[pname] = (float(p.value), float("nan") if err is None else float(err))
    if not res.errorbars:
        notes.append("covariance matrix could not be estimated (parameter at a bound or "
                     "not constrained by the data); stderr is nan")
    correl = {}
    free = [k for k in res.params if k not in fixed]
    for i, a in enumerate(free):
        for b in free[i + 1:]:
            rho = (res.params[a].correl or {}).get(b)
            if rho is not None:
                correl[(a, b)] = float(rho)
    unident = identification({p: out[p] for p in free}, correl,
                             {p: (res.params[p].min, res.params[p].max) for p in free})
    if unident:
        notes.append("unidentified parameters: " + "; ".join(unident))
    n, k = tw.size, res.nvarys
    chisqr = float(res.chisqr)
    aic, bic = _information(chisqr, n, k, sw is not None)
    best = np.asarray(res.best_fit, float)
    resid = data - best
    if sw is not None:
        norm = resid * weights
    else:
        scale = math.sqrt(chisqr / max(n - k, 1))
        norm = resid / scale if scale > 0 else resid
    best_R = np.exp(best) if space == "log" else best
    gof = goodness_of_fit(resid, chisqr, n - k,
                          sw is not None if test_chi2 is None else bool(test_chi2))
    return ModelFit(
        name=name, formula=model.formula, params=out, fixed=tuple(fixed), correl=correl,
        ndata=n, nvarys=k, chisqr=chisqr, redchi=chisqr / max(n - k, 1), aic=aic, bic=bic,
        success=bool(res.success), message=str(res.message), t=tw, R=Rw, best_fit=best_R,
        residual=resid, norm_residual=np.asarray(norm, float), space=space, warnings=notes,
        unidentified=unident, gof=gof, model=model, lmfit_result=res, lam=lam_w)


PARSIMONY_DAIC = 2.0   # models within this AIC difference are not told apart (Burnham-Anderson)
MIN_REALISATIONS = 5   # fewer realisations make sigma_R itself too uncertain to test chi^2


@dataclass(frozen=True)
class Verdict:
    """What a comparison concludes on its window.

    Fields: ``preferred`` the model named (None when no model fits the window);
    ``fitting`` the names of the models whose residuals pass the goodness-of-fit tests;
    ``lowest_aic`` the model of lowest AIC (:attr:`Comparison.best`, fitting or not);
    ``text`` the one-line verdict printed on the terminal.

    Rule: among the models that fit, the lowest AIC; of those within
    ``PARSIMONY_DAIC`` (2) of it, the one with fewest parameters (AIC does not tell
    them apart).  When no model fits, no winner is named and the text points to the
    proposed windows."""

    preferred: str | None
    fitting: tuple[str, ...]
    lowest_aic: str
    text: str

    def to_dict(self):
        return {"preferred": self.preferred, "fitting": list(self.fitting),
                "lowest_aic": self.lowest_aic, "text": self.text}


@dataclass(frozen=True)
class HeadToHead:
    """BCK against the radial-momentum law A t^{1/(d+1)} (t^{1/3} in 2D) on one window.

    Fields: ``t_min``, ``t_max`` the window (t's unit) and ``window`` its label (a
    proposed window's, :func:`fitting.propose_windows`); ``n`` points in it;
    ``power_model`` the registry name of the power law ("power13" in 2D, else
    "momentum"); ``delta_aic`` = AIC(BCK) - AIC(power law), negative favours BCK;
    ``preferred`` "bck", the power law's name, or None (undecided: |delta_aic| < 2, or
    the lower AIC belongs to a model whose residuals are systematic or whose parameters
    are not identified); ``bck``, ``power``
    the two :class:`ModelFit`; ``text`` the line
    "BCK vs t^{1/3} on [a, b]: ΔAIC = ..., preferred: ..."."""

    t_min: float
    t_max: float
    window: str
    n: int
    power_model: str
    delta_aic: float
    preferred: str | None
    bck: ModelFit = field(repr=False)
    power: ModelFit = field(repr=False)
    text: str = ""

    def to_dict(self):
        return {"t_min": self.t_min, "t_max": self.t_max, "window": self.window,
                "n": self.n, "power_model": self.power_model,
                "delta_aic": self.delta_aic, "preferred": self.preferred,
                "bck_fits": self.bck.fits, "power_fits": self.power.fits,
                "bck_identified": self.bck.identified,
                "power_identified": self.power.identified, "text": self.text}


def _power_label(d):
    return "t^{1/3}" if d == 2 else f"t^{{1/{d + 1:g}}}"


def _verdict(fits, windows) -> Verdict:
    lowest = min(fits, key=lambda f: f.aic)
    ok = [f for f in fits if f.fits and math.isfinite(f.aic)]
    if not ok:
        # a window holding the whole fit window would not fit either
        lo, hi = min(f.t[0] for f in fits), max(f.t[-1] for f in fits)
        others = [w for w in windows if not (w.t_min <= lo and w.t_max >= hi)]
        where = ("try the proposed windows " + "; ".join(f"{w.label} {w.spec}" for w in others)
                 + " (--window T_MIN:T_MAX)") if others else \
            "no shorter window was found where one power law fits: the curve may need " \
            "another model (e.g. crossover)"
        return Verdict(None, (), lowest.name,
                       "no model fits this window (the residuals of every model are "
                       f"systematic); {where}")
    amin = min(f.aic for f in ok)
    near = [f for f in ok if f.aic - amin <= PARSIMONY_DAIC]
    chosen = min(near, key=lambda f: (f.nvarys, f.aic))
    best_ok = min(ok, key=lambda f: f.aic)
    if chosen is best_ok:
        rest = sorted((f for f in ok if f is not chosen), key=lambda f: f.aic)
        why = "lowest AIC of the models that fit" + (
            f"; next {rest[0].name} at ΔAIC = {rest[0].aic - amin:.1f}" if rest else "")
    else:
        why = (f"fewer parameters than {best_ok.name}, which is only "
               f"ΔAIC = {chosen.aic - amin:.1f} lower: not told apart")
    text = f"{chosen.name} preferred by AIC among the models that fit ({why})"
    bad = [f.name for f in fits if not f.fits]
    if bad:
        text += f"; {', '.join(bad)} {'does' if len(bad) == 1 else 'do'} not fit"
    if not chosen.identified:
        text += f"; WARNING: {chosen.name}'s parameters are not identified"
    return Verdict(chosen.name, tuple(f.name for f in ok), lowest.name, text)


def _head_to_head(t, R, sigma, windows, d, space, test_chi2) -> HeadToHead | None:
    """BCK and the momentum law on every proposed window; the widest window where at
    least one of them fits with identified parameters is the one reported (where there
    is none: the power-law window, else the widest)."""
    pname = "power13" if d == 2 else "momentum"
    found = []
    for w in windows:
        try:
            # side fits: what they report stays in their ModelFit, not re-issued
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", FitWarning)
                b = fit_model("bck", t, R, sigma, window=(w.t_min, w.t_max), d=d,
                              space=space, _checked=True, test_chi2=test_chi2)
                p = fit_model(pname, t, R, sigma, window=(w.t_min, w.t_max), d=d,
                              space=space, _checked=True, test_chi2=test_chi2)
        except (ShockError, ValueError):      # a window too short for BCK's 2 parameters
            continue
        if b.ndata < 5:
            continue
        found.append(((b.fits and b.identified) or (p.fits and p.identified),
                      w.label == "power-law", math.log(w.t_max / w.t_min),
                      w, b, p))
    if not found:
        return None
    if any(x[0] for x in found):
        _, _, _, w, b, p = max(found, key=lambda x: (x[0], x[2]))
    else:
        _, _, _, w, b, p = max(found, key=lambda x: (x[1], x[2]))
    dA = b.aic - p.aic
    label = _power_label(d)
    winner, loser = (b, p) if dA < 0 else (p, b)
    if not (b.fits or p.fits):
        preferred, why = None, "neither fits: the residuals of both are systematic"
    elif abs(dA) < PARSIMONY_DAIC:
        preferred, why = None, f"undecided (|ΔAIC| < {PARSIMONY_DAIC:g})"
    elif not winner.fits:
        preferred, why = None, (f"undecided: {winner.name} has the lower AIC but "
                                "systematic residuals")
    elif not winner.identified:
        preferred, why = None, (f"undecided: {winner.name} has the lower AIC but its "
                                "parameters are not identified (it stands in for another "
                                "law here)")
    else:
        preferred, why = winner.name, winner.name
        if not loser.fits:
            why += f" ({loser.name} does not fit)"
    if not b.identified and preferred is not None:
        why += "; BCK's parameters are not identified here"
    text = (f"BCK vs {label} on [{w.t_min:.4g}, {w.t_max:.4g}] ({w.label} window, "
            f"{b.ndata} points): ΔAIC = AIC(BCK) - AIC({label}) = {dA:+.1f}, "
            f"preferred: {why}")
    return HeadToHead(w.t_min, w.t_max, w.label, b.ndata, pname, float(dA), preferred,
                      b, p, text)


class Comparison(list):
    """Results of :func:`compare_models`: a list of :class:`ModelFit` (one per model, in
    the order asked), also indexable by model name, with the data and the writers."""

    def __init__(self, fits, t, R, sigma, window, d, space, slope, windows, label="", meta=None,
                 head_to_head=None, caveats=()):
        super().__init__(fits)
        self.head_to_head: HeadToHead | None = head_to_head
        self.caveats: list[str] = list(caveats)
        self.fits = list(fits)
        self.t, self.R, self.sigma = t, R, sigma
        self.window = window
        self.d = d
        self.space = space
        self.local_slope: LocalSlope = slope
        self.proposed_windows: list[Window] = windows
        self.label = label
        self.meta = dict(meta or {})
        finite = [f.aic for f in self.fits if math.isfinite(f.aic)]
        if finite:
            amin = min(finite)
            bmin = min(f.bic for f in self.fits if math.isfinite(f.bic))
            rel = np.array([math.exp(-0.5 * (f.aic - amin)) if math.isfinite(f.aic) else 0.0
                            for f in self.fits])
            rel = rel / rel.sum()
            for f, wgt in zip(self.fits, rel):
                f.delta_aic = f.aic - amin
                f.delta_bic = f.bic - bmin
                f.akaike_weight = float(wgt)

    def __getitem__(self, key):
        if isinstance(key, str):
            for f in self.fits:
                if f.name == key:
                    return f
            raise KeyError(f"no model {key!r} in this comparison; have "
                           f"{', '.join(f.name for f in self.fits)}")
        return super().__getitem__(key)

    @property
    def names(self):
        return [f.name for f in self.fits]

    @property
    def best(self) -> ModelFit:
        """The model with the lowest AIC (whether or not it fits: see :attr:`verdict`)."""
        return min(self.fits, key=lambda f: f.aic)

    @property
    def verdict(self) -> Verdict:
        """The model the data prefer, or none when no model fits (:class:`Verdict`)."""
        return _verdict(self.fits, self.proposed_windows)

    # ------------------------------------------------------------------ output
    def table(self) -> str:
        """A plain-text table for the terminal."""
        lo, hi = self.window
        head = [f"{self.label or 'curve'}: {self.t.size} points, t in "
                f"[{self.t[0]:.4g}, {self.t[-1]:.4g}], window "
                f"{'all' if lo <= 0 and not math.isfinite(hi) else f'{lo:.4g}:{hi:.4g}'}, d = {self.d:g}, "
                f"fit in {'ln R' if self.space == 'log' else 'R'}, "
                f"{'weighted by sigma_R' if self.sigma is not None else 'unweighted'}"]
        rows = [("model", "n", "k", "chi2_red", "AIC", "dAIC", "BIC", "dBIC", "w_AIC",
                 "parameters (value +- 1 sigma)")]
        for f in self.fits:
            ps = ", ".join(_fmt_param(k, v, e, k in f.fixed) for k, (v, e) in f.params.items())
            rows.append((f.name, str(f.ndata), str(f.nvarys), f"{f.redchi:.3g}",
                         f"{f.aic:.2f}", f"{f.delta_aic:.2f}", f"{f.bic:.2f}",
                         f"{f.delta_bic:.2f}", f"{f.akaike_weight:.3f}", ps))
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        lines = head + ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
        lines.insert(2, "  ".join("-" * w for w in widths))
        for f in self.fits:
            extra = []
            if f.correl:
                extra.append("correlations " + ", ".join(
                    f"{a}/{b} {r:+.3f}" for (a, b), r in f.correl.items()))
            extra += [("WARNING " + w) if w.startswith("unidentified") else w
                      for w in f.warnings]
            if not f.success:
                extra.append(f"minimiser: {f.message}")
            if f.gof is not None:
                extra.append(("fits: " if f.fits else "does not fit, ") + f.gof.reason)
            lines += [f"  {f.name}: {e}" for e in extra]
        lines += [f"  caveat: {c}" for c in self.caveats]
        lines.append(f"  verdict: {self.verdict.text}")
        if self.head_to_head is not None:
            lines.append(f"  {self.head_to_head.text}")
        ls = self.local_slope
        if ls.slope.size:
            lines.append(f"  local slope d ln R/d ln t ({ls.width:.2g}-decade windows"
                         + (f"; {ls.note}" if ls.note else "") + "): " + ", ".join(
                f"{tt:.3g}: {s:.3f}+-{e:.3f}" for tt, s, e in
                zip(ls.t[::2], ls.slope[::2], ls.err[::2])))
        else:
            lines.append(f"  local slope d ln R/d ln t: not computed ({ls.note})")
        if self.proposed_windows:
            lines.append("  proposed windows: " + "; ".join(
                f"{w.label} {w.spec}" for w in self.proposed_windows))
        return "\n".join(lines)

    def summary(self) -> dict:
        """A small JSON-able summary (no per-point arrays)."""
        return {
            "label": self.label, "n": int(self.t.size), "window": list(self.window),
            "d": self.d, "best": self.best.name, "verdict": self.verdict.to_dict(),
            "head_to_head": None if self.head_to_head is None else
            self.head_to_head.to_dict(), "caveats": self.caveats,
            "models": {f.name: {"aic": f.aic, "bic": f.bic, "redchi": f.redchi,
                                "delta_aic": f.delta_aic,
                                "params": {k: list(v) for k, v in f.params.items()}}
                       for f in self.fits},
        }

    def to_dict(self) -> dict:
        lo, hi = self.window
        return {
            "label": self.label, "meta": self.meta, "d": self.d, "space": self.space,
            "window": {"t_min": lo, "t_max": hi if math.isfinite(hi) else None},
            "data": {"t": self.t.tolist(), "R": self.R.tolist(),
                     "sigma_R": None if self.sigma is None else self.sigma.tolist()},
            "best_by_aic": self.best.name,
            "verdict": self.verdict.to_dict(),
            "head_to_head": None if self.head_to_head is None else
            self.head_to_head.to_dict(),
            "caveats": self.caveats,
            "models": [f.to_dict() for f in self.fits],
            "local_slope": self.local_slope.to_dict(),
            "proposed_windows": [w.to_dict() for w in self.proposed_windows],
            "conventions": ("AIC = chi2 + 2k with sigma given, n ln(chi2/n) + 2k without; "
                            "k = number of varying parameters"),
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1, allow_nan=False, default=_json_default)

    def to_csv(self) -> str:
        """Long-format CSV: one row per (model, parameter) with the model's statistics."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["dataset", "model", "ndata", "nvarys", "chisqr", "redchi", "aic", "bic",
                    "delta_aic", "delta_bic", "akaike_weight", "parameter", "value", "stderr",
                    "fixed"])
        for f in self.fits:
            for k, (v, e) in f.params.items():
                w.writerow([self.label, f.name, f.ndata, f.nvarys, f"{f.chisqr:.10g}",
                            f"{f.redchi:.10g}", f"{f.aic:.10g}", f"{f.bic:.10g}",
                            f"{f.delta_aic:.10g}", f"{f.delta_bic:.10g}",
                            f"{f.akaike_weight:.6g}", k, f"{v:.10g}", f"{e:.10g}",
                            int(k in f.fixed)])
        return buf.getvalue()

    def check_target(self, out_dir, stem=None, force=False) -> None:
        """Before writing: the files can be written, and existing ones are either the
        same fit (its CSV and JSON identical to this one's: the same data, models and
        window give the same numbers, so a refit replaces nothing of value, figure
        included) or replaced only with `force`. Raises OutputError naming the file."""
        out = Path(out_dir)
        stem = stem or _slug(self.label or "curve")
        texts = {"csv": self.to_csv(), "json": self.to_json()}
        for ext in ("csv", "json", "png", "pdf"):
            check_writable(out / f"{stem}.{ext}", "fit output")
        if force:
            return
        for ext, text in texts.items():
            p = out / f"{stem}.{ext}"
            if p.exists() and p.read_text() != text:
                raise OutputError(f"{p} holds another fit (other data, models or window); "
                                  "pass --force to replace it, or choose another -o")

    def write(self, out_dir, stem=None, figure=True, force=True) -> dict[str, Path]:
        """Write <stem>.csv, <stem>.json and (figure=True) <stem>.png/.pdf into out_dir.
        With force=False an existing different fit is kept (:meth:`check_target`)."""
        out = Path(out_dir)
        if not force:
            self.check_target(out, stem, force=False)
        out.mkdir(parents=True, exist_ok=True)
        stem = stem or _slug(self.label or "curve")
        paths = {"csv": out / f"{stem}.csv", "json": out / f"{stem}.json"}
        atomic_write_text(paths["csv"], self.to_csv())
        atomic_write_text(paths["json"], self.to_json())
        if figure:
            from .plotting import save_comparison_figure

            paths.update(save_comparison_figure(self, out / stem))
        return paths


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o).__name__)


def unique_stem(label, used: set) -> str:
    """A file stem for `label` not yet in `used` (then added): two curves of one run
    never write the same files (the second gets "-2", ...)."""
    stem = _slug(label)
    k = 1
    cand = stem
    while cand in used:
        k += 1
        cand = f"{stem}-{k}"
    used.add(cand)
    return cand


def _fmt_param(k, v, e, fixed):
    if fixed:
        return f"{k}={v:.4g} (fixed)"
    if not math.isfinite(e):
        return f"{k}={v:.4g} +- ?"
    return f"{k}={v:.4g}+-{e:.2g}"


def realisations_of(meta) -> int | None:
    """The number of realisations a curve's sigma_R rests on, from its sidecar
    (``method.realisations``, as ``shock export`` writes it, or ``realisations``);
    None when the sidecar does not say."""
    meta = meta or {}
    n = (meta.get("method") or {}).get("realisations", meta.get("realisations"))
    try:
        return None if n is None else int(n)
    except (TypeError, ValueError):
        return None


def compare_models(t, R, sigma=None, models=("bck", "power13", "power"), window=None, d=2,
                   space="log", lam=None, label="", meta=None, slope_width=None,
                   realisations=None, head_to_head=True):
    """Fit several models to the same curve and window and compare them.

    Parameters
    ----------
    t, R : times and radii (positive, finite, t strictly increasing).
    sigma : optional 1-sigma errors of R (scalar or one per point); weights the fit.
    models : registry names (see ``fitting.MODELS``) or a comma-separated string.
    window : None (all data), ``(t_min, t_max)``, ``"t_min:t_max"`` or ``"auto"`` (the
        widest power-law window of :func:`fitting.propose_windows`).
    d : dimension (BCK's exponent d/2, the exponents 1/(d+1) and 2/(d+2)).
    space : "log" (fit ln R, default) or "linear".
    lam : Lambda for the ``ambient`` model.
    label, meta : the curve's name and sidecar metadata (units, source, ...).
    slope_width : width of the local-slope windows in decades; None (default) adapts it
        to the sampling (:func:`fitting.local_slope`).
    realisations : how many realisations sigma is the standard error of (default: from
        ``meta``, see :func:`realisations_of`); with fewer than 5 a caveat is added and
        chi^2 is not tested (sigma is itself too uncertain).
    head_to_head : also fit BCK against t^{1/(d+1)} on the proposed windows
        (:class:`HeadToHead`).

    Returns a :class:`Comparison` (a sequence of :class:`ModelFit` with ``.name``, ``.aic``,
    ``.bic``, ``.redchi``, ``.params`` name -> (value, stderr), ``.gof``,
    ``.unidentified``, ...) with its :attr:`Comparison.verdict`.
    """
    t, R, sigma = check_curve(t, R, sigma)
    if isinstance(models, str):
        models = [m.strip() for m in models.split(",") if m.strip()]
    models = list(models)
    if not models:
        raise InputError("models is empty; choose from " + ", ".join(MODELS))
    for m in models:
        if isinstance(m, str) and m not in MODELS:
            raise InputError(f"unknown model {m!r}; choose from {', '.join(MODELS)}")
    windows = propose_windows(t, R, sigma)
    if isinstance(window, str) and window.strip().lower() == "auto":
        pl = [w for w in windows if w.label == "power-law"]
        window = (pl[0].t_min, pl[0].t_max) if pl else None
    lo, hi = parse_window(window)
    n_real = realisations if realisations is not None else realisations_of(meta)
    caveats = []
    test_chi2 = sigma is not None
    if sigma is not None and n_real is not None and n_real < MIN_REALISATIONS:
        test_chi2 = False
        caveats.append(
            f"sigma_R is the standard error of {n_real} realisation"
            f"{'s' if n_real != 1 else ''} (< {MIN_REALISATIONS}): each sigma is itself "
            f"uncertain by about {1 / math.sqrt(2 * max(n_real - 1, 1)):.0%}, so the "
            "weights, chi2 and the parameter errors are rough; chi2 is not tested")
    fits = [fit_model(m, t, R, sigma, window=(lo, hi), d=d, space=space, lam=lam,
                      _checked=True, test_chi2=test_chi2) for m in models]
    slope = local_slope(t, R, sigma, width=slope_width)
    h2h = _head_to_head(t, R, sigma, windows, d, space, test_chi2) if head_to_head else None
    return Comparison(fits, t, R, sigma, (lo, hi), d, space, slope, windows, label=label,
                      meta=meta, head_to_head=h2h, caveats=caveats)
