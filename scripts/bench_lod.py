"""Level of detail, measured: full against auto against lines, in one process.

Renders the paper's 5,000-strand figure (preset ``fig13``) off-screen at
1024x768 at every level of detail, compares the pictures with SSIM
(scikit-image) and times them, then renders a 100,000-strand groom
(``fig13`` with 2,000 clusters) at ``auto`` and ``lines``, and each of the six
paper figures once at ``full`` and ``auto`` (SSIM and speed-up). Times are the best
of ``--repeats`` runs after a warm-up render (wall clock, and the process's
CPU time, which counts llvmpipe's threads). Prints ratios against the
5,000-strand ``full`` render measured in the same run.

Targets (issue 6): ``full / auto >= 3`` with SSIM >= 0.97 on 5,000 strands;
``auto(100k) / full(5k) <= 3``.

Usage::

    .venv/bin/python scripts/bench_lod.py [--repeats 3] [--json out.json] [--strands-100k 100000]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np


def timed(function, repeats):
    """Best wall and CPU seconds of ``repeats`` calls, and the last result."""
    walls, cpus, result = [], [], None
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        result = function()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return min(walls), min(cpus), result


def ssim(a, b):
    from skimage.color import rgb2gray
    from skimage.metrics import structural_similarity

    return (float(structural_similarity(a, b, channel_axis=2)),
            float(structural_similarity(rgb2gray(a), rgb2gray(b), data_range=1.0)))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--window-size", type=int, nargs=2, default=(1024, 768))
    parser.add_argument("--clusters-big", type=int, default=2000,
                        help="clusters of the big groom (x 50 strands; default 2000 = 100,000)")
    parser.add_argument("--json", default=None, help="also write the numbers here")
    parser.add_argument("--save", default=None, help="folder to save the pictures in")
    args = parser.parse_args(argv)

    try:
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)  # OpenBLAS with 2 threads is erratic here (MACHINE-NOTES)
    except ImportError:
        pass
    import hairvtk
    from hairvtk.groom.presets import load_preset
    from hairvtk.mesh.lod_plan import plan_samples
    from hairvtk.view import default_camera, render

    size = tuple(args.window_size)
    results = {"window_size": list(size), "repeats": args.repeats}

    start = time.perf_counter()
    groom = hairvtk.grow(load_preset("fig13"))
    results["grow_5k_s"] = time.perf_counter() - start
    _ = groom.surface
    render(groom, window_size=(320, 240), lod="auto")  # warm-up: EGL, shaders
    render(groom, window_size=(320, 240), lod="full")

    view = default_camera(groom, size)
    plan = plan_samples(groom, size, view)
    full_triangles = (groom.n_strands * 2 * (groom.params.samples_along - 1)
                      * (groom.params.samples_around - 1))
    results["triangles_5k"] = {"full": full_triangles, "auto": plan.n_triangles,
                               "auto_samples_along": np.bincount(plan.samples_along).tolist(),
                               "auto_samples_around": np.bincount(plan.samples_around).tolist()}
    images = {}
    for lod in ("full", "auto", "lines"):
        wall, cpu, images[lod] = timed(lambda: render(groom, window_size=size, lod=lod),
                                       args.repeats)
        results[f"render_5k_{lod}"] = {"wall_s": wall, "cpu_s": cpu}
        print(f"5,000 strands  {lod:5s}  wall {wall:6.2f} s  cpu {cpu:6.2f} s", flush=True)
    for lod in ("auto", "lines"):
        rgb, gray = ssim(images["full"], images[lod])
        results[f"ssim_5k_{lod}"] = {"rgb": rgb, "gray": gray}
    if args.save:
        from hairvtk.io import save_png

        for lod, image in images.items():
            save_png(f"{args.save}/lod_5k_{lod}.png", image)

    # every paper figure, once: does auto look the same, and how much faster is it?
    results["presets"] = {}
    for name in ("fig11", "fig12", "fig13", "fig14", "fig15", "fig16"):
        preset = hairvtk.grow(load_preset(name))
        wall_full, _, full = timed(lambda: render(preset, window_size=size), 1)
        wall_auto, _, auto = timed(lambda: render(preset, window_size=size, lod="auto"), 1)
        rgb, _ = ssim(full, auto)
        results["presets"][name] = {"full_s": wall_full, "auto_s": wall_auto, "ssim_auto": rgb}
        print(f"{name}: full {wall_full:5.2f} s, auto {wall_auto:5.2f} s "
              f"({wall_full / wall_auto:4.1f}x), SSIM {rgb:.4f}", flush=True)

    big_params = load_preset("fig13", clusters=args.clusters_big)
    start = time.perf_counter()
    big = hairvtk.grow(big_params, tessellate=False)  # auto samples its own surfaces
    results["grow_big_s"] = time.perf_counter() - start
    results["big_strands"] = big.n_strands
    big_plan = plan_samples(big, size, default_camera(big, size))
    results["triangles_big_auto"] = big_plan.n_triangles
    for lod in ("auto", "lines"):
        wall, cpu, image = timed(lambda: render(big, window_size=size, lod=lod),
                                 max(1, args.repeats - 1))
        results[f"render_big_{lod}"] = {"wall_s": wall, "cpu_s": cpu}
        print(f"{big.n_strands:,} strands  {lod:5s}  wall {wall:6.2f} s  cpu {cpu:6.2f} s",
              flush=True)
        if args.save:
            save_png(f"{args.save}/lod_big_{lod}.png", image)

    full = results["render_5k_full"]
    ratios = {
        "full_over_auto_5k_wall": full["wall_s"] / results["render_5k_auto"]["wall_s"],
        "full_over_auto_5k_cpu": full["cpu_s"] / results["render_5k_auto"]["cpu_s"],
        "full_over_lines_5k_wall": full["wall_s"] / results["render_5k_lines"]["wall_s"],
        "auto_big_over_full_5k_wall": results["render_big_auto"]["wall_s"] / full["wall_s"],
        "auto_big_over_full_5k_cpu": results["render_big_auto"]["cpu_s"] / full["cpu_s"],
        "auto_big_with_grow_over_full_5k_with_grow":
            (results["grow_big_s"] + results["render_big_auto"]["wall_s"])
            / (results["grow_5k_s"] + full["wall_s"]),
    }
    results["ratios"] = ratios
    t5 = results["triangles_5k"]
    print()
    print(f"triangles, 5,000 strands: full {t5['full']:,}, auto {t5['auto']:,} "
          f"({t5['full'] / t5['auto']:.1f}x fewer); {big.n_strands:,} strands auto "
          f"{results['triangles_big_auto']:,}")
    print(f"SSIM against full (rgb / gray): auto {results['ssim_5k_auto']['rgb']:.4f} / "
          f"{results['ssim_5k_auto']['gray']:.4f}, lines {results['ssim_5k_lines']['rgb']:.4f} / "
          f"{results['ssim_5k_lines']['gray']:.4f}   (target auto >= 0.97)")
    print(f"full / auto, 5,000 strands: {ratios['full_over_auto_5k_wall']:.2f}x wall, "
          f"{ratios['full_over_auto_5k_cpu']:.2f}x cpu   (target >= 3)")
    print(f"full / lines, 5,000 strands: {ratios['full_over_lines_5k_wall']:.2f}x wall")
    print(f"auto {big.n_strands:,} / full 5,000: {ratios['auto_big_over_full_5k_wall']:.2f}x wall, "
          f"{ratios['auto_big_over_full_5k_cpu']:.2f}x cpu   (target <= 3); with growing: "
          f"{ratios['auto_big_with_grow_over_full_5k_with_grow']:.2f}x "
          f"(grow {results['grow_5k_s']:.2f} s / {results['grow_big_s']:.2f} s)")
    worst = min(p["ssim_auto"] for p in results["presets"].values())
    print(f"lowest SSIM of auto against full over fig11-fig16: {worst:.4f}")
    ok = (ratios["full_over_auto_5k_wall"] >= 3 and results["ssim_5k_auto"]["rgb"] >= 0.97
          and ratios["auto_big_over_full_5k_wall"] <= 3 and worst >= 0.97)
    print("targets met" if ok else "TARGETS NOT MET")
    if args.json:
        from hairvtk.io import write_text_atomic

        write_text_atomic(args.json, json.dumps(results, indent=2) + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
