"""Parse property formulas (``grammar.lark``) into :mod:`.formula` trees.

Every failure is an :class:`~robotschemas.errors.RSSyntaxError` located in the
formula's text: ``file``, ``line`` and ``col`` say where that text starts (a formula
given with ``-p`` starts at line 1, column 1 of ``<formula>``; one declared in a
program starts where it is written), so the error renders like a program error, with
the line and a caret.

Examples
--------
>>> from .formula import render
>>> render(parse_ltl("[] (grasp?_ -> !drop!_ U release?_)"))
'always (grasp?_ -> not drop!_ until release?_)'
>>> render(parse_ltl("response(grasp?x, release!x) within 5 globally"))
'response(grasp?x, release!x) within 5 globally'
>>> from .formula import render_mu
>>> render_mu(parse_mu("[true*]<true>true"))
'[true*]<true>true'
>>> parse_ltl("always (p?1 ->")
Traceback (most recent call last):
...
robotschemas.errors.RSSyntaxError: unexpected end of the formula; expected a formula
"""

from __future__ import annotations

import threading
from functools import lru_cache
from importlib import resources
from typing import Any

from lark import Lark, Token, Transformer
from lark.exceptions import (
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    UnexpectedToken,
    VisitError,
)

from ..errors import RSSyntaxError, Span
from . import formula as F

__all__ = ["grammar_text", "parse_ltl", "parse_mu"]


def grammar_text() -> str:
    """The text of ``verify/grammar.lark``."""
    return resources.files(__package__).joinpath("grammar.lark").read_text(encoding="utf-8")


_LOCK = threading.Lock()


@lru_cache(maxsize=1)
def _parser() -> Lark:
    return Lark(grammar_text(), parser="lalr", lexer="contextual",
                start=["ltl_start", "mu_start"], propagate_positions=False,
                maybe_placeholders=False)


_FRIENDLY = {
    "LABEL": "a label (p?1, q!_, c.v)", "STATE": "a state atom (@ok, @abort, @end, "
    "@stuck)", "LPAR": "'('", "RPAR": "')'", "LSQB": "'['", "RSQB": "']'", "COMMA": "','",
    "INT": "a number", "VAR": "a variable", "DOT": "'.'", "GT": "'>'", "LT": "'<'",
    "LE": "'<='", "$END": "the end of the formula", "IFF": "'<->'", "IMPLIES": "'->'",
    "MU_IMPLIES": "'=>'", "NOT": "'not'", "ALWAYS": "'always'", "EVENTUALLY":
    "'eventually'", "NEXT": "'next'", "UNTIL": "'until'", "UNLESS": "'unless'",
    "RELEASE": "'release'", "PATTERN": "a pattern", "STAR": "'*'", "PLUS": "'+'",
}
#: tokens that can start a formula: "expected a formula" stands for all of them
_STARTERS = {"LABEL", "STATE", "TAU", "TICK", "ANY", "TRUE", "FALSE", "NOT", "ALWAYS",
             "EVENTUALLY", "NEXT", "NEVER", "LPAR", "PATTERN"}
_MU_STARTERS = {"TRUE", "FALSE", "VAR", "NOT", "LSQB", "LT", "LPAR", "MU", "NU"}


def _expected(names: set[str], mu: bool) -> str:
    starters = _MU_STARTERS if mu else _STARTERS
    shown: list[str] = []
    names = set(names)
    if len(names & starters) >= 4:
        shown.append("a formula")
        names -= starters
    for n in sorted(names):
        if n.startswith("__"):
            continue
        text = "a bound [<=N]" if n == "LSQB" and not mu else _FRIENDLY.get(
            n, f"'{n.lower()}'")
        if text not in shown:
            shown.append(text)
    if not shown:
        return ""
    if len(shown) > 8:
        shown = [*shown[:8], "..."]
    return "; expected " + (shown[0] if len(shown) == 1 else "one of " + ", ".join(shown))


def _error(err: UnexpectedInput, text: str, where: Span, mu: bool) -> RSSyntaxError:
    def at(col: int, width: int = 1) -> Span:
        return Span(where.file, where.line, where.col + col - 1, where.line,
                    where.col + col - 1 + max(width, 1))

    end_col = len(text.rstrip()) + 1
    if isinstance(err, UnexpectedToken):
        tok = err.token
        try:
            expected: set[str] = err.interactive_parser.accepts()  # type: ignore[no-untyped-call]
        except Exception:  # lark's cursor; never let it hide the real error
            expected = set(err.expected)
        if tok.type == "$END":
            return RSSyntaxError("unexpected end of the formula" + _expected(expected, mu),
                                 at(end_col))
        hint = ""
        if tok.type == "VAR" and not mu:
            hint = (" (a label is a port name, '?', '!' or '.', and a value: p?1, q!_; "
                    "state atoms start with @)")
        elif tok.type in ("MU", "NU"):
            hint = f" (put {tok} ... in parentheses here)"
        return RSSyntaxError(f"unexpected '{tok}'" + hint + _expected(expected, mu),
                             at(tok.column or 1, len(str(tok))))
    if isinstance(err, UnexpectedCharacters):
        pos = err.pos_in_stream if err.pos_in_stream is not None else -1
        ch = text[pos] if 0 <= pos < len(text) else "?"
        hint = ""
        if ch in "?!" or ch == ".":
            hint = " (a label is a port name, '?', '!' or '.', and a value: p?1, q!_)"
        elif ch == "@":
            hint = " (state atoms are @ok, @abort, @end and @stuck)"
        return RSSyntaxError(f"unexpected character {ch!r}{hint}", at(err.column))
    if isinstance(err, UnexpectedEOF):
        return RSSyntaxError("unexpected end of the formula" + _expected(
            set(err.expected), mu), at(end_col))
    return RSSyntaxError(str(err), at(1))


def _parse(text: str, start: str, where: Span) -> Any:
    if not isinstance(text, str):
        raise TypeError(f"a formula must be a str, not {type(text).__name__}")
    if "\n" in text.strip():
        raise RSSyntaxError("a formula is one line", Span(where.file, where.line,
                                                          where.col, where.line,
                                                          where.col + 1))
    with _LOCK:
        try:
            tree = _parser().parse(text, start=start)
        except UnexpectedInput as err:
            raise _error(err, text, where, start == "mu_start") from None
    builder = _Builder(text, where)
    try:
        try:
            return builder.transform(tree)
        except VisitError as wrapped:
            raise wrapped.orig_exc from None
    except _BuildError as e:
        raise RSSyntaxError(e.message, Span(where.file, where.line, where.col + e.col - 1,
                                            where.line, where.col + e.col - 1 + e.width)
                            ) from None


def parse_ltl(text: str, file: str = "<formula>", line: int = 1, col: int = 1) -> F.Formula:
    """Parse an LTL property (``file``/``line``/``col``: where its text starts)."""
    result: F.Formula = _parse(text, "ltl_start", Span(file, line, col, line, col + 1))
    return result


def parse_mu(text: str, file: str = "<formula>", line: int = 1, col: int = 1
             ) -> F.MuFormula:
    """Parse a mu-calculus property (mCRL2's notation, see the module doc)."""
    result: F.MuFormula = _parse(text, "mu_start", Span(file, line, col, line, col + 1))
    return result


class _BuildError(Exception):
    def __init__(self, message: str, col: int, width: int = 1) -> None:
        super().__init__(message)
        self.message = message
        self.col = col
        self.width = width


def _col(tok: Any) -> int:
    return int(getattr(tok, "column", 0) or 0)


class _Builder(Transformer):  # type: ignore[type-arg]
    """lark tree -> :mod:`.formula`; keyword tokens carry the column."""

    def __init__(self, text: str, where: Span) -> None:
        super().__init__()
        self.text = text
        self.where = where

    # ------------------------------------------------------------------ LTL
    def ltl_start(self, c: list[Any]) -> F.Formula:
        return c[0]  # type: ignore[no-any-return]

    def label_atom(self, c: list[Token]) -> F.Atom:
        return F.Atom("label", str(c[0]), col=_col(c[0]))

    def state_atom(self, c: list[Token]) -> F.Atom:
        text = str(c[0])
        if text not in ("@ok", "@abort", "@end", "@stuck"):
            raise _BuildError(f"unknown state atom {text!r} (the state atoms are @ok, "
                              "@abort, @end and @stuck)", _col(c[0]), len(text))
        return F.Atom("state", text, col=_col(c[0]))

    def word_atom(self, c: list[Token]) -> F.Atom:
        return F.Atom("word", str(c[0]), col=_col(c[0]))

    def group(self, c: list[Any]) -> F.Formula:
        return c[1]  # type: ignore[no-any-return]

    def bound(self, c: list[Token]) -> int:
        return int(c[2])

    def _unary(self, op: str, c: list[Any]) -> F.Unary:
        bound = c[1] if len(c) == 3 else None
        return F.Unary(op, c[-1], bound, col=_col(c[0]))

    def not_(self, c: list[Any]) -> F.Unary:
        return self._unary("not", c)

    def always(self, c: list[Any]) -> F.Unary:
        return self._unary("always", c)

    def eventually(self, c: list[Any]) -> F.Unary:
        return self._unary("eventually", c)

    def next_(self, c: list[Any]) -> F.Unary:
        return self._unary("next", c)

    def never(self, c: list[Any]) -> F.Unary:
        return self._unary("never", c)

    def _binary(self, op: str, c: list[Any]) -> F.Binary:
        bound = c[2] if len(c) == 4 else None
        return F.Binary(op, c[0], c[-1], bound, col=_col(c[1]))

    def iff(self, c: list[Any]) -> F.Binary:
        return self._binary("<->", c)

    def implies(self, c: list[Any]) -> F.Binary:
        return self._binary("->", c)

    def or_(self, c: list[Any]) -> F.Binary:
        return self._binary("or", c)

    def and_(self, c: list[Any]) -> F.Binary:
        return self._binary("and", c)

    def until(self, c: list[Any]) -> F.Binary:
        return self._binary("until", c)

    def unless(self, c: list[Any]) -> F.Binary:
        return self._binary("unless", c)

    def release(self, c: list[Any]) -> F.Binary:
        return self._binary("release", c)

    def pattern(self, c: list[Any]) -> F.Pattern:
        name_tok = c[0]
        name = str(name_tok)
        args = [x for x in c[1:] if not isinstance(x, Token | F.Scope | _Within)]
        within = next((x.n for x in c if isinstance(x, _Within)), None)
        scope = next((x for x in c if isinstance(x, F.Scope)), None)
        want = F.PATTERN_ARITY[name]
        if len(args) != want:
            shape = {1: f"{name}(P)", 2: "precedence(S, P)" if name == "precedence"
                     else "response(P, S)"}[want]
            raise _BuildError(f"{name} takes {want} formula{'s' if want > 1 else ''}: "
                              f"{shape}", _col(name_tok), len(name))
        if within is not None and name != "response":
            raise _BuildError("'within N' is for response(P, S) only", _col(name_tok),
                              len(name))
        return F.Pattern(name, tuple(args), within, scope, col=_col(name_tok))

    def within(self, c: list[Token]) -> _Within:
        return _Within(int(c[1]))

    def globally(self, c: list[Any]) -> F.Scope:
        return F.Scope("globally")

    def before(self, c: list[Any]) -> F.Scope:
        return F.Scope("before", c[1])

    def after(self, c: list[Any]) -> F.Scope:
        return F.Scope("after", c[1])

    def after_until(self, c: list[Any]) -> F.Scope:
        return F.Scope("after_until", c[1], c[3])

    def between(self, c: list[Any]) -> F.Scope:
        return F.Scope("between", c[1], c[3])

    # ---------------------------------------------------------------- mu
    def mu_start(self, c: list[Any]) -> F.MuFormula:
        return c[0]  # type: ignore[no-any-return]

    def mu(self, c: list[Any]) -> F.Fixpoint:
        return F.Fixpoint("mu", str(c[1]), c[3], col=_col(c[1]))

    def nu(self, c: list[Any]) -> F.Fixpoint:
        return F.Fixpoint("nu", str(c[1]), c[3], col=_col(c[1]))

    def mu_implies(self, c: list[Any]) -> F.MuBinary:
        return F.MuBinary("=>", c[0], c[2])

    def mu_or(self, c: list[Any]) -> F.MuBinary:
        return F.MuBinary("||", c[0], c[2])

    def mu_and(self, c: list[Any]) -> F.MuBinary:
        return F.MuBinary("&&", c[0], c[2])

    def mu_not(self, c: list[Any]) -> F.MuNot:
        return F.MuNot(c[1], col=_col(c[0]))

    def box(self, c: list[Any]) -> F.Modal:
        return F.Modal(True, c[1], c[3])

    def diamond(self, c: list[Any]) -> F.Modal:
        return F.Modal(False, c[1], c[3])

    def mu_true(self, c: list[Any]) -> F.MuConst:
        return F.MuConst(True)

    def mu_false(self, c: list[Any]) -> F.MuConst:
        return F.MuConst(False)

    def mu_var(self, c: list[Token]) -> F.MuVar:
        return F.MuVar(str(c[0]), col=_col(c[0]))

    def mu_group(self, c: list[Any]) -> F.MuFormula:
        return c[1]  # type: ignore[no-any-return]

    def reg_choice(self, c: list[Any]) -> F.Reg:
        return F.Reg("+", c[0], c[2])

    def reg_concat(self, c: list[Any]) -> F.Reg:
        return F.Reg(".", c[0], c[2])

    def reg_repeat(self, c: list[Any]) -> F.Reg:
        return F.Reg("*", c[0])

    def reg_group(self, c: list[Any]) -> F.Regular:
        return c[1]  # type: ignore[no-any-return]

    def act_label(self, c: list[Token]) -> F.Act:
        return F.Act(str(c[0]), col=_col(c[0]))

    def act_word(self, c: list[Token]) -> F.Act:
        return F.Act(str(c[0]), col=_col(c[0]))

    def act_not(self, c: list[Any]) -> F.RegNot:
        return F.RegNot(c[1])


class _Within:
    def __init__(self, n: int) -> None:
        self.n = n
