"""Image regression: the paper's Figures 11-16 still look as their committed baselines.

Renders are compared by structural similarity (scikit-image) on grey levels,
which tolerates the small rasterization differences between Mesa versions
but not a change of colour, lighting, thickness or layout. Regenerate the
baselines with ``python scripts/make_baselines.py`` when a change is meant
to alter the look (and look at them).
"""

from pathlib import Path

import pytest

from hairvtk import grow, load_preset

BASELINE = Path(__file__).resolve().parent / "baseline"
FIGURES = ("fig11", "fig12", "fig13", "fig14", "fig15", "fig16")
SIZE = (400, 300)
#: Same scene, Mesa to Mesa: above 0.97 here; a visible change of the look falls well below.
THRESHOLD = 0.9


def render_figure(name, **changes):
    from hairvtk.view import render

    return render(grow(load_preset(name, **changes)), window_size=SIZE)


def similarity(a, b):
    from skimage.color import rgb2gray
    from skimage.metrics import structural_similarity

    return structural_similarity(rgb2gray(a[..., :3]), rgb2gray(b[..., :3]), data_range=1.0)


def baseline(name):
    from skimage.io import imread

    path = BASELINE / f"{name}.png"
    if not path.is_file():
        pytest.fail(f"no baseline {path}: run python scripts/make_baselines.py")
    return imread(path)


@pytest.mark.parametrize("name", FIGURES)
def test_paper_figure_looks_as_its_baseline(name):
    image = render_figure(name)
    assert image.shape[:2] == SIZE[::-1]
    assert similarity(image, baseline(name)) >= THRESHOLD


@pytest.mark.parametrize("change", [dict(thickness=4.0), dict(seed=1)])
def test_a_changed_look_fails_the_comparison(change):
    """The comparison can fail: thicker hair (SSIM 0.75 here) or other random hair (0.59) fall below."""
    assert similarity(render_figure("fig13", **change), baseline("fig13")) < THRESHOLD
