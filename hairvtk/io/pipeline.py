"""What a groom hands a groom pipeline (Unreal, Blender, Houdini): the values, made once.

Every writer that a pipeline reads (USD, Alembic, ``.blend``) takes its values
from :func:`groom_attributes`, so the files agree: the strands' points and
widths, the ``groom_*`` attributes of Unreal's groom specification (version
:data:`GROOM_VERSION`), the guides apart, and the base as a mesh whose
texture coordinates hold the roots.

* **Points** lie on the centreline: a loaded file's own points (its
  centreline passes through them), a grown groom's at the tube's samples
  along it (``samples_along``, what hairvtk draws). Importers read a
  curve's points as its vertices whatever its basis (Unreal's groom
  translators do), so the curves are linear.
* **Guides.** Unreal renders the strands whose ``groom_guide`` is 0 and
  simulates those whose ``groom_guide`` is 1 (``FGroomBuilder::
  BuildHairDescriptionGroups``). A groom whose ``interpolate`` kept its
  guides gives every strand to render (``groom_guide`` 0) and the guides
  again, apart (``"guides"``, ``groom_guide`` 1), with the same
  ``groom_id``: the children's ``groom_closest_guides`` name them by it.
* **Closest guides.** Unreal takes one or three guides a child (an int and a
  float, or three of each) and looks them up among the guides of the
  child's group (``groom_group_id``; ``FillInterpolationData``): each
  child keeps its three heaviest guides of its own group, weights summing
  to 1, padded with its first guide at weight 0; a strand that is a guide
  follows itself.
* **The base** (:func:`hairvtk.groom.attach.mesh_through_roots`): triangles
  with per-vertex texture coordinates, a vertex at every root the
  tessellation misses, so the mesh's point at a root's ``root_uv`` is the
  root.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..groom.curves import CLOSEST_GUIDES, GUIDE, GUIDE_WEIGHTS

__all__ = ["Attribute", "GROOM_VERSION", "ROOT_TOLERANCE", "UP_AXIS", "groom_attributes",
           "groom_size", "pipeline_names", "stage_axes", "strand_points", "unreal_guides"]

#: The up axis and unit of hairvtk's own hair (the bases, the simulation's gravity: see
#: :data:`hairvtk.groom.dynamics.animation.UP`), when a groom or file does not say.
UP_AXIS = "Y"
#: Unreal's groom specification that the attributes follow (``groom_version_major``, ``_minor``).
GROOM_VERSION = (1, 5)
#: Guides a child names in ``groom_closest_guides`` (Unreal reads one or three).
UNREAL_GUIDES = 3
#: A root this far (a fraction of the groom's size) from the tessellated base at its ``root_uv``
#: becomes a vertex of the base mesh (:func:`hairvtk.groom.attach.mesh_through_roots`).
ROOT_TOLERANCE = 1e-7


def stage_axes(metadata) -> tuple[str, float]:
    """The up axis and metres per unit that hair with ``metadata`` means.

    A USD file's own (``metadata["up_axis"]``, ``["meters_per_unit"]``, as
    :func:`hairvtk.io.usd.read_usd_curves` reads them), else hairvtk's: :data:`UP_AXIS`
    and a centimetre (:data:`hairvtk.groom.dynamics.animation.METERS_PER_UNIT`).

    Parameters
    ----------
    metadata : dict

    Returns
    -------
    up_axis : {"Y", "Z"}
    meters_per_unit : float
    """
    from ..groom.dynamics.animation import METERS_PER_UNIT

    up = str(metadata.get("up_axis", UP_AXIS)).upper()
    return ("Z" if up == "Z" else "Y"), float(metadata.get("meters_per_unit", METERS_PER_UNIT))


class Attribute(NamedTuple):
    """Values and how they spread over the curves, as USD and Alembic say it.

    Parameters
    ----------
    values : ndarray
        One row per strand (``"uniform"``), per point (``"vertex"``) or one
        row for all (``"constant"``).
    interpolation : {"constant", "uniform", "vertex"}
    """

    values: np.ndarray
    interpolation: str


def groom_size(groom) -> float:
    """The diagonal of the box around a groom's strands and base: the length tolerances scale by.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    float
    """
    parts = [np.asarray(groom.strands.points)]
    if groom.shape is not None:
        parts.append(np.asarray(groom.shape.points))
    parts = [p.reshape(-1, 3) for p in parts if np.size(p)]
    if not parts:
        return 1.0
    # column by column: a reduction over the rows of an (n, 3) array is many times slower
    low = [min(float(p[:, i].min()) for p in parts) for i in range(3)]
    high = [max(float(p[:, i].max()) for p in parts) for i in range(3)]
    return float(np.linalg.norm(np.subtract(high, low))) or 1.0


def strand_points(groom):
    """The strands as the pipeline's linear curves: points on the centreline and their radius.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    points : (n_points, 3) float32 ndarray
        A loaded groom's own points (``through_points``), else the
        centreline at the tube's ``samples_along`` samples.
    counts : (n_strands,) int32 ndarray
    radius : (n_points,) float32 ndarray

    Examples
    --------
    >>> from hairvtk import grow
    >>> points, counts, radius = strand_points(grow(clusters=2, strands_per_cluster=2, parts=3))
    >>> points.shape, counts.tolist()
    ((80, 3), [20, 20, 20, 20])
    """
    if groom.through_points:
        return (np.asarray(groom.strands.points, np.float32), groom.strands.counts.astype(np.int32),
                np.asarray(groom.radius, np.float32))
    n, m = groom.n_strands, groom.samples_along
    radius = np.asarray(groom.radius)
    if radius.size and np.all(radius == radius.flat[0]):  # one radius: the same all along
        along = np.full(n * m, radius.flat[0], np.float32)
    else:
        along = np.asarray(groom.spine_radius, np.float32).reshape(n * m)
    return (np.asarray(groom.spines, np.float32).reshape(n * m, 3), np.full(n, m, np.int32),
            along)


def _widths(radius) -> Attribute:
    widths = 2 * np.asarray(radius, np.float32)
    if widths.size and np.all(widths == widths[0]):
        return Attribute(widths[:1].copy(), "constant")
    return Attribute(widths, "vertex")


def _per_point(values, n_points):
    values = np.asarray(values, np.float32)
    if values.shape == (3,):
        return np.broadcast_to(values, (n_points, 3))
    return values


def _along(groom, values):
    """Per-point values of a groom's strands at the tube's samples along them.

    B-spline control values, as the radius, clipped to [0, 1] (a colour, an opacity).
    """
    from ..groom import tubes

    values = np.asarray(values, float)
    along = tubes.along_parameters(groom.samples_along)
    sampled = tubes.sample_centerlines(groom.strands, values, along)
    return np.clip(sampled.reshape((-1,) + values.shape[1:]), 0.0, 1.0)


def groom_attributes(groom, *, base: bool = True) -> dict:
    """A groom's values for a groom pipeline, as numpy arrays (see the module's notes).

    Parameters
    ----------
    groom : hairvtk.Groom or hairvtk.io.HairArrays
        A groom, or a file's strands as read (``hairvtk convert``: no base;
        its points are the curves).
    base : bool, default: True
        Make the base mesh (``False`` for a writer that has no room for one:
        Alembic, whose groom importer refuses a mesh).

    Returns
    -------
    dict
        ``points`` ``(n_points, 3)`` float32 and ``counts`` ``(n,)`` int32:
        the strands' linear curves (:func:`strand_points`);
        :class:`Attribute` values (interpolation ``"uniform"`` one per
        strand, ``"vertex"`` one per point, ``"constant"`` one for all):
        ``widths`` (the diameter, in the groom's units), ``groom_id`` (int32,
        the strand's index), ``groom_group_id`` (int32, the cluster, 0 without
        clusters), ``groom_guide`` (int32, 0: every strand is rendered),
        ``guide`` (int8: 1 for the groom's guides), and where the groom has
        them ``cluster_id`` (int32, hairvtk's own), ``groom_root_uv`` (float32
        ``(n, 2)``), ``groom_color`` (float32, vertex: Unreal reads the colour
        per vertex only), ``opacity`` (float32, vertex),
        ``groom_closest_guides`` (int32 ``(n, 3)``) and ``groom_guide_weights``
        (float32 ``(n, 3)``); ``groom_version_major`` and ``_minor`` (int:
        :data:`GROOM_VERSION`) and ``groom_tool`` (str); ``guides``: ``None``,
        or the guides again as a dict of the same keys (``groom_guide`` 1),
        with ``rows`` and ``point_rows``, their strands' and points' indices;
        ``base``: ``None``, or the base mesh, a dict of ``points``
        ``(v, 3)``, ``uv`` ``(v, 2)``, ``normals`` ``(v, 3)`` (float32),
        ``face_counts`` ``(f,)`` and ``face_indices`` ``(3 f,)`` (int32),
        ``inserted`` and ``missed`` (:func:`~hairvtk.groom.attach.mesh_through_roots`);
        ``up_axis`` (``"Y"`` or ``"Z"``) and ``meters_per_unit`` (float), the
        stage's (:func:`stage_axes`).

    Examples
    --------
    >>> from hairvtk import grow
    >>> values = groom_attributes(grow(clusters=2, strands_per_cluster=2, parts=3, base="sphere"))
    >>> values["groom_root_uv"].values.shape, values["groom_root_uv"].interpolation
    ((4, 2), 'uniform')
    >>> (values["groom_version_major"], values["groom_version_minor"]), values["up_axis"]
    ((1, 5), 'Y')
    >>> values["base"]["inserted"]  # the sphere's roots lie between its flat triangles
    4
    """
    from .._version import __version__

    if hasattr(groom, "strands"):  # a Groom
        points, counts, radius = strand_points(groom)
        curve_data = groom.strands.curve_data
        color, opacity = groom.color, groom.opacity
        if not groom.through_points:  # along the centreline, as the radius
            color, opacity = (None if v is None else _along(groom, v) for v in (color, opacity))
        metadata = groom.metadata
    else:  # a file's strands as read: its points are the curves
        from .arrays import look_arrays

        points = np.asarray(groom.points, np.float32)
        counts = np.asarray(groom.counts, np.int32)
        radius = (np.ones(len(points), np.float32) if groom.radius is None else
                  np.broadcast_to(np.asarray(groom.radius, np.float32), (len(points),))
                  if np.ndim(groom.radius) == 0 or len(groom.radius) == len(points) else
                  np.repeat(np.asarray(groom.radius, np.float32), counts))
        curve_data = groom.curve_data
        color, opacity = look_arrays(groom)
        metadata = groom.metadata
    n = len(counts)
    up_axis, meters_per_unit = stage_axes(metadata)
    ids = curve_data.get("cluster_id")
    group = (np.zeros(n, np.int32) if ids is None else
             np.maximum(np.asarray(ids, np.int64), 0).astype(np.int32))
    guide = np.asarray(curve_data.get(GUIDE, np.zeros(n)), np.int8)
    out = {"points": points, "counts": counts, "widths": _widths(radius),
           "groom_id": Attribute(np.arange(n, dtype=np.int32), "uniform"),
           "groom_group_id": Attribute(group, "uniform"),
           "groom_guide": Attribute(np.zeros(n, np.int32), "uniform"),
           "guide": Attribute(guide, "uniform"),
           "groom_version_major": GROOM_VERSION[0], "groom_version_minor": GROOM_VERSION[1],
           "groom_tool": f"hairvtk {__version__}",
           "up_axis": up_axis, "meters_per_unit": meters_per_unit, "guides": None, "base": None}
    root_uv = curve_data.get("root_uv")
    if root_uv is not None:
        out["groom_root_uv"] = Attribute(np.asarray(root_uv, np.float32), "uniform")
    if ids is not None:
        out["cluster_id"] = Attribute(np.asarray(ids, np.int32), "uniform")
    if color is not None:
        out["groom_color"] = Attribute(np.ascontiguousarray(_per_point(color, len(points))),
                                       "vertex")
    if opacity is not None:
        out["opacity"] = Attribute(np.ascontiguousarray(np.broadcast_to(
            np.asarray(opacity, np.float32), (len(points),))), "vertex")
    closest = curve_data.get(CLOSEST_GUIDES)
    if closest is not None and np.any(guide == 1):
        ids3, weights3 = unreal_guides(closest, curve_data[GUIDE_WEIGHTS], group, guide)
        out["groom_closest_guides"] = Attribute(ids3, "uniform")
        out["groom_guide_weights"] = Attribute(weights3, "uniform")
        out["guides"] = _guides(out, np.flatnonzero(guide == 1))
    shape = getattr(groom, "shape", None)
    if base and shape is not None and root_uv is not None:
        out["base"] = _base(shape, groom.roots, root_uv, ROOT_TOLERANCE * groom_size(groom))
    return out


def unreal_guides(closest, weights, group, guide):
    """Each strand's guides as Unreal takes them: three of its own group, weights summing to 1.

    Parameters
    ----------
    closest : (n, k) array_like of int
        Strand indices of each strand's guides (``-1``: none).
    weights : (n, k) array_like
    group : (n,) array_like of int
        ``groom_group_id``: Unreal looks a child's guides up among its group's.
    guide : (n,) array_like of int
        1 for a guide (which follows itself).

    Returns
    -------
    ids : (n, 3) int32 ndarray
        The three heaviest guides of the strand's group, padded with the
        first at weight 0 (``-1`` where the strand has none).
    weights : (n, 3) float32 ndarray

    Examples
    --------
    >>> ids, w = unreal_guides([[-1, -1], [0, 3], [3, 0], [-1, -1]],
    ...                        [[0, 0], [0.6, 0.4], [0.7, 0.3], [0, 0]],
    ...                        group=[0, 0, 1, 0], guide=[1, 0, 0, 1])
    >>> ids.tolist()  # strand 2's guides are in another group: Unreal would find none
    [[0, 0, 0], [0, 3, 0], [-1, -1, -1], [3, 3, 3]]
    >>> w.astype(float).round(2).tolist()
    [[1.0, 0.0, 0.0], [0.6, 0.4, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    """
    closest = np.asarray(closest, np.int64)
    weights = np.asarray(weights, np.float64).copy()
    group = np.asarray(group, np.int64)
    n, k = closest.shape
    rows = np.arange(n)
    valid = (closest >= 0) & (group[np.maximum(closest, 0)] == group[:, None]) & (weights > 0)
    weights[~valid] = 0.0
    order = np.argsort(-weights, axis=1, kind="stable")[:, :UNREAL_GUIDES]
    top = np.take_along_axis(weights, order, axis=1)
    ids = np.take_along_axis(closest, order, axis=1)
    if top.shape[1] < UNREAL_GUIDES:  # fewer than three guides a child: padded below
        pad = UNREAL_GUIDES - top.shape[1]
        top = np.pad(top, ((0, 0), (0, pad)))
        ids = np.pad(ids, ((0, 0), (0, pad)), constant_values=-1)
    total = top.sum(axis=1, keepdims=True)
    top = np.divide(top, total, out=np.zeros_like(top), where=total > 0)
    ids = np.where(top > 0, ids, ids[:, :1])  # padding: the first guide again, at weight 0
    none = total[:, 0] <= 0
    ids[none], top[none] = -1, 0.0
    own = np.asarray(guide) == 1
    ids[own], top[own] = rows[own, None], [1.0, 0.0, 0.0]
    return ids.astype(np.int32), top.astype(np.float32)


def _guides(out, rows) -> dict:
    """The guides again, apart (``groom_guide`` 1), their points and attributes picked out."""
    counts = out["counts"]
    offsets = np.concatenate([[0], np.cumsum(counts, dtype=np.int64)])
    points_of = _point_rows(offsets, rows)
    guides = {"points": out["points"][points_of], "counts": counts[rows], "rows": rows,
              "point_rows": points_of}
    widths = out["widths"]
    guides["widths"] = widths if widths.interpolation == "constant" else \
        Attribute(widths.values[points_of], "vertex")
    for key in ("groom_id", "groom_group_id", "guide", "cluster_id", "groom_root_uv"):
        if key in out:
            guides[key] = Attribute(out[key].values[rows], "uniform")
    guides["groom_guide"] = Attribute(np.ones(len(rows), np.int32), "uniform")
    for key in ("groom_color", "opacity"):
        if key in out:
            guides[key] = Attribute(out[key].values[points_of], "vertex")
    return guides


def _point_rows(offsets, rows):
    """The point indices of strands ``rows``, in order (no loop over the strands)."""
    counts = offsets[rows + 1] - offsets[rows]
    starts = np.repeat(offsets[rows] - np.concatenate([[0], np.cumsum(counts)[:-1]]), counts)
    return starts + np.arange(int(counts.sum()))


def _base(shape, roots, root_uv, tolerance) -> dict:
    """The base mesh written: through the roots, without the triangles of no area in space.

    Those are a sphere's pole quads, whose two pole corners are one point: an importer's
    nearest-point search may land on such a sliver and read a (u, v) anywhere along its edge.
    """
    from ..groom.attach import mesh_through_roots

    mesh = mesh_through_roots(shape, roots, root_uv, tolerance=tolerance)
    corners = mesh["points"][mesh["faces"]]
    double_area = np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                          corners[:, 2] - corners[:, 0]), axis=1)
    faces = mesh["faces"][double_area > tolerance ** 2].astype(np.int32)
    return {"points": mesh["points"].astype(np.float32), "uv": mesh["uv"].astype(np.float32),
            "normals": mesh["normals"].astype(np.float32),
            "face_counts": np.full(len(faces), 3, np.int32),
            "face_indices": np.ascontiguousarray(faces.reshape(-1)),
            "inserted": mesh["inserted"], "missed": mesh["missed"]}


def pipeline_names(curve_data) -> dict:
    """A groom file's curve attributes (USD primvars, Alembic arbGeomParams) under hairvtk's names.

    ``root_uv`` (from ``surface_uv_coordinate`` or ``groom_root_uv``), ``cluster_id``
    (``groom_group_id``),
    ``guide`` int8, ``closest_guides`` int32 and ``guide_weights`` float32 (from Unreal's
    triplets); the other ``groom_*`` and ids written from these are left out.

    Parameters
    ----------
    curve_data : dict
        Name -> one value per curve, as the file names them.

    Returns
    -------
    dict
        The same values under hairvtk's names.
    """
    from ..groom.curves import CLOSEST_GUIDES, GUIDE, GUIDE_WEIGHTS

    data = dict(curve_data)
    for name in ("surface_uv_coordinate", "groom_root_uv"):
        value = data.pop(name, None)
        if value is not None and np.ndim(value) == 2 and np.shape(value)[1] == 2:
            data.setdefault("root_uv", np.asarray(value, np.float64))
    group = data.pop("groom_group_id", None)
    if group is not None and np.ndim(group) == 1:
        data.setdefault("cluster_id", np.asarray(group, np.int32))
    closest, weights = data.pop("groom_closest_guides", None), data.pop("groom_guide_weights", None)
    if GUIDE in data:
        data[GUIDE] = np.asarray(data[GUIDE]).astype(np.int8)
        if closest is not None and weights is not None and np.ndim(closest) == 2:
            ids = np.rint(np.asarray(closest)).astype(np.int32)
            weights = np.asarray(weights, np.float32).reshape(ids.shape).copy()
            ids[(weights <= 0) | (data[GUIDE][:, None] == 1)] = -1  # a guide follows none
            weights[ids < 0] = 0
            data[CLOSEST_GUIDES], data[GUIDE_WEIGHTS] = ids, weights
    for name in [k for k in data if k.startswith("groom_") or k == "strand_id"]:
        del data[name]
    return data
