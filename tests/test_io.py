"""Atomic writes, PNG metadata, mesh export, and reproducible files across processes."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from hairvtk import HairParams, grow
from hairvtk.io.atomic import remove_stale_temporaries
from hairvtk.io import (EXPORT_SUFFIXES, OutputError, atomic_path, check_output_path, export,
                        read_hair, read_png_metadata, save_png,
                        write_bytes_atomic, write_text_atomic)

HAIRVTK = Path(sys.executable).with_name("hairvtk")
SMALL = dict(clusters=4, strands_per_cluster=5, parts=4)


@pytest.fixture(scope="module")
def groom():
    return grow(HairParams(base="sphere", seed=3, **SMALL))


def names(folder):
    return sorted(p.name for p in Path(folder).iterdir())


# ---------------------------------------------------------------- atomic writes


def test_write_bytes_atomic_replaces_and_leaves_nothing_else(tmp_path):
    target = tmp_path / "a.bin"
    write_bytes_atomic(target, b"old")
    write_bytes_atomic(target, b"new content")
    assert target.read_bytes() == b"new content"
    assert names(tmp_path) == ["a.bin"]
    assert write_text_atomic(tmp_path / "t.txt", "héllo").read_text(encoding="utf-8") == "héllo"


def test_written_files_have_ordinary_permissions(tmp_path):
    mask = os.umask(0o022)
    try:
        write_bytes_atomic(tmp_path / "a.bin", b"x")
        with atomic_path(tmp_path / "b.txt") as tmp:
            tmp.write_text("y")
    finally:
        os.umask(mask)
    assert (tmp_path / "a.bin").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "b.txt").stat().st_mode & 0o777 == 0o644


def test_atomic_path_keeps_old_file_on_error(tmp_path):
    target = tmp_path / "keep.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError, match="boom"):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            assert tmp.suffix == ".txt" and tmp.parent == tmp_path
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert names(tmp_path) == ["keep.txt"]


def test_failed_png_leaves_nothing(tmp_path):
    with pytest.raises(ValueError, match="uint8"):
        save_png(tmp_path / "x.png", np.zeros((4, 4, 3), dtype=float))
    assert names(tmp_path) == []


def test_png_metadata_round_trip(tmp_path):
    image = np.random.default_rng(0).integers(0, 255, (12, 20, 3), dtype=np.uint8)
    params = HairParams(**SMALL)
    path = save_png(tmp_path / "i.png", image, metadata={"hairvtk:params": params.to_json()})
    assert HairParams.from_json(read_png_metadata(path)["hairvtk:params"]) == params
    from PIL import Image

    with Image.open(path) as read:
        np.testing.assert_array_equal(np.asarray(read), image)


def test_stale_temporaries_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".x.png.hairvtk-{dead.pid}-abcd1234.tmp.png"
    live = tmp_path / f".x.png.hairvtk-{os.getppid()}-abcd1234.tmp.png"
    unrelated = tmp_path / ".x.png.notapid.tmp"
    foreign = tmp_path / f".x.png.{dead.pid}.abcd1234.tmp"  # another program's: not ours to remove
    for path in (stale, live, unrelated, foreign):
        path.write_bytes(b"partial")
    write_bytes_atomic(tmp_path / "other.bin", b"data")  # any atomic write sweeps the folder
    assert not stale.exists()
    assert live.exists() and unrelated.exists() and foreign.exists()
    assert remove_stale_temporaries(tmp_path) == []


# ---------------------------------------------------------------- output paths


@pytest.mark.parametrize("path, match", [
    ("out.txt", "must end in one of"),
    ("missing/out.vtp", "folder does not exist"),
    ("", "must be a file path"),
])
def test_check_output_path(tmp_path, monkeypatch, path, match):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(OutputError, match=match):
        check_output_path(path, suffixes=set(EXPORT_SUFFIXES))


def test_check_output_path_folder_and_unwritable(tmp_path):
    (tmp_path / "d.vtp").mkdir()
    with pytest.raises(OutputError, match="is a folder"):
        check_output_path(tmp_path / "d.vtp", suffixes={".vtp"})
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip("running as a user that can write anywhere")
        with pytest.raises(OutputError, match="not writable"):
            check_output_path(locked / "x.vtp", suffixes={".vtp"})
    finally:
        locked.chmod(0o700)


# ---------------------------------------------------------------- export


def read_mesh(path):
    mesh = read_hair(path) if path.suffix == ".hair" else pv.read(path)
    return mesh.combine() if isinstance(mesh, pv.MultiBlock) else mesh


@pytest.mark.parametrize("suffix", [s for s in EXPORT_SUFFIXES if not s.startswith(".usd")])
def test_export_every_format_reads_back(tmp_path, groom, suffix):  # USD: tests/test_usd.py
    path = export(groom, tmp_path / f"hair{suffix}")
    assert names(tmp_path) == [path.name]
    mesh = read_mesh(path)
    n, m_u, m_v, _ = groom.points.shape
    quads, strips = n * (m_u - 1) * (m_v - 1), n * (m_u - 1)
    if suffix == ".hair":
        assert (mesh.n_points, mesh.n_lines) == (n * m_u, n)
    elif suffix == ".stl":  # triangles, points merged by the reader
        assert mesh.n_cells == 2 * quads
    elif suffix in (".vtp", ".vtk"):  # VTK's own formats keep the triangle strips
        assert (mesh.n_points, mesh.n_cells, mesh.n_strips) == (n * m_u * m_v, strips, strips)
    else:  # the others hold the strips' triangles
        assert mesh.n_points == n * m_u * m_v
        assert mesh.triangulate().n_cells == 2 * quads
    bounds = np.array(mesh.bounds).reshape(3, 2)
    want = np.stack([groom.points.reshape(-1, 3).min(0), groom.points.reshape(-1, 3).max(0)], 1)
    if suffix == ".hair":
        want = np.stack([groom.spines.reshape(-1, 3).min(0), groom.spines.reshape(-1, 3).max(0)], 1)
    np.testing.assert_allclose(bounds, want, rtol=1e-5, atol=1e-3)


def test_vtp_keeps_point_data_and_params(tmp_path, groom):
    mesh = pv.read(export(groom, tmp_path / "hair.vtp"))
    for name in ("Normals", "TCoords", "strand_id", "cluster_id", "s"):
        np.testing.assert_array_equal(mesh.point_data[name], groom.surface.point_data[name])
    np.testing.assert_array_equal(mesh.points, groom.points.reshape(-1, 3))
    assert HairParams.from_json(mesh.field_data["params"][0]) == groom.params
    assert set(np.unique(mesh.point_data["cluster_id"])) == set(range(4))


@pytest.mark.parametrize("suffix", [".vtp", ".vtk", ".obj"])
def test_export_centerlines_as_polylines(tmp_path, groom, suffix):
    mesh = pv.read(export(groom, tmp_path / f"lines{suffix}", centerlines=True))
    assert mesh.n_lines == groom.n_strands
    np.testing.assert_allclose(mesh.points, groom.spines.reshape(-1, 3), rtol=1e-5, atol=1e-4)


@pytest.mark.parametrize("suffix", [".stl", ".ply"])
def test_centerlines_refused_where_lines_are_dropped(tmp_path, groom, suffix):
    with pytest.raises(OutputError, match="cannot hold centerlines"):
        export(groom, tmp_path / f"lines{suffix}", centerlines=True)
    assert names(tmp_path) == []


def test_export_refuses_unknown_suffix(tmp_path, groom):
    with pytest.raises(OutputError, match="must end in one of"):
        export(groom, tmp_path / "hair.fbx")
    assert names(tmp_path) == []


def run_export(folder, *args):
    return subprocess.run([str(HAIRVTK), "export", "--preset", "none", *args], cwd=folder,
                          capture_output=True, text=True, timeout=120)


#: ``hairvtk export ARGV -o NAME`` for each NAME, in one fresh process.
EXPORTS = """
import sys
from hairvtk.cli import main
argv, names = sys.argv[1:sys.argv.index("--")], sys.argv[sys.argv.index("--") + 1:]
sys.exit(max(main(["export", "--preset", "none", *argv, "-o", name]) for name in names))
"""


def test_same_params_same_bytes_across_processes(tmp_path, monkeypatch):
    small = ["--clusters", "3", "--strands-per-cluster", "4", "--parts", "5", "--base", "torus"]
    files = ["hair.vtp", "hair.hair"]
    for run in ("a", "b"):  # two processes, the same seed
        (tmp_path / run).mkdir()
        result = subprocess.run([sys.executable, "-c", EXPORTS, *small, "--seed", "9", "--",
                                 *files], cwd=tmp_path / run, capture_output=True, text=True,
                                timeout=120)
        assert result.returncode == 0, result.stderr
    from hairvtk.cli import main

    (tmp_path / "c").mkdir()
    monkeypatch.chdir(tmp_path / "c")  # another seed: here is enough
    for name in files:
        assert main(["export", "--preset", "none", *small, "--seed", "10", "-o", name]) == 0
    for name in files:
        a, b, c = ((tmp_path / run / name).read_bytes() for run in "abc")
        assert a == b
        assert a != c  # the seed does change the geometry


# ---------------------------------------------------------------- kill -9


#: Run the command line with a fault injected at a known point of the atomic write.
FAULTY = """
import os, signal, sys
import hairvtk.io.atomic as atomic
point, fault = sys.argv[1], sys.argv[2]

def faulty(*args, **kwargs):
    if fault == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
    raise KeyboardInterrupt

owner, name = (atomic.os, point[3:]) if point.startswith("os.") else (atomic, point)
setattr(owner, name, faulty)
from hairvtk.cli import main
sys.exit(main(sys.argv[3:]))
"""


def run_with_fault(point, fault, argv, cwd):
    """Run ``hairvtk argv`` with ``point`` (``_publish``: naming the complete unnamed file;
    ``os.replace``: renaming a named temporary) replaced by a kill -9 or a Ctrl-C."""
    return subprocess.run([sys.executable, "-c", FAULTY, point, fault, *argv], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


LARGE = ["--clusters", "4", "--strands-per-cluster", "5", "--parts", "4"]


@pytest.mark.parametrize("old", [b"the old file", None])
def test_kill_9_before_an_unnamed_file_is_published_leaves_old_file_or_nothing(tmp_path, old):
    """.vtp is written complete into an unnamed file, then named: killed in between, the
    folder holds the old file or nothing."""
    target = tmp_path / "hair.vtp"
    if old is not None:
        target.write_bytes(old)
    result = run_with_fault("_publish", "kill", ["export", "--preset", "none", *LARGE, "-o",
                                                 str(target)], tmp_path)
    assert result.returncode == -signal.SIGKILL
    if old is None:
        assert names(tmp_path) == []
    else:
        assert names(tmp_path) == ["hair.vtp"] and target.read_bytes() == old


def test_kill_9_during_named_temporary_write_then_swept(tmp_path):
    """PLY goes through a named temporary: killed before the rename, the old file stays and
    the temporary is left; the next write into the folder removes it."""
    target = tmp_path / "hair.ply"
    target.write_bytes(b"old ply")
    result = run_with_fault("os.replace", "kill", ["export", "--preset", "none", *LARGE, "-o",
                                                 str(target)], tmp_path)
    assert result.returncode == -signal.SIGKILL
    temporaries = [n for n in names(tmp_path) if n.startswith(".hair.ply.")]
    assert target.read_bytes() == b"old ply"
    assert len(temporaries) == 1 and (tmp_path / temporaries[0]).stat().st_size > 0
    write_bytes_atomic(tmp_path / "next.bin", b"x")
    assert names(tmp_path) == ["hair.ply", "next.bin"]


@pytest.mark.parametrize("point, suffix", [("_publish", ".vtp"), ("os.replace", ".ply")])
def test_ctrl_c_during_the_write_exits_130_and_leaves_nothing(tmp_path, point, suffix):
    result = run_with_fault(point, "interrupt", ["export", "--preset", "none", *LARGE, "-o",
                                                 f"hair{suffix}"], tmp_path)
    assert result.returncode == 130 and result.stderr.strip() == "hairvtk: interrupted"
    assert names(tmp_path) == []


def test_export_command_reports_what_it_wrote(tmp_path):
    result = run_export(tmp_path, "--clusters", "2", "--strands-per-cluster", "2", "--parts", "3",
                        "-o", "h.obj")
    assert result.returncode == 0 and result.stderr == ""
    assert result.stdout.startswith("wrote h.obj (4 strands")
    assert json.loads(json.dumps(names(tmp_path))) == ["h.obj"]
