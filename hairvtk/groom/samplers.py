"""Area-uniform points on each kind of base, drawn whole or by rows.

A :class:`Sampler` draws candidate points on a base in two steps (``propose``,
then ``finish`` the kept ones), so the roots of a groom's clusters
(:func:`hairvtk.groom.voronoi.voronoi_roots`) and a groom's children
(:mod:`hairvtk.groom.modifiers.interpolate`) pay for the exact surface only
where a point is kept. On the sphere and torus the points are exact NURBS
points: the area element factors into a function of ``u`` times one of ``v``
(see :class:`_NurbsSampler`). :func:`uniform_rows` draws rows of a random draw
alone, so a span of strands is drawn in the time and memory of the span.
"""

from __future__ import annotations

import functools

import numpy as np

from ..nurbs.exact import matmul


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
        return plane_points(xz, self.origin, self.axes), state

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
        return plane_points(xz, self.origin, self.axes), normals, xz / self.side + 0.5


def plane_points(xz, origin, axes):
    """Points of the plane's square at its own ``(x, z)``, in the world.

    Parameters
    ----------
    xz : (n, 2) ndarray of float
        Coordinates along the plane's own ``x`` and ``z`` axes.
    origin : (3,) ndarray of float
        The plane's centre in the world.
    axes : (3, 3) ndarray of float
        The plane's axes as columns (``x``, the normal ``y``, ``z``).

    Returns
    -------
    (n, 3) ndarray of float
        The points in the world.
    """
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
