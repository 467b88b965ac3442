"""Blender, for real (the bpy wheel, in the Python ``HAIRVTK_BPY_PYTHON`` names): the
``.blend`` opens with the curves attached, snapping moves no root, the Alembic imports as
hair curves whose UVs on the base are the groom's root UVs."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.io import HairFormatError, export
from hairvtk.io.blender import BLENDER_HINT, blender_python, to_blender_frame
from hairvtk.io.pipeline import groom_attributes

PROBE = Path(__file__).with_name("blender_probe.py")


def _python():
    try:
        return blender_python()
    except HairFormatError as error:  # the full run must have it: scripts/bootstrap.sh test
        pytest.fail(f"no Blender for the Blender tests ({error}); run scripts/bootstrap.sh test")


def _probe(*args):
    out = Path(args[-1])
    done = subprocess.run([_python(), str(PROBE), *map(str, args)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    with np.load(out) as arrays:
        return {name: arrays[name] for name in arrays.files}


@pytest.fixture(scope="module")
def groom():
    # a sphere, whose roots lie between its tessellation's flat triangles (the base mesh gets a
    # vertex at each: hairvtk.groom.attach.mesh_through_roots), with children and their guides
    groom = grow(HairParams(base="sphere", clusters=8, strands_per_cluster=4, parts=4, seed=5,
                            modifiers=[{"type": "interpolate", "count": 60, "keep_guides": True}]))
    rows = np.repeat(groom.cluster_ids % 2, groom.strands.counts)  # two tones, by cluster
    groom.strands.point_data["color"] = np.where(rows[:, None] == 1, [0.9, 0.7, 0.4],
                                                 [0.3, 0.2, 0.1])
    return groom


@pytest.fixture(scope="module")
def blend(groom, tmp_path_factory):
    return export(groom, tmp_path_factory.mktemp("blend") / "groom.blend")


def _size(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


@pytest.mark.subprocess
def test_the_blend_opens_with_the_curves_attached(groom, blend, tmp_path):
    seen = _probe("blend", blend, tmp_path / "seen.npz")
    assert (str(seen["surface"]), str(seen["surface_uv_map"]), str(seen["parent"])) == (
        "Base", "UVMap", "Base")
    assert {"radius", "groom_id", "groom_group_id", "guide", "cluster_id",
            "surface_uv_coordinate", "rest_position"} <= set(seen["names"])
    values = groom_attributes(groom)  # what the USD and the Alembic hold too
    assert np.diff(seen["offsets"]).tolist() == values["counts"].tolist()
    np.testing.assert_allclose(seen["points"], to_blender_frame(
        values["points"], up_axis="Y", meters_per_unit=0.01), atol=1e-6)
    np.testing.assert_allclose(seen["radius"], np.broadcast_to(
        values["widths"].values / 2 * 0.01, (len(values["points"]),)), rtol=1e-6)
    assert seen["cluster_id"].tolist() == groom.cluster_ids.tolist()
    assert seen["groom_id"].tolist() == list(range(groom.n_strands))
    assert seen["guide"].tolist() == groom.strands.curve_data["guide"].tolist()
    np.testing.assert_allclose(seen["surface_uv_coordinate"], groom.root_uv, atol=1e-7)
    color = values["groom_color"].values
    np.testing.assert_allclose(seen["color"], np.column_stack([color, np.ones(len(color))]),
                               atol=1e-6)


@pytest.mark.subprocess
def test_snap_to_nearest_surface_moves_no_root(blend, tmp_path):
    seen = _probe("blend", blend, tmp_path / "seen.npz")
    assert str(seen["snap"]) == "{'FINISHED'}"
    roots = seen["offsets"][:-1]
    moved = np.linalg.norm(seen["snapped_points"][roots] - seen["points"][roots], axis=1)
    assert moved.max() <= 1e-5 * _size(seen["points"])
    np.testing.assert_allclose(seen["snapped_uv"], seen["surface_uv_coordinate"], atol=1e-5)


@pytest.mark.subprocess
def test_the_alembic_imports_as_hair_curves_with_the_groom_s_root_uv(groom, blend, tmp_path):
    """Blender's Alembic importer reads the curves' points and widths (not arbGeomParams:
    ``abc_reader_curves.cc``); attached to the base by Snap to Nearest Surface, their
    ``surface_uv_coordinate`` is the groom's root UV."""
    abc = export(groom, tmp_path / "groom.abc")
    seen = _probe("abc", abc, blend, tmp_path / "seen.npz")
    assert str(seen["imported_type"]) == "CURVES"
    guides = int(groom.strands.curve_data["guide"].sum())  # /groom/guides, beside the strands
    assert seen["imported"].tolist() == [guides, groom.n_strands]
    # the importer's scale (Alembic's centimetres as metres) is the object's
    np.testing.assert_allclose(seen["matrix"], np.diag([0.01, 0.01, 0.01, 1]), rtol=1e-6)
    values = groom_attributes(groom)
    assert np.diff(seen["offsets"]).tolist() == values["counts"].tolist()
    expected = to_blender_frame(values["points"], up_axis="Y", meters_per_unit=0.01)
    np.testing.assert_allclose(seen["points"], expected, atol=1e-6)
    np.testing.assert_allclose(seen["radius"], np.broadcast_to(  # in the object's units
        values["widths"].values / 2, (len(values["points"]),)), rtol=1e-5)
    roots = seen["offsets"][:-1]
    moved = np.linalg.norm(seen["snapped_points"][roots] - seen["points"][roots], axis=1)
    assert moved.max() <= 1e-5 * _size(expected)
    np.testing.assert_allclose(seen["snapped_uv"], groom.root_uv, atol=1e-5)


@pytest.mark.subprocess
def test_export_command_writes_the_blend(tmp_path):
    from hairvtk.cli import main

    out = tmp_path / "groom.blend"
    assert main(["export", "--clusters", "3", "--strands-per-cluster", "2", "--base", "plane",
                 "-o", str(out)]) == 0
    assert out.read_bytes()[:7] == b"BLENDER"
    assert [p.name for p in tmp_path.iterdir()] == ["groom.blend"]


def test_without_blender_a_blend_is_one_line_saying_what_to_install(tmp_path, monkeypatch,
                                                                   capsys):
    import importlib.util

    from hairvtk.cli import main

    monkeypatch.delenv("HAIRVTK_BPY_PYTHON", raising=False)
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "bpy" else real(name, *a))
    with pytest.raises(HairFormatError, match=r"pip install hairvtk\[blender\]"):
        export(grow(clusters=2, strands_per_cluster=2, parts=3), tmp_path / "g.blend")
    assert main(["export", "--clusters", "2", "--strands-per-cluster", "2", "-o",
                 str(tmp_path / "g.blend")]) == 2
    error = capsys.readouterr().err
    assert len(error.strip().splitlines()) == 1 and BLENDER_HINT in error
    monkeypatch.setenv("HAIRVTK_BPY_PYTHON", str(tmp_path / "no-python"))
    with pytest.raises(HairFormatError, match="HAIRVTK_BPY_PYTHON must name a Python"):
        blender_python()
    assert list(tmp_path.iterdir()) == []
