"""Clusters as Voronoi cells of a base: centres relaxed towards blue noise, roots dealt to them.

Given an area-uniform sampler of a base (a :class:`~hairvtk.groom.samplers.Sampler`), the
cluster centres are stratified draws relaxed by :data:`LLOYD_STEPS` Lloyd steps
(:func:`relaxed_centers`), and every cell gets the same number of roots, candidates given
to their nearest centre in rounds (:func:`voronoi_roots`). :mod:`hairvtk.groom.roots` says
why, and places the roots on each kind of base with these.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: Lloyd relaxation steps of the cluster centres (blue-noise cells of near-equal area).
LLOYD_STEPS = 4
#: Points of the area-uniform cloud per cluster the Lloyd steps average over.
CLOUD_PER_CLUSTER = 16
#: Candidate roots drawn per strand in the first round.
POOL = 1.25
#: Candidate rounds before giving up on filling every cell (never reached on relaxed cells).
MAX_ROUNDS = 200


def _lloyd(centers, cloud, steps):
    """``steps`` Lloyd steps of ``centers`` over the area-uniform point ``cloud``.

    Each centre moves to the mean of the cloud points in its cell (a
    restricted centroidal Voronoi step): slightly off a curved base, which
    only matters through the partition it makes of the base, nearest
    centre by nearest centre.
    """
    clusters = len(centers)
    for _ in range(steps):  # over the (few) steps; every centre at once
        _, owner = cKDTree(centers).query(cloud)
        counts = np.bincount(owner, minlength=clusters)
        sums = np.column_stack([np.bincount(owner, weights=cloud[:, i], minlength=clusters)
                                for i in range(3)])
        has = counts > 0
        centers = centers.copy()
        centers[has] = sums[has] / counts[has, None]
    return centers


def relaxed_centers(sample, clusters, rng, *, steps=LLOYD_STEPS, pool=None):
    """Cluster centres ``(clusters, 3)``: area-uniform, then ``steps`` Lloyd steps on a point cloud.

    Parameters
    ----------
    sample : Sampler
        Area-uniform points on the base.
    clusters : int
        Number of centres.
    rng : numpy.random.Generator
        The random generator the centres (and the cloud) are drawn from.
    steps : int, default: LLOYD_STEPS
        Lloyd steps; 0 keeps the stratified draws.
    pool : (m, 3) ndarray, optional
        The area-uniform cloud the steps average over (default: drawn,
        :data:`CLOUD_PER_CLUSTER` points per cluster).

    Returns
    -------
    (clusters, 3) ndarray
        Points of the base (after Lloyd steps: cell centroids, a little off a curved base).
    """
    centers = sample.stratified(clusters, rng)
    if steps == 0 or clusters == 1:
        return centers
    if pool is None:
        pool = sample.propose(CLOUD_PER_CLUSTER * clusters, rng)[0]
    return _lloyd(centers, pool, steps)


def voronoi_roots(sample, clusters, per_cluster, rng, *, return_centers=False):
    """``per_cluster`` roots uniform in each cluster's Voronoi cell, cluster-major.

    Candidates: ``POOL * clusters * per_cluster`` area-uniform points, then
    rounds of more for the cells still short of ``per_cluster``, each round
    sized for the emptiest short cell by its share so far.

    Parameters
    ----------
    sample : Sampler
        Area-uniform points on the base (:func:`~hairvtk.groom.samplers.base_sampler`).
    clusters : int
        Number of clusters (cells).
    per_cluster : int
        Roots per cluster.
    rng : numpy.random.Generator
        The random generator the centres and roots are drawn from.
    return_centers : bool, default: False
        Also return the cluster centres.

    Returns
    -------
    points, normals : (clusters * per_cluster, 3) ndarray
        Roots and unit normals there; strand ``i`` belongs to cluster
        ``i // per_cluster``.
    uv : (clusters * per_cluster, 2) ndarray
        Texture coordinates of the roots.
    centers : (clusters, 3) ndarray
        With ``return_centers=True``.

    Raises
    ------
    ValueError
        If some cell is still short of ``per_cluster`` candidates after
        :data:`MAX_ROUNDS` rounds.
    """
    if per_cluster == 1:  # each root is its own cell's centre: area-uniform, not relaxed
        roots = sample(clusters, rng)
        return (*roots, roots[0]) if return_centers else roots
    n = clusters * per_cluster
    centers = relaxed_centers(sample, clusters, rng)
    tree = cKDTree(centers)
    pieces, owners = [], []
    filled = np.zeros(clusters, dtype=np.int64)
    drawn, size = 0, int(np.ceil(POOL * n))
    for _ in range(MAX_ROUNDS):  # rounds of candidates, all at once
        points, state = sample.propose(max(size, 64), rng)
        owner = tree.query(points)[1]
        pieces.append(state)
        owners.append(owner)
        filled += np.bincount(owner, minlength=clusters)
        drawn += len(points)
        if filled.min() >= per_cluster:
            break
        # the next round: enough for the emptiest short cell, by its share so far
        short = filled < per_cluster
        share = np.maximum(filled[short], 1) / drawn
        size = int(min(4 * n, np.ceil(1.2 * np.max((per_cluster - filled[short]) / share))))
    else:
        raise ValueError(f"clusters: could not fill every cell with {per_cluster} strands after "
                         f"{MAX_ROUNDS} rounds (a cell of the base too small for its centre)")
    owner = np.concatenate(owners)
    order = np.argsort(owner, kind="stable")  # cluster-major, candidates in draw order
    starts = np.searchsorted(owner[order], np.arange(clusters))
    pick = order[(starts[:, None] + np.arange(per_cluster)).ravel()]
    state = tuple(np.concatenate([piece[i] for piece in pieces]) for i in range(len(pieces[0])))
    roots = sample.finish(sample.take(state, pick))
    return (*roots, centers) if return_centers else roots
