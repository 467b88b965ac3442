"""Atomic writes, PNG metadata, mesh export, and reproducible files across processes."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from hairvtk import HairParams, grow
from hairvtk.io import (
    EXPORT_SUFFIXES,
    OutputError,
    atomic_path,
    check_output_path,
    export,
    read_hair,
    read_png_metadata,
    save_png,
    write_bytes_atomic,
    write_text_atomic,
)
from hairvtk.io.atomic import remove_stale_temporaries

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


def test_a_temporary_whose_pid_went_to_a_newer_process_is_removed(tmp_path):
    """The owner is gone when the process of that PID started after the file was last
    written: the PID was reused (a temporary of a live owner, written after it started,
    stays)."""
    newer = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        reused = tmp_path / f".x.png.hairvtk-{newer.pid}-abcd1234.tmp.png"
        reused.write_bytes(b"partial")
        written = time.time() - 3600  # an hour before that process started
        os.utime(reused, (written, written))
        current = tmp_path / f".y.png.hairvtk-{newer.pid}-abcd1234.tmp.png"
        current.write_bytes(b"being written")  # now: after it started
        assert remove_stale_temporaries(tmp_path) == [reused]
        assert current.exists()
    finally:
        newer.kill()
        newer.wait()
    assert remove_stale_temporaries(tmp_path) == [current]  # and once it is gone, this too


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


def test_check_output_path_refuses_a_folder(tmp_path):
    (tmp_path / "d.vtp").mkdir()
    with pytest.raises(OutputError, match="is a folder"):
        check_output_path(tmp_path / "d.vtp", suffixes={".vtp"})


def test_check_output_path_refuses_an_unwritable_folder(unprivileged):
    """As a user who cannot write there (``nobody`` when the suite runs as root)."""
    locked = unprivileged.folder / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    result = unprivileged.run(
        "from hairvtk.io import OutputError, check_output_path\n"
        "try:\n    check_output_path('locked/x.vtp', suffixes={'.vtp'})\n"
        "except OutputError as error:\n    print(error)\n")
    assert result.returncode == 0 and result.stderr == "", result.stderr
    assert "not writable" in result.stdout and "locked" in result.stdout, result.stdout
    assert list(locked.iterdir()) == []


# ---------------------------------------------------------------- export


def read_mesh(path):
    mesh = read_hair(path) if path.suffix == ".hair" else pv.read(path)
    return mesh.combine() if isinstance(mesh, pv.MultiBlock) else mesh


@pytest.mark.parametrize("suffix", [s for s in EXPORT_SUFFIXES
                                    if not s.startswith(".usd") and s not in (".abc", ".blend")])
def test_export_every_format_reads_back(tmp_path, groom, suffix):
    """The mesh formats (USD: tests/test_usd.py; .abc: test_alembic.py; .blend: test_blender.py)."""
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
    if fault == "term":  # as `kill PID` does; Python runs the handler at once, inside sleep
        os.kill(os.getpid(), signal.SIGTERM)
        import time
        time.sleep(30)
        raise AssertionError("SIGTERM was not taken")
    raise KeyboardInterrupt

owner, name = (atomic.os, point[3:]) if point.startswith("os.") else (atomic, point)
setattr(owner, name, faulty)
from hairvtk.cli import main
sys.exit(main(sys.argv[3:]))
"""


def run_with_fault(point, fault, argv, cwd):
    """Run ``hairvtk argv`` with ``point`` (``_publish``: naming the complete unnamed file;
    ``os.replace``: renaming a named temporary) replaced by a kill -9, a Ctrl-C or a SIGTERM."""
    return subprocess.run([sys.executable, "-c", FAULTY, point, fault, *argv], cwd=cwd,
                          capture_output=True, text=True, timeout=180)


def files(folder):
    """Every file under ``folder`` (relative paths; folders themselves not counted)."""
    return sorted(str(p.relative_to(folder)) for p in Path(folder).rglob("*") if not p.is_dir())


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


TINY = ["--clusters", "2", "--strands-per-cluster", "2", "--parts", "3"]
#: Every command that writes, with the write point where SIGTERM comes: ``(name, argv,
#: point)``; ``IN.hair`` is made in the folder first, for ``convert``.
WRITERS = [
    ("render", ["render", "--preset", "none", *TINY, "--window-size", "64", "48", "-o", "out.png"],
     "_publish"),
    ("export-vtp", ["export", "--preset", "none", *TINY, "-o", "out.vtp"], "_publish"),
    ("export-ply", ["export", "--preset", "none", *TINY, "-o", "out.ply"], "os.replace"),
    ("convert-usda", ["convert", "IN.hair", "out.usda"], "os.replace"),
    ("convert-hair", ["convert", "IN.hair", "out.hair"], "_publish"),
    ("figures", ["figures", "--outdir", "figs", "--only", "fig01", "--window-size", "320", "240"],
     "_publish"),
    ("simulate-usdc", ["simulate", "none", *TINY, "--seconds", "0.1", "-o", "out.usdc"],
     "os.replace"),
    ("simulate-npz", ["simulate", "none", *TINY, "--seconds", "0.1", "-o", "out.npz"],
     "os.replace"),
    ("simulate-gif", ["simulate", "none", *TINY, "--seconds", "0.1", "--window-size", "64", "48",
                      "-o", "out.gif"], "_publish"),
    ("sweep", ["sweep", "SPEC.json", "--outdir", "swept"], "_publish"),
]


@pytest.mark.parametrize("argv, point", [w[1:] for w in WRITERS], ids=[w[0] for w in WRITERS])
def test_sigterm_during_any_write_exits_143_and_leaves_nothing(tmp_path, groom, argv, point):
    """SIGTERM is Ctrl-C's twin in every command that writes: it stops the write where it is,
    removes what was not finished (named temporary or unnamed file) and exits with 143."""
    if "IN.hair" in argv:
        export(groom, tmp_path / "IN.hair")
    if "SPEC.json" in argv:
        (tmp_path / "SPEC.json").write_text(json.dumps({"params": {**SMALL}, "seeds": [1, 2]}))
    before = files(tmp_path)
    result = run_with_fault(point, "term", argv, tmp_path)
    assert result.returncode == 143, result.stderr
    assert result.stderr.strip() == "hairvtk: terminated"
    assert files(tmp_path) == before


def _wait_for(folder, pattern, process, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and process.poll() is None:
        found = list(Path(folder).glob(pattern))
        if found:
            return found
        time.sleep(0.005)
    raise AssertionError(f"no {pattern} appeared in {folder} (status {process.poll()})")


#: A simulation whose .usdc takes a second or more to write here (3,000 strands, 31 frames).
LARGE_SIMULATION = ["simulate", "fig13", "--clusters", "60", "--strands-per-cluster", "50",
                    "--seconds", "1"]


def test_sigterm_while_simulate_writes_a_large_usdc_leaves_no_file(tmp_path):
    """The defect as it was seen: SIGTERM while usd-core writes the .usdc left the hidden
    ``.NAME.hairvtk-PID-*.tmp.usdc`` behind. Sent from outside, as ``kill PID`` does, once the
    temporary is there: exit 143, the old file as it was, nothing else."""
    target = tmp_path / "film.usdc"
    target.write_bytes(b"the old film")
    process = subprocess.Popen([str(HAIRVTK), *LARGE_SIMULATION, "-o", str(target)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(tmp_path, ".film.usdc.hairvtk-*.tmp.usdc", process)
        process.send_signal(signal.SIGTERM)
        out, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 143, err
    assert err.strip().splitlines()[-1] == "hairvtk: terminated"
    assert names(tmp_path) == ["film.usdc"] and target.read_bytes() == b"the old film"


def test_kill_9_while_simulate_writes_then_the_next_write_sweeps(tmp_path):
    """kill -9 leaves the temporary (nothing can run in the process); the next write into the
    folder removes it, its owner gone."""
    target = tmp_path / "film.usdc"
    process = subprocess.Popen([str(HAIRVTK), *LARGE_SIMULATION, "-o", str(target)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        left = _wait_for(tmp_path, ".film.usdc.hairvtk-*.tmp.usdc", process)
        process.kill()
        process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == -signal.SIGKILL
    assert names(tmp_path) == [left[0].name]
    result = run_export(tmp_path, *TINY, "-o", "next.vtp")
    assert result.returncode == 0, result.stderr
    assert names(tmp_path) == ["next.vtp"]


def test_export_command_reports_what_it_wrote(tmp_path):
    result = run_export(tmp_path, "--clusters", "2", "--strands-per-cluster", "2", "--parts", "3",
                        "-o", "h.obj")
    assert result.returncode == 0 and result.stderr == ""
    assert result.stdout.startswith("wrote h.obj (4 strands")
    assert json.loads(json.dumps(names(tmp_path))) == ["h.obj"]
