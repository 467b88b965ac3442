"""Named bases fitted under hair that was not grown on them.

A plane, sphere or torus through the roots.

A loaded groom (:func:`hairvtk.load`, :meth:`hairvtk.Groom.from_curves`)
asked for ``base="sphere"`` gets the sphere its roots lie on, not a sphere
of the default size at the origin:

* **sphere**: the algebraic least-squares sphere ``|p|^2 = 2 c . p + d``
  (one linear solve), radius ``sqrt(d + |c|^2)``;
* **plane**: the roots' best plane (the singular vector of least spread),
  its normal on the side the strands grow to, the smallest square holding
  the roots in it (turned a degree at a time) with :data:`PLANE_MARGIN` to
  spare;
* **torus**: the centre, axis and radii ``(R, r)`` minimizing the roots'
  distances to the tube, ``sqrt((rho - R)^2 + h^2) - r`` (``rho`` from the
  axis, ``h`` along it), by scipy's ``least_squares`` from the roots'
  centroid, their best plane's normal and their extent.

Each is the exact NURBS base (or the paper's square) moved by
:func:`hairvtk.groom.shapes.place`, so roots, normals, texture coordinates
and areas are what they are on a grown groom's base.
"""

from __future__ import annotations

import numpy as np

from .errors import ParamError
from .shapes import Shape, place, plane_shape, sphere_shape, torus_shape

#: The fitted plane's square is this much wider than the roots' extent in it.
PLANE_MARGIN = 1.05
#: A sphere or torus whose roots sit further off it than this fraction of its (minor) radius
#: (RMS) is no fit: the roots lie on something else.
MAX_OFF = 0.2
#: Roots whose sphere is over this many times as wide as they are lie on a plane.
MAX_FLAT = 10.0
#: Fewest roots a fit takes.
MIN_ROOTS = {"plane": 3, "sphere": 4, "torus": 5}


def fit_base(kind: str, roots, growth=None, *, resolution: int = 20) -> Shape:
    """The ``kind`` base fitted to ``roots`` (see the module's notes).

    Parameters
    ----------
    kind : {"plane", "sphere", "torus"}
    roots : (n, 3) ndarray
    growth : (n, 3) ndarray, optional
        The strands' first directions: the plane's normal points their way.
    resolution : int, default: 20
        Tessellation, as for :func:`hairvtk.groom.model.base_shape`.

    Returns
    -------
    Shape

    Raises
    ------
    ParamError
        Naming ``base`` and why the roots do not give that base (too few,
        all on one plane for a sphere, no ring for a torus).

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> d = rng.normal(size=(200, 3)); d /= np.linalg.norm(d, axis=1, keepdims=True)
    >>> ball = fit_base("sphere", [5.0, -2, 1] + 30 * d)
    >>> round(ball.size, 9), np.round(ball.origin, 9).tolist()
    (30.0, [5.0, -2.0, 1.0])
    """
    roots = np.asarray(roots, dtype=float).reshape(-1, 3)
    if len(roots) < MIN_ROOTS[kind]:
        raise ParamError(f"base {kind!r}: fitting it needs at least {MIN_ROOTS[kind]} strands, "
                         f"got {len(roots)}")
    if kind == "sphere":
        return _fit_sphere(roots, resolution)
    centre = roots.mean(axis=0)
    _, spread, vt = np.linalg.svd(roots - centre, full_matrices=False)
    normal = vt[2]
    if kind == "plane":
        if growth is not None and np.sum(np.asarray(growth) @ normal) < 0:
            normal = -normal
        return _fit_plane(roots, vt[0], normal, resolution)
    return _fit_torus(roots, centre, vt[0], normal, resolution)


def _frame(first, normal, up_column):
    """A rotation with ``normal`` as column ``up_column``.

    ``first``, made orthogonal to ``normal``, is the column before it.
    """
    first = first - (first @ normal) * normal
    first /= np.linalg.norm(first)
    if up_column == 1:  # the plane: (x, normal, x cross normal)
        return np.column_stack([first, normal, np.cross(first, normal)])
    return np.column_stack([first, np.cross(normal, first), normal])  # the torus: z is the axis


def _fit_sphere(roots, resolution):
    system = np.column_stack([2.0 * roots, np.ones(len(roots))])
    solution, _, rank, _ = np.linalg.lstsq(system, np.einsum("ij,ij->i", roots, roots), rcond=None)
    centre, d = solution[:3], solution[3]
    radius2 = d + centre @ centre
    size = np.ptp(roots, axis=0).max()
    if rank < 4 or not radius2 > 0 or np.sqrt(radius2) > MAX_FLAT * max(size, 1e-300):
        raise ParamError(f"base 'sphere': the {len(roots)} roots lie on no sphere (on a plane, "
                         f"or nearly: {size:.4g} across); use base='plane' or a mesh file")
    radius = float(np.sqrt(radius2))
    off = np.sqrt(np.mean((np.linalg.norm(roots - centre, axis=1) - radius) ** 2))
    if off > MAX_OFF * radius:
        raise ParamError(f"base 'sphere': the {len(roots)} roots lie on no sphere (the nearest, "
                         f"radius {radius:.4g}, has them {off:.3g} off it, RMS); use "
                         f"base='plane' or a mesh file")
    return place(sphere_shape(radius, resolution=(resolution, resolution)), np.eye(3), centre)


def _fit_plane(roots, first, normal, resolution):
    axes = _frame(first, normal, 1)
    # the square turned in the plane to the smallest that holds the roots (a degree at a time)
    local = roots @ axes
    turns = np.radians(np.arange(90))
    x = np.outer(np.cos(turns), local[:, 0]) + np.outer(np.sin(turns), local[:, 2])
    z = np.outer(-np.sin(turns), local[:, 0]) + np.outer(np.cos(turns), local[:, 2])
    best = turns[np.argmin(np.maximum(np.ptp(x, axis=1), np.ptp(z, axis=1)))]
    axes = _frame(np.cos(best) * axes[:, 0] + np.sin(best) * axes[:, 2], normal, 1)
    local = roots @ axes  # (x, height, z) in the plane's frame
    low, high = local.min(axis=0), local.max(axis=0)
    middle = (low + high) / 2
    side = PLANE_MARGIN * max(high[0] - low[0], high[2] - low[2])
    if not side > 0:
        raise ParamError(f"base 'plane': the {len(roots)} roots span no plane (all at one point)")
    origin = axes @ np.array([middle[0], local[:, 1].mean(), middle[2]])
    return place(plane_shape(float(side), resolution=(resolution + 1,) * 2), axes, origin)


def _fit_torus(roots, centre, first, axis, resolution):
    from scipy.optimize import least_squares

    def parts(centre, axis):
        relative = roots - centre
        height = relative @ axis
        return np.linalg.norm(relative - np.outer(height, axis), axis=1), height

    rho, height = parts(centre, axis)
    guess = [(rho.max() + rho.min()) / 2, max((rho.max() - rho.min()) / 2, np.abs(height).max())]

    def residuals(x):  # centre, axis (normalized here), R, r
        rho, height = parts(x[:3], x[3:6] / np.linalg.norm(x[3:6]))
        return np.hypot(rho - x[6], height) - x[7]

    fit = least_squares(residuals, np.concatenate([centre, axis, guess]))
    x = fit.x
    centre, axis, (major, minor) = x[:3], x[3:6] / np.linalg.norm(x[3:6]), x[6:]
    off = np.sqrt(np.mean(fit.fun**2))
    if not 0 < minor < major or off > MAX_OFF * minor:
        raise ParamError(f"base 'torus': the {len(roots)} roots lie on no torus (the nearest, "
                         f"radii {major:.4g} and {minor:.4g}, has them {off:.3g} off it, RMS); use "
                         f"base='sphere' or a mesh file")
    shape = torus_shape(float(major), float(minor), resolution=(resolution, resolution))
    return place(shape, _frame(first, axis, 2), centre)
