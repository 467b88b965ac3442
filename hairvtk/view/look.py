"""How hair looks: colours, root-to-tip gradient, per-strand variation, occlusion, shading.

Everything here is numbers (numpy, scipy): what colour every point of a hair mesh gets and how
much of the light reaches it. :mod:`hairvtk.view.shading` turns them into an actor;
:mod:`hairvtk.view.figure`, the interactive window and the web view all call :func:`make_look`
with the user's options.

A :class:`Look` is validated once (every error names the option) and is the
same for the command line and Python:

- ``color``: the hair's colour at the root: a colour name, ``#rrggbb``, an RGB
  triple, or a palette name from :data:`PALETTES` (which also sets the tip).
  ``None`` (the default): the groom's own colour where it has one (a file's,
  :attr:`hairvtk.Groom.color`, see "The groom's own colour" below), else
  :data:`HAIR_COLOR`;
- ``tip_color``: the colour at the tip (default: the palette's, or the root
  colour lighter and less saturated, as sun-bleached ends are);
- ``color_spread``: per-strand variation, from 0 (none) to 1: each strand's
  value varies by up to ``+-color_spread`` (a fraction) and its hue by up to
  ``+-color_spread / 10`` of the hue circle, from a generator seeded with the
  groom's seed (same groom, same colours);
- ``base_color``, ``background``;
- ``shading``: ``"hair"`` (Kajiya-Kay along the strands' tangents, with the
  occlusion below) or ``"phong"`` (VTK's Phong lighting and one colour: the
  look before hair shading);
- ``occlusion``: ``"groom"`` (per point, from the groom itself, the default),
  ``"ssao"`` (pyvista's screen-space ambient occlusion) or ``"none"``.

**The groom's own colour.** A groom read from a file carries the file's colour and opacity as
point attributes (:attr:`hairvtk.Groom.color`, :attr:`~hairvtk.Groom.opacity`). Without
``color``, :func:`groom_look` makes the look for that groom: a groom of one colour (a ``.hair``
header's default colour, a ``constant`` ``displayColor``) is drawn exactly as ``color=`` that
colour would draw it (the lighter tip, the per-strand spread, the shading); colours that vary
(per point or per strand) are used as they are at every point, with the per-strand spread
around them and no tip of their own (the file has painted its own), blended to ``tip_color``
only when that is given. A ``color`` given wins over the file's. Opacity (kept whatever the
colour) is drawn as the alpha of every vertex: VTK blends the hair as translucent geometry
(order-independent, one pass; no slower here), the tubes of the ``full`` level of detail, whose
front and back both cover a pixel, get ``1 - sqrt(1 - opacity)`` each so that the strand shows
``opacity``; and the occlusion counts each strand's length times its opacity, so translucent
hair also darkens itself less.

The groom's occlusion (:func:`occlusion_samples`) darkens towards the root and inside dense
hair: the strands' length per unit volume is binned on a grid (cells of :data:`GRID` across the
groom, at least 4 strand radii), blurred, and turned into an optical depth
``tau = density x 2 r x reach`` over :data:`REACH` cells, minus a lone strand's own share; a
point keeps ``1 - DENSITY_OCCLUSION (1 - exp(-tau))`` of the light, times
``1 - ROOT_OCCLUSION c (1 - s)^2`` towards the root, where
``c = 1 - exp(-tau_root / ROOT_CROWD)`` says how crowded the root is (a lone strand is not
darkened). The base under the hair is darkened by the same density (the scalp in the hair's
shadow).
"""

from __future__ import annotations

import colorsys
import dataclasses
import math
import weakref
from dataclasses import dataclass

import numpy as np

from .._checks import check_choice, check_float, check_int

#: Warm brown hair (the root colour by default).
HAIR_COLOR = "#7b4a2a"
#: Light skin / wood tone for the base.
BASE_COLOR = "#e6c9a2"
#: Background of every picture.
BACKGROUND = "white"
#: Lighting models of the hair actor.
SHADINGS = ("hair", "phong")
#: Where the darkening inside the hair comes from.
OCCLUSIONS = ("groom", "ssao", "none")
#: Default per-strand spread (``color_spread``) for hair shading; phong has none.
COLOR_SPREAD = 0.12
#: Named hair palettes: root colour, tip colour.
PALETTES = {
    "brown": ("#6b3e22", "#a8754a"),
    "dark_brown": ("#3b2416", "#6e4a30"),
    "black": ("#1c1714", "#3e342d"),
    "blonde": ("#9c7a48", "#e3c88f"),
    "auburn": ("#6e2a17", "#b0573a"),
    "ginger": ("#9a4a1c", "#d98a4e"),
    "grey": ("#6d6a66", "#c9c6c0"),
}
#: Darkening at the root (fraction of the light lost at s = 0, falling off as (1 - s)^2).
ROOT_OCCLUSION = 0.45
#: Optical depth at the root at which the root term is at 63 % of its strength.
ROOT_CROWD = 0.3
#: Largest darkening inside dense hair (fraction of the light lost as tau grows).
DENSITY_OCCLUSION = 0.6
#: Largest darkening of the base under dense hair.
BASE_OCCLUSION = 0.75
#: Grid cells across the groom's largest extent for the density.
GRID = 48
#: Distance, in grid cells, over which the density's optical depth is taken.
REACH = 3.0
#: Gaussian blur of the binned density, in grid cells.
BLUR = 1.25


@dataclass(frozen=True)
class Look:  # numpydoc ignore=PR02
    """Validated picture options (see the module text); colours are RGB floats in [0, 1].

    Make one with :func:`make_look` (the defaults there: a lighter tip and a
    spread for hair shading); the field defaults here are only the plain values.

    Parameters
    ----------
    color, tip_color : (3,) tuple of float
        The hair's colour at the root and at the tip.
    color_spread : float, default: 0.0
        Per-strand variation, 0 to 1.
    base_color, background : (3,) tuple of float
    shading : {"hair", "phong"}, default: "hair"
    occlusion : {"groom", "ssao", "none"}, default: "groom"
    seed : int, optional
        Seed of the per-strand variation (None: the groom's own seed, or 0).
    own_color : bool, default: False
        Whether the groom's own colour (:attr:`hairvtk.Groom.color`), where it has one, takes
        the place of ``color`` (``make_look(color=None)``; see :func:`groom_look`).
    own_tip : bool, default: False
        With ``own_color``: whether the tip follows that colour (no ``tip_color`` given).
    """

    color: tuple = (0.482, 0.290, 0.165)
    tip_color: tuple = (0.482, 0.290, 0.165)
    color_spread: float = 0.0
    base_color: tuple = (0.902, 0.788, 0.635)
    background: tuple = (1.0, 1.0, 1.0)
    shading: str = "hair"
    occlusion: str = "groom"
    seed: int | None = None
    own_color: bool = False
    own_tip: bool = False

    @property
    def graded(self) -> bool:  # numpydoc ignore=RT01
        """Whether the hair needs per-point colours (a gradient or a spread)."""
        return self.color_spread > 0 or not np.allclose(self.color, self.tip_color)

    def to_dict(self) -> dict:
        """Plain JSON-ready values (colours as ``#rrggbb``), for PNG metadata and hashes.

        Returns
        -------
        dict
            Every field but ``own_tip``.
        """
        return {"color": to_hex(self.color), "tip_color": to_hex(self.tip_color),
                "color_spread": self.color_spread, "base_color": to_hex(self.base_color),
                "background": to_hex(self.background), "shading": self.shading,
                "occlusion": self.occlusion, "seed": self.seed, "own_color": self.own_color}


def to_hex(rgb) -> str:
    """``(r, g, b)`` floats in [0, 1] as ``#rrggbb``.

    Parameters
    ----------
    rgb : (3,) sequence of float
        Clipped to [0, 1].

    Returns
    -------
    str
    """
    return "#" + "".join(f"{int(round(255 * min(1.0, max(0.0, c)))):02x}" for c in rgb)


def parse_color(value, name: str) -> tuple:
    """An RGB float triple from a colour name, ``#rgb``, ``#rrggbb`` or a triple.

    Text is read by :func:`hairvtk.values.parse_color` (as the command line and the web page
    read it: ``R,G,B`` from 0 to 1, a five-digit hex refused); a sequence of three numbers as
    pyvista reads it (floats from 0 to 1, integers from 0 to 255).

    Parameters
    ----------
    value : str or (3,) sequence of float or int
    name : str
        The option the errors name.

    Returns
    -------
    (3,) tuple of float
        In [0, 1], rounded to 3 decimals.

    Raises
    ------
    ValueError
        Naming ``name`` and the value (``hairvtk.values.TextError`` for text).

    Examples
    --------
    >>> parse_color("#ff8000", "color")
    (1.0, 0.502, 0.0)
    >>> parse_color("plaid", "tip_color")  # doctest: +NORMALIZE_WHITESPACE
    Traceback (most recent call last):
    ...
    hairvtk.values.TextError: tip_color must be a colour (a name, #rgb, #rrggbb, or R,G,B
    with each from 0 to 1), got 'plaid'
    """
    if isinstance(value, str):
        from ..values import parse_color as parse_text

        return tuple(round(c, 3) for c in parse_text(value, name))
    import pyvista as pv

    try:
        color = pv.Color(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a colour (a name, #rgb, #rrggbb or an RGB triple), "
                         f"got {value!r}"[:200]) from None
    return tuple(round(c, 3) for c in color.float_rgb)


def _lighter(rgb) -> tuple:
    """The default tip: the root colour lighter and a little less saturated."""
    h, s, v = colorsys.rgb_to_hsv(*rgb)
    return tuple(round(c, 3) for c in colorsys.hsv_to_rgb(h, s * 0.9, min(1.0, v * 1.22 + 0.03)))


def make_look(*, color=None, tip_color=None, color_spread=None, base_color=None, background=None,
              shading: str = "hair", occlusion: str | None = None, seed=None) -> Look:
    """A validated :class:`Look` from the picture options (``None``: the default).

    Parameters
    ----------
    color : str or (3,) sequence, optional
        The root colour: a colour (:func:`parse_color`) or a name of :data:`PALETTES` (which
        sets the tip too). None: the groom's own colour where it has one (``own_color``,
        :func:`groom_look`), else :data:`HAIR_COLOR`.
    tip_color : str or (3,) sequence, optional
        Default: the palette's, or (hair shading) the root colour lighter and less saturated.
    color_spread : float, optional
        Per-strand variation, 0 to 1 (default: :data:`COLOR_SPREAD` for hair shading, 0 for
        phong).
    base_color : str or (3,) sequence, optional
        Default: :data:`BASE_COLOR`.
    background : str or (3,) sequence, optional
        Default: :data:`BACKGROUND`.
    shading : {"hair", "phong"}, default: "hair"
    occlusion : {"groom", "ssao", "none"}, optional
        Default: ``"groom"`` for hair shading, ``"none"`` for phong.
    seed : int >= 0, optional
        Seed of the per-strand variation (default: the groom's).

    Returns
    -------
    Look

    Raises
    ------
    ValueError
        Naming the option and the value (``TypeError`` for a number that is not one).

    Examples
    --------
    >>> look = make_look(color="blonde")
    >>> to_hex(look.color), to_hex(look.tip_color), look.shading, look.own_color
    ('#9c7a48', '#e3c88f', 'hair', False)
    >>> make_look().own_color   # a file's own colour, else the default brown
    True
    >>> make_look(shading="phong").graded   # today's single colour
    False
    >>> make_look(color_spread=2)
    Traceback (most recent call last):
    ...
    ValueError: color_spread must be <= 1.0, got 2.0
    """
    shading = check_choice(shading, "shading", SHADINGS)
    if occlusion is None:
        occlusion = "groom" if shading == "hair" else "none"
    occlusion = check_choice(occlusion, "occlusion", OCCLUSIONS)
    palette_tip = None
    if color is None:
        root = parse_color(HAIR_COLOR, "color")
    elif isinstance(color, str) and color.strip().lower() in PALETTES:
        root, palette_tip = (parse_color(c, "color") for c in PALETTES[color.strip().lower()])
    else:
        root = parse_color(color, "color")
    if tip_color is not None:
        tip = parse_color(tip_color, "tip_color")
    elif palette_tip is not None:
        tip = palette_tip
    else:
        tip = _lighter(root) if shading == "hair" else root
    if color_spread is None:
        color_spread = COLOR_SPREAD if shading == "hair" else 0.0
    color_spread = check_float(color_spread, "color_spread", minimum=0.0, maximum=1.0)
    base = parse_color(BASE_COLOR if base_color is None else base_color, "base_color")
    back = parse_color(BACKGROUND if background is None else background, "background")
    if seed is not None:
        seed = check_int(seed, "seed", minimum=0)
    return Look(root, tip, color_spread, base, back, shading, occlusion, seed,
                own_color=color is None, own_tip=color is None and tip_color is None)


def as_look(look=None, **options) -> Look:
    """``look`` itself (a :class:`Look`), or :func:`make_look` of the options.

    Parameters
    ----------
    look : Look, optional
    **options
        :func:`make_look`'s, when ``look`` is None.

    Returns
    -------
    Look

    Raises
    ------
    TypeError
        For a ``look`` that is not a :class:`Look`.
    """
    if look is None:
        return make_look(**options)
    if not isinstance(look, Look):
        raise TypeError(f"look must be a hairvtk.view.look.Look (from make_look), got "
                        f"{type(look).__name__}")
    return look


# ------------------------------------------------------------------ colours


def strand_colors(look: Look, n_strands: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Root and tip colour of every strand, ``(n_strands, 3)`` float32 each, with the spread.

    The spread draws two uniforms in ``[-1, 1]`` per strand from
    ``numpy.random.default_rng(seed)``: one scales the value (brightness) by
    ``1 + color_spread u``, the other turns the hue by ``color_spread v / 10``;
    root and tip move together, so a strand keeps its own shade along its length.

    Parameters
    ----------
    look : Look
    n_strands : int
    seed : int, default: 0

    Returns
    -------
    roots, tips : (n_strands, 3) float32 ndarray
        RGB in [0, 1].
    """
    from matplotlib.colors import hsv_to_rgb, rgb_to_hsv

    ends = np.array([look.color, look.tip_color], dtype=float)  # (2, 3)
    out = np.broadcast_to(ends[:, None, :], (2, n_strands, 3)).copy()
    if look.color_spread > 0 and n_strands:
        draws = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n_strands, 2))
        hsv = rgb_to_hsv(np.clip(out, 0.0, 1.0))
        hsv[..., 0] = (hsv[..., 0] + look.color_spread * 0.1 * draws[:, 1]) % 1.0
        hsv[..., 2] = np.clip(hsv[..., 2] * (1.0 + look.color_spread * draws[:, 0]), 0.0, 1.0)
        out = hsv_to_rgb(hsv)
    return out[0].astype(np.float32), out[1].astype(np.float32)


def gradient(s) -> np.ndarray:
    """Weight of the tip colour at ``s`` (0 root, 1 tip): a smoothstep, flat at root and tip.

    Parameters
    ----------
    s : array_like
        Clipped to [0, 1].

    Returns
    -------
    float32 ndarray
        ``3 s^2 - 2 s^3``, the shape of ``s``.
    """
    s = np.clip(np.asarray(s, dtype=np.float32), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


#: Points coloured per block (the float64 temporaries stay a few MiB).
COLOR_BLOCK = 65536


def point_colors(look: Look, strand_id, s, n_strands: int, seed: int = 0) -> np.ndarray:
    """RGB ``(n_points, 3)`` uint8 for mesh points of strands ``strand_id`` at ``s``.

    Parameters
    ----------
    look : Look
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like
        Each point's parameter along its strand, 0 at the root.
    n_strands : int
    seed : int, default: 0
        As for :func:`strand_colors`.

    Returns
    -------
    (n_points, 3) uint8 ndarray
    """
    roots, tips = strand_colors(look, n_strands, seed)
    strand_id, s = np.asarray(strand_id), np.asarray(s)
    out = np.empty((len(strand_id), 3), dtype=np.uint8)
    _blend(roots, tips, strand_id, s, out)
    return out


def sample_colors(look: Look, n_strands: int, samples_along: int, seed: int = 0, *,
                  samples=None) -> np.ndarray:
    """RGB ``(n_strands * samples_along, 3)`` uint8 at every spine sample, strand by strand.

    The values of :func:`point_colors` for the spine samples' strand ids and
    ``s``, without making those arrays (blocks of strands).

    Parameters
    ----------
    look : Look
    n_strands, samples_along : int
    seed : int, default: 0
    samples : array_like of int, optional
        Indices of spine samples: at those samples only, ``(n_strands * len(samples), 3)``.

    Returns
    -------
    (n_strands * samples_along, 3) uint8 ndarray
    """
    roots, tips = strand_colors(look, n_strands, seed)
    s = _parameters(samples_along, samples)
    m = len(s)
    out = np.empty((n_strands * m, 3), dtype=np.uint8)
    per = max(1, COLOR_BLOCK // m)
    for start in range(0, n_strands, per):
        stop = min(n_strands, start + per)
        _blend(roots, tips, np.repeat(np.arange(start, stop), m), np.tile(s, stop - start),
               out[start * m:stop * m])
    return out


def _blend(roots, tips, strand_id, s, out):
    """Root-to-tip colours of points ``strand_id`` at ``s`` into ``out`` (uint8), in blocks."""
    for start in range(0, len(strand_id), COLOR_BLOCK):  # blocks: bounded temporaries
        rows = slice(start, start + COLOR_BLOCK)
        ids, w = strand_id[rows], gradient(s[rows])[:, None]
        rgb = roots[ids] * (1.0 - w) + tips[ids] * w
        out[rows] = np.clip(np.rint(rgb * 255.0), 0, 255)


# ------------------------------------------------------------------ the groom's own colour


def own_color(groom):
    """The groom's colour clipped to [0, 1]: ``None``, ``(3,)`` if uniform, or ``(n_points, 3)``.

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    (3,) or (n_points, 3) ndarray, or None
        None for a groom without a colour (or without strands).
    """
    color = getattr(groom, "color", None)
    if color is None or groom.n_strands == 0:
        return None
    color = np.asarray(color)
    if color.strides[0] == 0 or np.all(color == color[0]):  # a broadcast view: one colour
        return np.clip(np.asarray(color[0], dtype=float), 0.0, 1.0)
    return np.clip(color, 0.0, 1.0)


def groom_look(look: Look, groom) -> Look:
    """The look as drawn for ``groom``: with ``own_color``, its colour in place of ``color``.

    A groom of one colour gets that colour as ``color`` (read as
    :func:`parse_color` reads a triple) and, unless a tip colour was given, the tip
    :func:`make_look` gives that colour; so it is drawn as ``color=`` it. For
    colours that vary, ``color`` is their mean at the roots (the base's tint
    under the hair, the actor's colour); the points get their own colours
    (:func:`groom_sample_colors`).

    Parameters
    ----------
    look : Look
    groom : hairvtk.Groom

    Returns
    -------
    Look
        ``look`` itself without ``own_color`` or a colour of the groom's.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import Groom
    >>> groom = Groom.from_curves(np.arange(12.0).reshape(4, 3), [2, 2], color=(0.9, 0.8, 0.5))
    >>> look = groom_look(make_look(), groom)
    >>> to_hex(look.color), to_hex(look.tip_color)
    ('#e6cc80', '#ffe599')
    >>> to_hex(groom_look(make_look(color="black"), groom).color)   # a colour given wins
    '#1c1714'
    """
    if not look.own_color:
        return look
    color = own_color(groom)
    if color is None:
        return look
    # as make_look reads a colour (8 bits a channel), so one colour draws as color= it does
    root = parse_color(tuple(float(c) for c in (
        color if color.ndim == 1 else color[groom.strands.offsets[:-1]].mean(axis=0))), "color")
    tip = look.tip_color
    if look.own_tip:
        tip = _lighter(root) if look.shading == "hair" else root
    return dataclasses.replace(look, color=root, tip_color=tip)


def _parameters(samples_along: int, samples=None) -> np.ndarray:
    """The spine samples' parameters along the strand (those of indices ``samples`` only)."""
    from ..groom.tubes import along_parameters

    t = along_parameters(samples_along)
    return t if samples is None else t[np.asarray(samples)]


def varying_colors(groom, look: Look, samples=None) -> np.ndarray | None:
    """The groom's own colours at every spine sample, ``(n_strands, samples_along, 3)``.

    When the look takes them and they vary (else ``None``): the B-spline of the point colours
    over the centreline's knots, as the radius is (:attr:`hairvtk.Groom.spine_radius`).

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    samples : array_like of int, optional
        Indices of spine samples: at those samples only.

    Returns
    -------
    (n_strands, samples_along, 3) ndarray or None
        In [0, 1].
    """
    from ..groom.tubes import sample_centerlines

    if not look.own_color:
        return None
    color = own_color(groom)
    if color is None or color.ndim == 1:
        return None
    t = _parameters(groom.samples_along, samples)
    return np.clip(sample_centerlines(groom.strands, color, t), 0.0, 1.0)


def sample_opacity(groom, samples=None) -> np.ndarray | None:
    """The groom's own opacity at every spine sample, ``(n_strands, samples_along)`` in [0, 1].

    Parameters
    ----------
    groom : hairvtk.Groom
    samples : array_like of int, optional
        Indices of spine samples: at those samples only.

    Returns
    -------
    (n_strands, samples_along) ndarray or None
        None when the groom has no opacity, or every point is opaque.
    """
    from ..groom.tubes import sample_centerlines

    opacity = getattr(groom, "opacity", None)
    if opacity is None or groom.n_strands == 0:
        return None
    opacity = np.asarray(opacity, dtype=float)
    if np.all(opacity >= 1.0):
        return None
    t = _parameters(groom.samples_along, samples)
    if opacity.strides[0] == 0 or np.all(opacity == opacity[0]):
        return np.full((groom.n_strands, len(t)), float(np.clip(opacity[0], 0, 1)))
    return np.clip(sample_centerlines(groom.strands, opacity, t), 0.0, 1.0)


def _own_sample_colors(look: Look, colors, seed: int, t) -> np.ndarray:
    """RGB uint8 ``(n * m, 3)`` from the groom's colours at the samples ``(n, m, 3)``.

    Of parameters ``t``: blended to a given tip, then the per-strand spread (:func:`strand_colors`).
    """
    from matplotlib.colors import hsv_to_rgb, rgb_to_hsv

    n, m, _ = colors.shape
    out = np.array(colors, dtype=float)
    if not look.own_tip:
        w = gradient(t).astype(float)[None, :, None]
        out = out * (1.0 - w) + np.asarray(look.tip_color, dtype=float) * w
    if look.color_spread > 0 and n:
        draws = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n, 2))
        hsv = rgb_to_hsv(np.clip(out, 0.0, 1.0))
        hsv[..., 0] = (hsv[..., 0] + look.color_spread * 0.1 * draws[:, 1, None]) % 1.0
        hsv[..., 2] = np.clip(hsv[..., 2] * (1.0 + look.color_spread * draws[:, 0, None]), 0.0, 1.0)
        out = hsv_to_rgb(hsv)
    return np.clip(np.rint(out.reshape(n * m, 3) * 255.0), 0, 255).astype(np.uint8)


#: The last groom's colour table, ``(weakref to the groom, look, layers, table)``: at
#: ``auto`` every stop of the camera makes the same groom's still mesh again, and a groom's
#: own colours cost the table's HSV spread at every sample each time.
_last_table = None


def _kept_table(groom, look: Look, layers: int):
    """The kept table (:data:`_last_table`) if it is ``groom``'s for ``look`` and ``layers``."""
    last = _last_table
    if last is not None and last[0]() is groom and last[1] == look and last[2] == layers:
        return last[3]
    return None


def groom_sample_colors(groom, look: Look, *, layers: int = 1) -> np.ndarray:
    """The hair's colours at every spine sample of ``groom`` (read-only).

    The look's gradient and spread (:func:`sample_colors`), around the groom's own colours
    where the look takes them (:func:`groom_look`). The last groom's table is kept and given
    again for the same groom, look and ``layers``.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    layers : int, default: 1
        Surfaces a ray crosses per strand (2 for closed tubes): each gets an alpha of
        ``1 - (1 - opacity)^(1 / layers)``.

    Returns
    -------
    (n_strands * samples_along, 3 or 4) uint8 ndarray
        RGB, or RGBA when the groom has an opacity below 1 (the alpha its opacity).
    """
    global _last_table
    look = groom_look(look, groom)
    kept = _kept_table(groom, look, layers)
    if kept is not None:
        return kept
    table = _sample_color_table(groom, look, layers)
    table.flags.writeable = False
    _last_table = (weakref.ref(groom), look, layers, table)
    return table


def _sample_color_table(groom, look: Look, layers: int, samples=None) -> np.ndarray:
    """:func:`groom_sample_colors`' table (at spine samples ``samples`` only, if given)."""
    n, m = groom.n_strands, groom.samples_along
    seed = groom_seed(groom, look)
    colors = varying_colors(groom, look, samples)
    if colors is None:
        rgb = sample_colors(look, n, m, seed, samples=samples)
    else:
        rgb = _own_sample_colors(look, colors, seed, _parameters(m, samples))
    opacity = sample_opacity(groom, samples)
    if opacity is None:
        return rgb
    alpha = opacity.reshape(-1)
    if layers > 1:
        alpha = 1.0 - (1.0 - alpha) ** (1.0 / layers)
    rgba = np.empty((len(rgb), 4), dtype=np.uint8)
    rgba[:, :3] = rgb
    rgba[:, 3] = np.clip(np.rint(alpha * 255.0), 0, 255)
    return rgba


def has_own_values(groom, look: Look) -> bool:
    """Whether the points need colours of their own: taken own colours that vary, or opacity < 1.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look

    Returns
    -------
    bool
    """
    color = own_color(groom) if look.own_color else None
    return (color is not None and color.ndim == 2) or sample_opacity(groom) is not None


def groom_point_colors(groom, look: Look, strand_id, s, *, layers: int = 1) -> np.ndarray:
    """:func:`groom_sample_colors` at mesh points of strands ``strand_id`` at ``s``.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like
    layers : int, default: 1
        As for :func:`groom_sample_colors`.

    Returns
    -------
    (n_points, 3 or 4) uint8 ndarray
        :func:`point_colors` itself if the groom has no own colours or opacity.
    """
    look = groom_look(look, groom)
    if not has_own_values(groom, look):
        return point_colors(look, strand_id, s, groom.n_strands, groom_seed(groom, look))
    n, m = groom.n_strands, groom.samples_along
    if _kept_table(groom, look, layers) is None and n and on_samples(s, m):
        # on a few of the spine samples (the moving mesh's 7): a table of those alone
        index = np.rint(np.asarray(s, dtype=np.float32) * np.float32(m - 1)).astype(np.int64)
        present = np.zeros(m, dtype=bool)
        present[index] = True
        used = np.flatnonzero(present)
        if 0 < 2 * len(used) <= m:
            table = _sample_color_table(groom, look, layers, used)
            column = np.cumsum(present) - 1  # each used sample's column in that table
            return table[np.asarray(strand_id, dtype=np.int64) * len(used) + column[index]]
    table = groom_sample_colors(groom, look, layers=layers)
    table = table.reshape(n, m, -1).astype(np.float32)
    out = np.empty((len(np.asarray(s)), table.shape[2]), dtype=np.uint8)
    for i in range(table.shape[2]):  # over the 3 or 4 channels
        out[:, i] = np.clip(np.rint(point_values(table[..., i], strand_id, s)), 0, 255)
    return out


def groom_seed(groom, look: Look) -> int:
    """The variation's seed: the look's, else the groom's parameters' seed, else 0.

    Parameters
    ----------
    groom : hairvtk.Groom
    look : Look

    Returns
    -------
    int
    """
    if look.seed is not None:
        return look.seed
    params = getattr(groom, "params", None)
    return int(params.seed) if params is not None else 0


# ------------------------------------------------------------------ occlusion


@dataclass(frozen=True)
class Density:  # numpydoc ignore=PR02
    """Hair length per unit volume on a grid, blurred; looked up by :meth:`tau`.

    Parameters
    ----------
    grid : (nx, ny, nz) float32 ndarray
        Length per unit volume in each cell.
    origin : (3,) ndarray
        The corner of the grid's first cell.
    cell : float
        The cells' side.
    radius : float
        The median strand radius.
    """

    grid: np.ndarray  # (nx, ny, nz) float32, length per unit volume
    origin: np.ndarray  # (3,)
    cell: float
    radius: float  # median strand radius

    def sigma(self, points) -> np.ndarray:
        """Extinction (projected strand area per unit volume) at ``points`` ``(k, 3)``.

        Parameters
        ----------
        points : (k, 3) array_like

        Returns
        -------
        (k,) float64 ndarray
            The grid interpolated (trilinear) times the strand diameter.
        """
        from scipy.ndimage import map_coordinates

        points = np.asarray(points, dtype=float)
        out = np.empty(len(points))
        for start in range(0, len(points), COLOR_BLOCK):  # blocks: bounded temporaries
            coords = ((points[start:start + COLOR_BLOCK] - self.origin) / self.cell - 0.5).T
            out[start:start + COLOR_BLOCK] = map_coordinates(self.grid, coords, order=1,
                                                             mode="nearest")
        return out * (2.0 * self.radius)

    def tau(self, points) -> np.ndarray:
        """Optical depth over :data:`REACH` cells at ``points``, less a lone strand's own share.

        Parameters
        ----------
        points : (k, 3) array_like

        Returns
        -------
        (k,) float64 ndarray
            At least 0.
        """
        reach = REACH * self.cell
        lone = 2.0 * self.radius / (2.0 * math.pi * (BLUR * self.cell) ** 2)
        return np.maximum(self.sigma(points) * reach - lone * reach, 0.0)


def hair_density(groom) -> Density | None:
    """The strands' blurred length density (``None`` for a groom without strands).

    Parameters
    ----------
    groom : hairvtk.Groom

    Returns
    -------
    Density or None
    """
    if groom.n_strands == 0:
        return None
    points = np.asarray(groom.spines, dtype=float).reshape(-1, 3)
    layout = density_layout(points.min(axis=0), points.max(axis=0),
                            float(np.median(groom.spine_radius)))
    return finish_density(length_grid(groom, layout), layout)


def density_layout(low, high, radius: float) -> tuple:
    """The grid of spines in ``low..high``, median ``radius``: ``(origin, cell, shape, radius)``.

    Cells of :data:`GRID` across the largest extent, at least 4 radii, 3 cells of pad on
    each side.

    Parameters
    ----------
    low, high : (3,) array_like
        The spines' bounding box.
    radius : float
        The median strand radius.

    Returns
    -------
    tuple
        ``(origin, cell, shape, radius)``: a ``(3,)`` ndarray, a float, three ints, a float.
    """
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    cell = max(float((high - low).max()) / GRID, 4.0 * radius, 1e-9)
    shape = np.ceil((high - low) / cell).astype(int) + 1 + 2 * 3  # 3 cells of pad each side
    return low - 3 * cell, cell, tuple(int(n) for n in shape), float(radius)


def length_grid(groom, layout) -> np.ndarray:
    """The strands' length in each cell of ``layout`` (flat, unblurred; chunks' grids add up).

    Parameters
    ----------
    groom : hairvtk.Groom
        Its length times its opacity, where it has one.
    layout : tuple
        From :func:`density_layout`.

    Returns
    -------
    (prod(shape),) float64 ndarray
    """
    origin, cell, shape = layout[0], layout[1], np.asarray(layout[2])
    spines = np.asarray(groom.spines, dtype=float)  # (n, m, 3)
    (n, m, _), per = spines.shape, max(1, COLOR_BLOCK // spines.shape[1])
    flat, length = np.empty((n, m), dtype=np.intp), np.zeros((n, m))
    for start in range(0, n, per):
        block = spines[start:start + per]
        segment = np.linalg.norm(np.diff(block, axis=1), axis=-1)  # (b, m-1)
        length[start:start + per, :-1] += 0.5 * segment
        length[start:start + per, 1:] += 0.5 * segment
        index = np.clip(((block.reshape(-1, 3) - origin) / cell).astype(int), 0, shape - 1)
        flat[start:start + per] = np.ravel_multi_index(index.T, shape).reshape(-1, m)
    opacity = sample_opacity(groom)
    if opacity is not None:  # a translucent strand blocks that share of the light
        length *= opacity
    return np.bincount(flat.ravel(), weights=length.ravel(), minlength=int(np.prod(shape)))


def finish_density(grid, layout) -> Density:
    """The :class:`Density` of a :func:`length_grid` (blurred, per unit volume).

    Parameters
    ----------
    grid : array_like
        :func:`length_grid`'s (or the sum of several).
    layout : tuple
        The :func:`density_layout` it was binned on.

    Returns
    -------
    Density
    """
    from scipy.ndimage import gaussian_filter

    origin, cell, shape, radius = layout
    grid = gaussian_filter(np.asarray(grid).reshape(shape) / cell**3, BLUR, mode="constant")
    return Density(grid.astype(np.float32), origin, cell, radius)


def occlusion_samples(groom, density: Density | None = None) -> np.ndarray:
    """Light kept at every spine sample, ``(n_strands, samples_along)`` float32 in (0, 1].

    Parameters
    ----------
    groom : hairvtk.Groom
    density : Density, optional
        The hair density (default: :func:`hair_density` of ``groom``).

    Returns
    -------
    (n_strands, samples_along) float32 ndarray

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=20, strands_per_cluster=20, parts=5, base="sphere"))
    >>> ao = occlusion_samples(groom)
    >>> bool(ao[:, 0].mean() < ao[:, -1].mean() <= 1.0)   # darker at the roots
    True
    """
    from ..groom.tubes import along_parameters

    n, m = groom.n_strands, groom.samples_along
    s = along_parameters(m)
    if density is None:
        density = hair_density(groom)
    if density is None:
        return np.ones((n, m), dtype=np.float32)
    spines = groom.spines
    out = np.empty((n, m), dtype=np.float32)
    per = max(1, COLOR_BLOCK // m)
    for start in range(0, n, per):  # blocks of strands: bounded float64 temporaries
        block = spines[start:start + per]
        tau = density.tau(block.reshape(-1, 3)).reshape(len(block), m)
        # root term as strong as the hair about the root is dense (a lone strand keeps its light)
        crowd = 1.0 - np.exp(-tau[:, :1] / ROOT_CROWD)
        out[start:start + per] = ((1.0 - ROOT_OCCLUSION * crowd * (1.0 - s) ** 2)
                                  * (1.0 - DENSITY_OCCLUSION * (1.0 - np.exp(-tau))))
    return out


def on_samples(s, samples_along: int) -> bool:
    """Whether each ``s`` is one of the ``samples_along`` spine samples, within 1e-3 of a step.

    Parameters
    ----------
    s : array_like
    samples_along : int

    Returns
    -------
    bool
    """
    s = np.asarray(s)
    scale = np.float32(samples_along - 1)
    for rows in _blocks(len(s)):  # blocks: no temporaries the size of the mesh
        position = np.asarray(s[rows], dtype=np.float32) * scale
        np.abs(np.subtract(position, np.rint(position), out=position), out=position)
        if position.size and position.max() > 1e-3:
            return False
    return True


def gather_samples(tables, strand_id, s, samples_along: int) -> list:
    """Values per spine sample at mesh points, one array per table.

    Each point's flat index ``strand * samples_along + sample`` is made and used block by
    block (the points' index is never made whole).

    Parameters
    ----------
    tables : sequence of ndarray
        Each ``(n_strands * samples_along, ...)``.
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like
        On the samples (:func:`on_samples`).
    samples_along : int

    Returns
    -------
    list of ndarray
        Each ``(n_points, ...)``, of its table's dtype.
    """
    strand_id, s = np.asarray(strand_id), np.asarray(s)
    dtype = _index_dtype(strand_id, samples_along)
    outs = [np.empty((len(s),) + table.shape[1:], dtype=table.dtype) for table in tables]
    for rows in _blocks(len(s)):
        flat = _sample_index(strand_id[rows], s[rows], samples_along, dtype)
        for table, out in zip(tables, outs):
            np.take(table, flat, axis=0, out=out[rows])
    return outs


def _blocks(n: int):
    return (slice(start, start + COLOR_BLOCK) for start in range(0, n, COLOR_BLOCK))


def _index_dtype(strand_id, samples_along: int):
    return np.int32 if (int(strand_id.max(initial=0)) + 1) * samples_along < 2**31 else np.int64


def _sample_index(strand_id, s, samples_along: int, dtype) -> np.ndarray:
    flat = strand_id.astype(dtype)
    flat *= samples_along
    flat += np.rint(np.asarray(s, dtype=np.float32) * np.float32(samples_along - 1)).astype(dtype)
    return flat


def point_values(samples, strand_id, s) -> np.ndarray:
    """Values at the spine samples ``(n, m)`` interpolated to mesh points (``strand_id``, ``s``).

    Parameters
    ----------
    samples : (n, m) array_like
    strand_id : (n_points,) array_like of int
    s : (n_points,) array_like

    Returns
    -------
    (n_points,) float32 ndarray
        Linear in ``s`` between samples.
    """
    samples = np.asarray(samples, dtype=np.float32)
    m = samples.shape[1]
    position = np.clip(np.asarray(s, dtype=np.float32), 0.0, 1.0) * (m - 1)
    first = np.minimum(position.astype(np.int64), m - 2)
    frac = position - first
    strand_id = np.asarray(strand_id)
    return samples[strand_id, first] * (1.0 - frac) + samples[strand_id, first + 1] * frac


def base_occlusion(groom, density: Density | None) -> np.ndarray | None:
    """Light kept at every base vertex under the hair (``None`` without a base).

    Parameters
    ----------
    groom : hairvtk.Groom
    density : Density or None
        The hair density (None: no darkening).

    Returns
    -------
    (n_base_points,) float32 ndarray or None
    """
    if groom.shape is None:
        return None
    points = np.asarray(groom.shape.points, dtype=float)
    if density is None:
        return np.ones(len(points), dtype=np.float32)
    lifted = points + np.asarray(groom.shape.normals, dtype=float) * density.cell
    tau = 1.5 * density.tau(lifted)
    return (1.0 - BASE_OCCLUSION * (1.0 - np.exp(-tau))).astype(np.float32)
