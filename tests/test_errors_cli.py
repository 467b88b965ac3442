"""Bad input on the command line: exit status 2, one line naming the option and value, no file.

The table runs in-process (``hairvtk.cli.main``); a few cases run the real
console script to check exit status and that stderr holds no traceback.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hairvtk.cli import main

HAIRVTK = Path(sys.executable).with_name("hairvtk")
SMALL = ["--clusters", "4", "--strands-per-cluster", "5", "--parts", "4"]
OUT = ["-o", "out/hair.png"]
EXPORT = ["-o", "out/hair.vtp"]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A folder with input files of every bad kind, and an empty ``out`` folder for outputs."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    inputs = tmp_path / "in"
    inputs.mkdir()
    (inputs / "empty.json").write_text("")
    (inputs / "malformed.json").write_text('{"params": {"parts": 3,')
    (inputs / "list.json").write_text("[1, 2, 3]")
    (inputs / "unknown_key.json").write_text('{"params": {"colour": "red"}}')
    (inputs / "bad_value.json").write_text('{"params": {"parts": 0}}')
    (inputs / "params_not_object.json").write_text('{"params": [1]}')
    (inputs / "text.png").write_text("not an image")
    (inputs / "garbage.stl").write_bytes(b"solid nothing\nendsolid\n")
    (inputs / "flat.obj").write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nl 1 2 3\n")
    (inputs / "afile").write_text("a file, not a folder")
    from PIL import Image

    Image.fromarray(np.zeros((4, 4), dtype=np.uint8)).save(inputs / "black.png")
    (tmp_path / "out" / "taken.png").mkdir()
    return tmp_path


# (argv, strings the one stderr line must contain)
CASES = [
    # integers
    (["render", *OUT, "--parts", "0"], ["--parts", "0", ">= 1"]),
    (["render", *OUT, "--parts", "-3"], ["--parts", "-3"]),
    (["render", *OUT, "--parts", "abc"], ["--parts", "'abc'", "integer"]),
    (["render", *OUT, "--parts", "2.5"], ["--parts", "'2.5'"]),
    (["render", *OUT, "--parts", ""], ["--parts", "''"]),
    (["render", *OUT, "--clusters", "0"], ["--clusters", "0"]),
    (["render", *OUT, "--clusters", "nan"], ["--clusters", "'nan'"]),
    (["render", *OUT, "--clusters", "inf"], ["--clusters", "'inf'"]),
    (["render", *OUT, "--strands-per-cluster", "-1"], ["--strands-per-cluster", "-1"]),
    (["render", *OUT, "--strands-per-cluster", "1e12"], ["--strands-per-cluster", "1000000000000"]),
    (["render", *OUT, "--seed", "-1"], ["--seed", "-1"]),
    (["render", *OUT, "--seed", "1.5"], ["--seed", "'1.5'"]),
    (["render", *OUT, "--base-resolution", "2"], ["--base-resolution", "2"]),
    (["render", *OUT, "--samples-along", "2"], ["--samples-along", "2"]),
    (["render", *OUT, "--samples-around", "100000"], ["--samples-around", "100000"]),
    # floats
    (["render", *OUT, "--length-range", "0"], ["--length-range", "0"]),
    (["render", *OUT, "--length-range", "nan"], ["--length-range", "nan"]),
    (["render", *OUT, "--length-range", "inf"], ["--length-range", "inf"]),
    (["render", *OUT, "--length-range=-5"], ["--length-range", "-5"]),
    (["render", *OUT, "--length-range", "1e999"], ["--length-range", "inf"]),
    (["render", *OUT, "--rest-angle-range=-1"], ["--rest-angle-range", "-1"]),
    (["render", *OUT, "--rest-angle-range", "forty"], ["--rest-angle-range", "'forty'"]),
    (["render", *OUT, "--thickness", "0"], ["--thickness", "0"]),
    (["render", *OUT, "--thickness", "-inf"], ["--thickness", "-inf"]),
    (["render", *OUT, "--taper", "1"], ["--taper", "1"]),
    (["render", *OUT, "--taper=-0.1"], ["--taper", "-0.1"]),
    (["render", *OUT, "--base-size", "0"], ["--base-size", "0"]),
    (["render", *OUT, "--base-size", "nan"], ["--base-size", "nan"]),
    (["render", *OUT, "--base", "torus", "--base-size", "100", "--minor-radius", "200"],
     ["--minor-radius", "200", "--base-size"]),
    # names
    (["render", *OUT, "--base", "cube"], ["--base", "'cube'"]),
    (["render", *OUT, "--style", "wavy"], ["--style", "'wavy'", "messy"]),
    (["render", *OUT, "--twist", "spiral"], ["--twist", "'spiral'"]),
    (["render", *OUT, "--rings", "square"], ["--rings", "'square'"]),
    (["render", *OUT, "--roots", "random"], ["--roots", "'random'"]),
    (["render", *OUT, "--lod", "super"], ["--lod", "'super'"]),
    (["render", *OUT, "--color-by", "age"], ["--color-by", "'age'"]),
    (["render", *OUT, "--frobnicate", "3"], ["--frobnicate"]),
    (["draw", *OUT], ["'draw'"]),
    ([], ["command is required"]),
    # files in
    (["render", *OUT, "--base", "in/missing.stl"], ["--base", "'in/missing.stl'"]),
    (["render", *OUT, *SMALL, "--base", "in/garbage.stl"], ["--base", "in/garbage.stl"]),
    (["render", *OUT, *SMALL, "--base", "in/flat.obj"], ["--base", "in/flat.obj"]),
    (["render", *OUT, "--density-map", "in/missing.png"], ["--density-map", "'in/missing.png'"]),
    (["render", *OUT, *SMALL, "--density-map", "in/text.png"], ["--density-map", "in/text.png"]),
    (["render", *OUT, "--preset", "fig99"], ["--preset", "'fig99'"]),
    (["render", *OUT, "--preset", "in/missing.json"], ["--preset", "in/missing.json"]),
    (["render", *OUT, "--preset", "in/empty.json"],
     ["--preset", "in/empty.json", "not valid JSON"]),
    (["render", *OUT, "--preset", "in/malformed.json"], ["--preset", "in/malformed.json", "JSON"]),
    (["render", *OUT, "--preset", "in/list.json"], ["--preset", "in/list.json", "object"]),
    (["render", *OUT, "--preset", "in/params_not_object.json"], ["--preset", "params"]),
    (["render", *OUT, "--preset", "in/unknown_key.json"], ["--preset", "'colour'"]),
    (["render", *OUT, "--preset", "in/bad_value.json"],
     ["--preset", "in/bad_value.json", "parts", "0"]),
    # files out
    (["render", "-o", "missing/hair.png"], ["--output", "'missing'", "does not exist"]),
    (["render", "-o", "in/afile/hair.png"], ["--output", "in/afile"]),
    (["render", "-o", "out/hair.jpg"], ["--output", "out/hair.jpg", ".png"]),
    (["render", "-o", "out/taken.png"], ["--output", "out/taken.png", "folder"]),
    (["render"], ["-o/--output", "required"]),
    (["export", "-o", "out/hair.fbx"], ["--output", "out/hair.fbx"]),
    (["export", "-o", "out/hair.hair", *SMALL, "--density-map", "in/black.png"],
     ["--density-map", "in/black.png", "no strand"]),
    (["export", "--centerlines", "-o", "out/hair.stl"], ["--centerlines", "out/hair.stl"]),
    (["show", "--screenshot", "out/shot.jpg"], ["--screenshot", "out/shot.jpg"]),
    (["figures", "--outdir", "in/afile"], ["--outdir", "in/afile"]),
    (["figures", "--outdir", "out/figs", "--only", "fig99"], ["--only", "'fig99'"]),
    # colours: a name, #rgb, #rrggbb or R,G,B from 0 to 1; nothing else
    (["render", *OUT, "--color", "#12345"], ["--color", "'#12345'", "#rrggbb"]),
    (["render", *OUT, "--color", "#1234567"], ["--color", "'#1234567'"]),
    (["render", *OUT, "--tip-color", "0.5,0.5"], ["--tip-color", "'0.5,0.5'"]),
    (["render", *OUT, "--base-color", "1.5,0,0"], ["--base-color", "'1.5,0,0'"]),
    (["render", *OUT, "--background", "255,255,255"], ["--background", "'255,255,255'",
                                                       "'#ffffff'"]),
    (["render", *OUT, "--background", "nan,0,0"], ["--background", "'nan,0,0'"]),
    (["render", *OUT, "--color", "notacolour"], ["--color", "'notacolour'"]),
    (["figures", "--outdir", "out/figs", "--base-color", "#12345"], ["--base-color", "'#12345'"]),
    (["export", *EXPORT, "--preset", "none", "--modifier", "curl:radius=x/1"], ["--modifier"]),
    # the groom, named once
    (["render", *OUT, "fig11", "--preset", "fig12"],
     ["--preset fig12", "'fig11'", "one or the other"]),
    (["render", *OUT, "fig99"], ["'fig99'", "neither a hair file", "unknown preset"]),
    (["export", *EXPORT, "in/malformed.json"], ["in/malformed.json", "JSON"]),
    (["stats", "fig11", "fig12", "fig13"], ["stats takes one groom, or two", "got 3"]),
    (["serve", "--preset", "fig11", "--parts", "0"], ["--parts", "0"]),
    (["serve", "fig11", "--preset", "fig12"], ["--preset fig12", "'fig11'"]),
    (["serve", "--port", "http"], ["--port", "'http'"]),
    # window sizes
    (["render", *OUT, "--window-size", "0", "240"], ["--window-size", "'0 240'"]),
    (["render", *OUT, "--window-size", "320", "abc"], ["--window-size", "'320 abc'"]),
    (["render", *OUT, "--window-size", "100000", "100"], ["--window-size", "'100000 100'"]),
    (["render", *OUT, "--window-size", "320"], ["--window-size", "2 arguments"]),
    (["figures", "--outdir", "out/figs", "--window-size", "-5", "10"],
     ["--window-size", "'-5 10'"]),
    # memory
    (["render", *OUT, "--max-memory", "0"], ["--max-memory", "0"]),
    (["render", *OUT, "--max-memory", "lots"], ["--max-memory", "'lots'"]),
    (["render", *OUT, "--max-memory", "nan"], ["--max-memory", "nan"]),
    (["render", *OUT, "--max-memory", "1K"], ["--max-memory", "GiB", "limit"]),
    (["render", *OUT, "--clusters", "1000000", "--strands-per-cluster", "1000"],
     ["--clusters 1000000", "--strands-per-cluster 1000", "1000000000 strands", "--max-memory"]),
    (["export", *EXPORT, "--clusters", "1", "--strands-per-cluster", "1", "--parts", "1000000000"],
     ["--max-memory", "limit"]),
    (["stats", "--samples-along", "4096", "--samples-around", "4096"],
     ["--max-memory", "4096x4096"]),
]


def _id(case):
    return " ".join(case[0])[:60] or "no-command"


@pytest.mark.timeout(60)
@pytest.mark.parametrize("argv, expected", CASES, ids=[_id(c) for c in CASES])
def test_bad_input(workdir, capsys, argv, expected):
    before = sorted(p.relative_to(workdir) for p in workdir.rglob("*"))
    status = main(argv)
    captured = capsys.readouterr()
    assert status == 2, captured.err
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("hairvtk: error: ")
    assert "Traceback" not in captured.err
    for text in expected:
        assert text in lines[0], f"{text!r} not in {lines[0]!r}"
    after = sorted(p.relative_to(workdir) for p in workdir.rglob("*"))
    assert after == before  # no output file, no temporary left behind


def test_table_is_large_enough():
    assert len(CASES) >= 40


def test_unwritable_output_folder(unprivileged):
    """As a user who cannot write there (``nobody`` when the suite runs as root)."""
    locked = unprivileged.folder / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    result = unprivileged.run("import sys\nfrom hairvtk.cli import main\n"
                              "sys.exit(main(['render', '-o', 'locked/hair.png']))")
    assert result.returncode == 2, result.stderr
    err = result.stderr
    assert err.count("\n") == 1 and err.startswith("hairvtk: error: "), err
    assert "--output" in err and "not writable" in err and "locked" in err
    assert list(locked.iterdir()) == [] and result.stdout == ""


def test_interrupt_exits_130_without_a_file(workdir, capsys, monkeypatch):
    import hairvtk.cli.source

    def interrupted(params, **_):
        raise KeyboardInterrupt

    monkeypatch.setattr(hairvtk.cli.source, "grow", interrupted)
    assert main(["export", *EXPORT, *SMALL]) == 130
    assert capsys.readouterr().err.strip() == "hairvtk: interrupted"
    assert list((workdir / "out").iterdir()) == [workdir / "out" / "taken.png"]


@pytest.mark.parametrize("argv, option", [
    (["stats", "--parts", "0"], "--parts"),
    (["render", "-o", "nowhere/x.png"], "--output"),
    (["export", "-o", "x.vtp", "--clusters", "1000000", "--strands-per-cluster", "1000"],
     "--max-memory"),
    (["render", "-o", "x.png", "--nope"], "--nope"),
    (["render", "-o", "/proc/x.png"], "--output"),
    (["export", "-o", "x.vtp", "--parts", "100000000"], "--parts"),
    (["render", "-o", "x.png", "--base", "/dev/null"], "--base"),
    (["render", "-o", "x.png", "--color", "#12345"], "--color"),
    (["serve", "fig11", "--clusters", "-1"], "--clusters"),
])
def test_real_command_exit_status_and_one_line(tmp_path, argv, option):
    result = subprocess.run([str(HAIRVTK), *argv], cwd=tmp_path, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 2
    assert result.stdout == ""
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert option in result.stderr and "Traceback" not in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("content", [b"", b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
                                     bytes(range(256)) * 2])
@pytest.mark.parametrize("suffix", [".stl", ".vtp", ".ply"])
def test_a_corrupt_base_mesh_gets_one_line_and_no_vtk_messages(tmp_path, monkeypatch, capfd,
                                                               content, suffix):
    """In-process; ``capfd`` reads file descriptor 2, where VTK's own messages would go."""
    monkeypatch.chdir(tmp_path)
    base = tmp_path / f"bad{suffix}"
    base.write_bytes(content)
    assert main(["render", "--base", str(base), "-o", "x.png"]) == 2
    captured = capfd.readouterr()
    assert captured.out == "" and len(captured.err.splitlines()) == 1, captured.err
    assert captured.err.startswith("hairvtk: error: --base ") and str(base) in captured.err
    assert sorted(p.name for p in tmp_path.iterdir()) == [base.name]


@pytest.mark.parametrize("suffix", [".stl", ".vtp", ".ply"])
def test_a_corrupt_base_mesh_in_the_real_command(tmp_path, suffix):
    """The same through the console script, in a fresh process (VTK's first messages)."""
    base = tmp_path / f"bad{suffix}"
    base.write_bytes(bytes(range(256)) * 2)
    result = subprocess.run([str(HAIRVTK), "render", "--base", str(base), "-o", "x.png"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert result.stderr.startswith("hairvtk: error: --base ") and str(base) in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [base.name]


def test_density_map_values_do_not_break_validation(workdir, capsys):
    """A real image with an unusual shape is read, not rejected (control for the table)."""
    from PIL import Image

    Image.fromarray(np.full((3, 5), 255, dtype=np.uint8)).save(workdir / "in" / "white.png")
    assert main(["stats", "--json", "--preset", "none", *SMALL, "--density-map",
                 "in/white.png"]) == 0
    assert '"n_strands": 20' in capsys.readouterr().out
