"""
Grooms for Unreal and Blender
=============================

Every USD file hairvtk writes is a groom that Unreal's USD groom import and Blender's USD
import take whole (:func:`hairvtk.io.export`, ``hairvtk simulate``, ``hairvtk convert``):
linear curves with Unreal's ``groom_*`` attributes, the guides apart, and the base as a mesh
whose texture coordinates hold the roots. On a sphere the roots lie on the exact surface,
between the tessellation's flat triangles, so each becomes a vertex of the base mesh: at its
``surface_uv_coordinate`` the mesh is the root, and Blender's Snap to Surface moves none.
:func:`hairvtk.io.check_groom` (``hairvtk check FILE --for unreal|blender``) says what
either importer would drop or misread; here, nothing. USD needs ``pip install hairvtk[usd]``.
"""

import tempfile
from pathlib import Path

import numpy as np
import pyvista as pv
from pxr import Usd, UsdGeom

import hairvtk
from hairvtk.groom.attach import points_at_uv, triangles
from hairvtk.io import export
from hairvtk.io.check import check_groom

params = hairvtk.HairParams(base="sphere", clusters=12, strands_per_cluster=6, parts=4,
                            base_resolution=10, modifiers=[
                                {"type": "interpolate", "count": 400, "keep_guides": True}])
groom = hairvtk.grow(params, tessellate=False)
path = export(groom, Path(tempfile.mkdtemp()) / "groom.usdc")
print("unreal:", check_groom(path, "unreal"), " blender:", check_groom(path, "blender"))

stage = Usd.Stage.Open(str(path))
base = UsdGeom.Mesh(stage.GetPrimAtPath("/Groom/Base"))
vertices = np.asarray(base.GetPointsAttr().Get())
faces = np.asarray(base.GetFaceVertexIndicesAttr().Get()).reshape(-1, 3)
st = np.asarray(UsdGeom.PrimvarsAPI(base.GetPrim()).GetPrimvar("st").Get())
strands = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Groom/Hair/Strands"))
points = np.asarray(strands.GetPointsAttr().Get())
counts = np.asarray(strands.GetCurveVertexCountsAttr().Get())
uv = np.asarray(UsdGeom.PrimvarsAPI(strands.GetPrim()).GetPrimvar(
    "surface_uv_coordinate").Get())
roots = points[np.concatenate([[0], np.cumsum(counts)[:-1]])]

# the mesh's point at each root's (u, v): the root, on the mesh written; 1 % off on the
# tessellation alone
size = float(np.linalg.norm(np.ptp(points, axis=0)))
written = np.linalg.norm(points_at_uv(vertices, st, faces, uv, near=roots) - roots, axis=1)
alone = np.linalg.norm(points_at_uv(groom.shape.points, groom.shape.uv, triangles(groom.shape),
                                    uv, near=roots) - roots, axis=1)
print(f"roots off the mesh at their (u, v): {written.max() / size:.1e} of the groom's size "
      f"(the tessellation alone: {alone.max() / size:.1e})")

mesh = pv.PolyData(vertices, np.column_stack([np.full(len(faces), 3), faces]).ravel())
lines = np.concatenate([[c, *range(s, s + c)] for s, c in
                        zip(np.concatenate([[0], np.cumsum(counts)[:-1]]), counts)])
pl = pv.Plotter(window_size=(800, 600))
pl.add_mesh(mesh, color="#d9c7a8", show_edges=True, edge_color="#7a6a55", line_width=1)
pl.add_mesh(pv.PolyData(points, lines=lines), color="#5b3a1e", line_width=1.5)
pl.add_points(roots, color="#c0392b", point_size=6, render_points_as_spheres=True)
pl.camera_position = [(0, 40, 300), (0, 60, 60), (0, 1, 0)]
pl.show()
