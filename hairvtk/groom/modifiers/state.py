"""The strands while a modifier stack runs, and the kernels that work on them.

While a stack runs the strands are a :class:`State`: planar arrays
``(3, n, m)`` of points relative to their roots (the roots float64, apart),
:data:`DENSE_DTYPE` for points on the curve. The kernels here (arc lengths,
tangents, resampling by arc length, keeping lengths) are vectorized over all
the strands of a block and their points: numpy only, no loop over strands.
:class:`Sizes` and :func:`state_bytes` are how the memory guard counts a state
before it is made.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ...nurbs.exact import dot3
from .schema import map_values

#: Working precision of points on the curve (``State.dense``): float32, relative to the
#: root. Its rounding (6e-8 of a strand's length) is far below the dense samples' own
#: error (the chords of :data:`~hairvtk.groom.modifiers.stack.FINE` samples a span, 1e-3 of a
#: span); the roots stay float64, exact. A control polygon (not dense) stays float64.
DENSE_DTYPE = np.float32



@dataclasses.dataclass(frozen=True)
class Sizes:
    """The strands a modifier is handed, as the memory guard counts them.

    Parameters
    ----------
    n : int
        Strands.
    m : int
        Points along each.
    width : int
        Values carried along them besides the radius (:data:`CARRIED`: colour 3,
        opacity 1).
    itemsize : int
        Bytes of a coordinate: 4 for points on the curve (:data:`DENSE_DTYPE`),
        8 for a control polygon.
    clusters : int
        Most clusters among them (``cluster_id`` + 1; 0 without clusters).
    longest : float
        Length of the longest strand, or a bound on it (frizz's kinks follow it).
    extent : float
        Diagonal of the box around the roots and the base (how far clump moves a root).
    curve_bytes : int
        Bytes of the curve attributes of one strand (``direction``, ``cluster_id``, ...).
    """

    n: int
    m: int
    width: int = 0
    itemsize: int = 4
    clusters: int = 0
    longest: float = 0.0
    extent: float = 0.0
    curve_bytes: int = 0

    def replace(self, **changes) -> "Sizes":
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Fields and their new values.

        Returns
        -------
        Sizes
        """
        return dataclasses.replace(self, **changes)


def state_bytes(sizes: Sizes) -> int:
    """Bytes of a :class:`State` of ``sizes``.

    The roots and curve attributes a strand, and points, radius and carried values a point.

    Parameters
    ----------
    sizes : Sizes
        The strands' sizes.

    Returns
    -------
    int
    """
    points = sizes.n * sizes.m * sizes.itemsize * (4 + sizes.width)
    return sizes.n * (3 * 8 + sizes.curve_bytes) + points


def strand_random(rng, state, columns: int = 1):
    """Uniform draws ``(n, columns)`` for the state's strands, as the whole groom draws them.

    The whole groom's ``rng.random((total, columns))`` cut to the rows of the
    state's :attr:`State.span`: the generator (numpy's PCG64) is advanced past
    the rows before and after, so a chunk of strands draws what the same
    strands draw in the whole groom, and ``rng`` is left where the whole draw
    leaves it.

    Parameters
    ----------
    rng : numpy.random.Generator
        A PCG64 generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).
    state : State
        The strands (``state.span``: where they sit in the groom).
    columns : int, default: 1
        Draws a strand.

    Returns
    -------
    (n, columns) float64 ndarray
    """
    from ..samplers import uniform_rows

    if state.span is None:
        return rng.random((state.n, columns))
    start, total = state.span
    return uniform_rows(rng, total, (start, start + state.n), columns)


class State:
    """The strands while a stack runs: every strand ``m`` points.

    The modifiers change ``xyz`` and ``radius`` in place (the stack owns them).
    The parameters are kept as attributes of the same names.

    Parameters
    ----------
    roots : (n, 3) float64 ndarray
    xyz : (3, n, m) ndarray
        Centreline control points relative to the root, planar (one
        ``(n, m)`` array per coordinate): :data:`DENSE_DTYPE` when ``dense``
        (points on the curve at even arc length, what most modifiers need),
        float64 for the original control polygon.
    radius : (n, m) ndarray
    curve_data : dict of (n, ...) ndarray
        ``root``, ``direction``, ``cluster_id``, ``root_uv`` (and any other).
    shape : Shape or None
        The base.
    dense : bool
        Whether the points are on the curve (resampled), not the control polygon.
    params : HairParams or None
        The groom's parameters (a density map for ``interpolate``).
    point_data : dict of (w, n, m) ndarray, optional
        The other values along the strands the stack carries (:data:`CARRIED`:
        colour, ``w = 3``, and opacity, ``w = 1``), planar as ``xyz``; every
        modifier that resamples or combines the radius does the same to them.

    Attributes
    ----------
    memo : dict or None
        What a modifier may keep between frames of an animation.
    memo_key : int
        The running modifier's place in the stack, its key in ``memo``.
    """

    def __init__(self, roots, xyz, radius, curve_data, *, shape=None, dense=False, params=None,
                 point_data=None):
        self.roots, self.xyz, self.radius = roots, xyz, radius
        self.curve_data = curve_data
        self.shape, self.dense, self.params = shape, dense, params
        self.point_data = {} if point_data is None else point_data
        #: What a modifier may keep between frames of an animation (``{key: value}``), or None.
        self.memo, self.memo_key = None, 0
        #: ``(start, total)``: these strands are strands ``start ..`` of a groom of ``total``
        #: grown in chunks (:mod:`hairvtk.groom.chunks`), or None for the whole groom.
        self.span = None

    @classmethod
    def from_points(cls, points, radius, curve_data, *, dtype=float, **options) -> "State":
        """A state from points ``(n, m, 3)`` (copied).

        Parameters
        ----------
        points : (n, m, 3) array_like
            Every strand's points.
        radius : (n, m) array_like
            The radius at every point.
        curve_data : dict of (n, ...) ndarray
            As for :class:`State`.
        dtype : numpy.dtype, default: float
            Of ``xyz`` and ``radius``.
        **options
            ``shape``, ``dense``, ``params``, ``point_data`` (as for :class:`State`).

        Returns
        -------
        State
        """
        points = np.asarray(points, dtype=float)
        roots = points[:, 0].copy()
        xyz = np.ascontiguousarray((points - roots[:, None]).transpose(2, 0, 1), dtype=dtype)
        return cls(roots, xyz, np.asarray(radius, dtype=dtype).copy(), curve_data, **options)

    @property
    def n(self) -> int:
        """The number of strands.

        Returns
        -------
        int
        """
        return self.xyz.shape[1]

    @property
    def m(self) -> int:
        """The number of points of every strand.

        Returns
        -------
        int
        """
        return self.xyz.shape[2]

    @property
    def dtype(self):
        """The floating-point type of the points and radius.

        Returns
        -------
        numpy.dtype
        """
        return self.xyz.dtype

    @property
    def root_uv(self):
        """The roots' texture coordinates, or None when the groom has none.

        Returns
        -------
        (n, 2) ndarray or None
        """
        return self.curve_data.get("root_uv")

    @property
    def directions(self):
        """Unit growth directions: the groom's own, else each strand's first segment.

        Returns
        -------
        (n, 3) float64 ndarray
        """
        direction = self.curve_data.get("direction")
        if direction is None:
            first = self.xyz[:, :, 1].T.astype(float)
            direction = first / np.maximum(np.linalg.norm(first, axis=1, keepdims=True), 1e-300)
        return direction

    def values(self, modifier, key):
        """Parameter ``key`` of ``modifier`` per strand: a float or ``(n,)`` from its map.

        Parameters
        ----------
        modifier : Modifier
            The modifier running.
        key : str
            One of its parameters.

        Returns
        -------
        float or (n,) ndarray
            The number itself, or the map read at the roots' texture coordinates.
        """
        return map_values(modifier.values[key], self.root_uv, self.n, f"{modifier.kind}.{key}")

    def per_strand(self, modifier, key):
        """Parameter ``key`` per strand as ``(n, 1)`` in the working dtype.

        Parameters
        ----------
        modifier : Modifier
            The modifier running.
        key : str
            One of its parameters.

        Returns
        -------
        (n, 1) ndarray
            Of :attr:`dtype` (a read-only broadcast view for a number).
        """
        return per_strand(self.values(modifier, key), self.n, self.dtype)


#: Point attributes the stack carries besides the radius: the strands' own colour and opacity.
CARRIED = ("color", "opacity")


def carried_rows(strands) -> dict:
    """The :data:`CARRIED` point attributes of ``strands``, per point.

    Parameters
    ----------
    strands : Curves
        Their colour and opacity may be point or curve attributes.

    Returns
    -------
    dict of (n_points, w) float64 ndarray
        ``{name: values}`` for the attributes the strands have.
    """
    out = {}
    for name in CARRIED:
        if name in strands.point_data or name in strands.curve_data:
            values = np.asarray(strands.point_attribute_per_point(name, 0.0), dtype=float)
            out[name] = values.reshape(len(values), -1)
    return out


def per_strand(value, n, dtype=float):
    """A float or ``(n,)`` array as ``(n, 1)`` for broadcasting along the strands.

    Parameters
    ----------
    value : float or (n,) array_like
        A parameter's value.
    n : int
        Strands.
    dtype : numpy.dtype, default: float

    Returns
    -------
    (n, 1) ndarray
        A read-only broadcast view.
    """
    return np.broadcast_to(np.asarray(value, dtype=dtype), (n,))[:, None]


def edge_lengths(edges):
    """Lengths ``(c, m - 1)`` of planar edge vectors ``(3, c, m - 1)``.

    Parameters
    ----------
    edges : (3, c, m - 1) ndarray
        ``xyz[..., 1:] - xyz[..., :-1]``.

    Returns
    -------
    (c, m - 1) ndarray
    """
    return np.sqrt(dot(edges, edges))


def arc_lengths(xyz, lengths=None):
    """Cumulative arc length ``(c, m)`` of planar polylines ``(3, c, m)``, 0 at the root.

    Parameters
    ----------
    xyz : (3, c, m) ndarray
        The polylines, planar.
    lengths : (c, m - 1) ndarray, optional
        Their edges' lengths, when known (:func:`edge_lengths`).

    Returns
    -------
    (c, m) ndarray
        Of ``xyz``'s dtype.
    """
    if lengths is None:
        lengths = edge_lengths(xyz[..., 1:] - xyz[..., :-1])
    out = np.empty(xyz.shape[1:], xyz.dtype)
    out[:, 0] = 0.0
    np.cumsum(lengths, axis=1, out=out[:, 1:])
    return out


def dot(a, b):
    """Dot products of planar vectors, the coordinates first.

    Parameters
    ----------
    a, b : (3, c, m) ndarray
        The vectors.

    Returns
    -------
    (c, m) ndarray
    """
    return dot3(a, b)


def normalize(vectors):
    """Planar vectors (coordinates first) scaled to unit length in place (zero ones stay zero).

    Parameters
    ----------
    vectors : (3, c, m) ndarray
        Changed in place.

    Returns
    -------
    (3, c, m) ndarray
        ``vectors``.
    """
    inverse = dot(vectors, vectors)
    np.sqrt(inverse, out=inverse)
    np.maximum(inverse, np.finfo(vectors.dtype).tiny, out=inverse)
    np.divide(1.0, inverse, out=inverse)
    vectors *= inverse
    return vectors


def tangents(xyz, edges=None):
    """Unit tangents ``(3, c, m)`` of planar polylines by central differences.

    One-sided at the ends.

    The same rule as :func:`hairvtk.groom.tubes.centerline_tangents`.

    Parameters
    ----------
    xyz : (3, c, m) ndarray
        The polylines, planar.
    edges : (3, c, m - 1) ndarray, optional
        ``xyz[..., 1:] - xyz[..., :-1]``, when known.

    Returns
    -------
    (3, c, m) ndarray
    """
    out = np.empty_like(xyz)
    if edges is None:
        np.subtract(xyz[..., 2:], xyz[..., :-2], out=out[..., 1:-1])
        np.subtract(xyz[..., 1], xyz[..., 0], out=out[..., 0])
        np.subtract(xyz[..., -1], xyz[..., -2], out=out[..., -1])
    else:
        np.add(edges[..., 1:], edges[..., :-1], out=out[..., 1:-1])
        out[..., 0], out[..., -1] = edges[..., 0], edges[..., -1]
    return normalize(out)


def resample(xyz, m, *, stop=None, extra=None, lengths=None, out=None):
    """Planar polylines resampled at ``m`` points of even arc length, vectorized over all of them.

    Parameters
    ----------
    xyz : (d, c, k) ndarray
        The points (``d = 3``), or the points and more values (``d > 3``:
        resampled alike; the lengths are those of the first three).
    m : int
    stop : (c,) ndarray, optional
        Fraction of each polyline's length to keep (default 1: all of it).
    extra : (c, k) or (e, c, k) ndarray, optional
        Values along the polylines (radius; colour) resampled the same way.
    lengths : (c, k) ndarray, optional
        The polylines' :func:`arc_lengths`, when known.
    out : (d, c, m) ndarray, optional
        Where to write the points (it may be ``xyz`` itself when ``k == m``).

    Returns
    -------
    xyz : (d, c, m) ndarray
    extra : (c, m) or (e, c, m) ndarray or None

    Examples
    --------
    >>> import numpy as np
    >>> line = np.array([[[0, 0, 0], [1, 0, 0], [3, 0, 0.0]]]).transpose(2, 0, 1)  # planar
    >>> resample(line, 4)[0][0].tolist()
    [[0.0, 1.0, 2.0, 3.0]]
    """
    _, c, k = xyz.shape
    cumulative = arc_lengths(xyz[:3]) if lengths is None else lengths
    step = cumulative[:, -1] / (m - 1)
    if stop is not None:
        step = step * np.asarray(stop, dtype=xyz.dtype)
    step = np.maximum(step, np.finfo(xyz.dtype).tiny)[:, None]
    # target j (at j * step) lies on edge i when first[i] <= j < first[i + 1], first[i] the first
    # target at or after point i: each edge repeated for its targets (no search), the targets
    # past the last point on the last edge
    first = np.ceil(cumulative / step)
    np.minimum(first, m, out=first)
    first = first.astype(np.intp)
    counts = np.zeros((c, k), np.intp)
    np.subtract(first[:, 1:], first[:, :-1], out=counts[:, :-1])
    counts[:, -2] += m - first[:, -1]
    index = np.repeat(np.arange(c * k), counts.ravel()).reshape(c, m)  # into the flat (c * k) rows
    after = index + 1
    low = cumulative.take(index)
    span = cumulative.take(after)
    span -= low
    np.maximum(span, np.finfo(xyz.dtype).tiny, out=span)
    t = np.arange(m, dtype=xyz.dtype) * step
    t -= low
    t /= span
    np.clip(t, 0.0, 1.0, out=t)

    def _lerp(values, out=None):
        flat = values.reshape(*values.shape[:-2], c * k)
        a = flat.take(index, axis=-1)
        b = flat.take(after, axis=-1)
        b -= a
        b *= t
        return np.add(b, a, out=b if out is None else out)

    if extra is None:
        return _lerp(xyz, out), None
    if np.all(extra == extra[..., :1]):  # constant along every polyline: it stays so, exactly
        return _lerp(xyz, out), np.repeat(extra[..., :1], m, axis=-1)
    return _lerp(xyz, out), _lerp(extra)


def keep_length(new, old):
    """Planar ``new`` polylines ``(3, c, m)`` with every edge scaled back to its length in ``old``.

    Both relative to the same root (``[..., 0]`` is 0). The edges keep their
    new directions, so the shape is the new one and the length the old one.

    Parameters
    ----------
    new : (3, c, m) ndarray
        The changed polylines.
    old : (3, c, m) ndarray
        The polylines before, whose edges' lengths are kept.

    Returns
    -------
    (3, c, m) ndarray
    """
    old_length = edge_lengths(old[..., 1:] - old[..., :-1])
    edges = new[..., 1:] - new[..., :-1]
    length = np.sqrt(dot(edges, edges))
    np.maximum(length, np.finfo(new.dtype).tiny, out=length)
    np.divide(old_length, length, out=length)
    edges *= length
    out = np.empty_like(new)
    out[..., 0] = new[..., 0]
    np.cumsum(edges, axis=-1, out=out[..., 1:])
    out[..., 1:] += new[..., :1]
    return out


def smoothstep(x):
    """``3x^2 - 2x^3`` on ``[0, 1]``, 0 below and 1 above.

    Parameters
    ----------
    x : ndarray

    Returns
    -------
    ndarray
    """
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)
