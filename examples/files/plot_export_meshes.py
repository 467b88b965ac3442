"""
Meshes for other programs
=========================

:func:`hairvtk.io.export` (``hairvtk export -o FILE``, ``groom.save(path)``) writes the tubes
as ``.vtp`` (every point array, the parameters), ``.vtk``, ``.ply``, ``.obj``, ``.stl`` or
``.gltf``, and the centrelines as ``.hair``. Every file is written atomically. Here a
``.vtp`` is read back with plain pyvista.
"""

import tempfile
from pathlib import Path

import pyvista as pv

from hairvtk import grow, load_preset
from hairvtk.io import export
from hairvtk.view import off_screen_plotter

groom = grow(load_preset("fig14", clusters=20, strands_per_cluster=20))
folder = Path(tempfile.mkdtemp())
for suffix in [".vtp", ".obj", ".ply", ".hair"]:
    path = export(groom, folder / f"fig14{suffix}", with_base=suffix != ".hair")
    print(f"{path.name:10s} {path.stat().st_size / 1e6:6.2f} MB")

mesh = pv.read(folder / "fig14.vtp")
print(mesh.array_names)
pl = off_screen_plotter(window_size=(800, 600))
pl.add_mesh(mesh, scalars="cluster_id", cmap="tab20", show_scalar_bar=False,
            smooth_shading=True)
pl.show()
