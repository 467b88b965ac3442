"""What ``hairvtk simulate`` and ``render`` share to draw on Dask (:mod:`hairvtk.sweep.farm`)."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path

from ..values import TextError, parse_int
from .options import CommandError


def add_cluster_options(parser, what: str = "the frames") -> None:
    """``--workers N`` and ``--scheduler ADDRESS``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the options go in a group "cluster (Dask)".
    what : str, default: "the frames"
        What is rendered, in the options' help (``render WHAT on ...``).
    """
    group = parser.add_argument_group("cluster (Dask)")
    group.add_argument("--workers", default=None, metavar="N",
                       help=f"render {what} on a local Dask cluster of N single-threaded worker "
                            f"processes (default for --engine mitsuba: one per core)")
    group.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help=f"render {what} on an existing Dask scheduler, e.g. tcp://host:8786")


def parse_workers(text):
    """``--workers`` as an int (or None); errors name it.

    Parameters
    ----------
    text : str or None
        The option's text, None when it was not given.

    Returns
    -------
    int or None
        The worker count, ``1 <= n <= 1024``; None for None.

    Raises
    ------
    CommandError
        ``text`` is not an integer between 1 and 1024.
    """
    if text is None:
        return None
    try:
        value = parse_int(text, "--workers")
    except TextError:
        value = None
    if value is None or not 1 <= value <= 1024:
        raise CommandError(f"--workers must be an integer between 1 and 1024, got {text!r}")
    return value


def is_folder_output(text) -> bool:
    """Whether ``-o`` names a folder of frames: ending in ``/``, a folder, or no suffix.

    Parameters
    ----------
    text : str or Path
        The ``-o`` option's value.

    Returns
    -------
    bool
        True when it ends in ``/`` (or a backslash), is an existing folder, or has no suffix.
    """
    path = Path(text)
    return str(text).endswith(("/", "\\")) or path.is_dir() or not path.suffix


def check_cluster(workers, scheduler) -> None:
    """``--workers`` with ``--scheduler`` refused; the sweep extra required.

    Parameters
    ----------
    workers : int or None
        ``--workers`` (:func:`parse_workers`).
    scheduler : str or None
        ``--scheduler``.

    Raises
    ------
    CommandError
        Both are given, or the sweep extra (Dask) is not installed.
    """
    if workers is not None and scheduler is not None:
        raise CommandError(f"--workers applies to the local cluster only, not with --scheduler "
                           f"{scheduler!r} (its workers are started with 'dask worker')")
    from ..sweep.engine import MissingExtraError, require_extra

    try:
        require_extra()
    except MissingExtraError as error:
        raise CommandError(str(error)) from None


@contextlib.contextmanager
def cluster(workers, scheduler):
    """A ``distributed.Client`` on ``scheduler``, or on a new LocalCluster of ``workers``.

    Parameters
    ----------
    workers : int or None
        Worker processes of the local cluster (None: the default of
        :func:`hairvtk.sweep.local_client`); unused with ``scheduler``.
    scheduler : str or None
        An existing scheduler's address (``tcp://host:8786``), or None for a local
        cluster.

    Yields
    ------
    distributed.Client
        Closed on leaving (with its local cluster, if one was made).

    Raises
    ------
    CommandError
        The cluster cannot be made or reached.
    """
    from ..sweep.engine import SweepError, _close, connect, local_client

    try:
        client = connect(scheduler) if scheduler is not None else local_client(workers)
    except SweepError as error:
        raise CommandError(f"--{error}") from None
    try:
        yield client
    finally:
        if scheduler is None:
            _close(client)
        else:
            client.close()


def render_frames(animation, output, job, *, workers, scheduler) -> int:
    """Draw ``animation``'s frames on the cluster into ``output``; print what was done.

    Parameters
    ----------
    animation : hairvtk.Animation or hairvtk.io.frames.AnimationFile
        A simulation or a saved animation.
    output : str or Path
        ``OUT.mp4``, ``OUT.gif`` or a folder of frames.
    job : hairvtk.sweep.farm.FrameJob
        The scene (:func:`hairvtk.sweep.farm.make_job`).
    workers : int or None
        Worker processes of a local cluster (:func:`cluster`).
    scheduler : str or None
        An existing scheduler's address, or None.

    Returns
    -------
    int
        The exit status: 0, or 1 when frames failed twice (each named with its error on
        stderr; no video is written).
    """
    from ..sweep.farm import FramesFailedError, render_animation

    progress = sys.stderr.isatty()
    with cluster(workers, scheduler) as client:
        try:
            report = render_animation(animation, output, job, client=client, progress=progress)
        except FramesFailedError as error:
            report = getattr(error, "report", None)
            if report is not None and report.skipped:
                print(f"skipped {report.skipped} frames already in {report.folder}")
            for number, message in error.failed.items():
                print(f"hairvtk: frame {number}: {message}", file=sys.stderr)
            print(f"hairvtk: {error}; no video written", file=sys.stderr)
            return 1
    if report.skipped:
        print(f"skipped {report.skipped} of {report.n_frames} frames already in {report.folder}")
    how = f"{job.engine}" + (f", {job.spp} spp" if job.engine == "mitsuba" else "")
    where = report.video if report.video is not None else report.folder
    print(f"wrote {where} ({report.n_frames} frames, {report.rendered} rendered now, "
          f"{job.window_size[0]}x{job.window_size[1]}, {how}; frames in {report.folder})")
    return 0
