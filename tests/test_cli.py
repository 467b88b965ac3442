"""The command line's happy paths: options from HairParams, presets, render, export, stats."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from hairvtk import HairParams
from hairvtk.cli import FIELDS, build_parser, main, option_message, option_name
from hairvtk.groom.presets import load_preset
from hairvtk.io import read_hair, read_png_metadata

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


COMMANDS = ["render", "show", "export", "stats", "compare", "convert", "check", "figures", "sweep",
            "serve", "simulate", "dataset"]
GROOM_COMMANDS = ["render", "show", "export", "stats", "compare", "serve"]


@pytest.mark.parametrize("command", COMMANDS)
def test_help_of_every_command(capsys, command):
    assert main([command, "--help"]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"usage: hairvtk {command}")
    if command in GROOM_COMMANDS:
        for field in FIELDS:
            assert option_name(field) in text
        assert "--preset" in text and "Strands in each cluster" in text
        assert "PRESET|PARAMS.json|FILE" in text  # every groom is named the same way
    if command in ("render", "show", "figures", "dataset"):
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


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_help_is_plain_text(capsys, command):
    """No reST from the docstrings the help is made of: no ``literals``, no :func:`roles`."""
    assert main([command, "--help"] if command else ["--help"]) == 0
    text = capsys.readouterr().out
    assert "``" not in text and "`" not in text, [line for line in text.splitlines() if "`" in line]
    assert not re.search(r":(func|class|mod|meth|attr|data|ref|doc):", text)
    if command in GROOM_COMMANDS:  # the docstrings' field names in the options' words
        assert "[0, --length-range]" in text and "length_range" not in text


def test_help_does_not_import_vtk():
    code = ("import sys; from hairvtk.cli import main\n"
            f"for command in {COMMANDS!r}: main([command, '--help'])\n"
            "print('VTK', any(m.startswith(('vtkmodules', 'pyvista', 'trame'))\n"
            "                 for m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("VTK False")


def test_the_command_line_is_a_package_of_one_module_per_command():
    import importlib

    from hairvtk.cli import COMMANDS as modules

    assert list(modules) == COMMANDS
    for name, module in modules.items():
        assert module is importlib.import_module(f"hairvtk.cli.{name}")
        assert callable(module.add_parser) and callable(module.run)
    assert build_parser().parse_args(["render", "-o", "x.png"]).color is None  # the groom's own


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


def test_the_groom_as_positional_or_preset(workdir):
    """PRESET|PARAMS.json|FILE names the groom as --preset does, with the same options."""
    assert main(["export", "fig16", *SMALL, "--seed", "3", "-o", "a.vtp"]) == 0
    assert main(["export", "--preset", "fig16", *SMALL, "--seed", "3", "-o", "b.vtp"]) == 0
    assert exported_params("a.vtp") == exported_params("b.vtp") == load_preset(
        "fig16", clusters=4, strands_per_cluster=5, parts=4, seed=3)
    Path("mine.json").write_text(json.dumps({"params": {"base": "sphere", "clusters": 3}}))
    assert main(["export", "mine.json", "--parts", "3", "-o", "c.vtp"]) == 0
    assert (exported_params("c.vtp").base, exported_params("c.vtp").parts) == ("sphere", 3)


def test_serve_takes_the_groom_as_every_command_does(workdir, monkeypatch, capsys):
    """``serve`` parses the groom options and builds what it serves (the server is not started)."""
    pytest.importorskip("trame")
    import hairvtk.view.web as web

    served = []
    monkeypatch.setattr(web, "serve", lambda params=None, groom=None, **kw: served.append(
        (params, groom, kw)) or 0)
    assert main(["serve", "--preset", "fig11", "--clusters", "5"]) == 0
    assert main(["serve", "fig11", "--clusters", "5", "--port", "9001", "--lod", "lines"]) == 0
    (first, none, _), (second, _, options) = served
    assert first == second == load_preset("fig11", clusters=5) and none is None
    assert {k: options[k] for k in ("host", "port", "lod")} == {
        "host": "127.0.0.1", "port": 9001, "lod": "lines"}
    assert options["camera"] is None and options["look"].shading == "hair"  # the view options
    assert main(["serve", "--preset", "none", "--modifier", "curl:radius=2", *SMALL]) == 0
    assert served[-1][0].modifiers[0]["type"] == "curl"
    assert main(["export", "--preset", "none", *SMALL, "-o", "g.hair"]) == 0
    assert main(["serve", "g.hair", "--thickness", "0.5"]) == 0  # a file: loaded, shown
    params, groom, _ = served[-1]
    assert params is None and groom.n_strands == 20 and float(groom.radius.max()) == 0.5
    # the same view options as grown hair
    assert main(["serve", "g.hair", "--color", "blonde", "--camera", "30", "10", "1.2"]) == 0
    _, groom, options = served[-1]
    assert groom.n_strands == 20 and options["camera"] == (30.0, 10.0, 1.2)
    capsys.readouterr()
    for argv, words in [(["serve", "fig11", "--preset", "fig12"], "--preset fig12"),
                        (["serve", "g.hair", "--clusters", "5"], "--clusters shapes grown hair"),
                        (["serve", "--clusters", "0"], "--clusters must be an integer >= 1, got 0"),
                        (["serve", "fig99"], "'fig99'")]:
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err, (argv, err)
    assert len(served) == 5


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
    """``--length-range 1e1`` and ``--seed 0`` parse; ``-inf`` reaches the validator."""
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
    # each option changes at least half as many pixels as the hair covers (3,258 here, the
    # picture without the base): wireframe 1.36 times that, lines 0.93, by cluster 1.19, and
    # no base 7.0 (the base's pixels turn white)
    hair = (images["no-base"] != 255).any(axis=-1).sum()
    assert hair > 1000, hair
    for name in variants:
        if name != "plain":
            changed = (images[name] != images["plain"]).any(axis=-1).sum()
            assert changed > 0.5 * hair, (name, changed, hair)


def test_real_render_command(tmp_path):
    result = subprocess.run([str(HAIRVTK), "render", *SMALL, *WINDOW, "-o", "h.png"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    from PIL import Image

    from hairvtk.view import render

    with Image.open(tmp_path / "h.png") as png:
        picture = np.asarray(png.convert("RGB"))
    # what render() draws of the same groom here, pixel for pixel: the hair where it should be
    want = render(load_preset("fig13", clusters=4, strands_per_cluster=5, parts=4),
                  window_size=(320, 240))
    np.testing.assert_array_equal(picture, want)
    hair = picture.astype(int).sum(axis=-1) < 450  # darker than the base (593) and the white
    assert hair.sum() > 1000, hair.sum()


def test_show_without_display_is_a_clear_error(workdir, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["show", *SMALL, "--screenshot", "s.png"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "DISPLAY" in err
    assert list(workdir.iterdir()) == []


def test_show_on_a_display_that_does_not_answer_is_a_clear_error(tmp_path):
    """VTK falls back to an off-screen EGL window when its X connection fails (a display
    nobody serves, or its first connection on a loaded machine): that window's event loop
    returns at once, and show exited 0 without a window. Now it asks again, then says so.
    (Its own process: VTK remembers a failed X connection for the rest of one.)"""
    env = {**os.environ, "DISPLAY": ":4077"}  # no X server there
    env.pop("WAYLAND_DISPLAY", None)
    result = subprocess.run([str(HAIRVTK), "show", *SMALL], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert "DISPLAY=':4077'" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_show_screenshot_with_a_display(workdir, capsys, display):
    assert main(["show", *SMALL, "--window-size", "640", "480", "--screenshot", "window.png"]) == 0
    from PIL import Image

    with Image.open("window.png") as image:
        assert image.size == (640, 480)
    params = HairParams.from_json(read_png_metadata("window.png")["hairvtk:params"])
    assert params.n_strands == 20


def test_sigterm_closes_the_interactive_window_at_once(display, tmp_path):
    """The window's event loop runs in VTK's C++: SIGTERM keeps its default there and closes
    the window at once (a Python handler would run only at the next event: a window taken
    as Ctrl-C is, as the writing commands are, stayed up)."""
    import signal
    import time

    process = subprocess.Popen([str(HAIRVTK), "show", "--preset", "none", *SMALL], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and process.poll() is None:  # until it is mapped
            found = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "^hairvtk$"],
                                   capture_output=True, text=True)
            if found.stdout.strip():
                break
            time.sleep(0.2)
        else:
            out, err = process.communicate(timeout=20) if process.poll() is not None else ("", "")
            raise AssertionError(f"no window appeared (status {process.poll()}): {out!r} {err!r}")
        time.sleep(1.0)  # its event loop started
        process.send_signal(signal.SIGTERM)
        try:
            process.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            raise AssertionError("the window did not close on SIGTERM") from None
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == -signal.SIGTERM


def test_a_file_takes_the_modifier_stack_and_the_view_options(workdir):
    """render FILE: the picture options of grown hair, and --modifier applied to its curves."""
    from hairvtk import load
    from hairvtk.io import read_png_metadata

    assert main(["export", "--preset", "none", *SMALL, "-o", "g.hair"]) == 0
    assert main(["render", "g.hair", "--window-size", "160", "120", "--lod", "auto",
                 "--color", "blonde", "--camera", "30", "10", "1.2", "-o", "plain.png"]) == 0
    assert main(["render", "g.hair", "--window-size", "160", "120", "--lod", "auto",
                 "--modifier", "cut:fraction=0.5", "-o", "cut.png"]) == 0
    described = json.loads(read_png_metadata("cut.png")["hairvtk:params"])
    assert [m["type"] for m in described["modifiers"]] == ["cut"]
    from hairvtk.cli import source as groom_source

    source = groom_source.source(build_parser().parse_args(
        ["render", "g.hair", "--modifier", "cut:fraction=0.5", "-o", "x.png"]))
    cut, whole = source.groom(lod="auto"), load("g.hair")
    assert cut.n_strands == whole.n_strands
    assert np.ptp(cut.spines[..., 1]) < 0.7 * np.ptp(whole.spines[..., 1])
