"""Parse RS text into the AST of :mod:`robotschemas.syntax.ast`.

The grammar is ``grammar.lark`` (LALR(1), one file).  A post-lexer decides which line
ends end a statement (SPEC section 2): a line end is ignored inside brackets, after a
binary operator or a comma, and before a line that starts with a process operator or
with ``connect`` / ``expose``.  Every failure is an :class:`RSSyntaxError` with a span;
lark's own exception types never escape.

Examples
--------
>>> prog = parse_program("schema A\\nschema B\\nT = A ; B", "t.rs")
>>> [type(s).__name__ for s in prog.statements]
['SchemaDecl', 'SchemaDecl', 'Definition']
>>> t = parse_term("A ## B ; C : D")
>>> t.op, t.right.op, t.right.right.op
('##', ';', ':')
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache
from importlib import resources
from typing import Any, cast

import lark
from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from ..errors import RSSyntaxError, Span
from . import ast as A

__all__ = ["grammar_text", "parse_expr", "parse_program", "parse_term"]

_BRACKET_OPEN = {"LPAR", "LSQB", "LBRACE"}
_BRACKET_CLOSE = {"RPAR", "RSQB", "RBRACE"}
#: a line that ends with one of these continues on the next line
_CONTINUE_AFTER = {
    "BITRANS", "TRANS", "SEMI", "COLON", "DCOLON", "COLONSEMI", "COMMA", "EQUALS", "EQEQ",
    "RESTRICT", "ARROW", "PLUS", "MINUS", "MUL_OP", "POW", "AND", "OR", "NOT", "AS",
    "CONNECT", "EXPOSE", "LE", "GE", "NE", "DOT", "DOTDOT", "ASSIGN", "QMARK", "BANG",
    "PORT", "SCHEMA", "AUTOMATON",
}
#: a line that starts with one of these continues the previous line
_CONTINUE_BEFORE = {"BITRANS", "TRANS", "SEMI", "COLON", "DCOLON", "COLONSEMI", "CONNECT",
                    "EXPOSE"}

#: user-facing names of terminals, for "expected ..." messages
_FRIENDLY = {
    "NAME": "a name", "INT": "a number", "FLOAT": "a number", "STRING": "a string",
    "_NL": "end of line", "$END": "end of input", "COMMA": "','", "LPAR": "'('",
    "RPAR": "')'", "LSQB": "'['", "RSQB": "']'", "LBRACE": "'{'", "RBRACE": "'}'",
    "LT": "'<'", "GT": "'>'", "LE": "'<='", "GE": "'>='", "NE": "'!='", "EQEQ": "'=='",
    "EQUALS": "'='", "RESTRICT": "'≡'", "ARROW": "'->'", "BITRANS": "'#'", "TRANS": "'##'",
    "SEMI": "';'", "COLON": "':'", "DCOLON": "'::'", "COLONSEMI": "':;'", "PLUS": "'+'",
    "MINUS": "'-'", "MUL_OP": "'*', '/' or '%'", "POW": "'^'", "DOT": "'.'",
    "DOTDOT": "'..'", "ASSIGN": "':='", "QMARK": "'?'", "BANG": "'!'", "PORT": "'port'",
    "SCHEMA": "'schema'", "AUTOMATON": "'automaton'", "AS": "'as'",
    "CONNECT": "'connect'", "EXPOSE": "'expose'", "AND": "'and'", "OR": "'or'",
    "NOT": "'not'",
}


def grammar_text() -> str:
    """The text of ``grammar.lark`` (the single source of truth for the notation)."""
    return resources.files(__package__).joinpath("grammar.lark").read_text(encoding="utf-8")


class _LineEnds:
    """Post-lexer: drop the line ends that do not end a statement."""

    always_accept = ("_NL",)

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        depth = 0
        prev: Token | None = None
        pending: Token | None = None
        for tok in stream:
            if tok.type == "_NL":
                if pending is None and depth == 0 and prev is not None \
                        and prev.type not in _CONTINUE_AFTER:
                    pending = tok
                continue
            if pending is not None:
                if tok.type not in _CONTINUE_BEFORE:
                    yield pending
                pending = None
            if tok.type in _BRACKET_OPEN:
                depth += 1
            elif tok.type in _BRACKET_CLOSE:
                depth = max(0, depth - 1)
            prev = tok
            yield tok
        if pending is not None:
            yield pending


@lru_cache(maxsize=1)
def _parser() -> Lark:
    return Lark(
        grammar_text(),
        parser="lalr",
        lexer="basic",
        start=["start", "term_start", "expr_start"],
        postlex=_LineEnds(),
        propagate_positions=True,
        maybe_placeholders=False,
        lexer_callbacks={"COMMENT": _collect_comment},
    )


def _tok_span(file: str, tok: Token) -> Span:
    line = tok.line or 0
    col = tok.column or 0
    end_line = tok.end_line or line
    end_col = tok.end_column or col + len(str(tok))
    return Span(file, line, col, end_line, end_col)


def _friendly(names: set[str] | frozenset[str]) -> str:
    seen: list[str] = []
    for n in sorted(names):
        if n.startswith("__") or n == "COMMENT":
            continue
        f = _FRIENDLY.get(n, f"'{n.lower()}'")
        if f not in seen:
            seen.append(f)
    if not seen:
        return ""
    if len(seen) > 8:
        seen = [*seen[:8], "..."]
    return "; expected " + (seen[0] if len(seen) == 1 else "one of " + ", ".join(seen))


def _describe(tok: Token) -> str:
    if tok.type == "_NL":
        return "end of line"
    if tok.type == "$END":
        return "end of input"
    return f"'{tok}'"


def _convert_error(err: UnexpectedInput, file: str, text: str) -> RSSyntaxError:
    if isinstance(err, UnexpectedToken):
        tok = err.token
        if tok.type == "$END" or tok.line is None:
            lines = text.splitlines() or [""]
            span = Span(file, len(lines), len(lines[-1]) + 1, len(lines), len(lines[-1]) + 2)
            return RSSyntaxError("unexpected end of input" + _friendly(err.expected), span)
        span = _tok_span(file, tok)
        if tok.type == "_NL":
            span = Span(file, span.line, span.col, span.line, span.col + 1)
        return RSSyntaxError(f"unexpected {_describe(tok)}" + _friendly(err.expected), span)
    if isinstance(err, UnexpectedCharacters):
        line, col = err.line, err.column
        pos = err.pos_in_stream if err.pos_in_stream is not None else -1
        ch = text[pos] if 0 <= pos < len(text) else "?"
        span = Span(file, line, col, line, col + 1)
        return RSSyntaxError(f"unexpected character {ch!r}", span)
    if isinstance(err, UnexpectedEOF):
        lines = text.splitlines() or [""]
        span = Span(file, len(lines), len(lines[-1]) + 1, len(lines), len(lines[-1]) + 2)
        return RSSyntaxError("unexpected end of input" + _friendly(set(err.expected)), span)
    return RSSyntaxError(str(err), Span(file, 1, 1, 1, 2))


def _tokens(children: list[Any], *types: str) -> list[Token]:
    return [c for c in children if isinstance(c, Token) and c.type in types]


def _unquote(s: str) -> str:
    body = s[1:-1]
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


class _ToAst(Transformer[Token, Any]):
    """Turn lark's parse tree into AST nodes (bottom-up)."""

    def __init__(self, file: str) -> None:
        super().__init__()
        self.file = file

    # -- helpers
    def _span(self, meta: Any) -> Span:
        if getattr(meta, "empty", True):
            return Span(self.file, 0, 0, 0, 0)
        return Span(self.file, meta.line, meta.column, meta.end_line, meta.end_column)

    def _err(self, message: str, where: Token | Any) -> RSSyntaxError:
        if isinstance(where, Token):
            return RSSyntaxError(message, _tok_span(self.file, where))
        return RSSyntaxError(message, self._span(where))

    # -- program
    def start(self, children: list[Any]) -> list[A.Statement]:
        return [c for c in children if not isinstance(c, Token)]

    def term_start(self, children: list[Any]) -> A.Term:
        return cast(A.Term, next(c for c in children if not isinstance(c, Token)))

    def expr_start(self, children: list[Any]) -> A.Expr:
        return cast(A.Expr, next(c for c in children if not isinstance(c, Token)))

    # -- declarations
    @v_args(meta=True)
    def port_decl(self, meta: Any, children: list[Any]) -> A.PortDecl:
        specs = tuple(c for c in children if isinstance(c, A.PortSpec))
        return A.PortDecl(specs, span=self._span(meta))

    @v_args(meta=True)
    def port_spec(self, meta: Any, children: list[Any]) -> A.PortSpec:
        name = _tokens(children, "NAME")[0]
        dom = [c for c in children if not isinstance(c, Token)]
        return A.PortSpec(str(name), dom[0] if dom else None, span=self._span(meta))

    def signed_int(self, children: list[Any]) -> int:
        value = int(_tokens(children, "INT")[0])
        return -value if _tokens(children, "MINUS") else value

    @v_args(meta=True)
    def range_domain(self, meta: Any, children: list[Any]) -> A.RangeDomain:
        lo, hi = (c for c in children if isinstance(c, int))
        if hi < lo:
            raise RSSyntaxError(f"empty range {lo}..{hi}", self._span(meta))
        return A.RangeDomain(lo, hi, span=self._span(meta))

    def enum_item(self, children: list[Any]) -> int | str:
        c = children[0]
        if isinstance(c, int):
            return c
        tok = cast(Token, c)
        return _unquote(str(tok)) if tok.type == "STRING" else str(tok)

    @v_args(meta=True)
    def enum_domain(self, meta: Any, children: list[Any]) -> A.EnumDomain:
        items = tuple(c for c in children if not isinstance(c, Token) or c.type == "NAME")
        if len(set(items)) != len(items):
            raise RSSyntaxError("a value is listed twice in this domain", self._span(meta))
        return A.EnumDomain(cast(tuple[int | str, ...], items), span=self._span(meta))

    @v_args(meta=True)
    def named_domain(self, meta: Any, children: list[Any]) -> A.BoolDomain:
        name = _tokens(children, "NAME")[0]
        if str(name) != "bool":
            raise self._err(
                f"unknown domain '{name}'; write lo..hi, {{v1, v2, ...}} or bool", name
            )
        return A.BoolDomain(span=self._span(meta))

    def params(self, children: list[Any]) -> tuple[str, tuple[str, ...]]:
        return ("params", tuple(str(t) for t in _tokens(children, "NAME")))

    def port_list(self, children: list[Any]) -> tuple[str, ...]:
        return tuple(str(t) for t in _tokens(children, "NAME"))

    def port_lists(self, children: list[Any]) -> tuple[str, tuple[str, ...], tuple[str, ...]]:
        ins, outs = children
        return ("ports", ins, outs)

    @v_args(meta=True)
    def result_spec(self, meta: Any, children: list[Any]) -> A.ResultSpec:
        name = _tokens(children, "NAME")[0]
        dom = [c for c in children if not isinstance(c, Token)]
        return A.ResultSpec(str(name), dom[0] if dom else None, span=self._span(meta))

    def results_decl(self, children: list[Any]) -> tuple[str, tuple[A.ResultSpec, ...]]:
        return ("results", tuple(c for c in children if isinstance(c, A.ResultSpec)))

    @v_args(meta=True)
    def head(self, meta: Any, children: list[Any]) -> A.Head:
        name = str(children[0])
        parts = {c[0]: c[1:] for c in children[1:] if isinstance(c, tuple)}
        params = parts["params"][0] if "params" in parts else None
        ins, outs = parts.get("ports", (None, None))
        results = parts["results"][0] if "results" in parts else None
        return A.Head(name, params, ins, outs, results, span=self._span(meta))

    @v_args(meta=True)
    def schema_decl(self, meta: Any, children: list[Any]) -> A.SchemaDecl:
        return A.SchemaDecl(children[-1], span=self._span(meta))

    @v_args(meta=True)
    def definition(self, meta: Any, children: list[Any]) -> A.Definition:
        head, _, body = children
        return A.Definition(head, body, False, span=self._span(meta))

    @v_args(meta=True)
    def restriction(self, meta: Any, children: list[Any]) -> A.Definition:
        head, _, body = children
        return A.Definition(head, body, True, span=self._span(meta))

    # -- automata
    @v_args(meta=True)
    def automaton_decl(self, meta: Any, children: list[Any]) -> A.AutomatonDecl:
        nodes = [c for c in children if not isinstance(c, Token)]
        return A.AutomatonDecl(nodes[0], tuple(nodes[1:]), span=self._span(meta))

    @v_args(meta=True)
    def auto_keyword(self, meta: Any, children: list[Any]) -> A.AutoItem:
        word = children[0]
        refs = [c for c in children[1:] if isinstance(c, A.StateRef)]
        span = self._span(meta)
        if str(word) == "initial":
            if len(refs) != 1:
                raise self._err("'initial' names exactly one state", word)
            return A.AutoInitial(refs[0], span=span)
        if str(word) in ("ok", "abort"):
            for r in refs:
                if r.args:
                    raise RSSyntaxError(
                        f"'{word}' lists state names without arguments", r.span
                    )
            return A.AutoFinal(str(word), tuple(r.name for r in refs), span=span)
        raise self._err(
            f"unexpected '{word}' in an automaton; expected 'initial', 'ok', 'abort' "
            "or a transition 'state -> state : actions'",
            word,
        )

    @v_args(meta=True)
    def state_pattern(self, meta: Any, children: list[Any]) -> A.StatePattern:
        names = [str(t) for t in _tokens(children, "NAME")]
        return A.StatePattern(names[0], tuple(names[1:]), span=self._span(meta))

    @v_args(meta=True)
    def state_ref(self, meta: Any, children: list[Any]) -> A.StateRef:
        args = tuple(c for c in children[1:] if not isinstance(c, Token))
        return A.StateRef(str(children[0]), args, span=self._span(meta))

    def guard(self, children: list[Any]) -> tuple[str, A.Expr]:
        word = children[0]
        if str(word) != "when":
            raise self._err(f"unexpected '{word}'; expected 'when' or ':'", word)
        return ("guard", children[1])

    @v_args(meta=True)
    def auto_transition(self, meta: Any, children: list[Any]) -> A.AutoTransition:
        nodes = [c for c in children if not isinstance(c, Token)]
        source, target = nodes[0], nodes[1]
        guard = next((c[1] for c in nodes if isinstance(c, tuple) and c[0] == "guard"), None)
        actions = nodes[-1]
        return A.AutoTransition(source, target, guard, actions, span=self._span(meta))

    def auto_actions(self, children: list[Any]) -> tuple[A.Action, ...]:
        acts = tuple(c for c in children if not isinstance(c, Token))
        if any(isinstance(a, A.TauAction) for a in acts) and len(acts) > 1:
            raise RSSyntaxError("'tau' cannot be combined with other actions", acts[0].span)
        return acts

    @v_args(meta=True)
    def read_var(self, meta: Any, children: list[Any]) -> A.ReadAction:
        port, var = _tokens(children, "NAME")
        return A.ReadAction(str(port), str(var), None, span=self._span(meta))

    @v_args(meta=True)
    def read_value(self, meta: Any, children: list[Any]) -> A.ReadAction:
        port = _tokens(children, "NAME")[0]
        return A.ReadAction(str(port), None, children[-1], span=self._span(meta))

    @v_args(meta=True)
    def literal(self, meta: Any, children: list[Any]) -> A.Expr:
        span = self._span(meta)
        tok = next(c for c in children if c.type != "MINUS")
        neg = any(c.type == "MINUS" for c in children)
        if tok.type == "STRING":
            return A.Str(_unquote(str(tok)), span=span)
        value: int | float = float(tok) if tok.type == "FLOAT" else int(tok)
        return A.Num(-value if neg else value, span=span)

    @v_args(meta=True)
    def write(self, meta: Any, children: list[Any]) -> A.WriteAction:
        return A.WriteAction(str(children[0]), children[-1], span=self._span(meta))

    @v_args(meta=True)
    def set_result(self, meta: Any, children: list[Any]) -> A.SetAction:
        return A.SetAction(str(children[0]), children[-1], span=self._span(meta))

    @v_args(meta=True)
    def keyword_action(self, meta: Any, children: list[Any]) -> A.Action:
        word = children[0]
        if str(word) == "tau":
            return A.TauAction(span=self._span(meta))
        if str(word) == "tick":
            return A.TickAction(span=self._span(meta))
        raise self._err(
            f"unexpected action '{word}'; expected p?x, p?value, q!expr, r := expr, "
            "tau or tick",
            word,
        )

    # -- terms
    @v_args(meta=True)
    def compose(self, meta: Any, children: list[Any]) -> A.Compose:
        left, op, right = children
        return A.Compose(str(op), left, right, span=self._span(meta))

    def args(self, children: list[Any]) -> tuple[str, tuple[A.Arg, ...]]:
        return ("args", tuple(c for c in children if isinstance(c, A.Arg)))

    @v_args(meta=True)
    def named_arg(self, meta: Any, children: list[Any]) -> A.Arg:
        return A.Arg(str(children[0]), children[-1], span=self._span(meta))

    @v_args(meta=True)
    def positional_arg(self, meta: Any, children: list[Any]) -> A.Arg:
        return A.Arg(None, children[0], span=self._span(meta))

    def results(self, children: list[Any]) -> tuple[str, tuple[str, ...]]:
        return ("results", tuple(str(t) for t in _tokens(children, "NAME")))

    def label(self, children: list[Any]) -> tuple[str, str]:
        return ("label", str(_tokens(children, "NAME")[0]))

    @v_args(meta=True)
    def instance(self, meta: Any, children: list[Any]) -> A.Term:
        name_tok = children[0]
        name = str(name_tok)
        parts = {c[0]: c[1:] for c in children[1:] if isinstance(c, tuple)}
        span = self._span(meta)
        args: tuple[A.Arg, ...] = parts["args"][0] if "args" in parts else ()
        results: tuple[str, ...] = parts["results"][0] if "results" in parts else ()
        label: str | None = parts["label"][0] if "label" in parts else None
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

    @v_args(meta=True)
    def network(self, meta: Any, children: list[Any]) -> A.Term:
        comps = tuple(c for c in children if not isinstance(c, Token | tuple))
        blocks = {c[0]: c[1] for c in children if isinstance(c, tuple)}
        if len(comps) == 1 and "connect" not in blocks:
            return cast(A.Term, comps[0])  # `( T )` is grouping
        return A.Network(comps, blocks.get("connect"), span=self._span(meta))

    @v_args(meta=True)
    def assemblage(self, meta: Any, children: list[Any]) -> A.Assemblage:
        comps = tuple(c for c in children if not isinstance(c, Token | tuple))
        blocks = {c[0]: c[1] for c in children if isinstance(c, tuple)}
        return A.Assemblage(
            comps, blocks.get("connect"), blocks.get("expose"), span=self._span(meta)
        )

    def connect_block(self, children: list[Any]) -> tuple[str, tuple[A.Connection, ...]]:
        return ("connect", tuple(c for c in children if isinstance(c, A.Connection)))

    def expose_block(self, children: list[Any]) -> tuple[str, tuple[A.Exposure, ...]]:
        return ("expose", tuple(c for c in children if isinstance(c, A.Exposure)))

    @v_args(meta=True)
    def connection(self, meta: Any, children: list[Any]) -> A.Connection:
        src, _, dst = children
        return A.Connection(src, dst, span=self._span(meta))

    @v_args(meta=True)
    def port_ref(self, meta: Any, children: list[Any]) -> A.PortRef:
        comp, port = _tokens(children, "NAME")
        return A.PortRef(str(comp), str(port), span=self._span(meta))

    @v_args(meta=True)
    def exposure(self, meta: Any, children: list[Any]) -> A.Exposure:
        ref = children[0]
        names = _tokens(children, "NAME")
        return A.Exposure(ref, str(names[-1]) if names else ref.port, span=self._span(meta))

    # -- expressions
    @v_args(meta=True)
    def int_(self, meta: Any, children: list[Any]) -> A.Num:
        return A.Num(int(children[0]), span=self._span(meta))

    @v_args(meta=True)
    def float_(self, meta: Any, children: list[Any]) -> A.Num:
        return A.Num(float(children[0]), span=self._span(meta))

    @v_args(meta=True)
    def string(self, meta: Any, children: list[Any]) -> A.Str:
        return A.Str(_unquote(str(children[0])), span=self._span(meta))

    @v_args(meta=True)
    def var(self, meta: Any, children: list[Any]) -> A.Expr:
        name = str(children[0])
        span = self._span(meta)
        if name in ("true", "false"):
            return A.Bool(name == "true", span=span)
        return A.Var(name, span=span)

    @v_args(meta=True)
    def call(self, meta: Any, children: list[Any]) -> A.Call:
        args = tuple(c for c in children[1:] if not isinstance(c, Token))
        return A.Call(str(children[0]), args, span=self._span(meta))

    @v_args(meta=True)
    def binop(self, meta: Any, children: list[Any]) -> A.BinOp:
        left, op, right = children
        return A.BinOp(str(op), left, right, span=self._span(meta))

    @v_args(meta=True)
    def or_(self, meta: Any, children: list[Any]) -> A.BinOp:
        left, right = (c for c in children if not isinstance(c, Token))
        return A.BinOp("or", left, right, span=self._span(meta))

    @v_args(meta=True)
    def and_(self, meta: Any, children: list[Any]) -> A.BinOp:
        left, right = (c for c in children if not isinstance(c, Token))
        return A.BinOp("and", left, right, span=self._span(meta))

    @v_args(meta=True)
    def not_(self, meta: Any, children: list[Any]) -> A.Unary:
        operand = next(c for c in children if not isinstance(c, Token))
        return A.Unary("not", operand, span=self._span(meta))

    @v_args(meta=True)
    def neg(self, meta: Any, children: list[Any]) -> A.Expr:
        operand = children[-1]
        return A.Unary("-", operand, span=self._span(meta))

    @v_args(meta=True)
    def pos(self, meta: Any, children: list[Any]) -> A.Unary:
        return A.Unary("+", children[-1], span=self._span(meta))


_COMMENT_SINK: list[list[Token]] = []


def _collect_comment(tok: Token) -> Token:
    if _COMMENT_SINK:
        _COMMENT_SINK[-1].append(tok)
    return tok


def _run(text: str, file: str, start: str) -> tuple[Any, list[A.Comment], frozenset[int]]:
    comments: list[Token] = []
    _COMMENT_SINK.append(comments)
    try:
        tree = _parser().parse(text, start=start)
        result = _ToAst(file).transform(tree)
    except UnexpectedInput as err:
        raise _convert_error(err, file, text) from None
    except lark.exceptions.VisitError as err:
        if isinstance(err.orig_exc, RSSyntaxError):
            raise err.orig_exc from None
        raise
    finally:
        _COMMENT_SINK.pop()
    lines = text.splitlines()
    kept = []
    for tok in comments:
        line = tok.line or 0
        before = lines[line - 1][: (tok.column or 1) - 1] if 0 < line <= len(lines) else ""
        kept.append(A.Comment(line, str(tok)[2:], own_line=not before.strip()))
    blanks = frozenset(i + 1 for i, ln in enumerate(lines) if not ln.strip())
    return result, kept, blanks


def _check_text(text: object, file: str) -> str:
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, not {type(text).__name__}")
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise RSSyntaxError("the input contains a NUL character", Span(file, line, 1, line, 2))
    return text


def parse_program(text: str, file: str = "<input>") -> A.Program:
    """Parse a whole RS file."""
    text = _check_text(text, file)
    stmts, comments, blanks = _run(text, file, "start")
    return A.Program(tuple(stmts), tuple(comments), file, blanks)


def parse_term(text: str, file: str = "<term>") -> A.Term:
    """Parse one process term, e.g. ``"IN[p]<v> : OUT[q, v]"``."""
    text = _check_text(text, file)
    term, _, _ = _run(text, file, "term_start")
    return cast(A.Term, term)


def parse_expr(text: str, file: str = "<expr>") -> A.Expr:
    """Parse one expression, e.g. ``"2*x + x^2"``."""
    text = _check_text(text, file)
    expr, _, _ = _run(text, file, "expr_start")
    return cast(A.Expr, expr)
