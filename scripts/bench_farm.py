"""Frames and chunks on Dask: path-traced frames on 2 workers against 1, killed worker, composite.

    python scripts/bench_farm.py [--frames 24] [--spp 16] [--size 320 240] [--rounds 1]
        [--parts composite frames killed film film-render memory file] [--film-count N ...]
        [--film-chunk N] [--film-stacks NAME ...] [--memory-count N] [--file-count N]
        [--file-chunks K] [--json FILE]

- **Frames.** ``--frames`` frames of a simulated Figure 13 (5,000 strands on
  the sphere, wind), path-traced by Mitsuba at ``--size`` and ``--spp``
  through :func:`hairvtk.sweep.farm.render_animation`, on a LocalCluster of 2
  single-threaded workers and of 1, in turn for ``--rounds`` rounds, in this
  script (the machine's load cancels in the ratio); the best of each. Both
  clusters are warm (a two-frame job first).
- **Killed worker.** The same frames into a fresh folder on 2 workers; once
  half the frames are written one worker process is killed (SIGKILL). Every
  frame must be there at the end, each equal to the clean run's.
- **Film scale.** ``hairvtk export fig13`` of 25,000 guides (250 clusters of
  100, 15 parts: 16 points a strand) with ``interpolate`` (``--film-count``
  children, 2,500,000 and 9,000,000 by default) and ``clump`` (16 points a
  strand), then with a ``curl`` after them (61 points a strand), written
  streamed (``--chunk``, ``--film-chunk`` strands a chunk) to ``.usdc`` and,
  for 2,500,000, to ``.abc``, each in a fresh process under
  ``/usr/bin/time -v``: grow plus write as wall time and peak memory (maximum
  resident set), or the memory guard's refusal, against the same stack with
  100,000 children written whole in the same run.
- **Film scale, drawn** (``--parts film-render``). The curled film groom of
  ``--film-render-count`` children (2,500,000), written streamed to
  ``.usdc``, then ``hairvtk render FILE --workers 2 --lod auto`` at 1024 x 768
  in a fresh process (each worker reads its half of the file, draws it in
  batches, the client composites): wall time, and the process tree's memory
  sampled every second (psutil: its largest process, and all of them), against
  the same for 100,000 children in the same run.
- **What a worker holds** (``--parts memory``, alone). A groom of
  ``--memory-count`` children (1,000,000) of Figure 13's 25,000 guides (16
  points a strand) with a clump, split into ``K`` = 1, 4 and 16 chunks as
  ``hairvtk render GROOM --workers`` splits it: the peak memory (tracemalloc)
  of making chunk ``K // 2`` of ``K`` (:meth:`GroomRecipe.span` with the
  shared sums, what a chunk's task does), as ratios to ``K = 1``; and the
  peak of the one task that makes the shared sums (a pass in chunks of
  ``n / 16``), and their bytes.
- **Composite.** Figure 13 at 640 x 480 (VTK, ``--lod auto`` and ``lines``)
  in 2 chunks composited by depth against the same groom in one chunk, and
  against the picture one process draws (``hairvtk render`` without
  ``--workers``: :func:`hairvtk.view.scene_view.still_picture`, SSAA when
  anti-aliased); the pixels differing by more than 2/255, with and without
  anti-aliasing, and the bytes each task receives against the bytes of its
  chunk's strands. ``--parts composite`` runs it alone.
- **A file's chunk** (``--parts file``). Figure 13's guides with
  ``--file-count`` children (1,000,000), written in chunks to ``.usdc`` and
  ``.abc`` (four prims or objects) and as one ``.npz`` and ``.hair``; then a
  worker's chunk ``k`` of ``--file-chunks`` (8), each in a fresh process: the
  worker as it was (the file read whole, its chunk kept,
  :func:`hairvtk.sweep.chunk_tasks.subset`) and as it is (its strands read
  alone, :func:`hairvtk.sweep.chunk_tasks.make_chunk`), then the chunk's spines
  made (what it draws from), as peak resident memory (the process's and its
  child reader's) over a process that imports the same and reads nothing;
  printed as a ratio, with the time.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import tempfile
import threading
import time
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")


def simulated(frames):
    from hairvtk import HairParams
    from hairvtk.groom.dynamics import simulate
    from hairvtk.groom.presets import load_preset

    params = load_preset("fig13")
    assert isinstance(params, HairParams)
    return simulate(params, seconds=(frames - 1) / 24.0, fps=24, wind=(300.0, 0.0, 0.0),
                    turbulence=0.5)


def frames_run(animation, job, client, folder):
    from hairvtk.sweep import farm

    start = time.perf_counter()
    report = farm.render_animation(animation, folder, job, client=client)
    return time.perf_counter() - start, report


def _cpu_seconds():
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _busy_threads():
    """Threads of this process with CPU time (user + system, in clock ticks)."""
    ticks = {}
    for task in os.listdir("/proc/self/task"):
        try:
            fields = Path(f"/proc/self/task/{task}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        ticks[task] = int(fields[11]) + int(fields[12])
    return ticks


class LoadWatch:
    """/proc/loadavg's 1-minute figure, sampled every second in a side thread."""

    def __init__(self):
        self.samples, self._stop = [], threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.wait(1.0):
            self.samples.append(float(Path("/proc/loadavg").read_text().split()[0]))

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=24)
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--size", type=int, nargs=2, default=(320, 240))
    parser.add_argument("--json", default=None)
    parser.add_argument("--parts", nargs="+", default=["composite", "frames", "killed"],
                        choices=["composite", "frames", "killed", "film", "film-render",
                                 "memory", "file"],
                        help="what to measure")
    parser.add_argument("--film-count", type=int, nargs="+", default=[2_500_000, 9_000_000],
                        help="children of the film-scale export (each against 100,000)")
    parser.add_argument("--film-render-count", type=int, default=2_500_000,
                        help="children of the film groom drawn on 2 workers (--parts film-render)")
    parser.add_argument("--film-chunk", type=int, default=500_000,
                        help="strands a chunk of the film-scale exports")
    parser.add_argument("--film-stacks", nargs="+", default=list(FILM_STACKS),
                        choices=list(FILM_STACKS), help="the film-scale stacks to run")
    parser.add_argument("--rounds", type=int, default=1,
                        help="rounds of the frames (2 workers and 1 in turn; the best of each)")
    parser.add_argument("--memory-count", type=int, default=1_000_000,
                        help="children of the groom whose chunks' memory is measured")
    parser.add_argument("--file-count", type=int, default=1_000_000,
                        help="strands of the file a worker reads its chunk of (--parts file)")
    parser.add_argument("--file-chunks", type=int, default=8,
                        help="chunks the file is split into (--parts file)")
    args = parser.parse_args()


    from hairvtk.sweep import farm

    out = {}
    if "film" in args.parts:
        out["film"] = film_part(args)
    if "composite" in args.parts:
        out["composite"] = composite_part()
    if "film-render" in args.parts:
        out["film-render"] = film_render_part(args)
    if "memory" in args.parts:
        out["memory"] = memory_part(args)
    if "file" in args.parts:
        out["file"] = file_part(args)
    if not {"frames", "killed"} & set(args.parts):
        if args.json:
            Path(args.json).write_text(json.dumps(out, indent=2) + "\n")
        return
    animation = simulated(args.frames)
    job = farm.make_job(animation.rest, engine="mitsuba", spp=args.spp,
                        window_size=tuple(args.size))
    work = Path(tempfile.mkdtemp(prefix="bench-farm-"))
    warm = simulated(2)
    if "frames" in args.parts or "killed" in args.parts:
        out["frames"] = frames_part(args, animation, job, warm, work)
    if "killed" in args.parts:
        out["killed"] = killed_part(args, animation, job, warm, work)
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2) + "\n")


#: The film-scale stacks after the 25,000 guides of 16 points: the clump keeps 16 points a
#: strand; a curl (a modifier on points along the curve) resamples to 4 points a span, 61.
FILM_STACKS = {"16 points": ("clump:tightness=0.8",),
               "61 points, curled": ("clump:tightness=0.8", "curl:radius=0.5,frequency=0.0005")}
#: Strands written to ``.abc`` too (the largest the issue names for Alembic).
FILM_ABC = 2_500_000


def film_export(count, stack, folder, options=(), suffix=".usdc"):
    """``hairvtk export`` of ``count`` children in a fresh process: seconds, peak RSS, bytes
    (or the guard's refusal)."""
    import re
    import subprocess
    import sys

    out = Path(folder) / f"film-{count}{suffix}"
    command = [sys.executable, "-m", "hairvtk", "export", "fig13", "--clusters", "250",
               "--strands-per-cluster", "100", "--parts", "15",
               "--modifier", f"interpolate:count={count}"]
    for modifier in stack:
        command += ["--modifier", modifier]
    command += [*options, "-o", str(out)]
    with LoadWatch() as load:
        start = time.perf_counter()
        done = subprocess.run(["/usr/bin/time", "-v", *command], capture_output=True, text=True)
        seconds = time.perf_counter() - start
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)[1]) * 1024
    row = {"count": count, "stack": list(stack), "options": list(options), "suffix": suffix,
           "seconds": seconds, "peak_rss": rss,
           "load": [min(load.samples, default=0), max(load.samples, default=0)]}
    if done.returncode:
        refused = [line for line in done.stderr.splitlines() if "hairvtk: error" in line]
        if not refused:
            raise SystemExit(f"film export of {count} failed: {done.stderr[-2000:]}")
        return {**row, "refused": refused[0]}
    row["file_bytes"] = out.stat().st_size
    out.unlink()
    return row


def film_part(args):
    folder = Path(tempfile.mkdtemp(prefix="bench-film-"))
    rows = {}
    for name in args.film_stacks:
        stack = FILM_STACKS[name]
        base = film_export(100_000, stack, folder, ["--chunk", "100000"])
        rows[name] = {"baseline": base, "runs": []}
        print(f"film, {name}: 100,000 children (one chunk) {base['seconds']:.1f} s, peak "
              f"{base['peak_rss'] / 2**30:.2f} GiB", flush=True)
        for count in args.film_count:
            for suffix in (".usdc", ".abc") if count <= FILM_ABC else (".usdc",):
                run = film_export(count, stack, folder, ["--chunk", str(args.film_chunk)],
                                  suffix)
                rows[name]["runs"].append(run)
                if "refused" in run:
                    print(f"film, {name}: {count:,} children refused in {run['seconds']:.1f} s: "
                          f"{run['refused']}", flush=True)
                    continue
                print(f"film, {name}: {count:,} children to {suffix} in chunks of "
                      f"{args.film_chunk:,}: {run['seconds']:.1f} s "
                      f"({run['seconds'] / base['seconds']:.1f}x the 100,000's, "
                      f"{run['seconds'] / base['seconds'] * 100_000 / count:.2f}x a strand), peak "
                      f"{run['peak_rss'] / 2**30:.2f} GiB (target 8 GB), file "
                      f"{run['file_bytes'] / 2**30:.2f} GiB; load "
                      f"{run['load'][0]:.1f}-{run['load'][1]:.1f}", flush=True)
    return rows


def tree_memory(command):
    """Run ``command``; ``(seconds, largest process's peak RSS, the tree's peak RSS, stdout)``,
    the tree (the command, its Dask workers, their readers) sampled every second."""
    import subprocess

    import psutil

    start = time.perf_counter()
    done = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    top = psutil.Process(done.pid)
    largest = total = 0
    while done.poll() is None:
        try:
            sizes = [p.memory_info().rss for p in [top, *top.children(recursive=True)]]
        except psutil.Error:
            sizes = []
        largest, total = max(largest, *sizes, 0), max(total, sum(sizes))
        time.sleep(1.0)
    out, err = done.communicate()
    if done.returncode:
        raise SystemExit(f"{' '.join(command)} failed: {err[-2000:]}")
    return time.perf_counter() - start, largest, total, out


def film_render_part(args):
    import sys

    folder = Path(tempfile.mkdtemp(prefix="bench-film-render-"))
    stack = FILM_STACKS["61 points, curled"]
    rows = {}
    for count in (100_000, args.film_render_count):
        path = folder / f"film-{count}.usdc"
        command = [sys.executable, "-m", "hairvtk", "export", "fig13", "--clusters", "250",
                   "--strands-per-cluster", "100", "--parts", "15",
                   "--modifier", f"interpolate:count={count}"]
        for modifier in stack:
            command += ["--modifier", modifier]
        tree_memory([*command, "--chunk", str(args.film_chunk), "-o", str(path)])
        with LoadWatch() as load:
            seconds, largest, total, _ = tree_memory(
                [sys.executable, "-m", "hairvtk", "render", str(path), "--workers", "2",
                 "--lod", "auto", "--window-size", "1024", "768",
                 "-o", str(folder / f"film-{count}.png")])
        rows[count] = {"seconds": seconds, "largest_rss": largest, "tree_rss": total,
                       "file_bytes": path.stat().st_size,
                       "load": [min(load.samples, default=0), max(load.samples, default=0)]}
        path.unlink()
        print(f"film render, {count:,} curled children (.usdc, 2 workers, auto, 1024 x 768): "
              f"{seconds:.1f} s, largest process {largest / 2**30:.2f} GiB, all "
              f"{total / 2**30:.2f} GiB; load {rows[count]['load'][0]:.1f}-"
              f"{rows[count]['load'][1]:.1f}", flush=True)
    base, film = rows[100_000], rows[args.film_render_count]
    print(f"film render against 100,000: {film['seconds'] / base['seconds']:.1f}x the time for "
          f"{args.film_render_count / 100_000:.0f}x the strands; largest process "
          f"{film['largest_rss'] / base['largest_rss']:.1f}x (pictures in {folder})", flush=True)
    return rows


def _peak(work):
    """``(result, peak bytes)`` of ``work()`` under tracemalloc (numpy's arrays included)."""
    import tracemalloc

    tracemalloc.start()
    try:
        result = work()
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def memory_part(args):
    import pickle

    from hairvtk.groom.presets import load_preset
    from hairvtk.sweep.composite import GroomRecipe

    params = load_preset("fig13").replace(
        clusters=250, strands_per_cluster=100, parts=15,
        modifiers=[{"type": "interpolate", "count": args.memory_count},
                   {"type": "clump", "tightness": 0.8}])
    recipe = GroomRecipe(params=params.to_dict())
    start = time.perf_counter()
    shared, shared_peak = _peak(lambda: recipe.shared(16))
    shared_seconds = time.perf_counter() - start
    shared_bytes = len(pickle.dumps(shared))
    recipe.span(0, args.memory_count, shared)  # warm: the caches (area tables, ...) are made
    rows = {"count": args.memory_count, "shared_peak": shared_peak,
            "shared_seconds": shared_seconds, "shared_bytes": shared_bytes, "chunks": []}
    for n_chunks in (1, 4, 16):
        k = n_chunks // 2
        start = time.perf_counter()
        chunk, peak = _peak(lambda: recipe.span(k, n_chunks, shared))
        seconds = time.perf_counter() - start
        strand_bytes = chunk["groom"].strands.points.nbytes
        del chunk
        rows["chunks"].append({"n_chunks": n_chunks, "k": k, "peak": peak, "seconds": seconds,
                               "strand_bytes": strand_bytes})
    first = rows["chunks"][0]
    for row in rows["chunks"]:
        print(f"worker making chunk {row['k']} of {row['n_chunks']} of {args.memory_count:,} "
              f"children (interpolate + clump): peak {row['peak'] / 2**20:.0f} MiB, "
              f"{row['peak'] / first['peak']:.3f} of one chunk's (1/K = "
              f"{1 / row['n_chunks']:.3f}); its strands' points {row['strand_bytes'] / 2**20:.0f} "
              f"MiB; {row['seconds']:.1f} s", flush=True)
    print(f"the shared sums, made once (a pass in chunks of {args.memory_count // 16:,}): peak "
          f"{shared_peak / 2**20:.0f} MiB, {shared_seconds:.1f} s; {shared_bytes / 2**20:.2f} MiB "
          f"sent to each worker ({shared_bytes / rows['chunks'][-1]['strand_bytes'] * 100:.1f} % "
          f"of a 16th's strands)", flush=True)
    return rows


#: The levels of detail the composite part measures (``full`` matches as ``auto`` does).
COMPOSITE_LODS = ("auto", "lines")


def composite_part():
    import numpy as np

    from hairvtk.groom.presets import load_preset
    from hairvtk.sweep import local_client
    from hairvtk.sweep.composite import GroomRecipe, render_groom
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import still_picture

    params = load_preset("fig13")
    recipe = GroomRecipe(params=params.to_dict())
    size = (640, 480)
    client = local_client(2)

    def off(image, reference):  # numpydoc ignore=GL08
        differ = np.abs(image.astype(int) - reference.astype(int)).max(axis=2)
        return {"fraction_over_2": float((differ > 2).mean()),
                "pixels_over_2": int((differ > 2).sum()), "max": int(differ.max())}

    try:
        rows = {}
        for lod in COMPOSITE_LODS:
            rows[lod] = {}
            for aa in (False, True):
                options = dict(client=client, window_size=size, lod=lod, anti_aliasing=aa)
                one = render_groom(recipe, n_chunks=1, **options)
                start = time.perf_counter()
                two = render_groom(recipe, n_chunks=2, **options)
                seconds = time.perf_counter() - start
                # one process, as hairvtk render draws it (anti-aliased: its SSAA; plain: none)
                single = still_picture(Scene(params, lod=lod, window_size=size), anti_aliasing=aa)
                row = {"against_one_chunk": off(two.image, one.image),
                       "against_one_process": off(two.image, single),
                       "seconds_2_chunks": seconds}
                rows[lod]["anti_aliasing" if aa else "plain"] = row
                for name, key in (("one chunk", "against_one_chunk"),
                                  ("one process", "against_one_process")):
                    r = row[key]
                    print(f"composite of 2 chunks, --lod {lod}, anti-aliasing {aa}: "
                          f"{r['fraction_over_2'] * 100:.4f} % of pixels ({r['pixels_over_2']}) "
                          f"differ by more than 2/255 (max {r['max']}) from {name}", flush=True)
        ratio = max(b / s for b, s in zip(two.task_bytes, two.chunk_strand_bytes))
        rows["task_bytes"] = two.task_bytes
        rows["chunk_strand_bytes"] = two.chunk_strand_bytes
        rows["task_to_strand_bytes"] = ratio
        rows["density_bytes_once_per_worker"] = two.shared_bytes
        print(f"bytes a task receives: {max(two.task_bytes)} against {min(two.chunk_strand_bytes)} "
              f"bytes of its chunk's strands ({ratio * 100:.3f} %, target 1 %); the density grid, "
              f"{two.shared_bytes} bytes, once per worker", flush=True)
    finally:
        client.close()
        client.cluster.close()
    return rows


#: A worker in a fresh process: ``how`` (``"nothing"``: the imports, and usd-core or alembic3d
#: in a child for a USD or Alembic file; ``"whole"``: the file read whole and its chunk kept;
#: ``"span"``: make_chunk) for chunk K of N of PATH; prints its peak memory after the read and
#: after the chunk's spines are made.
FILE_WORKER = """
import json, resource, sys, time
from hairvtk.sweep.chunk_tasks import make_chunk, subset
from hairvtk.sweep.composite import GroomRecipe
how, path, k, n_chunks = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])


def peak():
    # this process's own peak (VmHWM: ru_maxrss would keep the forking process's across exec)
    # and its child reader's (forked from this one after the imports), the larger
    own = next(int(line.split()[1]) for line in open("/proc/self/status")
               if line.startswith("VmHWM"))
    return max(own, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) * 1024


recipe = GroomRecipe(path=path)
start = time.perf_counter()
if how == "whole":
    groom = recipe.groom()
    n = groom.n_strands
    chunk = subset(groom, k * n // n_chunks, (k + 1) * n // n_chunks)
    del groom
elif how == "span":
    chunk = make_chunk(recipe, k, n_chunks)["groom"]
elif path.endswith((".usd", ".usda", ".usdc", ".abc")):  # the child reader's floor: its library
    import subprocess
    library = "alembic3d, hairvtk.io.alembic_read" if path.endswith(".abc") else "pxr.Usd"
    subprocess.run([sys.executable, "-c", f"import {library}, hairvtk.io.usd"], check=True)
seconds, read = time.perf_counter() - start, peak()
if how != "nothing":
    chunk.spines  # what the worker draws from: the centrelines' samples
print(json.dumps({"peak": read, "drawn": peak(), "seconds": seconds,
                  "strands": 0 if how == "nothing" else chunk.n_strands}))
"""


def _file_worker(how, path, k, n_chunks):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", FILE_WORKER, how, str(path), str(k),
                           str(n_chunks)], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def file_part(args):
    """A worker's chunk of a file read alone against the file read whole (fresh processes)."""
    from hairvtk.groom.presets import load_preset
    from hairvtk.io.convert import save_curves
    from hairvtk.io.load import read_curves
    from hairvtk.io.stream import write_chunked

    folder = Path(tempfile.mkdtemp(prefix="bench-file-"))
    params = load_preset("fig13").replace(
        clusters=250, strands_per_cluster=100, parts=15,
        modifiers=[{"type": "interpolate", "count": args.file_count},
                   {"type": "clump", "tightness": 0.8}])
    start = time.perf_counter()
    usdc, n, prims = write_chunked(params, folder / "groom.usdc",
                                   chunk=-(-args.file_count // 4))
    abc = write_chunked(params, folder / "groom.abc", chunk=-(-args.file_count // 4))[0]
    hair = read_curves(usdc)
    npz = save_curves(hair, folder / "groom.npz")
    cy = save_curves(hair, folder / "groom.hair")
    del hair
    print(f"file: {n:,} strands written to .usdc ({prims} prims, "
          f"{usdc.stat().st_size / 2**20:.0f} MiB), .abc ({abc.stat().st_size / 2**20:.0f} "
          f"MiB), .npz "
          f"({npz.stat().st_size / 2**20:.0f} MiB) and .hair "
          f"({cy.stat().st_size / 2**20:.0f} MiB) in {time.perf_counter() - start:.0f} s",
          flush=True)
    rows = {}
    k, n_chunks = args.file_chunks // 2, args.file_chunks  # a chunk inside a prim's run
    for path in (npz, cy, usdc, abc):
        floor = _file_worker("nothing", path, k, n_chunks)
        whole = _file_worker("whole", path, k, n_chunks)
        span = _file_worker("span", path, k, n_chunks)
        assert whole["strands"] == span["strands"]
        ratio = (span["peak"] - floor["peak"]) / max(whole["peak"] - floor["peak"], 1)
        drawn = (span["drawn"] - floor["peak"]) / max(whole["drawn"] - floor["peak"], 1)
        rows[path.suffix] = {"floor": floor, "whole": whole, "span": span, "ratio": ratio,
                             "ratio_drawn": drawn}
        print(f"file {path.suffix}: a worker's chunk {k} of {n_chunks} ({span['strands']:,} "
              f"strands): peak {span['peak'] / 2**20:.0f} MiB reading its strands alone in "
              f"{span['seconds']:.1f} s, against {whole['peak'] / 2**20:.0f} MiB reading the "
              f"file whole in {whole['seconds']:.1f} s (imports alone: "
              f"{floor['peak'] / 2**20:.0f} MiB): {ratio:.3f} of the memory over the imports "
              f"({span['peak'] / whole['peak']:.3f} in all), "
              f"{span['seconds'] / whole['seconds']:.2f} of the time; with the chunk's spines "
              f"made, {span['drawn'] / 2**20:.0f} against {whole['drawn'] / 2**20:.0f} MiB "
              f"({drawn:.3f} over the imports)", flush=True)
    shutil.rmtree(folder)
    return rows


def frames_part(args, animation, job, warm, work):
    from hairvtk.sweep import farm, local_client

    times = {2: [], 1: []}
    cores = {2: [], 1: []}
    loads = []
    for round_ in range(args.rounds):
        for workers in (2, 1):
            client = local_client(workers)
            try:
                frames_run(warm, farm.make_job(warm.rest, engine="mitsuba", spp=1,
                                               window_size=(32, 24)), client,
                           work / f"warm{workers}-{round_}")
                cpu_before = sum(client.run(_cpu_seconds).values())
                ticks_before = client.run(_busy_threads)
                with LoadWatch() as load:
                    seconds, report = frames_run(animation, job, client,
                                                 work / f"clean{workers}-{round_}")
                cpu = sum(client.run(_cpu_seconds).values()) - cpu_before
                busy = [sum(t - before.get(k, 0) > 0.05 * seconds * 100
                            for k, t in after.items())
                        for (before, after) in zip(ticks_before.values(),
                                                   client.run(_busy_threads).values())]
                assert report.rendered == animation.n_frames and not report.failed, report.failed
            finally:
                client.close()
                client.cluster.close()
            times[workers].append(seconds)
            cores[workers].append(cpu / seconds)
            loads.extend(load.samples)
            print(f"{animation.n_frames} frames, {workers} worker(s): {seconds:.1f} s "
                  f"({seconds / animation.n_frames:.2f} s a frame); the workers' CPU "
                  f"{cpu:.1f} s ({cpu / animation.n_frames:.2f} s a frame, {cpu / seconds:.2f} "
                  f"cores obtained); threads busy over 5 % of the run per worker: {busy}; "
                  f"load {min(load.samples, default=0):.1f}-{max(load.samples, default=0):.1f}",
                  flush=True)
    best = {k: min(v) for k, v in times.items()}
    print(f"2 workers against 1: {best[1] / best[2]:.2f}x (target 1.7x); cores obtained "
          f"{max(cores[2]):.2f} against {max(cores[1]):.2f}; load "
          f"{min(loads, default=0):.1f}-{max(loads, default=0):.1f}", flush=True)
    return {"n": animation.n_frames, "spp": args.spp, "size": list(args.size),
            "seconds_2": times[2], "seconds_1": times[1], "speedup": best[1] / best[2],
            "cores_2": cores[2], "cores_1": cores[1], "load": [min(loads), max(loads)]}


def killed_part(args, animation, job, warm, work):
    import imageio.v3 as iio
    import numpy as np

    from hairvtk.sweep import farm, local_client

    # a worker killed halfway
    client = local_client(2)
    folder = work / "killed"
    killed = {}

    def killer():
        while len(list(folder.glob("frame_*.png"))) < args.frames // 2:
            time.sleep(0.2)
        pids = client.run(os.getpid)
        address, pid = sorted(pids.items())[0]
        os.kill(pid, signal.SIGKILL)
        killed.update(address=address, pid=pid, at=len(list(folder.glob("frame_*.png"))))

    folder.mkdir()
    thread = threading.Thread(target=killer, daemon=True)
    thread.start()
    try:
        frames_run(warm, farm.make_job(warm.rest, engine="mitsuba", spp=1, window_size=(32, 24)),
                   client, work / "warm-k")
        seconds, report = frames_run(animation, job, client, folder)
    finally:
        client.close()
        client.cluster.close()
    thread.join(timeout=5)
    equal = sum(np.array_equal(iio.imread(folder / farm.FRAME_NAME.format(i)),
                               iio.imread(work / "clean2-0" / farm.FRAME_NAME.format(i)))
                for i in range(args.frames) if (folder / farm.FRAME_NAME.format(i)).is_file())
    result = {"killed_after_frames": killed.get("at"), "frames_present":
              len(list(folder.glob("frame_*.png"))), "equal_to_clean": int(equal),
              "failed": len(report.failed), "seconds": seconds}
    print(f"killed a worker after {killed.get('at')} frames: {result['frames_present']} "
          f"of {animation.n_frames} frames there, {equal} equal to the clean run's, "
          f"{len(report.failed)} failed", flush=True)
    return result


if __name__ == "__main__":
    main()
