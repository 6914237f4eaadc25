"""What the figures beyond the paper share: clean windows, local exponents of an
ensemble with errors from the spread between realisations, and their drawing."""
from __future__ import annotations

import numpy as np

import fitting
from shockbase.errors import InputError
from sim.observables import BUDGET_FIELDS

from ..figure import PERIODIC_FRACTION, fmt
from ..style import log_axes, tex

PER_DECADE = 2          # local exponents per half decade
DELTA_FACTOR = 3.0   # where beta starts to rise at delta = 1e-4 (see docs/asymptotics.md)
# while the front moves faster than this many delta, the floor does not move beta: set
# from the viscoelastic runs at delta = 1e-5 and 1e-6 on the same packings, which agree
# above it and part below (docs/asymptotics.md, "2D", the stall and the floor)
FLOOR_FREE = 100.0
# the momentum budget's four terms (sim.observables.BUDGET_FIELDS): flights and
# collisions, in the core and in the shell
BUDGET_TERMS = ("flight_core", "flight_shell", "collision_core", "collision_shell")


def viscoelastic(delta: float) -> dict:
    """A variant's scene changes for viscoelastic particles (r = the scene's restitution
    at the impact speed v0, sim.effects) with an elastic floor at `delta`."""
    return {"delta": delta, "effects": {"viscoelastic": {"v_ref": 1.0}}}


def decay_row(d, template, c1_ref=None):
    """A decay test `d` (from :func:`decay`, or None) as report text: `template`
    (str.format) filled with c1 (formatted "c1 ± error"), z_const, chi2_const, z_log,
    chi2_log, dof and, given c1_ref, z_ref = (c1 - c1_ref) / its error; None for None."""
    if d is None:
        return None
    z_ref = None if c1_ref is None else (d.c1 - c1_ref) / d.c1_err
    return template.format(c1=fmt(d.c1, d.c1_err), z_const=d.z_const,
                           chi2_const=d.chi2_const, z_log=d.z_log, chi2_log=d.chi2_log,
                           dof=d.dof, z_ref=z_ref)


def budget_shares(B, i0, i1, fields) -> np.ndarray:
    """Per run, the share of the growth of P from sample i0 to sample i1 that each of the
    momentum budget's `fields` (sim.observables.BUDGET_FIELDS) makes: an array (runs,
    len(fields)). `B`: the stacked budget (runs, samples, BUDGET_FIELDS), P first."""
    dP = B[:, i1, 0] - B[:, i0, 0]
    j = [BUDGET_FIELDS.index(f) for f in fields]
    return (B[:, i1, j] - B[:, i0, j]) / dP[:, None]


def decay(b, window):
    """fitting.decay_test (1/beta = c0 + c1 ln t) of the local exponents `b` (from
    :func:`exponents`) in the windows `window` (a mask); None when fewer than three of
    them are positive."""
    try:
        return fitting.decay_test(b.t[window], b.slope[window], b.err[window])
    except InputError:
        return None


def front_speed_over_delta(ens):
    """The front's speed dR_front/dt (ensemble mean, velocity units of the scene) over
    delta at each sample; None without delta or a front radius."""
    if ens.scene.delta <= 0 or "radius_front" not in ens.scene.observables:
        return None
    t = ens.t * ens.runs[0].meta["t_c_engine_units"]
    return np.gradient(ens.mean("radius_front"), t) / ens.scene.delta


def delta_crossover_time(ens):
    """The first sample time (t_c) at which the front's speed falls below DELTA_FACTOR *
    delta: from then on the shell's collisions, whose normal speeds are of the order of
    the front's, fall under the delta rule and are elastic (calibrated in 2D; in 3D the
    crossover begins earlier, near 9 delta, see docs/asymptotics.md). None if never
    reached (or no delta)."""
    v = front_speed_over_delta(ens)
    if v is None:
        return None
    hit = np.flatnonzero((v < DELTA_FACTOR) & (ens.t > 10.0))
    return float(ens.t[hit[0]]) if hit.size else None


def nearest_sample(t, x) -> int:
    """Index of the sample time in `t` nearest to x on a log scale."""
    return int(np.argmin(np.abs(np.log(t / x))))


def change_over(ens, names, lo, hi) -> tuple:
    """How much the ensemble means of the observables `names` grow from the sample
    nearest t = lo to the one nearest hi (t in t_c)."""
    i, j = nearest_sample(ens.t, lo), nearest_sample(ens.t, hi)
    return tuple(float(ens.mean(q)[j] - ens.mean(q)[i]) for q in names)


def floor_by_window(ens, b):
    """At the centre of each window of the local exponents `b` (from :func:`exponents`):
    the front's speed over delta (:func:`front_speed_over_delta`) and the share of the
    window's collisions that fell under the delta rule (ensemble means; the observables
    `collisions` and `delta_rule`). A list of (t in t_c, speed / delta, share); empty
    without delta or those observables."""
    v = front_speed_over_delta(ens)
    names = set(ens.scene.observables)
    if v is None or not {"collisions", "delta_rule"} <= names:
        return []
    t = ens.t
    coll, floor = ens.mean("collisions"), ens.mean("delta_rule")
    rows = []
    for tc, lo, hi in zip(b.t, b.lo, b.hi):
        i, j, k = (nearest_sample(t, x) for x in (lo, hi, tc))
        n = coll[j] - coll[i]
        rows.append((float(tc), float(v[k]), float((floor[j] - floor[i]) / n) if n > 0
                     else float("nan")))
    return rows


def report_floor(numbers: dict, label: str, ens, b, t_min: float) -> None:
    """Add the report row of :func:`floor_by_window` (windows centred from t_min on)
    under `label`; nothing without delta or the observables."""
    rows = [r for r in floor_by_window(ens, b) if r[0] >= t_min]
    if rows:
        numbers[f"{label}: per half decade from {t_min:g} t_c: the front's speed over "
                "delta, the share of the collisions under the delta rule"] = "; ".join(
            f"{t:.2g}: {v:.3g}, {share:.3f}" for t, v, share in rows)


def floor_free(ens, b):
    """A mask over the windows of `b` (from :func:`exponents`): True where the front's
    speed at the window's end still exceeds FLOOR_FREE delta; all True without delta."""
    v = front_speed_over_delta(ens)
    if v is None:
        return np.ones(len(b.t), bool)
    at_end = np.interp(np.log(b.hi), np.log(ens.t), v)
    return at_end > FLOOR_FREE


def report_delta_crossover(numbers: dict, label: str, ens):
    """Add the report row of t_delta (delta_crossover_time) under `label`; returns it."""
    t_delta = delta_crossover_time(ens)
    numbers[f"{label}: t_delta, where the front's speed falls below {DELTA_FACTOR:g} "
            "delta"] = "not reached" if t_delta is None else f"{t_delta:.3g} t_c"
    return t_delta


def all_runs_clean_end(ens) -> float:
    """The last sample time before any run's front (radius_front, else radius) passes
    PERIODIC_FRACTION of the box: the end of the window every run is clean in (unlike
    paper.figure.clean_end, which cuts at the ensemble-mean front's crossing)."""
    name = "radius_front" if "radius_front" in ens.scene.observables else "radius"
    fronts = ens.stack(name)
    t = ens.t
    ends = []
    for f in fronts:
        bad = np.flatnonzero(f > PERIODIC_FRACTION * ens.scene.box)
        ends.append(t[bad[0] - 1] if bad.size and bad[0] > 0 else (t[0] if bad.size else t[-1]))
    return float(min(ends))


def exponents(ens, name, t_min, t_max):
    """Local exponents of observable `name` per half decade in [t_min, t_max]."""
    return fitting.ensemble_local_exponents(ens.t, ens.stack(name), per_decade=PER_DECADE,
                                            t_min=t_min, t_max=t_max)


def pack(prefix, sl):
    return {f"{prefix}_t": sl.t, f"{prefix}_slope": sl.slope, f"{prefix}_err": sl.err}


def slope_columns(figure, data):
    """A figure's CSV columns: its local exponents (arrays alpha*, beta*)."""
    return {k: v for k, v in data.arrays.items() if k.startswith(("alpha", "beta"))}


# curves closer than this many of their smallest error bar, or this share of the panel's
# range (a marker is about 1 % of it), hide each other
COINCIDE = 0.25
COINCIDE_SPAN = 0.01


def coincides_with(A, curves, prefix, i):
    """The label of the first curve before curves[i] whose local exponents `prefix` lie on
    those of curves[i] (same windows, every difference below COINCIDE times the smallest
    error bar of either or COINCIDE_SPAN of the range of all the curves: drawn, one would
    hide the other), or None."""
    drawn = [np.asarray(A[f"{prefix}_{c['key']}_slope"]) for c in curves
             if f"{prefix}_{c['key']}_slope" in A]
    drawn = np.concatenate(drawn) if drawn else np.zeros(1)
    drawn = drawn[np.isfinite(drawn)]
    span = COINCIDE_SPAN * np.ptp(drawn) if drawn.size else 0.0
    k = f"{prefix}_{curves[i]['key']}"
    for c in curves[:i]:
        o = f"{prefix}_{c['key']}"
        if f"{o}_t" not in A or len(A[f"{o}_t"]) != len(A[f"{k}_t"]) or \
                not np.allclose(A[f"{o}_t"], A[f"{k}_t"]):
            continue
        err = np.concatenate([A[f"{k}_err"], A[f"{o}_err"]])
        err = err[np.isfinite(err)]
        tol = max(COINCIDE * err.min() if err.size else 0.0, span)
        if len(A[f"{k}_t"]) and np.all(np.abs(A[f"{o}_slope"] - A[f"{k}_slope"]) <= tol):
            return c["label"]
    return None


def draw_slopes(ax, A, curves, prefix, colors, guides, ylabel):
    """Local exponents with error bars, one curve per variant (labels as mathtext), and
    horizontal guides [(value, label, colour)]. A curve that lies on an earlier one
    (:func:`coincides_with`) is drawn dashed with open markers, and its legend entry says
    so."""
    for i, c in enumerate(curves):
        k = f"{prefix}_{c['key']}"
        if f"{k}_t" not in A or not len(A[f"{k}_t"]):
            continue
        label, style = tex(c["label"]), {"fmt": "o-"}
        same = coincides_with(A, curves, prefix, i)
        if same is not None:
            label += f" (on {tex(same)}: they coincide)"
            style = {"fmt": "s--", "mfc": "none", "zorder": 3}
        ax.errorbar(A[f"{k}_t"], A[f"{k}_slope"], yerr=A[f"{k}_err"], ms=3,
                    lw=1, capsize=2, color=colors[i % len(colors)], label=label, **style)
    for value, label, color in guides:
        ax.axhline(value, color=color, lw=1, ls="--", label=label)
    log_axes(ax, "x")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=6, frameon=False)


def fmt_slopes(sl, every=1):
    """'t: a ± e' for each window (for report rows)."""
    return "; ".join(f"{t:.2g}: {a:.3f} ± {e:.3f}" for t, a, e in
                     zip(sl.t[::every], sl.slope[::every], sl.err[::every]))
