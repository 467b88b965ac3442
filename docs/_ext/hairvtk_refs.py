"""Cross-references to a name by any of its import paths.

A public class or function is documented once, where it is exported
(``hairvtk.view.Scene``), but docstrings also name it, and its methods, by the module that
defines it (``hairvtk.view.scene.Scene.controls``), or by a short name relative to that module
when the docstring is shown on its package's page. When Sphinx finds no target for a Python
reference, this tries, in order:

1. the name relative to the module and class in context, and to the module that defines the
   object the page documents;
2. the object each of those names imports to, documented under another name;
3. for an attribute of a documented class that has no docstring of its own (set in
   ``__init__``), the class;
4. a short name on a package's or module's page (an autosummary row's summary line): the
   documented object of that name under that package or module, or else its parents, the
   nearest if several;
5. a private name (a part starting with ``_``), or any name in a private module's docstring,
   which the reference leaves out on purpose: shown as code, without a link.

Anything else stays unresolved, and the build (``-W``) fails on it.
"""

from __future__ import annotations

import importlib
import inspect


def _walk(obj, parts):
    for part in parts:
        obj = inspect.getattr_static(obj, part) if inspect.isclass(obj) else getattr(obj, part)
    return obj


def locate(dotted: str) -> list:
    """The objects a dotted name can reach: attribute by attribute from its top package (so
    ``hairvtk.io.load`` is the function the package exports), and from the longest importable
    module (so ``hairvtk.io.load.load`` is the function in that module)."""
    parts = dotted.split(".")
    found = []
    try:
        found.append(_walk(importlib.import_module(parts[0]), parts[1:]))
    except Exception:
        pass
    for cut in range(len(parts), 1, -1):
        try:
            module = importlib.import_module(".".join(parts[:cut]))
        except Exception:
            continue
        try:
            found.append(_walk(module, parts[cut:]))
        except Exception:
            pass
        break
    return found


def key(obj):
    """What identifies a class, function, method or property, whatever path reached it."""
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    # a property's or a cached_property's function
    obj = getattr(obj, "fget", None) or getattr(obj, "func", None) or obj
    if inspect.isclass(obj) or inspect.isroutine(obj):
        module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
        if module and qualname:
            return module, qualname
    return None


class Aliases:
    """The ``missing-reference`` handler (see the module's docstring)."""

    def __init__(self):
        self.names = None

    def documented(self, env) -> dict:
        if self.names is None:
            self.names = {}
            for name, entry in env.get_domain("py").objects.items():
                if getattr(entry, "aliased", False):
                    continue
                for obj in locate(name):
                    found = key(obj)
                    if found is not None:
                        self.names.setdefault(found, name)
        return self.names

    def contexts(self, node) -> list[str]:
        """The prefixes a relative name may be relative to."""
        module, cls = node.get("py:module"), node.get("py:class")
        prefixes = []
        if module and cls:
            prefixes.append(f"{module}.{cls}")
        if module:
            prefixes.append(module)
        # the module that defines what this page documents (a docstring shown on a package page)
        page = node.get("refdoc", "").rsplit("/", 1)[-1]
        for context in [f"{module}.{cls}" if module and cls else None, page]:
            for obj in locate(context) if context and context.startswith("hairvtk") else []:
                defined = getattr(getattr(obj, "fget", obj), "__module__", None)
                if defined:
                    qual = getattr(obj, "__qualname__", "")
                    if inspect.isclass(obj) and qual:
                        prefixes.append(f"{defined}.{qual}")
                    prefixes.append(defined)
        return list(dict.fromkeys(prefixes))

    def __call__(self, app, env, node, contnode):
        if node.get("refdomain") != "py":
            return None
        target = node["reftarget"].lstrip("~.")
        domain = env.get_domain("py")
        objects = domain.objects
        candidates = [target] + [f"{prefix}.{target}" for prefix in self.contexts(node)]

        def link(name):
            return domain.resolve_xref(env, node["refdoc"], app.builder, "obj", name, node,
                                       contnode)

        for candidate in candidates:
            if candidate in objects:
                return link(candidate)
        names = self.documented(env)
        for candidate in candidates:
            for obj in locate(candidate):
                found = key(obj)
                if found is not None and found in names:
                    return link(names[found])
        if node.get("reftype") == "attr":  # an attribute of a documented class, without a docstring
            for candidate in candidates:
                owner, _, attribute = candidate.rpartition(".")
                if attribute.startswith("_"):
                    continue
                for obj in locate(owner):
                    found = key(obj) if inspect.isclass(obj) else None
                    if found is not None and found in names:
                        return link(names[found])
        # a name relative to a page's package (an autosummary row's summary): one documented
        # object of that name under the package, the nearest if several
        page = node.get("refdoc", "").rsplit("/", 1)[-1]
        package = node.get("py:module") or (page if page.startswith("hairvtk") else "")
        while package.startswith("hairvtk") and "." not in target:
            near = sorted((name for name in objects if name.endswith("." + target)
                           and name.startswith(package + ".")), key=lambda n: (n.count("."), n))
            if near:
                return link(near[0])
            owners = sorted(name for name, entry in objects.items()
                            if entry.objtype in ("class", "exception")
                            and name.startswith(package + ".")
                            and any(hasattr(obj, target) for obj in locate(name)))
            if node.get("reftype") == "attr" and owners:
                return link(owners[0])  # a class attribute without a docstring: its class
            package = package.rpartition(".")[0]
        private = [part for part in target.split(".") + (node.get("py:module") or "").split(".")
                   if part.startswith("_") and not part.startswith("__")]
        if private:  # a private name, or a name in a private module's docstring: no link
            return contnode
        return None


def setup(app):
    app.connect("missing-reference", Aliases())
    return {"parallel_read_safe": True, "parallel_write_safe": True}
