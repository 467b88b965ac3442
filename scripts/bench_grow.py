"""Grow the paper's 5,000-strand groom against the hand-written pyvista way.

The baseline is what a pyvista user writes without hairvtk: for every strand a
``pyvista.Spline`` through its ring centres and a ``tube`` of the same
thickness and tessellation (20 points along, 20 sides), then one ``merge``.
Both run in this process on the same ring centres; BLAS is pinned to one
thread. Prints the times and the ratio (target: hairvtk at least 50x faster).

    python scripts/bench_grow.py [--preset fig13] [--repeat 15] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pyvista as pv
from threadpoolctl import threadpool_limits

from hairvtk import grow
from hairvtk.groom.presets import load_preset


def hand_written(ring_centers, radius, samples_along, samples_around):
    """The per-strand pyvista way: Spline + tube for each strand, then merge."""
    tubes = [pv.Spline(c, samples_along).tube(radius=radius, n_sides=samples_around)
             for c in ring_centers]
    return pv.merge(tubes)


def best_of(function, repeat):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="fig13")
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--baseline-repeat", type=int, default=2)
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args(argv)
    params = load_preset(args.preset)
    with threadpool_limits(1):
        grow(params).surface  # warm up imports and caches

        def ours():
            groom = grow(params)
            return groom, groom.surface

        t_ours, (groom, mesh) = best_of(ours, args.repeat)
        t_grow, _ = best_of(lambda: grow(params), args.repeat)
        out_bytes = groom.points.nbytes + groom.normals.nbytes + sum(
            mesh.point_data[k].nbytes for k in ("TCoords", "s", "strand_id", "cluster_id"))
        out_bytes += mesh.GetStrips().GetConnectivityArray().GetNumberOfValues() * 4
        t_floor, _ = best_of(lambda: np.ones(out_bytes // 4, dtype=np.float32), args.repeat)
        t_base, base_mesh = best_of(
            lambda: hand_written(groom.ring_centers, params.thickness, params.samples_along,
                                 params.samples_around), args.baseline_repeat)
    result = {
        "preset": args.preset,
        "n_strands": groom.n_strands,
        "hairvtk_grow_s": t_grow,
        "hairvtk_grow_and_mesh_s": t_ours,
        "pyvista_spline_tube_merge_s": t_base,
        "speedup": t_base / t_ours,
        "output_bytes": out_bytes,
        "fresh_memory_floor_s": t_floor,
        "speedup_bound_by_floor": t_base / t_floor,
        "hairvtk_points": mesh.n_points,
        "baseline_points": base_mesh.n_points,
    }
    print(f"{groom.n_strands} strands ({args.preset}), best of {args.repeat}, BLAS 1 thread")
    print(f"  hairvtk grow (arrays)            {t_grow * 1e3:8.1f} ms")
    print(f"  hairvtk grow + PolyData          {t_ours * 1e3:8.1f} ms  ({mesh.n_points} points)")
    print(f"  pyvista Spline+tube+merge        {t_base * 1e3:8.1f} ms  "
          f"({base_mesh.n_points} points)")
    print(f"  writing the {out_bytes / 2**20:.0f} MiB of output arrays into fresh memory: "
          f"{t_floor * 1e3:.1f} ms (the floor: at most {t_base / t_floor:.0f} x the baseline)")
    print(f"  speedup                          {result['speedup']:8.1f} x  (target >= 50 x)")
    if args.json:
        from hairvtk.io import write_text_atomic
        write_text_atomic(args.json, json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
