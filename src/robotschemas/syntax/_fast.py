"""A faster driver for the same LALR(1) tables: one master regex for the lexer, the
line-end rules inline, and a tight shift/reduce loop over lark's parse table.

Everything that defines the language still comes from ``grammar.lark`` through lark:
the terminals (and their order and keyword collisions), the parse table and the rule
callbacks (our :class:`~._build.Builder`).  Only the loop is ours.  On any error the
caller re-runs lark's own parser on the text, so error messages are lark's (converted by
``parser._convert_error``); this path never decides that a text is wrong by itself.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from typing import Any

from lark import Lark, Token
from lark.lexer import PatternStr
from lark.parsers.lalr_analysis import Shift

__all__ = ["FastParser", "Unparsed"]


class Unparsed(Exception):
    """The fast path gave up; the caller falls back to lark (which reports the error)."""


class FastParser:
    def __init__(self, lark_obj: Lark, continue_after: set[str], continue_before: set[str],
                 opening: set[str], closing: set[str]) -> None:
        terms = list(lark_obj.terminals)
        ignore = set(lark_obj.ignore_tokens)
        name_re: dict[str, re.Pattern[str]] = {
            t.name: re.compile(t.pattern.to_regexp()) for t in terms
            if not isinstance(t.pattern, PatternStr)}
        # string terminals that a regex terminal also matches in full are keywords: lark
        # lexes them with the regex terminal and retypes the match; do the same
        self.retype: dict[str, dict[str, str]] = {}
        main = []
        for t in terms:
            if isinstance(t.pattern, PatternStr):
                host = next((n for n, rx in name_re.items()
                             if rx.fullmatch(t.pattern.value) and
                             _priority(terms, n) == t.priority), None)
                if host is not None:
                    self.retype.setdefault(host, {})[t.pattern.value] = t.name
                    continue
            main.append(t)
        main.sort(key=lambda x: (-x.priority, -x.pattern.max_width, -len(x.pattern.value),
                                 x.name))
        self.groups = [t.name for t in main]
        self.master = re.compile("|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})"
                                          for t in main))
        self.ignore = ignore
        self.after = continue_after
        self.before = continue_before
        self.opening = opening
        self.closing = closing
        parser = lark_obj.parser.parser.parser  # lark's LALR _Parser
        self.start_states = parser.parse_table.start_states
        self.end_states = parser.parse_table.end_states
        # the table with plain-string keys; a reduce is (rule size, rule name, callback)
        self.table: dict[int, dict[str, tuple[bool, Any]]] = {}
        for state, row in parser.parse_table.states.items():
            plain: dict[str, tuple[bool, Any]] = {}
            for key, (action, arg) in row.items():
                if action is Shift:
                    plain[str(key)] = (True, arg)
                else:
                    plain[str(key)] = (False, (len(arg.expansion), str(arg.origin.name),
                                               parser.callbacks[arg]))
            self.table[state] = plain

    def tokens(self, text: str, on_comment: Callable[[Token], Any]) -> Iterator[Token]:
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
        pending: Token | None = None
        last: Token | None = None
        new: Callable[..., Token] = Token._future_new  # what Token(...) calls, minus a hop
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
        yield Token("$END", "", 0, 1, 1) if last is None else Token.new_borrow_pos(
            "$END", "", last)

    def parse(self, text: str, start: str, on_comment: Callable[[Token], Any]) -> Any:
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


def _priority(terms: list[Any], name: str) -> int:
    for t in terms:
        if t.name == name:
            return int(t.priority)
    return 0
