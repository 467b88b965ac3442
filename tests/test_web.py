"""``hairvtk serve``: the checks a client's values go through, and the page in a real browser.

The browser tests start the server in a subprocess on a free port of
127.0.0.1 (always stopped in a finalizer) and drive Debian's ``chromium``
headless through selenium and Debian's ``/usr/bin/chromedriver`` (nothing
downloads a browser). Without them the browser tests are skipped with the
reason, except under CI (``CI=true``), where they fail.
"""

import io
import math
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from urllib.parse import parse_qs, urlsplit

import numpy as np
import pytest

from hairvtk import HairParams

pytest.importorskip("trame")
pytest.importorskip("trame_vtk")

SMALL = HairParams(base="sphere", clusters=20, strands_per_cluster=10, parts=6, base_size=100.0,
                   length_range=20.0, rest_angle_range=40.0, thickness=1.5)
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


# ------------------------------------------------------------------ the checks (no browser)


@pytest.fixture(scope="module")
def app():
    from hairvtk.view.web import HairApp

    app = HairApp(SMALL, window_size=(320, 240))
    yield app
    app.close()


@pytest.mark.parametrize("name, value, words", [
    ("parts", 0, "--parts must be an integer >= 1, got 0"),
    ("parts", 2.5, "--parts must be an integer, got '2.5'"),
    ("parts", "seven", "--parts must be an integer, got 'seven'"),
    ("parts", True, "--parts must be a number, got True"),
    ("parts", [3], "--parts must be a number, got [3]"),
    ("parts", {"x": 1}, "--parts must be a number"),
    ("parts", None, "--parts must be a number, got None"),
    ("length_range", math.nan, "--length-range"),
    ("length_range", "inf", "--length-range"),
    ("rest_angle_range", -1.0, "--rest-angle-range"),
    ("clusters", 10**9, "too large"),                      # the memory guard
    ("strands_per_cluster", 1e300, "--strands-per-cluster"),
    ("combed", "yes", "combed must be true or false"),
    ("wireframe", 1, "wireframe must be true or false"),
    ("base", "/etc/passwd", "--base must be one of plane, sphere, torus"),  # never a file
    ("base", ["sphere"], "--base must be one of"),
    ("color", "plaid", "color must be a colour"),
    ("color", [1, 0, 0], "--color must be a colour"),
    ("color", "x" * 10000, "--color must be a colour"),
    ("color", "#12345", "--color must be a colour (a name, #rgb, #rrggbb, or R,G,B with each "
                        "from 0 to 1), got '#12345'"),  # as the command line says it
    ("color", "255,0,0", "0-255 values are written '#ff0000'"),
    ("density_map", "/etc/hostname", "unknown control 'density_map'"),  # no file options at all
    ("max_memory", 1e18, "unknown control 'max_memory'"),
    (["parts"], 3, "unknown control ['parts']"),
])
def test_a_bad_value_is_one_line_and_keeps_the_hair(app, name, value, words):
    groom, params = app.groom, app.params
    assert app.apply(name, value) is False
    assert words in app.message and "\n" not in app.message and len(app.message) < 400
    assert app.groom is groom and app.params == params
    assert app.values()["error"] == app.message


def test_values_are_read_as_the_command_line_reads_them(app):
    from hairvtk.cli import main

    assert app.apply("parts", "1e1") and app.params.parts == 10  # the CLI takes --parts 1e1
    assert app.apply("parts", 7.0) and app.params.parts == 7
    assert app.groom.ring_centers.shape[1] == 8 and app.message == ""
    assert main(["stats", "--preset", "none", "--parts", "2.5"]) == 2  # as refused above
    assert app.apply("combed", True) and app.params.style == "combed"
    assert app.apply("base", "plane") and app.groom.base_kind == "plane"
    assert app.values()["base"] == "plane" and app.values()["parts"] == 7


def test_modifiers_present_get_controls():
    from hairvtk.view.web import HairApp

    params = SMALL.replace(clusters=4,
                           modifiers=({"type": "curl", "radius": 2.0, "frequency": 0.1},))
    app = HairApp(params, window_size=(160, 120))
    try:
        names = [c[0] for c in app.modifiers]
        assert "modifier_0_radius" in names and "modifier_0_frequency" in names
        assert app.apply("modifier_0_radius", 4.0)
        assert app.params.modifiers[0]["radius"] == 4.0
        assert not app.apply("modifier_0_radius", math.nan) and "radius" in app.message
        assert not app.apply("modifier_0_radius", {"map": "/etc/passwd"})
        assert app.params.modifiers[0]["radius"] == 4.0
    finally:
        app.close()


def test_a_hair_file_is_shown_not_regrown(tmp_path):
    from hairvtk import grow, load
    from hairvtk.io import export
    from hairvtk.view.web import HairApp

    path = tmp_path / "small.hair"
    export(grow(SMALL.replace(clusters=3)), path)
    app = HairApp(groom=load(path), window_size=(160, 120))
    try:
        assert app.groom.n_strands == 30 and app.image().shape == (120, 160, 3)
        assert not app.apply("parts", 3) and "loaded from a file" in app.message
        assert app.apply("wireframe", True) and app.apply("color", "#d8b070")
        assert "parts" not in app.values()
        # the modifier controls apply to a loaded groom: cut, then the picture is the cut one
        names = [c[0] for c in app.modifiers]
        assert {"modifier_0_tightness", "modifier_1_radius", "modifier_2_fraction"} <= set(names)
        loaded, image = app.groom, app.image()
        assert app.apply("modifier_2_fraction", "0.4") and app.groom is not loaded
        assert app.values()["modifier_2_fraction"] == 0.4 and app.groom.n_strands == 30
        assert not np.array_equal(app.image(), image)
        assert not app.apply("modifier_2_fraction", 0) and "fraction" in app.message
        assert not app.apply("modifier_2_fraction", "nan")
        assert app.values()["modifier_2_fraction"] == 0.4
    finally:
        app.close()


class _FakeDelivery:
    """trame-vtk's image delivery as :class:`hairvtk.view.web_pictures._Pictures` sees it."""

    def __init__(self, window=None):
        self.tracking_views, self.views_in_animations = {"7": {}}, []
        self.window, self.pushes, self.animations, self.decode = window, 0, 0, True
        self.quality = None

    def start_view_animation(self, view_id="-1"):
        self.animations += 1

    def get_global_id(self, view):
        return 7

    def get_view(self, view_id):
        return self.window

    def set_view_quality(self, view_id, quality, ratio=1):
        self.quality = (view_id, quality, ratio)

    def push_render(self, view, ignore_animation=False, stale_count=0):
        self.pushes += 1

    def still_render(self, options):
        raise AssertionError("trame-vtk's own still_render (VTK's encoder thread) was used")


def test_a_picture_is_drawn_after_the_call_that_asked_for_it_is_answered():
    """trame-vtk's push_render, once configured, draws on the loop's next turn, once for
    every ask made before it; trame-vtk's animation loop never starts."""
    import asyncio
    from types import SimpleNamespace

    from hairvtk.view.web_pictures import _Pictures

    delivery = _FakeDelivery()
    pictures = _Pictures(render_window=object())
    pictures.configure(SimpleNamespace(linkProtocols=[object(), delivery]))
    assert pictures.link is delivery and delivery.decode is False
    delivery.start_view_animation("7")  # each drag call pushes its own picture instead
    assert delivery.animations == 0

    async def run():
        delivery.push_render("7")  # as the mouse handler's UpdateEvent does
        delivery.push_render("7", True)
        during = delivery.pushes
        await asyncio.sleep(0.01)
        pictures.send()  # a change's picture: at once
        return during, delivery.pushes

    assert asyncio.run(run()) == (0, 2)


def test_each_picture_is_the_view_just_drawn_as_a_jpeg():
    """still_render draws the view at the size asked, reads it back the right way up and
    sends it as a JPEG of the quality asked, never stale."""
    from types import SimpleNamespace

    import pyvista as pv
    from PIL import Image

    from hairvtk.view.pictures import new_plotter
    from hairvtk.view.web_pictures import _Pictures

    pl = new_plotter(off_screen=True, window_size=(200, 150))
    try:
        pl.set_background("black")
        pl.add_mesh(pv.Plane(center=(0, 0.25, 0), i_size=2, j_size=0.5), color="red",
                    lighting=False)
        pl.camera.position, pl.camera.focal_point, pl.camera.up = (0, 0, 5), (0, 0, 0), (0, 1, 0)
        pl.camera.parallel_projection = True
        pl.camera.parallel_scale = 0.5
        delivery = _FakeDelivery(pl.render_window)
        pictures = _Pictures(pl.render_window)
        pictures.configure(SimpleNamespace(linkProtocols=[delivery]))
        sizes = {}
        for size, quality in (((200, 150), 95), ((100, 76), 40)):
            reply = delivery.still_render({"view": "7", "size": list(size), "quality": quality})
            assert reply["stale"] is False and reply["format"] == "jpeg"
            assert reply["size"] == list(size) and reply["memsize"] == len(reply["image"])
            picture = np.asarray(Image.open(io.BytesIO(reply["image"])).convert("RGB"))
            assert picture.shape == (size[1], size[0], 3)
            red = picture[..., 0].astype(float)
            # the red band fills the top half (y from 0 to 0.5 of a view 1 high), not the bottom
            assert red[: size[1] // 2 - 3].mean() > 200 and red[size[1] // 2 + 3:].mean() < 30
            sizes[quality] = len(reply["image"])
        assert sizes[40] < sizes[95]
        screenshot = np.asarray(pl.screenshot(return_img=True))[..., :3]
        assert screenshot.shape == (76, 100, 3)
        assert np.abs(screenshot.astype(float) - picture).mean() < 8
        delivery.window = None  # a view that is gone sends nothing
        assert delivery.still_render({"view": "7", "quality": 95}) == {"stale": False,
                                                                       "image": None}
    finally:
        pl.close()


class _FakeMonitor:
    """wslink's count of messages in hand: the picture is written out after `writing` s."""

    def __init__(self, writing):
        self.pending, self.writing, self.given_up = 1, writing, False

    async def completion(self):
        import asyncio

        try:
            await asyncio.sleep(self.writing)
        except asyncio.CancelledError:  # the waiter stopped waiting (its SEND_WAIT was over)
            self.given_up = True
            raise
        self.pending = 0


@pytest.mark.parametrize("writing, waited", [(0.0, True), (0.05, True), (30.0, False)])
def test_the_still_look_is_made_once_the_first_picture_is_written(writing, waited):
    """after_sent calls back once wslink has written out what it had in hand, or after
    SEND_WAIT seconds; without a page, on the loop's next turn."""
    import asyncio
    from types import SimpleNamespace

    from hairvtk.view.web_pictures import SEND_WAIT, _Pictures

    assert SEND_WAIT == 0.5
    monitor = _FakeMonitor(writing)
    pictures = _Pictures(render_window=object())
    pictures.configure(SimpleNamespace(linkProtocols=[_FakeDelivery()], network_monitor=monitor))
    done = []

    async def run():
        pictures.after_sent(lambda: done.append((monitor.pending, monitor.given_up)))
        while not done:
            await asyncio.sleep(0.005)

    asyncio.run(asyncio.wait_for(run(), 10))
    # written out: called back after it; never written (30 s): called back once the wait
    # was given up, the write still pending (no clock read: the order of events says it)
    (pending, given_up), = done
    assert (pending, given_up) == ((0, False) if waited else (1, True))
    alone = _Pictures(render_window=object())  # no page yet: the callback comes at once

    async def unlinked():
        alone.after_sent(lambda: done.append("alone"))
        await asyncio.sleep(0.01)

    asyncio.run(unlinked())
    assert done[-1] == "alone"


def test_every_address_warns_and_bad_addresses_are_refused():
    from hairvtk.cli import main
    from hairvtk.view.web import address_warning, check_address

    assert "every address" in address_warning("0.0.0.0")
    assert "every address" in address_warning("::")
    assert address_warning("127.0.0.1") is None and address_warning("localhost") is None

    with pytest.raises(ValueError, match="--port must be an integer between 1 and 65535, got 0"):
        check_address("127.0.0.1", 0)
    with pytest.raises(ValueError, match="--host"):
        check_address("bad host", 8080)
    assert main(["serve", "--port", "70000"]) == 2
    assert main(["serve", "nosuchpreset"]) == 2
    assert main(["serve", "--preset", "nosuchpreset"]) == 2


def test_the_page_reads_values_with_the_command_lines_reader(app):
    """The page's checks are hairvtk.values, as the command line's are (no argparse)."""
    import ast
    from pathlib import Path

    import hairvtk.view.web as web

    tree = ast.parse(Path(web.__file__).read_text(encoding="utf-8"))
    names = {alias.name for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))
             for alias in node.names}
    modules = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert "argparse" not in names and "cli" not in modules and "values" in modules
    assert app.apply("color", "0.9,0.8,0.5") and app.apply("color", "#d8b070")
    assert app.apply("color", "blonde")  # a palette, as --color takes


# ------------------------------------------------------------------ the server and the browser


def _needs(display_ok: bool, what: str):
    if display_ok:
        return
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"{what} (under CI this is a broken install, not a skip)")
    pytest.skip(what)


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def printed_url(lines) -> str:
    """The URL ``hairvtk serve`` printed (the page's address and its token)."""
    return next(re.search(r"http://\S+", line).group(0) for line in lines if "http://" in line)


class Server:
    """``hairvtk serve`` in a subprocess; ``url`` (with its token) once it printed it."""

    def __init__(self, folder, params, *, path=None, options=()):
        if path is None:  # parameters to grow; else a hair file's path
            path = folder / "params.json"
            path.write_text(params.to_json())
        self.port = _free_port()
        self.process = subprocess.Popen(
            [sys.executable, "-m", "hairvtk", "serve", str(path), "--port", str(self.port),
             *options], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.lines = []
        self.ready = threading.Event()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()
        if not self.ready.wait(60):
            self.stop()
            stderr = self.process.stderr.read() if self.process.poll() is not None else ""
            raise RuntimeError(f"hairvtk serve did not start: {self.lines} {stderr}")
        self.url = printed_url(self.lines)  # with its token
        self.token = parse_qs(urlsplit(self.url).query).get("token", [None])[0]

    def _read(self):
        for line in self.process.stdout:
            self.lines.append(line)
            if "http://" in line:
                self.ready.set()

    def stop(self, timeout=15):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)
        self.reader.join(5)
        return self.process.returncode


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    server = Server(tmp_path_factory.mktemp("serve"), SMALL)
    yield server
    server.stop()


@pytest.fixture
def own_server(tmp_path):
    """A server of the test's own, for a test that needs the page as it starts: the module's
    ``server`` keeps what the tests before did to it (the camera turned and zoomed, the
    colour changed), and they run in any order (``--random-order``)."""
    server = Server(tmp_path, SMALL)
    yield server
    server.stop()


@pytest.fixture(scope="module")
def browser():
    _needs(os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER),
           "Debian's chromium and chromium-driver are needed ('scripts/bootstrap.sh test')")
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1000", "--force-device-scale-factor=1"):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(30)
    driver.set_script_timeout(30)
    yield driver
    driver.quit()


def _wait(condition, seconds, what):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = condition()
        if value is not None and value is not False and (not hasattr(value, "__len__")
                                                         or len(value)):
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out after {seconds} s waiting for {what}")


def _view_image(driver, *, more_than=0.01):
    """The view's picture once it shows more than ``more_than`` hair, else None."""
    from PIL import Image
    from selenium.webdriver.common.by import By

    found = driver.find_elements(By.CSS_SELECTOR, "#hair-view img")
    if not found:
        return None
    image = np.asarray(Image.open(io.BytesIO(found[0].screenshot_as_png)).convert("RGB"))
    return image if _hair(image).mean() > more_than else None


def _settled_image(driver, seconds=30, *, unlike=None):
    """The view's picture once two looks 0.5 s apart agree (and, given ``unlike``, it has
    moved 10 % or more away from that picture's hair coverage)."""
    last = None

    def settled():
        nonlocal last
        image = _view_image(driver)
        same = image is not None and last is not None and np.array_equal(image, last)
        last = image
        if not same:
            return None
        if unlike is not None and abs(_hair(image).mean() / _hair(unlike).mean() - 1.0) < 0.1:
            return None
        return image

    def pause():
        time.sleep(0.3)
        return settled()

    return _wait(pause, seconds, "a settled picture" + (" unlike the last" if unlike is not None
                                                         else ""))


def _hair(image):
    """Pixels that are not the white background."""
    return np.any(image < 235, axis=-1)


def test_the_page_regrows_on_a_slider_and_shows_the_servers_render(own_server, browser):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from skimage.metrics import structural_similarity

    from hairvtk import grow
    from hairvtk.view import default_camera, render
    from hairvtk.view.web import VIEW_SIZE

    server = own_server  # the first groom and its camera, which the expected picture has
    browser.get(server.url)
    status = _wait(lambda: browser.find_elements(By.ID, "hair-status"), 30, "the page")[0]
    assert status.text.startswith("200 strands")
    before = _settled_image(browser)
    assert before.shape[:2] == VIEW_SIZE[::-1]

    label = browser.find_element(By.ID, "slider-strands_per_cluster")
    thumb = label.find_element(By.XPATH, "./ancestor::div[contains(@class,'v-slider')][1]"
                                         "//div[contains(@class,'v-slider-thumb')]")
    # page.css: nothing animates (each frame of vuetify's would take the server's cores)
    moves = browser.execute_script(
        "const e = [...arguments[0].querySelectorAll('*'), arguments[0]];"
        "return e.map(x => getComputedStyle(x)).flatMap(c => [c.transitionDuration,"
        " c.animationDuration]).filter(d => d.split(',').some(v => parseFloat(v) > 0));", thumb)
    assert moves == []
    ActionChains(browser).click_and_hold(thumb).move_by_offset(60, 0).release().perform()
    value = int(thumb.get_attribute("aria-valuenow"))
    assert value >= 30, value  # 3x the strands or more: a picture that must look different
    _wait(lambda: status.text.startswith(f"{20 * value:,} strands"), 30, "the regrow")
    # centrelines first, then the still level of detail, which the status says
    _wait(lambda: "next" not in status.text, 30, "the status of the full look")

    # the same parameters rendered off-screen here, from the camera that framed the first
    # groom (a regrow keeps the camera): the page comes to show the server's render. The app
    # bar's shadow falls on the view's top rows.
    first = grow(SMALL)
    camera = default_camera(first, VIEW_SIZE)
    expected = render(grow(SMALL.replace(strands_per_cluster=value)), window_size=VIEW_SIZE,
                      lod="auto", camera=camera)
    below_bar = slice(10, None)

    def similarity(a, b):
        return structural_similarity(a[below_bar], b[below_bar], channel_axis=-1)

    def full_look():
        image = _view_image(browser)
        return image if image is not None and similarity(image, expected) > 0.9 else None

    after = _wait(full_look, 30, "the page's picture of the new hair at full detail")
    assert _hair(after).mean() > _hair(before).mean()  # more strands, more hair
    ssim = similarity(after, expected)
    coverage = [_hair(image[below_bar]).mean() for image in (after, expected)]
    assert coverage[0] == pytest.approx(coverage[1], rel=0.03)
    assert similarity(before, render(first, window_size=VIEW_SIZE, lod="auto")) > 0.9
    assert similarity(before, expected) < ssim - 0.05  # the comparison tells grooms apart

    # a drag on the view turns the camera on the server (centrelines while it moves)
    view = browser.find_element(By.CSS_SELECTOR, "#hair-view img")
    ActionChains(browser).move_to_element(view).click_and_hold().move_by_offset(120, 0) \
        .move_by_offset(120, 0).release().perform()

    def turned(image):  # another view, drawn with the full mesh again (lines cover far less)
        return (image is not None and similarity(image, after) < 0.8
                and _hair(image[below_bar]).mean() > 0.6 * coverage[0])

    _wait(lambda: (lambda image: image if turned(image) else None)(_view_image(browser)), 30,
          "the turned picture")


#: Stamps every new picture of the view (the remote view streams the server's renders as the
#: ``src`` of its image) into ``window.hairFrames``.
FRAME_OBSERVER = """
window.hairFrames = [];
new MutationObserver(() => window.hairFrames.push(performance.now()))
    .observe(document.querySelector('#hair-view img'),
             {attributes: true, attributeFilter: ['src']});
"""


def test_the_page_streams_pictures_while_the_camera_turns(server, browser):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    from hairvtk.view.web import VIEW_SIZE
    from hairvtk.view.web_pictures import MOVING_RATIO

    browser.get(server.url)
    _settled_image(browser)
    browser.execute_script(FRAME_OBSERVER)
    view = browser.find_element(By.CSS_SELECTOR, "#hair-view img")
    chain = ActionChains(browser, duration=20).move_to_element(view).click_and_hold()
    for _ in range(100):
        chain = chain.move_by_offset(3, 0)
    chain.perform()  # the button still down
    during = len(browser.execute_script("return window.hairFrames"))
    natural = ("const i = document.querySelector('#hair-view img'); "
               "return [i.naturalWidth, i.naturalHeight];")
    moving_size = browser.execute_script(natural)
    ActionChains(browser).release().perform()
    # before: none until the release (the server drew each step unseen, and trame-vtk sent a
    # picture only when the render window's modified time moved)
    assert during >= 3, during
    # the drag went through orbit.js (its own element over the view), at MOVING_RATIO, and
    # the still picture after the release is full size again
    orbit = "return document.querySelector('#hair-orbit').dataset.hairOrbit"
    assert browser.execute_script(orbit) == "on"
    # and the pictures came as ArrayBuffers, not Blobs (orbit.js switched trame's socket)
    socket_kind = "return document.documentElement.dataset.hairSocket"
    assert browser.execute_script(socket_kind) == "arraybuffer"
    assert moving_size == [round(MOVING_RATIO * n) for n in VIEW_SIZE], moving_size
    _wait(lambda: browser.execute_script(natural) == list(VIEW_SIZE) or None, 30,
          "the full-size still picture after the release")


def test_the_wheel_zooms_through_the_element_over_the_view(server, browser):
    """orbit.js's element takes the drags and hands wheel events on to vtk.js's view."""
    from selenium.webdriver.common.by import By

    browser.get(server.url)
    before = _settled_image(browser)
    box = browser.find_element(By.CSS_SELECTOR, "#hair-orbit").rect
    for _ in range(3):  # towards the hair: it covers more of the view
        browser.execute_cdp_cmd("Input.dispatchMouseEvent", {
            "type": "mouseWheel", "x": box["x"] + box["width"] / 2,
            "y": box["y"] + box["height"] / 2, "deltaX": 0, "deltaY": -120})
    after = _settled_image(browser, unlike=before)
    assert _hair(after).mean() > 1.1 * _hair(before).mean()


def test_a_bad_value_from_the_page_is_shown_and_the_server_keeps_serving(server, browser):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    if browser.current_url != server.url:
        browser.get(server.url)
    field = _wait(lambda: browser.find_elements(By.CSS_SELECTOR, "#text-color"), 30, "the page")[0]
    field.clear()
    field.send_keys("plaid", Keys.ENTER)
    error = _wait(lambda: (lambda e: e if e.is_displayed() and e.text else None)(
        browser.find_element(By.ID, "hair-error")), 20, "the error line")
    assert "color must be a colour" in error.text and "plaid" in error.text
    field.clear()
    field.send_keys("#d8b070", Keys.ENTER)
    _wait(lambda: not browser.find_element(By.ID, "hair-error").is_displayed(), 20,
          "the error to clear")
    assert server.process.poll() is None


@pytest.mark.subprocess
def test_the_page_for_a_hair_file_has_the_modifier_sliders_and_cuts_at_once(tmp_path, browser):
    """``hairvtk serve FILE``: the page of a loaded groom, clumped, curled and cut on the page."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    from hairvtk import grow
    from hairvtk.io import export

    path = tmp_path / "small.hair"
    export(grow(SMALL), path)
    server = Server(tmp_path, None, path=path)
    try:
        browser.get(server.url)
        status = _wait(lambda: browser.find_elements(By.ID, "hair-status"), 30, "the page")[0]
        assert status.text.startswith("200 strands")
        assert not browser.find_elements(By.ID, "slider-parts")  # not regrown: no paper sliders
        assert not browser.find_elements(By.ID, "switch-combed")
        before = _settled_image(browser)
        label = browser.find_element(By.ID, "slider-modifier_2_fraction")  # cut
        thumb = label.find_element(By.XPATH, "./ancestor::div[contains(@class,'v-slider')][1]"
                                             "//div[contains(@class,'v-slider-thumb')]")
        ActionChains(browser).click_and_hold(thumb).move_by_offset(-150, 0).release().perform()
        value = float(thumb.get_attribute("aria-valuenow"))
        assert value < 0.6, value
        # each label shows its value to three significant digits, not the raw float (the curl's
        # frequency is turns over the groom's median length, 0.0163779... for Figure 13)
        shown = {e.get_attribute("id"): e.text
                 for e in browser.find_elements(By.CSS_SELECTOR, "label[id^='slider-modifier_']")}
        numbers = {name: text.split()[-1] for name, text in shown.items()}
        assert len(numbers) >= 5 and all(
            len(n.replace(".", "").replace("-", "").lstrip("0")) <= 3
            for n in numbers.values()), shown
        assert float(numbers["slider-modifier_2_fraction"]) == float(f"{value:.3g}"), (
            numbers, value)
        after = _settled_image(browser, unlike=before)
        assert _hair(after).mean() < _hair(before).mean()  # shorter hair, less of it
        assert browser.find_element(By.ID, "hair-status").text.startswith("200 strands")
        # the thumb's label to three significant digits too: a step (a hundredth of the
        # range) off the top lands on four (0.9905)
        browser.execute_script("arguments[0].focus();", thumb)
        thumb.send_keys(Keys.END, Keys.ARROW_LEFT)
        raw = float(thumb.get_attribute("aria-valuenow"))
        assert len(f"{raw:g}".replace(".", "").lstrip("0")) > 3, raw
        bubble = _wait(lambda: thumb.find_elements(By.CSS_SELECTOR, ".v-slider-thumb__label"), 10,
                       "the thumb's label")[0]
        assert bubble.get_attribute("textContent").strip() == f"{float(f'{raw:.3g}'):g}", raw
        assert server.process.poll() is None
    finally:
        assert server.stop() == 0


def test_the_server_stops_cleanly_on_sigterm(tmp_path):
    server = Server(tmp_path, SMALL.replace(clusters=2))
    assert "127.0.0.1" in server.url
    assert server.stop() == 0
    assert any("stopped" in line for line in server.lines), server.lines


# ------------------------------------------------------------------ who may drive the page


def _ask(port, path, *, origin=None, cookie=None, host=None, websocket=False):
    """One GET of ``path`` (with ``websocket``, a websocket's opening handshake, as a browser
    sends it); ``(status, headers, body)`` of the answer."""
    import base64
    import http.client

    headers = {}
    if websocket:
        headers.update({"Upgrade": "websocket", "Connection": "Upgrade",
                        "Sec-WebSocket-Key": base64.b64encode(os.urandom(16)).decode(),
                        "Sec-WebSocket-Version": "13"})
    for name, value in (("Origin", origin), ("Cookie", cookie), ("Host", host)):
        if value is not None:
            headers[name] = value
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    try:
        connection.request("GET", path, headers=headers)
        answer = connection.getresponse()
        return answer.status, answer.headers, answer.read().decode("utf-8", "replace")
    finally:
        connection.close()


def _cookie(server, token=None):
    return f"hairvtk-token-{server.port}={server.token if token is None else token}"


def test_a_foreign_origin_is_refused(server):
    """Cross-site websocket hijacking: a page of another origin, holding the token, is refused."""
    port, token = server.port, server.token
    own = f"http://127.0.0.1:{port}"
    for origin in ("http://evil.example", f"http://127.0.0.1:{_free_port()}",
                   f"http://localhost:{port}", f"https://127.0.0.1:{port}", "null"):
        for path, cookie, websocket in ((f"/ws?token={token}", None, True),
                                        ("/ws", _cookie(server), True),
                                        ("/index.html", _cookie(server), False),
                                        (f"/?token={token}", None, False)):
            status, _, body = _ask(port, path, origin=origin, cookie=cookie, websocket=websocket)
            assert status == 403, (origin, path, status)
            assert body.count("\n") <= 1 and f"Origin {origin!r}" in body and own in body, body
    # the page's own origin, with the token, is let through
    assert _ask(port, "/ws", origin=own, cookie=_cookie(server), websocket=True)[0] == 101
    assert _ask(port, "/index.html", origin=own, cookie=_cookie(server))[0] == 200


def test_a_missing_or_wrong_token_is_refused(server):
    """The page, its files and the websocket, with no token, a wrong one or a wrong cookie."""
    port, own = server.port, f"http://127.0.0.1:{server.port}"
    wrong = "0" * len(server.token)
    asks = [(path, cookie, websocket)
            for path, websocket in (("/", False), ("/index.html", False), ("/ws", True))
            for cookie in (None, _cookie(server, wrong), _cookie(server, ""))]
    asks += [(f"{path}?token={token}", None, websocket)
             for path, websocket in (("/", False), ("/index.html", False), ("/ws", True))
             for token in (wrong, "", server.token[:-1], server.token + "0")]
    for path, cookie, websocket in asks:
        status, _, body = _ask(port, path, origin=own, cookie=cookie, websocket=websocket)
        assert status == 403, (path, cookie, status)
        assert body.count("\n") <= 1 and "token" in body and server.token not in body, body


def test_the_token_in_the_url_opens_the_page_and_is_kept_in_a_cookie(server):
    from http.cookies import SimpleCookie

    port, token = server.port, server.token
    assert len(token) >= 32 and server.url == f"http://127.0.0.1:{port}/?token={token}"
    status, headers, _ = _ask(port, f"/?token={token}")
    assert status == 302 and headers["Location"] == "/"  # the token leaves the address bar
    morsel = SimpleCookie(headers["Set-Cookie"])[f"hairvtk-token-{port}"]
    assert morsel.value == token and morsel["httponly"] and morsel["path"] == "/"
    assert morsel["samesite"] == "Strict"
    status, headers, _ = _ask(port, f"/index.html?token={token}&ui=main")
    assert status == 302 and headers["Location"] == "/index.html?ui=main"
    status, _, body = _ask(port, "/index.html", cookie=_cookie(server))
    assert status == 200 and "<html" in body.lower()
    # the websocket: with the cookie (the page's), or the token in its URL (another client)
    assert _ask(port, "/ws", cookie=_cookie(server), websocket=True,
                origin=f"http://127.0.0.1:{port}")[0] == 101
    assert _ask(port, f"/ws?token={token}", websocket=True)[0] == 101


def test_the_guard_on_an_aiohttp_application():
    """``web_access.guard`` in the process (the quick set): the same checks as the server's."""
    import asyncio

    from aiohttp import DummyCookieJar, web
    from aiohttp.test_utils import TestClient, TestServer

    from hairvtk.view.web_access import cookie_name, guard, make_token

    token = make_token()
    assert len(token) == 48 and token != make_token()

    async def page(request):
        return web.Response(text="<html>the page</html>", content_type="text/html")

    async def socket(request):
        ws = web.WebSocketResponse()
        await ws.prepare(request)
        await ws.close()
        return ws

    async def asks(token):
        app = web.Application()
        app.router.add_get("/", page)
        app.router.add_get("/ws", socket)
        port = _free_port()
        app.middlewares.append(guard(token=token, host="127.0.0.1", port=port))
        async with TestClient(TestServer(app, host="127.0.0.1", port=port),
                              cookie_jar=DummyCookieJar()) as client:  # only the cookies given
            own, name = f"http://127.0.0.1:{client.port}", cookie_name(client.port)
            upgrade = {"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version":
                       "13", "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}

            async def status(path, **headers):
                async with client.get(path, headers=headers, allow_redirects=False) as answer:
                    text = await answer.text()
                    assert answer.status != 403 or text.count("\n") == 1, text
                    return answer.status

            found = [await status("/", Origin=own), await status("/ws", Origin=own, **upgrade),
                     await status("/ws", Origin="http://evil.example", **upgrade),
                     await status("/", Host=f"evil.example:{client.port}",
                                  Origin=f"http://evil.example:{client.port}")]
            if token is None:
                return found
            found += [await status(f"/?token={token}", Origin=own),
                      await status("/", Cookie=f"{name}={token}"),
                      await status("/ws", Cookie=f"{name}={token}", Origin=own, **upgrade),
                      await status(f"/ws?token={token}", **upgrade),
                      await status("/ws", Cookie=f"{name}={token}", Origin="http://evil.example",
                                   **upgrade),
                      await status(f"/?token={token[::-1]}"), await status("/", Cookie=f"{name}=x")]
            return found

    assert asyncio.run(asks(token)) == [403, 403, 403, 403, 302, 200, 101, 101, 403, 403, 403]
    assert asyncio.run(asks(None)) == [200, 101, 403, 403]  # --no-token: Origin and Host only


def test_no_token_is_refused_off_loopback(capsys):
    from hairvtk.cli import main
    from hairvtk.view.web import check_address

    for host in ("0.0.0.0", "::", "192.168.1.5", "example.org"):
        capsys.readouterr()
        assert main(["serve", "--no-token", "--host", host, "--port", "8080"]) == 2
        error = capsys.readouterr().err.strip()
        assert "\n" not in error and "--no-token" in error and repr(host) in error, error
        with pytest.raises(ValueError, match="--no-token"):
            check_address(host, 8080, token=False)
    for host in ("127.0.0.1", "127.0.0.2", "::1", "localhost"):
        assert check_address(host, 8080, token=False) == (host, 8080)


def test_without_a_token_a_loopback_server_still_checks_origin_and_host(tmp_path):
    """``--no-token`` on 127.0.0.1: no token asked, but a foreign Origin and a Host that is
    not this machine's loopback name (DNS rebinding) are refused."""
    server = Server(tmp_path, SMALL.replace(clusters=2), options=["--no-token"])
    try:
        port, own = server.port, f"http://127.0.0.1:{server.port}"
        assert server.token is None and server.url == f"{own}/"
        assert _ask(server.port, "/")[0] == 302
        assert _ask(port, "/index.html", origin=own)[0] == 200
        assert _ask(port, "/ws", origin=own, websocket=True)[0] == 101
        assert _ask(port, "/ws", origin="http://evil.example", websocket=True)[0] == 403
        # evil.example made to resolve to 127.0.0.1: the origin matches the Host it sends
        rebound = f"evil.example:{port}"
        status, _, body = _ask(port, "/ws", origin=f"http://{rebound}", host=rebound,
                               websocket=True)
        assert status == 403 and repr(rebound) in body, body
        assert _ask(port, "/index.html", host=f"localhost:{port}")[0] == 200
    finally:
        assert server.stop() == 0


#: A page of another origin that opens the hairvtk page's websocket (``{url}``) and writes
#: what happened in its title.
FOREIGN_PAGE = """<!doctype html><title>waiting</title><script>
const ws = new WebSocket("{url}");
ws.onopen = () => {{ document.title = "open"; ws.close(); }};
ws.onclose = (e) => {{ if (document.title !== "open") document.title = "refused " + e.code; }};
</script>"""


def test_the_page_needs_its_token_in_chromium(server, browser):
    """The bare address is refused; the printed URL opens the page, which then reloads and
    opens at the bare address (the cookie); a page of another origin cannot open its socket."""
    import http.server

    from selenium.webdriver.common.by import By

    bare = f"http://127.0.0.1:{server.port}/"
    browser.execute_cdp_cmd("Network.clearBrowserCookies", {})
    browser.get(bare)
    assert "token" in browser.find_element(By.TAG_NAME, "body").text
    assert not browser.find_elements(By.ID, "hair-status")
    for url in (server.url, None, bare):  # the printed URL, a reload, the bare address
        if url is None:
            browser.refresh()
        else:
            browser.get(url)
        _wait(lambda: browser.find_elements(By.ID, "hair-status"), 30, f"the page at {url}")
        assert "token" not in browser.current_url
    socket_url = f"ws://127.0.0.1:{server.port}/ws"
    opened = browser.execute_async_script(
        "const ws = new WebSocket(arguments[0]), done = arguments[1];"
        "ws.onopen = () => { ws.close(); done('open'); }; ws.onclose = () => done('closed');",
        socket_url)
    assert opened == "open"  # the page's own origin may: the check below can fail

    page = FOREIGN_PAGE.format(url=socket_url).encode()

    class Foreign(http.server.BaseHTTPRequestHandler):
        def do_GET(self):
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.end_headers()
            self.wfile.write(page)

        def log_message(self, *_):
            pass

    # another port of this machine: the same site, so chromium sends the page's cookie along
    foreign = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Foreign)
    threading.Thread(target=foreign.serve_forever, daemon=True).start()
    try:
        browser.get(f"http://127.0.0.1:{foreign.server_address[1]}/")
        title = _wait(lambda: browser.title if browser.title != "waiting" else None, 20,
                      "the foreign page's socket")
        assert title.startswith("refused"), title
    finally:
        foreign.shutdown()
        foreign.server_close()
