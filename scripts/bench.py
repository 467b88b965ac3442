"""Every hairvtk benchmark in one run: prints tables, writes JSON and docs/benchmarks.md.

    python scripts/bench.py [--quick] [--json bench.json] [--markdown docs/benchmarks.md]

Sections (each measured in this run, ratios against a baseline run in the
same process, BLAS pinned to one thread):

1. NURBS evaluation against geomdl, splipy, scipy's NdBSpline and the memory-copy floor
   (``scripts/bench_nurbs.py``).
2. Growing the paper's 5,000-strand figure against the hand-written pyvista way
   (``scripts/bench_grow.py``).
3. The grow / mesh / render split of that figure, and the render against VTK
   rendering a plain mesh of the same triangle count (our overhead on top of VTK).
4. Scaling over 1k, 10k, 100k strands: time and peak memory against the final
   mesh's arrays (each size in a fresh process).
5. Level of detail (``scripts/bench_lod.py``), if present.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def load_script(name):
    """Import ``scripts/<name>.py`` as a module (None if it does not exist)."""
    path = HERE / f"{name}.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SCALE_CHILD = r"""
import json, sys, time, tracemalloc
from hairvtk import grow, estimate_bytes
from hairvtk.presets import load_preset
clusters, trace = int(sys.argv[1]), sys.argv[2] == "memory"
params = load_preset("fig13", clusters=clusters)
grow(load_preset("fig13", clusters=2, strands_per_cluster=5)).surface  # warm imports (pyvista too)
if trace:  # tracemalloc slows numpy's many allocations: memory and time are separate runs
    tracemalloc.start()
t0 = time.perf_counter()
groom = grow(params)
t1 = time.perf_counter()
mesh = groom.surface
t2 = time.perf_counter()
peak = tracemalloc.get_traced_memory()[1] if trace else None
cells = mesh.GetPolys().GetConnectivityArray()
final = mesh.points.nbytes + sum(mesh.point_data[k].nbytes for k in mesh.point_data.keys())
final += cells.GetNumberOfValues() * cells.GetDataTypeSize()
print(json.dumps({"n_strands": groom.n_strands, "grow_s": t1 - t0, "mesh_s": t2 - t1,
                  "estimate_bytes": estimate_bytes(params), "final_mesh_bytes": final,
                  "peak_traced_bytes": peak, "points_dtype": str(mesh.points.dtype),
                  "connectivity_bits": 8 * cells.GetDataTypeSize()}))
"""


def _child(clusters, mode):
    out = subprocess.run([sys.executable, "-c", SCALE_CHILD, str(clusters), mode], capture_output=True,
                         text=True, check=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    return json.loads(out.stdout.strip().splitlines()[-1])


def scaling(sizes):
    """Grow + mesh at several sizes, each in fresh processes: one timed, one for peak memory."""
    rows = []
    for clusters in sizes:
        row = _child(clusters, "time")
        row["peak_traced_bytes"] = _child(clusters, "memory")["peak_traced_bytes"]
        row["peak_over_final"] = row["peak_traced_bytes"] / row["final_mesh_bytes"]
        rows.append(row)
        print(f"  {row['n_strands']:>7} strands: grow {row['grow_s']:.3f} s, mesh {row['mesh_s']:.3f} s, "
              f"final mesh {row['final_mesh_bytes'] / 2**20:.0f} MiB, peak {row['peak_over_final']:.2f}x of it")
    for a, b in zip(rows, rows[1:]):
        ratio = (b["grow_s"] + b["mesh_s"]) / (a["grow_s"] + a["mesh_s"])
        print(f"  {a['n_strands']} -> {b['n_strands']}: {ratio:.1f}x the time "
              f"for {b['n_strands'] / a['n_strands']:.0f}x the strands")
        b["time_ratio_to_previous"] = ratio
    return rows


def render_split(window_size=(1024, 768)):
    """Grow / mesh / render of the paper's figure, and a plain VTK mesh of equal triangles."""
    import numpy as np
    import pyvista as pv

    from hairvtk import grow
    from hairvtk.presets import load_preset
    from hairvtk.view import render

    params = load_preset("fig13")
    t0 = time.perf_counter()
    groom = grow(params)
    t1 = time.perf_counter()
    mesh = groom.surface
    t2 = time.perf_counter()
    render(groom, window_size=window_size)
    t3 = time.perf_counter()
    n_triangles = 2 * mesh.n_cells
    side = int(np.ceil(np.sqrt(n_triangles / 2))) + 1
    plain = pv.Plane(i_resolution=side - 1, j_resolution=side - 1).triangulate()
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"
    t4 = time.perf_counter()
    plotter = pv.Plotter(off_screen=True, window_size=window_size)
    plotter.add_mesh(plain, color="tan")
    plotter.screenshot(return_img=True)
    plotter.close()
    t5 = time.perf_counter()
    row = {"n_strands": groom.n_strands, "triangles": n_triangles, "grow_s": t1 - t0,
           "mesh_s": t2 - t1, "render_s": t3 - t2, "plain_vtk_render_s": t5 - t4,
           "plain_triangles": plain.n_cells, "render_overhead": (t3 - t2) / (t5 - t4)}
    print(f"  grow {row['grow_s']:.3f} s, mesh {row['mesh_s']:.3f} s, render {row['render_s']:.3f} s "
          f"({n_triangles} triangles); plain VTK mesh of {plain.n_cells} triangles: "
          f"{row['plain_vtk_render_s']:.3f} s -> overhead {row['render_overhead']:.2f}x")
    return row


def markdown(results):
    lines = ["# hairvtk benchmarks", "",
             "Measured by `scripts/bench.py` on this project's machines (2 cores, no GPU, Mesa "
             "llvmpipe), BLAS pinned to one thread. Ratios are against baselines run in the same "
             "process; absolute times drift on these shared machines.", ""]
    nurbs = results.get("nurbs")
    if nurbs:
        lines += ["## NURBS evaluation (1,000 strand surfaces, 11 x 9 nets, 20 x 20 grid)", ""]
        lines += nurbs.get("markdown", ["(see scripts/bench_nurbs.py)"]) if isinstance(nurbs, dict) else []
        lines.append("")
    g = results.get("grow")
    if g:
        lines += ["## Growing the paper's 5,000-strand figure", "",
                  "| | time |", "|---|---|",
                  f"| hairvtk grow (arrays) | {g['hairvtk_grow_s'] * 1e3:.1f} ms |",
                  f"| hairvtk grow + PolyData | {g['hairvtk_grow_and_mesh_s'] * 1e3:.1f} ms |",
                  f"| pyvista Spline + tube per strand, merge | {g['pyvista_spline_tube_merge_s'] * 1e3:.0f} ms |",
                  f"| **speedup** | **{g['speedup']:.0f}x** |", ""]
    r = results.get("render")
    if r:
        lines += ["## Grow / mesh / render (Figure 13, 1024 x 768)", "",
                  "| grow | mesh | render | plain VTK mesh, same triangles | overhead |",
                  "|---|---|---|---|---|",
                  f"| {r['grow_s']:.3f} s | {r['mesh_s']:.3f} s | {r['render_s']:.3f} s | "
                  f"{r['plain_vtk_render_s']:.3f} s ({r['plain_triangles']} triangles) | "
                  f"{r['render_overhead']:.2f}x |", ""]
    s = results.get("scaling")
    if s:
        lines += ["## Scaling (each size in a fresh process)", "",
                  "| strands | grow | mesh | final mesh | peak / final | time vs previous |",
                  "|---|---|---|---|---|---|"]
        for row in s:
            ratio = row.get("time_ratio_to_previous")
            lines.append(f"| {row['n_strands']} | {row['grow_s']:.3f} s | {row['mesh_s']:.3f} s | "
                         f"{row['final_mesh_bytes'] / 2**20:.0f} MiB | {row['peak_over_final']:.2f}x | "
                         f"{'' if ratio is None else f'{ratio:.1f}x'} |")
        lines.append("")
    lod = results.get("lod")
    if lod and isinstance(lod, dict) and lod.get("markdown"):
        lines += ["## Level of detail", ""] + lod["markdown"] + [""]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the 100k-strand sizes")
    parser.add_argument("--json", default=str(ROOT / "docs" / "benchmarks.json"))
    parser.add_argument("--markdown", default=str(ROOT / "docs" / "benchmarks.md"))
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    from hairvtk.io import write_text_atomic

    results = {}
    with threadpool_limits(1):
        for key, name in (("nurbs", "bench_nurbs"), ("grow", "bench_grow")):
            module = load_script(name)
            if module is not None:
                print(f"\n== {name} ==")
                results[key] = module.main([])
        print("\n== grow / mesh / render ==")
        results["render"] = render_split()
        print("\n== scaling ==")
        results["scaling"] = scaling([20, 200] if args.quick else [20, 200, 2000])
        lod = load_script("bench_lod")
        if lod is not None and not args.quick:
            print("\n== level of detail ==")
            results["lod"] = lod.main([])
    write_text_atomic(args.json, json.dumps(results, indent=2, default=str) + "\n")
    write_text_atomic(args.markdown, markdown(results))
    print(f"\nwrote {args.json} and {args.markdown}")
    return results


if __name__ == "__main__":
    main()
