"""What a groom pipeline's importer takes from a USD or Alembic groom, drops or misreads.

:func:`check_report` reads a ``.usd``/``.usda``/``.usdc`` file as Unreal's USD
groom translator or Blender's USD importer would (an ``.abc`` file as their
Alembic importers would: :mod:`hairvtk.io.alembic_check`), and returns what
it reads and one line for
each thing that importer would drop or misread: names, types, scopes
(interpolation), units, counts, axes, roots off their surface. An empty list
means the file goes through whole (:func:`check_groom` gives the findings
alone). ``hairvtk check FILE --for unreal|blender`` prints them (exit status 0
clean, 1 with findings, 2 for a file that is no hair USD or Alembic at all).

Every rule names where the importer does what it says (the source files of
Unreal Engine 5's ``USDImporter`` and ``HairStrands`` plugins, and of
Blender's ``source/blender/io/usd``), in the comments beside it. Unreal:

* the groom is a prim applying ``GroomAPI``; its ``BasisCurves`` (below it,
  any depth) are read as the strands, their ``points`` as the strands'
  vertices whatever the curve type or basis, their ``widths`` in the
  ``constant``, ``uniform`` or ``vertex`` scope, scaled by
  ``metersPerUnit / 0.01``;
* a primvar named ``groom_*`` of type ``int``, ``float``, ``float3`` /
  ``vector3f``, ``texCoord2f`` / ``float2``, ``double2`` or ``string`` becomes a
  strand attribute (``uniform`` or ``constant``) or a vertex attribute
  (``vertex``); the groom builder then looks each up by name and type
  (``groom_guide``, ``groom_id``, ``groom_group_id`` int per strand,
  ``groom_root_uv`` float2 per strand, ``groom_color`` float3 per vertex,
  ``groom_closest_guides`` with ``groom_guide_weights``: int and float, or two
  float3);
* a strand with ``groom_guide`` 1 is a guide (simulated, not rendered); a
  child's closest guides are the ``groom_id`` of guides in its group;
* at most 255 points a strand; ``points`` sampled over time make a groom
  cache, which needs the same point counts on every frame.

Blender: ``linear`` curves are poly curves, ``cubic`` ``bezier`` / ``bspline`` /
``catmullRom`` its Bezier, NURBS and Catmull-Rom curves; ``widths`` are read
per point unless ``constant``; a primvar becomes an attribute when its type is
one Blender has and its interpolation ``vertex``, ``varying`` (points) or
``constant``, ``uniform`` (curves); the curves attach to a mesh by the
``surface_uv_coordinate`` curve attribute (float2) in the mesh's UV map.
"""

from __future__ import annotations

import numpy as np

__all__ = ["TARGETS", "check_groom", "check_report"]

#: The importers :func:`check_groom` knows.
TARGETS = ("unreal", "blender")
#: A root farther than this (of the groom's size) from its surface at its (u, v) is a finding.
ROOT_DISTANCE = 1e-5
#: Unreal's ``HAIR_MAX_NUM_POINT_PER_CURVE``: points beyond it are trimmed.
UNREAL_MAX_POINTS = 255

# Unreal 5, USDImporter/Source/USDUtilities/Private/USDGroomConversion.cpp, ConvertPrimvars:
# the scalar types a groom_* primvar is converted from (anything else is skipped).
_UNREAL_TYPES = {"int", "float", "float3", "vector3f", "texCoord2f", "float2", "double2", "string"}
# HairStrandsCore/Private/GroomBuilder.cpp, BuildHairDescriptionGroups, and HairDescription.cpp,
# HasAttribute: what the builder looks up, by (name) -> (scope, the types that match).
_UNREAL_EXPECTED = {
    "groom_guide": ("strand", {"int"}),
    "groom_id": ("strand", {"int"}),
    "groom_group_id": ("strand", {"int"}),
    "groom_root_uv": ("strand", {"texCoord2f", "float2", "double2"}),
    "groom_color": ("vertex", {"float3", "vector3f"}),
    "groom_width": ("either", {"float"}),
}
# Blender, source/blender/io/usd/intern/usd_attribute_utils.cc, convert_usd_type_to_blender:
# the array types a primvar becomes an attribute of (anything else: "cannot be converted").
_BLENDER_TYPES = {
    "float[]", "double", "uchar[]", "int[]", "float2[]", "texCoord2d[]", "texCoord2f[]",
    "texCoord2h[]", "texCoord3d[]", "texCoord3f[]", "texCoord3h[]", "float3[]", "point3f[]",
    "point3d[]", "point3h[]", "normal3f[]", "normal3d[]", "normal3h[]", "vector3f[]",
    "vector3h[]", "vector3d[]", "color3f[]", "color3h[]", "color3d[]", "color4f[]", "color4h[]",
    "color4d[]", "bool[]", "quatf[]", "quatd[]", "quath[]"}


def check_groom(path, target: str) -> list[str]:
    """What ``target``'s importer would drop or misread in the groom file ``path``.

    Parameters
    ----------
    path : str or Path
        A ``.usd``, ``.usda``, ``.usdc`` or ``.abc`` file.
    target : {"unreal", "blender"}

    Returns
    -------
    list of str
        One line a finding, empty when the importer takes the file whole
        (:func:`check_report`'s findings).

    Raises
    ------
    HairFormatError
        The file is no hair USD or Alembic (damaged, no curves, or the library missing).
    ValueError
        ``target`` is not one of :data:`TARGETS`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hairvtk import grow
    >>> from hairvtk.io import export
    >>> path = export(grow(clusters=2, strands_per_cluster=2, parts=3, base="sphere"),
    ...               pathlib.Path(tempfile.mkdtemp()) / "groom.usda")
    >>> check_groom(path, "unreal"), check_groom(path, "blender")
    ([], [])
    """
    return check_report(path, target)[1]


def check_report(path, target: str) -> tuple[list[str], list[str]]:
    """What ``target``'s importer reads of the groom file ``path``, and what it drops or misreads.

    USD files are read with usd-core (the rules below), Alembic ones with
    alembic3d (:func:`hairvtk.io.alembic_check.check_alembic`: Unreal's
    ``AlembicHairTranslator`` and Blender's ``abc_reader_curves.cc``).

    Parameters
    ----------
    path : str or Path
        A ``.usd``, ``.usda``, ``.usdc`` or ``.abc`` file.
    target : {"unreal", "blender"}

    Returns
    -------
    reads : list of str
        What the importer takes: objects, counts, units and axes, attributes.
    findings : list of str
        One line each: what it would drop or misread; empty when clean.

    Raises
    ------
    HairFormatError
        The file is no hair USD or Alembic.
    ValueError
        ``target`` is not one of :data:`TARGETS`.
    """
    from pathlib import Path

    from .alembic import ALEMBIC_SUFFIXES
    from .errors import HairFormatError
    from .load import read_curves
    from .usd import USD_SUFFIXES

    if target not in TARGETS:
        raise ValueError(f"--for must be one of {', '.join(TARGETS)}, got {target!r}")
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in ALEMBIC_SUFFIXES:
        from .alembic_check import check_alembic

        read_curves(path)  # a damaged or curve-less archive is one line (read in a child)
        return check_alembic(path, target=target)
    if suffix not in USD_SUFFIXES:
        raise HairFormatError(f"check reads USD and Alembic files "
                              f"({', '.join(USD_SUFFIXES + ALEMBIC_SUFFIXES)}), got {str(path)!r}")
    read_curves(path)  # a damaged or curve-less file is one line (read in a child process)
    from pxr import Usd

    stage = Usd.Stage.Open(str(path))
    findings = _unreal(stage) if target == "unreal" else _blender(stage)
    return _reads(stage, target), findings


def _reads(stage, target) -> list[str]:
    """What the importer takes of a stage, a line each.

    The curves, their widths and the primvars it converts (the rules of :func:`_unreal` and
    :func:`_blender`), units and axes.
    """
    from pxr import UsdGeom

    out = []
    for curves in _curves(stage):
        guide = UsdGeom.Imageable(curves.GetPrim()).ComputePurpose() == UsdGeom.Tokens.guide
        if guide and target == "blender":
            continue  # usd_import's import_guide is off by default
        counts, points = _counts_points(curves)
        kind = curves.GetTypeAttr().Get() or "cubic"
        samples = curves.GetPointsAttr().GetNumTimeSamples()
        out.append(f"{curves.GetPath()}: {len(counts)} curves, {len(points)} points, {kind}"
                   f"{'' if kind == 'linear' else ' ' + str(curves.GetBasisAttr().Get())}, "
                   f"widths {curves.GetWidthsInterpolation()}, "
                   f"{max(samples, 1)} time sample(s)")
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim()).GetPrimvarsWithValues()
        names = sorted(f"{p.GetPrimvarName()} ({p.GetTypeName().scalarType}, "
                       f"{p.GetInterpolation()})" for p in primvars
                       if target == "blender" or str(p.GetPrimvarName()).startswith("groom_"))
        if names:
            out.append(f"{curves.GetPath()}: "
                       f"{'attributes' if target == 'blender' else 'groom_* primvars'} "
                       f"{', '.join(names)}")
    meters = float(UsdGeom.GetStageMetersPerUnit(stage))
    up = str(UsdGeom.GetStageUpAxis(stage))
    if target == "unreal":
        out.append(f"units and axes: metersPerUnit {meters:g} (widths x {meters / 0.01:g} in cm), "
                   f"upAxis {up} (USDGroomConversion.cpp; the stage's axes converted to Unreal's)")
    else:
        out.append(f"units and axes: metersPerUnit {meters:g} (the object's scale), upAxis {up}"
                   f"{' turned to Z up' if up == 'Y' else ''} (usd_reader_stage.cc)")
    return out


# ---------------------------------------------------------------- reading the stage


def _curves(stage):
    """Every ``BasisCurves`` prim of the stage (guides too), in traversal order."""
    from pxr import UsdGeom

    return [UsdGeom.BasisCurves(p) for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)]


def _applies(prim, schema: str) -> bool:
    """Whether ``prim``'s ``apiSchemas`` list ``schema``.

    Read from the metadata: Unreal's schemas are registered only inside Unreal.
    """
    listop = prim.GetMetadata("apiSchemas")
    return bool(listop) and schema in listop.ApplyOperations([])


def _counts_points(curves, time=None):
    from pxr import Usd

    time = Usd.TimeCode.Default() if time is None else time
    counts = np.asarray(curves.GetCurveVertexCountsAttr().Get(time) or [], np.int64)
    points = np.asarray(curves.GetPointsAttr().Get(time) or [], np.float64).reshape(-1, 3)
    return counts, points


def _type(primvar) -> str:
    """A primvar's scalar type name (``int``, ``float3``, ``texCoord2f``, ...)."""
    return str(primvar.GetTypeName().scalarType)


def _unstated_units(stage, who):
    from pxr import UsdGeom

    out = []
    if not UsdGeom.StageHasAuthoredMetersPerUnit(stage):
        out.append(f"the stage does not state metersPerUnit: {who} takes USD's 0.01 (a "
                   f"centimetre), whatever unit the points are in")
    if not stage.HasAuthoredMetadata("upAxis"):
        out.append(f"the stage does not state upAxis: {who} takes USD's default, Y")
    return out


def _world(prim, points):
    from pxr import Usd, UsdGeom

    matrix = np.asarray(UsdGeom.XformCache(Usd.TimeCode.Default())
                        .GetLocalToWorldTransform(prim), dtype=np.float64)
    return points if np.allclose(matrix, np.eye(4)) else points @ matrix[:3, :3] + matrix[3, :3]


def _mesh_corners(mesh):
    """A mesh's triangles as corners: points ``(3 t, 3)`` and ``st`` ``(3 t, 2)``.

    Polygons are fanned; ``st`` is vertex, varying or faceVarying, indexed or not. ``None`` without
    st.
    """
    from pxr import UsdGeom

    primvar = UsdGeom.PrimvarsAPI(mesh.GetPrim()).GetPrimvar("st")
    if not primvar or not primvar.HasValue() or _type(primvar) not in ("texCoord2f", "float2"):
        return None
    points = np.asarray(mesh.GetPointsAttr().Get() or [], np.float64).reshape(-1, 3)
    counts = np.asarray(mesh.GetFaceVertexCountsAttr().Get() or [], np.int64)
    indices = np.asarray(mesh.GetFaceVertexIndicesAttr().Get() or [], np.int64)
    st = np.asarray(primvar.ComputeFlattened(), np.float64).reshape(-1, 2)
    if counts.sum() != len(indices) or (len(indices) and indices.max() >= len(points)):
        return None
    per_corner = {UsdGeom.Tokens.faceVarying: len(indices)}.get(primvar.GetInterpolation())
    if per_corner is not None and len(st) != per_corner:
        return None
    if per_corner is None and len(st) != len(points):
        return None
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    # fan each polygon: corners (0, j, j + 1), j = 1 .. n - 2, no loop over the faces
    fans = np.repeat(starts, np.maximum(counts - 2, 0))
    j = np.arange(len(fans)) - np.repeat(np.concatenate([[0], np.cumsum(np.maximum(counts - 2, 0))
                                                         [:-1]]), np.maximum(counts - 2, 0)) + 1
    corners = np.stack([fans, fans + j, fans + j + 1], axis=1).reshape(-1)
    uv = st[corners] if per_corner is not None else st[indices[corners]]
    return _world(mesh.GetPrim(), points[indices[corners]]), uv


def _roots_off(stage, curves, uv_name, who):
    """Roots more than :data:`ROOT_DISTANCE` of the groom's size from the surface at their uv."""
    from pxr import UsdGeom

    from ..groom.attach import points_at_uv

    primvar = UsdGeom.PrimvarsAPI(curves.GetPrim()).GetPrimvar(uv_name)
    if not primvar or not primvar.HasValue():
        return []
    meshes = [UsdGeom.Mesh(p) for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)]
    bound = [m for m in meshes if _applies(m.GetPrim(), "GroomBindingAPI")]
    mesh = (bound or meshes or [None])[0]
    if mesh is None:
        return []
    corners = _mesh_corners(mesh)
    where = str(curves.GetPath())
    if corners is None:
        return [f"{where}: {uv_name} has no surface to be on: the mesh {mesh.GetPath()} has no "
                f"texCoord2f primvars:st (a UV map) that fits its faces"]
    counts, points = _counts_points(curves)
    uv = np.asarray(primvar.ComputeFlattened(), np.float64).reshape(-1, 2)
    if len(uv) != len(counts) or not len(counts):
        return []
    roots = _world(curves.GetPrim(), points[np.concatenate([[0], np.cumsum(counts)[:-1]])])
    vertices, st = corners
    faces = np.arange(len(vertices)).reshape(-1, 3)
    at = points_at_uv(vertices, st, faces, uv, near=roots)
    size = float(np.linalg.norm(np.ptp(np.concatenate([points, vertices]), axis=0))) or 1.0
    gap = np.linalg.norm(at - roots, axis=1)
    outside = int(np.count_nonzero(np.isnan(gap)))
    off = int(np.count_nonzero(gap > ROOT_DISTANCE * size))
    out = []
    if outside:
        out.append(f"{where}: {outside} of {len(counts)} roots have a {uv_name} in no face of "
                   f"{mesh.GetPath()}'s UV map: {who} cannot place them on it")
    if off:
        out.append(f"{where}: {off} of {len(counts)} roots are off {mesh.GetPath()} at their "
                   f"{uv_name}, by up to {np.nanmax(gap) / size:.2g} of the groom's size: {who} "
                   f"moves them onto it")
    return out


# ---------------------------------------------------------------- Unreal


def _unreal(stage) -> list[str]:

    out = _unstated_units(stage, "Unreal")
    # USDSchemas/Private/USDGroomTranslator.cpp, FUsdGroomTranslator::IsGroomPrim: a groom is a
    # prim with GroomAPI; its curves are read by UsdToUnreal::ConvertGroomHierarchy
    # (USDUtilities/Private/USDGroomConversion.cpp), which walks its children.
    grooms = [p for p in stage.Traverse() if _applies(p, "GroomAPI")]
    curves = _curves(stage)
    if not grooms:
        out.append("no prim applies GroomAPI: Unreal imports no groom from this stage (its USD "
                   "groom translator reads the prims that do)")
        return out
    groom_paths = [g.GetPath() for g in grooms]
    for prim in grooms:
        out += _unreal_version(prim)
    for c in curves:
        if not any(c.GetPath().HasPrefix(g) for g in groom_paths):
            out.append(f"{c.GetPath()}: outside every GroomAPI prim: not part of a groom")
    for g in grooms:
        inside = [c for c in curves if c.GetPath().HasPrefix(g.GetPath())]
        if not inside:
            out.append(f"{g.GetPath()}: applies GroomAPI but holds no BasisCurves: an empty groom")
            continue
        out += _unreal_groom(stage, inside)
    # USDSchemas/Private/USDGroomTranslatorUtils.cpp, GetGroomPrimPath: the binding's
    # unreal:groomBinding:groom must target a prim with GroomAPI.
    for prim in stage.Traverse():
        if _applies(prim, "GroomBindingAPI"):
            rel = prim.GetRelationship("unreal:groomBinding:groom")
            targets = rel.GetTargets() if rel else []
            target = stage.GetPrimAtPath(targets[0]) if targets else None
            if not target or not _applies(target, "GroomAPI"):
                out.append(f"{prim.GetPath()}: applies GroomBindingAPI but "
                           f"unreal:groomBinding:groom names no GroomAPI prim: Unreal binds "
                           f"nothing to it")
    return out


def _unreal_version(prim) -> list[str]:
    # HairStrandsCore/Private/HairAttributes.cpp, HairAttribute::Groom: groom_version_major,
    # groom_version_minor and groom_tool, the groom's own properties of Unreal's groom
    # specification ("Alembic for Grooms"); on a USD groom, its userProperties.
    out = []
    for name in ("groom_version_major", "groom_version_minor"):
        attr = prim.GetAttribute(f"userProperties:{name}")
        if not attr or not attr.HasValue():
            out.append(f"{prim.GetPath()}: no userProperties:{name}: the groom does not say "
                       f"which version of Unreal's groom specification it follows")
        elif str(attr.GetTypeName()) not in ("int", "short", "uchar"):
            out.append(f"{prim.GetPath()}: userProperties:{name} is {attr.GetTypeName()}, "
                       f"not an integer")
    return out


def _unreal_groom(stage, curves_list) -> list[str]:
    from pxr import UsdGeom

    out = []
    ids, guides, groups, closest = [], [], [], []
    for curves in curves_list:
        where = str(curves.GetPath())
        counts, points = _counts_points(curves)
        n_curves, n_points = len(counts), len(points)
        kind = curves.GetTypeAttr().Get() or "cubic"
        # USDGroomConversion.cpp, ConvertGroomHierarchy: "curve attributes that are not
        # currently queried (knots, orders, basis, type, etc.)": points are the vertices.
        if kind != "linear":
            basis = curves.GetBasisAttr().Get() or "bezier"
            out.append(f"{where}: {kind} {basis} curves: Unreal reads their control points as "
                       f"the strands' vertices (it reads no type or basis), so the strands are "
                       f"the control polygons, not the curves")
        # GroomBuilder.cpp, BuildHairDescriptionGroups: HAIR_MAX_NUM_POINT_PER_CURVE
        if n_curves and counts.max() > UNREAL_MAX_POINTS:
            long = int(np.count_nonzero(counts > UNREAL_MAX_POINTS))
            out.append(f"{where}: {long} strands have more than {UNREAL_MAX_POINTS} points (up to "
                       f"{int(counts.max())}): Unreal trims the points beyond")
        out += _unreal_widths(curves, where, n_curves, n_points)
        out += _unreal_time(curves, where, counts)
        data = {}
        for primvar in UsdGeom.PrimvarsAPI(curves.GetPrim()).GetPrimvars():
            name = str(primvar.GetPrimvarName())
            if not name.startswith("groom_") or not primvar.HasValue():
                continue
            finding, scope = _unreal_primvar(primvar, where, n_curves, n_points)
            out += finding
            if scope is not None:
                data[name] = (primvar, scope)
        out += _unreal_lookups(data, where)
        out += _roots_off(stage, curves, "groom_root_uv", "Unreal's binding") \
            if "groom_root_uv" in data else []
        ids.append(_strand_values(data, "groom_id", n_curves, np.arange(n_curves)))
        guides.append(_strand_values(data, "groom_guide", n_curves, np.zeros(n_curves)))
        groups.append(_strand_values(data, "groom_group_id", n_curves, np.zeros(n_curves)))
        closest.append(_strand_values(data, "groom_closest_guides", n_curves, None))
    out += _unreal_guides(curves_list, ids, guides, groups, closest)
    return out


def _unreal_widths(curves, where, n_curves, n_points):
    from pxr import UsdGeom

    # USDGroomConversion.cpp, ConvertGroomHierarchy: widths constant or uniform (a strand
    # width) or vertex (a vertex width), times metersPerUnit / 0.01; any other scope is
    # dropped. GroomBuilder.cpp: without a width, 0.01 cm.
    widths = curves.GetWidthsAttr().Get()
    if widths is None or len(widths) == 0:
        return [f"{where}: no widths: Unreal gives every strand its default width, 0.01 cm"]
    interpolation = curves.GetWidthsInterpolation()
    expected = {UsdGeom.Tokens.constant: 1, UsdGeom.Tokens.uniform: n_curves,
                UsdGeom.Tokens.vertex: n_points}
    if interpolation not in expected:
        return [f"{where}: widths are {interpolation}: Unreal reads constant, uniform or vertex "
                f"widths only, so it drops them (every strand 0.01 cm)"]
    if len(widths) < expected[interpolation]:
        return [f"{where}: {len(widths)} {interpolation} widths for {expected[interpolation]} "
                f"{'points' if interpolation == UsdGeom.Tokens.vertex else 'curves'}: Unreal "
                f"reads past them"]
    return []


def _unreal_time(curves, where, counts):
    # USDGroomConversion.cpp, UpdateAnimInfo: points sampled more than once make a groom
    # cache, read at every whole time code from the first sample to the last;
    # USDGroomTranslator.cpp: a frame whose point count differs aborts the cache
    # ("GroomCacheWrongNumVertices").
    out = []
    times = curves.GetPointsAttr().GetTimeSamples()
    if len(times) > 1:
        if any(float(t) != int(t) for t in times):
            out.append(f"{where}: points are sampled between whole time codes: Unreal's groom "
                       f"cache reads whole time codes only")
        if curves.GetCurveVertexCountsAttr().GetNumTimeSamples() > 1:
            layouts = {tuple(np.asarray(curves.GetCurveVertexCountsAttr().Get(t)).tolist())
                       for t in curves.GetCurveVertexCountsAttr().GetTimeSamples()}
            if len(layouts) > 1:
                out.append(f"{where}: curveVertexCounts change over time: Unreal aborts the groom "
                           f"cache (a frame must have the static groom's vertices)")
        for t in (times[0], times[-1]):
            n = len(curves.GetPointsAttr().Get(t) or [])
            if n != int(np.sum(curves.GetCurveVertexCountsAttr().Get(t) or counts)):
                out.append(f"{where}: the points at time {t:g} are {n}, not what the counts "
                           f"add up to: Unreal aborts the groom cache")
                break
    return out


def _unreal_primvar(primvar, where, n_curves, n_points):
    """One ``groom_*`` primvar as Unreal converts it: ``(findings, scope)``.

    ``scope`` is ``None`` when it is dropped.
    """
    from pxr import UsdGeom

    name, kind = str(primvar.GetPrimvarName()), _type(primvar)
    # USDGroomConversion.cpp, ConvertPrimvars: dispatch by scalar type; other types skipped.
    if kind not in _UNREAL_TYPES:
        return [f"{where}: {name} is {primvar.GetTypeName()}: Unreal converts groom_ primvars of "
                f"int, float, float3, vector3f, texCoord2f, float2, double2 or string only, so "
                f"it drops it"], None
    values = primvar.Get()
    n = len(values) if values is not None and hasattr(values, "__len__") else 1
    interpolation = primvar.GetInterpolation()
    # ConvertPrimvar: uniform or constant (or as many values as strands) -> a strand
    # attribute, a uniform one skipped when the count differs; vertex (or as many values as
    # vertices) -> a vertex attribute; else dropped.
    if interpolation in (UsdGeom.Tokens.uniform, UsdGeom.Tokens.constant) or n == n_curves:
        if interpolation == UsdGeom.Tokens.uniform and n != n_curves:
            return [f"{where}: {name} has {n} uniform values for {n_curves} strands: Unreal "
                    f"skips it"], None
        return [], "strand"
    if interpolation == UsdGeom.Tokens.vertex or n == n_points:
        if n < n_points:
            return [f"{where}: {name} has {n} vertex values for {n_points} points: Unreal reads "
                    f"past them"], None
        return [], "vertex"
    return [f"{where}: {name} is {interpolation} with {n} values, neither one a strand nor one a "
            f"point: Unreal drops it"], None


def _unreal_lookups(data, where):
    """The groom builder's lookups by name, scope and type.

    GroomBuilder.cpp, BuildHairDescriptionGroups; HairDescription.cpp, HasAttribute.
    """
    out = []
    for name, (scope, kinds) in _UNREAL_EXPECTED.items():
        if name not in data:
            continue
        primvar, got = data[name]
        kind = _type(primvar)
        if kind not in kinds:
            out.append(f"{where}: {name} is {primvar.GetTypeName()}: Unreal looks it up as "
                       f"{' or '.join(sorted(kinds))} and finds none, so it is lost")
        elif scope != "either" and got != scope:
            out.append(f"{where}: {name} is per {got}: Unreal reads it per {scope} only, so it "
                       f"is lost")
    pair = [data.get("groom_closest_guides"), data.get("groom_guide_weights")]
    if any(p is not None for p in pair):
        kinds = tuple(None if p is None else _type(p[0]) for p in pair)
        scopes = {None if p is None else p[1] for p in pair}
        single = kinds == ("int", "float")
        triplet = kinds[0] in ("float3", "vector3f") and kinds[1] in ("float3", "vector3f")
        if not (single or triplet) or scopes != {"strand"}:
            out.append(f"{where}: groom_closest_guides and groom_guide_weights are "
                       f"{kinds[0] or 'missing'} and {kinds[1] or 'missing'} per "
                       f"{'/'.join(sorted(str(s) for s in scopes))}: Unreal takes an int and a "
                       f"float, or two float3, per strand, so it drops both")
        elif "groom_id" not in data:
            out.append(f"{where}: groom_closest_guides without groom_id: Unreal names guides by "
                       f"groom_id, so it cannot use them")
    return out


def _strand_values(data, name, n_curves, default):
    if name not in data or data[name][1] != "strand":
        return default
    primvar = data[name][0]
    values = np.asarray(primvar.ComputeFlattened())
    if primvar.GetInterpolation() == "constant" and len(values) != n_curves:
        values = np.broadcast_to(values[:1], (n_curves,) + values.shape[1:])
    return values


def _unreal_guides(curves_list, ids, guides, groups, closest):
    """Guides and the children's closest guides over the groom's curves.

    GroomBuilder.cpp: ``groom_guide == 1`` is a guide; FillInterpolationData looks a child's closest
    guides up by groom_id among its group's guides.
    """
    where = str(curves_list[0].GetPath().GetParentPath())
    ids = np.concatenate([np.asarray(v).reshape(-1) for v in ids]).astype(np.int64)
    guide = np.concatenate([np.asarray(v).reshape(-1) for v in guides]) == 1
    group = np.concatenate([np.asarray(v).reshape(-1) for v in groups]).astype(np.int64)
    out = []
    if guide.size and guide.all():
        out.append(f"{where}: every strand has groom_guide 1: Unreal renders none (guides are "
                   f"simulated, not drawn)")
    if all(c is None for c in closest):
        return out
    rows = [np.full((len(g), 3), -1.0) if c is None else np.asarray(c, float).reshape(len(g), -1)
            for c, g in zip(closest, guides)]
    width = max(r.shape[1] for r in rows)
    named = np.concatenate([np.pad(r, ((0, 0), (0, width - r.shape[1])), constant_values=-1)
                            for r in rows])
    named = np.rint(named).astype(np.int64)
    children = ~guide

    def code(groups, strand_ids):  # (group, groom_id) as one number
        return (groups.astype(np.int64) << 32) + (strand_ids.astype(np.int64) & 0xFFFFFFFF)

    wanted = named[children]
    valid = wanted >= 0
    asked = code(np.broadcast_to(group[children, None], wanted.shape)[valid], wanted[valid])
    missing = int(np.count_nonzero(~np.isin(asked, code(group[guide], ids[guide]))))
    if not guide.any():
        out.append(f"{where}: groom_closest_guides name guides, but no strand has groom_guide 1: "
                   f"Unreal finds none of them")
    elif missing:
        out.append(f"{where}: {missing} of the children's closest guides are no guide of their "
                   f"group (groom_id and groom_group_id): Unreal drops those weights")
    return out


# ---------------------------------------------------------------- Blender


def _blender(stage) -> list[str]:
    from pxr import UsdGeom

    out = _unstated_units(stage, "Blender")
    meshes = [p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)]
    for curves in _curves(stage):
        where = str(curves.GetPath())
        if UsdGeom.Imageable(curves.GetPrim()).ComputePurpose() == UsdGeom.Tokens.guide:
            continue  # usd_import's import_guide is off by default: not imported, not misread
        counts, points = _counts_points(curves)
        kind = curves.GetTypeAttr().Get() or "cubic"
        basis = curves.GetBasisAttr().Get() or "bezier"
        # usd_reader_curve.cc, get_curve_type: cubic bezier/bspline/catmullRom, else poly.
        if kind == "cubic" and basis not in ("bezier", "bspline", "catmullRom"):
            out.append(f"{where}: cubic {basis} curves: Blender reads them as poly curves "
                       f"through their control points")
        # bezier_point_count: (n / 3) + 1 control points a curve, its handles the rest.
        if kind == "cubic" and basis == "bezier" and len(counts) and np.any((counts - 1) % 3):
            out.append(f"{where}: cubic bezier curves whose vertex counts are not 3 k + 1: "
                       f"Blender misplaces their handles")
        out += _blender_widths(curves, where, len(counts), len(points), kind, basis)
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
        for primvar in primvars.GetPrimvarsWithValues():
            out += _blender_primvar(primvar, where)
        uv = primvars.GetPrimvar("surface_uv_coordinate")
        if not uv or not uv.HasValue():
            if meshes:
                out.append(f"{where}: no surface_uv_coordinate: Blender's hair is not attached to "
                           f"its surface (Deform Curves on Surface, Snap to Surface and the "
                           f"sculpt brushes need it)")
        elif (str(uv.GetTypeName()) not in ("texCoord2f[]", "float2[]")
              or uv.GetInterpolation() not in ("uniform", "constant")):
            out.append(f"{where}: surface_uv_coordinate is {uv.GetTypeName()} "
                       f"{uv.GetInterpolation()}: Blender attaches curves by a float2 attribute "
                       f"on the curves (uniform), so they are not attached")
        else:
            out += _roots_off(stage, curves, "surface_uv_coordinate", "Snap to Surface")
    return out


def _blender_widths(curves, where, n_curves, n_points, kind, basis):
    from pxr import UsdGeom

    # usd_reader_curve.cc, read_curve_sample: constant widths fill the radius; any other
    # scope is read one value per point (a Bezier's every third).
    widths = curves.GetWidthsAttr().Get()
    if widths is None or len(widths) == 0:
        return []
    interpolation = curves.GetWidthsInterpolation()
    if interpolation == UsdGeom.Tokens.constant:
        return []
    need = n_points
    if len(widths) < need or interpolation == UsdGeom.Tokens.uniform:
        return [f"{where}: {len(widths)} {interpolation} widths: Blender reads widths one a point "
                f"({n_points}) unless constant, so it misreads them"]
    return []


def _blender_primvar(primvar, where):
    # usd_reader_curve.cc, read_custom_data and convert_usd_interp_to_blender (vertex, varying:
    # points; constant, uniform: curves); usd_attribute_utils.cc, convert_usd_type_to_blender.
    name, type_name = str(primvar.GetPrimvarName()), str(primvar.GetTypeName())
    if not primvar.GetTypeName().isArray:
        return []  # "Skip non-array primvar attributes"
    out = []
    if type_name not in _BLENDER_TYPES:
        out.append(f"{where}: {name} is {type_name}: Blender has no attribute of that type, so "
                   f"it drops it")
    if primvar.GetInterpolation() not in ("vertex", "varying", "constant", "uniform"):
        out.append(f"{where}: {name} is {primvar.GetInterpolation()}: Blender reads curve "
                   f"primvars per point or per curve only, so it drops it")
    return out
