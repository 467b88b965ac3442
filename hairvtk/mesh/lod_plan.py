"""Planning the ``auto`` level of detail: which samples of each strand a camera needs.

For one camera and window, each strand keeps the fewest of the groom's own samples along it
whose polyline stays within :data:`ALONG_TOLERANCE` pixels of the full one on screen
(:func:`along_candidates`), and gets segments across its visible half from its projected
width (:func:`around_segments`: a flat ribbon under :data:`RIBBON_WIDTH` pixels, one segment
per :data:`AROUND_PIXELS` above). :func:`plan_samples` makes that :class:`Plan`;
:func:`hairvtk.mesh.lod.auto_mesh` builds the mesh from it. :func:`line_width` is the
``"lines"`` level's width. Numbers only (numpy): no VTK here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import check_float
from .camera import as_view, check_window_size

#: Strands narrower than this (pixels) are drawn by ``auto`` as flat facing ribbons. Under
#: llvmpipe a frame's time and memory go with its triangles, and a ribbon has a few of a
#: half tube's (``scripts/bench_lod.py``, ``docs/benchmarks.md``).
RIBBON_WIDTH = 16.0
#: Projected width, in pixels, per ``auto`` segment across wider strands.
AROUND_PIXELS = 12.0
#: Largest distance, in pixels, between an ``auto`` centreline and the full polyline.
ALONG_TOLERANCE = 0.5
#: Strands handled per block when building an ``auto`` mesh (bounds temporaries: 2,048
#: strands keep them under 10 MiB and take no longer than larger blocks).
BLOCK = 2048
#: :func:`line_width` measures every ``n_strands // WIDTH_STRANDS``-th strand.
WIDTH_STRANDS = 4096


def along_candidates(n_samples: int) -> list[np.ndarray]:
    """Subsets of ``range(n_samples)`` tried along a strand, densest first, ends always kept.

    Parameters
    ----------
    n_samples : int
        The groom's own samples along a strand.

    Returns
    -------
    list of int ndarray
        Sorted indices: every ``k``-th sample for ``k = 1, 2, ...`` (the last sample always
        kept), down to the two ends.

    Examples
    --------
    >>> [c.tolist() for c in along_candidates(5)]
    [[0, 1, 2, 3, 4], [0, 2, 4], [0, 4]]
    """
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


def around_segments(width_px, max_segments: int, pixels: float = AROUND_PIXELS,
                    ribbon: float = RIBBON_WIDTH) -> np.ndarray:
    """Segments across the visible half of strands ``width_px`` pixels wide.

    The facing half tube spans the exact silhouettes whatever the count, so
    the count only sets how finely shading (and depth) is sampled across the
    strand: strands narrower than ``ribbon`` pixels are flat ribbons (1
    segment: their shading is not resolved anyway), wider ones get one
    segment per ``pixels`` of width (at least 2, at most ``max_segments``).

    Parameters
    ----------
    width_px : (n,) array_like
        Projected widths in pixels.
    max_segments : int
        The most segments (half the groom's own around).
    pixels : float, default: :data:`AROUND_PIXELS`
    ribbon : float, default: :data:`RIBBON_WIDTH`

    Returns
    -------
    (n,) int ndarray

    Examples
    --------
    >>> around_segments(np.array([1.0, 2.4, 2.6, 10.0, 100.0]), 9, pixels=1.5, ribbon=2.5)
    array([1, 1, 2, 7, 9])
    >>> around_segments(np.array([1.0, 15.0, 17.0, 30.0, 200.0]), 9)
    array([1, 1, 2, 3, 9])
    """
    width_px = np.asarray(width_px, dtype=float)
    segments = np.clip(np.ceil(width_px / pixels), 2, max(2, max_segments))
    segments[width_px < ribbon] = 1
    return np.minimum(segments, max(1, max_segments)).astype(int)


@dataclass(frozen=True)
class Plan:  # numpydoc ignore=PR02
    """Per-strand samples of an ``auto`` mesh: kept ``u`` indices and half-circle segments.

    Parameters
    ----------
    candidates : list of int ndarray
        :func:`along_candidates` of the groom's samples along.
    along : (n_strands,) int ndarray
        Each strand's index into ``candidates``.
    segments : (n_strands,) int ndarray
        Each strand's half-circle segments (samples around = segments + 1).
    """

    candidates: list  # list of index arrays into the groom's u samples
    along: np.ndarray  # (n,) index into candidates
    segments: np.ndarray  # (n,) half-circle segments (samples around = segments + 1)

    @property
    def samples_along(self) -> np.ndarray:  # numpydoc ignore=RT01
        """Samples kept along each strand, ``(n,)`` int: the length of its candidate."""
        return np.array([len(c) for c in self.candidates])[self.along]

    @property
    def samples_around(self) -> np.ndarray:  # numpydoc ignore=RT01
        """Samples around each strand, ``(n,)`` int: its half-circle segments plus one."""
        return self.segments + 1

    @property
    def n_triangles(self) -> int:  # numpydoc ignore=RT01
        """Triangles of the planned mesh, all strands together."""
        return int(np.sum(2 * (self.samples_along - 1) * self.segments))


def plan_samples(groom, window_size, camera, *, along_tolerance: float = ALONG_TOLERANCE,
                 around_pixels: float = AROUND_PIXELS, ribbon_width: float = RIBBON_WIDTH) -> Plan:
    """The per-strand sampling :func:`~hairvtk.mesh.lod.level_of_detail` uses for ``"auto"``.

    Parameters
    ----------
    groom : hairvtk.Groom
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]
    along_tolerance : float, default: :data:`ALONG_TOLERANCE`
        Pixels a strand's kept polyline may stray from the full one on screen (> 0).
    around_pixels : float, default: :data:`AROUND_PIXELS`
        Projected width per segment across wide strands (> 0).
    ribbon_width : float, default: :data:`RIBBON_WIDTH`
        Strands narrower than this (pixels) are flat ribbons.

    Returns
    -------
    Plan
        Strands off screen get the fewest samples along and one segment.
    """
    width, height = check_window_size(window_size)
    view = as_view(camera)
    along_tolerance = check_float(along_tolerance, "along_tolerance", minimum=0.0,
                                  strict_minimum=True)
    around_pixels = check_float(around_pixels, "around_pixels", minimum=0.0, strict_minimum=True)
    ribbon_width = check_float(ribbon_width, "ribbon_width", minimum=0.0)
    spines = groom.spines
    n, m, _ = spines.shape
    max_segments = max(1, (groom.samples_around - 1) // 2)
    if n == 0:
        return Plan(along_candidates(m), np.zeros(0, dtype=int), np.zeros(0, dtype=int))
    along = np.empty(n, dtype=int)
    segments = np.empty(n, dtype=int)
    radii = groom.spine_radius  # (n, m)
    half = np.array([width, height]) / 2.0
    candidates = along_candidates(m)
    for start in range(0, n, BLOCK):
        block = spines[start:start + BLOCK]
        screen = view.project(block, (width, height))
        along[start:start + BLOCK], _ = _along_choice(screen, along_tolerance)
        in_front = view.depth(block) > 0
        radius_px = np.where(in_front,
                             radii[start:start + BLOCK] * view.pixels_per_unit(block, height),
                             0.0)
        inside = np.all(np.abs(screen) <= half + radius_px[..., None] + 1.0, axis=-1) & in_front
        visible = inside.any(axis=1)
        segs = around_segments(2.0 * np.where(inside, radius_px, 0.0).max(axis=1), max_segments,
                               around_pixels, ribbon_width)
        segs[~visible] = 1  # off screen: the fewest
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
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]

    Returns
    -------
    samples_along : (n_strands,) int ndarray
        How many of the groom's own ``samples_along`` are kept (ends included).
    samples_around : (n_strands,) int ndarray
        Samples across the visible half of the strand, silhouette to silhouette:
        2 (a flat ribbon) for strands under :data:`RIBBON_WIDTH` pixels, at most
        ``(samples_around - 1) // 2 + 1`` of the groom's.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4, base_size=50.0))
    >>> along, around = choose_samples(groom, (320, 240), [(300, 300, 300), (0, 0, 0), (0, 1, 0)])
    >>> bool((along <= 20).all() and (around == 2).all())
    True
    """
    plan = plan_samples(groom, window_size, camera)
    return plan.samples_along, plan.samples_around


def line_widths(groom, window_size, camera, *, start: int = 0,
                n_strands: int | None = None) -> np.ndarray:
    """Projected widths (pixels) of the strands :func:`line_width` measures, ``groom``'s share.

    :func:`line_width` measures every ``n_strands // WIDTH_STRANDS``-th strand of a groom of
    ``n_strands``. ``groom`` may be a chunk of it, its strands ``start, start + 1, ...``:
    the chunks' arrays, concatenated, are then the whole groom's, and :func:`median_width`
    of them is the whole groom's width (:mod:`hairvtk.sweep.composite` draws every chunk
    at it).

    Parameters
    ----------
    groom : hairvtk.Groom
        The groom, or strands ``start ..`` of it.
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]
    start : int, default: 0
        The whole groom's index of ``groom``'s first strand.
    n_strands : int, optional
        Strands of the whole groom (default: ``groom``'s own).

    Returns
    -------
    (k, samples_along) ndarray
        Twice the spine radius times the pixels per unit at every spine point of the
        ``k`` measured strands ``groom`` holds.
    """
    _, height = check_window_size(window_size)
    view = as_view(camera)
    if groom.n_strands == 0:
        return np.zeros((0, groom.samples_along))
    n = groom.n_strands if n_strands is None else n_strands
    step = max(1, n // WIDTH_STRANDS)
    first = -start % step  # groom's first strand of the whole groom's every step-th
    sample = groom.spines[first::step]
    return 2.0 * groom.spine_radius[first::step] * view.pixels_per_unit(sample, height)


def median_width(widths) -> float:
    """The ``"lines"`` width from :func:`line_widths`: their median, at least 1 pixel.

    Parameters
    ----------
    widths : array_like or list of array_like
        :func:`line_widths` of a groom, or of its chunks (in any order).

    Returns
    -------
    float
        The median (1.0 without widths, or below 1).
    """
    if isinstance(widths, (list, tuple)):
        widths = np.concatenate([np.ravel(w) for w in widths]) if widths else np.zeros(0)
    widths = np.ravel(widths)
    return float(max(1.0, np.median(widths))) if widths.size else 1.0


def line_width(groom, window_size, camera) -> float:
    """Median projected strand width in pixels (at least 1), for ``"lines"``.

    Parameters
    ----------
    groom : hairvtk.Groom
        Measured on every ``n_strands // WIDTH_STRANDS``-th strand (:func:`line_widths`).
    window_size : (int, int)
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, up]

    Returns
    -------
    float
    """
    return median_width(line_widths(groom, window_size, camera))
