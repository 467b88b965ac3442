"""The README's Python examples run as written, and what they and the manual say of a value
holds.

The README is the front door: its Python block runs here, and its two set-up commands are
checked against CI's. The detail it held moved to the manual's pages (``docs/``); the blocks of
those pages that state a result in a comment beside a statement (:data:`STATED`) run here too,
in the quick set, and the statement is checked (``tests/test_manual.py`` runs every other block
of the manual in the full run).
"""

import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
#: The manual's pages whose Python blocks state results (the README's detail moved there).
PAGES = [ROOT / "docs" / "guide" / f"{name}.md" for name in
         ("growing", "files", "grooming", "dynamics", "sweeps", "comparing")]


def _blocks(path):
    return re.findall(r"```python\n(.*?)```", path.read_text(encoding="utf-8"), re.S)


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


def _curl_measured_back(names):
    from hairvtk import load
    from hairvtk.stats import summarize

    radius = names["params"].modifiers[0]["radius"]
    measured = summarize(load("combed.hair"))["curl_diameter_mean"]
    return abs(measured - 2 * radius) <= 0.1 * 2 * radius and round(measured, 1) == 3.6


def _salon_read_back(names):
    groom = names["groom"]
    return (groom.n_strands == 3 and np.allclose(groom.strands.point_data["radius"], 0.2)
            and Path("style.hair").is_file())


#: What a block of the README or of the manual says of a value in the comment beside it,
#: checked on the block's names once it ran: the start of the statement's line as written ->
#: the check. Each starts one line of one block (test_every_stated_result_names_one_line).
STATED = {
    'print(summarize(load("combed.hair"))': _curl_measured_back,
    'groom = hairvtk.load("style.data", radius=0.2)': _salon_read_back,
    "print(f\"{estimate_bytes(params)": lambda n: (
        __import__("hairvtk").estimate_bytes(n["params"]) > n["params"].max_memory
        and n["curves"].strands.n_curves == 1000),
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


README_BLOCKS = _blocks(README)
#: The blocks run here: the README's, and the manual's that state a result.
BLOCKS = README_BLOCKS + [block for page in PAGES for block in _blocks(page)
                          if any(line.startswith(key) for key in STATED
                                 for line in block.splitlines())]


def _stated(block):
    return [key for key in STATED if any(line.startswith(key) for line in block.splitlines())]


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    names = {}
    (tmp_path / "data").symlink_to(ROOT / "data")  # the blocks name data/ as from the clone
    exec(compile(BLOCKS[index], f"block {index}", "exec"), names)
    for key in _stated(BLOCKS[index]):
        assert STATED[key](names), f"block {index}: what it says of {key.strip()!r}"


def test_every_stated_result_names_one_line():
    for key in STATED:
        lines = [line for block in BLOCKS for line in block.splitlines() if line.startswith(key)]
        assert len(lines) == 1, (key, lines)


#: The README's test command, which CI runs exactly: the full run.
FULL_RUN = "scripts/bootstrap.sh test && .venv/bin/python -m pytest --all"


def test_readme_has_the_two_quick_start_commands():
    text = README.read_text(encoding="utf-8")
    quick_start = "scripts/bootstrap.sh && .venv/bin/hairvtk render --preset fig13 -o fig13.png"
    assert f"\n{quick_start}\n" in text
    assert f"\n{FULL_RUN}\n" in text
    assert "\n## Tests\n" in text  # the full run's command, and where the runs are described
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert [line for line in ci.splitlines() if "python -m pytest" in line] == [FULL_RUN]


def test_the_readme_is_a_front_door():
    """At most 200 lines; ten lines of Python and five of the command line; its links lead to
    files that exist; the cross-CPU bound it states is the one the determinism test checks."""
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 200
    assert [len(block.rstrip("\n").splitlines()) for block in README_BLOCKS] == [10]
    section = text.split("\n## Command line\n", 1)[1]
    commands = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    assert len(commands.rstrip("\n").splitlines()) == 5
    links = re.findall(r"\]\(([^)#\s]+)", text)
    missing = [link for link in links if not (ROOT / link).exists()]
    assert links and not missing, missing
    from test_determinism import BOUND

    bound = f"within {BOUND:.0e} of the groom's size".replace("e-0", "e-")  # within 1e-6 of ...
    determinism = (ROOT / "docs" / "guide" / "determinism.md").read_text(encoding="utf-8")
    assert bound in " ".join(text.split()) and bound in " ".join(determinism.split())
