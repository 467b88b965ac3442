"""Clump: strands pulled towards their cluster's guide curve."""

from __future__ import annotations

import numpy as np

from ..growth import tangent_frames
from .pool import each_block
from .schema import PER_STRAND, Modifier, Param, register, value_max
from .state import keep_length, per_strand, strand_random

#: With ``shape="root"``, the pull rises from 0 at the root over this fraction of the strand.
ROOT_RAMP = 0.1
#: Bytes a strand clump takes over all strands: its draws, frames, offsets and the sparse
#: mean's entries (float64), beside the guides' shapes.
CLUMP_BYTES = 384
#: Strands in one block of the clusters' sums: the sums are made a block at a time (in
#: float64) and added in the groom's order, so they are the same when the groom is grown in
#: chunks of any size (:mod:`hairvtk.groom.chunks`; its chunks are cut at these blocks).
SUM_BLOCK = 4096


def profile(shape: str, s):
    """The pull along the strand, ``w`` at arc-length fractions ``s``.

    ``"tip"``: ``w = s``; ``"root"``: ``w = (1 - s) min(1, s / ROOT_RAMP)``.

    Parameters
    ----------
    shape : {"tip", "root"}
        Where the pull is tight.
    s : (m,) ndarray
        Arc-length fractions along the strand.

    Returns
    -------
    (m,) ndarray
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

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``tightness`` (float, default ``0.5``): Pull towards the guide.
        - ``shape`` (one of ``"tip"``, ``"root"``, default ``"tip"``): Where the pull is tight.
        - ``tip_spread`` (float, default ``0.0``): Radius of the disc the tips end in
          around the guide.
        - ``stray`` (float, default ``0.0``): Fraction of strands left out.
        - ``preserve_length`` (bool, default ``False``): Keep every strand's length.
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
            The guides' shapes (each cluster's sums in float64, and their means)
            and :data:`CLUMP_BYTES` a strand.
        """
        clusters = min(sizes.clusters, sizes.n)
        guides = 3 * clusters * sizes.m * (8 + sizes.itemsize)  # the sums, the means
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
        n, m, dtype = state.n, state.m, state.dtype
        ids = state.curve_data.get("cluster_id")
        ids = np.full(n, -1, np.int64) if ids is None else np.asarray(ids, np.int64)
        stray_fraction = per_strand(state.values(self, "stray"), n)[:, 0]
        stray = strand_random(rng, state)[:, 0] < stray_fraction
        member = (ids >= 0) & ~stray
        tightness = per_strand(state.values(self, "tightness"), n)[:, 0]
        spread = per_strand(state.values(self, "tip_spread"), n)
        t1, t2 = tangent_frames(state.directions)
        angle = strand_random(rng, state) * 2 * np.pi
        disc = spread * np.sqrt(strand_random(rng, state)) * (np.cos(angle) * t1
                                                                 + np.sin(angle) * t2)
        memo = state.memo if state.memo is not None else {}
        gather = memo.get(("clump-sums", state.memo_key))
        if gather is not None:  # a chunk of the groom adds its sums, and is not pulled yet
            cluster_sums(state, ids, member, into=gather)
            return state
        if not member.any():
            return state
        sums = memo.get(("clump-means", state.memo_key))
        if sums is None:
            if state.span is not None and state.span[1] != n:
                raise ValueError("clump: a chunk of the groom needs the whole groom's cluster "
                                 "means (hairvtk.groom.chunks gathers them first)")
            sums = cluster_sums(state, ids, member)
        # the guides: the mean of each cluster's members, as the mean root G(0) and the mean
        # shape G(s) - G(0) of the points relative to their roots
        counts = sums["counts"]
        guide_shapes = (sums["shapes"] / np.maximum(counts, 1)[:, None]).astype(dtype)
        guide_roots = sums["roots"] / np.maximum(counts, 1)[:, None]
        # T - R = (G(s) - G(0)) + w(s) (G(0) - R + d): the target relative to the strand's root
        ids = np.maximum(ids, 0)
        towards = (guide_roots[ids] - state.roots + disc).T.astype(dtype)  # (3, n)
        pull = (tightness * member).astype(dtype)
        w = profile(self.values["shape"], np.linspace(0.0, 1.0, m)).astype(dtype)

        def work(block):  # one block of strands
            """Pull the strands of one block.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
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


def cluster_sums(state, ids, member, *, into=None):
    """The sums of each cluster's members: their shapes, roots and count, block by block.

    Every block of :data:`SUM_BLOCK` strands of the groom (counted from strand
    0 of the whole groom, ``state.span``) is summed in float64 on its own and
    added to the running sums in the groom's order, so the sums of a groom
    grown in chunks cut at the blocks are the very sums of the groom grown
    whole.

    Parameters
    ----------
    state : State
        The strands (the whole groom, or a chunk starting at a block).
    ids : (n,) int64 ndarray
        The strands' clusters (``-1``: none).
    member : (n,) bool ndarray
        The strands that make their cluster's guide.
    into : dict, optional
        Running sums to add to (empty at first); a new dict without.

    Returns
    -------
    dict
        ``shapes`` ``(3, clusters, m)``, ``roots`` ``(clusters, 3)`` (float64) and
        ``counts`` ``(clusters,)``, grown to the largest cluster seen.
    """
    from scipy.sparse import csr_array

    sums = {} if into is None else into
    start = 0 if state.span is None else state.span[0]
    if start % SUM_BLOCK:
        raise ValueError(f"clump: a chunk's sums must start at a block of {SUM_BLOCK} strands, "
                         f"got strand {start}")
    n, m = state.n, state.m
    clusters = max(int(ids.max(initial=-1)) + 1, len(sums.get("counts", ())))
    shapes = sums.get("shapes")
    if shapes is None or shapes.shape[1] < clusters:
        grown = np.zeros((3, clusters, m))
        roots, counts = np.zeros((clusters, 3)), np.zeros(clusters, np.int64)
        if shapes is not None:
            grown[:, :shapes.shape[1]] = shapes
            roots[:len(sums["roots"])], counts[:len(sums["counts"])] = sums["roots"], sums["counts"]
        sums.update(shapes=grown, roots=roots, counts=counts)
    for begin in range(0, n, SUM_BLOCK):  # over blocks of strands, in the groom's order
        rows = begin + np.flatnonzero(member[begin:begin + SUM_BLOCK])
        if not len(rows):
            continue
        ones = csr_array((np.ones(len(rows)), (ids[rows], rows - begin)),
                         shape=(clusters, min(SUM_BLOCK, n - begin)))
        block = slice(begin, begin + SUM_BLOCK)
        for i in range(3):  # over the coordinates
            sums["shapes"][i] += ones @ state.xyz[i, block].astype(float)
            sums["roots"][:, i] += ones @ state.roots[block, i]
        sums["counts"] += np.bincount(ids[rows], minlength=clusters)
    return sums
