"""Shared fixtures: small grooms, and off-screen VTK through EGL.

``VTK_DEFAULT_OPENGL_WINDOW`` is not set here: hairvtk.view sets it while it
creates an off-screen plotter, and the interactive-window tests need it unset.
"""

import numpy as np
import pytest

from hairvtk import HairParams, grow


SMALL = dict(clusters=4, strands_per_cluster=5, parts=4)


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
    none, except under CI (``CI=true``), where a missing Xvfb fails the test (issue 11)."""
    import os

    name = os.environ.get("DISPLAY")
    if not name:
        reason = ("DISPLAY is not set: the window tests need Xvfb (Debian package 'xvfb', "
                  "installed by 'scripts/bootstrap.sh test'), which pytest-xvfb starts")
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"{reason}; under CI this is a broken install, not a skip")
        pytest.skip(reason)
    return name
