"""The paper's figures: files, manifest, skipping what is up to date, resuming after a stop."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import hairvtk.view.paper as figures
from hairvtk import HairParams
from hairvtk.cli import main
from hairvtk.io import read_png_metadata
from hairvtk.view.paper import FIGURES, MANIFEST, inputs_hash, make_figures, read_manifest

SIZE = (320, 240)
CHEAP = ["fig01", "fig05", "fig06"]  # no hair: quick


def load(path):
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def test_names():
    assert FIGURES == tuple(f"fig{n:02d}" for n in (*range(1, 9), *range(11, 18)))


def test_cheap_figures_and_manifest(tmp_path):
    manifest = make_figures(tmp_path, only=CHEAP, window_size=SIZE, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([*(f"{n}.png" for n in CHEAP),
                                                                 MANIFEST])
    assert read_manifest(tmp_path) == json.loads(json.dumps(manifest))
    for name in CHEAP:
        entry = manifest["figures"][name]
        assert entry["status"] == "written" and entry["file"] == f"{name}.png"
        assert entry["caption"].startswith(f"Figure {int(name[3:])}:")
        assert entry["seconds"] > 0 and len(entry["inputs_hash"]) == 64
        image = load(tmp_path / entry["file"])
        assert image.shape == (240, 320, 3)
        assert image.std() > 10  # drawn, not blank
        assert read_png_metadata(tmp_path / entry["file"])["hairvtk:figure"] == name
    assert manifest["figures"]["fig01"]["params"] is None
    sphere = manifest["figures"]["fig06"]
    assert HairParams.from_dict(sphere["params"]).base == "sphere" and sphere["seed"] == 0
    assert HairParams.from_json(read_png_metadata(tmp_path / "fig06.png")["hairvtk:params"]).base \
        == "sphere"


def test_second_run_skips_and_force_redoes(tmp_path):
    make_figures(tmp_path, only=CHEAP[:2], window_size=SIZE, progress=False)
    stamps = {n: (tmp_path / f"{n}.png").stat().st_mtime_ns for n in CHEAP[:2]}
    again = make_figures(tmp_path, only=CHEAP[:2], window_size=SIZE, progress=False)
    assert [again["figures"][n]["status"] for n in CHEAP[:2]] == ["up to date"] * 2
    assert {n: (tmp_path / f"{n}.png").stat().st_mtime_ns for n in CHEAP[:2]} == stamps
    forced = make_figures(tmp_path, only=CHEAP[:1], window_size=SIZE, force=True, progress=False)
    assert forced["figures"]["fig01"]["status"] == "written"
    assert forced["figures"]["fig05"]["status"] == "up to date"  # kept from before
    # a missing file or changed inputs are redone
    (tmp_path / "fig05.png").unlink()
    redone = make_figures(tmp_path, only=CHEAP[:2], window_size=SIZE, progress=False)
    assert [redone["figures"][n]["status"] for n in CHEAP[:2]] == ["up to date", "written"]
    bigger = make_figures(tmp_path, only=["fig01"], window_size=(400, 300), progress=False)
    assert bigger["figures"]["fig01"]["status"] == "written"
    assert load(tmp_path / "fig01.png").shape == (300, 400, 3)


def test_inputs_hash_follows_parameters_and_size():
    figs = figures._figures()
    base = inputs_hash(figs["fig06"], SIZE, "code")
    assert base == inputs_hash(figs["fig06"], SIZE, "code")
    assert base != inputs_hash(figs["fig06"], (321, 240), "code")
    assert base != inputs_hash(figs["fig06"], SIZE, "other code")
    changed = figures.Figure("fig06", figs["fig06"].caption, figs["fig06"].draw,
                             figs["fig06"].params.replace(base_resolution=21))
    assert base != inputs_hash(changed, SIZE, "code")
    # the look and the camera are inputs too: a new colour or view redoes the figure
    from hairvtk.view.look import make_look

    assert base == inputs_hash(figs["fig06"], SIZE, "code", {"look": make_look()})
    assert base != inputs_hash(figs["fig06"], SIZE, "code", {"look": make_look(color="blonde")})
    assert base != inputs_hash(figs["fig06"], SIZE, "code", {"camera": (10.0, 0.0, 1.0)})


def test_figures_take_the_look_and_camera(tmp_path):
    manifest = make_figures(tmp_path, only=["fig03"], window_size=SIZE, progress=False,
                            look=figures._view({})["look"], camera=(40.0, 10.0, 1.2))
    assert manifest["figures"]["fig03"]["status"] == "written"
    plain = np.asarray(Image.open(tmp_path / "fig03.png"))
    from hairvtk.view.look import make_look

    make_figures(tmp_path, only=["fig03"], window_size=SIZE, progress=False,
                 look=make_look(color="#1040c0", tip_color="#1040c0"), camera=(40.0, 10.0, 1.2))
    blue = np.asarray(Image.open(tmp_path / "fig03.png"))
    hair = np.any(blue != 255, axis=-1)
    assert np.median(blue[hair][:, 2]) > np.median(blue[hair][:, 0])  # the hair took the colour
    assert np.median(plain[hair][:, 0]) > np.median(plain[hair][:, 2])
    assert main(["figures", "--outdir", str(tmp_path), "--only", "fig03", "--color", "x"]) == 2


def test_interrupted_batch_resumes(tmp_path, monkeypatch):
    real = figures.draw_base

    def stop_on_sphere(figure, path, window_size, view=None):
        if figure.name == "fig06":
            raise KeyboardInterrupt
        real(figure, path, window_size, view)

    monkeypatch.setattr(figures, "draw_base", stop_on_sphere)
    with pytest.raises(KeyboardInterrupt):
        make_figures(tmp_path, only=CHEAP, window_size=SIZE, progress=False)
    done = read_manifest(tmp_path)["figures"]
    assert sorted(done) == ["fig01", "fig05"]  # recorded as each finished
    assert not (tmp_path / "fig06.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig01.png", "fig05.png", MANIFEST]
    monkeypatch.setattr(figures, "draw_base", real)
    resumed = make_figures(tmp_path, only=CHEAP, window_size=SIZE, progress=False)
    assert [resumed["figures"][n]["status"] for n in CHEAP] == ["up to date", "up to date",
                                                                "written"]


def test_corrupt_manifest_is_rebuilt(tmp_path):
    (tmp_path / MANIFEST).write_text("{not json")
    manifest = make_figures(tmp_path, only=["fig01"], window_size=SIZE, progress=False)
    assert manifest["figures"]["fig01"]["status"] == "written"
    assert json.loads((tmp_path / MANIFEST).read_text())["figures"]["fig01"]["status"] == "written"


def test_window_figure_skipped_without_display(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    manifest = make_figures(tmp_path, only=["fig17"], window_size=SIZE, progress=False)
    entry = manifest["figures"]["fig17"]
    assert entry["status"] == "skipped" and "display" in entry["reason"]
    assert not (tmp_path / "fig17.png").exists()


def test_the_command_names_what_it_skipped_and_why(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "figs"
    assert main(["figures", "--outdir", str(out), "--only", "fig01", "fig17", "--window-size",
                 "320", "240"]) == 0
    assert capsys.readouterr().out.strip() == (
        f"figures in {out}: 1 skipped (fig17: no display, DISPLAY is not set), 1 written")


@pytest.mark.parametrize("kwargs, match", [
    (dict(only=["fig09"]), "fig09"),
    (dict(window_size=(0, 240)), "window_size"),
    (dict(window_size=(320,)), "window_size"),
])
def test_bad_arguments(tmp_path, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_figures(tmp_path / "figs", progress=False, **kwargs)
    assert not (tmp_path / "figs").exists()


def test_figures_command_and_script(tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["figures", "--outdir", str(out), "--only", "fig01", "--window-size", "320",
                 "240"]) == 0
    assert capsys.readouterr().out.strip() == f"figures in {out}: 1 written"
    assert main(["figures", "--outdir", str(out), "--only", "fig01", "--window-size", "320",
                 "240"]) == 0
    assert capsys.readouterr().out.strip() == f"figures in {out}: 1 up to date"
    script = Path(__file__).resolve().parent.parent / "scripts" / "paper_figures.py"
    result = subprocess.run([sys.executable, str(script), "--outdir", str(out), "--only", "fig01",
                             "--window-size", "320", "240", "--force"], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"figures in {out}: 1 written"


# ---------------------------------------------------------------- figures with hair


def test_hair_figures(tmp_path):
    """One cluster (Figures 3, 4), a strand (2) and a strand on a vertex (8), small."""
    names = ["fig02", "fig03", "fig04", "fig08"]
    manifest = make_figures(tmp_path, only=names, window_size=SIZE, progress=False)
    images = {n: load(tmp_path / f"{n}.png") for n in names}
    for name, image in images.items():
        assert manifest["figures"][name]["status"] == "written"
        assert image.shape == (240, 320, 3), name
        assert image.std() > 10, name
    messy, combed = (HairParams.from_dict(manifest["figures"][n]["params"])
                     for n in ("fig03", "fig04"))
    assert (messy.style, combed.style) == ("messy", "combed")
    assert messy.clusters == 1 and messy.strands_per_cluster == 50
    assert np.abs(images["fig03"].astype(int) - images["fig04"]).mean() > 1
    left, right = np.split(images["fig02"].astype(int), 2, axis=1)
    assert np.abs(left - right).mean() > 1  # wireframe and smooth differ


def test_window_figure_with_a_display(tmp_path, display):
    manifest = make_figures(tmp_path, only=["fig17"], window_size=(640, 480), progress=False)
    assert manifest["figures"]["fig17"]["status"] == "written"
    image = load(tmp_path / "fig17.png")
    assert image.shape == (480, 640, 3) and image.std() > 10


def _detail(image):
    """Pixels of strong local contrast (a discrete Laplacian): lines, silhouettes."""
    grey = image.astype(float).mean(axis=-1)
    laplacian = np.abs(4 * grey[1:-1, 1:-1] - grey[:-2, 1:-1] - grey[2:, 1:-1] - grey[1:-1, :-2]
                       - grey[1:-1, 2:])
    return int((laplacian > 20).sum())


def test_bases_show_their_tessellation(tmp_path, monkeypatch):
    """The tessellation lines add detail to the pictures of the bases."""
    names = ["fig05", "fig06", "fig07"]
    make_figures(tmp_path / "edges", only=names, window_size=SIZE, progress=False)
    monkeypatch.setattr(figures, "SHOW_EDGES", False)
    make_figures(tmp_path / "control", only=names, window_size=SIZE, progress=False)
    for name in names:
        edges = _detail(load(tmp_path / "edges" / f"{name}.png"))
        control = _detail(load(tmp_path / "control" / f"{name}.png"))
        assert edges > 2 * control + 500, (name, edges, control)
