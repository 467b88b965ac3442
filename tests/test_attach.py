"""The roots' attachment as before its speed-up: every value the same (issue 33).

``locate_uv`` first finds a ``(u, v)``'s triangle in a grid of cells and ``_split`` keeps its
points packed; below, the code they replaced (``before_*``, as it was), run on the same input.
"""

import warnings

import numpy as np
import pytest
from scipy.spatial import cKDTree

from hairvtk import grow
from hairvtk.groom import attach
from hairvtk.groom.attach import (
    INSIDE,
    UV_NEAREST,
    _barycentric_frames,
    _uv_frames,
    locate_uv,
    mesh_through_roots,
    triangles,
)
from hairvtk.groom.shapes import sphere_shape, torus_shape
from hairvtk.io.pipeline import ROOT_TOLERANCE, groom_size


def before_locate_uv(uv, faces, queries, *, points=None, near=None):
    """As it was before the cell grid."""
    uv = np.asarray(uv, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    queries = np.asarray(queries, dtype=float).reshape(-1, 2)
    corners = uv[faces]  # (m, 3, 2)
    tree = cKDTree(corners.mean(axis=1))
    n = len(queries)
    triangle = np.full(n, -1, np.int64)
    weights = np.zeros((n, 3))
    best = np.full(n, -np.inf)  # the smallest weight of the best candidate (>= 0 inside)
    todo = np.arange(n)
    k = min(UV_NEAREST, len(faces))
    vertices = None if points is None or near is None else np.asarray(points, float)
    near = None if vertices is None else np.asarray(near, float)
    frames = _uv_frames(corners)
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


def before_split(faces, n_vertices, host, weights):
    """As it was before the cell grid."""
    n_new = len(host)
    out = np.empty((len(faces) + 2 * n_new, 3), dtype=np.int64)
    out[:len(faces)] = faces
    m = len(faces)
    lam = np.array(weights, dtype=float).reshape(-1, 3)
    current = np.asarray(host, dtype=np.int64).copy()
    vertex = n_vertices + np.arange(n_new)
    pending = np.arange(n_new)
    first = np.full(len(out), -1, np.int64)
    split = np.full(len(out), -1, np.int64)
    while pending.size:  # rounds: one new vertex in each triangle that holds one
        first[current[pending[::-1]]] = pending[::-1]  # the first pending point of each
        now = np.sort(first[current[pending]])
        now = now[np.concatenate([[True], now[1:] != now[:-1]])]
        t = current[now]
        first[t] = -1
        q, v = lam[now], vertex[now]
        a, b, c = out[t, 0].copy(), out[t, 1].copy(), out[t, 2].copy()
        k = len(t)
        out[t] = np.column_stack([v, b, c])
        out[m:m + k] = np.column_stack([a, v, c])
        out[m + k:m + 2 * k] = np.column_stack([a, b, v])
        children = np.stack([t, m + np.arange(k), m + k + np.arange(k)], axis=1)
        m += 2 * k
        done = np.zeros(n_new, bool)
        done[now] = True
        pending = pending[~done[pending]]
        # the points left in a split triangle: into the child that holds them
        split[t] = np.arange(k)
        which = split[current[pending]]
        split[t] = -1
        moved, which = pending[which >= 0], which[which >= 0]
        if moved.size:
            qm, lm = q[which], lam[moved]
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(qm > 0, lm / np.where(qm > 0, qm, 1.0), np.inf)
            j = np.where(ratio[:, 0] <= ratio[:, 1],
                         np.where(ratio[:, 0] <= ratio[:, 2], 0, 2),
                         np.where(ratio[:, 1] <= ratio[:, 2], 1, 2))
            rows = np.arange(len(moved))
            step = ratio[rows, j]
            lm = lm - step[:, None] * qm
            lm[rows, j] = step
            lam[moved] = lm
            current[moved] = children[which, j]
    return out[:m]


def before_mesh_through_roots(shape, roots, root_uv, *, tolerance):
    """:func:`mesh_through_roots` as it was, on the code above."""
    points = np.asarray(shape.points, dtype=float)
    uv = np.asarray(shape.uv, dtype=float)
    normals = np.asarray(shape.normals, dtype=float)
    faces = triangles(shape)
    roots = np.asarray(roots, dtype=float).reshape(-1, 3)
    root_uv = np.asarray(root_uv, dtype=float).reshape(-1, 2)
    host, weights = before_locate_uv(uv, faces, root_uv, points=points, near=roots)
    at = np.einsum("nk,nkd->nd", weights, points[faces[np.maximum(host, 0)]])
    off = (host >= 0) & (np.linalg.norm(at - roots, axis=1) > tolerance)
    rows = np.flatnonzero(off)
    order = np.lexsort((root_uv[rows, 1], root_uv[rows, 0]))
    same = np.all(np.diff(root_uv[rows[order]], axis=0) == 0, axis=1)
    rows = rows[np.sort(order[np.concatenate([[True], ~same])[:len(rows)]])]
    new_normals = np.einsum("nk,nkd->nd", weights[rows], normals[faces[host[rows]]])
    new_normals /= np.maximum(np.linalg.norm(new_normals, axis=1, keepdims=True), 1e-300)
    faces = before_split(faces, len(points), host[rows], weights[rows])
    return {"points": np.concatenate([points, roots[rows]]),
            "uv": np.concatenate([uv, root_uv[rows]]),
            "normals": np.concatenate([normals, new_normals]),
            "faces": faces, "inserted": int(len(rows)), "missed": int(np.count_nonzero(host < 0))}


def assert_same(now, before):
    for a, b in zip(now, before):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_a_grown_groom_s_base_mesh_is_the_one_made_before(base):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        groom = grow(base=base, clusters=40, strands_per_cluster=50, tessellate=False, seed=3)
    roots, root_uv = groom.roots, groom.root_uv
    # and roots that share a (u, v), and one that lies off the base's (u, v) square
    roots = np.concatenate([roots, roots[:5], roots[:1]])
    root_uv = np.concatenate([root_uv, root_uv[:5], [[1.5, 0.5]]])
    tolerance = ROOT_TOLERANCE * groom_size(groom)
    now = mesh_through_roots(groom.shape, roots, root_uv, tolerance=tolerance)
    before = before_mesh_through_roots(groom.shape, roots, root_uv, tolerance=tolerance)
    assert now.keys() == before.keys()
    for key in now:
        np.testing.assert_array_equal(now[key], before[key], err_msg=key)
    assert now["missed"] == 1 and now["inserted"] == (0 if base == "plane" else 2000)


@pytest.mark.parametrize("shape", [sphere_shape(10.0, resolution=(7, 9)),
                                   torus_shape(10.0, resolution=(9, 7))])
def test_queries_on_seams_edges_and_corners_find_the_triangle_found_before(shape):
    uv, faces = np.asarray(shape.uv, float), triangles(shape)
    points = np.asarray(shape.points, float)
    corners = uv[faces]
    # every vertex, every edge's midpoint and a third of the way, the seams' (u = 0 and 1)
    queries = np.concatenate([uv, corners.mean(axis=1),
                              ((corners + np.roll(corners, 1, 1)) / 2).reshape(-1, 2),
                              ((2 * corners + np.roll(corners, 1, 1)) / 3).reshape(-1, 2)])
    rng = np.random.default_rng(5)
    queries = np.concatenate([queries, rng.random((500, 2)), [[-0.2, 0.3], [1.0, 1.3]]])
    near, _ = shape.surface.sample(1 - np.clip(queries[:, 1], 0, 1),
                                   np.clip(queries[:, 0], 0, 1))
    assert_same(locate_uv(uv, faces, queries), before_locate_uv(uv, faces, queries))
    assert_same(locate_uv(uv, faces, queries, points=points, near=near),
                before_locate_uv(uv, faces, queries, points=points, near=near))


def test_overlapping_islands_and_triangles_of_no_area_find_what_was_found_before():
    rng = np.random.default_rng(7)
    uv = rng.random((60, 2))
    uv[50:] = uv[40:50]  # some triangles on others' corners, some of no area
    faces = rng.integers(0, 60, (80, 3))
    faces[:5, 2] = faces[:5, 1]
    points = rng.random((60, 3))
    queries = np.concatenate([rng.random((3000, 2)) * 1.2 - 0.1, uv])
    near = rng.random((len(queries), 3))
    assert_same(locate_uv(uv, faces, queries), before_locate_uv(uv, faces, queries))
    assert_same(locate_uv(uv, faces, queries, points=points, near=near),
                before_locate_uv(uv, faces, queries, points=points, near=near))


def test_a_crowded_cell_leaves_the_grid_to_the_search():
    # a fan of thin triangles through one point: more than CELL_WIDTH in its cells
    angles = np.linspace(0, 2 * np.pi, 2 * attach.CELL_WIDTH + 1)
    uv = np.concatenate([[[0.5, 0.5]], 0.5 + 0.4 * np.column_stack([np.cos(angles),
                                                                      np.sin(angles)])])
    faces = np.column_stack([np.zeros(len(angles) - 1, int), np.arange(1, len(angles)),
                             np.arange(2, len(angles) + 1)])
    queries = np.random.default_rng(2).random((400, 2))
    held, _, _ = attach._held_once(_uv_frames(uv[faces]), uv[faces], queries)
    assert np.all(held == -1)  # the grid declined
    assert_same(locate_uv(uv, faces, queries), before_locate_uv(uv, faces, queries))


def test_the_grid_finds_the_held_queries_itself():
    ball = sphere_shape(10.0, resolution=(20, 20))
    uv, faces = np.asarray(ball.uv, float), triangles(ball)
    queries = np.random.default_rng(4).random((2000, 2))
    held, weights, low = attach._held_once(_uv_frames(uv[faces]), uv[faces], queries)
    assert np.count_nonzero(held >= 0) >= 1990 and np.all(low[held >= 0] >= -INSIDE)
    triangle, expected = before_locate_uv(uv, faces, queries)
    found = held >= 0
    np.testing.assert_array_equal(held[found], triangle[found])
    np.testing.assert_array_equal(weights[found], expected[found])
