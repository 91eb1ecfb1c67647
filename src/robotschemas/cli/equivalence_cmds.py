"""``rs equal`` and ``rs minimize``: process equality and minimisation (paper section 4).

Operands are plans (a definition NAME or ``-e TERM`` of an RS file) or Aldebaran
``.aut`` files, compared as mCRL2's ``ltscompare`` does: from their initial states.
Exit codes of ``rs equal``: 0 equal, 1 not equal, 2 misuse or bad input, 3 not decided
(an exploration bound, ``--timeout``, or ``--algebraic`` normal forms that differ).
The modules that do the work are imported when a command runs, not when ``rs`` starts.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from types import FrameType
from typing import TYPE_CHECKING, Any

from .common import UNDECIDED, CommandError, emit_json, files_read, non_negative
from .files import Outputs, reading
from .semantics_cmds import add_exploration_options

if TYPE_CHECKING:
    from ..semantics.lts import LTS

__all__ = ["EQUIVALENCES", "METHOD_NAMES", "UNDECIDED", "read_aut_file", "register"]

EQUIVALENCES = ("strong", "branching", "trace")
#: the methods of ``equivalence.METHODS``, written out so that ``rs`` starts without numpy
#: (a test keeps the two the same)
METHOD_NAMES = ("strong: hopcroft, signature, paige-tarjan, kanellakis-smolka, naive; "
                "branching: signature, groote-wijs, groote-vaandrager, naive; trace: subset")
_NAMES = {"strong": "strongly bisimilar", "branching": "branching bisimilar",
          "trace": "trace equivalent"}


def register(sub: Any) -> None:
    p = sub.add_parser("equal", help="are two processes equal (bisimilar, trace equivalent)?")
    p.add_argument("file", help="an RS file, or an Aldebaran .aut file")
    p.add_argument("names", nargs="*", metavar="NAME",
                   help="definitions or .aut files to compare (with -e TERM, two operands "
                   "in all): 'rs equal a.aut b.aut', 'rs equal plan.rs NAME b.aut'")
    p.add_argument("-e", dest="exprs", action="append", default=[], metavar="TERM",
                   help="a term to compare (repeatable)")
    p.add_argument("--equiv", choices=EQUIVALENCES, default="strong",
                   help="the equivalence (default strong bisimilarity)")
    p.add_argument("--ignore-status", action="store_true",
                   help="do not tell ok and abort ends apart")
    p.add_argument("--algebraic", action="store_true",
                   help="decide by rewriting both to normal form with the verified laws "
                   "(exit 3 when the normal forms differ: not decided)")
    p.add_argument("--timeout", type=non_negative, metavar="SECONDS",
                   help="give up after SECONDS (the answer is then 'not decided', exit 3)")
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
    p.add_argument("--no-reach", action="store_true",
                   help="minimise every state of the .aut file, not only the part reachable "
                   "from its initial state")
    p.add_argument("--aut", metavar="OUT", help="write the minimised LTS as .aut")
    p.add_argument("--dot", metavar="OUT", help="write the minimised LTS as graphviz DOT")
    p.add_argument("--svg", metavar="OUT", help="draw the minimised LTS as SVG (graphviz)")
    p.add_argument("--method", metavar="NAME",
                   help=f"the algorithm ({METHOD_NAMES}); default: the fastest")
    p.add_argument("--timeout", type=non_negative, metavar="SECONDS",
                   help="give up after SECONDS (exit 3, nothing written)")
    p.add_argument("--json", action="store_true")
    add_exploration_options(p)
    p.set_defaults(handler=cmd_minimize)


# ------------------------------------------------------------------ time limit

class _TimeUp(Exception):
    """Raised by the ``--timeout`` alarm (between two Python steps of the work)."""


@contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    """Raise :class:`_TimeUp` in the main thread after ``seconds`` (None: no limit)."""
    if not seconds:
        yield
        return

    def ring(signum: int, frame: FrameType | None) -> None:
        raise _TimeUp

    try:
        old = signal.signal(signal.SIGALRM, ring)
    except (ValueError, AttributeError):
        raise CommandError("rs: error: --timeout works only in the main thread of a "
                           "Unix process") from None
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


# ------------------------------------------------------------------ operands

@dataclass(frozen=True)
class _Operand:
    kind: str  # "aut", "name" or "expr"
    text: str


def _is_aut(path: str) -> bool:
    return path.lower().endswith(".aut")


def _operands(args: argparse.Namespace) -> list[_Operand]:
    if _is_aut(args.file):
        ops = [_Operand("aut", args.file)]
        for name in args.names:
            if not _is_aut(name):
                raise CommandError(f"rs: error: {name!r} is not an .aut file; to compare "
                                   "a plan with an .aut file, give the plan first: "
                                   "rs equal PLAN.rs NAME OTHER.aut")
            ops.append(_Operand("aut", name))
        if args.exprs:
            raise CommandError("rs: error: -e TERM needs an RS file as the first argument")
    else:
        ops = [_Operand("aut" if _is_aut(n) else "name", n) for n in args.names]
        ops += [_Operand("expr", e) for e in args.exprs]
    if len(ops) != 2:
        raise CommandError(f"rs: error: give exactly two processes to compare (names, "
                           f".aut files or -e TERM), got {len(ops)}")
    return ops


def read_aut_file(path: str) -> LTS:
    """Read an ``.aut`` file for a command: located errors, no traceback."""
    from ..equivalence.aut import AutFormatError, read_aut

    try:
        with reading(path):
            return read_aut(path)
    except AutFormatError as e:
        raise CommandError(f"{path}:{e.line}: error: {e.message}") from None


def _reachable_part(lts: LTS) -> LTS:
    from ..equivalence._common import reachable, restrict

    keep = reachable(lts)
    return lts if bool(keep.all()) else restrict(lts, keep)


# ------------------------------------------------------------------ rs equal

def cmd_equal(args: argparse.Namespace) -> int:
    ops = _operands(args)
    if args.algebraic:
        if any(op.kind == "aut" for op in ops):
            raise CommandError("rs: error: --algebraic rewrites plans; it cannot compare "
                               ".aut files")
        return _equal_algebraic(args, ops)
    stage = "reading"
    try:
        with _time_limit(args.timeout):
            ltss = []
            for op in ops:
                stage = f"reading {op.text}" if op.kind == "aut" else f"exploring {op.text}"
                got = _operand_lts(args, op)
                if got is None:
                    return UNDECIDED
                ltss.append(got)
            stage = "comparing"
            from ..equivalence import compare

            result = compare(ltss[0], ltss[1], args.equiv, args.ignore_status)
    except _TimeUp:
        return _undecided(args, f"no answer within --timeout {args.timeout:g} s "
                          f"(stopped while {stage})")
    return _report_equal(args, ops, ltss, result)


def _operand_lts(args: argparse.Namespace, op: _Operand) -> LTS | None:
    if op.kind == "aut":
        return _reachable_part(read_aut_file(op.text))
    from .semantics_cmds import explore_target

    name, expr = (op.text, None) if op.kind == "name" else (None, op.text)
    exp = explore_target(args.file, name, expr, args, not args.json)
    if not exp.complete:
        _undecided(args, f"{exp.reason}; raise --max-states to decide")
        return None
    return exp.lts


def _undecided(args: argparse.Namespace, reason: str) -> int:
    if args.json:
        emit_json({"equal": None, "equivalence": args.equiv, "witness": None,
                   "complete": False, "reason": reason})
    else:
        sys.stdout.write(f"not decided: {reason}\n")
    return UNDECIDED


def _report_equal(args: argparse.Namespace, ops: list[_Operand], ltss: list[LTS],
                  result: Any) -> int:
    w = result.witness
    states = [x.num_states for x in ltss]
    if args.json:
        emit_json({"equal": result.equal, "equivalence": args.equiv,
                   "witness": list(w.trace) if w else None, "states": states,
                   "complete": True,
                   "formula": w.formula if w else None,
                   "explanation": w.explanation if w else None})
        return 0 if result.equal else 1
    a, b = ops[0].text, ops[1].text
    kind = _NAMES[args.equiv] + (" (ignoring ok/abort)" if args.ignore_status else "")
    if result.equal:
        sys.stdout.write(f"{a} and {b} are {kind} ({states[0]} and {states[1]} states)\n")
        return 0
    side = a if w.holds_in == 0 else b
    sys.stdout.write(
        f"{a} and {b} are NOT {kind} ({states[0]} and {states[1]} states)\n"
        f"  distinguishing trace: {', '.join(w.trace) or '(empty)'}\n"
        f"  formula: {w.formula}  (holds for {side} only; replayed on both)\n"
        f"  {w.explanation}\n")
    return 1


def _equal_algebraic(args: argparse.Namespace, ops: list[_Operand]) -> int:
    from ..algebra.rewrite import normalize
    from ..syntax.printer import format_term
    from .common import importer_options, load, resolve

    loaded = load(args.file, options=importer_options(args))
    results = []
    for op in ops:
        name, expr = (op.text, None) if op.kind == "name" else (None, op.text)
        model, term = resolve(loaded, name, expr)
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
        return 0 if same else UNDECIDED
    for op, r in zip(ops, results, strict=True):
        sys.stdout.write(f"{op.text}:\n{r.proof()}\n")
    if same:
        sys.stdout.write(f"equal: both sides rewrite to {format_term(results[0].term)} with "
                         "laws that hold under strong bisimilarity\n")
        return 0
    sys.stdout.write("not decided by the algebra: the normal forms differ (use rs equal "
                     "without --algebraic to decide semantically)\n")
    return UNDECIDED


# ------------------------------------------------------------------ rs minimize

def cmd_minimize(args: argparse.Namespace) -> int:
    from ..equivalence.minimize import check_method

    try:
        check_method(args.equiv, args.method)  # before exploring
    except ValueError as e:
        raise CommandError(f"rs: error: --{e}") from None
    outputs = Outputs(files_read(args),
                      {"--aut": args.aut, "--dot": args.dot, "--svg": args.svg})
    aut = _is_aut(args.file)
    if aut and (args.name or args.expr):
        raise CommandError("rs: error: an .aut file takes no NAME or -e")
    if not aut and args.no_reach:
        raise CommandError("rs: error: --no-reach is for .aut files (a plan's LTS is "
                           "reachable by construction)")
    stage = "reading"
    try:
        with _time_limit(args.timeout):
            if aut:
                whole = read_aut_file(args.file)
                lts = whole if args.no_reach else _reachable_part(whole)
                where = args.file
            else:
                from .semantics_cmds import explore_target

                stage = "exploring"
                exp = explore_target(args.file, args.name, args.expr, args, not args.json)
                if not exp.complete:
                    raise CommandError(f"rs: error: exploration incomplete ({exp.reason}); "
                                       "the minimised LTS would be meaningless; raise "
                                       "--max-states", UNDECIDED)
                lts = whole = exp.lts
                where = args.name or "term"
            stage = "minimising"
            from ..equivalence.minimize import minimize_with_blocks

            blocks, small = minimize_with_blocks(lts, args.equiv, args.ignore_status,
                                                 args.method)
    except _TimeUp:
        raise CommandError(f"rs: error: not finished within --timeout {args.timeout:g} s "
                           f"(stopped while {stage}); nothing written", UNDECIDED) from None
    _write_outputs(args, small, where, outputs)
    out = {"states": lts.num_states, "transitions": lts.num_transitions,
           "reachable_only": not args.no_reach,
           "file_states": whole.num_states,
           "blocks": int(blocks.max()) + 1 if len(blocks) else 0,
           "minimized_states": small.num_states,
           "minimized_transitions": small.num_transitions, "equivalence": args.equiv}
    if args.json:
        emit_json(out)
        return 0
    part = ""
    if aut and not args.no_reach and whole.num_states != lts.num_states:
        part = f" reachable (of {whole.num_states})"
    sys.stdout.write(
        f"{where}: {out['states']}{part} states, {out['transitions']} transitions -> "
        f"{out['blocks']} classes of {_NAMES[args.equiv]} states; minimised LTS has "
        f"{small.num_states} states and {small.num_transitions} transitions\n")
    for what, path in (("aut", args.aut), ("dot", args.dot), ("svg", args.svg)):
        if path:
            sys.stdout.write(f"  wrote {path} ({what})\n")
    return 0


def _write_outputs(args: argparse.Namespace, small: LTS, where: str,
                   outputs: Outputs) -> None:
    if args.aut:
        from ..equivalence.aut import write_aut

        outputs.write("--aut", lambda path: write_aut(small, path))
    if args.dot or args.svg:
        from ..viz.dot import large_picture_note, lts_to_dot, render_svg

        note = large_picture_note(small)
        if note:
            sys.stderr.write(f"rs: note: {note}\n")
        text = lts_to_dot(small, f"{where} minimised ({args.equiv})")
        for option, svg in (("--dot", False), ("--svg", True)):
            if option in outputs:
                outputs.write_text(option, render_svg(text) if svg else text)
