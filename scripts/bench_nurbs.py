"""Benchmark hairvtk's many-surface NURBS evaluator against geomdl, splipy and scipy.

The workload is the strands' hot path: 1,000 twisted strand surfaces, each an
11 x 9 control net (9-point rational circles around the centres of a random
walk, each ring turned by a random rest angle), degree 2 x 2, evaluated on a
20 x 20 grid with both ends included (400,000 points). Every peer evaluates the
same nets in the same process; all agree with hairvtk before anything is
timed. BLAS is pinned to one thread (threadpoolctl) and every figure is the
best of several repeats.

Peers:

- geomdl (pure Python): per surface, on a subset of the surfaces, scaled up to
  1,000 (the subset size is printed);
- splipy: one ``Surface`` per strand (splipy has no batch of surfaces),
  homogeneous control points with u running fastest and ``rational=True``;
- scipy's ``NdBSpline`` batched over homogeneous coordinates: every surface's
  ``[w x, w y, w z, w]`` stacked as trailing dimensions of ``c`` and one call
  for all surfaces; the weight is divided out at the end (timed; building
  ``c`` is not);
- ``np.copy`` of an array the size of the float64 output: the memory floor.

Usage::

    python scripts/bench_nurbs.py [--json PATH] [--markdown PATH] [--repeats N]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

from hairvtk.io import write_text_atomic
from hairvtk.nurbs import clamped_uniform_knots, evaluate_surfaces
from hairvtk.nurbs.curve import CIRCLE_KNOTS, CIRCLE_UNIT_POINTS, CIRCLE_WEIGHTS

N_SURFACES = 1000
N_RINGS = 11  # control points along the strand (parts + 1)
N_AROUND = 9  # the 9-point rational circle
DEGREE = 2
SAMPLES = 20
#: At least 1000x geomdl and 3x NdBSpline; at most 20x the time of the copy floor.
TARGETS = {"geomdl": 1000.0, "scipy NdBSpline": 3.0, "copy floor": 20.0}


def strand_nets(n_surfaces: int, *, seed: int = 2024):
    """Twisted strand control nets ``(n, 11, 9, 3)`` and their shared weights ``(11, 9)``.

    Centres walk upward (+y) from roots on the plane y = 0 with random steps;
    each ring is the 9-point circle in the x-z plane around its centre, turned
    about y by a random rest angle, with a radius that tapers to the tip.
    """
    rng = np.random.default_rng(seed)
    roots = np.column_stack([rng.uniform(-1, 1, n_surfaces), np.zeros(n_surfaces),
                             rng.uniform(-1, 1, n_surfaces)])
    steps = rng.normal(scale=0.03, size=(n_surfaces, N_RINGS - 1, 3))
    steps[..., 1] = rng.uniform(0.05, 0.15, size=(n_surfaces, N_RINGS - 1))
    centres = roots[:, None, :] + np.concatenate(
        [np.zeros((n_surfaces, 1, 3)), np.cumsum(steps, axis=1)], axis=1)
    angles = rng.uniform(-np.pi / 4, np.pi / 4, size=(n_surfaces, N_RINGS)).cumsum(axis=1)
    radius = 0.01 * np.linspace(1.0, 0.3, N_RINGS)[None, :, None]
    cos, sin = np.cos(angles)[..., None], np.sin(angles)[..., None]
    x, z = CIRCLE_UNIT_POINTS[:, 0], CIRCLE_UNIT_POINTS[:, 1]
    ring = np.zeros((n_surfaces, N_RINGS, N_AROUND, 3))
    ring[..., 0] = radius * (cos * x - sin * z)
    ring[..., 2] = radius * (sin * x + cos * z)
    nets = centres[:, :, None, :] + ring
    weights = np.tile(CIRCLE_WEIGHTS, (N_RINGS, 1))
    return nets, weights


def best_times(functions: dict, rounds: int) -> dict:
    """Best wall time of each function over ``rounds`` rounds, the functions taking turns.

    Round-robin rather than one function after another: on a shared machine a
    burst of load then hits every method alike instead of one of them.
    """
    best = dict.fromkeys(functions, float("inf"))
    for _ in range(rounds):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


class Problem:
    """The nets, knots and grid, and the hairvtk reference result."""

    def __init__(self, n_surfaces: int):
        self.nets, self.weights = strand_nets(n_surfaces)
        self.knots_u = clamped_uniform_knots(N_RINGS, DEGREE)
        self.knots_v = CIRCLE_KNOTS
        self.u = np.linspace(0.0, 1.0, SAMPLES)
        self.v = np.linspace(0.0, 1.0, SAMPLES)
        self.args = (self.nets, self.weights, self.knots_u, self.knots_v, DEGREE, DEGREE,
                     self.u, self.v)
        self.reference = evaluate_surfaces(*self.args)
        self.n_points = self.reference.shape[0] * SAMPLES * SAMPLES

    def homogeneous(self):
        """``(n, n_u, n_v, 4)``: ``[w P, w]``."""
        w = np.broadcast_to(self.weights, self.nets.shape[:3])[..., None]
        return np.concatenate([self.nets * w, w], axis=-1)


# -- peers ------------------------------------------------------------------------------


def geomdl_peer(problem: Problem, subset: int):
    from geomdl import NURBS

    homogeneous = problem.homogeneous()
    surfaces = []
    for net in homogeneous[:subset]:
        surface = NURBS.Surface(normalize_kv=False)
        surface.degree_u = surface.degree_v = DEGREE
        surface.ctrlpts_size_u, surface.ctrlpts_size_v = N_RINGS, N_AROUND
        surface.ctrlptsw = net.reshape(-1, 4).tolist()  # v runs fastest
        surface.knotvector_u = problem.knots_u.tolist()
        surface.knotvector_v = problem.knots_v.tolist()
        surface.sample_size_u = surface.sample_size_v = SAMPLES  # linspace, ends included
        surfaces.append(surface)

    def run():
        out = []
        for surface in surfaces:
            surface.evaluate()
            out.append(surface.evalpts)
        return np.array(out).reshape(subset, SAMPLES, SAMPLES, 3)

    return run


def splipy_peer(problem: Problem):
    from splipy import BSplineBasis, Surface

    basis_u = BSplineBasis(DEGREE + 1, problem.knots_u)
    basis_v = BSplineBasis(DEGREE + 1, problem.knots_v)
    # splipy's flat control-point list runs u fastest; rational: [w P, w].
    flat = problem.homogeneous().transpose(0, 2, 1, 3).reshape(len(problem.nets), -1, 4)
    surfaces = [Surface(basis_u, basis_v, c, rational=True) for c in flat]
    u, v = problem.u, problem.v

    def run():
        return np.stack([surface(u, v) for surface in surfaces])

    return run


def scipy_peer(problem: Problem):
    from scipy.interpolate import NdBSpline

    # c: (n_u, n_v, n_surfaces, 4), every surface's homogeneous net as trailing dims.
    c = np.ascontiguousarray(problem.homogeneous().transpose(1, 2, 0, 3))
    spline = NdBSpline((problem.knots_u, problem.knots_v), c, (DEGREE, DEGREE))
    a, b = np.meshgrid(problem.u, problem.v, indexing="ij")
    xi = np.column_stack([a.ravel(), b.ravel()])  # (400, 2)

    def run():
        h = spline(xi)  # (400, n_surfaces, 4)
        return h[..., :3] / h[..., 3:]  # scipy's own layout: (points, surfaces, 3)

    def as_hairvtk(result):
        return result.reshape(SAMPLES, SAMPLES, -1, 3).transpose(2, 0, 1, 3)

    return run, as_hairvtk


# -- measurement ------------------------------------------------------------------------


def measure(n_surfaces: int, repeats: int, geomdl_subset: int) -> dict:
    from threadpoolctl import threadpool_info, threadpool_limits

    problem = Problem(n_surfaces)
    n_points = problem.n_points
    out64 = np.empty(problem.reference.shape)
    out32 = np.empty(problem.reference.shape, dtype=np.float32)
    floor_source = np.empty_like(problem.reference)
    floor_source[...] = 1.0
    floor_target = np.empty_like(floor_source)
    per_surface = np.broadcast_to(problem.weights, problem.nets.shape[:3]).copy()

    run_geomdl = geomdl_peer(problem, geomdl_subset)
    run_splipy = splipy_peer(problem)
    run_scipy, scipy_layout = scipy_peer(problem)

    # Agreement first: every peer against hairvtk's float64 result.
    reference = problem.reference
    agreement = {
        "hairvtk float32 out (relative)": float(
            np.abs(evaluate_surfaces(*problem.args, out=out32) - reference).max()
            / np.abs(reference).max()),
        "hairvtk per-surface weights": float(
            np.abs(evaluate_surfaces(*problem.args[:1], per_surface, *problem.args[2:])
                   - reference).max()),
        "geomdl": float(np.abs(run_geomdl() - reference[:geomdl_subset]).max()),
        "splipy": float(np.abs(run_splipy() - reference).max()),
        "scipy NdBSpline": float(np.abs(scipy_layout(run_scipy()) - reference).max()),
    }
    limits = {"hairvtk float32 out (relative)": 1e-5}
    for name, difference in agreement.items():
        if not difference <= limits.get(name, 1e-10):
            raise SystemExit(f"{name} disagrees with hairvtk: max abs difference {difference:.3g}")

    timings = {}
    with threadpool_limits(limits=1):
        blas = [f"{i.get('internal_api')} {i.get('version')} ({i.get('num_threads')} thread)"
                for i in threadpool_info() if i.get("user_api") == "blas"]
        rows = [
            ("hairvtk float64", lambda: evaluate_surfaces(*problem.args), n_points),
            ("hairvtk float64 into out=", lambda: evaluate_surfaces(*problem.args, out=out64),
             n_points),
            ("hairvtk float32 into out=", lambda: evaluate_surfaces(*problem.args, out=out32),
             n_points),
            ("hairvtk float32 with normals",
             lambda: evaluate_surfaces(*problem.args, dtype=np.float32, normals=True), n_points),
            ("hairvtk per-surface weights (homogeneous path)",
             lambda: evaluate_surfaces(problem.nets, per_surface, *problem.args[2:]), n_points),
            ("scipy NdBSpline", run_scipy, n_points),
            ("splipy", run_splipy, n_points),
            (f"geomdl ({geomdl_subset} surfaces, scaled to {n_surfaces})", run_geomdl,
             geomdl_subset * SAMPLES * SAMPLES),
            ("copy floor (np.copy)", lambda: np.copy(floor_source), n_points),
            ("copy floor (np.copyto into out=)", lambda: np.copyto(floor_target, floor_source),
             n_points),
        ]
        slow, floors = ("geomdl", "splipy"), ("copy floor",)
        fast = {name: f for name, f, _ in rows if not name.startswith(slow + floors)}
        seconds = best_times(fast, repeats)
        seconds.update(best_times({name: f for name, f, _ in rows if name.startswith(slow)},
                                  max(2, repeats // 5)))
        # The floor alone in a tight loop, its buffers warm: the fastest it gets.
        for name, function, _ in rows:
            if name.startswith(floors):
                seconds[name] = best_times({name: function}, repeats)[name]
        for name, _, points in rows:
            timings[name] = {"seconds": seconds[name] * n_points / points,
                             "points_per_second": points / seconds[name]}

    def time_of(prefix):
        return next(v["seconds"] for k, v in timings.items() if k.startswith(prefix))

    ours = timings["hairvtk float64"]["seconds"]
    ours_out = timings["hairvtk float64 into out="]["seconds"]
    # How many times faster hairvtk (float64, new array) is than each peer ...
    speedups = {name: time_of(name) / ours for name in ("geomdl", "splipy", "scipy NdBSpline")}
    # ... and how many times the memory floor it takes (new array / into out=).
    floor = {"np.copy": ours / time_of("copy floor (np.copy)"),
             "np.copyto into out=": ours_out / time_of("copy floor (np.copyto")}
    met = {"geomdl": bool(speedups["geomdl"] >= TARGETS["geomdl"]),
           "scipy NdBSpline": bool(speedups["scipy NdBSpline"] >= TARGETS["scipy NdBSpline"]),
           "copy floor": bool(floor["np.copy"] <= TARGETS["copy floor"])}
    return {
        "workload": {"n_surfaces": n_surfaces, "control_net": [N_RINGS, N_AROUND],
                     "degree": [DEGREE, DEGREE], "grid": [SAMPLES, SAMPLES],
                     "n_points": n_points, "geomdl_subset": geomdl_subset,
                     "repeats": repeats},
        "machine": {"python": platform.python_version(), "numpy": np.__version__,
                    "processor": _cpu_name(), "cores": os.cpu_count(), "blas": blas,
                    "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE")},
        "agreement_max_abs_difference": agreement,
        "timings": timings,
        "speedups": speedups,
        "times_copy_floor": floor,
        "targets": {"geomdl": ">= 1000x", "scipy NdBSpline": ">= 3x",
                    "copy floor": "hairvtk within 20x of np.copy"},
        "targets_met": met,
    }


def _cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def markdown_lines(results: dict) -> list[str]:
    """The table and its notes as Markdown lines (no title)."""
    work, machine = results["workload"], results["machine"]
    ours = results["timings"]["hairvtk float64"]["seconds"]
    lines = [
        f"Measured by `scripts/bench_nurbs.py`: {work['n_surfaces']:,} twisted strand surfaces "
        f"({work['control_net'][0]} x {work['control_net'][1]} control nets, degree "
        f"{work['degree'][0]} x {work['degree'][1]}, {work['grid'][0]} x {work['grid'][1]} grid "
        f"with both ends, {work['n_points']:,} points), best of {work['repeats']} rounds in which "
        "the methods take turns (geomdl and splipy: a fifth of that; the copy floor alone in a "
        "tight loop, its buffers warm), BLAS pinned to one thread.",
        "",
        f"Machine: {machine['processor']}, {machine['cores']} cores, Python {machine['python']}, "
        f"numpy {machine['numpy']}, BLAS {', '.join(machine['blas']) or 'unknown'}.",
        "",
        "| method | time for all surfaces (ms) | M points/s | time / hairvtk float64 |",
        "|---|---:|---:|---:|",
    ]
    for name, row in results["timings"].items():
        lines.append(f"| {name} | {1e3 * row['seconds']:.2f} | "
                     f"{row['points_per_second'] / 1e6:.3g} | {row['seconds'] / ours:.3g}x |")
    speedups, floor, met = results["speedups"], results["times_copy_floor"], results["targets_met"]
    lines += [
        "",
        "Targets:",
        "",
        f"- at least 1000x geomdl: {speedups['geomdl']:,.0f}x "
        f"({'met' if met['geomdl'] else 'MISSED'});",
        f"- at least 3x scipy's batched NdBSpline: {speedups['scipy NdBSpline']:.2f}x "
        f"({'met' if met['scipy NdBSpline'] else 'MISSED'}); splipy: "
        f"{speedups['splipy']:.0f}x;",
        f"- within 20x of the copy floor: hairvtk takes {floor['np.copy']:.2f}x the "
        f"time of `np.copy` ({'met' if met['copy floor'] else 'MISSED'}); into a preallocated "
        f"`out=` it takes {floor['np.copyto into out=']:.2f}x `np.copyto`.",
        "",
        "Every peer agreed with hairvtk before timing (max abs difference): "
        + ", ".join(f"{k} {v:.2g}" for k, v in results["agreement_max_abs_difference"].items())
        + ".",
        "",
        f"geomdl is timed on the first {work['geomdl_subset']} surfaces and scaled to "
        f"{work['n_surfaces']:,}. splipy evaluates one `Surface` per strand. NdBSpline gets every "
        "surface's homogeneous net as trailing dimensions of `c` and one call for all surfaces; "
        "its time covers the call and the division by the weight, not building `c`, and leaves "
        "the result in scipy's (points, surfaces, 3) layout. hairvtk's times include input "
        "validation and building the basis matrices on every call. Writing into a "
        "preallocated `out=` measures slower than a new array here because, with the methods "
        "taking turns, that buffer has left the cache by the next call, while a new array "
        "reuses memory another method has just freed.",
    ]
    return lines


def markdown(results: dict) -> str:
    """A Markdown page: title, table and notes."""
    return "\n".join(["# NURBS evaluator benchmark", "", *markdown_lines(results), ""])


def main(argv=None) -> dict:
    """Run the benchmark, print it, write the files asked for; return the results.

    The returned dict (what ``--json`` writes, plus ``"markdown"``: the table
    as a list of lines) is what ``scripts/bench.py`` collects.
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", metavar="PATH", help="write the results as JSON")
    parser.add_argument("--markdown", metavar="PATH", help="write the results as a Markdown table")
    parser.add_argument("--repeats", type=int, default=50,
                        help="rounds of timings, best kept (default 50; geomdl, splipy: 1/5)")
    parser.add_argument("--surfaces", type=int, default=N_SURFACES,
                        help=f"number of strand surfaces (default {N_SURFACES})")
    parser.add_argument("--geomdl-subset", type=int, default=5,
                        help="surfaces geomdl evaluates, scaled up (default 5)")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    if args.surfaces < 1:
        parser.error(f"--surfaces must be >= 1, got {args.surfaces}")
    if not 1 <= args.geomdl_subset <= args.surfaces:
        parser.error(f"--geomdl-subset must be in [1, {args.surfaces}], got {args.geomdl_subset}")

    results = measure(args.surfaces, args.repeats, args.geomdl_subset)
    ours = results["timings"]["hairvtk float64"]["seconds"]
    width = max(len(name) for name in results["timings"])
    blas = ", ".join(results["machine"]["blas"])
    print(f"{results['workload']['n_points']:,} points; BLAS: {blas}")
    for name, row in results["timings"].items():
        print(f"{name:<{width}}  {1e3 * row['seconds']:9.2f} ms  "
              f"{row['points_per_second'] / 1e6:9.3g} M points/s  x{row['seconds'] / ours:.3g}")
    for name, speedup in results["speedups"].items():
        print(f"hairvtk float64 is {speedup:.3g}x faster than {name}")
    for name, multiple in results["times_copy_floor"].items():
        print(f"hairvtk float64 takes {multiple:.3g}x the time of {name}")
    print("targets met:", ", ".join(f"{k}: {v}" for k, v in results["targets_met"].items()))
    if args.json:
        write_text_atomic(args.json, json.dumps(results, indent=2) + "\n")
    if args.markdown:
        write_text_atomic(args.markdown, markdown(results))
    return {**results, "markdown": markdown_lines(results)}


if __name__ == "__main__":
    # Exit status 1 when a target is missed, so a script run can gate on it.
    sys.exit(0 if all(main()["targets_met"].values()) else 1)
