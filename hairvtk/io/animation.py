"""An :class:`~hairvtk.groom.dynamics.Animation` to files.

``.npz``, time-sampled USD, ``.mp4``/``.gif``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .atomic import atomic_path, check_output_path
from .usd import USD_SUFFIXES

#: Video outputs (rendered by :func:`hairvtk.view.animation.write_video`).
VIDEO_SUFFIXES = (".mp4", ".gif")
#: Every suffix an animation is written to.
ANIMATION_SUFFIXES = (".npz",) + tuple(s for s in USD_SUFFIXES) + (".abc",) + VIDEO_SUFFIXES


def save_animation(animation, path) -> Path:
    """Write ``animation`` to ``path`` by its suffix, atomically.

    ``.npz``, USD or Alembic ``.abc``.

    Videos are pictures: :func:`hairvtk.view.animation.write_video` (what
    :meth:`~hairvtk.groom.dynamics.Animation.save` calls for ``.mp4`` and ``.gif``).

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
        The simulated frames.
    path : str or Path
        ``.npz``, ``.usd``, ``.usda``, ``.usdc`` or ``.abc`` (any case).

    Returns
    -------
    Path
        ``path``, written.

    Raises
    ------
    hairvtk.io.OutputError
        Another suffix, or a folder that is missing or not writable (nothing is written).
    """
    path = check_output_path(path, suffixes={".npz", ".abc", *USD_SUFFIXES})
    if path.suffix.lower() == ".npz":
        return write_animation_npz(animation, path)
    if path.suffix.lower() == ".abc":  # time samples of the curves (hairvtk.io.alembic)
        from .alembic import write_animation_abc

        return write_animation_abc(animation, path)
    return write_animation_usd(animation, path)


def write_animation_npz(animation, path) -> Path:
    """The arrays of an animation's ``.npz``, for :func:`hairvtk.io.frames.read_animation`.

    ``points (n_frames, n_points, 3)`` float32, ``counts``, ``radius``, ``times``, ``fps``,
    ``guides`` (the simulated chains' frames), ``guide_counts`` (their counts), ``settings`` (JSON)
    and ``groom`` (JSON: ``through_points``, ``samples_along``, ``samples_around`` and the
    ``params`` that make the base).

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
        The simulated frames.
    path : str or Path
        The ``.npz`` file, written atomically (the suffix is not checked here:
        :func:`save_animation` does).

    Returns
    -------
    Path
        ``path``, written.
    """
    path = Path(path)
    rest = animation.rest
    groom = {"through_points": bool(rest.through_points), "samples_along": int(rest.samples_along),
             "samples_around": int(rest.samples_around),
             "params": None if rest.params is None else rest.params.to_dict()}
    arrays = dict(points=animation.points, counts=rest.strands.counts.astype(np.int64),
                  radius=np.asarray(rest.radius, np.float32), times=animation.times,
                  fps=np.float64(animation.fps), guides=animation.guides,
                  guide_counts=animation.rig.chains.counts.astype(np.int64),
                  settings=np.array(json.dumps(animation.settings, default=float)),
                  groom=np.array(json.dumps(groom, default=float)))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as handle:
            np.savez_compressed(handle, **arrays)
    return path


def write_animation_usd(animation, path) -> Path:
    """Time-sampled linear ``BasisCurves``: every frame's strands, their widths, the base.

    The stage is the groom's (:func:`hairvtk.io.usd_write.write_groom_stage` of
    :func:`hairvtk.io.pipeline.groom_attributes` of frame 0), and each frame
    gives its strands' points on the centreline
    (:func:`hairvtk.io.pipeline.strand_points`, the same counts every
    frame): what Unreal's USD import makes a groom cache of, since it reads
    a curve's points as its vertices whatever its basis. Frames are made one
    at a time and the layer is saved as it grows, so the write holds a few
    frames, never all. Only what changes is time-sampled: the points and the
    extent, and the widths only if a frame's radius differs from frame 0's.

    Parameters
    ----------
    animation : hairvtk.groom.dynamics.Animation
        The simulated frames; ``settings["meters_per_unit"]``, where given, is the stage's.
    path : str or Path
        ``.usd``, ``.usda`` or ``.usdc``, written atomically.

    Returns
    -------
    Path
        ``path``, written.
    """
    from .._version import __version__
    from .pipeline import groom_attributes, strand_points
    from .usd_write import write_groom_stage

    rest = animation.rest
    values = groom_attributes(rest)
    meters_per_unit = animation.settings.get("meters_per_unit")
    if meters_per_unit is not None:
        values["meters_per_unit"] = float(meters_per_unit)

    def frames():
        """Each frame's ``(n_points, 3)`` points and its radius (None: frame 0's), in order."""
        for i in range(animation.n_frames):  # over the frames, one at a time
            groom = rest if i == 0 else animation.frame(i)
            points, _, radius = strand_points(groom)
            same = i == 0 or np.array_equal(np.asarray(groom.radius), np.asarray(rest.radius))
            yield points, None if same else radius

    return write_groom_stage(path, values, frames=frames(), fps=animation.fps,
                             comment=f"hairvtk {__version__}: {animation!r} of {rest.describe()}")
