"""The layers, read from the source (ast): the command line on top, VTK at one edge.

Nothing in hairvtk imports the command line (``hairvtk.cli``) but the
command line itself and ``python -m hairvtk``; VTK (``vtk``, ``vtkmodules``)
is imported only in ``hairvtk/mesh/``, whose ``_vtk.py`` is the one import
point the other layers take their VTK classes from.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "hairvtk"
SOURCES = sorted(PACKAGE.rglob("*.py"))
#: The command line itself (``hairvtk/cli/``, ``__main__.py``), which may import itself.
COMMAND_LINE = [p for p in SOURCES if p.relative_to(PACKAGE).parts[0] == "cli"
                or p.relative_to(PACKAGE) == Path("__main__.py")]


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imported_modules(path: Path) -> set:
    """Every module ``path`` imports, anywhere in it (functions too), as absolute names."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.add(module)
            found.update(f"{module}.{alias.name}" for alias in node.names)  # from x import sub
    return found


def _is(module: str, top: str) -> bool:
    return module == top or module.startswith(top + ".")


def test_the_resolver_reads_relative_imports(tmp_path):
    path = PACKAGE / "view" / "web.py"
    modules = imported_modules(path)
    assert "hairvtk.values" in modules and "hairvtk.groom.params" in modules
    assert "hairvtk.view.look" in modules  # from .look import ... inside a method


@pytest.mark.parametrize("path", [p for p in SOURCES if p not in COMMAND_LINE],
                         ids=lambda p: str(p.relative_to(PACKAGE)))
def test_nothing_below_imports_the_command_line(path):
    relative = path.relative_to(PACKAGE)
    offending = sorted(m for m in imported_modules(path) if _is(m, "hairvtk.cli"))
    assert not offending, f"{relative} imports the command line: {offending}"


def test_io_view_and_sweep_hold_no_command_line_modules():
    for layer in ("io", "view", "sweep"):
        names = {p.stem for p in (PACKAGE / layer).glob("*.py")}
        assert not names & {"cli", "filecli"}, layer


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_vtk_is_imported_only_in_mesh(path):
    relative = path.relative_to(PACKAGE)
    vtk = sorted(m for m in imported_modules(path) if _is(m, "vtk") or _is(m, "vtkmodules"))
    if relative.parts[0] == "mesh":
        assert "vtk" not in vtk, f"{relative}: import vtk loads every VTK module; use vtkmodules"
        return
    assert not vtk, f"{relative} imports VTK directly ({vtk}); take it from hairvtk.mesh._vtk"


def test_the_one_import_point_has_what_the_others_take():
    point = PACKAGE / "mesh" / "_vtk.py"
    assert any(_is(m, "vtkmodules") for m in imported_modules(point))
    import hairvtk.mesh._vtk as vtk_point

    for path in SOURCES:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").endswith("mesh._vtk"):
                for alias in node.names:
                    assert hasattr(vtk_point, alias.name), (path, alias.name)
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and \
                    node.value.id == "vtk" and node.attr.startswith(("vtk", "VTK")):
                assert hasattr(vtk_point, node.attr), (path, node.attr)  # `_vtk as vtk` users
