"""A frame task of the farm (:mod:`hairvtk.sweep.farm`): what it carries, what a worker does.

A frame task carries its frame's guides (a simulation, :class:`SimulatedFrames`) or its
points (a saved animation, :class:`FileFrames`); what every frame shares travels once to
each worker. :func:`frame_source` picks the source for what it is given; on the worker,
:func:`render_frame` makes the frame's groom, draws it (:func:`draw_frame`) and returns
its PNG (:func:`frame_png`).
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import json

import numpy as np

__all__ = ["FileFrames", "SimulatedFrames", "draw_frame", "frame_png", "frame_source",
           "render_frame"]

#: The PNG text key holding the job's key (what a rerun compares).
JOB_KEY = "hairvtk:farm"


class SimulatedFrames:
    """The frames of a :class:`~hairvtk.groom.dynamics.Animation`, as tasks.

    Each task gets the frame's chains (its simulated guides); the rig that makes the groom
    from them goes once to each worker, without what the worker makes again itself (the
    groom at rest, the children's plan).

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
        A simulation (:func:`hairvtk.simulate`); its ``n_frames`` and ``fps`` are
        this source's.
    """

    def __init__(self, animation):
        self.animation = animation
        self.n_frames = animation.n_frames
        self.fps = animation.fps

    def rest(self):
        """The groom at rest (frame 0's, what the camera is framed on).

        Returns
        -------
        hairvtk.Groom
            The animation's ``rest`` groom.
        """
        return self.animation.rest

    def shared(self):
        """What every worker gets once: the rig, without its cached plan and rest groom.

        Returns
        -------
        tuple
            ``("rig", rig)``: a shallow copy of the animation's rig, its ``memo`` emptied
            and its ``rest`` dropped (the worker makes them again from the same seeds).
        """
        rig = copy.copy(self.animation.rig)
        rig.memo = {}  # the children's plan: the worker computes it again, from the same seeds
        rig.__dict__.pop("rest", None)
        return ("rig", rig)

    def payload(self, i: int):
        """Frame ``i``'s task data: its simulated guides.

        Parameters
        ----------
        i : int
            The frame's number, ``0 <= i < n_frames``.

        Returns
        -------
        ndarray
            The animation's ``guides[i]``: the frame's chains' points.
        """
        return np.asarray(self.animation.guides[i])

    def identity(self) -> str:
        """A hash of the animation: its guides of every frame, its rest groom and fps.

        Returns
        -------
        str
            SHA-256, 64 hex digits (what :func:`~hairvtk.sweep.farm.job_key` hashes with the job).
        """
        digest = hashlib.sha256()
        digest.update(np.ascontiguousarray(self.animation.guides).tobytes())
        digest.update(self.animation.rest.describe().encode())
        digest.update(repr(self.fps).encode())
        return digest.hexdigest()


class FileFrames:
    """The frames of an animation file (:func:`hairvtk.io.frames.read_animation`), as tasks.

    Each task gets the frame's points; the strands' counts, radius and base go once to
    each worker.

    Parameters
    ----------
    animation_file : hairvtk.io.frames.AnimationFile
        The file read; its ``n_frames`` and ``fps`` are this source's.
    """

    def __init__(self, animation_file):
        self.file = animation_file
        self.n_frames = animation_file.n_frames
        self.fps = animation_file.fps

    def rest(self):
        """The groom of frame 0 (what the camera is framed on).

        Returns
        -------
        hairvtk.Groom
            The file's ``frame(0)``.
        """
        return self.file.frame(0)

    def shared(self):
        """What every worker gets once: the file's topology.

        Returns
        -------
        tuple
            ``("file", topology)``, the :class:`hairvtk.io.frames.Topology` (counts,
            radius, base) that every frame's points are made into a groom with.
        """
        return ("file", self.file.topology())

    def payload(self, i: int):
        """Frame ``i``'s task data: its points.

        Parameters
        ----------
        i : int
            The frame's number, ``0 <= i < n_frames``.

        Returns
        -------
        (n_points, 3) ndarray
            The file's ``points(i)``.
        """
        return self.file.points(i)

    def identity(self) -> str:
        """The file's identity (:meth:`hairvtk.io.frames.AnimationFile.identity`).

        Returns
        -------
        str
            What :func:`~hairvtk.sweep.farm.job_key` hashes with the job.
        """
        return self.file.identity()


def frame_source(animation):
    """:class:`SimulatedFrames` or :class:`FileFrames` for ``animation``.

    Parameters
    ----------
    animation : hairvtk.Animation or hairvtk.io.frames.AnimationFile
        A simulation, or an animation file (anything with ``topology`` and
        ``points``).

    Returns
    -------
    SimulatedFrames or FileFrames
        The frames' source: ``n_frames``, ``fps``, ``rest()``, ``shared()``,
        ``payload(i)`` and ``identity()``.

    Raises
    ------
    TypeError
        ``animation`` is neither.
    """
    from ..groom.dynamics import Animation

    if isinstance(animation, Animation):
        return SimulatedFrames(animation)
    if hasattr(animation, "topology") and hasattr(animation, "points"):
        return FileFrames(animation)
    raise TypeError(f"animation must be a hairvtk.Animation or an animation file "
                    f"(hairvtk.io.frames.read_animation), got {type(animation).__name__}")


# ---------------------------------------------------------------- one frame (on a worker)

#: The shared part this worker holds: ``[key, builder]`` (one animation at a time).
_SHARED: list = [None, None]


def _frame_groom(shared, payload):
    """Frame's groom from the shared part (the rig, or a file's topology) and the frame's data."""
    kind, value = shared
    if kind == "rig":
        return value.groom(payload)
    from ..io.frames import groom_at

    return groom_at(value, payload)


def _worker_threads() -> int:
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return 1
    threads = getattr(worker, "nthreads", None) or getattr(getattr(worker, "state", None),
                                                           "nthreads", None)
    return max(1, int(threads or 1))


def draw_frame(groom, job) -> np.ndarray:
    """One frame's picture ``(height, width, 3)`` uint8, as ``job`` says (VTK or Mitsuba).

    Parameters
    ----------
    groom : hairvtk.Groom
        The frame's groom.
    job : hairvtk.sweep.farm.FrameJob
        The scene; with ``engine="mitsuba"`` Dr.Jit's threads are held to the
        worker's.

    Returns
    -------
    (height, width, 3) ndarray of uint8
        The picture, ``job.window_size`` in size.
    """
    from ..view.scene import Scene

    scene = Scene(groom, lod=job.lod, look=job.look, camera=job.view,
                  window_size=job.window_size, show_base=job.show_base)
    if job.engine == "vtk":
        from ..view.scene_view import still_picture

        return still_picture(scene, anti_aliasing=job.anti_aliasing)
    from ..view import pbr

    threads = _worker_threads()
    with _drjit_threads(threads):
        return pbr.render_scene(scene, spp=job.spp, melanin=job.melanin, variant=job.variant,
                                progress=False)


@contextlib.contextmanager
def _drjit_threads(n: int):
    """Dr.Jit's (Mitsuba's) thread pool held to ``n`` threads: the worker's own."""
    try:
        import drjit
    except ImportError:
        yield
        return
    before = drjit.thread_count()
    drjit.set_thread_count(n)
    try:
        yield
    finally:
        drjit.set_thread_count(before)


def frame_png(image, job, key: str, index: int) -> bytes:
    """``image`` as PNG bytes with the job's key, the frame's number and the scene as text.

    Parameters
    ----------
    image : (height, width, 3) ndarray of uint8
        The frame's picture (:func:`draw_frame`).
    job : hairvtk.sweep.farm.FrameJob
        Written as JSON (:meth:`~hairvtk.sweep.farm.FrameJob.describe`) under ``hairvtk:job``.
    key : str
        The job's key (:func:`~hairvtk.sweep.farm.job_key`), written under ``hairvtk:farm``.
    index : int
        The frame's number, written under ``hairvtk:frame``.

    Returns
    -------
    bytes
        The PNG file's bytes (with ``Software`` set to hairvtk and its version).
    """
    import io

    from PIL import Image, PngImagePlugin

    from .. import __version__

    info = PngImagePlugin.PngInfo()
    text = {JOB_KEY: key, "hairvtk:frame": str(index), "hairvtk:job": json.dumps(job.describe()),
            "Software": f"hairvtk {__version__}"}
    for name, value in text.items():
        info.add_text(name, value)
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buffer, format="PNG", pnginfo=info)
    return buffer.getvalue()


def render_frame(shared, payload, index: int, job, key: str) -> bytes:
    """A frame task: make the frame's groom, draw it, return its PNG bytes.

    Runs on a worker, its BLAS and OpenMP threads held to the worker's.

    Parameters
    ----------
    shared : tuple
        What every worker holds (``shared()`` of :func:`frame_source`'s result):
        ``("rig", rig)`` or ``("file", topology)``.
    payload : ndarray
        The frame's data (``payload(index)``): its guides or its points.
    index : int
        The frame's number.
    job : hairvtk.sweep.farm.FrameJob
        The scene.
    key : str
        The job's key (:func:`~hairvtk.sweep.farm.job_key`).

    Returns
    -------
    bytes
        The frame's PNG (:func:`frame_png`).
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(_worker_threads()):
        groom = _frame_groom(shared, payload)
        return frame_png(draw_frame(groom, job), job, key, index)
