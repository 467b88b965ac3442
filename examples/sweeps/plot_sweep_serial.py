"""
A parameter sweep
=================

A study is a spec: the groom to start from, a grid (every combination) and seeds.
:func:`hairvtk.sweep.run` grows and measures every groom and returns the table, one row per
groom (also written to ``results.parquet`` and ``results.csv`` with plots). ``client="serial"``
runs here, one groom after another; the next example runs the same spec on Dask.
"""

import tempfile

import matplotlib.pyplot as plt

from hairvtk.sweep import run

spec = {"params": {"preset": "fig11", "clusters": 10, "strands_per_cluster": 10},
        "grid": {"rest_angle_range": [10, 30, 50, 80], "parts": [2, 6, 10]}, "seeds": 3}
table = run(spec, tempfile.mkdtemp(), client="serial", plots=False)
print(len(table), "grooms;", (table["status"] == "ok").sum(), "ok")

mean = table.groupby(["parts", "rest_angle_range"])["tortuosity_mean"].mean().unstack()
fig, ax = plt.subplots(figsize=(6, 3.5))
shown = ax.imshow(mean.values, origin="lower", cmap="magma")
ax.set_xticks(range(mean.shape[1]), mean.columns)
ax.set_yticks(range(mean.shape[0]), mean.index)
ax.set_xlabel("rest_angle_range")
ax.set_ylabel("parts")
fig.colorbar(shown, label="tortuosity_mean (3 seeds)")
plt.show()
