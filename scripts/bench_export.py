"""Writing hair: OBJ against VTK's writer, and ``.usdc``, ``.abc``, ``.blend`` against floors.

    python scripts/bench_export.py [--preset fig14] [--rounds 3] [--strands 100000] [--base B]
                                   [--points 32] [--only obj|curves] [--json out.json]

Curve files: a groom of ``--strands`` strands of ``--points`` control points is
grown once; ``Groom.save`` to ``.usdc`` (usd-core), ``.abc`` (alembic3d) and
``.blend`` (Blender's bpy, in the Python ``HAIRVTK_BPY_PYTHON`` names) is
timed, each against a minimal writer that writes the same values (the arrays
hairvtk's file holds, computed beforehand) with the same library in the same
run: usd-core's ``BasisCurves`` with its ``Vt`` arrays, alembic3d's
``OCurves`` with Imath arrays, and for ``.blend`` a fresh Blender process
that loads the arrays and saves them with the plainest bpy calls (hairvtk's
export starts one too). Target: at most 2x the floor plus 0.3 s. Taking
turns, best of ``--rounds``. Then where ``.usdc``'s time goes: the pipeline's
values, what the base mesh through the roots adds, and
``mesh_through_roots`` alone.

OBJ:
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


#: The target: at most this many times the floor, plus :data:`SLACK` seconds.
FACTOR, SLACK = 2.0, 0.3

_MINIMAL_BLEND = r"""
import sys, bpy, numpy as np
a = np.load(sys.argv[1])
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.preferences.filepaths.save_version = 0
mesh = bpy.data.meshes.new("Base")
mesh.vertices.add(len(a["base_points"])); mesh.vertices.foreach_set("co", a["base_points"].ravel())
f = a["base_faces"]; mesh.loops.add(f.size); mesh.loops.foreach_set("vertex_index", f.ravel())
mesh.polygons.add(len(f))
mesh.polygons.foreach_set("loop_start", np.arange(0, f.size, 3, dtype=np.int32))
mesh.uv_layers.new(name="UVMap").data.foreach_set("uv", a["base_loop_uv"].ravel())
base = bpy.data.objects.new("Base", mesh); bpy.context.scene.collection.objects.link(base)
hair = bpy.data.hair_curves.new("Hair"); hair.add_curves(a["counts"].tolist())
hair.position_data.foreach_set("vector", a["points"].ravel())
for key in a.files:
    if key.startswith(("point:", "curve:")):
        domain, name = key.split(":", 1); v = a[key]
        kind = {1: "INT" if v.dtype.kind == "i" else "FLOAT", 2: "FLOAT2", 3: "FLOAT_VECTOR",
                4: "FLOAT_COLOR"}[1 if v.ndim == 1 else v.shape[1]]
        at = hair.attributes.new(name, kind, "POINT" if domain == "point" else "CURVE")
        at.data.foreach_set("value" if v.ndim == 1 else "color" if v.shape[1] == 4 else "vector",
                            v.ravel())
obj = bpy.data.objects.new("Hair", hair); bpy.context.scene.collection.objects.link(obj)
hair.surface = base; hair.surface_uv_map = "UVMap"; obj.parent = base
bpy.ops.wm.save_as_mainfile(filepath=sys.argv[2], check_existing=False, compress=False)
"""


def _floor_usdc(groom, path):
    """usd-core writing what ``write_groom_usd`` writes (the values of
    :func:`hairvtk.io.pipeline.groom_attributes`, made beforehand) with the plainest calls."""
    import numpy as np
    from pxr import Sdf, Usd, UsdGeom, Vt

    from hairvtk.io.pipeline import groom_attributes

    values = groom_attributes(groom)
    points = values["points"]
    widths = np.ascontiguousarray(values["widths"].values, np.float32)
    pad = float(widths.max()) / 2
    extent = np.stack([points.min(0) - pad, points.max(0) + pad]).astype(np.float32)
    base = values["base"]
    types = {"texCoord2f": (Sdf.ValueTypeNames.TexCoord2fArray, Vt.Vec2fArray),
             "float3": (Sdf.ValueTypeNames.Float3Array, Vt.Vec3fArray),
             "point3f": (Sdf.ValueTypeNames.Point3fArray, Vt.Vec3fArray),
             "int": (Sdf.ValueTypeNames.IntArray, Vt.IntArray)}
    primvars = [(key, "int", values[key].values.astype(np.int32), "uniform")
                for key in ("groom_id", "groom_group_id", "groom_guide", "guide", "cluster_id")
                if key in values]
    if "groom_root_uv" in values:
        uv = np.ascontiguousarray(values["groom_root_uv"].values, np.float32)
        primvars += [("groom_root_uv", "texCoord2f", uv, "uniform"),
                     ("surface_uv_coordinate", "texCoord2f", uv, "uniform")]
    if "groom_color" in values:
        primvars.append(("groom_color", "float3", np.ascontiguousarray(
            values["groom_color"].values, np.float32), "vertex"))
    primvars.append(("rest_position", "point3f", points, "vertex"))

    def write():
        layer = Sdf.Layer.CreateNew(str(path), args={"format": "usdc"})
        stage = Usd.Stage.Open(layer)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
        UsdGeom.SetStageMetersPerUnit(stage, 0.01)
        stage.SetDefaultPrim(UsdGeom.Xform.Define(stage, "/Groom").GetPrim())
        hair = UsdGeom.Xform.Define(stage, "/Groom/Hair").GetPrim()
        hair.AddAppliedSchema("GroomAPI")
        for name, value in (("groom_version_major", 1), ("groom_version_minor", 5)):
            hair.CreateAttribute(f"userProperties:{name}", Sdf.ValueTypeNames.Int).Set(value)
        hair.CreateAttribute("userProperties:groom_tool", Sdf.ValueTypeNames.String).Set("floor")
        curves = UsdGeom.BasisCurves.Define(stage, "/Groom/Hair/Strands")
        curves.CreateTypeAttr(UsdGeom.Tokens.linear)
        curves.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(values["counts"]))
        curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
        curves.CreateWidthsAttr(Vt.FloatArray.FromNumpy(widths))
        curves.SetWidthsInterpolation(values["widths"].interpolation)
        curves.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(extent))
        api = UsdGeom.PrimvarsAPI(curves.GetPrim())
        for name, kind, data, interpolation in primvars:
            type_name, array = types[kind]
            api.CreatePrimvar(name, type_name, interpolation).Set(array.FromNumpy(data))
        if base is not None:
            mesh = UsdGeom.Mesh.Define(stage, "/Groom/Base")
            mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(base["points"]))
            mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(base["face_counts"]))
            mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(base["face_indices"]))
            mesh.CreateNormalsAttr(Vt.Vec3fArray.FromNumpy(base["normals"]))
            UsdGeom.PrimvarsAPI(mesh.GetPrim()).CreatePrimvar(
                "st", Sdf.ValueTypeNames.TexCoord2fArray, "vertex").Set(
                Vt.Vec2fArray.FromNumpy(base["uv"]))
            mesh.GetPrim().AddAppliedSchema("GroomBindingAPI")
            mesh.GetPrim().CreateRelationship("unreal:groomBinding:groom").SetTargets(
                [Sdf.Path("/Groom/Hair")])
        layer.Save()

    return write


def _floor_abc(groom, path):
    """alembic3d writing what ``write_groom_abc`` writes (the values of
    :func:`hairvtk.io.pipeline.groom_attributes`, made beforehand, in centimetres, Y up)."""
    import imath
    import numpy as np
    from alembic3d import Abc, AbcGeom

    from hairvtk.io.pipeline import groom_attributes

    values = groom_attributes(groom, base=False)
    points = values["points"]
    widths = np.broadcast_to(values["widths"].values, (len(points),)).astype(np.float32)
    params = [(key, imath.IntArray, "OInt32GeomParam", "OInt32GeomParamSample",
               values[key].values.astype(np.int32), "uniform")
              for key in ("groom_id", "groom_group_id", "groom_guide", "guide", "cluster_id")
              if key in values]
    if "groom_root_uv" in values:
        params.append(("groom_root_uv", imath.V2fArray, "OV2fGeomParam", "OV2fGeomParamSample",
                       values["groom_root_uv"].values, "uniform"))

    def array(kind, data):
        out = kind(len(data))
        np.asarray(out)[...] = data
        return out

    def write():
        archive = Abc.OArchive(str(path))
        xform = AbcGeom.OXform(archive.getTop(), "groom")
        user = xform.getSchema().getUserProperties()
        Abc.OInt16Property(user, "groom_version_major").setValue(1)
        Abc.OInt16Property(user, "groom_version_minor").setValue(5)
        Abc.OStringProperty(user, "groom_tool").setValue("minimal")
        schema = AbcGeom.OCurves(xform, "hair").getSchema()
        positions, vertex_counts = (array(imath.V3fArray, points),
                                    array(imath.IntArray, values["counts"]))
        held = array(imath.FloatArray, widths)
        schema.set(AbcGeom.OCurvesSchemaSample(
            positions, vertex_counts, AbcGeom.CurveType.kLinear,
            AbcGeom.CurvePeriodicity.kNonPeriodic,
            AbcGeom.OFloatGeomParamSample(held, AbcGeom.GeometryScope.kVertexScope),
            AbcGeom.OV2fGeomParamSample(), AbcGeom.ON3fGeomParamSample(),
            AbcGeom.BasisType.kNoBasis))
        uniform = AbcGeom.GeometryScope.kUniformScope
        for name, kind, param, sample, data, _ in params:
            held = array(kind, data)
            getattr(AbcGeom, param)(schema.getArbGeomParams(), name, False, uniform, 1).set(
                getattr(AbcGeom, sample)(held, uniform))

    return write


def _floor_blend(groom, path, folder):
    """A fresh Blender process writing what ``write_groom_blend`` writes, from its arrays."""
    import subprocess

    import numpy as np

    from hairvtk.io.blender import blend_arrays, blender_python

    python = blender_python()
    arrays = Path(folder) / "floor.npz"
    np.savez(arrays, **blend_arrays(groom))
    script = Path(folder) / "minimal_blend.py"
    script.write_text(_MINIMAL_BLEND)

    def write():
        subprocess.run([python, str(script), str(arrays), str(path)], check=True,
                       capture_output=True)

    return write


def bench_curves(n_strands: int = 100_000, n_points: int = 32, rounds: int = 3,
                 base: str = "plane") -> dict:
    """``Groom.save`` to ``.usdc``, ``.abc``, ``.blend`` against minimal writers (module text)."""
    import os
    import warnings

    from hairvtk import grow

    blender = Path(__file__).resolve().parents[1] / ".venv-blender" / "bin" / "python"
    if blender.exists():  # as tests/conftest.py: scripts/bootstrap.sh test's Blender
        os.environ.setdefault("HAIRVTK_BPY_PYTHON", str(blender))
    per_cluster = 100  # the file holds n_points points a strand (samples_along)
    with warnings.catch_warnings():  # long strands on a small base: said, not wanted here
        warnings.simplefilter("ignore")
        groom = grow(clusters=max(1, n_strands // per_cluster), strands_per_cluster=per_cluster,
                     parts=n_points - 1, samples_along=n_points, base=base, seed=1)
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for suffix, floor in ((".usdc", _floor_usdc), (".abc", _floor_abc),
                              (".blend", lambda g, p: _floor_blend(g, p, folder))):
            ours, theirs = Path(folder) / f"hairvtk{suffix}", Path(folder) / f"floor{suffix}"
            try:
                minimal = floor(groom, theirs)
            except Exception as error:  # noqa: BLE001 - a missing library: said, not timed
                results[suffix] = {"error": f"{type(error).__name__}: {error}"}
                continue
            times = {"hairvtk": [], "floor": []}
            for _ in range(rounds):
                start = time.perf_counter()
                groom.save(ours)
                times["hairvtk"].append(time.perf_counter() - start)
                start = time.perf_counter()
                minimal()
                times["floor"].append(time.perf_counter() - start)
            best = {name: min(values) for name, values in times.items()}
            target = FACTOR * best["floor"] + SLACK
            results[suffix] = {"seconds": best, "target": target,
                               "ratio": best["hairvtk"] / best["floor"],
                               "met": best["hairvtk"] <= target,
                               "bytes": {"hairvtk": ours.stat().st_size,
                                         "floor": theirs.stat().st_size}}
    if "error" not in results[".usdc"]:
        results[".usdc"]["parts"] = _save_parts(groom, rounds)
    return {"n_strands": groom.n_strands, "n_points": n_points, "base": base,
            "formats": results}


def _save_parts(groom, rounds):
    """Where ``Groom.save`` to ``.usdc`` spends its time: best of ``rounds``, taking turns.

    ``values`` is :func:`hairvtk.io.pipeline.groom_attributes` without the base mesh, ``base``
    what the base adds to it (:func:`hairvtk.groom.attach.mesh_through_roots` and the faces of
    no area dropped), ``attach`` that function alone.
    """
    from hairvtk.groom.attach import mesh_through_roots
    from hairvtk.io.pipeline import ROOT_TOLERANCE, groom_attributes, groom_size

    root_uv = groom.strands.curve_data.get("root_uv")
    tolerance = ROOT_TOLERANCE * groom_size(groom)
    steps = {"values": lambda: groom_attributes(groom, base=False),
             "with base": lambda: groom_attributes(groom),
             "attach": lambda: mesh_through_roots(groom.shape, groom.roots, root_uv,
                                                  tolerance=tolerance)}
    times = {name: [] for name in steps}
    for _ in range(rounds):
        for name, step in steps.items():
            start = time.perf_counter()
            step()
            times[name].append(time.perf_counter() - start)
    best = {name: min(values) for name, values in times.items()}
    return {"values": best["values"], "base": best["with base"] - best["values"],
            "attach": best["attach"]}


def markdown_curves(result: dict) -> list:
    lines = [f"{result['n_strands']:,} strands of {result['n_points']} points on a "
             f"{result['base']}, "
             f"`Groom.save` against a minimal writer of the same values with the same library "
             f"(target: {FACTOR:g}x the floor + {SLACK:g} s):", "",
             "| file | hairvtk (s) | floor (s) | ratio | target (s) | met | size (MB) |",
             "|---|---:|---:|---:|---:|:---:|---:|"]
    for suffix, r in result["formats"].items():
        if "error" in r:
            lines.append(f"| `{suffix}` | not run: {r['error']} | | | | | |")
            continue
        s = r["seconds"]
        lines.append(f"| `{suffix}` | {s['hairvtk']:.2f} | {s['floor']:.2f} | {r['ratio']:.1f}x | "
                     f"{r['target']:.2f} | {'yes' if r['met'] else '**no**'} | "
                     f"{r['bytes']['hairvtk'] / 1e6:.0f} |")
    parts = result["formats"].get(".usdc", {}).get("parts")
    if parts:
        lines += ["", f"Of `.usdc`'s time: the values {parts['values']:.2f} s, the base mesh "
                      f"{parts['base']:.2f} s more (`mesh_through_roots` alone "
                      f"{parts['attach']:.2f} s)."]
    return lines


def markdown(result: dict) -> list:
    s, b = result["seconds"], result["bytes"]
    return ["| writer | time (s) | size (MB) |", "|---|---:|---:|",
            f"| VTK `vtkOBJWriter` (17 digits, triangles) | {s['vtk']:.2f} | "
            f"{b['vtk'] / 1e6:.0f} |",
            f"| hairvtk `export(..., '.obj')` (numpy text, quads) | {s['hairvtk']:.2f} | "
            f"{b['hairvtk'] / 1e6:.0f} |",
            f"| **hairvtk against VTK** | **{result['speedup']:.1f}x faster** | "
            f"**{b['hairvtk'] / b['vtk']:.2f} of the size** |"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="fig14")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--strands", type=int, default=100_000)
    parser.add_argument("--points", type=int, default=32)
    parser.add_argument("--base", action="append", choices=("plane", "sphere", "torus"),
                        help="the base(s) grown on (default: plane and sphere; a sphere's mesh "
                             "gets a vertex at every root)")
    parser.add_argument("--only", choices=("obj", "curves"), default=None)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    result = {"markdown": []}
    with threadpool_limits(1):
        if args.only != "curves":
            result = bench(args.preset, args.rounds)
            s, b = result["seconds"], result["bytes"]
            print(f"OBJ of {args.preset} ({result['n_points']:,} points): hairvtk "
                  f"{s['hairvtk']:.2f} s, {b['hairvtk'] / 1e6:.0f} MB; VTK {s['vtk']:.2f} s, "
                  f"{b['vtk'] / 1e6:.0f} MB; {result['speedup']:.1f}x faster, "
                  f"{b['hairvtk'] / b['vtk']:.2f} of the size")
            result["markdown"] = markdown(result) + [""]
        if args.only != "obj":
            result["curves"] = []
            for base in args.base or ("plane", "sphere"):
                curves = bench_curves(args.strands, args.points, args.rounds, base)
                result["curves"].append(curves)
                table = markdown_curves(curves)
                print("\n".join(table), flush=True)
                result["markdown"] += table + [""]
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
