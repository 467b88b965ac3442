"""USD hair: ``BasisCurves`` in and out, through usd-core (``pxr``).

Reading takes every ``BasisCurves`` prim of the stage (in world space),
its ``curveVertexCounts``, ``points`` and ``widths`` (halved: USD widths are
diameters), and evaluates cubic curves (``bspline``, ``catmullRom``,
``bezier``; ``nonperiodic``, ``periodic`` and ``pinned`` wrap) to points with
numpy, ``samples_per_segment`` per segment, before the tubes are built.

Writing puts the strands in one ``BasisCurves`` prim. A groom's centreline
is a clamped uniform degree-2 B-spline, which USD's uniform cubic
``bspline`` basis cannot say; it is converted *exactly* instead: Bezier
extraction gives one quadratic Bezier segment per knot span, and degree
elevation makes each a cubic Bezier segment (``type = "cubic"``, ``basis =
"bezier"``, ``3 * n_segments + 1`` vertices per strand). The radius, a
B-spline over the same knots, is converted the same way and written as
``widths`` (twice the radius) with ``vertex`` interpolation, so a USD
renderer sees the groom's own tubes. Per-strand ``cluster_id`` and
``strand_id`` are ``uniform`` primvars; the base is a ``Mesh`` prim; the
stage's up axis and metres per unit are set.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..nurbs.cubic import (BASIS_MATRICES, basis_weights, evaluate_cubic,  # noqa: F401 (basis_weights)
                           quadratic_to_cubic_bezier, segment_layout, varying_at_samples)
from .hair import HairFormatError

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
    parts, radii, curve_parts, names, empty_prims = [], [], {}, [], []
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
        matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
        if not np.allclose(matrix, np.eye(4)):
            points = points @ matrix[:3, :3] + matrix[3, :3]  # row vectors, as USD's
        uniform = {}
        for primvar in UsdGeom.PrimvarsAPI(prim).GetPrimvars():
            if primvar.GetInterpolation() != UsdGeom.Tokens.uniform:
                continue
            values = primvar.Get()
            if values is None:
                continue
            values = np.asarray(values)
            if values.ndim >= 1 and len(values) == len(counts) and values.dtype.kind in "fiub":
                uniform[primvar.GetPrimvarName()] = values
        if kind == "cubic":
            varying = radius if isinstance(radius, _Varying) else None
            per_vertex = None if radius is None or varying is not None else radius[:, None]
            try:
                points, new_counts, radius_out = evaluate_cubic(
                    points, counts, basis=basis, wrap=wrap, samples_per_segment=samples_per_segment,
                    values=per_vertex)
            except ValueError as error:
                raise _bad(path, f"{where}: {error}") from None
            if varying is not None:
                radius = varying.at_samples(samples_per_segment)
            else:
                radius = None if radius is None else radius_out[:, 0]
            counts = new_counts
        elif wrap == "periodic":  # a closed polyline: the first point again at the end
            points, counts, radius = _close(points, counts, radius)
        parts.append((points, counts))
        radii.append(radius)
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
    return HairArrays(points, counts, radius, {}, curve_data, {"prims": names})


def _close(points, counts, radius):
    offsets = np.zeros(len(counts) + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    rows = np.insert(np.arange(len(points)), offsets[1:], offsets[:-1])
    return points[rows], counts + 1, (None if radius is None else radius[rows])


def _widths_per_vertex(radius, interpolation, counts, kind, basis, wrap, path, where):
    """USD widths as one radius per control vertex (``vertex`` interpolation's layout)."""
    from pxr import UsdGeom

    n_points = int(counts.sum())
    tokens = UsdGeom.Tokens
    if interpolation == tokens.constant or len(radius) == 1:
        return np.full(n_points, radius[0])
    if interpolation == tokens.uniform:
        if len(radius) != len(counts):
            raise _bad(path, f"{where}: {len(radius)} uniform widths for {len(counts)} curves")
        return np.repeat(radius, counts)
    if interpolation == tokens.vertex:
        if len(radius) != n_points:
            raise _bad(path, f"{where}: {len(radius)} vertex widths for {n_points} vertices")
        return radius
    # varying / faceVarying: one per segment end; spread linearly over each curve's vertices
    if kind == "linear":
        expected = counts
    else:
        n_segments, _ = segment_layout(counts, basis, wrap)
        expected = n_segments + (wrap != "periodic")
    if len(radius) != int(expected.sum()):
        raise _bad(path, f"{where}: {len(radius)} varying widths, the curves need "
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
              comment: str = "") -> Path:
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
            curves.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(
                np.stack([low - pad, high + pad]).astype(np.float32)))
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
        if base is not None:
            _write_base(stage, base)
        layer.Save()
    return path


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
    return write_usd(path, bezier, bezier_counts, basis="bezier", up_axis="Y",
                     radius=float(radius[0]) if constant else bezier_radius,
                     cluster_ids=groom.cluster_ids, base=groom.base,
                     comment=f"hairvtk {__version__}: {groom.describe()}")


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
