"""``hairvtk check FILE --for unreal|blender``: our own grooms pass, a broken one is caught."""

import numpy as np
import pytest

pxr = pytest.importorskip("pxr")
from pxr import Sdf, Usd, UsdGeom, Vt  # noqa: E402

from hairvtk import Groom, HairParams, grow, load, simulate  # noqa: E402
from hairvtk.cli import main  # noqa: E402
from hairvtk.io import HairFormatError, export  # noqa: E402
from hairvtk.io.check import check_groom  # noqa: E402
from hairvtk.io.hair import write_hair  # noqa: E402
from hairvtk.io.usd_write import GROOM_PATH, STRANDS_PATH  # noqa: E402

CHILDREN = [{"type": "interpolate", "count": 150, "keep_guides": True, "neighbors": 4}]


@pytest.fixture(scope="module")
def grown(tmp_path_factory):
    """A grown groom with guides and children on a sphere, tapered (vertex widths), as .usda."""
    groom = grow(HairParams(base="sphere", clusters=6, strands_per_cluster=4, parts=4,
                            taper=0.5, modifiers=CHILDREN))
    return export(groom, tmp_path_factory.mktemp("grown") / "groom.usda")


def loaded_file(folder):
    """A scanned-looking .hair file (roots a little off a sphere), loaded on a fitted sphere."""
    rng = np.random.default_rng(8)
    d = rng.normal(size=(120, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    roots = 30 * d * (1 + 0.005 * rng.normal(size=(120, 1)))
    points = np.stack([roots + 3 * k * d for k in range(4)], axis=1).reshape(-1, 3)
    return write_hair(folder / "scan.hair", points, counts=np.full(120, 4), thickness=0.1)


def edited(source, target, change):
    """A copy of the stage ``source`` at ``target`` after ``change(stage)``."""
    stage = Usd.Stage.Open(str(source))
    change(stage)
    stage.GetRootLayer().Export(str(target))
    return target


def strands_of(stage):
    return UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH))


@pytest.mark.parametrize("target", ["unreal", "blender"])
def test_our_own_grooms_pass(tmp_path, grown, target):
    """A grown groom with children, a loaded file on a fitted base, an animation and a
    converted file: nothing either importer would drop or misread."""
    hair = loaded_file(tmp_path)
    files = [grown, export(load(hair, base="sphere"), tmp_path / "loaded.usdc")]
    groom = grow(HairParams(base="sphere", clusters=4, strands_per_cluster=3, parts=4,
                            modifiers=CHILDREN))
    files.append(simulate(groom, seconds=0.1).save(tmp_path / "animation.usdc"))
    assert main(["convert", str(hair), str(tmp_path / "converted.usda")]) == 0
    files.append(tmp_path / "converted.usda")
    for path in files:
        assert check_groom(path, target) == [], path.name


def findings_of(out, target):
    """The command's findings, one a line (what the importer reads comes before them)."""
    return [line for line in out.splitlines() if line.startswith(f"{target}: ")]


def test_the_command_says_clean_with_status_0(grown, capsys):
    assert main(["check", str(grown), "--for", "unreal"]) == 0
    out = capsys.readouterr().out
    assert "unreal takes it whole" in out and findings_of(out, "unreal") == []
    # what Unreal reads: the strands and guides, their groom_* primvars, the units
    assert ("unreal reads: /Groom/Hair/Strands: 174 curves, 3480 points, linear, widths vertex"
            in out)
    assert "groom_closest_guides (float3, uniform)" in out
    assert "unreal reads: units and axes: metersPerUnit 0.01 (widths x 1 in cm), upAxis Y" in out


def test_a_wrong_width_scope_is_caught_for_each_importer(tmp_path, grown, capsys):
    def varying(stage):
        strands_of(stage).SetWidthsInterpolation(UsdGeom.Tokens.varying)

    path = edited(grown, tmp_path / "varying.usda", varying)
    findings = check_groom(path, "unreal")
    assert len(findings) == 1 and "widths are varying" in findings[0], findings
    assert check_groom(path, "blender") == []  # Blender reads varying widths per point

    def uniform(stage):  # one width a strand: Unreal's strand width, Blender's misread
        curves = strands_of(stage)
        n = len(curves.GetCurveVertexCountsAttr().Get())
        curves.GetWidthsAttr().Set(Vt.FloatArray([0.5] * n))
        curves.SetWidthsInterpolation(UsdGeom.Tokens.uniform)

    path = edited(grown, tmp_path / "uniform.usda", uniform)
    assert check_groom(path, "unreal") == []
    findings = check_groom(path, "blender")
    assert len(findings) == 1 and "uniform widths" in findings[0], findings
    assert main(["check", str(path), "--for", "blender"]) == 1
    out = findings_of(capsys.readouterr().out, "blender")
    assert len(out) == 1 and out[0].startswith("blender: /Groom/Hair/Strands:")


def test_a_missing_version_is_caught(tmp_path, grown, capsys):
    def no_version(stage):
        stage.GetPrimAtPath(GROOM_PATH).RemoveProperty("userProperties:groom_version_major")

    path = edited(grown, tmp_path / "old.usda", no_version)
    findings = check_groom(path, "unreal")
    assert len(findings) == 1 and "no userProperties:groom_version_major" in findings[0]
    assert main(["check", str(path), "--for", "unreal"]) == 1
    assert len(findings_of(capsys.readouterr().out, "unreal")) == 1


@pytest.mark.parametrize("kind, says", [("float", "looks it up as int"),
                                        ("uchar", "drops it"), ("bool", "drops it")])
def test_a_bad_groom_guide_type_is_caught(tmp_path, grown, kind, says):
    def retyped(stage):
        prim = strands_of(stage).GetPrim()
        primvars = UsdGeom.PrimvarsAPI(prim)
        values = np.asarray(primvars.GetPrimvar("groom_guide").Get())
        primvars.RemovePrimvar("groom_guide")
        type_name = {"float": Sdf.ValueTypeNames.FloatArray, "uchar": Sdf.ValueTypeNames.UCharArray,
                     "bool": Sdf.ValueTypeNames.BoolArray}[kind]
        primvars.CreatePrimvar("groom_guide", type_name, UsdGeom.Tokens.uniform).Set(
            values.astype({"float": np.float32, "uchar": np.uint8, "bool": bool}[kind]).tolist())

    findings = check_groom(edited(grown, tmp_path / f"{kind}.usda", retyped), "unreal")
    assert len(findings) == 1 and "groom_guide" in findings[0] and says in findings[0], findings


def test_what_else_unreal_would_misread(tmp_path, grown):
    def cubic_and_color3f(stage):
        curves = strands_of(stage)
        curves.GetTypeAttr().Set(UsdGeom.Tokens.cubic)
        curves.CreateBasisAttr(UsdGeom.Tokens.bspline)
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
        n = len(curves.GetPointsAttr().Get())
        primvars.CreatePrimvar("groom_color", Sdf.ValueTypeNames.Color3fArray,
                               UsdGeom.Tokens.vertex).Set(Vt.Vec3fArray([(1, 0, 0)] * n))

    findings = check_groom(edited(grown, tmp_path / "cubic.usda", cubic_and_color3f), "unreal")
    assert any("cubic bspline curves" in f for f in findings)
    assert any("groom_color is color3f[]" in f for f in findings)

    def crossed(stage):  # children naming guides of other groups
        curves = strands_of(stage)
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
        group = primvars.GetPrimvar("groom_group_id")
        group.Set(Vt.IntArray.FromNumpy(np.arange(len(group.Get()), dtype=np.int32) % 2))

    findings = check_groom(edited(grown, tmp_path / "crossed.usda", crossed), "unreal")
    assert any("closest guides are no guide of their group" in f for f in findings), findings

    def not_a_groom(stage):
        stage.GetPrimAtPath(GROOM_PATH).RemoveAppliedSchema("GroomAPI")

    findings = check_groom(edited(grown, tmp_path / "plain.usda", not_a_groom), "unreal")
    assert any("no prim applies GroomAPI" in f for f in findings)


def test_roots_off_their_surface_are_caught(tmp_path):
    """The base tessellation alone (no vertex at the roots): both importers move the roots."""
    from hairvtk.groom.attach import triangles
    from hairvtk.io.pipeline import groom_attributes
    from hairvtk.io.usd_write import write_groom_stage

    groom = grow(HairParams(base="sphere", clusters=4, strands_per_cluster=4, parts=3))
    values = groom_attributes(groom)
    faces = triangles(groom.shape)
    values["base"] = {"points": groom.shape.points.astype(np.float32),
                      "uv": groom.shape.uv.astype(np.float32),
                      "normals": groom.shape.normals.astype(np.float32),
                      "face_counts": np.full(len(faces), 3, np.int32),
                      "face_indices": faces.reshape(-1).astype(np.int32)}
    path = write_groom_stage(tmp_path / "loose.usda", values)
    for target, name in (("unreal", "groom_root_uv"), ("blender", "surface_uv_coordinate")):
        findings = check_groom(path, target)
        assert len(findings) == 1 and f"16 of 16 roots are off /Groom/Base at their {name}" \
            in findings[0], findings


def test_blender_would_drop_unknown_types_and_unattached_curves(tmp_path, grown):
    def drop(stage):
        curves = strands_of(stage)
        primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
        primvars.RemovePrimvar("surface_uv_coordinate")
        n = len(curves.GetCurveVertexCountsAttr().Get())
        primvars.CreatePrimvar("thickness_class", Sdf.ValueTypeNames.Int2Array,
                               UsdGeom.Tokens.uniform).Set(Vt.Vec2iArray([(0, 1)] * n))

    findings = check_groom(edited(grown, tmp_path / "loose.usda", drop), "blender")
    assert any("thickness_class is int2[]" in f for f in findings)
    assert any("no surface_uv_coordinate" in f for f in findings)


def test_a_bad_file_is_status_2_in_one_line(tmp_path, capsys):
    broken = tmp_path / "broken.usda"
    broken.write_text("#usda 1.0\ndef BasisCurves \"Hair\" {\n  int[] curveVertexCounts = [3\n")
    assert main(["check", str(broken), "--for", "unreal"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "broken.usda" in err[0]
    with pytest.raises(HairFormatError, match="check reads USD and Alembic files"):
        check_groom(tmp_path / "x.hair", "unreal")
    with pytest.raises(ValueError, match="--for must be one of unreal, blender, got 'maya'"):
        check_groom(broken, "maya")


def test_a_stage_that_says_no_units(tmp_path):
    groom = Groom.from_curves([[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0]], [2, 2])
    path = export(groom, tmp_path / "g.usda")

    def unstated(stage):
        stage.GetRootLayer().pseudoRoot.ClearInfo("metersPerUnit")

    findings = check_groom(edited(path, tmp_path / "none.usda", unstated), "unreal")
    assert findings == ["the stage does not state metersPerUnit: Unreal takes USD's 0.01 (a "
                        "centimetre), whatever unit the points are in"]
