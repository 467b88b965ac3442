"""
A sweep on Dask
===============

The same kind of spec on a ``distributed.LocalCluster`` of two single-threaded workers
(:func:`hairvtk.sweep.local_client`); for many machines, give ``client=`` any Dask client, or
``hairvtk sweep SPEC --scheduler ADDRESS``. Each groom is one task, and only its row comes
back. With ``"render"`` in the spec every groom also gets a thumbnail, made on the workers,
and the sweep a contact sheet.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from hairvtk.sweep import local_client, run

# Dask starts its workers as new processes, which import this script again: run the sweep
# only as the main program.
spec = {"params": {"preset": "fig13", "clusters": 20, "strands_per_cluster": 20},
        "grid": {"style": ["messy", "combed"], "rest_angle_range": [20, 60]}, "seeds": 1,
        "render": {"window_size": [240, 180], "lod": "auto"}}
# sphinx_gallery_parallel = False
if __name__ == "__main__":
    outdir = Path(tempfile.mkdtemp())
    with local_client(2) as client:
        table = run(spec, outdir, client=client, plots=False)
    print(table[["style", "rest_angle_range", "tangent_alignment_mean", "worker"]])

    fig, ax = plt.subplots(figsize=(8, 5))
    ax.imshow(plt.imread(outdir / "contact_sheet.png"))
    ax.axis("off")
    plt.show()
