"""The expression evaluator (``robotschemas.expressions``): values, errors, laws."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

import robotschemas.expressions as X
from robotschemas.errors import RSRuntimeError
from robotschemas.expressions import evaluate, format_value, free_names
from robotschemas.strategies import arithmetic_expressions, expressions
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_expr


def ev(src: str, **env: Any) -> object:
    return evaluate(parse_expr(src), env)


@pytest.mark.parametrize(("src", "value"), [
    ("1 + 2 * 3", 7),
    ("(1 + 2) * 3", 9),
    ("7 - 10", -3),
    ("6 / 3", 2),
    ("7 / 2", 3.5),
    ("-7 % 3", 2),
    ("7.5 % 2", 1.5),
    ("2 ^ 10", 1024),
    ("2 ^ -1", 0.5),
    ("4 ^ 0.5", 2.0),
    ("-2 ^ 2", -4),
    ("(-2) ^ 2", 4),
    ("2 ^ 3 ^ 2", 512),
    ("+3", 3),
    ("1 < 2", True),
    ("2 <= 2", True),
    ("3 > 4", False),
    ("3 >= 4", False),
    ('"abc" < "abd"', True),
    ('"ab" + "c"', "abc"),
    ('"a" == "a"', True),
    ("1 == 1.0", True),
    ("true == 1", False),
    ('1 != "1"', True),
    ("true and not false", True),
    ("false or true", True),
    ("false and 1 / 0 == 0", False),  # and / or short-circuit
    ("true or 1 / 0 == 0", True),
    ("abs(-3)", 3),
    ("min(4, 2, 8)", 2),
    ("max(4)", 4),
    ("floor(2.7)", 2),
    ("ceil(2.1)", 3),
    ("sqrt(16)", 4.0),
    ("log(100)", 2.0),
    ("log(8, 2)", 3.0),
    ("ln(e)", 1.0),
    ("exp(0)", 1.0),
    ("sin(0) + cos(0) + tan(0)", 1.0),
    ("pi", math.pi),
])
def test_values(src: str, value: object) -> None:
    got = ev(src)
    assert got == value
    assert type(got) is type(value)


def test_names_come_from_the_environment_before_constants() -> None:
    assert ev("2*x + x^2", x=3) == 15
    assert ev("pi", pi=3) == 3
    assert ev("e + 0") == math.e


def test_free_names() -> None:
    assert free_names(parse_expr("f(x, y) + x * pi")) == {"x", "y", "pi"}


def test_format_value() -> None:
    assert [format_value(v) for v in (True, False, 3, 2.5, 2.0, "red")] == [
        "true", "false", "3", "2.5", "2.0", "red"]


@pytest.mark.parametrize(("src", "message", "where"), [
    ("foo(1)", "unknown function 'foo' (known: abs, ceil, cos, exp, floor, ln, log, max, "
               "min, sin, sqrt, tan)", "foo(1)"),
    ("1 + sin(1, 2)", "sin() takes 1 argument, got 2", "sin(1, 2)"),
    ("log(1, 2, 3)", "log() takes 1 to 2 arguments, got 3", "log(1, 2, 3)"),
    ("max()", "max() takes 1 or more arguments, got 0", "max()"),
    ("1 / (2 - 2)", "division by zero", "1 / (2 - 2)"),
    ("5 % 0", "modulo by zero", "5 % 0"),
    ("0 ^ -1", "division by zero (0 to a negative power)", "0 ^ -1"),
    ("2 ^ 20000", "exponent too large", "2 ^ 20000"),
    ("(9 ^ 4000) ^ 9999", "number too large", "(9 ^ 4000) ^ 9999"),
    ("1 + 999 ^ 9999", "number too large", "999 ^ 9999"),
    ("2.5e307 * 10 - 1", "number too large", "2.5e307 * 10"),
    ("(10 ^ 4000) * (10 ^ 4000)", "number too large", "(10 ^ 4000) * (10 ^ 4000)"),
    ("(-8) ^ 0.5", "negative number to a fractional power", "(-8) ^ 0.5"),
    ("1 + zz", "unbound name 'zz'", "zz"),
    ('1 + "a"', "'+' needs numbers, got number and string", '1 + "a"'),
    ("true * 2", "'*' needs numbers, got boolean and number", "true * 2"),
    ("not 1", "'not' needs a boolean, got number", "not 1"),
    ('-"a"', "unary '-' needs a number, got string", '-"a"'),
    ("1 and true", "'and' needs booleans, got number", "1"),
    ("false or 2", "'or' needs booleans, got number", "2"),
    ('"a" < 1', "cannot compare string with number using '<'", '"a" < 1'),
    ("true >= false", "cannot compare boolean with boolean using '>='", "true >= false"),
    ("sqrt(-1)", "sqrt() is undefined for these arguments", "sqrt(-1)"),
    ("exp(1000)", "exp(): number too large", "exp(1000)"),
    ('abs("x")', "abs() needs numbers, got string", '"x"'),
])
def test_errors_name_the_fault_and_point_at_it(src: str, message: str, where: str) -> None:
    with pytest.raises(RSRuntimeError) as info:
        ev(src)
    assert info.value.message == message
    span = info.value.span
    start = src.index(where) + 1
    assert (span.line, span.col, span.end_col) == (1, start, start + len(where))


def test_the_evaluator_never_uses_python_eval() -> None:
    source = Path(X.__file__).read_text(encoding="utf-8")
    assert not re.search(r"(?<![\w.])(eval|exec|compile)\(", source)


# ------------------------------------------------------------------------ laws

def reference(e: A.Expr, env: dict[str, int]) -> int | float | None:
    """Python's own arithmetic, as docs/language.md section 8 describes it (None: must fail)."""
    if isinstance(e, A.Num):
        return e.value
    if isinstance(e, A.Var):
        return env[e.name]
    if isinstance(e, A.Unary):
        v = reference(e.operand, env)
        return None if v is None else -v
    assert isinstance(e, A.BinOp)
    a, b = reference(e.left, env), reference(e.right, env)
    if a is None or b is None:
        return None
    if e.op == "+":
        return a + b
    if e.op == "-":
        return a - b
    if e.op == "*":
        return a * b
    if e.op == "^":  # integers stay integral; anything else is a float power
        return a ** b if isinstance(a, int) and isinstance(b, int) else float(a) ** float(b)
    if b == 0:
        return None
    if e.op == "%":
        return a % b
    assert e.op == "/"
    return a // b if isinstance(a, int) and isinstance(b, int) and a % b == 0 else a / b


small = st.integers(-20, 20)


@given(arithmetic_expressions(), small, small)
def test_evaluation_agrees_with_integer_arithmetic(e: A.Expr, x: int, y: int) -> None:
    got = evaluate(e, {"x": x, "y": y})
    assert got == reference(e, {"x": x, "y": y})
    assert type(got) is int


@given(arithmetic_expressions(division=True), small, small)
def test_division_follows_the_rules(e: A.Expr, x: int, y: int) -> None:
    want = reference(e, {"x": x, "y": y})
    if want is None:
        with pytest.raises(RSRuntimeError, match="by zero"):
            evaluate(e, {"x": x, "y": y})
    else:
        got = evaluate(e, {"x": x, "y": y})
        assert got == pytest.approx(want) if isinstance(want, float) else got == want


values = st.one_of(st.integers(-5, 5), st.floats(-10, 10), st.booleans(), st.text(max_size=2))


@given(expressions(), values, values, values)
def test_evaluation_fails_only_with_rs_runtime_errors(e: A.Expr, x: Any, y: Any,
                                                      n: Any) -> None:
    try:
        result = evaluate(e, {"x": x, "y": y, "n": n})
    except RSRuntimeError as err:
        assert err.message
    else:
        assert isinstance(result, int | float | str | bool)


@given(arithmetic_expressions(), small)
def test_comparisons_agree_with_python(e: A.Expr, x: int) -> None:
    v = evaluate(e, {"x": x, "y": 1})
    for op, py in [("<", v < 3), ("<=", v <= 3), (">", v > 3), (">=", v >= 3),
                   ("==", v == 3), ("!=", v != 3)]:
        assert evaluate(A.BinOp(op, e, A.Num(3)), {"x": x, "y": 1}) is py
