"""One scene (hairvtk.view.scene.Scene): grown, loaded and modified grooms drawn the same way.

Off-screen and small (a few dozen strands, small pictures): the quick set.
The window and the page on a loaded file are in test_window.py and test_web.py.
"""

import numpy as np
import pytest

from hairvtk import HairParams, grow, load
from hairvtk.io import export

PARAMS = HairParams(clusters=4, strands_per_cluster=5, parts=4, base_size=60.0,
                    length_range=10.0, rest_angle_range=10.0)
SIZE = (160, 120)


@pytest.fixture(scope="module")
def hair_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "small.hair"
    export(grow(PARAMS.replace(base="sphere", base_size=40.0)), path)
    return path


def _scene(source, **kwargs):
    from hairvtk.view.scene import Scene

    return Scene(source, window_size=SIZE, **kwargs)


def _lengths(groom):
    points = np.asarray(groom.strands.points)
    offsets = np.asarray(groom.strands.offsets)
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    cumulative = np.concatenate([[0.0], np.cumsum(edges)])
    return cumulative[offsets[1:] - 1] - cumulative[offsets[:-1]]


def test_a_grown_groom_offers_the_papers_controls_and_the_modifiers():
    scene = _scene(PARAMS)
    names = [c.name for c in scene.controls()]
    assert names[:5] == ["rest_angle_range", "parts", "length_range", "strands_per_cluster",
                         "clusters"]
    assert {"combed", "base", "wireframe"} <= set(names)
    main = [c.label for c in scene.controls() if c.group == "modifier" and c.main]
    assert main == ["1. clump tightness", "2. curl radius", "3. cut fraction"]
    assert scene.regrowable and scene.groom.params == PARAMS


def test_a_loaded_groom_offers_the_modifiers_only(hair_file):
    scene = _scene(hair_file)  # a path: read with hairvtk.load
    assert not scene.regrowable and scene.params is None and scene.groom.n_strands == 20
    groups = {c.group for c in scene.controls()}
    assert groups == {"modifier", "view"}
    main = [c.label for c in scene.controls() if c.group == "modifier" and c.main]
    assert main == ["1. clump tightness", "2. curl radius", "3. cut fraction"]
    values = scene.values()
    assert values["modifier_0_tightness"] == 0.0 and values["modifier_2_fraction"] == 1.0
    assert "parts" not in values
    with pytest.raises(ValueError, match="loaded from a file"):
        scene.set("parts", 3)


def test_a_grown_groom_keeps_its_own_stack_first():
    params = PARAMS.replace(modifiers=({"type": "curl", "radius": 1.0, "frequency": 0.1},))
    scene = _scene(params)
    main = [c.label for c in scene.controls() if c.group == "modifier" and c.main]
    assert main == ["1. curl radius", "2. clump tightness", "3. cut fraction"]
    assert scene.set("modifier_2_fraction", 0.5)
    assert scene.params.modifiers[0]["radius"] == 1.0
    assert [m["type"] for m in scene.params.modifiers] == ["curl", "cut"]
    assert scene.groom.params == scene.params


def test_modifier_controls_change_a_loaded_groom(hair_file):
    scene = _scene(hair_file)
    loaded = scene.groom
    assert scene.set("modifier_2_fraction", 0.5)  # cut
    cut = scene.groom
    assert cut is not loaded and cut.n_strands == loaded.n_strands
    np.testing.assert_allclose(_lengths(cut), 0.5 * _lengths(loaded), rtol=0.02)
    assert scene.set("modifier_1_radius", 1.5)  # curl, on the cut hair: the stack in order
    assert scene.groom.samples_along > loaded.samples_along
    assert scene.set("modifier_0_tightness", 1.0)  # clump: the file has clusters of its own
    assert scene.set("modifier_2_fraction", 1.0) and scene.set("modifier_1_radius", 0.0)
    clumped = scene.groom
    assert not np.allclose(clumped.spines, loaded.spines)
    assert scene.set("modifier_0_tightness", 0.0) and scene.groom is loaded  # all off: as read
    assert not scene.set("modifier_0_tightness", 0.0)  # no change


def test_a_file_without_clusters_is_clumped_with_neighbours(tmp_path):
    from hairvtk import Groom

    rng = np.random.default_rng(7)
    roots = np.c_[rng.uniform(-10, 10, 60), np.zeros(60), rng.uniform(-10, 10, 60)]
    tips = roots + np.c_[rng.normal(0, 2, 60), np.full(60, 10.0), rng.normal(0, 2, 60)]
    points = np.stack([roots, (roots + tips) / 2, tips], 1).reshape(-1, 3)
    groom = Groom.from_curves(points, [3] * 60, radius=0.2)
    assert "cluster_id" not in groom.strands.curve_data
    scene = _scene(groom)
    assert scene.set("modifier_0_tightness", 1.0)
    spread = lambda g: np.ptp(g.spines[:, -1], axis=0).sum()  # noqa: E731
    ids = np.asarray(scene._clustered.strands.curve_data["cluster_id"])
    assert 2 <= len(np.unique(ids)) <= 6
    tips_before, tips_after = groom.spines[:, -1], scene.groom.spines[:, -1]
    for cluster in np.unique(ids):  # each cluster's tips gathered
        members = ids == cluster
        if members.sum() > 1:
            assert np.ptp(tips_after[members], axis=0).sum() < np.ptp(tips_before[members],
                                                                      axis=0).sum()
    assert spread(scene.groom) > 0


def test_bad_values_keep_the_scene(hair_file):
    scene = _scene(hair_file)
    groom = scene.groom
    for name, value, error in [("modifier_2_fraction", 0.0, ValueError),
                               ("modifier_2_fraction", "half", TypeError),
                               ("modifier_1_radius", np.nan, ValueError),
                               ("modifier_9_radius", 1.0, ValueError),
                               ("wireframe", 1, TypeError)]:
        with pytest.raises(error):
            scene.set(name, value)
        assert scene.groom is groom
    with pytest.raises(TypeError, match="groom must be a hairvtk.Groom, a HairParams or a hair"):
        _scene(3)


@pytest.mark.parametrize("kind", ["grown", "loaded"])
def test_the_same_moving_mesh_and_refinement_for_every_groom(kind, hair_file):
    """Grown or loaded (and modified): centrelines while moving, the still LOD when stopped,
    redone for the new camera at lod auto."""
    from hairvtk.view.scene_view import SceneView

    scene = _scene(PARAMS if kind == "grown" else hair_file, lod="auto")
    view = SceneView.open(scene, off_screen=True, anti_aliasing=False)
    pl = view.plotter
    try:
        assert view.scene is scene and view.mesh.field_data["lod"][0] == "auto"
        still = view.mesh
        view.show_moving()  # the camera starts moving
        assert view.mesh.field_data["lod"][0] == "moving" and view.moving
        assert view.mesh.n_cells == scene.groom.n_strands and not view.hair_actor.GetVisibility()
        assert not view.refine() and view.mesh is still  # stopped where it was: kept
        view.show_moving()
        pl.camera.azimuth += 60
        assert view.refine() and view.mesh is not still  # a new camera: auto redone
        assert view.hair_actor.GetVisibility() and not pl.actors["hair_moving"].GetVisibility()
        # a modifier: the new groom's centrelines at once, its still mesh on refine
        assert scene.set("modifier_2_fraction", 0.5)
        view.show_moving()
        assert view.groom is scene.groom and view.mesh.n_cells == scene.groom.n_strands
        assert view.stale() and view.refine() and not view.stale()
        assert view.mesh.field_data["lod"][0] == "auto"
        assert not [name for name in vars(pl) if name.startswith("hair")]  # no state of ours
    finally:
        view.close()


def test_a_loaded_file_renders_through_the_scene(hair_file, tmp_path):
    from hairvtk.io import read_png_metadata
    from hairvtk.view import render
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import still_picture

    out = tmp_path / "file.png"
    image = render(hair_file, out, window_size=SIZE, lod="auto")  # a path, as a Groom is
    assert image.shape == (120, 160, 3)
    assert np.mean(np.any(image < 235, axis=-1)) > 0.02  # hair and base on white
    assert np.array_equal(image, render(load(hair_file), window_size=SIZE, lod="auto"))
    assert np.array_equal(image, still_picture(Scene(hair_file, window_size=SIZE, lod="auto")))
    assert "hairvtk:camera" in read_png_metadata(out)
    # a modified file differs: cut to half
    scene = Scene(hair_file, window_size=SIZE, lod="auto")
    scene.set("modifier_2_fraction", 0.4)
    cut = still_picture(scene)
    assert np.mean(np.any(cut < 235, axis=-1)) < np.mean(np.any(image < 235, axis=-1))


def test_render_takes_params_as_a_groom():
    from hairvtk.view import render

    assert np.array_equal(render(PARAMS, window_size=SIZE, lod="auto"),
                          render(grow(PARAMS), window_size=SIZE, lod="auto"))


def test_a_grown_groom_is_regrown_from_its_params_and_a_modified_one_is_not():
    from hairvtk.groom.modifiers import Cut, modify

    groom = grow(PARAMS)
    scene = _scene(groom)
    assert scene.regrowable and scene.groom is groom and scene.params == PARAMS  # not regrown
    assert scene.set("parts", 5) and scene.groom.ring_centers.shape[1] == 6
    cut = modify(groom, [Cut(fraction=0.5)])
    assert not _scene(cut).regrowable  # curves now, not the paper's parameters


#: In a fresh interpreter (an EGL display another window of the process holds keeps its
#: threads): Mesa's rasterizer threads with and without ``serial``, and that the setting is
#: gone once the window started.
SERIAL_CHILD = r"""
import glob, json, os
from hairvtk import HairParams
from hairvtk.view.scene import Scene
from hairvtk.view.scene_view import SceneView

def threads():
    names = []
    for path in glob.glob("/proc/self/task/*/comm"):
        try:
            names.append(open(path).read().strip())
        except OSError:
            pass
    return sum(name.startswith("llvmpipe") for name in names)

scene = Scene(HairParams(clusters=2, strands_per_cluster=3, parts=4), window_size=(64, 48))
seen = {}
for serial in (True, False):
    view = SceneView.open(scene, off_screen=True, serial=serial)
    view.plotter.screenshot(return_img=True)
    seen[str(serial)] = [threads(), os.environ.get("LP_NUM_THREADS")]
    view.close()
print(json.dumps(seen))
"""


def test_serial_pictures_start_mesa_without_its_threads():
    import json
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "LP_NUM_THREADS"}
    child = subprocess.run([sys.executable, "-c", SERIAL_CHILD], capture_output=True, text=True,
                           env=env, timeout=120)
    assert child.returncode == 0, child.stderr
    seen = json.loads(child.stdout.strip().splitlines()[-1])
    assert seen["True"] == [0, None]  # rasterized in the calling thread; the setting restored
    if (os.cpu_count() or 1) > 1:
        assert seen["False"][0] > 0  # a later window is threaded again


def test_large_pictures_rasterize_serially_with_the_same_pixels(monkeypatch):
    from hairvtk.view import scene_view
    from hairvtk.view.scene_view import still_picture

    scene = _scene(PARAMS, lod="full")
    assert scene.triangles() == 2 * 20 * 19 * 19
    threaded = still_picture(scene)
    monkeypatch.setattr(scene_view, "SERIAL_RASTER_TRIANGLES", scene.triangles() - 1)
    assert np.array_equal(still_picture(scene), threaded)


def test_a_large_groom_moves_as_an_even_subset_of_its_strands(monkeypatch):
    from hairvtk.mesh import lod as scene_module

    groom = grow(PARAMS)
    whole = scene_module.moving_mesh(groom)
    assert whole.n_cells == groom.n_strands
    points = np.asarray(whole.points).reshape(groom.n_strands, -1, 3)
    size = np.ptp(points.reshape(-1, 3), axis=0).max()
    lengths = np.linalg.norm(np.diff(points, axis=1), axis=2).sum(axis=1)
    monkeypatch.setattr(scene_module, "MOVING_LENGTH", lengths.sum() / size / 4)
    part = scene_module.moving_mesh(groom)
    ids = np.asarray(part.point_data["strand_id"]).reshape(part.n_cells, -1)[:, 0]
    assert part.n_cells == groom.n_strands // 4
    assert np.array_equal(ids, np.arange(part.n_cells) * groom.n_strands // part.n_cells)
    assert np.array_equal(np.asarray(part.points).reshape(part.n_cells, -1, 3), points[ids])
