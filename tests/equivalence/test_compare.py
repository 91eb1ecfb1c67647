"""compare(): agreement with the naive fixpoints, witnesses, equivalence laws."""

from __future__ import annotations

import pytest
from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import (
    Witness,
    compare,
    disjoint_union,
    naive_branching,
    naive_strong,
    parse_formula,
    replay,
)
from robotschemas.semantics.lts import ABORT, LTS, OK

EQUIVALENCES = st.sampled_from(["strong", "branching", "trace"])
NAIVE = {"strong": naive_strong, "branching": naive_branching}


def _check(result, lts1: LTS, lts2: LTS) -> None:  # type: ignore[no-untyped-def]
    assert (result.witness is None) == result.equal
    if result.witness is not None:
        w = result.witness
        assert replay(w, lts1, lts2)
        flipped = Witness(
            w.trace, w.formula, 1 - w.holds_in, w.explanation, w.equivalence, w.ignore_status
        )
        assert not replay(flipped, lts1, lts2)
        assert w.explanation
        if w.equivalence != "trace":
            parse_formula(w.formula)


@settings(max_examples=150, deadline=None)
@given(ltss(), ltss(), st.sampled_from(["strong", "branching"]), st.booleans())
def test_compare_agrees_with_naive_on_the_union(
    lts1: LTS, lts2: LTS, equivalence: str, ignore: bool
) -> None:
    union, off = disjoint_union(lts1, lts2)
    blocks = NAIVE[equivalence](union, ignore_status=ignore)
    result = compare(lts1, lts2, equivalence, ignore)
    assert result.equal == (blocks[lts1.initial] == blocks[off + lts2.initial])
    _check(result, lts1, lts2)


@settings(max_examples=100, deadline=None)
@given(ltss(labels=("a", "tau", "b")), ltss(labels=("a", "tau", "b")), st.booleans())
def test_trace_witnesses_replay(lts1: LTS, lts2: LTS, ignore: bool) -> None:
    result = compare(lts1, lts2, "trace", ignore)
    _check(result, lts1, lts2)


@settings(max_examples=60, deadline=None)
@given(ltss(), EQUIVALENCES)
def test_reflexive(lts: LTS, equivalence: str) -> None:
    assert compare(lts, lts, equivalence).equal


@settings(max_examples=80, deadline=None)
@given(ltss(), ltss(), EQUIVALENCES)
def test_symmetric(lts1: LTS, lts2: LTS, equivalence: str) -> None:
    forward, backward = compare(lts1, lts2, equivalence), compare(lts2, lts1, equivalence)
    assert forward.equal == backward.equal
    if not forward.equal:
        assert forward.witness is not None and backward.witness is not None


@settings(max_examples=80, deadline=None)
@given(ltss(max_states=4), ltss(max_states=4), ltss(max_states=4), EQUIVALENCES)
def test_transitive(a: LTS, b: LTS, c: LTS, equivalence: str) -> None:
    if compare(a, b, equivalence).equal and compare(b, c, equivalence).equal:
        assert compare(a, c, equivalence).equal


@settings(max_examples=60, deadline=None)
@given(ltss(labels=("a", "tau", "b")), ltss(labels=("a", "tau", "b")))
def test_strong_implies_branching_implies_trace(lts1: LTS, lts2: LTS) -> None:
    strong = compare(lts1, lts2, "strong").equal
    branching = compare(lts1, lts2, "branching").equal
    trace = compare(lts1, lts2, "trace").equal
    assert (not strong or branching) and (not branching or trace)


def _ab_ac() -> tuple[LTS, LTS]:
    left = LTS.from_edges(4, [(0, "a", 1), (1, "b", 2), (1, "c", 3)])
    right = LTS.from_edges(5, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "c", 4)])
    return left, right


def test_a_b_plus_c_versus_ab_plus_ac() -> None:
    left, right = _ab_ac()
    assert compare(left, right, "trace").equal
    for eq in ("strong", "branching"):
        result = compare(left, right, eq)
        assert not result.equal
        _check(result, left, right)
        assert result.witness is not None and result.witness.trace[0] == "a"


def test_tau_a_versus_a() -> None:
    tau_a = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
    a = LTS.from_edges(2, [(0, "a", 1)])
    assert compare(tau_a, a, "branching").equal
    assert compare(tau_a, a, "trace").equal
    result = compare(tau_a, a, "strong")
    assert not result.equal
    _check(result, tau_a, a)


@pytest.mark.parametrize("equivalence", ["strong", "branching", "trace"])
def test_ok_versus_abort(equivalence: str) -> None:
    ok = LTS.from_edges(2, [(0, "a", 1)], status=[0, OK])
    abort = LTS.from_edges(2, [(0, "a", 1)], status=[0, ABORT])
    result = compare(ok, abort, equivalence)
    assert not result.equal
    _check(result, ok, abort)
    assert result.witness is not None
    assert result.witness.trace == ("a", "ok")
    assert result.witness.holds_in == 0
    assert compare(ok, abort, equivalence, ignore_status=True).equal


def test_trace_explanation_reads_well() -> None:
    left = LTS.from_edges(3, [(0, "a?1", 1), (1, "b!0", 2)], status=[0, 0, OK])
    right = LTS.from_edges(3, [(0, "a?1", 1), (1, "b!0", 2)], status=[0, 0, ABORT])
    w = compare(left, right, "trace").witness
    assert w is not None
    assert w.trace == ("a?1", "b!0", "ok")
    assert w.explanation == (
        "after a?1 b!0, the left process can end ok; "
        "no state the right process reaches by a?1 b!0 can"
    )


def test_strong_witness_on_labels_with_special_characters() -> None:
    left = LTS.from_edges(2, [(0, "x > 1", 1)], status=[0, OK])
    right = LTS.from_edges(2, [(0, "x > 1", 1)])
    w = compare(left, right).witness
    assert w is not None and w.formula == '<"x > 1">ok' and replay(w, left, right)


def test_replay_rejects_wrong_witnesses() -> None:
    left, right = _ab_ac()
    w = Witness(("a",), "<<a>>true", 0, "", "strong")
    assert not replay(w, left, right)  # branching syntax in a strong witness
    w = Witness(("a",), "<a>true", 0, "", "strong")
    assert not replay(w, left, right)  # holds on both sides
    w = Witness(("a", "b"), "a . c", 0, "", "trace")
    assert not replay(w, left, right)  # text does not match the trace
    with pytest.raises(TypeError, match="witness must be a Witness"):
        replay("<a>true", left, right)  # type: ignore[arg-type]


@pytest.mark.parametrize("seed", range(4))
def test_witnesses_on_medium_random_systems(seed: int) -> None:
    import dataclasses

    import numpy as np

    rng = np.random.default_rng(seed)
    n = 120
    edges = [
        (s, ("a", "b", "tau")[int(rng.integers(3))], int(rng.integers(n)))
        for s in range(n)
        for _ in range(2)
    ]
    status = [OK if rng.random() < 0.1 else 0 for _ in range(n)]
    edges = [e for e in edges if status[e[0]] == 0]
    left = LTS.from_edges(n, edges, status=status)
    flipped = list(status)
    flipped[int(rng.integers(1, n))] ^= 1  # one state changes between running and ok
    right = dataclasses.replace(left, status=np.asarray(flipped, dtype=np.int8))
    for equivalence in ("strong", "branching", "trace"):
        result = compare(left, right, equivalence)
        _check(result, left, right)
