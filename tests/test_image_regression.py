"""Image regression: the paper's Figures 11-16 still look as their committed baselines.

Renders are compared in colour: the structural similarity (scikit-image) of
each of the red, green and blue channels, and the lowest of the three must
reach :data:`THRESHOLD`. That tolerates the small rasterization differences
between Mesa's rasterizers but not a change of colour, lighting, thickness or
layout (grey levels alone passed blue hair at 0.990 and the groom's occlusion
turned off at 0.936). Regenerate the baselines with
``python scripts/make_baselines.py`` when a change is meant to alter the look
(and look at them).
"""

from pathlib import Path

import pytest

from hairvtk import grow, load_preset

BASELINE = Path(__file__).resolve().parent / "baseline"
FIGURES = ("fig11", "fig12", "fig13", "fig14", "fig15", "fig16")
SIZE = (400, 300)
#: Same scene, another rasterizer (Mesa's softpipe against the baselines' llvmpipe): 0.9993 or
#: more on every figure. The changes below score at most 0.93 (occlusion off 0.814-0.927,
#: thicker hair 0.80, blue hair 0.82-0.85, red and blue swapped 0.84 on Figure 13).
THRESHOLD = 0.98


def render_figure(name, look=None, **changes):
    """The preset ``name`` (its parameters changed by ``changes``) drawn at :data:`SIZE`, with
    the picture options ``look`` (keywords of :func:`hairvtk.view.render`)."""
    from hairvtk.view import render

    return render(grow(load_preset(name, **changes)), window_size=SIZE, **(look or {}))


def similarity(a, b):
    """The lowest of the three channels' structural similarities of RGB pictures ``a`` and ``b``."""
    from skimage.metrics import structural_similarity

    return min(structural_similarity(a[..., c], b[..., c], data_range=255) for c in range(3))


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
def test_a_changed_groom_fails_the_comparison(change):
    """Thicker hair (0.80 here) or other random hair (0.56) fall below."""
    assert similarity(render_figure("fig13", **change), baseline("fig13")) < THRESHOLD


@pytest.mark.parametrize("look", [dict(color="#2a4a7b"), dict(occlusion="none")],
                         ids=["blue hair", "occlusion off"])
def test_a_changed_colour_or_light_fails_the_comparison(look):
    """Blue hair of the brown's lightness (#2a4a7b, the default #7b4a2a with red and blue
    swapped: 0.845 here, 0.993 in grey) and the groom's occlusion turned off (0.927; 0.936 in
    grey) fall below."""
    assert similarity(render_figure("fig13", look), baseline("fig13")) < THRESHOLD


def test_red_and_blue_swapped_fails_the_comparison():
    """The baseline's own picture with its red and blue channels swapped (0.84 here; 0.996 in
    grey) falls below: a change of colour alone is seen."""
    image = baseline("fig13")[..., :3]
    assert similarity(image, image) == 1.0
    assert similarity(image[..., ::-1], image) < THRESHOLD
