"""``scripts/bench_side_by_side.py``: the order of a pair's runs, and the ratios read from them."""

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "bench_side_by_side.py"


@pytest.fixture()
def side_by_side():
    spec = importlib.util.spec_from_file_location("bench_side_by_side", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_side_run_first_alternates_and_each_order_is_read_apart(side_by_side, tmp_path,
                                                                      monkeypatch, capsys):
    other = tmp_path / "other"
    (other / "scripts").mkdir(parents=True)
    (other / "scripts" / "bench_web.py").write_text("")
    runs = []

    def run_once(name, tree, extra):
        side = "old" if tree == other.resolve() else "new"
        runs.append(side)
        # the run that comes second in its pair takes 10 % longer, whichever side it is
        second = len(runs) % 2 == 0
        seconds = (1.1 if second else 1.0) * (2.0 if side == "new" else 1.0)
        return {"page change in full": {"wall": seconds}, "whole run": {"cpu": 1.0, "wall": 1.0}}

    monkeypatch.setattr(side_by_side, "run_once", run_once)
    assert side_by_side.main(["page", "--against", str(other), "--pairs", "4",
                              "--json", str(tmp_path / "out.json")]) == 0
    assert runs == ["old", "new", "new", "old", "old", "new", "new", "old"]
    row = next(r for r in side_by_side.paired(*_runs(tmp_path)) if r[0] == "page change in full")
    # new is 2x old; coming second adds 10 %: 2.2 in the old-first pairs, 2 / 1.1 in the others
    assert row[7] == pytest.approx(2.2) and row[8] == pytest.approx(2.0 / 1.1)
    assert row[4] == pytest.approx((2.2 + 2.0 / 1.1) / 2)
    table = capsys.readouterr().out
    assert "old first / new first" in table and "| 2.20 / 1.82 |" in table
    assert "pair 2 (new first)" in table


def _runs(folder):
    import json

    result = json.loads((folder / "out.json").read_text())
    return result["old"], result["new"]
