"""Sweeps on Dask against the same sweep run serially in one process.

    python scripts/bench_sweep.py [--rounds 3] [--workers 2] [--json FILE]

The sweep: 32 grooms of the paper's Figure 13 (5,000 strands on the sphere):
rest angle range 20, 40, 60, 80 x parts 5, 10 x 4 seeds, measured with
``hairvtk.stats.summarize``; then the same with a 320 x 240 thumbnail each at
``--lod auto``. Each is run by ``hairvtk.sweep.run`` with ``client="serial"``
(every task in this process, one after another, BLAS on one thread) and on a
``LocalCluster`` of ``--workers`` single-threaded processes, the two taking
turns for ``--rounds`` rounds into fresh folders; the best round of each is
reported. Both sides are warm (imports done, the cluster started and its
workers' imports done by a small sweep first); the cluster's start is timed
apart. Plots are left out of the timed runs (they are drawn on the client, the
same in both) and timed once apart.

The per-task overhead of Dask is measured two ways: the round trip of a
no-op task (submit, run, gather, ``as_completed``) on the same cluster, and
in the sweep itself, ``(wall time x workers - the tasks' own time) / tasks``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

SPEC = {"params": "fig13", "grid": {"rest_angle_range": [20, 40, 60, 80], "parts": [5, 10]},
        "seeds": 4}
WARM = {"params": {"preset": "fig13", "clusters": 2, "strands_per_cluster": 5},
        "seeds": 4}
TARGETS = {"stats": 1.6, "thumbnails": 1.5}
#: The 1-minute load average after each timed run (these machines are shared).
LOADS = []
#: CPU seconds (the client's and, on a cluster, every worker's) of each timed run.
CPU = []


def _noop(i):
    return i


def task_overhead(client, n_tasks=400):
    """Seconds per no-op task through submit, the scheduler, a worker and ``as_completed``."""
    from distributed import as_completed

    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        futures = [client.submit(_noop, i, pure=False) for i in range(n_tasks)]
        for future in as_completed(futures):
            future.result()
        best = min(best, (time.perf_counter() - start) / n_tasks)
        del futures
    return best


def _cpu_seconds():
    """CPU time (user + system) of this process and its threads so far."""
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _all_cpu_seconds(client):
    """CPU seconds of this process plus, on a cluster, of every worker process."""
    total = _cpu_seconds()
    if client != "serial":
        total += sum(client.run(_cpu_seconds).values())
    return total


def timed_run(spec, client, *, render, work):
    from hairvtk.sweep import run

    outdir = Path(tempfile.mkdtemp(dir=work))
    cpu = _all_cpu_seconds(client)
    start = time.perf_counter()
    table = run(spec, outdir, client=client, render=render, plots=False)
    wall = time.perf_counter() - start
    CPU.append(_all_cpu_seconds(client) - cpu)
    LOADS.append(os.getloadavg()[0])
    if not (table["status"] == "ok").all() or len(table) != 32:
        raise RuntimeError(f"the sweep failed: {table[table['status'] != 'ok']['error'].tolist()}")
    shutil.rmtree(outdir)
    return wall, float(table["seconds"].sum()), table


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", default=None, help="also write the results here")
    args = parser.parse_args(argv)

    from hairvtk.sweep import local_client, run
    from hairvtk.sweep.outputs import plots

    work = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    results = {"workers": args.workers, "rounds": args.rounds, "n_grooms": 32,
               "n_strands": 5000, "cores": len(os.sched_getaffinity(0))}
    try:
        for render in (False, True):  # warm this process (imports, the first render)
            run(WARM, Path(tempfile.mkdtemp(dir=work)), client="serial", render=render,
                plots=False)
        start = time.perf_counter()
        client = local_client(args.workers)
        results["cluster_start_s"] = time.perf_counter() - start
        try:
            start = time.perf_counter()
            for render in (False, True):  # warm the workers the same way
                run(WARM, Path(tempfile.mkdtemp(dir=work)), client=client, render=render,
                    plots=False)
            results["cluster_warm_s"] = time.perf_counter() - start
            results["noop_task_overhead_s"] = task_overhead(client)
            for name, render in (("stats", False), ("thumbnails", True)):
                serial, dask, serial_cpu, dask_cpu = [], [], [], []
                for _ in range(args.rounds):  # taking turns, so drift hits both alike
                    serial.append(timed_run(SPEC, "serial", render=render, work=work))
                    serial_cpu.append(CPU[-1])
                    dask.append(timed_run(SPEC, client, render=render, work=work))
                    dask_cpu.append(CPU[-1])
                s_wall, s_busy, table = min(serial, key=lambda r: r[0])
                d_wall, d_busy, _ = min(dask, key=lambda r: r[0])
                row = {"serial_s": s_wall, "dask_s": d_wall, "speedup": s_wall / d_wall,
                       "target": TARGETS[name],
                       "serial_task_s": s_busy / 32, "dask_task_s": d_busy / 32,
                       "dask_overhead_per_task_s": (d_wall * args.workers - d_busy) / 32,
                       "serial_overhead_per_task_s": (s_wall - s_busy) / 32,
                       "serial_cpu_per_groom_s": min(serial_cpu) / 32,
                       "dask_cpu_per_groom_s": min(dask_cpu) / 32,
                       "serial_rounds_s": [r[0] for r in serial],
                       "dask_rounds_s": [r[0] for r in dask]}
                results[name] = row
                print(f"{name:>10}: serial {s_wall:.2f} s, {args.workers} workers {d_wall:.2f} s "
                      f"-> {row['speedup']:.2f}x (target {TARGETS[name]}x); task "
                      f"{row['serial_task_s'] * 1e3:.0f} ms serial, "
                      f"{row['dask_task_s'] * 1e3:.0f} ms on a worker; Dask overhead "
                      f"{row['dask_overhead_per_task_s'] * 1e3:.1f} ms/task; CPU per groom "
                      f"{row['serial_cpu_per_groom_s'] * 1e3:.0f} ms serial, "
                      f"{row['dask_cpu_per_groom_s'] * 1e3:.0f} ms on Dask")
            from hairvtk.sweep import validate_spec

            start = time.perf_counter()
            written = plots(table, validate_spec(SPEC), work)
            results["plots_s"] = time.perf_counter() - start
            results["n_plots"] = len(written)
        finally:
            cluster = client.cluster
            client.close()
            cluster.close()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"cluster start {results['cluster_start_s']:.2f} s, workers warmed in "
          f"{results['cluster_warm_s']:.2f} s, no-op task round trip "
          f"{results['noop_task_overhead_s'] * 1e3:.2f} ms, {results['n_plots']} plots in "
          f"{results['plots_s']:.2f} s; load average {min(LOADS):.1f}-{max(LOADS):.1f} "
          f"on {results['cores']} cores")
    results["load_average"] = {"min": min(LOADS), "max": max(LOADS)}
    results["markdown"] = markdown(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return results


def markdown(results) -> list[str]:
    """The benchmark table as Markdown lines (for ``docs/benchmarks.md``)."""
    w = results["workers"]
    lines = [
        f"Measured by `scripts/bench_sweep.py`: {results['n_grooms']} grooms of the paper's "
        f"Figure 13 ({results['n_strands']:,} strands on the sphere; rest angle range 20-80 x "
        f"parts 5, 10 x 4 seeds), each grown and measured (`stats`), then also pictured "
        f"(`thumbnails`: 320 x 240 at `--lod auto`), by `hairvtk.sweep.run` serially in one "
        f"process and on a `LocalCluster` of {w} single-threaded workers on "
        f"{results['cores']} cores. Best of {results['rounds']} rounds, the two taking turns; "
        f"both warm (imports and first render done), plots left out (drawn on the client, the "
        f"same for both). The machine's 1-minute load average after the timed runs was "
        f"{results['load_average']['min']:.1f}-{results['load_average']['max']:.1f} on "
        f"{results['cores']} cores (other work shares these machines; above "
        f"{results['cores']} the workers did not have a core each).", "",
        f"| sweep | serial | {w} workers | speedup | target | task (serial / on a worker) "
        f"| Dask overhead per task | CPU per groom (serial / Dask) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name in ("stats", "thumbnails"):
        r = results[name]
        met = "met" if r["speedup"] >= r["target"] else "NOT met"
        lines.append(f"| {name} | {r['serial_s']:.2f} s | {r['dask_s']:.2f} s | "
                     f"**{r['speedup']:.2f}x** | {r['target']}x ({met}) | "
                     f"{r['serial_task_s'] * 1e3:.0f} / {r['dask_task_s'] * 1e3:.0f} ms | "
                     f"{r['dask_overhead_per_task_s'] * 1e3:.1f} ms | "
                     f"{r['serial_cpu_per_groom_s'] * 1e3:.0f} / "
                     f"{r['dask_cpu_per_groom_s'] * 1e3:.0f} ms |")
    lines += ["",
              f"Dask overhead per task is `(wall time x {w} - the tasks' own time) / tasks`: "
              f"scheduling, moving each task's small input and row, and the client writing the "
              f"row file. CPU per groom counts the CPU time of every process of the run (this "
              f"one and, on Dask, the workers) over the grooms: when it is about the same both "
              f"ways, the work is the same and a speedup under {w}x is cores the machine did "
              f"not give. A no-op task's round trip on the same cluster (submit, run, "
              f"`as_completed`, 400 at once) takes {results['noop_task_overhead_s'] * 1e3:.2f} ms. "
              f"Starting the cluster took {results['cluster_start_s']:.2f} s and warming its "
              f"workers (imports, the first render) {results['cluster_warm_s']:.2f} s, paid once "
              f"per `hairvtk sweep`; the {results['n_plots']} plots took "
              f"{results['plots_s']:.2f} s on the client. A task on a worker runs slower than "
              f"the same task alone (the workers share the memory bus and caches, and on a loaded "
              f"machine the cores with other work), so the speedup stays below {w}x."]
    return lines


if __name__ == "__main__":
    main(sys.argv[1:])
