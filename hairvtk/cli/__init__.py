"""The ``hairvtk`` command line: one module per command, over :mod:`hairvtk.values`.

``render``, ``show``, ``export``, ``stats``, ``compare``, ``convert``, ``check``,
``figures``, ``sweep``, ``serve``, ``simulate`` and ``dataset`` are each a module here
with ``add_parser(commands)`` and ``run(args) -> int``. Every command that
takes a groom takes it the same way (:mod:`hairvtk.cli.source`): a
positional ``PRESET|PARAMS.json|FILE`` or
``--preset``, and one option per :class:`~hairvtk.groom.params.HairParams`
field (``strands_per_cluster`` is ``--strands-per-cluster``). The text of
every option is read by :mod:`hairvtk.values`, which the web page uses too;
the picture options, the parser and its one-line errors are in
:mod:`hairvtk.cli.options`. Nothing else in hairvtk imports this package.

Bad input never gives a traceback: one line on stderr naming the option and
the value, exit status 2, and no output file (parameters, output paths and
the memory estimate are checked before any work, a modifier stack's as soon
as its guides exist; every file is written atomically). An allocation that
fails all the same (numpy's ``ArrayMemoryError``) is one line too, with exit
status 2. Ctrl-C exits with status 130 and leaves no partial file; SIGTERM
is taken the same way (the same clean-up, no partial file) and exits with
status 143, in every command but the interactive window (``show`` without
``--screenshot``), which it closes at once as before. A picture that comes
back blank where hair should show is an error too (exit status 2, nothing
written).

Examples
--------
>>> main(["stats", "--preset", "none", "--clusters", "2", "--strands-per-cluster", "3",
...       "--parts", "2", "--json"])  # doctest: +ELLIPSIS
{
  "base": "plane",
...
0
"""

from __future__ import annotations

import signal
import sys
import threading

from ..groom.errors import ParamError
from ..values import FIELDS, TextError, option_message, option_name  # noqa: F401 (the CLI's words)
from . import (
    check,
    compare,
    convert,
    dataset,
    export,
    figures,
    render,
    serve,
    show,
    simulate,
    stats,
    sweep,
)
from .options import PROG, CommandError, Parser, formatter, join_negative_values
from .source import DEFAULT_PRESET  # noqa: F401

#: The commands, in the order ``--help`` lists them: name -> module (add_parser, run).
COMMANDS = {"render": render, "show": show, "export": export, "stats": stats, "compare": compare,
            "convert": convert, "check": check, "figures": figures, "sweep": sweep, "serve": serve,
            "simulate": simulate, "dataset": dataset}


def build_parser() -> Parser:
    """The ``hairvtk`` argument parser, with every command's sub-parser.

    Returns
    -------
    Parser
        The parser (an :class:`argparse.ArgumentParser` whose errors are one line and exit
        status 2); ``parse_args`` gives a namespace whose ``command`` names the module of
        :data:`COMMANDS` that runs it.
    """
    from .._version import __version__

    parser = Parser(prog=PROG, formatter_class=formatter,
                    description="Hair and fur as twisted NURBS cylinders (Sokol, 'Modeling Hair "
                                "and Fur with NURBS'), on VTK and pyvista.",
                    epilog="Run 'hairvtk COMMAND --help' for a command's options. Quick start: "
                           "hairvtk render --preset fig13 -o fig13.png")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for module in COMMANDS.values():
        module.add_parser(commands)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the command is, so that it cleans up as it does on Ctrl-C."""


def _terminate(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # once: the clean-up runs to its end
    raise Terminated


def _takes_sigterm(args) -> bool:
    """Whether the command takes SIGTERM as Ctrl-C: every one but the interactive window.

    The window's event loop runs in VTK's C++ (a Python handler would wait for the next event;
    SIGTERM closes it at once, as before).
    """
    return not (args.command == "show" and getattr(args, "screenshot", None) is None)


def main(argv=None) -> int:
    """Run the command line; returns the exit status.

    Parameters
    ----------
    argv : list of str or None, default: None
        The arguments after the program's name (other values are turned into text);
        None reads ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 on success, 2 on bad input or too little memory (one line on
        stderr), 1 when a file cannot be written, 130 on Ctrl-C, 143 on SIGTERM (taken as
        Ctrl-C is: the command stops where it is and removes what it had not finished
        writing). ``--help`` and ``--version`` return 0.
    """
    from ..io import HairFormatError
    from ..view.options import BlankPictureError, NoWindowError

    parser = build_parser()
    taken, previous = False, None
    try:
        try:
            args = parser.parse_args(join_negative_values(sys.argv[1:] if argv is None
                                                          else [str(a) for a in argv]))
        except SystemExit as done:  # --help, --version
            return int(done.code or 0)
        if args.command is None:
            raise CommandError(f"a command is required: {', '.join(COMMANDS)} "
                               f"(see '{PROG} --help')")
        if _takes_sigterm(args) and threading.current_thread() is threading.main_thread():
            previous, taken = signal.signal(signal.SIGTERM, _terminate), True
        return COMMANDS[args.command].run(args)
    except (CommandError, TextError) as error:
        return _fail(str(error), 2)
    except (ParamError, HairFormatError) as error:  # raised while growing (base mesh, density map)
        return _fail(option_message(str(error)), 2)
    except MemoryError as error:  # numpy's ArrayMemoryError too: what the guard did not foresee
        return _fail(out_of_memory(error), 2)
    except (BlankPictureError, NoWindowError) as error:
        return _fail(str(error), 2)
    except Terminated:
        print(f"{PROG}: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except OSError as error:
        where = f" {error.filename!r}" if getattr(error, "filename", None) else ""
        return _fail(f"cannot write{where}: {error.strerror or error}", 1)
    finally:
        if taken:  # (None: a handler not set from Python, which cannot be put back)
            signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)


def out_of_memory(error: MemoryError) -> str:
    """The one line for an allocation that failed (numpy's ``ArrayMemoryError`` names its size).

    Parameters
    ----------
    error : MemoryError
        The failed allocation; numpy's ``ArrayMemoryError`` gives its size, shape and dtype.

    Returns
    -------
    str
        One line: what could not be allocated and what to do about it.

    Examples
    --------
    >>> out_of_memory(MemoryError())  # doctest: +ELLIPSIS
    'out of memory; make the groom smaller (fewer strands, or fewer points along them), ...'
    """
    size, shape = getattr(error, "_total_size", None), getattr(error, "shape", None)
    if size is not None and shape is not None:  # numpy's ArrayMemoryError
        text = (f"numpy could not allocate {size / 2**30:.3g} GiB for an array of shape "
                f"{tuple(shape)} ({getattr(error, 'dtype', '')})")
    else:
        text = " ".join(str(error).split()).rstrip(".")
    return (f"out of memory{': ' + text if text else ''}; make the groom smaller (fewer strands, "
            f"or fewer points along them), or free memory and run it again")


def _fail(message: str, status: int) -> int:
    message = " ".join(message.split())  # one line
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return status
