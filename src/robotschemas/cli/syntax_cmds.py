"""``rs check``, ``rs fmt`` and ``rs defs``: the language front end on the command line."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import RSSyntaxError
from ..loader import front_end_for, translate
from ..syntax import ast as A
from ..syntax.check import check_program
from ..syntax.model import Model
from ..syntax.parser import parse_program
from ..syntax.printer import format_program
from .common import (
    INTERNAL_ERROR,
    CommandError,
    add_importer_options,
    emit_json,
    importer_options,
    plural,
    print_diagnostics,
    print_table,
    read_text,
)

__all__ = ["definition_summary", "register"]


def register(sub: Any) -> None:
    p = sub.add_parser("check", help="check a program for syntax and static errors")
    p.add_argument("file", help="an RS file ('-' for standard input), or a "
                   "BehaviorTree.CPP .xml tree")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    add_importer_options(p)
    p.set_defaults(handler=cmd_check)

    p = sub.add_parser("fmt", help="print a program in canonical form")
    p.add_argument("file")
    p.add_argument("--check", action="store_true",
                   help="print nothing; exit 1 if the file is not in canonical form")
    p.add_argument("--write", action="store_true", help="rewrite the file in place")
    p.set_defaults(handler=cmd_fmt)

    p = sub.add_parser("defs", help="list a program's definitions: ports and operators")
    p.add_argument("file")
    p.add_argument("--json", action="store_true")
    add_importer_options(p)
    p.set_defaults(handler=cmd_defs)


def cmd_check(args: argparse.Namespace) -> int:
    source = read_text(args.file)
    name = "<stdin>" if args.file == "-" else args.file
    try:
        source = translate(name, source, importer_options(args))
        program = parse_program(source, name)
    except RSSyntaxError as e:  # in the file (or its translation), located there
        diags = [e.diagnostic]
        defs: list[str] = []
    else:
        result = check_program(program)
        diags = result.diagnostics
        defs = result.model.definitions()
    ok = not any(d.severity == "error" for d in diags)
    if args.json:
        emit_json({"ok": ok, "diagnostics": [d.to_json() for d in diags], "definitions": defs})
    else:
        print_diagnostics(diags, source, name)
        if ok:
            warn = sum(d.severity == "warning" for d in diags)
            extra = f", {warn} warning{'s' * (warn != 1)}" if warn else ""
            sys.stdout.write(f"{name}: ok ({plural(len(defs), 'definition')}{extra})\n")
    return 0 if ok else 2


def cmd_fmt(args: argparse.Namespace) -> int:
    if front_end_for(args.file) is not None:
        raise CommandError(f"rs: error: rs fmt formats RS text; {args.file} is not RS "
                           "(for a behaviour tree, rs bt import writes its RS program)")
    source = read_text(args.file)
    name = "<stdin>" if args.file == "-" else args.file
    try:
        program = parse_program(source, name)
    except RSSyntaxError as e:
        print_diagnostics([e.diagnostic], source)
        raise CommandError("", 2) from None
    text = format_program(program)
    if parse_program(text, name) != program:  # never write something that means else
        raise CommandError("rs: internal error: the formatter changed the program's meaning",
                           INTERNAL_ERROR)
    if args.check:
        if text != source:
            sys.stderr.write(f"{name}: not in canonical form\n")
            return 1
        return 0
    if args.write and args.file != "-":
        if text != source:
            with open(args.file, "w", encoding="utf-8") as f:
                f.write(text)
        return 0
    sys.stdout.write(text)
    return 0


def operators_used(t: A.Term) -> list[str]:
    """Operators and primitives of a term, in a fixed order."""
    found: set[str] = set()
    for s in A.subterms(t):
        if isinstance(s, A.Compose):
            found.add(s.op)
        elif isinstance(s, A.Network):
            found.add("( )")
        elif isinstance(s, A.Assemblage):
            found.add("[ ]")
        elif isinstance(s, A.Primitive):
            found.add(s.name)
    order = ["( )", "[ ]", "#", "##", ";", ":", "::", ":;", *A.PRIMITIVES]
    return [o for o in order if o in found]


def definition_summary(model: Model) -> list[dict[str, Any]]:
    """One row per definition, restriction and automaton, in file order."""
    rows = []
    for name, info in model.schemas.items():
        if info.kind not in ("defined", "restriction", "automaton"):
            continue
        row: dict[str, Any] = {
            "name": name,
            "kind": info.kind,
            "params": list(info.params),
            "ins": list(info.ins),
            "outs": list(info.outs),
            "results": list(info.result_names),
            "operators": [],
            "line": info.span.line,
        }
        stmt = info.statement
        if isinstance(stmt, A.AutomatonDecl):
            moves = [i for i in stmt.items if isinstance(i, A.AutoTransition)]
            states = {m.source.name for m in moves} | {m.target.name for m in moves}
            states |= {i.state.name for i in stmt.items if isinstance(i, A.AutoInitial)}
            row["states"] = len(states)
            row["transitions"] = len(moves)
        else:
            assert info.body is not None
            row["operators"] = operators_used(info.body)
        rows.append(row)
    return rows


def cmd_defs(args: argparse.Namespace) -> int:
    from .common import load

    loaded = load(args.file, options=importer_options(args))
    rows = definition_summary(loaded.check.model)
    if args.json:
        emit_json(rows)
        return 0
    from rich.console import Console
    from rich.table import Table

    automata = sum(r["kind"] == "automaton" for r in rows)
    title = plural(len(rows) - automata, "definition")
    if automata:
        title += f" and {plural(automata, 'automaton')}"
    table = Table(title=f"{loaded.path}: {title}", title_justify="left")
    for col in ("name", "ports (in | out)", "results", "operators"):
        table.add_column(col)
    for r in rows:
        head = r["name"] + (f"[{', '.join(r['params'])}]" if r["params"] else "")
        ports = f"{', '.join(r['ins']) or '-'} | {', '.join(r['outs']) or '-'}"
        what = " ".join(r["operators"])
        if r["kind"] == "automaton":
            what = (f"automaton: {plural(r['states'], 'state')}, "
                    f"{plural(r['transitions'], 'transition')}")
        table.add_row(head, ports, ", ".join(r["results"]) or "-", what)
    print_table(Console(), table)
    return 0
