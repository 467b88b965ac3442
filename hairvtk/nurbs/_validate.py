"""Validation of control nets, weights and degrees for curves and surfaces."""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_int


def check_degree(degree, n_control: int, name: str) -> int:
    """Degree must be an integer with ``1 <= degree <= n_control - 1``.

    Examples
    --------
    >>> check_degree(2, 4, "degree_u")
    2
    >>> check_degree(4, 4, "degree_u")
    Traceback (most recent call last):
    ...
    ValueError: degree_u must be <= number of control points - 1 = 3, got 4
    """
    degree = check_int(degree, name, minimum=1)
    if degree > n_control - 1:
        raise ValueError(
            f"{name} must be <= number of control points - 1 = {n_control - 1}, got {degree}"
        )
    return degree


def check_weights(weights, shape: tuple, name: str = "weights") -> np.ndarray:
    """Weights must be finite, strictly positive and of ``shape``.

    Examples
    --------
    >>> check_weights([1, 0.5], (2,))
    array([1. , 0.5])
    >>> check_weights([1, -0.5], (2,))
    Traceback (most recent call last):
    ...
    ValueError: weights must be > 0, got -0.5
    """
    weights = check_array(weights, name, shape=shape)
    if np.any(weights <= 0):
        raise ValueError(f"{name} must be > 0, got {weights[weights <= 0].flat[0]}")
    return weights


def homogeneous(control_points: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``[w * P, w]`` with the weight as the last coordinate.

    Examples
    --------
    >>> import numpy as np
    >>> homogeneous(np.array([[1.0, 2.0, 3.0]]), np.array([0.5]))
    array([[0.5, 1. , 1.5, 0.5]])
    """
    return np.concatenate([control_points * weights[..., None], weights[..., None]], axis=-1)
