"""Alembic: the layout Unreal's groom importer reads, out and back in, and damaged files."""

import subprocess
import sys

import numpy as np
import pytest

from hairvtk import HairParams, grow, load
from hairvtk.io import HairFormatError, convert, export, read_curves
from hairvtk.io.alembic import GROOM_VERSION, to_alembic_frame, write_abc
from hairvtk.io.alembic_read import read_abc_curves
from hairvtk.io.pipeline import GROOM_VERSION as PIPELINE_VERSION
from hairvtk.io.pipeline import groom_attributes, strand_points

Abc = pytest.importorskip("alembic3d.Abc")
from alembic3d import AbcGeom  # noqa: E402

WRAP = Abc.WrapExistingFlag.kWrapExisting


def _curves(path):
    archive = Abc.IArchive(str(path))
    groom = archive.getTop().getChild(0)
    return archive, groom, AbcGeom.ICurves(groom.getChild(0), WRAP)


@pytest.fixture(scope="module")
def groom():
    return grow(clusters=3, strands_per_cluster=4, parts=5, taper=0.5, seed=2)


def test_the_archive_is_unreal_s_groom_layout(tmp_path, groom):
    path = export(groom, tmp_path / "groom.abc")
    assert path.read_bytes()[:5] == b"Ogawa"
    archive, xform, curves = _curves(path)
    assert archive.getTop().getNumChildren() == 1 and xform.getName() == "groom"
    assert AbcGeom.IXform.matches(xform.getMetaData()) and xform.getNumChildren() == 1
    user = AbcGeom.IXform(xform, WRAP).getSchema().getUserProperties()
    for name, value in zip(("groom_version_major", "groom_version_minor"), GROOM_VERSION):
        header = user.getPropertyHeader(name)
        assert header.isScalar() and str(header.getDataType().getPod()).endswith("kInt16POD")
        assert Abc.IInt16Property(user, name).getValue() == value
    assert Abc.IStringProperty(user, "groom_tool").getValue().startswith("hairvtk ")
    schema = curves.getSchema()
    sample = schema.getValue()
    values = groom_attributes(groom)  # what the USD stage holds too
    points, counts = values["points"], values["counts"]
    assert GROOM_VERSION == PIPELINE_VERSION == (1, 5)
    assert np.asarray(sample.getCurvesNumVertices()).tolist() == counts.tolist()
    assert str(sample.getType()).endswith("kLinear")
    # Y up and centimetres, as the groom is: the points as they are
    np.testing.assert_allclose(np.asarray(sample.getPositions()), points, rtol=1e-6, atol=1e-4)
    widths = schema.getWidthsParam()
    assert str(widths.getScope()).endswith("kVertexScope")
    np.testing.assert_allclose(np.asarray(widths.getExpandedValue().getVals()),
                               values["widths"].values, rtol=1e-6)
    arb = schema.getArbGeomParams()
    kinds = {arb.getPropertyHeader(i).getName(): arb.getPropertyHeader(i)
             for i in range(arb.getNumProperties())}
    assert set(kinds) == {"groom_id", "groom_group_id", "groom_guide", "groom_root_uv", "guide",
                          "cluster_id"}
    for name, pod, extent in (("groom_id", "kInt32POD", 1), ("groom_group_id", "kInt32POD", 1),
                              ("groom_guide", "kInt32POD", 1), ("groom_root_uv", "kFloat32POD", 2)):
        assert str(kinds[name].getDataType().getPod()).endswith(pod)
        assert kinds[name].getDataType().getExtent() == extent
    uv = AbcGeom.IV2fGeomParam(arb, "groom_root_uv")
    assert str(uv.getScope()).endswith("kUniformScope")
    np.testing.assert_allclose(np.asarray(uv.getExpandedValue().getVals()), groom.root_uv,
                               atol=1e-7)
    ids = np.asarray(AbcGeom.IInt32GeomParam(arb, "groom_group_id").getExpandedValue().getVals())
    assert ids.tolist() == groom.cluster_ids.tolist()


def test_load_reads_points_widths_ids_and_root_uv(tmp_path, groom):
    path = export(groom, tmp_path / "groom.abc")
    back = load(path)
    points, counts, radius = strand_points(groom)
    assert back.strands.counts.tolist() == counts.tolist()
    np.testing.assert_allclose(back.strands.points, points, atol=1e-4)
    np.testing.assert_allclose(back.radius, radius, rtol=1e-6)
    assert back.cluster_ids.tolist() == groom.cluster_ids.tolist()
    np.testing.assert_allclose(back.strands.curve_data["root_uv"], groom.root_uv, atol=1e-7)
    assert back.strands.curve_data["guide"].tolist() == [0] * groom.n_strands
    assert back.metadata["format"] == "Alembic"
    assert (back.metadata["up_axis"], back.metadata["meters_per_unit"]) == ("Y", 0.01)
    assert back.metadata["groom_version_minor"] == 5


def test_a_z_up_groom_is_written_y_up_and_a_metre_groom_in_centimetres():
    points = np.array([[1.0, 2.0, 3.0]])
    assert to_alembic_frame(points, up_axis="Z", meters_per_unit=0.01).tolist() == [[1, 3, -2]]
    assert to_alembic_frame(points, up_axis="Y", meters_per_unit=1.0).tolist() == [[100, 200, 300]]


def test_guides_children_and_colour_go_in_as_unreal_reads_them(tmp_path):
    groom = grow(HairParams(clusters=3, strands_per_cluster=3, parts=4, seed=1, modifiers=[
        {"type": "interpolate", "count": 30, "keep_guides": True}]))
    groom.strands.point_data["color"] = np.tile([0.5, 0.25, 0.125], (groom.strands.n_points, 1))
    values = groom_attributes(groom)
    path = export(groom, tmp_path / "kids.abc")
    archive = Abc.IArchive(str(path))
    xform = archive.getTop().getChild("groom")
    assert [xform.getChild(i).getName() for i in range(xform.getNumChildren())] == [
        "hair", "guides"]
    arb = AbcGeom.ICurves(xform.getChild("hair"), WRAP).getSchema().getArbGeomParams()
    guide = AbcGeom.IInt32GeomParam(arb, "groom_guide")  # every strand is drawn
    assert np.asarray(guide.getExpandedValue().getVals()).tolist() == [0] * groom.n_strands
    closest = AbcGeom.IV3iGeomParam(arb, "groom_closest_guides")
    np.testing.assert_array_equal(np.asarray(closest.getExpandedValue().getVals()),
                                  values["groom_closest_guides"].values)
    weights = AbcGeom.IV3fGeomParam(arb, "groom_guide_weights")
    np.testing.assert_allclose(np.asarray(weights.getExpandedValue().getVals()),
                               values["groom_guide_weights"].values)
    color = arb.getPropertyHeader("groom_color")
    assert color.getMetaData().get("interpretation") == "rgb"
    guides = AbcGeom.ICurves(xform.getChild("guides"), WRAP).getSchema()
    arb = guides.getArbGeomParams()  # the guides again, simulated: groom_guide 1, their own ids
    n_guides = int(groom.strands.curve_data["guide"].sum())
    assert np.asarray(AbcGeom.IInt32GeomParam(arb, "groom_guide").getExpandedValue()
                      .getVals()).tolist() == [1] * n_guides
    assert np.asarray(AbcGeom.IInt32GeomParam(arb, "groom_id").getExpandedValue()
                      .getVals()).tolist() == np.flatnonzero(
                          groom.strands.curve_data["guide"]).tolist()
    back = read_curves(path)  # the strands, not the guides again
    assert back.n_strands == groom.n_strands
    assert back.curve_data["guide"].tolist() == groom.strands.curve_data["guide"].tolist()
    children = groom.strands.curve_data["guide"] == 0  # (a guide follows none: -1)
    np.testing.assert_array_equal(back.curve_data["closest_guides"][children] >= 0,
                                  values["groom_guide_weights"].values[children] > 0)
    np.testing.assert_allclose(back.point_data["color"][0], [0.5, 0.25, 0.125])


def test_simulate_writes_the_animation_as_time_samples(tmp_path):
    from hairvtk.groom.dynamics import simulate

    animation = simulate(grow(clusters=2, strands_per_cluster=2, parts=4, seed=3), seconds=0.25,
                         fps=12, progress=False)
    path = animation.save(tmp_path / "anim.abc")
    _, _, curves = _curves(path)
    schema = curves.getSchema()
    assert schema.getNumSamples() == animation.n_frames
    sampling = schema.getTimeSampling()
    assert sampling.getSampleTime(1) == pytest.approx(1 / 12)
    for i in (0, animation.n_frames - 1):
        frame = np.asarray(schema.getValue(Abc.ISampleSelector(sampling.getSampleTime(i)))
                           .getPositions())
        np.testing.assert_allclose(frame, strand_points(animation.frame(i))[0], atol=1e-4)


def test_the_simulate_command_writes_an_abc(tmp_path, capsys):
    from hairvtk.cli import main

    out = tmp_path / "anim.abc"
    assert main(["simulate", "--clusters", "2", "--strands-per-cluster", "2", "--parts", "3",
                 "--seconds", "0.1", "--fps", "20", "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    schema = _curves(out)[2].getSchema()
    assert schema.getNumSamples() == 3 and schema.getTimeSampling().getSampleTime(1) == 0.05


@pytest.mark.parametrize("middle", [".usdc", ".vtp"])
def test_convert_takes_abc_both_ways(tmp_path, groom, middle):
    start = export(groom, tmp_path / "groom.abc")
    there = convert(start, tmp_path / f"there{middle}")
    back = convert(there, tmp_path / "back.abc")
    a, b = read_curves(start), read_curves(back)
    assert a.counts.tolist() == b.counts.tolist()
    np.testing.assert_allclose(a.points, b.points, atol=1e-4)
    np.testing.assert_allclose(a.radius, b.radius, rtol=1e-6)
    assert b.curve_data["cluster_id"].tolist() == groom.cluster_ids.tolist()
    np.testing.assert_allclose(b.curve_data["root_uv"], groom.root_uv, atol=1e-7)


def test_an_empty_groom_and_a_file_with_no_curves(tmp_path):
    path = write_abc(tmp_path / "none.abc", np.zeros((0, 3)), [], radius=1.0)
    assert read_curves(path).n_strands == 0
    archive = Abc.OArchive(str(tmp_path / "mesh.abc"))
    AbcGeom.OXform(archive.getTop(), "nothing")
    del archive
    with pytest.raises(HairFormatError, match=r"mesh.abc' is not a valid hair Alembic file: "
                                              r"it has no Curves object"):
        read_curves(tmp_path / "mesh.abc")


def _damaged(tmp_path, groom):
    good = export(groom, tmp_path / "good.abc").read_bytes()
    rng = np.random.default_rng(7)
    cases = {"empty": b"", "text": b"not an archive at all\n", "half": good[:len(good) // 2],
             "header": good[:16]}
    for i in range(6):
        flipped = bytearray(good)
        for at in rng.integers(16, len(good), 8):
            flipped[at] ^= 0xFF
        cases[f"flipped{i}"] = bytes(flipped)
    return cases


@pytest.mark.subprocess
def test_damaged_archives_are_one_line_in_the_child_and_never_crash(tmp_path, groom):
    for name, data in _damaged(tmp_path, groom).items():
        path = tmp_path / f"{name}.abc"
        path.write_bytes(data)
        try:
            read_abc_curves(path)
        except HairFormatError as error:
            text = str(error)
            assert "\n" not in text and str(path) in text, (name, text)
        # a flipped byte in array data can leave a readable archive: then it reads as hair


@pytest.mark.subprocess
def test_the_command_line_exits_2_in_one_line_and_writes_nothing(tmp_path, groom):
    for name, data in list(_damaged(tmp_path, groom).items())[:4]:
        path = tmp_path / f"{name}.abc"
        path.write_bytes(data)
        out = tmp_path / f"{name}.vtp"
        done = subprocess.run([sys.executable, "-m", "hairvtk", "convert", str(path), str(out)],
                              capture_output=True, text=True)
        assert done.returncode == 2, (name, done.stderr)
        assert len(done.stderr.strip().splitlines()) == 1 and "Alembic" in done.stderr
        assert not out.exists()
        assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_without_the_extra_abc_is_one_line_saying_what_to_install(tmp_path, groom, monkeypatch,
                                                                  capsys):
    from hairvtk.cli import main

    monkeypatch.setitem(sys.modules, "alembic3d", None)
    with pytest.raises(HairFormatError, match=r"pip install hairvtk\[alembic\]"):
        export(groom, tmp_path / "g.abc")
    assert main(["export", "--clusters", "2", "--strands-per-cluster", "2", "-o",
                 str(tmp_path / "g.abc")]) == 2
    error = capsys.readouterr().err
    assert len(error.strip().splitlines()) == 1 and "pip install hairvtk[alembic]" in error
    assert not (tmp_path / "g.abc").exists()


def test_the_memory_guard_refuses_an_archive_over_the_limit(tmp_path, groom):
    from hairvtk.groom.errors import MemoryLimitError

    path = export(groom, tmp_path / "groom.abc")
    with pytest.raises(MemoryLimitError, match="groom.abc"):
        read_curves(path, max_memory=1000)
    assert read_curves(path, max_memory=1e9).n_strands == groom.n_strands
