"""A simulation written as time-sampled USD: file size and peak memory of each output.

    python scripts/bench_usd.py [--preset curly] [--seconds 2] [--json out.json]

Each write runs in a child process of its own, which simulates the preset
(the same frames every time) and writes one file; it reports its peak resident
memory (``ru_maxrss``) before the write and at the end: ``.usdc`` and ``.usda``
as ``Animation.save`` writes them (linear curves at the strands' points on the
centreline, the tube's samples along them: what Unreal's groom cache reads),
frames streamed. Printed beside each: the points a strand, and the largest
distance from the curves to the exact NURBS centrelines on the first and last
frames, of the strand's largest radius.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The child: simulate again (same seed, same frames), write one file, measure its curves.
CHILD = r"""
import sys
import numpy as np
from hairvtk import grow, load_preset, simulate
from hairvtk.io.animation import write_animation_usd
preset, seconds, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
animation = simulate(grow(load_preset(preset)), seconds=seconds)
import resource
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
write_animation_usd(animation, out)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
from hairvtk.io.pipeline import strand_points
worst = 0.0
for i in (0, animation.n_frames - 1):
    frame = animation.frame(i)
    points, counts, _ = strand_points(frame)
    n, m = frame.n_strands, int(counts[0])
    dense = frame.sample_centerlines(16 * m)
    line = points.reshape(n, m, 3).astype(float)
    a, b = line[:, :-1], line[:, 1:]
    # each dense point's distance to its polyline (the segments near it), of the largest radius
    seg = np.clip(np.floor(np.linspace(0, m - 1, 16 * m, endpoint=False)).astype(int), 0, m - 2)
    gap = np.full(dense.shape[:2], np.inf)
    for step in (-1, 0, 1):
        s = np.clip(seg + step, 0, m - 2)
        p, q = a[:, s], b[:, s]
        t = np.clip(np.einsum("nkd,nkd->nk", dense - p, q - p)
                    / np.maximum(np.einsum("nkd,nkd->nk", q - p, q - p), 1e-300), 0, 1)
        gap = np.minimum(gap, np.linalg.norm(dense - p - t[..., None] * (q - p), axis=2))
    radius = frame.radius.reshape(n, -1).max(axis=1)
    worst = max(worst, float((gap.max(axis=1) / radius).max()))
print(before * 1024, peak * 1024, m, worst)
"""


def write_one(preset, seconds, out):
    """The file's size, the child's peak memory and its peak before the write, the curves."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", CHILD, preset, str(seconds), str(out)],
                          capture_output=True, text=True, check=True)
    before, peak, per_strand, error = done.stdout.split()[-4:]
    return {"bytes": Path(out).stat().st_size, "seconds": time.perf_counter() - start,
            "peak_before_write": int(before), "peak": int(peak),
            "points_per_strand": int(per_strand), "curve_error": float(error)}


def bench(preset: str = "curly", seconds: float = 2.0) -> dict:
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for suffix in (".usdc", ".usda"):
            out = Path(folder) / f"hair{suffix}"
            results[suffix] = write_one(preset, seconds, out)
            out.unlink()
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="curly")
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    results = bench(args.preset, args.seconds)
    print(f"{args.preset}, {args.seconds:g} s simulated: linear curves")
    for name, r in results.items():
        print(f"  {name:6} {r['bytes'] / 1e6:8.1f} MB  {r['points_per_strand']} points a strand  "
              f"peak {r['peak'] / 2**30:.2f} GiB (simulation alone "
              f"{r['peak_before_write'] / 2**30:.2f} GiB)  off the exact centreline by "
              f"{r['curve_error']:.3f} of the radius at most  {r['seconds']:.0f} s")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
