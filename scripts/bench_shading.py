"""Hair shading, measured in one process: Kajiya-Kay with the groom's occlusion against Phong.

Renders the paper's Figure 13 (preset ``fig13``, 5,000 strands) off-screen at
1024x768, at ``lod="full"`` and ``"auto"``, with

- ``phong``: VTK's Phong lighting in one colour (the look before hair shading);
- ``hair``: Kajiya-Kay along the NURBS tangents, gradient, spread and the
  groom's occlusion (the default);
- ``hair, no occlusion``: the same without the occlusion term;
- ``hair + ssao``: pyvista's screen-space ambient occlusion instead of the groom's.

Times are the best of ``--repeats`` whole ``render`` calls (scene, per-point
colours and occlusion, first frame with SSAA, read back) after a warm-up;
ratios are against ``phong`` at the same level of detail. Also times the
occlusion term alone (``occlusion_samples``) and, with ``--compare FILE.png``,
writes phong and hair side by side.

Usage::

    .venv/bin/python scripts/bench_shading.py [--repeats 2] [--json out.json]
        [--compare docs/images/shading.png]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

VARIANTS = (("phong", {"shading": "phong"}), ("hair", {}),
            ("hair, no occlusion", {"occlusion": "none"}), ("hair + ssao", {"occlusion": "ssao"}))


def timed(function, repeats):
    walls, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        walls.append(time.perf_counter() - start)
    return min(walls), result


def side_by_side(phong, hair, path):
    """The two pictures with their labels, written as PNG."""
    from hairvtk.io import save_png
    from hairvtk.view.paper import _label

    image = np.concatenate([_label(phong, "phong (before)"), _label(hair, "hair shading")], axis=1)
    save_png(path, image, metadata={"hairvtk:figure": "phong and hair shading, Figure 13"})


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--window-size", type=int, nargs=2, default=(1024, 768))
    parser.add_argument("--json", default=None)
    parser.add_argument("--compare", default=None, help="write phong | hair side by side here")
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    from hairvtk import grow
    from hairvtk.groom.presets import load_preset
    from hairvtk.view import render
    from hairvtk.view.occlusion import occlusion_samples

    size = tuple(args.window_size)
    with threadpool_limits(1):
        groom = grow(load_preset("fig13"))
        groom.surface  # noqa: B018  (the mesh is built once, for every variant)
        render(groom, window_size=(64, 48), lod="auto")  # warm up: shaders, imports
        occlusion_s, _ = timed(lambda: occlusion_samples(groom), 3)
        rows, pictures = [], {}
        for lod in ("full", "auto"):
            base = None
            for name, options in VARIANTS:
                seconds, image = timed(lambda: render(groom, window_size=size, lod=lod, **options),
                                       args.repeats)
                pictures[(lod, name)] = image
                base = seconds if base is None else base
                rows.append({"lod": lod, "variant": name, "seconds": round(seconds, 3),
                             "vs_phong": round(seconds / base, 2),
                             "mean_brightness": round(float(image.mean()), 1)})
                print(f"{lod:5s} {name:20s} {seconds:6.2f} s  {seconds / base:5.2f}x phong",
                      flush=True)
    if args.compare:
        side_by_side(pictures[("full", "phong")], pictures[("full", "hair")], args.compare)
    lines = ["Figure 13 (5,000 strands), 1024 x 768, best of "
             f"{args.repeats} whole `render` calls; occlusion term alone "
             f"{occlusion_s * 1e3:.0f} ms.", "",
             "| lod | shading | render | vs phong | mean brightness |", "|---|---|---|---|---|"]
    lines += [f"| {r['lod']} | {r['variant']} | {r['seconds']:.2f} s | {r['vs_phong']:.2f}x | "
              f"{r['mean_brightness']} |" for r in rows]
    result = {"rows": rows, "occlusion_s": round(occlusion_s, 4), "markdown": lines}
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(result, handle, indent=2)
    print("\n".join(lines))
    return result


if __name__ == "__main__":
    main()
