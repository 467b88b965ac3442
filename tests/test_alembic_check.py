"""The Alembic rules of ``hairvtk check``: our own files pass, the usual faults are caught."""

import numpy as np
import pytest

from hairvtk import grow
from hairvtk.io import HairFormatError, export
from hairvtk.io.alembic_check import check_alembic

Abc = pytest.importorskip("alembic3d.Abc")
import imath  # noqa: E402
from alembic3d import AbcGeom  # noqa: E402


def _archive(path, *, version=True, width_scope="kVertexScope", guide_kind="int", mesh=False):
    """Three two-point curves with the faults asked for."""
    archive = Abc.OArchive(str(path))
    xform = AbcGeom.OXform(archive.getTop(), "groom")
    if version:
        user = xform.getSchema().getUserProperties()
        Abc.OInt16Property(user, "groom_version_major").setValue(1)
        Abc.OInt16Property(user, "groom_version_minor").setValue(5)
    curves = AbcGeom.OCurves(xform, "hair")
    points = imath.V3fArray(6)
    np.asarray(points)[...] = np.arange(18).reshape(6, 3)
    counts = imath.IntArray(3)
    np.asarray(counts)[...] = 2
    scope = getattr(AbcGeom.GeometryScope, width_scope)
    n = 6 if width_scope == "kVertexScope" else 3
    widths = imath.FloatArray(n)
    np.asarray(widths)[...] = 0.1
    curves.getSchema().set(AbcGeom.OCurvesSchemaSample(
        points, counts, AbcGeom.CurveType.kLinear, AbcGeom.CurvePeriodicity.kNonPeriodic,
        AbcGeom.OFloatGeomParamSample(widths, scope), AbcGeom.OV2fGeomParamSample(),
        AbcGeom.ON3fGeomParamSample(), AbcGeom.BasisType.kNoBasis))
    arb = curves.getSchema().getArbGeomParams()
    uniform = AbcGeom.GeometryScope.kUniformScope
    if guide_kind == "int":
        values = imath.IntArray(3)
        np.asarray(values)[...] = [1, 0, 0]
        AbcGeom.OInt32GeomParam(arb, "groom_guide", False, uniform, 1).set(
            AbcGeom.OInt32GeomParamSample(values, uniform))
    else:
        values = imath.FloatArray(3)
        np.asarray(values)[...] = [1, 0, 0]
        AbcGeom.OFloatGeomParam(arb, "groom_guide", False, uniform, 1).set(
            AbcGeom.OFloatGeomParamSample(values, uniform))
    if mesh:
        AbcGeom.OPolyMesh(archive.getTop(), "scalp")
    return path


def test_our_own_files_pass_for_both_targets(tmp_path):
    from hairvtk.groom.dynamics import simulate

    groom = grow(clusters=3, strands_per_cluster=3, parts=4, seed=1)
    groom.strands.curve_data["guide"] = (np.arange(9) % 3 == 0).astype(np.int8)
    groom.strands.curve_data["closest_guides"] = np.zeros((9, 3), np.int32)
    groom.strands.curve_data["guide_weights"] = np.full((9, 3), 1 / 3, np.float32)
    files = [export(groom, tmp_path / "grown.abc"), _archive(tmp_path / "plain.abc"),
             simulate(grow(clusters=2, strands_per_cluster=2, parts=3), seconds=0.1)
             .save(tmp_path / "anim.abc")]
    from hairvtk.io import convert

    files.append(convert(export(groom, tmp_path / "g.vtp", centerlines=True), tmp_path / "c.abc"))
    for path in files:
        for target in ("unreal", "blender"):
            reads, findings = check_alembic(path, target=target)
            assert findings == [], (path.name, target, findings)
            assert any("curves" in line for line in reads)
    reads, _ = check_alembic(files[0], target="unreal")
    assert "groom_version_minor = 5" in reads
    assert any(line.endswith("groom_closest_guides: int[3], uniform") for line in reads)


@pytest.mark.parametrize("fault, words", [
    (dict(width_scope="kVaryingScope"), "widths in varying scope: Unreal reads constant"),
    (dict(version=False), "no groom_version_major"),
    (dict(guide_kind="float"), "groom_guide is float32[1]: Unreal reads it as int[1]"),
    (dict(mesh=True), "/scalp is a PolyMesh: Unreal's groom importer refuses"),
])
def test_the_usual_faults_are_caught_for_unreal(tmp_path, fault, words):
    reads, findings = check_alembic(_archive(tmp_path / "bad.abc", **fault), target="unreal")
    assert findings and words in findings[0], findings
    assert all("\n" not in line for line in findings)


def test_one_width_for_all_is_dropped_by_blender(tmp_path):
    path = tmp_path / "one.abc"
    from hairvtk.io.alembic import write_abc

    write_abc(path, np.arange(12.0).reshape(4, 3), [2, 2], radius=0.5)
    assert check_alembic(path, target="blender")[1] == []  # written per vertex
    _archive(tmp_path / "uniform.abc", width_scope="kUniformScope")
    findings = check_alembic(tmp_path / "uniform.abc", target="blender")[1]
    assert len(findings) == 1 and "3 widths for 6 points" in findings[0]


def test_a_bad_file_is_one_line(tmp_path):
    (tmp_path / "x.abc").write_bytes(b"nonsense")
    with pytest.raises(HairFormatError, match="x.abc' is not a valid hair Alembic file"):
        check_alembic(tmp_path / "x.abc", target="unreal")
    with pytest.raises(ValueError, match="target must be 'unreal' or 'blender', got 'maya'"):
        check_alembic(tmp_path / "x.abc", target="maya")
