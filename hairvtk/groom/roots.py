"""Where strands grow: cluster centres and roots on each kind of base, as arrays.

Clusters tile the base (``roots="area"``, the default): every cluster is the
Voronoi cell of its centre, the part of the base nearer to that centre than
to any other, and its ``strands_per_cluster`` roots are uniform in that cell.
The cells cover the base without gaps or overlap, so a combed cluster (one
twist for all its strands) reads as one patch of parallel hair on any base.

* Centres: area-uniform on the base, then relaxed by a few Lloyd steps
  (:data:`LLOYD_STEPS`) towards blue noise, so the cells have near-equal
  areas and, with the same count in each, the strand density is near
  uniform (area-uniform centres alone leave cells from a tenth to three
  times the mean area, and as dense or sparse hair). A Lloyd step moves each
  centre to the mean of an area-uniform cloud of the base's points in its
  cell, snapped back to the nearest point of the cloud (so centres stay on
  the surface whatever its shape).
* Roots: candidates area-uniform on the exact surface (exact NURBS points
  and normals on the sphere and torus), each given to its nearest centre,
  drawn in rounds until every cell holds ``strands_per_cluster``; the first
  ones of each cell are kept, cluster-major. Every cluster holds the same
  count, the paper's "strands per cluster". One-strand clusters are their
  own centres, area-uniform (not relaxed: their roots stay a uniform random
  pattern, Clark-Evans ratio 1).
* Nearest means nearest in 3-D (a scipy ``cKDTree`` over the centres): on
  the sphere that is exactly the geodesic nearest (distance along the
  surface grows with the chord); on the torus and on meshes the two agree
  wherever the base's other parts are farther away than a cell is wide
  (the presets' torus: cells about 160 across, the hole 600 across).
* The plane with a square number of clusters (the paper's 100) keeps its
  ``sqrt(clusters)``-wide grid: the grid's squares are exactly the Voronoi
  cells of their centres, so roots are drawn uniform in each square
  directly; other counts take the general rule above.
* ``roots="vertex"``: the paper's rule, every strand on a random vertex of
  the tessellated base; clusters then only share their twist.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.spatial import cKDTree

#: Lloyd relaxation steps of the cluster centres (blue-noise cells of near-equal area).
LLOYD_STEPS = 4
#: Points of the area-uniform cloud per cluster the Lloyd steps average over.
CLOUD_PER_CLUSTER = 24
#: Candidate rounds before giving up on filling every cell (never reached on relaxed cells).
MAX_ROUNDS = 200


def plane_grid_roots(shape, clusters, per_cluster, rng):
    """Roots uniform in each cluster's square of a ``sqrt(clusters)``-wide grid on the plane."""
    side = shape.size
    n_cols = int(np.ceil(np.sqrt(clusters)))
    cell = side / n_cols
    k = np.arange(clusters)
    corner = np.column_stack([k % n_cols, k // n_cols]) * cell - side / 2  # (x, z)
    offsets = rng.random((clusters, per_cluster, 2)) * cell
    xz = (corner[:, None, :] + offsets).reshape(-1, 2)
    points = np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]])
    normals = np.tile([0.0, 1.0, 0.0], (len(xz), 1))
    uv = xz / side + 0.5
    return points, normals, uv


@functools.lru_cache(maxsize=16)
def _area_bound(surface, grid=96):
    """An upper bound of ``|S_u x S_v|``: 1.05 x its largest value on a ``grid x grid`` sampling.

    Kept per surface object (the built-in bases are shared between grooms).
    """
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    return 1.05 * float(surface.area_elements(np.linspace(u0, u1, grid),
                                              np.linspace(v0, v1, grid)).max())


def _area_uniform_parameters(surface, n, rng):
    """``(u, v)`` distributed by area on a NURBS surface (rejection under a grid bound)."""
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    bound = _area_bound(surface)
    us, vs, have = [], [], 0
    while have < n:  # a few rounds of vectorized proposals
        m = max(64, int(1.6 * (n - have)))
        u = u0 + (u1 - u0) * rng.random(m)
        v = v0 + (v1 - v0) * rng.random(m)
        s_u, s_v = surface.derivatives_at(u, v)
        keep = rng.random(m) * bound < np.linalg.norm(np.cross(s_u, s_v), axis=-1)
        us.append(u[keep])
        vs.append(v[keep])
        have += int(keep.sum())
    return np.concatenate(us)[:n], np.concatenate(vs)[:n]


def _nurbs_sampler(shape):
    """``sample(n, rng) -> (points, normals, uv)``: area-uniform on the exact NURBS surface."""
    surface = shape.surface
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v

    def sample(n, rng):
        u, v = _area_uniform_parameters(surface, n, rng)
        points, normals = surface.sample(u, v)
        uv = np.column_stack([(v - v0) / (v1 - v0), 1.0 - (u - u0) / (u1 - u0)])
        return points, normals, uv

    return sample


def _plane_sampler(shape):
    """``sample(n, rng)``: uniform on the square plane ``y = 0``."""
    side = shape.size

    def sample(n, rng):
        xz = (rng.random((n, 2)) - 0.5) * side
        points = np.column_stack([xz[:, 0], np.zeros(n), xz[:, 1]])
        return points, np.tile([0.0, 1.0, 0.0], (n, 1)), xz / side + 0.5

    return sample


def _triangle_points(shape, tri, rng):
    """Area-uniform points in triangles ``tri`` with blended vertex normals and uv."""
    a, b = rng.random((2, tri.size))
    flip = a + b > 1
    a, b = np.where(flip, 1 - a, a), np.where(flip, 1 - b, b)
    weights = np.column_stack([1 - a - b, a, b])  # (n, 3)
    corners = shape.faces[tri]  # (n, 3)

    def blend(values):
        return np.einsum("nc,nck->nk", weights, values[corners])

    normals = blend(shape.normals)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return blend(shape.points), normals, blend(shape.uv)


def _mesh_sampler(shape):
    """``sample(n, rng)``: area-uniform on a triangle mesh."""
    tri_points = shape.points[shape.faces]
    areas = 0.5 * np.linalg.norm(np.cross(tri_points[:, 1] - tri_points[:, 0],
                                          tri_points[:, 2] - tri_points[:, 0]), axis=1)
    cdf = np.cumsum(areas) / areas.sum()

    def sample(n, rng):
        tri = np.minimum(np.searchsorted(cdf, rng.random(n), side="right"), len(areas) - 1)
        return _triangle_points(shape, tri, rng)

    return sample


def relaxed_centers(sample, clusters, rng, *, steps=LLOYD_STEPS):
    """Cluster centres ``(clusters, 3)``: area-uniform, then ``steps`` Lloyd steps on a point cloud.

    Parameters
    ----------
    sample : callable
        ``sample(n, rng) -> (points, normals, uv)`` area-uniform on the base.
    clusters : int
    rng : numpy.random.Generator
    steps : int, default: LLOYD_STEPS

    Returns
    -------
    (clusters, 3) ndarray
        Points of the base.
    """
    centers = sample(clusters, rng)[0]
    if steps == 0 or clusters == 1:
        return centers
    cloud = sample(CLOUD_PER_CLUSTER * clusters, rng)[0]
    cloud_tree = cKDTree(cloud)
    for _ in range(steps):  # over the (few) steps; every centre at once
        _, owner = cKDTree(centers).query(cloud)
        counts = np.bincount(owner, minlength=clusters)
        sums = np.zeros((clusters, 3))
        np.add.at(sums, owner, cloud)
        has = counts > 0
        means = sums[has] / counts[has, None]
        centers = centers.copy()
        centers[has] = cloud[cloud_tree.query(means)[1]]  # back onto the base
    return centers


def voronoi_roots(sample, clusters, per_cluster, rng):
    """``per_cluster`` roots uniform in each cluster's Voronoi cell, cluster-major.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
    uv : (clusters * per_cluster, 2) ndarray
    """
    if per_cluster == 1:  # each root is its own cell's centre: area-uniform, not relaxed
        return sample(clusters, rng)
    centers = relaxed_centers(sample, clusters, rng)
    tree = cKDTree(centers)
    n = clusters * per_cluster
    pieces, owners = [], []
    filled = np.zeros(clusters, dtype=np.int64)
    for _ in range(MAX_ROUNDS):  # rounds of candidates, all at once; a few on relaxed cells
        points, normals, uv = sample(n, rng)
        owner = tree.query(points)[1]
        pieces.append((points, normals, uv))
        owners.append(owner)
        filled += np.bincount(owner, minlength=clusters)
        if filled.min() >= per_cluster:
            break
    else:
        raise ValueError(f"clusters: could not fill every cell with {per_cluster} strands after "
                         f"{MAX_ROUNDS} rounds (a cell of the base too small for its centre)")
    owner = np.concatenate(owners)
    order = np.argsort(owner, kind="stable")  # cluster-major, candidates in draw order
    starts = np.searchsorted(owner[order], np.arange(clusters))
    pick = order[(starts[:, None] + np.arange(per_cluster)).ravel()]
    return tuple(np.concatenate([piece[i] for piece in pieces])[pick] for i in range(3))


def nurbs_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots, normals and texture coordinates on a NURBS base."""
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
    return voronoi_roots(_nurbs_sampler(shape), clusters, per_cluster, rng)


def mesh_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots on a triangulated mesh base."""
    if mode == "vertex":
        pick = rng.integers(0, len(shape.points), clusters * per_cluster)
        return shape.points[pick], shape.normals[pick], shape.uv[pick]
    return voronoi_roots(_mesh_sampler(shape), clusters, per_cluster, rng)


def plane_roots(shape, clusters, per_cluster, rng):
    """Roots on the plane: the grid for a square number of clusters, else Voronoi cells."""
    if int(np.sqrt(clusters)) ** 2 == clusters:
        return plane_grid_roots(shape, clusters, per_cluster, rng)
    return voronoi_roots(_plane_sampler(shape), clusters, per_cluster, rng)


def place_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Dispatch on the base's kind; returns ``(points, normals, uv)``, cluster-major.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
    clusters, per_cluster : int
    rng : numpy.random.Generator
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: clusters are the Voronoi cells of relaxed centres (see
        the module's notes); ``"vertex"``: the paper's random vertices
        (ignored on the plane).

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
    uv : (clusters * per_cluster, 2) ndarray
        Strand ``i`` belongs to cluster ``i // per_cluster``.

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


def sample_base(shape, n, rng):
    """``n`` points ``(points, normals, uv)`` area-uniform on any base (exact on NURBS bases).

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import plane_shape
    >>> points, normals, uv = sample_base(plane_shape(2.0), 5, np.random.default_rng(0))
    >>> points.shape, bool(np.all(points[:, 1] == 0))
    ((5, 3), True)
    """
    if shape.kind == "plane":
        return _plane_sampler(shape)(n, rng)
    if shape.surface is not None:
        return _nurbs_sampler(shape)(n, rng)
    return _mesh_sampler(shape)(n, rng)
