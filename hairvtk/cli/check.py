"""``hairvtk check FILE --for unreal|blender``: what a pipeline's importer drops or misreads."""

from __future__ import annotations

from .options import CommandError, add_command


def add_parser(commands):
    """The ``check`` command's parser, added to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The command line's sub-commands.

    Returns
    -------
    argparse.ArgumentParser
    """
    from ..io.check import TARGETS

    parser = add_command(
        commands, "check",
        "say what Unreal's or Blender's importer reads, drops or misreads in a groom",
        "Read a USD (.usd, .usda, .usdc) or Alembic (.abc) groom as Unreal's groom import or "
        "Blender's import reads it: print what it reads, then one line for each thing that "
        "importer would drop or misread: names, types, scopes, units, counts, axes, roots off "
        "their surface. Exit status 0 when the file goes through whole, 1 with findings, 2 for "
        "a file that is no hair USD or Alembic.")
    parser.add_argument("file", metavar="FILE", help="the USD or Alembic groom to check")
    parser.add_argument("--for", dest="target", required=True, choices=TARGETS,
                        help="the importer: unreal (its USD or Alembic groom translator) or "
                             "blender (its USD or Alembic import)")
    return parser


def run(args) -> int:
    """Print what the importer reads, then the findings, one a line.

    Parameters
    ----------
    args : argparse.Namespace
        ``file`` and ``target``.

    Returns
    -------
    int
        0 clean, 1 with findings (a bad file raises: exit status 2).
    """
    from ..io.check import check_report

    try:
        reads, findings = check_report(args.file, args.target)
    except ValueError as error:
        raise CommandError(str(error)) from None
    for line in reads:
        print(f"{args.target} reads: {line}")
    for line in findings:
        print(f"{args.target}: {line}")
    if not findings:
        print(f"{args.file}: {args.target} takes it whole")
    return 1 if findings else 0
