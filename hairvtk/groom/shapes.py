"""The bases hair grows on, as pure numpy data: exact NURBS sphere and torus, a plane.

A :class:`Shape` holds what :func:`hairvtk.grow` needs from a base: its
tessellated vertices with unit outward normals and texture coordinates, its
area, and a way to draw root points with exact normals. The VTK side (turning
a shape into ``pyvista.PolyData``, reading mesh files) is in
:mod:`hairvtk.mesh.bases`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np

from .._checks import check_float, check_int
from ..nurbs import NurbsSurface
from ..nurbs.curve import CIRCLE_KNOTS, CIRCLE_UNIT_POINTS, CIRCLE_WEIGHTS
from ..nurbs.revolution import RevolvedSurface

#: Knots and weights of the rational half circle (two 90-degree arcs).
HALF_KNOTS = np.array([0, 0, 0, 0.5, 0.5, 1, 1, 1], dtype=float)
HALF_WEIGHTS = np.array([1, np.sqrt(0.5), 1, np.sqrt(0.5), 1])


def sphere_surface(radius: float = 1.0) -> RevolvedSurface:
    """Exact NURBS sphere of degree 2 x 2 (5 x 9 control points), centred at the origin.

    u runs from the north pole (u = 0) to the south pole (u = 1) along a
    rational half circle, v once around the z axis, so ``S_u x S_v`` points
    outward.

    Parameters
    ----------
    radius : float, default: 1.0
        Radius, > 0.

    Returns
    -------
    hairvtk.nurbs.revolution.RevolvedSurface
        The sphere, its domain ``[0, 1] x [0, 1]``.

    Raises
    ------
    ValueError
        If ``radius`` is not > 0.

    Examples
    --------
    >>> import numpy as np
    >>> s = sphere_surface(2.0)
    >>> pts = s.evaluate(np.linspace(0, 1, 7), np.linspace(0, 1, 9))
    >>> bool(np.allclose(np.linalg.norm(pts, axis=-1), 2.0, atol=1e-12))
    True
    """
    radius = check_float(radius, "radius", minimum=0.0, strict_minimum=True)
    profile = radius * np.array([[0, 1], [1, 1], [1, 0], [1, -1], [0, -1]], dtype=float)
    return RevolvedSurface(profile, HALF_WEIGHTS, HALF_KNOTS)


def torus_surface(major_radius: float = 1.0, minor_radius: float = 0.4) -> RevolvedSurface:
    """Exact NURBS torus of degree 2 x 2 (9 x 9 control points) around the z axis.

    u runs once around the tube, clockwise in the ``(x, z)`` profile plane
    starting at the outer equator, v once around the z axis, so that
    ``S_u x S_v`` points outward.

    Parameters
    ----------
    major_radius : float, default: 1.0
        Distance from the z axis to the centre of the tube, > 0.
    minor_radius : float, default: 0.4
        Radius of the tube, > 0 and < ``major_radius``.

    Returns
    -------
    hairvtk.nurbs.revolution.RevolvedSurface
        The torus, its domain ``[0, 1] x [0, 1]``.

    Raises
    ------
    ValueError
        If a radius is not > 0, or ``minor_radius >= major_radius``.

    Examples
    --------
    >>> import numpy as np
    >>> t = torus_surface(3.0, 1.0)
    >>> p = t.evaluate(np.linspace(0, 1, 5), np.linspace(0, 1, 5))
    >>> rho = np.hypot(p[..., 0], p[..., 1])
    >>> bool(np.allclose(np.hypot(rho - 3.0, p[..., 2]), 1.0, atol=1e-12))
    True
    """
    major_radius = check_float(major_radius, "major_radius", minimum=0.0, strict_minimum=True)
    minor_radius = check_float(minor_radius, "minor_radius", minimum=0.0, strict_minimum=True)
    if minor_radius >= major_radius:
        raise ValueError(
            f"minor_radius must be < major_radius = {major_radius}, got {minor_radius}"
        )
    # Clockwise in (x, z): flip the circle's second coordinate.
    square = CIRCLE_UNIT_POINTS * [1.0, -1.0]
    profile = np.column_stack([major_radius + minor_radius * square[:, 0],
                               minor_radius * square[:, 1]])
    return RevolvedSurface(profile, CIRCLE_WEIGHTS, CIRCLE_KNOTS)


# numpydoc's lint reads no dataclass __init__: the fields are the Parameters (PR02).
@dataclass(frozen=True, eq=False)
class Shape:  # numpydoc ignore=PR02
    """A base as arrays: tessellation, exact area and root sampling.

    Made by :func:`base_shape` (or :func:`sphere_shape`, :func:`torus_shape`,
    :func:`plane_shape`) and, for a mesh file, :func:`hairvtk.mesh.bases.mesh_shape`;
    every field is kept as the attribute of its name.

    Parameters
    ----------
    kind : str
        ``"plane"``, ``"sphere"``, ``"torus"`` or ``"mesh"``.
    points : (n_points, 3) ndarray
        Tessellated vertices.
    normals : (n_points, 3) ndarray
        Unit outward vertex normals.
    uv : (n_points, 2) ndarray
        Texture coordinates in ``[0, 1]``.
    faces : (n_faces, k) ndarray
        Quads (NURBS and plane) or triangles (meshes), indices into ``points``.
    area : float
        Surface area (exact for plane, sphere and torus).
    surface : NurbsSurface or None, default: None
        The exact surface of a NURBS base.
    size : float, default: 1.0
        A length scale: plane side, sphere radius, torus major radius, mesh diagonal.
    grid_shape : (int, int), default: (0, 0)
        Rows and columns of a grid tessellation.
    origin : (3,) ndarray, default: zeros
        Where the base's own frame sits (0 for the factories' bases).
    axes : (3, 3) ndarray, default: identity
        The base's own axes as columns (the identity for the factories'
        bases): ``world = origin + axes @ local``. :func:`place` moves a
        base; the plane's samplers work in its own frame (the square in its
        ``y = 0`` plane), the NURBS bases' on their moved surface.
    """

    kind: str
    points: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    faces: np.ndarray
    area: float
    surface: NurbsSurface | None = None
    size: float = 1.0
    grid_shape: tuple = field(default=(0, 0))
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))
    axes: np.ndarray = field(default_factory=lambda: np.eye(3))


def place(shape: Shape, axes, origin) -> Shape:
    """``shape`` turned by the rotation ``axes`` (columns: its new x, y, z) and moved to ``origin``.

    Exact for the NURBS bases (a rigid motion of the control net, NURBS
    being affinely invariant); normals turn with the base, texture
    coordinates, area and size stay.

    Parameters
    ----------
    shape : Shape
        The base to move.
    axes : (3, 3) array_like
        A rotation: orthonormal columns, determinant +1.
    origin : (3,) array_like
        Where the base's own origin goes.

    Returns
    -------
    Shape
        A new shape; ``shape`` is unchanged.

    Raises
    ------
    ValueError
        If ``axes`` is not a rotation.

    Examples
    --------
    >>> import numpy as np
    >>> ball = place(sphere_shape(2.0), np.eye(3), [10.0, 0, 0])
    >>> bool(np.allclose(np.linalg.norm(ball.points - [10, 0, 0], axis=1), 2.0))
    True
    """
    axes = np.asarray(axes, dtype=float)
    origin = np.asarray(origin, dtype=float)
    if axes.shape != (3, 3) or not np.allclose(axes.T @ axes, np.eye(3), atol=1e-9) \
            or np.linalg.det(axes) < 0:
        raise ValueError(f"axes must be a rotation (3 x 3, orthonormal, det +1), "
                         f"got {axes.tolist()}")
    surface = shape.surface if shape.surface is None else shape.surface.moved(axes, origin)
    return replace(shape, points=shape.points @ axes.T + origin, normals=shape.normals @ axes.T,
                   surface=surface, origin=shape.origin @ axes.T + origin, axes=axes @ shape.axes)


def grid_faces(n_rows: int, n_cols: int) -> np.ndarray:
    """Quads of an ``n_rows x n_cols`` point grid (row-major), counter-clockwise in (row, col).

    Parameters
    ----------
    n_rows, n_cols : int
        Rows and columns of the grid, each at least 2.

    Returns
    -------
    ((n_rows - 1) * (n_cols - 1), 4) int ndarray
        Point indices ``(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)`` of
        each quad, as ``i * n_cols + j``.

    Examples
    --------
    >>> grid_faces(2, 3).tolist()
    [[0, 3, 4, 1], [1, 4, 5, 2]]
    """
    i, j = np.meshgrid(np.arange(n_rows - 1), np.arange(n_cols - 1), indexing="ij")
    first = (i * n_cols + j).ravel()
    return np.column_stack([first, first + n_cols, first + n_cols + 1, first + 1])


def nurbs_shape(kind: str, surface: NurbsSurface, area: float, size: float, resolution) -> Shape:
    """Tessellate a NURBS base ``resolution = (n_u, n_v)`` points, ends included.

    Parameters
    ----------
    kind : str
        The shape's ``kind`` (``"sphere"``, ``"torus"``).
    surface : NurbsSurface
        The exact surface, sampled evenly over its domain.
    area : float
        Its exact area.
    size : float
        Its length scale (:attr:`Shape.size`).
    resolution : (int, int)
        Points along ``u`` and ``v``, each at least 3.

    Returns
    -------
    Shape
        Vertices, unit normals and texture coordinates ``(v', 1 - u')`` of the
        grid (``u'``, ``v'``: the surface's parameters scaled to ``[0, 1]``),
        with quads (:func:`grid_faces`).

    Raises
    ------
    ValueError
        If a resolution is below 3 (named ``base_resolution``).
    """
    n_u = check_int(resolution[0], "base_resolution", minimum=3)
    n_v = check_int(resolution[1], "base_resolution", minimum=3)
    u = np.linspace(*surface.domain_u, n_u)
    v = np.linspace(*surface.domain_v, n_v)
    points = surface.evaluate(u, v).reshape(-1, 3)
    normals = surface.normals(u, v).reshape(-1, 3)
    uu, vv = np.meshgrid((u - u[0]) / (u[-1] - u[0]), (v - v[0]) / (v[-1] - v[0]), indexing="ij")
    uv = np.column_stack([vv.ravel(), 1.0 - uu.ravel()])
    return Shape(kind, points, normals, uv, grid_faces(n_u, n_v), area, surface, size, (n_u, n_v))


def sphere_shape(radius: float = 100.0, *, resolution=(20, 20)) -> Shape:
    """The NURBS sphere as a :class:`Shape`, area ``4 pi r^2``.

    Parameters
    ----------
    radius : float, default: 100.0
        Radius, > 0.
    resolution : (int, int), default: (20, 20)
        Tessellation points from pole to pole and around, each at least 3.

    Returns
    -------
    Shape
        ``kind="sphere"``, its ``surface`` :func:`sphere_surface`.

    Examples
    --------
    >>> ball = sphere_shape(2.0, resolution=(5, 9))
    >>> ball.points.shape, round(ball.area, 6)
    ((45, 3), 50.265482)
    """
    radius = check_float(radius, "radius", minimum=0.0, strict_minimum=True)
    return nurbs_shape("sphere", sphere_surface(radius), 4 * np.pi * radius**2, radius, resolution)


def torus_shape(major_radius: float = 100.0, minor_radius: float | None = None, *,
                resolution=(20, 20)) -> Shape:
    """The NURBS torus as a :class:`Shape`, area ``4 pi^2 R r``.

    Parameters
    ----------
    major_radius : float, default: 100.0
        Distance ``R`` from the z axis to the centre of the tube, > 0.
    minor_radius : float, optional
        Radius ``r`` of the tube, < ``major_radius`` (default ``0.4 R``).
    resolution : (int, int), default: (20, 20)
        Tessellation points around the tube and around the z axis, each at least 3.

    Returns
    -------
    Shape
        ``kind="torus"``, its ``surface`` :func:`torus_surface`.
    """
    major_radius = check_float(major_radius, "major_radius", minimum=0.0, strict_minimum=True)
    if minor_radius is None:
        minor_radius = 0.4 * major_radius
    surface = torus_surface(major_radius, minor_radius)
    return nurbs_shape("torus", surface, 4 * np.pi**2 * major_radius * minor_radius,
                       major_radius, resolution)


def plane_shape(size: float = 400.0, *, resolution=(11, 11)) -> Shape:
    """A square in the ``y = 0`` plane, side ``size``, centred at the origin, normal ``+y``.

    Polygonal, as in the paper; hair on it grows along ``+y``.

    Parameters
    ----------
    size : float, default: 400.0
        Side of the square, > 0.
    resolution : (int, int), default: (11, 11)
        Vertices along x and along z, each at least 2.

    Returns
    -------
    Shape
        ``kind="plane"``, area ``size ** 2``, no ``surface``; ``uv`` is
        ``(x / size + 0.5, z / size + 0.5)``.

    Examples
    --------
    >>> square = plane_shape(2.0, resolution=(2, 2))
    >>> square.points.tolist(), square.area
    ([[-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0]], 4.0)
    """
    size = check_float(size, "size", minimum=0.0, strict_minimum=True)
    n_x = check_int(resolution[0], "base_resolution", minimum=2)
    n_z = check_int(resolution[1], "base_resolution", minimum=2)
    s, t = np.meshgrid(np.linspace(0, 1, n_z), np.linspace(0, 1, n_x), indexing="ij")
    # Rows run along z and columns along x, so the grid's quads face +y.
    points = np.column_stack([(t.ravel() - 0.5) * size, np.zeros(t.size), (s.ravel() - 0.5) * size])
    normals = np.tile([0.0, 1.0, 0.0], (t.size, 1))
    uv = np.column_stack([t.ravel(), s.ravel()])
    return Shape("plane", points, normals, uv, grid_faces(n_z, n_x), size**2, None, size,
                 (n_z, n_x))


#: The bases made here by name (every other base is a mesh, made at the VTK edge).
NAMED_BASES = ("plane", "sphere", "torus")


def base_shape(base, *, size=None, resolution: int = 20, minor_radius=None) -> Shape:
    """A named base as a :class:`Shape`: ``"plane"``, ``"sphere"`` or ``"torus"``.

    The shapes are built once per size and resolution and shared by every
    groom on them (their arrays are read-only). A mesh file is not read here
    (the groom layer reads no mesh files): :func:`hairvtk.mesh.bases.mesh_shape`
    makes its shape.

    Parameters
    ----------
    base : {"plane", "sphere", "torus"}
        Which base.
    size : float, optional
        Plane side, sphere radius or torus major radius (defaults 400, 100, 100).
    resolution : int, default: 20
        Tessellation (n x n; the plane's vertices a side minus one).
    minor_radius : float, optional
        The torus's tube radius (default ``0.4 * size``).

    Returns
    -------
    Shape
        Shared between calls with the same arguments; its arrays are read-only.

    Raises
    ------
    ValueError
        For any other ``base`` (a mesh file names the function that reads it).
    """
    if base not in NAMED_BASES:
        raise ValueError(f"base must be one of {', '.join(NAMED_BASES)}, got {base!r}; a mesh "
                         f"file's shape is made by hairvtk.mesh.bases.mesh_shape")
    return _builtin_shape(base, size, resolution, minor_radius)


@functools.lru_cache(maxsize=16)
def _builtin_shape(base, base_size, resolution, minor_radius):
    # Without base_size, each factory's own default (plane 400, sphere and torus 100).
    sized = (lambda name: {}) if base_size is None else (lambda name: {name: base_size})
    if base == "plane":
        shape = plane_shape(**sized("size"), resolution=(resolution + 1,) * 2)
    elif base == "sphere":
        shape = sphere_shape(**sized("radius"), resolution=(resolution, resolution))
    else:
        shape = torus_shape(**sized("major_radius"), minor_radius=minor_radius,
                                   resolution=(resolution, resolution))
    for array in (shape.points, shape.normals, shape.uv, shape.faces):
        array.setflags(write=False)
    return shape
