"""``hairvtk dataset GROOM -o DIR --views N``: a multi-view dataset for strand reconstruction."""

from __future__ import annotations

from ..values import parse_choice, parse_int
from ..view.options import DATASET_WINDOW, DEPTH_FORMATS, MAX_DATASET_SIDE, MAX_VIEWS
from . import source as groom_source
from .options import CommandError, add_command, add_window, window_size


def add_parser(commands):
    """Add the ``hairvtk dataset`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``dataset`` command's parser.
    """
    parser = add_command(
        commands, "dataset", "render a multi-view dataset for strand reconstruction",
        "Render N views of a groom from seeded cameras on a sphere around it, looking at its "
        "centre, into a new folder: per view the colour image (images/), the hair mask "
        "(masks/), a depth map (depth/: float32 .npy, or 16-bit PNG with its scale) and an "
        "orientation map (orientation/: each hair pixel's 2D strand direction as an angle in "
        "[0, pi), NeuralHaircut's encoding); the cameras in COLMAP's text format "
        "(sparse/0/cameras.txt, images.txt, an empty points3D.txt); the groom's centrelines as "
        "groom.data and groom.npz in the cameras' units; and dataset.json describing it all. "
        "The folder appears when everything is written.")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="the folder to make (new, or empty)")
    parser.add_argument("--views", required=True, metavar="N",
                        help="the number of views (cameras), 1 or more")
    add_window(parser, default=DATASET_WINDOW)
    parser.add_argument("--seed", dest="camera_seed", default="0", metavar="S",
                        help="seed of the camera directions: the same seed, the same cameras "
                             "(default: 0; the groom's own seed is its preset's or parameters "
                             "file's)")
    parser.add_argument("--depth", default="npy", metavar="{npy,png}",
                        help="depth maps as float32 .npy or 16-bit PNG with their scale in "
                             "dataset.json (default: %(default)s)")
    groom_source.add_groom_options(parser, omit=("seed",))
    return parser


def run(args) -> int:
    """Grow (or load) the groom and write its dataset.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``dataset`` command: ``output`` (the folder), ``views``, ``camera_seed``,
        ``depth``, ``window_size`` and the groom options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 (bad input raises :class:`~hairvtk.cli.options.CommandError`, which
        :func:`hairvtk.cli.main` turns into one line and exit status 2).
    """
    from ..io.atomic import OutputError
    from ..view.dataset import check_dataset_folder

    source = groom_source.source(args)
    try:
        folder = check_dataset_folder(args.output, name="--output")
    except OutputError as error:
        raise CommandError(str(error)) from None
    views = parse_int(args.views, "--views")
    if not 1 <= views <= MAX_VIEWS:
        raise CommandError(f"--views must be an integer from 1 to {MAX_VIEWS}, got {views}")
    seed = parse_int(args.camera_seed, "--seed")
    if seed < 0:
        raise CommandError(f"--seed must be an integer >= 0, got {seed}")
    depth = parse_choice(args.depth, "--depth", DEPTH_FORMATS)
    size = window_size(args.window_size, DATASET_WINDOW)
    if max(size) > MAX_DATASET_SIDE:
        raise CommandError(f"--window-size must be at most {MAX_DATASET_SIDE} {MAX_DATASET_SIDE} "
                           f"for a dataset, got {size[0]} {size[1]}")
    source.check_memory()
    groom = source.groom(lod="auto")
    from ..view.dataset import write_dataset

    write_dataset(groom, folder, n_views=views, window_size=size, seed=seed, depth_format=depth)
    print(f"wrote {folder}/ ({views} views of {size[0]}x{size[1]}, {groom.n_strands} strands"
          f"{source.from_file}, cameras in sparse/0)")
    return 0
