"""Path-traced hair (issue 23): Mitsuba 3's variants against VTK, and Blender Cycles beside them.

    python scripts/bench_pbr.py [--window-size 1024 768] [--spp 64]
                                [--variants llvm_ad_rgb scalar_rgb] [--strands 10000]
                                [--cycles-python PYTHON] [--images DIR] [--json out.json]

Two scenes, each at ``--window-size`` and ``--spp`` samples per pixel:

* **Figure 13** (the paper's 5,000 messy strands on a sphere, ``lod="full"``);
* **straight.hair**: Cem Yuksel's public ``straight.hair`` is not in this repository
  and cannot be fetched here (tests/test_file_colors.py makes its stand-in the same
  way), so a file like it is written with hairvtk's ``.hair`` writer: ``--strands``
  straight strands of 25 points hanging from a patch, radius 0.15 and the blond
  default colour of its header; it is read back with ``hairvtk.load`` and drawn in
  its own colour.

For each: the VTK render (``hairvtk.view.render``, the default look) and
``render(..., engine="mitsuba")`` on each variant, end to end (scene files, Mitsuba's
scene load and BVH, the passes, the PNG), once each (a path trace of minutes is
its own average). The first llvm_ad_rgb render of a process also compiles its
kernels (Dr.Jit caches them on disk, ``~/.drjit``); it is run once at a small
size first so the table shows the render, not the compilation.

Cycles: where a Python with Blender's ``bpy`` module is given (``--cycles-python``;
``pip install bpy`` gives Blender 5.0.1 for Python 3.11, 374 MB: in a virtual
environment of its own, since its numpy pin would downgrade the project's), the
groom is exported as USD (``hairvtk.io.export``: linear curves through the tube's points),
imported into Blender, given the Principled Hair BSDF (Chiang) with the same
melanin (Cycles' melanin amount ``1 - exp(-concentration)``, redness the
pheomelanin share), the same camera, a sun where the key light is and a world of
the same radiance, and rendered by Cycles on the CPU at the same samples per
pixel (no denoising, no adaptive sampling); the time is Cycles' render call
(import and setup reported apart).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

#: The stand-in for the public straight.hair (tests/test_file_colors.py's blond).
BLOND = (0.87, 0.74, 0.48)

CYCLES_CHILD = r"""
import json, math, sys, time
import bpy
job = json.loads(open(sys.argv[-1]).read())
start = time.perf_counter()
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.usd_import(filepath=job["usd"], apply_unit_conversion_scale=False)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = job["spp"]
scene.cycles.use_adaptive_sampling = False
scene.cycles.use_denoising = False
scene.cycles.max_bounces = job["max_depth"]
scene.render.resolution_x, scene.render.resolution_y = job["size"]
scene.render.resolution_percentage = 100
scene.render.film_transparent = False
scene.render.image_settings.file_format = "PNG"
scene.render.filepath = job["png"]
scene.view_settings.view_transform = "Standard"
hair = bpy.data.materials.new("hair"); hair.use_nodes = True
nodes = hair.node_tree.nodes; nodes.clear()
bsdf = nodes.new("ShaderNodeBsdfHairPrincipled")
bsdf.parametrization = "MELANIN"
bsdf.inputs["Melanin"].default_value = job["melanin"]
bsdf.inputs["Melanin Redness"].default_value = job["redness"]
out = nodes.new("ShaderNodeOutputMaterial")
hair.node_tree.links.new(bsdf.outputs[0], out.inputs["Surface"])
base = bpy.data.materials.new("base"); base.use_nodes = True
base_color = base.node_tree.nodes["Principled BSDF"].inputs["Base Color"]
base_color.default_value = (*job["base_color"], 1.0)
base.node_tree.nodes["Principled BSDF"].inputs["Roughness"].default_value = 1.0
counts = {"curves": 0, "meshes": 0}
to_blender = None  # the importer's Y-up -> Z-up turn: the hair's world matrix (identity in USD)
for obj in scene.objects:
    if obj.type in ("CURVES", "CURVE"):
        obj.data.materials.clear(); obj.data.materials.append(hair); counts["curves"] += 1
        to_blender = obj.matrix_world.copy()
    elif obj.type == "MESH":
        obj.data.materials.clear(); obj.data.materials.append(base); counts["meshes"] += 1
camera = bpy.data.cameras.new("camera")
camera.sensor_fit = "VERTICAL"
camera.angle_y = math.radians(job["view_angle"])
camera.clip_start, camera.clip_end = job["clip"]
cam = bpy.data.objects.new("camera", camera)
scene.collection.objects.link(cam)
scene.camera = cam
from mathutils import Matrix, Vector
eye, focus, up = (Vector(v) for v in (job["position"], job["focal_point"], job["view_up"]))
forward = (focus - eye).normalized(); right = forward.cross(up).normalized()
true_up = right.cross(forward)
cam.matrix_world = to_blender @ Matrix(((right.x, true_up.x, -forward.x, eye.x),
                                        (right.y, true_up.y, -forward.y, eye.y),
                                        (right.z, true_up.z, -forward.z, eye.z), (0, 0, 0, 1)))
sun = bpy.data.lights.new("key", "SUN"); sun.energy = job["key"]; sun.angle = 0.0
key = bpy.data.objects.new("key", sun); scene.collection.objects.link(key)
d = (to_blender.to_3x3() @ Vector(job["key_direction"])).normalized()
key.rotation_mode = "QUATERNION"
key.rotation_quaternion = Vector((0, 0, -1)).rotation_difference(d)
world = bpy.data.worlds.new("world"); scene.world = world; world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = job["environment"]
setup = time.perf_counter() - start
start = time.perf_counter()
bpy.ops.render.render(write_still=True)
print(json.dumps({"setup_s": setup, "render_s": time.perf_counter() - start, **counts}))
"""


def straight_file(path: Path, n_strands: int, n_points: int = 25) -> Path:
    """A stand-in for the public straight.hair: straight strands hanging from a patch."""
    from hairvtk.io.hair import write_hair

    rng = np.random.default_rng(0)
    side = 0.6 * np.sqrt(n_strands)
    roots = np.c_[rng.uniform(-side, side, n_strands), np.zeros(n_strands),
                  rng.uniform(-side, side, n_strands)]
    t = np.linspace(0.0, 1.0, n_points)
    drop = 6.0 * side
    bend = np.c_[np.zeros(n_points), -drop * t, 0.1 * drop * t**2]
    jitter = rng.normal(scale=0.02 * side, size=(n_strands, 1, 3))
    strands = roots[:, None, :] + bend[None] + jitter * t[None, :, None]
    return write_hair(path, strands, thickness=0.15, color=BLOND)


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    value = function(*args, **kwargs)
    return value, time.perf_counter() - start


def cycles(python, groom, usd_dir: Path, size, spp, png: Path):
    """Cycles rendering the USD export of ``groom`` in ``python`` (with bpy); its timings."""
    from hairvtk.io import export
    from hairvtk.view import melanin, pbr
    from hairvtk.view.camera import camera_dict
    from hairvtk.view.look import groom_look, make_look
    from hairvtk.view.scene import Scene

    scene = Scene(groom, lod="full", window_size=size, look=make_look())
    view = scene.view()
    usd = usd_dir / "groom.usdc"
    export(groom, usd, with_base=groom.base is not None)
    eumelanin, pheomelanin = melanin.groom_melanin(groom, groom_look(scene.look, groom))
    total = eumelanin + pheomelanin
    points = np.asarray(groom.spines).reshape(-1, 3)
    distance = float(np.max(np.linalg.norm(points - view.position, axis=1)))
    job = {"usd": str(usd), "png": str(png), "spp": int(spp), "size": list(size),
           "max_depth": pbr.MAX_DEPTH, "melanin": float(1.0 - np.exp(-total)),
           "redness": float(pheomelanin / total) if total > 0 else 0.0,
           "base_color": [float(c) for c in melanin.srgb_to_linear(scene.look.base_color)],
           "clip": [1e-3 * distance, 4.0 * distance], "key": pbr.KEY_IRRADIANCE,
           "key_direction": [float(x) for x in pbr._key_direction(view)],
           "environment": pbr.ENVIRONMENT, **camera_dict(view)}
    job_file = usd_dir / "job.json"
    job_file.write_text(json.dumps(job))
    child = usd_dir / "cycles_child.py"
    child.write_text(CYCLES_CHILD)
    start = time.perf_counter()
    done = subprocess.run([python, str(child), "--", str(job_file)], capture_output=True,
                          text=True, timeout=3600)
    total_s = time.perf_counter() - start
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    if done.returncode != 0 or not lines:
        tail = (done.stderr or done.stdout).strip().splitlines()[-3:]
        return {"error": " / ".join(tail) or f"exit status {done.returncode}"}
    return {**json.loads(lines[-1]), "total_s": total_s}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window-size", nargs=2, type=int, default=[1024, 768])
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--variants", nargs="+", default=["llvm_ad_rgb", "scalar_rgb"])
    parser.add_argument("--strands", type=int, default=10000,
                        help="strands of the straight.hair stand-in")
    parser.add_argument("--scenes", nargs="+", default=["fig13", "straight"])
    parser.add_argument("--cycles-python", default=None,
                        help="a Python with Blender's bpy module (pip install bpy)")
    parser.add_argument("--images", default=None, help="keep the pictures in this folder")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    import hairvtk
    from hairvtk import grow, load_preset
    from hairvtk.view import pbr, render

    size = tuple(args.window_size)
    results = {"window_size": list(size), "spp": args.spp, "scenes": {}}
    work = Path(tempfile.mkdtemp(prefix="bench-pbr-"))
    images = Path(args.images) if args.images else work
    images.mkdir(parents=True, exist_ok=True)
    if "llvm_ad_rgb" in args.variants:  # compile the kernels once, outside the table
        warm = grow(load_preset("fig13", clusters=4, strands_per_cluster=5))
        _, seconds = timed(render, warm, window_size=(64, 48), engine="mitsuba", spp=2,
                           variant="llvm_ad_rgb")
        results["llvm_warm_up_s"] = seconds
        print("llvm_ad_rgb warm-up (64 x 48, 2 spp, kernels compiled or read "
              f"back): {seconds:.1f} s")
    for name in args.scenes:
        if name == "fig13":
            groom = grow(load_preset("fig13"))
        else:
            groom = hairvtk.load(straight_file(work / "straight.hair", args.strands))
        row = {"strands": groom.n_strands}
        _, row["vtk_s"] = timed(render, groom, images / f"{name}_vtk.png", window_size=size)
        _, row["vtk_auto_s"] = timed(render, groom, window_size=size, lod="auto")
        print(f"{name}: {groom.n_strands} strands, VTK {row['vtk_s']:.2f} s (auto "
              f"{row['vtk_auto_s']:.2f} s)")
        for variant in args.variants:
            chosen = pbr.choose_variant(variant)
            if chosen != variant:
                row[variant] = {"error": f"fell back to {chosen}"}
                continue
            _, seconds = timed(render, groom, images / f"{name}_mitsuba_{variant}.png",
                               window_size=size, engine="mitsuba", spp=args.spp, variant=variant)
            row[variant] = {"s": seconds}
            print(f"  mitsuba {variant}: {seconds:.1f} s")
        if args.cycles_python:
            row["cycles"] = cycles(args.cycles_python, groom, work, size, args.spp,
                                   images / f"{name}_cycles.png")
            print(f"  cycles: {row['cycles']}")
        results["scenes"][name] = row
    results["markdown"] = markdown(results)
    print("\n".join(results["markdown"]))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return results


def markdown(results) -> list:
    w, h = results["window_size"]
    lines = [f"{w} x {h}, {results['spp']} samples per pixel (Mitsuba and Cycles); VTK's render "
             f"of the same scene beside them. End to end: scene files, loading, the BVH, the "
             f"passes, the PNG.", "",
             "| scene | strands | VTK (full / auto) | Mitsuba llvm_ad_rgb | Mitsuba scalar_rgb "
             "| Cycles (CPU) |", "|---|---:|---:|---:|---:|---:|"]
    for name, row in results["scenes"].items():
        def cell(key):
            value = row.get(key)
            if value is None:
                return "not run"
            if "error" in value:
                return value["error"]
            return f"{value['s']:.1f} s"
        cyc = row.get("cycles")
        if cyc is None:
            cycles_cell = "bpy not given"
        elif "error" in cyc:
            cycles_cell = f"failed: {cyc['error'][:80]}"
        else:
            cycles_cell = f"{cyc['render_s']:.1f} s (+{cyc['setup_s']:.1f} s import)"
        lines.append(f"| {name} | {row['strands']:,} | {row['vtk_s']:.2f} s / "
                     f"{row['vtk_auto_s']:.2f} s "
                     f"| {cell('llvm_ad_rgb')} | {cell('scalar_rgb')} | {cycles_cell} |")
    if "llvm_warm_up_s" in results:
        lines += ["", f"llvm_ad_rgb's first render in a process (64 x 48, 2 spp: its kernels "
                      f"compiled, or read from Dr.Jit's cache): {results['llvm_warm_up_s']:.1f} s."]
    return lines


if __name__ == "__main__":
    main()
