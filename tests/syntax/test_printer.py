"""The canonical printer: minimal parentheses, round trips, comments kept."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotschemas.strategies import expressions, programs, terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_expr, parse_program, parse_term
from robotschemas.syntax.printer import (
    format_domain,
    format_expr,
    format_program,
    format_statement,
    format_term,
)


@pytest.mark.parametrize(("src", "canonical"), [
    ("(A ## (B ; (C : D)))", "A ## B ; C : D"),
    ("(A # B) # C", "A # B # C"),
    ("A # (B # C)", "A # (B # C)"),
    ("(A ## B) ## C", "(A ## B) ## C"),
    ("A ## (B ## C)", "A ## B ## C"),
    ("(A : B) :: C", "(A : B) :: C"),
    ("A :: (B : C)", "A :: B : C"),
    ("(A ; B) : C", "(A ; B) : C"),
    ("A;B", "A ; B"),
    ("(A,B)connect{A.x->B.y}", "(A, B) connect { A.x -> B.y }"),
    ("[A,B]expose{A.s as s,B.t as u}", "[A, B] expose { A.s, B.t as u }"),
    ("[A] connect {} expose {}", "[A] connect { } expose { }"),
    ("(A) connect {}", "(A) connect { }"),
    ("((A))", "A"),
    ("P[ i=2*x+x^2 ](a,b)( c )< r , s > as p", "P[i = 2 * x + x^2](a, b)(c)<r, s> as p"),
    ("A[]()()<>", "A()()"),
    ("IN[p]<v>:OUT[q,v]", "IN[p]<v> : OUT[q, v]"),
])
def test_canonical_terms(src: str, canonical: str) -> None:
    t = parse_term(src)
    assert format_term(t) == canonical
    assert parse_term(canonical) == t


@pytest.mark.parametrize(("src", "canonical"), [
    ("(a + b) * c", "(a + b) * c"),
    ("a - (b - c)", "a - (b - c)"),
    ("(a - b) - c", "a - b - c"),
    ("2 ^ (-1)", "2^-1"),
    ("(2 ^ 3) ^ 2", "(2^3)^2"),
    ("2 ^ (3 ^ 2)", "2^3^2"),
    ("-(2 ^ 2)", "-2^2"),
    ("(-2) ^ 2", "(-2)^2"),
    ("- - x", "--x"),
    ("not (a and b)", "not (a and b)"),
    ("(not a) and b", "not a and b"),
    ("(a < b) == c", "(a < b) == c"),
    ("a or (b and c)", "a or b and c"),
    ("(a or b) and c", "(a or b) and c"),
    ("f( x ,y )", "f(x, y)"),
    ('"q\\"\\\\\\n\\t"', '"q\\"\\\\\\n\\t"'),
    ("1.50", "1.5"),
    ("1e3", "1000.0"),
    ("TRUE", "TRUE"),
])
def test_canonical_expressions(src: str, canonical: str) -> None:
    e = parse_expr(src)
    assert format_expr(e) == canonical
    assert parse_expr(canonical) == e


def test_values_without_notation_are_refused() -> None:
    with pytest.raises(ValueError, match="has no RS notation"):
        format_expr(A.Num(float("inf")))
    with pytest.raises(TypeError, match="not a bool"):
        format_expr(A.Num(True))
    with pytest.raises(TypeError, match="not a term"):
        format_term("A")  # type: ignore[arg-type]


def test_domains() -> None:
    assert format_domain(A.RangeDomain(-1, 3)) == "-1..3"
    assert format_domain(A.EnumDomain(("red", 3, "two words", "port", "true"))) == \
        '{red, 3, "two words", "port", "true"}'
    assert format_domain(A.BoolDomain()) == "bool"


@pytest.mark.parametrize(("src", "canonical"), [
    ("port a,b:0..3,c", "port a, b: 0..3, c"),
    ("schema Dial()()<v: {a, b}>", "schema Dial()() <v: {a, b}>"),
    ("schema GT", "schema GT"),
    ("schema Locate[m](a)<si>", "schema Locate[m](a) <si>"),  # the input list alone
    ("X(p) = A", "X(p) = A"),
    ("X[a](p)()<v> =A<v>", "X[a](p)()<v> = A<v>"),
    ("S1<x> ≡ Sel<x>", "S1<x> == Sel<x>"),
    ("automaton R(a)(b) { initial s0 ok s1 s0 -> s1 when 1 > 0 : a?v, b!v + 1 }",
     "automaton R(a)(b) {\n    initial s0\n    ok s1\n"
     "    s0 -> s1 when 1 > 0 : a?v, b!(v + 1)\n}"),
])
def test_canonical_statements(src: str, canonical: str) -> None:
    (stmt,) = parse_program(src).statements
    assert format_statement(stmt) == canonical


def test_long_network_definitions_put_their_blocks_on_continuation_lines() -> None:
    src = ("Joint7[i](s)() = [Jpos[i]()(x), Jset(s, x)(u), Jmot[i](u)()] connect "
           "{ Jpos.x -> Jset.x, Jset.u -> Jmot.u } expose { Jset.s as s }")
    text = format_program(parse_program(src))
    assert text == ("Joint7[i](s)() = [Jpos[i]()(x), Jset(s, x)(u), Jmot[i](u)()]\n"
                    "    connect { Jpos.x -> Jset.x, Jset.u -> Jmot.u }\n"
                    "    expose { Jset.s }\n")
    assert parse_program(text) == parse_program(src)


# --------------------------------------------------------------------- comments

def test_format_program_keeps_comments_and_paragraphs() -> None:
    src = ("// header\n\n\n\nschema A   // the A\nschema B\n\n// about X\nX = A\n"
           "  // inside\n  ; B  // last line of X\n// tail\n")
    assert format_program(parse_program(src)) == (
        "// header\n\nschema A  // the A\nschema B\n\n// about X\n// inside\n"
        "X = A ; B  // last line of X\n// tail\n")


def test_comments_inside_an_automaton_move_above_it() -> None:
    src = "automaton R()() {\n  initial s0  // start\n  ok s0\n}  // end\nschema A\n"
    assert format_program(parse_program(src)) == (
        "// start\n// end\nautomaton R()() {\n    initial s0\n    ok s0\n}\nschema A\n")


def test_an_empty_program_formats_to_nothing() -> None:
    assert format_program(parse_program("")) == ""
    assert format_program(parse_program("// only\n")) == "// only\n"


# --------------------------------------------------------------------- properties

@given(terms())
def test_terms_round_trip(t: A.Term) -> None:
    assert parse_term(format_term(t)) == t


@given(expressions())
def test_expressions_round_trip(e: A.Expr) -> None:
    assert parse_expr(format_expr(e)) == e


@given(programs())
def test_programs_round_trip(p: A.Program) -> None:
    text = format_program(p)
    assert parse_program(text) == p


@given(programs(), st.lists(st.tuples(st.integers(0, 40), st.booleans(),
                                      st.text("abc #;", max_size=5)), max_size=5))
def test_formatting_keeps_every_comment_and_is_idempotent(
        p: A.Program, notes: list[tuple[int, bool, str]]) -> None:
    lines = format_program(p).split("\n")[:-1]  # not splitlines: "\x1e" is no line end
    for where, own, text in notes:  # add comments on their own lines or at line ends
        i = min(where, len(lines))
        if own or i == len(lines) or not lines[i].strip():
            lines.insert(i, "//" + text)
        else:
            lines[i] += "  //" + text
    src = "\n".join(lines) + "\n"
    prog = parse_program(src)
    once = format_program(prog)
    again = parse_program(once)
    assert again == prog
    assert sorted(c.text for c in again.comments) == sorted(c.text for c in prog.comments)
    assert format_program(again) == once
