"""Surfaces of revolution: a NURBS profile turned once around an axis by the rational circle.

The net of a surface of revolution (The NURBS Book, Algorithm A8.1) is the
profile's control points ``(x_i, z_i)`` scaled onto the 9-point circle's
square ``(X_j, Y_j)``, with weights ``w_i c_j``. Its homogeneous surface is
therefore a product of two homogeneous curves, one in each parameter:

    A(u, v) = (P_x Q_x, P_x Q_y, P_z Q_w, P_w Q_w)

with ``P(u) = sum_i N_i(u) w_i (x_i, z_i, 1)`` the profile and
``Q(v) = sum_j N_j(v) c_j (X_j, Y_j, 1)`` the circle. A rigid motion
``world = axes @ local + origin`` maps it to ``(axes @ A_xyz + origin A_w, A_w)``.
Every component is bilinear in ``P`` and ``Q``, so ``A_u`` takes ``P'`` for
``P``, ``A_v`` takes ``Q'`` and ``A_uv`` both.

At scattered points (the roots drawn on a sphere or a torus) this is two
sums of ``degree + 1`` terms instead of ``(degree + 1)^2`` terms of the
whole net, each in a fixed order (no BLAS). The surface is the same NURBS
surface: :class:`RevolvedSurface` is a :class:`~hairvtk.nurbs.NurbsSurface`
whose net and weights are the tensor product's, and its grid evaluation
(tessellation, normals) is the general one; only the scattered sums are
taken in another order (they agree with the net's to rounding).
"""

from __future__ import annotations

import numpy as np

from .basis import local_basis
from .curve import CIRCLE_KNOTS, CIRCLE_UNIT_POINTS, CIRCLE_WEIGHTS
from .surface import NurbsSurface


class RevolvedSurface(NurbsSurface):
    """A degree-2 profile in the ``(x, z)`` half plane turned once around the ``z`` axis.

    ``u`` runs along the profile and ``v`` once around the axis,
    counter-clockwise seen from ``+z``.

    Parameters
    ----------
    profile_xz : (n, 2) array_like
        The profile's control points ``(x, z)``, ``x >= 0``.
    profile_weights : (n,) array_like
    profile_knots : (n + 3,) array_like
        The profile's knots (degree 2).
    axes : (3, 3) array_like, optional
        A rotation: the columns are the surface's own x, y and z axes in the
        world (default: the identity).
    origin : (3,) array_like, optional
        Where the axis's origin sits in the world (default: 0).

    Examples
    --------
    >>> import numpy as np
    >>> half = [[0, 1], [1, 1], [1, 0], [1, -1], [0, -1]]
    >>> w = [1, np.sqrt(0.5), 1, np.sqrt(0.5), 1]
    >>> ball = RevolvedSurface(half, w, [0, 0, 0, 0.5, 0.5, 1, 1, 1])
    >>> ball.points_at([0.5, 0.0], [0.25, 0.0]).round(12) + 0.0
    array([[0., 1., 0.],
           [0., 0., 1.]])
    """

    def __init__(self, profile_xz, profile_weights, profile_knots, *, axes=None, origin=None):
        profile_xz = np.asarray(profile_xz, dtype=float)
        profile_weights = np.asarray(profile_weights, dtype=float)
        axes = np.eye(3) if axes is None else np.asarray(axes, dtype=float)
        origin = np.zeros(3) if origin is None else np.asarray(origin, dtype=float)
        x, z = profile_xz[:, 0], profile_xz[:, 1]
        net = np.empty((x.size, 9, 3))
        net[..., 0] = x[:, None] * CIRCLE_UNIT_POINTS[None, :, 0]
        net[..., 1] = x[:, None] * CIRCLE_UNIT_POINTS[None, :, 1]
        net[..., 2] = z[:, None]
        super().__init__(net @ axes.T + origin, np.outer(profile_weights, CIRCLE_WEIGHTS),
                         profile_knots, CIRCLE_KNOTS, 2, 2)
        self.profile_xz, self.profile_weights = profile_xz, profile_weights
        self.axes, self.origin = axes, origin
        w, c = profile_weights, CIRCLE_WEIGHTS
        self._profile = np.column_stack([w * x, w * z, w])  # homogeneous (x, z, 1)
        self._circle = np.column_stack([c * CIRCLE_UNIT_POINTS[:, 0], c * CIRCLE_UNIT_POINTS[:, 1],
                                        c])

    def moved(self, axes, origin) -> "RevolvedSurface":
        """:meth:`NurbsSurface.moved`, kept a surface of revolution (the profile, new axes).

        Parameters
        ----------
        axes : (3, 3) array_like
            A rotation (columns: the surface's own axes in the world).
        origin : (3,) array_like
            Where the surface's origin goes.

        Returns
        -------
        RevolvedSurface
            The moved surface.
        """
        axes, origin = np.asarray(axes, dtype=float), np.asarray(origin, dtype=float)
        return RevolvedSurface(self.profile_xz, self.profile_weights, self.knots_u,
                               axes=axes @ self.axes, origin=self.origin @ axes.T + origin)

    def _factors(self, u, v, *, derivative: bool):
        """The profile's and the circle's homogeneous sums ``(3, n)`` at ``u`` and ``v``.

        And their derivatives when ``derivative``.
        """
        cu, bu, dbu = local_basis(self.knots_u, self.degree_u, u, derivative=derivative)
        cv, bv, dbv = local_basis(self.knots_v, self.degree_v, v, derivative=derivative)
        p, q = (_sum(cu, bu, self._profile),), (_sum(cv, bv, self._circle),)
        if derivative:
            p, q = p + (_sum(cu, dbu, self._profile),), q + (_sum(cv, dbv, self._circle),)
        return p, q

    def _homogeneous_point(self, p, q):
        """``A`` ``(n, 4)`` from the profile's ``p`` and the circle's ``q``.

        Either may be a derivative.
        """
        a = np.empty((4, p.shape[1]))
        local = (p[0] * q[0], p[0] * q[1], p[1] * q[2])
        np.multiply(p[2], q[2], out=a[3])
        for k in range(3):  # axes @ local + origin * w, each sum in a fixed order (no BLAS)
            np.multiply(local[0], self.axes[k, 0], out=a[k])
            a[k] += local[1] * self.axes[k, 1]
            a[k] += local[2] * self.axes[k, 2]
            a[k] += a[3] * self.origin[k]
        return a.T

    def _point_sums(self, u, v):
        (p,), (q,) = self._factors(u, v, derivative=False)
        return self._homogeneous_point(p, q)

    def _local_sums(self, u, v):
        (p, dp), (q, dq) = self._factors(u, v, derivative=True)
        return tuple(self._homogeneous_point(a, b) for a, b in ((p, q), (dp, q), (p, dq), (dp, dq)))


def _sum(columns, values, table):
    """``sum_t values[:, t] table[columns[:, t]]`` as planar ``(3, n)``, in increasing ``t``."""
    columns, values = columns.T, np.ascontiguousarray(values.T)
    out = np.empty((table.shape[1], values.shape[1]))
    for k in range(table.shape[1]):
        component = table[:, k]
        np.multiply(component[columns[0]], values[0], out=out[k])
        for t in range(1, len(values)):
            out[k] += component[columns[t]] * values[t]
    return out
