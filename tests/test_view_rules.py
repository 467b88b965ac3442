"""The view's rules, held for every import and call (issue 31, sections 1 and 2).

* The scene model (``view/scene.py``) imports no pyvista or VTK, not even inside a
  function, and works without a renderer.
* The plotter holds no hairvtk state: the presenter (``SceneView``) keeps what it drew.
* No module of ``view/`` imports another module's private name.
* ``figure.py`` is a thin public face: ``plotter``, ``render``, ``show_groom``.
* The front ends change a scene only through ``Scene.set``, and the scene's number check
  is the only one (no front end checks a number itself).
"""

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hairvtk
from hairvtk import HairParams

VIEW = Path(hairvtk.__file__).parent / "view"
PARAMS = HairParams(clusters=2, strands_per_cluster=3, parts=4)
#: Modules that bring VTK in (the scene model may import none of them).
TOOLKIT = ("pyvista", "vtk", "vtkmodules", "hairvtk.mesh._vtk", "hairvtk.view.actors",
           "hairvtk.view.pictures", "hairvtk.view.scene_view", "hairvtk.view.figure",
           "hairvtk.view.window", "hairvtk.view.web", "hairvtk.view.player")
#: The front ends: what they may not do to a scene but through ``Scene.set``.
FRONT_ENDS = ("window.py", "web.py", "web_player.py", "player.py", "animation.py")


def _imports(path: Path):
    """``(module, name)`` of every import in ``path``, function bodies included, made absolute
    (``name`` None for ``import module``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = "hairvtk.view"
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, None
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([module] if module else []))
            for alias in node.names:
                yield module, alias.name


def test_the_scene_model_imports_no_toolkit_even_inside_functions():
    seen = set()
    for module, name in _imports(VIEW / "scene.py"):
        full = module if name is None else f"{module}.{name}"
        for candidate in (module, full):
            if candidate.startswith(TOOLKIT):
                seen.add(candidate)
    assert not seen, f"view/scene.py imports the toolkit: {sorted(seen)}"


#: A scene made, changed through every kind of control and asked what a presenter asks,
#: in a fresh process; then which toolkit modules got imported.
MODEL_CHILD = r"""
import json, sys
from hairvtk import HairParams, simulate
from hairvtk.view.scene import Scene

scene = Scene(HairParams(clusters=2, strands_per_cluster=3, parts=4), window_size=(64, 48))
changes = [("parts", 5), ("combed", True), ("base", "sphere"), ("wireframe", True),
           ("modifier_2_fraction", 0.5), ("modifier_0_tightness", 0.4), ("color", "blonde")]
changed = [scene.set(name, value) for name, value in changes]
refused = []
for name, value in (("parts", "7"), ("parts", True), ("nosuch", 1), ("base", "/etc/passwd")):
    try:
        scene.set(name, value)
    except (ValueError, TypeError) as error:
        refused.append(str(error))
moving = Scene(simulate(HairParams(clusters=2, strands_per_cluster=2, parts=4), seconds=0.2),
               window_size=(64, 48))
changed.append(moving.set("time", 0.1))
print(json.dumps({"changed": changed, "refused": refused, "frame": moving.frame,
                  "strands": scene.groom.n_strands, "view": scene.view().view_angle,
                  "values": sorted(scene.values()), "triangles": scene.triangles(),
                  "toolkit": sorted(m for m in sys.modules
                                    if m.split(".")[0] in ("pyvista", "vtk", "vtkmodules")
                                    or m in ("hairvtk.mesh._vtk", "hairvtk.view.scene_view"))}))
"""


def test_the_scene_model_works_without_a_renderer():
    child = subprocess.run([sys.executable, "-c", MODEL_CHILD], capture_output=True, text=True,
                           timeout=300)
    assert child.returncode == 0, child.stderr
    seen = json.loads(child.stdout.strip().splitlines()[-1])
    assert seen["toolkit"] == []  # no pyvista, no VTK: the model alone
    assert all(seen["changed"]) and seen["frame"] == 3 and seen["strands"] == 6
    assert len(seen["refused"]) == 4 and all("\n" not in m for m in seen["refused"])
    assert {"parts", "combed", "base", "wireframe", "color"} <= set(seen["values"])


def test_no_module_of_the_view_imports_a_private_name():
    private = []
    for path in sorted(VIEW.glob("*.py")):
        for module, name in _imports(path):
            if name is not None and name.startswith("_") and not name.startswith("__"):
                private.append(f"{path.name}: from {module} import {name}")
            if module.startswith("hairvtk.view.") and module.split(".")[2].startswith("_"):
                private.append(f"{path.name}: {module}")
    assert not private, private


def test_figure_is_a_thin_public_face():
    from hairvtk.view import figure

    tree = ast.parse((VIEW / "figure.py").read_text(encoding="utf-8"))
    public = [node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))
              and not node.name.startswith("_")]
    assert public == ["plotter", "render", "show_groom"]
    assert all(callable(getattr(figure, name)) for name in public)


def _front_end_violations(path: Path):
    """What ``path`` does to a scene that is not ``Scene.set``: the scene's other changers
    called, a scene's groom, params, look or modifiers assigned, or a number checked."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if node.func.attr in ("set_params", "set_modifiers", "set_look", "_set_motion",
                                  "_set_color", "set_forces"):
                found.append(f"{path.name}:{node.lineno} calls {node.func.attr}")
            if node.func.attr in ("isfinite", "is_integer"):
                found.append(f"{path.name}:{node.lineno} checks a number ({node.func.attr})")
        targets = node.targets if isinstance(node, ast.Assign) else \
            [node.target] if isinstance(node, ast.AugAssign) else []
        for target in targets:
            if isinstance(target, ast.Attribute) and target.attr in (
                    "groom", "params", "look", "modifiers", "reframe") \
                    and "scene" in ast.unparse(target.value):
                found.append(f"{path.name}:{node.lineno} assigns {ast.unparse(target)}")
    return found


@pytest.mark.parametrize("name", FRONT_ENDS)
def test_the_front_ends_change_a_scene_only_through_set(name):
    assert _front_end_violations(VIEW / name) == []


def test_the_rule_finds_a_way_around_set(tmp_path):
    """The check above is not empty: the old page's ways around ``Scene.set`` are found."""
    old = tmp_path / "old.py"
    old.write_text("def apply(self, params):\n"
                   "    if not math.isfinite(number):\n"
                   "        raise ValueError(number)\n"
                   "    self.scene.set_params(params)\n"
                   "    self.scene.groom = groom\n", encoding="utf-8")
    assert len(_front_end_violations(old)) == 3


def test_the_plotter_holds_no_hairvtk_state():
    from hairvtk.view import plotter
    from hairvtk.view.scene import Scene
    from hairvtk.view.scene_view import SceneView

    view = SceneView.open(Scene(PARAMS, window_size=(64, 48)), anti_aliasing=False)
    try:
        view.show_moving()
        view.scene.set("modifier_2_fraction", 0.5)
        view.refine()
        assert not [k for k in vars(view.plotter) if "hair" in k.lower()]
        assert set(view.plotter.actors) >= {"hair", "base", "hair_moving"}
        assert view.plotter.actors["hair"] is view.hair_actor
    finally:
        view.close()
    pl = plotter(PARAMS, window_size=(64, 48))
    try:
        assert not [k for k in vars(pl) if "hair" in k.lower()]
    finally:
        pl.close()


def test_the_moving_mesh_is_a_level_of_detail():
    from hairvtk import grow
    from hairvtk.mesh.lod import LEVELS, LODS, level_of_detail, moving_mesh

    groom = grow(PARAMS)
    assert LEVELS == LODS + ("moving",)
    mesh = level_of_detail(groom, "moving", (64, 48), None)
    assert mesh.field_data["lod"][0] == "moving" and mesh.n_cells == groom.n_strands
    np.testing.assert_array_equal(mesh.points, moving_mesh(groom).points)
