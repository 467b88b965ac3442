"""Datasets for strand reconstruction (``hairvtk dataset``).

Views of a groom with COLMAP cameras, masks, depth and orientation maps.

Multi-view strand reconstruction (NeuralHaircut, GaussianHaircut, Hair-GS) trains on images
with known cameras, hair masks and 2D orientation maps. :func:`write_dataset` makes them
from a groom whose strands are known, so a method's result can be measured against them
(:func:`hairvtk.stats.precision_recall`). The folder it writes::

    images/000.png        the colour image (hairvtk's hair shading, anti-aliased)
    masks/000.png         the hair mask: 255 where hair is seen, else 0 (8-bit grey)
    depth/000.npy         camera depth (along +z) of what is seen, float32; 0 where nothing
      or depth/000.png    the same as 16-bit grey: depth = value * depth_scale (dataset.json)
    orientation/000.png   each hair pixel's 2D strand direction, 8-bit grey (below)
    sparse/0/cameras.txt  COLMAP's text model: one PINHOLE camera,
    sparse/0/images.txt   a pose per image,
    sparse/0/points3D.txt and no points
    groom.data, groom.npz the strands' centrelines, in the cameras' units
    dataset.json          the views, the camera, the encodings, the groom

**Cameras.** ``n_views`` directions drawn uniformly on the sphere with the generator of
``seed`` (:func:`sphere_views`), each looking at the centre of the groom's bounding box
from the distance at which its bounding sphere fits the view; up is ``+y`` (``+z`` for a
view along ``y``). :func:`pinhole` turns a view into COLMAP's camera (``K``, ``R``, ``t``:
OpenCV axes, pixel centres at half-integers) exactly as VTK projects it.

**Pictures.** The colour image is the scene's own picture (``lod="auto"``, SSAA). The other
three come from one more render, :data:`CODE_SCALE` times as large each way, of the hair
(its ``auto`` level of detail for those finer pixels) without lighting or anti-aliasing, the
base in black on a black background, every point coloured by its strand direction in the
image (:func:`image_angles`, encoded by :func:`angle_colors`), and from VTK's z-buffer of
it turned into camera depth (:func:`zbuffer_depth`); :func:`reduce_code` makes each
pixel's mask, angle and depth of its samples. The tubes are drawn with at least
:data:`SAMPLES_PER_EDGE` centreline samples per edge of their control polygons
(:func:`dataset_groom`), so the colours follow the tangents closely.

**Orientation.** As NeuralHaircut's ``orientation_maps`` (which it computes with 180 Gabor
filters): the angle ``theta`` in ``[0, pi)`` with the strand's direction in pixels (``x``
right, ``y`` down) along ``(sin theta, cos theta)``, so 0 is vertical and ``pi / 2``
horizontal; stored as ``round(theta / pi * 180) mod 180``, so ``theta = value / 180 * pi``;
0 off the hair (the mask tells).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from .._checks import check_choice, check_int
from ..mesh.camera import View, check_window_size
from .options import DATASET_WINDOW, DEPTH_FORMATS, MAX_DATASET_SIDE, MAX_VIEWS

#: Vertical field of view of the cameras, in degrees.
VIEW_ANGLE = 30.0
#: The groom's bounding sphere fills this fraction of the narrower half field of view.
FILL = 0.95
#: Orientation bins over ``[0, pi)`` (NeuralHaircut's ``orient_num_bins``).
ORIENTATION_BINS = 180
#: Centreline samples per edge of a strand's control polygon (or per interval between the
#: points a file's centreline passes through) that the dataset's tubes are drawn with, at
#: least: the paper's Figure 13 (11 control points) at its 20 samples drew 86 % of the hair
#: pixels' orientations within 10 degrees, at 41 (4 per edge) 96 %, at 81 no more.
SAMPLES_PER_EDGE = 4
#: The most centreline samples a dataset's strand is drawn with.
MAX_SAMPLES_ALONG = 200
#: The mask, orientation and depth are rendered this many times finer (each way) than the
#: images, then reduced (:func:`reduce_code`): a strand thinner than a pixel marks the pixels
#: it crosses.
CODE_SCALE = 2


# ---------------------------------------------------------------- cameras (numpy)


def sphere_views(center, radius: float, n_views: int, *, rng, window_size,
                 view_angle: float = VIEW_ANGLE, fill: float = FILL) -> list[View]:
    """``n_views`` cameras on a sphere around ``center``, looking at it.

    Their directions are drawn by ``rng``.

    Parameters
    ----------
    center : (3,) array_like
        What every camera looks at.
    radius : float
        Radius of a sphere about ``center`` holding what is seen (> 0).
    n_views : int
    rng : numpy.random.Generator
        Draws the directions, uniform on the sphere (normalized normal draws).
    window_size : (int, int)
    view_angle : float, default: VIEW_ANGLE
        Vertical field of view in degrees.
    fill : float, default: FILL
        Fraction of the narrower half field of view the sphere's outline fills.

    Returns
    -------
    list of hairvtk.mesh.camera.View
        All at the same distance, up ``+y`` (``+z`` when a view is within about 8
        degrees of ``y``).

    Examples
    --------
    >>> views = sphere_views([0, 0, 0], 1.0, 3, rng=np.random.default_rng(0), window_size=(64, 64))
    >>> [round(float(np.linalg.norm(v.position)), 3) for v in views]
    [4.063, 4.063, 4.063]
    """
    center = np.asarray(center, dtype=np.float64)
    width, height = check_window_size(window_size)
    half = math.radians(view_angle) / 2.0
    narrower = min(half, math.atan(math.tan(half) * width / height))
    distance = float(radius) / math.sin(fill * narrower)
    directions = rng.normal(size=(int(n_views), 3))
    directions /= np.maximum(np.linalg.norm(directions, axis=1, keepdims=True), 1e-300)
    views = []
    for direction in directions:  # one small View per camera
        up = np.array([0.0, 1.0, 0.0]) if abs(direction[1]) < 0.99 else np.array([0.0, 0.0, 1.0])
        views.append(View(center + distance * direction, center.copy(), up, float(view_angle)))
    return views


def pinhole(view: View, window_size) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """COLMAP's (and OpenCV's) camera of a perspective :class:`~hairvtk.mesh.camera.View`.

    Parameters
    ----------
    view : hairvtk.mesh.camera.View
        Perspective, centred (``window_center`` (0, 0)).
    window_size : (int, int)

    Returns
    -------
    K : (3, 3) ndarray
        ``[[f, 0, W/2], [0, f, H/2], [0, 0, 1]]``, ``f = (H / 2) / tan(view_angle / 2)``.
    R : (3, 3) ndarray
        World to camera: rows the camera's ``+x`` (right), ``+y`` (down the image) and
        ``+z`` (forward) in world coordinates.
    t : (3,) ndarray
        ``-R @ position``.

    Examples
    --------
    >>> view = View(np.array([0, 0, 10.0]), np.zeros(3), np.array([0, 1.0, 0]), 90.0)
    >>> K, R, t = pinhole(view, (200, 100))
    >>> np.round(K, 9).tolist(), np.round(R, 9).tolist()[1] == [0, -1, 0], np.round(t, 9).tolist()
    ([[50.0, 0.0, 100.0], [0.0, 50.0, 50.0], [0.0, 0.0, 1.0]], True, [0.0, 0.0, 10.0])
    """
    if view.parallel_scale is not None or tuple(view.window_center) != (0.0, 0.0):
        raise ValueError("pinhole needs a centred perspective view (no parallel_scale, "
                         f"window_center (0, 0)), got {view!r}"[:200])
    width, height = check_window_size(window_size)
    right, up, forward = view.axes()
    rotation = np.stack([right, -up, forward])
    focal = (height / 2.0) / math.tan(math.radians(view.view_angle) / 2.0)
    intrinsics = np.array([[focal, 0.0, width / 2.0], [0.0, focal, height / 2.0], [0.0, 0.0, 1.0]])
    return intrinsics, rotation, -rotation @ np.asarray(view.position, dtype=np.float64)


def project(points, intrinsics, rotation, translation) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates and camera depth of ``points`` through a pinhole camera.

    Parameters
    ----------
    points : (..., 3) array_like
    intrinsics, rotation, translation
        As :func:`pinhole` returns them.

    Returns
    -------
    pixels : (..., 2) float64 ndarray
        ``(x, y)``: ``x`` right, ``y`` down, ``(0, 0)`` the image's top-left corner.
    depth : (...,) float64 ndarray
        Along the camera's ``+z``.
    """
    camera = np.asarray(points, dtype=np.float64) @ np.asarray(rotation).T + translation
    depth = camera[..., 2]
    k = np.asarray(intrinsics)
    pixels = np.stack([k[0, 0] * camera[..., 0] / depth + k[0, 2],
                       k[1, 1] * camera[..., 1] / depth + k[1, 2]], axis=-1)
    return pixels, depth


def image_angles(points, tangents, intrinsics, rotation, translation) -> np.ndarray:
    """The image direction of ``tangents`` at ``points``, as NeuralHaircut's orientation angle.

    The derivative of the projection at each point, applied to its tangent, gives
    the strand's direction in pixels ``(dx, dy)`` (``y`` down); the angle is
    ``atan2(dx, dy)`` folded into ``[0, pi)``: the direction is ``(sin, cos)`` of it.

    Parameters
    ----------
    points, tangents : (n, 3) array_like
    intrinsics, rotation, translation
        As :func:`pinhole` returns them.

    Returns
    -------
    (n,) float64 ndarray
        In ``[0, pi)``.
    """
    rotation = np.asarray(rotation, dtype=np.float64)
    camera = np.asarray(points, dtype=np.float64) @ rotation.T + translation
    along = np.asarray(tangents, dtype=np.float64) @ rotation.T
    x, y, z = camera[:, 0], camera[:, 1], camera[:, 2]
    dx = intrinsics[0][0] * (along[:, 0] * z - x * along[:, 2])  # both over z^2: dropped
    dy = intrinsics[1][1] * (along[:, 1] * z - y * along[:, 2])
    return np.mod(np.arctan2(dx, dy), np.pi)


def angle_colors(angles) -> np.ndarray:
    """Colours ``(n, 3)`` uint8 that encode angles in ``[0, pi)`` for rendering.

    Red and green are ``cos 2 theta`` and ``sin 2 theta`` around 128 (the doubled angle
    has no seam, so colours interpolated between close angles decode between them),
    blue is 255: hair (the base and the background are black).

    Parameters
    ----------
    angles : (n,) array_like

    Returns
    -------
    (n, 3) uint8 ndarray
    """
    doubled = 2.0 * np.asarray(angles, dtype=np.float64)
    colors = np.empty((len(doubled), 3), dtype=np.uint8)
    colors[:, 0] = np.rint(127.5 + 127.0 * np.cos(doubled))
    colors[:, 1] = np.rint(127.5 + 127.0 * np.sin(doubled))
    colors[:, 2] = 255
    return colors


def decode_angles(image) -> tuple[np.ndarray, np.ndarray]:
    """The hair mask and angles of an image rendered with :func:`angle_colors`.

    Parameters
    ----------
    image : (h, w, 3) uint8 array_like

    Returns
    -------
    mask : (h, w) bool ndarray
        Where blue is over half: hair.
    angles : (h, w) float64 ndarray
        In ``[0, pi)`` (meaningless off the mask).
    """
    image = np.asarray(image)
    mask = image[..., 2] > 127
    cos = image[..., 0].astype(np.float64) - 127.5
    sin = image[..., 1].astype(np.float64) - 127.5
    return mask, np.mod(np.arctan2(sin, cos) / 2.0, np.pi)


def reduce_code(image, depth, scale: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mask, angles and depth of each pixel from a code render ``scale`` times as fine.

    A pixel is hair when any of its ``scale x scale`` samples is (so a strand thinner than
    a pixel still marks the pixels it crosses); its angle and depth are those of its hair
    sample nearest the camera. Elsewhere its depth is the mean of its samples that see
    something (the base): on a smooth surface, the depth at the pixel's centre.

    Parameters
    ----------
    image : (scale * h, scale * w, 3) uint8 array_like
        Rendered with :func:`angle_colors` on black.
    depth : (scale * h, scale * w) array_like
        Camera depth, NaN where nothing was drawn.
    scale : int

    Returns
    -------
    mask : (h, w) bool ndarray
    angles : (h, w) float64 ndarray
        In ``[0, pi)`` (0 off the mask).
    depth : (h, w) float64 ndarray
        0 where nothing is seen.

    Examples
    --------
    >>> image = np.zeros((4, 4, 3), np.uint8); image[0, 1] = angle_colors([np.pi / 2])[0]
    >>> depth = np.full((4, 4), np.nan); depth[0, 1] = 2.0; depth[3, 3] = 5.0
    >>> mask, angles, d = reduce_code(image, depth, 2)
    >>> mask.tolist(), round(float(angles[0, 0]), 2), d.tolist()
    ([[True, False], [False, False]], 1.57, [[2.0, 0.0], [0.0, 5.0]])
    """
    image = np.asarray(image)
    h, w = image.shape[0] // scale, image.shape[1] // scale

    def blocks(values):  # (h, w, scale * scale, ...): each pixel's samples
        values = values.reshape(h, scale, w, scale, *values.shape[2:])
        return values.swapaxes(1, 2).reshape(h, w, scale * scale, *values.shape[4:])

    depth = blocks(np.asarray(depth, dtype=np.float32))
    hair = blocks(image[..., 2] > 127)
    seen = np.isfinite(depth)
    mask = hair.any(axis=2)
    front = np.argmin(np.where(hair & seen, depth, np.inf), axis=2)[..., None]
    chosen = np.take_along_axis(blocks(image), front[..., None], axis=2)[:, :, 0]
    _, angles = decode_angles(chosen)  # only the samples kept
    hair_depth = np.take_along_axis(depth, front, axis=2)[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(seen, depth, 0.0).sum(axis=2, dtype=np.float64) / seen.sum(axis=2)
    out = np.where(mask, hair_depth, mean)
    return mask, np.where(mask, angles, 0.0), np.where(np.isfinite(out), out, 0.0)


def zbuffer_depth(plotter) -> np.ndarray:
    """Camera depth ``(h, w)`` of what ``plotter`` drew last, top row first, NaN where nothing.

    VTK's z-buffer (in ``[0, 1]``, the perspective depth between the camera's clipping
    planes ``n`` and ``f``) turned into the distance along the view direction,
    ``2 n f / (f + n - (2 z - 1)(f - n))``, as ``pyvista.Plotter.get_image_depth`` does.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Rendered, perspective, its clipping range that of the render.

    Returns
    -------
    (h, w) float32 ndarray
    """
    from ..mesh._vtk import vtk_to_numpy, vtkFloatArray

    width, height = plotter.render_window.GetSize()
    buffer = vtkFloatArray()
    plotter.render_window.GetZbufferData(0, 0, width - 1, height - 1, buffer)
    z = vtk_to_numpy(buffer).reshape(height, width)[::-1]
    near, far = plotter.camera.clipping_range
    depth = (2.0 * near * far) / ((far + near) - (2.0 * z - 1.0) * (far - near))
    return np.where(z < 1.0, depth, np.nan).astype(np.float32)


def orientation_image(angles, mask) -> np.ndarray:
    """Angles as NeuralHaircut's orientation map.

    ``round(theta / pi * 180) mod 180``, 0 off ``mask``.

    Parameters
    ----------
    angles : (h, w) array_like
        In ``[0, pi)``.
    mask : (h, w) bool array_like

    Returns
    -------
    (h, w) uint8 ndarray
    """
    bins = np.mod(np.rint(np.asarray(angles) / np.pi * ORIENTATION_BINS), ORIENTATION_BINS)
    return np.where(mask, bins, 0).astype(np.uint8)


def dataset_groom(groom):
    """``groom`` drawn with :data:`SAMPLES_PER_EDGE` centreline samples per edge at least.

    The orientation map follows the tubes' tangents sample by sample, so it is as true
    as the sampling is fine: ``samples_along`` is raised to ``SAMPLES_PER_EDGE * (k - 1)
    + 1`` for the longest strand's ``k`` points (at most :data:`MAX_SAMPLES_ALONG`); the
    strands, base and everything else are the same.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    hairvtk.Groom
        ``groom`` itself when its sampling is fine enough already.
    """
    from ..groom.model import Groom

    longest = int(np.max(groom.strands.counts, initial=2))
    wanted = min(max(SAMPLES_PER_EDGE * (longest - 1) + 1, 2), MAX_SAMPLES_ALONG)
    if groom.samples_along >= wanted:
        return groom
    return Groom(groom.strands, through_points=groom.through_points, base=groom.shape,
                 params=groom.params, samples_along=wanted, samples_around=groom.samples_around,
                 rings=groom.rings, metadata=groom.metadata)


def _bounds_sphere(groom, base) -> tuple[np.ndarray, float]:
    """The centre of the bounding box of the hair (and base) and the radius about it holding all."""
    spines = np.asarray(groom.spines, dtype=np.float64).reshape(-1, 3)
    clouds = [spines] + ([np.asarray(base.points, dtype=np.float64)] if base is not None else [])
    everything = np.concatenate(clouds) if any(len(c) for c in clouds) else np.zeros((1, 3))
    center = (everything.min(axis=0) + everything.max(axis=0)) / 2.0
    reach = float(np.sqrt(((everything - center) ** 2).sum(axis=1)).max())
    thickest = float(np.max(groom.spine_radius, initial=0.0))
    return center, max(reach + thickest, 1e-6)


# ---------------------------------------------------------------- the dataset


def check_dataset_options(*, n_views, window_size, seed, depth_format) -> dict:
    """The options of :func:`write_dataset`, validated (errors name the option and the value).

    Parameters
    ----------
    n_views, window_size, seed, depth_format
        As :func:`write_dataset` takes them.

    Returns
    -------
    dict
        ``n_views``, ``window_size``, ``seed`` and ``depth_format``, checked.
    """
    size = check_window_size(window_size)
    if max(size) > MAX_DATASET_SIDE:
        raise ValueError(f"window_size must be at most {MAX_DATASET_SIDE} x {MAX_DATASET_SIDE} "
                         f"for a dataset (its code render is {CODE_SCALE} times as large), got "
                         f"{size[0]} x {size[1]}")
    return {"n_views": check_int(n_views, "views", minimum=1, maximum=MAX_VIEWS),
            "window_size": size,
            "seed": check_int(seed, "seed", minimum=0, maximum=2**63 - 1),
            "depth_format": check_choice(depth_format, "depth_format", DEPTH_FORMATS)}


def check_dataset_folder(folder, name: str = "folder") -> Path:
    """``folder`` as a folder :func:`write_dataset` can make: new or empty, its parent writable.

    Parameters
    ----------
    folder : str or Path
    name : str, default: "folder"
        What the messages call it (``-o`` on the command line).

    Returns
    -------
    Path

    Raises
    ------
    hairvtk.io.OutputError
        Naming ``name`` and the folder.
    """
    import os

    from ..io.atomic import OutputError

    if not isinstance(folder, (str, os.PathLike)) or not str(folder):
        raise OutputError(f"{name} must be a folder path, got {folder!r}")
    folder = Path(folder)
    parent = folder.parent if str(folder.parent) else Path(".")
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{name} is a file, not a folder: {str(folder)!r}")
    if folder.is_dir() and any(folder.iterdir()):
        raise OutputError(f"{name} must be a new or empty folder, got {str(folder)!r} (not empty)")
    if not parent.is_dir():
        raise OutputError(f"{name}'s parent folder does not exist: {str(parent)!r}")
    if not os.access(parent, os.W_OK):
        raise OutputError(f"{name}'s parent folder is not writable: {str(parent)!r}")
    return folder


def write_dataset(groom, folder, *, n_views: int, window_size=DATASET_WINDOW, seed: int = 0,
                  depth_format: str = "npy", look=None, progress: bool | None = None) -> dict:
    """Render ``n_views`` views of ``groom`` into ``folder`` as a reconstruction dataset.

    See the module's notes for what is written. The folder appears whole when
    everything is written (made beside it, then renamed): an error or Ctrl-C
    leaves nothing.

    Parameters
    ----------
    groom : hairvtk.Groom
    folder : str or Path
        The folder to make: it must not exist, or be empty.
    n_views : int
        Cameras, from 1 to :data:`MAX_VIEWS`.
    window_size : (int, int), default: DATASET_WINDOW
    seed : int, default: 0
        Seeds the camera directions: the same seed, the same cameras.
    depth_format : {"npy", "png"}, default: "npy"
        float32 ``.npy``, or 16-bit PNG (``depth = value * depth_scale``, the
        scale in ``dataset.json`` and in each PNG's text ``hairvtk:depth_scale``).
    look : hairvtk.view.look.Look, optional
        The colour images' look (default: hairvtk's).
    progress : bool, optional
        A tqdm bar over the views on stderr (default: when stderr is a terminal).

    Returns
    -------
    dict
        What ``dataset.json`` holds.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hairvtk import grow
    >>> folder = pathlib.Path(tempfile.mkdtemp()) / "views"
    >>> manifest = write_dataset(grow(clusters=2, strands_per_cluster=3, parts=3), folder,
    ...                          n_views=2, window_size=(64, 48), progress=False)
    >>> sorted(p.name for p in (folder / "sparse" / "0").iterdir())
    ['cameras.txt', 'images.txt', 'points3D.txt']
    """
    from ..groom.model import Groom
    from ..io.atomic import atomic_folder, save_png, write_bytes_atomic
    from ..io.colmap import write_colmap_text

    if not isinstance(groom, Groom):
        raise TypeError(f"groom must be a hairvtk.Groom (from hairvtk.grow), got "
                        f"{type(groom).__name__}")
    options = check_dataset_options(n_views=n_views, window_size=window_size, seed=seed,
                                    depth_format=depth_format)
    n_views, size, seed = options["n_views"], options["window_size"], options["seed"]
    folder = check_dataset_folder(folder)
    groom = dataset_groom(groom)
    if progress is None:
        progress = sys.stderr.isatty()
    base = groom.base
    center, radius = _bounds_sphere(groom, base)
    views = sphere_views(center, radius, n_views, rng=np.random.default_rng(seed), window_size=size)
    cameras = [pinhole(view, size) for view in views]
    distance = float(np.linalg.norm(views[0].position - center))
    depth_scale = (distance + radius) / 65535.0  # the farthest thing seen, in 16 bits
    width = max(3, len(str(n_views - 1)))
    names = [f"{i:0{width}d}" for i in range(n_views)]
    with atomic_folder(folder) as out:
        for sub in ("images", "masks", "depth", "orientation", "sparse/0"):
            (out / sub).mkdir(parents=True)
        renders = _Renders(groom, base, size, look, views[0])
        try:
            from tqdm import tqdm

            bar = tqdm(total=n_views, desc="views", unit="view", file=sys.stderr,
                       disable=not progress, dynamic_ncols=True)
            with bar:
                for name, view, camera in zip(names, views, cameras):
                    color, mask, angles, depth = renders.view(view, camera)
                    save_png(out / "images" / f"{name}.png", color)
                    save_png(out / "masks" / f"{name}.png", np.where(mask, 255, 0).astype(np.uint8))
                    save_png(out / "orientation" / f"{name}.png", orientation_image(angles, mask))
                    if options["depth_format"] == "npy":
                        import io

                        buffer = io.BytesIO()
                        np.save(buffer, depth.astype(np.float32))
                        write_bytes_atomic(out / "depth" / f"{name}.npy", buffer.getvalue())
                    else:
                        counts = np.clip(np.rint(depth / depth_scale), 0, 65535).astype(np.uint16)
                        save_png(out / "depth" / f"{name}.png", counts,
                                 metadata={"hairvtk:depth_scale": repr(depth_scale)})
                    bar.update(1)
        finally:
            renders.close()
        intrinsics = cameras[0][0]
        write_colmap_text(out / "sparse" / "0", width=size[0], height=size[1],
                          intrinsics=(intrinsics[0, 0], intrinsics[1, 1], intrinsics[0, 2],
                                      intrinsics[1, 2]),
                          rotations=[c[1] for c in cameras], translations=[c[2] for c in cameras],
                          names=[f"{name}.png" for name in names])
        _write_groom(groom, out)
        manifest = _manifest(groom, options, names, views, intrinsics, center, radius, distance,
                             depth_scale)
        write_bytes_atomic(out / "dataset.json", (json.dumps(manifest, indent=2) + "\n").encode())
    return manifest


def _write_groom(groom, out: Path) -> None:
    """The centrelines the tubes are swept along (``spines``), their radius and clusters."""
    from ..io.convert import save_curves
    from ..io.load import HairArrays

    spines = np.asarray(groom.spines, dtype=np.float32)
    n, m = spines.shape[:2]
    counts = np.full(n, m, dtype=np.int64)
    radius = np.asarray(groom.spine_radius, dtype=np.float64).reshape(-1)
    curve_data = {"cluster_id": np.asarray(groom.cluster_ids)}
    hair = HairArrays(spines.reshape(-1, 3), counts, radius, {}, curve_data, {})
    save_curves(hair, out / "groom.data")
    save_curves(hair, out / "groom.npz")


def _manifest(groom, options, names, views, intrinsics, center, radius, distance, depth_scale):
    depth = {"format": options["depth_format"], "units": "the groom's",
             "along": "the camera's +z (COLMAP's)", "nothing_seen": 0.0}
    if options["depth_format"] == "png":
        depth["scale"] = depth_scale
        depth["decode"] = "depth = value * scale"
    units = groom.metadata.get("meters_per_unit")
    if units is None and groom.params is not None:
        units = 0.01  # grown hair is in centimetres (the USD export's metersPerUnit)
    return {
        "format": "hairvtk dataset 1",
        "views": options["n_views"],
        "window_size": list(options["window_size"]),
        "seed": options["seed"],
        "camera": {"model": "PINHOLE", "fx": float(intrinsics[0, 0]), "fy": float(intrinsics[1, 1]),
                   "cx": float(intrinsics[0, 2]), "cy": float(intrinsics[1, 2]),
                   "view_angle": views[0].view_angle, "center": center.tolist(),
                   "distance": distance, "bounding_radius": radius},
        "images": [f"{name}.png" for name in names],
        "depth": depth,
        "orientation": {"bins": ORIENTATION_BINS, "decode": "theta = value / 180 * pi",
                        "direction": "(sin theta, cos theta) in pixels, x right, y down",
                        "as": "NeuralHaircut's orientation_maps", "off_hair": 0},
        "mask": {"hair": 255, "else": 0},
        "groom": {"files": ["groom.data", "groom.npz"], "points": "the tubes' centrelines",
                  "n_strands": int(groom.n_strands), "points_per_strand": int(groom.samples_along),
                  "meters_per_unit": units, "describe": json.loads(groom.describe())},
        "colmap": "sparse/0",
    }


class _Renders:
    """The two plotters of a dataset: the scene's colour picture and the code pass.

    The code pass is :data:`CODE_SCALE` times the size, reduced by :func:`reduce_code`.
    """

    def __init__(self, groom, base, size, look, first):
        from .pictures import new_plotter
        from .scene import Scene
        from .scene_view import SceneView

        self.color = self.code = None
        self.scene = Scene(groom, lod="auto", window_size=size, look=look, camera=first)
        self.drawn = first  # the scene's plotter starts drawn for the first view
        self.code_size = (CODE_SCALE * size[0], CODE_SCALE * size[1])
        try:
            self.color = SceneView.open(self.scene, off_screen=True, anti_aliasing=True)
            self.code = new_plotter(off_screen=True, window_size=self.code_size)
            self.code.render_window.SetMultiSamples(0)
            self.code.disable_anti_aliasing()
            self.code.set_background("black")
            if base is not None:
                self.code.add_mesh(base, color="black", lighting=False, name="base",
                                   reset_camera=False, render=False)
        except BaseException:
            self.close()
            raise

    def view(self, view, camera):
        """Colour image, mask, angles and depth ``(h, w)`` (0 where nothing is seen)."""
        from ..mesh.lod import level_of_detail
        from .actors import apply_camera

        pl = self.color.plotter
        if view is not self.drawn:
            apply_camera(pl, view)
            self.color.draw(view)  # the auto level of detail for this camera
        self.drawn = None
        pl.render_window.Render()
        color = np.asarray(pl.screenshot(return_img=True))[..., :3].copy()
        groom = self.scene.groom
        # its own level of detail for the finer pixels: samples kept within a quarter of an
        # image pixel (the colour picture's mesh, within half, drew 91 % of Figure 13's
        # orientations within 10 degrees at 480 x 360 against 96 %)
        mesh = level_of_detail(groom, "auto", self.code_size, view)
        tangents = np.asarray(mesh.point_data["Tangents"])
        mesh.point_data.clear()
        mesh.point_data["angle_code"] = angle_colors(image_angles(mesh.points, tangents, *camera))
        code = self.code
        code.add_mesh(mesh, scalars="angle_code", rgb=True, lighting=False, name="hair",
                      reset_camera=False, render=False, show_scalar_bar=False)
        apply_camera(code, view)
        code.render_window.Render()
        image = np.asarray(code.screenshot(return_img=True))[..., :3]
        return (color, *reduce_code(image, zbuffer_depth(code), CODE_SCALE))

    def close(self):
        for pl in (self.color, self.code):
            if pl is not None:
                pl.close()
