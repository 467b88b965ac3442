"""
How close two grooms are
========================

:func:`hairvtk.stats.precision_recall` scores a candidate groom against a reference as hair
reconstruction papers do: the share of the candidate's points near a reference point of the
same direction (precision), the same the other way round (recall), their harmonic mean (F1),
and how much of each reference strand one candidate strand covers (strand consistency), at
Hair-GS's three thresholds (2 mm and 20 degrees, 3 mm and 30, 4 mm and 40). Here a groom is
scored against itself moved sideways by growing distances, and messy hair against combed hair
grown from the same seed. Grown grooms are in centimetres, so no ``scale`` is needed.
"""

import matplotlib.pyplot as plt
import numpy as np

from hairvtk import Groom, HairParams, grow
from hairvtk.stats import precision_recall

params = HairParams(base="sphere", clusters=10, strands_per_cluster=10, parts=8, base_size=10.0,
                    length_range=2.0, rest_angle_range=1.0)
reference = grow(params)
counts = reference.strands.counts

shifts = np.linspace(0.0, 0.5, 11)                       # centimetres: 0 to 5 mm
rows = []
for shift in shifts:
    moved = Groom.from_curves(reference.strands.points + [shift, 0.0, 0.0], counts,
                              through_points=False)
    moved.metadata["meters_per_unit"] = 0.01             # the same centimetres as the reference
    rows.append(precision_recall(reference, moved))

combed = precision_recall(reference, grow(params.replace(style="combed")))
print(combed)

fig, ax = plt.subplots(figsize=(6, 4))
for row, (distance, angle) in enumerate([(2, 20), (3, 30), (4, 40)]):
    f1 = [scores["f1"].iloc[row] for scores in rows]
    ax.plot(shifts * 10, f1, "o-", label=f"F1 at {distance} mm, {angle} degrees")
    ax.axhline(combed["f1"].iloc[row], ls=":", color=ax.lines[-1].get_color())
ax.set_xlabel("the groom moved sideways by (mm)")
ax.set_ylabel("F1 against the groom itself")
ax.set_title("dotted: combed hair against the messy reference")
ax.legend(fontsize=8)
plt.show()
