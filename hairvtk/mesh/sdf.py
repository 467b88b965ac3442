"""A mesh base's signed distances on a regular grid.

Built once here (VTK) and handed down as arrays.

:mod:`hairvtk.groom.dynamics` collides hair with a mesh base through this
grid (trilinear, numpy). The distances come from VTK's implicit polydata
distance (``pyvista.DataSet.compute_implicit_distance``), negative inside
(on the side the normals point away from).
"""

from __future__ import annotations

import numpy as np

#: Grid points along the longest side, and the margin around the mesh (a fraction of its size).
RESOLUTION, MARGIN = 40, 0.25


def signed_distance_grid(base, *, resolution: int = RESOLUTION, margin: float = MARGIN):
    """``(origin, spacing, values)``: signed distances to ``base`` at the points of a regular grid.

    Parameters
    ----------
    base : Shape or pyvista.PolyData
        A base :class:`~hairvtk.groom.shapes.Shape` (its triangles) or any surface.
    resolution : int, default: 40
        Grid points along the longest side of the padded bounding box.
    margin : float, default: 0.25
        Padding around the mesh's bounding box, a fraction of its diagonal.

    Returns
    -------
    origin : (3,) ndarray
    spacing : (3,) ndarray
    values : (nx, ny, nz) ndarray
        ``values[i, j, k]`` at ``origin + (i, j, k) * spacing``.

    Examples
    --------
    >>> import pyvista as pv
    >>> origin, spacing, values = signed_distance_grid(pv.Sphere(radius=1.0), resolution=16)
    >>> bool(values.min() < 0 < values.max())
    True
    """
    import pyvista as pv

    from .polydata import shape_mesh

    surface = base if isinstance(base, pv.DataSet) else shape_mesh(base)
    surface = surface.extract_surface(algorithm=None).triangulate() if not isinstance(
        surface, pv.PolyData) else surface.triangulate()
    low = np.array(surface.bounds[0::2], float)
    high = np.array(surface.bounds[1::2], float)
    pad = margin * float(np.linalg.norm(high - low))
    low, high = low - pad, high + pad
    step = float((high - low).max()) / (int(resolution) - 1)
    dims = np.maximum(np.ceil((high - low) / step).astype(int) + 1, 2)
    grid = pv.ImageData(dimensions=tuple(int(d) for d in dims), spacing=(step,) * 3, origin=low)
    distances = grid.compute_implicit_distance(surface)["implicit_distance"]
    values = np.asarray(distances, float).reshape(tuple(dims[::-1])).transpose(2, 1, 0)
    return low, np.full(3, step), np.ascontiguousarray(values)
