"""``hairvtk export``: a groom written to a mesh or hair file."""

from __future__ import annotations

from . import source as groom_source
from .options import CommandError, add_command, output_path

SUFFIXES = ".vtp .vtk .ply .obj .stl .gltf .hair .usd* .abc .blend"


def add_parser(commands):
    """Add the ``hairvtk export`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``export`` command's parser.
    """
    parser = add_command(commands, "export", f"write a groom to a mesh file ({SUFFIXES})",
                         "Grow a groom, or read a hair file, and write it to a mesh file; the "
                         "format follows the suffix: .vtp (every point array and the parameters "
                         "kept), .vtk, .ply, .obj, .stl, .gltf, .hair (Cem Yuksel's HAIR "
                         "format: the strands' centrelines), .usd/.usda/.usdc, .abc (Alembic in "
                         "the layout of Unreal's groom importer; needs hairvtk[alembic]) or "
                         ".blend (a Blender file, the curves attached to the base; needs "
                         "hairvtk[blender]).")
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the file to write (.vtp, .vtk, .ply, .obj, .stl, .gltf, .hair, "
                             ".usd, .usda, .usdc, .abc or .blend)")
    parser.add_argument("--centerlines", action="store_true",
                        help="write the strands' centre curves as polylines instead of their "
                             "surfaces (.vtp, .vtk, .obj, .gltf)")
    parser.add_argument("--with-base", action="store_true",
                        help="add the base surface to the mesh (.vtp .vtk .ply .obj .stl .gltf)")
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Grow (or load) the groom and write it.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``export`` command: ``output``, ``centerlines``, ``with_base`` and the
        groom options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..groom.memory import WRITERS
    from ..io import EXPORT_SUFFIXES, export

    source = groom_source.source(args)
    output = output_path(args.output, set(EXPORT_SUFFIXES))
    _check_extra(output)
    if args.centerlines and output.suffix.lower() in (".stl", ".ply"):
        raise CommandError(f"--centerlines cannot be written to {output.suffix} (it drops lines), "
                           f"got --output {str(output)!r}")
    # a curve file holds the strands' curves: the memory guard counts those and its writer, not
    # tubes (centrelines and surfaces in a mesh file are counted as tubes)
    made = output.suffix.lower() if output.suffix.lower() in WRITERS else "tubes"
    source.check_memory(output=made)
    groom = source.groom(output=made)
    export(groom, output, centerlines=args.centerlines, with_base=args.with_base)
    print(f"wrote {output} ({groom.n_strands} strands{source.from_file}, "
          f"{output.stat().st_size} bytes)")
    return 0


def _check_extra(output) -> None:
    """The library a ``.abc`` or ``.blend`` output needs, before any work (one line if missing)."""
    from ..io.hair import HairFormatError

    suffix = output.suffix.lower()
    try:
        if suffix == ".abc":
            from ..io.alembic import _alembic

            _alembic()
        elif suffix == ".blend":
            from ..io.blender import blender_python

            blender_python()
    except HairFormatError as error:
        raise CommandError(f"cannot write {str(output)!r}: {error}") from None
