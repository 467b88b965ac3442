"""The groom's own points following the solver's chains by arc length (numpy, no VTK).

The solver steps chains (:func:`chains`): every guide's centreline, the curve
the groom draws, walked at even arc length with at most :data:`CHAIN_POINTS`
points. Even, because a bend's stiffness goes as ``1 / l^4`` (one short edge
among long ones would stiffen a whole strand), and a groom's own points are
often far from even: the paper's ring centres zig-zag, with edges up to 22
times apart within a strand, and a file's strands have 100 to 200 points. The
groom's own points are never moved to the chains; they follow them, as
children follow guides.

Every point ``p_j`` of a guide has its arc length ``s_j`` along its centreline
(a control point at its Greville abscissa), so its place ``c(s_j)`` on the
chain, and its offset ``o_j = p_j - c(s_j)`` from it at rest. On every frame

    p'_j = p_j + (c'(s_j) - c(s_j)) + (R_j - I) o_j,

``R_j`` the rotation of the chain around ``s_j`` from the rest (its two nearest
edges', blended; an edge's rotation is the one before it followed by the
change of the bend between them, carried from the clamped root: see
:meth:`Follower._turns`). A chain at rest gives the groom back bit for bit:
``c' - c`` and ``R - I`` are exactly zero there. The segments are then put
back at their rest lengths by the solver's own fast projection (a strand folded
too far for its Newton steps gets every segment laid at its length from the
root), so the groom keeps its lengths as the chains keep theirs, and a point
strays from its chain by about its offset at rest.
Element-wise numpy only: no BLAS, and a strand's points depend on its own chain only.
"""

from __future__ import annotations

import numpy as np

from .. import tubes
from ..curves import Curves
from .solver import dot

#: Below this ``1 + cos`` an edge is taken as turned right round from where it was carried.
FOLDED = 1e-9
#: Most points of a chain: a file's strands of 100 or 200 points follow chains of this many
#: (the solver's work goes with the chains' points, and its substeps with their edges' length).
CHAIN_POINTS = 32
#: Samples of the centreline from one of a guide's points to the next, where the chains are
#: walked along it.
DENSE = 8
#: Strands at a time there.
BLOCK = 4096


def chain_counts(counts) -> np.ndarray:
    """Points of each guide's chain: as many as the guide has, at most :data:`CHAIN_POINTS`.

    Parameters
    ----------
    counts : (n,) array_like of int
        The guides' point counts.

    Returns
    -------
    (n,) int ndarray
    """
    return np.minimum(np.asarray(counts, dtype=np.int64), CHAIN_POINTS)


def chains(curves: Curves, *, through_points: bool):
    """The solver's chains: every strand's centreline at even arc length, and where its points sit.

    The centreline is the one the groom draws (:mod:`hairvtk.groom.tubes`: the
    degree-2 B-spline of the points, or through them), sampled :data:`DENSE`
    times from one point to the next and walked at even arc length, ends kept, with
    :func:`chain_counts` points. A point of ``curves`` sits at the arc length of
    its parameter on its centreline: a control point at its Greville abscissa,
    a point the centreline passes through at its own.

    Parameters
    ----------
    curves : Curves
        The guides (a ``radius`` point attribute, if any, is sampled alike).
    through_points : bool
        As the groom's: the centreline passes through the points, or takes them as
        control points.

    Returns
    -------
    chains : Curves
        The chains at rest (point data ``radius``).
    arcs : (n_points,) float ndarray
        Every point's arc length along its centreline (0 at the root), laid out as ``curves``.
    """
    from ..modifiers.state import arc_lengths, resample

    counts = chain_counts(curves.counts)
    starts = np.zeros(len(counts) + 1, np.int64)
    np.cumsum(counts, out=starts[1:])
    points, radius = np.empty((int(starts[-1]), 3)), np.empty(int(starts[-1]))
    arcs = np.empty(curves.n_points)
    control = tubes.control_points(curves, through_points=through_points)
    values = np.asarray(curves.point_attribute_per_point("radius", 1.0), dtype=float)
    for k, strands in tubes.count_groups(curves.counts):  # over the (few) point counts
        rows = np.arange(curves.n_curves)[strands]
        knots, degree = tubes.centerline_knots(k), tubes.centerline_degree(k)
        at = (tubes.interpolation_parameters(k) if through_points
              else np.convolve(knots[1:-1], np.ones(degree) / degree, mode="valid"))
        n_dense = DENSE * (k - 1) + 1
        u = np.linspace(0.0, 1.0, n_dense)
        c = int(counts[rows[0]])
        for block in range(0, len(rows), BLOCK):  # bounded memory
            part = rows[block:block + BLOCK]
            index = curves.offsets[part][:, None] + np.arange(k)
            group = Curves.from_counts(control[index].reshape(-1, 3), np.full(len(part), k))
            dense = tubes.sample_centerlines(group, group.points, u)  # (b, n_dense, 3)
            along = tubes.sample_centerlines(group, values[index].reshape(-1), u)  # (b, n_dense)
            planar = np.ascontiguousarray(dense.transpose(2, 0, 1))
            lengths = arc_lengths(planar)  # (b, n_dense)
            xyz, r = resample(planar, c, extra=along, lengths=lengths)
            into = starts[part][:, None] + np.arange(c)
            points[into] = xyz.transpose(1, 2, 0)
            radius[into] = r
            place = at * (n_dense - 1)
            low = np.minimum(np.floor(place).astype(np.intp), n_dense - 2)
            arcs[index] = lengths[:, low] + (place - low) * (lengths[:, low + 1] - lengths[:, low])
    return Curves.from_counts(points, counts, point_data={"radius": radius}), arcs


def _cross(a, b):
    """Cross products of planar vectors ``(3, ...)``."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _unit(v):
    return v / np.maximum(np.sqrt(dot(v, v)), 1e-300)


def _perpendicular(d):
    """A unit vector across each unit ``d`` ``(3, n)`` (along the axis ``d`` is least along)."""
    axis = np.zeros_like(d)
    axis[np.argmin(np.abs(d), axis=0), np.arange(d.shape[1])] = 1.0
    return _unit(_cross(d, axis))


class Follower:
    """How a guide's own points follow its chain: computed once, applied on every frame.

    Parameters
    ----------
    guides : Curves
        The groom's own strands that are simulated, at rest.
    chains : Curves
        The solver's chains at rest, one a guide, of any counts (:func:`chains`).
    arcs : (n_points,) array_like
        Every guide point's arc length along its chain's centreline (:func:`chains`).
    """

    def __init__(self, guides: Curves, chains: Curves, arcs):
        counts, offsets = guides.counts, guides.offsets
        links, starts = chains.counts, chains.offsets
        n, m, k = len(counts), int(counts.max(initial=2)), int(links.max(initial=2))
        # padded planar layouts (3, m, n) and (3, k, n): short strands repeat their tip
        index = offsets[:-1][None, :] + np.minimum(np.arange(m)[:, None], counts[None, :] - 1)
        self._chain_index = starts[:-1][None, :] + np.minimum(np.arange(k)[:, None],
                                                              links[None, :] - 1)
        self._rows = (np.repeat(np.arange(n), counts)
                      + n * (np.arange(int(counts.sum())) - np.repeat(offsets[:-1], counts)))
        points = np.asarray(guides.points, dtype=float)
        self.rest = np.ascontiguousarray(points[index].transpose(2, 0, 1))  # (3, m, n)
        # every point's arc length in the chain's (even) edges: its place on the chain
        chain_rest = np.asarray(chains.points, dtype=float)
        x = chain_rest[self._chain_index].transpose(2, 0, 1)
        edges = x[:, 1:] - x[:, :-1]
        length = np.sqrt(dot(edges, edges)).sum(axis=0)
        step = np.maximum(length / np.maximum(links - 1, 1), np.finfo(float).tiny)
        u = np.asarray(arcs, dtype=float)[index] / step
        last = np.maximum(links - 2, 0)
        self._edge = np.clip(np.floor(u), 0, last).astype(np.intp)  # (m, n)
        self._t = np.clip(u - self._edge, 0.0, 1.0)
        # the rotation at a point: its two nearest edges', blended (each one holds at the
        # middle of its edge), so that neighbouring points turn alike
        middle = u - 0.5
        self._before = np.clip(np.floor(middle), 0, last).astype(np.intp)
        self._after = np.minimum(self._before + 1, last)
        self._blend = np.clip(middle - self._before, 0.0, 1.0)
        self._strand = np.broadcast_to(np.arange(n), (m, n))
        self._place_rest, self._rest_edges = self._places(chain_rest)
        self._offset = self.rest - self._place_rest
        from .solver import Chains

        self._lengths = Chains(self.rest.transpose(2, 1, 0), 0.0, counts=counts)

    def _places(self, chain_points):
        """Where every guide point sits on the chains ``(3, m, n)``.

        And the chains' unit edges ``(3, k - 1, n)``.
        """
        x = np.asarray(chain_points, dtype=float)
        low = x[self._chain_index].transpose(2, 0, 1)  # (3, k, n)
        edges = low[:, 1:] - low[:, :-1]
        at = edges[:, self._edge, self._strand]
        at *= self._t
        at += low[:, self._edge, self._strand]
        edges /= np.maximum(np.sqrt(dot(edges, edges)), 1e-300)
        return at, edges

    def _turns(self, edges):
        """Every chain edge's rotation from the rest, less the identity, ``(3, 3, k - 1, n)``.

        Carried from the root (whose direction is held): an edge's rotation is the
        one before it, followed by the least rotation from the edge's rest direction so
        carried to its direction now. That last turn is the change of the bend there,
        never the bend itself nor the edge's whole swing, so it stays far from the half
        turn where a least rotation loses its axis. Exactly zero on a chain at rest.
        """
        a, n = self._rest_edges, edges.shape[2]
        turns = np.empty((3, 3) + edges.shape[1:])
        r = np.zeros((3, 3, n))
        r[0, 0] = r[1, 1] = r[2, 2] = 1.0
        for j in range(edges.shape[1]):  # along the chains, all at once
            p = (r * a[None, :, j]).sum(axis=1)  # the rest direction, carried
            b = edges[:, j]
            v = _cross(p, b)
            c = dot(p, b)
            vv = dot(v, v)
            scale = 1.0 / np.maximum(1.0 + c, FOLDED)
            # I + [v]x + [v]x^2 / (1 + c): exactly I for v = 0
            turn = v[:, None] * v[None, :] * scale
            for i in range(3):
                turn[i, i] -= vv * scale
            turn[0, 1] -= v[2]
            turn[0, 2] += v[1]
            turn[1, 0] += v[2]
            turn[1, 2] -= v[0]
            turn[2, 0] -= v[1]
            turn[2, 1] += v[0]
            folded = 1.0 + c <= FOLDED  # turned right round: half a turn about an axis across
            if folded.any():
                size = np.sqrt(vv)
                axis = np.where(size > 1e-12, v / np.maximum(size, 1e-300), _perpendicular(p))
                half = 2.0 * axis[:, None] * axis[None, :]
                for i in range(3):
                    half[i, i] -= 2.0
                turn = np.where(folded, half, turn)
            # r <- (I + turn) r, and its own less the identity kept
            r = r + (turn[:, :, None] * r[None, :, :]).sum(axis=1)
            turns[:, :, j] = r
            for i in range(3):
                turns[i, i, j] -= 1.0
        return turns

    def _turned(self, turns, which):
        """The offsets turned by the edges ``which`` ``(m, n)``, less the offsets themselves."""
        t = turns[:, :, which, self._strand]  # (3, 3, m, n)
        return (t * self._offset[None]).sum(axis=1)

    def points(self, chain_points) -> np.ndarray:
        """The guides' own points ``(n_points, 3)`` float64 with the chains at ``chain_points``.

        Parameters
        ----------
        chain_points : (n_chain_points, 3) array_like
            The chains' points (a frame of the simulation), laid out as ``chains``.

        Returns
        -------
        (n_points, 3) float64 ndarray
            The guides' points, exactly the rest's where the chains are at rest.
        """
        place, edges = self._places(chain_points)
        place -= self._place_rest
        turns = self._turns(edges)
        before, after = self._turned(turns, self._before), self._turned(turns, self._after)
        after -= before
        after *= self._blend
        after += before
        place += after
        out = self.rest + place
        off = self._lengths.inextensible(out)
        if off.any():  # folded too far for Newton: each segment laid at its length, root to tip
            x, lengths = out[:, :, off], self._lengths.rest_length[:, off]
            for j in range(x.shape[1] - 1):  # along those strands
                d = x[:, j + 1] - x[:, j]
                d *= lengths[j] / np.maximum(np.sqrt(dot(d, d)), 1e-300)
                x[:, j + 1] = x[:, j] + d
            out[:, :, off] = x
        return out.reshape(3, -1)[:, self._rows].T.copy()
