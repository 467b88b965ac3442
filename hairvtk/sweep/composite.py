"""One large groom drawn across Dask workers: chunks of strands composited by depth.

``hairvtk render GROOM --workers N|--scheduler ADDR`` (:func:`render_groom`):

1. **Chunks.** Each of ``K`` tasks makes its chunk on its worker: it grows the
   groom's curves (no tubes) from the parameters, or reads the file, and keeps
   strands ``[k n / K, (k + 1) n / K)``. A file is read in part where its
   format allows it (:func:`hairvtk.io.load_chunk`: the strand counts, then
   the chunk's strands alone). The chunk stays on the worker (a Dask
   future) for the tasks below; the client sends only the recipe (the
   parameters or the file's path) and the chunk's number. A groom of
   children is grown a span at a time: what its chunks need of the whole
   groom (a clump's sums, a density map's counts) is made once by one task
   (:func:`~hairvtk.sweep.chunk_tasks.make_shared`) and handed to every
   chunk's task, so no worker grows a child outside its chunk.
2. **What is global, computed once.** Each chunk sends back its spines' bounds,
   its radii (as values and counts), and the strands the framing camera looks
   at (every ``n // 20000``-th). The client makes the framing camera and the
   occlusion's density grid from them (:func:`hairvtk.view.occlusion.density_layout`),
   each chunk bins its strands' length on that grid
   (:func:`hairvtk.view.occlusion.length_grid`), and the client sums the grids and
   blurs them once (:func:`hairvtk.view.occlusion.finish_density`): the density is
   sent to every worker once. The colour table is the whole groom's
   (its strand count and seed), each worker taking its chunk's rows.
3. **Drawing.** Each chunk is drawn off-screen (VTK, no anti-aliasing) at the
   full camera with one clipping range for all, and sends back its picture and
   its depth; the client keeps the nearest chunk's colour at every pixel. With
   anti-aliasing the chunks are drawn in the frame VTK's SSAA pass draws the
   picture in (:func:`hairvtk.view.pictures.ssaa_size`), composited there, and
   the composite goes through that pass (:func:`hairvtk.view.pictures.ssaa_filter`):
   the filter one process's picture goes through. With ``lod="lines"`` every
   chunk's ribbons are the whole groom's width
   (:func:`~hairvtk.sweep.chunk_tasks.chunk_widths`). A worker draws its chunk
   in batches of at most :data:`~hairvtk.sweep.chunk_tasks.DRAW_POINTS` drawn
   points, composited by depth there, so its drawing memory is a batch's. The
   tasks a chunk runs are in :mod:`hairvtk.sweep.chunk_tasks`.
4. **A lost worker.** Every task is retried once elsewhere, and what is shared
   (the sums, the density) are tasks' results, made again if their worker dies;
   a task lost twice is :class:`ChunksLostError`, one line.

For Mitsuba (:func:`hairvtk.sweep.samples.render_groom_samples`) the samples are split instead:
each worker path-traces the whole groom with its share of the samples and its
own seeds, and the client averages the linear pictures: equal to one render
in expectation (``scripts/bench_farm.py`` reports the noise against one
render with as many samples).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .chunk_tasks import (
    chunk_grid,
    chunk_summary,
    chunk_widths,
    draw_chunk,
    make_chunk,
    make_shared,
)
from .farm import FarmError


@dataclasses.dataclass(frozen=True)
class GroomRecipe:
    """How a worker makes the groom: ``params`` (HairParams as a dict), or ``path`` and ``load``.

    What the client sends each chunk task instead of the groom: a few hundred bytes.

    Parameters
    ----------
    params : dict or None, default: None
        :meth:`hairvtk.HairParams.to_dict` of the parameters to grow the groom
        from; None for a file.
    path : str or None, default: None
        The groom file to read (when ``params`` is None).
    load : dict, default: {}
        Keyword arguments of :func:`hairvtk.load` for ``path``.
    modifiers : tuple of dict or Modifier, default: ()
        The modifier stack applied to the file's groom, in order
        (:func:`hairvtk.groom.modifiers.modify`).

    """

    params: dict | None = None
    path: str | None = None
    load: dict = dataclasses.field(default_factory=dict)
    modifiers: tuple = ()

    def groom(self):
        """The whole groom's curves (not tessellated).

        Returns
        -------
        hairvtk.Groom
            Grown from ``params`` (``tessellate=False``), or loaded from ``path``
            with ``load`` and then ``modifiers`` applied.
        """
        if self.params is not None:
            from ..groom import HairParams, grow

            return grow(HairParams.from_dict(self.params), tessellate=False, progress=False)
        from ..io.load import load

        groom = load(self.path, **self.load)
        if self.modifiers:
            from ..groom.modifiers import modify

            groom = modify(groom, list(self.modifiers))
        return groom


    def _children(self):
        """``(params, n)`` when the groom is its guides' children, else None."""
        if self.params is None:
            return None
        from ..groom import HairParams
        from ..groom.chunks import chunked_count

        params = HairParams.from_dict(self.params)
        try:
            return params, chunked_count(params)
        except ValueError:
            return None

    def shared(self, n_chunks: int):
        """What every chunk needs of the whole groom, made once.

        :func:`~hairvtk.groom.chunk_globals`: a clump's sums of its clusters and
        a density map's counts of the candidate roots, in one pass over the groom,
        ``n / n_chunks`` children at a time, so the task that makes them holds a
        chunk, not the groom.

        Parameters
        ----------
        n_chunks : int
            Chunks the groom is split into (the pass's chunk is one of them).

        Returns
        -------
        dict or None
            For :meth:`span`; None when the groom is not its guides' children.
        """
        children = self._children()
        if children is None:
            return None
        from ..groom.chunks import chunk_globals

        params, n = children
        return chunk_globals(params, chunk=max(1, -(-n // n_chunks)))

    def span(self, k: int, n_chunks: int, shared=None):
        """Chunk ``k`` of ``n_chunks`` grown alone, when the groom is the children of guides.

        The worker then holds its chunk's strands, not the groom's: the same strands,
        bit for bit, as the whole groom's (:func:`hairvtk.groom.grow_chunks`). With
        ``shared`` it grows no child outside its chunk.

        Parameters
        ----------
        k : int
            The chunk's number, ``0 <= k < n_chunks``.
        n_chunks : int
            Chunks the groom is split into.
        shared : dict, optional
            What every chunk needs of the whole groom (:meth:`shared`), made once;
            default: made here (a pass over the groom where the stack has a clump).

        Returns
        -------
        dict or None
            As :func:`~hairvtk.sweep.chunk_tasks.make_chunk`; None for a file, for a
            stack that cannot be grown in chunks (see
            :func:`~hairvtk.groom.grow_chunks`) and for an empty chunk.
        """
        children = self._children()
        if children is None:
            return None
        from ..groom import grow_chunks

        params, n = children
        start, stop = k * n // n_chunks, (k + 1) * n // n_chunks
        if start == stop:
            return None
        ((_, groom),) = grow_chunks(params, chunk=stop - start, span=(start, stop),
                                    shared=shared)
        return {"groom": groom, "start": start, "stop": stop, "n": n}


# ---------------------------------------------------------------- the client side


class ChunksLostError(RuntimeError):
    """The cluster lost a chunk's task for good: its worker died twice (out of memory?)."""


def _given(value):
    return value


def _gather(client, futures):
    """``client.gather(futures)``; a task lost with its workers is :class:`ChunksLostError`."""
    from .farm import lost_by_cluster

    try:
        return client.gather(futures)
    except Exception as error:
        if not lost_by_cluster(error):
            raise
        try:
            detail = f": {str(error).splitlines()[0]}" if str(error) else ""
        except Exception:  # noqa: BLE001 - Dask's errors can fail to print
            detail = ""
        raise ChunksLostError(f"the cluster lost a chunk's task ({type(error).__name__}{detail}); "
                              f"a worker died under it twice, often for memory: give the "
                              f"workers more memory") from None


def _median(radii, counts) -> float:
    """The median of values given as sorted unique ``radii`` and their ``counts``."""
    order = np.argsort(radii, kind="stable")
    radii, counts = np.asarray(radii)[order], np.asarray(counts)[order]
    total = int(counts.sum())
    ends = np.cumsum(counts)

    def at(i):
        return float(radii[np.searchsorted(ends, i, side="right")])

    return at(total // 2) if total % 2 else 0.5 * (at(total // 2 - 1) + at(total // 2))


def _clip(low, high, view, base_points=None, radius=0.0) -> tuple:
    """Near and far clipping distances around the bounds for ``view`` (the same for every chunk)."""
    corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1])
                        for z in (low[2], high[2])], dtype=float)
    if base_points is not None and len(base_points):
        corners = np.concatenate([corners, np.asarray(base_points, dtype=float)])
    _, _, forward = view.axes()
    depth = (corners - np.asarray(view.position, dtype=float)) @ forward
    extent = float(np.linalg.norm(high - low)) + 2 * radius
    far = float(depth.max()) + 2 * radius + 1e-3 * extent
    near = max(float(depth.min()) - 2 * radius - 1e-3 * extent, 1e-3 * far)
    return near, far


@dataclasses.dataclass
class CompositeReport:
    """What :func:`render_groom` did: the picture, the chunks, the bytes sent.

    Parameters
    ----------
    image : (height, width, 3) ndarray of uint8
        The composited picture.
    n_chunks : int
        Chunks the groom was drawn in.
    n_strands : int
        Strands of the whole groom.
    task_bytes : list of int
        Bytes the client sent each chunk (pickled recipe, job, clipping range, grid).
    shared_bytes : int
        Bytes of the density sent once to every worker (pickled).
    chunk_strand_bytes : list of int
        Bytes of each chunk's strand points (float64), which stay on the workers.
    """

    image: np.ndarray
    n_chunks: int
    n_strands: int
    task_bytes: list
    shared_bytes: int
    chunk_strand_bytes: list


def composite(pictures) -> np.ndarray:
    """The nearest of ``pictures`` ``[(rgb, distance), ...]`` at every pixel, ``(h, w, 3)``.

    Parameters
    ----------
    pictures : list of tuple
        ``(rgb, distance)`` pairs (:func:`~hairvtk.sweep.chunk_tasks.draw_chunk`):
        ``(h, w, 3)`` colours and ``(h, w)`` distances, all of one size.

    Returns
    -------
    (h, w, 3) ndarray
        At every pixel, the colour of the picture with the smallest distance
        (the first on ties).
    """
    depths = np.stack([d for _, d in pictures])
    nearest = np.argmin(depths, axis=0)
    colors = np.stack([c for c, _ in pictures])
    return np.take_along_axis(colors, nearest[None, :, :, None], axis=0)[0]


def render_groom(recipe: GroomRecipe, *, client, n_chunks: int | None = None,
                 window_size=(1024, 768), look=None, camera=None, lod: str = "auto",
                 anti_aliasing: bool = True, show_base: bool = True) -> CompositeReport:
    """Draw the groom of ``recipe`` (VTK) in ``n_chunks`` chunks on ``client``'s workers.

    Parameters
    ----------
    recipe : GroomRecipe
    client : distributed.Client
    n_chunks : int, optional
        Default: one per worker thread.
    window_size, look, camera, lod, show_base
        As :func:`hairvtk.view.render`.
    anti_aliasing : bool, default: True
        Chunks drawn in VTK's SSAA frame (:func:`hairvtk.view.pictures.ssaa_size`),
        composited there and filtered down by VTK's SSAA pass
        (:func:`hairvtk.view.pictures.ssaa_filter`), as one process's picture is.

    Returns
    -------
    CompositeReport

    Raises
    ------
    ChunksLostError
        A task was lost with its worker twice (a worker out of memory, most often).
    """
    import pickle

    from ..groom.model import Groom
    from ..view.camera import resolve_camera
    from ..view.look import as_look, groom_look
    from ..view.occlusion import density_layout, finish_density
    from .farm import FrameJob, cluster_threads

    look = as_look(look)
    if n_chunks is None:
        n_chunks = cluster_threads(client)
    if isinstance(n_chunks, bool) or not isinstance(n_chunks, int) or n_chunks < 1:
        raise FarmError(f"n_chunks must be an integer >= 1, got {n_chunks!r}")
    # a clump's sums (and a density map's counts) made once, on one worker, for every chunk
    sums = client.submit(make_shared, recipe, n_chunks, pure=False, retries=1)
    chunks = [client.submit(make_chunk, recipe, k, n_chunks, sums, pure=False, retries=1)
              for k in range(n_chunks)]
    task_bytes = [len(pickle.dumps((recipe, k, n_chunks))) for k in range(n_chunks)]
    summaries = _gather(client, [client.submit(chunk_summary, c, look, pure=False, retries=1)
                               for c in chunks])
    if any(s["own"] for s in summaries):
        raise FarmError("a groom with colours or opacity of its own per point is drawn in one "
                        "process (hairvtk render without --workers)")
    n = summaries[0]["n"]
    template = summaries[0]["template"]
    drawn = [s for s in summaries if s["low"] is not None]
    if not drawn:
        raise FarmError("the groom has no strands to draw")
    low = np.min([s["low"] for s in drawn], axis=0)
    high = np.max([s["high"] for s in drawn], axis=0)
    radius = _median(np.concatenate([s["radii"] for s in drawn]),
                     np.concatenate([s["counts"] for s in drawn]))
    from ..groom.curves import Curves

    pieces = [s["framing"] for s in summaries if s["framing"].n_curves]
    framing_curves = Curves.from_counts(
        np.concatenate([c.points for c in pieces]), np.concatenate([c.counts for c in pieces]),
        point_data={k: np.concatenate([c.point_data[k] for c in pieces])
                    for k in pieces[0].point_data},
        curve_data={k: np.concatenate([c.curve_data[k] for c in pieces])
                    for k in pieces[0].curve_data})
    framing = Groom(framing_curves, through_points=template.through_points, base=template.shape,
                    params=template.params, samples_along=template.samples_along,
                    samples_around=template.samples_around, rings=template.rings,
                    metadata=template.metadata)
    from .._checks import check_choice
    from ..mesh.camera import check_window_size

    window_size = check_window_size(window_size)
    lod = check_choice(lod, "lod", ("full", "auto", "lines"))
    view = resolve_camera(framing, camera, window_size)
    layout = density_layout(low, high, radius)
    used = groom_look(look, framing)
    density = None
    if used.shading == "hair" and used.occlusion == "groom":
        grids = _gather(client, [client.submit(chunk_grid, c, layout, pure=False, retries=1)
                               for c in chunks])
        density = finish_density(np.sum(grids, axis=0), layout)
    base_points = template.shape.points if template.shape is not None and show_base else None
    clip = _clip(low, high, view, base_points, radius)
    job = FrameJob("vtk", window_size, look, view, lod, bool(anti_aliasing), show_base=show_base)
    # a task's result, not scattered data: Dask makes it again if its worker is lost
    shared = (client.submit(_given, density, pure=False, retries=1)
              if density is not None else None)
    shared_bytes = len(pickle.dumps(density))
    width = None
    if lod == "lines":  # the whole groom's median width, as one process draws it
        from ..mesh.lod_plan import median_width

        width = median_width(_gather(client, [
            client.submit(chunk_widths, c, view, window_size, pure=False, retries=1)
            for c in chunks]))
    pictures = _gather(client, [client.submit(draw_chunk, c, shared, job, clip, width,
                                            pure=False, retries=1) for c in chunks])
    task_bytes = [b + len(pickle.dumps((job, clip, width))) + len(pickle.dumps(layout))
                  + (len(pickle.dumps((view, window_size))) if width is not None else 0)
                  for b in task_bytes]
    image = composite(pictures)
    if anti_aliasing:
        from ..view.pictures import ssaa_filter

        image = ssaa_filter(image, window_size)
    strand_bytes = [s["n_points"] * 3 * 8 for s in summaries]  # float64 points
    client.cancel([sums, *chunks] + ([shared] if shared is not None else []))
    return CompositeReport(image, n_chunks, n, task_bytes, shared_bytes, strand_bytes)
