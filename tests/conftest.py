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
