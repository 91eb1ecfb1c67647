"""``rs equal`` and ``rs minimize``: process equality (SPEC section 5, paper section 4)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..equivalence import (
    EQUIVALENCES,
    METHODS,
    check_method,
    compare,
    minimize,
    partition,
    read_aut,
    write_aut,
)
from ..equivalence.aut import AutFormatError
from ..semantics.explore import Exploration
from .common import CommandError, emit_json, importer_options
from .semantics_cmds import add_exploration_options, explore_target

__all__ = ["register"]

_NAMES = {"strong": "strongly bisimilar", "branching": "branching bisimilar",
          "trace": "trace equivalent"}


def register(sub: Any) -> None:
    p = sub.add_parser("equal", help="are two processes equal (bisimilar, trace equivalent)?")
    p.add_argument("file", help="an RS file")
    p.add_argument("names", nargs="*", metavar="NAME",
                   help="definitions to compare (with -e TERM, two operands in all)")
    p.add_argument("-e", dest="exprs", action="append", default=[], metavar="TERM",
                   help="a term to compare (repeatable)")
    p.add_argument("--equiv", choices=EQUIVALENCES, default="strong",
                   help="the equivalence (default strong bisimilarity)")
    p.add_argument("--ignore-status", action="store_true",
                   help="do not tell ok and abort ends apart")
    p.add_argument("--algebraic", action="store_true",
                   help="decide by rewriting both to normal form with the verified laws")
    p.add_argument("--json", action="store_true")
    add_exploration_options(p)
    p.set_defaults(handler=cmd_equal)

    p = sub.add_parser("minimize", aliases=["minimise"],
                       help="minimise a plan's LTS (or an .aut file) modulo an equivalence")
    p.add_argument("file", help="an RS file, or an Aldebaran .aut file")
    p.add_argument("name", nargs="?", help="the definition (for an RS file)")
    p.add_argument("-e", dest="expr", metavar="TERM", help="a term instead of a definition")
    p.add_argument("--equiv", choices=EQUIVALENCES, default="strong")
    p.add_argument("--ignore-status", action="store_true")
    p.add_argument("--aut", metavar="OUT", help="write the minimised LTS as .aut")
    methods = "; ".join(f"{e}: {', '.join(METHODS[e])}" for e in EQUIVALENCES)
    p.add_argument("--method", metavar="NAME",
                   help=f"the algorithm ({methods}); default: the fastest")
    p.add_argument("--json", action="store_true")
    add_exploration_options(p)
    p.set_defaults(handler=cmd_minimize)


def _operands(args: argparse.Namespace) -> list[tuple[str | None, str | None, str]]:
    ops: list[tuple[str | None, str | None, str]] = [(n, None, n) for n in args.names]
    ops += [(None, e, e) for e in args.exprs]
    if len(ops) != 2:
        raise CommandError(f"rs: error: give exactly two processes to compare (names or "
                           f"-e TERM), got {len(ops)}")
    return ops


def cmd_equal(args: argparse.Namespace) -> int:
    ops = _operands(args)
    if args.algebraic:
        return _equal_algebraic(args, ops)
    exps: list[Exploration] = [explore_target(args.file, n, e, args, not args.json)
                               for n, e, _ in ops]
    complete = all(x.complete for x in exps)
    states = [x.lts.num_states for x in exps]
    if not complete:
        reason = next(x.reason for x in exps if not x.complete)
        out = {"equal": None, "equivalence": args.equiv, "witness": None, "states": states,
               "complete": False, "reason": reason}
        if args.json:
            emit_json(out)
        else:
            sys.stdout.write(f"inconclusive: {reason}; raise --max-states to decide\n")
        return 1
    result = compare(exps[0].lts, exps[1].lts, args.equiv, args.ignore_status)
    w = result.witness
    if args.json:
        emit_json({"equal": result.equal, "equivalence": args.equiv,
                   "witness": list(w.trace) if w else None, "states": states,
                   "complete": True,
                   "formula": w.formula if w else None,
                   "explanation": w.explanation if w else None})
        return 0 if result.equal else 1
    a, b = ops[0][2], ops[1][2]
    kind = _NAMES[args.equiv] + (" (ignoring ok/abort)" if args.ignore_status else "")
    if result.equal:
        sys.stdout.write(f"{a} and {b} are {kind} ({states[0]} and {states[1]} states)\n")
        return 0
    assert w is not None
    side = a if w.holds_in == 0 else b
    sys.stdout.write(
        f"{a} and {b} are NOT {kind} ({states[0]} and {states[1]} states)\n"
        f"  distinguishing trace: {', '.join(w.trace) or '(empty)'}\n"
        f"  formula: {w.formula}  (holds for {side} only; replayed on both)\n"
        f"  {w.explanation}\n")
    return 1


def _equal_algebraic(args: argparse.Namespace,
                     ops: list[tuple[str | None, str | None, str]]) -> int:
    from ..algebra.rewrite import normalize
    from ..loader import resolve_target
    from ..syntax.printer import format_term
    from .common import load

    loaded = load(args.file, options=importer_options(args))
    results = []
    for name, expr, _ in ops:
        model, term = resolve_target(loaded.program, name, expr)
        if name is not None:
            info = model.schemas[name]
            assert info.body is not None
            term = info.body
        results.append(normalize(term, loaded.program))
    same = results[0].term == results[1].term
    if args.json:
        emit_json({"equal": True if same else None, "equivalence": "strong",
                   "method": "algebraic",
                   "normal_forms": [format_term(r.term) for r in results],
                   "proofs": [[{"law": s.law, "term": s.term} for s in r.steps]
                              for r in results]})
        return 0 if same else 1
    for (_, _, label), r in zip(ops, results, strict=True):
        sys.stdout.write(f"{label}:\n{r.proof()}\n")
    if same:
        sys.stdout.write(f"equal: both sides rewrite to {format_term(results[0].term)} with "
                         "laws that hold under strong bisimilarity\n")
        return 0
    sys.stdout.write("not decided by the algebra: the normal forms differ (use rs equal "
                     "without --algebraic to decide semantically)\n")
    return 1


def cmd_minimize(args: argparse.Namespace) -> int:
    method = args.method
    try:
        check_method(args.equiv, method)  # before exploring
    except ValueError as e:
        raise CommandError(f"rs: error: --{e}") from None
    if args.file.endswith(".aut"):
        if args.name or args.expr:
            raise CommandError("rs: error: an .aut file takes no NAME or -e")
        try:
            lts = read_aut(args.file)
        except FileNotFoundError:
            raise CommandError(f"rs: error: cannot read {args.file}: no such file") from None
        except AutFormatError as e:
            raise CommandError(f"{args.file}:{getattr(e, 'line', 0)}: error: {e}") from None
        where = args.file
    else:
        exp = explore_target(args.file, args.name, args.expr, args, not args.json)
        if not exp.complete:
            raise CommandError(f"rs: error: exploration incomplete ({exp.reason}); the "
                               "minimised LTS would be meaningless; raise --max-states")
        lts = exp.lts
        where = args.name or "term"
    blocks = partition(lts, args.equiv, ignore_status=args.ignore_status, method=method)
    small = minimize(lts, args.equiv, args.ignore_status, method=method)
    if args.aut:
        write_aut(small, args.aut)
    out = {"states": lts.num_states, "transitions": lts.num_transitions,
           "blocks": int(blocks.max()) + 1 if len(blocks) else 0,
           "minimized_states": small.num_states,
           "minimized_transitions": small.num_transitions, "equivalence": args.equiv}
    if args.json:
        emit_json(out)
    else:
        sys.stdout.write(
            f"{where}: {out['states']} states, {out['transitions']} transitions -> "
            f"{out['blocks']} classes of {_NAMES[args.equiv]} states; minimised LTS has "
            f"{small.num_states} states and {small.num_transitions} transitions\n")
        if args.aut:
            sys.stdout.write(f"  wrote {args.aut}\n")
    return 0
