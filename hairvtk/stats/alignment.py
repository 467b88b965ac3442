"""Neighbourhood alignment: how parallel each strand is to its nearest neighbours by root.

Works on any groom (no cluster ids, no base needed): the neighbours are the
``n_neighbors`` nearest roots in space (scipy's ``cKDTree``), and the
alignment of two strands is ``|cos|`` of the angle between their directions,
a line's orientation without its sense, as in the nematic order of liquid
crystals and fibre orientation analysis: 1 for parallel (or antiparallel)
strands, 0 for perpendicular ones, 0.5 on average for directions drawn
independently and uniformly on the sphere.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .._checks import check_array, check_int

#: Neighbours of every strand (a ring of six around a root on a regular lattice).
ALIGNMENT_NEIGHBORS = 6
#: Samples along every strand for :func:`neighbor_alignment` of tangents.
ALIGNMENT_SAMPLES = 16
#: Strands compared at once (memory: ``block x n_neighbors x samples x 3`` numbers).
BLOCK = 8192


def nearest_neighbors(points, n_neighbors: int = ALIGNMENT_NEIGHBORS) -> np.ndarray:
    """Indices ``(n, n_neighbors)`` of every point's nearest other points, nearest first.

    Parameters
    ----------
    points : (n, 3) ndarray
        At least ``n_neighbors + 1`` points; coincident points are neighbours
        of each other, never of themselves.
    n_neighbors : int, default: ALIGNMENT_NEIGHBORS

    Returns
    -------
    (n, n_neighbors) int ndarray
        Each point's neighbours' indices, nearest first.

    Examples
    --------
    >>> import numpy as np
    >>> nearest_neighbors(np.array([[0, 0, 0], [1, 0, 0], [3, 0, 0]], float), 1)
    array([[1],
           [0],
           [1]])
    """
    points = check_array(points, "points", shape=(None, 3))
    n_neighbors = check_int(n_neighbors, "n_neighbors", minimum=1)
    if len(points) <= n_neighbors:
        raise ValueError(f"points must hold more than n_neighbors = {n_neighbors} points, "
                         f"got {len(points)}")
    _, index = cKDTree(points).query(points, k=n_neighbors + 1)
    # a point is its own nearest unless others coincide with it: drop itself wherever it is
    is_self = index == np.arange(len(points))[:, None]
    order = np.argsort(is_self, axis=1, kind="stable")
    return np.take_along_axis(index, order, axis=1)[:, :n_neighbors]


def _unit(vectors):
    length = np.linalg.norm(vectors, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(length > 0, vectors / np.where(length > 0, length, 1.0), np.nan)


def neighbor_alignment(roots, directions, *, n_neighbors: int = ALIGNMENT_NEIGHBORS) -> np.ndarray:
    """Mean ``|cos|`` between every strand's direction(s) and its nearest neighbours' by root.

    Parameters
    ----------
    roots : (n, 3) ndarray
        Strand roots; the neighbours of a strand are the ``n_neighbors``
        strands with the nearest roots.
    directions : (n, 3) or (n, s, 3) ndarray
        One direction per strand (for instance the chord, root to tip), or
        ``s`` directions along every strand (tangents at the same ``s``
        parameters of every strand, compared sample by sample). Need not be
        unit; zero vectors (no direction) are left out of the means.
    n_neighbors : int, default: ALIGNMENT_NEIGHBORS
        Fewer are used when the groom has fewer other strands.

    Returns
    -------
    (n,) ndarray
        In ``[0, 1]``: 1 where every neighbour is parallel; NaN without a
        defined direction.

    Examples
    --------
    >>> import numpy as np
    >>> roots = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], float)
    >>> up, tilted = [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]
    >>> np.round(neighbor_alignment(roots, np.array([up, up, tilted]), n_neighbors=1), 4)
    array([1.    , 1.    , 0.7071])
    """
    roots = check_array(roots, "roots", shape=(None, 3))
    directions = check_array(directions, "directions")
    if directions.shape[0] != len(roots) or directions.shape[-1] != 3 or \
            directions.ndim not in (2, 3):
        raise ValueError(f"directions must have shape ({len(roots)}, 3) or ({len(roots)}, s, 3), "
                         f"got {directions.shape}")
    n_neighbors = check_int(n_neighbors, "n_neighbors", minimum=1)
    if len(roots) < 2:
        raise ValueError(f"roots must hold at least 2 strands, got {len(roots)}")
    neighbors = nearest_neighbors(roots, min(n_neighbors, len(roots) - 1))
    unit = _unit(directions if directions.ndim == 3 else directions[:, None, :])  # (n, s, 3)
    out = np.empty(len(roots))
    for start in range(0, len(roots), BLOCK):  # blocks of strands, all at once within
        block = slice(start, start + BLOCK)
        cosines = np.abs(np.einsum("nsk,nmsk->nms", unit[block], unit[neighbors[block]]))
        cosines = cosines.reshape(len(cosines), -1)
        defined = ~np.isnan(cosines)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[block] = np.where(defined, cosines, 0.0).sum(axis=1) / defined.sum(axis=1)
    return out


def strand_directions(groom, *, samples: int = ALIGNMENT_SAMPLES):
    """Every strand's chord ``(n, 3)`` (root to tip) and unit tangents ``(n, samples, 3)``.

    The tangents are the centreline's derivative at ``samples`` even
    parameters ``u`` from root to tip, the same ``u`` on every strand.

    Parameters
    ----------
    groom : hairvtk.Groom
        The groom (any number of points per strand).
    samples : int, default: 16
        Parameters ``u`` along each strand.

    Returns
    -------
    chords : (n, 3) ndarray
        Each strand's root-to-tip vector.
    tangents : (n, samples, 3) ndarray
        The unit tangents at the same ``u`` on every strand.
    """
    from ..groom import tubes

    samples = check_int(samples, "samples", minimum=1)
    strands = groom.strands
    control = groom.control_points
    chords = control[strands.offsets[1:] - 1] - control[strands.offsets[:-1]]  # clamped ends
    u = tubes.along_parameters(samples) if samples > 1 else np.array([0.5])
    tangents = tubes.sample_centerlines(strands, control, u, derivative=True)
    return chords, tangents
