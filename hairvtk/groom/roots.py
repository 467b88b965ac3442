"""Where strands grow: cluster centres and roots on each kind of base, as arrays.

How a cluster's strands gather around its centre:

* plane: the clusters tile the square in a ``ceil(sqrt(clusters))``-wide
  grid of cells (10 x 10 for 100), and each strand's root is uniform in its
  cluster's cell, at ``y = 0``;
* sphere and torus, ``roots="area"``: cluster centres are area-uniform on
  the exact NURBS surface; each strand sits in a square patch of side
  ``h = sqrt(min(4 / clusters, 0.04) * area)`` (measured on the surface at the centre)
  around it. Patches of a cluster's share of the area (side
  ``sqrt(area / clusters)``) would leave ``exp(-1)``, 37 %, of the surface
  bare between randomly placed centres; four shares leave ``exp(-4)``,
  under 2 %, while a cluster still gathers in one place. A patch never
  exceeds 4 % of the base, so fewer than 100 clusters stay separate tufts.
  Points and normals come from the exact surface, and one-strand clusters
  are area-uniform;
* ``roots="vertex"``: the paper's rule, every strand on a random vertex of
  the tessellated base; clusters then only share their twist;
* meshes: centres area-uniform on the triangles, each strand area-uniform on
  the triangles nearest its centre (about one cluster's share of the area).
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.spatial import cKDTree

#: Area of a cluster's patch on a NURBS base, in shares of ``area / clusters`` ...
PATCH_SHARES = 4.0
#: ... but never more than this fraction of the base, so few clusters stay tufts.
MAX_PATCH_FRACTION = 0.04


def plane_roots(shape, clusters, per_cluster, rng):
    """Roots uniform in each cluster's cell of a square grid on the plane."""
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


def _wrap(shape, u, v):
    (u0, u1), (v0, v1) = shape.surface.domain_u, shape.surface.domain_v
    v_span = v1 - v0
    if shape.kind == "sphere":  # across a pole: reflect u, turn half way round
        low, high = u < u0, u > u1
        u = np.where(low, 2 * u0 - u, np.where(high, 2 * u1 - u, u))
        v = v + np.where(low | high, v_span / 2, 0.0)
    else:
        u = u0 + np.mod(u - u0, u1 - u0)
    return np.clip(u, u0, u1), v0 + np.mod(v - v0, v_span)


def nurbs_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots, normals and texture coordinates on a NURBS base."""
    surface = shape.surface
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    n = clusters * per_cluster
    if mode == "vertex":
        n_u, n_v = shape.grid_shape
        pick = rng.integers(0, n_u * n_v, n)
        u = np.linspace(u0, u1, n_u)[pick // n_v]
        v = np.linspace(v0, v1, n_v)[pick % n_v]
    else:
        cu, cv = _area_uniform_parameters(surface, clusters, rng)
        s_u, s_v = surface.derivatives_at(cu, cv)
        h = np.sqrt(min(PATCH_SHARES / clusters, MAX_PATCH_FRACTION) * shape.area)
        du = np.minimum(h / np.maximum(np.linalg.norm(s_u, axis=-1), 1e-300), u1 - u0)
        dv = np.minimum(h / np.maximum(np.linalg.norm(s_v, axis=-1), 1e-300), v1 - v0)
        offsets = rng.random((clusters, per_cluster, 2)) - 0.5
        u = (cu[:, None] + offsets[..., 0] * du[:, None]).ravel()
        v = (cv[:, None] + offsets[..., 1] * dv[:, None]).ravel()
        u, v = _wrap(shape, u, v)
    points, normals = surface.sample(u, v)
    uv = np.column_stack([(v - v0) / (v1 - v0), 1.0 - (u - u0) / (u1 - u0)])
    return points, normals, uv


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


def mesh_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots on a triangulated mesh base."""
    n = clusters * per_cluster
    if mode == "vertex":
        pick = rng.integers(0, len(shape.points), n)
        return shape.points[pick], shape.normals[pick], shape.uv[pick]
    tri_points = shape.points[shape.faces]
    areas = 0.5 * np.linalg.norm(np.cross(tri_points[:, 1] - tri_points[:, 0],
                                          tri_points[:, 2] - tri_points[:, 0]), axis=1)
    cdf = np.cumsum(areas) / areas.sum()
    centre_tri = np.minimum(np.searchsorted(cdf, rng.random(clusters), side="right"), len(areas) - 1)
    centres, _, _ = _triangle_points(shape, centre_tri, rng)
    k = int(min(len(areas), max(1, round(len(areas) / clusters))))
    _, near = cKDTree(tri_points.mean(axis=1)).query(centres, k=k)
    near = np.asarray(near).reshape(clusters, k)
    local_cdf = np.cumsum(areas[near], axis=1)
    local_cdf /= local_cdf[:, -1:]
    draws = rng.random((clusters, per_cluster))
    slot = np.minimum((draws[..., None] >= local_cdf[:, None, :]).sum(axis=-1), k - 1)
    tri = np.take_along_axis(near, slot, axis=1).ravel()
    return _triangle_points(shape, tri, rng)


def place_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Dispatch on the base's kind; returns ``(points, normals, uv)``, cluster-major."""
    if shape.kind == "plane":
        return plane_roots(shape, clusters, per_cluster, rng)
    if shape.surface is not None:
        return nurbs_roots(shape, clusters, per_cluster, rng, mode=mode)
    return mesh_roots(shape, clusters, per_cluster, rng, mode=mode)
