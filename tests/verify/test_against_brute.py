"""The LTL checker against the brute-force evaluator of ``brute.py``, on generated small
LTSs and formulas (Hypothesis).

For every LTS and formula:

* a counterexample the checker gives is a run of the LTS (its steps are transitions,
  a finite one extended by any continuation) on which the brute-force evaluator finds
  the formula false;
* when the brute-force evaluator finds a violating lasso (of at most ``LENGTH``
  positions), the checker does not say the formula holds.

So the checker can neither report a violation that is not one nor miss one that a
short run shows; violations needing longer runs are checked by the first point only.
"""

from __future__ import annotations

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from robotschemas.errors import RSSyntaxError
from robotschemas.semantics.lts import LTS, RUNNING
from robotschemas.verify import formula as F
from robotschemas.verify.check import Property, check_ltl
from robotschemas.verify.parse import parse_ltl
from robotschemas.verify.space import explicit

from .brute import Evaluator, Run, runs
from .helpers import ltss

LENGTH = 6
ATOMS = ["a?0", "a?1", "a?_", "b!1", "b!_", "c.1", "c._", "tau", "tick", "any", "@ok",
         "@abort", "@end", "@stuck", "true", "false"]
DOMAIN = {"a": (0, 1), "b": (0, 1), "c": (0, 1)}


def _atom(text: str) -> F.Atom:
    kind = "state" if text.startswith("@") else "word" if text in (
        "tau", "tick", "any", "true", "false") else "label"
    return F.Atom(kind, text)


def formulas(variables: bool = False) -> st.SearchStrategy[F.Formula]:
    pool = [*ATOMS, "a?x", "b!x"] if variables else ATOMS
    leaf = st.sampled_from(pool).map(_atom)
    bound = st.one_of(st.none(), st.integers(0, 2))

    def extend(inner: st.SearchStrategy[F.Formula]) -> st.SearchStrategy[F.Formula]:
        unary = st.builds(F.Unary, st.sampled_from(["not", "next", "never"]), inner)
        timed = st.builds(F.Unary, st.sampled_from(["always", "eventually"]), inner, bound)
        binary = st.builds(F.Binary, st.sampled_from(
            ["and", "or", "->", "<->", "unless", "release"]), inner, inner)
        until = st.builds(F.Binary, st.just("until"), inner, inner, bound)
        pattern = st.builds(
            lambda name, a, b, scope, q, r: F.Pattern(
                name, (a,) if name in ("absence", "existence", "universality") else (a, b),
                None, F.Scope(scope, q, r if scope in ("between", "after_until") else None)
                if scope != "globally" else None),
            st.sampled_from(["absence", "existence", "universality", "precedence",
                             "response"]), inner, inner,
            st.sampled_from(["globally", "before", "after", "between", "after_until"]),
            leaf, leaf)
        return st.one_of(unary, timed, binary, until, pattern)

    return st.recursive(leaf, extend, max_leaves=6)


def check(lts: LTS, f: F.Formula) -> None:
    text = F.render(f)
    parsed = parse_ltl(text)  # the printer and the parser agree
    assert F.render(parsed) == text
    try:
        verdict = check_ltl(explicit(lts), Property(text, "", text), parsed,
                            lambda p: DOMAIN.get(p, (0, 1)), {})
    except RSSyntaxError as e:  # a variable first used under a temporal operator
        assume("first used under a temporal operator" not in e.message)
        raise
    brute = Evaluator(lts, {}, DOMAIN)
    violation = next((r for r in runs(lts, LENGTH) if not brute.holds(parsed, r)), None)
    if violation is not None:
        assert verdict.holds is False, (text, violation)
    if verdict.holds is False:
        cex = verdict.counterexample
        assert cex is not None
        run = _as_run(lts, cex)
        assert not brute.holds(parsed, run), (text, cex.prefix, cex.cycle)
    else:
        assert verdict.holds is True and verdict.complete


def _as_run(lts: LTS, cex: object) -> Run:
    """The checker's counterexample as a run; a finite one continued in some way."""
    steps = cex.steps  # type: ignore[attr-defined]
    succ = {(s, lts.labels[a], t) for s, a, t in
            zip(lts.src.tolist(), lts.lab.tolist(), lts.dst.tolist(), strict=True)}
    labels: list[str | None] = []
    states: list[int] = []
    for st_ in steps:
        if st_.label in ("ok", "abort", "stuck"):  # the step that stays at the end
            assert not lts.successors()[st_.src]
            labels.append(None)
        else:
            assert (st_.src, st_.label, st_.dst) in succ  # a transition of the LTS
            labels.append(st_.label)
        states.append(st_.src)
    if cex.loop_start is not None:  # type: ignore[attr-defined]
        return Run(tuple(states), tuple(labels), cex.loop_start)  # type: ignore[attr-defined]
    last = steps[-1].dst if steps else lts.initial
    tail = next(iter(runs(lts, LENGTH, last)))  # any continuation: all of them violate
    offset = len(states)
    return Run((*states, *tail.states), (*labels, *tail.labels), offset + tail.loop)


@settings(max_examples=300)
@given(ltss(), formulas())
def test_checker_agrees_with_brute_force(lts: LTS, f: F.Formula) -> None:
    check(lts, f)


@settings(max_examples=100)
@given(ltss(), formulas(variables=True))
def test_checker_agrees_with_brute_force_with_value_variables(lts: LTS, f: F.Formula) -> None:
    check(lts, f)


def test_brute_force_finds_the_textbook_cases() -> None:
    """The evaluator itself, on runs worked out by hand."""
    lts = LTS.from_edges(3, [(0, "a?1", 1), (1, "tick", 2), (2, "b!1", 2)],
                         status=[RUNNING, RUNNING, RUNNING])
    ev = Evaluator(lts, {}, DOMAIN)
    run = next(iter(runs(lts, 4)))
    assert run.states == (0, 1, 2) and run.labels == ("a?1", "tick", "b!1") and run.loop == 2
    assert ev.holds(parse_ltl("a?1 and next tick"), run)
    assert ev.holds(parse_ltl("eventually always b!_"), run)
    assert not ev.holds(parse_ltl("eventually[<=0] b!1"), run)  # b! comes after a tick
    assert ev.holds(parse_ltl("eventually[<=1] b!1"), run)
    assert ev.holds(parse_ltl("a?x -> eventually b!x"), run)
    assert not ev.holds(parse_ltl("always[<=0] not tick"), run)
