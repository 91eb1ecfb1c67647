"""``rs laws`` (check the paper's algebra) and ``rs simplify`` (rewrite with a proof)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from .common import CommandError, add_importer_options, emit_json, importer_options, load

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("laws", help="check every algebraic law the paper claims")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--markdown", action="store_true",
                   help="print docs/laws.md (the paper's claim beside the semantics)")
    p.add_argument("--only", nargs="+", metavar="LAW", help="check only these laws")
    p.add_argument("--tier", choices=("quick", "full"), default="full",
                   help="the instantiation family (default full)")
    p.add_argument("--limit", type=int, default=120, metavar="N",
                   help="instances per law at most (a seeded sample beyond; default 120)")
    p.add_argument("--equiv", nargs="+", choices=("strong", "branching", "trace"),
                   default=["strong", "branching", "trace"])
    p.add_argument("--untimed", action="store_true", help="explore without tick")
    p.add_argument("--max-states", type=int, default=3_000, metavar="N",
                   help="exploration bound per instance (default 3000)")
    p.add_argument("--budget", type=float, default=60.0, metavar="SECONDS",
                   help="time per law before the rest is reported unchecked (default 60)")
    p.add_argument("--update", action="store_true",
                   help="also write docs/laws.md and the rewriter's verified laws")
    p.set_defaults(handler=cmd_laws)

    p = sub.add_parser("simplify", help="rewrite a definition to normal form, with a proof")
    p.add_argument("file")
    p.add_argument("name", nargs="?")
    p.add_argument("-e", dest="expr", metavar="TERM")
    p.add_argument("--no-check", action="store_true",
                   help="do not re-check each step semantically (faster, less safe)")
    p.add_argument("--json", action="store_true")
    add_importer_options(p)
    p.set_defaults(handler=cmd_simplify)


@contextmanager
def _progress(enabled: bool) -> Iterator[Any]:
    if not enabled or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("laws", total=None)

        def update(name: str, k: int, n: int) -> None:
            bar.update(task, description=f"checking {name}", completed=k, total=n)

        yield update


def cmd_laws(args: argparse.Namespace) -> int:
    from ..algebra.checker import check_law
    from ..algebra.laws import LAWS, find_law
    from ..algebra.report import markdown, summary_counts, to_json, verdict_word, write_verified

    try:
        laws = [find_law(n) for n in args.only] if args.only else list(LAWS)
    except KeyError as e:
        known = ", ".join(law.name for law in LAWS)
        raise CommandError(f"rs: error: {e.args[0]} (known laws: {known})") from None
    from ..algebra.checker import _Explorer

    explorer = _Explorer(not args.untimed, args.max_states)
    results = []
    with _progress(not (args.json or args.markdown)) as progress:
        for law in laws:
            results.append(check_law(
                law, tuple(args.equiv), tier=args.tier, timed=not args.untimed,
                max_states=args.max_states, limit=args.limit, budget=args.budget,
                progress=progress, explorer=explorer))
    if args.update:
        if args.only:
            raise CommandError("rs: error: --update needs every law (drop --only)")
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        write_verified(results, os.path.join(here, "algebra", "verified.py"))
        docs = os.path.join(os.getcwd(), "docs")
        if os.path.isdir(docs):
            with open(os.path.join(docs, "laws.md"), "w", encoding="utf-8") as f:
                f.write(markdown(results, "rs laws --update"))
    if args.json:
        emit_json(to_json(results))
        return 0
    if args.markdown:
        sys.stdout.write(markdown(results))
        return 0
    from rich.console import Console
    from rich.table import Table

    table = Table(title="The paper's laws under the semantics", title_justify="left")
    for col in ("law", "equation", "paper", *args.equiv, "agrees"):
        table.add_column(col)
    for r in results:
        agree = r.confirmed("strong") if "strong" in args.equiv else r.confirmed(
            args.equiv[0])
        style = {True: "green", False: "bold red", None: "yellow"}[agree]
        word = {True: "yes", False: "NO", None: "?"}[agree]
        table.add_row(r.law.name, f"{r.law.lhs} = {r.law.rhs}",
                      "=" if r.law.claim == "equal" else "No/≠",
                      *(verdict_word(r, e) for e in args.equiv), f"[{style}]{word}[/]")
    console = Console()
    console.print(table)
    counts = summary_counts(results, args.equiv[0])
    console.print(f"{args.equiv[0]}: {counts['agrees']} agree with the paper, "
                  f"{counts['disagrees']} disagree, {counts['inconclusive']} inconclusive "
                  "(details: rs laws --markdown, or docs/laws.md)")
    return 0


def cmd_simplify(args: argparse.Namespace) -> int:
    from ..algebra.rewrite import normalize, unused_rules
    from ..loader import resolve_target
    from ..syntax.printer import format_term

    if (args.name is None) == (args.expr is None):
        raise CommandError("rs: error: give either a definition NAME or -e TERM")
    loaded = load(args.file, options=importer_options(args))
    model, term = resolve_target(loaded.program, args.name, args.expr)
    if args.name is not None:
        body = model.schemas[args.name].body
        assert body is not None
        term = body
    result = normalize(term, loaded.program, check=not args.no_check)
    if args.json:
        emit_json({
            "original": format_term(result.original), "normal_form": format_term(result.term),
            "steps": [{"law": s.law, "description": s.description,
                       "position": list(s.position), "before": s.before, "after": s.after,
                       "term": s.term, "checked": s.checked} for s in result.steps],
            "not_taken": result.skipped,
            "unused_laws": [{"law": r.law, "verdict": v} for r, v in unused_rules()],
        })
        return 0
    sys.stdout.write(result.proof() + "\n")
    if not result.steps:
        sys.stdout.write("  (already in normal form)\n")
    for note in result.skipped:
        sys.stdout.write(f"  not taken: {note}\n")
    unused = unused_rules()
    if unused:
        names = ", ".join(f"{r.law} ({v})" for r, v in unused)
        sys.stdout.write(f"  laws not used (they do not hold under strong bisimilarity "
                         f"or are unchecked): {names}\n")
    return 0
