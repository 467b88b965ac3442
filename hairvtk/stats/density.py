"""Density statistics: strands per area, cluster footprints, cell counts, root spacing.

Pure numpy and scipy on a groom's arrays; :func:`hairvtk.mesh.density_mesh`
shows :func:`cell_counts` on the base as ``pyvista.PolyData``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, cKDTree

from .._checks import check_array, check_float, check_int
from ..nurbs.exact import dot3

#: Gauss-Legendre points per direction when integrating a NURBS cell's area.
GAUSS_POINTS = 6


def strands_per_area(groom) -> float:
    """Strands per unit area of the base: ``n_strands / base area``.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    float

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=4, strands_per_cluster=25, base_size=10.0, parts=2))
    >>> strands_per_area(groom)  # 100 strands on a 10 x 10 square
    1.0
    """
    return float(groom.n_strands / groom.shape.area)


def base_perimeter(shape) -> float:
    """Length of the base's boundary: ``4 * size`` for the plane, 0 for the closed sphere and torus.

    A mesh base's boundary is the total length of the edges used by only one face.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.BaseShape
        The base.

    Returns
    -------
    float
        The boundary's length, in the base's units.

    Examples
    --------
    >>> from hairvtk.groom.shapes import plane_shape, sphere_shape
    >>> base_perimeter(plane_shape(10.0)), base_perimeter(sphere_shape(1.0))
    (40.0, 0.0)
    """
    if shape.kind == "plane":
        return float(4 * shape.size)
    if shape.kind in ("sphere", "torus"):
        return 0.0
    faces = np.asarray(shape.faces)
    edges = np.stack([faces, np.roll(faces, -1, axis=1)], axis=-1).reshape(-1, 2)
    edges = np.sort(edges, axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    once = unique[counts == 1]
    return float(np.linalg.norm(shape.points[once[:, 0]] - shape.points[once[:, 1]], axis=1).sum())


def _cluster_index(cluster_ids):
    ids = check_array(cluster_ids, "cluster_ids", ndim=1, dtype=np.int64)
    if ids.size and ids.min() < 0:
        raise ValueError(f"cluster_ids must be >= 0, got {ids.min()}")
    return ids, (int(ids.max()) + 1 if ids.size else 0)


def cluster_areas(roots, directions, cluster_ids) -> np.ndarray:
    """Footprint of every cluster: the area of the convex hull of its roots.

    The roots of a cluster are projected onto the tangent plane at their
    mean, normal to their mean direction, and the hull is taken there (a
    flat approximation of a small patch of a curved base). The hull of
    ``k`` uniform points underestimates the region they were drawn from:
    for a square the expected shortfall is about ``(8/3) ln(k) / k``
    (Renyi and Sulanke 1963), 21 % for 50 strands.

    Parameters
    ----------
    roots : (n, 3) ndarray
    directions : (n, 3) ndarray
        Unit base normals at the roots.
    cluster_ids : (n,) int ndarray
        Cluster of every root, ``0 <= id < n_clusters``.

    Returns
    -------
    (n_clusters,) ndarray
        ``n_clusters = cluster_ids.max() + 1``; NaN for a cluster with
        fewer than 3 roots or collinear roots.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0, 0, 0], [2, 0, 0], [2, 0, 2], [0, 0, 2], [1, 0, 1]], float)
    >>> up = np.tile([0.0, 1.0, 0.0], (5, 1))
    >>> cluster_areas(square, up, np.zeros(5, int))
    array([4.])
    """
    from ..groom.growth import tangent_frames

    roots = check_array(roots, "roots", shape=(None, 3))
    directions = check_array(directions, "directions", shape=(len(roots), 3))
    ids, n_clusters = _cluster_index(cluster_ids)
    if len(ids) != len(roots):
        raise ValueError(f"cluster_ids must have length {len(roots)}, got {len(ids)}")
    areas = np.full(n_clusters, np.nan)
    order = np.argsort(ids, kind="stable")
    bounds = np.searchsorted(ids[order], np.arange(n_clusters + 1))
    for c in range(n_clusters):  # one hull per cluster: a few hundred at most
        members = order[bounds[c]:bounds[c + 1]]
        if len(members) < 3:
            continue
        normal = directions[members].mean(axis=0)
        norm = np.linalg.norm(normal)
        if norm < 1e-12:
            continue
        t1, t2 = tangent_frames((normal / norm)[None])
        local = roots[members] - roots[members].mean(axis=0)
        flat = np.column_stack([dot3(local.T, t1[0]), dot3(local.T, t2[0])])
        try:
            areas[c] = ConvexHull(flat).volume  # a 2-D hull's "volume" is its area
        except Exception:  # noqa: BLE001 - qhull refuses collinear points: no area
            continue
    return areas


def cluster_density(groom) -> np.ndarray:
    """Strands per unit area of every cluster: its strand count over its hull area.

    See :func:`cluster_areas` for the footprint and its bias (the hull is
    smaller than the cluster's region, so this reads high).

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    (n_clusters,) ndarray
        NaN where the footprint is undefined.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=4, strands_per_cluster=50, base_size=20.0, parts=2))
    >>> density = cluster_density(groom)  # each cluster's cell is 10 x 10: 0.5 per unit area
    >>> density.shape, bool(np.all((density > 0.5) & (density < 0.7)))
    ((4,), True)
    """
    ids, n_clusters = _cluster_index(groom.cluster_ids)
    counts = np.bincount(ids, minlength=n_clusters)
    return counts / cluster_areas(groom.roots, groom.directions, ids)


def _grid_axes(shape):
    """Sorted distinct texture coordinates ``(xs, ys)`` of a base's uv grid.

    None if the base is not a quad grid in uv.
    """
    faces = np.asarray(shape.faces)
    if faces.ndim != 2 or faces.shape[1] != 4:
        return None
    uv = np.round(np.asarray(shape.uv, dtype=float), 12)
    xs, ys = np.unique(uv[:, 0]), np.unique(uv[:, 1])
    if len(xs) < 2 or len(ys) < 2 or len(xs) * len(ys) != len(uv) or \
            len(faces) != (len(xs) - 1) * (len(ys) - 1):
        return None
    return xs, ys


def _grid_lookup(shape, xs, ys):
    """``table[ix, iy]`` = the face whose uv rectangle starts at ``(xs[ix], ys[iy])``."""
    corner = np.round(shape.uv[shape.faces], 12).min(axis=1)  # (n_faces, 2)
    table = np.full((len(xs) - 1, len(ys) - 1), -1, dtype=np.int64)
    rows, columns = np.searchsorted(xs, corner[:, 0]), np.searchsorted(ys, corner[:, 1])
    table[rows, columns] = np.arange(len(shape.faces))
    return table


def _gauss_cell_areas(shape, xs, ys, table):
    """Surface area of every uv cell of a NURBS base.

    Gauss-Legendre with :data:`GAUSS_POINTS` points per direction on every
    piece of a cell between the surface's knots, where the rational
    parametrization is smooth, so the areas are exact to rounding.
    """
    surface = shape.surface
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    nodes, weights = np.polynomial.legendre.leggauss(GAUSS_POINTS)

    def pieces(edges, knots):  # Gauss nodes, weights and owning cell of every piece of ``edges``
        inside = knots[(knots > edges[0]) & (knots < edges[-1])]
        refined = np.unique(np.concatenate([edges, inside]))
        lo, hi = refined[:-1, None], refined[1:, None]
        owner = np.searchsorted(edges, 0.5 * (lo + hi).ravel()) - 1
        return (0.5 * (lo + hi) + 0.5 * (hi - lo) * nodes).ravel(), 0.5 * (hi - lo) * weights, owner

    # shapes.nurbs_shape: uv = ((v - v0) / (v1 - v0), 1 - (u - u0) / (u1 - u0))
    x_nodes, x_weights, x_owner = pieces(xs, (np.asarray(surface.knots_v) - v0) / (v1 - v0))
    y_nodes, y_weights, y_owner = pieces(ys, 1.0 - (np.asarray(surface.knots_u) - u0) / (u1 - u0))
    jac = surface.area_elements(u0 + (1.0 - y_nodes) * (u1 - u0), v0 + x_nodes * (v1 - v0))
    jac = jac.reshape(len(y_owner), GAUSS_POINTS, len(x_owner), GAUSS_POINTS)
    piece = np.einsum("aibj,ai,bj->ba", jac, y_weights, x_weights) * (u1 - u0) * (v1 - v0)
    cell = np.zeros((len(xs) - 1, len(ys) - 1))
    np.add.at(cell, (x_owner[:, None], y_owner[None, :]), piece)
    areas = np.empty(len(shape.faces))
    areas[table.ravel()] = cell.ravel()
    return areas


def _polygon_areas(points, faces):
    """Areas of planar polygons (triangles or quads) by the fan of cross products."""
    corners = points[faces]
    total = np.zeros(len(faces))
    for k in range(1, faces.shape[1] - 1):
        total += 0.5 * np.linalg.norm(np.cross(corners[:, k] - corners[:, 0],
                                               corners[:, k + 1] - corners[:, 0]), axis=1)
    return total


def cell_counts(shape, roots, root_uv):
    """Roots in each face of the base and each face's surface area.

    On a base that is a quad grid in texture coordinates (plane, sphere,
    torus) every root goes to the cell containing its ``uv``, and the area
    of a NURBS cell is integrated on the exact surface; on other meshes a
    root goes to the face with the nearest centroid and areas are those of
    the flat faces. Areas are scaled to sum to ``shape.area``.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
    roots : (n, 3) ndarray
    root_uv : (n, 2) ndarray

    Returns
    -------
    counts : (n_faces,) int ndarray
    areas : (n_faces,) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import plane_shape
    >>> shape = plane_shape(2.0, resolution=(3, 3))  # four 1 x 1 cells
    >>> uv = np.array([[0.1, 0.1], [0.2, 0.3], [0.9, 0.9]])
    >>> counts, areas = cell_counts(shape, np.zeros((3, 3)), uv)
    >>> counts.tolist(), areas.tolist()
    ([2, 0, 0, 1], [1.0, 1.0, 1.0, 1.0])
    """
    roots = check_array(roots, "roots", shape=(None, 3))
    root_uv = check_array(root_uv, "root_uv", shape=(len(roots), 2))
    faces = np.asarray(shape.faces)
    axes = _grid_axes(shape)
    if axes is not None:
        xs, ys = axes
        table = _grid_lookup(shape, xs, ys)
        ix = np.clip(np.searchsorted(xs, root_uv[:, 0], side="right") - 1, 0, len(xs) - 2)
        iy = np.clip(np.searchsorted(ys, root_uv[:, 1], side="right") - 1, 0, len(ys) - 2)
        cell = table[ix, iy]
        if shape.surface is not None:
            areas = _gauss_cell_areas(shape, xs, ys, table)
        else:
            areas = _polygon_areas(shape.points, faces)
    else:
        centroids = shape.points[faces].mean(axis=1)
        _, cell = cKDTree(centroids).query(roots)
        areas = _polygon_areas(shape.points, faces)
    areas = areas * (shape.area / areas.sum())
    return np.bincount(cell, minlength=len(faces)), areas


def nearest_neighbor_distances(points, *, sphere_radius: float | None = None) -> np.ndarray:
    """Distance from every point to its nearest other point (scipy's ``cKDTree``).

    Parameters
    ----------
    points : (n, 3) ndarray
        At least two points.
    sphere_radius : float, optional
        The points lie on a sphere of this radius centred at the origin:
        return great-circle distances ``2 R asin(c / 2R)`` instead of chords
        ``c`` (the nearest neighbour is the same under both).

    Returns
    -------
    (n,) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> nearest_neighbor_distances(np.array([[0, 0, 0], [3, 0, 0], [3, 4, 0]], float))
    array([3., 3., 4.])
    >>> quarter = nearest_neighbor_distances(np.array([[1, 0, 0], [0, 1, 0]], float),
    ...                                      sphere_radius=1.0)
    >>> bool(np.allclose(quarter, np.pi / 2))
    True
    """
    points = check_array(points, "points", shape=(None, 3))
    if len(points) < 2:
        raise ValueError(f"points must hold at least 2 points, got {len(points)}")
    distances, _ = cKDTree(points).query(points, k=2)
    chord = distances[:, 1]
    if sphere_radius is None:
        return chord
    radius = check_float(sphere_radius, "sphere_radius", minimum=0.0, strict_minimum=True)
    return 2.0 * radius * np.arcsin(np.clip(chord / (2.0 * radius), 0.0, 1.0))


def root_spacing(groom) -> np.ndarray:
    """Nearest-neighbour distances between a groom's roots (great-circle on the sphere).

    Parameters
    ----------
    groom : hairvtk.Groom
        A groom with a base.

    Returns
    -------
    (n_strands,) ndarray
        Each root's distance to its nearest other root.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> root_spacing(grow(HairParams(clusters=4, strands_per_cluster=5, parts=2))).shape
    (20,)
    """
    radius = groom.shape.size if groom.shape.kind == "sphere" else None
    return nearest_neighbor_distances(groom.roots, sphere_radius=radius)


def expected_nn_distance(n: int, area: float, *, perimeter: float = 0.0) -> float:
    """Mean nearest-neighbour distance of ``n`` uniform random points in a region.

    ``0.5 sqrt(A / n)`` on a surface without boundary (Clark and Evans,
    "Distance to nearest neighbor as a measure of spatial relationships in
    populations", Ecology 35, 1954), plus Donnelly's edge correction
    ``(0.0514 + 0.041 / sqrt(n)) P / n`` for a region of perimeter ``P``
    (K. P. Donnelly, "Simulations to determine the variance and edge effect
    of total nearest neighbour distance", 1978; fitted for rectangles).

    Parameters
    ----------
    n : int
        The number of points.
    area : float
        The region's area.
    perimeter : float, default: 0.0
        The region's boundary length (0 for a closed surface).

    Returns
    -------
    float
        The expected mean nearest-neighbour distance.

    Examples
    --------
    >>> expected_nn_distance(100, 100.0)
    0.5
    """
    n = check_int(n, "n", minimum=2)
    area = check_float(area, "area", minimum=0.0, strict_minimum=True)
    perimeter = check_float(perimeter, "perimeter", minimum=0.0)
    return float(0.5 * np.sqrt(area / n) + (0.0514 + 0.041 / np.sqrt(n)) * perimeter / n)


def clark_evans(points, area: float, *, perimeter: float = 0.0,
                sphere_radius: float | None = None) -> float:
    """Clark-Evans ratio: mean nearest-neighbour distance over its value for uniform random points.

    ``R < 1``: clustered; ``R ~ 1``: uniform random (Poisson); ``R > 1``:
    regular (2.149 at most, a hexagonal lattice). The standard error of
    ``R`` under complete spatial randomness is ``0.523 / sqrt(n)``.

    Parameters
    ----------
    points : (n, 3) ndarray
    area : float
        Area of the region the points may occupy.
    perimeter : float, default: 0.0
        Its boundary length, for Donnelly's edge correction (see
        :func:`expected_nn_distance`). Without it, points near an edge have
        farther neighbours and ``R`` reads high (by about 4 % for 1000
        points in a square). A closed surface (sphere, torus) has none.
    sphere_radius : float, optional
        Measure great-circle distances on this sphere (centred at the origin).

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.stack(np.meshgrid(np.arange(10.0), [0.0], np.arange(10.0)), -1).reshape(-1, 3)
    >>> round(clark_evans(grid, 100.0), 3)  # a square lattice is regular
    2.0
    """
    distances = nearest_neighbor_distances(points, sphere_radius=sphere_radius)
    return float(distances.mean() / expected_nn_distance(len(distances), area, perimeter=perimeter))
