"""hairvtk.stats on any groom (issue 12): curvature, torsion and curl diameter of known curves,
lengths of strands of mixed counts, neighbourhood alignment, loaded files, the keys' help."""

import json
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import Groom, HairParams, grow, stats
from hairvtk.stats import curl
from hairvtk.stats.summary import KEYS


def helix_points(radius, pitch, *, turns=6.0, per_turn=16, phase=0.0, handed=1, straight=0.0):
    """Points along a helix about +y from the origin: ``per_turn`` points a turn, root first.

    ``straight`` > 0 puts a straight stretch of that length before the helix, along the
    helix's first tangent (a curl that starts some way from the root).
    """
    c = pitch / (2 * np.pi)
    t = np.linspace(0.0, 2 * np.pi * turns, int(round(turns * per_turn)) + 1)
    helix = np.column_stack([radius * np.cos(handed * t + phase), c * t,
                             radius * np.sin(handed * t + phase)])
    if straight > 0:
        tangent = np.array([-handed * radius * np.sin(phase), c, handed * radius * np.cos(phase)])
        step = np.hypot(radius * 2 * np.pi, pitch) / per_turn
        n = int(round(straight / step)) + 1
        stem = helix[0] - np.linspace(straight, 0, n)[:, None] * tangent / np.linalg.norm(tangent)
        helix = np.concatenate([stem[:-1], helix])
    return helix


def groom_of(curves, **kwargs):
    """A groom from a list of point arrays (strands of any counts), through the points."""
    return Groom.from_curves(np.concatenate(curves), [len(c) for c in curves],
                             through_points=True, **kwargs)


def closed_forms(radius, pitch):
    c = pitch / (2 * np.pi)
    return radius / (radius**2 + c**2), c / (radius**2 + c**2)


# --- curl of known curves ------------------------------------------------------------------


#: From a tight coil (pitch a quarter of the radius) to a loose wave (pitch 40 radii).
HELICES = [(1.0, 0.25), (1.0, 1.0), (2.0, 3.0), (1.0, 6.0), (0.5, 6.0), (1.0, 15.0), (1.0, 40.0)]


@pytest.mark.parametrize("radius, pitch", HELICES)
def test_helix_curvature_torsion_and_curl_diameter_match_the_closed_forms(radius, pitch):
    strands = [helix_points(radius, pitch, phase=p, handed=h) + [10.0 * i, 0, 0]
               for i, (p, h) in enumerate([(0.0, 1), (1.0, -1), (2.5, 1)])]
    summary = stats.summarize(groom_of(strands))
    k, t = closed_forms(radius, pitch)
    assert summary["curl_diameter_mean"] == pytest.approx(2 * radius, rel=0.05)
    assert summary["curvature_mean"] == pytest.approx(k, rel=0.05)
    assert summary["torsion_mean"] == pytest.approx(t, rel=0.05)
    assert summary["curly_fraction"] == pytest.approx(1.0)
    length = 6 * np.hypot(2 * np.pi * radius, pitch)
    assert summary["length_mean"] == pytest.approx(length, rel=0.01)
    assert summary["tortuosity_mean"] == pytest.approx(length / (6 * pitch), rel=0.01)


@pytest.mark.parametrize("radius, pitch", [(1.0, 3.0), (2.0, 4.0), (2.0, 10.0), (1.0, 30.0),
                                           (0.5, 60.0)])
def test_the_curl_modifier_on_straight_hair_measures_as_its_helix(radius, pitch):
    params = HairParams(clusters=2, strands_per_cluster=3, rest_angle_range=0.0, seed=4,
                        modifiers=({"type": "curl", "radius": radius, "frequency": 1 / pitch},),
                        samples_along=5, samples_around=3)
    summary = stats.summarize(grow(params))
    k, t = closed_forms(radius, pitch)
    assert summary["curl_diameter_mean"] == pytest.approx(2 * radius, rel=0.05)
    assert summary["curvature_mean"] == pytest.approx(k, rel=0.05)
    assert summary["torsion_mean"] == pytest.approx(t, rel=0.05)
    assert summary["curly_fraction"] == pytest.approx(1.0)


def test_helix_measures_converge_with_the_points_per_turn():
    errors = []
    for per_turn in (8, 16, 32):
        measures = stats.strand_measures(groom_of([helix_points(1.0, 2.0, per_turn=per_turn)]))
        errors.append(abs(measures["curl_diameter"][0] / 2.0 - 1))
    assert errors[0] < 0.02 and errors[2] < errors[0]


@settings(max_examples=25, deadline=None)
@given(st.floats(0.2, 5.0), st.floats(0.1, 20.0), st.floats(0.01, 100.0),
       st.integers(0, 2**32 - 1))
def test_curl_is_invariant_to_rotation_and_scales_with_size(radius, pitch_ratio, scale, seed):
    from scipy.spatial.transform import Rotation

    pitch = pitch_ratio * radius
    points = helix_points(radius, pitch, turns=4, per_turn=16)
    rotation = Rotation.random(random_state=seed).as_matrix()
    base = stats.strand_measures(groom_of([points]))
    moved = stats.strand_measures(groom_of([scale * points @ rotation.T + [3.0, -2.0, 7.0]]))
    assert moved["curl_diameter"][0] == pytest.approx(scale * base["curl_diameter"][0], rel=1e-6)
    assert moved["curvature"][0] == pytest.approx(base["curvature"][0] / scale, rel=1e-6)
    assert moved["torsion"][0] == pytest.approx(base["torsion"][0] / scale, rel=1e-6)
    assert base["curl_diameter"][0] == pytest.approx(2 * radius, rel=0.05)


def test_straight_strands_have_no_curl():
    rng = np.random.default_rng(1)
    directions = rng.normal(size=(5, 3))
    strands = [np.linspace(0, 1, m)[:, None] * (20 * d) + 30.0 * i
               for i, (m, d) in enumerate(zip([2, 3, 7, 12, 40], directions))]
    groom = groom_of(strands)
    summary = stats.summarize(groom)
    assert summary["curvature_mean"] == pytest.approx(0.0, abs=1e-9)
    assert summary["torsion_mean"] == 0.0
    assert summary["curl_diameter_mean"] is None  # undefined: no curly part
    assert summary["curly_fraction"] == 0.0
    assert summary["tortuosity_mean"] == pytest.approx(1.0, rel=1e-12)
    lengths = 20 * np.linalg.norm(directions, axis=1)
    assert summary["length_mean"] == pytest.approx(lengths.mean(), rel=1e-12)
    assert summary["length_std"] == pytest.approx(lengths.std(), rel=1e-9)
    assert (summary["length_min"], summary["length_max"]) == \
        (pytest.approx(lengths.min()), pytest.approx(lengths.max()))
    measures = stats.strand_measures(groom)
    assert np.all(np.isnan(measures["curl_diameter"]))


@pytest.mark.parametrize("radius, span, n", [(5.0, np.pi, 24), (0.3, 1.5 * np.pi, 48),
                                             (40.0, 0.5 * np.pi, 12), (2.0, 1.9 * np.pi, 96)])
def test_a_planar_arc_has_curl_diameter_two_over_its_curvature(radius, span, n):
    t = np.linspace(0, span, n)
    arc = np.column_stack([radius * np.cos(t), radius * np.sin(t), np.zeros_like(t)])
    summary = stats.summarize(groom_of([arc]))
    # the centreline through the points bends differently from the arc over its first and
    # last few spans (its end tangents are off by about 3 degrees on a half circle of 24
    # points), an error of O(1 / n) in the strand's mean curvature
    assert summary["curvature_mean"] == pytest.approx(1 / radius, rel=0.6 / n)
    assert summary["torsion_mean"] == pytest.approx(0.0, abs=1e-9 / radius)
    assert summary["curl_diameter_mean"] == pytest.approx(2 * radius, rel=0.6 / n)


def test_a_planar_wave_has_no_torsion_despite_its_inflections():
    # the binormal flips at every inflection of a plane curve: that is no torsion
    x = np.linspace(0, 60, 121)
    wave = np.column_stack([x, 3 * np.sin(x / 2), np.zeros_like(x)])
    summary = stats.summarize(groom_of([wave]))
    assert summary["torsion_mean"] == pytest.approx(0.0, abs=1e-9)
    # curvature peaks at 3/4 at the crests: the curl diameter is about the crests' circle's
    crest = 2 / (3 / 4)
    assert crest < summary["curl_diameter_mean"] < 2 * crest
    assert summary["curvature_mean"] < 3 / 4


def test_the_curly_part_of_a_half_straight_strand():
    radius, pitch = 1.0, 2.0
    coil_length = 6 * np.hypot(2 * np.pi * radius, pitch)
    strand = helix_points(radius, pitch, straight=coil_length)
    measures = stats.strand_measures(groom_of([strand]))
    assert measures["curly_length"][0] / measures["length"][0] == pytest.approx(0.5, abs=0.03)
    assert measures["curl_diameter"][0] == pytest.approx(2 * radius, rel=0.05)
    k, t = closed_forms(radius, pitch)
    assert measures["torsion"][0] == pytest.approx(t, rel=0.05)  # over the curly part
    assert measures["curvature"][0] == pytest.approx(k / 2, rel=0.05)  # over the whole strand


def test_measures_do_not_depend_on_the_block_size(monkeypatch):
    strands = [helix_points(1.0 + 0.1 * i, 1.0 + i, turns=2 + i % 3) + [5.0 * i, 0, 0]
               for i in range(7)]
    groom = groom_of(strands)
    whole = stats.strand_measures(groom)
    monkeypatch.setattr(curl, "BLOCK_SAMPLES", 50)  # a strand or two per block
    blocks = stats.strand_measures(groom)
    for key in curl.MEASURES:
        np.testing.assert_allclose(blocks[key], whole[key], rtol=1e-9)


def test_fine_parameters_fall_on_the_knots():
    from hairvtk.groom.tubes import centerline_knots

    for n_control in (2, 3, 4, 9, 25):
        u = curl.fine_parameters(n_control, samples_per_span=5)
        knots = np.unique(centerline_knots(n_control))
        assert np.abs(knots[:, None] - u[None, :]).min(axis=1).max() < 1e-12
        assert np.allclose(np.diff(u), np.diff(u)[0])


def test_polyline_angles_of_a_helix_are_its_frenet_angles():
    s = np.linspace(0, 4 * np.pi, 201)
    helix = np.column_stack([np.cos(s), np.sin(s), 0.5 * s])  # right-handed: positive torsion
    lengths, turning, twisting, defined = stats.polyline_angles(helix[None])
    ds = lengths[0, 0]
    np.testing.assert_allclose(turning / ds, 1 / 1.25, rtol=1e-3)
    np.testing.assert_allclose(twisting / ds, 0.5 / 1.25, rtol=1e-3)
    assert defined.all()
    mirrored = helix * [1, -1, 1]
    assert np.all(stats.polyline_angles(mirrored)[2] < 0)


def test_curl_errors_name_the_parameter():
    with pytest.raises(ValueError, match=r"curves must have shape \(\.\.\., m, 3\)"):
        stats.curl_measures(np.zeros((2, 5, 2)))
    with pytest.raises(ValueError, match=r"curves must have shape \(n, m, 3\)"):
        stats.curl_measures(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="window must be an integer >= 1, got 0"):
        stats.curl_measures(np.zeros((1, 5, 3)), window=0)
    with pytest.raises(ValueError, match="samples_per_span must be an integer >= 1"):
        stats.strand_measures(groom_of([np.eye(3)]), samples_per_span=0)


# --- alignment ------------------------------------------------------------------------------


def brute_force_alignment(roots, directions, k):
    distance = np.linalg.norm(roots[:, None] - roots[None], axis=-1)
    np.fill_diagonal(distance, np.inf)
    neighbors = np.argsort(distance, axis=1, kind="stable")[:, :k]
    unit = directions / np.linalg.norm(directions, axis=-1, keepdims=True)
    return np.abs(np.einsum("nk,nmk->nm", unit, unit[neighbors])).mean(axis=1)


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 40), st.integers(1, 8), st.integers(0, 2**32 - 1))
def test_alignment_matches_brute_force(n, k, seed):
    rng = np.random.default_rng(seed)
    roots, directions = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    expected = brute_force_alignment(roots, directions, min(k, n - 1))
    np.testing.assert_allclose(stats.neighbor_alignment(roots, directions, n_neighbors=k), expected)


def test_alignment_of_parallel_random_and_duplicate_roots():
    rng = np.random.default_rng(2)
    roots = rng.random((3000, 3)) * [100, 0, 100]
    parallel = np.tile([0.3, 1.0, -0.2], (3000, 1)) * rng.choice([-1, 1], (3000, 1))
    np.testing.assert_allclose(stats.neighbor_alignment(roots, parallel), 1.0)
    isotropic = rng.normal(size=(3000, 3))
    assert np.mean(stats.neighbor_alignment(roots, isotropic)) == pytest.approx(0.5, abs=0.01)
    twice = np.concatenate([roots[:3], roots[:3]])  # coincident roots are each other's neighbours
    neighbors = stats.nearest_neighbors(twice, 1)
    np.testing.assert_array_equal(neighbors[:, 0], [3, 4, 5, 0, 1, 2])


def test_combed_strands_are_more_aligned_than_messy_ones():
    kwargs = dict(clusters=6, strands_per_cluster=40, parts=8, rest_angle_range=60.0, seed=3,
                  samples_along=3, samples_around=3)
    combed = stats.summarize(grow(HairParams(style="combed", **kwargs)))
    messy = stats.summarize(grow(HairParams(style="messy", **kwargs)))
    assert combed["tangent_alignment_mean"] > messy["tangent_alignment_mean"] + 0.05
    assert combed["alignment_mean"] > messy["alignment_mean"]
    straight = stats.summarize(grow(HairParams(**{**kwargs, "rest_angle_range": 0.0})))
    assert straight["alignment_mean"] == pytest.approx(1.0)
    assert straight["tangent_alignment_mean"] == pytest.approx(1.0)


def test_alignment_errors():
    with pytest.raises(ValueError, match=r"directions must have shape \(3, 3\) or \(3, s, 3\)"):
        stats.neighbor_alignment(np.zeros((3, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="roots must hold at least 2 strands, got 1"):
        stats.neighbor_alignment(np.zeros((1, 3)), np.ones((1, 3)))
    with pytest.raises(ValueError, match="n_neighbors must be an integer >= 1, got 0"):
        stats.neighbor_alignment(np.zeros((3, 3)), np.ones((3, 3)), n_neighbors=0)


# --- any groom ------------------------------------------------------------------------------


def test_summary_of_curves_of_mixed_counts_without_base_or_clusters():
    strands = [helix_points(1.0, 3.0, turns=1 + i % 4, per_turn=12) + [4.0 * i, 0, 0]
               for i in range(9)]
    groom = groom_of(strands)
    summary = stats.summarize(groom)
    assert json.loads(json.dumps(summary, allow_nan=False)) == summary
    assert list(summary) == [key for key, _, _ in KEYS]
    assert summary["n_strands"] == 9 and summary["n_points"] == sum(len(s) for s in strands)
    for key in ("base", "base_area", "strands_per_area", "nn_distance_mean", "clark_evans",
                "n_clusters", "cluster_density_mean", "cluster_coherence_mean",
                "twist_per_part_mean", "winding_mean", "lateral_rms_mean", "style", "parts"):
        assert summary[key] is None, key
    for key in ("length_mean", "length_std", "curl_diameter_mean", "alignment_mean",
                "tangent_alignment_mean", "radius_mean"):
        assert isinstance(summary[key], float), key
    lengths = np.array([1 + i % 4 for i in range(9)]) * np.hypot(2 * np.pi, 3.0)
    assert summary["length_mean"] == pytest.approx(lengths.mean(), rel=0.01)
    assert summary["length_std"] == pytest.approx(lengths.std(), rel=0.02)
    assert summary["curl_diameter_mean"] == pytest.approx(2.0, rel=0.05)
    assert summary["radius_mean"] == 1.0


def test_summary_of_an_empty_and_of_a_single_strand_groom():
    empty = stats.summarize(Groom.from_curves(np.zeros((0, 3)), np.zeros(0, int)))
    assert empty["n_strands"] == 0 and empty["n_points"] == 0
    assert all(empty[key] is None for key in ("length_mean", "curvature_mean", "alignment_mean"))
    one = stats.summarize(groom_of([helix_points(1.0, 2.0)]))
    assert one["alignment_mean"] is None and one["length_std"] == 0.0
    assert one["curl_diameter_mean"] == pytest.approx(2.0, rel=0.05)


def test_a_loaded_file_measures_as_the_curves_it_holds(tmp_path):
    from hairvtk import load
    from hairvtk.io.hair import write_hair

    strands = [helix_points(2.0, 5.0, turns=3, per_turn=16, phase=i) + [12.0 * i, 0, 0]
               for i in range(4)]
    counts = [len(s) for s in strands]
    radius = np.linspace(0.2, 0.1, sum(counts))
    points = np.concatenate(strands)
    path = write_hair(tmp_path / "curls.hair", points, counts=counts, thickness=radius)
    loaded = stats.summarize(load(path))
    direct = stats.summarize(Groom.from_curves(points.astype(np.float32).astype(float), counts,
                                               radius=radius.astype(np.float32).astype(float)))
    assert set(loaded) == set(direct)
    for key, value in direct.items():
        if isinstance(value, float):
            assert loaded[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
        else:
            assert loaded[key] == value, key
    assert loaded["curl_diameter_mean"] == pytest.approx(4.0, rel=0.05)
    assert loaded["n_points"] == sum(counts) and loaded["base"] is None


def test_base_keys_appear_with_a_base():
    rng = np.random.default_rng(5)
    roots = rng.random((30, 3)) * [400, 0, 400] - [200, 0, 200]
    points = np.concatenate([r + np.linspace(0, 10, 5)[:, None] * [0, 1, 0] for r in roots])
    summary = stats.summarize(Groom.from_curves(points, [5] * 30, base="plane"))
    assert summary["base"] == "plane"
    assert summary["strands_per_area"] == pytest.approx(30 / summary["base_area"])
    assert summary["clark_evans"] > 0 and summary["alignment_mean"] == pytest.approx(1.0)
    assert summary["twist_per_part_mean"] is not None  # equal counts: ring-centre twist


# --- the keys' documentation ----------------------------------------------------------------


def test_every_key_has_a_unit_and_is_in_the_help():
    text = stats.keys_help()
    for key, unit, description in KEYS:
        assert unit and description
        assert stats.DESCRIPTIONS[key].endswith(f"[{unit}]")
        line = next(line for line in text.splitlines() if line.split()[:1] == [key])
        assert f"[{unit}]" in line
    assert set(stats.DESCRIPTIONS) == set(stats.summarize(grow(HairParams(clusters=2,
                                                                          strands_per_cluster=2))))


def test_stats_help_lists_every_key_with_its_unit(capsys):
    from hairvtk.cli import main

    assert main(["stats", "--help"]) == 0
    out = capsys.readouterr().out
    for key, unit, _ in KEYS:
        assert any(line.split()[:2] == [key, f"[{unit}]"] for line in out.splitlines()), key


def test_the_manual_documents_every_key_with_its_unit():
    from pathlib import Path

    page = (Path(__file__).resolve().parent.parent / "docs" / "guide" / "statistics.md").read_text()
    table = page.split("## The keys", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in table.splitlines():
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        if len(cells) == 3:
            for name in re.findall(r"`(\w+)`", cells[0]):
                rows[name] = cells[1]
    for key, unit, _ in KEYS:
        assert rows.get(key) == unit, (key, rows.get(key), unit)
