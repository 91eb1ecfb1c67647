"""Small helpers shared by the syntax tests."""

from __future__ import annotations

from robotschemas.errors import RSSyntaxError
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program

Diag = tuple[int, int, str]  # (line, col, message)


def diagnostics(src: str, severity: str = "error") -> list[Diag]:
    """(line, col, message) of every diagnostic of ``severity`` that check reports."""
    result = check_program(parse_program(src, "t.rs"))
    return [(d.span.line, d.span.col, d.message) for d in result.diagnostics
            if d.severity == severity]


def syntax_error(src: str) -> Diag:
    """(line, col, message) of the syntax error that ``src`` must raise."""
    try:
        parse_program(src, "t.rs")
    except RSSyntaxError as e:
        return (e.span.line, e.span.col, e.message)
    raise AssertionError(f"no syntax error in {src!r}")


def at(src: str, needle: str, nth: int = 0) -> tuple[int, int]:
    """(line, col), 1-based, of the ``nth`` occurrence of ``needle`` in ``src``."""
    pos = -1
    for _ in range(nth + 1):
        pos = src.index(needle, pos + 1)
    line = src.count("\n", 0, pos) + 1
    col = pos - (src.rfind("\n", 0, pos) + 1) + 1
    return line, col
