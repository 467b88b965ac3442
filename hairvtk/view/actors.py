"""The actors a scene is drawn with: the hair, the base, the moving centrelines, the camera.

Each function adds one named actor to a ``pyvista.Plotter`` (replacing the one
of that name) and returns it; the caller keeps what it drew
(:class:`~hairvtk.view.scene_view.SceneView` does). Nothing here is kept on the
plotter besides its actors.

Defaults: warm brown hair under hair shading (:mod:`hairvtk.view.shading`) or
Phong with some specular highlight, a lighter skin/wood base drawn under the
hair and darkened in its shadow, and a colormap under Phong for ``color_by``.
"""

from __future__ import annotations

import contextlib

import numpy as np

from .look import Look, groom_look, make_look

#: Names of the actors: the hair, the base, and the centrelines drawn while moving.
HAIR_ACTOR, BASE_ACTOR, MOVING_ACTOR = "hair", "base", "hair_moving"
#: Colormaps for ``color_by``: ids cycle through 10 distinct hues; ``s`` is continuous.
COLORMAPS = {"strand_id": "tab10", "cluster_id": "tab10", "s": "viridis"}
#: How much of the hair's root colour the base takes where the hair shades it.
SCALP_TINT = 0.55
#: pyvista's ``enable_ssao`` settings for ``occlusion="ssao"``: radius and bias as fractions
#: of the groom's size, kernel size, blur.
SSAO = {"radius": 0.08, "bias": 0.002, "kernel_size": 64, "blur": True}


@contextlib.contextmanager
def quiet(pl):
    """No render while actors are added (pyvista renders on every ``add_mesh``/``add_text``).

    Parameters
    ----------
    pl : pyvista.Plotter
    """
    saved = pl.suppress_rendering
    pl.suppress_rendering = True
    try:
        yield
    finally:
        pl.suppress_rendering = saved


def apply_camera(pl, view) -> None:
    """Set ``pl``'s camera to ``view`` (a :class:`hairvtk.mesh.camera.View`).

    Parameters
    ----------
    pl : pyvista.Plotter
    view : hairvtk.mesh.camera.View
    """
    pl.camera_position = view.camera_position()
    pl.camera.view_angle = view.view_angle
    pl.camera.SetWindowCenter(*view.window_center)
    if view.parallel_scale is not None:
        pl.camera.enable_parallel_projection()
        pl.camera.parallel_scale = view.parallel_scale
    pl.renderer.ResetCameraClippingRange()


def hair_mesh(mesh, groom, look: Look, *, density=None):
    """A shallow copy of a strand mesh with what :mod:`hairvtk.view.shading` reads.

    Point data added: ``HairColor`` (RGB uint8: the gradient and per-strand
    variation, around the groom's own colours where the look takes them; RGBA
    with the groom's opacity, :func:`hairvtk.view.groom_colors.groom_sample_colors`),
    and for hair shading ``HairOcclusion`` (float32, the light kept) and
    ``Tangents`` when the mesh has none.

    Parameters
    ----------
    mesh : pyvista.PolyData
        A level of detail of ``groom`` (point data ``strand_id`` and ``s``).
    groom : hairvtk.Groom
    look : hairvtk.view.look.Look
    density : hairvtk.view.occlusion.Density, optional
        The groom's hair density (:func:`hairvtk.view.occlusion.hair_density`), if made already.

    Returns
    -------
    pyvista.PolyData
    """
    from . import groom_colors, occlusion, spine_samples
    from . import look as looks
    from .shading import COLORS, OCCLUSION, TANGENTS

    mesh = mesh.copy(deep=False)
    strand_id = np.asarray(mesh.point_data["strand_id"])
    s = np.asarray(mesh.point_data["s"])
    m = groom.samples_along
    # points on the spine samples: values per sample reach them by one gather each
    on_samples = spine_samples.on_samples(s, m)
    tables, names = [], []  # per spine sample, gathered together below
    look = looks.groom_look(look, groom)  # the groom's own colour, unless one was given
    if look.graded or look.shading == "hair" or groom_colors.has_own_values(groom, look):
        # the full level of detail's closed tubes cover a pixel twice (front and back)
        layers = 1 if "lod" in mesh.field_data else 2
        if on_samples:
            tables.append(groom_colors.groom_sample_colors(groom, look, layers=layers))
            names.append(COLORS)
        else:
            mesh.point_data[COLORS] = groom_colors.groom_point_colors(groom, look, strand_id, s,
                                                                      layers=layers)
    if look.shading == "hair":
        if look.occlusion == "groom" and groom.n_strands:
            samples = occlusion.occlusion_samples(groom, density)
            if on_samples:
                tables.append(samples.reshape(-1))
                names.append(OCCLUSION)
            else:
                mesh.point_data[OCCLUSION] = spine_samples.point_values(samples, strand_id,
                                                                        s).astype(np.float32)
        else:
            mesh.point_data[OCCLUSION] = np.ones(mesh.n_points, dtype=np.float32)
        if TANGENTS not in mesh.point_data:  # the full mesh (or one made elsewhere)
            tangents = np.asarray(groom.tangents, dtype=np.float32)
            if on_samples:
                tables.append(tangents.reshape(-1, 3))
                names.append(TANGENTS)
            else:
                t = np.stack([spine_samples.point_values(tangents[..., i], strand_id, s)
                              for i in range(3)], 1)
                t /= np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-12)
                mesh.point_data[TANGENTS] = t.astype(np.float32, copy=False)
    for name, values in zip(names, spine_samples.gather_samples(tables, strand_id, s, m)):
        mesh.point_data[name] = values
    mesh.set_active_scalars(None)
    return mesh


def hair_actor(pl, mesh, *, lod, color_by=None, wireframe=False, line_scale=1.0, look=None,
               groom=None, density=None):
    """Add (or replace) the hair actor (:data:`HAIR_ACTOR`) drawing ``mesh``.

    Parameters
    ----------
    pl : pyvista.Plotter
    mesh : pyvista.PolyData
        A level of detail (:func:`hairvtk.mesh.lod.level_of_detail`) of ``groom``.
    lod : {"full", "auto", "lines"}
        Its level (``"lines"`` is drawn as wide lines when the mesh holds lines).
    color_by : {None, "strand_id", "cluster_id", "s"}, default: None
        A point array through a colormap (:func:`colormap_actor`) instead of the look.
    wireframe : bool, default: False
    line_scale : float, default: 1.0
        Line widths times this (:data:`hairvtk.view.pictures.SSAA_SCALE` under SSAA).
    look : hairvtk.view.look.Look, optional
    groom : hairvtk.Groom, optional
        The groom of ``mesh``: its colours, occlusion and tangents (:func:`hair_mesh`).
    density : hairvtk.view.occlusion.Density, optional
        The groom's hair density, if made already.

    Returns
    -------
    pyvista.Actor
    """
    import pyvista as pv

    look = look if look is not None else make_look()
    if color_by is not None:
        return colormap_actor(pl, mesh, lod=lod, color_by=color_by, wireframe=wireframe,
                              line_scale=line_scale)
    from .shading import apply_hair_shader, hair_mapper

    shaded = look.shading == "hair"
    if groom is not None:
        look = groom_look(look, groom)  # the groom's own colour, unless one was given
        mesh = hair_mesh(mesh, groom, look, density=density if shaded else None)
    elif shaded:  # a mesh without its groom: hair shading needs its tangents, else Phong
        shaded = "Tangents" in mesh.point_data
        if shaded and "HairOcclusion" not in mesh.point_data:
            mesh = mesh.copy(deep=False)
            mesh.point_data["HairOcclusion"] = np.ones(mesh.n_points, dtype=np.float32)
    colors = "HairColor" in mesh.point_data
    actor = pv.Actor(mapper=hair_mapper(mesh, colors=colors))
    prop = actor.prop
    prop.color = look.color
    if shaded:
        prop.ambient, prop.diffuse, prop.specular = 0.0, 1.0, 0.0
    else:
        prop.ambient, prop.diffuse, prop.specular, prop.specular_power = 0.12, 0.85, 0.35, 24.0
    if lod == "lines" and mesh.n_lines:  # (the lines level is ribbons: mesh.lod.lines_mesh)
        width = float(mesh.field_data["line_width"][0]) if "line_width" in mesh.field_data else 1.0
        prop.line_width = width * line_scale
        prop.render_lines_as_tubes = True
    elif wireframe:
        prop.style = "wireframe"
        prop.line_width = line_scale
    else:
        prop.interpolation = "phong"
    if shaded:
        apply_hair_shader(actor)
    pl.add_actor(actor, name=HAIR_ACTOR, reset_camera=False, render=False)
    return actor


def colormap_actor(pl, mesh, *, lod, color_by, wireframe=False, line_scale=1.0):
    """The hair (:data:`HAIR_ACTOR`) coloured by point array ``color_by`` through a colormap.

    The colormaps are :data:`COLORMAPS`, under Phong lighting; ``s`` with a scalar bar.

    Parameters
    ----------
    pl : pyvista.Plotter
    mesh : pyvista.PolyData
        A level of detail, with point array ``color_by``.
    lod : {"full", "auto", "lines"}
    color_by : {"strand_id", "cluster_id", "s"}
    wireframe : bool, default: False
    line_scale : float, default: 1.0

    Returns
    -------
    pyvista.Actor
    """
    kwargs = dict(name=HAIR_ACTOR, ambient=0.12, diffuse=0.85, specular=0.35,
                  specular_power=24.0, smooth_shading=False, show_scalar_bar=False,
                  reset_camera=False)
    mesh = mesh.copy(deep=False)
    values = np.asarray(mesh.point_data[color_by])
    if color_by == "s":
        kwargs.update(scalars=values.astype(np.float32), cmap=COLORMAPS["s"], clim=(0.0, 1.0),
                      show_scalar_bar=True,
                      scalar_bar_args={"title": "s", "n_labels": 3, "fmt": "%.1f",
                                       "color": "black", "vertical": True,
                                       "position_x": 0.9, "position_y": 0.25,
                                       "height": 0.5, "width": 0.05})
    else:
        kwargs.update(scalars=(values % 10).astype(np.float32), cmap=COLORMAPS[color_by],
                      clim=(-0.5, 9.5), n_colors=10)
    if lod == "lines" and mesh.n_lines:
        width = float(mesh.field_data["line_width"][0]) if "line_width" in mesh.field_data else 1.0
        kwargs.update(line_width=width * line_scale, render_lines_as_tubes=True)
    elif wireframe:
        kwargs.update(style="wireframe", line_width=line_scale)
    actor = pl.add_mesh(mesh, **kwargs)
    if not mesh.n_lines and not wireframe:
        actor.prop.interpolation = "phong"
    return actor


def base_actor(pl, groom, look=None, *, density=None):
    """The base (:data:`BASE_ACTOR`), in the look's base colour.

    Darkened under the hair for hair shading with the groom's occlusion (the scalp takes the
    roots' colour there).

    Parameters
    ----------
    pl : pyvista.Plotter
    groom : hairvtk.Groom
        With a base (``groom.base``).
    look : hairvtk.view.look.Look, optional
    density : hairvtk.view.occlusion.Density, optional
        The groom's hair density, if made already.

    Returns
    -------
    pyvista.Actor
    """
    from .occlusion import base_occlusion, hair_density

    look = groom_look(look if look is not None else make_look(), groom)
    mesh = groom.base
    kwargs = dict(name=BASE_ACTOR, color=look.base_color)
    if look.shading == "hair" and look.occlusion == "groom" and groom.n_strands:
        kept = base_occlusion(groom, density if density is not None else hair_density(groom))
        mesh = mesh.copy(deep=False)
        # in the hair's shadow the scalp takes the roots' colour: dense hair reads as hair, not skin
        shadow = (1.0 - kept)[:, None]
        rgb = (np.asarray(look.base_color, dtype=np.float32)[None, :] * kept[:, None]
               + np.asarray(look.color, dtype=np.float32)[None, :] * (SCALP_TINT * shadow))
        mesh.point_data["BaseColor"] = np.clip(np.rint(rgb * 255), 0, 255).astype(np.uint8)
        kwargs = dict(name=BASE_ACTOR, scalars="BaseColor", rgb=True)
    actor = pl.add_mesh(mesh, ambient=0.15, diffuse=0.8, specular=0.1, smooth_shading=False,
                        reset_camera=False, **kwargs)
    actor.prop.interpolation = "phong"
    return actor


def moving_actor(pl, mesh, groom, look):
    """Add the ``"moving"`` level ``mesh`` as :data:`MOVING_ACTOR`, hidden, one pixel wide.

    ``mesh`` is :func:`hairvtk.mesh.lod.moving_mesh`'s; every point is in the hair's own
    root-to-tip colour and per-strand variation.

    Parameters
    ----------
    pl : pyvista.Plotter
    mesh : pyvista.PolyData
        The ``"moving"`` level of ``groom``.
    groom : hairvtk.Groom
    look : hairvtk.view.look.Look

    Returns
    -------
    pyvista.Actor
    """
    from .groom_colors import groom_point_colors

    colors = groom_point_colors(groom, look, np.asarray(mesh.point_data["strand_id"]),
                                np.asarray(mesh.point_data["s"]))
    with quiet(pl):
        actor = pl.add_mesh(mesh.copy(deep=False), name=MOVING_ACTOR, line_width=1.0,
                            ambient=0.4, diffuse=0.6, specular=0.0, reset_camera=False,
                            show_scalar_bar=False, scalars=colors, rgb=True)
    actor.SetVisibility(False)
    return actor


def enable_ssao(pl, groom) -> None:
    """Turn on pyvista's screen-space ambient occlusion (:data:`SSAO`), scaled to the groom.

    Parameters
    ----------
    pl : pyvista.Plotter
    groom : hairvtk.Groom
    """
    size = float(np.ptp(np.asarray(groom.spines).reshape(-1, 3), axis=0).max()) if groom.n_strands \
        else 1.0
    pl.enable_ssao(radius=SSAO["radius"] * size, bias=SSAO["bias"] * size,
                   kernel_size=SSAO["kernel_size"], blur=SSAO["blur"])
