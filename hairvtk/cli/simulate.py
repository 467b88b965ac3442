"""``hairvtk simulate``: hair that moves, written as time-sampled USD, ``.npz``, ``.mp4`` or ``.gif``."""

from __future__ import annotations

import sys

from ..values import TextError, parse_float, parse_int, parse_vector
from ..view.animation import VIDEO_SIZE
from . import source as groom_source
from .options import (CommandError, add_command, add_view_options, add_window, output_path,
                      view_options, window_size)

#: Outputs, by suffix.
SUFFIXES = (".usdc", ".usda", ".usd", ".abc", ".npz", ".mp4", ".gif")
#: Options named after simulate()'s settings (the settings' errors name them).
SETTINGS = {"seconds": "--seconds", "fps": "--fps", "substeps": "--substeps", "gravity": "--gravity",
            "wind": "--wind", "turbulence": "--turbulence", "stiffness": "--stiffness",
            "damping": "--damping", "seed": "--wind-seed", "rigidity": "--rigidity",
            "thickness": "--collision-thickness"}


def add_parser(commands):
    parser = add_command(
        commands, "simulate", "simulate the groom's motion and write it (USD, abc, npz, mp4, gif)",
        "Simulate the groom under gravity and wind (its guides as inextensible chains with bending "
        "stiffness, children following through interpolate) and write the frames: .usdc/.usda "
        "(time-sampled BasisCurves with widths and the base, which Blender plays), .abc "
        "(Alembic time samples in the layout of Unreal's groom importer, its groom cache; "
        "needs hairvtk[alembic]), .npz, or "
        f".mp4/.gif (frames rendered off-screen, {VIDEO_SIZE[0]} x {VIDEO_SIZE[1]} unless "
        "--window-size says; needs pip install 'hairvtk[video]'). Lengths are "
        "in the groom's units: a unit is a centimetre (the USD export's metersPerUnit 0.01), so "
        "gravity defaults to 0,-980.665,0.")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="the file to write: " + ", ".join(SUFFIXES))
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
    video = parser.add_argument_group("video (.mp4, .gif)")
    video.add_argument("--workers", default=None, metavar="N",
                       help="render the frames on a local Dask cluster of N workers")
    video.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="render the frames on an existing Dask scheduler, e.g. "
                            "tcp://host:8786")
    add_window(parser, VIDEO_SIZE, "video frame size")
    add_view_options(parser)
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


def _workers(text):
    if text is None:
        return None
    try:
        value = parse_int(text, "--workers")
    except TextError:
        value = None
    if value is None or not 1 <= value <= 1024:
        raise CommandError(f"--workers must be an integer between 1 and 1024, got {text!r}")
    return value


def run(args) -> int:
    """Simulate the groom and write the frames; returns the exit status."""
    output = output_path(args.output, set(SUFFIXES))
    suffix = output.suffix.lower()
    settings = _settings(args)
    workers = _workers(args.workers)
    video = suffix in (".mp4", ".gif")
    if (workers is not None or args.scheduler is not None) and not video:
        raise CommandError(f"--workers and --scheduler render video frames; {output.name!r} is "
                           f"not .mp4 or .gif")
    if workers is not None and args.scheduler is not None:
        raise CommandError("--workers applies to a local cluster, not with --scheduler")
    size = window_size(args.window_size, VIDEO_SIZE)
    view = view_options(args) if video else {}
    if video:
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
    if workers is not None or args.scheduler is not None:
        from ..sweep.engine import MissingExtraError, require_extra

        try:
            require_extra()
        except MissingExtraError as error:
            raise CommandError(str(error)) from None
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
    client = None
    try:
        if video and (workers is not None or args.scheduler is not None):
            from ..sweep.engine import SweepError, connect, local_client

            try:
                client = connect(args.scheduler) if args.scheduler is not None else local_client(
                    workers)
            except SweepError as error:
                raise CommandError(f"--{error}") from None
        options = dict(window_size=size, client=client, progress=progress, **view) if video else {}
        animation.save(output, **options)
    finally:
        if client is not None:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None and args.scheduler is None:
                cluster.close()
    print(f"wrote {output} ({animation.n_frames} frames at {animation.fps:g} fps, "
          f"{animation.rest.n_strands} strands from {animation.rig.guides.n_curves} guides, "
          f"{animation.substeps} substeps a frame{source.from_file})")
    return 0
