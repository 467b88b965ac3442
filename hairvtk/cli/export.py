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
    parser.add_argument("--chunk", default=None, metavar="STRANDS|auto",
                        help="grow the children of an interpolate stack STRANDS at a time and "
                             "write each chunk before the next (.usdc, .usd, .abc: one curves "
                             "prim a chunk under the one groom), so memory grows with the chunk, "
                             "not the groom; auto: the groom whole when the memory guard lets "
                             "it, else in chunks that it lets (default: the groom whole)")
    groom_source.add_groom_options(parser)
    return parser


#: Strands of the first chunk ``--chunk auto`` tries; halved until the guard lets a chunk.
AUTO_CHUNK = 500_000
#: The fewest strands ``--chunk auto`` makes a chunk of.
MIN_CHUNK = 4096


def run(args) -> int:
    """Grow (or load) the groom and write it, whole or chunk by chunk (``--chunk``).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``export`` command: ``output``, ``centerlines``, ``with_base``,
        ``chunk`` and the groom options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..groom.memory import WRITERS, MemoryLimitError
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
    chunk = _chunk(args, source, output, made)
    if chunk:
        return _write_chunks(source, output, chunk)
    try:
        source.check_memory(output=made)
        groom = source.groom(output=made)
    except MemoryLimitError as error:
        if not _streams(source, output):
            raise
        raise MemoryLimitError(f"{error}; or grow and write it in chunks (--chunk auto)",
                               need=error.need, limit=error.limit) from None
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


def _chunk(args, source, output, made) -> int:
    """Strands a chunk for ``--chunk`` (0: the groom written whole), before any work."""
    from ..groom.memory import MemoryLimitError, check_steps
    from ..io.stream import STREAM_SUFFIXES

    if args.chunk is None:
        return 0
    text = str(args.chunk).strip().lower()
    if text != "auto":
        try:
            chunk = int(text.replace("_", ""))
        except ValueError:
            chunk = 0
        if chunk < 1:
            raise CommandError(f"--chunk must be a whole number of strands (1 or more) or auto, "
                               f"got {args.chunk!r}")
        if output.suffix.lower() not in STREAM_SUFFIXES:
            raise CommandError(f"--chunk writes {', '.join(STREAM_SUFFIXES)} only, got --output "
                               f"{str(output)!r}")
        if source.params is None:
            raise CommandError(f"--chunk grows a groom's children from parameters, got the "
                               f"file {source.path!r}")
        _chunkable(source.params)
        return chunk
    if not _streams(source, output):
        return 0
    from ..groom.chunks import chunk_memory
    from ..groom.growing import grow_guides
    from ..groom.memory import check_memory
    from ..groom.modifiers import stack_memory

    params = source.params
    check_memory(params, output=made)
    guides, shape = grow_guides(params)
    try:  # the groom whole, if the guard lets it
        check_steps(stack_memory(guides, params, shape=shape, output=made),
                    limit=params.max_memory)
        return 0
    except MemoryLimitError:
        pass
    chunk = AUTO_CHUNK
    while True:  # halved until the guard lets one chunk
        try:
            check_steps(chunk_memory(params, chunk, output=made, guides=guides, shape=shape),
                        limit=params.max_memory)
            return chunk
        except MemoryLimitError:
            if chunk // 2 < MIN_CHUNK:
                raise
            chunk //= 2


def _streams(source, output) -> bool:
    """Whether the groom can be written in chunks: its stack's and the file's kind."""
    from ..io.stream import STREAM_SUFFIXES

    if output.suffix.lower() not in STREAM_SUFFIXES or source.params is None:
        return False
    try:
        _chunkable(source.params)
    except CommandError:
        return False
    return True


def _chunkable(params) -> None:
    """A CommandError unless the parameters' stack can be grown in chunks."""
    from ..groom.chunks import _stack

    try:
        _stack(params)
    except ValueError as error:
        text = str(error)
        raise CommandError(f"--{text}" if text.startswith("chunk") else f"--chunk: {text}") \
            from None


def _write_chunks(source, output, chunk: int) -> int:
    """The groom's children written chunk by chunk (:func:`hairvtk.io.stream.write_chunked`)."""
    from ..io.stream import write_chunked

    try:
        path, n_strands, n_chunks = write_chunked(source.params, output, chunk=chunk)
    except ValueError as error:  # the stack's refusals, the disk's room: one line, no file
        raise CommandError(str(error)) from None
    print(f"wrote {path} ({n_strands} strands in {n_chunks} chunk{'s' * (n_chunks != 1)} of "
          f"up to {chunk}, {path.stat().st_size} bytes)")
    return 0
