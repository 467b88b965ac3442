"""Hair that moves in the window: an Animation played (play, pause, time), a simulation live."""

import dataclasses
import os
import time

import numpy as np
import pytest

from hairvtk import HairParams, simulate
from hairvtk.groom.dynamics import Simulation

PARAMS = HairParams(clusters=3, strands_per_cluster=2, parts=6, seed=2)


def test_an_animation_plays_and_its_time_slider_scrubs():
    from hairvtk.view.player import Player

    animation = simulate(PARAMS, seconds=0.5, wind=(800.0, 0.0, 0.0))
    player = Player(animation, off_screen=True, window_size=(160, 120))
    try:
        first = np.array(player.mesh.points)
        player.step()
        player.step()
        assert player.index == 2
        assert np.abs(np.array(player.mesh.points) - first).max() > 0
        slider = player.widgets["time"]
        slider.GetRepresentation().SetValue(0.4)
        slider.InvokeEvent("InteractionEvent")
        assert player.index == 12
        np.testing.assert_allclose(player.groom.strands.points, animation.frame(12).strands.points)
        assert not player.actor.GetVisibility()  # paused: the still level of detail
        box = player.widgets["play"]
        box.GetRepresentation().SetState(1)
        box.InvokeEvent("StateChangedEvent")
        assert player.playing and player.actor.GetVisibility()
        for _ in range(animation.n_frames - player.index):  # loops back to the start
            player.step()
        assert player.index == 0
    finally:
        player.close()


def test_live_simulation_takes_its_wind_and_gravity_from_the_sliders():
    from hairvtk.view.player import Player

    simulation = Simulation(PARAMS)
    player = Player(simulation, off_screen=True, window_size=(160, 120))
    try:
        wind = player.widgets["wind x"]
        wind.GetRepresentation().SetValue(1500.0)
        wind.InvokeEvent("EndInteractionEvent")
        gravity = player.widgets["gravity"]
        gravity.GetRepresentation().SetValue(0.5)
        gravity.InvokeEvent("EndInteractionEvent")
        np.testing.assert_allclose(simulation.wind_vector, [1500.0, 0.0, 0.0])
        np.testing.assert_allclose(simulation.gravity, [0.0, -980.665 / 2, 0.0])
        before = simulation.chain_points()
        for _ in range(5):
            player.step()
        assert simulation.chain_points()[:, 0].mean() > before[:, 0].mean()  # blown along +x
    finally:
        player.close()


def test_the_live_simulation_starts_from_the_groom_without_a_jump():
    """``show --simulate``: the still drawn first is the groom itself, the moving lines drawn when
    play starts lie on its centrelines, and a frame moves them as little as 1/30 s of gravity."""
    from hairvtk import grow
    from hairvtk.view.player import Player

    params = HairParams(base="sphere", base_size=100.0, clusters=20, strands_per_cluster=5,
                        parts=19, length_range=10.0, rest_angle_range=20.0, seed=3)
    groom = grow(params)
    dense = groom.sample_centerlines(400)
    length = np.linalg.norm(np.diff(dense, axis=1), axis=-1).sum(axis=1)
    player = Player(Simulation(params), off_screen=True, window_size=(160, 120))
    try:
        assert np.array_equal(player.groom.strands.points, groom.strands.points)
        player.play(True)
        lines = np.array(player.mesh.points).reshape(groom.n_strands, -1, 3)
        off = np.linalg.norm(lines[:, :, None] - dense[:, None], axis=-1).min(axis=2)
        assert (off / length[:, None]).max() < 2e-3  # on the still's centrelines
        player.step()
        moved = np.linalg.norm(np.array(player.mesh.points).reshape(lines.shape) - lines, axis=-1)
        assert 0 < (moved / length[:, None]).max() < 0.01
    finally:
        player.close()


def test_show_simulate_in_the_real_window(display, tmp_path, capsys):
    from PIL import Image
    from scipy import ndimage

    from hairvtk import grow
    from hairvtk.cli import main
    from hairvtk.groom.modifiers import Cut
    from hairvtk.view import render
    from hairvtk.view.camera import resolve_camera

    shot, size = tmp_path / "live.png", (320, 240)
    assert main(["show", "--simulate", "none", "--clusters", "3", "--strands-per-cluster", "2",
                 "--parts", "6", "--window-size", *map(str, size), "--screenshot", str(shot)]) == 0
    with Image.open(shot) as png:
        live = np.asarray(png.convert("RGB")).astype(int)
    # after a second of playing: the base and the background where the still picture of the
    # groom has them (92 % of the pixels are its own here; the rest are hair and controls)
    params = HairParams(clusters=3, strands_per_cluster=2, parts=6)
    groom = grow(params)
    still = render(groom, window_size=size)
    assert live.shape == still.shape and (live == still).all(axis=-1).mean() > 0.85
    # and the hair's lines on every strand's first quarter (pinned at the root, it moves
    # little): 99.7 % of that quarter's pixels (drawn alone, as tubes) have a line pixel
    # within 4 pixels here
    quarter = render(grow(dataclasses.replace(params, modifiers=[Cut(fraction=0.25)])),
                     window_size=size, show_base=False, camera=resolve_camera(groom, None, size))
    roots = (quarter != 255).any(axis=-1)
    lines = (live[..., 0] - live[..., 2] > 0.5 * live[..., 0]) & (live[..., 0] > 20)  # hair brown
    near = ndimage.binary_dilation(lines, iterations=4)
    assert roots.sum() > 100 and (roots & near).sum() > 0.9 * roots.sum()


def test_play_in_a_notebook_gives_an_animated_gif():
    pytest.importorskip("IPython")
    iio = pytest.importorskip("imageio.v3")
    from scipy import ndimage

    from hairvtk.view import play, render
    from hairvtk.view.animation import LOD, fixed_camera

    animation = simulate(PARAMS, seconds=0.2, fps=10)
    size = (80, 60)
    image = play(animation, window_size=size)
    assert image.data[:6] in (b"GIF87a", b"GIF89a")
    frames = iio.imread(image.data, index=None, extension=".gif")[..., :3].astype(int)
    assert frames.shape == (animation.n_frames, size[1], size[0], 3)
    camera = fixed_camera(animation, window_size=size)  # the GIF's: frame 0's, kept
    alone = []
    for frame, index in zip(frames, range(animation.n_frames)):
        # the hair where that frame's hair is: every dark pixel (63-73 a frame here; the
        # base is 593 in R+G+B) lies on the frame's strands drawn alone
        hair = (render(animation.frame(index), window_size=size, lod=LOD, show_base=False,
                       camera=camera) != 255).any(axis=-1)
        dark = frame.sum(axis=-1) < 450
        assert dark.sum() > 30 and not (dark & ~ndimage.binary_dilation(hair)).any(), index
        alone.append(hair)
    # the frames differ where the hair moved, and only there (107 pixels here)
    changed = (frames[-1] != frames[0]).any(axis=-1)
    assert changed.sum() > 50
    assert not (changed & ~ndimage.binary_dilation(alone[0] | alone[-1])).any()


def test_the_page_plays_and_refuses_bad_values_in_one_line():
    from hairvtk.view.web_player import AnimationApp

    animation = simulate(PARAMS, seconds=0.5)
    app = AnimationApp(animation, window_size=(160, 120))
    try:
        assert app.apply("time", 0.3) and app.player.index == 9
        assert app.values()["time"] == pytest.approx(0.3)
        for name, value in (("time", 9.0), ("time", "0.1"), ("time", float("nan")),
                            ("wind_x", 1.0), ("playing", "yes")):
            assert not app.apply(name, value)
            assert app.message and "\n" not in app.message
        assert app.player.index == 9
        assert app.apply("playing", True) and app.player.playing
        assert app.apply("playing", False) and not app.player.playing
    finally:
        app.close()
    live = AnimationApp(Simulation(PARAMS), window_size=(160, 120))
    try:
        assert live.apply("wind_x", 1000.0) and live.values()["wind_x"] == 1000.0
        assert not live.apply("wind_x", 1e9) and "wind x must be a number from" in live.message
        assert not live.apply("time", 0.0)
    finally:
        live.close()


@pytest.fixture(scope="module")
def browser():
    """Debian's headless chromium through selenium (as tests/test_web.py drives it)."""
    pytest.importorskip("trame")
    import test_web

    test_web._needs(os.path.exists(test_web.CHROMIUM) and os.path.exists(test_web.CHROMEDRIVER),
                    "Debian's chromium and chromium-driver are needed "
                    "('scripts/bootstrap.sh test')")
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = test_web.CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1000"):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(test_web.CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(30)
    yield driver
    driver.quit()


def test_the_page_plays_the_live_simulation_in_a_browser(tmp_path, browser):
    """``hairvtk serve --simulate``: the play switch steps the simulation on the server."""
    import re
    import signal
    import subprocess
    import sys
    import threading

    from selenium.webdriver.common.by import By
    from test_web import _ask, _free_port, _wait, printed_url

    port = _free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "hairvtk", "serve", "--simulate", "none", "--clusters", "3",
         "--strands-per-cluster", "2", "--parts", "6", "--port", str(port)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ready, lines = threading.Event(), []
    threading.Thread(target=lambda: [(lines.append(line), ready.set()) for line in process.stdout
                                     if "http://" in line], daemon=True).start()
    try:
        assert ready.wait(60), "hairvtk serve --simulate did not start"
        url = printed_url(lines)  # the moving hair's page asks for its token too
        assert "?token=" in url
        assert _ask(port, "/ws", websocket=True)[0] == 403
        assert _ask(port, url[url.index("/?"):].replace("/?", "/ws?"), websocket=True,
                    origin="http://evil.example")[0] == 403
        browser.get(url)

        def frame():
            found = browser.find_elements(By.ID, "hair-status")
            match = found and re.search(r"frame (\d+)", found[0].text)
            return int(match.group(1)) if match else None

        assert _wait(lambda: frame() == 0, 30, "the page at frame 0")
        assert browser.find_elements(By.ID, "slider-wind_x")
        def toggle():  # the switch's input (vuetify puts the id on it)
            browser.execute_script("arguments[0].click()",
                                   browser.find_element(By.ID, "switch-play"))

        toggle()
        _wait(lambda: (frame() or 0) >= 3, 30, "frames played")
        toggle()
        stopped = _wait(frame, 10, "the frame")
        time.sleep(1.0)
        assert frame() - stopped <= 1  # paused (one step may have been on its way)
        # the camera turns as on the groom's page: a drag through orbit.js's element
        from selenium.webdriver.common.action_chains import ActionChains

        assert _wait(lambda: browser.execute_script(
            "const o = document.querySelector('#hair-orbit'); return o && o.dataset.hairOrbit;"),
            30, "orbit.js on the view") == "on"
        before = browser.execute_script("return document.querySelector('#hair-view img').src")
        ActionChains(browser).move_to_element(browser.find_element(By.ID, "hair-orbit")) \
            .click_and_hold().move_by_offset(80, 0).move_by_offset(80, 0).release().perform()
        _wait(lambda: browser.execute_script(
            "return document.querySelector('#hair-view img').src") != before, 30,
            "a new picture after the drag")
        assert process.poll() is None
    finally:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(15)
        except subprocess.TimeoutExpired:
            process.kill()
