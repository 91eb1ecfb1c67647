"""Patterns: matching and substitution (algebra/patterns.py)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.algebra.laws import LAWS, METAVARIABLES
from robotschemas.algebra.patterns import match, positions, replace_at, substitute
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_term
from robotschemas.syntax.printer import format_term


def test_match_binds_metavariables_consistently() -> None:
    s = match(parse_term("A : (B, A)"), parse_term("X : (Y, X)"))
    assert s is not None and format_term(s["A"]) == "X" and format_term(s["B"]) == "Y"
    # the same variable must match the same term twice
    assert match(parse_term("A : (B, A)"), parse_term("X : (Y, Z)")) is None


def test_match_respects_operators_and_shapes() -> None:
    assert match(parse_term("A ; B"), parse_term("X : Y")) is None
    assert match(parse_term("(A, B)"), parse_term("(X, Y, Z)")) is None
    assert match(parse_term("A ## INF"), parse_term("X ## INF")) is not None
    assert match(parse_term("A ## INF"), parse_term("X ## NULL")) is None


@settings(max_examples=60, deadline=None)
@given(closed_terms(max_leaves=4), closed_terms(max_leaves=4), st.sampled_from(LAWS))
def test_substitute_then_match_gives_the_substitution_back(t1: A.Term, t2: A.Term,
                                                          law: object) -> None:
    pattern = parse_term(law.lhs)  # type: ignore[attr-defined]
    names = sorted({s.name for s in A.subterms(pattern)
                    if isinstance(s, A.Instance) and s.name in METAVARIABLES and not s.args
                    and not s.results})
    subst = dict(zip(names, (t1, t2, t1), strict=False))
    term = substitute(pattern, subst)
    found = match(pattern, term)
    assert found is not None
    assert substitute(pattern, found) == term


@settings(max_examples=40, deadline=None)
@given(closed_terms(max_leaves=5))
def test_replace_at_every_position_round_trips(t: A.Term) -> None:
    for at, sub in positions(t):
        assert replace_at(t, at, sub) == t
