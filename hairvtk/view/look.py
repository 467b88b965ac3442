"""How hair looks: colours, root-to-tip gradient, per-strand variation, occlusion, shading.

Everything here is numbers (numpy, scipy): what colour every point of a hair mesh gets and how
much of the light reaches it. :mod:`hairvtk.view.shading` turns them into an actor;
:mod:`hairvtk.view.figure`, the interactive window and the web view all call :func:`make_look`
with the user's options. The colours laid on a groom's spine samples and mesh points are in
:mod:`hairvtk.view.groom_colors`, the groom's occlusion in :mod:`hairvtk.view.occlusion`.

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
  occlusion of :mod:`hairvtk.view.occlusion`) or ``"phong"`` (VTK's Phong lighting
  and one colour: the look before hair shading);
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
"""

from __future__ import annotations

import colorsys
import dataclasses
from dataclasses import dataclass

import numpy as np

from .._checks import check_choice, check_float, check_int
from .spine_samples import COLOR_BLOCK, sample_parameters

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


def strand_colors(look: Look, n_strands: int, seed: int = 0, *,
                  span=None) -> tuple[np.ndarray, np.ndarray]:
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
    span : (int, int), optional
        ``(start, stop)``: strands ``start .. stop - 1`` alone, the same values as
        those rows of all of them (their draws alone,
        :func:`hairvtk.groom.samplers.uniform_rows`): a chunk of a large groom holds
        its own rows, not the groom's. Default: every strand.

    Returns
    -------
    roots, tips : (n_strands, 3) float32 ndarray
        RGB in [0, 1] (``stop - start`` rows with ``span``).
    """
    from matplotlib.colors import hsv_to_rgb, rgb_to_hsv

    from ..groom.samplers import uniform_rows

    start, stop = (0, n_strands) if span is None else span
    ends = np.array([look.color, look.tip_color], dtype=float)  # (2, 3)
    out = np.broadcast_to(ends[:, None, :], (2, stop - start, 3)).copy()
    if look.color_spread > 0 and stop > start:
        # Generator.uniform(-1, 1) is -1 + 2 u of the stream's doubles u: the same bits
        draws = -1.0 + 2.0 * uniform_rows(np.random.default_rng(seed), n_strands,
                                          (start, stop), 2)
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
                  samples=None, span=None) -> np.ndarray:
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
    span : (int, int), optional
        ``(start, stop)``: the rows of strands ``start .. stop - 1`` alone
        (:func:`strand_colors`). Default: every strand.

    Returns
    -------
    (n_strands * samples_along, 3) uint8 ndarray
        (``(stop - start) * samples_along`` rows with ``span``.)
    """
    roots, tips = strand_colors(look, n_strands, seed, span=span)
    s = sample_parameters(samples_along, samples)
    m = len(s)
    n_strands = len(roots)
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
    (:func:`~hairvtk.view.groom_colors.groom_sample_colors`).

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
