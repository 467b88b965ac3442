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
4. Scaling over 1k, 10k, 100k strands: time (one process, the sizes taking turns)
   and peak memory against the final mesh's arrays (a fresh process per size).
5. Level of detail (``scripts/bench_lod.py``), if present.
   Hair shading against Phong (``scripts/bench_shading.py``), if present.
   Grooming: children from guides against paper strands, a modifier stack against the
   tessellation it feeds (``scripts/bench_groom.py``), if present.
   Fixed-order sums (the same bits on every machine) against the BLAS products they
   replaced, on Figure 13's grow and the five-modifier stack (``scripts/bench_determinism.py``).
   Hair files (``scripts/bench_files.py``) and OBJ export against VTK's writer
   (``scripts/bench_export.py``), if present.
6. Sweeps on Dask against the same sweep run serially (``scripts/bench_sweep.py``), if present.
7. The interactive window: frames per second while the camera moves and still, regrow
   latency, against the window without its moving level of detail (``scripts/bench_window.py``).
8. Path-traced hair: Mitsuba 3's variants against VTK on Figure 13 and a straight.hair,
   and Blender Cycles where a Python with ``bpy`` is given in ``HAIRVTK_BPY_PYTHON``
   (``scripts/bench_pbr.py``), if present and not ``--quick``.
9. Hair that moves: the dynamics against PyElastica on the same strands, 1,000 guides
   against real time, the live window (``scripts/bench_dynamics.py``), if present.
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


MEMORY_CHILD = r"""
import json, sys, tracemalloc
from hairvtk import grow, estimate_bytes
from hairvtk.groom.presets import load_preset
clusters = int(sys.argv[1])
params = load_preset("fig13", clusters=clusters)
grow(load_preset("fig13", clusters=2, strands_per_cluster=5)).surface  # warm imports (pyvista too)
tracemalloc.start()  # it slows numpy's many allocations: memory and time are separate runs
groom = grow(params)
mesh = groom.surface
peak = tracemalloc.get_traced_memory()[1]
cells = mesh.GetStrips().GetConnectivityArray()
final = mesh.points.nbytes + sum(mesh.point_data[k].nbytes for k in mesh.point_data.keys())
final += cells.GetNumberOfValues() * cells.GetDataTypeSize()
print(json.dumps({"n_strands": groom.n_strands, "estimate_bytes": estimate_bytes(params),
                  "final_mesh_bytes": final, "peak_traced_bytes": peak,
                  "points_dtype": str(mesh.points.dtype),
                  "connectivity_bits": 8 * cells.GetDataTypeSize()}))
"""

TIME_CHILD = r"""
import gc, json, sys, time
from threadpoolctl import threadpool_limits
from hairvtk import grow
from hairvtk.groom.presets import load_preset
sizes, rounds = [int(a) for a in sys.argv[1].split(",")], int(sys.argv[2])
times = {c: [] for c in sizes}
with threadpool_limits(1):
    grow(load_preset("fig13", clusters=2, strands_per_cluster=5)).surface  # warm imports
    for _ in range(rounds):  # the sizes take turns, so drift hits them alike
        for c in sizes:
            params = load_preset("fig13", clusters=c)
            t0 = time.perf_counter()
            groom = grow(params)
            t1 = time.perf_counter()
            groom.surface
            t2 = time.perf_counter()
            times[c].append((t1 - t0, t2 - t1, groom.n_strands))
            del groom
            gc.collect()
print(json.dumps({str(c): v for c, v in times.items()}))
"""


def _run(child, *args):
    out = subprocess.run([sys.executable, "-c", child, *map(str, args)], capture_output=True,
                         text=True, check=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    return json.loads(out.stdout.strip().splitlines()[-1])


def scaling(sizes, rounds=5):
    """Grow + mesh at several sizes: time in one process, the sizes taking turns (best of
    ``rounds``, and the first round, the first touch of the memory, on its own); peak
    memory in a fresh process per size."""
    times = _run(TIME_CHILD, ",".join(map(str, sizes)), rounds)
    rows = []
    for clusters in sizes:
        runs = times[str(clusters)]
        grow_s, mesh_s, n = min(runs, key=lambda r: r[0] + r[1])
        row = {"n_strands": n, "grow_s": grow_s, "mesh_s": mesh_s,
               "first_round_s": runs[0][0] + runs[0][1],
               "rounds_s": [g + m for g, m, _ in runs], **_run(MEMORY_CHILD, clusters)}
        row["peak_over_final"] = row["peak_traced_bytes"] / row["final_mesh_bytes"]
        rows.append(row)
        print(f"  {n:>7} strands: grow {grow_s:.3f} s, mesh {mesh_s:.3f} s (best of {rounds}; "
              f"first round {row['first_round_s']:.3f} s), final mesh "
              f"{row['final_mesh_bytes'] / 2**20:.0f} MiB, "
              f"peak {row['peak_over_final']:.2f}x of it")
    for a, b in zip(rows, rows[1:]):
        ratio = (b["grow_s"] + b["mesh_s"]) / (a["grow_s"] + a["mesh_s"])
        first = b["first_round_s"] / a["first_round_s"]
        print(f"  {a['n_strands']} -> {b['n_strands']}: {ratio:.1f}x the time (first rounds: "
              f"{first:.1f}x) for {b['n_strands'] / a['n_strands']:.0f}x the strands")
        b["time_ratio_to_previous"] = ratio
        b["first_round_ratio_to_previous"] = first
    return rows


def render_split(window_size=(1024, 768)):
    """Grow / mesh / render of the paper's figure, and a plain VTK mesh of equal triangles."""
    import numpy as np
    import pyvista as pv

    from hairvtk import grow
    from hairvtk.groom.presets import load_preset
    from hairvtk.view import render

    params = load_preset("fig13")
    t0 = time.perf_counter()
    groom = grow(params)
    t1 = time.perf_counter()
    mesh = groom.surface
    t2 = time.perf_counter()
    render(groom, window_size=window_size)
    t3 = time.perf_counter()
    strips = mesh.GetStrips()
    n_triangles = strips.GetNumberOfConnectivityIds() - 2 * strips.GetNumberOfCells()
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
    print(f"  grow {row['grow_s']:.3f} s, mesh {row['mesh_s']:.3f} s, render "
          f"{row['render_s']:.3f} s "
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
        if isinstance(nurbs, dict):
            lines += nurbs.get("markdown", ["(see scripts/bench_nurbs.py)"])
        lines.append("")
    g = results.get("grow")
    if g:
        lines += ["## Growing the paper's 5,000-strand figure", "",
                  "| | time |", "|---|---|",
                  f"| hairvtk grow (arrays) | {g['hairvtk_grow_s'] * 1e3:.1f} ms |",
                  f"| hairvtk grow + PolyData | {g['hairvtk_grow_and_mesh_s'] * 1e3:.1f} ms |",
                  "| pyvista Spline + tube per strand, merge | "
                  f"{g['pyvista_spline_tube_merge_s'] * 1e3:.0f} ms |",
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
        lines += ["## Scaling", "",
                  "Time: one process, the sizes taking turns, best of five rounds (the first "
                  "round, which also pays for this machine's first touch of fresh memory, "
                  "separately). Peak memory: a fresh process per size (tracemalloc).", "",
                  "| strands | grow | mesh | time vs previous | first round | first "
                  "round vs previous "
                  "| final mesh | peak / final |",
                  "|---|---|---|---|---|---|---|---|"]
        for row in s:
            ratio = row.get("time_ratio_to_previous")
            first = row.get("first_round_ratio_to_previous")
            lines.append(f"| {row['n_strands']} | {row['grow_s']:.3f} s | {row['mesh_s']:.3f} s | "
                         f"{'' if ratio is None else f'{ratio:.1f}x'} | "
                         f"{row['first_round_s']:.3f} s | "
                         f"{'' if first is None else f'{first:.1f}x'} | "
                         f"{row['final_mesh_bytes'] / 2**20:.0f} MiB | "
                         f"{row['peak_over_final']:.2f}x |")
        lines.append("")
    lod = results.get("lod")
    if lod and isinstance(lod, dict) and lod.get("markdown"):
        lines += ["## Level of detail", ""] + lod["markdown"] + [""]
    shading = results.get("shading")
    if shading and isinstance(shading, dict) and shading.get("markdown"):
        lines += ["## Hair shading", ""] + shading["markdown"] + [""]
    groom = results.get("groom")
    if groom and isinstance(groom, dict) and groom.get("markdown"):
        lines += ["## Grooming", ""] + groom["markdown"] + [""]
    files = results.get("files")
    determinism = results.get("determinism")
    if determinism and isinstance(determinism, dict) and determinism.get("markdown"):
        lines += ["## The same bits on every machine", ""] + determinism["markdown"] + [""]
    if files and isinstance(files, dict) and files.get("markdown"):
        lines += [files["markdown"]]
    export = results.get("export")
    if export and isinstance(export, dict) and export.get("markdown"):
        lines += (["## Exports: OBJ (Figure 14), .usdc, .abc, .blend", ""]
                  + export["markdown"] + [""])
    sweep = results.get("sweep")
    if sweep and isinstance(sweep, dict) and sweep.get("markdown"):
        lines += ["## Sweeps on Dask (32 grooms of 5,000 strands)", ""] + sweep["markdown"] + [""]
    window = results.get("window")
    if window and isinstance(window, dict) and window.get("markdown"):
        lines += ["## The interactive window", ""] + window["markdown"] + [""]
    pbr = results.get("pbr")
    if pbr and isinstance(pbr, dict) and pbr.get("markdown"):
        lines += ["## Path-traced hair (Mitsuba 3, Cycles)", ""] + pbr["markdown"] + [""]
    dynamics = results.get("dynamics")
    if dynamics and isinstance(dynamics, dict) and dynamics.get("markdown"):
        lines += ["## Hair that moves (against PyElastica)", ""] + dynamics["markdown"] + [""]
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
        shading = load_script("bench_shading")
        if shading is not None and not args.quick:
            print("\n== hair shading ==")
            results["shading"] = shading.main([])
        groom = load_script("bench_groom")
        if groom is not None and not args.quick:
            print("\n== grooming ==")
            results["groom"] = groom.main([])
        determinism = load_script("bench_determinism")
        if determinism is not None:
            print("\n== same bits on every machine: fixed-order sums against BLAS ==")
            results["determinism"] = determinism.main([])
        files = load_script("bench_files")
        if files is not None and not args.quick:
            print("\n== hair files ==")
            results["files"] = files.main([])
        export = load_script("bench_export")
        if export is not None and not args.quick:
            print("\n== exports: OBJ, .usdc, .abc, .blend ==")
            results["export"] = export.main([])
        sweep = load_script("bench_sweep")
        if sweep is not None:
            print("\n== sweeps on Dask ==")
            results["sweep"] = sweep.main(["--rounds", "1"] if args.quick else [])
        window = load_script("bench_window")
        if window is not None:
            print("\n== the interactive window ==")
            results["window"] = window.main(["--seconds", "2"] if args.quick else [])
        pbr = load_script("bench_pbr")
        if pbr is not None and not args.quick:
            print("\n== path-traced hair ==")
            bpy_python = os.environ.get("HAIRVTK_BPY_PYTHON")
            results["pbr"] = pbr.main(["--cycles-python", bpy_python] if bpy_python else [])
        dynamics = load_script("bench_dynamics")
        if dynamics is not None:
            print("\n== hair that moves ==")
            results["dynamics"] = dynamics.main(["--elastica-seconds", "0.02"] if args.quick
                                                else [])
    write_text_atomic(args.json, json.dumps(results, indent=2, default=str) + "\n")
    write_text_atomic(args.markdown, markdown(results))
    print(f"\nwrote {args.json} and {args.markdown}")
    return results


if __name__ == "__main__":
    main()
