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

    Each strand moves towards ``T(s) = G(s) + (1 - w(s)) (R - G(0)) + w(s) d``
    by ``tightness``: ``P + tightness (T - P)``. ``G`` is the guide (the mean
    curve of the cluster's strands that are not stray), ``R`` the strand's
    root, ``w`` the :func:`profile` along ``s = j / (m - 1)`` (``"tip"``:
    tight at the tip, free at the root; ``"root"``: the reverse) and ``d`` a
    random offset in the root's tangent plane, uniform in a disc of radius
    ``tip_spread``. So at tightness 1 every strand takes the guide's shape
    from its own root (``w = 0``) and meets the guide where ``w = 1``. A
    ``stray`` fraction of the strands, drawn at random, is left alone;
    ``preserve_length`` scales every edge back to its length. Strands
    without a cluster (``cluster_id`` -1) are left alone.

    Combed and clumped: a combed cluster shares one twist, so its strands
    are translated copies of one curve; that is ``T`` with ``w = 0``
    everywhere, the guide's shape at every root. Clump tightness 1 is that
    shared shape gathered into the guide along the profile: combed hair
    whose tips (``"tip"``) meet. Clumping messy hair at tightness 1 makes it
    combed around the cluster's mean twist; clumping combed hair leaves the
    shape and only gathers the copies.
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
        counts = np.bincount(ids[member], minlength=n_clusters)
        if member.any():  # one reduceat over the members sorted by cluster (np.add.at is slow)
            rows = np.flatnonzero(member)
            rows = rows[np.argsort(ids[rows], kind="stable")]
            present = np.flatnonzero(counts)
            starts = np.concatenate([[0], np.cumsum(counts[present])[:-1]])
            sums[present] = np.add.reduceat(flat[rows], starts, axis=0)
        guides = (sums / np.maximum(counts, 1)[:, None]).reshape(n_clusters, m, 3)
        pulled = member & (counts[np.maximum(ids, 0)] > 0) if n_clusters else member
        tightness = per_strand(state.values(self, "tightness"), n)
        spread = per_strand(state.values(self, "tip_spread"), n)
        t1, t2 = tangent_frames(state.directions)
        angle = rng.random((n, 1)) * 2 * np.pi
        disc = spread * np.sqrt(rng.random((n, 1))) * (np.cos(angle) * t1 + np.sin(angle) * t2)
        s = np.linspace(0.0, 1.0, m)[None, :]
        w = profile(self.values["shape"], s)[..., None]  # (1, m, 1)
        if n_clusters:
            guide = guides[np.maximum(ids, 0)]
            moved = state.points[:, :1] - guide[:, :1]  # from the guide's root to this root
            target = guide + (1.0 - w) * moved + w * disc[:, None, :]
        else:
            target = state.points
        pull = (tightness * pulled[:, None])[..., None]
        points = state.points + pull * (target - state.points)
        if self.values["preserve_length"]:
            points = keep_length(points, state.points)
        return state.replace(points=points)
