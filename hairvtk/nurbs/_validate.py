"""Validation of control nets, weights and degrees for curves and surfaces."""

from __future__ import annotations

import numpy as np

from .._checks import check_array, check_int


def check_degree(degree, n_control: int, name: str) -> int:
    """Degree must be an integer with ``1 <= degree <= n_control - 1``."""
    degree = check_int(degree, name, minimum=1)
    if degree > n_control - 1:
        raise ValueError(
            f"{name} must be <= number of control points - 1 = {n_control - 1}, got {degree}"
        )
    return degree


def check_weights(weights, shape: tuple, name: str = "weights") -> np.ndarray:
    """Weights must be finite, strictly positive and of ``shape``."""
    weights = check_array(weights, name, shape=shape)
    if np.any(weights <= 0):
        raise ValueError(f"{name} must be > 0, got {weights[weights <= 0].flat[0]}")
    return weights


def homogeneous(control_points: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``[w * P, w]`` with the weight as the last coordinate."""
    return np.concatenate([control_points * weights[..., None], weights[..., None]], axis=-1)
