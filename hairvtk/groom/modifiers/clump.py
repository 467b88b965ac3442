"""Clump: strands pulled towards their cluster's guide curve."""

from __future__ import annotations

import numpy as np

from ..growth import tangent_frames
from .pool import each_block
from .schema import PER_STRAND, Modifier, Param, register, value_max
from .state import keep_length, per_strand

#: With ``shape="root"``, the pull rises from 0 at the root over this fraction of the strand.
ROOT_RAMP = 0.1
#: Bytes a strand clump takes over all strands: its draws, frames, offsets and the sparse
#: mean's entries (float64), beside the guides' shapes.
CLUMP_BYTES = 384


def profile(shape: str, s):
    """The pull along the strand, ``w`` at arc-length fractions ``s``.

    ``"tip"``: ``w = s``; ``"root"``: ``w = (1 - s) min(1, s / ROOT_RAMP)``.
    """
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

    def memory(self, sizes):
        """What the pull allocates, stated before it runs.

        Parameters
        ----------
        sizes : Sizes

        Returns
        -------
        sizes : Sizes
            The same strands; the longest may grow by how far a strand's tip
            moves towards its guide (at most ``tightness`` times the roots'
            extent and ``tip_spread``, twice over the profile's rise and fall).
        n_bytes : int
            The guides' shapes (the mean of each cluster, twice while they are
            stacked) and :data:`CLUMP_BYTES` a strand.
        """
        clusters = min(sizes.clusters, sizes.n)
        guides = 2 * 3 * clusters * sizes.m * sizes.itemsize
        move = value_max(self.values["tightness"]) * (sizes.extent + value_max(
            self.values["tip_spread"]))
        return (sizes.replace(longest=sizes.longest + 2 * move),
                guides + sizes.n * (CLUMP_BYTES + PER_STRAND * (1 + self.n_maps)))

    def apply(self, state, rng):
        """Pull the strands towards their clusters' guides.

        Parameters
        ----------
        state : State
            The strands, every strand ``m`` points; changed in place.
        rng : numpy.random.Generator
            This modifier's generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).

        Returns
        -------
        State
            ``state``, changed.
        """
        from scipy.sparse import csr_array

        n, m, dtype = state.n, state.m, state.dtype
        ids = state.curve_data.get("cluster_id")
        ids = np.full(n, -1, np.int64) if ids is None else np.asarray(ids, np.int64)
        stray_fraction = per_strand(state.values(self, "stray"), n)[:, 0]
        stray = rng.random(n) < stray_fraction
        member = (ids >= 0) & ~stray
        n_clusters = int(ids.max()) + 1 if n and ids.max() >= 0 else 0
        tightness = per_strand(state.values(self, "tightness"), n)[:, 0]
        spread = per_strand(state.values(self, "tip_spread"), n)
        t1, t2 = tangent_frames(state.directions)
        angle = rng.random((n, 1)) * 2 * np.pi
        disc = spread * np.sqrt(rng.random((n, 1))) * (np.cos(angle) * t1 + np.sin(angle) * t2)
        if not member.any():
            return state
        # the guides: the mean of each cluster's members (one sparse product a coordinate), as
        # the mean root G(0) and the mean shape G(s) - G(0) of the points relative to their roots
        rows = np.flatnonzero(member)
        counts = np.bincount(ids[rows], minlength=n_clusters)
        mean = csr_array(((1.0 / counts[ids[rows]]).astype(dtype), (ids[rows], rows)),
                         shape=(n_clusters, n))
        guide_shapes = np.stack([mean @ state.xyz[i] for i in range(3)])  # (3, clusters, m)
        guide_roots = np.stack([np.bincount(ids[rows], state.roots[rows, i], n_clusters)
                                for i in range(3)], axis=1) / np.maximum(counts, 1)[:, None]
        # T - R = (G(s) - G(0)) + w(s) (G(0) - R + d): the target relative to the strand's root
        ids = np.maximum(ids, 0)
        towards = (guide_roots[ids] - state.roots + disc).T.astype(dtype)  # (3, n)
        pull = (tightness * member).astype(dtype)
        w = profile(self.values["shape"], np.linspace(0.0, 1.0, m)).astype(dtype)

        def work(block):  # one block of strands
            xyz = state.xyz[:, block]
            step = guide_shapes.take(ids[block], axis=1)
            step += towards[:, block, None] * w
            step -= xyz
            step *= pull[block, None]
            if self.values["preserve_length"]:
                xyz[...] = keep_length(xyz + step, xyz)
            else:
                xyz += step
        each_block(work, n, m)
        return state
