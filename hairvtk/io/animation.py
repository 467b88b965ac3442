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


#: How far an animation's USD curves may stray from the frames' exact centrelines: this
#: fraction of each strand's largest radius, a twentieth of its width (:func:`write_animation_usd`;
#: the file sizes it gives are in ``docs/benchmarks.md``, from ``scripts/bench_usd.py``).
CURVE_TOLERANCE = 0.1


def write_animation_usd(animation, path, *, tolerance: float = CURVE_TOLERANCE) -> Path:
    """Time-sampled ``BasisCurves``: every frame's centrelines, widths and the base.

    The curves are uniform cubic B-splines (``basis = "bspline"``) fitted to
    the frames' clamped quadratic centrelines
    (:func:`hairvtk.nurbs.cubic.fit_strands`): one control point per knot span
    more than the groom has, where that stays within ``tolerance`` of each
    strand's largest radius on every frame, else two or three per span. When
    a strand needs more (or the fit is no smaller), the frames are the exact
    cubic Bezier segments that :func:`hairvtk.io.usd_write.write_groom_usd` writes.
    The largest error over the strands and frames is the layer's
    ``customLayerData["hairvtk:curve_error"]`` (a fraction of the radius; 0
    for Bezier), beside ``"hairvtk:curve_tolerance"``.

    Frames are made one at a time (once per fit tried, and once to write)
    and the layer is saved as it grows (:func:`hairvtk.io.usd_write.write_usd`), so
    the write holds a few frames, never all. Only what changes is
    time-sampled: the points and the extent, and the widths only if a frame's
    radius differs from frame 0's.
    """
    from .._version import __version__
    from ..nurbs.cubic import fit_strands
    from .usd_write import stage_axes, write_usd

    rest = animation.rest
    counts = rest.strands.counts
    radius = np.asarray(rest.radius, dtype=np.float64)

    def grooms():
        yield rest
        for i in range(1, animation.n_frames):  # over the frames, one at a time
            yield animation.frame(i)

    fit = fit_strands(counts, lambda: ((g.control_points, g.radius) for g in grooms()),
                      tolerance=tolerance)
    if fit is None:
        def curves(control):
            return quadratic_to_cubic_bezier(control, counts)[0]
        curve_counts = quadratic_to_cubic_bezier(radius, counts)[1]
    else:
        curves, curve_counts = fit.points, fit.counts
    # a curve's radius never below its strand's thinnest control value (a tip tapering to 0)
    low = np.repeat(np.minimum.reduceat(radius, np.concatenate([[0], np.cumsum(counts)[:-1]])),
                    curve_counts) if len(counts) else np.zeros(0)

    def frames():
        for i, groom in enumerate(grooms()):
            same = i == 0 or np.array_equal(np.asarray(groom.radius), np.asarray(rest.radius))
            yield (curves(np.asarray(groom.control_points, dtype=np.float64)),
                   None if same else np.maximum(curves(np.asarray(groom.radius, np.float64)), low))

    constant = radius.size and np.all(radius == radius[0])
    up_axis, meters_per_unit = stage_axes(rest.metadata)
    meters_per_unit = float(animation.settings.get("meters_per_unit", meters_per_unit))
    return write_usd(path, curves(np.asarray(rest.control_points, np.float64)), curve_counts,
                     basis="bezier" if fit is None else "bspline", up_axis=up_axis,
                     meters_per_unit=meters_per_unit,
                     radius=float(radius[0]) if constant else np.maximum(curves(radius), low),
                     cluster_ids=rest.cluster_ids, base=rest.base,
                     comment=f"hairvtk {__version__}: {animation!r} of {rest.describe()}",
                     frames=frames(), fps=animation.fps,
                     custom_data={"hairvtk:curve_tolerance": float(tolerance),
                                  "hairvtk:curve_error": float(fit.error.max(initial=0.0))
                                  if fit is not None else 0.0})
