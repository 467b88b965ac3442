"""Pictures in tiles, measured: one frame against the same picture drawn in tiles, in one process.

Renders the paper's Figure 13 (preset ``fig13``, 5,000 strands) off-screen with
SSAA at ``--window-size`` (default 2048 x 1536, which this context draws in one
frame), first in one frame, then as the tiles it would be drawn in were the
OpenGL context's limit ``--limit`` pixels (default 2048: 4 tiles under SSAA's
sqrt(5)). Times are the best of ``--repeats`` whole ``render`` calls after a
warm-up; the ratio is tiles over one frame. Also prints how far the stitched
picture is from the single frame (mean of the largest channel difference, grey
levels a pixel).

Usage::

    .venv/bin/python scripts/bench_tiles.py [--repeats 2] [--lod full] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np


def timed(function, repeats):
    walls, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        walls.append(time.perf_counter() - start)
    return min(walls), result


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--window-size", type=int, nargs=2, default=(2048, 1536))
    parser.add_argument("--limit", type=int, default=2048)
    parser.add_argument("--lod", default="full")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    import hairvtk.mesh._vtk as vtk_edge
    from hairvtk import grow
    from hairvtk.groom.presets import load_preset
    from hairvtk.view.pictures import SSAA_SCALE, tile_layout
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import still_picture

    size = tuple(args.window_size)
    with threadpool_limits(1):
        groom = grow(load_preset("fig13"))
        scene = Scene(groom, window_size=size, lod=args.lod)
        still_picture(scene)  # warm-up: shaders, EGL
        one_time, one = timed(lambda: still_picture(scene), args.repeats)
        real = vtk_edge.framebuffer_limit
        vtk_edge.framebuffer_limit = lambda render_window: (args.limit, args.limit)
        try:
            tiles_time, tiled = timed(lambda: still_picture(scene), args.repeats)
        finally:
            vtk_edge.framebuffer_limit = real
    side = int(args.limit / SSAA_SCALE)
    _, tiles = tile_layout(size, (side, side))
    difference = float(np.abs(one.astype(int) - tiled.astype(int)).max(axis=-1).mean())
    result = {"window_size": list(size), "lod": args.lod, "limit": args.limit,
              "tiles": len(tiles), "one_frame_s": round(one_time, 3),
              "tiles_s": round(tiles_time, 3), "ratio": round(tiles_time / one_time, 2),
              "mean_difference": round(difference, 2)}
    print(f"Figure 13 at {size[0]} x {size[1]}, lod={args.lod}, SSAA: one frame "
          f"{one_time:.2f} s, {len(tiles)} tiles {tiles_time:.2f} s "
          f"({tiles_time / one_time:.2f}x); stitched against one frame: "
          f"{difference:.2f} grey levels a pixel")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=2)
    return result


if __name__ == "__main__":
    main()
