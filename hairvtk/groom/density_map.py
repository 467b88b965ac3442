"""Density maps: a grayscale image over the base's texture coordinates."""

from __future__ import annotations

import warnings

import numpy as np

from .errors import ParamError


def read_density_map(path: str) -> np.ndarray:
    """Grayscale image as floats in ``[0, 1]``, row 0 at the top (v = 1).

    Colour images are turned to gray (an alpha channel is composited on
    white first, scikit-image's ``rgba2rgb``), and any bit depth is scaled
    to ``[0, 1]``.

    Parameters
    ----------
    path : str or path-like
        An image file scikit-image can read (PNG, JPEG, TIFF, ...).

    Returns
    -------
    (n_rows, n_cols) float64 ndarray
        Values in ``[0, 1]``; row 0 is the top of the image, where ``v = 1``.

    Raises
    ------
    ParamError
        If ``path`` is not a readable image, or not a 2-D grayscale, RGB or
        RGBA one (the message names ``density_map`` and the path).
    """
    from skimage import io, util
    from skimage.color import rgb2gray, rgba2rgb

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # plugin chatter while probing a non-image
            image = io.imread(path)
    except Exception as error:  # noqa: BLE001 - any reader failure means "not an image"
        raise ParamError(f"density_map is not a readable image: {path!r} "
                         f"({type(error).__name__})") from None
    image = np.asarray(image)
    if image.ndim == 3 and image.shape[-1] == 4:
        image = rgba2rgb(image)
    if image.ndim == 3 and image.shape[-1] == 3:
        image = rgb2gray(image)
    if image.ndim != 2 or image.size == 0:
        raise ParamError(f"density_map must be a 2-D grayscale image, got shape {image.shape} "
                         f"from {path!r}")
    return np.clip(util.img_as_float(image), 0.0, 1.0)


def sample_density(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Nearest-pixel lookup of ``image`` at texture coordinates ``uv`` (black stays exactly 0).

    Parameters
    ----------
    image : (n_rows, n_cols) ndarray
        A density map as :func:`read_density_map` returns it (row 0 at ``v = 1``).
    uv : (n, 2) ndarray
        Texture coordinates in ``[0, 1]``; values outside are clamped to the edge.

    Returns
    -------
    (n,) ndarray
        The nearest pixel's value at each ``(u, v)``, of ``image``'s dtype.

    Examples
    --------
    >>> import numpy as np
    >>> image = np.array([[0.0, 1.0], [0.25, 0.5]])  # top row at v = 1
    >>> sample_density(image, np.array([[0.0, 1.0], [1.0, 0.0], [0.9, 0.1]]))
    array([0. , 0.5, 0.5])
    """
    rows, cols = image.shape
    col = np.clip(np.rint(uv[:, 0] * (cols - 1)), 0, cols - 1).astype(int)
    row = np.clip(np.rint((1.0 - uv[:, 1]) * (rows - 1)), 0, rows - 1).astype(int)
    return image[row, col]
