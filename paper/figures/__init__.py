"""The figure registry: one object per paper figure (number -> Figure).

The numbers are the toolkit's: 1-8 are the paper's figures (its own numbers differ for the
ambient and hopping figures, see each module's docstring and ``paper_number``); 9-13 go
beyond the paper (``paper_number`` None): the late-time law in 2D and its momentum
budget, hopping at late times, 3D, and the elastic blast as a control.
"""
from . import (fig1, fig2, fig3, fig4, fig5, fig6, fig7, fig8, fig9, fig10, fig11, fig12,
               fig13, fig14)

FIGURES = {m.FIGURE.number: m.FIGURE for m in (fig1, fig2, fig3, fig4, fig5, fig6, fig7,
                                                fig8, fig9, fig10, fig11, fig12, fig13,
                                                fig14)}
__all__ = ["FIGURES"]
