"""Connectivity and per-point arrays of a groom's strand grids, as numpy arrays.

Built once for one strand's grid and offset with numpy for all of them;
:mod:`hairvtk.mesh` hands them to VTK without copies.
"""

from __future__ import annotations

import numpy as np

from .shapes import grid_faces


def grid_cells(n_grids: int, n_rows: int, n_cols: int, *, dtype=np.int32) -> np.ndarray:
    """Quads ``(n_grids * (n_rows - 1) * (n_cols - 1), 4)`` of grids stored one after another.

    Examples
    --------
    >>> grid_cells(2, 2, 2)
    array([[0, 2, 3, 1],
           [4, 6, 7, 5]], dtype=int32)
    """
    one = grid_faces(n_rows, n_cols).astype(dtype).ravel()
    offsets = np.arange(n_grids, dtype=dtype) * dtype(n_rows * n_cols)
    return np.add(one[None, :], offsets[:, None]).reshape(-1, 4)  # long inner loop


def strand_topology(n: int, samples_along: int, samples_around: int, cluster_ids) -> dict:
    """Everything but the points and normals of the strands' mesh.

    Returns
    -------
    dict
        ``quads`` (int32 cells), ``TCoords`` (float32 ``(s, t)``: along and
        around), ``s`` (float32, 0 at the root, 1 at the tip), ``strand_id``
        and ``cluster_id`` (int32), one row per point, strand-major.

    Examples
    --------
    >>> import numpy as np
    >>> arrays = strand_topology(2, 3, 4, np.array([0, 5]))
    >>> arrays["quads"].shape, arrays["cluster_id"][11:13]
    ((12, 4), array([0, 5], dtype=int32))
    """
    per = samples_along * samples_around
    s_one = np.repeat(np.linspace(0.0, 1.0, samples_along, dtype=np.float32), samples_around)
    t_one = np.tile(np.linspace(0.0, 1.0, samples_around, dtype=np.float32), samples_along)
    cluster_ids = np.asarray(cluster_ids, dtype=np.int32)
    return {
        "quads": grid_cells(n, samples_along, samples_around),
        "TCoords": _repeat_rows(np.column_stack([s_one, t_one]), n),
        "s": _repeat_rows(s_one, n),
        "strand_id": _per_point(np.arange(n, dtype=np.int32), per),
        "cluster_id": _per_point(cluster_ids, per),
    }


# Broadcast copies, not np.tile / np.repeat: numpy releases the GIL for these, so the
# topology built on a side thread (see hairvtk.groom) does not stall the main one.

def _repeat_rows(one, n):
    """``one`` (one strand's values) for each of ``n`` strands, stacked: ``(n * len(one), ...)``."""
    out = np.empty((n, *one.shape), dtype=one.dtype)
    np.copyto(out, one[None])
    return out.reshape(-1, *one.shape[1:])


def _per_point(values, per):
    """Each strand's value on its ``per`` points: ``np.repeat(values, per)``."""
    out = np.empty((len(values), per), dtype=values.dtype)
    np.copyto(out, values[:, None])
    return out.reshape(-1)
