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


def render_diagnostic(diag: Diagnostic, source: str | None) -> str:
    """Render ``diag`` as ``FILE:LINE:COL: severity: message`` plus a caret excerpt."""
    span = diag.span
    head = f"{span.file}:{span.line}:{span.col}: {diag.severity}: {diag.message}"
    if source is None or span.line <= 0:
        return head
    lines = source.split("\n")  # as the lexer counts lines: "\f", "\u2028"... end none
    if span.line > len(lines):
        return head
    text = lines[span.line - 1].removesuffix("\r").expandtabs(4)
    col = max(span.col, 1)
    width = 1
    if span.end_line == span.line and span.end_col > span.col:
        width = span.end_col - span.col
    width = max(1, min(width, len(text) - col + 1))
    caret = " " * (col - 1) + "^" + "~" * (width - 1)
    return f"{head}\n    {text}\n    {caret}"
