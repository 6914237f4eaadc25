"""Paper Fig. 6 (snapshots with ambient temperature): I (red) and E (green) particles at
Lambda = 1/800; the rim grows, then blurs once its speed falls to the thermal speed."""
from __future__ import annotations

import numpy as np

from ..figure import PERIODIC_FRACTION, Figure, FigureData, Variant
from . import _snapshots


class AmbientSnapshotsFigure(Figure):
    number = 6
    paper_number = 6
    name = "fig6_ambient_snapshots"
    title = "ambient snapshots, Lambda = 1/800"
    claim = ("Lambda = 1/800: the sharp rim of I particles grows, then blurs as its speed "
             "falls to the thermal speed, until the empty region vanishes")
    scene = "fig_6"
    paper = {"n_samples": 31}
    variants = (Variant("Lambda = 1/800", paper={"seeds": (1,), "t_end": 2e5,
                                                 "n_samples": 43,
                                                 "snapshot_times": (1e3, 1e4, 4e4, 2e5)},
                        key="lambda=1over800"),)

    def compute(self, ctx):
        (v, scene), = self.scenes(ctx.scale)
        ens = self.ensemble(ctx, v, scene)
        run0 = ens.runs[0]
        box = scene.box
        lam = scene.effects["ambient"]["lam"]
        ri = dict(zip(run0.t, run0.series["radius_I"]))
        ratio = [ri.get(s.t, np.nan) / box for s in run0.snapshots]
        type_I = [s.type == 1 for s in run0.snapshots]
        numbers = {
            "Lambda": f"{lam:g} (crossover expected near t ~ Lambda^-3/2 = "
                      f"{lam ** -1.5:.3g} t_c)",
            "snapshot times": ", ".join(f"{s.t:g}" for s in run0.snapshots),
            "I particles": ", ".join(str(int(i.sum())) for i in type_I),
            "R_I/box at snapshots": ", ".join(f"{q:.2f}" for q in ratio),
        }
        info = {"box": box, "front_over_box": ratio, "periodic_fraction": PERIODIC_FRACTION,
                "labels": ["E (elastic, thermal)", "I (inelastic)"], "lam": lam,
                "csv_comment": f"snapshots of seed {scene.seeds[0]}, box {box}, Lambda "
                               f"{lam:g}; highlight 1 = type I (red)"}
        arrays = _snapshots.pack(run0.snapshots, type_I)
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        return _snapshots.draw(data.arrays, data.info, ax)

    def csv_columns(self, data):
        return _snapshots.csv_columns(data.arrays)


FIGURE = AmbientSnapshotsFigure()
