"""The web page against the window: frames per second as the camera turns, a change's latency.

    python scripts/bench_web.py [--seconds 3] [--rounds 3] [--file FILE] [--json out.json]

``hairvtk serve`` (Figure 13, or ``--file``) runs in a subprocess and Debian's
chromium opens the page headless (selenium and ``/usr/bin/chromedriver``).
A ``MutationObserver`` in the page stamps every new picture of the view (the
``src`` of ``#hair-view img``: trame-vtk's remote view streams the server's
renders as images). The camera is turned by a real mouse drag on the view
(chromium's own mouse events through the DevTools protocol, on a connection of the
script's own that does not wait for answers: a move of 3 pixels every 15 ms, as xdotool
drags the window, for ``--seconds``); the
page's frame rate is the pictures that arrived during the drag over its
length. A change is a slider set to a value (by its thumb's arrow keys) and
released (its thumb pressed and let go), the same six
releases ``bench_window.py`` makes in the window (strands per cluster, length
and rest angle ranges for grown hair; cut fraction and clump tightness for a
file): the time from the release, as the page gets it, to the first new
picture, and to the last one (the full level of detail) once the page's status
says it is drawn and no picture has come for 0.5 s.

Side by side: the window (``scripts/bench_window.py``) on the same groom at
the page's view size, :data:`hairvtk.view.web.VIEW_SIZE`, in a process of its
own under Xvfb. Both share two cores with whatever else runs (the load
average is printed with the numbers), and these machines are faster some
minutes than others: the page and the window are measured in turn,
``--rounds`` times, and the medians and the median of each round's ratio are
shown.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from urllib.parse import urlsplit

ROOT = Path(__file__).resolve().parent
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
#: Stamps each new picture of the view (performance.now(), ms) into window.hairFrames, each
#: mouse release as the page gets it (before its own handlers) into window.hairReleases, and
#: each status line the page shows, with its time, into window.hairStatus.
OBSERVER = """
window.hairFrames = [];
window.hairReleases = [];
window.hairStatus = [];
const img = document.querySelector('#hair-view img');
new MutationObserver(() => window.hairFrames.push(performance.now()))
    .observe(img, {attributes: true, attributeFilter: ['src']});
document.addEventListener('pointerup', () => window.hairReleases.push(performance.now()),
                          {capture: true});
const status = document.querySelector('#hair-status');
new MutationObserver(() => window.hairStatus.push([performance.now(), status.textContent]))
    .observe(status, {childList: true, characterData: true, subtree: true});
"""


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def start_server(source):
    """``hairvtk serve SOURCE`` on a free port; ``(process, url)`` once it is listening."""
    port = _free_port()
    process = subprocess.Popen([sys.executable, "-m", "hairvtk", "serve", str(source), "--port",
                                str(port)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    ready, urls = threading.Event(), []

    def read():
        for line in process.stdout:
            if "http://" in line:
                urls.append(re.search(r"http://\S+", line).group(0))  # with the page's token
                ready.set()

    threading.Thread(target=read, daemon=True).start()
    if not ready.wait(120):
        process.kill()
        raise RuntimeError(f"hairvtk serve did not start: {process.stderr.read()}")
    return process, urls[0]


def stop_server(process):
    process.send_signal(signal.SIGTERM)
    try:
        process.wait(15)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait(5)


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1000", "--force-device-scale-factor=1"):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(60)
    driver.set_script_timeout(60)
    return driver


def _frames(driver):
    return driver.execute_script("return window.hairFrames.slice();")


def _now(driver):
    return driver.execute_script("return performance.now();")


def _quiet(driver, since, gap=1.5, limit=120.0, *, first=False):
    """The page's frames after ``since`` (ms), once none has come for ``gap`` seconds (with
    ``first``, after at least one came)."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        frames = [t for t in _frames(driver) if t > since]
        if (frames or not first) and _now(driver) - max(frames, default=since) > gap * 1000:
            return frames
        time.sleep(0.1)
    raise RuntimeError("the page's pictures did not settle")


def _refined(driver, since, limit=120.0):
    """Wait until the page's status, after ``since`` (ms), has said that the still level of
    detail was next and then no longer does (the page sends it after that picture), as
    ``bench_window.py`` waits for the window's refinement."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        shown = [text for t, text in driver.execute_script("return window.hairStatus;")
                 if t > since]
        waiting = next((i for i, text in enumerate(shown) if "next" in text), None)
        if waiting is not None and any("next" not in text for text in shown[waiting:]):
            return
        time.sleep(0.05)
    raise RuntimeError("the page's still level of detail did not come")


def _cpu_seconds(match) -> float:
    """CPU seconds used so far by the processes whose command line contains ``match``."""
    total, tick = 0.0, os.sysconf("SC_CLK_TCK")
    for entry in Path("/proc").iterdir():
        try:
            command = (entry / "cmdline").read_bytes().replace(b"\0", b" ")
            if match in command.decode(errors="replace"):
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
                total += (int(fields[11]) + int(fields[12])) / tick  # utime, stime
        except (OSError, ValueError, IndexError):
            continue
    return total


class DevTools:
    """Chromium's DevTools protocol on a connection of our own, calls sent without waiting.

    selenium's ``execute_cdp_cmd`` waits for each answer (about 18 ms a call here), which
    would cap a drag at 55-60 moves a second; this sends each move on time, as xdotool
    does for the window, and reads the answers on the side.
    """

    def __init__(self, driver):
        import asyncio
        import urllib.request

        address = driver.capabilities["goog:chromeOptions"]["debuggerAddress"]
        with urllib.request.urlopen(f"http://{address}/json") as reply:
            targets = json.load(reply)
        url = next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()
        self.ws = self._run(self._connect(url))
        self.count = 0

    async def _connect(self, url):
        import aiohttp

        self.session = aiohttp.ClientSession()
        ws = await self.session.ws_connect(url, max_msg_size=0)
        self.loop.create_task(self._drain(ws))
        return ws

    async def _drain(self, ws):
        async for _ in ws:  # the answers, unread
            pass

    def _run(self, coroutine):
        import asyncio

        return asyncio.run_coroutine_threadsafe(coroutine, self.loop).result(30)

    def send(self, method, params):
        self.count += 1
        message = json.dumps({"id": self.count, "method": method, "params": params})
        self._run(self.ws.send_str(message))  # sent, not answered

    def close(self):
        self._run(self.ws.close())
        self._run(self.session.close())
        self.loop.call_soon_threadsafe(self.loop.stop)


def drag(driver, seconds, *, step_ms=15, server=None):
    """Turn the camera by a mouse drag on the view; frames per second while it moved.

    The drag is real input, as xdotool's is for the window: chromium's own mouse events
    (``Input.dispatchMouseEvent`` of the DevTools protocol, on a connection of our own that
    does not wait for answers), a move of 3 pixels every ``step_ms``, the rate
    ``bench_window.py`` drags the window at.
    """
    from selenium.webdriver.common.by import By

    view = driver.find_element(By.CSS_SELECTOR, "#hair-view img")
    box = view.rect
    x, y = box["x"] + 0.65 * box["width"], box["y"] + 0.5 * box["height"]
    tools = DevTools(driver)

    def mouse(kind, x, **extra):
        tools.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left",
                                                **extra})

    try:
        mouse("mouseMoved", x, buttons=0)
        cpu = {what: _cpu_seconds(what) for what in ("chromium", server or "hairvtk serve")}
        start = _now(driver)
        mouse("mousePressed", x, buttons=1, clickCount=1)
        moves, began = 0, time.monotonic()
        while time.monotonic() < began + seconds:
            x += 3 if moves % 200 < 100 else -3
            mouse("mouseMoved", x, buttons=1)
            moves += 1
            time.sleep(max(0.0, began + moves * step_ms / 1000 - time.monotonic()))
        mouse("mouseReleased", x, buttons=0, clickCount=1)
        end = _now(driver)
    finally:
        tools.close()
    cpu = {what: _cpu_seconds(what) - used for what, used in cpu.items()}
    moving = [t for t in _frames(driver) if start < t <= end]
    after = _quiet(driver, end)
    frames = max(1, len(moving))
    return {"moving_fps": len(moving) / ((end - start) / 1000), "moving_frames": len(moving),
            "moving_seconds": (end - start) / 1000, "moves": moves,
            "server_cpu_per_frame_s": cpu[server or "hairvtk serve"] / frames,
            "browser_cpu_per_frame_s": cpu["chromium"] / frames,
            "release_to_still_s": (max(after) - end) / 1000 if after else None}


def page_changes(grown: bool):
    """The window's slider releases (``bench_window.py``'s ``CHANGES`` or ``FILE_CHANGES``),
    as ``(slider id, value)`` of the page."""
    import bench_window

    if grown:
        return [(f"slider-{name}", value) for name, value in bench_window.CHANGES]
    # the window's "3. cut fraction" is the page's modifier_2_fraction
    return [(f"slider-modifier_{int(title.split('.')[0]) - 1}_{title.split()[-1]}", value)
            for title, value in bench_window.FILE_CHANGES]


def change(driver, slider_id, value):
    """Set a slider to ``value`` and release it; seconds to the first and the last new picture.

    The value is set exactly with the thumb's arrow keys (which only move it: the page
    regrows on a release), then the thumb is pressed and released where it sits, as a drag
    ends (a drag by pixels landed a few steps off). The time runs from the release as the
    page gets it (its ``pointerup``, before the slider's own handler), as ``bench_window.py``'s
    runs from the slider's event in the window: not from the DevTools call that makes it,
    which goes through chromedriver and took another 2-6 ms.
    """
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    label = driver.find_element(By.ID, slider_id)
    slider = label.find_element(By.XPATH, "./ancestor::div[contains(@class,'v-slider')][1]")
    thumb = slider.find_element(By.CSS_SELECTOR, ".v-slider-thumb")
    driver.execute_script("arguments[0].focus();", thumb)
    for _ in range(1000):  # an arrow key moves the thumb one step
        now = float(thumb.get_attribute("aria-valuenow"))
        if abs(now - value) < 1e-9:
            break
        toward, back = (Keys.ARROW_RIGHT, Keys.ARROW_LEFT) if value > now else \
            (Keys.ARROW_LEFT, Keys.ARROW_RIGHT)
        thumb.send_keys(toward)
        moved = float(thumb.get_attribute("aria-valuenow"))
        if abs(moved - now) < 1e-9:
            raise RuntimeError(f"{slider_id}: the arrow keys cannot reach {value} from {now}")
        if (moved - value) * (now - value) <= 0:
            # on it, or past it: ``value`` lies between two steps (a modifier's slider has
            # 100 steps over its range), and the nearer one, a fraction of a step off, is kept
            if abs(now - value) < abs(moved - value):
                thumb.send_keys(back)
            break
    target = float(thumb.get_attribute("aria-valuenow"))
    time.sleep(0.5)  # the thumb slides to its new place
    at = thumb.rect
    x, y = at["x"] + at["width"] / 2, at["y"] + at["height"] / 2

    def mouse(kind, **extra):
        driver.execute_cdp_cmd("Input.dispatchMouseEvent",
                               {"type": kind, "x": x, "y": y, "button": "left", **extra})

    mouse("mouseMoved", buttons=0)
    mouse("mousePressed", buttons=1, clickCount=1)
    sent = _now(driver)
    mouse("mouseReleased", buttons=0, clickCount=1)
    _refined(driver, sent)
    frames = _quiet(driver, sent, gap=0.5, first=True)
    # from the release as the page got it, as the window's time runs from its slider's event
    start = max(t for t in driver.execute_script("return window.hairReleases;") if t > sent)
    if not frames:
        raise RuntimeError(f"no new picture after {slider_id} was released")
    reached = float(thumb.get_attribute("aria-valuenow"))
    if abs(reached - target) > 1e-9:
        raise RuntimeError(f"{slider_id} went to {reached}, not {target}")
    return (min(frames) - start) / 1000, (max(frames) - start) / 1000


def measure_page(source, seconds, changes):
    from selenium.webdriver.common.by import By

    process, url = start_server(source)
    driver = browser()
    try:
        driver.get(url)
        deadline = time.monotonic() + 60
        while not driver.find_elements(By.CSS_SELECTOR, "#hair-view img"):
            if time.monotonic() > deadline:
                raise RuntimeError("the page showed no view")
            time.sleep(0.2)
        time.sleep(2.0)  # the first picture, shaders compiled
        driver.execute_script(OBSERVER)
        _quiet(driver, 0.0)
        row = drag(driver, seconds, server=f"--port {urlsplit(url).port}")
        shown, detailed = [], []
        for slider_id, value in changes:
            first, last = change(driver, slider_id, value)
            shown.append(first)
            detailed.append(last)
        row.update(shown_s=sorted(shown)[len(shown) // 2], shown_max_s=max(shown), shown=shown,
                   detailed=detailed,
                   detail_s=sorted(detailed)[len(detailed) // 2], runs=len(shown))
        return row
    finally:
        driver.quit()
        stop_server(process)


def measure_window(source, seconds, size):
    """``bench_window.py`` on the same groom at ``size`` (its own process, under Xvfb)."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "window.json"
        command = [sys.executable, str(ROOT / "bench_window.py"), "--seconds", str(seconds),
                   "--json", str(out), "--size", str(size[0]), str(size[1])]
        if source != "fig13":
            command += ["--file", str(source)]
        subprocess.run(command, check=True, timeout=900, stdout=subprocess.DEVNULL)
        return json.loads(out.read_text())["window"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="length of the drag")
    parser.add_argument("--rounds", type=int, default=3,
                        help="page and window measured in turn this many times (medians shown)")
    parser.add_argument("--file", default=None, help="serve this hair file (default: Figure 13)")
    parser.add_argument("--json", default=None, help="also write the results there")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error(f"--rounds must be at least 1, got {args.rounds}")
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.path.exists(path):
            raise SystemExit(f"bench_web: {path} is missing (Debian's chromium and "
                             f"chromium-driver: 'scripts/bootstrap.sh test')")
    from hairvtk.view.web import VIEW_SIZE

    source = args.file or "fig13"
    changes = page_changes(grown=args.file is None)  # the same releases as the window's
    load_before = os.getloadavg()[0]
    rounds = []
    for number in range(args.rounds):  # in turn: a slower minute slows both
        page = measure_page(source, args.seconds, changes)
        window = measure_window(source, args.seconds, VIEW_SIZE)
        rounds.append({"page": page, "window": window})
        print(f"round {number + 1}: page {page['moving_fps']:.1f} / window "
              f"{window['moving_fps']:.1f} pictures a second; a change's first picture "
              f"{page['shown_s']:.2f} / {window['shown_s']:.2f} s, its full look "
              f"{page['detail_s']:.2f} / {window['detail_s']:.2f} s", flush=True)
    keys = {"page": ("moving_fps", "server_cpu_per_frame_s", "browser_cpu_per_frame_s",
                     "shown_s", "detail_s"),
            "window": ("moving_fps", "moving_cpu_per_frame_s", "shown_s", "detail_s")}
    median = {side: {key: statistics.median([r[side][key] for r in rounds]) for key in names}
              for side, names in keys.items()}
    ratio = {key: statistics.median([r["page"][key] / r["window"][key] for r in rounds])
             for key in ("moving_fps", "shown_s", "detail_s")}
    result = {"source": source, "size": list(VIEW_SIZE), "rounds": rounds, "median": median,
              "page_over_window": ratio, "load_average_before": load_before,
              "load_average_after": os.getloadavg()[0]}
    page, window = median["page"], median["window"]
    lines = [f"{'Figure 13' if source == 'fig13' else Path(source).name} at {VIEW_SIZE[0]} x "
             f"{VIEW_SIZE[1]}, the page in headless chromium against the window under Xvfb, "
             f"medians of {args.rounds} rounds measured in turn (load average "
             f"{load_before:.1f} before, {result['load_average_after']:.1f} after):",
             "",
             "| | frames/s while the camera turns | CPU s per moving frame | new hair shown "
             "after a release | full detail after a release |",
             "|---|---:|---:|---:|---:|",
             f"| page (`hairvtk serve`) | {page['moving_fps']:.1f} | "
             f"{page['server_cpu_per_frame_s']:.3f} server + "
             f"{page['browser_cpu_per_frame_s']:.3f} chromium | {page['shown_s']:.2f} s | "
             f"{page['detail_s']:.2f} s |",
             f"| window (`hairvtk show`) | {window['moving_fps']:.1f} | "
             f"{window['moving_cpu_per_frame_s']:.3f} | {window['shown_s']:.2f} s | "
             f"{window['detail_s']:.2f} s |",
             f"| page / window (median of the rounds' ratios) | {ratio['moving_fps']:.2f} | | "
             f"{ratio['shown_s']:.2f} | {ratio['detail_s']:.2f} |"]
    result["markdown"] = lines
    print("\n".join(lines))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
