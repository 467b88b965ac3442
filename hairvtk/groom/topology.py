"""Connectivity and per-point arrays of a groom's strand grids, as numpy arrays.

Built once for one strand's grid and offset with numpy for all of them;
:mod:`hairvtk.mesh` hands them to VTK without copies.
"""

from __future__ import annotations

import numpy as np

from ._pages import empty
from .shapes import grid_faces
from .tubes import along_parameters, around_parameters


def strip_pattern(n_rows: int, n_cols: int, *, dtype=np.int32) -> np.ndarray:
    """Triangle strips of one ``n_rows x n_cols`` grid: ``(n_rows - 1, 2 n_cols)``.

    Strip ``i`` zig-zags between rows ``i`` and ``i + 1``, so its triangles turn
    the way the grid's quads (:func:`grid_cells`) do.

    Parameters
    ----------
    n_rows : int
        Rows of the grid (rings of samples along a strand), at least 2.
    n_cols : int
        Columns of the grid (samples around a strand).
    dtype : numpy integer type, default: numpy.int32
        Type of the indices.

    Returns
    -------
    (n_rows - 1, 2 n_cols) ndarray of ``dtype``
        Point indices into the grid, stored row by row.

    Examples
    --------
    >>> strip_pattern(2, 3)
    array([[0, 3, 1, 4, 2, 5]], dtype=int32)
    """
    row = np.arange(n_cols, dtype=dtype)
    one = np.stack([row, row + dtype(n_cols)], axis=1).ravel()
    return one[None, :] + (np.arange(n_rows - 1, dtype=dtype) * dtype(n_cols))[:, None]


def grid_strips(n_grids: int, n_rows: int, n_cols: int, *, dtype=np.int32) -> np.ndarray:
    """Triangle strips ``(n_grids * (n_rows - 1), 2 n_cols)`` of grids stored one after another.

    Parameters
    ----------
    n_grids : int
        Number of grids (strands), their points stored grid after grid.
    n_rows : int
        Rows of each grid, at least 2.
    n_cols : int
        Columns of each grid.
    dtype : numpy integer type, default: numpy.int32
        Type of the indices.

    Returns
    -------
    (n_grids * (n_rows - 1), 2 n_cols) ndarray of ``dtype``
        :func:`strip_pattern` of one grid, offset by ``n_rows * n_cols`` per grid.

    Examples
    --------
    >>> grid_strips(2, 2, 2)
    array([[0, 2, 1, 3],
           [4, 6, 5, 7]], dtype=int32)
    """
    one = strip_pattern(n_rows, n_cols, dtype=dtype).ravel()
    offsets = np.arange(n_grids, dtype=dtype) * dtype(n_rows * n_cols)
    return np.add(one[None, :], offsets[:, None]).reshape(-1, 2 * n_cols)


def grid_cells(n_grids: int, n_rows: int, n_cols: int, *, dtype=np.int32) -> np.ndarray:
    """Quads ``(n_grids * (n_rows - 1) * (n_cols - 1), 4)`` of grids stored one after another.

    Parameters
    ----------
    n_grids : int
        Number of grids (strands), their points stored grid after grid.
    n_rows : int
        Rows of each grid, at least 2.
    n_cols : int
        Columns of each grid, at least 2.
    dtype : numpy integer type, default: numpy.int32
        Type of the indices.

    Returns
    -------
    (n_grids * (n_rows - 1) * (n_cols - 1), 4) ndarray of ``dtype``
        Point indices of each quad, turning as :func:`hairvtk.groom.shapes.grid_faces`.

    Examples
    --------
    >>> grid_cells(2, 2, 2)
    array([[0, 2, 3, 1],
           [4, 6, 7, 5]], dtype=int32)
    """
    one = grid_faces(n_rows, n_cols).astype(dtype).ravel()
    offsets = np.arange(n_grids, dtype=dtype) * dtype(n_rows * n_cols)
    return np.add(one[None, :], offsets[:, None]).reshape(-1, 4)  # long inner loop


class StrandTopology:
    """The strands' mesh arrays, allocated at once and filled span by span (on any thread).

    ``arrays`` holds ``strips`` (int32 triangle strips, one per band between
    two rings of samples, as :func:`grid_strips`), ``TCoords`` (float32 ``(s, t)``:
    along and around), ``s`` (float32, 0 at the root, 1 at the tip),
    ``strand_id`` and ``cluster_id`` (int32), one row per point, strand-major.
    :meth:`fill` writes the rows of a range of strands from one strand's
    pattern with broadcast copies and adds, which release the GIL, so spans
    fill in parallel with each other and with the strands' evaluation, and
    each thread first-touches the memory it writes.

    Parameters
    ----------
    n : int
        Number of strands.
    samples_along : int
        Rings of samples along each strand (rows of its grid), at least 2.
    samples_around : int
        Samples around each strand (columns of its grid).
    cluster_ids : (n,) array_like of int
        Each strand's cluster, copied to every point of it as ``cluster_id``.

    Attributes
    ----------
    arrays : dict of str to ndarray
        The mesh arrays named above, allocated but not yet written until
        :meth:`fill` covers their rows.

    Examples
    --------
    >>> import numpy as np
    >>> topology = StrandTopology(2, 3, 4, np.array([0, 5]))
    >>> topology.fill(0, 2).arrays["strips"].shape, topology.arrays["cluster_id"][11:13]
    ((4, 8), array([0, 5], dtype=int32))
    """

    def __init__(self, n: int, samples_along: int, samples_around: int, cluster_ids):
        self.n, self.per = n, samples_along * samples_around
        self.cluster_ids = np.asarray(cluster_ids, dtype=np.int32)
        self._strips = strip_pattern(samples_along, samples_around).ravel()
        s_one = np.repeat(along_parameters(samples_along).astype(np.float32), samples_around)
        t_one = np.tile(around_parameters(samples_around).astype(np.float32), samples_along)
        self._tcoords, self._s = np.column_stack([s_one, t_one]), s_one
        self.arrays = {
            "strips": empty((n * (samples_along - 1), 2 * samples_around), dtype=np.int32),
            "TCoords": empty((n * self.per, 2), dtype=np.float32),
            "s": empty(n * self.per, dtype=np.float32),
            "strand_id": empty(n * self.per, dtype=np.int32),
            "cluster_id": empty(n * self.per, dtype=np.int32),
        }

    def fill(self, start: int = 0, stop: int | None = None) -> "StrandTopology":
        """Write the rows of strands ``start:stop`` (default: all); returns ``self``.

        Parameters
        ----------
        start : int, default: 0
            First strand to write.
        stop : int or None, default: None
            One past the last strand to write; ``None`` means all ``n`` strands.

        Returns
        -------
        StrandTopology
            ``self``, its ``arrays`` rows of strands ``start:stop`` written.
        """
        stop = self.n if stop is None else stop
        rows = {name: array.reshape(self.n, -1)[start:stop] for name, array in self.arrays.items()}
        np.add(self._strips[None, :],
               (np.arange(start, stop, dtype=np.int32) * np.int32(self.per))[:, None],
               out=rows["strips"])
        np.copyto(rows["TCoords"], self._tcoords.reshape(1, -1))
        np.copyto(rows["s"], self._s[None])
        np.copyto(rows["strand_id"], np.arange(start, stop, dtype=np.int32)[:, None])
        np.copyto(rows["cluster_id"], self.cluster_ids[start:stop, None])
        return self


def strand_topology(n: int, samples_along: int, samples_around: int, cluster_ids) -> dict:
    """Everything but the points and normals of the strands' mesh (see :class:`StrandTopology`).

    Parameters
    ----------
    n : int
        Number of strands.
    samples_along : int
        Rings of samples along each strand, at least 2.
    samples_around : int
        Samples around each strand.
    cluster_ids : (n,) array_like of int
        Each strand's cluster.

    Returns
    -------
    dict of str to ndarray
        ``strips`` ``(n * (samples_along - 1), 2 samples_around)`` int32,
        ``TCoords`` ``(n * samples_along * samples_around, 2)`` float32, and
        ``s``, ``strand_id``, ``cluster_id`` with one value per point
        (float32, int32, int32), strand-major.

    Examples
    --------
    >>> import numpy as np
    >>> arrays = strand_topology(2, 3, 4, np.array([0, 5]))
    >>> arrays["strips"].shape, arrays["cluster_id"][11:13]
    ((4, 8), array([0, 5], dtype=int32))
    """
    return StrandTopology(n, samples_along, samples_around, cluster_ids).fill().arrays
