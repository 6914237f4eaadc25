"""Paper Fig. 5 (the experiment): R(t) after impacts of 4, 8 and 16 mm balls with t^(1/3)
and the late t^0.18 - here on the bundled SYNTHETIC stand-ins (the BCK measurements are
not public), plus BCK against power laws fitted to each curve. No simulation."""
from __future__ import annotations

import hashlib

import numpy as np

import fitting
from shockbase.curves import load_curves

from .. import fits
from ..figure import Figure, FigureData, slug
from ..style import COLORS, GUIDE_COLOR, axes_for, guide, loglog


def _content_hash(csv) -> str:
    """sha256 (16 hex digits) of a curve's CSV and its JSON sidecar."""
    h = hashlib.sha256()
    for p in (csv, csv.with_suffix(".json")):
        h.update(p.read_bytes() if p.exists() else b"")
    return h.hexdigest()[:16]


class ExperimentFigure(Figure):
    number = 5
    paper_number = 5
    name = "fig5_bundled_synthetic"
    title = "SYNTHETIC experiment-like data"
    claim = "experiment (here SYNTHETIC stand-ins): t^(1/3) regimes, late t^0.18 for 16 mm"
    scene = None

    def inputs(self, scale):
        """What the figure data depend on: a content hash of each bundled curve (its CSV
        and JSON sidecar), so --reuse redraws anew after any edit of a curve."""
        return {p.name: _content_hash(p) for p in fitting.bundled_datasets()
                if p.parent.name == "experiment_like"}

    def compute(self, ctx):
        curves = []
        for path in fitting.bundled_datasets():
            if path.parent.name != "experiment_like":
                continue
            for c in load_curves(path):
                curves.append(c)
        # by impact: the largest ball has the late regime (sidecar impact_diameter_mm)
        curves.sort(key=lambda c: c.meta.get("impact_diameter_mm", 0))
        arrays, numbers, info_curves = {}, {}, []
        for c in curves:
            k = slug(c.label)
            info_curves.append({"label": c.label, "key": k,
                                "impact_diameter_mm": c.meta.get("impact_diameter_mm")})
            arrays.update({f"t_{k}": c.t, f"R_{k}": c.R})
            if c.sigma is not None:
                arrays[f"sigma_{k}"] = c.sigma
        summ = fitting.compare_bundled(ctx.out / "fit", quiet=True, force=ctx.force)
        for sm in summ:
            numbers[f"{sm.get('label')}: best model by AIC"] = str(sm.get("best"))
        big = curves[-1]
        t, R, s = big.t, big.R, big.sigma
        numbers[f"{big.label} ({big.meta.get('impact_diameter_mm')} mm): late power "
                "exponent (paper 0.18)"] = fits.exponent_text(t, R, s, (t[len(t) // 3], t[-1]))
        numbers["comparison outputs"] = str(ctx.out / "fit")
        info = {"curves": info_curves, "units": big.meta.get("units", {}),
                "csv_comment": "SYNTHETIC experiment-like curves (not experimental data)"}
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        fig, (ax,) = axes_for(ax, 1, 1, figsize=(5, 4))
        A = data.arrays
        cs = data.info["curves"]
        t_all = np.concatenate([A[f"t_{c['key']}"] for c in cs])
        tt = np.geomspace(t_all.min(), t_all.max(), 50)
        for i, c in enumerate(cs):
            k = c["key"]
            t, R = A[f"t_{k}"], A[f"R_{k}"]
            ax.errorbar(t, R, yerr=A.get(f"sigma_{k}"), fmt="o", ms=2.5, color=COLORS[i],
                        elinewidth=0.5, label=c["label"])
            guide(ax, tt[tt < t[len(t) // 3] * 3], R[0], t[0], 1 / 3,
                  r"$t^{1/3}$" if i == 0 else None, color=GUIDE_COLOR["1/3"], ls="-")
        k = cs[-1]["key"]
        t, R = A[f"t_{k}"], A[f"R_{k}"]
        j = len(t) // 2
        guide(ax, tt[tt > t[j] / 3], R[j] * 1.08, t[j], 0.18, r"$t^{0.18}$",
              color=GUIDE_COLOR["0.18"], ls="-")
        loglog(ax, r"$t\,/\,t_s$ ($t_s$: time a bead takes to travel its diameter)",
               r"$R\,/\,R_s$ (bead diameters)")
        ax.set_title("SYNTHETIC experiment-like data (not the BCK measurements)", fontsize=8)
        return fig


FIGURE = ExperimentFigure()
