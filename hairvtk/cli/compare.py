"""``hairvtk compare A B``: how close groom B is to groom A (precision, recall, F1, consistency)."""

from __future__ import annotations

import json

from ..values import TextError, parse_float
from . import source as groom_source
from .options import CommandError, add_command

DESCRIPTION = (
    "Precision, recall, F1 and strand consistency of groom B (the candidate) against groom A "
    "(the reference), at distance and angle thresholds: the strand metric of hair "
    "reconstruction papers. Both grooms are taken in millimetres (a grown groom is in "
    "centimetres, a USD file says its metersPerUnit; the other hair formats have no units: "
    "give --scale-a or --scale-b), resampled along their strands at most 1 mm "
    "apart, and a point is matched when the other groom has a point within the distance whose "
    "tangent is within the angle (as an undirected line unless --directed). Precision is the "
    "share of B's points matched by A, recall of A's points matched by B, F1 their harmonic "
    "mean; strand consistency is the mean over A's strands of the largest share of a strand's "
    "points matched by one single strand of B.")


def add_parser(commands):
    """Add the ``hairvtk compare`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``compare`` command's parser.
    """
    from ..stats.matching import DEFAULT_THRESHOLDS, SPACING  # numpy only: no VTK for --help

    defaults = " ".join(f"{d:g},{a:g}" for d, a in DEFAULT_THRESHOLDS)
    parser = add_command(commands, "compare", "score how close one groom is to another",
                         DESCRIPTION)
    parser.add_argument("--threshold", action="append", default=None, metavar="MM,DEG",
                        help=f"a distance in millimetres and an angle in degrees, repeatable "
                             f"(default: {defaults}, Hair-GS's)")
    parser.add_argument("--directed", action="store_true",
                        help="compare tangents as directions: a strand read tip to root "
                             "matches nothing (default: undirected lines)")
    parser.add_argument("--spacing", default=None, metavar="MM",
                        help=f"largest distance between neighbouring resampled points along a "
                             f"strand, in millimetres (default: {SPACING:g})")
    for side, name in (("a", "A"), ("b", "B")):
        parser.add_argument(f"--scale-{side}", dest=f"scale_{side}", default=None, metavar="MM",
                            help=f"millimetres per unit of {name}'s coordinates, for a hair "
                                 f"file without units (every format but USD): 10 for "
                                 f"centimetres, 1000 for metres")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    groom_source.add_groom_options(parser, compare=True,
                                   second="two: A, the reference, then B, the candidate")
    return parser


def parse_threshold(text: str) -> tuple:
    """``(mm, degrees)`` from ``"MM,DEG"``.

    Parameters
    ----------
    text : str
        One ``--threshold``: a distance in millimetres and an angle in degrees, e.g. ``"2,20"``.

    Returns
    -------
    tuple of (float, float)
        The distance in millimetres and the angle in degrees.

    Raises
    ------
    CommandError
        When ``text`` is not two numbers or they are out of range (the message names
        ``--threshold`` and the text).

    Examples
    --------
    >>> parse_threshold("2,20")
    (2.0, 20.0)
    """
    from ..stats.matching import check_thresholds

    parts = text.split(",") if isinstance(text, str) else []
    if len(parts) != 2:
        raise CommandError(f"--threshold must be MM,DEG (a distance in millimetres and an angle "
                           f"in degrees, e.g. 2,20), got {text!r}")
    try:
        pair = (parse_float(parts[0], "--threshold"), parse_float(parts[1], "--threshold"))
        return check_thresholds([pair], "--threshold")[0]
    except (TextError, ValueError) as error:
        raise CommandError(f"{error} (in --threshold {text!r})") from None


def _positive(text, name):
    if text is None:
        return None
    try:
        value = parse_float(text, name)
    except TextError as error:
        raise CommandError(str(error)) from None
    if not (value > 0 and value != float("inf")):
        raise CommandError(f"{name} must be a number > 0, got {text!r}")
    return value


def run(args) -> int:
    """Print the scores of B against A as a table, or as JSON.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``compare`` command: ``source`` (the two grooms, A then B), ``threshold``,
        ``directed``, ``spacing``, ``scale_a``, ``scale_b``, ``json`` and the groom options
        of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..stats.matching import DEFAULT_THRESHOLDS, SPACING, Scores, mm_per_unit, precision_recall

    texts = args.source or []
    if len(texts) != 2:
        raise CommandError(f"compare takes two grooms, A (the reference) and B (the "
                           f"candidate), got {len(texts)}{': ' + ' '.join(texts) if texts else ''}")
    thresholds = tuple(parse_threshold(t) for t in args.threshold) if args.threshold else \
        DEFAULT_THRESHOLDS
    spacing = _positive(args.spacing, "--spacing")
    scales = (_positive(args.scale_a, "--scale-a"), _positive(args.scale_b, "--scale-b"))
    sources = groom_source.sources(args, at_most=2)
    for item in sources:
        item.check_memory()
    grooms = [item.groom(lod="lines", keep_points=True) for item in sources]  # no tubes
    for name, item, groom, scale in zip(("A", "B"), sources, grooms, scales):
        units = mm_per_unit(groom)
        option = f"--scale-{name.lower()}"
        if units is None and scale is None:
            raise CommandError(f"{name} ({item.text!r}) has no units: give {option} MM, the "
                               f"millimetres per unit of its coordinates (10 for centimetres, "
                               f"1000 for metres)")
        if units is not None and scale is not None:
            raise CommandError(f"{option} is for a groom without units, but {name} "
                               f"({item.text!r}) carries its own: {units:g} mm per unit")
    scores = precision_recall(grooms[0], grooms[1], thresholds=thresholds,
                              directed=args.directed,
                              spacing=SPACING if spacing is None else spacing, scale=scales)
    columns = {key: [float(v) for v in scores[key]] for key in scores}
    attrs = scores.attrs
    if args.json:
        rows = [dict(zip(columns, values)) for values in zip(*columns.values())]
        print(json.dumps({"reference": sources[0].text, "candidate": sources[1].text,
                          "spacing_mm": attrs["spacing_mm"], "directed": attrs["directed"],
                          "mm_per_unit": list(attrs["mm_per_unit"]),
                          **{key: attrs[key] for key in ("reference_strands", "reference_points",
                                                         "candidate_strands", "candidate_points")},
                          "scores": rows}, indent=2))
        return 0
    print(f"A (reference) {sources[0].text}: {attrs['reference_strands']:,} strands, "
          f"{attrs['reference_points']:,} points; B (candidate) {sources[1].text}: "
          f"{attrs['candidate_strands']:,} strands, {attrs['candidate_points']:,} points; "
          f"resampled at {attrs['spacing_mm']:g} mm, tangents "
          f"{'directed' if attrs['directed'] else 'undirected'}")
    print(Scores(columns))
    return 0
