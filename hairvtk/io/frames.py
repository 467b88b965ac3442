"""Saved animations read frame by frame: ``.npz`` (``hairvtk simulate``'s), time-sampled USD.

:func:`read_animation` opens an animation file and gives an
:class:`AnimationFile`: its frame count, frames per second, and each frame's
points (:meth:`AnimationFile.points`) or groom (:meth:`AnimationFile.frame`).
What is the same on every frame (the strands' counts, radius, base and how
the points are taken: :meth:`AnimationFile.topology`) is kept apart from the
frames' points, so a render farm (:mod:`hairvtk.sweep.farm`) sends it once to
each worker and only a frame's points with each task.

- ``.npz``: the archive :func:`hairvtk.io.animation.write_animation_npz` writes
  (``points`` of shape ``(n_frames, n_points, 3)``, ``counts``, ``radius``, ``fps``;
  ``groom``, a JSON of how the points are taken and the parameters that make
  the base, when the archive has it).
- ``.usd``, ``.usda``, ``.usdc``: every ``BasisCurves`` prim's time-sampled
  ``points`` (what :func:`hairvtk.io.animation.write_animation_usd` writes),
  cubic curves sampled as :func:`hairvtk.load` samples them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import numpy as np

from .hair import HairFormatError

#: Suffixes of the animations :func:`read_animation` reads.
ANIMATION_READ_SUFFIXES = (".npz", ".usd", ".usda", ".usdc")
#: Samples per cubic segment of a USD animation's curves (as :func:`hairvtk.load`).
USD_SAMPLES = 4


@dataclasses.dataclass(frozen=True)
class Topology:
    """What every frame of an animation file shares: enough, with a frame's points, for its groom.

    Parameters
    ----------
    counts : (n_strands,) int64 ndarray
        Points per strand.
    radius : float or (n_points,) ndarray
        The strands' radius, one for all or one per point.
    through_points : bool
        Whether the centrelines pass through the points (else the points are control points).
    samples_along, samples_around : int or None
        The tubes' samples along and around each strand (None: the defaults).
    params : dict or None
        The parameters of a grown groom (its base is made from them).
    cubic : list or None
        A USD file's curves: ``[(basis, wrap, counts, n_points), ...]`` per prim, to sample
        each frame's control points as :func:`hairvtk.load` does.
    metadata : dict
        The file's metadata, given to every frame's groom.
    """

    counts: np.ndarray
    radius: object
    through_points: bool
    samples_along: int | None
    samples_around: int | None
    params: dict | None
    cubic: list | None
    metadata: dict


def groom_at(topology: Topology, points):
    """The groom of a frame: ``points`` ``(n_points, 3)`` with the ``topology`` every frame shares.

    Parameters
    ----------
    topology : Topology
    points : (n_points, 3) array_like
        The frame's points (control points of a USD file's curves).

    Returns
    -------
    hairvtk.Groom
    """
    from ..groom.curves import Curves
    from ..groom.growing import make_shape
    from ..groom.model import Groom
    from ..groom.params import HairParams

    points = np.asarray(points, dtype=np.float64)
    counts = topology.counts
    if topology.cubic is not None:
        from ..nurbs.cubic import evaluate_cubic

        pieces, piece_counts, start = [], [], 0
        for basis, wrap, prim_counts, n in topology.cubic:  # over the (few) prims
            sampled, sampled_counts, _ = evaluate_cubic(points[start:start + n], prim_counts,
                                                        basis=basis, wrap=wrap,
                                                        samples_per_segment=USD_SAMPLES)
            pieces.append(sampled)
            piece_counts.append(sampled_counts)
            start += n
        points, counts = np.concatenate(pieces), np.concatenate(piece_counts)
    base = None
    if topology.params is not None:
        base = make_shape(HairParams.from_dict(topology.params))
    radius = topology.radius
    if np.ndim(radius) == 0:
        radius = np.broadcast_to(np.float64(radius), (len(points),))
    options = {}
    if topology.samples_along is not None:
        options["samples_along"] = topology.samples_along
    if topology.samples_around is not None:
        options["samples_around"] = topology.samples_around
    if topology.through_points or base is None:
        return Groom.from_curves(points, counts, radius=radius, base=base,
                                 through_points=topology.through_points,
                                 metadata=dict(topology.metadata), **options)
    strands = Curves.from_counts(points, counts, point_data={"radius": np.asarray(radius)})
    return Groom(strands, through_points=False, base=base, metadata=dict(topology.metadata),
                 **options)


class AnimationFile:
    """An animation file's frames (:func:`read_animation`).

    Made by :func:`read_animation`, not by hand.

    Parameters
    ----------
    path : str or Path
        The file (kept as ``path``, a Path).
    n_frames : int
        Frames in the file (kept as ``n_frames``).
    fps : float
        Frames per second (kept as ``fps``).
    topology : Topology
        What every frame shares (:meth:`topology`).
    frames : callable
        ``frames(i)`` gives frame ``i``'s ``(n_points, 3)`` float32 points.
    digest : str
        The SHA-256 (hex) of the file's bytes (:meth:`identity`).
    """

    def __init__(self, path, n_frames, fps, topology, frames, digest):
        self.path = Path(path)
        self.n_frames = int(n_frames)
        self.fps = float(fps)
        self._topology = topology
        self._frames = frames  # i -> (n_points, 3) float32
        self._digest = digest

    def __len__(self):
        return self.n_frames

    def __repr__(self):
        return (f"AnimationFile({str(self.path)!r}, {self.n_frames} frames at {self.fps:g} fps, "
                f"{len(self._topology.counts)} strands)")

    def topology(self) -> Topology:
        """What every frame shares.

        Returns
        -------
        Topology
            The strands' counts, radius and how their points are taken.
        """
        return self._topology

    def points(self, i: int) -> np.ndarray:
        """Frame ``i``'s points.

        Parameters
        ----------
        i : int
            The frame, from 0 to ``n_frames - 1``.

        Returns
        -------
        (n_points, 3) float32 ndarray
            The points (control points for USD curves).
        """
        from .._checks import check_int

        i = check_int(i, "frame", minimum=0, maximum=self.n_frames - 1)
        return self._frames(i)

    def frame(self, i: int):
        """Frame ``i`` as a groom.

        Parameters
        ----------
        i : int
            The frame, from 0 to ``n_frames - 1``.

        Returns
        -------
        Groom
            The frame's strands with the file's topology.
        """
        return groom_at(self._topology, self.points(i))

    def identity(self) -> str:
        """The file's identity: what a rerun's frames are checked against.

        Returns
        -------
        str
            A SHA-256 (hex) of the file's bytes.
        """
        return self._digest


def _file_digest(path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def is_animation_npz(path) -> bool:
    """Whether ``path`` is an animation ``.npz`` (``points`` of three dimensions, ``fps``).

    Reads only the archive's member list and ``points``' header, not the points.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    bool
        True when it is an ``.npz`` with ``fps`` and a three-dimensional ``points``
        (frames, points, xyz); False otherwise, and for anything that is not a
        readable archive.
    """
    try:
        with np.load(path, allow_pickle=False) as archive:
            if "fps" not in archive.files or "points" not in archive.files:
                return False
            with archive.zip.open("points.npy") as member:
                version = np.lib.format.read_magic(member)
                header = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                          else np.lib.format.read_array_header_2_0)
                shape = header(member)[0]
            return len(shape) == 3
    except Exception:  # noqa: BLE001 - not an archive at all: not an animation
        return False


def is_animation_file(path) -> bool:
    """Whether ``path`` is an animation that :func:`read_animation` reads.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    bool
        True for an animation ``.npz``, or a USD file whose curves' points are
        time-sampled (a still groom's file is not).
    """
    path = Path(str(path))
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_READ_SUFFIXES or not path.is_file():
        return False
    if suffix == ".npz":
        return is_animation_npz(path)
    try:
        from pxr import Usd, UsdGeom
    except ImportError:
        return False
    stage = Usd.Stage.Open(str(path))
    if stage is None:
        return False
    return any(UsdGeom.BasisCurves(p).GetPointsAttr().GetNumTimeSamples() > 1
               for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves))


def read_animation(path, *, max_memory: float | None = None) -> AnimationFile:
    """Open an animation file: ``.npz`` (``hairvtk simulate``'s) or time-sampled USD.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        Bytes the read may allocate (default: half the available memory).

    Returns
    -------
    AnimationFile

    Raises
    ------
    HairFormatError
        One line naming the file and the fault (not an animation, damaged).
    """
    from .load import _check_input

    path = _check_input(path)
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_READ_SUFFIXES:
        raise HairFormatError(f"{str(path)!r} is not an animation hairvtk reads (expected "
                              f"{', '.join(ANIMATION_READ_SUFFIXES)})")
    if suffix == ".npz":
        return _read_npz(path, max_memory)
    return _read_usd(path, max_memory)


def _read_npz(path, max_memory):
    from .arrays import check_read_memory

    where = repr(str(path))

    def bad(what):
        return HairFormatError(f"{where} is not a hairvtk animation .npz: {what}")

    if not is_animation_npz(path):
        raise bad("it has no points of shape (n_frames, n_points, 3) and fps "
                  "(hairvtk simulate -o OUT.npz writes them)")
    with np.load(path, allow_pickle=False) as archive:
        check_read_memory(path, 2 * sum(archive.zip.getinfo(n).file_size
                                        for n in archive.zip.namelist()), max_memory=max_memory)
        points = np.asarray(archive["points"], dtype=np.float32)
        counts = np.asarray(archive["counts"], dtype=np.int64)
        fps = float(archive["fps"])
        radius = np.asarray(archive["radius"], dtype=np.float64) if "radius" in archive.files \
            else np.float64(1.0)
        groom = json.loads(str(archive["groom"])) if "groom" in archive.files else {}
    if points.shape[0] == 0 or int(counts.sum()) != points.shape[1]:
        raise bad(f"counts add up to {int(counts.sum())} points, a frame has {points.shape[1]}")
    if not (np.isfinite(fps) and fps > 0):
        raise bad(f"fps must be a number > 0, got {fps!r}")
    if radius.ndim == 1 and len(radius) == len(counts):
        radius = np.repeat(radius, counts)
    topology = Topology(counts, float(radius) if radius.ndim == 0 else radius,
                        bool(groom.get("through_points", False)), groom.get("samples_along"),
                        groom.get("samples_around"), groom.get("params"), None,
                        {"source": str(path), "format": "hairvtk animation (.npz)"})
    return AnimationFile(path, len(points), fps, topology, lambda i: points[i], _file_digest(path))


def _read_usd(path, max_memory):
    from .arrays import check_read_memory
    from .usd import require_pxr

    require_pxr()
    from pxr import Usd, UsdGeom

    where = repr(str(path))

    def bad(what):
        return HairFormatError(f"{where} is not a hairvtk animation: {what}")

    stage = Usd.Stage.Open(str(path))
    if stage is None:
        raise bad("USD could not open it")
    prims = [UsdGeom.BasisCurves(p) for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)]
    if not prims:
        raise bad("it has no BasisCurves prim")
    attributes = [c.GetPointsAttr() for c in prims]
    times = sorted(set().union(*(a.GetTimeSamples() for a in attributes)))
    if not times:
        raise bad("its points have no time samples (a still groom: hairvtk render FILE draws it)")
    cubic, counts_all, radii, n_points = [], [], [], 0
    for curves in prims:  # over the (few) prims
        counts = np.asarray(curves.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
        n = int(counts.sum())
        kind = curves.GetTypeAttr().Get() or "cubic"
        basis = curves.GetBasisAttr().Get() or "bezier"
        wrap = curves.GetWrapAttr().Get() or "nonperiodic"
        cubic.append((basis if kind == "cubic" else "linear", wrap, counts, n))
        counts_all.append(counts)
        widths = curves.GetWidthsAttr().Get(Usd.TimeCode(times[0]))
        radii.append(None if widths is None or len(widths) == 0 else
                     np.asarray(widths, dtype=np.float64) / 2)
        n_points += n
    check_read_memory(path, 64.0 * USD_SAMPLES * n_points, max_memory=max_memory)
    if any(kind[0] == "linear" for kind in cubic):
        raise bad("its curves are linear; hairvtk's animations are cubic (bspline or bezier)")
    radius_values = [r for r in radii if r is not None]
    radius = float(np.median(np.concatenate(radius_values))) if radius_values else 1.0
    # one width for all: the strands' radius is that (the widths a USD animation writes vary
    # along a tapered strand; the farm draws them at their median, said in the metadata)
    fps = stage.GetTimeCodesPerSecond() or 24.0

    def frame(i, stage=stage):  # the stage kept open with its prims
        return np.concatenate([np.asarray(a.Get(Usd.TimeCode(times[i])), dtype=np.float32)
                               for a in attributes])

    topology = Topology(np.concatenate(counts_all), radius, True, None, None, None, cubic,
                        {"source": str(path), "format": "USD animation", "radius_source":
                         "the median of the file's widths"})
    return AnimationFile(path, len(times), fps, topology, frame, _file_digest(path))
