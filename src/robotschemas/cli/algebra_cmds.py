"""``rs laws`` (check the paper's algebra) and ``rs simplify`` (rewrite with a proof)."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from .common import (
    CommandError,
    add_importer_options,
    at_least_one,
    emit_json,
    importer_options,
    load,
    positive,
    print_table,
)

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("laws", help="check every algebraic law the paper claims")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--markdown", action="store_true",
                   help="print docs/laws.md (the paper's claim beside the semantics)")
    p.add_argument("--only", nargs="+", metavar="LAW", help="check only these laws")
    p.add_argument("--tier", choices=("quick", "full"), default="full",
                   help="the instantiation family (default full)")
    p.add_argument("--limit", type=at_least_one, default=120, metavar="N",
                   help="instances of each tier's own at most (a seeded sample beyond; "
                   "default 120); a tier checks the smaller tiers' instances first")
    p.add_argument("--equiv", nargs="+", choices=("strong", "branching", "trace"),
                   default=["strong", "branching", "trace"])
    p.add_argument("--untimed", action="store_true", help="explore without tick")
    p.add_argument("--max-states", type=at_least_one, default=3_000, metavar="N",
                   help="exploration bound per instance (default 3000)")
    p.add_argument("--budget", type=positive, default=60.0, metavar="SECONDS",
                   help="CPU time per law before the rest is reported unchecked (default 60)")
    p.add_argument("--jobs", type=at_least_one, default=None, metavar="N",
                   help="check laws in N processes at once (default: one per core)")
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


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min"


def cmd_laws(args: argparse.Namespace) -> int:
    from ..algebra.laws import LAWS, find_law
    from ..algebra.report import counts_sentence, markdown, to_json, verdict_word
    from ..algebra.runner import Interrupted, Settings, available_cores, check_laws

    try:
        laws = [find_law(n) for n in args.only] if args.only else list(LAWS)
    except KeyError as e:
        known = ", ".join(law.name for law in LAWS)
        raise CommandError(f"rs: error: {e.args[0]} (known laws: {known})") from None
    if args.update and args.only:
        raise CommandError("rs: error: --update needs every law (drop --only)")
    settings = Settings(tier=args.tier, equivalences=tuple(args.equiv),
                        timed=not args.untimed, max_states=args.max_states,
                        limit=args.limit, budget=args.budget)
    jobs = min(args.jobs or available_cores(), len(laws))
    sys.stderr.write(f"rs laws: checking {len(laws)} laws ({settings.describe()}) in "
                     f"{jobs} process{'es' if jobs > 1 else ''}\n")

    def said(r: Any, p: Any) -> None:
        verdicts = ", ".join(f"{e} {verdict_word(r, e)}" for e in settings.equivalences)
        agree = {True: "agrees", False: "DISAGREES", None: "?"}[
            r.confirmed(settings.equivalences[0])]
        rest = "" if p.done == p.total else f"; about {_duration(p.remaining)} left"
        sys.stderr.write(f"  [{p.done}/{p.total}] {r.law.name}: {verdicts} ({agree}; "
                         f"{r.seconds:.1f} s{rest})\n")
        sys.stderr.flush()

    try:
        results = check_laws(laws, settings, jobs=jobs, on_result=said)
    except Interrupted as stop:
        if stop.results:
            _table(stop.results, settings)
        sys.stderr.write(f"rs: interrupted after {len(stop.results)} of {len(laws)} laws "
                         "(the table shows those)\n")
        return 130
    if args.update:
        from ..algebra.report import write_verified

        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        write_verified(results, os.path.join(here, "algebra", "verified.py"))
        docs = os.path.join(os.getcwd(), "docs")
        if os.path.isdir(docs):
            with open(os.path.join(docs, "laws.md"), "w", encoding="utf-8") as f:
                f.write(markdown(results, "rs laws --update", settings))
    if args.json:
        out = to_json(results)
        out["settings"] = {"description": settings.describe(), "command": settings.command()}
        emit_json(out)
        return 0
    if args.markdown:
        sys.stdout.write(markdown(results, settings=settings))
        return 0
    _table(results, settings)
    first = settings.equivalences[0]
    sys.stdout.write(f"{first}: {counts_sentence(results, first)} ({settings.describe()}; "
                     "details: rs laws --markdown, or docs/laws.md)\n")
    return 0


def _table(results: list[Any], settings: Any) -> None:
    from rich.console import Console
    from rich.table import Table

    from ..algebra.report import verdict_word

    eqs = settings.equivalences
    table = Table(title="The paper's laws under the semantics", title_justify="left")
    for col in ("law", "equation", "paper", *eqs, "agrees"):
        table.add_column(col)
    for r in results:
        agree = r.confirmed(eqs[0])
        style = {True: "green", False: "bold red", None: "yellow"}[agree]
        word = {True: "yes", False: "NO", None: "?"}[agree]
        table.add_row(r.law.name, f"{r.law.lhs} = {r.law.rhs}",
                      "=" if r.law.claim == "equal" else "No/≠",
                      *(verdict_word(r, e) for e in eqs), f"[{style}]{word}[/]")
    print_table(Console(), table)


def cmd_simplify(args: argparse.Namespace) -> int:
    from ..algebra.rewrite import normalize, unused_rules
    from ..syntax.printer import format_term
    from .common import resolve

    if (args.name is None) == (args.expr is None):
        raise CommandError("rs: error: give either a definition NAME or -e TERM")
    loaded = load(args.file, options=importer_options(args))
    model, term = resolve(loaded, args.name, args.expr)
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
