"""Text rows of numbers formatted by numpy, for the OBJ writer.

Python's ``%`` formats one number at a time, in the interpreter;
an OBJ of Figure 14 holds 40 million. Here a block of rows becomes one
``uint8`` matrix of characters (every number right-aligned in a column as
wide as the block's widest) and a mask of the characters to keep, so the
row text is ``chars[keep]`` (a block of a few thousand rows keeps the
matrix in the cache: ``BLOCK_ROWS``): the same text as ``"%.{d}f"``, made by
integer arithmetic over whole columns. A float32 value times ``10**d`` is
exact in float64 for ``d <= 8``, so rounding it to the nearest integer
(ties to even) is what ``%f`` does with the exact value: the text is
``%``'s but for zero's sign (``-0.000`` is written ``0.000``). Columns
that are not finite or too large for int64 go through ``%``.
``scripts/bench_export.py`` measures it against VTK's writer
(``docs/benchmarks.md``).
"""

from __future__ import annotations

import numpy as np

#: ``_GROUPS[k]`` is the four ASCII digits of ``k``, zero-padded, as one 4-byte word: numbers are
#: split in base 10,000 and each group is one gather.
#: Rows per call of :func:`format_rows` in the writer: faster than 65,536, whose matrix
#: of characters falls out of the cache (``scripts/bench_export.py`` measures it).
BLOCK_ROWS = 4096

_GROUPS = np.frombuffer("".join(f"{k:04d}" for k in range(10_000)).encode("ascii"), dtype=np.uint32)


def _scaled(values, decimals):
    """The column as integers (``values * 10**decimals`` to the nearest) and its widest text.

    None for a float column that is not finite or too large for int64.
    """
    if decimals is None:
        scaled = np.asarray(values).astype(np.int64)
    else:
        values = np.asarray(values, dtype=np.float64)
        too_big = np.abs(values).max(initial=0) * 10.0 ** decimals >= 2**62
        if not np.isfinite(values).all() or too_big:
            return None
        scaled = np.rint(values * 10.0 ** decimals).astype(np.int64)
    places = decimals or 0
    digits = max(places + 1, len(str(int(np.abs(scaled).max(initial=0)))))
    return scaled, digits, places


def _fill(chars, keep, scaled, digits, places):
    """Write one column's text into ``chars``/``keep`` ``(n, 1 + digits + (places > 0))``."""
    magnitude = np.abs(scaled)
    chars[:, 0] = ord("-")
    keep[:, 0] = scaled < 0  # -0.000 would need the sign of zero: written 0.000
    n_groups = -(-digits // 4)
    groups = np.empty((len(scaled), n_groups), np.int64)
    rest = magnitude
    for g in range(n_groups - 1, -1, -1):  # base-10,000 digits, least significant last
        rest, groups[:, g] = np.divmod(rest, 10_000)
    text = _GROUPS[groups].view(np.uint8)[:, 4 * n_groups - digits:]
    integer = digits - places
    point = 1 + integer  # the column of the decimal point, if any
    chars[:, 1:point] = text[:, :integer]
    keep[:, point - 1] = True  # the units digit
    for j in range(integer - 1):  # a leading digit is kept once the value reaches it
        keep[:, 1 + j] = magnitude >= 10 ** (digits - 1 - j)
    if places:
        chars[:, point] = ord(".")
        chars[:, point + 1:] = text[:, integer:]
        keep[:, point:] = True


def format_rows(prefix: str, columns, separators) -> bytes:
    r"""Rows ``prefix + col0 + sep0 + col1 + ... + "\n"`` as ASCII bytes.

    Parameters
    ----------
    prefix : str
        Text starting every row (``"v "``).
    columns : sequence of (ndarray, int or None)
        Each column's values and decimals (``None``: an integer, ``%d``).
    separators : sequence of str
        Text after each column but the last (``" "`` or ``"/"``).

    Examples
    --------
    >>> import numpy as np
    >>> format_rows("v ", [(np.array([1.25, -0.5]), 2), (np.array([10.0, 0.004]), 2)], [" "])
    b'v 1.25 10.00\nv -0.50 0.00\n'
    """
    n = len(columns[0][0])
    once = {(id(values), decimals): (values, decimals) for values, decimals in columns}
    once = {key: _scaled(*column) for key, column in once.items()}  # a column given again: once
    scaled = [once[id(values), decimals] for values, decimals in columns]
    if any(column is None for column in scaled):
        row = prefix + "".join("%" + ("d" if d is None else f".{d}f") + sep
                               for (_, d), sep in zip(columns, list(separators) + ["\n"]))
        table = np.column_stack([values for values, _ in columns]).astype(object)
        return ((row * n) % tuple(table.ravel().tolist())).encode("ascii")
    texts = [prefix, *separators, "\n"]
    width = (sum(len(t) for t in texts)
             + sum(1 + digits + (places > 0) for _, digits, places in scaled))
    chars = np.empty((n, width), np.uint8)
    keep = np.empty((n, width), bool)
    at = 0

    def literal(text):
        nonlocal at
        chars[:, at:at + len(text)] = np.frombuffer(text.encode("ascii"), np.uint8)
        keep[:, at:at + len(text)] = True
        at += len(text)

    literal(prefix)
    done = {}  # a column given again (OBJ's v/vt/vn share an index) is copied, not written again
    for i, ((values, digits, places), (given, decimals)) in enumerate(zip(scaled, columns)):
        size = 1 + digits + (places > 0)
        here = slice(at, at + size)
        if (id(given), decimals) in done:
            there = done[id(given), decimals]
            chars[:, here], keep[:, here] = chars[:, there], keep[:, there]
        else:
            _fill(chars[:, here], keep[:, here], values, digits, places)
            done[id(given), decimals] = here
        at += size
        literal(separators[i] if i < len(scaled) - 1 else "\n")
    return chars[keep].tobytes()
