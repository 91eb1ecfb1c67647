"""One self-contained HTML file: the page's script, its styles and its data inline.

The page fetches nothing: a Content-Security-Policy in the page itself forbids every
request except, for a page served by ``rs view --serve``, the event stream of its own
server (``connect-src 'self'``), and the icon is an empty ``data:`` URL so that the
browser does not ask for ``/favicon.ico``.  It works from a ``file://`` URL.

Examples
--------
>>> from ...kernel import run
>>> r = run("port a, b\\nT = IN[a]<v> : OUT[b, v]", "T", inputs=["a=1@1"])
>>> text = trace_page(r.trace)
>>> text.startswith("<!DOCTYPE html>"), "<script src" in text, 'href="http' in text
(True, False, False)
"""

from __future__ import annotations

import html
import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

from ...errors import RSError
from ...kernel import Trace
from .data import PlanSource, find_program, run_data, tree_for

__all__ = ["SCRIPTS", "page_html", "trace_data", "trace_page", "write_page"]

#: the page's scripts, in the order they are put into the page
SCRIPTS = ("model.js", "timeline.js", "ui.js", "panels.js", "lts.js", "main.js")

_POLICY = ("default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
           "img-src data:; connect-src 'self'")

_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="{policy}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>{title}</title>
<style>
{css}
</style>
</head>
<body>
<div id="app">loading ...</div>
<script type="application/json" id="rs-data">{data}</script>
<script>
{js}
</script>
</body>
</html>
"""


def _static(name: str) -> str:
    return (resources.files(__package__) / "static" / name).read_text(encoding="utf-8")


def _finite(v: Any) -> Any:
    """``v`` with every NaN or infinity as a string (JSON has no such numbers)."""
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_finite(x) for x in v]
    return v


def _json(data: dict[str, Any]) -> str:
    try:
        text = json.dumps(data, separators=(",", ":"), allow_nan=False, default=str)
    except ValueError:
        text = json.dumps(_finite(data), separators=(",", ":"), default=str)
    # inside <script>: no "</script>" or "<!--" can appear once every "<" is escaped
    return text.replace("<", "\\u003c").replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")


def page_html(data: dict[str, Any]) -> str:
    """The page for ``data`` (what :func:`trace_data` or the LTS view makes)."""
    return _TEMPLATE.format(policy=_POLICY, title=html.escape(str(data.get("title", "rs view"))),
                            css=_static("view.css"), data=_json(data),
                            js="\n".join(_static(n) for n in SCRIPTS))


def trace_data(trace: Trace, *, trace_path: str | None = None, program: str | None = None,
               source: PlanSource | None = None, title: str = "") -> dict[str, Any]:
    """The page's data for ``trace``; the plan tree comes from ``source``, or from the
    program file ``program``, or from the file the trace names (see
    :func:`~robotschemas.viz.web.data.find_program`); ``title`` heads the page (by
    default the definition or term and the program's path)."""
    if source is None:
        source = find_program(trace.header, trace_path, program)
    events = trace.events()
    tree, note = tree_for(trace.header, events, source)
    return run_data(trace, tree, note=note, title=title)


def trace_page(trace: Trace, **options: Any) -> str:
    """The HTML page of ``trace`` (options as for :func:`trace_data`)."""
    return page_html(trace_data(trace, **options))


def write_page(path: str | Path, text: str) -> None:
    """Write a page, or raise :class:`RSError` saying why it cannot be written."""
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as e:
        raise RSError(f"cannot write {path}: {e.strerror}") from None
