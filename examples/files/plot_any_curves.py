"""
Any curves are a groom
======================

:meth:`hairvtk.Groom.from_curves` makes every curve the paper's twisted NURBS cylinder:
``points`` is ``(n_points, 3)``, one strand after another, root first, and ``counts`` the
points of each (mixed counts welcome). With ``through_points=True`` (measured hair) the
centreline passes through the points.
"""

import numpy as np

from hairvtk import Groom
from hairvtk.view import plotter

t = np.linspace(0, 6 * np.pi, 60)
curls = [np.column_stack([x + np.cos(t + x), t * 1.5, np.sin(t + x)]) for x in range(0, 12, 3)]
straight = np.column_stack([np.full(5, 13.0), np.linspace(0, 28, 5), np.zeros(5)])
points = np.vstack(curls + [straight])
counts = [60] * len(curls) + [5]

groom = Groom.from_curves(points, counts, radius=0.3)
print(groom.strands)
print(groom.surface.n_points, "points: every strand 20 x 20, whatever its own points")
pl = plotter(groom, window_size=(800, 500), camera="front", color="auburn")
pl.show()
