"""The canonical pretty-printer: minimal parentheses, one spelling per construct.

``parse_term(format_term(t)) == t`` for every term ``t`` (a property test checks it),
and :func:`format_program` re-emits a file with its comments so ``rs fmt`` loses nothing.

Examples
--------
>>> from .parser import parse_term
>>> format_term(parse_term("(A ## (B ; (C : D)))"))
'A ## B ; C : D'
>>> format_term(parse_term("(A # B) # C"))
'A # B # C'
>>> format_term(parse_term("A # (B # C)"))
'A # (B # C)'
>>> format_term(parse_term("(A : B) :: C"))
'(A : B) :: C'
"""

from __future__ import annotations

import re

from . import ast as A

__all__ = [
    "RESERVED_WORDS",
    "format_domain",
    "format_expr",
    "format_program",
    "format_statement",
    "format_term",
    "term_level",
]

RESERVED_WORDS = frozenset(
    {"port", "schema", "automaton", "property", "connect", "expose", "as", "and", "or",
     "not"}
)
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

# term precedence: larger binds tighter (docs/language.md section 6)
_TERM_LEVEL = {"#": 2, "##": 3, ";": 4, ":": 5, "::": 5, ":;": 5}
_LEFT_ASSOC = {"#"}
_PRIMARY = 6


def term_level(t: A.Term) -> int:
    """Binding strength of ``t``'s outermost construct (6 for primaries)."""
    return _TERM_LEVEL[t.op] if isinstance(t, A.Compose) else _PRIMARY


def format_term(t: A.Term) -> str:
    """The canonical text of a term."""
    if isinstance(t, A.Compose):
        level = _TERM_LEVEL[t.op]
        left_min = level if t.op in _LEFT_ASSOC else level + 1
        right_min = level + 1 if t.op in _LEFT_ASSOC else level
        return f"{_wrap(t.left, left_min)} {t.op} {_wrap(t.right, right_min)}"
    if isinstance(t, A.Instance):
        out = t.name
        if t.args:
            out += "[" + ", ".join(_format_arg(a) for a in t.args) + "]"
        if t.ins is not None or t.outs is not None:
            out += "(" + ", ".join(t.ins or ()) + ")(" + ", ".join(t.outs or ()) + ")"
        if t.results:
            out += "<" + ", ".join(t.results) + ">"
        if t.label is not None:
            out += f" as {t.label}"
        return out
    if isinstance(t, A.Primitive):
        out = t.name
        if t.args:
            out += "[" + ", ".join(format_expr(a) for a in t.args) + "]"
        if t.results:
            out += "<" + ", ".join(t.results) + ">"
        if t.label is not None:
            out += f" as {t.label}"
        return out
    if isinstance(t, A.Network | A.Assemblage):
        inner = ", ".join(format_term(c) for c in t.components)
        out = f"({inner})" if isinstance(t, A.Network) else f"[{inner}]"
        return " ".join([out, *_blocks(t)])
    raise TypeError(f"not a term: {t!r}")


def _blocks(t: A.Network | A.Assemblage) -> list[str]:
    """The ``connect { }`` and ``expose { }`` blocks of a concurrent term."""
    out = []
    if t.connect is not None:
        out.append(_format_connect(t.connect))
    if isinstance(t, A.Assemblage) and t.expose is not None:
        items = ", ".join(
            f"{e.ref.component}.{e.ref.port}" + ("" if e.name == e.ref.port else f" as {e.name}")
            for e in t.expose
        )
        out.append("expose { " + items + " }" if items else "expose { }")
    return out


def _wrap(t: A.Term, minimum: int) -> str:
    text = format_term(t)
    return f"({text})" if term_level(t) < minimum else text


def _format_connect(conns: tuple[A.Connection, ...]) -> str:
    if not conns:
        return "connect { }"
    items = ", ".join(
        f"{c.source.component}.{c.source.port} -> {c.target.component}.{c.target.port}"
        for c in conns
    )
    return "connect { " + items + " }"


def _format_arg(a: A.Arg) -> str:
    return format_expr(a.value) if a.name is None else f"{a.name} = {format_expr(a.value)}"


# ------------------------------------------------------------------ expressions

_EXPR_LEVEL = {
    "or": 1, "and": 2, "<": 4, "<=": 4, ">": 4, ">=": 4, "==": 4, "!=": 4,
    "+": 5, "-": 5, "*": 6, "/": 6, "%": 6, "^": 8,
}


def _expr_level(e: A.Expr) -> int:
    if isinstance(e, A.BinOp):
        return _EXPR_LEVEL[e.op]
    if isinstance(e, A.Unary):
        return 3 if e.op == "not" else 7
    if isinstance(e, A.Num) and e.value < 0:
        return 7
    return 9


def format_expr(e: A.Expr) -> str:
    """The canonical text of an expression (minimal parentheses)."""
    if isinstance(e, A.Num):
        if isinstance(e.value, bool):
            raise TypeError("Num holds a number, not a bool")
        if isinstance(e.value, float):
            text = repr(e.value)
            if "inf" in text or "nan" in text:
                raise ValueError(f"{e.value} has no RS notation")
            return text
        return str(e.value)
    if isinstance(e, A.Str):
        escaped = e.value.replace("\\", "\\\\").replace('"', '\\"')
        escaped = escaped.replace("\n", "\\n").replace("\t", "\\t")
        return f'"{escaped}"'
    if isinstance(e, A.Bool):
        return "true" if e.value else "false"
    if isinstance(e, A.Var):
        return e.name
    if isinstance(e, A.Call):
        return f"{e.func}(" + ", ".join(format_expr(a) for a in e.args) + ")"
    if isinstance(e, A.Unary):
        if e.op == "not":
            return "not " + _ewrap(e.operand, 3)
        return e.op + _ewrap(e.operand, 7)
    if isinstance(e, A.BinOp):
        level = _EXPR_LEVEL[e.op]
        if e.op == "^":
            return f"{_ewrap(e.left, 9)}^{_ewrap(e.right, 7)}"
        if level == 4:  # comparisons do not chain
            return f"{_ewrap(e.left, 5)} {e.op} {_ewrap(e.right, 5)}"
        return f"{_ewrap(e.left, level)} {e.op} {_ewrap(e.right, level + 1)}"
    raise TypeError(f"not an expression: {e!r}")


def _ewrap(e: A.Expr, minimum: int) -> str:
    text = format_expr(e)
    return f"({text})" if _expr_level(e) < minimum else text


# ---------------------------------------------------------------- declarations


def _enum_item(v: int | str) -> str:
    if isinstance(v, int):
        return str(v)
    if _NAME.match(v) and v not in RESERVED_WORDS and v not in ("true", "false"):
        return v
    return format_expr(A.Str(v))


def format_domain(d: A.Domain) -> str:
    if isinstance(d, A.RangeDomain):
        return f"{d.lo}..{d.hi}"
    if isinstance(d, A.EnumDomain):
        return "{" + ", ".join(_enum_item(v) for v in d.items) + "}"
    return "bool"


def _format_head(h: A.Head, space_results: bool = False) -> str:
    out = h.name
    if h.params is not None:
        out += "[" + ", ".join(h.params) + "]"
    if h.ins is not None and h.outs is None:  # only the input list was written
        out += "(" + ", ".join(h.ins) + ")"
    elif h.ins is not None or h.outs is not None:
        out += "(" + ", ".join(h.ins or ()) + ")(" + ", ".join(h.outs or ()) + ")"
    if h.results is not None:
        out += (" <" if space_results else "<") + ", ".join(
            r.name + ("" if r.domain is None else ": " + format_domain(r.domain))
            for r in h.results
        ) + ">"
    return out


def _format_action(a: A.Action) -> str:
    if isinstance(a, A.ReadAction):
        if a.var is not None:
            return f"{a.port}?{a.var}"
        assert a.value is not None
        return f"{a.port}?{format_expr(a.value)}"
    if isinstance(a, A.WriteAction):
        return f"{a.port}!{_ewrap(a.value, 9)}"
    if isinstance(a, A.SetAction):
        return f"{a.name} := {format_expr(a.value)}"
    if isinstance(a, A.TickAction):
        return "tick"
    return "tau"


def _format_state_ref(r: A.StateRef) -> str:
    if not r.args:
        return r.name
    return r.name + "[" + ", ".join(format_expr(a) for a in r.args) + "]"


def _format_auto_item(item: A.AutoItem) -> str:
    if isinstance(item, A.AutoInitial):
        return "initial " + _format_state_ref(item.state)
    if isinstance(item, A.AutoFinal):
        return f"{item.kind} " + ", ".join(item.states)
    src = item.source.name
    if item.source.params:
        src += "[" + ", ".join(item.source.params) + "]"
    guard = "" if item.guard is None else f" when {format_expr(item.guard)}"
    acts = ", ".join(_format_action(a) for a in item.actions) or "tau"
    return f"{src} -> {_format_state_ref(item.target)}{guard} : {acts}"


def format_statement(s: A.Statement) -> str:
    """The canonical text of one statement (automata span several lines)."""
    if isinstance(s, A.PortDecl):
        return "port " + ", ".join(
            p.name + ("" if p.domain is None else ": " + format_domain(p.domain))
            for p in s.specs
        )
    if isinstance(s, A.SchemaDecl):
        return "schema " + _format_head(s.head, space_results=True)
    if isinstance(s, A.Definition):
        op = "==" if s.restriction else "="
        text = f"{_format_head(s.head)} {op} {format_term(s.body)}"
        if len(text) > LINE_WIDTH and isinstance(s.body, A.Network | A.Assemblage):
            text = _wrap_blocks(s, op)
        return text
    if isinstance(s, A.AutomatonDecl):
        body = "".join(f"    {_format_auto_item(i)}\n" for i in s.items)
        return f"automaton {_format_head(s.head)} {{\n{body}}}"
    if isinstance(s, A.PropertyDecl):
        sat = "|=mu" if s.logic == "mu" else "|="
        return f"property {s.name} = {s.plan} {sat} {s.formula}".rstrip()
    raise TypeError(f"not a statement: {s!r}")


LINE_WIDTH = 88


def _wrap_blocks(s: A.Definition, op: str) -> str:
    """A long network or assemblage definition with its blocks on their own lines."""
    body = s.body
    assert isinstance(body, A.Network | A.Assemblage)
    blocks = _blocks(body)
    if not blocks or (isinstance(body, A.Network) and len(body.components) == 1):
        return f"{_format_head(s.head)} {op} {format_term(body)}"
    inner = ", ".join(format_term(c) for c in body.components)
    bare = f"({inner})" if isinstance(body, A.Network) else f"[{inner}]"
    return "\n".join([f"{_format_head(s.head)} {op} {bare}", *("    " + b for b in blocks)])


def format_program(p: A.Program) -> str:
    """The canonical text of a whole file, comments and paragraph breaks kept.

    Comments on their own line stay before the statement that follows them; a comment
    at the end of a statement's last line stays at its end; a comment inside a
    multi-line statement moves to the line above the statement.  Runs of blank lines
    become one blank line.
    """
    out: list[str] = []
    comments = sorted(p.comments, key=lambda c: c.line)
    ci = 0
    last_line = 0  # last source line already emitted

    def gap(upto: int) -> None:
        blank = any(b in p.blank_lines for b in range(last_line + 1, upto))
        if out and blank and out[-1] != "":
            out.append("")

    for stmt in p.statements:
        span = stmt.span
        start, end = span.line, span.end_line
        while ci < len(comments) and comments[ci].line < start:
            c = comments[ci]
            gap(c.line)
            out.append("//" + c.text)
            last_line = c.line
            ci += 1
        gap(start)
        text = format_statement(stmt)
        inner: list[str] = []
        trailing = ""
        while ci < len(comments) and comments[ci].line <= end:
            c = comments[ci]
            if c.line == end and not c.own_line and not isinstance(stmt, A.AutomatonDecl):
                trailing = "  //" + c.text
            else:
                inner.append("//" + c.text)
            ci += 1
        out.extend(inner)
        out.append(text + trailing)
        last_line = max(end, start)
    while ci < len(comments):
        c = comments[ci]
        gap(c.line)
        out.append("//" + c.text)
        last_line = c.line
        ci += 1
    return "\n".join(out) + "\n" if out else ""
