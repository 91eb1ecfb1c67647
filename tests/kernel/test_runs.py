"""Whole runs: stuck detection, stopping, reproducibility, inputs, traces."""

from __future__ import annotations

import json

import pytest

from robotschemas.errors import RSError
from robotschemas.kernel import Trace, parse_input, run

from .helpers import AUTOMATA, events, go


def test_a_run_that_can_make_no_progress_is_stuck_and_says_who_waits() -> None:
    r = go("(IN[a]<v> : OUT[b, v], EXISTS[Light]<i>, [OUT[x, 1] ; OUT[x, 2]])",
           inputs=["a=1@2"])
    assert (r.status, r.time) == ("stuck", 2.0)
    waits = {w["name"]: w["waits_for"] for w in r.waiting}
    assert waits["EXISTS[Light]<i>"] == "an instance of Light in its scope"
    assert waits["OUT[x, 2]"].startswith("room on port x")
    assert r.trace.header["waiting"] == r.waiting


def test_an_input_that_can_never_be_written_is_part_of_being_stuck() -> None:
    r = go("IN[a]<v> ; INF", inputs=["a=1@1", "a=2@1", "a=3@1"])
    assert r.status == "stuck"
    env = [w["waits_for"] for w in r.waiting if w["name"] == "environment"]
    assert env == ["room on input a (to write 3)"]  # 1 taken, 2 in the slot, 3 waits


def test_until_stops_a_run_that_goes_on() -> None:
    r = go("Blink", until=7.5)
    assert (r.status, r.time, r.reason) == ("running", 7.5, "until")
    assert [o["time"] for o in r.outputs] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    assert events(r, "end")[-1]["status"] == "stopped"


def test_zero_time_livelock_is_stopped() -> None:
    src = "port x, y\nPing = IN[x]<v> :; OUT[y, v]\nPong = IN[y]<v> :; OUT[x, v]\n"
    r = run(src, term="(OUT[x, 1], Ping, Pong)", max_instant_steps=2000)
    assert r.status == "running" and r.reason.startswith("livelock")
    assert r.time == 0.0


def test_the_same_seed_gives_the_same_run() -> None:
    term = "(RAN : OUT[x, 1], RAN ; OUT[y, 0], (RAN :: DELAY[1]) # DELAY[9])"
    one = go(term, seed=3).trace.events()
    assert one == go(term, seed=3).trace.events()
    assert any(go(term, seed=s).trace.events() != one for s in range(4, 10))


def test_automaton_choices_follow_the_seed() -> None:
    src = AUTOMATA + "automaton Coin()(q) { initial s  ok e  s -> e : q!0  s -> e : q!1 }\n"
    values = {run(src, term="Coin", seed=s).outputs[0]["value"] for s in range(12)}
    assert values == {0, 1}


def test_parse_input() -> None:
    assert parse_input("s=-0.5@3") == ("s", -0.5, 3.0)
    assert parse_input("m=red", {"red": "red"}) == ("m", "red", 0.0)
    assert parse_input("m=cup") == ("m", "cup", 0.0)
    for bad in ("s", "=1@2", "s=1@x", "s=1@-2", "s=(@1"):
        with pytest.raises(RSError):
            parse_input(bad)


@pytest.mark.parametrize(("text", "message"), [
    ("s=1@inf", "bad input 's=1@inf': the time must be a finite number, not 'inf'"),
    ("s=1@-inf", "bad input 's=1@-inf': the time must be a finite number, not '-inf'"),
    ("s=1@1e400", "bad input 's=1@1e400': the time must be a finite number, not '1e400'"),
    ("s=1@nan", "bad input 's=1@nan': the time must be a finite number, not 'nan'"),
])
def test_parse_input_refuses_times_that_are_not_finite(text: str, message: str) -> None:
    with pytest.raises(RSError) as info:
        parse_input(text)
    assert str(info.value) == message


@pytest.mark.parametrize(("options", "message"), [
    ({"until": float("nan")}, "the stop time (until) must be a finite number, not nan"),
    ({"until": float("inf")}, "the stop time (until) must be a finite number, not inf"),
    ({"until": -1}, "the stop time (until) must be at least 0, not -1"),
    ({"time_scale": 0.0}, "the time scale must be positive, not 0"),
    ({"ran_mean": float("inf")}, "the mean delay of RAN must be a finite number, not inf"),
    ({"inputs": [("a", 1, float("inf"))]},
     "the time of input 'a' must be a finite number, not inf"),
    ({"inputs": [("a", float("nan"), 1.0)]},
     "input a=nan: the value must be a finite number"),
])
def test_run_refuses_numbers_that_are_not_finite(options: dict[str, object],
                                                 message: str) -> None:
    with pytest.raises(RSError) as info:
        run("port a", term="IN[a]<v>", **options)  # type: ignore[arg-type]
    assert str(info.value) == message


def test_inputs_must_be_top_level_inputs() -> None:
    with pytest.raises(RSError, match="'b' is an output"):
        go("IN[a]<v> : OUT[b, v]", inputs=["b=1"])
    with pytest.raises(RSError, match="'zz' is not a port"):
        go("IN[a]<v>", inputs=["zz=1"])


def test_scripted_inputs_respect_a_declared_domain() -> None:
    src = "port a: 0..1, b\nR = IN[a]<v> : OUT[b, v]\n"
    with pytest.raises(RSError, match="not in the domain of port 'a'"):
        run(src, "R", inputs=["a=5"])
    assert run(src, "R", inputs=["a=1"]).status == "ok"
    # a port declared without a domain takes any value in a run (analysis uses {0, 1})
    free = run("port a, b\nR = IN[a]<v> : OUT[b, v]\n", "R", inputs=["a=3.5"])
    assert free.status == "ok" and free.outputs[0]["value"] == 3.5


def test_the_trace_saves_and_loads(tmp_path) -> None:
    r = go("(IN[a]<v> : OUT[x, v], IN[x]<w>) ## DELAY[3]", inputs=["a=1@1"])
    path = tmp_path / "t.json"
    r.trace.save(path)
    data = json.loads(path.read_text())
    assert data["format"] == "robotschemas-trace" and data["status"] == "ok"
    kinds = {e["kind"] for e in data["events"]}
    assert {"create", "end", "read", "write", "transfer", "input", "stop"} <= kinds
    loaded = Trace.load(path)
    assert loaded.events() == r.trace.events()
    path.write_text("{}")
    with pytest.raises(RSError, match="not a robotschemas trace"):
        Trace.load(path)


def test_the_json_result_has_the_documented_keys() -> None:
    data = go("IN[a]<v> : OUT[b, v]", inputs=["a=1@2"]).to_json()
    assert {"status", "time", "bindings", "events", "outputs"} <= set(data)
    assert data["outputs"] == [{"port": "b", "value": 1, "time": 2.0}]
    assert isinstance(data["events"], int)


def test_a_definition_run_by_name_reports_its_declared_results() -> None:
    r = run("port a\nTrip <d> = IN[a]<d> ; DELAY[2]\n", "Trip", inputs=["a=1@1"])
    assert r.status == "ok" and r.time == 3.0
    assert r.bindings == {"d": 1}


def test_the_event_limit_stops_a_schema_that_streams_without_ending() -> None:
    from robotschemas.kernel import schema

    @schema("Chat()(x)")
    async def chat(ctx):  # type: ignore[no-untyped-def]
        i = 0
        while True:
            await ctx.write("x", i % 2)
            i += 1

    r = run("port x\nschema Chat()(x)\n", term="Chat", schemas=[chat], max_events=100)
    assert r.status == "running" and "event limit" in r.reason
    assert len(r.trace) < 120
