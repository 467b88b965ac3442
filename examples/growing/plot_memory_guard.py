"""
The memory guard
================

Before it allocates anything, :func:`hairvtk.grow` estimates the bytes a groom will take
(:func:`hairvtk.estimate_bytes`) and refuses one over ``max_memory`` (half the available memory
by default) with one line naming what to lower and how far to raise the limit. The estimate
counts what is made: the tubes (``output="tubes"``, the default), only the curves
(``output="curves"``), or the curves and a file writer's arrays (``output=".usdc"``). Here the
estimate is set against the peak of the arrays numpy really allocated while each groom was
grown (Python's :mod:`tracemalloc`, which numpy reports to), and a groom over a small limit is
refused.
"""

import tracemalloc

import matplotlib.pyplot as plt

from hairvtk import HairParams, MemoryLimitError, estimate_bytes, grow

sizes = [10, 20, 40, 80]
rows = []
for output in ("tubes", "curves"):
    for clusters in sizes:
        params = HairParams(clusters=clusters, strands_per_cluster=50)
        tracemalloc.start()
        groom = grow(params, output=output)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        rows.append((output, params.clusters * params.strands_per_cluster,
                     estimate_bytes(params, output=output), peak))
        del groom
for output, strands, estimate, peak in rows:
    print(f"{output:6s} {strands:5d} strands: estimate {estimate / 2**20:7.1f} MiB, "
          f"peak {peak / 2**20:7.1f} MiB ({estimate / peak:.2f}x)")

try:
    grow(HairParams(clusters=2000, strands_per_cluster=500, max_memory=2**30))
except MemoryLimitError as error:
    print(error)

fig, ax = plt.subplots(figsize=(6, 4))
for output, marker in (("tubes", "o"), ("curves", "s")):
    strands = [r[1] for r in rows if r[0] == output]
    ax.plot(strands, [r[2] / 2**20 for r in rows if r[0] == output], marker + "-",
            label=f"estimate, output={output!r}")
    ax.plot(strands, [r[3] / 2**20 for r in rows if r[0] == output], marker + ":",
            label=f"numpy's peak, output={output!r}")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("strands")
ax.set_ylabel("MiB")
ax.legend(fontsize=8)
plt.show()
