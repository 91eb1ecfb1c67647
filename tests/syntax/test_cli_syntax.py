"""``rs check``, ``rs fmt``, ``rs defs``: output format, exit codes, no tracebacks."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotschemas.cli import syntax_cmds
from robotschemas.cli.main import main

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.rs"
Capture = pytest.CaptureFixture[str]


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def write(path: Path, text: str) -> str:
    path.write_text(text, encoding="utf-8")
    return path.name


# ------------------------------------------------------------------------ rs check

def test_check_clean(here: Path, capsys: Capture) -> None:
    name = write(here / "ok.rs", "schema A\nX = A ; A\nY = X\n")
    assert main(["check", name]) == 0
    out = capsys.readouterr()
    assert (out.out, out.err) == ("ok.rs: ok (2 definitions)\n", "")


def test_check_error_format(here: Path, capsys: Capture) -> None:
    name = write(here / "bad.rs", "schema Grasp\nX = Grsp ; Grasp\n")
    assert main(["check", name]) == 2
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err == ("bad.rs:2:5: error: undefined schema or definition 'Grsp'; did you "
                       "mean 'Grasp'?\n    X = Grsp ; Grasp\n        ^~~~\n")


def test_check_syntax_error_format(here: Path, capsys: Capture) -> None:
    name = write(here / "syn.rs", "schema A\nX = A ;; A\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err == (
        "syn.rs:2:8: error: unexpected ';'; expected one of '(', '[', a name\n"
        "    X = A ;; A\n           ^\n")


def test_check_warnings_do_not_fail(here: Path, capsys: Capture) -> None:
    name = write(here / "w.rs", "X[p] = IN[p]<v>\n")
    assert main(["check", name]) == 0
    out = capsys.readouterr()
    assert out.out == "w.rs: ok (1 definition, 1 warning)\n"
    assert out.err.startswith("w.rs:1:11: warning: 'p' names a port here")


def test_check_json_shape(here: Path, capsys: Capture) -> None:
    name = write(here / "j.rs", "schema A\nX = A ; Q\nY = A\n")
    assert main(["check", "--json", name]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data == {
        "ok": False,
        "diagnostics": [{"file": "j.rs", "line": 2, "col": 9, "severity": "error",
                         "message": "undefined schema or definition 'Q'"}],
        "definitions": ["X", "Y"],
    }


def test_check_json_clean_and_syntax_error(here: Path, capsys: Capture) -> None:
    assert main(["check", "--json", str(PAPER)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == ["ok", "diagnostics", "definitions"]
    assert data["ok"] is True and data["diagnostics"] == []
    assert len(data["definitions"]) == 42 and "Joint7" in data["definitions"]
    name = write(here / "s.rs", "X = (")
    assert main(["check", "--json", name]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data["ok"] is False and data["definitions"] == []
    assert [(d["line"], d["col"], d["severity"]) for d in data["diagnostics"]] == [
        (1, 6, "error")]


def test_check_stdin(monkeypatch: pytest.MonkeyPatch, capsys: Capture) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("X = Nope\n"))
    assert main(["check", "-"]) == 2
    assert capsys.readouterr().err.startswith("<stdin>:1:5: error: undefined schema")


@pytest.mark.parametrize(("setup", "message"), [
    (lambda d: None, "rs: error: cannot read nope.rs: no such file\n"),
    (lambda d: (d / "nope.rs").mkdir(), "rs: error: cannot read nope.rs: it is a directory\n"),
    (lambda d: (d / "nope.rs").write_bytes(b"\xff\xfe"),
     "nope.rs:1:1: error: not UTF-8 text (invalid start byte 0xff)\n    \ufffd\ufffd\n"
     "    ^\n"),
])
def test_unreadable_files(here: Path, capsys: Capture, setup: object, message: str) -> None:
    setup(here)  # type: ignore[operator]
    assert main(["check", "nope.rs"]) == 2
    assert capsys.readouterr().err == message


def test_usage_errors(capsys: Capture) -> None:
    assert main([]) == 2
    assert main(["check"]) == 2
    assert "rs: error:" in capsys.readouterr().err
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("rs ")


def test_internal_errors_exit_70_without_traceback(here: Path, capsys: Capture,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(program: object) -> None:
        raise ValueError("boom")

    monkeypatch.setattr(syntax_cmds, "check_program", broken)
    name = write(here / "x.rs", "schema A\n")
    assert main(["check", name]) == 70
    err = capsys.readouterr().err
    assert err.startswith("rs: internal error: ValueError: boom\n")
    assert "Traceback" not in err


def test_deep_nesting_is_reported_not_crashed(here: Path, capsys: Capture) -> None:
    name = write(here / "deep.rs", "schema A\nX = " + " ; ".join(["A"] * 3000) + "\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err.startswith(
        "deep.rs:2:1: error: the program is nested too deeply to check: 'X' nests 3,000 "
        "levels deep (write it as several definitions)\n    X = A ; A ; A")
    assert main(["fmt", name]) == 2
    assert capsys.readouterr().err == "rs: error: the input is nested too deeply to process\n"


def test_carets_stand_under_the_fault_on_lines_with_tabs(here: Path,
                                                         capsys: Capture) -> None:
    name = write(here / "tab.rs", "schema A\n\tT = A ;\tFoo\n")
    assert main(["check", name]) == 2
    # the column counts characters (a tab is one); the excerpt shows tabs as 4 spaces
    assert capsys.readouterr().err == (
        "tab.rs:2:10: error: undefined schema or definition 'Foo'\n"
        "        T = A ; Foo\n"
        "                ^~~\n")


def test_a_line_ending_with_an_operator_is_named(here: Path, capsys: Capture) -> None:
    name = write(here / "semi.rs", "schema A\nT = A ;\nU = A\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err == (
        "semi.rs:3:3: error: unexpected '=': the previous line ends with the operator ';', "
        "which continues its statement onto this line\n    U = A\n      ^\n")
    name = write(here / "far.rs", "schema A\nT = A ##\n\n// a comment\nU = A\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err.startswith(
        "far.rs:5:3: error: unexpected '=': line 2 ends with the operator '##', which "
        "continues its statement onto this line\n")
    # inside brackets the lines are joined anyway: the ordinary message
    name = write(here / "br.rs", "schema A\nT = (A ;\nU = A)\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err.startswith("br.rs:3:3: error: unexpected '='; expected")


def test_many_errors_print_the_first_hundred_and_a_count(here: Path,
                                                           capsys: Capture) -> None:
    name = write(here / "many.rs", "schema A\n" + "T = A\n" * 5000)
    assert main(["check", name]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 * 100 + 1
    assert err[0] == "many.rs:3:1: error: duplicate definition of 'T' (first defined at line 2)"
    assert err[-4] == ("many.rs:102:1: error: duplicate definition of 'T' (first defined at "
                       "line 2)")
    assert err[-1] == ("rs: 4899 more errors not shown (the first 100 are above; rs check "
                       "--json lists every one)")
    assert main(["check", "--json", name]) == 2
    assert len(json.loads(capsys.readouterr().out)["diagnostics"]) == 4999


def test_one_definition_is_singular(here: Path, capsys: Capture) -> None:
    assert main(["check", write(here / "one.rs", "T = NULL\n")]) == 0
    assert capsys.readouterr().out == "one.rs: ok (1 definition)\n"


# -------------------------------------------------------------------------- rs fmt

MESSY = "// plan\nschema  A\n\n\nX=(A,A)connect{A.x->A.y}   // net\nY = ( A ; A ) ## A\n"
CANON = "// plan\nschema A\n\nX = (A, A) connect { A.x -> A.y }  // net\nY = A ; A ## A\n"


def test_fmt_prints_canonically(here: Path, capsys: Capture) -> None:
    name = write(here / "m.rs", MESSY)
    assert main(["fmt", name]) == 0
    assert capsys.readouterr().out == CANON


def test_fmt_check(here: Path, capsys: Capture) -> None:
    assert main(["fmt", "--check", write(here / "m.rs", MESSY)]) == 1
    out = capsys.readouterr()
    assert (out.out, out.err) == ("", "m.rs: not in canonical form\n")
    assert main(["fmt", "--check", write(here / "c.rs", CANON)]) == 0
    assert capsys.readouterr() == ("", "")


def test_fmt_write_is_idempotent(here: Path, capsys: Capture) -> None:
    name = write(here / "m.rs", MESSY)
    assert main(["fmt", "--write", name]) == 0
    assert (here / name).read_text(encoding="utf-8") == CANON
    assert main(["fmt", "--check", name]) == 0


def test_fmt_syntax_error(here: Path, capsys: Capture) -> None:
    assert main(["fmt", write(here / "s.rs", "X = A ;\n")]) == 2
    assert capsys.readouterr().err.startswith("s.rs:1:8: error: unexpected end of input")


def test_fmt_of_the_paper_is_idempotent(capsys: Capture, here: Path) -> None:
    assert main(["fmt", str(PAPER)]) == 0
    once = capsys.readouterr().out
    name = write(here / "p.rs", once)
    assert main(["fmt", "--check", name]) == 0
    assert once.count("//") == PAPER.read_text(encoding="utf-8").count("//")


# ------------------------------------------------------------------------- rs defs

def test_defs_json(here: Path, capsys: Capture) -> None:
    name = write(here / "d.rs", "schema A(p)()\nschema B()(q)\nX[n] = A ; DELAY[n] ; B\n")
    assert main(["defs", "--json", name]) == 0
    assert json.loads(capsys.readouterr().out) == [{
        "name": "X", "kind": "defined", "params": ["n"], "ins": ["p"], "outs": ["q"],
        "results": [], "operators": [";", "DELAY"], "line": 3}]


def test_defs_table(capsys: Capture) -> None:
    assert main(["defs", str(PAPER)]) == 0
    out = capsys.readouterr().out
    assert "42 definitions" in out
    assert "Joint7" in out


def test_defs_lists_automata(here: Path, capsys: Capture) -> None:
    name = write(here / "a.rs", "port a\nautomaton C[k](a) <r> { initial s0 ok s1\n"
                 "s0 -> s1 : a?v, r := v\ns1 -> s1 : tick }\nT = C[1]<r> ; NULL\n")
    assert main(["defs", "--json", name]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows == [
        {"name": "C", "kind": "automaton", "params": ["k"], "ins": ["a"], "outs": [],
         "results": ["r"], "operators": [], "line": 2, "states": 2, "transitions": 2},
        {"name": "T", "kind": "defined", "params": [], "ins": ["a"], "outs": [],
         "results": [], "operators": [";", "NULL"], "line": 5}]
    assert main(["defs", name]) == 0
    out = capsys.readouterr().out
    assert "a.rs: 1 definition and 1 automaton" in out
    assert "automaton: 2 states, 2 transitions" in out


def test_defs_refuses_a_program_with_errors(here: Path, capsys: Capture) -> None:
    assert main(["defs", write(here / "e.rs", "X = Q\n")]) == 2
    assert "undefined schema or definition 'Q'" in capsys.readouterr().err


# ------------------------------------------------------------------ any input at all

@settings(max_examples=30, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=60))
def test_no_traceback_whatever_the_input(tmp_path: Path, text: str) -> None:
    path = tmp_path / "any.rs"
    path.write_text(text, encoding="utf-8")
    for cmd in (["check", str(path)], ["check", "--json", str(path)], ["fmt", str(path)]):
        err = io.StringIO()
        out = io.StringIO()
        old = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = out, err
        try:
            code = main(cmd)
        finally:
            sys.stdout, sys.stderr = old
        assert code in (0, 2), (cmd, err.getvalue())
        assert "Traceback" not in err.getvalue()
        assert "internal error" not in err.getvalue()


# -------------------------------------------------------------- a real subprocess

def run(*args: str) -> subprocess.CompletedProcess[str]:
    script = Path(sys.executable).with_name("rs")
    cmd = [str(script)] if script.exists() else [sys.executable, "-m", "robotschemas.cli.main"]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, timeout=120,
                          check=False)


def test_the_rs_command(tmp_path: Path) -> None:
    res = run("check", str(PAPER))
    assert (res.returncode, res.stderr) == (0, "")
    assert res.stdout.endswith(": ok (42 definitions)\n")
    bad = tmp_path / "bad.rs"
    bad.write_text("X = (A, \n", encoding="utf-8")
    res = run("check", str(bad))
    assert res.returncode == 2
    assert res.stderr.startswith(f"{bad}:1:")
    assert "Traceback" not in res.stderr


def test_python_dash_m(tmp_path: Path) -> None:
    res = subprocess.run([sys.executable, "-m", "robotschemas.cli.main", "fmt", "--check",
                          str(PAPER)], capture_output=True, text=True, timeout=120,
                         check=False)
    assert res.returncode in (0, 1)
    assert "Traceback" not in res.stderr


def test_caret_lines_count_only_newlines(here: Path, capsys: Capture) -> None:
    name = write(here / "ff.rs", "schema A // a\u2028b\fc\r\nX = Q\r\n")
    assert main(["check", name]) == 2
    assert capsys.readouterr().err == ("ff.rs:2:5: error: undefined schema or definition "
                                       "'Q'\n    X = Q\n        ^\n")
