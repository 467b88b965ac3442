"""Named bases fitted under loaded hair (hairvtk.groom.fit): plane, sphere, torus through roots."""

import numpy as np
import pytest

from hairvtk import Groom, HairParams, grow
from hairvtk.groom.fit import fit_base
from hairvtk.groom.shapes import place, sphere_shape

TURN = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])  # a rotation
SHIFT = np.array([500.0, 200.0, -100.0])
SIZES = {"plane": dict(base_size=300.0), "sphere": dict(base_size=80.0),
         "torus": dict(base_size=120.0, minor_radius=50.0)}


def moved(base):
    """A groom grown on ``base``, its strands turned and moved: as a user's file would hold it."""
    g = grow(HairParams(base=base, clusters=16, strands_per_cluster=10, parts=5, **SIZES[base]),
             tessellate=False)
    return g, g.strands.points @ TURN.T + SHIFT, g.strands.counts


def test_the_turn_is_a_rotation():
    np.testing.assert_allclose(TURN @ TURN.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(TURN) == pytest.approx(1.0)


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_a_named_base_is_fitted_under_moved_hair(base):
    grown, points, counts = moved(base)
    groom = Groom.from_curves(points, counts, base=base, through_points=False)
    shape = groom.shape
    assert shape.kind == base
    roots = groom.roots
    if base == "sphere":
        assert shape.size == pytest.approx(80.0, rel=1e-9)
        np.testing.assert_allclose(shape.origin, SHIFT, atol=1e-6)
    elif base == "torus":
        assert shape.size == pytest.approx(120.0, rel=1e-6)
        assert shape.area == pytest.approx(4 * np.pi**2 * 120 * 50, rel=1e-5)
        np.testing.assert_allclose(abs(shape.axes[:, 2] @ TURN[:, 2]), 1.0, atol=1e-6)
        local = roots - shape.origin
        h = local @ shape.axes[:, 2]
        rho = np.linalg.norm(local - np.outer(h, shape.axes[:, 2]), axis=1)
        np.testing.assert_allclose(np.hypot(rho - 120.0, h), 50.0, atol=1e-4)
    else:
        np.testing.assert_allclose(shape.axes[:, 1], TURN[:, 1], atol=1e-9)  # grows to +normal
        np.testing.assert_allclose((roots - shape.origin) @ shape.axes[:, 1], 0.0, atol=1e-8)
        # the smallest square holding the roots: the grown 300 (roots within it), plus 5 %
        assert 0.95 * 300 < shape.size <= 1.05 * 300 + 1e-6
        local = (roots - shape.origin) @ shape.axes
        assert np.abs(local[:, [0, 2]]).max() <= shape.size / 2 + 1e-9
    # every root's direction is the fitted base's normal there, as on the grown groom
    assert np.all(np.einsum("ij,ij->i", groom.directions, grown.directions @ TURN.T) > 0.95)


def test_the_fitted_base_is_drawn_under_the_hair_and_framed_from_its_side():
    from hairvtk.view.camera import default_camera

    grown, points, counts = moved("plane")
    groom = Groom.from_curves(points, counts, base="plane", through_points=False)
    own, fitted = default_camera(grown, (320, 240)), default_camera(groom, (320, 240))
    sight = lambda v, normal: (np.subtract(v.position, v.focal_point) @ normal  # noqa: E731
                               / np.linalg.norm(np.subtract(v.position, v.focal_point)))
    assert sight(fitted, groom.shape.axes[:, 1]) == pytest.approx(sight(own, [0, 1, 0]), abs=1e-6)


def test_children_are_rooted_on_a_fitted_plane():
    from hairvtk.groom.modifiers import Interpolate, modify

    _, points, counts = moved("plane")
    groom = Groom.from_curves(points, counts, base="plane", through_points=False)
    children = modify(groom, [Interpolate(count=200)])
    heights = (children.roots - groom.shape.origin) @ groom.shape.axes[:, 1]
    np.testing.assert_allclose(heights, 0.0, atol=1e-8)


def test_a_shape_given_is_used_as_it_is():
    _, points, counts = moved("sphere")
    ball = place(sphere_shape(80.0), np.eye(3), SHIFT)
    groom = Groom.from_curves(points, counts, base=ball, through_points=False)
    assert groom.shape is ball


@pytest.mark.parametrize("kind, roots, message", [
    ("sphere", np.zeros((3, 3)), "base 'sphere': fitting it needs at least 4 strands, got 3"),
    ("sphere", np.column_stack([np.arange(10.0), np.arange(10.0) ** 2, np.zeros(10)]),
     "base 'sphere': the 10 roots lie on no sphere"),
    ("torus", np.random.default_rng(0).normal(size=(50, 3)),
     "base 'torus': the 50 roots lie on no torus"),
])
def test_roots_that_give_no_such_base_get_one_line(kind, roots, message):
    with pytest.raises(ValueError, match=message):
        fit_base(kind, roots)


def test_the_cli_fits_a_base_under_a_file_and_refuses_a_wrong_one(tmp_path, capsys):
    from hairvtk.cli import main
    from hairvtk.io.hair import write_hair

    _, points, counts = moved("plane")
    path = tmp_path / "flat.hair"
    write_hair(path, points.astype(np.float32), counts=counts)
    out = tmp_path / "flat.png"
    assert main(["render", str(path), "--base", "plane", "--window-size", "160", "120",
                 "-o", str(out)]) == 0
    assert out.exists()
    capsys.readouterr()
    assert main(["render", str(path), "--base", "sphere", "-o", str(tmp_path / "ball.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "lie on no sphere" in err and "base" in err
    assert not (tmp_path / "ball.png").exists()
