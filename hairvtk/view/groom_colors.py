"""A groom's colours at its spine samples and mesh points: the look around its own values.

:mod:`hairvtk.view.look` makes the look (for a groom: :func:`~hairvtk.view.look.groom_look`);
here it is laid on the groom: the colours at every spine sample (:func:`groom_sample_colors`,
the last groom's table kept), at the points of a hair mesh (:func:`groom_point_colors`), with
the groom's own colours where they vary (:func:`varying_colors`) and its opacity as the
alpha (:func:`sample_opacity`). See "The groom's own colour" in :mod:`hairvtk.view.look`.
"""

from __future__ import annotations

import weakref

import numpy as np

from .look import Look, gradient, groom_look, groom_seed, own_color, point_colors, sample_colors
from .spine_samples import on_samples, point_values, sample_parameters


def varying_colors(groom, look: Look, samples=None) -> np.ndarray | None:
    """The groom's own colours at every spine sample, ``(n_strands, samples_along, 3)``.

    When the look takes them and they vary (else ``None``): the B-spline of the point colours
    over the centreline's knots, as the radius is (:attr:`hairvtk.Groom.spine_radius`).

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    samples : array_like of int, optional
        Indices of spine samples: at those samples only.

    Returns
    -------
    (n_strands, samples_along, 3) ndarray or None
        In [0, 1].
    """
    from ..groom.tubes import sample_centerlines

    if not look.own_color:
        return None
    color = own_color(groom)
    if color is None or color.ndim == 1:
        return None
    t = sample_parameters(groom.samples_along, samples)
    return np.clip(sample_centerlines(groom.strands, color, t), 0.0, 1.0)


def sample_opacity(groom, samples=None) -> np.ndarray | None:
    """The groom's own opacity at every spine sample, ``(n_strands, samples_along)`` in [0, 1].

    Parameters
    ----------
    groom : hairvtk.Groom
    samples : array_like of int, optional
        Indices of spine samples: at those samples only.

    Returns
    -------
    (n_strands, samples_along) ndarray or None
        None when the groom has no opacity, or every point is opaque.
    """
    from ..groom.tubes import sample_centerlines

    opacity = getattr(groom, "opacity", None)
    if opacity is None or groom.n_strands == 0:
        return None
    opacity = np.asarray(opacity, dtype=float)
    if np.all(opacity >= 1.0):
        return None
    t = sample_parameters(groom.samples_along, samples)
    if opacity.strides[0] == 0 or np.all(opacity == opacity[0]):
        return np.full((groom.n_strands, len(t)), float(np.clip(opacity[0], 0, 1)))
    return np.clip(sample_centerlines(groom.strands, opacity, t), 0.0, 1.0)


def _own_sample_colors(look: Look, colors, seed: int, t) -> np.ndarray:
    """RGB uint8 ``(n * m, 3)`` from the groom's colours at the samples ``(n, m, 3)``.

    Of parameters ``t``: blended to a given tip, then the per-strand spread
    (:func:`~hairvtk.view.look.strand_colors`).
    """
    from matplotlib.colors import hsv_to_rgb, rgb_to_hsv

    n, m, _ = colors.shape
    out = np.array(colors, dtype=float)
    if not look.own_tip:
        w = gradient(t).astype(float)[None, :, None]
        out = out * (1.0 - w) + np.asarray(look.tip_color, dtype=float) * w
    if look.color_spread > 0 and n:
        draws = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n, 2))
        hsv = rgb_to_hsv(np.clip(out, 0.0, 1.0))
        hsv[..., 0] = (hsv[..., 0] + look.color_spread * 0.1 * draws[:, 1, None]) % 1.0
        hsv[..., 2] = np.clip(hsv[..., 2] * (1.0 + look.color_spread * draws[:, 0, None]), 0.0, 1.0)
        out = hsv_to_rgb(hsv)
    return np.clip(np.rint(out.reshape(n * m, 3) * 255.0), 0, 255).astype(np.uint8)


#: The last groom's colour table, ``(weakref to the groom, look, layers, table)``: at
#: ``auto`` every stop of the camera makes the same groom's still mesh again, and a groom's
#: own colours cost the table's HSV spread at every sample each time.
_last_table = None


def _kept_table(groom, look: Look, layers: int):
    """The kept table (:data:`_last_table`) if it is ``groom``'s for ``look`` and ``layers``."""
    last = _last_table
    if last is not None and last[0]() is groom and last[1] == look and last[2] == layers:
        return last[3]
    return None


def groom_sample_colors(groom, look: Look, *, layers: int = 1) -> np.ndarray:
    """The hair's colours at every spine sample of ``groom`` (read-only).

    The look's gradient and spread (:func:`~hairvtk.view.look.sample_colors`), around the
    groom's own colours where the look takes them (:func:`~hairvtk.view.look.groom_look`). The
    last groom's table is kept and given again for the same groom, look and ``layers``.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    layers : int, default: 1
        Surfaces a ray crosses per strand (2 for closed tubes): each gets an alpha of
        ``1 - (1 - opacity)^(1 / layers)``.

    Returns
    -------
    (n_strands * samples_along, 3 or 4) uint8 ndarray
        RGB, or RGBA when the groom has an opacity below 1 (the alpha its opacity).
    """
    global _last_table
    look = groom_look(look, groom)
    kept = _kept_table(groom, look, layers)
    if kept is not None:
        return kept
    table = _sample_color_table(groom, look, layers)
    table.flags.writeable = False
    _last_table = (weakref.ref(groom), look, layers, table)
    return table


def _sample_color_table(groom, look: Look, layers: int, samples=None) -> np.ndarray:
    """:func:`groom_sample_colors`' table (at spine samples ``samples`` only, if given)."""
    n, m = groom.n_strands, groom.samples_along
    seed = groom_seed(groom, look)
    colors = varying_colors(groom, look, samples)
    if colors is None:
        rgb = sample_colors(look, n, m, seed, samples=samples)
    else:
        rgb = _own_sample_colors(look, colors, seed, sample_parameters(m, samples))
    opacity = sample_opacity(groom, samples)
    if opacity is None:
        return rgb
    alpha = opacity.reshape(-1)
    if layers > 1:
        alpha = 1.0 - (1.0 - alpha) ** (1.0 / layers)
    rgba = np.empty((len(rgb), 4), dtype=np.uint8)
    rgba[:, :3] = rgb
    rgba[:, 3] = np.clip(np.rint(alpha * 255.0), 0, 255)
    return rgba


def has_own_values(groom, look: Look) -> bool:
    """Whether the points need colours of their own: taken own colours that vary, or opacity < 1.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look

    Returns
    -------
    bool
    """
    color = own_color(groom) if look.own_color else None
    return (color is not None and color.ndim == 2) or sample_opacity(groom) is not None


def groom_point_colors(groom, look: Look, strand_id, s, *, layers: int = 1) -> np.ndarray:
    """:func:`groom_sample_colors` at mesh points of strands ``strand_id`` at ``s``.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like
    layers : int, default: 1
        As for :func:`groom_sample_colors`.

    Returns
    -------
    (n_points, 3 or 4) uint8 ndarray
        :func:`~hairvtk.view.look.point_colors` itself if the groom has no own colours or opacity.
    """
    look = groom_look(look, groom)
    if not has_own_values(groom, look):
        return point_colors(look, strand_id, s, groom.n_strands, groom_seed(groom, look))
    n, m = groom.n_strands, groom.samples_along
    if _kept_table(groom, look, layers) is None and n and on_samples(s, m):
        # on a few of the spine samples (the moving mesh's 7): a table of those alone
        index = np.rint(np.asarray(s, dtype=np.float32) * np.float32(m - 1)).astype(np.int64)
        present = np.zeros(m, dtype=bool)
        present[index] = True
        used = np.flatnonzero(present)
        if 0 < 2 * len(used) <= m:
            table = _sample_color_table(groom, look, layers, used)
            column = np.cumsum(present) - 1  # each used sample's column in that table
            return table[np.asarray(strand_id, dtype=np.int64) * len(used) + column[index]]
    table = groom_sample_colors(groom, look, layers=layers)
    table = table.reshape(n, m, -1).astype(np.float32)
    out = np.empty((len(np.asarray(s)), table.shape[2]), dtype=np.uint8)
    for i in range(table.shape[2]):  # over the 3 or 4 channels
        out[:, i] = np.clip(np.rint(point_values(table[..., i], strand_id, s)), 0, 255)
    return out
