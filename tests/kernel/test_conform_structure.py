"""``rs conform`` checks what does not depend on the schemas' code: values within
port domains, creations, kills and ends as the plan's structure allows, the program's
hash; and it says what it took on trust (the insides of Python schemas)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from robotschemas.cli.main import main
from robotschemas.kernel import Trace, run
from robotschemas.kernel.conform import conforms

from .helpers import plan_folder

PLAN = """\
port q: 0..1
port x
schema Make()(q)
schema Idle
P = Make ; Idle
K = DELAY[2] # (OUT[x, 1] ; INF)
"""

SCHEMAS = """\
from robotschemas.kernel import schema

@schema("Make()(q)")
async def make(ctx):
    await ctx.sleep(1)
    await ctx.write("q", 1)

@schema("Idle")
async def idle(ctx):
    await ctx.sleep(1)
"""


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    return plan_folder(tmp_path, monkeypatch, PLAN, SCHEMAS)


def _recorded(here: Path, name: str, capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    assert main(["run", "p.rs", name, "--schemas", "p.py", "--trace", "t.json"]) == 0
    capsys.readouterr()
    # the file is JSON lines; edited and saved as one object, the other form
    data: dict[str, Any] = Trace.load(here / "t.json").to_json()
    return data


def _conform(here: Path, data: dict[str, Any], capsys: pytest.CaptureFixture[str],
             name: str = "P") -> tuple[int, str]:
    (here / "edited.json").write_text(json.dumps(data))
    code = main(["conform", "p.rs", name, "edited.json"])
    return code, capsys.readouterr().out


def test_a_genuine_run_conforms_and_says_what_it_trusted(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = _recorded(here, "P", capsys)
    code, out = _conform(here, data, capsys)
    assert code == 0
    assert out == ("edited.json: conforms: the run is a behaviour of the semantics (3 labels, "
                   "2 ticks)\n"
                   "  taken on trust: the insides of the Python schemas Idle, Make (when they "
                   "read, write, log and end, and which values of their domains they write)\n")
    assert main(["conform", "p.rs", "P", "edited.json", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["trusted"] == ["Idle", "Make"]


def test_a_value_outside_the_domain_does_not_conform(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = _recorded(here, "P", capsys)
    for e in data["events"]:
        if e["kind"] == "write":  # the internal write of Make, not the output
            e["value"] = 2
    code, out = _conform(here, data, capsys)
    assert code == 1
    assert out.splitlines()[0] == ("edited.json: does NOT conform: event 3 (write at t=1) "
                                   "breaks the plan's structure: Make (#2) wrote 2 to port q, "
                                   "outside its domain {0, 1}")


def test_deleted_creation_events_do_not_conform(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = _recorded(here, "P", capsys)
    data["events"] = [e for e in data["events"] if not (e["kind"] == "create" and e["id"] == 3)]
    code, out = _conform(here, data, capsys)
    assert code == 1
    assert out.splitlines()[0] == ("edited.json: does NOT conform: event 6 (end at t=2) breaks "
                                   "the plan's structure: an end of instance 3, which was never "
                                   "created")


def test_a_creation_in_an_ended_instance_does_not_conform(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = _recorded(here, "P", capsys)
    for e in data["events"]:
        if e["kind"] == "create" and e["id"] == 3:
            e["parent"] = 2  # Make, ended just before
    code, out = _conform(here, data, capsys)
    assert code == 1
    assert "Idle (#3) is created in instance 2, which has ended" in out


def test_a_kill_must_end_its_victims_at_once(here: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    data = _recorded(here, "K", capsys)
    kill = next(i for i, e in enumerate(data["events"]) if e["kind"] == "kill")
    victim = next(e for e in data["events"][kill:] if e["kind"] == "end"
                  and e["cause"] == "killed")
    victim["t"] = data["events"][-1]["t"] = data["events"][-2]["t"] = 3.0
    code, out = _conform(here, data, capsys, "K")
    assert code == 1
    assert "breaks the plan's structure: the kill at t=2 did not end #4 at once" in out


def test_a_delay_ends_when_its_time_is_up(here: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    r = run(PLAN, term="DELAY[2] ; OUT[x, 1]")
    data = json.loads(json.dumps(r.trace.to_json()))
    assert conforms(PLAN, None, Trace.from_json(data), term="DELAY[2] ; OUT[x, 1]").conforms
    for e in data["events"]:
        if e["kind"] == "create" and e["name"] == "DELAY":
            e["label"] = "DELAY[3]"  # ends by itself at t=2, after 2 units, not 3
    c = conforms(PLAN, None, Trace.from_json(data), term="DELAY[2] ; OUT[x, 1]")
    assert c.conforms is False
    assert c.message.endswith("DELAY[3] (#1) created at t=0 ends by itself at t=2, not at "
                              "t=3 (tick 3 after its creation)")


def test_an_older_program_is_a_failure_unless_allowed(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _recorded(here, "P", capsys)
    (here / "p.rs").write_text(PLAN.replace("port x\n", "port x, y\n"))
    assert main(["conform", "p.rs", "P", "t.json", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert (data["conforms"], data["changed"]) == (False, True)
    assert main(["conform", "p.rs", "P", "t.json", "--allow-changed"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("t.json: conforms")
    assert captured.err == ("rs: warning: p.rs has changed since the trace was recorded (its "
                            "SHA-256 differs from the trace's source_sha256)\n")


def test_a_delay_created_between_ticks_ends_at_a_tick() -> None:
    src = "port a, y\n"
    term = "IN[a]<v> : DELAY[1]"
    r = run(src, term=term, inputs=["a=1@1.5"])
    ends = [e["t"] for e in r.trace.events() if e["kind"] == "end" and e["id"] == 2]
    assert ends == [2.0]  # created at 1.5: the first tick after it is at 2
    assert conforms(src, None, r.trace, term=term).conforms
