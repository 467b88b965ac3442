"""Every public function and method of hairvtk.view, hairvtk.io and hairvtk.groom has numpydoc
``Parameters`` and ``Returns`` (or ``Yields``) sections.

Public: what the ``__all__`` of the packages in ``PACKAGES`` exports from those three, and
the public methods (plain, class and static) of the classes among it. ``Parameters`` is
needed when the signature has parameters besides ``self`` and ``cls``; ``Returns`` (or
``Yields``) when the body returns a value (``return x``, not a bare ``return`` or
``return None``) or yields. Properties are not required.
"""

import ast
import importlib
import inspect
import textwrap

#: The packages whose ``__all__`` is checked.
PACKAGES = ("hairvtk", "hairvtk.view", "hairvtk.io", "hairvtk.groom", "hairvtk.groom.modifiers",
            "hairvtk.groom.dynamics")
#: The modules whose public callables need the sections.
CHECKED = ("hairvtk.view", "hairvtk.io", "hairvtk.groom")


def _returns_or_yields(function) -> bool:
    """Whether ``function``'s own body (not a nested function's) returns a value or yields."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(function)))
    definition = tree.body[0]
    todo = list(ast.iter_child_nodes(definition))
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, (ast.Yield, ast.YieldFrom)):
            return True
        if isinstance(node, ast.Return) and node.value is not None and not (
                isinstance(node.value, ast.Constant) and node.value.value is None):
            return True
        todo.extend(ast.iter_child_nodes(node))
    return False


def _missing(function) -> list:
    """The sections ``function`` needs and lacks."""
    doc = inspect.getdoc(function) or ""
    headings = {line.strip() for line in doc.splitlines()}
    source = inspect.unwrap(function)  # a contextmanager's generator, not contextlib's helper
    parameters = [p for p in inspect.signature(source).parameters if p not in ("self", "cls")]
    lack = []
    if parameters and "Parameters" not in headings:
        lack.append("Parameters")
    if _returns_or_yields(source) and not headings & {"Returns", "Yields"}:
        lack.append("Returns")
    return lack


def _public_callables():
    """``(name, function)`` of every public function and method, each once."""
    seen = set()
    for package in PACKAGES:
        module = importlib.import_module(package)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if not (getattr(obj, "__module__", None) or "").startswith(CHECKED):
                continue
            if inspect.isfunction(obj):
                members = [(f"{obj.__module__}.{obj.__qualname__}", obj)]
            elif inspect.isclass(obj):
                members = []
                for key, value in vars(obj).items():
                    if key.startswith("_"):
                        continue
                    if isinstance(value, (classmethod, staticmethod)):
                        value = value.__func__
                    if inspect.isfunction(value):
                        members.append((f"{obj.__module__}.{obj.__qualname__}.{key}", value))
            else:
                continue
            for qualified, function in members:
                if qualified not in seen:
                    seen.add(qualified)
                    yield qualified, function


def test_public_functions_have_parameters_and_returns_sections():
    callables = list(_public_callables())
    assert len(callables) > 100  # the walk found them (view, io, groom and its subpackages)
    offenders = [f"{name}: {', '.join(lack)}" for name, function in callables
                 if (lack := _missing(function))]
    assert not offenders, ("numpydoc sections missing (Parameters where there are arguments, "
                           "Returns or Yields where a value is returned):\n  "
                           + "\n  ".join(offenders))
