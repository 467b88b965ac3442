"""grow(params) -> Groom: clusters of twisted NURBS strands on a base, as arrays.

The hair is pure numpy until a mesh is asked for: :attr:`Groom.surface`,
:attr:`Groom.centerlines` and :attr:`Groom.base` build ``pyvista.PolyData``
on first access (through :mod:`hairvtk.mesh`).
"""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor
from functools import cached_property

import numpy as np

from .params import HairParams, ParamError
from .roots import place_roots
from .strands import StrandEvaluator, control_nets, ring_offsets

#: Strands grown per batch: bounds the temporaries and paces the progress bar.
SPAN = 1024
#: Threads that grow batches side by side (numpy and BLAS release the GIL).
THREADS = max(1, min(4, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                     else os.cpu_count() or 1))
DEFAULT_SIZES = {"plane": 400.0, "sphere": 100.0, "torus": 100.0}


class MemoryLimitError(ParamError):
    """The groom would take more memory than allowed (``need`` and ``limit`` in bytes)."""

    def __init__(self, message, *, need: int = 0, limit: float = 0.0):
        super().__init__(message)
        self.need, self.limit = need, limit


def bytes_per_strand(params: HairParams) -> int:
    """Bytes one strand takes in the final mesh and its arrays."""
    m = params.samples_along * params.samples_around
    quads = (params.samples_along - 1) * (params.samples_around - 1)
    # float32 points, normals, (s, around) tcoords, s; int32 strand and cluster ids; int32 quads
    mesh = m * (12 + 12 + 8 + 4 + 4 + 4) + quads * 16
    arrays = (params.parts + 1) * 3 * 8 * 2 + params.samples_along * 12
    return mesh + arrays


def estimate_bytes(params: HairParams) -> int:
    """Estimated bytes of the groom before it is grown (mesh, arrays, working space)."""
    n = params.n_strands
    working = min(n, SPAN) * THREADS * (params.parts + 1) * 9 * 3 * 8 * 3
    return n * bytes_per_strand(params) + working


def available_memory() -> int:
    """Bytes of memory available now (``MemAvailable``), or 8 GiB if unknown."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 8 * 2**30


def memory_limit(params: HairParams) -> float:
    """Bytes a groom may take: ``params.max_memory``, else half the available memory."""
    return params.max_memory if params.max_memory is not None else available_memory() / 2


def check_memory(params: HairParams) -> int:
    """Refuse a groom whose estimate is over :func:`memory_limit`; returns the estimate."""
    need = estimate_bytes(params)
    limit = memory_limit(params)
    if need > limit:
        raise MemoryLimitError(
            f"the groom needs about {need / 2**30:.3g} GiB ({params.n_strands} strands x "
            f"{params.samples_along}x{params.samples_around} samples), over the limit of "
            f"{limit / 2**30:.3g} GiB; lower clusters, strands_per_cluster or samples, "
            f"or raise max_memory (--max-memory BYTES)", need=need, limit=limit)
    return need


def make_shape(params: HairParams):
    """The base :class:`hairvtk.shapes.Shape` for ``params``."""
    from . import shapes

    size = params.base_size if params.base_size is not None else DEFAULT_SIZES.get(params.base)
    resolution = (params.base_resolution, params.base_resolution)
    if params.base == "plane":
        return shapes.plane_shape(size, resolution=(params.base_resolution + 1,) * 2)
    if params.base == "sphere":
        return shapes.sphere_shape(size, resolution=resolution)
    if params.base == "torus":
        return shapes.torus_shape(size, params.minor_radius, resolution=resolution)
    from .bases import mesh_shape

    return mesh_shape(params.base, size=params.base_size)


def read_density_map(path: str) -> np.ndarray:
    """Grayscale image as floats in ``[0, 1]``, row 0 at the top (v = 1)."""
    from skimage import io, util
    from skimage.color import rgb2gray, rgba2rgb

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # plugin chatter while probing a non-image
            image = io.imread(path)
    except Exception as error:  # noqa: BLE001 - any reader failure means "not an image"
        raise ParamError(f"density_map is not a readable image: {path!r} ({type(error).__name__})") from None
    image = np.asarray(image)
    if image.ndim == 3 and image.shape[-1] == 4:
        image = rgba2rgb(image)
    if image.ndim == 3 and image.shape[-1] == 3:
        image = rgb2gray(image)
    if image.ndim != 2 or image.size == 0:
        raise ParamError(f"density_map must be a 2-D grayscale image, got shape {image.shape} from {path!r}")
    return np.clip(util.img_as_float(image), 0.0, 1.0)


def sample_density(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Nearest-pixel lookup of ``image`` at texture coordinates ``uv`` (black stays exactly 0)."""
    rows, cols = image.shape
    col = np.clip(np.rint(uv[:, 0] * (cols - 1)), 0, cols - 1).astype(int)
    row = np.clip(np.rint((1.0 - uv[:, 1]) * (rows - 1)), 0, rows - 1).astype(int)
    return image[row, col]


#: Grooms estimated above this many bytes are built on ordinary 4 KiB pages.
SMALL_PAGES_ABOVE = 1024 * 2**20


@contextlib.contextmanager
def page_policy(n_bytes: int):
    """Build grooms over :data:`SMALL_PAGES_ABOVE` bytes on ordinary pages.

    numpy asks Linux for transparent huge pages (``madvise``) for large arrays;
    once free huge pages run out, every large allocation stalls in compaction.
    Measured here: 100,000 strands grew and meshed in 5.8 s with huge pages and
    1.9 s without, while the 5,000-strand figure was faster with them (67 ms
    against 84 ms), so only grooms over a GiB switch. The setting is numpy's
    and process-wide, so it is restored on exit."""
    try:
        from numpy._core import multiarray  # numpy >= 2
    except ImportError:  # pragma: no cover - numpy 1.x
        from numpy.core import multiarray

    setter = getattr(multiarray, "_set_madvise_hugepage", None)
    if setter is None or n_bytes <= SMALL_PAGES_ABOVE:
        yield
        return
    previous = setter(False)
    try:
        yield
    finally:
        setter(previous)


@contextlib.contextmanager
def _blas_single_thread():
    """One BLAS thread per batch thread: the GEMMs here are small, and OpenBLAS's own
    threads on them were erratic and up to 4x slower on these 2-core machines."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        yield


def _progress(total, enabled):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="strand", desc="growing", leave=False)


def grow(params: HairParams | None = None, *, progress: bool | None = None, tessellate: bool = True,
         **changes) -> "Groom":
    """Grow a groom.

    Parameters
    ----------
    params : HairParams, optional
        The parameters (default ``HairParams()``); keyword ``changes`` replace fields.
    progress : bool, optional
        Show a tqdm bar; by default only for large grooms on a terminal.
    tessellate : bool, default: True
        Evaluate the strand surfaces now. With ``False`` the centrelines,
        roots and ring centres are ready at once and :attr:`Groom.points` /
        :attr:`Groom.normals` are evaluated on first use (a level-of-detail
        render that never needs the full tessellation skips it).

    Returns
    -------
    Groom

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=4, strands_per_cluster=3, parts=4))
    >>> groom.roots.shape, groom.ring_centers.shape
    ((12, 3), (12, 5, 3))
    """
    if params is None:
        params = HairParams()
    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    if changes:
        params = params.replace(**changes)
    need = check_memory(params)
    with page_policy(need):
        return _grow(params, progress=progress, tessellate=tessellate)


def _grow(params, *, progress, tessellate):
    shape = make_shape(params)
    root_rng, twist_rng, density_rng = (np.random.default_rng(s)
                                        for s in np.random.SeedSequence(params.seed).spawn(3))
    n_c, per = params.clusters, params.strands_per_cluster
    roots, normals, uv = place_roots(shape, n_c, per, root_rng, mode=params.roots)
    cluster_ids = np.repeat(np.arange(n_c, dtype=np.int32), per)
    if params.style == "messy":
        draws = twist_rng.random((n_c * per, params.parts, 3))
    else:  # combed: one draw per cluster, shared by its strands
        draws = np.repeat(twist_rng.random((n_c, params.parts, 3)), per, axis=0)
    keep_draws = density_rng.random(n_c * per)
    if params.density_map is not None:
        keep = keep_draws < sample_density(read_density_map(params.density_map), uv)
        if not keep.any():
            raise ParamError(f"density_map leaves no strand: {params.density_map!r} is black "
                             f"wherever the {len(keep)} roots fall; lighten it or add clusters")
        roots, normals, uv, draws, cluster_ids = (a[keep] for a in (roots, normals, uv, draws, cluster_ids))
    offsets = ring_offsets(normals, draws, length_range=params.length_range,
                           rest_angle_range=params.rest_angle_range, twist=params.twist)
    centers = roots[:, None, :] + offsets
    evaluator = StrandEvaluator(params.parts, params.samples_along, params.samples_around)
    groom = Groom(params, shape, roots, normals, centers, offsets, cluster_ids, uv,
                  evaluator.centerlines(centers), evaluator=evaluator)
    if tessellate:
        groom.tessellate(progress=progress)
    return groom


def tessellate_strands(params, centers, evaluator, *, progress=None):
    """Points and unit normals of every strand surface, ``(n, samples_along, samples_around, 3)`` float32.

    Strands are built in fixed spans of :data:`SPAN` on up to :data:`THREADS`
    threads (numpy and BLAS release the GIL), BLAS pinned to one thread.
    """
    n = len(centers)
    shape_out = (n, params.samples_along, params.samples_around, 3)
    with page_policy(n * bytes_per_strand(params)):
        points = np.empty(shape_out, dtype=np.float32)
        point_normals = np.empty(shape_out, dtype=np.float32)
    if progress is None:
        progress = n >= 32 * SPAN and sys.stderr.isatty()
    bar = _progress(n, progress)

    def build(span):  # one batch of a thousand strands
        start, stop = span
        nets = control_nets(centers[start:stop], params.thickness, rings=params.rings,
                            taper=params.taper)
        evaluator.grid.evaluate(nets.transpose(1, 0, 2, 3), evaluator.weights,
                                out=points[start:stop], normals_out=point_normals[start:stop])
        return stop - start

    # Fixed spans, whatever the number of threads, so the arithmetic (BLAS blocking
    # included) and hence every bit of the result is the same on any machine.
    spans = [(start, min(start + SPAN, n)) for start in range(0, n, SPAN)]
    workers = max(1, min(THREADS, len(spans)))
    with page_policy(n * bytes_per_strand(params)), _blas_single_thread(), \
            ThreadPoolExecutor(workers) as pool:
        for done in pool.map(build, spans):
            if bar is not None:
                bar.update(done)
    if bar is not None:
        bar.close()
    return points, point_normals


class Groom:
    """A grown groom: arrays, and meshes built from them on first use.

    Attributes
    ----------
    params : HairParams
    roots : (n_strands, 3) ndarray
        Root points on the base.
    directions : (n_strands, 3) ndarray
        Unit base normals at the roots (growth directions).
    ring_centers : (n_strands, parts + 1, 3) ndarray
        Ring centres, ``ring_centers[:, 0] == roots``.
    offsets : (n_strands, parts + 1, 3) ndarray
        Ring centres relative to the root (``ring_centers = roots + offsets``);
        identical within a combed cluster on the plane.
    cluster_ids : (n_strands,) int32 ndarray
    root_uv : (n_strands, 2) ndarray
        Texture coordinates of the roots on the base.
    points, normals : (n_strands, samples_along, samples_around, 3) float32 ndarray
        The tessellated strand surfaces.
    spines : (n_strands, samples_along, 3) ndarray
        Centre curves ``sum N_i(u) c_i``.
    shape : hairvtk.shapes.Shape
        The base as arrays.
    """

    def __init__(self, params, shape, roots, directions, ring_centers, offsets, cluster_ids,
                 root_uv, spines, *, evaluator=None, points=None, normals=None):  # noqa: D107
        self.params = params
        self.shape = shape
        self.roots = roots
        self.directions = directions
        self.ring_centers = ring_centers
        self.offsets = offsets
        self.cluster_ids = cluster_ids
        self.root_uv = root_uv
        self.spines = spines
        self._evaluator = evaluator
        self._points, self._normals = points, normals

    def tessellate(self, *, progress=None) -> "Groom":
        """Evaluate the strand surfaces (once); returns the groom."""
        if self._points is None:
            if self._evaluator is None:
                self._evaluator = StrandEvaluator(self.params.parts, self.params.samples_along,
                                                  self.params.samples_around)
            self._points, self._normals = tessellate_strands(self.params, self.ring_centers,
                                                             self._evaluator, progress=progress)
        return self

    @property
    def points(self) -> np.ndarray:
        """Strand surface points ``(n_strands, samples_along, samples_around, 3)`` float32."""
        return self.tessellate()._points

    @property
    def normals(self) -> np.ndarray:
        """Unit surface normals ``S_u x S_v``, same shape as :attr:`points`, float32."""
        return self.tessellate()._normals

    @property
    def n_strands(self) -> int:
        """Number of strands grown."""
        return len(self.roots)

    @cached_property
    def surface(self):
        """Every strand in one ``pyvista.PolyData`` (see :func:`hairvtk.mesh.strands_mesh`)."""
        from .mesh import strands_mesh

        points = self.points  # tessellate first, then build the mesh arrays
        with page_policy(points.shape[0] * bytes_per_strand(self.params)):
            return strands_mesh(self)

    @cached_property
    def centerlines(self):
        """One polyline per strand, point data ``strand_id``, ``cluster_id``, ``s``."""
        from .mesh import centerlines_mesh

        return centerlines_mesh(self)

    @cached_property
    def base(self):
        """The base as ``pyvista.PolyData`` with normals, texture coordinates and area."""
        from .mesh import shape_mesh

        return shape_mesh(self.shape)

    def __repr__(self):
        p = self.params
        return (f"Groom({self.n_strands} strands, base={p.base!r}, style={p.style!r}, "
                f"parts={p.parts}, seed={p.seed})")
