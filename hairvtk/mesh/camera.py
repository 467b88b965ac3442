"""The camera a level of detail is made for, and the window it draws into.

A :class:`View` is a camera as numbers (position, focal point, up, angle),
with the projections :mod:`hairvtk.mesh.lod` chooses its samples by;
:func:`as_view` reads one from a VTK camera, :func:`check_window_size` checks
a window's size against what the renderer can draw (:data:`WINDOW_LIMITS`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import check_float, check_int

__all__ = ["View", "as_view", "check_window_size", "WINDOW_LIMITS"]


def _dot3(x, y):
    """Dot products over a last axis of 3, summed x, y, z (no BLAS: a strand's bits are its own)."""
    return x[..., 0] * y[..., 0] + x[..., 1] * y[..., 1] + x[..., 2] * y[..., 2]


@dataclass(frozen=True)
class View:
    """A camera as plain numbers: where it is, what it looks at, how wide it sees.

    Parameters
    ----------
    position, focal_point, up : (3,) ndarray
    view_angle : float, default: 30.0
        Vertical field of view in degrees (VTK's ``ViewAngle``).
    parallel_scale : float or None, default: None
        Half the visible height in world units for a parallel projection;
        ``None`` for perspective.
    window_center : (float, float), default: (0.0, 0.0)
        VTK's ``WindowCenter``: the view axis lands at ``-window_center``
        in the window's ``[-1, 1]`` coordinates (an off-centre projection).
    """

    position: np.ndarray
    focal_point: np.ndarray
    up: np.ndarray
    view_angle: float = 30.0
    parallel_scale: float | None = None
    window_center: tuple = (0.0, 0.0)

    @property
    def forward(self) -> np.ndarray:
        """Unit vector from the camera to the focal point."""
        f = self.focal_point - self.position
        return f / np.linalg.norm(f)

    def axes(self):
        """The screen's axes in world space.

        Returns
        -------
        right, up, forward : (3,) ndarray
            Unit vectors: to the right of the screen, up it, and into it.
        """
        forward = self.forward
        right = np.cross(forward, self.up)
        norm = np.linalg.norm(right)
        if norm < 1e-12:  # up parallel to the view: any perpendicular will do
            right = np.cross(forward, [1.0, 0.0, 0.0] if abs(forward[0]) < 0.9 else [0.0, 1.0, 0.0])
            norm = np.linalg.norm(right)
        right = right / norm
        return right, np.cross(right, forward), forward

    def depth(self, points) -> np.ndarray:
        """Distance of ``points`` in front of the camera along the view direction.

        Parameters
        ----------
        points : (..., 3) array_like
            World positions.

        Returns
        -------
        (...) ndarray
            Their depths (negative behind the camera).
        """
        return _dot3(np.asarray(points) - self.position, self.forward)

    def pixels_per_unit(self, points, height: int) -> np.ndarray:
        """Pixels per world unit at ``points`` (their depth), for an image ``height`` tall.

        Parameters
        ----------
        points : (..., 3) array_like
            World positions.
        height : int
            The picture's height in pixels.

        Returns
        -------
        (...) ndarray
            How many pixels one world unit spans at each point.
        """
        if self.parallel_scale is not None:
            return np.full(np.shape(points)[:-1], height / (2.0 * self.parallel_scale))
        depth = _dot3(np.asarray(points) - self.position, self.forward)
        depth = np.maximum(depth, 1e-6 * np.linalg.norm(self.focal_point - self.position))
        return height / (2.0 * depth * math.tan(math.radians(self.view_angle) / 2.0))

    def project(self, points, window_size) -> np.ndarray:
        """Where ``points`` land in a picture of ``window_size``.

        Parameters
        ----------
        points : (..., 3) array_like
            World positions.
        window_size : (int, int)
            The picture's width and height in pixels.

        Returns
        -------
        (..., 2) ndarray
            Pixel coordinates: x to the right, y up, the origin at the picture's centre.
        """
        right, up, _ = self.axes()
        relative = np.asarray(points) - self.position
        scale = self.pixels_per_unit(points, window_size[1])
        shift_x = -self.window_center[0] * window_size[0] / 2.0
        shift_y = -self.window_center[1] * window_size[1] / 2.0
        x = _dot3(relative, right) * scale + shift_x
        y = _dot3(relative, up) * scale + shift_y
        return np.stack([x, y], axis=-1)

    def camera_position(self):
        """The camera as pyvista's ``camera_position`` takes it.

        Returns
        -------
        list of tuple
            ``[position, focal_point, up]``, each three floats.
        """
        return [tuple(map(float, self.position)), tuple(map(float, self.focal_point)),
                tuple(map(float, self.up))]


def as_view(camera) -> View:
    """A :class:`View` from a ``pyvista.Camera``, a ``[position, focal, up]`` triple or a View.

    Parameters
    ----------
    camera : pyvista.Camera, View or [position, focal_point, up]
        The camera; a triple gets VTK's default 30 degree view angle.

    Returns
    -------
    View
        The camera as numbers (``camera`` itself when it is one).

    Examples
    --------
    >>> view = as_view([(0, 0, 10), (0, 0, 0), (0, 1, 0)])
    >>> view.forward
    array([ 0.,  0., -1.])
    """
    if isinstance(camera, View):
        return camera
    if hasattr(camera, "GetPosition") and hasattr(camera, "GetFocalPoint"):
        parallel = camera.GetParallelProjection()
        view = _checked_view(camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp(),
                             camera.GetViewAngle(), camera.GetParallelScale() if parallel else None)
        return dataclasses.replace(view, window_center=tuple(camera.GetWindowCenter()))
    if not isinstance(camera, (str, bytes)):
        try:
            position, focal_point, up = camera
        except (TypeError, ValueError):
            pass
        else:
            return _checked_view(position, focal_point, up, 30.0, None)
    raise TypeError("camera must be a pyvista.Camera, a View or [position, focal_point, up], "
                    f"got {camera!r}"[:200])


def _checked_view(position, focal_point, up, view_angle, parallel_scale) -> View:
    from .._checks import check_array

    position = check_array(position, "camera position", shape=(3,))
    focal_point = check_array(focal_point, "camera focal_point", shape=(3,))
    up = check_array(up, "camera up", shape=(3,))
    if np.linalg.norm(focal_point - position) == 0:
        raise ValueError(f"camera position must differ from its focal_point, got {tuple(position)}")
    if np.linalg.norm(up) == 0:
        raise ValueError("camera up must be a non-zero vector, got (0, 0, 0)")
    view_angle = check_float(view_angle, "camera view_angle", minimum=0.0, maximum=180.0,
                             strict_minimum=True, strict_maximum=True)
    if parallel_scale is not None:
        parallel_scale = check_float(parallel_scale, "camera parallel_scale", minimum=0.0,
                                     strict_minimum=True)
    return View(position, focal_point, up, view_angle, parallel_scale)


#: Smallest and largest picture width and height, in pixels. The largest is a poster's (a
#: 16384 x 16384 RGB picture is 768 MiB), not the OpenGL context's limit: off-screen pictures
#: above that are drawn in tiles and stitched (:func:`hairvtk.view.pictures.screenshot`).
WINDOW_LIMITS = (16, 16384)


def check_window_size(window_size, name: str = "window_size") -> tuple[int, int]:
    """A picture's size checked against :data:`WINDOW_LIMITS`.

    Parameters
    ----------
    window_size : (int, int)
        Width and height in pixels.
    name : str, default: "window_size"
        The parameter's name in the error.

    Returns
    -------
    (int, int)
        ``(width, height)`` as two integers.

    Raises
    ------
    TypeError, ValueError
        Naming ``name`` and the value, when it is not two integers within the limits.
    """
    try:
        width, height = window_size
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be (width, height), got {window_size!r}") from None
    low, high = WINDOW_LIMITS
    return (check_int(width, f"{name} width", minimum=low, maximum=high),
            check_int(height, f"{name} height", minimum=low, maximum=high))
