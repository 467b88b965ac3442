"""The public face of pictures of a groom: :func:`plotter`, :func:`render`, :func:`show_groom`.

Each makes a :class:`~hairvtk.view.scene.Scene` (the model: the groom, look,
camera, level of detail) from its options, and draws it through a
:class:`~hairvtk.view.scene_view.SceneView` (the presenter, which owns the
actors); pictures are taken by :mod:`hairvtk.view.pictures`. The interactive
window is :mod:`hairvtk.view.window`.

Defaults: warm brown hair under hair shading, a lighter skin/wood base drawn
under the hair, a camera that frames the whole groom (the plane from a
three-quarter view above, the torus from 55 degrees up, the sphere isometric),
and super-sampling anti-aliasing off-screen (FXAA is not available with EGL;
``docs/benchmarks.md`` gives its cost against MSAA).
"""

from __future__ import annotations

import numpy as np

from .._checks import check_bool, check_choice
from ..mesh.camera import check_window_size
from ..mesh.lod import LODS
from .look import as_look
from .options import COLOR_BY


def plotter(groom, *, off_screen: bool = True, window_size=(1024, 768), color_by=None,
            wireframe: bool = False, show_base: bool = True, lod: str = "full", camera=None,
            background=None, anti_aliasing: bool = True, color=None, tip_color=None,
            color_spread=None, base_color=None, shading: str = "hair", occlusion=None,
            look=None):
    """A pyvista plotter holding the groom's scene (hair, base, lights, camera).

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        The groom; parameters to grow; or a hair file, read with :func:`hairvtk.load`
        (the scene is a :class:`hairvtk.view.scene.Scene`).
    off_screen : bool, default: True
        Off-screen through EGL; ``False`` opens a window (needs a display).
    window_size : (int, int), default: (1024, 768)
    color_by : {None, "strand_id", "cluster_id", "s"}, default: None
        Hair colour, or point data shown through a colormap (ids cycle through
        the 10 hues of ``tab10``; ``s`` from root to tip on ``viridis``), lit
        with Phong.
    wireframe : bool, default: False
        The tessellation's edges (the paper's Figure 2a) instead of smooth shading.
    show_base : bool, default: True
    lod : {"full", "auto", "lines"}, default: "full"
        See :mod:`hairvtk.mesh.lod`; ``"auto"`` is tessellated for this camera and size.
    camera : None, str, (azimuth, elevation, zoom), path, pyvista.Camera or list
        ``None`` frames the groom; a name from :data:`hairvtk.view.camera.VIEWS`
        frames it from there; three numbers orbit the framing camera (degrees,
        degrees, zoom factor); a ``.json`` camera file (:mod:`hairvtk.view.camera`);
        a pyvista camera or ``[position, focal_point, view_up]``.
    background : colour, default: "white"
    anti_aliasing : bool, default: True
        Super-sampling (SSAA) off-screen, FXAA in a window.
    color, tip_color : colour or palette name, optional
        Hair colour at the root and at the tip (:func:`hairvtk.view.look.make_look`;
        ``color`` may name a palette of :data:`hairvtk.view.look.PALETTES`).
        ``color=None``: the groom's own colour where it has one (a file's,
        :attr:`hairvtk.Groom.color`; :func:`hairvtk.view.look.groom_look`), else
        the default brown. The groom's opacity is drawn whatever the colour.
    color_spread : float in [0, 1], optional
        Per-strand variation of value and hue (default 0.12 for hair shading, 0 for phong).
    base_color : colour, optional
    shading : {"hair", "phong"}, default: "hair"
        Kajiya-Kay along the strands' tangents (:mod:`hairvtk.view.shading`), or
        VTK's Phong lighting in one colour (the look before hair shading).
    occlusion : {"groom", "ssao", "none"}, optional
        Darkening inside the hair (default ``"groom"`` for hair shading).
    look : hairvtk.view.look.Look, optional
        All of the colour and shading options at once (instead of them).

    Returns
    -------
    pyvista.Plotter
        A plain pyvista plotter: the hair, base and moving hair are its actors named
        ``"hair"``, ``"base"`` (:mod:`hairvtk.view.actors`). For the scene and what
        it drew, use :meth:`hairvtk.view.scene_view.SceneView.open`.
    """
    from .scene_view import SceneView

    off_screen = check_bool(off_screen, "off_screen")
    anti_aliasing = check_bool(anti_aliasing, "anti_aliasing")
    scene = _scene(groom, window_size, color_by, wireframe, show_base, lod, camera,
                   _look(look, color, tip_color, color_spread, base_color, background, shading,
                         occlusion))
    return SceneView.open(scene, off_screen=off_screen, anti_aliasing=anti_aliasing).plotter


def _scene(source, window_size, color_by, wireframe, show_base, lod, camera, look):
    """The :class:`~hairvtk.view.scene.Scene` of ``source`` (a Groom, HairParams or path)."""
    from .scene import Scene

    window_size, color_by, wireframe, show_base, lod = _check_options(
        window_size, color_by, wireframe, show_base, lod)
    return Scene(source, lod=lod, look=look, camera=camera, window_size=window_size,
                 wireframe=wireframe, show_base=show_base, color_by=color_by)


def render(groom, filename=None, *, window_size=(1024, 768), color_by=None, wireframe=False,
           show_base=True, lod="full", background=None, camera=None, color=None, tip_color=None,
           color_spread=None, base_color=None, shading="hair", occlusion=None,
           look=None, engine="vtk", spp=None, melanin=None, variant=None) -> np.ndarray:
    """An off-screen picture of a groom, drawn by VTK or path-traced by Mitsuba 3.

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        As for :func:`plotter`.
    filename : str or Path, optional
        Write the picture there as PNG (atomically), with the parameters as
        ``hairvtk:params`` text metadata (and the look and camera used).
    window_size, color_by, wireframe, show_base, lod, background, camera
        As for :func:`plotter`.
    color, tip_color, color_spread, base_color, shading, occlusion, look
        As for :func:`plotter`.
    engine : {"vtk", "mitsuba"}, default: "vtk"
        ``"mitsuba"``: the same scene path-traced with Chiang et al.'s hair BSDF
        (:mod:`hairvtk.view.pbr`; ``pip install hairvtk[pbr]``). ``shading`` and
        ``occlusion`` are VTK's; ``color_by`` and ``wireframe`` are VTK only.
    spp : int, default: 64
        Samples per pixel (``engine="mitsuba"``).
    melanin : float >= 0, optional
        Total melanin, overriding the one mapped from the colour (``engine="mitsuba"``).
    variant : {None, "scalar_rgb", "llvm_ad_rgb"}, default: None
        Mitsuba's variant; ``None`` the fastest that works here (``engine="mitsuba"``).

    Returns
    -------
    (height, width, 3) uint8 ndarray

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> image = render(grow(HairParams(clusters=2, strands_per_cluster=3, parts=4)),
    ...                window_size=(160, 120))
    >>> image.shape, image.dtype
    ((120, 160, 3), dtype('uint8'))
    """
    from ..io import check_output_path
    from .melanin import check_melanin
    from .pbr import check_engine, check_spp, check_variant

    if filename is not None:  # before any work (a file is read after every check)
        filename = check_output_path(filename, suffixes={".png"}, name="filename")
    engine = check_engine(engine)
    pbr = {"spp": spp, "melanin": melanin, "variant": variant}
    if engine == "vtk":
        given = [name for name, value in pbr.items() if value is not None]
        if given:
            raise ValueError(f"{given[0]} applies to engine='mitsuba', not engine='vtk'")
    else:
        pbr = {"spp": check_spp(64 if spp is None else spp), "melanin": check_melanin(melanin),
               "variant": check_variant(variant)}
    look = _look(look, color, tip_color, color_spread, base_color, background, shading, occlusion)
    scene = _scene(groom, window_size, color_by, wireframe, show_base, lod, camera, look)
    if engine == "mitsuba":
        from .pbr import render_scene

        return render_scene(scene, filename, **pbr)
    from .scene_view import still_picture

    return still_picture(scene, filename)


def show_groom(groom, **kwargs):
    """:meth:`hairvtk.Groom.plot`: the groom's scene shown as pyvista datasets' ``plot`` does.

    Keyword arguments of :func:`plotter` (``window_size``, ``lod``, ``camera``,
    ``color``, ``shading``, ...) make the scene; the rest go to
    ``pyvista.Plotter.show`` (``screenshot``, ``jupyter_backend``,
    ``return_img``, ``return_cpos``, ...). ``off_screen`` defaults to
    ``pyvista.OFF_SCREEN``, and to ``True`` without a display.

    Parameters
    ----------
    groom : hairvtk.Groom, HairParams, str or Path
        As for :func:`plotter`.
    **kwargs
        :func:`plotter`'s options, then ``pyvista.Plotter.show``'s.

    Returns
    -------
    object
        What ``pyvista.Plotter.show`` returns.
    """
    import inspect

    import pyvista as pv

    from .options import has_display

    names = set(inspect.signature(plotter).parameters) - {"groom"}
    scene = {key: kwargs.pop(key) for key in list(kwargs) if key in names}
    if scene.get("off_screen") is None:
        scene["off_screen"] = bool(pv.OFF_SCREEN or not has_display())
    pl = plotter(groom, **scene)
    kwargs.setdefault("auto_close", True)
    try:
        return pl.show(**kwargs)
    finally:
        if kwargs["auto_close"]:
            pl.close()


def _check_options(window_size, color_by, wireframe, show_base, lod):
    window_size = check_window_size(window_size)
    if color_by is not None:
        check_choice(color_by, "color_by", COLOR_BY)
    return (window_size, color_by, check_bool(wireframe, "wireframe"),
            check_bool(show_base, "show_base"), check_choice(lod, "lod", LODS))


def _look(look, color, tip_color, color_spread, base_color, background, shading, occlusion):
    """A :class:`~hairvtk.view.look.Look` from ``look=`` or the separate options (not both)."""
    options = {"color": color, "tip_color": tip_color, "color_spread": color_spread,
               "base_color": base_color, "background": background, "occlusion": occlusion}
    if look is not None:
        given = [name for name, value in options.items() if value is not None]
        if given or shading != "hair":
            raise TypeError(f"look= and {given[0] if given else 'shading'}= cannot both be given")
        return as_look(look)
    return as_look(None, shading=shading, **options)
