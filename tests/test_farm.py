"""Frames as Dask tasks (hairvtk.sweep.farm) and one groom in chunks (hairvtk.sweep.composite).

The cluster tests share the session's LocalCluster of two workers (``local_client``, classified
as cluster tests in conftest.py); the animation read-back tests are quick.
"""

from __future__ import annotations

import numpy as np
import pytest

from hairvtk import HairParams
from hairvtk.groom.dynamics import simulate

SIZE = (96, 72)


@pytest.fixture(scope="module")
def animation():
    return simulate(HairParams(clusters=4, strands_per_cluster=3, parts=4), seconds=0.15, fps=20)


def test_load_reads_a_simulated_npz_and_read_animation_every_frame(animation, tmp_path):
    import hairvtk
    from hairvtk.io.frames import is_animation_file, read_animation

    path = animation.save(tmp_path / "shot.npz")
    groom = hairvtk.load(path)
    assert groom.n_strands == animation.rest.n_strands
    assert np.allclose(groom.strands.points, animation.rest.strands.points, atol=1e-6)
    assert is_animation_file(path)
    frames = read_animation(path)
    assert frames.n_frames == animation.n_frames and frames.fps == animation.fps
    last = frames.frame(frames.n_frames - 1)
    assert np.allclose(last.control_points, animation.frame(-1).control_points, atol=1e-5)
    assert last.shape is not None  # the base, from the parameters kept in the archive


def test_a_still_npz_is_not_an_animation(tmp_path):
    from hairvtk.io.frames import is_animation_file

    path = tmp_path / "still.npz"
    np.savez(path, points=np.zeros((4, 3)), counts=np.array([2, 2]))
    assert not is_animation_file(path)


def test_frames_are_tasks_resumed_and_assembled(animation, local_client, tmp_path):
    from hairvtk.sweep import farm

    job = farm.make_job(animation.rest, window_size=SIZE)
    report = farm.render_animation(animation, tmp_path / "shot.gif", job, client=local_client)
    folder = tmp_path / "shot.frames"
    assert report.rendered == animation.n_frames and report.skipped == 0 and not report.failed
    assert sorted(p.name for p in folder.iterdir()) == [f"frame_{i:05d}.png"
                                                       for i in range(animation.n_frames)]
    assert (tmp_path / "shot.gif").stat().st_size > 0
    before = (folder / "frame_00001.png").read_bytes()
    (folder / "frame_00001.png").unlink()
    again = farm.render_animation(animation, tmp_path / "shot.gif", job, client=local_client)
    assert (again.skipped, again.rendered) == (animation.n_frames - 1, 1)
    assert (folder / "frame_00001.png").read_bytes() == before  # the same frame again
    # another scene is another job: nothing of the first is taken for it
    other = farm.make_job(animation.rest, window_size=(SIZE[0] + 8, SIZE[1]))
    assert farm.render_animation(animation, folder, other, client=local_client).skipped == 0


def test_a_frame_failing_twice_is_named_and_no_video_is_made(animation, local_client, tmp_path):
    from hairvtk.io.frames import read_animation
    from hairvtk.sweep import farm

    path = animation.save(tmp_path / "shot.npz")
    with np.load(path) as archive:
        arrays = dict(archive)
    arrays["points"][2] = np.nan  # frame 2 cannot be drawn
    np.savez(path, **arrays)
    frames = read_animation(path)
    job = farm.make_job(frames.frame(0), window_size=SIZE)
    with pytest.raises(farm.FramesFailedError) as caught:
        farm.render_animation(frames, tmp_path / "out.gif", job, client=local_client)
    assert list(caught.value.failed) == [2]
    assert "ValueError" in caught.value.failed[2] or "Error" in caught.value.failed[2]
    assert not (tmp_path / "out.gif").exists()
    assert len(list((tmp_path / "out.frames").iterdir())) == animation.n_frames - 1


def test_cli_renders_a_saved_animation_on_a_scheduler(animation, local_client, tmp_path, capsys):
    from hairvtk.cli import main

    path = animation.save(tmp_path / "shot.npz")
    command = ["render", str(path), "--scheduler", local_client.scheduler.address,
               "--window-size", str(SIZE[0]), str(SIZE[1]), "--lod", "lines",
               "-o", str(tmp_path / "frames") + "/"]
    assert main(command) == 0
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == animation.n_frames
    assert main(command) == 0
    assert f"skipped {animation.n_frames} of {animation.n_frames} frames" in capsys.readouterr().out


@pytest.mark.parametrize("anti_aliasing", [False, True], ids=["plain", "anti-aliased"])
@pytest.mark.parametrize("lod", ["auto", "lines"])
@pytest.mark.parametrize("stack", [[], [{"type": "interpolate", "count": 300},
                                       {"type": "clump", "tightness": 0.8}]],
                         ids=["grown", "children grown by each worker"])
def test_composite_of_chunks_equals_one_chunk(local_client, stack, lod, anti_aliasing):
    from hairvtk.sweep.composite import GroomRecipe, render_groom
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import still_picture

    # thick tapered strands: the lines level's ribbons wider than a pixel, each chunk's
    # own median width another (every chunk must draw at the whole groom's)
    recipe = GroomRecipe(params=HairParams(clusters=12, strands_per_cluster=10, parts=5,
                                           thickness=3.0, taper=0.5,
                                           modifiers=stack).to_dict())
    options = dict(client=local_client, window_size=(160, 120), lod=lod,
                   anti_aliasing=anti_aliasing)
    one = render_groom(recipe, n_chunks=1, **options)
    three = render_groom(recipe, n_chunks=3, **options)
    differ = np.abs(three.image.astype(int) - one.image.astype(int)).max(axis=2) > 2
    assert differ.mean() <= 0.001
    # and the picture one process draws (hairvtk render without --workers)
    single = still_picture(Scene(HairParams.from_dict(recipe.params), lod=lod,
                                 window_size=(160, 120)), anti_aliasing=anti_aliasing)
    differ = np.abs(three.image.astype(int) - single.astype(int)).max(axis=2) > 2
    assert differ.mean() <= 0.001
    assert three.n_chunks == 3 and three.n_strands == (300 if stack else 120)
    assert max(three.task_bytes) < 4096  # a recipe and a number, not strands


@pytest.mark.parametrize("lod", ["auto", "lines", "full"])
def test_a_chunk_drawn_in_batches_is_the_chunk_drawn_whole(monkeypatch, lod):
    """A worker draws its chunk in batches of DRAW_POINTS drawn points, composited by depth:
    the same picture as the chunk drawn in one batch, and no batch larger than the bound."""
    from hairvtk.sweep import chunk_tasks, composite
    from hairvtk.sweep.farm import FrameJob
    from hairvtk.view.camera import default_camera
    from hairvtk.view.look import as_look
    from hairvtk.view.occlusion import density_layout, finish_density, length_grid

    recipe = composite.GroomRecipe(params=HairParams(clusters=12, strands_per_cluster=10,
                                                     parts=5, thickness=3.0).to_dict())
    chunk = chunk_tasks.make_chunk(recipe, 0, 1)
    groom = chunk["groom"]
    view = default_camera(groom, (160, 120))
    job = FrameJob("vtk", (160, 120), as_look(None), view, lod, False)
    points = np.asarray(groom.spines, dtype=float).reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    clip = composite._clip(low, high, view)
    # the whole groom's occlusion density, as render_groom shares it with every chunk
    layout = density_layout(low, high, float(np.median(groom.spine_radius)))
    density = finish_density(length_grid(groom, layout), layout)
    whole_rgb, whole_depth = chunk_tasks.draw_chunk(chunk, density, job, clip)
    batches = []
    draw = chunk_tasks._draw
    monkeypatch.setattr(chunk_tasks, "_draw",
                        lambda g, *a: batches.append(g.n_strands) or draw(g, *a))
    per_strand = chunk_tasks._drawn_points(groom, lod) // groom.n_strands
    monkeypatch.setattr(chunk_tasks, "DRAW_POINTS", 17 * per_strand)  # batches of 17 strands
    rgb, depth = chunk_tasks.draw_chunk(chunk, density, job, clip)
    assert batches == [17] * 7 + [1]
    assert (np.isfinite(depth) == np.isfinite(whole_depth)).all()
    differ = np.abs(rgb.astype(int) - whole_rgb.astype(int)).max(axis=2) > 2
    assert differ.mean() <= 0.001


def test_a_chunks_summary_and_grid_in_batches_are_the_chunks(monkeypatch):
    """The bounds, radii and density grid a chunk sends are made a batch at a time: the same
    bounds and radii, the same grid but for the order of its sums."""
    from hairvtk.sweep import chunk_tasks, composite
    from hairvtk.view.look import as_look
    from hairvtk.view.occlusion import density_layout

    recipe = composite.GroomRecipe(params=HairParams(clusters=12, strands_per_cluster=10,
                                                     parts=5, taper=0.5).to_dict())
    chunk = chunk_tasks.make_chunk(recipe, 0, 1)
    whole = chunk_tasks.chunk_summary(chunk, as_look(None))
    layout = density_layout(whole["low"], whole["high"], 0.5)
    grid = chunk_tasks.chunk_grid(chunk, layout)
    per_strand = chunk_tasks._drawn_points(chunk["groom"], "auto") // 120
    monkeypatch.setattr(chunk_tasks, "DRAW_POINTS", 13 * per_strand)  # 10 batches
    assert len(list(chunk_tasks._batches(chunk["groom"], "auto"))) == 10
    batched = chunk_tasks.chunk_summary(chunk, as_look(None))
    for key in ("low", "high", "radii", "counts"):
        np.testing.assert_array_equal(batched[key], whole[key])
    np.testing.assert_allclose(chunk_tasks.chunk_grid(chunk, layout), grid, rtol=1e-12)
    assert "spines" not in vars(chunk["groom"])  # what a task derives goes with the task


def test_a_chunk_lost_with_its_workers_is_one_line():
    from distributed.client import FutureCancelledError

    from hairvtk.sweep.composite import ChunksLostError, _gather

    class Cluster:
        def __init__(self, error):
            self.error = error

        def gather(self, futures):
            raise self.error

    lost = FutureCancelledError("draw_chunk-1", reason="already forgotten")
    with pytest.raises(ChunksLostError, match="lost a chunk's task .*FutureCancelledError"
                                              ".*already forgotten") as caught:
        _gather(Cluster(lost), [])
    assert "\n" not in str(caught.value)
    with pytest.raises(ValueError, match="own error"):  # a task's own error is its own
        _gather(Cluster(ValueError("the task's own error")), [])


@pytest.mark.parametrize("suffix", [".npz", ".usdc"])
def test_a_files_composite_of_chunks_read_in_part_equals_one_chunk(local_client, tmp_path,
                                                                      suffix):
    """render FILE --workers: each worker reads its strands of the file alone (a chunked .usdc:
    the prims that hold them), and the composite is the one-chunk picture."""
    from hairvtk import grow
    from hairvtk.io import export
    from hairvtk.sweep.composite import GroomRecipe, render_groom

    if suffix == ".usdc":
        pytest.importorskip("pxr")
        from hairvtk.io.stream import write_chunked

        params = HairParams(clusters=12, strands_per_cluster=10, parts=5,
                            modifiers=[{"type": "interpolate", "count": 300}])
        path = write_chunked(params, tmp_path / "film.usdc", chunk=70)[0]
    else:
        from hairvtk.io.convert import save_curves
        from hairvtk.io.load import read_curves

        hair = export(grow(HairParams(clusters=12, strands_per_cluster=10, parts=5),
                           output="curves"), tmp_path / "groom.hair")
        path = save_curves(read_curves(hair), tmp_path / "groom.npz")
    recipe = GroomRecipe(path=str(path), load={"samples_along": 20})
    options = dict(client=local_client, window_size=(160, 120), lod="auto")
    one = render_groom(recipe, n_chunks=1, **options)
    three = render_groom(recipe, n_chunks=3, **options)
    differ = np.abs(three.image.astype(int) - one.image.astype(int)).max(axis=2) > 2
    assert differ.mean() <= 0.001
    assert three.n_strands == one.n_strands == (300 if suffix == ".usdc" else 120)
    assert max(three.task_bytes) < 4096  # a recipe and a number, not strands
    assert sum(three.chunk_strand_bytes) == one.chunk_strand_bytes[0]
    assert max(three.chunk_strand_bytes) < 0.4 * one.chunk_strand_bytes[0]


def test_mitsuba_samples_split_between_tasks(local_client):
    pytest.importorskip("mitsuba")
    from hairvtk import grow
    from hairvtk.sweep.composite import GroomRecipe
    from hairvtk.sweep.samples import render_groom_samples
    from hairvtk.view import pbr
    from hairvtk.view.scene import Scene

    params = HairParams(clusters=3, strands_per_cluster=4, parts=4)
    recipe = GroomRecipe(params=params.to_dict())
    options = dict(client=local_client, spp=4, window_size=(48, 36), variant="scalar_rgb")
    one_task = render_groom_samples(recipe, n_tasks=1, **options)
    scene = Scene(grow(params, tessellate=False), lod="full", window_size=(48, 36))
    alone = pbr.render_scene(scene, spp=4, variant="scalar_rgb", progress=False)
    assert np.array_equal(one_task, alone)  # one task: the very render of one process
    split = render_groom_samples(recipe, n_tasks=2, **options)
    assert split.shape == alone.shape and not np.array_equal(split, alone)  # other seeds
    assert np.abs(split.astype(float) - alone.astype(float)).mean() < 12  # the same picture


def test_a_mitsuba_frame_runs_on_the_threads_it_was_given(animation):
    """Dr.Jit's pool (Mitsuba's render threads) is held to the worker's threads during a frame."""
    pytest.importorskip("mitsuba")
    import threading

    import drjit

    from hairvtk.sweep import farm, frame_tasks

    job = farm.make_job(animation.rest, engine="mitsuba", spp=1, window_size=(24, 18),
                        variant="scalar_rgb")
    seen, done = set(), threading.Event()

    def watch():
        while not done.is_set():
            seen.add(drjit.thread_count())
            done.wait(0.002)

    drjit.set_thread_count(3)  # more than one worker thread, whatever the cores
    watcher = threading.Thread(target=watch, daemon=True)
    try:
        watcher.start()
        while 3 not in seen:
            done.wait(0.001)
        seen.clear()
        frame_tasks.draw_frame(animation.rest, job)  # outside a worker: one thread
    finally:
        done.set()
        watcher.join()
        after = drjit.thread_count()
        drjit.set_thread_count(2)
    assert 1 in seen and after == 3


@pytest.mark.timeout(600)
def test_a_killed_worker_loses_no_frame(animation, local_client, tmp_path):
    import os
    import signal
    import threading
    import time

    from hairvtk.sweep import farm
    from hairvtk.sweep import local_client as make_client

    job = farm.make_job(animation.rest, window_size=SIZE, lod="full")
    clean = farm.render_animation(animation, tmp_path / "clean", job, client=local_client)
    assert clean.rendered == animation.n_frames
    folder = tmp_path / "killed"
    folder.mkdir()
    client = make_client(2)
    killed = []

    def kill_one():
        while not list(folder.glob("frame_*.png")):
            time.sleep(0.05)
        address, pid = sorted(client.run(os.getpid).items())[0]
        os.kill(pid, signal.SIGKILL)
        killed.append(address)

    watcher = threading.Thread(target=kill_one, daemon=True)
    try:
        watcher.start()
        report = farm.render_animation(animation, folder, job, client=client)
    finally:
        client.close()
        client.cluster.close()
    watcher.join(timeout=10)
    assert killed and not report.failed
    for i in range(animation.n_frames):
        name = farm.FRAME_NAME.format(i)
        assert (folder / name).read_bytes() == (tmp_path / "clean" / name).read_bytes()
