"""The figure registry: one object per paper figure (number -> Figure).

1-8 are the paper's figures under the paper's numbers (``number == paper_number``; up to
0.1.0 the toolkit's 6, 7, 8 were the paper's 7, 8, 6: docs/paper.md has the table); 9-13
go beyond the paper (``paper_number`` None): the late-time law in 2D and its momentum
budget, hopping at late times, 3D, and the elastic blast as a control.
"""
from . import (fig1, fig2, fig3, fig4, fig5, fig6, fig7, fig8, fig9, fig10, fig11, fig12,
               fig13, fig14)

FIGURES = {m.FIGURE.number: m.FIGURE for m in (fig1, fig2, fig3, fig4, fig5, fig6, fig7,
                                                fig8, fig9, fig10, fig11, fig12, fig13,
                                                fig14)}
__all__ = ["FIGURES"]
