"""``hairvtk compare A B``: the scores of B against A, as a table or JSON (issue 34)."""

import json

import pytest

from hairvtk import HairParams, grow
from hairvtk.cli import main
from hairvtk.io.salon import write_salon
from hairvtk.stats import precision_recall


@pytest.fixture
def grooms(tmp_path):
    """Parameters files of a small groom and of the same combed, and its .data."""
    params = HairParams(clusters=3, strands_per_cluster=4, parts=5, base_size=20.0,
                        length_range=3.0, rest_angle_range=2.0)
    small, other = tmp_path / "small.json", tmp_path / "other.json"
    small.write_text(params.to_json(), encoding="utf-8")
    other.write_text(params.replace(style="combed").to_json(), encoding="utf-8")
    groom = grow(params, tessellate=False)
    data = write_salon(tmp_path / "groom.data", groom.strands.points, groom.strands.counts)
    return params, str(small), str(other), str(data)


def test_json_scores_match_the_function(grooms, capsys):
    params, small, other, _ = grooms
    assert main(["compare", small, other, "--threshold", "2,20", "--threshold", "5,45",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = precision_recall(grow(params, tessellate=False),
                                grow(params.replace(style="combed"), tessellate=False),
                                thresholds=((2, 20), (5, 45)))
    assert result["reference"] == small and result["candidate"] == other
    assert result["spacing_mm"] == 1.0 and result["mm_per_unit"] == [10.0, 10.0]
    assert [row["distance_mm"] for row in result["scores"]] == [2.0, 5.0]
    for key in ("precision", "recall", "f1", "strand_consistency"):
        assert [row[key] for row in result["scores"]] == list(expected[key])
    assert 0 < result["scores"][1]["f1"] < 1


def test_table_and_a_file_with_its_scale(grooms, capsys):
    _, small, _, data = grooms
    assert main(["compare", small, data, "--scale-b", "10"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"A (reference) {small}: 12 strands") and "undirected" in lines[0]
    assert lines[1].split() == ["distance_mm", "angle_deg", "precision", "recall", "f1",
                                "strand_consistency"]
    assert [line.split() for line in lines[2:]] == [
        [d, a, "1.000000", "1.000000", "1.000000", "1.000000"]
        for d, a in (("2", "20"), ("3", "30"), ("4", "40"))]


def test_directed_and_spacing(grooms, capsys):
    params, small, other, _ = grooms
    assert main(["compare", small, other, "--directed", "--spacing", "0.5", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["directed"] is True and result["spacing_mm"] == 0.5
    expected = precision_recall(grow(params, tessellate=False),
                                grow(params.replace(style="combed"), tessellate=False),
                                directed=True, spacing=0.5)
    assert [row["f1"] for row in result["scores"]] == list(expected["f1"])


@pytest.mark.parametrize("argv, message", [
    (["none", "--clusters", "2"],
     "compare takes two grooms, A (the reference) and B (the candidate), got 1: none"),
    (["none", "none", "none", "--clusters", "2"], "compare takes two grooms"),
    (["none", "none", "--threshold", "2"], "--threshold must be MM,DEG"),
    (["none", "none", "--threshold", "2,x"], "--threshold must be a number, got 'x'"),
    (["none", "none", "--threshold", "-2,20"],
     "a distance must be a number of millimetres > 0"),
    (["none", "none", "--threshold", "2,200"], r"an angle must be in (0, 180] degrees, got 200"),
    (["none", "none", "--spacing", "0"], "--spacing must be a number > 0, got '0'"),
    (["{small}", "{data}"], "B ('{data}') has no units: give --scale-b MM"),
    (["{data}", "{small}"], "A ('{data}') has no units: give --scale-a MM"),
    (["{small}", "{data}", "--scale-a", "10", "--scale-b", "10"],
     "--scale-a is for a groom without units, but A ('{small}') carries its own: 10 mm per unit"),
    (["{small}", "{data}", "--scale-b", "cm"], "--scale-b must be a number, got 'cm'"),
    (["{small}", "{data}", "--clusters", "2"], "--clusters shapes grown hair"),
])
def test_bad_input_is_one_line_and_status_2(grooms, capsys, argv, message):
    _, small, _, data = grooms

    def fill(text):
        return text.replace("{data}", data).replace("{small}", small)

    assert main(["compare", *map(fill, argv)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    error = captured.err.strip()
    assert len(error.splitlines()) == 1 and fill(message) in error, error
