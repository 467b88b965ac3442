"""Mesh export, atomically.

``.vtp``, ``.vtk``, ``.stl`` and ``.gltf`` through VTK's writers, ``.ply`` and ``.obj`` written here
with numpy.

- glTF keeps the normals (``NORMAL``) and gets hair- and base-coloured PBR
  materials (:data:`GLTF_MATERIALS`; the JSON VTK writes is completed here).
- PLY (binary) keeps normals, texture coordinates and ``strand_id``,
  ``cluster_id``, ``s`` as vertex properties, on the strands' quads.
- OBJ is written with the precision the geometry needs: positions to a
  thousandth of the thinnest strand's radius, normals and texture coordinates
  to 4 decimals, quads (not triangles), its text made by numpy
  (``_text.py``). Figure 14 was 567 MB in 6.1 s from VTK's writer (17 digits
  per number, triangles), 303 MB in 3.0 s here: see ``docs/benchmarks.md``.
- ``with_base=True`` adds the base: its points carry ``strand_id`` =
  ``cluster_id`` = -1 and ``s`` = -1 where the format keeps point data.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .atomic import OutputError, _atomic_target, atomic_path, check_output_path

#: Suffixes :func:`export` writes.
EXPORT_SUFFIXES = (".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf", ".hair", ".usd", ".usda",
                   ".usdc", ".abc", ".blend")
#: Suffixes written by VTK's writers (:func:`write_mesh`).
MESH_SUFFIXES = (".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf")



#: glTF materials (sRGB colours, converted to glTF's linear factors): hair, base.
GLTF_MATERIALS = {"hair": {"color": "#7b4a2a", "metallic": 0.0, "roughness": 0.45},
                  "base": {"color": "#e6c9a2", "metallic": 0.0, "roughness": 0.8}}


def export(groom, path, *, centerlines: bool = False, with_base: bool = False) -> Path:
    """Write a groom to a mesh file, atomically; the format follows the suffix.

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.vtp`` (every point array and the parameters JSON in field data
        ``params`` kept), ``.vtk`` (legacy, binary), ``.ply``, ``.obj``,
        ``.stl`` (triangles), ``.gltf`` (buffers inlined), or ``.hair`` (Cem
        Yuksel's format: the strands' centrelines, see :func:`write_hair`),
        ``.usd``/``.usda``/``.usdc`` (:func:`hairvtk.io.usd_write.write_groom_usd`),
        ``.abc`` (Alembic, :func:`hairvtk.io.alembic.write_groom_abc`) or ``.blend``
        (a Blender file, the curves attached to the base:
        :func:`hairvtk.io.blender.write_groom_blend`).
    centerlines : bool, default: False
        Write the strands' centre curves as polylines instead of their
        surfaces (not for ``.stl`` and ``.ply``, which drop lines).
    with_base : bool, default: False
        Add the base surface (mesh formats; the groom must have a base).

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib, pyvista
    >>> from hairvtk import grow
    >>> groom = grow(clusters=2, strands_per_cluster=2, parts=3)
    >>> path = export(groom, pathlib.Path(tempfile.mkdtemp()) / "hair.vtp")
    >>> pyvista.read(path).n_points == groom.points.size // 3
    True
    """
    path = check_output_path(path, suffixes=EXPORT_SUFFIXES)
    suffix = path.suffix.lower()
    if suffix == ".hair":
        from .hair import write_groom_hair

        return write_groom_hair(groom, path)
    if suffix in (".usd", ".usda", ".usdc"):  # a groom stage for Unreal and Blender
        from .usd_write import write_groom_usd

        return write_groom_usd(groom, path)
    if suffix == ".abc":  # Unreal's groom layout (hairvtk.io.alembic)
        from .alembic import write_groom_abc

        return write_groom_abc(groom, path)
    if suffix == ".blend":  # attached to its base, through Blender (hairvtk.io.blender)
        from .blender import write_groom_blend

        return write_groom_blend(groom, path)
    if centerlines and suffix in (".stl", ".ply"):
        raise OutputError(f"output {suffix} cannot hold centerlines (polylines), use .vtp, .vtk, "
                          f".obj, .gltf or .hair: {str(path)!r}")
    if not isinstance(with_base, (bool, np.bool_)):
        raise TypeError(f"with_base must be True or False, got {with_base!r}")
    if with_base and groom.base is None:
        raise ValueError(f"with_base: this groom has no base to export ({groom!r})")
    base = groom.base if with_base else None
    if suffix in (".ply", ".obj") and not centerlines:
        from ..mesh.polydata import strands_mesh

        mesh = strands_mesh(groom, cells="quads")  # the sampling grid: half the faces
        if suffix == ".ply":
            write_ply(mesh, path, base=base)
        else:
            radius = float(np.min(groom.radius)) if groom.n_strands else 1.0
            write_obj(mesh, path, base=base, decimals=obj_decimals(radius))
        return path
    mesh = groom.centerlines if centerlines else groom.surface
    if suffix == ".gltf":
        write_gltf(mesh, path, base=base)
        return path
    if base is not None:
        mesh = with_base_mesh(mesh, base)
    write_mesh(mesh, path)
    return path


def _base_arrays(mesh, base):
    """The base as a copy carrying ``mesh``'s point arrays (ids and ``s`` -1, others 0)."""
    base = base.copy(deep=False)
    for name in mesh.point_data.keys():
        values = np.asarray(mesh.point_data[name])
        if name in base.point_data.keys():  # same type, or vtkAppendPolyData drops the array
            base.point_data[name] = np.asarray(base.point_data[name], dtype=values.dtype)
            continue
        fill = -1 if name in ("strand_id", "cluster_id", "s") else 0
        base.point_data[name] = np.full((base.n_points,) + values.shape[1:], fill, values.dtype)
    return base


def with_base_mesh(mesh, base):
    """``mesh`` and the ``base`` in one ``PolyData`` (point arrays kept: see the module text).

    Parameters
    ----------
    mesh : pyvista.PolyData
        The hair.
    base : pyvista.PolyData
        The base surface; its points get ``mesh``'s point arrays (ids and
        ``s`` -1, others 0).

    Returns
    -------
    pyvista.PolyData
        The hair's cells, then the base's, with ``mesh``'s field data.
    """
    import pyvista as pv

    from ..mesh import _vtk as vtk

    append = vtk.vtkAppendPolyData()
    append.AddInputData(mesh)
    append.AddInputData(_base_arrays(mesh, base))
    append.Update()
    out = pv.wrap(append.GetOutput())
    for name in mesh.field_data.keys():
        out.field_data[name] = mesh.field_data[name]
    return out


def _linear(hex_color: str) -> list:
    """``#rrggbb`` (sRGB) as glTF's linear ``baseColorFactor`` (with alpha 1)."""
    srgb = [int(hex_color[i:i + 2], 16) / 255.0 for i in (1, 3, 5)]
    return [round(c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4, 6)
            for c in srgb] + [1.0]


def write_gltf(mesh, path, *, base=None) -> Path:
    """GlTF with the buffers inlined, normals (``NORMAL``) and coloured materials, atomically.

    VTK's writer makes the file (one glTF mesh per block: the hair, then the
    base); its JSON is then given :data:`GLTF_MATERIALS`, one per mesh.

    Parameters
    ----------
    mesh : pyvista.PolyData
        The hair.
    path : str or Path
        A ``.gltf`` file.
    base : pyvista.PolyData, optional
        The base surface, a second glTF mesh.

    Returns
    -------
    Path
        ``path``.
    """
    from ..mesh import _vtk as vtk

    path = check_output_path(path, suffixes={".gltf"})
    blocks = [mesh] + ([base] if base is not None else [])
    scene = vtk.vtkMultiBlockDataSet()
    scene.SetNumberOfBlocks(len(blocks))
    for index, block in enumerate(blocks):
        actor = vtk.vtkMultiBlockDataSet()
        actor.SetNumberOfBlocks(1)
        actor.SetBlock(0, block)
        scene.SetBlock(index, actor)
    writer = vtk.vtkGLTFWriter()
    writer.SetInlineData(True)
    writer.SetSaveNormal(True)
    writer.SetInputData(scene)
    import tempfile

    # VTK's JSON, completed below
    with tempfile.TemporaryDirectory(prefix="hairvtk-gltf-") as scratch:
        scratch_file = Path(scratch) / "scene.gltf"
        _run_writer(writer, str(scratch_file), path)
        data = json.loads(scratch_file.read_text(encoding="utf-8"))
    names = ["hair", "base"][:len(blocks)]
    data["materials"] = [{"name": name, "pbrMetallicRoughness": {
        "baseColorFactor": _linear(GLTF_MATERIALS[name]["color"]),
        "metallicFactor": GLTF_MATERIALS[name]["metallic"],
        "roughnessFactor": GLTF_MATERIALS[name]["roughness"]}, "doubleSided": True}
        for name in names]
    for index, gltf_mesh in enumerate(data.get("meshes", [])):
        gltf_mesh["name"] = names[min(index, len(names) - 1)]
        for primitive in gltf_mesh.get("primitives", []):
            primitive["material"] = min(index, len(names) - 1)
    from .atomic import write_text_atomic

    write_text_atomic(path, json.dumps(data, separators=(",", ":")))
    return path


def _surface_arrays(mesh, base):
    """Points, normals, texture coordinates, ids, ``s`` and face blocks of ``mesh`` (+ ``base``)."""
    def faces_of(polydata):
        cells = polydata.GetPolys()
        if polydata.GetNumberOfStrips():
            polydata = polydata.triangulate()
            cells = polydata.GetPolys()
        offsets = _vtk_to_numpy(cells.GetOffsetsArray())
        conn = _vtk_to_numpy(cells.GetConnectivityArray())
        sizes = np.diff(offsets)
        blocks = []
        for size in np.unique(sizes):  # a few cell sizes (quads, triangles): one block each
            rows = np.flatnonzero(sizes == size)
            blocks.append(conn[offsets[rows][:, None] + np.arange(size)])
        return blocks

    parts = [mesh] + ([_base_arrays(mesh, base)] if base is not None else [])
    arrays = {"points": [], "normals": [], "tcoords": [], "strand_id": [], "cluster_id": [],
              "s": []}
    faces, start = [], 0
    for part in parts:
        n = part.n_points
        arrays["points"].append(np.asarray(part.points, dtype=np.float32))
        normals = part.point_data.get("Normals")
        arrays["normals"].append(np.zeros((n, 3), np.float32) if normals is None
                                 else np.asarray(normals, dtype=np.float32))
        tcoords = part.point_data.get("TCoords")
        arrays["tcoords"].append(np.zeros((n, 2), np.float32) if tcoords is None
                                 else np.asarray(tcoords, dtype=np.float32))
        for name in ("strand_id", "cluster_id"):
            values = part.point_data.get(name)
            arrays[name].append(np.full(n, -1, np.int32) if values is None
                                else np.asarray(values, dtype=np.int32))
        values = part.point_data.get("s")
        arrays["s"].append(np.full(n, -1, np.float32) if values is None
                           else np.asarray(values, dtype=np.float32))
        faces += [block + start for block in faces_of(part)]
        start += n
    return {name: np.concatenate(values) for name, values in arrays.items()}, faces


def _vtk_to_numpy(array):
    from ..mesh._vtk import vtk_to_numpy

    return vtk_to_numpy(array).astype(np.int64, copy=False)


def write_ply(mesh, path, *, base=None) -> Path:
    """Write a binary little-endian PLY file.

    With normals, texture coordinates, ``strand_id``, ``cluster_id`` and ``s``.

    Vertex properties ``x y z nx ny nz u v`` (float), ``strand_id cluster_id``
    (int), ``s`` (float); faces as ``vertex_indices`` lists (quads for strands).

    Parameters
    ----------
    mesh : pyvista.PolyData
        The hair's surface (its ``Normals``, ``TCoords``, ids and ``s`` point arrays).
    path : str or Path
        A ``.ply`` file.
    base : pyvista.PolyData, optional
        The base surface, appended (ids and ``s`` -1).

    Returns
    -------
    Path
        ``path``.
    """
    path = check_output_path(path, suffixes={".ply"})
    arrays, faces = _surface_arrays(mesh, base)
    vertex = np.empty(len(arrays["points"]), dtype=[
        ("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4"),
        ("u", "<f4"), ("v", "<f4"), ("strand_id", "<i4"), ("cluster_id", "<i4"), ("s", "<f4")])
    for i, axis in enumerate("xyz"):
        vertex[axis] = arrays["points"][:, i]
        vertex["n" + axis] = arrays["normals"][:, i]
    vertex["u"], vertex["v"] = arrays["tcoords"][:, 0], arrays["tcoords"][:, 1]
    for name in ("strand_id", "cluster_id", "s"):
        vertex[name] = arrays[name]
    header = ["ply", "format binary_little_endian 1.0", "comment written by hairvtk",
              f"element vertex {len(vertex)}"]
    header += [f"property {'int' if vertex.dtype[name].kind == 'i' else 'float'} {name}"
               for name in vertex.dtype.names]
    header += [f"element face {sum(len(block) for block in faces)}",
               "property list uchar int vertex_indices", "end_header"]
    with _atomic_target(path) as target, open(target, "wb") as handle:
        handle.write(("\n".join(header) + "\n").encode("ascii"))
        handle.write(vertex.tobytes())
        for block in faces:
            rows = np.empty(len(block), dtype=[("n", "u1"), ("i", "<i4", (block.shape[1],))])
            rows["n"], rows["i"] = block.shape[1], block
            handle.write(rows.tobytes())
    return path


def obj_decimals(radius: float) -> int:
    """Decimals for OBJ positions: a thousandth of ``radius`` (3 for radius 1).

    Parameters
    ----------
    radius : float
        The thinnest strand's radius.

    Returns
    -------
    int
        Between 0 and 9.

    Examples
    --------
    >>> obj_decimals(1.0), obj_decimals(0.05)
    (3, 5)
    """
    return int(min(9, max(0, math.ceil(-math.log10(1e-3 * max(radius, 1e-12)) - 1e-9))))


def write_obj(mesh, path, *, base=None, decimals: int = 3) -> Path:
    """Wavefront OBJ: ``v`` to ``decimals`` places, ``vn``/``vt`` to 4, faces ``f v/vt/vn``.

    Parameters
    ----------
    mesh : pyvista.PolyData
        The hair's surface (its ``Normals`` and ``TCoords`` point arrays).
    path : str or Path
        A ``.obj`` file, written atomically.
    base : pyvista.PolyData, optional
        The base surface, appended.
    decimals : int, default: 3
        Places of the positions (:func:`obj_decimals`).

    Returns
    -------
    Path
        ``path``.
    """
    path = check_output_path(path, suffixes={".obj"})
    arrays, faces = _surface_arrays(mesh, base)
    with _atomic_target(path) as target, open(target, "wb") as handle:
        handle.write(b"# written by hairvtk\n")
        _write_rows(handle, "v ", arrays["points"], decimals)
        _write_rows(handle, "vt ", arrays["tcoords"], 4)
        _write_rows(handle, "vn ", arrays["normals"], 4)
        for block in faces:  # v/vt/vn share their index: each column thrice
            _write_rows(handle, "f ", block + 1, None, repeat=3,
                        separators=["/", "/", " "] * (block.shape[1] - 1) + ["/", "/"])
    return path


def _write_rows(handle, prefix, array, decimals, *, separators=None, repeat: int = 1) -> None:
    """Write ``array``'s rows after ``prefix``, a block at a time.

    With ``decimals`` places (None: integers).
    """
    from ._text import BLOCK_ROWS, format_rows

    separators = separators or [" "] * (array.shape[1] - 1)
    for start in range(0, len(array), BLOCK_ROWS):
        block = array[start:start + BLOCK_ROWS]
        columns = [(block[:, i], decimals) for i in range(block.shape[1])]
        handle.write(format_rows(prefix, [column for column in columns for _ in range(repeat)],
                                 separators))


def _polygons(mesh):
    """``mesh`` with its triangle strips as triangles (for writers that ignore strips)."""
    return mesh.triangulate() if mesh.n_cells and mesh.GetNumberOfStrips() else mesh


def write_mesh(mesh, path) -> Path:
    """Write ``pyvista.PolyData`` atomically in the format of ``path``'s suffix.

    Parameters
    ----------
    mesh : pyvista.PolyData
        Written as it is; triangle strips are triangulated for ``.ply`` and ``.stl``
        (which take triangles only).
    path : str or Path
        Its suffix (:data:`MESH_SUFFIXES`: ``.vtp``, ``.vtk``, ``.ply``, ``.obj``,
        ``.stl``, ``.gltf``) chooses the VTK writer.

    Returns
    -------
    Path
        ``path``.
    """
    from ..mesh import _vtk as vtk

    path = check_output_path(path, suffixes=MESH_SUFFIXES)
    suffix = path.suffix.lower()
    if suffix == ".ply":  # vtkPLYWriter appends ".ply" to other names: use a named temporary
        writer = vtk.vtkPLYWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(_polygons(mesh))  # it writes polygons only, not strips
        with atomic_path(path) as tmp:
            _run_writer(writer, str(tmp), path)
        return path
    if suffix == ".vtp":
        writer = vtk.vtkXMLPolyDataWriter()
        writer.SetDataModeToAppended()
        writer.SetEncodeAppendedData(False)
        writer.SetCompressorTypeToZLib()
        writer.SetInputData(mesh)
    elif suffix == ".vtk":
        writer = vtk.vtkPolyDataWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(mesh)
    elif suffix == ".stl":
        writer = vtk.vtkSTLWriter()
        writer.SetFileTypeToBinary()
        writer.SetInputData(mesh.triangulate() if mesh.n_cells else mesh)  # triangles only
    elif suffix == ".obj":
        writer = vtk.vtkOBJWriter()
        writer.SetInputData(mesh)
    else:  # .gltf: the writer wants a scene (blocks) of actors (blocks) of meshes
        actor = vtk.vtkMultiBlockDataSet()
        actor.SetNumberOfBlocks(1)
        actor.SetBlock(0, mesh)
        scene = vtk.vtkMultiBlockDataSet()
        scene.SetNumberOfBlocks(1)
        scene.SetBlock(0, actor)
        writer = vtk.vtkGLTFWriter()
        writer.SetInlineData(True)
        writer.SetInputData(scene)
    with _atomic_target(path) as target:
        _run_writer(writer, target, path)
    return path


def _run_writer(writer, target: str, path: Path) -> None:
    writer.SetFileName(target)
    if writer.Write() != 1:
        raise OSError(f"VTK could not write {str(path)!r} ({writer.GetClassName()})")
