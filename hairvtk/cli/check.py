"""``hairvtk check FILE --for unreal|blender``: what a pipeline's importer drops or misreads."""

from __future__ import annotations

from .options import CommandError, add_command


def add_parser(commands):
    from ..io.check import TARGETS

    parser = add_command(
        commands, "check", "say what Unreal's or Blender's importer drops or misreads in a USD groom",
        "Read a USD groom (.usd, .usda, .usdc) as Unreal's USD groom import or Blender's USD "
        "import reads it, and print one line for each thing that importer would drop or "
        "misread: names, types, scopes, units, counts, axes, roots off their surface. Exit "
        "status 0 when the file goes through whole, 1 with findings, 2 for a file that is no "
        "hair USD.")
    parser.add_argument("file", metavar="FILE", help="the USD groom to check")
    parser.add_argument("--for", dest="target", required=True, choices=TARGETS,
                        help="the importer: unreal (its USD groom translator) or blender "
                             "(its USD import)")
    return parser


def run(args) -> int:
    """Print the findings, one a line; 0 clean, 1 with findings."""
    from ..io.check import check_groom

    try:
        findings = check_groom(args.file, args.target)
    except ValueError as error:
        raise CommandError(str(error)) from None
    for line in findings:
        print(f"{args.target}: {line}")
    if not findings:
        print(f"{args.file}: {args.target} takes it whole")
    return 1 if findings else 0
