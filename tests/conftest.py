"""Shared fixtures, and which tests make the quick loop and which wait for ``--all``.

``python -m pytest`` runs the quick set (the numpy layers, small renders, the
command line in-process, the readers, serial sweeps, the doctests): about a
minute here. ``python -m pytest --all`` runs everything, which CI (``.ci/run``)
does.

A test belongs to the full run when it carries one of the markers in
``FULL_RUN`` (registered in setup.cfg); without ``--all`` it is skipped with the
reason "full run only: use --all". The markers are given here, in one place: by
the fixtures a test uses (``FIXTURES``: the window's display, the browser, a Dask
cluster, the notebooks' kernels) and by module or test name (``CLASSIFIED``:
what starts processes of its own, large renders, long loops). A few test files
also mark tests themselves (``pytestmark``, ``@pytest.mark.subprocess``), which
counts the same. A name in ``CLASSIFIED`` that matches no collected test is an
error, so a renamed test cannot slip into the quick set.

In a full run the notebooks execute in the background from the session's first
test on, two kernels at a time, beside the other tests (which mostly keep one
core of the two busy); each notebook's test waits for its own.

Readers that run in a child process (VTK's legacy reader, usd-core: see
``hairvtk.io.sandbox.read_isolated``) run in this process instead, on the valid
files the tests write, with the same arrays and errors back; tests marked
``subprocess`` get the real child (the damaged-file tests, and one test that
the two agree).

``VTK_DEFAULT_OPENGL_WINDOW`` is not set here: hairvtk.view sets it while it
creates an off-screen plotter, and the interactive-window tests need it unset.

Under CI (``CI=true``, which ``.ci/run`` sets) a skip is a failure: there every
dependency is installed (``scripts/bootstrap.sh test``), so a missing display,
browser, LLVM, usd-core, Mitsuba, selenium or trame is a broken install. The
skips left standing are those in ``CI_SKIPS``, tests that cannot run there
(CONTRIBUTING.md, "The loop").
"""

import importlib
import os
from pathlib import Path

import numpy as np
import pytest

from hairvtk import HairParams, grow

SMALL = dict(clusters=4, strands_per_cluster=5, parts=4)

#: The Python with Blender's bpy that scripts/bootstrap.sh test makes (the bpy wheel pins
#: numpy < 2, hairvtk's venv has numpy 2): the .blend export, tests/test_blender.py and
#: tests/test_usd_blender.py use it unless HAIRVTK_BPY_PYTHON names another.
BLENDER_PYTHON = Path(__file__).resolve().parents[1] / ".venv-blender" / "bin" / "python"
if not os.environ.get("HAIRVTK_BPY_PYTHON") and BLENDER_PYTHON.exists():
    os.environ["HAIRVTK_BPY_PYTHON"] = str(BLENDER_PYTHON)

#: Scripts that Blender's own Python runs (they import bpy): not collected (no doctests here).
collect_ignore = ["blender_probe.py", "blender_usd.py"]

#: The markers that keep a test out of the quick set (each registered in setup.cfg).
FULL_RUN = ("slow", "window", "browser", "cluster", "notebook", "subprocess")

#: Fixtures that make a test part of the full run, with the markers they give it.
FIXTURES = {
    "display": ["window"],                 # the real window under Xvfb (conftest.py)
    "unprivileged": ["subprocess"],        # Python as a user who is not root (conftest.py)
    "browser": ["browser"],                # Debian's headless chromium (test_web.py)
    "server": ["subprocess"],              # `hairvtk serve` in a process (test_web.py)
    "own_server": ["subprocess"],          # one for a single test (test_web.py)
    "local_client": ["cluster"],           # the session's LocalCluster (conftest.py)
    "cluster": ["cluster", "subprocess"],  # dask scheduler and workers (test_sweep.py)
    "executions": ["notebook"],            # the notebooks in their own kernels (test_notebooks.py)
    "blender_python": ["subprocess"],      # the bpy wheel's own Python (test_usd_blender.py)
}

#: Test modules, tests (``module::name``, any parameters) or single parameter sets
#: (``module::name[id]``) of the full run, with their markers.
CLASSIFIED = {
    # Dask clusters of their own: the command line's LocalCluster, in-process and interrupted
    "test_sweep.py::test_cli_sweep_on_a_local_cluster": ["cluster"],
    "test_farm.py::test_a_killed_worker_loses_no_frame": ["cluster"],
    "test_sweep.py::test_ctrl_c_keeps_the_finished_rows_and_stops_the_local_cluster":
        ["cluster", "subprocess"],
    # new processes: the console script, a fresh interpreter, kill -9 and Ctrl-C, child readers
    "test_cli.py::test_help_does_not_import_vtk": ["subprocess"],
    "test_scene.py::test_serial_pictures_start_mesa_without_its_threads": ["subprocess"],
    "test_view_rules.py::test_the_scene_model_works_without_a_renderer": ["subprocess"],
    "test_cli.py::test_real_render_command": ["subprocess"],
    "test_errors_cli.py::test_real_command_exit_status_and_one_line": ["subprocess"],
    "test_errors_cli.py::test_a_corrupt_base_mesh_in_the_real_command": ["subprocess"],
    "test_memory_guard.py::test_a_real_allocation_failure_is_one_line": ["subprocess"],
    "test_curves.py::test_the_numpy_layers_load_no_vtk": ["subprocess"],
    "test_values.py::test_reading_values_loads_no_vtk": ["subprocess"],
    "test_figures.py::test_figures_command_and_script": ["subprocess"],
    "test_groom.py::test_identical_in_two_processes": ["subprocess"],
    "test_io.py::test_same_params_same_bytes_across_processes": ["subprocess"],
    "test_io.py::test_kill_9_before_an_unnamed_file_is_published_leaves_old_file_or_nothing":
        ["subprocess"],
    "test_io.py::test_kill_9_during_named_temporary_write_then_swept": ["subprocess"],
    "test_io.py::test_ctrl_c_during_the_write_exits_130_and_leaves_nothing": ["subprocess"],
    "test_io.py::test_export_command_reports_what_it_wrote": ["subprocess"],
    "test_load.py::test_legacy_vtk_random_corruption_in_a_child_process": ["subprocess"],
    "test_convert.py::test_the_child_reader_gives_what_the_reader_in_process_gives":
        ["subprocess"],
    "test_usd.py::test_damaged_crate_files_never_crash_the_caller": ["subprocess"],
    "test_sweep.py::test_cli_missing_extra_says_what_to_install": ["subprocess"],
    "test_web.py::test_the_server_stops_cleanly_on_sigterm": ["subprocess"],
    "test_web.py::test_without_a_token_a_loopback_server_still_checks_origin_and_host": [
        "subprocess"],
    # SIGTERM in every command that writes; a large simulation signalled, and killed, mid-write
    "test_io.py::test_sigterm_during_any_write_exits_143_and_leaves_nothing": ["subprocess"],
    "test_io.py::test_sigterm_while_simulate_writes_a_large_usdc_leaves_no_file": ["subprocess"],
    "test_io.py::test_kill_9_while_simulate_writes_then_the_next_write_sweeps": ["subprocess"],
    # progress bars, each command under a pseudo-terminal (the sweep on its LocalCluster)
    "test_progress.py": ["subprocess"],
    "test_progress.py::test_sweep_shows_its_bar": ["cluster"],
    "test_progress.py::test_frames_on_dask_show_their_bar": ["cluster"],
    "test_conftest.py": ["subprocess"],  # pytest run on a small suite, under CI and not
    # large renders and long loops
    "test_image_regression.py": ["slow"],  # the paper's figures, 5,000 strands each
    # a groom grown in chunks of one strand: 250 runs of the stack
    "test_chunks.py::test_chunks_are_the_whole_groom_bit_for_bit[1]": ["slow"],
    # pictures in tiles: a poster, VTK's black frame refused, the stitching checked many ways
    "test_tiles.py::test_a_poster_above_the_context_limit_is_drawn_in_tiles": ["slow"],
    "test_tiles.py::test_a_black_frame_is_an_error_and_nothing_is_written": ["slow"],
    "test_tiles.py::test_stitched_tiles_under_ssaa_differ_as_a_quarter_pixel_shift_does":
        ["slow"],
    "test_tiles.py::test_stitched_tiles_are_the_single_frame_without_anti_aliasing[auto]":
        ["slow"],
    "test_tiles.py::test_stitched_tiles_are_the_single_frame_without_anti_aliasing[lines]":
        ["slow"],
    "test_tiles.py::test_stitched_tiles_are_the_single_frame_without_anti_aliasing[close-up]":
        ["slow"],
    "test_tiles.py::test_stitched_tiles_are_the_single_frame_without_anti_aliasing[parallel-xy]":
        ["slow"],
    "test_tiles.py::test_a_blank_path_traced_picture_is_an_error_too": ["slow"],
    # path-traced pictures (Mitsuba 3): small, but a few seconds together
    "test_pbr.py::test_mitsuba_silhouette_matches_vtk": ["slow"],
    "test_pbr.py::test_mitsuba_render_writes_the_png_with_its_settings": ["slow"],
    "test_pbr.py::test_ctrl_c_or_a_failure_leaves_no_file": ["slow"],
    "test_pbr.py::test_llvm_variant_where_it_works": ["slow"],
    "test_pbr.py::test_render_and_figures_commands_with_mitsuba": ["slow"],
    # hair that moves: a mesh base's signed-distance grid, six simulations, a GIF's frames drawn
    "test_dynamics.py::test_no_point_ends_inside_a_mesh_base": ["slow"],
    "test_dynamics.py::test_a_stiffer_groom_droops_less_monotonically": ["slow"],
    "test_dynamics.py::test_under_gravity_alone_it_comes_to_rest": ["slow"],
    "test_dynamics.py::test_the_grid_collider_is_the_distance_to_a_sphere": ["slow"],
    "test_simulate_cli.py::test_gif_frames_move": ["slow"],
    "test_simulate_cli.py::test_the_time_sampled_usd_passes_usd_core_validators": ["slow"],
    "test_usd_files.py::test_an_animation_samples_only_what_changes_and_reads_back_to_its_frames"
    "[.usda]": ["slow"],
    "test_player.py::test_an_animation_plays_and_its_time_slider_scrubs": ["slow"],
    "test_player.py::test_play_in_a_notebook_gives_an_animated_gif": ["slow"],
    "test_player.py::test_the_page_plays_and_refuses_bad_values_in_one_line": ["slow"],
    # reconstruction datasets: a thousand strands seen from three cameras, twice over
    "test_dataset.py::test_the_folder_holds_what_the_issue_names": ["slow"],
    "test_dataset.py::test_groom_points_land_inside_the_masks": ["slow"],
    "test_dataset.py::test_orientation_maps_follow_the_projected_tangents": ["slow"],
    "test_dataset.py::test_depth_is_the_camera_depth": ["slow"],
    "test_dataset.py::test_png_depth_with_its_scale_and_the_same_cameras": ["slow"],
}

#: The skips CI lets stand (their reasons' beginnings): each test cannot run there. Every
#: other skip fails under CI (CONTRIBUTING.md, "The loop", has this list too).
CI_SKIPS = (
    "full run only: use --all",  # the quick set run with CI=true: the rest is the full run's
    "madvise and /proc are Linux's",  # tests/test_pages.py on another system
    "no user to run as but root",  # root where setpriv or the user nobody is missing
)

#: Blocks of tests/test_readme.py (the README's, and the manual's that state results) holding
#: one of these run in the full run only: a
#: sweep (its plots), the paper's 5,000-strand groom drawn at 1024x768, a path-traced picture.
SLOW_README_BLOCKS = ("hairvtk.sweep", "clusters=100", 'engine="mitsuba"')


def pytest_addoption(parser):
    parser.addoption("--all", action="store_true", dest="run_all", default=False,
                     help="run the full suite (notebooks, Dask clusters, the browser, the window "
                          "under Xvfb, subprocesses and kills, large renders); without it, the "
                          "quick set only")


def _keys(item):
    """``module::name`` and ``module::name[id]`` of a test, and its module's file name."""
    module = os.path.basename(str(item.path))
    name = getattr(item, "originalname", None) or item.name.split("[")[0]
    keys = [module, f"{module}::{name}"]
    if item.name != name:
        keys.append(f"{module}::{item.name}")
    return keys


def pytest_collection_modifyitems(config, items):
    used, modules = set(), set()
    for item in items:
        keys = _keys(item)
        modules.add(keys[0])
        for key in keys:
            for marker in CLASSIFIED.get(key, ()):
                item.add_marker(marker)
                used.add(key)
        for fixture in FIXTURES.keys() & set(getattr(item, "fixturenames", ())):
            for marker in FIXTURES[fixture]:
                item.add_marker(marker)
        if keys[1] == "test_readme.py::test_readme_python_block_runs":
            block = item.module.BLOCKS[item.callspec.params["index"]]
            if any(word in block for word in SLOW_README_BLOCKS):
                item.add_marker("slow")
    # whole modules collected, no selection: every entry of theirs must name a test
    selected = (config.getoption("keyword") or config.getoption("markexpr")
                or config.getoption("deselect") or any("::" in arg for arg in config.args))
    stale = sorted(key for key in CLASSIFIED if key.split("::")[0] in modules and key not in used)
    if stale and not selected:
        raise pytest.UsageError("tests/conftest.py CLASSIFIED names tests that were not "
                                f"collected (renamed or removed?): {', '.join(stale)}")
    if config.getoption("run_all"):
        return
    for item in items:
        kinds = [name for name in FULL_RUN if item.get_closest_marker(name)]
        if kinds:
            item.add_marker(pytest.mark.skip(
                reason=f"full run only: use --all ({', '.join(kinds)})"))


def under_ci() -> bool:
    """Whether this run is CI's (``CI=true``, as ``.ci/run`` and CI services set it)."""
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def _skip_fails_under_ci(report):
    """Turn a skip ``report`` (a test's or a module's) into a failure under CI, unless its reason
    is one of :data:`CI_SKIPS`."""
    if not report.skipped or hasattr(report, "wasxfail") or not under_ci():
        return
    reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
    reason = reason.removeprefix("Skipped: ")
    if reason.startswith(CI_SKIPS):
        return
    report.outcome = "failed"
    report.longrepr = (f"skipped under CI: {reason} (CI installs every dependency: this is a "
                       f"broken install there, not a skip; tests/conftest.py CI_SKIPS)")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _skip_fails_under_ci(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _skip_fails_under_ci(outcome.get_result())  # a module's importorskip


@pytest.fixture(autouse=True)
def _readers_in_process(request, monkeypatch):
    """The child-process readers run here instead (the files are the tests' own, valid),
    except in tests marked ``subprocess``."""
    if request.node.get_closest_marker("subprocess"):
        return
    monkeypatch.setattr(importlib.import_module("hairvtk.io.sandbox"), "read_isolated",
                        read_in_process)


def read_in_process(module, function, path, limit, *args, library):
    """:func:`hairvtk.io.sandbox.read_isolated` without the child: the same call as the child
    makes, the same round trip of the arrays through ``.npz``, the same errors."""
    import tempfile
    from pathlib import Path

    from hairvtk.groom.errors import MemoryLimitError
    from hairvtk.io import HairFormatError
    from hairvtk.io.arrays import load_arrays, save_arrays

    read = getattr(importlib.import_module(module), function)
    try:
        hair = read(str(path), float(limit), *map(int, args))
    except MemoryLimitError:
        raise
    except Exception as error:  # the child reports any error as one HairFormatError line
        raise HairFormatError(str(error)) from None
    with tempfile.TemporaryDirectory(prefix="hairvtk-read-") as folder:
        out = Path(folder) / "curves.npz"
        save_arrays(hair, out)
        return load_arrays(out)


# ---------------------------------------------------------------- shared fixtures


@pytest.fixture(scope="session")
def small_params():
    return HairParams(**SMALL)


@pytest.fixture(scope="session", params=["plane", "sphere", "torus"])
def small_groom(request):
    return grow(HairParams(base=request.param, **SMALL))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def display():
    """The X display (Xvfb, started by pytest-xvfb): skipped with the reason where there is
    none (a failure under CI, where a missing Xvfb is a broken install)."""
    name = os.environ.get("DISPLAY")
    if not name:
        pytest.skip("DISPLAY is not set: the window tests need Xvfb (Debian package 'xvfb', "
                    "installed by 'scripts/bootstrap.sh test'), which pytest-xvfb starts")
    return name


@pytest.fixture
def unprivileged():
    """A user who cannot write where the mode bits say no, to run Python code as: this
    process's own user, or ``nobody`` (through util-linux's ``setpriv``) when this one is
    root, who can write anywhere. ``.folder`` is a new folder that user may write in (its home
    here); ``.run(code)`` runs ``code`` there in a fresh interpreter and returns the
    ``subprocess.CompletedProcess`` (text). Tests that use it start a process: full run."""
    user = Unprivileged()
    yield user
    import shutil

    shutil.rmtree(user.folder, ignore_errors=True)


class Unprivileged:
    def __init__(self):
        import shutil
        import tempfile
        from pathlib import Path

        self.prefix = []
        if os.geteuid() == 0:
            import pwd

            try:
                nobody = pwd.getpwnam("nobody")
            except KeyError:
                pytest.skip("no user to run as but root (no user 'nobody'), and root can write "
                            "into read-only folders")
            if shutil.which("setpriv") is None:
                pytest.skip("no user to run as but root (no setpriv, from util-linux), and root "
                            "can write into read-only folders")
            self.prefix = ["setpriv", f"--reuid={nobody.pw_uid}", f"--regid={nobody.pw_gid}",
                           "--clear-groups"]
        self.folder = Path(tempfile.mkdtemp(prefix="hairvtk-unprivileged-"))  # under /tmp
        self.folder.chmod(0o777)

    def run(self, code):
        import subprocess
        import sys
        from pathlib import Path

        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(self.folder),
               "PYTHONPATH": str(Path(__file__).resolve().parents[1]),
               "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow"}
        return subprocess.run([*self.prefix, sys.executable, "-c", code], cwd=self.folder,
                              env=env, capture_output=True, text=True, timeout=120)


class _Notebooks:
    """The notebooks of tests/test_notebooks.py executed in fresh kernels, two at a time,
    in the background (their kernels are processes of their own)."""

    def __init__(self, tmp_path_factory):
        self.factory = tmp_path_factory
        self.futures = {}
        self.pool = None
        # the environment the session started with: no test's monkeypatching reaches a kernel
        self.env = {k: v for k, v in os.environ.items() if k != "PYTEST_CURRENT_TEST"}

    def start(self, names):
        import shutil
        from concurrent.futures import ThreadPoolExecutor

        from test_notebooks import NOTEBOOKS, run

        if self.pool is None:
            self.pool = ThreadPoolExecutor(max_workers=2, thread_name_prefix="notebook")
        for name in names:
            if name in self.futures:
                continue
            folder = self.factory.mktemp(name.removesuffix(".ipynb"))
            work = folder / "notebooks"
            work.mkdir()
            shutil.copy(NOTEBOOKS / name, work / name)
            if (NOTEBOOKS.parent / "data").is_dir():  # notebooks read ../data/density/*.png
                os.symlink(NOTEBOOKS.parent / "data", folder / "data")
            # the kernel's own output to a file: a kernel started while a test reads file
            # descriptor 2 (capfd) would write its start-up warning into that test's capture
            self.futures[name] = self.pool.submit(run, work / name, work, self.env,
                                                  folder / "kernel.log")

    def __call__(self, name):
        self.start([name])
        return self.futures[name].result()

    def close(self):
        for future in self.futures.values():
            future.cancel()
        if self.pool is not None:
            self.pool.shutdown(wait=True)


@pytest.fixture(scope="session")
def executions(tmp_path_factory):
    """``executions(name)``: the notebook ``name`` executed (tests/test_notebooks.py)."""
    notebooks = _Notebooks(tmp_path_factory)
    yield notebooks
    notebooks.close()


@pytest.fixture(scope="session", autouse=True)
def _notebooks_beside_the_other_tests(request):
    """In a full run the notebooks start with the session's first test and run beside the
    others (most tests keep one core of two busy); each notebook's test waits for its own."""
    names = [item.callspec.params["name"] for item in request.session.items
             if "executions" in getattr(item, "fixturenames", ())
             and not item.get_closest_marker("skip")]
    if names:
        request.getfixturevalue("executions").start(names)


@pytest.fixture(scope="session")
def local_client():
    """A ``distributed.Client`` on one LocalCluster of two single-threaded worker processes
    (``hairvtk.sweep.local_client``), shared by the session's tests."""
    pytest.importorskip("distributed")
    from hairvtk.sweep import local_client as make

    client = make(2)
    yield client
    cluster = client.cluster
    client.close()
    cluster.close()


@pytest.fixture(scope="session")
def blender_python():
    """The bpy wheel's Python (:data:`BLENDER_PYTHON`, or ``HAIRVTK_BPY_PYTHON``'s); a test
    that needs it fails (not skips) when it is missing."""
    python = os.environ.get("HAIRVTK_BPY_PYTHON") or str(BLENDER_PYTHON)
    if not os.access(python, os.X_OK):
        pytest.fail(f"Blender's Python (the bpy wheel) is missing: {python}; "
                    f"scripts/bootstrap.sh test makes it, or set HAIRVTK_BPY_PYTHON")
    return python
