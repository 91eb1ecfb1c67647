"""``--timeout SECONDS`` of ``rs analyze``, ``rs lts`` and ``rs conform``: past it the
answer is inconclusive, with what was explored or checked."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.kernel import run

PLAN = "port b\nBig = DELAY[1] :: RAN\nR = (RAN ; OUT[b, 1]) :: R\n"


def test_analyze_stops_at_its_timeout(here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    began = time.monotonic()
    assert main(["analyze", "p.rs", "Big", "--max-states", "10000000", "--timeout",
                 "0.5"]) == 0
    assert time.monotonic() - began < 20
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert lines[0].endswith("(INCOMPLETE: the time bound (0.5 s) was reached)")
    assert all(line.endswith("inconclusive") for line in lines[1:])
    assert "exploration incomplete: the time bound (0.5 s) was reached" in captured.err
    assert main(["analyze", "p.rs", "Big", "--max-states", "10000000", "--timeout", "0.5",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["complete"], data["reason"]) == (False, "the time bound (0.5 s) was reached")
    assert data["states"] > 0 and data["must_terminate"] is None


def test_lts_stops_at_its_timeout(here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["lts", "p.rs", "Big", "--max-states", "10000000", "--timeout", "0.5",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["complete"], data["reason"]) == (False, "the time bound (0.5 s) was reached")


def test_a_timeout_that_is_not_reached_changes_nothing(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "p.rs", "-e", "OUT[b, 1]", "--timeout", "60", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["complete"], data["reason"], data["can_succeed"]) == (True, None, True)


def test_conform_stops_at_its_timeout(here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    r = run(PLAN, "R", until=10, max_events=5_000)
    r.trace.save(here / "r.json")
    assert main(["conform", "p.rs", "R", "r.json", "--timeout", "0.2"]) == 3
    out = capsys.readouterr().out
    assert out.startswith("r.json: inconclusive: the time bound (--timeout) was reached; ")
    assert out.endswith(" labels checked, all possible so far\n")


@pytest.mark.parametrize("command", ["analyze", "lts", "conform"])
def test_timeout_must_be_positive(here: Path, command: str,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    args = ["p.rs", "Big", "r.json"] if command == "conform" else ["p.rs", "Big"]
    assert main([command, *args, "--timeout", "0"]) == 2
    assert capsys.readouterr().err == ("rs: error: argument --timeout: must be positive, got "
                                       f"0 (try 'rs {command} --help')\n")
