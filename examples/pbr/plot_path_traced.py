"""
A path-traced picture
=====================

``engine="mitsuba"`` path-traces the same scene with Mitsuba 3 and Chiang et al.'s hair
BSDF: the colour becomes melanin, and light scatters through the fibres. It runs on the CPU;
a picture takes minutes at full size and 64 samples a pixel, so this one is small.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.view import render

groom = grow(HairParams(base="sphere", clusters=30, strands_per_cluster=12, thickness=1.6,
                        base_size=60.0, length_range=18.0, rest_angle_range=20.0, seed=1))
fig, axes = plt.subplots(1, 2, figsize=(10, 4))
for ax, engine in zip(axes, ["vtk", "mitsuba"]):
    options = dict(spp=8, variant="scalar_rgb") if engine == "mitsuba" else {}
    ax.imshow(render(groom, window_size=(320, 240), color="blonde", engine=engine, **options))
    ax.set_title(f'engine="{engine}"')
    ax.axis("off")
fig.tight_layout()
plt.show()
