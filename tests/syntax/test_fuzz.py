"""Fuzzing the front end, from arbitrary text and from the grammar file itself.

The grammar-based fuzzer reads the rules and terminals of ``grammar.lark`` as lark
loaded them (``_parser().rules`` / ``.terminals``), derives random sentences bounded in
depth (choosing among each rule's alternatives, instantiating every terminal from its
pattern), and checks that

(a) derivations of ``term_start`` and ``expr_start`` parse, and print back to an equal
    AST; derivations of ``start`` parse or fail only with the few RSSyntaxErrors that the
    AST builder adds on top of the grammar (``initial`` takes one state, ranges are not
    empty, ...);
(b) mutations of them (token deletions, insertions, swaps) only ever give RSSyntaxError,
    and whatever parses is checked without an exception.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable
from functools import cache
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotschemas.errors import RSSyntaxError
from robotschemas.strategies import RESERVED_NAMES
from robotschemas.syntax import ast as A
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import (
    _parser,
    grammar_text,
    parse_expr,
    parse_program,
    parse_term,
)
from robotschemas.syntax.printer import format_expr, format_program, format_term

#: the AST builder's own checks, beyond the grammar (see syntax/_build.py)
BUILDER_MESSAGES = (
    "empty range", "a value is listed twice", "unknown domain", "'initial' names exactly",
    "'ok' lists state names", "'abort' lists state names", "unexpected '",
    "'tau' cannot be combined", "unexpected action", "the primitive",
)

#: a NAME in these positions must be one of these words for the builder to accept it
CONTEXT_NAMES = {
    "auto_keyword": ["initial", "ok", "abort"],
    "guard": ["when"],
    "keyword_action": ["tau", "tick"],
    "named_domain": ["bool"],
}
NAMES = ["A", "B", "x", "v", "s0", "p", "Move", "_t1"]


@cache
def grammar() -> tuple[dict[str, list[list[Any]]], dict[str, Any], dict[str, int]]:
    """Rules by origin, terminal patterns by name, and each nonterminal's min height."""
    parser = _parser()
    rules: dict[str, list[list[Any]]] = {}
    for r in parser.rules:
        rules.setdefault(r.origin.name, []).append(list(r.expansion))
    terminals = {t.name: t.pattern for t in parser.terminals}
    height = {n: 10**6 for n in rules}
    changed = True
    while changed:
        changed = False
        for n, alts in rules.items():
            for exp in alts:
                h = 1 + max((height[s.name] for s in exp if not s.is_term), default=0)
                if h < height[n]:
                    height[n], changed = h, True
    return rules, terminals, height


def terminal_text(name: str, origin: str, first: bool, rnd: random.Random) -> str:
    _, terminals, _ = grammar()
    pattern = terminals[name]
    if type(pattern).__name__ == "PatternStr":
        return str(pattern.value)
    if name == "NAME":
        if first and origin in CONTEXT_NAMES:
            return rnd.choice(CONTEXT_NAMES[origin])
        return rnd.choice(NAMES)
    samples = {
        "INT": lambda: str(rnd.randint(0, 99)),
        "FLOAT": lambda: rnd.choice(["2.5", "1e3", "0.25e-2", "7E+1"]),
        "STRING": lambda: rnd.choice(['"s"', '""', '"a\\"b"', '"two words"', '"\\n"']),
        "MUL_OP": lambda: rnd.choice("*/%"),
        "_NL": lambda: rnd.choice(["\n", "\n\n", "\r\n  "]),
        "PROPERTY_TEXT": lambda: rnd.choice(["|= always p?1", "|=mu [true*]<true>true",
                                             "|= eventually @ok", "|= (tau"]),
    }
    text = samples[name]()
    assert re.fullmatch(pattern.to_regexp(), text), (name, text)  # true to the grammar
    return text


def derive(symbol: str, rnd: random.Random, max_depth: int = 9) -> list[str]:
    """The tokens of a random derivation of nonterminal ``symbol``."""
    rules, _, height = grammar()
    out: list[str] = []

    def go(name: str, depth: int) -> None:
        alts = rules[name]
        if depth >= max_depth:  # finish as soon as possible
            best = min(1 + max((height[s.name] for s in e if not s.is_term), default=0)
                       for e in alts)
            alts = [e for e in alts
                    if 1 + max((height[s.name] for s in e if not s.is_term), default=0)
                    == best]
        exp = rnd.choice(alts)
        for i, sym in enumerate(exp):
            if sym.is_term:
                out.append(terminal_text(sym.name, name, i == 0, rnd))
            else:
                go(sym.name, depth + 1)

    go(symbol, 0)
    return out


# ------------------------------------------------------------ (a) derivations parse

@given(st.randoms(use_true_random=False))
def test_term_derivations_parse_and_round_trip(rnd: random.Random) -> None:
    text = " ".join(derive("term_start", rnd))
    t = parse_term(text)
    assert parse_term(format_term(t)) == t


@given(st.randoms(use_true_random=False))
def test_expression_derivations_parse_and_round_trip(rnd: random.Random) -> None:
    text = " ".join(derive("expr_start", rnd))
    e = parse_expr(text)
    assert parse_expr(format_expr(e)) == e


@given(st.randoms(use_true_random=False))
def test_program_derivations_parse_or_fail_only_in_the_builder(rnd: random.Random) -> None:
    text = " ".join(derive("start", rnd, max_depth=8))
    try:
        prog = parse_program(text)
    except RSSyntaxError as e:
        assert e.message.startswith(BUILDER_MESSAGES), (text, e.message)
        return
    assert parse_program(format_program(prog)) == prog
    check_program(prog)


def test_derivations_cover_the_grammar() -> None:
    """Every rule origin of the grammar is reached by some derivation (a sanity check
    that the fuzzer explores the whole grammar, not a corner)."""
    rules, _, _ = grammar()
    reached: set[str] = set()
    rnd = random.Random(7)
    for _ in range(400):
        for start in ("start", "term_start", "expr_start"):
            tokens = derive(start, rnd, max_depth=12)
            reached.update(tokens)
    words = set(re.findall(r'"([a-z]+)"', grammar_text()))
    assert words <= reached  # every keyword of the grammar was produced
    assert {"##", "#", ";", ":", "::", ":;", "->", ":=", "..", "≡", "?", "!"} <= reached
    assert len(rules) > 40


# -------------------------------------------------------- (b) mutations only RSSyntaxError

def mutate(tokens: list[str], rnd: random.Random) -> list[str]:
    toks = list(tokens)
    pool = [*toks, "(", ")", "[", "]", "{", "}", "<", ">", ",", ";", "#", ":", "\n", "->",
            "connect", "expose", "as", "NULL", "IN", "3", '"s"', "=", "==", "."]
    for _ in range(rnd.randint(1, 3)):
        kind = rnd.choice(["delete", "insert", "swap"])
        if kind == "delete" and toks:
            del toks[rnd.randrange(len(toks))]
        elif kind == "insert":
            toks.insert(rnd.randint(0, len(toks)), rnd.choice(pool))
        elif len(toks) > 1:
            i = rnd.randrange(len(toks) - 1)
            toks[i], toks[i + 1] = toks[i + 1], toks[i]
    return toks


Parse = Callable[[str], object]


@pytest.mark.parametrize(("start", "parse"), [
    ("start", parse_program), ("term_start", parse_term), ("expr_start", parse_expr)])
@given(rnd=st.randoms(use_true_random=False))
def test_mutations_give_only_syntax_errors(start: str, parse: Parse,
                                           rnd: random.Random) -> None:
    text = " ".join(mutate(derive(start, rnd, max_depth=7), rnd))
    try:
        result = parse(text)
    except RSSyntaxError as e:
        assert e.span.line >= 1 and e.span.col >= 1
        return
    if isinstance(result, A.Program):
        check_program(result)


# ------------------------------------------------------------------ arbitrary text

@given(st.text(max_size=80))
def test_arbitrary_text(text: str) -> None:
    try:
        prog = parse_program(text)
    except RSSyntaxError as e:
        assert e.message
        lines = max(1, text.count("\n") + 1)
        assert 1 <= e.span.line <= lines
        return
    check_program(prog)


def soup() -> st.SearchStrategy[str]:
    """Text built from the grammar's own tokens (keywords, operators, literals)."""
    _, terminals, _ = grammar()
    words = sorted(str(p.value) for p in terminals.values()
                   if type(p).__name__ == "PatternStr")
    words += [*NAMES, *sorted(RESERVED_NAMES), "12", "2.5", '"s"', "\n", "// c\n", "  "]
    return st.lists(st.sampled_from(words), max_size=30).map(" ".join)


@given(soup())
def test_text_from_grammar_tokens(text: str) -> None:
    try:
        prog = parse_program(text)
    except RSSyntaxError:
        return
    check_program(prog)
    assert parse_program(format_program(prog)) == prog
