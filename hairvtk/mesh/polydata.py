"""Arrays to ``pyvista.PolyData``: the one place that builds VTK cells.

Connectivity is built once for one strand's grid and offset with numpy for
all of them; points, normals and point data are handed to VTK as views of
the numpy arrays (float32, int32 connectivity in VTK's fixed-size 32-bit
cell storage), not copied.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ..groom import topology
from ..groom.topology import grid_cells
from ..groom.tubes import along_parameters


def grid_strips(n_grids: int, n_rows: int, n_cols: int) -> pv.CellArray:
    """Triangle strips, one per pair of rows of each grid.

    As :func:`hairvtk.groom.topology.grid_strips` numbers them.

    Parameters
    ----------
    n_grids : int
        Grids of points, one after the other (a strand's grid each).
    n_rows, n_cols : int
        Each grid's rows and columns of points.

    Returns
    -------
    pyvista.CellArray
        ``n_grids * (n_rows - 1)`` strips of ``2 * n_cols`` points.
    """
    return pv.CellArray.from_regular_cells(topology.grid_strips(n_grids, n_rows, n_cols))


def polydata(points, *, faces=None, strips=None, lines=None, normals=None, tcoords=None,
             point_data=None, field_data=None) -> pv.PolyData:
    """Wrap arrays as ``pyvista.PolyData`` without copying them.

    Parameters
    ----------
    points : (n, 3) ndarray
    faces : (m, k) int ndarray, optional
        Polygons of ``k`` points each (quads for strands and NURBS bases,
        triangles for meshes).
    strips : pyvista.CellArray, optional
    lines : (k, l) int ndarray, optional
        Polylines of equal length.
    normals : (n, 3) ndarray, optional
    tcoords : (n, 2) ndarray, optional
    point_data, field_data : dict, optional

    Returns
    -------
    pyvista.PolyData
        Normals and texture coordinates (``Normals``, ``TCoords``) active, no active scalars.
    """
    mesh = pv.PolyData()
    mesh.SetPoints(pv.vtk_points(np.ascontiguousarray(points), deep=False))
    if faces is not None:
        mesh.SetPolys(pv.CellArray.from_regular_cells(np.ascontiguousarray(faces)))
    if strips is not None:
        mesh.SetStrips(strips)
    if lines is not None:
        mesh.SetLines(pv.CellArray.from_regular_cells(np.ascontiguousarray(lines)))
    if normals is not None:
        mesh.point_data["Normals"] = np.ascontiguousarray(normals)
        mesh.point_data.active_normals_name = "Normals"
    if tcoords is not None:
        mesh.point_data["TCoords"] = np.ascontiguousarray(tcoords)
        mesh.point_data.active_texture_coordinates_name = "TCoords"
    for name, values in (point_data or {}).items():
        mesh.point_data[name] = np.ascontiguousarray(values)
    for name, values in (field_data or {}).items():
        mesh.field_data[name] = values
    mesh.set_active_scalars(None)  # normals stay the active normals; plot() colours nothing
    return mesh


def polylines(points, counts, *, point_data=None, cell_data=None, field_data=None) -> pv.PolyData:
    """Curves of any point counts as ``pyvista.PolyData``: one polyline cell each, no copies.

    The points (as float32) and the data arrays are handed to VTK as views; the
    cells are built from the counts' running sum (VTK's offsets and connectivity).

    Parameters
    ----------
    points : (n_points, 3) array_like
        Every curve's points, one after the other.
    counts : (n_curves,) array_like of int
        Points per curve (summing to ``n_points``).
    point_data, cell_data, field_data : dict, optional
        Arrays per point, per curve (cell) and for the whole mesh.

    Returns
    -------
    pyvista.PolyData

    Examples
    --------
    >>> import numpy as np
    >>> mesh = polylines(np.zeros((5, 3)), [2, 3], cell_data={"cluster_id": [0, 1]})
    >>> mesh.n_cells, mesh.n_points, mesh.lines.tolist()
    (2, 5, [2, 0, 1, 3, 2, 3, 4])
    """
    counts = np.asarray(counts, dtype=np.int64)
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    mesh = pv.PolyData()
    mesh.SetPoints(pv.vtk_points(np.ascontiguousarray(points, dtype=np.float32), deep=False))
    if len(counts):
        mesh.lines = pv.CellArray.from_arrays(offsets, np.arange(int(offsets[-1]), dtype=np.int64))
    for name, values in (point_data or {}).items():
        mesh.point_data[name] = np.ascontiguousarray(values)
    for name, values in (cell_data or {}).items():
        mesh.cell_data[name] = np.ascontiguousarray(values)
    for name, values in (field_data or {}).items():
        mesh.field_data[name] = values
    return mesh


def strands_mesh(groom, *, cells: str = "strips") -> pv.PolyData:
    """All strands of a groom in one ``PolyData`` (one actor, never one per strand).

    Point data: ``Normals``, ``TCoords`` (s along the strand, t around it),
    ``strand_id``, ``cluster_id`` and ``s`` (0 at the root, 1 at the tip);
    field data ``params`` holds the parameters as JSON. Hair shading's
    ``Tangents`` (:attr:`hairvtk.Groom.tangents` around each ring) are added
    by the view to its own shallow copy, so the groom's mesh stays as lean as
    the tessellation.

    Parameters
    ----------
    groom : hairvtk.Groom
    cells : {"strips", "quads"}, default: "strips"
        ``"strips"``: one triangle strip per band between two rings of samples
        (``samples_along - 1`` per strand; the representation VTK's own tube
        filter makes, drawn as the same triangles as the quads, in about half
        their connectivity memory). ``"quads"``: the sampling grid's
        quadrilaterals, built here (what a wireframe of the grid shows).

    Returns
    -------
    pyvista.PolyData
        ``n_strands * samples_along * samples_around`` points.
    """
    from .._checks import check_choice

    check_choice(cells, "cells", ("strips", "quads"))
    n, m_u, m_v, _ = groom.points.shape
    arrays = groom.topology()
    if cells == "strips":
        kwargs = {"strips": pv.CellArray.from_regular_cells(arrays["strips"])}
    else:
        kwargs = {"faces": grid_cells(n, m_u, m_v)}
    return polydata(
        groom.points.reshape(-1, 3),
        normals=groom.normals.reshape(-1, 3),
        tcoords=arrays["TCoords"],
        point_data={name: arrays[name] for name in ("strand_id", "cluster_id", "s")},
        field_data={"params": [groom.describe()]},
        **kwargs,
    )


def centerlines_mesh(groom) -> pv.PolyData:
    """One polyline per strand along its spine.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    pyvista.PolyData
        ``n_strands`` lines of ``samples_along`` points; point data ``strand_id``,
        ``cluster_id``, ``s`` and ``Tangents``, field data ``params``.
    """
    n, m, _ = groom.spines.shape
    lines = np.arange(n * m, dtype=np.int32).reshape(n, m)
    return polydata(
        groom.spines.reshape(-1, 3),
        lines=lines,
        point_data={
            "strand_id": np.repeat(np.arange(n, dtype=np.int32), m),
            "cluster_id": np.repeat(groom.cluster_ids.astype(np.int32), m),
            "s": np.tile(along_parameters(m), n),
            "Tangents": np.asarray(groom.tangents, dtype=np.float32).reshape(-1, 3),
        },
        field_data={"params": [groom.describe()]},
    )


def shape_mesh(shape) -> pv.PolyData:
    """A base :class:`~hairvtk.groom.shapes.Shape` as ``PolyData``.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape

    Returns
    -------
    pyvista.PolyData
        Its faces, normals and ``uv`` texture coordinates; field data ``area`` and ``base``.
    """
    return polydata(shape.points, faces=shape.faces.astype(np.int32), normals=shape.normals,
                    tcoords=shape.uv, field_data={"area": [shape.area], "base": [shape.kind]})


def tessellate(surface, resolution=(20, 20), *, cells: str = "quads") -> pv.PolyData:
    """A :class:`~hairvtk.nurbs.NurbsSurface` as ``PolyData``.

    Parameters
    ----------
    surface : NurbsSurface
    resolution : (int, int), default: (20, 20)
        Points in u and in v, ends of the domain included.
    cells : {"quads", "strips"}, default: "quads"
        Quadrilaterals, or one triangle strip per row of the grid.

    Returns
    -------
    pyvista.PolyData
        Points, exact unit normals ``Normals`` (``S_u x S_v``) and ``(u, v)``
        texture coordinates scaled to ``[0, 1]``.

    Examples
    --------
    >>> from hairvtk.mesh.bases import sphere_surface
    >>> mesh = tessellate(sphere_surface(1.0), (10, 12))
    >>> mesh.n_points, mesh.n_cells
    (120, 99)
    """
    from .._checks import check_choice, check_int

    n_u = check_int(resolution[0], "resolution[0]", minimum=2)
    n_v = check_int(resolution[1], "resolution[1]", minimum=2)
    check_choice(cells, "cells", ("quads", "strips"))
    u = np.linspace(*surface.domain_u, n_u)
    v = np.linspace(*surface.domain_v, n_v)
    uu, vv = np.meshgrid(np.linspace(0, 1, n_u), np.linspace(0, 1, n_v), indexing="ij")
    kwargs = {"faces": grid_cells(1, n_u, n_v)} if cells == "quads" else {
        "strips": grid_strips(1, n_u, n_v)}
    return polydata(surface.evaluate(u, v).reshape(-1, 3),
                    normals=surface.normals(u, v).reshape(-1, 3),
                    tcoords=np.column_stack([uu.ravel(), vv.ravel()]), **kwargs)
