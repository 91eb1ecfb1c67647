"""Serving the page on 127.0.0.1, and a run live while it goes on.

``GET /`` is the page; ``GET /events?from=N&vals=V`` is a stream of server-sent events
(``text/event-stream``) carrying the events from number ``N`` on, encoded as in the
page, each message with the values of the table from ``V`` on that it needs; when the
run has ended a ``done`` message carries the final header and the stream closes.
Everything else is 404.  The server listens on the loopback address only and opens
no browser.

:class:`LiveServer` is an observer of :func:`robotschemas.kernel.run`
(``start(kernel)`` before the run, ``stop()`` after it): a thread reads the kernel's
trace as it grows, as the terminal live view does, and the page receives each batch
about every 0.1 s.

Examples
--------
>>> import urllib.request
>>> server = PageServer(lambda: "<!DOCTYPE html><p>hello</p>")
>>> url = server.start()
>>> url.startswith("http://127.0.0.1:")
True
>>> urllib.request.urlopen(url, timeout=5).read()
b'<!DOCTYPE html><p>hello</p>'
>>> server.close()
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, urlparse

from ...errors import RSError
from ...kernel._trace import event_dict, unflatten
from .data import FIELDS, KINDS, Encoder
from .page import page_html
from .tree import TreeNode

__all__ = ["LiveServer", "LiveStream", "PageServer"]

HOST = "127.0.0.1"


class LiveStream:
    """The events of a run encoded as they arrive; shared by every page that streams.

    Invariant: ``offsets[k]`` is where event ``k`` starts in ``flat``; ``encoder.vals``
    only grows, so an index sent once keeps its meaning.  Guarded by ``cond``.
    """

    def __init__(self) -> None:
        self.encoder = Encoder()
        self.flat: list[Any] = []
        self.offsets: list[int] = []
        self.extra: list[list[int]] = []
        self.header: dict[str, Any] | None = None  # the final header, once done
        self.cond = threading.Condition()

    def add(self, events: list[dict[str, Any]]) -> None:
        if not events:
            return
        with self.cond:
            width = {k: 2 + len(v) for k, v in FIELDS.items()}
            start = len(self.flat)
            flat, extra = self.encoder.encode(events)
            pos = start
            for e in events:
                self.offsets.append(pos)
                pos += width[e["kind"]]
            self.flat.extend(flat)
            self.extra.extend(extra)
            self.cond.notify_all()

    def finish(self, header: dict[str, Any]) -> None:
        with self.cond:
            self.header = header
            self.cond.notify_all()

    @property
    def done(self) -> bool:
        return self.header is not None

    def chunk(self, start: int, vals: int) -> tuple[dict[str, Any] | None, int, int]:
        """The message for a page that has ``start`` events and ``vals`` values (None
        when there is nothing new), with the counts it will have after it."""
        with self.cond:
            n = len(self.offsets)
            if start >= n and vals >= len(self.encoder.vals):
                return None, start, vals
            begin = self.offsets[start] if start < n else len(self.flat)
            msg = {"vals": self.encoder.vals[vals:], "ev": self.flat[begin:],
                   "extra": [x for x in self.extra if x[0] >= start]}
            return msg, n, len(self.encoder.vals)

    def wait(self, seconds: float) -> None:
        with self.cond:
            self.cond.wait(seconds)


def _handler(server: PageServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, format: str, *args: Any) -> None:  # quiet
            return

        def do_GET(self) -> None:
            url = urlparse(self.path)
            if url.path in ("/", "/index.html"):
                body = server.page().encode("utf-8")
                self.send_response(200)
                self.send_header("Content-Type", "text/html; charset=utf-8")
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)
            elif url.path == "/events" and server.stream is not None:
                self._stream(server.stream, parse_qs(url.query))
            else:
                body = b"not found\n"
                self.send_response(404)
                self.send_header("Content-Type", "text/plain")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

        def _stream(self, stream: LiveStream, query: dict[str, list[str]]) -> None:
            def number(name: str) -> int:
                try:
                    return max(0, int(query.get(name, ["0"])[0]))
                except ValueError:
                    return 0

            start, vals = number("from"), number("vals")
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.send_header("Cache-Control", "no-store")
            self.send_header("Connection", "close")
            self.end_headers()
            self.close_connection = True
            last = time.monotonic()
            try:
                while not server.closing:
                    done = stream.done
                    msg, start, vals = stream.chunk(start, vals)
                    if msg is not None:
                        self._send("message", msg)
                        last = time.monotonic()
                    elif done:
                        self._send("done", {"header": stream.header})
                        return
                    elif time.monotonic() - last > 10:
                        self.wfile.write(b": still running\n\n")
                        self.wfile.flush()
                        last = time.monotonic()
                    if msg is None:
                        stream.wait(0.1)
                    else:
                        time.sleep(0.1)
            except (BrokenPipeError, ConnectionResetError):
                return

        def _send(self, event: str, payload: dict[str, Any]) -> None:
            data = json.dumps(payload, separators=(",", ":"), default=str)
            head = "" if event == "message" else f"event: {event}\n"
            self.wfile.write(f"{head}data: {data}\n\n".encode())
            self.wfile.flush()

    return Handler


class PageServer:
    """An HTTP server on 127.0.0.1 for one page (``page()`` makes it per request) and,
    with ``stream``, the run's events."""

    def __init__(self, page: Callable[[], str], *, port: int = 0,
                 stream: LiveStream | None = None) -> None:
        self.page = page
        self.stream = stream
        self.port = port
        self.closing = False
        self._httpd: ThreadingHTTPServer | None = None
        self._thread: threading.Thread | None = None

    def start(self) -> str:
        """Listen, serve from a thread, and return the page's URL."""
        try:
            httpd = ThreadingHTTPServer((HOST, self.port), _handler(self))
        except OSError as e:
            raise RSError(f"cannot serve on {HOST}:{self.port}: {e.strerror}") from None
        httpd.daemon_threads = True
        self._httpd = httpd
        self._thread = threading.Thread(target=httpd.serve_forever, kwargs={
            "poll_interval": 0.1}, name="rs-view-server", daemon=True)
        self._thread.start()
        return f"http://{HOST}:{httpd.server_address[1]}/"

    def close(self) -> None:
        self.closing = True
        if self.stream is not None:
            with self.stream.cond:
                self.stream.cond.notify_all()
        if self._httpd is not None:
            self._httpd.shutdown()
            self._httpd.server_close()
            self._httpd = None
        if self._thread is not None:
            self._thread.join(timeout=5)
            self._thread = None


class LiveServer:
    """Observer of a run that serves its page live on 127.0.0.1.

    ``header`` is the header the page starts with (program, definition, term, seed,
    clock, ...); ``tree(sites)`` makes the plan tree once the plan's sites are known.
    Call :meth:`listen` before the run (it returns the URL), hand the object to
    ``run(..., observer=...)``, then :meth:`finish` with the run's trace, and
    :meth:`close` when done serving.
    """

    def __init__(self, header: dict[str, Any], tree: Callable[[list[str]], list[TreeNode]],
                 *, port: int = 0, title: str = "", note: str = "") -> None:
        self.header = dict(header, status="running")
        self.make_tree = tree
        self.tree: list[TreeNode] = []
        self.title = title
        self.note = note
        self.stream = LiveStream()
        self.server = PageServer(self.page, port=port, stream=self.stream)
        self.final: str | None = None  # the finished page
        self._kernel: Any = None
        self._seen = 0
        self._poller: threading.Thread | None = None
        self._running = False

    def listen(self) -> str:
        return self.server.start()

    def page(self) -> str:
        if self.final is not None:
            return self.final
        with self.stream.cond:
            n = len(self.stream.offsets)
            vals = list(self.stream.encoder.vals)
            flat = list(self.stream.flat)
            extra = [list(x) for x in self.stream.extra]
        data = {"page": "run", "title": self.title or str(self.header.get("definition")
                                                          or "run"),
                "header": dict(self.header), "tree": [t.to_json() for t in self.tree],
                "tree_note": self.note, "kinds": list(KINDS),
                "fields": {k: list(v) for k, v in FIELDS.items()}, "vals": vals, "ev": flat,
                "extra": extra, "live": {"url": "/events", "events": n}}
        return page_html(data)

    # ------------------------------------------------------------- observer
    def start(self, k: Any) -> None:
        plan = getattr(k, "plan", None)
        sites = list(getattr(plan, "sites", []) or [])
        self.header.update(sites=sites, ins=list(getattr(plan, "ins", ())),
                           outs=list(getattr(plan, "outs", ())))
        try:
            self.tree = self.make_tree(sites)
        except RSError:  # places not matched: the page places them as they come
            self.tree = []
        self._kernel = k
        self._running = True
        self._poller = threading.Thread(target=self._poll, name="rs-view-live", daemon=True)
        self._poller.start()

    def _read(self) -> None:
        trace = self._kernel.trace
        n = len(trace)
        if n > self._seen:
            self.stream.add([event_dict(raw) for raw in unflatten(trace[self._seen:n])])
            self._seen = n

    def _poll(self) -> None:
        while self._running:
            self._read()
            time.sleep(0.1)

    def stop(self) -> None:
        self._running = False
        if self._poller is not None:
            self._poller.join(timeout=5)
            self._poller = None
        if self._kernel is not None:
            self._read()

    def finish(self, final_page: str, header: dict[str, Any]) -> None:
        """The run has ended: from now on ``/`` is ``final_page`` and the streams end
        with ``header``."""
        self.final = final_page
        self.stream.finish(header)

    def close(self) -> None:
        self.server.close()
