"""Trace equivalence: subset construction against bounded trace enumeration."""

from __future__ import annotations

from equivalence_strategies import ltss
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import (
    compare,
    determinize,
    has_trace,
    minimize,
    naive_traces,
    trace_difference,
    trace_partition,
)
from robotschemas.semantics.lts import LTS

LABELS = ("a", "b", "tau")


@settings(max_examples=100, deadline=None)
@given(ltss(labels=LABELS), ltss(labels=LABELS), st.booleans())
def test_trace_difference_matches_bounded_traces(lts1: LTS, lts2: LTS, ignore: bool) -> None:
    depth = min(2 * (lts1.num_states + lts2.num_states) + 2, 7)
    t1 = naive_traces(lts1, depth, ignore_status=ignore)
    t2 = naive_traces(lts2, depth, ignore_status=ignore)
    diff = trace_difference(lts1, lts2, ignore)
    if diff is None:
        assert t1 == t2
    else:
        trace, side = diff
        assert has_trace((lts1, lts2)[side], trace, ignore)
        assert not has_trace((lts1, lts2)[1 - side], trace, ignore)
        if len(trace) <= depth:
            assert trace in (t1, t2)[side] and trace not in (t1, t2)[1 - side]


@settings(max_examples=80, deadline=None)
@given(ltss(labels=LABELS))
def test_determinize_and_minimize_keep_traces(lts: LTS) -> None:
    auto = determinize(lts)
    small = minimize(lts, "trace")
    depth = min(2 * lts.num_states + 2, 7)
    want = naive_traces(lts, depth)
    assert naive_traces(auto, depth) == want
    assert naive_traces(small, depth) == want
    assert compare(lts, small, "trace").equal
    assert small.num_states <= auto.num_states
    assert minimize(small, "trace").num_states == small.num_states


@settings(max_examples=80, deadline=None)
@given(ltss(labels=LABELS))
def test_trace_partition_groups_states_with_equal_traces(lts: LTS) -> None:
    blocks = trace_partition(lts)
    depth = min(2 * lts.num_states + 2, 7)
    sets = []
    for s in range(lts.num_states):
        moved = LTS(lts.labels, s, lts.status, lts.src, lts.lab, lts.dst)
        sets.append(naive_traces(moved, depth))
    for s in range(lts.num_states):
        for t in range(lts.num_states):
            if blocks[s] == blocks[t]:
                assert sets[s] == sets[t]
            else:
                moved_s = LTS(lts.labels, s, lts.status, lts.src, lts.lab, lts.dst)
                moved_t = LTS(lts.labels, t, lts.status, lts.src, lts.lab, lts.dst)
                assert trace_difference(moved_s, moved_t) is not None


def test_tick_is_visible() -> None:
    p = LTS.from_edges(2, [(0, "tick", 1)])
    q = LTS.from_edges(1, [])
    assert not compare(p, q, "trace").equal
    assert has_trace(p, ("tick",))
