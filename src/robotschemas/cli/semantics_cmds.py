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
    positive,
    resolve,
)
from .files import Outputs

if TYPE_CHECKING:
    from ..semantics.explore import Exploration, Progress

__all__ = ["add_compositional_option", "add_exploration_options", "explore_resolved",
           "explore_target", "load_target", "register"]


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


def add_compositional_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--compositional", nargs="?", const="branching", default=None,
                   choices=("branching", "strong"), metavar="EQUIVALENCE",
                   help="build the LTS bottom-up over the plan's assemblages and networks, "
                   "minimising every part and every product (branching: the default, "
                   "the plan's LTS minimised modulo divergence-preserving branching "
                   "bisimilarity; strong: strongly bisimilar to the plan's LTS)")


def _add_target(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="an RS file (or a BehaviorTree.CPP .xml tree)")
    p.add_argument("name", nargs="?", help="the definition to explore")
    p.add_argument("-e", dest="expr", metavar="TERM",
                   help="explore this term (in the context of FILE) instead of a definition")


def register(sub: Any) -> None:
    p = sub.add_parser("lts", help="build a plan's labelled transition system")
    _add_target(p)
    add_exploration_options(p)
    add_compositional_option(p)
    p.add_argument("--aut", metavar="OUT", help="write the LTS in Aldebaran .aut format")
    p.add_argument("--dot", metavar="OUT", help="write the LTS as graphviz DOT text")
    p.add_argument("--svg", metavar="OUT", help="draw the LTS as SVG (needs graphviz)")
    p.add_argument("--hide-tau", action="store_true",
                   help="draw (--dot, --svg) the branching-minimised LTS: tau steps that "
                   "change nothing observable are gone")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    _add_timeout(p)
    p.set_defaults(handler=cmd_lts)

    p = sub.add_parser("analyze", aliases=["analyse"],
                       help="can a plan succeed, abort, get stuck; must it terminate")
    _add_target(p)
    add_exploration_options(p)
    add_compositional_option(p)
    p.add_argument("--trace", metavar="LABELS",
                   help="also check whether this observable trace is possible, e.g. "
                   "'a?1, b!1' (tau skipped; tick skipped unless --timed)")
    p.add_argument("--timed", action="store_true",
                   help="in --trace, every tick must be written")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    _add_timeout(p)
    p.set_defaults(handler=cmd_analyze)


def _add_timeout(p: argparse.ArgumentParser) -> None:
    p.add_argument("--timeout", type=positive, metavar="SECONDS",
                   help="stop exploring after SECONDS; the result is then inconclusive, "
                   "with what was explored (Ctrl-C stops it the same way)")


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
                   args: argparse.Namespace, show_progress: bool = True, *,
                   timeout: float | None = None, interruptible: bool = False
                   ) -> Exploration:
    """Load ``path``, resolve NAME or ``-e TERM`` and explore it with the options
    (``timeout`` and ``interruptible``: see ``semantics.explore.explore``)."""
    model, term = load_target(path, name, expr, importer_options(args))
    return explore_resolved(model, term, name, args, show_progress, timeout=timeout,
                            interruptible=interruptible)


def load_target(path: str, name: str | None, expr: str | None,
                options: dict[str, Any] | None = None) -> tuple[Any, Any]:
    """The checked model of ``path`` (read with the front-end ``options``) and the term
    of NAME or ``-e TERM`` in it."""
    if (name is None) == (expr is None):
        raise CommandError("rs: error: give either a definition NAME or -e TERM")
    return resolve(load(path, options=options), name, expr)


def explore_resolved(model: Any, term: Any, name: str | None, args: argparse.Namespace,
                     show_progress: bool = True, *, timeout: float | None = None,
                     interruptible: bool = False) -> Exploration:
    """Explore ``term`` of ``model`` with the exploration options of ``args``
    (compositionally with ``--compositional``, which has no ``timeout``)."""
    from ..semantics.compile import Compiler
    from ..semantics.explore import explore

    compiler = Compiler(model)
    equivalence = getattr(args, "compositional", None)
    if equivalence is not None:
        from ..compose import compositional

        return compositional(model, term, timed=not args.untimed, max_states=args.max_states,
                             max_live=args.max_live, equivalence=equivalence,
                             compiler=compiler)
    node = compiler.term(term)
    what = name or "the term"
    with _progress(show_progress, what) as progress:
        return explore(node, model, timed=not args.untimed, max_states=args.max_states,
                       max_live=args.max_live, progress=progress, compiler=compiler,
                       timeout=timeout, interruptible=interruptible)


def _report_problems(exp: Exploration) -> None:
    for note in getattr(exp, "notes", ()):
        sys.stderr.write(f"rs: note: {note}\n")
    for message, span in exp.problems:
        where = f"{span}: " if span.line else ""
        consequence = "" if "outside the port's domain" in message else \
            " (that process aborts)"
        sys.stderr.write(f"{where}note: at run time: {message}{consequence}\n")
    if not exp.complete and not exp.interrupted:  # (Ctrl-C: one line, "interrupted")
        sys.stderr.write(f"rs: warning: exploration incomplete: {exp.reason}; answers that "
                         "depend on the unexplored part are inconclusive\n")


def cmd_lts(args: argparse.Namespace) -> int:
    from ..semantics.analysis import split_quiet, stuck_states
    from ..semantics.lts import ABORT, OK

    outputs = Outputs(files_read(args),
                      {"--aut": args.aut, "--dot": args.dot, "--svg": args.svg})
    exp = explore_target(args.file, args.name, args.expr, args, not args.json,
                         timeout=args.timeout, interruptible=True)
    lts = exp.lts
    stuck, idle = split_quiet(exp, stuck_states(lts, exp.frontier))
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
                          None if args.hide_tau else exp.describe,
                          stuck=() if args.hide_tau else stuck,
                          idle=() if args.hide_tau else idle)
        if args.dot:
            outputs.write_text("--dot", text)
        if args.svg:
            outputs.write_text("--svg", render_svg(text))
    summary: dict[str, Any] = {
        "states": lts.num_states,
        "transitions": lts.num_transitions,
        "complete": exp.complete,
        "reason": exp.reason,
        "labels": sorted(lts.labels),
        "ok_states": int((lts.status == OK).sum()),
        "abort_states": int((lts.status == ABORT).sum()),
        "stuck_states": len(stuck),
        "idle_states": len(idle),
    }
    built = _built(exp)
    if built is not None:
        summary["compositional"] = built
    _report_problems(exp)
    if args.json:
        emit_json(summary)
        return _interrupted(exp)
    rate = lts.num_states / exp.seconds if exp.seconds > 0 else 0.0
    sys.stdout.write(
        f"{args.name or 'term'}: {plural(lts.num_states, 'state')}, "
        f"{plural(lts.num_transitions, 'transition')}"
        f" ({'complete' if exp.complete else 'INCOMPLETE'}; {exp.seconds:.2f} s"
        f"{'' if built is not None else f', {rate:,.0f} states/s'})\n"
        f"  ended ok: {summary['ok_states']}, ended abort: {summary['abort_states']}, "
        f"stuck: {len(stuck)}, idle: {len(idle)}\n"
        f"  labels: {' '.join(sorted(lts.labels)) or '(none)'}\n")
    if built is not None:
        sys.stdout.write(
            f"  built compositionally ({args.compositional}): "
            f"{plural(built['explorations'], 'part')} explored alone, "
            f"{plural(built['products'], 'product')}, largest {built['largest']:,} states\n")
    for what, path in (("aut", args.aut), ("dot", args.dot), ("svg", args.svg)):
        if path:
            sys.stdout.write(f"  wrote {path} ({what})\n")
    return _interrupted(exp)


def _interrupted(exp: Exploration) -> int:
    """The exit code after a report: 130 (with one line on stderr) when Ctrl-C stopped
    the exploration, whose partial results were reported as incomplete."""
    if not exp.interrupted:
        return 0
    sys.stdout.flush()
    sys.stderr.write("rs: interrupted\n")
    return 130


def _built(exp: Exploration) -> dict[str, Any] | None:
    """How a compositional LTS was built (None for the explorer's)."""
    if getattr(exp, "steps", None) is None:
        return None
    from ..compose import CompositionalExploration

    assert isinstance(exp, CompositionalExploration)
    return {"explorations": len(exp.leaves), "products": len(exp.steps),
            "largest": exp.largest, "seconds": round(exp.seconds, 3),
            "explored_whole": list(exp.notes)}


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
    exp = explore_resolved(model, term, args.name, args, not args.json,
                           timeout=args.timeout, interruptible=True)
    result = analyse(exp, trace, args.timed)
    _report_problems(exp)
    built = _built(exp)
    if args.json:
        answer = result.to_json()
        if built is not None:
            answer["compositional"] = built
        emit_json(answer)
        return _interrupted(exp)
    out = [
        f"{args.name or 'term'}: {plural(result.states, 'state')}, "
        f"{plural(result.transitions, 'transition')}"
        f" ({'complete' if result.complete else 'INCOMPLETE: ' + str(result.reason)})",
        f"  can succeed:    {_yes_no(result.can_succeed)}",
        f"  can abort:      {_yes_no(result.can_abort)}",
        f"  can get stuck:  {_yes_no(result.can_get_stuck)}"
        + (f"  ({plural(len(result.stuck), 'stuck state')}: waiting on ports or instances"
           " that nothing will provide)" if result.stuck else ""),
        f"  can idle:       {_yes_no(result.can_idle)}"
        + (f"  ({plural(len(result.idle), 'idle state')}: alive, waiting on nothing but "
           "time)" if result.idle else ""),
        f"  must terminate: {_yes_no(result.must_terminate)}",
    ]
    if built is not None:
        out.insert(1, f"  (the LTS minimised compositionally, {args.compositional}: "
                   f"{plural(built['products'], 'product')}, largest "
                   f"{built['largest']:,} states)")
    for what, way, state in (("get stuck", result.stuck_trace, result.stuck_state),
                             ("idle", result.idle_trace, result.idle_state)):
        if way is not None:
            shown = ", ".join(way) or "(at once, before any step)"
            out.append(f"  shortest way to {what}: {shown}")
            assert state is not None
            out.append(f"    {'stuck' if what == 'get stuck' else 'idle'} in: "
                       f"{exp.describe(state)}")
    if trace is not None:
        verdict = {True: "possible", False: "impossible", None: "inconclusive"}
        out.append(f"  trace {', '.join(trace) or '(empty)'}: "
                   f"{verdict[result.trace_possible]}")
    sys.stdout.write("\n".join(out) + "\n")
    return _interrupted(exp)
