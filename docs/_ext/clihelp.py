"""A ``.. cli-help::`` directive: the ``--help`` text of the console script and of each sub-command.

The text comes from :func:`toolbox.cli.build_parser` at build time, so the page always shows the
commands and options the installed code has (a sub-command whose module does not exist yet is
absent, as it is from the console script).
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective

#: the width the help text is wrapped at
COLUMNS = "96"


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps sub-parsers only here
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


class CliHelp(SphinxDirective):
    """Render ``dmp-toolbox --help`` and ``dmp-toolbox COMMAND --help`` for every command."""

    has_content = False

    def run(self) -> list[nodes.Node]:
        from toolbox.cli import build_parser

        previous = os.environ.get("COLUMNS")
        os.environ["COLUMNS"] = COLUMNS
        try:
            parser = build_parser()
            out: list[nodes.Node] = [nodes.literal_block(text=parser.format_help())]
            for name, sub in _subcommands(parser).items():
                section = nodes.section(ids=[nodes.make_id(f"command-{name}")])
                section += nodes.title(text=f"dmp-toolbox {name}")
                section += nodes.literal_block(text=sub.format_help())
                out.append(section)
        finally:
            if previous is None:
                os.environ.pop("COLUMNS", None)
            else:
                os.environ["COLUMNS"] = previous
        return out


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the directive."""
    app.add_directive("cli-help", CliHelp)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
