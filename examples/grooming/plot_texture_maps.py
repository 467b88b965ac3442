"""
Texture maps
============

Any numeric parameter of a modifier may be a map, ``{"map": IMAGE, "min": a, "max": b}``:
each strand takes ``a + (b - a) * grey`` at its root's texture coordinate. A map of hair
length is ``cut`` with a ``fraction`` map; on the command line::

    hairvtk render --modifier "cut:fraction=map:data/density/gradient.png:0.2:1" -o cut.png
"""

from pathlib import Path

from hairvtk import load_preset
from hairvtk.groom.modifiers import Cut
from hairvtk.view import plotter

gradient = Path("../../data/density/gradient.png")  # the repository's, from this folder
params = load_preset("fig11", modifiers=[
    Cut(fraction={"map": str(gradient), "min": 0.2, "max": 1.0})])
print(params.modifiers)
pl = plotter(params, window_size=(800, 600), lod="auto")
pl.show()
