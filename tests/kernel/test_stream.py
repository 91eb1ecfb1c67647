"""Traces streamed as JSON lines while the run goes on, and runs with the trace off."""

from __future__ import annotations

import json
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotschemas.cli.main import main
from robotschemas.errors import RSError
from robotschemas.kernel import Trace, conforms, run
from robotschemas.kernel._trace import CUT_SHORT
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.printer import format_term

from .test_properties import AUTOMATA, _inputs, _with_automata, inputs

KEPT = ("input", "output", "error", "note", "stop")
RELAY = "port a: 0..3, b: 0..7\nRelay = IN[a]<v> :; OUT[b, v + 1]\n"


def _same_run(a: object, b: object) -> None:
    for name in ("status", "time", "bindings", "outputs", "reason", "waiting"):
        assert getattr(a, name) == getattr(b, name), name
    assert [(e["id"], e["message"]) for e in a.errors] == [  # type: ignore[attr-defined]
        (e["id"], e["message"]) for e in b.errors]  # type: ignore[attr-defined]


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(closed_terms(max_leaves=6), st.lists(st.booleans(), max_size=8),
       st.integers(0, 10_000), inputs)
def test_streamed_and_quiet_runs_are_the_run_in_memory(
        tmp_path_factory: pytest.TempPathFactory, t: A.Term, picks: list[bool], seed: int,
        items: list[tuple[str, int, int]]) -> None:
    t = _with_automata(t, picks)
    text = format_term(t)
    options = {"term": text, "seed": seed, "until": 10, "inputs": _inputs(t, items),
               "max_instant_steps": 400}
    full = run(AUTOMATA, **options)  # type: ignore[arg-type]
    path = tmp_path_factory.mktemp("s") / "t.jsonl"
    with mock.patch("robotschemas.kernel._recording.FLUSH_SLOTS", 16):  # flush often
        streamed = run(AUTOMATA, trace_to=path, **options)  # type: ignore[arg-type]
    quiet = run(AUTOMATA, trace=False, **options)  # type: ignore[arg-type]
    _same_run(full, streamed)
    _same_run(full, quiet)
    events = full.trace.events()
    assert streamed.trace._events is None and len(streamed.trace) == len(events)
    assert Trace.load(path).events() == events == streamed.trace.events()
    assert quiet.trace.events() == [e for e in events if e["kind"] in KEPT]
    assert Trace.load(path).header == {**full.trace.header}


def test_a_streamed_trace_conforms_and_is_viewed(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    plan = tmp_path / "r.rs"
    plan.write_text(RELAY)
    trace = tmp_path / "t.jsonl"
    assert main(["run", str(plan), "Relay", "--input", "a=1@1", "--input", "a=2@2",
                 "--trace", str(trace)]) == 1  # stuck: the relay waits for more
    lines = trace.read_text().splitlines()
    assert json.loads(lines[0])["layout"] == "lines"
    assert all("kind" in json.loads(line) for line in lines[1:-1])
    assert json.loads(lines[-1])["result"]["status"] == "stuck"
    capsys.readouterr()
    assert main(["conform", str(plan), "Relay", str(trace)]) == 0
    assert "conforms" in capsys.readouterr().out
    page = tmp_path / "t.html"
    assert main(["view", str(trace), "-o", str(page)]) == 0
    assert page.stat().st_size > 1000 and "21 events" in capsys.readouterr().out


def test_a_trace_cut_short_reads_as_a_running_run(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    r = run(RELAY, "Relay", inputs=["a=1@1", "a=2@2"], trace_to=path)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:9]) + "\n")  # the header and 8 events
    t = Trace.load(path)
    assert len(t) == 8 and t.header["status"] == "running"
    assert t.header["reason"] == CUT_SHORT and t.events() == r.trace.events()[:8]
    assert conforms(RELAY, "Relay", t).conforms is True


def test_malformed_lines_are_named(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    run(RELAY, "Relay", inputs=["a=1@1"], trace_to=path)
    lines = path.read_text().splitlines()
    for bad, message in (([*lines[:3], "{oops"], "line 4 is not JSON"),
                         ([*lines[:3], '{"kind": "jump", "t": 0}'], "line 4 is not an event"),
                         ([*lines, '{"kind": "stop", "t": 0}'], "comes after the result"),
                         ([], "not JSON")):
        path.write_text("\n".join(bad) + "\n")
        with pytest.raises(RSError, match=message):
            Trace.load(path)


def test_the_event_limit_stops_a_streamed_run_where_it_stops_in_memory(
        tmp_path: Path) -> None:
    src = "port b\nPing = DELAY[1] :; OUT[b, 1]\n"
    path = tmp_path / "t.jsonl"
    full = run(src, "Ping", max_events=500)
    with mock.patch("robotschemas.kernel._recording.FLUSH_SLOTS", 64):
        streamed = run(src, "Ping", max_events=500, trace_to=path)
    quiet = run(src, "Ping", max_events=500, trace=False)
    assert full.reason.startswith("event limit") and full.status == "running"
    _same_run(full, streamed)
    _same_run(full, quiet)
    assert Trace.load(path).events() == full.trace.events()


def test_a_quiet_trace_cannot_be_checked_nor_drawn(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    r = run(RELAY, "Relay", inputs=["a=1@1"], trace=False)
    assert [e["kind"] for e in r.trace.events()] == ["input", "output", "stop"]
    with pytest.raises(RSError, match="recorded with the trace off"):
        conforms(RELAY, "Relay", r.trace)
    with pytest.raises(RSError, match="not with trace off"):
        run(RELAY, "Relay", trace=False, trace_to=tmp_path / "t.jsonl")
    plan = tmp_path / "r.rs"
    plan.write_text(RELAY)
    assert main(["run", str(plan), "Relay", "--trace", "off", "--timeline",
                 str(tmp_path / "t.svg")]) == 2
    assert "--timeline needs every event" in capsys.readouterr().err
    assert main(["run", str(plan), "Relay", "--input", "a=1@1", "--trace", "off",
                 "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["outputs"] == [{"port": "b", "value": 2, "time": 1.0}]
    assert data["events"] == 3 and not (tmp_path / "off").exists()


def test_an_unwritable_trace_is_one_clear_error(tmp_path: Path) -> None:
    with pytest.raises(RSError, match="cannot write"):
        run(RELAY, "Relay", trace_to=tmp_path / "no" / "t.jsonl")
