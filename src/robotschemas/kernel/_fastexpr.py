"""Expressions compiled once per plan: names and literals become direct look-ups, and
everything else goes through the project's evaluator (never Python's ``eval``), so
results and error messages are exactly those of :func:`robotschemas.expressions.evaluate`.

Examples
--------
>>> from ..syntax.parser import parse_expr
>>> f = compile_expr(parse_expr("v"))
>>> f({"v": 3}), compile_expr(parse_expr("2 * x + 1"))({"x": 4})
(3, 9)
>>> compile_expr(parse_expr("i < n"))({"i": 1, "n": 2}), compile_expr(parse_expr("a + b"))(
...     {"a": "x", "b": "y"})
(True, 'xy')
>>> compile_expr(parse_expr("pi"))({}) > 3
True
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping

from ..errors import RSRuntimeError
from ..expressions import CONSTANTS, Value, evaluate
from ..syntax import ast as A

__all__ = ["Compiled", "compile_expr"]

Compiled = Callable[[Mapping[str, Value]], Value]


def compile_expr(e: A.Expr) -> Compiled:
    """A function of the environment that evaluates ``e``."""
    if isinstance(e, A.Num | A.Str | A.Bool):
        value = e.value

        def literal(env: Mapping[str, Value]) -> Value:
            return value

        return literal
    if isinstance(e, A.Var):
        name = e.name
        constant = CONSTANTS.get(name)
        span = e.span

        def var(env: Mapping[str, Value]) -> Value:
            try:
                return env[name]
            except KeyError:
                if constant is not None:
                    return constant
                raise RSRuntimeError(f"unbound name '{name}'", span) from None

        return var

    if isinstance(e, A.BinOp) and e.op in _INT_OPS:
        left, right, op = compile_expr(e.left), compile_expr(e.right), _INT_OPS[e.op]

        def binop(env: Mapping[str, Value]) -> Value:
            try:
                a, b = left(env), right(env)
            except RSRuntimeError:
                return evaluate(e, env)
            if type(a) is int and type(b) is int:  # exactly the evaluator's int results
                return op(a, b)
            return evaluate(e, env)

        return binop

    def general(env: Mapping[str, Value]) -> Value:
        return evaluate(e, env)

    return general


#: integer operations whose result the evaluator computes the same way (no division)
_INT_OPS: dict[str, Callable[[int, int], Value]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "<": operator.lt,
    "<=": operator.le, ">": operator.gt, ">=": operator.ge, "==": operator.eq,
    "!=": operator.ne,
}
