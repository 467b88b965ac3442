"""``hairvtk convert IN OUT``: a hair file in another format."""

from __future__ import annotations

from ..values import parse_bytes
from .options import add_command, output_path


def add_parser(commands):
    from ..io.load import LOAD_SUFFIXES

    kinds = " ".join(LOAD_SUFFIXES)
    parser = add_command(
        commands, "convert", f"convert a hair file to another format ({kinds})",
        f"Read a hair file and write its strands in the format of OUT's suffix ({kinds}): the "
        f"points as read, the radius in the format's own field.")
    parser.add_argument("input", metavar="IN", help="the hair file to read")
    parser.add_argument("output", metavar="OUT", help="the file to write")
    parser.add_argument("--max-memory", default=None, metavar="BYTES",
                        help="memory limit for the read (default: half the available memory); "
                             "suffixes K, M, G, T, e.g. 8G")
    return parser


def run(args) -> int:
    """Read IN, write OUT."""
    from ..io.convert import convert
    from ..io.load import SAVE_SUFFIXES

    output = output_path(args.output, set(SAVE_SUFFIXES))
    limit = None if args.max_memory is None else parse_bytes(args.max_memory, "--max-memory")
    convert(args.input, output, max_memory=limit)
    print(f"wrote {output} ({output.stat().st_size} bytes, from {args.input})")
    return 0
