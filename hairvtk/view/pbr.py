"""Path-traced pictures of a scene through Mitsuba 3: physically based hair (``engine="mitsuba"``).

The same :class:`~hairvtk.view.scene.Scene` the VTK render draws (the groom,
grown or loaded, its base, its look and its camera, ``--camera`` included)
becomes a Mitsuba scene:

- **Strands.** At ``lod="full"`` every strand's degree-2 NURBS centreline is
  one Mitsuba ``bsplinecurve`` (a uniform cubic B-spline) where a fit is within
  1 % of its radius, else one exact cubic B-spline segment per knot span
  (:func:`hairvtk.nurbs.cubic.quadratic_to_uniform_bspline`); the radius per
  control point comes from the groom's radii (the taper included). At ``"auto"``
  and ``"lines"`` each strand is a ``linearcurve`` through the level of detail's
  samples along it (:func:`hairvtk.mesh.lod_plan.plan_samples`).
- **Hair.** Mitsuba's ``hair`` BSDF, the model of Chiang et al. 2016 (Cycles'
  Principled Hair, MaterialX's ``chiang_hair_bsdf``): light scattered through the
  fibre, its colour from melanin. The colour of each strand (the look's root and
  tip colours and per-strand spread, or a file's own colour, averaged along the
  strand), averaged over the groom in linear RGB, becomes the pigmentation of
  one hair shape by :func:`~hairvtk.view.melanin.melanin_from_color` (the per-strand spread and the
  root-to-tip gradient are not drawn: Mitsuba 3.9.1 was seen to crash, SIGSEGV in
  ``render``, with five or more curve shapes of different files and different hair
  BSDFs). ``melanin=`` overrides the total (eumelanin + pheomelanin) and keeps the
  colour's share of pheomelanin.
- **Base** (``show_base``): a diffuse BSDF in the look's ``base_color``.
- **Light:** a uniform environment (:data:`ENVIRONMENT`) and a directional key
  light where VTK's light kit puts its key light (:data:`KEY_LIGHT`: 50 degrees above
  and 10 to the side of the camera); the background is the look's, seen
  through the film's alpha.

Variants: ``scalar_rgb`` works everywhere; ``llvm_ad_rgb`` (Dr.Jit's LLVM
backend) needs an LLVM that Dr.Jit accepts: Debian 12's default LLVM 15 crashes
it while compiling the renderer, its ``libllvm19`` works. :func:`choose_variant`
takes ``DRJIT_LIBLLVM_PATH`` if set, else the newest ``libLLVM`` of version
:data:`MIN_LLVM` or later it finds, and falls back to ``scalar_rgb`` with one
line on stderr when there is none or it does not start.

Needs ``pip install 'hairvtk[pbr]'`` (Mitsuba 3); without it, one line says so
(:class:`PbrError`).
"""

from __future__ import annotations

import glob
import math
import os
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..groom.params import ParamError
from .melanin import check_melanin, groom_melanin, linear_to_srgb, srgb_to_linear

#: Renderers of :func:`hairvtk.view.render` (``engine=``).
ENGINES = ("vtk", "mitsuba")
#: Mitsuba variants hairvtk renders with, fastest first (``scripts/bench_pbr.py``).
VARIANTS = ("llvm_ad_rgb", "scalar_rgb")
#: Samples per pixel unless given.
DEFAULT_SPP = 64
#: Samples per pixel of one pass: the progress bar moves, and Ctrl-C is taken, between passes.
PASS_SPP = 8
#: Most samples (pixels x samples per pixel) one llvm_ad_rgb pass takes (at least one sample
#: per pixel): it traces a pass as one wavefront, and Mitsuba 3.9.1 crashed (SIGSEGV in its
#: compiled kernel) on Figure 13 at 1024 x 768 with 2, 4 and 8 samples a pixel in one pass
#: (1.6 to 6.3 million lanes), not with one sample a pass (0.8 million).
PASS_SAMPLES = 2**20
#: Oldest LLVM Dr.Jit renders with here (Debian 12's LLVM 15 crashes it; 19 works).
MIN_LLVM = 16
#: Where :func:`llvm_library` looks for ``libLLVM`` (besides ``DRJIT_LIBLLVM_PATH``).
LLVM_GLOBS = ("/usr/lib/x86_64-linux-gnu/libLLVM*.so*", "/usr/lib/aarch64-linux-gnu/libLLVM*.so*",
              "/usr/lib/llvm-*/lib/libLLVM*.so*", "/usr/lib64/libLLVM*.so*",
              "/usr/local/lib/libLLVM*.so*", "/opt/homebrew/opt/llvm/lib/libLLVM*.dylib")
#: Radiance of the uniform environment (white light), and the key light's irradiance.
ENVIRONMENT = 0.55
KEY_IRRADIANCE = 2.2
#: The key light's direction from the focal point, in the camera's frame: elevation and
#: azimuth in degrees (VTK's light kit: ``KeyLightElevation`` 50, ``KeyLightAzimuth`` 10).
KEY_LIGHT = (50.0, 10.0)
#: Path length of the path tracer (light passing through blond hair takes many bounces).
MAX_DEPTH = 12
#: What to install.
PBR_HINT = "engine 'mitsuba' needs Mitsuba 3: pip install 'hairvtk[pbr]' (or pip install mitsuba)"


class PbrError(ParamError):
    """Mitsuba is missing, or a Mitsuba option is bad; the message is one line naming it."""


# ---------------------------------------------------------------- options


def check_engine(engine) -> str:
    """The renderer ``engine``, one of :data:`ENGINES`.

    Parameters
    ----------
    engine : str

    Returns
    -------
    str
        ``engine`` itself.

    Raises
    ------
    ValueError
        ``engine`` is not one of :data:`ENGINES`.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    return engine


def check_spp(spp) -> int:
    """Samples per pixel: an integer >= 1.

    Parameters
    ----------
    spp : int

    Returns
    -------
    int

    Raises
    ------
    ValueError
        Naming ``spp`` and the value (a bool is no integer here).
    """
    if isinstance(spp, bool) or not isinstance(spp, (int, np.integer)) or spp < 1:
        raise ValueError(f"spp must be an integer >= 1, got {spp!r}")
    return int(spp)


def check_variant(variant):
    """``None`` (the fastest that works) or one of :data:`VARIANTS`.

    Parameters
    ----------
    variant : {None, "llvm_ad_rgb", "scalar_rgb"}

    Returns
    -------
    str or None
        ``variant`` itself.

    Raises
    ------
    ValueError
        Naming ``variant`` and the value.
    """
    if variant is not None and variant not in VARIANTS:
        raise ValueError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
    return variant


def require() -> None:
    """Raise :class:`PbrError` (one line: what to install) when Mitsuba cannot be imported."""
    try:
        import mitsuba  # noqa: F401
    except ImportError:
        raise PbrError(PBR_HINT) from None


# ---------------------------------------------------------------- variants


def llvm_version(path) -> int | None:
    """The major version in a ``libLLVM`` file name (``libLLVM-19.so``, ``libLLVM.so.19.1``).

    Parameters
    ----------
    path : str or Path
        A library's path; a folder ``llvm-N`` in it also says the version.

    Returns
    -------
    int or None
        None when neither says one.

    Examples
    --------
    >>> llvm_version("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"), llvm_version("libLLVM-15.so.1")
    (19, 15)
    """
    match = re.search(r"libLLVM(?:-(\d+)|\.so\.(\d+)|\.(\d+)\.dylib)", os.path.basename(str(path)))
    if match is None:
        match = re.search(r"llvm-(\d+)", str(path))
        return int(match.group(1)) if match else None
    return int(next(g for g in match.groups() if g))


def llvm_library() -> str | None:
    """``DRJIT_LIBLLVM_PATH`` if set, else the newest ``libLLVM`` of version >= :data:`MIN_LLVM`.

    Returns
    -------
    str or None
        A path among :data:`LLVM_GLOBS`' matches; None when there is none.
    """
    given = os.environ.get("DRJIT_LIBLLVM_PATH")
    if given:
        return given
    found = []
    for pattern in LLVM_GLOBS:
        for path in glob.glob(pattern):
            version = llvm_version(path)
            if version is not None and version >= MIN_LLVM and os.path.isfile(path):
                found.append((version, path))
    return max(found)[1] if found else None


_CHOSEN = {}


def choose_variant(variant=None, *, quiet: bool = False) -> str:
    """Set Mitsuba's variant: ``variant``, or the fastest of :data:`VARIANTS` that works here.

    ``llvm_ad_rgb`` is tried with :func:`llvm_library` (``DRJIT_LIBLLVM_PATH`` set to
    it); when there is none, or Dr.Jit's LLVM backend does not start, the render falls
    back to ``scalar_rgb`` and one line on stderr says why (once per process).

    Parameters
    ----------
    variant : {None, "llvm_ad_rgb", "scalar_rgb"}, optional
        None: the fastest that works.
    quiet : bool, default: False
        No line on stderr when ``llvm_ad_rgb`` falls back.

    Returns
    -------
    str
        The variant set.

    Raises
    ------
    PbrError
        Without Mitsuba (what to install).
    """
    check_variant(variant)
    require()
    import mitsuba as mi

    wanted = variant or VARIANTS[0]
    if wanted == "scalar_rgb":
        mi.set_variant("scalar_rgb")
        return "scalar_rgb"
    if "llvm" not in _CHOSEN:
        reason = None
        library = llvm_library()
        if library is None:
            reason = (f"no LLVM {MIN_LLVM} or newer found (Debian: apt-get install libllvm19, "
                      f"or set DRJIT_LIBLLVM_PATH)")
        else:
            os.environ.setdefault("DRJIT_LIBLLVM_PATH", library)
            try:
                mi.set_variant("llvm_ad_rgb")
                import drjit as dr

                value = dr.llvm.Float([1.0, 2.0]) * 2.0
                dr.eval(value)
            except Exception as error:  # noqa: BLE001 (any failure of the backend: fall back)
                reason = f"Dr.Jit's LLVM backend did not start with {library} ({error})"
        _CHOSEN["llvm"] = reason
    reason = _CHOSEN["llvm"]
    if reason is None:
        mi.set_variant("llvm_ad_rgb")
        return "llvm_ad_rgb"
    if not quiet and not _CHOSEN.get("told"):
        print(" ".join(f"hairvtk: llvm_ad_rgb unavailable: {reason}; rendering with "
                       f"scalar_rgb".split()), file=sys.stderr)
        _CHOSEN["told"] = True
    mi.set_variant("scalar_rgb")
    return "scalar_rgb"


# ---------------------------------------------------------------- scene files


def _decimals(radii) -> int:
    """Decimals that write every coordinate to a thousandth of the thinnest radius."""
    radii = np.asarray(radii, dtype=float)
    positive = radii[radii > 0]
    smallest = float(positive.min()) if len(positive) else 1.0
    return int(min(8, max(1, math.ceil(-math.log10(1e-3 * smallest)))))


def write_curves(path, points, radii, counts) -> Path:
    """A Mitsuba curve file.

    One control point ``x y z radius`` a line, a blank line between curves.

    Parameters
    ----------
    path : str or Path
    points : (n_points, 3) array_like
        Every curve's control points, one curve after the other.
    radii : (n_points,) array_like
        The radius at each (negative ones written as 0).
    counts : (n_curves,) array_like of int
        Control points per curve.

    Returns
    -------
    Path
        ``path``, written (to a thousandth of the thinnest radius).
    """
    from ..io._text import BLOCK_ROWS, format_rows

    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    radii = np.clip(np.asarray(radii, dtype=np.float64).reshape(-1), 0.0, None)
    counts = np.asarray(counts, dtype=np.int64)
    decimals = _decimals(radii)
    ends = np.cumsum(counts) - 1  # the last row of every curve: a blank line after it
    with open(path, "wb") as handle:
        for start in range(0, len(points), BLOCK_ROWS):
            stop = min(len(points), start + BLOCK_ROWS)
            block = slice(start, stop)
            text = np.frombuffer(format_rows("", [(points[block, 0], decimals),
                                                  (points[block, 1], decimals),
                                                  (points[block, 2], decimals),
                                                  (radii[block], decimals)], [" ", " ", " "]),
                                 dtype=np.uint8)
            newlines = np.flatnonzero(text == 10)  # one per row
            last = ends[(ends >= start) & (ends < stop)] - start
            text = np.insert(text, newlines[last] + 1, 10)
            handle.write(text.tobytes())
    return Path(path)


def write_ply(path, points, faces, normals=None) -> Path:
    """A binary little-endian PLY of triangles (float32 positions, optional normals).

    Parameters
    ----------
    path : str or Path
    points : (n, 3) array_like
    faces : (m, 3) array_like of int
    normals : (n, 3) array_like, optional

    Returns
    -------
    Path
        ``path``, written.
    """
    points = np.asarray(points, dtype="<f4").reshape(-1, 3)
    faces = np.asarray(faces, dtype="<i4").reshape(-1, 3)
    columns = [points] if normals is None else [points, np.asarray(normals, dtype="<f4")]
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(points)}",
              "property float x", "property float y", "property float z"]
    if normals is not None:
        header += ["property float nx", "property float ny", "property float nz"]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices",
               "end_header"]
    face_rows = np.empty(len(faces), dtype=[("n", "u1"), ("v", "<i4", 3)])
    face_rows["n"], face_rows["v"] = 3, faces
    with open(path, "wb") as handle:
        handle.write(("\n".join(header) + "\n").encode("ascii"))
        handle.write(np.ascontiguousarray(np.hstack(columns), dtype="<f4").tobytes())
        handle.write(face_rows.tobytes())
    return Path(path)


def strand_curves(groom, lod: str, window_size, view):
    """Every strand's centreline as Mitsuba curves: ``(kind, points, radii, counts, strand)``.

    Parameters
    ----------
    groom : hairvtk.Groom
    lod : {"full", "auto", "lines"}
    window_size : (int, int)
    view : hairvtk.mesh.camera.View
        The camera the level of detail's samples are planned for (not used at ``"full"``).

    Returns
    -------
    kind : {"bsplinecurve", "linearcurve"}
        ``"bsplinecurve"`` (``lod="full"``: the uniform cubic B-splines of
        :func:`hairvtk.nurbs.cubic.quadratic_to_uniform_bspline`, within 1 % of each
        strand's radius) or ``"linearcurve"`` (``"auto"``/``"lines"``: the level of
        detail's samples along each strand, :func:`hairvtk.mesh.lod_plan.plan_samples`).
    points : (n_points, 3) ndarray
    radii : (n_points,) ndarray
    counts : (n_curves,) int64 ndarray
    strand : (n_curves,) int ndarray
        The strand of each curve.
    """
    if lod == "full":
        from ..nurbs.cubic import quadratic_to_uniform_bspline

        points, radii, counts, strand, _ = quadratic_to_uniform_bspline(
            groom.control_points, groom.strands.counts, groom.radius)
        return "bsplinecurve", points, radii, counts, strand
    from ..mesh.lod_plan import plan_samples

    plan = plan_samples(groom, window_size, view)
    spines, radius = groom.spines, groom.spine_radius
    n = groom.n_strands
    points, radii, counts = [], [], np.empty(n, dtype=np.int64)
    for index, kept in enumerate(plan.candidates):
        strands = np.flatnonzero(plan.along == index)
        if not len(strands):
            continue
        points.append(spines[strands][:, kept].reshape(-1, 3))
        radii.append(radius[strands][:, kept].reshape(-1))
        counts[strands] = len(kept)
    order = np.concatenate([np.flatnonzero(plan.along == i) for i in range(len(plan.candidates))])
    # back into strand order
    blocks = np.split(np.concatenate(points), np.cumsum(counts[order])[:-1]) if n else []
    rblocks = np.split(np.concatenate(radii), np.cumsum(counts[order])[:-1]) if n else []
    inverse = np.empty(n, dtype=np.int64)
    inverse[order] = np.arange(n)
    points = np.concatenate([blocks[i] for i in inverse]) if n else np.zeros((0, 3))
    radii = np.concatenate([rblocks[i] for i in inverse]) if n else np.zeros(0)
    return "linearcurve", points, radii, counts, np.arange(n)


def _look_at(view):
    import mitsuba as mi

    return mi.ScalarTransform4f().look_at(origin=[float(x) for x in view.position],
                                          target=[float(x) for x in view.focal_point],
                                          up=[float(x) for x in view.up])


def _key_direction(view) -> np.ndarray:
    """The direction the key light travels (towards the focal point), in world space."""
    right, up, forward = view.axes()
    elevation, azimuth = (math.radians(a) for a in KEY_LIGHT)
    towards_light = (math.cos(elevation) * (math.sin(azimuth) * right - math.cos(azimuth) * forward)
                     + math.sin(elevation) * up)
    return -towards_light / np.linalg.norm(towards_light)


def scene_dict(scene, folder, *, spp: int, melanin=None, view=None) -> dict:
    """The Mitsuba scene (``mitsuba.load_dict``'s dictionary) of a hairvtk ``scene``.

    Curve and mesh files are written into ``folder``.

    Parameters
    ----------
    scene : hairvtk.view.scene.Scene
    folder : str or Path
        Where ``hair.txt`` and ``base.ply`` go; they must outlive the render.
    spp : int
        Samples per pixel of the sampler.
    melanin : float >= 0, optional
        As for :func:`~hairvtk.view.melanin.groom_melanin`.
    view : hairvtk.mesh.camera.View, optional
        Default: the scene's own camera (:meth:`hairvtk.view.scene.Scene.view`).

    Returns
    -------
    dict
        The integrator, the sensor (perspective, or orthographic for a parallel scale), the
        environment and key lights, the hair and the base.
    """
    import mitsuba as mi

    from .look import groom_look

    groom = scene.groom
    look = groom_look(scene.look, groom)
    width, height = scene.window_size
    view = scene.view() if view is None else view
    folder = Path(folder)
    points = [np.asarray(groom.spines).reshape(-1, 3)] if groom.n_strands else []
    if groom.base is not None and scene.show_base:
        points.append(np.asarray(groom.base.points, dtype=float))
    points = np.concatenate(points) if points else np.zeros((1, 3))
    extent = float(np.linalg.norm(np.ptp(points, axis=0))) or 1.0
    distance = float(np.max(np.linalg.norm(points - view.position, axis=1)))
    film = {"type": "hdrfilm", "width": int(width), "height": int(height),
            "pixel_format": "rgba", "rfilter": {"type": "gaussian"}}
    sensor = {"type": "perspective", "fov_axis": "y", "fov": float(view.view_angle),
              "near_clip": max(1e-4 * extent, 1e-3 * distance), "far_clip": 2.0 * distance + extent,
              "to_world": _look_at(view), "film": film,
              "sampler": {"type": "independent", "sample_count": int(spp)}}
    if any(view.window_center):
        sensor["principal_point_offset_x"] = -0.5 * float(view.window_center[0])
        sensor["principal_point_offset_y"] = 0.5 * float(view.window_center[1])
    if view.parallel_scale is not None:
        scale = float(view.parallel_scale)
        sensor = {key: value for key, value in sensor.items() if key not in ("fov", "fov_axis")}
        sensor["type"] = "orthographic"
        sensor["to_world"] = _look_at(view) @ mi.ScalarTransform4f().scale(
            [scale * width / height, scale, 1.0])
    data = {"type": "scene",
            "integrator": {"type": "path", "max_depth": MAX_DEPTH, "hide_emitters": True},
            "sensor": sensor,
            "environment": {"type": "constant",
                            "radiance": {"type": "rgb", "value": [ENVIRONMENT] * 3}},
            "key": {"type": "directional", "direction": [float(x) for x in _key_direction(view)],
                    "irradiance": {"type": "rgb", "value": [KEY_IRRADIANCE] * 3}}}
    if groom.n_strands:
        kind, curve_points, radii, counts, _ = strand_curves(groom, scene.lod,
                                                                  scene.window_size, view)
        eumelanin, pheomelanin = groom_melanin(groom, look, melanin=melanin)
        path = write_curves(folder / "hair.txt", curve_points, radii, counts)
        data["hair"] = {"type": kind, "filename": str(path),
                        "bsdf": {"type": "hair", "eumelanin": float(eumelanin),
                                 "pheomelanin": float(pheomelanin)}}
    if groom.base is not None and scene.show_base:
        base = groom.base.triangulate()
        faces = np.asarray(base.faces).reshape(-1, 4)[:, 1:]
        normals = base.point_data.get("Normals")
        path = write_ply(folder / "base.ply", base.points, faces,
                         None if normals is None else np.asarray(normals))
        data["base"] = {"type": "ply", "filename": str(path), "face_normals": normals is None,
                        "bsdf": {"type": "diffuse", "reflectance": {
                            "type": "rgb",
                            "value": [float(c) for c in srgb_to_linear(look.base_color)]}}}
    return data


# ---------------------------------------------------------------- rendering


def render_scene(scene, filename=None, *, spp: int = DEFAULT_SPP, melanin=None, variant=None,
                 progress: bool | None = None) -> np.ndarray:
    """Path-trace ``scene`` (a :class:`~hairvtk.view.scene.Scene`) with Mitsuba 3.

    Parameters
    ----------
    scene : hairvtk.view.Scene
    filename : str or Path, optional
        Write the picture there as PNG, atomically, with the groom's description,
        the look, the camera and the renderer's settings as text metadata. Ctrl-C
        or a failure writes nothing.
    spp : int, default: 64
        Samples per pixel, rendered in passes of :data:`PASS_SPP` (with llvm_ad_rgb
        fewer, down to one, where a pass would take more than :data:`PASS_SAMPLES`).
    melanin : float >= 0, optional
        Total melanin concentration, overriding the colour's (its redness kept).
    variant : {None, "scalar_rgb", "llvm_ad_rgb"}, default: None
        ``None``: the fastest that works (:func:`choose_variant`).
    progress : bool, optional
        A tqdm bar over the passes (default: when stderr is a terminal).

    Returns
    -------
    (height, width, 3) uint8 ndarray

    Raises
    ------
    hairvtk.view.options.BlankPictureError
        The picture came back of one colour where the hair should show
        (:func:`hairvtk.view.pictures.check_picture`); nothing is written.
    """
    import json

    from ..io import check_output_path, save_png
    from .camera import camera_dict
    from .look import groom_look
    from .pictures import check_picture, png_metadata

    spp, melanin, variant = check_spp(spp), check_melanin(melanin), check_variant(variant)
    if filename is not None:
        filename = check_output_path(filename, suffixes={".png"}, name="filename")
    if scene.color_by is not None:
        raise ValueError(f"engine 'mitsuba' draws the hair's colour: color_by must be None, "
                         f"got {scene.color_by!r}")
    if scene.wireframe:
        raise ValueError("engine 'mitsuba' draws surfaces: wireframe must be False")
    require()
    chosen = choose_variant(variant)
    import mitsuba as mi
    from tqdm import tqdm

    view = scene.view()
    width, height = scene.window_size
    per_pass = PASS_SPP if chosen == "scalar_rgb" else max(1, min(
        PASS_SPP, PASS_SAMPLES // (width * height)))
    passes = [per_pass] * (spp // per_pass) + ([spp % per_pass] if spp % per_pass else [])
    if progress is None:
        progress = sys.stderr.isatty()
    with tempfile.TemporaryDirectory(prefix="hairvtk-mitsuba-") as folder:
        loaded = mi.load_dict(scene_dict(scene, folder, spp=passes[0], melanin=melanin, view=view))
        total = None
        # a pass is slow and there are few of them: every one is drawn (mininterval=0)
        with tqdm(total=spp, desc=f"mitsuba {chosen}", unit="spp", disable=not progress,
                  leave=False, mininterval=0) as bar:
            for seed, samples in enumerate(passes):
                image = np.asarray(mi.render(loaded, spp=samples, seed=seed), dtype=np.float64)
                total = image * samples if total is None else total + image * samples
                bar.update(samples)
    rgba = total / spp
    background = srgb_to_linear(groom_look(scene.look, scene.groom).background)
    alpha = np.clip(rgba[..., 3:4], 0.0, 1.0)
    linear = np.nan_to_num(rgba[..., :3] + (1.0 - alpha) * background[None, None, :], nan=0.0)
    picture = np.clip(np.rint(linear_to_srgb(linear) * 255.0), 0, 255).astype(np.uint8)
    check_picture(picture, scene.groom, view, scene.window_size, engine=f"Mitsuba {chosen}")
    if filename is not None:
        look = groom_look(scene.look, scene.groom)
        save_png(filename, picture, metadata=png_metadata(
            scene.groom.describe(), scene.window_size, lod=scene.lod, color_by=None,
            wireframe=False, look=json.dumps(look.to_dict()), camera=json.dumps(camera_dict(view)),
            engine="mitsuba", variant=chosen, spp=spp,
            melanin="from colour" if melanin is None else melanin))
    return picture
