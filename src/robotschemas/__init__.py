"""robotschemas: the RS (Robot Schemas) model of computation of D. M. Lyons.

Robot task plans written as process expressions over concurrent schema instances that
talk through ports; every plan has a precise meaning as a port automaton.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .errors import Diagnostic as Diagnostic
from .errors import RSError as RSError
from .errors import RSLimitError as RSLimitError
from .errors import RSRuntimeError as RSRuntimeError
from .errors import RSStaticError as RSStaticError
from .errors import RSSyntaxError as RSSyntaxError
from .errors import Span as Span

if TYPE_CHECKING:
    from .expressions import evaluate as evaluate
    from .syntax.check import check_program as check_program
    from .syntax.parser import parse_expr as parse_expr
    from .syntax.parser import parse_program as parse_program
    from .syntax.parser import parse_term as parse_term
    from .syntax.printer import format_expr as format_expr
    from .syntax.printer import format_program as format_program
    from .syntax.printer import format_term as format_term

#: the facade's functions, imported on first use (so that ``import robotschemas`` and
#: the ``rs`` command load only what a job needs): name -> module
_LAZY = {
    "evaluate": "expressions",
    "check_program": "syntax.check",
    "parse_expr": "syntax.parser",
    "parse_program": "syntax.parser",
    "parse_term": "syntax.parser",
    "format_expr": "syntax.printer",
    "format_program": "syntax.printer",
    "format_term": "syntax.printer",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'robotschemas' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


__version__ = "0.1.0"

__all__ = [
    "Diagnostic",
    "RSError",
    "RSLimitError",
    "RSRuntimeError",
    "RSStaticError",
    "RSSyntaxError",
    "Span",
    "__version__",
    "check_program",
    "evaluate",
    "format_expr",
    "format_program",
    "format_term",
    "parse_expr",
    "parse_program",
    "parse_term",
]
