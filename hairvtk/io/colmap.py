"""Cameras in COLMAP's text format: ``cameras.txt``, ``images.txt`` and ``points3D.txt``.

COLMAP's conventions (its documentation, *Output Format*): a camera looks
down its ``+z`` axis with ``+x`` to the right and ``+y`` down the image; an
image's pose is the world-to-camera transform ``x_cam = R x_world + t``,
written as the unit quaternion ``QW QX QY QZ`` of ``R`` (Hamilton, scalar
first) and ``TX TY TZ``; pixel ``(0, 0)`` is the top-left corner of the
top-left pixel, whose centre is ``(0.5, 0.5)``. A ``PINHOLE`` camera's
parameters are ``fx fy cx cy``: a point projects to
``(fx x / z + cx, fy y / z + cy)``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import write_text_atomic


def rotation_to_quaternion(rotation) -> np.ndarray:
    """The unit quaternion ``(w, x, y, z)`` of a rotation matrix, ``w >= 0``.

    Shepperd's method (the largest of the four squared components first),
    vectorized over a stack of matrices.

    Parameters
    ----------
    rotation : (3, 3) or (n, 3, 3) array_like
        Proper rotations.

    Returns
    -------
    (4,) or (n, 4) float64 ndarray

    Examples
    --------
    >>> quarter = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # 90 degrees about z
    >>> np.round(rotation_to_quaternion(quarter), 6).tolist()
    [0.707107, 0.0, 0.0, 0.707107]
    """
    r = np.asarray(rotation, dtype=np.float64)
    single = r.ndim == 2
    r = r.reshape(-1, 3, 3)
    trace = np.trace(r, axis1=1, axis2=2)
    diagonal = np.diagonal(r, axis1=1, axis2=2)
    candidates = np.column_stack([trace, diagonal])  # 4w^2 - 1, 4x^2 - 1, ... up to a constant
    pick = np.argmax(candidates, axis=1)
    q = np.empty((len(r), 4))
    for k in range(4):  # the four cases of Shepperd's method, each vectorized
        rows = pick == k
        if not rows.any():
            continue
        m = r[rows]
        if k == 0:
            s = 2.0 * np.sqrt(1.0 + trace[rows])
            q[rows] = np.column_stack([0.25 * s, (m[:, 2, 1] - m[:, 1, 2]) / s,
                                       (m[:, 0, 2] - m[:, 2, 0]) / s,
                                       (m[:, 1, 0] - m[:, 0, 1]) / s])
        else:
            i = k - 1
            j, last = (i + 1) % 3, (i + 2) % 3
            s = 2.0 * np.sqrt(1.0 + m[:, i, i] - m[:, j, j] - m[:, last, last])
            part = np.empty((len(m), 4))
            part[:, 0] = (m[:, last, j] - m[:, j, last]) / s
            part[:, 1 + i] = 0.25 * s
            part[:, 1 + j] = (m[:, j, i] + m[:, i, j]) / s
            part[:, 1 + last] = (m[:, last, i] + m[:, i, last]) / s
            q[rows] = part
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1.0
    return q[0] if single else q


def quaternion_to_rotation(quaternion) -> np.ndarray:
    """The rotation matrix of a quaternion ``(w, x, y, z)`` (normalized first).

    Parameters
    ----------
    quaternion : (4,) or (n, 4) array_like

    Returns
    -------
    (3, 3) or (n, 3, 3) float64 ndarray

    Examples
    --------
    >>> quarter = quaternion_to_rotation([0.5 ** 0.5, 0, 0, 0.5 ** 0.5])  # 90 degrees about z
    >>> np.round(quarter, 6).tolist()[0] == [0, -1, 0]
    True
    """
    q = np.asarray(quaternion, dtype=np.float64)
    single = q.ndim == 1
    q = q.reshape(-1, 4)
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    r = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)
    return r[0] if single else r


def write_colmap_text(folder, *, width: int, height: int, intrinsics, rotations, translations,
                      names) -> list[Path]:
    """COLMAP's text model of one PINHOLE camera and its images, atomically, file by file.

    Parameters
    ----------
    folder : str or Path
        An existing folder (COLMAP's ``sparse/0``).
    width, height : int
        The images' size in pixels.
    intrinsics : (4,) array_like
        ``fx, fy, cx, cy`` in pixels.
    rotations : (n, 3, 3) array_like
        World-to-camera rotations (OpenCV axes: ``+x`` right, ``+y`` down, ``+z`` forward).
    translations : (n, 3) array_like
        World-to-camera translations.
    names : sequence of str
        The images' file names (relative to COLMAP's image folder).

    Returns
    -------
    list of Path
        ``cameras.txt``, ``images.txt`` and ``points3D.txt`` (no points: an empty model).
    """
    folder = Path(folder)
    rotations = np.asarray(rotations, dtype=np.float64).reshape(-1, 3, 3)
    translations = np.asarray(translations, dtype=np.float64).reshape(-1, 3)
    names = list(names)
    if not (len(rotations) == len(translations) == len(names)):
        raise ValueError(f"rotations, translations and names must be as many, got "
                         f"{len(rotations)}, {len(translations)}, {len(names)}")
    fx, fy, cx, cy = (float(v) for v in np.asarray(intrinsics, dtype=np.float64))
    cameras = ("# Camera list with one line of data per camera:\n"
               "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
               "# Number of cameras: 1\n"
               f"1 PINHOLE {int(width)} {int(height)} {fx!r} {fy!r} {cx!r} {cy!r}\n")
    quaternions = rotation_to_quaternion(rotations)
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)",
             f"# Number of images: {len(names)}, mean observations per image: 0"]
    for i, (q, t, name) in enumerate(zip(quaternions, translations, names), start=1):
        lines.append(f"{i} {' '.join(repr(float(v)) for v in q)} "
                     f"{' '.join(repr(float(v)) for v in t)} 1 {name}")
        lines.append("")  # no 2D points
    points = ("# 3D point list with one line of data per point:\n"
              "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
              "# Number of points: 0, mean track length: 0\n")
    return [write_text_atomic(folder / "cameras.txt", cameras),
            write_text_atomic(folder / "images.txt", "\n".join(lines) + "\n"),
            write_text_atomic(folder / "points3D.txt", points)]
