"""``rs view``: a run, a counterexample or a plan's LTS as a page for the browser.

``rs view TRACE.json [-o run.html]`` writes one self-contained HTML file;
``rs view --serve TRACE.json`` serves it on 127.0.0.1 (it opens no browser);
``rs view FILE NAME --lts [--trace T.json]`` draws the plan's LTS with the path of a
trace on it.  Exit codes: 0 done, 2 errors in the input.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from ..errors import RSError, RSStaticError
from .common import (
    CommandError,
    at_least_one,
    non_negative,
    port_number,
    print_diagnostics,
)
from .files import Outputs

__all__ = ["register", "serve_page"]


def register(sub: Any) -> None:
    from .semantics_cmds import add_exploration_options

    p = sub.add_parser("view", help="see a run, a counterexample or an LTS in a browser",
                       description="Write TRACE (saved by rs run --trace, or a counterexample "
                       "of rs verify) as one self-contained HTML page, or serve it on "
                       "127.0.0.1; with --lts, draw the LTS of definition NAME of FILE.")
    p.add_argument("target", nargs="+", metavar="TRACE | FILE NAME",
                   help="a trace file; with --lts an RS file and a definition")
    p.add_argument("-o", "--output", metavar="F.html",
                   help="the page to write (default: the trace's name with .html; "
                   "NAME-lts.html with --lts)")
    p.add_argument("--program", metavar="FILE",
                   help="the program the trace came from (default: the file it names)")
    p.add_argument("--serve", action="store_true",
                   help="serve the page on 127.0.0.1 instead of writing it (Ctrl-C stops)")
    p.add_argument("--port", type=port_number, default=0, metavar="N",
                   help="the port to serve on (default: any free one)")
    p.add_argument("--serve-for", type=non_negative, metavar="S",
                   help="stop serving after S seconds (default: until interrupted)")
    p.add_argument("--lts", action="store_true", help="draw the plan's LTS (FILE NAME)")
    p.add_argument("-e", dest="expr", metavar="TERM", help="with --lts: this term instead")
    p.add_argument("--trace", dest="path_trace", metavar="T.json",
                   help="with --lts: highlight this trace's path (a run or a counterexample)")
    p.add_argument("--max-drawn", type=at_least_one, default=150, metavar="N",
                   help="with --lts: draw at most N states, else the minimised LTS "
                   "(default 150)")
    add_exploration_options(p)
    p.set_defaults(handler=cmd_view)


def serve_page(page: Any, port: int, seconds: float | None, what: str,
               stream: Any = None) -> None:
    """Serve ``page`` (a function making the HTML) until interrupted or ``seconds``."""
    from ..viz.web.serve import PageServer

    server = PageServer(page, port=port, stream=stream)
    url = server.start()
    _announce(url, what, seconds)
    linger(server, seconds)


def _announce(url: str, what: str, seconds: float | None) -> None:
    until = f"for {seconds:g} s" if seconds is not None else "until Ctrl-C"
    sys.stdout.write(f"serving {what} at {url} ({until}; nothing is opened)\n")
    sys.stdout.flush()


def linger(server: Any, seconds: float | None) -> None:
    """Keep ``server`` up for ``seconds`` (None: until Ctrl-C), then close it."""
    try:
        end = None if seconds is None else time.monotonic() + seconds
        while end is None or time.monotonic() < end:
            time.sleep(0.05 if end is None else max(0.0, min(0.05, end - time.monotonic())))
    except KeyboardInterrupt:
        sys.stderr.write("rs: stopped serving\n")
    finally:
        server.close()


def cmd_view(args: argparse.Namespace) -> int:
    if args.lts:
        return _view_lts(args)
    if len(args.target) != 1:
        raise CommandError("rs: error: give one trace file (or FILE NAME with --lts)")
    if args.expr or args.path_trace:
        raise CommandError("rs: error: -e and --trace go with --lts")
    from ..kernel import Trace
    from ..viz.web.page import trace_page, write_page

    path = args.target[0]
    out = args.output or str(Path(path).with_suffix(".html"))
    outputs = Outputs([path, args.program or ""], {} if args.serve else {"-o": out})
    trace = Trace.load(path)
    text = trace_page(trace, trace_path=path, program=args.program)
    if args.serve:
        serve_page(lambda: text, args.port, args.serve_for, path)
        return 0
    outputs.write("-o", lambda target: write_page(target, text))
    sys.stdout.write(f"wrote {out} ({len(trace)} events, {len(text.encode()) / 1e3:,.0f} kB)\n")
    return 0


def _view_lts(args: argparse.Namespace) -> int:
    from ..kernel import Trace
    from ..kernel.conform import trace_labels
    from ..viz.web.lts import lts_data, path_through
    from ..viz.web.page import page_html, write_page
    from .semantics_cmds import explore_target

    if len(args.target) > 2:
        raise CommandError("rs: error: --lts takes FILE and NAME (or FILE -e TERM)")
    file = args.target[0]
    name = args.target[1] if len(args.target) == 2 else None
    out = args.output or f"{name if name else 'term'}-lts.html"
    outputs = Outputs([file, args.path_trace or ""], {} if args.serve else {"-o": out})
    try:
        exp = explore_target(file, name, args.expr, args, show_progress=True)
    except RSStaticError as e:
        print_diagnostics(e.diagnostics, None)
        raise CommandError("", 2) from None
    except RSError as e:
        raise CommandError(f"rs: error: {e}") from None
    what = name or args.expr
    notes: list[str] = []
    path = None
    cycle_from = -1
    if args.path_trace:
        trace = Trace.load(args.path_trace)
        cex = trace.header.get("counterexample")
        if isinstance(cex, dict):
            steps = [s for s in cex.get("steps") or [] if isinstance(s, dict)]
            labels = [str(s.get("label")) for s in steps]
            start = cex.get("loop_start")
            cycle_from = start if isinstance(start, int) else -1
            path, note = path_through(exp.lts, labels, observable=False)
        else:
            labels_steps, status, _ = trace_labels(trace)
            labels = [s.label for s in labels_steps]
            want = status if status in ("ok", "abort") else "running"
            path, note = path_through(exp.lts, labels, observable=True, status=want)
        shown = f"the path of {args.path_trace} ({len(labels)} labels)"
        notes.append(f"{shown}: {note}" if note else shown)
    data = lts_data(exp, f"LTS of {what} ({file})", max_drawn=args.max_drawn, path=path,
                    cycle_from=cycle_from, notes=notes)
    text = page_html(data)
    if data["lts"] is None:
        sys.stderr.write(f"rs: note: {data['message']}\n")
    if args.serve:
        serve_page(lambda: text, args.port, args.serve_for, f"the LTS of {what}")
        return 0
    outputs.write("-o", lambda target: write_page(target, text))
    drawn = "nothing drawn" if data["lts"] is None else (
        f"{len(data['lts']['states'])} states drawn")
    sys.stdout.write(f"wrote {out} ({drawn})\n")
    return 0
