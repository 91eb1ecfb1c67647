"""The public Hypothesis strategies of ``robotschemas.strategies``."""

from __future__ import annotations

import subprocess
import sys

import pytest
from hypothesis import given

from robotschemas import strategies as S
from robotschemas.syntax import ast as A
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_term
from robotschemas.syntax.printer import format_term

CLOSED_PRIMITIVES = {"NULL", "ABORT", "INF", "STOP", "RAN", "IN", "OUT", "DELAY"}


@given(S.closed_terms())
def test_closed_terms_are_statically_valid(t: A.Term) -> None:
    result = check_program(A.Program((A.Definition(A.Head("T"), t),)))
    assert result.diagnostics == [], (format_term(t), result.diagnostics)
    assert parse_term(format_term(t)) == t


@given(S.closed_terms(max_leaves=10, ins=("i",), outs=("o", "k"), values=(3,)))
def test_closed_terms_use_only_primitives_and_the_given_ports(t: A.Term) -> None:
    for s in A.subterms(t):
        assert not isinstance(s, A.Instance)
        if isinstance(s, A.Primitive):
            assert s.name in CLOSED_PRIMITIVES
            if s.name == "IN":
                assert s.args == (A.Var("i"),)
            if s.name == "OUT":
                assert s.args[0] in (A.Var("o"), A.Var("k"))
                assert s.args[1] == A.Num(3) or isinstance(s.args[1], A.Var)


@given(S.terms(names=("Grip",), ports=("z",), primitives=False))
def test_terms_use_the_given_names(t: A.Term) -> None:
    for s in A.subterms(t):
        assert not isinstance(s, A.Primitive)
        if isinstance(s, A.Instance):
            assert s.name == "Grip"
            assert set(s.ins or ()) | set(s.outs or ()) <= {"z"}
        if isinstance(s, A.Network) and len(s.components) == 1:
            assert s.connect is not None  # else it would print as grouping


@given(S.expressions())
def test_expressions_avoid_what_the_notation_cannot_write(e: A.Expr) -> None:
    stack = [e]
    while stack:
        x = stack.pop()
        if isinstance(x, A.Num):
            assert x.value >= 0 and x.value == x.value and x.value != float("inf")
        if isinstance(x, A.Var):
            assert x.name not in S.RESERVED_NAMES
        if isinstance(x, A.Unary):
            stack.append(x.operand)
        if isinstance(x, A.BinOp):
            stack += [x.left, x.right]
        if isinstance(x, A.Call):
            stack += list(x.args)


@given(S.identifiers())
def test_identifiers_are_names(name: str) -> None:
    assert name not in S.RESERVED_NAMES
    assert parse_term(name) == A.Instance(name)


def test_arguments_are_validated() -> None:
    with pytest.raises(TypeError, match="max_leaves must be a positive int"):
        S.terms(max_leaves=0)
    with pytest.raises(ValueError, match="'NULL' is not a usable name"):
        S.terms(names=("A", "NULL"))
    with pytest.raises(TypeError, match="names must be a non-empty sequence"):
        S.terms(names="A")
    with pytest.raises(ValueError, match="disjoint"):
        S.closed_terms(ins=("a",), outs=("a",))
    with pytest.raises(ValueError, match="non-negative"):
        S.closed_terms(values=(-1,))


def test_the_package_imports_without_hypothesis() -> None:
    code = ("import sys; import robotschemas, robotschemas.syntax.parser, "
            "robotschemas.syntax.check, robotschemas.cli.main; "
            "print('hypothesis' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60)
    assert res.stdout.strip() == "False"
