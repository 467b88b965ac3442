"""Running a sweep: one task per groom on Dask, rows written as they finish.

Each task grows one groom (or loads one hair file) on a worker, measures it
with :func:`hairvtk.stats.summarize`, optionally renders a thumbnail, and
returns a small dictionary; the geometry stays on the worker. The client
writes every finished row at once to ``DIR/rows/<key>.json`` (atomically), so
an interrupted sweep loses at most the rows in flight, and a rerun skips the
rows already there. The tables, contact sheet and plots are rebuilt from
those files (:mod:`hairvtk.sweep.outputs`).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import time
import traceback
from pathlib import Path

from ..groom.errors import ParamError
from .spec import Task, default_render, load_spec

#: Modules a sweep needs beyond hairvtk's own (``pip install hairvtk[sweep]``).
REQUIRED = {"dask": "dask", "distributed": "dask[distributed]", "pandas": "pandas",
            "pyarrow": "pyarrow"}
#: Environment of the workers a :func:`local_client` starts: BLAS and Mesa's software
#: rasterizer (llvmpipe) on one thread per worker, VTK straight to EGL off-screen.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "LP_NUM_THREADS": "1", "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow"}
#: Dask's nanny sets ``MALLOC_TRIM_THRESHOLD_=65536`` for its workers, which turns off glibc's
#: dynamic mmap threshold: every large numpy temporary of a groom is then mapped afresh and
#: page-faulted, which costs system time on every groom. The workers of :func:`local_client`
#: keep glibc's default, as a plain process has.
UNSET_WORKER_ENV = ("MALLOC_TRIM_THRESHOLD_",)
#: Seconds between rewrites of the tables while rows arrive.
TABLE_EVERY = 2.0
ROWS = "rows"
THUMBNAILS = "thumbnails"


class MissingExtraError(ImportError):
    """dask, distributed, pandas or pyarrow is not installed."""


class SweepError(ParamError):
    """A bad argument of :func:`run` (output folder, client, workers)."""


def require_extra() -> None:
    """Raise :class:`MissingExtraError` (one line, what to install) if a sweep module is missing."""
    import importlib

    missing = []
    for module, package in REQUIRED.items():
        try:
            importlib.import_module(module)
        except ImportError:
            missing.append(package)
    if missing:
        raise MissingExtraError(f"sweeps need {', '.join(missing)}, which "
                                f"{'is' if len(missing) == 1 else 'are'} not installed: "
                                f"pip install 'hairvtk[sweep]'")


# ---------------------------------------------------------------- one task (on a worker)


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def _worker_address() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return "local"


def _memory_guard(params) -> None:
    """The memory guard, with this worker's memory limit when it is lower than the groom's."""
    from ..groom.memory import check_memory, memory_limit

    limit = None
    try:
        from distributed import get_worker

        limit = get_worker().memory_manager.memory_limit
    except (ImportError, ValueError, AttributeError):
        pass
    if limit and params.max_memory is None and limit < memory_limit(params):
        params = params.replace(max_memory=float(limit))
    check_memory(params)


def run_task(task: Task, outdir, render: dict | None, reference: dict | None = None) -> dict:
    """Grow (or load), measure and maybe render one row; never raises for a bad groom.

    Parameters
    ----------
    task : Task
    outdir : str
        The sweep's folder (thumbnails go to ``outdir/thumbnails/<key>.png``).
    render : dict or None
        :func:`hairvtk.view.render` options, or None for no thumbnail.
    reference : dict or None
        The spec's ``reference`` (:attr:`~hairvtk.sweep.spec.Spec.reference`): the row is
        scored against it with :func:`hairvtk.stats.precision_recall`.

    Returns
    -------
    dict
        ``key``, ``status`` (``"ok"`` or ``"error"``), ``error`` (one line or
        None), ``stats`` (the dictionary of ``hairvtk stats --json``, plus the
        thumbnail's ``image_coverage`` and ``orientation_coherence`` when rendered),
        ``seconds``, ``thumbnail`` (relative path or None), ``worker``; with a
        reference, ``reference`` (it) and ``scores`` (``{"precision_2mm_20deg": ...}``).
    """
    from threadpoolctl import threadpool_limits

    start = time.perf_counter()
    row = {"key": task.key, "status": "ok", "error": None, "stats": {}, "thumbnail": None,
           "render": render, "worker": _worker_address()}
    if reference is not None:
        row.update(reference=reference, scores={})
    try:
        with threadpool_limits(1):
            groom = _make_groom(task, render)
            from ..stats import summarize

            image = None
            if render is not None:
                from ..view import render as render_groom

                relative = f"{THUMBNAILS}/{task.key}.png"
                image = render_groom(groom, Path(outdir) / relative, **render)
                row["thumbnail"] = relative
            row["stats"] = summarize(groom, image=image)
            if reference is not None:
                row["scores"] = _scores(reference, groom, task.params.get("scale")
                                        if task.kind == "file" else None)
    except Exception as error:  # one bad groom is a row, never the end of the sweep
        row.update(status="error", error=_one_line(error))
        if not isinstance(error, (ValueError, TypeError, OSError, MemoryError)):
            row["traceback"] = traceback.format_exc(limit=-4)
    row["seconds"] = time.perf_counter() - start
    return row


def _make_groom(task: Task, render):
    if task.kind == "file":
        from ..io.load import load

        options = {k: v for k, v in task.params.items() if k != "scale"}  # scale: for scores
        return load(task.file, **options)
    from ..groom.params import HairParams
    from ..mesh.grooms import grow

    params = HairParams.from_dict(task.params)
    _memory_guard(params)
    # stats need no tessellation; "auto" and "lines" renders sample their own
    return grow(params, tessellate=render is not None and render.get("lod") == "full",
                progress=False)


#: The reference groom of the sweep on this worker: (its spec as JSON, the groom).
_REFERENCE: list = [None, None]


def _reference_groom(reference: dict):
    """The reference groom, grown or loaded once per process for a given reference."""
    text = json.dumps({k: reference.get(k) for k in ("params", "file")}, sort_keys=True)
    if _REFERENCE[0] != text:
        if "params" in reference:
            from ..groom.params import HairParams
            from ..mesh.grooms import grow

            groom = grow(HairParams.from_dict(reference["params"]), tessellate=False,
                         progress=False)
        else:
            from ..io.load import load

            groom = load(reference["file"])
        _REFERENCE[:] = [text, groom]
    return _REFERENCE[1]


def _scores(reference: dict, groom, scale) -> dict:
    """``{"precision_2mm_20deg": ..., ...}`` of ``groom`` against the reference."""
    from ..stats.matching import precision_recall, score_names

    thresholds = [tuple(pair) for pair in reference["thresholds"]]
    table = precision_recall(_reference_groom(reference), groom, thresholds=thresholds,
                             directed=reference["directed"], spacing=reference["spacing"],
                             scale=(reference.get("scale"), scale))
    row = {(d, a): k for k, (d, a) in enumerate(zip(table["distance_mm"], table["angle_deg"]))}
    return {name: float(table[metric][row[d, a]])
            for name, metric, d, a in score_names(thresholds)}


def _warm(render: bool) -> None:
    """Import what a task needs (once per worker, before the sweep's clock matters)."""
    import hairvtk.stats  # noqa: F401

    if render:
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
        import hairvtk.view  # noqa: F401


# ---------------------------------------------------------------- the client side


def local_client(n_workers: int | None = None):
    """A ``distributed.Client`` on a new ``LocalCluster``: one single-threaded process per core.

    The workers get :data:`WORKER_ENV` and glibc's default memory allocation
    (:data:`UNSET_WORKER_ENV`).

    Parameters
    ----------
    n_workers : int, default: the number of cores

    Returns
    -------
    distributed.Client
        A client of the new cluster (closing it closes the cluster).
    """
    require_extra()
    import dask
    from distributed import Client, LocalCluster

    n_workers = _check_workers(n_workers)
    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    environ.update(WORKER_ENV)
    environ.update({name: None for name in UNSET_WORKER_ENV})  # None: not set
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}):
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR,
                               host="127.0.0.1")
    return Client(cluster)


def connect(address: str, *, timeout: float = 10.0):
    """A ``distributed.Client`` on an existing cluster's scheduler (``tcp://host:8786``).

    Parameters
    ----------
    address : str
        The scheduler's address.
    timeout : float, default: 10.0
        Seconds to wait for the scheduler.

    Returns
    -------
    distributed.Client
        A client of that cluster.
    """
    require_extra()
    from distributed import Client

    if not isinstance(address, str) or not address.strip():
        raise SweepError(f"scheduler must be an address like tcp://host:8786, got {address!r}")
    try:
        return Client(address.strip(), timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as error:
        raise SweepError(f"scheduler {address!r} cannot be reached ({_one_line(error)})") from None


def _check_workers(n_workers):
    if n_workers is None:
        return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                   else os.cpu_count() or 1)
    if isinstance(n_workers, bool) or not isinstance(n_workers, int) or not 1 <= n_workers <= 1024:
        raise SweepError(f"workers must be an integer between 1 and 1024, got {n_workers!r}")
    return n_workers


def prepare_outdir(outdir) -> Path:
    """Make the sweep's folder (and ``rows/``, ``thumbnails/``); errors name the folder.

    Parameters
    ----------
    outdir : str or Path
        The sweep's folder (made if missing).

    Returns
    -------
    Path
        The folder.
    """
    outdir = Path(outdir)
    if outdir.exists() and not outdir.is_dir():
        raise SweepError(f"outdir is not a folder: {str(outdir)!r}")
    try:
        for sub in (ROWS, THUMBNAILS):
            (outdir / sub).mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise SweepError(f"outdir cannot be made: {str(outdir)!r} "
                         f"({error.strerror or error})") from None
    if not os.access(outdir, os.W_OK):
        raise SweepError(f"outdir is not writable: {str(outdir)!r}")
    return outdir


def read_rows(outdir) -> dict:
    """The finished rows in ``outdir/rows``, by key (unreadable files are left out).

    Parameters
    ----------
    outdir : str or Path
        The sweep's folder.

    Returns
    -------
    dict of str to dict
        Each finished row by its key.
    """
    rows = {}
    for path in sorted((Path(outdir) / ROWS).glob("*.json")):
        try:
            row = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(row, dict) and row.get("key") == path.stem:
            rows[path.stem] = row
    return rows


def _finished(row, outdir, render, reference=None) -> bool:
    """Whether a stored row answers the task as asked now.

    A thumbnail if one is wanted, the scores against this reference if there is one.
    """
    if row is None:
        return False
    if reference is not None and row.get("reference") != reference:
        return False
    if row.get("status") != "ok" or render is None:
        return True
    return (row.get("render") == render and row.get("thumbnail") is not None
            and (Path(outdir) / row["thumbnail"]).is_file())


def _write_row(outdir, row) -> None:
    from ..io import write_text_atomic

    write_text_atomic(Path(outdir) / ROWS / f"{row['key']}.json",
                      json.dumps(row, sort_keys=True, default=str))


def _failed_future_row(task, error) -> dict:
    return {"key": task.key, "status": "error", "error": _one_line(error), "stats": {},
            "thumbnail": None, "render": None, "worker": None, "seconds": None}


def run(spec, outdir, *, client=None, workers: int | None = None, render: bool | None = None,
        force: bool = False, progress: bool = False, plots: bool = True):
    """Run a sweep: grow, measure (and picture) every row of ``spec``, on Dask.

    Parameters
    ----------
    spec : dict, str or Path
        The spec (see :mod:`hairvtk.sweep.spec`), or a JSON file holding it.
    outdir : str or Path
        Folder for ``results.parquet``, ``results.csv``, ``spec.json``,
        ``rows/``, ``thumbnails/``, ``contact_sheet.png`` and ``plots/``.
    client : distributed.Client, "serial" or None, default: None
        Where the tasks run: an existing client (a cluster anywhere), a new
        ``LocalCluster`` (None; closed at the end) or this process, one task
        after another (``"serial"``).
    workers : int, default: the number of cores
        Worker processes of the new ``LocalCluster`` (``client=None`` only).
    render : bool or None, default: None
        Thumbnails at the spec's ``render`` options; None: if the spec has
        ``render``.
    force : bool, default: False
        Retry the rows that failed (finished rows are always kept).
    progress : bool, default: False
        A progress bar on stderr.
    plots : bool, default: True
        Write ``plots/`` (one figure per statistic and swept field).

    Returns
    -------
    pandas.DataFrame
        One row per groom of the spec, in the spec's order (see
        :func:`hairvtk.sweep.outputs.table`).

    Examples
    --------
    >>> import tempfile
    >>> table = run({"params": {"clusters": 2, "strands_per_cluster": 3},
    ...              "grid": {"parts": [2, 4]}}, tempfile.mkdtemp(), client="serial")
    >>> list(table["parts"]), list(table["status"])
    ([2, 4], ['ok', 'ok'])
    """
    require_extra()
    from . import outputs

    spec = load_spec(spec)
    for name, value in (("render", render), ("force", force), ("progress", progress),
                        ("plots", plots)):
        if not (isinstance(value, bool) or (name == "render" and value is None)):
            raise SweepError(f"{name} must be True or False, got {value!r}")
    if isinstance(client, str) and client != "serial":
        raise SweepError(f"client must be a distributed.Client, 'serial' or None, got {client!r}")
    if client is not None and workers is not None:
        raise SweepError(f"workers applies only to a new LocalCluster (client=None), "
                         f"got workers={workers!r} with a client")
    if client is None:
        _check_workers(workers)
    outdir = prepare_outdir(outdir)
    if render is None:
        render = spec.render is not None
    options = (spec.render if spec.render is not None else default_render()) if render else None

    from ..io import write_text_atomic

    write_text_atomic(outdir / "spec.json", json.dumps(spec.data, indent=2) + "\n")
    tasks = spec.tasks()
    rows = read_rows(outdir)
    reference = spec.reference
    todo = [t for t in tasks if not _finished(rows.get(t.key), outdir, options, reference)
            or (force and rows[t.key].get("status") != "ok")]
    n_skipped = len(tasks) - len(todo)

    bar = _progress_bar(len(todo), progress, n_skipped)
    last_write = [time.monotonic()]

    def arrived(row):
        _write_row(outdir, row)
        rows[row["key"]] = row
        bar.update(1)
        if time.monotonic() - last_write[0] > TABLE_EVERY:
            outputs.write_tables(outputs.table(spec, tasks, rows), outdir)
            last_write[0] = time.monotonic()

    own_client = client is None and todo
    try:
        if not todo:
            pass
        elif client == "serial":
            for task in todo:
                arrived(run_task(task, str(outdir), options, reference))
        else:
            if own_client:
                client = local_client(workers)
            _run_distributed(client, todo, str(outdir), options, arrived, reference)
    finally:
        bar.close()
        if own_client and client is not None and client != "serial":
            _close(client)
        rows.update(read_rows(outdir))  # the files are the truth (Ctrl-C may fall between)
        frame = outputs.table(spec, tasks, rows)
        outputs.write_tables(frame, outdir)
    if render:
        outputs.contact_sheet(frame, spec, outdir)
    if plots:
        outputs.plots(frame, spec, outdir)
    frame.attrs["skipped"] = n_skipped
    return frame


def _run_distributed(client, todo, outdir, options, arrived, reference=None) -> None:
    client.run(_warm, options is not None)
    suspects = _submit(client, todo, outdir, options, arrived, defer_failures=True,
                       reference=reference)
    # Dask blames a dead worker on every task it held, so a row that only stood in the queue
    # beside the one that crashed it may have been failed with it: each row the cluster lost
    # runs again alone, and what still fails then is its own row's error.
    for task in suspects:
        _submit(client, [task], outdir, options, arrived, defer_failures=False, tag="-alone",
                reference=reference)


def _submit(client, tasks, outdir, options, arrived, *, defer_failures, tag="", reference=None):
    """Run ``tasks`` on the cluster; rows arrive as they finish.

    ``run_task`` makes a row of every error of its own, so a future that fails was lost by the
    cluster (its workers died, it was cancelled): those tasks are returned instead of arriving when
    ``defer_failures``.
    """
    from distributed import as_completed

    by_key = {}
    futures = []
    for task in tasks:
        future = client.submit(run_task, task, outdir, options, reference,
                               key=f"hairvtk-sweep-{task.key}{tag}", pure=False)
        by_key[future.key] = task
        futures.append(future)
    lost = []
    try:
        for future in as_completed(futures):
            task = by_key[future.key]
            try:
                row = future.result()
            except Exception as error:  # KilledWorker: a worker died under it too many times
                if defer_failures:
                    lost.append(task)
                    future.release()
                    continue
                row = _failed_future_row(task, error)
            future.release()
            arrived(row)
    except BaseException:
        client.cancel(futures)
        raise
    return lost


def _close(client) -> None:
    cluster = client.cluster
    with contextlib.suppress(Exception):
        client.close()
    if cluster is not None:
        with contextlib.suppress(Exception):
            cluster.close()


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _progress_bar(total, enabled, skipped):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc="grooms", unit="groom", file=sys.stderr,
                postfix={"skipped": skipped} if skipped else None, dynamic_ncols=True)
