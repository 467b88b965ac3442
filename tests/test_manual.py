"""The manual's tree is consistent (issue 32), checked without building it.

``scripts/docs.sh`` builds the site with warnings as errors, which catches broken references,
failing examples and notebooks; these are the cheap checks a build does not make: every page
of the user guide links to an example of the gallery that exists, every example draws a
picture and is in a section of the gallery, and every public name (the ``__all__`` of hairvtk
and of each package) has its entry in the API reference.
"""

import ast
import importlib
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
EXAMPLES = ROOT / "examples"
GUIDE = sorted(p for p in (DOCS / "guide").glob("*.md") if p.name != "index.md")
SCRIPTS = sorted(EXAMPLES.glob("*/plot_*.py"))
#: The user guide's pages: the issue's list, and those for capabilities landed since.
TASKS = ["growing", "bases", "grooming", "files", "pipelines", "pictures", "window", "web",
         "path_tracing", "dynamics", "statistics", "comparing", "dataset", "sweeps",
         "determinism"]


def gallery_label(script: Path) -> str:
    """The label sphinx-gallery gives an example's page."""
    return f"sphx_glr_auto_examples_{script.parent.name}_{script.name}"


def example_links(text: str) -> list[str]:
    return re.findall(r"\{ref\}`(sphx_glr_auto_examples_[\w.]+)`", text)


def test_the_guide_has_a_page_for_each_task_in_its_table_of_contents():
    assert [p.stem for p in GUIDE] == sorted(TASKS)
    index = (DOCS / "guide" / "index.md").read_text()
    assert re.findall(r"^(\w+)$", index.split("{toctree}")[1], re.M) == TASKS


@pytest.mark.parametrize("page", GUIDE, ids=lambda p: p.stem)
def test_every_guide_page_links_an_example_that_exists(page):
    labels = {gallery_label(s) for s in SCRIPTS}
    links = example_links(page.read_text())
    assert links, f"{page.name} links no gallery example"
    assert set(links) <= labels, sorted(set(links) - labels)


def test_the_gallery_has_at_least_24_examples_in_its_sections():
    sys.path.insert(0, str(DOCS))
    try:
        tree = ast.parse((DOCS / "conf.py").read_text())
        sections = next(ast.literal_eval(node.value) for node in tree.body
                        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "")
                        == "GALLERY")
    finally:
        sys.path.remove(str(DOCS))
    assert len(SCRIPTS) >= 24
    assert {s.parent.name for s in SCRIPTS} <= set(sections)
    for section in sections:
        assert (EXAMPLES / section / "README.rst").is_file(), section


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_example_has_a_title_and_draws_a_picture(script):
    text = script.read_text()
    docstring = ast.get_docstring(ast.parse(text))
    assert docstring and re.match(r"[^\n]+\n=+\n", docstring.strip() + "\n"), "no title"
    assert ".show()" in text or "plt.show()" in text, "draws no picture"


def test_every_public_name_has_an_api_entry():
    sys.path.insert(0, str(DOCS))
    try:
        api_pages = importlib.import_module("api_pages")
        api_pages.MODULES.update(api_pages.all_modules())
        home = api_pages.homes()
        for package in api_pages.API_PACKAGES:
            page = api_pages.package_page(package, home)
            for name in api_pages.public_names(package):
                obj = api_pages.exported(package, name)
                where = home.get(id(obj))
                if where is None or where == f"{package}.{name}":  # documented on this page
                    assert re.search(rf"^   {re.escape(name)}$|^\.\. auto\w+:: {re.escape(name)}$"
                                     rf"|^\.\. py:data:: {re.escape(name)}$|<\S+\.{name}>`",
                                     page, re.M), f"{package}.{name}"
                else:  # linked to where it is documented, which documents it
                    assert f"~{where}" in page, f"{package}.{name} -> {where}"
                    home_page = (api_pages.package_page(where.rsplit(".", 1)[0], home)
                                 if where.rsplit(".", 1)[0] in api_pages.API_PACKAGES else
                                 api_pages.module_page(where.rsplit(".", 1)[0], home))
                    assert name in home_page, where
    finally:
        sys.path.remove(str(DOCS))
        sys.modules.pop("api_pages", None)


def test_the_command_line_page_is_made_from_the_parser():
    assert "```{hairvtk-cli}" in (DOCS / "cli.md").read_text()
    sys.path.insert(0, str(DOCS / "_ext"))
    try:
        from hairvtk_cli import commands

        from hairvtk.cli import COMMANDS, build_parser

        assert list(commands(build_parser())) == list(COMMANDS)
    finally:
        sys.path.remove(str(DOCS / "_ext"))


#: Words of the user guide's Python blocks that name a file the repository does not have (a
#: public hair model, your own scalp) or open a window: those blocks are not run here.
NOT_HERE = ("wCurly", "strands00001", "scalp.vtp", "style.usda", "show(", "interactive(")
PAGES = GUIDE + [DOCS / "getting_started.md", DOCS / "index.md"]
BLOCKS = [(page, index, block) for page in PAGES
          for index, block in enumerate(re.findall(r"```python\n(.*?)```", page.read_text(), re.S))
          if not any(word in block for word in NOT_HERE)]


@pytest.mark.slow
@pytest.mark.parametrize("page, index, block", BLOCKS,
                         ids=[f"{page.stem}-{index}" for page, index, _ in BLOCKS])
def test_the_manuals_python_blocks_run(page, index, block, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").symlink_to(ROOT / "data")  # the blocks name data/ as from the clone
    exec(compile(block, f"{page.name} block {index}", "exec"), {})
