"""Interpolate: guides and children (Blender's Interpolate Curves)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .._pages import empty as fresh_array
from ..curves import CLOSEST_GUIDES, GUIDE, GUIDE_WEIGHTS
from ..growth import tangent_frames
from .pool import each_block, modifier_threads
from .schema import Modifier, Param, register
from .state import State, state_bytes

#: Rounds of candidate roots drawn to place ``count`` children under a density map.
MAX_ROUNDS = 200
#: Bytes a child takes while its root is drawn and its guides found (the base's samples, the
#: nearest guides' distances), float64, besides the plan kept (:meth:`Interpolate.memory`).
ROOT_BYTES = 256
#: The key of a stack's ``memo`` that asks for a chunk ``(start, stop)`` of the children
#: (:mod:`hairvtk.groom.chunks`): the same children as the whole groom's strands
#: ``start .. stop - 1``.
CHUNK = "chunk"


def frames(directions):
    """Root frames ``(n, 3, 3)``, rows ``(t1, n, t2)``.

    As :func:`hairvtk.groom.growth.tangent_frames` makes them.

    Parameters
    ----------
    directions : (n, 3) ndarray
        Unit root directions (the normals ``n``).

    Returns
    -------
    (n, 3, 3) ndarray
        Each root's frame, its rows the first tangent, the direction and the second
        tangent.
    """
    t1, t2 = tangent_frames(directions)
    return np.stack([t1, directions, t2], axis=1)


def child_roots(shape, count, rng, density_map=None, *, chunk=None, kept=None):
    """``count`` roots ``(points, normals, uv)`` area-uniform on the base, thinned by a density map.

    Without a map, the draws are made first and the roots completed from them in blocks
    of :data:`~hairvtk.groom.modifiers.pool.BLOCK_POINTS` roots on the stack's threads:
    the same roots as :func:`~hairvtk.groom.samplers.sample_base`'s. With ``chunk``
    ``(start, stop)``, only those roots, drawn alone: the sampler skips the other
    children's draws (:func:`~hairvtk.groom.samplers.uniform_rows`), so a chunk holds its
    own roots' draws and no others. With a map, child ``i`` is the ``i``-th candidate
    the map keeps, so where a chunk's children are depends on the candidates before
    them: :func:`map_counts` counts, once, how many each block of
    :data:`CANDIDATE_BLOCK` candidates keeps (kept in ``kept``, a few bytes a block),
    and a chunk draws only the blocks that hold its children.

    Parameters
    ----------
    shape : Shape
        The base.
    count : int
        The children of the whole groom.
    rng : numpy.random.Generator
        The draws' generator.
    density_map : str, optional
        The groom's density map.
    chunk : (int, int), optional
        The children ``start .. stop - 1`` only.
    kept : dict, optional
        With ``chunk`` and a map: ``{"rounds": ...}``, the candidates' counts
        (:func:`map_counts`), made by the first chunk when missing.

    Returns
    -------
    points, normals : (n, 3) ndarray
    uv : (n, 2) ndarray
    """
    from ..samplers import base_sampler

    if density_map is not None:
        from ..density_map import read_density_map

        image = read_density_map(density_map)
        if chunk is None:
            return _mapped_roots(shape, count, rng, image, density_map)
        if "rounds" not in kept:
            kept["rounds"] = map_counts(shape, count, rng, image, density_map)
        return _mapped_span(shape, kept["rounds"], image, chunk)
    sampler = base_sampler(shape)
    start, stop = (0, count) if chunk is None else chunk
    draws = sampler.draw(count, rng, span=chunk)  # the chunk's rows only
    count = stop - start
    points, normals, uv = np.empty((count, 3)), np.empty((count, 3)), np.empty((count, 2))

    def work(block):
        """Complete one block of roots.

        Parameters
        ----------
        block : slice
            The block's roots.
        """
        points[block], normals[block], uv[block] = sampler.finish(sampler.take(draws, block))
    each_block(work, count, 1)
    return points, normals, uv


#: Candidate roots in one block of a density map's counts (:func:`map_counts`).
CANDIDATE_BLOCK = 65536


def _generator(state):
    """A PCG64 generator at ``state`` (a ``bit_generator.state`` dict)."""
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = state
    return rng


def _candidates(sampler, size, state, block, image):
    """The candidates ``block`` of a round of ``size`` from ``state`` that the map keeps."""
    from ..density_map import sample_density
    from ..samplers import uniform_rows

    rng = _generator(state)
    points, normals, uv = sampler.finish(sampler.draw(size, rng, span=block))
    keep = uniform_rows(rng, size, block)[:, 0] < sample_density(image, uv)
    return points[keep], normals[keep], uv[keep]


def map_counts(shape, count, rng, image, density_map="density_map") -> list:
    """How many candidate roots the density map keeps, block by block, for ``count`` children.

    The children's roots under a map are drawn in rounds of ``max(count, 64)``
    area-uniform candidates, each round's keep draws after its candidates, each
    candidate kept with the map's grey at its texture coordinates, until
    ``count`` are kept: child ``i`` is the ``i``-th candidate kept. This pass
    over the candidates (a block of :data:`CANDIDATE_BLOCK` at a time) keeps
    only each round's generator state and each block's count, so a chunk of the
    children is then drawn from its own blocks alone (:func:`child_roots`).

    Parameters
    ----------
    shape : Shape
        The base.
    count : int
        The children of the whole groom.
    rng : numpy.random.Generator
        The children's generator (PCG64), left where the rounds leave it.
    image : ndarray
        The density map (:func:`~hairvtk.groom.density_map.read_density_map`).
    density_map : str, default: "density_map"
        Its name, for the message.

    Returns
    -------
    list of (dict, int, ndarray)
        Each round's generator state, candidates and kept count of each block (int64).

    Raises
    ------
    ValueError
        The map keeps fewer than ``count`` candidates in :data:`MAX_ROUNDS` rounds.
    """
    from ..samplers import base_sampler, uniform_rows

    sampler, rounds, have = base_sampler(shape), [], 0
    size = max(count, 64)
    for _ in range(MAX_ROUNDS):  # rounds of candidates, each kept with the map's grey
        state = rng.bit_generator.state
        kept = np.array([len(_candidates(sampler, size, state, (begin, min(begin + CANDIDATE_BLOCK,
                                                                            size)), image)[0])
                         for begin in range(0, size, CANDIDATE_BLOCK)], np.int64)
        sampler.draw(size, rng, span=(0, 0))  # past the round's candidates and keep draws
        uniform_rows(rng, size, (0, 0))
        rounds.append((state, size, kept))
        have += int(kept.sum())
        if have >= count:
            return rounds
    raise ValueError(f"interpolate.count: the density map {density_map!r} leaves too few roots "
                     f"for {count} children")


def _mapped_roots(shape, count, rng, image, density_map):
    """The whole groom's ``count`` roots under the map, in rounds of all candidates at once."""
    from ..density_map import sample_density
    from ..samplers import sample_base

    pieces, have = [], 0
    for _ in range(MAX_ROUNDS):  # rounds of candidates, each kept with the map's grey
        points, normals, uv = sample_base(shape, max(count, 64), rng)
        keep = rng.random(len(points)) < sample_density(image, uv)
        pieces.append((points[keep], normals[keep], uv[keep]))
        have += int(keep.sum())
        if have >= count:
            break
    else:
        raise ValueError(f"interpolate.count: the density map {density_map!r} leaves too few roots "
                         f"for {count} children")
    return tuple(np.concatenate([p[i] for p in pieces])[:count] for i in range(3))


def _mapped_span(shape, rounds, image, chunk):
    """The kept candidates ``start .. stop - 1`` of ``rounds`` (:func:`map_counts`)."""
    from ..samplers import base_sampler

    sampler, (start, stop) = base_sampler(shape), chunk
    pieces, first, seen = [], None, 0
    for state, size, kept in rounds:  # over the (few) rounds
        for b, n_kept in enumerate(kept):  # over the round's blocks
            if n_kept and seen < stop and seen + n_kept > start:  # some of the chunk's roots
                first = seen if first is None else first
                block = (b * CANDIDATE_BLOCK, min((b + 1) * CANDIDATE_BLOCK, size))
                pieces.append(_candidates(sampler, size, state, block, image))
            seen += int(n_kept)
    rows = slice(start - first, stop - first)
    return tuple(np.concatenate([p[i] for p in pieces])[rows] for i in range(3))


def rotated(xyz, matrices, out=None):
    """Planar vectors ``(3, n, m)`` times each strand's matrix ``(n, 3, 3)``.

    ``out_d = sum_i x_i M[i, d]``, into ``out`` when given (not ``xyz`` itself).

    Parameters
    ----------
    xyz : (3, n, m) ndarray
        The vectors' coordinates, ``m`` of them for each of ``n`` strands.
    matrices : (n, 3, 3) ndarray
        Each strand's matrix (its root frame, :func:`frames`).
    out : (3, n, m) ndarray, optional
        Where the result is written.

    Returns
    -------
    (3, n, m) ndarray
        The rotated vectors (``out`` when given).
    """
    out = np.empty_like(xyz) if out is None else out
    term = np.empty_like(xyz[0])
    for d in range(3):  # over the coordinates
        np.multiply(xyz[0], matrices[:, 0, d, None], out=out[d])
        out[d] += np.multiply(xyz[1], matrices[:, 1, d, None], out=term)
        out[d] += np.multiply(xyz[2], matrices[:, 2, d, None], out=term)
    return out


@register
class Interpolate(Modifier):
    """Guides and children: ``count`` children rooted on the base, shaped by their nearest guides.

    The strands so far become guides. Each child is rooted area-uniform on
    the base (kept by the groom's ``density_map`` where there is one) and
    takes the shape of its ``neighbors`` nearest guides by root (nearest in
    3-D, a ``cKDTree``), weighted by inverse squared distance (Shepard), in
    each guide's root frame ``(t1, n, t2)``: a child's offsets from its root
    in its own frame are the weighted mean of its guides' offsets in
    theirs, so at every ``s`` it lies in the convex hull of its guides'
    shapes (in the root frames). Radius (and the strands' own colour and
    opacity) is the weighted mean; ``cluster_id``
    and any other curve attribute come from the nearest guide. With
    ``guide_group`` (a curve attribute, e.g. ``cluster_id``), a child only
    takes guides of its nearest guide's group, so partings stay apart.
    ``keep_guides`` keeps the guides in the groom (first).
    Guides and children are told apart in the curve attributes
    (:data:`~hairvtk.groom.curves.GUIDE` and the others): ``guide`` is 1 for
    a guide and 0 for a child; with ``keep_guides`` each child also has
    ``closest_guides`` ``(n, neighbors)`` (the strand index of each guide
    it follows, ``-1`` where a group has fewer) and ``guide_weights`` (the
    weights, summing to 1), what Unreal's groom import takes as
    ``groom_closest_guides`` and ``groom_guide_weights``. Without the guides
    in the groom the children name none.

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``count`` (int, default ``1000``): Children to grow.
        - ``neighbors`` (int, default ``4``): Guides each child follows.
        - ``keep_guides`` (bool, default ``False``): Keep the guides as strands too.
        - ``guide_group`` (str, default: none): Curve attribute that keeps groups of guides apart.
    """

    kind = "interpolate"
    PARAMS = {
        "count": Param("int", 1000, minimum=1, maximum=10**9, mappable=False,
                       doc="children to grow"),
        "neighbors": Param("int", 4, minimum=1, maximum=64, mappable=False,
                           doc="guides each child follows"),
        "keep_guides": Param("bool", False, doc="keep the guides as strands too"),
        "guide_group": Param("text", None, mappable=False,
                             doc="curve attribute that keeps groups of guides apart"),
    }
    main = "count"

    def memory(self, sizes):
        """What growing the children allocates, stated before it runs.

        Parameters
        ----------
        sizes : Sizes
            The guides.

        Returns
        -------
        sizes : Sizes
            The children (after the guides with ``keep_guides``): ``count`` strands
            of the guides' points, no longer than the longest guide (each is a
            weighted mean of its guides' shapes).
        n_bytes : int
            The plan (roots, guides, weights), the guides in their root frames,
            the new state (of the children, after the guides with
            ``keep_guides``), and the larger of the sampling of the roots and the
            children's root frames. The children are made block by block into the
            new state: a block's sums are the blocks' working space.
        """
        count, k = self.values["count"], max(1, min(self.values["neighbors"], sizes.n))
        # the guide flag, and the guides named and their weights (int32 and float32 each)
        children = sizes.replace(n=count, curve_bytes=sizes.curve_bytes + 1 + 8 * k)
        after = children.replace(n=count + (sizes.n if self.values["keep_guides"] else 0))
        plan = count * (8 * (3 + 3 + 2 + 1) + 16 * k)
        local = 3 * sizes.n * sizes.m * sizes.itemsize + sizes.n * 9 * (8 + sizes.itemsize)
        steps = [count * (ROOT_BYTES + 24 * k),  # the roots' samples, the k-nearest query
                 count * (9 * (8 + sizes.itemsize) + 96 + 8 * k)]  # the frames, the weights
        return after, plan + local + state_bytes(after) + max(steps)

    def apply(self, state, rng):
        """Grow the children from the strands as guides.

        Parameters
        ----------
        state : State
            The strands, every strand ``m`` points; the guides (with a base: ``state.shape``).
        rng : numpy.random.Generator
            This modifier's generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).

        Returns
        -------
        State
            A new state of the children (after the guides with ``keep_guides``);
            an animation's frames reuse the first frame's plan (``state.memo``).
        """
        if state.shape is None:
            raise ValueError(
                "interpolate: children need a base to grow on, got strands without one"
            )
        count, k = self.values["count"], min(self.values["neighbors"], state.n)
        if state.n == 0:
            raise ValueError("interpolate: there are no guides to interpolate")
        chunk = None if state.memo is None else state.memo.get(CHUNK)
        if chunk is not None:  # children start .. stop of the groom's count
            if self.values["keep_guides"]:
                raise ValueError("interpolate.keep_guides: the guides cannot be kept in a groom "
                                 "grown in chunks, got True")
            plan = self._plan(state, rng, count, k, chunk=chunk)
            out = self._follow(state, chunk[1] - chunk[0], k, *plan)
            out.span = (chunk[0], count)
            return out
        key = ("interpolate", state.memo_key)
        if state.memo is not None and key in state.memo:  # an animation's frame: the same plan
            plan = state.memo[key]
        else:
            plan = self._plan(state, rng, count, k)
            if state.memo is not None:
                state.memo[key] = plan
        roots, normals, uv, nearest, index, weights = plan
        return self._follow(state, count, k, roots, normals, uv, nearest, index, weights)

    def _plan(self, state, rng, count, k, chunk=None):
        """The children's roots, nearest guide, guides and weights (from the guides' roots only)."""
        density = None if state.params is None else state.params.density_map
        kept = None if chunk is None else state.memo.setdefault(
            ("interpolate-roots", state.memo_key), {})
        roots, normals, uv = child_roots(state.shape, count, rng, density, chunk=chunk, kept=kept)
        count = len(roots)
        guide_roots = state.roots
        tree = cKDTree(guide_roots)
        group_key = self.values["guide_group"]
        workers = modifier_threads()  # the same neighbours on any number of threads
        if group_key is None:
            dist, index = tree.query(roots, k=k, workers=workers)
            dist, index = np.reshape(dist, (count, k)), np.reshape(index, (count, k))
            nearest = index[:, 0]  # the k nearest, nearest first
        else:
            index = np.empty((count, k), np.int64)
            dist = np.empty((count, k))
            _, nearest = tree.query(roots, workers=workers)
            if group_key not in state.curve_data:
                raise ValueError(f"interpolate.guide_group must be a curve attribute "
                                 f"({', '.join(state.curve_data)}), got {group_key!r}")
            groups = np.asarray(state.curve_data[group_key])
            child_group = groups[nearest]
            for value in np.unique(child_group):  # over the (few) groups
                members = np.flatnonzero(groups == value)
                children = np.flatnonzero(child_group == value)
                kk = min(k, len(members))
                d, i = cKDTree(guide_roots[members]).query(roots[children], k=kk)
                d, i = np.reshape(d, (len(children), kk)), np.reshape(i, (len(children), kk))
                pad = k - kk  # fewer guides in the group: repeat the nearest with no weight
                dist[children] = np.pad(d, ((0, 0), (0, pad)), constant_values=np.inf)
                index[children] = members[np.pad(i, ((0, 0), (0, pad)), mode="edge")]
        scale = max(float(np.max(np.abs(guide_roots), initial=1.0)), 1e-300)
        weights = np.square(dist)  # 1 / (d^2 + (1e-9 scale)^2), in place
        weights += (1e-9 * scale) ** 2
        with np.errstate(divide="ignore"):
            np.divide(1.0, weights, out=weights)
        weights /= weights.sum(axis=1, keepdims=True)
        return roots, normals, uv, nearest, index, weights

    def _follow(self, state, count, k, roots, normals, uv, nearest, index, weights):
        """The children from the guides' shapes, by the plan's weights, block by block.

        Each block of children (:func:`~hairvtk.groom.modifiers.pool.each_block`) sums its
        guides' shapes in their root frames and turns the sum into its own frames, straight
        into the new state: no array of all children is made but the state itself, and a
        child's bits do not depend on its block or thread (the same operations, in the same
        order, on each of its values).
        """
        dtype, m = state.dtype, state.m
        keep = state.n if self.values["keep_guides"] else 0  # the guides first
        # offsets from the root in the guide's root frame (rows t1, n, t2), planar (3, n, m)
        guide_frames = frames(state.directions).astype(dtype)
        local = rotated(state.xyz, guide_frames.transpose(0, 2, 1))
        summing = weights.astype(dtype, copy=False)
        xyz = fresh_array((3, keep + count, m), dtype)  # on ordinary pages when large (_pages)
        radius = fresh_array((keep + count, m), dtype)
        point_data = {key: np.empty((len(v), keep + count, m), v.dtype)
                      for key, v in state.point_data.items()}
        if keep:
            xyz[:, :keep], radius[:keep] = state.xyz, state.radius
            for key, values in state.point_data.items():
                point_data[key][:, :keep] = values

        # what a child sums of its guides: their offsets in their root frames, their radius and
        # carried values, as rows of one array (one gather a neighbour for all of them)
        rows = np.concatenate([local, state.radius[None], *state.point_data.values()])

        def work(block):  # one block of children
            into = slice(keep + block.start, keep + block.stop)
            guides, w = index[block], summing[block]
            summed = np.zeros((len(rows), len(guides), m), dtype)
            for j in range(k):  # over the (few) neighbours
                summed += w[:, j, None] * rows.take(guides[:, j], axis=1)
            child_frames = frames(normals[block]).astype(dtype, copy=False)  # (c, 3, 3)
            rotated(summed[:3], child_frames, out=xyz[:, into])
            radius[into] = summed[3]
            row = 4
            for values in point_data.values():  # colour, opacity: as the radius
                values[:, into] = summed[row:row + len(values)]
                row += len(values)
        each_block(work, count, m)
        own = ("root", "direction", "root_uv", GUIDE, CLOSEST_GUIDES, GUIDE_WEIGHTS)
        curve_data = {key: np.asarray(value)[nearest] for key, value in state.curve_data.items()
                      if key not in own}
        curve_data.update(root=roots, direction=normals, root_uv=uv)
        curve_data[GUIDE] = np.zeros(count, np.int8)
        if keep:  # the children name their guides: strands 0 .. n - 1
            curve_data[CLOSEST_GUIDES] = np.where(weights > 0, index, -1).astype(np.int32)
            curve_data[GUIDE_WEIGHTS] = weights.astype(np.float32)
            guide_data = {GUIDE: np.ones(state.n, np.int8),
                          CLOSEST_GUIDES: np.full((state.n, k), -1, np.int32),
                          GUIDE_WEIGHTS: np.zeros((state.n, k), np.float32)}
            roots = np.concatenate([state.roots, roots])
            merged = {}
            for key, value in curve_data.items():
                guide_value = guide_data.get(key, state.curve_data.get(key))
                if guide_value is None and key == "root":
                    guide_value = state.roots
                if guide_value is None and key == "direction":
                    guide_value = state.directions
                if guide_value is not None:
                    merged[key] = np.concatenate([np.asarray(guide_value), value])
            curve_data = merged
        return State(np.asarray(roots, dtype=float), xyz, radius, curve_data,
                     shape=state.shape, dense=state.dense, params=state.params,
                     point_data=point_data)
