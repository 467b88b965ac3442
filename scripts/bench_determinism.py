"""What the same bits on every machine cost: fixed-order sums against the BLAS contractions they replaced.

    python scripts/bench_determinism.py [--rounds 7]

hairvtk sums every contraction of a result in one fixed order without BLAS
(``hairvtk/nurbs/exact.py``), so a strand's bits do not depend on its block,
the threads, the other strands or the BLAS kernel. The baseline is the code
it replaced, kept here only to be measured against: the swept tubes as three
``np.matmul`` calls per span of 1,024 strands (``curves = frames @ B_u``,
``points = curves.T @ table``, ``normals = terms @ table``) and the modifier
stack's centreline sampling as ``values @ basis``. Both run in this process,
taking turns, best of ``rounds``, BLAS pinned to one thread:

1. Figure 13 grown and meshed (``grow(params).surface``, 5,000 strands 20 x 20).
2. The five-modifier stack (clump, curl, frizz, cut, gravity) on 5,000 strands.

Target (issue 20): at most 1.10x.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import time

import numpy as np


def _blas_sweep_evaluate(self, frames, out, normals_out):
    """The swept tubes as BLAS products (the code before issue 20)."""
    from hairvtk.nurbs.basis import basis_matrices
    from hairvtk.nurbs.sweep import FRAME_ROWS, _cross

    n = frames.shape[2]
    m_u, m_v = self.shape
    dtype = out.dtype
    key = ("blas", dtype)
    if key not in self._cast:
        b_u, db_u = basis_matrices(self.knots_u, self.degree_u, self.u)
        x, y = self._section_xy
        table = np.einsum("mb,kl->mkbl", np.stack([x, y, np.ones_like(x)]),
                          np.eye(3)).reshape(FRAME_ROWS, -1)
        self._cast[key] = tuple(np.ascontiguousarray(a, dtype=dtype) for a in
                                (b_u.T, db_u.T, table, self._normal_table))
    basis_t, d_basis_t, point_table, normal_table = self._cast[key]
    for start in range(0, n, 1024):
        block = frames[:, :, start:start + 1024]
        c = block.shape[2]
        flat = np.ascontiguousarray(block.transpose(1, 2, 0), dtype=dtype).reshape(FRAME_ROWS * c, -1)
        curves = np.matmul(flat, basis_t).reshape(FRAME_ROWS, c * m_u)
        np.matmul(curves.T, point_table, out=out[start:start + c].reshape(c * m_u, m_v * 3))
        d_curves = np.matmul(flat, d_basis_t).reshape(FRAME_ROWS, c * m_u)
        terms = np.empty((3, 6, c * m_u), dtype)
        tmp = np.empty(c * m_u, dtype)
        f, g = curves[0:3], curves[3:6]
        d_f, d_g, d_c = d_curves[0:3], d_curves[3:6], d_curves[6:9]
        for t, (a, b) in enumerate(((d_c, f), (d_c, g), (d_f, f), (d_f, g), (d_g, f), (d_g, g))):
            _cross(a, b, terms[:, t], tmp)
        planes = np.empty((3, c * m_u, m_v), dtype)
        for k in range(3):
            np.matmul(terms[k].T, normal_table, out=planes[k])
        length = np.sqrt(planes[0] ** 2 + planes[1] ** 2 + planes[2] ** 2)
        by_row = normals_out[start:start + c].reshape(c * m_u, m_v, 3)
        for k in range(3):
            np.divide(planes[k], length, out=by_row[:, :, k])


def _blas_banded(columns, values, array, *, axis=0, out=None):
    """A basis's band as the dense BLAS product it replaced (for the modifiers' sampling)."""
    m = len(columns)
    n_control = int(columns.max()) + 1
    dense = np.zeros((m, max(n_control, array.shape[axis])), array.dtype)
    np.put_along_axis(dense, columns, values.astype(array.dtype), axis=1)
    moved = np.moveaxis(array, axis, -1)
    return np.moveaxis(np.matmul(moved, dense.T), -1, axis)


@contextlib.contextmanager
def blas_baseline():
    """Swap the BLAS contractions back in, for the baseline runs."""
    from hairvtk.groom import modifiers
    from hairvtk.nurbs import sweep

    saved = sweep.SweepEvaluator._evaluate, modifiers.banded
    sweep.SweepEvaluator._evaluate, modifiers.banded = _blas_sweep_evaluate, _blas_banded
    try:
        yield
    finally:
        sweep.SweepEvaluator._evaluate, modifiers.banded = saved


STACK = [{"type": "clump", "tightness": 0.6}, {"type": "curl", "radius": 2.0, "frequency": 0.05},
         {"type": "frizz", "amplitude": 0.5}, {"type": "cut", "fraction": 0.8, "random": 0.3},
         {"type": "gravity", "strength": 0.5}]


def _turns(work, rounds):
    """Best times of ``work()`` now and under the BLAS baseline, taking turns."""
    fixed, blas = [], []
    for _ in range(rounds):
        for times, context in ((fixed, contextlib.nullcontext), (blas, blas_baseline)):
            with context():
                gc.collect()
                start = time.perf_counter()
                work()
                times.append(time.perf_counter() - start)
    return min(fixed), min(blas)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    from hairvtk import grow
    from hairvtk.groom.modifiers import apply_modifiers
    from hairvtk.groom.presets import load_preset

    fig13 = load_preset("fig13")
    params = load_preset("fig13", modifiers=STACK)
    grown = grow(params.replace(modifiers=()), tessellate=False)
    grow(fig13).surface  # warm imports and caches
    with blas_baseline():
        grow(fig13).surface
    result = {}
    with threadpool_limits(1):
        for key, label, work in (
                ("fig13", "Figure 13 grown and meshed (5,000 strands, 20 x 20)",
                 lambda: grow(fig13).surface),
                ("stack", "five modifiers on 5,000 strands",
                 lambda: apply_modifiers(grown.strands, params, shape=grown.shape))):
            fixed, blas = _turns(work, args.rounds)
            result[key] = {"fixed_s": fixed, "blas_s": blas, "ratio": fixed / blas}
            print(f"  {label}: fixed order {fixed * 1e3:.1f} ms, BLAS {blas * 1e3:.1f} ms, "
                  f"{fixed / blas:.2f}x (target <= 1.10x)")
    result["markdown"] = [
        "Measured by `scripts/bench_determinism.py` (fixed-order sums against the BLAS products "
        "they replaced, taking turns in one process, best of the rounds, BLAS on one thread).",
        "",
        "| what | fixed order | BLAS | ratio | target |",
        "|---|---:|---:|---:|---|",
        *(f"| {label} | {result[k]['fixed_s'] * 1e3:.1f} ms | {result[k]['blas_s'] * 1e3:.1f} ms "
          f"| {result[k]['ratio']:.2f}x | <= 1.10x |"
          for k, label in (("fig13", "Figure 13 grown and meshed"),
                           ("stack", "five-modifier stack, 5,000 strands")))]
    return result


if __name__ == "__main__":
    main()
