"""
Hair that moves
===============

:func:`hairvtk.simulate` steps a groom in time: every strand an inextensible chain with
implicit bending, its root pinned to the base, under gravity and wind, pushed out of the
base. It returns an :class:`~hairvtk.Animation` whose frames are grooms.
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow, simulate
from hairvtk.view import render

groom = grow(HairParams(base="sphere", base_size=100.0, clusters=120, strands_per_cluster=1,
                        parts=10, length_range=25.0, rest_angle_range=15.0, thickness=0.6,
                        modifiers=[{"type": "interpolate", "count": 1500}], seed=0))
animation = simulate(groom, seconds=1.5, fps=8, wind=(2500.0, 0.0, 0.0), turbulence=0.6,
                     stiffness=0.05, seed=0)
print(animation.n_frames, "frames of", animation.frame(0).n_strands, "strands")

fig, axes = plt.subplots(1, 4, figsize=(12, 3.2))
for ax, index in zip(axes, [0, 4, 8, animation.n_frames - 1]):
    ax.imshow(render(animation.frame(index), window_size=(300, 240), lod="lines",
                     camera=(0, 10, 1.0)))
    ax.set_title(f"t = {animation.times[index]:.2f} s")
    ax.axis("off")
fig.tight_layout()
plt.show()

# %%
# The kinetic energy settles as the wind's gusts come and go:
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(animation.times, animation.kinetic_energy)
ax.set_xlabel("time (s)")
ax.set_ylabel("kinetic energy")
plt.show()
