"""``docs/language.md`` stays true to the code: its examples parse and check."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program

from .helpers import diagnostics

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
PAPER = parse_program((ROOT / "examples" / "paper.rs").read_text(encoding="utf-8"))
PAPER_DEFS = {s.head.name: s for s in PAPER.statements if isinstance(s, A.Definition)}


def blocks() -> list[str]:
    return re.findall(r"```\n(.*?)```", DOC, flags=re.S)


def test_the_automaton_example_is_clean() -> None:
    (block,) = [b for b in blocks() if b.startswith("automaton")]
    assert diagnostics(block) == []
    assert diagnostics(block, "warning") == []


def test_the_line_end_example_is_one_statement_per_definition() -> None:
    (block,) = [b for b in blocks() if b.startswith("Joint7")]
    prog = parse_program(block)
    assert [s.head.name for s in prog.statements] == ["Joint7", "Plan"]  # type: ignore


def paper_rows() -> list[tuple[str, str]]:
    rows = re.findall(r"^\| \((\d+)\) \| (.*) \|$", DOC, flags=re.M)
    return [(n, snippet) for n, text in rows for snippet in re.findall(r"`([^`]+)`", text)]


@pytest.mark.parametrize(("n", "snippet"), paper_rows())
def test_paper_table_rows_match_examples_paper_rs(n: str, snippet: str) -> None:
    m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)(\[[^\]]*\])?(\([^)]*\)\([^)]*\))?(<[^>]*>)?"
                 r" (=|==) ", snippet)
    if m is None or m.group(1) not in PAPER_DEFS:
        return  # a fragment (an equation's sides, a primitive, a remark)
    (stmt,) = parse_program(snippet).statements
    assert stmt == PAPER_DEFS[m.group(1)], f"({n}) differs from examples/paper.rs"


def test_every_paper_equation_has_a_row() -> None:
    numbers = {int(n) for n, _ in paper_rows()}
    assert numbers >= set(range(5, 38)) - {20}
