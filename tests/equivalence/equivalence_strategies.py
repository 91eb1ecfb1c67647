"""Hypothesis strategies and helpers for the equivalence tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING

LABELS = ("a", "b", "tau", "tick")


@st.composite
def ltss(
    draw: st.DrawFn,
    max_states: int = 6,
    max_transitions: int = 12,
    labels: tuple[str, ...] = LABELS,
    quiet_ends: bool | None = None,
) -> LTS:
    """Small random LTSs with statuses.

    Ended states usually have no outgoing transitions (as in RS); sometimes they do, to
    check that nothing relies on it.
    """
    n = draw(st.integers(1, max_states))
    status = draw(
        st.lists(st.sampled_from([RUNNING, RUNNING, RUNNING, OK, ABORT]), min_size=n, max_size=n)
    )
    edges = draw(
        st.lists(
            st.tuples(st.integers(0, n - 1), st.sampled_from(labels), st.integers(0, n - 1)),
            max_size=max_transitions,
        )
    )
    quiet = draw(st.booleans()) if quiet_ends is None else quiet_ends
    if quiet:
        edges = [e for e in edges if status[e[0]] == RUNNING]
    initial = draw(st.integers(0, n - 1))
    return LTS.from_edges(n, edges, status=status, initial=initial, labels=labels[:1])


def same_lts(x: LTS, y: LTS) -> bool:
    """Equal up to label numbering: same states, statuses, initial and transitions."""
    return (
        x.num_states == y.num_states
        and x.initial == y.initial
        and np.array_equal(x.status, y.status)
        and sorted(set(x.transitions())) == sorted(set(y.transitions()))
    )


def blocks_agree(a: np.ndarray, b: np.ndarray) -> bool:
    return a.tolist() == b.tolist()
