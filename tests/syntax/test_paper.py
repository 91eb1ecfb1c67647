"""``examples/paper.rs``: the paper's equations (5)-(37), transcribed and clean."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.syntax import ast as A
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program
from robotschemas.syntax.printer import format_program

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.rs"

#: (18) and (19) are built in as primitives (STOP, LOCATE) and the file shows their use;
#: (20) is the definition of equality itself ("A = B iff [[A]] = [[B]]"), which relates
#: no particular processes, so it has no transcription.
BUILT_IN = {18: "STOP", 19: "LOCATE"}
NOT_A_PROCESS_EQUATION = {20}
#: equations that relate two processes: written as EqN_lhs and EqN_rhs
RELATIONS = {23, 28, 32, 34}


def source() -> str:
    return PAPER.read_text(encoding="utf-8")


def marked() -> dict[int, list[str]]:
    """Equation number -> the lines from its ``// (N)`` marker to the next marker."""
    out: dict[int, list[str]] = {}
    current: list[int] = []
    for line in source().splitlines():
        if re.match(r"//\s*\(\d+\)", line):  # "// (18) ... and (19) ..." marks both
            current = [int(n) for n in re.findall(r"\((\d+)\)", line)]
            for n in current:
                out.setdefault(n, [])
        else:
            for n in current:
                out[n].append(line)
    return out


def test_rs_check_of_the_paper_is_clean(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(PAPER)]) == 0
    out = capsys.readouterr()
    assert out.err == ""
    assert out.out == f"{PAPER}: ok (42 definitions)\n"


@pytest.mark.parametrize("n", [n for n in range(5, 38) if n not in NOT_A_PROCESS_EQUATION])
def test_every_equation_is_transcribed(n: int) -> None:
    eqs = marked()
    assert n in eqs, f"no '// ({n})' marker in examples/paper.rs"
    if n in BUILT_IN:
        assert any(BUILT_IN[n] in ln for ln in eqs[n]), f"no use of {BUILT_IN[n]} after ({n})"
        return
    body = "\n".join(eqs[n])
    defs = [s for s in parse_program(body).statements if isinstance(s, A.Definition)]
    assert defs, f"equation ({n}) has no definition after its marker"


def test_built_in_equations_are_explained() -> None:
    text = source()
    assert "(18) STOP == NULL" in text
    assert "(19) LOCATE[m]<i> == EXISTS[m]<i>" in text


@pytest.mark.parametrize("n", sorted(RELATIONS))
def test_relations_have_both_sides(n: int) -> None:
    names = {s.head.name for s in parse_program(source()).statements
             if isinstance(s, A.Definition)}
    assert {f"Eq{n}_lhs", f"Eq{n}_rhs"} <= names


def test_the_paper_formats_to_an_equal_program_and_fmt_is_idempotent() -> None:
    prog = parse_program(source(), "paper.rs")
    text = format_program(prog)
    again = parse_program(text, "paper.rs")
    assert again == prog
    assert format_program(again) == text
    assert check_program(again).ok
    # every comment survives formatting
    assert [c.text for c in again.comments] == [c.text for c in prog.comments]
