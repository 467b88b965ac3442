"""
The same hair, wherever it is grown
===================================

The same parameters and seed give the same bytes on one machine: in another process, beside
other strands, with other thread counts. Here Figure 13 is grown in this process and in a
fresh one, and one of its strands again on its own through
:meth:`~hairvtk.Groom.from_curves`, and the bytes are compared.
"""

import hashlib
import subprocess
import sys

import numpy as np

from hairvtk import Groom, grow, load_preset
from hairvtk.view import plotter

groom = grow(load_preset("fig13"))
here = hashlib.sha256(groom.points.tobytes()).hexdigest()
child = subprocess.run(
    [sys.executable, "-c", "import hashlib; from hairvtk import grow, load_preset; "
     "print(hashlib.sha256(grow(load_preset('fig13')).points.tobytes()).hexdigest())"],
    capture_output=True, text=True, check=True).stdout.strip()
print("this process:", here[:16], " a new one:", child[:16], " equal:", here == child)

every = Groom.from_curves(groom.ring_centers.reshape(-1, 3), [11] * groom.n_strands,
                          through_points=False)
alone = Groom.from_curves(groom.ring_centers[1234], [11], through_points=False)
print("strand 1234 alone and among 5,000, the same bytes:",
      np.array_equal(alone.points[0], every.points[1234]))

pl = plotter(groom, window_size=(640, 480), lod="auto", color_by="strand_id")
pl.add_text(f"sha256 {here[:16]}...", font_size=10)
pl.show()
