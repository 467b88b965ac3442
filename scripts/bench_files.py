"""Real hair files: rendering a 50,000-strand file, against what a pyvista user does today.

    python scripts/bench_files.py [--strands 50000] [--points 25] [--rounds 2] [--json out.json]
    python scripts/bench_files.py --memory-only   # the peak memory alone (no timings)

A groom of ``--strands`` strands of ``--points`` points each (1.25 million
points by default, the size of the large public ``.hair`` models) is written
once as ``.hair`` and, the same polylines, as ``.vtp``. Then, in this
process, taking turns:

* **hairvtk**: ``hairvtk render FILE.hair --lod auto -o out.png`` end to end
  (``hairvtk.cli.main``: read, groom, level-of-detail tubes, off-screen
  render, PNG);
* **pyvista**: ``pv.read(FILE.vtp).tube(radius=r, n_sides=8)``, an
  off-screen plotter at the same size, a screenshot to PNG.

Also measured: reading the ``.hair`` file against ``np.fromfile`` of its bytes
(memory speed), and, in a fresh process, the peak of the memory numpy
allocates (tracemalloc) during ``render --lod auto`` against the arrays of
the tube mesh it renders.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

WINDOW = (1024, 768)

MEMORY_CHILD = r"""
import json, sys, tracemalloc
import numpy as np
from hairvtk.cli import main
from hairvtk.io import load
from hairvtk.view.figure import plotter
path, out = sys.argv[1], sys.argv[2]
main(["render", path, "--lod", "auto", "-o", out])  # warm: imports, shaders
tracemalloc.start()
main(["render", path, "--lod", "auto", "-o", out])
peak = tracemalloc.get_traced_memory()[1]
tracemalloc.stop()
pl = plotter(load(path), lod="auto", window_size=(1024, 768))
mesh = pl.hair_mesh
arrays = mesh.points.nbytes + sum(mesh.point_data[k].nbytes for k in mesh.point_data.keys())
for cells in (mesh.GetStrips(), mesh.GetPolys(), mesh.GetLines()):
    for array in (cells.GetConnectivityArray(), cells.GetOffsetsArray()):
        arrays += array.GetNumberOfValues() * array.GetDataTypeSize()
n_triangles = mesh.n_cells
pl.close()
print(json.dumps({"peak_traced_bytes": peak, "tube_mesh_bytes": arrays,
                  "tube_mesh_points": mesh.n_points}))
"""


def make_files(folder: Path, n_strands: int, n_points: int):
    """A grown groom's strands (``n_points`` ring centres each) as ``.hair`` and ``.vtp``."""
    from hairvtk import grow
    from hairvtk.io.convert import curves_of_groom, save_curves

    clusters = max(1, n_strands // 50)
    groom = grow(base="sphere", clusters=clusters, strands_per_cluster=n_strands // clusters,
                 parts=n_points - 1, length_range=12.0, rest_angle_range=30.0, thickness=0.25,
                 seed=3, tessellate=False)
    hair = curves_of_groom(groom)
    return save_curves(hair, folder / "groom.hair"), save_curves(hair, folder / "groom.vtp"), 0.25


def run_hairvtk(path: Path, out: Path) -> float:
    from hairvtk.cli import main

    start = time.perf_counter()
    status = main(["render", str(path), "--lod", "auto", "-o", str(out), "--window-size",
                   str(WINDOW[0]), str(WINDOW[1])])
    elapsed = time.perf_counter() - start
    if status != 0:
        raise RuntimeError(f"hairvtk render exited with {status}")
    return elapsed


def run_pyvista(path: Path, out: Path, radius: float) -> float:
    import pyvista as pv

    from hairvtk.io import save_png
    from hairvtk.view.options import render_window_env

    start = time.perf_counter()
    tubes = pv.read(path).tube(radius=radius, n_sides=8)
    with render_window_env():
        pl = pv.Plotter(off_screen=True, window_size=WINDOW)
        pl.add_mesh(tubes, color="saddlebrown")
        image = pl.screenshot(return_img=True)
        pl.close()
    save_png(out, image)
    return time.perf_counter() - start


def load_speed(path: Path, rounds: int = 5) -> dict:
    from hairvtk.io.hair import read_hair_arrays

    best_read = best_floor = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        arrays, _ = read_hair_arrays(path)
        best_read = min(best_read, time.perf_counter() - start)
        start = time.perf_counter()
        np.fromfile(path, dtype=np.uint8)
        best_floor = min(best_floor, time.perf_counter() - start)
    size = path.stat().st_size
    return {"bytes": size, "read_s": best_read, "fromfile_s": best_floor,
            "read_gb_s": size / best_read / 1e9, "ratio_to_fromfile": best_read / best_floor,
            "n_points": len(arrays["points"])}


def memory(hair: Path, folder: Path) -> dict:
    """The peak of numpy's memory during ``render --lod auto`` in a fresh process, and the mesh's."""
    child = subprocess.run([sys.executable, "-c", MEMORY_CHILD, str(hair),
                            str(folder / "memory.png")], capture_output=True, text=True,
                           check=True)
    return json.loads(child.stdout.strip().splitlines()[-1])


def bench_memory(n_strands=50_000, n_points=25) -> dict:
    """Only the memory part of :func:`bench`."""
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        hair, _, _ = make_files(folder, n_strands, n_points)
        result = memory(hair, folder)
    return {"n_strands": n_strands, "points_per_strand": n_points, "memory": result,
            "peak_over_mesh": result["peak_traced_bytes"] / result["tube_mesh_bytes"]}


def bench(n_strands=50_000, n_points=25, rounds=2) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        hair, vtp, radius = make_files(folder, n_strands, n_points)
        times = {"hairvtk": [], "pyvista": []}
        run_hairvtk(hair, folder / "warm.png")  # imports, EGL, shaders for both
        for _ in range(rounds):
            times["pyvista"].append(run_pyvista(vtp, folder / "pyvista.png", radius))
            times["hairvtk"].append(run_hairvtk(hair, folder / "hairvtk.png"))
        speed = load_speed(hair)
        peak = memory(hair, folder)
    best = {k: min(v) for k, v in times.items()}
    return {"n_strands": n_strands, "points_per_strand": n_points, "rounds": rounds,
            "times_s": times, "best_s": best, "speedup": best["pyvista"] / best["hairvtk"],
            "load": speed, "memory": peak,
            "peak_over_mesh": peak["peak_traced_bytes"] / peak["tube_mesh_bytes"]}


def memory_line(result: dict) -> str:
    memory = result["memory"]
    return (f"- Peak memory numpy allocated during `render --lod auto` (tracemalloc, a fresh "
            f"process): {memory['peak_traced_bytes'] / 2**20:.0f} MiB, "
            f"{result['peak_over_mesh']:.2f}x the tube mesh's arrays "
            f"({memory['tube_mesh_bytes'] / 2**20:.0f} MiB, {memory['tube_mesh_points']:,} points); "
            f"target under 2x ({'met' if result['peak_over_mesh'] < 2 else 'not met'}).")


def markdown(result: dict) -> str:
    load = result["load"]
    return "\n".join([
        f"## Hair files: a {result['n_strands']:,}-strand file of {result['points_per_strand']} "
        f"points per strand",
        "",
        f"Measured by `scripts/bench_files.py`: a grown groom's strands written once as `.hair` "
        f"and as `.vtp` ({result['n_strands'] * result['points_per_strand']:,} points); in one "
        f"process, taking turns, best of {result['rounds']}: `hairvtk render FILE.hair --lod auto` "
        f"end to end (`hairvtk.cli.main`) against `pv.read(FILE.vtp).tube(radius, n_sides=8)` with "
        f"an off-screen render and PNG, both at {WINDOW[0]}x{WINDOW[1]}.",
        "",
        "| what | time (s) | |",
        "|---|---:|---:|",
        f"| pyvista: `pv.read` + `.tube(n_sides=8)` + render | {result['best_s']['pyvista']:.2f} "
        f"| 1x |",
        f"| hairvtk: `render FILE --lod auto` | {result['best_s']['hairvtk']:.2f} | "
        f"{result['speedup']:.1f}x faster |",
        "",
        f"- Target at least 4x: {result['speedup']:.1f}x "
        f"({'met' if result['speedup'] >= 4 else 'not met'}).",
        f"- Reading the `.hair` file ({load['bytes'] / 1e6:.1f} MB, {load['n_points']:,} points): "
        f"{1e3 * load['read_s']:.1f} ms, {load['read_gb_s']:.2f} GB/s, "
        f"{load['ratio_to_fromfile']:.2f}x the time of `np.fromfile` of its bytes "
        f"({1e3 * load['fromfile_s']:.1f} ms).",
        memory_line(result),
        "",
    ])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--strands", type=int, default=50_000)
    parser.add_argument("--points", type=int, default=25)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--json", default=None)
    parser.add_argument("--memory-only", action="store_true",
                        help="only the peak memory of render --lod auto (no timings)")
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        if args.memory_only:
            result = bench_memory(args.strands, args.points)
        else:
            result = bench(args.strands, args.points, args.rounds)
    result["markdown"] = memory_line(result) if args.memory_only else markdown(result)
    print(result["markdown"])
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
