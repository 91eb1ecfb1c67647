"""The stored parse tables (``syntax/_tables.py``, ``grammar_tables.json``): current for
``grammar.lark``, and the fast driver over them builds the same trees, spans included,
as lark's own parser on generated programs; a parse needs no lark at all."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path
from typing import Any

from hypothesis import given, settings

from robotschemas.strategies import programs
from robotschemas.syntax import _tables
from robotschemas.syntax import parser as P
from robotschemas.syntax._build import Builder
from robotschemas.syntax.printer import format_program

ROOT = Path(__file__).resolve().parents[2]


def test_the_stored_tables_are_those_of_the_grammar() -> None:
    stored = _tables.load(P.grammar_text())
    assert stored is not None, ("grammar.lark changed: run python tools/grammar_tables.py "
                                "to store its tables")
    # numbered canonically, so the same whatever hash seed lark's analysis ran with
    assert stored == _tables.from_lark(P._parser(), P.grammar_text())


def test_a_changed_grammar_is_not_read_from_the_stored_tables() -> None:
    assert _tables.load(P.grammar_text() + "\n// edited") is None


def test_every_rule_has_a_builder_method_or_is_inlined() -> None:
    stored = _tables.load(P.grammar_text())
    assert stored is not None
    for size, origin, name, expand1, _ in stored["rules"]:
        assert hasattr(Builder, name) or origin.startswith("_") or (expand1 and size == 1), \
            (origin, name)


def test_a_left_recursive_list_grows_in_place() -> None:
    from robotschemas.syntax._fast import _callback, _Tree

    # `__x_star: __x_star "," item`: the list made so far is extended, never copied
    # (copying it on every item made parsing quadratic in the number of statements)
    star = _callback(Builder(), "__x_star", False, [0])
    items: list[Any] = ["a"]
    grown = star([_Tree(items), ",", "b"])
    assert isinstance(grown, _Tree) and grown.children is items
    assert items == ["a", ",", "b"]


def shape(node: Any) -> Any:
    """A node as nested tuples, spans included (equality of nodes ignores spans)."""
    if dataclasses.is_dataclass(node):
        return (type(node).__name__, *(shape(getattr(node, f.name))
                                       for f in dataclasses.fields(node)))
    if isinstance(node, tuple | list):
        return tuple(shape(x) for x in node)
    if isinstance(node, frozenset):
        return tuple(sorted(node))
    return node


def both_drivers(text: str) -> tuple[Any, Any]:
    """The statements as the fast driver and as lark's parser build them."""
    with P._LOCK:
        P._BUILDER.reset("t.rs")
        fast = P._fast().parse(text, "start", lambda _: None)
        P._BUILDER.reset("t.rs")
        slow = P._parser().parse(text, start="start")
        P._BUILDER.reset("t.rs")
    return fast, slow


@settings(max_examples=120)
@given(programs(max_statements=5, max_leaves=6))
def test_the_fast_driver_builds_what_lark_builds(program: Any) -> None:
    text = format_program(program)
    fast, slow = both_drivers(text)
    assert fast == slow
    assert shape(fast) == shape(slow)


def test_the_paper_parses_the_same_with_both_drivers() -> None:
    text = (ROOT / "examples" / "paper.rs").read_text(encoding="utf-8")
    fast, slow = both_drivers(text)
    assert shape(fast) == shape(slow)


def test_parsing_and_checking_need_neither_lark_nor_numpy() -> None:
    code = ("import sys\nfrom robotschemas.cli.main import main\n"
            f"assert main(['check', {str(ROOT / 'examples' / 'paper.rs')!r}]) == 0\n"
            "print(sorted(m for m in ('lark', 'numpy', 'rich', 'matplotlib', "
            "'robotschemas.semantics', 'robotschemas.kernel') if m in sys.modules))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert res.stdout.splitlines()[-1] == "[]"
    code = ("import sys\nfrom robotschemas.cli.main import main\nmain(['--help'])\n"
            "print(sorted(m for m in ('lark', 'numpy', 'robotschemas.syntax.ast') "
            "if m in sys.modules))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert res.stdout.splitlines()[-1] == "[]"
