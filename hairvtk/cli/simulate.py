"""``hairvtk simulate``: hair that moves.

Written as time-sampled USD, ``.npz``, ``.mp4`` or ``.gif``.
"""

from __future__ import annotations

import sys

from ..values import parse_float, parse_int, parse_vector
from ..view.animation import VIDEO_SIZE
from . import source as groom_source
from .options import (
    CommandError,
    add_command,
    add_engine_options,
    add_view_options,
    add_window,
    engine_options,
    output_path,
    view_options,
    window_size,
)

#: Outputs, by suffix.
SUFFIXES = (".usdc", ".usda", ".usd", ".abc", ".npz", ".mp4", ".gif")
#: Options named after simulate()'s settings (the settings' errors name them).
SETTINGS = {"seconds": "--seconds", "fps": "--fps", "substeps": "--substeps",
            "gravity": "--gravity", "wind": "--wind", "turbulence": "--turbulence",
            "stiffness": "--stiffness", "damping": "--damping", "seed": "--wind-seed",
            "rigidity": "--rigidity", "thickness": "--collision-thickness"}


def add_parser(commands):
    """Add the ``hairvtk simulate`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``simulate`` command's parser.
    """
    parser = add_command(
        commands, "simulate", "simulate the groom's motion and write it (USD, abc, npz, mp4, gif)",
        "Simulate the groom under gravity and wind (its guides as inextensible chains with bending "
        "stiffness, children following through interpolate) and write the frames: .usdc/.usda "
        "(time-sampled BasisCurves with widths and the base, which Blender plays), .abc "
        "(Alembic time samples in the layout of Unreal's groom importer, its groom cache; "
        "needs hairvtk[alembic]), .npz, or "
        f".mp4/.gif (frames rendered off-screen, {VIDEO_SIZE[0]} x {VIDEO_SIZE[1]} unless "
        "--window-size says; needs pip install 'hairvtk[video]'), or a folder DIR/ of "
        "frame_00000.png, ... With --engine mitsuba, --workers or --scheduler, or a folder, every "
        "frame is one Dask task (a rerun skips the frames already drawn). Lengths are "
        "in the groom's units: a unit is a centimetre (the USD export's metersPerUnit 0.01), so "
        "gravity defaults to 0,-980.665,0.")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="the file to write: " + ", ".join(SUFFIXES) + ", or a folder DIR/ "
                             "for the frames as PNG files")
    group = parser.add_argument_group("simulation")
    group.add_argument("--seconds", required=True, metavar="S", help="simulated time in seconds")
    group.add_argument("--fps", default="30", metavar="F", help="frames per second (default: 30)")
    group.add_argument("--substeps", default=None, metavar="N",
                       help="substeps per frame (default: 120 a second, at least 2)")
    group.add_argument("--gravity", default=None, metavar="X,Y,Z",
                       help="gravity in length units / s^2 (default: 0,-980.665,0, a unit a "
                            "centimetre)")
    group.add_argument("--wind", default=None, metavar="X,Y,Z",
                       help="wind, a push across the strands in length units / s^2 (default: none)")
    group.add_argument("--turbulence", default="0", metavar="X",
                       help="gusts and swirl, a fraction of the wind (default: 0)")
    group.add_argument("--wind-seed", default=None, metavar="N",
                       help="seed of the turbulence (default: 0)")
    group.add_argument("--stiffness", default=None, metavar="X",
                       help="relative bending stiffness: a horizontal strand would droop 1/(8 X) "
                            "of its length (EI/mu = X g L^3; default: 0.2)")
    group.add_argument("--rigidity", default=None, metavar="X",
                       help="the bending rigidity EI/mu itself, length^4 / s^2 (instead of "
                            "--stiffness)")
    group.add_argument("--damping", default=None, metavar="X",
                       help="velocity damping per second (default: 2)")
    group.add_argument("--collision-thickness", default=None, metavar="X",
                       help="how far points keep from the base (default: the strand radius)")
    group.add_argument("--no-collide", action="store_true", help="no collisions with the base")
    from .farm import add_cluster_options

    add_cluster_options(parser, "the video's frames, one task a frame,")
    add_window(parser, VIDEO_SIZE, "video frame size")
    add_view_options(parser)
    add_engine_options(parser)
    groom_source.add_groom_options(parser)
    return parser


def _settings(args) -> dict:
    from ..groom.dynamics import DAMPING, STIFFNESS, check_settings

    values = dict(
        seconds=parse_float(args.seconds, "--seconds"), fps=parse_float(args.fps, "--fps"),
        substeps=None if args.substeps is None else parse_int(args.substeps, "--substeps"),
        gravity=None if args.gravity is None else parse_vector(args.gravity, "--gravity"),
        wind=None if args.wind is None else parse_vector(args.wind, "--wind"),
        turbulence=parse_float(args.turbulence, "--turbulence"),
        stiffness=STIFFNESS if args.stiffness is None else parse_float(args.stiffness,
                                                                       "--stiffness"),
        damping=DAMPING if args.damping is None else parse_float(args.damping, "--damping"),
        seed=None if args.wind_seed is None else parse_int(args.wind_seed, "--wind-seed"),
        rigidity=None if args.rigidity is None else parse_float(args.rigidity, "--rigidity"),
        thickness=None if args.collision_thickness is None else parse_float(
            args.collision_thickness, "--collision-thickness"))
    if args.stiffness is not None and args.rigidity is not None:
        raise CommandError("--stiffness and --rigidity both set the bending stiffness; give one")
    try:
        check_settings(**values)
    except (TypeError, ValueError) as error:
        message = str(error)
        name = message.split(" ", 1)[0]
        raise CommandError(SETTINGS.get(name, name) + message[len(name):]) from None
    return values


def run(args) -> int:
    """Simulate the groom and write the frames; returns the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``simulate`` command: ``output`` (an animation file, a video or a folder
        of frames), ``seconds``, ``fps``, ``substeps``, ``gravity``, ``wind``,
        ``wind_seed``, ``turbulence``, ``stiffness``, ``rigidity``, ``damping``,
        ``no_collide``, ``collision_thickness``, ``window_size``, ``workers``,
        ``scheduler``, the picture and engine options of :mod:`hairvtk.cli.options` and the
        groom options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0, or when frames are rendered on Dask 1 when frames failed twice. Bad
        input raises :class:`~hairvtk.cli.options.CommandError`, which :func:`hairvtk.cli.main`
        turns into one line and exit status 2.
    """
    from .farm import check_cluster, is_folder_output, parse_workers

    folder = is_folder_output(args.output)
    output = None if folder else output_path(args.output, set(SUFFIXES))
    suffix = "" if folder else output.suffix.lower()
    settings = _settings(args)
    workers = parse_workers(args.workers)
    video = folder or suffix in (".mp4", ".gif")
    engine = engine_options(args)
    if (workers is not None or args.scheduler is not None or engine) and not video:
        given = "--engine mitsuba" if engine else "--workers and --scheduler"
        raise CommandError(f"{given} render video frames; {output.name!r} is not .mp4, .gif "
                           f"or a folder")
    farm = folder or bool(engine) or workers is not None or args.scheduler is not None
    if farm:
        check_cluster(workers, args.scheduler)
    size = window_size(args.window_size, VIDEO_SIZE)
    view = view_options(args) if video else {}
    if video and not folder:
        from ..view.animation import MissingVideoError, require_video

        try:
            require_video(suffix)
        except MissingVideoError as error:
            raise CommandError(str(error)) from None
    if suffix in (".usd", ".usda", ".usdc"):
        try:
            import pxr  # noqa: F401
        except ImportError:
            from ..io.usd import USD_HINT

            raise CommandError(f"cannot write {str(output)!r}: {USD_HINT}") from None
    if suffix == ".abc":
        from ..io.alembic import _alembic
        from ..io.hair import HairFormatError

        try:
            _alembic()
        except HairFormatError as error:
            raise CommandError(f"cannot write {str(output)!r}: {error}") from None
    source = groom_source.source(args)
    source.check_memory()
    stack = None
    if source.params is not None:
        groom = source.params
    else:  # a file: its --modifier stack runs in the simulation (children follow their guides)
        from ..io.load import load

        groom = load(source.path, **source.load_options)
        stack = list(source.modifiers) or None
    from ..groom.errors import ParamError
    from ..mesh.grooms import simulate

    progress = sys.stderr.isatty()
    try:
        animation = simulate(groom, progress=progress, collide=not args.no_collide,
                             modifiers=stack, **settings)
    except ParamError:
        raise
    except (TypeError, ValueError) as error:
        raise CommandError(str(error)) from None
    if farm:
        from ..sweep.farm import make_job
        from .farm import render_frames

        job = make_job(animation.rest, window_size=size, **view, **engine)
        status = render_frames(animation, args.output, job, workers=workers,
                               scheduler=args.scheduler)
        print(f"simulated {animation.n_frames} frames at {animation.fps:g} fps, "
              f"{animation.rest.n_strands} strands from {animation.rig.guides.n_curves} guides, "
              f"{animation.substeps} substeps a frame{source.from_file}")
        return status
    options = dict(window_size=size, progress=progress, **view) if video else {}
    animation.save(output, **options)
    print(f"wrote {output} ({animation.n_frames} frames at {animation.fps:g} fps, "
          f"{animation.rest.n_strands} strands from {animation.rig.guides.n_curves} guides, "
          f"{animation.substeps} substeps a frame{source.from_file})")
    return 0
