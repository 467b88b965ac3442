"""VTK polylines (``.vtp``, legacy ``.vtk``) as strands, the header checked before VTK reads it.

VTK's readers trust a file's header: a count or an appended block's size
made up by damage makes them allocate or read far past the file. The
header's counts are checked here against the file's size and the memory
guard (:func:`hairvtk.io.arrays.check_read_memory`), and each raw appended
array's block header against the file, before VTK is handed the file; a
legacy file's declared points, lines and arrays are checked against what
VTK read. VTK's own messages are silenced and collected
(:func:`hairvtk.mesh.messages.quiet_vtk`) and become one
:class:`~hairvtk.io.HairFormatError`. The legacy reader can crash on a
damaged file, so :func:`hairvtk.io.load.read_curves` runs it in a child
process (:mod:`hairvtk.io.sandbox`).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..mesh.messages import quiet_vtk
from .arrays import HairArrays, check_finite, check_radius, check_read_memory
from .errors import HairFormatError


def _suffix(path) -> str:
    return Path(path).suffix.lower()



#: Counts in a legacy ``.vtk`` header (``POINTS n``, ``LINES n size``, arrays' tuples).
_LEGACY_COUNTS = re.compile(rb"(?m)^(POINTS|LINES|POLYGONS|VERTICES|TRIANGLE_STRIPS|POINT_DATA|"
                            rb"CELL_DATA|OFFSETS|CONNECTIVITY)[ \t]+(\d+)(?:[ \t]+(\d+))?")
_XML_COUNTS = re.compile(rb"(NumberOf\w+|offset)=\"(\d+)\"")


def _check_vtk_header(path, size, max_memory, bad):
    """Check the counts a VTK file's header gives, before VTK reads it.

    Against the file's size and the memory guard.
    """
    with open(path, "rb") as handle:
        head = handle.read(1 << 16) if _suffix(path) == ".vtp" else handle.read()
    pattern = _XML_COUNTS if _suffix(path) == ".vtp" else _LEGACY_COUNTS
    largest = 0
    for match in pattern.finditer(head):
        for group in match.groups()[1:]:
            if group is not None:
                value = int(group)
                largest = max(largest, value)
                if value > 64 * size + 1024:  # no compression packs a count this far
                    raise bad(f"its header gives a count of {value}, more than a "
                              f"{size}-byte file can hold")
    check_read_memory(path, 24 * largest + 4 * size, max_memory=max_memory)
    if _suffix(path) == ".vtp":
        _check_appended(path, head, size, bad)


#: An XML VTK file's settings in its first tag, and an array's ``offset`` attribute (any text).
_XML_FILE = re.compile(rb"<VTKFile\b[^>]*>")
_XML_OFFSET = re.compile(rb"\boffset=\"([^\"]*)\"")


def _check_appended(path, head, size, bad):
    """Check each appended array's block header (``offset``) against the file.

    Each must lie in the file and describe blocks that do.

    VTK trusts these headers: a damaged offset or header made it read a made-up block count
    for a long time before refusing a file of a few kilobytes. Raw appended data only; base64 and
    inline arrays are checked by VTK as it parses them.
    """
    offsets = [match.group(1) for match in _XML_OFFSET.finditer(head)]
    for value in offsets:
        if not value.isdigit():
            raise bad("an array's offset is not a whole number: "
                      f"{value[:40].decode(errors='replace')!r}")
    marker = head.find(b"<AppendedData")
    if not offsets or marker < 0:
        return
    tag = _XML_FILE.search(head)
    settings = tag.group(0) if tag else b""
    if b'encoding="raw"' not in head[marker:marker + 200]:
        return
    start = head.find(b"_", marker)
    if start < 0:
        raise bad("its appended data has no '_' marker")
    start += 1
    word = 8 if b'header_type="UInt64"' in settings else 4
    compressed = b"compressor=" in settings
    order = ">" if b'byte_order="BigEndian"' in settings else "<"
    kind = np.dtype(f"{order}u{word}")
    with open(path, "rb") as handle:
        for offset in map(int, offsets):
            at = start + offset
            if at + word > size:
                raise bad(f"an array's offset {offset} is past the end of the file")
            handle.seek(at)
            first = int(np.frombuffer(handle.read(word), kind)[0])
            if not compressed:  # one header: the array's bytes
                if at + word + first > size:
                    raise bad(f"an array at offset {offset} says it holds {first} bytes, more "
                              f"than the file has after it")
                continue
            rest = at + (3 + first) * word  # the block count, two block sizes, each block's size
            if rest > size:
                raise bad(f"an array at offset {offset} says it has {first} compressed blocks, "
                          f"more than the {size}-byte file can hold")
            handle.seek(at + 3 * word)
            held = int(np.frombuffer(handle.read(first * word), kind).sum(dtype=np.uint64))
            if rest + held > size:
                raise bad(f"an array at offset {offset} says its compressed blocks hold {held} "
                          f"bytes, more than the file has after it")


def read_polylines(path, *, max_memory: float | None = None) -> HairArrays:
    """The line cells of a ``.vtp`` or legacy ``.vtk`` file as strands.

    Point data ``radius`` (or ``thickness``, taken as a radius) sets the
    radius; other point and cell arrays are kept as attributes (cell arrays
    are the strands' ``curve_data``). VTK's error messages become one
    :class:`HairFormatError`.

    Parameters
    ----------
    path : str or Path
        A ``.vtp`` (VTK XML) or legacy ``.vtk`` file of polylines.
    max_memory : float or None, default: None
        Bytes the read may allocate (None: half the available memory); checked from the
        file's array headers before VTK reads it.

    Returns
    -------
    HairArrays
        One strand per line cell, with the radius where the file has one.

    Raises
    ------
    HairFormatError
        An empty or damaged file, one VTK cannot read, one without points or line cells, or
        bad radii (the message names the file).
    hairvtk.groom.MemoryLimitError
        When the arrays' headers ask for more than the limit.
    """
    from ..mesh import _vtk as vtk
    from ..mesh._vtk import vtk_to_numpy

    where = repr(str(path))

    def bad(what):
        """The format error naming the file.

        Parameters
        ----------
        what : str
            What is wrong with it.

        Returns
        -------
        HairFormatError
            To raise.
        """
        return HairFormatError(f"{where} is not a valid hair {_suffix(path)} file: {what}")

    size = Path(path).stat().st_size
    if size == 0:
        raise bad("it is empty")
    _check_vtk_header(path, size, max_memory, bad)
    if _suffix(path) == ".vtp":
        reader = vtk.vtkXMLPolyDataReader()
    else:
        reader = vtk.vtkPolyDataReader()
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
        reader.ReadAllFieldsOn()
    events = []

    def note(caller, event):
        """Keep the reader's error or warning event (a VTK observer).

        Parameters
        ----------
        caller : vtkObject
            The reader.
        event : str
            ``"ErrorEvent"`` or ``"WarningEvent"``.
        """
        events.append(event)

    for event in ("ErrorEvent", "WarningEvent"):  # the reader's own, which VTK then keeps
        reader.AddObserver(event, note)
    reader.SetFileName(str(path))
    with quiet_vtk() as messages:  # the parser's and the pipeline's, off the terminal
        reader.Update()
    if messages or events:
        detail = next((line for line in messages if line and not line.startswith("Algo")),
                      messages[-1] if messages else "")
        raise bad(f"VTK could not read it ({detail[:200] or 'error'})")
    mesh = reader.GetOutput()
    if mesh is None or mesh.GetNumberOfPoints() == 0:
        raise bad("it has no points")
    lines = mesh.GetLines()
    if lines is None or lines.GetNumberOfCells() == 0:
        raise bad(f"it has no line cells (polylines), so no strands: "
                  f"{mesh.GetNumberOfPolys()} polygons, {mesh.GetNumberOfStrips()} strips")
    offsets = vtk_to_numpy(lines.GetOffsetsArray()).astype(np.int64)
    connectivity = vtk_to_numpy(lines.GetConnectivityArray())
    all_points = vtk_to_numpy(mesh.GetPoints().GetData())
    n_points = len(all_points)
    if (offsets.size == 0 or offsets[0] != 0 or offsets[-1] != len(connectivity)
            or np.any(np.diff(offsets) < 0)):
        raise bad("its line cells' offsets do not rise from 0 to the connectivity's length")
    if _suffix(path) == ".vtk":
        _check_legacy_read(path, mesh, len(offsets) - 1, bad)
    if connectivity.size and (connectivity.min() < 0 or connectivity.max() >= n_points):
        raise bad(f"a line refers to point {int(connectivity.max())} of {n_points}")
    identity = (len(connectivity) == n_points
                and np.array_equal(connectivity, np.arange(n_points, dtype=connectivity.dtype)))
    rows = None if identity else connectivity
    points = (all_points if rows is None else all_points[rows]).astype(np.float32, copy=False)
    check_finite(points, "points", bad)
    counts = np.diff(offsets)
    point_data, curve_data, radius = {}, {}, None
    pd = mesh.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetArray(i)
        if array is None or array.GetName() is None:
            continue
        values = vtk_to_numpy(array)
        values = values if rows is None else values[rows]
        point_data[array.GetName()] = values
    n_verts = mesh.GetNumberOfVerts()
    cd = mesh.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        array = cd.GetArray(i)
        if array is None or array.GetName() is None:
            continue
        values = vtk_to_numpy(array)[n_verts:n_verts + len(counts)]  # lines follow the verts
        if len(values) == len(counts):
            curve_data[array.GetName()] = values
    for name in ("radius", "thickness"):
        if name in point_data and point_data[name].ndim == 1:
            radius = point_data.pop(name).astype(np.float64)
            check_radius(radius, bad)
            break
    for name in ("strand_id", "s"):  # hairvtk's own, made again by the groom
        point_data.pop(name, None)
    if "cluster_id" in point_data and "cluster_id" not in curve_data and len(counts):
        ids = point_data.pop("cluster_id")
        curve_data["cluster_id"] = ids[offsets[:-1]] if len(ids) else ids
    metadata = {}  # the up axis and unit a USD file said (save_curves keeps them as field data)
    fields = mesh.GetFieldData()
    up, unit = fields.GetAbstractArray("up_axis"), fields.GetArray("meters_per_unit")
    if up is not None and up.GetNumberOfValues():
        if up.GetValue(0) not in ("Y", "Z"):
            raise bad(f"its up_axis must be 'Y' or 'Z', got {up.GetValue(0)!r}")
        metadata["up_axis"] = str(up.GetValue(0))
    if unit is not None and unit.GetNumberOfTuples():
        value = float(unit.GetValue(0))
        if not (np.isfinite(value) and value > 0):
            raise bad(f"its meters_per_unit must be a number > 0, got {value!r}")
        metadata["meters_per_unit"] = value
    return HairArrays(points, counts, radius, point_data, curve_data, metadata)


def _read_polylines_child(path, limit):
    return read_polylines(path, max_memory=limit)


def _check_legacy_read(path, mesh, n_lines, bad):
    """What the legacy header declares (points, lines, named arrays) against what VTK read.

    VTK's legacy reader stops quietly at a truncated section and returns what
    it read before; this makes that an error rather than a groom missing
    strands or attributes.
    """
    data = Path(path).read_bytes()
    version = re.match(rb"# vtk DataFile Version (\d+)\.(\d+)\r?\n", data)
    if version is None:
        raise bad("its first line is not '# vtk DataFile Version X.Y'")
    new_cells = int(version.group(1)) >= 5
    points = re.search(rb"(?m)^POINTS[ \t]+(\d+)", data)
    if points is None or int(points.group(1)) != mesh.GetNumberOfPoints():
        raise bad(f"VTK read {mesh.GetNumberOfPoints()} points, the header declares "
                  f"{points.group(1).decode() if points else 'none'} (truncated?)")
    lines = re.search(rb"(?m)^LINES[ \t]+(\d+)", data)
    declared = None if lines is None else int(lines.group(1)) - (1 if new_cells else 0)
    if declared != n_lines:
        raise bad(f"VTK read {n_lines} lines, the header declares {declared} (truncated?)")
    if re.search(rb"(?m)^(POINT_DATA|CELL_DATA)[ \t]+\d+[ \t]*(\r?\n\s*)?\Z", data):
        raise bad("truncated: it ends after a POINT_DATA or CELL_DATA line, before its arrays")
    names = {m.group(2).decode("ascii", "replace") for m in re.finditer(
        rb"(?m)^(SCALARS|VECTORS|NORMALS|TEXTURE_COORDINATES|TENSORS)[ \t]+(\S+)", data)}
    point_data, cell_data = mesh.GetPointData(), mesh.GetCellData()
    have = {point_data.GetArrayName(i) for i in range(point_data.GetNumberOfArrays())}
    have |= {cell_data.GetArrayName(i) for i in range(cell_data.GetNumberOfArrays())}
    missing = sorted(names - have)
    if missing:
        raise bad(f"VTK did not read its array {missing[0]!r} (truncated or damaged)")

