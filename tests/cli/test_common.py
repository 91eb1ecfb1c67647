"""``robotschemas.cli.main`` and ``cli.common``: the command table, printing many
diagnostics, tables on a pipe, plurals."""

from __future__ import annotations

import argparse
import io
import subprocess
import sys

import pytest
from rich.console import Console
from rich.table import Table

from robotschemas.cli.common import plural, print_diagnostics, print_table
from robotschemas.cli.main import COMMANDS, build_parser, main
from robotschemas.errors import Diagnostic, Span


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, tuple[str, ...]]:
    """command -> (help, aliases...) as argparse registered them."""
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    helps = {c.dest: c.help for c in action._choices_actions}
    out: dict[str, tuple[str, ...]] = {}
    for name, sub in action.choices.items():
        primary = sub.prog.split()[-1]
        out.setdefault(primary, (str(helps.get(primary)),))
        if name != primary:
            out[primary] = (*out[primary], name)
    return out


def test_the_command_table_says_what_the_modules_register() -> None:
    full = _subcommands(build_parser(["no-such-command"]))  # imports every module
    table = {name: (text, *aliases) for name, aliases, _, text in COMMANDS}
    assert full == table
    assert _subcommands(build_parser(["--help"])) == table  # the table alone


def test_a_command_imports_only_its_module() -> None:
    code = ("import sys\nfrom robotschemas.cli.main import build_parser\n"
            "build_parser(['check', 'x.rs'])\n"
            "print(sorted(m.rsplit('.', 1)[1] for m in sys.modules "
            "if m.startswith('robotschemas.cli.') and m.endswith('_cmds')))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True)
    assert res.stdout.strip() == "['syntax_cmds']"


def test_help_lists_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        build_parser(["--help"]).parse_args(["--help"])
    out = " ".join(capsys.readouterr().out.split())  # help lines are wrapped
    for name, aliases, _, text in COMMANDS:
        assert name in out and text in out
        assert all(a in out for a in aliases)
    assert main(["chek", "x.rs"]) == 2
    assert "invalid choice: 'chek'" in capsys.readouterr().err
    assert main(["-h", "check"]) == 0  # rs's own help, with every command
    out = " ".join(capsys.readouterr().out.split())
    assert all(name in out for name, *_ in COMMANDS)


def test_print_diagnostics_stops_after_the_limit(capsys: pytest.CaptureFixture[str]) -> None:
    diags = [Diagnostic("error", f"e{i}", Span("f.rs", i + 1, 1, i + 1, 2)) for i in range(5)]
    diags += [Diagnostic("warning", "w", Span("f.rs", 9, 1, 9, 2))] * 2
    print_diagnostics(diags, None, limit=3)
    err = capsys.readouterr().err.splitlines()
    assert err == ["f.rs:1:1: error: e0", "f.rs:2:1: error: e1", "f.rs:3:1: error: e2",
                   "rs: 2 more errors and 2 more warnings or notes not shown (the first 3 "
                   "are above; rs check --json lists every one)"]


def test_a_table_on_a_pipe_keeps_its_natural_width() -> None:
    out = io.StringIO()
    table = Table()
    for col in ("a", "b"):
        table.add_column(col)
    table.add_row("x" * 70, "y" * 60)
    print_table(Console(file=out, width=80), table)
    lines = out.getvalue().splitlines()
    assert "x" * 70 in out.getvalue() and "y" * 60 in out.getvalue()
    assert max(len(line) for line in lines) > 80


def test_plural() -> None:
    assert [plural(n, "state") for n in (0, 1, 2, 12_345)] == [
        "0 states", "1 state", "2 states", "12,345 states"]
    assert plural(1, "automaton") == "1 automaton" and plural(3, "automaton") == "3 automata"
