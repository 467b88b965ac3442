"""Hair colour to melanin: the pigmentation Mitsuba's hair BSDF draws a colour with.

A colour (sRGB in [0, 1]) is made linear (:func:`srgb_to_linear`), turned into the fibre's
absorption that gives it (:func:`sigma_a_from_color`, Chiang et al. 2016), and into the
eumelanin and pheomelanin concentrations nearest to that absorption
(:func:`melanin_from_color`); :func:`groom_melanin` does it for a groom's hair in its look.
:mod:`hairvtk.view.pbr` renders with them. Numbers only (numpy): no Mitsuba here.
"""

from __future__ import annotations

import math

import numpy as np

#: Absorption of the fibre per unit concentration of eumelanin and pheomelanin, RGB
#: (Chiang et al. 2016 after d'Eon et al. 2011; pbrt-v3 and Mitsuba use the same).
EUMELANIN_SIGMA_A = (0.419, 0.697, 1.37)
PHEOMELANIN_SIGMA_A = (0.187, 0.4, 1.05)
#: Chiang's colour -> absorption mapping is for a fibre's multiple scattering; under this
#: light the dense mass of the paper's grooms came out about this much lighter than the
#: colour asked for, so the concentrations are scaled by it (measured on Figure 13 at
#: 320 x 240: the mean colour of the hair's pixels 142/116/88 at 2x, 126/102/81 at 3x,
#: against VTK's 139/103/80 for the default brown).
MELANIN_SCALE = 2.5
#: The hair BSDF's azimuthal roughness (Mitsuba's default), which the colour mapping assumes.
AZIMUTHAL_ROUGHNESS = 0.3


def check_melanin(melanin):
    """``None`` (from the colour) or a finite number >= 0.

    Parameters
    ----------
    melanin : float or None

    Returns
    -------
    float or None

    Raises
    ------
    ValueError
        Naming ``melanin`` and the value.
    """
    if melanin is None:
        return None
    if isinstance(melanin, bool) or not isinstance(melanin, (int, float, np.integer, np.floating)) \
            or not math.isfinite(float(melanin)) or melanin < 0:
        raise ValueError(f"melanin must be a number >= 0, got {melanin!r}")
    return float(melanin)


def srgb_to_linear(rgb) -> np.ndarray:
    """Linear RGB of sRGB values in [0, 1] (IEC 61966-2-1).

    Parameters
    ----------
    rgb : (..., 3) array_like

    Returns
    -------
    (..., 3) float64 ndarray
    """
    rgb = np.asarray(rgb, dtype=np.float64)
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(rgb) -> np.ndarray:
    """Linear RGB -> sRGB values in [0, 1] (clipped).

    Parameters
    ----------
    rgb : (..., 3) array_like

    Returns
    -------
    (..., 3) float64 ndarray
    """
    rgb = np.clip(np.asarray(rgb, dtype=np.float64), 0.0, 1.0)
    return np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1.0 / 2.4) - 0.055)


def sigma_a_from_color(linear_rgb, azimuthal_roughness: float = AZIMUTHAL_ROUGHNESS) -> np.ndarray:
    """The fibre's absorption that gives hair of this colour: Chiang et al. 2016, eq. 9.

    ``sigma_a = (ln(c) / (5.969 - 0.215 b + 2.532 b^2 - 10.73 b^3 + 5.574 b^4 + 0.245 b^5))^2``
    with ``b`` the azimuthal roughness; ``c`` is the colour of the hair's multiple
    scattering, linear RGB (clipped to [1e-4, 1]).

    Parameters
    ----------
    linear_rgb : (..., 3) array_like
    azimuthal_roughness : float, default: :data:`AZIMUTHAL_ROUGHNESS`

    Returns
    -------
    (..., 3) float64 ndarray
        ``sigma_a`` per channel.
    """
    b = float(azimuthal_roughness)
    c = np.clip(np.asarray(linear_rgb, dtype=np.float64), 1e-4, 1.0)
    denominator = 5.969 - 0.215 * b + 2.532 * b**2 - 10.73 * b**3 + 5.574 * b**4 + 0.245 * b**5
    return (np.log(c) / denominator) ** 2


def melanin_from_color(rgb, *, melanin=None) -> np.ndarray:
    """Eumelanin and pheomelanin concentrations ``(..., 2)`` for sRGB hair colours ``(..., 3)``.

    The mapping: the colour (sRGB in [0, 1]) is made linear, turned into the
    absorption ``sigma_a`` that gives it (:func:`sigma_a_from_color`, Chiang et
    al. 2016), and the non-negative eumelanin and pheomelanin concentrations
    whose absorption (:data:`EUMELANIN_SIGMA_A`, :data:`PHEOMELANIN_SIGMA_A`) is
    nearest to it in the least-squares sense are taken (two unknowns, three
    equations), then scaled by :data:`MELANIN_SCALE`. ``melanin`` replaces their
    sum and keeps the colour's share of pheomelanin (its redness). For scale:
    blond about 0.3, brown 1.3, black 8 (pbrt's examples).

    Parameters
    ----------
    rgb : (..., 3) array_like
        sRGB colours in [0, 1].
    melanin : float >= 0, optional
        The total to scale to.

    Returns
    -------
    (..., 2) float64 ndarray
        Eumelanin, pheomelanin.

    Examples
    --------
    >>> melanin_from_color([0.482, 0.290, 0.165]).round(2)          # the default brown
    array([0.37, 0.5 ])
    >>> melanin_from_color([0.1, 0.1, 0.1], melanin=8.0).sum().round(6)
    np.float64(8.0)
    """
    melanin = check_melanin(melanin)
    sigma = sigma_a_from_color(srgb_to_linear(rgb))
    shape = sigma.shape[:-1]
    sigma = sigma.reshape(-1, 3)
    a = np.array([EUMELANIN_SIGMA_A, PHEOMELANIN_SIGMA_A]).T  # (3, 2)
    both = sigma @ np.linalg.pinv(a).T  # unconstrained least squares (n, 2)
    best = np.clip(both, 0.0, None)
    residual = np.linalg.norm(best @ a.T - sigma, axis=1)
    for column in range(2):  # one melanin alone (the other's bound active)
        alone = np.zeros_like(both)
        alone[:, column] = np.clip(sigma @ a[:, column] / (a[:, column] @ a[:, column]), 0.0, None)
        r = np.linalg.norm(alone @ a.T - sigma, axis=1)
        better = (r < residual - 1e-15) & ~((both >= 0).all(axis=1))
        best[better], residual[better] = alone[better], r[better]
    best = best * MELANIN_SCALE
    if melanin is not None:
        total = best.sum(axis=1, keepdims=True)
        share = np.where(total > 0, best / np.where(total > 0, total, 1.0), [[1.0, 0.0]])
        best = share * melanin
    return best.reshape(*shape, 2)


def groom_melanin(groom, look, *, melanin=None) -> np.ndarray:
    """Eumelanin and pheomelanin ``(2,)`` of the groom's hair.

    The colours of its strands in the look (:func:`hairvtk.view.groom_colors.groom_sample_colors`:
    root, tip and per-strand spread, or a file's own colours), averaged in linear RGB,
    through :func:`melanin_from_color`.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : hairvtk.view.look.Look
    melanin : float >= 0, optional
        As for :func:`melanin_from_color`.

    Returns
    -------
    (2,) float64 ndarray
    """
    from .groom_colors import groom_sample_colors
    from .look import groom_look

    look = groom_look(look, groom)
    if groom.n_strands == 0:
        return melanin_from_color(look.color, melanin=melanin)
    colors = groom_sample_colors(groom, look)[:, :3] / 255.0
    mean = srgb_to_linear(colors).mean(axis=0)
    return melanin_from_color(linear_to_srgb(mean), melanin=melanin)
