"""The bases as ``pyvista.PolyData``: plane, NURBS sphere and torus, or any mesh.

Each has unit outward point normals ``Normals`` (exact, from the NURBS
derivatives, for the sphere and the torus; from VTK for meshes), texture
coordinates, and its surface area in field data ``area``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyvista as pv

from ..groom.errors import ParamError
from ..groom.shapes import (
    Shape,
    plane_shape,
    sphere_shape,
    sphere_surface,
    torus_shape,
    torus_surface,
)
from .messages import quiet_vtk
from .polydata import shape_mesh

__all__ = ["plane", "sphere", "torus", "from_mesh", "mesh_shape", "sphere_surface", "torus_surface"]


def plane(size: float = 400.0, *, resolution: int = 10) -> pv.PolyData:
    """A polygonal square at ``y = 0`` of side ``size`` with ``resolution x resolution`` quads.

    Parameters
    ----------
    size : float, default: 400.0
        The square's side.
    resolution : int, default: 10
        Quads along each side.

    Returns
    -------
    pyvista.PolyData
        The base: point ``Normals``, texture coordinates and field data ``area``.

    Examples
    --------
    >>> mesh = plane(2.0, resolution=4)
    >>> mesh.n_cells, float(mesh.field_data["area"][0])
    (16, 4.0)
    """
    return shape_mesh(plane_shape(size, resolution=(resolution + 1, resolution + 1)))


def sphere(radius: float = 100.0, *, resolution=(20, 20)) -> pv.PolyData:
    """The exact NURBS sphere, tessellated ``resolution`` points (u from pole to pole, v around).

    Parameters
    ----------
    radius : float, default: 100.0
        The sphere's radius.
    resolution : int or (int, int), default: (20, 20)
        Points in u (pole to pole) and in v (around); one number for both.

    Returns
    -------
    pyvista.PolyData
        The base: point ``Normals``, texture coordinates and field data ``area``.

    Examples
    --------
    >>> import numpy as np
    >>> mesh = sphere(2.0)
    >>> bool(np.allclose(np.linalg.norm(mesh.points, axis=1), 2.0, atol=1e-12))
    True
    """
    return shape_mesh(sphere_shape(radius, resolution=_pair(resolution)))


def torus(major_radius: float = 100.0, minor_radius: float | None = None, *,
          resolution=(20, 20)) -> pv.PolyData:
    """The exact NURBS torus around the z axis, tessellated ``resolution`` points.

    Parameters
    ----------
    major_radius : float, default: 100.0
        The distance from the z axis to the tube's centre.
    minor_radius : float, optional
        The tube's radius (default: 0.4 x ``major_radius``).
    resolution : int or (int, int), default: (20, 20)
        Points in u and in v of the NURBS torus; one number for both.

    Returns
    -------
    pyvista.PolyData
        The base: point ``Normals``, texture coordinates and field data ``area``.
    """
    return shape_mesh(torus_shape(major_radius, minor_radius, resolution=_pair(resolution)))


def _pair(resolution):
    if np.ndim(resolution) == 0:
        return (resolution, resolution)
    return tuple(resolution)


def read_mesh(source) -> pv.PolyData:
    """A surface from ``pyvista.PolyData`` (or any dataset) or a mesh file pyvista reads.

    Parameters
    ----------
    source : pyvista.DataSet, str or Path
        A dataset, or a mesh file pyvista reads.

    Returns
    -------
    pyvista.PolyData
        Its surface, triangulated.
    """
    if isinstance(source, pv.DataSet):
        mesh = source
    else:
        path = Path(source)
        if not path.is_file():
            raise ParamError(f"base mesh file does not exist: {str(source)!r}")
        try:
            with quiet_vtk() as messages:
                mesh = pv.read(path)
        except Exception as error:  # noqa: BLE001 - any reader failure: not a mesh
            reason = messages[0] if messages else str(error).splitlines()[0] if str(error) else ""
            raise ParamError(f"base is not a readable mesh file: {str(source)!r} "
                             f"({reason or type(error).__name__})") from None
    if isinstance(mesh, pv.MultiBlock):
        mesh = mesh.combine()
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface(algorithm="dataset_surface")
    mesh = mesh.triangulate().clean()
    if mesh.n_cells == 0 or mesh.area <= 0:
        raise ParamError(f"base mesh has no surface area: {str(source)!r}")
    return mesh


def mesh_shape(source, *, size: float | None = None) -> Shape:
    """A mesh base as a :class:`~hairvtk.groom.shapes.Shape`, normals from VTK.

    Texture coordinates are kept if the mesh has them, else made by VTK's
    planar texture mapping. ``size`` rescales the mesh so that its bounding
    box diagonal is ``size``.

    Parameters
    ----------
    source : pyvista.DataSet, str or Path
        A dataset, or a mesh file pyvista reads.
    size : float, optional
        The bounding box diagonal to rescale it to (default: as it is).

    Returns
    -------
    hairvtk.groom.shapes.Shape
        The base's points, faces, normals, texture coordinates and areas.
    """
    mesh = read_mesh(source)
    if size is not None:
        mesh = mesh.scale(size / mesh.length, inplace=False)
    mesh = mesh.compute_normals(cell_normals=False, point_normals=True, split_vertices=False,
                                auto_orient_normals=_closed(mesh), consistent_normals=True)
    if mesh.active_texture_coordinates is None:
        mesh = mesh.texture_map_to_plane(inplace=False)
    faces = mesh.regular_faces
    uv = np.clip(np.asarray(mesh.active_texture_coordinates, dtype=float), 0.0, 1.0)
    return Shape("mesh", np.asarray(mesh.points, dtype=float),
                 np.asarray(mesh.point_data["Normals"], dtype=float), uv, np.asarray(faces),
                 float(mesh.area), None, float(mesh.length))


def _closed(mesh: pv.PolyData) -> bool:
    return mesh.n_open_edges == 0


def from_mesh(source, *, size: float | None = None) -> pv.PolyData:
    """Any surface as a base ``PolyData`` (normals from VTK, texture coordinates, area).

    Parameters
    ----------
    source : pyvista.DataSet, str or Path
        A dataset, or a mesh file pyvista reads.
    size : float, optional
        The bounding box diagonal to rescale it to (default: as it is).

    Returns
    -------
    pyvista.PolyData
        The base: point ``Normals``, texture coordinates and field data ``area``.
    """
    return shape_mesh(mesh_shape(source, size=size))
