"""The paper's figures, regenerated from their captions, with a ``manifest.json``.

:func:`make_figures` writes ``fig01.png`` ... ``fig16.png`` (Figures 9 and 10
are code listings) and ``fig17.png`` (the interactive window) when a display
is available. Each figure is written atomically and recorded in
``manifest.json`` (caption, parameters, seed, file, seconds, a hash of its
inputs) as soon as it is done, so an interrupted batch resumes where it
stopped; a figure whose inputs hash is unchanged and whose file exists is
skipped unless ``force=True``.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from ..groom.params import HairParams
from ..mesh.camera import WINDOW_LIMITS
from .options import has_display, render_window_env

MANIFEST = "manifest.json"
#: Colours of the scenes drawn here (the hair itself is coloured by hairvtk.view).
BASE_COLOR = "#d9d4cc"
EDGE_COLOR = "#4a4a4a"
ARROW_COLOR = "#c0392b"
#: Draw the bases' tessellation (Figures 5-7).
SHOW_EDGES = True


@dataclass(frozen=True)
class Figure:  # numpydoc ignore=PR02
    """One of the paper's figures: caption, parameters and how to draw it.

    Parameters
    ----------
    name : str
        ``"fig01"`` ... ``"fig17"`` (:data:`FIGURES`): the PNG file's stem.
    caption : str
        The paper's caption.
    draw : callable
        ``draw(figure, path, window_size, view)`` writes the figure's PNG (the ``draw_*``
        functions here).
    params : hairvtk.HairParams, optional
        The hair's parameters (None for the diagrams).
    needs_display : bool, default: False
        Drawn only where there is a display (Figure 17, the window).
    """

    name: str
    caption: str
    draw: Callable = field(repr=False)
    params: HairParams | None = None
    needs_display: bool = False

    @property
    def file(self) -> str:  # numpydoc ignore=RT01
        """The figure's PNG file name, ``<name>.png``."""
        return f"{self.name}.png"

    @property
    def seed(self):  # numpydoc ignore=RT01
        """The seed of the figure's parameters, ``None`` without parameters."""
        return None if self.params is None else self.params.seed


# ---------------------------------------------------------------- scene helpers


def _plotter(window_size, **kwargs):
    import pyvista as pv

    with render_window_env(True):
        plotter = pv.Plotter(off_screen=True, window_size=list(window_size), **kwargs)
    plotter.set_background("white")
    with contextlib.suppress(AttributeError, RuntimeError):
        plotter.enable_anti_aliasing("ssaa")
    return plotter


def _screenshot(plotter, groom=None) -> np.ndarray:
    from .pictures import screenshot

    try:
        return screenshot(plotter, groom=groom)  # in tiles above the OpenGL context's limit
    finally:
        plotter.close()


def _metadata(figure: Figure) -> dict:
    data = {"hairvtk:figure": figure.name, "hairvtk:caption": figure.caption}
    if figure.params is not None:
        data["hairvtk:params"] = figure.params.to_json()
    return data


def _save(figure: Figure, path: Path, image: np.ndarray) -> None:
    from ..io import save_png

    save_png(path, image, metadata=_metadata(figure))


def _label(image: np.ndarray, text: str) -> np.ndarray:
    """Draw ``text`` in the top-left corner of an RGB image (PIL's default font)."""
    from PIL import Image, ImageDraw, ImageFont

    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture)
    size = max(14, image.shape[0] // 22)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        font = ImageFont.load_default()
    draw.text((size // 2, size // 3), text, fill=(20, 20, 20), font=font)
    return np.asarray(picture)


# ---------------------------------------------------------------- the figures


def draw_circle(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figure 1: the rational circle, its 9 control points and their weights.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    from io import BytesIO

    import matplotlib.pyplot as plt
    from PIL import Image

    from ..nurbs import circle

    curve = circle(1.0)
    points = curve.control_points[:, :2]
    weights = curve.weights
    dpi = 100
    fig, ax = plt.subplots(figsize=(window_size[0] / dpi, window_size[1] / dpi), dpi=dpi)
    t = np.linspace(0.0, 1.0, 721)
    xy = curve.evaluate(t)[:, :2]
    ax.plot(xy[:, 0], xy[:, 1], color="#8b5a2b", lw=2.5, label="NURBS circle (degree 2)")
    ax.plot(points[:, 0], points[:, 1], "--", color="0.45", lw=1.2, label="control polygon")
    ax.scatter(points[:-1, 0], points[:-1, 1], s=60, zorder=3, color="#1f4e79",
               label="control points")
    for i, ((x, y), w) in enumerate(zip(points, weights)):
        if i == 8:  # P8 repeats P0 to close the circle
            continue
        weight = "1" if math.isclose(w, 1.0) else r"$\sqrt{2}/2$"
        label = f"$P_{i}$" + (" = $P_8$" if i == 0 else "") + f"\nw = {weight}"
        direction = np.array([x, y]) / max(np.hypot(x, y), 1e-12)
        ax.annotate(label, (x, y), xytext=(x + 0.17 * direction[0], y + 0.17 * direction[1]),
                    ha="center", va="center", fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlim(-1.55, 1.55)
    ax.set_ylim(-1.45, 1.45)
    ax.axis("off")
    ax.legend(loc="lower right", fontsize=8, frameon=False, bbox_to_anchor=(1.12, -0.04))
    ax.set_title("Knots 0,0,0, 1/4,1/4, 1/2,1/2, 3/4,3/4, 1,1,1", fontsize=9, color="0.3")
    fig.tight_layout()
    buffer = BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, facecolor="white")
    plt.close(fig)
    buffer.seek(0)
    with Image.open(buffer) as picture:
        image = np.asarray(picture.convert("RGB"))
    _save(figure, path, image)


def draw_strand(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figure 2: one strand as (a) wireframe and (b) smooth, side by side.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    from ..groom.growing import grow
    from .figure import plotter

    look = _view(view)["look"]
    groom = grow(figure.params)
    half = (max(16, window_size[0] // 2), window_size[1])
    images = []
    for wireframe, text in ((True, "(a) wireframe"), (False, "(b) smooth")):
        scene = plotter(groom, window_size=half, wireframe=wireframe, show_base=False, look=look)
        _side_view(scene, groom)
        images.append(_label(_screenshot(scene, groom), text))
    image = np.concatenate(images, axis=1)
    _save(figure, path, image)


def _side_view(scene, groom) -> None:
    """Look at the hair from the side (perpendicular to the growth direction), framed tight."""
    points = groom.spines.reshape(-1, 3)
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    up = np.asarray(groom.directions[0], dtype=float)
    side = np.cross(up, [0.0, 0.0, 1.0] if abs(up[2]) < 0.9 else [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    extent = float(np.ptp(points, axis=0).max()) + 4 * groom.params.thickness
    scene.camera_position = [tuple(center + 2.2 * extent * side), tuple(center), tuple(up)]
    scene.reset_camera()
    scene.camera.zoom(1.15)


def draw_cluster(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figures 3 and 4: one cluster of 50 strands, messy or combed.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    from ..groom.growing import grow
    from .figure import render

    groom = grow(figure.params)
    image = render(groom, window_size=window_size, **_view(view), **_engine(view))
    _save(figure, path, np.ascontiguousarray(image[..., :3]))


def draw_base(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figures 5-7: the plane, the sphere and the torus with their tessellation.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    from ..groom.growing import make_shape
    from ..mesh.polydata import shape_mesh

    look = _view(view)["look"]
    mesh = shape_mesh(make_shape(figure.params))
    scene = _plotter(window_size)
    scene.set_background(look.background)
    color = look.base_color  # the colour of the base under the hair
    scene.add_mesh(mesh, color=color, show_edges=SHOW_EDGES, edge_color=EDGE_COLOR, line_width=1.0,
                   smooth_shading=figure.params.base != "plane", specular=0.2)
    if figure.params.base == "plane":
        scene.camera_position = [(0.9, 0.75, 1.3), (0, 0, 0), (0, 1, 0)]
    elif figure.params.base == "torus":
        scene.camera_position = [(0.0, -1.6, 1.0), (0, 0, 0), (0, 0, 1)]
    else:
        scene.camera_position = [(1.0, -1.4, 0.7), (0, 0, 0), (0, 0, 1)]
    scene.reset_camera()
    scene.camera.zoom({"plane": 1.2, "sphere": 1.4, "torus": 1.3}[figure.params.base])
    _save(figure, path, _screenshot(scene))


def draw_vertex_strand(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figure 8: a strand rooted on a vertex of the tessellated sphere, its normal as an arrow.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    import pyvista as pv

    from ..groom.growing import grow
    from .figure import plotter

    groom = grow(figure.params)
    scene = plotter(groom, window_size=window_size, show_base=True, look=_view(view)["look"])
    radius = groom.shape.size
    # the tessellation, lifted off the surface a little so that it is not hidden in it
    edges = groom.base.copy()
    edges.points = edges.points + 0.004 * radius * edges.point_data["Normals"]
    scene.add_mesh(edges.extract_all_edges(), color=EDGE_COLOR, line_width=1.0)
    root = np.asarray(groom.roots[0], dtype=float)
    normal = np.asarray(groom.directions[0], dtype=float)
    spine = np.asarray(groom.spines[0], dtype=float)
    length = float(np.linalg.norm(spine - root, axis=1).max())
    arrow = pv.Arrow(start=root, direction=normal, scale=0.6 * length, tip_length=0.2,
                     tip_radius=0.06, shaft_radius=0.02)
    scene.add_mesh(arrow, color=ARROW_COLOR, smooth_shading=True)
    scene.add_mesh(pv.Sphere(radius=0.025 * radius, center=root), color="#1f4e79",
                   smooth_shading=True)
    # from the side and a little above, so the strand, the normal and the vertex's
    # neighbourhood of the tessellation are all seen
    side = np.cross(normal, [0.0, 0.0, 1.0] if abs(normal[2]) < 0.9 else [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    focus = 0.5 * (root + spine[-1])
    elevation = np.radians(28.0)
    eye = focus + 2.9 * length * (np.cos(elevation) * side + np.sin(elevation) * normal)
    up = normal - np.dot(normal, eye - focus) / np.dot(eye - focus, eye - focus) * (eye - focus)
    scene.camera_position = [tuple(eye), tuple(focus), tuple(up / np.linalg.norm(up))]
    scene.camera.view_angle = 30.0
    scene.camera.clipping_range = (0.05 * length, 20.0 * radius)
    _save(figure, path, _screenshot(scene, groom))


def draw_preset(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figures 11-16: the paper's 5,000-strand results.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    from ..groom.growing import grow
    from .figure import render

    groom = grow(figure.params)
    image = render(groom, window_size=window_size, **_view(view), **_engine(view))
    _save(figure, path, np.ascontiguousarray(image[..., :3]))


def draw_window(figure: Figure, path: Path, window_size, view=None) -> None:
    """Figure 17: the interactive window, saved once with its widgets.

    Parameters
    ----------
    figure : Figure
        Its caption and parameters (also written into the PNG's metadata).
    path : Path
        The PNG file, written atomically.
    window_size : (int, int)
        The picture's size in pixels.
    view : dict, optional
        ``{"look": ..., "camera": ...}`` (and ``"engine"``) as :func:`make_figures` makes it;
        default: the default look and the framing camera.
    """
    from .window import show

    status = show(figure.params, screenshot=str(path), window_size=window_size, **_view(view))
    if status not in (0, None) or not path.is_file():
        raise RuntimeError(f"the interactive window did not save {str(path)!r} (status {status})")


def _view(view) -> dict:
    """``{look, camera}`` for the figures' pictures (the default look, the framing camera)."""
    from .look import make_look

    view = {key: value for key, value in dict(view or {}).items() if key != "engine"}
    if view.get("look") is None:
        view["look"] = make_look()
    view.setdefault("camera", None)
    return view


def _engine(view) -> dict:
    """The renderer's options of the figures of hair (``engine``, ``spp``, ...): ``{}`` for VTK."""
    return dict((view or {}).get("engine") or {})


def _figures() -> dict:
    from ..groom.presets import describe_preset, load_preset

    strand = HairParams(base="plane", clusters=1, strands_per_cluster=1, parts=6, length_range=30.0,
                        rest_angle_range=30.0, thickness=5.0, base_size=20.0, seed=2)
    cluster = HairParams(base="plane", clusters=1, strands_per_cluster=50, parts=10,
                         length_range=40.0, rest_angle_range=40.0, base_size=40.0, seed=1)
    figures = [
        Figure("fig01", "Figure 1: The thickness of each strand with 9 control points",
               draw_circle),
        Figure("fig02", "Figure 2: Individual strand seen as (a) wireframe and (b) smooth.",
               draw_strand, strand),
        Figure("fig03", "Figure 3: Messy hair in one cluster", draw_cluster, cluster),
        Figure("fig04", "Figure 4: Combed hair in one cluster", draw_cluster,
               cluster.replace(style="combed")),
        Figure("fig05", "Figure 5: The plain", draw_base,
               HairParams(base="plane", base_size=400.0, base_resolution=10)),
        Figure("fig06", "Figure 6: The sphere", draw_base,
               HairParams(base="sphere", base_size=100.0)),
        Figure("fig07", "Figure 7: The torus", draw_base,
               HairParams(base="torus", base_size=100.0)),
        Figure("fig08", "Figure 8: An individual strand attached on surface vertex.",
               draw_vertex_strand,
               HairParams(base="sphere", base_size=100.0, clusters=1, strands_per_cluster=1,
                          roots="vertex", parts=10, length_range=14.0, rest_angle_range=14.0,
                          thickness=2.0, base_resolution=20, seed=4)),
    ]
    for number in range(11, 17):
        name = f"fig{number}"
        figures.append(Figure(name, describe_preset(name), draw_preset, load_preset(name)))
    figures.append(Figure("fig17", "Figure 17: The user interface", draw_window,
                          load_preset("fig13"), needs_display=True))
    return {figure.name: figure for figure in figures}


#: Names of the figures :func:`make_figures` knows, in order.
FIGURES = ("fig01", "fig02", "fig03", "fig04", "fig05", "fig06", "fig07", "fig08",
           "fig11", "fig12", "fig13", "fig14", "fig15", "fig16", "fig17")


# ---------------------------------------------------------------- hashing and the manifest


def code_hash() -> str:
    """Hash of the package's source that shapes the pictures (every module but the CLI).

    Returns
    -------
    str
        SHA-256 (hex) of every ``.py`` file's path and bytes under ``hairvtk/``.
    """
    digest = hashlib.sha256()
    root = Path(__file__).resolve().parents[1]
    for path in sorted(root.rglob("*.py")):
        if path.name == "cli.py":
            continue
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def inputs_hash(figure: Figure, window_size, code: str, view=None) -> str:
    """Hash of everything a figure depends on.

    Its caption, parameters, window size, look, camera and code.

    Parameters
    ----------
    figure : Figure
    window_size : (int, int)
    code : str
        :func:`code_hash`.
    view : dict, optional
        As for the ``draw_*`` functions (with ``"engine"``, the renderer's options too).

    Returns
    -------
    str
        SHA-256 (hex); :func:`make_figures` redoes a figure whose hash changed.
    """
    from .camera import camera_dict

    view = _view(view)
    camera = view["camera"]
    if camera is not None and not isinstance(camera, (str, tuple)):
        camera = camera_dict(camera)
    inputs = {
        "name": figure.name,
        "caption": figure.caption,
        "params": None if figure.params is None else figure.params.to_dict(),
        "window_size": list(window_size),
        "look": view["look"].to_dict(),
        "camera": camera,
        "code": code,
    }
    if _engine(view):  # path-traced figures (3, 4, 11-16) are other pictures
        inputs["engine"] = _engine(view)
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def read_manifest(outdir) -> dict:
    """The manifest in ``outdir``, or an empty one if missing or unreadable.

    Parameters
    ----------
    outdir : str or Path

    Returns
    -------
    dict
        ``manifest.json``'s contents, or ``{"figures": {}}``.
    """
    path = Path(outdir) / MANIFEST
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {"figures": {}}
    if not isinstance(manifest, dict) or not isinstance(manifest.get("figures"), dict):
        return {"figures": {}}
    return manifest


def _write_manifest(outdir: Path, manifest: dict) -> None:
    from ..io import write_text_atomic

    write_text_atomic(outdir / MANIFEST, json.dumps(manifest, indent=2, sort_keys=False) + "\n")


def make_figures(outdir, *, force: bool = False, only=None, window_size=(1024, 768),
                 progress: bool | None = None, look=None, camera=None, engine: str = "vtk",
                 spp=None, melanin=None, variant=None) -> dict:
    """Regenerate the paper's figures into ``outdir``.

    Parameters
    ----------
    outdir : str or Path
        Folder for the PNG files and ``manifest.json`` (made if missing).
    force : bool, default: False
        Redo figures that are up to date.
    only : sequence of str, optional
        Names of the figures to make (default: all of :data:`FIGURES`).
    window_size : (int, int), default: (1024, 768)
        Size of each picture in pixels (Figure 2 puts two halves side by side).
    progress : bool, optional
        Show a tqdm progress bar (default: only when stderr is a terminal).
    look : hairvtk.view.look.Look, optional
        Colours and shading of every figure (default :func:`~hairvtk.view.look.make_look`).
    camera : optional
        As ``render``'s ``camera=``, for the figures framed by the default
        camera (3, 4, 11-16, 17); the others keep the views the paper shows.
    engine : {"vtk", "mitsuba"}, default: "vtk"
        The renderer of the figures of hair (3, 4, 11-16); the diagrams (1, 2, 5-8) and
        the window (17) are VTK's.
    spp : int, optional
        Samples per pixel of ``engine="mitsuba"`` (default: 64).
    melanin, variant : optional
        As :func:`hairvtk.view.render` takes them, for ``engine="mitsuba"`` only.

    Returns
    -------
    dict
        The manifest: ``{"hairvtk_version", "window_size", "figures": {name: entry}}``;
        each entry has ``name``, ``file``, ``caption``, ``params``, ``seed``,
        ``seconds``, ``inputs_hash`` and ``status`` (``"written"``,
        ``"up to date"`` or ``"skipped"`` with a ``reason``).

    Raises
    ------
    ValueError
        For an unknown figure in ``only``, a bad ``window_size``, or ``spp``, ``melanin``
        or ``variant`` without ``engine="mitsuba"``.
    """
    from .._checks import check_int
    from .._version import __version__
    from .camera import check_camera
    from .look import as_look
    from .melanin import check_melanin
    from .pbr import check_engine, check_spp, check_variant

    view = {"look": as_look(look), "camera": check_camera(camera)}
    if check_engine(engine) == "mitsuba":
        view["engine"] = {"engine": "mitsuba", "spp": check_spp(64 if spp is None else spp),
                          "melanin": check_melanin(melanin), "variant": check_variant(variant)}
    elif any(value is not None for value in (spp, melanin, variant)):
        raise ValueError("spp, melanin and variant apply to engine='mitsuba', not engine='vtk'")
    outdir = Path(outdir)
    if not isinstance(window_size, (tuple, list)) or len(window_size) != 2:
        raise ValueError(f"window_size must be two integers (width, height), got {window_size!r}")
    low, high = WINDOW_LIMITS
    window_size = tuple(check_int(v, "window_size", minimum=low, maximum=high) for v in window_size)
    names = list(FIGURES) if only is None else list(only)
    unknown = [name for name in names if name not in FIGURES]
    if unknown:
        raise ValueError(f"only must name figures among {', '.join(FIGURES)}, got {unknown[0]!r}")
    outdir.mkdir(parents=True, exist_ok=True)
    figures = _figures()
    code = code_hash()
    manifest = read_manifest(outdir)
    manifest.update({"hairvtk_version": __version__, "window_size": list(window_size)})
    entries = manifest["figures"]
    if progress is None:
        progress = sys.stderr.isatty()
    from tqdm import tqdm

    bar = tqdm(names, desc="figures", unit="fig", disable=not progress, leave=False)
    for name in bar:
        figure = figures[name]
        bar.set_postfix_str(name)
        digest = inputs_hash(figure, window_size, code, view)
        path = outdir / figure.file
        entry = {
            "name": name, "file": figure.file, "caption": figure.caption,
            "params": None if figure.params is None else figure.params.to_dict(),
            "seed": figure.seed, "inputs_hash": digest,
        }
        if _engine(view) and figure.draw in (draw_cluster, draw_preset):
            entry["engine"] = _engine(view)
        previous = entries.get(name, {})
        if figure.needs_display and not has_display():
            entry.update(status="skipped", reason="no display, DISPLAY is not set", seconds=None)
        elif (not force and previous.get("inputs_hash") == digest and path.is_file()
              and previous.get("status") in ("written", "up to date")):
            entry.update(status="up to date", seconds=previous.get("seconds"))
        else:
            start = time.perf_counter()
            figure.draw(figure, path, window_size, view)
            entry.update(status="written", seconds=round(time.perf_counter() - start, 3))
        entries[name] = entry
        manifest["figures"] = {key: entries[key] for key in FIGURES if key in entries}
        _write_manifest(outdir, manifest)  # after every figure: an interrupted batch resumes
    bar.close()
    return manifest
