"""Values at a groom's spine samples taken to the points of a hair mesh, block by block.

A hair mesh's points each name their strand (``strand_id``) and their parameter ``s``
along it. Where every ``s`` is one of the spine samples (:func:`on_samples`), a table of
values per sample is gathered to the points (:func:`gather_samples`); elsewhere they are
interpolated between samples (:func:`point_values`). :mod:`hairvtk.view.actors` gives the
hair mesh its colours, occlusion and tangents this way.
"""

from __future__ import annotations

import numpy as np

#: Points coloured per block (the float64 temporaries stay a few MiB).
COLOR_BLOCK = 65536


def on_samples(s, samples_along: int) -> bool:
    """Whether each ``s`` is one of the ``samples_along`` spine samples, within 1e-3 of a step.

    Parameters
    ----------
    s : array_like
    samples_along : int

    Returns
    -------
    bool
    """
    s = np.asarray(s)
    scale = np.float32(samples_along - 1)
    for rows in _blocks(len(s)):  # blocks: no temporaries the size of the mesh
        position = np.asarray(s[rows], dtype=np.float32) * scale
        np.abs(np.subtract(position, np.rint(position), out=position), out=position)
        if position.size and position.max() > 1e-3:
            return False
    return True


def gather_samples(tables, strand_id, s, samples_along: int) -> list:
    """Values per spine sample at mesh points, one array per table.

    Each point's flat index ``strand * samples_along + sample`` is made and used block by
    block (the points' index is never made whole).

    Parameters
    ----------
    tables : sequence of ndarray
        Each ``(n_strands * samples_along, ...)``.
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like
        On the samples (:func:`on_samples`).
    samples_along : int

    Returns
    -------
    list of ndarray
        Each ``(n_points, ...)``, of its table's dtype.
    """
    strand_id, s = np.asarray(strand_id), np.asarray(s)
    dtype = _index_dtype(strand_id, samples_along)
    outs = [np.empty((len(s),) + table.shape[1:], dtype=table.dtype) for table in tables]
    for rows in _blocks(len(s)):
        flat = _sample_index(strand_id[rows], s[rows], samples_along, dtype)
        for table, out in zip(tables, outs):
            np.take(table, flat, axis=0, out=out[rows])
    return outs


def _blocks(n: int):
    return (slice(start, start + COLOR_BLOCK) for start in range(0, n, COLOR_BLOCK))


def _index_dtype(strand_id, samples_along: int):
    return np.int32 if (int(strand_id.max(initial=0)) + 1) * samples_along < 2**31 else np.int64


def _sample_index(strand_id, s, samples_along: int, dtype) -> np.ndarray:
    flat = strand_id.astype(dtype)
    flat *= samples_along
    flat += np.rint(np.asarray(s, dtype=np.float32) * np.float32(samples_along - 1)).astype(dtype)
    return flat


def point_values(samples, strand_id, s) -> np.ndarray:
    """Values at the spine samples ``(n, m)`` interpolated to mesh points (``strand_id``, ``s``).

    Parameters
    ----------
    samples : (n, m) array_like
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like

    Returns
    -------
    (n_points,) float32 ndarray
        Linear in ``s`` between samples.
    """
    samples = np.asarray(samples, dtype=np.float32)
    m = samples.shape[1]
    position = np.clip(np.asarray(s, dtype=np.float32), 0.0, 1.0) * (m - 1)
    first = np.minimum(position.astype(np.int64), m - 2)
    frac = position - first
    strand_id = np.asarray(strand_id)
    return samples[strand_id, first] * (1.0 - frac) + samples[strand_id, first + 1] * frac


def sample_parameters(samples_along: int, samples=None) -> np.ndarray:
    """The spine samples' parameters along the strand (those of indices ``samples`` only).

    Parameters
    ----------
    samples_along : int
    samples : array_like of int, optional
        Indices of spine samples: their parameters only.

    Returns
    -------
    (samples_along,) or (len(samples),) float ndarray
        From 0 at the root to 1 at the tip.
    """
    from ..groom.tubes import along_parameters

    t = along_parameters(samples_along)
    return t if samples is None else t[np.asarray(samples)]
