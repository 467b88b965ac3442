"""The paper's growth (its Figure 9): ring centres of twisted strands from random draws.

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

import numpy as np

#: Strands per block of the per-strand arithmetic (its temporaries stay in the cache).
BLOCK = 8192

#: Components of the base normal smaller than this twist instead of growing (Figure 9).
PAPER_EPSILON = 1e-4



def tangent_frames(normals: np.ndarray):
    """Two unit tangents ``(t1, t2)`` per unit normal, with ``(t1, n, t2)`` right-handed.

    ``t1`` is the x axis projected onto the tangent plane, a tangent field
    that turns smoothly over the base, so neighbouring roots (the strands of
    one combed cluster) get nearly the same frame and their shared twist
    stays parallel. A smooth tangent field on a closed surface must vanish
    somewhere (the hairy ball theorem); this one vanishes only where the
    normal is +-x (two points of the sphere, four of the torus), where
    ``t1`` turns about the point like the whorl of a crown (at exactly +-x
    it is the z axis). On the plane the frame is exactly ``(x, y, z)``.

    Parameters
    ----------
    normals : (n, 3) float ndarray
        Unit normals (of the base at the roots).

    Returns
    -------
    t1, t2 : (n, 3) float64 ndarray
        Unit tangents perpendicular to each normal and to each other, with
        ``t2 = t1 x n``.

    Examples
    --------
    >>> import numpy as np
    >>> t1, t2 = tangent_frames(np.array([[0.0, 1.0, 0.0], [0.6, 0.8, 0.0]]))
    >>> t1.round(6) + 0.0
    array([[ 1. ,  0. ,  0. ],
           [ 0.8, -0.6,  0. ]])
    >>> t2.round(6) + 0.0
    array([[0., 0., 1.],
           [0., 0., 1.]])
    """
    t1 = -normals[:, :1] * normals
    t1[:, 0] += 1.0
    length = np.linalg.norm(t1, axis=1, keepdims=True)
    pole = length[:, 0] < 1e-9
    if pole.any():  # the normal is +-x: project z instead
        z = np.array([0.0, 0.0, 1.0])
        t1[pole] = z - normals[pole, 2:3] * normals[pole]
        length[pole] = np.linalg.norm(t1[pole], axis=1, keepdims=True)
    t1 /= length
    t2 = np.cross(t1, normals)
    return t1, t2


#: A combed strand grows at most this many degrees from its root's normal (see
#: :func:`combed_directions`).
SHARED_MAX_ANGLE = 45.0


def combed_directions(normals, cluster_ids):
    """Growth directions of combed strands: their cluster's mean normal, turned where needed.

    Each is turned towards its root's own normal when the mean is more than
    :data:`SHARED_MAX_ANGLE` from it.

    A combed cluster shares its twist; grown along each root's own normal,
    its strands fan out with a curved base and cross where it is concave, so
    combed reads as messy on the sphere and the torus. Grown along the
    cluster's mean unit normal ``m`` they are translated copies of one
    curve, parallel as a combed cluster is on the plane (where ``m = n``
    exactly). No strand may grow more than ``theta_max`` (:data:`SHARED_MAX_ANGLE`,
    45 degrees) from its own normal ``n_i`` (its axis then leaves the base at
    45 degrees or more, and the rest angle's wander puts few ring centres
    below the surface, all shallow: measured in the README), so each cluster
    turns its strands
    from ``m`` towards their normals along the great circle by the least
    common fraction that keeps them all within it:
    ``d_i = slerp(m, n_i, lam)``, ``lam = max_i max(0, 1 - theta_max / theta_i)``,
    ``theta_i`` the angle between ``n_i`` and ``m``. A cluster whose normals
    are all within ``theta_max`` of ``m`` (every cell of the sphere's 100
    clusters) has ``lam = 0``: parallel copies; a cell spanning more of a
    curved base (some of the torus's, 110 across on a tube of radius 80)
    fans by ``lam`` of its normals' spread, not all of it.

    Parameters
    ----------
    normals : (n, 3) ndarray
        Unit base normals at the roots.
    cluster_ids : (n,) int ndarray
        Cluster of every strand, in ``[0, n_clusters)``.

    Returns
    -------
    (n, 3) ndarray
        Unit growth directions, each within ``theta_max`` of its normal.

    Examples
    --------
    >>> import numpy as np
    >>> normals = np.array([[0.0, 1, 0], [0.6, 0.8, 0], [1, 0, 0]])
    >>> combed_directions(normals, np.array([0, 0, 1])).round(3)
    array([[0.316, 0.949, 0.   ],
           [0.316, 0.949, 0.   ],
           [1.   , 0.   , 0.   ]])
    >>> # 120 degrees apart: each turns to 45 of its own
    >>> wide = np.array([[0.0, 1, 0], [0.866, -0.5, 0]])
    >>> combed_directions(wide, np.array([0, 0])).round(3)
    array([[0.707, 0.707, 0.   ],
           [0.966, 0.259, 0.   ]])
    """
    if len(normals) == 0:
        return normals
    ids = np.asarray(cluster_ids)
    n_clusters = int(ids.max()) + 1
    sums = np.column_stack([np.bincount(ids, weights=normals[:, i], minlength=n_clusters)
                            for i in range(3)])
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    mean = np.divide(sums, length, out=np.zeros_like(sums), where=length > 0)[ids]
    theta = np.arccos(np.clip(np.sum(normals * mean, axis=1), -1.0, 1.0))
    theta_max = np.radians(SHARED_MAX_ANGLE)
    need = 1.0 - theta_max / np.maximum(theta, theta_max)  # 0 within theta_max
    lam = np.zeros(n_clusters)
    np.maximum.at(lam, ids, need)
    lam = lam[ids]
    # slerp(m, n, lam) = (sin((1 - lam) theta) m + sin(lam theta) n) / sin(theta), whose limit
    # at theta = 0 is (1 - lam) m + lam n
    sine = np.sin(theta)
    small = sine < 1e-9
    safe = np.where(small, 1.0, sine)
    a = np.where(small, 1.0 - lam, np.sin((1.0 - lam) * theta) / safe)
    b = np.where(small, lam, np.sin(lam * theta) / safe)
    directions = a[:, None] * mean + b[:, None] * normals
    # a mean of zero (normals cancelling) or a normal opposite the mean: the strand's own normal
    own = (length[ids, 0] == 0) | (small & (theta > 1.0))
    directions[own] = normals[own]
    return directions / np.linalg.norm(directions, axis=1, keepdims=True)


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
    (n, parts + 1, 3) float64 ndarray
        Ring centres of every strand, with ``[:, 0] == roots``.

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

    Parameters
    ----------
    normals : (n, 3) ndarray
        Unit growth directions at the roots.
    draws : (n, parts, 3) ndarray
        Uniform numbers in ``[0, 1)``, one per part and component.
    length_range, rest_angle_range : float
        The paper's length range and rest angle range.
    twist : {"frame", "paper"}, default: "frame"
        Which components wander and which grow (:func:`ring_centers`).

    Returns
    -------
    (n, parts + 1, 3) float64 ndarray
        Offsets from each root; ``[:, 0]`` is zero.
    """
    n, parts, _ = draws.shape
    offsets = np.empty((n, parts + 1, 3))
    for start in range(0, n, BLOCK):  # blocks: the temporaries stay in cache
        block = slice(start, start + BLOCK)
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
        # on planar (parts, n) rows: twist_1 t1 + height n + twist_2 t2, summed in that order
        local = (twists[..., 0].T, np.cumsum(steps[..., 1], axis=1).T, twists[..., 2].T)
        axes = (t1.T, normals.T, t2.T)  # (3 coordinates, n) each
        planes = np.empty((3, parts, n))
        term = np.empty((parts, n))
        for c in range(3):
            np.multiply(local[0], axes[0][c], out=planes[c])
            for k in (1, 2):
                np.multiply(local[k], axes[k][c], out=term)
                planes[c] += term
        offsets[:, 1:] = planes.transpose(2, 1, 0)
    return offsets
