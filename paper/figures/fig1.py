"""Paper Fig. 1: moving (red) and stationary (green) particles at four times."""
from __future__ import annotations

import numpy as np

from ..figure import PERIODIC_FRACTION, Figure, FigureData, Variant
from . import _snapshots


class SnapshotsFigure(Figure):
    number = 1
    paper_number = 1
    name = "fig1_snapshots"
    title = "moving/stationary particles"
    claim = "moving particles cluster at the rim of an empty disk (r = 0.10)"
    scene = "fig_1"
    variants = (Variant("r = 0.1", key="r=0.1"),)

    def compute(self, ctx):
        (v, scene), = self.scenes(ctx.scale)
        ens = self.ensemble(ctx, v, scene)
        run0 = ens.runs[0]
        box = scene.box
        rf = dict(zip(run0.t, run0.series["radius_front"]))
        ratio = [rf.get(s.t, np.nan) / box for s in run0.snapshots]
        near = [f"{s.t:g}" for s, q in zip(run0.snapshots, ratio) if q > PERIODIC_FRACTION]
        numbers = {
            "snapshot times": ", ".join(f"{s.t:g}" for s in run0.snapshots),
            "moving particles": ", ".join(str(int(s.moving.sum())) for s in run0.snapshots),
            "R_front/box at snapshots": ", ".join(f"{q:.2f}" for q in ratio),
            "periodic": (f"front > {PERIODIC_FRACTION} box at t = {', '.join(near)}"
                         if near else "no"),
        }
        info = {"box": box, "front_over_box": ratio, "periodic_fraction": PERIODIC_FRACTION,
                "labels": ["stationary", "moving"], "seed": scene.seeds[0],
                "csv_comment": f"snapshots of seed {scene.seeds[0]}, box {box}; "
                               "highlight 1 = moving (red)"}
        arrays = _snapshots.pack(run0.snapshots, [s.moving for s in run0.snapshots])
        return FigureData(self.number, ctx.scale, arrays, numbers, info, {}, {})

    def draw(self, data, ax=None):
        return _snapshots.draw(data.arrays, data.info, ax)

    def csv_columns(self, data):
        return _snapshots.csv_columns(data.arrays)


FIGURE = SnapshotsFigure()
