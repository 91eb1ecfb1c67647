"""``rs analyze`` and ``rs lts`` tell stuck states (waiting on ports or instances that
nothing will provide) from idle ones (alive, waiting on nothing but time)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.loader import explore_term
from robotschemas.semantics.analysis import split_quiet, stuck_states

PLAN = "port a, b, c\nIdle = IN[a]<v> ; INF\nDead = [OUT[c, 0] ; OUT[c, 1]]\n" \
       "Both = [OUT[c, 0] ; OUT[c, 1]] # INF\n"


@pytest.fixture
def plan(tmp_path: Path) -> Path:
    f = tmp_path / "q.rs"
    f.write_text(PLAN)
    return f


def test_analyze_says_idle_for_inf(plan: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(plan), "Idle"]) == 0
    assert capsys.readouterr().out == (
        "Idle: 6 states, 10 transitions (complete)\n"
        "  can succeed:    no\n"
        "  can abort:      no\n"
        "  can get stuck:  no\n"
        "  can idle:       yes  (2 idle states: alive, waiting on nothing but time)\n"
        "  must terminate: no\n"
        "  shortest way to idle: a?0, tau, a?0\n"
        "    idle in: INF | a=0\n")


def test_analyze_says_stuck_for_a_deadlock(plan: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(plan), "Dead"]) == 0
    assert capsys.readouterr().out == (
        "Dead: 2 states, 2 transitions (complete)\n"
        "  can succeed:    no\n"
        "  can abort:      no\n"
        "  can get stuck:  yes  (1 stuck state: waiting on ports or instances that nothing "
        "will provide)\n"
        "  can idle:       no\n"
        "  must terminate: no\n"
        "  shortest way to get stuck: tau\n"
        "    stuck in: [OUT[c, 1]]{0}\n")


def test_a_wait_beside_inf_is_still_stuck(plan: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(plan), "Both", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["can_get_stuck"], data["can_idle"], data["must_terminate"]) == (
        True, False, False)
    assert (data["stuck_states"], data["idle_states"]) == (1, 0)
    assert data["stuck_trace"] == ["tau"] and data["idle_trace"] is None


def test_analyze_json_counts_idle_states(plan: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(plan), "Idle", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["can_get_stuck"], data["can_idle"]) == (False, True)
    assert (data["stuck_states"], data["idle_states"]) == (0, 2)
    assert data["stuck_trace"] is None and data["idle_trace"] == ["a?0", "tau", "a?0"]


def test_lts_counts_and_draws_both(plan: Path, tmp_path: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["lts", str(plan), "Idle", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["stuck_states"], data["idle_states"]) == (0, 2)
    dot = tmp_path / "i.dot"
    assert main(["lts", str(plan), "Idle", "--dot", str(dot)]) == 0
    assert "ended ok: 0, ended abort: 0, stuck: 0, idle: 2" in capsys.readouterr().out
    text = dot.read_text()
    assert text.count("\\nidle\"") == 2 and "\\nstuck\"" not in text
    dead = tmp_path / "d.dot"
    assert main(["lts", str(plan), "Dead", "--dot", str(dead)]) == 0
    text = dead.read_text()
    assert text.count("shape=octagon") == 1 and text.count("\\nstuck\"") == 1
    assert "\\nidle\"" not in text


@pytest.mark.parametrize(("term", "stuck", "idle"), [
    ("INF", 0, 1),
    ("DELAY[1] ; INF", 0, 1),
    ("[IN[c]<v>]", 1, 0),
    ("[INF, IN[c]<v>]", 1, 0),
    ("[OUT[c, 0] ; OUT[c, 1]]", 1, 0),
    ("[IN[c]<v> ; INF] # INF", 1, 0),
])
def test_split_quiet_on_hand_cases(term: str, stuck: int, idle: int) -> None:
    e = explore_term("port c", term, timed=True)
    found_stuck, found_idle = split_quiet(e, stuck_states(e.lts, e.frontier))
    assert (len(found_stuck), len(found_idle)) == (stuck, idle)
