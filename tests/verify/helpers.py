"""Generators shared by the tests of ``robotschemas.verify``."""

from __future__ import annotations

from hypothesis import strategies as st

from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING

LABELS = ["a?0", "a?1", "b!0", "b!1", "tau", "tick", "c.1"]


@st.composite
def ltss(draw: st.DrawFn) -> LTS:
    n = draw(st.integers(1, 4))
    status = [RUNNING] + [draw(st.sampled_from([RUNNING, RUNNING, OK, ABORT]))
                          for _ in range(n - 1)]
    edges = []
    for s in range(n):
        k = draw(st.integers(1, 3)) if status[s] == RUNNING else draw(st.integers(0, 1))
        for _ in range(k):
            edges.append((s, draw(st.sampled_from(LABELS)), draw(st.integers(0, n - 1))))
    return LTS.from_edges(n, sorted(set(edges)), status=status)
