"""Operator precedence and associativity match the table of docs/language.md section 6.

| level | operator | associativity |
|---|---|---|
| 2 | ``#`` | left |
| 3 | ``##`` | right |
| 4 | ``;`` | right |
| 5 | ``:`` ``::`` ``:;`` | right |

Checked on the paper's own equations (from ``examples/paper.rs``) and on generated
operator chains against an independent precedence-climbing reader of the table.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program, parse_term
from robotschemas.syntax.printer import format_term, term_level

ROOT = Path(__file__).resolve().parents[2]
LEVEL = {"#": 2, "##": 3, ";": 4, ":": 5, "::": 5, ":;": 5}
LEFT = {"#"}


def shape(t: A.Term) -> str:
    """The tree fully parenthesised, leaves by their printed text."""
    if isinstance(t, A.Compose):
        return f"({shape(t.left)} {t.op} {shape(t.right)})"
    return format_term(t)


def paper() -> dict[str, A.Term]:
    src = (ROOT / "examples" / "paper.rs").read_text(encoding="utf-8")
    return {s.head.name: s.body for s in parse_program(src).statements
            if isinstance(s, A.Definition)}


def test_the_printer_uses_the_spec_levels() -> None:
    for op, level in LEVEL.items():
        assert term_level(A.Compose(op, A.Instance("P"), A.Instance("Q"))) == level
    assert term_level(A.Instance("P")) > max(LEVEL.values())


def test_spec_example() -> None:
    assert shape(parse_term("A ## B ; C : D")) == "(A ## (B ; (C : D)))"


@pytest.mark.parametrize(("src", "tree"), [
    ("A # B # C", "((A # B) # C)"),
    ("A ## B ## C", "(A ## (B ## C))"),
    ("A ; B ; C", "(A ; (B ; C))"),
    ("A : B : C", "(A : (B : C))"),
    ("A :: B :: C", "(A :: (B :: C))"),
    ("A :; B :; C", "(A :; (B :; C))"),
    ("A : B :: C :; D", "(A : (B :: (C :; D)))"),
    ("A :; B : C", "(A :; (B : C))"),
])
def test_associativity(src: str, tree: str) -> None:
    assert shape(parse_term(src)) == tree


@pytest.mark.parametrize("loose", LEVEL)
@pytest.mark.parametrize("tight", LEVEL)
def test_every_pair_of_levels(loose: str, tight: str) -> None:
    if LEVEL[loose] >= LEVEL[tight]:
        return
    assert shape(parse_term(f"P {loose} Q {tight} R")) == f"(P {loose} (Q {tight} R))"
    assert shape(parse_term(f"P {tight} Q {loose} R")) == f"((P {tight} Q) {loose} R)"


def test_parentheses_override_precedence() -> None:
    assert shape(parse_term("(A ## B) ; C")) == "((A ## B) ; C)"
    assert shape(parse_term("A # (B # C)")) == "(A # (B # C))"
    assert shape(parse_term("(A : B) :: C")) == "((A : B) :: C)"


# ------------------------------------------------------------- the paper's equations

def test_equation_23_sequence_of_preconditions() -> None:
    eqs = paper()
    # Robot[rs]<r> : DoY[r] ; Robot[rs]<r> : DoX[r]
    assert shape(eqs["Eq23_lhs"]) == \
        "((Robot[rs]<r> : DoY[r]) ; (Robot[rs]<r> : DoX[r]))"
    assert shape(eqs["Eq23_rhs"]) == "(Robot[rs]<r> : (DoY[r] ; DoX[r]))"


def test_equations_24_and_25_button_and_light() -> None:
    eqs = paper()
    assert shape(eqs["Machine24"]) == "(Button<t> : (DELAY[t] ## Light))"
    # (25) Button<t> : DELAY[t] ## Button<t> : Light
    assert shape(eqs["Machine25"]) == "((Button<t> : DELAY[t]) ## (Button<t> : Light))"


def test_equation_29_bidirectional_is_left_associative() -> None:
    plan = paper()["Plan29"]  # (GT # T) # IT
    assert shape(plan) == "((GT # T) # IT)"
    assert plan == parse_term("GT # T # IT")
    assert format_term(plan) == "GT # T # IT"


def test_equation_30_sleeper_radio() -> None:
    # (Button # Dial<v>) : ((Radio # DELAY[v] # Button) ; Sleeper30)
    assert shape(paper()["Sleeper30"]) == \
        "((Button # Dial<v>) : (((Radio # DELAY[v]) # Button) ; Sleeper30))"


def test_equation_37_repeater() -> None:
    # Button # (DELAY[t1] :; (Ring # DELAY[t2]))
    rep = paper()["Repeater37"]
    assert shape(rep) == "(Button # (DELAY[t1] :; (Ring # DELAY[t2])))"
    assert rep == parse_term("Button # DELAY[t1] :; (Ring # DELAY[t2])")


def test_equations_13_and_14_unidirectional_is_right_associative() -> None:
    eqs = paper()
    assert shape(eqs["Plan13"]) == "(GT ## T)"
    assert shape(eqs["Plan14"]) == "(IT ## (GT ## T))"
    assert eqs["Plan14"] == parse_term("IT ## GT ## T")


def test_defining_equations_28_32_34() -> None:
    eqs = paper()
    assert shape(eqs["Eq28_rhs"]) == "(A ## (B ## A))"
    rhs32 = eqs["Eq32_rhs"]
    assert isinstance(rhs32, A.Compose) and rhs32.op == ":"
    assert isinstance(rhs32.right, A.Network)
    assert shape(rhs32.right.components[1]) == "(A :: B)"
    assert shape(eqs["Eq34_rhs"]) == "(A : (B ; (A :; B)))"


# ------------------------------------------------------------------ generated chains

def climb(leaves: list[str], ops: list[str]) -> str:
    """Precedence climbing from the table of docs/language.md (not from the grammar)."""
    pos = 0

    def parse(min_level: int) -> str:
        nonlocal pos
        left = leaves[pos]
        while pos < len(ops) and LEVEL[ops[pos]] >= min_level:
            op = ops[pos]
            pos += 1
            right = parse(LEVEL[op] + 1 if op in LEFT else LEVEL[op])
            left = f"({left} {op} {right})"
        return left

    result = parse(0)
    assert pos == len(ops)
    return result


@given(st.lists(st.sampled_from(sorted(LEVEL)), min_size=1, max_size=8))
def test_generated_chains_follow_the_table(ops: list[str]) -> None:
    leaves = [f"P{i}" for i in range(len(ops) + 1)]
    text = leaves[0] + "".join(f" {op} {leaf}" for op, leaf in zip(ops, leaves[1:],
                                                                   strict=True))
    assert shape(parse_term(text)) == climb(leaves, ops)


@given(st.lists(st.sampled_from(sorted(LEVEL)), min_size=1, max_size=8))
def test_printing_a_chain_keeps_its_shape(ops: list[str]) -> None:
    leaves = [f"P{i}" for i in range(len(ops) + 1)]
    text = leaves[0] + "".join(f" {op} {leaf}" for op, leaf in zip(ops, leaves[1:],
                                                                   strict=True))
    t = parse_term(text)
    assert format_term(t) == text  # canonical text of a chain needs no parentheses
