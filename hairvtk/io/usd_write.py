"""USD hair written: ``BasisCurves`` of a groom or of curves, time samples of an animation.

Writing puts the strands in one ``BasisCurves`` prim. A groom's centreline
is a clamped uniform degree-2 B-spline, which USD's uniform cubic
``bspline`` basis cannot say; it is converted *exactly* instead: Bezier
extraction gives one quadratic Bezier segment per knot span, and degree
elevation makes each a cubic Bezier segment (``type = "cubic"``, ``basis =
"bezier"``, ``3 * n_segments + 1`` vertices per strand). The radius, a
B-spline over the same knots, is converted the same way and written as
``widths`` (twice the radius) with ``vertex`` interpolation, so a USD
renderer sees the groom's own tubes; a colour and opacity (a loaded file's)
are ``displayColor`` and ``displayOpacity``, ``constant``, ``uniform`` or
``vertex`` as they vary, converted along the curve in the same way. Per-strand ``cluster_id`` and
``strand_id`` are ``uniform`` primvars; the base is a ``Mesh`` prim; the
stage's up axis and metres per unit are set.

Reading is :mod:`hairvtk.io.usd`.
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np

from ..nurbs.cubic import quadratic_to_cubic_bezier
from .errors import HairFormatError
from .usd import USD_HINT, USD_SUFFIXES, require_pxr


#: The up axis and unit of hairvtk's own hair (the bases, the simulation's gravity: see
#: :data:`hairvtk.groom.dynamics.animation.UP`), when a groom or file does not say.
UP_AXIS = "Y"
#: Frames of an animation set between two saves of the layer: the memory a write holds.
FRAMES_PER_SAVE = 4


def stage_axes(metadata) -> tuple[str, float]:
    """The up axis and metres per unit that hair with ``metadata`` means.

    A USD file's own (``metadata["up_axis"]``, ``["meters_per_unit"]``, as
    :func:`read_usd_curves` reads them), else hairvtk's: :data:`UP_AXIS`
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


def write_usd(path, points, counts, *, radius, up_axis: str, meters_per_unit: float,
              basis: str = "linear", cluster_ids=None, curve_data=None, base=None,
              comment: str = "", color=None, opacity=None, frames=None, fps=None,
              custom_data=None) -> Path:
    """Strands as one ``BasisCurves`` prim (and a base ``Mesh``) in a USD stage, atomically.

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
    basis : {"linear", "bezier", "bspline"}, default: "linear"
        ``linear`` polylines, or ``cubic`` curves: ``bezier`` (``points`` are
        Bezier vertices, ``3 * n_segments + 1`` per curve) or ``bspline``
        (uniform, nonperiodic: ``n_segments + 3`` per curve).
    cluster_ids : (n_curves,) array_like of int, optional
        The ``cluster_id`` primvar; ``strand_id`` is always written.
    curve_data : dict, optional
        More ``uniform`` primvars (numbers, one per curve).
    base : pyvista.PolyData, optional
        Written as the ``/Groom/Base`` ``Mesh`` prim (triangulated).
    color : (3,) or (n_points, 3) array_like, optional
        RGB in [0, 1]: the ``displayColor`` primvar, ``constant`` when one
        colour, ``uniform`` when each curve has one, else ``vertex``.
    opacity : float or (n_points,) array_like, optional
        The ``displayOpacity`` primvar, the same way.
    frames : iterable of ((n_points, 3) array_like, radius or None), optional
        An animation, one frame at a time: its points, and its radius
        (``None``: ``radius``), at time codes ``0, 1, ...``. Only what changes
        is time-sampled: ``points`` (and the extent) on every frame, the
        ``widths`` only once a frame's radius differs from ``radius``. The
        layer is saved every :data:`FRAMES_PER_SAVE` frames, so the write
        holds a few frames, not all (a ``.usda`` is written through a crate
        file beside it and exported).
    fps : float, optional
        With ``frames``: the stage's time codes (and frames) per second.
    custom_data : dict, optional
        The layer's ``customLayerData``, read after the last frame (a frames
        generator may fill it in).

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

    if up_axis not in ("Y", "Z"):
        raise ValueError(f"up_axis must be 'Y' or 'Z', got {up_axis!r}")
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
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if up_axis == "Z" else UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, float(meters_per_unit))
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if comment:
            layer.comment = comment
        curves = define_hair(stage, "/Groom/Hair", points, counts, radius=radius, basis=basis,
                             cluster_ids=cluster_ids, curve_data=curve_data, color=color,
                             opacity=opacity)
        if base is not None:
            _write_base(stage, base)
        if frames is not None:
            _write_frames(stage, layer, curves, frames, fps, radius)
        if custom_data:
            layer.customLayerData = dict(custom_data)
        layer.Save()
        if crate != tmp:
            layer.Export(str(tmp))
    return path


def define_hair(stage, where: str, points, counts, *, radius, basis: str = "linear",
                cluster_ids=None, curve_data=None, color=None, opacity=None):
    """Define the ``BasisCurves`` prim ``where`` of ``stage``: the one place a hair prim is made.

    Its curves (type, basis, wrap, ``curveVertexCounts``), ``points``,
    ``widths``, ``extent``, the ``uniform`` primvars ``strand_id``,
    ``cluster_id`` and ``curve_data``, and ``displayColor`` /
    ``displayOpacity``. Parameters as :func:`write_usd`'s.

    Returns
    -------
    pxr.UsdGeom.BasisCurves
    """
    from pxr import Sdf, UsdGeom, Vt

    if basis not in ("linear", "bezier", "bspline"):
        raise ValueError(f"basis must be 'linear', 'bezier' or 'bspline', got {basis!r}")
    points = np.ascontiguousarray(points, dtype=np.float32)
    counts = np.asarray(counts, dtype=np.int32)
    curves = UsdGeom.BasisCurves.Define(stage, where)
    curves.CreateTypeAttr(UsdGeom.Tokens.linear if basis == "linear" else UsdGeom.Tokens.cubic)
    if basis != "linear":
        curves.CreateBasisAttr(getattr(UsdGeom.Tokens, basis))
    curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    radius = np.asarray(radius, dtype=np.float32)
    curves.CreateWidthsAttr(_widths(radius))
    curves.SetWidthsInterpolation(UsdGeom.Tokens.constant if radius.ndim == 0
                                  else UsdGeom.Tokens.vertex)
    if len(points):
        curves.CreateExtentAttr(_extent(points, radius))
    primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
    ids = {"strand_id": np.arange(len(counts), dtype=np.int32)}
    if cluster_ids is not None:
        ids["cluster_id"] = np.asarray(cluster_ids, dtype=np.int32)
    for key, values in (curve_data or {}).items():
        values = np.asarray(values)
        if key not in ids and values.ndim == 1 and values.dtype.kind in "iuf":
            ids[key] = values
    for key, values in ids.items():
        if values.dtype.kind in "iu":
            primvar = primvars.CreatePrimvar(key, Sdf.ValueTypeNames.IntArray,
                                             UsdGeom.Tokens.uniform)
            primvar.Set(Vt.IntArray.FromNumpy(values.astype(np.int32)))
        else:
            primvar = primvars.CreatePrimvar(key, Sdf.ValueTypeNames.FloatArray,
                                             UsdGeom.Tokens.uniform)
            primvar.Set(Vt.FloatArray.FromNumpy(values.astype(np.float32)))
    for values, create, width in ((color, curves.CreateDisplayColorPrimvar, 3),
                                  (opacity, curves.CreateDisplayOpacityPrimvar, 1)):
        if values is not None:
            interpolation, values = _look_interpolation(values, counts, width)
            create(interpolation).Set(Vt.Vec3fArray.FromNumpy(values) if width == 3
                                      else Vt.FloatArray.FromNumpy(values))
    return curves


def _widths(radius):
    from pxr import Vt

    return Vt.FloatArray.FromNumpy(np.ascontiguousarray(2 * np.asarray(radius, np.float32)
                                                        .reshape(-1)))


def _extent(points, radius):
    """The curves' box: the control points' (which hold every basis's curve), padded by the
    largest radius."""
    from pxr import Vt

    pad = float(np.max(radius)) if np.size(radius) else 0.0
    return Vt.Vec3fArray.FromNumpy(np.stack([points.min(axis=0) - pad,
                                             points.max(axis=0) + pad]).astype(np.float32))


def _write_frames(stage, layer, curves, frames, fps, radius):
    """Time samples of ``points`` and the extent, one per frame, and of ``widths`` once they
    change; the layer saved every :data:`FRAMES_PER_SAVE` frames that differ from the one
    before (a crate layer then holds the frames written in its file, not in memory; a frame
    like the one before is the same value again, which a crate file keeps once)."""
    from pxr import Usd, Vt

    if fps is None:
        raise ValueError("fps: an animation's frames need their frames per second")
    stage.SetStartTimeCode(0)
    stage.SetTimeCodesPerSecond(float(fps))
    stage.SetFramesPerSecond(float(fps))
    points_attr, widths_attr, extent_attr = (curves.GetPointsAttr(), curves.GetWidthsAttr(),
                                             curves.GetExtentAttr())
    crate = layer.GetFileFormat().formatId == "usdc"
    rest = np.asarray(radius, dtype=np.float32)
    last = {}  # name -> (numpy value, its USD value) of the frame before
    sampled = False  # widths time-sampled (from the first frame whose radius differs)
    changed = n_frames = 0

    def value(name, array, make):
        """The USD value of ``array``: the frame before's when equal (one value in a crate)."""
        nonlocal changed
        if name in last and np.array_equal(last[name][0], array):
            return last[name][1]
        changed += name == "points"
        last[name] = (array, make(array))
        return last[name][1]

    for i, (frame, frame_radius) in enumerate(frames):  # over the frames: one sample each
        time = Usd.TimeCode(i)
        frame = np.ascontiguousarray(frame, dtype=np.float32)
        here = rest if frame_radius is None else np.asarray(frame_radius, dtype=np.float32)
        if not sampled and not np.array_equal(here, rest):
            for j in range(i):  # the frames before: the radius they had
                widths_attr.Set(value("widths", rest, _widths), Usd.TimeCode(j))
            sampled = True
        if sampled:
            widths_attr.Set(value("widths", here, _widths), time)
        points_attr.Set(value("points", frame, Vt.Vec3fArray.FromNumpy), time)
        if extent_attr:
            extent_attr.Set(_extent(frame, here), time)
        n_frames = i + 1
        if crate and changed >= FRAMES_PER_SAVE:
            layer.Save()
            changed = 0
    stage.SetEndTimeCode(max(n_frames - 1, 0))


def _look_interpolation(values, counts, width):
    """A colour (``width`` 3) or opacity (1) as a USD interpolation and its values, float32:
    ``constant`` (one value), ``uniform`` (one per curve) or ``vertex``."""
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


def _write_base(stage, mesh):
    from pxr import UsdGeom, Vt

    from ..mesh._vtk import vtk_to_numpy

    triangles = mesh.triangulate() if mesh.n_cells else mesh
    faces = vtk_to_numpy(triangles.GetPolys().GetConnectivityArray()).astype(np.int32)
    prim = UsdGeom.Mesh.Define(stage, "/Groom/Base")
    points = np.ascontiguousarray(triangles.points, dtype=np.float32)
    prim.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    prim.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(faces) // 3, 3, np.int32)))
    prim.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(faces)))
    prim.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    if len(points):
        prim.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
            np.stack([points.min(axis=0), points.max(axis=0)]).astype(np.float32)))
    normals = triangles.point_data.get("Normals")
    if normals is not None:
        prim.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(normals, np.float32)))
        prim.SetNormalsInterpolation(UsdGeom.Tokens.vertex)


def write_groom_usd(groom, path) -> Path:
    """A groom as USD: its NURBS centrelines as exact cubic Bezier ``BasisCurves``, the base a ``Mesh``."""
    from .._version import __version__

    strands = groom.strands
    control = np.asarray(groom.control_points, dtype=np.float64)
    counts = strands.counts
    bezier, bezier_counts = quadratic_to_cubic_bezier(control, counts)
    radius = np.asarray(groom.radius, dtype=np.float64)
    bezier_radius, _ = quadratic_to_cubic_bezier(radius, counts)
    constant = radius.size and np.all(radius == radius[0])
    look = {}  # a loaded groom's own colour and opacity: B-splines too, converted the same way
    for key, values in (("color", groom.color), ("opacity", groom.opacity)):
        if values is not None:
            values = np.asarray(values, dtype=np.float64)
            look[key] = (values[0] if np.all(values == values[0])
                         else np.clip(quadratic_to_cubic_bezier(values, counts)[0], 0.0, 1.0))
    up_axis, meters_per_unit = stage_axes(groom.metadata)
    return write_usd(path, bezier, bezier_counts, basis="bezier", up_axis=up_axis,
                     meters_per_unit=meters_per_unit,
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=groom.cluster_ids, base=groom.base,
                     comment=f"hairvtk {__version__}: {groom.describe()}", **look)
