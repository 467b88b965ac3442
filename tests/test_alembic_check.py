"""The Alembic rules of ``hairvtk check``: our own files pass, the usual faults are caught."""

import numpy as np
import pytest

from hairvtk import grow
from hairvtk.io import HairFormatError, export
from hairvtk.io.alembic_check import check_alembic
from hairvtk.io.check import check_groom, check_report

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
    """A grown groom with children (and its guides apart), a loaded file on a fitted base, an
    animation and a converted file: nothing either importer would drop or misread."""
    from hairvtk import HairParams, load, simulate
    from hairvtk.io import convert
    from hairvtk.io.hair import write_hair

    children = [{"type": "interpolate", "count": 60, "keep_guides": True}]
    groom = grow(HairParams(base="sphere", clusters=4, strands_per_cluster=3, parts=4, seed=1,
                            modifiers=children))
    rng = np.random.default_rng(8)
    d = rng.normal(size=(40, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    scan = write_hair(tmp_path / "scan.hair", np.stack([30 * d + 3 * k * d for k in range(4)],
                                                       axis=1).reshape(-1, 3),
                      counts=np.full(40, 4), thickness=0.1)
    animated = grow(HairParams(base="sphere", clusters=2, strands_per_cluster=2, parts=3,
                               modifiers=children))
    files = [export(groom, tmp_path / "grown.abc"),
             export(load(scan, base="sphere"), tmp_path / "loaded.abc"),
             simulate(animated, seconds=0.1).save(tmp_path / "anim.abc"),
             convert(scan, tmp_path / "converted.abc"), _archive(tmp_path / "plain.abc")]
    for path in files:
        for target in ("unreal", "blender"):
            reads, findings = check_report(path, target)
            assert findings == [], (path.name, target, findings)
            assert check_groom(path, target) == []
            assert any("curves" in line for line in reads)
    reads, _ = check_report(files[0], "unreal")
    assert "groom_version_minor = 5" in reads
    assert any(line.endswith("/groom/hair.groom_closest_guides: int[3], uniform")
               for line in reads)
    assert any(line.startswith("/groom/guides: 12 curves") for line in reads)
    reads, _ = check_report(files[2], "unreal")
    assert any("time sample(s)" in line and "/groom/hair" in line and " 1 time" not in line
               for line in reads)


@pytest.mark.parametrize("fault, words", [
    (dict(width_scope="kVaryingScope"), "widths in varying scope: Unreal reads constant"),
    (dict(version=False), "no groom_version_major"),
    (dict(guide_kind="float"), "groom_guide is float32[1]: Unreal reads it as int[1]"),
    (dict(mesh=True), "/scalp is a PolyMesh: Unreal's groom importer refuses"),
])
def test_the_usual_faults_are_caught_for_unreal(tmp_path, fault, words):
    findings = check_groom(_archive(tmp_path / "bad.abc", **fault), "unreal")  # hairvtk check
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


def test_the_command_takes_alembic_exit_0_1_2(tmp_path, capsys):
    from hairvtk.cli import main

    good = export(grow(clusters=2, strands_per_cluster=2, parts=3), tmp_path / "good.abc")
    assert main(["check", str(good), "--for", "unreal"]) == 0
    out = capsys.readouterr().out
    assert "unreal reads: groom_version_major = 1" in out and "takes it whole" in out
    bad = _archive(tmp_path / "old.abc", version=False)
    assert main(["check", str(bad), "--for", "unreal"]) == 1
    found = [line for line in capsys.readouterr().out.splitlines() if line.startswith("unreal: ")]
    assert len(found) == 2 and "no groom_version_major" in found[0]
    (tmp_path / "broken.abc").write_bytes(b"Ogawa" + bytes(40))
    assert main(["check", str(tmp_path / "broken.abc"), "--for", "blender"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "broken.abc" in err[0]
