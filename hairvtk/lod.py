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
    from the control nets of :func:`hairvtk.strands.control_nets`. Only the
    half facing the camera can be seen, so ``auto`` samples that half, from
    silhouette to silhouette (the points where the surface normal is
    perpendicular to the view ray), with as few segments as keep the
    silhouette within :data:`AROUND_TOLERANCE` pixels of the true curve;
    along the strand it keeps the fewest of the groom's own ``u`` samples
    whose polyline stays within :data:`ALONG_TOLERANCE` pixels of the full
    one on screen. Points lie on the NURBS surface and normals are its exact
    normals ``S_theta x S_u``. The choice is per strand, from its projected
    width (radius times pixels per unit at its depth) and its projected path.
    The mesh faces that one camera: rebuild it when the camera moves
    (:func:`hairvtk.view.interactive` does, when a rotation ends).
``"lines"``
    The centrelines (:attr:`hairvtk.Groom.centerlines`) drawn as lines whose
    width is the strands' median projected width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import check_choice, check_float, check_int

LODS = ("full", "auto", "lines")
#: Largest distance, in pixels, between an ``auto`` silhouette and the true one.
AROUND_TOLERANCE = 0.4
#: Largest distance, in pixels, between an ``auto`` centreline and the full polyline.
ALONG_TOLERANCE = 0.5
#: Strands handled per block when building an ``auto`` mesh (bounds temporaries).
BLOCK = 8192


@dataclass(frozen=True)
class View:
    """A camera as plain numbers: where it is, what it looks at, how wide it sees.

    Parameters
    ----------
    position, focal_point, up : (3,) ndarray
    view_angle : float, default: 30.0
        Vertical field of view in degrees (VTK's ``ViewAngle``).
    parallel_scale : float or None, default: None
        Half the visible height in world units for a parallel projection;
        ``None`` for perspective.
    """

    position: np.ndarray
    focal_point: np.ndarray
    up: np.ndarray
    view_angle: float = 30.0
    parallel_scale: float | None = None

    @property
    def forward(self) -> np.ndarray:
        """Unit vector from the camera to the focal point."""
        f = self.focal_point - self.position
        return f / np.linalg.norm(f)

    def axes(self):
        """Unit ``(right, up, forward)`` of the screen."""
        forward = self.forward
        right = np.cross(forward, self.up)
        norm = np.linalg.norm(right)
        if norm < 1e-12:  # up parallel to the view: any perpendicular will do
            right = np.cross(forward, [1.0, 0.0, 0.0] if abs(forward[0]) < 0.9 else [0.0, 1.0, 0.0])
            norm = np.linalg.norm(right)
        right = right / norm
        return right, np.cross(right, forward), forward

    def pixels_per_unit(self, points, height: int) -> np.ndarray:
        """Pixels per world unit at ``points`` (their depth), for an image ``height`` tall."""
        if self.parallel_scale is not None:
            return np.full(np.shape(points)[:-1], height / (2.0 * self.parallel_scale))
        depth = (np.asarray(points) - self.position) @ self.forward
        depth = np.maximum(depth, 1e-6 * np.linalg.norm(self.focal_point - self.position))
        return height / (2.0 * depth * math.tan(math.radians(self.view_angle) / 2.0))

    def project(self, points, window_size) -> np.ndarray:
        """Pixel coordinates ``(..., 2)`` of ``points`` (x right, y up, origin at the centre)."""
        right, up, _ = self.axes()
        relative = np.asarray(points) - self.position
        scale = self.pixels_per_unit(points, window_size[1])
        return np.stack([relative @ right * scale, relative @ up * scale], axis=-1)

    def camera_position(self):
        """``[position, focal_point, up]`` as pyvista's ``camera_position`` takes it."""
        return [tuple(map(float, self.position)), tuple(map(float, self.focal_point)),
                tuple(map(float, self.up))]


def as_view(camera) -> View:
    """A :class:`View` from a ``pyvista.Camera``, a ``[position, focal, up]`` triple or a View.

    Examples
    --------
    >>> view = as_view([(0, 0, 10), (0, 0, 0), (0, 1, 0)])
    >>> view.forward
    array([ 0.,  0., -1.])
    """
    if isinstance(camera, View):
        return camera
    if hasattr(camera, "GetPosition") and hasattr(camera, "GetFocalPoint"):
        parallel = camera.GetParallelProjection()
        return _checked_view(camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp(),
                             camera.GetViewAngle(), camera.GetParallelScale() if parallel else None)
    try:
        position, focal_point, up = camera
        return _checked_view(position, focal_point, up, 30.0, None)
    except (TypeError, ValueError):
        pass
    raise TypeError("camera must be a pyvista.Camera, a View or [position, focal_point, up], "
                    f"got {camera!r}"[:200])


def _checked_view(position, focal_point, up, view_angle, parallel_scale) -> View:
    from ._checks import check_array

    position = check_array(position, "camera position", shape=(3,))
    focal_point = check_array(focal_point, "camera focal_point", shape=(3,))
    up = check_array(up, "camera up", shape=(3,))
    if np.linalg.norm(focal_point - position) == 0:
        raise ValueError(f"camera position must differ from its focal_point, got {tuple(position)}")
    if np.linalg.norm(up) == 0:
        raise ValueError("camera up must be a non-zero vector, got (0, 0, 0)")
    view_angle = check_float(view_angle, "camera view_angle", minimum=0.0, maximum=180.0,
                             strict_minimum=True, strict_maximum=True)
    if parallel_scale is not None:
        parallel_scale = check_float(parallel_scale, "camera parallel_scale", minimum=0.0,
                                     strict_minimum=True)
    return View(position, focal_point, up, view_angle, parallel_scale)


def check_window_size(window_size, name: str = "window_size") -> tuple[int, int]:
    """``(width, height)`` as two integers in ``[16, 16384]``, or raise naming ``name``."""
    try:
        width, height = window_size
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be (width, height), got {window_size!r}") from None
    return (check_int(width, f"{name} width", minimum=16, maximum=16384),
            check_int(height, f"{name} height", minimum=16, maximum=16384))


# ------------------------------------------------------------------ choosing samples


def along_candidates(n_samples: int) -> list[np.ndarray]:
    """Subsets of ``range(n_samples)`` tried along a strand, densest first, ends always kept."""
    counts = sorted({(n_samples - 1) // k + 1 for k in range(1, n_samples)} | {2}, reverse=True)
    return [np.unique(np.rint(np.linspace(0, n_samples - 1, c)).astype(int)) for c in counts]


def _segment_distance(points, starts, ends):
    """Distances from ``points`` to the segments ``starts``-``ends`` (any leading shape, 2-D)."""
    direction = ends - starts
    length2 = np.sum(direction * direction, axis=-1)
    t = np.sum((points - starts) * direction, axis=-1) / np.where(length2 > 0, length2, 1.0)
    closest = starts + np.clip(t, 0.0, 1.0)[..., None] * direction
    return np.linalg.norm(points - closest, axis=-1)


def _along_choice(screen, tolerance):
    """Index of the sparsest candidate (from :func:`along_candidates`) per strand."""
    n, m, _ = screen.shape
    candidates = along_candidates(m)
    choice = np.zeros(n, dtype=int)
    for index, kept in enumerate(candidates[1:], start=1):
        # segment of each full sample: the kept pair around it
        segment = np.clip(np.searchsorted(kept, np.arange(m), side="right") - 1, 0, len(kept) - 2)
        starts = screen[:, kept[segment]]
        ends = screen[:, kept[segment + 1]]
        error = _segment_distance(screen, starts, ends).max(axis=1)
        advanced = (error <= tolerance) & (choice == index - 1)
        if not advanced.any():
            break
        choice[advanced] = index
    return choice, candidates


def around_segments(radius_px, max_segments: int, tolerance: float = AROUND_TOLERANCE) -> np.ndarray:
    """Segments over the visible half circle so the silhouette error is at most ``tolerance`` px.

    A half circle of radius ``r`` pixels cut into ``K`` chords is off by at most
    ``r (1 - cos(pi / 2K))``; at least 2 (silhouette, front, silhouette).

    Examples
    --------
    >>> around_segments(np.array([0.5, 1.0, 5.0, 50.0]), 9)
    array([2, 2, 5, 9])
    """
    radius_px = np.asarray(radius_px, dtype=float)
    ratio = np.clip(1.0 - tolerance / np.maximum(radius_px, 1e-9), -1.0, 1.0)
    with np.errstate(divide="ignore"):
        needed = np.ceil(np.pi / (2.0 * np.arccos(ratio)))
    return np.clip(needed, 2, max(2, max_segments)).astype(int)


@dataclass(frozen=True)
class Plan:
    """Per-strand samples of an ``auto`` mesh: kept ``u`` indices and half-circle segments."""

    candidates: list  # list of index arrays into the groom's u samples
    along: np.ndarray  # (n,) index into candidates
    segments: np.ndarray  # (n,) half-circle segments (samples around = segments + 1)

    @property
    def samples_along(self) -> np.ndarray:
        return np.array([len(c) for c in self.candidates])[self.along]

    @property
    def samples_around(self) -> np.ndarray:
        return self.segments + 1

    @property
    def n_triangles(self) -> int:
        return int(np.sum(2 * (self.samples_along - 1) * self.segments))


def plan_samples(groom, window_size, camera, *, along_tolerance: float = ALONG_TOLERANCE,
                 around_tolerance: float = AROUND_TOLERANCE) -> Plan:
    """The per-strand sampling :func:`level_of_detail` uses for ``"auto"``."""
    width, height = check_window_size(window_size)
    view = as_view(camera)
    along_tolerance = check_float(along_tolerance, "along_tolerance", minimum=0.0, strict_minimum=True)
    around_tolerance = check_float(around_tolerance, "around_tolerance", minimum=0.0,
                                   strict_minimum=True)
    spines = groom.spines
    n, m, _ = spines.shape
    params = groom.params
    max_segments = max(2, (params.samples_around - 1) // 2)
    if n == 0:
        return Plan(along_candidates(m), np.zeros(0, dtype=int), np.zeros(0, dtype=int))
    along = np.empty(n, dtype=int)
    segments = np.empty(n, dtype=int)
    radius = params.thickness * (1.0 - params.taper * np.linspace(0.0, 1.0, m))
    half = np.array([width, height]) / 2.0
    candidates = along_candidates(m)
    for start in range(0, n, BLOCK):
        block = spines[start:start + BLOCK]
        screen = view.project(block, (width, height))
        along[start:start + BLOCK], _ = _along_choice(screen, along_tolerance)
        radius_px = radius * view.pixels_per_unit(block, height)
        visible = np.all(np.abs(screen) <= half + radius_px[..., None] + 1.0, axis=-1).any(axis=1)
        segs = around_segments(radius_px.max(axis=1), max_segments, around_tolerance)
        segs[~visible] = 2  # off screen: the fewest
        along[start:start + BLOCK][~visible] = len(candidates) - 1
        segments[start:start + BLOCK] = segs
    return Plan(candidates, along, segments)


def choose_samples(groom, window_size, camera) -> tuple[np.ndarray, np.ndarray]:
    """Samples along and around each strand for ``window_size`` pixels seen by ``camera``.

    Parameters
    ----------
    groom : hairvtk.Groom
    window_size : (int, int)
        Width and height of the picture in pixels.
    camera : pyvista.Camera, View or [position, focal_point, up]

    Returns
    -------
    samples_along : (n_strands,) int ndarray
        How many of the groom's own ``samples_along`` are kept (ends included).
    samples_around : (n_strands,) int ndarray
        Samples across the visible half of the strand, silhouette to silhouette
        (3 for strands a few pixels wide; at most ``samples_around // 2 + 1``).

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4, base_size=50.0))
    >>> along, around = choose_samples(groom, (320, 240), [(300, 300, 300), (0, 0, 0), (0, 1, 0)])
    >>> bool((along <= 20).all() and (around == 3).all())
    True
    """
    plan = plan_samples(groom, window_size, camera)
    return plan.samples_along, plan.samples_around


def line_width(groom, window_size, camera) -> float:
    """Median projected strand width in pixels (at least 1), for ``"lines"``."""
    _, height = check_window_size(window_size)
    view = as_view(camera)
    if groom.n_strands == 0:
        return 1.0
    step = max(1, groom.n_strands // 4096)
    sample = groom.spines[::step]
    widths = 2.0 * groom.params.thickness * view.pixels_per_unit(sample, height)
    return float(max(1.0, np.median(widths)))


# ------------------------------------------------------------------ building meshes


def _frames(groom, strands):
    """Ring centres and scaled ring axes ``[c | a | b]`` as ``(len(strands), parts + 1, 9)``."""
    from .strands import control_nets

    params = groom.params
    nets = control_nets(groom.ring_centers[strands], params.thickness, rings=params.rings,
                        taper=params.taper, dtype=np.float64)  # (k, n, 9, 3)
    out = np.empty((len(strands), nets.shape[0], 9))
    p0, p2, p4, p6 = (nets[:, :, j].transpose(1, 0, 2) for j in (0, 2, 4, 6))
    out[..., 0:3] = 0.5 * (p0 + p4)  # centre
    out[..., 3:6] = 0.5 * (p0 - p4)  # r f
    out[..., 6:9] = 0.5 * (p2 - p6)  # r s
    return out


def _dot(x, y):
    return x[..., 0] * y[..., 0] + x[..., 1] * y[..., 1] + x[..., 2] * y[..., 2]


def _cross(x, y):
    out = np.empty(np.broadcast_shapes(x.shape, y.shape), dtype=np.result_type(x, y))
    out[..., 0] = x[..., 1] * y[..., 2] - x[..., 2] * y[..., 1]
    out[..., 1] = x[..., 2] * y[..., 0] - x[..., 0] * y[..., 2]
    out[..., 2] = x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]
    return out


def _facing_tube(groom, strands, kept, n_segments, view, points_out, normals_out):
    """Facing half tubes of ``strands`` into ``points_out``/``normals_out``.

    Both are ``(len(strands), len(kept), n_segments + 1, 3)`` float32 views.
    Returns the ``u`` of the kept samples.
    """
    from .nurbs import basis_matrix, clamped_uniform_knots

    params = groom.params
    degree = min(2, params.parts)
    knots = clamped_uniform_knots(params.parts + 1, degree)
    u = np.linspace(0.0, 1.0, params.samples_along)[kept]
    bases = np.concatenate([basis_matrix(knots, degree, u),
                            basis_matrix(knots, degree, u, derivative=1)])  # (2m, k)
    rings = np.matmul(bases, _frames(groom, strands)).astype(np.float32)  # (n, 2m, 9)
    m = len(kept)
    c, a, b = rings[:, :m, 0:3], rings[:, :m, 3:6], rings[:, :m, 6:9]
    dc, da, db = rings[:, m:, 0:3], rings[:, m:, 3:6], rings[:, m:, 6:9]
    if view.parallel_scale is None:
        toward = view.position.astype(np.float32) - c
    else:
        toward = np.broadcast_to((-view.forward).astype(np.float32), c.shape)
    side = _cross(dc, toward)  # silhouette direction: across the strand and the view ray
    end_on = _dot(side, side) <= 1e-12 * _dot(dc, dc) * _dot(toward, toward)
    side[end_on] = a[end_on]
    # The ellipse c + cos(t) a + sin(t) b is widest along `side` at t0 (and t0 + pi).
    cos0, sin0 = _dot(a, side), _dot(b, side)
    norm = np.sqrt(cos0 * cos0 + sin0 * sin0)
    norm[norm == 0] = 1.0
    cos0 /= norm
    sin0 /= norm
    # Half from t0 through the side facing the camera (t0 + pi/2 or t0 - pi/2).
    turn = np.where(-sin0 * _dot(a, toward) + cos0 * _dot(b, toward) >= 0, 1.0, -1.0).astype(np.float32)
    steps = np.linspace(0.0, np.pi, n_segments + 1)
    cos_k, sin_k = np.cos(steps).astype(np.float32), np.sin(steps).astype(np.float32)
    cos = cos0[..., None] * cos_k - (turn * sin0)[..., None] * sin_k  # (n, m, K+1)
    sin = sin0[..., None] * cos_k + (turn * cos0)[..., None] * sin_k
    cos, sin = cos[..., None], sin[..., None]
    radial = cos * a[:, :, None] + sin * b[:, :, None]
    np.add(c[:, :, None], radial, out=points_out)
    s_u = dc[:, :, None] + cos * da[:, :, None] + sin * db[:, :, None]
    s_theta = cos * b[:, :, None] - sin * a[:, :, None]
    normal = _cross(s_theta, s_u)
    scale = 1.0 / np.sqrt(np.maximum(_dot(normal, normal), 1e-30))
    scale[_dot(normal, radial) < 0] *= -1.0  # outward
    np.multiply(normal, scale[..., None], out=normals_out)
    return u


def auto_mesh(groom, window_size, camera, *, plan: Plan | None = None):
    """The ``"auto"`` mesh: facing half tubes sampled per strand (see the module text).

    Point data ``Normals``, ``strand_id``, ``cluster_id``, ``s``; field data
    ``params`` and ``lod``.
    """
    from .mesh import grid_cells, polydata

    view = as_view(camera)
    if plan is None:
        plan = plan_samples(groom, window_size, view)
    per_strand = plan.samples_along * plan.samples_around
    total = int(per_strand.sum())
    points = np.empty((total, 3), dtype=np.float32)
    normals = np.empty((total, 3), dtype=np.float32)
    strand_id = np.empty(total, dtype=np.int32)
    s_values = np.empty(total, dtype=np.float32)
    cells = np.empty((int(np.sum((plan.samples_along - 1) * plan.segments)), 4), dtype=np.int32)
    offset = cell_offset = 0
    keys = plan.along * 1000 + plan.segments
    for key in np.unique(keys):
        group = np.flatnonzero(keys == key)
        kept = plan.candidates[key // 1000]
        n_segments = int(key % 1000)
        n_u, n_v = len(kept), n_segments + 1
        for start in range(0, len(group), BLOCK):
            strands = group[start:start + BLOCK]
            size = len(strands) * n_u * n_v
            shape = (len(strands), n_u, n_v, 3)
            u = _facing_tube(groom, strands, kept, n_segments, view,
                             points[offset:offset + size].reshape(shape),
                             normals[offset:offset + size].reshape(shape))
            strand_id[offset:offset + size] = np.repeat(strands.astype(np.int32), n_u * n_v)
            s_values[offset:offset + size] = np.tile(np.repeat(u.astype(np.float32), n_v), len(strands))
            quads = grid_cells(len(strands), n_u, n_v)
            quads += np.int32(offset)
            cells[cell_offset:cell_offset + len(quads)] = quads
            offset += size
            cell_offset += len(quads)
    return polydata(
        points,
        quads=cells,
        normals=normals,
        point_data={"strand_id": strand_id,
                    "cluster_id": groom.cluster_ids.astype(np.int32)[strand_id],
                    "s": s_values},
        field_data={"params": [groom.params.to_json()], "lod": ["auto"]},
    )


def level_of_detail(groom, lod: str, window_size, camera):
    """The strands' mesh at level ``lod`` for ``window_size`` pixels seen by ``camera``.

    Parameters
    ----------
    groom : hairvtk.Groom
    lod : {"full", "auto", "lines"}
    window_size : (int, int)
    camera : pyvista.Camera, View or [position, focal_point, up]

    Returns
    -------
    pyvista.PolyData
        ``"full"``: ``groom.surface`` itself. ``"auto"``: see :func:`auto_mesh`.
        ``"lines"``: a shallow copy of ``groom.centerlines`` with field data
        ``line_width`` (pixels).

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
    check_choice(lod, "lod", LODS)
    window_size = check_window_size(window_size)
    if lod == "full":
        return groom.surface
    if lod == "auto":
        return auto_mesh(groom, window_size, camera)
    lines = groom.centerlines.copy(deep=False)
    lines.field_data["line_width"] = [line_width(groom, window_size, camera)]
    lines.field_data["lod"] = ["lines"]
    return lines
