"""Branching bisimulation: implementations agree with the naive fixpoint."""

from __future__ import annotations

import pytest
from equivalence_strategies import ltss, same_lts
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import (
    branching_signature,
    collapse_tau_cycles,
    compare,
    groote_vaandrager,
    minimize,
    naive_branching,
    naive_strong,
    partition,
)
from robotschemas.semantics.lts import LTS, OK

pytestmark = pytest.mark.usefixtures("backend")

TAU_HEAVY = ("a", "tau", "tau", "b")


@settings(max_examples=150, deadline=None)
@given(ltss(labels=TAU_HEAVY), st.booleans())
def test_all_branching_methods_agree_with_naive(lts: LTS, ignore: bool) -> None:
    want = naive_branching(lts, ignore_status=ignore).tolist()
    assert branching_signature(lts, ignore_status=ignore).tolist() == want
    assert branching_signature(lts, ignore_status=ignore, seed=99).tolist() == want
    assert groote_vaandrager(lts, ignore_status=ignore).tolist() == want


@settings(max_examples=40, deadline=None)
@given(ltss(max_states=10, max_transitions=24, labels=TAU_HEAVY, quiet_ends=True))
def test_bigger_systems_agree(lts: LTS) -> None:
    want = naive_branching(lts).tolist()
    assert branching_signature(lts).tolist() == want
    assert groote_vaandrager(lts).tolist() == want


@settings(max_examples=60, deadline=None)
@given(ltss(labels=TAU_HEAVY))
def test_branching_is_coarser_than_strong(lts: LTS) -> None:
    strong = naive_strong(lts)
    branching = branching_signature(lts)
    for s in range(lts.num_states):
        for t in range(lts.num_states):
            if strong[s] == strong[t]:
                assert branching[s] == branching[t]


@settings(max_examples=60, deadline=None)
@given(ltss(labels=TAU_HEAVY))
def test_minimisation_is_idempotent_and_equivalent(lts: LTS) -> None:
    small = minimize(lts, "branching")
    assert same_lts(small, minimize(small, "branching"))
    assert compare(lts, small, "branching").equal


@settings(max_examples=60, deadline=None)
@given(ltss(labels=TAU_HEAVY))
def test_tau_cycle_collapse_keeps_branching_classes(lts: LTS) -> None:
    small, where = collapse_tau_cycles(lts)
    on_small = naive_branching(small)
    assert naive_branching(lts).tolist() == partition(lts, "branching", method="naive").tolist()
    full = naive_branching(lts)
    for s in range(lts.num_states):
        for t in range(lts.num_states):
            assert (full[s] == full[t]) == (on_small[where[s]] == on_small[where[t]])


def test_tau_a_versus_a() -> None:
    tau_a = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    a = LTS.from_edges(2, [(0, "a", 1)])
    assert compare(tau_a, a, "branching").equal
    assert not compare(tau_a, a, "strong").equal


def test_branching_is_not_weak() -> None:
    # a + tau.b versus a + tau.b + b: weakly bisimilar, not branching bisimilar
    p = LTS.from_edges(4, [(0, "a", 1), (0, "tau", 2), (2, "b", 3)])
    q = LTS.from_edges(5, [(0, "a", 1), (0, "tau", 2), (2, "b", 3), (0, "b", 4)])
    assert not compare(p, q, "branching").equal
    assert compare(p, q, "trace").equal
    # tau.(a + b) + a  ~b  tau.(a + b)
    r = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2), (1, "b", 2), (0, "a", 2)])
    s = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2), (1, "b", 2)])
    assert compare(r, s, "branching").equal
    # a.tau.b + a.b vs a.b : equal; a.(tau.b + c) vs a.(b + c): not branching-equal
    u = LTS.from_edges(5, [(0, "a", 1), (1, "tau", 2), (2, "b", 3), (1, "c", 4)])
    v = LTS.from_edges(4, [(0, "a", 1), (1, "b", 2), (1, "c", 3)])
    result = compare(u, v, "branching")
    assert not result.equal and result.witness is not None


def test_status_is_a_state_predicate() -> None:
    p = LTS.from_edges(2, [(0, "tau", 1)], status=[0, OK])
    q = LTS.from_edges(1, [], status=[OK])
    assert not compare(p, q, "branching").equal
    assert compare(p, q, "trace").equal


def test_medium_random_systems_agree_across_methods() -> None:
    import numpy as np

    from robotschemas.equivalence import kanellakis_smolka, paige_tarjan, strong_signature

    rng = np.random.default_rng(11)
    for n, labels in ((800, ("a", "b", "tau")), (1500, ("a", "tau", "tau", "tau"))):
        status = rng.choice([0, 0, 0, 0, 0, 0, 0, 0, OK, 2], size=n).tolist()
        edges = [
            (s, labels[int(rng.integers(len(labels)))], int(rng.integers(n)))
            for s in range(n)
            for _ in range(2)
            if status[s] == 0
        ]
        lts = LTS.from_edges(n, edges, status=status)
        strong = strong_signature(lts).tolist()
        assert paige_tarjan(lts).tolist() == strong
        assert kanellakis_smolka(lts).tolist() == strong
        for ignore in (False, True):
            assert (
                branching_signature(lts, ignore_status=ignore).tolist()
                == groote_vaandrager(lts, ignore_status=ignore).tolist()
            )
