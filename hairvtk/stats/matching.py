"""How close two grooms are: precision, recall, F1 and strand consistency of matched points.

The strand metric of hair reconstruction papers (NeuralHaircut, GaussianHaircut,
Hair-GS): every strand is a polyline of points with a tangent at each point,
and a point of one groom is *matched* when the other groom has a point within
a distance whose tangent is within an angle of its own.

* **Points.** Each groom's strands, the polylines through their own points
  (``groom.strands.points``: a file's points, a grown groom's ring centres,
  as hairvtk writes them to files), in millimetres, are resampled along their
  arc length: a strand of length ``L`` gets ``ceil(L / spacing) + 1`` points
  evenly spaced, root and tip included, so no two neighbours are more than
  :data:`SPACING` (1 mm) apart and dense and sparse files of the same hair
  give the same points. 1 mm is half the smallest default distance (2 mm):
  a curve's nearest sample is at most 0.5 mm along it from its nearest point,
  which overstates a distance ``d`` by at most ``spacing^2 / (8 d)``, 0.06 mm
  (3 %) at 2 mm. A strand read backwards gives the same points.
* **Directions.** The unit tangent at every resampled point (central
  differences of its neighbours, one-sided at the ends), compared as an
  undirected line (``|cos|``) unless ``directed=True``.
* **Scores** at each threshold ``(distance, angle)`` in millimetres and
  degrees: *precision* is the fraction of the candidate's points matched by the
  reference (distance <= the threshold, angle <= the threshold), *recall* the
  fraction of the reference's points matched by the candidate, *F1* their
  harmonic mean (0 when both are 0), and *strand consistency* the mean over the
  reference strands of the largest share of a strand's points matched by one
  single candidate strand (Hair-GS's definition).
* **Units.** Millimetres come from each groom's ``metadata["meters_per_unit"]``
  (what the USD reader keeps from a stage's ``metersPerUnit``); a grown groom
  is in centimetres, as is a USD stage that does not say (USD's fallback). A
  groom without units (a file of any other format: ``.hair``, ``.data``,
  ``.npz``, ``.vtp``, ``.vtk``; ``Groom.from_curves``) needs ``scale=`` in
  millimetres per unit: nothing is guessed.

Pairs of points are found with scipy's KD-trees (``cKDTree``), in blocks of
reference points bounded by their count of neighbours, so memory stays
bounded; every score is a count, the same whatever the blocks.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .._checks import check_float

#: The default thresholds ``(distance mm, angle degrees)``: those of Hair-GS's public metric code.
DEFAULT_THRESHOLDS = ((2.0, 20.0), (3.0, 30.0), (4.0, 40.0))
#: The resampling spacing in millimetres: no two neighbouring points of a strand are farther apart.
SPACING = 1.0
#: Millimetres per unit of a grown groom (centimetres), and of a USD stage that does not say.
GROWN_MM_PER_UNIT = 10.0
#: Columns of the table :func:`precision_recall` returns, in order.
COLUMNS = ("distance_mm", "angle_deg", "precision", "recall", "f1", "strand_consistency")
#: Most point pairs held at once: a block of reference points has at most this many neighbours
#: (counted generously: the candidate points in the 27 cells of side the largest distance
#: around each point's own).
BLOCK_PAIRS = 1 << 22
#: Most thresholds in one call (one bit each per pair).
MAX_THRESHOLDS = 16


def mm_per_unit(groom) -> float | None:
    """Millimetres per unit of a groom's coordinates, or ``None`` when it has no units.

    Parameters
    ----------
    groom : hairvtk.Groom or hairvtk.groom.Curves

    Returns
    -------
    float or None
        ``1000 * metadata["meters_per_unit"]`` when the groom carries it (a USD
        stage's ``metersPerUnit``); :data:`GROWN_MM_PER_UNIT` (centimetres) for a
        grown groom and for a USD file that does not say (USD's fallback unit);
        ``None`` for every other groom (curves, and files of the formats
        without units: ``.hair``, ``.data``, ``.npz``, ``.vtp``, ``.vtk``).

    Examples
    --------
    >>> from hairvtk import Groom, HairParams, grow
    >>> mm_per_unit(grow(HairParams(clusters=1, strands_per_cluster=2, parts=2)))
    10.0
    >>> groom = Groom.from_curves([[0, 0, 0], [0, 1, 0]], [2])
    >>> mm_per_unit(groom) is None
    True
    >>> groom.metadata["meters_per_unit"] = 1.0
    >>> mm_per_unit(groom)
    1000.0
    """
    metadata = getattr(groom, "metadata", None) or {}
    if metadata.get("meters_per_unit") is not None:
        return 1000.0 * float(metadata["meters_per_unit"])
    if getattr(groom, "params", None) is not None:
        return GROWN_MM_PER_UNIT
    if str(metadata.get("format", "")).startswith("USD"):  # the reader's name of a USD file
        return GROWN_MM_PER_UNIT
    return None


def resample_polylines(points, offsets, *, spacing: float = SPACING):
    """Polylines resampled evenly along their arc length, at most ``spacing`` apart.

    Parameters
    ----------
    points : (n_points, 3) array_like
        Every polyline's points, one after another.
    offsets : (n_curves + 1,) array_like of int
        ``points[offsets[i]:offsets[i + 1]]`` is polyline ``i`` (two points or more).
    spacing : float, default: SPACING
        Largest distance along a polyline between two neighbouring samples, in
        the points' units.

    Returns
    -------
    samples : (n_samples, 3) float ndarray
        Polyline ``i`` of length ``L`` gets ``ceil(L / spacing) + 1`` samples
        (two at least) at even arc lengths, its first and last points included.
    sample_offsets : (n_curves + 1,) int64 ndarray
        As ``offsets``, for the samples.

    Examples
    --------
    >>> samples, offsets = resample_polylines([[0, 0, 0], [0, 2.5, 0], [5, 0, 0], [5, 1, 0]],
    ...                                       [0, 2, 4], spacing=1.0)
    >>> samples[:, 1].round(4).tolist(), offsets.tolist()  # 2.5 long: 4 points; 1 long: 2
    ([0.0, 0.8333, 1.6667, 2.5, 0.0, 1.0], [0, 4, 6])
    """
    points = np.asarray(points, dtype=float)
    offsets = np.asarray(offsets, dtype=np.int64)
    spacing = check_float(spacing, "spacing", minimum=0.0, strict_minimum=True)
    starts, ends = offsets[:-1], offsets[1:]
    n = len(starts)
    if n == 0:
        return np.empty((0, 3)), np.zeros(1, np.int64)
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    step[ends[:-1] - 1] = 0.0  # from one polyline's tip to the next one's root: no length
    arc = np.zeros(len(points))
    np.cumsum(step, out=arc[1:])
    lengths = arc[ends - 1] - arc[starts]
    counts = np.ceil(lengths / spacing).astype(np.int64) + 1
    np.maximum(counts, 2, out=counts)
    sample_offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=sample_offsets[1:])
    strand = np.repeat(np.arange(n), counts)
    k = np.arange(sample_offsets[-1]) - sample_offsets[:-1][strand]
    target = lengths[strand] * (k / (counts[strand] - 1))  # arc length from the root
    local = arc - np.repeat(arc[starts], ends - starts)
    segment = np.searchsorted(arc, arc[starts][strand] + target, side="right") - 1
    np.clip(segment, starts[strand], ends[strand] - 2, out=segment)
    width = local[segment + 1] - local[segment]
    fraction = np.divide(target - local[segment], width, out=np.zeros_like(width),
                         where=width > 0)
    np.clip(fraction, 0.0, 1.0, out=fraction)
    samples = points[segment] + fraction[:, None] * (points[segment + 1] - points[segment])
    last = sample_offsets[1:] - 1
    samples[last] = points[ends - 1]  # the tips exactly
    return samples, sample_offsets


def polyline_tangents(points, offsets) -> np.ndarray:
    """Unit tangents ``(n_points, 3)`` of polylines: central differences, one-sided at the ends.

    A point whose neighbours coincide gets the zero vector (it matches no direction).

    Parameters
    ----------
    points : (n_points, 3) array_like
        The polylines' points, one after another.
    offsets : (n_polylines + 1,) array_like of int
        Polyline ``i`` is ``points[offsets[i]:offsets[i + 1]]``.

    Returns
    -------
    (n_points, 3) ndarray
        The unit tangents (zero where a point's neighbours coincide).

    Examples
    --------
    >>> polyline_tangents([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [0, 3]).round(4).tolist()
    [[1.0, 0.0, 0.0], [0.7071, 0.7071, 0.0], [0.0, 1.0, 0.0]]
    """
    points = np.asarray(points, dtype=float)
    offsets = np.asarray(offsets, dtype=np.int64)
    before = np.arange(len(points)) - 1
    after = np.arange(len(points)) + 1
    before[offsets[:-1]] += 1
    after[offsets[1:] - 1] -= 1
    tangents = points[after] - points[before]
    norms = np.linalg.norm(tangents, axis=1, keepdims=True)
    return np.divide(tangents, norms, out=np.zeros_like(tangents), where=norms > 0)


def check_thresholds(thresholds, name: str = "thresholds") -> tuple:
    """``((distance, angle), ...)`` as floats: distances > 0 mm, angles in (0, 180] degrees.

    Parameters
    ----------
    thresholds : sequence of (float, float)
        ``(distance mm, angle degrees)`` pairs.
    name : str, default: "thresholds"
        The parameter's name, for the error.

    Returns
    -------
    tuple of (float, float)
        The pairs, as floats.

    Raises
    ------
    ValueError
        A pair that is not two numbers in range, naming ``name`` and the value.
    """
    try:
        pairs = [tuple(pair) for pair in thresholds]
    except TypeError:
        raise TypeError(f"{name} must be (distance mm, angle degrees) pairs, "
                        f"got {thresholds!r}") from None
    if not 1 <= len(pairs) <= MAX_THRESHOLDS:
        raise ValueError(f"{name} must hold 1 to {MAX_THRESHOLDS} (distance, angle) pairs, "
                         f"got {len(pairs)}")
    checked = []
    for pair in pairs:
        if len(pair) != 2 or not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                                     for v in pair):
            raise ValueError(f"{name} must be (distance mm, angle degrees) pairs, got {pair!r}")
        distance, angle = float(pair[0]), float(pair[1])
        if not (math.isfinite(distance) and distance > 0):
            raise ValueError(f"{name}: a distance must be a number of millimetres > 0, "
                             f"got {pair[0]!r}")
        if not (math.isfinite(angle) and 0 < angle <= 180):
            raise ValueError(f"{name}: an angle must be in (0, 180] degrees, got {pair[1]!r}")
        checked.append((distance, angle))
    return tuple(checked)


def _scales(scale, reference, candidate) -> tuple:
    """Millimetres per unit of the two grooms, ``scale`` filling in for a groom without units."""
    own = (mm_per_unit(reference), mm_per_unit(candidate))
    names = ("reference", "candidate")
    if scale is None:
        given = (None, None)
    elif isinstance(scale, (tuple, list)):
        if len(scale) != 2:
            raise ValueError(f"scale must be a number of millimetres per unit or a pair "
                             f"(reference, candidate), got {scale!r}")
        given = tuple(scale)
    else:
        if all(units is not None for units in own):
            raise ValueError(f"scale={scale!r} applies to a groom without units, but both "
                             f"carry their own ({own[0]:g} and {own[1]:g} mm per unit)")
        given = tuple(scale if units is None else None for units in own)
    result = []
    for name, groom, units, value in zip(names, (reference, candidate), own, given):
        if value is not None:
            value = check_float(value, "scale", minimum=0.0, strict_minimum=True)
            if units is not None:
                raise ValueError(f"scale for the {name} ({value:g}) applies to a groom without "
                                 f"units, but the {name} carries its own ({units:g} mm per unit)")
            units = value
        if units is None:
            source = (getattr(groom, "metadata", None) or {}).get("source")
            where = f" ({source!r})" if source else ""
            raise ValueError(f"the {name}{where} has no units: give scale= in millimetres per "
                             f"unit of its coordinates (10 for centimetres, 1000 for metres)")
        result.append(units)
    return tuple(result)


#: The scores of :func:`precision_recall`, in their columns' order.
METRICS = ("precision", "recall", "f1", "strand_consistency")


def score_names(thresholds=DEFAULT_THRESHOLDS) -> list:
    """Flat names of every score at every threshold (a sweep's columns): ``precision_2mm_20deg``.

    Parameters
    ----------
    thresholds : sequence of (float, float), default: DEFAULT_THRESHOLDS
        ``(distance mm, angle degrees)`` pairs.

    Returns
    -------
    list of (str, str, float, float)
        ``(name, metric, distance_mm, angle_deg)``, the thresholds in order, then the metrics.

    Examples
    --------
    >>> [name for name, *_ in score_names([(2, 20), (2.5, 45)])][:3]
    ['precision_2mm_20deg', 'recall_2mm_20deg', 'f1_2mm_20deg']
    >>> score_names([(2.5, 45)])[3]
    ('strand_consistency_2.5mm_45deg', 'strand_consistency', 2.5, 45.0)
    """
    return [(f"{metric}_{d:g}mm_{a:g}deg", metric, d, a) for d, a in check_thresholds(thresholds)
            for metric in METRICS]


def _strands(groom, name):
    from ..groom.curves import Curves

    strands = groom if isinstance(groom, Curves) else getattr(groom, "strands", None)
    if not isinstance(strands, Curves):
        raise TypeError(f"{name} must be a hairvtk.Groom or hairvtk.groom.Curves, "
                        f"got {type(groom).__name__}")
    if strands.n_curves == 0:
        raise ValueError(f"{name} has no strands")
    if strands.counts.min() < 2:
        raise ValueError(f"{name}: every strand needs 2 points or more, got "
                         f"{int(strands.counts.min())}")
    return strands


class Scores(dict):
    """The table of :func:`precision_recall` without pandas: a dict of columns that prints as one.

    Keys are :data:`COLUMNS`, each a ``(n_thresholds,)`` ndarray; ``attrs``
    holds what was compared (as ``DataFrame.attrs`` does).

    Parameters
    ----------
    columns : dict of str to (n_thresholds,) ndarray
        The table's columns, :data:`COLUMNS`.
    attrs : dict, optional
        What was compared.
    """

    def __init__(self, columns, attrs=None):
        super().__init__(columns)
        self.attrs = dict(attrs or {})

    def __repr__(self) -> str:
        header = list(self)
        cells = [[f"{float(v):g}" if k in ("distance_mm", "angle_deg") else f"{float(v):.6f}"
                  for k, v in zip(header, row)] for row in zip(*self.values())]
        widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(header)]
        lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths))]
        lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in cells]
        return "\n".join(lines)


def _table(columns, attrs):
    try:
        import pandas as pd
    except ImportError:
        return Scores(columns, attrs)
    frame = pd.DataFrame(columns)
    frame.attrs.update(attrs)
    return frame


def precision_recall(reference, candidate, *, thresholds=DEFAULT_THRESHOLDS,
                     directed: bool = False, spacing: float = SPACING, scale=None):
    """Precision, recall, F1 and strand consistency of ``candidate`` against ``reference``.

    Both grooms' strands are taken in millimetres, resampled at most
    ``spacing`` apart, and their points matched by distance and tangent angle
    (see :mod:`hairvtk.stats.matching`).

    Parameters
    ----------
    reference, candidate : hairvtk.Groom or hairvtk.groom.Curves
        The ground truth and the groom measured against it.
    thresholds : sequence of (float, float), default: ((2, 20), (3, 30), (4, 40))
        ``(distance, angle)`` pairs in millimetres and degrees; a point is
        matched at a pair when the other groom has a point within the distance
        (inclusive) whose tangent is within the angle (inclusive).
    directed : bool, default: False
        Compare tangents as directions (a strand read tip to root matches
        nothing); by default as undirected lines.
    spacing : float, default: SPACING (1 mm)
        Largest distance in millimetres between neighbouring resampled points.
    scale : float or (float or None, float or None), optional
        Millimetres per unit of a groom without units (see :func:`mm_per_unit`):
        one number for whichever groom has none, or one per groom
        ``(reference, candidate)``. Without it, a groom without units is
        refused; a scale for a groom that carries its own units is refused too.

    Returns
    -------
    pandas.DataFrame or Scores
        One row per threshold, columns :data:`COLUMNS`: ``distance_mm``,
        ``angle_deg``, ``precision``, ``recall``, ``f1`` and
        ``strand_consistency``, all in [0, 1]; a :class:`pandas.DataFrame`
        where pandas is installed, else a :class:`Scores` dict of arrays that
        prints as a table. ``attrs`` holds ``spacing_mm``, ``directed``,
        ``mm_per_unit`` (the two grooms'), and the strands and resampled points
        of each (``reference_strands``, ``reference_points``,
        ``candidate_strands``, ``candidate_points``).

    Raises
    ------
    ValueError
        A groom without units and no ``scale``, a groom without strands, a bad
        threshold, spacing or scale; the message names it.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=3, parts=4))
    >>> scores = precision_recall(groom, groom)
    >>> scores["precision"].tolist(), scores["strand_consistency"].tolist()
    ([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])
    """
    thresholds = check_thresholds(thresholds)
    if not isinstance(directed, bool):
        raise TypeError(f"directed must be True or False, got {directed!r}")
    spacing = check_float(spacing, "spacing", minimum=0.0, strict_minimum=True)
    ref_strands, cand_strands = _strands(reference, "reference"), _strands(candidate, "candidate")
    units = _scales(scale, reference, candidate)

    ref_points, ref_offsets = resample_polylines(
        np.asarray(ref_strands.points, dtype=float) * units[0], ref_strands.offsets,
        spacing=spacing)
    cand_points, cand_offsets = resample_polylines(
        np.asarray(cand_strands.points, dtype=float) * units[1], cand_strands.offsets,
        spacing=spacing)
    ref_tangents = polyline_tangents(ref_points, ref_offsets)
    cand_tangents = polyline_tangents(cand_points, cand_offsets)
    n_ref, n_cand = len(ref_offsets) - 1, len(cand_offsets) - 1
    ref_strand = np.repeat(np.arange(n_ref), np.diff(ref_offsets))
    cand_strand = np.repeat(np.arange(n_cand), np.diff(cand_offsets))

    distances = np.array([d for d, _ in thresholds])
    cosines = np.cos(np.radians([a for _, a in thresholds]))
    ref_matched, cand_matched, shares = _match(ref_points, ref_tangents, ref_strand, cand_points,
                                               cand_tangents, cand_strand, distances, cosines,
                                               directed=directed)
    ref_counts = np.diff(ref_offsets)
    precision = cand_matched.mean(axis=1)
    recall = ref_matched.mean(axis=1)
    total = precision + recall
    f1 = np.divide(2 * precision * recall, total, out=np.zeros_like(total), where=total > 0)
    consistency = np.array([_consistency(keys, n_cand, ref_counts) for keys in shares])
    columns = {"distance_mm": distances, "angle_deg": np.array([a for _, a in thresholds]),
               "precision": precision, "recall": recall, "f1": f1,
               "strand_consistency": consistency}
    attrs = {"spacing_mm": spacing, "directed": directed, "mm_per_unit": units,
             "reference_strands": n_ref, "reference_points": len(ref_points),
             "candidate_strands": n_cand, "candidate_points": len(cand_points)}
    return _table(columns, attrs)


def _match(ref_points, ref_tangents, ref_strand, cand_points, cand_tangents, cand_strand,
           distances, cosines, *, directed):
    """Which points of each groom are matched at each threshold, and by which candidate strands.

    Returns
    -------
    ref_matched : (n_thresholds, n_ref_points) bool ndarray
    cand_matched : (n_thresholds, n_cand_points) bool ndarray
    shares : list of (n,) int64 ndarray
        Per threshold, ``reference strand * n_cand_strands + candidate strand`` once for
        every reference point matched by a point of that candidate strand.
    """
    from scipy.spatial import cKDTree

    n_thresholds = len(distances)
    n_cand = int(cand_strand[-1]) + 1
    reach = float(distances.max())
    kind = np.uint8 if n_thresholds <= 8 else np.uint16  # one bit per threshold
    ref_bits = np.zeros(len(ref_points), dtype=kind)
    cand_bits = np.zeros(len(cand_points), dtype=kind)
    groups = []  # (reference point, candidate strand, bits) of every block
    shift = np.uint64(n_thresholds)
    low = (np.uint64(1) << shift) - np.uint64(1)
    # a key (block point, candidate strand, threshold bits) must fit in 64 bits
    most_points = max(1, (1 << (63 - n_thresholds)) // n_cand)

    cand_tree = cKDTree(cand_points)
    order, bound = _spatial_order(ref_points, cand_points, reach)
    for start, stop in _blocks(bound, BLOCK_PAIRS, most_points):
        rows = order[start:stop]
        pairs = cKDTree(ref_points[rows]).sparse_distance_matrix(cand_tree, reach,
                                                                 output_type="ndarray")
        i, j, distance = pairs["i"], pairs["j"], pairs["v"]
        cos = np.einsum("ij,ij->i", ref_tangents[rows][i], cand_tangents[j])
        if not directed:
            np.abs(cos, out=cos)
        bits = np.zeros(len(i), dtype=kind)
        passed, near = np.empty(len(i), dtype=bool), np.empty(len(i), dtype=bool)
        for k in range(n_thresholds):
            np.less_equal(distance, distances[k], out=near)
            np.greater_equal(cos, cosines[k], out=passed)
            passed &= near
            bits |= (passed.view(np.uint8) if kind is np.uint8 else passed.astype(kind)) \
                << kind(k)
        hit = bits != 0
        if not hit.all():
            i, j, bits = i[hit], j[hit], bits[hit]
        np.bitwise_or.at(cand_bits, j, bits)
        # one sort of (block point, candidate strand) keys with the thresholds' bits below them
        key = (i * n_cand + cand_strand[j]).astype(np.uint64) << shift | bits
        key.sort()
        group = key >> shift
        first = np.flatnonzero(np.r_[True, group[1:] != group[:-1]]) if len(key) else \
            np.empty(0, np.int64)
        group_bits = (np.bitwise_or.reduceat(key, first) & low).astype(kind) if len(first) \
            else bits[:0]
        group = group[first].astype(np.int64)
        point = rows[group // n_cand]
        np.bitwise_or.at(ref_bits, point, group_bits)
        groups.append((ref_strand[point] * n_cand + group % n_cand, group_bits))
    keys = np.concatenate([g for g, _ in groups]) if groups else np.empty(0, np.int64)
    key_bits = np.concatenate([b for _, b in groups]) if groups else np.empty(0, kind)
    ref_matched = np.array([(ref_bits >> kind(k)) & 1 == 1 for k in range(n_thresholds)])
    cand_matched = np.array([(cand_bits >> kind(k)) & 1 == 1 for k in range(n_thresholds)])
    shares = [keys[(key_bits >> kind(k)) & 1 == 1] for k in range(n_thresholds)]
    return ref_matched, cand_matched, shares


def _spatial_order(points, others, reach):
    """The points in the order of cells of side ``reach``, and an upper bound of each's pairs.

    The order makes a block of them compact; the bound counts the ``others`` in the 27 cells around
    its own.
    """
    low = np.minimum(points.min(axis=0), others.min(axis=0))
    extent = np.maximum(points.max(axis=0), others.max(axis=0)) - low
    side = max(reach, float(extent.max()) / (1 << 20))  # at most 2^20 cells along an axis
    shape = np.floor(extent / side).astype(np.int64) + 3  # a cell of margin on each side

    def cells(values):
        return np.floor((values - low) / side).astype(np.int64) + 1

    def keys(cell):
        return (cell[..., 0] * shape[1] + cell[..., 1]) * shape[2] + cell[..., 2]

    other_keys, other_counts = np.unique(keys(cells(others)), return_counts=True)
    point_cells = cells(points)
    point_keys = keys(point_cells)
    order = np.argsort(point_keys, kind="stable")
    unique_keys, first, inverse = np.unique(point_keys, return_index=True, return_inverse=True)
    centre = point_cells[first]
    bound = np.zeros(len(unique_keys), dtype=np.int64)
    for offset in np.ndindex(3, 3, 3):
        near = keys(centre + np.array(offset) - 1)
        where = np.minimum(np.searchsorted(other_keys, near), len(other_keys) - 1)
        found = other_keys[where] == near
        bound[found] += other_counts[where[found]]
    return order, bound[inverse][order]


def _blocks(bound, limit, most_points):
    """``(start, stop)`` ranges of consecutive points whose bounds add up to at most ``limit``.

    A point with more is a block of its own; each range holds at most ``most_points`` points.
    """
    n = len(bound)
    total = np.cumsum(bound, dtype=np.int64)
    blocks, start = [], 0
    while start < n:
        before = total[start - 1] if start else 0
        stop = int(np.searchsorted(total, before + limit, side="right"))
        stop = min(max(stop, start + 1), start + most_points)
        blocks.append((start, stop))
        start = stop
    return blocks


def _consistency(pair_keys, n_cand, ref_counts) -> float:
    """Mean over reference strands of the largest share of its points one candidate matched.

    From one ``reference strand * n_cand + candidate strand`` key per matched point.
    """
    best = np.zeros(len(ref_counts))
    if len(pair_keys):
        keys, counts = np.unique(pair_keys, return_counts=True)
        strands = keys // n_cand
        first = np.flatnonzero(np.r_[True, strands[1:] != strands[:-1]])
        best[strands[first]] = np.maximum.reduceat(counts, first)
    return float(np.mean(best / ref_counts))
