"""The interactive window (the paper's Figure 17), driven for real under Xvfb.

pytest-xvfb starts Xvfb for the session (``xvfb_colordepth = 24`` in setup.cfg).
Without Xvfb DISPLAY stays unset: every test here is skipped with the reason
on a developer's machine, and FAILS under CI (``CI=true``), where a missing
Xvfb is a broken install (the ``display`` fixture in ``tests/conftest.py``).
"""

import time

import numpy as np
import pytest

from hairvtk import HairParams
from hairvtk.io import read_png_metadata

pytestmark = pytest.mark.window

SIZE = (640, 480)
PARAMS = HairParams(clusters=4, strands_per_cluster=5, parts=4, base_size=60.0,
                    length_range=10.0, rest_angle_range=10.0)


@pytest.fixture(autouse=True)
def _needs_display(display):
    """Every test here needs the X display (skip, or fail under CI: see ``display``)."""


@pytest.fixture
def window(tmp_path):
    from hairvtk.view import interactive

    pl = interactive(PARAMS, window_size=SIZE, lod="full", screenshot_path=tmp_path / "window.png")
    pl.show(interactive=False, auto_close=False)  # mapped, with its event loop's timers
    yield pl
    pl.close()


def _settle(pl, seconds=5.0):
    """Run the window's event loop until the still level of detail is drawn (bounded)."""
    deadline = time.monotonic() + seconds
    while pl.refining and time.monotonic() < deadline:
        pl.pl.iren.interactor.ProcessEvents()
        time.sleep(0.005)
    assert not pl.refining, "the still level of detail was not drawn in time"


def _slider(pl, name):
    titles = [w.GetRepresentation().GetTitleText() for w in pl.slider_widgets]
    return pl.slider_widgets[titles.index(name)]


def _release(widget, value):
    widget.GetRepresentation().SetValue(value)
    widget.InvokeEvent("EndInteractionEvent")


def _picture(path):
    """A PNG's pixels, RGB, as ints."""
    from PIL import Image

    with Image.open(path) as png:
        return np.asarray(png.convert("RGB")).astype(int)


def _warm(picture):
    """The hair's pixels: red well above blue (not the white, the grey controls, the text)."""
    return picture[..., 0] - picture[..., 2] > 40


def _click(widget, state):
    widget.GetRepresentation().SetState(int(state))
    widget.InvokeEvent("StateChangedEvent")


def test_it_is_a_real_window_with_the_papers_sliders(window):
    assert type(window.pl.render_window).__name__ == "vtkXOpenGLRenderWindow"
    assert not window.pl.off_screen
    titles = [w.GetRepresentation().GetTitleText() for w in window.slider_widgets]
    assert titles == ["rest_angle_range", "parts", "length_range", "strands_per_cluster",
                      "clusters",  # the paper's, then the modifiers every groom gets
                      "1. clump tightness", "2. curl radius", "3. cut fraction"]
    values = [w.GetRepresentation().GetValue() for w in window.slider_widgets]
    assert values == pytest.approx([10.0, 4, 10.0, 5, 4, 0.0, 0.0, 1.0])
    assert set(window.checkboxes) == {"combed", "wireframe", "plane", "sphere", "torus"}
    assert window.scene.params == PARAMS and window.view.groom.n_strands == 20


def test_creating_the_sliders_does_not_regrow(tmp_path, monkeypatch):
    import hairvtk.mesh.grooms
    from hairvtk.view import interactive

    calls = []
    real = hairvtk.mesh.grooms.grow  # what a scene grows with
    monkeypatch.setattr(hairvtk.mesh.grooms, "grow",
                        lambda p, **k: calls.append(p) or real(p, **k))
    pl = interactive(PARAMS, window_size=SIZE, screenshot_path=tmp_path / "w.png")
    try:
        assert len(calls) == 1
    finally:
        pl.close()


@pytest.mark.parametrize("name, value, check", [
    ("parts", 7, lambda g: g.ring_centers.shape[1] == 8),
    ("clusters", 6, lambda g: g.n_strands == 30),
    ("strands_per_cluster", 9, lambda g: g.n_strands == 36),
    ("length_range", 30.0, lambda g: np.ptp(g.ring_centers[..., 1]) > 10 * 4 * 1.2),
    ("rest_angle_range", 0.0, lambda g: np.allclose(g.ring_centers[..., [0, 2]],
                                                    g.roots[:, None][..., [0, 2]])),
])
def test_releasing_a_slider_regrows_with_its_value(window, name, value, check):
    before = window.view.groom
    _release(_slider(window, name), value)
    assert getattr(window.scene.params, name) == value
    assert window.view.groom is not before and check(window.view.groom)
    # at once the new hair's centrelines, then (from the event loop) its full mesh
    assert window.view.mesh.field_data["lod"][0] == "moving"
    assert window.view.mesh.n_cells == window.view.groom.n_strands
    _settle(window)
    assert window.view.mesh.n_points == window.view.groom.surface.n_points
    assert window.view.hair_actor.GetVisibility()
    assert not window.pl.actors["hair_moving"].GetVisibility()
    assert f"{window.view.groom.n_strands:,} strands" in window.status()


def test_a_dragged_slider_moves_with_centrelines(window):
    widget = _slider(window, "parts")
    widget.InvokeEvent("StartInteractionEvent")  # the handle grabbed: the window redraws on moves
    assert window.view.mesh.field_data["lod"][0] == "moving"
    _release(widget, 6)
    _settle(window)
    assert window.scene.params.parts == 6 and window.view.mesh is window.view.groom.surface


def test_integer_sliders_round(window):
    _release(_slider(window, "parts"), 6.4)
    assert window.scene.params.parts == 6


def test_messy_and_combed_toggle(window):
    _click(window.checkboxes["combed"], True)
    assert window.scene.params.style == "combed"
    groom = window.view.groom
    # combed: every strand of a cluster shares its twist, so offsets from the root agree
    offsets = groom.ring_centers - groom.roots[:, None]
    for cluster in range(4):
        members = offsets[groom.cluster_ids == cluster]
        assert np.allclose(members, members[0])
    _click(window.checkboxes["combed"], False)
    assert window.scene.params.style == "messy"
    offsets = window.view.groom.ring_centers - window.view.groom.roots[:, None]
    assert not np.allclose(offsets[0], offsets[1])


def test_wireframe_toggle(window):
    window.show(interactive=False, auto_close=False)
    smooth = window.pl.screenshot(return_img=True)
    _click(window.checkboxes["wireframe"], True)
    assert window.view.hair_actor.prop.style == "Wireframe"
    wire = window.pl.screenshot(return_img=True)
    assert np.mean(np.any(wire != smooth, axis=-1)) > 0.002
    _click(window.checkboxes["wireframe"], False)
    assert window.view.hair_actor.prop.style == "Surface"


def test_the_base_is_a_radio_choice(window):
    _click(window.checkboxes["sphere"], True)
    assert window.scene.params.base == "sphere"
    states = {b: window.checkboxes[b].GetRepresentation().GetState()
              for b in ("plane", "sphere", "torus")}
    assert states == {"plane": 0, "sphere": 1, "torus": 0}
    assert np.allclose(np.linalg.norm(window.view.groom.roots, axis=1),
                       window.view.groom.shape.size, rtol=1e-3)
    _click(window.checkboxes["sphere"], False)  # clicking the chosen base keeps it
    assert window.scene.params.base == "sphere"
    assert window.checkboxes["sphere"].GetRepresentation().GetState() == 1
    _click(window.checkboxes["torus"], True)
    assert window.scene.params.base == "torus" and window.view.groom.base.n_points > 0


def test_a_bad_value_keeps_the_hair_and_says_why(window):
    before = window.view.groom
    assert not window.apply("rest_angle_range", -1.0)  # the scene's own check refuses it
    assert window.view.groom is before and "rest_angle_range" in window.message
    assert not window.apply("parts", "7")  # a slider's value is a number: the one door checks
    assert window.view.groom is before and "parts must be" in window.message


def test_key_s_saves_the_window_with_its_widgets(window, tmp_path):
    window.show(interactive=False, auto_close=False)
    name = window.screenshot_path
    assert name == tmp_path / "window.png" and name.name in window.status()
    window.pl.iren.interactor.SetKeySym("s")
    window.pl.iren.interactor.InvokeEvent("KeyPressEvent")
    assert name.exists()
    from PIL import Image

    with Image.open(name) as png:
        assert png.size == SIZE
        image = np.asarray(png.convert("RGB"))
    assert HairParams.from_json(read_png_metadata(name)["hairvtk:params"]) == window.scene.params
    # the slider panel on the left is drawn (grey tubes on white)
    panel = image[: SIZE[1] // 2, : int(SIZE[0] * 0.25)]
    assert np.mean(np.any(panel != 255, axis=-1)) > 0.05
    # atomic: no temporary; the camera beside it (for --camera FILE)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["window.json", "window.png"]
    # the next press goes to a new, numbered file named in the window
    assert window.screenshot_path == tmp_path / "window-001.png"
    assert "window-001.png" in window.status()
    window.pl.iren.interactor.InvokeEvent("KeyPressEvent")
    assert (tmp_path / "window-001.png").exists()


def test_vtk_key_s_does_not_undo_the_wireframe(window):
    _click(window.checkboxes["wireframe"], True)
    window.pl.iren.interactor.SetKeyCode("s")
    window.pl.iren.interactor.SetKeySym("s")
    window.pl.iren.interactor.CharEvent()  # VTK's own 's' turns every actor to surface
    assert window.view.hair_actor.prop.style == "Wireframe"


def test_the_camera_moves_with_centrelines_and_stops_with_the_full_mesh(window):
    window.show(interactive=False, auto_close=False)
    still = window.pl.screenshot(return_img=True)
    style = window.pl.iren.interactor.GetInteractorStyle()
    style.InvokeEvent("StartInteractionEvent")  # what a mouse button down on the view does
    assert window.view.mesh.field_data["lod"][0] == "moving"
    assert not window.view.hair_actor.GetVisibility()
    window.pl.render()  # as the style does on every move
    moving = window.pl.screenshot(return_img=True)
    hair = np.array([123, 74, 42])

    def coverage(image):
        return np.mean(np.all(np.abs(image[..., :3].astype(int) - hair) < 60, axis=-1))

    assert 0.1 * coverage(still) < coverage(moving) < coverage(still)  # thinner, same place
    style.InvokeEvent("EndInteractionEvent")
    assert window.refining  # not yet: a wheel's many short moves stay coarse
    _settle(window)
    assert window.view.hair_actor.GetVisibility() and window.view.mesh is window.view.groom.surface
    above_text = slice(0, SIZE[1] - 80)  # the status text (lower right) gives the frame time
    assert np.array_equal(window.pl.screenshot(return_img=True)[above_text], still[above_text])


def test_auto_lod_is_redone_when_a_rotation_ends(tmp_path):
    from hairvtk.view import interactive

    pl = interactive(PARAMS, window_size=SIZE, lod="auto", screenshot_path=tmp_path / "w.png")
    try:
        pl.show(interactive=False, auto_close=False)
        before = pl.view.mesh
        assert before.field_data["lod"][0] == "auto"
        style = pl.pl.iren.interactor.GetInteractorStyle()
        style.InvokeEvent("StartInteractionEvent")
        pl.pl.camera.azimuth += 60
        style.InvokeEvent("EndInteractionEvent")
        _settle(pl)
        assert pl.view.mesh is not before and pl.view.mesh.field_data["lod"][0] == "auto"
        # the new mesh faces the new camera: no normal points away from it (the
        # silhouettes' are perpendicular to the ray), and the old mesh's do
        position = np.array(pl.pl.camera.position)

        def facing(mesh):
            normals = np.asarray(mesh.point_data["Normals"])
            toward = position - np.asarray(mesh.points)
            toward /= np.linalg.norm(toward, axis=1, keepdims=True)
            return np.sum(normals * toward, axis=1)

        assert np.mean(facing(pl.view.mesh) > -0.2) > 0.99
        assert np.mean(facing(before) > -0.2) < 0.9
    finally:
        pl.close()


def test_show_with_screenshot_renders_once_and_closes(tmp_path):
    from hairvtk.view import show

    path = tmp_path / "fig17.png"
    assert show(PARAMS, screenshot=path, window_size=SIZE) == 0
    from PIL import Image

    with Image.open(path) as png:
        assert png.size == SIZE
        image = np.asarray(png.convert("RGB"))
    hair = np.all(np.abs(image.astype(int) - [123, 74, 42]) < 60, axis=-1)
    assert hair.mean() > 0.005
    assert HairParams.from_json(read_png_metadata(path)["hairvtk:params"]) == PARAMS


@pytest.fixture
def file_window(tmp_path):
    from hairvtk import grow
    from hairvtk.io import export
    from hairvtk.view import interactive

    path = tmp_path / "small.hair"
    export(grow(PARAMS), path)
    pl = interactive(path, window_size=SIZE, lod="auto", screenshot_path=tmp_path / "file.png")
    pl.show(interactive=False, auto_close=False)
    yield pl
    pl.close()


def test_a_loaded_file_gets_the_modifier_sliders_and_is_modified_at_once(file_window):
    pl = file_window
    titles = [w.GetRepresentation().GetTitleText() for w in pl.slider_widgets]
    assert titles == ["1. clump tightness", "2. curl radius", "3. cut fraction"]
    assert set(pl.checkboxes) == {"wireframe"} and pl.scene.params is None
    loaded = pl.view.groom
    assert loaded.n_strands == 20 and pl.view.mesh.field_data["lod"][0] == "auto"
    _release(_slider(pl, "3. cut fraction"), 0.5)
    assert pl.view.groom is not loaded and pl.view.groom.n_strands == 20
    assert pl.view.mesh.field_data["lod"][0] == "moving"  # the cut hair's centrelines at once
    _settle(pl)
    assert pl.view.mesh.field_data["lod"][0] == "auto" and pl.view.mesh is not None
    assert np.ptp(pl.view.groom.spines[..., 1]) < 0.7 * np.ptp(loaded.spines[..., 1])
    assert "modified in" in pl.status()
    _click(pl.checkboxes["wireframe"], True)
    assert pl.view.hair_actor.prop.style == "Wireframe"


def test_a_loaded_file_moves_and_refines_as_grown_hair_does(file_window):
    pl = file_window
    before = pl.view.mesh
    style = pl.pl.iren.interactor.GetInteractorStyle()
    style.InvokeEvent("StartInteractionEvent")
    assert pl.view.mesh.field_data["lod"][0] == "moving" and not pl.view.hair_actor.GetVisibility()
    pl.pl.camera.azimuth += 60
    style.InvokeEvent("EndInteractionEvent")
    assert pl.refining
    _settle(pl)
    assert pl.view.mesh is not before and pl.view.mesh.field_data["lod"][0] == "auto"
    path = pl.save_screenshot()
    assert path.exists() and path.with_suffix(".json").exists()


def test_show_takes_a_groom_and_a_file(tmp_path):
    from hairvtk import grow, load
    from hairvtk.io import export
    from hairvtk.view import show

    path = tmp_path / "small.hair"
    export(grow(PARAMS), path)
    pictures = []
    for source, name in ((load(path), "groom.png"), (path, "file.png")):
        assert show(source, screenshot=tmp_path / name, window_size=SIZE) == 0
        pictures.append(_picture(tmp_path / name))
        assert read_png_metadata(tmp_path / name)["hairvtk:window_size"] == "640x480"
    groom, file = pictures
    assert groom.shape == (SIZE[1], SIZE[0], 3)
    assert _warm(groom).sum() > 10000  # the hair (26,767 pixels of it above the status here)
    above_text = slice(0, SIZE[1] - 80)  # the status text gives the frame time
    np.testing.assert_array_equal(groom[above_text], file[above_text])  # the same hair


def test_show_file_takes_the_view_options_of_grown_hair(tmp_path, monkeypatch):
    from PIL import Image

    from hairvtk import grow
    from hairvtk.cli import main
    from hairvtk.io import export
    from hairvtk.view.camera import load_camera, orbit

    monkeypatch.chdir(tmp_path)
    export(grow(PARAMS), tmp_path / "small.hair")
    assert main(["show", "small.hair", "--window-size", "320", "240", "--lod", "full",
                 "--color", "blonde", "--camera", "30", "10", "1.2", "--screenshot", "s.png"]) == 0
    assert main(["show", "small.hair", "--window-size", "320", "240", "--screenshot",
                 "plain.png"]) == 0
    with Image.open("s.png") as png:
        assert png.size == (320, 240)
    # the camera beside it, as the window's 's' saves: the window's own, turned and zoomed
    turned, plain = load_camera("s.json"), load_camera("plain.json")
    want = orbit(plain, 30.0, 10.0, 1.2)
    np.testing.assert_allclose(turned.position, want.position, rtol=1e-9)
    assert turned.view_angle == pytest.approx(want.view_angle)
    assert {read_png_metadata(name)["hairvtk:lod"] for name in ("s.png", "plain.png")} == {
        "full", "auto"} and read_png_metadata("s.png")["hairvtk:lod"] == "full"
    # blonde (#9c7a48, red 1.28 times the green) against the file's own brown (1.5): the hair's
    # pixels' median red / green 1.16 here, and 1.40 without --color
    ratio = {}
    for name in ("s.png", "plain.png"):
        picture = _picture(name)
        hair = picture[_warm(picture)].astype(float)
        assert len(hair) > 2000, name
        ratio[name] = np.median(hair[:, 0] / hair[:, 1])
    assert ratio["s.png"] < 1.25 < 1.3 < ratio["plain.png"], ratio
