"""Collisions with the base: exact signed distances, or a grid's for a mesh.

The plane, sphere and torus have exact signed distances; a mesh base has them on a grid.

Every collider gives the signed distance of points to the base (negative
inside) and its gradient, and pushes points closer than the collision
thickness back out along the gradient. A mesh base's signed distances are
sampled once on a regular grid at the mesh edge
(:func:`hairvtk.mesh.sdf.signed_distance_grid`, VTK) and come here as an
array, read by trilinear interpolation (numpy, no VTK).
"""

from __future__ import annotations

import numpy as np

from .solver import dot


def _length(vector) -> float:
    """``|vector|`` of a 3-vector, element-wise.

    ``np.linalg.norm`` of a vector calls BLAS's dot.
    """
    x, y, z = (float(v) for v in vector)
    return (x * x + y * y + z * z) ** 0.5


class Collider:
    """A base to collide with: :meth:`distance` and :meth:`push` on planar points ``(3, ...)``."""

    def distance(self, x):
        """Signed distances ``(...)`` and unit gradients ``(3, ...)``.

        Parameters
        ----------
        x : (3, ...) ndarray
            Planar points (one array per coordinate).

        Returns
        -------
        distance : (...) ndarray
            Negative inside.
        gradient : (3, ...) ndarray
            Unit gradients of the distance.
        """
        raise NotImplementedError

    def push(self, x, thickness, free):
        """Move points of ``x`` closer than ``thickness`` out to it; whether any moved.

        ``x`` is planar and moved in place; only the ``free`` points move.

        Parameters
        ----------
        x : (3, m, n) ndarray
            Planar points, moved in place along the distance's gradient.
        thickness : float or ndarray
            How far points stay from the base (broadcast against the distances).
        free : ndarray
            1 (or True) for points that may move, 0 for pinned ones (broadcast alike).

        Returns
        -------
        bool
            Whether any point moved.
        """
        d, g = self.distance(x)
        depth = thickness - d
        np.maximum(depth, 0.0, out=depth)
        depth *= free
        if not depth.any():
            return False
        g *= depth
        x += g
        return True


class PlaneCollider(Collider):
    """The half space above a plane through ``origin`` with unit ``normal``.

    Parameters
    ----------
    origin : (3,) array_like
        A point of the plane.
    normal : (3,) array_like
        The side points are kept on; normalized here (not zero).
    """

    def __init__(self, origin, normal):
        self.origin = np.asarray(origin, float).reshape(3, 1, 1)
        normal = np.asarray(normal, float)
        self.normal = (normal / _length(normal)).reshape(3, 1, 1)

    def distance(self, x):
        """Signed distances ``(...)`` and unit gradients ``(3, ...)`` to the plane.

        Parameters
        ----------
        x : (3, ...) ndarray
            Planar points (one array per coordinate).

        Returns
        -------
        distance : (...) ndarray
            Negative inside (below the plane).
        gradient : (3, ...) ndarray
            Unit gradients of the distance (a new array).
        """
        d = dot(x - self.origin, self.normal)
        return d, np.broadcast_to(self.normal, x.shape).copy()


class SphereCollider(Collider):
    """Outside a sphere of ``radius`` about ``center``.

    Parameters
    ----------
    center : (3,) array_like
        The sphere's centre.
    radius : float
        Its radius.
    """

    def __init__(self, center, radius):
        self.center = np.asarray(center, float).reshape(3, 1, 1)
        self.radius = float(radius)

    def distance(self, x):
        """Signed distances ``(...)`` and unit gradients ``(3, ...)`` to the sphere.

        Parameters
        ----------
        x : (3, ...) ndarray
            Planar points (one array per coordinate).

        Returns
        -------
        distance : (...) ndarray
            Negative inside.
        gradient : (3, ...) ndarray
            Unit gradients of the distance (a new array).
        """
        q = x - self.center
        r = np.sqrt(dot(q, q))
        q /= np.maximum(r, 1e-300)
        return r - self.radius, q


class TorusCollider(Collider):
    """Outside a torus of radii ``major`` and ``minor`` about ``center``, around unit ``axis``.

    Parameters
    ----------
    center : (3,) array_like
        The torus's centre.
    axis : (3,) array_like
        Its axis of revolution; normalized here (not zero).
    major : float
        Distance from the axis to the centre of the tube.
    minor : float
        Radius of the tube.
    """

    def __init__(self, center, axis, major, minor):
        self.center = np.asarray(center, float).reshape(3, 1, 1)
        axis = np.asarray(axis, float)
        self.axis = (axis / _length(axis)).reshape(3, 1, 1)
        self.major, self.minor = float(major), float(minor)

    def distance(self, x):
        """Signed distances ``(...)`` and unit gradients ``(3, ...)`` to the torus.

        Parameters
        ----------
        x : (3, ...) ndarray
            Planar points (one array per coordinate).

        Returns
        -------
        distance : (...) ndarray
            Negative inside.
        gradient : (3, ...) ndarray
            Unit gradients of the distance (a new array).
        """
        q = x - self.center
        z = dot(q, self.axis)
        radial = q - z * self.axis
        rho = np.sqrt(dot(radial, radial))
        radial /= np.maximum(rho, 1e-300)
        s = q - self.major * radial  # from the tube's centre circle
        ds = np.sqrt(dot(s, s))
        s /= np.maximum(ds, 1e-300)
        return ds - self.minor, s


class GridCollider(Collider):
    """Outside a mesh, by its signed distances on a regular grid.

    Trilinear; far outside the grid, no collision.

    Parameters
    ----------
    origin : (3,) array_like
        The grid's first corner.
    spacing : (3,) array_like
        Grid steps.
    values : (nx, ny, nz) ndarray
        Signed distances at the grid points (negative inside).
    """

    def __init__(self, origin, spacing, values):
        self.origin = np.asarray(origin, float)
        self.spacing = np.asarray(spacing, float)
        self.values = np.ascontiguousarray(values, dtype=float)
        if self.values.ndim != 3 or min(self.values.shape) < 2:
            raise ValueError(f"values must be a 3-d grid of at least 2 points a side, "
                             f"got shape {self.values.shape}")

    def distance(self, x):
        """Signed distances ``(...)`` and unit gradients ``(3, ...)``, trilinear in the grid.

        Parameters
        ----------
        x : (3, ...) ndarray
            Planar points (one array per coordinate).

        Returns
        -------
        distance : (...) ndarray
            Negative inside; ``inf`` outside the grid.
        gradient : (3, ...) ndarray
            Unit gradients of the distance (a new array).
        """
        shape = np.array(self.values.shape)
        cells, fractions, outside = [], [], np.zeros(x.shape[1:], bool)
        for axis in range(3):  # over the coordinates
            u = (x[axis] - self.origin[axis]) / self.spacing[axis]
            outside |= (u < 0) | (u > shape[axis] - 1)
            i = np.clip(np.floor(u), 0, shape[axis] - 2).astype(np.intp)
            cells.append(i)
            fractions.append(np.clip(u - i, 0.0, 1.0))
        v = self.values
        fx, fy, fz = fractions
        ix, iy, iz = cells
        c = {(a, b, e): v[ix + a, iy + b, iz + e] for a in (0, 1) for b in (0, 1) for e in (0, 1)}
        # trilinear value and its exact gradient
        c00 = c[0, 0, 0] + fx * (c[1, 0, 0] - c[0, 0, 0])
        c10 = c[0, 1, 0] + fx * (c[1, 1, 0] - c[0, 1, 0])
        c01 = c[0, 0, 1] + fx * (c[1, 0, 1] - c[0, 0, 1])
        c11 = c[0, 1, 1] + fx * (c[1, 1, 1] - c[0, 1, 1])
        c0 = c00 + fy * (c10 - c00)
        c1 = c01 + fy * (c11 - c01)
        d = c0 + fz * (c1 - c0)
        dx0 = ((c[1, 0, 0] - c[0, 0, 0])
               + fy * ((c[1, 1, 0] - c[0, 1, 0]) - (c[1, 0, 0] - c[0, 0, 0])))
        dx1 = ((c[1, 0, 1] - c[0, 0, 1])
               + fy * ((c[1, 1, 1] - c[0, 1, 1]) - (c[1, 0, 1] - c[0, 0, 1])))
        gx = (dx0 + fz * (dx1 - dx0)) / self.spacing[0]
        gy = ((c10 - c00) + fz * ((c11 - c01) - (c10 - c00))) / self.spacing[1]
        gz = (c1 - c0) / self.spacing[2]
        g = np.stack([gx, gy, gz])
        norm = np.sqrt(dot(g, g))
        g /= np.maximum(norm, 1e-300)
        d = np.where(outside, np.inf, d)
        return d, g


def collider_for(shape, *, sdf=None):
    """The collider of a base :class:`~hairvtk.groom.shapes.Shape` (``None``: no base).

    A mesh base needs its signed-distance grid ``sdf = (origin, spacing, values)``.

    Parameters
    ----------
    shape : hairvtk.groom.shapes.Shape or None
        The base.
    sdf : (origin, spacing, values), optional
        A mesh base's signed-distance grid (as :class:`GridCollider` takes it).

    Returns
    -------
    Collider or None
        :class:`PlaneCollider`, :class:`SphereCollider`, :class:`TorusCollider` (its
        minor radius the median over the base's points) or :class:`GridCollider`.

    Raises
    ------
    ValueError
        For a mesh base without ``sdf``.
    """
    if shape is None:
        return None
    origin, axes = np.asarray(shape.origin, float), np.asarray(shape.axes, float)
    if shape.kind == "plane":
        return PlaneCollider(origin, axes[:, 1])
    if shape.kind == "sphere":
        return SphereCollider(origin, shape.size)
    if shape.kind == "torus":
        axis = axes[:, 2]
        q = np.asarray(shape.points, float) - origin
        z = (q * axis).sum(axis=1)
        rho = np.sqrt(np.maximum((q * q).sum(axis=1) - z**2, 0.0))
        minor = float(np.median(np.hypot(rho - shape.size, z)))
        return TorusCollider(origin, axis, shape.size, minor)
    if sdf is None:
        raise ValueError(f"a {shape.kind} base needs its signed-distance grid (sdf=) to collide "
                         "with")
    return GridCollider(*sdf)
