"""Progress bars on long work, as a terminal shows them: each command run under a pseudo-terminal.

The pty is given a size (100 columns, 30 rows) as a terminal has one: with none (0
columns, what a bare ``pty.openpty()`` or ``script`` gives) tqdm prints an empty bar.
"""

import fcntl
import json
import os
import pty
import re
import select
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import pytest

HAIRVTK = Path(sys.executable).with_name("hairvtk")
COLUMNS, ROWS = 100, 30
TINY = ["--clusters", "2", "--strands-per-cluster", "2", "--parts", "4"]


def run_in_pty(argv, cwd, timeout=300.0):
    """``hairvtk argv`` with stdin, stdout and stderr on a pty of :data:`COLUMNS` x
    :data:`ROWS`; its exit status and everything it wrote to the terminal."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", ROWS, COLUMNS, 0, 0))
    process = subprocess.Popen([str(HAIRVTK), *argv], stdin=slave, stdout=slave, stderr=slave,
                               cwd=cwd, close_fds=True)
    os.close(slave)
    output = bytearray()
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 1.0)
            if not ready:
                if process.poll() is not None:
                    break
                continue
            try:
                chunk = os.read(master, 65536)
            except OSError:  # EIO: the child closed the terminal
                break
            if not chunk:
                break
            output += chunk
        process.wait(timeout=max(1.0, deadline - time.monotonic()))
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        os.close(master)
    return process.returncode, output.decode("utf-8", "replace")


def bars(text, description):
    """Every state of the tqdm bar ``description`` drawn (between carriage returns)."""
    pattern = re.compile(re.escape(description) + r":\s+(\d+)%\|([^|]*)\|")
    return [(int(m.group(1)), m.group(2), m.group(0)) for m in pattern.finditer(text)]


def assert_a_bar(text, description, *, done=True):
    states = bars(text, description)
    assert states, f"no {description!r} bar in {text[-800:]!r}"
    filled = [bar for percent, bar, _ in states if percent > 0]
    assert filled and all("█" in bar for bar in filled), states  # a bar, not an empty frame
    if done:
        assert states[-1][0] == 100
    # drawn to the terminal's width, as tqdm reads it from the pty
    lines = [line for line in re.split(r"[\r\n]", text) if line.startswith(description)]
    assert lines and max(len(line) for line in lines) <= COLUMNS
    assert max(len(line) for line in lines) >= COLUMNS - 5


def test_simulate_shows_its_bars(tmp_path):
    status, text = run_in_pty(["simulate", "none", *TINY, "--seconds", "0.5", "--window-size",
                               "64", "48", "-o", "hair.gif"], tmp_path)
    assert status == 0, text
    assert_a_bar(text, "simulating")
    assert_a_bar(text, "rendering")  # the video's frames
    assert (tmp_path / "hair.gif").is_file()


def test_frames_on_dask_show_their_bar(tmp_path):
    status, text = run_in_pty(["simulate", "none", *TINY, "--seconds", "0.2", "--window-size",
                               "64", "48", "--workers", "1", "-o", "frames/"], tmp_path)
    assert status == 0, text
    assert_a_bar(text, "frames")
    assert re.search(r"done=\d+, failed=0, left=0", text), text[-600:]
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) >= 2


def test_mitsuba_render_shows_its_bar(tmp_path):
    pytest.importorskip("mitsuba")
    status, text = run_in_pty(["render", "--engine", "mitsuba", "--variant", "scalar_rgb",
                               "--spp", "32", "--preset", "none", *TINY, "--window-size", "64",
                               "48", "-o", "hair.png"], tmp_path)
    assert status == 0, text
    # its bar is wiped when the picture is done (leave=False): seen while it draws
    assert_a_bar(text, "mitsuba scalar_rgb", done=False)
    assert text.rstrip().endswith("mitsuba 32 spp)")
    assert (tmp_path / "hair.png").is_file()


def test_sweep_shows_its_bar(tmp_path):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"params": {"clusters": 2, "strands_per_cluster": 2, "parts": 3},
                                "seeds": [1, 2, 3]}))
    status, text = run_in_pty(["sweep", str(spec), "--outdir", "out", "--workers", "1"],
                              tmp_path)
    assert status == 0, text
    assert_a_bar(text, "grooms")
    assert "3 rows (3 ok, 0 failed)" in text
