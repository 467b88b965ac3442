"""An :class:`~hairvtk.groom.dynamics.Animation` as pictures.

Video files, and playing in a notebook.

Every frame is drawn off-screen through one :class:`~hairvtk.view.scene.Scene`
of the animation (the look and the level of detail of every other picture),
its frame chosen through :meth:`~hairvtk.view.scene.Scene.set` (``"time"``) and
drawn by a :class:`~hairvtk.view.scene_view.SceneView`, from one camera fixed on
frame 0, and written with imageio (``.gif`` by Pillow, ``.mp4`` by
imageio-ffmpeg's own ffmpeg binary) atomically. With a Dask ``client`` the
frames are drawn on its workers, a run of frames per task, as sweeps draw
their thumbnails.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: What to install for video files.
VIDEO_HINT = "mp4 and gif animations need imageio and imageio-ffmpeg: pip install 'hairvtk[video]'"
#: Default picture size of a video frame.
VIDEO_SIZE = (640, 480)
#: The level of detail of video frames: camera-facing ribbons (a frame in a fraction of a second).
LOD = "lines"
#: Super-sampling of video frames (off: a frame in a third of the time; GIFs dither anyway).
ANTI_ALIASING = False
#: Frames a Dask task draws.
CHUNK = 8


class MissingVideoError(ImportError):
    """imageio or imageio-ffmpeg is missing (the message says what to install)."""


def require_video(suffix: str = ".mp4") -> None:
    """Raise :class:`MissingVideoError` (one line) if what ``suffix`` needs is missing.

    Parameters
    ----------
    suffix : {".mp4", ".gif"}, default: ".mp4"
        The video's file suffix: a GIF needs imageio, an MP4 imageio-ffmpeg too.

    Raises
    ------
    MissingVideoError
        Naming what to install (:data:`VIDEO_HINT`).
    """
    try:
        import imageio  # noqa: F401

        if suffix.lower() == ".mp4":
            import imageio_ffmpeg  # noqa: F401
    except ImportError:
        raise MissingVideoError(VIDEO_HINT) from None


def _scene(groom, *, window_size, look, camera, lod):
    from .scene import Scene

    return Scene(groom, lod=lod, look=look, camera=camera, window_size=window_size)


def fixed_camera(animation, *, window_size=VIDEO_SIZE, camera=None, look=None, lod=LOD):
    """The camera of frame 0, a :class:`~hairvtk.mesh.camera.View`.

    It frames frame 0, or is ``camera`` resolved on it.

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
    window_size : (int, int), default: (640, 480)
        The video's picture size (:data:`VIDEO_SIZE`).
    camera : optional
        As :func:`hairvtk.view.render`'s ``camera=`` (None: the framing camera).
    look : hairvtk.view.look.Look, optional
        The look (it does not move the camera; taken for the scene it frames).
    lod : {"full", "auto", "lines"}, default: "lines"
        The level of detail of the frames (:data:`LOD`).

    Returns
    -------
    hairvtk.mesh.camera.View
        Fixed: every frame is drawn from it.
    """
    return _scene(animation.rest, window_size=window_size, look=look, camera=camera,
                  lod=lod).view()


def render_frames(animation, indices, *, window_size=VIDEO_SIZE, look=None, camera=None,
                  lod=LOD) -> np.ndarray:
    """Frames ``indices`` drawn off-screen, ``(len(indices), height, width, 3)`` uint8.

    ``camera`` should be fixed (a View, :func:`fixed_camera`): a framing
    camera would follow the hair.

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
    indices : sequence of int
        The frames to draw, in this order, through one plotter.
    window_size : (int, int), default: (640, 480)
    look : hairvtk.view.look.Look, optional
    camera : hairvtk.mesh.camera.View, optional
        As :func:`hairvtk.view.render`'s ``camera=``.
    lod : {"full", "auto", "lines"}, default: "lines"

    Returns
    -------
    (len(indices), height, width, 3) uint8 ndarray
        One RGB picture per frame.
    """
    from .scene_view import SceneView

    indices = list(indices)
    scene = _scene(animation, window_size=window_size, look=look, camera=camera, lod=lod)
    scene.set("time", float(animation.times[indices[0]]))
    view = SceneView.open(scene, off_screen=True, anti_aliasing=ANTI_ALIASING)
    try:
        images = []
        for n, i in enumerate(indices):  # over the frames of this run
            if n and scene.set("time", float(animation.times[i])):
                view.draw(view.camera)
            images.append(view.screenshot())
    finally:
        view.close()
    return np.stack(images)


def _render_chunk(animation, indices, options):
    return render_frames(animation, indices, **options)


def frames_images(animation, *, window_size=VIDEO_SIZE, look=None, camera=None, lod=LOD,
                  client=None, progress=None, every: int = 1) -> np.ndarray:
    """Every ``every``-th frame's picture ``(n, height, width, 3)`` uint8, here or on ``client``.

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
    window_size : (int, int), default: (640, 480)
    look : hairvtk.view.look.Look, optional
    camera : optional
        As :func:`hairvtk.view.render`'s; resolved on frame 0 (:func:`fixed_camera`) and kept.
    lod : {"full", "auto", "lines"}, default: "lines"
    client : distributed.Client, optional
        Draw runs of :data:`CHUNK` frames on its workers (default: here, in this process).
    progress : bool, optional
        A tqdm bar of the frames drawn.
    every : int, default: 1
        Draw frames ``0, every, 2 every, ...``.

    Returns
    -------
    (n, height, width, 3) uint8 ndarray
        The pictures in frame order, ``n = ceil(n_frames / every)``.
    """
    camera = fixed_camera(animation, window_size=window_size, camera=camera, look=look, lod=lod)
    options = dict(window_size=window_size, look=look, camera=camera, lod=lod)
    indices = list(range(0, animation.n_frames, int(every)))
    chunks = [indices[i:i + CHUNK] for i in range(0, len(indices), CHUNK)]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(indices), desc="rendering", unit="frame")
    try:
        if client is None:
            parts = []
            for chunk in chunks:  # a run of frames in one plotter
                parts.append(render_frames(animation, chunk, **options))
                if bar is not None:
                    bar.update(len(chunk))
        else:
            from distributed import as_completed

            shared = client.scatter(animation, broadcast=True)
            futures = [client.submit(_render_chunk, shared, chunk, options, pure=False)
                       for chunk in chunks]
            done = {}
            for future in as_completed(futures):  # as the workers finish
                done[future.key] = future.result()
                if bar is not None:
                    bar.update(len(done[future.key]))
            parts = [done[f.key] for f in futures]
    finally:
        if bar is not None:
            bar.close()
    return np.concatenate(parts)


def encode(images, suffix: str, fps: float) -> bytes:
    """Pictures ``(n, h, w, 3)`` as ``.gif`` or ``.mp4`` bytes (imageio).

    Parameters
    ----------
    images : (n, h, w, 3) uint8 ndarray
        The frames; an MP4 (H.264, yuv420p) drops an odd last row or column.
    suffix : {".gif", ".mp4"}
    fps : float
        Frames per second of the video.

    Returns
    -------
    bytes
        The file's contents.

    Raises
    ------
    MissingVideoError
        Without imageio (or imageio-ffmpeg for ``.mp4``).
    """
    require_video(suffix)
    import imageio.v3 as iio

    suffix = suffix.lower()
    if suffix == ".gif":
        return iio.imwrite("<bytes>", images, extension=".gif", duration=1000.0 / fps, loop=0)
    import tempfile

    with tempfile.TemporaryDirectory() as folder:  # ffmpeg writes a file
        path = Path(folder) / "video.mp4"
        h, w = images.shape[1:3]
        images = images[:, : h - h % 2, : w - w % 2]  # yuv420p wants even sizes
        iio.imwrite(path, images, plugin="FFMPEG", fps=fps, codec="libx264",
                    output_params=["-pix_fmt", "yuv420p"], macro_block_size=1)
        return path.read_bytes()


def write_video(animation, path, *, window_size=VIDEO_SIZE, look=None, camera=None, lod=LOD,
                client=None, progress=None, every: int = 1) -> Path:
    """Draw every frame off-screen and write ``path`` (``.mp4`` or ``.gif``) atomically.

    Parameters
    ----------
    animation : Animation
    path : str or Path
    window_size : (int, int), default: (640, 480)
    look, camera, lod
        As :func:`hairvtk.view.render`; a framing camera frames frame 0 and stays.
    client : distributed.Client, optional
        Draw the frames on its workers.
    progress : bool, optional
        A tqdm bar (default: on a terminal).
    every : int, default: 1
        Draw every ``every``-th frame (the video keeps the animation's speed).

    Returns
    -------
    Path
        ``path``, written.
    """
    import sys

    from ..io import check_output_path, write_bytes_atomic

    path = check_output_path(path, suffixes={".mp4", ".gif"})
    require_video(path.suffix)
    if progress is None:
        progress = sys.stderr.isatty()
    images = frames_images(animation, window_size=window_size, look=look, camera=camera, lod=lod,
                           client=client, progress=progress, every=every)
    return write_bytes_atomic(path, encode(images, path.suffix, animation.fps / int(every)))


def play(animation, *, window_size=(480, 360), look=None, camera=None, lod=LOD, every: int = 1):
    """Play ``animation`` in a notebook: an animated GIF (``IPython.display.Image``) of its frames.

    A GIF plays in any notebook front end and stays in the saved notebook.

    Parameters
    ----------
    animation : Animation
    window_size : (int, int), default: (480, 360)
    look, camera, lod
        As :func:`hairvtk.view.render`; a framing camera frames frame 0 and stays.
    every : int, default: 1
        Draw every ``every``-th frame (the GIF keeps the animation's speed).

    Returns
    -------
    IPython.display.Image
        The animated GIF; shown when it is the cell's value.
    """
    from IPython.display import Image

    images = frames_images(animation, window_size=window_size, look=look, camera=camera, lod=lod,
                           every=every)
    return Image(data=encode(images, ".gif", animation.fps / int(every)), format="gif")


