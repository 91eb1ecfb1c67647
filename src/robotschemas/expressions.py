"""The expression evaluator (parameters such as ``P[i = 2*x + x^2]``; docs/language.md
section 8).

Values are ``int``, ``float``, ``str`` and ``bool``.  The evaluator is the project's own
tree walk: Python's ``eval`` is never used.  Every failure is an
:class:`~robotschemas.errors.RSRuntimeError` carrying the span of the faulty part.

Rules: ``/`` gives an ``int`` when the division is exact and a ``float`` otherwise;
``%`` and ``^`` keep integers integral where they can; ``and``, ``or`` and ``not`` take
booleans only; comparisons ``< <= > >=`` need two numbers or two strings; ``==`` and
``!=`` compare any two values (a boolean never equals a number).  Names are looked up in
the environment first, then among the constants ``pi`` and ``e``.

Examples
--------
>>> from .syntax.parser import parse_expr
>>> evaluate(parse_expr("2*x + x^2"), {"x": 3})
15
>>> evaluate(parse_expr("7 / 2"), {}), evaluate(parse_expr("6 / 3"), {})
(3.5, 2)
>>> evaluate(parse_expr("max(1, 4, 2) == 4 and not false"), {})
True
>>> evaluate(parse_expr("1 / 0"), {})
Traceback (most recent call last):
...
robotschemas.errors.RSRuntimeError: division by zero
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from typing import Any

from .errors import RSRuntimeError
from .syntax import ast as A

__all__ = ["CONSTANTS", "FUNCTIONS", "Value", "evaluate", "format_value", "free_names"]

Value = int | float | str | bool

CONSTANTS: dict[str, Value] = {"pi": math.pi, "e": math.e}


def _log(*args: float) -> float:
    if len(args) == 1:
        return math.log10(args[0])
    return math.log(args[0], args[1])


#: name -> (minimum arity, maximum arity or None for variadic, implementation)
FUNCTIONS: dict[str, tuple[int, int | None, Callable[..., Value]]] = {
    "sin": (1, 1, math.sin),
    "cos": (1, 1, math.cos),
    "tan": (1, 1, math.tan),
    "exp": (1, 1, math.exp),
    "ln": (1, 1, math.log),
    "log": (1, 2, _log),
    "sqrt": (1, 1, math.sqrt),
    "abs": (1, 1, abs),
    "min": (1, None, lambda *args: min(args)),  # min(4) is 4, not "4 is not iterable"
    "max": (1, None, lambda *args: max(args)),
    "floor": (1, 1, math.floor),
    "ceil": (1, 1, math.ceil),
}


def format_value(v: Value) -> str:
    """Values as labels and messages show them: ``true``, ``3``, ``2.5``, ``red``."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e15:
        return repr(v)
    return str(v)


def free_names(e: A.Expr) -> set[str]:
    """The names an expression reads (constants and function names excluded)."""
    return {v.name for v in A.expr_vars(e)}


def _is_number(v: Value) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _type_name(v: Value) -> str:
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, str):
        return "string"
    return "number"


def evaluate(e: A.Expr, env: Mapping[str, Value]) -> Value:
    """Evaluate ``e`` with the names bound in ``env``."""
    if isinstance(e, A.Num | A.Str | A.Bool):
        return e.value
    if isinstance(e, A.Var):
        if e.name in env:
            return env[e.name]
        if e.name in CONSTANTS:
            return CONSTANTS[e.name]
        raise RSRuntimeError(f"unbound name '{e.name}'", e.span)
    if isinstance(e, A.Unary):
        v = evaluate(e.operand, env)
        if e.op == "not":
            if not isinstance(v, bool):
                raise RSRuntimeError(f"'not' needs a boolean, got {_type_name(v)}", e.span)
            return not v
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise RSRuntimeError(f"unary '{e.op}' needs a number, got {_type_name(v)}", e.span)
        return -v if e.op == "-" else +v
    if isinstance(e, A.BinOp):
        return _representable(_binop(e, env), e)
    if isinstance(e, A.Call):
        return _call(e, env)
    raise TypeError(f"not an expression: {e!r}")


def _binop(e: A.BinOp, env: Mapping[str, Value]) -> Value:
    op = e.op
    if op in ("and", "or"):
        left = evaluate(e.left, env)
        if not isinstance(left, bool):
            raise RSRuntimeError(f"'{op}' needs booleans, got {_type_name(left)}", e.left.span)
        if (op == "and" and not left) or (op == "or" and left):
            return left
        right = evaluate(e.right, env)
        if not isinstance(right, bool):
            raise RSRuntimeError(
                f"'{op}' needs booleans, got {_type_name(right)}", e.right.span
            )
        return right
    a = evaluate(e.left, env)
    b = evaluate(e.right, env)
    if op == "==":
        return _same(a, b)
    if op == "!=":
        return not _same(a, b)
    if op in ("<", "<=", ">", ">="):
        if not ((_is_number(a) and _is_number(b)) or (isinstance(a, str) and isinstance(b, str))):
            raise RSRuntimeError(
                f"cannot compare {_type_name(a)} with {_type_name(b)} using '{op}'", e.span
            )
        return _ORDER[op](a, b)
    if op == "+" and isinstance(a, str) and isinstance(b, str):
        return a + b
    if not (_is_number(a) and _is_number(b)):
        raise RSRuntimeError(
            f"'{op}' needs numbers, got {_type_name(a)} and {_type_name(b)}", e.span
        )
    x: int | float = a if isinstance(a, float) else int(a)
    y: int | float = b if isinstance(b, float) else int(b)
    try:
        if op == "+":
            return x + y
        if op == "-":
            return x - y
        if op == "*":
            return x * y
        if op == "/":
            if y == 0:
                raise RSRuntimeError("division by zero", e.span)
            if isinstance(x, int) and isinstance(y, int) and x % y == 0:
                return x // y
            return x / y
        if op == "%":
            if y == 0:
                raise RSRuntimeError("modulo by zero", e.span)
            return x % y
        if op == "^":
            if isinstance(x, int) and isinstance(y, int) and y >= 0:
                if y > 10_000:
                    raise RSRuntimeError("exponent too large", e.span)
                if abs(x) > 1 and (abs(x).bit_length() - 1) * y > _MAX_BITS:
                    raise RSRuntimeError("number too large", e.span)
                return int(x**y)
            if x == 0 and y < 0:
                raise RSRuntimeError("division by zero (0 to a negative power)", e.span)
            power: object = float(x) ** float(y)
            if not isinstance(power, float):
                raise RSRuntimeError("negative number to a fractional power", e.span)
            return power
    except OverflowError:
        raise RSRuntimeError("number too large", e.span) from None
    raise RSRuntimeError(f"unknown operator '{op}'", e.span)


#: the largest integer a result may be (in bits), so that every value can be written
#: out in decimal (Python converts at most 4,300 digits, about 14,284 bits);
#: ``(10^6)^10000`` is refused at once rather than computed for minutes
_MAX_BITS = 14_000


def _representable(v: Value, e: A.Expr) -> Value:
    """``v``, unless it is an infinite or NaN float or an integer past ``_MAX_BITS``
    (``1e308 * 10``, ``(10^4000) * (10^4000)``): those are "number too large"."""
    if isinstance(v, float) and not math.isfinite(v):
        raise RSRuntimeError("number too large", e.span)
    if isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > _MAX_BITS:
        raise RSRuntimeError("number too large", e.span)
    return v

_ORDER: dict[str, Callable[[Any, Any], bool]] = {
    "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
}


def _same(a: Value, b: Value) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if _is_number(a) and _is_number(b):
        return a == b
    return type(a) is type(b) and a == b


def _call(e: A.Call, env: Mapping[str, Value]) -> Value:
    spec = FUNCTIONS.get(e.func)
    if spec is None:
        known = ", ".join(sorted(FUNCTIONS))
        raise RSRuntimeError(f"unknown function '{e.func}' (known: {known})", e.span)
    lo, hi, fn = spec
    n = len(e.args)
    if n < lo or (hi is not None and n > hi):
        want = str(lo) if hi == lo else (f"{lo} or more" if hi is None else f"{lo} to {hi}")
        plural = "" if want == "1" else "s"
        raise RSRuntimeError(
            f"{e.func}() takes {want} argument{plural}, got {n}", e.span
        )
    args = [evaluate(a, env) for a in e.args]
    for a, node in zip(args, e.args, strict=True):
        if not _is_number(a):
            raise RSRuntimeError(f"{e.func}() needs numbers, got {_type_name(a)}", node.span)
    try:
        result: Value = fn(*args)
    except (ValueError, ZeroDivisionError):
        raise RSRuntimeError(f"{e.func}() is undefined for these arguments", e.span) from None
    except OverflowError:
        raise RSRuntimeError(f"{e.func}(): number too large", e.span) from None
    return result
