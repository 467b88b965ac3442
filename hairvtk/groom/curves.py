"""Curves: every strand of a groom in one flat layout, with named attributes.

As Blender's ``CurvesGeometry`` and the ``.hair`` format keep hair: one
``points`` array for all strands, ``offsets`` such that
``points[offsets[i]:offsets[i + 1]]`` are strand ``i``'s points, and
attributes per point (``point_data``) and per curve (``curve_data``). The
paper's generator, the file readers and the modifiers all read and write
this one shape.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import check_array

#: The point (or curve) attributes that hold the strands' own look: ``color`` RGB
#: ``(n, 3)`` in [0, 1] and ``opacity`` ``(n,)`` in [0, 1] (1 - a ``.hair`` file's
#: transparency, USD's ``displayOpacity``). Readers fill them from the file, the
#: modifier stack carries them as it carries the radius, and pictures use them
#: unless a colour is given (:mod:`hairvtk.view.look`).
COLOR, OPACITY = "color", "opacity"

#: The curve attributes that tell guides and children apart (the ``interpolate`` modifier's):
#: ``guide`` ``(n,)`` int8, 1 for a guide; ``closest_guides`` ``(n, k)`` int32, the strands a
#: child follows (indices into the groom's strands, -1 where none) and ``guide_weights``
#: ``(n, k)`` float32, how much of each (summing to 1 over a child's guides).
GUIDE, CLOSEST_GUIDES, GUIDE_WEIGHTS = "guide", "closest_guides", "guide_weights"


class Curves:
    """Polylines of varying point counts in one flat layout.

    Parameters
    ----------
    points : (n_points, 3) array_like
        Every curve's points, one curve after another.
    offsets : (n_curves + 1,) array_like of int
        ``offsets[0] == 0``, non-decreasing, ``offsets[-1] == n_points``.
    point_data : dict of str to (n_points, ...) ndarray, optional
        Per-point attributes, e.g. ``radius``.
    curve_data : dict of str to (n_curves, ...) ndarray, optional
        Per-curve attributes, e.g. ``root``, ``direction``, ``cluster_id``, ``root_uv``.

    Examples
    --------
    >>> import numpy as np
    >>> curves = Curves.from_counts(np.arange(15.0).reshape(5, 3), [2, 3])
    >>> curves.n_curves, curves.counts.tolist(), curves.offsets.tolist()
    (2, [2, 3], [0, 2, 5])
    >>> curves.curve(1)[0].tolist()
    [6.0, 7.0, 8.0]
    """

    def __init__(self, points, offsets, *, point_data=None, curve_data=None):
        points = check_array(points, "points", ndim=2)
        if points.shape[1] != 3:
            raise ValueError(f"points must have shape (n_points, 3), got {points.shape}")
        offsets = np.asarray(offsets)
        if offsets.ndim != 1 or offsets.size < 1 or not np.issubdtype(offsets.dtype, np.integer):
            raise ValueError(f"offsets must be a 1-d integer array of n_curves + 1 values, "
                             f"got {offsets.dtype} shape {offsets.shape}")
        if offsets[0] != 0 or offsets[-1] != len(points) or np.any(np.diff(offsets) < 0):
            raise ValueError(f"offsets must rise from 0 to n_points = {len(points)}, "
                             f"got {offsets[0]} ... {offsets[-1]}")
        self.points = points
        self.offsets = offsets.astype(np.int64, copy=False)
        self.point_data = _checked_data(point_data, len(points), "point_data")
        self.curve_data = _checked_data(curve_data, len(offsets) - 1, "curve_data")

    @classmethod
    def from_counts(cls, points, counts, *, point_data=None, curve_data=None) -> "Curves":
        """Curves from the number of points of each curve, ``(n_curves,)``.

        Parameters
        ----------
        points : (n_points, 3) array_like
            Every curve's points, one curve after another (reshaped to ``(-1, 3)``).
        counts : (n_curves,) array_like of int
            Points of each curve, >= 0, adding up to ``n_points``.
        point_data, curve_data : dict, optional
            As for :class:`Curves`.

        Returns
        -------
        Curves
        """
        counts = np.asarray(counts)
        if counts.ndim != 1 or (counts.size and not np.issubdtype(counts.dtype, np.integer)):
            raise ValueError(f"counts must be a 1-d array of integers, got {counts.dtype} "
                             f"shape {counts.shape}")
        if counts.size and counts.min() < 0:
            raise ValueError(f"counts must be >= 0, got {int(counts.min())}")
        offsets = np.zeros(len(counts) + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        if offsets[-1] != len(np.asarray(points).reshape(-1, 3)):
            raise ValueError(f"counts add up to {int(offsets[-1])} points, "
                             f"but points has {len(np.asarray(points).reshape(-1, 3))}")
        return cls(np.asarray(points).reshape(-1, 3), offsets, point_data=point_data,
                   curve_data=curve_data)

    @classmethod
    def from_array(cls, curves, *, point_data=None, curve_data=None) -> "Curves":
        """Curves of equal point counts from ``(n_curves, n_per_curve, 3)`` (a view, not a copy).

        Parameters
        ----------
        curves : (n_curves, n_per_curve, 3) array_like
        point_data, curve_data : dict, optional
            As for :class:`Curves`.

        Returns
        -------
        Curves
        """
        curves = np.asarray(curves)
        if curves.ndim != 3 or curves.shape[2] != 3:
            raise ValueError(
                f"curves must have shape (n_curves, n_per_curve, 3), got {curves.shape}"
            )
        n, k, _ = curves.shape
        return cls(curves.reshape(n * k, 3), np.arange(n + 1, dtype=np.int64) * k,
                   point_data=point_data, curve_data=curve_data)

    @classmethod
    def _from_checked(cls, points, offsets, *, point_data=None, curve_data=None) -> "Curves":
        """Curves from float64 ``points`` ``(n_points, 3)`` and ``offsets`` checked by the caller.

        For outputs whose points were checked finite where they were made (the modifier
        stack's, block by block): no second pass over them.
        """
        curves = cls.__new__(cls)
        curves.points, curves.offsets = points, offsets
        curves.point_data = _checked_data(point_data, len(points), "point_data")
        curves.curve_data = _checked_data(curve_data, len(offsets) - 1, "curve_data")
        return curves

    @property
    def counts(self) -> np.ndarray:
        """Points per curve, ``(n_curves,)`` int64."""
        return np.diff(self.offsets)

    @property
    def n_curves(self) -> int:
        """Number of curves."""
        return len(self.offsets) - 1

    @property
    def n_points(self) -> int:
        """Number of points over all curves."""
        return len(self.points)

    @property
    def curve_ids(self) -> np.ndarray:
        """The curve of every point, ``(n_points,)`` int64."""
        return np.repeat(np.arange(self.n_curves), self.counts)

    def uniform_count(self) -> int | None:
        """The common point count when every curve has the same, else ``None``.

        Returns
        -------
        int or None
            ``None`` also when there are no curves.
        """
        counts = self.counts
        if counts.size == 0:
            return None
        return int(counts[0]) if np.all(counts == counts[0]) else None

    def as_array(self) -> np.ndarray:
        """Points as ``(n_curves, n_per_curve, 3)`` (a view); curves must have equal counts.

        Returns
        -------
        (n_curves, n_per_curve, 3) ndarray
            A view of :attr:`points`; ``(0, 0, 3)`` without curves.

        Raises
        ------
        ValueError
            When the curves have different point counts.
        """
        k = self.uniform_count()
        if k is None:
            if self.n_curves == 0:
                return self.points.reshape(0, 0, 3)
            raise ValueError(f"curves have different point counts ({int(self.counts.min())} to "
                             f"{int(self.counts.max())}); use .points and .offsets")
        return self.points.reshape(self.n_curves, k, 3)

    def curve(self, index: int) -> np.ndarray:
        """Points of curve ``index``, ``(count, 3)`` (a view).

        Parameters
        ----------
        index : int
            In ``[0, n_curves)``.

        Returns
        -------
        (count, 3) ndarray
            A view of :attr:`points`.
        """
        return self.points[self.offsets[index]:self.offsets[index + 1]]

    def point_attribute_per_point(self, name: str, default) -> np.ndarray:
        """Point attribute ``name``, else the curve attribute repeated per point, else ``default``.

        Parameters
        ----------
        name : str
            An attribute of :attr:`point_data` or :attr:`curve_data` (e.g. ``"radius"``).
        default : float
            The value of every point when neither has ``name``.

        Returns
        -------
        (n_points, ...) ndarray
            The point attribute itself (not a copy), the curve attribute repeated
            ``counts`` times, or ``(n_points,)`` floats of ``default``.
        """
        if name in self.point_data:
            return self.point_data[name]
        if name in self.curve_data:
            return np.repeat(self.curve_data[name], self.counts, axis=0)
        return np.full(self.n_points, default, dtype=float)

    def subset(self, curves) -> "Curves":
        """The curves picked by an index array or boolean mask, attributes kept (vectorized).

        Parameters
        ----------
        curves : array_like of int or (n_curves,) array_like of bool
            Curve indices (in that order, repeats allowed) or a mask.

        Returns
        -------
        Curves
            New arrays: the picked curves' points, point and curve data.
        """
        index = np.arange(self.n_curves)[np.asarray(curves)]
        counts = self.counts[index]
        starts = self.offsets[:-1][index]
        # point indices of the picked curves, without a loop over curves
        first = np.repeat(starts - np.concatenate([[0], np.cumsum(counts)[:-1]]), counts)
        rows = first + np.arange(int(counts.sum()))
        return Curves.from_counts(self.points[rows], counts,
                                  point_data={k: v[rows] for k, v in self.point_data.items()},
                                  curve_data={k: v[index] for k, v in self.curve_data.items()})

    def replace(self, *, points=None, offsets=None, point_data=None, curve_data=None) -> "Curves":
        """A copy with some parts replaced (the arrays not replaced are shared).

        Parameters
        ----------
        points : (n_points, 3) array_like, optional
        offsets : (n_curves + 1,) array_like of int, optional
        point_data : dict of str to (n_points, ...) ndarray, optional
        curve_data : dict of str to (n_curves, ...) ndarray, optional
            Each replaces the part of the same name (as in :class:`Curves`); the
            whole is checked again.

        Returns
        -------
        Curves
        """
        return Curves(self.points if points is None else points,
                      self.offsets if offsets is None else offsets,
                      point_data=self.point_data if point_data is None else point_data,
                      curve_data=self.curve_data if curve_data is None else curve_data)

    def __len__(self) -> int:
        return self.n_curves

    def __repr__(self) -> str:
        counts = self.counts
        span = (f"{int(counts.min())}-{int(counts.max())} points each" if counts.size else "empty")
        return (f"Curves({self.n_curves} curves, {self.n_points} points, {span}; "
                f"point_data {sorted(self.point_data)}, curve_data {sorted(self.curve_data)})")


def median_length(curves: Curves) -> float:
    """The median length of the curves' polygons (1 without curves, or when it is not positive).

    What the views scale lengths by: a loaded groom's modifier sliders and its curl
    frequency (:class:`hairvtk.view.scene.Scene`).

    Parameters
    ----------
    curves : Curves

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> curves = Curves.from_counts(np.array([[0, 0, 0], [0, 2, 0], [0, 0, 0], [0, 1, 0],
    ...                                       [0, 0, 0], [0, 3, 0.0]]), [2, 2, 2])
    >>> median_length(curves)
    2.0
    """
    if not curves.n_curves:
        return 1.0
    points = np.asarray(curves.points, dtype=float)
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    offsets = np.asarray(curves.offsets)
    cumulative = np.concatenate([[0.0], np.cumsum(edges)])
    lengths = cumulative[offsets[1:] - 1] - cumulative[offsets[:-1]]
    value = float(np.median(lengths))
    return value if value > 0 and math.isfinite(value) else 1.0


def _checked_data(data, n, name) -> dict:
    checked = {}
    for key, values in (data or {}).items():
        values = np.asarray(values)
        if values.ndim == 0 or len(values) != n:
            raise ValueError(f"{name}[{key!r}] must have {n} rows, got shape {values.shape}")
        checked[str(key)] = values
    return checked
