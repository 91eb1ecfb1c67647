"""``rs run`` and ``rs conform``: run a plan in the kernel; check a recorded run.

``rs run`` exits 0 when the run ended ok or was still running when it stopped
(``--until``), 1 when it ended abort or got stuck, 2 on errors in the input.
``rs conform`` exits 0 when the run is a behaviour of the semantics, 1 when it is not
(or the check is inconclusive), 2 on errors.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from typing import Any

from ..errors import RSError, RSStaticError, RSSyntaxError
from ..expressions import format_value
from .common import (
    CommandError,
    add_importer_options,
    at_least_one,
    emit_json,
    files_read,
    importer_options,
    load,
    non_negative,
    positive,
    report_target_errors,
    whole,
)
from .files import Outputs

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("run", help="run a plan in the kernel (virtual time by default)",
                       description="Run definition NAME of FILE (or -e TERM) with its basic "
                       "schemas in Python (--schemas), in virtual time or in real time.")
    p.add_argument("file", help="an RS file (or a BehaviorTree.CPP .xml tree)")
    p.add_argument("name", nargs="?", help="the definition to run")
    p.add_argument("-e", dest="expr", metavar="TERM", help="run this term instead")
    p.add_argument("--schemas", action="append", default=[], metavar="MODULE.py",
                   help="Python module with the schemas, environment and world "
                   "(repeatable); it is imported, so it runs code: use only files you trust")
    p.add_argument("--seed", type=whole, default=0, metavar="N",
                   help="seed of RAN, automaton choices and the schemas' randomness "
                   "(default 0)")
    p.add_argument("--until", type=non_negative, metavar="T", help="stop at time T")
    p.add_argument("--realtime", action="store_true",
                   help="run against the wall clock (with a live view on a terminal)")
    p.add_argument("--time-scale", type=positive, default=1.0, metavar="S",
                   help="seconds per time unit with --realtime (default 1)")
    p.add_argument("--input", action="append", default=[], metavar="PORT=VALUE@TIME",
                   help="the environment writes VALUE to top-level input PORT at TIME "
                   "(repeatable)")
    p.add_argument("--replay", metavar="F.json",
                   help="take the environment's inputs from a trace, e.g. a "
                   "counterexample of rs verify (with --input, both)")
    p.add_argument("--ran-mean", type=non_negative, default=1.0, metavar="T",
                   help="mean delay of RAN in time units (default 1)")
    p.add_argument("--max-events", type=at_least_one, default=2_000_000, metavar="N",
                   help="stop (status running) after N events (default 2000000)")
    p.add_argument("--trace", metavar="F.json", help="save every event as JSON")
    p.add_argument("--timeline", metavar="F.svg", help="draw the run (svg, png or pdf)")
    p.add_argument("--html", metavar="F.html",
                   help="write the run as a page for the browser (see rs view)")
    p.add_argument("--serve", action="store_true",
                   help="serve the run's page on 127.0.0.1, live while it runs (with "
                   "--realtime), then until Ctrl-C or --serve-for")
    p.add_argument("--port", type=int, default=0, metavar="N",
                   help="with --serve: the port (default: any free one)")
    p.add_argument("--serve-for", type=non_negative, metavar="S",
                   help="with --serve: stop serving S seconds after the run ends")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    add_importer_options(p)
    p.set_defaults(handler=cmd_run)

    p = sub.add_parser("conform", help="is a recorded run a behaviour of the semantics",
                       description="Check that TRACE (saved by rs run --trace) is a behaviour "
                       "of definition NAME of FILE in the timed semantics; NAME '-' takes "
                       "the term recorded in the trace.")
    p.add_argument("file", help="an RS file")
    p.add_argument("name", help="the definition that was run ('-': as recorded)")
    p.add_argument("trace", help="a trace saved by rs run --trace")
    p.add_argument("--max-states", type=at_least_one, default=200_000, metavar="N",
                   help="states reachable between two labels before giving up "
                   "(default 200000)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    add_importer_options(p)
    p.set_defaults(handler=cmd_conform)


def _schemas(paths: list[str]) -> Any:
    from ..kernel import SchemaSet, load_schemas

    out = SchemaSet()
    for path in paths:
        out.update(load_schemas(path))
    return out


def cmd_run(args: argparse.Namespace) -> int:
    from ..kernel import run

    if (args.name is None) == (args.expr is None):
        raise CommandError("rs: error: give either a definition NAME or -e TERM")
    outputs = Outputs(files_read(args),
                      {"--trace": args.trace, "--timeline": args.timeline,
                       "--html": getattr(args, "html", None)})
    loaded = load(args.file, options=importer_options(args))
    schemas = _schemas(args.schemas)
    inputs: list[Any] = list(args.input)
    until = args.until
    replayed = None
    if args.replay:
        replayed, extra, until = _replay(args, loaded)
        inputs = extra + inputs
    live: Any = None
    if args.serve:
        live = _live_server(args, loaded)
    elif args.realtime and not args.json and sys.stderr.isatty():
        from ..kernel._live import LiveView

        live = LiveView()
    try:
        result = run(loaded.program, args.name, term=args.expr, schemas=schemas,
                     seed=args.seed, until=until, realtime=args.realtime,
                     time_scale=args.time_scale, inputs=inputs,
                     ran_mean=args.ran_mean, max_events=args.max_events, file=loaded.path,
                     source=loaded.source, observer=live)
    except RSStaticError as e:
        if args.serve:
            live.close()
        report_target_errors(e.diagnostics, loaded, args.expr)
    except RSSyntaxError as e:
        if args.serve:
            live.close()
        report_target_errors([e.diagnostic], loaded, args.expr)
    except BaseException:
        if args.serve:
            live.close()
        raise
    wrote = []
    if args.html or args.serve:
        from ..viz.web.data import PlanSource
        from ..viz.web.page import trace_page, write_page

        page = trace_page(result.trace, source=PlanSource(loaded.path, None,
                                                          program=loaded.program))
        if args.html:
            outputs.write("--html", lambda path: write_page(path, page))
            wrote.append(f"page {args.html}")
        if args.serve:
            live.finish(page, {k: v for k, v in result.trace.header.items()})
    if args.trace:
        outputs.write("--trace", result.trace.save)
        wrote.append(f"trace {args.trace}")
    if args.timeline:
        from ..viz.timeline import draw_timeline

        outputs.write("--timeline", lambda path: draw_timeline(result.trace, path))
        wrote.append(f"timeline {args.timeline}")
    for w in result.warnings:
        sys.stderr.write(f"rs: warning: {w}\n")
    if args.json:
        emit_json(result.to_json())
    else:
        _print_run(args, result, wrote)
        if replayed is not None:
            sys.stdout.write(f"  {_follows(replayed, result.trace)}\n")
    if args.serve:
        from .view_cmds import linger

        sys.stdout.flush()
        linger(live, args.serve_for)
    # 0: ended ok, or still running at --until; 1: abort, stuck, or stopped by a bound
    # (livelock, event limit) before --until
    done = result.status == "ok" or (result.status == "running" and result.reason == "until")
    return 0 if done else 1


def _live_server(args: argparse.Namespace, loaded: Any) -> Any:
    """The observer that serves the run's page (live) on 127.0.0.1, listening."""
    from ..loader import resolve_target
    from ..viz.web.serve import LiveServer
    from ..viz.web.tree import plan_tree

    model, target = resolve_target(loaded.program, args.name, args.expr, results=True)
    header = {"program": loaded.path, "definition": args.name,
              "term": args.expr if args.expr is not None else args.name,
              "source_sha256": hashlib.sha256(loaded.source.encode()).hexdigest(),
              "seed": args.seed, "clock": "realtime" if args.realtime else "virtual",
              "time_scale": args.time_scale if args.realtime else None, "until": args.until}
    server = LiveServer(header, lambda sites: plan_tree(model, target, sites), port=args.port,
                        title=f"{args.name or args.expr} ({loaded.path})")
    url = server.listen()
    until = f"for {args.serve_for:g} s after the run" if args.serve_for is not None \
        else "until Ctrl-C"
    # on stderr: stdout carries the run's report (or its JSON)
    sys.stderr.write(f"rs: serving the run at {url} (live; then {until}; nothing is "
                     "opened)\n")
    sys.stderr.flush()
    return server


def _replay(args: argparse.Namespace, loaded: Any) -> tuple[Any, list[Any], float | None]:
    """The trace to replay, its inputs, and the time to stop at: ``--until``, or, for a
    recorded run that did not end (a counterexample that cycles), one unit after its
    last event."""
    from ..kernel import Trace
    from ..kernel.run import replay_inputs

    trace = Trace.load(args.replay)
    _warn_if_other(trace, args.name or "the term", args.file, loaded.source)
    until = args.until
    if until is None and trace.header.get("status") == "running":
        until = float(trace.header.get("time") or 0) + 1
    return trace, replay_inputs(trace), until


def _warn_if_other(trace: Any, name: str | None, path: str, source: str) -> None:
    """Warn when ``trace`` was recorded from another definition than ``name`` (None:
    the recorded one), or from another version of the file."""
    recorded = trace.header.get("definition")
    if name is not None and recorded not in (None, name):
        sys.stderr.write(f"rs: warning: the trace was recorded from '{recorded}', not "
                         f"'{name}'\n")
    digest = trace.header.get("source_sha256")
    if digest and digest != hashlib.sha256(source.encode()).hexdigest():
        sys.stderr.write(f"rs: warning: {path} has changed since the trace was recorded "
                         "(its SHA-256 differs from the trace's source_sha256)\n")


def _follows(recorded: Any, trace: Any) -> str:
    """Whether the run shows the observable labels of the replayed trace, in order."""
    from ..kernel.conform import trace_labels

    want = [s.label for s in trace_labels(recorded)[0]]
    got = [s.label for s in trace_labels(trace)[0]]
    n = len(want)
    for i, (a, b) in enumerate(zip(want, got, strict=False)):
        if a != b:
            return (f"replay: the run departs from {_what(recorded)} at observable "
                    f"step {i + 1} of {n} ({b} instead of {a}: the kernel chose another "
                    "of the plan's behaviours)")
    if len(got) < n:
        return (f"replay: the run shows {len(got)} of the {n} observable steps of "
                f"{_what(recorded)}, then stops")
    return f"replay: the run shows the {n} observable steps of {_what(recorded)}"


def _what(trace: Any) -> str:
    cex = trace.header.get("counterexample")
    return "the counterexample" if isinstance(cex, dict) else "the recorded run"


def _print_run(args: argparse.Namespace, r: Any, wrote: list[str]) -> None:
    what = args.name or "the term"
    clock = f"real time, {args.time_scale:g} s per unit" if args.realtime else "virtual time"
    out = [f"{what}: {r.status} at t={r.time:g} (seed {r.seed}, {clock}, {r.events} events)"]
    if r.reason and r.reason != "until":
        out.append(f"  stopped: {r.reason}")
    if r.bindings:
        out.append("  bindings: " + ", ".join(f"{k}={format_value(v)}"
                                              for k, v in sorted(r.bindings.items())))
    if r.outputs:
        shown = r.outputs[:20]
        out.append("  outputs: " + ", ".join(
            f"{o['port']}!{format_value(o['value'])}@{o['time']:g}" for o in shown)
            + (f" ... ({len(r.outputs)} in all)" if len(r.outputs) > len(shown) else ""))
    for e in r.errors:
        out.append(f"  error in instance {e['id']}: {e['message']}")
    if r.status == "stuck":
        out.append("  nothing can happen any more; waiting:")
        for w in r.waiting[:30]:
            who = f"{w['name']} (#{w['id']})" if w["id"] else w["name"]
            out.append(f"    {who} waits for {w['waits_for']}")
    for w in wrote:
        out.append(f"  wrote {w}")
    sys.stdout.write("\n".join(out) + "\n")


def cmd_conform(args: argparse.Namespace) -> int:
    from ..kernel import Trace
    from ..kernel.conform import conforms

    loaded = load(args.file, options=importer_options(args))
    trace = Trace.load(args.trace)
    name = None if args.name == "-" else args.name
    term = trace.header.get("term") if name is None else None
    _warn_if_other(trace, name, args.file, loaded.source)
    try:
        result = conforms(loaded.program, name, trace, term=term, max_states=args.max_states)
    except RSStaticError as e:
        report_target_errors(e.diagnostics, loaded, term)
    except RSError as e:
        raise CommandError(f"rs: error: {e}") from None
    if args.json:
        emit_json(result.to_json())
    else:
        verdict = {True: "conforms", False: "does NOT conform", None: "inconclusive"}
        lines = [f"{args.trace}: {verdict[result.conforms]}: {result.message}"]
        if result.event is not None:
            lines.append(f"  the event: {result.event}")
        sys.stdout.write("\n".join(lines) + "\n")
    return 0 if result.conforms else 1
