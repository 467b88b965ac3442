"""One path-traced picture across Dask workers: the samples split between tasks.

``hairvtk render GROOM --engine mitsuba --workers N|--scheduler ADDR``
(:func:`render_groom_samples`): each task path-traces the whole groom
(:func:`trace_samples`) with its share of the samples and seeds of its own,
and the client averages the linear pictures (:func:`finish_linear`): equal
to one render of as many samples in expectation (``scripts/bench_farm.py``
reports the noise against one render with as many samples). One task is
the very render of one process.
"""

from __future__ import annotations

import numpy as np

from .composite import GroomRecipe
from .farm import FarmError

#: Seeds of one task's passes start at ``task * SEED_STRIDE`` (a render's own passes: 0, 1, ...).
SEED_STRIDE = 1_000_003


def trace_samples(recipe: GroomRecipe, job, spp: int, first_seed: int) -> np.ndarray:
    """Task: the whole groom path-traced with ``spp`` samples, seeds from ``first_seed``.

    The linear RGBA picture times ``spp`` ``(h, w, 4)`` float64: a sum, so the client adds
    the tasks' pictures.

    Parameters
    ----------
    recipe : GroomRecipe
        How to make the groom (on the worker).
    job : hairvtk.sweep.farm.FrameJob
        The scene (``engine="mitsuba"``): size, look, camera, level of detail,
        melanin, variant.
    spp : int
        This task's samples per pixel, traced in passes of at most
        :data:`hairvtk.view.pbr.PASS_SPP`.
    first_seed : int
        The first pass's seed; pass ``k`` uses ``first_seed + k``.

    Returns
    -------
    (h, w, 4) ndarray of float64
        The passes' linear RGBA pictures, each times its samples, summed.
    """
    import tempfile

    from threadpoolctl import threadpool_limits

    from ..view import pbr
    from ..view.scene import Scene
    from .frame_tasks import _drjit_threads, _worker_threads

    with threadpool_limits(_worker_threads()), _drjit_threads(_worker_threads()):
        groom = recipe.groom()
        scene = Scene(groom, lod=job.lod, look=job.look, camera=job.view,
                      window_size=job.window_size, show_base=job.show_base)
        chosen = pbr.choose_variant(job.variant, quiet=True)
        import mitsuba as mi

        width, height = scene.window_size
        per_pass = pbr.PASS_SPP if chosen == "scalar_rgb" else max(1, min(
            pbr.PASS_SPP, pbr.PASS_SAMPLES // (width * height)))
        passes = [per_pass] * (spp // per_pass) + ([spp % per_pass] if spp % per_pass else [])
        with tempfile.TemporaryDirectory(prefix="hairvtk-mitsuba-") as folder:
            loaded = mi.load_dict(pbr.scene_dict(scene, folder, spp=passes[0],
                                                 melanin=job.melanin, view=scene.view()))
            total = np.zeros((height, width, 4))
            for k, samples in enumerate(passes):
                image = np.asarray(mi.render(loaded, spp=samples, seed=first_seed + k),
                                   dtype=np.float64)
                total += image * samples
    return total


def finish_linear(rgba, look) -> np.ndarray:
    """A linear RGBA picture (the samples' mean) over the look's background, in sRGB uint8.

    As :func:`hairvtk.view.pbr.render_scene` finishes its own.

    Parameters
    ----------
    rgba : (h, w, 4) ndarray of float
        Linear RGB and alpha.
    look : hairvtk.view.look.Look
        Its ``background`` (sRGB) is composited under the picture.

    Returns
    -------
    (h, w, 3) ndarray of uint8
        The picture in sRGB (NaN as black).
    """
    from ..view import melanin

    background = melanin.srgb_to_linear(look.background)
    alpha = np.clip(rgba[..., 3:4], 0.0, 1.0)
    linear = np.nan_to_num(rgba[..., :3] + (1.0 - alpha) * background[None, None, :], nan=0.0)
    return np.clip(np.rint(melanin.linear_to_srgb(linear) * 255.0), 0, 255).astype(np.uint8)


def render_groom_samples(recipe: GroomRecipe, *, client, spp: int = 64, n_tasks: int | None = None,
                         window_size=(1024, 768), look=None, camera=None, lod: str = "full",
                         melanin=None, variant=None, show_base: bool = True) -> np.ndarray:
    """Path-trace the groom of ``recipe`` with its ``spp`` samples split between tasks.

    Each task makes the whole groom and traces ``spp / n_tasks`` samples
    (the remainder to the first) with seeds of its own; the client averages
    the linear pictures. Equal to one render of ``spp`` samples in
    expectation, not bit for bit (other seeds).

    Parameters
    ----------
    recipe : GroomRecipe
    client : distributed.Client
    spp : int, default: 64
    n_tasks : int, optional
        Default: one per worker thread (at most ``spp``).
    window_size, look, camera, lod, melanin, variant, show_base
        As :func:`hairvtk.view.render` with ``engine="mitsuba"``.

    Returns
    -------
    (height, width, 3) uint8 ndarray
    """
    from ..mesh.camera import check_window_size
    from ..view import pbr
    from ..view.look import as_look
    from ..view.melanin import check_melanin
    from .farm import FrameJob, cluster_threads

    spp, melanin = pbr.check_spp(spp), check_melanin(melanin)
    variant = pbr.check_variant(variant)
    look = as_look(look)
    window_size = check_window_size(window_size)
    if n_tasks is None:
        n_tasks = cluster_threads(client)
    if isinstance(n_tasks, bool) or not isinstance(n_tasks, int) or n_tasks < 1:
        raise FarmError(f"n_tasks must be an integer >= 1, got {n_tasks!r}")
    n_tasks = min(n_tasks, spp)
    shares = [spp // n_tasks + (1 if k < spp % n_tasks else 0) for k in range(n_tasks)]
    job = FrameJob("mitsuba", window_size, look, camera, lod, spp=spp, melanin=melanin,
                   variant=variant, show_base=show_base)
    futures = [client.submit(trace_samples, recipe, job, share, k * SEED_STRIDE, pure=False,
                             retries=1) for k, share in enumerate(shares)]
    totals = client.gather(futures)
    return finish_linear(np.sum(totals, axis=0) / spp, look)
