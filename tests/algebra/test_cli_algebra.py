"""rs equal, rs minimize, rs laws, rs simplify from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robotschemas.cli.main import main

PAPER = str(Path(__file__).resolve().parents[2] / "examples" / "paper.rs")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_equal_exit_codes_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "equal", PAPER, "Ran4_lhs", "Ran4_rhs", "--json")
    data = json.loads(out)
    assert code == 0 and data["equal"] is True and data["witness"] is None
    assert set(data) >= {"equal", "equivalence", "witness", "states", "complete"}
    code, out, _ = run(capsys, "equal", PAPER, "-e", "ABORT ; NULL", "-e", "ABORT", "--json")
    data = json.loads(out)
    assert code == 1 and data["equal"] is False and data["witness"] == ["ok"]
    code, out, _ = run(capsys, "equal", PAPER, "-e", "ABORT ; NULL", "-e", "ABORT",
                       "--ignore-status")
    assert code == 0


def test_equal_text_explains_the_witness(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "equal", PAPER, "-e", "INF # NULL", "-e", "INF ## NULL ## INF")
    assert code == 1
    assert "NOT strongly bisimilar" in out and "distinguishing trace" in out


def test_equal_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "equal", PAPER, "Ran4_lhs")
    assert code == 2 and "exactly two" in err
    code, _, err = run(capsys, "equal", PAPER, "Nope", "Ran4_lhs")
    assert code == 2 and "not defined" in err


def test_equal_algebraic(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "equal", PAPER, "-e", "(A, NULL)", "-e", "A : NULL",
                       "--algebraic")
    assert code == 0 and "equal: both sides rewrite to A" in out


def test_minimize_from_file_and_aut(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                    ) -> None:
    aut = tmp_path / "r.aut"
    code, out, _ = run(capsys, "minimize", PAPER, "Relay15", "--json", "--aut", str(aut))
    data = json.loads(out)
    assert code == 0 and data["states"] == 18 and data["blocks"] <= data["states"]
    assert aut.read_text().startswith("des (")
    code, out, _ = run(capsys, "minimize", str(aut), "--json")
    again = json.loads(out)
    assert code == 0 and again["blocks"] == data["blocks"]  # minimal already


@pytest.mark.parametrize(("equiv", "methods"), [
    ("strong", ["signature", "hopcroft", "paige-tarjan", "kanellakis-smolka", "naive"]),
    ("branching", ["signature", "groote-wijs", "groote-vaandrager", "naive"]),
])
def test_minimize_methods_agree(equiv: str, methods: list[str],
                                capsys: pytest.CaptureFixture[str]) -> None:
    got = set()
    for method in methods:
        code, out, _ = run(capsys, "minimize", PAPER, "Relay15", "--equiv", equiv,
                           "--method", method, "--json")
        assert code == 0, method
        data = json.loads(out)
        got.add((data["blocks"], data["minimized_states"], data["minimized_transitions"]))
    assert len(got) == 1


def test_minimize_rejects_a_method_of_another_equivalence(
        capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "minimize", PAPER, "Relay15", "--method", "groote-wijs")
    assert code == 2 and "--method for strong must be one of" in err


def test_laws_json_for_one_law(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "laws", "--only", "net-comm", "--tier", "quick", "--limit",
                       "6", "--json")
    data = json.loads(out)
    assert code == 0 and data["laws"][0]["law"] == "net-comm"
    assert data["laws"][0]["results"]["strong"]["verdict"] == "equal"
    code, _, err = run(capsys, "laws", "--only", "nope")
    assert code == 2 and "known laws" in err


def test_simplify_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "simplify", PAPER, "-e", "(B, (A, NULL))", "--json")
    data = json.loads(out)
    assert code == 0 and data["normal_form"] == "(A, B)"
    assert next(s["law"] for s in data["steps"]) == "net-identity"


def test_laws_say_each_verdict_as_it_comes_and_the_settings(
        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "laws", "--only", "net-comm", "seq-comm-;", "--tier",
                         "quick", "--limit", "4", "--jobs", "2")
    assert code == 0
    lines = err.splitlines()
    assert lines[0] == ("rs laws: checking 2 laws (tier quick, strong/branching/trace, timed, "
                        "at most 4 instances per tier, 3000 states per side, 60 CPU s per law) "
                        "in 2 processes")
    assert sorted(line.split("] ")[1].split(":")[0] for line in lines[1:]) == [
        "net-comm", "seq-comm-;"]
    # 2 laws in 2 processes: after the first, one law is left, at most one budget
    assert any("left at this rate, at most 60 CPU s per process)" in line
               for line in lines[1:]) and lines[-1].startswith("  [2/2] ")
    assert "net-comm" in out and out.rstrip().endswith("or docs/laws.md)")
    assert "strong: 2 claims agree with the semantics, 0 disagree" in out


def test_laws_interrupted_prints_what_was_decided(
        capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    from robotschemas.algebra import runner
    from robotschemas.algebra.laws import find_law

    real = runner.check_laws

    def stopped(laws, settings, **kw):  # type: ignore[no-untyped-def]
        done = real(laws[:1], settings)
        raise runner.Interrupted(done)

    monkeypatch.setattr(runner, "check_laws", stopped)
    code, out, err = run(capsys, "laws", "--only", "net-comm", "eq28", "--tier", "quick",
                         "--limit", "3")
    assert code == 130
    assert "net-comm" in out and "eq28" not in out
    assert err.rstrip().endswith("rs: interrupted after 1 of 2 laws (the table shows those)")
    assert find_law("eq28")


def test_algebraic_equal_says_not_decided_with_exit_3(
        capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "equal", PAPER, "-e", "A ; B", "-e", "B ; A", "--algebraic")
    assert code == 3 and "not decided by the algebra" in out


def test_simplify_orders_commutative_operands(capsys: pytest.CaptureFixture[str]) -> None:
    forms = []
    for term in ("INF # (B ; A)", "(B ; A) # INF"):
        code, out, _ = run(capsys, "simplify", PAPER, "-e", term, "--json")
        assert code == 0
        forms.append(json.loads(out)["normal_form"])
    assert forms == ["B ; A", "B ; A"]
