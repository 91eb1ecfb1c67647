"""BehaviorTree.CPP's scripting language (``Script``, ``ScriptCondition``, pre- and
post-conditions, ``Precondition``): a parser and an evaluator.

Supported: statements separated by ``;``; assignments ``:=``, ``=``, ``+=``, ``-=``,
``*=``, ``/=``; numbers, ``'strings'`` (or ``"strings"``), ``true``/``false``; blackboard
entries by name (``@name``: the root blackboard); unary ``-`` and ``!``; ``* / + -``,
``..`` (string concatenation), ``< <= > >= == !=``, ``&&``, ``||`` and ``c ? a : b``.
The value of a script is the value of its last statement.

Examples
--------
>>> s = parse_script("x := x + 1; y = x > 2 ? 'big' : 'small'")
>>> s.reads, s.writes
(('x',), ('x', 'y'))
>>> run_script(s, {"x": 2})
({'x': 3, 'y': 'big'}, 'big')
>>> run_script(parse_script("a == 1 && b != 'no'"), {"a": 1, "b": "yes"})[1]
True
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from ..errors import RSRuntimeError
from ..expressions import evaluate
from ..syntax.ast import BinOp, Bool, Num, Str

__all__ = ["Script", "ScriptError", "parse_script", "run_script", "truthy"]

Node = tuple[Any, ...]

TOKEN = re.compile(r"""\s*(?:
    (?P<num>\d+\.\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?|\d+(?:[eE][+-]?\d+)?)
  | (?P<str>'[^']*'|"[^"]*")
  | (?P<name>@?[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>:=|\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||\.\.|[-+*/<>=!?:;()])
)""", re.VERBOSE)
BINARY = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
          "..": 5, "+": 5, "-": 5, "*": 6, "/": 6}
ASSIGN = (":=", "=", "+=", "-=", "*=", "/=")


class ScriptError(Exception):
    """A script that does not parse, or fails when run (an unset entry, a type)."""


@dataclass(frozen=True)
class Script:
    """A parsed script: its statements, the entries it reads and those it writes."""

    text: str
    statements: tuple[Node, ...]
    reads: tuple[str, ...]
    writes: tuple[str, ...]


def _tokens(text: str) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    pos = 0
    text = text.strip()
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            raise ScriptError(f"cannot read {text[pos:pos + 10]!r} in the script")
        kind = m.lastgroup or ""
        out.append((kind, m.group(kind)))
        pos = m.end()
        while pos < len(text) and text[pos].isspace():
            pos += 1
    return out


class _Parser:
    def __init__(self, text: str) -> None:
        self.toks = _tokens(text)
        self.i = 0

    def peek(self) -> tuple[str, str] | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self, op: str | None = None) -> tuple[str, str]:
        t = self.peek()
        if t is None or (op is not None and t[1] != op):
            raise ScriptError(f"expected {op or 'more'} in the script"
                              + (f", found {t[1]!r}" if t else ""))
        self.i += 1
        return t

    def statements(self) -> list[Node]:
        out = []
        while self.peek() is not None:
            if self.peek() == ("op", ";"):
                self.take()
                continue
            out.append(self.statement())
            if self.peek() is not None:
                self.take(";")
        return out

    def statement(self) -> Node:
        t = self.peek()
        nxt = self.toks[self.i + 1] if self.i + 1 < len(self.toks) else None
        if t is not None and t[0] == "name" and nxt is not None and nxt[1] in ASSIGN:
            self.i += 2
            return ("set", nxt[1], t[1].lstrip("@"), self.expr())
        return self.expr()

    def expr(self) -> Node:
        cond = self.binary(1)
        if self.peek() == ("op", "?"):
            self.take()
            a = self.expr()
            self.take(":")
            return ("if", cond, a, self.expr())
        return cond

    def binary(self, level: int) -> Node:
        left = self.unary()
        while True:
            t = self.peek()
            if t is None or t[0] != "op" or BINARY.get(t[1], 0) < level:
                return left
            self.take()
            left = ("bin", t[1], left, self.binary(BINARY[t[1]] + 1))

    def unary(self) -> Node:
        t = self.take()
        if t == ("op", "-"):
            return ("neg", self.unary())
        if t == ("op", "!"):
            return ("not", self.unary())
        if t == ("op", "("):
            e = self.expr()
            self.take(")")
            return e
        if t[0] == "num":
            return ("lit", float(t[1]) if any(c in t[1] for c in ".eE") else int(t[1]))
        if t[0] == "str":
            return ("lit", t[1][1:-1])
        if t[0] == "name":
            if t[1] in ("true", "false"):
                return ("lit", t[1] == "true")
            return ("var", t[1].lstrip("@"))
        raise ScriptError(f"unexpected {t[1]!r} in the script")


def _names(n: Node, reads: list[str], writes: list[str]) -> None:
    kind = n[0]
    if kind == "var":
        if n[1] not in reads:
            reads.append(n[1])
    elif kind == "set":
        if n[1] != ":=" and n[1] != "=" and n[2] not in reads:
            reads.append(n[2])
        _names(n[3], reads, writes)
        if n[2] not in writes:
            writes.append(n[2])
    elif kind in ("bin",):
        _names(n[2], reads, writes)
        _names(n[3], reads, writes)
    elif kind in ("neg", "not"):
        _names(n[1], reads, writes)
    elif kind == "if":
        for c in n[1:]:
            _names(c, reads, writes)


def parse_script(text: str) -> Script:
    """Parse ``text``; :class:`ScriptError` says what is wrong."""
    stmts = _Parser(text).statements()
    if not stmts:
        raise ScriptError("the script is empty")
    reads: list[str] = []
    writes: list[str] = []
    for s in stmts:
        _names(s, reads, writes)
    return Script(text, tuple(stmts), tuple(reads), tuple(writes))


def truthy(v: Any) -> bool:
    """How a script's value counts as a condition (numbers: non-zero)."""
    if isinstance(v, bool):
        return v
    if isinstance(v, int | float):
        return v != 0
    raise ScriptError(f"a condition must be a boolean or a number, got {v!r}")


def _num(v: Any, op: str) -> int | float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ScriptError(f"'{op}' needs numbers, got {v!r}")
    return v


def _eval(n: Node, env: dict[str, Any]) -> Any:
    kind = n[0]
    if kind == "lit":
        return n[1]
    if kind == "var":
        if n[1] not in env:
            raise ScriptError(f"the blackboard entry '{n[1]}' is not set")
        return env[n[1]]
    if kind == "neg":
        return -_num(_eval(n[1], env), "-")
    if kind == "not":
        return not truthy(_eval(n[1], env))
    if kind == "if":
        return _eval(n[2] if truthy(_eval(n[1], env)) else n[3], env)
    if kind == "set":
        value = _eval(n[3], env)
        if n[1] in ("+=", "-=", "*=", "/="):
            value = _binary(n[1][0], _eval(("var", n[2]), env), value)
        env[n[2]] = value
        return value
    op = n[1]
    if op == "&&":
        return truthy(_eval(n[2], env)) and truthy(_eval(n[3], env))
    if op == "||":
        return truthy(_eval(n[2], env)) or truthy(_eval(n[3], env))
    return _binary(op, _eval(n[2], env), _eval(n[3], env))


def _binary(op: str, a: Any, b: Any) -> Any:
    """``a op b``: ``..`` joins as text; the rest as RS's own evaluator does it (numbers,
    string ``+`` and comparisons, exact integer division, a boolean is no number)."""
    if op == "..":
        return f"{a}{b}"
    try:
        return evaluate(BinOp(op, _literal(a), _literal(b)), {})
    except RSRuntimeError as e:
        raise ScriptError(e.message) from None


def _literal(v: Any) -> Num | Str | Bool:
    if isinstance(v, bool):
        return Bool(v)
    if isinstance(v, int | float):
        return Num(v)
    return Str(str(v))


def run_script(script: Script, env: dict[str, Any]) -> tuple[dict[str, Any], Any]:
    """Run ``script`` on a copy of ``env``: the entries afterwards and its value."""
    out = dict(env)
    value: Any = None
    for s in script.statements:
        value = _eval(s, out)
    return out, value
