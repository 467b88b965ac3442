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
    return {
        "quads": grid_cells(n, samples_along, samples_around),
        "TCoords": np.tile(np.column_stack([s_one, t_one]), (n, 1)),
        "s": np.tile(s_one, n),
        "strand_id": np.repeat(np.arange(n, dtype=np.int32), per),
        "cluster_id": np.repeat(np.asarray(cluster_ids, dtype=np.int32), per),
    }
