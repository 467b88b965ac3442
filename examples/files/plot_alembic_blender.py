"""
Alembic for Unreal, a .blend for Blender
========================================

A groom exported as ``.abc`` is the archive Unreal's Alembic groom importer reads (a ``groom``
``Xform`` with the schema's version, linear ``Curves`` with vertex widths and ``groom_*``
parameters); :func:`hairvtk.io.check_alembic` says what Unreal's and Blender's importers take of
it. Read back, it is the same hair: its root UVs, clusters and widths come with it. A ``.blend``
(needs Blender's ``bpy``: ``pip install hairvtk[blender]``) holds the same curves attached to
the base mesh. Alembic needs ``pip install hairvtk[alembic]``.
"""

import tempfile
from pathlib import Path

import numpy as np

import hairvtk
from hairvtk.io import HairFormatError, check_alembic, export
from hairvtk.view import plotter

groom = hairvtk.grow(clusters=60, strands_per_cluster=12, parts=10, base="plane", seed=4)
folder = Path(tempfile.mkdtemp())
abc = export(groom, folder / "groom.abc")
for target in ("unreal", "blender"):
    reads, findings = check_alembic(abc, target=target)
    print(f"{target}: {len(findings)} findings; reads", "; ".join(reads[:3]))

back = hairvtk.load(abc)
print(back.n_strands, "strands back; root UVs equal:",
      np.allclose(back.strands.curve_data["root_uv"], groom.root_uv, atol=1e-6),
      "clusters equal:", np.array_equal(back.cluster_ids, groom.cluster_ids))
try:
    print("wrote", export(groom, folder / "groom.blend").name, "(curves attached to 'Base')")
except HairFormatError as error:  # no Blender here: one line says what to install
    print(error)

pl = plotter(back, window_size=(800, 500))  # the groom read back from the .abc
pl.show()
