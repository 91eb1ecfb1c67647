"""``property`` declarations: parsing, printing, and the static checks
(``syntax/property_check.py``)."""

from __future__ import annotations

import pytest

from robotschemas.errors import RSSyntaxError
from robotschemas.syntax import ast as A
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program
from robotschemas.syntax.printer import format_program

SRC = """port a, b
Relay = IN[a]<v> : OUT[b, v]
property Gives = Relay |= always (a?x -> eventually b!x)  // a comment stays out
property Live = Relay |=mu [true*]<true>true
"""


def test_parse() -> None:
    prog = parse_program(SRC, "p.rs")
    gives, live = [s for s in prog.statements if isinstance(s, A.PropertyDecl)]
    assert gives == A.PropertyDecl("Gives", "Relay", "always (a?x -> eventually b!x)", "ltl")
    assert live == A.PropertyDecl("Live", "Relay", "[true*]<true>true", "mu")
    assert (gives.span.line, gives.span.col) == (3, 1)
    assert (gives.formula_span.line, gives.formula_span.col) == (3, 27)
    assert (live.formula_span.line, live.formula_span.col) == (4, 28)
    assert [c.text for c in prog.comments] == [" a comment stays out"]


def test_print_round_trip() -> None:
    prog = parse_program(SRC, "p.rs")
    text = format_program(prog)
    assert "property Gives = Relay |= always (a?x -> eventually b!x)  // a comment" in text
    assert "property Live = Relay |=mu [true*]<true>true\n" in text
    assert parse_program(text) == prog


def test_a_clean_program_checks() -> None:
    assert check_program(parse_program(SRC, "p.rs")).ok


@pytest.mark.parametrize(("text", "where", "message"), [
    ("T = NULL\nproperty P = T |= true\nproperty P = T |= false\n", (3, 1),
     "duplicate property 'P' (first declared at line 2)"),
    ("property P = Nope |= true\n", (1, 1),
     "property 'P': 'Nope' is not a definition of this program"),
    ("T[n] = DELAY[n]\nproperty P = T |= true\n", (2, 1),
     "property 'P': 'T' takes parameters (n); define a plan without them, e.g. "
     "'T1 = T[1]'"),
    ("T = NULL\nproperty P = T |= eventually (@ok\n", (2, 34),
     "unexpected end of the formula; expected ')'"),
    ("T = NULL\nproperty P = T |=mu [true*]<tick>\n", (2, 34),
     "unexpected end of the formula; expected a formula"),
])
def test_errors(text: str, where: tuple[int, int], message: str) -> None:
    errors = check_program(parse_program(text, "p.rs")).errors
    assert [((d.span.line, d.span.col), d.message) for d in errors] == [(where, message)]


def test_property_is_a_reserved_word() -> None:
    with pytest.raises(RSSyntaxError):
        parse_program("port property\n")


def test_the_declaration_needs_a_formula() -> None:
    with pytest.raises(RSSyntaxError) as e:
        parse_program("T = NULL\nproperty P = T\n")
    assert e.value.message == "unexpected end of line; expected '|=' and a formula"
