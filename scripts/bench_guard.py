"""The memory guard: how soon a groom too big is refused, and how close its count is.

    python scripts/bench_guard.py [--rounds 3] [--skip-writers] [--json out.json]

Three measurements, each against a baseline run the same way:

* **The refusal** of issue 30's command (2,500,000 children of 1,000 points
  each, asked of ``interpolate`` and ``curl``, to ``film.usdc``): in fresh
  processes, taking turns with ``hairvtk export fig13 --parts 0 -o
  film.usdc`` (refused as the options are read: the floor of starting
  ``hairvtk``), wall time and peak resident memory (``VmHWM`` of the child,
  from ``wait4``); and in this process, warm, ``hairvtk.cli.main`` on both,
  with the part spent growing the guides. Every ``--max-memory`` is given
  (16G), so the refusal does not depend on the machine's free memory.
* **The count**: the guard's estimate (``hairvtk.estimate_bytes``)
  against the peak of numpy's arrays while the groom is made
  (``tracemalloc``), for a few stacks and outputs: the estimate must be above
  the peak, and not far above it.
* **The writers** (``hairvtk.groom.memory.WRITERS``): the bytes a curve file's
  writer takes beside the curves, in fresh processes (the ``VmHWM`` rise
  while ``hairvtk.io.export`` writes curves made with numpy, usd-core's own
  arrays included), against the table's estimate.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings
from pathlib import Path

FILM = ("export fig13 --clusters 250 --strands-per-cluster 100 --parts 15 "
        "--modifier interpolate:count=2500000 --modifier curl:radius=0.5,frequency=0.1 "
        "--max-memory 16G -o film.usdc").split()
FLOOR = "export fig13 --parts 0 --max-memory 16G -o film.usdc".split()

WRITE = """
import os, sys, warnings
warnings.filterwarnings("ignore")
import numpy as np
from hairvtk import Groom
from hairvtk.io import export
import hairvtk.io.hair, hairvtk.io.usd
try:
    import pxr  # noqa: F401
except ImportError:
    pass
def rss(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) * 1024
n, k, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
points = np.cumsum(np.random.default_rng(0).normal(size=(n, k, 3)), axis=1).reshape(-1, 3)
groom = Groom.from_curves(points, np.full(n, k), radius=0.5, through_points=False)
open("/proc/self/clear_refs", "w").write("5")  # the peak from here
before = rss("VmRSS")
export(groom, path)
print(rss("VmHWM") - before)
"""


def _child(argv, folder, env):
    """``(seconds, peak bytes, exit status, stderr)`` of one fresh ``python -m hairvtk``."""
    start = time.perf_counter()
    process = subprocess.Popen([sys.executable, "-m", "hairvtk", *argv], cwd=folder, env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    return seconds, usage.ru_maxrss * 1024, process.returncode, process.stderr.read().decode()


def refusal(rounds: int) -> dict:
    # the fresh processes first: a child's peak counts its parent's at the fork, so nothing is
    # imported here before them
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    fresh = {"film": [], "floor": []}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(rounds):  # taking turns
            for name, argv in (("film", FILM), ("floor", FLOOR)):
                fresh[name].append(_child(argv, folder, env))
        left = sorted(os.listdir(folder))
    from hairvtk.cli import main
    from hairvtk.groom import growing

    line = fresh["film"][0][3].strip()
    guides = []
    grow_guides = growing.grow_guides

    def timed(params):
        start = time.perf_counter()
        try:
            return grow_guides(params)
        finally:
            guides.append(time.perf_counter() - start)

    warm = {"film": [], "floor": []}
    growing.grow_guides = timed
    try:
        with contextlib.redirect_stderr(io.StringIO()), tempfile.TemporaryDirectory() as folder:
            here = os.getcwd()
            os.chdir(folder)
            try:
                main(FILM)  # the first call imports what the stack needs
                guides.clear()
                for _ in range(rounds):
                    for name, argv in (("film", FILM), ("floor", FLOOR)):
                        start = time.perf_counter()
                        status = main(argv)
                        warm[name].append((time.perf_counter() - start, status))
            finally:
                os.chdir(here)
    finally:
        growing.grow_guides = grow_guides
    best = {name: min(run[0] for run in runs) for name, runs in fresh.items()}
    return {
        "line": line, "statuses": sorted({run[2] for runs in fresh.values() for run in runs}),
        "one_line": line.count("\n") == 0 and "Traceback" not in line, "files_left": left,
        "fresh_seconds": best, "fresh_over_floor": best["film"] / best["floor"],
        "fresh_extra_seconds": best["film"] - best["floor"],
        "peak_bytes": {name: max(run[1] for run in runs) for name, runs in fresh.items()},
        "warm_seconds": {name: min(run[0] for run in runs) for name, runs in warm.items()},
        "warm_guides_seconds": min(guides),
    }


CASES = [  # (what, changes, output)
    ("interpolate 20,000 children, curves",
     dict(modifiers=[{"type": "interpolate", "count": 20000}]), "curves"),
    ("interpolate and curl, curves", dict(modifiers=[{"type": "interpolate", "count": 5000},
                                                    {"type": "curl", "radius": 0.5,
                                                     "frequency": 0.1}]), "curves"),
    ("curly preset's stack, tubes", "curly", "tubes"),
    ("clump, frizz, cut, gravity, tubes", dict(modifiers=[
        {"type": "clump", "tightness": 0.8}, {"type": "frizz", "amplitude": 2},
        {"type": "cut", "fraction": 0.7, "random": 0.3}, {"type": "gravity"}]), "tubes"),
    ("no stack, tubes", dict(modifiers=[]), "tubes"),
]


def count() -> list:
    from hairvtk import estimate_bytes, grow, load_preset

    warnings.filterwarnings("ignore", "hair up to")
    rows = []
    for what, changes, output in CASES:
        params = load_preset(changes) if isinstance(changes, str) else load_preset("fig13").replace(
            clusters=40, strands_per_cluster=50, **changes)
        grow(params.replace(clusters=2, strands_per_cluster=2), output=output)  # imports
        estimate = estimate_bytes(params, output=output)
        tracemalloc.start()
        try:
            groom = grow(params, output=output)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        rows.append({"what": what, "strands": groom.n_strands, "estimate": estimate, "peak": peak,
                     "ratio": estimate / peak})
    return rows


def writers() -> list:
    from hairvtk.groom.memory import WRITERS

    rows = []
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    with tempfile.TemporaryDirectory() as folder:
        for suffix in (".hair", ".usdc", ".usda", ".abc"):
            for n, k in ((100000, 3), (100000, 16), (400000, 16), (25000, 200)):
                out = subprocess.run([sys.executable, "-c", WRITE, str(n), str(k),
                                      str(Path(folder) / f"w{suffix}")], env=env,
                                     capture_output=True, text=True)
                if out.returncode:
                    rows.append({"suffix": suffix, "n": n, "k": k, "error": out.stderr[-300:]})
                    continue
                measured = int(out.stdout.split()[-1])
                per_strand, per_point = WRITERS[suffix]
                estimate = n * per_strand + n * k * per_point
                rows.append({"suffix": suffix, "n": n, "k": k, "measured": measured,
                             "estimate": estimate, "ratio": estimate / measured})
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--skip-writers", action="store_true")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    result = {"refusal": refusal(args.rounds), "count": count()}
    if not args.skip_writers:
        result["writers"] = writers()
    r = result["refusal"]
    print(f"refused: {r['line']}")
    print(f"exit statuses {r['statuses']}, one line: {r['one_line']}, "
          f"files left: {r['files_left']}")
    print(f"fresh process: {r['fresh_seconds']['film']:.2f} s against the floor's "
          f"{r['fresh_seconds']['floor']:.2f} s ({r['fresh_over_floor']:.2f}x, "
          f"+{r['fresh_extra_seconds']:.2f} s); peak memory "
          f"{r['peak_bytes']['film'] / 2**20:.0f} MiB against "
          f"{r['peak_bytes']['floor'] / 2**20:.0f} MiB")
    print(f"in this process, warm: {r['warm_seconds']['film']:.3f} s against the floor's "
          f"{r['warm_seconds']['floor']:.3f} s; growing the guides "
          f"{r['warm_guides_seconds']:.3f} s of it")
    print("\n| groom | strands | estimate (MiB) | numpy's peak (MiB) | estimate / peak |")
    print("|---|---:|---:|---:|---:|")
    for row in result["count"]:
        print(f"| {row['what']} | {row['strands']:,} | {row['estimate'] / 2**20:.1f} | "
              f"{row['peak'] / 2**20:.1f} | {row['ratio']:.2f} |")
    if "writers" in result:
        print("\n| writer | strands x points | measured (MiB) | estimate (MiB) | "
              "estimate / measured |")
        print("|---|---|---:|---:|---:|")
        for row in result["writers"]:
            if "error" in row:
                print(f"| {row['suffix']} | {row['n']:,} x {row['k']} | failed: {row['error']} |")
                continue
            print(f"| {row['suffix']} | {row['n']:,} x {row['k']} | "
                  f"{row['measured'] / 2**20:.0f} | "
                  f"{row['estimate'] / 2**20:.0f} | {row['ratio']:.2f} |")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
