"""Automaton blocks: basic schemas given by their port automaton."""

from __future__ import annotations

import pytest

from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program

from .helpers import syntax_error


def one(src: str) -> A.Statement:
    prog = parse_program(src, "t.rs")
    assert len(prog.statements) == 1, prog.statements
    return prog.statements[0]


# ----------------------------------------------------------------------------- automata

AUTOMATON = """\
automaton Counter[k](a)(b, c) <r: 0..3> {
    initial s0
    ok s1
    abort s2
    s0 -> s1[v] when v > 0 : a?v, b!v + 1, r := v
    s0 -> s2 : a?0
    s1[n] -> s1[n - 1] : tick
    s1[n] -> s2 : tau
    s0 -> s0 : c!"done"
}
"""


def test_automaton_block() -> None:
    decl = one(AUTOMATON)
    assert isinstance(decl, A.AutomatonDecl)
    assert decl.head == A.Head("Counter", ("k",), ("a",), ("b", "c"),
                               (A.ResultSpec("r", A.RangeDomain(0, 3)),))
    initial, ok, abort, t1, t2, t3, t4, t5 = decl.items
    assert initial == A.AutoInitial(A.StateRef("s0"))
    assert ok == A.AutoFinal("ok", ("s1",))
    assert abort == A.AutoFinal("abort", ("s2",))
    assert t1 == A.AutoTransition(
        A.StatePattern("s0"), A.StateRef("s1", (A.Var("v"),)),
        A.BinOp(">", A.Var("v"), A.Num(0)),
        (A.ReadAction("a", "v"), A.WriteAction("b", A.BinOp("+", A.Var("v"), A.Num(1))),
         A.SetAction("r", A.Var("v"))))
    assert t2.actions == (A.ReadAction("a", None, A.Num(0)),)
    assert t3 == A.AutoTransition(A.StatePattern("s1", ("n",)),
                                  A.StateRef("s1", (A.BinOp("-", A.Var("n"), A.Num(1)),)),
                                  None, (A.TickAction(),))
    assert t4.actions == (A.TauAction(),)
    assert t5.actions == (A.WriteAction("c", A.Str("done")),)


def test_automaton_on_one_line() -> None:
    flat = parse_program("automaton R(a)() { initial s0 ok s1 s0 -> s1 : a?x }")
    long = parse_program("automaton R(a)() {\n initial s0\n ok s1\n s0 -> s1 : a?x\n}")
    assert flat == long


def test_automaton_read_of_negative_and_string_literals() -> None:
    decl = one('automaton R(a)() { initial s0 s0 -> s0 : a?-3 s0 -> s0 : a?"x" }')
    assert isinstance(decl, A.AutomatonDecl)
    assert decl.items[1].actions == (A.ReadAction("a", None, A.Num(-3)),)  # type: ignore
    assert decl.items[2].actions == (A.ReadAction("a", None, A.Str("x")),)  # type: ignore


@pytest.mark.parametrize(("body", "expected"), [
    ("initial s0, s1", (1, 20, "'initial' names exactly one state")),
    ("ok s1[3]", (1, 23, "'ok' lists state names without arguments")),
    ("final s1", (1, 20, "unexpected 'final' in an automaton; expected 'initial', 'ok', "
                         "'abort' or a transition 'state -> state : actions'")),
    ("s0 -> s1 : tau, a?x", (1, 31, "'tau' cannot be combined with other actions")),
    ("s0 -> s1 : jump", (1, 31, "unexpected action 'jump'; expected p?x, p?value, q!expr, "
                                "r := expr, tau or tick")),
    ("s0 -> s1 if x : tau", (1, 29, "unexpected 'if'; expected 'when' or ':'")),
])
def test_automaton_syntax_errors(body: str, expected: tuple[int, int, str]) -> None:
    assert syntax_error("automaton R(a)() { " + body + " }") == expected
