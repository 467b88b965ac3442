"""What the same bits on every machine cost: this tree against the code before it, in one process.

    python scripts/bench_determinism.py [--rounds 7] [--baseline REV]

hairvtk sums every contraction of a result in one fixed order without BLAS
(``hairvtk/nurbs/exact.py``), so a strand's bits do not depend on its block,
the threads, the other strands or the BLAS kernel. The baseline is the
package as it was at git revision ``REV`` (default: the last commit before
issue 20, whose swept tubes, bases and modifier sampling were BLAS
products), extracted from git into a temporary folder and imported under
another name beside this tree's ``hairvtk``. Both run in this process,
taking turns, best of ``rounds``, BLAS pinned to one thread:

1. Figure 13 grown and meshed (``grow(params).surface``, 5,000 strands 20 x 20).
2. The five-modifier stack (clump, curl, frizz, cut, gravity) on 5,000 strands.

Target (issue 20): at most 1.10x.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import io
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The last commit before issue 20 (BLAS contractions).
BASELINE = "54715a5"

STACK = [{"type": "clump", "tightness": 0.6}, {"type": "curl", "radius": 2.0, "frequency": 0.05},
         {"type": "frizz", "amplitude": 0.5}, {"type": "cut", "fraction": 0.8, "random": 0.3},
         {"type": "gravity", "strength": 0.5}]


def import_revision(revision, folder):
    """The package ``hairvtk`` at git ``revision``, imported as ``hairvtk_<revision>``."""
    name = f"hairvtk_{revision}"
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "hairvtk",
                              "data/presets"],
                             check=True, capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    (Path(folder) / "hairvtk").rename(Path(folder) / name)
    sys.path.insert(0, str(folder))
    return importlib.import_module(name)


def _work(package):
    from importlib import import_module

    presets = import_module(f"{package.__name__}.groom.presets")
    modifiers = import_module(f"{package.__name__}.groom.modifiers")
    fig13 = presets.load_preset("fig13")
    params = presets.load_preset("fig13", modifiers=STACK)
    grown = package.grow(params.replace(modifiers=()), tessellate=False)
    package.grow(fig13).surface  # warm imports and caches
    return {"fig13": lambda: package.grow(fig13).surface,
            "stack": lambda: modifiers.apply_modifiers(grown.strands, params, shape=grown.shape)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--baseline", default=BASELINE, help="git revision to compare against")
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    import hairvtk

    labels = {"fig13": "Figure 13 grown and meshed (5,000 strands, 20 x 20)",
              "stack": "five modifiers on 5,000 strands"}
    result = {"baseline": args.baseline}
    with tempfile.TemporaryDirectory() as folder, threadpool_limits(1):
        before = import_revision(args.baseline, folder)
        now, then = _work(hairvtk), _work(before)
        for key, label in labels.items():
            times = {"now": [], "before": []}
            for _ in range(args.rounds):  # taking turns: drift hits both alike
                for side, work in (("now", now[key]), ("before", then[key])):
                    gc.collect()
                    start = time.perf_counter()
                    work()
                    times[side].append(time.perf_counter() - start)
            fixed, blas = min(times["now"]), min(times["before"])
            result[key] = {"fixed_s": fixed, "blas_s": blas, "ratio": fixed / blas}
            print(f"  {label}: this tree {fixed * 1e3:.1f} ms, {args.baseline} (BLAS) "
                  f"{blas * 1e3:.1f} ms, {fixed / blas:.2f}x (target <= 1.10x)")
    result["markdown"] = [
        f"Measured by `scripts/bench_determinism.py` (this tree's fixed-order sums against the "
        f"package at {args.baseline}, before issue 20, whose contractions were BLAS products; "
        f"taking turns in one process, best of the rounds, BLAS on one thread).",
        "",
        f"| what | fixed order | BLAS ({args.baseline}) | ratio | target |",
        "|---|---:|---:|---:|---|",
        *(f"| {labels[k]} | {result[k]['fixed_s'] * 1e3:.1f} ms | "
          f"{result[k]['blas_s'] * 1e3:.1f} ms "
          f"| {result[k]['ratio']:.2f}x | <= 1.10x |" for k in labels)]
    return result


if __name__ == "__main__":
    main()
