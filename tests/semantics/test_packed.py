"""The packed explorer (``semantics/packed.py``) against the plain one it stands for.

Both explore the same compiled term: the packed one stores states as integers and
caches the moves of each component, the plain one (``explore(..., packed=False)``)
stores the nested states of ``successors`` as they are.  They must give the same LTS,
state numbers included: the same labels, statuses and transitions, the same state
descriptions, the same bounds reached and the same run-time problems.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotschemas.loader import resolve_target
from robotschemas.semantics import packed
from robotschemas.semantics.compile import Compiler
from robotschemas.semantics.explore import Exploration, explore
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program, parse_term
from robotschemas.syntax.printer import format_term

PORTS = "port a, b, x, y\n"


def _both(program: str, term: A.Term | str, timed: bool, **options: object
          ) -> tuple[Exploration, Exploration]:
    out = []
    for use_packed in (True, False):
        model, t = resolve_target(parse_program(program, "t.rs"), None,
                                  term if isinstance(term, str) else format_term(term))
        compiler = Compiler(model)
        out.append(explore(compiler.term(t), model, timed=timed, compiler=compiler,
                           packed=use_packed, **options))  # type: ignore[arg-type]
    return out[0], out[1]


def assert_same(a: Exploration, b: Exploration) -> None:
    assert a.lts.labels == b.lts.labels
    for name in ("status", "src", "lab", "dst"):
        assert np.array_equal(getattr(a.lts, name), getattr(b.lts, name)), name
    assert (a.complete, a.reason, a.frontier) == (b.complete, b.reason, b.frontier)
    assert a.problems == b.problems
    assert len(a.states) == len(b.states)
    assert [a.describe(s) for s in range(len(a.states))] == [
        b.describe(s) for s in range(len(b.states))]


def _composition() -> st.SearchStrategy[str]:
    """A concurrent composition at the top (the packed layout of its own) of two or
    three generated terms, as RS text."""
    part = closed_terms(max_leaves=3, ins=("a", "b"), outs=("x", "y"))
    shapes = st.sampled_from(["({0}, {1})", "({0}, {1}, {2})", "[{0}, {1}]", "{0} ## {1}",
                              "{0} # {1}", "({0}) ; ({1}, {2})"])
    return st.builds(lambda shape, ts: shape.format(*(f"({format_term(t)})" for t in ts)),
                     shapes, st.lists(part, min_size=3, max_size=3))


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(_composition(), st.booleans())
def test_packed_states_give_the_same_lts(text: str, timed: bool) -> None:
    a, b = _both(PORTS, parse_term_text(text), timed, max_states=400)
    assert_same(a, b)


@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(closed_terms(max_leaves=5, ins=("a", "b"), outs=("x", "y")), st.booleans())
def test_packed_states_give_the_same_lts_on_any_term(term: A.Term, timed: bool) -> None:
    a, b = _both(PORTS, term, timed, max_states=400)
    assert_same(a, b)


def parse_term_text(text: str) -> str:
    parse_term(text)  # the generated text is RS
    return text


@pytest.mark.parametrize(("program", "term", "timed"), [
    # a relay pipeline in an assemblage: the benchmark's first family
    ("port x0, x1, x2\nRelay(a)(b) = IN[a]<v> :; OUT[b, v]\n",
     "[Relay(x0)(x1) as r0, Relay(x1)(x2) as r1] expose { r0.x0 as x0, r1.x2 as x2 }",
     False),
    # the alarm clock: components end, are killed, and time passes
    ("port button, ring0, ring1\nRing()(r) = OUT[r, 1] ; INF\n",
     "IN[button]<b> # (DELAY[2] :; ((Ring()(ring0), Ring()(ring1)) # DELAY[3]))", True),
    # a network in which one part ends: the rest stands for the whole
    ("port a, x\n", "(IN[a]<v> :; OUT[x, v], DELAY[2])", True),
    # EXISTS and Definition 7 sharing: the composition's moves are not its parts' alone
    ("port a, x\nA = IN[a]<v> ; OUT[x, 1]\n", "(A ; EXISTS[A]<s>, A ; NULL)", False),
    # a live-instance bound and a state bound reached
    ("port a, x\nR = IN[a]<v> : (R, OUT[x, v])\n", "(R, NULL ; R)", False),
])
def test_packed_states_on_chosen_plans(program: str, term: str, timed: bool) -> None:
    a, b = _both(program, term, timed, max_states=3_000, max_live=6)
    assert_same(a, b)
    assert a.lts.num_states > 3


def test_more_values_than_a_field_holds_fall_back_to_plain_states(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # with 2-bit slot fields only 3 values fit (0 is the empty slot): a domain of 6 does
    # not, and the explorer starts again with the plain states (the same LTS)
    monkeypatch.setattr(packed, "VALUE_BITS", 2)
    for term in ("IN[a]<v> : OUT[x, v]", "(IN[a]<v> :; OUT[x, v], NULL ; IN[b]<w>)"):
        a, b = _both("port a: 0..5, b, x: 0..5\n", term, False, max_states=3_000)
        assert_same(a, b)
        assert a.lts.num_states > 6


def test_few_values_fit_the_narrow_fields(monkeypatch: pytest.MonkeyPatch) -> None:
    # the same plans with 3 values: no fallback needed, and the same LTS
    monkeypatch.setattr(packed, "VALUE_BITS", 2)
    for term in ("IN[a]<v> : OUT[x, v]", "(IN[a]<v> :; OUT[x, v], NULL ; IN[b]<w>)"):
        a, b = _both("port a: 0..2, b: 0..1, x: 0..2\n", term, False, max_states=3_000)
        assert_same(a, b)
