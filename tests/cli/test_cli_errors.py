"""Bad input on the command line: every number checked where it is parsed, errors in
``-e`` text quoting that text, "did you mean" for plan names, ``--trace`` labels that
cannot occur; each a clear message and exit code 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotschemas.cli.main import main

Capture = pytest.CaptureFixture[str]
PLAN = "port go, out\nschema A\nRelay = IN[go]<v> : OUT[out, v]\n"


def fails(argv: list[str], capsys: Capture) -> str:
    """Run ``rs argv``; it must exit 2 with one message and no traceback."""
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and "Traceback" not in err and "internal error" not in err
    return err


# ------------------------------------------------------------------------ numbers

@pytest.mark.parametrize(("flag", "message"), [
    ("go=2@inf", "bad input 'go=2@inf': the time must be a finite number, not 'inf'"),
    ("go=2@1e400", "bad input 'go=2@1e400': the time must be a finite number, not '1e400'"),
    ("go=2@nan", "bad input 'go=2@nan': the time must be a finite number, not 'nan'"),
    ("go=2@-1", "bad input 'go=2@-1': the time must not be negative"),
    ("go=1e999@1", "bad input 'go=1e999@1': '1e999' is not a value (the number 1e999 is too "
                   "large (a number must be below about 1.8e308))"),
    ("go=1e308*10@1", "bad input 'go=1e308*10@1': number too large"),
])
def test_input_times_and_values_are_checked(here: Path, capsys: Capture, flag: str,
                                            message: str) -> None:
    assert fails(["run", "p.rs", "Relay", "--input", flag], capsys) == \
        f"rs: error: {message}\n"


@pytest.mark.parametrize(("argv", "message"), [
    (["run", "p.rs", "Relay", "--until", "nan"],
     "argument --until: expected a finite number, got 'nan' (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--until", "inf"],
     "argument --until: expected a finite number, got 'inf' (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--until", "-2"],
     "argument --until: must not be negative, got -2 (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--time-scale", "0"],
     "argument --time-scale: must be positive, got 0 (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--ran-mean", "1e999"],
     "argument --ran-mean: expected a finite number, got '1e999' (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--max-events", "0"],
     "argument --max-events: must be at least 1, got 0 (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--max-events", "1e3"],
     "argument --max-events: expected a whole number, got '1e3' (try 'rs run --help')"),
    (["run", "p.rs", "Relay", "--seed", "9" * 30],
     "argument --seed: must be between -9223372036854775807 and 9223372036854775807 "
     "(try 'rs run --help')"),
    (["analyze", "p.rs", "Relay", "--max-states", "99999999999999999999"],
     "argument --max-states: must be at most 9223372036854775807, got 99999999999999999999 "
     "(try 'rs analyze --help')"),
    (["conform", "p.rs", "Relay", "t.json", "--max-states", "-1"],
     "argument --max-states: must be at least 1, got -1 (try 'rs conform --help')"),
    (["laws", "--budget", "nan"],
     "argument --budget: expected a finite number, got 'nan' (try 'rs laws --help')"),
    (["laws", "--limit", "0"],
     "argument --limit: must be at least 1, got 0 (try 'rs laws --help')"),
    (["laws", "--max-states", "many"],
     "argument --max-states: expected a whole number, got 'many' (try 'rs laws --help')"),
])
def test_every_numeric_option_is_checked(here: Path, capsys: Capture, argv: list[str],
                                         message: str) -> None:
    assert fails(argv, capsys) == f"rs: error: {message}\n"


def test_good_numbers_still_run(here: Path, capsys: Capture) -> None:
    assert main(["run", "p.rs", "Relay", "--input", "go=1@2.5", "--until", "1e3",
                 "--max-events", "1_000", "--seed", "-3"]) == 0
    assert capsys.readouterr().out.startswith("Relay: ok at t=2.5 (seed -3")


# --------------------------------------------------------------- -e and names

@pytest.mark.parametrize("cmd", [
    ["run", "p.rs"], ["analyze", "p.rs"], ["lts", "p.rs"], ["simplify", "p.rs"],
    ["minimize", "p.rs"], ["equal", "p.rs", "Relay"], ["equal", "p.rs", "Relay",
                                                        "--algebraic"],
])
def test_an_error_in_e_quotes_the_e_text(here: Path, capsys: Capture,
                                         cmd: list[str]) -> None:
    assert fails([*cmd, "-e", "A ; Foo[1]"], capsys) == (
        "<-e>:1:5: error: undefined schema or definition 'Foo'\n"
        "    A ; Foo[1]\n"
        "        ^~~~~~\n")


def test_a_syntax_error_in_e_is_located_in_the_e_text(here: Path, capsys: Capture) -> None:
    assert fails(["analyze", "p.rs", "-e", "Relay ;; A"], capsys) == (
        "<-e>:1:8: error: unexpected ';'; expected one of '(', '[', a name\n"
        "    Relay ;; A\n"
        "           ^\n")
    assert fails(["run", "p.rs", "-e", "Relay ;; A"], capsys).startswith(
        "<-e>:1:8: error: unexpected ';'")


def test_a_wrong_plan_name_gets_did_you_mean(here: Path, capsys: Capture) -> None:
    assert fails(["analyze", "p.rs", "Realy"], capsys) == (
        "rs: error: 'Realy' is not defined in this file; did you mean 'Relay'? "
        "(definitions: Relay)\n")
    assert fails(["run", "p.rs", "Zzz"], capsys) == (
        "rs: error: 'Zzz' is not defined in this file (definitions: Relay)\n")


# -------------------------------------------------------------------- --trace

@pytest.mark.parametrize(("trace", "fault"), [
    ("go=1", "'go=1' cannot occur: a label is p?v (input), q!v (output), c.v (connection) "
             "or tick"),
    ("foo.1", "'foo.1' cannot occur: 'foo' is no visible connection of this plan"),
    ("go?1, foo!1", "'foo!1' cannot occur: 'foo' is no output port of this plan"),
    ("go?7", "'go?7' cannot occur: 7 is not in the domain of input go (0, 1): the "
             "environment writes only values of it"),
    ("out?1", "'out?1' cannot occur: out is an output port: the environment reads it as "
              "out!v"),
    ("go!1", "'go!1' cannot occur: go is an input port: the environment writes it as go?v"),
])
def test_a_trace_label_that_cannot_occur_is_an_error(here: Path, capsys: Capture,
                                                     trace: str, fault: str) -> None:
    assert fails(["analyze", "p.rs", "Relay", "--trace", trace], capsys) == (
        f"rs: error: --trace: {fault} (inputs: go; outputs: out; connections: none)\n")


def test_labels_that_can_occur_are_answered(here: Path, capsys: Capture) -> None:
    assert main(["analyze", "p.rs", "Relay", "--trace", "go?1, out!1"]) == 0
    assert "trace go?1, out!1: possible" in capsys.readouterr().out
    assert main(["analyze", "p.rs", "Relay", "--trace", "go?1, out!0"]) == 0
    assert "trace go?1, out!0: impossible" in capsys.readouterr().out
    (here / "n.rs").write_text("port x\nN = (OUT[x, 1], IN[x]<v>) ; [OUT[y, 1], IN[y]<w>]\n",
                               encoding="utf-8")
    assert main(["analyze", "n.rs", "N", "--trace", "x.1"]) == 0
    assert "trace x.1: possible" in capsys.readouterr().out
    # the assemblage hides y: its transfer is no label
    assert fails(["analyze", "n.rs", "N", "--trace", "y.1"], capsys) == (
        "rs: error: --trace: 'y.1' cannot occur: 'y' is no visible connection of this plan "
        "(inputs: none; outputs: none; connections: x)\n")
    assert fails(["analyze", "n.rs", "N", "--untimed", "--trace", "tick"], capsys).endswith(
        "'tick' cannot occur: the untimed semantics has no tick (inputs: none; outputs: "
        "none; connections: x)\n")
