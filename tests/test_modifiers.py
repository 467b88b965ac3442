"""The modifier stack: each modifier asked for an amount and measured back with hairvtk.stats."""

import json
import warnings

import numpy as np
import pytest
from skimage import io

from hairvtk import Groom, HairParams, ParamError, grow, stats
from hairvtk.cli import main
from hairvtk.groom.growth import tangent_frames
from hairvtk.groom.modifiers import (
    Clump,
    Curl,
    Cut,
    Frizz,
    Gravity,
    Interpolate,
    apply_modifiers,
    modify,
)
from hairvtk.groom.presets import load_preset

SMALL = dict(base="sphere", clusters=6, strands_per_cluster=8, parts=6, seed=2)


def straight(n=6, length=200.0, k=2):
    """``n`` straight strands of ``length`` along y, 50 apart."""
    ys = np.linspace(0.0, length, k)
    points = np.concatenate([np.column_stack([np.full(k, 50.0 * i), ys, np.zeros(k)])
                             for i in range(n)])
    return Groom.from_curves(points, np.full(n, k), radius=0.1, through_points=False,
                             cluster_ids=np.zeros(n, int))


@pytest.mark.parametrize("radius, frequency", [(1.0, 0.5), (1.0, 0.3), (2.0, 0.1), (3.0, 0.05),
                                               (2.0, 0.02)])
def test_curl_on_straight_hair_is_the_helix(radius, frequency):
    # from a tight coil (pitch 2, radius 1) to a loose wave (pitch 50, radius 2)
    groom = modify(straight(), [Curl(radius=radius, frequency=frequency)])
    summary = stats.summarize(groom)
    c = 1 / (2 * np.pi * frequency)
    assert summary["curl_diameter_mean"] == pytest.approx(2 * radius, rel=0.05)
    assert summary["curvature_mean"] == pytest.approx(radius / (radius**2 + c**2), rel=0.05)
    assert summary["torsion_mean"] == pytest.approx(c / (radius**2 + c**2), rel=0.05)
    # the tube shows it: one ring per control point, 16 points a turn
    assert groom.samples_along == groom.strands.uniform_count() >= 16 * frequency * 200


def test_curl_keeps_roots_and_start_leaves_the_root_section_straight():
    groom = modify(straight(), [Curl(radius=2.0, frequency=0.1, start=0.5)])
    points = groom.strands.as_array()
    np.testing.assert_allclose(points[:, 0], straight().roots, atol=1e-12)
    lower = points[:, : points.shape[1] // 2 - 1]
    assert np.abs(lower[..., [0, 2]] - points[:, :1, [0, 2]]).max() < 1e-9


def test_clump_tightness_one_brings_tips_to_the_guide():
    loose = grow(HairParams(**SMALL))
    tight = grow(HairParams(**SMALL, modifiers=[Clump(tightness=1.0)]))
    tips, ids = tight.strands.as_array()[:, -1], tight.cluster_ids
    guides = np.stack([loose.strands.as_array()[ids == c].mean(axis=0) for c in range(6)])
    np.testing.assert_allclose(tips, guides[ids, -1], atol=1e-9)
    loose_tips = loose.strands.as_array()[:, -1]
    assert np.linalg.norm(loose_tips - guides[ids, -1], axis=1).mean() > 10


@pytest.mark.parametrize("shape", ["tip", "root"])
def test_clump_tightness_one_aligns_neighbours(shape):
    # small cells (100 clusters): a clumped cluster's strands take its guide's shape
    params = HairParams(base="sphere", base_size=250.0, clusters=100, strands_per_cluster=8,
                        parts=6, seed=2)
    loose = stats.summarize(grow(params))["tangent_alignment_mean"]
    tight = stats.summarize(grow(params.replace(modifiers=[Clump(tightness=1.0, shape=shape)])))
    assert tight["tangent_alignment_mean"] > 0.8 > loose + 0.15


def test_clump_stray_and_spread():
    params = HairParams(**SMALL, modifiers=[Clump(tightness=1.0, stray=1.0)])
    np.testing.assert_allclose(grow(params).strands.points,
                               grow(HairParams(**SMALL)).strands.points)
    spread = grow(HairParams(**SMALL, modifiers=[Clump(tightness=1.0, tip_spread=3.0)]))
    tips = spread.strands.as_array()[:, -1]
    centre = np.stack([tips[spread.cluster_ids == c].mean(axis=0) for c in range(6)])
    distance = np.linalg.norm(tips - centre[spread.cluster_ids], axis=1)
    assert 0.5 < distance.max() <= 6.0 + 1e-9


@pytest.mark.parametrize("fraction", [0.25, 0.5, 0.8])
def test_cut_fraction_gives_that_fraction_of_the_length(fraction):
    uncut = stats.summarize(grow(HairParams(**SMALL)))["length_mean"]
    cut = stats.summarize(grow(HairParams(**SMALL, modifiers=[Cut(fraction=fraction)])))
    assert cut["length_mean"] == pytest.approx(fraction * uncut, rel=0.02)


def test_cut_random_spreads_shorter():
    groom = grow(HairParams(**SMALL, modifiers=[Cut(fraction=0.8, random=0.5)]))
    lengths = stats.strand_measures(groom)["length"] if hasattr(stats, "strand_measures") else None
    if lengths is None:
        lengths = np.linalg.norm(np.diff(groom.sample_centerlines(200), axis=1), axis=-1).sum(1)
    full = np.linalg.norm(np.diff(grow(HairParams(**SMALL)).sample_centerlines(200), axis=1),
                          axis=-1).sum(1)
    ratio = lengths / full
    assert ratio.max() <= 0.81 and ratio.min() >= 0.39 and ratio.std() > 0.05


def test_gravity_lowers_the_tips_monotonically_and_keeps_length():
    base = HairParams(base="plane", clusters=4, strands_per_cluster=6, parts=6, seed=1)
    heights, lengths = [], []
    for strength in (0.0, 0.25, 0.5, 1.0, 2.0, 4.0):
        groom = grow(base.replace(modifiers=[Gravity(strength=strength, direction=[1, -1, 0])]))
        heights.append(groom.strands.as_array()[:, -1, 1].mean())
        lengths.append(np.linalg.norm(np.diff(groom.sample_centerlines(400), axis=1),
                                      axis=-1).sum(1))
    assert np.all(np.diff(heights) < 0)
    for length in lengths[1:]:  # the centreline's length, to the tube's sampling
        np.testing.assert_allclose(length, lengths[0], rtol=0.01)


def test_frizz_grows_along_the_strand_from_a_fixed_root():
    plain = grow(HairParams(**SMALL, modifiers=[Frizz(amplitude=0.0)]))
    frizzy = grow(HairParams(**SMALL, modifiers=[Frizz(amplitude=2.0, shape=1.0)]))
    a, b = plain.strands.as_array(), frizzy.strands.as_array()
    offset = np.linalg.norm(b - a, axis=-1)
    assert offset[:, 0].max() < 1e-9
    n = offset.shape[1]
    assert offset[:, : n // 4].mean() < offset[:, -n // 4:].mean()
    assert stats.summarize(frizzy)["tortuosity_mean"] > stats.summarize(plain)["tortuosity_mean"]


def test_interpolated_children_lie_in_the_hull_of_their_guides():
    params = HairParams(**SMALL)
    guides = grow(params)
    groom = grow(params.replace(modifiers=[Interpolate(count=300, neighbors=3)]))
    assert groom.n_strands == 300
    # children's roots on the sphere, their directions its normals
    np.testing.assert_allclose(np.linalg.norm(groom.roots, axis=1), 100.0, rtol=1e-9)
    np.testing.assert_allclose(groom.directions, groom.roots / 100.0, atol=1e-9)

    def local(g):
        t1, t2 = tangent_frames(g.directions)
        frame = np.stack([t1, g.directions, t2], axis=1)
        return np.matmul(g.strands.as_array() - g.roots[:, None], frame.transpose(0, 2, 1))

    guide_local, child_local = local(guides), local(groom)
    from scipy.spatial import cKDTree

    _, near = cKDTree(guides.roots).query(groom.roots, k=3)
    hull = guide_local[near]  # (children, 3, m, 3)
    low, high = hull.min(axis=1), hull.max(axis=1)
    assert np.all(child_local >= low - 1e-9) and np.all(child_local <= high + 1e-9)
    kept = grow(params.replace(modifiers=[Interpolate(count=50, keep_guides=True)]))
    assert kept.n_strands == 48 + 50
    np.testing.assert_allclose(kept.strands.as_array()[:48], guides.strands.as_array())


def test_interpolate_guide_group_keeps_groups_apart():
    params = HairParams(**SMALL, modifiers=[Interpolate(count=200, guide_group="cluster_id")])
    groom = grow(params)
    guides = grow(HairParams(**SMALL))
    from scipy.spatial import cKDTree

    _, nearest = cKDTree(guides.roots).query(groom.roots)
    np.testing.assert_array_equal(groom.cluster_ids, guides.cluster_ids[nearest])


def test_stack_is_deterministic_and_keeps_attributes():
    stack = [Interpolate(count=100), Clump(tightness=0.7), Curl(radius=1.0, frequency=0.05),
             Frizz(amplitude=0.5), Cut(fraction=0.9, random=0.2), Gravity(strength=0.5)]
    a, b = grow(HairParams(**SMALL, modifiers=stack)), grow(HairParams(**SMALL, modifiers=stack))
    np.testing.assert_array_equal(a.strands.points, b.strands.points)
    assert a.strands.point_data["radius"].shape == (a.strands.n_points,)
    for key in ("root", "direction", "cluster_id", "root_uv"):
        assert len(a.strands.curve_data[key]) == a.n_strands
    np.testing.assert_array_equal(a.roots, a.strands.as_array()[:, 0])
    other = grow(HairParams(**{**SMALL, "seed": 3}, modifiers=stack))
    assert not np.allclose(other.strands.points[:100], a.strands.points[:100])
    assert a.surface.n_points == a.n_strands * a.samples_along * a.samples_around


def test_a_forked_child_shares_its_blocks_on_its_own_thread(monkeypatch):
    import os
    import time

    from hairvtk.groom.modifiers import pool

    monkeypatch.setattr(pool, "THREADS", 2)
    pool.each_block(lambda block: None, 8, pool.BLOCK_POINTS)  # the pool exists here
    pid = os.fork()
    if pid == 0:  # the child: the parent's pool thread is not here; a hang would fail the wait
        done = []
        pool.each_block(lambda block: done.append(block.start), 8, pool.BLOCK_POINTS)
        os._exit(0 if sorted(done) == list(range(8)) else 1)
    for _ in range(200):  # up to 20 s
        finished, status = os.waitpid(pid, os.WNOHANG)
        if finished:
            break
        time.sleep(0.1)
    else:
        os.kill(pid, 9)
        os.waitpid(pid, 0)
        pytest.fail("the forked child hung sharing its blocks")
    assert os.waitstatus_to_exitcode(status) == 0


def test_an_error_in_a_shared_block_is_raised(monkeypatch):
    from hairvtk.groom.modifiers import pool

    monkeypatch.setattr(pool, "THREADS", 2)
    seen = []

    def work(block):
        seen.append(block.start)
        if block.start == 3:
            raise ValueError("block 3")

    with pytest.raises(ValueError, match="block 3"):
        pool.each_block(work, 8, pool.BLOCK_POINTS)  # eight blocks of one strand
    assert 3 in seen


def test_modifiers_round_trip_through_json_and_presets(tmp_path):
    params = HairParams(**SMALL, modifiers=[Curl(radius=2, frequency=0.1),
                                            {"type": "cut", "fraction": 0.5}])
    assert params.modifiers[0] == {"type": "curl", "radius": 2.0, "frequency": 0.1, "start": 0.0}
    assert HairParams.from_json(params.to_json()) == params
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"params": params.to_dict()}))
    assert load_preset(str(path)) == params
    for name in ("curly", "wet", "windblown", "short_fur"):
        assert load_preset(name).modifiers


def test_maps_give_per_strand_values(tmp_path):
    image = np.zeros((8, 8), np.uint8)
    image[:, 4:] = 255  # u >= 0.5 white
    path = tmp_path / "half.png"
    io.imsave(path, image, check_contrast=False)
    params = HairParams(base="plane", clusters=16, strands_per_cluster=4, parts=4,
                        modifiers=[{"type": "cut",
                                    "fraction": {"map": str(path), "min": 0.2, "max": 1.0}}])
    groom = grow(params)
    full = grow(params.replace(modifiers=[Cut(fraction=1.0)]))
    ratio = (np.linalg.norm(np.diff(groom.strands.as_array(), axis=1), axis=-1).sum(1)
             / np.linalg.norm(np.diff(full.strands.as_array(), axis=1), axis=-1).sum(1))
    white = groom.root_uv[:, 0] > 0.55
    black = groom.root_uv[:, 0] < 0.4
    np.testing.assert_allclose(ratio[white], 1.0, rtol=0.02)
    np.testing.assert_allclose(ratio[black], 0.2, rtol=0.05)


def test_length_scale_base_and_the_size_warning():
    absolute = HairParams(base="sphere", base_size=10.0, clusters=4, strands_per_cluster=3, parts=4,
                          length_range=40.0, rest_angle_range=10.0)
    with pytest.warns(UserWarning, match="length_scale='base'"):
        grow(absolute)
    fractions = absolute.replace(length_scale="base", length_range=0.4, rest_angle_range=0.1,
                                 thickness=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        small = grow(fractions)
    big = grow(absolute.replace(base_size=100.0, length_range=40.0, rest_angle_range=10.0,
                                thickness=1.0))
    # the same groom at a tenth of the size (same draws; the roots scale with the base)
    np.testing.assert_allclose(small.offsets * 10.0, big.offsets, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(small.radius * 10.0, big.radius)


@pytest.mark.parametrize("modifiers, message", [
    ([{"type": "curl", "radius": -1}], r"modifiers\[0\]\.radius must be >= 0.0, got -1"),
    ([{"type": "curly"}], r"modifiers\[0\]\.type must be one of"),
    ([{"type": "cut"}, {"type": "cut", "fractoin": 1}],
     r"modifiers\[1\]\.fractoin is not a parameter"),
    ([{"type": "clump", "shape": "middle"}], r"modifiers\[0\]\.shape must be one of"),
    ([{"type": "gravity", "direction": [0, 0, 0]}], r"modifiers\[0\]\.direction must not be zero"),
    ([{"type": "curl", "radius": {"map": "missing.png"}}], r"modifiers\[0\]\.radius: map must be"),
    ([{"type": "interpolate", "count": {"map": "x.png"}}],
     r"modifiers\[0\]\.count cannot be a map"),
    ({"type": "curl"}, r"modifiers must be a list"),
    ([3], r"modifiers\[0\] must be a dict"),
])
def test_bad_modifiers_name_the_key_and_value(modifiers, message):
    with pytest.raises(ParamError, match=message):
        HairParams(modifiers=modifiers)


def test_too_many_points_is_refused_naming_the_frequency():
    with pytest.raises(ValueError, match=r"modifiers\[0\]\.frequency needs"):
        grow(HairParams(clusters=1, strands_per_cluster=2, modifiers=[Curl(frequency=50.0)]))


def test_command_line_modifiers(capsys):
    argv = ["stats", "--preset", "none", "--clusters", "2", "--strands-per-cluster", "3",
            "--parts", "4", "--json", "--modifier", "cut:fraction=0.5",
            "--modifier", "gravity:strength=1,direction=1/0/0"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n_strands"] == 6
    for bad, text in [("curl:radius=-1", "--modifier 'curl:radius=-1': curl.radius must be >= 0"),
                      ("spin:x=1", "--modifier 'spin:x=1': spin.type must be one of"),
                      ("curl:radius", "expected key=value"),
                      ("curl:radius=map:a.png:0", "a map is map:IMAGE:MIN:MAX")]:
        assert main(["stats", "--modifier", bad]) == 2
        err = capsys.readouterr().err
        assert err.startswith("hairvtk: error: ") and text in err and err.count("\n") == 1


def test_apply_modifiers_without_a_stack_changes_nothing():
    groom = grow(HairParams(**SMALL))
    strands, along = apply_modifiers(groom.strands, groom.params, shape=groom.shape)
    assert strands is groom.strands and along == 20


@pytest.mark.window
def test_the_window_has_a_slider_per_modifier_and_regrows_with_it(display, tmp_path):
    from hairvtk.view import interactive

    params = HairParams(base="sphere", clusters=4, strands_per_cluster=5, parts=4,
                        length_range=10.0,
                        modifiers=[Clump(tightness=0.5), Curl(radius=1.0, frequency=0.1)])
    pl = interactive(params, window_size=(640, 480), lod="full", screenshot_path=tmp_path / "w.png")
    try:
        titles = [w.GetRepresentation().GetTitleText() for w in pl.slider_widgets]
        assert "1. clump tightness" in titles and "2. curl radius" in titles
        widget = pl.slider_widgets[titles.index("2. curl radius")]
        widget.GetRepresentation().SetValue(3.0)
        widget.InvokeEvent("EndInteractionEvent")
        assert pl.scene.params.modifiers[1]["radius"] == 3.0
        assert pl.scene.params.modifiers[0] == params.modifiers[0]
        assert pl.view.groom.params == pl.scene.params and pl.view.groom.samples_along > 20
    finally:
        pl.close()
