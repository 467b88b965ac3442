"""
Alembic for Unreal, a .blend for Blender
========================================

A groom with children exported as ``.abc`` is the archive Unreal's Alembic groom importer reads
(a ``groom`` ``Xform`` with the schema's version, linear ``Curves`` with vertex widths and the
``groom_*`` parameters, the guides apart): the same values as its USD stage
(:func:`hairvtk.io.groom_attributes`). :func:`hairvtk.io.check_report` (``hairvtk
check FILE --for unreal|blender``) says what Unreal's and Blender's importers read of it and
what they would drop. Read back, it is the same hair as the USD read back: root UVs, clusters,
guides and widths come with it. A ``.blend`` (needs Blender's ``bpy``: ``pip install
hairvtk[blender]``) holds the same curves attached to the base mesh. Alembic needs ``pip install
hairvtk[alembic]``.
"""

import tempfile
from pathlib import Path

import numpy as np

import hairvtk
from hairvtk.io import HairFormatError, export, read_curves
from hairvtk.io.check import check_report
from hairvtk.view import plotter

groom = hairvtk.grow(hairvtk.HairParams(base="sphere", clusters=20, strands_per_cluster=6,
                                        parts=6, seed=4, modifiers=[
                                            {"type": "interpolate", "count": 600,
                                             "keep_guides": True}]))
folder = Path(tempfile.mkdtemp())
abc = export(groom, folder / "groom.abc")
for target in ("unreal", "blender"):
    reads, findings = check_report(abc, target)
    print(f"{target}: {len(findings)} findings; reads", *reads, sep="\n  ")

alembic, usd = read_curves(abc), read_curves(export(groom, folder / "groom.usdc"))
print(alembic.n_strands, "strands back; the same as the USD's:",
      np.array_equal(alembic.points, usd.points),
      all(np.array_equal(alembic.curve_data[k], usd.curve_data[k])
          for k in ("root_uv", "cluster_id", "guide", "closest_guides")))
try:
    print("wrote", export(groom, folder / "groom.blend").name, "(curves attached to 'Base')")
except HairFormatError as error:  # no Blender here: one line says what to install
    print(error)

back = hairvtk.load(abc, base="sphere")  # the groom read back from the .abc, on its sphere
pl = plotter(back, window_size=(800, 500))
pl.show()
