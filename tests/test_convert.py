"""Round trips between every hair format, both ways, and the command line on hair files."""

import json

import numpy as np
import pytest

from hairvtk import grow
from hairvtk.cli import main
from hairvtk.io import HairArrays, convert, load, read_curves, read_png_metadata, save_curves
from hairvtk.io.convert import curves_of_groom
from hairvtk.io.hair import read_hair_arrays
from hairvtk.io.salon import write_salon

FORMATS = [".hair", ".data", ".vtp", ".vtk", ".npz", ".usda", ".usdc", ".usd"]
RADIUS_FORMATS = [f for f in FORMATS if f != ".data"]  # .data holds points only


def needs(suffix):
    if suffix.startswith(".usd"):
        pytest.importorskip("pxr")


@pytest.fixture(scope="module")
def groom():
    return grow(clusters=3, strands_per_cluster=4, parts=5, taper=0.5, seed=7)


@pytest.mark.parametrize("suffix", FORMATS)
def test_groom_to_file_to_groom(tmp_path, groom, suffix):
    """The groom's strands written and loaded back: counts, float32 points, radius, clusters."""
    needs(suffix)
    path = save_curves(curves_of_groom(groom), tmp_path / f"g{suffix}")
    loaded = load(path, through_points=False)
    np.testing.assert_array_equal(loaded.strands.counts, groom.strands.counts)
    np.testing.assert_array_equal(loaded.strands.points, groom.strands.points.astype(np.float32))
    if suffix in RADIUS_FORMATS:
        np.testing.assert_allclose(loaded.radius, groom.radius, rtol=1e-6)
    if suffix in (".vtp", ".vtk", ".npz", ".usda", ".usdc", ".usd"):
        np.testing.assert_array_equal(loaded.cluster_ids, groom.cluster_ids)
    np.testing.assert_allclose(loaded.spines, groom.spines, rtol=1e-5, atol=1e-4)


@pytest.mark.parametrize("source", FORMATS)
@pytest.mark.parametrize("target", [".hair", ".vtp", ".usda", ".npz"])
def test_file_to_file(tmp_path, source, target):
    """A file through convert and back keeps what both formats hold."""
    needs(source)
    needs(target)
    rng = np.random.default_rng(1)
    counts = np.array([2, 7, 3, 25])
    hair = HairArrays(rng.normal(size=(counts.sum(), 3)).astype(np.float32), counts,
                      rng.random(counts.sum()) + 0.05, {}, {}, {})
    first = save_curves(hair, tmp_path / f"a{source}")
    second = convert(first, tmp_path / f"b{target}")
    back = read_curves(convert(second, tmp_path / f"c{source}"))
    np.testing.assert_array_equal(back.counts, counts)
    np.testing.assert_array_equal(back.points, hair.points)
    if source in RADIUS_FORMATS:
        np.testing.assert_allclose(back.radius, hair.radius, rtol=1e-6)


def test_the_child_reader_gives_what_the_reader_in_process_gives(tmp_path):
    """The readers that run in a child process (VTK's legacy reader, usd-core's) give the same
    arrays through the child as in this process, where the rest of the suite reads the files
    it writes (tests/conftest.py)."""
    from hairvtk.io.arrays import read_limit
    from hairvtk.io.sandbox import read_isolated

    rng = np.random.default_rng(3)
    counts = np.array([2, 7, 3])
    hair = HairArrays(rng.normal(size=(counts.sum(), 3)).astype(np.float32), counts,
                      rng.random(counts.sum()) + 0.05, {},
                      {"cluster_id": np.array([0, 1, 1], np.int32)}, {})
    pytest.importorskip("pxr")  # usd-core's readers are two of the three (a failure under CI)
    readers = {".vtk": ("hairvtk.io.vtk_lines", "_read_polylines_child", (), "VTK")}
    readers.update({suffix: ("hairvtk.io.usd", "_read_guarded", (4,), "usd-core")
                    for suffix in (".usda", ".usdc")})
    for suffix, (module, function, args, library) in readers.items():
        path = save_curves(hair, tmp_path / f"h{suffix}")
        child = read_isolated(module, function, path, read_limit(None), *args, library=library)
        read = getattr(__import__(module, fromlist=[function]), function)
        here = read(str(path), read_limit(None), *args)
        np.testing.assert_array_equal(child.points, here.points)
        np.testing.assert_array_equal(child.points, hair.points)
        np.testing.assert_array_equal(child.counts, here.counts)
        np.testing.assert_array_equal(child.radius, here.radius)
        for field in ("point_data", "curve_data"):
            one, other = getattr(child, field), getattr(here, field)
            assert sorted(one) == sorted(other), (suffix, field)
            for key in one:
                np.testing.assert_array_equal(one[key], other[key])
        assert child.metadata == here.metadata, suffix


def test_hair_attributes_survive_convert(tmp_path):
    rng = np.random.default_rng(2)
    n = 9
    from hairvtk.io.hair import write_hair

    path = write_hair(tmp_path / "a.hair", rng.normal(size=(n, 3)), counts=[4, 5],
                      thickness=rng.random(n) + 0.1, transparency=rng.random(n),
                      color=rng.random((n, 3)), info="colours")
    again, header = read_hair_arrays(convert(path, tmp_path / "b.hair"))
    first, _ = read_hair_arrays(path)
    for key in ("points", "thickness", "transparency", "color", "counts"):
        np.testing.assert_array_equal(again[key], first[key])
    assert header["info"] == "colours"


def test_export_hair_keeps_the_taper_and_a_terminated_info(tmp_path, groom):
    from hairvtk.io import export

    path = export(groom, tmp_path / "t.hair")
    arrays, header = read_hair_arrays(path)
    thickness = arrays["thickness"].reshape(groom.n_strands, -1)
    np.testing.assert_allclose(thickness, groom.spine_radius, rtol=1e-6)
    assert thickness[0, 0] > thickness[0, -1]
    assert path.read_bytes()[40:128].count(b"\0") >= 1


# ---------------------------------------------------------------- the command line


@pytest.fixture(scope="module")
def hair_file(tmp_path_factory, groom):
    return save_curves(curves_of_groom(groom), tmp_path_factory.mktemp("cli") / "g.hair")


def test_cli_render_a_file(tmp_path, hair_file, capsys):
    out = tmp_path / "g.png"
    assert main(["render", str(hair_file), "--lod", "auto", "--window-size", "320", "240",
                 "--base", "plane", "-o", str(out)]) == 0
    assert "12 strands" in capsys.readouterr().out
    from PIL import Image

    image = np.asarray(Image.open(out).convert("RGB"))
    assert image.shape == (240, 320, 3)
    assert (image.sum(axis=2) < 600).mean() > 0.01  # hair (or base) drawn, not a blank page
    assert "from_curves" in read_png_metadata(out)["hairvtk:params"]


def test_cli_export_and_convert(tmp_path, hair_file, capsys):
    usd = tmp_path / "g.usda"
    assert main(["export", str(hair_file), "-o", str(usd)]) == 0
    assert main(["convert", str(hair_file), str(tmp_path / "g.data")]) == 0
    assert read_curves(tmp_path / "g.data").counts.tolist() == [6] * 12
    out = capsys.readouterr().out
    assert "wrote" in out and "g.data" in out


def test_cli_stats_of_a_file_and_side_by_side(tmp_path, hair_file, capsys):
    assert main(["stats", str(hair_file), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["n_strands"] == 12
    assert main(["stats", str(hair_file), str(hair_file)]) == 0
    table = capsys.readouterr().out
    assert str(hair_file) in table and "n_strands" in table
    assert main(["stats", str(hair_file), "fig11", "--json"]) == 0
    both = json.loads(capsys.readouterr().out)
    assert both["fig11"]["n_strands"] == 5000


@pytest.mark.parametrize("argv, match", [
    (["render", "{bad}", "-o", "{out}"], "is not a valid .hair file"),
    (["render", "{txt}", "-o", "{out}"], "unknown suffix '.txt'"),
    (["render", "{missing}", "-o", "{out}"], "no such file"),
    (["stats", "{good}", "--clusters", "3"], "--clusters shapes grown hair"),
    (["convert", "{good}", "{tmp}/x.fbx"], "must end in one of"),
    (["render", "{good}", "--thickness", "-1", "-o", "{out}"], "--thickness must be a number > 0"),
])
def test_cli_errors_are_one_line(tmp_path, hair_file, capsys, argv, match):
    bad = tmp_path / "bad.hair"
    bad.write_bytes(b"HAIR" + bytes(20))
    txt = tmp_path / "notes.txt"
    txt.write_text("hello")
    values = {"bad": bad, "txt": txt, "missing": tmp_path / "missing.hair",
              "out": tmp_path / "o.png", "good": hair_file, "tmp": tmp_path}
    argv = [a.format(**values) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("hairvtk: error: ") and err.count("\n") == 1
    assert match in err or __import__("re").search(match, err)
    assert not (tmp_path / "o.png").exists()


def test_cli_memory_guard_on_a_file(tmp_path, hair_file, capsys):
    assert main(["stats", str(hair_file), "--max-memory", "1K"]) == 2
    assert "over the memory limit" in capsys.readouterr().err


def test_cli_stats_of_a_salon_file_counts_skipped_roots(tmp_path, capsys):
    path = write_salon(tmp_path / "s.data", np.random.default_rng(0).normal(size=(12, 3)),
                       [1, 5, 1, 5])
    groom = load(path)
    assert groom.metadata["skipped_roots"] == 2
    assert main(["stats", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_strands"] == 2
