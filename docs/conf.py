"""Sphinx configuration for hairvtk's manual (``scripts/docs.sh`` builds it).

The build runs offline (no intersphinx, nothing fetched) with warnings as errors: a broken
cross-reference, a missing API page, a failing gallery example or notebook fails it. The API
pages are written here from each package's ``__all__`` (:func:`write_api_pages`) before Sphinx
reads its sources, so a new public name gets its page and a removed one loses it.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(DOCS))
sys.path.insert(0, str(DOCS / "_ext"))

# Off-screen through Mesa's EGL before VTK is imported: no X server, no warning.
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
# The gallery's examples run in worker processes too (sphinx-gallery's "parallel"): they read
# these from the environment, and import the scraper from docs/_ext.
os.environ["PYVISTA_BUILDING_GALLERY"] = "true"
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(DOCS / "_ext"), str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
                                       if p])

import pyvista  # noqa: E402
from api_pages import write_api_pages  # noqa: E402

import hairvtk  # noqa: E402

pyvista.BUILDING_GALLERY = True
pyvista.OFF_SCREEN = True
pyvista.set_plot_theme("document")

project = "hairvtk"
author = "the hairvtk developers"
copyright = "2026, the hairvtk developers"  # noqa: A001 (Sphinx's name)
release = version = hairvtk.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinx_gallery.gen_gallery",
    "hairvtk_cli",
    "hairvtk_refs",
]

exclude_patterns = ["_build", "**.ipynb_checkpoints", "jupyter_execute", "api_pages.py", "_ext",
                    "auto_examples/*.ipynb", "auto_examples/**/*.ipynb",
                    "auto_examples/*.py", "auto_examples/**/*.py", "sg_execution_times.rst"]
templates_path = ["_templates"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"

# -- Every reference must resolve ------------------------------------------------------------
nitpicky = True
# Outside packages have no inventory here (the build is offline: no intersphinx), so their
# names are shown as code without a link. Everything of hairvtk's own must resolve.
_OUTSIDE = ("numpy", "np", "scipy", "pyvista", "pv", "vtk", "vtkmodules", "dask", "distributed",
            "pandas", "pd", "matplotlib", "PIL", "trame", "trame_server", "mitsuba", "pxr",
            "imageio", "tqdm", "skimage", "concurrent", "pathlib", "os", "io", "argparse",
            "collections", "typing", "threading", "numbers", "datetime", "json", "re",
            "subprocess", "weakref", "dataclasses", "enum", "functools", "abc",
            *sorted(sys.stdlib_module_names))
nitpick_ignore_regex = [
    (r"py:.*", rf"({'|'.join(_OUTSIDE)})(\..*)?"),
    # Python's own types and exceptions (builtins)
    (r"py:(class|exc|obj|func|data)",
     r"(int|float|str|bytes|bool|dict|list|tuple|set|frozenset|object|type|callable|None|"
     r"Path|PathLike|Exception|ValueError|TypeError|KeyError|OSError|RuntimeError|"
     r"MemoryError|KeyboardInterrupt|UserWarning|Warning|ImportError|FileNotFoundError|"
     r"IndexError|NotImplementedError|ModuleNotFoundError|ArithmeticError|"
     r"ZeroDivisionError|LookupError|StopIteration|AttributeError|IOError|"
     r"Generator|Iterator|Iterable|Sequence|Mapping|Callable)"),
]

# -- Autodoc, autosummary, numpydoc -----------------------------------------------------------
write_api_pages(DOCS / "api")
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"no-value": True}
autodoc_typehints = "none"           # numpydoc's types in the docstrings say it
autodoc_member_order = "bysource"
autodoc_preserve_defaults = True
autodoc_inherit_docstrings = False  # no docstrings of argparse, pyvista or numpy on our pages
add_module_names = False
numpydoc_show_class_members = False  # the class template lists them (autosummary)
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_attributes_as_param_list = True

# Validated at build for every documented public callable of every module (issue 32): a
# docstring with a summary line, Parameters for every argument and none unknown, Returns
# where it returns. A fault fails the build.
numpydoc_validation_checks = {"GL08", "SS01", "PR01", "PR02", "RT01"}

# -- MyST and notebooks -----------------------------------------------------------------------
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath", "attrs_inline"]
myst_heading_anchors = 3
nb_execution_mode = "force"          # every notebook runs at build, top to bottom
nb_execution_timeout = 600
nb_execution_raise_on_error = True   # a failing cell fails the build
nb_execution_show_tb = True
nb_execution_in_temp = False         # from notebooks/, so relative paths hold as for a reader
nb_merge_streams = True

# -- The gallery ------------------------------------------------------------------------------
from hairvtk_gallery import PyvistaScraper  # noqa: E402
from sphinx_gallery.sorting import ExplicitOrder  # noqa: E402

#: The gallery's sections, in the user guide's order (each a folder of examples/).
GALLERY = ["getting_started", "growing", "bases", "grooming", "files", "pictures", "window",
           "pbr", "dynamics", "statistics", "sweeps", "determinism"]
sphinx_gallery_conf = {
    "examples_dirs": ["../examples"],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"__init__\.py",
    "image_scrapers": (PyvistaScraper(), "matplotlib"),
    "abort_on_example_error": True,   # a failing example stops the build
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "subsection_order": ExplicitOrder([f"../examples/{name}" for name in GALLERY]),
    "within_subsection_order": "FileNameSortKey",
    "capture_repr": ("_repr_html_", "__repr__"),
    "remove_config_comments": True,
    "reset_modules": ("matplotlib",),
    "min_reported_time": 1e9,         # times are noisy on these machines: not in the pages
    "write_computation_times": False,
    "show_memory": False,
    "show_signature": False,
    "backreferences_dir": None,
    "thumbnail_size": (400, 300),
    # examples two at a time (these machines have two cores); HAIRVTK_DOCS_JOBS=1 one by one
    "parallel": int(os.environ.get("HAIRVTK_DOCS_JOBS", "2")),
}

# -- HTML -------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"hairvtk {release}"
html_static_path = ["_static"]
html_css_files = ["hairvtk.css"]
html_show_sourcelink = False
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "header_links_before_dropdown": 6,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_context = {"default_mode": "light"}
html_sidebars = {page: [] for page in ("index", "getting_started", "cli", "benchmarks", "changelog",
                                       "architecture", "contributing", "notebooks")}
