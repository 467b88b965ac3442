"""Grooming speed: guides and children against the paper's strands, a stack against its tubes.

    python scripts/bench_groom.py [--rounds 3] [--strands 100000]

1. Interpolating ``strands`` children from 1,000 guides and tessellating
   them, against growing ``strands`` paper strands directly (both tessellated
   20 x 20, the paper's sphere of Figure 13), the two taking turns in this
   process, best of ``rounds``. Target: at most 1.5x.
2. A stack of five modifiers (clump, curl, frizz, cut, gravity) on 5,000
   strands, against the tessellation of the strands it makes. Target: under 25 %.

BLAS pinned to one thread.
"""

from __future__ import annotations

import argparse
import gc
import time


def _best(fn, rounds):
    times = []
    for _ in range(rounds):
        gc.collect()
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times), times


def interpolate_vs_grow(n_strands, rounds):
    from hairvtk import grow
    from hairvtk.groom.modifiers import Interpolate
    from hairvtk.groom.presets import load_preset

    direct = load_preset("fig13", clusters=n_strands // 50)
    children = load_preset("fig13", clusters=20, modifiers=[Interpolate(count=n_strands)])
    grow(load_preset("fig13", clusters=2, strands_per_cluster=5))  # warm
    direct_times, child_times = [], []
    for _ in range(rounds):  # taking turns: drift hits both alike
        for params, times in ((direct, direct_times), (children, child_times)):
            gc.collect()
            start = time.perf_counter()
            groom = grow(params)  # tessellated
            times.append(time.perf_counter() - start)
            assert groom.n_strands == n_strands
            del groom
    ratio = min(child_times) / min(direct_times)
    print(f"  {n_strands:,} children from 1,000 guides, tessellated: {min(child_times):.3f} s; "
          f"{n_strands:,} paper strands grown directly: {min(direct_times):.3f} s; "
          f"{ratio:.2f}x (target <= 1.5x)")
    return {"n_strands": n_strands, "children_s": min(child_times),
            "direct_s": min(direct_times), "ratio": ratio,
            "children_rounds_s": child_times, "direct_rounds_s": direct_times}


STACK = [
    {"type": "clump", "tightness": 0.6},
    {"type": "curl", "radius": 2.0, "frequency": 0.05},
    {"type": "frizz", "amplitude": 0.5},
    {"type": "cut", "fraction": 0.8, "random": 0.3},
    {"type": "gravity", "strength": 0.5},
]


def stack_vs_tessellation(n_strands, rounds):
    from hairvtk import Groom, grow
    from hairvtk.groom.modifiers import apply_modifiers
    from hairvtk.groom.presets import load_preset

    params = load_preset("fig13", clusters=n_strands // 50, modifiers=STACK)
    grown = grow(params.replace(modifiers=()), tessellate=False)
    stack_times, tube_times = [], []
    out = None
    for _ in range(rounds):
        gc.collect()
        start = time.perf_counter()
        out, along = apply_modifiers(grown.strands, params, shape=grown.shape)
        stack_times.append(time.perf_counter() - start)
        groom = Groom(out, through_points=False, base=grown.shape, samples_along=along,
                      samples_around=params.samples_around)
        gc.collect()
        start = time.perf_counter()
        groom.tessellate()
        tube_times.append(time.perf_counter() - start)
        del groom
    ratio = min(stack_times) / min(tube_times)
    m = out.uniform_count()
    print(f"  five modifiers on {n_strands:,} strands ({m} points each): {min(stack_times):.3f} s; "
          f"tessellating them ({m} x 20): {min(tube_times):.3f} s; {100 * ratio:.0f} % "
          f"(target < 25 %)")
    return {"n_strands": n_strands, "points_per_strand": m, "stack_s": min(stack_times),
            "tessellate_s": min(tube_times), "ratio": ratio}


def markdown(result) -> list:
    a, b = result["interpolate"], result["stack"]
    return [
        "Measured by `scripts/bench_groom.py` (the paper's sphere of Figure 13, strands 20 x 20, "
        "best of the rounds, the two taking turns in one process, BLAS pinned to one thread).",
        "",
        "| what | time | baseline | ratio | target |",
        "|---|---:|---:|---:|---|",
        f"| {a['n_strands']:,} children interpolated from 1,000 guides, tessellated, vs "
        f"{a['n_strands']:,} paper strands grown | {a['children_s']:.3f} s | {a['direct_s']:.3f} s "
        f"| {a['ratio']:.2f}x | <= 1.5x |",
        f"| five modifiers (clump, curl, frizz, cut, gravity) on {b['n_strands']:,} strands vs "
        f"tessellating what they make ({b['points_per_strand']} x 20) | {b['stack_s']:.3f} s | "
        f"{b['tessellate_s']:.3f} s | {100 * b['ratio']:.0f} % | < 25 % |",
    ]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--strands", type=int, default=100_000)
    parser.add_argument("--stack-strands", type=int, default=5_000)
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        result = {"interpolate": interpolate_vs_grow(args.strands, args.rounds),
                  "stack": stack_vs_tessellation(args.stack_strands, args.rounds)}
    result["markdown"] = markdown(result)
    return result


if __name__ == "__main__":
    main()
