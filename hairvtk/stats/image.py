"""Statistics of rendered images: hair coverage and orientation coherence (scikit-image)."""

from __future__ import annotations

import numpy as np

#: Colour distance (RGB in [0, 1]) below which a pixel matches the background.
BACKGROUND_TOLERANCE = 0.02


def _as_float_rgb(image, name="image"):
    from skimage.util import img_as_float

    array = np.asarray(image)
    if array.ndim == 3 and array.shape[-1] == 4:
        array = array[..., :3]
    if array.ndim == 2:
        array = array[..., None]
    if array.ndim != 3 or array.shape[-1] not in (1, 3) or array.size == 0:
        raise ValueError(f"{name} must be (h, w), (h, w, 3) or (h, w, 4), "
                         f"got shape {np.shape(image)}")
    if array.dtype.kind not in "uifb":
        raise TypeError(f"{name} must hold numbers, got dtype {array.dtype}")
    if array.dtype.kind == "f":
        return np.asarray(array, dtype=float), 1.0
    scale = float(np.iinfo(array.dtype).max) if array.dtype.kind in "ui" else 1.0
    return img_as_float(array).astype(float), scale


def border_color(image) -> np.ndarray:
    """The most frequent colour on the image's border (its background, for a render).

    Parameters
    ----------
    image : (height, width, c) ndarray
        A picture.

    Returns
    -------
    (c,) ndarray
        In the image's own units (0-255 for ``uint8``).

    Examples
    --------
    >>> import numpy as np
    >>> image = np.full((5, 5, 3), 255, np.uint8); image[2, 2] = 0
    >>> border_color(image)
    array([255., 255., 255.])
    """
    array = np.asarray(image)
    if array.ndim == 3 and array.shape[-1] == 4:
        array = array[..., :3]
    if array.ndim == 2:
        array = array[..., None]
    if array.ndim != 3 or min(array.shape[:2]) == 0:
        raise ValueError(f"image must be (h, w), (h, w, 3) or (h, w, 4), "
                         f"got shape {np.shape(image)}")
    border = np.concatenate([array[0], array[-1], array[:, 0], array[:, -1]])
    colours, counts = np.unique(border, axis=0, return_counts=True)
    return colours[np.argmax(counts)].astype(float)


def hair_mask(image, *, background=None, threshold: float | None = None) -> np.ndarray:
    """Pixels that show hair: those whose colour is far from the background's.

    The distance of every pixel's colour from the background colour is
    split into two classes by Otsu's threshold
    (``skimage.filters.threshold_otsu``), never below
    :data:`BACKGROUND_TOLERANCE`. If no pixel has the background colour the
    whole image is hair; if every pixel has it, none is.

    Parameters
    ----------
    image : (h, w) or (h, w, 3) or (h, w, 4) ndarray
        A render (alpha is ignored).
    background : sequence of float, optional
        Background colour in the image's units (0-255 for ``uint8``); by
        default the most frequent border colour (:func:`border_color`).
    threshold : float, optional
        Colour distance (RGB scaled to ``[0, 1]``) above which a pixel is
        hair, instead of Otsu's.

    Returns
    -------
    (h, w) bool ndarray

    Examples
    --------
    >>> import numpy as np
    >>> image = np.zeros((4, 6, 3), np.uint8); image[1:3, 1:4] = (120, 80, 40)
    >>> hair_mask(image).sum()
    np.int64(6)
    """
    from skimage.filters import threshold_otsu

    rgb, scale = _as_float_rgb(image)
    if background is None:
        background = border_color(image)
    bg = np.asarray(background, dtype=float).ravel() / scale
    if bg.size == 1:
        bg = np.repeat(bg, rgb.shape[-1])
    if rgb.shape[-1] == 1 and bg.size == 3:
        bg = bg.mean(keepdims=True)
    if bg.size != rgb.shape[-1]:
        raise ValueError(f"background must have {rgb.shape[-1]} components, "
                         f"got {np.size(background)}")
    distance = np.linalg.norm(rgb - bg, axis=-1)
    if threshold is None:
        if distance.min() > BACKGROUND_TOLERANCE:
            return np.ones(distance.shape, dtype=bool)
        if distance.max() <= BACKGROUND_TOLERANCE:
            return np.zeros(distance.shape, dtype=bool)
        threshold = max(float(threshold_otsu(distance)), BACKGROUND_TOLERANCE)
    return distance > float(threshold)


def image_coverage(image, *, background=None, threshold: float | None = None) -> float:
    """Fraction of the image's pixels that show hair (see :func:`hair_mask`).

    Parameters
    ----------
    image : (height, width, c) ndarray
        A render.
    background : sequence of float, optional
        Background colour in the image's units; by default the most frequent border colour
        (:func:`border_color`).
    threshold : float, optional
        Colour distance (RGB scaled to ``[0, 1]``) above which a pixel is hair, instead of Otsu's.

    Returns
    -------
    float
        The fraction of the pixels that show hair, in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> image = np.full((10, 10, 3), 255, np.uint8); image[:, :3] = (90, 60, 30)
    >>> image_coverage(image)
    0.3
    """
    return float(hair_mask(image, background=background, threshold=threshold).mean())


def orientation_coherence(image, *, sigma: float = 2.0, mask=None, background=None) -> float:
    """How ordered the strands of a render look: the structure tensor's coherence.

    With ``l1 >= l2`` the eigenvalues of the structure tensor
    (``skimage.feature.structure_tensor`` smoothed by ``sigma``,
    ``structure_tensor_eigenvalues``) the local coherence is
    ``(l1 - l2) / (l1 + l2)``: 1 where all gradients share one direction
    (parallel strands), 0 where they point every way. It is averaged over
    the hair pixels weighted by ``l1 + l2`` (J. Bigun and G. Granlund,
    "Optimal orientation detection of linear symmetry", ICCV 1987), so
    flat regions, which have no orientation, do not count.

    Parameters
    ----------
    image : (h, w) or (h, w, 3) or (h, w, 4) ndarray
    sigma : float, default: 2.0
        Smoothing of the tensor, in pixels.
    mask : (h, w) bool ndarray, optional
        Pixels to average over; default :func:`hair_mask` of the image.
    background : sequence of float, optional
        Passed to :func:`hair_mask`.

    Returns
    -------
    float
        In ``[0, 1]``; 0 for an image without gradients.

    Examples
    --------
    >>> import numpy as np
    >>> stripes = np.tile(np.sin(np.arange(64) / 2.0), (64, 1))
    >>> round(orientation_coherence(stripes, mask=np.ones((64, 64), bool)), 6)
    1.0
    """
    from skimage.color import rgb2gray
    from skimage.feature import structure_tensor, structure_tensor_eigenvalues

    from .._checks import check_float

    sigma = check_float(sigma, "sigma", minimum=0.0, strict_minimum=True)
    rgb, _ = _as_float_rgb(image)
    gray = rgb[..., 0] if rgb.shape[-1] == 1 else rgb2gray(rgb)
    if mask is None:
        mask = hair_mask(image, background=background)
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != gray.shape:
        raise ValueError(f"mask must have shape {gray.shape}, got {mask.shape}")
    tensor = structure_tensor(gray, sigma=sigma, mode="reflect", order="rc")
    l1, l2 = structure_tensor_eigenvalues(tensor)
    energy = np.sum((l1 + l2)[mask])
    if energy <= 1e-12 * max(1, mask.sum()):
        return 0.0
    return float(np.clip(np.sum((l1 - l2)[mask]) / energy, 0.0, 1.0))
