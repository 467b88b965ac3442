"""Real hair files: rendering a 50,000-strand file, against what a pyvista user does today.

    python scripts/bench_files.py [--strands 50000] [--points 25] [--widths 1 5 10 15] [--rounds 2]
                                  [--json out.json]
    python scripts/bench_files.py --memory-only   # the peak memory alone (no timings)
    python scripts/bench_files.py --before [--widths 1 15]   # also at 20 samples along
    python scripts/bench_files.py --file FILE.hair [--rounds 2]   # a file of your own, --before
    python scripts/bench_files.py --write-file FILE.hair [--widths 15]   # write the groom's file

For each strand width (the median projected width in pixels of the strands
in the default camera at 1024 x 768), a groom of ``--strands`` strands of
``--points`` points each (1.25 million points by default, the size of the
large public ``.hair`` models) is grown at the thickness that gives that
width and written once as ``.hair`` and, the same polylines, as ``.vtp``.
Then, in this process, taking turns, best of ``--rounds``:

* **hairvtk**: ``hairvtk render FILE.hair --lod auto -o out.png`` and the
  same with ``--lod lines``, end to end (``hairvtk.cli.main``: read, groom,
  level-of-detail mesh, off-screen render, PNG);
* **pyvista**: ``pv.read(FILE.vtp).tube(radius=r, n_sides=8)`` (``r`` the
  file's radius, untapered), an off-screen plotter at the same size, a
  screenshot to PNG.

Peak memory: each of the three run once more in a fresh child process
(imports, one render, the PNG), which reports its own peak resident set size
(``VmHWM`` of ``/proc/self/status``; ``ru_maxrss`` would also count this
process's size at the fork): everything the child touched,
VTK's buffers and llvmpipe's binned triangles included, the shared
libraries' pages too). Also measured: reading the ``.hair`` file against
``np.fromfile`` of its bytes (memory speed).

``--before`` adds, taking turns with the others, the same two renders with
``--samples-along 20``: the path every file took before a file was drawn at
its own detail (issue 30: one sample along per point of its longest
strand), so the ratio of the two is measured in one process. ``--file``
times ``auto`` and ``lines`` on a file of your own, both ways (no pyvista);
``--write-file`` writes the ``.hair`` file of the first of ``--widths``.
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
WIDTHS = (1.0, 5.0, 10.0, 15.0)

MEMORY_CHILD = r"""
import json, sys, time
start = time.perf_counter()
what, path, out, radius = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
extra = sys.argv[5:]
if what == "pyvista":
    import pyvista as pv
    from hairvtk.io import save_png
    from hairvtk.view.options import render_window_env
    tubes = pv.read(path).tube(radius=radius, n_sides=8)
    with render_window_env():
        pl = pv.Plotter(off_screen=True, window_size=(1024, 768))
        pl.add_mesh(tubes, color="saddlebrown")
        image = pl.screenshot(return_img=True)
        pl.close()
    save_png(out, image)
else:
    from hairvtk.cli import main
    status = main(["render", path, "--lod", what, "-o", out, "--window-size", "1024", "768",
                   *extra])
    assert status == 0
# VmHWM: this process's own peak (ru_maxrss would also count the parent's size at the fork)
hwm = next(int(line.split()[1]) for line in open("/proc/self/status") if line.startswith("VmHWM"))
print(json.dumps({"max_rss_bytes": hwm * 1024, "fresh_process_s": time.perf_counter() - start}))
"""


def make_files(folder: Path, n_strands: int, n_points: int, width_px: float = 1.0):
    """A grown groom's strands (``n_points`` ring centres each), ``width_px`` pixels wide (the
    median in the default camera at :data:`WINDOW`), as ``.hair`` and ``.vtp``.

    Returns the two paths, the radius (thickness) and the measured median width.
    """
    from hairvtk import grow
    from hairvtk.io.convert import curves_of_groom, save_curves
    from hairvtk.mesh.lod_plan import line_width
    from hairvtk.view.camera import resolve_camera

    clusters = max(1, n_strands // 50)

    def grown(thickness):
        return grow(base="sphere", clusters=clusters, strands_per_cluster=n_strands // clusters,
                    parts=n_points - 1, length_range=12.0, rest_angle_range=30.0,
                    thickness=thickness, seed=3, tessellate=False)

    def width(groom):
        return line_width(groom, WINDOW, resolve_camera(groom, None, WINDOW))

    thickness = width_px / width(grown(4.0)) * 4.0  # projected width goes with the radius
    groom = grown(thickness)
    hair = curves_of_groom(groom)
    tag = f"{width_px:g}px"
    return (save_curves(hair, folder / f"groom-{tag}.hair"),
            save_curves(hair, folder / f"groom-{tag}.vtp"), thickness, width(groom))


#: The renders: ``name: (lod, extra options)``; ``BEFORE``'s are those of ``--before``.
HAIRVTK = {"auto": ("auto", ()), "lines": ("lines", ())}
BEFORE = {"auto, 20 along": ("auto", ("--samples-along", "20")),
          "lines, 20 along": ("lines", ("--samples-along", "20"))}


def run_hairvtk(path: Path, out: Path, lod: str = "auto", extra=()) -> float:
    from hairvtk.cli import main

    start = time.perf_counter()
    status = main(["render", str(path), "--lod", lod, "-o", str(out), "--window-size",
                   str(WINDOW[0]), str(WINDOW[1]), *extra])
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


def peak_memory(what: str, path: Path, out: Path, radius: float, extra=()) -> dict:
    """Peak RSS of a fresh process that renders once (``what``: auto, lines or pyvista)."""
    child = subprocess.run([sys.executable, "-c", MEMORY_CHILD, what, str(path), str(out),
                            str(radius), *extra], capture_output=True, text=True, check=True)
    return json.loads(child.stdout.strip().splitlines()[-1])


RUNS = ("pyvista", "auto", "lines")


def time_renders(hair, folder, rounds, renders) -> dict:
    """Best-of-``rounds`` lists of seconds of each of ``renders`` on ``hair``, taking turns."""
    times = {name: [] for name in renders}
    for _ in range(rounds):
        for name, (lod, extra) in renders.items():
            times[name].append(run_hairvtk(hair, folder / "out.png", lod, extra))
    return times


def bench_width(folder: Path, n_strands, n_points, width_px, rounds, *, timings=True,
                before=False) -> dict:
    hair, vtp, radius, measured = make_files(folder, n_strands, n_points, width_px)
    renders = {**HAIRVTK, **(BEFORE if before else {})}
    times = {name: [] for name in ("pyvista", *renders)}
    if timings:
        run_hairvtk(hair, folder / "warm.png")  # imports, EGL, shaders for both
        for _ in range(rounds):
            times["pyvista"].append(run_pyvista(vtp, folder / "pyvista.png", radius))
            for name, values in time_renders(hair, folder, 1, renders).items():
                times[name] += values
    memory = {"pyvista": peak_memory("pyvista", vtp, folder / "memory.png", radius)}
    memory.update({name: peak_memory(lod, hair, folder / "memory.png", radius, extra)
                   for name, (lod, extra) in renders.items()})
    result = {"width_px": width_px, "measured_width_px": measured, "radius": radius,
              "times_s": times, "memory": memory}
    if timings:
        best = {name: min(values) for name, values in times.items()}
        result.update(best_s=best, speedup={name: best["pyvista"] / best[name]
                                            for name in ("auto", "lines")})
        if before:
            result["against_before"] = {name: best[name] / best[f"{name}, 20 along"]
                                        for name in HAIRVTK}
    return result


def bench(n_strands=50_000, n_points=25, rounds=2, widths=WIDTHS, *, timings=True,
          before=False) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        rows = [bench_width(folder, n_strands, n_points, w, rounds, timings=timings,
                            before=before) for w in widths]
        speed = load_speed(folder / f"groom-{widths[0]:g}px.hair")
    return {"n_strands": n_strands, "points_per_strand": n_points, "rounds": rounds,
            "window": WINDOW, "widths": rows, "load": speed}


def bench_file(path: Path, rounds=2) -> dict:
    """``auto`` and ``lines`` on ``path`` at its own detail and at 20 samples along."""
    from hairvtk import load

    groom = load(path, keep_points=False)
    renders = {**HAIRVTK, **BEFORE}
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        run_hairvtk(path, folder / "warm.png")
        times = time_renders(path, folder, rounds, renders)
        memory = {name: peak_memory(lod, path, folder / "memory.png", 0.0, extra)
                  for name, (lod, extra) in renders.items()}
    best = {name: min(values) for name, values in times.items()}
    return {"file": str(path), "n_strands": groom.n_strands,
            "points": int(groom.strands.counts.max()), "samples_along": groom.samples_along,
            "rounds": rounds, "window": WINDOW, "times_s": times, "best_s": best,
            "memory": memory, "against_before": {name: best[name] / best[f"{name}, 20 along"]
                                                 for name in HAIRVTK}}


def file_markdown(result: dict) -> str:
    mib = 2**20
    b, m = result["best_s"], result["memory"]
    lines = [f"## `{Path(result['file']).name}`: {result['n_strands']:,} strands, up to "
             f"{result['points']} points, {result['samples_along']} samples along",
             "",
             f"`hairvtk render FILE --lod auto|lines` at {WINDOW[0]}x{WINDOW[1]}, best of "
             f"{result['rounds']}, taking turns with `--samples-along 20` (before issue 30); "
             f"peak RSS of a fresh process.",
             "",
             "| level | own detail (s) | 20 along (s) | own / 20 | peak RSS own / 20 (MiB) |",
             "|---|---:|---:|---:|---:|"]
    for name in HAIRVTK:
        old = f"{name}, 20 along"
        lines.append(f"| `{name}` | {b[name]:.2f} | {b[old]:.2f} | "
                     f"{result['against_before'][name]:.2f}x | "
                     f"{m[name]['max_rss_bytes'] / mib:.0f} / "
                     f"{m[old]['max_rss_bytes'] / mib:.0f} |")
    return "\n".join(lines + [""])


def markdown(result: dict) -> str:
    load = result["load"]
    timed = "best_s" in result["widths"][0]
    mib = 2**20
    lines = [
        f"## Hair files: a {result['n_strands']:,}-strand file of {result['points_per_strand']} "
        f"points per strand",
        "",
        f"Measured by `scripts/bench_files.py`: a grown groom's strands written once as `.hair` "
        f"and as `.vtp` ({result['n_strands'] * result['points_per_strand']:,} points) at each "
        f"strand width (the median projected width in the default camera); in one process, "
        f"taking turns, best of {result['rounds']}: `hairvtk render FILE.hair --lod auto` and "
        f"`--lod lines` end to end (`hairvtk.cli.main`) against "
        f"`pv.read(FILE.vtp).tube(radius, n_sides=8)` with an off-screen render and PNG, all at "
        f"{WINDOW[0]}x{WINDOW[1]}. Peak memory: the peak resident set size "
        f"(`VmHWM`) of a fresh child process rendering once (imports, EGL, VTK's buffers and "
        f"llvmpipe's binned triangles included).",
        "",
    ]
    if timed:
        lines += ["| width (px) | pyvista tubes (s) | `--lod auto` (s) | auto vs pyvista | "
                  "`--lod lines` (s) | lines vs pyvista | peak RSS pyvista / auto / lines (MiB) |",
                  "|---:|---:|---:|---:|---:|---:|---:|"]
        for row in result["widths"]:
            b, sp, m = row["best_s"], row["speedup"], row["memory"]
            lines.append(
                f"| {row['measured_width_px']:.1f} | {b['pyvista']:.2f} | {b['auto']:.2f} | "
                f"{sp['auto']:.1f}x | {b['lines']:.2f} | {sp['lines']:.1f}x | "
                + " / ".join(f"{m[n]['max_rss_bytes'] / mib:.0f}" for n in RUNS) + " |")
    else:
        lines += ["| width (px) | peak RSS pyvista / auto / lines (MiB) |", "|---:|---:|"]
        for row in result["widths"]:
            m = row["memory"]
            lines.append(f"| {row['measured_width_px']:.1f} | "
                         + " / ".join(f"{m[n]['max_rss_bytes'] / mib:.0f}" for n in RUNS) + " |")
    if "against_before" in result["widths"][0]:
        lines += ["", "Against the same file at `--samples-along 20` (before issue 30), in the "
                      "same rounds:", "",
                  "| width (px) | `auto` (s) | at 20 along (s) | ratio | `lines` (s) | at 20 along "
                  "(s) | ratio | peak RSS auto / at 20 (MiB) |",
                  "|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for row in result["widths"]:
            b, r, m = row["best_s"], row["against_before"], row["memory"]
            lines.append(
                f"| {row['measured_width_px']:.1f} | {b['auto']:.2f} | {b['auto, 20 along']:.2f} | "
                f"{r['auto']:.2f}x | {b['lines']:.2f} | {b['lines, 20 along']:.2f} | "
                f"{r['lines']:.2f}x | {m['auto']['max_rss_bytes'] / mib:.0f} / "
                f"{m['auto, 20 along']['max_rss_bytes'] / mib:.0f} |")
    lines += [
        "",
        f"- Reading the `.hair` file ({load['bytes'] / 1e6:.1f} MB, {load['n_points']:,} points): "
        f"{1e3 * load['read_s']:.1f} ms, {load['read_gb_s']:.2f} GB/s, "
        f"{load['ratio_to_fromfile']:.2f}x the time of `np.fromfile` of its bytes "
        f"({1e3 * load['fromfile_s']:.1f} ms).",
        "",
    ]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--strands", type=int, default=50_000)
    parser.add_argument("--points", type=int, default=25)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--widths", type=float, nargs="+", default=list(WIDTHS))
    parser.add_argument("--json", default=None)
    parser.add_argument("--memory-only", action="store_true",
                        help="only the peak memory of each way (no timings)")
    parser.add_argument("--before", action="store_true",
                        help="also render with --samples-along 20 (before issue 30), in turn")
    parser.add_argument("--file", default=None,
                        help="time auto and lines on this file, own detail and 20 along")
    parser.add_argument("--write-file", default=None, metavar="FILE.hair",
                        help="write the .hair file of the first width and exit")
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    if args.write_file:
        import shutil

        with tempfile.TemporaryDirectory() as folder:
            hair, _, radius, width = make_files(Path(folder), args.strands, args.points,
                                                args.widths[0])
            shutil.move(hair, args.write_file)
        print(f"wrote {args.write_file} ({args.strands:,} strands of {args.points} points, "
              f"radius {radius:.4g}, {width:.1f} px wide)")
        return None

    with threadpool_limits(limits=1, user_api="blas"):
        if args.file:
            result = bench_file(Path(args.file), args.rounds)
        else:
            result = bench(args.strands, args.points, args.rounds, tuple(args.widths),
                           timings=not args.memory_only, before=args.before)
    result["markdown"] = file_markdown(result) if args.file else markdown(result)
    print(result["markdown"])
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
