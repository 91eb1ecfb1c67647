"""``rs lts`` and ``rs analyze``: the meaning of a plan and what can happen in it."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from ..errors import RSError
from .common import (
    CommandError,
    add_importer_options,
    at_least_one,
    emit_json,
    files_read,
    importer_options,
    load,
    plural,
    resolve,
)
from .files import Outputs

if TYPE_CHECKING:
    from ..semantics.explore import Exploration, Progress

__all__ = ["add_exploration_options", "explore_resolved", "explore_target", "load_target",
           "register"]


def add_exploration_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--untimed", action="store_true",
                   help="drop tick: DELAY and RAN may end after any number of steps")
    p.add_argument("--max-states", type=at_least_one, default=200_000, metavar="N",
                   help="stop exploring after N states (default 200000); the result is "
                   "then inconclusive")
    p.add_argument("--max-live", type=at_least_one, default=1_000, metavar="N",
                   help="do not expand states with more than N live instances "
                   "(default 1000)")
    add_importer_options(p)


def _add_target(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="an RS file (or a BehaviorTree.CPP .xml tree)")
    p.add_argument("name", nargs="?", help="the definition to explore")
    p.add_argument("-e", dest="expr", metavar="TERM",
                   help="explore this term (in the context of FILE) instead of a definition")


def register(sub: Any) -> None:
    p = sub.add_parser("lts", help="build a plan's labelled transition system")
    _add_target(p)
    add_exploration_options(p)
    p.add_argument("--aut", metavar="OUT", help="write the LTS in Aldebaran .aut format")
    p.add_argument("--dot", metavar="OUT", help="write the LTS as graphviz DOT text")
    p.add_argument("--svg", metavar="OUT", help="draw the LTS as SVG (needs graphviz)")
    p.add_argument("--hide-tau", action="store_true",
                   help="draw (--dot, --svg) the branching-minimised LTS: tau steps that "
                   "change nothing observable are gone")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(handler=cmd_lts)

    p = sub.add_parser("analyze", aliases=["analyse"],
                       help="can a plan succeed, abort, get stuck; must it terminate")
    _add_target(p)
    add_exploration_options(p)
    p.add_argument("--trace", metavar="LABELS",
                   help="also check whether this observable trace is possible, e.g. "
                   "'a?1, b!1' (tau skipped; tick skipped unless --timed)")
    p.add_argument("--timed", action="store_true",
                   help="in --trace, every tick must be written")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(handler=cmd_analyze)


@contextmanager
def _progress(enabled: bool, what: str) -> Iterator[Progress | None]:
    if not enabled or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import Progress as Bar
    from rich.progress import SpinnerColumn, TextColumn, TimeElapsedColumn

    with Bar(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
             console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"exploring {what}", total=None)

        def update(states: int, transitions: int, frontier: int) -> None:
            bar.update(task, description=f"exploring {what}: {states} states, "
                       f"{transitions} transitions, {frontier} to visit")

        yield update


def explore_target(path: str, name: str | None, expr: str | None,
                   args: argparse.Namespace, show_progress: bool = True) -> Exploration:
    """Load ``path``, resolve NAME or ``-e TERM`` and explore it with the options."""
    model, term = load_target(path, name, expr, importer_options(args))
    return explore_resolved(model, term, name, args, show_progress)


def load_target(path: str, name: str | None, expr: str | None,
                options: dict[str, Any] | None = None) -> tuple[Any, Any]:
    """The checked model of ``path`` (read with the front-end ``options``) and the term
    of NAME or ``-e TERM`` in it."""
    if (name is None) == (expr is None):
        raise CommandError("rs: error: give either a definition NAME or -e TERM")
    return resolve(load(path, options=options), name, expr)


def explore_resolved(model: Any, term: Any, name: str | None, args: argparse.Namespace,
                     show_progress: bool = True) -> Exploration:
    """Explore ``term`` of ``model`` with the exploration options of ``args``."""
    from ..semantics.compile import Compiler
    from ..semantics.explore import explore

    compiler = Compiler(model)
    node = compiler.term(term)
    what = name or "the term"
    with _progress(show_progress, what) as progress:
        return explore(node, model, timed=not args.untimed, max_states=args.max_states,
                       max_live=args.max_live, progress=progress, compiler=compiler)


def _report_problems(exp: Exploration) -> None:
    for message, span in exp.problems:
        where = f"{span}: " if span.line else ""
        consequence = "" if "outside the port's domain" in message else \
            " (that process aborts)"
        sys.stderr.write(f"{where}note: at run time: {message}{consequence}\n")
    if not exp.complete:
        sys.stderr.write(f"rs: warning: exploration incomplete: {exp.reason}; answers that "
                         "depend on the unexplored part are inconclusive\n")


def cmd_lts(args: argparse.Namespace) -> int:
    from ..semantics.analysis import stuck_states
    from ..semantics.lts import ABORT, OK

    outputs = Outputs(files_read(args),
                      {"--aut": args.aut, "--dot": args.dot, "--svg": args.svg})
    exp = explore_target(args.file, args.name, args.expr, args, not args.json)
    lts = exp.lts
    if args.aut:
        from ..equivalence.aut import write_aut

        outputs.write("--aut", lambda path: write_aut(lts, path))
    if args.dot or args.svg:
        from ..viz.dot import large_picture_note, lts_to_dot, render_svg, without_tau

        drawn = without_tau(lts) if args.hide_tau else lts
        note = large_picture_note(drawn, hide_tau_available=not args.hide_tau)
        if note:
            sys.stderr.write(f"rs: note: {note}\n")
        text = lts_to_dot(drawn, args.name or "term",
                          None if args.hide_tau else exp.describe)
        if args.dot:
            outputs.write_text("--dot", text)
        if args.svg:
            outputs.write_text("--svg", render_svg(text))
    stuck = stuck_states(lts, exp.frontier)
    summary = {
        "states": lts.num_states,
        "transitions": lts.num_transitions,
        "complete": exp.complete,
        "labels": sorted(lts.labels),
        "ok_states": int((lts.status == OK).sum()),
        "abort_states": int((lts.status == ABORT).sum()),
        "stuck_states": len(stuck),
    }
    _report_problems(exp)
    if args.json:
        emit_json(summary)
        return 0
    rate = lts.num_states / exp.seconds if exp.seconds > 0 else 0.0
    sys.stdout.write(
        f"{args.name or 'term'}: {plural(lts.num_states, 'state')}, "
        f"{plural(lts.num_transitions, 'transition')}"
        f" ({'complete' if exp.complete else 'INCOMPLETE'}; {exp.seconds:.2f} s, "
        f"{rate:,.0f} states/s)\n"
        f"  ended ok: {summary['ok_states']}, ended abort: {summary['abort_states']}, "
        f"stuck: {len(stuck)}\n"
        f"  labels: {' '.join(sorted(lts.labels)) or '(none)'}\n")
    for what, path in (("aut", args.aut), ("dot", args.dot), ("svg", args.svg)):
        if path:
            sys.stdout.write(f"  wrote {path} ({what})\n")
    return 0


def _yes_no(v: bool | None) -> str:
    return "inconclusive" if v is None else ("yes" if v else "no")


def cmd_analyze(args: argparse.Namespace) -> int:
    if args.timed and args.untimed:
        raise CommandError("rs: error: --timed (ticks in the trace) needs the timed "
                           "semantics; drop --untimed")
    from ..semantics.alphabet import alphabet, check_labels
    from ..semantics.analysis import analyse, parse_trace

    trace = parse_trace(args.trace) if args.trace is not None else None
    model, term = load_target(args.file, args.name, args.expr, importer_options(args))
    if trace is not None:
        try:  # a label that cannot occur at all is a mistake, not an "impossible"
            check_labels(trace, alphabet(model, term, timed=not args.untimed))
        except RSError as e:
            raise CommandError(f"rs: error: --trace: {e}") from None
    exp = explore_resolved(model, term, args.name, args, not args.json)
    result = analyse(exp, trace, args.timed)
    _report_problems(exp)
    if args.json:
        emit_json(result.to_json())
        return 0
    out = [
        f"{args.name or 'term'}: {plural(result.states, 'state')}, "
        f"{plural(result.transitions, 'transition')}"
        f" ({'complete' if result.complete else 'INCOMPLETE: ' + str(result.reason)})",
        f"  can succeed:    {_yes_no(result.can_succeed)}",
        f"  can abort:      {_yes_no(result.can_abort)}",
        f"  can get stuck:  {_yes_no(result.can_get_stuck)}"
        + (f"  ({plural(len(result.stuck), 'stuck state')})" if result.stuck else ""),
        f"  must terminate: {_yes_no(result.must_terminate)}",
    ]
    if result.stuck_trace is not None:
        shown = ", ".join(result.stuck_trace) or "(at once, before any step)"
        out.append(f"  shortest way to get stuck: {shown}")
        assert result.stuck_state is not None
        out.append(f"    stuck in: {exp.describe(result.stuck_state)}")
    if trace is not None:
        verdict = {True: "possible", False: "impossible", None: "inconclusive"}
        out.append(f"  trace {', '.join(trace) or '(empty)'}: "
                   f"{verdict[result.trace_possible]}")
    sys.stdout.write("\n".join(out) + "\n")
    return 0
