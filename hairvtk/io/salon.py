"""USC-HairSalon's ``.data`` hair styles: read and write, validated, without a loop over strands.

The format (Hu et al., *Single-View Hair Modeling Using a Hairstyle
Database*, SIGGRAPH 2015; the USC-HairSalon dataset): little-endian
``int32`` strand count, then for each strand an ``int32`` point count and
that many ``float32`` xyz triples. Strands of one point mark a root without
hair (the dataset's 10,000 roots on one scalp, some bald); the reader skips
them and counts them.

Every field is 4 bytes, so the file is one array of 32-bit words and a
strand's header sits ``1 + 3 * count`` words after the previous one. That
chain is sequential by nature; it is followed here without a Python loop:

1. *Candidates*: words that can be a point count (an integer in
   ``[0, MAX_POINTS]``; as float32 such a word is zero or a denormal below
   1e-38, which hair coordinates essentially never are). Each candidate's
   successor ``p + 1 + 3 w[p]`` is looked up among the candidates
   (``np.searchsorted``).
2. *Fast path*: if every candidate's successor is the next candidate and the
   last one's is the end of the file, the candidates are the headers (one
   pass over the file: the usual case).
3. Otherwise (coordinates that are exactly 0.0, a damaged file), the chain
   from word 0 is found by pointer jumping over the candidates' successor
   table (``log2(n_strands)`` gathers), which is exact for any file.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from .atomic import check_output_path, write_bytes_atomic
from .errors import HairFormatError, HairFormatWarning
from .hair import BinaryReader

#: The largest point count one strand may have.
MAX_POINTS = 1 << 24


def write_salon(path, points, counts) -> Path:
    """Write strands as a USC-HairSalon ``.data`` file, atomically.

    Parameters
    ----------
    path : str or Path
        Destination ``.data`` file.
    points : (n_points, 3) array_like
        All points, one strand after another.
    counts : (n_strands,) array_like of int
        Points per strand (1 is a root without hair), each in ``[1, MAX_POINTS]``.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "style.data"
    >>> _ = write_salon(path, np.arange(15.0).reshape(5, 3), [1, 4])
    >>> arrays, info = read_salon_arrays(path)
    >>> arrays["counts"].tolist(), info["skipped_roots"]
    ([4], 1)
    """
    path = check_output_path(path, suffixes={".data"})
    points = np.asarray(points, dtype=np.float64)
    counts = np.asarray(counts)
    if counts.ndim != 1 or (counts.size and counts.dtype.kind not in "iu"):
        raise ValueError(f"counts must be a 1-D integer array, got {counts.dtype} {counts.shape}")
    if counts.size and (counts.min() < 1 or counts.max() > MAX_POINTS):
        raise ValueError(f"counts must be in [1, {MAX_POINTS}], got [{int(counts.min())}, "
                         f"{int(counts.max())}]")
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must have shape (n_points, 3), got {points.shape}")
    counts = counts.astype(np.int64)
    if int(counts.sum()) != len(points):
        raise ValueError(f"counts add up to {int(counts.sum())} points, got {len(points)} points")
    if len(counts) > 2**31 - 1:
        raise ValueError(f"too many strands for a .data file: {len(counts)}")
    if not np.all(np.isfinite(points)):
        raise ValueError("points must be finite (no NaN or inf)")
    n = len(counts)
    words = np.empty(1 + n + 3 * len(points), dtype="<i4")
    words[0] = n
    starts = np.zeros(n, dtype=np.int64)
    np.cumsum(counts[:-1], out=starts[1:])
    heads = 1 + np.arange(n, dtype=np.int64) + 3 * starts
    coordinates = np.ones(len(words), dtype=bool)
    coordinates[0] = False
    coordinates[heads] = False
    words[heads] = counts
    words.view("<f4")[coordinates] = points.astype("<f4").ravel()
    return write_bytes_atomic(path, words.tobytes())


def _chain(table: np.ndarray, start: int, n: int) -> np.ndarray:
    """``table^j(start)`` for ``j = 0 .. n - 1`` by pointer jumping.

    ``table`` maps a sink to itself.
    """
    steps = np.arange(n, dtype=np.int64)
    nodes = np.full(n, start, dtype=np.int64)
    jump, bit = table, 0
    while (1 << bit) < n:
        take = ((steps >> bit) & 1).astype(bool)
        nodes[take] = jump[nodes[take]]
        jump = jump[jump]
        bit += 1
    return nodes


def strand_headers(words: np.ndarray, n_strands: int, *, where: str = "the file",
                   width: int = 3, kind: str = ".data") -> np.ndarray:
    """Word positions of the strand headers of a ``.data`` body (see the module's notes).

    Parameters
    ----------
    words : (n_words,) int32 ndarray
        The file after the strand count.
    n_strands : int
        The strand count from the file's first word.
    where : str, default: "the file"
        The file, as the messages name it (its path's ``repr``).
    width : int, default: 3
        Words per point after each header: 3 in a ``.data`` file (xyz), 7 in
        CT2Hair's ``.bin`` (:mod:`hairvtk.io.ct2hair`).
    kind : str, default: ".data"
        The format's name in the messages.

    Returns
    -------
    (n_strands + 1,) int64 ndarray
        Header positions, and the position just after the last strand.

    Raises
    ------
    HairFormatError
        If the chain of point counts does not fit the file.
    """
    size = len(words)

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
        return HairFormatError(f"{where} is not a valid {kind} file: {what}")

    if n_strands == 0:
        return np.zeros(1, dtype=np.int64)
    if size == 0:
        raise bad(f"truncated: it ends after the strand count, which says {n_strands} strands")
    candidates = np.flatnonzero((words >= 0) & (words <= MAX_POINTS))
    successors = candidates + 1 + width * words[candidates].astype(np.int64)
    if (len(candidates) == n_strands and candidates[0] == 0 and successors[-1] == size
            and np.array_equal(successors[:-1], candidates[1:])):
        return np.append(candidates, size)
    sink = len(candidates)
    found = np.searchsorted(candidates, successors)
    hit = found < sink
    hit[hit] = candidates[found[hit]] == successors[hit]
    table = np.append(np.where(hit, found, sink), sink)
    if not len(candidates) or candidates[0] != 0:
        raise bad(f"strand 0 has point count {int(words[0])} (negative or over {MAX_POINTS})")
    nodes = _chain(table, 0, n_strands)
    lost = np.flatnonzero(nodes == sink)
    if lost.size:
        j = int(lost[0])
        previous = int(nodes[j - 1])
        after = int(successors[previous])
        count = int(words[candidates[previous]])
        byte = 4 * (1 + after)
        if after > size:
            raise bad(f"truncated: strand {j - 1} has {count} points, which need "
                      f"{4 * (1 + after)} bytes, the file has "
                      f"{4 * (1 + size)} (of {n_strands} strands)")
        if after == size:
            raise bad(f"truncated: it ends after {j} of the {n_strands} strands its count says")
        raise bad(f"strand {j} has point count {int(words[after])} at byte {byte} (negative or "
                  f"over {MAX_POINTS})")
    heads = candidates[nodes]
    end = int(successors[nodes[-1]])
    if end > size:
        count = int(words[heads[-1]])
        raise bad(f"truncated: strand {n_strands - 1} has {count} points, which need "
                  f"{4 * (1 + end)} bytes, the file has {4 * (1 + size)}")
    return np.append(heads, end)


def read_counted_strands(path, kind: str, *, width: int, copies: int,
                         max_memory: float | None = None) -> tuple:
    """The rows of a file of 32-bit words: a strand count, then per strand a count and its rows.

    What USC-HairSalon's ``.data`` (rows of 3) and CT2Hair's ``.bin`` (rows of 7,
    :mod:`hairvtk.io.ct2hair`) share: the little-endian ``int32`` strand count read and
    checked, the memory guard, the words read at once, the strand headers found
    (:func:`strand_headers`) and trailing bytes warned about; the rows are the float32 words
    that are not headers.

    Parameters
    ----------
    path : str or Path
        The file.
    kind : str
        The format's name in the messages (``".data"``, ``".bin"``).
    width : int
        Words per row (per point) after each strand's header.
    copies : int
        Bytes the read holds per byte of the file, for the memory guard (with 32 per strand).
    max_memory : float or None, default: None
        Bytes the read may allocate (None: half the available memory); checked from the
        file's size and strand count before any array is allocated.

    Returns
    -------
    reader : hairvtk.io.hair.BinaryReader
        The reader (closed), for its ``where`` and :meth:`~hairvtk.io.hair.BinaryReader.bad`.
    n_strands : int
        The strand count the file says.
    counts : (n_strands,) int64 ndarray
        Rows per strand, as the file says (zero and one included).
    rows : (counts.sum(), width) float32 ndarray
        Every strand's rows, one strand after another (a view of the words read).
    trailing : int
        The bytes after the last strand, ignored with a
        :class:`~hairvtk.io.errors.HairFormatWarning`.

    Raises
    ------
    HairFormatError
        Naming the file and the fault: truncated, a negative strand count, a count that does
        not fit the file.
    hairvtk.groom.MemoryLimitError
        If the file needs more memory than ``max_memory``.
    """
    with BinaryReader(path, kind) as reader:
        where, bad, size = reader.where, reader.bad, reader.size
        head = reader.read_header(4, "strand count")
        n_strands = int(np.frombuffer(head, dtype="<i4")[0])
        if n_strands < 0:
            raise bad(f"negative strand count {n_strands}")
        n_words = (size - 4) // 4
        if n_strands > n_words:
            raise bad(f"truncated: the count says {n_strands} strands (at least "
                      f"{4 + 4 * n_strands} bytes), the file has {size} bytes")
        from .arrays import check_read_memory

        check_read_memory(path, copies * size + 32 * n_strands, max_memory=max_memory)
        words = np.empty(n_words, dtype="<i4")
        got = reader.readinto(words)
        if got != words.nbytes:
            raise bad(f"truncated: read {4 + got} bytes of {size}")
    heads = strand_headers(words, n_strands, where=where, width=width, kind=kind)
    end = int(heads[-1])
    heads = heads[:-1]
    trailing = size - 4 - 4 * end
    if trailing:  # stacklevel: the reader's caller, as the format's reader warns
        warnings.warn(f"{where}: ignoring {trailing} trailing bytes after the {n_strands} strands",
                      HairFormatWarning, stacklevel=3)
    counts = words[heads].astype(np.int64)
    values = np.ones(end, dtype=bool)
    values[heads] = False
    rows = words[:end].view("<f4")[values].reshape(-1, width)
    return reader, n_strands, counts, rows, trailing


def read_salon_arrays(path, *, max_memory: float | None = None) -> tuple[dict, dict]:
    """The strands of a USC-HairSalon ``.data`` file, validated; roots without hair skipped.

    Parameters
    ----------
    path : str or Path
    max_memory : float, optional
        Bytes the read may allocate; by default the loading memory guard's
        limit. Checked from the file's size and strand count before any
        array is allocated.

    Returns
    -------
    arrays : dict
        ``points (n_points, 3) float32`` and ``counts (n_strands,) int64`` of the
        strands with two or more points.
    info : dict
        ``n_strands_in_file``, ``skipped_roots`` (strands of one point),
        ``empty_strands`` (strands of zero points) and ``trailing_bytes``.

    Raises
    ------
    HairFormatError
        Naming the file and the fault: truncated, a negative strand count, a
        point count that does not fit, NaN or infinite coordinates.
    hairvtk.groom.MemoryLimitError
        If the file needs more memory than ``max_memory``.
    """
    reader, n_strands, counts, points, trailing = read_counted_strands(
        path, ".data", width=3, copies=2, max_memory=max_memory)
    bad = reader.bad
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        index = int(np.argmax(~finite))
        strand = int(np.searchsorted(np.cumsum(counts), index, side="right"))
        raise bad(f"point {index} (strand {strand}) is not finite ({points[index]})")
    hair = counts >= 2
    if not hair.all():
        points = points[np.repeat(hair, counts)]
    info = {"n_strands_in_file": n_strands, "skipped_roots": int(np.count_nonzero(counts == 1)),
            "empty_strands": int(np.count_nonzero(counts == 0)), "trailing_bytes": trailing}
    return {"points": points, "counts": counts[hair]}, info
