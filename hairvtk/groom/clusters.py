"""Clusters for hair that has none: every strand given the nearest of a few roots.

A file's strands often come without ``cluster_id``; the clump modifier gathers
each cluster's strands towards its centre, so a loaded groom is given clusters
of neighbours before it is clumped (:class:`hairvtk.view.scene.Scene` does, the
first time its clump slider moves).
"""

from __future__ import annotations

import numpy as np

#: Strands a cluster has, about, in :func:`with_clusters`.
STRANDS_PER_CLUSTER = 20


def with_clusters(groom, *, strands_per_cluster: int = STRANDS_PER_CLUSTER, seed: int = 0):
    """``groom`` with a ``cluster_id`` per strand if it has none.

    About ``n / strands_per_cluster`` roots are drawn (a generator seeded with
    ``seed``: the same groom gets the same clusters) and every strand joins the
    nearest of them (scipy's KD-tree), so that a cluster is a patch of neighbours.

    Parameters
    ----------
    groom : hairvtk.Groom
    strands_per_cluster : int, default: :data:`STRANDS_PER_CLUSTER`
    seed : int, default: 0

    Returns
    -------
    hairvtk.Groom
        ``groom`` itself when it has clusters (or no strands), else a new one whose
        curves carry ``cluster_id`` (int32).

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import Groom
    >>> points = np.c_[np.repeat(np.arange(40.0), 2), np.tile([0.0, 1.0], 40), np.zeros(80)]
    >>> clustered = with_clusters(Groom.from_curves(points, [2] * 40))
    >>> len(np.unique(clustered.strands.curve_data["cluster_id"]))
    2
    """
    from scipy.spatial import cKDTree

    from .._checks import check_int
    from .model import Groom

    strands_per_cluster = check_int(strands_per_cluster, "strands_per_cluster", minimum=1)
    strands = groom.strands
    n = strands.n_curves
    if n == 0 or "cluster_id" in strands.curve_data:
        return groom
    roots = np.asarray(groom.roots, dtype=float)
    rng = np.random.default_rng(seed)
    centres = roots[np.sort(rng.choice(n, max(1, n // strands_per_cluster), replace=False))]
    ids = cKDTree(centres).query(roots)[1].astype(np.int32)
    strands = strands.replace(curve_data={**strands.curve_data, "cluster_id": ids})
    return Groom(strands, through_points=groom.through_points, base=groom.shape,
                 samples_along=groom.samples_along, samples_around=groom.samples_around,
                 rings=groom.rings, metadata=dict(groom.metadata))
