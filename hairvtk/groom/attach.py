"""Roots bound to their surface: texture coordinates on a base, and the base through the roots.

Pipelines attach a groom to its surface by each root's texture coordinates
``(u, v)``: Blender's ``surface_uv_coordinate`` (Deform Curves on Surface,
Snap to Surface), Unreal's ``groom_root_uv``. That holds only where the
point of the base's *mesh* at a root's ``(u, v)`` is the root itself. Here:

* :func:`project_roots`: the ``(u, v)`` of points on a base, the base's
  nearest point to each: exact on the NURBS sphere and torus (Gauss-Newton
  steps on the surface from the nearest tessellation vertex), the plane (its
  own frame), and triangle meshes (the nearest point of every triangle that
  could hold it, barycentric texture coordinates). A loaded groom's roots
  get their ``root_uv`` this way.
* :func:`locate_uv`: the triangle of a mesh whose texture coordinates hold a
  ``(u, v)``, and where in it (what an importer's reverse UV lookup does),
  and :func:`points_at_uv` the mesh's point there.
* :func:`mesh_through_roots`: the base as a triangle mesh with a vertex at
  every root its tessellation misses (a grown sphere's roots lie on the exact
  surface, between the tessellation's flat triangles; a loaded file's roots
  lie off a fitted base), each vertex at the root with the root's ``(u, v)``,
  so that the mesh's point at a root's ``(u, v)`` is the root.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["locate_uv", "mesh_through_roots", "points_at_uv", "project_roots", "triangles"]

#: Gauss-Newton steps at most when projecting onto a NURBS base (they converge in a few).
MAX_STEPS = 30
#: Triangles (by centroid) first tried for each query of :func:`locate_uv` and the mesh projection.
NEAREST = 8
#: Triangles (by centroid) first tried for each ``(u, v)`` of :func:`locate_uv`; the queries
#: none of them holds are tried again among eight times as many.
UV_NEAREST = 4
#: Cells a triangle in the grid :func:`locate_uv` first looks a ``(u, v)`` up in (at most
#: ``MAX_SIDE`` a side), and the most triangles a cell may list, and list on average (more:
#: that grid is not used, the search alone is).
CELLS_PER_TRIANGLE, MAX_SIDE, CELL_WIDTH, CELL_LISTINGS = 16, 1024, 32, 4
#: Barycentric coordinates this far below 0 still count as inside a triangle (round-off on edges).
INSIDE = 1e-9


def triangles(shape) -> np.ndarray:
    """The base's faces as triangles ``(n_triangles, 3)`` int64 (a quad ``abcd``: ``abc``, ``acd``).

    Parameters
    ----------
    shape : Shape
        A base (:func:`hairvtk.groom.model.base_shape`), its faces quads or triangles.

    Returns
    -------
    (n_triangles, 3) int64 ndarray
        Indices into ``shape.points``.

    Examples
    --------
    >>> from hairvtk.groom.shapes import plane_shape
    >>> triangles(plane_shape(2.0, resolution=(2, 2))).tolist()
    [[0, 2, 3], [0, 3, 1]]
    """
    faces = np.asarray(shape.faces, dtype=np.int64)
    if faces.shape[1] == 3:
        return faces
    return np.concatenate([faces[:, [0, 1, 2]], faces[:, [0, 2, 3]]], axis=1).reshape(-1, 3)


# ---------------------------------------------------------------- projection onto a base


def project_roots(shape, points):
    """The nearest point of the base to each point, with its texture coordinates and normal.

    Parameters
    ----------
    shape : Shape
        The base.
    points : (n, 3) array_like

    Returns
    -------
    uv : (n, 2) float64 ndarray
        Texture coordinates, as the base's own (``Shape.uv``) and a grown
        groom's ``root_uv`` are laid out.
    normals : (n, 3) float64 ndarray
        Unit normals there.
    nearest : (n, 3) float64 ndarray
        The base's points.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import sphere_shape
    >>> uv, normals, nearest = project_roots(sphere_shape(10.0), [[0.0, 12.0, 6.0], [0, -13.0, 0]])
    >>> nearest.round(6) + 0.0
    array([[  0.      ,   8.944272,   4.472136],
           [  0.      , -10.      ,   0.      ]])
    >>> uv.round(6) + 0.0  # v runs from the south pole (0) to the north pole (1)
    array([[0.25    , 0.652057],
           [0.75    , 0.5     ]])
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(points) == 0:
        return np.empty((0, 2)), np.empty((0, 3)), np.empty((0, 3))
    if shape.kind == "plane":
        return _project_plane(shape, points)
    if shape.surface is not None:
        return _project_nurbs(shape, points)
    return _project_mesh(shape, points)


def _project_plane(shape, points):
    axes, origin, side = np.asarray(shape.axes), np.asarray(shape.origin), float(shape.size)
    local = (points - origin) @ axes  # (x, height, z) in the plane's own frame
    xz = np.clip(local[:, [0, 2]], -side / 2, side / 2)
    nearest = origin + np.outer(xz[:, 0], axes[:, 0]) + np.outer(xz[:, 1], axes[:, 2])
    return xz / side + 0.5, np.tile(axes[:, 1], (len(points), 1)), nearest


def _project_nurbs(shape, points):
    """Gauss-Newton on ``|S(u, v) - p|^2`` from the nearest tessellation vertex.

    ``v`` wraps (both bases revolve), ``u`` wraps on the torus and stops at the sphere's poles.
    """
    surface = shape.surface
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    n_u, n_v = shape.grid_shape
    wrap_u = shape.kind == "torus"
    # start at the nearest vertex off the sphere's poles (where v says nothing, and no step
    # moves it)
    rows = np.arange(n_u) if wrap_u else np.arange(1, n_u - 1)
    grid = np.asarray(shape.points).reshape(n_u, n_v, 3)[rows].reshape(-1, 3)
    _, vertex = cKDTree(grid).query(points)
    u = np.linspace(u0, u1, n_u)[rows][vertex // n_v]
    v = np.linspace(v0, v1, n_v)[vertex % n_v]
    scale = max(float(shape.size), 1e-300)
    for _ in range(MAX_STEPS):  # Gauss-Newton steps, every point at once
        s = surface.points_at(u, v)
        s_u, s_v = surface.derivatives_at(u, v)
        r = points - s
        a, b, c = (np.einsum("ij,ij->i", x, y) for x, y in ((s_u, s_u), (s_u, s_v), (s_v, s_v)))
        g_u, g_v = np.einsum("ij,ij->i", s_u, r), np.einsum("ij,ij->i", s_v, r)
        damp = 1e-12 * (a + c) + 1e-300  # a pole's S_v = 0: no step in v there
        det = (a + damp) * (c + damp) - b * b
        du = ((c + damp) * g_u - b * g_v) / det
        dv = ((a + damp) * g_v - b * g_u) / det
        u = _wrap(u + du, u0, u1) if wrap_u else np.clip(u + du, u0, u1)
        v = _wrap(v + dv, v0, v1)
        step = np.sqrt(du * du * a + dv * dv * c)  # how far the point moved on the surface
        if float(step.max(initial=0.0)) <= 1e-13 * scale:
            break
    nearest, normals = surface.sample(u, v)
    uv = np.column_stack([(v - v0) / (v1 - v0), 1.0 - (u - u0) / (u1 - u0)])
    return uv, normals, nearest


def _wrap(t, low, high):
    return low + np.mod(t - low, high - low)


def _project_mesh(shape, points):
    """The nearest point of a triangle mesh.

    The triangles nearest by centroid come first, more until no other triangle can be nearer
    (centroid distance less its reach).
    """
    tri = triangles(shape)
    corners = np.asarray(shape.points, dtype=float)[tri]  # (m, 3, 3)
    centroids = corners.mean(axis=1)
    reach = float(np.linalg.norm(corners - centroids[:, None], axis=2).max())
    tree = cKDTree(centroids)
    best = np.full(len(points), np.inf)
    host = np.zeros(len(points), np.int64)
    weights = np.zeros((len(points), 3))
    todo = np.arange(len(points))
    k = min(NEAREST, len(tri))
    while todo.size:  # rounds of wider searches for the points still in doubt
        distance, index = tree.query(points[todo], k=k)
        distance, index = distance.reshape(len(todo), k), index.reshape(len(todo), k)
        for j in range(k):  # over the candidates, all points at once
            found, bary = _closest_on_triangles(points[todo], corners[index[:, j]])
            gap = np.linalg.norm(found - points[todo], axis=1)
            better = gap < best[todo]
            rows = todo[better]
            best[rows], host[rows], weights[rows] = gap[better], index[better, j], bary[better]
        settled = (k >= len(tri)) | (distance[:, -1] - reach >= best[todo])
        todo = todo[~settled]
        k = min(4 * k, len(tri))
    blend = np.einsum("nk,nkd->nd", weights, np.asarray(shape.uv, dtype=float)[tri[host]])
    normals = np.einsum("nk,nkd->nd", weights, np.asarray(shape.normals, dtype=float)[tri[host]])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    nearest = np.einsum("nk,nkd->nd", weights, corners[host])
    return blend, normals, nearest


def _closest_on_triangles(p, corners):
    """The nearest point of triangle ``corners[i]`` to ``p[i]`` and its barycentric weights.

    Ericson, *Real-Time Collision Detection*, 5.1.5: the Voronoi regions of the corners, edges and
    face, tested in order.
    """
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]

    def dot(x, y):
        return np.einsum("ij,ij->i", x, y)

    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = dot(ab, ap), dot(ac, ap)
    bp, cp = p - b, p - c
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    weights = np.empty((len(p), 3))
    done = np.zeros(len(p), bool)

    def put(mask, w):
        mask = mask & ~done
        weights[mask] = w[mask] if np.ndim(w) == 2 else w
        done[mask] = True

    with np.errstate(divide="ignore", invalid="ignore"):
        put((d1 <= 0) & (d2 <= 0), np.array([1.0, 0, 0]))  # corner a
        put((d3 >= 0) & (d4 <= d3), np.array([0, 1.0, 0]))  # corner b
        t = d1 / (d1 - d3)
        put((vc <= 0) & (d1 >= 0) & (d3 <= 0) & (d1 > d3), np.column_stack([1 - t, t, 0 * t]))
        put((d6 >= 0) & (d5 <= d6), np.array([0, 0, 1.0]))  # corner c
        t = d2 / (d2 - d6)
        put((vb <= 0) & (d2 >= 0) & (d6 <= 0) & (d2 > d6), np.column_stack([1 - t, 0 * t, t]))
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        put((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0) & ((d4 - d3) + (d5 - d6) > 0),
            np.column_stack([0 * t, 1 - t, t]))  # edge bc
        total = va + vb + vc
        v, w = vb / total, vc / total
        put(total > 0, np.column_stack([1 - v - w, v, w]))  # the face
    # a triangle of no area the tests above leave: its nearest corner
    gaps = np.linalg.norm(corners - p[:, None], axis=2)
    put(np.ones(len(p), bool), np.eye(3)[np.argmin(gaps, axis=1)])
    return np.einsum("nk,nkd->nd", weights, corners), weights


# ---------------------------------------------------------------- (u, v) on a mesh


def locate_uv(uv, faces, queries, *, points=None, near=None):
    """The triangle whose texture coordinates hold each ``(u, v)``, and the barycentric weights.

    What an importer's reverse UV lookup does (Blender's ``ReverseUVSampler``
    for ``surface_uv_coordinate``). Where several triangles hold a query
    (a seam, overlapping UV islands), the one whose point there is nearest
    to ``near`` is taken (with ``points``), else the first found.

    Parameters
    ----------
    uv : (n_vertices, 2) array_like
        The mesh's texture coordinates, one per vertex.
    faces : (n_triangles, 3) array_like of int
    queries : (n, 2) array_like
    points : (n_vertices, 3) array_like, optional
        The mesh's vertices, with ``near``.
    near : (n, 3) array_like, optional
        Where each query's point is expected.

    Returns
    -------
    triangle : (n,) int64 ndarray
        ``-1`` where no triangle holds the query.
    weights : (n, 3) float64 ndarray
        Barycentric weights of the triangle's corners (the nearest triangle's,
        clipped, where none holds it).

    Examples
    --------
    >>> uv = [[0, 0], [1, 0], [0, 1], [1, 1]]
    >>> triangle, weights = locate_uv(uv, [[0, 1, 2], [1, 3, 2]], [[0.25, 0.25], [0.9, 0.9]])
    >>> triangle.tolist(), weights.round(3).tolist()
    ([0, 1], [[0.5, 0.25, 0.25], [0.1, 0.8, 0.1]])
    """
    uv = np.asarray(uv, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    queries = np.asarray(queries, dtype=float).reshape(-1, 2)
    corners = uv[faces]  # (m, 3, 2)
    n = len(queries)
    triangle = np.full(n, -1, np.int64)
    weights = np.zeros((n, 3))
    best = np.full(n, -np.inf)  # the smallest weight of the best candidate (>= 0 inside)
    vertices = None if points is None or near is None else np.asarray(points, float)
    near = None if vertices is None else np.asarray(near, float)
    frames = _uv_frames(corners)
    # the queries one triangle alone holds, found at once; the search below for the others
    held, held_weights, held_low = _held_once(frames, corners, queries)
    once = held >= 0
    triangle[once], weights[once], best[once] = held[once], held_weights[once], held_low[once]
    todo = np.flatnonzero(~once)
    k = min(UV_NEAREST, len(faces))
    tree = cKDTree(corners.mean(axis=1)) if todo.size and len(faces) else None
    while todo.size and len(faces):  # rounds of wider searches for the queries not found
        _, index = tree.query(queries[todo], k=k)
        index = index.reshape(len(todo), k)
        # every candidate's weights, all queries and candidates at once: (t, k) each
        alpha, beta, gamma = _barycentric_frames(frames, index, queries[todo])
        low = np.minimum(np.minimum(alpha, beta), gamma)
        inside = low >= -INSIDE
        n_inside = np.count_nonzero(inside, axis=1)
        pick = np.where(n_inside > 0, np.argmax(inside, axis=1), np.argmax(low, axis=1))
        several = np.flatnonzero(n_inside > 1)
        if several.size and vertices is not None:  # a seam, overlapping islands: the nearest
            rows = todo[several]
            bary = np.stack([alpha[several], beta[several], gamma[several]], axis=2)
            at = np.einsum("nkc,nkcd->nkd", bary, vertices[faces[index[several]]])
            here = np.linalg.norm(at - near[rows, None], axis=2)
            here[~inside[several]] = np.inf
            pick[several] = np.argmin(here, axis=1)
        chosen = np.arange(len(todo))
        low_pick = low[chosen, pick]
        better = (low_pick >= -INSIDE) | (low_pick > best[todo])
        rows, at = todo[better], (chosen[better], pick[better])
        best[rows] = low_pick[better]
        triangle[rows] = index[at]
        weights[rows] = np.column_stack([alpha[at], beta[at], gamma[at]])
        found = best[todo] >= -INSIDE
        if k >= len(faces):
            break
        todo = todo[~found]
        k = min(8 * k, len(faces))
    outside = best < -INSIDE
    triangle[outside] = -1
    clipped = np.clip(weights, 0.0, None)
    weights = np.where(outside[:, None], clipped / np.maximum(clipped.sum(1, keepdims=True),
                                                             1e-300), weights)
    return triangle, weights


def _held_once(frames, corners, queries):
    """The triangle that alone holds each query (``-1``: none or several), found through cells.

    A grid of about :data:`CELLS_PER_TRIANGLE` square-ish cells a triangle over the UV box lists
    the triangles whose box (padded well past :data:`INSIDE`) meets each cell; a query is tried
    against its cell's triangles only, as :func:`locate_uv`'s search would weigh them
    (:func:`_barycentric_frames`). Every triangle that could hold a query is among them, so
    where exactly one holds it, it is the triangle the search finds, with the same weights.
    Nothing is found (all ``-1``) where a cell would list more than :data:`CELL_WIDTH`, or the
    cells :data:`CELL_LISTINGS` on average.

    Returns
    -------
    triangle : (n,) int64 ndarray
    weights : (n, 3) float64 ndarray
    low : (n,) float64 ndarray
        The smallest of the weights.
    """
    n, m = len(queries), len(corners)
    triangle, weights, low = np.full(n, -1, np.int64), np.zeros((n, 3)), np.full(n, -np.inf)
    if n == 0 or m == 0:
        return triangle, weights, low
    box_low, box_high = corners.min(axis=1), corners.max(axis=1)  # (m, 2) each
    finite = np.all(np.isfinite(box_low) & np.isfinite(box_high), axis=1)
    if not finite.any():
        return triangle, weights, low
    origin = box_low[finite].min(axis=0)
    span = np.maximum(box_high[finite].max(axis=0) - origin, 1e-300)
    side = max(1, min(MAX_SIDE, int(np.ceil(np.sqrt(CELLS_PER_TRIANGLE * m)))))
    cell = span / side
    pad = 1e-6 * (box_high - box_low).max(axis=1, keepdims=True) + 1e-12 * span.max()

    def index(at):  # (., 2) UV -> cell row and column, clipped into the grid
        at = np.where(np.isfinite(at), (at - origin) / cell, 0.0)
        return np.clip(np.floor(at), 0, side - 1).astype(np.int64)

    first, last = index(box_low - pad), index(box_high + pad)
    first[~finite], last[~finite] = 0, -1  # a triangle with a NaN corner: in no cell
    wide = last - first + 1
    count = wide[:, 0] * wide[:, 1]
    if int(count.sum()) > CELL_LISTINGS * side * side:  # long slivers: the search alone
        return triangle, weights, low
    owner = np.repeat(np.arange(m), count)
    local = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    cells = ((first[owner, 0] + local // wide[owner, 1]) * side
             + first[owner, 1] + local % wide[owner, 1])
    listed = owner[np.argsort(cells, kind="stable")]
    per_cell = np.bincount(cells, minlength=side * side)
    width = int(per_cell.max(initial=0))
    if width == 0 or width > CELL_WIDTH:
        return triangle, weights, low
    start = np.cumsum(per_cell) - per_cell
    at = index(queries)
    home = at[:, 0] * side + at[:, 1]
    listed_here, start_here = per_cell[home], start[home]
    holders = np.zeros(n, np.int64)
    for slot in range(width):  # over a cell's triangles, the queries of every cell at once
        rows = np.flatnonzero(listed_here > slot)
        candidate = listed[start_here[rows] + slot]
        alpha, beta, gamma = _barycentric_frames(frames, candidate[:, None], queries[rows])
        alpha, beta, gamma = alpha[:, 0], beta[:, 0], gamma[:, 0]
        lows = np.minimum(np.minimum(alpha, beta), gamma)
        inside = lows >= -INSIDE
        holders[rows] += inside
        rows, inside = rows[inside], np.flatnonzero(inside)
        triangle[rows] = candidate[inside]
        weights[rows] = np.column_stack([alpha[inside], beta[inside], gamma[inside]])
        low[rows] = lows[inside]
    triangle[holders != 1] = -1
    return triangle, weights, low


def _uv_frames(corners):
    """Each 2-D triangle's first corner and the inverse of its edge matrix.

    As columns ``(6, m)``: ``(ax, ay, i00, i01, i10, i11)`` (NaN for a triangle of no area).
    """
    a = corners[:, 0]
    e1, e2 = corners[:, 1] - a, corners[:, 2] - a
    det = e1[:, 0] * e2[:, 1] - e2[:, 0] * e1[:, 1]
    scale = np.maximum(np.abs(e1).max(axis=1) * np.abs(e2).max(axis=1), 1e-300)
    det = np.where(np.abs(det) <= 1e-15 * scale, np.nan, det)
    return np.stack([a[:, 0], a[:, 1], e2[:, 1] / det, -e2[:, 0] / det, -e1[:, 1] / det,
                     e1[:, 0] / det])


def _barycentric_frames(frames, index, q):
    """Barycentric weights ``(alpha, beta, gamma)``, each ``(n, k)``, of ``q[i]``.

    In the triangles ``index[i, :]`` (:func:`_uv_frames`; -inf for a triangle of no area).
    """
    ax, ay, i00, i01, i10, i11 = (row[index] for row in frames)
    dx, dy = q[:, :1] - ax, q[:, 1:] - ay
    beta = i00 * dx + i01 * dy
    gamma = i10 * dx + i11 * dy
    alpha = 1.0 - beta - gamma
    for values in (alpha, beta, gamma):
        values[np.isnan(values)] = -np.inf
    return alpha, beta, gamma


def _barycentric_2d(q, corners):
    """Barycentric weights of ``q[i]`` in the 2-D triangle ``corners[i]``.

    -inf for none: a triangle of no area.
    """
    a = corners[:, 0]
    v0, v1, v2 = corners[:, 1] - a, corners[:, 2] - a, q - a
    d00 = np.einsum("ij,ij->i", v0, v0)
    d01 = np.einsum("ij,ij->i", v0, v1)
    d11 = np.einsum("ij,ij->i", v1, v1)
    d20 = np.einsum("ij,ij->i", v2, v0)
    d21 = np.einsum("ij,ij->i", v2, v1)
    denom = d00 * d11 - d01 * d01
    flat = np.abs(denom) <= 1e-30 * np.maximum(d00 * d11, 1e-300)
    denom = np.where(flat, 1.0, denom)
    beta = (d11 * d20 - d01 * d21) / denom
    gamma = (d00 * d21 - d01 * d20) / denom
    out = np.column_stack([1.0 - beta - gamma, beta, gamma])
    out[flat] = -np.inf
    return out


def points_at_uv(points, uv, faces, queries, *, near=None):
    """The mesh's point at each ``(u, v)`` (:func:`locate_uv`), ``(n, 3)``; NaN where none.

    Parameters
    ----------
    points : (n_vertices, 3) array_like
    uv : (n_vertices, 2) array_like
    faces : (n_triangles, 3) array_like of int
    queries : (n, 2) array_like
    near : (n, 3) array_like, optional
        Where the points are expected (picks among triangles that share the ``(u, v)``).

    Returns
    -------
    (n, 3) float64 ndarray

    Examples
    --------
    >>> points = [[0, 0, 0], [2, 0, 0], [0, 2, 0], [2, 2, 1]]
    >>> uv = [[0, 0], [1, 0], [0, 1], [1, 1]]
    >>> points_at_uv(points, uv, [[0, 1, 2], [1, 3, 2]], [[0.5, 0.5], [2.0, 2.0]]).round(3)
    array([[ 1.,  1.,  0.],
           [nan, nan, nan]])
    """
    points = np.asarray(points, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    triangle, weights = locate_uv(uv, faces, queries, points=points, near=near)
    at = np.einsum("nk,nkd->nd", weights, points[faces[np.maximum(triangle, 0)]])
    at[triangle < 0] = np.nan
    return at


# ---------------------------------------------------------------- the base through the roots


def mesh_through_roots(shape, roots, root_uv, *, tolerance: float):
    """The base as triangles, with a vertex at every root its tessellation misses.

    Each root's ``(u, v)`` is located in the base's triangles
    (:func:`locate_uv`, the triangle nearest the root where several hold
    it). Where the triangle's point there is more than ``tolerance`` from the
    root, the root becomes a vertex of the mesh, with the root's ``(u, v)``
    and the base's normal there, splitting the triangle that holds it into
    three (in rounds, one new vertex a triangle each round, all triangles at
    once). The mesh's point at a root's ``(u, v)`` is then the root.

    Parameters
    ----------
    shape : Shape
        The base.
    roots : (n, 3) array_like
    root_uv : (n, 2) array_like
    tolerance : float
        How far a root may be from the tessellation's point at its ``(u, v)``
        and stay off the mesh (the pipeline's: a millionth of the groom's size).

    Returns
    -------
    dict
        ``points`` ``(n_vertices, 3)``, ``uv`` ``(n_vertices, 2)``, ``normals``
        ``(n_vertices, 3)`` (float64) and ``faces`` ``(n_triangles, 3)``
        (int64), ``inserted`` (the roots made vertices) and ``missed`` (roots
        whose ``(u, v)`` no triangle holds: they stay off the mesh).

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import sphere_shape
    >>> ball = sphere_shape(10.0, resolution=(6, 6))
    >>> uv = np.array([[0.3, 0.4], [0.7, 0.6]])
    >>> roots, _ = ball.surface.sample(1 - uv[:, 1], uv[:, 0])
    >>> mesh = mesh_through_roots(ball, roots, uv, tolerance=1e-6)
    >>> mesh["inserted"], len(mesh["points"]) - len(ball.points)
    (2, 2)
    >>> at = points_at_uv(mesh["points"], mesh["uv"], mesh["faces"], uv, near=roots)
    >>> bool(np.abs(at - roots).max() < 1e-12)
    True
    """
    points = np.asarray(shape.points, dtype=float)
    uv = np.asarray(shape.uv, dtype=float)
    normals = np.asarray(shape.normals, dtype=float)
    faces = triangles(shape)
    roots = np.asarray(roots, dtype=float).reshape(-1, 3)
    root_uv = np.asarray(root_uv, dtype=float).reshape(-1, 2)
    host, weights = locate_uv(uv, faces, root_uv, points=points, near=roots)
    at = np.einsum("nk,nkd->nd", weights, points[faces[np.maximum(host, 0)]])
    off = (host >= 0) & (np.linalg.norm(at - roots, axis=1) > tolerance)
    # one vertex for roots at the same (u, v) (the first one's position)
    rows = np.flatnonzero(off)
    u = np.sort(root_uv[rows, 0])
    if np.any(u[1:] == u[:-1]):  # some share a u (else no two share a (u, v))
        order = np.lexsort((root_uv[rows, 1], root_uv[rows, 0]))  # sorted by (u, v)
        same = np.all(np.diff(root_uv[rows[order]], axis=0) == 0, axis=1)
        rows = rows[np.sort(order[np.concatenate([[True], ~same])[:len(rows)]])]
    new_normals = np.einsum("nk,nkd->nd", weights[rows], normals[faces[host[rows]]])
    new_normals /= np.maximum(np.linalg.norm(new_normals, axis=1, keepdims=True), 1e-300)
    faces = _split(faces, len(points), host[rows], weights[rows])
    return {"points": np.concatenate([points, roots[rows]]),
            "uv": np.concatenate([uv, root_uv[rows]]),
            "normals": np.concatenate([normals, new_normals]),
            "faces": faces, "inserted": int(len(rows)), "missed": int(np.count_nonzero(host < 0))}


def _split(faces, n_vertices, host, weights):
    """``faces`` with new vertices ``n_vertices + i`` inside triangle ``host[i]``.

    Each sits at barycentric ``weights[i]`` and splits the triangle holding it into three, one per
    triangle a round.

    Every point left to insert keeps its barycentric weights in the triangle that now holds
    it: splitting triangle ``(a, b, c)`` at ``q`` makes children that put ``q`` in place of
    ``a``, ``b`` or ``c``; a point ``l`` goes to the child ``j`` of the smallest ``l_j / q_j``,
    where its weights are ``l - t q`` with ``t = l_j / q_j`` in place of ``j``. The points
    still to insert are kept packed (their ids, triangles and weights side by side, in id
    order), so a round filters them rather than gathering and scattering.
    """
    n_new = len(host)
    out = np.empty((len(faces) + 2 * n_new, 3), dtype=np.int64)
    out[:len(faces)] = faces
    m = len(faces)
    pending = np.arange(n_new)  # the points still to insert, in id order
    current = np.array(host, dtype=np.int64).reshape(-1)  # the triangle holding each
    lam = np.array(weights, dtype=float).reshape(-1, 3)  # its weights there
    first = np.full(len(out), -1, np.int64)
    split = np.empty(len(out), np.int64)
    while pending.size:  # rounds: one new vertex in each triangle that holds one
        # the first pending point of each triangle (of repeated indices, the last write stays)
        first[current[::-1]] = pending[::-1]
        lead = first[current] == pending
        t, q, v = current[lead], lam[lead], n_vertices + pending[lead]
        k = len(t)
        corners = out[t]
        out[t, 0] = v  # (v, b, c)
        out[m:m + k] = corners
        out[m:m + k, 1] = v  # (a, v, c)
        out[m + k:m + 2 * k] = corners
        out[m + k:m + 2 * k, 2] = v  # (a, b, v)
        rest = ~lead
        pending, current, lam = pending[rest], current[rest], lam[rest]
        if pending.size:  # every triangle holding one was split: into the child holding it
            split[t] = np.arange(k)
            which = split[current]
            qm = q[which]
            if qm.min() > 0:  # (a point on an edge of its triangle has a 0)
                ratio = lam / qm
            else:
                ratio = np.full_like(lam, np.inf)
                np.divide(lam, qm, out=ratio, where=qm > 0)
            r0, r1, r2 = ratio.T
            j = np.where(r0 <= r1, np.where(r0 <= r2, 0, 2), np.where(r1 <= r2, 1, 2))[:, None]
            step = np.take_along_axis(ratio, j, axis=1)
            qm *= step
            lam -= qm
            np.put_along_axis(lam, j, step, axis=1)
            j = j[:, 0]
            current = np.where(j == 0, t[which], m + (j - 1) * k + which)
        m += 2 * k
    return out[:m]
