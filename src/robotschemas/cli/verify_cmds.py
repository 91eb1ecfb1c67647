"""``rs verify``: prove temporal properties of a plan, or show the run that breaks one.

``rs verify FILE PLAN (-p FORMULA | --mu FORMULA)...`` checks the formulas on definition
PLAN; ``rs verify FILE PLAN`` checks the properties declared for PLAN, and ``rs verify
FILE`` every property declared in FILE.  Exit codes: 0 every property holds, 1 one
fails (this wins over 3), 2 an error in the input, 3 one is inconclusive.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..errors import RSError, RSStaticError, RSSyntaxError, Span, render_diagnostic
from .common import UNDECIDED, CommandError, emit_json, importer_options, load, print_diagnostics
from .semantics_cmds import add_exploration_options

__all__ = ["register"]


class _Formula(argparse.Action):
    """``-p`` and ``--mu`` append ``(logic, text)`` to one list, in the order given."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        found = list(getattr(namespace, self.dest, None) or [])
        found.append(("mu" if option_string == "--mu" else "ltl", str(values)))
        setattr(namespace, self.dest, found)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "verify", help="prove temporal properties of a plan (LTL, mu-calculus)",
        description="Check LTL properties (-p) or mu-calculus properties (--mu) of "
        "definition PLAN of FILE, or the properties FILE declares (`property N = PLAN |= "
        "formula`).  Exit 0: all hold; 1: one fails; 2: input error; 3: inconclusive.")
    p.add_argument("file", help="an RS file (or a BehaviorTree.CPP .xml tree)")
    p.add_argument("plan", nargs="?", help="the definition to check (default: every "
                   "declared property of FILE)")
    p.add_argument("-p", dest="formulas", action=_Formula, default=[], metavar="FORMULA",
                   help="an LTL property, e.g. 'always (grasp?_ -> eventually release!_)' "
                   "(repeatable)")
    p.add_argument("--mu", dest="formulas", action=_Formula, metavar="FORMULA",
                   help="a mu-calculus property in mCRL2's notation, e.g. "
                   "'[true*]<true>true' (repeatable)")
    add_exploration_options(p)
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--counterexample", metavar="F.json",
                   help="write the first counterexample as a trace (rs run --replay, "
                   "rs conform and rs view take it)")
    p.add_argument("--svg", metavar="F.svg", help="draw the first counterexample")
    p.set_defaults(handler=cmd_verify)


def _properties(args: argparse.Namespace, loaded: Any
                ) -> tuple[list[tuple[str, list[Any]]], list[Any]]:
    """``(plan, properties)`` groups to check (each plan is explored once), and every
    property in the order given or declared."""
    from ..verify import Property, declared

    if args.formulas:
        if args.plan is None:
            raise CommandError("rs: error: give the PLAN the formulas are about: "
                               "rs verify FILE PLAN -p FORMULA")
        props = []
        for i, (logic, text) in enumerate(args.formulas):
            where = _formula_file(i, len(args.formulas))
            props.append(Property(f"{args.plan} |= {text}" if logic == "ltl" else
                                  f"{args.plan} |=mu {text}", args.plan, text, logic,
                                  Span(where, 1, 1, 1, 2)))
        return [(args.plan, props)], props
    found = declared(loaded.program, args.plan)
    if not found:
        what = f"for {args.plan} " if args.plan else ""
        raise CommandError(f"rs: error: {loaded.path} declares no property {what}(write "
                           "`property Name = Plan |= formula`, or give one with -p)")
    groups: dict[str, list[Any]] = {}
    for prop in found:
        groups.setdefault(prop.plan, []).append(prop)
    return list(groups.items()), found


def _formula_file(i: int, n: int) -> str:
    """The name a formula given on the command line has in messages."""
    return "<formula>" if n == 1 else f"<formula {i + 1}>"


def cmd_verify(args: argparse.Namespace) -> int:
    from ..verify import verify

    loaded = load(args.file, options=importer_options(args))
    groups, ordered = _properties(args, loaded)
    sources = {_formula_file(i, len(args.formulas)): text
               for i, (_, text) in enumerate(args.formulas)}
    reports = []
    order = {id(p): i for i, p in enumerate(ordered)}
    for plan, props in groups:
        try:
            report = verify(loaded.program, plan, props, timed=not args.untimed,
                            max_states=args.max_states, max_live=args.max_live)
        except RSSyntaxError as e:
            source = sources.get(e.span.file, loaded.source)
            sys.stderr.write(render_diagnostic(e.diagnostic, source) + "\n")
            raise CommandError("", 2) from None
        except RSStaticError as e:
            print_diagnostics(e.diagnostics, loaded.source)
            raise CommandError("", 2) from None
        except RSError as e:
            raise CommandError(f"rs: error: {e}") from None
        reports.append((plan, report))
    # in the order the properties were given or declared
    verdicts = sorted(((plan, report, v) for plan, report in reports for v in report.verdicts),
                      key=lambda item: order[id(item[2].prop)])
    for _, report in reports:
        for message, span in report.problems:
            where = f"{span}: " if span.line else ""
            sys.stderr.write(f"{where}note: at run time: {message}\n")
    failing = next(((plan, report, v) for plan, report, v in verdicts
                    if v.holds is False and v.counterexample is not None), None)
    wrote = _write_counterexample(args, loaded, failing)
    if args.json:
        emit_json({"results": [v.to_json() for _, _, v in verdicts]})
        for _, _, v in verdicts:
            for z in v.zeno:
                sys.stderr.write(_zeno_line(v.prop.name, z) + "\n")
    else:
        out: list[str] = []
        for _, _, v in verdicts:
            out.extend(_verdict_lines(v, args.untimed))
        out.extend(wrote)
        sys.stdout.write("\n".join(out) + "\n")
    if any(v.holds is False for _, _, v in verdicts):
        return 1
    if any(v.holds is None for _, _, v in verdicts):
        return UNDECIDED
    return 0


_WORD = {True: "holds", False: "FAILS", None: "INCONCLUSIVE"}


def _verdict_lines(v: Any, untimed: bool) -> list[str]:
    from ..verify.counterexample import lines

    what = "product states" if v.method.startswith(("safety", "liveness")) else "states"
    head = (f"{v.prop.name}: {_WORD[v.holds]} ({v.states:,} {what}"
            f"{'' if v.complete else ', incomplete'}; {v.method}; {v.seconds:.2f} s)")
    if v.prop.name != f"{v.prop.plan} |= {v.prop.text}" and \
            v.prop.name != f"{v.prop.plan} |=mu {v.prop.text}":
        sat = "|=mu" if v.prop.logic == "mu" else "|="
        head = f"{v.prop.name} ({v.prop.plan} {sat} {v.prop.text}): " + head.split(": ", 1)[1]
    out = [head]
    if v.holds is None and v.reason:
        out.append(f"  inconclusive: {v.reason}; no violation in the part explored")
    if v.counterexample is not None:
        out.extend(lines(v.counterexample))
        if untimed:
            out.append("    (found untimed: it need not be a run of the timed semantics, "
                       "which rs conform checks)")
    for z in v.zeno:
        out.append(_zeno_line(None, z))
    return out


def _zeno_line(name: str | None, z: Any) -> str:
    c = z.lasso
    cycle = ", ".join(c.cycle)
    prefix = ", ".join(c.prefix) or "(at once)"
    who = "the environment can act for ever" if z.environment else \
        "the plan can take steps for ever"
    tag = f"{name}: " if name else "  "
    return (f"{tag}note: {who} without time passing (after {prefix}: the cycle {cycle}); "
            "on such a run time bounds hold vacuously")


def _write_counterexample(args: argparse.Namespace, loaded: Any,
                          failing: tuple[str, Any, Any] | None) -> list[str]:
    if not (args.counterexample or args.svg):
        return []
    if failing is None:
        return ["  no LTL property failed: no counterexample to write"]
    from ..verify.counterexample import render_svg_dot, to_trace

    plan, report, v = failing
    wrote = []
    if args.counterexample:
        data = to_trace(v.counterexample, report.space, prop=v.prop.name,
                        program=loaded.path, definition=plan, term=plan,
                        source=loaded.source, constants=report.constants,
                        ins=report.ins, outs=report.outs)
        try:
            with open(args.counterexample, "w", encoding="utf-8") as f:
                json.dump(data, f, indent=1)
                f.write("\n")
        except OSError as e:
            raise CommandError(f"rs: error: cannot write {args.counterexample}: "
                               f"{e.strerror}") from None
        wrote.append(f"  wrote {args.counterexample} (the counterexample of "
                     f"{v.prop.name}, as a trace)")
    if args.svg:
        from ..viz.dot import render_svg

        svg = render_svg(render_svg_dot(v.counterexample, f"{v.prop.name}: counterexample"))
        try:
            with open(args.svg, "w", encoding="utf-8") as f:
                f.write(svg)
        except OSError as e:
            raise CommandError(f"rs: error: cannot write {args.svg}: {e.strerror}") from None
        wrote.append(f"  wrote {args.svg} (the counterexample of {v.prop.name}, drawn)")
    return wrote
