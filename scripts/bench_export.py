"""Writing hair as OBJ: hairvtk's writer against VTK's ``vtkOBJWriter``, on the same mesh.

    python scripts/bench_export.py [--preset fig14] [--rounds 3] [--json out.json]

The preset's groom is grown once; then, in this process and taking turns,
``hairvtk.export(groom, "hair.obj")`` (positions to a thousandth of the
thinnest strand's radius, normals and texture coordinates to 4 places,
quads, text made by numpy: ``hairvtk/io/_text.py``) and
``hairvtk.io.meshes.write_mesh(groom.surface, "vtk.obj")`` (VTK's writer:
17 significant digits, triangles) write into a temporary folder. Printed:
the best time of each, their ratio and the files' sizes.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path


def bench(preset: str = "fig14", rounds: int = 3) -> dict:
    from hairvtk import grow, load_preset
    from hairvtk.io import export
    from hairvtk.io.meshes import write_mesh

    groom = grow(load_preset(preset))
    surface = groom.surface
    times = {"hairvtk": [], "vtk": []}
    with tempfile.TemporaryDirectory() as folder:
        ours, theirs = Path(folder) / "hair.obj", Path(folder) / "vtk.obj"
        for _ in range(rounds):
            start = time.perf_counter()
            export(groom, ours)
            times["hairvtk"].append(time.perf_counter() - start)
            start = time.perf_counter()
            write_mesh(surface, theirs)
            times["vtk"].append(time.perf_counter() - start)
        sizes = {"hairvtk": ours.stat().st_size, "vtk": theirs.stat().st_size}
    best = {name: min(values) for name, values in times.items()}
    return {"preset": preset, "n_points": surface.n_points, "seconds": best,
            "speedup": best["vtk"] / best["hairvtk"], "bytes": sizes}


def markdown(result: dict) -> list:
    s, b = result["seconds"], result["bytes"]
    return ["| writer | time (s) | size (MB) |", "|---|---:|---:|",
            f"| VTK `vtkOBJWriter` (17 digits, triangles) | {s['vtk']:.2f} | {b['vtk'] / 1e6:.0f} |",
            f"| hairvtk `export(..., '.obj')` (numpy text, quads) | {s['hairvtk']:.2f} | "
            f"{b['hairvtk'] / 1e6:.0f} |",
            f"| **hairvtk against VTK** | **{result['speedup']:.1f}x faster** | "
            f"**{b['hairvtk'] / b['vtk']:.2f} of the size** |"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="fig14")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    result = bench(args.preset, args.rounds)
    s, b = result["seconds"], result["bytes"]
    print(f"OBJ of {args.preset} ({result['n_points']:,} points): hairvtk {s['hairvtk']:.2f} s, "
          f"{b['hairvtk'] / 1e6:.0f} MB; VTK {s['vtk']:.2f} s, {b['vtk'] / 1e6:.0f} MB; "
          f"{result['speedup']:.1f}x faster, {b['hairvtk'] / b['vtk']:.2f} of the size")
    result["markdown"] = markdown(result)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
