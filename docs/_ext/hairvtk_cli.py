"""The command-line reference, generated from :func:`hairvtk.cli.build_parser`.

``.. hairvtk-cli::`` writes a section for ``hairvtk`` and for each of its commands, in the
parser's order, with its ``--help`` text exactly as the command prints it (argparse's own
formatting at 100 columns), so the page cannot drift from ``--help``. Help text is shown as
it is, not read as reST (the option help is plain text).
"""

from __future__ import annotations

import argparse
import os

from docutils import nodes
from sphinx.util.docutils import SphinxDirective


def _help(parser: argparse.ArgumentParser) -> str:
    previous = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"
    try:
        return parser.format_help()
    finally:
        if previous is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = previous


def commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """``name -> subparser`` of ``parser``'s commands, in its order."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


class CommandLine(SphinxDirective):
    """``.. hairvtk-cli::``: the reference of every command."""

    has_content = False

    def run(self):
        from hairvtk.cli import build_parser

        parser = build_parser()
        result = []
        for name, sub in [("hairvtk", parser)] + [(f"hairvtk {n}", p)
                                                   for n, p in commands(parser).items()]:
            section = nodes.section(ids=[nodes.make_id(f"cli {name}")])
            section += nodes.title(text=name)
            text = _help(sub)
            section += nodes.literal_block(text, text, language="text")
            result.append(section)
        return result


def setup(app):
    app.add_directive("hairvtk-cli", CommandLine)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
