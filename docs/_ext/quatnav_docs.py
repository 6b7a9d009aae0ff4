"""Sphinx directives of quatnav's documentation, each deriving a page from the code.

- ``quatnav-functions NAME``: the functions of the README table that lists ``NAME``
  (a summary table, then each function in full), so the API reference is grouped as
  the README's tables are; with ``:module: quatnav.dask``, that module's versions.
- ``quatnav-members MODULE``: every name of ``MODULE.__all__``, the same way; with
  ``:others:``, those in no README table.
- The build fails when a public name of a module of `MODULES` is on no page.
- ``quatnav-cli``: the command line, walked from ``quatnav.cli.parser()``.
- ``quatnav-run``: Python code run during the build, shown with what it prints; the
  build fails when it raises. ``:file:`` runs a script of the repository as
  ``__main__`` instead. Code blocks of one page share one namespace and run in the
  repository's root, so paths are those of the README.
- The pages ``index``, ``architecture`` and ``changelog`` are the repository's
  README.md, ARCHITECTURE.md and CHANGELOG.md, their links between these files made
  links between the pages.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import inspect
import io
import os
import re
import runpy
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
# the header of the README's function tables (as tests/test_api.py reads them)
TABLE_HEADER = "| function | shapes | what |"
# the modules whose every public name the API reference shows
MODULES = ("quatnav", "quatnav.vn", "quatnav.interop", "quatnav.dask", "quatnav.simulate")


# the pages that are a file of the repository's root, and the page of each markdown file
ROOT_PAGES = {"index": "README.md", "architecture": "ARCHITECTURE.md", "changelog": "CHANGELOG.md"}
PAGE_OF = {path: f"{page}.md" for page, path in ROOT_PAGES.items()}


def _page_link(match: re.Match[str]) -> str:
    """A markdown link or image target of the repository's root as the target on the site."""
    path, anchor = match.group(1), match.group(2) or ""
    page = PAGE_OF.get(path) or path.removeprefix("docs/")
    return f"]({page}{anchor})"


def root_page(app: Sphinx, docname: str, source: list[str]) -> None:
    """Put the repository file of a root page before the page's own text (its toctree)."""
    path = ROOT_PAGES.get(docname)
    if path:
        app.env.note_dependency(str(ROOT / path))
        text = (ROOT / path).read_text(encoding="utf-8")
        text = re.sub(r"\]\(((?:docs/)?[\w.-]+\.(?:md|png))(#[\w.-]*)?\)", _page_link, text)
        source[0] = text + "\n\n" + source[0]


def readme_tables() -> list[list[str]]:
    """The function names of each function table of the README, in order."""
    tables: list[list[str]] = []
    rows: list[str] | None = None
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.strip() == TABLE_HEADER:
            rows = []
            tables.append(rows)
        elif rows is not None and line.startswith("|"):
            first_cell = line.split("|")[1]
            rows.extend(re.findall(r"`(\w+)\(", first_cell))
        else:
            rows = None
    return tables


def _auto_directive(obj: Any) -> str:
    if inspect.isclass(obj):
        return "autoclass"
    if callable(obj):
        return "autofunction"
    return "autodata"


def _reference(env: BuildEnvironment, module: str, names: list[str]) -> list[str]:
    """reST of a summary table of ``names`` of ``module``, then each one in full.

    The page is read again when the module that defines one of them changes (autodoc
    notes only ``module``'s file, not those of the names it imports).
    """
    mod = importlib.import_module(module)
    if not hasattr(env, "quatnav_shown"):
        env.quatnav_shown = {}
    env.quatnav_shown.setdefault(env.docname, set()).update(f"{module}.{n}" for n in names)
    for name in names:
        source = inspect.getmodule(getattr(mod, name)) or mod
        env.note_dependency(source.__file__)
    lines = [f".. currentmodule:: {module}", "", ".. autosummary::", "   :nosignatures:", ""]
    lines += [f"   {name}" for name in names]
    for name in names:
        obj = getattr(mod, name)
        directive = _auto_directive(obj)
        lines += ["", f".. {directive}:: {name}"]
        if directive == "autoclass":
            lines.append("   :members:")
        elif directive == "autodata" and len(repr(obj)) > 80:
            lines.append("   :no-value:")  # a table: its docstring says what it holds
    return lines


class _Generated(SphinxDirective):
    """A directive whose body is reST made from the code."""

    def rest(self) -> list[str]:
        raise NotImplementedError

    def run(self) -> list[nodes.Node]:
        self.env.note_dependency(__file__)
        container = nodes.section()
        source = self.get_source_info()[0]
        content = StringList(self.rest(), source=source)
        nested_parse_with_titles(self.state, content, container)
        return container.children


class Functions(_Generated):
    """The README table that lists the function named by the argument."""

    required_arguments = 1
    option_spec: ClassVar[dict[str, Callable[[str], Any]]] = {
        "module": directives.unchanged_required
    }

    def rest(self) -> list[str]:
        name = self.arguments[0]
        module = self.options.get("module", "quatnav")
        public = importlib.import_module(module).__all__
        self.env.note_dependency(str(README))
        for names in readme_tables():
            if name in names:
                return _reference(self.env, module, [n for n in names if n in public])
        raise self.error(f"no function table of README.md lists {name}")


class Members(_Generated):
    """Every public name of a module, in the order of its ``__all__``."""

    required_arguments = 1
    option_spec: ClassVar[dict[str, Callable[[str], Any]]] = {"others": directives.flag}

    def rest(self) -> list[str]:
        module = self.arguments[0]
        names = list(importlib.import_module(module).__all__)
        if "others" in self.options:
            self.env.note_dependency(str(README))
            in_tables = {n for table in readme_tables() for n in table}
            names = [n for n in names if n not in in_tables]
        return _reference(self.env, module, names)


# The command line page reads the parser as argparse's own help does: its actions, and
# its formatter for metavars and %(default)s (no public API gives either).


def _option_text(action: argparse.Action, formatter: argparse.HelpFormatter) -> str:
    if not action.option_strings:
        return action.metavar or action.dest
    if action.nargs == 0:
        return ", ".join(action.option_strings)
    metavar = formatter._format_args(action, action.dest.upper())
    return ", ".join(f"{option} {metavar}" for option in action.option_strings)


def _arguments(parser: argparse.ArgumentParser) -> nodes.definition_list:
    formatter = parser._get_formatter()
    items = nodes.definition_list()
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction | argparse._SubParsersAction):
            continue
        term = nodes.term("", "", nodes.literal(text=_option_text(action, formatter)))
        if action.required and action.option_strings:
            term += nodes.Text(" (required)")
        help_text = formatter._expand_help(action) if action.help else ""
        items += nodes.definition_list_item(
            "", term, nodes.definition("", nodes.paragraph(text=help_text))
        )
    return items


def _usage(parser: argparse.ArgumentParser) -> str:
    """The usage lines, wrapped as on a terminal of 72 columns (argparse reads COLUMNS)."""
    columns = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "72"
    try:
        return parser.format_usage().strip()
    finally:
        if columns is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = columns


class Cli(SphinxDirective):
    """Each subcommand of ``quatnav.cli.parser()``: what it does, usage, arguments."""

    def run(self) -> list[nodes.Node]:
        from quatnav import cli

        self.env.note_dependency(__file__)
        self.env.note_dependency(inspect.getsourcefile(cli))
        parser = cli.parser()
        subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        helps = {a.dest: a.help for a in subparsers._choices_actions}
        out: list[nodes.Node] = [nodes.literal_block(text=_usage(parser))]
        for name, sub in subparsers.choices.items():
            section = nodes.section(ids=[f"quatnav-{name}"], names=[f"quatnav {name}"])
            section += nodes.title(text=f"quatnav {name}")
            what = helps.get(name) or ""
            section += nodes.paragraph(text=what[:1].upper() + what[1:] + ".")
            section += nodes.literal_block(text=_usage(sub))
            section += _arguments(sub)
            self.state.document.note_implicit_target(section)
            out.append(section)
        return out


class Run(SphinxDirective):
    """Python code run during the build, shown with its output."""

    has_content = True
    option_spec: ClassVar[dict[str, Callable[[str], Any]]] = {"file": directives.unchanged_required}

    def run(self) -> list[nodes.Node]:
        self.env.note_dependency(__file__)
        namespaces = self.env.temp_data.setdefault("quatnav_run", {})
        namespace = namespaces.setdefault(self.env.docname, {"__name__": "__docs__"})
        script = self.options.get("file")
        if script:
            path = ROOT / script
            self.env.note_dependency(str(path))
            code = path.read_text(encoding="utf-8")
        else:
            code = "\n".join(self.content)
        printed = io.StringIO()
        cwd = os.getcwd()
        try:
            os.chdir(ROOT)
            # numpy's print options as a script sets them end with it
            with (
                np.printoptions(),
                contextlib.redirect_stdout(printed),
                contextlib.redirect_stderr(printed),
            ):
                if script:
                    runpy.run_path(str(path), run_name="__main__")
                else:
                    exec(compile(code, f"<{self.env.docname}>", "exec"), namespace)
        except Exception:
            logger.warning(
                "quatnav-run: the code raised\n%s",
                traceback.format_exc(),
                location=self.get_location(),
            )
        finally:
            os.chdir(cwd)
        shown = nodes.literal_block(code, code, language="python")
        out: list[nodes.Node] = [shown]
        if printed.getvalue():
            out.append(nodes.literal_block(printed.getvalue(), printed.getvalue(), language="text"))
        return out


def check_shown(app: Sphinx, env: BuildEnvironment) -> None:
    """Every public name of `MODULES` is on a page of the API reference."""
    shown = set().union(*getattr(env, "quatnav_shown", {}).values())
    public = {f"{m}.{n}" for m in MODULES for n in importlib.import_module(m).__all__}
    missing = sorted(public - shown)
    if missing:
        logger.warning("public names on no page of the API reference: %s", ", ".join(missing))


def purge(app: Sphinx, env: BuildEnvironment, docname: str) -> None:
    getattr(env, "quatnav_shown", {}).pop(docname, None)


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_directive("quatnav-functions", Functions)
    app.add_directive("quatnav-members", Members)
    app.add_directive("quatnav-cli", Cli)
    app.add_directive("quatnav-run", Run)
    app.connect("source-read", root_page)
    app.connect("env-purge-doc", purge)
    app.connect("env-check-consistency", check_shown)
    return {"parallel_read_safe": False, "env_version": 2}
