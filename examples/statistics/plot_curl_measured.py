"""
Measuring curls
===============

``curl_diameter_mean`` is the diameter of the helix with a strand's measured curvature and
torsion (hair science's *curve diameter*). Straight strands curled by the ``curl`` modifier of
radius ``r`` measure ``2 r`` back, from a tight coil to a loose wave.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.groom.modifiers import Curl
from hairvtk.stats import summarize

straight = dict(clusters=4, strands_per_cluster=4, parts=4, length_range=30.0,
                rest_angle_range=0.0, thickness=0.2, base_size=40.0, seed=0)
radii = [0.5, 1.0, 1.5, 2.0, 3.0]
measured = [summarize(grow(HairParams(**straight, modifiers=[Curl(radius=r, frequency=0.1)])))
            ["curl_diameter_mean"] for r in radii]
for r, d in zip(radii, measured):
    print(f"radius {r}: curl diameter {d:.4f} (2r = {2 * r})")

fig, ax = plt.subplots(figsize=(5, 4))
ax.plot([0, 6.5], [0, 6.5], color="grey", lw=1, label="2 r")
ax.plot([2 * r for r in radii], measured, "o", color="saddlebrown", label="measured")
ax.set_xlabel("2 x the curl modifier's radius")
ax.set_ylabel("curl_diameter_mean")
ax.legend()
plt.show()
