"""Cameras: the framing camera, orbits around it, and camera files.

Every picture starts from :func:`default_camera`, which frames the whole
groom (base included) from a view that suits its base (:data:`DEFAULT_VIEWS`),
with the groom's up axis pointing up on the screen (:func:`groom_up`: ``+y``,
which gravity pulls against, or the file's own up axis).
``camera=`` (Python) and ``--camera`` (command line) then take:

- ``None``: that framing camera;
- a name from :data:`VIEWS`: the groom framed from there;
- ``(azimuth, elevation, zoom)``: degrees, degrees and a factor around the
  framing camera (:func:`orbit`: azimuth about the view-up axis, elevation
  about the screen's horizontal, both through the focal point; zoom narrows
  the view angle as ``vtkCamera.Zoom`` does);
- a ``.json`` file with keys ``position``, ``focal_point``, ``view_up`` and
  ``view_angle`` (:func:`save_camera` writes one; ``s`` in the interactive
  window saves the current camera next to the screenshot);
- a ``pyvista.Camera``, a :class:`~hairvtk.mesh.camera.View`, or
  ``[position, focal_point, view_up]``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import os
from pathlib import Path

import numpy as np

from ..mesh.camera import View, as_view, check_window_size

#: Named view directions (towards the camera) and up vectors for ``camera=`` (in world
#: axes; the default view takes only the direction, and the groom's up, :func:`groom_up`).
VIEWS = {
    "iso": ((1.0, 1.0, 1.0), (0.0, 0.0, 1.0)),
    "xy": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "xz": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "yz": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    "front": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
    "three_quarter": ((1.0, 0.8, 1.0), (0.0, 1.0, 0.0)),
    "high": ((1.0, 1.0, 2.0), (0.0, 0.0, 1.0)),
    "tilted": ((0.0, 1.0, math.sqrt(2.0)), (0.0, 1.0, 0.0)),
}
#: Default view per base: the plane from a three-quarter view above; the torus (around z,
#: standing in the xy plane when y is up) from 55 degrees above its plane, on the side of +y,
#: so its hole shows through the hair and y stays up; anything else isometric.
DEFAULT_VIEWS = {"plane": "three_quarter", "torus": "tilted"}
#: Fraction of the window the framed groom fills.
FILL = 0.92
#: Keys of a camera file.
CAMERA_KEYS = ("position", "focal_point", "view_up", "view_angle")


def frame_view(points, direction, up, window_size, *, view_angle: float = 30.0,
               fill: float = FILL) -> View:
    """A perspective camera looking along ``-direction`` that fits ``points`` in the window.

    The camera distance is the smallest at which every point is inside the
    ``fill`` fraction of the view in both width and height; the focal point is
    then moved sideways so the points' projected extent is centred.

    Parameters
    ----------
    points : (n, 3) ndarray
    direction : (3,) array_like
        From the focal point towards the camera.
    up : (3,) array_like
    window_size : (int, int)
    view_angle : float, default: 30.0
        Vertical field of view in degrees.
    fill : float, default: :data:`FILL`
        Fraction of the window the points fill.

    Returns
    -------
    View
        Perspective (``parallel_scale`` None), centred on the points' projected extent.

    Examples
    --------
    >>> cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    >>> view = frame_view(cube, (0, 0, 1), (0, 1, 0), (400, 400))
    >>> np.round(view.focal_point, 6) + 0.0, round(float(view.position[2]), 2)
    (array([0., 0., 0.]), 5.06)
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    width, height = check_window_size(window_size)
    back = np.asarray(direction, dtype=float)
    back = back / np.linalg.norm(back)
    right = np.cross(-back, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, -back)
    tan_y = math.tan(math.radians(view_angle) / 2.0) * fill
    tan_x = tan_y * width / height
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    for _ in range(4):
        relative = points - center
        x, y, z = relative @ right, relative @ true_up, relative @ back
        distance = max(np.max(np.abs(x) / tan_x + z), np.max(np.abs(y) / tan_y + z), 1e-9)
        sx, sy = x / (distance - z), y / (distance - z)
        shift_x, shift_y = 0.5 * (sx.max() + sx.min()), 0.5 * (sy.max() + sy.min())
        if abs(shift_x) < 1e-6 * tan_x and abs(shift_y) < 1e-6 * tan_y:
            break
        center = center + distance * (shift_x * right + shift_y * true_up)
    relative = points - center
    x, y, z = relative @ right, relative @ true_up, relative @ back
    distance = max(np.max(np.abs(x) / tan_x + z), np.max(np.abs(y) / tan_y + z), 1e-9)
    return View(center + distance * back, center, true_up, view_angle, None)


def groom_up(groom) -> np.ndarray:
    """The groom's up axis: what its default view shows pointing up.

    Parameters
    ----------
    groom : hairvtk.Groom
        Its ``metadata["up_axis"]`` (a USD stage's) says which, if any.

    Returns
    -------
    (3,) float ndarray
        ``+y`` (every base grows its hair along it and gravity pulls along
        ``-y``), or ``+z`` for a file whose stage says Z is up: the axis
        :func:`hairvtk.groom.dynamics.default_gravity` pulls against.
    """
    from ..groom.dynamics.animation import up_axis

    return np.asarray(up_axis(groom), dtype=float)


def default_camera(groom, window_size, view: str | None = None, *,
                   left_margin: float = 0.0) -> View:
    """The camera that frames ``groom``, from ``view`` (default: :data:`DEFAULT_VIEWS`).

    The default view's direction is in the base's own frame (``shape.axes``:
    the identity for a grown groom's base, turned for one fitted under loaded
    hair), so a fitted plane is seen from three quarters above it; its up is
    the groom's up axis (:func:`groom_up`), which points straight up on the
    screen (the base's own up only when the view looks along that axis).

    ``left_margin`` is a fraction of the window's width kept free on the left
    (for the interactive window's controls): the groom is framed in the rest.

    Parameters
    ----------
    groom : hairvtk.Groom
        Framed by its spines (every ``n_strands // 20000``-th strand) and its base's points.
    window_size : (int, int)
    view : str, optional
        A key of :data:`VIEWS` (``"iso"``, ``"xy"``, ``"xz"``, ``"yz"``, ``"front"``,
        ``"three_quarter"``, ``"high"``, ``"tilted"``), in world axes. Default: the base kind's
        :data:`DEFAULT_VIEWS` entry (else ``"iso"``), in the base's own frame.
    left_margin : float, default: 0.0
        Fraction of the window's width kept free on the left.

    Returns
    -------
    View
        From :func:`frame_view`; with a margin, ``window_center`` is ``(-left_margin, 0)``.
    """
    own = view is None  # the base's own view, turned with a base fitted under loaded hair
    if own:
        view = DEFAULT_VIEWS.get(groom.base_kind, "iso")
    direction, up = VIEWS[view]
    if own and groom.shape is not None:
        axes = np.asarray(groom.shape.axes, dtype=float)
        direction, up = axes @ np.asarray(direction, float), axes @ np.asarray(up, float)
    if own:
        up = _up_across(groom_up(groom), direction, up)
    step = max(1, groom.n_strands // 20000)
    points = [groom.spines[::step].reshape(-1, 3)]
    if groom.shape is not None:
        points.append(np.asarray(groom.shape.points, dtype=float).reshape(-1, 3))
    points = np.concatenate(points)
    width, height = check_window_size(window_size)
    framed = frame_view(points, direction, up,
                        (max(16, round(width * (1.0 - left_margin))), height))
    if left_margin:
        framed = dataclasses.replace(framed, window_center=(-left_margin, 0.0))
    return framed


def _up_across(up, direction, fallback):
    """``up``, unless the view looks along it (within a degree): then ``fallback``."""
    up, direction = np.asarray(up, dtype=float), np.asarray(direction, dtype=float)
    sine = (np.linalg.norm(np.cross(up, direction))
            / (np.linalg.norm(up) * np.linalg.norm(direction)))
    return up if sine > math.sin(math.radians(1.0)) else np.asarray(fallback, dtype=float)


def _rotate(vectors, axis, degrees):
    """Rotate ``vectors`` (..., 3) about the unit ``axis`` by ``degrees`` (Rodrigues)."""
    angle = math.radians(degrees)
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    vectors = np.asarray(vectors, dtype=float)
    return (vectors * math.cos(angle) + np.cross(axis, vectors) * math.sin(angle)
            + np.outer(vectors @ axis, axis).reshape(vectors.shape) * (1.0 - math.cos(angle)))


def check_orbit(azimuth, elevation, zoom, name: str = "camera") -> tuple[float, float, float]:
    """``(azimuth, elevation, zoom)`` as floats: any azimuth, elevation in (-90, 90), zoom > 0.

    Parameters
    ----------
    azimuth, elevation : float
        Degrees.
    zoom : float
    name : str, default: "camera"
        Named by the errors (``"camera elevation must be < 90.0, got ..."``).

    Returns
    -------
    tuple of float
        ``(azimuth, elevation, zoom)``.

    Raises
    ------
    ValueError
        For a value out of range.
    TypeError
        For a value that is not a number.
    """
    from .._checks import check_float

    return (check_float(azimuth, f"{name} azimuth"),
            check_float(elevation, f"{name} elevation", minimum=-90.0, maximum=90.0,
                        strict_minimum=True, strict_maximum=True),
            check_float(zoom, f"{name} zoom", minimum=0.0, strict_minimum=True))


def orbit(view: View, azimuth: float = 0.0, elevation: float = 0.0, zoom: float = 1.0) -> View:
    """``view`` turned by ``azimuth`` and ``elevation`` degrees about its focal point, zoomed.

    Azimuth turns about the view-up axis, elevation about the screen's
    horizontal axis (up is turned with it); ``zoom`` divides the view angle
    (``vtkCamera.Zoom``), so ``zoom=2`` shows half the height.

    Parameters
    ----------
    view : hairvtk.mesh.camera.View
    azimuth : float, default: 0.0
        Degrees about the view-up axis.
    elevation : float, default: 0.0
        Degrees about the screen's horizontal axis, in (-90, 90).
    zoom : float, default: 1.0
        Divides the view angle (and a parallel scale); > 0.

    Returns
    -------
    hairvtk.mesh.camera.View
        The same focal point and ``window_center``; the view angle at most 179 degrees.

    Examples
    --------
    >>> start = View(np.array([0.0, 0.0, 10.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]))
    >>> turned = orbit(start, 90.0, 0.0, 2.0)
    >>> np.round(turned.position, 6) + 0.0, turned.view_angle
    (array([10.,  0.,  0.]), 15.0)
    """
    azimuth, elevation, zoom = check_orbit(azimuth, elevation, zoom)
    right, up, _ = view.axes()
    offset = view.position - view.focal_point
    offset = _rotate(offset, up, azimuth)
    right = _rotate(right, up, azimuth)
    offset = _rotate(offset, right, -elevation)
    new_up = _rotate(up, right, -elevation)
    angle = view.view_angle / zoom
    scale = None if view.parallel_scale is None else view.parallel_scale / zoom
    return View(view.focal_point + offset, np.asarray(view.focal_point, dtype=float), new_up,
                min(angle, 179.0), scale, view.window_center)


def load_camera(path) -> View:
    """A :class:`View` from a camera JSON file (keys :data:`CAMERA_KEYS`).

    ``view_angle`` defaults to 30; ``parallel_scale`` and ``window_center`` may be given too.

    Parameters
    ----------
    path : str or Path
        A file such as :func:`save_camera` writes.

    Returns
    -------
    hairvtk.mesh.camera.View

    Raises
    ------
    ValueError
        A file that cannot be read, is not a JSON object, lacks a key, has an unknown one
        or a bad value; the message names the file and the key.
    """
    from .._checks import check_array, check_float

    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise ValueError(f"camera file cannot be read: {str(path)!r} ({error.strerror or error})") \
            from None
    except ValueError as error:
        raise ValueError(f"camera file is not JSON: {str(path)!r} ({error})") from None
    if not isinstance(data, dict):
        raise ValueError(f"camera file must hold a JSON object with keys {', '.join(CAMERA_KEYS)}, "
                         f"got {type(data).__name__} in {str(path)!r}")
    missing = [key for key in CAMERA_KEYS[:3] if key not in data]
    if missing:
        raise ValueError(f"camera file {str(path)!r} has no {missing[0]!r} (keys: "
                         f"{', '.join(CAMERA_KEYS)})")
    unknown = sorted(set(data) - set(CAMERA_KEYS) - {"parallel_scale", "window_center"})
    if unknown:
        raise ValueError(f"camera file {str(path)!r} has an unknown key {unknown[0]!r} (keys: "
                         f"{', '.join(CAMERA_KEYS)})")
    try:
        vectors = [check_array(data[key], f"camera {key}", shape=(3,)) for key in CAMERA_KEYS[:3]]
        angle = check_float(data.get("view_angle", 30.0), "camera view_angle", minimum=0.0,
                            maximum=180.0, strict_minimum=True, strict_maximum=True)
        view = as_view(vectors)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{error} in {str(path)!r}") from None
    scale = data.get("parallel_scale")
    if scale is not None:
        scale = check_float(scale, "camera parallel_scale", minimum=0.0, strict_minimum=True)
    center = data.get("window_center", (0.0, 0.0))
    center = tuple(float(c) for c in check_array(center, "camera window_center", shape=(2,)))
    return dataclasses.replace(view, view_angle=angle, parallel_scale=scale, window_center=center)


def camera_dict(camera) -> dict:
    """A camera (``pyvista.Camera``, View, ...) as the JSON-ready dictionary of a camera file.

    Parameters
    ----------
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, view_up]
        Anything :func:`hairvtk.mesh.camera.as_view` reads.

    Returns
    -------
    dict
        ``position``, ``focal_point``, ``view_up`` (lists of 3 floats) and ``view_angle``;
        ``parallel_scale`` and ``window_center`` when set.
    """
    view = as_view(camera)
    data = {"position": [float(x) for x in view.position],
            "focal_point": [float(x) for x in view.focal_point],
            "view_up": [float(x) for x in view.up], "view_angle": float(view.view_angle)}
    if view.parallel_scale is not None:
        data["parallel_scale"] = float(view.parallel_scale)
    if any(view.window_center):
        data["window_center"] = [float(c) for c in view.window_center]
    return data


def save_camera(camera, path) -> Path:
    """Write ``camera`` as a camera JSON file, atomically; returns the path.

    Parameters
    ----------
    camera : pyvista.Camera, hairvtk.mesh.camera.View or [position, focal_point, view_up]
        As for :func:`camera_dict`.
    path : str or Path
        A ``.json`` file.

    Returns
    -------
    Path
        ``path``, written (:func:`load_camera` reads it back).
    """
    from ..io import check_output_path, write_text_atomic

    path = check_output_path(path, suffixes={".json"}, name="camera file")
    write_text_atomic(path, json.dumps(camera_dict(camera), indent=2) + "\n")
    return path


def _is_orbit(camera) -> bool:
    if isinstance(camera, (str, bytes, os.PathLike)) or not hasattr(camera, "__len__"):
        return False
    return len(camera) == 3 and all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                                    for v in camera)


def check_camera(camera):
    """Validate a ``camera=`` value without a groom (files read, orbits checked); returns it.

    File names become :class:`View`, orbits a tuple of floats; names, views
    and pyvista cameras are returned as they are (checked when used).

    Parameters
    ----------
    camera : None, str, Path, (float, float, float), pyvista.Camera or View
        Any ``camera=`` of the module text.

    Returns
    -------
    None, str, tuple of float, pyvista.Camera or hairvtk.mesh.camera.View

    Raises
    ------
    ValueError
        For an unknown view name, a bad camera file or an orbit out of range.
    TypeError
        For anything else that is not a camera.
    """
    if camera is None or isinstance(camera, View) or hasattr(camera, "GetPosition"):
        return camera
    if isinstance(camera, os.PathLike) or (isinstance(camera, str)
                                           and camera.lower().endswith(".json")):
        return load_camera(camera)
    if isinstance(camera, str):
        if camera not in VIEWS:
            raise ValueError(f"camera must be one of {', '.join(map(repr, VIEWS))}, a camera "
                             f".json file, (azimuth, elevation, zoom), a pyvista.Camera or "
                             f"[position, focal_point, view_up], got {camera!r}")
        return camera
    if _is_orbit(camera):
        return check_orbit(*camera)
    return as_view(camera)


def resolve_camera(groom, camera, window_size) -> View:
    """The :class:`View` for ``camera=`` (see the module text) on ``groom`` at ``window_size``.

    Parameters
    ----------
    groom : hairvtk.Groom
        Framed by a name, an orbit or None (:func:`default_camera`).
    camera : None, str, Path, (float, float, float), pyvista.Camera or View
        As for :func:`check_camera`.
    window_size : (int, int)

    Returns
    -------
    hairvtk.mesh.camera.View
    """
    camera = check_camera(camera)
    if camera is None or isinstance(camera, str):
        return default_camera(groom, window_size, camera)
    if isinstance(camera, tuple) and _is_orbit(camera):
        return orbit(default_camera(groom, window_size), *camera)
    return as_view(camera)
