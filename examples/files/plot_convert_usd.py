"""
Converting between formats
==========================

:func:`hairvtk.io.convert` writes the strands as read, in any of the formats hairvtk reads:
points and counts exactly (to float32), the radius in each format's own field, the colour
and opacity where the format has room. USD needs ``pip install hairvtk[usd]``.
"""

import tempfile
from pathlib import Path

import numpy as np

import hairvtk
from hairvtk.io import convert, write_hair
from hairvtk.view import plotter

rng = np.random.default_rng(0)
n, per = 200, 12
roots = np.column_stack([rng.uniform(-20, 20, n), np.zeros(n), rng.uniform(-20, 20, n)])
steps = np.cumsum(rng.normal([0, 2.0, 0], 0.4, (n, per, 3)), axis=1)
points = (roots[:, None, :] + steps).reshape(-1, 3)
colors = np.repeat(rng.choice([[0.9, 0.75, 0.45], [0.45, 0.25, 0.12]], n), per, axis=0)

folder = Path(tempfile.mkdtemp())
source = write_hair(folder / "two_tone.hair", points, counts=[per] * n, thickness=0.25,
                    color=colors)
usd = convert(source, folder / "two_tone.usda")
back = convert(usd, folder / "back.hair")
a, b = hairvtk.load(source), hairvtk.load(back)
print(usd.read_text().count("BasisCurves"), "BasisCurves prim;",
      "colours equal:", np.array_equal(a.color, b.color),
      "points equal:", np.array_equal(a.strands.points, b.strands.points))

pl = plotter(b, window_size=(800, 500))   # no colour given: the file's own colours
pl.show()
