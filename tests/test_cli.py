"""The command line's happy paths: options from HairParams, presets, render, export, stats."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from hairvtk import HairParams
from hairvtk.cli import FIELDS, build_parser, main, option_message, option_name
from hairvtk.io import read_hair, read_png_metadata
from hairvtk.groom.presets import load_preset

HAIRVTK = Path(sys.executable).with_name("hairvtk")
SMALL = ["--clusters", "4", "--strands-per-cluster", "5", "--parts", "4"]
WINDOW = ["--window-size", "320", "240"]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def exported_params(path) -> HairParams:
    return HairParams.from_json(pv.read(path).field_data["params"][0])


# ---------------------------------------------------------------- help and options


@pytest.mark.parametrize("command", ["render", "show", "export", "stats", "figures"])
def test_help_of_every_command(capsys, command):
    assert main([command, "--help"]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"usage: hairvtk {command}")
    if command != "figures":
        for field in FIELDS:
            assert option_name(field) in text
        assert "--preset" in text and "Strands in each cluster" in text
    if command in ("render", "show", "figures"):
        assert "--window-size W H" in text
    if command in ("render", "export"):
        assert "-o" in text and "--output" in text


def test_top_level_help_lists_commands(capsys):
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    for command in ("render", "show", "export", "stats", "figures"):
        assert command in text


def test_every_field_is_an_option():
    parser = build_parser()
    render = parser._subparsers._group_actions[0].choices["render"]
    options = {s for action in render._actions for s in action.option_strings}
    assert {option_name(f) for f in FIELDS} <= options
    assert {"-o", "--output", "--preset", "--window-size", "--lod", "--color-by", "--wireframe",
            "--no-base"} <= options


def test_help_does_not_import_vtk():
    code = ("import sys; from hairvtk.cli import main; main(['render', '--help']); "
            "print('VTK', any(m.startswith(('vtkmodules', 'pyvista')) for m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("VTK False")


def test_option_messages_name_options():
    assert option_message("parts must be an integer >= 1, got 0") == \
        "--parts must be an integer >= 1, got 0"
    assert option_message("minor_radius must be < base_size = 100.0, got 150.0") == \
        "--minor-radius must be < --base-size = 100.0, got 150.0"
    assert option_message("base mesh has no surface area: 'x.stl'") == \
        "--base mesh has no surface area: 'x.stl'"


def test_version(capsys):
    from hairvtk import __version__

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"hairvtk {__version__}"


# ---------------------------------------------------------------- presets and overrides


def test_default_is_figure_13_and_options_override(workdir, capsys):
    assert main(["export", *SMALL, "--seed", "7", "-o", "a.vtp"]) == 0
    params = exported_params("a.vtp")
    assert params == load_preset("fig13", clusters=4, strands_per_cluster=5, parts=4, seed=7)
    assert capsys.readouterr().out.startswith("wrote a.vtp (20 strands")


def test_preset_none_uses_hairparams_defaults(workdir):
    assert main(["export", "--preset", "none", *SMALL, "-o", "a.vtp"]) == 0
    assert exported_params("a.vtp") == HairParams(clusters=4, strands_per_cluster=5, parts=4)


def test_named_preset_with_overrides(workdir):
    assert main(["export", "--preset", "fig16", *SMALL, "--style", "messy", "--taper", "0.25",
                 "--rest-angle-range", "12.5", "-o", "a.vtp"]) == 0
    params = exported_params("a.vtp")
    assert (params.base, params.style, params.taper, params.rest_angle_range) == \
        ("torus", "messy", 0.25, 12.5)
    assert params.minor_radius == load_preset("fig16").minor_radius


def test_preset_file(workdir):
    Path("mine.json").write_text(json.dumps({"description": "mine", "params": {
        "base": "sphere", "style": "combed", "clusters": 3, "strands_per_cluster": 2,
        "parts": 3, "seed": 5}}))
    assert main(["export", "--preset", "mine.json", "--seed", "6", "-o", "a.vtp"]) == 0
    params = exported_params("a.vtp")
    assert (params.base, params.style, params.n_strands, params.seed) == ("sphere", "combed", 6, 6)


def test_none_unsets_and_memory_units(workdir):
    assert main(["export", "--preset", "fig13", *SMALL, "--base-size", "none", "--max-memory", "2G",
                 "--thickness=2", "-o", "a.vtp"]) == 0
    params = exported_params("a.vtp")
    assert params.base_size is None and params.max_memory == 2 * 2**30 and params.thickness == 2.0


def test_negative_looking_values_are_values(workdir):
    """``--length-range 1e1`` and ``--seed 0`` parse; ``-inf`` reaches the validator (see errors)."""
    assert main(["export", "--preset", "none", *SMALL, "--length-range", "1e1", "--seed", "0",
                 "-o", "a.vtp"]) == 0
    assert exported_params("a.vtp").length_range == 10.0


def test_density_map_and_mesh_base(workdir):
    from PIL import Image

    image = np.zeros((8, 8), dtype=np.uint8)
    image[:, 4:] = 255  # keep strands on one half only
    Image.fromarray(image).save("half.png")
    pv.Sphere(radius=50).save("ball.stl")
    assert main(["export", "--preset", "none", *SMALL, "--density-map", "half.png", "-o",
                 "a.vtp"]) == 0
    mesh = pv.read("a.vtp")
    n_strands = len(np.unique(mesh.point_data["strand_id"]))
    assert 0 < n_strands < 20
    root_rings = mesh.points[mesh.point_data["s"] == 0].reshape(n_strands, 20, 3)
    roots = root_rings[:, :-1].mean(axis=1)  # ring centre at s = 0 (last sample repeats the first)
    np.testing.assert_allclose(roots[:, 1], 0.0, atol=1e-3)
    assert np.all(roots[:, 0] > -400 / 8)  # white columns 4..7 are x >= 0 (nearest pixel)
    assert main(["export", "--preset", "none", *SMALL, "--base", "ball.stl", "-o", "b.vtp"]) == 0
    assert exported_params("b.vtp").base == "ball.stl"


# ---------------------------------------------------------------- export


@pytest.mark.parametrize("suffix", [".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf", ".hair"])
def test_export_every_format(workdir, suffix):
    assert main(["export", "--preset", "none", *SMALL, "--base", "sphere", "-o",
                 f"hair{suffix}"]) == 0
    path = Path(f"hair{suffix}")
    mesh = read_hair(path) if suffix == ".hair" else pv.read(path)
    if isinstance(mesh, pv.MultiBlock):
        mesh = mesh.combine()
    expected = {".hair": 20 * 20, ".stl": None}.get(suffix, 20 * 20 * 20)
    if expected is not None:
        assert mesh.n_points == expected
    assert mesh.n_cells > 0
    assert sorted(p.name for p in workdir.iterdir()) == [path.name]


def test_export_vtp_keeps_arrays_and_params(workdir):
    assert main(["export", "--preset", "fig12", *SMALL, "-o", "hair.vtp"]) == 0
    mesh = pv.read("hair.vtp")
    for name in ("strand_id", "cluster_id", "s", "Normals", "TCoords"):
        assert name in mesh.point_data
    assert mesh.point_data["s"].min() == 0.0 and mesh.point_data["s"].max() == 1.0
    assert np.array_equal(np.unique(mesh.point_data["cluster_id"]), np.arange(4))
    assert exported_params("hair.vtp").style == "combed"


def test_export_centerlines(workdir):
    assert main(["export", *SMALL, "--centerlines", "-o", "lines.vtp"]) == 0
    mesh = pv.read("lines.vtp")
    assert mesh.n_lines == 20 and mesh.n_points == 20 * 20


# ---------------------------------------------------------------- stats


def test_stats_json(workdir, capsys):
    from hairvtk.stats import DESCRIPTIONS

    assert main(["stats", "--preset", "fig14", *SMALL, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(DESCRIPTIONS) <= set(summary)
    assert (summary["n_strands"], summary["base"], summary["style"], summary["parts"]) == \
        (20, "sphere", "combed", 4)
    assert summary["cluster_coherence_mean"] == pytest.approx(1.0)


def test_stats_table(workdir, capsys):
    assert main(["stats", *SMALL]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0].split() == ["statistic", "value"]
    assert any(line.split() == ["n_strands", "20"] for line in text.splitlines())


# ---------------------------------------------------------------- render and show


def test_render_png_of_the_window_size(workdir, capsys):
    assert main(["render", *SMALL, *WINDOW, "-o", "hair.png"]) == 0
    from PIL import Image

    with Image.open("hair.png") as image:
        assert image.size == (320, 240)
        pixels = np.asarray(image.convert("RGB"))
    assert pixels.std() > 5  # a picture, not a blank
    params = HairParams.from_json(read_png_metadata("hair.png")["hairvtk:params"])
    assert params == load_preset("fig13", clusters=4, strands_per_cluster=5, parts=4)
    assert capsys.readouterr().out.startswith("wrote hair.png (320x240, 20 strands")
    assert sorted(p.name for p in workdir.iterdir()) == ["hair.png"]


def test_render_options_change_the_picture(workdir):
    from PIL import Image

    variants = {"plain": [], "wireframe": ["--wireframe"], "no-base": ["--no-base"],
                "lines": ["--lod", "lines"], "by-cluster": ["--color-by", "cluster_id"]}
    images = {}
    for name, extra in variants.items():
        assert main(["render", "--preset", "fig11", *SMALL, *WINDOW, *extra, "-o",
                     f"{name}.png"]) == 0
        with Image.open(f"{name}.png") as image:
            images[name] = np.asarray(image.convert("RGB")).astype(int)
    for name in variants:
        if name != "plain":
            changed = (images[name] != images["plain"]).any(axis=-1).sum()
            assert changed > 100, (name, changed)  # pixels that differ


def test_real_render_command(tmp_path):
    result = subprocess.run([str(HAIRVTK), "render", *SMALL, *WINDOW, "-o", "h.png"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert (tmp_path / "h.png").stat().st_size > 1000


def test_show_without_display_is_a_clear_error(workdir, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["show", *SMALL, "--screenshot", "s.png"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "DISPLAY" in err
    assert list(workdir.iterdir()) == []


@pytest.mark.window
def test_show_screenshot_with_a_display(workdir, capsys):
    import os

    if not os.environ.get("DISPLAY"):
        pytest.skip("NO DISPLAY: Xvfb (pytest-xvfb) is needed for the interactive window")
    assert main(["show", *SMALL, "--window-size", "640", "480", "--screenshot", "window.png"]) == 0
    from PIL import Image

    with Image.open("window.png") as image:
        assert image.size == (640, 480)
    params = HairParams.from_json(read_png_metadata("window.png")["hairvtk:params"])
    assert params.n_strands == 20
