"""The groom: strand curves, the base they stand on, and their NURBS tubes.

:func:`~hairvtk.groom.growing.grow` makes the paper's groom; :meth:`Groom.from_curves` makes one
from any curves (a file, a tracker, guides). Both give the same :class:`Groom`: a
:class:`~hairvtk.groom.Curves` of strands plus the tube settings. The
tessellation (:mod:`hairvtk.groom.tubes`) is evaluated on first use, and
meshes (:attr:`Groom.surface`, :attr:`Groom.centerlines`, :attr:`Groom.base`)
are built by :mod:`hairvtk.mesh` on first access: nothing here imports VTK.
"""

from __future__ import annotations

import json
import sys
from functools import cached_property

import numpy as np

from .._checks import check_array, check_choice, check_int
from ..nurbs.sweep import SPAN
from . import topology, tubes
from ._pages import alongside
from .curves import COLOR, OPACITY, Curves
from .memory import check_tube_memory, tube_bytes
from .params import BASES, RINGS
from .shapes import base_shape

__all__ = ["Groom"]


class Groom:
    """Strands as curves with attributes, their NURBS tubes, and the base under them.

    Parameters
    ----------
    strands : Curves
        The strands. ``point_data["radius"]`` is the tube radius at every
        point (default 1); ``curve_data`` may hold ``root`` and ``direction``
        ``(n, 3)``, ``cluster_id`` ``(n,)`` and ``root_uv`` ``(n, 2)``.
    through_points : bool, default: False
        The centreline passes through the points (``True``) or takes them as
        its control points (``False``, the paper's ring centres).
    base : Shape or None, default: None
        The base as arrays (:func:`~hairvtk.groom.shapes.base_shape`); ``None``: no base.
    params : HairParams or None, default: None
        The parameters a grown groom was grown from.
    samples_along, samples_around : int, default: 20
        Tessellation of every tube.
    rings : {"aligned", "translate"}, default: "aligned"
        How each tube's circles turn (:func:`hairvtk.groom.tubes.ring_frames`):
        perpendicular to the centreline, or the paper's translated circle.
    metadata : dict, optional
        Anything worth keeping with the groom (its source, counts a reader skipped).

    Attributes
    ----------
    strands : Curves
        The strands, as given.
    params : HairParams or None
        The parameters of a grown groom.
    shape : Shape or None
        The base as arrays.
    metadata : dict
        A copy of ``metadata`` (empty by default).
    """

    def __init__(self, strands: Curves, *, through_points: bool = False, base=None, params=None,
                 samples_along: int = 20, samples_around: int = 20, rings: str = "aligned",
                 metadata: dict | None = None):
        if not isinstance(strands, Curves):
            raise TypeError(f"strands must be a hairvtk.groom.Curves, got {type(strands).__name__}")
        if strands.n_curves and strands.counts.min() < 2:
            index = int(np.argmin(strands.counts))
            raise ValueError(f"counts must be >= 2 points per strand, "
                             f"got {int(strands.counts[index])} for strand {index}")
        self.strands = strands
        self.through_points = bool(through_points)
        self.shape = base
        self.params = params
        self.samples_along = check_int(samples_along, "samples_along", minimum=3,
                                       maximum=tubes.MAX_SAMPLES)
        self.samples_around = check_int(samples_around, "samples_around", minimum=3,
                                        maximum=tubes.MAX_SAMPLES)
        self.rings = check_choice(rings, "rings", RINGS)
        self.metadata = dict(metadata or {})
        self._points = self._normals = self._topology = None

    # ------------------------------------------------------------ from any curves

    @classmethod
    def from_curves(cls, points, counts, *, radius=1.0, base=None, cluster_ids=None,
                    through_points: bool = True, samples_along: int | None = None,
                    samples_around: int = 20, rings: str = "aligned",
                    metadata: dict | None = None, color=None, opacity=None) -> "Groom":
        """A groom from any curves: every strand becomes the paper's twisted NURBS cylinder.

        Parameters
        ----------
        points : (n_points, 3) array_like
            Every strand's points, root first, one strand after another.
        counts : (n_strands,) array_like of int
            Points per strand, each >= 2.
        radius : float, (n_strands,) or (n_points,) array_like, default: 1.0
            Tube radius: one for all, per strand, or per point (taper).
        base : {"plane", "sphere", "torus"}, Shape or None, default: None
            The base under the hair; the roots' directions are its normal at
            the nearest base vertex, their texture coordinates (``root_uv``)
            those of the base's nearest point to each root
            (:func:`hairvtk.groom.project_roots`). A named base is fitted to the roots
            (:func:`hairvtk.groom.fit.fit_base`: the least-squares sphere,
            the roots' plane, the torus around their axis); a
            :class:`~hairvtk.groom.shapes.Shape` (``base_shape("sphere",
            size=...)``, a mesh file's :func:`hairvtk.mesh.bases.mesh_shape`)
            is used as it is. ``None``: no base.
        cluster_ids : (n_strands,) array_like of int, optional
            Clusters of the strands (default: none, ``-1``).
        through_points : bool, default: True
            ``True``: the centreline passes through the points (global
            interpolation, :func:`hairvtk.groom.tubes.interpolation_matrix`),
            for measured hair. ``False``: the points are the centreline's
            control points, as the paper's ring centres are.
        samples_along : int, optional
            Samples along every tube. Default: the curves' own detail, one
            per point of the longest strand and at least 20
            (:func:`hairvtk.groom.tubes.own_samples_along`), so strands of
            many points (a file's tight curls) are drawn as they are, not as
            20-sample zig-zags. A number given wins.
        samples_around : int, default: 20
            Samples around every tube.
        rings : {"aligned", "translate"}, default: "aligned"
        metadata : dict, optional
        color : (3,), (n_strands, 3) or (n_points, 3) array_like, optional
            The strands' own RGB colour in [0, 1]: one for all, per strand or
            per point. Kept as ``strands.point_data["color"]``; pictures use
            it unless they are given a colour (:mod:`hairvtk.view.look`).
            Default: none (pictures use their default colour).
        opacity : float, (n_strands,) or (n_points,) array_like, optional
            The strands' own opacity in [0, 1] (1 opaque), kept as
            ``point_data["opacity"]``.

        Returns
        -------
        Groom
            Untessellated: its tubes are made on first use of :attr:`points`
            (or by :meth:`tessellate`).

        Examples
        --------
        >>> import numpy as np
        >>> from hairvtk import Groom
        >>> points = [[0, 0, 0], [0, 1, 0], [0, 2, 0], [1, 0, 0], [1, 1, 0.5], [1, 2, 0], [1, 3, 0]]
        >>> groom = Groom.from_curves(points, [3, 4], radius=0.1, color=(0.9, 0.8, 0.5))
        >>> groom.n_strands, groom.points.shape, groom.color.shape
        (2, (2, 20, 20, 3), (7, 3))
        >>> np.allclose(groom.spines[1, -1], [1, 3, 0])  # through the last point
        True
        """
        points = check_array(points, "points", shape=(None, 3))
        counts = np.asarray(counts)
        if counts.ndim != 1 or (counts.size and not np.issubdtype(counts.dtype, np.integer)):
            raise ValueError(f"counts must be a 1-d array of integers, got {counts.dtype} "
                             f"shape {counts.shape}")
        if counts.size and counts.min() < 2:
            index = int(np.argmin(counts))
            raise ValueError(f"counts must be >= 2 points per strand, got {int(counts[index])} "
                             f"for strand {index}")
        if int(counts.sum()) != len(points):
            raise ValueError(f"counts add up to {int(counts.sum())} points, but points has "
                             f"{len(points)}")
        n, n_points = len(counts), len(points)  # the tubes' memory is checked when made
        if samples_along is None:
            samples_along = tubes.own_samples_along(counts)
        radius = _per_point(radius, counts, n_points)
        offsets = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        roots = points[offsets[:-1]]
        first = points[offsets[:-1] + 1] - roots
        length = np.linalg.norm(first, axis=1, keepdims=True)
        directions = np.divide(first, length, out=np.zeros_like(first), where=length > 0)
        curve_data = {"root": roots, "direction": directions}
        if cluster_ids is not None:
            ids = check_array(cluster_ids, "cluster_ids", shape=(n,), dtype=np.int64)
            curve_data["cluster_id"] = ids.astype(np.int32)
        shape = None
        if base is not None:
            if isinstance(base, str) and base in BASES and n:
                from .fit import fit_base

                shape = fit_base(base, roots, directions)
            elif hasattr(base, "faces"):
                shape = base
            elif isinstance(base, str) and base in BASES:  # no strands to fit it to
                shape = base_shape(base)
            else:
                raise ValueError(f"base must be one of {', '.join(BASES)}, a Shape or None, got "
                                 f"{base!r}; a mesh file is read above the groom layer: "
                                 f"hairvtk.mesh.bases.mesh_shape(path) (hairvtk.load reads it)")
            if n:
                from scipy.spatial import cKDTree

                from .attach import project_roots

                _, nearest = cKDTree(shape.points).query(roots)
                curve_data["direction"] = np.asarray(shape.normals)[nearest]
                # where each root is on the base: its nearest point there (exact, not a vertex's)
                curve_data["root_uv"] = project_roots(shape, roots)[0]
        point_data = {"radius": radius}
        for key, values, width in ((COLOR, color, 3), (OPACITY, opacity, 1)):
            if values is not None:
                point_data[key] = _look_per_point(values, key, counts, n_points, width)
        strands = Curves(points, offsets, point_data=point_data, curve_data=curve_data)
        return cls(strands, through_points=through_points, base=shape,
                   samples_along=samples_along, samples_around=samples_around, rings=rings,
                   metadata=metadata)

    # ------------------------------------------------------------ the strands' arrays

    @property
    def n_strands(self) -> int:
        """Number of strands.

        Returns
        -------
        int
            ``strands.n_curves``.
        """
        return self.strands.n_curves

    @property
    def roots(self) -> np.ndarray:
        """Root points ``(n_strands, 3)``: on the base, the first point of each strand.

        Returns
        -------
        (n_strands, 3) ndarray
            ``strands.curve_data["root"]`` when set, else each strand's first point.
        """
        return self.strands.curve_data.get("root", self.strands.points[self.strands.offsets[:-1]])

    @property
    def directions(self) -> np.ndarray:
        """Unit growth directions ``(n_strands, 3)``: the base normal at the root.

        Returns
        -------
        (n_strands, 3) ndarray
            ``strands.curve_data["direction"]`` (a :exc:`KeyError` when the groom has none).
        """
        return self.strands.curve_data["direction"]

    @property
    def cluster_ids(self) -> np.ndarray:
        """Cluster of every strand ``(n_strands,)`` int32; ``-1`` where there are no clusters.

        Returns
        -------
        (n_strands,) int32 ndarray
            Cluster ids, all ``-1`` for a groom without clusters.
        """
        ids = self.strands.curve_data.get("cluster_id")
        return np.full(self.n_strands, -1, dtype=np.int32) if ids is None else ids

    @property
    def root_uv(self) -> np.ndarray | None:
        """Texture coordinates ``(n_strands, 2)`` of the roots on the base (None without one).

        Returns
        -------
        (n_strands, 2) ndarray or None
            ``(u, v)`` in ``[0, 1]`` of each root on the base.
        """
        return self.strands.curve_data.get("root_uv")

    @property
    def radius(self) -> np.ndarray:
        """Tube radius at every point of :attr:`strands`, ``(n_points,)``.

        Returns
        -------
        (n_points,) ndarray
            The strands' ``radius`` point attribute (or curve attribute, repeated
            per point); 1 where they have none.
        """
        return self.strands.point_attribute_per_point("radius", 1.0)

    @property
    def color(self) -> np.ndarray | None:
        """The strands' own RGB colour at every point of :attr:`strands`, ``(n_points, 3)``.

        A file's, or given to :meth:`from_curves`; ``None`` when they have none.

        Returns
        -------
        (n_points, 3) ndarray or None
            RGB in ``[0, 1]``.
        """
        if COLOR not in self.strands.point_data and COLOR not in self.strands.curve_data:
            return None
        return self.strands.point_attribute_per_point(COLOR, 0.0)

    @property
    def opacity(self) -> np.ndarray | None:
        """The strands' own opacity at every point, ``(n_points,)``; None when they have none.

        Returns
        -------
        (n_points,) ndarray or None
            Opacity in ``[0, 1]``, 1 opaque.
        """
        if OPACITY not in self.strands.point_data and OPACITY not in self.strands.curve_data:
            return None
        return self.strands.point_attribute_per_point(OPACITY, 1.0)

    @cached_property
    def control_points(self) -> np.ndarray:
        """Centreline control points ``(n_points, 3)``, laid out as :attr:`strands`.

        Returns
        -------
        (n_points, 3) ndarray
            The points themselves, or the control points of the centrelines
            through them (``through_points``, :func:`hairvtk.groom.tubes.control_points`);
            computed once.
        """
        return tubes.control_points(self.strands, through_points=self.through_points)

    @property
    def ring_centers(self) -> np.ndarray:
        """Control points ``(n_strands, k, 3)`` when every strand has ``k``.

        ``k`` is the paper's ``parts + 1``.

        Returns
        -------
        (n_strands, k, 3) ndarray
            :attr:`control_points` strand by strand.

        Raises
        ------
        ValueError
            If the strands do not all have the same number of points.
        """
        return self.strands.replace(points=self.control_points).as_array()

    @property
    def offsets(self) -> np.ndarray:
        """Ring centres relative to the root, ``(n_strands, k, 3)``.

        Returns
        -------
        (n_strands, k, 3) ndarray
            :attr:`ring_centers` minus :attr:`roots`.
        """
        return self.ring_centers - self.roots[:, None, :]

    @cached_property
    def spines(self) -> np.ndarray:
        """Centrelines at the tessellation's ``u``: ``(n_strands, samples_along, 3)``.

        Returns
        -------
        (n_strands, samples_along, 3) float64 ndarray
            ``sample_centerlines(samples_along)``, computed once.
        """
        return self.sample_centerlines(self.samples_along)

    def sample_centerlines(self, n_samples: int) -> np.ndarray:
        """Centrelines at ``n_samples`` even parameters: ``(n_strands, n_samples, 3)``.

        Parameters
        ----------
        n_samples : int
            Samples along each strand, root and tip included (at least 2).

        Returns
        -------
        (n_strands, n_samples, 3) float ndarray
            Points of every centreline at ``u = i / (n_samples - 1)``.
        """
        n_samples = check_int(n_samples, "n_samples", minimum=2)
        return tubes.sample_centerlines(self.strands, self.control_points,
                                        tubes.along_parameters(n_samples))

    @cached_property
    def tangents(self) -> np.ndarray:
        """Unit centreline tangents at the tessellation's ``u``, like :attr:`spines`.

        They are the NURBS derivative, normalized.

        Returns
        -------
        (n_strands, samples_along, 3) float64 ndarray
            Unit tangents, computed once.
        """
        u = tubes.along_parameters(self.samples_along)
        return tubes.sample_centerlines(self.strands, self.control_points, u, derivative=True)

    @property
    def spine_radius(self) -> np.ndarray:
        """Tube radius at every spine sample, ``(n_strands, samples_along)``.

        The radii's B-spline, evaluated at the tessellation's ``u``.

        Returns
        -------
        (n_strands, samples_along) float64 ndarray
            Radii along every spine.
        """
        u = tubes.along_parameters(self.samples_along)
        return tubes.sample_centerlines(self.strands, self.radius, u)

    # ------------------------------------------------------------ the tubes

    def tessellate(self, *, progress: bool | None = None) -> "Groom":
        """Evaluate the strand surfaces (once); returns the groom.

        Parameters
        ----------
        progress : bool, optional
            A tqdm bar (default: for large grooms on a terminal).

        Returns
        -------
        Groom
            ``self``, with :attr:`points`, :attr:`normals` and :meth:`topology` made.

        Raises
        ------
        MemoryLimitError
            The tubes would take more than the memory limit (``params.max_memory``,
            default half the available memory); checked before they are made.
        """
        if self._points is None:
            if progress is None:
                progress = self.n_strands >= 32 * SPAN and sys.stderr.isatty()
            n, along, around = self.n_strands, self.samples_along, self.samples_around
            # the memory guard: the tubes of a groom from curves, or made for its curves, are
            # counted here, when they are made
            check_tube_memory(n, len(self.strands.points), along, around,
                              limit=None if self.params is None else self.params.max_memory,
                              source="the groom's strands")

            def work():
                return tubes.tessellate(self.strands, self.control_points, self.radius,
                                        rings=self.rings, samples_along=along,
                                        samples_around=around, progress=progress)

            def side():
                return topology.strand_topology(n, along, around, self.cluster_ids)

            (self._points, self._normals), self._topology = alongside(
                work, side, n_bytes=n * tube_bytes(1, 0, along, around, working=False))
        return self

    def topology(self) -> dict:
        """The mesh's cells and point data (:func:`hairvtk.groom.topology.strand_topology`), once.

        Returns
        -------
        dict of str to ndarray
            ``strips`` (int32 triangle strips), ``TCoords`` (float32 ``(s, t)``), ``s``
            (float32), ``strand_id`` and ``cluster_id`` (int32), one row per surface
            point, strand-major.
        """
        if self._topology is None:
            self._topology = topology.strand_topology(self.n_strands, self.samples_along,
                                                      self.samples_around, self.cluster_ids)
        return self._topology

    @property
    def points(self) -> np.ndarray:
        """Strand surface points ``(n_strands, samples_along, samples_around, 3)`` float32.

        Returns
        -------
        (n_strands, samples_along, samples_around, 3) float32 ndarray
            The tubes' points, tessellated on first use (:meth:`tessellate`).
        """
        return self.tessellate()._points

    @property
    def normals(self) -> np.ndarray:
        """Unit surface normals ``S_u x S_v``, same shape as :attr:`points`, float32.

        Returns
        -------
        (n_strands, samples_along, samples_around, 3) float32 ndarray
            The tubes' unit normals, tessellated on first use (:meth:`tessellate`).
        """
        return self.tessellate()._normals

    @property
    def base_kind(self) -> str | None:
        """``"plane"``, ``"sphere"``, ``"torus"``, ``"mesh"`` or ``None``.

        Returns
        -------
        str or None
            The base's ``shape.kind``; ``None`` without a base.
        """
        return None if self.shape is None else self.shape.kind

    def describe(self) -> str:
        """JSON of what made the groom: the parameters, or the metadata of a groom from curves.

        Returns
        -------
        str
            :meth:`HairParams.to_json` of a grown groom; else a JSON object with
            ``from_curves``, ``n_strands``, ``through_points`` and the metadata (keys sorted).
        """
        if self.params is not None:
            return self.params.to_json()
        return json.dumps({"from_curves": True, "n_strands": self.n_strands,
                           "through_points": self.through_points, **self.metadata},
                          sort_keys=True, default=str)

    def __repr__(self):
        p = self.params
        if p is not None:
            head = (f"Groom({self.n_strands} strands, base={p.base!r}, style={p.style!r}, "
                    f"parts={p.parts}, seed={p.seed})")
        else:
            head = (f"Groom({self.n_strands} strands from curves, {self.strands.n_points} points, "
                    f"base={self.base_kind!r})")
        rows = self._summary()
        width = max(len(name) for name, _ in rows)
        return head + "".join(f"\n  {name:<{width}}  {value}" for name, value in rows)

    def _summary(self) -> list:
        """``(name, text)`` rows of the repr and the notebook table: counts, parameters, bounds."""
        ids = self.cluster_ids
        clusters = int(np.unique(ids[ids >= 0]).size)
        rows = [("strands", f"{self.n_strands:,} in {clusters:,} clusters" if clusters
                 else f"{self.n_strands:,}"),
                ("curve points", f"{self.strands.n_points:,}"),
                ("tessellation", f"{self.samples_along} x {self.samples_around} per strand "
                                 f"({self.n_strands * self.samples_along * self.samples_around:,} "
                                 f"surface points), rings {self.rings!r}"),
                ("base", repr(self.base_kind))]
        if self.params is not None:
            rows.append(("parameters", ", ".join(f"{k}={v!r}"
                                                 for k, v in self.params.to_dict().items()
                                                 if v is not None)))
        elif self.metadata:
            metadata = ", ".join(f"{k}={v!r}" for k, v in self.metadata.items())
            rows.append(("metadata", metadata[:300]))
        rows.append(("bounds", self._bounds_text()))
        return rows

    def _bounds_text(self) -> str:
        """The groom's bounds (strand control points plus their radius, and the base)."""
        points = [self.control_points] if self.n_strands else []
        if self.shape is not None:
            points.append(np.asarray(self.shape.points, dtype=float))
        if not points:
            return "empty"
        pad = float(self.radius.max()) if self.n_strands else 0.0
        stacked = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 3) for p in points])
        low, high = stacked.min(axis=0) - pad, stacked.max(axis=0) + pad
        return "  ".join(f"{axis} [{lo:.4g}, {hi:.4g}]" for axis, lo, hi in zip("xyz", low, high))

    def _repr_html_(self) -> str:
        """The notebook's table: counts, parameters and bounds."""
        import html

        rows = self._summary()
        if self.params is not None:  # one row per parameter
            rows = [row for row in rows if row[0] != "parameters"]
            rows[-1:-1] = [(k, repr(v)) for k, v in self.params.to_dict().items()]
        body = "".join(f"<tr><th style='text-align:left'>{html.escape(name)}</th>"
                       f"<td style='text-align:left'>{html.escape(value)}</td></tr>"
                       for name, value in rows)
        return f"<table><caption>hairvtk.Groom</caption>{body}</table>"


def _look_per_point(values, name, counts, n_points, width) -> np.ndarray:
    """A colour (``width`` 3) or opacity (1) for every point, finite, in [0, 1].

    One for all (a read-only broadcast view, nothing stored per point), per strand, or per point.
    """
    values = check_array(values, name)
    one = values.shape == ((3,) if width == 3 else ())
    row = (width,) if width == 3 else ()
    if not one and values.shape == (len(counts),) + row and len(counts) != n_points:
        values = np.repeat(values, counts, axis=0)
    elif not one and values.shape != (n_points,) + row:
        what = "an RGB triple" if width == 3 else "a number"
        raise ValueError(f"{name} must be {what}, one per strand ({len(counts)}) or one per point "
                         f"({n_points}), got shape {values.shape}")
    if values.size and (values.min() < 0 or values.max() > 1):
        raise ValueError(f"{name} must be in [0, 1], got values from {float(values.min())} to "
                         f"{float(values.max())}")
    return np.broadcast_to(values, (n_points,) + row) if one else values


def _per_point(radius, counts, n_points) -> np.ndarray:
    """A radius for every point from a number, a per-strand or a per-point array."""
    values = check_array(radius, "radius")
    if values.ndim == 0:
        values = np.full(n_points, float(values))
    elif values.shape == (len(counts),) and len(counts) != n_points:
        values = np.repeat(values, counts)
    elif values.shape != (n_points,):
        raise ValueError(f"radius must be a number, one per strand ({len(counts)}) or one per "
                         f"point ({n_points}), got shape {values.shape}")
    if values.size and values.min() <= 0:
        raise ValueError(f"radius must be > 0, got {float(values.min())}")
    return values
