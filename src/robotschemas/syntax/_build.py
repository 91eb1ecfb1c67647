"""Build the AST while lark's LALR parser reduces (no parse tree is ever built).

The parser is created with ``keep_all_tokens=True`` and an instance of :class:`Builder`
as its inline transformer: each method below is called with the children of one rule of
``grammar.lark`` (every token included, punctuation too) as the rule is reduced, and
returns an AST node, or a :class:`_Part` for the pieces that only a parent uses
(``[params]``, ``(ins)(outs)``, ``connect { }``, ...).  A node's span runs from its first
token to its last; a parenthesised expression or a grouped term ``( T )`` keeps its own
span, but its parent's span reaches the parentheses (as lark's ``propagate_positions``
does with its containers).

Building during the parse, rather than transforming a finished tree, halves the parse time
and keeps memory at the size of the AST (see ``bench/bench_parser.py``).  It also means
no recursion: however deep a term is nested, parsing does not overflow the stack.
"""

from __future__ import annotations

from typing import Any, cast

from ..errors import RSSyntaxError, Span
from . import ast as A

__all__ = ["MAX_DIGITS", "MAX_DOMAIN", "Builder", "Tok", "read_float", "read_int", "tok_span",
           "unquote"]

Pos = tuple[int, int]


class _Part:
    """An intermediate result with its extent: ``kind`` tells the parent what it is."""

    __slots__ = ("end", "kind", "start", "value")

    def __init__(self, kind: str, value: Any, start: Pos, end: Pos) -> None:
        self.kind = kind
        self.value = value
        self.start = start
        self.end = end


class Tok(str):
    """A token of the fast driver: its text, its terminal and where it is (the
    attributes of lark's ``Token`` that the builder reads; lark's own tokens, from the
    fallback parser, are ``str`` with the same attributes, and both are accepted)."""

    type: str
    start_pos: int
    line: int
    column: int
    end_line: int
    end_column: int
    end_pos: int

    @classmethod
    def make(cls, kind: str, value: str, start_pos: int, line: int, column: int,
             end_line: int, end_column: int, end_pos: int) -> Tok:
        tok = str.__new__(cls, value)
        tok.type = kind
        tok.start_pos = start_pos
        tok.line = line
        tok.column = column
        tok.end_line = end_line
        tok.end_column = end_column
        tok.end_pos = end_pos
        return tok


def tok_span(file: str, tok: Any) -> Span:
    line = tok.line or 0
    col = tok.column or 0
    end_line = tok.end_line or line
    end_col = tok.end_column or col + len(str(tok))
    return Span(file, line, col, end_line, end_col)


#: the longest integer literal (digits): what Python converts to and from text
MAX_DIGITS = 4300
#: the most values a range domain ``lo..hi`` may have (the analyser enumerates them)
MAX_DOMAIN = 1_000_000


def read_int(tok: Any, file: str) -> int:
    """The value of an integer literal token; a located error past :data:`MAX_DIGITS`."""
    text = str(tok)
    if len(text) > MAX_DIGITS:
        raise RSSyntaxError(f"this integer has {len(text):,} digits; at most "
                            f"{MAX_DIGITS:,} are allowed", tok_span(file, tok))
    return int(text)


def read_float(tok: Any, file: str) -> float:
    """The value of a float literal token; a located error if it is infinite."""
    value = float(str(tok))
    if value in (float("inf"), float("-inf")):
        raise RSSyntaxError(f"the number {tok} is too large (a number must be below "
                            "about 1.8e308)", tok_span(file, tok))
    return value


def unquote(s: str) -> str:
    """The value of a string literal ``"..."`` (escapes ``\\n \\t \\" \\\\``)."""
    body = s[1:-1]
    if "\\" not in body:
        return body
    out: list[str] = []
    i = 0
    escapes = {"n": "\n", "t": "\t", '"': '"', "\\": "\\"}
    while i < len(body):
        c = body[i]
        if c == "\\" and i + 1 < len(body):
            out.append(escapes.get(body[i + 1], body[i + 1]))
            i += 2
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _names(children: list[Any]) -> tuple[str, ...]:
    return tuple(str(c) for c in children if isinstance(c, str) and cast(Tok, c).type == "NAME")


def _nodes(children: list[Any]) -> list[Any]:
    return [c for c in children if not isinstance(c, str)]


class Builder:
    """The callbacks, one per grammar rule (or alias), that build AST nodes."""

    def __init__(self) -> None:
        self.file = "<input>"
        #: id(node) -> extent of the parentheses around it (grouping, ``(expr)``)
        self.boxes: dict[int, tuple[Pos, Pos]] = {}

    def reset(self, file: str) -> None:
        self.file = file
        self.boxes = {}

    # -- positions
    def _start(self, c: Any) -> Pos:
        if isinstance(c, str):  # a token
            t = cast(Tok, c)
            return (t.line or 0, t.column or 0)
        if type(c) is _Part:
            return c.start
        box = self.boxes.get(id(c))
        if box is not None:
            return box[0]
        s = c.span
        return (s.line, s.col)

    def _end(self, c: Any) -> Pos:
        if isinstance(c, str):
            t = cast(Tok, c)
            return (t.end_line or 0, t.end_column or 0)
        if type(c) is _Part:
            return c.end
        box = self.boxes.get(id(c))
        if box is not None:
            return box[1]
        s = c.span
        return (s.end_line, s.end_col)

    def _span(self, children: list[Any]) -> Span:
        if not children:
            return Span(self.file, 0, 0, 0, 0)
        start, end = self._start(children[0]), self._end(children[-1])
        return Span(self.file, start[0], start[1], end[0], end[1])

    def _part(self, kind: str, value: Any, children: list[Any]) -> _Part:
        return _Part(kind, value, self._start(children[0]), self._end(children[-1]))

    def _err(self, message: str, tok: Any) -> RSSyntaxError:
        return RSSyntaxError(message, tok_span(self.file, tok))

    # -- program
    def start(self, children: list[Any]) -> list[A.Statement]:
        return _nodes(children)

    def term_start(self, children: list[Any]) -> A.Term:
        return cast(A.Term, _nodes(children)[0])

    def expr_start(self, children: list[Any]) -> A.Expr:
        return cast(A.Expr, _nodes(children)[0])

    # -- declarations
    def port_decl(self, children: list[Any]) -> A.PortDecl:
        specs = tuple(c for c in children if type(c) is A.PortSpec)
        return A.PortDecl(specs, span=self._span(children))

    def port_spec(self, children: list[Any]) -> A.PortSpec:
        dom = children[2] if len(children) > 2 else None
        return A.PortSpec(str(children[0]), dom, span=self._span(children))

    def signed_int(self, children: list[Any]) -> _Part:
        value = read_int(children[-1], self.file)
        return self._part("int", -value if len(children) > 1 else value, children)

    def range_domain(self, children: list[Any]) -> A.RangeDomain:
        lo, hi = children[0].value, children[2].value
        if hi < lo:
            raise RSSyntaxError(f"empty range {lo}..{hi}", self._span(children))
        if hi - lo + 1 > MAX_DOMAIN:
            raise RSSyntaxError(f"this range has {hi - lo + 1:,} values; a domain may have "
                                f"at most {MAX_DOMAIN:,}", self._span(children))
        return A.RangeDomain(lo, hi, span=self._span(children))

    def enum_item(self, children: list[Any]) -> _Part:
        c = children[0]
        if type(c) is _Part:
            return c
        value = unquote(str(c)) if c.type == "STRING" else str(c)
        return self._part("item", value, children)

    def enum_domain(self, children: list[Any]) -> A.EnumDomain:
        items = tuple(c.value for c in children if type(c) is _Part)
        if len(set(items)) != len(items):
            raise RSSyntaxError("a value is listed twice in this domain", self._span(children))
        return A.EnumDomain(items, span=self._span(children))

    def named_domain(self, children: list[Any]) -> A.BoolDomain:
        name = children[0]
        if str(name) != "bool":
            raise self._err(
                f"unknown domain '{name}'; write lo..hi, {{v1, v2, ...}} or bool", name
            )
        return A.BoolDomain(span=self._span(children))

    def params(self, children: list[Any]) -> _Part:
        return self._part("params", _names(children), children)

    def port_list(self, children: list[Any]) -> _Part:
        return self._part("list", _names(children), children)

    def port_lists(self, children: list[Any]) -> _Part:
        ins, outs = children
        return self._part("ports", (ins.value, outs.value), children)

    def head_ports(self, children: list[Any]) -> _Part:
        """``(ins)(outs)``, or ``(ins)`` alone: the inputs, and no outputs written."""
        outs = children[1].value if len(children) > 1 else None
        return self._part("ports", (children[0].value, outs), children)

    def result_spec(self, children: list[Any]) -> A.ResultSpec:
        dom = children[2] if len(children) > 2 else None
        return A.ResultSpec(str(children[0]), dom, span=self._span(children))

    def results_decl(self, children: list[Any]) -> _Part:
        specs = tuple(c for c in children if type(c) is A.ResultSpec)
        return self._part("results", specs, children)

    def head(self, children: list[Any]) -> A.Head:
        parts = {c.kind: c.value for c in children[1:]}
        ins, outs = parts.get("ports", (None, None))
        return A.Head(str(children[0]), parts.get("params"), ins, outs, parts.get("results"),
                      span=self._span(children))

    def schema_decl(self, children: list[Any]) -> A.SchemaDecl:
        return A.SchemaDecl(children[-1], span=self._span(children))

    def definition(self, children: list[Any]) -> A.Definition:
        head, _, body = children
        return A.Definition(head, body, False, span=self._span(children))

    def restriction(self, children: list[Any]) -> A.Definition:
        head, _, body = children
        return A.Definition(head, body, True, span=self._span(children))

    # -- properties
    def property_decl(self, children: list[Any]) -> A.PropertyDecl:
        _, name, _, plan, text = children
        raw = str(text)
        logic = "ltl"
        body = raw[2:]
        if body.startswith("mu") and (len(body) == 2 or body[2] in " \t[<(!"):
            logic, body = "mu", body[2:]
        lead = len(raw) - len(body) + (len(body) - len(body.lstrip()))
        formula = body.strip()
        line = text.line or 0
        col = (text.column or 0) + lead
        return A.PropertyDecl(str(name), str(plan), formula, logic,
                              span=self._span(children),
                              formula_span=Span(self.file, line, col, line,
                                                col + max(len(formula), 1)))

    # -- automata
    def automaton_decl(self, children: list[Any]) -> A.AutomatonDecl:
        nodes = _nodes(children)
        return A.AutomatonDecl(nodes[0], tuple(nodes[1:]), span=self._span(children))

    def auto_keyword(self, children: list[Any]) -> A.AutoItem:
        word = children[0]
        refs = [c for c in children[1:] if type(c) is A.StateRef]
        span = self._span(children)
        if str(word) == "initial":
            if len(refs) != 1:
                raise self._err("'initial' names exactly one state", word)
            return A.AutoInitial(refs[0], span=span)
        if str(word) in ("ok", "abort"):
            for r in refs:
                if r.args:
                    raise RSSyntaxError(f"'{word}' lists state names without arguments", r.span)
            return A.AutoFinal(str(word), tuple(r.name for r in refs), span=span)
        raise self._err(
            f"unexpected '{word}' in an automaton; expected 'initial', 'ok', 'abort' "
            "or a transition 'state -> state : actions'",
            word,
        )

    def state_pattern(self, children: list[Any]) -> A.StatePattern:
        names = _names(children)
        return A.StatePattern(names[0], names[1:], span=self._span(children))

    def state_ref(self, children: list[Any]) -> A.StateRef:
        args = tuple(_nodes(children))
        return A.StateRef(str(children[0]), args, span=self._span(children))

    def guard(self, children: list[Any]) -> _Part:
        word = children[0]
        if str(word) != "when":
            raise self._err(f"unexpected '{word}'; expected 'when' or ':'", word)
        return self._part("guard", children[1], children)

    def auto_transition(self, children: list[Any]) -> A.AutoTransition:
        source, target = children[0], children[2]
        guard = children[3].value if type(children[3]) is _Part else None
        actions = children[-1].value
        return A.AutoTransition(source, target, guard, actions, span=self._span(children))

    def auto_actions(self, children: list[Any]) -> _Part:
        acts = tuple(_nodes(children))
        if len(acts) > 1 and any(type(a) is A.TauAction for a in acts):
            raise RSSyntaxError("'tau' cannot be combined with other actions", acts[0].span)
        return self._part("actions", acts, children)

    def read_var(self, children: list[Any]) -> A.ReadAction:
        return A.ReadAction(str(children[0]), str(children[2]), None, span=self._span(children))

    def read_value(self, children: list[Any]) -> A.ReadAction:
        return A.ReadAction(str(children[0]), None, children[2], span=self._span(children))

    def literal(self, children: list[Any]) -> A.Expr:
        span = self._span(children)
        tok = children[-1]
        if tok.type == "STRING":
            return A.Str(unquote(str(tok)), span=span)
        value: int | float = read_float(tok, self.file) if tok.type == "FLOAT" else \
            read_int(tok, self.file)
        return A.Num(-value if len(children) > 1 else value, span=span)

    def write(self, children: list[Any]) -> A.WriteAction:
        return A.WriteAction(str(children[0]), children[-1], span=self._span(children))

    def set_result(self, children: list[Any]) -> A.SetAction:
        return A.SetAction(str(children[0]), children[-1], span=self._span(children))

    def keyword_action(self, children: list[Any]) -> A.Action:
        word = children[0]
        if str(word) == "tau":
            return A.TauAction(span=self._span(children))
        if str(word) == "tick":
            return A.TickAction(span=self._span(children))
        raise self._err(
            f"unexpected action '{word}'; expected p?x, p?value, q!expr, r := expr, "
            "tau or tick",
            word,
        )

    # -- terms
    def compose(self, children: list[Any]) -> A.Compose:
        left, op, right = children
        return A.Compose(str(op), left, right, span=self._span(children))

    def args(self, children: list[Any]) -> _Part:
        return self._part("args", tuple(c for c in children if type(c) is A.Arg), children)

    def named_arg(self, children: list[Any]) -> A.Arg:
        return A.Arg(str(children[0]), children[-1], span=self._span(children))

    def positional_arg(self, children: list[Any]) -> A.Arg:
        return A.Arg(None, children[0], span=self._span(children))

    def results(self, children: list[Any]) -> _Part:
        return self._part("results", _names(children), children)

    def label(self, children: list[Any]) -> _Part:
        return self._part("label", str(children[-1]), children)

    def instance(self, children: list[Any]) -> A.Term:
        name_tok = children[0]
        name = str(name_tok)
        span = self._span(children)
        if len(children) == 1:
            if name in A.PRIMITIVES:
                return A.Primitive(name, span=span)
            return A.Instance(name, span=span)
        parts = {c.kind: c.value for c in children[1:]}
        args: tuple[A.Arg, ...] = parts.get("args", ())
        results: tuple[str, ...] = parts.get("results", ())
        label: str | None = parts.get("label")
        if name in A.PRIMITIVES:
            if "ports" in parts:
                raise self._err(f"the primitive {name} takes no port lists", name_tok)
            for a in args:
                if a.name is not None:
                    raise RSSyntaxError(
                        f"the primitive {name} takes positional arguments only", a.span
                    )
            return A.Primitive(name, tuple(a.value for a in args), results, label, span=span)
        ins, outs = parts.get("ports", (None, None))
        return A.Instance(name, args, ins, outs, results, label, span=span)

    def network(self, children: list[Any]) -> A.Term:
        comps = tuple(c for c in children if not isinstance(c, str) and type(c) is not _Part)
        block = children[-1] if type(children[-1]) is _Part else None
        if len(comps) == 1 and block is None:  # `( T )` is grouping
            self.boxes[id(comps[0])] = (self._start(children[0]), self._end(children[-1]))
            return cast(A.Term, comps[0])
        return A.Network(comps, None if block is None else block.value,
                         span=self._span(children))

    def assemblage(self, children: list[Any]) -> A.Assemblage:
        comps = tuple(c for c in children if not isinstance(c, str) and type(c) is not _Part)
        blocks = {c.kind: c.value for c in children if type(c) is _Part}
        return A.Assemblage(comps, blocks.get("connect"), blocks.get("expose"),
                            span=self._span(children))

    def connect_block(self, children: list[Any]) -> _Part:
        conns = tuple(c for c in children if type(c) is A.Connection)
        return self._part("connect", conns, children)

    def expose_block(self, children: list[Any]) -> _Part:
        items = tuple(c for c in children if type(c) is A.Exposure)
        return self._part("expose", items, children)

    def connection(self, children: list[Any]) -> A.Connection:
        src, _, dst = children
        return A.Connection(src, dst, span=self._span(children))

    def port_ref(self, children: list[Any]) -> A.PortRef:
        return A.PortRef(str(children[0]), str(children[2]), span=self._span(children))

    def exposure(self, children: list[Any]) -> A.Exposure:
        ref = children[0]
        name = str(children[2]) if len(children) > 2 else ref.port
        return A.Exposure(ref, name, span=self._span(children))

    # -- expressions
    def atom(self, children: list[Any]) -> A.Expr:  # "(" expr ")"
        inner = children[1]
        self.boxes[id(inner)] = (self._start(children[0]), self._end(children[-1]))
        return cast(A.Expr, inner)

    def int_(self, children: list[Any]) -> A.Num:
        tok = children[0]
        return A.Num(read_int(tok, self.file), span=Span(self.file, tok.line, tok.column,
                                                         tok.end_line, tok.end_column))

    def float_(self, children: list[Any]) -> A.Num:
        return A.Num(read_float(children[0], self.file), span=self._span(children))

    def string(self, children: list[Any]) -> A.Str:
        return A.Str(unquote(str(children[0])), span=self._span(children))

    def var(self, children: list[Any]) -> A.Expr:
        tok = children[0]
        name = str(tok)
        span = Span(self.file, tok.line, tok.column, tok.end_line, tok.end_column)
        if name == "true" or name == "false":
            return A.Bool(name == "true", span=span)
        return A.Var(name, span=span)

    def call(self, children: list[Any]) -> A.Call:
        args = tuple(_nodes(children[1:]))
        return A.Call(str(children[0]), args, span=self._span(children))

    def binop(self, children: list[Any]) -> A.BinOp:
        left, op, right = children
        return A.BinOp(str(op), left, right, span=self._span(children))

    def or_(self, children: list[Any]) -> A.BinOp:
        return A.BinOp("or", children[0], children[2], span=self._span(children))

    def and_(self, children: list[Any]) -> A.BinOp:
        return A.BinOp("and", children[0], children[2], span=self._span(children))

    def not_(self, children: list[Any]) -> A.Unary:
        return A.Unary("not", children[1], span=self._span(children))

    def neg(self, children: list[Any]) -> A.Unary:
        return A.Unary("-", children[1], span=self._span(children))

    def pos(self, children: list[Any]) -> A.Unary:
        return A.Unary("+", children[1], span=self._span(children))
