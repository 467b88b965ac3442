"""Clump: strands pulled towards their cluster's guide curve."""

from __future__ import annotations

import numpy as np

from ..growth import tangent_frames
from .base import Modifier, Param, keep_length, per_strand, register

#: With ``shape="root"``, the pull rises from 0 at the root over this fraction of the strand.
ROOT_RAMP = 0.1


def profile(shape: str, s):
    """The pull along the strand: ``"tip"`` ``w = s``; ``"root"`` ``w = (1 - s) min(1, s / ROOT_RAMP)``."""
    if shape == "tip":
        return s
    return (1.0 - s) * np.minimum(1.0, s / ROOT_RAMP)


@register
class Clump(Modifier):
    """Strands pulled towards their cluster's guide curve, the mean of its strands.

    Point ``j`` of a strand (``s = j / (m - 1)``) moves to
    ``P + tightness * w(s) * (G + d - P)``: ``G`` the guide (the mean curve
    of the cluster's strands that are not stray), ``w`` the :func:`profile`
    (``"tip"``: tight at the tip, free at the root; ``"root"``: the
    reverse), ``d`` a random offset in the root's tangent plane, uniform in
    a disc of radius ``tip_spread``. A ``stray`` fraction of the strands,
    drawn at random, is left alone; ``preserve_length`` scales every edge
    back to its length. Strands without a cluster (``cluster_id`` -1) are
    left alone.

    Combed and clumped: a combed cluster shares one twist, so its strands
    are translated copies of one curve, parallel but as far apart as their
    roots all the way up; clump tightness 1 makes them meet the guide at the
    tip. On a combed cluster the guide is that same curve moved to the
    roots' centroid, so clumping combed hair gathers the parallel copies
    into one lock; on messy hair the guide averages the strands' twists.
    """

    kind = "clump"
    PARAMS = {
        "tightness": Param("float", 0.5, minimum=0.0, maximum=1.0, doc="pull towards the guide"),
        "shape": Param("choice", "tip", choices=("tip", "root"), doc="where the pull is tight"),
        "tip_spread": Param("float", 0.0, minimum=0.0, length=1,
                            doc="radius of the disc the tips end in around the guide"),
        "stray": Param("float", 0.0, minimum=0.0, maximum=1.0, doc="fraction of strands left out"),
        "preserve_length": Param("bool", False, doc="keep every strand's length"),
    }
    main = "tightness"

    def apply(self, state, rng):
        n, m = state.n, state.m
        ids = state.curve_data.get("cluster_id")
        ids = np.full(n, -1, np.int64) if ids is None else np.asarray(ids, np.int64)
        stray_fraction = per_strand(state.values(self, "stray"), n)[:, 0]
        stray = rng.random(n) < stray_fraction
        member = (ids >= 0) & ~stray
        n_clusters = int(ids.max()) + 1 if n and ids.max() >= 0 else 0
        flat = state.points.reshape(n, -1)
        sums = np.zeros((n_clusters, flat.shape[1]))
        np.add.at(sums, ids[member], flat[member])
        counts = np.bincount(ids[member], minlength=n_clusters)
        guides = (sums / np.maximum(counts, 1)[:, None]).reshape(n_clusters, m, 3)
        pulled = member & (counts[np.maximum(ids, 0)] > 0) if n_clusters else member
        tightness = per_strand(state.values(self, "tightness"), n)
        spread = per_strand(state.values(self, "tip_spread"), n)
        t1, t2 = tangent_frames(state.directions)
        angle = rng.random((n, 1)) * 2 * np.pi
        disc = spread * np.sqrt(rng.random((n, 1))) * (np.cos(angle) * t1 + np.sin(angle) * t2)
        s = np.linspace(0.0, 1.0, m)[None, :]
        w = tightness * profile(self.values["shape"], s) * pulled[:, None]
        target = guides[np.maximum(ids, 0)] + disc[:, None, :] if n_clusters else state.points
        points = state.points + w[..., None] * (target - state.points)
        if self.values["preserve_length"]:
            points = keep_length(points, state.points)
        return state.replace(points=points)
