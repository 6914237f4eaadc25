"""report.md: each figure's rows beside the paper's claim, with cost and files."""
from __future__ import annotations

import io
from pathlib import Path

from shockbase.files import atomic_write_text

from . import fits
from .figure import PERIODIC_FRACTION
from .figures import FIGURES


def span(numbers) -> str:
    """Figure numbers as text: "9-14" when consecutive (three or more), else "1, 3"."""
    numbers = sorted(numbers)
    if len(numbers) > 2 and numbers == list(range(numbers[0], numbers[-1] + 1)):
        return f"{numbers[0]}-{numbers[-1]}"
    return ", ".join(map(str, numbers))


def write_report(path, outcomes: dict, scale, total: float) -> Path:
    """outcomes: figure number -> Outcome (data or error, wall seconds). scale: the
    scale of every figure ("quick" or "paper"), or {figure number: scale} when the
    figures were made at different scales (``shock demo``: the paper's figures at the
    quick scale, the ones beyond it from their bundled paper-scale runs)."""
    scales = scale if isinstance(scale, dict) else {n: scale for n in outcomes}
    kinds = sorted(set(scales[n] for n in outcomes), key=lambda k: k == "paper")
    buf = io.StringIO()
    w = buf.write
    w(f"# Paper figures from simulation ({' and '.join(kinds)} scale)\n\n")
    if "paper" in kinds:
        at_paper = [n for n in outcomes if scales[n] == "paper"]
        own = [n for n in at_paper if n in FIGURES and not FIGURES[n].paper_scene]
        parts = []
        if len(kinds) > 1:
            parts.append(f"Figures {span(at_paper)} at the **paper** "
                         "scale, drawn from their bundled runs (data/ensembles: the runs "
                         "were made with `shock paper --scale paper`; `shock paper --figure "
                         "N` reruns one at the quick scale).")
        if len(own) < len(at_paper):
            parts.append("Scale: **paper** (the scene data/scenes/paper.toml: L = 1000, "
                         "phi = 0.2, r = 0.1, delta = 1e-4, v0 = 1, t to 1e6 t_c, 8 seeds; "
                         "variants as listed).")
        if own:
            parts.append(("" if parts else "Scale: **paper**. ") +
                         f"Figures {span(own)} go beyond the paper and start "
                         "from their own scenes (box, runs and clean window in each row's "
                         "label).")
        w("\n\n".join(parts) + "\n\n")
    for kind in kinds:
        if kind == "paper":
            continue
        lead = (f"Scale: **{kind}**" if len(kinds) == 1 else "Figures " + span(
            n for n in outcomes if scales[n] == kind) + f" at the **{kind}** scale")
        w(f"{lead}: small boxes and short times (scenes data/scenes/fig_*.toml), 2-4 seeds; "
          "NOT the paper's L = 1000, t = 1e6, 8 seeds "
          "(run `shock paper --scale paper` for that). Times in t_c, lengths in diameters. "
          f"Figures where the front exceeds {PERIODIC_FRACTION} box are shaded and marked "
          "'disturbance nears its periodic images'.\n\n")
    w(f"Clean windows: every row rests only on the samples before its own run's front "
      f"passes {PERIODIC_FRACTION} box (the periodic images are near beyond it); a row "
      "that has no such samples says n/a and why.\n\n")
    w(f"Fits: {fits.POLICY}.\n\n")
    w(f"Total wall time: {total:.1f} s.\n\n")
    for n in sorted(outcomes):
        fig = FIGURES[n]
        o = outcomes[n]
        where = (f"paper Fig. {fig.paper_number}" if fig.paper_number else
                 "beyond the paper")
        w(f"## Figure {n}: {fig.title} ({where})\n\n")
        cost = ""
        c = o.data.cost if o.data is not None else {}
        if c.get("one_core_s"):
            cost = f"; simulation {c['one_core_s']:.0f} one-core s"
            if c.get("loaded"):
                cost += (f" ({c['loaded']} of {c['loaded'] + c.get('run', 0)} ensembles "
                         "loaded from saved data, their cost as recorded when they ran)")
        if o.reused:
            cost += "; redrawn from saved figure data"
        w(f"Files: figures/{fig.name}.png/.pdf/.csv; wall {o.wall_s:.1f} s{cost}; "
          f"scale {scales[n]}.\n\n")
        w(f"Paper: {fig.claim}.\n\n")
        if o.error is not None:
            w(f"**Not made: {o.error}**\n\n")
            continue
        w("| quantity | measured |\n|---|---|\n")
        for k, v in fig.rows(o.data):
            w(f"| {k} | {v} |\n")
        w("\n")
    if kinds == ["paper"]:
        from . import beads
        rows = beads.report_rows()
        w("## Real beads: a bidisperse mixture and rough disks (beyond the paper)\n\n"
          "From the bundled runs of `paper.beads` (the paper's scene, 2 seeds each, against "
          "the smooth runs of figure 9); alpha and beta the local exponents of R and of the "
          "radial momentum per half decade, mean ± standard error "
          "(docs/effects.md, 'Real beads in the paper's blast').\n\n")
        w("\n".join(rows) + "\n\n")
    return atomic_write_text(path, buf.getvalue())
