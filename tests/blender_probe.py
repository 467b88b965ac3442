"""Run by the Python that has bpy (tests/test_blender.py): what Blender sees of a file.

    python blender_probe.py blend FILE.blend OUT.npz         the .blend as Blender opens it
    python blender_probe.py abc FILE.abc BASE.blend OUT.npz  the .abc imported beside BASE's mesh

Both then run Blender's own Snap to Nearest Surface on the hair and save the roots and the
``surface_uv_coordinate`` before and after it, the positions, radius and other attributes.
"""

import sys

import bpy
import numpy as np


def curve_arrays(curves, matrix):
    """Curve offsets and points in world space (``matrix``: the object's)."""
    n = len(curves.curves)
    offsets = np.empty(n + 1, np.int32)
    curves.curve_offset_data.foreach_get("value", offsets)
    points = np.empty(len(curves.points) * 3, np.float32)
    curves.position_data.foreach_get("vector", points)
    matrix = np.array(matrix, dtype=np.float64)
    return offsets, (points.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]).astype(np.float32)


def attribute(curves, name):
    data = curves.attributes[name]
    width = {"FLOAT2": 2, "FLOAT_VECTOR": 3, "FLOAT_COLOR": 4}.get(data.data_type, 1)
    size = len(curves.points) if data.domain == "POINT" else len(curves.curves)
    values = np.empty(size * width, np.int32 if data.data_type == "INT" else np.float32)
    field = "value" if width == 1 else "color" if width == 4 else "vector"
    data.data.foreach_get(field, values)
    return values.reshape(size, width) if width > 1 else values


def main(kind, *args):
    out = {}
    if kind == "blend":
        path, target = args
        bpy.ops.wm.open_mainfile(filepath=path)
        hair = bpy.data.objects["Hair"]
    else:
        path, base_file, target = args
        bpy.ops.wm.open_mainfile(filepath=base_file)
        bpy.data.objects.remove(bpy.data.objects["Hair"])
        before = set(bpy.data.objects)
        bpy.ops.wm.alembic_import(filepath=path, scale=0.01)  # Alembic's centimetres to metres
        new = {o.name: o for o in bpy.data.objects if o not in before and o.type == "CURVES"}
        out["imported"] = np.array(sorted(len(o.data.curves) for o in new.values()))
        # the strands, and the guides again beside them (Blender names both after their Xform)
        hair = max(new.values(), key=lambda o: len(o.data.curves))
        out["imported_type"] = np.array(hair.type)
        bpy.context.view_layer.update()
        out["matrix"] = np.array(hair.matrix_world)
        hair.data.surface = bpy.data.objects["Base"]
        hair.data.surface_uv_map = "UVMap"
    curves = hair.data
    out["surface"] = np.array(curves.surface.name if curves.surface else "")
    out["surface_uv_map"] = np.array(curves.surface_uv_map)
    out["parent"] = np.array(hair.parent.name if hair.parent else "")
    out["names"] = np.array(sorted(a.name for a in curves.attributes))
    offsets, points = curve_arrays(curves, hair.matrix_world)
    out["offsets"], out["points"] = offsets, points
    for name in ("radius", "groom_id", "guide", "cluster_id", "surface_uv_coordinate", "color"):
        if name in curves.attributes:
            out[name] = attribute(curves, name)
    bpy.context.view_layer.objects.active = hair
    hair.select_set(True)
    with bpy.context.temp_override(active_object=hair, object=hair, selected_objects=[hair],
                                   selected_editable_objects=[hair]):
        out["snap"] = np.array(str(bpy.ops.curves.snap_curves_to_surface(attach_mode="NEAREST")))
    out["snapped_points"] = curve_arrays(curves, hair.matrix_world)[1]
    out["snapped_uv"] = attribute(curves, "surface_uv_coordinate")
    np.savez(target, **out)


if __name__ == "__main__":
    main(*sys.argv[1:])
