"""The tasks a chunk of a large groom runs on its worker (:mod:`hairvtk.sweep.composite`).

:func:`make_chunk` makes chunk ``k`` of ``K`` (grown as a span, read in part
from a file, or sliced from the whole groom), and the chunk stays on its
worker for the tasks after it: :func:`chunk_summary` (bounds, radii, the
framing's strands), :func:`chunk_grid` (its share of the occlusion's
density), :func:`chunk_widths` (its share of the ``lines`` width) and
:func:`draw_chunk` (its picture and depth at the full camera). The worker
keeps the chunk's curves only: what a task derives from them (spines,
tangents, meshes) is made a batch of :data:`DRAW_POINTS` at a time and goes
with the task.
"""

from __future__ import annotations

import weakref

import numpy as np


def subset(groom, start: int, stop: int):
    """Strands ``start .. stop - 1`` of ``groom`` as a groom (the same base and parameters).

    Parameters
    ----------
    groom : hairvtk.Groom
        The whole groom.
    start : int
        The first strand kept.
    stop : int
        One past the last strand kept (``start == stop``: no strands, the rest kept).

    Returns
    -------
    hairvtk.Groom
        The strands with ``groom``'s through points, base, parameters, samples
        along and around, rings and metadata; all of them (``0, n_strands``) share
        ``groom``'s curves, not its cached spines and tangents.
    """
    from ..groom.model import Groom

    whole = start == 0 and stop == groom.n_strands
    strands = groom.strands if whole else groom.strands.subset(np.arange(start, stop))
    return Groom(strands, through_points=groom.through_points, base=groom.shape,
                 params=groom.params, samples_along=groom.samples_along,
                 samples_around=groom.samples_around, rings=groom.rings,
                 metadata=groom.metadata)


def _unkept(chunk: dict):
    """The chunk's groom for one task: its curves, with spines and tangents of its own.

    What a task derives from the curves (spines, tangents: several times the curves' bytes)
    goes with the task; the worker keeps only the chunk's curves between tasks.
    """
    groom = chunk["groom"]
    return subset(groom, 0, groom.n_strands)


def _reads_in_part(recipe) -> bool:
    """A file a chunk reads alone: in a format read in part, no modifiers, no named base.

    A stack works on the whole groom, and a named base is fitted to all the roots.
    """
    from pathlib import Path

    from ..groom.params import BASES
    from ..io.load import SPAN_SUFFIXES

    return (recipe.path is not None and not recipe.modifiers
            and Path(recipe.path).suffix.lower() in SPAN_SUFFIXES
            and recipe.load.get("base") not in BASES)


def make_shared(recipe, n_chunks: int):
    """Task: what every chunk needs of the whole groom, made once.

    :meth:`hairvtk.sweep.composite.GroomRecipe.shared` on the worker.

    Parameters
    ----------
    recipe : hairvtk.sweep.GroomRecipe
        How to make the groom (one BLAS thread).
    n_chunks : int
        Chunks the groom is split into.

    Returns
    -------
    dict or None
        For :func:`make_chunk`'s ``shared``.
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        return recipe.shared(n_chunks)


def make_chunk(recipe, k: int, n_chunks: int, shared=None) -> dict:
    """Task: chunk ``k`` of ``n_chunks``: ``{"groom", "start", "stop", "n"}``.

    Parameters
    ----------
    recipe : hairvtk.sweep.GroomRecipe
        How to make the whole groom (made on the worker, one BLAS thread).
    k : int
        The chunk's number, ``0 <= k < n_chunks``.
    n_chunks : int
        Chunks the groom is split into.
    shared : dict, optional
        What every chunk needs of the whole groom (:func:`make_shared`), made once.

    Returns
    -------
    dict
        ``groom``: strands ``[k n / n_chunks, (k + 1) n / n_chunks)`` (grown alone,
        :meth:`hairvtk.sweep.composite.GroomRecipe.span`; read alone,
        :func:`hairvtk.io.load_chunk`; else the whole groom's :func:`subset`);
        ``start`` and ``stop``: those bounds; ``n``: the whole groom's strand count.
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        grown = recipe.span(k, n_chunks, shared)
        if grown is not None:
            return grown
        if _reads_in_part(recipe):  # the file's counts, then its chunk alone, bit for bit
            from ..io.load import load_chunk

            groom, start, stop, n = load_chunk(recipe.path, k, n_chunks, **recipe.load)
            return {"groom": groom, "start": start, "stop": stop, "n": n}
        groom = recipe.groom()
        n = groom.n_strands
        start, stop = k * n // n_chunks, (k + 1) * n // n_chunks
        chunk = subset(groom, start, stop)
    del groom
    return {"groom": chunk, "start": start, "stop": stop, "n": n}


def chunk_summary(chunk: dict, look) -> dict:
    """Task: what the global things need of a chunk (bounds, radii, the framing's strands).

    Parameters
    ----------
    chunk : dict
        A chunk (:func:`make_chunk`).
    look : hairvtk.view.look.Look
        The look (to tell whether the groom has colours or opacity of its own).

    Returns
    -------
    dict
        ``start``, ``stop``, ``n``; ``own`` (bool: colours or opacity per point of its
        own); ``n_points``; ``low`` and ``high`` (``(3,)`` ndarrays, the spines' bounds,
        None without strands); ``radii`` and ``counts`` (the spine radii's unique values
        and how many of each); ``framing`` (:class:`hairvtk.groom.Curves`, every
        ``n // 20000``-th strand of the whole groom that falls in the chunk); and for
        the first chunk ``template`` (the groom without strands: base, parameters,
        detail).
    """
    from ..view.groom_colors import has_own_values
    from ..view.look import groom_look

    groom, start = _unkept(chunk), chunk["start"]
    out = {"start": start, "stop": chunk["stop"], "n": chunk["n"], "own": False,
           "n_points": int(groom.strands.n_points),
           "low": None, "high": None, "radii": np.zeros(0), "counts": np.zeros(0, np.int64)}
    if groom.n_strands:
        out["own"] = has_own_values(groom, groom_look(look, groom))
        lows, highs, radii, counts = [], [], [], []
        for _, batch in _batches(groom, "auto"):  # the spines of a batch at a time
            points = np.asarray(batch.spines, dtype=float).reshape(-1, 3)
            lows.append(points.min(axis=0))
            highs.append(points.max(axis=0))
            values, n = np.unique(np.asarray(batch.spine_radius), return_counts=True)
            radii.append(values)
            counts.append(n)
        out["low"], out["high"] = np.min(lows, axis=0), np.max(highs, axis=0)
        out["radii"], where = np.unique(np.concatenate(radii), return_inverse=True)
        out["counts"] = np.bincount(where, weights=np.concatenate(counts)).astype(np.int64)
    step = max(1, chunk["n"] // 20000)
    first = -start % step  # the chunk's first strand of the framing's every step-th
    out["framing"] = groom.strands.subset(np.arange(first, groom.n_strands, step))
    if start == 0:
        out["template"] = subset(groom, 0, 0)  # the base, parameters and detail, no strands
    return out


def chunk_grid(chunk: dict, layout) -> np.ndarray:
    """Task: the chunk's strand length on the global density grid.

    :func:`hairvtk.view.occlusion.length_grid` of the chunk, a batch at a time.

    Parameters
    ----------
    chunk : dict
        A chunk (:func:`make_chunk`).
    layout : tuple
        The whole groom's grid ``(origin, cell, shape, radius)``
        (:func:`hairvtk.view.occlusion.density_layout`).

    Returns
    -------
    ndarray
        The chunk's strand length binned on ``layout``
        (:func:`hairvtk.view.occlusion.length_grid`); the chunks' grids add up to the groom's.
    """
    from ..view.occlusion import length_grid

    groom = chunk["groom"]
    return sum(length_grid(batch, layout) for _, batch in _batches(groom, "auto"))


def chunk_widths(chunk: dict, view, window_size) -> np.ndarray:
    """Task: the projected widths of the chunk's share of the strands ``"lines"`` measures.

    Parameters
    ----------
    chunk : dict
        A chunk (:func:`make_chunk`).
    view : hairvtk.mesh.camera.View
        The full camera.
    window_size : (int, int)
        The picture's size (not supersampled).

    Returns
    -------
    (k, samples_along) ndarray
        :func:`hairvtk.mesh.lod_plan.line_widths` of the chunk within the whole groom:
        the chunks' arrays, concatenated, are the whole groom's, and their
        :func:`~hairvtk.mesh.lod_plan.median_width` is the width one process draws at.
    """
    from ..mesh.lod_plan import line_widths

    return line_widths(_unkept(chunk), window_size, view, start=chunk["start"],
                       n_strands=chunk["n"])


def _seed_colors(groom, look, start: int, n: int, layers: int) -> None:
    """Keep the whole groom's colour table's rows of this chunk as ``groom``'s.

    The table is the whole groom's (``n`` strands, its seed);
    :func:`hairvtk.view.groom_colors.groom_sample_colors` gives the chunk's rows back.
    """
    from ..view import groom_colors
    from ..view import look as looks

    look = looks.groom_look(look, groom)
    rows = looks.sample_colors(look, n, groom.samples_along, looks.groom_seed(groom, look),
                               span=(start, start + groom.n_strands))
    rows.flags.writeable = False
    groom_colors._last_table = (weakref.ref(groom), look, layers, rows)


def draw_chunk(chunk: dict, density, job, clip, line_width: float | None = None) -> tuple:
    """Task: the chunk drawn at the full camera, with its depth.

    Depth is the distance from the camera (inf where nothing is). The chunk is
    drawn in batches of strands of at most :data:`DRAW_POINTS` drawn points,
    composited by depth here as the client composites the chunks
    (:func:`hairvtk.sweep.composite.composite`): a worker's drawing memory is a
    batch's, whatever the chunk's size.

    Parameters
    ----------
    chunk : dict
        A chunk (:func:`make_chunk`).
    density : hairvtk.view.occlusion.Density or None
        The whole groom's occlusion density (:func:`hairvtk.view.occlusion.finish_density`),
        or None when the look does not use it.
    job : hairvtk.sweep.farm.FrameJob
        The scene (``engine="vtk"``); with ``anti_aliasing`` the chunk is drawn in the
        frame VTK's SSAA pass draws the picture in
        (:func:`hairvtk.view.pictures.ssaa_size`, about 2.24 times larger each way), as
        one process draws it: the level of detail made for the picture's size, line
        widths scaled, the frame's aspect the picture's.
    clip : (float, float)
        The camera's near and far clipping distances, the same for every chunk.
    line_width : float, optional
        With ``lod="lines"``, the whole groom's ribbon width in pixels of the picture
        (:func:`chunk_widths`). Default: the chunk's own median.

    Returns
    -------
    rgb : (h, w, 3) ndarray of uint8
        The chunk's picture (black without strands), ``job.window_size`` or its SSAA frame.
    depth : (h, w) ndarray of float32
        Distance from the camera at every pixel, inf where nothing is drawn.
    """
    from ..view.pictures import ssaa_size

    groom = chunk["groom"]
    size = ssaa_size(job.window_size) if job.anti_aliasing else tuple(job.window_size)
    if job.lod == "lines" and line_width is None:  # one width for every batch: the chunk's
        from ..mesh.lod_plan import median_width

        line_width = median_width(chunk_widths(chunk, job.view, job.window_size))
    if not groom.n_strands:  # more chunks than strands: nothing here (the others draw the base)
        return (np.zeros((size[1], size[0], 3), np.uint8),
                np.full((size[1], size[0]), np.inf, np.float32))
    rgb = distance = None
    for first, batch in _batches(groom, job.lod):  # a few, each a whole picture
        batch_rgb, batch_distance = _draw(batch, chunk["start"] + first, chunk["n"], density,
                                          job, clip, line_width, size)
        if rgb is None:  # the first batch's background where no batch draws
            rgb, distance = batch_rgb, batch_distance
            continue
        nearer = batch_distance < distance  # the first on ties, as composite()
        rgb[nearer], distance[nearer] = batch_rgb[nearer], batch_distance[nearer]
    return rgb, distance


#: A chunk is drawn in batches of at most this many drawn points (a strand's
#: spine points at ``auto`` and ``lines``, its tube's ``samples_along *
#: samples_around`` at ``full``); a batch's mesh, picture and VTK's copies take
#: about 100 bytes a drawn point at ``auto``.
DRAW_POINTS = 8_000_000


def _batches(groom, lod: str):
    """``(first, batch)``: the groom's strands in batches of at most :data:`DRAW_POINTS`."""
    drawn = _drawn_points(groom, lod) // max(1, groom.n_strands)
    per = max(1, DRAW_POINTS // max(1, drawn))
    for first in range(0, groom.n_strands, per):
        yield first, subset(groom, first, min(groom.n_strands, first + per))


def _drawn_points(groom, lod: str) -> int:
    if lod == "full":
        return groom.n_strands * groom.samples_along * groom.samples_around
    return int(groom.strands.n_points)


def _draw(groom, start: int, n: int, density, job, clip, line_width, size) -> tuple:
    """One batch of a chunk (strands ``start ..`` of a groom of ``n``) drawn with its depth."""
    from threadpoolctl import threadpool_limits

    from ..view.actors import apply_camera
    from ..view.options import SERIAL_RASTER_TRIANGLES
    from ..view.pictures import SSAA_SCALE, new_plotter
    from ..view.scene import Scene
    from ..view.scene_view import SceneView

    with threadpool_limits(1):
        scene = Scene(groom, lod=job.lod, look=job.look, camera=job.view,
                      window_size=job.window_size, show_base=job.show_base)
        _seed_colors(groom, job.look, start, n, 2 if job.lod == "full" else 1)
        pl = new_plotter(off_screen=True, window_size=size,
                         serial=scene.triangles() > SERIAL_RASTER_TRIANGLES)
        try:
            # darkened by the whole groom's density, shared by every chunk
            view = SceneView(scene, pl, line_scale=SSAA_SCALE if job.anti_aliasing else 1.0,
                             density=density, line_width=line_width)
            pl.set_background(scene.look.background)
            apply_camera(pl, job.view)
            if job.anti_aliasing:  # the SSAA frame keeps the picture's aspect, not its own
                pl.camera.SetUseExplicitAspectRatio(True)
                pl.camera.SetExplicitAspectRatio(job.window_size[0] / job.window_size[1])
            view.camera = job.view
            view.draw(job.view)
            pl.disable_anti_aliasing()
            pl.camera.clipping_range = clip
            pl.render()
            rgb = np.array(pl.screenshot(return_img=True)[..., :3])
            depth = pl.get_image_depth(fill_value=np.nan, reset_camera_clipping_range=False)
        finally:
            pl.close()
    return rgb, np.where(np.isnan(depth), np.inf, -depth).astype(np.float32)
