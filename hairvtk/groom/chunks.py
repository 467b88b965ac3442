"""A groom's children grown chunk by chunk: film-scale fur in bounded memory.

A groom whose stack starts with ``interpolate`` is its guides' children.
:func:`grow_chunks` grows them ``chunk`` at a time, each chunk a
:class:`~hairvtk.Groom` of the children ``start .. stop - 1``, so what is held
grows with the chunk, not with the groom. A chunk's children are the very
children of the groom grown whole, bit for bit, whatever the chunk size:

- every draw is the whole groom's, made for the chunk's strands alone: the
  children's roots (:func:`~hairvtk.groom.samplers.uniform_rows` skips the other
  children's draws) and every modifier's draws
  (:func:`~hairvtk.groom.modifiers.state.strand_random`);
- what a chunk needs of the whole groom is made once, by
  :func:`chunk_globals`, and handed to every chunk (``shared``), a few
  arrays the size of the guides, not of the groom:

  - a ``clump`` pulls towards each cluster's mean, which is the whole groom's:
    one pass over the groom, up to the clump, a chunk at a time (cut at
    :data:`~hairvtk.groom.modifiers.clump.SUM_BLOCK`), sums each cluster block by
    block in the groom's order (:func:`~hairvtk.groom.modifiers.clump.cluster_sums`),
    as the whole groom does;
  - under a density map, child ``i`` is the ``i``-th candidate root the map
    keeps, so a chunk's roots depend on the candidates before them: one pass
    counts what each block of candidates keeps
    (:func:`~hairvtk.groom.modifiers.interpolate.map_counts`, 8 bytes a
    block of 65,536), and a chunk draws only the blocks that hold its roots;
- ``frizz`` (its kinks are drawn for all strands at once) and
  ``interpolate:keep_guides`` are refused in chunks.

:func:`hairvtk.io.stream.write_chunked` writes the chunks to one ``.usdc`` or
``.abc`` file as they are made (``hairvtk export ... --chunk N``); in
``hairvtk render GROOM --workers N`` one task makes :func:`chunk_globals` and
every worker grows its own span with them
(:meth:`hairvtk.sweep.composite.GroomRecipe.span`).
"""

from __future__ import annotations

from .memory import Step, check_steps
from .model import Groom

__all__ = ["chunk_globals", "chunk_memory", "chunk_spans", "chunked_count", "grow_chunks"]

#: The keys of a stack's ``memo`` that hold what every chunk needs of the whole groom
#: (:func:`chunk_globals`): the clumps' sums, the density map's counts.
GLOBAL_KEYS = ("clump-means", "interpolate-roots")


def _stack(params):
    """The stack's modifiers, checked for chunks: ``(modifiers, count)``."""
    from .modifiers import Modifier

    stack = [Modifier.from_dict(m, name=f"modifiers[{i}]")
             for i, m in enumerate(params.modifiers)]
    if not stack or stack[0].kind != "interpolate":
        kinds = ", ".join(m.kind for m in stack) or "none"
        raise ValueError(f"chunk: a groom is grown in chunks as the children of its guides, so "
                         f"its first modifier must be interpolate, got {kinds}")
    if stack[0].values["keep_guides"]:
        raise ValueError("modifiers[0].keep_guides: the guides cannot be kept in a groom grown "
                         "in chunks, got True")
    for i, modifier in enumerate(stack):
        if modifier.kind == "frizz":
            raise ValueError(f"modifiers[{i}]: frizz cannot be grown in chunks (its kinks are "
                             f"drawn for the whole groom at once); export the groom whole")
    return stack, int(stack[0].values["count"])


def chunked_count(params) -> int:
    """The strands of a groom grown in chunks: its ``interpolate``'s count.

    Parameters
    ----------
    params : HairParams

    Returns
    -------
    int

    Raises
    ------
    ValueError
        The stack cannot be grown in chunks (its first modifier is not
        ``interpolate``; ``frizz``; ``keep_guides``).
    """
    return _stack(params)[1]


def chunk_spans(count: int, chunk: int, *, align: int = 1) -> list:
    """The chunks ``(start, stop)`` of ``count`` children, ``chunk`` a chunk.

    Parameters
    ----------
    count : int
        The children.
    chunk : int
        Children a chunk (the last may have fewer).
    align : int, default: 1
        Round ``chunk`` up to a multiple of this.

    Returns
    -------
    list of (int, int)
    """
    if chunk < 1:
        raise ValueError(f"chunk must be at least 1 strand, got {chunk}")
    step = -(-chunk // align) * align
    return [(start, min(start + step, count)) for start in range(0, count, step)]


def _aligned(chunk: int) -> int:
    """The chunk of the clumps' pass: ``chunk`` rounded up to the clumps' sum blocks."""
    from .modifiers.clump import SUM_BLOCK

    return -(-chunk // SUM_BLOCK) * SUM_BLOCK


def chunk_memory(params, chunk: int, *, output: str = "curves", guides=None,
                 shape=None) -> list:
    """What every step of growing (and writing) one chunk holds, before any runs.

    The stack's steps (:func:`~hairvtk.groom.modifiers.stack_memory`) with
    ``interpolate`` making one chunk of children (rounded up to the clumps'
    sum blocks where the stack has a clump). Nothing is kept for the other
    children: a chunk draws its own roots alone.

    Parameters
    ----------
    params : HairParams
        The groom; its stack starts with ``interpolate``.
    chunk : int
        Children a chunk.
    output : str, default: "curves"
        What a chunk is made into (a curve file's suffix: its writer's arrays).
    guides, shape : optional
        The guides and base (:func:`~hairvtk.groom.growing.grow_guides`), if grown.

    Returns
    -------
    list of Step
    """
    from .growing import grow_guides
    from .modifiers import stack_memory

    stack, count = _stack(params)
    if guides is None:
        guides, shape = grow_guides(params, shape=shape)
    size = min(count, _aligned(chunk) if any(m.kind == "clump" for m in stack) else chunk)
    first = {"type": "interpolate", **stack[0].values, "count": size}
    steps = stack_memory(guides, params, modifiers=[first, *stack[1:]], shape=shape,
                         output=output)
    return [Step(f"{step.what}, in chunks of {size} of {count} strands", step.n_bytes,
                 step.lower + ("--chunk",)) for step in steps]


class _Growth:
    """A groom's children ready to be grown in chunks: the guides, the memo, the checks.

    Parameters
    ----------
    params : HairParams
    chunk : int
        Children a chunk (checked against the memory guard).
    shape, output, max_memory
        As :func:`grow_chunks`.
    """

    def __init__(self, params, chunk, *, shape, output, max_memory):
        from .growing import grow_guides
        from .memory import check_memory

        self.params = params
        self.stack, self.count = _stack(params)
        check_memory(params, output=output)
        self.guides, self.shape = grow_guides(params, shape=shape)
        limit = params.max_memory if max_memory is None else max_memory
        check_steps(chunk_memory(params, chunk, output=output, guides=self.guides,
                                 shape=self.shape), limit=limit)
        self.memo, self.output = {}, output
        # the points along every strand are the whole stack's, in every pass
        _points_along(self.guides, params, self.shape, self.stack, self.memo)

    def run(self, span, modifiers):
        """The stack on the children ``span``: ``(strands, samples_along)``.

        Parameters
        ----------
        span : (int, int)
            The children ``start .. stop - 1``.
        modifiers : list of Modifier
            The stack, or its first part.

        Returns
        -------
        strands : Curves
        samples_along : int
        """
        from .modifiers import apply_modifiers
        from .modifiers.interpolate import CHUNK

        self.memo[CHUNK] = span
        return apply_modifiers(self.guides, self.params, shape=self.shape, modifiers=modifiers,
                               memo=self.memo, output=self.output,
                               max_memory=float("inf"))  # the chunk was checked, not the groom

    def gather(self, chunk: int) -> dict:
        """Make what every chunk needs of the whole groom (:func:`chunk_globals`), into the memo.

        Parameters
        ----------
        chunk : int
            Children a chunk of the clumps' pass (rounded up to their sum blocks).

        Returns
        -------
        dict
            The memo's entries of :data:`GLOBAL_KEYS`.
        """
        clumps = [j for j, modifier in enumerate(self.stack) if modifier.kind == "clump"]
        if self.params.density_map is None and not clumps:
            return {}
        for j in clumps:
            sums = self.memo[("clump-sums", j)] = {}
            for part in chunk_spans(self.count, _aligned(chunk)):  # over the groom, to the clump
                self.run(part, self.stack[:j + 1])
            del self.memo[("clump-sums", j)]
            self.memo[("clump-means", j)] = sums
        if self.params.density_map is not None and not clumps:  # the map's counts, alone
            self.run((0, 1), self.stack[:1])
        return {key: value for key, value in self.memo.items()  # (no map: its entry is empty)
                if isinstance(key, tuple) and key[0] in GLOBAL_KEYS and value}


def chunk_globals(params, *, chunk: int, shape=None, max_memory: float | None = None) -> dict:
    """What every chunk of a groom of children needs of the whole groom, made once.

    Each ``clump``'s sums of its clusters (one pass over the groom up to the
    clump, ``chunk`` children at a time, summed block by block in the groom's
    order, so the same sums for any ``chunk``), and under a density map the
    counts of the candidate roots it keeps
    (:func:`~hairvtk.groom.modifiers.interpolate.map_counts`). Its size is the
    guides' (a clump: each cluster's mean shape in float64), not the groom's;
    handed to :func:`grow_chunks` as ``shared``, a chunk is grown alone.

    Parameters
    ----------
    params : HairParams
        The groom; its stack starts with ``interpolate``.
    chunk : int
        Children a chunk of the pass (what it holds at once).
    shape : Shape, optional
        A mesh-file base, read.
    max_memory : float, optional
        The guard's limit, checked against one chunk.

    Returns
    -------
    dict
        Opaque to the caller, for ``grow_chunks(..., shared=)`` of the same
        parameters; only the parameters when the stack has no clump and the
        groom no density map (nothing is grown then).

    Raises
    ------
    MemoryLimitError
        One chunk would take more than the limit.
    ValueError
        The stack cannot be grown in chunks.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import HairParams, grow
    >>> params = HairParams(clusters=4, strands_per_cluster=5, parts=4, modifiers=[
    ...     {"type": "interpolate", "count": 50}, {"type": "clump", "tightness": 0.8}])
    >>> shared = chunk_globals(params, chunk=20)
    >>> ((_, part),) = grow_chunks(params, chunk=10, span=(20, 30), shared=shared)
    >>> whole = grow(params, output="curves").strands
    >>> m = whole.uniform_count()  # points a strand
    >>> bool((part.strands.points == whole.points[20 * m:30 * m]).all())
    True
    """
    stack, _ = _stack(params)
    shared = {"params": params.to_dict()}  # what they were made for
    if params.density_map is None and not any(m.kind == "clump" for m in stack):
        return shared
    growth = _Growth(params, chunk, shape=shape, output="curves", max_memory=max_memory)
    return {**shared, **growth.gather(chunk)}


def grow_chunks(params, *, chunk: int, shape=None, output: str = "curves",
                max_memory: float | None = None, before=None, span=None, shared=None):
    """The children of a groom, grown and handed out one chunk at a time.

    Parameters
    ----------
    params : HairParams
        The groom; its stack starts with ``interpolate`` (its ``count`` the
        groom's strands).
    chunk : int
        Children a chunk (the last may have fewer).
    shape : Shape, optional
        A mesh-file base, read.
    output : str, default: "curves"
        What the caller makes of each chunk, for the memory guard (a curve
        file's suffix).
    max_memory : float, optional
        The guard's limit (default ``params.max_memory``, else half the
        available memory), checked against one chunk (:func:`chunk_memory`)
        before anything is grown.
    before : callable, optional
        ``before(n_strands, n_points)``, the groom's strands and the points
        along each, once the guides are grown and the chunk checked, before
        any child is (a writer checks its disk).
    span : (int, int), optional
        Only the children ``start .. stop - 1``, as one chunk (a worker's share
        of a groom split between workers); ``chunk`` is then its size.
    shared : dict, optional
        What the chunks need of the whole groom (:func:`chunk_globals` of the
        same parameters, else ``ValueError``), made once elsewhere: then no child
        outside the chunks is grown. Default: made here first (a pass over the
        groom where the stack has a clump).

    Yields
    ------
    start : int
        The chunk's first strand in the groom.
    groom : Groom
        Strands ``start .. start + n - 1`` of the groom grown whole, its curves
        only (not tessellated).

    Raises
    ------
    MemoryLimitError
        One chunk would take more than the limit.
    ValueError
        The stack cannot be grown in chunks (its first modifier is not
        ``interpolate``; ``frizz``; ``keep_guides``); ``shared`` was made for
        other parameters.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import HairParams, grow
    >>> params = HairParams(clusters=4, strands_per_cluster=5, parts=4, modifiers=[
    ...     {"type": "interpolate", "count": 50}, {"type": "clump", "tightness": 0.8}])
    >>> parts = [groom.strands.points for _, groom in grow_chunks(params, chunk=20)]
    >>> whole = grow(params, output="curves").strands.points
    >>> bool((np.concatenate(parts) == whole).all())
    True
    """
    growth = _Growth(params, chunk, shape=shape, output=output, max_memory=max_memory)
    count = growth.count
    if before is not None:
        before(count, growth.memo["points_along"])
    if shared is None:
        growth.gather(chunk)
    else:
        if shared.get("params") != params.to_dict():
            raise ValueError("shared: what the chunks share was made for other parameters "
                             "(chunk_globals of the same params)")
        growth.memo.update({key: value for key, value in shared.items() if key != "params"})
    spans = chunk_spans(count, chunk) if span is None else [_check_span(span, count)]
    for start, stop in spans:  # over the chunks, in order
        strands, samples_along = growth.run((start, stop), growth.stack)
        yield start, Groom(strands, through_points=False, base=growth.shape, params=params,
                           samples_along=samples_along, samples_around=params.samples_around,
                           rings=params.rings)


def _check_span(span, count: int):
    """``span`` as ``(start, stop)`` within the ``count`` children, or ``ValueError``."""
    start, stop = (int(v) for v in span)
    if not 0 <= start < stop <= count:
        raise ValueError(f"span must be (start, stop) with 0 <= start < stop <= {count}, "
                         f"got {tuple(span)!r}")
    return start, stop


def _points_along(guides, params, shape, stack, memo) -> None:
    """Put the whole stack's points along a strand in ``memo`` (every pass makes as many)."""
    from .modifiers.stack import _plan

    _plan(guides, params, modifiers=stack, shape=shape, through_points=False,
          samples_along=None, samples_around=None, length_scale=None, first_index=0,
          output="curves", held=0, memo=memo)

