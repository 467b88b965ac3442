"""USD hair: ``BasisCurves`` in and out, through usd-core (``pxr``).

Reading takes every ``BasisCurves`` prim of the stage (in world space),
its ``curveVertexCounts``, ``points`` and ``widths`` (halved: USD widths are
diameters), and evaluates cubic curves (``bspline``, ``catmullRom``,
``bezier``; ``nonperiodic``, ``periodic`` and ``pinned`` wrap) to points with
numpy, ``samples_per_segment`` per segment, before the tubes are built.

The strands' own look is read from the ``displayColor`` and ``displayOpacity``
primvars (``constant``, ``uniform``, ``vertex`` or ``varying``, indexed or
not, evaluated along cubic curves as the widths are) into the point
attributes ``color`` and ``opacity``; prims without them get
:data:`~hairvtk.io.hair.HAIR_DEFAULT_COLOR` and opacity 1 when others have them.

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
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..nurbs.cubic import (BASIS_MATRICES, basis_weights, evaluate_cubic,  # noqa: F401 (basis_weights)
                           quadratic_to_cubic_bezier, segment_layout, varying_at_samples)
from ..groom.curves import COLOR, OPACITY
from .hair import HAIR_DEFAULT_COLOR, HairFormatError

#: What to install for USD files.
USD_HINT = "USD files need usd-core: pip install hairvtk[usd] (or pip install usd-core)"
USD_SUFFIXES = (".usd", ".usda", ".usdc")


def _pxr():
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError:
        raise HairFormatError(USD_HINT) from None
    import pxr

    return pxr


def _bad(path, what):
    return HairFormatError(f"{str(path)!r} is not a valid hair USD file: {what}")


def read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4,
                    isolate: bool = True):
    """Every ``BasisCurves`` prim of a USD stage as :class:`~hairvtk.io.load.HairArrays`.

    Points are taken to world space (each prim's local-to-world transform at
    the default time); the radius is half the ``widths``; cubic curves are
    evaluated to ``samples_per_segment`` points per segment. Per-curve
    (``uniform``) primvars are kept as curve attributes.

    The stage is read in a child process (``isolate=True``,
    :func:`hairvtk.io.load.read_isolated`): usd-core's crate reader can crash
    or exhaust memory on a damaged ``.usdc`` file (seen here: SIGSEGV and
    terabyte ``madvise`` calls on flipped bytes), and that must not take the
    caller with it. Any failure comes back as one :class:`HairFormatError` line.
    """
    from .load import read_isolated, read_limit

    try:
        _pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot read {str(path)!r}: {USD_HINT}") from None
    limit = read_limit(max_memory)
    if not isolate:
        return _read_guarded(path, limit, samples_per_segment)
    return read_isolated("hairvtk.io.usd", "_read_guarded", path, limit, samples_per_segment,
                         library="usd-core")


def _read_guarded(path, limit, samples_per_segment):
    """:func:`_read_usd_curves` with usd-core's errors turned into :class:`HairFormatError`."""
    from ..groom.memory import MemoryLimitError

    try:
        return _read_usd_curves(path, max_memory=limit, samples_per_segment=samples_per_segment)
    except (HairFormatError, MemoryLimitError):
        raise
    except Exception as error:  # noqa: BLE001 - usd-core's errors on damaged files vary
        raise _bad(path, f"{type(error).__name__}: {_first_line(error)}") from None


def _read_usd_curves(path, *, max_memory=None, samples_per_segment: int = 4):
    """The reading itself, in this process (see :func:`read_usd_curves`)."""
    _pxr()
    from pxr import Tf, Usd, UsdGeom

    from .load import HairArrays, check_read_memory

    try:
        stage = Usd.Stage.Open(str(path))
    except Tf.ErrorException as error:
        raise _bad(path, _first_line(error)) from None
    if stage is None:
        raise _bad(path, "USD could not open it")
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    parts, radii, looks, curve_parts, names, empty_prims = [], [], [], {}, [], []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        curves = UsdGeom.BasisCurves(prim)
        where = str(prim.GetPath())
        try:
            counts = np.asarray(curves.GetCurveVertexCountsAttr().Get() or [], dtype=np.int64)
            points = np.asarray(curves.GetPointsAttr().Get() or [], dtype=np.float64)
        except Tf.ErrorException as error:
            raise _bad(path, f"{where}: {_first_line(error)}") from None
        if counts.size == 0:
            empty_prims.append(where)
            continue
        if counts.min() < 0:
            raise _bad(path, f"{where}: negative curveVertexCounts ({int(counts.min())})")
        if points.ndim != 2 or points.shape[1] != 3 or int(counts.sum()) != len(points):
            raise _bad(path, f"{where}: curveVertexCounts add up to {int(counts.sum())} points, "
                             f"points has {len(points)}")
        if not np.all(np.isfinite(points)):
            raise _bad(path, f"{where}: points have NaN or infinite values")
        kind = curves.GetTypeAttr().Get() or "cubic"
        basis = curves.GetBasisAttr().Get() or "bezier"
        wrap = curves.GetWrapAttr().Get() or "nonperiodic"
        if kind not in ("linear", "cubic") or basis not in BASIS_MATRICES or wrap not in (
                "nonperiodic", "periodic", "pinned"):
            raise _bad(path, f"{where}: unknown curve type {kind!r}, basis {basis!r} or wrap "
                             f"{wrap!r}")
        factor = 1 if kind == "linear" else samples_per_segment
        check_read_memory(path, 64 * factor * len(points) + 64 * len(counts),
                          max_memory=max_memory)
        widths = curves.GetWidthsAttr().Get()
        interpolation = curves.GetWidthsInterpolation()
        radius = None
        if widths is not None and len(widths):
            widths = np.asarray(widths, dtype=np.float64)
            if not np.all(np.isfinite(widths)) or widths.min() <= 0:
                raise _bad(path, f"{where}: widths must be finite and > 0")
            radius = _widths_per_vertex(widths / 2, interpolation, counts, kind, basis, wrap,
                                        path, where)
        look = {}
        for key, primvar in ((COLOR, curves.GetDisplayColorPrimvar()),
                             (OPACITY, curves.GetDisplayOpacityPrimvar())):
            values = primvar.ComputeFlattened() if primvar and primvar.HasValue() else None
            if values is None or len(values) == 0:
                continue
            values = np.asarray(values, dtype=np.float64)
            if not np.all(np.isfinite(values)):
                raise _bad(path, f"{where}: {primvar.GetPrimvarName()} has NaN or infinite values")
            look[key] = _widths_per_vertex(values, primvar.GetInterpolation(), counts, kind, basis,
                                           wrap, path, where, name=primvar.GetPrimvarName())
        matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
        if not np.allclose(matrix, np.eye(4)):
            points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as USD's
        uniform = {}
        for primvar in UsdGeom.PrimvarsAPI(prim).GetPrimvars():
            if (primvar.GetInterpolation() != UsdGeom.Tokens.uniform
                    or primvar.GetPrimvarName() in ("displayColor", "displayOpacity")):
                continue
            values = primvar.Get()
            if values is None:
                continue
            values = np.asarray(values)
            if values.ndim >= 1 and len(values) == len(counts) and values.dtype.kind in "fiub":
                uniform[primvar.GetPrimvarName()] = values
        if kind == "cubic":
            # the radius, colour and opacity per vertex evaluated with the points, in one go
            fields = {"radius": radius, **look}
            vertex = {key: v.reshape(len(v), -1) for key, v in fields.items()
                      if v is not None and not isinstance(v, _Varying)}
            try:
                points, new_counts, vertex_out = evaluate_cubic(
                    points, counts, basis=basis, wrap=wrap, samples_per_segment=samples_per_segment,
                    values=np.hstack(list(vertex.values())) if vertex else None)
            except ValueError as error:
                raise _bad(path, f"{where}: {error}") from None
            column = 0
            for key, v in vertex.items():
                out = vertex_out[:, column:column + v.shape[1]]
                fields[key] = out if fields[key].ndim == 2 else out[:, 0]
                column += v.shape[1]
            for key, v in fields.items():
                if isinstance(v, _Varying):  # a colour's rows one at a time
                    fields[key] = (v.at_samples(samples_per_segment) if v.values.ndim == 1 else
                                   np.stack([_Varying(v.values[:, i], v.n_segments, v.periodic)
                                             .at_samples(samples_per_segment)
                                             for i in range(v.values.shape[1])], axis=1))
            radius = fields.pop("radius")
            look = fields
            counts = new_counts
        elif wrap == "periodic":  # a closed polyline: the first point again at the end
            look = {key: _close(points, counts, v)[2] for key, v in look.items()}
            points, counts, radius = _close(points, counts, radius)
        parts.append((points, counts))
        radii.append(radius)
        looks.append(look)
        for key, values in uniform.items():
            curve_parts.setdefault(key, []).append((len(names), values))
        names.append(where)
    if not names and not empty_prims:
        raise _bad(path, "it has no BasisCurves prim, so no strands")
    if not parts:
        return HairArrays(np.empty((0, 3), np.float32), np.empty(0, np.int64), None, {}, {},
                          {"prims": empty_prims})
    points = np.concatenate([p for p, _ in parts]).astype(np.float32)
    counts = np.concatenate([c for _, c in parts])
    radius = None
    if any(r is not None for r in radii):
        fill = float(np.median(np.concatenate([r for r in radii if r is not None])))
        radius = np.concatenate([r if r is not None else np.full(int(c.sum()), fill)
                                 for r, (_, c) in zip(radii, parts)])
    curve_data = {}
    for key, pieces in curve_parts.items():
        if len(pieces) == len(parts) and len({v.dtype.kind for _, v in pieces}) == 1:
            curve_data[key] = np.concatenate([v for _, v in pieces])
    curve_data.pop("strand_id", None)
    point_data = {}
    for key, fill in ((COLOR, HAIR_DEFAULT_COLOR), (OPACITY, 1.0)):
        if any(key in look for look in looks):  # prims without it: the format's default
            point_data[key] = np.concatenate([
                look[key] if key in look else np.broadcast_to(fill, (int(c.sum()),) + np.shape(fill))
                for look, (_, c) in zip(looks, parts)]).astype(np.float32)
    metadata = {"prims": names}
    if UsdGeom.StageHasAuthoredMetersPerUnit(stage):  # the unit (simulate's gravity follows it)
        metadata["meters_per_unit"] = float(UsdGeom.GetStageMetersPerUnit(stage))
    if stage.HasAuthoredMetadata("upAxis"):  # and which way is up (gravity points down it)
        metadata["up_axis"] = str(UsdGeom.GetStageUpAxis(stage))
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


def _close(points, counts, radius):
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    rows = np.insert(np.arange(len(points)), offsets[1:], offsets[:-1])
    return points[rows], counts + 1, (None if radius is None else radius[rows])


def _widths_per_vertex(radius, interpolation, counts, kind, basis, wrap, path, where,
                       name="widths"):
    """USD widths as one radius per control vertex (``vertex`` interpolation's layout);
    any other primvar ``name`` too (``displayColor``: rows of 3)."""
    from pxr import UsdGeom

    n_points = int(counts.sum())
    tokens = UsdGeom.Tokens
    if interpolation == tokens.constant or len(radius) == 1:
        return np.repeat(radius[:1], n_points, axis=0)
    if interpolation == tokens.uniform:
        if len(radius) != len(counts):
            raise _bad(path, f"{where}: {len(radius)} uniform {name} for {len(counts)} curves")
        return np.repeat(radius, counts, axis=0)
    if interpolation == tokens.vertex:
        if len(radius) != n_points:
            raise _bad(path, f"{where}: {len(radius)} vertex {name} for {n_points} vertices")
        return radius
    # varying / faceVarying: one per segment end; spread linearly over each curve's vertices
    if kind == "linear":
        expected = counts
    else:
        n_segments, _ = segment_layout(counts, basis, wrap)
        expected = n_segments + (wrap != "periodic")
    if len(radius) != int(expected.sum()):
        raise _bad(path, f"{where}: {len(radius)} varying {name}, the curves need "
                         f"{int(expected.sum())}")
    if kind == "linear":
        return radius
    return _Varying(radius, n_segments, wrap == "periodic")


class _Varying:
    """Cubic curves' ``varying`` widths: one per segment boundary, linear within a segment."""

    def __init__(self, values, n_segments, periodic):
        self.values, self.n_segments, self.periodic = values, n_segments, periodic

    def at_samples(self, m: int) -> np.ndarray:
        """The values at :func:`evaluate_cubic`'s ``m * n_segments + 1`` samples per curve."""
        return varying_at_samples(self.values, self.n_segments, m, periodic=self.periodic)


def _first_line(error) -> str:
    text = str(error).strip().splitlines()
    lines = [line.strip() for line in text if line.strip()]
    for line in lines:
        if "Error" in line or "error" in line or "failed" in line.lower():
            return line[:200]
    return (lines[0] if lines else type(error).__name__)[:200]


# ---------------------------------------------------------------- writing


def write_usd(path, points, counts, *, radius, basis: str = "linear", cluster_ids=None,
              curve_data=None, base=None, up_axis: str = "Z", meters_per_unit: float = 0.01,
              comment: str = "", color=None, opacity=None, time_samples=None) -> Path:
    """Strands as one ``BasisCurves`` prim (and a base ``Mesh``) in a USD stage, atomically.

    Parameters
    ----------
    path : str or Path
        ``.usda`` (text), ``.usdc`` (crate) or ``.usd`` (crate).
    points : (n_points, 3) array_like
        Vertices, one curve after another.
    counts : (n_curves,) array_like of int
    radius : float or (n_points,) array_like
        Written as ``widths = 2 * radius`` (``constant`` or ``vertex``).
    basis : {"linear", "bezier"}, default: "linear"
        ``linear`` polylines, or ``cubic`` ``bezier`` curves (``points`` are
        then Bezier vertices, ``3 * n_segments + 1`` per curve).
    cluster_ids : (n_curves,) array_like of int, optional
        The ``cluster_id`` primvar; ``strand_id`` is always written.
    curve_data : dict, optional
        More ``uniform`` primvars (numbers, one per curve).
    base : pyvista.PolyData, optional
        Written as the ``/Groom/Base`` ``Mesh`` prim (triangulated).
    up_axis : {"Y", "Z"}, default: "Z"
    meters_per_unit : float, default: 0.01
    color : (3,) or (n_points, 3) array_like, optional
        RGB in [0, 1]: the ``displayColor`` primvar, ``constant`` when one
        colour, ``uniform`` when each curve has one, else ``vertex``.
    opacity : float or (n_points,) array_like, optional
        The ``displayOpacity`` primvar, the same way.
    time_samples : (frames, fps), optional
        An animation: ``frames`` ``(n_frames, n_points, 3)`` become time
        samples of ``points`` (and of the extent) at time codes ``0 ..
        n_frames - 1``, ``fps`` the stage's time codes (and frames) per second;
        ``points`` is then the default (frame 0) value.

    Returns
    -------
    Path
    """
    try:
        _pxr()
    except HairFormatError:
        raise HairFormatError(f"cannot write {str(path)!r}: {USD_HINT}") from None
    from pxr import Sdf, Usd, UsdGeom, Vt

    from .atomic import atomic_path, check_output_path

    path = check_output_path(path, suffixes=set(USD_SUFFIXES))
    points = np.ascontiguousarray(points, dtype=np.float32)
    counts = np.asarray(counts, dtype=np.int32)
    with atomic_path(path) as tmp:
        layer = Sdf.Layer.CreateNew(str(tmp), args={"format": "usda" if path.suffix.lower() ==
                                                    ".usda" else "usdc"})
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if up_axis == "Z" else UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, meters_per_unit)
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if comment:
            layer.comment = comment
        curves = UsdGeom.BasisCurves.Define(stage, "/Groom/Hair")
        curves.CreateTypeAttr(UsdGeom.Tokens.linear if basis == "linear" else UsdGeom.Tokens.cubic)
        if basis != "linear":
            curves.CreateBasisAttr(UsdGeom.Tokens.bezier)
        curves.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
        curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
        curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
        radius = np.asarray(radius, dtype=np.float32)
        widths = curves.CreateWidthsAttr(Vt.FloatArray.FromNumpy(
            np.ascontiguousarray(2 * radius.reshape(-1))))
        curves.SetWidthsInterpolation(UsdGeom.Tokens.constant if radius.ndim == 0
                                      else UsdGeom.Tokens.vertex)
        del widths
        if len(points):
            low, high = points.min(axis=0), points.max(axis=0)
            pad = float(radius.max()) if radius.size else 0.0
            extent = curves.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
                np.stack([low - pad, high + pad]).astype(np.float32)))
            if time_samples is not None:
                from pxr import Usd

                frames, fps = time_samples
                frames = np.asarray(frames, dtype=np.float32)
                stage.SetStartTimeCode(0)
                stage.SetEndTimeCode(len(frames) - 1)
                stage.SetTimeCodesPerSecond(float(fps))
                stage.SetFramesPerSecond(float(fps))
                attribute = curves.GetPointsAttr()
                for i, frame in enumerate(frames):  # over the frames: one time sample each
                    time = Usd.TimeCode(i)
                    attribute.Set(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(frame)), time)
                    extent.Set(Vt.Vec3fArray.FromNumpy(np.stack(
                        [frame.min(axis=0) - pad, frame.max(axis=0) + pad]).astype(np.float32)), time)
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
        if base is not None:
            _write_base(stage, base)
        layer.Save()
    return path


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
    from .. import __version__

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
    return write_usd(path, bezier, bezier_counts, basis="bezier", up_axis="Y",
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=groom.cluster_ids, base=groom.base,
                     comment=f"hairvtk {__version__}: {groom.describe()}", **look)


def check_compliance(path) -> list[str]:
    """Errors of usd-core's validators (``usdchecker``'s rules) on a stage; empty when it passes.

    Runs every registered validator that applies to a plain layer (the
    ``usdz`` package rules are left out: the stage is not a package).
    """
    _pxr()
    from pxr import Usd, UsdValidation

    registry = UsdValidation.ValidationRegistry()
    validators = [v for v in registry.GetOrLoadAllValidators()
                  if "usdz" not in v.GetMetadata().name.lower()
                  and "Package" not in v.GetMetadata().name]
    context = UsdValidation.ValidationContext(validators)
    stage = Usd.Stage.Open(str(path))
    errors = context.Validate(stage)
    return [f"{e.GetName()}: {e.GetMessage()}" for e in errors
            if e.GetType() in (UsdValidation.ValidationErrorType.Error,
                               UsdValidation.ValidationErrorType.Warn)]
