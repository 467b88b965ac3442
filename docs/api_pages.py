"""The API reference's pages, written from each package's ``__all__`` at build time.

:func:`write_api_pages` writes one page per package of :data:`API_PACKAGES` (its docstring, then
a table of every name in its ``__all__``) and one page per module (its docstring and the
functions and classes it defines). Each object is documented once, at its *home*: the package
of :data:`API_PACKAGES` nearest to the module that defines it among those that export it (so
``hairvtk.Groom`` is documented as ``hairvtk.groom.Groom``, and the ``hairvtk`` page links
there); module pages leave out what a package page documents. ``tests/test_manual.py`` checks,
without building, that every public name has its entry.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import types
from pathlib import Path

#: The packages whose ``__all__`` is the public API, in the order the reference shows them.
API_PACKAGES = ("hairvtk", "hairvtk.nurbs", "hairvtk.groom", "hairvtk.groom.modifiers",
                "hairvtk.groom.dynamics", "hairvtk.stats", "hairvtk.mesh", "hairvtk.io",
                "hairvtk.view", "hairvtk.sweep")


def public_names(package: str) -> list[str]:
    """The documented names of ``package``: its ``__all__`` without dunder names."""
    module = importlib.import_module(package)
    return [name for name in module.__all__ if not (name.startswith("__") and name.endswith("__"))]


def all_modules() -> list[str]:
    """Every module of hairvtk except ``__main__`` (which runs the command line on import)."""
    import hairvtk

    names = ["hairvtk"] + [info.name for info in pkgutil.walk_packages(hairvtk.__path__, "hairvtk.")
                           if not info.name.endswith("__main__")]
    return sorted(names)


def exported(package: str, name: str):
    """``package.name``, the object itself (a lazily exported function, not a submodule that
    happens to share its name, as ``hairvtk.mesh.polydata`` does once the module is loaded)."""
    module = importlib.import_module(package)
    obj = getattr(module, name)
    if isinstance(obj, types.ModuleType) and hasattr(obj, name):
        obj = getattr(obj, name)
    return obj


def _defined_in(obj) -> str:
    obj = getattr(obj, "fget", obj)
    return getattr(obj, "__module__", None) or ""


def homes() -> dict[int, str]:
    """``id(object) -> "package.name"`` for every public class and function: where it is
    documented (the exporting package nearest to the module that defines it)."""
    found: dict[int, list[str]] = {}
    objects = {}
    for package in API_PACKAGES:
        for name in public_names(package):
            obj = exported(package, name)
            if inspect.isclass(obj) or inspect.isroutine(obj):
                found.setdefault(id(obj), []).append(f"{package}.{name}")
                objects[id(obj)] = obj
    result = {}
    for key, names in found.items():
        module = _defined_in(objects[key])
        prefixed = [n for n in names if module == n.rsplit(".", 1)[0]
                    or module.startswith(n.rsplit(".", 1)[0] + ".")]
        best = max(prefixed or names, key=lambda n: (n.count("."), -names.index(n)))
        # a function named as its module (hairvtk.io.load) is documented on its module's page
        if best in MODULES:
            best = f"{module}.{best.rsplit('.', 1)[1]}"
        result[key] = best
    return result


MODULES = set()


def _kind(obj) -> str:
    if inspect.isclass(obj):
        return "class"
    if inspect.isroutine(obj):
        return "function"
    return "data"


HEADINGS = {"class": "Classes and exceptions", "function": "Functions", "data": "Constants"}


def package_page(package: str, home: dict[int, str]) -> str:
    """The reST of one package's page: documented here, or linked to where it is."""
    module = importlib.import_module(package)
    title = f"``{package}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {package}", "   :no-members:", "",
             f".. currentmodule:: {package}", ""]
    groups = {"class": [], "function": [], "data": []}
    for name in public_names(package):
        groups[_kind(exported(package, name))].append(name)
    for kind in ("class", "function"):
        if not groups[kind]:
            continue
        here, elsewhere = [], []
        for name in groups[kind]:
            where = home.get(id(exported(package, name)), f"{package}.{name}")
            (here if where == f"{package}.{name}" else elsewhere).append(where)
        lines += [HEADINGS[kind], "-" * len(HEADINGS[kind]), ""]
        if here:
            lines += [".. autosummary::", "   :toctree: generated/", "   :nosignatures:", ""]
            lines += [f"   {where.rsplit('.', 1)[1]}" for where in here] + [""]
        if elsewhere:
            lines += ["Also here, documented where they are defined:", "",
                      ".. currentmodule:: None", "", ".. autosummary::", "   :nosignatures:", ""]
            lines += [f"   ~{where}" for where in elsewhere] + [""]
            lines += [f".. currentmodule:: {package}", ""]
    if groups["data"]:
        lines += [HEADINGS["data"], "-" * len(HEADINGS["data"]), ""]
        inline = []
        for name in groups["data"]:
            where = data_home(package, name)
            if where == package:
                inline.append(name)
            else:
                comment = _comment(where, name)
                text = f": {comment}" if comment else ""
                lines += [f"* :data:`{name} <{where}.{name}>`{text}"]
        lines += [""] + member_directives(module, inline)
    exported_names = set(module.__all__)
    others, _ = documented_members(package, home, skip=exported_names)
    if others:
        lines += ["Other names defined here", "------------------------", "",
                  "Not part of the package's ``__all__``; named by the docstrings above.", ""]
        lines += member_directives(module, others)
    if package == "hairvtk":
        lines += ["Version", "-------", "", ".. data:: __version__", "",
                  f"   The version string, ``{module.__version__!r}``.", ""]
    return "\n".join(lines)


def defined_names(module_name: str) -> list[str]:
    """The public names a module's own source defines at its top level, in source order:
    functions, classes, and constants (upper-case names, or any with a ``#:`` comment)."""
    module = importlib.import_module(module_name)
    tree = ast.parse(Path(module.__file__).read_text())
    commented = _commented(module_name)
    names = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.append(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                for leaf in ast.walk(target):
                    if isinstance(leaf, ast.Name) and (leaf.id.isupper() or leaf.id in commented):
                        names.append(leaf.id)
    return [n for n in dict.fromkeys(names) if not n.startswith("_") and hasattr(module, n)]


def documented_members(module_name: str, home: dict[int, str], *, skip=()) -> tuple[list, list]:
    """A module's own public names: (documented on its page, documented at a home elsewhere)."""
    module = importlib.import_module(module_name)
    own, elsewhere = [], []
    for name in defined_names(module_name):
        if name in skip:
            continue
        obj = getattr(module, name)
        where = home.get(id(obj)) if (inspect.isclass(obj) or inspect.isroutine(obj)) else None
        if where is None or where == f"{module_name}.{name}":
            own.append(name)
        else:
            elsewhere.append(where)
    return own, elsewhere


def member_directives(module, names) -> list[str]:
    """autodoc directives for ``names`` of ``module`` (the current module): classes with their
    documented members, functions, and constants (with or without a ``#:`` comment)."""
    lines = []
    for name in names:
        obj = getattr(module, name)
        # a class or function defined elsewhere under a name of this module's
        # (DENSE_DTYPE = np.float32) is one of its constants
        alias = ((inspect.isclass(obj) or inspect.isroutine(obj))
                 and _defined_in(obj) != module.__name__)
        if inspect.isclass(obj) and not alias:
            lines += [f".. autoclass:: {name}", "   :members:", "   :show-inheritance:", ""]
        elif inspect.isroutine(obj) and not alias:
            lines += [f".. autofunction:: {name}", ""]
        elif name in _commented(module.__name__) and not alias:
            lines += [f".. autodata:: {name}", ""]
        else:  # no comment of its own (autodata would show its type's docstring)
            value = repr(obj)
            lines += [f".. py:data:: {name}"] + ([f"   :value: {value}"] if len(value) <= 60
                                                  and "\n" not in value else []) + [""]
    return lines


def data_home(package: str, name: str) -> str:
    """The module that assigns ``package.name`` (a constant) at its top level: the package
    itself, or the deepest of its modules that holds the same object under that name."""
    obj = getattr(importlib.import_module(package), name)
    found = package
    for module_name in all_modules():
        if module_name.startswith(package + ".") and name in defined_names(module_name) \
                and getattr(importlib.import_module(module_name), name) is obj \
                and module_name.count(".") > found.count("."):
            found = module_name
    return found


def _comment(module_name: str, name: str) -> str:
    """The first sentence of a constant's ``#:`` comment (empty without one)."""
    from sphinx.pycode import ModuleAnalyzer

    try:
        lines = ModuleAnalyzer.for_module(module_name).find_attr_docs().get(("", name), [])
    except Exception:
        return ""
    text = " ".join(line.strip() for line in lines).strip()
    return text.split(". ")[0].rstrip(".") + "." if text else ""


def _commented(module_name: str) -> set:
    """The module-level names with a ``#:`` comment."""
    from sphinx.pycode import ModuleAnalyzer

    try:
        docs = ModuleAnalyzer.for_module(module_name).find_attr_docs()
    except Exception:  # no source to read comments from
        return set()
    return {name for (scope, name) in docs if scope == ""}


def module_page(module_name: str, home: dict[int, str]) -> str:
    """The reST of one module's page: its docstring, and its own classes, functions and
    constants unless private (a module whose name starts with ``_`` shows its docstring only)."""
    title = f"``{module_name}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {module_name}"]
    private = any(part.startswith("_") for part in module_name.split("."))
    own, elsewhere = ([], []) if private else documented_members(module_name, home)
    lines += ["   :no-members:", "", f".. currentmodule:: {module_name}", ""]
    lines += member_directives(importlib.import_module(module_name), own)
    if elsewhere:
        lines += [".. currentmodule:: None", "",
                  "Defined here and documented with their package:", "",
                  ".. autosummary::", "   :nosignatures:", ""]
        lines += [f"   ~{where}" for where in elsewhere] + [""]
    return "\n".join(lines)


def modules_index(modules: list[str]) -> str:
    """The reST of the page listing every module."""
    lines = ["Modules", "=======", "",
             "Every module of the package, with its docstring and the functions and classes it "
             "defines: the layers, and what each file is for. What a script needs is on the "
             "package pages; the rest is here for those who work on hairvtk.", "",
             ".. toctree::", "   :maxdepth: 1", ""]
    lines += [f"   modules/{name}" for name in modules] + [""]
    return "\n".join(lines)


def write_api_pages(folder: Path) -> list[Path]:
    """Write the package pages, the module pages and ``modules.rst`` into ``folder`` (a file
    whose text is the same is left alone, so that Sphinx does not read it again)."""
    folder = Path(folder)
    MODULES.update(all_modules())
    home = homes()
    modules = [name for name in all_modules() if name not in API_PACKAGES]
    pages = {f"{package}.rst": package_page(package, home) for package in API_PACKAGES}
    pages["modules.rst"] = modules_index(modules)
    pages.update({f"modules/{name}.rst": module_page(name, home) for name in modules})
    (folder / "modules").mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in pages.items():
        path = folder / name
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
        written.append(path)
    keep = {path.name for path in written if path.parent.name == "modules"}
    for stale in (folder / "modules").glob("*.rst"):
        if stale.name not in keep:
            stale.unlink()
    return written
