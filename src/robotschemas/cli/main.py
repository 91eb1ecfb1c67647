"""The ``rs`` command: one entry point, one subcommand per job.

Exit codes: 0 success (or "equal", "holds"), 1 a negative answer (``fmt --check`` would
change the file, ``equal`` says not equal, ``verify`` finds a violation), 2 errors in the
input or misuse of the command, 3 no answer reached by a command that answers one
question (a bound or ``--timeout`` was hit, or ``equal --algebraic`` could not decide;
``analyze`` and ``lts`` report their open answers as inconclusive and exit 0),
130 interrupted, 70 an internal error (a bug: please report it; 70 is EX_SOFTWARE of
sysexits.h).  No Python traceback reaches the user.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn, Protocol

from .. import __version__
from ..errors import RSError
from .common import INTERNAL_ERROR, CommandError
from .files import FileError

__all__ = ["COMMANDS", "build_parser", "main"]

Handler = Callable[[argparse.Namespace], int]


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message and exit code 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"rs: error: {message} (try 'rs {self._sub_hint()}--help')\n")
        raise SystemExit(2)

    def _sub_hint(self) -> str:
        parts = self.prog.split()[1:]
        return "".join(p + " " for p in parts)


#: every command: (name, aliases, the module that registers it, its one-line help), in
#: the order ``rs --help`` lists them.  ``rs COMMAND ...`` imports only that command's
#: module, so that ``rs check`` never loads numpy or the engines; ``rs --help`` lists
#: the commands from this table without importing any (a test checks that the table
#: says what the modules register).
COMMANDS: tuple[tuple[str, tuple[str, ...], str, str], ...] = (
    ("check", (), "syntax_cmds", "check a program for syntax and static errors"),
    ("fmt", (), "syntax_cmds", "print a program in canonical form"),
    ("defs", (), "syntax_cmds", "list a program's definitions: ports and operators"),
    ("lts", (), "semantics_cmds", "build a plan's labelled transition system"),
    ("analyze", ("analyse",), "semantics_cmds",
     "can a plan succeed, abort, get stuck; must it terminate"),
    ("verify", (), "verify_cmds", "prove temporal properties of a plan (LTL, mu-calculus)"),
    ("equal", (), "equivalence_cmds",
     "are two processes equal (bisimilar, trace equivalent)?"),
    ("minimize", ("minimise",), "equivalence_cmds",
     "minimise a plan's LTS (or an .aut file) modulo an equivalence"),
    ("laws", (), "algebra_cmds", "check every algebraic law the paper claims"),
    ("simplify", (), "algebra_cmds", "rewrite a definition to normal form, with a proof"),
    ("run", (), "kernel_cmds", "run a plan in the kernel (virtual time by default)"),
    ("conform", (), "kernel_cmds", "is a recorded run a behaviour of the semantics"),
    ("node", (), "distributed_cmds", "be a worker node of distributed runs (over Zenoh)"),
    ("bt", (), "bt_cmds", "behaviour trees: import BehaviorTree.CPP XML as RS"),
    ("view", (), "view_cmds", "see a run, a counterexample or an LTS in a browser"),
)
MODULES = tuple(dict.fromkeys(module for _, _, module, _ in COMMANDS))


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser for ``argv``: with the options of the one command ``argv`` names, or
    (no command: ``rs --help``) the list of every command, or (a name the table does
    not know) every module's commands, so that argparse says what is wrong."""
    parser = _Parser(
        prog="rs",
        description="RS (Robot Schemas): check, analyse, compare and run robot task plans.",
    )
    parser.add_argument("--version", action="version", version=f"rs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    command = _command_of(argv)
    modules = {m for name, aliases, m, _ in COMMANDS if command in (name, *aliases)}
    if command is None:
        for name, aliases, _, text in COMMANDS:
            sub.add_parser(name, aliases=list(aliases), help=text, add_help=False)
        return parser
    for module in _command_modules(modules or set(MODULES)):
        module.register(sub)
    return parser


def _command_of(argv: Sequence[str] | None) -> str | None:
    """The command ``argv`` names: its first word that is not an option (None when
    ``rs``'s own help is asked for first, as in ``rs -h check``)."""
    for word in sys.argv[1:] if argv is None else argv:
        if word in ("-h", "--help"):
            return None
        if not word.startswith("-"):
            return word
    return None


class _CommandModule(Protocol):
    def register(self, sub: Any) -> None: ...


def _command_modules(names: set[str]) -> list[_CommandModule]:
    """The modules ``names`` that add subcommands, in the order of :data:`MODULES`."""
    found: list[_CommandModule] = []
    for name in MODULES:
        if name not in names:
            continue
        try:
            found.append(importlib.import_module(f"{__package__}.{name}"))
        except ModuleNotFoundError as e:
            if e.name != f"{__package__}.{name}":
                raise
    return found


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rs`` with ``argv`` (default: the process arguments); returns the exit code."""
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
        handler: Handler | None = getattr(args, "handler", None)
        if handler is None:
            parser.print_help(sys.stderr)
            return 2
        return handler(args)
    except SystemExit as e:
        return int(e.code) if isinstance(e.code, int) else 2
    except CommandError as e:
        if e.message:
            sys.stderr.write(e.message.rstrip("\n") + "\n")
        return e.code
    except FileError as e:
        sys.stderr.write(e.message.rstrip("\n") + "\n")
        return 2
    except RSError as e:
        sys.stderr.write(f"rs: error: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("rs: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except RecursionError:
        sys.stderr.write("rs: error: the input is nested too deeply to process\n")
        return 2
    except Exception as e:
        sys.stderr.write(
            f"rs: internal error: {type(e).__name__}: {e}\n"
            "This is a bug in robotschemas; please report it with the input that caused it.\n"
        )
        return INTERNAL_ERROR


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
