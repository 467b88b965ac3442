"""Sums of products in one fixed order: a strand's bits never depend on what is beside it.

BLAS picks its kernel by CPU, matrix shape and thread count, and a row's
rounding depends on where the row sits in the matrix: measured here with
OpenBLAS 0.3.31, the Haswell and Zen ``sgemm`` kernels give a row other
bits when the rows before it change (``K = 9``, ``N = 60``: every sixth row
of a matrix shifted by one row), and the kernels differ from each other.
So a strand computed in a block of 64 or of 1,024, with one thread or two,
alone or beside others, would not come out the same.

Every contraction that makes a result is written here instead as a fixed
sequence of numpy element-wise operations: ``out = a_0 b_0``, then
``out += a_k b_k`` for increasing ``k``, one multiply and one add at a time.
IEEE 754 rounds each of them exactly, SIMD or not, so an output element
depends on its own inputs only: not on the array's shape, the block, the
threads, the BLAS kernel or the CPU's vector width. No function here calls
BLAS. Basis matrices are applied by their non-zero band as sparse
matrices (:func:`banded`, :func:`band_matrix`: scipy's CSR product sums
each output's entries in order, as fast as BLAS here), small products term
by term (:func:`matmul`: a pass over the output per term), and the swept
sections by their structure (:mod:`hairvtk.nurbs.sweep`).
"""

from __future__ import annotations

import numpy as np


def banded(columns, values, array, *, axis: int = 0):
    """``sum_t values[j, t] * array[columns[j, t]]`` along ``axis``: a basis matrix by its band.

    A B-spline basis matrix ``B[j, i]`` has ``degree + 1`` non-zero entries a
    row (:func:`hairvtk.nurbs.basis.local_basis` gives where and what). It is
    applied here as a sparse matrix (scipy's CSR product): every output is
    ``0 + B[j, i_0] a_0 + B[j, i_1] a_1 + ...`` over its row's entries in
    column order, one multiply and one add at a time, whatever the other
    columns of ``array``; no BLAS.

    Parameters
    ----------
    columns : (m, p) int ndarray
    values : (m, p) ndarray
    array : ndarray
        ``array.shape[axis]`` control values.
    axis : int, default: 0

    Returns
    -------
    ndarray
        ``array``'s shape with ``m`` along ``axis``, in ``array``'s dtype.

    Examples
    --------
    >>> import numpy as np
    >>> banded(np.array([[0, 1], [1, 2]]), np.array([[0.5, 0.5], [0.25, 0.75]]),
    ...        np.array([0.0, 2.0, 4.0]))
    array([1. , 3.5])
    """
    array = np.asarray(array)
    axis = axis % array.ndim
    m = len(columns)
    n = array.shape[axis]
    matrix = band_matrix(columns, values, n, array.dtype)
    moved = np.moveaxis(array, axis, 0)
    result = matrix @ np.ascontiguousarray(moved).reshape(n, -1)  # (m, everything else)
    result = np.moveaxis(result.reshape(m, *moved.shape[1:]), 0, axis)
    return result if axis == 0 else np.ascontiguousarray(result)


def band_matrix(columns, values, n: int, dtype):
    """The sparse ``(m, n)`` matrix whose row ``j`` is ``values[j, t]`` at ``columns[j, t]``.

    ``matrix @ array`` (scipy's CSR product) is :func:`banded`'s sum, for
    callers that apply one matrix many times: each output is
    ``0 + values[j, 0] a_0 + values[j, 1] a_1 + ...`` in the row's order
    (``columns`` increasing along each row), whatever the other columns of
    ``array``.

    Parameters
    ----------
    columns : (m, p) int array_like
        Each row's columns, increasing along the row.
    values : (m, p) array_like
        Each row's values at those columns.
    n : int
        The matrix's number of columns.
    dtype : numpy dtype
        The matrix's type.

    Returns
    -------
    scipy.sparse.csr_array
        The ``(m, n)`` matrix.
    """
    from scipy.sparse import csr_array

    columns = np.asarray(columns)
    m, p = columns.shape
    return csr_array((np.asarray(values, dtype=dtype).ravel(), columns.ravel(),
                      np.arange(0, m * p + 1, p)), shape=(m, n))


def matmul(a, b, *, out=None):
    """``a @ b`` (with numpy's broadcasting of stacks), summed in increasing ``k``, no BLAS.

    For small inner sizes (a frame's 3, a basis's few control points): each
    term is a pass over the output.

    Parameters
    ----------
    a : (..., m, k) ndarray
        The left factor.
    b : (..., k, n) ndarray
        The right factor.
    out : (..., m, n) ndarray, optional
        Where to write the product.

    Returns
    -------
    (..., m, n) ndarray
        The product (``out`` when given).

    Examples
    --------
    >>> import numpy as np
    >>> matmul(np.array([[1.0, 2.0]]), np.array([[3.0], [4.0]]))
    array([[11.]])
    """
    a, b = np.asarray(a), np.asarray(b)
    if a.ndim < 2 or b.ndim < 2 or a.shape[-1] != b.shape[-2]:
        raise ValueError(f"matmul needs (..., n, k) and (..., k, m), got {a.shape} and {b.shape}")
    dtype = np.result_type(a, b)
    shape = np.broadcast_shapes(a.shape[:-2], b.shape[:-2]) + (a.shape[-2], b.shape[-1])
    if out is None:
        out = np.empty(shape, dtype)
    np.multiply(a[..., :, 0:1], b[..., 0:1, :], out=out)
    term = np.empty_like(out)
    for k in range(1, a.shape[-1]):  # over the (small) inner size
        np.multiply(a[..., :, k:k + 1], b[..., k:k + 1, :], out=term)
        out += term
    return out


def dot3(a, b):
    """Dot products of vectors stored coordinates first (``(3, ...)``).

    ``a_x b_x + a_y b_y + a_z b_z``.

    Parameters
    ----------
    a, b : (3, ...) ndarray
        Vectors, coordinates first.

    Returns
    -------
    (...) ndarray
        Their dot products.

    Examples
    --------
    >>> import numpy as np
    >>> dot3(np.array([[1.0], [2.0], [3.0]]), np.array([[4.0], [5.0], [6.0]]))
    array([32.])
    """
    out = a[0] * b[0]
    out += a[1] * b[1]
    out += a[2] * b[2]
    return out

