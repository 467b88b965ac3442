"""``hairvtk.stats.precision_recall`` on two grooms of 10,000 strands x 100 points.

    python scripts/bench_compare.py [--strands 10000] [--points 100] [--length 99] [--rounds 3]
                                    [--json out.json]

The grooms are what the metric is for: a reference and a "reconstruction" of it.
The reference has ``--strands`` strands of ``--points`` points in millimetres,
rooted uniformly on the upper half of a head-sized sphere (radius 90 mm, the
density of a 10,000-strand reconstruction: 2 strands per cm^2, about
3.5 mm between neighbouring roots), each ``--length`` mm long (so the
1 mm resampling keeps about ``--points`` points a strand), leaving along its
normal and bending down with a wave. The candidate is the same strands, each
moved by a smooth random offset that grows from 0 at the root to about 2 mm at
the tip, with 1 strand in 20 replaced by one from another root: scores in the
middle of [0, 1] at every threshold, as for a real reconstruction.

Timed, best of ``--rounds``, the two taking turns in this process:

* ``precision_recall`` at the three default thresholds (2 mm, 20 deg), (3 mm,
  30 deg), (4 mm, 40 deg), undirected, end to end (resampling, tangents, the
  KD-trees, the pairs, all four scores);
* the CPU time of ``precision_recall`` (``time.process_time``, all of this
  process's threads): on a machine shared with other work the clock counts the
  waits for a core, the CPU time only the work, close to what a quiet machine's
  clock shows (most of the work is on one thread: the pairs);
* the baseline: building scipy's ``cKDTree`` on the reference's points and
  querying every candidate point's nearest neighbour, which any such metric
  does at least; the ratio says how far above that floor the metric is on a
  machine of any speed or load.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

RADIUS_MM = 90.0


def grooms(n_strands: int, n_points: int, length: float, seed: int = 0):
    """``(reference, candidate)`` as ``(n_strands, n_points, 3)`` arrays in millimetres."""
    rng = np.random.default_rng(seed)

    def strands(n):
        z = rng.uniform(0.0, 1.0, n)  # area-uniform on the upper hemisphere
        phi = rng.uniform(0.0, 2 * np.pi, n)
        r = np.sqrt(1 - z ** 2)
        normal = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
        s = np.linspace(0.0, 1.0, n_points)[None, :, None]
        down = np.array([0.0, 0.0, -1.0])
        # out along the normal, then down, and a wave across
        path = normal[:, None, :] * s + down * (s ** 2) * 0.6
        side = np.cross(normal, down + 1e-9)
        side /= np.linalg.norm(side, axis=1, keepdims=True) + 1e-12
        wave = side[:, None, :] * 0.05 * np.sin(2 * np.pi * (3 * s + rng.uniform(0, 1, (n, 1, 1))))
        path = path + wave
        steps = np.linalg.norm(np.diff(path, axis=1), axis=2).sum(axis=1)
        path *= (length / steps)[:, None, None]
        return normal[:, None, :] * RADIUS_MM + path

    reference = strands(n_strands)
    s = np.linspace(0.0, 1.0, n_points)[None, :, None]
    drift = rng.normal(0.0, 1.2, (n_strands, 1, 3)) * s + rng.normal(0.0, 0.3, (n_strands, 1, 3)) \
        * np.sin(np.pi * s)
    candidate = reference + drift
    replaced = rng.random(n_strands) < 0.05
    candidate[replaced] = strands(int(replaced.sum()))
    return reference, candidate


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--strands", type=int, default=10_000)
    parser.add_argument("--points", type=int, default=100)
    parser.add_argument("--length", type=float, default=99.0, help="strand length in mm")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)

    from scipy.spatial import cKDTree

    from hairvtk.groom import Curves
    from hairvtk.stats import precision_recall

    reference, candidate = grooms(args.strands, args.points, args.length)
    ref, cand = Curves.from_array(reference), Curves.from_array(candidate)
    flat_ref, flat_cand = reference.reshape(-1, 3), candidate.reshape(-1, 3)
    times = {"precision_recall": [], "baseline": []}
    cpu = []  # this process's CPU seconds in precision_recall: what a quiet machine's clock shows
    scores = None
    for _ in range(args.rounds):
        start = time.perf_counter()
        cKDTree(flat_ref).query(flat_cand, workers=-1)
        times["baseline"].append(time.perf_counter() - start)
        start, start_cpu = time.perf_counter(), time.process_time()
        scores = precision_recall(ref, cand, scale=1.0)
        times["precision_recall"].append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    best = {name: min(values) for name, values in times.items()}
    load = os.getloadavg()[0]
    print(f"two grooms of {args.strands:,} strands x {args.points} points ({args.length:g} mm "
          f"long), resampled at {scores.attrs['spacing_mm']:g} mm: "
          f"{scores.attrs['reference_points']:,} and {scores.attrs['candidate_points']:,} points")
    print(scores)
    print(f"precision_recall at 3 thresholds: {best['precision_recall']:.2f} s "
          f"(rounds {', '.join(f'{t:.2f}' for t in times['precision_recall'])})")
    print(f"precision_recall CPU time (all threads): {min(cpu):.2f} s "
          f"(rounds {', '.join(f'{t:.2f}' for t in cpu)})")
    print(f"baseline (cKDTree + nearest neighbour): {best['baseline']:.2f} s; ratio "
          f"{best['precision_recall'] / best['baseline']:.1f}x")
    print(f"load average (1 min) {load:.1f} on {os.cpu_count()} cores")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump({"seconds": best, "rounds": times, "cpu_seconds": cpu, "load": load,
                       "points": [scores.attrs["reference_points"],
                                  scores.attrs["candidate_points"]],
                       "scores": {k: [float(v) for v in scores[k]] for k in scores}},
                      handle, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
