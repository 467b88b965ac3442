"""Rendering on many machines: an animation's frames as Dask tasks.

Each frame is one task. The client sends every task the frame's guides (a
simulation's chains, :class:`~hairvtk.groom.dynamics.Animation`) or the
frame's points (a saved animation, :mod:`hairvtk.io.frames`), and the scene
(:class:`FrameJob`: engine, size, look, the camera fixed on frame 0, level of
detail, samples); what is the same on every frame (the rig that makes the
children, or the strands' counts and radius) goes once to each worker. The
worker makes the frame's groom, draws it (VTK or Mitsuba) and sends back the
PNG, which the client writes to ``DIR/frame_00000.png`` atomically as it
arrives.

- **Resuming.** Every PNG carries its job's key (a hash of the animation and
  the scene, ``hairvtk:farm``); a run skips the frames already in ``DIR`` with
  its key, and says how many.
- **Failures.** Dask retries a task whose worker died under it on another
  worker; a task that raises is tried once more; a frame that fails twice is
  reported by number with its error (:class:`FramesFailedError`), and no video
  is assembled while a frame is missing.
- **Progress.** A tqdm bar over the frames, with done, left and failed.

The workers are a ``distributed.LocalCluster`` (:func:`~hairvtk.sweep.local_client`,
one single-threaded process per core) or any cluster through its scheduler's
address (:func:`~hairvtk.sweep.connect`); no scheduler of hairvtk's own.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import sys
import uuid
from pathlib import Path

import numpy as np

from ..groom.params import ParamError
from .engine import _one_line
from .frame_tasks import JOB_KEY, frame_source, render_frame

#: The file name of frame ``i`` in a frames folder.
FRAME_NAME = "frame_{:05d}.png"
#: Tries of a frame that raises (Dask's ``retries``: one more after the first).
RETRIES = 1
#: Frames in flight per worker thread (the rest wait on the client, not in the scheduler).
IN_FLIGHT = 2


class FarmError(ParamError):
    """A bad argument of the farm (folder, engine, options); one line naming it."""


class FramesFailedError(RuntimeError):
    """Frames failed twice: ``failed`` maps each frame's number to its error (one line).

    Parameters
    ----------
    failed : dict
        Frame number (int) -> its error (str, one line); kept sorted by number.
    n_frames : int
        Frames in the animation (the message says ``len(failed)`` of them).
    """

    def __init__(self, failed: dict, n_frames: int):
        self.failed = dict(sorted(failed.items()))
        self.n_frames = n_frames
        numbers = ", ".join(str(i) for i in self.failed)
        super().__init__(f"{len(self.failed)} of {n_frames} frames failed twice ({numbers}); "
                         f"rerun to retry them")


@dataclasses.dataclass(frozen=True)
class FrameJob:
    """How every frame is drawn: the scene without the groom.

    Parameters
    ----------
    engine : {"vtk", "mitsuba"}
        The renderer every frame is drawn with.
    window_size : (int, int)
        The picture's ``(width, height)`` in pixels.
    look : hairvtk.view.look.Look
        Colours, shading and background.
    view : hairvtk.mesh.camera.View
        The camera, fixed for every frame (frame 0's framing).
    lod : {"full", "auto", "lines"}
        The strands' level of detail.
    anti_aliasing : bool, default: False
        VTK's SSAA (``engine="vtk"``).
    spp : int or None, default: None
        Samples per pixel (``engine="mitsuba"``).
    melanin : float or None, default: None
        The hair's melanin for Mitsuba's hair material (``engine="mitsuba"``).
    variant : str or None, default: None
        Mitsuba's variant (None: the fastest that works on the worker).
    show_base : bool, default: True
        Whether the base surface is drawn.

    See Also
    --------
    make_job : The job of an animation, its camera resolved on frame 0.
    """

    engine: str
    window_size: tuple
    look: object
    view: object
    lod: str
    anti_aliasing: bool = False
    spp: int | None = None
    melanin: float | None = None
    variant: str | None = None
    show_base: bool = True

    def describe(self) -> dict:
        """The job as JSON-ready values (hashed by :func:`job_key`, written into every PNG).

        Returns
        -------
        dict
            ``engine``, ``window_size`` (a list), ``look`` (its ``to_dict()``),
            ``camera`` (:func:`hairvtk.view.camera.camera_dict` of ``view``), ``lod``,
            ``anti_aliasing``, ``spp``, ``melanin``, ``variant`` and ``show_base``.
        """
        from ..view.camera import camera_dict

        return {"engine": self.engine, "window_size": list(self.window_size),
                "look": self.look.to_dict(), "camera": camera_dict(self.view), "lod": self.lod,
                "anti_aliasing": self.anti_aliasing, "spp": self.spp, "melanin": self.melanin,
                "variant": self.variant, "show_base": self.show_base}


def job_key(job: FrameJob, identity: str) -> str:
    """The key of ``job`` on the animation ``identity``: a SHA-256 of both, hex.

    Parameters
    ----------
    job : FrameJob
        The scene (its :meth:`FrameJob.describe` is hashed).
    identity : str
        The animation's identity (``identity()`` of :func:`frame_source`'s result).

    Returns
    -------
    str
        64 hex digits; every PNG of the job carries it under ``hairvtk:farm``.
    """
    text = json.dumps({"job": job.describe(), "animation": identity}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


# ---------------------------------------------------------------- the client side


def frame_path(folder, index: int) -> Path:
    """``folder/frame_00000.png`` for frame ``index``.

    Parameters
    ----------
    folder : str or Path
        The frames folder.
    index : int
        The frame's number.

    Returns
    -------
    Path
        ``folder`` joined with ``FRAME_NAME`` formatted with ``index``.
    """
    return Path(folder) / FRAME_NAME.format(index)


def finished_frames(folder, key: str, n_frames: int) -> set:
    """The frames of ``folder`` whose PNG holds job ``key`` (readable, its text chunk matching).

    Parameters
    ----------
    folder : str or Path
        The frames folder.
    key : str
        The job's key (:func:`job_key`).
    n_frames : int
        Frames ``0 .. n_frames - 1`` are looked for.

    Returns
    -------
    set of int
        The numbers of the frames already drawn for this job; a missing, damaged
        or other job's PNG is not among them.
    """
    from ..io import read_png_metadata

    done = set()
    for i in range(n_frames):  # over the frames: a header read each
        path = frame_path(folder, i)
        if not path.is_file():
            continue
        try:
            if read_png_metadata(path).get(JOB_KEY) == key:
                done.add(i)
        except (OSError, ValueError, SyntaxError):  # a damaged file is redrawn
            continue
    return done


def prepare_folder(folder) -> Path:
    """Make the frames folder; errors name it.

    Parameters
    ----------
    folder : str or Path
        The folder, made with its parents if missing.

    Returns
    -------
    Path
        ``folder``.

    Raises
    ------
    FarmError
        ``folder`` is a file, cannot be made, or is not writable.
    """
    import os

    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise FarmError(f"frames folder is not a folder: {str(folder)!r}")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise FarmError(f"frames folder cannot be made: {str(folder)!r} "
                        f"({error.strerror or error})") from None
    if not os.access(folder, os.W_OK):
        raise FarmError(f"frames folder is not writable: {str(folder)!r}")
    return folder


@dataclasses.dataclass
class FramesReport:
    """What :func:`render_frames` did.

    Parameters
    ----------
    folder : Path
        The frames folder.
    n_frames : int
        Frames in the animation.
    skipped : int
        Frames already there with the job's key (not drawn again).
    rendered : int
        Frames drawn now.
    failed : dict
        Frame number (int) -> its error (str, one line), for :class:`FramesFailedError`.
    """

    folder: Path
    n_frames: int
    skipped: int
    rendered: int
    failed: dict


def render_frames(animation, folder, job: FrameJob, *, client, progress: bool = False,
                  retries: int = RETRIES) -> FramesReport:
    """Draw every frame of ``animation`` on ``client``'s workers into ``folder``, one task a frame.

    Parameters
    ----------
    animation : hairvtk.Animation or animation file
        A simulation (:func:`hairvtk.simulate`) or a saved animation
        (:func:`hairvtk.io.frames.read_animation`).
    folder : str or Path
        Where ``frame_00000.png``, ... go (made if missing).
    job : FrameJob
        The scene: engine, size, look, the fixed camera, level of detail, samples.
    client : distributed.Client
    progress : bool, default: False
        A tqdm bar on stderr over the frames (done, left, failed).
    retries : int, default: 1
        Tries of a frame that raises, after the first.

    Returns
    -------
    FramesReport
        Frames that fail every try are in ``failed`` (nothing raised here:
        :func:`write_frames_video` refuses to assemble a video while any is missing).
    """
    from distributed import as_completed

    from ..io import write_bytes_atomic

    source = frame_source(animation)
    folder = prepare_folder(folder)
    key = job_key(job, source.identity())
    done = finished_frames(folder, key, source.n_frames)
    todo = [i for i in range(source.n_frames) if i not in done]
    failed = {}
    bar = _progress_bar(source.n_frames, len(done), progress)
    if not todo:
        bar.close()
        return FramesReport(folder, source.n_frames, len(done), 0, failed)
    shared = client.scatter(source.shared(), broadcast=True, hash=False)
    run = uuid.uuid4().hex[:8]
    window = max(2, IN_FLIGHT * cluster_threads(client))
    pending = iter(todo)
    by_key = {}

    lost = set()  # frames the cluster lost (their workers died), run once more alone

    def submit(i, tag=""):
        future = client.submit(render_frame, shared, source.payload(i), i, job, key,
                               key=f"hairvtk-frame-{run}-{i:05d}{tag}", retries=retries,
                               pure=False)
        by_key[future.key] = i
        return future

    started = [submit(i) for _, i in zip(range(window), pending)]
    queue = as_completed(started)
    rendered = 0
    try:
        for future in queue:
            i = by_key.pop(future.key)
            try:
                data = future.result()
            except Exception as error:  # the task's own error, twice; or KilledWorker
                if lost_by_cluster(error) and i not in lost:
                    # Dask blames a dead worker on every task it held (as sweeps see, engine.py):
                    # a frame that only stood in its queue is drawn once more
                    lost.add(i)
                    future.release()
                    queue.add(submit(i, "-again"))
                    continue
                failed[i] = _one_line(error)
            else:
                write_bytes_atomic(frame_path(folder, i), data)
                rendered += 1
            future.release()
            bar.advance(failed=len(failed))
            following = next(pending, None)
            if following is not None:
                queue.add(submit(following))
    except BaseException:
        client.cancel([f for f in queue.futures] if hasattr(queue, "futures") else [])
        raise
    finally:
        bar.close()
        with contextlib.suppress(Exception):
            client.cancel(shared)
    return FramesReport(folder, source.n_frames, len(done), rendered, failed)


def lost_by_cluster(error) -> bool:
    """Whether a task's error is the cluster's (its workers died, it was cancelled).

    Parameters
    ----------
    error : BaseException
        What a task's future raised.

    Returns
    -------
    bool
        True for Dask's ``KilledWorker`` and a cancelled future (its data lost with a
        worker), False for the task's own errors.
    """
    try:
        from distributed.scheduler import KilledWorker
    except ImportError:  # pragma: no cover - distributed is what runs the frames
        return False
    from concurrent.futures import CancelledError

    return isinstance(error, (KilledWorker, CancelledError))


def cluster_threads(client) -> int:
    """The threads of ``client``'s workers, summed (1 when the scheduler cannot say).

    Parameters
    ----------
    client : distributed.Client
        A client of the cluster.

    Returns
    -------
    int
        At least 1.
    """
    try:
        return max(1, sum(client.nthreads().values()))
    except Exception:  # noqa: BLE001 - a scheduler that cannot say: assume one
        return 1


class _Bar:
    """tqdm over the frames: done (skipped ones included), left and failed in its postfix."""

    def __init__(self, total, skipped, enabled):
        self.total, self.done, self.failed = total, skipped, 0
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=skipped, desc="frames", unit="frame",
                            file=sys.stderr, dynamic_ncols=True)
            self._postfix()

    def _postfix(self):
        self.bar.set_postfix(done=self.done, left=self.total - self.done - self.failed,
                             failed=self.failed, refresh=False)

    def advance(self, *, failed: int):
        if failed > self.failed:
            self.failed = failed
        else:
            self.done += 1
        if self.bar is not None:
            self._postfix()
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _progress_bar(total, skipped, enabled):
    return _Bar(total, skipped, enabled)


def write_frames_video(folder, path, n_frames: int, fps: float, key: str | None = None) -> Path:
    """Assemble ``folder``'s frames ``0 .. n_frames - 1`` into ``path`` (``.mp4``/``.gif``).

    Written atomically; refused (:class:`FramesFailedError`) while any frame is missing.

    Parameters
    ----------
    folder : str or Path
        The frames folder.
    path : str or Path
        The video, ``.mp4`` or ``.gif``.
    n_frames : int
        Frames in the animation.
    fps : float
        Frames per second of the video.
    key : str or None, default: None
        The job's key (:func:`job_key`): a frame whose PNG holds another counts as
        missing. None: any PNG there counts.

    Returns
    -------
    Path
        ``path``, written.

    Raises
    ------
    FramesFailedError
        A frame is missing (by number).
    """
    import imageio.v3 as iio

    from ..io import write_bytes_atomic
    from ..view.animation import encode

    missing = [i for i in range(n_frames) if not frame_path(folder, i).is_file()]
    if key is not None:
        present = finished_frames(folder, key, n_frames)
        missing = [i for i in range(n_frames) if i not in present]
    if missing:
        raise FramesFailedError({i: "missing from the frames folder" for i in missing}, n_frames)
    images = np.stack([iio.imread(frame_path(folder, i))[..., :3] for i in range(n_frames)])
    return write_bytes_atomic(path, encode(images, Path(path).suffix, fps))


def frames_folder(path) -> Path:
    """The frames folder beside a video ``path``: ``shot.mp4`` -> ``shot.frames``.

    Parameters
    ----------
    path : str or Path
        The video.

    Returns
    -------
    Path
        ``path`` with its suffix replaced by ``.frames``.
    """
    path = Path(path)
    return path.with_name(path.stem + ".frames")


def check_output(output):
    """``(folder, video)`` of an output; errors name it.

    An output is a video (``.mp4``/``.gif``, its frames in :func:`frames_folder`) or a
    folder (a path ending in ``/``, an existing folder, or one with no suffix).

    Parameters
    ----------
    output : str or Path
        ``OUT.mp4``, ``OUT.gif`` or a folder.

    Returns
    -------
    folder : Path
        The frames folder (made, for a folder output: :func:`prepare_folder`).
    video : Path or None
        The video to assemble, or None for a folder output.
    """
    from ..io import check_output_path

    text = str(output)
    path = Path(output)
    if text.endswith(("/", "\\")) or path.is_dir() or not path.suffix:
        return prepare_folder(path), None
    video = check_output_path(path, suffixes={".mp4", ".gif"})
    return frames_folder(video), video


def make_job(rest, *, engine="vtk", window_size=(640, 480), look=None, camera=None, lod=None,
             anti_aliasing=False, spp=None, melanin=None, variant=None,
             show_base=True) -> FrameJob:
    """The :class:`FrameJob` of an animation whose frame 0 is ``rest``.

    The camera is resolved on frame 0 and fixed; ``lod`` is by default ``"lines"`` for VTK
    (as videos) and ``"full"`` for Mitsuba (the strands' exact cubic curves).

    Parameters
    ----------
    rest : hairvtk.Groom
        Frame 0's groom (``rest()`` of :func:`frame_source`'s result).
    engine : {"vtk", "mitsuba"}, default: "vtk"
        The renderer.
    window_size : (int, int), default: (640, 480)
        The picture's ``(width, height)`` in pixels.
    look : hairvtk.view.look.Look or None, default: None
        Colours and shading (None: :func:`hairvtk.view.look.make_look`'s default).
    camera : optional, default: None
        As :class:`hairvtk.view.scene.Scene`'s ``camera`` (None, a name, an orbit, a
        view): resolved on ``rest`` once, then fixed for every frame.
    lod : {"full", "auto", "lines"} or None, default: None
        None: ``"full"`` for Mitsuba, ``"lines"`` for VTK.
    anti_aliasing : bool, default: False
        VTK's SSAA.
    spp : int or None, default: None
        Mitsuba's samples per pixel (None: its default).
    melanin : float or None, default: None
        Mitsuba's hair melanin.
    variant : str or None, default: None
        Mitsuba's variant.
    show_base : bool, default: True
        Whether the base surface is drawn.

    Returns
    -------
    FrameJob
        The checked job, its ``view`` fixed on ``rest``.

    Raises
    ------
    FarmError
        ``spp``, ``melanin`` or ``variant`` given with ``engine="vtk"``.
    """
    from ..view import pbr
    from ..view.look import as_look
    from ..view.melanin import check_melanin
    from ..view.scene import Scene

    engine = pbr.check_engine(engine)
    if lod is None:
        lod = "full" if engine == "mitsuba" else "lines"
    if engine == "mitsuba":
        spp = pbr.check_spp(pbr.DEFAULT_SPP if spp is None else spp)
        melanin, variant = check_melanin(melanin), pbr.check_variant(variant)
    elif spp is not None or melanin is not None or variant is not None:
        raise FarmError("spp, melanin and variant apply to engine 'mitsuba', not 'vtk'")
    look = as_look(look)
    scene = Scene(rest, lod=lod, look=look, camera=camera, window_size=window_size,
                  show_base=show_base)
    return FrameJob(engine, tuple(int(n) for n in scene.window_size), look, scene.view(), lod,
                    bool(anti_aliasing), spp, melanin, variant, bool(show_base))


def render_animation(animation, output, job: FrameJob, *, client, progress: bool = False,
                     retries: int = RETRIES) -> FramesReport:
    """Render ``animation``'s frames on ``client`` into ``output`` (a video or a folder).

    The frames go to ``output`` itself when it is a folder, else to
    :func:`frames_folder` beside the video, which is assembled (atomically)
    once every frame is there.

    Parameters
    ----------
    animation : hairvtk.Animation or hairvtk.io.frames.AnimationFile
    output : str or Path
        ``OUT.mp4``, ``OUT.gif`` or a folder (``DIR/``).
    job : FrameJob
        :func:`make_job`.
    client : distributed.Client
    progress : bool, default: False
    retries : int, default: 1

    Returns
    -------
    FramesReport
        With ``video`` set to the video written (None for a folder).

    Raises
    ------
    FramesFailedError
        Frames failed twice (by number, with their errors); no video is written.
    """
    folder, video = check_output(output)
    if video is not None:
        from ..view.animation import require_video

        require_video(video.suffix)
    report = render_frames(animation, folder, job, client=client, progress=progress,
                           retries=retries)
    report.video = None
    if report.failed:
        error = FramesFailedError(report.failed, report.n_frames)
        error.report = report
        raise error
    if video is not None:
        source = frame_source(animation)
        report.video = write_frames_video(folder, video, report.n_frames, source.fps,
                                          key=job_key(job, source.identity()))
    return report
