"""A simulation written as time-sampled USD: file size and peak memory of each output.

    python scripts/bench_usd.py [--preset curly] [--seconds 2] [--json out.json]

Each write runs in a child process of its own, which simulates the preset
(the same frames every time) and writes one file; it reports its peak resident
memory (``ru_maxrss``) before the write and at the end: ``.usdc`` and ``.usda`` as ``Animation.save``
writes them (uniform cubic B-splines within
:data:`hairvtk.io.animation.CURVE_TOLERANCE` of the radius, frames streamed),
each tolerance in ``--tolerances``, and the exact cubic Bezier segments
(tolerance 0: no fit holds), the baseline the sizes are given against.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The child: simulate again (same seed, same frames) and write one file.
CHILD = r"""
import sys
from hairvtk import grow, load_preset, simulate
from hairvtk.io.animation import write_animation_usd
preset, seconds, out, tolerance = sys.argv[1], float(sys.argv[2]), sys.argv[3], float(sys.argv[4])
animation = simulate(grow(load_preset(preset)), seconds=seconds)
import resource
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
write_animation_usd(animation, out, tolerance=tolerance)
print(before * 1024, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def write_one(preset, seconds, out, tolerance):
    """The file's size, the child's peak resident memory, and its peak before the write."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", CHILD, preset, str(seconds), str(out),
                           repr(tolerance)], capture_output=True, text=True, check=True)
    before, peak = map(int, done.stdout.split()[-2:])
    return {"bytes": Path(out).stat().st_size, "seconds": time.perf_counter() - start,
            "peak_before_write": before, "peak": peak}


def bench(preset: str = "curly", seconds: float = 2.0, tolerances=(0.1, 0.05)) -> dict:
    from pxr import Usd

    results = {}
    with tempfile.TemporaryDirectory() as folder:
        runs = [(".usdc", t) for t in tolerances] + [(".usda", tolerances[0]), (".usdc", 0.0)]
        for suffix, tolerance in runs:
            out = Path(folder) / f"hair-{tolerance}{suffix}"
            result = write_one(preset, seconds, out, tolerance)
            stage = Usd.Stage.Open(str(out))
            data = stage.GetRootLayer().customLayerData
            result["curve_error"] = float(data.get("hairvtk:curve_error", 0.0))
            result["basis"] = str(stage.GetPrimAtPath("/Groom/Hair").GetAttribute("basis").Get())
            del stage
            results[f"{suffix} tolerance {tolerance:g}"] = result
            out.unlink()
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="curly")
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--tolerances", type=float, nargs="+", default=[0.1, 0.05])
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    results = bench(args.preset, args.seconds, tuple(args.tolerances))
    exact = results[".usdc tolerance 0"]["bytes"]
    print(f"{args.preset}, {args.seconds:g} s simulated")
    for name, r in results.items():
        peak = f"{r['peak'] / 2**30:.2f} GiB"
        print(f"  {name:24} {r['basis']:8} {r['bytes'] / 1e6:8.1f} MB ({r['bytes'] / exact:.2f} of "
              f"exact)  peak {peak} (simulation alone {r['peak_before_write'] / 2**30:.2f} GiB)  "
              f"curve error {r['curve_error']:.3f} of the radius  {r['seconds']:.0f} s")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
