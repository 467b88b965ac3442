"""
The modifiers, one at a time
============================

``HairParams.modifiers`` runs a stack of grooming operations on the strands after the paper's
growth and before the tubes. Each is shown here alone on the same sphere, with the statistic
that measures it (:func:`hairvtk.stats.summarize`).
"""

import matplotlib.pyplot as plt

from hairvtk import HairParams, grow
from hairvtk.groom.modifiers import Clump, Curl, Cut, Frizz, Gravity
from hairvtk.stats import summarize
from hairvtk.view import render

base = dict(base="sphere", base_size=60.0, clusters=30, strands_per_cluster=15, parts=8,
            length_range=6.0, rest_angle_range=8.0, thickness=0.4, seed=5)
stacks = {
    "none": ([], "length_mean"),
    "clump(tightness=0.9)": ([Clump(tightness=0.9)], "cluster_coherence_mean"),
    "curl(radius=2, frequency=0.08)": ([Curl(radius=2, frequency=0.08)], "curl_diameter_mean"),
    "frizz(amplitude=2)": ([Frizz(amplitude=2)], "tortuosity_mean"),
    "cut(fraction=0.5)": ([Cut(fraction=0.5)], "length_mean"),
    "gravity(strength=1)": ([Gravity(strength=1)], "length_mean"),
}
fig, axes = plt.subplots(2, 3, figsize=(12, 7))
for ax, (title, (stack, key)) in zip(axes.flat, stacks.items()):
    groom = grow(HairParams(**base, modifiers=stack))
    value = summarize(groom)[key]
    ax.imshow(render(groom, window_size=(400, 300), lod="auto"))
    ax.set_title(f"{title}\n{key} = {value:.3g}", fontsize=9)
    ax.axis("off")
fig.tight_layout()
plt.show()
