"""Strands as inextensible chains with bending stiffness, stepped in time (numpy, no VTK).

The model: every strand a chain of points of mass 1 per unit length, its
root pinned to the base and clamped along its rest direction (as a follicle
holds it), its edges inextensible and its bends elastic, stepped in
substeps of ``h`` seconds, each:

1. **forces**: velocities take gravity and wind;
2. **bending, implicit**: ``(M + h^2 K) v' = M v + h f(x)`` (backward Euler
   for the bending force ``f = -grad E``). The energy is
   ``E = sum_i k_i / 2 |C_i|^2``, ``C_i = e_i - rho_i e_{i-1} - b_i``, with
   ``e_i = x_{i+1} - x_i``, ``rho_i`` the rest ratio of the two edges and
   ``b_i`` the rest bend (the root's ``e_{-1}`` runs from a fixed ghost
   point behind the root, which clamps the root). With
   ``k_i = EI / l_i^3`` this is the discrete Euler-Bernoulli energy
   ``1/2 integral EI kappa^2 ds`` (``|C_i| ~ kappa l^2``); with mass 1 per
   unit length, only ``B = EI / mu`` (length^4 / s^2) matters. ``K`` is
   constant and pentadiagonal along a chain: it is factored once
   (``L D L^T``) and every substep is a forward and a backward substitution
   along the chain, vectorised across strands. Unconditionally stable, and
   a strand at rest under gravity sits where the static beam does (the
   cantilever test);
3. **inextensibility**: the *fast projection* (R. Goldenthal, D. Harmon,
   R. Fattal, M. Bercovier, E. Grinspun, *Efficient Simulation of
   Inextensible Cloth*, SIGGRAPH 2007): Newton steps on the edge constraints
   ``|e_j| = l_j``, each a tridiagonal solve along the chain (Thomas), the
   points moved by ``W J^T lambda``: a projection weighted by mass, so the
   velocities taken after it stay consistent (position-based dynamics:
   M. Müller, B. Heidelberger, M. Hennix, J. Ratcliff, *Position Based
   Dynamics*, 2007); one step here;
4. collisions with the base (:mod:`.colliders`): points closer than the
   collision thickness (the strand radius, or a point's own distance at
   rest where the groom puts it nearer) are pushed out along the distance's
   gradient; where any was, a Newton step and the push again; then the
   lengths are projected last, every strand until its edges are within
   :data:`TOLERANCE` of its shortest (at most :data:`PROJECTIONS` steps;
   two or three, and later steps take only the strands not there yet);
5. velocities from positions, ``(x' - x) / h``, damped by ``exp(-damping h)``.

This is position-based dynamics in the split of its later forms (XPBD and
*small steps*, M. Macklin et al. 2016, 2019: positions projected after an
unconstrained step, velocities from positions), with the bending taken
implicitly rather than as a compliant constraint: a compliant constraint
solved by one sweep a substep is softer than its stiffness by
``1 + h^2 k W``, which for a hair's 20 points is large unless the substeps
run in the hundreds a frame (measured: 2-9 x the beam's droop at 64).

Arrays are planar and chain-major, ``(3, m, n)`` (coordinate, point along
the chain, strand), so the loops along a chain read contiguous rows. Only
element-wise numpy is used: no BLAS, so frames do not depend on the CPU,
the kernel or the threads. The rest shape is kept in world space (a
strand's bends are measured against its rest bends as they were): a groom
keeps its style, and a rigid swing of a curly strand meets a small
restoring force. Self-collision is not modelled.
"""

from __future__ import annotations

import numpy as np

#: Newton steps of a substep's last projection, at most (it stops at :data:`TOLERANCE`).
PROJECTIONS = 8
#: Edge length error (a fraction of the strand's shortest edge) where a strand's projection stops.
TOLERANCE = 1e-6


def dot(a, b):
    """Dot products of planar vectors ``(3, ...)``.

    In a fixed order (x, then y, then z), with no BLAS: the same bits whatever the layout.

    Parameters
    ----------
    a, b : (3, ...) ndarray
        Planar vectors (one array per coordinate), broadcast against each other.

    Returns
    -------
    (...) ndarray
        ``a[0] * b[0] + a[1] * b[1] + a[2] * b[2]``.

    Examples
    --------
    >>> import numpy as np
    >>> dot(np.array([[1.0, 2.0], [0.0, 1.0], [2.0, 0.0]]), np.array([[3.0], [1.0], [1.0]]))
    array([5., 7.])
    """
    out = a[0] * b[0]
    out += a[1] * b[1]
    out += a[2] * b[2]
    return out


class Chains:
    """Many strands of ``m`` points each, root pinned: positions and velocities ``(3, m, n)``.

    Parameters
    ----------
    rest : (n, m, 3) ndarray
        Rest positions, root first.
    rigidity : (n,) array_like
        Bending rigidity per unit mass ``B = EI / mu`` (length^4 / s^2).
    counts : (n,) array_like of int, optional
        Points of each strand when fewer than ``m`` (the rest are inert padding).
    """

    def __init__(self, rest, rigidity, *, counts=None):
        rest = np.asarray(rest, dtype=float)
        n, m, _ = rest.shape
        if m < 2:
            raise ValueError(f"strands need at least 2 points, got {m}")
        self.n, self.m = n, m
        counts = np.full(n, m) if counts is None else np.asarray(counts)
        alive = np.arange(m)[:, None] < counts[None, :]  # (m, n)
        self.x = np.ascontiguousarray(rest.transpose(2, 1, 0))  # (3, m, n)
        self.v = np.zeros_like(self.x)
        edges = self.x[:, 1:] - self.x[:, :-1]
        self.edge_alive = alive[1:].astype(float)  # (m - 1, n)
        self.rest_length = np.sqrt(dot(edges, edges)) * self.edge_alive
        length = self.rest_length
        mass = np.zeros((m, n))
        mass[1:] += 0.5 * length
        mass[:-1] += 0.5 * length
        self.free = (mass > 0) & alive
        self.free[0] = False
        self.mass = np.where(self.free, mass, 1.0)  # pinned and padding: 1, never moved
        self.w = np.where(self.free, 1.0 / self.mass, 0.0)
        # the ghost point behind the root, along the first rest edge
        safe = np.where(length[0] > 0, length[0], 1.0)
        self.ghost = self.x[:, 0] - edges[:, 0] / safe * length[0]
        # bends i = 0 .. m-2: points i-1 (the ghost for i = 0), i, i+1
        prev_length = np.concatenate([length[:1], length[:-1]])
        self.rho = np.where(prev_length > 0,
                            length / np.where(prev_length > 0, prev_length, 1.0), 0.0)
        self._one_rho = 1.0 + self.rho
        self._prev = np.zeros((3, m - 1, n))
        # b_i, (3, m - 1, n): the rest bends by the very sums bend_residual makes, so that a chain
        # at rest has no force on it, to the bit (and stays where it is without gravity or wind)
        self.bend_rest = np.zeros((3, m - 1, n))
        self.bend_rest = self.bend_residual(self.x) * self.edge_alive
        rigidity = np.broadcast_to(np.asarray(rigidity, dtype=float), (n,))
        mean = 0.5 * (prev_length + length)
        self.k = np.where((mean > 0) & (self.edge_alive > 0),
                          rigidity[None, :] / np.where(mean > 0, mean, 1.0) ** 3, 0.0)  # (m - 1, n)
        self._h = self._diagonal = None
        self._force = np.zeros_like(self.x)

    # ------------------------------------------------------------ views and measures

    def points(self, dtype=np.float32):
        """Positions ``(n, m, 3)``.

        Parameters
        ----------
        dtype : numpy dtype, default: numpy.float32

        Returns
        -------
        (n, m, 3) ndarray
            A copy (padding points included).
        """
        return np.ascontiguousarray(self.x.transpose(2, 1, 0), dtype=dtype)

    def kinetic_energy(self) -> float:
        """``1/2 sum m v^2`` over the free points (mass 1 per unit length).

        Returns
        -------
        float
        """
        return 0.5 * float((self.mass * self.free * dot(self.v, self.v)).sum())

    def bend_residual(self, x):
        """``C_i`` for every bend, ``(3, m - 1, n)``.

        Parameters
        ----------
        x : (3, m, n) ndarray
            Planar positions.

        Returns
        -------
        (3, m - 1, n) ndarray
            A new array (zero at rest).
        """
        prev = self._prev
        np.subtract(x[:, 0], self.ghost, out=prev[:, 0])
        np.subtract(x[:, 1:-1], x[:, :-2], out=prev[:, 1:])
        prev *= self.rho
        c = x[:, 1:] - x[:, :-1]
        c -= prev
        c -= self.bend_rest
        return c

    def bend_force(self, x):
        """``f = -sum_i k_i C_i grad C_i`` on every point ``(3, m, n)`` (the root's is dropped).

        Parameters
        ----------
        x : (3, m, n) ndarray
            Planar positions.

        Returns
        -------
        (3, m, n) ndarray
            The chains' own work array, overwritten by the next call.
        """
        kc = self.bend_residual(x)
        kc *= self.k  # zero for the bends of padding
        f = self._force
        np.negative(kc, out=f[:, 1:])  # point i + 1
        f[:, 0] = 0.0
        f[:, :-1] += self._one_rho * kc  # point i
        f[:, :-2] -= self.rho[1:] * kc[:, 1:]  # point i - 1 (not the ghost)
        return f

    # ------------------------------------------------------------ the implicit bending matrix

    def _factor(self, h):
        """``L D L^T`` of ``M + h^2 K`` over the free points, pentadiagonal along each chain."""
        m, n = self.m, self.n
        k, rho = self.k * h * h, self.rho
        # stencil of bend i on points (i-1, i, i+1): (rho, -(1 + rho), 1)
        g = (rho, -(1.0 + rho), np.ones_like(rho))
        a0 = self.mass.copy()
        a1 = np.zeros((m, n))  # A[j, j+1] at j
        a2 = np.zeros((m, n))  # A[j, j+2] at j
        a0[0:m - 2] += k[1:] * g[0][1:] ** 2  # point i - 1 of bends i = 1 .. m-2
        a0[0:m - 1] += k * g[1] ** 2  # point i
        a0[1:m] += k * g[2] ** 2  # point i + 1
        a1[0:m - 2] += k[1:] * g[0][1:] * g[1][1:]  # (i-1, i)
        a1[0:m - 1] += k * g[1] * g[2]  # (i, i+1)
        a2[0:m - 2] += k[1:] * g[0][1:] * g[2][1:]  # (i-1, i+1)
        fixed = ~self.free  # pinned roots and padding: identity rows, no coupling
        a0[fixed] = 1.0
        a1[fixed] = 0.0
        a1[:-1][fixed[1:]] = 0.0
        a2[fixed] = 0.0
        a2[:-2][fixed[2:]] = 0.0
        d = np.zeros((m, n))
        l1 = np.zeros((m, n))  # L[j, j-1] at j
        l2 = np.zeros((m, n))  # L[j, j-2] at j
        for j in range(m):  # along the chain, all strands at once
            if j >= 2:
                l2[j] = a2[j - 2] / d[j - 2]
            if j >= 1:
                l1[j] = (a1[j - 1] - (l2[j] * l1[j - 1] * d[j - 2] if j >= 2 else 0.0)) / d[j - 1]
            d[j] = a0[j] - l1[j] ** 2 * (d[j - 1] if j >= 1 else 0.0) \
                - l2[j] ** 2 * (d[j - 2] if j >= 2 else 0.0)
        self._h, self._l1, self._l2, self._d = h, l1, l2, d

    def _solve(self, r):
        """``(M + h^2 K)^-1 r`` for planar ``r`` ``(3, m, n)``, in place."""
        l1, l2, d, m = self._l1, self._l2, self._d, self.m
        tmp = np.empty(r.shape[::2])
        for j in range(1, m):  # L y = r
            np.multiply(l1[j], r[:, j - 1], out=tmp)
            r[:, j] -= tmp
            if j >= 2:
                np.multiply(l2[j], r[:, j - 2], out=tmp)
                r[:, j] -= tmp
        r /= d
        for j in range(m - 2, -1, -1):  # L^T u = y / D
            np.multiply(l1[j + 1], r[:, j + 1], out=tmp)
            r[:, j] -= tmp
            if j + 2 < m:
                np.multiply(l2[j + 2], r[:, j + 2], out=tmp)
                r[:, j] -= tmp
        return r

    # ------------------------------------------------------------ one substep

    def step(self, h, acceleration, *, damping=0.0, collider=None, thickness=0.0):
        """Advance by ``h`` seconds under ``acceleration`` (planar, broadcast to ``(3, m, n)``).

        Parameters
        ----------
        h : float
            Seconds (the bending matrix is factored again when it changes).
        acceleration : ndarray
            Length units / s^2, broadcast to ``(3, m, n)`` (e.g. ``(3, 1, 1)`` gravity).
        damping : float, default: 0.0
            Velocity damping, 1 / s.
        collider : Collider, optional
            The base to push points out of.
        thickness : float or ndarray, default: 0.0
            How far points stay from the collider.
        """
        if self._h != h:
            self._factor(h)
        x, free = self.x, self.free
        v = self.v + h * acceleration
        r = self.mass * v
        r += h * self.bend_force(x)
        r *= free
        v = self._solve(r)
        v *= free
        new = x + h * v
        self.inextensible(new, 1, last_look=False)
        if collider is not None and collider.push(new, thickness, free):
            # only when a point touched: a step on the lengths, the base again, and the
            # lengths last (a point ends within a small fraction of the thickness of where
            # the base put it)
            self.inextensible(new, 1, last_look=False)
            collider.push(new, thickness, free)
        self.inextensible(new, PROJECTIONS)  # to the tolerance
        v = new - x
        v *= np.exp(-damping * h) / h
        self.v = v
        self.x[...] = new

    def inextensible(self, x, iterations=PROJECTIONS, *, last_look=True):
        """Edges back at their rest lengths, in place: Newton steps of the fast projection.

        A strand's steps stop when its edges are within :data:`TOLERANCE` of its
        shortest; one already there is not touched, and once most strands are there
        the steps take only the others (the same sums, strand by strand, on fewer).

        Parameters
        ----------
        x : (3, m, n) ndarray
            Planar positions, moved in place (the pinned roots and padding stay).
        iterations : int, default: PROJECTIONS
            Newton steps at most.
        last_look : bool, default: True
            Measure the lengths after the last step (for what is returned).

        Returns
        -------
        (n,) bool ndarray
            The strands off their lengths when the steps ended (none, nearly always; without
            ``last_look``, as they were before the last step).
        """
        if self._diagonal is None:
            alive, w = self.edge_alive, self.w
            diagonal = w[:-1] + w[1:]
            self._diagonal = np.where(alive > 0, np.maximum(diagonal, 1e-300), 1.0)
            self._coupling = -w[1:-1] * alive[:-1] * alive[1:]
            # each strand's own: its steps never depend on the strands beside it
            self._tolerance = TOLERANCE * self.rest_length.min(
                axis=0, initial=np.inf, where=self.rest_length > 0)
        rows = None  # the strands stepped: all of them, then those not there yet
        for step in range(iterations + last_look):  # Newton steps (and a last look)
            apply = step < iterations
            part = x if rows is None else x[:, :, rows]
            moving = self._newton(part, rows, apply=apply)
            if rows is not None and apply:
                x[:, :, rows] = part
            off = np.flatnonzero(moving) if rows is None else rows[moving]
            if not len(off):  # all there: no more steps
                break
            if rows is not None or 2 * len(off) < self.n:
                rows = off
        out = np.zeros(self.n, bool)
        out[off] = True
        return out

    def _newton(self, x, rows, *, apply):
        """One Newton step on the strands ``rows`` (all for None) whose planar points are ``x``.

        ``x`` is moved in place; returns which of them were not at their lengths before it.
        """
        def of(a):
            return a if rows is None else a[..., rows]

        w, diagonal, coupling = of(self.w), of(self._diagonal), of(self._coupling)
        rest_length, k = of(self.rest_length), self.m - 1
        d = x[:, 1:] - x[:, :-1]  # (3, m - 1, n)
        length = np.sqrt(dot(d, d))
        c = length - rest_length
        c *= of(self.edge_alive)
        moving = np.abs(c).max(axis=0, initial=0.0) > of(self._tolerance)
        if not apply or not moving.any():
            return moving
        unit = d
        unit /= np.maximum(length, 1e-300)
        c *= moving  # a strand already there is left as it is, to the bit
        off = dot(unit[:, :-1], unit[:, 1:])  # A[j, j+1] = -w_{j+1} n_j . n_{j+1}
        off *= coupling
        lam = c
        np.negative(lam, out=lam)
        cp = np.empty_like(c)
        tmp, denominator = np.empty(c.shape[1]), np.empty(c.shape[1])
        lam[0] /= diagonal[0]
        if k > 1:
            np.divide(off[0], diagonal[0], out=cp[0])
        for j in range(1, k):  # forward sweep along the chain (Thomas), all strands at once
            np.multiply(off[j - 1], cp[j - 1], out=tmp)
            np.subtract(diagonal[j], tmp, out=denominator)
            if j < k - 1:
                np.divide(off[j], denominator, out=cp[j])
            np.multiply(off[j - 1], lam[j - 1], out=tmp)
            lam[j] -= tmp
            lam[j] /= denominator
        for j in range(k - 2, -1, -1):  # back substitution
            np.multiply(cp[j], lam[j + 1], out=tmp)
            lam[j] -= tmp
        unit *= lam
        x[:, 1:] += w[1:] * unit
        x[:, :-1] -= w[:-1] * unit
        return moving
