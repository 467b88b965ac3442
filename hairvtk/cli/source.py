"""The groom a command takes, the same way for every command: ``PRESET|PARAMS.json|FILE``.

The positional names the groom: a bundled preset (``fig13``), a parameters
JSON file, or a hair file (by its suffix: ``.hair``, ``.data``, ``.vtp``, ...)
to draw as it is; ``--preset NAME|FILE.json`` says the same as the first two
(one or the other, not both); with neither, the paper's Figure 13. Every
``HairParams`` field is an option (``strands_per_cluster`` is
``--strands-per-cluster``, with the help text of its docstring), and the
options given override the preset's values. A hair file takes the options
that describe its tubes (``--base``, ``--thickness`` as the radius,
``--samples-along``, ``--samples-around``, ``--max-memory``) and the modifier
stack (``--modifier``, applied to its curves as to grown hair's), and refuses
the paper's generator options, naming the option.
"""

from __future__ import annotations

import argparse
import dataclasses
import textwrap
from pathlib import Path

from ..groom.params import (
    BASES,
    LENGTH_SCALES,
    RINGS,
    ROOTS,
    STYLES,
    TWISTS,
    HairParams,
    ParamError,
)
from ..values import (
    check_memory,
    field_kind,
    field_optional,
    option_message,
    option_name,
    param_changes,
)
from .options import CommandError, plain

DEFAULT_PRESET = "fig13"
SOURCE_METAVAR = "PRESET|PARAMS.json|FILE"
CHOICES = {"style": STYLES, "twist": TWISTS, "rings": RINGS, "roots": ROOTS,
           "length_scale": LENGTH_SCALES}
METAVARS = {"base": "{" + ",".join(BASES) + ",FILE}", "density_map": "IMAGE", "max_memory": "BYTES",
            "seed": "N"}
#: HairParams fields that apply to a groom from a file, and the load() keyword each sets.
FILE_OPTIONS = {"base": "base", "thickness": "radius", "samples_along": "samples_along",
                "samples_around": "samples_around", "max_memory": "max_memory"}


def _field_docs() -> dict:
    """``{field: description}`` from HairParams' numpydoc ``Parameters``, as plain text."""
    doc = HairParams.__doc__ or ""
    section = doc.split("----------", 1)[-1]
    docs, names, lines = {}, [], []

    def flush():
        for name in names:
            docs[name] = option_message(plain(" ".join(lines)), ())  # length_range: --length-range

    for line in section.splitlines():
        stripped = line.strip()
        if not stripped:
            continue
        indent = len(line) - len(line.lstrip())
        if indent <= 4 and " : " in stripped:
            flush()
            head, _ = stripped.split(" : ", 1)
            names, lines = [n.strip() for n in head.split(",")], []
        elif names:
            lines.append(stripped)
    flush()
    return docs


def add_groom_options(parser, *, compare: bool = False,
                      second: str = "a second groom is shown side by side", omit=()) -> None:
    """The options that say which groom a command takes.

    The positional ``PRESET|PARAMS.json|FILE`` (two with ``compare``, ``second`` saying what the
    second is), ``--preset`` and one option per HairParams field but those in ``omit`` (a command's
    own option of that name).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser; the positional and the group ``hair parameters`` are added to it.
    compare : bool, default: False
        Take any number of positionals (the command checks how many), not one.
    second : str, default: "a second groom is shown side by side"
        With ``compare``, what the positional's help says of the second groom.
    omit : iterable of str, default: ()
        HairParams fields that get no option here (the command has its own of that name).
    """
    from ..groom.presets import preset_names
    from ..io.load import LOAD_SUFFIXES

    kinds = " ".join(LOAD_SUFFIXES)
    what = (f"the groom: a bundled preset ({', '.join(preset_names())}), a parameters JSON file, "
            f"or a hair file ({kinds}) drawn as it is (default: {DEFAULT_PRESET})")
    if compare:
        parser.add_argument("source", nargs="*", metavar=SOURCE_METAVAR,
                            help=f"{what}; {second}")
    else:
        parser.add_argument("source", nargs="?", default=None, metavar=SOURCE_METAVAR, help=what)
    group = parser.add_argument_group("hair parameters", textwrap.fill(  # stats' help is raw
        f"The groom, in the paper's words. Options given override the preset's values "
        f"(default preset {DEFAULT_PRESET}: the paper's Figure 13). A hair file takes "
        f"{', '.join(option_name(n) for n in FILE_OPTIONS)} (--thickness is its radius) and "
        f"--modifier.",
        width=96))
    group.add_argument("--preset", default=None, metavar="NAME|FILE.json",
                       help=f"start from a bundled preset (as {SOURCE_METAVAR}), a preset JSON "
                            f"file, or 'none' for HairParams' defaults; the same as giving it as "
                            f"{SOURCE_METAVAR}, not both (default: {DEFAULT_PRESET})")
    docs = _field_docs()
    for field in dataclasses.fields(HairParams):
        if field.name == "modifiers" or field.name in omit:  # --modifier, below
            continue
        kind = field_kind(field.name)
        text = f"{docs.get(field.name, '')} [default without a preset: {field.default!r}]"
        if field_optional(field.name):
            text += "; 'none' unsets it"
        if field.name == "max_memory":
            text += "; suffixes K, M, G, T (powers of 1024), e.g. 8G"
        if field.name in CHOICES:
            metavar = "{" + ",".join(CHOICES[field.name]) + "}"
        else:
            metavar = METAVARS.get(field.name, {"int": "N", "float": "X"}.get(kind, "TEXT"))
        group.add_argument(option_name(field.name), dest=field.name, default=argparse.SUPPRESS,
                           metavar=metavar, help=text.replace("%", "%%"))
    group.add_argument("--modifier", "--modifiers", dest="modifier_specs", action="append",
                       default=argparse.SUPPRESS,
                       metavar="TYPE:KEY=VALUE,...",
                       help="a modifier of the stack, repeatable, applied in order (they replace "
                            "the preset's; 'none' for no stack): TYPE one of "
                            "interpolate, clump, curl, frizz, cut, gravity; a VALUE is a number, "
                            "true/false, a word, x/y/z for a direction, or map:IMAGE:MIN:MAX for a "
                            "texture map, e.g. curl:radius=2,frequency=0.1")


def option_texts(args) -> dict:
    """``{field: text}`` of the parameter options given (``modifiers``: the list of specs).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command (an option not given is not in it: its default is suppressed).

    Returns
    -------
    dict
        HairParams field name -> the option's text, as given; ``"modifiers"`` -> the list of
        ``--modifier`` specs.
    """
    fields = (f.name for f in dataclasses.fields(HairParams) if f.name != "modifiers")
    texts = {field: getattr(args, field) for field in fields if hasattr(args, field)}
    if getattr(args, "modifier_specs", None) is not None:
        texts["modifiers"] = args.modifier_specs
    return texts


@dataclasses.dataclass(frozen=True)
class Source:
    """One groom named on the command line: parameters to grow, or a hair file to load.

    Parameters
    ----------
    text : str
        What the command line said (a preset, a parameters file or a hair file), for messages.
    params : HairParams or None, default: None
        The parameters to grow, or None for a file.
    path : str or None, default: None
        The hair file to load, or None for grown hair.
    load_options : dict, default: {}
        Keywords of :func:`hairvtk.load` from the file options (``--thickness`` is
        ``radius``, ``--max-memory`` is ``max_memory``).
    modifiers : tuple, default: ()
        A file's modifier stack (``--modifier``), checked, applied to its curves after reading.
    """

    text: str
    params: HairParams | None = None
    path: str | None = None
    load_options: dict = dataclasses.field(default_factory=dict)
    #: A file's modifier stack (``--modifier``), applied to its curves after reading.
    modifiers: tuple = ()

    @property
    def from_file(self) -> str:
        """`` from FILE`` for a file's messages, else empty.

        Returns
        -------
        str
            ``" from PATH"`` for a hair file, ``""`` for grown hair.
        """
        return f" from {self.path}" if self.path is not None else ""

    def check_memory(self, *, output: str = "tubes") -> None:
        """The memory guard on the parameters, before any work.

        It counts what the command makes (``output``: ``"tubes"``, or a curve file's suffix, see
        :data:`hairvtk.groom.memory.OUTPUTS`). A modifier stack is checked as soon as its guides
        exist, before it runs; a file's memory is its reader's (given --max-memory).

        Parameters
        ----------
        output : str, default: "tubes"
            What the command makes: ``"tubes"``, ``"curves"`` or a curve file's suffix.

        Raises
        ------
        hairvtk.groom.memory.MemoryLimitError
            When grown hair would need more than the memory limit (the message names the
            parameter to lower).
        """
        if self.params is not None:
            check_memory(self.params, output=output)

    def groom(self, *, lod: str = "full", keep_points: bool = True, output: str = "tubes"):
        """Grow the parameters or load the file.

        Tessellated for ``lod="full"`` when the output is tubes (a curve file's suffix, ``".usdc"``:
        never tessellated, the guard counts the curves and the file's writer).

        Parameters
        ----------
        lod : {"full", "auto", "lines"}, default: "full"
            The level of detail it is drawn at: only ``"full"`` tessellates here.
        keep_points : bool, default: True
            Keep a file's points in the groom (a modifier stack keeps them always).
        output : str, default: "tubes"
            What the command makes: ``"tubes"``, ``"curves"`` or a curve file's suffix.

        Returns
        -------
        hairvtk.Groom
            The grown or loaded groom, with its modifier stack applied.
        """
        tessellate = lod == "full" and output == "tubes"  # auto and lines sample their own
        if self.params is not None:
            self.check_memory(output=output)
            return grow(self.params, tessellate=tessellate, output=output)
        from ..io.load import load

        groom = load(self.path, keep_points=keep_points or bool(self.modifiers),
                     **self.load_options)
        limit = self.load_options.get("max_memory")
        if self.modifiers:
            from ..groom.modifiers import modify

            groom = modify(groom, self.modifiers, output=output, max_memory=limit)
        elif output not in ("tubes", "curves"):  # a curve file's writer, before it writes
            from ..groom.memory import check_writer_memory

            check_writer_memory(groom.strands, output, limit=limit, source=self.path)
        if tessellate:
            groom.tessellate()
        return groom


def grow(params, *, tessellate: bool = True, output: str = "tubes"):
    """``hairvtk.grow`` (the one place the commands grow hair).

    Parameters
    ----------
    params : HairParams
        The parameters to grow.
    tessellate : bool, default: True
        Make the strands' surfaces now (as :func:`hairvtk.grow`).
    output : str, default: "tubes"
        What the command makes: ``"tubes"``, ``"curves"`` or a curve file's suffix.

    Returns
    -------
    hairvtk.Groom
        The grown groom.
    """
    from ..mesh.grooms import grow as grow_groom

    return grow_groom(params, tessellate=tessellate, output=output)


def sources(args, *, at_most: int = 1) -> list[Source]:
    """The grooms named by the positional(s) and ``--preset``, with the parameter options.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command, with the options of :func:`add_groom_options`.
    at_most : int, default: 1
        How many grooms the command takes.

    Returns
    -------
    list of Source
        One per positional, or the preset (``--preset``, else :data:`DEFAULT_PRESET`) when
        none is given.

    Raises
    ------
    CommandError
        More than ``at_most`` grooms, a positional and ``--preset`` both, a name that is
        neither a file nor a preset, or an option that does not apply (a grown-hair option on
        a file).
    hairvtk.values.TextError
        A parameter option whose text is not a value of its kind (``--parts x``).
    """
    from ..io.load import LOAD_SUFFIXES, is_hair_file

    texts = args.source if isinstance(args.source, list) else (
        [] if args.source is None else [args.source])
    if len(texts) > at_most:
        raise CommandError(f"{args.command} takes one groom, or two to compare, got {len(texts)}: "
                           f"{' '.join(texts)}")
    preset = getattr(args, "preset", None)
    if texts and preset is not None:
        raise CommandError(f"--preset {preset} and {texts[0]!r} both name the groom; give one or "
                           f"the other")
    changes = param_changes(option_texts(args))
    if not texts:
        return [_grown(DEFAULT_PRESET if preset is None else preset, changes, option="--preset")]
    kinds = " ".join(LOAD_SUFFIXES)
    return [_loaded(text, changes) if _is_file_name(text, is_hair_file) else
            _grown(text, changes, kinds=kinds) for text in texts]


def _is_file_name(text: str, is_hair_file) -> bool:
    """Whether ``text`` names a file rather than a preset or parameters file.

    A hair file's suffix, or any suffix but ``.json``: a file (its reader names a bad suffix); a
    bare name or ``.json``: a preset or parameters file.
    """
    suffix = Path(text).suffix.lower()
    return is_hair_file(text) or (bool(suffix) and suffix != ".json")


def source(args) -> Source:
    """The one groom of a command (see :func:`sources`).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command, with the options of :func:`add_groom_options`.

    Returns
    -------
    Source
        The groom the positional or ``--preset`` names.
    """
    return sources(args)[0]


def _grown(text: str, changes: dict, *, option: str | None = None, kinds: str = "") -> Source:
    if text.strip().lower() == "none":
        start = HairParams()
    else:
        from ..groom.presets import load_preset

        try:
            start = load_preset(text)
        except ParamError as error:
            message = str(error)
            if option is None:
                raise CommandError(f"{text!r} is neither a hair file ({kinds}) nor a preset or "
                                   f"parameters file: {message}") from None
            where = option if repr(text) in message or text in message else f"{option} {text!r}"
            raise CommandError(f"{where}: {message}") from None
    try:
        return Source(text, params=start.replace(**changes))
    except ParamError as error:
        raise CommandError(option_message(str(error))) from None


def _loaded(path: str, changes: dict) -> Source:
    refused = [name for name in changes if name not in FILE_OPTIONS and name != "modifiers"]
    if refused:
        raise CommandError(f"{option_name(refused[0])} shapes grown hair and does not apply to "
                           f"a hair file ({path!r}); the options for a file are "
                           f"{', '.join(option_name(n) for n in FILE_OPTIONS)} and --modifier")
    changes = dict(changes)  # shared by the grooms compared
    modifiers = changes.pop("modifiers", ())
    options = {FILE_OPTIONS[name]: value for name, value in changes.items()}
    if "radius" in options and not options["radius"] > 0:
        raise CommandError(f"--thickness must be a number > 0, got {options['radius']}")
    if modifiers:
        from ..groom.modifiers import check_modifiers

        try:
            modifiers = check_modifiers(modifiers)
        except (TypeError, ValueError) as error:
            raise CommandError(option_message(str(error))) from None
    return Source(path, path=path, load_options=options, modifiers=tuple(modifiers or ()))
