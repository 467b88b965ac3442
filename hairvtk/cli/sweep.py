"""``hairvtk sweep SPEC.json --outdir DIR``: the command line of :func:`hairvtk.sweep.run`.

Bad input (the spec, the options, a scheduler that cannot
be reached, a missing extra) is one line and exit status 2, before anything
is written.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .options import CommandError, add_command

DESCRIPTION = (
    "Grow, measure (and picture) one groom per row of a sweep spec: the grid's combinations x "
    "random samples x seeds, plus hair files. Runs on a local Dask cluster (one worker per core) "
    "or on an existing one (--scheduler). Writes DIR/results.parquet, results.csv, spec.json, "
    "contact_sheet.png (with thumbnails) and plots/. Rerunning skips the rows already done; "
    "rows that failed are kept with their message and retried with --force.")


def add_parser(commands):
    """Add the ``hairvtk sweep`` command and its options to ``commands``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The subcommands of the ``hairvtk`` parser (what ``add_subparsers`` returns).

    Returns
    -------
    argparse.ArgumentParser
        The ``sweep`` command's parser.
    """
    sweep = add_command(commands, "sweep", "run a parameter sweep of grooms on Dask", DESCRIPTION)
    sweep.add_argument("spec", metavar="SPEC.json", help="the sweep spec (JSON)")
    sweep.add_argument("--outdir", required=True, metavar="DIR",
                       help="folder for the results (made if missing; rows already there are kept)")
    sweep.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="an existing Dask scheduler, e.g. tcp://host:8786 (default: a new "
                            "LocalCluster)")
    sweep.add_argument("--workers", default=None, metavar="N",
                       help="worker processes of the LocalCluster (default: one per core)")
    sweep.add_argument("--render", action="store_true",
                       help="render a thumbnail per groom (at the spec's 'render' options, or "
                            "320x240 at --lod auto) and a contact sheet; on if the spec has "
                            "'render'")
    sweep.add_argument("--force", action="store_true", help="retry the rows that failed")
    return sweep


def run(args) -> int:
    """Run ``hairvtk sweep``; returns the exit status (0, also when some rows failed).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``sweep`` command: ``spec`` (the sweep's file), ``outdir``, ``render``,
        ``force``, ``workers`` and ``scheduler``.

    Returns
    -------
    int
        The exit status: 0, also when some rows failed (``results.csv`` names them). Bad input
        raises :class:`~hairvtk.cli.options.CommandError`, which :func:`hairvtk.cli.main` turns
        into one line and exit status 2.
    """
    from ..sweep.engine import SweepError, connect
    from ..sweep.spec import SpecError, load_spec
    from .farm import check_cluster, parse_workers

    workers = parse_workers(args.workers)
    check_cluster(workers, args.scheduler)
    try:
        spec = load_spec(args.spec)
    except SpecError as error:
        raise CommandError(str(error)) from None
    outdir = Path(args.outdir)
    if outdir.exists() and not outdir.is_dir():
        raise CommandError(f"--outdir is not a folder: {str(outdir)!r}")
    client = None
    try:
        if args.scheduler is not None:
            try:
                client = connect(args.scheduler)
            except SweepError as error:
                raise CommandError(f"--{error}") from None
        from ..sweep.engine import run as run_sweep

        try:
            frame = run_sweep(spec, outdir, client=client, workers=workers,
                        render=True if args.render else None, force=args.force,
                        progress=sys.stderr.isatty())
        except SweepError as error:
            raise CommandError(f"--{error}") from None
    finally:
        if client is not None:
            client.close()
    n_failed = int((frame["status"] != "ok").sum())
    skipped = frame.attrs.get("skipped", 0)
    print(f"sweep in {outdir}: {len(frame)} rows ({len(frame) - n_failed} ok, {n_failed} failed"
          f"{', see results.csv' if n_failed else ''}), {skipped} already done")
    return 0
