"""Run by a Python that has Blender's ``bpy`` (:mod:`hairvtk.io.blender`): arrays in, a file out.

    python _blender_child.py ARRAYS.npz OUT.blend

It imports only ``bpy`` and numpy (the Blender Python may have no hairvtk):
the arrays are already in Blender's frame (Z up, metres). It makes the base
``Mesh`` object with its UV map, and a hair ``Curves`` object attached to it
as Blender's own "Add Empty Hair" does (``surface``, ``surface_uv_map``, the
object parented to the surface), with ``surface_uv_coordinate``, ``radius``
and the other arrays as attributes, then saves the file. Errors are one line
on stderr and exit status 3.
"""

import sys


def build(arrays):
    """The scene of ``arrays`` in the current (empty) Blender file; returns the hair object."""
    import bpy
    import numpy as np

    scene = bpy.context.scene
    scene.unit_settings.system = "METRIC"
    base = None
    if "base_points" in arrays:
        points, faces = arrays["base_points"], arrays["base_faces"]
        mesh = bpy.data.meshes.new("Base")
        mesh.vertices.add(len(points))
        mesh.vertices.foreach_set("co", np.ascontiguousarray(points, np.float32).ravel())
        mesh.loops.add(faces.size)
        mesh.loops.foreach_set("vertex_index", np.ascontiguousarray(faces, np.int32).ravel())
        mesh.polygons.add(len(faces))
        mesh.polygons.foreach_set("loop_start", np.arange(0, faces.size, faces.shape[1],
                                                          dtype=np.int32))
        uv = mesh.uv_layers.new(name=str(arrays["uv_map"]))
        uv.data.foreach_set("uv", np.ascontiguousarray(arrays["base_loop_uv"], np.float32).ravel())
        mesh.update()
        mesh.validate(verbose=False)
        base = bpy.data.objects.new("Base", mesh)
        scene.collection.objects.link(base)
    hair = bpy.data.hair_curves.new("Hair")
    counts = arrays["counts"]
    hair.add_curves(counts.tolist())
    hair.position_data.foreach_set("vector", np.ascontiguousarray(arrays["points"], np.float32)
                                   .ravel())
    for key in arrays.files:
        if not key.startswith(("point:", "curve:")):
            continue
        domain, name = key.split(":", 1)
        values = arrays[key]
        width = 1 if values.ndim == 1 else values.shape[1]
        kind = {(True, 1): "INT", (False, 1): "FLOAT", (False, 2): "FLOAT2",
                (False, 3): "FLOAT_VECTOR", (False, 4): "FLOAT_COLOR"}[values.dtype.kind in "iub",
                                                                       width]
        attribute = hair.attributes.get(name) or hair.attributes.new(
            name, kind, "POINT" if domain == "point" else "CURVE")
        field = ("value" if width == 1 else "vector" if width in (2, 3) else "color")
        attribute.data.foreach_set(field, np.ascontiguousarray(
            values, np.int32 if kind == "INT" else np.float32).ravel())
    obj = bpy.data.objects.new("Hair", hair)
    scene.collection.objects.link(obj)
    if base is not None:  # attached: what Blender's hair tools (snap, sculpt, deform) use
        hair.surface = base
        hair.surface_uv_map = str(arrays["uv_map"])
        obj.parent = base
    return obj


def main(argv):
    import bpy
    import numpy as np

    source, target = argv
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 beside it
    with np.load(source, allow_pickle=False) as arrays:
        build(arrays)
    bpy.ops.wm.save_as_mainfile(filepath=target, check_existing=False, compress=False)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Exception as error:  # one line for the caller
        print(f"{type(error).__name__}: {' '.join(str(error).split())}"[:300], file=sys.stderr)
        sys.exit(3)
