"""What Unreal's and Blender's Alembic importers read of a hair archive, and what they drop.

:func:`check_alembic` is the Alembic part of ``hairvtk check FILE --for
unreal|blender``. Each rule names its source:

- Unreal: ``Engine/Plugins/Importers/AlembicHairImporter/Source/AlembicHairImporter/
  Private/AlembicHairTranslator.cpp`` (UE 5), ``FAlembicHairTranslator`` ("UE"
  below), and Epic's "Alembic for Grooms" schema page (1.5).
- Blender: ``source/blender/io/alembic/intern/abc_reader_curves.cc`` (Blender
  5.0), ``AbcCurveReader`` ("Blender" below).
"""

from __future__ import annotations

import numpy as np

from .alembic import ALEMBIC_HINT, _alembic, _bad
from .errors import HairFormatError

#: Targets :func:`check_alembic` knows.
TARGETS = ("unreal", "blender")
#: The groom attributes UE reads per strand or per vertex, with the kinds it reads them as
#: (UE ``ConvertAlembicAttributes``: Int8/16/32 as int, Float32 of extent 1-3 as float vectors;
#: HairAttributes.h gives each name its type).
UNREAL_ATTRIBUTES = {"groom_guide": ("int", 1), "groom_id": ("int", 1),
                     "groom_group_id": ("int", 1), "groom_clumpid": ("int", 1),
                     "groom_root_uv": ("float", 2), "groom_color": ("float", 3),
                     "groom_roughness": ("float", 1), "groom_ao": ("float", 1),
                     "groom_width": ("float", 1), "groom_closest_guides": ("int", 3),
                     "groom_guide_weights": ("float", 3)}
_INT = ("kInt8POD", "kInt16POD", "kInt32POD")
#: Unreal's ``HAIR_MAX_NUM_POINT_PER_CURVE``: points beyond it are trimmed.
UNREAL_MAX_POINTS = 255


def _pod(header):
    return str(header.getDataType().getPod()).split(".")[-1], header.getDataType().getExtent()


def _scope(header):
    """An arbGeomParam's scope from its metadata (``geoScope``: con, uni, var, vtx, fvr)."""
    return {"con": "constant", "uni": "uniform", "var": "varying", "vtx": "vertex",
            "fvr": "facevarying"}.get(header.getMetaData().get("geoScope"), "unknown")


def check_alembic(path, *, target: str):
    """What ``target``'s Alembic importer reads of the hair archive ``path``, and findings.

    Parameters
    ----------
    path : str or Path
        An ``.abc`` file.
    target : {"unreal", "blender"}

    Returns
    -------
    reads : list of str
        What the importer takes (objects, counts, units and axes, attributes).
    findings : list of str
        One line each: what it will drop or misread; empty when clean.

    Raises
    ------
    HairFormatError
        ``path`` is not an Alembic archive one can read.
    """
    if target not in TARGETS:
        raise ValueError(f"target must be 'unreal' or 'blender', got {target!r}")
    try:
        _alembic()
    except HairFormatError:
        raise HairFormatError(f"cannot check {str(path)!r}: {ALEMBIC_HINT}") from None
    from pathlib import Path

    from alembic3d import Abc, AbcGeom

    from .alembic_read import alembic_reason

    path = Path(path)
    if not path.is_file():
        raise HairFormatError(f"cannot read hair file {str(path)!r}: no such file")
    with open(path, "rb") as handle:
        if handle.read(5) != b"Ogawa":  # UE's factory opens Ogawa (setOgawaNumStreams)
            raise _bad(path, "it is not an Alembic (Ogawa) archive")
    try:
        return _check(path, target, Abc, AbcGeom)
    except HairFormatError:
        raise
    except Exception as error:  # noqa: BLE001 - Alembic's errors on damaged files vary
        raise _bad(path, alembic_reason(error)) from None


def _check(path, target, Abc, AbcGeom):
    wrap = Abc.WrapExistingFlag.kWrapExisting
    archive = Abc.IArchive(str(path))
    reads, findings = [], []
    curves, meshes, xforms = [], [], []

    def walk(obj):
        header = obj.getMetaData()
        if AbcGeom.ICurves.matches(header):
            curves.append(AbcGeom.ICurves(obj, wrap))
        elif AbcGeom.IPolyMesh.matches(header):
            meshes.append(obj.getFullName())
        elif AbcGeom.IXform.matches(header):
            xforms.append(AbcGeom.IXform(obj, wrap))
        for i in range(obj.getNumChildren()):
            walk(obj.getChild(i))

    walk(archive.getTop())
    if target == "unreal" and meshes:  # UE ValidateObject / CanTranslate
        findings.append(f"{meshes[0]} is a PolyMesh: Unreal's groom importer refuses an archive "
                        f"that holds one (UE CanTranslate)")
    if not curves:
        findings.append("no Curves object: the importer finds no strands (UE CanTranslate; "
                        "Blender makes no hair object)")
        return reads, findings
    if target == "unreal":
        _check_groom_properties(xforms, curves, reads, findings, Abc)
    for obj in curves:
        _check_curves(obj, target, reads, findings)
    if target == "unreal":
        reads.append("units and axes: centimetres, the file's axes turned by the import "
                     "options' rotation (UE FGroomConversionSettings; UNIT_TO_CM = 1)")
    else:
        reads.append("units and axes: Y up turned to Z up, the import's scale on the object "
                     "(Blender copy_zup_from_yup; a file in centimetres wants scale 0.01)")
    return reads, findings


def _check_groom_properties(xforms, curves, reads, findings, Abc):
    """Groom-scope properties, where Unreal's ``ParseObject`` looks for them.

    On the first Xform's user properties (schema 1.1+) or its arbGeomParams (1.0), else on the
    Curves' user properties (1.3+).
    """
    found = {}
    for source in [x.getSchema().getUserProperties() for x in xforms[:1]] + \
                  [x.getSchema().getArbGeomParams() for x in xforms[:1]] + \
                  [c.getSchema().getUserProperties() for c in curves[:1]]:
        if not source.valid() or not source.getNumProperties():
            continue
        for i in range(source.getNumProperties()):
            header = source.getPropertyHeader(i)
            found.setdefault(header.getName(), (source, header))
        break  # UE stops at the first place that has any
    for name in ("groom_version_major", "groom_version_minor"):
        if name not in found:
            findings.append(f"no {name}: Unreal cannot tell the groom schema's version "
                            f"(Alembic for Grooms 1.5: int16 user properties on the groom Xform)")
            continue
        source, header = found[name]
        pod, extent = _pod(header)
        if not header.isScalar() or pod not in ("kInt16POD", "kInt32POD") or extent != 1:
            findings.append(f"{name} is {pod[1:-3].lower()}[{extent}] "
                            f"{'scalar' if header.isScalar() else 'array'}: Unreal reads an "
                            f"int16 or int32 scalar (UE SetGroomAttributes)")
            continue
        value = (Abc.IInt16Property if pod == "kInt16POD" else Abc.IInt32Property)(
            source, name).getValue()
        reads.append(f"{name} = {value}")
    if "groom_tool" in found:
        reads.append("groom_tool (string)")


def _check_curves(obj, target, reads, findings):
    from alembic3d import AbcGeom  # noqa: F401

    where = obj.getFullName()
    schema = obj.getSchema()
    sample = schema.getValue()
    counts = np.asarray(sample.getCurvesNumVertices(), dtype=np.int64)
    n_points = len(sample.getPositions())
    kind, basis = str(sample.getType()).split(".")[-1], str(sample.getBasis()).split(".")[-1]
    reads.append(f"{where}: {len(counts)} curves, {n_points} points, {kind[1:].lower()} "
                 f"{basis[1:].lower()}, {schema.getNumSamples()} time sample(s)")
    if int(counts.sum()) != n_points:  # UE: the curves from the first overflow are skipped
        findings.append(f"{where}: the vertex counts add up to {int(counts.sum())}, the points "
                        f"are {n_points}: the curves past the points are skipped (UE ParseObject)")
    # UE GroomBuilder.cpp, BuildHairDescriptionGroups: HAIR_MAX_NUM_POINT_PER_CURVE (255)
    if target == "unreal" and counts.size and counts.max() > UNREAL_MAX_POINTS:
        findings.append(f"{where}: {int(np.count_nonzero(counts > UNREAL_MAX_POINTS))} strands "
                        f"have more than {UNREAL_MAX_POINTS} points (up to {int(counts.max())}): "
                        f"Unreal trims the points beyond")
    if target == "unreal" and kind != "kLinear":
        findings.append(f"{where}: {kind[1:].lower()} {basis[1:].lower()} curves: Unreal takes "
                        f"their vertices as a polyline (it records the basis, nothing evaluates "
                        f"it)")
    if target == "blender" and kind == "kVariableOrder" and sample.getOrders() is None:
        findings.append(f"{where}: variable-order curves without orders: Blender reads them as "
                        f"poly curves (abc_reader_curves.cc, #126324)")
    widths = schema.getWidthsParam()
    if not widths.valid():
        findings.append(f"{where}: no widths: the importer gives every strand its default width")
    else:
        scope = str(widths.getScope()).split(".")[-1]
        values = len(widths.getExpandedValue().getVals())
        if target == "unreal" and scope not in ("kConstantScope", "kUniformScope",
                                                "kVertexScope"):
            findings.append(f"{where}: widths in {scope[1:-5].lower()} scope: Unreal reads "
                            f"constant, uniform or vertex widths and drops these (UE ParseObject)")
        elif target == "blender" and values <= 1:
            findings.append(f"{where}: one width for all: Blender reads widths only when there "
                            f"is more than one, and drops it (abc_reader_curves.cc)")
        elif target == "blender" and values != n_points:
            findings.append(f"{where}: {values} widths for {n_points} points: Blender reads one "
                            f"per point (abc_reader_curves.cc)")
        else:
            reads.append(f"{where}: widths, {scope[1:-5].lower()}, {values} values")
    arb = schema.getArbGeomParams()
    names = [arb.getPropertyHeader(i) for i in range(arb.getNumProperties())] if arb.valid() else []
    if target == "blender":
        groom = sorted(h.getName() for h in names)
        if groom:
            reads.append(f"{where}: not read by Blender's importer (kept for other tools): "
                         f"{', '.join(groom)}")
        return
    for header in names:
        name = header.getName()
        if not name.startswith("groom_"):  # UE IsAttributeValid
            continue
        pod, extent = _pod(header)
        scope = _scope(header)
        if not header.isArray():
            findings.append(f"{where}.{name}: a scalar property: Unreal reads arbGeomParams that "
                            f"are arrays (UE ConvertAlembicAttributes)")
            continue
        expected = UNREAL_ATTRIBUTES.get(name)
        kind_of = ("int" if pod in _INT else "float" if pod in ("kFloat32POD", "kFloat64POD")
                   else pod)
        if expected is not None and (kind_of, extent) != expected:
            findings.append(f"{where}.{name} is {pod[1:-3].lower()}[{extent}]: Unreal reads it as "
                            f"{expected[0]}[{expected[1]}] and ignores this one (HairAttributes.h)")
            continue
        if scope not in ("constant", "uniform", "vertex"):
            findings.append(f"{where}.{name} in {scope} scope: Unreal reads constant, uniform or "
                            f"vertex attributes and drops it (UE ConvertAlembicAttribute)")
            continue
        reads.append(f"{where}.{name}: {kind_of}[{extent}], {scope}")
