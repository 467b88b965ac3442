"""What the commands share: the parser, one-line errors, plain help, the picture options, outputs.

The values themselves are read by :mod:`hairvtk.values` (the web page reads
its values there too); this module only says which options exist and hands
their text over.
"""

from __future__ import annotations

import argparse
import re

from ..mesh.lod import LODS
from ..values import option_message, parse_camera, parse_float, parse_window_size
from ..view.options import DEFAULT_WINDOW

PROG = "hairvtk"


class CommandError(Exception):
    """Bad command-line input: printed as one line, exit status 2."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors raised as :class:`CommandError`.

    Parameters
    ----------
    prog, usage, description, epilog, parents, formatter_class, prefix_chars, \
fromfile_prefix_chars, argument_default, conflict_handler, add_help, allow_abbrev, \
exit_on_error : optional
        As for :class:`argparse.ArgumentParser`.
    """

    def error(self, message):
        """Raise the parser's error as a :class:`CommandError` that names ``--help``.

        Parameters
        ----------
        message : str
            argparse's message (the option or value it refused).

        Raises
        ------
        CommandError
            Always: the message and where to look.
        """
        raise CommandError(f"{message} (see '{self.prog} --help')")


def formatter(prog):
    """The help layout of every command.

    Parameters
    ----------
    prog : str
        The program's (or the command's) name, as argparse passes it.

    Returns
    -------
    argparse.HelpFormatter
        Help at 100 columns, the options' help from column 34.
    """
    return argparse.HelpFormatter(prog, max_help_position=34, width=100)


def add_command(commands, name: str, help_text: str, description: str, **kwargs):
    """A subcommand parser of ``hairvtk`` (``commands`` is the subparsers action).

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).
    name : str
        The command's name (``"render"``).
    help_text : str
        Its one line in ``hairvtk --help``.
    description : str
        Its paragraph at the top of ``hairvtk NAME --help``.
    **kwargs
        Passed to ``commands.add_parser`` (``formatter_class`` is :func:`formatter` unless
        given).

    Returns
    -------
    Parser
        The command's parser.
    """
    kwargs.setdefault("formatter_class", formatter)
    return commands.add_parser(name, help=help_text, description=description, **kwargs)


_ROLE = re.compile(r":[a-z]+(?::[a-z]+)?:`~?([^`<]*?)(?:\s*<[^>]*>)?`")


def plain(text: str) -> str:
    """Docstring text as plain help: no ``literal`` quotes, no ``:func:`roles```.

    Parameters
    ----------
    text : str
        reStructuredText from a docstring.

    Returns
    -------
    str
        ``text`` without double backquotes, backquotes and roles (a role's ``~`` keeps the
        last part of the dotted name only).

    Examples
    --------
    >>> plain("a ``parts + 1`` ring; see :func:`~hairvtk.grow` and `x`")
    'a parts + 1 ring; see grow and x'
    """
    text = _ROLE.sub(lambda m: m.group(1).rsplit(".", 1)[-1] if "~" in m.group(0)
                     else m.group(1), text)
    return text.replace("``", "").replace("`", "")


# ---------------------------------------------------------------- the picture


def add_window(parser, default=DEFAULT_WINDOW, what="image size") -> None:
    """The ``--window-size W H`` option.

    Its help gives ``default``, the size :func:`window_size` takes without it.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the option is added to it.
    default : (int, int), default: :data:`~hairvtk.view.options.DEFAULT_WINDOW`
        The width and height, in pixels, that the help names.
    what : str, default: "image size"
        What the size is of, in the help.
    """
    parser.add_argument("--window-size", nargs=2, metavar=("W", "H"), default=None,
                        help=f"{what} in pixels (default: {default[0]} {default[1]})")


def window_size(values, default=DEFAULT_WINDOW) -> tuple[int, int]:
    """``--window-size W H`` (or ``default``, the size :func:`add_window`'s help gives).

    Parameters
    ----------
    values : list of str or None
        The option's two texts, or None when it was not given.
    default : (int, int), default: :data:`~hairvtk.view.options.DEFAULT_WINDOW`
        The size without the option.

    Returns
    -------
    tuple of (int, int)
        The width and height in pixels.

    Raises
    ------
    hairvtk.values.TextError
        When a value is not a whole number in range (the message names ``--window-size``).

    Examples
    --------
    >>> window_size(["640", "480"])
    (640, 480)
    >>> window_size(None, (320, 240))
    (320, 240)
    """
    return tuple(default) if values is None else parse_window_size(values, "--window-size")


def add_lod(parser, default: str = "full") -> None:
    """``--lod {full,auto,lines}``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the option is added to it.
    default : {"full", "auto", "lines"}, default: "full"
        The level of detail without the option.
    """
    parser.add_argument("--lod", default=default, choices=LODS,
                        help="level of detail: full (the 20 x 20 strand surfaces), auto "
                             "(samples from each strand's width in pixels: the same picture, "
                             "far fewer triangles) or lines (centrelines as camera-facing ribbons) "
                             "(default: %(default)s)")


#: How a colour is written on the command line (see hairvtk.values.parse_color).
COLOR_TEXT = ("a CSS or matplotlib colour name (e.g. saddlebrown, tab:brown), #rgb, #rrggbb, or "
              "R,G,B with each from 0 to 1 (0-255 values: write them as #rrggbb)")


def add_view_options(parser) -> None:
    """The picture options: colours, shading and the camera (:func:`view_options` reads them).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the options are added to it as the group ``picture``.
    """
    group = parser.add_argument_group(
        "picture", "How the hair looks (see hairvtk.view.look) and where the camera is. "
                   f"A COLOR is {COLOR_TEXT}.")
    group.add_argument("--color", default=None, metavar="COLOR|PALETTE",
                       help="hair colour at the root: a COLOR, or a palette (brown, dark_brown, "
                            "black, blonde, auburn, ginger, grey) that also sets the tip "
                            "(default: the groom's own colour where it has one, as a hair file "
                            "may, else #7b4a2a)")
    group.add_argument("--tip-color", default=None, metavar="COLOR",
                       help="hair colour at the tip (default: the palette's, or the root colour "
                            "lighter)")
    group.add_argument("--color-spread", default=None, metavar="X",
                       help="per-strand variation of value and hue, 0 to 1 (default: 0.12 for "
                            "hair shading, 0 for phong)")
    group.add_argument("--base-color", default=None, metavar="COLOR",
                       help="colour of the base (default: #e6c9a2)")
    group.add_argument("--background", default=None, metavar="COLOR",
                       help="background colour (default: white)")
    group.add_argument("--shading", default="hair", choices=("hair", "phong"),
                       help="hair: Kajiya-Kay along the strands with occlusion; phong: VTK's "
                            "Phong lighting in one colour (default: %(default)s)")
    group.add_argument("--occlusion", default=None, choices=("groom", "ssao", "none"),
                       help="darkening inside the hair: from the groom's density (default with "
                            "hair shading), pyvista's screen-space ambient occlusion, or none")
    group.add_argument("--camera", nargs="+", default=None, metavar="VALUE",
                       help="AZIMUTH ELEVATION ZOOM: orbit the framing camera (degrees, degrees, "
                            "zoom factor), or FILE.json: a camera file (keys position, "
                            "focal_point, view_up, view_angle; 's' in the window saves one)")


def add_engine_options(parser) -> None:
    """The renderer's options: ``--engine {vtk,mitsuba}``, ``--spp``, ``--melanin``, ``--variant``.

    :func:`engine_options` reads them.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the options are added to it as the group ``renderer``.
    """
    group = parser.add_argument_group(
        "renderer", "VTK (the default: Kajiya-Kay hair shading, a second or two) or Mitsuba 3's "
                    "path tracer (Chiang et al.'s physically based hair BSDF; pip install "
                    "'hairvtk[pbr]'). The same scene, camera and framing either way.")
    group.add_argument("--engine", default="vtk", metavar="{vtk,mitsuba}",
                       help="the renderer (default: %(default)s)")
    group.add_argument("--spp", default=None, metavar="N",
                       help="mitsuba: samples per pixel (default: 64)")
    group.add_argument("--melanin", default=None, metavar="X",
                       help="mitsuba: total melanin (eumelanin + pheomelanin), >= 0, instead of "
                            "the one mapped from the hair colour (blond about 0.3, brown 1.3, "
                            "black 8)")
    group.add_argument("--variant", default=None, metavar="{scalar_rgb,llvm_ad_rgb}",
                       help="mitsuba: the variant (default: llvm_ad_rgb where Dr.Jit's LLVM "
                            "backend works, else scalar_rgb with one line saying why)")


def engine_options(args) -> dict:
    """``{engine, spp, melanin, variant}`` for :func:`hairvtk.view.render`, validated.

    Validated before any work (Mitsuba importable too); errors name the option. VTK's picture gets
    ``{}``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command; ``engine``, ``spp``, ``melanin`` and ``variant`` are read where it
        has them (a missing one is as if not given).

    Returns
    -------
    dict
        ``{}`` for ``--engine vtk``; else ``{"engine": "mitsuba", "spp": int, "melanin":
        float or None, "variant": str or None}``.

    Raises
    ------
    CommandError
        A Mitsuba option with ``--engine vtk``, a value out of range, or Mitsuba missing.
    hairvtk.values.TextError
        A value that is not a number or not one of the choices (the message names the option).
    """
    from ..values import parse_choice, parse_int

    engine = parse_choice(getattr(args, "engine", None) or "vtk", "--engine", ("vtk", "mitsuba"))
    texts = {name: getattr(args, name, None) for name in ("spp", "melanin", "variant")}
    if engine == "vtk":
        given = [name for name, value in texts.items() if value is not None]
        if given:
            raise CommandError(f"--{given[0]} applies to --engine mitsuba, not --engine vtk")
        return {}
    from ..view import pbr

    options = {"engine": "mitsuba", "spp": pbr.DEFAULT_SPP, "melanin": None, "variant": None}
    if texts["spp"] is not None:
        spp = parse_int(texts["spp"], "--spp")
        if spp < 1:
            raise CommandError(f"--spp must be an integer >= 1, got {spp}")
        options["spp"] = spp
    if texts["melanin"] is not None:
        melanin = parse_float(texts["melanin"], "--melanin")
        if not melanin >= 0 or melanin == float("inf"):
            raise CommandError(f"--melanin must be a number >= 0, got {texts['melanin']!r}")
        options["melanin"] = melanin
    if texts["variant"] is not None:
        options["variant"] = parse_choice(texts["variant"], "--variant", pbr.VARIANTS)
    try:
        pbr.require()
    except pbr.PbrError as error:
        raise CommandError(f"--engine mitsuba: {error}") from None
    return options


LOOK_OPTIONS = ("color", "tip_color", "color_spread", "base_color", "background", "shading",
                "occlusion")


def view_options(args) -> dict:
    """``{look, camera}`` from the picture options, validated; errors name the option.

    ``--color`` left out is None: the groom's own colour where it has one
    (else the default hair colour), as :func:`hairvtk.view.look.make_look` says.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command; the options of :data:`LOOK_OPTIONS` and ``camera`` are read where
        it has them (a missing one is as if not given).

    Returns
    -------
    dict
        ``{"look": Look, "camera": camera or None}``, the keywords of
        :func:`hairvtk.view.render` (the camera checked by
        :func:`hairvtk.view.camera.check_camera`: a file read as a view, an orbit a tuple).

    Raises
    ------
    CommandError
        A bad colour, shading, occlusion or camera, naming its option and the value.
    hairvtk.values.TextError
        A ``--color-spread`` that is not a number, or a ``--camera`` that is neither three
        numbers nor a ``.json`` file (the message names the option).
    """
    from ..view.camera import check_camera
    from ..view.look import make_look

    options = {name: getattr(args, name, None) for name in LOOK_OPTIONS}
    if options["color_spread"] is not None:
        options["color_spread"] = parse_float(options["color_spread"], "--color-spread")
    options["shading"] = options["shading"] or "hair"
    try:
        look = make_look(**options)
    except (TypeError, ValueError) as error:
        raise CommandError(option_message(str(error), LOOK_OPTIONS)) from None
    camera = getattr(args, "camera", None)
    if camera is not None:
        camera = parse_camera(camera, "--camera")
        try:
            camera = check_camera(camera)
        except (TypeError, ValueError) as error:
            message = str(error)
            raise CommandError(("--" + message) if message.startswith("camera") else
                               f"--camera: {message}") from None
    return {"look": look, "camera": camera}


# ---------------------------------------------------------------- files out


def output_path(path: str, suffixes, option: str = "--output"):
    """Check an output path before any work (suffix, existing writable folder).

    Parameters
    ----------
    path : str
        The path given on the command line.
    suffixes : set of str
        The suffixes the command writes, lower case with the dot (``{".png"}``).
    option : str, default: "--output"
        The option named in the error.

    Returns
    -------
    pathlib.Path
        ``path``, checked.

    Raises
    ------
    CommandError
        A suffix not in ``suffixes``, or a folder that is missing or not writable.
    """
    from ..io import OutputError, check_output_path

    try:
        return check_output_path(path, suffixes=suffixes, name=option)
    except OutputError as error:
        raise CommandError(str(error)) from None


# ---------------------------------------------------------------- argv

_ARGPARSE_NEGATIVE = re.compile(r"^-\d+$|^-\d*\.\d+$")  # what argparse itself takes as a value
_MULTI_VALUE = {"--window-size", "--only", "--camera"}


def join_negative_values(argv):
    """``--thickness -inf`` -> ``--thickness=-inf``: argparse would read ``-inf`` as an option.

    Only for values argparse does not already take as negative numbers
    (``-inf``, ``-nan``, ``-1e5``) after a single-value option.

    Parameters
    ----------
    argv : list of str
        The command line's arguments, after the program's name.

    Returns
    -------
    list of str
        ``argv`` with each such option and its value joined by ``=``.

    Examples
    --------
    >>> join_negative_values(["--thickness", "-inf", "--parts", "-3"])
    ['--thickness=-inf', '--parts', '-3']
    """
    joined, i = [], 0
    while i < len(argv):
        token = argv[i]
        if (token.startswith("--") and "=" not in token and token not in _MULTI_VALUE
                and i + 1 < len(argv) and argv[i + 1].startswith("-")
                and not _ARGPARSE_NEGATIVE.match(argv[i + 1]) and _is_number(argv[i + 1])):
            joined.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        joined.append(token)
        i += 1
    return joined


def _is_number(text: str) -> bool:
    """A number, or numbers joined by commas (``-1,0,0`` for ``--gravity``)."""
    try:
        [float(part) for part in text.split(",")]
    except ValueError:
        return False
    return True
