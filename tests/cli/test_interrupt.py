"""Ctrl-C (SIGINT to a real ``rs`` process): the command stops with exit code 130 and
one line on stderr, and says or writes what it had: ``rs run`` its report and its
``--trace``/``--timeline`` files of the run so far, ``rs analyze`` and ``rs conform``
their partial (inconclusive) answers.  Every process is bounded in time and killed if
it outlives the test."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from robotschemas.kernel import Trace, run

PLAN = """\
port a, b
schema Busy
schema Sleepy
Big = DELAY[1] :: RAN
R = (RAN ; OUT[b, 1]) :: R
"""

SCHEMAS = """\
import time
from robotschemas.kernel import schema

@schema("Busy")
async def busy(ctx):
    while True:  # polls, never ends
        await ctx.sleep(0.001)

@schema("Sleepy")
async def sleepy(ctx):
    time.sleep(60)  # blocks the whole process
"""

RS = Path(sys.executable).with_name("rs")


def _start(args: list[str], cwd: Path) -> subprocess.Popen[str]:
    # SIGINT restored to its default, so that the child's Python turns it into
    # KeyboardInterrupt even when the tests run where SIGINT is ignored (a background job)
    return subprocess.Popen([str(RS), *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _interrupt(proc: subprocess.Popen[str], after: float = 0.0) -> tuple[int, str, str]:
    try:
        time.sleep(after)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        return proc.returncode, out, err
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


@pytest.mark.parametrize("schema", ["Busy", "Sleepy"])
def test_an_interrupted_run_writes_what_happened_so_far(here: Path, schema: str) -> None:
    (here / "s.py").write_text(SCHEMAS)
    proc = _start(["run", "p.rs", schema, "--schemas", "s.py", "--realtime", "--log",
                   "--trace", "t.json", "--timeline", "t.svg"], here)
    assert proc.stdout is not None
    first = proc.stdout.readline()  # the run has begun: its first event is logged
    assert first.endswith(f"{schema} (#1) starts\n"), first
    code, out, err = _interrupt(proc, 0.5)
    assert (code, err) == (130, "rs: interrupted\n")
    report = [line for line in out.splitlines() if not line.startswith("t=")]
    assert report[0].startswith(f"{schema}: interrupted at t=")
    assert report[1:] == ["  stopped: interrupted by the user (Ctrl-C)",
                          "  wrote trace t.json", "  wrote timeline t.svg"]
    data = Trace.load(here / "t.json").to_json()  # the file is JSON lines
    assert (data["status"], data["reason"]) == ("interrupted",
                                                "interrupted by the user (Ctrl-C)")
    kinds = [e["kind"] for e in data["events"]]
    assert kinds[0] == "create" and kinds[-1] == "stop"
    assert (here / "t.svg").read_text().lstrip().startswith("<?xml")


def test_an_interrupted_analysis_says_what_it_explored(here: Path) -> None:
    proc = _start(["analyze", "p.rs", "Big", "--max-states", "10000000"], here)
    code, out, err = _interrupt(proc, 5.0)  # exploring Big takes far longer than that
    assert (code, err) == (130, "rs: interrupted\n")
    lines = out.splitlines()
    assert lines[0].startswith("Big: ") and lines[0].endswith(
        " (INCOMPLETE: interrupted (Ctrl-C))")
    assert lines[1:] == [f"  {q}inconclusive" for q in (
        "can succeed:    ", "can abort:      ", "can get stuck:  ", "can idle:       ",
        "must terminate: ")]


def test_an_interrupted_conform_says_how_far_it_checked(here: Path) -> None:
    r = run(PLAN, "R", until=40, max_events=30_000)
    r.trace.save(here / "r.json")
    proc = _start(["conform", "p.rs", "R", "r.json"], here)
    code, out, err = _interrupt(proc, 5.0)  # checking takes far longer than that
    assert (code, err) == (130, "rs: interrupted\n")
    assert out.startswith("r.json: inconclusive: interrupted (Ctrl-C): ")
    assert out.endswith(" labels checked, all possible so far\n")
