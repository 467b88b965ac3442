"""An :class:`~hairvtk.groom.dynamics.Animation` to files: ``.npz``, time-sampled USD, ``.mp4``/``.gif``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..nurbs.cubic import quadratic_to_cubic_bezier
from .atomic import atomic_path, check_output_path
from .usd import USD_SUFFIXES

#: Video outputs (rendered by :func:`hairvtk.view.animation.write_video`).
VIDEO_SUFFIXES = (".mp4", ".gif")
#: Every suffix an animation is written to.
ANIMATION_SUFFIXES = (".npz",) + tuple(s for s in USD_SUFFIXES) + VIDEO_SUFFIXES


def save_animation(animation, path) -> Path:
    """Write ``animation`` to ``path`` (``.npz`` or USD) by its suffix, atomically.

    Videos are pictures: :func:`hairvtk.view.animation.write_video` (what
    :meth:`~hairvtk.groom.dynamics.Animation.save` calls for ``.mp4`` and ``.gif``).
    """
    path = check_output_path(path, suffixes={".npz", *USD_SUFFIXES})
    if path.suffix.lower() == ".npz":
        return write_animation_npz(animation, path)
    return write_animation_usd(animation, path)


def write_animation_npz(animation, path) -> Path:
    """``points (n_frames, n_points, 3)`` float32, ``counts``, ``radius``, ``times``, ``fps``,
    ``guides`` (the simulated chains' frames), ``guide_counts`` (their counts) and ``settings``
    (JSON)."""
    path = Path(path)
    rest = animation.rest
    arrays = dict(points=animation.points, counts=rest.strands.counts.astype(np.int64),
                  radius=np.asarray(rest.radius, np.float32), times=animation.times,
                  fps=np.float64(animation.fps), guides=animation.guides,
                  guide_counts=animation.rig.chains.counts.astype(np.int64),
                  settings=np.array(json.dumps(animation.settings, default=float)))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as handle:
            np.savez_compressed(handle, **arrays)
    return path


def write_animation_usd(animation, path) -> Path:
    """Time-sampled ``BasisCurves``: every frame's centrelines as exact cubic Bezier points
    (as :func:`hairvtk.io.usd.write_groom_usd` writes a still groom), widths and the base."""
    from .. import __version__
    from .usd import write_usd

    rest = animation.rest
    counts = rest.strands.counts
    frames = None
    for i in range(animation.n_frames):  # over the frames
        groom = rest if i == 0 else animation.frame(i)
        bezier, bezier_counts = quadratic_to_cubic_bezier(
            np.asarray(groom.control_points, dtype=np.float64), counts)
        if frames is None:
            frames = np.empty((animation.n_frames,) + bezier.shape, np.float32)
        frames[i] = bezier
    radius = np.asarray(rest.radius, dtype=np.float64)
    constant = radius.size and np.all(radius == radius[0])
    bezier_radius, _ = quadratic_to_cubic_bezier(radius, counts)
    return write_usd(path, frames[0], bezier_counts, basis="bezier", up_axis="Y",
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=rest.cluster_ids, base=rest.base,
                     meters_per_unit=float(animation.settings.get("meters_per_unit", 0.01)),
                     comment=f"hairvtk {__version__}: {animation!r} of {rest.describe()}",
                     time_samples=(frames, animation.fps))
