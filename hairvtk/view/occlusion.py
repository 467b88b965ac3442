"""The darkening inside the hair: the groom's occlusion, from its own density.

Everything here is numbers (numpy, scipy), as in :mod:`hairvtk.view.look`: how much of the
light reaches every spine sample of the hair and every vertex of the base under it
(``occlusion="groom"``, the default of :func:`~hairvtk.view.look.make_look`).

The groom's occlusion (:func:`occlusion_samples`) darkens towards the root and inside dense
hair: the strands' length per unit volume is binned on a grid (cells of :data:`GRID` across the
groom, at least 4 strand radii), blurred, and turned into an optical depth
``tau = density x 2 r x reach`` over :data:`REACH` cells, minus a lone strand's own share; a
point keeps ``1 - DENSITY_OCCLUSION (1 - exp(-tau))`` of the light, times
``1 - ROOT_OCCLUSION c (1 - s)^2`` towards the root, where
``c = 1 - exp(-tau_root / ROOT_CROWD)`` says how crowded the root is (a lone strand is not
darkened). The base under the hair is darkened by the same density (the scalp in the hair's
shadow).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .groom_colors import sample_opacity
from .spine_samples import COLOR_BLOCK

#: Darkening at the root (fraction of the light lost at s = 0, falling off as (1 - s)^2).
ROOT_OCCLUSION = 0.45
#: Optical depth at the root at which the root term is at 63 % of its strength.
ROOT_CROWD = 0.3
#: Largest darkening inside dense hair (fraction of the light lost as tau grows).
DENSITY_OCCLUSION = 0.6
#: Largest darkening of the base under dense hair.
BASE_OCCLUSION = 0.75
#: Grid cells across the groom's largest extent for the density.
GRID = 48
#: Distance, in grid cells, over which the density's optical depth is taken.
REACH = 3.0
#: Gaussian blur of the binned density, in grid cells.
BLUR = 1.25


@dataclass(frozen=True)
class Density:  # numpydoc ignore=PR02
    """Hair length per unit volume on a grid, blurred; looked up by :meth:`tau`.

    Parameters
    ----------
    grid : (nx, ny, nz) float32 ndarray
        Length per unit volume in each cell.
    origin : (3,) ndarray
        The corner of the grid's first cell.
    cell : float
        The cells' side.
    radius : float
        The median strand radius.
    """

    grid: np.ndarray  # (nx, ny, nz) float32, length per unit volume
    origin: np.ndarray  # (3,)
    cell: float
    radius: float  # median strand radius

    def sigma(self, points) -> np.ndarray:
        """Extinction (projected strand area per unit volume) at ``points`` ``(k, 3)``.

        Parameters
        ----------
        points : (k, 3) array_like

        Returns
        -------
        (k,) float64 ndarray
            The grid interpolated (trilinear) times the strand diameter.
        """
        from scipy.ndimage import map_coordinates

        points = np.asarray(points, dtype=float)
        out = np.empty(len(points))
        for start in range(0, len(points), COLOR_BLOCK):  # blocks: bounded temporaries
            coords = ((points[start:start + COLOR_BLOCK] - self.origin) / self.cell - 0.5).T
            out[start:start + COLOR_BLOCK] = map_coordinates(self.grid, coords, order=1,
                                                             mode="nearest")
        return out * (2.0 * self.radius)

    def tau(self, points) -> np.ndarray:
        """Optical depth over :data:`REACH` cells at ``points``, less a lone strand's own share.

        Parameters
        ----------
        points : (k, 3) array_like

        Returns
        -------
        (k,) float64 ndarray
            At least 0.
        """
        reach = REACH * self.cell
        lone = 2.0 * self.radius / (2.0 * math.pi * (BLUR * self.cell) ** 2)
        return np.maximum(self.sigma(points) * reach - lone * reach, 0.0)


def hair_density(groom) -> Density | None:
    """The strands' blurred length density (``None`` for a groom without strands).

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    Density or None
    """
    if groom.n_strands == 0:
        return None
    points = np.asarray(groom.spines, dtype=float).reshape(-1, 3)
    layout = density_layout(points.min(axis=0), points.max(axis=0),
                            float(np.median(groom.spine_radius)))
    return finish_density(length_grid(groom, layout), layout)


def density_layout(low, high, radius: float) -> tuple:
    """The grid of spines in ``low..high``, median ``radius``: ``(origin, cell, shape, radius)``.

    Cells of :data:`GRID` across the largest extent, at least 4 radii, 3 cells of pad on
    each side.

    Parameters
    ----------
    low, high : (3,) array_like
        The spines' bounding box.
    radius : float
        The median strand radius.

    Returns
    -------
    tuple
        ``(origin, cell, shape, radius)``: a ``(3,)`` ndarray, a float, three ints, a float.
    """
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    cell = max(float((high - low).max()) / GRID, 4.0 * radius, 1e-9)
    shape = np.ceil((high - low) / cell).astype(int) + 1 + 2 * 3  # 3 cells of pad each side
    return low - 3 * cell, cell, tuple(int(n) for n in shape), float(radius)


def length_grid(groom, layout) -> np.ndarray:
    """The strands' length in each cell of ``layout`` (flat, unblurred; chunks' grids add up).

    Parameters
    ----------
    groom : hairvtk.Groom
        Its length times its opacity, where it has one.
    layout : tuple
        From :func:`density_layout`.

    Returns
    -------
    (prod(shape),) float64 ndarray
    """
    origin, cell, shape = layout[0], layout[1], np.asarray(layout[2])
    spines = np.asarray(groom.spines, dtype=float)  # (n, m, 3)
    (n, m, _), per = spines.shape, max(1, COLOR_BLOCK // spines.shape[1])
    flat, length = np.empty((n, m), dtype=np.intp), np.zeros((n, m))
    for start in range(0, n, per):
        block = spines[start:start + per]
        segment = np.linalg.norm(np.diff(block, axis=1), axis=-1)  # (b, m-1)
        length[start:start + per, :-1] += 0.5 * segment
        length[start:start + per, 1:] += 0.5 * segment
        index = np.clip(((block.reshape(-1, 3) - origin) / cell).astype(int), 0, shape - 1)
        flat[start:start + per] = np.ravel_multi_index(index.T, shape).reshape(-1, m)
    opacity = sample_opacity(groom)
    if opacity is not None:  # a translucent strand blocks that share of the light
        length *= opacity
    return np.bincount(flat.ravel(), weights=length.ravel(), minlength=int(np.prod(shape)))


def finish_density(grid, layout) -> Density:
    """The :class:`Density` of a :func:`length_grid` (blurred, per unit volume).

    Parameters
    ----------
    grid : array_like
        :func:`length_grid`'s (or the sum of several).
    layout : tuple
        The :func:`density_layout` it was binned on.

    Returns
    -------
    Density
    """
    from scipy.ndimage import gaussian_filter

    origin, cell, shape, radius = layout
    grid = gaussian_filter(np.asarray(grid).reshape(shape) / cell**3, BLUR, mode="constant")
    return Density(grid.astype(np.float32), origin, cell, radius)


def occlusion_samples(groom, density: Density | None = None) -> np.ndarray:
    """Light kept at every spine sample, ``(n_strands, samples_along)`` float32 in (0, 1].

    Parameters
    ----------
    groom : hairvtk.Groom
    density : Density, optional
        The hair density (default: :func:`hair_density` of ``groom``).

    Returns
    -------
    (n_strands, samples_along) float32 ndarray

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=20, strands_per_cluster=20, parts=5, base="sphere"))
    >>> ao = occlusion_samples(groom)
    >>> bool(ao[:, 0].mean() < ao[:, -1].mean() <= 1.0)   # darker at the roots
    True
    """
    from ..groom.tubes import along_parameters

    n, m = groom.n_strands, groom.samples_along
    s = along_parameters(m)
    if density is None:
        density = hair_density(groom)
    if density is None:
        return np.ones((n, m), dtype=np.float32)
    spines = groom.spines
    out = np.empty((n, m), dtype=np.float32)
    per = max(1, COLOR_BLOCK // m)
    for start in range(0, n, per):  # blocks of strands: bounded float64 temporaries
        block = spines[start:start + per]
        tau = density.tau(block.reshape(-1, 3)).reshape(len(block), m)
        # root term as strong as the hair about the root is dense (a lone strand keeps its light)
        crowd = 1.0 - np.exp(-tau[:, :1] / ROOT_CROWD)
        out[start:start + per] = ((1.0 - ROOT_OCCLUSION * crowd * (1.0 - s) ** 2)
                                  * (1.0 - DENSITY_OCCLUSION * (1.0 - np.exp(-tau))))
    return out


def base_occlusion(groom, density: Density | None) -> np.ndarray | None:
    """Light kept at every base vertex under the hair (``None`` without a base).

    Parameters
    ----------
    groom : hairvtk.Groom
    density : Density or None
        The hair density (None: no darkening).

    Returns
    -------
    (n_base_points,) float32 ndarray or None
    """
    if groom.shape is None:
        return None
    points = np.asarray(groom.shape.points, dtype=float)
    if density is None:
        return np.ones(len(points), dtype=np.float32)
    lifted = points + np.asarray(groom.shape.normals, dtype=float) * density.cell
    tau = 1.5 * density.tau(lifted)
    return (1.0 - BASE_OCCLUSION * (1.0 - np.exp(-tau))).astype(np.float32)
