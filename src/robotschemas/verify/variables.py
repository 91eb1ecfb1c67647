"""Value variables of LTL properties, bound at their trigger.

In ``always (grasp?x -> eventually release!x)`` the response must carry the value the
grasp carried.  In the smallest subformula ``G`` that contains every use of ``x``, the
first use (an action atom such as ``grasp?x`` at ``G``'s own position, not under a
temporal operator of ``G``) says which value ``x`` has there, so ``G`` becomes
``(grasp?v1 and G[v1]) or ... or (not (grasp?v1 or ...) and G[none])`` over the port's
domain, where ``G[none]`` has every atom that uses ``x`` false.

Examples
--------
>>> from .parse import parse_ltl
>>> from .formula import render
>>> print(render(bind_variables(parse_ltl("p?x -> q!x"), {}, lambda port: (0, 1))))
p?0 and (p?0 -> q!0) or (p?1 and (p?1 -> q!1) or not (false or p?0 or p?1) and (false -> false))
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

from ..errors import RSSyntaxError, Span
from ..expressions import Value, format_value
from . import formula as F

__all__ = ["FORMULA", "bind_variables", "label_value"]

#: where a formula given by itself (not in a file) starts
FORMULA = Span("<formula>", 1, 1, 1, 2)


def label_value(text: str, constants: Mapping[str, Value]) -> Value | None:
    """The value written after a label's ``?``, ``!`` or ``.``: a number, a string in
    quotes, ``true``/``false``, or an enum constant; None for anything else (``_`` or a
    value variable).

    >>> label_value("3", {}), label_value('"dark blue"', {}), label_value("red", {"red": "red"})
    (3, 'dark blue', 'red')
    >>> label_value("x", {}) is None
    True
    """
    if text.startswith('"'):
        body = text[1:-1]
        return body.replace('\\"', '"').replace("\\\\", "\\")
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        pass
    return constants.get(text)


def _is_variable(value_text: str, constants: Mapping[str, Value]) -> bool:
    return value_text != "_" and label_value(value_text, constants) is None


# ------------------------------------------------------------------ variables

def _vars(f: F.Formula, constants: Mapping[str, Value]) -> set[str]:
    if isinstance(f, F.Atom):
        if f.kind == "label":
            value = F.split_label(f.text)[2]
            return {value} if _is_variable(value, constants) else set()
        return set()
    if isinstance(f, F.Unary):
        return _vars(f.arg, constants)
    assert isinstance(f, F.Binary)
    return _vars(f.left, constants) | _vars(f.right, constants)


def _atoms(f: F.Formula, temporal: bool = False) -> Iterator[tuple[F.Atom, bool]]:
    """The atoms of ``f`` left to right, each with whether a temporal operator of ``f``
    lies above it."""
    if isinstance(f, F.Atom):
        yield f, temporal
    elif isinstance(f, F.Unary):
        yield from _atoms(f.arg, temporal or f.op != "not")
    elif isinstance(f, F.Binary):
        t = temporal or f.op in ("until", "unless", "release")
        yield from _atoms(f.left, t)
        yield from _atoms(f.right, t)


def _literal(v: Value) -> str:
    return f'"{v}"' if isinstance(v, str) else format_value(v)


def _substitute(f: F.Formula, var: str, value: Value | None,
                constants: Mapping[str, Value]) -> F.Formula:
    if isinstance(f, F.Atom):
        if f.kind != "label":
            return f
        port, sep, text = F.split_label(f.text)
        if text != var:
            return f
        if value is None:
            return F.Atom("word", "false", col=f.col)
        return F.Atom("label", f"{port}{sep}{_literal(value)}", col=f.col)
    if isinstance(f, F.Unary):
        return F.Unary(f.op, _substitute(f.arg, var, value, constants), f.bound, col=f.col)
    assert isinstance(f, F.Binary)
    return F.Binary(f.op, _substitute(f.left, var, value, constants),
                    _substitute(f.right, var, value, constants), f.bound, col=f.col)


def bind_variables(f: F.Formula, constants: Mapping[str, Value],
                   domain: Callable[[str], tuple[Value, ...]],
                   where: Span = FORMULA) -> F.Formula:
    """``f`` (patterns expanded) with every value variable bound at its trigger (module
    doc); ``domain(port)`` gives the values a variable read on ``port`` can take.

    Variables whose binding subformula lies deeper are bound first, so that copying a
    subformula for each value of one variable never moves another's binding place.
    """
    names = sorted(_vars(f, constants), key=lambda v: (-len(_place(f, v, constants)), v))
    for name in names:
        f = _bind(f, name, constants, domain, where)
    return f


def _place(f: F.Formula, var: str, constants: Mapping[str, Value]) -> list[int]:
    """The path (child indices) to the smallest subformula holding every use of var."""
    path: list[int] = []
    while True:
        if isinstance(f, F.Unary):
            f = f.arg
            path.append(0)
            continue
        if isinstance(f, F.Binary):
            left = var in _vars(f.left, constants)
            right = var in _vars(f.right, constants)
            if left != right:
                f = f.left if left else f.right
                path.append(0 if left else 1)
                continue
        return path


def _bind(f: F.Formula, var: str, constants: Mapping[str, Value],
          domain: Callable[[str], tuple[Value, ...]], where: Span) -> F.Formula:
    if var not in _vars(f, constants):
        return f
    if isinstance(f, F.Unary):
        return F.Unary(f.op, _bind(f.arg, var, constants, domain, where), f.bound,
                       col=f.col)
    if isinstance(f, F.Binary):
        in_left = var in _vars(f.left, constants)
        in_right = var in _vars(f.right, constants)
        if in_left != in_right:
            left = _bind(f.left, var, constants, domain, where) if in_left else f.left
            right = _bind(f.right, var, constants, domain, where) if in_right else f.right
            return F.Binary(f.op, left, right, f.bound, col=f.col)
    # f is the smallest subformula that holds every use of var
    trigger = next((a, t) for a, t in _atoms(f) if a.kind == "label" and
                   F.split_label(a.text)[2] == var)
    atom, temporal = trigger
    if temporal:
        raise RSSyntaxError(
            f"the value variable '{var}' is first used under a temporal operator; bind "
            f"it where the subformula that uses it starts, e.g. always (grasp?{var} -> "
            f"eventually release!{var})",
            Span(where.file, where.line, where.col + atom.col - 1, where.line,
                 where.col + atom.col - 1 + len(atom.text)))
    port, sep, _ = F.split_label(atom.text)
    values = domain(port.rpartition(".")[2])
    # no trigger here, or one whose value is outside the domain: var is none
    triggered: F.Formula = F.Atom("word", "false")
    for v in values:
        triggered = F.Binary("or", triggered, F.Atom("label", f"{port}{sep}{_literal(v)}"))
    out: F.Formula = F.Binary("and", F.Unary("not", triggered),
                              _substitute(f, var, None, constants))
    for v in reversed(values):
        case = F.Binary("and", F.Atom("label", f"{port}{sep}{_literal(v)}"),
                        _substitute(f, var, v, constants))
        out = F.Binary("or", case, out)
    return out
