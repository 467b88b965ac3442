"""One dictionary of a groom's statistics, and text tables of it."""

from __future__ import annotations

import math
import numbers

import numpy as np

from . import alignment, curl, density, twist

#: Every key ``summarize`` returns, in display order: ``(key, unit, description)``. ``L`` is the
#: length unit of the groom's coordinates (the file's for loaded hair, the base size's for grown).
KEYS = (
    ("base", "text", "base surface: plane, sphere, torus or mesh; none without a base"),
    ("style", "text", "messy or combed (grown grooms)"),
    ("n_strands", "count", "strands"),
    ("n_points", "count", "points of all strands (a grown strand's ring centres, a file's points)"),
    ("n_clusters", "count", "clusters with at least one strand (grooms with cluster ids)"),
    ("parts", "count", "parts per strand (grown grooms)"),
    ("length_mean", "L", "mean arc length of the strands' centrelines"),
    ("length_std", "L", "standard deviation of the strands' arc lengths"),
    ("length_min", "L", "shortest strand's arc length"),
    ("length_max", "L", "longest strand's arc length"),
    ("radius_mean", "L", "mean tube radius (the mean over a strand's points, then over strands)"),
    ("base_area", "L^2", "area of the base"),
    ("strands_per_area", "1/L^2", "strands per unit area of the base"),
    ("cluster_density_mean", "1/L^2", "mean strands per unit area of a cluster's hull of roots"),
    ("nn_distance_mean", "L",
     "mean distance from a root to its nearest neighbour (great-circle on the sphere)"),
    ("nn_distance_expected", "L",
     "the same for uniform random roots (Clark-Evans, edge-corrected)"),
    ("clark_evans", "1", "Clark-Evans ratio: nn_distance_mean / nn_distance_expected "
                         "(<1 clustered, 1 random, >1 regular)"),
    ("alignment_mean", "1", "mean |cos| of the angle between a strand's chord (root to tip) and "
                            "the chords of its 6 nearest strands by root (1 parallel, 0.5 random "
                            "directions, 0 perpendicular)"),
    ("tangent_alignment_mean", "1",
     "mean |cos| between a strand's centreline tangents and its 6 nearest neighbours' by root, "
     "at the same 16 parameters from root to tip (1 for identical paths)"),
    ("twist_per_part_mean", "rad", "mean |angle| the ring centres turn about the root's growth "
                                   "axis from one part to the next (equal point counts)"),
    ("winding_mean", "turns", "mean |accumulated turns| of the ring centres about the growth "
                              "axis per strand (equal point counts)"),
    ("lateral_rms_mean", "L", "mean RMS offset of the ring centres across the growth axis "
                              "(equal point counts)"),
    ("tortuosity_mean", "1", "mean arc length / chord of the strands (1 straight)"),
    ("curvature_mean", "1/L", "mean curvature |T'(s)|: each strand's total tangent turning over "
                              "its length"),
    ("torsion_mean", "1/L", "mean |torsion| over each strand's curly part (0 for a straight "
                            "strand)"),
    ("curl_diameter_mean", "L", "mean curl diameter 2k/(k^2+t^2) of the helix with a strand's "
                                "curly-part curvature k and torsion t (2/k for a plane curl; "
                                "straight strands left out; none if all are straight)"),
    ("curly_fraction", "1", "fraction of the total hair length in curly parts"),
    ("cluster_coherence_mean", "1", "mean within-cluster twist coherence: how alike the strands "
                                    "bend, their lean left out (1 combed or clumped, about 0 "
                                    "messy; cluster ids and equal point counts)"),
)

#: Keys ``summarize`` always returns, in display order, each with its description and [unit].
DESCRIPTIONS = {key: f"{text} [{unit}]" for key, unit, text in KEYS}
#: The unit of every key (``L`` the groom's length unit, ``1`` dimensionless).
UNITS = {key: unit for key, unit, _ in KEYS}

#: Extra keys present when ``summarize`` is given a render.
IMAGE_KEYS = (
    ("image_coverage", "1", "fraction of the render's pixels showing hair"),
    ("orientation_coherence", "1", "structure-tensor coherence of the render's hair"),
)
IMAGE_DESCRIPTIONS = {key: f"{text} [{unit}]" for key, unit, text in IMAGE_KEYS}


def keys_help(*, width: int = 100) -> str:
    """Every key of :func:`summarize` with its unit and meaning, as text (``hairvtk stats --help``).

    Parameters
    ----------
    width : int, default: 100
        The text's width.

    Returns
    -------
    str
        The help text.

    Examples
    --------
    >>> print(keys_help().splitlines()[0])  # doctest: +NORMALIZE_WHITESPACE
    statistics (L: the length unit of the groom's coordinates; 1: dimensionless; undefined for a
    groom: null in JSON, - in the table):
    """
    import textwrap

    key_width = max(len(key) for key, _, _ in KEYS + IMAGE_KEYS)
    unit_width = max(len(unit) for _, unit, _ in KEYS + IMAGE_KEYS) + 2
    indent = 2 + key_width + 2 + unit_width + 2
    lines = ["statistics (L: the length unit of the groom's coordinates; 1: dimensionless; "
             "undefined for a groom: null in JSON, - in the table):"]
    for key, unit, text in KEYS:
        head = f"  {key:<{key_width}}  {'[' + unit + ']':<{unit_width}}  "
        lines.append(textwrap.fill(text, width=width, initial_indent=head,
                                   subsequent_indent=" " * indent))
    lines.append(textwrap.fill(
        f"A strand's curly part: the samples of its centreline ({curl.SAMPLES_PER_SPAN} per knot "
        f"span) whose curvature, averaged over one span, is at least {curl.CURLY_FRACTION} of the "
        f"strand's {curl.REFERENCE_QUANTILE:.0%} quantile of it, unless that curvature would turn "
        f"the strand by less than {curl.MIN_CURL_TURNING} rad over its length (straight). "
        f"Definitions and references: the README's Statistics section.", width=width))
    return "\n".join(lines)


def _plain(value):
    """A JSON-ready scalar: Python int, float or str; NaN and inf become None."""
    if isinstance(value, (str, bool)) or value is None:
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    value = float(value)
    return value if math.isfinite(value) else None


def _mean(values):
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else float("nan")


def summarize(groom, *, image=None) -> dict:
    """Length, shape, alignment, density and twist statistics of any groom, JSON-ready.

    Works on every groom: grown, from curves (any point counts, no base, no
    clusters) or loaded from a file. Keys that do not apply to a groom are
    ``None``, never guessed: the base's keys need a base, the cluster keys
    cluster ids, the ring-centre twist keys (``twist_per_part_mean``,
    ``winding_mean``, ``lateral_rms_mean``, ``cluster_coherence_mean``)
    strands of one point count, the alignments two strands or more.

    Parameters
    ----------
    groom : hairvtk.Groom
    image : (h, w, 3) ndarray, optional
        A render of the groom; adds ``image_coverage`` and ``orientation_coherence``.

    Returns
    -------
    dict
        Plain ``int``, ``float`` and ``str`` values (``None`` where a
        statistic is undefined), keys, units and meanings in :data:`KEYS`
        and :data:`DESCRIPTIONS`. Means are over strands, each strand
        counting once. Means of signed angles would be 0 by symmetry, so
        ``twist_per_part_mean``, ``winding_mean`` and ``torsion_mean``
        average magnitudes. Lengths, curvature, torsion, curl diameter and
        tortuosity are measured on the finely sampled centrelines
        (:func:`hairvtk.stats.curl.strand_measures`), alignments with
        :func:`hairvtk.stats.alignment.neighbor_alignment`. Nearest-neighbour
        distances are great-circle on the sphere, and the plane's Clark-Evans
        ratio is edge-corrected.

    Examples
    --------
    >>> import json
    >>> from hairvtk import HairParams, grow
    >>> summary = summarize(grow(HairParams(style="combed", clusters=4, strands_per_cluster=5)))
    >>> summary["n_strands"], summary["n_points"], round(summary["cluster_coherence_mean"], 9)
    (20, 220, 1.0)
    >>> json.loads(json.dumps(summary)) == summary
    True
    """
    from ..groom.model import Groom

    if not isinstance(groom, Groom):
        raise TypeError(f"groom must be a hairvtk.Groom, got {type(groom).__name__}")
    shape = groom.shape
    n = groom.n_strands
    params = groom.params
    strands = groom.strands
    clustered = n >= 1 and bool(np.all(groom.cluster_ids >= 0))
    uniform = strands.uniform_count() is not None
    result = {key: None for key in DESCRIPTIONS}
    result.update(
        base=None if shape is None else shape.kind,
        style=None if params is None else params.style,
        n_strands=n,
        n_points=strands.n_points,
        n_clusters=int(np.unique(groom.cluster_ids).size) if clustered else None,
        parts=None if params is None else params.parts,
    )
    if shape is not None:
        result.update(base_area=shape.area, strands_per_area=density.strands_per_area(groom))
        if n >= 2:
            spacing = density.root_spacing(groom)
            expected = density.expected_nn_distance(n, shape.area,
                                                    perimeter=density.base_perimeter(shape))
            result.update(nn_distance_mean=spacing.mean(), nn_distance_expected=expected,
                          clark_evans=spacing.mean() / expected)
            if clustered:
                result.update(cluster_density_mean=_mean(density.cluster_density(groom)))
    if n >= 1:
        measures = curl.strand_measures(groom)
        lengths = measures["length"]
        radius = np.add.reduceat(np.asarray(groom.radius, dtype=float), strands.offsets[:-1])
        total = lengths.sum()
        result.update(
            length_mean=lengths.mean(), length_std=lengths.std(), length_min=lengths.min(),
            length_max=lengths.max(), radius_mean=_mean(radius / strands.counts),
            tortuosity_mean=_mean(measures["tortuosity"]),
            curvature_mean=_mean(measures["curvature"]),
            torsion_mean=_mean(measures["torsion"]),
            curl_diameter_mean=_mean(measures["curl_diameter"]),
            curly_fraction=measures["curly_length"].sum() / total if total > 0 else None,
        )
        if uniform:  # the ring centres' twist, in each root's frame
            result.update(
                twist_per_part_mean=_mean(np.abs(twist.twist_per_part(groom))),
                winding_mean=_mean(np.abs(twist.winding(groom))),
                lateral_rms_mean=_mean(twist.lateral_rms(groom)),
            )
            if clustered:
                result.update(cluster_coherence_mean=_mean(twist.cluster_coherence(groom)))
    if n >= 2:
        chords, tangents = alignment.strand_directions(groom)
        result.update(alignment_mean=_mean(alignment.neighbor_alignment(groom.roots, chords)),
                      tangent_alignment_mean=_mean(alignment.neighbor_alignment(groom.roots,
                                                                                tangents)))
    if image is not None:
        from .image import image_coverage, orientation_coherence

        result.update(image_coverage=image_coverage(image),
                      orientation_coherence=orientation_coherence(image))
    return {key: _plain(value) for key, value in result.items()}


def _text(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _table(header, rows) -> str:
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]
    def line(row):
        return "  ".join(cell.ljust(w) if i == 0 else cell.rjust(w) for i, (cell, w) in
                         enumerate(zip(row, widths))).rstrip()
    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(header), rule, *(line(row) for row in rows)])


def _ordered_keys(*summaries):
    known = [*DESCRIPTIONS, *IMAGE_DESCRIPTIONS]
    present = [key for key in known if any(key in s for s in summaries)]
    extra = [key for s in summaries for key in s if key not in known]
    return present + list(dict.fromkeys(extra))


def _as_summary(item, name):
    if isinstance(item, dict):
        return item
    if hasattr(item, "strands"):
        return summarize(item)
    raise TypeError(f"{name} must be a summary dict or a Groom, got {type(item).__name__}")


def format_summary(summary) -> str:
    """A summary (or a groom) as a readable two-column table.

    Parameters
    ----------
    summary : dict or hairvtk.Groom
        What :func:`summarize` returns, or a groom to summarize.

    Returns
    -------
    str
        The table.

    Examples
    --------
    >>> print(format_summary({"n_strands": 20, "clark_evans": 0.98765, "base": "plane"}))
    statistic     value
    -----------  ------
    base          plane
    n_strands        20
    clark_evans  0.9877
    """
    summary = _as_summary(summary, "summary")
    rows = [[key, _text(summary[key])] for key in _ordered_keys(summary)]
    return _table(["statistic", "value"], rows)


def compare(a, b, *, labels=("a", "b")) -> str:
    """Two summaries (or grooms) side by side, with the ratio ``b / a`` of numbers.

    Parameters
    ----------
    a, b : dict or hairvtk.Groom
        Summaries from :func:`summarize`, or grooms to summarize.
    labels : (str, str), default: ("a", "b")
        Column titles.

    Returns
    -------
    str

    Examples
    --------
    >>> print(compare({"n_strands": 10, "clark_evans": 0.8}, {"n_strands": 20, "clark_evans": 1.0},
    ...               labels=("sparse", "dense")))
    statistic    sparse  dense  dense / sparse
    -----------  ------  -----  --------------
    n_strands        10     20               2
    clark_evans     0.8      1            1.25
    """
    a, b = _as_summary(a, "a"), _as_summary(b, "b")
    if len(labels) != 2 or not all(isinstance(label, str) for label in labels):
        raise ValueError(f"labels must be two strings, got {labels!r}")
    rows = []
    for key in _ordered_keys(a, b):
        x, y = a.get(key), b.get(key)
        numeric = all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in (x, y))
        ratio = _text(float(y) / float(x)) if numeric and x != 0 else ""
        rows.append([key, _text(x), _text(y), ratio])
    return _table(["statistic", labels[0], labels[1], f"{labels[1]} / {labels[0]}"], rows)
