"""One dictionary of a groom's statistics, and text tables of it."""

from __future__ import annotations

import math
import numbers

import numpy as np

from . import density, twist

#: Keys ``summarize`` always returns, in display order, with a short description each.
DESCRIPTIONS = {
    "base": "base surface",
    "style": "messy or combed",
    "n_strands": "strands grown",
    "n_clusters": "clusters with at least one strand",
    "parts": "parts per strand",
    "base_area": "area of the base",
    "strands_per_area": "strands per unit area of the base",
    "cluster_density_mean": "mean strands per unit area of a cluster's hull",
    "nn_distance_mean": "mean distance from a root to its nearest neighbour",
    "nn_distance_expected": "the same for uniform random roots (edge-corrected)",
    "clark_evans": "Clark-Evans ratio (<1 clustered, 1 random, >1 regular)",
    "twist_per_part_mean": "mean |angle turned per part| (radians)",
    "winding_mean": "mean |accumulated turns| per strand",
    "lateral_rms_mean": "mean RMS lateral offset of ring centres",
    "tortuosity_mean": "mean arc length / chord of the spines",
    "curvature_mean": "mean curvature of the spines (1/length)",
    "torsion_mean": "mean |torsion| of the spines (1/length)",
    "cluster_coherence_mean": "mean within-cluster twist coherence (1 combed)",
    "length_mean": "mean spine arc length",
}

#: Extra keys present when ``summarize`` is given a render.
IMAGE_DESCRIPTIONS = {
    "image_coverage": "fraction of the render's pixels showing hair",
    "orientation_coherence": "structure-tensor coherence of the render's hair",
}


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
    """Density and twist statistics of a groom, as a JSON-ready dictionary.

    Parameters
    ----------
    groom : hairvtk.Groom
    image : (h, w, 3) ndarray, optional
        A render of the groom; adds ``image_coverage`` and ``orientation_coherence``.

    Returns
    -------
    dict
        Plain ``int``, ``float`` and ``str`` values (``None`` where a
        statistic is undefined), keys and meanings in :data:`DESCRIPTIONS`.
        Means of signed angles would be 0 by symmetry, so
        ``twist_per_part_mean``, ``winding_mean`` and ``torsion_mean``
        average magnitudes. Nearest-neighbour distances are great-circle on
        the sphere, and the plane's Clark-Evans ratio is edge-corrected.

    Examples
    --------
    >>> import json
    >>> from hairvtk import HairParams, grow
    >>> summary = summarize(grow(HairParams(style="combed", clusters=4, strands_per_cluster=5)))
    >>> summary["n_strands"], summary["cluster_coherence_mean"]
    (20, 1.0)
    >>> json.loads(json.dumps(summary)) == summary
    True
    """
    from ..groom.model import Groom

    if not isinstance(groom, Groom):
        raise TypeError(f"groom must be a hairvtk.Groom, got {type(groom).__name__}")
    shape = groom.shape
    n = groom.n_strands
    params = groom.params
    clustered = n >= 1 and bool(np.all(groom.cluster_ids >= 0))
    uniform = groom.strands.uniform_count() is not None
    result = {key: None for key in DESCRIPTIONS}
    result.update(
        base=None if shape is None else shape.kind,
        style=None if params is None else params.style,
        n_strands=n,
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
        spines = groom.spines
        result.update(
            tortuosity_mean=_mean(twist.tortuosity(spines)),
            curvature_mean=_mean(twist.curvature(spines)),
            torsion_mean=_mean(np.abs(twist.torsion(spines))),
            length_mean=_mean(np.linalg.norm(np.diff(spines, axis=1), axis=-1).sum(axis=1)),
        )
        if uniform:  # the ring centres' twist, in each root's frame
            result.update(
                twist_per_part_mean=_mean(np.abs(twist.twist_per_part(groom))),
                winding_mean=_mean(np.abs(twist.winding(groom))),
                lateral_rms_mean=_mean(twist.lateral_rms(groom)),
            )
            if clustered:
                result.update(cluster_coherence_mean=_mean(twist.cluster_coherence(groom)))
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
