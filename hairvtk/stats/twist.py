"""Twist statistics: offset angles, twist per part, winding, curvature, torsion, coherence.

The twist of a strand (the paper's Figure 9) is the wandering of its ring
centres around the root, across the growth direction. Every function here
takes the ring centres and the unit growth directions as arrays; passing a
:class:`hairvtk.Groom` as the first argument reads both from it. Offsets
are measured in each root's frame ``(t1, t2)`` of
:func:`hairvtk.groom.growth.tangent_frames`, the frame the strands were grown in.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_array
from ..nurbs.exact import dot3, matmul

#: Lateral offsets shorter than this fraction of the coordinates' scale count as zero.
RELATIVE_TOLERANCE = 1e-9


def _centers_and_directions(ring_centers, directions):
    if directions is None:
        if not hasattr(ring_centers, "ring_centers"):
            raise TypeError("directions are required unless a Groom is passed")
        ring_centers, directions = ring_centers.ring_centers, ring_centers.directions
    centers = check_array(ring_centers, "ring_centers", ndim=3)
    if centers.shape[1] < 2 or centers.shape[2] != 3:
        raise ValueError(f"ring_centers must have shape (n, parts + 1 >= 2, 3), "
                         f"got {centers.shape}")
    directions = check_array(directions, "directions", shape=(len(centers), 3))
    return centers, directions


def _tolerance(centers):
    return RELATIVE_TOLERANCE * max(1.0, float(np.abs(centers).max(initial=0.0)))


def lateral_offsets(ring_centers, directions=None) -> np.ndarray:
    """Offsets of ring centres ``1..parts`` from the root, across the growth direction.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
        Ring centres, ``[:, 0]`` the roots.
    directions : (n, 3) ndarray
        Unit growth directions (base normals); read from the groom if omitted.

    Returns
    -------
    (n, parts, 2) ndarray
        Components along ``t1`` and ``t2`` of
        :func:`hairvtk.groom.growth.tangent_frames`.

    Examples
    --------
    >>> import numpy as np
    >>> centers = np.array([[[0, 0, 0], [1, 5, 2], [-3, 9, 0]]], float)
    >>> lateral_offsets(centers, np.array([[0.0, 1.0, 0.0]]))[0]  # t1 = x, t2 = z on the plane
    array([[ 1.,  2.],
           [-3.,  0.]])
    """
    from ..groom.growth import tangent_frames

    centers, directions = _centers_and_directions(ring_centers, directions)
    t1, t2 = tangent_frames(directions)
    offsets = centers[:, 1:] - centers[:, :1]
    planar = np.moveaxis(offsets, -1, 0)  # (3, n, p): summed x, y, z in a fixed order
    return np.stack([dot3(planar, t1.T[:, :, None]), dot3(planar, t2.T[:, :, None])], axis=-1)


def offset_angles(ring_centers, directions=None) -> np.ndarray:
    """Angle of each ring centre's offset around the growth axis, from ``t1`` towards ``t2``.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
    directions : (n, 3) ndarray, optional

    Returns
    -------
    (n, parts) ndarray
        Radians in ``[-pi, pi]``; 0 where the offset is zero (a centre on the axis).

    Examples
    --------
    >>> import numpy as np
    >>> centers = np.array([[[0, 0, 0], [1, 1, 0], [0, 2, 1], [0, 3, 0]]], float)
    >>> np.degrees(offset_angles(centers, np.array([[0.0, 1.0, 0.0]])))
    array([[ 0., 90.,  0.]])
    """
    centers, directions = _centers_and_directions(ring_centers, directions)
    offsets = lateral_offsets(centers, directions)
    length = np.hypot(offsets[..., 0], offsets[..., 1])
    return np.where(length > _tolerance(centers), np.arctan2(offsets[..., 1], offsets[..., 0]), 0.0)


def twist_per_part(ring_centers, directions=None) -> np.ndarray:
    """Angle turned from each ring centre to the next, wrapped to ``[-pi, pi)``.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
    directions : (n, 3) ndarray, optional

    Returns
    -------
    (n, parts - 1) ndarray
        Radians; 0 where either centre lies on the axis (no angle).

    Examples
    --------
    >>> import numpy as np
    >>> angles = np.radians([0, 80, 170, 260])  # a quarter-ish turn per part
    >>> centers = np.zeros((1, 5, 3))
    >>> centers[0, 1:, 0], centers[0, 1:, 2] = np.cos(angles), np.sin(angles)
    >>> np.round(np.degrees(twist_per_part(centers, np.array([[0.0, 1.0, 0.0]]))), 6)
    array([[80., 90., 90.]])
    """
    centers, directions = _centers_and_directions(ring_centers, directions)
    offsets = lateral_offsets(centers, directions)
    defined = np.hypot(offsets[..., 0], offsets[..., 1]) > _tolerance(centers)
    angles = np.arctan2(offsets[..., 1], offsets[..., 0])
    step = np.mod(np.diff(angles, axis=1) + np.pi, 2 * np.pi) - np.pi
    return np.where(defined[:, 1:] & defined[:, :-1], step, 0.0)


def winding(ring_centers, directions=None) -> np.ndarray:
    """Accumulated turns of each strand around its growth axis (unwrapped, signed).

    The sum of :func:`twist_per_part` over ``2 pi``: positive counter-clockwise
    from ``t1`` to ``t2``.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
        Each strand's ring centres, the root first (or a groom, which holds both).
    directions : (n, 3) ndarray, optional
        Each strand's growth axis; required unless a Groom is passed.

    Returns
    -------
    (n,) ndarray
        Turns.

    Examples
    --------
    >>> import numpy as np
    >>> angles = np.radians(np.arange(0, 721, 90))  # two full turns in 90-degree steps
    >>> centers = np.zeros((1, angles.size + 1, 3))
    >>> centers[0, 1:, 0], centers[0, 1:, 2] = np.cos(angles), np.sin(angles)
    >>> np.round(winding(centers, np.array([[0.0, 1.0, 0.0]])), 9)
    array([2.])
    """
    return twist_per_part(ring_centers, directions).sum(axis=1) / (2 * np.pi)


def lateral_rms(ring_centers, directions=None) -> np.ndarray:
    """Root mean square lateral displacement of ring centres ``1..parts`` from the root.

    With the twist draws uniform in ``[-r/2, r/2]`` on both tangent axes
    (``r`` the rest angle range) the expected square is ``r**2 / 6``.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
        Each strand's ring centres, the root first (or a groom, which holds both).
    directions : (n, 3) ndarray, optional
        Each strand's growth axis; required unless a Groom is passed.

    Returns
    -------
    (n,) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> centers = np.array([[[0, 0, 0], [3, 1, 4], [0, 2, 0]]], float)
    >>> lateral_rms(centers, np.array([[0.0, 1.0, 0.0]])) ** 2  # (25 + 0) / 2
    array([12.5])
    """
    offsets = lateral_offsets(ring_centers, directions)
    return np.sqrt(np.mean(np.sum(offsets**2, axis=-1), axis=1))


def _curves(curves):
    curves = check_array(curves, "curves")
    if curves.ndim < 2 or curves.shape[-1] != 3:
        raise ValueError(f"curves must have shape (..., m, 3), got {curves.shape}")
    if curves.shape[-2] < 2:
        raise ValueError(f"curves must have at least 2 points each, got shape {curves.shape}")
    return curves


def curvature(curves) -> np.ndarray:
    """Discrete curvature at the interior points of polylines (Menger curvature).

    The inverse radius of the circle through three consecutive points,
    ``4 area / (a b c)``: exact for points on a circle, 0 on a straight line
    and where two points coincide.

    Parameters
    ----------
    curves : (..., m, 3) ndarray
        Polylines, for instance :attr:`hairvtk.Groom.spines`.

    Returns
    -------
    (..., m - 2) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, np.pi, 7)
    >>> arc = np.column_stack([2 * np.cos(t), 2 * np.sin(t), np.zeros(7)])
    >>> np.round(curvature(arc), 12)  # a circle of radius 2
    array([0.5, 0.5, 0.5, 0.5, 0.5])
    """
    curves = _curves(curves)
    p0, p1, p2 = curves[..., :-2, :], curves[..., 1:-1, :], curves[..., 2:, :]
    twice_area = np.linalg.norm(np.cross(p1 - p0, p2 - p0), axis=-1)
    sides = (np.linalg.norm(p1 - p0, axis=-1) * np.linalg.norm(p2 - p1, axis=-1)
             * np.linalg.norm(p2 - p0, axis=-1))
    return np.divide(2.0 * twice_area, sides, out=np.zeros_like(sides), where=sides > 0)


def torsion(curves) -> np.ndarray:
    """Discrete torsion of polylines: the turn of the binormal per unit length.

    At every interior point ``i`` the binormal is
    ``b_i = e_{i-1} x e_i / |e_{i-1} x e_i|`` (``e_i`` the edges); the torsion
    on edge ``i`` is the signed angle from ``b_i`` to ``b_{i+1}`` about
    ``e_i``, over ``|e_i|`` (the discrete Frenet frame). Where the polyline
    is locally straight the osculating plane is undefined and the torsion is
    0. A right-handed helix has positive torsion.

    Parameters
    ----------
    curves : (..., m, 3) ndarray

    Returns
    -------
    (..., m - 3) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 4 * np.pi, 400)
    >>> helix = np.column_stack([np.cos(t), np.sin(t), 0.5 * t])  # torsion 0.5 / 1.25
    >>> bool(np.allclose(torsion(helix), 0.4, rtol=1e-3))
    True
    """
    curves = _curves(curves)
    edges = np.diff(curves, axis=-2)
    cross = np.cross(edges[..., :-1, :], edges[..., 1:, :])
    norm = np.linalg.norm(cross, axis=-1, keepdims=True)
    scale = np.linalg.norm(edges[..., :-1, :], axis=-1, keepdims=True) * \
        np.linalg.norm(edges[..., 1:, :], axis=-1, keepdims=True)
    straight = norm <= 1e-12 * scale
    binormals = np.divide(cross, norm, out=np.zeros_like(cross), where=~straight)
    b0, b1 = binormals[..., :-1, :], binormals[..., 1:, :]
    middle = edges[..., 1:-1, :]
    length = np.linalg.norm(middle, axis=-1)
    unit = np.divide(middle, length[..., None], out=np.zeros_like(middle),
                     where=length[..., None] > 0)
    angle = np.arctan2(np.sum(np.cross(b0, b1) * unit, axis=-1), np.sum(b0 * b1, axis=-1))
    defined = ~(straight[..., :-1, 0] | straight[..., 1:, 0]) & (length > 0)
    return np.where(defined, angle / np.where(length > 0, length, 1.0), 0.0)


def tortuosity(curves) -> np.ndarray:
    """Arc length over chord of every polyline: 1 for a straight strand, larger when it wanders.

    Parameters
    ----------
    curves : (..., m, 3) ndarray

    Returns
    -------
    (...) ndarray
        ``inf`` where the ends coincide.

    Examples
    --------
    >>> import numpy as np
    >>> tortuosity(np.array([[0, 0, 0], [3, 4, 0], [6, 0, 0]], float))
    array(1.66666667)
    """
    curves = _curves(curves)
    arc = np.linalg.norm(np.diff(curves, axis=-2), axis=-1).sum(axis=-1)
    chord = np.linalg.norm(curves[..., -1, :] - curves[..., 0, :], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(chord > 0, arc / np.where(chord > 0, chord, 1.0), np.inf)


def cluster_coherence(ring_centers, directions=None, cluster_ids=None) -> np.ndarray:
    """How alike the twist of the strands of each cluster is: the mean pairwise cosine.

    Every strand's twist sequence is its :func:`lateral_offsets` less its
    lean (the least-squares part linear along the strand, ``s_j c`` with
    ``s_j = j / parts``: a straight strand that leans has no twist),
    flattened to a vector of ``2 * parts`` numbers; the coherence of a
    cluster is the mean cosine similarity over all pairs of its strands.
    Combed strands share their sequence and score 1; messy strands draw
    theirs independently around the root (mean zero) and score near 0, with
    a spread of about ``1 / sqrt(2 parts)`` per pair. Strands clumped
    into their guide at the tip (:class:`hairvtk.groom.modifiers.Clump`,
    tightness 1) lean towards it by different amounts but bend alike: near 1.

    Parameters
    ----------
    ring_centers : (n, parts + 1, 3) ndarray or hairvtk.Groom
    directions : (n, 3) ndarray, optional
    cluster_ids : (n,) int ndarray, optional
        Read from the groom if omitted.

    Returns
    -------
    (n_clusters,) ndarray
        In ``[-1, 1]``; NaN for a cluster of fewer than 2 strands; 1 for a
        cluster whose strands all stand straight (identical, no offsets).

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> combed = grow(HairParams(style="combed", clusters=3, strands_per_cluster=10, parts=4))
    >>> np.round(cluster_coherence(combed), 9)
    array([1., 1., 1.])
    """
    if cluster_ids is None:
        if not hasattr(ring_centers, "cluster_ids"):
            raise TypeError("cluster_ids are required unless a Groom is passed")
        cluster_ids = ring_centers.cluster_ids
    centers, directions = _centers_and_directions(ring_centers, directions)
    ids = check_array(cluster_ids, "cluster_ids", shape=(len(centers),), dtype=np.int64)
    if ids.size and ids.min() < 0:
        raise ValueError(f"cluster_ids must be >= 0, got {ids.min()}")
    n_clusters = int(ids.max()) + 1 if ids.size else 0
    offsets = lateral_offsets(centers, directions)
    s = np.arange(1, offsets.shape[1] + 1) / max(offsets.shape[1], 1)
    lean = matmul(s[None, :], offsets)[:, 0] / (float(np.sum(s * s)) if s.size else 1.0)
    sequences = (offsets - s[:, None] * lean[:, None, :]).reshape(len(centers), -1)
    norm = np.linalg.norm(sequences, axis=1)
    nonzero = norm > _tolerance(centers)
    unit = np.divide(sequences, norm[:, None], out=np.zeros_like(sequences), where=nonzero[:, None])
    sums = np.zeros((n_clusters, unit.shape[1]))
    np.add.at(sums, ids, unit)
    counts = np.bincount(ids, minlength=n_clusters).astype(float)
    nonzero_counts = np.bincount(ids, weights=nonzero, minlength=n_clusters)
    pairs = counts * (counts - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        coherence = (np.sum(sums**2, axis=1) - nonzero_counts) / pairs
    coherence = np.where(nonzero_counts == 0, 1.0, coherence)
    return np.where(counts >= 2, np.clip(coherence, -1.0, 1.0), np.nan)
