"""``shock export``: a result file out to other tools.

* ``.csv``: one ensemble observable as a curve for ``shock fit``
  (:func:`sim.results.export_curve`, the one curve format of :mod:`shockbase.curves`);
* ``.xyz`` / ``.extxyz``: the snapshots as extended XYZ frames, read by OVITO and by ASE
  (``ase.io.read(path, index=":")``): per particle ``species`` (always ``X``, ASE's
  dummy element), ``pos`` (diameters; z = 0 in 2D, y = z = 0 in 1D), ``radius`` (diameters: 0.5, or half of each particle's diameter with the sizes effect),
  ``moving`` (1 once set in motion) and ``type`` (0 plain or E, 1 type I of the ambient
  effect, 2 removed by hopping); per frame ``Time`` (t_c), the box as ``Lattice``
  (2D/1D: the missing sides 1 diameter), ``pbc`` and the units;
* ``.gif``: an animation of the snapshots (matplotlib's PillowWriter, no external
  tools): moving particles red, the others green (type I red and E green with the
  ambient effect), removed ones left out.

Ensemble files store the snapshots of their first run (the seed is in the metadata).
Nothing is replaced silently: an existing output with other content needs ``force``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from shockbase.errors import InputError, OutputError
from shockbase.readers import content
from shockbase.files import atomic_path, atomic_write_text, check_distinct, check_writable

from .results import export_curve, read_result, result_paths, unpack_snapshots

__all__ = ["export", "xyz_text", "write_xyz", "write_animation", "SNAPSHOT_SUFFIXES"]

SNAPSHOT_SUFFIXES = (".xyz", ".extxyz")


def export(result_path, out, observable="radius", fps=2.0, force=False,
           command=None) -> list[Path]:
    """Export `result_path` to `out` by its suffix (module docstring); returns the paths
    written."""
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".csv", ".gif") + SNAPSHOT_SUFFIXES:
        raise InputError(f"-o {out}: the suffix picks the format: .csv (a curve), .xyz or "
                         ".extxyz (snapshots), .gif (animation); got {out.suffix or 'none'!r}")
    check_writable(out, "export")
    # no output over an input: a curve's sidecar OUT.json may be the result's RUN.json
    check_distinct((out, out.with_suffix(".json") if suffix == ".csv" else None),
                   result_paths(result_path), f"-o {out}", "result's own file")
    if suffix == ".csv":
        p = export_curve(result_path, out, observable, command=command, force=force)
        return [p, p.with_suffix(".json")]
    arrays, meta = read_result(result_path)
    with content(result_path, "result file"):
        snaps = unpack_snapshots(arrays)
        for s in snaps:
            if s.positions.ndim != 2 or s.moving.shape != s.positions.shape[:1] or \
                    s.type.shape != s.positions.shape[:1]:
                raise ValueError(f"snapshot at t = {s.t:g} has positions {s.positions.shape}, "
                                 f"moving {s.moving.shape}, type {s.type.shape}")
    if not snaps:
        raise InputError(f"{result_path} holds no snapshots; give the scene snapshot_times "
                         "(times in t_c) and run it again")
    scene = meta["scene"]
    if suffix in SNAPSHOT_SUFFIXES:
        return [write_xyz(out, snaps, scene, force=force)]
    return [write_animation(out, snaps, scene, fps=fps, force=force)]


def _refuse_if_different(path: Path, new: bytes | None, force: bool) -> None:
    if force or not path.exists():
        return
    if new is not None and path.read_bytes() == new:
        return
    raise OutputError(f"{path} exists with other content; pass --force (force=True) to "
                      "replace it, or choose another output")


def xyz_text(snaps, scene) -> str:
    """Extended XYZ text of the snapshots (one frame each; module docstring)."""
    box = float(scene["box"])
    dim = int(scene["dim"])
    walls = scene.get("boundary") == "walls"
    sides = [box if k < dim else 1.0 for k in range(3)]
    lattice = " ".join(f"{sides[i] if i == j else 0:g}" for i in range(3) for j in range(3))
    pbc = " ".join("T" if (k < dim and not walls) else "F" for k in range(3))
    lines = []
    for s in snaps:
        x = np.asarray(s.positions, dtype=float).reshape(len(s.positions), -1)
        xyz = np.zeros((len(x), 3))
        xyz[:, :x.shape[1]] = x
        moving = np.asarray(s.moving, bool).astype(int)
        typ = np.asarray(s.type, int)
        radius = np.full(len(x), 0.5) if s.diameters is None else \
            0.5 * np.asarray(s.diameters, dtype=float)
        lines.append(str(len(x)))
        lines.append(f'Lattice="{lattice}" Properties=species:S:1:pos:R:3:radius:R:1:'
                     f'moving:I:1:type:I:1 Time={s.t:.10g} pbc="{pbc}" '
                     f'time_unit="t_c" length_unit="particle_diameter" '
                     f'scene="{scene["name"]}"')
        lines += [f"X {a:.7g} {b:.7g} {c:.7g} {rad:.7g} {m} {t}"
                  for (a, b, c), rad, m, t in zip(xyz, radius, moving, typ)]
    return "\n".join(lines) + "\n"


def write_xyz(path, snaps, scene, force=False) -> Path:
    """Write the snapshots as extended XYZ (atomically); an existing file with other
    content is replaced only with `force`."""
    path = Path(path)
    text = xyz_text(snaps, scene)
    _refuse_if_different(path, text.encode(), force)
    return atomic_write_text(path, text)


def write_animation(path, snaps, scene, fps=2.0, force=False) -> Path:
    """Animate the snapshots into a GIF (one frame per snapshot, `fps` frames per
    second; positions in diameters, the whole box shown)."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if not (fps > 0 and np.isfinite(fps)):
        raise InputError(f"--fps must be a positive number, got {fps}")
    path = Path(path)
    box = float(scene["box"])
    dim = int(scene["dim"])
    ambient = any(np.any(np.asarray(s.type) == 1) for s in snaps)
    fig = Figure(figsize=(4.2, 4.4 if dim > 1 else 1.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    n = max(len(snaps[0].positions), 1)
    size = max(0.05, 600.0 / n) if dim > 1 else 4.0
    labels = ("E (elastic)", "I (inelastic)") if ambient else ("stationary", "moving")
    rest = ax.scatter([], [], s=size, c="green", lw=0, label=labels[0])
    hot = ax.scatter([], [], s=size, c="red", lw=0, label=labels[1])
    ax.set_xlim(0, box)
    ax.set_ylim(0, box if dim > 1 else 1)
    if dim > 1:
        ax.set_aspect("equal")
        ax.set_ylabel(r"$y$ (diameters)")
    else:
        ax.set_yticks([])
    ax.set_xlabel(r"$x$ (diameters)" + (" (projection of 3D)" if dim == 3 else ""))
    ax.legend(fontsize=7, loc="upper right", markerscale=3, framealpha=0.8)
    title = ax.set_title("", fontsize=9)

    def frame(i):
        s = snaps[i]
        x = np.asarray(s.positions, float).reshape(len(s.positions), -1)
        xy = np.c_[x[:, 0], x[:, 1] if dim > 1 else np.full(len(x), 0.5)]
        typ = np.asarray(s.type)
        live = typ != 2
        red = (typ == 1) if ambient else np.asarray(s.moving, bool)
        rest.set_offsets(xy[live & ~red])
        hot.set_offsets(xy[live & red])
        title.set_text(f"{scene['name']}: $t$ = {s.t:.4g} $t_c$")
        return rest, hot, title

    anim = FuncAnimation(fig, frame, frames=len(snaps), blit=False)
    with atomic_path(path, suffix=".gif") as tmp:
        anim.save(tmp, writer=PillowWriter(fps=fps), dpi=100)
        _refuse_if_different(path, tmp.read_bytes(), force)
    return path
