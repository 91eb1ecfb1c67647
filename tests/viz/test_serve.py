"""Serving pages on 127.0.0.1 and streaming a run's events as they come."""

from __future__ import annotations

import http.client
import json
import threading
import time
import urllib.error
import urllib.request
from typing import Any

import pytest

from robotschemas.kernel import run
from robotschemas.viz.web.serve import LiveServer, LiveStream, PageServer
from robotschemas.viz.web.tree import plan_tree

from .helpers import decode


def read_stream(port: int, start: int = 0, vals: int = 0, timeout: float = 20
                ) -> tuple[list[dict[str, Any]], dict[str, Any] | None]:
    """The messages of /events until ``done`` (or the stream ends), and the header."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    conn.request("GET", f"/events?from={start}&vals={vals}")
    resp = conn.getresponse()
    assert resp.status == 200 and resp.getheader("Content-Type") == "text/event-stream"
    messages, event, done = [], "message", None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = resp.readline().decode()
        if not line:
            break
        line = line.rstrip("\n")
        if line.startswith("event: "):
            event = line[7:]
        elif line.startswith("data: "):
            payload = json.loads(line[6:])
            if event == "done":
                done = payload["header"]
                break
            messages.append(payload)
            event = "message"
    conn.close()
    return messages, done


def joined(messages: list[dict[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {"vals": [], "ev": [], "extra": []}
    for m in messages:
        for k in out:
            out[k] += m[k]
    return out


def test_a_page_is_served_on_the_loopback_address_only() -> None:
    server = PageServer(lambda: "<p>page</p>")
    url = server.start()
    try:
        assert url.startswith("http://127.0.0.1:")
        assert server._httpd is not None and server._httpd.server_address[0] == "127.0.0.1"
        with urllib.request.urlopen(url, timeout=5) as r:
            assert r.read() == b"<p>page</p>"
        with pytest.raises(urllib.error.HTTPError) as e:
            urllib.request.urlopen(url + "favicon.ico", timeout=5)
        assert e.value.code == 404
        with pytest.raises(urllib.error.HTTPError):  # no stream without a live run
            urllib.request.urlopen(url + "events", timeout=5)
    finally:
        server.close()


def test_the_stream_sends_what_comes_then_done() -> None:
    stream = LiveStream()
    server = PageServer(lambda: "", stream=stream)
    port = int(server.start().rsplit(":", 1)[1].strip("/"))
    events = [{"kind": "input", "t": k, "port": "a", "value": k % 3} for k in range(30)]

    def feed() -> None:
        for k in range(0, 30, 5):
            stream.add(events[k:k + 5])
            time.sleep(0.05)
        stream.finish({"status": "ok"})

    feeder = threading.Thread(target=feed)
    feeder.start()
    try:
        messages, header = read_stream(port)
        assert header == {"status": "ok"}
        assert decode(joined(messages)) == [dict(e, t=float(e["t"])) for e in events]
        # a page that has the first 12 events (and the values so far) gets the rest
        later, _ = read_stream(port, 12, len(joined(messages)["vals"]))
        rest = joined(later)
        assert rest["vals"] == [] and len(decode(dict(rest, vals=stream.encoder.vals))) == 18
    finally:
        feeder.join(5)
        server.close()


def test_a_live_run_streams_every_event_of_its_trace() -> None:
    src = "port a, b\nT = DELAY[1] ; IN[a]<v> : OUT[b, v] ; DELAY[2]"
    from robotschemas.loader import parse_text, resolve_target

    model, term = resolve_target(parse_text(src), "T", None, results=True)
    live = LiveServer({"definition": "T"}, lambda sites: plan_tree(model, term, sites))
    port = int(live.listen().rsplit(":", 1)[1].strip("/"))
    got: dict[str, Any] = {}

    def read() -> None:
        got["m"], got["h"] = read_stream(port)

    reader = threading.Thread(target=read)
    reader.start()
    try:
        r = run(src, "T", inputs=["a=1@0.5"], realtime=True, time_scale=0.1, observer=live)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5) as resp:
            page = resp.read().decode()
        assert '"live":{"url":"/events"' in page  # still the live page until finished
        live.finish("<p>final</p>", dict(r.trace.header))
        reader.join(20)
        assert got["h"]["status"] == "ok"
        assert decode(joined(got["m"])) == [dict(e, t=float(round(e["t"], 9)))
                                            for e in r.trace.events()]
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5) as resp:
            assert resp.read() == b"<p>final</p>"
    finally:
        live.close()
        reader.join(5)
    assert not reader.is_alive()
