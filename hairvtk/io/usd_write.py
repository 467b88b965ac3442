"""USD hair written.

A groom stage for Unreal and Blender, of a groom or of curves, and its time samples for an
animation.

Writing makes a groom stage that Unreal's USD groom import and Blender's USD
import take whole (:func:`write_groom_stage`, from
:func:`hairvtk.io.groom_attributes`): the groom :data:`GROOM_PATH`
applying ``GroomAPI``, its strands and guides as linear ``BasisCurves``
(:func:`define_hair`: Unreal reads a curve's points as its vertices
whatever its basis, so the points are the strands' own on the centreline),
the base a ``Mesh`` through the roots applying ``GroomBindingAPI``; the
stage's up axis and metres per unit are set.

Reading is :mod:`hairvtk.io.usd`.
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np

from .errors import HairFormatError
from .pipeline import UP_AXIS, stage_axes  # noqa: F401 (the writers' names for them)
from .usd import USD_HINT, USD_SUFFIXES, require_pxr

# ---------------------------------------------------------------- writing


#: Frames of an animation set between two saves of the layer: the memory a write holds.
FRAMES_PER_SAVE = 4


#: The prims of a groom stage: the groom (an ``Xform`` applying Unreal's ``GroomAPI``), its
#: strands, its guides apart (``purpose = "guide"``: not rendered; Blender's import skips them
#: unless asked) and the base (a ``Mesh`` applying ``GroomBindingAPI``).
GROOM_PATH, STRANDS_PATH, GUIDES_PATH, BASE_PATH = ("/Groom/Hair", "/Groom/Hair/Strands",
                                                    "/Groom/Hair/Guides", "/Groom/Base")
#: Unreal's names (``UnrealIdentifiers`` of its USD importer): the groom's and the binding's API
#: schemas, and the binding's relationship to the groom it binds.
GROOM_API, GROOM_BINDING_API, GROOM_BINDING_GROOM = ("GroomAPI", "GroomBindingAPI",
                                                     "unreal:groomBinding:groom")


def write_usd(path, points, counts, *, radius, up_axis: str, meters_per_unit: float,
              cluster_ids=None, curve_data=None, comment: str = "", color=None, opacity=None,
              frames=None, fps=None, custom_data=None) -> Path:
    """Strands given as arrays, as a groom stage (:func:`write_groom_stage`), atomically.

    The points are the curves' (``type = "linear"``): a file's strands as
    read (``hairvtk convert``), or any polylines.

    Parameters
    ----------
    path : str or Path
        ``.usda`` (text), ``.usdc`` (crate) or ``.usd`` (crate).
    points : (n_points, 3) array_like
        Vertices, one curve after another (an animation's frame 0).
    counts : (n_curves,) array_like of int
    radius : float or (n_points,) array_like
        Written as ``widths = 2 * radius`` (``constant`` or ``vertex``).
    up_axis : {"Y", "Z"}
        The stage's ``upAxis``: the axis the points mean as up (every writer
        says which; :func:`stage_axes` gives a groom's or a file's).
    meters_per_unit : float
        The stage's ``metersPerUnit``.
    cluster_ids : (n_curves,) array_like of int, optional
        The ``cluster_id`` primvar (and ``groom_group_id``).
    curve_data : dict, optional
        More curve attributes: ``root_uv``, ``guide``, ``closest_guides``,
        ``guide_weights`` (:func:`hairvtk.io.pipeline.groom_attributes`), and
        any other numbers one per curve, written as ``uniform`` primvars.
    comment : str, default: ""
        The layer's comment.
    color : (3,) or (n_points, 3) array_like, optional
        RGB in [0, 1]: ``groom_color`` (vertex) and the ``displayColor``
        primvar, ``constant`` when one colour, ``uniform`` when each curve has
        one, else ``vertex``.
    opacity : float or (n_points,) array_like, optional
        The ``displayOpacity`` primvar, the same way.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation (:func:`write_groom_stage`).
    fps : float, optional
        With ``frames``: the stage's time codes (and frames) per second.
    custom_data : dict, optional
        The layer's ``customLayerData``, read after the last frame.

    Returns
    -------
    Path
    """
    from ..groom.curves import COLOR, OPACITY
    from .arrays import HairArrays
    from .pipeline import groom_attributes

    if up_axis not in ("Y", "Z"):
        raise ValueError(f"up_axis must be 'Y' or 'Z', got {up_axis!r}")
    points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    counts = np.asarray(counts, dtype=np.int64)
    data = {key: np.asarray(value) for key, value in (curve_data or {}).items()}
    if cluster_ids is not None:
        data["cluster_id"] = np.asarray(cluster_ids, dtype=np.int32)
    looks = {}
    for key, values, width in ((COLOR, color, 3), (OPACITY, opacity, 1)):
        if values is not None:
            values = np.asarray(values, dtype=np.float32)
            looks[key] = np.broadcast_to(values, (len(points),) + ((3,) if width == 3 else ()))
    hair = HairArrays(points, counts, radius, looks, data,
                      {"up_axis": up_axis, "meters_per_unit": float(meters_per_unit)})
    return write_groom_stage(path, groom_attributes(hair), frames=frames, fps=fps,
                             comment=comment, custom_data=custom_data, curve_data=data)


def write_groom_stage(path, values, *, frames=None, fps=None, comment: str = "",
                      custom_data=None, curve_data=None) -> Path:
    """A groom's values (:func:`hairvtk.io.pipeline.groom_attributes`) as a USD stage, atomically.

    The stage says its up axis and metres per unit; ``/Groom`` (its default
    prim) holds the groom :data:`GROOM_PATH` (:func:`define_hair`) and the
    base :data:`BASE_PATH` (:func:`_write_base`).

    Parameters
    ----------
    path : str or Path
        ``.usda``, ``.usdc`` or ``.usd``.
    values : dict
        :func:`~hairvtk.io.pipeline.groom_attributes`.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation, one frame at a time: the strands' points (laid out as
        ``values["points"]``, :func:`~hairvtk.io.pipeline.strand_points`), and
        their radius (``None``: the first frame's), at time codes ``0, 1,
        ...``; the guides' follow (their points are strands'). Only what
        changes is time-sampled: ``points`` (and the extent) on every frame,
        the ``widths`` only once a frame's radius differs. What Unreal makes a
        groom cache of: ``points`` sampled at whole time codes, the same
        counts on every frame (``UsdToUnreal::ConvertGroomHierarchy``). The
        layer is saved every :data:`FRAMES_PER_SAVE` frames, so the write holds
        a few frames, not all (a ``.usda`` is written through a crate file
        beside it and exported).
    fps : float, optional
        With ``frames``: the stage's time codes (and frames) per second.
    comment : str, default: ""
        The layer's comment.
    custom_data : dict, optional
        The layer's ``customLayerData``, read after the last frame (a frames
        generator may fill it in).
    curve_data : dict, optional
        More numbers one per curve, written as ``uniform`` primvars of the strands.

    Returns
    -------
    Path
    """
    try:
        require_pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot write {str(path)!r}: {USD_HINT}") from None
    from pxr import Sdf, Usd, UsdGeom

    from .atomic import atomic_path, check_output_path, scratch_path

    path = check_output_path(path, suffixes=set(USD_SUFFIXES))
    text = path.suffix.lower() == ".usda"
    # an animation is written to a crate file, saved as it grows, and a text file made from it
    crate_file = (scratch_path(path, ".usdc") if text and frames is not None
                  else contextlib.nullcontext(None))
    with atomic_path(path) as tmp, crate_file as crate:
        crate = crate or tmp
        layer = Sdf.Layer.CreateNew(str(crate), args={"format": "usda" if crate.suffix.lower()
                                                      == ".usda" else "usdc"})
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if values["up_axis"] == "Z"
                               else UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, float(values["meters_per_unit"]))
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if comment:
            layer.comment = comment
        strands, guides = define_hair(stage, GROOM_PATH, values, curve_data=curve_data)
        if values.get("base") is not None:
            _write_base(stage, values["base"])
        if frames is not None:
            _write_frames(stage, layer, strands, guides, values, frames, fps)
        if custom_data:
            layer.customLayerData = dict(custom_data)
        layer.Save()
        if crate != tmp:
            layer.Export(str(tmp))
    return path


#: What hairvtk writes itself on the strands' prim: not passed on again from ``curve_data``.
_OWN = {"cluster_id", "root", "direction", "root_uv", "guide", "closest_guides",
        "guide_weights", "strand_id", "surface_uv_coordinate", "rest_position"}


def define_hair(stage, where: str, values, *, curve_data=None):
    """Define the groom ``where`` of ``stage``: the one place hair prims are made.

    ``where`` is an ``Xform`` applying Unreal's ``GroomAPI`` (what its USD
    groom translator imports as a groom, ``FUsdGroomTranslator::IsGroomPrim``)
    with ``userProperties:groom_version_major``, ``_minor`` (int) and
    ``groom_tool`` (string); ``where/Strands`` the strands to render and,
    where the groom has guides, ``where/Guides`` (``purpose = "guide"``).
    Each is a linear ``BasisCurves``: ``curveVertexCounts``, ``points``,
    ``widths`` (diameters in stage units), ``extent`` and the ``uniform``
    primvars ``groom_id``, ``groom_group_id``, ``groom_guide`` (int),
    ``groom_root_uv`` (texCoord2f), ``groom_closest_guides`` and
    ``groom_guide_weights`` (float3: Unreal reads three guides as float
    triplets), the ``vertex`` primvar ``groom_color`` (float3: Unreal takes
    ``float3``, not ``color3f``), and hairvtk's own ``guide`` and
    ``cluster_id`` (int). For Blender the strands also have
    ``surface_uv_coordinate`` (texCoord2f, uniform: the root's ``(u, v)``, what
    its hair attaches by) and ``rest_position`` (point3f, vertex), and
    ``displayColor`` / ``displayOpacity``.

    Parameters
    ----------
    stage : pxr.Usd.Stage
    where : str
        The groom's path.
    values : dict
        :func:`hairvtk.io.pipeline.groom_attributes`.
    curve_data : dict, optional
        More numbers one per curve (``uniform`` primvars of the strands).

    Returns
    -------
    strands : pxr.UsdGeom.BasisCurves
    guides : pxr.UsdGeom.BasisCurves or None
    """
    from pxr import Sdf, UsdGeom

    groom = UsdGeom.Xform.Define(stage, where)
    prim = groom.GetPrim()
    prim.AddAppliedSchema(GROOM_API)
    for name, kind, value in (("groom_version_major", Sdf.ValueTypeNames.Int,
                               int(values["groom_version_major"])),
                              ("groom_version_minor", Sdf.ValueTypeNames.Int,
                               int(values["groom_version_minor"])),
                              ("groom_tool", Sdf.ValueTypeNames.String, str(values["groom_tool"]))):
        prim.CreateAttribute(f"userProperties:{name}", kind, custom=True).Set(value)
    strands = _define_curves(stage, f"{where}/Strands", values, blender=True)
    primvars = UsdGeom.PrimvarsAPI(strands.GetPrim())
    for key, array in (curve_data or {}).items():  # a file's other numbers, one per curve
        array = np.asarray(array)
        if (key in _OWN or key.startswith("groom_") or array.ndim != 1
                or array.dtype.kind not in "iuf" or len(array) != len(values["counts"])):
            continue
        _primvar(primvars, key, array, "uniform")
    guides = None
    if values.get("guides") is not None:
        guides = _define_curves(stage, f"{where}/Guides", values["guides"], blender=False)
        guides.CreatePurposeAttr(UsdGeom.Tokens.guide)
    return strands, guides


def _define_curves(stage, where, part, *, blender):
    """One linear ``BasisCurves`` of a groom (its strands, or its guides) from pipeline values."""
    from pxr import UsdGeom, Vt

    points = np.ascontiguousarray(part["points"], dtype=np.float32)
    counts = np.asarray(part["counts"], dtype=np.int32)
    curves = UsdGeom.BasisCurves.Define(stage, where)
    curves.CreateTypeAttr(UsdGeom.Tokens.linear)
    curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    widths = part["widths"]
    curves.CreateWidthsAttr(_widths_value(widths.values))
    curves.SetWidthsInterpolation(getattr(UsdGeom.Tokens, widths.interpolation))
    if len(points):
        curves.CreateExtentAttr(_extent(points, widths.values))
    primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
    for key in ("groom_id", "groom_group_id", "groom_guide", "guide"):
        _primvar(primvars, key, part[key].values.astype(np.int32), "uniform")
    if "cluster_id" in part:
        _primvar(primvars, "cluster_id", part["cluster_id"].values.astype(np.int32), "uniform")
    if "groom_root_uv" in part:
        _primvar(primvars, "groom_root_uv", part["groom_root_uv"].values, "uniform", "texCoord2f")
        if blender:
            _primvar(primvars, "surface_uv_coordinate", part["groom_root_uv"].values, "uniform",
                     "texCoord2f")
    for key in ("groom_closest_guides", "groom_guide_weights"):
        if key in part:
            _primvar(primvars, key, part[key].values.astype(np.float32), "uniform", "float3")
    if "groom_color" in part:
        color = part["groom_color"].values
        _primvar(primvars, "groom_color", color, "vertex", "float3")
        interpolation, shown = _look_interpolation(color, counts, 3)
        curves.CreateDisplayColorPrimvar(interpolation).Set(Vt.Vec3fArray.FromNumpy(shown))
    if "opacity" in part:
        interpolation, shown = _look_interpolation(part["opacity"].values, counts, 1)
        curves.CreateDisplayOpacityPrimvar(interpolation).Set(Vt.FloatArray.FromNumpy(shown))
    if blender:
        _primvar(primvars, "rest_position", points, "vertex", "point3f")
    return curves


def _primvar(primvars, name, values, interpolation, kind=None):
    """A primvar of ``values``.

    Int or float arrays, or ``kind`` (``texCoord2f``, ``float3``, ``point3f``) rows.
    """
    from pxr import Sdf, UsdGeom, Vt

    values = np.ascontiguousarray(values)
    if kind == "texCoord2f":
        type_name, array = Sdf.ValueTypeNames.TexCoord2fArray, Vt.Vec2fArray
    elif kind in ("float3", "point3f"):
        type_name = (Sdf.ValueTypeNames.Float3Array if kind == "float3"
                     else Sdf.ValueTypeNames.Point3fArray)
        array = Vt.Vec3fArray
    elif values.dtype.kind in "iu":
        type_name, array, values = Sdf.ValueTypeNames.IntArray, Vt.IntArray, values.astype(np.int32)
    else:
        type_name, array = Sdf.ValueTypeNames.FloatArray, Vt.FloatArray
    primvar = primvars.CreatePrimvar(name, type_name, getattr(UsdGeom.Tokens, interpolation))
    primvar.Set(array.FromNumpy(np.ascontiguousarray(values, dtype=np.int32 if array is Vt.IntArray
                                                     else np.float32)))
    return primvar


def _widths_value(widths):
    from pxr import Vt

    return Vt.FloatArray.FromNumpy(np.ascontiguousarray(np.asarray(widths, np.float32).reshape(-1)))


def _extent(points, widths):
    """The curves' box: the points', padded by the largest half width."""
    from pxr import Vt

    pad = float(np.max(widths)) / 2 if np.size(widths) else 0.0
    # column by column: a reduction over the rows of an (n, 3) array is many times slower
    low = [points[:, i].min() - pad for i in range(3)]
    high = [points[:, i].max() + pad for i in range(3)]
    return Vt.Vec3fArray.FromNumpy(np.array([low, high], dtype=np.float32))


def _write_frames(stage, layer, strands, guides, values, frames, fps):
    """Time samples of the strands' and guides' points, extent and widths.

    ``points`` and the extent one per frame, and ``widths`` once they change, on the strands
    and their guides; the layer saved every :data:`FRAMES_PER_SAVE` frames that differ from the
    one before (a crate layer then holds the frames written in its file, not in memory; a frame
    like the one before is the same value again, which a crate file keeps once).
    """
    from pxr import Usd, Vt

    if fps is None:
        raise ValueError("fps: an animation's frames need their frames per second")
    stage.SetStartTimeCode(0)
    stage.SetTimeCodesPerSecond(float(fps))
    stage.SetFramesPerSecond(float(fps))
    prims = [(strands, None)]
    if guides is not None:
        prims.append((guides, values["guides"]["point_rows"]))
    crate = layer.GetFileFormat().formatId == "usdc"
    rest = np.asarray(values["widths"].values, dtype=np.float32)  # diameters, as every frame's
    constant = values["widths"].interpolation == "constant"
    last = {}  # (prim, name) -> (numpy value, its USD value) of the frame before
    sampled = False  # widths time-sampled (from the first frame whose radius differs)
    changed = n_frames = 0

    def value(key, array, make):
        """The USD value of ``array``: the frame before's when equal (one value in a crate)."""
        nonlocal changed
        if key in last and np.array_equal(last[key][0], array):
            return last[key][1]
        changed += key[1] == "points"
        last[key] = (array, make(array))
        return last[key][1]

    for i, (frame, frame_radius) in enumerate(frames):  # over the frames: one sample each
        time = Usd.TimeCode(i)
        frame = np.ascontiguousarray(frame, dtype=np.float32)
        if frame_radius is None:
            here = rest
        else:
            here = 2 * np.asarray(frame_radius, dtype=np.float32).reshape(-1)
            if constant and here.size > 1 and np.all(here == here[0]):
                here = here[:1]
        if not sampled and not np.array_equal(here, rest):
            for j in range(i):  # the frames before: the widths they had
                for curves, rows in prims:
                    curves.GetWidthsAttr().Set(value((curves, "widths"), _rows(rest, rows),
                                                     _widths_value), Usd.TimeCode(j))
            sampled = True
        for curves, rows in prims:
            points = frame if rows is None else frame[rows]
            widths = _rows(here, rows)
            if sampled:
                curves.GetWidthsAttr().Set(value((curves, "widths"), widths, _widths_value), time)
            curves.GetPointsAttr().Set(value((curves, "points"), points, Vt.Vec3fArray.FromNumpy),
                                       time)
            if len(points):
                curves.GetExtentAttr().Set(_extent(points, widths), time)
        n_frames = i + 1
        if crate and changed >= FRAMES_PER_SAVE:
            layer.Save()
            changed = 0
    stage.SetEndTimeCode(max(n_frames - 1, 0))


def _rows(widths, rows):
    """The guides' widths of the strands' (one value stays one)."""
    return widths if rows is None or widths.size == 1 else widths[rows]


def _look_interpolation(values, counts, width):
    """A colour (``width`` 3) or opacity (1) as a USD interpolation and its values, float32.

    ``constant`` (one value), ``uniform`` (one per curve) or ``vertex``.
    """
    from pxr import UsdGeom

    values = np.asarray(values, dtype=np.float32)
    one = (width,) if width == 3 else ()
    if values.shape == one or (len(values) and np.all(values == values[0])):
        return UsdGeom.Tokens.constant, np.ascontiguousarray(values.reshape((-1,) + one)[:1])
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    first = values[offsets[:-1]]
    if np.array_equal(np.repeat(first, counts, axis=0), values):
        return UsdGeom.Tokens.uniform, np.ascontiguousarray(first)
    return UsdGeom.Tokens.vertex, np.ascontiguousarray(values)


def _write_base(stage, base, groom=GROOM_PATH):
    """The base :data:`BASE_PATH`.

    A triangle ``Mesh`` with vertex normals and ``primvars:st`` (texCoord2f, vertex: Blender's
    UV map "st", Unreal's UV channel 0) that hold the roots, applying ``GroomBindingAPI`` with
    ``unreal:groomBinding:groom`` aimed at the groom (Unreal's
    ``UsdGroomTranslatorUtils::GetGroomPrimPath``).
    """
    from pxr import Sdf, UsdGeom, Vt

    prim = UsdGeom.Mesh.Define(stage, BASE_PATH)
    points = np.ascontiguousarray(base["points"], dtype=np.float32)
    prim.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    prim.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(base["face_counts"])))
    prim.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(
        np.ascontiguousarray(base["face_indices"])))
    prim.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    if len(points):
        prim.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
            np.stack([points.min(axis=0), points.max(axis=0)]).astype(np.float32)))
    prim.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(base["normals"])))
    prim.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    _primvar(UsdGeom.PrimvarsAPI(prim.GetPrim()), "st", base["uv"], "vertex", "texCoord2f")
    prim.GetPrim().AddAppliedSchema(GROOM_BINDING_API)
    prim.GetPrim().CreateRelationship(GROOM_BINDING_GROOM, custom=False).SetTargets(
        [Sdf.Path(groom)])


def write_groom_usd(groom, path) -> Path:
    """A groom as a USD groom stage.

    :func:`write_groom_stage` of :func:`hairvtk.io.pipeline.groom_attributes`: linear curves
    on the centrelines, the base a ``Mesh`` through the roots.

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.usda`` (text), ``.usdc`` or ``.usd`` (crate), written atomically.

    Returns
    -------
    Path
        ``path``.
    """
    from .._version import __version__
    from .pipeline import groom_attributes

    return write_groom_stage(path, groom_attributes(groom),
                             comment=f"hairvtk {__version__}: {groom.describe()}")


