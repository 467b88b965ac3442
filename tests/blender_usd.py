"""Run by the ``bpy`` wheel's Python (tests/test_usd_blender.py): import USD grooms into a real
Blender and save what it made.

    python blender_usd.py OUT.npz FILE.usd[c|a] [FILE ...]

For file ``i`` (each into an empty scene, ``bpy.ops.wm.usd_import`` with its defaults):
``i:objects`` the objects' names, types and parents; of the hair curves object ``Strands``:
``i:curves`` the curve offsets, ``i:position``, ``i:radius``, ``i:rest_position``,
``i:surface_uv_coordinate``, ``i:groom_id``, ``i:guide``; ``i:uv_maps`` of the mesh ``Base``;
and with the curves attached to the base (``surface`` and ``surface_uv_map`` set, as a groom
made in Blender has them) their positions after Snap to Deformed Surface and Snap to Nearest
Surface (``i:snap_deform``, ``i:snap_nearest``); ``i:frames`` the scene's frame range and
``i:position@F`` the curves evaluated at frame ``F`` (its first, middle and last).
"""

import json
import sys

import bpy
import numpy as np


def read(attributes, name, width, kind):
    if name not in attributes:
        return None
    data = attributes[name].data
    out = np.zeros(len(data) * width, dtype=kind)
    key = {1: "value", 2: "vector", 3: "vector"}[width]
    data.foreach_get(key, out)
    return out.reshape(-1, width) if width > 1 else out


def positions(curves):
    return read(curves.attributes, "position", 3, np.float32)


def main(out, files):
    saved = {}
    for i, path in enumerate(files):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        result = bpy.ops.wm.usd_import(filepath=path)
        saved[f"{i}:result"] = np.array(sorted(result))
        saved[f"{i}:objects"] = np.array(json.dumps(
            [[o.name, o.type, o.parent.name if o.parent else ""] for o in bpy.data.objects]))
        hair = bpy.data.objects.get("Strands")
        if hair is None or hair.type != "CURVES":
            continue
        curves = hair.data
        saved[f"{i}:curves"] = np.array([c.first_point_index for c in curves.curves]
                                        + [len(curves.points)], np.int64)
        saved[f"{i}:position"] = positions(curves)
        for name, width, kind in (("radius", 1, np.float32), ("rest_position", 3, np.float32),
                                  ("surface_uv_coordinate", 2, np.float32),
                                  ("groom_id", 1, np.int32), ("guide", 1, np.int32)):
            values = read(curves.attributes, name, width, kind)
            if values is not None:
                saved[f"{i}:{name}"] = values
        scene = bpy.context.scene
        saved[f"{i}:frames"] = np.array([scene.frame_start, scene.frame_end])
        if scene.frame_end > scene.frame_start:
            for frame in (scene.frame_start, (scene.frame_start + scene.frame_end) // 2,
                          scene.frame_end):
                scene.frame_set(frame)
                evaluated = hair.evaluated_get(bpy.context.evaluated_depsgraph_get())
                saved[f"{i}:position@{frame}"] = positions(evaluated.data)
            scene.frame_set(scene.frame_start)
        base = bpy.data.objects.get("Base")
        if base is None or base.type != "MESH":
            continue
        saved[f"{i}:uv_maps"] = np.array([layer.name for layer in base.data.uv_layers])
        curves.surface = base  # attached, as Blender's own hair is
        curves.surface_uv_map = "st"
        bpy.context.view_layer.objects.active = hair
        for mode in ("DEFORM", "NEAREST"):
            with bpy.context.temp_override(active_object=hair, object=hair,
                                           selected_objects=[hair]):
                bpy.ops.curves.snap_curves_to_surface(attach_mode=mode)
            saved[f"{i}:snap_{mode.lower()}"] = positions(curves)
    np.savez(out, **saved)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
