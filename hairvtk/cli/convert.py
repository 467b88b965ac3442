"""``hairvtk convert IN OUT``: a hair file in another format."""

from __future__ import annotations

from ..values import parse_bytes, parse_int
from .options import CommandError, add_command, output_path


def add_parser(commands):
    """Add the ``hairvtk convert`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``convert`` command's parser.
    """
    from ..io.load import LOAD_SUFFIXES, SAVE_SUFFIXES

    kinds = " ".join(LOAD_SUFFIXES)
    written = " ".join(SAVE_SUFFIXES)
    parser = add_command(
        commands, "convert", f"convert a hair file to another format ({kinds})",
        f"Read a hair file ({kinds}) and write its strands in the format of OUT's suffix "
        f"({written}): the points as read, the radius in the format's own field. TressFX's .tfx "
        f"holds strands of one power-of-two point count: they are resampled to it "
        f"(--vertices-per-strand).")
    parser.add_argument("input", metavar="IN", help="the hair file to read")
    parser.add_argument("output", metavar="OUT", help="the file to write")
    parser.add_argument("--max-memory", default=None, metavar="BYTES",
                        help="memory limit for the read (default: half the available memory); "
                             "suffixes K, M, G, T, e.g. 8G")
    parser.add_argument("--vertices-per-strand", default=None, metavar="N",
                        help="OUT.tfx: the points every strand is resampled to, evenly along "
                             "its length: 4, 8, 16, 32 or 64 (default: 32)")
    return parser


def run(args) -> int:
    """Read IN, write OUT.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``convert`` command: ``input``, ``output``, ``max_memory`` and
        ``vertices_per_strand``.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..io.convert import convert
    from ..io.load import SAVE_SUFFIXES
    from ..io.tressfx import check_vertices

    output = output_path(args.output, set(SAVE_SUFFIXES))
    limit = None if args.max_memory is None else parse_bytes(args.max_memory, "--max-memory")
    vertices = None
    if args.vertices_per_strand is not None:
        vertices = parse_int(args.vertices_per_strand, "--vertices-per-strand")
        try:
            check_vertices(vertices, "--vertices-per-strand")
        except ValueError as error:
            raise CommandError(str(error)) from None
        if output.suffix.lower() != ".tfx":
            raise CommandError(f"--vertices-per-strand applies to a .tfx output, not "
                               f"{output.suffix.lower() or 'no suffix'} ({args.output!r})")
    convert(args.input, output, max_memory=limit, vertices_per_strand=vertices)
    print(f"wrote {output} ({output.stat().st_size} bytes, from {args.input})")
    return 0
