"""Where strands grow: cluster centres and roots on each kind of base, as arrays.

Clusters tile the base (``roots="area"``, the default): every cluster is the
Voronoi cell of its centre, the part of the base nearer to that centre than
to any other, and its ``strands_per_cluster`` roots are uniform in that cell.
The cells cover the base without gaps or overlap, so a combed cluster (one
twist for all its strands) reads as one patch of parallel hair on any base.

* Centres: area-stratified on the base (a jittered grid through the
  sphere's and torus's area-preserving parametrization; independent draws
  on meshes), then relaxed by a few Lloyd steps
  (:data:`~hairvtk.groom.voronoi.LLOYD_STEPS`) towards blue noise, so the cells have near-equal
  areas and, with the same count in each, the strand density is near
  uniform (area-uniform centres alone leave cells from a tenth to three
  times the mean area, and as dense or sparse hair). A Lloyd step moves each
  centre to the mean of an area-uniform cloud of the base's points in its
  cell, snapped back to the nearest point of the cloud (so centres stay on
  the surface whatever its shape).
* Roots: candidates area-uniform on the exact surface (exact NURBS points
  and normals on the sphere and torus, whose area element factors into a
  function of ``u`` times one of ``v``: see :class:`_NurbsSampler`), each
  given to its nearest centre,
  drawn in rounds until every cell holds ``strands_per_cluster``; the first
  ones of each cell are kept, cluster-major. Every cluster holds the same
  count, the paper's "strands per cluster". One-strand clusters are their
  own centres, area-uniform (not relaxed: their roots stay a uniform random
  pattern, Clark-Evans ratio 1).
* Nearest means nearest in 3-D (a scipy ``cKDTree`` over the centres): on
  the sphere that is exactly the geodesic nearest (distance along the
  surface grows with the chord); on the torus and on meshes the two agree
  wherever the base's other parts are farther away than a cell is wide
  (the presets' torus: cells about 110 across, its tube 160 thick, its hole 640 across).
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

from ..nurbs.exact import matmul
from .voronoi import voronoi_roots


def uniform_rows(rng, total: int, span=None, columns: int = 1):
    """Rows ``start .. stop - 1`` of ``rng.random((total, columns))``, drawn alone.

    numpy's PCG64 makes a float64 of one step of its stream, so the rows before
    ``start`` are skipped by advancing the generator past them, and the rows
    after ``stop`` likewise: the rows are the whole draw's, bit for bit, and the
    generator is left where the whole draw leaves it. A span of a groom's
    strands is drawn alone so, in time and memory of the span.

    Parameters
    ----------
    rng : numpy.random.Generator
        A PCG64 generator (``numpy.random.default_rng``'s).
    total : int
        Rows of the whole draw.
    span : (int, int), optional
        ``(start, stop)``; default all the rows.
    columns : int, default: 1
        Draws a row.

    Returns
    -------
    (stop - start, columns) float64 ndarray

    Examples
    --------
    >>> import numpy as np
    >>> whole = np.random.default_rng(1).random((10, 2))
    >>> rng = np.random.default_rng(1)
    >>> bool((uniform_rows(rng, 10, (3, 5), 2) == whole[3:5]).all())
    True
    >>> bool(rng.random() == np.random.default_rng(1).random(21)[-1])
    True
    """
    start, stop = (0, total) if span is None else span
    if start:
        rng.bit_generator.advance(start * columns)
    out = rng.random((stop - start, columns))
    if total - stop:
        rng.bit_generator.advance((total - stop) * columns)
    return out


def plane_grid_roots(shape, clusters, per_cluster, rng):
    """Roots uniform in each cluster's square of a ``sqrt(clusters)``-wide grid on the plane.

    Cluster ``k`` is the square in column ``k % n_cols`` and row
    ``k // n_cols`` (``n_cols = ceil(sqrt(clusters))``), counted from the
    corner at ``(-size / 2, -size / 2)`` of the plane's own ``(x, z)``.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A plane base (``kind="plane"``).
    clusters : int
        Number of clusters (squares), a square number for a full grid.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots in the world and the plane's normal at each.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    side = shape.size
    n_cols = int(np.ceil(np.sqrt(clusters)))
    cell = side / n_cols
    k = np.arange(clusters)
    corner = np.column_stack([k % n_cols, k // n_cols]) * cell - side / 2  # (x, z)
    offsets = rng.random((clusters, per_cluster, 2)) * cell
    xz = (corner[:, None, :] + offsets).reshape(-1, 2)
    axes = np.asarray(shape.axes)
    points = _plane_points(xz, np.asarray(shape.origin), axes)
    normals = np.tile(axes[:, 1], (len(xz), 1))
    uv = xz / side + 0.5
    return points, normals, uv


class Sampler:
    """Area-uniform points on a base, in two steps: ``propose`` points, ``finish`` the kept ones.

    ``propose(n, rng) -> (points, state)`` draws ``n`` area-uniform points
    ``(n, 3)`` (and whatever ``finish`` needs, rows matching the points);
    ``finish(state) -> (points, normals, uv)`` completes the rows kept
    (candidate roots are many; normals and texture coordinates are only
    needed for the roots). Calling the sampler does both.
    """

    def __call__(self, n, rng):
        """Draw ``n`` roots and complete them (``finish(draw(n, rng))``).

        Parameters
        ----------
        n : int
            The number of roots.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        tuple
            What ``finish`` returns: points ``(n, 3)``, normals ``(n, 3)`` and texture
            coordinates.
        """
        return self.finish(self.draw(n, rng))

    def draw(self, n, rng, *, span=None):
        """The draws of ``n`` points, what ``finish`` completes (``propose``'s state).

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from (PCG64 with ``span``).
        span : (int, int), optional
            Only the rows ``start .. stop - 1`` of the ``n`` draws, the same values,
            drawn alone: the generator is advanced past the other rows'
            (:func:`uniform_rows`), and left where all ``n`` draws leave it. The
            bases' samplers draw spans; this generic one does not.

        Returns
        -------
        tuple of ndarray
            The state, rows matching the points (for :meth:`take` and ``finish``).
        """
        if span is not None:
            raise NotImplementedError(f"{type(self).__name__} cannot draw a span of its points")
        return self.propose(n, rng)[1]

    def stratified(self, n, rng):
        """``n`` points spread more evenly than independent draws (default: independent).

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        (n, 3) ndarray
            Points on the base (the cluster centres before relaxation).
        """
        return self.propose(n, rng)[0]

    def take(self, state, rows):
        """The rows ``rows`` of a ``state``.

        Parameters
        ----------
        state : tuple of ndarray
            What :meth:`draw` (or ``propose``) returned.
        rows : int ndarray or slice
            The rows to keep.

        Returns
        -------
        tuple of ndarray
            ``state`` with each array cut to ``rows``, for ``finish``.
        """
        return tuple(array[rows] for array in state)


class _NurbsSampler(Sampler):
    """The sphere and the torus: surfaces of revolution, whose area element factors.

    For ``S(u, v) = (x(u) C(v), z(u))`` with ``C`` the rational unit circle,
    ``|S_u x S_v| = |x(u)| |(x', z')(u)| |C'(v)|``: a function of ``u`` times
    one of ``v``, so ``u`` and ``v`` are drawn independently from their own
    densities by inverting tabulated distribution functions (:data:`TABLE`
    intervals each, linear in between), and the points are evaluated on the
    exact surface.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A NURBS base (its ``surface`` set).
    """

    def __init__(self, shape):
        self.surface = shape.surface
        (self.u0, self.u1), (self.v0, self.v1) = self.surface.domain_u, self.surface.domain_v
        self.tables = _area_tables(self.surface)

    def parameters(self, n, rng, *, span=None):
        """Surface parameters ``(u, v)`` of ``n`` area-uniform points.

        ``n`` uniform draws for ``u``, then ``n`` for ``v``.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.
        span : (int, int), optional
            Only the points ``start .. stop - 1``, drawn alone (:func:`uniform_rows`).

        Returns
        -------
        u, v : (n,) ndarray
            Parameters in the surface's domains (``stop - start`` of each with ``span``).
        """
        (u_grid, u_cdf), (v_grid, v_cdf) = self.tables
        u = uniform_rows(rng, n, span)[:, 0]
        return _inverse(u, u_cdf, u_grid), _inverse(uniform_rows(rng, n, span)[:, 0], v_cdf, v_grid)

    def propose(self, n, rng):
        """``n`` area-uniform points and their parameters.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        points : (n, 3) ndarray
            Points on the exact surface.
        state : (ndarray, ndarray)
            Their parameters ``(u, v)``.
        """
        u, v = self.parameters(n, rng)
        return _surface_points(self.surface, u, v), (u, v)

    def draw(self, n, rng, *, span=None):
        """The parameters ``(u, v)`` of ``n`` points, as :meth:`propose` draws them.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.
        span : (int, int), optional
            Only the points ``start .. stop - 1``, drawn alone (:func:`uniform_rows`).

        Returns
        -------
        u, v : (n,) ndarray
            Parameters in the surface's domains.
        """
        return self.parameters(n, rng, span=span)  # propose's draws, no points thrown away

    def stratified(self, n, rng):
        """Jittered-grid points, stratified by area.

        The map from the unit square of the two distribution functions to the surface preserves
        area, so ``n`` of the ``k x k`` squares (``k = ceil(sqrt(n))``), a random point in each, are
        stratified by area.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        (n, 3) ndarray
            Points on the exact surface.
        """
        k = int(np.ceil(np.sqrt(n)))
        cells = rng.choice(k * k, size=n, replace=False) if k * k > n else np.arange(n)
        square = (np.column_stack([cells // k, cells % k]) + rng.random((n, 2))) / k
        (u_grid, u_cdf), (v_grid, v_cdf) = self.tables
        u, v = _inverse(square[:, 0], u_cdf, u_grid), _inverse(square[:, 1], v_cdf, v_grid)
        return _surface_points(self.surface, u, v)

    def finish(self, state):
        """Points, unit normals and texture coordinates at the parameters ``state``.

        Parameters
        ----------
        state : (ndarray, ndarray)
            Parameters ``(u, v)``, each ``(n,)``.

        Returns
        -------
        points, normals : (n, 3) ndarray
            On the exact surface.
        uv : (n, 2) ndarray
            Texture coordinates, laid out as :func:`hairvtk.groom.shapes.nurbs_shape`'s.
        """
        u, v = state
        points, normals = self.surface.sample(u, v)
        uv = np.column_stack([(v - self.v0) / (self.v1 - self.v0),
                              1.0 - (u - self.u0) / (self.u1 - self.u0)])
        return points, normals, uv


#: Intervals of the tabulated distribution functions of the sphere's and torus's parameters.
TABLE = 4096


def _inverse(x, cdf, grid):
    """``np.interp(x, cdf, grid)``, the same values, for ``x`` in any order.

    ``np.interp`` searches each ``x`` from where the previous one was found:
    in sorted order that is a step or two, in random order a whole binary
    search of the table, several times slower.
    Each value is found in the one interval that holds it either way.
    """
    order = np.argsort(x)
    out = np.empty_like(x, dtype=float)
    out[order] = np.interp(x[order], cdf, grid)
    return out


@functools.lru_cache(maxsize=16)
def _area_tables(surface):
    """``((u_grid, u_cdf), (v_grid, v_cdf))``: the parameters' distribution functions by area."""
    (u0, u1), (v0, v1) = surface.domain_u, surface.domain_v
    u_grid, v_grid = np.linspace(u0, u1, TABLE + 1), np.linspace(v0, v1, TABLE + 1)
    # the factors, each along a line of the other parameter where it is not zero
    f = surface.area_elements(u_grid, [0.5 * (v0 + v1)])[:, 0]
    g = surface.area_elements([0.5 * (u0 + u1)], v_grid)[0]

    def cdf(grid, density):
        cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1])
                                                       * np.diff(grid))])
        return grid, cumulative / cumulative[-1]

    return cdf(u_grid, f), cdf(v_grid, g)


def _surface_points(surface, u, v):
    """Points ``S(u, v)`` at scattered parameter pairs (no normals)."""
    return surface.points_at(u, v)


def _nurbs_sampler(shape):
    """The area-uniform :class:`Sampler` of a NURBS base (sphere or torus)."""
    return _NurbsSampler(shape)


class _PlaneSampler(Sampler):
    """Uniform on the square plane ``y = 0`` of the base's own frame.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A plane base.
    """

    def __init__(self, shape):
        self.side = shape.size
        self.origin, self.axes = np.asarray(shape.origin), np.asarray(shape.axes)

    def propose(self, n, rng):
        """``n`` uniform points of the square and their own ``(x, z)``.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        points : (n, 3) ndarray
            Points in the world.
        state : tuple of one (n, 2) ndarray
            Their ``(x, z)`` in the plane's own frame.
        """
        (xz,) = state = self.draw(n, rng)
        return _plane_points(xz, self.origin, self.axes), state

    def draw(self, n, rng, *, span=None):
        """The plane's own ``(x, z)`` of ``n`` uniform points (two draws a point).

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.
        span : (int, int), optional
            Only the points ``start .. stop - 1``, drawn alone (:func:`uniform_rows`).

        Returns
        -------
        tuple of one (n, 2) ndarray
            ``(x, z)`` in the plane's own frame.
        """
        return ((uniform_rows(rng, n, span, 2) - 0.5) * self.side,)

    def finish(self, state):
        """Points, normals and texture coordinates at the plane's own ``(x, z)``.

        Parameters
        ----------
        state : tuple of one (n, 2) ndarray
            ``(x, z)`` in the plane's own frame.

        Returns
        -------
        points, normals : (n, 3) ndarray
            Points in the world and the plane's normal.
        uv : (n, 2) ndarray
            ``(x, z) / size + 0.5``.
        """
        (xz,) = state
        normals = np.tile(self.axes[:, 1], (len(xz), 1))
        return _plane_points(xz, self.origin, self.axes), normals, xz / self.side + 0.5


def _plane_points(xz, origin, axes):
    """Points of the plane's square at its own ``(x, z)``, in the world."""
    return origin + np.outer(xz[:, 0], axes[:, 0]) + np.outer(xz[:, 1], axes[:, 2])


def _plane_sampler(shape):
    return _PlaneSampler(shape)


def _triangle_points(shape, tri, a, b):
    """Area-uniform points in triangles ``tri`` (uniform draws ``a``, ``b``), normals and uv."""
    flip = a + b > 1
    a, b = np.where(flip, 1 - a, a), np.where(flip, 1 - b, b)
    weights = np.column_stack([1 - a - b, a, b])  # (n, 3)
    corners = shape.faces[tri]  # (n, 3)

    def blend(values):
        return matmul(weights[:, None, :], values[corners])[:, 0]  # fixed order, no BLAS

    normals = blend(shape.normals)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return blend(shape.points), normals, blend(shape.uv)


class _MeshSampler(Sampler):
    """Area-uniform on a triangle mesh.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A mesh base, its faces triangles.
    """

    def __init__(self, shape):
        self.shape = shape
        tri_points = shape.points[shape.faces]
        areas = 0.5 * np.linalg.norm(np.cross(tri_points[:, 1] - tri_points[:, 0],
                                              tri_points[:, 2] - tri_points[:, 0]), axis=1)
        self.cdf = np.cumsum(areas) / areas.sum()

    def propose(self, n, rng):
        """``n`` area-uniform points, complete (the state is the whole result).

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.

        Returns
        -------
        points : (n, 3) ndarray
            Points on the triangles.
        state : (points, normals, uv)
            The points, their blended unit vertex normals ``(n, 3)`` and texture
            coordinates ``(n, 2)``.
        """
        state = self.draw(n, rng)
        return state[0], state

    def draw(self, n, rng, *, span=None):
        """``n`` area-uniform points, complete: a triangle by area, then two draws in it.

        ``n`` uniform draws pick the triangles, ``n`` more and ``n`` more the
        points in them.

        Parameters
        ----------
        n : int
            The number of points.
        rng : numpy.random.Generator
            The random generator the draws come from.
        span : (int, int), optional
            Only the points ``start .. stop - 1``, drawn alone (:func:`uniform_rows`).

        Returns
        -------
        points, normals : (n, 3) ndarray
            Points on the triangles and their blended unit vertex normals.
        uv : (n, 2) ndarray
            Texture coordinates.
        """
        pick = uniform_rows(rng, n, span)[:, 0]
        tri = np.minimum(np.searchsorted(self.cdf, pick, side="right"), len(self.cdf) - 1)
        a = uniform_rows(rng, n, span)[:, 0]
        return _triangle_points(self.shape, tri, a, uniform_rows(rng, n, span)[:, 0])

    def finish(self, state):
        """The state itself: :meth:`propose` completes the points.

        Parameters
        ----------
        state : (ndarray, ndarray, ndarray)
            Points, normals and texture coordinates.

        Returns
        -------
        points, normals : (n, 3) ndarray
            The roots and unit normals.
        uv : (n, 2) ndarray
            Texture coordinates.
        """
        return state


def _mesh_sampler(shape):
    return _MeshSampler(shape)


def nurbs_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Roots, normals and texture coordinates on a NURBS base.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A sphere or torus (its ``surface`` set).
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: roots uniform in the clusters' Voronoi cells
        (:func:`~hairvtk.groom.voronoi.voronoi_roots`); ``"vertex"``: the paper's rule, each root
        on a random vertex of the tessellation.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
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
    """Roots on a triangulated mesh base.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A mesh base, its faces triangles.
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: roots uniform in the clusters' Voronoi cells
        (:func:`~hairvtk.groom.voronoi.voronoi_roots`); ``"vertex"``: the paper's rule, each root
        on a random vertex of the tessellation.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    if mode == "vertex":
        pick = rng.integers(0, len(shape.points), clusters * per_cluster)
        return shape.points[pick], shape.normals[pick], shape.uv[pick]
    return voronoi_roots(_mesh_sampler(shape), clusters, per_cluster, rng)


def plane_roots(shape, clusters, per_cluster, rng):
    """Roots on the plane: the grid for a square number of clusters, else Voronoi cells.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        A plane base.
    clusters : int
        Number of clusters.
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates; strand ``i`` belongs to cluster ``i // per_cluster``.
    """
    if int(np.sqrt(clusters)) ** 2 == clusters:
        return plane_grid_roots(shape, clusters, per_cluster, rng)
    return voronoi_roots(_plane_sampler(shape), clusters, per_cluster, rng)


def place_roots(shape, clusters, per_cluster, rng, *, mode="area"):
    """Dispatch on the base's kind; returns ``(points, normals, uv)``, cluster-major.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        The base.
    clusters, per_cluster : int
        Number of clusters, and roots in each.
    rng : numpy.random.Generator
        The random generator the roots are drawn from.
    mode : {"area", "vertex"}, default: "area"
        ``"area"``: clusters are the Voronoi cells of relaxed centres (see
        the module's notes); ``"vertex"``: the paper's random vertices
        (ignored on the plane).

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates. Strand ``i`` belongs to cluster ``i // per_cluster``.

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

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        The base.
    n : int
        The number of points.
    rng : numpy.random.Generator
        The random generator the points are drawn from.

    Returns
    -------
    points, normals : (n, 3) ndarray
        Points on the base and unit normals there.
    uv : (n, 2) ndarray
        Texture coordinates.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk.groom.shapes import plane_shape
    >>> points, normals, uv = sample_base(plane_shape(2.0), 5, np.random.default_rng(0))
    >>> points.shape, bool(np.all(points[:, 1] == 0))
    ((5, 3), True)
    """
    return base_sampler(shape)(n, rng)


def base_sampler(shape) -> Sampler:
    """The area-uniform :class:`Sampler` of any base (:func:`sample_base` calls it).

    ``finish(take(draw(n, rng), rows))`` completes any rows of the draws on their
    own, the same values as all of them at once (blocks of roots on two threads).

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape
        The base: a plane, a NURBS base or a triangle mesh.

    Returns
    -------
    Sampler
        A new sampler of the base.
    """
    if shape.kind == "plane":
        return _plane_sampler(shape)
    if shape.surface is not None:
        return _nurbs_sampler(shape)
    return _mesh_sampler(shape)
