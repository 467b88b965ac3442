"""Level of detail: strands tessellated for what a camera sees.

Software rendering is bound by triangles, and the paper's 20 x 20 grid
spends most of them on strands one or two pixels wide. Three levels:

``"full"``
    The groom's own tessellation (:attr:`hairvtk.Groom.surface`).
``"auto"``
    The same NURBS surfaces sampled for one camera and window. Each strand's
    cross-section at ``u`` is exactly the ellipse
    ``S(u, theta) = C(u) + cos(theta) A(u) + sin(theta) B(u)`` (the circle's
    weights do not depend on ``u``, and the 9-point rational circle is exact),
    with ``C = sum N_i c_i``, ``A = sum N_i r_i f_i``, ``B = sum N_i r_i s_i``
    from the ring frames of :func:`hairvtk.groom.tubes.ring_frames`. Only the
    half facing the camera can be seen, so ``auto`` samples that half, from
    silhouette to silhouette (where the tube's normal is perpendicular to the
    view ray), so the strand's projected width is exact at any sampling.
    Across, strands narrower than :data:`~hairvtk.mesh.lod_plan.RIBBON_WIDTH` pixels are one flat
    facing ribbon, its two edges carrying the tube's normals halfway to the
    front (:data:`RIBBON_NORMALS`), which the fragment shader interpolates
    across the strand: the Kajiya-Kay shading gives the roundness that more
    triangles would (llvmpipe's time and memory go with triangles, see
    ``docs/benchmarks.md``); wider ones (close-ups) get a segment per
    :data:`~hairvtk.mesh.lod_plan.AROUND_PIXELS`. Along,
    it keeps the fewest of the groom's own ``u`` samples whose polyline stays
    within :data:`~hairvtk.mesh.lod_plan.ALONG_TOLERANCE` pixels of the full one on screen. Points
    lie on the NURBS surface and normals are its exact normals
    ``S_theta x S_u``. The choice is per strand, from its projected width
    (radius times pixels per unit at its depth) and its projected path;
    strands off screen get the fewest samples. Strands are stored nearest
    first, as triangle strips, so the depth test rejects hidden fragments
    before they are shaded. The mesh faces that one camera: rebuild it when
    the camera moves (:func:`hairvtk.view.interactive` does, when a rotation
    ends).
``"lines"``
    The centrelines (:attr:`hairvtk.Groom.spines`) drawn as flat ribbons facing
    the camera, all of the strands' median projected width (no NURBS frames:
    the cheapest to build and to draw).

The choice of samples is :mod:`hairvtk.mesh.lod_plan` (:func:`~hairvtk.mesh.lod_plan.plan_samples`);
this module builds the meshes.

One more level is drawn while the camera moves (never a still choice):

``"moving"``
    The centrelines coarsely, as one-pixel polylines (:func:`moving_mesh`).
"""

from __future__ import annotations

import numpy as np

from .._checks import check_choice, check_float
from .camera import as_view, check_window_size
from .lod_plan import BLOCK, Plan, along_candidates, plan_samples
from .lod_plan import line_width as median_line_width

LODS = ("full", "auto", "lines")
#: Every level :func:`level_of_detail` makes: the still ones, and the one drawn while moving.
LEVELS = LODS + ("moving",)
#: Where a ribbon's two edges take the tube's normals, as fractions of the half turn from
#: one silhouette to the other (interpolated across the ribbon by the fragment shader).
RIBBON_NORMALS = (0.25, 0.75)
#: Samples kept along each strand by the ``"moving"`` level (ends included).
MOVING_SAMPLES = 8
#: Most line the ``"moving"`` level draws, in sizes of the groom (the largest side of its
#: box): a one-pixel line costs llvmpipe about its length in pixels whatever its segments,
#: and the framing camera shows the groom about a window high. Figure 13's 5,000 strands
#: come to 1,050 (all drawn); a groom of more draws an even subset of its strands.
MOVING_LENGTH = 1200.0


# ------------------------------------------------------------------ building meshes


def _frames(groom, strands, k):
    """Ring centres and scaled ring axes ``[c | a | b]``, float32 ``(len(strands), k, 9)``.

    ``strands`` all have ``k`` control points. A ring of the control net is
    ``c + X_j a + Y_j b`` over the 9 circle points ``(X_j, Y_j)``: ``a`` and
    ``b`` are :func:`hairvtk.groom.tubes.ring_frames`' ``f`` and ``s``.
    """
    from ..groom.tubes import ring_frames

    rows = groom.strands.offsets[:-1][strands][:, None] + np.arange(k)
    centers = groom.control_points[rows]
    frames = ring_frames(centers, groom.radius[rows], rings=groom.rings,
                         dtype=np.float64)  # (k, 9, n)
    out = np.empty((len(strands), frames.shape[0], 9), dtype=np.float32)
    out[..., 0:3] = centers
    out[..., 3:9] = frames[:, 0:6].transpose(2, 0, 1)
    return out


def _dot(x, y):
    """Dot products over a last axis of 3, summed x, y, z (no BLAS: a strand's bits are its own)."""
    return x[..., 0] * y[..., 0] + x[..., 1] * y[..., 1] + x[..., 2] * y[..., 2]


def _along(bases, frames):
    """``bases (2m, k) @ frames (n, k, 9)`` as a sparse product.

    Each row's terms are summed in order, without BLAS.
    """
    from scipy.sparse import csr_array

    n, k, width = frames.shape
    moved = np.ascontiguousarray(frames.transpose(1, 0, 2)).reshape(k, n * width)
    rings = (csr_array(bases) @ moved).reshape(len(bases), n, width)
    return np.ascontiguousarray(rings.transpose(1, 0, 2))


def _cross(x, y):
    out = np.empty(np.broadcast_shapes(x.shape, y.shape), dtype=np.result_type(x, y))
    out[..., 0] = x[..., 1] * y[..., 2] - x[..., 2] * y[..., 1]
    out[..., 1] = x[..., 2] * y[..., 0] - x[..., 0] * y[..., 2]
    out[..., 2] = x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]
    return out


def _bases(k, samples_along, kept):
    """Basis functions and their derivatives at the kept ``u``: float32 ``(2 len(kept), k)``."""
    from ..groom.tubes import along_parameters, centerline_degree, centerline_knots
    from ..nurbs import basis_matrix

    degree, knots = centerline_degree(k), centerline_knots(k)
    u = along_parameters(samples_along)[kept]
    return np.concatenate([basis_matrix(knots, degree, u),
                           basis_matrix(knots, degree, u, derivative=1)]).astype(np.float32), u


def _facing_tube(groom, strands, k, bases, n_segments, view, points_out, normals_out,
                 tangents_out=None):
    """Facing half tubes of ``strands`` into ``points_out`` and ``normals_out``.

    ``tangents_out`` (optional, like them) gets the unit centreline derivative ``C'``.

    Both are float32 views ``(len(strands), n_segments + 1, m, 3)``: across the
    strand, then along it (so each of the ``n_segments`` bands is one triangle
    strip). ``bases`` comes from :func:`_bases` for ``m`` kept samples.
    """
    m = bases.shape[0] // 2
    rings = _along(bases, _frames(groom, strands, k))  # (n, 2m, 9)
    c, a, b = (rings[:, None, :m, i:i + 3] for i in (0, 3, 6))  # (n, 1, m, 3)
    dc, da, db = (rings[:, None, m:, i:i + 3] for i in (0, 3, 6))
    if view.parallel_scale is None:
        toward = view.position.astype(np.float32) - c
    else:
        toward = np.broadcast_to((-view.forward).astype(np.float32), c.shape)
    side = _cross(dc, toward)  # silhouette direction: across the strand and the view ray
    end_on = _dot(side, side) <= 1e-12 * _dot(dc, dc) * _dot(toward, toward)
    side[end_on] = np.broadcast_to(a, side.shape)[end_on]
    # The ellipse c + cos(t) a + sin(t) b is widest along `side` at t0 (and t0 + pi).
    cos0, sin0 = _dot(a, side), _dot(b, side)  # (n, 1, m)
    norm = np.sqrt(cos0 * cos0 + sin0 * sin0)
    norm[norm == 0] = 1.0
    cos0 /= norm
    sin0 /= norm
    # Half from t0 through the side facing the camera (t0 + pi/2 or t0 - pi/2).
    turn = np.where(_dot(b, toward) * cos0 >= _dot(a, toward) * sin0, 1.0, -1.0).astype(np.float32)
    turn_sin0, turn_cos0 = turn * sin0, turn * cos0

    def angles(steps):
        cos_k = np.cos(steps).astype(np.float32)[None, :, None]
        sin_k = np.sin(steps).astype(np.float32)[None, :, None]
        return ((cos0 * cos_k - turn_sin0 * sin_k)[..., None],  # (n, K+1, m, 1)
                (sin0 * cos_k + turn_cos0 * sin_k)[..., None])

    cos, sin = angles(np.linspace(0.0, np.pi, n_segments + 1))
    radial = cos * a + sin * b
    np.add(c, radial, out=points_out)
    if n_segments == 1:
        # A flat ribbon from silhouette to silhouette; its normals are the surface's
        # halfway to the front, so shading across it averages the tube's.
        cos, sin = angles(np.array(RIBBON_NORMALS) * np.pi)
        radial = cos * a + sin * b
    s_u = cos * da + sin * db
    s_u += dc
    s_theta = cos * b - sin * a
    normal = _cross(s_theta, s_u)
    scale = _dot(normal, normal)
    np.maximum(scale, 1e-30, out=scale)
    np.sqrt(scale, out=scale)
    np.divide(1.0, scale, out=scale)
    scale[_dot(normal, radial) < 0] *= -1.0  # outward
    np.multiply(normal, scale[..., None], out=normals_out)
    if tangents_out is not None:
        length = np.sqrt(np.maximum(_dot(dc, dc), 1e-30))[..., None]
        np.divide(np.broadcast_to(dc, tangents_out.shape), length, out=tangents_out)


def _band_cells(n_along: int, n_segments: int, cells: str) -> np.ndarray:
    """One strand's cells on its ``(n_segments + 1) x n_along`` grid (across, then along).

    Counter-clockwise in (along, across), so the faces seen are front faces
    (VTK's two-sided lighting flips the normals of back faces). ``"strips"``:
    ``(n_segments, 2 n_along)`` triangle strips, one per band along the strand;
    ``"quads"``: ``(n_segments (n_along - 1), 4)``.
    """
    from .polydata import grid_cells

    if cells == "quads":
        return np.ascontiguousarray(grid_cells(1, n_segments + 1, n_along)[:, ::-1])
    row = np.arange(n_along, dtype=np.int32)
    one = np.stack([row + n_along, row], axis=1).ravel()  # zig-zag between two rows
    return one[None, :] + (np.arange(n_segments, dtype=np.int32) * n_along)[:, None]


def near_to_far(groom, view) -> np.ndarray:
    """Strand indices sorted by the depth of their mean spine point, nearest first.

    Drawing opaque strands front to back lets the rasterizer's depth test
    discard hidden fragments before they are shaded (about 2x faster for
    dense hair in llvmpipe).

    Parameters
    ----------
    groom : hairvtk.Groom
    view : hairvtk.mesh.camera.View

    Returns
    -------
    (n_strands,) int ndarray
    """
    if groom.n_strands == 0:
        return np.zeros(0, dtype=np.int64)
    depth = _dot(groom.spines.mean(axis=1) - view.position, view.forward)
    return np.argsort(depth, kind="stable")


def _starts(sizes, order):
    """Start of each strand's slice when the strands are laid out in ``order``."""
    starts = np.empty(len(sizes), dtype=np.int64)
    ordered = sizes[order]
    starts[order] = np.cumsum(ordered) - ordered
    return starts


def auto_mesh(groom, window_size, camera, *, plan: Plan | None = None, cells: str = "strips"):
    """The ``"auto"`` mesh: facing half tubes sampled per strand (see the module text).

    Strands are stored nearest to the camera first (see :func:`near_to_far`).

    Parameters
    ----------
    groom : hairvtk.Groom
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]
    plan : Plan, optional
        From :func:`~hairvtk.mesh.lod_plan.plan_samples` (made if not given).
    cells : {"strips", "quads"}, default: "strips"
        One triangle strip per band along each strand (fastest to draw), or
        quadrilaterals (for a wireframe that shows the sampling grid).

    Returns
    -------
    pyvista.PolyData
        Point data ``Normals``, ``strand_id``, ``cluster_id``, ``s``,
        ``Tangents`` (the unit centreline derivative); field data ``params``
        and ``lod``.
    """
    import pyvista as pv

    from .polydata import polydata

    check_choice(cells, "cells", ("strips", "quads"))
    view = as_view(camera)
    if plan is None:
        plan = plan_samples(groom, window_size, view)
    order = near_to_far(groom, view)
    along, segments = plan.samples_along, plan.segments
    point_sizes = along * (segments + 1)
    if cells == "strips":
        cell_counts, cell_sizes = segments, 2 * along
    else:
        cell_counts, cell_sizes = segments * (along - 1), np.full(len(along), 4)
    point_start = _starts(point_sizes, order)
    index_start = _starts(cell_counts * cell_sizes, order)
    total = int(point_sizes.sum())
    dtype = np.int32 if total < 2**31 else np.int64
    points = np.empty((total, 3), dtype=np.float32)
    normals = np.empty((total, 3), dtype=np.float32)
    tangents = np.empty((total, 3), dtype=np.float32)
    strand_id = np.empty(total, dtype=np.int32)
    s_values = np.empty(total, dtype=np.float32)
    connectivity = np.empty(int(np.sum(cell_counts * cell_sizes)), dtype=dtype)
    # One layout per point count, samples kept along and segments across.
    keys = (groom.strands.counts * 1000 + plan.along) * 1000 + segments
    cache = {}

    def layout(key):  # numpydoc ignore=GL08
        if key not in cache:
            k, along_index, n_segments = int(key // 10**6), int(key // 1000 % 1000), int(key % 1000)
            bases, u = _bases(k, groom.samples_along, plan.candidates[along_index])
            cache[key] = (k, bases, u.astype(np.float32), n_segments,
                          _band_cells(len(u), n_segments, cells).ravel().astype(dtype))
        return cache[key]

    for start in range(0, len(order), BLOCK):  # in drawing order, nearest first
        chunk = order[start:start + BLOCK]
        chunk_keys = keys[chunk]
        for key in np.unique(chunk_keys):
            strands = chunk[chunk_keys == key]
            k, bases, u, n_segments, local = layout(key)
            n_v, n_u = n_segments + 1, len(u)
            size = n_v * n_u
            shape = (len(strands), n_v, n_u, 3)
            first = point_start[strands[0]]
            if len(strands) == len(chunk):  # one layout: the chunk's slices are contiguous
                where = slice(first, first + len(strands) * size)
                slots = slice(index_start[strands[0]],
                              index_start[strands[0]] + len(strands) * local.size)
            else:
                where = (point_start[strands][:, None] + np.arange(size)).ravel()
                slots = (index_start[strands][:, None] + np.arange(local.size)).ravel()
            block_points = np.empty(shape, dtype=np.float32)
            block_normals = np.empty(shape, dtype=np.float32)
            block_tangents = np.empty(shape, dtype=np.float32)
            _facing_tube(groom, strands, k, bases, n_segments, view, block_points, block_normals,
                         block_tangents)
            points[where] = block_points.reshape(-1, 3)
            normals[where] = block_normals.reshape(-1, 3)
            tangents[where] = block_tangents.reshape(-1, 3)
            strand_id[where] = np.repeat(strands.astype(np.int32), size)
            s_values[where] = np.tile(u, len(strands) * n_v)
            connectivity[slots] = (local[None, :]
                                   + point_start[strands][:, None].astype(dtype)).ravel()
    sizes = np.repeat(cell_sizes[order], cell_counts[order]).astype(dtype)
    offsets = np.zeros(len(sizes) + 1, dtype=dtype)
    np.cumsum(sizes, out=offsets[1:])
    cell_array = pv.CellArray.from_arrays(offsets, connectivity)
    mesh = polydata(
        points,
        normals=normals,
        point_data={"strand_id": strand_id,
                    "cluster_id": groom.cluster_ids.astype(np.int32)[strand_id],
                    "s": s_values, "Tangents": tangents},
        field_data={"params": [groom.describe()], "lod": ["auto"]},
    )
    if cells == "strips":
        mesh.SetStrips(cell_array)
    else:
        mesh.SetPolys(cell_array)
    return mesh


def lines_mesh(groom, window_size, camera, *, line_width: float | None = None):
    """The ``"lines"`` mesh: each centreline a flat ribbon facing the camera.

    Every strand is ``line_width`` pixels wide (by default the groom's median
    projected width, :func:`~hairvtk.mesh.lod_plan.line_width`) at every point,
    whatever its radius: two points across each of the groom's ``u`` samples,
    ``C +- w side`` with ``side`` across the tangent and the view ray, one
    triangle strip per strand, nearest strand first. The edges carry normals
    :data:`RIBBON_NORMALS` of the way round from one silhouette to the other,
    as ``auto``'s ribbons do. Under llvmpipe this is several times faster than
    wide GL lines (``render_lines_as_tubes`` goes through a geometry shader;
    ``docs/benchmarks.md`` has the figures).

    Parameters
    ----------
    groom : hairvtk.Groom
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]
    line_width : float, optional
        The ribbons' width in pixels. A chunk of a larger groom is drawn at the whole
        groom's (:func:`~hairvtk.mesh.lod_plan.median_width` of its chunks'
        :func:`~hairvtk.mesh.lod_plan.line_widths`), as one process draws it.

    Returns
    -------
    pyvista.PolyData
        Point data ``Normals``, ``strand_id``, ``cluster_id``, ``s``,
        ``Tangents``; field data ``params``, ``lod`` (``"lines"``) and
        ``line_width`` (pixels).
    """
    import pyvista as pv

    from ..groom.tubes import along_parameters
    from .polydata import polydata

    window_size = check_window_size(window_size)
    view = as_view(camera)
    if line_width is None:
        width_px = median_line_width(groom, window_size, view)
    else:
        width_px = check_float(line_width, "line_width", minimum=0.0, strict_minimum=True)
    n, m = groom.n_strands, groom.samples_along
    order = near_to_far(groom, view)
    points = np.empty((n, 2, m, 3), dtype=np.float32)  # across, then along (as auto's bands)
    normals = np.empty_like(points)
    tangents = np.empty_like(points)
    edges = np.array(RIBBON_NORMALS) * np.pi
    across = np.array([1.0, -1.0])[None, :, None, None]
    spines, unit_tangents = groom.spines, groom.tangents
    for start in range(0, n, BLOCK):  # in drawing order, nearest first
        rows = slice(start, start + BLOCK)
        strands = order[rows]
        c = spines[strands][:, None]  # (b, 1, m, 3)
        t = np.asarray(unit_tangents[strands], dtype=np.float64)[:, None]
        if view.parallel_scale is None:
            toward = view.position - c
        else:
            toward = np.broadcast_to(-view.forward, c.shape)
        side = _cross(t, toward)
        length = np.sqrt(_dot(side, side))[..., None]
        end_on = length[..., 0] <= 1e-12 * np.sqrt(_dot(toward, toward))
        side = np.where(end_on[..., None], _cross(t, view.axes()[0]), side)  # seen end on
        length = np.where(end_on[..., None], np.sqrt(_dot(side, side))[..., None], length)
        side = side / np.maximum(length, 1e-30)
        front = _cross(side, t)  # toward the camera, across the strand
        per_unit = view.pixels_per_unit(c[..., 0, :, :], window_size[1])
        half = (0.5 * width_px / per_unit)[:, None, :, None]
        points[rows] = c + across * half * side
        normals[rows] = np.cos(edges)[None, :, None, None] * side \
            + np.sin(edges)[None, :, None, None] * front
        tangents[rows] = t
    local = _band_cells(m, 1, "strips").ravel()
    dtype = np.int32 if 2 * n * m < 2**31 else np.int64
    connectivity = (local[None, :].astype(dtype)
                    + (2 * m * np.arange(n, dtype=dtype))[:, None]).ravel()
    offsets = (2 * m * np.arange(n + 1)).astype(dtype)
    strand_id = np.repeat(order.astype(np.int32), 2 * m)
    u = along_parameters(m).astype(np.float32)
    mesh = polydata(
        points.reshape(-1, 3),
        normals=normals.reshape(-1, 3),
        point_data={"strand_id": strand_id,
                    "cluster_id": groom.cluster_ids.astype(np.int32)[strand_id],
                    "s": np.tile(u, 2 * n), "Tangents": tangents.reshape(-1, 3)},
        field_data={"params": [groom.describe()], "lod": ["lines"], "line_width": [width_px]},
    )
    mesh.SetStrips(pv.CellArray.from_arrays(offsets, connectivity))
    return mesh


def moving_samples(samples_along: int) -> np.ndarray:
    """Indices of the spine samples the ``"moving"`` level keeps along a strand.

    At most :data:`MOVING_SAMPLES` of the ``samples_along`` samples, evenly
    spaced, ends included (7 of 20).

    Parameters
    ----------
    samples_along : int

    Returns
    -------
    int ndarray

    Examples
    --------
    >>> moving_samples(20).tolist()
    [0, 3, 6, 10, 13, 16, 19]
    """
    return next((c for c in along_candidates(samples_along) if len(c) <= MOVING_SAMPLES),
                np.arange(samples_along))


def moving_mesh(groom):
    """The ``"moving"`` level: the strands' centrelines, coarsely, drawn while the camera moves.

    :func:`moving_samples` of each strand's own spine samples as one polyline
    drawn one pixel wide: 30,000 line segments for the paper's 5,000 strands
    (``scripts/bench_window.py`` measures the window drawing them). A groom
    whose centrelines add up to more than :data:`MOVING_LENGTH` times its size
    gets an even subset of its strands (every strand's share of the length the
    same), so a frame costs about the same whatever the groom: a 50,000-strand
    file of curly strands draws about 2,000 while moving.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    pyvista.PolyData
        Polylines, point data ``strand_id`` and ``s``; field data ``lod`` = ``"moving"``.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> mesh = moving_mesh(grow(HairParams(clusters=2, strands_per_cluster=3, parts=4)))
    >>> mesh.n_cells, mesh.n_points
    (6, 42)
    """
    from .polydata import polydata

    spines = groom.spines
    n, m, _ = spines.shape
    keep = moving_samples(m)
    k = len(keep)
    lines = np.asarray(spines[:, keep], dtype=np.float32)
    strands = np.arange(n, dtype=np.int32)
    if n:
        size = float(np.ptp(lines.reshape(-1, 3), axis=0).max())
        length = float(np.linalg.norm(np.diff(lines, axis=1), axis=2).sum())
        if size > 0 and length > MOVING_LENGTH * size:  # an even subset of the strands
            shown = max(1, int(n * MOVING_LENGTH * size / length))
            strands = (np.arange(shown, dtype=np.int64) * n // shown).astype(np.int32)
            lines = lines[strands]
    count = len(strands)
    points = np.ascontiguousarray(lines).reshape(-1, 3)
    s_values = (keep / max(1, m - 1)).astype(np.float32)
    return polydata(points, lines=np.arange(count * k, dtype=np.int32).reshape(count, k),
                    point_data={"strand_id": np.repeat(strands, k), "s": np.tile(s_values, count)},
                    field_data={"lod": ["moving"]})


def level_of_detail(groom, lod: str, window_size, camera, *, cells: str = "strips",
                    line_width: float | None = None):
    """The strands' mesh at level ``lod`` for ``window_size`` pixels seen by ``camera``.

    Parameters
    ----------
    groom : hairvtk.Groom
    lod : {"full", "auto", "lines", "moving"}
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]
        (The ``"moving"`` level does not depend on it, nor on ``window_size``.)
    cells : {"strips", "quads"}, default: "strips"
        Cells of the ``"full"`` and ``"auto"`` meshes (quads show the sampling
        grid in a wireframe).
    line_width : float, optional
        The ``"lines"`` ribbons' width in pixels (default: the groom's median,
        see :func:`lines_mesh`).

    Returns
    -------
    pyvista.PolyData
        ``"full"``: ``groom.surface`` itself (with quads, the same points on the
        grid's quadrilaterals). ``"auto"``: see :func:`auto_mesh`.
        ``"lines"``: :func:`lines_mesh` (camera-facing ribbons along the
        centrelines, field data ``line_width`` in pixels). ``"moving"``:
        :func:`moving_mesh`.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=3, parts=4, base_size=50.0))
    >>> camera = [(300, 300, 300), (0, 0, 0), (0, 1, 0)]
    >>> full = level_of_detail(groom, "full", (320, 240), camera)
    >>> auto = level_of_detail(groom, "auto", (320, 240), camera)
    >>> auto.n_cells < full.n_cells
    True
    """
    check_choice(lod, "lod", LEVELS)
    window_size = check_window_size(window_size)
    if lod == "moving":
        return moving_mesh(groom)
    if lod == "full":
        if cells == "quads":
            from .polydata import strands_mesh

            return strands_mesh(groom, cells="quads")
        return groom.surface
    if lod == "auto":
        return auto_mesh(groom, window_size, camera, cells=cells)
    return lines_mesh(groom, window_size, camera, line_width=line_width)
