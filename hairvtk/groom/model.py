"""grow(params) -> Groom: clusters of twisted NURBS strands on a base, as arrays.

The hair is pure numpy until a mesh is asked for: :attr:`Groom.surface`,
:attr:`Groom.centerlines` and :attr:`Groom.base` build ``pyvista.PolyData``
on first access (through :mod:`hairvtk.mesh`).
"""

from __future__ import annotations

import contextlib
import functools
import sys
from concurrent.futures import ThreadPoolExecutor
from functools import cached_property

import numpy as np

from .density_map import read_density_map, sample_density
from .memory import (SPAN, MemoryLimitError, available_memory, bytes_per_strand, check_memory,
                     estimate_bytes, memory_limit, page_policy, side_threads)
from .params import HairParams, ParamError
from .roots import place_roots
from .strands import ring_frames, ring_offsets, strand_evaluator
from .buffers import MeshBuffers, spans
from ..mesh.topology import strand_topology

#: Side threads for the mesh's memory, or ``None``: :func:`hairvtk.memory.side_threads`.
SIDE_THREADS = None

__all__ = ["Groom", "MemoryLimitError", "available_memory", "bytes_per_strand", "check_memory",
           "estimate_bytes", "grow", "make_shape", "memory_limit", "read_density_map",
           "sample_density", "tessellate_strands"]


def make_shape(params: HairParams):
    """The base :class:`hairvtk.shapes.Shape` for ``params``.

    Plane, sphere and torus shapes are built once per size and resolution and
    shared by every groom on them (their arrays are read-only); mesh bases
    are read each time (the file may change).
    """
    if params.base in ("plane", "sphere", "torus"):
        return _builtin_shape(params.base, params.base_size, params.base_resolution,
                              params.minor_radius)
    from ..mesh.bases import mesh_shape

    return mesh_shape(params.base, size=params.base_size)


@functools.lru_cache(maxsize=16)
def _builtin_shape(base, base_size, resolution, minor_radius):
    from . import shapes

    # Without base_size, each factory's own default (plane 400, sphere and torus 100).
    sized = (lambda name: {}) if base_size is None else (lambda name: {name: base_size})
    if base == "plane":
        shape = shapes.plane_shape(**sized("size"), resolution=(resolution + 1,) * 2)
    elif base == "sphere":
        shape = shapes.sphere_shape(**sized("radius"), resolution=(resolution, resolution))
    else:
        shape = shapes.torus_shape(**sized("major_radius"), minor_radius=minor_radius,
                                   resolution=(resolution, resolution))
    for array in (shape.points, shape.normals, shape.uv, shape.faces):
        array.setflags(write=False)
    return shape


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
        return _grow(params, need, progress=progress, tessellate=tessellate)


def _grow(params, need, *, progress, tessellate):
    shape = make_shape(params)
    root_rng, twist_rng, density_rng = (np.random.default_rng(s)
                                        for s in np.random.SeedSequence(params.seed).spawn(3))
    n_c, per = params.clusters, params.strands_per_cluster
    cluster_ids = np.repeat(np.arange(n_c, dtype=np.int32), per)
    along, around = params.samples_along, params.samples_around
    # The mesh's arrays need only the number of strands and their cluster ids: a side
    # thread maps their pages and fills the connectivity and point data from here on
    # (from the start, unless a density map decides which strands grow), while this
    # thread grows the strands and then evaluates them.
    with ThreadPoolExecutor(SIDE_THREADS or side_threads(need)) as side:
        def buffers(ids):
            return MeshBuffers(side, params, ids) if tessellate else None

        pending = buffers(cluster_ids) if params.density_map is None else None
        roots, normals, uv = place_roots(shape, n_c, per, root_rng, mode=params.roots)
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
            roots, normals, uv, draws, cluster_ids = (a[keep] for a in (roots, normals, uv, draws,
                                                                         cluster_ids))
            pending = buffers(cluster_ids)
        evaluator = strand_evaluator(params.parts, along, around)
        offsets = ring_offsets(normals, draws, length_range=params.length_range,
                               rest_angle_range=params.rest_angle_range, twist=params.twist)
        centers = roots[:, None, :] + offsets
        groom = Groom(params, shape, roots, normals, centers, offsets, cluster_ids, uv,
                      evaluator.centerlines(centers), evaluator=evaluator)
        if tessellate:
            groom._evaluate(progress, pending)
    return groom


def tessellate_strands(params, centers, evaluator, *, progress=None, out=None):
    """Points and unit normals of every strand surface, ``(n, samples_along, samples_around, 3)`` float32.

    Evaluated on this thread in fixed spans of :data:`hairvtk.memory.SPAN`
    strands, BLAS pinned to one thread, into ``out = (points, normals)`` if
    given. One thread on purpose: the evaluation is many numpy calls of tens
    of microseconds, and two threads making them only trade the GIL
    (measured here: no faster than one); a side thread is better spent on
    the mesh's memory (:class:`hairvtk.buffers.MeshBuffers`).
    """
    n = len(centers)
    if out is None:
        shape_out = (n, params.samples_along, params.samples_around, 3)
        with page_policy(n * bytes_per_strand(params)):
            out = np.empty(shape_out, dtype=np.float32), np.empty(shape_out, dtype=np.float32)
    points, point_normals = out
    if progress is None:
        progress = n >= 32 * SPAN and sys.stderr.isatty()
    bar = _progress(n, progress)
    # Every ring's frame at once (a loop over rings, vectorized over all strands);
    # then the surfaces span by span.
    frames = ring_frames(centers, params.thickness, rings=params.rings, taper=params.taper)
    with _blas_single_thread():
        for start, stop in spans(n):
            evaluator.sweep.evaluate(frames[:, :, start:stop], out=points[start:stop],
                                     normals_out=point_normals[start:stop])
            if bar is not None:
                bar.update(stop - start)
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
                 root_uv, spines, *, evaluator=None, points=None, normals=None):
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
        self._topology = None

    def tessellate(self, *, progress=None) -> "Groom":
        """Evaluate the strand surfaces (once); returns the groom.

        The mesh's connectivity and point data (:meth:`topology`) are filled
        by the same worker threads, span by span, ahead of the surfaces.
        """
        if self._points is None:
            need = self.n_strands * bytes_per_strand(self.params)
            with ThreadPoolExecutor(SIDE_THREADS or side_threads(need)) as side:
                buffers = MeshBuffers(side, self.params, self.cluster_ids,
                                      with_topology=self._topology is None)
                self._evaluate(progress, buffers)
        return self

    def _evaluate(self, progress, buffers):
        """Points and normals into ``buffers`` (:class:`hairvtk.buffers.MeshBuffers`), and its topology."""
        if self._evaluator is None:
            self._evaluator = strand_evaluator(self.params.parts, self.params.samples_along,
                                               self.params.samples_around)
        self._points, self._normals = tessellate_strands(
            self.params, self.ring_centers, self._evaluator, progress=progress,
            out=(buffers.points, buffers.normals))
        topology = buffers.topology()
        if self._topology is None:
            self._topology = topology

    def _build_topology(self):
        return strand_topology(self.n_strands, self.params.samples_along,
                               self.params.samples_around, self.cluster_ids)

    def topology(self) -> dict:
        """Cells and point data of :attr:`surface` (see :func:`hairvtk.topology.strand_topology`)."""
        if self._topology is None:
            self._topology = self._build_topology()
        return self._topology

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
        from ..mesh.polydata import strands_mesh

        points = self.points  # tessellate first, then build the mesh arrays
        with page_policy(points.shape[0] * bytes_per_strand(self.params)):
            return strands_mesh(self)

    @cached_property
    def centerlines(self):
        """One polyline per strand, point data ``strand_id``, ``cluster_id``, ``s``."""
        from ..mesh.polydata import centerlines_mesh

        return centerlines_mesh(self)

    @cached_property
    def base(self):
        """The base as ``pyvista.PolyData`` with normals, texture coordinates and area."""
        from ..mesh.polydata import shape_mesh

        return shape_mesh(self.shape)

    def __repr__(self):
        p = self.params
        return (f"Groom({self.n_strands} strands, base={p.base!r}, style={p.style!r}, "
                f"parts={p.parts}, seed={p.seed})")
