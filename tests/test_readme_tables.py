"""The README's function tables against the package: the same functions, parameters and shapes.

Every public function of quatnav is in a table of README.md whose header is
``| function | shapes | what |``, every entry of those tables is a public function,
the parameters written there are the function's (``out=``, which every array function
takes, left out), and the shapes are the core signature of the gufunc it wraps.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import quatnav as qn
from quatnav import _api

README = Path(__file__).resolve().parents[1] / "README.md"
HEADER = "| function | shapes | what |"


def readme_rows() -> list[tuple[list[tuple[str, str]], str]]:
    """Each row of the function tables: its ``(name, parameters)`` entries and shapes."""
    rows = []
    in_table = False
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.strip() == HEADER:
            in_table = True
            continue
        if not line.startswith("|"):
            in_table = False
        if not in_table or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        entries = re.findall(r"`(\w+)\(([^`]*)\)`", cells[0])
        assert entries, f"no function in the README row {line!r}"
        rows.append((entries, cells[1]))
    return rows


def stated_parameters(func: Callable[..., Any]) -> str:
    """The parameters of ``func`` as the README writes them: no annotations, no out."""
    sig = inspect.signature(func)
    params = [p.replace(annotation=p.empty) for p in sig.parameters.values() if p.name != "out"]
    text = str(sig.replace(parameters=params, return_annotation=sig.empty))
    return text[1:-1].replace("'", '"')


def expected_shapes(funcs: list[Callable[..., Any]]) -> str:
    """The README's spelling of the core signatures of ``funcs``: one signature, or
    ``a<->b`` for a pair of inverses."""
    signatures = [_api.signature(f) for f in funcs]
    if len(set(signatures)) == 1:
        return signatures[0]
    forward, backward = signatures
    ins, outs = forward.split("->")
    assert backward == f"{outs}->{ins}", f"{forward} and {backward} are no pair of inverses"
    return f"{ins}<->{outs}"


ROWS = readme_rows()
PUBLIC = {name for name in qn.__all__ if callable(getattr(qn, name))}


def test_readme_has_the_function_tables() -> None:
    assert len(ROWS) >= 20


def test_every_public_function_is_in_a_readme_table() -> None:
    listed = {name for entries, _ in ROWS for name, _ in entries}
    assert PUBLIC - listed == set(), "public functions missing from the README tables"
    assert listed - PUBLIC == set(), "README table entries that are no public function"


@pytest.mark.parametrize(
    ("name", "params"), [e for entries, _ in ROWS for e in entries], ids=lambda x: str(x)
)
def test_readme_parameters_are_the_functions(name: str, params: str) -> None:
    assert params == stated_parameters(getattr(qn, name))


def backed(entries: list[tuple[str, str]]) -> bool:
    """Whether the functions of a row wrap gufuncs (random, resample and the thread
    settings do not: the README's shapes of those are prose)."""
    kinds = {hasattr(getattr(qn, name), "gufunc") for name, _ in entries}
    assert len(kinds) == 1, f"{entries}: a row mixes gufunc-backed functions and others"
    return kinds.pop()


GUFUNC_ROWS = [(entries, shapes) for entries, shapes in ROWS if backed(entries)]


def test_most_rows_state_gufunc_shapes() -> None:
    assert len(GUFUNC_ROWS) >= len(ROWS) - 3


@pytest.mark.parametrize(
    ("entries", "shapes"),
    GUFUNC_ROWS,
    ids=[",".join(n for n, _ in entries) for entries, _ in GUFUNC_ROWS],
)
def test_readme_shapes_are_the_gufunc_signatures(
    entries: list[tuple[str, str]], shapes: str
) -> None:
    funcs = [getattr(qn, name) for name, _ in entries]
    assert shapes.replace(" ", "") == expected_shapes(funcs)
