"""
The paper's Figure 13
=====================

Grow messy hair on a sphere from the paper's preset and draw it.
"""

from hairvtk import grow, load_preset
from hairvtk.view import plotter

groom = grow(load_preset("fig13"))
pl = plotter(groom, window_size=(800, 600), lod="auto")
pl.show()
