"""Parameter sweeps on Dask (issue 15): the spec, the rows, the engines, resuming, failures.

The engines are real: a ``distributed.LocalCluster`` of two worker processes
(one for the session: the ``local_client`` fixture in conftest.py), and a
``dask scheduler`` with two ``dask worker`` processes on 127.0.0.1 (one for the
module, started again if a test killed a worker; always stopped), one of which is
killed mid-sweep. The interrupt and kill tests cannot race the sweep: its last rows
wait for a gate (a file) that the test opens only after the interrupt or the kill,
so the sweep is never done before them, and the tests poll for the rows they need.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")
distributed = pytest.importorskip("distributed")

from hairvtk import HairParams, grow  # noqa: E402
from hairvtk.cli import main  # noqa: E402
from hairvtk.stats import summarize  # noqa: E402
from hairvtk.sweep import SpecError, SweepError, run, validate_spec  # noqa: E402
from hairvtk.sweep.engine import read_rows  # noqa: E402
from hairvtk.sweep.spec import render_options  # noqa: E402

SMALL = {"clusters": 4, "strands_per_cluster": 5}
STATS_KEYS = None  # filled lazily: the keys of ``hairvtk stats --json``


def stats_keys():
    global STATS_KEYS
    if STATS_KEYS is None:
        STATS_KEYS = list(summarize(grow(HairParams(**SMALL, parts=2))))
    return STATS_KEYS


def small_spec(**extra):
    spec = {"params": dict(SMALL), "grid": {"parts": [2, 4], "style": ["messy", "combed"]},
            "seeds": 2}
    spec.update(extra)
    return spec


# ---------------------------------------------------------------- the spec


@pytest.mark.parametrize("spec, message", [
    ([], r"spec: must be a JSON object, got list"),
    ({"params": {}, "grids": {}}, r"unknown key 'grids'"),
    ({"seeds": 3}, r"asks for nothing"),
    ({"params": "fig99"}, r"params: unknown preset 'fig99'"),
    ({"params": {"clusterz": 3}}, r"params: unknown field 'clusterz'"),
    ({"params": {"parts": 0}}, r"params: parts must be an integer >= 1, got 0"),
    ({"grid": {"parts": 3}}, r"grid: parts must be a non-empty list of values, got 3"),
    ({"grid": {"parts": []}}, r"grid: parts must be a non-empty list"),
    ({"grid": {"seed": [1, 2]}}, r"grid: 'seed' cannot be swept \(use 'seeds'\)"),
    ({"grid": {"colour": [1]}}, r"grid: unknown field 'colour'"),
    ({"grid": {"parts": [2, -1]}}, r"grid: parts=-1: parts must be an integer >= 1, got -1"),
    ({"grid": {"style": ["messy", "wavy"]}}, r"grid: style='wavy': style must be one of"),
    ({"grid": {"parts": [2, 2.0]}}, r"grid: parts repeats a value"),
    ({"params": {"base": "torus", "base_size": 100}, "grid": {"minor_radius": [50, 120]}},
     r"grid: minor_radius=120: minor_radius must be < base_size"),
    ({"random": {"n": 0, "ranges": {"parts": [1, 3]}}},
     r"random: n must be an integer >= 1, got 0"),
    ({"random": {"n": 2, "ranges": {}}}, r"random: ranges must be a non-empty object"),
    ({"random": {"n": 2, "ranges": {"parts": [3, 1]}}}, r"random.ranges: parts must be \[lo, hi\]"),
    ({"random": {"n": 2, "ranges": {"parts": [1, 2.5]}}}, r"parts is an integer field"),
    ({"random": {"n": 2, "ranges": {"style": [0, 1]}}}, r"style is not numeric"),
    ({"random": {"n": 2, "ranges": {"parts": [1, 3]}, "sed": 1}}, r"random: unknown key 'sed'"),
    ({"grid": {"parts": [2]}, "random": {"n": 2, "ranges": {"parts": [1, 3]}}},
     r"'parts' is also in grid"),
    ({"params": {}, "seeds": 0}, r"seeds must be a count >= 1 or a list of integers >= 0, got 0"),
    ({"params": {}, "seeds": [1, -2]}, r"seeds must be .* got \[1, -2\]"),
    ({"params": {}, "seeds": [1, 1]}, r"seeds repeats a seed"),
    ({"params": {}, "render": {"window_size": [10, 10]}}, r"render: window_size must be two"),
    ({"params": {}, "render": {"lod": "medium"}}, r"render: lod must be one of full, auto, lines"),
    ({"params": {}, "render": {"camera": "above"}}, r"render: camera must be one of"),
    ({"params": {}, "render": {"colour": "red"}}, r"render: unknown option 'colour' \(known: "),
    ({"files": ["no/such.hair"]}, r"files: no such file 'no/such.hair'"),
    ({"params": {}, "description": 3}, r"description must be a string"),
])
def test_bad_specs_are_one_line_errors_naming_the_key_and_value(spec, message):
    with pytest.raises(SpecError, match=message) as info:
        validate_spec(spec)
    assert "\n" not in str(info.value)


def test_render_options_follow_the_render_signature():
    options = render_options()
    assert {"window_size", "lod", "camera"} <= set(options)
    assert "groom" not in options and "filename" not in options
    spec = validate_spec({"params": {}, "render": {"camera": "front", "window_size": [64, 48]}})
    assert spec.render == {"window_size": [64, 48], "lod": "auto", "camera": "front"}


def test_tasks_cross_the_grid_random_samples_and_seeds_in_order():
    spec = validate_spec({"params": {"preset": "fig13", **SMALL},
                          "grid": {"parts": [2, 4], "style": ["messy", "combed"]},
                          "random": {"n": 3, "ranges": {"length_range": [10, 20],
                                                        "rest_angle_range": [0, 30]}},
                          "seeds": [5, 7]})
    tasks = spec.tasks()
    assert len(tasks) == 2 * 2 * 3 * 2
    assert [t.seed for t in tasks[:4]] == [5, 7, 5, 7]
    assert [(t.swept["parts"], t.swept["style"]) for t in tasks[::6]] == [
        (2, "messy"), (2, "combed"), (4, "messy"), (4, "combed")]
    draws = [t.swept["length_range"] for t in tasks[:6:2]]
    assert len(set(draws)) == 3 and all(10 <= d <= 20 for d in draws)
    assert [t.params["base"] for t in tasks] == ["sphere"] * len(tasks)  # the preset's base
    assert len({t.key for t in tasks}) == len(tasks)
    again = validate_spec(json.loads(json.dumps(spec.data))).tasks()
    assert [t.key for t in again] == [t.key for t in tasks]  # same parameters, same keys
    other = validate_spec({**spec.data, "random": {**spec.data["random"], "seed": 1}}).tasks()
    assert other[0].swept["length_range"] != tasks[0].swept["length_range"]


def test_the_grid_may_sweep_presets():
    spec = validate_spec({"params": dict(SMALL), "grid": {"preset": ["fig11", "fig13", "fig15"],
                                                          "style": ["messy", "combed"]}})
    tasks = spec.tasks()
    assert [(t.swept["preset"], t.swept["style"]) for t in tasks[:3]] == [
        ("fig11", "messy"), ("fig11", "combed"), ("fig13", "messy")]
    assert [t.params["base"] for t in tasks[::2]] == ["plane", "sphere", "torus"]
    assert [t.params["base_size"] for t in tasks[::2]] == [400.0, 250.0, 400.0]  # the presets'
    assert all(t.params["clusters"] == 4 for t in tasks)  # params' own fields over the presets'
    assert spec.swept_fields == ["preset", "style"]
    with pytest.raises(SpecError,
                       match=r"grid: preset must be a preset name or a JSON file, got 3"):
        validate_spec({"grid": {"preset": ["fig11", 3]}})
    with pytest.raises(SpecError, match=r"grid: preset='fig99': unknown preset 'fig99'"):
        validate_spec({"grid": {"preset": ["fig11", "fig99"]}})


def test_modifier_stacks_can_be_swept(tmp_path):
    curl = {"type": "curl", "radius": 2.0}
    spec = {"params": dict(SMALL, parts=4), "grid": {"modifiers": [[], [curl]]}, "seeds": 2}
    table = run(spec, tmp_path, client="serial")
    assert (table["status"] == "ok").all(), table["error"].tolist()
    assert table["modifiers"][0] == "[]" and json.loads(table["modifiers"][2])[0]["type"] == "curl"
    plain = table[table["modifiers"] == "[]"]["tortuosity_mean"].to_numpy()
    curled = table[table["modifiers"] != "[]"]["tortuosity_mean"].to_numpy()
    assert (curled > plain).all()  # a curl lengthens the spines
    assert (tmp_path / "plots" / "tortuosity_mean_vs_modifiers.png").is_file()
    expected = summarize(grow(HairParams(**SMALL, parts=4, modifiers=[curl], seed=1)))
    assert table["tortuosity_mean"][3] == expected["tortuosity_mean"]


def test_keys_ignore_how_a_value_is_written():
    a = validate_spec({"params": {}, "grid": {"rest_angle_range": [20]}}).tasks()
    b = validate_spec({"params": {"rest_angle_range": 20.0}}).tasks()
    assert a[0].key == b[0].key


# ---------------------------------------------------------------- rows, serially


@pytest.fixture(scope="module")
def serial_sweep(tmp_path_factory):
    outdir = tmp_path_factory.mktemp("serial")
    return outdir, run(small_spec(), outdir, client="serial")


def test_rows_hold_the_swept_fields_seed_and_every_statistic(serial_sweep):
    outdir, table = serial_sweep
    assert len(table) == 8 and (table["status"] == "ok").all()
    for column in ["key", "parts", "style", "seed", "seconds", "thumbnail", "error", *stats_keys()]:
        assert column in table.columns, column
    assert list(table["parts"]) == [2] * 4 + [4] * 4
    assert list(table["seed"]) == [0, 1] * 4
    assert (table["seconds"] > 0).all() and table["thumbnail"].isna().all()
    # identical statistics to growing the same groom here
    row = table.iloc[7]  # parts 4, combed, seed 1
    expected = summarize(grow(HairParams(**SMALL, parts=int(row["parts"]), style=row["style"],
                                         seed=int(row["seed"]))))
    for key, value in expected.items():
        if isinstance(value, float):
            assert row[key] == value, key
        elif key not in ("parts", "style"):
            assert row[key] == value, key
    assert expected["cluster_coherence_mean"] == 1.0 and row["style"] == "combed"


def test_tables_and_spec_are_written(serial_sweep):
    outdir, table = serial_sweep
    parquet = pd.read_parquet(outdir / "results.parquet")
    csv = pd.read_csv(outdir / "results.csv")
    assert list(parquet["key"]) == list(table["key"]) == list(csv["key"])
    np.testing.assert_allclose(csv["tortuosity_mean"], table["tortuosity_mean"], rtol=1e-12)
    assert json.loads((outdir / "spec.json").read_text()) == small_spec()
    assert len(list((outdir / "rows").glob("*.json"))) == 8
    plots = sorted(p.name for p in (outdir / "plots").glob("*.png"))
    assert "tortuosity_mean_vs_parts.png" in plots
    assert "cluster_coherence_mean_vs_style.png" in plots
    assert "n_strands_vs_parts.png" not in plots  # constant over the sweep: nothing to plot
    assert not (outdir / "contact_sheet.png").exists()  # no thumbnails asked for


def test_rerun_skips_finished_rows(serial_sweep, tmp_path):
    outdir, table = serial_sweep
    work = tmp_path / "again"
    shutil.copytree(outdir, work)
    before = {p.name: p.stat().st_mtime_ns for p in (work / "rows").iterdir()}
    spec = small_spec(grid={"parts": [2, 4, 6], "style": ["messy", "combed"]})  # 4 rows more
    again = run(spec, work, client="serial", plots=False)
    assert again.attrs["skipped"] == 8 and len(again) == 12
    after = {p.name: p.stat().st_mtime_ns for p in (work / "rows").iterdir()}
    assert all(after[name] == stamp for name, stamp in before.items())
    pd.testing.assert_frame_equal(again[again["parts"] < 6].reset_index(drop=True)
                                  .drop(columns="seconds"),
                                  table.drop(columns="seconds"), check_dtype=False)


def test_failed_rows_are_recorded_and_retried_on_force(tmp_path):
    spec = {"params": dict(SMALL, parts=2), "random": {"n": 6, "ranges":
                                                       {"rest_angle_range": [-30.0, 10.0]}}}
    table = run(spec, tmp_path, client="serial", plots=False)
    failed = table[table["status"] == "error"]
    assert len(table) == 6 and 0 < len(failed) < 6  # the draws below 0 fail, the sweep goes on
    assert (failed["rest_angle_range"] < 0).all()
    assert failed["error"].str.contains("rest_angle_range must be >= 0").all()
    assert failed["tortuosity_mean"].isna().all()
    ok = table[table["status"] == "ok"]
    assert ok["error"].isna().all() and ok["tortuosity_mean"].notna().all()
    rows = read_rows(tmp_path)
    again = run(spec, tmp_path, client="serial", plots=False)
    assert again.attrs["skipped"] == 6  # failures are kept without --force
    forced = run(spec, tmp_path, client="serial", plots=False, force=True)
    assert forced.attrs["skipped"] == len(ok)
    retried = read_rows(tmp_path)
    for key in failed["key"]:
        assert retried[key]["seconds"] != rows[key]["seconds"]  # ran again
    for key in ok["key"]:
        assert retried[key] == rows[key]


def test_the_memory_guard_applies_to_each_row(tmp_path):
    table = run({"params": dict(SMALL, max_memory=1000.0), "seeds": 2}, tmp_path,
                client="serial", plots=False)
    assert (table["status"] == "error").all()
    assert table["error"].str.startswith("MemoryLimitError: the groom needs about").all()


def test_file_rows(tmp_path):
    import hairvtk

    groom = grow(HairParams(**SMALL, parts=3))
    path = tmp_path / "groom.hair"
    hairvtk.io.write_hair(path, groom.spines)
    (tmp_path / "bad.hair").write_bytes(b"HAIR but not really")
    spec = {"params": dict(SMALL, parts=3), "files": ["groom.hair", "bad.hair"]}
    (tmp_path / "spec.json").write_text(json.dumps(spec))  # files are read next to the spec
    table = run(tmp_path / "spec.json", tmp_path / "out", client="serial")
    assert list(table["kind"]) == ["groom", "file", "file"]
    assert list(table["file"][1:]) == [str(path), str(tmp_path / "bad.hair")]
    assert table["status"][2] == "error" and "bad.hair" in table["error"][2]
    if not hasattr(hairvtk, "load"):  # until hairvtk.load exists: the row says what is missing
        assert "needs hairvtk.load" in table["error"][1]
        return
    assert table["status"][1] == "ok", table["error"][1]
    assert table["n_strands"][1] == groom.n_strands
    assert table["seed"].isna()[1] and table["seed"][0] == 0
    expected = summarize(hairvtk.load(path))
    assert table["tortuosity_mean"][1] == expected["tortuosity_mean"]
    with pytest.raises(SpecError, match=r"files: unknown option 'radios' for 'groom.hair' "
                                        r"\(known: path, base, radius"):
        validate_spec({"files": [{"path": "groom.hair", "radios": 2}]}, folder=tmp_path)
    options = validate_spec({"files": [{"path": "groom.hair", "radius": 2.0}]},
                            folder=tmp_path).tasks()
    assert options[0].params == {"radius": 2.0} and options[0].key != table["key"][1]


def test_run_rejects_bad_arguments(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(SweepError, match="outdir is not a folder"):
        run(small_spec(), tmp_path / "file", client="serial")
    with pytest.raises(SweepError, match="workers must be an integer between 1 and 1024, got 0"):
        run(small_spec(), tmp_path / "a", workers=0)
    with pytest.raises(SweepError, match="client must be a distributed.Client, 'serial' or None"):
        run(small_spec(), tmp_path / "a", client="local")
    with pytest.raises(SweepError, match="force must be True or False, got 'yes'"):
        run(small_spec(), tmp_path / "a", client="serial", force="yes")
    assert not (tmp_path / "a").exists()


# ---------------------------------------------------------------- a LocalCluster


class _CrashOnNineParts(distributed.WorkerPlugin):
    """On every worker, also those started again: a row of ``parts`` = 9 ends the worker's
    process at once, as a segfault in a reader or the renderer would."""

    def setup(self, worker):
        import hairvtk.sweep.engine as engine

        real = engine.run_task

        def run_task(task, outdir, render, *rest):
            if task.params.get("parts") == 9:
                os._exit(70)
            return real(task, outdir, render, *rest)

        self.real = real
        engine.run_task = run_task

    def teardown(self, worker):
        import hairvtk.sweep.engine as engine

        engine.run_task = self.real


@pytest.mark.cluster
@pytest.mark.timeout(300)
def test_a_groom_that_kills_every_worker_it_meets_is_an_error_row(tmp_path):
    import dask

    from hairvtk.sweep import local_client as make

    # A cluster of its own: the deaths and restarts must not reach the session's shared one.
    # The LocalCluster closes a worker's nanny for good when no worker of its name is back
    # ``distributed.deploy.lost-worker-timeout`` (15 s) after a death; here the same worker
    # dies again and again, and under load one of those checks fell between a death and the
    # restart (the cluster was one worker short for good): the check is put off here.
    with dask.config.set({"distributed.deploy.lost-worker-timeout": "1h"}):
        client = make(2)
        scheduler = client.cluster.scheduler
        scheduler.allowed_failures = 1  # one death per task here
        client.register_plugin(_CrashOnNineParts(), name="crash-on-nine-parts")
        try:
            spec = {"params": dict(SMALL), "grid": {"parts": [2, 9, 3]}, "seeds": 2}
            table = run(spec, tmp_path, client=client, plots=False)
            # the sweep ends: the killer's rows are errors naming the deaths, the others measured
            assert len(table) == 6 and table["key"].is_unique
            killed = table[table["parts"] == 9]
            assert (killed["status"] == "error").all()
            assert killed["error"].str.contains("died", case=False).all(), killed["error"].tolist()
            assert (killed["error"].str.count("\n") == 0).all()
            assert killed["tortuosity_mean"].isna().all()
            rest = table[table["parts"] != 9]
            assert (rest["status"] == "ok").all() and rest["tortuosity_mean"].notna().all(), \
                rest["error"].tolist()
            assert len(list((tmp_path / "rows").glob("*.json"))) == 6
            # the cluster started its workers again and goes on
            client.wait_for_workers(2, timeout=180)
            again = run(spec, tmp_path, client=client, plots=False)
            assert again.attrs["skipped"] == 6
        finally:
            cluster = client.cluster
            client.close()
            cluster.close()


def _worker_environ():
    names = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "LP_NUM_THREADS",
             "VTK_DEFAULT_OPENGL_WINDOW", "MALLOC_TRIM_THRESHOLD_")
    return {name: os.environ.get(name) for name in names}


def test_local_cluster_workers_are_single_threaded_with_the_default_allocator(local_client):
    environs = local_client.run(_worker_environ)
    assert len(environs) == 2
    for environ in environs.values():
        assert environ == {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                           "LP_NUM_THREADS": "1", "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow",
                           "MALLOC_TRIM_THRESHOLD_": None}


@pytest.mark.timeout(180)
def test_local_cluster_gives_the_serial_rows_with_thumbnails(local_client, serial_sweep, tmp_path):
    _, serial = serial_sweep
    spec = small_spec(render={"window_size": [96, 72]})
    table = run(spec, tmp_path, client=local_client, plots=False)  # plots: see serial_sweep
    assert len(local_client.scheduler_info()["workers"]) == 2
    assert (table["status"] == "ok").all()
    assert table["worker"].str.startswith("tcp://127.0.0.1:").all()
    columns = ["key", "parts", "style", "seed", *stats_keys()[1:]]
    pd.testing.assert_frame_equal(table[columns], serial[columns])  # same numbers in any process
    from PIL import Image

    for relative in table["thumbnail"]:
        with Image.open(tmp_path / relative) as image:
            assert image.size == (96, 72)
            pixels = np.asarray(image.convert("RGB"))
        assert (pixels != pixels[0, 0]).any(axis=-1).mean() > 0.05  # hair and base were drawn
    with Image.open(tmp_path / "contact_sheet.png") as sheet:
        width, height = sheet.size
    assert width > 2 * 240 and height > 4 * 180  # two seeds a line, four combinations
    # the first tile is the first row's thumbnail
    tile = np.asarray(Image.open(tmp_path / table["thumbnail"][0]).convert("RGB")
                      .resize((240, 180), Image.LANCZOS), dtype=float)
    first = np.asarray(Image.open(tmp_path / "contact_sheet.png").convert("RGB"),
                       dtype=float)[6:186, 6:246]
    assert np.abs(first - tile).mean() < 1.0


@pytest.mark.timeout(120)
def test_cli_sweep_on_a_local_cluster(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"params": dict(SMALL), "grid": {"parts": [2, 3]}}))
    assert main(["sweep", spec, "--outdir", tmp_path / "out", "--workers", "2"]) == 0
    out = capsys.readouterr().out
    assert "2 rows (2 ok, 0 failed), 0 already done" in out
    assert len(pd.read_parquet(tmp_path / "out" / "results.parquet")) == 2
    assert main(["sweep", spec, "--outdir", tmp_path / "out"]) == 0
    assert "2 already done" in capsys.readouterr().out


# ---------------------------------------------------------------- interrupted and killed sweeps

#: 32 rows; the last 8 (``parts`` = 9) wait for the gate, so none of these sweeps can be
#: done before the test interrupts or kills it.
GATED = {"params": {"clusters": 10, "strands_per_cluster": 20}, "grid": {"parts": [3, 5, 7, 9]},
         "seeds": 8}

#: A Dask worker preload (``dask worker --preload``, or the ``distributed.worker.preload``
#: setting): rows of ``parts`` = 9 wait until the file ``$HAIRVTK_TEST_GATE`` exists, for
#: 120 s at most; a worker waiting there says so in a file ``waiting-NAME`` beside it. A
#: worker asked to close stops waiting at once (its row fails), so the gate never holds up
#: the close of an interrupted sweep's cluster.
GATE_PRELOAD = """
import os
import time
from pathlib import Path


def dask_setup(worker):
    from distributed.core import Status

    import hairvtk.sweep.engine as engine

    gate, real = Path(os.environ["HAIRVTK_TEST_GATE"]), engine.run_task
    closing = (Status.closing, Status.closed, Status.failed)

    def run_task(task, outdir, render, *rest):
        if task.params.get("parts") == 9 and not gate.exists():
            gate.with_name(f"waiting-{worker.name}").touch()
            deadline = time.monotonic() + 120
            while not gate.exists() and time.monotonic() < deadline:
                if worker.status in closing:
                    raise RuntimeError("the worker is closing: the gated row is not run")
                time.sleep(0.02)
        return real(task, outdir, render, *rest)

    engine.run_task = run_task
"""


def _gate(folder: Path):
    """The preload script and the (closed) gate it waits for, in ``folder``."""
    preload = folder / "gate_preload.py"
    preload.write_text(GATE_PRELOAD)
    gate = folder / "gate"
    gate.unlink(missing_ok=True)
    return preload, gate


def _wait_for(path: Path, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not path.exists():
        if time.monotonic() > deadline:
            raise AssertionError(f"no {path.name} after {timeout} s")
        time.sleep(0.02)


def _wait_for_rows(outdir: Path, n: int, timeout: float, *, worker: str | None = None) -> int:
    """Poll until ``n`` rows are written (one of them, given ``worker``, by that worker)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rows = sorted((outdir / "rows").glob("*.json")) if (outdir / "rows").is_dir() else []
        if len(rows) >= n and (worker is None or any(
                json.loads(path.read_text()).get("worker") == worker for path in rows)):
            return len(rows)
        time.sleep(0.02)
    raise AssertionError(f"fewer than {n} rows{f' (one by {worker})' if worker else ''} "
                         f"after {timeout} s")


@pytest.mark.timeout(360)
@pytest.mark.parametrize("sent, status, said", [
    (signal.SIGINT, 130, "hairvtk: interrupted"),
    (signal.SIGTERM, 143, "hairvtk: terminated"),  # taken as Ctrl-C is
], ids=["ctrl-c", "sigterm"])
def test_ctrl_c_keeps_the_finished_rows_and_stops_the_local_cluster(tmp_path, sent, status, said):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(GATED))
    outdir = tmp_path / "out"
    preload, gate = _gate(tmp_path)
    env = dict(os.environ, HAIRVTK_TEST_GATE=str(gate),
               DASK_DISTRIBUTED__WORKER__PRELOAD=json.dumps([str(preload)]))
    # SIGINT at its default in the child, as at a terminal: a suite started in the background
    # by a shell inherits it ignored, and Python then makes no KeyboardInterrupt of it
    process = subprocess.Popen([sys.executable, "-m", "hairvtk", "sweep", str(spec), "--outdir",
                                str(outdir), "--workers", "2"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True, env=env,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_rows(outdir, 3, timeout=90)
        process.send_signal(sent)
        # the workers at the gate stop waiting when asked to close (GATE_PRELOAD); under load
        # the cluster's close outlasted 60 s twice in full runs on 2 busy cores, when they did not
        out, err = process.communicate(timeout=180)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=10)
    assert process.returncode == status, err
    assert err.strip().splitlines()[-1] == said
    rows = read_rows(outdir)
    assert 3 <= len(rows) <= 24  # the gated rows never ran
    table = pd.read_parquet(outdir / "results.parquet")  # rewritten from the finished rows
    assert sorted(table["key"]) == sorted(rows) and (table["status"] == "ok").all()
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline:  # the cluster's worker processes went with it
        try:
            os.killpg(process.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        os.killpg(process.pid, signal.SIGKILL)
        raise AssertionError("worker processes outlived the interrupted sweep")


# ---------------------------------------------------------------- the command line's errors


@pytest.mark.parametrize("spec_text, options, message", [
    ('{"params": {}, "grid": {"parts": [0]}}', [], "grid: parts=0: parts must be an integer >= 1"),
    ('{"params": {}', [], "is not valid JSON"),
    ('{"params": {}}', ["--workers", "two"], "--workers must be an integer between 1 and 1024, "
                                             "got 'two'"),
    ('{"params": {}}', ["--workers", "2", "--scheduler", "tcp://127.0.0.1:9"],
     "--workers applies to the local cluster only"),
])
def test_cli_errors_are_one_line_exit_2_and_write_nothing(tmp_path, capsys, spec_text, options,
                                                         message):
    spec = tmp_path / "spec.json"
    spec.write_text(spec_text)
    assert main(["sweep", spec, "--outdir", tmp_path / "out", *options]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hairvtk: error: ") and message in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_cli_missing_extra_says_what_to_install(tmp_path):
    spec = tmp_path / "spec.json"
    spec.write_text('{"params": {}}')
    code = ("import sys; sys.modules['pyarrow'] = None\n"
            "from hairvtk.cli import main\n"
            f"sys.exit(main(['sweep', {str(spec)!r}, '--outdir', {str(tmp_path / 'out')!r}]))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == ("hairvtk: error: sweeps need pyarrow, which is not installed: "
                                   "pip install 'hairvtk[sweep]'")
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- an existing cluster


def _dask_command():
    found = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    if found is None:
        pytest.fail("the 'dask' command is not installed (pip install 'hairvtk[sweep]')")
    return found


class Cluster:
    """A ``dask scheduler`` and two ``dask worker`` processes (no nannies) on 127.0.0.1, whose
    rows of ``parts`` = 9 wait for ``self.gate`` (:data:`GATE_PRELOAD`)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.processes = []
        dask = _dask_command()
        preload, self.gate = _gate(folder)
        scheduler_file = folder / "scheduler.json"
        env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                   VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow", HAIRVTK_TEST_GATE=str(self.gate))
        self._start([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                     "--scheduler-file", str(scheduler_file)], env, "scheduler")
        self.address = self._address(scheduler_file, timeout=60)
        self.workers = [self._start([dask, "worker", self.address, "--host", "127.0.0.1",
                                     "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                     "--preload", str(preload), "--name", f"w{i}"], env,
                                    f"worker{i}") for i in range(2)]
        client = distributed.Client(self.address, timeout="30s")
        try:
            client.wait_for_workers(2, timeout=60)
            info = client.scheduler_info()["workers"]
            self.worker_addresses = {v["name"]: k for k, v in info.items()}
        finally:
            client.close()

    def _address(self, scheduler_file: Path, timeout: float) -> str:
        """The scheduler's address, once its file is there and whole (it is not written
        atomically)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.processes[0].poll() is not None:
                break
            try:
                return json.loads(scheduler_file.read_text())["address"]
            except (OSError, ValueError, KeyError):
                time.sleep(0.05)
        log = (self.folder / "scheduler.log").read_text(errors="replace")[-2000:]
        raise AssertionError(f"dask scheduler did not start in {timeout} s: {log}")

    def _start(self, command, env, name):
        log = open(self.folder / f"{name}.log", "wb")
        process = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        log.close()
        self.processes.append(process)
        return process

    def whole(self) -> bool:
        """Every process still runs (a test may have killed a worker)."""
        return all(process.poll() is None for process in self.processes)

    def close(self):
        for process in self.processes:  # the scheduler first: workers then have nothing to wait for
            if process.poll() is None:
                process.terminate()
            try:
                process.wait(timeout=3)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(timeout=10)


@pytest.fixture(scope="module")
def _clusters(tmp_path_factory):
    """One scheduler and two workers for the module, started again only after a test
    killed one of them."""
    started = []

    def whole_cluster():
        if started and not started[-1].whole():
            started.pop().close()
        if not started:
            started.append(Cluster(tmp_path_factory.mktemp("cluster")))
        for path in (started[-1].gate, *started[-1].folder.glob("waiting-*")):
            path.unlink(missing_ok=True)  # the gate closed at the start of every test
        return started[-1]

    yield whole_cluster
    for cluster in started:
        cluster.close()


@pytest.fixture
def cluster(_clusters):
    return _clusters()


@pytest.mark.timeout(180)
def test_killing_the_client_mid_sweep_keeps_the_finished_rows(cluster, tmp_path, capsys):
    spec_path = tmp_path / "spec.json"
    spec_path.write_text(json.dumps(GATED))
    outdir = tmp_path / "out"
    command = [sys.executable, "-m", "hairvtk", "sweep", str(spec_path), "--outdir", str(outdir),
               "--scheduler", cluster.address]
    client_process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        _wait_for_rows(outdir, 3, timeout=90)
        client_process.send_signal(signal.SIGKILL)
        client_process.wait(timeout=10)
    finally:
        if client_process.poll() is None:
            client_process.kill()
            client_process.wait(timeout=10)
    kept = read_rows(outdir)
    assert 3 <= len(kept) <= 24  # the gated rows never ran
    stamps = {p.name: p.stat().st_mtime_ns for p in (outdir / "rows").iterdir()}
    cluster.gate.touch()
    assert main(command[3:]) == 0  # the same command again, here: it resumes
    assert f"32 rows (32 ok, 0 failed), {len(kept)} already done" in capsys.readouterr().out
    table = pd.read_parquet(outdir / "results.parquet")
    assert len(table) == 32 and table["key"].is_unique
    for name, stamp in stamps.items():  # the rows kept were not redone
        assert (outdir / "rows" / name).stat().st_mtime_ns == stamp
    assert set(cluster.worker_addresses.values()) >= set(table["worker"])


@pytest.mark.timeout(180)
def test_killing_a_worker_mid_sweep_loses_no_row_and_repeats_none(cluster, tmp_path):
    spec = GATED
    outdir = tmp_path / "out"
    killed, survivor = cluster.worker_addresses["w0"], cluster.worker_addresses["w1"]
    client = distributed.Client(cluster.address, timeout="30s")
    result = {}

    def sweep():
        try:
            result["table"] = run(spec, outdir, client=client, plots=False)
        except BaseException as error:  # reported by the assertion below
            result["error"] = error

    thread = threading.Thread(target=sweep)
    try:
        thread.start()
        # every row before the gate is in (so no finished result is still to be fetched
        # from w0 when it dies), one of them made by w0, and w0 waits at the gate
        arrived = _wait_for_rows(outdir, 24, timeout=60, worker=killed)
        _wait_for(cluster.gate.with_name("waiting-w0"), timeout=60)
        victim = cluster.workers[0]
        victim.send_signal(signal.SIGKILL)
        victim.wait(timeout=10)
        cluster.gate.touch()  # the gated rows go on, on the survivor
        thread.join(timeout=150)
        assert not thread.is_alive(), "the sweep did not finish after a worker was killed"
    finally:
        client.close()
    assert "error" not in result, result.get("error")
    table = result["table"]
    assert arrived == 24  # the gated rows had not run when the worker was killed
    assert len(table) == 32 and table["key"].is_unique and (table["status"] == "ok").all()
    assert len(list((outdir / "rows").glob("*.json"))) == 32
    parquet = pd.read_parquet(outdir / "results.parquet")
    assert sorted(parquet["key"]) == sorted(table["key"])
    assert set(table["worker"]) <= {killed, survivor}
    assert (table["worker"] == killed).sum() >= 1  # it did work before it died
    assert (table[table["parts"] == 9]["worker"] == survivor).all()  # gated until w0 died
    # the rows computed on the cluster are the ones this process grows
    row = table.iloc[-1]
    expected = summarize(grow(HairParams(**GATED["params"], parts=int(row["parts"]),
                                         seed=int(row["seed"]))))
    assert row["tortuosity_mean"] == expected["tortuosity_mean"]


# ---------------------------------------------------------------- a reference groom (issue 34)


REFERENCE = dict(SMALL, parts=3, style="combed")


def test_rows_are_scored_against_the_reference(tmp_path):
    from hairvtk.stats import precision_recall

    spec = {"params": dict(SMALL, parts=3), "grid": {"style": ["messy", "combed"]}, "seeds": 2,
            "reference": {"params": REFERENCE, "thresholds": [[2, 20], [40, 45]]}}
    table = run(spec, tmp_path, client="serial")
    assert (table["status"] == "ok").all()
    names = [f"{m}_{t}" for t in ("2mm_20deg", "40mm_45deg")
             for m in ("precision", "recall", "f1", "strand_consistency")]
    assert [c for c in table.columns if c.endswith("deg")] == names
    reference = grow(HairParams(**REFERENCE))
    for _, row in table.iterrows():
        groom = grow(HairParams(**SMALL, parts=3, style=row["style"], seed=int(row["seed"])))
        expected = precision_recall(reference, groom, thresholds=((2, 20), (40, 45)))
        for k, threshold in enumerate(("2mm_20deg", "40mm_45deg")):
            for metric in ("precision", "recall", "f1", "strand_consistency"):
                assert row[f"{metric}_{threshold}"] == expected[metric][k]
    combed_seed_0 = table[(table["style"] == "combed") & (table["seed"] == 0)].iloc[0]
    assert combed_seed_0["f1_2mm_20deg"] == 1.0  # the reference itself
    assert table["f1_40mm_45deg"].nunique() > 1
    plots = {p.name for p in (tmp_path / "plots").glob("*.png")}
    assert {"f1_2mm_20deg_vs_style.png", "strand_consistency_40mm_45deg_vs_style.png"} <= plots
    # another reference: the rows are scored again; without one, the columns are gone
    again = run({**spec, "reference": {"params": dict(REFERENCE, style="messy")}}, tmp_path,
                client="serial", plots=False)
    assert again.attrs["skipped"] == 0
    assert again[again["style"] == "messy"]["f1_2mm_20deg"].iloc[0] == 1.0
    plain = run({k: v for k, v in spec.items() if k != "reference"}, tmp_path, client="serial",
                plots=False)
    assert plain.attrs["skipped"] == 4 and not any(c.endswith("deg") for c in plain.columns)


def test_a_file_reference_and_file_rows_take_a_scale(tmp_path):
    import hairvtk

    groom = grow(HairParams(**REFERENCE))
    hairvtk.io.write_hair(tmp_path / "ref.hair", groom.strands.points.reshape(groom.n_strands,
                                                                            -1, 3))
    shutil.copy(tmp_path / "ref.hair", tmp_path / "copy.hair")
    spec = {"params": REFERENCE, "files": [{"path": "ref.hair", "scale": 10}, "copy.hair"],
            "reference": {"file": "ref.hair", "scale": 10}}
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    table = run(tmp_path / "spec.json", tmp_path / "out", client="serial", plots=False)
    assert list(table["status"]) == ["ok", "ok", "error"]
    assert list(table["f1_2mm_20deg"][:2]) == [1.0, 1.0]
    assert "has no units: give scale=" in table["error"][2]


@pytest.mark.parametrize("reference, message", [
    (3, r"reference must be a preset, a parameters or hair file, or an object"),
    ({"params": "fig13", "file": "a.hair"}, r"reference must have one of 'params'"),
    ({"parms": "fig13"}, r"reference: unknown key 'parms'"),
    ({"params": "fig99"}, r"reference: params: unknown preset 'fig99'"),
    ({"params": "fig13", "scale": 10}, r"reference: scale applies to a hair file"),
    ("no/such.hair", r"reference: no such file 'no/such.hair'"),
    ({"file": "groom.json"}, r"reference: file must be a hair file hairvtk reads"),
    ({"params": "fig13", "thresholds": [[2, 200]]}, r"reference: thresholds: an angle must be"),
    ({"params": "fig13", "directed": 1}, r"reference: directed must be true or false, got 1"),
    ({"params": "fig13", "spacing": 0}, r"reference: spacing must be a number of millimetres > 0"),
])
def test_bad_references_are_one_line_errors(reference, message):
    with pytest.raises(SpecError, match=message) as info:
        validate_spec({"params": SMALL, "reference": reference})
    assert "\n" not in str(info.value)


def test_a_file_scale_needs_a_reference(tmp_path):
    (tmp_path / "a.hair").write_bytes(b"")
    with pytest.raises(SpecError, match=r"files: unknown option 'scale' for 'a.hair' .*; scale, "
                                        r"with a reference"):
        validate_spec({"files": [{"path": "a.hair", "scale": 10}]}, folder=tmp_path)
    with pytest.raises(SpecError, match=r"files: scale of 'a.hair' must be a number of "
                                        r"millimetres per unit > 0, got -1"):
        validate_spec({"files": [{"path": "a.hair", "scale": -1}], "reference": "fig13"},
                      folder=tmp_path)
