"""Strand geometry as arrays: ring centres (the paper's Figure 9), control nets
(Figure 10) and their evaluation as twisted NURBS cylinders.

Random draws are uniform numbers ``U`` in ``[0, 1)`` of shape
``(n_strands, parts, 3)``, one per part and component, consumed the same way
by both twist rules, so ``twist="frame"`` on the plane reproduces
``twist="paper"`` exactly for the same seed. The paper's ``random(x)`` is read as

* ``random(rest_angle_range) = (U - 1/2) * rest_angle_range``, in
  ``[-x/2, x/2]``: a twist offset is symmetric, so strands wander around
  their root instead of drifting to one side;
* ``random(length_range) = U * length_range``, in ``[0, x]``: a growth step
  is never negative, so hair "will always grow upward" (section 4).
"""

from __future__ import annotations

import functools

import numpy as np

from .memory import STRAND_BLOCK
from ..nurbs import GridEvaluator, circle, clamped_uniform_knots
from ..nurbs.sweep import SweepEvaluator
from ..nurbs.curve import CIRCLE_KNOTS, CIRCLE_UNIT_POINTS, CIRCLE_WEIGHTS

#: Components of the base normal smaller than this twist instead of growing (Figure 9).
PAPER_EPSILON = 1e-4



def tangent_frames(normals: np.ndarray):
    """Two unit tangents ``(t1, t2)`` per unit normal, with ``(t1, n, t2)`` right-handed.

    ``t1`` is the x axis projected onto the tangent plane (the z axis where
    the normal is within 45 degrees of x), so neighbouring roots share a
    combing direction and the plane's frame is exactly ``(x, y, z)``.
    """
    axis = np.where(np.abs(normals[:, :1]) < np.sqrt(0.5), [[1.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]])
    t1 = axis - np.sum(axis * normals, axis=1, keepdims=True) * normals
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(t1, normals)
    return t1, t2


def ring_centers(roots, normals, draws, *, length_range, rest_angle_range, twist="frame"):
    """Centres of the ``parts + 1`` rings of every strand.

    Parameters
    ----------
    roots : (n, 3) ndarray
        Root points on the base.
    normals : (n, 3) ndarray
        Unit base normals at the roots (the growth directions).
    draws : (n, parts, 3) ndarray
        Uniform numbers in ``[0, 1)``.
    length_range, rest_angle_range : float
        The paper's length range and rest angle range.
    twist : {"frame", "paper"}, default: "frame"
        ``"paper"`` applies Figure 9 to the world x, y, z components:
        components of the normal with ``|n| < 1e-4`` wander around the root
        by ``random(rest_angle_range)``, the others grow by
        ``n * random(length_range)`` from the previous centre. ``"frame"``
        applies the same rule in the root's frame ``(t1, n, t2)``: the
        tangent components wander, the normal component grows.

    Returns
    -------
    (n, parts + 1, 3) ndarray
        With ``[:, 0] == roots``.

    Examples
    --------
    >>> import numpy as np
    >>> roots = np.zeros((1, 3)); up = np.array([[0.0, 1.0, 0.0]])
    >>> draws = np.full((1, 2, 3), 0.5)
    >>> ring_centers(roots, up, draws, length_range=2.0, rest_angle_range=1.0)[0]
    array([[0., 0., 0.],
           [0., 1., 0.],
           [0., 2., 0.]])
    """
    return roots[:, None, :] + ring_offsets(normals, draws, length_range=length_range,
                                            rest_angle_range=rest_angle_range, twist=twist)


def ring_offsets(normals, draws, *, length_range, rest_angle_range, twist="frame"):
    """Ring centres relative to the root, ``(n, parts + 1, 3)``; see :func:`ring_centers`.

    Depends on the draws and the normals only, so strands sharing both (a
    combed cluster on the plane) share their offsets bit for bit.
    """
    n, parts, _ = draws.shape
    offsets = np.empty((n, parts + 1, 3))
    for start in range(0, n, STRAND_BLOCK):  # blocks: the temporaries stay in cache
        block = slice(start, start + STRAND_BLOCK)
        offsets[block] = _ring_offsets(normals[block], draws[block], length_range,
                                       rest_angle_range, twist)
    return offsets


def _ring_offsets(normals, draws, length_range, rest_angle_range, twist):
    twists = (draws - 0.5) * rest_angle_range
    steps = draws * length_range
    n, parts, _ = draws.shape
    offsets = np.zeros((n, parts + 1, 3))
    if twist == "paper":
        grows = np.abs(normals) >= PAPER_EPSILON  # (n, 3)
        grown = np.cumsum(normals[:, None, :] * steps, axis=1)
        offsets[:, 1:] = np.where(grows[:, None, :], grown, twists)
    else:  # (twist_1, height, twist_2) in the root's frame (t1, n, t2), one small product each
        t1, t2 = tangent_frames(normals)
        local = np.empty((n, parts, 3))
        local[..., 0], local[..., 2] = twists[..., 0], twists[..., 2]
        np.cumsum(steps[..., 1], axis=1, out=local[..., 1])
        np.matmul(local, np.stack([t1, normals, t2], axis=1), out=offsets[:, 1:])
    return offsets


def centerline_tangents(centers: np.ndarray) -> np.ndarray:
    """Unit tangents ``(n, k, 3)`` of the control polygon at every ring centre (central differences)."""
    planar = np.ascontiguousarray(centers.transpose(1, 2, 0))  # (k, 3, n)
    return _planar_tangents(planar).transpose(2, 0, 1)


def _planar_tangents(planar: np.ndarray) -> np.ndarray:
    """:func:`centerline_tangents` for planar centres ``(k, 3, n)``."""
    tangents = np.empty_like(planar)
    tangents[1:-1] = planar[2:] - planar[:-2]
    tangents[0] = planar[1] - planar[0]
    tangents[-1] = planar[-1] - planar[-2]
    length = np.sqrt(np.einsum("kcn,kcn->kn", tangents, tangents))[:, None, :]
    return np.divide(tangents, length, out=np.zeros_like(tangents), where=length > 0)


def _dot(a, b):
    """Row-wise dot product of planar vectors ``(3, n)``: contiguous adds, no short reduction."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    """Cross product of planar vectors ``(3, n)``."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _reflect(x, normal, norm2):
    """Reflect planar ``x`` in the plane through 0 normal to ``normal`` (``|normal|^2 = norm2``)."""
    safe = norm2 > 1e-30
    factor = np.where(safe, 2.0 / np.where(safe, norm2, 1.0), 0.0) * _dot(normal, x)
    return x - factor * normal


def _planar_rmf(centers, tangents, first):
    """Double-reflection frames on planar arrays: centres and tangents ``(k, 3, n)``, first ``(3, n)``."""
    frames = np.empty_like(centers)
    r = first - _dot(first, tangents[0]) * tangents[0]
    frames[0] = r / np.sqrt(_dot(r, r))
    for i in range(centers.shape[0] - 1):  # over the (few) rings, all strands at once
        v1 = centers[i + 1] - centers[i]
        c1 = _dot(v1, v1)
        r_l = _reflect(frames[i], v1, c1)
        t_l = _reflect(tangents[i], v1, c1)
        v2 = tangents[i + 1] - t_l
        r_next = _reflect(r_l, v2, _dot(v2, v2))
        r_next -= _dot(r_next, tangents[i + 1]) * tangents[i + 1]  # keep it exact
        frames[i + 1] = r_next / np.sqrt(_dot(r_next, r_next))
    return frames


def rotation_minimizing_frames(centers, tangents, first):
    """Reference vectors along each centreline by the double reflection method.

    W. Wang, B. Juttler, D. Zheng and Y. Liu, "Computation of rotation
    minimizing frames", ACM TOG 27(1), 2008, Algorithm 1. Vectorized over
    strands (on planar x, y, z rows); the loop runs over the (few) rings.

    Parameters
    ----------
    centers, tangents : (n, k, 3) ndarray
    first : (n, 3) ndarray
        Initial reference vectors, projected perpendicular to ``tangents[:, 0]``.

    Returns
    -------
    (n, k, 3) ndarray
        Unit reference vectors ``r_i`` perpendicular to ``tangents[:, i]``.

    Examples
    --------
    >>> import numpy as np
    >>> centers = np.array([[[0, 0, 0], [0, 0, 1], [0, 0, 2.0]]])
    >>> tangents = centerline_tangents(centers)
    >>> rotation_minimizing_frames(centers, tangents, np.array([[1.0, 0, 0]]))[0]
    array([[1., 0., 0.],
           [1., 0., 0.],
           [1., 0., 0.]])
    """
    planar = lambda a: np.ascontiguousarray(a.transpose(1, 2, 0))  # noqa: E731
    frames = _planar_rmf(planar(centers), planar(tangents), np.ascontiguousarray(first.T))
    return frames.transpose(2, 0, 1)


def ring_frames(centers, radius, *, rings="aligned", taper=0.0, first_reference=None,
                dtype=np.float32):
    """Each ring's frame ``[f, s, c]``: the circle ``c + X_j f + Y_j s`` at every ring centre.

    Parameters are those of :func:`control_nets`. Returns planar rows
    ``(k, 9, n)``: ``f`` (x, y, z), ``s`` (x, y, z), ``c`` (x, y, z) for each
    ring and strand, scaled by the ring's radius; the layout
    :class:`hairvtk.nurbs.sweep.SweepEvaluator` evaluates.
    """
    n, k, _ = centers.shape
    scale = radius * (1.0 - taper * np.linspace(0.0, 1.0, k))  # (k,)
    frames = np.empty((k, 9, n), dtype=dtype)
    frames[:, 6:9] = centers.transpose(1, 2, 0)
    if rings == "translate":
        frames[:, 0:6] = 0.0
        frames[:, 0] = scale[:, None]  # f = x
        frames[:, 5] = scale[:, None]  # s = z
        return frames
    for start in range(0, n, STRAND_BLOCK):  # blocks: the per-ring rows stay in cache
        block = slice(start, start + STRAND_BLOCK)
        reference = None if first_reference is None else np.asarray(first_reference)[block]
        _aligned_frames(centers[block], scale, reference, frames[:, 0:6, block])
    return frames


def _aligned_frames(centers, scale, first_reference, out):
    """Rotation-minimizing ``[f, s]`` rows ``(k, 6, n)`` of :func:`ring_frames`, into ``out``."""
    n, k, _ = centers.shape
    planar = np.ascontiguousarray(centers.transpose(1, 2, 0))  # (k, 3, n)
    tangents = _planar_tangents(planar)
    if first_reference is None:
        along_x = np.abs(tangents[0, 0]) > np.sqrt(0.5)
        first_reference = np.zeros((3, n))
        first_reference[0] = ~along_x
        first_reference[2] = along_x
    else:
        first_reference = np.ascontiguousarray(np.asarray(first_reference, dtype=float).T)
    first = _planar_rmf(planar, tangents, first_reference)
    np.multiply(first, scale[:, None, None], out=out[:, 0:3], casting="same_kind")
    for i in range(k):  # s = f x t, ring by ring on planar rows
        out[i, 3:6] = _cross(first[i], tangents[i]) * scale[i]


def control_nets(centers, radius, *, rings="aligned", taper=0.0, first_reference=None,
                 dtype=np.float32):
    """The paper's Figure 10: a 9-point circle at every ring centre.

    Parameters
    ----------
    centers : (n, k, 3) ndarray
        Ring centres.
    radius : float
        Strand thickness (circle radius) at the root.
    rings : {"aligned", "translate"}, default: "aligned"
        ``"translate"`` moves the original circle (in the x-z plane) to each
        centre, as the paper does. ``"aligned"`` turns each ring
        perpendicular to the centreline with rotation-minimizing frames.
    taper : float, default: 0.0
        Fraction by which the radius shrinks linearly to the tip, in ``[0, 1)``.
    first_reference : (n, 3) ndarray, optional
        Start of the rotation-minimizing frames (default: the x axis, or the
        z axis where the first tangent is within 45 degrees of x).
    dtype : numpy dtype, default: float32
        Dtype of the nets (float32 is what the mesh is evaluated in).

    Returns
    -------
    (k, n, 9, 3) ndarray
        Control points ordered ring-major, the layout
        :class:`hairvtk.nurbs.GridEvaluator` reads without a copy; use
        ``.transpose(1, 0, 2, 3)`` for ``(n, k, 9, 3)``.
    """
    frames = ring_frames(centers, radius, rings=rings, taper=taper,
                         first_reference=first_reference, dtype=dtype)
    # One batched GEMM with CIRCLE_MAP (9, 27) turns the planar rows into the nets.
    nets = np.matmul(frames.transpose(0, 2, 1), CIRCLE_MAP.astype(dtype))  # (k, n, 27)
    return nets.reshape(frames.shape[0], centers.shape[0], 9, 3)


#: Maps ``[f, s, c]`` to the 9 circle control points ``c + X_j f + Y_j s`` (x, y, z interleaved).
CIRCLE_MAP = np.concatenate([
    np.kron(CIRCLE_UNIT_POINTS[:, 0][None, :], np.eye(3)),
    np.kron(CIRCLE_UNIT_POINTS[:, 1][None, :], np.eye(3)),
    np.kron(np.ones((1, 9)), np.eye(3)),
])


class StrandEvaluator:
    """Basis matrices for strands of ``parts`` parts on a ``samples`` grid, built once."""

    def __init__(self, parts: int, samples_along: int = 20, samples_around: int = 20):
        self.parts = parts
        self.degree_u = min(2, parts)
        self.knots_u = clamped_uniform_knots(parts + 1, self.degree_u)
        self.u = np.linspace(0.0, 1.0, samples_along)
        self.v = np.linspace(0.0, 1.0, samples_around)
        self.grid = GridEvaluator(self.knots_u, CIRCLE_KNOTS, self.degree_u, 2, self.u, self.v,
                                  n_u=parts + 1, n_v=9)
        self.sweep = SweepEvaluator(circle(), self.knots_u, self.degree_u, parts + 1, self.u,
                                    self.v)
        self.weights = np.tile(CIRCLE_WEIGHTS, (parts + 1, 1))

    def surfaces(self, nets_by_ring, *, dtype=np.float32, normals=True):
        """Points (and unit normals) ``(n, samples_along, samples_around, 3)``."""
        n = nets_by_ring.shape[1]
        shape = (n, self.u.size, self.v.size, 3)
        points = np.empty(shape, dtype=dtype)
        normals_out = np.empty(shape, dtype=dtype) if normals else None
        self.grid.evaluate(nets_by_ring.transpose(1, 0, 2, 3), self.weights, out=points,
                           normals_out=normals_out)
        return points, normals_out

    def centerlines(self, centers):
        """The spine ``sum N_i(u) c_i`` sampled at the grid's u, ``(n, samples_along, 3)``."""
        return np.matmul(self.grid.basis_u, centers)  # (samples_along, k) @ (n, k, 3)


@functools.lru_cache(maxsize=16)
def strand_evaluator(parts: int, samples_along: int = 20, samples_around: int = 20) -> StrandEvaluator:
    """The :class:`StrandEvaluator` of a grid, built once and shared (it is never modified)."""
    return StrandEvaluator(parts, samples_along, samples_around)
