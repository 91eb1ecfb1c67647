"""The rewriter (algebra/rewrite.py): normal forms, proofs, and soundness of each step."""

from __future__ import annotations

from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotschemas.algebra import verified
from robotschemas.algebra.rewrite import RULES, normalize, unused_rules
from robotschemas.equivalence import compare
from robotschemas.errors import RSError
from robotschemas.loader import explore_term
from robotschemas.strategies import closed_terms
from robotschemas.syntax import ast as A
from robotschemas.syntax.parser import parse_program, parse_term
from robotschemas.syntax.printer import format_term

PROGRAM = "port a, b, x, y\nschema P\nschema Q\nschema R\n"


def test_rules_use_only_laws_that_hold_under_strong_bisimilarity() -> None:
    unused = {r.law for r, _ in unused_rules()}
    for rule in RULES:
        assert (verified.STRONG.get(rule.law) == "equal") == (rule.law not in unused)
    # laws the checker refuted are listed, not used
    assert "seq-identity-right-;" in unused


def test_simplify_drops_identities_and_sorts_networks() -> None:
    prog = parse_program(PROGRAM)
    r = normalize(parse_term("(Q, (P, NULL)) : NULL"), prog)
    assert format_term(r.term) == "(P, Q)"
    laws = [s.law for s in r.steps]
    assert "seq-identity-right-:" in laws and "net-identity" in laws
    assert all(s.checked for s in r.steps)
    text = r.proof()
    assert text.splitlines()[0].strip() == "(Q, (P, NULL)) : NULL"
    assert "by net-identity" in text


def test_normal_form_is_a_fixpoint() -> None:
    prog = parse_program(PROGRAM)
    once = normalize(parse_term("((P ; Q) ; R, NULL)"), prog)
    twice = normalize(once.term, prog)
    assert twice.steps == [] and twice.term == once.term


def _lts(text: str):  # type: ignore[no-untyped-def]
    try:
        exp = explore_term(PROGRAM, text, max_states=4_000, max_transitions=80_000)
    except RSError:
        return None
    return exp.lts if exp.complete else None


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(closed_terms(max_leaves=5, ins=("a",), outs=("x", "y")))
def test_every_rewrite_step_preserves_strong_bisimilarity(t: A.Term) -> None:
    # the rewriter checks each step itself; here every step is checked again,
    # independently, on a fresh exploration of the whole term before and after it
    prog = parse_program(PROGRAM)
    r = normalize(t, prog, max_steps=12, max_states=4_000)
    before = format_term(t)
    for s in r.steps:
        a, b = _lts(before), _lts(s.term)
        if a is not None and b is not None:
            assert compare(a, b, "strong").equal, (s.law, before, s.term)
        before = s.term


def _shares(text: str) -> bool:
    """Whether Definition 7 identifies two subterms of the term (a sharing scope)."""
    from robotschemas.loader import resolve_target
    from robotschemas.semantics.compile import Compiler

    model, term = resolve_target(parse_program(PROGRAM), None, text)
    compiler = Compiler(model)
    compiler.term(term)
    return compiler.lowering.scope_count > 0


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(closed_terms(max_leaves=5, ins=("a",), outs=("x", "y"), networks=False))
def test_unchecked_rules_are_sound_where_nothing_is_shared(t: A.Term) -> None:
    # without the semantic guard (check=False) the verified laws alone must not change a
    # term's meaning, as long as Definition 7 identifies nothing: sharing makes identity
    # context-sensitive (e.g. `(INF : X, Y # INF)` shares INF, and rewriting `Y # INF` to
    # `Y` changes the whole), which is why the rewriter checks every step by default
    prog = parse_program(PROGRAM)
    r = normalize(t, prog, check=False, max_steps=12)
    before = format_term(t)
    for s in r.steps:
        if not (_shares(before) or _shares(s.term)):
            a, b = _lts(before), _lts(s.term)
            if a is not None and b is not None:
                assert compare(a, b, "strong").equal, (s.law, before, s.term)
        before = s.term


def test_the_guard_refuses_a_rewrite_that_sharing_makes_wrong() -> None:
    prog = parse_program(PROGRAM)
    t = parse_term("(INF : OUT[x, 0], DELAY[1], OUT[y, 0] # INF)")
    unchecked = normalize(t, prog, check=False)
    assert any(s.law == "bi-identity" for s in unchecked.steps)
    checked = normalize(t, prog)
    assert not any(s.law == "bi-identity" for s in checked.steps)
    assert any("bi-identity" in note for note in checked.skipped)


def test_commutative_operators_simplify_alike_in_either_order() -> None:
    prog = parse_program(PROGRAM + "schema Timeout[t]\n")
    for left, right, want in [
        ("INF # Timeout[10]", "Timeout[10] # INF", "Timeout[10]"),
        ("Q # P", "P # Q", "P # Q"),
        ("[Q, P]", "[P, Q]", "[P, Q]"),
        ("(R # P) # Q", "Q # (P # R)", "P # (Q # R)"),
        ("Q # (P # Q)", "P # Q", "P # Q"),
    ]:
        a, b = normalize(parse_term(left), prog), normalize(parse_term(right), prog)
        assert format_term(a.term) == format_term(b.term) == want, (left, right)
        assert all(s.checked for s in a.steps + b.steps)
    steps = normalize(parse_term("INF # Timeout[10]"), prog).steps
    assert [s.law for s in steps] == ["bi-comm", "bi-identity"]
    assert "swapped so that bi-identity applies" in steps[0].description


@settings(max_examples=25, deadline=None)
@given(st.lists(st.sampled_from(["P", "Q", "R", "INF", "OUT[a, 1]"]), min_size=2, max_size=4),
       st.randoms(use_true_random=False))
def test_a_hash_chain_has_one_normal_form_whatever_the_order(
        operands: list[str], rnd: Any) -> None:
    prog = parse_program(PROGRAM)
    shuffled = list(operands)
    rnd.shuffle(shuffled)
    a = normalize(parse_term(" # ".join(operands)), prog)
    b = normalize(parse_term(" # ".join(shuffled)), prog)
    assert format_term(a.term) == format_term(b.term)
