"""The layers, read from the source (ast), every import counted, function bodies too.

hairvtk is layered ``nurbs`` < ``groom`` < ``stats`` < ``mesh`` < ``io`` < ``view``
< ``sweep`` < ``cli``: a module imports only its own layer and the ones
before it, never one after it, not even inside a function (``groom`` never
imports ``mesh``, ``io``, ``view``, ``sweep`` or ``cli``; the groom's
meshes, files and pictures are attached from above, ``hairvtk/_conveniences.py``).
Beside the layers: ``_checks.py``, ``_lazy.py`` and ``_version.py`` import
nothing of hairvtk and any layer may import them; ``values.py`` (the typed
values of options, sliders and web requests) reads the groom's parameters
and the mesh layer's limits and is read by ``io`` and above. The package's
top (``hairvtk/__init__.py``, ``_conveniences.py``) comes after ``view``;
``__main__.py`` is the command line's.

No two modules import each other, directly or round a circle, counting
imports inside functions (and the names a package loads on first use,
``lazy_exports``). The exceptions are named in :data:`ALLOWED_IMPORTS` and
:data:`ALLOWED_CYCLES`, each with its reason, as import-linter's
``ignore_imports`` are in napari's contracts; an exception no longer needed
fails too, so the lists only shrink.

VTK (``vtk``, ``vtkmodules``) is imported only in ``hairvtk/mesh/``, whose
``_vtk.py`` is the one import point the other layers take their VTK classes
from; nothing imports the command line but the command line itself and
``python -m hairvtk``.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "hairvtk"
SOURCES = sorted(PACKAGE.rglob("*.py"))
#: The command line itself (``hairvtk/cli/``, ``__main__.py``), which may import itself.
COMMAND_LINE = [p for p in SOURCES if p.relative_to(PACKAGE).parts[0] == "cli"
                or p.relative_to(PACKAGE) == Path("__main__.py")]
#: The layers, in order: each imports only itself and the ones before it.
LAYERS = ("nurbs", "groom", "stats", "mesh", "io", "view", "sweep", "cli")
#: Where the modules beside the layers stand in that order (a rank between two layers'
#: ranks, -1 before them all).
BESIDE = {
    "hairvtk._checks": -1,      # checks of numbers and choices: imports nothing of hairvtk
    "hairvtk._lazy": -1,        # names a package loads on first use: imports nothing
    "hairvtk._version": -1,     # the version: imports nothing
    "hairvtk.values": 3.5,      # typed values: the groom's parameters, the mesh's limits
    "hairvtk": 5.5,             # the package's top: grow, load, the conveniences
    "hairvtk._conveniences": 5.5,  # Groom.plot/save, Animation.save, attached from above
    "hairvtk.__main__": 7,      # python -m hairvtk: the command line
}
#: Imports against the order, allowed: ``(importer, imported): reason``.
ALLOWED_IMPORTS = {}
#: Import cycles allowed: ``frozenset of modules: reason``.
ALLOWED_CYCLES = {}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {_module_name(p): p for p in SOURCES}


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


def _lazy_modules(path: Path) -> set:
    """The submodules a package's ``lazy_exports(__name__, _EXPORTS)`` loads on first use."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    if path.name != "__init__.py" or "lazy_exports" not in ast.unparse(tree):
        return set()
    package = _module_name(path)
    for node in tree.body:
        if (isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict)
                and any(isinstance(t, ast.Name) and t.id == "_EXPORTS" for t in node.targets)):
            return {f"{package}.{v.value}" for v in node.value.values}
    return set()


def _owner(name: str):
    """The hairvtk module a dotted name is, or is in.

    ``hairvtk.groom.Groom`` gives ``hairvtk.groom``.
    """
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def module_imports(path: Path) -> set:
    """The hairvtk modules ``path`` imports: ``from x import y`` is module ``x.y`` when that is
    a module, else ``x`` (the package ``x`` itself when ``y`` is a name in it)."""
    own = _module_name(path)
    package = own if path.name == "__init__.py" else own.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names = [f"{module}.{alias.name}" if f"{module}.{alias.name}" in MODULES else module
                     for alias in node.names]
        else:
            continue
        found.update(_owner(n) for n in names if n == "hairvtk" or n.startswith("hairvtk."))
    return (found | _lazy_modules(path)) - {own, None}


def _is(module: str, top: str) -> bool:
    return module == top or module.startswith(top + ".")


GRAPH = {name: module_imports(path) for name, path in MODULES.items()}


def rank(module: str) -> float:
    """Where ``module`` stands in the order (:data:`LAYERS`, :data:`BESIDE`)."""
    if module in BESIDE:
        return BESIDE[module]
    return LAYERS.index(module.split(".")[1])


def _cycles(graph) -> list:
    """The strongly connected components of more than one module (Tarjan's, iterative)."""
    index, low, on, stack, found, counter = {}, {}, set(), [], [], [0]
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            node, edges = work[-1]
            for nxt in edges:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter[0]
                    counter[0] += 1
                    stack.append(nxt)
                    on.add(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                    break
                if nxt in on:
                    low[node] = min(low[node], index[nxt])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = set()
                    while True:
                        member = stack.pop()
                        on.discard(member)
                        component.add(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(frozenset(component))
    return found


def test_every_module_has_a_place_in_the_order():
    assert all(rank(m) is not None for m in MODULES)
    assert set(BESIDE) <= set(MODULES), sorted(set(BESIDE) - set(MODULES))


@pytest.mark.parametrize("module", sorted(MODULES))
def test_each_import_keeps_the_order(module):
    """A module imports its own layer and the ones before it, never one after, even in a
    function (the groom layer imports no mesh, io, view, sweep or cli)."""
    against = sorted(m for m in GRAPH[module] if rank(m) > rank(module)
                     and (module, m) not in ALLOWED_IMPORTS)
    assert not against, f"{module} imports {against}, after it in the layers {LAYERS}"


def test_no_import_cycle_counting_imports_inside_functions():
    cycles = _cycles(GRAPH)
    unexplained = [sorted(c) for c in cycles if c not in ALLOWED_CYCLES]
    assert not unexplained, f"modules that import each other: {unexplained}"


def test_the_allowed_exceptions_are_still_needed():
    """An exception that no longer happens is taken off its list (the lists only shrink)."""
    for (importer, imported) in ALLOWED_IMPORTS:
        assert imported in GRAPH[importer], (importer, imported)
    assert set(ALLOWED_CYCLES) <= set(_cycles(GRAPH)), "an allowed cycle is gone: remove it"


def test_the_checker_sees_a_cycle_and_an_import_against_the_order():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert _cycles(graph) == [frozenset("abc")]
    assert rank("hairvtk.view.figure") > rank("hairvtk.groom.model")
    body = ast.parse("def f():\n    from ..view.figure import show_groom\n")
    assert any(isinstance(n, ast.ImportFrom) for n in ast.walk(body))  # function bodies


def test_the_groom_layer_reads_no_mesh_file_and_attaches_nothing_itself():
    """Groom.plot/save and Animation.save are bound from above; the classes' own source has
    none of them (as pyvista's DataSet.plot is bound from pyvista/_plot.py)."""
    import hairvtk  # noqa: F401 (binds them)
    from hairvtk.groom.dynamics.animation import Animation
    from hairvtk.groom.model import Groom

    for cls, name in ((Groom, "plot"), (Groom, "save"), (Animation, "save"), (Groom, "surface")):
        member = cls.__dict__[name]
        function = getattr(member, "func", member)
        assert function.__module__ == "hairvtk._conveniences", (cls, name)
    for module in MODULES:
        if module.startswith("hairvtk.groom"):
            assert not {m for m in GRAPH[module]
                        if rank(m) > LAYERS.index("groom")}, module


#: Most lines a module of hairvtk may have (``wc -l``).
MAX_LINES = 700
#: Modules over :data:`MAX_LINES`, each with its reason (the list only shrinks).
LONG_MODULES: dict[str, str] = {}


def test_no_module_is_over_the_line_limit():
    lines = {str(p.relative_to(PACKAGE)): len(p.read_text(encoding="utf-8").splitlines())
             for p in SOURCES}
    over = {name: n for name, n in lines.items() if n > MAX_LINES and name not in LONG_MODULES}
    assert not over, f"modules over {MAX_LINES} lines: {over}"
    done = sorted(name for name in LONG_MODULES if lines.get(name, 0) <= MAX_LINES)
    assert not done, f"no longer over {MAX_LINES} lines, take them off LONG_MODULES: {done}"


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
