"""Errors and diagnostics shared by every part of robotschemas.

The hierarchy is ``RSError > RSSyntaxError | RSStaticError | RSRuntimeError |
RSLimitError | RSValueError | RSTypeError`` (the last two are also ``ValueError`` and
``TypeError``, for arguments of the API).  Source errors carry a :class:`Span`, and
:func:`render_diagnostic` prints them as ``FILE:LINE:COL: error: message`` followed by
the source line and a caret under the offending column.

Examples
--------
>>> span = Span("plan.rs", 1, 5, 1, 8)
>>> d = Diagnostic("error", "undefined schema 'Foo'", span)
>>> print(render_diagnostic(d, "A = Foo ; B"))
plan.rs:1:5: error: undefined schema 'Foo'
    A = Foo ; B
        ^~~
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

__all__ = [
    "NO_SPAN",
    "Diagnostic",
    "RSError",
    "RSLimitError",
    "RSRuntimeError",
    "RSStaticError",
    "RSSyntaxError",
    "RSTypeError",
    "RSValueError",
    "Span",
    "render_diagnostic",
    "source_lines",
]


class Span(NamedTuple):
    """A region of source text: 1-based line and column, end exclusive.

    A named tuple (not a dataclass) because the parser makes one per node: tuples are
    made several times faster.
    """

    file: str
    line: int
    col: int
    end_line: int
    end_col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


NO_SPAN = Span("<unknown>", 0, 0, 0, 0)


@dataclass(frozen=True)
class Diagnostic:
    """One message about a program: severity is ``"error"``, ``"warning"`` or ``"note"``."""

    severity: str
    message: str
    span: Span = NO_SPAN

    def to_json(self) -> dict[str, object]:
        return {
            "file": self.span.file,
            "line": self.span.line,
            "col": self.span.col,
            "severity": self.severity,
            "message": self.message,
        }


class RSError(Exception):
    """Base of every error robotschemas raises on purpose."""


class RSSyntaxError(RSError):
    """The text is not a program of the RS notation."""

    def __init__(self, message: str, span: Span = NO_SPAN) -> None:
        super().__init__(message)
        self.message = message
        self.span = span

    @property
    def diagnostic(self) -> Diagnostic:
        return Diagnostic("error", self.message, self.span)


class RSStaticError(RSError):
    """The program parses but breaks a static rule (see ``syntax.check``)."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        first = diagnostics[0].message if diagnostics else "static error"
        more = f" (and {len(diagnostics) - 1} more)" if len(diagnostics) > 1 else ""
        super().__init__(first + more)
        self.diagnostics = diagnostics


class RSRuntimeError(RSError):
    """Evaluation or execution failed (division by zero, unknown function, ...)."""

    def __init__(self, message: str, span: Span = NO_SPAN) -> None:
        super().__init__(message)
        self.message = message
        self.span = span


class RSLimitError(RSError):
    """A bound given by the user was reached; results are inconclusive."""


class RSValueError(RSError, ValueError):
    """An argument of the API has a wrong value (the message names the argument)."""


class RSTypeError(RSError, TypeError):
    """An argument of the API has a wrong type (the message names the argument)."""


def source_lines(source: str) -> list[str]:
    """``source`` split into lines as the lexer counts them (only ``\\n`` ends a line;
    ``"\\f"``, ``"\\u2028"``... end none), for :func:`render_diagnostic`."""
    return source.split("\n")


def render_diagnostic(diag: Diagnostic, source: str | list[str] | None) -> str:
    """Render ``diag`` as ``FILE:LINE:COL: severity: message`` plus a caret excerpt.

    ``source`` is the text the span points into, or its :func:`source_lines` (split
    once when many diagnostics are rendered).  Tabs are shown as spaces to the next
    multiple of 4, and the caret is placed under the character the column counts.

    >>> d = Diagnostic("error", "undefined 'Foo'", Span("p.rs", 1, 6, 1, 9))
    >>> print(render_diagnostic(d, "\\tA ; Foo"))
    p.rs:1:6: error: undefined 'Foo'
            A ; Foo
                ^~~
    """
    span = diag.span
    head = f"{span.file}:{span.line}:{span.col}: {diag.severity}: {diag.message}"
    if source is None or span.line <= 0:
        return head
    lines = source_lines(source) if isinstance(source, str) else source
    if span.line > len(lines):
        return head
    raw = lines[span.line - 1].removesuffix("\r")
    text = raw.expandtabs(4)
    col = min(max(span.col, 1), len(raw) + 1)
    end = col + 1
    if span.end_line == span.line and span.end_col > span.col:
        end = min(span.end_col, len(raw) + 1)
    # columns count characters of the raw line; the excerpt shows tabs expanded
    start_x = len(raw[: col - 1].expandtabs(4))
    end_x = max(len(raw[: end - 1].expandtabs(4)), start_x + 1)
    caret = " " * start_x + "^" + "~" * (end_x - start_x - 1)
    return f"{head}\n    {text}\n    {caret}"
