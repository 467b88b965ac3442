"""Mesh export through VTK's writers, atomically: ``.vtp``, ``.vtk``, ``.ply``, ``.obj``, ``.stl``, ``.gltf``."""

from __future__ import annotations

from pathlib import Path

from .atomic import OutputError, _atomic_target, atomic_path, check_output_path

#: Suffixes :func:`export` writes.
EXPORT_SUFFIXES = (".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf", ".hair", ".usd", ".usda", ".usdc")
#: Suffixes written by VTK's writers (:func:`write_mesh`).
MESH_SUFFIXES = (".vtp", ".vtk", ".ply", ".obj", ".stl", ".gltf")



def export(groom, path, *, centerlines: bool = False) -> Path:
    """Write a groom to a mesh file, atomically; the format follows the suffix.

    Parameters
    ----------
    groom : hairvtk.Groom
    path : str or Path
        ``.vtp`` (every point array and the parameters JSON in field data
        ``params`` kept), ``.vtk`` (legacy, binary), ``.ply``, ``.obj``,
        ``.stl`` (triangles), ``.gltf`` (buffers inlined), or ``.hair`` (Cem
        Yuksel's format: the strands' centrelines, see :func:`write_hair`).
    centerlines : bool, default: False
        Write the strands' centre curves as polylines instead of their
        surfaces (not for ``.stl`` and ``.ply``, which drop lines).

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
    if suffix in (".usd", ".usda", ".usdc"):  # the centrelines, exactly, as cubic Bezier curves
        from .usd import write_groom_usd

        return write_groom_usd(groom, path)
    if centerlines and suffix in (".stl", ".ply"):
        raise OutputError(f"output {suffix} cannot hold centerlines (polylines), use .vtp, .vtk, "
                          f".obj, .gltf or .hair: {str(path)!r}")
    mesh = groom.centerlines if centerlines else groom.surface
    write_mesh(mesh, path)
    return path


def _polygons(mesh):
    """``mesh`` with its triangle strips as triangles (for writers that ignore strips)."""
    return mesh.triangulate() if mesh.n_cells and mesh.GetNumberOfStrips() else mesh


def write_mesh(mesh, path) -> Path:
    """Write ``pyvista.PolyData`` atomically in the format of ``path``'s suffix."""
    import vtk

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
