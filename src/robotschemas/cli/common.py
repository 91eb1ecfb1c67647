"""Helpers shared by the ``rs`` subcommands: loading files, printing diagnostics."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import Diagnostic, RSSyntaxError, render_diagnostic
from ..loader import translate
from ..syntax import ast as A
from ..syntax.check import CheckResult, check_program
from ..syntax.parser import parse_program

__all__ = ["CommandError", "Loaded", "add_importer_options", "at_least_one", "emit_json",
           "importer_options", "load", "non_negative", "positive", "print_diagnostics",
           "read_text"]


class CommandError(Exception):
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


def read_text(path: str) -> str:
    if path == "-":
        return sys.stdin.read()
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except FileNotFoundError:
        raise CommandError(f"rs: error: cannot read {path}: no such file") from None
    except IsADirectoryError:
        raise CommandError(f"rs: error: cannot read {path}: it is a directory") from None
    except UnicodeDecodeError as e:
        raise CommandError(f"rs: error: cannot read {path}: not UTF-8 text ({e.reason})") \
            from None
    except OSError as e:
        raise CommandError(f"rs: error: cannot read {path}: {e.strerror}") from None


def print_diagnostics(diags: list[Diagnostic], source: str | None,
                      path: str | None = None) -> None:
    """Print ``diags`` with excerpts of ``source`` (the text of ``path``); a diagnostic
    located in another file (a models file, a control library) quotes that file."""
    for d in diags:
        text = source
        if path is not None and d.span.file not in (path, "<stdin>"):
            try:
                with open(d.span.file, encoding="utf-8") as f:
                    text = f.read()
            except (OSError, UnicodeDecodeError):
                text = None
        sys.stderr.write(render_diagnostic(d, text) + "\n")


def load(path: str, *, require_clean: bool = True, quiet: bool = False,
         options: Mapping[str, Any] | None = None) -> Loaded:
    """Read, parse and check ``path`` (through its front end, if its suffix has one,
    with ``options``); on errors print them and stop with code 2."""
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


def emit_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False) + "\n")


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


def importer_options(args: argparse.Namespace) -> dict[str, Any]:
    """The importer's options from a command's arguments (see
    :func:`add_importer_options`); empty for a command without them."""
    if not hasattr(args, "tick_ms"):
        return {}
    return {"models": list(args.models), "controls": list(args.controls),
            "tick_ms": args.tick_ms, "leaf_model": list(args.leaf_model)}


# ------------------------------------------------------------ argument types

def at_least_one(text: str) -> int:
    """An argparse type: a whole number >= 1 (a bound, a count)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return value


def non_negative(text: str) -> float:
    """An argparse type: a number >= 0 (a time)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError("must not be negative")
    return value


def positive(text: str) -> float:
    """An argparse type: a number > 0 (a scale)."""
    value = non_negative(text)
    if value == 0:
        raise argparse.ArgumentTypeError("must be positive")
    return value
