"""The README's Python examples run as written, and what they say of a value holds."""

import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


def _one_mesh_of_every_strand(groom):
    import pyvista as pv

    return (isinstance(groom.surface, pv.PolyData)
            and np.unique(groom.surface.point_data["strand_id"]).size == groom.n_strands)


def _a_base_with_normals_texture_and_area(base):
    import pyvista as pv

    return (isinstance(base, pv.PolyData) and "Normals" in base.point_data
            and base.active_texture_coordinates is not None and base.field_data["area"][0] > 0)


def _per_strand_arrays(groom):
    arrays = (groom.roots, groom.directions, groom.ring_centers, groom.cluster_ids)
    return all(isinstance(a, np.ndarray) and len(a) == groom.n_strands for a in arrays)


def _on_a_circle(points, radius):
    return bool(np.allclose(np.linalg.norm(points, axis=-1), radius, rtol=1e-12))


#: What a README block says of a value in the comment beside it, checked on the block's names
#: once it ran: the start of the statement's line as written -> the check. Each starts one
#: line of one block (test_every_stated_result_names_one_line).
STATED = {
    "groom.surface ": lambda n: _one_mesh_of_every_strand(n["groom"]),
    "groom.centerlines ": lambda n: n["groom"].centerlines.n_lines == n["groom"].n_strands,
    "groom.base ": lambda n: _a_base_with_normals_texture_and_area(n["groom"].base),
    "groom.roots, groom.directions": lambda n: _per_strand_arrays(n["groom"]),
    "curls.strands ": lambda n: repr(n["curls"].strands).startswith(
        "Curves(2 curves, 45 points, 5-40 points each; "),
    "curls.surface.n_points ": lambda n: n["curls"].surface.n_points == 1600,
    "ring = circle(radius=1.0)": lambda n: (len(n["ring"].control_points) == 9
                                            and not np.allclose(n["ring"].weights, 1.0)),
    "ring.evaluate(np.linspace(0, 1, 5))": lambda n: _on_a_circle(
        n["ring"].evaluate(np.linspace(0, 1, 5)), 1.0),
    "sphere = sphere_surface(2.0)": lambda n: ((n["sphere"].degree_u, n["sphere"].degree_v)
                                               == (2, 2) and _on_a_circle(n["points"], 2.0)),
    "points = sphere.evaluate(u, v)": lambda n: n["points"].shape == (20, 20, 3),
    "pts, nrm = evaluate_surfaces(": lambda n: (n["pts"].shape == n["nrm"].shape
                                                == (1000, 20, 20, 3)
                                                and n["pts"].dtype == np.float32),
    "nets = sweep.control_nets(frames)": lambda n: n["nets"].shape == (1000, 3, 9, 3),
    "params.modifiers ": lambda n: [(type(m), m["type"]) for m in n["params"].modifiers] == [
        (dict, "clump"), (dict, "curl")],
    "animation.n_frames, animation.points.shape": lambda n: (
        n["animation"].n_frames == 31 and n["animation"].frame(0).n_strands == 40),
    'table = run(spec, "twist", client="serial")': lambda n: (
        type(n["table"]).__name__ == "DataFrame" and len(n["table"]) == 8),  # a row a groom
}


def _stated(block):
    return [key for key in STATED if any(line.startswith(key) for line in block.splitlines())]


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    names = {}
    exec(compile(BLOCKS[index], f"README block {index}", "exec"), names)
    for key in _stated(BLOCKS[index]):
        assert STATED[key](names), f"README block {index}: what it says of {key.strip()!r}"


def test_every_stated_result_names_one_line():
    for key in STATED:
        lines = [line for block in BLOCKS for line in block.splitlines() if line.startswith(key)]
        assert len(lines) == 1, (key, lines)


#: The README's test command, which CI runs exactly: the full run.
FULL_RUN = "scripts/bootstrap.sh test && .venv/bin/python -m pytest --all"


def test_readme_has_the_two_quick_start_commands():
    text = README.read_text(encoding="utf-8")
    assert "scripts/bootstrap.sh && .venv/bin/hairvtk render --preset fig13 -o fig13.png" in text
    assert f"\n{FULL_RUN}\n" in text
    assert "\n## Tests\n" in text  # the quick start links to it: the quick set and the full run
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert [line for line in ci.splitlines() if "python -m pytest" in line] == [FULL_RUN]
