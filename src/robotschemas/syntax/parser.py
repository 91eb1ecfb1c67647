"""Parse RS text into the AST of :mod:`robotschemas.syntax.ast`.

The grammar is ``grammar.lark`` (LALR(1), one file).  A post-lexer decides which line
ends end a statement (``docs/language.md`` section 2): a line end is ignored inside
brackets, after a binary operator or a comma, and before a line that starts with a
process operator or with ``connect`` / ``expose``.  Every failure is an
:class:`RSSyntaxError` with a span; lark's own exception types never escape.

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

import gc
import threading
from collections.abc import Iterator
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from ..errors import RSSyntaxError, Span
from . import ast as A
from ._build import Builder, Tok, tok_span
from ._fast import FastParser, Unparsed

if TYPE_CHECKING:  # lark is imported only to build tables or to explain an error
    from lark import Lark
    from lark.exceptions import UnexpectedInput, UnexpectedToken

Token = Tok  # lark's tokens are ``str`` with the same attributes as ours

__all__ = ["grammar_text", "parse_expr", "parse_program", "parse_term"]

_BRACKET_OPEN = {"LPAR", "LSQB", "LBRACE"}
_BRACKET_CLOSE = {"RPAR", "RSQB", "RBRACE"}
#: a line that ends with one of these continues on the next line
_CONTINUE_AFTER = {
    "BITRANS", "TRANS", "SEMI", "COLON", "DCOLON", "COLONSEMI", "COMMA", "EQUALS", "EQEQ",
    "RESTRICT", "ARROW", "PLUS", "MINUS", "MUL_OP", "POW", "AND", "OR", "NOT", "AS",
    "CONNECT", "EXPOSE", "LE", "GE", "NE", "DOT", "DOTDOT", "ASSIGN", "QMARK", "BANG",
    "PORT", "SCHEMA", "AUTOMATON", "PROPERTY",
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
    "NOT": "'not'", "PROPERTY_TEXT": "'|=' and a formula",
    "PROPERTY": "'property'",
}


def grammar_text() -> str:
    """The text of ``grammar.lark`` (the single source of truth for the notation)."""
    return Path(__file__).with_name("grammar.lark").read_text(encoding="utf-8")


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
    """lark's LALR(1) parser; the AST is built by :class:`Builder` as rules are reduced.
    Built on first need (an error to explain, or stale stored tables)."""
    from lark import Lark

    return Lark(
        grammar_text(),
        parser="lalr",
        lexer="basic",
        start=["start", "term_start", "expr_start"],
        postlex=_LineEnds(),
        transformer=_BUILDER,
        keep_all_tokens=True,
        maybe_placeholders=False,
        lexer_callbacks={"COMMENT": _collect_comment},
    )


@lru_cache(maxsize=1)
def _fast() -> FastParser:
    """The same tables, driven by a leaner loop (see ``_fast.py``): the stored tables
    when ``grammar.lark`` has not changed since they were made, else lark's."""
    from . import _tables

    grammar = grammar_text()
    tables = _tables.load(grammar)
    if tables is None:
        tables = _tables.from_lark(_parser(), grammar)
    return FastParser(tables, _BUILDER, _CONTINUE_AFTER, _CONTINUE_BEFORE, _BRACKET_OPEN,
                      _BRACKET_CLOSE)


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


def _acceptable(err: UnexpectedToken) -> set[str]:
    """The terminals the parser would really accept at the error (LALR's state tables
    merge lookaheads, so ``err.expected`` can list tokens that lead to an error too)."""
    try:
        accepted: set[str] = err.interactive_parser.accepts()  # type: ignore[no-untyped-call]
        return accepted or set(err.expected)
    except Exception:  # the cursor is lark's; never let its failure hide the real error
        return set(err.expected)


def _convert_error(err: UnexpectedInput, file: str, text: str) -> RSSyntaxError:
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedToken

    if isinstance(err, UnexpectedToken):
        tok = err.token
        err.expected = _acceptable(err)
        if tok.type == "$END" or tok.line is None:
            lines = _lines(text) or [""]
            span = Span(file, len(lines), len(lines[-1]) + 1, len(lines), len(lines[-1]) + 2)
            return RSSyntaxError("unexpected end of input" + _friendly(err.expected), span)
        span = tok_span(file, tok)
        if tok.type == "_NL":
            span = Span(file, span.line, span.col, span.line, span.col + 1)
        joined = _joined_by_operator(text, tok)
        if joined is not None:
            op, line = joined
            where = "the previous line" if line == span.line - 1 else f"line {line}"
            return RSSyntaxError(
                f"unexpected {_describe(tok)}: {where} ends with the operator '{op}', "
                "which continues its statement onto this line", span)
        return RSSyntaxError(f"unexpected {_describe(tok)}" + _friendly(err.expected), span)
    if isinstance(err, UnexpectedCharacters):
        line, col = err.line, err.column
        pos = err.pos_in_stream if err.pos_in_stream is not None else -1
        ch = text[pos] if 0 <= pos < len(text) else "?"
        span = Span(file, line, col, line, col + 1)
        return RSSyntaxError(f"unexpected character {ch!r}", span)
    if isinstance(err, UnexpectedEOF):
        lines = _lines(text) or [""]
        span = Span(file, len(lines), len(lines[-1]) + 1, len(lines), len(lines[-1]) + 2)
        return RSSyntaxError("unexpected end of input" + _friendly(set(err.expected)), span)
    return RSSyntaxError(str(err), Span(file, 1, 1, 1, 2))


def _joined_by_operator(text: str, bad: Token) -> tuple[str, int] | None:
    """The operator that ends the line before ``bad``'s line (and that line's number),
    when that operator (outside brackets) joined the lines into one statement.

    ``T = A ;`` followed by ``U = A`` reads as ``T = A ; U = A`` and fails at the second
    ``=``: the mistake is on the line before.
    """
    if bad.type in ("_NL", "$END") or not bad.line:
        return None
    before: list[Token] = []
    depth = 0
    try:
        for tok in _fast().tokens(text, lambda _: None):
            if tok.type == "$END" or (tok.start_pos or 0) >= (bad.start_pos or 0):
                break
            if tok.type == "_NL":
                continue
            if tok.type in _BRACKET_OPEN:
                depth += 1
            elif tok.type in _BRACKET_CLOSE:
                depth = max(0, depth - 1)
            before.append(tok)
    except Unparsed:
        return None
    on_line = [t for t in before if t.line == bad.line]
    first = on_line[0] if on_line else bad
    earlier = [t for t in before if t.line is not None and t.line < bad.line]
    if depth or not earlier or first.type in _CONTINUE_BEFORE:
        return None
    last = earlier[-1]
    return (str(last), last.line or 0) if last.type in _CONTINUE_AFTER else None


_LOCK = threading.Lock()
_BUILDER = Builder()
_COMMENTS: list[Token] = []


def _collect_comment(tok: Token) -> Token:
    _COMMENTS.append(tok)
    return tok


def _lines(text: str) -> list[str]:
    """The source lines as lark counts them (only ``\\n`` ends a line)."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [ln[:-1] if ln.endswith("\r") else ln for ln in lines]


def _run(text: str, file: str, start: str) -> tuple[Any, list[A.Comment], frozenset[int]]:
    with _LOCK:  # the builder and the comment list are shared by every parse
        fast = _fast()
        _BUILDER.reset(file)
        _COMMENTS.clear()
        collecting = gc.isenabled()
        gc.disable()  # the parse allocates only acyclic objects: no cycles to collect
        try:
            try:
                result = fast.parse(text, start, _COMMENTS.append)
            except Unparsed:
                # the fast driver found something wrong: let lark's own parser say what
                _BUILDER.reset(file)
                _COMMENTS.clear()
                result = _lark_parse(text, file, start)
        finally:
            if collecting:
                gc.enable()
            _BUILDER.reset(file)
        comments = list(_COMMENTS)
        _COMMENTS.clear()
    lines = _lines(text)
    kept = []
    for tok in comments:
        line = tok.line or 0
        before = lines[line - 1][: (tok.column or 1) - 1] if 0 < line <= len(lines) else ""
        kept.append(A.Comment(line, str(tok)[2:], own_line=not before.strip()))
    blanks = frozenset(i + 1 for i, ln in enumerate(lines) if not ln.strip())
    return result, kept, blanks


def _lark_parse(text: str, file: str, start: str) -> Any:
    """Parse with lark's own driver; its errors become located :class:`RSSyntaxError`."""
    from lark.exceptions import UnexpectedInput

    parser = _parser()
    try:
        return parser.parse(text, start=start)
    except UnexpectedInput as err:
        raise _convert_error(err, file, text) from None


def _check_text(text: object, file: str) -> str:
    """``text`` without a leading byte-order mark; a located error for a NUL."""
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, not {type(text).__name__}")
    text = text.removeprefix("\ufeff")
    at = text.find("\x00")
    if at >= 0:
        line = text.count("\n", 0, at) + 1
        col = at - (text.rfind("\n", 0, at) + 1) + 1
        raise RSSyntaxError("the input contains a NUL character",
                            Span(file, line, col, line, col + 1))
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
