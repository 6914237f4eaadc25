"""Snapshot figures (paper Figs. 1 and 6): shared drawing and data layout."""
from __future__ import annotations

import numpy as np

from ..style import PERIODIC_NOTE, new_figure, tex_number


def pack(snaps, highlight):
    """Figure arrays of snapshots: snap{i}_t, snap{i}_x (N, 2), snap{i}_hi (bool)."""
    out = {}
    for i, (s, h) in enumerate(zip(snaps, highlight)):
        out[f"snap{i}_t"] = np.array(s.t)
        out[f"snap{i}_x"] = s.positions
        out[f"snap{i}_hi"] = h
    return out


def unpack(arrays):
    snaps = []
    i = 0
    while f"snap{i}_t" in arrays:
        snaps.append((float(arrays[f"snap{i}_t"]), arrays[f"snap{i}_x"],
                      arrays[f"snap{i}_hi"].astype(bool)))
        i += 1
    return snaps


def csv_columns(arrays):
    snaps = unpack(arrays)
    return {"t": np.concatenate([np.full(len(x), t) for t, x, _ in snaps]),
            "x": np.concatenate([x[:, 0] for _, x, _ in snaps]),
            "y": np.concatenate([x[:, 1] for _, x, _ in snaps]),
            "highlight": np.concatenate([h.astype(float) for _, _, h in snaps])}


def draw(arrays, info, ax=None):
    """A grid of snapshots: highlighted particles red, the others green, axes in
    diameters, a legend naming the colours."""
    snaps = unpack(arrays)
    box = info["box"]
    ratio = info["front_over_box"]
    n = len(snaps)
    if ax is None:
        ncol = 2 if n > 1 else 1
        nrow = int(np.ceil(n / ncol))
        fig, axes = new_figure(nrow, ncol, figsize=(3.3 * ncol, 3.4 * nrow))
        axes = axes.ravel()
    else:
        axes = np.ravel(ax)
        fig = axes[0].figure
    for i, a in enumerate(axes):
        if i >= n:
            a.set_axis_off()
            continue
        t, x, hi = snaps[i]
        s = max(0.05, 2000.0 / max(len(x), 1) * 0.3)
        a.scatter(x[~hi, 0], x[~hi, 1], s=s, c="green", lw=0, rasterized=True,
                  label=info["labels"][0])
        a.scatter(x[hi, 0], x[hi, 1], s=s, c="red", lw=0, rasterized=True,
                  label=info["labels"][1])
        a.set_xlim(0, box)
        a.set_ylim(0, box)
        a.set_aspect("equal")
        a.set_xlabel(r"$x$ (diameters)", fontsize=7)
        a.set_ylabel(r"$y$ (diameters)", fontsize=7)
        title = f"({'abcdefgh'[i]}) $t = {tex_number(t)}\\,t_c$"
        if ratio[i] is not None and ratio[i] > info["periodic_fraction"]:
            title += f"\n{PERIODIC_NOTE}"
        a.set_title(title, fontsize=8)
        a.tick_params(labelsize=6)
        if i == 0:
            a.legend(fontsize=6, markerscale=8, loc="upper right", framealpha=0.8)
    return fig
