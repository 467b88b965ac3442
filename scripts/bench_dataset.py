"""``hairvtk dataset``: 16 views of the paper's Figure 13 at 1000 x 1000, against one picture.

    python scripts/bench_dataset.py [--preset fig13] [--views 16] [--size 1000 1000]
                                    [--rounds 2] [--json out.json]

The preset's groom is grown once and one picture of it is rendered first (EGL started,
imports done). Then, in this process and taking turns: the baseline, the dataset's 16 colour
pictures alone (the same cameras and groom, one plotter: what the images cost without the
masks, orientation, depth and files), and ``write_dataset(groom, folder, n_views=16)`` into a
temporary folder. Printed: the best time of each, their ratio, and the command end to end
(``hairvtk dataset PRESET -o DIR --views 16``, a fresh process: imports, growing, EGL, the
progress bar off) once. The 1-minute load average is printed before and after: these
machines are shared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def bench(preset: str = "fig13", views: int = 16, size=(1000, 1000), rounds: int = 2) -> dict:
    import numpy as np

    from hairvtk import grow, load_preset
    from hairvtk.view import dataset
    from hairvtk.view.actors import apply_camera
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import SceneView, still_picture

    groom = grow(load_preset(preset), tessellate=False)
    still_picture(Scene(groom, lod="auto", window_size=size))  # warm: EGL, imports, shaders
    times = {"pictures": [], "dataset": []}
    with tempfile.TemporaryDirectory() as folder:
        for r in range(rounds):
            # the baseline: the same cameras' colour pictures alone, one plotter
            drawn = dataset.dataset_groom(groom)
            center, radius = dataset._bounds_sphere(drawn, drawn.base)
            cameras = dataset.sphere_views(center, radius, views, rng=np.random.default_rng(r),
                                           window_size=size)
            start = time.perf_counter()
            scene = Scene(drawn, lod="auto", window_size=size)
            shown = SceneView.open(scene, off_screen=True)
            pl = shown.plotter
            for view in cameras:
                apply_camera(pl, view)
                shown.draw(view)
                pl.render_window.Render()
                pl.screenshot(return_img=True)
            shown.close()
            times["pictures"].append(time.perf_counter() - start)
            start = time.perf_counter()
            dataset.write_dataset(groom, Path(folder) / f"d{r}", n_views=views, window_size=size,
                                  seed=r, progress=False)
            times["dataset"].append(time.perf_counter() - start)
    best = {name: min(values) for name, values in times.items()}
    return {"preset": preset, "views": views, "size": list(size), "n_strands": groom.n_strands,
            "samples_along": dataset.dataset_groom(groom).samples_along,
            "seconds": best, "all_seconds": times,
            "dataset_over_pictures": best["dataset"] / best["pictures"]}


def end_to_end(preset: str, views: int, size) -> float:
    """``hairvtk dataset`` in a fresh process, wall time."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "hairvtk", "dataset", preset, "-o",
                        str(Path(folder) / "d"), "--views", str(views), "--window-size",
                        str(size[0]), str(size[1])], check=True, capture_output=True)
        return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="fig13")
    parser.add_argument("--views", type=int, default=16)
    parser.add_argument("--size", type=int, nargs=2, default=(1000, 1000))
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    load_before = os.getloadavg()[0]
    result = bench(args.preset, args.views, tuple(args.size), args.rounds)
    result["end_to_end"] = end_to_end(args.preset, args.views, tuple(args.size))
    result["load"] = [load_before, os.getloadavg()[0]]
    s = result["seconds"]
    print(f"{args.views} views of {args.preset} ({result['n_strands']:,} strands, "
          f"{result['samples_along']} samples along) at {args.size[0]}x{args.size[1]}: "
          f"{s['dataset']:.1f} s in process, {result['end_to_end']:.1f} s end to end (a fresh "
          f"process); the {args.views} colour pictures alone {s['pictures']:.1f} s; the dataset "
          f"costs {result['dataset_over_pictures']:.2f}x its pictures; load "
          f"{result['load'][0]:.1f} before, {result['load'][1]:.1f} after")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
