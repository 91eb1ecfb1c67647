"""A faster driver for the same LALR(1) tables: one master regex for the lexer, the
line-end rules inline, and a tight shift/reduce loop over lark's parse table.

Everything that defines the language still comes from ``grammar.lark`` through lark:
the terminals (and their order and keyword collisions), the parse table and the shape
of every rule's children, stored by ``_tables.py``; the callbacks are our
:class:`~._build.Builder`'s methods.  Only the loop is ours, and it needs no lark at
all (``rs check`` of a small file never imports it).  On any error the caller re-runs
lark's own parser on the text, so error messages are lark's (converted by
``parser._convert_error``); this path never decides that a text is wrong by itself.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from typing import Any

from ._build import Tok
from ._tables import Tables

__all__ = ["FastParser", "Unparsed"]


class Unparsed(Exception):
    """The fast path gave up; the caller falls back to lark (which reports the error)."""


class _Tree:
    """What an inlined rule (``__x_star_n``) builds: its children, for the parent to
    splice in (lark's default callback builds a ``Tree`` for it, which is spliced)."""

    __slots__ = ("children",)

    def __init__(self, children: list[Any]) -> None:
        self.children = children


def _callback(builder: Any, name: str, expand1: bool, splice: list[int]
              ) -> Callable[[list[Any]], Any]:
    """The reduce callback lark would make for a rule with these properties: the
    spliced children inlined, then a single child passed through (``?rule``), then the
    builder's method (or, for an inlined rule, a :class:`_Tree`)."""
    method: Callable[[list[Any]], Any] = getattr(builder, name, None) or _Tree
    if expand1:
        inner = method

        def method(children: list[Any]) -> Any:
            return children[0] if len(children) == 1 else inner(children)
    if splice:
        build, at = method, frozenset(splice)

        def method(children: list[Any]) -> Any:
            out: list[Any] = []
            for i, c in enumerate(children):
                if i not in at:
                    out.append(c)
                elif out:
                    out.extend(c.children)
                else:  # a left-recursive list (`x*`) grows in place: no copy, linear
                    out = c.children
            return build(out)
    return method


class FastParser:
    def __init__(self, tables: Tables, builder: Any, continue_after: set[str],
                 continue_before: set[str], opening: set[str], closing: set[str]) -> None:
        self.retype: dict[str, dict[str, str]] = tables["retype"]
        self.master = re.compile("|".join(f"(?P<{name}>{rx})"
                                          for name, rx in tables["terminals"]))
        self.ignore = set(tables["ignore"])
        self.after = continue_after
        self.before = continue_before
        self.opening = opening
        self.closing = closing
        self.start_states: dict[str, int] = tables["start"]
        self.end_states: dict[str, int] = tables["end"]
        callbacks = [(size, origin, _callback(builder, name, expand1, splice))
                     for size, origin, name, expand1, splice in tables["rules"]]
        # per state: terminal or rule -> (shift?, next state | (size, rule, callback))
        self.table: list[dict[str, tuple[bool, Any]]] = [
            {key: (True, arg) if shift else (False, callbacks[arg])
             for key, (shift, arg) in row.items()}
            for row in tables["states"]]

    def tokens(self, text: str, on_comment: Callable[[Tok], Any]) -> Iterator[Tok]:
        """Lex ``text`` and apply the line-end rules (as the post-lexer does), ending
        with ``$END``."""
        match = self.master.match
        retype = self.retype
        ignore = self.ignore
        after, before = self.after, self.before
        opening, closing = self.opening, self.closing
        pos = 0
        n = len(text)
        line = 1
        line_start = 0
        depth = 0
        prev_type: str | None = None
        pending: Tok | None = None
        last: Tok | None = None
        new = Tok.make
        while pos < n:
            m = match(text, pos)
            if m is None:
                raise Unparsed("no terminal matches here")
            kind = m.lastgroup
            assert kind is not None
            value = m.group()
            end = m.end()
            newlines = value.count("\n")
            if newlines:
                end_line = line + newlines
                end_col = end - (text.rfind("\n", pos, end) + 1) + 1
            else:
                end_line = line
                end_col = end - line_start + 1
            if kind in ignore:
                if kind == "COMMENT":
                    on_comment(new(kind, value, pos, line, pos - line_start + 1, end_line,
                                   end_col, end))
            else:
                table = retype.get(kind)
                if table is not None:
                    kind = table.get(value, kind)
                tok = new(kind, value, pos, line, pos - line_start + 1, end_line, end_col, end)
                if kind == "_NL":
                    if pending is None and depth == 0 and prev_type is not None \
                            and prev_type not in after:
                        pending = tok
                else:
                    if pending is not None:
                        if kind not in before:
                            yield pending
                        pending = None
                    if kind in opening:
                        depth += 1
                    elif kind in closing:
                        depth = max(0, depth - 1)
                    prev_type = kind
                    last = tok
                    yield tok
            if newlines:
                line += newlines
                line_start = text.rfind("\n", pos, end) + 1
            pos = end
        if pending is not None:
            yield pending
            last = pending
        if last is None:
            yield new("$END", "", 0, 1, 1, 1, 1, 0)
        else:
            yield new("$END", "", last.start_pos, last.line, last.column, last.end_line,
                      last.end_column, last.end_pos)

    def parse(self, text: str, start: str, on_comment: Callable[[Tok], Any]) -> Any:
        table = self.table
        end_state = self.end_states[start]
        state = self.start_states[start]
        state_stack = [state]
        value_stack: list[Any] = []
        push_state = state_stack.append
        push_value = value_stack.append
        for tok in self.tokens(text, on_comment):
            ttype = tok.type
            while True:
                step = table[state].get(ttype)
                if step is None:
                    raise Unparsed("unexpected token")
                shift, arg = step
                if shift:
                    if ttype == "$END":
                        raise Unparsed("shift at the end")
                    state = arg
                    push_state(state)
                    push_value(tok)
                    break
                size, origin, callback = arg
                if size:
                    children = value_stack[-size:]
                    del state_stack[-size:]
                    del value_stack[-size:]
                else:
                    children = []
                value = callback(children)
                state = table[state_stack[-1]][origin][1]
                push_state(state)
                push_value(value)
                if ttype == "$END" and state == end_state:
                    return value
        raise Unparsed("the input ended early")

