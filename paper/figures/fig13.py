"""Beyond the paper: the elastic blast (r = 1) as a control, in 2D and 3D. Exact
scaling (Taylor - von Neumann - Sedov; Antal, Krapivsky & Redner, PRE 78, 030301,
2008): R = xi (E t^2 / rho)^(1/(d+2)), moving particles ~ t^(2d/(d+2)), collisions ~
t^(2(d+1)/(d+2)); E the injected kinetic energy (2 in 2D, 3 in 3D: 2d particles at
v0 = 1), rho = m n. The prefactor of the front against a hydrodynamic estimate in both
dimensions (:func:`theory.sedov.blast_prefactor` at the scene's packing fraction: the
self-similar Euler solution with the Henderson (disks) / Carnahan-Starling (spheres)
equation of state, our own calculation, not a published number: xi = 1.583 in 2D and
1.505 in 3D at packing fraction 0.2), and the radial profiles of density, velocity and
temperature."""
from __future__ import annotations

import math

import numpy as np

from theory.sedov import blast_prefactor, blast_profile

from ..figure import Figure, FigureData, Variant, fmt
from ..scales import bundled_scene
from ..style import COLORS, T_LABEL, axes_for, log_axes
from . import _late

# At the quick scale the 3D blast also records the momentum budget, which only books
# (the trajectory is the same bit for bit), so that it runs on the kernel figure 12
# compiles: one kernel configuration fewer to compile in `shock demo`.
_QUICK_3D_OBSERVABLES = bundled_scene("elastic_blast").observables + ("momentum_budget",)


def exact(d):
    return {"R": 2.0 / (d + 2), "moving": 2.0 * d / (d + 2), "collisions":
            2.0 * (d + 1) / (d + 2)}


class ElasticBlastFigure(Figure):
    number = 13
    paper_number = None
    paper_scene = False
    bundled = True
    name = "fig13_elastic_blast"
    title = "beyond the paper: the elastic blast as a control"
    claim = ("(the paper cites the elastic scaling R ~ t^(2/(d+2))) exponents of R, of the "
             "moving particles and of the collisions against the exact ones, and the "
             "prefactor xi")
    scene = "elastic_blast"
    variants = (
        Variant("2D", paper={"box": 2000.0, "t_end": 3e4, "seeds": (1, 2, 3),
                             "n_samples": 37}, key="d=2"),
        Variant("3D", {"dim": 3, "box": 40.0, "t_end": 100.0, "n_samples": 17},
                quick={"observables": _QUICK_3D_OBSERVABLES},
                # a decade longer than L = 120 allows, the front below 0.4 L to 1e4
                # t_c (sizes and costs: docs/asymptotics.md, "The elastic blast" and
                # "Cost")
                paper={"box": 280.0, "t_end": 1e4, "seeds": (1, 2, 3), "n_samples": 33},
                key="d=3"),
    )

    def compute(self, ctx):
        arrays, numbers, curves = {}, {}, []
        for v, scene in self.scenes(ctx.scale):
            ens = self.ensemble(ctx, v, scene)
            d = scene.dim
            t_end = _late.all_runs_clean_end(ens)
            k = v.key
            lab = (f"{v.label} (L = {scene.box:g}, {len(ens.runs)} runs, clean to "
                   f"{t_end:.2g} t_c)")
            ex = exact(d)
            xi_hydro = blast_prefactor(d, scene.phi)
            for obs in ("radius", "radius_front", "moving", "collisions"):
                sl = _late.exponents(ens, obs, 10.0, t_end)
                arrays.update(_late.pack(f"{obs}_{k}", sl))
                want = ex["R" if obs.startswith("radius") else obs]
                late = sl.t >= 30.0
                if late.any():
                    numbers[f"{lab}: exponent of {obs} (exact {want:.4g}), last half "
                            "decades"] = ", ".join(fmt(a, e) for a, e in
                                                   zip(sl.slope[late][-3:], sl.err[late][-3:]))
            # prefactor xi = R / (E t^2 / rho)^(1/(d+2)), t in engine units
            n = ens.runs[0].meta["n_particles"]
            t_c = ens.runs[0].meta["t_c_engine_units"]
            E = 0.5 * 2 * d * scene.v0 ** 2
            rho = n / scene.box ** d
            scale = (E * (ens.t * t_c) ** 2 / rho) ** (1.0 / (d + 2))
            xi_f = ens.stack("radius_front") / scale
            xi_m = ens.stack("radius") / scale
            # xi(t) relaxes for decades (docs/asymptotics.md, "The elastic blast"): its
            # last decade
            ok = (ens.t >= t_end / 10.0) & (ens.t <= t_end)
            j = int(np.searchsorted(ens.t, t_end, side="right")) - 1   # last clean sample
            arrays.update({f"t_{k}": ens.t, f"xi_front_{k}": xi_f.mean(axis=0),
                           f"xi_mean_{k}": xi_m.mean(axis=0)})
            if ok.any():
                xf = xi_f[:, ok].mean(axis=1)
                xm = xi_m[:, ok].mean(axis=1)
                se = lambda a: a.std(ddof=1) / math.sqrt(len(a)) if len(a) > 1 else np.nan  # noqa: E731
                xl = xi_f[:, j]
                txt = (f"front {fmt(xf.mean(), se(xf))}, mean radius {fmt(xm.mean(), se(xm))}"
                       f" (mean over t in [{t_end / 10:.2g}, {t_end:.2g}] t_c); front at "
                       f"t = {ens.t[j]:.2g}: {fmt(xl.mean(), se(xl))}")
                txt += (f"; hydrodynamic estimate for the shock {xi_hydro:.4f} (our "
                        f"calculation, phi = {scene.phi:g}): front / estimate = "
                        f"{xf.mean() / xi_hydro:.3f} (last decade), {xl.mean() / xi_hydro:.3f} "
                        "(last sample)")
                numbers[f"{lab}: prefactor xi of R = xi (E t^2 / rho)^(1/(d+2))"] = txt
            # profiles at the last clean sample
            prof = ens.stack("radial_profile")[:, j].mean(axis=0)
            arrays[f"profile_{k}"] = prof
            peak = int(np.argmax(prof[0]))
            hydro = blast_profile(d, scene.phi, n=160)
            arrays[f"hydro_x_{k}"] = np.asarray(hydro.x)
            arrays[f"hydro_density_{k}"] = np.asarray(hydro.density)
            arrays[f"hydro_velocity_{k}"] = np.asarray(hydro.velocity) / np.max(hydro.velocity)
            numbers[f"{lab}: profile at t = {ens.t[j]:.3g}: density peak / mean density, "
                    "at r / R_front; centre density; hydrodynamic solution (ours): "
                    "density just behind the shock, at r / R = 0.5"] = (
                f"{prof[0][peak]:.2f} at {(peak + 0.5) * 1.6 / prof.shape[1]:.2f}; "
                f"{prof[0][0]:.3f}; {hydro.compression:.3f}, "
                f"{float(np.interp(0.5, hydro.x, hydro.density)):.3f}")
            curves.append({"label": v.label, "key": k, "dim": d, "t_clean": t_end,
                           "t_profile": float(ens.t[j]), "xi_hydro": xi_hydro})
        info = {"curves": curves, "csv_comment": "elastic blast: local exponents per half "
                "decade, prefactor xi, profiles (density/n0, u_r, T) in r/R_front"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def csv_columns(self, data):
        return {k: v for k, v in data.arrays.items() if not k.startswith(("profile", "hydro"))}

    def draw(self, data, ax=None):
        fig, axes = axes_for(ax, 1, 3, figsize=(13, 4))
        A, cs = data.arrays, data.info["curves"]
        ax1, ax2, ax3 = axes
        for i, c in enumerate(cs):
            k, d = c["key"], c["dim"]
            ex = exact(d)
            for obs, ls in (("radius", "-"), ("moving", "--"), ("collisions", ":")):
                p = f"{obs}_{k}"
                if len(A[f"{p}_t"]):
                    ax1.errorbar(A[f"{p}_t"], A[f"{p}_slope"], yerr=A[f"{p}_err"], fmt="o",
                                 ls=ls, ms=3, lw=1, color=COLORS[i],
                                 label=f"{c['label']}: {obs}")
                ax1.axhline(ex["R" if obs == "radius" else obs], color=COLORS[i], lw=0.6,
                            ls=ls)
            ax2.plot(A[f"t_{k}"], A[f"xi_front_{k}"], "-", color=COLORS[i],
                     label=f"{c['label']}: front")
            ax2.plot(A[f"t_{k}"], A[f"xi_mean_{k}"], "--", color=COLORS[i],
                     label=f"{c['label']}: mean radius")
            prof = A[f"profile_{k}"]
            x = (np.arange(prof.shape[1]) + 0.5) * 1.6 / prof.shape[1]
            ax3.plot(x, prof[0], "-", color=COLORS[i], label=f"{c['label']}: density / n0")
            u = prof[1] / max(np.max(np.abs(prof[1])), 1e-300)
            Tn = prof[2] / max(np.max(prof[2]), 1e-300)
            ax3.plot(x, u, "--", color=COLORS[i], label=r"$u_r$ / max")
            ax3.plot(x, Tn, ":", color=COLORS[i], label="T / max")
            if f"hydro_x_{k}" in A:                 # absent in data saved before it was added
                ax3.plot(A[f"hydro_x_{k}"], A[f"hydro_density_{k}"], "-", lw=0.6,
                         color="0.4", label="hydrodynamic (ours): density, r / R")
                ax3.plot(A[f"hydro_x_{k}"], A[f"hydro_velocity_{k}"], "--", lw=0.6,
                         color="0.4", label=r"hydrodynamic: $u_r$ / max")
            if c.get("xi_hydro") is not None:      # absent in data saved before it was added
                ax2.axhline(c["xi_hydro"], color=COLORS[i], lw=0.8, ls="-.",
                            label=f"{c['label']}: hydrodynamic (ours)")
        log_axes(ax1, "x")
        ax1.set_xlabel(T_LABEL)
        ax1.set_ylabel("local exponent (lines: exact)")
        ax1.legend(fontsize=5, frameon=False, ncol=2)
        log_axes(ax2, "x")
        ax2.set_xlabel(T_LABEL)
        ax2.set_ylabel(r"$\xi = R\,/\,(E t^2/\rho)^{1/(d+2)}$")
        ax2.legend(fontsize=6, frameon=False)
        ax3.set_xlabel(r"$r\,/\,R_{front}$")
        ax3.set_ylabel("profile")
        ax3.legend(fontsize=5, frameon=False, ncol=2)
        return fig


FIGURE = ElasticBlastFigure()
