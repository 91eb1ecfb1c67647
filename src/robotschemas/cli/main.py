"""The ``rs`` command: one entry point, one subcommand per job.

Exit codes: 0 success (or "equal"), 1 a negative answer (``fmt --check`` would change
the file, ``equal`` says not equal), 2 errors in the input or misuse of the command,
3 an internal error (a bug: please report it).  No Python traceback reaches the user.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn, Protocol

from .. import __version__
from ..errors import RSError
from .common import CommandError

__all__ = ["main"]

Handler = Callable[[argparse.Namespace], int]


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message and exit code 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"rs: error: {message} (try 'rs {self._sub_hint()}--help')\n")
        raise SystemExit(2)

    def _sub_hint(self) -> str:
        parts = self.prog.split()[1:]
        return "".join(p + " " for p in parts)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rs",
        description="RS (Robot Schemas): check, analyse, compare and run robot task plans.",
    )
    parser.add_argument("--version", action="version", version=f"rs {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in _command_modules():
        module.register(sub)
    return parser


class _CommandModule(Protocol):
    def register(self, sub: Any) -> None: ...


def _command_modules() -> list[_CommandModule]:
    """The modules that add subcommands, in the order ``rs --help`` lists them."""
    found: list[_CommandModule] = []
    for name in ("syntax_cmds", "semantics_cmds", "equivalence_cmds", "algebra_cmds",
                 "kernel_cmds", "distributed_cmds", "bt_cmds", "view_cmds"):
        try:
            found.append(importlib.import_module(f"{__package__}.{name}"))
        except ModuleNotFoundError as e:
            if e.name != f"{__package__}.{name}":
                raise
    return found


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rs`` with ``argv`` (default: the process arguments); returns the exit code."""
    parser = build_parser()
    try:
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
        return 3


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
