"""Formula text, parsing and evaluation."""

from __future__ import annotations

import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings

from robotschemas.equivalence import FormulaSyntaxError, parse_formula, satisfied
from robotschemas.equivalence.formula import render
from robotschemas.semantics.lts import LTS, OK

TEXTS = [
    "true",
    "false",
    "ok & not abort",
    "<a>(<b>true & not <c>ok)",
    "(not ok)<<a>>ended",
    "<<tau>>running",
    '<"x > 1">ok',
    "not (running)<<b>>(abort & <<a>>true)",
]


@pytest.mark.parametrize("text", TEXTS)
def test_render_parse_round_trip(text: str) -> None:
    assert render(parse_formula(text)) == text


@pytest.mark.parametrize("text", ["", "<a", "(ok", "ok &", "foo", "<>ok", "ok ok", '<"a>ok'])
def test_syntax_errors(text: str) -> None:
    with pytest.raises(FormulaSyntaxError):
        parse_formula(text)


def test_until_semantics() -> None:
    # 0 -tau-> 1 -tau-> 2 -a-> 3(ok);  1 is ok? no: 1 running, guard "not <b>true"
    lts = LTS.from_edges(
        5, [(0, "tau", 1), (1, "tau", 2), (2, "a", 3), (1, "b", 4)], status=[0, 0, 0, OK, 0]
    )
    assert satisfied(parse_formula("<<a>>ok"), lts).tolist() == [True, True, True, False, False]
    guarded = parse_formula("(not <b>true)<<a>>ok")
    assert satisfied(guarded, lts).tolist() == [False, False, True, False, False]
    # <<tau>> may stay put
    assert satisfied(parse_formula("<<tau>>ok"), lts).tolist() == [False, False, False, True, False]


@settings(max_examples=60, deadline=None)
@given(ltss())
def test_weak_diamond_by_brute_force(lts: LTS) -> None:
    sat = satisfied(parse_formula("<<a>>true"), lts)
    succ = lts.successors()
    a, tau = lts.label_id("a"), lts.label_id("tau")
    for s in range(lts.num_states):
        seen, todo = {s}, [s]
        while todo:
            for lab, t in succ[todo.pop()]:
                if lab == tau and t not in seen:
                    seen.add(t)
                    todo.append(t)
        want = any(lab == a for x in seen for lab, _ in succ[x])
        assert bool(sat[s]) == want
