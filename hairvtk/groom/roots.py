"""Where strands grow: cluster centres and roots on each kind of base, as arrays.

Clusters tile the base (``roots="area"``, the default): every cluster is the
Voronoi cell of its centre, the part of the base nearer to that centre than
to any other, and its ``strands_per_cluster`` roots are uniform in that cell.
The cells cover the base without gaps or overlap, so a combed cluster (one
twist for all its strands) reads as one patch of parallel hair on any base.

* Centres: area-stratified on the base (a jittered grid through the
  sphere's and torus's area-preserving parametrization; independent draws
  on meshes), then relaxed by a few Lloyd steps
  (:data:`~hairvtk.groom.voronoi.LLOYD_STEPS`) towards blue noise, so the cells have near-equal
  areas and, with the same count in each, the strand density is near
  uniform (area-uniform centres alone leave cells from a tenth to three
  times the mean area, and as dense or sparse hair). A Lloyd step moves each
  centre to the mean of an area-uniform cloud of the base's points in its
  cell, snapped back to the nearest point of the cloud (so centres stay on
  the surface whatever its shape).
* Roots: candidates area-uniform on the exact surface (exact NURBS points
  and normals on the sphere and torus, whose area element factors into a
  function of ``u`` times one of ``v``: see :class:`hairvtk.groom.samplers._NurbsSampler`), each
  given to its nearest centre,
  drawn in rounds until every cell holds ``strands_per_cluster``; the first
  ones of each cell are kept, cluster-major. Every cluster holds the same
  count, the paper's "strands per cluster". One-strand clusters are their
  own centres, area-uniform (not relaxed: their roots stay a uniform random
  pattern, Clark-Evans ratio 1).
* Nearest means nearest in 3-D (a scipy ``cKDTree`` over the centres): on
  the sphere that is exactly the geodesic nearest (distance along the
  surface grows with the chord); on the torus and on meshes the two agree
  wherever the base's other parts are farther away than a cell is wide
  (the presets' torus: cells about 110 across, its tube 160 thick, its hole 640 across).
* The plane with a square number of clusters (the paper's 100) keeps its
  ``sqrt(clusters)``-wide grid: the grid's squares are exactly the Voronoi
  cells of their centres, so roots are drawn uniform in each square
  directly; other counts take the general rule above.
* ``roots="vertex"``: the paper's rule, every strand on a random vertex of
  the tessellated base; clusters then only share their twist.
"""

from __future__ import annotations

import numpy as np

from .samplers import base_sampler, plane_points
from .voronoi import voronoi_roots


def plane_grid_roots(shape, clusters, per_cluster, rng):
    """Roots uniform in each cluster's square of a ``sqrt(clusters)``-wide grid on the plane.

    Cluster ``k`` is the square in column ``k % n_cols`` and row
    ``k // n_cols`` (``n_cols = ceil(sqrt(clusters))``), counted from the
    corner at ``(-size / 2, -size / 2)`` of the plane's own ``(x, z)``.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A plane base (``kind="plane"``).
    clusters : int
        Number of clusters (squares), a square number for a full grid.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots in the world and the plane's normal at each.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    side = shape.size
    n_cols = int(np.ceil(np.sqrt(clusters)))
    cell = side / n_cols
    k = np.arange(clusters)
    corner = np.column_stack([k % n_cols, k // n_cols]) * cell - side / 2  # (x, z)
    offsets = rng.random((clusters, per_cluster, 2)) * cell
    xz = (corner[:, None, :] + offsets).reshape(-1, 2)
    axes = np.asarray(shape.axes)
    points = plane_points(xz, np.asarray(shape.origin), axes)
    normals = np.tile(axes[:, 1], (len(xz), 1))
    uv = xz / side + 0.5
    return points, normals, uv


def nurbs_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots, normals and texture coordinates on a NURBS base.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A sphere or torus (its ``surface`` set).
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: roots uniform in the clusters' Voronoi cells
        (:func:`~hairvtk.groom.voronoi.voronoi_roots`); ``"vertex"``: the paper's rule, each root
        on a random vertex of the tessellation.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    if mode == "vertex":
        surface = shape.surface
        (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
        n_u, n_v = shape.grid_shape
        pick = rng.integers(0, n_u * n_v, clusters * per_cluster)
        u = np.linspace(u0, u1, n_u)[pick // n_v]
        v = np.linspace(v0, v1, n_v)[pick % n_v]
        points, normals = surface.sample(u, v)
        uv = np.column_stack([(v - v0) / (v1 - v0), 1.0 - (u - u0) / (u1 - u0)])
        return points, normals, uv
    return voronoi_roots(base_sampler(shape), clusters, per_cluster, rng)


def mesh_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots on a triangulated mesh base.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A mesh base, its faces triangles.
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: roots uniform in the clusters' Voronoi cells
        (:func:`~hairvtk.groom.voronoi.voronoi_roots`); ``"vertex"``: the paper's rule, each root
        on a random vertex of the tessellation.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    if mode == "vertex":
        pick = rng.integers(0, len(shape.points), clusters * per_cluster)
        return shape.points[pick], shape.normals[pick], shape.uv[pick]
    return voronoi_roots(base_sampler(shape), clusters, per_cluster, rng)


def plane_roots(shape, clusters, per_cluster, rng):
    """Roots on the plane: the grid for a square number of clusters, else Voronoi cells.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A plane base.
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    if int(np.sqrt(clusters)) ** 2 == clusters:
        return plane_grid_roots(shape, clusters, per_cluster, rng)
    return voronoi_roots(base_sampler(shape), clusters, per_cluster, rng)


def place_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Dispatch on the base's kind; returns ``(points, normals, uv)``, cluster-major.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        The base.
    clusters, per_cluster : int
        Number of clusters, and roots in each.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: clusters are the Voronoi cells of relaxed centres (see
        the module's notes); ``"vertex"``: the paper's random vertices
        (ignored on the plane).

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates. Strand ``i`` belongs to cluster ``i // per_cluster``.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import sphere_shape
    >>> points, normals, uv = place_roots(sphere_shape(10.0), 6, 4, np.random.default_rng(0))
    >>> points.shape, bool(np.allclose(np.linalg.norm(points, axis=1), 10.0))
    ((24, 3), True)
    """
    if shape.kind == "plane":
        return plane_roots(shape, clusters, per_cluster, rng)
    if shape.surface is not None:
        return nurbs_roots(shape, clusters, per_cluster, rng, mode=mode)
    return mesh_roots(shape, clusters, per_cluster, rng, mode=mode)
