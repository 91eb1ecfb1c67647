"""The mu-calculus layer: hand-derived verdicts, the translation of regular modalities,
refused formulas, and bisimulation invariance (a formula has the same verdict on a
plan's LTS and on its minimised LTS)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import minimize
from robotschemas.loader import explore_term
from robotschemas.semantics.lts import LTS, OK, RUNNING
from robotschemas.strategies import closed_terms
from robotschemas.syntax.printer import format_term
from robotschemas.verify import Property, verify
from robotschemas.verify import formula as F
from robotschemas.verify.mu import MuError, evaluate, holds_at_initial, with_end_loops
from robotschemas.verify.parse import parse_mu

from .helpers import ltss

PROG = """port a: 0..1, b: 0..1
Once = IN[a]<v> : OUT[b, v]
StuckP = IN[a]<v> : (OUT[b, v] ; INF)
Boom = IN[a]<v> : ABORT
"""

CASES = [
    # deadlock freedom: the end loops count, a stuck state has no transition
    ("Once", False, "[true*]<true>true", True),
    ("StuckP", False, "[true*]<true>true", False),
    ("StuckP", True, "[true*]<true>true", True),  # timed, a stuck state ticks
    # reachability and invariance with regular modalities
    ("Once", False, "<true*.b!1>true", True),
    ("Once", False, "[true*.b!1]false", False),
    ("Once", False, "[a?1]<true*.b!1>true", True),
    ("Once", False, "[a?1][true*]!<b!0>true", True),  # a 1 in is never a 0 out
    ("Once", False, "[a?0][true*]!<b!0>true", False),
    ("Once", False, "<true*.ok>true", True),
    ("Once", False, "<true*.abort>true", False),
    ("Boom", False, "[true*]([ok]false)", True),
    ("Boom", False, "<a?_.tau.abort>true", True),
    ("Once", False, "<(a?0 + a?1).tau>true", True),
    ("Once", False, "<!a?_>true", False),  # the first move is always a write of a
    # fixpoints written out
    ("Once", True, "nu X. <tick>X", True),  # time may pass for ever
    ("Once", False, "nu X. <true>X", True),  # the ok loop goes on for ever
    ("Once", False, "mu X. <ok>true || <true>X", True),
    # every path that avoids ok is finite and ends where a move is possible
    ("Once", False, "mu X. [!ok]X && <true>true", True),
    ("StuckP", False, "mu X. [!ok]X && <true>true", False),
    ("Once", False, "nu X. mu Y. <b!_>true || <true>Y", True),  # same kind: alternation-free
    ("Once", False, "!<ok>true => <a?_>true", True),
]


@pytest.mark.parametrize(("plan", "timed", "formula", "holds"), CASES)
def test_hand_derived(plan: str, timed: bool, formula: str, holds: bool) -> None:
    (v,) = verify(PROG, plan, [Property(formula, plan, formula, "mu")], timed=timed).verdicts
    assert v.holds is holds and v.complete


def test_least_and_greatest_fixpoints_differ_on_a_cycle() -> None:
    lts = LTS.from_edges(2, [(0, "tau", 1), (1, "tau", 1)], status=[RUNNING, RUNNING])
    assert not holds_at_initial(parse_mu("mu X. [true]X && <true>true"), lts)
    assert holds_at_initial(parse_mu("nu X. [true]X && <true>true"), lts)
    done = LTS.from_edges(2, [(0, "tau", 1)], status=[RUNNING, OK])
    assert holds_at_initial(parse_mu("mu X. <ok>true || ([true]X && <true>true)"), done)


@pytest.mark.parametrize(("formula", "message"), [
    ("mu X. [true*]X", "not alternation-free"),
    ("nu X. mu Y. <a?1>X || <true>Y", "not alternation-free"),
    ("mu X. !X", "under a negation"),
    ("X", "not bound"),
])
def test_refused_formulas(formula: str, message: str) -> None:
    lts = LTS.from_edges(1, [], status=[OK])
    with pytest.raises(MuError, match=message):
        evaluate(parse_mu(formula), lts)


def test_end_loops_are_added_as_aut_writes_them() -> None:
    lts = with_end_loops(LTS.from_edges(2, [(0, "a?1", 1)], status=[RUNNING, OK]))
    assert sorted(lts.transitions()) == [(0, "a?1", 1), (1, "ok", 1)]


# ----------------------------------------------------------- bisimulation invariance

ACTIONS = ["a?0", "a?_", "b!1", "x!0", "x!_", "c.1", "tau", "tick", "ok", "abort", "true"]


def regulars() -> st.SearchStrategy[F.Regular]:
    act = st.sampled_from(ACTIONS).map(F.Act)
    base = st.one_of(act, act.map(F.RegNot))
    return st.recursive(base, lambda r: st.one_of(
        st.builds(F.Reg, st.sampled_from([".", "+"]), r, r),
        st.builds(lambda x: F.Reg("*", x), r)), max_leaves=3)


def _starred(r: F.Regular) -> bool:
    if isinstance(r, F.Reg):
        return r.op == "*" or _starred(r.left) or (r.right is not None and _starred(r.right))
    return False


def mu_formulas() -> st.SearchStrategy[F.MuFormula]:
    """Closed, alternation-free formulas.  A fixpoint's body uses only its own variable,
    and a starred modality there (itself a fixpoint: ``[R*]`` a nu, ``<R*>`` a mu) only
    when it is of the same kind."""
    def body(var: str, kind: str) -> st.SearchStrategy[F.MuFormula]:
        leaf = st.one_of(st.sampled_from([F.MuConst(True), F.MuConst(False)]),
                         st.just(F.MuVar(var)))
        return st.recursive(leaf, lambda f: st.one_of(
            st.builds(F.MuBinary, st.sampled_from(["&&", "||"]), f, f),
            st.builds(lambda box, r, g: F.Modal(box if not _starred(r) else kind == "nu",
                                                r, g),
                      st.booleans(), regulars(), f)), max_leaves=4)

    closed = st.deferred(lambda: st.one_of(
        st.sampled_from([F.MuConst(True), F.MuConst(False)]),
        st.builds(F.MuNot, closed),
        st.builds(F.MuBinary, st.sampled_from(["&&", "||", "=>"]), closed, closed),
        st.builds(F.Modal, st.booleans(), regulars(), closed),
        st.sampled_from(["mu", "nu"]).flatmap(
            lambda k: body("X", k).map(lambda b: F.Fixpoint(k, "X", b)))))
    return closed


@settings(max_examples=60)
@given(closed_terms(max_leaves=4), mu_formulas(), st.booleans())
def test_verdicts_are_invariant_under_minimisation(t: object, f: F.MuFormula,
                                                   timed: bool) -> None:
    text = format_term(t)  # type: ignore[arg-type]
    exp = explore_term("port a, b, x, y", text, timed=timed, max_states=500, max_live=20)
    if not exp.complete:
        return
    small = minimize(exp.lts, "strong")
    assert small.num_states <= exp.lts.num_states
    assert holds_at_initial(f, exp.lts) == holds_at_initial(f, small), F.render_mu(f)
    # and the printed formula means the same
    assert holds_at_initial(parse_mu(F.render_mu(f)), small) == holds_at_initial(f, small)


@st.composite
def blown_up(draw: st.DrawFn) -> tuple[LTS, LTS]:
    """A random LTS and a bisimilar copy with every state doubled or tripled (each
    copy's moves go to any copy of the target), which minimisation folds back."""
    lts = draw(ltss())
    k = [draw(st.integers(1, 3)) for _ in range(lts.num_states)]
    first = [sum(k[:s]) for s in range(lts.num_states)]
    edges = []
    for s, label, t in lts.transitions():
        for i in range(k[s]):
            for j in draw(st.lists(st.integers(0, k[t] - 1), min_size=1, max_size=k[t],
                                   unique=True)):
                edges.append((first[s] + i, label, first[t] + j))
    status = [int(lts.status[s]) for s in range(lts.num_states) for _ in range(k[s])]
    return lts, LTS.from_edges(sum(k), edges, status=status)


@settings(max_examples=100)
@given(blown_up(), mu_formulas())
def test_verdicts_are_invariant_on_blown_up_ltss(pair: tuple[LTS, LTS],
                                                f: F.MuFormula) -> None:
    lts, big = pair
    small = minimize(big, "strong")
    assert small.num_states <= lts.num_states
    want = holds_at_initial(f, lts)
    assert holds_at_initial(f, big) == want, F.render_mu(f)
    assert holds_at_initial(f, small) == want, F.render_mu(f)
