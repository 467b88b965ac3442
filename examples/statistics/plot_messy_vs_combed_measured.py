"""
Messy against combed, measured
==============================

:func:`hairvtk.stats.summarize` measures any groom (grown, built from curves or loaded) and
returns a JSON-ready dictionary; :func:`~hairvtk.stats.compare` puts two side by side. Combed
strands share their cluster's twist, so their tangents agree with their neighbours' and their
cluster's offsets are alike; messy ones do not.
"""

import matplotlib.pyplot as plt

from hairvtk import grow, load_preset
from hairvtk.stats import compare, summarize

messy, combed = (grow(load_preset("fig13", style=style)) for style in ("messy", "combed"))
print(compare(messy, combed, labels=("messy", "combed")))

keys = ["tangent_alignment_mean", "alignment_mean", "cluster_coherence_mean", "clark_evans"]
a, b = summarize(messy), summarize(combed)
fig, ax = plt.subplots(figsize=(8, 3.5))
x = range(len(keys))
ax.bar([i - 0.2 for i in x], [a[k] for k in keys], width=0.4, label="messy")
ax.bar([i + 0.2 for i in x], [b[k] for k in keys], width=0.4, label="combed")
ax.set_xticks(list(x), keys, fontsize=8)
ax.legend()
ax.set_title("Figure 13's parameters, the two styles")
plt.show()
