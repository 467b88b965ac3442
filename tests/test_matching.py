"""``hairvtk.stats.precision_recall``: the strand metric of hair reconstruction (issue 34).

A plain brute-force implementation, written here from the definitions, is the
reference the vectorized one must match to 1e-12; the properties the issue
lists are each a test; units, errors, the table without pandas.
"""

import math
import sys

import numpy as np
import pytest

from hairvtk import Groom, HairParams, grow
from hairvtk.groom import Curves
from hairvtk.stats import matching
from hairvtk.stats.matching import (
    DEFAULT_THRESHOLDS,
    SPACING,
    mm_per_unit,
    precision_recall,
    resample_polylines,
)

COLUMNS = ("precision", "recall", "f1", "strand_consistency")


# ---------------------------------------------------------------- the brute-force reference


def brute_resample(strands, spacing):
    """Each polyline at ceil(L / spacing) + 1 (>= 2) points evenly along its arc length."""
    out = []
    for points in strands:
        steps = [math.dist(points[k], points[k + 1]) for k in range(len(points) - 1)]
        arc = np.concatenate([[0.0], np.cumsum(steps)])
        length = arc[-1]
        n = max(math.ceil(length / spacing), 1) + 1
        s = np.linspace(0.0, length, n)
        out.append(np.stack([np.interp(s, arc, points[:, d]) for d in range(3)], axis=1))
    return out


def brute_tangents(samples):
    tangents = []
    for k in range(len(samples)):
        before, after = samples[max(k - 1, 0)], samples[min(k + 1, len(samples) - 1)]
        t = after - before
        tangents.append(t / np.linalg.norm(t))
    return np.array(tangents)


def matches(p, t, other_points, other_tangents, distance, angle, directed):
    """Which of the other points match point p with tangent t."""
    d = np.sqrt(((other_points - p) ** 2).sum(axis=1))
    cos = other_tangents @ t
    if not directed:
        cos = np.abs(cos)
    return (d <= distance) & (cos >= math.cos(math.radians(angle)))


def brute_scores(reference, candidate, thresholds, *, directed=False, spacing=SPACING):
    """Lists of (n_points, 3) polylines in mm -> {column: [value per threshold]}."""
    ref = brute_resample(reference, spacing)
    cand = brute_resample(candidate, spacing)
    ref_t = [brute_tangents(s) for s in ref]
    cand_t = [brute_tangents(s) for s in cand]
    ref_all, ref_all_t = np.concatenate(ref), np.concatenate(ref_t)
    cand_all, cand_all_t = np.concatenate(cand), np.concatenate(cand_t)
    cand_strand = np.concatenate([np.full(len(s), k) for k, s in enumerate(cand)])
    result = {key: [] for key in COLUMNS}
    for distance, angle in thresholds:
        matched = 0
        for p, t in zip(cand_all, cand_all_t):
            matched += bool(matches(p, t, ref_all, ref_all_t, distance, angle, directed).any())
        precision = matched / len(cand_all)
        matched, shares = 0, []
        for samples, tangents in zip(ref, ref_t):
            per_strand = {}
            for p, t in zip(samples, tangents):
                hit = matches(p, t, cand_all, cand_all_t, distance, angle, directed)
                matched += bool(hit.any())
                for strand in set(cand_strand[hit].tolist()):
                    per_strand[strand] = per_strand.get(strand, 0) + 1
            shares.append(max(per_strand.values(), default=0) / len(samples))
        recall = matched / len(ref_all)
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        for key, value in zip(COLUMNS, (precision, recall, f1, sum(shares) / len(shares))):
            result[key].append(value)
    return result


def wavy_strands(rng, n, *, points=(3, 40), length=(8.0, 25.0), spread=12.0):
    """Random wavy polylines in mm, of varying point counts (sparse and dense)."""
    strands = []
    for _ in range(n):
        k = int(rng.integers(*points))
        s = np.linspace(0.0, 1.0, k)[:, None]
        root = rng.uniform(-spread, spread, 3) * [1, 1, 0.2]
        direction = rng.normal(size=3) * 0.3 + [0, 0, 1]
        direction /= np.linalg.norm(direction)
        wave = np.sin(2 * np.pi * (rng.uniform(0.5, 2) * s + rng.uniform())) * rng.normal(size=3)
        strands.append(root + s * direction * rng.uniform(*length) + 1.5 * wave)
    return strands


def as_curves(strands):
    return Curves.from_counts(np.concatenate(strands), [len(s) for s in strands])


def scores_of(table):
    return {key: np.asarray(table[key], dtype=float) for key in COLUMNS}


# ---------------------------------------------------------------- against the reference


@pytest.mark.parametrize("directed", [False, True])
def test_matches_a_plain_brute_force_implementation(directed):
    rng = np.random.default_rng(3)
    reference = wavy_strands(rng, 14)
    # the candidate: some strands of the reference moved and bent a little, some new ones
    candidate = [s + rng.normal(0, 0.8, 3) + rng.normal(0, 0.3, s.shape) for s in reference[:9]]
    candidate += [s[::-1] for s in wavy_strands(rng, 4)]
    thresholds = ((2, 20), (3, 30), (4, 40), (1.5, 60), (5, 10))  # not nested, too
    expected = brute_scores(reference, candidate, thresholds, directed=directed)
    table = precision_recall(as_curves(reference), as_curves(candidate), thresholds=thresholds,
                             directed=directed, scale=1.0)
    got = scores_of(table)
    for key in COLUMNS:
        np.testing.assert_allclose(got[key], expected[key], rtol=0, atol=1e-12, err_msg=key)
    assert all(0 < v < 1 for v in got["precision"])  # the case tests something
    np.testing.assert_array_equal(np.asarray(table["distance_mm"]), [t[0] for t in thresholds])


def test_brute_force_at_another_spacing_and_scale():
    rng = np.random.default_rng(5)
    reference = wavy_strands(rng, 10)
    candidate = [s + rng.normal(0, 0.1, 3) for s in wavy_strands(np.random.default_rng(5), 10)]
    candidate = [c + rng.normal(0, 0.15, c.shape) for c in candidate]
    # the grooms in centimetres: scale 10 mm per unit
    table = precision_recall(as_curves([s / 10 for s in reference]),
                             as_curves([s / 10 for s in candidate]), spacing=0.4, scale=10.0)
    expected = brute_scores(reference, candidate, DEFAULT_THRESHOLDS, spacing=0.4)
    for key in COLUMNS:
        np.testing.assert_allclose(scores_of(table)[key], expected[key], atol=1e-12)
    assert table.attrs["mm_per_unit"] == (10.0, 10.0) and table.attrs["spacing_mm"] == 0.4


def test_blocks_change_nothing(monkeypatch):
    rng = np.random.default_rng(8)
    reference, candidate = as_curves(wavy_strands(rng, 30)), as_curves(wavy_strands(rng, 30))
    whole = scores_of(precision_recall(reference, candidate, scale=1.0))
    monkeypatch.setattr(matching, "BLOCK_PAIRS", 40)  # a block of a few points at a time
    blocks = scores_of(precision_recall(reference, candidate, scale=1.0))
    for key in COLUMNS:
        np.testing.assert_array_equal(blocks[key], whole[key])


def test_resampling_is_even_and_keeps_the_ends():
    rng = np.random.default_rng(1)
    strands = wavy_strands(rng, 6)
    samples, offsets = resample_polylines(np.concatenate(strands),
                                          np.cumsum([0] + [len(s) for s in strands]))
    for k, (strand, expected) in enumerate(zip(strands, brute_resample(strands, SPACING))):
        got = samples[offsets[k]:offsets[k + 1]]
        np.testing.assert_allclose(got, expected, atol=1e-9)
        steps = np.linalg.norm(np.diff(got, axis=0), axis=1)
        assert steps.max() <= SPACING + 1e-9
        np.testing.assert_array_equal(got[[0, -1]], strand[[0, -1]])


# ---------------------------------------------------------------- the properties


@pytest.fixture(scope="module")
def groom():
    """A grown groom (centimetres): 60 strands."""
    return grow(HairParams(clusters=6, strands_per_cluster=10, parts=8, length_range=3.0,
                           rest_angle_range=2.0, base_size=20.0, seed=4))


def test_a_groom_against_itself_scores_one(groom):
    table = precision_recall(groom, groom)
    for key in COLUMNS:
        np.testing.assert_array_equal(np.asarray(table[key]), [1.0, 1.0, 1.0])


def test_a_copy_moved_by_1_5_mm_is_matched_at_2_mm_and_not_at_1_mm():
    # wavy strands each in its own plane x = const, 5 mm apart: moved 1.5 mm along x, every
    # point is 1.5 mm from its own and at least 1.5 mm from every other
    rng = np.random.default_rng(2)
    strands = []
    for k in range(12):
        s = np.linspace(0.0, 1.0, int(rng.integers(5, 30)))
        y = 5.0 * (k % 3) + 3.0 * np.sin(2 * np.pi * (s + rng.uniform()))
        strands.append(np.stack([np.full_like(s, 5.0 * k), y, 40.0 * s], axis=1))
    moved = [s + [1.5, 0.0, 0.0] for s in strands]
    table = precision_recall(as_curves(strands), as_curves(moved), thresholds=((1, 20), (2, 20)),
                             scale=1.0)
    got = scores_of(table)
    for key in COLUMNS:
        np.testing.assert_array_equal(got[key], [0.0, 1.0], err_msg=key)


def test_a_grown_copy_moved_by_0_15_cm(groom):
    """The same in a grown groom's centimetres: 1.5 mm across the strands (the plane's normal is
    +y and the strands rise along it, so a move along x is across them)."""
    moved = Groom(groom.strands.replace(points=groom.strands.points + [0.15, 0.0, 0.0]),
                  params=groom.params)
    got = scores_of(precision_recall(groom, moved, thresholds=((2, 90),)))
    assert got["precision"][0] == got["recall"][0] == 1.0


def test_half_of_the_strands_against_all_of_them(groom):
    half = groom.strands.subset(np.arange(groom.n_strands) % 2 == 0)
    table = precision_recall(groom, Groom(half, params=groom.params))
    got = scores_of(table)
    np.testing.assert_array_equal(got["precision"], [1.0, 1.0, 1.0])
    share = table.attrs["candidate_points"] / table.attrs["reference_points"]
    assert abs(share - 0.5) < 0.05  # half the points, within the strands' lengths
    assert np.all(got["recall"] >= share) and np.all(got["recall"] - share < 0.05)
    assert np.all(np.abs(got["strand_consistency"] - 0.5) < 0.05)


def _reversed(strands):
    index = np.concatenate([np.arange(b - 1, a - 1, -1) for a, b in
                            zip(strands.offsets[:-1], strands.offsets[1:])])
    return Curves(strands.points[index], strands.offsets)


def test_reversed_strands_score_the_same_unless_directed(groom):
    other = grow(groom.params.replace(style="combed"))
    backwards = Groom(_reversed(other.strands), params=other.params)
    forward = scores_of(precision_recall(groom, other))
    for key in COLUMNS:
        np.testing.assert_allclose(scores_of(precision_recall(groom, backwards))[key],
                                   forward[key], atol=1e-12, err_msg=key)
    assert 0.01 < forward["f1"][0] < 0.99  # partly matched: the case tests something
    mirror = Groom(_reversed(groom.strands), params=groom.params)
    np.testing.assert_array_equal(scores_of(precision_recall(groom, mirror))["f1"], [1, 1, 1])
    # directed, a point's own twin points the other way: only the odd stretch of another strand
    # (or of its own zigzag) nearby still matches
    directed = scores_of(precision_recall(groom, mirror, directed=True))
    for key in COLUMNS:
        assert np.all(directed[key] < 0.05), (key, directed[key])
    same = scores_of(precision_recall(groom, groom, directed=True))
    np.testing.assert_array_equal(same["f1"], [1.0, 1.0, 1.0])


def test_a_rotation_of_both_grooms_changes_nothing(groom):
    other = grow(groom.params.replace(style="combed"))
    rotation, _ = np.linalg.qr(np.random.default_rng(6).normal(size=(3, 3)))
    shift = np.array([3.0, -2.0, 7.0])

    def moved(g):
        return Groom(g.strands.replace(points=g.strands.points @ rotation.T + shift),
                     params=g.params)

    before = scores_of(precision_recall(groom, other))
    after = scores_of(precision_recall(moved(groom), moved(other)))
    for key in COLUMNS:
        np.testing.assert_allclose(after[key], before[key], atol=1e-12, err_msg=key)


def test_dense_and_sparse_files_of_the_same_hair_score_one():
    rng = np.random.default_rng(9)
    sparse = wavy_strands(rng, 8, points=(3, 6))
    # the same polylines with 9 more points on every segment
    t = np.linspace(0, 1, 10, endpoint=False)[:, None, None]
    dense = [np.concatenate([(s[:-1] + t * (s[1:] - s[:-1])).transpose(1, 0, 2).reshape(-1, 3),
                             s[-1:]]) for s in sparse]
    got = scores_of(precision_recall(as_curves(sparse), as_curves(dense), scale=1.0))
    for key in COLUMNS:
        np.testing.assert_array_equal(got[key], [1.0, 1.0, 1.0])


# ---------------------------------------------------------------- units


def test_units_of_grooms(groom, tmp_path):
    from hairvtk.io.load import load
    from hairvtk.io.salon import write_salon

    assert mm_per_unit(groom) == 10.0
    path = write_salon(tmp_path / "g.data", groom.strands.points, groom.strands.counts)
    loaded = load(path)
    assert mm_per_unit(loaded) is None
    with pytest.raises(ValueError, match=r"^the candidate \('.*g.data'\) has no units: give "
                                         r"scale= in millimetres per unit"):
        precision_recall(groom, loaded)
    table = precision_recall(groom, loaded, scale=10.0)
    np.testing.assert_array_equal(np.asarray(table["f1"]), [1.0, 1.0, 1.0])
    # in metres, said by the groom's metadata (a USD stage's metersPerUnit)
    metres = Groom(groom.strands.replace(points=groom.strands.points / 100),
                   metadata={"meters_per_unit": 1.0})
    np.testing.assert_array_equal(np.asarray(precision_recall(groom, metres)["f1"]), [1, 1, 1])
    with pytest.raises(ValueError, match="applies to a groom without units, but both"):
        precision_recall(groom, metres, scale=10.0)
    with pytest.raises(ValueError, match="scale for the reference .* carries its own"):
        precision_recall(groom, loaded, scale=(10.0, 10.0))


def test_usd_units(groom, tmp_path):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom

    from hairvtk.io.load import load

    def stage(name, points, meters_per_unit=None):
        stage = Usd.Stage.CreateNew(str(tmp_path / name))
        if meters_per_unit is not None:
            UsdGeom.SetStageMetersPerUnit(stage, meters_per_unit)
        curves = UsdGeom.BasisCurves.Define(stage, "/hair")
        curves.CreatePointsAttr(points.tolist())
        curves.CreateCurveVertexCountsAttr(groom.strands.counts.tolist())
        curves.CreateTypeAttr("linear")
        stage.GetRootLayer().Save()
        return load(tmp_path / name)

    metres = stage("m.usda", groom.strands.points / 100, meters_per_unit=1.0)
    assert metres.metadata["meters_per_unit"] == 1.0 and mm_per_unit(metres) == 1000.0
    np.testing.assert_array_equal(np.asarray(precision_recall(groom, metres)["f1"]), [1, 1, 1])
    # a stage that does not say: USD's fallback, centimetres
    plain = stage("plain.usda", groom.strands.points)
    assert "meters_per_unit" not in plain.metadata and mm_per_unit(plain) == 10.0
    np.testing.assert_array_equal(np.asarray(precision_recall(groom, plain)["f1"]), [1, 1, 1])


# ---------------------------------------------------------------- the table and errors


def test_the_table_without_pandas(groom, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    table = precision_recall(groom, groom, thresholds=((2, 20), (0.5, 5)))
    assert isinstance(table, matching.Scores) and list(table) == list(matching.COLUMNS)
    assert isinstance(table["f1"], np.ndarray) and table.attrs["reference_strands"] == 60
    assert repr(table).splitlines() == [
        "distance_mm  angle_deg  precision    recall        f1  strand_consistency",
        "          2         20   1.000000  1.000000  1.000000            1.000000",
        "        0.5          5   1.000000  1.000000  1.000000            1.000000"]


def test_the_table_with_pandas(groom):
    pd = pytest.importorskip("pandas")
    table = precision_recall(groom, groom)
    assert isinstance(table, pd.DataFrame) and list(table.columns) == list(matching.COLUMNS)
    assert len(table) == 3 and "strand_consistency" in repr(table)
    assert table.attrs["spacing_mm"] == SPACING


@pytest.mark.parametrize("options, message", [
    ({"thresholds": ((0, 20),)}, r"thresholds: a distance must be a number of millimetres > 0, "
                                 r"got 0"),
    ({"thresholds": ((2, 0),)}, r"thresholds: an angle must be in \(0, 180\] degrees, got 0"),
    ({"thresholds": ((2, 20, 1),)}, r"thresholds must be \(distance mm, angle degrees\) pairs"),
    ({"thresholds": ()}, r"thresholds must hold 1 to 16"),
    ({"spacing": -1}, r"spacing must be > 0.0, got -1"),
    ({"scale": (1.0,)}, r"scale must be a number of millimetres per unit or a pair"),
    ({"scale": (None, -2.0)}, r"scale must be > 0.0, got -2"),
])
def test_bad_arguments_name_themselves(groom, options, message):
    with pytest.raises(ValueError, match=message):
        precision_recall(groom, groom, **options)


def test_bad_grooms():
    with pytest.raises(TypeError, match="reference must be a hairvtk.Groom or hairvtk.groom"):
        precision_recall(np.zeros((3, 3)), np.zeros((3, 3)))
    empty = Curves(np.empty((0, 3)), [0])
    with pytest.raises(ValueError, match="candidate has no strands"):
        precision_recall(Curves.from_array(np.zeros((1, 2, 3))), empty, scale=1.0)
    with pytest.raises(TypeError, match="directed must be True or False"):
        precision_recall(empty, empty, directed="yes")
