"""``hairvtk serve``: the interactive window's controls as a web page (trame).

The groom is named as for every command (``PRESET|PARAMS.json|FILE`` or
``--preset``, and the parameter options); a hair file is shown, not regrown.
The page itself is :mod:`hairvtk.view.web`.
"""

from __future__ import annotations

from ..mesh.lod import LODS
from ..values import TextError, parse_int
from ..view.web import DEFAULT_HOST, DEFAULT_PORT
from . import source as groom_source
from .options import CommandError, add_command, add_view_options, view_options


def add_parser(commands):
    """Add the ``hairvtk serve`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``serve`` command's parser.
    """
    parser = add_command(
        commands, "serve", "serve the interactive window as a web page (trame)",
        "Serve the window's controls (the paper's five sliders, messy/combed, the base, "
        "wireframe, the modifiers, the colour) as a web page rendered on this machine "
        "(off-screen, no GPU needed); a hair file gets the modifier sliders (clump, curl, cut), "
        "wireframe and the colour, and is not regrown. Binds to "
        "127.0.0.1 unless --host says otherwise. The URL it prints holds a random token, made at "
        "each start: the page and its websocket are refused without it (the first visit keeps "
        "it in a cookie), and from a page of another origin. Ctrl-C or SIGTERM stops it. "
        "Needs pip install hairvtk[web].")
    parser.add_argument("--port", default=str(DEFAULT_PORT), metavar="N",
                        help="port to listen on (default: %(default)s)")
    parser.add_argument("--host", default=DEFAULT_HOST, metavar="ADDRESS",
                        help="address to bind (default: %(default)s; 0.0.0.0 listens on every "
                             "address)")
    parser.add_argument("--no-token", action="store_true",
                        help="ask for no token (with a loopback --host only: 127.0.0.1, ::1 or "
                             "localhost); a page of another origin is still refused")
    parser.add_argument("--simulate", action="store_true",
                        help="run the simulation live in the page (play, wind and gravity "
                             "sliders), as 'hairvtk show --simulate' does in the window")
    parser.add_argument("--lod", default="auto", choices=LODS,
                        help="level of detail when the camera is still (default: %(default)s)")
    add_view_options(parser)
    groom_source.add_groom_options(parser)
    return parser


def run(args) -> int:
    """Check everything, then serve until stopped.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``serve`` command: ``host``, ``port``, ``no_token``, ``lod``,
        ``simulate``, the picture options of :mod:`hairvtk.cli.options` and the groom
        options of :mod:`hairvtk.cli.source`.

    Returns
    -------
    int
        The exit status: 0 once the server is stopped (Ctrl-C or SIGTERM). Bad input raises
        :class:`~hairvtk.cli.options.CommandError`, which :func:`hairvtk.cli.main` turns into
        one line and exit status 2.
    """
    from ..view import web

    try:
        web.require_trame()
    except RuntimeError as error:
        raise CommandError(str(error)) from None
    try:
        port = parse_int(args.port, "--port")
    except TextError:
        port = None
    if port is None or not 1 <= port <= 65535:
        raise CommandError(f"--port must be an integer between 1 and 65535, got {args.port!r}")
    try:
        host, port = web.check_address(args.host, port, token=not args.no_token)
    except ValueError as error:
        raise CommandError(str(error)) from None
    source = groom_source.source(args)
    view = view_options(args)
    source.check_memory()
    groom = None if source.params is not None else source.groom(lod="auto")
    if args.simulate:
        from ..mesh.grooms import simulation
        from ..view.web_player import serve_animation

        if groom is not None:  # a file's --modifier stack runs in the simulation
            from ..io.load import load

            live = simulation(load(source.path, **source.load_options),
                              modifiers=list(source.modifiers) or None)
        else:
            live = simulation(source.params)
        try:
            return serve_animation(live, host=host, port=port, token=not args.no_token,
                                   lod=args.lod, **view)
        except web.ListenError as error:
            raise CommandError(str(error)) from None
    try:
        return web.serve(source.params, groom, host=host, port=port, token=not args.no_token,
                         lod=args.lod, **view)
    except web.ListenError as error:
        raise CommandError(str(error)) from None
