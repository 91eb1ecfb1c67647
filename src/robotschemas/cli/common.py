"""Helpers shared by the ``rs`` subcommands: loading files, printing diagnostics, and
the argparse types that check every number on the command line where it is parsed
(finite, in range)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn

from ..errors import (
    Diagnostic,
    RSError,
    RSStaticError,
    RSSyntaxError,
    render_diagnostic,
    source_lines,
)
from .files import read_text

if TYPE_CHECKING:  # imported where used: `rs --help` loads none of the front end
    from ..syntax import ast as A
    from ..syntax.check import CheckResult

__all__ = [
    "INTERNAL_ERROR",
    "MAX_COUNT",
    "MAX_SHOWN",
    "UNDECIDED",
    "CommandError",
    "Loaded",
    "add_importer_options",
    "at_least_one",
    "emit_json",
    "files_read",
    "finite",
    "importer_options",
    "load",
    "non_negative",
    "plural",
    "port_number",
    "positive",
    "print_diagnostics",
    "print_table",
    "read_text",
    "report_target_errors",
    "resolve",
    "whole",
]

#: the exit code of an answer that was not reached (a bound, a timeout, undecided)
UNDECIDED = 3
#: the exit code of an internal error (EX_SOFTWARE of sysexits.h)
INTERNAL_ERROR = 70

#: at most this many diagnostics are printed; a count of the rest follows
MAX_SHOWN = 100
#: the largest count or bound an option takes (what a 64-bit integer holds)
MAX_COUNT = 2**63 - 1


class CommandError(RSError):
    """Stop the command with ``message`` on stderr and exit ``code``."""

    def __init__(self, message: str, code: int = 2) -> None:
        super().__init__(message)
        self.message = message
        self.code = code


@dataclass
class Loaded:
    path: str
    source: str
    program: A.Program
    check: CheckResult


def print_diagnostics(diags: Sequence[Diagnostic], source: str | None,
                      path: str | None = None, *, expr: str | None = None,
                      limit: int = MAX_SHOWN) -> None:
    """Print ``diags`` with excerpts of ``source`` (the text of ``path``): a diagnostic
    located in another file (a models file, a control library) quotes that file, one in
    ``<-e>`` the ``-e`` text ``expr``.  The first ``limit``, then a count of the rest.
    """
    lines = source_lines(source) if source is not None else None
    quoted: dict[str, list[str] | None] = {"<-e>": source_lines(expr) if expr else None}
    out = sys.stderr
    for d in diags[:limit]:
        text = lines
        where = d.span.file
        if where == "<-e>" or (path is not None and where not in (path, "<stdin>")):
            if where not in quoted:
                try:
                    quoted[where] = source_lines(read_text(where))
                except RSError:
                    quoted[where] = None
            text = quoted[where]
        out.write(render_diagnostic(d, text) + "\n")
    rest = diags[limit:]
    if rest:
        errors = sum(d.severity == "error" for d in rest)
        parts = [f"{errors} more error{'s' * (errors != 1)}"] if errors else []
        others = len(rest) - errors
        if others:
            parts.append(f"{others} more warning{'s' * (others != 1)} or note"
                         f"{'s' * (others != 1)}")
        out.write(f"rs: {' and '.join(parts)} not shown (the first {limit} are above; "
                  "rs check --json lists every one)\n")


def load(path: str, *, require_clean: bool = True, quiet: bool = False,
         options: Mapping[str, Any] | None = None) -> Loaded:
    """Read, parse and check ``path`` (through its front end, if its suffix has one,
    with ``options``); on errors print them and stop with code 2."""
    from ..loader import translate
    from ..syntax.check import check_program
    from ..syntax.parser import parse_program

    original = read_text(path)
    name = "<stdin>" if path == "-" else path
    try:
        source = translate(name, original, options)
    except RSSyntaxError as e:
        if not quiet:
            print_diagnostics([e.diagnostic], original, name)
        raise CommandError("", 2) from None
    if source is not original and not quiet:
        for line in source.splitlines():
            if not line.startswith("//"):
                break
            if line.startswith("// warning: "):  # a front end's warnings head its text
                sys.stderr.write(f"rs: warning: {line.removeprefix('// warning: ')}\n")
    try:
        program = parse_program(source, name)
    except RSSyntaxError as e:
        if not quiet:
            print_diagnostics([e.diagnostic], source)
        raise CommandError("", 2) from None
    result = check_program(program)
    if require_clean and not result.ok:
        if not quiet:
            print_diagnostics(result.diagnostics, source)
        raise CommandError("", 2)
    return Loaded(name, source, program, result)


def resolve(loaded: Loaded, name: str | None, expr: str | None, *,
            results: bool = False) -> tuple[Any, A.Term]:
    """The checked model and the term of definition ``name`` or of the ``-e`` text
    ``expr`` in ``loaded``; errors are printed (an error in ``-e`` quoting the ``-e``
    text) and stop the command with code 2."""
    from ..loader import resolve_target

    diags: list[Diagnostic]
    try:
        return resolve_target(loaded.program, name, expr, results=results)
    except RSStaticError as e:
        diags = e.diagnostics
    except RSSyntaxError as e:
        diags = [e.diagnostic]
    report_target_errors(diags, loaded, expr)


def report_target_errors(diags: Sequence[Diagnostic], loaded: Loaded,
                         expr: str | None) -> NoReturn:
    """Print errors found resolving a target (in the file or in the ``-e`` text) and
    stop with code 2."""
    print_diagnostics(diags, loaded.source, expr=expr)
    raise CommandError("", 2)


def plural(n: int, word: str) -> str:
    """``1 definition``, ``2 definitions``, ``0 automata`` (numbers with separators).

    >>> plural(1, "definition"), plural(42, "definition"), plural(2, "automaton")
    ('1 definition', '42 definitions', '2 automata')
    """
    many = "automata" if word == "automaton" else word + "s"
    return f"{n:,} {word if n == 1 else many}"


def emit_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False) + "\n")


def print_table(console: Any, table: Any) -> None:
    """Print a rich ``table`` on ``console``: on a terminal at the terminal's width;
    otherwise (a pipe, a file) at the table's natural width, so that nothing is cut at
    80 columns."""
    if console.is_terminal:
        console.print(table)
        return
    from rich.console import Console
    from rich.measure import Measurement

    natural = Measurement.get(console, console.options.update(max_width=10_000), table)
    Console(width=max(natural.maximum, 20), file=console.file,
            color_system=console.color_system, no_color=console.no_color).print(table)


# ------------------------------------------------------------ front-end options

def add_importer_options(p: argparse.ArgumentParser) -> None:
    """The options of the behaviour-tree importer, for a command that reads a program
    (they matter only for ``.xml`` files; docs/bt.md)."""
    g = p.add_argument_group("behaviour trees (FILE.xml, BehaviorTree.CPP)")
    g.add_argument("--models", action="append", default=[], metavar="FILE.xml",
                   help="a TreeNodesModel file declaring the custom nodes and their ports "
                   "(repeatable)")
    g.add_argument("--controls", action="append", default=[], metavar="FILE.rs",
                   help="an RS library of control and decorator nodes (repeatable)")
    g.add_argument("--tick-ms", type=positive, default=100.0, metavar="MS",
                   help="milliseconds per RS time unit, for msec attributes (default 100)")
    g.add_argument("--leaf-model", action="append", default=[], metavar="KIND=MODEL",
                   help="restrict abstract leaves: KIND is action, condition or a node ID; "
                   "MODEL is abstract, instant, success or failure (repeatable)")


def files_read(args: argparse.Namespace) -> list[str]:
    """The files a command reads (its FILE, and its ``--schemas``, ``--models`` and
    ``--controls`` files), which no output option may name."""
    return [getattr(args, "file", "") or "", *getattr(args, "schemas", []),
            *getattr(args, "models", []), *getattr(args, "controls", [])]


def importer_options(args: argparse.Namespace) -> dict[str, Any]:
    """The importer's options from a command's arguments (see
    :func:`add_importer_options`); empty for a command without them."""
    if not hasattr(args, "tick_ms"):
        return {}
    return {"models": list(args.models), "controls": list(args.controls),
            "tick_ms": args.tick_ms, "leaf_model": list(args.leaf_model)}


# ------------------------------------------------------------ argument types

def at_least_one(text: str) -> int:
    """An argparse type: a whole number >= 1 (a bound, a count).

    >>> at_least_one("20000")
    20000
    >>> at_least_one("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be at least 1, got 0
    """
    try:
        value = int(text.strip().replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    if value > MAX_COUNT:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_COUNT}, got {text}")
    return value


def whole(text: str) -> int:
    """An argparse type: any whole number that a 64-bit integer holds (a seed)."""
    try:
        value = int(text.strip().replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if abs(value) > MAX_COUNT:
        raise argparse.ArgumentTypeError(f"must be between -{MAX_COUNT} and {MAX_COUNT}")
    return value


def port_number(text: str) -> int:
    """An argparse type: a TCP port, 0 (any free one) to 65535.

    >>> port_number("8080"), port_number("0")
    (8080, 0)
    """
    value = whole(text)
    if not 0 <= value <= 65_535:
        raise argparse.ArgumentTypeError(f"a port is 0 to 65535, got {value}")
    return value


def finite(text: str) -> float:
    """An argparse type: a finite number (``inf``, ``nan`` and ``1e400`` are refused).

    >>> finite("2.5"), finite("1e3")
    (2.5, 1000.0)
    >>> finite("nan")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number, got 'nan'
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def non_negative(text: str) -> float:
    """An argparse type: a finite number >= 0 (a time)."""
    value = finite(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {text}")
    return value + 0.0  # -0.0 is 0


def positive(text: str) -> float:
    """An argparse type: a finite number > 0 (a scale, a time budget)."""
    value = non_negative(text)
    if value == 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value
