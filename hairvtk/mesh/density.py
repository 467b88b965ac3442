"""The base with the strand density of every cell, as ``PolyData``."""

from __future__ import annotations

import numpy as np

from .._checks import check_int
from ..stats.density import cell_counts
from .polydata import shape_mesh


def density_mesh(groom, *, resolution: int | None = None):
    """The base as ``pyvista.PolyData`` with the strand density of every cell.

    Parameters
    ----------
    groom : hairvtk.Groom
    resolution : int, optional
        Tessellate the base as with ``HairParams(base_resolution=resolution)``
        instead of the groom's own tessellation (plane, sphere and torus).

    Returns
    -------
    pyvista.PolyData
        Cell data ``strand_density`` (roots per unit area), ``strand_count``
        and ``cell_area`` (see :func:`cell_counts`); point data and field
        data as :attr:`hairvtk.Groom.base`.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=9, strands_per_cluster=20, parts=2))
    >>> mesh = density_mesh(groom, resolution=6)
    >>> mesh.n_cells, int(mesh.cell_data["strand_count"].sum())
    (36, 180)
    """
    shape = groom.shape
    if resolution is not None:
        resolution = check_int(resolution, "resolution", minimum=3, maximum=4096)
        if shape.kind not in ("plane", "sphere", "torus"):
            raise ValueError("resolution applies to the plane, sphere and torus, "
                             f"not a {shape.kind} base")
        from ..groom.growing import make_shape

        shape = make_shape(groom.params.replace(base_resolution=resolution))
    counts, areas = cell_counts(shape, groom.roots, groom.root_uv)
    mesh = shape_mesh(shape)
    mesh.cell_data["strand_count"] = counts.astype(np.int64)
    mesh.cell_data["cell_area"] = areas
    mesh.cell_data["strand_density"] = counts / areas
    mesh.cell_data.active_scalars_name = "strand_density"
    return mesh
