"""CT2Hair's ``.bin`` strands: read, validated, without a loop over strands.

The format (Shen et al., *CT2Hair: High-Fidelity 3D Hair Modeling using
Computed Tomography*, SIGGRAPH 2023; ``load_bin_strands`` and
``save_bin_strands`` in the CT2Hair repository's ``datautils.py``): a
little-endian ``int32`` strand count, then for each strand an ``int32``
point count and that many rows of 7 ``float32``: the position (xyz), a
direction (the strand's orientation where the scan gave one, zeros where the
writer had none) and a label.

Every field is 4 bytes, as in USC-HairSalon's ``.data`` (rows of 3 there),
so the file is read the same way, strand headers and all
(:func:`hairvtk.io.salon.read_counted_strands` with rows of 7 words).

CT2Hair's own reader skips strands with a NaN among their positions or
directions (its optimizer saved some); so does this one, with a
:class:`~hairvtk.io.hair.HairFormatWarning` and a count in the metadata. It
is strict where a read would be silently wrong: a count that does not fit the
file, a truncated file. The directions and labels are kept as point data
``orientation`` ``(n_points, 3)`` and ``label`` ``(n_points,)``.
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import HairFormatWarning
from .salon import read_counted_strands

#: ``float32`` words per point: position, direction, label.
ROW_WIDTH = 7


def read_ct2hair_arrays(path, *, max_memory: float | None = None) -> tuple[dict, dict]:
    """The strands of a CT2Hair ``.bin`` file, validated.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        Bytes the read may allocate; by default the loading memory guard's
        limit. Checked from the file's size before any array is allocated.

    Returns
    -------
    arrays : dict
        ``points (n_points, 3) float32``, ``counts (n_strands,) int64``,
        ``orientation (n_points, 3) float32`` and ``label (n_points,) float32``
        of the strands kept (every strand with finite positions and
        directions, whatever its point count).
    info : dict
        ``n_strands_in_file``, ``skipped_nonfinite`` (strands skipped for a NaN
        or infinite position or direction) and ``trailing_bytes``.

    Raises
    ------
    HairFormatError
        Naming the file and the fault: truncated, a negative strand count, a
        point count that does not fit.
    hairvtk.groom.MemoryLimitError
        If the file needs more memory than ``max_memory``.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> rows = np.zeros((3, 7), "<f4"); rows[:, 0] = [0, 1, 2]
    >>> data = np.array([1, 3], "<i4").tobytes() + rows.tobytes()
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "one.bin"
    >>> _ = path.write_bytes(data)
    >>> arrays, info = read_ct2hair_arrays(path)
    >>> arrays["counts"].tolist(), arrays["points"][:, 0].tolist()
    ([3], [0.0, 1.0, 2.0])
    """
    reader, n_strands, counts, rows, trailing = read_counted_strands(
        path, ".bin", width=ROW_WIDTH, copies=3, max_memory=max_memory)
    where = reader.where
    finite = np.isfinite(rows[:, :6]).all(axis=1)
    skipped = 0
    if not finite.all():
        strand_of_row = np.repeat(np.arange(len(counts)), counts)
        bad_strands = np.zeros(len(counts), dtype=bool)
        bad_strands[strand_of_row[~finite]] = True
        skipped = int(bad_strands.sum())
        warnings.warn(f"{where}: skipping {skipped} of the {n_strands} strands for a NaN or "
                      f"infinite position or direction (as CT2Hair's reader does)",
                      HairFormatWarning, stacklevel=2)
        rows = rows[np.repeat(~bad_strands, counts)]
        counts = counts[~bad_strands]
    arrays = {"points": np.ascontiguousarray(rows[:, :3]), "counts": counts,
              "orientation": np.ascontiguousarray(rows[:, 3:6]),
              "label": np.ascontiguousarray(rows[:, 6])}
    info = {"n_strands_in_file": n_strands, "skipped_nonfinite": skipped,
            "trailing_bytes": trailing}
    return arrays, info


def read_ct2hair(path, *, max_memory: float | None = None):
    """A CT2Hair ``.bin`` file as :class:`~hairvtk.io.arrays.HairArrays`.

    What :func:`hairvtk.load` reads.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        As :func:`read_ct2hair_arrays`.

    Returns
    -------
    HairArrays
        No radius (the file has none); point data ``orientation`` and ``label``;
        metadata ``n_strands_in_file`` and what was skipped.
    """
    from .arrays import HairArrays

    arrays, info = read_ct2hair_arrays(path, max_memory=max_memory)
    metadata = {key: value for key, value in info.items() if value or key == "n_strands_in_file"}
    return HairArrays(arrays["points"], arrays["counts"], None,
                      {"orientation": arrays["orientation"], "label": arrays["label"]}, {},
                      metadata)
