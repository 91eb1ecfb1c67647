"""``rs run`` and ``rs conform``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.kernel import Trace
from robotschemas.kernel.demo import examples_dir

ROBOTS = examples_dir()


@pytest.fixture
def plan(tmp_path: Path) -> Path:
    f = tmp_path / "p.rs"
    f.write_text("port a, b\nRelay = IN[a]<v> : OUT[b, v]\nT = DELAY[2] ; ABORT\n"
                 "W = IN[a]<v> ; INF\n")
    return f


def test_run_json(plan: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(plan), "Relay", "--input", "a=1@2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "ok" and data["time"] == 2.0 and data["bindings"] == {}
    assert data["outputs"] == [{"port": "b", "value": 1, "time": 2.0}]
    assert isinstance(data["events"], int) and data["events"] > 5


def test_run_text_exit_codes_and_stuck_report(plan: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(plan), "T"]) == 1
    assert "T: abort at t=2" in capsys.readouterr().out
    assert main(["run", str(plan), "W"]) == 1
    out = capsys.readouterr().out
    assert "stuck" in out and "IN[a]<v> (#2) waits for a value on port a" in out
    assert main(["run", str(plan), "-e", "DELAY[9]", "--until", "3"]) == 0
    assert "running at t=3" in capsys.readouterr().out


def test_run_trace_timeline_and_conform(plan: Path, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    trace, pic = tmp_path / "t.json", tmp_path / "t.png"
    assert main(["run", str(plan), "Relay", "--input", "a=1@3", "--trace", str(trace),
                 "--timeline", str(pic)]) == 0
    assert pic.read_bytes()[:4] == b"\x89PNG"
    capsys.readouterr()
    assert main(["conform", str(plan), "Relay", str(trace)]) == 0
    out, err = capsys.readouterr()
    assert "conforms" in out and "changed" not in err
    changed = tmp_path / "changed.rs"
    changed.write_text(plan.read_text() + "// edited\n")
    assert main(["conform", str(changed), "Relay", str(trace)]) == 0
    assert "has changed since the trace was recorded" in capsys.readouterr().err
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    assert lines[0]["layout"] == "lines" and lines[-1]["result"]["status"] == "ok"
    data = Trace.load(trace).to_json()  # edited and saved as one object, the other form
    for e in data["events"]:
        if e["kind"] == "output":
            e["value"] = 0
    trace.write_text(json.dumps(data))
    assert main(["conform", str(plan), "Relay", str(trace), "--json"]) == 1
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["conforms"] is False and verdict["label"] == "b!0"


def test_run_examples_with_their_schemas(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(ROBOTS / "machine.rs"), "Machine24", "--schemas",
                 str(ROBOTS / "machine.py")]) == 0
    assert "Machine24: ok at t=8" in capsys.readouterr().out


def test_errors_are_one_line_or_source_diagnostics(plan: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(plan), "Nope"]) == 2
    assert capsys.readouterr().err.startswith("rs: error: 'Nope' is not defined")
    assert main(["run", str(plan), "Relay", "--input", "b=1"]) == 2
    assert "'b' is an output" in capsys.readouterr().err
    assert main(["run", str(plan), "Relay", "--schemas", str(tmp_path / "no.py")]) == 2
    assert "no such file" in capsys.readouterr().err
    src = tmp_path / "s.rs"
    src.write_text("schema Light\nT = Light ; NULL\n")
    assert main(["run", str(src), "T"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{src}:1:8: error: schema 'Light' is declared but implemented "
                          "nowhere") and "^" in err
    assert main(["conform", str(plan), "Relay", str(tmp_path / "none.json")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_realtime_run(plan: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(plan), "-e", "DELAY[3] ; OUT[b, 1]", "--realtime",
                 "--time-scale", "0.02", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    # in real time the end comes at 3 units or later: how much later depends on the
    # machine's load (60 ms of wall time here), so the bound above is loose
    assert data["status"] == "ok" and 3.0 - 1e-6 <= data["time"] < 6.0


def test_conform_json_when_the_end_does_not_match(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    # a run that ended ok with its output unread: the kernel's environment reads every
    # output, so as a kernel trace it does not conform; --json says so (the label of
    # a failure at the end is null)
    src = tmp_path / "one.rs"
    src.write_text("port b\nOne = OUT[b, 1]\n")
    trace = {"format": "robotschemas-trace", "version": 1, "definition": "One",
             "status": "ok", "time": 0,
             "events": [{"kind": "stop", "t": 0, "status": "ok", "reason": ""}]}
    (tmp_path / "t.json").write_text(json.dumps(trace))
    assert main(["conform", str(src), "One", str(tmp_path / "t.json"), "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["conforms"] is False and out["failed_at"] == 0 and out["label"] is None
    # the same run as a counterexample of rs verify: the semantics' environment may
    # leave the output unread
    trace["counterexample"] = {"property": "P", "kind": "finite", "prefix": ["tau"],
                               "cycle": [], "loop_start": None, "steps": []}
    (tmp_path / "c.json").write_text(json.dumps(trace))
    assert main(["conform", str(src), "One", str(tmp_path / "c.json")]) == 0
