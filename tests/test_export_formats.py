"""Mesh exports read back: glTF normals and materials, PLY point arrays, OBJ precision, the base."""

import json

import numpy as np
import pytest
import pyvista as pv

from hairvtk import HairParams, grow
from hairvtk.cli import main
from hairvtk.io import export
from hairvtk.io.meshes import GLTF_MATERIALS, obj_decimals


@pytest.fixture(scope="module")
def groom():
    return grow(HairParams(base="sphere", clusters=3, strands_per_cluster=4, parts=4,
                           base_size=50.0, seed=3))


def read_ply(path):
    """Vertex properties and faces of a binary little-endian PLY, parsed here (not by VTK)."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[1] == "format binary_little_endian 1.0"
    fields, n_vertex, n_face = [], 0, 0
    for line in header:
        words = line.split()
        if words[:2] == ["element", "vertex"]:
            n_vertex = int(words[2])
        elif words[:2] == ["element", "face"]:
            n_face = int(words[2])
        elif words[0] == "property" and words[1] != "list":
            fields.append((words[2], "<f4" if words[1] == "float" else "<i4"))
    vertex = np.frombuffer(data, dtype=fields, count=n_vertex, offset=end)
    rest = np.frombuffer(data, dtype=np.uint8, offset=end + vertex.nbytes)
    sizes, position = [], 0
    for _ in range(n_face):  # walk the face lists (sizes differ between hair and base)
        size = int(rest[position])
        sizes.append(size)
        position += 1 + 4 * size
    assert position == rest.size
    return vertex, np.array(sizes)


def test_gltf_keeps_normals_and_a_hair_coloured_material(tmp_path, groom):
    path = export(groom, tmp_path / "hair.gltf")
    data = json.loads(path.read_text())
    (primitive,) = data["meshes"][0]["primitives"]
    assert {"POSITION", "NORMAL"} <= set(primitive["attributes"])
    normal = data["accessors"][primitive["attributes"]["NORMAL"]]
    assert normal["type"] == "VEC3" and normal["count"] == groom.points.size // 3
    material = data["materials"][primitive["material"]]
    r, g, b, a = material["pbrMetallicRoughness"]["baseColorFactor"]
    assert r > g > b and a == 1.0 and r < 0.5  # a brown, in glTF's linear space
    hex_color = GLTF_MATERIALS["hair"]["color"]
    srgb = int(hex_color[1:3], 16) / 255
    assert r == pytest.approx(((srgb + 0.055) / 1.055) ** 2.4, abs=1e-5)
    mesh = pv.read(path).combine()
    assert mesh.n_points == groom.points.size // 3
    normals = np.asarray(mesh.point_data["NORMAL"])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)


def test_gltf_with_base_has_a_second_mesh_and_material(tmp_path, groom):
    data = json.loads(export(groom, tmp_path / "hair.gltf", with_base=True).read_text())
    assert [m["name"] for m in data["meshes"]] == ["hair", "base"]
    materials = [data["materials"][m["primitives"][0]["material"]] for m in data["meshes"]]
    assert [m["name"] for m in materials] == ["hair", "base"]
    hair, base = (m["pbrMetallicRoughness"]["baseColorFactor"] for m in materials)
    assert sum(base[:3]) > 2 * sum(hair[:3])  # the base is the light tone


def test_ply_keeps_normals_and_point_arrays(tmp_path, groom):
    path = export(groom, tmp_path / "hair.ply")
    vertex, sizes = read_ply(path)
    surface = groom.surface
    n, m_u, m_v, _ = groom.points.shape
    assert len(vertex) == surface.n_points and set(sizes) == {4}
    assert len(sizes) == n * (m_u - 1) * (m_v - 1)  # the sampling grid's quads
    for name in ("strand_id", "cluster_id", "s"):
        np.testing.assert_array_equal(vertex[name], surface.point_data[name])
    normals = np.column_stack([vertex["nx"], vertex["ny"], vertex["nz"]])
    np.testing.assert_array_equal(normals, surface.point_data["Normals"])
    mesh = pv.read(path)  # VTK's reader agrees on the geometry and normals
    np.testing.assert_array_equal(mesh.points, surface.points)
    np.testing.assert_array_equal(mesh.point_data["Normals"], surface.point_data["Normals"])
    assert mesh.triangulate().n_cells == 2 * len(sizes)


def test_ply_with_base_marks_base_points(tmp_path, groom):
    vertex, sizes = read_ply(export(groom, tmp_path / "hair.ply", with_base=True))
    hair = groom.surface.n_points
    assert len(vertex) == hair + groom.base.n_points
    assert (vertex["strand_id"][hair:] == -1).all() and (vertex["s"][hair:] == -1).all()
    assert (vertex["strand_id"][:hair] >= 0).all()
    assert len(sizes) == groom.n_strands * 19 * 19 + groom.base.n_cells


def test_obj_has_no_needless_precision_and_reads_back(tmp_path, groom):
    path = export(groom, tmp_path / "hair.obj")
    lines = path.read_text().splitlines()
    v = [line for line in lines if line.startswith("v ")]
    assert len(v) == groom.surface.n_points
    decimals = obj_decimals(float(groom.radius.min()))
    assert decimals == 3  # a thousandth of the strands' radius 1
    assert all(len(word.split(".")[1]) == decimals for word in v[0].split()[1:])
    mesh = pv.read(path)
    np.testing.assert_allclose(mesh.points, groom.surface.points, atol=0.5 * 10**-decimals + 1e-4)
    np.testing.assert_allclose(mesh.point_data["Normals"], groom.surface.point_data["Normals"],
                               atol=1e-4)
    # far smaller than VTK's own writer (17 digits a number, triangles)
    from hairvtk.io.meshes import write_mesh

    vtk_obj = write_mesh(groom.surface, tmp_path / "vtk.obj")
    assert path.stat().st_size < 0.6 * vtk_obj.stat().st_size


@pytest.mark.parametrize("decimals", [0, 3, 4, 9])
def test_obj_numbers_are_printf_numbers(decimals):
    from hairvtk.io._text import format_rows

    rng = np.random.default_rng(decimals)
    scale = rng.choice([1e-5, 1.0, 250.0, 1e6], size=(5000, 1))
    values = (rng.normal(size=(5000, 3)) * scale).astype(np.float32)
    values[:4] = [[0.0, -0.0, 1e-12], [0.5, -0.5, 1.5], [999.9996, -999.9996, 9.99995],
                  [-1e6, 1e6, -7.0]]
    text = format_rows("v ", [(values[:, i], decimals) for i in range(3)], [" ", " "]).decode()
    printf = "".join(f"v %.{decimals}f %.{decimals}f %.{decimals}f\n" % tuple(row)
                     for row in values.tolist())
    # the same numbers, printed alike; only zero's sign differs ("-0.000" is written "0.000")
    assert text.split() == [t[1:] if t.startswith("-") and float(t) == 0 else t
                            for t in printf.split()]
    assert text.count("\n") == len(values) and text.endswith("\n")
    # what int64 cannot hold, or not a number, is printed by printf
    odd = np.array([[np.nan, np.inf, 1e30]])
    assert format_rows("v ", [(odd[:, i], decimals) for i in range(3)], [" ", " "]).decode() == \
        f"v %.{decimals}f %.{decimals}f %.{decimals}f\n" % tuple(odd[0])
    faces = rng.integers(1, 3_000_000, size=(1000, 4))
    faces[0] = [1, 9, 10, 2_999_999]
    columns = [faces[:, k] for k in range(4)]  # each given thrice, as the OBJ writer does
    text = format_rows("f ", [(column, None) for column in columns for _ in range(3)],
                       ["/", "/", " "] * 3 + ["/", "/"]).decode()
    assert text == "".join("f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d\n" % tuple(np.repeat(row, 3))
                           for row in faces.tolist())


def test_obj_decimals_follow_the_radius():
    assert [obj_decimals(r) for r in (1.0, 1.5, 0.05, 10.0, 1e-6)] == [3, 3, 5, 2, 9]


@pytest.mark.parametrize("suffix", [".vtp", ".vtk", ".stl", ".obj"])
def test_with_base_adds_the_base(tmp_path, groom, suffix):
    alone = pv.read(export(groom, tmp_path / f"hair{suffix}"))
    both = pv.read(export(groom, tmp_path / f"both{suffix}", with_base=True))
    if suffix == ".stl":  # the reader merges coincident points
        assert both.n_cells == alone.n_cells + groom.base.triangulate().n_cells
    else:
        assert both.n_points == alone.n_points + groom.base.n_points
    if suffix in (".vtp", ".vtk"):
        ids = np.asarray(both.point_data["strand_id"])
        assert (ids[alone.n_points:] == -1).all()
        assert "Normals" in both.point_data and "TCoords" in both.point_data


def test_with_base_needs_a_base(tmp_path):
    from hairvtk import Groom

    bare = Groom.from_curves([[0, 0, 0], [0, 1, 0], [0, 2, 0]], [3], radius=0.1)
    with pytest.raises(ValueError, match="with_base: this groom has no base"):
        export(bare, tmp_path / "x.ply", with_base=True)
    assert list(tmp_path.iterdir()) == []


def test_cli_export_with_base(tmp_path, capsys):
    out = tmp_path / "hair.ply"
    status = main(["export", "--preset", "none", "--base", "sphere", "--clusters", "2",
                   "--strands-per-cluster", "2", "--parts", "3", "--with-base", "-o", str(out)])
    assert status == 0
    vertex, _ = read_ply(out)
    assert (vertex["strand_id"] == -1).sum() > 0


def test_groom_save_and_plot_as_pyvista_datasets(tmp_path, groom):
    path = groom.save(tmp_path / "g.vtp")
    mesh = pv.read(path)
    assert mesh.n_points == groom.surface.n_points and "strand_id" in mesh.point_data
    image = groom.plot(off_screen=True, window_size=(160, 120), return_img=True, lod="lines")
    assert image.shape[:2] == (120, 160)
    assert (np.asarray(image)[..., :3] < 200).any()  # the hair is there


def test_groom_repr_and_html_show_counts_parameters_and_bounds(groom):
    text = repr(groom)
    assert text.splitlines()[0].startswith("Groom(12 strands, base='sphere'")
    assert "12 in 3 clusters" in text and "bounds" in text and "seed=3" in text
    page = groom._repr_html_()
    assert page.startswith("<table>") and "<th style='text-align:left'>clusters</th>" in page
    assert "strands_per_cluster" in page and "bounds" in page
    low = groom.points.reshape(-1, 3).min(axis=0)
    assert f"{low[0]:.3g}"[:3] in text  # the x bound, to a few digits
