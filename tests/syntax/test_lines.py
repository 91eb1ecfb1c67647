"""Comments, line ends and statements that span lines (docs/language.md section 2)."""

from __future__ import annotations

import pytest

from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program

from .helpers import syntax_error


def one(src: str) -> A.Statement:
    prog = parse_program(src, "t.rs")
    assert len(prog.statements) == 1, prog.statements
    return prog.statements[0]


# ---------------------------------------------------------------------------- comments

def test_comments_are_kept_with_their_lines() -> None:
    prog = parse_program("// head\nschema A  // trailing\n\n   // indented\nX = A // end\n")
    assert [(c.line, c.text, c.own_line) for c in prog.comments] == [
        (1, " head", True), (2, " trailing", False), (4, " indented", True),
        (5, " end", False)]
    assert prog.blank_lines == frozenset({3})
    assert len(prog.statements) == 2


def test_comment_only_and_empty_programs() -> None:
    assert parse_program("").statements == ()
    assert parse_program("\n\n  \n").statements == ()
    assert parse_program("// nothing\n// at all").statements == ()


def test_a_unicode_line_separator_in_a_comment_does_not_shift_lines() -> None:
    prog = parse_program("schema A // a\u2028b\f\n\nX = A // c\n")
    assert [(c.line, c.own_line) for c in prog.comments] == [(1, False), (3, False)]
    assert prog.blank_lines == frozenset({2})


# ------------------------------------------------------------------ statements and lines

def test_statements_end_at_line_ends() -> None:
    prog = parse_program("schema A\nschema B\nX = A ; B\nY = B")
    assert [type(s).__name__ for s in prog.statements] == [
        "SchemaDecl", "SchemaDecl", "Definition", "Definition"]


@pytest.mark.parametrize("src", [
    "X = (A,\n     B)",                      # an open bracket
    "X = [A,\n B]\n connect { A.x\n -> B.y }",
    "X = A[1,\n 2]",
    "X = A ;\n B",                             # a line ending with a binary operator
    "X = A ##\n B", "X = A #\n B", "X = A :\n B", "X = A ::\n B", "X = A :;\n B",
    "X =\n A ; B",
    "X = A\n ; B",                             # a line starting with a process operator
    "X = A\n## B", "X = A\n # B", "X = A\n : B", "X = A\n :: B", "X = A\n :; B",
    "X = (A, B)\n connect { A.x -> B.y }",   # a line starting with connect / expose
    "X = [A, B]\n connect { A.x -> B.y }\n expose { A.s }",
    "X = A[x +\n 1]", "X = A[x = 2 *\n 3]", "X = A[a and\n b]",
    "X = A\r\n ; B\r\n",
])
def test_statements_spanning_lines(src: str) -> None:
    prog = parse_program(src)
    assert len(prog.statements) == 1
    assert prog == parse_program(" ".join(src.replace("\r", "").split("\n")))


def test_comment_lines_inside_a_statement() -> None:
    prog = parse_program("X = A\n\n  // a comment between\n ; B")
    assert prog == parse_program("X = A ; B")
    assert [c.line for c in prog.comments] == [3]


def test_multi_line_statement_span() -> None:
    d = one("X = A\n  ; B\n  ; C")
    assert (d.span.line, d.span.end_line) == (1, 3)


def test_results_then_equals_needs_a_space() -> None:
    # the lexer takes the longest token: ">=" (and ">==") are comparison operators
    assert syntax_error("X<v>= A<v>")[:2] == (1, 4)
    assert parse_program("X<v> = A<v>") == parse_program("X<v>=A<v>".replace(">=", "> ="))


def test_a_line_end_after_a_complete_term_ends_it() -> None:
    assert syntax_error("X = A\nB") == (2, 2, "unexpected end of input; expected one of "
                                              "'==', '=', '≡'")


def test_a_line_starting_with_connect_must_follow_a_network() -> None:
    line, col, msg = syntax_error("X = A\nconnect { A.x -> B.y }")
    assert (line, col) == (2, 1)
    assert msg.startswith("unexpected 'connect'")
