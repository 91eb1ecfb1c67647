"""A run says why it ended: the instance, operator, time and message that decided its
status; notes and errors named by their instance; ``--log``; tasks left running; the
event bound kept exactly."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.kernel import Trace, run

from .helpers import plan_folder

PLAN = """\
schema Locate[obj]
schema Grasp[i]
Timeout[t] = DELAY[t] ; ABORT
PickPlace[obj, n] = Locate[obj] : Grasp[n]
"""

SCHEMAS = """\
import asyncio
from robotschemas.kernel import Abort, schema

@schema("Locate[obj]")
async def locate(ctx, obj):
    ctx.log(f"looking for {obj}")
    await ctx.sleep(1.5)
    if obj == "ball":
        raise Abort(f"no {obj} in view")

@schema("Grasp[i]")
async def grasp(ctx, i):
    await ctx.sleep(1)
    if i == 1:
        raise RuntimeError("jammed")
    if i == 2:
        asyncio.get_running_loop().create_task(asyncio.sleep(100), name="watchdog")
"""


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    return plan_folder(tmp_path, monkeypatch, PLAN, SCHEMAS)


def _run(term: str, *more: str) -> list[str]:
    return ["run", "p.rs", "-e", term, "--schemas", "p.py", *more]


def test_an_abort_names_the_instance_its_message_and_the_operators(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run('PickPlace["ball", 0] # Timeout[10]')) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "the term: abort at t=1.5 (seed 0, virtual time, 12 events)"
    assert out[1] == ('  why: Locate["ball"] (schema Locate, instance 2) ended abort at '
                      "t=1.5: no ball in view; that ended ':', then PickPlace[\"ball\", 0] "
                      "(schema PickPlace, instance 1), then '#'")
    assert out[2:] == [
        '  note from Locate["ball"] (schema Locate, instance 2) at t=0: looking for ball',
        '  note from Locate["ball"] (schema Locate, instance 2) at t=1.5: abort: no ball '
        "in view"]


def test_the_json_reason_and_cause_of_ok_and_abort_ends(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run('PickPlace["ball", 0] # Timeout[10]', "--json")) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["reason"].startswith('Locate["ball"] (schema Locate, instance 2) ended abort')
    assert data["cause"] == {
        "status": "abort",
        "by": {"id": 2, "label": 'Locate["ball"]', "schema": "Locate", "kind": "python",
               "message": "no ball in view", "time": 1.5, "status": "abort"},
        "path": [{"op": ":"},
                 {"id": 1, "label": 'PickPlace["ball", 0]', "schema": "PickPlace",
                  "kind": "defined"},
                 {"op": "#"}]}
    assert [n["message"] for n in data["notes"]] == ["looking for ball",
                                                     "abort: no ball in view"]
    # an ok end: the part that ended last decided it (here the timer of '#' loses)
    assert main(_run('PickPlace["cup", 0] # Timeout[10]', "--json")) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "ok"
    # (':' handed its place over to Grasp when Locate ended: a tail handover)
    assert data["reason"] == ("Grasp[0] (schema Grasp, instance 5) ended ok at t=2.5; that "
                              "ended PickPlace[\"cup\", 0] (schema PickPlace, instance 1), "
                              "then '#'")
    assert data["cause"]["by"]["time"] == 2.5


def test_the_timeout_decides_when_it_ends_first(here: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run('PickPlace["cup", 0] # Timeout[1]', "--json")) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["reason"] == ("ABORT (#5) ended abort at t=1; that ended ';', then "
                              "Timeout[1] (schema Timeout, instance 3), then '#'")


def test_an_error_names_the_schema_and_the_instance(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run("Grasp[1] # Timeout[10]")) == 1
    out = capsys.readouterr().out.splitlines()
    assert out[1] == ("  why: Grasp[1] (schema Grasp, instance 1) ended abort at t=1: "
                      "RuntimeError: jammed; that ended '#'")
    assert out[2] == "  error in Grasp[1] (schema Grasp, instance 1) at t=1: RuntimeError: jammed"
    r = run(PLAN, term="Grasp[1]", schemas=str(here / "p.py"))
    assert r.errors[0]["text"] == "Grasp[1] (schema Grasp, instance 1): RuntimeError: jammed"
    assert r.errors[0]["who"] == {"id": 1, "label": "Grasp[1]", "schema": "Grasp",
                                  "kind": "python"}


def test_a_run_stopped_by_until_has_no_cause(here: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run("Grasp[0] ; INF", "--until", "3", "--json")) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["status"], data["reason"], data["cause"]) == ("running", "until", None)


def test_log_prints_every_event_with_kernel_and_wall_time(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run("Grasp[1] # Timeout[10]", "--log", "--trace", "t.json")) == 1
    out = capsys.readouterr().out.splitlines()
    events = Trace.load("t.json").events()
    logged = out[:len(events)]
    assert len(logged) == len(events)
    texts = [line.split(" s  ", 1)[1] for line in logged]
    assert texts[0] == "Grasp[1] (#1) starts"
    assert "error in Grasp[1] (#1): RuntimeError: jammed" in texts
    assert texts[-1].startswith("the run stops: abort (Grasp[1] (schema Grasp")
    for line, e in zip(logged, events, strict=True):
        assert line.startswith(f"t={e['t']:<8g} ")
        float(line[11:].split(" s  ", 1)[0])  # the wall time, in seconds
    assert out[len(events)].startswith("the term: abort at t=1")
    # with --json the log goes to stderr, and stdout stays JSON
    assert main(_run("Grasp[1]", "--log", "--json")) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["status"] == "abort"
    assert "the run stops: abort" in captured.err


def test_a_task_a_schema_left_running_is_named_in_a_warning(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(_run("Grasp[2]", "--json")) == 0
    captured = capsys.readouterr()
    assert captured.err == ("rs: warning: task watchdog (running sleep()), started by "
                            "Grasp[2] (schema Grasp, instance 1) was still running when "
                            "the run ended (a task a schema started and did not wait for); "
                            "it was cancelled\n")
    data = json.loads(captured.out)
    assert data["stray_tasks"] == ["task watchdog (running sleep()), started by Grasp[2] "
                                   "(schema Grasp, instance 1)"]
    assert data["left_behind"] == []


def test_a_schema_that_ignores_cancellation_is_named_in_a_warning(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (here / "s.py").write_text(
        "import asyncio, contextlib\nfrom robotschemas.kernel import schema\n"
        "@schema('Grasp[i]')\nasync def grasp(ctx, i):\n    while True:\n"
        "        with contextlib.suppress(asyncio.CancelledError):\n"
        "            await asyncio.sleep(0.05)\n")
    assert main(["run", "p.rs", "-e", "Grasp[3] # DELAY[1]", "--schemas", "s.py"]) == 0
    err = capsys.readouterr().err
    assert err == ("rs: warning: Grasp[3] (schema Grasp, instance 1) ignored its "
                   "cancellation and was still running after the run ended; it was left "
                   "behind\n")


def test_notes_and_errors_are_on_the_timeline(here: Path) -> None:
    from robotschemas.viz.timeline import timeline_rows

    r = run(PLAN, term='PickPlace["ball", 0]', schemas=str(here / "p.py"))
    notes = [(b.label, b.notes) for row in timeline_rows(r.trace) for b in row.bars
             if b.notes]
    assert notes == [('Locate["ball"]', [(0.0, "looking for ball"),
                                         (1.5, "abort: no ball in view")])]
    r = run(PLAN, term="Grasp[1]", schemas=str(here / "p.py"))
    notes = [b.notes for row in timeline_rows(r.trace) for b in row.bars if b.notes]
    assert notes == [[(1.0, "error: RuntimeError: jammed")]]
    assert main(_run('PickPlace["ball", 0]', "--timeline", "t.svg")) == 1
    svg = (here / "t.svg").read_text()
    assert "no ball in view" in svg and "why: Locate" in svg


LOOP = "port x\nL = OUT[x, 1] :: L\n"


@pytest.mark.parametrize("bound", [1, 2, 7, 1000, 20_000])
def test_max_events_stops_at_exactly_the_bound(bound: int) -> None:
    r = run(LOOP, "L", max_events=bound)
    assert (r.status, r.events, len(r.trace)) == ("running", bound, bound)
    assert r.reason == (f"event limit: {bound} event" + ("s" if bound > 1 else ""))
    assert r.trace.events()[-1]["kind"] == "stop"
    assert len(r.outputs) == sum(e["kind"] == "output" for e in r.trace.events())


def test_max_events_on_the_command_line(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    plan = tmp_path / "loop.rs"
    plan.write_text(LOOP)
    assert main(["run", str(plan), "L", "--max-events", "1000", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert (data["events"], data["reason"]) == (1000, "event limit: 1000 events")


def test_a_run_within_the_bound_is_not_cut() -> None:
    r = run("port x\n", term="OUT[x, 1] ; OUT[x, 2]", max_events=100)
    assert r.status == "ok" and r.events < 100 and r.cause is not None
    bound = r.events
    again = run("port x\n", term="OUT[x, 1] ; OUT[x, 2]", max_events=bound)
    assert (again.status, again.events) == ("ok", bound)
    cut = run("port x\n", term="OUT[x, 1] ; OUT[x, 2]", max_events=bound - 1)
    assert (cut.status, cut.events, cut.cause) == ("running", bound - 1, None)
